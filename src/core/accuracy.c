/* accuracy.c - error statistics of an integrator against a reference run:
 * floored relative peak errors, absolute residual errors, nearest-rank quantiles, Table 2
 * damage-state disagreements and MODEL.md's pass/fail; and the stratified sample design. */
#include "isosweep/accuracy.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "isosweep/synth.h"

isw_acc_opts isw_acc_opts_default(void)
{
    isw_acc_opts o = {.acc_floor_mps2 = 0.01,
                      .disp_floor_m = 0.001,
                      .tol_peak_rel = 1e-3,
                      .tol_resid_m = 1e-3,
                      .quantile = 0.99};
    double ds[ISW_NMEASURES][ISW_NDS]; /* Table 2, from schema.h */
    isw_measure_default_ds(ds);
    memcpy(o.ds_acc_mps2, ds[ISW_MEASURE_ACC], sizeof o.ds_acc_mps2);
    memcpy(o.ds_disp_m, ds[ISW_MEASURE_DISP], sizeof o.ds_disp_m);
    memcpy(o.ds_resid_m, ds[ISW_MEASURE_RESID], sizeof o.ds_resid_m);
    return o;
}

int isw_acc_damage_state(double value, const double *thresholds, size_t n)
{
    int k = 0;
    for (size_t i = 0; i < n; i++)
        k += value > thresholds[i]; /* MODEL.md: "strictly greater"; NaN compares false */
    return k;
}

double isw_acc_rel_err(double cand, double ref, double floor)
{
    double den = fabs(ref) > floor ? fabs(ref) : floor;
    return fabs(cand - ref) / den;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    if (isnan(x) || isnan(y))
        return isnan(x) - isnan(y); /* NaN last, so a NaN error shows as the maximum */
    return (x > y) - (x < y);
}

double isw_acc_quantile(double *v, size_t n, double q)
{
    ISW_ASSERT(v && n >= 1);
    qsort(v, n, sizeof *v, cmp_double);
    double k = ceil(q * (double)n); /* nearest rank, 1-based */
    if (!(k >= 1)) return v[0];
    if (k >= (double)n) return v[n - 1];
    return v[(size_t)k - 1];
}

static int ascending(const double *t, size_t n)
{
    for (size_t i = 0; i < n; i++)
        if (!isfinite(t[i]) || (i > 0 && !(t[i] > t[i - 1]))) return 0;
    return 1;
}

static void stat_note(isw_acc_stat *s, double e, size_t i, size_t compared)
{
    /* the first analysis with the largest error is the worst; a NaN error always wins so
     * that it cannot hide */
    if (compared == 0 || e > s->max || (isnan(e) && !isnan(s->max))) {
        s->max = e;
        s->worst = i;
    }
}

isw_status isw_acc_compare(const isw_acc_opts *o, const isw_result *ref, const isw_result *cand,
                           size_t n, isw_acc_summary *out, isw_err *err)
{
    ISW_ASSERT(o && out && (n == 0 || (ref && cand)));
    isw_acc_summary s = {.n = n};
    *out = s;
    if (!(o->acc_floor_mps2 > 0) || !(o->disp_floor_m > 0))
        return isw_err_set(err, ISW_ERR_RANGE, "accuracy: error floors must be > 0");
    if (!(o->quantile > 0 && o->quantile <= 1))
        return isw_err_set(err, ISW_ERR_RANGE, "accuracy: quantile %g is not in (0, 1]",
                           o->quantile);
    if (!(o->tol_peak_rel >= 0) || !(o->tol_resid_m >= 0))
        return isw_err_set(err, ISW_ERR_RANGE, "accuracy: tolerances must be >= 0");
    if (!ascending(o->ds_acc_mps2, ISW_ACC_NDS) || !ascending(o->ds_disp_m, ISW_ACC_NDS) ||
        !ascending(o->ds_resid_m, ISW_ACC_NDS))
        return isw_err_set(err, ISW_ERR_RANGE,
                           "accuracy: damage-state thresholds must be finite and ascending");
    double *ea = NULL, *ed = NULL, *er = NULL;
    if (n > 0) {
        ea = isw_alloc(3 * n * sizeof *ea);
        if (!ea)
            return isw_err_set(err, ISW_ERR_NOMEM, "accuracy: out of memory (%zu analyses)", n);
        ed = ea + n;
        er = ed + n;
    }
    int within = 1;
    size_t m = 0;
    for (size_t i = 0; i < n; i++) {
        const isw_result *r = &ref[i], *c = &cand[i];
        if (r->flags & ISW_FLAG_FAILED) {
            s.failed_ref++;
            continue;
        }
        if (c->flags & ISW_FLAG_FAILED) {
            s.failed_new++;
            continue;
        }
        s.unsettled += (c->flags & ISW_FLAG_UNSETTLED) != 0;
        double a = isw_acc_rel_err(c->peak_acc_mps2, r->peak_acc_mps2, o->acc_floor_mps2);
        double d = isw_acc_rel_err(c->peak_disp_m, r->peak_disp_m, o->disp_floor_m);
        double e = fabs(c->residual_m - r->residual_m);
        stat_note(&s.acc_rel, a, i, m);
        stat_note(&s.disp_rel, d, i, m);
        stat_note(&s.resid_abs_m, e, i, m);
        ea[m] = a;
        ed[m] = d;
        er[m] = e;
        /* written as !(<=) so that a NaN error fails */
        if (!(a <= o->tol_peak_rel) || !(d <= o->tol_peak_rel) || !(e <= o->tol_resid_m))
            within = 0;
        int da = isw_acc_damage_state(c->peak_acc_mps2, o->ds_acc_mps2, ISW_ACC_NDS) !=
                 isw_acc_damage_state(r->peak_acc_mps2, o->ds_acc_mps2, ISW_ACC_NDS);
        int dd = isw_acc_damage_state(c->peak_disp_m, o->ds_disp_m, ISW_ACC_NDS) !=
                 isw_acc_damage_state(r->peak_disp_m, o->ds_disp_m, ISW_ACC_NDS);
        int dr = isw_acc_damage_state(fabs(c->residual_m), o->ds_resid_m, ISW_ACC_NDS) !=
                 isw_acc_damage_state(fabs(r->residual_m), o->ds_resid_m, ISW_ACC_NDS);
        s.ds_diff_acc += (size_t)da;
        s.ds_diff_disp += (size_t)dd;
        s.ds_diff_resid += (size_t)dr;
        s.ds_diff_any += (size_t)(da | dd | dr);
        m++;
    }
    s.compared = m;
    if (m > 0) {
        s.acc_rel.q = isw_acc_quantile(ea, m, o->quantile);
        s.disp_rel.q = isw_acc_quantile(ed, m, o->quantile);
        s.resid_abs_m.q = isw_acc_quantile(er, m, o->quantile);
    }
    s.meets = within && s.failed_new == 0;
    isw_free(ea);
    *out = s;
    return ISW_OK;
}

