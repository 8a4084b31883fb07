/* test_herm.c - the event method's step between events, the two-point Hermite predictor-
 * corrector (herm_eval in kernel.c, compiled into this test): fourth order under step
 * refinement, against the closed form of the Coulomb-damped linear oscillator (h0 = 0, r = 0:
 * F_sh = K x, F_f constant) with a_g linear in time and a strong damper (the term a plain PEC
 * corrector leaves third order: checked to fail here), and by Richardson's ratio on the
 * nonlinear spring (h0 > 0) with the concave friction law. Each run stays in one slip
 * direction (checked), so only the smooth step is measured, no event. */
#include <math.h>
#include <stdio.h>

#include "kernel.c"

#include "check.h"

typedef struct runres {
    double x, v, a, j;
    int signok; /* v kept the slip direction's sign at every step end */
} runres;

/* n steps over [0, T] from (x0, v0) slipping in direction s, a_g = g0 + g1 t. */
static runres run(const isw_iso *p, double s, double x0, double v0, double g0, double g1, double T,
                  int n)
{
    lane L;
    lane_init(&L, p, 1.0);
    double h = T / n, x = x0, v = v0;
    double a = slip_acc(&L, g0, x, v, s);
    double j = slip_jerk(&L, x, v, a, s);
    runres r = {0, 0, 0, 0, 1};
    for (int k = 0; k < n; k++) {
        double t0 = k * h, t1 = (k + 1) * h;
        double x1, v1, a1, j1;
        herm(&L, x, v, a, j, g0 + g1 * t0, g0 + g1 * t1, h, s, &x1, &v1, &a1, &j1);
        x = x1;
        v = v1;
        a = a1;
        j = j1;
        r.signok &= s * v > 0.0;
    }
    r.x = x;
    r.v = v;
    r.a = a;
    r.j = j;
    return r;
}

/* m x'' + C x' + K x = -m (g0 + g1 t) - s F_f, underdamped: x(T), v(T). */
static void closed_form(const isw_iso *p, double s, double x0, double v0, double g0, double g1,
                        double T, double *xT, double *vT)
{
    double m = p->mass_t, K = p->k_kn_m, C = p->c_kns_m;
    double ff = p->mu0 * (m * p->g_mps2 + K * p->h1_m);         /* mu0 N, N = m g + K h1 */
    double B = -m * g1 / K, A = (-m * g0 - s * ff - C * B) / K; /* x_p = A + B t */
    double w0 = sqrt(K / m), z = C / (2.0 * sqrt(K * m)), wd = w0 * sqrt(1.0 - z * z);
    double sg = z * w0;
    double c1 = x0 - A, c2 = (v0 - B + sg * c1) / wd; /* x_h = e^{-sg t}(c1 cos + c2 sin) */
    double e = exp(-sg * T), co = cos(wd * T), si = sin(wd * T);
    *xT = A + B * T + e * (c1 * co + c2 * si);
    *vT = B + e * (-sg * (c1 * co + c2 * si) + wd * (-c1 * si + c2 * co));
}

int main(void)
{
    /* The linear oscillator: errors shrink 16x per halving of the step. */
    isw_iso p = isw_iso_default();
    p.h0_m = 0.0;
    p.r_per_m = 0.0;
    p.mu0 = 0.02;
    p.k_kn_m = 600.0;
    p.c_kns_m = 150.0;
    double s = 1.0, x0 = 0.05, v0 = 1.2, g0 = -2.0, g1 = 4.0, T = 0.4;
    double xe, ve;
    closed_form(&p, s, x0, v0, g0, g1, T, &xe, &ve);
    double ex[4], ev[4];
    for (int q = 0; q < 4; q++) {
        runres r = run(&p, s, x0, v0, g0, g1, T, 20 << q);
        CHECK(r.signok);
        ex[q] = fabs(r.x - xe);
        ev[q] = fabs(r.v - ve);
        printf("linear: %3d steps of %.4f s: |x err| %.3e m, |v err| %.3e m/s\n", 20 << q,
               T / (20 << q), ex[q], ev[q]);
    }
    /* at the record's step (20 ms here) already far below MODEL.md's 1 mm */
    CHECK(ex[0] < 1e-6);
    for (int q = 0; q < 3; q++) {
        double rx = ex[q] / ex[q + 1], rv = ev[q] / ev[q + 1];
        printf("linear: ratio at %d steps: x %.2f, v %.2f (fourth order: 16)\n", 20 << q, rx, rv);
        CHECK(rx > 12.0 && rx < 20.0);
        CHECK(rv > 12.0 && rv < 20.0);
    }

    /* The nonlinear spring and the concave law: Richardson's ratio of successive differences. */
    isw_iso pn = isw_iso_default(); /* K 100, h1 1.0, h0 0.8, mu0 0.005, r 0.01 */
    pn.k_kn_m = 400.0;
    pn.c_kns_m = 50.0;
    pn.r_per_m = 0.1;
    runres rn[4];
    for (int q = 0; q < 4; q++) {
        rn[q] = run(&pn, 1.0, 0.3, 0.8, -1.0, 2.0, 0.5, 20 << q); /* v > 0: x > 0.3, no kink */
        CHECK(rn[q].signok);
    }
    for (int q = 0; q < 2; q++) {
        double rx = fabs(rn[q].x - rn[q + 1].x) / fabs(rn[q + 1].x - rn[q + 2].x);
        double rv = fabs(rn[q].v - rn[q + 1].v) / fabs(rn[q + 1].v - rn[q + 2].v);
        double ra = fabs(rn[q].a - rn[q + 1].a) / fabs(rn[q + 1].a - rn[q + 2].a);
        printf("nonlinear: Richardson ratio at %d steps: x %.2f, v %.2f, x'' %.2f\n", 20 << q, rx,
               rv, ra);
        CHECK(rx > 12.0 && rx < 20.0);
        CHECK(rv > 12.0 && rv < 20.0);
        CHECK(ra > 12.0 && ra < 20.0);
    }
    /* The end's x'' and jerk (taken at the predicted x and the corrected v) agree with the
     * corrected state's. */
    {
        lane L;
        lane_init(&L, &pn, 1.0);
        runres r = rn[3];
        double a = slip_acc(&L, -1.0 + 2.0 * 0.5, r.x, r.v, 1.0);
        CHECK_NEAR(r.a, a, 1e-9);
        CHECK_NEAR(r.j, slip_jerk(&L, r.x, r.v, a, 1.0), 1e-7);
    }
    return check_report("herm");
}
