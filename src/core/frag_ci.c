/* frag_ci.c - bootstrap confidence intervals of fragility fits (frag_ci.h): records resampled
 * from the kept peaks, or record capacities drawn from the fit, every replicate refitted by
 * isw_frag_fit, percentile bounds. Random numbers: synth.h's xoshiro256**, one stream per
 * case (records) or per fit (parametric), so results do not depend on threads or order. */
#include "isosweep/frag_ci.h"

#include <gsl/gsl_cdf.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "isosweep/synth.h"

const char *isw_frag_ci_method_key(isw_frag_ci_method m)
{
    switch (m) {
    case ISW_FRAG_CI_RECORDS:
        return "records";
    case ISW_FRAG_CI_PARAMETRIC:
        return "parametric";
    default:
        return "none";
    }
}

#define BOUNDS_TEXT                                                                                \
    "theta: percentile interval; beta: hull of the percentile and the basic interval of ln "       \
    "beta; both at the level expanded for the number of records (Hesterberg)"

const char *isw_frag_ci_method_text(isw_frag_ci_method m)
{
    switch (m) {
    case ISW_FRAG_CI_RECORDS:
        return "nonparametric bootstrap over records: records drawn with replacement, every level "
               "recounted from their kept peaks, refitted; " BOUNDS_TEXT;
    case ISW_FRAG_CI_PARAMETRIC:
        return "parametric bootstrap of the incremental dynamic analysis: record capacities drawn "
               "from the fitted lognormal, each record exceeding at every level above its "
               "capacity, refitted; " BOUNDS_TEXT;
    default:
        return "no interval computed";
    }
}

isw_status isw_frag_ci_check(const isw_frag_ci_opts *o, isw_err *err)
{
    if (!(o->level > 0 && o->level < 1))
        return isw_err_set(err, ISW_ERR_RANGE, "confidence level %g: must be between 0 and 1",
                           o->level);
    if (o->replicates < 1)
        return isw_err_set(err, ISW_ERR_RANGE, "bootstrap replicates: need at least 1");
    double k = floor(((double)o->replicates + 1.0) * (1.0 - o->level) / 2.0 + 1e-9);
    if (k < 1)
        return isw_err_set(err, ISW_ERR_RANGE,
                           "%u bootstrap replicates are too few for a %g%% interval (need at "
                           "least %.0f)",
                           o->replicates, 100 * o->level,
                           ceil(2.0 / (1.0 - o->level) - 1e-9) - 1.0);
    return ISW_OK;
}

void isw_frag_ci_nan(isw_frag_ci *ci)
{
    ci->theta_lo_g = ci->theta_hi_g = ci->beta_lo = ci->beta_hi = NAN;
}

void isw_frag_ci_replicate_value(const isw_frag *f, double *theta, double *beta)
{
    *theta = *beta = NAN;
    if (isfinite(f->theta_g) && isfinite(f->beta)) {
        *theta = f->theta_g;
        *beta = f->beta;
    } else if (f->flags & ISW_FRAG_NEVER) {
        *theta = INFINITY; /* above every level; beta unknown */
    } else if (f->flags & ISW_FRAG_ALWAYS) {
        *theta = 0.0; /* below every level */
    } else if ((f->flags & ISW_FRAG_STEP) && isfinite(f->theta_g)) {
        *theta = f->theta_g;
        *beta = 0.0; /* the supremum is approached as beta -> 0 */
    }
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return x < y ? -1 : x > y;
}

/* Lower and upper order statistics k and n + 1 - k (1-based) of v[0..n-1] where the NaN
 * values count as the smallest for the lower bound and as the largest for the upper. */
static void bounds(double *v, size_t n, size_t k, double *lo, double *hi)
{
    size_t m = 0;
    for (size_t i = 0; i < n; i++)
        if (!isnan(v[i])) v[m++] = v[i];
    size_t u = n - m; /* NaN count */
    qsort(v, m, sizeof *v, cmp_double);
    *lo = k <= u ? 0.0 : v[k - u - 1];
    *hi = n + 1 - k > m ? INFINITY : v[n - k];
}

static size_t order_k(size_t nrep, double level)
{
    double kd = floor(((double)nrep + 1.0) * (1.0 - level) / 2.0 + 1e-9);
    return kd < 1 ? 1 : (size_t)kd;
}

double isw_frag_ci_expanded_level(double level, size_t nrecords)
{
    if (nrecords < 2) return level;
    double n = (double)nrecords, t = gsl_cdf_tdist_Pinv((1.0 - level) / 2.0, n - 1.0);
    return 1.0 - 2.0 * gsl_cdf_ugaussian_P(sqrt(n / (n - 1.0)) * t);
}

