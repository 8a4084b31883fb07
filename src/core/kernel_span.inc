/* kernel_span.inc - the multi-interval slip step of the abs methods (ISW_METHOD_ABS1..4), on the
 * scalar path; included by kernel.c after step_event.
 *
 * Why. The event method's step covers one record interval because a_g is only continuous (it
 * is linear between samples): in the relative equation x'' = -a_g - f(x, v)/m the third
 * derivative of x jumps at every sample, and a fourth-order step across a sample loses its
 * order. In absolute coordinates y = x + d_e, w = v + v_e (d_e, v_e the ground's displacement
 * and velocity, exact piecewise-cubic and piecewise-quadratic integrals of the piecewise-linear
 * a_g) the equation is y'' = a_s = -f(y - d_e, w - v_e)/m: the ground enters through d_e and
 * v_e, which are smooth across a sample, and a_g only through the damper's term of the jerk.
 * The same two-point Hermite predictor-corrector on (y, w) then stays accurate over several
 * intervals.
 *
 * The step is written in the relative state (x, v) so that no running d_e or v_e is carried
 * (their round-off would grow over a record): the ground enters a step over [t0, tn] only
 * through D1 = v_e(tn) - v_e(t0) = int a_g and D2 = int (tn - tau) a_g dtau (the ground's
 * displacement over the step from rest), exact for the piecewise-linear a_g. Over one interval
 * the step is the event method's herm_eval, algebraically (not bit for bit).
 *
 * Events stay where the event method locates them. A multi-interval step is taken only by a
 * lane that slips at a node of the integration grid; it is kept when it has provably no event:
 * v = w - v_e restricted to each interval is exactly a cubic (the step's cubic Hermite of w
 * less the quadratic v_e), whose Bernstein control points prove s v > 0 on it, and the slip
 * does not pass x = 0 where the friction law bends a_s. Otherwise the step is dropped and its
 * intervals are taken one by one by step_event (breakaways, sticks and reversals, the kink,
 * per interval as in the event method). |x| then peaks only at the step ends; the peak of |a_s|
 * inside the step is taken at the interior extrema of its cubic Hermite per interval, from
 * a_s and its jerk at the nodes (a_s from the forces at the node's state, interpolated from
 * the step's cubic Hermites of y and w). */

#define SPAN_MAX 8
/* The share of the peak of |a_s| so far within which a step's estimated bound makes it
 * evaluate the forces at its nodes (span_step). */
#ifndef PEAK_MARGIN
#define PEAK_MARGIN 0.2
#endif

/* The ground over one interval of length h for a lane with kappa = C/m: z = -kappa h and
 * ez = e^z, p1, p2, p3 = phi_1..3(z) (phi_k(z) = sum_j z^j / (j + k)!), by their series, used
 * only where |z| <= 0.5 (there 20 terms are exact to round-off). */
typedef struct span_phi {
    double ez, p1, p2, p3;
    int ok;
} span_phi;

static span_phi span_phi_for(double kappa, double h)
{
    span_phi f = {1.0, 1.0, 0.5, ONE_SIXTH, 1};
    double z = -kappa * h;
    if (!(fabs(z) <= 0.5)) {
        f.ok = 0;
        return f;
    }
    /* phi_k(z) = 1/k! + z phi_{k+1}(z), from phi_19 ~ 1/19! down */
    double p[20], inv_fact[20];
    inv_fact[0] = 1.0;
    for (int k = 1; k < 20; k++)
        inv_fact[k] = inv_fact[k - 1] / k;
    p[19] = inv_fact[19];
    for (int k = 18; k >= 0; k--)
        p[k] = inv_fact[k] + z * p[k + 1];
    f.ez = p[0];
    f.p1 = p[1];
    f.p2 = p[2];
    f.p3 = p[3];
    return f;
}

/* The particular solution over the n + 1 nodes of one step (a_g ag[0..n], linear in between,
 * intervals of length h, the one the phi's are for): P'' + kappa P' = -a_g with P = P' = 0 at
 * the first node, q[i] = P' and P[i] = P at node i. Exact for the piecewise-linear a_g
 * (without damping, minus the ground's velocity and displacement gained from rest). */
static void span_ground(const span_phi *f, double h, const double *ag, int n, double *q, double *P)
{
    q[0] = 0.0;
    P[0] = 0.0;
    for (int i = 0; i < n; i++) {
        double a = ag[i], d = ag[i + 1] - ag[i];
        P[i + 1] = P[i] + h * (f->p1 * q[i] - a * h * f->p2 - d * h * f->p3);
        q[i + 1] = f->ez * q[i] - h * (a * f->p1 + d * f->p2);
    }
}

/* The peak of |a_s| over a step without events, per interval as slip_step_peak takes it, from
 * the estimated a_s and jerk at the nodes (asn, jn); when their bound comes within PEAK_MARGIN
 * of the peak so far, the interior nodes' a_s and jerk are first evaluated from the forces at
 * their state (xn, vn). */
