/* kernel.c - the stick-slip integrator (MODEL.md "Equations of motion" and "Numerical
 * integration"; paper Section 4 with one sign convention).
 *
 * Why this method. Between stick/slip events the slip equation
 *     x'' = -a_g(t) - (F_sh(x) + C v + s F_f(x)) / m,   s = sign(v) fixed,
 * is smooth (a_g is linear inside a record interval), so a fourth-order step at the record
 * step is accurate to O(h^4) on it: the two-point Hermite scheme (herm_eval), which evaluates
 * the forces and their x-derivative once per step where classical RK4 evaluates the forces
 * four times and the jerk once. All the
 * difficulty is at the events, and there the method is exact or locally high order instead of
 * rounding to the next sample:
 *   - breakaway: while stuck x is fixed and m a_g(t) + F_sh(x) is linear in t, so the instant
 *     it leaves [-F_f, F_f] is solved for exactly;
 *   - slip-to-stick: v(t) over a step is the cubic Hermite of (v, x'') at the step ends; its
 *     Bernstein control points prove "no zero" cheaply, otherwise the first zero is bracketed
 *     on monotone pieces (this catches a v that dips through zero and back inside one step)
 *     and found by safeguarded Newton; the state there comes from the step's cubic Hermite of
 *     x, O(h^4) like the step itself. A slip that starts at v = 0 has its root at the start
 *     divided out, so it is never taken for a new crossing.
 *   - peaks: |x| peaks only at v = 0, i.e. at located events; |a_s| is also checked at the
 *     interior extrema of its cubic Hermite (values and jerks at the step ends), and both
 *     one-sided values at every stick/slip jump of a_s are included.
 * An exact piecewise solution is not available (F_sh and F_f are nonlinear in x), and
 * uniform sub-stepping would pay everywhere for accuracy needed only at events.
 *
 * The paper's explicit scheme (ISW_METHOD_PAPER) is kept beside it to show its error.
 * Nothing here prints or touches global state; isw_kernel_run allocates one group of lanes
 * (about 0.3 MB) per call. */
#include "isosweep/kernel.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#define MAX_EVENTS_PER_STEP 16
/* The batched fallback (kernel_vec.inc): passes of step_event's loop it runs in SIMD before
 * handing a lane to the scalar code, and the fewest fallback lanes it is used for. */
#ifndef BATCH_SEGMENTS
#define BATCH_SEGMENTS 4
#endif
#ifndef BATCH_MIN
#define BATCH_MIN 2
#endif
/* Whether ISW_METHOD_EVENT32's peak-only lanes take peak_lanes_f (1) or the float batch (0, as
 * tests compare; the same bits). */
#ifndef PEAK32_ON
#define PEAK32_ON 1
#endif

/* A developer's profile of the SIMD step (cmake -DISW_KPROF=ON; never in a release build):
 * time-stamp counts between marks in vstep, summed per part of the step, with counts of the
 * work each part did, printed to stderr when the program exits. This is where the time of the
 * real pipeline goes, per chunk and per fallback lane, without a profiler (this project's
 * development machine has no hardware counters). The one exception to "nothing here prints
 * or touches global state": per-thread sums, added into global atomics at the end of each
 * isw_kernel_run. The marks cost about 2 % of a run (README). The time-stamp counter does not
 * wait for earlier instructions to finish, so a part's figure is approximate at its edges: the
 * processor overlaps the end of one part with the start of the next. */
#ifdef ISW_KPROF
#include <stdatomic.h>
#include <stdio.h>
#include <time.h>
#if defined(__x86_64__) || defined(__i386__)
#include <x86intrin.h>
#define KPROF_NOW() __rdtsc()
#define KPROF_UNIT "TSC ticks"
#else
static inline unsigned long long kprof_ns(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (unsigned long long)ts.tv_sec * 1000000000ull + (unsigned long long)ts.tv_nsec;
}
#define KPROF_NOW() kprof_ns()
#define KPROF_UNIT "ns"
#endif
/* the parts of vstep, in its order, and what each counts */
#define KPROF_PARTS(X)                                                                             \
    X(SCAN, "chunk scan", "group-steps")                                                           \
    X(PREDICT, "predictor, 1/L", "slipping chunks")                                                \
    X(STEP, "forces, corrector", "slipping chunks")                                                \
    X(SLIP, "tests, commit", "slipping chunks")                                                    \
    X(KINK, "kink_commit", "calls")                                                                \
    X(PEAK, "peak_lanes", "lanes")                                                                 \
    X(HELD, "stuck lanes", "stuck chunks")                                                         \
    X(REST, "retire_at_rest", "passes")                                                            \
    X(BREAK, "break_lanes", "breakaway chunks")                                                    \
    X(FBLIST, "fallback list", "fallback lanes")                                                   \
    X(BGATHER, "batch's gather", "lanes in batches")                                               \
    X(BATCH, "batch's passes", "lanes in batches")                                                 \
    X(NEWTON, "batch's Newton", "iterations")                                                      \
    X(BSCATTER, "batch's scatter", "lanes in batches")                                             \
    X(SCALAR, "scalar fallback", "lanes")                                                          \
    X(SCALE, "a_g of the lanes", "group-steps")
