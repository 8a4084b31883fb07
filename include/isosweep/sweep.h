/* sweep.h - the flat analysis space of a sweep and its reduction into the fragility cube.
 *
 * An analysis is (case c, record r, level l). A work item is one record r and one block of
 * neighbouring cases [c0, c1) with every level: its (c1 - c0) x nlevels analyses share one
 * sample array, so the kernel runs them as one batch with scale_mps2 = record_scale[r] *
 * level_g[l] * g. Items are numbered 0 .. nitems-1 by pure functions, block-major (item =
 * block * nrecords + r), so a partly finished sweep has whole cases done first.
 *
 * An item's result is a contiguous block of doubles, ISW_SWEEP_NVALS per analysis, analysis
 * a = (c - c0) * nlevels + l. Reduction turns results into exceedance counts (MODEL.md: a
 * response exceeds a damage state when strictly greater; the residual compares |x|). Every cube
 * cell depends only on its indices, so the cube is bit-identical whatever ranks, threads and
 * chunking computed it. Pure C: no I/O, no MPI, no OpenMP. */
#ifndef ISOSWEEP_SWEEP_H
#define ISOSWEEP_SWEEP_H

#include <stddef.h>
#include <stdint.h>

#include "isosweep/kernel.h"
#include "isosweep/model.h"
#include "isosweep/status.h"

/* schema.h defines the measure axis (ISW_MEASURE_LIST, ISW_NMEASURES) and the ISW_NDS damage
 * states, for the thresholds ds[measure][DS]. */
#include "isosweep/schema.h"

/* Doubles per analysis in an item's result block: the measures in ISW_MEASURE_LIST's order
 * (value m is measure m, its isw_result field as the kernel gives it, e.g. the signed residual)
 * and the kernel's flags (an exact integer in a double). */
enum { ISW_V_FLAGS = ISW_NMEASURES, ISW_SWEEP_NVALS = ISW_NMEASURES + 1 };

/* Cases per work item when a job does not say: with a job of 100 levels an item is 1600
 * analyses, one kernel group (ISW_LANES) */
#define ISW_CASES_PER_ITEM_DEFAULT 16

/* What a sweep runs. Every pointer is borrowed and must outlive the isw_sweep made from it. */
typedef struct isw_sweep_def {
    const isw_iso *cases; /* [ncases]; their g_mps2 is ignored: g below is used */
    size_t ncases;
    const double *levels_g; /* [nlevels] intensity levels, PGA in g */
    size_t nlevels;
    const double *const *acc_g; /* [nrecords] sample arrays in g (NULL allowed when the task
                                   function is not the kernel, e.g. scheduler tests) */
    const size_t *npts;         /* [nrecords] (NULL with acc_g NULL) */
    const double *dt_s;         /* [nrecords] (NULL with acc_g NULL) */
    const double *record_scale; /* [nrecords] factor at PGA 1 g (NULL: all 1) */
    size_t nrecords;
    double g_mps2;                     /* gravity: turns g into m/s^2 and goes into every case */
    double ds[ISW_NMEASURES][ISW_NDS]; /* damage-state thresholds, each in its measure's unit */
    isw_kopts kopts;
    size_t cases_per_item; /* 0: ISW_CASES_PER_ITEM_DEFAULT */
    size_t batch;          /* analyses per kernel call; 0: ISW_LANES */
    int keep_peaks;        /* keep per-analysis measures in the tally */
} isw_sweep_def;

/* A validated definition plus its derived sizes. Plain value, no allocation: copy freely. */
typedef struct isw_sweep {
    isw_sweep_def def;
    size_t nblocks;   /* ceil(ncases / cases_per_item) */
    size_t nitems;    /* nblocks * nrecords */
    size_t nanalyses; /* ncases * nrecords * nlevels */
} isw_sweep;

/* Validate def and fill sw. ISW_ERR_RANGE when a size is 0, a level or scale is not finite
 * and > 0 (levels may be 0), g <= 0, a record has npts 0 or dt <= 0, or nanalyses overflows. */
isw_status isw_sweep_init(isw_sweep *sw, const isw_sweep_def *def, isw_err *err);

