/* frag.c - maximum-likelihood lognormal fragility fits (Baker 2015, eq. 11) with GSL's BFGS
 * minimiser on the probit coefficients (a, b): P = Phi(a + b ln x), theta = exp(-a/b),
 * beta = 1/b. In (a, b) the binomial log-likelihood is concave, so BFGS from a weighted
 * least-squares probit start finds the one optimum in a handful of iterations; the cases
 * without an optimum (separable data) are detected before and flagged instead (frag.h). */
#include "isosweep/frag.h"

#include <gsl/gsl_cdf.h>
#include <gsl/gsl_errno.h>
#include <gsl/gsl_multimin.h>
#include <gsl/gsl_sf_erf.h>
#include <gsl/gsl_sf_gamma.h>
#include <math.h>
#include <pthread.h>
#include <stdio.h>
#include <string.h>

#define LN_SQRT_2PI 0.91893853320467274178

/* GSL's default error handler aborts: library code must never do that, so it is switched off
 * once (process-wide; GSL then only returns its error codes, which are checked here). */
static pthread_once_t gsl_once = PTHREAD_ONCE_INIT;
static void gsl_quiet(void)
{
    gsl_set_error_handler_off();
}

/* ln Phi(z), accurate in both tails: erfc for the lower tail (down to where it underflows),
 * log1p for the upper tail where Phi rounds to 1. */
static double ln_phi_cdf(double z)
{
    if (z < -30.0) return gsl_sf_log_erfc(-z * M_SQRT1_2) - M_LN2;
    if (z < 0.0) return log(0.5 * erfc(-z * M_SQRT1_2));
    return log1p(-0.5 * erfc(z * M_SQRT1_2));
}

/* phi(z) / Phi(z) (the inverse Mills ratio), without 0/0 in the lower tail. */
static double mills(double z)
{
    return exp(-0.5 * z * z - LN_SQRT_2PI - ln_phi_cdf(z));
}

typedef struct series {
    const double *x_g;
    const double *lx; /* ln x_g, or NULL to compute on the fly (many levels) */
    const uint32_t *k;
    size_t stride, n_lev;
    double n;     /* records */
    double scale; /* 1 / (n * levels): keeps f and its gradient O(1) for the gradient test */
    /* The last evaluation: GSL's line search asks for f and then the gradient at the same
     * point, and both come from one pass over the levels. */
    int cached;
    double ca, cb, cf, cga, cgb;
} series;

static double kk(const series *s, size_t l)
{
    return (double)s->k[l * s->stride];
}

/* k ln Phi(z) + m ln Phi(-z) and its z-derivative k phi/Phi(z) - m phi/Phi(-z). Away from the
 * far tails (|z| < 30) one erfc (the smaller tail, accurate; the larger side is 1 minus it)
 * and one exp do it; the far tails take the log-erfc path. */
static double term(double z, double k, double m, double *dz)
{
    double sum = 0.0, d = 0.0;
    if (fabs(z) < 30.0) {
        double ph = exp(-0.5 * z * z - LN_SQRT_2PI);
        double tail = 0.5 * erfc(fabs(z) * M_SQRT1_2); /* Phi(-|z|) */
        double pz = z < 0 ? tail : 1.0 - tail, qz = z < 0 ? 1.0 - tail : tail;
        if (k > 0) {
            sum += k * (z < 0 ? log(tail) : log1p(-tail));
            d += k * ph / pz;
        }
        if (m > 0) {
            sum += m * (z > 0 ? log(tail) : log1p(-tail));
            d -= m * ph / qz;
        }
    } else {
        if (k > 0) {
            sum += k * ln_phi_cdf(z);
            d += k * mills(z);
        }
        if (m > 0) {
            sum += m * ln_phi_cdf(-z);
            d -= m * mills(-z);
        }
    }
    *dz = d;
    return sum;
}

/* -LL (without the binomial coefficients) and its gradient in (a, b), scaled. */
static void negll(const series *s, double a, double b, double *f, double *ga, double *gb)
{
    double sum = 0.0, da = 0.0, db = 0.0;
    for (size_t l = 0; l < s->n_lev; l++) {
        double lx = s->lx ? s->lx[l] : log(s->x_g[l]), k = kk(s, l), dz;
        sum += term(a + b * lx, k, s->n - k, &dz);
        da += dz;
        db += dz * lx;
    }
    if (f) *f = -sum * s->scale;
    if (ga) {
        *ga = -da * s->scale;
        *gb = -db * s->scale;
    }
}

