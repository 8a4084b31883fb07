/* test_kernel.c - the integrator against facts that hold whatever the implementation:
 * closed forms (rigid sticking, the h0 = 0 Coulomb oscillator, the linear viscous oscillator
 * under harmonic ground motion), mirror symmetry, energy balance, in-kernel scaling, batch ==
 * single, refinement, the variable law's zero residual, and argument errors. */
#include <float.h>

#include "check.h"
#include "isosweep/kernel.h"

#include "kernel_fixtures.h"

/* History collector. */
typedef struct hist {
    isw_hist_point *p;
    size_t n, cap;
} hist;

static int collect(const isw_hist_point *pt, void *user)
{
    hist *h = user;
    if (h->n == h->cap) {
        h->cap = h->cap ? 2 * h->cap : 1024;
        h->p = realloc(h->p, h->cap * sizeof *h->p);
    }
    h->p[h->n++] = *pt;
    return 0;
}

static void test_rigid(void)
{
    size_t n = 2001;
    double *a = quake(n, 0.01, 1, 3.0);
    isw_iso p = iso(100, 0, 1.0, 0.8, 10.0, 0.0); /* friction far above any inertia */
    isw_kopts o = isw_kopts_default();
    isw_result r;
    CHECK(isw_kernel_run(&o, &p, &(double){1.0}, 1, a, n, 0.01, &r, NULL) == ISW_OK);
    double pga = 0;
    for (size_t i = 0; i < n; i++)
        pga = fabs(a[i]) > pga ? fabs(a[i]) : pga;
    CHECK(r.peak_acc_mps2 == pga);
    CHECK(r.peak_disp_m == 0.0);
    CHECK(r.residual_m == 0.0);
    CHECK(r.events == 0);
    CHECK(r.flags == 0);
    free(a);
}

/* h0 = 0, r = 0: F_sh = K x and N = m g + K h1 are exact, F_f = mu0 N is constant: the Coulomb
 * oscillator. Under a step a_g = A the mass slips, then sticks; released at the record's end it
 * vibrates freely: turning points shrink by 2 F_f / K per half cycle, half a natural period
 * apart, and it stops at the first turning point with |K x| <= F_f. */
