/* kernel_vec.inc - the event method with ISW_LANES analyses in SIMD lanes, included by kernel.c
 * once per instruction set with VEC_NAME (the function's name) and VEC_TARGET (a GCC target
 * attribute string, or "default").
 *
 * Every lane takes the common path in lock step: a stuck lane that stays stuck, or a slipping
 * lane whose RK4 step has no zero of v (Bernstein test), no possible interior peak of |a_s|
 * above its running peak, and a valid jerk from the previous step. Those steps are computed
 * here with the same pure functions (force_eval, acc_eval, rk4_eval, jerk_eval) as the scalar
 * step_event, written as selects, so the bits agree. Any other lane (breakaway, slip-to-stick,
 * reversal, a possible new interior peak) is handed to the scalar step_event for that one step:
 * events are rare per lane, so the lanes stay in SIMD most of the time. */

#ifdef VEC_TARGET_ATTR
#define VEC_FN VEC_TARGET_ATTR static void
#else
#define VEC_FN static void
#endif

VEC_FN VEC_NAME(vgroup *G, double t1, double h, const double *ag0, const double *ag1)
{
    int any_slip = 0;
    for (int i = 0; i < VW; i++)
        any_slip |= G->live[i] & !G->stuck[i];
    if (any_slip) {
#pragma omp simd
        for (int i = 0; i < VW; i++) {
            double x0 = G->x[i], v0 = G->v[i], a0 = G->acc[i], si = G->s[i];
            int ncl = 0;
            double x1, v1;
            rk4_eval(G->k[i], G->h1[i], G->h0[i], G->mg[i], G->mu0[i], G->r[i], G->vd[i],
                     G->law[i], G->c[i], G->inv_m[i], x0, v0, a0, ag0[i], ag1[i], h, si, &x1, &v1,
                     &ncl);
            double a1 = acc_eval(G->k[i], G->h1[i], G->h0[i], G->mg[i], G->mu0[i], G->r[i],
                                 G->vd[i], G->law[i], G->c[i], G->inv_m[i], ag1[i], x1, v1, si,
                                 &ncl);
            double hv0 = h * a0, hv1 = h * a1;
            int maybe = (si * v1 <= 0.0) | (si * (v0 + hv0 * ONE_THIRD) <= 0.0) |
                        (si * (v1 - hv1 * ONE_THIRD) <= 0.0);
            double as0 = a0 + ag0[i], as1 = a1 + ag1[i];
            double aas1 = fabs(as1);
            double pa1 = aas1 > G->pa[i] ? aas1 : G->pa[i];
            double jr1 = jerk_eval(G->k[i], G->h1[i], G->h0[i], G->mg[i], G->mu0[i], G->r[i],
                                   G->vd[i], G->law[i], G->c[i], G->inv_m[i], x1, v1, a1, si);
            double j0 = G->jerk[i] * h, j1 = jr1 * h;
            double b1 = fabs(as0 + j0 * ONE_THIRD), b2 = fabs(as1 - j1 * ONE_THIRD);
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
            G->pre[i].x1 = x1;
            G->pre[i].v1 = v1;
            G->pre[i].a1 = a1;
            G->pre[i].ncl = ncl;
            G->nsteps[i] += ok;
            G->fb[i] = slipping & !ok;
        }
    } else {
        for (int i = 0; i < VW; i++)
            G->fb[i] = 0;
    }
#pragma omp simd
    for (int i = 0; i < VW; i++) {
        double u0 = G->m[i] * ag0[i] + G->fsh_st[i], u1 = G->m[i] * ag1[i] + G->fsh_st[i];
        int held = G->live[i] & G->stuck[i];
        int stay = held & (fabs(u1) <= G->ff_st[i]) & (fabs(u0) <= G->ff_st[i]);
        double aag1 = fabs(ag1[i]);
        G->pa[i] = stay & (aag1 > G->pa[i]) ? aag1 : G->pa[i];
        G->t[i] = stay ? t1 : G->t[i];
        G->nsteps[i] += stay;
        G->fb[i] |= held & !stay;
    }
    for (int i = 0; i < VW; i++) {
        if (G->fb[i]) {
            lane *L = &G->L[i];
            vgroup_to_lane(G, i);
            step_event(L, t1, ag0[i], ag1[i], L->stuck ? NULL : &G->pre[i]);
            vgroup_from_lane(G, i);
        }
    }
}

#undef VEC_FN
