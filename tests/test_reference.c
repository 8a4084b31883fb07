/* test_reference.c - the independent reference integrator (reference.h) against closed forms
 * and against the kernel: its force laws against model.h and finite differences; a rigid case
 * that never slips; the h0 = 0 Coulomb oscillator under a constant ground acceleration, whose
 * turning points step by 2 F_f / K (linear decay) and whose event times are multiples of
 * pi / omega, record and tail; the linear viscous oscillator (no friction) under a rectangular
 * pulse, which never settles and whose Aitken residual is 0; a v that dips through zero and
 * back inside one record interval (MODEL.md's trap) with one step per interval; mirror
 * symmetry; agreement with isw_kernel_run at 64 sub-steps on synthetic records (both laws);
 * uplift, non-finite input and argument errors. */
#include <float.h>

#include "check.h"
#include "isosweep/kernel.h"
#include "isosweep/reference.h"

#include "kernel_fixtures.h"

static isw_result ref_run(const isw_iso *p, double scale, const double *a, size_t n, double dt)
{
    isw_ref_opts o = isw_ref_opts_default();
    isw_result r;
    memset(&r, 0, sizeof r);
    isw_err err = {0};
    isw_status st = isw_reference_run(&o, p, scale, a, n, dt, &r, &err);
    CHECK(st == ISW_OK);
    if (st != ISW_OK) fprintf(stderr, "reference: %s\n", err.msg);
    return r;
}

static isw_result kernel_run_m(isw_method m, const isw_iso *p, double scale, const double *a,
                               size_t n, double dt, int substeps)
{
    isw_kopts o = isw_kopts_default();
    o.method = m;
    o.substeps = substeps;
    o.path = ISW_KPATH_SCALAR; /* one analysis: the SIMD paths would step 63 padding lanes */
    isw_result r;
    memset(&r, 0, sizeof r);
    CHECK(isw_kernel_run(&o, p, &scale, 1, a, n, dt, &r, NULL) == ISW_OK);
    return r;
}

static isw_result kernel_run(const isw_iso *p, double scale, const double *a, size_t n, double dt,
                             int substeps)
{
    return kernel_run_m(ISW_METHOD_EVENT, p, scale, a, n, dt, substeps);
}

/* The reference's forces are its own: they must equal model.h's (eqs. 1-3, 6-9) to rounding,
 * and its derivatives (for the jerk of a_s) must match central differences. */
static void test_forces(void)
{
    isw_iso ps[4] = {iso(300, 0, 1.0, 0.8, 0.02, 0.03), iso(600, 0, 0.5, 0.1, 0.1, 0.1),
                     iso(100, 0, 1.0, 1.0, 0.005, 0.01), iso(100, 0, 1.0, 0.8, 0.001, 0)};
    ps[3].law = ISW_LAW_VAR;
    ps[3].vd_per_m = 0.002;
    static const double xs[] = {-1.7, -0.6, -0.05, 0.03, 0.4, 1.2, 2.5};
    for (int i = 0; i < 4; i++) {
        const isw_iso *p = &ps[i];
        for (size_t j = 0; j < sizeof xs / sizeof xs[0]; j++) {
            double x = xs[j], ff, n, dfsh, dff;
            double fsh = isw_reference_forces(p, x, &ff, &n, &dfsh, &dff);
            CHECK_REL(fsh, isw_spring_fsh_kn(p->k_kn_m, p->h1_m, p->h0_m, x), 1e-13);
            CHECK_REL(n, isw_normal_kn(p, x), 1e-13);
            CHECK_NEAR(ff, isw_friction_ffh_kn(p, x), 1e-12 * n);
            CHECK(fsh * x >= 0.0); /* restoring: same sign as x */
            double e = 1e-6, ffp, ffm;
            double fp = isw_reference_forces(p, x + e, &ffp, NULL, NULL, NULL);
            double fm = isw_reference_forces(p, x - e, &ffm, NULL, NULL, NULL);
            CHECK_NEAR(dfsh, (fp - fm) / (2 * e), 1e-6 * (1 + fabs(dfsh)));
            CHECK_NEAR(dff, (ffp - ffm) / (2 * e), 1e-6 * (1 + fabs(dff)));
        }
    }
}

