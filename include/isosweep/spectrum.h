/* spectrum.h - response spectra of ground-motion records, period grids, target spectra
 * (target.h) and record scaling (scale.h) (MODEL.md "Intensity levels and records").
 *
 * Units: periods in s, accelerations in g, damping as a ratio of critical (0.05 = 5 %).
 * Every function here is pure and thread-safe unless it says otherwise; arrays passed in are
 * borrowed. */
#ifndef ISOSWEEP_SPECTRUM_H
#define ISOSWEEP_SPECTRUM_H

#include <stddef.h>

#include "isosweep/record.h"
#include "isosweep/status.h"

/* ---- Response spectra ------------------------------------------------------------------ */

/* How the peak |u| is taken. Either way the recurrence runs on sub-steps dt/k (below). */
typedef enum isw_peak_mode {
    /* Default: the largest |u| at the sub-step nodes, the convention of published (PEER)
     * spectra, which this reproduces. */
    ISW_PEAK_SUBSTEPS = 0,
    /* The true in-step maximum: besides the nodes, where the relative velocity changes sign
     * between two nodes, the peak of the cubic Hermite interpolant of (u, v) at both (4th-order
     * accurate: < 0.05 % error at 10 points per period). Never below the default, and up to
     * 1 - cos(pi/10) = 4.9 % above it at T near 10 dt, where only one node falls in each tenth
     * of a period. */
    ISW_PEAK_INSTEP
} isw_peak_mode;

/* Parse "sub-steps" or "in-step"; -1 when unknown. */
int isw_peak_mode_parse(const char *name);

/* "sub-steps" or "in-step" (the names isw_peak_mode_parse takes). */
const char *isw_peak_mode_name(isw_peak_mode mode);

typedef struct isw_psa_opts {
    double zeta;               /* damping ratio, 0 <= zeta < 1 */
    double min_pts_per_period; /* n: sub-steps dt/k <= T/n (10) */
    isw_peak_mode peak;
} isw_psa_opts;

/* zeta 0.05, 10 points per period, ISW_PEAK_SUBSTEPS. */
isw_psa_opts isw_psa_opts_default(void);

/* The sub-division of a step dt_s at period period_s > 0: the smallest whole k such that
 * dt_s / k <= period_s / min_pts (1 when dt_s <= period_s / min_pts). Decimal inputs rarely
 * divide exactly in binary (10 x 0.02 / 0.2 need not round to 1), so a quotient within 1e-9
 * (relative) above a whole number counts as that number: T = 10 dt gives k = 1. */
unsigned isw_psa_substeps(double dt_s, double period_s, double min_pts);

/* Pseudo-spectral acceleration PSA(T) = omega^2 max_t |u(t)| (g) of the linear oscillator
 * u'' + 2 zeta omega u' + omega^2 u = -a(t), at rest at t = 0, over the record's duration,
 * for each period periods_s[j] -> psa_g[j]. a(t) is the piecewise-linear interpolant of
 * acc_g (g) at step dt_s; the Nigam-Jennings recurrence is exact for it, its coefficients are
 * computed once per period. Each step is split into k = isw_psa_substeps(dt, T, min_pts) sub-steps
 * (the input is still exactly piecewise linear), so that short periods of coarse records are not
 * under-estimated; opts->peak says how the peak is taken. T = 0, or T < 1e-3 dt (where the
 * oscillator is rigid: PSA - PGA is of order 4 pi zeta T/dt PGA < 1e-3 PGA), gives the
 * peak |a|, i.e. the PGA.
 * No allocation. Errors: ISW_ERR_RANGE (dt <= 0, npts == 0, a period < 0 or not finite,
 * zeta outside [0, 1)). psa_g is unchanged on error. */
isw_status isw_psa_compute(const double *acc_g, size_t npts, double dt_s, const double *periods_s,
                           size_t nper, const isw_psa_opts *opts, double *psa_g, isw_err *err);

/* The same for a record (convenience). */
isw_status isw_psa_record(const isw_record *rec, const double *periods_s, size_t nper,
                          const isw_psa_opts *opts, double *psa_g, isw_err *err);

/* Relative displacement u (g s^2, multiply by ISW_G_MPS2 for m) and velocity v (g s) at the
 * record's samples, exact for piecewise-linear excitation (the recurrence above, no
 * sub-division): u_out[i], v_out[i] at t = i dt. For tests and plots. period_s > 0.
 * Errors: ISW_ERR_RANGE. */
isw_status isw_sdof_response(const double *acc_g, size_t npts, double dt_s, double period_s,
                             double zeta, double *u_out, double *v_out, isw_err *err);

/* ---- Period grids ---------------------------------------------------------------------- */

/* Parse a period grid:
 *   "A:B:Nlog"  N log-spaced periods from A to B inclusive (0 < A < B, N >= 2)
 *   "A:B:N"     N uniformly spaced periods from A to B inclusive (0 <= A < B, N >= 2)
 *   "A,B,C"     an explicit list (each >= 0; any order kept as given); one value is a list
 * *out_s is a new array (isw_free) of *n periods. Errors: ISW_ERR_PARSE with the offending
 * text, ISW_ERR_RANGE (N > 100000, bad bounds), ISW_ERR_NOMEM; *out_s NULL on error. */
isw_status isw_periods_parse(const char *spec, double **out_s, size_t *n, isw_err *err);

/* Fill out_s[0..n-1] with n >= 2 log-spaced (log_spaced != 0) or uniform periods from lo_s to
 * hi_s inclusive; the end points are exact. n == 1 gives lo_s. */
void isw_periods_fill(double lo_s, double hi_s, size_t n, int log_spaced, double *out_s);

/* Including this header also gives the target spectra and the scaling. */
#include "isosweep/scale.h"  /* IWYU pragma: export */
#include "isosweep/target.h" /* IWYU pragma: export */

#endif