static void eval(series *s, const gsl_vector *v, double *f, double *ga, double *gb)
{
    double a = gsl_vector_get(v, 0), b = gsl_vector_get(v, 1);
    if (!s->cached || a != s->ca || b != s->cb) {
        negll(s, a, b, &s->cf, &s->cga, &s->cgb);
        s->cached = 1;
        s->ca = a;
        s->cb = b;
        if (!isfinite(s->cf)) s->cf = GSL_POSINF;
    }
    *f = s->cf;
    *ga = s->cga;
    *gb = s->cgb;
}

static double mm_f(const gsl_vector *v, void *p)
{
    double f, ga, gb;
    eval(p, v, &f, &ga, &gb);
    return f;
}

static void mm_df(const gsl_vector *v, void *p, gsl_vector *g)
{
    double f, ga, gb;
    eval(p, v, &f, &ga, &gb);
    gsl_vector_set(g, 0, ga);
    gsl_vector_set(g, 1, gb);
}

static void mm_fdf(const gsl_vector *v, void *p, double *f, gsl_vector *g)
{
    double ga, gb;
    eval(p, v, f, &ga, &gb);
    gsl_vector_set(g, 0, ga);
    gsl_vector_set(g, 1, gb);
}

/* Start: weighted least squares of probit(p') on ln x, p' = (k + 1/2) / (n + 1), with the
 * probit IRLS weights phi(y)^2 / (p'(1 - p')), so the saturated 0 and 1 levels count little. */
static void start(const series *s, double *a, double *b)
{
    double sw = 0, sx = 0, sy = 0, sxx = 0, sxy = 0;
    for (size_t l = 0; l < s->n_lev; l++) {
        double p = (kk(s, l) + 0.5) / (s->n + 1.0);
        double y = gsl_cdf_ugaussian_Pinv(p), lx = log(s->x_g[l]);
        double w = exp(-y * y - 2 * LN_SQRT_2PI) / (p * (1 - p));
        sw += w;
        sx += w * lx;
        sy += w * y;
        sxx += w * lx * lx;
        sxy += w * lx * y;
    }
    double den = sw * sxx - sx * sx;
    double bb = den > 0 ? (sw * sxy - sx * sy) / den : NAN;
    if (!(bb > 0.05) || !isfinite(bb)) {
        /* Flat or falling probits: start at beta 0.5 around the middle of the levels. */
        bb = 2.0;
        *a = -bb * 0.5 * (log(s->x_g[0]) + log(s->x_g[s->n_lev - 1]));
        *b = bb;
        return;
    }
    *b = bb;
    *a = (sy - bb * sx) / sw;
}

/* One pass at (a, b): LL (without ln C), the score and the Fisher information of the probit
 * model, w_l = n phi^2 / (Phi (1 - Phi)). */
static double fisher(const series *s, double a, double b, double g[2], double info[3])
{
    double sum = 0.0;
    g[0] = g[1] = info[0] = info[1] = info[2] = 0.0;
    for (size_t l = 0; l < s->n_lev; l++) {
        double lx = s->lx ? s->lx[l] : log(s->x_g[l]), k = kk(s, l), z = a + b * lx, dz;
        sum += term(z, k, s->n - k, &dz);
        g[0] += dz;
        g[1] += dz * lx;
        if (fabs(z) < 30.0) {
            double tail = 0.5 * erfc(fabs(z) * M_SQRT1_2);
            double ph = exp(-0.5 * z * z - LN_SQRT_2PI);
            double w = s->n * (ph / tail) * (ph / (1.0 - tail));
            info[0] += w;
            info[1] += w * lx;
            info[2] += w * lx * lx;
        }
    }
    return sum;
}

/* A few Fisher-scoring steps (the classical probit-regression fit) from the least-squares
 * start, each kept only if it raises the likelihood. They usually land on the optimum to
 * rounding, so the minimiser's gradient test passes at once; the minimiser is what finishes
 * the cases where scoring stalls. Returns the steps taken. */