enum {
#define X_(id, name, unit) KP_##id,
    KPROF_PARTS(X_)
#undef X_
        KP_N
};
static _Thread_local unsigned long long kp_t[KP_N], kp_n[KP_N], kp_last;
static _Atomic unsigned long long kp_tsum[KP_N], kp_nsum[KP_N];
#define KPROF_START() (kp_last = KPROF_NOW())
/* the time since the last mark goes to part id, which did n units of its work */
#define KPROF_MARK(id, n)                                                                          \
    do {                                                                                           \
        unsigned long long now_ = KPROF_NOW();                                                     \
        kp_t[KP_##id] += now_ - kp_last;                                                           \
        kp_n[KP_##id] += (unsigned long long)(n);                                                  \
        kp_last = now_;                                                                            \
    } while (0)
static void kprof_flush(void)
{
    for (int k = 0; k < KP_N; k++) {
        atomic_fetch_add(&kp_tsum[k], kp_t[k]);
        atomic_fetch_add(&kp_nsum[k], kp_n[k]);
        kp_t[k] = kp_n[k] = 0;
    }
}
__attribute__((destructor)) static void kprof_report(void)
{
    static const char *const name[] = {
#define X_(id, nm, unit) nm,
        KPROF_PARTS(X_)
#undef X_
    };
    static const char *const unit[] = {
#define X_(id, nm, u) u,
        KPROF_PARTS(X_)
#undef X_
    };
    unsigned long long tot = 0;
    for (int k = 0; k < KP_N; k++)
        tot += kp_tsum[k];
    if (!tot) return;
    fprintf(stderr, "isosweep kprof: the SIMD step, %llu %s in all\n", tot, KPROF_UNIT);
    for (int k = 0; k < KP_N; k++) {
        unsigned long long t = kp_tsum[k], n = kp_nsum[k];
        fprintf(stderr, "  %-16s %5.1f %%  %12llu %-17s %8.1f per unit\n", name[k],
                100.0 * (double)t / (double)tot, n, unit[k], n ? (double)t / (double)n : 0.0);
    }
}
#else
#define KPROF_START() ((void)0)
#define KPROF_MARK(id, n) ((void)(n))
#define kprof_flush() ((void)0)
#endif

/* The pure step functions must inline into the SIMD loops for them to vectorize. */
#define ISW_PURE_INLINE static inline __attribute__((always_inline))

isw_kopts isw_kopts_default(void)
{
    isw_kopts o = {
        .method = ISW_METHOD_EVENT, .path = ISW_KPATH_AUTO, .substeps = 1, .tail_s = 60.0};
    return o;
}

static const char *const kpath_names[] = {"auto", "scalar", "generic", "avx2", "avx512"};

int isw_kpath_parse(const char *name)
{
    for (int i = 0; i < 5; i++)
        if (strcmp(name, kpath_names[i]) == 0) return i;
    return -1;
}

const char *isw_kpath_name(isw_kpath p)
{
    return (unsigned)p < 5 ? kpath_names[p] : "unknown";
}

int isw_kpath_available(isw_kpath p)
{
    switch (p) {
    case ISW_KPATH_AUTO:
    case ISW_KPATH_SCALAR:
    case ISW_KPATH_GENERIC:
        return 1;
#if defined(__x86_64__) && defined(__GNUC__)
    case ISW_KPATH_AVX2:
        return __builtin_cpu_supports("avx2");
    case ISW_KPATH_AVX512:
        return __builtin_cpu_supports("avx512f") && __builtin_cpu_supports("avx512dq");
#endif
    default:
        return 0;
    }
}

isw_kpath isw_kpath_resolve(isw_kpath p)
{
    if (p != ISW_KPATH_AUTO) return p;
    if (isw_kpath_available(ISW_KPATH_AVX512)) return ISW_KPATH_AVX512;
    if (isw_kpath_available(ISW_KPATH_AVX2)) return ISW_KPATH_AVX2;
    return ISW_KPATH_GENERIC;
}

const char *isw_kernel_flag_name(int i)
{
    static const char *const names[] = {"unsettled", "uplift", "clamped", "nonfinite", "eventcap"};
    _Static_assert(sizeof names / sizeof names[0] == ISW_NFLAGS, "a flag without a name");
    _Static_assert(ISW_FLAG_EVENTCAP == 1u << (ISW_NFLAGS - 1), "flags and ISW_NFLAGS differ");
    return i >= 0 && i < ISW_NFLAGS ? names[i] : NULL;
}

/* In isw_method order. */
static const char *const method_names[] = {"event", "paper", "event32", "abs1",
                                           "abs2",  "abs3",  "abs4"};
_Static_assert(sizeof method_names / sizeof method_names[0] == ISW_NMETHODS,
               "a method without a name");

int isw_method_parse(const char *name)
{
    for (int m = 0; m < ISW_NMETHODS; m++)
        if (strcmp(name, method_names[m]) == 0) return m;
    return -1;
}

const char *isw_method_name(isw_method m)
{
    return (unsigned)m < ISW_NMETHODS ? method_names[m] : "event";
}

/* Per-analysis constants and state. */
typedef struct lane {
    /* constants */
    double inv_m, m, k, c, h1, h0, mg, mu0, r, vd, scale;
    int law;
    /* the force laws' constants as the pure functions take them (lane_force_consts) */
    double h1sq, kh0, kh0h1, kh0h1sq, f0, f1;
    /* state */
    double t, x, v, acc;  /* acc: x'' in the current slip, at t */
    double s;             /* slip direction while slipping (+1/-1) */
    double fsh_st, ff_st; /* F_sh and F_f at the stuck position (x is fixed while stuck) */
    double jerk;          /* d a_s/dt at t while slipping, valid when jerk_ok */
    int jerk_ok;
    int stuck;
    int in_tail;
    int paper;
    /* measures */
    double pa, pd;
    double tp[3]; /* the last three turning points (v = 0 events) */
    int ntp;
    uint32_t flags, events, clamped, steps;
    /* history */
    isw_hist_fn fn;
    void *user;
} lane;

/* The response measures (schema.h's ISW_MEASURE_LIST) are computed by hand: each has its own
 * mathematics, so no loop over the list can track a new one. The peak of |a_s| is searched
 * inside every slip step (the interior extrema of its cubic Hermite, kink_peak at x = 0) and
 * at every stick/slip jump; |x| peaks only where v = 0, so it is taken at step ends and events;
 * the residual is the final state or the turning points' Aitken limit. A row added to the list
 * fails to compile (KERNEL_MEASURES) at each place that must then compute it: the running
 * peaks of the lane, the group and the batch (kernel.c: lane, vbatch, vgroup) and their copies
 * (vgroup_to_lane, vgroup_from_lane, vgroup_set, lanes_to_double, lanes_to_float), the scalar
 * commits (step_event_from, at_rest_event, step_paper), the SIMD commits (slip_chunk in
 * kernel_stages.inc, for both precisions; kink_commit, retire_at_rest in
 * kernel.c; break_lanes in kernel_break.inc and the batch's gather, commit and scatter in
 * kernel_batch.inc, for both precisions), the abs methods' span_step (kernel_span.inc),
 * rigid_result and the result itself (lane_measure_*, which finish calls per row;
 * failed_result iterates the list). reference.c has its own check. */
#define KERNEL_MEASURES(place)                                                                     \
    _Static_assert(ISW_NMEASURES == 3,                                                             \
                   "a response measure the kernel does not compute: extend " place)
KERNEL_MEASURES("lane's measures");

/* Constant factors as products: a division costs several multiplications' time, and
 * x * (1.0 / 3.0) is one multiply. */
#define ONE_THIRD (1.0 / 3.0)
#define ONE_SIXTH (1.0 / 6.0)
#define ONE_TWELFTH (1.0 / 12.0)

/* The slip step's pure functions (kernel_real.inc) and the events' (kernel_events.inc): in
 * double for the event method, and in float, named *_f, for ISW_METHOD_EVENT32's common step
 * and its batched fallback. */
#define R double
#define RN(name) name
#define K(c) (c)
#define RFABS fabs
#define RSQRT sqrt
#define RTINY 1e-300
#include "kernel_real.inc"
/* (after kernel_real.inc, whose functions it calls) */
#include "kernel_events.inc"
#undef R
#undef RN
#undef K
#undef RFABS
#undef RSQRT
#undef RTINY
#define R float
#define RN(name) name##_f
#define K(c) ((float)(c))
#define RFABS fabsf
#define RSQRT sqrtf
#define RTINY 1e-30f
#include "kernel_real.inc"
/* (the same) */
#include "kernel_events.inc"
#undef R
#undef RN
#undef K
#undef RFABS
#undef RSQRT
#undef RTINY

/* Does friction hold the record's first sample ag (the jump of a_g from rest at t = 0) with
 * the structure at rest at x = 0 (fsh, ff its forces there)? Only then does it move with the
 * ground at t = 0, so that |a_g(0)| is a peak of |a_s|; otherwise it slips from t = 0 and the
 * stuck side of the jump was never a response (MODEL.md "Initial state"). */
ISW_PURE_INLINE int holds_first(double m, double fsh, double ff, double ag)
{
    return fabs(m * ag + fsh) <= ff;
}

/* The force laws' per-analysis constants, folded so that a force evaluation costs few
 * multiplications: K h0, K h0 h1 and K h0 h1^2, and the friction law as one expression
 * (f0 + f1 |x|) N + [var] |x| F_sh / x, which is eq. 6, (mu0 + r |x|) N, with f0 = mu0,
 * f1 = r, and the closed form of eqs. 8-9, F_sh(|x|) - Vd |x| N, with f0 = 0, f1 = -Vd. */
#define FORCE_P(L)                                                                                 \
    (L)->k, (L)->h1, (L)->h1sq, (L)->kh0, (L)->kh0h1, (L)->kh0h1sq, (L)->mg, (L)->f0, (L)->f1,     \
        (L)->law

static inline void forces(lane *L, double x, double *fsh, double *ff)
{
    int cl;
    *fsh = force_eval(FORCE_P(L), x, ff, &cl);
    if (cl) {
        L->clamped++;
        L->flags |= ISW_FLAG_CLAMPED;
    }
}

static inline void count_clamps(lane *L, int n)
{
    if (n) {
        L->clamped += (uint32_t)n;
        L->flags |= ISW_FLAG_CLAMPED;
    }
}

static inline double slip_acc(lane *L, double ag, double x, double v, double s)
{
    int n = 0;
    double a = acc_eval(FORCE_P(L), L->c, L->inv_m, ag, x, v, s, &n);
    count_clamps(L, n);
    return a;
}

static inline double slip_jerk(const lane *L, double x, double v, double acc, double s)
{
    if (v == 0.0) /* (jerk_at's value, without evaluating the forces) */
        return -(L->c * acc) * L->inv_m;
    return jerk_at(FORCE_P(L), L->c, L->inv_m, x, v, acc, s);
}

static inline void herm(lane *L, double x0, double v0, double a0, double j0, double ag0, double ag1,
                        double h, double s, double *x1, double *v1, double *a1, double *j1)
{
    int n = 0;
    herm_eval(FORCE_P(L), L->c, L->inv_m, x0, v0, a0, j0, ag0, ag1, h, s, x1, v1, a1, j1, &n);
    count_clamps(L, n);
}

/* Cubic p(u) = c0 + c1 u + c2 u^2 + c3 u^3 on u in [0, 1]. */
static inline double cubic(const double c[4], double u)
{
    return c[0] + u * (c[1] + u * (c[2] + u * c[3]));
}

static inline void hermite(double p0, double d0, double p1, double d1, double c[4])
{
    cub4 h = hermite4(p0, d0, p1, d1);
    c[0] = h.c0;
    c[1] = h.c1;
    c[2] = h.c2;
    c[3] = h.c3;
}

/* q'(u) of the cubic. */
static inline double dcubic(const double c[4], double u)
{
    return c[1] + u * (2.0 * c[2] + u * (3.0 * c[3]));
}

/* The root search's constants (first_root, and the batch's Newton in kernel_vec.inc): the
 * bracket's width at which it stops, and the Newton step below which the next iterate probes
 * across the root by ROOT_PROBE so that the bracket closes (Newton converges from one side). */
#ifndef ROOT_TOL
#define ROOT_TOL 1e-10
#define ROOT_NEAR 3e-11
#define ROOT_PROBE 4e-11
#endif
/* ...and the float batch's (kernel_batch.inc): the same ratios, at 1e-6 of a step, about 17
 * float steps of u near 1, so that the probe still crosses the root after rounding */
#ifndef ROOT_TOL_f
#define ROOT_TOL_f 1e-6f
#define ROOT_NEAR_f 3e-7f
#define ROOT_PROBE_f 4e-7f
#endif

/* First u in (0, 1] where s * q(u) <= 0, for a cubic q with s*q > 0 just after 0; returns -1
 * when there is none. q's monotone pieces are bracketed; on the first piece with a sign change
 * safeguarded Newton (quadratic, a few iterations) closes the bracket to 1e-10 of a step, and
 * the bracket's end where s*q <= 0 is returned. The event's state is insensitive to this
 * instant to first order (v = 0 there), so 1e-10 is ample. */
static double first_root(const double c[4], double s)
{
    double br[4];
    int nb = 0;
    br[nb++] = 0.0;
    /* The usual case: s*q' < 0 on [0, 1] (its quadratic's Bernstein control points are
     * negative), so [0, 1] is one monotone piece and the critical points are not needed. */
    int mono =
        s * c[1] < 0.0 && s * (c[1] + c[2]) < 0.0 && s * (c[1] + 2.0 * c[2] + 3.0 * c[3]) < 0.0;
    crit2 cp = crit_points(c[1], c[2], c[3]);
    int ncp = mono ? 0 : (int)cp.n;
    if (ncp >= 1) br[nb++] = cp.u0;
    if (ncp >= 2) br[nb++] = cp.u1;
    br[nb++] = 1.0;
    for (int i = 1; i < nb; i++) {
        double fhi = s * cubic(c, br[i]);
        if (fhi > 0.0) continue;
        double lo = br[i - 1], hi = br[i], flo = s * cubic(c, lo);
        if (fhi == 0.0 || !(flo > 0.0)) return hi;
        /* start from the secant's root: Newton needs few steps from there on a monotone piece */
        double u = (lo * fhi - hi * flo) / (fhi - flo);
        for (int it = 0; it < 60 && hi - lo > ROOT_TOL; it++) {
            if (!(u > lo && u < hi)) u = 0.5 * (lo + hi);
            double f = s * cubic(c, u);
            if (f <= 0.0)
                hi = u;
            else
                lo = u;
            double d = s * dcubic(c, u), un = d != 0.0 ? u - f / d : 0.5 * (lo + hi);
            /* Newton converges from one side: once its step is tiny, probe just across the
             * root so the bracket closes. */
            if (fabs(un - u) < ROOT_NEAR) un = f <= 0.0 ? un - ROOT_PROBE : un + ROOT_PROBE;
            u = un;
        }
        return hi;
    }
    return -1.0;
}

static inline void peak_acc(lane *L, double as)
{
    double a = fabs(as);
    L->pa = a > L->pa ? a : L->pa;
}

static inline void peak_disp(lane *L, double x)
{
    double a = fabs(x);
    L->pd = a > L->pd ? a : L->pd;
}

static void hist(lane *L, double t, double ag, double as)
{
    if (!L->fn) return;
    double fsh, ff;
    uint32_t cl = L->clamped, fl = L->flags;
    forces(L, L->x, &fsh, &ff);
    L->clamped = cl; /* history evaluations do not count */
    L->flags = fl;
    isw_hist_point pt = {.t_s = t,
                         .ag_mps2 = ag,
                         .x_m = L->x,
                         .v_mps = L->v,
                         .as_mps2 = as,
                         .fsh_kn = fsh,
                         .ff_kn = ff,
                         .stuck = L->stuck};
    if (L->fn(&pt, L->user) != 0) L->fn = NULL;
}

/* Interior peak of |a_s| on a slip step over h from x'' = a0 (jerk jr0) to a1 (jerk jr1);
 * jr1 becomes the lane's jerk. */
/* The step's data for kink_peak: its x, v and x'' at both ends over h, a_g over it, and the
 * segment's end ue (1, or the zero of v) and x there. */
typedef struct step_cubics {
    double x0, v0, x1, v1, a0, a1, h, ue, aga, ag1, xe;
} step_cubics;

static void slip_step_peak(lane *L, double a0, double jr0, double ag0, double a1, double jr1,
                           double ag1, double h, const step_cubics *k)
{
    double as0 = a0 + ag0, as1 = a1 + ag1;
    peak_acc(L, as1);
    double h3 = h * ONE_THIRD;
    L->jerk = jr1;
    L->jerk_ok = 1;
    if (kinked_law(L->f1, L->law) & crosses_zero(k->x0, k->xe)) {
        L->pa = kink_peak(FORCE_P(L), L->c, L->inv_m, L->s, k->x0, k->v0, k->x1, k->v1, k->a0,
                          k->a1, k->h, k->ue, k->aga, k->ag1, as0, jr0, as1, jr1, L->pa);
        return;
    }
    /* Bernstein control points bound the cubic: skip when it cannot beat the peak. */
    double b1 = fabs(as0 + jr0 * h3), b2 = fabs(as1 - jr1 * h3);
    if (b1 <= L->pa && b2 <= L->pa) return;
    cub4 c = hermite4(as0, jr0 * h, as1, jr1 * h);
    peak_acc(L, cubic_interior_absmax(c.c0, c.c1, c.c2, c.c3));
}

/* Remember the current x as a turning point (for the Aitken limit). The last three are kept
 * whether they fall in the tail or at the end of the record: a slow oscillation (a soft spring,
 * the variable law) may turn only twice in the tail, and the mean of two turning points is the
 * biased estimate MODEL.md warns against. */
static void turning_point(lane *L)
{
    L->tp[0] = L->tp[1];
    L->tp[1] = L->tp[2];
    L->tp[2] = L->x;
    L->ntp++;
}

/* A v = 0 event at the current state (end of a slip): stick or reverse. fsh and ff are the
 * forces at L->x. */
static void at_rest_event(lane *L, double ag, double fsh, double ff)
{
    KERNEL_MEASURES("at_rest_event");
    double as_before = -(fsh + L->s * ff) * L->inv_m;
    peak_acc(L, as_before);
    peak_disp(L, L->x);
    L->events++;
    turning_point(L);
    hist(L, L->t, ag, as_before);
    double d = -(L->m * ag + fsh); /* net force that would move the mass */
    L->jerk_ok = 0;
    if (fabs(d) <= ff) {
        L->stuck = 1;
        L->fsh_st = fsh;
        L->ff_st = ff;
        L->acc = 0.0;
        peak_acc(L, ag);
    } else {
        L->s = d > 0.0 ? 1.0 : -1.0;
        L->acc = (d - L->s * ff) * L->inv_m;
        peak_acc(L, L->acc + ag);
    }
    hist(L, L->t, ag, L->stuck ? ag : L->acc + ag);
}

/* The Hermite step of a slipping lane over the whole interval, already computed by the SIMD
 * path from the lane's jerk (same function, same bits), so that its scalar fallback does not
 * compute it again. */
typedef struct slip_pre {
    double x1, v1, a1, j1;
    int ncl; /* clamps counted while computing it */
} slip_pre;

/* Advance one integration interval [t, t1] with a_g linear from ag0 to ag1 (event method).
 * pre (may be NULL) is the interval's Hermite step from the lane's state at t (which has its
 * jerk: jerk_ok). */
static void step_event_from(lane *L, double t0, double t1, double ag0, double ag1,
                            const slip_pre *pre, int nev);

static void step_event(lane *L, double t1, double ag0, double ag1, const slip_pre *pre)
{
    L->steps++;
    step_event_from(L, L->t, t1, ag0, ag1, pre, 0);
}

/* step_event's loop, from the lane's current time inside the interval [t0, t1] (a_g from ag0
 * to ag1) with nev events so far: the SIMD paths' batched fallback (kernel_vec.inc) hands a
 * lane over here, bit for bit, when it needs more events in one step than the batch does. */
static void step_event_from(lane *L, double t0, double t1, double ag0, double ag1,
                            const slip_pre *pre, int nev)
{
    KERNEL_MEASURES("step_event_from");
    double span = t1 - t0;
    while (L->t < t1) {
        double ta = L->t;
        double aga = ag_at(ag0, ag1, t0, span, ta);
        if (L->stuck) {
            double fsh = L->fsh_st, ff = L->ff_st;
            double u0 = L->m * aga + fsh, u1 = L->m * ag1 + fsh;
            if (stays_stuck(L->m, fsh, ff, aga, ag1)) {
                L->t = t1;
                peak_acc(L, ag1);
                return;
            }
            /* The linear u(t) leaves [-F_f, F_f]: exactly when? */
            double th = 0.0;
            if (fabs(u0) <= ff) {
                double lim = u1 > ff ? ff : -ff;
                th = (lim - u0) / (u1 - u0);
                th = th < 0.0 ? 0.0 : (th > 1.0 ? 1.0 : th);
            }
            double u = fabs(u0) > ff ? u0 : u1;
            L->t = ta + th * (t1 - ta);
            double agb = ag_at(ag0, ag1, t0, span, L->t);
            L->stuck = 0;
            L->jerk_ok = 0;
            L->v = 0.0;
            L->s = u > 0.0 ? -1.0 : 1.0;
            /* At the breakaway instant the net force equals the capacity: x'' = 0, and a_s =
             * a_g is continuous. After a jump of a_g (the record's first sample, or its end)
             * x'' is the jump's excess, and only the slip side a_g + x'' is a response. */
            L->acc = fabs(u0) > ff ? (-u0 - L->s * ff) * L->inv_m : 0.0;
            peak_acc(L, agb + L->acc);
            hist(L, L->t, agb, agb + L->acc);
            L->events++;
            if (++nev > MAX_EVENTS_PER_STEP) {
                L->flags |= ISW_FLAG_EVENTCAP;
                nev = -1000000; /* finish the step without further events */
            }
            continue;
        }
        /* Slipping from ta to t1. */
        double h = t1 - ta;
        double x0 = L->x, v0 = L->v, a0 = L->acc, s = L->s;
        /* The jerk at the start is the previous step's end jerk when the slip went on
         * unchanged. */
        double j0 = L->jerk_ok ? L->jerk : slip_jerk(L, x0, v0, a0, s);
        double x1, v1, a1, j1;
        if (pre && ta == t0) {
            x1 = pre->x1;
            v1 = pre->v1;
            a1 = pre->a1;
            j1 = pre->j1;
            count_clamps(L, pre->ncl);
        } else {
            herm(L, x0, v0, a0, j0, aga, ag1, h, s, &x1, &v1, &a1, &j1);
        }
        /* Does s*v reach 0 inside (ta, t1]? Bernstein control points of the Hermite of v. */
        double hv0 = h * a0, hv1 = h * a1, h3 = h * ONE_THIRD;
        int maybe = against(s, v1) || against(s, v0 + a0 * h3) || against(s, v1 - a1 * h3);
        double uc = -1.0;
        if (maybe && nev >= 0) {
            double c[4];
            hermite(v0, hv0, v1, hv1, c);
            if (v0 == 0.0) {
                /* Slip starting at rest: divide out the root at u = 0 (v = u q(u)). */
                double q[4] = {c[1], c[2], c[3], 0.0};
                if (s * q[0] <= 0.0) q[0] = 0.0; /* breakaway at the threshold: x'' = 0 there */
                if (q[0] == 0.0) {
                    /* double root at 0: v = u^2 (c2 + c3 u) */
                    double r[4] = {q[1], q[2], 0.0, 0.0};
                    if (s * r[0] > 0.0 && s * (r[0] + r[1]) > 0.0)
                        uc = -1.0; /* linear and positive at both ends: no zero */
                    else
                        uc = s * r[0] <= 0.0 ? (s * (r[0] + r[1]) <= 0.0 ? 1e-9 : first_root(r, s))
                                             : first_root(r, s);
                } else if (s * (q[0] + 0.5 * q[1]) > 0.0 && s * (q[0] + q[1] + q[2]) > 0.0) {
                    uc = -1.0; /* the quadratic's Bernstein control points prove no zero */
                } else {
                    uc = first_root(q, s);
                }
            } else {
                uc = first_root(c, s);
            }
        }
        step_cubics kc = {x0, v0, x1, v1, a0, a1, h, 1.0, aga, ag1, x1};
        if (uc < 0.0) {
            slip_step_peak(L, a0, j0, aga, a1, j1, ag1, h, &kc);
            L->x = x1;
            L->v = v1;
            L->acc = a1;
            L->t = t1;
            peak_disp(L, x1);
            return;
        }
        /* The state at the located zero from the step's cubic Hermite of x (values and
         * velocities at both ends): its error is O(h^4) of the step, far below MODEL.md's
         * tolerances (checked against refined runs), and it costs no further step. */
        double hc = uc * h, agc = aga + (ag1 - aga) * uc;
        double cx[4];
        hermite(x0, h * v0, x1, h * v1, cx);
        double xc = cubic(cx, uc), fshc, ffc;
        forces(L, xc, &fshc, &ffc);
        double ac = -agc - (fshc + L->c * 0.0 + s * ffc) * L->inv_m; /* acc_eval's, at v = 0 */
        kc.ue = uc;
        kc.xe = xc;
        slip_step_peak(L, a0, j0, aga, ac, slip_jerk(L, xc, 0.0, ac, s), agc, hc, &kc);
        L->x = xc;
        L->v = 0.0;
        L->t = ta + hc;
        if (L->t >= t1) L->t = t1; /* the event sits on the step end */
        at_rest_event(L, agc, fshc, ffc);
        if (L->in_tail && L->stuck) return; /* at rest for good: the caller stops */
        if (++nev > MAX_EVENTS_PER_STEP) {
            L->flags |= ISW_FLAG_EVENTCAP;
            nev = -1000000;
        }
    }
}

/* The paper's explicit one-step-per-sample scheme (Section 4, cases 1, 2, 3a, 3b), written
 * with MODEL.md's sign convention: everything is evaluated at the step start t0 (forces, the
 * stick tests, a_s), then v and x are advanced explicitly (v first). */
static void step_paper(lane *L, double t1, double ag0)
{
    KERNEL_MEASURES("step_paper");
    double h = t1 - L->t, fsh, ff;
    L->steps++;
    forces(L, L->x, &fsh, &ff);
    if (L->stuck) {
        double u = L->m * ag0 + fsh;
        if (fabs(u) <= ff) {
            L->t = t1;
            peak_acc(L, ag0); /* a_s = a_e where the stick test was made */
            return;
        }
        L->stuck = 0;
        L->s = u > 0.0 ? -1.0 : 1.0;
        L->events++;
    }
    double s = L->v != 0.0 ? (L->v > 0.0 ? 1.0 : -1.0) : L->s;
    double acc = -ag0 - (fsh + L->c * L->v + s * ff) * L->inv_m;
    double vfree = L->v + (-ag0 - (fsh + L->c * L->v) * L->inv_m) * h;
    peak_acc(L, acc + ag0);
    if (fabs(vfree) <= ff * h * L->inv_m && fabs(L->m * ag0 + fsh) <= ff) {
        L->v = 0.0;
        L->stuck = 1;
        L->events++;
        turning_point(L);
    } else {
        double vn = L->v + acc * h;
        if (vn * s < 0.0) turning_point(L);
        L->v = vn;
        L->s = vn > 0.0 ? 1.0 : (vn < 0.0 ? -1.0 : s);
        L->x += L->v * h;
    }
    L->t = t1;
    peak_disp(L, L->x);
    peak_acc(L, L->stuck ? ag0 : acc + ag0);
}

/* Aitken's delta-squared limit of the last three turning points (MODEL.md). */
static double aitken_limit(const lane *L)
{
    if (L->ntp < 2) return L->x;
    if (L->ntp < 3) return 0.5 * (L->tp[1] + L->tp[2]);
    double x0 = L->tp[0], x1 = L->tp[1], x2 = L->tp[2];
    double den = x2 - 2.0 * x1 + x0;
    if (fabs(den) < 1e-300) return 0.5 * (x1 + x2);
    double lim = x2 - (x2 - x1) * (x2 - x1) / den;
    /* The limit lies between the last two turning points of a decaying oscillation. */
    double lo = x1 < x2 ? x1 : x2, hi = x1 < x2 ? x2 : x1;
    return lim < lo || lim > hi || !isfinite(lim) ? 0.5 * (x1 + x2) : lim;
}

static void lane_init(lane *L, const isw_iso *p, double scale)
{
    memset(L, 0, sizeof *L);
    L->m = p->mass_t;
    L->inv_m = 1.0 / p->mass_t;
    L->k = p->k_kn_m;
    L->c = p->c_kns_m;
    L->h1 = p->h1_m;
    L->h0 = p->h0_m;
    L->mg = p->mass_t * p->g_mps2;
    L->mu0 = p->mu0;
    L->r = p->r_per_m;
    L->vd = p->vd_per_m;
    L->law = (int)p->law;
    L->h1sq = L->h1 * L->h1;
    L->kh0 = L->k * L->h0;
    L->kh0h1 = L->kh0 * L->h1;
    L->kh0h1sq = L->kh0h1 * L->h1;
    L->f0 = L->law == ISW_LAW_VAR ? 0.0 : L->mu0;
    L->f1 = L->law == ISW_LAW_VAR ? -L->vd : L->r;
    L->scale = scale;
    L->stuck = 1;
    L->s = 1.0;
    forces(L, 0.0, &L->fsh_st, &L->ff_st);
}

/* Is the lane at rest for good in the tail (a_g = 0)? */
static int settled(lane *L)
{
    if (!L->stuck) return 0;
    if (L->paper) {
        double fsh, ff;
        forces(L, L->x, &fsh, &ff);
        return fabs(fsh) <= ff;
    }
    return fabs(L->fsh_st) <= L->ff_st;
}

static void finish(lane *L, isw_result *out);

#include "kernel_span.inc"

static void run_one(const isw_kopts *o, lane *L, const double *acc, size_t npts, double dt_s,
                    isw_result *out)
{
    int sub = o->substeps;
    double h = dt_s / sub;
    int paper = o->method == ISW_METHOD_PAPER;
    L->paper = paper;
    double ag_first = L->scale * acc[0];
    if (holds_first(L->m, L->fsh_st, L->ff_st, ag_first)) {
        peak_acc(L, ag_first);
        hist(L, 0.0, ag_first, ag_first);
    }
    int span = method_span(o->method);
    if (span > 0) {
        span_grid g = {acc, npts,     (npts - 1) * (size_t)sub, sub, dt_s,
                       h,   L->scale, (double)(npts - 1) * dt_s};
        span_run(L, &g, span, 0, g.nrec, 0);
        L->in_tail = 1;
        if (!L->stuck) L->acc = slip_acc(L, 0.0, L->x, L->v, L->s);
        L->jerk_ok = 0;
        hist(L, g.t_end, 0.0, L->stuck ? 0.0 : L->acc);
        size_t ntail = (size_t)ceil(o->tail_s / h - 1e-9);
        span_run(L, &g, span, g.nrec, g.nrec + ntail, 1);
        if (!settled(L)) L->flags |= ISW_FLAG_UNSETTLED;
        finish(L, out);
        return;
    }
    for (size_t k = 0; k + 1 < npts; k++) {
        double tk = (double)k * dt_s;
        double a0 = L->scale * acc[k], a1 = L->scale * acc[k + 1];
        for (int j = 0; j < sub; j++) {
            double f0 = (double)j / sub, f1 = (double)(j + 1) / sub;
            /* the interval's ends are the samples themselves (run_group's too) */
            double ag0 = j == 0 ? a0 : a0 + (a1 - a0) * f0;
            double ag1 = j + 1 == sub ? a1 : a0 + (a1 - a0) * f1;
            double t1 = j + 1 == sub ? (double)(k + 1) * dt_s : tk + (double)(j + 1) * h;
            if (paper)
                step_paper(L, t1, ag0);
            else
                step_event(L, t1, ag0, ag1, NULL);
            hist(L, L->t, ag1, L->stuck ? ag1 : L->acc + ag1);
        }
    }
    /* Free-vibration tail: a_g = 0 until the structure is stuck with |F_sh| <= F_f. */
    L->in_tail = 1;
    {
        double t_end = (double)(npts - 1) * dt_s;
        size_t ntail = (size_t)ceil(o->tail_s / h - 1e-9);
        /* a_g jumps to zero after the last sample: a stuck a_s jumps with it, a slipping one
         * is continuous (only x'' jumps). */
        if (!L->stuck) L->acc = slip_acc(L, 0.0, L->x, L->v, L->s);
        L->jerk_ok = 0;
        hist(L, t_end, 0.0, L->stuck ? 0.0 : L->acc);
        for (size_t k = 0; k < ntail && !settled(L); k++) {
            double t1 = t_end + (double)(k + 1) * h;
            if (paper)
                step_paper(L, t1, 0.0);
            else
                step_event(L, t1, 0.0, 0.0, NULL);
            if (!(L->in_tail && L->stuck)) hist(L, L->t, 0.0, L->stuck ? 0.0 : L->acc);
        }
        if (!settled(L)) L->flags |= ISW_FLAG_UNSETTLED;
    }
    finish(L, out);
}

/* Measure ISW_MEASURE_<id> of a lane whose run is over (UNSETTLED already decided): one
 * function per row of ISW_MEASURE_LIST, which finish calls by the row's id (a row without one
 * does not compile). */
static double lane_measure_ACC(const lane *L)
{
    return L->pa;
}

static double lane_measure_DISP(const lane *L)
{
    return L->pd;
}

static double lane_measure_RESID(const lane *L)
{
    return (L->flags & ISW_FLAG_UNSETTLED) ? aitken_limit(L) : L->x;
}

/* The measures of a lane whose run is over (UNSETTLED already decided). */
static void finish(lane *L, isw_result *out)
{
    int finite = 1;
#define ISW_X_(id, key, name, unit, field, ...)                                                    \
    out->field = lane_measure_##id(L);                                                             \
    finite &= isfinite(out->field) != 0;
    ISW_MEASURE_LIST(ISW_X_)
#undef ISW_X_
    out->t_end_s = L->t;
    if (!finite) L->flags |= ISW_FLAG_NONFINITE;
    out->flags = L->flags;
    out->events = L->events;
    out->clamped = L->clamped;
    out->steps = L->steps;
}

/* ---- SIMD lanes (ISW_KPATH_GENERIC, AVX2, AVX512) ---- */

#define VW ISW_LANES
/* Lane i's parameters as the pure functions take them (FORCE_P's, then C and 1/m). */
#define GROUP_P(G, i)                                                                              \
    (G)->k[i], (G)->h1[i], (G)->h1sq[i], (G)->kh0[i], (G)->kh0h1[i], (G)->kh0h1sq[i], (G)->mg[i],  \
        (G)->f0[i], (G)->f1[i], (G)->law[i], (G)->c[i], (G)->inv_m[i]
#define VCH 16          /* lanes per chunk: two AVX-512 vectors, four AVX2 ones */
#define VNCH (VW / VCH) /* chunks per group */
/* kink_commit and the fallback list keep a chunk's lanes in an unsigned bit mask, two bits a
 * lane for fb; VEC_BODY walks a group's dirty chunks 64 at a time */
_Static_assert(2 * VCH <= 32, "a chunk's fb mask exceeds 32 bits");
/* The length of a group's arrays: VW lanes and one cache line more, so that the arrays do not
 * start at multiples of 4 KiB from each other. A chunk's step reads the same lanes of some 40
 * arrays; at such multiples (VW 1024 floats, or 512 doubles) all of them fall in one L1 set,
 * at 2 KiB in two, more lines than the set holds. */
#define VWP (VW + 16)
/* Chunks per block of the SIMD step's stages (kernel_vec.inc), and the block's lanes */
#ifndef VEC_QB
#define VEC_QB 8
#endif
#define VQB (VEC_QB * VCH)

/* A chunk's flags from its lanes' fb (slip_chunk's: 0, 1 or 2, 4 for a kink lane): bit 0 or 1
 * when a lane falls back, bit 2 when one is a kink lane. VEC_BODY takes them with the
 * instruction set's VEC_FLAGS: this OR of the lanes, or with AVX-512 two mask tests, where the
 * OR's reduction across the vector was a chain of shuffles in every slipping chunk's commit. */
static inline int chunk_flags(const int *fb)
{
    int r = 0;
#pragma omp simd reduction(| : r)
    for (int j = 0; j < VCH; j++)
        r |= fb[j];
    return r;
}
#if defined(__x86_64__) && defined(__GNUC__)
#include <immintrin.h>
__attribute__((target("avx512f"))) static inline int chunk_flags_avx512(const int *fb)
{
    __m512i v = _mm512_loadu_si512((const void *)fb);
    unsigned a = _mm512_test_epi32_mask(v, _mm512_set1_epi32(3));
    unsigned k = _mm512_test_epi32_mask(v, _mm512_set1_epi32(4));
    return (a != 0) | (k != 0) << 2;
}
#endif

/* Bit c of the result is whether f[c] != 0, for the first min(n, 64) chunks' flags f: VEC_BODY
 * walks chunks 64 at a time from such masks, so that only a walk's end is a branch that can be
 * mispredicted, not each chunk's test. */
static inline uint64_t chunk_bits(const int *f, int n)
{
    uint64_t m = 0;
    for (int c = 0; c < (n < 64 ? n : 64); c++)
        m |= (uint64_t)(f[c] != 0) << c;
    return m;
}

/* The batched fallback (kernel_vec.inc): one step's fallback lanes of a group, gathered so that
 * SIMD loops run step_event's logic for all of them at once, with the same expressions in the
 * same order per lane (so the same bits as the scalar step_event). Scratch of one segment
 * (one pass of step_event's loop) follows the lane state. The batch takes the fallback lanes
 * BATCH_W at a time, so that the part of its arrays in use is compact: with arrays of a
 * group's VW lanes, the lanes of a typical batch (about thirty in groups of 1600) would touch
 * one cache line of each of the ~100 arrays, lines KiBs apart that the step's other loops
 * have evicted from L1; at BATCH_W they are one block. */
#ifndef BATCH_W
#define BATCH_W 64 /* lanes of a batch: whole chunks (VCH) */
#endif
_Static_assert(BATCH_W % VCH == 0, "a batch's padding lanes are those of its last chunk");
/* (its fields in precision R, for vbatch and vbatch_f; the turning points stay double) */
#define VBATCH_FIELDS(R)                                                                           \
    R k[BATCH_W], c[BATCH_W], h1[BATCH_W], h1sq[BATCH_W], kh0[BATCH_W], kh0h1[BATCH_W],            \
        kh0h1sq[BATCH_W], mg[BATCH_W], f0[BATCH_W], f1[BATCH_W], inv_m[BATCH_W], m[BATCH_W];       \
    int law[BATCH_W];                                                                              \
    R t0[BATCH_W], ag0[BATCH_W], ag1[BATCH_W];                                                     \
    R t[BATCH_W], x[BATCH_W], v[BATCH_W], acc[BATCH_W], s[BATCH_W], fsh_st[BATCH_W],               \
        ff_st[BATCH_W], pa[BATCH_W], pd[BATCH_W], jerk[BATCH_W];                                   \
    double tp0[BATCH_W], tp1[BATCH_W], tp2[BATCH_W];                                               \
    int stuck[BATCH_W], jok[BATCH_W], intail[BATCH_W], act[BATCH_W], haspre[BATCH_W],              \
        pncl[BATCH_W];                                                                             \
    int nev[BATCH_W], cap[BATCH_W], dev[BATCH_W], dntp[BATCH_W], ncl[BATCH_W];                     \
    R px1[BATCH_W], pv1[BATCH_W], pa1[BATCH_W], pj1[BATCH_W];                                      \
    /* a slip segment's scratch */                                                                 \
    R ta[BATCH_W], aga[BATCH_W], h[BATCH_W], x1[BATCH_W], v1[BATCH_W], a1[BATCH_W], j1[BATCH_W],   \
        uc[BATCH_W];                                                                               \
    R P0[BATCH_W], P1[BATCH_W], P2[BATCH_W], P3[BATCH_W], lo[BATCH_W], hi[BATCH_W], u[BATCH_W];    \
    R xc[BATCH_W], fshc[BATCH_W], ffc[BATCH_W], agc[BATCH_W], hc[BATCH_W], ncp[BATCH_W];           \
    R sx1[BATCH_W], sa1[BATCH_W], sg1[BATCH_W], sh[BATCH_W], as0[BATCH_W], as1[BATCH_W],           \
        jr0[BATCH_W], jr1[BATCH_W];                                                                \
    int seg[BATCH_W], rk[BATCH_W], mode[BATCH_W], nr[BATCH_W], ev[BATCH_W], pk[BATCH_W],           \
        kk[BATCH_W];
typedef struct vbatch {
    int gi[VW]; /* the step's fallback lanes (kernel_vec.inc), taken BATCH_W at a time */
    VBATCH_FIELDS(double)
} vbatch;
/* ISW_METHOD_EVENT32's float batch (its lanes are B.gi's too) */
typedef struct vbatch_f {
    VBATCH_FIELDS(float)
} vbatch_f;
KERNEL_MEASURES("vbatch's running peaks");

/* The held lanes that break away inside the step (fb set by the held loop), gathered from their
 * chunks (about 1.8 a chunk: a loop over whole chunks computed mostly idle lanes) into blocks of
 * VCH lanes: the batch's breakaway and its slip segment to t1, per lane as selects, committed
 * where that segment is a common one (no zero of v by the Bernstein test, no possible interior
 * peak of |a_s|, not across x = 0 on a law that bends a_s there) - 99.9 % of breakaways, which
 * were 28 % of the batch's lanes. The batch's expressions in its order, so its bits (and
 * step_event's). The other lanes keep fb for the fallback, which starts them again from the
 * stuck state. A block: the lanes' parameters and state in (cand: a real lane, not padding),
 * the segment's end and whether it is committed (ok) out. */
/* (its fields in precision R, for brkblk and ISW_METHOD_EVENT32's brkblk_f) */
#define BRKBLK_FIELDS(R)                                                                           \
    R k[VCH], c[VCH], h1[VCH], h1sq[VCH], kh0[VCH], kh0h1[VCH], kh0h1sq[VCH], mg[VCH], f0[VCH],    \
        f1[VCH], inv_m[VCH], m[VCH], fsh_st[VCH], ff_st[VCH], x[VCH], ag0[VCH], ag1[VCH];          \
    R pa[VCH], pd[VCH], x1[VCH], v1[VCH], a1[VCH], jr1[VCH], s[VCH];                               \
    int law[VCH], cand[VCH], ok[VCH], ncl[VCH];
typedef struct brkblk {
    BRKBLK_FIELDS(double)
} brkblk;
typedef struct brkblk_f {
    BRKBLK_FIELDS(float)
} brkblk_f;

/* A group of VW analyses on one record: parameters and hot state as arrays (lanes), plus the
 * scalar lane structs used by the per-lane fallback and for the cold state (turning points,
 * counters, flags). */
/* a lane's place in the group (group_order): its key, and its analysis */
typedef struct lane_key {
    double key;
    size_t i;
} lane_key;

typedef struct vgroup {
    lane L[VWP];
    double k[VWP], c[VWP], h1[VWP], h1sq[VWP], kh0[VWP], kh0h1[VWP], kh0h1sq[VWP], mg[VWP], f0[VWP],
        f1[VWP], inv_m[VWP], m[VWP];
    double scale[VWP];
    int law[VWP];
    double t[VWP], x[VWP], v[VWP], acc[VWP], s[VWP], fsh_st[VWP], ff_st[VWP], pa[VWP], pd[VWP],
        jerk[VWP];
    int stuck[VWP], jok[VWP], live[VWP], ncl[VWP], nsteps[VWP], fb[VWP];
    int nev[VWP]; /* events counted outside the lane structs (break_lanes' breakaways) */
    /* a slipping lane's Hermite step over the interval (x, v, x'' and the jerk at its end,
     * clamps), for its fallback; fallbacks per chunk */
    double px1[VWP], pv1[VWP], pa1[VWP], pjr1[VWP];
    int pncl[VWP];
    /* the SIMD step's stages (kernel_stages.inc) for a block of VEC_QB chunks: the predicted x
     * and v, 1/L at that x, x'' and the stiffness over m there */
    double xp[VQB], vp[VQB], il[VQB], ap[VQB], dm[VQB];
    /* ISW_METHOD_EVENT32 (kernel_vec.inc's VEC_NAME32): the constant law's common step in
     * float, on float copies of the parameters and of the state. A slipping lane's x, v, x'',
     * jerk and running peaks are the float ones (the *_f arrays): its double ones
     * are a copy made where double code takes the lane over (lanes_to_double) and handed back
     * after it (lanes_to_float). A stuck lane's state is the double one. */
    float x_f[VWP], v_f[VWP], acc_f[VWP], jerk_f[VWP], s_f[VWP], pa_f[VWP], pd_f[VWP];
    float k_f[VWP], c_f[VWP], h1_f[VWP], h1sq_f[VWP], kh0_f[VWP], kh0h1_f[VWP], kh0h1sq_f[VWP],
        mg_f[VWP], f0_f[VWP], f1_f[VWP], inv_m_f[VWP];
    float xp_f[VQB], vp_f[VQB], il_f[VQB], ap_f[VQB], dm_f[VQB];
    float px1_f[VWP], pv1_f[VWP], pa1_f[VWP], pjr1_f[VWP];
    /* per chunk: fallback lanes this step; lanes slipping, stuck; to be scanned again */
    int cfb[VNCH], cslip[VNCH], cheld[VNCH], cdirty[VNCH];
    double tnow; /* the step's start: every live lane's t (G->t holds a lane's t once it left) */
    int nw;      /* lanes in use: the live ones rounded up to whole chunks (a partial last group) */
    /* chunks up to the last with a live or parked lane (retire_at_rest's): the record's a_g and
     * the chunk lists need no more (the lanes are in group_order's order, so the retired ones
     * gather at the end) */
    int nchl;
    int uconst; /* every live lane has the constant friction law */
    /* a parked lane's (retire_at_rest): the record step at whose start it comes back, PARK_NONE
     * for any other lane */
    int wake[VWP], cpark[VNCH]; /* (and a chunk's parked lanes) */
    /* run_group's: a_g at a step's ends (record samples, then the step's), in float too */
    double a0[VWP], a1[VWP], ag0[VWP], ag1[VWP];
    float agf0[VWP], agf1[VWP];
    size_t idx[VWP];  /* isw_kernel_run's: the group's lanes' analyses */
    lane_key ord[VW]; /* (group_order's) */
    vbatch B;
    brkblk K; /* (kept from step to step: padding lanes compute on what it holds, zeros at first) */
    vbatch_f Bf;
    brkblk_f K_f; /* (K's, for ISW_METHOD_EVENT32's breakaways in float) */
} vgroup;
KERNEL_MEASURES("vgroup's running peaks (double and float)");

static void vgroup_to_lane(vgroup *G, int i)
{
    KERNEL_MEASURES("vgroup_to_lane");
    lane *L = &G->L[i];
    L->t = G->t[i];
    L->x = G->x[i];
    L->v = G->v[i];
    L->acc = G->acc[i];
    L->s = G->s[i];
    L->fsh_st = G->fsh_st[i];
    L->ff_st = G->ff_st[i];
    L->pa = G->pa[i];
    L->pd = G->pd[i];
    L->jerk = G->jerk[i];
    L->jerk_ok = G->jok[i];
    L->stuck = G->stuck[i];
}

static void vgroup_from_lane(vgroup *G, int i)
{
    KERNEL_MEASURES("vgroup_from_lane");
    const lane *L = &G->L[i];
    G->t[i] = L->t;
    G->x[i] = L->x;
    G->v[i] = L->v;
    G->acc[i] = L->acc;
    G->s[i] = L->s;
    G->fsh_st[i] = L->fsh_st;
    G->ff_st[i] = L->ff_st;
    G->pa[i] = L->pa;
    G->pd[i] = L->pd;
    G->jerk[i] = L->jerk;
    G->jok[i] = L->jerk_ok;
    G->stuck[i] = L->stuck;
}

/* Put analysis (p, scale) into lane i; live 0 makes a padding lane that is never stepped. */
static void vgroup_set(vgroup *G, int i, const isw_iso *p, double scale, int live)
{
    KERNEL_MEASURES("vgroup_set");
    lane *L = &G->L[i];
    lane_init(L, p, scale);
    G->k[i] = L->k;
    G->c[i] = L->c;
    G->h1[i] = L->h1;
    G->h1sq[i] = L->h1sq;
    G->kh0[i] = L->kh0;
    G->kh0h1[i] = L->kh0h1;
    G->kh0h1sq[i] = L->kh0h1sq;
    G->mg[i] = L->mg;
    G->f0[i] = L->f0;
    G->f1[i] = L->f1;
    G->inv_m[i] = L->inv_m;
    G->m[i] = L->m;
    G->scale[i] = scale;
    G->law[i] = L->law;
    G->live[i] = live;
    G->ncl[i] = 0;
    G->nsteps[i] = 0;
    G->nev[i] = 0;
    G->fb[i] = 0;
    G->cfb[i / VCH] = 0;
    G->cdirty[i / VCH] = 1;
    vgroup_from_lane(G, i);
    G->k_f[i] = (float)L->k;
    G->c_f[i] = (float)L->c;
    G->h1_f[i] = (float)L->h1;
    G->h1sq_f[i] = (float)L->h1sq;
    G->kh0_f[i] = (float)L->kh0;
    G->kh0h1_f[i] = (float)L->kh0h1;
    G->kh0h1sq_f[i] = (float)L->kh0h1sq;
    G->mg_f[i] = (float)L->mg;
    G->f0_f[i] = (float)L->f0;
    G->f1_f[i] = (float)L->f1;
    G->inv_m_f[i] = (float)L->inv_m;
    G->x_f[i] = G->v_f[i] = G->acc_f[i] = G->jerk_f[i] = G->pa_f[i] = G->pd_f[i] = 0.0f;
    G->s_f[i] = (float)L->s;
    G->px1_f[i] = G->pv1_f[i] = G->pa1_f[i] = G->pjr1_f[i] = 0.0f;
}

/* ISW_METHOD_EVENT32's hand-over of the slipping lanes among the n at i0 (the float state
 * is theirs) to double code: their double state, the running peaks the larger of both, and
 * the float step's end for the fallback (the constant law has no clamps). A stuck lane's
 * double state is its own, and is left alone. */
static inline __attribute__((always_inline)) void lanes_to_double(vgroup *G, int i0, int n)
{
    KERNEL_MEASURES("lanes_to_double");
#pragma omp simd
    for (int i = i0; i < i0 + n; i++) {
        int sl = G->live[i] & !G->stuck[i];
        double paf = G->pa_f[i], pdf = G->pd_f[i];
        G->x[i] = sl ? (double)G->x_f[i] : G->x[i];
        G->v[i] = sl ? (double)G->v_f[i] : G->v[i];
        G->acc[i] = sl ? (double)G->acc_f[i] : G->acc[i];
        G->jerk[i] = sl ? (double)G->jerk_f[i] : G->jerk[i];
        G->pa[i] = sl & (paf > G->pa[i]) ? paf : G->pa[i];
        G->pd[i] = sl & (pdf > G->pd[i]) ? pdf : G->pd[i];
        G->px1[i] = sl ? (double)G->px1_f[i] : G->px1[i];
        G->pv1[i] = sl ? (double)G->pv1_f[i] : G->pv1[i];
        G->pa1[i] = sl ? (double)G->pa1_f[i] : G->pa1[i];
        G->pjr1[i] = sl ? (double)G->pjr1_f[i] : G->pjr1[i];
        G->pncl[i] = sl ? 0 : G->pncl[i];
    }
}

/* ...and back, after double code changed them: every lane slipping now gets its double state
 * in float (a lane that was already slipping, unchanged, gets its own float values back: the
 * conversion there and back is exact). The peaks round to nearest: the running peak the
 * float step compares against may sit up to half a float's step above the true one. */
static inline __attribute__((always_inline)) void lanes_to_float(vgroup *G, int i0, int n)
{
    KERNEL_MEASURES("lanes_to_float");
#pragma omp simd
    for (int i = i0; i < i0 + n; i++) {
        int sl = G->live[i] & !G->stuck[i];
        G->x_f[i] = sl ? (float)G->x[i] : G->x_f[i];
        G->v_f[i] = sl ? (float)G->v[i] : G->v_f[i];
        G->acc_f[i] = sl ? (float)G->acc[i] : G->acc_f[i];
        G->jerk_f[i] = sl ? (float)G->jerk[i] : G->jerk_f[i];
        G->s_f[i] = sl ? (float)G->s[i] : G->s_f[i];
        G->pa_f[i] = sl ? (float)G->pa[i] : G->pa_f[i];
        G->pd_f[i] = sl ? (float)G->pd[i] : G->pd_f[i];
    }
}

/* The SIMD step on the chunk of slipping lanes at i0 (kernel_vec.inc), in stages: herm_eval's
 * expressions in its order, cut into loops of their own, each over every slipping chunk
 * before the next begins, with the values between them in the group's arrays:
 *   predict_chunk: the predictor and 1/L at its x (xp, vp, il),
 *   force_chunk: the forces and the stiffness there (herm_forces: ap, dm, pncl),
 *   solve_chunk: the corrector (herm_solve: px1, pv1, pa1, pjr1, which the fallback also uses),
 *   slip_chunk: the event tests and the commit.
 * Why stages. One step is a chain about 130 cycles deep (a square root and two divisions in
 * it), about 500 instructions per 16 lanes with its tests and commit, and in one loop per chunk
 * the processor overlaps little of one chunk's chain with the next one's. In loops of short
 * chains more chunks overlap: isw_bench_kstep (bench/kstep.c) measures the staged step
 * 1.03-1.13x faster than the same parts chunk by chunk, and one chunk whose every step waits
 * on the last 1.25-1.5x slower than the staged step (so the overlap is still partial); 32-lane
 * chunks were no faster (docs/performance-history.md). Stored and loaded doubles are the same bits,
 * so the stages change no result. A lane without a jerk (jok 0) is computed on too, and falls back;
 * its values are not used. Inlined into each instruction set's step twice: with uconst 1 for groups
 * of the constant friction law only (all of Table 3), whose law is then a constant and its selects
 * fold away (5 % of the kernel's time), and with 0. (static inline, always inlined: the caller's
 * target attribute decides its code) */
#define R double
#define RN(name) name
#define RA(field) field
#define RFABS fabs
#include "kernel_stages.inc"
#undef R
#undef RN
#undef RA
#undef RFABS
/* ISW_METHOD_EVENT32's stages: the same, in float, on the float state (uconst 1). */
#define R float
#define RN(name) name##_f
#define RA(field) field##_f
#define RFABS fabsf
#include "kernel_stages.inc"
#undef R
#undef RN
#undef RA
#undef RFABS

/* kink_bound's margin over the roundings of kink_peak's search: they are of the order of
 * 1e-15 of the values, far below it. */
#define KINK_MARGIN 1.001

/* The lanes of the chunk at i0 that slip_chunk left to kink_peak: their peak, and the
 * commit slip_chunk's loop makes, per lane (about 0.4 % of the slipping lane-steps: a lane
 * passes x = 0 once per half cycle; a chunk that has one has about two). The same bits as the
 * fallback's slip_step_peak. The chunk's kink lanes are found as a bit mask by one loop over the
 * chunk, and only they are visited. With f32 the lane's float state is read and written here
 * directly: the double state, the running peaks and the float state it leaves are exactly what
 * lanes_to_double, the double commit and lanes_to_float in turn would leave, without their
 * loops. (always inlined: the caller's target attribute decides its code) */
static inline __attribute__((always_inline)) void
kink_commit(vgroup *G, int i0, double h, const double *ag0, const double *ag1, int f32)
{
    KERNEL_MEASURES("kink_commit");
    unsigned km = 0;
    /* slip_chunk's kink lanes: fb 4 (slipping, neither committed nor fallen back, across 0),
     * cleared here, before the fallback list reads fb */
    for (int j = 0; j < VCH; j++)
        km |= (unsigned)(G->fb[i0 + j] >> 2) << j;
    for (; km; km &= km - 1) {
        int i = i0 + __builtin_ctz(km);
        G->fb[i] = 0;
#ifdef KINK_HOOK
        KINK_HOOK(f32); /* tests only: a kink lane committed */
#endif
        double x0, v0, a0, j0, x1, v1, a1, j1, pa, pd;
        if (f32) { /* (lanes_to_double's values for a slipping lane) */
            double paf = G->pa_f[i], pdf = G->pd_f[i];
            x0 = G->x_f[i];
            v0 = G->v_f[i];
            a0 = G->acc_f[i];
            j0 = G->jerk_f[i];
            x1 = G->px1_f[i];
            v1 = G->pv1_f[i];
            a1 = G->pa1_f[i];
            j1 = G->pjr1_f[i];
            pa = paf > G->pa[i] ? paf : G->pa[i];
            pd = pdf > G->pd[i] ? pdf : G->pd[i];
            G->px1[i] = x1;
            G->pv1[i] = v1;
            G->pa1[i] = a1;
            G->pjr1[i] = j1;
            G->pncl[i] = 0;
        } else {
            x0 = G->x[i];
            v0 = G->v[i];
            a0 = G->acc[i];
            j0 = G->jerk[i];
            x1 = G->px1[i];
            v1 = G->pv1[i];
            a1 = G->pa1[i];
            j1 = G->pjr1[i];
            pa = G->pa[i];
            pd = G->pd[i];
        }
        double as0 = a0 + ag0[i], as1 = a1 + ag1[i], aas1 = fabs(as1);
        double pa1 = aas1 > pa ? aas1 : pa;
        /* (kink_peak only where its search can find a peak above pa1: most crossings of
         * x = 0, where the spring's force is 0, are far below the peak) */
        double kb =
            kink_bound(GROUP_P(G, i), v0, v1, a0, a1, h, 1.0, ag0[i], ag1[i], as0, j0, as1, j1);
        pa = kb * KINK_MARGIN <= pa1 ? pa1
                                     : kink_peak(GROUP_P(G, i), G->s[i], x0, v0, x1, v1, a0, a1, h,
                                                 1.0, ag0[i], ag1[i], as0, j0, as1, j1, pa1);
        pd = fabs(x1) > pd ? fabs(x1) : pd;
        G->x[i] = x1;
        G->v[i] = v1;
        G->acc[i] = a1;
        G->jerk[i] = j1;
        G->pa[i] = pa;
        G->pd[i] = pd;
        G->ncl[i] += G->pncl[i];
        G->nsteps[i]++;
        if (f32) { /* (lanes_to_float's: x1, v1, a1 and j1 are floats, exactly) */
            G->x_f[i] = (float)x1;
            G->v_f[i] = (float)v1;
            G->acc_f[i] = (float)a1;
            G->jerk_f[i] = (float)j1;
            G->s_f[i] = (float)G->s[i];
            G->pa_f[i] = (float)pa;
            G->pd_f[i] = (float)pd;
        }
    }
}

/* The fallback lanes pl[0..n) whose step slip_chunk found common but for the bound of |a_s|
 * (fb 2), which cannot rule out an interior peak above the running one (about 9 % of the
 * fallback lanes): the interior extrema of a_s's cubic Hermite (h the step) and the commit, as
 * the batch makes them for such a lane (no zero of v, the interval's Hermite step): its bits. */
static void peak_lanes(vgroup *G, const int *pl, int n, double h, const double *ag0,
                       const double *ag1)
{
    KERNEL_MEASURES("peak_lanes");
    for (int q = 0; q < n; q++) {
        int i = pl[q];
        double a1 = G->pa1[i], x1 = G->px1[i], ax1 = fabs(x1);
        double as0 = G->acc[i] + ag0[i], as1 = a1 + ag1[i], aas1 = fabs(as1);
        double pa1 = aas1 > G->pa[i] ? aas1 : G->pa[i];
        cub4 ca = hermite4(as0, G->jerk[i] * h, as1, G->pjr1[i] * h);
        double am = fabs(cubic_interior_absmax(ca.c0, ca.c1, ca.c2, ca.c3));
        G->pa[i] = am > pa1 ? am : pa1;
        G->x[i] = x1;
        G->v[i] = G->pv1[i];
        G->acc[i] = a1;
        G->jerk[i] = G->pjr1[i];
        G->pd[i] = ax1 > G->pd[i] ? ax1 : G->pd[i];
        G->ncl[i] += G->pncl[i];
        G->nsteps[i]++;
    }
}

/* ISW_METHOD_EVENT32's peak-only lanes pl[0..n) (fb 2 from slip_chunk_f): the float batch's
 * passes for such a lane, which are its gather, one segment over the whole step from the common
 * float step's end (no zero of v: mode 0; not across x = 0), the bound and the interior peak of
 * |a_s|, the commit and the scatter, with the batch's expressions in its order: its bits. The
 * lane slips on with its jerk, so only its float state, its running peaks (in both precisions,
 * the larger of the double and the float one, as the batch keeps them) and its step count
 * change: its double x, v, x'' and jerk stay lanes_to_double's to make (kernel.c, vgroup). The
 * caller sends these lanes here only where the float batch would have taken them
 * (kernel_vec.inc). t1 the step's end, agf0 and agf1 a_g in float. */
static inline __attribute__((always_inline)) void
peak_lanes_f(vgroup *G, const int *pl, int n, double t1, const float *agf0, const float *agf1)
{
    KERNEL_MEASURES("peak_lanes_f");
    const float T1 = (float)(t1 - G->tnow);
    for (int q = 0; q < n; q++) {
        int i = pl[q];
        /* the gather's */
        float paf = G->pa_f[i], pad = (float)G->pa[i], pdf = G->pd_f[i], pdd = (float)G->pd[i];
        float pa = paf > pad ? paf : pad, pd = pdf > pdd ? pdf : pdd;
        float g0 = agf0[i], g1 = agf1[i], a0 = G->acc_f[i], jr0 = G->jerk_f[i];
        float x1 = G->px1_f[i], a1 = G->pa1_f[i], jr1 = G->pjr1_f[i];
        /* the segment from t = 0 (relative to the step's start) and slip_step_peak's loops */
        float aga = ag_at_f(g0, g1, 0.0f, T1 - 0.0f, 0.0f), H = T1 - 0.0f;
        float as0 = a0 + aga, as1 = a1 + g1, aas1 = fabsf(as1);
        float pa1 = aas1 > pa ? aas1 : pa;
        float h3 = H * (float)ONE_THIRD;
        float b1 = fabsf(as0 + jr0 * h3), b2 = fabsf(as1 - jr1 * h3);
        int pk = !((b1 <= pa1) & (b2 <= pa1));
        cub4_f ca = hermite4_f(as0, jr0 * H, as1, jr1 * H);
        float am = fabsf(cubic_interior_absmax_f(ca.c0, ca.c1, ca.c2, ca.c3));
        float pab = pk & (am > pa1) ? am : pa1;
        float ax1 = fabsf(x1), pdb = ax1 > pd ? ax1 : pd;
        /* the scatter's */
        double pan = pab > G->pa[i] ? (double)pab : G->pa[i];
        double pdn = pdb > G->pd[i] ? (double)pdb : G->pd[i];
        G->pa[i] = pan;
        G->pd[i] = pdn;
        G->x_f[i] = x1;
        G->v_f[i] = G->pv1_f[i];
        G->acc_f[i] = a1;
        G->jerk_f[i] = jr1;
        G->pa_f[i] = (float)pan;
        G->pd_f[i] = (float)pdn;
        G->nsteps[i]++;
    }
}

/* The breakaways (kernel_break.inc), in double (the event method's) and in float
 * (ISW_METHOD_EVENT32's constant-law groups). BREAK_DENSE: kernel_break.inc's break_chunk. */
#define BREAK_DENSE 4
#define R double
#define RN(name) name
#define RA(field) field
#define K(c) (c)
#define RFABS fabs
#define BREAK_F32 0
#include "kernel_break.inc"
#undef R
#undef RN
#undef RA
#undef K
#undef RFABS
#undef BREAK_F32
#define R float
#define RN(name) name##_f
#define RA(field) field##_f
#define K(c) ((float)(c))
#define RFABS fabsf
#define BREAK_F32 1
#include "kernel_break.inc"
#undef R
#undef RN
#undef RA
#undef K
#undef RFABS
#undef BREAK_F32

/* The record's extremes, what decides for a stuck lane how long it stays stuck. From each
 * sample on: lo[k] and hi[k] are the least and greatest acc[j], j >= k, and 0 (the tail's a_g);
 * amax[k] the greatest |acc[j]|, j >= k. In block q of PARK_SHORT samples, j in [q PARK_SHORT,
 * (q + 1) PARK_SHORT) (fewer in the last): bl[q], bh[q], ba[q], the least, greatest and
 * greatest absolute acc[j]. */
typedef struct rest_tab {
    double *lo, *hi, *amax, *bl, *bh, *ba;
} rest_tab;

/* Steps between two passes of retire_at_rest (a lane found late only takes a few more of the
 * held loop's cheap steps), and the stays it parks lanes for: the pass before step k, k + 1 a
 * multiple of PARK_SHORT, parks for the PARK_SHORT samples of block (k + 1) / PARK_SHORT or the
 * PARK_LONG of it and the blocks after, and a parked lane comes back at a later pass. */
#define RETIRE_EVERY 32
#define PARK_SHORT 32
#define PARK_LONG 256
_Static_assert(RETIRE_EVERY == PARK_SHORT && PARK_LONG % PARK_SHORT == 0,
               "a stay that does not start at a block or end at a pass");
#define PARK_NONE 0x7fffffff /* (wake of a lane that is not parked) */
/* Whether lanes are parked (a test compares the group with and without) */
#ifndef PARK_ON
#define PARK_ON 1
#endif

static int rest_tab_init(rest_tab *T, const double *acc, size_t npts)
{
    size_t nb = (npts + PARK_SHORT - 1) / PARK_SHORT;
    T->lo = malloc((3 * npts + 3 * nb) * sizeof *T->lo);
    if (!T->lo) return -1;
    T->hi = T->lo + npts;
    T->amax = T->hi + npts;
    T->bl = T->amax + npts;
    T->bh = T->bl + nb;
    T->ba = T->bh + nb;
    double lo = 0.0, hi = 0.0, am = 0.0, l = 0.0, h = 0.0, m = 0.0;
    for (size_t k = npts; k-- > 0;) {
        double a = acc[k], aa = fabs(a);
        lo = a < lo ? a : lo;
        hi = a > hi ? a : hi;
        am = aa > am ? aa : am;
        T->lo[k] = lo;
        T->hi[k] = hi;
        T->amax[k] = am;
        int last = k + 1 == npts || (k + 1) % PARK_SHORT == 0; /* (the last of its block) */
        l = last || a < l ? a : l;
        h = last || a > h ? a : h;
        m = last || aa > m ? aa : m;
        T->bl[k / PARK_SHORT] = l;
        T->bh[k / PARK_SHORT] = h;
        T->ba[k / PARK_SHORT] = m;
    }
    return 0;
}

/* Before the step from sample k to k + 1 (at t, with t_end the record's end): bring back the
 * parked lanes due now, retire the group's stuck lanes that stay stuck to the end, and park
 * those that stay stuck through the next PARK_LONG or PARK_SHORT steps; returns whether a lane
 * is still live or parked. The held loop keeps a lane stuck while u = m (scale a_g) + F_sh
 * stays within +-F_f at each sample, and in the tail while |F_sh| <= F_f (a_g = 0). u, rounded
 * as the held loop rounds it, is monotone in the sample (every rounding is), so its values at
 * the least and greatest sample of a stretch decide it for every sample there, with the same
 * bits: lo[k] and hi[k] (and a_g = 0) for the rest of the analysis, sample k and the blocks from
 * k + 1 for the next steps. Such a lane is given what the held loop would have given it:
 * the steps, and the peak |a_g| (the largest |scale a| is |scale| times the largest |a|,
 * rounded: rounding is monotone) of the samples k + 1 on that the held loop takes as its a_g
 * at a step's end. A retired lane's result is then final, with t the record's end (it leaves
 * at the tail's first test, without a step); a parked lane leaves the group (live 0) until its
 * wake, the pass at the start of step k + PARK_LONG or PARK_SHORT (or the tail, when that is
 * the record's last sample), and comes back with t that step's start, so that the held loop
 * goes on where it would have been. The shortcut is exact: tests kernel, kernel_batch and
 * kernel_rest compare these paths with the scalar one, which steps every sample, and the last
 * also the group with and without parking. */
static inline __attribute__((always_inline)) int retire_at_rest(vgroup *G, const rest_tab *T,
                                                                const double *acc, size_t k,
                                                                size_t npts, double t, double t_end)
{
    KERNEL_MEASURES("retire_at_rest");
    int any = 0, nrest = 0, npark = 0, nwake = 0;
    const double lo = T->lo[k], hi = T->hi[k], am = T->amax[k + 1], a0 = acc[k];
    const int left = (int)(npts - 1 - k), wk = (int)k;
    /* (stays within the record's samples only, ending at its last sample at most; and wakes
     * within int) */
    const int pk = PARK_ON && npts < PARK_NONE / 2;
    const int ws = pk && k + PARK_SHORT < npts, wl = pk && k + PARK_LONG < npts;
    const size_t q0 = (k + 1) / PARK_SHORT; /* (k + 1 is its first sample: RETIRE_EVERY's) */
    const double ls = ws ? T->bl[q0] : 0.0, hs = ws ? T->bh[q0] : 0.0, as = ws ? T->ba[q0] : 0.0;
    double ll = ls, hl = hs, al = as;
    for (size_t q = q0 + 1; wl && q < q0 + PARK_LONG / PARK_SHORT; q++) {
        ll = T->bl[q] < ll ? T->bl[q] : ll;
        hl = T->bh[q] > hl ? T->bh[q] : hl;
        al = T->ba[q] > al ? T->ba[q] : al;
    }
    int last = -1;
    for (int c = 0; c < G->nw / VCH; c++) {
        /* (a chunk without stuck or parked lanes, whose flags are current, has nothing to do) */
        if (!(G->cheld[c] | G->cdirty[c] | G->cpark[c])) {
            any |= G->cslip[c];
            last = G->cslip[c] ? c : last;
            continue;
        }
        int nr = 0, np = 0, nw = 0, nleft = 0, an = 0, prev = last;
#pragma omp simd reduction(| : an) reduction(+ : nr, np, nw, nleft)
        for (int i = c * VCH; i < (c + 1) * VCH; i++) {
            int w = G->wake[i] <= wk;
            G->live[i] |= w;
            G->t[i] = w ? t : G->t[i];
            double sc = G->scale[i], m = G->m[i], fsh = G->fsh_st[i], ff = G->ff_st[i];
            int held = G->live[i] & G->stuck[i];
            int rest = held & stays_stuck(m, fsh, ff, sc * lo, sc * hi);
            int s0 = held & !rest & stays_stuck(m, fsh, ff, sc * a0, sc * a0);
            int pl = wl & s0 & stays_stuck(m, fsh, ff, sc * ll, sc * hl);
            int ps = ws & s0 & !pl & stays_stuck(m, fsh, ff, sc * ls, sc * hs);
            double pa = fabs(sc * (rest ? am : pl ? al : as));
            int gone = rest | pl | ps;
            G->pa[i] = gone & (pa > G->pa[i]) ? pa : G->pa[i];
            G->t[i] = rest ? t_end : G->t[i];
            G->nsteps[i] += rest ? left : pl ? PARK_LONG : ps ? PARK_SHORT : 0;
            G->wake[i] = pl ? wk + PARK_LONG : ps ? wk + PARK_SHORT : w ? PARK_NONE : G->wake[i];
            G->live[i] &= !gone;
            an |= G->live[i];
            nr += rest;
            np += pl | ps;
            nw += w;
            nleft += G->wake[i] != PARK_NONE;
        }
        G->cpark[c] = nleft;
        last = an | (nleft > 0) ? c : prev;
        G->cdirty[c] |= nr + np + nw > 0; /* (lanes left or came back: scanned again) */
        any |= an | (nleft > 0);
        nrest += nr;
        npark += np;
        nwake += nw;
    }
    G->nchl = last + 1;
#ifdef NCHL_HOOK
    NCHL_HOOK(G->nchl, G->nw / VCH); /* tests only */
#endif
#ifdef RETIRE_HOOK
    RETIRE_HOOK(nrest, any); /* tests only */
#endif
#ifdef PARK_HOOK
    PARK_HOOK(npark, nwake); /* tests only */
#endif
    return any;
}

/* (no double batched fallback on the baseline ISA: GCC 12 fails on it there, an internal
 * compiler error in gimple_expand_vec_cond_expr; the per-lane fallback gives the same bits. The
 * float one is there: ISW_METHOD_EVENT32's bits are the float batch's on every path) */
#define VEC_NAME vstep_generic
#define VEC_FLAGS chunk_flags
#define VEC_NAME32 vstep32_generic
#define VEC_BODY vstep_body_generic
#define VEC_BATCH32 vbatch32_generic
#define VEC_SCALE32 vscale32_generic
#define VEC_SCALE vscale_generic
#include "kernel_vec.inc"
#undef VEC_NAME
#undef VEC_FLAGS
#undef VEC_NAME32
#undef VEC_BODY
#undef VEC_BATCH32
#undef VEC_SCALE
#undef VEC_SCALE32
#if defined(__x86_64__) && defined(__GNUC__)
#define VEC_TARGET_ATTR __attribute__((target("avx2")))
#define VEC_NAME vstep_avx2
#define VEC_FLAGS chunk_flags
#define VEC_NAME32 vstep32_avx2
#define VEC_BODY vstep_body_avx2
#define VEC_SCALE32 vscale32_avx2
#define VEC_BATCH vbatch_avx2
#define VEC_BATCH32 vbatch32_avx2
#define VEC_SCALE vscale_avx2
#include "kernel_vec.inc"
#undef VEC_NAME
#undef VEC_FLAGS
#undef VEC_NAME32
#undef VEC_BODY
#undef VEC_SCALE
#undef VEC_SCALE32
#undef VEC_BATCH
#undef VEC_BATCH32
#undef VEC_TARGET_ATTR
#define VEC_TARGET_ATTR __attribute__((target("avx512f,avx512dq,prefer-vector-width=512")))
#define VEC_NAME vstep_avx512
#define VEC_FLAGS chunk_flags_avx512
#define VEC_NAME32 vstep32_avx512
#define VEC_BODY vstep_body_avx512
#define VEC_SCALE32 vscale32_avx512
#define VEC_BATCH vbatch_avx512
#define VEC_BATCH32 vbatch32_avx512
#define VEC_SCALE vscale_avx512
#include "kernel_vec.inc"
#undef VEC_NAME
#undef VEC_FLAGS
#undef VEC_NAME32
#undef VEC_BODY
#undef VEC_SCALE
#undef VEC_SCALE32
#undef VEC_BATCH
#undef VEC_BATCH32
#undef VEC_TARGET_ATTR
#endif

/* An instruction set's step and a_g scaling (kernel_vec.inc). */
typedef struct vpath {
    void (*step)(vgroup *G, double t1, double h, const double *ag0, const double *ag1);
    void (*scale)(const vgroup *G, double a, double *ag);
    /* ISW_METHOD_EVENT32's: a_g also in float */
    void (*step32)(vgroup *G, double t1, double h, const double *ag0, const double *ag1,
                   const float *agf0, const float *agf1);
    void (*scale32)(const vgroup *G, double a, double *ag, float *agf);
    /* retire_at_rest's pass */
    int (*rest)(vgroup *G, const rest_tab *T, const double *acc, size_t k, size_t npts, double t,
                double t_end);
} vpath;

static vpath vpath_for(isw_kpath p)
{
#if defined(__x86_64__) && defined(__GNUC__)
    if (p == ISW_KPATH_AVX512)
        return (vpath){vstep_avx512, vscale_avx512, vstep32_avx512, vscale32_avx512,
                       vstep_avx512_rest};
    if (p == ISW_KPATH_AVX2)
        return (vpath){vstep_avx2, vscale_avx2, vstep32_avx2, vscale32_avx2, vstep_avx2_rest};
#endif
    (void)p;
    return (vpath){vstep_generic, vscale_generic, vstep32_generic, vscale32_generic,
                   vstep_generic_rest};
}

/* Run the group's record and tail in lock step (the scalar run_one, lane-wise), then write
 * each real lane's result to out[idx[i]]. */
static void run_group(const isw_kopts *o, const vpath *P, vgroup *G, int nlive, const size_t *idx,
                      const double *acc, const rest_tab *T, size_t npts, double dt_s,
                      isw_result *out)
{
    int sub = o->substeps;
    double h = dt_s / sub, tprev = 0.0;
    double *a0 = G->a0, *a1 = G->a1, *ag0 = G->ag0, *ag1 = G->ag1;
    float *agf0 = G->agf0, *agf1 = G->agf1;
    G->uconst = 1;
    for (int i = 0; i < G->nw; i++)
        G->uconst &= !G->live[i] | (G->law[i] == ISW_LAW_CONST);
    /* ISW_METHOD_EVENT32: the float common step, on groups of the constant law */
    const int f32 = o->method == ISW_METHOD_EVENT32 && G->uconst;
    for (int i = 0; i < G->nw; i++) {
        double ag = G->scale[i] * acc[0], a = fabs(ag);
        int held = holds_first(G->m[i], G->fsh_st[i], G->ff_st[i], ag);
        G->pa[i] = held & (a > G->pa[i]) ? a : G->pa[i];
    }
    /* One step a sample interval (the default): a_g at its ends is the scaled samples, and a
     * step's end is the next one's start (the two buffers swap). */
    double *e0 = ag0, *e1 = ag1;
    float *ef0 = agf0, *ef1 = agf1;
    double t_end = (double)(npts - 1) * dt_s;
    for (int i = 0; i < G->nw; i++)
        G->wake[i] = PARK_NONE;
    for (int c = 0; c < VNCH; c++)
        G->cpark[c] = 0;
    G->nchl = G->nw / VCH;
    if (sub == 1) P->scale32(G, acc[0], e0, ef0);
    for (size_t k = 0; sub == 1 && k + 1 < npts; k++) {
        /* (the group is done once every lane is at rest for good) */
        if (k % RETIRE_EVERY == RETIRE_EVERY - 1) {
            KPROF_START();
            int any = P->rest(G, T, acc, k, npts, tprev, t_end);
            KPROF_MARK(REST, 1);
            if (!any) break;
        }
        double t1 = (double)(k + 1) * dt_s;
        G->tnow = tprev;
        KPROF_START();
        if (f32)
            P->scale32(G, acc[k + 1], e1, ef1);
        else
            P->scale(G, acc[k + 1], e1);
        KPROF_MARK(SCALE, 1);
        if (f32)
            P->step32(G, t1, t1 - tprev, e0, e1, ef0, ef1);
        else
            P->step(G, t1, t1 - tprev, e0, e1);
        tprev = t1;
        double *e = e0;
        e0 = e1;
        e1 = e;
        float *ef = ef0;
        ef0 = ef1;
        ef1 = ef;
    }
    for (size_t k = 0; sub > 1 && k + 1 < npts; k++) {
        double tk = (double)k * dt_s;
        for (int i = 0; i < G->nw; i++) {
            a0[i] = G->scale[i] * acc[k];
            a1[i] = G->scale[i] * acc[k + 1];
        }
        for (int j = 0; j < sub; j++) {
            double f0 = (double)j / sub, f1 = (double)(j + 1) / sub;
            double t1 = j + 1 == sub ? (double)(k + 1) * dt_s : tk + (double)(j + 1) * h;
            for (int i = 0; i < G->nw; i++) {
                ag0[i] = a0[i] + (a1[i] - a0[i]) * f0;
                ag1[i] = j + 1 == sub ? a1[i] : a0[i] + (a1[i] - a0[i]) * f1;
                agf0[i] = (float)ag0[i];
                agf1[i] = (float)ag1[i];
            }
            G->tnow = tprev;
            if (f32)
                P->step32(G, t1, t1 - tprev, ag0, ag1, agf0, agf1);
            else
                P->step(G, t1, t1 - tprev, ag0, ag1);
            tprev = t1;
        }
    }
    /* The tail (run_one's): a_g = 0; a lane leaves the group once at rest for good, and the
     * group stops when every lane has. The lanes parked to the record's end come back first. */
    int ntw = 0;
    for (int i = 0; i < G->nw; i++) {
        int w = G->wake[i] != PARK_NONE;
        G->live[i] |= w;
        G->t[i] = w ? tprev : G->t[i];
        G->cdirty[i / VCH] |= w;
        ntw += w;
    }
#ifdef PARK_TAIL_HOOK
    PARK_TAIL_HOOK(ntw); /* tests only */
#else
    (void)ntw;
#endif
    G->nchl = G->nw / VCH;
    size_t ntail = (size_t)ceil(o->tail_s / h - 1e-9);
    for (int c = 0; f32 && c < G->nw / VCH; c++)
        lanes_to_double(G, c * VCH, VCH);
    for (int i = 0; i < G->nw; i++) {
        G->L[i].in_tail = 1;
        ag0[i] = 0.0;
        agf0[i] = 0.0f;
        if (G->live[i] && !G->stuck[i]) {
            int n = 0;
            G->acc[i] = acc_eval(GROUP_P(G, i), 0.0, G->x[i], G->v[i], G->s[i], &n);
            G->ncl[i] += n;
        }
        G->jok[i] = 0;
    }
    for (int c = 0; f32 && c < G->nw / VCH; c++)
        lanes_to_float(G, c * VCH, VCH);
    tprev = t_end;
    for (size_t k = 0; k < ntail; k++) {
        int any = 0;
        for (int i = 0; i < G->nw; i++) {
            if (G->live[i] && G->stuck[i] && fabs(G->fsh_st[i]) <= G->ff_st[i]) {
                G->live[i] = 0;
                G->cdirty[i / VCH] = 1;
            }
            any |= G->live[i];
        }
        if (!any) break;
        double t1 = t_end + (double)(k + 1) * h;
        G->tnow = tprev;
        if (f32)
            P->step32(G, t1, t1 - tprev, ag0, ag0, agf0, agf0);
        else
            P->step(G, t1, t1 - tprev, ag0, ag0);
        tprev = t1;
    }
    for (int c = 0; f32 && c < G->nw / VCH; c++)
        lanes_to_double(G, c * VCH, VCH);
    for (int i = 0; i < nlive; i++) {
        lane *L = &G->L[i];
        G->t[i] = G->live[i] ? tprev : G->t[i];
        vgroup_to_lane(G, i);
        L->steps += (uint32_t)G->nsteps[i];
        L->events += (uint32_t)G->nev[i];
        count_clamps(L, G->ncl[i]);
        if (!(L->stuck && fabs(L->fsh_st) <= L->ff_st)) L->flags |= ISW_FLAG_UNSETTLED;
        finish(L, &out[idx[i]]);
    }
}

static isw_status check_args(const isw_kopts *o, size_t npts, double dt_s, isw_err *err)
{
    if (npts < 1) return isw_err_set(err, ISW_ERR_RANGE, "kernel: empty record");
    if (!(dt_s > 0.0) || !isfinite(dt_s))
        return isw_err_set(err, ISW_ERR_RANGE, "kernel: time step %g must be > 0", dt_s);
    if (o->substeps < 1)
        return isw_err_set(err, ISW_ERR_RANGE, "kernel: substeps %d must be >= 1", o->substeps);
    if (!(o->tail_s >= 0.0) || !isfinite(o->tail_s))
        return isw_err_set(err, ISW_ERR_RANGE, "kernel: tail %g s must be >= 0", o->tail_s);
    if ((unsigned)o->method > ISW_METHOD_ABS4)
        return isw_err_set(err, ISW_ERR_RANGE, "kernel: unknown method %d", (int)o->method);
    if (!isw_kpath_available(o->path))
        return isw_err_set(err, ISW_ERR_RANGE, "kernel: code path '%s' is not available here",
                           isw_kpath_name(o->path));
    return ISW_OK;
}

/* One pass over the record: max |acc|, and whether every sample is finite. */
static double scan_record(const double *acc, size_t npts, int *finite)
{
    double m = 0.0, sum = 0.0;
    for (size_t i = 0; i < npts; i++) {
        double a = fabs(acc[i]);
        m = a > m ? a : m;
        sum += acc[i] * 0.0; /* NaN or Inf anywhere makes the sum NaN */
    }
    *finite = sum == 0.0;
    return m;
}

/* The result of an analysis that failed before it started: no measures, only the flag. */
static void failed_result(isw_result *out, uint32_t flag)
{
    memset(out, 0, sizeof *out);
#define ISW_X_(id, key, name, unit, field, ...) out->field = NAN;
    ISW_MEASURE_LIST(ISW_X_)
#undef ISW_X_
    out->flags = flag;
}

/* N(x) = m g + K (L - h0) h1 / L has dN/dx = K h0 h1 x / L^3, of the sign of x for h0 >= 0:
 * the normal force is smallest at x = 0. So uplift anywhere means uplift at rest, and it is
 * decided once per analysis instead of in the time loop. */
static int uplift_result(const isw_iso *p, isw_result *out)
{
    if (p->h0_m >= 0.0 && isw_normal_kn(p, 0.0) > 0.0) return 0;
    failed_result(out, ISW_FLAG_UPLIFT);
    return 1;
}

/* Skip what cannot move: at x = 0, F_sh = 0, so a mass at rest stays at rest while
 * m |a_g| <= F_f(0); a_g is piecewise linear, so its largest magnitude is at a sample. When the
 * whole scaled record stays below that, the answer is a_s = a_g, x = 0 with no integration.
 * The margin keeps borderline cases (rounding in sub-step interpolation) on the integrated
 * path, which then gives the same answer. */
static int rigid_result(const isw_iso *p, double scale, double amax, double t_end, isw_result *out)
{
    double ff0 = isw_friction_ffh_kn(p, 0.0);
    double pa = fabs(scale * amax);
    if (!(p->mass_t * pa <= ff0 * (1.0 - 1e-12))) return 0;
    KERNEL_MEASURES("rigid_result (a structure that moves with the ground)");
    memset(out, 0, sizeof *out);
    out->peak_acc_mps2 = pa;
    out->t_end_s = t_end;
    return 1;
}

/* Clear the upper halves of the vector registers after a SIMD path, before the caller's
 * baseline-ISA code runs again: left in use, they made the SSE code after them in the same
 * thread (the scalar path, the generic SSE2 path, the caller's own) about 1.7x slower on the
 * development machine (AMD Zen 5; docs/performance-history.md). */
#if defined(__x86_64__) && defined(__GNUC__)
__attribute__((target("avx"))) static void clear_upper_state(void)
{
    __builtin_ia32_vzeroupper();
}
#else
static void clear_upper_state(void) {}
#endif

static int lane_key_cmp(const void *a, const void *b)
{
    const lane_key *p = a, *q = b;
    if (p->key != q->key) return p->key < q->key ? -1 : 1;
    return p->i < q->i ? -1 : p->i > q->i;
}

/* The order of a group's n lanes idx[0..n) (their analyses): by the ground acceleration at
 * which each breaks away from rest, F_f(0) / (m scale) in the record's units, then as given.
 * Lanes with equal ratios stick and slip at the same instants (without spring and damper
 * their motion over scale would be the same), so that in this order they share chunks: fewer
 * chunks slip, or hold stuck lanes, at a step, and retired lanes gather at the group's end
 * (retire_at_rest's nchl). A lane's bits do not depend on its place in the group. */
static void group_order(vgroup *G, size_t *idx, int n, const isw_iso *sets, const double *scale)
{
    lane_key *k = G->ord;
    for (int j = 0; j < n; j++) {
        lane L;
        lane_init(&L, &sets[idx[j]], scale[idx[j]]);
        k[j].key = L.ff_st / (L.m * scale[idx[j]]);
        k[j].i = idx[j];
    }
    qsort(k, (size_t)n, sizeof *k, lane_key_cmp);
    for (int j = 0; j < n; j++)
        idx[j] = k[j].i;
#ifdef GROUP_ORDER_HOOK
    GROUP_ORDER_HOOK(idx, n); /* tests only: another order */
#endif
}

isw_status isw_kernel_run(const isw_kopts *o, const isw_iso *sets, const double *scale_mps2,
                          size_t n, const double *acc, size_t npts, double dt_s, isw_result *out,
                          isw_err *err)
{
    isw_status st = check_args(o, npts, dt_s, err);
    if (st != ISW_OK) return st;
    int finite;
    double amax = scan_record(acc, npts, &finite), t_end = (double)(npts - 1) * dt_s;
    isw_kpath path = isw_kpath_resolve(o->path);
    int lanes = (o->method == ISW_METHOD_EVENT || o->method == ISW_METHOD_EVENT32) &&
                path != ISW_KPATH_SCALAR;
    int event = o->method != ISW_METHOD_PAPER; /* the converged methods */
    vpath P = vpath_for(path);
    /* The group is large (VW lanes of state and the batch's scratch): on the heap, once per
     * call, not on an OpenMP thread's stack. */
    vgroup *G = NULL;
    rest_tab T = {.lo = NULL};
    if (lanes) {
        G = aligned_alloc(64, (sizeof *G + 63) / 64 * 64);
        if (!G)
            return isw_err_set(err, ISW_ERR_NOMEM, "kernel: out of memory (%zu bytes)", sizeof *G);
        memset(&G->B, 0, sizeof G->B); /* the batch's padding lanes compute on these */
        memset(&G->K, 0, sizeof G->K); /* and break_lanes' */
        /* (only the one-step-per-sample loop retires lanes: see retire_at_rest) */
        if (o->substeps == 1 && rest_tab_init(&T, acc, npts)) {
            free(G);
            return isw_err_set(err, ISW_ERR_NOMEM, "kernel: out of memory (%zu bytes)",
                               9 * npts * sizeof(double));
        }
    }
    size_t *idx = G ? G->idx : NULL;
    int ng = 0;
    for (size_t i = 0; i < n; i++) {
        if (!finite || !isfinite(scale_mps2[i])) {
            failed_result(&out[i], ISW_FLAG_NONFINITE);
            continue;
        }
        if (uplift_result(&sets[i], &out[i])) continue;
        if (event && rigid_result(&sets[i], scale_mps2[i], amax, t_end, &out[i])) continue;
        if (!lanes) {
            lane L;
            lane_init(&L, &sets[i], scale_mps2[i]);
            run_one(o, &L, acc, npts, dt_s, &out[i]);
            continue;
        }
        idx[ng++] = i;
        if (ng == VW) {
            group_order(G, idx, ng, sets, scale_mps2);
            for (int j = 0; j < ng; j++)
                vgroup_set(G, j, &sets[idx[j]], scale_mps2[idx[j]], 1);
            G->nw = VW;
            run_group(o, &P, G, ng, idx, acc, &T, npts, dt_s, out);
            ng = 0;
        }
    }
    if (ng > 0) {
        int nlive = ng;
        group_order(G, idx, ng, sets, scale_mps2);
        for (int j = 0; j < ng; j++)
            vgroup_set(G, j, &sets[idx[j]], scale_mps2[idx[j]], 1);
        G->nw = (ng + VCH - 1) / VCH * VCH;
        for (; ng < G->nw; ng++)
            vgroup_set(G, ng, &sets[idx[0]], scale_mps2[idx[0]], 0);
        run_group(o, &P, G, nlive, idx, acc, &T, npts, dt_s, out);
    }
    free(T.lo);
    free(G);
    kprof_flush();
    if (lanes) clear_upper_state();
    return ISW_OK;
}

isw_status isw_kernel_simulate(const isw_kopts *o, const isw_iso *p, double scale_mps2,
                               const double *acc, size_t npts, double dt_s, isw_hist_fn fn,
                               void *user, isw_result *out, isw_err *err)
{
    isw_status st = check_args(o, npts, dt_s, err);
    if (st != ISW_OK) return st;
    int finite;
    double amax = scan_record(acc, npts, &finite);
    if (!finite || !isfinite(scale_mps2)) {
        failed_result(out, ISW_FLAG_NONFINITE);
        return ISW_OK;
    }
    if (uplift_result(p, out)) return ISW_OK;
    if (!fn && o->method != ISW_METHOD_PAPER &&
        rigid_result(p, scale_mps2, amax, (double)(npts - 1) * dt_s, out))
        return ISW_OK;
    lane L;
    lane_init(&L, p, scale_mps2);
    L.fn = fn;
    L.user = user;
    run_one(o, &L, acc, npts, dt_s, out);
    return ISW_OK;
}