isw_status isw_acc_stratified(size_t n, const size_t *nvalues, size_t ndims, uint64_t seed,
                              size_t *idx, isw_err *err)
{
    if (ndims == 0) return isw_err_set(err, ISW_ERR_RANGE, "stratified sample: no dimensions");
    size_t most = 0;
    for (size_t d = 0; d < ndims; d++) {
        if (nvalues[d] == 0)
            return isw_err_set(err, ISW_ERR_RANGE, "stratified sample: dimension %zu is empty", d);
        most = nvalues[d] > most ? nvalues[d] : most;
    }
    ISW_ASSERT(n == 0 || idx);
    size_t *perm = isw_alloc(most * sizeof *perm);
    if (!perm) return isw_err_set(err, ISW_ERR_NOMEM, "stratified sample: out of memory");
    for (size_t d = 0; d < ndims; d++) {
        /* one stream per dimension, so adding a dimension leaves the others' designs alone */
        isw_rng rng;
        isw_rng_seed(&rng, seed ^ (0x9e3779b97f4a7c15ull * (uint64_t)(d + 1)));
        size_t nv = nvalues[d];
        for (size_t b = 0; b < n; b += nv) {
            for (size_t k = 0; k < nv; k++)
                perm[k] = k;
            for (size_t k = nv - 1; k > 0; k--) { /* Fisher-Yates */
                size_t j = (size_t)(isw_rng_uniform(&rng) * (double)(k + 1));
                j = j <= k ? j : k;
                size_t t = perm[k];
                perm[k] = perm[j];
                perm[j] = t;
            }
            for (size_t k = 0; k < nv && b + k < n; k++)
                idx[(b + k) * ndims + d] = perm[k];
        }
    }
    isw_free(perm);
    return ISW_OK;
}

static const double t3_c[] = {0, 50, 100, 150, 200, 250};
static const double t3_k[] = {100, 200, 300, 400, 500, 600};
static const double t3_h[][2] = {{0.5, 0.1}, {0.5, 0.2}, {0.5, 0.3}, {0.5, 0.4},
                                 {0.5, 0.5}, {1.0, 0.1}, {1.0, 0.2}, {1.0, 0.4},
                                 {1.0, 0.6}, {1.0, 0.8}, {1.0, 1.0}};
static const double t3_mu[] = {0.005, 0.01, 0.02, 0.1};
static const double t3_r[] = {0.01, 0.02, 0.03, 0.04, 0.1};
#define T3_N(a) (sizeof(a) / sizeof(a)[0])

const size_t isw_acc_t3_nvalues[ISW_ACC_T3_DIMS] = {T3_N(t3_c), T3_N(t3_k), T3_N(t3_h), T3_N(t3_mu),
                                                    T3_N(t3_r)};

void isw_acc_t3_case(const size_t *x, isw_iso *p)
{
    p->c_kns_m = t3_c[x[0]];
    p->k_kn_m = t3_k[x[1]];
    p->h1_m = t3_h[x[2]][0];
    p->h0_m = t3_h[x[2]][1];
    p->mu0 = t3_mu[x[3]];
    p->r_per_m = t3_r[x[4]];
}

const isw_acc_stat *isw_acc_summary_stat(const isw_acc_summary *s, int m)
{
    switch (m) {
    case ISW_MEASURE_ACC:
        return &s->acc_rel;
    case ISW_MEASURE_DISP:
        return &s->disp_rel;
    case ISW_MEASURE_RESID:
        return &s->resid_abs_m;
    default:
        return NULL;
    }
}

size_t isw_acc_summary_ds_diff(const isw_acc_summary *s, int m)
{
    switch (m) {
    case ISW_MEASURE_ACC:
        return s->ds_diff_acc;
    case ISW_MEASURE_DISP:
        return s->ds_diff_disp;
    case ISW_MEASURE_RESID:
        return s->ds_diff_resid;
    default:
        return 0;
    }
}

int isw_acc_relative(int m)
{
    return m == ISW_MEASURE_ACC || m == ISW_MEASURE_DISP;
}
