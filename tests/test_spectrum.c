/* test_spectrum.c - response spectra against closed forms, period grids, the GB 50011 curve at
 * its branch points, user target tables (errors with file:line) and scaling exactness. */
#include <stdint.h>
#include <string.h>
#include <time.h>

#include "check.h"
#include "isosweep/spectrum.h"

#define PI 3.14159265358979323846

/* Exact response to a step a(t) = A for t >= 0, from rest. */
static double step_u(double a, double w, double z, double t)
{
    double wd = w * sqrt(1 - z * z), r = z / sqrt(1 - z * z);
    return -(a / (w * w)) * (1 - exp(-z * w * t) * (cos(wd * t) + r * sin(wd * t)));
}

/* Exact response to a ramp a(t) = R t from rest. */
static double ramp_u(double rr, double w, double z, double t)
{
    double wd = w * sqrt(1 - z * z);
    double c1 = -2 * z * rr / (w * w * w), c2 = rr * (1 - 2 * z * z) / (w * w * wd);
    return -rr / (w * w) * t + 2 * z * rr / (w * w * w) +
           exp(-z * w * t) * (c1 * cos(wd * t) + c2 * sin(wd * t));
}

/* max |u| of the ramp response over [0, tend]: dense scan then golden-section refinement. */
static double ramp_max(double rr, double w, double z, double tend)
{
    size_t n = 200000;
    double best = 0, tb = 0;
    for (size_t i = 0; i <= n; i++) {
        double t = tend * (double)i / (double)n, u = fabs(ramp_u(rr, w, z, t));
        if (u > best) {
            best = u;
            tb = t;
        }
    }
    double lo = tb - tend / (double)n, hi = tb + tend / (double)n;
    lo = lo < 0 ? 0 : lo;
    hi = hi > tend ? tend : hi;
    for (int k = 0; k < 200; k++) {
        double m1 = lo + 0.382 * (hi - lo), m2 = lo + 0.618 * (hi - lo);
        if (fabs(ramp_u(rr, w, z, m1)) > fabs(ramp_u(rr, w, z, m2)))
            hi = m2;
        else
            lo = m1;
    }
    double u = fabs(ramp_u(rr, w, z, 0.5 * (lo + hi)));
    return u > best ? u : best;
}

static void test_step(void)
{
    const double dt = 0.01, a = 0.3, z = 0.05;
    const size_t n = 1001;
    double acc[1001], u[1001], v[1001];
    for (size_t i = 0; i < n; i++)
        acc[i] = a;
    double periods[] = {0.37, 1.0, 2.5};
    for (int p = 0; p < 3; p++) {
        double w = 2 * PI / periods[p];
        CHECK(isw_sdof_response(acc, n, dt, periods[p], z, u, v, NULL) == ISW_OK);
        double worst = 0;
        for (size_t i = 0; i < n; i++) {
            double ex = step_u(a, w, z, (double)i * dt);
            double d = fabs(u[i] - ex) / (a / (w * w));
            worst = d > worst ? d : worst;
        }
        CHECK(worst < 1e-11);
        /* first peak at t = pi / wd: |u| = A/w^2 (1 + exp(-pi zeta / sqrt(1 - zeta^2))) */
        double exact = a * (1 + exp(-PI * z / sqrt(1 - z * z)));
        isw_psa_opts o = isw_psa_opts_default();
        o.peak = ISW_PEAK_INSTEP;
        double psa = 0;
        CHECK(isw_psa_compute(acc, n, dt, &periods[p], 1, &o, &psa, NULL) == ISW_OK);
        CHECK_REL(psa, exact, 2e-5);
        o.peak = ISW_PEAK_SUBSTEPS;
        double psa_nodes = 0;
        CHECK(isw_psa_compute(acc, n, dt, &periods[p], 1, &o, &psa_nodes, NULL) == ISW_OK);
        CHECK(psa_nodes <= psa * (1 + 1e-12));
        CHECK_REL(psa_nodes, exact, 5e-3);
    }
}

