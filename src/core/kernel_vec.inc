/* kernel_vec.inc - the event method with ISW_LANES analyses in SIMD lanes, included by kernel.c
 * once per instruction set with VEC_NAME (the step's name), VEC_SCALE (a_g's scaling),
 * VEC_FLAGS (a chunk's flags from its lanes' fb: chunk_flags, kernel.c),
 * VEC_BATCH (the batched fallback's, undefined for none), VEC_BATCH32 (ISW_METHOD_EVENT32's
 * float one, undefined for none) and VEC_TARGET_ATTR (a GCC target attribute, or undefined for
 * the baseline ISA).
 *
 * Every lane takes the common path in lock step: a stuck lane that stays stuck, or a slipping
 * lane whose Hermite step has no zero of v (Bernstein test), no possible interior peak of
 * |a_s| above its running peak, and a valid jerk from the previous step; and a stuck lane that
 * breaks away inside the step and then slips to its end without another event (break_lanes,
 * kernel_break.inc: the batch's breakaway and slip segment for a chunk of lanes; for event32's
 * float groups in float, break_lanes_f). Those steps are
 * computed here with the same pure functions (herm_eval, force_eval, acc_eval, jerk_eval,
 * break_away) and the same expressions as the scalar step_event, written as selects, so the
 * bits agree. Any other lane (slip-to-stick, reversal, a possible new interior peak, a
 * breakaway followed by another event) falls back to
 * step_event's logic for that step: in VEC_BATCH (kernel_batch.inc), which gathers the step's
 * fallback lanes of the group and runs step_event's loop body as SIMD loops over them (again
 * the same expressions, as selects; a lane needing more passes than the batch makes goes on in
 * the scalar step_event_from), or, for a single lane, in step_event itself; for event32's
 * float groups in VEC_BATCH32, the same loops in float. A lane whose otherwise
 * common step passes x = 0 on a law that bends a_s there is finished per lane by kink_commit
 * (kernel.c), which searches its peak with kink_peak as step_event does; one that only needs
 * the interior peak of |a_s| by peak_lanes (kernel.c), with the batch's bits (for event32's
 * float groups peak_lanes_f, the float batch's).
 *
 * Why loops over chunks. One step is a chain of a force evaluation, a square root and a
 * division deep, and a lane's next step needs this one's end: done lane-vector by lane-vector
 * the processor would mostly wait on that chain. So each piece of the step is one loop over
 * all the group's active chunks of VCH lanes (16, so that GCC uses full AVX-512 vectors for the
 * int and double arrays alike): the chunks are independent, and the processor overlaps their
 * chains. Chunks where no lane slips are skipped; the lanes are in group_order's order (kernel.c:
 * lanes that break away at the same ground acceleration side by side), so stuck and slipping
 * lanes mostly fall in different chunks.
 *
 * What bounds the step. With RK4 (four evaluations of x'' and one of the jerk per step) it was
 * the total floating-point work (a microbenchmark of all-slipping groups: 7.1 ns per
 * lane-step; the square root and the division were only 16 % of it). The Hermite step
 * evaluates x'' and the jerk once, and since then the step is bound by its chain more than by
 * its operations (the development machine, AMD EPYC, CPU family 26, Zen 5, has full 512-bit
 * pipes), so it runs in stages, each a loop of short chains over all slipping chunks (kernel.c,
 * before predict_chunk: why, and what isw_bench_kstep measures), in double, uncontracted:
 * letting GCC contract multiply-adds into FMAs made the kernel 25 % slower. With the kernel's
 * profile (cmake -DISW_KPROF=ON), on 24 Table 3 cases x 100 levels x 20 FEMA records: the step's
 * stages about 25 % of the kernel's time, its tests and commit 20 %, the batched fallback 35 %
 * (README, performance).
 *
 * Why a batch. A fallback lane in scalar code costs 300-1000 cycles of latency-bound,
 * branchy work (root search, a step after a reversal or a breakaway); in VEC_BATCH the
 * same work is shared by a vector of lanes. Its cost is mostly per vector and pass, not per
 * lane: a call with one lane costs about as much as one with ten. So groups are large (a work
 * item, 1600 lanes in the paper's jobs): a step then has about thirty fallback lanes, two full
 * float vectors. */