void isw_frag_ci_percentile(double *theta, double *beta, size_t nrep, double level, size_t nrecords,
                            double beta_hat, isw_frag_ci *ci)
{
    isw_frag_ci_nan(ci);
    if (nrep == 0) return;
    size_t k = order_k(nrep, isw_frag_ci_expanded_level(level, nrecords));
    bounds(theta, nrep, k, &ci->theta_lo_g, &ci->theta_hi_g);
    /* beta: the hull of the percentile interval [qlo, qhi] and the basic interval of ln beta
     * [b^2 / qhi, b^2 / qlo] (frag_ci.h says why). */
    double qlo, qhi;
    bounds(beta, nrep, k, &qlo, &qhi);
    double blo = isinf(qhi) ? 0.0 : beta_hat * (beta_hat / qhi);
    double bhi = qlo > 0 ? beta_hat * (beta_hat / qlo) : INFINITY;
    ci->beta_lo = fmin(qlo, blo);
    ci->beta_hi = fmax(qhi, bhi);
}

static int wants_ci(const isw_frag *f)
{
    return isfinite(f->theta_g) && isfinite(f->beta) && f->beta > 0;
}

static uint64_t stream_seed(uint64_t seed, uint64_t stream)
{
    return seed ^ (0x9E3779B97F4A7C15ull * (stream + 1)); /* isw_rng_seed mixes it further */
}

/* Exceedance bits of every record, level and measure: bit k set when DS k+1 is exceeded. */
static void exceed_bits(const double *peaks, size_t rec_stride, size_t nrec, size_t nl,
                        const double ds[ISW_NMEASURES][ISW_NDS], uint8_t *bits)
{
    for (size_t r = 0; r < nrec; r++)
        for (size_t l = 0; l < nl; l++)
            for (int m = 0; m < ISW_NMEASURES; m++) {
                double v = peaks[r * rec_stride + l * ISW_NMEASURES + (size_t)m];
                double x = isw_measure_abs(m) ? fabs(v) : v;
                uint8_t b = 0;
                for (int k = 0; k < ISW_NDS; k++)
                    b |= (uint8_t)((x > ds[m][k]) << k); /* NaN exceeds nothing */
                bits[(r * nl + l) * ISW_NMEASURES + (size_t)m] = b;
            }
}

/* Counts [level][measure][DS] of the records pick[0..n-1] (indices, repeats allowed). */
static void recount(const uint8_t *bits, size_t nl, const size_t *pick, size_t n, uint32_t *k)
{
    memset(k, 0, nl * ISW_NMEASURES * ISW_NDS * sizeof *k);
    for (size_t i = 0; i < n; i++) {
        const uint8_t *b = bits + pick[i] * nl * ISW_NMEASURES;
        for (size_t j = 0; j < nl * ISW_NMEASURES; j++)
            for (int d = 0; d < ISW_NDS; d++)
                k[j * ISW_NDS + (size_t)d] += (b[j] >> d) & 1u;
    }
}

/* The peaks must give the cube's counts, or the bootstrap would resample other data. */
static isw_status check_counts(const uint8_t *bits, size_t nl, size_t nrec, const uint32_t *counts,
                               const double *x_g, size_t *pick, uint32_t *k, isw_err *err)
{
    for (size_t r = 0; r < nrec; r++)
        pick[r] = r;
    recount(bits, nl, pick, nrec, k);
    for (size_t i = 0; i < nl * ISW_NMEASURES * ISW_NDS; i++)
        if (k[i] != counts[i]) {
            size_t l = i / (ISW_NMEASURES * ISW_NDS);
            int m = (int)(i / ISW_NDS % ISW_NMEASURES), d = (int)(i % ISW_NDS);
            return isw_err_set(err, ISW_ERR_RANGE,
                               "the kept peaks do not reproduce the counts at %g g, %s DS%d "
                               "(%u from the peaks, %u in /counts): cannot resample them",
                               x_g[l], isw_measure_name(m), d + 1, k[i], counts[i]);
        }
    return ISW_OK;
}