static void test_ramp(void)
{
    const double dt = 0.02, rr = 0.2, z = 0.07;
    const size_t n = 151; /* 3 s */
    double acc[151], u[151], v[151];
    for (size_t i = 0; i < n; i++)
        acc[i] = rr * (double)i * dt;
    double periods[] = {0.5, 1.3, 4.0};
    for (int p = 0; p < 3; p++) {
        double w = 2 * PI / periods[p];
        CHECK(isw_sdof_response(acc, n, dt, periods[p], z, u, v, NULL) == ISW_OK);
        double worst = 0, scale = rr * 3.0 / (w * w);
        for (size_t i = 0; i < n; i++) {
            double d = fabs(u[i] - ramp_u(rr, w, z, (double)i * dt)) / scale;
            worst = d > worst ? d : worst;
        }
        CHECK(worst < 1e-11);
        double exact = w * w * ramp_max(rr, w, z, (double)(n - 1) * dt);
        isw_psa_opts o = isw_psa_opts_default();
        o.zeta = z;
        o.peak = ISW_PEAK_INSTEP;
        double psa = 0;
        CHECK(isw_psa_compute(acc, n, dt, &periods[p], 1, &o, &psa, NULL) == ISW_OK);
        CHECK_REL(psa, exact, 1e-5);
    }
}

static void test_short_periods_and_linearity(void)
{
    /* a 2.5 Hz + 7 Hz record at dt 0.02 */
    enum { N = 1000 };
    static double acc[N], acc2[N];
    for (size_t i = 0; i < N; i++) {
        double t = (double)i * 0.02;
        acc[i] = 0.3 * sin(2 * PI * 2.5 * t) + 0.1 * sin(2 * PI * 7 * t + 0.3);
        acc2[i] = 2.0 * acc[i];
    }
    double pga = 0;
    for (size_t i = 0; i < N; i++)
        pga = fabs(acc[i]) > pga ? fabs(acc[i]) : pga;
    isw_psa_opts o = isw_psa_opts_default();
    double t0[] = {0.0, 1e-5, 0.001, 0.002};
    double p0[4];
    CHECK(isw_psa_compute(acc, N, 0.02, t0, 4, &o, p0, NULL) == ISW_OK);
    CHECK(p0[0] == pga);
    CHECK(p0[1] == pga);
    CHECK_REL(p0[2], pga, 3e-3);
    CHECK_REL(p0[3], pga, 6e-3);

    /* sub-division: T/dt = 2.5 against the same piecewise-linear input resampled 40 times finer
     * (in-step peaks: the true maximum does not depend on where the nodes fall) */
    enum { F = 40 };
    static double fine[(N - 1) * F + 1];
    for (size_t i = 0; i + 1 < N; i++)
        for (size_t j = 0; j < F; j++)
            fine[i * F + j] = acc[i] + (acc[i + 1] - acc[i]) * (double)j / F;
    fine[(N - 1) * F] = acc[N - 1];
    double ts[] = {0.05, 0.1, 0.15};
    double coarse[3], ref[3], raw[3];
    isw_psa_opts instep = o;
    instep.peak = ISW_PEAK_INSTEP;
    CHECK(isw_psa_compute(acc, N, 0.02, ts, 3, &instep, coarse, NULL) == ISW_OK);
    CHECK(isw_psa_compute(fine, (N - 1) * F + 1, 0.02 / F, ts, 3, &instep, ref, NULL) == ISW_OK);
    isw_psa_opts nosub = o;
    nosub.min_pts_per_period = 1.0;
    nosub.peak = ISW_PEAK_SUBSTEPS;
    CHECK(isw_psa_compute(acc, N, 0.02, ts, 3, &nosub, raw, NULL) == ISW_OK);
    for (int k = 0; k < 3; k++) {
        CHECK_REL(coarse[k], ref[k], 5e-4);
        CHECK(raw[k] <= ref[k] * (1 + 1e-9));
    }

    /* linearity in amplitude */
    double grid[50], a1[50], a2[50];
    isw_periods_fill(0.02, 10, 50, 1, grid);
    CHECK(isw_psa_compute(acc, N, 0.02, grid, 50, &o, a1, NULL) == ISW_OK);
    CHECK(isw_psa_compute(acc2, N, 0.02, grid, 50, &o, a2, NULL) == ISW_OK);
    int lin_ok = 1;
    for (int k = 0; k < 50; k++)
        lin_ok &= fabs(a2[k] - 2 * a1[k]) <= 1e-12 * a2[k];
    CHECK(lin_ok);

    /* periods batched together give exactly what each alone gives */
    int same = 1;
    for (int k = 0; k < 50; k++) {
        double one;
        CHECK(isw_psa_compute(acc, N, 0.02, &grid[k], 1, &o, &one, NULL) == ISW_OK);
        same &= one == a1[k];
    }
    CHECK(same);

    isw_err err = {0};
    double bad = -1, out = 0;
    CHECK(isw_psa_compute(acc, N, 0.02, &bad, 1, &o, &out, &err) == ISW_ERR_RANGE);
    CHECK_STR_CONTAINS(err.msg, "period -1");
    o.zeta = 1.0;
    CHECK(isw_psa_compute(acc, N, 0.02, grid, 1, &o, &out, &err) == ISW_ERR_RANGE);
    CHECK_STR_CONTAINS(err.msg, "damping");
}

