/* test_kernel_batch.c - the batched fallback (kernel_vec.inc) in the corners the library's
 * settings hardly reach: kernel.c is compiled into this test with batches of a single lane
 * allowed (BATCH_MIN 1), of at most one chunk (BATCH_W 16: a step with more fallback lanes
 * runs several) and one pass of step_event's loop per batch (BATCH_SEGMENTS 1), so that
 * every lane with a second event in a step is handed over to the scalar step_event_from. Every
 * SIMD path must still give the scalar reference's bits, and the hand-over must have happened
 * (a hook counts it). A full group and a partial one, both friction laws. And ISW_METHOD_EVENT32
 * on constant-law cases, whose batch is the float one on every SIMD path, the baseline one
 * included: every path gives the baseline path's bits, and the float batch's hand-over to the
 * scalar step_event_from happened on each, as did the float breakaways (break_lanes_f,
 * break_chunk_f), the same number of times on each path (a hook counts them; the event
 * method makes its breakaways in double). Both batches also had passes with a lane that has no
 * jerk from its last step and v != 0, whose jerk the batch evaluates in full (a hook counts
 * them; every other lane's is the last step's or jerk_at's v = 0 form), and the double batch
 * had root searches both with a cubic that is not monotone (crit_points evaluated: a hook counts
 * them) and without (fewer such passes than batch calls). And kink_commit on event32's float
 * state against the hand-over it replaces (lanes_to_double, the double commit, lanes_to_float),
 * and the bound by which kink_commit skips kink_peak against kink_peak itself. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static long handovers;
#define BATCH_SEGMENTS 1
#define BATCH_MIN 1
#define BATCH_W 16 /* (one chunk: a step's fallback lanes in several batches) */
#define BATCH_HANDOVER_HOOK() (handovers++)
static long breaks[2]; /* breakaways committed in double [0] and in float [1] */
#define BREAK_HOOK(f32, n) (breaks[f32] += (n))
static long kinks[2]; /* kink lanes committed by kink_commit in double [0] and from float [1] */
#define KINK_HOOK(f32) (kinks[f32]++)
static long jerks[2]; /* batch passes with a lane whose jerk is jerk_at's at v != 0 */
#define BATCH_JERK_HOOK(f32) (jerks[f32]++)
static long crits[2]; /* double batch root searches without [0] and with crit_points [1] */
#define BATCH_CRIT_HOOK(need) (crits[(need) != 0]++)
#include "kernel.c"

#include "check.h"
#include "isosweep/synth.h"
#include "kernel_fixtures.h"

/* Band-limited noise (a resonator near 1.5 Hz driven by white noise) under a rise, strong-motion
 * and decay envelope, scaled to a PGA of 1 m/s^2. */
static double *noise_record(size_t n, double dt, uint64_t seed)
{
    double *a = malloc(n * sizeof *a), y1 = 0, y2 = 0, peak = 0;
    isw_rng r;
    isw_rng_seed(&r, seed);
    double w = 2 * 3.14159265358979 * 1.5 * dt, c1 = 2 * exp(-0.3 * w) * cos(w),
           c2 = -exp(-0.6 * w);
    for (size_t i = 0; i < n; i++) {
        double t = (double)i * dt, env = t < 3 ? t / 3 : exp(-(t - 3) / 8);
        double y = c1 * y1 + c2 * y2 + (isw_rng_uniform(&r) - 0.5);
        y2 = y1;
        y1 = y;
        a[i] = env * y;
        peak = fabs(a[i]) > peak ? fabs(a[i]) : peak;
    }
    for (size_t i = 0; i < n; i++)
        a[i] /= peak;
    return a;
}

/* break_lanes_f on a chunk against break_lanes: two held lanes (of the sixteen) that break away
 * inside the step get break_lanes' segment to float precision, the float state committed and
 * the running peaks from the double ones (the stuck lane's); the other lanes are left alone. */
