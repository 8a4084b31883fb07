/* reference.c - the independent reference integrator (MODEL.md "Numerical integration",
 * second criterion). It shares no code with kernel.c, and it is built differently on purpose,
 * so that a systematic mistake in one (an event rule, a force sign, a missed stick) shows up
 * as a disagreement:
 *   - forces: written here from the paper's eqs. 1-3, 6, 7 and the closed form of 8-9
 *     (MODEL.md), with their x-derivatives for the jerk of a_s;
 *   - slip phases: GSL's rk8pd (Prince-Dormand 8(9)) under error control (1e-12 abs,
 *     1e-11 rel on x and v), driven record interval by record interval, so the kinks of the
 *     piecewise-linear a_g are step boundaries, with steps of at most 5 ms;
 *   - slip-to-stick: v = 0 inside an accepted step is found from s v <= 0 at the step end
 *     or, for a v that dips through zero and back, from the minimum of s v (where x'' = 0)
 *     when s x'' goes from < 0 to > 0 over the step; the instant is bracketed by bisection to
 *     1e-12 s, each trial re-integrating from the step start under the same error control;
 *   - stick phases: x is fixed and m a_g + F_sh is linear on a record interval, so the
 *     breakaway instant is solved for exactly; stick or reverse at v = 0 by MODEL.md's rule;
 *   - peaks: |a_s| at every step end and event (both one-sided values), plus the interior
 *     extrema of a_s (zeros of its jerk, bisected to 1e-10 s) whenever they could beat the
 *     peak so far; |x| at every step end and v = 0 event.
 * Bisection is slower than the kernel's Hermite/Newton location but needs no interpolant of
 * the solution: every state it uses is an integrated one. */
#include "isosweep/reference.h"

#include <gsl/gsl_errno.h>
#include <gsl/gsl_odeiv2.h>
#include <math.h>
#include <pthread.h>
#include <string.h>

isw_ref_opts isw_ref_opts_default(void)
{
    isw_ref_opts o = {.tail_s = 60.0,
                      .abs_tol = 1e-12,
                      .rel_tol = 1e-11,
                      .hmax_s = 0.005,
                      .event_tol_s = 1e-12,
                      .peak_tol_s = 1e-10,
                      .max_events = 64};
    return o;
}

/* GSL's default error handler aborts; library code must not (frag.c does the same). */
static pthread_once_t gsl_once = PTHREAD_ONCE_INIT;
static void gsl_quiet(void)
{
    gsl_set_error_handler_off();
}

/* The isolator's constants. */
typedef struct model {
    double m, k, c, h1, h0, mg, mu0, r, vd;
    int var; /* the variable-increment law (eqs. 8-9) */
} model;

/* F_sh at x (returned), F_f, N and the x-derivatives of F_sh and F_f; *clamped set to 1 when
 * the variable law went below 0 and was clamped (MODEL.md). */
static double forces(const model *M, double x, double *ff, double *n_kn, double *dfsh, double *dff,
                     int *clamped)
{
    double len = sqrt(M->h1 * M->h1 + x * x); /* L(x) */
    double fs = M->k * (len - M->h0);         /* eq. 1: spring tension */
    double fsh = fs * x / len;                /* eq. 2: horizontal, signed like x */
    double nn = M->mg + fs * M->h1 / len;     /* eq. 3 plus the weight: the normal force */
    double ax = fabs(x), sx = (double)((x > 0.0) - (x < 0.0));
    double len3 = len * len * len;
    /* d(fs x / L)/dx = K (1 - h0/L) + K h0 x^2 / L^3 = K (1 - h0 h1^2 / L^3) */
    double dfsh_dx = M->k * (1.0 - M->h0 * M->h1 * M->h1 / len3);
    double dn_dx = M->k * M->h0 * M->h1 * x / len3; /* d(K h1 (1 - h0/L))/dx */
    double f, df;
    if (!M->var) {
        double mu = M->mu0 + M->r * ax; /* eq. 6 */
        f = mu * nn;                    /* eq. 7 */
        df = M->r * sx * nn + mu * dn_dx;
    } else {
        /* eq. 9's r in mu0 + r|x|: mu = F_sh(|x|)/N(|x|) - Vd |x| (mu0 cancels; N is even) */
        double mu = fs * ax / len / nn - M->vd * ax;
        if (mu < 0.0) {
            *clamped = 1;
            f = 0.0;
            df = 0.0;
        } else {
            f = mu * nn; /* = F_sh(|x|) - Vd |x| N */
            df = sx * dfsh_dx - M->vd * sx * nn - M->vd * ax * dn_dx;
        }
    }
    *ff = f;
    if (n_kn) *n_kn = nn;
    if (dfsh) *dfsh = dfsh_dx;
    if (dff) *dff = df;
    return fsh;
}