/* w^2 max |u| over the nodes of the record resampled at dt/k (the same piecewise-linear input),
 * from the nodal responses of isw_sdof_response: the published-spectrum peak with k sub-steps,
 * computed without isw_psa_compute. */
static double node_max_psa(const double *acc, size_t n, double dt, double t, double z, unsigned k)
{
    size_t nf = (n - 1) * k + 1;
    double *fine = malloc(nf * sizeof *fine), *u = malloc(nf * sizeof *u);
    double *v = malloc(nf * sizeof *v), best = -1;
    if (!fine || !u || !v) goto out;
    for (size_t i = 0; i + 1 < n; i++)
        for (unsigned j = 0; j < k; j++)
            fine[i * k + j] = acc[i] + (acc[i + 1] - acc[i]) / (double)k * (double)j;
    fine[nf - 1] = acc[n - 1];
    if (isw_sdof_response(fine, nf, dt / (double)k, t, z, u, v, NULL) != ISW_OK) goto out;
    best = 0;
    for (size_t i = 0; i < nf; i++)
        best = fabs(u[i]) > best ? fabs(u[i]) : best;
    best *= (2 * PI / t) * (2 * PI / t);
out:
    free(fine);
    free(u);
    free(v);
    return best;
}

/* The default peak is the largest |u| at the sub-step nodes (published spectra); in-step adds
 * the peaks between them. A 3 s sine burst at T = 10 dt, phased so that its crests fall between
 * samples, followed by 2 s of free vibration: the two differ by a few %. */
static void test_peak_convention(void)
{
    enum { N = 251 };
    const double dt = 0.02, t0 = 0.2, z = 0.05;
    static double acc[N];
    for (size_t i = 0; i < N; i++) {
        double t = (double)i * dt;
        acc[i] = t < 3.0 ? 0.3 * sin(2 * PI * t / t0 + 0.47) : 0.0;
    }
    isw_psa_opts def = isw_psa_opts_default(), in = def;
    in.peak = ISW_PEAK_INSTEP;
    CHECK(def.peak == ISW_PEAK_SUBSTEPS);
    double p_def = 0, p_in = 0;
    CHECK(isw_psa_compute(acc, N, dt, &t0, 1, &def, &p_def, NULL) == ISW_OK);
    CHECK(isw_psa_compute(acc, N, dt, &t0, 1, &in, &p_in, NULL) == ISW_OK);
    double nodes = node_max_psa(acc, N, dt, t0, z, 1);
    double truth = node_max_psa(acc, N, dt, t0, z, 200); /* nodes 2000 per period */
    CHECK_REL(p_def, nodes, 1e-12);
    CHECK_REL(p_in, truth, 5e-4);
    CHECK(p_in > p_def * 1.01);
    fprintf(stderr,
            "spectrum: T = 10 dt sine burst: sub-steps %.6f g, in-step %.6f g (+%.2f %%), "
            "dense nodes %.6f g\n",
            p_def, p_in, 100 * (p_in / p_def - 1), truth);

    /* just below T = 10 dt the step splits in two: the default is the maximum over both
     * halves' nodes, not over the samples */
    double t1 = t0 * (1 - 1e-6), p1 = 0;
    CHECK(isw_psa_compute(acc, N, dt, &t1, 1, &def, &p1, NULL) == ISW_OK);
    double n1 = node_max_psa(acc, N, dt, t1, z, 1), n2 = node_max_psa(acc, N, dt, t1, z, 2);
    CHECK_REL(p1, n2, 1e-12);
    fprintf(stderr, "spectrum: T = 10 dt (1 - 1e-6): nodes k=1 %.6f g, k=2 %.6f g\n", n1, n2);
    CHECK(fabs(n2 / n1 - 1) > 1e-4); /* 1e8 times the tolerance above: k = 1 would fail it */
    /* and at k = 3, 4 (T = 0.2/3 s: 0.02 / 3 <= T/10; T = 0.06 s: 0.02 / 4 <= 0.006) */
    double t3 = 0.2 / 3, t4 = 0.06, p3 = 0, p4 = 0;
    CHECK(isw_psa_compute(acc, N, dt, &t3, 1, &def, &p3, NULL) == ISW_OK);
    CHECK(isw_psa_compute(acc, N, dt, &t4, 1, &def, &p4, NULL) == ISW_OK);
    CHECK_REL(p3, node_max_psa(acc, N, dt, t3, z, 3), 1e-12);
    CHECK_REL(p4, node_max_psa(acc, N, dt, t4, z, 4), 1e-12);

    CHECK(isw_peak_mode_parse("sub-steps") == ISW_PEAK_SUBSTEPS);
    CHECK(isw_peak_mode_parse("in-step") == ISW_PEAK_INSTEP);
    CHECK(isw_peak_mode_parse("hermite") == -1 && isw_peak_mode_parse(NULL) == -1);
    CHECK(!strcmp(isw_peak_mode_name(ISW_PEAK_SUBSTEPS), "sub-steps"));
    CHECK(!strcmp(isw_peak_mode_name(ISW_PEAK_INSTEP), "in-step"));
    isw_err err = {0};
    isw_psa_opts bad = def;
    bad.peak = (isw_peak_mode)7;
    CHECK(isw_psa_compute(acc, N, dt, &t0, 1, &bad, &p1, &err) == ISW_ERR_RANGE);
    CHECK_STR_CONTAINS(err.msg, "peak mode");
}

