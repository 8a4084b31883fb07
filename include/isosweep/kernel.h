/* kernel.h - the stick-slip time-history integrator (MODEL.md "Equations of motion",
 * paper Section 4), batched: many analyses that share one record advance over the same
 * samples. The kernel sees doubles, sizes and the model only: no I/O, no MPI, no OpenMP
 * runtime, no allocation. All functions are thread-safe (they touch no global state).
 *
 * Units: t, kN, m, s. The record is given as raw samples acc[0..npts) at step dt_s; analysis i
 * multiplies them by scale_mps2[i] to get the ground acceleration a_g in m/s^2, so the intensity
 * levels of one record share one sample array. */
#ifndef ISOSWEEP_KERNEL_H
#define ISOSWEEP_KERNEL_H

#include <stddef.h>
#include <stdint.h>

#include "isosweep/model.h"
#include "isosweep/status.h"

/* Analyses advanced together inside the kernel (a group): SIMD lanes times the independent
 * vectors interleaved per pass, whose dependency chains the processor overlaps, and enough
 * lanes that one step's stick/slip events fill the vectors of the batched fallback: its cost
 * is mostly per call, so the more lanes a group has, the cheaper each event. The group's
 * common step runs in blocks of chunks that stay in L1 (kernel_vec.inc), so a group may be
 * far larger than L1. A sweep's group is its work item (cases_per_item x levels analyses, up
 * to this many; docs/performance-history.md has the measurements behind the size). Callers
 * may pass any batch size; this only says how the kernel groups them, and a batch of ISW_LANES
 * is one group. */
#define ISW_LANES 2048

/* The revision of the kernel's results: raised by every change that alters a result bit of
 * any method. It is part of a sweep's hash (isw_sweep_hash), so a resume never mixes the
 * journal of one revision with results of another, and the ranks of one run must agree on it.
 * What each revision changed is in docs/performance-history.md. */
#define ISW_KERNEL_REVISION 5

typedef enum isw_method {
    /* Converged (default): a fourth-order two-point Hermite step (predictor-corrector from
     * x'' and the jerk, one evaluation of both per step) on the smooth slip equation between
     * events; slip-to-stick (v = 0) located inside the step on the cubic Hermite of v, the
     * state there from the cubic Hermite of x; breakaway located exactly (a_g is linear inside
     * a step); peaks of a_s taken at the interior extrema of its cubic Hermite. */
    ISW_METHOD_EVENT = 0,
    /* The paper's explicit one-step-per-sample scheme with its stick test at step ends: kept
     * as a baseline to show its error, not for results. */
    ISW_METHOD_PAPER = 1,
    /* The event method with its common slip step - the Hermite step and its event tests, on
     * lanes that slip through a step without an event - in single precision on the SIMD paths,
     * for groups of the constant friction law; events, stuck lanes, the variable law and the
     * scalar path stay in double. Faster; within MODEL.md's accuracy, but not the event
     * method's bits (README, performance: how far from them). */
    ISW_METHOD_EVENT32 = 2,
    /* The event method with its slip steps over up to 1, 2, 3 or 4 integration intervals
     * (abs1..abs4), in absolute coordinates (y = x + d_e, w = v + v_e: the ground enters
     * through its exact displacement and velocity, smooth across a sample): a step that
     * holds a stick/slip event or passes x = 0 is taken interval by interval as in the event
     * method; stuck phases stay per interval. Scalar path only (any path runs it there). */
    ISW_METHOD_ABS1 = 3,
    ISW_METHOD_ABS2 = 4,
    ISW_METHOD_ABS3 = 5,
    ISW_METHOD_ABS4 = 6
} isw_method;
#define ISW_NMETHODS (ISW_METHOD_ABS4 + 1)

/* Code paths of ISW_METHOD_EVENT. Every path computes the same IEEE operations in the same
 * order (no FMA contraction, no reassociation), so all give bit-identical results (tested);
 * the scalar path is the reference, the others run ISW_LANES analyses in SIMD lanes and handle
 * the lanes at stick/slip events in a step together, in SIMD too (the batched fallback; the
 * scalar step for a lone lane). The baseline ISA (generic) has no batched fallback.
 * ISW_METHOD_EVENT32's SIMD paths agree with one another bit for bit (test kernel_f32), not
 * with its scalar path, which has no float step and is the event method's. */
typedef enum isw_kpath {
    ISW_KPATH_AUTO = 0, /* the fastest this CPU supports */
    ISW_KPATH_SCALAR,   /* one analysis at a time */
    ISW_KPATH_GENERIC,  /* lanes, compiled for the baseline ISA (SSE2 on x86-64) */
    ISW_KPATH_AVX2,
    ISW_KPATH_AVX512
} isw_kpath;