double isw_reference_forces(const isw_iso *p, double x_m, double *ff_kn, double *n_kn, double *dfsh,
                            double *dff)
{
    model M = {p->mass_t,   p->k_kn_m,
               p->c_kns_m,  p->h1_m,
               p->h0_m,     p->mass_t * p->g_mps2,
               p->mu0,      p->r_per_m,
               p->vd_per_m, p->law == ISW_LAW_VAR};
    int cl = 0;
    return forces(&M, x_m, ff_kn, n_kn, dfsh, dff, &cl);
}

/* The slip equation of the current phase: direction s, a_g(tau) = ag0 + slope tau in the
 * local time tau of one record interval. */
typedef struct phase {
    const model *M;
    double s, ag0, slope;
    uint32_t clamped;
    int uplift;
} phase;

/* m (x'' + a_g) = -F_sh - C v - s F_f (MODEL.md "Equations of motion"). */
static int rhs(double tau, const double y[], double dydt[], void *params)
{
    phase *P = params;
    const model *M = P->M;
    double ff, nn;
    int cl = 0;
    double fsh = forces(M, y[0], &ff, &nn, NULL, NULL, &cl);
    P->clamped += (uint32_t)cl;
    if (!(nn > 0.0)) { /* uplift: outside the model (and NaN lands here too) */
        P->uplift = nn <= 0.0;
        return GSL_EBADFUNC;
    }
    dydt[0] = y[1];
    dydt[1] = -(P->ag0 + P->slope * tau) - (fsh + M->c * y[1] + P->s * ff) / M->m;
    return isfinite(dydt[1]) ? GSL_SUCCESS : GSL_EBADFUNC;
}

typedef struct integ {
    gsl_odeiv2_step *st;
    gsl_odeiv2_control *ct;
    gsl_odeiv2_evolve *ev;
} integ;

static void integ_free(integ *I)
{
    if (I->ev) gsl_odeiv2_evolve_free(I->ev);
    if (I->ct) gsl_odeiv2_control_free(I->ct);
    if (I->st) gsl_odeiv2_step_free(I->st);
}

static int integ_alloc(integ *I, double abs_tol, double rel_tol)
{
    I->st = gsl_odeiv2_step_alloc(gsl_odeiv2_step_rk8pd, 2);
    I->ct = gsl_odeiv2_control_y_new(abs_tol, rel_tol);
    I->ev = gsl_odeiv2_evolve_alloc(2);
    return I->st && I->ct && I->ev ? 0 : -1;
}

typedef struct run {
    const isw_ref_opts *o;
    model M;
    phase P;
    gsl_odeiv2_system sys;
    integ main, probe;
    double hmax, h; /* longest step; the main integration's next step */
    /* state */
    double x, v;
    int stuck;
    int failed;   /* an integration failed (uplift or non-finite): stop */
    int settled;  /* at rest for good in the tail */
    int noevents; /* the event cap was hit: finish this interval without events */
    unsigned nev; /* events in the current interval */
    /* measures */
    double pa, pd;
    double tp[3]; /* the last three turning points */
    unsigned ntp;
    uint32_t flags, events, steps, clamped;
} run;

/* The response measures (schema.h's ISW_MEASURE_LIST) are tracked by hand, each by its own
 * rule (note_acc, note_disp, the final state): a row added to the list fails to compile here
 * and at run_measure_*, which isw_reference_run's result calls per row. */
_Static_assert(ISW_NMEASURES == 3, "a response measure the reference does not compute: extend "
                                   "run's measures, note_acc/note_disp and run_measure_*");

static void note_acc(run *R, double as)
{
    double a = fabs(as);
    if (a > R->pa || isnan(a)) R->pa = a;
}