static int refine(const series *s, double *a, double *b)
{
    double g[2], info[3];
    double ll = fisher(s, *a, *b, g, info);
    int it = 0;
    for (; it < 8; it++) {
        double det = info[0] * info[2] - info[1] * info[1];
        if (!(det > 0) || !isfinite(ll)) return it;
        double da = (info[2] * g[0] - info[1] * g[1]) / det;
        double db = (info[0] * g[1] - info[1] * g[0]) / det;
        double na = *a + da, nb = *b + db, ng[2], ninfo[3];
        if (!(nb > 0) || !isfinite(na) || !isfinite(nb)) return it;
        double nll = fisher(s, na, nb, ng, ninfo);
        if (!(nll >= ll)) return it;
        *a = na;
        *b = nb;
        int small = fabs(nll - ll) < 1e-10 * (1.0 + fabs(ll));
        ll = nll;
        memcpy(g, ng, sizeof g);
        memcpy(info, ninfo, sizeof info);
        if (small) return it + 1;
    }
    return it;
}

/* sum_l ln C(n, k_l) + k ln(k/n) + (n-k) ln(1-k/n): the saturated log-likelihood, which is the
 * supremum for separable data (each level's own fraction is reached in the limit). */
static double saturated(const series *s)
{
    double ll = 0;
    for (size_t l = 0; l < s->n_lev; l++) {
        double k = kk(s, l), m = s->n - k;
        ll += gsl_sf_lnchoose((unsigned)s->n, (unsigned)k);
        if (k > 0) ll += k * log(k / s->n);
        if (m > 0) ll += m * log(m / s->n);
    }
    return ll;
}

double isw_frag_loglik(const double *x_g, const uint32_t *n_exceed, size_t stride, size_t nlevels,
                       uint32_t n_records, double theta_g, double beta)
{
    double ll = 0;
    for (size_t l = 0; l < nlevels; l++) {
        double k = n_exceed[l * stride], n = n_records, z = log(x_g[l] / theta_g) / beta;
        ll += gsl_sf_lnchoose(n_records, n_exceed[l * stride]);
        if (k > 0) ll += k * ln_phi_cdf(z);
        if (n - k > 0) ll += (n - k) * ln_phi_cdf(-z);
    }
    return ll;
}

static void set_nan(isw_frag *out)
{
    out->theta_g = NAN;
    out->beta = NAN;
    out->loglik = NAN;
    out->flags = 0;
    out->iterations = 0;
}

/* The levels must be positive, finite and increasing, and no level may count more exceedances
 * than records: the first violation is the error. */
static isw_status check_levels(const double *x_g, const uint32_t *n_exceed, size_t stride,
                               size_t nlevels, uint32_t n_records, isw_err *err)
{
    for (size_t l = 0; l < nlevels; l++) {
        if (!(x_g[l] > 0) || !isfinite(x_g[l]))
            return isw_err_set(err, ISW_ERR_RANGE, "fragility: level %zu is %g g (must be > 0)", l,
                               x_g[l]);
        if (l > 0 && !(x_g[l] > x_g[l - 1]))
            return isw_err_set(err, ISW_ERR_RANGE,
                               "fragility: levels must increase (level %zu: %g after %g g)", l,
                               x_g[l], x_g[l - 1]);
        if (n_exceed[l * stride] > n_records)
            return isw_err_set(err, ISW_ERR_RANGE,
                               "fragility: level %zu: %u exceedances of %u records", l,
                               n_exceed[l * stride], n_records);
    }
    return ISW_OK;
}

/* Data without a likelihood optimum, found before any fit: no exceedance anywhere, every
 * record at every level, a step (xa, the highest level with a non-exceedance, at or below xb,
 * the lowest with an exceedance) or its mirror, a falling curve. Those get their flags and
 * values in *out and return 1. Otherwise returns 0; *flags then holds ISW_FRAG_NONMONO when
 * the counts fall somewhere. */
