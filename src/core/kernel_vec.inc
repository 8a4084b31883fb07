/* kernel_vec.inc - the event method with ISW_LANES analyses in SIMD lanes, included by kernel.c
 * once per instruction set with VEC_NAME (the function's name) and VEC_TARGET_ATTR (a GCC
 * target attribute, or undefined for the baseline ISA).
 *
 * Every lane takes the common path in lock step: a stuck lane that stays stuck, or a slipping
 * lane whose RK4 step has no zero of v (Bernstein test), no possible interior peak of |a_s|
 * above its running peak, and a valid jerk from the previous step. Those steps are computed
 * here with the same pure functions (force_eval, acc_eval, jerk_eval) and the same expressions
 * as the scalar rk4_eval and step_event, written as selects, so the bits agree. Any other lane
 * (breakaway, slip-to-stick, reversal, a possible new interior peak) is handed to the scalar
 * step_event for that one step: events are rare per lane, so the lanes stay in SIMD most of the
 * time.
 *
 * Why stages. One RK4 step is a chain of four force evaluations, each a square root and a
 * division deep, and a lane's next step needs this one's end: done lane-vector by lane-vector
 * the processor mostly waits on that chain. So the step is split into one loop per stage over
 * all the group's active chunks of VCH lanes (16, so that GCC uses full AVX-512 vectors for the
 * int and double arrays alike): the chunks are independent, and the processor overlaps their
 * chains. Chunks where no lane slips are skipped; lanes hold neighbouring intensity levels, so
 * stuck and slipping lanes mostly fall in different chunks. (Measured: 5-8 % faster than one
 * loop over 16 lanes; the step is bounded neither by the divider (fewer divisions, or Newton
 * reciprocal square roots, did not help) nor by instruction count (dropping the variable law's
 * terms for groups of the constant law did not help).) */

#ifdef VEC_TARGET_ATTR
#define VEC_FN VEC_TARGET_ATTR static void
#else
#define VEC_FN static void
#endif