static void note_disp(run *R, double x)
{
    double a = fabs(x);
    if (a > R->pd || isnan(a)) R->pd = a;
}

/* Forces at x for the run, counting clamps. */
static double run_forces(run *R, double x, double *ff, double *dfsh, double *dff)
{
    int cl = 0;
    double nn;
    double fsh = forces(&R->M, x, ff, &nn, dfsh, dff, &cl);
    if (cl) {
        R->clamped++;
        R->flags |= ISW_FLAG_CLAMPED;
    }
    if (!(nn > 0.0)) {
        R->failed = 1;
        R->flags |= nn <= 0.0 ? ISW_FLAG_UPLIFT : ISW_FLAG_NONFINITE;
    }
    return fsh;
}

/* x'' of the current slip phase at (tau, y). */
static double xdd(run *R, double tau, const double y[2])
{
    double d[2];
    if (rhs(tau, y, d, &R->P) != GSL_SUCCESS) return NAN;
    return d[1];
}

/* Absolute acceleration while slipping: a_s = -(F_sh + C v + s F_f) / m. */
static double slip_as(run *R, const double y[2])
{
    double ff;
    double fsh = run_forces(R, y[0], &ff, NULL, NULL);
    return -(fsh + R->M.c * y[1] + R->P.s * ff) / R->M.m;
}

/* Jerk of a_s while slipping: -(F_sh' v + C x'' + s F_f' v) / m (a_g drops out of a_s). */
static double slip_jerk(run *R, double tau, const double y[2])
{
    double ff, dfsh, dff;
    run_forces(R, y[0], &ff, &dfsh, &dff);
    return -(dfsh * y[1] + R->M.c * xdd(R, tau, y) + R->P.s * dff * y[1]) / R->M.m;
}

/* y(tau) from y0 at tau0 under the same error control (a fresh evolution). Returns 0, or
 * -1 with R->failed set. */
static int probe(run *R, double tau0, const double y0[2], double tau, double y[2])
{
    y[0] = y0[0];
    y[1] = y0[1];
    if (!(tau > tau0)) return 0;
    gsl_odeiv2_evolve_reset(R->probe.ev);
    double t = tau0, h = tau - tau0 < R->hmax ? tau - tau0 : R->hmax;
    for (int it = 0; t < tau; it++) {
        int st =
            gsl_odeiv2_evolve_apply(R->probe.ev, R->probe.ct, R->probe.st, &R->sys, &t, tau, &h, y);
        if (st != GSL_SUCCESS || it > 100000) {
            R->failed = 1;
            R->flags |= R->P.uplift ? ISW_FLAG_UPLIFT : ISW_FLAG_NONFINITE;
            return -1;
        }
        if (h > R->hmax) h = R->hmax;
    }
    return 0;
}

typedef enum probe_fn { FN_SV, FN_SXDD, FN_JERK } probe_fn;

static double fn_value(run *R, probe_fn f, double tau, const double y[2])
{
    switch (f) {
    case FN_SV:
        return R->P.s * y[1];
    case FN_SXDD:
        return R->P.s * xdd(R, tau, y);
    default:
        return slip_jerk(R, tau, y);
    }
}

/* Bisect [lo, hi] (states integrated from (tau0, y0)) for a sign change of f: f(lo) has the
 * sign sgn_lo (> 0 or < 0; for FN_SV lo may be the slip start, where v = 0), f(hi) does not.
 * Returns the hi end (where f has left sgn_lo) with its state in yhi. While bisecting
 * FN_JERK, every trial's |a_s| is a peak candidate. */
static double bisect(run *R, probe_fn f, double tau0, const double y0[2], double lo, double hi,
                     double sgn_lo, double tol, double yhi[2])
{
    double ym[2];
    while (hi - lo > tol && !R->failed) {
        double mid = 0.5 * (lo + hi);
        if (!(mid > lo && mid < hi)) break;
        if (probe(R, tau0, y0, mid, ym) != 0) break;
        if (f == FN_JERK) note_acc(R, slip_as(R, ym));
        if (sgn_lo * fn_value(R, f, mid, ym) > 0.0) {
            lo = mid;
        } else {
            hi = mid;
            yhi[0] = ym[0];
            yhi[1] = ym[1];
        }
    }
    return hi;
}