isw_status isw_frag_ci_records(const double *x_g, size_t nlevels, const double *peaks,
                               size_t rec_stride, size_t nrecords,
                               const double ds[ISW_NMEASURES][ISW_NDS], const uint32_t *counts,
                               const isw_frag *fits, const isw_frag_ci_opts *o, uint64_t stream,
                               isw_frag_ci *ci, isw_err *err)
{
    enum { NS = ISW_NMEASURES * ISW_NDS };
    for (int j = 0; j < NS; j++)
        isw_frag_ci_nan(&ci[j]);
    isw_status st = isw_frag_ci_check(o, err);
    if (st != ISW_OK || nlevels == 0 || nrecords == 0) return st;
    int any = 0;
    for (int j = 0; j < NS; j++)
        any |= wants_ci(&fits[j]);
    if (!any) return ISW_OK;
    size_t B = o->replicates, nk = nlevels * NS;
    uint8_t *bits = isw_alloc(nrecords * nlevels * ISW_NMEASURES);
    size_t *pick = isw_alloc(nrecords * sizeof *pick);
    uint32_t *k = isw_alloc(nk * sizeof *k);
    double *th = isw_alloc(NS * B * sizeof *th), *be = isw_alloc(NS * B * sizeof *be);
    if (!bits || !pick || !k || !th || !be) {
        st = isw_err_set(err, ISW_ERR_NOMEM, "out of memory for %zu bootstrap replicates", B);
        goto out;
    }
    exceed_bits(peaks, rec_stride, nrecords, nlevels, ds, bits);
    st = check_counts(bits, nlevels, nrecords, counts, x_g, pick, k, err);
    isw_rng rng;
    isw_rng_seed(&rng, stream_seed(o->seed, stream));
    for (size_t b = 0; b < B && st == ISW_OK; b++) {
        for (size_t i = 0; i < nrecords; i++)
            pick[i] = (size_t)(isw_rng_uniform(&rng) * (double)nrecords);
        recount(bits, nlevels, pick, nrecords, k);
        for (int j = 0; j < NS && st == ISW_OK; j++) {
            if (!wants_ci(&fits[j])) continue;
            isw_frag f;
            st = isw_frag_fit(x_g, k + j, NS, nlevels, (uint32_t)nrecords, &f, err);
            isw_frag_ci_replicate_value(&f, &th[(size_t)j * B + b], &be[(size_t)j * B + b]);
        }
    }
    for (int j = 0; j < NS && st == ISW_OK; j++)
        if (wants_ci(&fits[j]))
            isw_frag_ci_percentile(th + (size_t)j * B, be + (size_t)j * B, B, o->level, nrecords,
                                   fits[j].beta, &ci[j]);
out:
    isw_free(bits);
    isw_free(pick);
    isw_free(k);
    isw_free(th);
    isw_free(be);
    return st;
}

isw_status isw_frag_ci_parametric(const double *x_g, size_t nlevels, uint32_t n_records,
                                  const isw_frag *fit, const isw_frag_ci_opts *o, uint64_t stream,
                                  isw_frag_ci *ci, isw_err *err)
{
    isw_frag_ci_nan(ci);
    isw_status st = isw_frag_ci_check(o, err);
    if (st != ISW_OK || nlevels == 0 || n_records == 0 || !wants_ci(fit)) return st;
    size_t B = o->replicates;
    double *cap = isw_alloc(n_records * sizeof *cap);
    uint32_t *k = isw_alloc(nlevels * sizeof *k);
    double *th = isw_alloc(B * sizeof *th), *be = isw_alloc(B * sizeof *be);
    if (!cap || !k || !th || !be) {
        st = isw_err_set(err, ISW_ERR_NOMEM, "out of memory for %zu bootstrap replicates", B);
        goto out;
    }
    isw_rng rng;
    isw_rng_seed(&rng, stream_seed(o->seed, stream));
    double lt = log(fit->theta_g);
    for (size_t b = 0; b < B && st == ISW_OK; b++) {
        for (uint32_t r = 0; r < n_records; r++) {
            double u = isw_rng_uniform(&rng) + 0x1p-54;          /* in (0, 1) */
            cap[r] = lt + fit->beta * gsl_cdf_ugaussian_Pinv(u); /* ln capacity */
        }
        qsort(cap, n_records, sizeof *cap, cmp_double);
        uint32_t below = 0;
        for (size_t l = 0; l < nlevels; l++) {
            double lx = log(x_g[l]);
            while (below < n_records && cap[below] < lx)
                below++;
            k[l] = below; /* records whose capacity the level exceeds */
        }
        isw_frag f;
        st = isw_frag_fit(x_g, k, 1, nlevels, n_records, &f, err);
        isw_frag_ci_replicate_value(&f, &th[b], &be[b]);
    }
    if (st == ISW_OK) isw_frag_ci_percentile(th, be, B, o->level, n_records, fit->beta, ci);
out:
    isw_free(cap);
    isw_free(k);
    isw_free(th);
    isw_free(be);
    return st;
}