/* Whether two runs' results are the same, bit for bit. */
static int same_results(const isw_result *a, const isw_result *b, int n)
{
    int same = 1;
    for (int i = 0; i < n; i++)
        same &= memcmp(&a[i], &b[i], sizeof a[i]) == 0;
    return same;
}

static void break_float_vs_double(void)
{
    static vgroup G;
    isw_iso p = iso(300, 50, 1.0, 0.4, 0.02, 0.03);
    double ag0[VW] = {0}, ag1[VW] = {0}, t1 = 100.01;
    float agf0[VW] = {0}, agf1[VW] = {0};
    int bl[2] = {3, 9};
    G.nw = VCH;
    G.tnow = 100.0; /* (late in a record: float absolute times would lose the instant) */
    for (int i = 0; i < VCH; i++) {
        vgroup_set(&G, i, &p, 1.0, 1);
        G.stuck[i] = 1;
        G.x[i] = 0.002;
        G.fsh_st[i] = G.k[i] * 0.002 * (1.0 - G.kh0[i] / G.k[i] / sqrt(G.h1sq[i] + 4e-6));
        G.ff_st[i] = G.f0[i] * G.mg[i];
        G.pa[i] = 0.1;
        G.pd[i] = 0.003;
        G.pa_f[i] = G.pd_f[i] = 0.0f; /* (older float peaks: the double ones hold) */
        G.fb[i] = i == 3 || i == 9;
        ag0[i] = i == 9 ? -1.0 : 0.1;
        ag1[i] = G.fb[i] ? (i == 9 ? -3.0 : 3.0) : 0.1;
        agf0[i] = (float)ag0[i];
        agf1[i] = (float)ag1[i];
    }
    static vgroup D;
    D = G;
    break_lanes(&D, bl, 2, G.tnow, t1, t1, ag0, ag1);
    breaks[1] = 0;
    break_lanes_f(&G, bl, 2, 0.0f, (float)(t1 - G.tnow), t1, agf0, agf1);
    CHECK(breaks[1] == 2);
    double worst = 0;
    for (int q = 0; q < 2; q++) {
        int i = bl[q];
        CHECK(D.stuck[i] == 0 && G.stuck[i] == 0 && G.t[i] == t1 && G.nev[i] == 1);
        CHECK(G.s_f[i] == D.s[i] && G.s[i] == D.s[i]);
        double e[] = {(G.x_f[i] - D.x[i]) / fabs(D.x[i] - 0.002),
                      (G.v_f[i] - D.v[i]) / fabs(D.v[i]), (G.acc_f[i] - D.acc[i]) / fabs(D.acc[i]),
                      (G.pa_f[i] - D.pa[i]) / D.pa[i], (G.pd_f[i] - D.pd[i]) / D.pd[i]};
        for (int k = 0; k < 5; k++)
            worst = fabs(e[k]) > worst ? fabs(e[k]) : worst;
        CHECK(D.pa[i] > 0.15); /* (|a_s| at the breakaway, about F_f / m, above pa) */
    }
    CHECK(worst <= 1e-4);
    int others = 1;
    for (int i = 0; i < VCH; i++)
        others &= i == 3 || i == 9 || (G.stuck[i] == 1 && G.x[i] == 0.002 && G.nev[i] == 0);
    CHECK(others);
    fprintf(stderr, "break_lanes_f against break_lanes: worst relative difference %.2g (pa %.6g)\n",
            worst, D.pa[3]);
}

/* kink_commit with f32 on a chunk of slipping lanes, two of which (3 and 9) pass x = 0 in
 * their float step (fb 4, as slip_chunk marks them), against the double kink_commit between
 * lanes_to_double and lanes_to_float on the same chunk: the same float state, the same double
 * state, peaks and counts of the kink lanes, the same float state of the others, bit for bit. Lane
 * 9's double running peak is above its float one and above its step's |a_s| (it is the larger of
 * both peaks that kink_peak starts from), lane 3's below. */