/* Peaks of |a_s| over a slip piece from (ta, y0) to (tb, y1): the end, and the interior
 * extremum of a_s (a zero of its jerk) when the jerk changes sign and a bound says it could
 * beat the peak so far. Within one record interval a_g is linear and the forces change slowly
 * (periods of seconds), so the jerk changes sign at most once in a piece of <= 5 ms. */
static void slip_peaks(run *R, double ta, const double y0[2], double tb, const double y1[2])
{
    double as0 = slip_as(R, y0), as1 = slip_as(R, y1);
    note_acc(R, as1);
    double j0 = slip_jerk(R, ta, y0), j1 = slip_jerk(R, tb, y1);
    if (!(j0 * j1 < 0.0)) return;
    double amax = fabs(as0) > fabs(as1) ? fabs(as0) : fabs(as1);
    double jmax = fabs(j0) > fabs(j1) ? fabs(j0) : fabs(j1);
    /* with a monotone jerk the overshoot past the ends is at most (tb - ta) jmax / 2 */
    if (amax + 2.0 * (tb - ta) * jmax <= R->pa) return;
    double yh[2] = {y1[0], y1[1]};
    double th = bisect(R, FN_JERK, ta, y0, ta, tb, j0 > 0.0 ? 1.0 : -1.0, R->o->peak_tol_s, yh);
    (void)th;
    note_acc(R, slip_as(R, yh));
}

static void turning_point(run *R)
{
    R->tp[0] = R->tp[1];
    R->tp[1] = R->tp[2];
    R->tp[2] = R->x;
    R->ntp++;
}

static void count_event(run *R)
{
    R->events++;
    if (++R->nev > R->o->max_events) {
        R->flags |= ISW_FLAG_EVENTCAP;
        R->noevents = 1;
    }
}

/* v has reached 0 at tau (the end of a slip): MODEL.md's rule, stick when |D| <= F_f with
 * D = -(m a_g + F_sh), else reverse at once into the direction of D. */
static void at_rest(run *R, double tau)
{
    double ff;
    double fsh = run_forces(R, R->x, &ff, NULL, NULL);
    double ag = R->P.ag0 + R->P.slope * tau;
    note_acc(R, -(fsh + R->P.s * ff) / R->M.m); /* just before: still slipping */
    note_disp(R, R->x);
    turning_point(R);
    count_event(R);
    double d = -(R->M.m * ag + fsh);
    if (fabs(d) <= ff) {
        R->stuck = 1;
        note_acc(R, ag);
    } else {
        R->P.s = d > 0.0 ? 1.0 : -1.0;
        note_acc(R, -(fsh + R->P.s * ff) / R->M.m);
    }
}

/* One accepted step of the slip from *tau towards len; handles a v = 0 event inside it.
 * Returns 1 when an event ended the piece, 0 otherwise (or on failure, with R->failed). */
static int slip_step(run *R, double len, double *tau)
{
    double ta = *tau, y0[2] = {R->x, R->v}, y[2] = {R->x, R->v};
    if (R->h > R->hmax) R->h = R->hmax;
    int st =
        gsl_odeiv2_evolve_apply(R->main.ev, R->main.ct, R->main.st, &R->sys, tau, len, &R->h, y);
    if (st != GSL_SUCCESS || !isfinite(y[0]) || !isfinite(y[1])) {
        R->failed = 1;
        R->flags |= R->P.uplift ? ISW_FLAG_UPLIFT : ISW_FLAG_NONFINITE;
        return 0;
    }
    R->steps++;
    double tb = *tau, s = R->P.s;
    double tz = -1.0, yz[2] = {y[0], y[1]};
    if (!R->noevents) {
        double sv0 = s * y0[1], sv1 = s * y[1];
        if (sv1 <= 0.0) {
            tz = tb; /* s v has reached 0 by the step end */
        } else if (sv0 > 0.0) {
            /* The dip trap (MODEL.md): s v can go through 0 and back inside the step. Its
             * minimum is where s x'' goes from < 0 to > 0; a slip that started at rest
             * (sv0 = 0) is excluded, so its start is never taken for a crossing. */
            double sa0 = s * xdd(R, ta, y0), sa1 = s * xdd(R, tb, y);
            if (sa0 < 0.0 && sa1 > 0.0) {
                double ym[2] = {y[0], y[1]};
                double tm = bisect(R, FN_SXDD, ta, y0, ta, tb, -1.0, R->o->event_tol_s, ym);
                if (!R->failed && s * ym[1] <= 0.0) {
                    tz = tm;
                    yz[0] = ym[0];
                    yz[1] = ym[1];
                }
            }
        }
    }
    if (R->failed) return 0;
    if (tz < 0.0) {
        slip_peaks(R, ta, y0, tb, y);
        R->x = y[0];
        R->v = y[1];
        note_disp(R, R->x);
        return 0;
    }
    /* the first zero of s v in (ta, tz]: s v > 0 before it (or the slip start, at rest) */
    tz = bisect(R, FN_SV, ta, y0, ta, tz, 1.0, R->o->event_tol_s, yz);
    if (R->failed) return 0;
    double yzv[2] = {yz[0], 0.0};
    slip_peaks(R, ta, y0, tz, yzv);
    R->x = yz[0];
    R->v = 0.0;
    *tau = tz;
    gsl_odeiv2_evolve_reset(R->main.ev);
    at_rest(R, tz);
    return 1;
}

