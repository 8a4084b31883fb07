/* kernel_stages.inc - the SIMD step's stages on a chunk of 16 lanes (kernel.c, before its
 * inclusion: what each does and why they are loops of their own), included by kernel.c twice
 * in kernel_real.inc's manner: with R double, RN(name) name and RA(field) field, the event
 * method's stages on the group's double arrays, and with R float, RN(name) name_f and
 * RA(field) field_f, ISW_METHOD_EVENT32's on its float arrays (called with uconst 1: its float
 * step runs on constant-law groups only). RFABS is fabs of R. */

static inline __attribute__((always_inline)) void RN(predict_chunk)(vgroup *G, int i0, int b0, R h,
                                                                    const R *ag0, const R *ag1)
{
#pragma omp simd
    for (int j = 0; j < VCH; j++) {
        int i = i0 + j, b = b0 + j;
        R xp, vp;
        RN(herm_predict)
        (G->RA(x)[i], G->RA(v)[i], G->RA(acc)[i], G->RA(jerk)[i], ag0[i], ag1[i], h, &xp, &vp);
        G->RA(xp)[b] = xp;
        G->RA(vp)[b] = vp;
        G->RA(il)[b] = RN(inv_length)(G->RA(h1sq)[i], xp);
    }
}

static inline __attribute__((always_inline)) void RN(force_chunk)(vgroup *G, int i0, int b0,
                                                                  int uconst, const R *ag1)
{
#pragma omp simd
    for (int j = 0; j < VCH; j++) {
        int i = i0 + j, b = b0 + j;
        int ncl = 0, var = uconst ? ISW_LAW_CONST : G->law[i];
        R ap, dm;
        RN(herm_forces)
        (G->RA(k)[i], G->RA(h1)[i], G->RA(h1sq)[i], G->RA(kh0)[i], G->RA(kh0h1)[i],
         G->RA(kh0h1sq)[i], G->RA(mg)[i], G->RA(f0)[i], G->RA(f1)[i], var, G->RA(c)[i],
         G->RA(inv_m)[i], ag1[i], G->RA(s)[i], G->RA(xp)[b], G->RA(vp)[b], G->RA(il)[b], &ap, &dm,
         &ncl);
        G->RA(ap)[b] = ap;
        G->RA(dm)[b] = dm;
        G->pncl[i] = ncl;
    }
}

static inline __attribute__((always_inline)) void RN(solve_chunk)(vgroup *G, int i0, int b0, R h)
{
#pragma omp simd
    for (int j = 0; j < VCH; j++) {
        int i = i0 + j, b = b0 + j;
        R x1, v1, a1, jr1;
        RN(herm_solve)
        (G->RA(c)[i], G->RA(inv_m)[i], G->RA(x)[i], G->RA(v)[i], G->RA(acc)[i], G->RA(jerk)[i], h,
         G->RA(vp)[b], G->RA(ap)[b], G->RA(dm)[b], &x1, &v1, &a1, &jr1);
        G->RA(px1)[i] = x1;
        G->RA(pv1)[i] = v1;
        G->RA(pa1)[i] = a1;
        G->RA(pjr1)[i] = jr1;
    }
}

/* The event tests and the commit of the chunk at i0, from solve_chunk's step. A lane that
 * falls back gets fb 1, or with pkc 1, when its step is common but for the bound of the
 * interior peak of |a_s|, fb 2 (peak_lanes); one that passes x = 0 on a kinked law fb 4
 * (kink_commit). The chunk's flags are taken from fb afterwards (chunk_flags, kernel.c). */
static inline __attribute__((always_inline)) void
RN(slip_chunk)(vgroup *G, int i0, int uconst, R h3, const R *ag0, const R *ag1, const int pkc)
{
    KERNEL_MEASURES("slip_chunk (kernel_stages.inc)");
#pragma omp simd
    for (int j = 0; j < VCH; j++) {
        /* (the constant law is never clamped: its clamp count is 0) */
        int i = i0 + j, ncl = uconst ? 0 : G->pncl[i];
        R x0 = G->RA(x)[i], v0 = G->RA(v)[i], a0 = G->RA(acc)[i], si = G->RA(s)[i];
        R x1 = G->RA(px1)[i], v1 = G->RA(pv1)[i], a1 = G->RA(pa1)[i], jr1 = G->RA(pjr1)[i];
        int var = uconst ? ISW_LAW_CONST : G->law[i];
        /* (the three tests' OR as the negation of their negations' AND, the same value: so GCC 12
         * keeps it in mask registers, where the OR went through general ones) */
        int maybe = !(!RN(against)(si, v1) & !RN(against)(si, v0 + a0 * h3) &
                      !RN(against)(si, v1 - a1 * h3));
        R as0 = a0 + ag0[i], as1 = a1 + ag1[i];
        R aas1 = RFABS(as1);
        R pa1 = aas1 > G->RA(pa)[i] ? aas1 : G->RA(pa)[i];
        R b1 = RFABS(as0 + G->RA(jerk)[i] * h3), b2 = RFABS(as1 - jr1 * h3);
        int slipping = G->live[i] & !G->stuck[i];
        /* a step that passes x = 0 on a law that bends a_s there: its peak is kink_peak's
         * (kink_commit, after this loop), not the one cubic's bound */
        int base = slipping & !maybe & G->jok[i];
        int kink = base & RN(kinked_law)(G->RA(f1)[i], var) & RN(crosses_zero)(x0, x1);
        int bound = (b1 <= pa1) & (b2 <= pa1);
        int ok = base & !kink & bound, pk = pkc & base & !kink & !bound;
        R ax1 = RFABS(x1);
        G->RA(x)[i] = ok ? x1 : x0;
        G->RA(v)[i] = ok ? v1 : v0;
        G->RA(acc)[i] = ok ? a1 : a0;
        G->RA(pa)[i] = ok ? pa1 : G->RA(pa)[i];
        G->RA(jerk)[i] = ok ? jr1 : G->RA(jerk)[i];
        G->RA(pd)[i] = ok & (ax1 > G->RA(pd)[i]) ? ax1 : G->RA(pd)[i];
        G->ncl[i] += ok ? ncl : 0;
        G->nsteps[i] += ok;
        G->fb[i] = (slipping & !ok & !kink) + pk + (kink << 2);
    }
}