static void test_coulomb(void)
{
    isw_iso p = iso(100, 0, 1.0, 0.0, 0.01, 0.0);
    double m = p.mass_t, k = p.k_kn_m;
    double ff = p.mu0 * (m * p.g_mps2 + k * p.h1_m);
    double A = 7.3 * ff / m, dt = 0.01;
    size_t n = 4001;
    double *a = malloc(n * sizeof *a);
    for (size_t i = 0; i < n; i++)
        a[i] = A;
    double t_end = (double)(n - 1) * dt;
    isw_kopts o = isw_kopts_default();
    hist h = {0};
    isw_result r;
    CHECK(isw_kernel_simulate(&o, &p, 1.0, a, n, dt, collect, &h, &r, NULL) == ISW_OK);
    /* First half cycle from rest under the step: x = x_e (1 - cos w t), x_e = (F_f - m A)/K. */
    double w = sqrt(k / m), xe = (ff - m * A) / k;
    size_t i1 = 0;
    while (i1 < h.n && !(h.p[i1].t_s > 0 && h.p[i1].v_mps == 0.0))
        i1++;
    CHECK(i1 < h.n);
    if (i1 < h.n) {
        CHECK_NEAR(h.p[i1].t_s, PI / w, 1e-7);
        CHECK_NEAR(h.p[i1].x_m, 2 * xe, 1e-9);
    }
    /* Tail: turning points (v == 0 after t_end). */
    double tp[64], tt[64];
    size_t ntp = 0;
    for (size_t i = 0; i < h.n && ntp < 64; i++) {
        if (h.p[i].t_s > t_end && h.p[i].v_mps == 0.0 && (ntp == 0 || h.p[i].t_s > tt[ntp - 1])) {
            tp[ntp] = h.p[i].x_m;
            tt[ntp++] = h.p[i].t_s;
        }
    }
    CHECK(ntp >= 3);
    /* The start of the tail: the stuck position at t_end. */
    double x0 = 0;
    for (size_t i = 0; i < h.n; i++)
        if (h.p[i].t_s <= t_end) x0 = h.p[i].x_m;
    CHECK(fabs(k * x0 + m * A) <= ff * (1 + 1e-12)); /* it had stuck under the step */
    double prev = x0;
    for (size_t j = 0; j < ntp; j++) {
        /* the mirror image of the last turning point about the centre -sign(x) F_f / K */
        CHECK_NEAR(tp[j], -prev + (prev > 0 ? 2 : -2) * ff / k, 1e-9);
        CHECK_NEAR(tt[j] - (j ? tt[j - 1] : t_end), PI / w, 1e-7);
        prev = tp[j];
    }
    /* It stops at the first turning point inside the stick band, and that is the residual. */
    CHECK(fabs(k * tp[ntp - 1]) <= ff);
    CHECK(ntp < 2 || fabs(k * tp[ntp - 2]) > ff);
    CHECK_NEAR(r.residual_m, tp[ntp - 1], 1e-15);
    CHECK(!(r.flags & ISW_FLAG_UNSETTLED));
    /* Peak |x| is the first turning point of the step response, 2 |x_e|. */
    CHECK_NEAR(r.peak_disp_m, 2 * fabs(xe), 1e-9);
    /* Peak |a_s|: at that first stick, a_s jumps from (K |2 x_e| + F_f)/m down to A. */
    CHECK_NEAR(r.peak_acc_mps2, (k * 2 * fabs(xe) + ff) / m, 1e-9);
    free(h.p);
    free(a);
}

/* No friction, h0 = 0: m x'' + C x' + K x = -m A sin(W t); the steady state has amplitude
 * X = m A / sqrt((K - m W^2)^2 + (C W)^2) and a_s amplitude X sqrt(K^2 + (C W)^2) / m. */
static void test_linear_harmonic(void)
{
    isw_iso p = iso(100, 100, 1.0, 0.0, 0.0, 0.0);
    double m = p.mass_t, k = p.k_kn_m, c = p.c_kns_m, A = 1.0, W = 1.0, dt = 0.005;
    size_t n = 30001; /* 150 s: the transient decays as exp(-C t / 2m) = e^-25 */
    double *a = malloc(n * sizeof *a);
    for (size_t i = 0; i < n; i++)
        a[i] = A * sin(W * (double)i * dt);
    isw_kopts o = isw_kopts_default();
    o.tail_s = 0;
    hist h = {0};
    isw_result r;
    CHECK(isw_kernel_simulate(&o, &p, 1.0, a, n, dt, collect, &h, &r, NULL) == ISW_OK);
    double X = m * A / sqrt((k - m * W * W) * (k - m * W * W) + (c * W) * (c * W));
    double As = X * sqrt(k * k + c * W * c * W) / m;
    double phi = atan2(c * W, k - m * W * W);
    double xmax = 0, amax = 0, err = 0;
    for (size_t i = 0; i < h.n; i++) {
        double t = h.p[i].t_s;
        if (t < 100 || t > (double)(n - 1) * dt) continue;
        xmax = fabs(h.p[i].x_m) > xmax ? fabs(h.p[i].x_m) : xmax;
        amax = fabs(h.p[i].as_mps2) > amax ? fabs(h.p[i].as_mps2) : amax;
        double xs = -X * sin(W * t - phi);
        err = fabs(h.p[i].x_m - xs) > err ? fabs(h.p[i].x_m - xs) : err;
    }
    CHECK_REL(xmax, X, 1e-5);
    CHECK_REL(amax, As, 1e-4);
    CHECK(err < 1e-5 * X); /* phase and amplitude of the whole steady state */
    free(h.p);
    free(a);
}