/* k: the smallest whole k with dt / k <= T / 10. */
static void test_substeps(void)
{
    CHECK(isw_psa_substeps(0.02, 0.2, 10) == 1); /* T = 10 dt */
    CHECK(isw_psa_substeps(0.02, 0.2 * (1 - 1e-6), 10) == 2);
    CHECK(isw_psa_substeps(0.02, 0.1, 10) == 2); /* T = 5 dt */
    CHECK(isw_psa_substeps(0.02, 0.0999, 10) == 3);
    CHECK(isw_psa_substeps(0.02, 0.2 / 3, 10) == 3); /* 0.02 / 3 = T / 10 */
    CHECK(isw_psa_substeps(0.02, 0.06, 10) == 4);    /* 0.02 / 3 > 0.006 >= 0.02 / 4 */
    CHECK(isw_psa_substeps(0.02, 0.05, 10) == 4);
    CHECK(isw_psa_substeps(0.02, 0.02, 10) == 10);
    CHECK(isw_psa_substeps(0.02, 0.021, 10) == 10); /* 0.02 / 10 <= 0.0021 */
    CHECK(isw_psa_substeps(0.02, 0.019, 10) == 11);
    CHECK(isw_psa_substeps(0.02, 5.0, 10) == 1);
    CHECK(isw_psa_substeps(0.01, 0.1, 10) == 1);
    CHECK(isw_psa_substeps(0.005, 0.05, 10) == 1);
    CHECK(isw_psa_substeps(0.004, 0.04, 10) == 1);
    CHECK(isw_psa_substeps(0.025, 0.1, 10) == 3); /* 0.025 / 2 > 0.01 */
    CHECK(isw_psa_substeps(0.02, 0.2, 20) == 2);  /* another n */
    int all = 1; /* T = 10 dt / m exactly (in decimal) for m = 1..50 at several steps */
    const double steps[] = {0.005, 0.01, 0.02, 0.0025, 0.004, 0.025, 0.0078125};
    for (int i = 0; i < 7; i++)
        for (unsigned m = 1; m <= 50; m++) {
            double t = 10 * steps[i] / m;
            all &= isw_psa_substeps(steps[i], t, 10) == m;
            all &= isw_psa_substeps(steps[i], t * (1 - 1e-7), 10) == m + 1;
            all &= isw_psa_substeps(steps[i], t * (1 + 1e-7), 10) == m;
        }
    CHECK(all);
}

static uint64_t lcg(uint64_t *s)
{
    *s = *s * 6364136223846793005ULL + 1442695040888963407ULL;
    return *s >> 11;
}

static void test_speed(void)
{
    enum { N = 4001 };
    static double acc[N];
    uint64_t s = 7;
    for (size_t i = 0; i < N; i++)
        acc[i] = ((double)lcg(&s) / 9007199254740992.0 - 0.5) * 0.6;
    double grid[300], psa[300];
    isw_periods_fill(0.01, 10, 300, 1, grid);
    isw_psa_opts o = isw_psa_opts_default();
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    CHECK(isw_psa_compute(acc, N, 0.01, grid, 300, &o, psa, NULL) == ISW_OK);
    clock_gettime(CLOCK_MONOTONIC, &t1);
    double ms = (double)(t1.tv_sec - t0.tv_sec) * 1e3 + (double)(t1.tv_nsec - t0.tv_nsec) * 1e-6;
    fprintf(stderr, "spectrum: 300 periods (0.01-10 s log) of a 40 s record at dt 0.01: %.2f ms\n",
            ms);
    CHECK(ms < 2000.0); /* generous: sanitizer builds are slow; Release measures ~ms */
    CHECK(psa[299] > 0 && psa[0] > 0);
}

