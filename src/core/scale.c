/* scale.c - the factors that scale a suite of records (scale.h). */
#include "isosweep/scale.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define ISW_MAX_PERIODS 100000 /* as isw_periods_parse */

/* In isw_scale_method order. */
static const char *const method_names[] = {"logls", "pga", "sat1", "sa"};
#define NMETHODS (sizeof method_names / sizeof method_names[0])
_Static_assert(NMETHODS == ISW_NSCALE_METHODS, "a scaling method without a name");

int isw_scale_method_parse(const char *name)
{
    for (size_t m = 0; m < NMETHODS; m++)
        if (strcmp(name, method_names[m]) == 0) return (int)m;
    return -1;
}

const char *isw_scale_method_name(isw_scale_method m)
{
    return (size_t)m < NMETHODS ? method_names[m] : "?";
}

isw_scale_opts isw_scale_opts_default(void)
{
    isw_scale_opts o = {.method = ISW_SCALE_LOGLS,
                        .band_lo_s = 0.1,
                        .band_hi_s = 6.0,
                        .nper = 100,
                        .log_grid = 1,
                        .t1_s = 1.0,
                        .target_pga_g = 1.0,
                        .psa = isw_psa_opts_default(),
                        .level_lo_g = 1.0,
                        .level_hi_g = 1.0};
    return o;
}

double isw_scale_logls(const double *psa_g, const double *target_g, size_t n)
{
    if (n == 0) return NAN;
    double s = 0.0;
    for (size_t i = 0; i < n; i++) {
        if (!(psa_g[i] > 0.0) || !(target_g[i] > 0.0)) return NAN;
        s += log(target_g[i] / psa_g[i]);
    }
    return exp(s / (double)n);
}

void isw_scale_result_free(isw_scale_result *r)
{
    if (!r) return;
    isw_free(r->period_s);
    isw_free(r->target_g);
    isw_free(r->psa_g);
    isw_free(r->factor);
    isw_free(r->pga_g);
    isw_free(r->scaled_pga_g);
    isw_free(r->mean_scaled_g);
    isw_free(r->keep);
    for (size_t i = 0; r->why && i < r->nrec; i++)
        isw_free(r->why[i]);
    isw_free(r->why);
    isw_free(r);
}

int isw_scale_within_limits(const isw_scale_opts *o, double f, char *why, size_t why_len)
{
    /* f * p is monotone in p: the smallest level gives the smallest factor, the largest the
     * largest */
    double lo = f * o->level_lo_g, hi = f * o->level_hi_g;
    if (o->max_factor > 0.0 && hi > o->max_factor) {
        if (why)
            snprintf(why, why_len, "factor %.6g at level %.6g g is above max_factor %.6g", hi,
                     o->level_hi_g, o->max_factor);
        return 0;
    }
    if (o->min_factor > 0.0 && lo < o->min_factor) {
        if (why)
            snprintf(why, why_len, "factor %.6g at level %.6g g is below min_factor %.6g", lo,
                     o->level_lo_g, o->min_factor);
        return 0;
    }
    return 1;
}

static isw_scale_result *result_new(size_t nrec, size_t np)
{
    isw_scale_result *r = isw_calloc(1, sizeof *r);
    if (!r) return NULL;
    r->nrec = nrec;
    r->nper = np;
    r->period_s = isw_alloc(np * sizeof(double));
    r->target_g = isw_alloc(np * sizeof(double));
    r->psa_g = isw_alloc(nrec * np * sizeof(double));
    r->factor = isw_alloc(nrec * sizeof(double));
    r->pga_g = isw_alloc(nrec * sizeof(double));
    r->scaled_pga_g = isw_alloc(nrec * sizeof(double));
    r->mean_scaled_g = isw_calloc(np, sizeof(double));
    r->keep = isw_alloc(nrec);
    r->why = isw_calloc(nrec, sizeof *r->why);
    if (!r->period_s || !r->target_g || !r->psa_g || !r->factor || !r->pga_g || !r->scaled_pga_g ||
        !r->mean_scaled_g || !r->keep || !r->why) {
        isw_scale_result_free(r);
        return NULL;
    }
    return r;
}

