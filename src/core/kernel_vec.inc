/* kernel_vec.inc - the event method with ISW_LANES analyses in SIMD lanes, included by kernel.c
 * once per instruction set with VEC_NAME (the step's name), VEC_SCALE (a_g's scaling),
 * VEC_BATCH (the batched fallback's, undefined for none) and VEC_TARGET_ATTR (a GCC target
 * attribute, or undefined for the baseline ISA).
 *
 * Every lane takes the common path in lock step: a stuck lane that stays stuck, or a slipping
 * lane whose Hermite step has no zero of v (Bernstein test), no possible interior peak of
 * |a_s| above its running peak, and a valid jerk from the previous step; and a stuck lane that
 * breaks away inside the step and then slips to its end without another event (break_lanes,
 * kernel.c: the batch's breakaway and slip segment for a chunk of lanes). Those steps are
 * computed here with the same pure functions (herm_eval, force_eval, acc_eval, jerk_eval,
 * break_away) and the same expressions as the scalar step_event, written as selects, so the
 * bits agree. Any other lane (slip-to-stick, reversal, a possible new interior peak, a
 * breakaway followed by another event) falls back to
 * step_event's logic for that step: in VEC_BATCH, which gathers the step's fallback lanes of
 * the group and runs step_event's loop body as SIMD loops over them (again the same
 * expressions, as selects; a lane needing more passes than the batch makes goes on in the
 * scalar step_event_from), or, for a single lane, in step_event itself. A lane whose otherwise
 * common step passes x = 0 on a law that bends a_s there is finished per lane by kink_commit
 * (kernel.c), which searches its peak with kink_peak as step_event does.
 *
 * Why loops over chunks. One step is a chain of a force evaluation, a square root and a
 * division deep, and a lane's next step needs this one's end: done lane-vector by lane-vector
 * the processor would mostly wait on that chain. So each piece of the step is one loop over
 * all the group's active chunks of VCH lanes (16, so that GCC uses full AVX-512 vectors for the
 * int and double arrays alike): the chunks are independent, and the processor overlaps their
 * chains. Chunks where no lane slips are skipped; lanes hold neighbouring intensity levels, so
 * stuck and slipping lanes mostly fall in different chunks.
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
 * same work is shared by a vector of lanes. With 256-lane groups a step has about six fallback
 * lanes, enough to fill the batch's vectors. */

#ifdef VEC_TARGET_ATTR
#define VEC_FN VEC_TARGET_ATTR static void
#else
#define VEC_FN static void
#endif

#ifdef VEC_BATCH
/* The batched fallback: step_event for the nf lanes B->gi[0..nf) of the group, as SIMD loops
 * over the batch. Each loop computes one piece of step_event's loop body for every lane with
 * the same expressions as the scalar code, written as selects, and a lane's state changes only
 * where the scalar code would change it; so each lane gets step_event's bits. A lane that still
 * has time left after BATCH_SEGMENTS passes (several events in one step) is handed to the
 * scalar step_event_from, which carries on from the same state. */