static void span_peaks(lane *L, const double *t, const double *ag, int n, double s,
                       const double *xn, const double *vn, double *asn, double *jn)
{
    double bmax = 0.0;
    for (int i = 0; i < n; i++) {
        double h3 = (t[i + 1] - t[i]) * ONE_THIRD;
        double b1 = fabs(asn[i] + jn[i] * h3), b2 = fabs(asn[i + 1] - jn[i + 1] * h3);
        double b = fabs(asn[i + 1]) > b1 ? fabs(asn[i + 1]) : b1;
        b = b2 > b ? b2 : b;
        bmax = b > bmax ? b : bmax;
    }
    if (bmax > (1.0 - PEAK_MARGIN) * L->pa) {
        for (int i = 1; i < n; i++) {
            double xdd = slip_acc(L, ag[i], xn[i], vn[i], s);
            asn[i] = xdd + ag[i];
            jn[i] = slip_jerk(L, xn[i], vn[i], xdd, s);
        }
        for (int i = 0; i < n; i++) {
            double hi = t[i + 1] - t[i], h3 = hi * ONE_THIRD;
            peak_acc(L, asn[i + 1]);
            double b1 = fabs(asn[i] + jn[i] * h3), b2 = fabs(asn[i + 1] - jn[i + 1] * h3);
            if (b1 <= L->pa && b2 <= L->pa) continue;
            cub4 c = hermite4(asn[i], jn[i] * hi, asn[i + 1], jn[i + 1] * hi);
            peak_acc(L, cubic_interior_absmax(c.c0, c.c1, c.c2, c.c3));
        }
    }
}

/* One slip step over the n intervals of nodes t[0..n] (a_g ag[0..n]) from the lane's state at
 * t[0]; returns 1 and commits it when it holds no event, 0 (lane untouched) otherwise.
 *
 * x = z + P with P the particular solution of the ground and the damper (span_ground): then
 * z'' = G(x) - kappa z' with G = -(F_sh + s F_f)/m, where the ground enters only through
 * x = z + P (P has a continuous second derivative), so z is two orders smoother than x and the
 * two-point Hermite predictor-corrector on z keeps its order across samples. Its corrector is
 * solved for z' exactly (z'' is linear in z' through the damper), as herm_solve does for x. */
static int span_step(lane *L, const span_phi *f, const double *t, const double *ag, int n)
{
    KERNEL_MEASURES("span_step (kernel_span.inc)");
    double q[SPAN_MAX + 1], P[SPAN_MAX + 1];
    double H = t[n] - t[0];
    span_ground(f, H / n, ag, n, q, P);
    double x0 = L->x, v0 = L->v, s = L->s, kap = L->c * L->inv_m;
    double as0 = L->acc + ag[0]; /* z'' at the start (P' = 0 there) */
    double j0 = L->jerk_ok ? L->jerk : slip_jerk(L, x0, v0, L->acc, s);
    double z30 = j0 - kap * ag[0]; /* z''' at the start */
    double zp = x0 + H * (v0 + H * (0.5 * as0 + ONE_SIXTH * H * z30));
    double zvp = v0 + H * (as0 + 0.5 * H * z30);
    double agn = ag[n], qn = q[n], xp = zp + P[n], vp = zvp + qn, ap, dm;
    int ncl = 0;
    herm_forces(FORCE_P(L), L->c, L->inv_m, agn, s, xp, vp, inv_length(L->h1sq, xp), &ap, &dm,
                &ncl);
    double G = ap + agn + kap * vp; /* -(F_sh + s F_f)/m at xp */
    double hh = 0.5 * H, h12 = H * H * ONE_TWELFTH;
    double num = v0 + hh * (as0 + G) + h12 * (z30 + dm * qn + kap * G);
    double den = 1.0 + hh * kap - h12 * (dm - kap * kap);
    double zv1 = num / den;
    double za1 = G - kap * zv1;
    double z1 = x0 + hh * (v0 + zv1) + h12 * (as0 - za1);
    double x1 = z1 + P[n], v1 = zv1 + qn;
    double xdd1 = za1 - agn - kap * qn;
    double as1 = xdd1 + agn;
    double j1 = -(dm * v1) - kap * xdd1;
    if (kinked_law(L->f1, L->law) & crosses_zero(x0, x1)) return 0;
    if (against(s, v1)) return 0;
    /* At the nodes: x and v from the cubic Hermites of z and dz/dt plus P and P' (exact), and
     * a first estimate of a_s = G(x) - kappa v with G linearised about the predicted x
     * (dG/dx = -dm there; the step does not pass x = 0, so G is smooth on it) and of its jerk
     * -(dm v + kappa x''). The estimate is off by about G'' dx^2 / 2 (up to about 1 % of the
     * peak at four samples, measured), enough for the event tests, which need the sign of v
     * only, and to show that a step cannot hold a new peak of |a_s|: only a step whose
     * estimated bound comes within PEAK_MARGIN of the peak so far has its nodes' a_s and jerk
     * evaluated from the forces. */
    cub4 cw = hermite4(v0, H * as0, zv1, H * za1);
    cub4 cy = hermite4(x0, H * v0, z1, H * zv1);
    double vn[SPAN_MAX + 1], an[SPAN_MAX + 1], asn[SPAN_MAX + 1], jn[SPAN_MAX + 1];
    double xn[SPAN_MAX + 1];
    vn[0] = v0;
    an[0] = L->acc;
    asn[0] = as0;
    jn[0] = j0;
    vn[n] = v1;
    an[n] = xdd1;
    asn[n] = as1;
    jn[n] = j1;
    for (int i = 1; i < n; i++) {
        double u = (double)i / n;
        double xi = cubic4(cy.c0, cy.c1, cy.c2, cy.c3, u) + P[i];
        double vi = cubic4(cw.c0, cw.c1, cw.c2, cw.c3, u) + q[i];
        double asi = G - dm * (xi - xp) - kap * vi;
        xn[i] = xi;
        vn[i] = vi;
        asn[i] = asi;
        an[i] = asi - ag[i];
        jn[i] = -(dm * vi) - kap * an[i];
    }
    for (int i = 0; i < n; i++) {
        double h3 = (t[i + 1] - t[i]) * ONE_THIRD;
        if (against(s, vn[i + 1]) || against(s, vn[i] + an[i] * h3) ||
            against(s, vn[i + 1] - an[i + 1] * h3))
            return 0;
    }
    /* no event: the peaks, per interval as slip_step_peak takes them */
    count_clamps(L, ncl);
    span_peaks(L, t, ag, n, s, xn, vn, asn, jn);
    L->x = x1;
    L->v = v1;
    L->acc = xdd1;
    L->jerk = j1;
    L->jerk_ok = 1;
    L->t = t[n];
    L->steps++;
    peak_disp(L, x1);
    return 1;
}