/* The options and the target where the factors need it: the band, T1, the target PGA. */
static isw_status check_opts(size_t nrec, const isw_target *tgt, const isw_scale_opts *o,
                             double *sa_t1_target, isw_err *err)
{
    if (nrec == 0) return isw_err_set(err, ISW_ERR_RANGE, "scaling: no records");
    if (o->nper < 1 || o->nper > ISW_MAX_PERIODS || !(o->band_lo_s > 0.0) ||
        !(o->band_hi_s >= o->band_lo_s) || (o->nper > 1 && !(o->band_hi_s > o->band_lo_s)))
        return isw_err_set(err, ISW_ERR_RANGE, "scaling: bad band %g-%g s with %zu periods",
                           o->band_lo_s, o->band_hi_s, o->nper);
    if (nrec > ((size_t)1 << 24) / o->nper)
        return isw_err_set(err, ISW_ERR_RANGE, "scaling: %zu records x %zu periods is too many",
                           nrec, o->nper);
    if (o->min_factor < 0.0 || o->max_factor < 0.0 ||
        (o->max_factor > 0.0 && o->min_factor > o->max_factor) || !(o->level_lo_g > 0.0) ||
        !(o->level_hi_g >= o->level_lo_g))
        return isw_err_set(err, ISW_ERR_RANGE, "scaling: bad factor limits %g-%g or levels %g-%g g",
                           o->min_factor, o->max_factor, o->level_lo_g, o->level_hi_g);
    *sa_t1_target = NAN;
    if (o->method == ISW_SCALE_SAT1) {
        *sa_t1_target = isw_target_sa_g(tgt, o->t1_s);
        if (!(o->t1_s > 0.0) || !(*sa_t1_target > 0.0))
            return isw_err_set(err, ISW_ERR_RANGE,
                               "scaling: target %s is undefined or zero at T1 = %g s", tgt->name,
                               o->t1_s);
    }
    if (o->method == ISW_SCALE_SA && !(o->t1_s > 0.0))
        return isw_err_set(err, ISW_ERR_RANGE, "scaling: T1 = %g s must be > 0", o->t1_s);
    if (o->method == ISW_SCALE_PGA && !(o->target_pga_g > 0.0))
        return isw_err_set(err, ISW_ERR_RANGE, "scaling: target PGA %g g must be > 0",
                           o->target_pga_g);
    return ISW_OK;
}

/* Record i's factor by o's method; row holds its PSA over the band. NaN when it has none. */
static isw_status record_factor(const isw_record *rec, const double *row, const double *target_g,
                                double pga_g, double sa_t1_target, const isw_scale_opts *o,
                                double *f, isw_err *err)
{
    *f = NAN;
    if (o->method == ISW_SCALE_LOGLS) {
        *f = isw_scale_logls(row, target_g, o->nper);
    } else if (o->method == ISW_SCALE_PGA) {
        *f = pga_g > 0.0 ? o->target_pga_g / pga_g : NAN;
    } else {
        double p1;
        isw_status st = isw_psa_record(rec, &o->t1_s, 1, &o->psa, &p1, err);
        if (st != ISW_OK) return st;
        double num = o->method == ISW_SCALE_SA ? 1.0 : sa_t1_target;
        *f = p1 > 0.0 ? num / p1 : NAN;
    }
    return ISW_OK;
}

/* The limits on record i: kept, dropped with its reason, or an error naming it. */
static isw_status apply_limits(const isw_record *rec, size_t i, const isw_scale_opts *o,
                               isw_scale_result *r, isw_err *err)
{
    char why[160];
    r->keep[i] = (unsigned char)isw_scale_within_limits(o, r->factor[i], why, sizeof why);
    if (r->keep[i]) return ISW_OK;
    if (!o->drop_outside)
        return isw_err_set(err, ISW_ERR_RANGE, "scaling: record %s is refused: %s", rec->name, why);
    char msg[sizeof why + 64];
    snprintf(msg, sizeof msg, "record %s dropped: %s", rec->name, why);
    r->why[i] = isw_strdup(msg);
    return r->why[i] ? ISW_OK : isw_err_set(err, ISW_ERR_NOMEM, "scaling: out of memory");
}