static void test_periods(void)
{
    double *p = NULL;
    size_t n = 0;
    isw_err err = {0};
    CHECK(isw_periods_parse("0.1:6:100log", &p, &n, &err) == ISW_OK);
    CHECK(n == 100);
    if (p && n == 100) {
        CHECK(p[0] == 0.1 && p[99] == 6.0);
        CHECK_REL(p[1] / p[0], p[99] / p[98], 1e-12);
        CHECK_REL(p[1], 0.1 * pow(60.0, 1.0 / 99), 1e-13);
    }
    isw_free(p);
    CHECK(isw_periods_parse("0:6:7", &p, &n, &err) == ISW_OK);
    CHECK(n == 7);
    if (p && n == 7) CHECK(p[0] == 0 && p[1] == 1.0 && p[6] == 6.0);
    isw_free(p);
    CHECK(isw_periods_parse("0.1,0.2, 0.5", &p, &n, &err) == ISW_OK);
    CHECK(n == 3);
    if (p && n == 3) CHECK(p[0] == 0.1 && p[1] == 0.2 && p[2] == 0.5);
    isw_free(p);
    CHECK(isw_periods_parse("2", &p, &n, &err) == ISW_OK && n == 1 && p[0] == 2);
    isw_free(p);
    CHECK(isw_periods_parse("0:6:10log", &p, &n, &err) == ISW_ERR_RANGE && p == NULL);
    CHECK(isw_periods_parse("1:6:1", &p, &n, &err) == ISW_ERR_RANGE);
    CHECK(isw_periods_parse("1:6:x", &p, &n, &err) == ISW_ERR_PARSE);
    CHECK_STR_CONTAINS(err.msg, "1:6:x");
    CHECK(isw_periods_parse("0.1,,2", &p, &n, &err) == ISW_ERR_PARSE);
    CHECK_STR_CONTAINS(err.msg, "value 2");
    CHECK(isw_periods_parse("0.1,-2", &p, &n, &err) == ISW_ERR_RANGE);
    CHECK_STR_CONTAINS(err.msg, "period -2 s is negative");
    CHECK(isw_periods_parse("1:2:3:4", &p, &n, &err) == ISW_ERR_PARSE);
}

