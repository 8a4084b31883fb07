/* kernel_break.inc - the breakaways of the held lanes (brkblk, kernel.c) in one precision,
 * included by kernel.c twice in kernel_stages.inc's manner: with R double, RN(name) name,
 * RA(field) field and BREAK_F32 0, the event method's, on the double state (the batch's
 * expressions in its order: its bits, and step_event's); with R float, RN(name) name_f,
 * RA(field) field_f and BREAK_F32 1, ISW_METHOD_EVENT32's, the same expressions in float on the
 * float parameters (constant-law groups), from the stuck lane's double state rounded, as the
 * float batch gathers it. In float the time is relative to the step's start (tau in [0, T1], T1
 * the common float step's h), as in the float batch: absolute times in float would lose the
 * breakaway's instant. A lane committed here slips on, and its state is the float one (the
 * common float step's); the double x, v, x'' and jerk of a slipping lane are lanes_to_double's
 * copy, made where double code takes it over. */

/* A stuck lane's breakaway over [t0, t1] and its slip segment to t1, pure, by value: the per-lane
 * body of break_block and break_chunk. ok: the segment is a common one (brkblk) and cand (a real
 * breaking lane); pa1: the running peak pa0 with the breakaway's jump and the segment's end. */
typedef struct RN(brkseg) {
    R x1, v1, a1, jr1, s, pa1;
    int ok, ncl;
} RN(brkseg);

ISW_PURE_INLINE RN(brkseg)
    RN(break_segment)(R k, R h1, R h1sq, R kh0, R kh0h1, R kh0h1sq, R mg, R f0, R f1, int var, R c,
                      R im, R m, R fsh, R ff, R x0, R pa0, R g0, R g1, R t0, R t1, int cand)
{
    int ncl = 0;
    /* (the held loop found that the lane does not stay stuck; the batch's own test,
     * at ag_at(.., t0) = g0 up to the sign of a zero, which |.| ignores, agrees - in float the
     * float batch's, to which a lane the rounding keeps stuck falls back: its tb is t1) */
    RN(brk4) b = RN(break_away)(m, fsh, ff, im, t0, t1 - t0, g0, g1, t0, t1);
    R agba = RFABS(b.agb + b.accb), pbr = agba > pa0 ? agba : pa0;
    R v0 = K(0.0), a0 = b.accb, s = b.sn, h = t1 - b.tb;
    R jr0 = -(c * a0) * im; /* jerk_at's v = 0 form */
    R x1, v1, a1, jr1;
    RN(herm_eval)
    (k, h1, h1sq, kh0, kh0h1, kh0h1sq, mg, f0, f1, var, c, im, x0, v0, a0, jr0, b.agb, g1, h, s,
     &x1, &v1, &a1, &jr1, &ncl);
    R h3 = h * K(ONE_THIRD);
    int maybe = RN(against)(s, v1) | RN(against)(s, v0 + a0 * h3) | RN(against)(s, v1 - a1 * h3);
    /* v starts at 0: the batch's test of s v / u near 0 (q, its cubic over u), whether the
     * Bernstein test's possible zero is one */
    RN(cub4) hv = RN(hermite4)(v0, h * a0, v1, h * a1);
    /* (the batch's q0 == 0 is s c1 <= 0; its selects of tests as selects of reals, which
     * GCC vectorizes here) */
    int qz = s * hv.c1 <= K(0.0);
    R q0 = qz ? K(0.0) : hv.c1, q1 = hv.c2, q2 = hv.c3;
    R e1 = qz ? s * q1 : s * (q0 + K(0.5) * q1), e2 = qz ? s * (q1 + q2) : s * (q0 + q1 + q2);
    int noroot = (!maybe) | ((e1 > K(0.0)) & (e2 > K(0.0)));
    R as0 = a0 + b.agb, as1 = a1 + g1, aas1 = RFABS(as1);
    R pa1 = aas1 > pbr ? aas1 : pbr;
    R b1 = RFABS(as0 + jr0 * h3), b2 = RFABS(as1 - jr1 * h3);
    int kk = RN(kinked_law)(f1, var) & RN(crosses_zero)(x0, x1);
    int ok = cand & (b.tb < t1) & noroot & !kk & (b1 <= pa1) & (b2 <= pa1);
    RN(brkseg) r = {x1, v1, a1, jr1, s, pa1, ok, ncl};
    return r;
}

/* A held lane's running peak (field pa or pd) as the breakaway starts from it: the double one;
 * in float the larger of the float one and the double one rounded (the float batch's gather:
 * while the lane is stuck its double peak is the current one, the float one an older value). */
