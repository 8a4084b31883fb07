/* kernel_events.inc - the pure functions of the event method's events in one precision (the
 * stuck test, the breakaway, the forces and the jerk at a point, the Hermite step from a state,
 * the cubics of the root search and the peak search), included by kernel.c twice in
 * kernel_real.inc's manner (after it): with R double, RN(name) name and K(c) c, the event
 * method's expressions, bit for bit, which the scalar step_event, the SIMD step and the
 * batched fallback share; and with R float, RN(name) name_f and K(c) (float)c, the float
 * batched fallback of ISW_METHOD_EVENT32 (kernel_vec.inc). RFABS and RSQRT are fabs and sqrt of
 * R, RTINY the magnitude below which crit_points takes a coefficient for zero (1e-300 in
 * double, 1e-30 in float: far below any coefficient of the cubics and far above R's
 * underflow). */

#define RFORCE_ARGS R k, R h1, R h1sq, R kh0, R kh0h1, R kh0h1sq, R mg, R f0, R f1, int var

/* a_g at t inside the interval from t0 (a_g = g0) to t0 + span (g1): linear, pure. */
ISW_PURE_INLINE R RN(ag_at)(R g0, R g1, R t0, R span, R t)
{
    return g0 + (g1 - g0) * ((t - t0) / span);
}

/* Does a lane stuck with forces fsh and ff stay stuck from a_g = ag to ag1 (the end of the
 * interval)? |m a_g + F_sh| <= F_f at both ends (it is linear in between); pure. */
ISW_PURE_INLINE int RN(stays_stuck)(R m, R fsh, R ff, R ag, R ag1)
{
    R u0 = m * ag + fsh, u1 = m * ag1 + fsh;
    return (RFABS(u1) <= ff) & (RFABS(u0) <= ff);
}

/* A stuck lane's breakaway over [ta, t1], the end of the interval from t0 (a_g = g0) to
 * t0 + span (g1), for a lane that does not stay stuck: m a_g + F_sh is linear in t, so it
 * leaves +-F_f at tb, where a_g is agb; the slip direction sn opposes it, and x'' is accb
 * there (0 inside the interval, where the forces balance; nonzero at ta when it is already
 * out of +-F_f). Pure, by value: the batch's stuck loop, break_chunk and break_block (the same
 * bits). */
typedef struct RN(brk4) {
    R tb, agb, sn, accb;
} RN(brk4);

ISW_PURE_INLINE RN(brk4)
    RN(break_away)(R m, R fsh, R ff, R inv_m, R t0, R span, R g0, R g1, R ta, R t1)
{
    R aga = RN(ag_at)(g0, g1, t0, span, ta);
    R u0 = m * aga + fsh, u1 = m * g1 + fsh;
    R lim = u1 > ff ? ff : -ff;
    R th = (lim - u0) / (u1 - u0);
    R thl = th > K(1.0) ? K(1.0) : th;
    R thc = th < K(0.0) ? K(0.0) : thl;
    R th1 = RFABS(u0) <= ff ? thc : K(0.0);
    R u = RFABS(u0) > ff ? u0 : u1;
    R tb = ta + th1 * (t1 - ta);
    R sn = u > K(0.0) ? -K(1.0) : K(1.0);
    RN(brk4)
    r = {tb, RN(ag_at)(g0, g1, t0, span, tb), sn,
         RFABS(u0) > ff ? (-u0 - sn * ff) * inv_m : K(0.0)};
    return r;
}

ISW_PURE_INLINE R RN(force_eval)(RFORCE_ARGS, R x, R *ff, int *cl)
{
    return RN(force_at)(k, h1, h1sq, kh0, kh0h1, kh0h1sq, mg, f0, f1, var, x,
                        RN(inv_length)(h1sq, x), ff, cl);
}

ISW_PURE_INLINE R RN(stiff_eval)(RFORCE_ARGS, R x, R s)
{
    return RN(stiff_at)(k, h1, h1sq, kh0, kh0h1, kh0h1sq, mg, f0, f1, var, x,
                        RN(inv_length)(h1sq, x), s);
}

/* Jerk of the absolute acceleration a_s while slipping, pure: d a_s/dt (a_g' cancels out),
 * from d F_sh/dx and d F_f/dx at x. */
ISW_PURE_INLINE R RN(jerk_eval)(RFORCE_ARGS, R c, R inv_m, R x, R v, R acc, R s)
{
    R d = RN(stiff_eval)(k, h1, h1sq, kh0, kh0h1, kh0h1sq, mg, f0, f1, var, x, s);
    return -(d * v + c * acc) * inv_m;
}