/* ISW_SCALE_SA: the factors bring every record to Sa(T1) = 1 g, so the suite mean compares
 * with the target scaled to Sa(T1) = 1 g (its shape); NaN where the target has no Sa(T1). */
static void sa_shape_target(const isw_target *tgt, double t1_s, isw_scale_result *r)
{
    double at1 = isw_target_sa_g(tgt, t1_s);
    for (size_t j = 0; j < r->nper; j++)
        r->target_g[j] = at1 > 0.0 ? r->target_g[j] / at1 : NAN;
}

isw_status isw_scale_suite(const isw_record *const *recs, size_t nrec, const isw_target *tgt,
                           const isw_scale_opts *o, isw_scale_result **out, isw_err *err)
{
    *out = NULL;
    double sa_t1_target = NAN;
    isw_status st = check_opts(nrec, tgt, o, &sa_t1_target, err);
    if (st != ISW_OK) return st;
    size_t np = o->nper;
    isw_scale_result *r = result_new(nrec, np);
    if (!r) return isw_err_set(err, ISW_ERR_NOMEM, "scaling: out of memory");
    isw_periods_fill(o->band_lo_s, o->band_hi_s, np, o->log_grid, r->period_s);
    for (size_t j = 0; j < np; j++) {
        r->target_g[j] = isw_target_sa_g(tgt, r->period_s[j]);
        if (!(r->target_g[j] > 0.0)) {
            st = isw_err_set(err, ISW_ERR_RANGE,
                             "scaling: target %s is undefined or zero at T = %g s", tgt->name,
                             r->period_s[j]);
            goto done;
        }
    }
    for (size_t i = 0; i < nrec; i++) {
        const isw_record *rec = recs[i];
        double *row = r->psa_g + i * np, f;
        st = isw_psa_record(rec, r->period_s, np, &o->psa, row, err);
        if (st != ISW_OK) goto done;
        r->pga_g[i] = isw_record_pga_g(rec);
        st = record_factor(rec, row, r->target_g, r->pga_g[i], sa_t1_target, o, &f, err);
        if (st != ISW_OK) goto done;
        if (!(f > 0.0) || !isfinite(f)) {
            st = isw_err_set(err, ISW_ERR_RANGE,
                             "scaling: %s has zero response in the band (a silent record?)",
                             rec->name);
            goto done;
        }
        r->factor[i] = f;
        r->scaled_pga_g[i] = f * r->pga_g[i];
        if ((st = apply_limits(rec, i, o, r, err)) != ISW_OK) goto done;
        if (!r->keep[i]) continue;
        r->nkept++;
        for (size_t j = 0; j < np; j++)
            r->mean_scaled_g[j] += f * row[j];
    }
    if (r->nkept == 0) {
        st = isw_err_set(err, ISW_ERR_RANGE,
                         "scaling: every record is outside the factor limits (%s)", r->why[0]);
        goto done;
    }
    if (o->method == ISW_SCALE_SA) sa_shape_target(tgt, o->t1_s, r);
    double sum = 0.0;
    r->misfit_max_pct = -1.0;
    for (size_t j = 0; j < np; j++) {
        r->mean_scaled_g[j] /= (double)r->nkept;
        double dev = 100.0 * fabs(r->mean_scaled_g[j] / r->target_g[j] - 1.0);
        sum += dev;
        if (dev > r->misfit_max_pct) {
            r->misfit_max_pct = dev;
            r->worst_period_s = r->period_s[j];
        }
    }
    r->misfit_mean_pct = sum / (double)np;
    if (isnan(sum)) r->misfit_max_pct = NAN; /* a target without Sa(T1) */
done:
    if (st == ISW_OK) {
        *out = r;
        r = NULL;
    }
    isw_scale_result_free(r);
    return st;
}