#if BREAK_F32
#define BREAK_PEAK(G, field, i)                                                                    \
    ((G)->field##_f[i] > (float)(G)->field[i] ? (G)->field##_f[i] : (float)(G)->field[i])
#else
#define BREAK_PEAK(G, field, i) ((G)->field[i])
#endif

/* A block's lane j's and the group's lane i's parameters as the pure functions take them
 * (GROUP_P's, in R); in float the law is the constant one, so that its selects fold away. */
#if BREAK_F32
#define BREAK_LAW(P, i) ISW_LAW_CONST
#else
#define BREAK_LAW(P, i) (P)->law[i]
#endif
#define BREAK_KP(K, j)                                                                             \
    (K)->k[j], (K)->h1[j], (K)->h1sq[j], (K)->kh0[j], (K)->kh0h1[j], (K)->kh0h1sq[j], (K)->mg[j],  \
        (K)->f0[j], (K)->f1[j], BREAK_LAW(K, j), (K)->c[j], (K)->inv_m[j]
#define BREAK_GP(G, i)                                                                             \
    (G)->RA(k)[i], (G)->RA(h1)[i], (G)->RA(h1sq)[i], (G)->RA(kh0)[i], (G)->RA(kh0h1)[i],           \
        (G)->RA(kh0h1sq)[i], (G)->RA(mg)[i], (G)->RA(f0)[i], (G)->RA(f1)[i], BREAK_LAW(G, i),      \
        (G)->RA(c)[i], (G)->RA(inv_m)[i]

/* Lanes bl[0..n) of the group into the block (n <= VCH; the padding lanes keep what they held,
 * and only cand changes there). ag0, ag1: a_g in R. */
static inline __attribute__((always_inline)) void
RN(break_gather)(const vgroup *G, RN(brkblk) * K, const int *bl, int n, const R *ag0, const R *ag1)
{
    for (int q = n; q < VCH; q++)
        K->cand[q] = 0;
    for (int q = 0; q < n; q++) {
        int i = bl[q];
        K->k[q] = G->RA(k)[i];
        K->c[q] = G->RA(c)[i];
        K->h1[q] = G->RA(h1)[i];
        K->h1sq[q] = G->RA(h1sq)[i];
        K->kh0[q] = G->RA(kh0)[i];
        K->kh0h1[q] = G->RA(kh0h1)[i];
        K->kh0h1sq[q] = G->RA(kh0h1sq)[i];
        K->mg[q] = G->RA(mg)[i];
        K->f0[q] = G->RA(f0)[i];
        K->f1[q] = G->RA(f1)[i];
        K->inv_m[q] = G->RA(inv_m)[i];
        /* (a held lane's state is the double one) */
        K->m[q] = (R)G->m[i];
        K->fsh_st[q] = (R)G->fsh_st[i];
        K->ff_st[q] = (R)G->ff_st[i];
        K->x[q] = (R)G->x[i];
        K->ag0[q] = ag0[i];
        K->ag1[q] = ag1[i];
        K->pa[q] = BREAK_PEAK(G, pa, i);
        K->pd[q] = BREAK_PEAK(G, pd, i);
        K->law[q] = G->law[i];
        K->cand[q] = 1;
    }
}

/* The breakaways and slip segments of the block's first w lanes over [t0, t1] (the batch's
 * expressions, as selects). */
static inline __attribute__((always_inline)) void RN(break_block)(RN(brkblk) * K, R t0, R t1,
                                                                  const int w)
{
    KERNEL_MEASURES("break_lanes");
#pragma omp simd
    for (int j = 0; j < w; j++) {
        RN(brkseg)
        r = RN(break_segment)(BREAK_KP(K, j), K->m[j], K->fsh_st[j], K->ff_st[j], K->x[j], K->pa[j],
                              K->ag0[j], K->ag1[j], t0, t1, K->cand[j]);
        R ax1 = RFABS(r.x1);
        K->x1[j] = r.x1;
        K->v1[j] = r.v1;
        K->a1[j] = r.a1;
        K->jr1[j] = r.jr1;
        K->s[j] = r.s;
        K->pa[j] = r.ok ? r.pa1 : K->pa[j];
        K->pd[j] = r.ok & (ax1 > K->pd[j]) ? ax1 : K->pd[j];
        K->ok[j] = r.ok;
        K->ncl[j] = r.ncl;
    }
}

/* The block's committed lanes back into the group (bl as break_gather's), at t1: in R's state
 * (the slip direction in both). */
static inline __attribute__((always_inline)) void RN(break_scatter)(vgroup *G, const RN(brkblk) * K,
                                                                    const int *bl, int n, double t1)
{
    KERNEL_MEASURES("break_lanes");
    for (int q = 0; q < n; q++) {
        int i = bl[q];
        if (!K->ok[q]) continue;
        G->RA(x)[i] = K->x1[q];
        G->RA(v)[i] = K->v1[q];
        G->RA(acc)[i] = K->a1[q];
        G->RA(s)[i] = K->s[q];
        G->RA(pa)[i] = K->pa[q];
        G->RA(pd)[i] = K->pd[q];
        G->RA(jerk)[i] = K->jr1[q];
#if BREAK_F32
        G->s[i] = (double)K->s[q];
#endif
        G->t[i] = t1;
        G->jok[i] = 1;
        G->stuck[i] = 0;
        G->ncl[i] += K->ncl[q];
        G->nsteps[i]++;
        G->nev[i]++;
        G->fb[i] = 0;
#ifdef BREAK_HOOK
        BREAK_HOOK(BREAK_F32, 1); /* tests only: (precision, breakaways committed) */
#endif
    }
}

/* A chunk with many breakaways (at least BREAK_DENSE of its lanes: 1.8 a chunk on the bench's
 * case mix, more on the paper sweep's, whose neighbouring lanes break away at closer ground
 * accelerations: group_order, kernel.c) is cheaper
 * computed whole, in place, than gathered: break_block's expressions on the chunk's lanes where
 * the held loop set fb, over [t0, t1] (t1d: t1 in double), committed as break_scatter commits.
 * Returns whether a lane of the chunk still falls back. */
static inline __attribute__((always_inline)) int
RN(break_chunk)(vgroup *G, int i0, R t0, R t1, double t1d, const R *ag0, const R *ag1)
{
    KERNEL_MEASURES("break_lanes");
    int fbc = 0;
#ifdef BREAK_HOOK
    int nev0[VCH];
    memcpy(nev0, &G->nev[i0], sizeof nev0);
#endif
#pragma omp simd reduction(| : fbc)
    for (int j = 0; j < VCH; j++) {
        int i = i0 + j;
        /* (fb: the held loop found that the lane does not stay stuck) */
        int cand = G->fb[i] & G->live[i] & G->stuck[i];
        R x0 = (R)G->x[i], pa0 = BREAK_PEAK(G, pa, i), pd0 = BREAK_PEAK(G, pd, i);
        RN(brkseg)
        r = RN(break_segment)(BREAK_GP(G, i), (R)G->m[i], (R)G->fsh_st[i], (R)G->ff_st[i], x0, pa0,
                              ag0[i], ag1[i], t0, t1, cand);
        int ok = r.ok, ncl = r.ncl;
        R x1 = r.x1, v1 = r.v1, a1 = r.a1, jr1 = r.jr1, s = r.s, pa1 = r.pa1;
        R ax1 = RFABS(x1);
#if BREAK_F32
        G->x_f[i] = ok ? x1 : G->x_f[i];
        G->s[i] = ok ? (double)s : G->s[i];
#else
        G->x[i] = ok ? x1 : x0;
#endif
        G->RA(v)[i] = ok ? v1 : G->RA(v)[i];
        G->RA(acc)[i] = ok ? a1 : G->RA(acc)[i];
        G->RA(s)[i] = ok ? s : G->RA(s)[i];
        G->RA(pa)[i] = ok ? pa1 : G->RA(pa)[i];
        G->RA(pd)[i] = ok & (ax1 > pd0) ? ax1 : (ok ? pd0 : G->RA(pd)[i]);
        G->RA(jerk)[i] = ok ? jr1 : G->RA(jerk)[i];
        G->t[i] = ok ? t1d : G->t[i];
        G->jok[i] |= ok;
        G->stuck[i] &= !ok;
        G->ncl[i] += ok ? ncl : 0;
        G->nsteps[i] += ok;
        G->nev[i] += ok;
        G->fb[i] = ok ? 0 : G->fb[i]; /* (a slipping lane keeps its fb, 1 or 2) */
        fbc |= G->fb[i];
    }
#ifdef BREAK_HOOK
    for (int i = i0; i < i0 + VCH; i++) /* (a committed lane's nev rose by 1) */
        BREAK_HOOK(BREAK_F32, G->nev[i] - nev0[i - i0]);
#endif
    return fbc;
}

/* The breakaway lanes bl[0..n) of the group, a block at a time, over [t0, t1] (t1d: t1 in
 * double). */
static inline __attribute__((always_inline)) void
RN(break_lanes)(vgroup *G, const int *bl, int n, R t0, R t1, double t1d, const R *ag0, const R *ag1)
{
    RN(brkblk) *K = &G->RA(K);
    for (int q0 = 0; q0 < n; q0 += VCH) {
        int nq = n - q0 < VCH ? n - q0 : VCH;
        RN(break_gather)(G, K, bl + q0, nq, ag0, ag1);
        /* (one vector when it suffices: an AVX-512 one of doubles; in float the block is one) */
        if (nq <= VCH / 2)
            RN(break_block)(K, t0, t1, VCH / 2);
        else
            RN(break_block)(K, t0, t1, VCH);
        RN(break_scatter)(G, K, bl + q0, nq, t1d);
    }
}

#undef BREAK_PEAK
#undef BREAK_LAW
#undef BREAK_KP
#undef BREAK_GP