ISW_PURE_INLINE R RN(acc_eval)(RFORCE_ARGS, R c, R inv_m, R ag, R x, R v, R s, int *ncl)
{
    return RN(acc_at)(k, h1, h1sq, kh0, kh0h1, kh0h1sq, mg, f0, f1, var, c, inv_m, ag, x,
                      RN(inv_length)(h1sq, x), v, s, ncl);
}

/* The jerk of a slipping state, pure and as a select (the batch's SIMD loops use it): at
 * v = 0 (a stick/slip event) the x-derivatives drop out, the same value as jerk_eval's for
 * finite forces, without its square root and divisions. */
ISW_PURE_INLINE R RN(jerk_at)(RFORCE_ARGS, R c, R inv_m, R x, R v, R acc, R s)
{
    R j = RN(jerk_eval)(k, h1, h1sq, kh0, kh0h1, kh0h1sq, mg, f0, f1, var, c, inv_m, x, v, acc, s);
    return v == K(0.0) ? -(c * acc) * inv_m : j;
}

ISW_PURE_INLINE void RN(herm_correct)(RFORCE_ARGS, R c, R inv_m, R x0, R v0, R a0, R j0, R ag1, R h,
                                      R s, R xp, R vp, R il, R *x1, R *v1, R *a1, R *j1, int *ncl)
{
    R ap, dm;
    RN(herm_forces)
    (k, h1, h1sq, kh0, kh0h1, kh0h1sq, mg, f0, f1, var, c, inv_m, ag1, s, xp, vp, il, &ap, &dm,
     ncl);
    RN(herm_solve)(c, inv_m, x0, v0, a0, j0, h, vp, ap, dm, x1, v1, a1, j1);
}

ISW_PURE_INLINE void RN(herm_eval)(RFORCE_ARGS, R c, R inv_m, R x0, R v0, R a0, R j0, R ag0, R ag1,
                                   R h, R s, R *x1, R *v1, R *a1, R *j1, int *ncl)
{
    R xp, vp;
    RN(herm_predict)(x0, v0, a0, j0, ag0, ag1, h, &xp, &vp);
    RN(herm_correct)
    (k, h1, h1sq, kh0, kh0h1, kh0h1sq, mg, f0, f1, var, c, inv_m, x0, v0, a0, j0, ag1, h, s, xp, vp,
     RN(inv_length)(h1sq, xp), x1, v1, a1, j1, ncl);
}

/* cubic's expression on four scalars (for the SIMD loops). */
ISW_PURE_INLINE R RN(cubic4)(R c0, R c1, R c2, R c3, R u)
{
    return c0 + u * (c1 + u * (c2 + u * c3));
}

/* q'(u) of the cubic on four scalars: dcubic's expression. */
ISW_PURE_INLINE R RN(dcubic4)(R c1, R c2, R c3, R u)
{
    return c1 + u * (K(2.0) * c2 + u * (K(3.0) * c3));
}

/* Hermite cubic coefficients from values and derivatives (per unit u: h * d/dt), by value so
 * that the batched fallback's SIMD loops can use it (a local array would stop them). */
typedef struct RN(cub4) {
    R c0, c1, c2, c3;
} RN(cub4);

ISW_PURE_INLINE RN(cub4) RN(hermite4)(R p0, R d0, R p1, R d1)
{
    RN(cub4) r = {p0, d0, K(3.0) * (p1 - p0) - K(2.0) * d0 - d1, K(2.0) * (p0 - p1) + d0 + d1};
    return r;
}

/* Sorted roots of c1 + 2 c2 u + 3 c3 u^2 inside (0, 1): u0 and u1, valid below the count n.
 * Written as selects (no early return), so that the batched fallback's SIMD loops
 * (kernel_vec.inc) and the scalar code use this one function. */
typedef struct RN(crit2) {
    R u0, u1;
    R n; /* 0, 1 or 2, as a double: GCC does not vectorize the int count's selects */
} RN(crit2);

