/* test_kernel_batch.c - the batched fallback (kernel_vec.inc) in the corners the library's
 * settings hardly reach: kernel.c is compiled into this test with batches of a single lane
 * allowed (BATCH_MIN 1) and one pass of step_event's loop per batch (BATCH_SEGMENTS 1), so that
 * every lane with a second event in a step is handed over to the scalar step_event_from. Every
 * SIMD path must still give the scalar reference's bits, and the hand-over must have happened
 * (a hook counts it). A full group and a partial one, both friction laws. And ISW_METHOD_EVENT32
 * on constant-law cases, whose batch is the float one on every SIMD path, the baseline one
 * included: every path gives the baseline path's bits, and the float batch's hand-over to the
 * scalar step_event_from happened on each, as did the float breakaways (break_lanes_f,
 * break_chunk_f) and the float kink steps (kink_commit_f), the same number of times on each
 * path (hooks count them; the event method makes its breakaways in double). */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static long handovers;
#define BATCH_SEGMENTS 1
#define BATCH_MIN 1
#define BATCH_HANDOVER_HOOK() (handovers++)
static long breaks[2], kinks; /* breakaways committed in double [0] and float [1]; float kinks */
#define BREAK_HOOK(f32, n) (breaks[f32] += (n))
#define KINK_HOOK(k) (kinks += (k))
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

/* kink_commit_f on one chunk against kink_commit: a lane whose step passes x = 0 (the constant
 * law with r = 0.1 1/m, heavily damped: |a_s| peaks at the crossing, well above its ends) gets
 * kink_commit's peak to float precision and its commit; the other lanes are left alone. */
static void kink_float_vs_double(void)
{
    static vgroup G;
    isw_iso p = iso(300, 250, 1.0, 0.4, 0.02, 0.1);
    double h = 0.04, ag0[VW] = {0}, ag1[VW] = {0};
    float agf0[VW] = {0}, agf1[VW] = {0};
    const int kl = 5; /* the kink lane */
    G.nw = VCH;
    for (int i = 0; i < VCH; i++) {
        vgroup_set(&G, i, &p, 1.0, 1);
        double x0 = i == kl ? -0.01 : 0.02, x1 = i == kl ? 0.01 : 0.03;
        G.stuck[i] = 0;
        G.jok[i] = 1;
        G.x[i] = x0;
        G.px1[i] = x1;
        G.v[i] = G.pv1[i] = 0.5;
        G.acc[i] = G.pa1[i] = -0.1;
        G.jerk[i] = G.pjr1[i] = 0.0;
        G.s[i] = 1.0;
        G.pa[i] = G.pd[i] = 0.0;
        G.pncl[i] = 0;
        G.x_f[i] = (float)x0;
        G.px1_f[i] = (float)x1;
        G.v_f[i] = G.pv1_f[i] = 0.5f;
        G.acc_f[i] = G.pa1_f[i] = -0.1f;
        G.jerk_f[i] = G.pjr1_f[i] = 0.0f;
        G.s_f[i] = 1.0f;
        G.pa_f[i] = G.pd_f[i] = 0.0f;
    }
    kink_commit(&G, 0, h, ag0, ag1);
    kinks = 0;
    kink_commit_f(&G, 0, (float)h, agf0, agf1);
    double pd = G.pa[kl], pf = G.pa_f[kl];
    CHECK(kinks == 1);
    CHECK(pd > 2.0 * 0.1); /* (the crossing's peak, not the ends' |a_s| = 0.1) */
    CHECK(fabs(pf - pd) <= 1e-5 * pd);
    CHECK(G.x_f[kl] == 0.01f && G.v_f[kl] == 0.5f && G.pd_f[kl] == 0.01f);
    CHECK(G.nsteps[kl] == 2); /* (one from each commit) */
    int others = 1;
    for (int i = 0; i < VCH; i++)
        others &= i == kl || (G.x_f[i] == 0.02f && G.pa_f[i] == 0.0f && G.nsteps[i] == 0);
    CHECK(others);
    fprintf(stderr, "kink_commit_f: peak %.9g against kink_commit's %.9g\n", pf, pd);
}

int main(void)
{
    kink_float_vs_double();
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
        handovers = breaks[0] = breaks[1] = 0;
        CHECK(isw_kernel_run(&o, ps, sc, NA, acc, n, 0.01, got, NULL) == ISW_OK);
        int same = 1;
        for (int i = 0; i < NA; i++)
            same &= memcmp(&ref[i], &got[i], sizeof ref[i]) == 0;
        CHECK(same);
        CHECK(handovers > 0);
        CHECK(breaks[0] > 0 && breaks[1] == 0);
        fprintf(stderr, "path %s: %s, %ld hand-overs to step_event_from\n",
                isw_kpath_name((isw_kpath)path), same ? "bit-identical to scalar" : "DIFFERS",
                handovers);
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
    handovers = breaks[0] = breaks[1] = kinks = 0;
    CHECK(isw_kernel_run(&o, ps, sc, NA, acc, n, 0.01, f32, NULL) == ISW_OK);
    CHECK(handovers > 0);
    CHECK(breaks[0] == 0 && breaks[1] > 0 && kinks > 0);
    const long fbreaks = breaks[1], fkinks = kinks;
    fprintf(stderr,
            "event32 on generic: %ld hand-overs from the float batch, %ld float breakaways, "
            "%ld float kink steps\n",
            handovers, fbreaks, fkinks);
    for (int path = ISW_KPATH_AVX2; path <= ISW_KPATH_AVX512; path++) {
        if (!isw_kpath_available((isw_kpath)path)) continue; /* (said above) */
        o.path = (isw_kpath)path;
        handovers = breaks[0] = breaks[1] = kinks = 0;
        CHECK(isw_kernel_run(&o, ps, sc, NA, acc, n, 0.01, got, NULL) == ISW_OK);
        int same = 1;
        for (int i = 0; i < NA; i++)
            same &= memcmp(&f32[i], &got[i], sizeof f32[i]) == 0;
        CHECK(same);
        CHECK(handovers > 0);
        CHECK(breaks[0] == 0 && breaks[1] == fbreaks && kinks == fkinks);
        fprintf(stderr,
                "event32 on %s: %s, %ld hand-overs from the float batch, %ld float breakaways, "
                "%ld float kink steps\n",
                isw_kpath_name((isw_kpath)path), same ? "bit-identical to generic" : "DIFFERS",
                handovers, breaks[1], kinks);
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