/* Friction far above any inertia force: a_s = a_g, x = 0 throughout. */
static void test_rigid(void)
{
    size_t n = 1001;
    double *a = quake(n, 0.01, 3, 3.0);
    isw_iso p = iso(100, 0, 1.0, 0.8, 5.0, 0.0);
    isw_result r = ref_run(&p, 1.0, a, n, 0.01);
    double pga = 0;
    for (size_t i = 0; i < n; i++)
        pga = fabs(a[i]) > pga ? fabs(a[i]) : pga;
    CHECK(r.peak_acc_mps2 == pga);
    CHECK(r.peak_disp_m == 0.0 && r.residual_m == 0.0);
    CHECK(r.events == 0 && r.flags == 0);
    CHECK_NEAR(r.t_end_s, 10.0, 1e-12);
    free(a);
}

/* The closed form of the h0 = 0, r = 0, C = 0 oscillator (F_sh = K x, F_f = F constant) with
 * a_g = A constant: each slip in direction s is a half cosine about c = -(m A + s F) / K
 * lasting pi / omega, so the next turning point is 2 c - p; at it the structure sticks when
 * |m A + K p| <= F, else it reverses. a_s = -(K x + s F) / m is monotone in x on a slip, so its
 * extremes are at the two ends. Returns the time it sticks (after t0) and updates the
 * measures. */
static double coulomb_map(double m, double k, double f, double A, double t0, double *x, double *pa,
                          double *pd, unsigned *events)
{
    double u = m * A + k * *x, t = t0, om = sqrt(k / m);
    if (fabs(u) <= f) return t0;
    double s = u > 0 ? -1.0 : 1.0; /* breakaway towards D = -u */
    (*events)++;
    *pa = fmax(*pa, fabs(-(k * *x + s * f) / m));
    for (;;) {
        double c = -(m * A + s * f) / k;
        *x = 2 * c - *x;
        t += PI / om;
        (*events)++;
        *pa = fmax(*pa, fabs(-(k * *x + s * f) / m));
        *pd = fmax(*pd, fabs(*x));
        double d = -(m * A + k * *x);
        if (fabs(d) <= f) return t;
        s = d > 0 ? 1.0 : -1.0;
        *pa = fmax(*pa, fabs(-(k * *x + s * f) / m));
    }
}

static void test_coulomb(void)
{
    double dt = 0.01, A = 1.0, T = 40.0;
    size_t n = 4001;
    double *a = malloc(n * sizeof *a);
    for (size_t i = 0; i < n; i++)
        a[i] = A;
    isw_iso p = iso(100, 0, 1.0, 0.0, 0.01, 0.0);
    double m = p.mass_t, k = p.k_kn_m, f = p.mu0 * (m * p.g_mps2 + k * p.h1_m);
    double x = 0, pa = A, pd = 0;
    unsigned ev = 0;
    double t1 = coulomb_map(m, k, f, A, 0.0, &x, &pa, &pd, &ev);
    CHECK(t1 < T); /* stuck before the record ends (by design of the numbers) */
    unsigned ev_rec = ev;
    double t2 = coulomb_map(m, k, f, 0.0, T, &x, &pa, &pd, &ev); /* the tail */
    CHECK(ev_rec >= 4 && ev > ev_rec + 2);
    isw_result r = ref_run(&p, 1.0, a, n, dt);
    CHECK_REL(r.peak_disp_m, pd, 1e-9);
    CHECK_REL(r.peak_acc_mps2, pa, 1e-9);
    CHECK_NEAR(r.residual_m, x, 1e-9);
    CHECK_NEAR(r.t_end_s, t2, 1e-7);
    CHECK(r.events == ev);
    CHECK(r.flags == 0);
    /* a sign error in the friction would show here: F pushing along v instead of against it */
    CHECK(fabs(r.residual_m) <= f / k);
    free(a);
}