VEC_FN VEC_NAME(vgroup *G, double t1, double h, const double *ag0, const double *ag1)
{
    int act[VNCH], nact = 0, held_any = 0;
    for (int c = 0; c < VNCH; c++) {
        int slip = 0, held = 0;
        for (int j = 0; j < VCH; j++) {
            int i = c * VCH + j;
            slip |= G->live[i] & !G->stuck[i];
            held |= G->live[i] & G->stuck[i];
        }
        if (slip)
            act[nact++] = c;
        held_any |= held;
        G->cfb[c] = 0;
    }
    for (int i = 0; i < VW; i++)
        G->fb[i] = 0;
    const double hh = 0.5 * h, h6 = h * ONE_SIXTH, h3 = h * ONE_THIRD;
    /* rk4_eval's stages, one loop each (the same expressions in the same order). */
    for (int q = 0; q < nact; q++) {
        const int i0 = act[q] * VCH;
#pragma omp simd
        for (int j = 0; j < VCH; j++) {
            int i = i0 + j, ncl = 0;
            double x0 = G->x[i], v0 = G->v[i], a0 = G->acc[i];
            double agm = 0.5 * (ag0[i] + ag1[i]), kx2 = v0 + hh * a0;
            G->kv2[i] = acc_eval(GROUP_P(G, i), agm, x0 + hh * v0, kx2, G->s[i], &ncl);
            G->agm[i] = agm;
            G->kx2[i] = kx2;
            G->ncl_s[i] = ncl;
        }
    }
    for (int q = 0; q < nact; q++) {
        const int i0 = act[q] * VCH;
#pragma omp simd
        for (int j = 0; j < VCH; j++) {
            int i = i0 + j, ncl = 0;
            double x0 = G->x[i], v0 = G->v[i];
            double kx3 = v0 + hh * G->kv2[i];
            G->kv3[i] = acc_eval(GROUP_P(G, i), G->agm[i], x0 + hh * G->kx2[i], kx3, G->s[i],
                                 &ncl);
            G->ncl_s[i] += ncl;
        }
    }
    for (int q = 0; q < nact; q++) {
        const int i0 = act[q] * VCH;
#pragma omp simd
        for (int j = 0; j < VCH; j++) {
            int i = i0 + j, ncl = 0;
            double x0 = G->x[i], v0 = G->v[i], a0 = G->acc[i];
            double kx2 = G->kx2[i], kv2 = G->kv2[i], kv3 = G->kv3[i];
            double kx3 = v0 + hh * kv2;
            double kx4 = v0 + h * kv3;
            double kv4 = acc_eval(GROUP_P(G, i), ag1[i], x0 + h * kx3, kx4, G->s[i], &ncl);
            G->px1[i] = x0 + h6 * ((v0 + kx4) + 2.0 * (kx2 + kx3));
            G->pv1[i] = v0 + h6 * ((a0 + kv4) + 2.0 * (kv2 + kv3));
            G->ncl_s[i] += ncl;
        }
    }
    /* The step's end: x'' and the jerk there... */
    for (int q = 0; q < nact; q++) {
        const int i0 = act[q] * VCH;
#pragma omp simd
        for (int j = 0; j < VCH; j++) {
            int i = i0 + j, ncl = G->ncl_s[i];
            double x1 = G->px1[i], v1 = G->pv1[i], si = G->s[i];
            double a1 = acc_eval(GROUP_P(G, i), ag1[i], x1, v1, si, &ncl);
            G->pa1[i] = a1;
            G->pjr1[i] = jerk_eval(GROUP_P(G, i), x1, v1, a1, si);
            G->pncl[i] = ncl;
        }
    }
    /* ...the event tests, and the commit (a loop of its own: GCC if-converts it only apart). */
    for (int q = 0; q < nact; q++) {
        const int c = act[q], i0 = c * VCH;
        int fbc = 0;
#pragma omp simd reduction(| : fbc)
        for (int j = 0; j < VCH; j++) {
            int i = i0 + j, ncl = G->pncl[i];
            double x0 = G->x[i], v0 = G->v[i], a0 = G->acc[i], si = G->s[i];
            double x1 = G->px1[i], v1 = G->pv1[i], a1 = G->pa1[i], jr1 = G->pjr1[i];
            int maybe = against(si, v1) | against(si, v0 + a0 * h3) | against(si, v1 - a1 * h3);
            double as0 = a0 + ag0[i], as1 = a1 + ag1[i];
            double aas1 = fabs(as1);
            double pa1 = aas1 > G->pa[i] ? aas1 : G->pa[i];
            double b1 = fabs(as0 + G->jerk[i] * h3), b2 = fabs(as1 - jr1 * h3);
            int slipping = G->live[i] & !G->stuck[i];
            int ok = slipping & !maybe & G->jok[i] & (b1 <= pa1) & (b2 <= pa1);
            double ax1 = fabs(x1);
            G->x[i] = ok ? x1 : x0;
            G->v[i] = ok ? v1 : v0;
            G->acc[i] = ok ? a1 : a0;
            G->pa[i] = ok ? pa1 : G->pa[i];
            G->jerk[i] = ok ? jr1 : G->jerk[i];
            G->pd[i] = ok & (ax1 > G->pd[i]) ? ax1 : G->pd[i];
            G->t[i] = ok ? t1 : G->t[i];
            G->ncl[i] += ok ? ncl : 0;
            G->nsteps[i] += ok;
            G->fb[i] = slipping & !ok;
            fbc |= slipping & !ok;
        }
        G->cfb[c] = fbc;
    }
    if (held_any) {
        for (int c = 0; c < VNCH; c++) {
            const int i0 = c * VCH;
            int fbc = 0;
#pragma omp simd reduction(| : fbc)
            for (int j = 0; j < VCH; j++) {
                int i = i0 + j;
                double u0 = G->m[i] * ag0[i] + G->fsh_st[i], u1 = G->m[i] * ag1[i] + G->fsh_st[i];
                int held = G->live[i] & G->stuck[i];
                int stay = held & (fabs(u1) <= G->ff_st[i]) & (fabs(u0) <= G->ff_st[i]);
                double aag1 = fabs(ag1[i]);
                G->pa[i] = stay & (aag1 > G->pa[i]) ? aag1 : G->pa[i];
                G->t[i] = stay ? t1 : G->t[i];
                G->nsteps[i] += stay;
                G->fb[i] |= held & !stay;
                fbc |= held & !stay;
            }
            G->cfb[c] |= fbc;
        }
    }
    for (int c = 0; c < VNCH; c++) {
        if (!G->cfb[c])
            continue;
        for (int i = c * VCH; i < (c + 1) * VCH; i++) {
            if (G->fb[i]) {
                lane *L = &G->L[i];
                slip_pre pre = {G->px1[i], G->pv1[i], G->pa1[i], G->pncl[i]};
                vgroup_to_lane(G, i);
                step_event(L, t1, ag0[i], ag1[i], L->stuck ? NULL : &pre);
                vgroup_from_lane(G, i);
            }
        }
    }
}

#undef VEC_FN