static void test_mirror_and_scale(void)
{
    size_t n = 3001;
    double *a = quake(n, 0.01, 7, 1.0), *b = malloc(n * sizeof *b), *c2 = malloc(n * sizeof *c2);
    for (size_t i = 0; i < n; i++) {
        b[i] = -a[i];
        c2[i] = a[i] * 6.5;
    }
    isw_iso ps[4] = {iso(100, 0, 1.0, 0.8, 0.005, 0.01), iso(600, 250, 0.5, 0.1, 0.1, 0.1),
                     iso(200, 50, 1.0, 0.4, 0.02, 0.0), iso(100, 0, 1.0, 0.8, 0.001, 0.0)};
    ps[3].law = ISW_LAW_VAR;
    ps[3].vd_per_m = 0.003;
    isw_kopts o = isw_kopts_default();
    for (int method = 0; method < 2; method++) {
        o.method = (isw_method)method;
        for (int i = 0; i < 4; i++) {
            isw_result r1, r2, r3;
            double s = 6.5;
            CHECK(isw_kernel_run(&o, &ps[i], &s, 1, a, n, 0.01, &r1, NULL) == ISW_OK);
            CHECK(isw_kernel_run(&o, &ps[i], &s, 1, b, n, 0.01, &r2, NULL) == ISW_OK);
            CHECK(isw_kernel_run(&o, &ps[i], &(double){1.0}, 1, c2, n, 0.01, &r3, NULL) == ISW_OK);
            CHECK(r1.peak_acc_mps2 == r2.peak_acc_mps2);
            CHECK(r1.peak_disp_m == r2.peak_disp_m);
            CHECK(r1.residual_m == -r2.residual_m);
            CHECK(r1.peak_acc_mps2 == r3.peak_acc_mps2);
            CHECK(r1.peak_disp_m == r3.peak_disp_m);
            CHECK(r1.residual_m == r3.residual_m);
            CHECK(r1.peak_disp_m > 0.01); /* the case really slid */
        }
    }
    free(a);
    free(b);
    free(c2);
}

static void test_batch_equals_single(void)
{
    size_t n = 2001;
    double *a = quake(n, 0.01, 3, 1.0);
    enum { NB = 11 };
    isw_iso ps[NB];
    double sc[NB];
    for (int i = 0; i < NB; i++) {
        ps[i] = iso(100 + 50 * i, 25.0 * (i % 3), 1.0, 0.1 * (i % 9), 0.005 * (1 + i % 4),
                    0.01 * (i % 5));
        sc[i] = 1.0 + 0.7 * i;
    }
    isw_result rb[NB];
    isw_kopts o = isw_kopts_default();
    CHECK(isw_kernel_run(&o, ps, sc, NB, a, n, 0.01, rb, NULL) == ISW_OK);
    for (int i = 0; i < NB; i++) {
        isw_result r;
        CHECK(isw_kernel_simulate(&o, &ps[i], sc[i], a, n, 0.01, NULL, NULL, &r, NULL) == ISW_OK);
        CHECK(memcmp(&r, &rb[i], sizeof r) == 0);
    }
    free(a);
}

