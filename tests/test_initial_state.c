/* test_initial_state.c - the initial state, exactly (MODEL.md "Initial state"): the ground is at
 * rest before t = 0, so a record's first sample is a jump of a_g from 0. The structure moves with
 * the ground at t = 0 (a_s = a_g(0), a peak) only when friction holds it, |m a_g(0)| <= F_f(0);
 * otherwise it breaks away at t = 0 and the stuck-side value a_g(0) is no response.
 *
 * The case: a linear spring (h0 = 0: F_sh = K x, N = m g + K h1 constant), C = 0, the flat
 * constant law (r = 0: F_f = mu0 N constant), and the record a_g = A at t = 0 ramping linearly
 * to 0 at t = dt, 0 afterwards (samples A, 0, 0, ...).
 *   m |A| > F_f: the mass slips from t = 0 towards -sign(A). For A > 0 (v < 0):
 *     0 <= t <= dt:  x'' + w^2 x = F_f/m - A (1 - t/dt)    (w^2 = K/m)
 *     t >= dt:       x'' + w^2 x = F_f/m, a half cycle about x_c = F_f/K of amplitude R
 *   so it stops at x_stick = x_c - R, and sticks there for good when K |x_stick| <= F_f
 *   (R <= 2 x_c; checked). While it slips a_s = -(K x - F_f)/m = (F_f + K |x|)/m grows with |x|:
 *   peak |a_s| = (F_f + K pd)/m with pd = |x_stick| = R - x_c, far below |A|.
 *   (With 2 F_f < m |A| the velocity cannot return to 0 inside the ramp, so the two phases above
 *   are the whole motion; the ratios below are all >= 3.)
 *   m |A| <= F_f: it stays stuck throughout; peak |a_s| = |A|, pd = 0, residual 0.
 * Checked for the event method on every kernel path this CPU has (a batch of analyses that
 * share the record), event32 on its SIMD paths and the independent reference (reference.h);
 * and for the paper's scheme, which evaluates everything at the step start (so its first step
 * sees a_g = A throughout, and its pd is far from the exact one), that its peak is
 * (F_f + K pd)/m of its own pd, not |A|. Prints the values. */
#include "check.h"
#include "isosweep/kernel.h"
#include "isosweep/reference.h"

#include "kernel_fixtures.h"

enum { NPTS = 301, NA = 8 };
#define DT 0.02

/* m A / F_f of the analyses: breakaway at t = 0 (|ratio| > 1) and held (|ratio| <= 1). */
static const double ratios[NA] = {3.0, 10.0, 40.0, -10.0, -40.0, 0.5, 0.999, -0.999};

typedef struct exact {
    double peak_acc, peak_disp, residual;
} exact;

static exact exact_response(const isw_iso *p, double A)
{
    double m = p->mass_t, k = p->k_kn_m;
    double ff = p->mu0 * (m * p->g_mps2 + k * p->h1_m);
    exact e = {fabs(A), 0.0, 0.0};
    if (m * fabs(A) <= ff) return e;
    /* solve for |A| (v < 0) and mirror */
    double a = fabs(A), w = sqrt(k / m), w2 = k / m;
    double c1 = (a - ff / m) / w2, c2 = -a / (DT * w2 * w);
    double x1 = (ff / m - a) / w2 + a / w2 + c1 * cos(w * DT) + c2 * sin(w * DT);
    double v1 = a / (DT * w2) - c1 * w * sin(w * DT) + c2 * w * cos(w * DT);
    double xc = ff / k, u1 = x1 - xc;
    double R = sqrt(u1 * u1 + (v1 / w) * (v1 / w));
    CHECK(v1 < 0.0);      /* still slipping at t = dt */
    CHECK(R <= 2.0 * xc); /* K |x_stick| <= F_f: it sticks, it does not reverse */
    e.peak_disp = R - xc;
    e.peak_acc = (ff + k * e.peak_disp) / m;
    e.residual = A > 0 ? -(R - xc) : R - xc;
    return e;
}

static int m_breaks(const isw_iso *p, double A)
{
    return p->mass_t * fabs(A) > p->mu0 * (p->mass_t * p->g_mps2 + p->k_kn_m * p->h1_m);
}

/* The slip response's peak from a run's own pd, (F_f + K pd)/m; |A| when friction holds. */
static double peak_of_pd(const isw_iso *p, double pd, double A)
{
    double ff = p->mu0 * (p->mass_t * p->g_mps2 + p->k_kn_m * p->h1_m);
    return !m_breaks(p, A) ? fabs(A) : (ff + p->k_kn_m * pd) / p->mass_t;
}