static void kink_float_vs_handover(void)
{
    static vgroup G, D;
    isw_iso p = iso(300, 50, 1.0, 0.4, 0.02, 0.03);
    double ag0[VW] = {0}, ag1[VW] = {0}, h = 0.01;
    memset(&G, 0, sizeof G);
    G.nw = VCH;
    for (int i = 0; i < VCH; i++) {
        vgroup_set(&G, i, &p, 1.0, 1);
        int k = i == 3 || i == 9;
        float x0 = k ? (i == 3 ? -0.0011f : 0.0013f) : 0.002f + 0.001f * (float)i;
        float dx = i == 9 ? -0.0031f : 0.0027f;
        G.stuck[i] = 0;
        G.jok[i] = 1;
        G.s[i] = G.s_f[i] = dx > 0 ? 1.0 : -1.0;
        G.x_f[i] = x0;
        G.v_f[i] = dx / (float)h;
        G.acc_f[i] = 0.3f - 0.01f * (float)i;
        G.jerk_f[i] = 2.0f + 0.1f * (float)i;
        G.px1_f[i] = x0 + dx;
        G.pv1_f[i] = G.v_f[i] * 0.97f;
        G.pa1_f[i] = G.acc_f[i] - 0.05f;
        G.pjr1_f[i] = G.jerk_f[i] * 1.1f;
        G.pa_f[i] = i == 9 ? 0.2f : 0.4f;
        G.pd_f[i] = 0.001f;
        G.pa[i] = i == 9 ? 0.9 : 0.1;
        G.pd[i] = i == 9 ? 0.004 : 0.0;
        G.pncl[i] = 0;
        G.fb[i] = k ? 4 : 0; /* (slip_chunk's mark of a kink lane) */
        ag0[i] = 0.2 + 0.01 * i;
        ag1[i] = -0.25;
    }
    D = G;
    kinks[0] = kinks[1] = 0;
    kink_commit(&G, 0, h, ag0, ag1, 1);
    CHECK(kinks[1] == 2 && kinks[0] == 0);
    lanes_to_double(&D, 0, VCH);
    kink_commit(&D, 0, h, ag0, ag1, 0);
    lanes_to_float(&D, 0, VCH);
    CHECK(kinks[0] == 2);
    int same = 1;
    for (int i = 0; i < VCH; i++) {
        same &= G.x_f[i] == D.x_f[i] && G.v_f[i] == D.v_f[i] && G.acc_f[i] == D.acc_f[i] &&
                G.jerk_f[i] == D.jerk_f[i] && G.s_f[i] == D.s_f[i] && G.pa_f[i] == D.pa_f[i] &&
                G.pd_f[i] == D.pd_f[i] && G.nsteps[i] == D.nsteps[i] && G.ncl[i] == D.ncl[i];
        if (i != 3 && i != 9) continue;
        same &= G.x[i] == D.x[i] && G.v[i] == D.v[i] && G.acc[i] == D.acc[i] &&
                G.jerk[i] == D.jerk[i] && G.pa[i] == D.pa[i] && G.pd[i] == D.pd[i] &&
                G.px1[i] == D.px1[i] && G.pv1[i] == D.pv1[i] && G.pa1[i] == D.pa1[i] &&
                G.pjr1[i] == D.pjr1[i] && G.pncl[i] == D.pncl[i] && G.nsteps[i] == 1;
    }
    CHECK(same);
    CHECK(G.pa[9] == 0.9 && G.pa[3] < 0.9 && G.x_f[3] == G.px1_f[3] && G.nsteps[0] == 0);
    CHECK(G.fb[3] == 0 && G.fb[9] == 0); /* (cleared for the fallback list) */
    fprintf(stderr, "kink_commit from float: %s the hand-over's (pa %.9g, %.9g)\n",
            same ? "the same bits as" : "DIFFERS from", G.pa[3], G.pa[9]);
}