/* "auto", "scalar", "generic", "avx2", "avx512"; -1 when unknown. */
int isw_kpath_parse(const char *name);
const char *isw_kpath_name(isw_kpath p);
/* 1 when this CPU (and build) can run path p; AUTO resolves to the best such path. */
int isw_kpath_available(isw_kpath p);
isw_kpath isw_kpath_resolve(isw_kpath p);

typedef struct isw_kopts {
    isw_method method;
    isw_kpath path; /* ISW_KPATH_AUTO */
    int substeps;   /* integration steps per record interval, >= 1 (refinement studies) */
    double tail_s;  /* longest free-vibration tail after the record, s (MODEL.md: 60) */
} isw_kopts;

/* Defaults: ISW_METHOD_EVENT, ISW_KPATH_AUTO, 1 substep, 60 s tail. */
isw_kopts isw_kopts_default(void);

/* Method names for the command line and the job: "event", "paper", "event32" and
 * "abs1".."abs4", one table in kernel.c. parse returns -1 when unknown; name gives "event"
 * outside the enum. */
int isw_method_parse(const char *name);
const char *isw_method_name(isw_method m);

/* Per-analysis status flags (bit set). */
enum {
    ISW_FLAG_UNSETTLED = 1u << 0, /* still moving at the end of the tail: residual is the
                                     Aitken limit of the last three turning points */
    ISW_FLAG_UPLIFT = 1u << 1,    /* N(x) <= 0 reached: outside the model, analysis failed */
    ISW_FLAG_CLAMPED = 1u << 2,   /* the variable friction law was clamped at mu = 0 */
    ISW_FLAG_NONFINITE = 1u << 3, /* a non-finite sample or response: analysis failed */
    ISW_FLAG_EVENTCAP = 1u << 4   /* more stick/slip events in one step than the kernel
                                     resolves (chattering); the step was finished in slip */
};
#define ISW_FLAG_FAILED (ISW_FLAG_UPLIFT | ISW_FLAG_NONFINITE)
#define ISW_NFLAGS 5 /* bits 0 .. ISW_NFLAGS - 1 */

/* The name of flag bit i (the flag 1u << i: "unsettled", "uplift", "clamped", "nonfinite",
 * "eventcap"), for output; NULL outside 0 .. ISW_NFLAGS - 1. */
const char *isw_kernel_flag_name(int i);

typedef struct isw_result {
    double peak_acc_mps2; /* max |a_s| over time, sticking phases and tail included */
    double peak_disp_m;   /* max |x| over time */
    double residual_m;    /* signed x where the structure comes permanently to rest */
    double t_end_s;       /* time it came to rest for good (or the end of the tail) */
    uint32_t flags;       /* ISW_FLAG_* */
    uint32_t events;      /* stick<->slip transitions located */
    uint32_t clamped;     /* evaluations where the variable law was clamped at mu = 0 */
    uint32_t steps;       /* integration steps taken, tail included */
} isw_result;

/* Run n analyses on one record: analysis i uses sets[i] and a_g = scale_mps2[i] * acc[k].
 * sets, scale_mps2 and out have n elements. Fails on bad arguments (ISW_ERR_RANGE: npts < 1,
 * dt_s <= 0, substeps < 1, tail_s < 0) and when the work area of one group of ISW_LANES lanes
 * cannot be allocated (ISW_ERR_NOMEM; the SIMD paths only); per-analysis failures are flags. */
isw_status isw_kernel_run(const isw_kopts *o, const isw_iso *sets, const double *scale_mps2,
                          size_t n, const double *acc, size_t npts, double dt_s, isw_result *out,
                          isw_err *err);

/* One point of a time history: the end of every integration step and both sides of every
 * stick/slip event. */
typedef struct isw_hist_point {
    double t_s, ag_mps2, x_m, v_mps, as_mps2;
    double fsh_kn; /* horizontal spring force, eq. 2 */
    double ff_kn;  /* friction capacity, eq. 7 */
    int stuck;     /* 1 while the structure moves with the ground */
} isw_hist_point;

/* Returns 0 to continue, non-zero to stop the history (the analysis still completes). */
typedef int (*isw_hist_fn)(const isw_hist_point *pt, void *user);

/* One analysis with its time history reported through fn (may be NULL). Same result as the
 * batched run for the same inputs. */
isw_status isw_kernel_simulate(const isw_kopts *o, const isw_iso *p, double scale_mps2,
                               const double *acc, size_t npts, double dt_s, isw_hist_fn fn,
                               void *user, isw_result *out, isw_err *err);

#endif