/* Item numbering: item = block * nrecords + record. */
size_t isw_sweep_item_index(const isw_sweep *sw, size_t record, size_t block);
/* The record and case range [*c0, *c1) of an item (item < nitems). */
void isw_sweep_item_span(const isw_sweep *sw, size_t item, size_t *record, size_t *c0, size_t *c1);
/* Analyses in an item: (c1 - c0) * nlevels. */
size_t isw_sweep_item_analyses(const isw_sweep *sw, size_t item);
/* Doubles in an item's result block, and in the largest one. */
size_t isw_sweep_item_nvals(const isw_sweep *sw, size_t item);
size_t isw_sweep_max_item_nvals(const isw_sweep *sw);
/* Doubles in the result blocks of items [item0, item0 + n), laid end to end. */
size_t isw_sweep_range_nvals(const isw_sweep *sw, size_t item0, size_t n);

/* The kernel inputs of analysis a of an item: the case (with the sweep's g) and the scale
 * that turns the record's samples (g) into a_g (m/s^2). */
void isw_sweep_analysis(const isw_sweep *sw, size_t item, size_t a, isw_iso *set,
                        double *scale_mps2);

/* Run analyses [a0, a1) of an item through isw_kernel_run, writing their result values at
 * vals[(a - a0) * ISW_SWEEP_NVALS ...]. The scratch arrays need (a1 - a0) elements each.
 * Thread-safe (reads sw only). Errors: those of isw_kernel_run (bad record). */
isw_status isw_sweep_run_analyses(const isw_sweep *sw, size_t item, size_t a0, size_t a1,
                                  isw_iso *sets, double *scales, isw_result *res, double *vals,
                                  isw_err *err);

/* The reduced cube. Counts are integers and peaks are stored by index, so applying items in
 * any order gives the same bits. */
typedef struct isw_tally {
    size_t ncases, nrecords, nlevels, nitems;
    uint32_t *counts;    /* [case][level][measure][DS] records exceeding */
    uint32_t *failed;    /* [case][level] analyses with ISW_FLAG_FAILED (never counted) */
    uint32_t *unsettled; /* [case][level] analyses with ISW_FLAG_UNSETTLED (counted) */
    double *peaks;       /* [case][record][level][measure] or NULL (keep_peaks off) */
    uint8_t *item_done;  /* [nitems] 1 once an item was applied */
    size_t items_done;
    size_t analyses_done;
} isw_tally;

/* A zeroed tally for sw. Peaks not yet computed are NaN. ISW_ERR_NOMEM. */
isw_status isw_tally_create(const isw_sweep *sw, isw_tally **out, isw_err *err);
void isw_tally_free(isw_tally *t); /* NULL-safe */

/* Apply one item's result block. An item applied twice is ignored (returns ISW_OK with
 * *applied 0), so a re-sent or resumed item cannot be counted twice. applied may be NULL. */
isw_status isw_tally_apply(isw_tally *t, const isw_sweep *sw, size_t item, const double *vals,
                           int *applied, isw_err *err);

/* Index helpers for the cube arrays. */
static inline size_t isw_counts_index(size_t nlevels, size_t c, size_t l, int m, int ds)
{
    return ((c * nlevels + l) * ISW_NMEASURES + (size_t)m) * ISW_NDS + (size_t)ds;
}
static inline size_t isw_peaks_index(size_t nrecords, size_t nlevels, size_t c, size_t r, size_t l,
                                     int m)
{
    return ((c * nrecords + r) * nlevels + l) * ISW_NMEASURES + (size_t)m;
}

/* MODEL.md's damage-state defaults (paper Table 2). */
void isw_sweep_default_ds(double ds[ISW_NMEASURES][ISW_NDS]);

/* A 64-bit hash of everything that determines the sweep's results except the job text: cases,
 * levels, samples, dt, scales, thresholds, kernel options and the kernel's revision
 * (ISW_KERNEL_REVISION). Equal on every rank that loaded the same inputs with the same
 * integrator; ranks compare it before working together, and a journal must match it. */
uint64_t isw_sweep_hash(const isw_sweep *sw);

#endif