/* Energy balance on a random record: input = kinetic + spring + viscous + friction. */
static void test_energy(void)
{
    size_t n = 4001;
    double dt = 0.01;
    double *a = quake(n, dt, 11, 4.0);
    isw_iso cases[3] = {iso(100, 50, 1.0, 0.8, 0.005, 0.01), iso(400, 0, 0.5, 0.2, 0.02, 0.1),
                        iso(100, 10, 1.0, 0.8, 0.001, 0.0)};
    cases[2].law = ISW_LAW_VAR;
    cases[2].vd_per_m = 0.002;
    for (int ic = 0; ic < 3; ic++) {
        isw_iso p = cases[ic];
        isw_kopts o = isw_kopts_default();
        o.substeps = 8;
        hist h = {0};
        isw_result r;
        CHECK(isw_kernel_simulate(&o, &p, 1.0, a, n, dt, collect, &h, &r, NULL) == ISW_OK);
        double ein = 0, evis = 0, efr = 0, m = p.mass_t;
        for (size_t i = 1; i < h.n; i++) {
            double d = h.p[i].t_s - h.p[i - 1].t_s;
            const isw_hist_point *q0 = &h.p[i - 1], *q1 = &h.p[i];
            ein += -0.5 * d * m * (q0->ag_mps2 * q0->v_mps + q1->ag_mps2 * q1->v_mps);
            evis += 0.5 * d * p.c_kns_m * (q0->v_mps * q0->v_mps + q1->v_mps * q1->v_mps);
            efr += 0.5 * d * (q0->ff_kn * fabs(q0->v_mps) + q1->ff_kn * fabs(q1->v_mps));
        }
        const isw_hist_point *e = &h.p[h.n - 1];
        double l = sqrt(p.h1_m * p.h1_m + e->x_m * e->x_m);
        double espr =
            0.5 * p.k_kn_m * ((l - p.h0_m) * (l - p.h0_m) - (p.h1_m - p.h0_m) * (p.h1_m - p.h0_m));
        double ekin = 0.5 * m * e->v_mps * e->v_mps;
        double bal = ein - (ekin + espr + evis + efr);
        fprintf(stderr,
                "energy case %d: in %.6g kin %.3g spring %.6g visc %.6g fric %.6g "
                "imbalance %.3g (%.2e)\n",
                ic, ein, ekin, espr, evis, efr, bal, fabs(bal) / ein);
        CHECK(ein > 1.0);
        CHECK(fabs(bal) <= 2e-4 * ein);
        free(h.p);
    }
    free(a);
}

/* Refining the step changes nothing beyond MODEL.md's tolerance; the paper's scheme is worse. */
static void test_refinement(void)
{
    size_t n = 3001;
    double dt = 0.01;
    double *a = quake(n, dt, 5, 5.0);
    isw_iso ps[3] = {iso(100, 0, 1.0, 0.8, 0.005, 0.01), iso(300, 100, 0.5, 0.3, 0.01, 0.03),
                     iso(600, 250, 1.0, 0.1, 0.1, 0.1)};
    double worst_ev = 0, worst_pa = 0;
    for (int i = 0; i < 3; i++) {
        isw_kopts o = isw_kopts_default();
        isw_result r1, r16, rp;
        CHECK(isw_kernel_run(&o, &ps[i], &(double){1.0}, 1, a, n, dt, &r1, NULL) == ISW_OK);
        o.substeps = 16;
        CHECK(isw_kernel_run(&o, &ps[i], &(double){1.0}, 1, a, n, dt, &r16, NULL) == ISW_OK);
        o.substeps = 1;
        o.method = ISW_METHOD_PAPER;
        CHECK(isw_kernel_run(&o, &ps[i], &(double){1.0}, 1, a, n, dt, &rp, NULL) == ISW_OK);
        CHECK_REL(r1.peak_acc_mps2, r16.peak_acc_mps2, 1e-3);
        CHECK_REL(r1.peak_disp_m, r16.peak_disp_m, 1e-3);
        CHECK_NEAR(r1.residual_m, r16.residual_m, 1e-3);
        double e1 = fabs(r1.peak_disp_m - r16.peak_disp_m) / r16.peak_disp_m;
        double ep = fabs(rp.peak_disp_m - r16.peak_disp_m) / r16.peak_disp_m;
        worst_ev = e1 > worst_ev ? e1 : worst_ev;
        worst_pa = ep > worst_pa ? ep : worst_pa;
    }
    fprintf(stderr, "refinement: worst peak-disp error event %.2e, paper %.2e\n", worst_ev,
            worst_pa);
    CHECK(worst_pa > 10 * worst_ev);
    free(a);
}