static void test_gb50011(void)
{
    isw_gb50011 gb;
    CHECK(isw_gb50011_init(&gb, "III", 1, 0.05, 1.0, ISW_GB_TAIL_LINEAR, NULL) == ISW_OK);
    CHECK(gb.tg_s == 0.45 && gb.gamma == 0.9 && gb.eta1 == 0.02 && gb.eta2 == 1.0);
    CHECK_NEAR(isw_gb50011_sa_g(&gb, 0.0), 0.45 * 2.25, 1e-14);
    CHECK_NEAR(isw_gb50011_sa_g(&gb, 0.05), (0.45 + 0.55 * 0.5) * 2.25, 1e-14);
    CHECK_NEAR(isw_gb50011_sa_g(&gb, 0.1), 2.25, 1e-14);
    CHECK_NEAR(isw_gb50011_sa_g(&gb, 0.45), 2.25, 1e-14);
    CHECK_NEAR(isw_gb50011_sa_g(&gb, 0.9), 2.25 * pow(0.5, 0.9), 1e-14);
    double at5tg = 2.25 * pow(0.2, 0.9);
    CHECK_NEAR(isw_gb50011_sa_g(&gb, 2.25), at5tg, 1e-14);
    CHECK_NEAR(isw_gb50011_sa_g(&gb, 2.25 + 1e-9), at5tg, 1e-9); /* continuous at 5 Tg */
    CHECK_NEAR(isw_gb50011_sa_g(&gb, 6.0), 2.25 * (pow(0.2, 0.9) - 0.02 * 3.75), 1e-14);
    CHECK_NEAR(isw_gb50011_sa_g(&gb, 10.0), 2.25 * (pow(0.2, 0.9) - 0.02 * 7.75), 1e-14);
    CHECK(isw_gb50011_sa_g(&gb, 15.0) == isw_gb50011_sa_g(&gb, 10.0));
    CHECK(isnan(isw_gb50011_sa_g(&gb, -1.0)));
    gb.tail = ISW_GB_TAIL_CLAMP;
    CHECK(isw_gb50011_sa_g(&gb, 8.0) == isw_gb50011_sa_g(&gb, 6.0));
    gb.tail = ISW_GB_TAIL_NONE;
    CHECK(isnan(isw_gb50011_sa_g(&gb, 6.5)));
    CHECK(isw_gb50011_sa_g(&gb, 6.0) > 0);

    CHECK(isw_gb50011_tg_s("III", 2) == 0.55 && isw_gb50011_tg_s("III", 3) == 0.65);
    CHECK(isw_gb50011_tg_s("I0", 1) == 0.20 && isw_gb50011_tg_s("IV", 3) == 0.90);
    CHECK(isw_gb50011_tg_s("II", 2) == 0.40 && isw_gb50011_tg_s("I1", 3) == 0.35);
    CHECK(isw_gb50011_tg_s("V", 1) < 0 && isw_gb50011_tg_s("II", 4) < 0);

    /* damping adjustments, eqs. 5.1.5-1..3 */
    CHECK(isw_gb50011_init(&gb, "II", 2, 0.02, 0.4, ISW_GB_TAIL_LINEAR, NULL) == ISW_OK);
    CHECK_NEAR(gb.gamma, 0.9 + 0.03 / 0.42, 1e-15);
    CHECK_NEAR(gb.eta1, 0.02 + 0.03 / 4.64, 1e-15);
    CHECK_NEAR(gb.eta2, 1 + 0.03 / 0.112, 1e-15);
    CHECK_NEAR(isw_gb50011_sa_g(&gb, 0.3), 0.9 * gb.eta2, 1e-14);
    CHECK(isw_gb50011_init(&gb, "II", 2, 0.5, 1.0, ISW_GB_TAIL_LINEAR, NULL) == ISW_OK);
    CHECK(gb.eta1 == 0.0 && gb.eta2 == 0.55);
    /* the tail never goes negative: low damping, long Tg, zeta small so eta1 is large */
    CHECK(isw_gb50011_init(&gb, "I0", 1, 0.001, 1.0, ISW_GB_TAIL_LINEAR, NULL) == ISW_OK);
    for (double t = 0; t < 12; t += 0.01)
        CHECK(isw_gb50011_sa_g(&gb, t) >= 0);

    isw_err err = {0};
    CHECK(isw_gb50011_init(&gb, "VI", 1, 0.05, 1.0, ISW_GB_TAIL_LINEAR, &err) == ISW_ERR_RANGE);
    CHECK_STR_CONTAINS(err.msg, "'VI'");
    CHECK(isw_gb50011_init(&gb, "III", 1, 0.0, 1.0, ISW_GB_TAIL_LINEAR, &err) == ISW_ERR_RANGE);
    CHECK(isw_gb_tail_parse("clamp") == ISW_GB_TAIL_CLAMP && isw_gb_tail_parse("x") == -1);
}

/* Beyond 6 s the default target has constant spectral displacement, Sa(6 s) (6/T)^2; the
 * former linear extension stays available under its name with its former values. */
static void test_gb50011_tail(void)
{
    CHECK(ISW_GB_TAIL_DEFAULT == ISW_GB_TAIL_SD);
    CHECK(isw_gb_tail_parse("constant_sd") == ISW_GB_TAIL_SD);
    for (int k = 0; k <= 3; k++)
        CHECK(isw_gb_tail_parse(isw_gb_tail_name((isw_gb_tail)k)) == k);
    CHECK(strcmp(isw_gb_tail_name((isw_gb_tail)7), "?") == 0);
    isw_gb50011 gb;
    CHECK(isw_gb50011_init(&gb, "III", 1, 0.05, 1.0, ISW_GB_TAIL_DEFAULT, NULL) == ISW_OK);
    double sa6 = isw_gb50011_sa_g(&gb, 6.0);
    CHECK_NEAR(sa6, 2.25 * (pow(0.2, 0.9) - 0.02 * 3.75), 1e-14); /* the code's curve to 6 s */
    CHECK(isw_gb50011_sa_g(&gb, 8.0) == sa6 * (6.0 / 8.0) * (6.0 / 8.0));
    const double pi = 3.14159265358979323846;
    double sd6 = sa6 * 9.81 * (6.0 / (2 * pi)) * (6.0 / (2 * pi));
    CHECK_NEAR(sd6, 3.2, 0.05); /* m at PGA 1 g */
    for (double t = 6.0; t <= 30.0; t += 0.37) {
        double sd = isw_gb50011_sa_g(&gb, t) * 9.81 * (t / (2 * pi)) * (t / (2 * pi));
        CHECK_NEAR(sd / sd6, 1.0, 1e-13);
    }
    /* continuous at 6 s */
    CHECK_NEAR(isw_gb50011_sa_g(&gb, 6.0 + 1e-9) / sa6, 1.0, 1e-9);
    /* the linear tail: its former values (Sd(10 s) = 4.5 m at 1 g) */
    gb.tail = ISW_GB_TAIL_LINEAR;
    double sa10 = isw_gb50011_sa_g(&gb, 10.0);
    CHECK_NEAR(sa10, 2.25 * (pow(0.2, 0.9) - 0.02 * 7.75), 1e-14);
    CHECK_NEAR(isw_gb50011_sa_g(&gb, 8.0), 2.25 * (pow(0.2, 0.9) - 0.02 * 5.75), 1e-14);
    CHECK_NEAR(sa10 * 9.81 * (10.0 / (2 * pi)) * (10.0 / (2 * pi)), 4.5, 0.05);
    /* and the target's name says which tail it has */
    isw_target *tgt = NULL;
    CHECK(isw_target_gb50011("III", 1, 0.05, 1.0, ISW_GB_TAIL_DEFAULT, &tgt, NULL) == ISW_OK);
    CHECK_STR_CONTAINS(tgt->name, "tail constant_sd");
    CHECK(isw_target_sa_g(tgt, 12.0) == sa6 * 0.5 * 0.5);
    isw_target_free(tgt);
}

