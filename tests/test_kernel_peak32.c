/* test_kernel_peak32.c - ISW_METHOD_EVENT32's peak-only lanes (fb 2: a common float step but for
 * the bound of the interior peak of |a_s|), which peak_lanes_f finishes with the float batch's
 * bits where the batch would have taken them (kernel_vec.inc). kernel.c is compiled into the
 * test with its settings (BATCH_MIN 2, so that a step whose only fallback lane is a peak-only
 * one sends it to the scalar fallback, in double), with peak_lanes_f switched on and off
 * (PEAK32_ON) and its lanes counted (PEAK32_HOOK):
 *   - peak_lanes_f on a chunk of such lanes against the float batch on the same lanes: the
 *     same float state, running peaks in both precisions and steps, bit for bit;
 *   - whole runs on constant-law cases, on every path with the float step: the same bits with
 *     peak_lanes_f and without it (every peak-only lane through the float batch or the scalar
 *     fallback), where peak_lanes_f took lanes and lanes went to the scalar fallback. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int peak32_on = 1;
#define PEAK32_ON peak32_on
static long peak32[2]; /* peak-only lanes to peak_lanes_f [0] and to the scalar fallback [1] */
#define PEAK32_HOOK(scalar, n) (peak32[scalar] += (n))
#include "kernel.c"

#include "check.h"
#include "kernel_fixtures.h"

enum { NA = ISW_LANES + 44 }; /* a full group of ISW_LANES and a partial one */

/* A chunk of slipping lanes with float state whose step's a_s has a hump (both ends' jerks
 * point into the step), a running peak below it in lanes 0-7, above it in 8-11 (in the double
 * peak for 8 and 9: the float batch's bound, taken on the larger of both, then holds; lane 8's,
 * 0.4, rounds up in float, which the batch keeps), and a peak displacement above |x1| in
 * 12-15. */
static void peak_chunk(vgroup *G, double *ag0, double *ag1, float *agf0, float *agf1)
{
    isw_iso p = iso(300, 50, 1.0, 0.4, 0.02, 0.03);
    memset(G, 0, sizeof *G);
    G->nw = VCH;
    G->tnow = 37.25;
    for (int i = 0; i < VCH; i++) {
        vgroup_set(G, i, &p, 1.0, 1);
        G->stuck[i] = 0;
        G->jok[i] = 1;
        G->s[i] = G->s_f[i] = 1.0;
        G->x_f[i] = 0.01f + 0.001f * (float)i;
        G->v_f[i] = 0.2f;
        G->acc_f[i] = 0.1f + 0.01f * (float)i;
        G->jerk_f[i] = 40.0f + (float)i;
        G->px1_f[i] = G->x_f[i] + 0.002f;
        G->pv1_f[i] = 0.21f;
        G->pa1_f[i] = 0.12f;
        G->pjr1_f[i] = -35.0f - (float)i;
        G->pa_f[i] = i >= 8 && i < 12 ? (i < 10 ? 0.05f : 0.9f) : 0.2f;
        G->pa[i] = i == 8 ? 0.4 : (i == 9 ? 0.9 : 0.01);
        G->pd_f[i] = i >= 12 ? 0.5f : 0.001f;
        G->pd[i] = i == 13 ? 0.7 : 0.0;
        ag0[i] = 0.05;
        ag1[i] = 0.06 + 0.001 * i;
        agf0[i] = (float)ag0[i];
        agf1[i] = (float)ag1[i];
    }
}

static void chunk_against_batch(void)
{
    static vgroup G, D;
    static double ag0[VW], ag1[VW];
    static float agf0[VW], agf1[VW];
    int gi[VCH];
    for (int i = 0; i < VCH; i++)
        gi[i] = i;
    peak_chunk(&G, ag0, ag1, agf0, agf1);
    double t1 = G.tnow + 0.01;
    D = G;
    peak_lanes_f(&G, gi, VCH, t1, agf0, agf1);
    vbatch32_generic(&D, gi, VCH, t1, ag0, ag1, agf0, agf1);
    int same = 1, raised = 0;
    for (int i = 0; i < VCH; i++) {
        same &= G.x_f[i] == D.x_f[i] && G.v_f[i] == D.v_f[i] && G.acc_f[i] == D.acc_f[i] &&
                G.jerk_f[i] == D.jerk_f[i] && G.s_f[i] == D.s_f[i] && G.pa_f[i] == D.pa_f[i] &&
                G.pd_f[i] == D.pd_f[i] && G.pa[i] == D.pa[i] && G.pd[i] == D.pd[i] &&
                G.jok[i] == D.jok[i] && G.stuck[i] == D.stuck[i] && D.t[i] == t1 &&
                (uint32_t)G.nsteps[i] + G.L[i].steps == D.L[i].steps;
        raised += G.pa_f[i] > 0.2f + 1e-3f && G.pa_f[i] < 0.4f; /* (the hump's peak taken) */
    }
    CHECK(same);
    CHECK(raised == 12); /* (lanes 0-7 and 12-15) */
    CHECK(G.pa[8] == (double)0.4f);
    fprintf(stderr, "peak_lanes_f against the float batch: %s, %d of %d peaks raised (%.9g)\n",
            same ? "the same bits" : "DIFFERENT", raised, VCH, (double)G.pa_f[0]);
}

int main(void)
{
    chunk_against_batch();
    size_t n = 3000;
    double *acc = quake(n, 0.01, 11, 1.0);
    static isw_iso ps[NA];
    static double sc[NA];
    static isw_result ref[NA], got[NA];
    mixed_cases(ps, sc, NA, 9.81 * 0.3);
    for (int i = 0; i < NA; i++) {
        ps[i].law = ISW_LAW_CONST;
        ps[i].vd_per_m = 0.0;
    }
    isw_kopts o = isw_kopts_default();
    o.method = ISW_METHOD_EVENT32;
    int compared = 0;
    for (int path = ISW_KPATH_GENERIC; path <= ISW_KPATH_AVX512; path++) {
        if (!isw_kpath_available((isw_kpath)path)) {
            CHECK_SKIP_CASE("path %s not available on this CPU: not compared",
                            isw_kpath_name((isw_kpath)path));
            continue;
        }
        o.path = (isw_kpath)path;
        peak32_on = 0;
        peak32[0] = peak32[1] = 0;
        CHECK(isw_kernel_run(&o, ps, sc, NA, acc, n, 0.01, ref, NULL) == ISW_OK);
        CHECK(peak32[0] == 0 && peak32[1] == 0);
        peak32_on = 1;
        CHECK(isw_kernel_run(&o, ps, sc, NA, acc, n, 0.01, got, NULL) == ISW_OK);
        int same = 1;
        for (int i = 0; i < NA; i++)
            same &= memcmp(&ref[i], &got[i], sizeof ref[i]) == 0;
        CHECK(same);
        CHECK(peak32[0] > 0 && peak32[1] > 0);
        fprintf(stderr,
                "event32 on %s: %s without peak_lanes_f, %ld lanes there, %ld to the scalar "
                "fallback\n",
                isw_kpath_name((isw_kpath)path), same ? "bit-identical" : "DIFFERENT", peak32[0],
                peak32[1]);
        compared++;
    }
    free(acc);
    int rc = check_report("kernel_peak32");
    if (rc == 0 && compared == 0) {
        fprintf(stderr, "skipped: no SIMD path on this CPU\n");
        return CHECK_SKIP;
    }
    return rc;
}
