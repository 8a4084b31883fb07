/* kernel_real.inc - the pure functions of the slip step in one precision, included by kernel.c
 * twice, in the manner of FFTW's R and K(): with R double, RN(name) name and K(c) c (the event
 * method: these are its expressions, bit for bit), and with R float, RN(name) name_f and
 * K(c) (float)c (ISW_METHOD_EVENT32's common step, kernel_vec.inc). RFABS and RSQRT are
 * fabs and sqrt of R. In float every constant is a float (K), so that no expression is
 * promoted to double. */

#define RFORCE_ARGS R k, R h1, R h1sq, R kh0, R kh0h1, R kh0h1sq, R mg, R f0, R f1, int var

/* s * y for s = +1 or -1, bit for bit, as a select: the product would cost a multiplication,
 * and the step is bound by the multiplier (see kernel_vec.inc). */
ISW_PURE_INLINE R RN(sflip)(R s, R y)
{
    return s > K(0.0) ? y : -y;
}

/* y against the slip direction s = +1 or -1, or zero: s y <= 0, exact for s = +-1. As the
 * product, not as bit operations on the signs ((s > 0 & y <= 0) | (s < 0 & y >= 0), the same
 * decision): in the SIMD loops that form costs four comparisons and three mask operations
 * where this costs a multiplication and a comparison (slip_chunk's loop was measurably
 * faster), and where GCC knows that s is +-1 (break_block) it turned the bit form into
 * selects of comparisons it could not vectorize. */
ISW_PURE_INLINE int RN(against)(R s, R y)
{
    return s * y <= K(0.0);
}

/* 1 / L(x) = 1 / sqrt(h1^2 + x^2) (MODEL.md eq. 1): the one square root and the one division of
 * a force evaluation; F_sh, N, F_f and their derivatives are products of it. force_eval and
 * jerk_eval at the same x compute it the same way, so the compiler computes it once; force_at
 * and stiff_at take it computed (the SIMD step computes it in a loop of its own). */
ISW_PURE_INLINE R RN(inv_length)(R h1sq, R x)
{
    return K(1.0) / RSQRT(h1sq + x * x);
}

/* Forces at x, pure: returns F_sh (eq. 2) and sets *ff to F_f (eq. 7, with eq. 6 or the closed
 * form of eqs. 8-9) and *cl to 1 when the variable law was clamped at mu = 0. The scalar and
 * the SIMD paths both call this one function, so they compute the same bits. */
ISW_PURE_INLINE R RN(force_at)(RFORCE_ARGS, R x, R il, R *ff, int *cl)
{
    (void)h1sq;
    (void)kh0h1;
    (void)kh0h1sq;
    R fsl = k - kh0 * il; /* F_sh / x = K (1 - h0 / L) */
    R n = mg + fsl * h1;
    R ax = RFABS(x);
    /* the variable law is clamped at mu >= 0 (MODEL.md) */
    R raw = (f0 + f1 * ax) * n + (var ? ax * fsl : K(0.0));
    int neg = var & (raw < K(0.0));
    *cl = neg; /* written as selects and bit operations: the SIMD loops need no branch */
    *ff = neg ? K(0.0) : raw;
    return fsl * x;
}

/* d(F_sh + s F_f)/dx while slipping in direction s, pure: the stiffness that the jerk of a_s
 * and the Hermite step's corrector need. */
/* The stiffness's parts that do not depend on the side of x = 0, from il = 1/L: F_sh / x
 * (*fsl, force_at's bits), N, dF_sh/dx = K (1 - h0 h1^2 / L^3), and the return value g, the
 * factor of sgn(x) in dF_f/dx (f1 N + [var] dF_sh/dx); stiff_at's and kink_peak's, pure. */
ISW_PURE_INLINE R RN(stiff_g)(R k, R h1, R kh0, R kh0h1sq, R mg, R f1, int var, R il, R *fsl, R *n,
                              R *dfsh)
{
    *fsl = k - kh0 * il;
    *n = mg + *fsl * h1;
    *dfsh = k - kh0h1sq * (il * il * il);
    return f1 * *n + (var ? *dfsh : K(0.0));
}

ISW_PURE_INLINE R RN(stiff_at)(RFORCE_ARGS, R x, R il, R s)
{
    (void)h1sq;
    R il3 = il * il * il, fsl, n, dfsh;
    R g = RN(stiff_g)(k, h1, kh0, kh0h1sq, mg, f1, var, il, &fsl, &n, &dfsh);
    R ax = RFABS(x);
    R raw = (f0 + f1 * ax) * n + (var ? ax * fsl : K(0.0));
    R dn = kh0h1 * x * il3; /* dN/dx = K h0 h1 x / L^3 */
    /* d F_f / dx = (f0 + f1 |x|) dN/dx + sgn(x) g, 0 where clamped */
    R sgx = x > K(0.0) ? g : -g;
    R sg = x == K(0.0) ? K(0.0) : sgx;
    R dff0 = (f0 + f1 * ax) * dn + sg;
    R dff = var & (raw <= K(0.0)) ? K(0.0) : dff0;
    return dfsh + RN(sflip)(s, dff);
}