/* Start a slip at tau from rest in the direction of d = -(m a_g + F_sh). */
static void breakaway(run *R, double d)
{
    double ff;
    double fsh = run_forces(R, R->x, &ff, NULL, NULL);
    R->stuck = 0;
    R->v = 0.0;
    R->P.s = d > 0.0 ? 1.0 : -1.0;
    /* a_s is continuous at a threshold crossing; after the jump of a_g at the record's end
     * it jumps: both sides count */
    note_acc(R, -(fsh + R->P.s * ff) / R->M.m);
    gsl_odeiv2_evolve_reset(R->main.ev);
    count_event(R);
}

/* One record interval of length len with a_g linear from ag0 to ag1 (the tail: both 0). In
 * the tail, returns as soon as the structure is at rest for good (*t_rest = tau). */
static void interval(run *R, double len, double ag0, double ag1, int tail, double *t_rest)
{
    double tau = 0.0;
    R->P.ag0 = ag0;
    R->P.slope = (ag1 - ag0) / len;
    R->nev = 0;
    R->noevents = 0;
    gsl_odeiv2_evolve_reset(R->main.ev); /* a_g has a kink here: no step spans it */
    R->h = R->hmax; /* a short final step of the last interval must not hold the next back */
    while (tau < len && !R->failed) {
        if (R->stuck) {
            double ff;
            double fsh = run_forces(R, R->x, &ff, NULL, NULL);
            if (R->failed) return;
            if (tail && fabs(fsh) <= ff) {
                R->settled = 1;
                *t_rest = tau;
                return;
            }
            double ua = R->M.m * (ag0 + R->P.slope * tau) + fsh, ub = R->M.m * ag1 + fsh;
            double tb;
            if (fabs(ua) > ff) {
                tb = tau; /* a jump of a_g (the record's end) */
            } else if (fabs(ub) <= ff || R->noevents) {
                R->steps++;
                note_acc(R, ag1);
                return; /* stuck to the interval's end (u is linear: in between too) */
            } else {
                /* u = m a_g + F_sh is linear in tau: it leaves [-F_f, F_f] exactly here */
                double lim = ub > ff ? ff : -ff;
                tb = tau + (len - tau) * ((lim - ua) / (ub - ua));
                if (!(tb < len)) {
                    R->steps++;
                    note_acc(R, ag1);
                    return; /* rounding: the next interval breaks away at its start */
                }
                if (tb < tau) tb = tau;
            }
            R->steps++;
            tau = tb;
            double ag = ag0 + R->P.slope * tau;
            /* at a threshold crossing a_s = a_g is continuous; after a jump of a_g (the
             * record's first sample, its end) the stuck side was never a response */
            if (!(fabs(ua) > ff)) note_acc(R, ag);
            breakaway(R, -(R->M.m * ag + fsh));
            continue;
        }
        int ev = slip_step(R, len, &tau);
        if (ev && tail && R->stuck) {
            /* at rest in the tail: stuck with |D| = |F_sh| <= F_f, for good */
            R->settled = 1;
            *t_rest = tau;
            return;
        }
    }
}