static void test_target_table(void)
{
    const char *txt = "# T Sa\n0.1 1.0\n\n1.0, 0.1   # comment\n10 0.01\n";
    isw_target *t = NULL;
    isw_err err = {0};
    CHECK(isw_target_parse(txt, strlen(txt), "t.txt", &t, &err) == ISW_OK);
    if (t) {
        CHECK(t->n == 3);
        CHECK_REL(isw_target_sa_g(t, 0.1), 1.0, 1e-15);
        CHECK_REL(isw_target_sa_g(t, sqrt(0.1)), sqrt(0.1), 1e-13); /* log-log: a power law */
        CHECK_REL(isw_target_sa_g(t, 3.0), 0.1 / 3.0, 1e-13);
        CHECK(isnan(isw_target_sa_g(t, 0.05)) && isnan(isw_target_sa_g(t, 11)));
    }
    isw_target_free(t);
    struct {
        const char *text, *msg;
    } bad[] = {{"0.1 1\n0.2\n", "t.txt:2: expected two numbers"},
               {"0.1 1\n0.2 1 3\n", "t.txt:2: unexpected text"},
               {"0.1 1\n0.1 2\n", "t.txt:2: period 0.1 s is not greater"},
               {"0.1 1\n#\n0.2 -1\n", "t.txt:3: period 0.2 s and Sa -1 g must be > 0"},
               {"0.1 1\n", "t.txt:1: need at least two"},
               {"", "need at least two"}};
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        t = NULL;
        CHECK(isw_target_parse(bad[i].text, strlen(bad[i].text), "t.txt", &t, &err) != ISW_OK);
        CHECK(t == NULL);
        CHECK_STR_CONTAINS(err.msg, bad[i].msg);
    }
    CHECK(isw_target_load("/nonexistent/target.txt", &t, &err) == ISW_ERR_IO);
    CHECK_STR_CONTAINS(err.msg, "/nonexistent/target.txt");
    /* every allocation failure is a clean NOMEM */
    for (long k = 1; k < 20; k++) {
        isw_alloc_fail_after(k);
        isw_status st = isw_target_parse(txt, strlen(txt), "t.txt", &t, NULL);
        isw_alloc_fail_after(0);
        CHECK(st == ISW_OK || st == ISW_ERR_NOMEM);
        CHECK((st == ISW_OK) == (t != NULL));
        isw_target_free(t);
        t = NULL;
        if (st == ISW_OK) break;
    }
}

