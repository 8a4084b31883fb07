/* kernel_batch.inc - the batched fallback (kernel_vec.inc, "Why a batch") in one precision,
 * included by kernel_vec.inc (per instruction set) in kernel_real.inc's manner: with R double,
 * RN(name) name, K(c) c, BATCH_F32 0 and BATCH_NAME VEC_BATCH, the event method's, on the
 * double state (step_event's bits); with R float, RN(name) name_f, K(c) (float)c, BATCH_F32 1
 * and BATCH_NAME VEC_BATCH32, ISW_METHOD_EVENT32's on constant-law groups, the same loops in
 * float. RBATCH is the batch's struct (vbatch, vbatch_f), RBF its member of vgroup (B, Bf).
 *
 * step_event for the nf <= BATCH_W lanes gi[0..nf) of the group, as SIMD loops over the batch. Each
 * loop computes one piece of step_event's loop body for every lane with the same expressions
 * as the scalar code, written as selects, and a lane's state changes only where the scalar
 * code would change it; so in double each lane gets step_event's bits. A lane that still has
 * time left after BATCH_SEGMENTS passes (several events in one step) is handed to the scalar
 * step_event_from (in double), which carries on from the same state.
 *
 * The float batch works on float copies of the lanes: a slipping lane's float state (the
 * common float step's), a stuck lane's double state rounded, the parameters' float copies,
 * a_g's float values (VEC_SCALE32's). Its time is relative to the step's start (tau = t - t0
 * in [0, T1], T1 the step's length in float): absolute times in float would lose the event's
 * instant (their resolution at t = 100 s is 8 us). Its root search stops at a bracket of
 * ROOT_TOL_f (kernel.c). Its results go back to both states: the float one for the common
 * float step, the double one (exact conversions) for the stuck lanes, the double code and the
 * results; running peaks are kept the larger of the double one and the batch's. */