/* (noinline: a separate function keeps the step's register allocation apart) */
__attribute__((noinline)) VEC_FN VEC_BATCH(vgroup *G, int nf, double t1, const double *ag0,
                                           const double *ag1, int f32)
{
    KERNEL_MEASURES("the batch's gather, commit and scatter (kernel_vec.inc)");
    vbatch *B = &G->B;
    const int nb = (nf + VCH - 1) / VCH * VCH;
    /* Padding lanes up to whole chunks are inactive: every state change below is masked by
     * act (and seg, derived from it), so their values (an earlier step's lanes, or the zeros
     * the group started with) are only computed on, never used. */
    for (int j = nf; j < nb; j++) {
        B->act[j] = 0;
        B->stuck[j] = 0;
    }
    for (int j = 0; j < nf; j++) {
        int i = B->gi[j];
        const lane *L = &G->L[i];
        if (f32) lanes_to_double(G, i, 1); /* (a slipping lane's state is the float one) */
        B->k[j] = G->k[i];
        B->c[j] = G->c[i];
        B->h1[j] = G->h1[i];
        B->h1sq[j] = G->h1sq[i];
        B->kh0[j] = G->kh0[i];
        B->kh0h1[j] = G->kh0h1[i];
        B->kh0h1sq[j] = G->kh0h1sq[i];
        B->mg[j] = G->mg[i];
        B->f0[j] = G->f0[i];
        B->f1[j] = G->f1[i];
        B->inv_m[j] = G->inv_m[i];
        B->m[j] = G->m[i];
        B->law[j] = G->law[i];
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
            double ta = B->t[j], t0 = B->t0[j], g0 = B->ag0[j], g1 = B->ag1[j], span = t1 - t0;
            double fsh = B->fsh_st[j], ff = B->ff_st[j];
            int stay = stays_stuck(B->m[j], fsh, ff, ag_at(g0, g1, t0, span, ta), g1);
            brk4 b = break_away(B->m[j], fsh, ff, B->inv_m[j], t0, span, g0, g1, ta, t1);
            double tb = b.tb, agb = b.agb, sn = b.sn, accb = b.accb;
            int st = a & stay, br = a & !stay;
            int nev1 = B->nev[j] + 1, capd = nev1 > MAX_EVENTS_PER_STEP;
            double pa = B->pa[j], ag1a = fabs(g1), agba = fabs(agb + accb);
            double pst = ag1a > pa ? ag1a : pa, pbr = agba > pa ? agba : pa;
            double tn = st ? t1 : (br ? tb : ta);
            B->pa[j] = st ? pst : (br ? pbr : pa);
            B->t[j] = tn;
            B->act[j] = B->act[j] & !st & (tn < t1);
            B->stuck[j] = br ? 0 : B->stuck[j];
            B->jok[j] = br ? 0 : B->jok[j];
            B->v[j] = br ? 0.0 : B->v[j];
            B->s[j] = br ? sn : B->s[j];
            B->acc[j] = br ? accb : B->acc[j];
            B->dev[j] += br;
            B->nev[j] = br ? (capd ? -1000000 : nev1) : B->nev[j];
            B->cap[j] |= br & capd;
        }
        /* A slipping lane: the jerk at its start (step_event's j0), and the Hermite step to t1
         * (the SIMD path's when it is the interval's). */
        int anyslip = 0, anyrk = 0;
#pragma omp simd reduction(| : anyslip, anyrk)
        for (int j = 0; j < nb; j++) {
            int a = B->act[j] & !B->stuck[j];
            double ta = B->t[j], t0 = B->t0[j], g0 = B->ag0[j], g1 = B->ag1[j], span = t1 - t0;
            int usepre = B->haspre[j] & (ta == t0);
            B->seg[j] = a;
            B->ta[j] = ta;
            B->aga[j] = ag_at(g0, g1, t0, span, ta);
            B->h[j] = t1 - ta;
            double x0 = B->x[j], v0 = B->v[j], a0 = B->acc[j], s = B->s[j];
            double jr0s = jerk_at(GROUP_P(B, j), x0, v0, a0, s);
            B->jr0[j] = B->jok[j] ? B->jerk[j] : jr0s;
            B->x1[j] = B->px1[j];
            B->v1[j] = B->pv1[j];
            B->a1[j] = B->pa1[j];
            B->j1[j] = B->pj1[j];
            B->ncl[j] += a & usepre ? B->pncl[j] : 0;
            B->rk[j] = a & !usepre; /* needs its own Hermite step */
            anyslip |= a;
            anyrk |= a & !usepre;
        }
        if (!anyslip) continue;
        if (anyrk) {
#pragma omp simd
            for (int j = 0; j < nb; j++) {
                int ncl = 0;
                double x1, v1, a1, j1;
                herm_eval(GROUP_P(B, j), B->x[j], B->v[j], B->acc[j], B->jr0[j], B->aga[j],
                          B->ag1[j], B->h[j], B->s[j], &x1, &v1, &a1, &j1, &ncl);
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
        int anyroot = 0;
#pragma omp simd reduction(| : anyroot)
        for (int j = 0; j < nb; j++) {
            double s = B->s[j], h = B->h[j], v0 = B->v[j], a0 = B->acc[j];
            double v1 = B->v1[j], a1 = B->a1[j];
            double hv0 = h * a0, hv1 = h * a1, h3 = h * ONE_THIRD;
            int maybe = against(s, v1) | against(s, v0 + a0 * h3) | against(s, v1 - a1 * h3);
            int dor = B->seg[j] & maybe & (B->nev[j] >= 0);
            cub4 hv = hermite4(v0, hv0, v1, hv1);
            double c0 = hv.c0, c1 = hv.c1, c2 = hv.c2, c3 = hv.c3;
            double q0 = s * c1 <= 0.0 ? 0.0 : c1, q1 = c2, q2 = c3;
            int rnone = (s * q1 > 0.0) & (s * (q1 + q2) > 0.0);
            int rtiny = !rnone & (s * q1 <= 0.0) & (s * (q1 + q2) <= 0.0);
            int qnone = (s * (q0 + 0.5 * q1) > 0.0) & (s * (q0 + q1 + q2) > 0.0);
            int z = v0 == 0.0, qz = q0 == 0.0;
            int mr = rnone ? 0 : (rtiny ? 2 : 1), mq = qnone ? 0 : 1;
            int mz = qz ? mr : mq;
            int mode = dor ? (z ? mz : 1) : 0;
            B->mode[j] = mode;
            B->nr[j] = 0;
            B->uc[j] = mode == 2 ? 1e-9 : -1.0;
            B->P0[j] = z ? (qz ? q1 : q0) : c0;
            B->P1[j] = z ? (qz ? q2 : q1) : c1;
            B->P2[j] = z ? (qz ? 0.0 : q2) : c2;
            B->P3[j] = z ? 0.0 : c3;
            anyroot |= mode == 1;
        }
        /* first_root for mode 1: the ends of its monotone pieces and s*q there... */
#pragma omp simd
        for (int j = 0; j < (anyroot ? nb : 0); j++) {
            double s = B->s[j], P0 = B->P0[j], P1 = B->P1[j], P2 = B->P2[j], P3 = B->P3[j];
            int mono =
                (s * P1 < 0.0) & (s * (P1 + P2) < 0.0) & (s * (P1 + 2.0 * P2 + 3.0 * P3) < 0.0);
            crit2 cp = crit_points(P1, P2, P3);
            double ncp = mono ? 0.0 : cp.n;
            double b1 = ncp == 0.0 ? 1.0 : cp.u0, b2 = ncp == 1.0 ? 1.0 : cp.u1;
            B->lo[j] = b1;
            B->hi[j] = b2;
            B->u[j] = s * cubic4(P0, P1, P2, P3, b1);
            B->xc[j] = s * cubic4(P0, P1, P2, P3, b2);
            B->hc[j] = s * cubic4(P0, P1, P2, P3, 1.0);
            B->ncp[j] = ncp;
        }
        /* ...the first piece where it changes sign, and the secant's root there... */
#pragma omp simd
        for (int j = 0; j < (anyroot ? nb : 0); j++) {
            double s = B->s[j], P0 = B->P0[j], P1 = B->P1[j], P2 = B->P2[j], P3 = B->P3[j];
            double b1 = B->lo[j], b2 = B->hi[j], f1 = B->u[j], f2 = B->xc[j], f3 = B->hc[j];
            double ncp = B->ncp[j];
            int sel1 = !(f1 > 0.0);
            int sel2 = !sel1 & (ncp >= 1.0) & !(f2 > 0.0);
            int sel3 = !sel1 & !sel2 & (ncp == 2.0) & !(f3 > 0.0);
            double lo = sel1 ? 0.0 : (sel2 ? b1 : b2), hi = sel1 ? b1 : (sel2 ? b2 : 1.0);
            double fhi = sel1 ? f1 : (sel2 ? f2 : f3);
            double flo = s * cubic4(P0, P1, P2, P3, lo);
            int found = sel1 | sel2 | sel3, direct = (fhi == 0.0) | !(flo > 0.0);
            int mode = B->mode[j];
            B->lo[j] = lo;
            B->hi[j] = hi;
            B->u[j] = (lo * fhi - hi * flo) / (fhi - flo);
            B->nr[j] = (mode == 1) & found & !direct;
            B->uc[j] = mode == 1 ? (found ? hi : -1.0) : (mode == 2 ? 1e-9 : -1.0);
        }
        /* ...closed by safeguarded Newton, one masked iteration per pass. */
        KPROF_MARK(BATCH, 0);
        int nit = 0;
        for (int it = 0; anyroot && it < 60; it++, nit++) {
            int more = 0;
#pragma omp simd reduction(| : more)
            for (int j = 0; j < nb; j++) {
                double lo = B->lo[j], hi = B->hi[j], u = B->u[j], s = B->s[j];
                double P0 = B->P0[j], P1 = B->P1[j], P2 = B->P2[j], P3 = B->P3[j];
                int on = B->nr[j] & (hi - lo > ROOT_TOL);
                double uu = (u > lo) & (u < hi) ? u : 0.5 * (lo + hi);
                double f = s * cubic4(P0, P1, P2, P3, uu);
                int neg = f <= 0.0;
                double nhi = neg ? uu : hi, nlo = neg ? lo : uu;
                double d = s * dcubic4(P1, P2, P3, uu);
                double un = d != 0.0 ? uu - f / d : 0.5 * (nlo + nhi);
                double probe = neg ? un - ROOT_PROBE : un + ROOT_PROBE;
                double up = fabs(un - uu) < ROOT_NEAR ? probe : un;
                B->lo[j] = on ? nlo : lo;
                B->hi[j] = on ? nhi : hi;
                B->u[j] = on ? up : u;
                more |= on;
            }
            if (!more) break;
        }
        KPROF_MARK(NEWTON, nit);
        /* The state at the zero (cubic Hermite of x) and the forces there, and the arguments
         * of slip_step_peak: to the zero, or over the whole step. */
#pragma omp simd
        for (int j = 0; j < nb; j++) {
            int ncl = 0, a = B->seg[j];
            double uc = B->nr[j] ? B->hi[j] : B->uc[j];
            double h = B->h[j], x0 = B->x[j], v0 = B->v[j], x1 = B->x1[j], v1 = B->v1[j];
            double aga = B->aga[j], g1 = B->ag1[j], s = B->s[j];
            int ev = a & !(uc < 0.0);
            double hc = uc * h, agc = aga + (g1 - aga) * uc;
            cub4 cx = hermite4(x0, h * v0, x1, h * v1);
            double xc = cubic4(cx.c0, cx.c1, cx.c2, cx.c3, uc), ffc;
            double fshc =
                force_eval(B->k[j], B->h1[j], B->h1sq[j], B->kh0[j], B->kh0h1[j], B->kh0h1sq[j],
                           B->mg[j], B->f0[j], B->f1[j], B->law[j], xc, &ffc, &ncl);
            double ac = -agc - (fshc + B->c[j] * 0.0 + s * ffc) * B->inv_m[j];
            B->uc[j] = uc;
            B->ev[j] = ev;
            B->ncl[j] += ev ? ncl : 0;
            B->xc[j] = xc;
            B->fshc[j] = fshc;
            B->ffc[j] = ffc;
            B->agc[j] = agc;
            B->hc[j] = hc;
            B->sx1[j] = ev ? xc : x1;
            B->sv1[j] = ev ? 0.0 : v1;
            B->sa1[j] = ev ? ac : B->a1[j];
            B->sg1[j] = ev ? agc : g1;
            B->sh[j] = ev ? hc : h;
        }
        /* slip_step_peak: a_s at the end, the jerks, the Bernstein bound... */
        int anypk = 0, anykk = 0;
#pragma omp simd reduction(| : anypk, anykk)
        for (int j = 0; j < nb; j++) {
            int a = B->seg[j];
            double a0 = B->acc[j], A1 = B->sa1[j], H = B->sh[j];
            double as0 = a0 + B->aga[j], as1 = A1 + B->sg1[j];
            double pa = B->pa[j], aas1 = fabs(as1);
            double pa1 = aas1 > pa ? aas1 : pa;
            /* at a zero of v, slip_jerk's v = 0 form */
            double jr1 = B->ev[j] ? -(B->c[j] * A1) * B->inv_m[j] : B->j1[j];
            double jr0 = B->jr0[j];
            double h3 = H * ONE_THIRD;
            double b1 = fabs(as0 + jr0 * h3), b2 = fabs(as1 - jr1 * h3);
            int kk = a & kinked_law(B->f1[j], B->law[j]) & crosses_zero(B->x[j], B->sx1[j]);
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
            double H = B->sh[j], as0 = B->as0[j], as1 = B->as1[j];
            cub4 ca = hermite4(as0, B->jr0[j] * H, as1, B->jr1[j] * H);
            double m = cubic_interior_absmax(ca.c0, ca.c1, ca.c2, ca.c3);
            double am = fabs(m), pa = B->pa[j];
            B->pa[j] = B->pk[j] & (am > pa) ? am : pa;
        }
        /* A segment that passes x = 0 on a law that bends a_s there: kink_peak (kernel.c). */
#pragma omp simd
        for (int j = 0; j < (anykk ? nb : 0); j++) {
            double ue = B->ev[j] ? B->uc[j] : 1.0;
            double pk = kink_peak(GROUP_P(B, j), B->s[j], B->x[j], B->v[j], B->x1[j], B->v1[j],
                                  B->acc[j], B->a1[j], B->h[j], ue, B->aga[j], B->ag1[j], B->as0[j],
                                  B->jr0[j], B->as1[j], B->jr1[j], B->pa[j]);
            B->pa[j] = B->kk[j] ? pk : B->pa[j];
        }
        /* The commit: the step's end, or the zero and at_rest_event (stick or reverse). */
#pragma omp simd
        for (int j = 0; j < nb; j++) {
            int a = B->seg[j], ev = B->ev[j], ne = a & !ev;
            double x1 = B->x1[j], ax1 = fabs(x1), pd = B->pd[j], pa = B->pa[j];
            double xc = B->xc[j], fsh = B->fshc[j], ff = B->ffc[j], ag = B->agc[j];
            double s = B->s[j], im = B->inv_m[j];
            double tc0 = B->ta[j] + B->hc[j], tc = tc0 >= t1 ? t1 : tc0;
            double asb = -(fsh + s * ff) * im, aasb = fabs(asb), axc = fabs(xc);
            double pae = aasb > pa ? aasb : pa;
            double pde = axc > pd ? axc : pd;
            double d = -(B->m[j] * ag + fsh);
            int stick = fabs(d) <= ff;
            double sr = d > 0.0 ? 1.0 : -1.0;
            double accr = (d - sr * ff) * im;
            double aag = fabs(ag), aasr = fabs(accr + ag);
            double pas = aag > pae ? aag : pae, par = aasr > pae ? aasr : pae;
            int es = ev & stick, er = ev & !stick;
            int nev1 = B->nev[j] + 1, capd = nev1 > MAX_EVENTS_PER_STEP;
            int done = ne | (es & B->intail[j]);
            /* A lane that sticks before t1 and stays stuck to t1: the next pass's stuck test,
             * done here, so that it needs no further pass. */
            double g1 = B->ag1[j], agt = ag_at(B->ag0[j], g1, B->t0[j], t1 - B->t0[j], tc);
            int stay = es & !done & (tc < t1) & stays_stuck(B->m[j], fsh, ff, agt, g1);
            double ag1a = fabs(g1), pst = ag1a > pas ? ag1a : pas;
            B->x[j] = ne ? x1 : (ev ? xc : B->x[j]);
            B->v[j] = ne ? B->v1[j] : (ev ? 0.0 : B->v[j]);
            B->acc[j] = ne ? B->a1[j] : (es ? 0.0 : (er ? accr : B->acc[j]));
            B->t[j] = ne | stay ? t1 : (ev ? tc : B->t[j]);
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
            B->act[j] = B->act[j] & !(a & done) & (B->t[j] < t1);
        }
    }
    for (int j = 0; j < nf; j++) {
        int i = B->gi[j];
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
        if (f32) lanes_to_float(G, i, 1);
        if (B->act[j]) {
#ifdef BATCH_HANDOVER_HOOK
            BATCH_HANDOVER_HOOK(); /* tests only */
#endif
            slip_pre pre = {B->px1[j], B->pv1[j], B->pa1[j], B->pj1[j], B->pncl[j]};
            vgroup_to_lane(G, i);
            step_event_from(L, B->t0[j], t1, B->ag0[j], B->ag1[j], B->haspre[j] ? &pre : NULL,
                            B->nev[j]);
            vgroup_from_lane(G, i);
            if (f32) lanes_to_float(G, i, 1);
        }
    }
}
#endif

/* a_g at a sample for the group's lanes, scale times the sample: with this instruction set
 * (in run_group, compiled for the baseline one, it was 3 % of the kernel's time). */
VEC_FN VEC_SCALE(const vgroup *G, double a, double *ag)
{
#pragma omp simd
    for (int i = 0; i < G->nw; i++)
        ag[i] = G->scale[i] * a;
}

/* ...and in float as well, for ISW_METHOD_EVENT32 (the float values of the same rounded a_g). */
VEC_FN VEC_SCALE32(const vgroup *G, double a, double *ag, float *agf)
{
#pragma omp simd
    for (int i = 0; i < G->nw; i++) {
        ag[i] = G->scale[i] * a;
        agf[i] = (float)ag[i];
    }
}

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
    int act[VNCH], hld[VNCH], brk[VNCH], bl[VW], nact = 0, nhld = 0, nbrk = 0, anypk = 0;
    const int nch = G->nw / VCH;
    KPROF_START();
    for (int c = 0; c < nch; c++) {
        /* A lane changes between stuck and slipping only in a fallback, and leaves only in
         * run_group's tail: only chunks marked there are scanned again. */
        if (G->cdirty[c]) {
            int slip = 0, held = 0;
            for (int j = 0; j < VCH; j++) {
                int i = c * VCH + j;
                slip |= G->live[i] & !G->stuck[i];
                held |= G->live[i] & G->stuck[i];
            }
            G->cslip[c] = slip;
            G->cheld[c] = held;
            G->cdirty[c] = 0;
        }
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
     * slip_chunk: why). The predictor and 1/L at its x: */
    for (int q = 0; q < nact; q++) {
        if (f32)
            predict_chunk_f(G, act[q] * VCH, hf, agf0, agf1);
        else
            predict_chunk(G, act[q] * VCH, h, ag0, ag1);
    }
    KPROF_MARK(PREDICT, nact);
    /* the forces there, and the corrector */
    for (int q = 0; q < nact; q++) {
        if (f32)
            force_chunk_f(G, act[q] * VCH, 1, agf1);
        else if (G->uconst)
            force_chunk(G, act[q] * VCH, 1, ag1);
        else
            force_chunk(G, act[q] * VCH, 0, ag1);
    }
    for (int q = 0; q < nact; q++) {
        if (f32)
            solve_chunk_f(G, act[q] * VCH, hf);
        else
            solve_chunk(G, act[q] * VCH, h);
    }
    KPROF_MARK(STEP, nact);
    /* the event tests and the commit */
    for (int q = 0; q < nact; q++) {
        const int c = act[q], i0 = c * VCH;
        int r = f32 ? slip_chunk_f(G, i0, 1, h3f, agf0, agf1, 0)
                    : (G->uconst ? slip_chunk(G, i0, 1, h3, ag0, ag1, 1)
                                 : slip_chunk(G, i0, 0, h3, ag0, ag1, 1));
        G->cfb[c] = r & 3;
        anypk |= r & 2;
        if (r & 4) {
            KPROF_MARK(SLIP, 0);
            kink_commit(G, i0, h, ag0, ag1, f32);
            KPROF_MARK(KINK, 1);
        }
    }
    KPROF_MARK(SLIP, nact);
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
    /* Breakaways: most finish in break_lanes (kernel.c), on the lanes gathered from their
     * chunks; the chunks' flags change (cfb: whether a lane of the chunk still falls back). */
    int nbl = 0;
    for (int q = 0; q < nbrk; q++) {
        const int n0 = nbl;
        for (int i = brk[q] * VCH; i < (brk[q] + 1) * VCH; i++) {
            bl[nbl] = i; /* (branch-free: kept when the lane breaks away) */
            nbl += G->fb[i] & G->stuck[i];
        }
        if (nbl - n0 >= BREAK_DENSE) { /* (many in the chunk: the chunk in place) */
            nbl = n0;
            break_chunk(G, brk[q] * VCH, t1, ag0, ag1, f32);
        }
    }
    break_lanes(G, bl, nbl, t1, ag0, ag1, f32);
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
    for (int c = 0; c < nch; c++) {
        if (!G->cfb[c]) continue;
        for (int i = c * VCH; i < (c + 1) * VCH; i++) {
            int f = G->fb[i];
            G->B.gi[nf] = i; /* (branch-free: kept when the lane falls back) */
            nf += f & 1;
            if (anypk) {
                bl[npk] = i; /* (and when it only needs its interior peak, fb 2: peak_lanes) */
                npk += f >> 1;
            }
            G->fb[i] = 0;
        }
        G->cfb[c] = 0;
        G->cdirty[c] = 1;
    }
    KPROF_MARK(FBLIST, nf + npk);
    if (npk) {
        peak_lanes(G, bl, npk, h, ag0, ag1);
        KPROF_MARK(PEAK, npk);
    }
#ifdef VEC_BATCH
    if (nf >= BATCH_MIN) {
        VEC_BATCH(G, nf, t1, ag0, ag1, f32);
        KPROF_MARK(BATCH, nf);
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