/* Aitken's delta-squared limit of the last three turning points (MODEL.md); with fewer,
 * the mean of two or the current position. The limit of a decaying oscillation lies between
 * its last two turning points; outside them the estimate is not trusted. */
static double aitken(const run *R)
{
    if (R->ntp < 2) return R->x;
    double x0 = R->tp[0], x1 = R->tp[1], x2 = R->tp[2], mean = 0.5 * (x1 + x2);
    if (R->ntp < 3) return mean;
    double den = x2 - 2.0 * x1 + x0;
    if (den == 0.0) return mean;
    double lim = x2 - (x2 - x1) * (x2 - x1) / den;
    double lo = x1 < x2 ? x1 : x2, hi = x1 < x2 ? x2 : x1;
    return isfinite(lim) && lim >= lo && lim <= hi ? lim : mean;
}

static void failed_result(isw_result *out, uint32_t flags)
{
    memset(out, 0, sizeof *out);
#define ISW_X_(id, key, name, unit, field, ...) out->field = NAN;
    ISW_MEASURE_LIST(ISW_X_)
#undef ISW_X_
    out->flags = flags;
}

/* isw_iso_check's checks but the uplift one: the case parameters of schema.h's list (> 0 where
 * the list says so, else >= 0), g > 0 and a law of the law table. Uplift is a per-analysis
 * failure (a flag, as in the kernel), found here by the integration itself (N <= 0 at any
 * evaluated state). */
static isw_status check_iso(const isw_iso *p, isw_err *err)
{
    for (int i = 0; i <= ISW_NISO_PARAMS; i++) {
        int last = i == ISW_NISO_PARAMS, strict = last || isw_iso_param_positive(i);
        double v = last ? p->g_mps2 : isw_iso_param_get(p, i);
        if (!isfinite(v) || (strict ? !(v > 0.0) : !(v >= 0.0)))
            return isw_err_set(err, ISW_ERR_RANGE, "reference: %s = %g must be %s 0",
                               last ? "g" : isw_iso_param_key(i), v, strict ? ">" : ">=");
    }
    if ((int)p->law < 0 || (int)p->law >= ISW_NLAWS)
        return isw_err_set(err, ISW_ERR_RANGE, "reference: unknown friction law %d", (int)p->law);
    return ISW_OK;
}

static isw_status check_opts(const isw_ref_opts *o, isw_err *err)
{
    if (!(o->tail_s >= 0.0) || !isfinite(o->tail_s))
        return isw_err_set(err, ISW_ERR_RANGE, "reference: tail %g s must be >= 0", o->tail_s);
    if (!(o->abs_tol > 0.0) || !(o->rel_tol >= 0.0) || !(o->hmax_s > 0.0) ||
        !(o->event_tol_s > 0.0) || !(o->peak_tol_s > 0.0) || o->max_events < 1)
        return isw_err_set(err, ISW_ERR_RANGE,
                           "reference: tolerances, step limit and event cap must be > 0");
    return ISW_OK;
}

/* Measure ISW_MEASURE_<id> of a run that is over: one function per row of ISW_MEASURE_LIST. */
static double run_measure_ACC(const run *R)
{
    return R->pa;
}

static double run_measure_DISP(const run *R)
{
    return R->pd;
}

static double run_measure_RESID(const run *R)
{
    return R->settled ? R->x : aitken(R);
}

/* The result of a run that is over, at t_end: its measures, or a failed result. */
static void run_result(run *R, double t_end, isw_result *out)
{
    R->flags |= R->P.uplift ? ISW_FLAG_UPLIFT : 0;
    if (R->clamped || R->P.clamped) R->flags |= ISW_FLAG_CLAMPED;
    if (R->failed || (R->flags & ISW_FLAG_FAILED)) {
        failed_result(out, R->flags & ISW_FLAG_FAILED ? R->flags : R->flags | ISW_FLAG_NONFINITE);
        return;
    }
    if (!R->settled) R->flags |= ISW_FLAG_UNSETTLED;
    int all_finite = 1;
#define ISW_X_(id, key, name, unit, field, ...)                                                    \
    out->field = run_measure_##id(R);                                                              \
    all_finite &= isfinite(out->field) != 0;
    ISW_MEASURE_LIST(ISW_X_)
#undef ISW_X_
    out->t_end_s = t_end;
    if (!all_finite) {
        failed_result(out, R->flags | ISW_FLAG_NONFINITE);
        return;
    }
    out->flags = R->flags;
    out->events = R->events;
    out->clamped = R->clamped + R->P.clamped;
    out->steps = R->steps;
}