/* The abs methods (slip steps over 1-4 intervals in absolute coordinates): over one interval
 * the step is the event method's algebra (abs1 agrees with it to round-off); over 2-4 it stays
 * within MODEL.md's 0.1 % / 1 mm of the event method at 16 sub-steps, also with the strongest
 * damper of Table 3 (C = 250), and it takes fewer steps. */
static void test_abs(void)
{
    size_t n = 3001;
    double dt = 0.01;
    double *a = quake(n, dt, 5, 5.0);
    isw_iso ps[4] = {iso(100, 0, 1.0, 0.8, 0.005, 0.01), iso(300, 100, 0.5, 0.3, 0.01, 0.03),
                     iso(600, 250, 1.0, 0.1, 0.1, 0.1), iso(200, 250, 0.5, 0.2, 0.02, 0.03)};
    double worst[5] = {0};
    for (int i = 0; i < 4; i++) {
        isw_kopts o = isw_kopts_default();
        isw_result r1, r16, ra;
        CHECK(isw_kernel_run(&o, &ps[i], &(double){1.0}, 1, a, n, dt, &r1, NULL) == ISW_OK);
        o.substeps = 16;
        CHECK(isw_kernel_run(&o, &ps[i], &(double){1.0}, 1, a, n, dt, &r16, NULL) == ISW_OK);
        for (int span = 1; span <= 4; span++) {
            o = isw_kopts_default();
            o.method = (isw_method)(ISW_METHOD_ABS1 + span - 1);
            CHECK(isw_kernel_run(&o, &ps[i], &(double){1.0}, 1, a, n, dt, &ra, NULL) == ISW_OK);
            CHECK(!(ra.flags & ISW_FLAG_FAILED));
            const isw_result *ref = span == 1 ? &r1 : &r16;
            double tol = span == 1 ? 1e-9 : 1e-3;
            CHECK_REL(ra.peak_acc_mps2, ref->peak_acc_mps2, tol);
            CHECK_REL(ra.peak_disp_m, ref->peak_disp_m, tol);
            CHECK_NEAR(ra.residual_m, ref->residual_m, span == 1 ? 1e-9 : 1e-3);
            double e = fabs(ra.peak_disp_m - ref->peak_disp_m) / ref->peak_disp_m;
            worst[span] = e > worst[span] ? e : worst[span];
            if (span == 1) CHECK(ra.steps == r1.steps);
            if (span > 1) CHECK(ra.steps < r1.steps);
        }
    }
    fprintf(stderr,
            "abs: worst peak-disp error abs1 vs event %.2e, abs2-4 vs event:16 %.2e %.2e %.2e\n",
            worst[1], worst[2], worst[3], worst[4]);
    CHECK(isw_method_parse("abs3") == ISW_METHOD_ABS3);
    CHECK(strcmp(isw_method_name(ISW_METHOD_ABS4), "abs4") == 0);
    CHECK(isw_method_parse("abs5") == -1 && isw_method_parse("abs") == -1 &&
          isw_method_parse("abs22") == -1);
    free(a);
}