static void check_one(const char *what, const isw_iso *p, const isw_result *r, const exact *e,
                      double A, double rel)
{
    int held = e->peak_disp == 0.0;
    fprintf(stderr,
            "%-22s a_g(0) %+8.4f m/s^2 (%s): peak acc %.9g (exact %.9g), peak disp %.9g m "
            "(exact %.9g), residual %+.9g m (exact %+.9g)\n",
            what, A, held ? "held" : "breaks away", r->peak_acc_mps2, e->peak_acc, r->peak_disp_m,
            e->peak_disp, r->residual_m, e->residual);
    CHECK(!(r->flags & ISW_FLAG_FAILED));
    CHECK_REL(r->peak_acc_mps2, e->peak_acc, rel);
    CHECK_REL(r->peak_acc_mps2, peak_of_pd(p, r->peak_disp_m, A), rel);
    if (held) {
        CHECK(r->peak_disp_m == 0.0);
        CHECK(r->residual_m == 0.0);
    } else {
        /* one step over the ramp: its error is a few 1e-10 m */
        CHECK_NEAR(r->peak_disp_m, e->peak_disp, rel * e->peak_disp + 1e-9);
        CHECK_NEAR(r->residual_m, e->residual, rel * e->peak_disp + 1e-9);
        CHECK(r->peak_acc_mps2 < 0.5 * fabs(A)); /* the stuck-side |a_g(0)| is no peak */
    }
}

int main(void)
{
    isw_iso p = iso(600, 0, 1.0, 0.0, 0.01, 0.0);
    double ff = p.mu0 * (p.mass_t * p.g_mps2 + p.k_kn_m * p.h1_m);
    double acc[NPTS] = {1.0}; /* A at t = 0, then 0: the scale is A */
    isw_iso sets[NA];
    double sc[NA];
    exact ex[NA];
    for (int i = 0; i < NA; i++) {
        sets[i] = p;
        sc[i] = ratios[i] * ff / p.mass_t;
        ex[i] = exact_response(&p, sc[i]);
    }
    fprintf(stderr, "F_f(0) = %.6g kN, F_f/m = %.6g m/s^2, record: A at t = 0, 0 from t = %g s\n",
            ff, ff / p.mass_t, DT);
    isw_result res[NA];
    char what[64];
    for (int path = ISW_KPATH_SCALAR; path <= ISW_KPATH_AVX512; path++) {
        if (!isw_kpath_available((isw_kpath)path)) {
            fprintf(stderr, "path %s not available on this CPU: not checked\n",
                    isw_kpath_name((isw_kpath)path));
            continue;
        }
        /* event, event32, abs2..abs4 (the abs methods run on the scalar path: once). The
         * tolerance is 1e-5 for all but the event method: event32's float step, and the abs
         * methods' longer steps (their error is the same method's at two to four times the
         * step: about 4e-6 here at four). */
        static const isw_method ms[] = {ISW_METHOD_EVENT, ISW_METHOD_EVENT32, ISW_METHOD_ABS2,
                                        ISW_METHOD_ABS3, ISW_METHOD_ABS4};
        for (int method = 0; method < 5; method++) {
            isw_kopts o = isw_kopts_default();
            o.path = (isw_kpath)path;
            o.method = ms[method];
            if (method == 1 && path == ISW_KPATH_SCALAR)
                continue; /* event32 is the event method there */
            if (method >= 2 && path != ISW_KPATH_SCALAR) continue;
            CHECK(isw_kernel_run(&o, sets, sc, NA, acc, NPTS, DT, res, NULL) == ISW_OK);
            for (int i = 0; i < NA; i++) {
                snprintf(what, sizeof what, "%s %s", isw_method_name(o.method),
                         isw_kpath_name(o.path));
                check_one(what, &sets[i], &res[i], &ex[i], sc[i], method ? 1e-5 : 1e-6);
            }
        }
    }
    /* the paper's scheme: forces and stick tests at the step start */
    isw_kopts o = isw_kopts_default();
    o.method = ISW_METHOD_PAPER;
    CHECK(isw_kernel_run(&o, sets, sc, NA, acc, NPTS, DT, res, NULL) == ISW_OK);
    for (int i = 0; i < NA; i++) {
        const isw_result *r = &res[i];
        double want = peak_of_pd(&sets[i], r->peak_disp_m, sc[i]);
        fprintf(stderr,
                "paper                  a_g(0) %+8.4f m/s^2: peak acc %.9g, (F_f + K pd)/m of its "
                "pd %.9g m: %.9g (exact pd %.9g m)\n",
                sc[i], r->peak_acc_mps2, r->peak_disp_m, want, ex[i].peak_disp);
        CHECK_REL(r->peak_acc_mps2, want, 1e-6);
        if (m_breaks(&sets[i], sc[i])) CHECK(r->peak_acc_mps2 < 0.5 * fabs(sc[i]));
    }
    isw_ref_opts ro = isw_ref_opts_default();
    for (int i = 0; i < NA; i++) {
        isw_err err = {0};
        isw_result r;
        memset(&r, 0, sizeof r);
        CHECK(isw_reference_run(&ro, &sets[i], sc[i], acc, NPTS, DT, &r, &err) == ISW_OK);
        check_one("reference", &sets[i], &r, &ex[i], sc[i], 1e-6);
    }
    return check_report("initial_state");
}
