/* accuracy.h - how far an integrator's answers are from a reference run of the same analyses:
 * relative errors of the peaks with a stated floor, absolute residual
 * errors, their maximum and a high quantile, damage-state disagreements under the paper's
 * Table 2 thresholds, and whether MODEL.md's accuracy ("Numerical integration": peaks within
 * 0.1 %, residual within 1 mm of a run at a 16x finer step) is met. Also the stratified sample
 * design that picks which analyses to compare. Every measure of schema.h's ISW_MEASURE_LIST is
 * compared, with its row's floor or tolerances.
 *
 * Pure numerics (core layer): no I/O, no printing. Functions are thread-safe unless noted. */
#ifndef ISOSWEEP_ACCURACY_H
#define ISOSWEEP_ACCURACY_H

#include <stddef.h>
#include <stdint.h>

#include "isosweep/kernel.h"
#include "isosweep/schema.h"
#include "isosweep/status.h"

/* Number of damage states per measure (paper's Table 2). */
#define ISW_ACC_NDS ISW_NDS

typedef struct isw_acc_opts {
    /* A measure with a floor in schema.h is compared relatively, |cand - ref| / max(|ref|,
     * floor[m]): without a floor an analysis that barely moves (peak |x| of a few micrometres)
     * would dominate the statistics with differences no damage state can see. The others are
     * compared absolutely, in the measure's unit (the residual, which may be near 0). */
    double floor[ISW_NMEASURES];   /* relative measures, the unit's; 0 for the others */
    double tol_rel;                /* every relative error: MODEL.md's 0.001 (0.1 %) */
    double tol_abs[ISW_NMEASURES]; /* absolute measures, the unit's (residual 0.001 m) */
    double quantile;               /* the reported high quantile, 0.99 */
    /* Table 2 thresholds; a response is in state k when it (or its |x|, schema.h) is strictly
     * above k of them. */
    double ds[ISW_NMEASURES][ISW_ACC_NDS];
} isw_acc_opts;

/* The defaults (schema.h's floors, thresholds and tolerances against a finer-step run). */
isw_acc_opts isw_acc_opts_default(void);
/* The same with the tolerances against an independent reference (0.5 %, schema.h's). */
isw_acc_opts isw_acc_opts_independent(void);

/* The damage state of a value: how many of the n ascending thresholds it strictly exceeds
 * (0..n). NaN exceeds none. */
int isw_acc_damage_state(double value, const double *thresholds, size_t n);

/* |cand - ref| / max(|ref|, floor); floor > 0. */
double isw_acc_rel_err(double cand, double ref, double floor);

/* The nearest-rank q-quantile of v[0..n): the smallest value with at least ceil(q n) values
 * <= it (q = 1 gives the maximum, q <= 0 the minimum; NaN sorts above all). Sorts v (O(n
 * log n). n >= 1. */
double isw_acc_quantile(double *v, size_t n, double q);

/* Maximum and quantile of one error over the compared analyses. */
typedef struct isw_acc_stat {
    double max;
    double q;     /* the opts->quantile quantile */
    size_t worst; /* index (into the caller's arrays) of the analysis with the maximum */
} isw_acc_stat;

typedef struct isw_acc_summary {
    size_t n;          /* analyses given */
    size_t compared;   /* analyses where neither run failed (ISW_FLAG_FAILED) */
    size_t failed_ref; /* the reference failed (excluded) */
    size_t failed_new; /* the candidate failed where the reference did not (counts against it) */
    size_t unsettled;  /* compared analyses the candidate flagged ISW_FLAG_UNSETTLED */
    /* Per measure (schema.h's axis) its error: relative or absolute (isw_acc_relative). */
    isw_acc_stat err[ISW_NMEASURES];
    /* Compared analyses whose damage state differs from the reference's, per measure and in
     * any measure ("overall"). */
    size_t ds_diff[ISW_NMEASURES], ds_diff_any;
    /* 1 when every compared analysis is within tolerance on every measure (tol_rel or
     * tol_abs[m]) and the candidate failed nowhere the reference did not. */
    int meets;
} isw_acc_summary;

/* 1 when measure m's error is relative (schema.h gives it a floor), 0 when it is absolute. */
int isw_acc_relative(int m);
/* Measure m's tolerance in o: tol_rel for a relative error, tol_abs[m] for an absolute one. */
double isw_acc_tol(const isw_acc_opts *o, int m);

/* Compare n candidate results with n reference results of the same analyses (borrowed;
 * index i of both is one analysis). n may be 0 (an empty summary that meets). With no
 * compared analysis the statistics are 0 and worst is 0. Errors: ISW_ERR_RANGE (bad opts:
 * non-positive floors, quantile outside (0, 1], thresholds not ascending), ISW_ERR_NOMEM
 * (scratch for the quantiles). */
isw_status isw_acc_compare(const isw_acc_opts *o, const isw_result *ref, const isw_result *cand,
                           size_t n, isw_acc_summary *out, isw_err *err);

/* The paper's Table 3 (MODEL.md) as five dimensions of a stratified case design: C, K,
 * (h1, h0), mu0 and r, with isw_acc_t3_nvalues[d] values each. */
#define ISW_ACC_T3_DIMS 5
extern const size_t isw_acc_t3_nvalues[ISW_ACC_T3_DIMS];

/* Set p's C, K, h1, h0, mu0 and r to Table 3's values at indices x[0..5) (each below its
 * dimension's count); the other fields of p are left as they are. */
void isw_acc_t3_case(const size_t *x, isw_iso *p);

/* A stratified ("Latin") sample over a grid of ndims dimensions, dimension d having
 * nvalues[d] >= 1 values: fills idx[j * ndims + d] for j < n with a value index of dimension d
 * such that every run of nvalues[d] consecutive samples starting at a multiple of nvalues[d]
 * is a permutation of all its values (so any n >= nvalues[d] uses each value at least once),
 * with an independent shuffle per block and dimension (xoshiro256** from seed), so dimensions
 * are not correlated. Deterministic: the same arguments give the same design on every
 * machine. Errors: ISW_ERR_RANGE (ndims 0 or a dimension without values), ISW_ERR_NOMEM. */
isw_status isw_acc_stratified(size_t n, const size_t *nvalues, size_t ndims, uint64_t seed,
                              size_t *idx, isw_err *err);

#endif