#ifdef VEC_TARGET_ATTR
#define VEC_FN VEC_TARGET_ATTR static void
#else
#define VEC_FN static void
#endif

/* The batched fallback (kernel_batch.inc): in double, and in float for ISW_METHOD_EVENT32. */
#ifdef VEC_BATCH
#define R double
#define RN(name) name
#define K(c) (c)
#define RFABS fabs
#define BATCH_F32 0
#define BATCH_NAME VEC_BATCH
#define RBATCH vbatch
#define RBF B
#include "kernel_batch.inc"
#undef R
#undef RN
#undef K
#undef RFABS
#undef BATCH_F32
#undef BATCH_NAME
#undef RBATCH
#undef RBF
#endif
#ifdef VEC_BATCH32
#define R float
#define RN(name) name##_f
#define K(c) ((float)(c))
#define RFABS fabsf
#define BATCH_F32 1
#define BATCH_NAME VEC_BATCH32
#define RBATCH vbatch_f
#define RBF Bf
#include "kernel_batch.inc"
#undef R
#undef RN
#undef K
#undef RFABS
#undef BATCH_F32
#undef BATCH_NAME
#undef RBATCH
#undef RBF
#endif

/* a_g at a sample for the group's lanes, scale times the sample: with this instruction set
 * (in run_group, compiled for the baseline one, it was 3 % of the kernel's time). */
VEC_FN VEC_SCALE(const vgroup *G, double a, double *ag)
{
#pragma omp simd
    for (int i = 0; i < G->nchl * VCH; i++)
        ag[i] = G->scale[i] * a;
}

/* ...and in float as well, for ISW_METHOD_EVENT32 (the float values of the same rounded a_g). */
VEC_FN VEC_SCALE32(const vgroup *G, double a, double *ag, float *agf)
{
#pragma omp simd
    for (int i = 0; i < G->nchl * VCH; i++) {
        ag[i] = G->scale[i] * a;
        agf[i] = (float)ag[i];
    }
}

/* Whether event32's common step leaves its peak-only lanes to peak_lanes_f (fb 2): with the
 * float batch, whose bits it gives them. */
#ifdef VEC_BATCH32
#define VEC_PK32 PEAK32_ON
#else
#define VEC_PK32 0
#endif

/* The step of the group's lanes from G->tnow to t1 (h), a_g from ag0 to ag1 (agf0, agf1 in
 * float): VEC_NAME's, and with f32 1 VEC_NAME32's, whose slipping lanes take the common step
 * in float (ISW_METHOD_EVENT32, constant-law groups: kernel.c, before lanes_to_double). */
