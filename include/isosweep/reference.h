/* reference.h - an independent high-accuracy reference integrator for one analysis
 * (MODEL.md "Numerical integration": the default method must agree "with an independent
 * high-accuracy reference to within 0.5 % and 2 mm"). It shares no integration code with
 * kernel.c: its own right-hand side (paper eqs. 1-3, 6-9 as MODEL.md states them), GSL's
 * embedded Runge-Kutta-Prince-Dormand 8(9) stepper with tight error control, its own
 * stick/slip logic (events located by bisection on re-integrated solutions) and its own peak
 * search. It is slow (tens of milliseconds per analysis): it checks the kernel, it does not
 * replace it.
 *
 * Units: t, kN, m, s; the record is raw samples acc[0..npts) at dt_s, a_g = scale_mps2 * acc. */
#ifndef ISOSWEEP_REFERENCE_H
#define ISOSWEEP_REFERENCE_H

#include <stddef.h>
#include <stdint.h>

#include "isosweep/kernel.h"
#include "isosweep/model.h"
#include "isosweep/status.h"

typedef struct isw_ref_opts {
    double tail_s;       /* longest free-vibration tail after the record, s (MODEL.md: 60) */
    double abs_tol;      /* GSL error control, absolute, on x (m) and v (m/s): 1e-12 */
    double rel_tol;      /* GSL error control, relative: 1e-11 */
    double hmax_s;       /* longest integration step, s (also never longer than dt): 0.005 */
    double event_tol_s;  /* width to which v = 0 instants are bracketed, s: 1e-12 */
    double peak_tol_s;   /* width to which interior maxima of |a_s| are bracketed, s: 1e-10 */
    unsigned max_events; /* stick/slip events per record interval before the analysis is
                            flagged ISW_FLAG_EVENTCAP (chattering): 64 */
} isw_ref_opts;

/* The defaults above. */
isw_ref_opts isw_ref_opts_default(void);

/* One analysis: parameters *p, a_g(t) = scale_mps2 * acc[k] at t = k dt_s, linear between
 * samples, then a free-vibration tail (a_g = 0) of at most o->tail_s until the structure is
 * stuck with |F_sh| <= F_f. Fills *out like isw_kernel_run does (kernel.h):
 *   peak_acc_mps2, peak_disp_m: the maxima over time, tail included, with both one-sided
 *     values at every stick/slip jump of a_s;
 *   residual_m: x at rest, or for ISW_FLAG_UNSETTLED the Aitken limit of the last three
 *     turning points (v = 0 instants);
 *   t_end_s: the time it came to rest in the tail, the record's end when it was already at
 *     rest for good there, or the end of the tail;
 *   flags: ISW_FLAG_UNSETTLED, ISW_FLAG_UPLIFT (N <= 0 reached; peaks and residual NaN),
 *     ISW_FLAG_NONFINITE (a non-finite sample, scale or response; NaN), ISW_FLAG_CLAMPED,
 *     ISW_FLAG_EVENTCAP (more than o->max_events events in one interval: the rest of that
 *     interval was integrated in slip without events; the result is doubtful);
 *   events: breakaways plus v = 0 events (stick or reversal) located;
 *   clamped: right-hand-side evaluations where the variable law was clamped at mu = 0;
 *   steps: accepted integration steps of the main integration plus stuck interval pieces
 *     (re-integrations that locate events and peaks are not counted).
 * Thread-safe (everything is allocated per call; GSL's abort-on-error handler is switched
 * off once, process-wide). Errors: ISW_ERR_RANGE (npts < 1, dt_s <= 0, bad options or
 * parameters as isw_iso_check has them, except that uplift is a flag), ISW_ERR_NOMEM;
 * per-analysis failures are flags, not errors. */
isw_status isw_reference_run(const isw_ref_opts *o, const isw_iso *p, double scale_mps2,
                             const double *acc, size_t npts, double dt_s, isw_result *out,
                             isw_err *err);

/* The reference's own force laws, exposed for the unit test that checks them against model.h
 * and finite differences: F_sh (eq. 2, returned), F_f (eq. 7 with eq. 6 or eqs. 8-9, *ff_kn),
 * N (*n_kn) and the x-derivatives dF_sh/dx (*dfsh) and dF_f/dx (*dff), kN and kN/m. Any output
 * pointer but ff_kn may be NULL. */
double isw_reference_forces(const isw_iso *p, double x_m, double *ff_kn, double *n_kn, double *dfsh,
                            double *dff);

#endif