/* Relative acceleration x'' while slipping in direction s, pure; *ncl counts clamps. */
ISW_PURE_INLINE R RN(acc_at)(RFORCE_ARGS, R c, R inv_m, R ag, R x, R il, R v, R s, int *ncl)
{
    R ff;
    int cl;
    R fsh = RN(force_at)(k, h1, h1sq, kh0, kh0h1, kh0h1sq, mg, f0, f1, var, x, il, &ff, &cl);
    *ncl += cl;
    return -ag - (fsh + c * v + RN(sflip)(s, ff)) * inv_m;
}

/* One step of the slip equation over h, a_g linear from ag0 to ag1, by the two-point Hermite
 * (Obreschkoff) scheme in predictor-corrector form, as in N-body codes: from x, v, x'' and
 * the jerk j0 of a_s at the start,
 *   predict  x at the end by Taylor to x''' (= j0 - a_g's slope), and v,
 *   evaluate x'' = -a_g - (F_sh + C v + s F_f)/m there, and the stiffness D = d(F_sh + s F_f)/dx,
 *   correct  v1 = v0 + h/2 (a0 + a1) + h^2/12 (j0 - j1)   (a_g's slope cancels),
 *            x1 = x0 + h/2 (v0 + v1) + h^2/12 (a0 - a1),
 * where x'' and the jerk at the end, a1 = a_p - (C/m)(v1 - v_p) and j1 = -(D v1 + C a1)/m, are
 * taken at the predicted x but at the corrected v: they are linear in v1 (the damper is
 * linear), so the corrector is solved for v1 exactly. Fourth order, like RK4 (tested: test
 * herm), with one evaluation of the forces per step instead of four and a jerk; taking a1 and
 * j1 at the predicted v instead would leave the damping term third order. a1 and j1 are the
 * end's x'' and jerk for the next step, the event tests and the peaks.
 * herm_predict and herm_correct are its two halves (the SIMD step runs the predictor's
 * square root and division in a loop of its own: herm_correct takes il = 1/L(x_p)). */
ISW_PURE_INLINE void RN(herm_predict)(R x0, R v0, R a0, R j0, R ag0, R ag1, R h, R *xp, R *vp)
{
    R hx3 = h * j0 - (ag1 - ag0); /* h x''' */
    *xp = x0 + h * (v0 + h * (K(0.5) * a0 + K(ONE_SIXTH) * hx3));
    *vp = v0 + h * (a0 + K(0.5) * hx3);
}

/* The corrector's evaluation at the predicted state: x'' (*ap) and the stiffness over m (*dm). */
ISW_PURE_INLINE void RN(herm_forces)(RFORCE_ARGS, R c, R inv_m, R ag1, R s, R xp, R vp, R il, R *ap,
                                     R *dm, int *ncl)
{
    *ap = RN(acc_at)(k, h1, h1sq, kh0, kh0h1, kh0h1sq, mg, f0, f1, var, c, inv_m, ag1, xp, il, vp,
                     s, ncl);
    *dm = RN(stiff_at)(k, h1, h1sq, kh0, kh0h1, kh0h1sq, mg, f0, f1, var, xp, il, s) * inv_m;
}

/* The corrector solved for v1, from herm_forces's ap and dm. */
ISW_PURE_INLINE void RN(herm_solve)(R c, R inv_m, R x0, R v0, R a0, R j0, R h, R vp, R ap, R dm,
                                    R *x1, R *v1, R *a1, R *j1)
{
    R kap = c * inv_m; /* C/m */
    R hh = K(0.5) * h, h12 = h * h * K(ONE_TWELFTH);
    R aa = ap + kap * vp; /* a1 = aa - kap v1 */
    R num = v0 + hh * (a0 + aa) + h12 * (j0 + kap * aa);
    R den = K(1.0) + hh * kap - h12 * (dm - kap * kap);
    R vc = num / den;
    R ac = aa - kap * vc;
    *j1 = -(dm * vc) - kap * ac;
    *x1 = x0 + hh * (v0 + vc) + h12 * (a0 - ac);
    *v1 = vc;
    *a1 = ac;
}

/* Does a law bend a_s at x = 0? F_f's |x| terms (f1 |x| N, and the variable law's |x| F_sh / x)
 * have a kink there, so a_s's time derivative jumps where a slip passes x = 0. */
ISW_PURE_INLINE int RN(kinked_law)(R f1, int var)
{
    return var | (f1 != K(0.0));
}

/* x0 and x1 on opposite sides of 0 (a slip segment passes x = 0: v keeps its sign on it, so x
 * is monotone and passes 0 once). As one product: two operations in the SIMD step's loop, where
 * four comparisons cost 3 % more; it misses only x0 and x1 both within 1e-154 m of 0 (in float,
 * 1e-23 m). */
ISW_PURE_INLINE int RN(crosses_zero)(R x0, R x1)
{
    return x0 * x1 < K(0.0);
}

#undef RFORCE_ARGS