#ifdef VEC_TARGET_ATTR
VEC_TARGET_ATTR
#endif
static inline __attribute__((always_inline)) void VEC_BODY(vgroup *G, double t1, double h,
                                                           const double *ag0, const double *ag1,
                                                           const float *agf0, const float *agf1,
                                                           const int f32)
{
    int act[VNCH], hld[VNCH], brk[VNCH], bl[VW], nact = 0, nhld = 0, nbrk = 0;
    const int nch = G->nw / VCH;
    KPROF_START();
    /* A lane changes between stuck and slipping only in a fallback, and leaves only in
     * run_group's tail: only chunks marked there are scanned again. Which ones changes from
     * step to step: they are taken from a bit mask, so that only the loop's end is a branch
     * that can be mispredicted, not each chunk's test. */
    for (int w = 0; w < nch; w += 64) {
        for (uint64_t dirty = chunk_bits(G->cdirty + w, nch - w); dirty; dirty &= dirty - 1) {
            const int c = w + __builtin_ctzll(dirty);
            /* (one reduction, slipping in bit 0 and stuck in bit 1: as a SIMD loop; GCC left two
             * reductions scalar) */
            int sh = 0;
#pragma omp simd reduction(| : sh)
            for (int j = 0; j < VCH; j++) {
                int i = c * VCH + j;
                sh |= (G->live[i] & !G->stuck[i]) | (G->live[i] & G->stuck[i]) << 1;
            }
            G->cslip[c] = sh & 1;
            G->cheld[c] = sh >> 1;
            G->cdirty[c] = 0;
        }
    }
    for (int c = 0; c < G->nchl; c++) {
        /* (branch-free: which chunks slip changes from step to step) */
        act[nact] = c;
        nact += G->cslip[c];
        hld[nhld] = c;
        nhld += G->cheld[c];
    }
    KPROF_MARK(SCAN, 1);
    const double h3 = h * ONE_THIRD;
    const float hf = (float)h, h3f = hf * (float)ONE_THIRD;
    /* The Hermite step in stages, each a loop over the slipping chunks (kernel.c, before
     * slip_chunk: why), VEC_QB chunks at a time: the block's lanes stay in L1 from stage to
     * stage (a whole group's do not: it is larger than L1, so that the batch below gets many
     * lanes a call), and the stages pass their values through the block's scratch (xp...dm,
     * lane b0 + j of the block's chunk at b0). The predictor and 1/L at x: */
    int kk[VNCH], nkk = 0;
    for (int qb = 0; qb < nact; qb += VEC_QB) {
        const int qe = qb + VEC_QB < nact ? qb + VEC_QB : nact;
        for (int q = qb; q < qe; q++) {
            if (f32)
                predict_chunk_f(G, act[q] * VCH, (q - qb) * VCH, hf, agf0, agf1);
            else
                predict_chunk(G, act[q] * VCH, (q - qb) * VCH, h, ag0, ag1);
        }
        KPROF_MARK(PREDICT, qe - qb);
        /* the forces there, and the corrector */
        for (int q = qb; q < qe; q++) {
            if (f32)
                force_chunk_f(G, act[q] * VCH, (q - qb) * VCH, 1, agf1);
            else if (G->uconst)
                force_chunk(G, act[q] * VCH, (q - qb) * VCH, 1, ag1);
            else
                force_chunk(G, act[q] * VCH, (q - qb) * VCH, 0, ag1);
        }
        for (int q = qb; q < qe; q++) {
            if (f32)
                solve_chunk_f(G, act[q] * VCH, (q - qb) * VCH, hf);
            else
                solve_chunk(G, act[q] * VCH, (q - qb) * VCH, h);
        }
        KPROF_MARK(STEP, qe - qb);
        /* the event tests and the commit; after all blocks, the chunks with a lane across x = 0
         * on a kinked law (kink_commit: only that chunk's lanes, which the other chunks' tests do
         * not touch; a call outside the loop, whose values then stay in registers) */
        for (int q = qb; q < qe; q++) {
            const int c = act[q], i0 = c * VCH;
            if (f32)
                slip_chunk_f(G, i0, 1, h3f, agf0, agf1, VEC_PK32);
            else if (G->uconst)
                slip_chunk(G, i0, 1, h3, ag0, ag1, 1);
            else
                slip_chunk(G, i0, 0, h3, ag0, ag1, 1);
            int r = VEC_FLAGS(G->fb + i0);
            G->cfb[c] = r & 3;
            /* (a flag per chunk: a list's end, nkk += r >> 2, made each chunk's store wait on the
             * last chunk's tests, a chain through the loop) */
            kk[q] = r >> 2;
        }
        KPROF_MARK(SLIP, qe - qb);
    }
    for (int q = 0; q < nact; q++)
        if (kk[q]) {
            kink_commit(G, act[q] * VCH, h, ag0, ag1, f32);
            nkk++;
        }
    KPROF_MARK(KINK, nkk);
    for (int q = 0; q < nhld; q++) {
        const int c = hld[q], i0 = c * VCH;
        int fbc = 0;
#pragma omp simd reduction(| : fbc)
        for (int j = 0; j < VCH; j++) {
            int i = i0 + j;
            int held = G->live[i] & G->stuck[i];
            int stay = held & stays_stuck(G->m[i], G->fsh_st[i], G->ff_st[i], ag0[i], ag1[i]);
            double aag1 = fabs(ag1[i]);
            G->pa[i] = stay & (aag1 > G->pa[i]) ? aag1 : G->pa[i];
            G->t[i] = stay ? t1 : G->t[i];
            G->nsteps[i] += stay;
            G->fb[i] |= held & !stay;
            fbc |= held & !stay;
        }
        G->cfb[c] |= fbc;
        brk[nbrk] = c;
        nbrk += fbc;
    }
    KPROF_MARK(HELD, nhld);
    /* Breakaways: most finish in break_lanes (kernel_break.inc), on the lanes gathered from
     * their chunks; the chunks' flags change (cfb: whether a lane of the chunk still falls
     * back). With f32 in float, over [0, hf] (the float step's time, relative to its start). */
    int nbl = 0;
    for (int q = 0; q < nbrk; q++) {
        const int n0 = nbl;
        for (int i = brk[q] * VCH; i < (brk[q] + 1) * VCH; i++) {
            bl[nbl] = i; /* (branch-free: kept when the lane breaks away) */
            nbl += G->fb[i] & G->stuck[i];
        }
        if (nbl - n0 >= BREAK_DENSE) { /* (many in the chunk: the chunk in place) */
            nbl = n0;
            if (f32)
                break_chunk_f(G, brk[q] * VCH, 0.0f, hf, t1, agf0, agf1);
            else
                break_chunk(G, brk[q] * VCH, G->tnow, t1, t1, ag0, ag1);
        }
    }
    if (f32)
        break_lanes_f(G, bl, nbl, 0.0f, hf, t1, agf0, agf1);
    else
        break_lanes(G, bl, nbl, G->tnow, t1, t1, ag0, ag1);
    for (int q = 0; q < nbrk; q++) {
        const int c = brk[q];
        int fbc = 0;
        for (int i = c * VCH; i < (c + 1) * VCH; i++)
            fbc |= G->fb[i];
        G->cfb[c] = fbc;
        G->cdirty[c] = 1;
    }
    KPROF_MARK(BREAK, nbrk);
    /* The fallback lanes; their flags are cleared (fb and cfb are 0 at a step's start) and
     * their chunks marked for a scan. */
    int nf = 0, npk = 0;
    /* (the chunks with a fallback lane from a bit mask, 64 chunks a word: a test per chunk was
     * a branch mispredicted at about every fallback chunk) */
    for (int w = 0; w < nch; w += 64) {
        for (uint64_t fbm = chunk_bits(G->cfb + w, nch - w); fbm; fbm &= fbm - 1) {
            const int c = w + __builtin_ctzll(fbm);
            /* the chunk's fb (0, 1 or 2) as two bits a lane, lane j's at 2 j (a SIMD loop), then
             * its lanes in order: fb 1 into the batch's list, fb 2 into peak_lanes' */
            const int i0 = c * VCH;
            unsigned m = 0;
#pragma omp simd reduction(| : m)
            for (int j = 0; j < VCH; j++) {
                m |= (unsigned)G->fb[i0 + j] << 2 * j;
                G->fb[i0 + j] = 0;
            }
            for (unsigned b = m & 0x55555555u; b; b &= b - 1)
                G->B.gi[nf++] = i0 + __builtin_ctz(b) / 2;
            for (unsigned b = m & 0xaaaaaaaau; b; b &= b - 1)
                bl[npk++] = i0 + __builtin_ctz(b) / 2;
            G->cfb[c] = 0;
            G->cdirty[c] = 1;
        }
    }
    KPROF_MARK(FBLIST, nf + npk);
    /* With f32 the peak-only lanes are the float batch's (peak_lanes_f: its bits) only where
     * the batch would have taken them, with the step's other fallback lanes; with fewer they go
     * to the scalar fallback, as every fallback lane of such a step does. */
    const int nfb = nf + npk; /* (the step's lanes for the float batch) */
    if (f32 && npk && nfb < BATCH_MIN) {
#ifdef PEAK32_HOOK
        PEAK32_HOOK(1, npk); /* tests only: (to the scalar fallback, lanes) */
#endif
        for (int q = 0; q < npk; q++)
            G->B.gi[nf++] = bl[q];
        npk = 0;
    }
#ifdef PEAK32_HOOK
    if (f32) PEAK32_HOOK(0, npk); /* tests only: (to peak_lanes_f, lanes) */
#endif
    if (npk) {
        if (f32)
            peak_lanes_f(G, bl, npk, t1, agf0, agf1);
        else
            peak_lanes(G, bl, npk, h, ag0, ag1);
        KPROF_MARK(PEAK, npk);
    }
#ifdef VEC_BATCH32
    if (f32 && nf && nfb >= BATCH_MIN) {
        /* (BATCH_W lanes at a time: kernel.c, vbatch) */
        for (int q = 0; q < nf; q += BATCH_W) {
            int n = nf - q < BATCH_W ? nf - q : BATCH_W;
            VEC_BATCH32(G, G->B.gi + q, n, t1, ag0, ag1, agf0, agf1);
            KPROF_MARK(BSCATTER, n);
        }
        nf = 0; /* (done: no lane left for the scalar fallback) */
    }
#endif
#ifdef VEC_BATCH
    if (!f32 && nf >= BATCH_MIN) {
        for (int q = 0; q < nf; q += BATCH_W) {
            int n = nf - q < BATCH_W ? nf - q : BATCH_W;
            VEC_BATCH(G, G->B.gi + q, n, t1, ag0, ag1, NULL, NULL);
            KPROF_MARK(BSCATTER, n);
        }
        nf = 0; /* (done: no lane left for the scalar fallback) */
    }
#endif
    for (int q = 0; q < nf; q++) {
        int i = G->B.gi[q];
        lane *L = &G->L[i];
        if (f32) lanes_to_double(G, i, 1);
        slip_pre pre = {G->px1[i], G->pv1[i], G->pa1[i], G->pjr1[i], G->pncl[i]};
        G->t[i] = G->tnow;
        vgroup_to_lane(G, i);
        step_event(L, t1, ag0[i], ag1[i], L->stuck || !L->jerk_ok ? NULL : &pre);
        vgroup_from_lane(G, i);
        if (f32) lanes_to_float(G, i, 1);
    }
    KPROF_MARK(SCALAR, nf);
}

/* retire_at_rest (kernel.c) with this instruction set, as VEC_NAME_rest */
#define VEC_PASTE_(a, b) a##b
#define VEC_PASTE(a, b) VEC_PASTE_(a, b)
#ifdef VEC_TARGET_ATTR
VEC_TARGET_ATTR
#endif
static int VEC_PASTE(VEC_NAME, _rest)(vgroup *G, const rest_tab *T, const double *acc, size_t k,
                                      size_t npts, double t, double t_end)
{
    return retire_at_rest(G, T, acc, k, npts, t, t_end);
}
#undef VEC_PASTE
#undef VEC_PASTE_

VEC_FN VEC_NAME(vgroup *G, double t1, double h, const double *ag0, const double *ag1)
{
    VEC_BODY(G, t1, h, ag0, ag1, NULL, NULL, 0);
}

VEC_FN VEC_NAME32(vgroup *G, double t1, double h, const double *ag0, const double *ag1,
                  const float *agf0, const float *agf1)
{
    VEC_BODY(G, t1, h, ag0, ag1, agf0, agf1, 1);
}

#undef VEC_FN
#undef VEC_PK32