/* Linear viscous oscillator: mu0 = r = 0, h0 = 0 (no friction), a_g = A for 0 <= t <= T, then
 * 0 (the tail): x = e (g(t) - g(t - T) H(t - T)), e = -m A / K, g the unit step response. */
static void step_resp(double om, double z, double t, double *g, double *dg)
{
    double wd = om * sqrt(1 - z * z), ex = exp(-z * om * t);
    *g = 1 - ex * (cos(wd * t) + z * om / wd * sin(wd * t));
    *dg = ex * om * om / wd * sin(wd * t);
}

static void test_viscous(void)
{
    double dt = 0.01, A = 0.8, T = 10.0;
    size_t n = 1001;
    double *a = malloc(n * sizeof *a);
    for (size_t i = 0; i < n; i++)
        a[i] = A;
    isw_iso p = iso(200, 50, 1.0, 0.0, 0.0, 0.0);
    isw_result r = ref_run(&p, 1.0, a, n, dt);
    double m = p.mass_t, k = p.k_kn_m, c = p.c_kns_m, om = sqrt(k / m), z = c / (2 * sqrt(k * m));
    double e = -m * A / k, pa = A, pd = 0; /* a_s = a_g = A at t = 0, while still stuck */
    for (long i = 0; i <= 700000; i++) {   /* 1e-4 s grid over the record and the tail */
        double t = 1e-4 * (double)i, g, dg, x, v;
        step_resp(om, z, t, &g, &dg);
        x = e * g;
        v = e * dg;
        if (t > T) {
            step_resp(om, z, t - T, &g, &dg);
            x -= e * g;
            v -= e * dg;
        }
        pd = fmax(pd, fabs(x));
        pa = fmax(pa, fabs(-(k * x + c * v) / m));
    }
    CHECK_REL(r.peak_disp_m, pd, 1e-7);
    CHECK_REL(r.peak_acc_mps2, pa, 1e-7);
    CHECK(r.flags & ISW_FLAG_UNSETTLED); /* no friction: never at rest in finite time */
    CHECK(fabs(r.residual_m) < 1e-6);    /* Aitken is exact on a geometric decay to 0 */
    CHECK_NEAR(r.t_end_s, T + 60.0, 1e-9);
    free(a);
}

/* MODEL.md's trap: with K = 0 and C = 0, s v is the integral of (a_g - mu0 g) s-wise, so a
 * record that brings s v down to a minimum below 0 inside one interval and back up makes a
 * true stick and breakaway inside that interval. One step per interval (hmax = dt) must find
 * them, and agree with tiny steps and with the kernel at 64 sub-steps. */
static void test_dip(void)
{
    double dt = 0.02, ath = 0.1 * 9.81;
    double a[] = {0, ath + 0.9, ath - 1.0, ath + 1.0, ath - 1.0, 0, 0, 0};
    size_t n = sizeof a / sizeof a[0];
    isw_iso p = iso(0, 0, 1.0, 0.0, 0.1, 0.0);
    isw_ref_opts o = isw_ref_opts_default();
    o.hmax_s = dt;
    isw_result coarse, fine;
    CHECK(isw_reference_run(&o, &p, 1.0, a, n, dt, &coarse, NULL) == ISW_OK);
    o.hmax_s = 1e-4;
    CHECK(isw_reference_run(&o, &p, 1.0, a, n, dt, &fine, NULL) == ISW_OK);
    isw_result k64 = kernel_run(&p, 1.0, a, n, dt, 64);
    /* breakaway in interval 0, stick and breakaway inside interval 2, stick in interval 3:
     * at least 4 events */
    CHECK(fine.events >= 4);
    CHECK(coarse.events == fine.events);
    CHECK(k64.events == fine.events);
    CHECK_NEAR(coarse.residual_m, fine.residual_m, 1e-10);
    CHECK_NEAR(coarse.peak_disp_m, fine.peak_disp_m, 1e-10);
    CHECK_NEAR(k64.residual_m, fine.residual_m, 1e-9);
    CHECK_NEAR(k64.peak_disp_m, fine.peak_disp_m, 1e-9);
    /* the closed form up to the stick inside interval 2: s v at sample 2 is the area of
     * a_g - ath, and the stick comes when the interval's descending part has used it up */
    double S = 0.5 * 0.9 * dt * 0.9 / (0.9 + ath) + dt * (0.9 - 1.0) / 2;
    double tz = 0.5 * (dt - sqrt(dt * dt - 4 * S * dt));
    CHECK(S > 0 && tz > 0 && tz < 0.5 * dt); /* the dip is inside the interval's first half */
    CHECK(S < dt / 4);                       /* ...and deep enough to reach 0 */
}