ISW_PURE_INLINE RN(crit2) RN(crit_points)(R c1, R c2, R c3)
{
    R a = K(3.0) * c3, b = K(2.0) * c2, cc = c1;
    int lin = RFABS(a) < RTINY;
    R rl = -cc / b;
    R nl = (RFABS(b) > RTINY) & (rl > K(0.0)) & (rl < K(1.0)) ? K(1.0) : K(0.0);
    R disc = b * b - K(4.0) * a * cc;
    R sq = RSQRT(disc);
    R q = -K(0.5) * (b + (b >= K(0.0) ? sq : -sq));
    R r1 = q / a, r2 = RFABS(q) > RTINY ? cc / q : r1;
    int sw = r1 > r2;
    R lo = sw ? r2 : r1, hi = sw ? r1 : r2;
    R in1 = (lo > K(0.0)) & (lo < K(1.0)) ? K(1.0) : K(0.0),
      in2 = (hi > K(0.0)) & (hi < K(1.0)) ? K(1.0) : K(0.0);
    /* the second root counts when inside and (no first root, or above it) */
    R gt = hi > lo ? K(1.0) : K(0.0), ni1 = K(1.0) - in1;
    R t2 = gt > ni1 ? gt : ni1;
    R nq = disc < K(0.0) ? K(0.0) : in1 + in2 * t2;
    R uq = in1 > K(0.0) ? lo : hi;
    RN(crit2) r = {lin ? rl : uq, hi, lin ? nl : nq};
    return r;
}

/* Largest |p(u)| over the interior extrema of a cubic on (0, 1) (0 when it has none). As
 * selects of selects, not of ANDed comparisons: in that form (the same values) GCC 12
 * vectorizes no loop that calls this (the batch's kink and peak loops, kernel_batch.inc). */
ISW_PURE_INLINE R RN(cubic_interior_absmax)(R c0, R c1, R c2, R c3)
{
    RN(crit2) cp = RN(crit_points)(c1, c2, c3);
    R v0 = RFABS(RN(cubic4)(c0, c1, c2, c3, cp.u0)), v1 = RFABS(RN(cubic4)(c0, c1, c2, c3, cp.u1));
    R m0 = v0 > K(0.0) ? v0 : K(0.0);
    R m = cp.n >= K(1.0) ? m0 : K(0.0);
    R m1 = v1 > m ? v1 : m;
    return cp.n >= K(2.0) ? m1 : m;
}

/* The largest |a_s| over a slip segment that passes x = 0, from pa (the peak so far, the
 * segment's end included): a_s is smooth on each side of the crossing but its jerk jumps there,
 * so one cubic Hermite over the segment misses the peak next to it (by up to 0.1 % of the peak
 * on the variable law at one step per sample, measured). The crossing u* is located on the
 * step's cubic Hermite of x (values x0, x1 and velocities v0, v1 over h) inside (0, ue), from
 * the chord's zero by four Newton steps (x is monotone there: quadratic convergence from a
 * close start); there x = 0, v from the cubic Hermite of v, and the one-sided jerks come from the
 * one-sided stiffnesses. Each side is then a cubic Hermite of its own, bounded and searched as
 * slip_step_peak searches one. as0, jr0 and ase, jre are a_s and its jerk at the segment's
 * ends. Pure: the scalar and the batched fallback call it alike. */