/* (noinline: a separate function keeps the step's register allocation apart) */
__attribute__((noinline)) VEC_FN BATCH_NAME(vgroup *G, const int *gi, int nf, double t1,
                                            const double *ag0, const double *ag1, const float *agf0,
                                            const float *agf1)
{
    KERNEL_MEASURES("the batch's gather, commit and scatter (kernel_batch.inc)");
    RBATCH *B = &G->RBF;
    const int nb = (nf + VCH - 1) / VCH * VCH;
    /* Padding lanes up to whole chunks are inactive: every state change below is masked by
     * act (and seg, derived from it), so their values (an earlier step's lanes, or the zeros
     * the group started with) are only computed on, never used. */
    for (int j = nf; j < nb; j++) {
        B->act[j] = 0;
        B->stuck[j] = 0;
    }
    /* The gather, lane by lane: the float one from the group's arrays (GG) and the lane
     * structs, the double one likewise. GCC does not vectorize the float loop (its float and
     * double indexed loads in one loop; the conditional loads of the state), and a form split
     * so that it does was no faster: the gather waits on the cache lines a lane's fields sit on,
     * one per array, not on its instructions. */
#define GG(field) (&G->field[0])
#if BATCH_F32
    const double tnow = G->tnow;
    const R T1 = (float)(t1 - tnow); /* (the common float step's h) */
#pragma omp simd
    for (int j = 0; j < nf; j++) {
        int i = gi[j], sl = !GG(stuck)[i];
        const lane *L = &G->L[i];
        float pa = GG(pa_f)[i], pad = (float)GG(pa)[i], pd = GG(pd_f)[i], pdd = (float)GG(pd)[i];
        /* (the parameters' float copies, k_f... as vgroup_set made them, from the lane
         * struct, where they share three cache lines, not from twelve arrays) */
        B->k[j] = (float)L->k;
        B->c[j] = (float)L->c;
        B->h1[j] = (float)L->h1;
        B->h1sq[j] = (float)L->h1sq;
        B->kh0[j] = (float)L->kh0;
        B->kh0h1[j] = (float)L->kh0h1;
        B->kh0h1sq[j] = (float)L->kh0h1sq;
        B->mg[j] = (float)L->mg;
        B->f0[j] = (float)L->f0;
        B->f1[j] = (float)L->f1;
        B->inv_m[j] = (float)L->inv_m;
        B->m[j] = (float)L->m;
        B->t0[j] = 0.0f;
        B->ag0[j] = agf0[i];
        B->ag1[j] = agf1[i];
        B->t[j] = 0.0f;
        /* a slipping lane's state is the float one, a stuck lane's the double one; the
         * running peaks the larger of both (the float one is never below the double one
         * rounded while the lane slips, and is an older value while it is stuck) */
        B->x[j] = sl ? GG(x_f)[i] : (float)GG(x)[i];
        B->v[j] = sl ? GG(v_f)[i] : (float)GG(v)[i];
        B->acc[j] = sl ? GG(acc_f)[i] : (float)GG(acc)[i];
        B->jerk[j] = sl ? GG(jerk_f)[i] : (float)GG(jerk)[i];
        B->s[j] = (float)GG(s)[i];
        B->fsh_st[j] = (float)GG(fsh_st)[i];
        B->ff_st[j] = (float)GG(ff_st)[i];
        B->pa[j] = pa > pad ? pa : pad;
        B->pd[j] = pd > pdd ? pd : pdd;
        B->stuck[j] = GG(stuck)[i];
        B->jok[j] = GG(jok)[i];
        B->act[j] = 1;
        B->haspre[j] = sl & GG(jok)[i];
        B->px1[j] = GG(px1_f)[i];
        B->pv1[j] = GG(pv1_f)[i];
        B->pa1[j] = GG(pa1_f)[i];
        B->pj1[j] = GG(pjr1_f)[i];
        B->pncl[j] = 0; /* (the constant law has no clamps) */
        B->nev[j] = 0;
        B->cap[j] = 0;
        B->dev[j] = 0;
        B->dntp[j] = 0;
        B->ncl[j] = 0;
    }
    for (int j = 0; j < nf; j++) {
        const lane *L = &G->L[gi[j]];
        B->tp0[j] = L->tp[0];
        B->tp1[j] = L->tp[1];
        B->tp2[j] = L->tp[2];
        B->intail[j] = L->in_tail;
    }
#else
    (void)agf0;
    (void)agf1;
    const R T1 = t1;
    for (int j = 0; j < nf; j++) {
        int i = gi[j];
        const lane *L = &G->L[i];
        /* (the parameters from the lane struct, as in the float gather) */
        B->k[j] = L->k;
        B->c[j] = L->c;
        B->h1[j] = L->h1;
        B->h1sq[j] = L->h1sq;
        B->kh0[j] = L->kh0;
        B->kh0h1[j] = L->kh0h1;
        B->kh0h1sq[j] = L->kh0h1sq;
        B->mg[j] = L->mg;
        B->f0[j] = L->f0;
        B->f1[j] = L->f1;
        B->inv_m[j] = L->inv_m;
        B->m[j] = L->m;
        B->law[j] = L->law;
        B->t0[j] = G->tnow;
        B->ag0[j] = ag0[i];
        B->ag1[j] = ag1[i];
        B->t[j] = G->tnow;
        B->x[j] = G->x[i];
        B->v[j] = G->v[i];
        B->acc[j] = G->acc[i];
        B->s[j] = G->s[i];
        B->fsh_st[j] = G->fsh_st[i];
        B->ff_st[j] = G->ff_st[i];
        B->pa[j] = G->pa[i];
        B->pd[j] = G->pd[i];
        B->jerk[j] = G->jerk[i];
        B->tp0[j] = L->tp[0];
        B->tp1[j] = L->tp[1];
        B->tp2[j] = L->tp[2];
        B->stuck[j] = G->stuck[i];
        B->jok[j] = G->jok[i];
        B->intail[j] = L->in_tail;
        B->act[j] = 1;
        B->haspre[j] = (!G->stuck[i]) & G->jok[i];
        B->px1[j] = G->px1[i];
        B->pv1[j] = G->pv1[i];
        B->pa1[j] = G->pa1[i];
        B->pj1[j] = G->pjr1[i];
        B->pncl[j] = G->pncl[i];
        B->nev[j] = 0;
        B->cap[j] = 0;
        B->dev[j] = 0;
        B->dntp[j] = 0;
        B->ncl[j] = 0;
    }
#endif
    KPROF_MARK(BGATHER, nf);
    /* A lane's parameters as the pure functions take them (GROUP_P's); the float batch runs
     * on constant-law groups only, so that its law is a constant and its selects fold away. */
#if BATCH_F32
#define BLAW(j) ISW_LAW_CONST
#else
#define BLAW(j) B->law[j]
#endif
#define BATCH_P(j)                                                                                 \
    B->k[j], B->h1[j], B->h1sq[j], B->kh0[j], B->kh0h1[j], B->kh0h1sq[j], B->mg[j], B->f0[j],      \
        B->f1[j], BLAW(j), B->c[j], B->inv_m[j]
    for (int pass = 0; pass < BATCH_SEGMENTS; pass++) {
        int any = 0, anys = 0;
        for (int j = 0; j < nb; j++) {
            any |= B->act[j];
            anys |= B->act[j] & B->stuck[j];
        }
        if (!any) break;
            /* A stuck lane: stays stuck to t1, or breaks away at the exact instant. */
#pragma omp simd
        for (int j = 0; j < (anys ? nb : 0); j++) {
            int a = B->act[j] & B->stuck[j];
            R ta = B->t[j], t0 = B->t0[j], g0 = B->ag0[j], g1 = B->ag1[j], span = T1 - t0;
            R fsh = B->fsh_st[j], ff = B->ff_st[j];
            int stay = RN(stays_stuck)(B->m[j], fsh, ff, RN(ag_at)(g0, g1, t0, span, ta), g1);
            RN(brk4) b = RN(break_away)(B->m[j], fsh, ff, B->inv_m[j], t0, span, g0, g1, ta, T1);
            R tb = b.tb, agb = b.agb, sn = b.sn, accb = b.accb;
            int st = a & stay, br = a & !stay;
            int nev1 = B->nev[j] + 1, capd = nev1 > MAX_EVENTS_PER_STEP;
            R pa = B->pa[j], ag1a = RFABS(g1), agba = RFABS(agb + accb);
            R pst = ag1a > pa ? ag1a : pa, pbr = agba > pa ? agba : pa;
            R tn = st ? T1 : (br ? tb : ta);
            B->pa[j] = st ? pst : (br ? pbr : pa);
            B->t[j] = tn;
            B->act[j] = B->act[j] & !st & (tn < T1);
            B->stuck[j] = br ? 0 : B->stuck[j];
            B->jok[j] = br ? 0 : B->jok[j];
            B->v[j] = br ? K(0.0) : B->v[j];
            B->s[j] = br ? sn : B->s[j];
            B->acc[j] = br ? accb : B->acc[j];
            B->dev[j] += br;
            B->nev[j] = br ? (capd ? -1000000 : nev1) : B->nev[j];
            B->cap[j] |= br & capd;
        }
        /* A slipping lane: the jerk at its start (step_event's j0), and the Hermite step to t1
         * (the SIMD path's when it is the interval's). The jerk is the last step's (jok) or
         * jerk_at's; at v = 0 (after every event) jerk_at's value is its v = 0 form, and its
         * square root and divisions, which would lengthen the next Hermite step's chain, are
         * computed only when a lane without a jerk has v != 0 (anyjv, the loop after). */
        int anyslip = 0, anyrk = 0, anyjv = 0;
#pragma omp simd reduction(| : anyslip, anyrk, anyjv)
        for (int j = 0; j < nb; j++) {
            int a = B->act[j] & !B->stuck[j];
            R ta = B->t[j], t0 = B->t0[j], g0 = B->ag0[j], g1 = B->ag1[j], span = T1 - t0;
            int usepre = B->haspre[j] & (ta == t0);
            B->seg[j] = a;
            B->ta[j] = ta;
            B->aga[j] = RN(ag_at)(g0, g1, t0, span, ta);
            B->h[j] = T1 - ta;
            R v0 = B->v[j], a0 = B->acc[j], jr0z = -(B->c[j] * a0) * B->inv_m[j];
            B->jr0[j] = B->jok[j] ? B->jerk[j] : jr0z;
            B->x1[j] = B->px1[j];
            B->v1[j] = B->pv1[j];
            B->a1[j] = B->pa1[j];
            B->j1[j] = B->pj1[j];
            B->ncl[j] += a & usepre ? B->pncl[j] : 0;
            B->rk[j] = a & !usepre; /* needs its own Hermite step */
            anyslip |= a;
            anyrk |= a & !usepre;
            anyjv |= a & !B->jok[j] & (v0 != K(0.0));
        }
        if (anyjv) {
#ifdef BATCH_JERK_HOOK
            BATCH_JERK_HOOK(BATCH_F32); /* tests only */
#endif
#pragma omp simd
            for (int j = 0; j < nb; j++) {
                R jr0s = RN(jerk_at)(BATCH_P(j), B->x[j], B->v[j], B->acc[j], B->s[j]);
                B->jr0[j] = B->jok[j] ? B->jerk[j] : jr0s;
            }
        }
        if (!anyslip) continue;
        if (anyrk) {
#pragma omp simd
            for (int j = 0; j < nb; j++) {
                int ncl = 0;
                R x1, v1, a1, j1;
                RN(herm_eval)
                (BATCH_P(j), B->x[j], B->v[j], B->acc[j], B->jr0[j], B->aga[j], B->ag1[j], B->h[j],
                 B->s[j], &x1, &v1, &a1, &j1, &ncl);
                int rk = B->rk[j];
                B->x1[j] = rk ? x1 : B->x1[j];
                B->v1[j] = rk ? v1 : B->v1[j];
                B->a1[j] = rk ? a1 : B->a1[j];
                B->j1[j] = rk ? j1 : B->j1[j];
                B->ncl[j] += rk ? ncl : 0;
            }
        }
        /* Does s*v reach 0 inside the step? step_event's tests, and the cubic whose first
         * zero is searched (mode 1), or none (0), or the tiny root at a threshold start (2). */
        int anyroot = 0, anyzero = 0;
#pragma omp simd reduction(| : anyroot, anyzero)
        for (int j = 0; j < nb; j++) {
            R s = B->s[j], h = B->h[j], v0 = B->v[j], a0 = B->acc[j];
            R v1 = B->v1[j], a1 = B->a1[j];
            R hv0 = h * a0, hv1 = h * a1, h3 = h * K(ONE_THIRD);
            int maybe =
                RN(against)(s, v1) | RN(against)(s, v0 + a0 * h3) | RN(against)(s, v1 - a1 * h3);
            int dor = B->seg[j] & maybe & (B->nev[j] >= 0);
            RN(cub4) hv = RN(hermite4)(v0, hv0, v1, hv1);
            R c0 = hv.c0, c1 = hv.c1, c2 = hv.c2, c3 = hv.c3;
            R q0 = s * c1 <= K(0.0) ? K(0.0) : c1, q1 = c2, q2 = c3;
            int rnone = (s * q1 > K(0.0)) & (s * (q1 + q2) > K(0.0));
            int rtiny = !rnone & (s * q1 <= K(0.0)) & (s * (q1 + q2) <= K(0.0));
            int qnone = (s * (q0 + K(0.5) * q1) > K(0.0)) & (s * (q0 + q1 + q2) > K(0.0));
            int z = v0 == K(0.0), qz = q0 == K(0.0);
            int mr = rnone ? 0 : (rtiny ? 2 : 1), mq = qnone ? 0 : 1;
            int mz = qz ? mr : mq;
            int mode = dor ? (z ? mz : 1) : 0;
            B->mode[j] = mode;
            B->nr[j] = 0;
            B->uc[j] = mode == 2 ? K(1e-9) : -K(1.0);
            B->P0[j] = z ? (qz ? q1 : q0) : c0;
            B->P1[j] = z ? (qz ? q2 : q1) : c1;
            B->P2[j] = z ? (qz ? K(0.0) : q2) : c2;
            B->P3[j] = z ? K(0.0) : c3;
            anyroot |= mode == 1;
            anyzero |= mode != 0;
        }
        /* first_root for mode 1: the ends of its monotone pieces and s*q there. A monotone
         * cubic has none (mono), and its b2 is not used below (either sel1, or no root): so in
         * double crit_points, a square root and divisions on the search's chain, runs only when
         * a lane's cubic is not monotone (anycrit; its ends in lo, hi, ncp for the loop after;
         * the test in a loop of its own, since in the loop above GCC 12 vectorizes it not),
         * else the ends are taken as {1, 1, 0}. In float the test and its loop cost as much as
         * the skip saves: crit_points in the loop after, as it was... */
#if !BATCH_F32
        int anycrit = 0;
#pragma omp simd reduction(| : anycrit)
        for (int j = 0; j < (anyroot ? nb : 0); j++) {
            R s = B->s[j], P1 = B->P1[j], P2 = B->P2[j], P3 = B->P3[j];
            int mono = (s * P1 < K(0.0)) & (s * (P1 + P2) < K(0.0)) &
                       (s * (P1 + K(2.0) * P2 + K(3.0) * P3) < K(0.0));
            anycrit |= (B->mode[j] == 1) & !mono;
        }
#ifdef BATCH_CRIT_HOOK
        if (anyroot) BATCH_CRIT_HOOK(anycrit); /* tests only */
#endif
        if (anyroot & anycrit) {
#pragma omp simd
            for (int j = 0; j < nb; j++) {
                RN(crit2) cp = RN(crit_points)(B->P1[j], B->P2[j], B->P3[j]);
                B->lo[j] = cp.u0;
                B->hi[j] = cp.u1;
                B->ncp[j] = cp.n;
            }
        }
#endif
#pragma omp simd
        for (int j = 0; j < (anyroot ? nb : 0); j++) {
            R s = B->s[j], P0 = B->P0[j], P1 = B->P1[j], P2 = B->P2[j], P3 = B->P3[j];
            int mono = (s * P1 < K(0.0)) & (s * (P1 + P2) < K(0.0)) &
                       (s * (P1 + K(2.0) * P2 + K(3.0) * P3) < K(0.0));
#if BATCH_F32
            RN(crit2) cp = RN(crit_points)(P1, P2, P3);
#else
            R cu0 = anycrit ? B->lo[j] : K(1.0), cu1 = anycrit ? B->hi[j] : K(1.0);
            RN(crit2) cp = {cu0, cu1, anycrit ? B->ncp[j] : K(0.0)};
#endif
            R ncp = mono ? K(0.0) : cp.n;
            R b1 = ncp == K(0.0) ? K(1.0) : cp.u0, b2 = ncp == K(1.0) ? K(1.0) : cp.u1;
            B->lo[j] = b1;
            B->hi[j] = b2;
            B->u[j] = s * RN(cubic4)(P0, P1, P2, P3, b1);
            B->xc[j] = s * RN(cubic4)(P0, P1, P2, P3, b2);
            B->hc[j] = s * RN(cubic4)(P0, P1, P2, P3, K(1.0));
            B->ncp[j] = ncp;
        }
        /* ...the first piece where it changes sign, and the secant's root there... */
#pragma omp simd
        for (int j = 0; j < (anyroot ? nb : 0); j++) {
            R s = B->s[j], P0 = B->P0[j], P1 = B->P1[j], P2 = B->P2[j], P3 = B->P3[j];
            R b1 = B->lo[j], b2 = B->hi[j], f1 = B->u[j], f2 = B->xc[j], f3 = B->hc[j];
            R ncp = B->ncp[j];
            int sel1 = !(f1 > K(0.0));
            int sel2 = !sel1 & (ncp >= K(1.0)) & !(f2 > K(0.0));
            int sel3 = !sel1 & !sel2 & (ncp == K(2.0)) & !(f3 > K(0.0));
            R lo = sel1 ? K(0.0) : (sel2 ? b1 : b2), hi = sel1 ? b1 : (sel2 ? b2 : K(1.0));
            R fhi = sel1 ? f1 : (sel2 ? f2 : f3);
            R flo = s * RN(cubic4)(P0, P1, P2, P3, lo);
            int found = sel1 | sel2 | sel3, direct = (fhi == K(0.0)) | !(flo > K(0.0));
            int mode = B->mode[j];
            B->lo[j] = lo;
            B->hi[j] = hi;
            B->u[j] = (lo * fhi - hi * flo) / (fhi - flo);
            B->nr[j] = (mode == 1) & found & !direct;
            B->uc[j] = mode == 1 ? (found ? hi : -K(1.0)) : (mode == 2 ? K(1e-9) : -K(1.0));
        }
        /* ...closed by safeguarded Newton, one masked iteration per pass. */
        KPROF_MARK(BATCH, 0);
        int nit = 0;
        for (int it = 0; anyroot && it < 60; it++, nit++) {
            int more = 0;
#pragma omp simd reduction(| : more)
            for (int j = 0; j < nb; j++) {
                R lo = B->lo[j], hi = B->hi[j], u = B->u[j], s = B->s[j];
                R P0 = B->P0[j], P1 = B->P1[j], P2 = B->P2[j], P3 = B->P3[j];
                int on = B->nr[j] & (hi - lo > RN(ROOT_TOL));
                R uu = (u > lo) & (u < hi) ? u : K(0.5) * (lo + hi);
                R f = s * RN(cubic4)(P0, P1, P2, P3, uu);
                int neg = f <= K(0.0);
                R nhi = neg ? uu : hi, nlo = neg ? lo : uu;
                R d = s * RN(dcubic4)(P1, P2, P3, uu);
                R un = d != K(0.0) ? uu - f / d : K(0.5) * (nlo + nhi);
                R probe = neg ? un - RN(ROOT_PROBE) : un + RN(ROOT_PROBE);
                R up = RFABS(un - uu) < RN(ROOT_NEAR) ? probe : un;
                R lo2 = on ? nlo : lo, hi2 = on ? nhi : hi;
                B->lo[j] = lo2;
                B->hi[j] = hi2;
                B->u[j] = on ? up : u;
                /* (the next iteration's on, so that the loop ends without an idle iteration) */
                more |= B->nr[j] & (hi2 - lo2 > RN(ROOT_TOL));
            }
            if (!more) break;
        }
        KPROF_MARK(NEWTON, nit);
        /* The state at the zero (cubic Hermite of x) and the forces there, and the arguments
         * of slip_step_peak: to the zero, or over the whole step. Without a zero to search in
         * any lane (mode 0: uc stays -1, so no lane has an event; most second passes, after a
         * reversal, are such) only the whole step's arguments, and the commit below has only
         * the step's end to commit (the same selects with ev 0). */
#pragma omp simd
        for (int j = 0; j < (anyzero ? 0 : nb); j++) {
            B->ev[j] = 0;
            B->sx1[j] = B->x1[j];
            B->sa1[j] = B->a1[j];
            B->sg1[j] = B->ag1[j];
            B->sh[j] = B->h[j];
        }
#pragma omp simd
        for (int j = 0; j < (anyzero ? nb : 0); j++) {
            int ncl = 0, a = B->seg[j];
            R uc = B->nr[j] ? B->hi[j] : B->uc[j];
            R h = B->h[j], x0 = B->x[j], v0 = B->v[j], x1 = B->x1[j], v1 = B->v1[j];
            R aga = B->aga[j], g1 = B->ag1[j], s = B->s[j];
            int ev = a & !(uc < K(0.0));
            R hc = uc * h, agc = aga + (g1 - aga) * uc;
            RN(cub4) cx = RN(hermite4)(x0, h * v0, x1, h * v1);
            R xc = RN(cubic4)(cx.c0, cx.c1, cx.c2, cx.c3, uc), ffc;
            R fshc =
                RN(force_eval)(B->k[j], B->h1[j], B->h1sq[j], B->kh0[j], B->kh0h1[j], B->kh0h1sq[j],
                               B->mg[j], B->f0[j], B->f1[j], BLAW(j), xc, &ffc, &ncl);
            R ac = -agc - (fshc + B->c[j] * K(0.0) + s * ffc) * B->inv_m[j];
            B->uc[j] = uc;
            B->ev[j] = ev;
            B->ncl[j] += ev ? ncl : 0;
            B->xc[j] = xc;
            B->fshc[j] = fshc;
            B->ffc[j] = ffc;
            B->agc[j] = agc;
            B->hc[j] = hc;
            B->sx1[j] = ev ? xc : x1;
            B->sa1[j] = ev ? ac : B->a1[j];
            B->sg1[j] = ev ? agc : g1;
            B->sh[j] = ev ? hc : h;
        }
        /* slip_step_peak: a_s at the end, the jerks, the Bernstein bound... */
        int anypk = 0, anykk = 0;
#pragma omp simd reduction(| : anypk, anykk)
        for (int j = 0; j < nb; j++) {
            int a = B->seg[j];
            R a0 = B->acc[j], A1 = B->sa1[j], H = B->sh[j];
            R as0 = a0 + B->aga[j], as1 = A1 + B->sg1[j];
            R pa = B->pa[j], aas1 = RFABS(as1);
            R pa1 = aas1 > pa ? aas1 : pa;
            /* at a zero of v, slip_jerk's v = 0 form */
            R jr1 = B->ev[j] ? -(B->c[j] * A1) * B->inv_m[j] : B->j1[j];
            R jr0 = B->jr0[j];
            R h3 = H * K(ONE_THIRD);
            R b1 = RFABS(as0 + jr0 * h3), b2 = RFABS(as1 - jr1 * h3);
            int kk = a & RN(kinked_law)(B->f1[j], BLAW(j)) & RN(crosses_zero)(B->x[j], B->sx1[j]);
            int pk = a & !kk & !((b1 <= pa1) & (b2 <= pa1));
            B->pa[j] = a ? pa1 : pa;
            B->jerk[j] = a ? jr1 : B->jerk[j];
            B->jok[j] = a ? 1 : B->jok[j];
            B->as0[j] = as0;
            B->as1[j] = as1;
            B->jr1[j] = jr1;
            B->pk[j] = pk;
            B->kk[j] = kk;
            anypk |= pk;
            anykk |= kk;
        }
        /* ...and the interior extrema of a_s's cubic Hermite where the bound cannot decide. */
#pragma omp simd
        for (int j = 0; j < (anypk ? nb : 0); j++) {
            R H = B->sh[j], as0 = B->as0[j], as1 = B->as1[j];
            RN(cub4) ca = RN(hermite4)(as0, B->jr0[j] * H, as1, B->jr1[j] * H);
            R m = RN(cubic_interior_absmax)(ca.c0, ca.c1, ca.c2, ca.c3);
            R am = RFABS(m), pa = B->pa[j];
            B->pa[j] = B->pk[j] & (am > pa) ? am : pa;
        }
        /* A segment that passes x = 0 on a law that bends a_s there: kink_peak (kernel.c). */
#pragma omp simd
        for (int j = 0; j < (anykk ? nb : 0); j++) {
            R ue = B->ev[j] ? B->uc[j] : K(1.0);
            R pk = RN(kink_peak)(BATCH_P(j), B->s[j], B->x[j], B->v[j], B->x1[j], B->v1[j],
                                 B->acc[j], B->a1[j], B->h[j], ue, B->aga[j], B->ag1[j], B->as0[j],
                                 B->jr0[j], B->as1[j], B->jr1[j], B->pa[j]);
            B->pa[j] = B->kk[j] ? pk : B->pa[j];
        }
        /* The commit: the step's end, or the zero and at_rest_event (stick or reverse). */
#pragma omp simd
        for (int j = 0; j < (anyzero ? 0 : nb); j++) {
            int a = B->seg[j];
            R x1 = B->x1[j], ax1 = RFABS(x1), pd = B->pd[j];
            B->x[j] = a ? x1 : B->x[j];
            B->v[j] = a ? B->v1[j] : B->v[j];
            B->acc[j] = a ? B->a1[j] : B->acc[j];
            B->t[j] = a ? T1 : B->t[j];
            B->pd[j] = a ? (ax1 > pd ? ax1 : pd) : pd;
            B->act[j] = B->act[j] & !a & (B->t[j] < T1);
        }
#pragma omp simd
        for (int j = 0; j < (anyzero ? nb : 0); j++) {
            int a = B->seg[j], ev = B->ev[j], ne = a & !ev;
            R x1 = B->x1[j], ax1 = RFABS(x1), pd = B->pd[j], pa = B->pa[j];
            R xc = B->xc[j], fsh = B->fshc[j], ff = B->ffc[j], ag = B->agc[j];
            R s = B->s[j], im = B->inv_m[j];
            R tc0 = B->ta[j] + B->hc[j], tc = tc0 >= T1 ? T1 : tc0;
            R asb = -(fsh + s * ff) * im, aasb = RFABS(asb), axc = RFABS(xc);
            R pae = aasb > pa ? aasb : pa;
            R pde = axc > pd ? axc : pd;
            R d = -(B->m[j] * ag + fsh);
            int stick = RFABS(d) <= ff;
            R sr = d > K(0.0) ? K(1.0) : -K(1.0);
            R accr = (d - sr * ff) * im;
            R aag = RFABS(ag), aasr = RFABS(accr + ag);
            R pas = aag > pae ? aag : pae, par = aasr > pae ? aasr : pae;
            int es = ev & stick, er = ev & !stick;
            int nev1 = B->nev[j] + 1, capd = nev1 > MAX_EVENTS_PER_STEP;
            int done = ne | (es & B->intail[j]);
            /* A lane that sticks before t1 and stays stuck to t1: the next pass's stuck test,
             * done here, so that it needs no further pass. */
            R g1 = B->ag1[j], agt = RN(ag_at)(B->ag0[j], g1, B->t0[j], T1 - B->t0[j], tc);
            int stay = es & !done & (tc < T1) & RN(stays_stuck)(B->m[j], fsh, ff, agt, g1);
            R ag1a = RFABS(g1), pst = ag1a > pas ? ag1a : pas;
            B->x[j] = ne ? x1 : (ev ? xc : B->x[j]);
            B->v[j] = ne ? B->v1[j] : (ev ? K(0.0) : B->v[j]);
            B->acc[j] = ne ? B->a1[j] : (es ? K(0.0) : (er ? accr : B->acc[j]));
            B->t[j] = ne | stay ? T1 : (ev ? tc : B->t[j]);
            B->pd[j] = ne ? (ax1 > pd ? ax1 : pd) : (ev ? pde : pd);
            B->pa[j] = stay ? pst : (es ? pas : (er ? par : pa));
            B->tp0[j] = ev ? B->tp1[j] : B->tp0[j];
            B->tp1[j] = ev ? B->tp2[j] : B->tp1[j];
            B->tp2[j] = ev ? xc : B->tp2[j];
            B->dntp[j] += ev;
            B->dev[j] += ev;
            B->jok[j] = ev ? 0 : B->jok[j];
            B->stuck[j] = es ? 1 : B->stuck[j];
            B->fsh_st[j] = es ? fsh : B->fsh_st[j];
            B->ff_st[j] = es ? ff : B->ff_st[j];
            B->s[j] = er ? sr : s;
            B->nev[j] = ev & !done ? (capd ? -1000000 : nev1) : B->nev[j];
            B->cap[j] |= ev & !done & capd;
            B->act[j] = B->act[j] & !(a & done) & (B->t[j] < T1);
        }
    }
#undef BLAW
#undef BATCH_P
    KPROF_MARK(BATCH, nf);
#if BATCH_F32
    /* The scatter: the group's arrays (no SIMD loop: indexed stores measured no faster),
     * then per lane its struct's fields and the hand-over. */
    for (int j = 0; j < nf; j++) {
        int i = gi[j];
        double pa = GG(pa)[i], pd = GG(pd)[i], pab = B->pa[j], pdb = B->pd[j];
        double pan = pab > pa ? pab : pa, pdn = pdb > pd ? pdb : pd;
        /* (a lane that reached the step's end is at t1 exactly) */
        GG(t)[i] = B->t[j] == T1 ? t1 : tnow + (double)B->t[j];
        GG(x)[i] = B->x[j];
        GG(v)[i] = B->v[j];
        GG(acc)[i] = B->acc[j];
        GG(s)[i] = B->s[j];
        GG(fsh_st)[i] = B->fsh_st[j];
        GG(ff_st)[i] = B->ff_st[j];
        GG(pa)[i] = pan;
        GG(pd)[i] = pdn;
        GG(jerk)[i] = B->jerk[j];
        GG(jok)[i] = B->jok[j];
        GG(stuck)[i] = B->stuck[j];
        GG(x_f)[i] = B->x[j];
        GG(v_f)[i] = B->v[j];
        GG(acc_f)[i] = B->acc[j];
        GG(jerk_f)[i] = B->jerk[j];
        GG(s_f)[i] = B->s[j];
        GG(pa_f)[i] = (float)pan;
        GG(pd_f)[i] = (float)pdn;
    }
    for (int j = 0; j < nf; j++) {
        int i = gi[j];
        lane *L = &G->L[i];
        L->tp[0] = B->tp0[j];
        L->tp[1] = B->tp1[j];
        L->tp[2] = B->tp2[j];
        L->ntp += B->dntp[j];
        L->events += (uint32_t)B->dev[j];
        L->steps++;
        if (B->cap[j]) L->flags |= ISW_FLAG_EVENTCAP;
        if (B->act[j]) {
#ifdef BATCH_HANDOVER_HOOK
            BATCH_HANDOVER_HOOK(); /* tests only */
#endif
            /* (at t0 exactly when it has not moved: pre, the float step's, is then used) */
            slip_pre pre = {B->px1[j], B->pv1[j], B->pa1[j], B->pj1[j], 0};
            vgroup_to_lane(G, i);
            step_event_from(L, tnow, t1, ag0[i], ag1[i], B->haspre[j] ? &pre : NULL, B->nev[j]);
            vgroup_from_lane(G, i);
            lanes_to_float(G, i, 1);
        }
    }
#else
    for (int j = 0; j < nf; j++) {
        int i = gi[j];
        lane *L = &G->L[i];
        G->t[i] = B->t[j];
        G->x[i] = B->x[j];
        G->v[i] = B->v[j];
        G->acc[i] = B->acc[j];
        G->s[i] = B->s[j];
        G->fsh_st[i] = B->fsh_st[j];
        G->ff_st[i] = B->ff_st[j];
        G->pa[i] = B->pa[j];
        G->pd[i] = B->pd[j];
        G->jerk[i] = B->jerk[j];
        G->jok[i] = B->jok[j];
        G->stuck[i] = B->stuck[j];
        L->tp[0] = B->tp0[j];
        L->tp[1] = B->tp1[j];
        L->tp[2] = B->tp2[j];
        L->ntp += B->dntp[j];
        L->events += (uint32_t)B->dev[j];
        L->steps++;
        count_clamps(L, B->ncl[j]);
        if (B->cap[j]) L->flags |= ISW_FLAG_EVENTCAP;
        if (B->act[j]) {
#ifdef BATCH_HANDOVER_HOOK
            BATCH_HANDOVER_HOOK(); /* tests only */
#endif
            slip_pre pre = {B->px1[j], B->pv1[j], B->pa1[j], B->pj1[j], B->pncl[j]};
            vgroup_to_lane(G, i);
            step_event_from(L, B->t0[j], t1, B->ag0[j], B->ag1[j], B->haspre[j] ? &pre : NULL,
                            B->nev[j]);
            vgroup_from_lane(G, i);
        }
    }
#endif
}
#undef GG