/* The variable law never sticks off-centre: its residual is the limit, essentially 0. */
static void test_variable_law(void)
{
    size_t n = 3001;
    double *a = quake(n, 0.01, 9, 6.0);
    isw_iso p = iso(100, 0, 1.0, 0.8, 0.001, 0.0);
    p.law = ISW_LAW_VAR;
    for (int iv = 1; iv <= 3; iv++) {
        p.vd_per_m = 0.001 * iv;
        isw_kopts o = isw_kopts_default();
        isw_result r;
        CHECK(isw_kernel_run(&o, &p, &(double){1.0}, 1, a, n, 0.01, &r, NULL) == ISW_OK);
        CHECK(r.peak_disp_m > 0.05);
        CHECK(fabs(r.residual_m) < 1e-3);
        CHECK(!(r.flags & ISW_FLAG_FAILED));
    }
    /* Slow oscillations that turn only twice in the tail still extrapolate to ~0: the Aitken
     * limit uses the record's last turning point too (the mean of two would be biased). */
    p.vd_per_m = 0.001;
    for (int k = 1; k <= 6; k++) {
        isw_kopts o = isw_kopts_default();
        isw_result r;
        double sc = 1.5 * k;
        CHECK(isw_kernel_run(&o, &p, &sc, 1, a, n, 0.01, &r, NULL) == ISW_OK);
        CHECK(fabs(r.residual_m) < 2e-3);
    }
    /* A loose spring (h0 = h1) makes the closed form negative near the centre: clamped. */
    p.h0_m = 1.0;
    isw_result r;
    isw_kopts o = isw_kopts_default();
    CHECK(isw_kernel_run(&o, &p, &(double){1.0}, 1, a, n, 0.01, &r, NULL) == ISW_OK);
    CHECK(r.flags & ISW_FLAG_CLAMPED);
    CHECK(r.clamped > 0);
    free(a);
}

/* Where F_f's |x| terms bend a_s at x = 0 (the variable law, and the constant law's r), a_s's
 * jerk jumps where a slip passes 0, and one cubic over such a step missed the peak next to the
 * crossing: with heavy damping by up to 0.1 % at one step per sample on a FEMA record (K 200,
 * C 200, h0/h1 0.8, Vd 0.001), and by 1.3e-4 (constant law) and 3.6e-4 (variable) here. Each
 * side is searched on its own (kink_peak), and the peak is within 1e-4 of 64 sub-steps again
 * (5e-5 and 3e-5 in a wider scan of K, C, h0, r, Vd and scales). */
static void test_kink_peak(void)
{
    size_t n = 3001;
    double dt = 0.01, worst = 0;
    isw_iso ps[3] = {iso(200, 200, 1.0, 0.5, 0.001, 0.0), iso(400, 50, 1.0, 0.5, 0.001, 0.0),
                     iso(400, 250, 1.0, 0.5, 0.005, 0.05)};
    ps[0].law = ps[1].law = ISW_LAW_VAR;
    ps[0].vd_per_m = 0.003;
    ps[1].vd_per_m = 0.001;
    double *a = quake(n, dt, 3, 1.0);
    for (int i = 0; i < 3; i++)
        for (double sc = 0.3; sc < 5; sc *= 2) {
            isw_kopts o = isw_kopts_default();
            isw_result r1, r64;
            CHECK(isw_kernel_run(&o, &ps[i], &sc, 1, a, n, dt, &r1, NULL) == ISW_OK);
            o.substeps = 64;
            CHECK(isw_kernel_run(&o, &ps[i], &sc, 1, a, n, dt, &r64, NULL) == ISW_OK);
            double e = fabs(r1.peak_acc_mps2 - r64.peak_acc_mps2) / r64.peak_acc_mps2;
            worst = e > worst ? e : worst;
        }
    free(a);
    fprintf(stderr, "kink: worst peak-acc error at one step per sample %.2e (64 sub-steps)\n",
            worst);
    CHECK(worst < 1e-4);
}