isw_status isw_reference_run(const isw_ref_opts *o, const isw_iso *p, double scale_mps2,
                             const double *acc, size_t npts, double dt_s, isw_result *out,
                             isw_err *err)
{
    ISW_ASSERT(o && p && out && (npts == 0 || acc));
    if (npts < 1) return isw_err_set(err, ISW_ERR_RANGE, "reference: empty record");
    if (!(dt_s > 0.0) || !isfinite(dt_s))
        return isw_err_set(err, ISW_ERR_RANGE, "reference: time step %g must be > 0", dt_s);
    isw_status st = check_opts(o, err);
    if (st == ISW_OK) st = check_iso(p, err);
    if (st != ISW_OK) return st;
    pthread_once(&gsl_once, gsl_quiet);

    int finite = isfinite(scale_mps2);
    for (size_t i = 0; i < npts && finite; i++)
        finite = isfinite(acc[i]);
    if (!finite) {
        failed_result(out, ISW_FLAG_NONFINITE);
        return ISW_OK;
    }

    run R;
    memset(&R, 0, sizeof R);
    R.o = o;
    R.M = (model){p->mass_t,   p->k_kn_m,
                  p->c_kns_m,  p->h1_m,
                  p->h0_m,     p->mass_t * p->g_mps2,
                  p->mu0,      p->r_per_m,
                  p->vd_per_m, p->law == ISW_LAW_VAR};
    R.P.M = &R.M;
    R.P.s = 1.0;
    R.sys = (gsl_odeiv2_system){rhs, NULL, 2, &R.P};
    R.hmax = o->hmax_s < dt_s ? o->hmax_s : dt_s;
    R.h = 0.1 * R.hmax;
    if (integ_alloc(&R.main, o->abs_tol, o->rel_tol) != 0 ||
        integ_alloc(&R.probe, o->abs_tol, o->rel_tol) != 0) {
        integ_free(&R.main);
        integ_free(&R.probe);
        return isw_err_set(err, ISW_ERR_NOMEM, "reference: out of memory (GSL integrator)");
    }

    /* initial state: x = 0, v = 0, stuck (the shear key has failed at t = 0), the ground at
     * rest before t = 0. a_g jumps to its first sample at t = 0: the structure moves with it,
     * and a_s = a_g(0) is a response, only if friction holds that jump (F_sh(0) = 0);
     * otherwise the first interval breaks away at t = 0 and counts only the slip side. */
    R.stuck = 1;
    double ff0;
    run_forces(&R, 0.0, &ff0, NULL, NULL); /* N(0) > 0, or uplift */
    double ag_first = scale_mps2 * acc[0];
    if (fabs(R.M.m * ag_first) <= ff0) note_acc(&R, ag_first);
    for (size_t k = 0; k + 1 < npts && !R.failed; k++)
        interval(&R, dt_s, scale_mps2 * acc[k], scale_mps2 * acc[k + 1], 0, NULL);

    /* free-vibration tail, a_g = 0, in intervals of dt_s (a stuck a_s jumps to 0 with a_g;
     * the sample before the jump is already counted) */
    double t_rec = (double)(npts - 1) * dt_s, t_end = t_rec;
    if (!R.failed && R.stuck) {
        double ff;
        double fsh = run_forces(&R, R.x, &ff, NULL, NULL);
        R.settled = fabs(fsh) <= ff;
    }
    size_t ntail = (size_t)ceil(o->tail_s / dt_s - 1e-9);
    for (size_t j = 0; j < ntail && !R.settled && !R.failed; j++) {
        double t_rest = 0.0;
        interval(&R, dt_s, 0.0, 0.0, 1, &t_rest);
        t_end = t_rec + (double)j * dt_s + (R.settled ? t_rest : dt_s);
    }
    run_result(&R, t_end, out);
    integ_free(&R.main);
    integ_free(&R.probe);
    return ISW_OK;
}