/* Samples per slip step of an abs method; 0 for the other methods. */
static int method_span(isw_method m)
{
    return m >= ISW_METHOD_ABS1 && m <= ISW_METHOD_ABS4 ? (int)m - (int)ISW_METHOD_ABS1 + 1 : 0;
}

/* The nodes of the integration grid: node j of the record (npts samples, sub intervals per
 * sample), its time and a_g, as run_one computes them; with tail set, the tail's node j
 * (a_g = 0, at the tail's step h from t_end, node nrec being t_end). */
typedef struct span_grid {
    const double *acc;
    size_t npts, nrec; /* nrec: the record's intervals, (npts - 1) sub */
    int sub;
    double dt, h, scale, t_end;
} span_grid;

static void span_node(const span_grid *g, size_t j, int tail, double *t, double *ag)
{
    if (tail) {
        *t = j == g->nrec ? g->t_end : g->t_end + (double)(j - g->nrec) * g->h;
        *ag = 0.0;
        return;
    }
    size_t k = j / (size_t)g->sub;
    int r = (int)(j % (size_t)g->sub);
    double a0 = g->scale * g->acc[k];
    if (r == 0) {
        *t = (double)k * g->dt;
        *ag = a0;
        return;
    }
    double a1 = g->scale * g->acc[k + 1], f = (double)r / g->sub;
    *t = (double)k * g->dt + (double)r * g->h;
    *ag = a0 + (a1 - a0) * f;
}

/* run_one's loops for an abs method of span n: a slipping lane at a node tries a step of up to
 * n intervals (never across the record's end), else one interval by step_event; after a
 * dropped step its intervals go one by one. Returns at the end of the record (tail 0) or when
 * the tail is over or the lane is at rest for good (tail 1). */
static void span_run(lane *L, const span_grid *g, int n, size_t j0, size_t jend, int tail)
{
    size_t j = j0, single_until = j0;
    span_phi f = span_phi_for(L->c * L->inv_m, g->h);
    if (!f.ok) n = 1; /* (a damper too strong for the series: interval by interval) */
    while (j < jend) {
        if (tail && settled(L)) return;
        double t[SPAN_MAX + 1], ag[SPAN_MAX + 1];
        size_t m = jend - j < (size_t)n ? jend - j : (size_t)n;
        if (!L->stuck && j >= single_until && m > 1) {
            for (size_t i = 0; i <= m; i++)
                span_node(g, j + i, tail, &t[i], &ag[i]);
            if (span_step(L, &f, t, ag, (int)m)) {
                j += m;
                hist(L, L->t, ag[m], L->acc + ag[m]);
                continue;
            }
            single_until = j + m;
        }
        double ta, aga, tb, agb;
        span_node(g, j, tail, &ta, &aga);
        span_node(g, j + 1, tail, &tb, &agb);
        step_event(L, tb, aga, agb, NULL);
        j++;
        if (!tail)
            hist(L, L->t, agb, L->stuck ? agb : L->acc + agb);
        else if (!(L->in_tail && L->stuck))
            hist(L, L->t, 0.0, L->stuck ? 0.0 : L->acc);
    }
}