/* Mirror symmetry: -a_g gives -x, the same peaks. */
static void test_mirror(void)
{
    size_t n = 1501;
    double *a = quake(n, 0.01, 5, 2.5), *b = malloc(n * sizeof *b);
    for (size_t i = 0; i < n; i++)
        b[i] = -a[i];
    isw_iso p = iso(300, 100, 0.5, 0.2, 0.01, 0.04);
    isw_result r1 = ref_run(&p, 1.0, a, n, 0.01), r2 = ref_run(&p, 1.0, b, n, 0.01);
    CHECK_REL(r1.peak_acc_mps2, r2.peak_acc_mps2, 1e-12);
    CHECK_REL(r1.peak_disp_m, r2.peak_disp_m, 1e-12);
    CHECK_NEAR(r1.residual_m, -r2.residual_m, 1e-12);
    CHECK(r1.events == r2.events);
    free(a);
    free(b);
}

/* The kernel (default method, 64 sub-steps) and the reference share no integration code;
 * they must agree far inside MODEL.md's tolerances, so a wrong sign or event rule on either
 * side fails here. */
static void test_kernel_agreement(void)
{
    size_t n = 2001;
    double dt = 0.01;
    double *a = quake(n, dt, 1, 3.0), *b = quake(n, 0.005, 2, 4.0);
    isw_iso ps[8] = {iso(100, 0, 1.0, 0.8, 0.005, 0.01),   iso(600, 250, 0.5, 0.1, 0.1, 0.1),
                     iso(300, 100, 1.0, 1.0, 0.02, 0.03),  iso(200, 50, 0.5, 0.5, 0.01, 0.02),
                     iso(500, 150, 1.0, 0.4, 0.005, 0.04), iso(100, 0, 1.0, 0.8, 0.001, 0),
                     iso(100, 10, 1.0, 0.8, 0.001, 0),     iso(400, 200, 0.5, 0.3, 0.1, 0.01)};
    for (int i = 5; i < 7; i++) { /* the variable law of the paper's Section 7 */
        ps[i].law = ISW_LAW_VAR;
        ps[i].vd_per_m = 0.002 + 0.001 * (i - 5);
    }
    for (int i = 0; i < 8; i++) {
        const double *rec = i % 2 ? b : a;
        double d = i % 2 ? 0.005 : dt;
        isw_result r = ref_run(&ps[i], 1.0, rec, n, d), k = kernel_run(&ps[i], 1.0, rec, n, d, 64);
        CHECK(r.peak_disp_m > 0.05); /* it moves */
        CHECK_REL(k.peak_acc_mps2, r.peak_acc_mps2, 1e-6);
        CHECK_REL(k.peak_disp_m, r.peak_disp_m, 1e-6);
        CHECK_NEAR(k.residual_m, r.residual_m, 1e-6);
        CHECK((k.flags & ISW_FLAG_UNSETTLED) == (r.flags & ISW_FLAG_UNSETTLED));
        if (ps[i].law == ISW_LAW_VAR) {
            CHECK(r.flags & ISW_FLAG_UNSETTLED); /* never sticks off-centre (MODEL.md) */
            CHECK(fabs(r.residual_m) < 1e-3);
        }
        /* the abs methods at one step per sample: within 0.1 % and 1 mm, inside MODEL.md's
         * 0.5 % and 2 mm against this reference */
        for (int m = ISW_METHOD_ABS2; m <= ISW_METHOD_ABS4; m++) {
            isw_result ka = kernel_run_m((isw_method)m, &ps[i], 1.0, rec, n, d, 1);
            CHECK_REL(ka.peak_acc_mps2, r.peak_acc_mps2, 1e-3);
            CHECK_REL(ka.peak_disp_m, r.peak_disp_m, 1e-3);
            CHECK_NEAR(ka.residual_m, r.residual_m, 1e-3);
            CHECK((ka.flags & ISW_FLAG_UNSETTLED) == (r.flags & ISW_FLAG_UNSETTLED));
        }
        if (!(fabs(k.peak_disp_m - r.peak_disp_m) <= 1e-6 * r.peak_disp_m))
            fprintf(stderr, "  case %d: reference %.9f %.9f %.9f, kernel %.9f %.9f %.9f\n", i,
                    r.peak_acc_mps2, r.peak_disp_m, r.residual_m, k.peak_acc_mps2, k.peak_disp_m,
                    k.residual_m);
    }
    free(a);
    free(b);
}