ISW_PURE_INLINE R RN(kink_peak)(RFORCE_ARGS, R c, R inv_m, R s, R x0, R v0, R x1, R v1, R a0, R a1,
                                R h, R ue, R aga, R ag1, R as0, R jr0, R ase, R jre, R pa)
{
    RN(cub4) cx = RN(hermite4)(x0, h * v0, x1, h * v1);
    R fe = RN(cubic4)(cx.c0, cx.c1, cx.c2, cx.c3, ue);
    R us = ue * (x0 / (x0 - fe)); /* the chord's zero, then Newton kept inside (0, ue) */
    for (int it = 0; it < 4; it++) {
        R f = RN(cubic4)(cx.c0, cx.c1, cx.c2, cx.c3, us);
        R d = RN(dcubic4)(cx.c1, cx.c2, cx.c3, us);
        R un = d != K(0.0) ? us - f / d : us;
        R ul = un < K(0.0) ? K(0.0) : un;
        us = ul > ue ? ue : ul;
    }
    RN(cub4) cv = RN(hermite4)(v0, h * a0, v1, h * a1);
    R vs = RN(cubic4)(cv.c0, cv.c1, cv.c2, cv.c3, us), ags = aga + (ag1 - aga) * us;
    /* forces at x = 0, and the one-sided stiffnesses (stiff_at's expressions, sgn(x) = -1, +1) */
    R il = RN(inv_length)(h1sq, K(0.0)), ff0, fsl, n, dfsh;
    int cl;
    R fsh0 = RN(force_at)(k, h1, h1sq, kh0, kh0h1, kh0h1sq, mg, f0, f1, var, K(0.0), il, &ff0, &cl);
    R ass = -(fsh0 + c * vs + RN(sflip)(s, ff0)) * inv_m;
    R g = RN(stiff_g)(k, h1, kh0, kh0h1sq, mg, f1, var, il, &fsl, &n, &dfsh);
    R gc = var & (g <= K(0.0)) ? K(0.0) : g; /* the variable law clamped at mu = 0 next to 0 */
    R dpos = dfsh + RN(sflip)(s, gc), dneg = dfsh + RN(sflip)(s, -gc);
    R xdd = ass - ags;
    R jpos = -(dpos * vs + c * xdd) * inv_m, jneg = -(dneg * vs + c * xdd) * inv_m;
    R ja = x0 > K(0.0) ? jpos : jneg, jb = x0 > K(0.0) ? jneg : jpos; /* before, after u* */
    R aas = RFABS(ass);
    R p2 = aas > pa ? aas : pa;
    R H1 = us * h, H2 = (ue - us) * h;
    R b1 = RFABS(as0 + jr0 * (H1 * K(ONE_THIRD))), b2 = RFABS(ass - ja * (H1 * K(ONE_THIRD)));
    RN(cub4) c1 = RN(hermite4)(as0, jr0 * H1, ass, ja * H1);
    R m1 = (b1 <= p2) & (b2 <= p2) ? K(0.0) : RN(cubic_interior_absmax)(c1.c0, c1.c1, c1.c2, c1.c3);
    R p3 = m1 > p2 ? m1 : p2;
    R b3 = RFABS(ass + jb * (H2 * K(ONE_THIRD))), b4 = RFABS(ase - jre * (H2 * K(ONE_THIRD)));
    RN(cub4) c2 = RN(hermite4)(ass, jb * H2, ase, jre * H2);
    R m2 = (b3 <= p3) & (b4 <= p3) ? K(0.0) : RN(cubic_interior_absmax)(c2.c0, c2.c1, c2.c2, c2.c3);
    return m2 > p3 ? m2 : p3;
}

/* A bound of every |a_s| that kink_peak compares with its pa on the same segment, without its
 * search for the crossing: the crossing's a_s and the Bernstein coefficients of the two sides'
 * cubics (their interior extrema lie within those), from |v| on the segment within the v
 * cubic's Bernstein coefficients, the two sides' lengths within ue h and a_g within its ends.
 * Where the bound is below pa by more than any rounding, kink_peak returns pa itself
 * (KINK_MARGIN, kink_commit). Pure. */
ISW_PURE_INLINE R RN(kink_bound)(RFORCE_ARGS, R c, R inv_m, R v0, R v1, R a0, R a1, R h, R ue,
                                 R aga, R ag1, R as0, R jr0, R ase, R jre)
{
    R vb0 = RFABS(v0), vb1 = RFABS(v0 + h * a0 * K(ONE_THIRD)),
      vb2 = RFABS(v1 - h * a1 * K(ONE_THIRD)), vb3 = RFABS(v1);
    R va = vb0 > vb1 ? vb0 : vb1, vc = vb2 > vb3 ? vb2 : vb3, vb = va > vc ? va : vc;
    R gb = RFABS(aga) > RFABS(ag1) ? RFABS(aga) : RFABS(ag1);
    R il = RN(inv_length)(h1sq, K(0.0)), ff0, fsl, n, dfsh;
    int cl;
    R fsh0 = RN(force_at)(k, h1, h1sq, kh0, kh0h1, kh0h1sq, mg, f0, f1, var, K(0.0), il, &ff0, &cl);
    R g = RN(stiff_g)(k, h1, kh0, kh0h1sq, mg, f1, var, il, &fsl, &n, &dfsh);
    R ab = (RFABS(fsh0) + c * vb + RFABS(ff0)) * inv_m;             /* |a_s| at the crossing */
    R jb = ((RFABS(dfsh) + RFABS(g)) * vb + c * (ab + gb)) * inv_m; /* its one-sided jerks */
    R H3 = ue * h * K(ONE_THIRD);
    R b1 = RFABS(as0) + RFABS(jr0) * H3, b2 = ab + jb * H3, b3 = RFABS(ase) + RFABS(jre) * H3;
    R bm = b1 > b2 ? b1 : b2;
    return bm > b3 ? bm : b3;
}

#undef RFORCE_ARGS