/* kink_bound against kink_peak on random segments across x = 0 (both laws, both directions,
 * with and without damping, jerks of a few m/s^3): the largest |a_s| kink_peak finds from a
 * running peak of 0 is within the bound, and from a running peak at the bound times KINK_MARGIN
 * (the least kink_commit skips kink_peak for) it returns that peak itself, bit for bit. */
static void kink_bound_vs_peak(void)
{
    isw_rng r;
    isw_rng_seed(&r, 11);
    int within = 1, same = 1, n = 20000;
    double worst = 0;
    for (int q = 0; q < n; q++) {
#define U(lo, hi) ((lo) + ((hi) - (lo)) * isw_rng_uniform(&r))
        isw_iso p = iso(U(100, 600), q % 3 ? U(0, 250) : 0.0, q % 2 ? 1.0 : 0.5, U(0, 0.4),
                        U(0.005, 0.1), U(0, 0.1));
        if (q % 7 == 0) {
            p.law = ISW_LAW_VAR;
            p.vd_per_m = 0.003;
            p.h0_m = 0.8 * p.h1_m;
        }
        lane L;
        lane_init(&L, &p, 1.0);
        double h = U(0.002, 0.02), sg = q % 4 < 2 ? 1.0 : -1.0;
        double x0 = -sg * U(1e-5, 0.01), v0 = sg * U(0.01, 1.0), v1 = v0 * U(0.8, 1.2);
        double x1 = x0 + 0.5 * h * (v0 + v1);
        double a0 = U(-3, 3), a1 = U(-3, 3), ag0 = U(-5, 5), ag1 = ag0 + U(-0.5, 0.5);
        double as0 = a0 + ag0, as1 = a1 + ag1, j0 = U(-5, 5), j1 = U(-5, 5);
        double s = sg;
        if (!(x0 * x1 < 0)) continue;
        double kb = kink_bound(FORCE_P(&L), L.c, L.inv_m, v0, v1, a0, a1, h, 1.0, ag0, ag1, as0, j0,
                               as1, j1);
        double pk = kink_peak(FORCE_P(&L), L.c, L.inv_m, s, x0, v0, x1, v1, a0, a1, h, 1.0, ag0,
                              ag1, as0, j0, as1, j1, 0.0);
        double pa = kb * KINK_MARGIN;
        within &= pk <= kb;
        same &= kink_peak(FORCE_P(&L), L.c, L.inv_m, s, x0, v0, x1, v1, a0, a1, h, 1.0, ag0, ag1,
                          as0, j0, as1, j1, pa) == pa;
        worst = pk / kb > worst ? pk / kb : worst;
#undef U
    }
    CHECK(within && same);
    fprintf(stderr, "kink_bound on %d segments: kink_peak %s, at most %.6f of the bound\n", n,
            within && same ? "within it" : "ABOVE IT", worst);
}