static int separated(const series *s, uint32_t n_records, isw_frag *out, unsigned *flags)
{
    double xa = -INFINITY, xb = INFINITY, xlo_non = INFINITY, xhi_exc = -INFINITY;
    *flags = 0;
    for (size_t l = 0; l < s->n_lev; l++) {
        uint32_t k = s->k[l * s->stride];
        if (k < n_records) {
            xa = s->x_g[l] > xa ? s->x_g[l] : xa;
            xlo_non = s->x_g[l] < xlo_non ? s->x_g[l] : xlo_non;
        }
        if (k > 0) {
            xb = s->x_g[l] < xb ? s->x_g[l] : xb;
            xhi_exc = s->x_g[l] > xhi_exc ? s->x_g[l] : xhi_exc;
        }
        if (l > 0 && k < s->k[(l - 1) * s->stride]) *flags |= ISW_FRAG_NONMONO;
    }
    if (isinf(xb)) { /* no exceedance anywhere */
        out->flags = ISW_FRAG_NEVER;
        out->loglik = 0;
        return 1;
    }
    if (isinf(xa)) { /* every record at every level */
        out->flags = ISW_FRAG_ALWAYS;
        out->loglik = 0;
        return 1;
    }
    if (xa <= xb) {
        out->flags = *flags | ISW_FRAG_STEP;
        out->theta_g = xa < xb ? sqrt(xa * xb) : xa;
        out->loglik = saturated(s);
        return 1;
    }
    if (xhi_exc <= xlo_non) {
        out->flags = *flags | ISW_FRAG_DECREASING;
        out->loglik = saturated(s);
        return 1;
    }
    return 0;
}

/* GSL's BFGS from (*a, *b) to the optimum of -LL, which replaces (*a, *b); *it gets the
 * iterations and *conv whether the gradient test passed (or, when no progress is possible,
 * the gradient is tiny). Fails only when GSL cannot allocate the minimiser. */
static isw_status minimise(series *s, double *a, double *b, int *it, int *conv, isw_err *err)
{
    gsl_multimin_fdfminimizer *mz =
        gsl_multimin_fdfminimizer_alloc(gsl_multimin_fdfminimizer_vector_bfgs2, 2);
    gsl_vector *v = gsl_vector_alloc(2);
    *it = 0;
    *conv = 0;
    if (!mz || !v) {
        if (mz) gsl_multimin_fdfminimizer_free(mz);
        if (v) gsl_vector_free(v);
        return isw_err_set(err, ISW_ERR_NOMEM, "fragility: out of memory (GSL minimiser)");
    }
    gsl_vector_set(v, 0, *a);
    gsl_vector_set(v, 1, *b);
    gsl_multimin_function_fdf fn = {mm_f, mm_df, mm_fdf, 2, s};
    /* Step 0.1 and line tolerance 0.1 are GSL's recommendation for bfgs2. */
    gsl_multimin_fdfminimizer_set(mz, &fn, v, 0.1, 0.1);
    const double gtol = 1e-9;
    if (gsl_multimin_test_gradient(gsl_multimin_fdfminimizer_gradient(mz), gtol) == GSL_SUCCESS)
        *conv = 1;
    while (!*conv && *it < 200) {
        (*it)++;
        int rc = gsl_multimin_fdfminimizer_iterate(mz);
        int g = gsl_multimin_test_gradient(mz->gradient, gtol);
        if (g == GSL_SUCCESS) {
            *conv = 1;
            break;
        }
        if (rc != GSL_SUCCESS) {
            /* No progress possible: at the optimum to rounding when the gradient is tiny. */
            *conv = gsl_multimin_test_gradient(mz->gradient, 1e-6) == GSL_SUCCESS;
            break;
        }
    }
    *a = gsl_vector_get(mz->x, 0);
    *b = gsl_vector_get(mz->x, 1);
    gsl_multimin_fdfminimizer_free(mz);
    gsl_vector_free(v);
    return ISW_OK;
}