static void test_failures(void)
{
    double a[] = {0, 0.5, -0.5, 0.2, 0};
    isw_result r;
    isw_ref_opts o = isw_ref_opts_default();
    isw_iso p = iso(600, 0, 0.5, 30.0, 0.01, 0.01); /* the spring pushes the mass off: N < 0 */
    CHECK(isw_reference_run(&o, &p, 1.0, a, 5, 0.01, &r, NULL) == ISW_OK);
    CHECK(r.flags & ISW_FLAG_UPLIFT);
    CHECK(isnan(r.peak_acc_mps2) && isnan(r.peak_disp_m) && isnan(r.residual_m));
    p = iso(100, 0, 1.0, 0.8, 0.005, 0.01);
    a[2] = NAN;
    CHECK(isw_reference_run(&o, &p, 1.0, a, 5, 0.01, &r, NULL) == ISW_OK);
    CHECK(r.flags == ISW_FLAG_NONFINITE && isnan(r.residual_m));
    a[2] = -0.5;
    CHECK(isw_reference_run(&o, &p, INFINITY, a, 5, 0.01, &r, NULL) == ISW_OK);
    CHECK(r.flags == ISW_FLAG_NONFINITE);
    isw_err err = {0};
    CHECK(isw_reference_run(&o, &p, 1.0, a, 0, 0.01, &r, &err) == ISW_ERR_RANGE);
    CHECK_STR_CONTAINS(err.msg, "empty record");
    CHECK(isw_reference_run(&o, &p, 1.0, a, 5, 0.0, &r, &err) == ISW_ERR_RANGE);
    CHECK_STR_CONTAINS(err.msg, "time step");
    o.abs_tol = 0;
    CHECK(isw_reference_run(&o, &p, 1.0, a, 5, 0.01, &r, &err) == ISW_ERR_RANGE);
    o = isw_ref_opts_default();
    o.tail_s = -1;
    CHECK(isw_reference_run(&o, &p, 1.0, a, 5, 0.01, &r, &err) == ISW_ERR_RANGE);
    o = isw_ref_opts_default();
    p.mass_t = 0;
    CHECK(isw_reference_run(&o, &p, 1.0, a, 5, 0.01, &r, &err) == ISW_ERR_RANGE);
    /* a one-sample record: only the tail, from rest (nothing moves) */
    p = iso(100, 0, 1.0, 0.8, 0.005, 0.01);
    CHECK(isw_reference_run(&o, &p, 1.0, a, 1, 0.01, &r, NULL) == ISW_OK);
    CHECK(r.flags == 0 && r.peak_disp_m == 0.0 && r.t_end_s == 0.0);
}

int main(void)
{
    test_forces();
    test_rigid();
    test_coulomb();
    test_viscous();
    test_dip();
    test_mirror();
    test_kernel_agreement();
    test_failures();
    return check_report("reference");
}