static void test_scaling(void)
{
    enum { N = 2000 };
    static double a[N], b[N];
    uint64_t s = 11;
    for (size_t i = 0; i < N; i++) {
        double env = i < 200 ? (double)i / 200.0 : exp(-(double)(i - 200) / 600.0);
        a[i] = env * ((double)lcg(&s) / 9007199254740992.0 - 0.5) * 0.4;
        b[i] = 2.0 * a[i];
    }
    isw_record *r1 = NULL, *r2 = NULL;
    CHECK(isw_record_create("a", "mem", 0.01, a, N, &r1, NULL) == ISW_OK);
    CHECK(isw_record_create("b", "mem", 0.01, b, N, &r2, NULL) == ISW_OK);
    isw_target *tgt = NULL;
    CHECK(isw_target_gb50011("III", 1, 0.05, 1.0, ISW_GB_TAIL_LINEAR, &tgt, NULL) == ISW_OK);
    const isw_record *recs[2] = {r1, r2};
    for (int m = 0; m < 3; m++) {
        isw_scale_opts o = isw_scale_opts_default();
        o.method = (isw_scale_method)m;
        o.t1_s = 2.0;
        isw_scale_result *res = NULL;
        CHECK(isw_scale_suite(recs, 2, tgt, &o, &res, NULL) == ISW_OK);
        if (!res) continue;
        CHECK_REL(res->factor[1], res->factor[0] / 2, 1e-12);
        CHECK_REL(res->scaled_pga_g[0], res->scaled_pga_g[1], 1e-12);
        if (m == ISW_SCALE_LOGLS) {
            /* the closed form: mean log residual of the scaled spectrum is zero */
            double sum = 0;
            for (size_t j = 0; j < res->nper; j++)
                sum += log(res->factor[0] * res->psa_g[j] / res->target_g[j]);
            CHECK_NEAR(sum / (double)res->nper, 0, 1e-12);
            CHECK(res->nper == 100 && res->period_s[0] == 0.1 && res->period_s[99] == 6.0);
            double mx = 0, mean = 0;
            for (size_t j = 0; j < res->nper; j++) {
                double mj = 0.5 * (res->factor[0] * res->psa_g[j] +
                                   res->factor[1] * res->psa_g[res->nper + j]);
                double d = 100 * fabs(mj / res->target_g[j] - 1);
                mx = d > mx ? d : mx;
                mean += d / (double)res->nper;
            }
            CHECK_REL(res->misfit_max_pct, mx, 1e-12);
            CHECK_REL(res->misfit_mean_pct, mean, 1e-12);
        } else if (m == ISW_SCALE_PGA) {
            CHECK_REL(res->scaled_pga_g[0], 1.0, 1e-14);
        } else {
            double p1;
            CHECK(isw_psa_record(r1, &o.t1_s, 1, &o.psa, &p1, NULL) == ISW_OK);
            CHECK_REL(res->factor[0] * p1, isw_target_sa_g(tgt, 2.0), 1e-13);
        }
        isw_scale_result_free(res);
    }
    /* exact matching: a spectrum proportional to the target gives 1/c */
    double psa[5] = {1, 2, 3, 4, 5}, tg[5] = {3, 6, 9, 12, 15};
    CHECK_REL(isw_scale_logls(psa, tg, 5), 3.0, 1e-14);
    CHECK(isnan(isw_scale_logls(psa, tg, 0)));

    /* an undefined target in the band is an error that names the period */
    isw_target *none = NULL;
    CHECK(isw_target_gb50011("III", 1, 0.05, 1.0, ISW_GB_TAIL_NONE, &none, NULL) == ISW_OK);
    isw_scale_opts o = isw_scale_opts_default();
    o.band_hi_s = 8;
    isw_scale_result *res = NULL;
    isw_err err = {0};
    CHECK(isw_scale_suite(recs, 2, none, &o, &res, &err) == ISW_ERR_RANGE && res == NULL);
    CHECK_STR_CONTAINS(err.msg, "undefined");
    /* a silent record */
    isw_record *zero = NULL;
    CHECK(isw_record_create("silent", "mem", 0.01, NULL, 100, &zero, NULL) == ISW_OK);
    const isw_record *zr[1] = {zero};
    CHECK(isw_scale_suite(zr, 1, tgt, &o, &res, &err) == ISW_ERR_RANGE);
    CHECK_STR_CONTAINS(err.msg, "silent");
    /* NOMEM paths */
    o = isw_scale_opts_default();
    for (long k = 1; k < 20; k++) {
        isw_alloc_fail_after(k);
        isw_status st = isw_scale_suite(recs, 2, tgt, &o, &res, NULL);
        isw_alloc_fail_after(0);
        CHECK(st == ISW_OK || st == ISW_ERR_NOMEM);
        CHECK((st == ISW_OK) == (res != NULL));
        isw_scale_result_free(res);
        res = NULL;
        if (st == ISW_OK) break;
    }
    isw_record_free(zero);
    isw_target_free(none);
    isw_target_free(tgt);
    isw_record_free(r1);
    isw_record_free(r2);
}

int main(void)
{
    test_step();
    test_ramp();
    test_short_periods_and_linearity();
    test_peak_convention();
    test_substeps();
    test_speed();
    test_periods();
    test_gb50011();
    test_gb50011_tail();
    test_target_table();
    test_scaling();
    return check_report("spectrum");
}