int main(void)
{
    break_float_vs_double();
    kink_float_vs_handover();
    kink_bound_vs_peak();
    enum { NA = 300 };
    size_t n = 2500;
    double *acc = noise_record(n, 0.01, 7);
    static isw_iso ps[NA];
    static double sc[NA];
    mixed_cases(ps, sc, NA, 9.81 * 0.1);
    static isw_result ref[NA], got[NA];
    isw_kopts o = isw_kopts_default();
    o.path = ISW_KPATH_SCALAR;
    CHECK(isw_kernel_run(&o, ps, sc, NA, acc, n, 0.01, ref, NULL) == ISW_OK);
    long events = 0, var = 0;
    for (int i = 0; i < NA; i++) {
        events += ref[i].events;
        var += ps[i].law == ISW_LAW_VAR && ref[i].events > 0;
    }
    CHECK(events > 10 * NA);
    CHECK(var > 0);
    int compared = 0;
    for (int path = ISW_KPATH_AVX2; path <= ISW_KPATH_AVX512; path++) {
        if (!isw_kpath_available((isw_kpath)path)) {
            CHECK_SKIP_CASE("path %s not available on this CPU: not compared",
                            isw_kpath_name((isw_kpath)path));
            continue;
        }
        o.path = (isw_kpath)path;
        handovers = breaks[0] = breaks[1] = kinks[0] = kinks[1] = 0;
        jerks[0] = jerks[1] = crits[0] = crits[1] = 0;
        CHECK(isw_kernel_run(&o, ps, sc, NA, acc, n, 0.01, got, NULL) == ISW_OK);
        int same = same_results(ref, got, NA);
        CHECK(same);
        CHECK(handovers > 0);
        CHECK(breaks[0] > 0 && breaks[1] == 0);
        CHECK(kinks[0] > 0 && kinks[1] == 0); /* (kink_commit's lanes, given the scalar bits) */
        CHECK(jerks[0] > 0 && jerks[1] == 0);
        CHECK(crits[0] > 0 && crits[1] > 0);
        fprintf(stderr,
                "path %s: %s, %ld hand-overs to step_event_from, %ld full jerks, root searches "
                "%ld with crit_points, %ld without\n",
                isw_kpath_name((isw_kpath)path), same ? "bit-identical to scalar" : "DIFFERS",
                handovers, jerks[0], crits[1], crits[0]);
        compared++;
    }
    /* event32: the float batch, on every SIMD path */
    for (int i = 0; i < NA; i++) {
        ps[i].law = ISW_LAW_CONST;
        ps[i].vd_per_m = 0.0;
    }
    static isw_result f32[NA];
    o.method = ISW_METHOD_EVENT32;
    o.path = ISW_KPATH_GENERIC;
    handovers = breaks[0] = breaks[1] = kinks[0] = kinks[1] = jerks[0] = jerks[1] = 0;
    CHECK(isw_kernel_run(&o, ps, sc, NA, acc, n, 0.01, f32, NULL) == ISW_OK);
    CHECK(handovers > 0);
    CHECK(breaks[0] == 0 && breaks[1] > 0);
    CHECK(kinks[0] == 0 && kinks[1] > 0);
    CHECK(jerks[0] == 0 && jerks[1] > 0);
    const long fbreaks = breaks[1], fkinks = kinks[1], fjerks = jerks[1];
    fprintf(stderr,
            "event32 on generic: %ld hand-overs from the float batch, %ld float breakaways, "
            "%ld full jerks\n",
            handovers, fbreaks, fjerks);
    for (int path = ISW_KPATH_AVX2; path <= ISW_KPATH_AVX512; path++) {
        if (!isw_kpath_available((isw_kpath)path)) continue; /* (said above) */
        o.path = (isw_kpath)path;
        handovers = breaks[0] = breaks[1] = kinks[0] = kinks[1] = jerks[0] = jerks[1] = 0;
        CHECK(isw_kernel_run(&o, ps, sc, NA, acc, n, 0.01, got, NULL) == ISW_OK);
        int same = same_results(f32, got, NA);
        CHECK(same);
        CHECK(handovers > 0);
        CHECK(breaks[0] == 0 && breaks[1] == fbreaks);
        CHECK(kinks[0] == 0 && kinks[1] == fkinks);
        CHECK(jerks[0] == 0 && jerks[1] == fjerks);
        fprintf(stderr,
                "event32 on %s: %s, %ld hand-overs from the float batch, %ld float breakaways\n",
                isw_kpath_name((isw_kpath)path), same ? "bit-identical to generic" : "DIFFERS",
                handovers, breaks[1]);
    }
    free(acc);
    int rc = check_report("kernel_batch");
    if (rc == 0 && compared == 0) {
        /* The batched fallback exists only on the SIMD paths: without one this test's subject
         * never ran, so it is skipped, not passed. */
        fprintf(stderr, "skipped: no SIMD path with the batched fallback on this CPU\n");
        return CHECK_SKIP;
    }
    return rc;
}
