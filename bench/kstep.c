/* kstep.c - isw_bench_kstep: a microbenchmark of the kernel's SIMD step, for
 * developers. It compiles kernel.c in, as the kernel's tests do, and runs the step's own
 * functions (predict_chunk, force_chunk, solve_chunk, slip_chunk) on a
 * group of slipping lanes of Table 3 parameters, with nothing else in the way: no events, no
 * batch, no record (a_g is held at fixed values; every 20 steps the state is set back, so
 * that every lane keeps slipping and every step commits).
 *
 * It prints the time per chunk of 16 lanes for three arrangements of the same work:
 *   staged    each part a loop over VEC_QB chunks at a time, as VEC_BODY runs it;
 *   per-chunk the parts one after the other for each chunk, in one loop over the chunks (the
 *             predictor done twice);
 *   chained   one chunk, staged, so that every step waits on the last one's commit.
 * staged against chained says how much the processor overlaps independent chunks (it cannot
 * overlap chained steps at all); staged against per-chunk what the stages buy.
 * Min over --repeats runs of --steps steps each; ns from clock_gettime, and time-stamp ticks
 * on x86. The figures move with the machine's load: compare them as ratios within one run. */
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "kernel.c"

#if defined(__x86_64__) && defined(__GNUC__)
#include <x86intrin.h>
#define TICKS() __rdtsc()
#else
#define TICKS() 0ull
#endif

typedef struct stamp {
    double ns;
    unsigned long long ticks;
} stamp;

static stamp now(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    stamp s = {(double)ts.tv_sec * 1e9 + (double)ts.tv_nsec, TICKS()};
    return s;
}

#define KS_H 0.005 /* the step, s: a FEMA record's sample interval */

/* The step's parts on chunks c0..c1 of the group, each part a loop over all of them (staged),
 * or all parts for one chunk before the next (per-chunk). Compiled once per instruction set. */
#define KS_STEP_FNS(SUFFIX, ATTR, FLAGS)                                                           \
    ATTR __attribute__((noinline)) static int staged_##SUFFIX(                                     \
        vgroup *G, int c0, int c1, const double *ag0, const double *ag1)                           \
    {                                                                                              \
        int r = 0;                                                                                 \
        for (int cb = c0; cb < c1; cb += VEC_QB) {                                                 \
            const int ce = cb + VEC_QB < c1 ? cb + VEC_QB : c1;                                    \
            for (int c = cb; c < ce; c++)                                                          \
                predict_chunk(G, c *VCH, (c - cb) * VCH, KS_H, ag0, ag1);                          \
            for (int c = cb; c < ce; c++)                                                          \
                force_chunk(G, c *VCH, (c - cb) * VCH, 1, ag1);                                    \
            for (int c = cb; c < ce; c++)                                                          \
                solve_chunk(G, c *VCH, (c - cb) * VCH, KS_H);                                      \
            for (int c = cb; c < ce; c++) {                                                        \
                slip_chunk(G, c *VCH, 1, KS_H *ONE_THIRD, ag0, ag1, 0);                            \
                r |= FLAGS(G->fb + c * VCH);                                                       \
            }                                                                                      \
        }                                                                                          \
        return r;                                                                                  \
    }                                                                                              \
    ATTR __attribute__((noinline)) static int perchunk_##SUFFIX(                                   \
        vgroup *G, int c0, int c1, const double *ag0, const double *ag1)                           \
    {                                                                                              \
        int r = 0;                                                                                 \
        for (int c = c0; c < c1; c++) {                                                            \
            predict_chunk(G, c *VCH, 0, KS_H, ag0, ag1);                                           \
            force_chunk(G, c *VCH, 0, 1, ag1);                                                     \
            solve_chunk(G, c *VCH, 0, KS_H);                                                       \
            slip_chunk(G, c *VCH, 1, KS_H *ONE_THIRD, ag0, ag1, 0);                                \
            r |= FLAGS(G->fb + c * VCH);                                                           \
        }                                                                                          \
        return r;                                                                                  \
    }

KS_STEP_FNS(generic, , chunk_flags)
#if defined(__x86_64__) && defined(__GNUC__)
KS_STEP_FNS(avx2, __attribute__((target("avx2"))), chunk_flags)
KS_STEP_FNS(avx512, __attribute__((target("avx512f,avx512dq,prefer-vector-width=512"))),
            chunk_flags_avx512)
#endif

typedef int (*step_fn)(vgroup *, int, int, const double *, const double *);

/* Slipping lanes, set back to the same state: x spread over the lanes, moving at 0.3 m/s. */
static void reset_state(vgroup *G)
{
    for (int i = 0; i < G->nw; i++) {
        G->x[i] = 0.01 + 0.001 * (i % 256); /* (0.01-0.27 m: on the common path) */
        G->v[i] = 0.3;
        G->acc[i] = -0.1;
        G->jerk[i] = 0.01;
        G->fb[i] = 0;
    }
}

/* --steps steps of fn over chunks [0, nch), --repeats times: the fastest run's time per
 * chunk-step, and whether every lane committed every step (the work measured is the common
 * path's). */
static stamp run(step_fn fn, vgroup *G, int nch, int steps, int repeats, const double *ag0,
                 const double *ag1, int *allok)
{
    stamp best = {1e300, 0};
    *allok = 1;
    for (int rep = 0; rep < repeats; rep++) {
        reset_state(G);
        stamp t0 = now();
        int r = 0;
        for (int k = 0; k < steps; k++) {
            if (k % 20 == 0) reset_state(G);
            r |= fn(G, 0, nch, ag0, ag1);
        }
        stamp t1 = now();
        *allok &= !r;
        double per = (t1.ns - t0.ns) / ((double)steps * nch);
        if (per < best.ns) {
            best.ns = per;
            best.ticks = (t1.ticks - t0.ticks) / ((unsigned long long)steps * (unsigned)nch);
        }
    }
    return best;
}