isw_status isw_frag_fit(const double *x_g, const uint32_t *n_exceed, size_t stride, size_t nlevels,
                        uint32_t n_records, isw_frag *out, isw_err *err)
{
    ISW_ASSERT(out && stride >= 1);
    set_nan(out);
    pthread_once(&gsl_once, gsl_quiet);
    if (nlevels == 0 || n_records == 0) {
        out->flags = ISW_FRAG_NODATA;
        return ISW_OK;
    }
    isw_status st = check_levels(x_g, n_exceed, stride, nlevels, n_records, err);
    if (st != ISW_OK) return st;
    double lx_buf[256];
    if (nlevels <= 256)
        for (size_t l = 0; l < nlevels; l++)
            lx_buf[l] = log(x_g[l]);
    series s = {.x_g = x_g,
                .lx = nlevels <= 256 ? lx_buf : NULL,
                .k = n_exceed,
                .stride = stride,
                .n_lev = nlevels,
                .n = (double)n_records,
                .scale = 1.0 / ((double)n_records * (double)nlevels)};
    unsigned flags;
    if (separated(&s, n_records, out, &flags)) return ISW_OK;

    double a, b;
    start(&s, &a, &b);
    int scoring = refine(&s, &a, &b), it, conv;
    st = minimise(&s, &a, &b, &it, &conv, err);
    if (st != ISW_OK) {
        out->flags = flags | ISW_FRAG_NOCONV;
        return st;
    }
    if (!conv) flags |= ISW_FRAG_NOCONV;
    out->iterations = scoring + it;
    if (!(b > 0) || !isfinite(a) || !isfinite(b)) {
        out->flags = flags | ISW_FRAG_DECREASING;
        double f;
        negll(&s, a, b, &f, NULL, NULL);
        double lnc = 0;
        for (size_t l = 0; l < nlevels; l++)
            lnc += gsl_sf_lnchoose(n_records, n_exceed[l * stride]);
        out->loglik = lnc - f / s.scale;
        return ISW_OK;
    }
    out->theta_g = exp(-a / b);
    out->beta = 1.0 / b;
    if (out->theta_g < x_g[0] || out->theta_g > x_g[nlevels - 1]) flags |= ISW_FRAG_EXTRAP;
    out->flags = flags;
    out->loglik =
        isw_frag_loglik(x_g, n_exceed, stride, nlevels, n_records, out->theta_g, out->beta);
    return ISW_OK;
}

double isw_frag_prob(const isw_frag *f, double x_g)
{
    if (isfinite(f->theta_g) && isfinite(f->beta) && f->beta > 0)
        return 0.5 * erfc(-log(x_g / f->theta_g) / f->beta * M_SQRT1_2);
    if (f->flags & ISW_FRAG_NEVER) return 0.0;
    if (f->flags & ISW_FRAG_ALWAYS) return 1.0;
    if ((f->flags & ISW_FRAG_STEP) && isfinite(f->theta_g))
        return x_g > f->theta_g ? 1.0 : x_g < f->theta_g ? 0.0 : 0.5;
    return NAN;
}

void isw_frag_flag_crossing(isw_frag *f, size_t nds)
{
    for (size_t j = 0; j < nds; j++) {
        int out_of_order = 0;
        for (size_t i = 0; i < nds && isfinite(f[j].theta_g); i++)
            if (i != j && isfinite(f[i].theta_g) &&
                (i < j ? f[i].theta_g > f[j].theta_g : f[i].theta_g < f[j].theta_g))
                out_of_order = 1;
        f[j].flags &= ~(unsigned)ISW_FRAG_CROSSING;
        if (out_of_order) f[j].flags |= (unsigned)ISW_FRAG_CROSSING;
    }
}

static const struct {
    unsigned bit;
    const char *key, *text;
} flag_table[] = {
#define ISW_FX_(name, bit, key, text) {bit, key, text},
    ISW_FRAG_FLAG_LIST(ISW_FX_)
#undef ISW_FX_
};

const char *isw_frag_flag_key(unsigned bit)
{
    for (size_t i = 0; i < sizeof flag_table / sizeof flag_table[0]; i++)
        if (flag_table[i].bit == bit) return flag_table[i].key;
    return NULL;
}

const char *isw_frag_flag_text(unsigned bit)
{
    for (size_t i = 0; i < sizeof flag_table / sizeof flag_table[0]; i++)
        if (flag_table[i].bit == bit) return flag_table[i].text;
    return NULL;
}

void isw_frag_flags_str(unsigned flags, char *buf, size_t len)
{
    if (len == 0) return;
    buf[0] = '\0';
    if (flags == 0) {
        snprintf(buf, len, "ok");
        return;
    }
    size_t used = 0;
    for (size_t i = 0; i < sizeof flag_table / sizeof flag_table[0]; i++) {
        if (!(flags & flag_table[i].bit)) continue;
        int w = snprintf(buf + used, len - used, "%s%s", used ? "|" : "", flag_table[i].key);
        if (w < 0 || (size_t)w >= len - used) return;
        used += (size_t)w;
    }
}