/* Every SIMD path gives the scalar reference's bits (no FMA, no reassociation; MODEL.md). */
static void test_paths_identical(void)
{
    size_t n = 3001;
    double *a = quake(n, 0.01, 21, 1.0);
    enum { NB = 150 };
    isw_iso ps[NB];
    double sc[NB];
    static const double ks[] = {100, 300, 600}, cs[] = {0, 100, 250}, mus[] = {0.005, 0.02, 0.1};
    for (int i = 0; i < NB; i++) {
        int c = i / 10;
        ps[i] = iso(ks[c % 3], cs[(c / 3) % 3], c % 2 ? 0.5 : 1.0, 0.1 * (c % 5), mus[c % 3],
                    0.01 * (c % 4));
        if (c == 14) {
            ps[i].law = ISW_LAW_VAR;
            ps[i].vd_per_m = 0.003;
            ps[i].h0_m = 0.9;
        }
        sc[i] = 9.81 * 0.1 * (double)(1 + i % 10);
    }
    static isw_result ref[NB], got[NB];
    isw_kopts o = isw_kopts_default();
    o.path = ISW_KPATH_SCALAR;
    CHECK(isw_kernel_run(&o, ps, sc, NB, a, n, 0.01, ref, NULL) == ISW_OK);
    long moved = 0;
    for (int i = 0; i < NB; i++)
        moved += ref[i].events > 0;
    CHECK(moved > NB / 2);
    for (int path = ISW_KPATH_GENERIC; path <= ISW_KPATH_AVX512; path++) {
        if (!isw_kpath_available((isw_kpath)path)) {
            CHECK_SKIP_CASE("path %s not available on this CPU: not compared",
                            isw_kpath_name((isw_kpath)path));
            continue;
        }
        o.path = (isw_kpath)path;
        CHECK(isw_kernel_run(&o, ps, sc, NB, a, n, 0.01, got, NULL) == ISW_OK);
        int same = 1;
        for (int i = 0; i < NB; i++)
            same &= memcmp(&ref[i], &got[i], sizeof ref[i]) == 0;
        CHECK(same);
        fprintf(stderr, "path %s: %s\n", isw_kpath_name((isw_kpath)path),
                same ? "bit-identical to scalar" : "DIFFERS");
    }
    CHECK(isw_kpath_parse("avx512") == ISW_KPATH_AVX512);
    CHECK(isw_kpath_parse("sse9") == -1);
    free(a);
}

static void test_errors(void)
{
    double a[3] = {0, 1, 0};
    isw_iso p = isw_iso_default();
    isw_kopts o = isw_kopts_default();
    isw_result r;
    isw_err err = {0};
    o.substeps = 0;
    CHECK(isw_kernel_run(&o, &p, &(double){1.0}, 1, a, 3, 0.01, &r, &err) == ISW_ERR_RANGE);
    CHECK_STR_CONTAINS(err.msg, "substeps");
    o = isw_kopts_default();
    CHECK(isw_kernel_run(&o, &p, &(double){1.0}, 1, a, 3, 0.0, &r, &err) == ISW_ERR_RANGE);
    CHECK(isw_kernel_run(&o, &p, &(double){1.0}, 1, a, 0, 0.01, &r, &err) == ISW_ERR_RANGE);
    o.tail_s = -1;
    CHECK(isw_kernel_run(&o, &p, &(double){1.0}, 1, a, 3, 0.01, &r, &err) == ISW_ERR_RANGE);
    o = isw_kopts_default();
    double bad[3] = {0, NAN, 0};
    CHECK(isw_kernel_run(&o, &p, &(double){1.0}, 1, bad, 3, 0.01, &r, &err) == ISW_OK);
    CHECK(r.flags & ISW_FLAG_NONFINITE);
    isw_iso up = isw_iso_default();
    up.h0_m = 9.0;
    up.k_kn_m = 600;
    CHECK(isw_kernel_run(&o, &up, &(double){1.0}, 1, a, 3, 0.01, &r, &err) == ISW_OK);
    CHECK(r.flags & ISW_FLAG_UPLIFT);
    CHECK(isw_method_parse("paper") == ISW_METHOD_PAPER);
    CHECK(isw_method_parse("event") == ISW_METHOD_EVENT);
    CHECK(isw_method_parse("rk") == -1);
}

int main(void)
{
    test_rigid();
    test_coulomb();
    test_linear_harmonic();
    test_mirror_and_scale();
    test_batch_equals_single();
    test_energy();
    test_refinement();
    test_abs();
    test_variable_law();
    test_kink_peak();
    test_paths_identical();
    test_errors();
    return check_report("kernel");
}