static void usage(FILE *f)
{
    fprintf(f, "usage: isw_bench_kstep [--path generic|avx2|avx512] [--steps N] [--repeats N] "
               "[--json]\n");
}

int main(int argc, char **argv)
{
    const char *path = NULL;
    int steps = 4000, repeats = 15, json = 0;
    for (int a = 1; a < argc; a++) {
        if (strcmp(argv[a], "--path") == 0 && a + 1 < argc)
            path = argv[++a];
        else if (strcmp(argv[a], "--steps") == 0 && a + 1 < argc)
            steps = atoi(argv[++a]);
        else if (strcmp(argv[a], "--repeats") == 0 && a + 1 < argc)
            repeats = atoi(argv[++a]);
        else if (strcmp(argv[a], "--json") == 0)
            json = 1;
        else if (strcmp(argv[a], "--help") == 0) {
            usage(stdout);
            return 0;
        } else {
            usage(stderr);
            return 2;
        }
    }
    if (steps < 1 || repeats < 1) {
        usage(stderr);
        return 2;
    }
    isw_kpath p = path ? (isw_kpath)isw_kpath_parse(path) : isw_kpath_resolve(ISW_KPATH_AUTO);
    if ((int)p < 0 || p == ISW_KPATH_AUTO || p == ISW_KPATH_SCALAR || !isw_kpath_available(p)) {
        fprintf(stderr, "isw_bench_kstep: path %s is not a SIMD path this machine has\n",
                path ? path : "?");
        return 2;
    }
    step_fn staged = staged_generic, perchunk = perchunk_generic;
#if defined(__x86_64__) && defined(__GNUC__)
    if (p == ISW_KPATH_AVX2) {
        staged = staged_avx2;
        perchunk = perchunk_avx2;
    } else if (p == ISW_KPATH_AVX512) {
        staged = staged_avx512;
        perchunk = perchunk_avx512;
    }
#endif
    vgroup *G = calloc(1, sizeof *G);
    if (!G) {
        fprintf(stderr, "isw_bench_kstep: out of memory\n");
        return 1;
    }
    /* a full group of Table 3's constant law: K 100-600, C 0-200, h1 1, h0 0.5, mu0 0.01,
     * r 0.02, a_g of a few hundredths of g */
    double ag0[VW], ag1[VW];
    isw_iso iso = isw_iso_default();
    G->nw = VW;
    for (int i = 0; i < VW; i++) {
        iso.law = ISW_LAW_CONST;
        iso.k_kn_m = 100.0 + 100.0 * (i % 6);
        iso.c_kns_m = 50.0 * (i % 5);
        iso.h1_m = 1.0;
        iso.h0_m = 0.5;
        iso.mu0 = 0.01;
        iso.r_per_m = 0.02;
        vgroup_set(G, i, &iso, 1.0, 1);
        G->stuck[i] = 0;
        G->s[i] = 1.0;
        G->jok[i] = 1;
        G->pa[i] = 10.0;
        G->pd[i] = 1.0;
        ag0[i] = 0.1 * (i % 3);
        ag1[i] = 0.12 * (i % 3);
    }
    G->uconst = 1;
    int ok1, ok2, ok3;
    stamp st = run(staged, G, VNCH, steps, repeats, ag0, ag1, &ok1);
    stamp pc = run(perchunk, G, VNCH, steps, repeats, ag0, ag1, &ok2);
    stamp ch = run(staged, G, 1, steps * VNCH, repeats, ag0, ag1, &ok3);
    free(G);
    if (!(ok1 & ok2 & ok3)) {
        fprintf(stderr, "isw_bench_kstep: a lane left the common path; the figures would not be "
                        "the step's\n");
        return 1;
    }
    const char *pn = isw_kpath_name(p);
    if (json) {
        printf("{\"path\": \"%s\", \"lanes_per_chunk\": %d, \"chunks\": %d, \"steps\": %d, "
               "\"staged_ns\": %.3f, \"perchunk_ns\": %.3f, \"chained_ns\": %.3f, "
               "\"staged_ticks\": %llu, \"perchunk_ticks\": %llu, \"chained_ticks\": %llu}\n",
               pn, VCH, VNCH, steps, st.ns, pc.ns, ch.ns, st.ticks, pc.ticks, ch.ticks);
        return 0;
    }
    printf("the SIMD step (predictor, forces, corrector, tests, commit) on %s, per chunk of %d "
           "slipping lanes, min of %d runs of %d steps:\n",
           pn, VCH, repeats, steps);
    printf("  staged     %d chunks, each part a loop over them  %8.2f ns  %6llu ticks\n", VNCH,
           st.ns, st.ticks);
    printf("  per-chunk  %d chunks, the parts chunk by chunk    %8.2f ns  %6llu ticks  (%.2fx "
           "staged)\n",
           VNCH, pc.ns, pc.ticks, pc.ns / st.ns);
    printf("  chained    1 chunk, each step waits on the last   %8.2f ns  %6llu ticks  (%.2fx "
           "staged)\n",
           ch.ns, ch.ticks, ch.ns / st.ns);
    printf("  per lane-step, staged: %.3f ns\n", st.ns / VCH);
    return 0;
}
