/* accuracy.c - error statistics of an integrator against a reference run, per measure of
 * schema.h: floored relative peak errors, absolute residual errors, nearest-rank quantiles, Table 2
 * damage-state disagreements and MODEL.md's pass/fail; and the stratified sample design. */
#include "isosweep/accuracy.h"

#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "isosweep/synth.h"

/* MODEL.md's tolerance for the peaks' relative errors against a 16x finer run and against an
 * independent high-accuracy reference; the absolute ones are schema.h's. */
#define TOL_REL 1e-3
#define TOL_REL_INDEPENDENT 5e-3

static isw_acc_opts opts_for(int independent)
{
    isw_acc_opts o = {.tol_rel = independent ? TOL_REL_INDEPENDENT : TOL_REL, .quantile = 0.99};
    isw_measure_default_ds(o.ds); /* Table 2 */
    for (int m = 0; m < ISW_NMEASURES; m++) {
        o.floor[m] = isw_measure_acc_floor(m);
        o.tol_abs[m] = isw_measure_acc_tol(m, independent);
    }
    return o;
}

isw_acc_opts isw_acc_opts_default(void)
{
    return opts_for(0);
}

isw_acc_opts isw_acc_opts_independent(void)
{
    return opts_for(1);
}

int isw_acc_relative(int m)
{
    return isw_measure_acc_floor(m) > 0;
}

double isw_acc_tol(const isw_acc_opts *o, int m)
{
    return isw_acc_relative(m) ? o->tol_rel : o->tol_abs[m];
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

static isw_status check_opts(const isw_acc_opts *o, isw_err *err)
{
    for (int m = 0; m < ISW_NMEASURES; m++) {
        if (isw_acc_relative(m) && !(o->floor[m] > 0))
            return isw_err_set(err, ISW_ERR_RANGE, "accuracy: error floors must be > 0 (%s)",
                               isw_measure_key(m));
        if (!(isw_acc_tol(o, m) >= 0))
            return isw_err_set(err, ISW_ERR_RANGE, "accuracy: tolerances must be >= 0 (%s)",
                               isw_measure_key(m));
        if (!ascending(o->ds[m], ISW_ACC_NDS))
            return isw_err_set(err, ISW_ERR_RANGE,
                               "accuracy: damage-state thresholds must be finite and ascending "
                               "(%s)",
                               isw_measure_key(m));
    }
    if (!(o->quantile > 0 && o->quantile <= 1))
        return isw_err_set(err, ISW_ERR_RANGE, "accuracy: quantile %g is not in (0, 1]",
                           o->quantile);
    return ISW_OK;
}

/* Measure m's error of candidate c against reference r, and whether its damage state differs
 * (*ds_diff). */
static double measure_err(const isw_acc_opts *o, int m, const isw_result *r, const isw_result *c,
                          int *ds_diff)
{
    double vr = isw_measure_value(r, m), vc = isw_measure_value(c, m);
    double e = isw_acc_relative(m) ? isw_acc_rel_err(vc, vr, o->floor[m]) : fabs(vc - vr);
    if (isw_measure_abs(m)) {
        vr = fabs(vr);
        vc = fabs(vc);
    }
    *ds_diff = isw_acc_damage_state(vc, o->ds[m], ISW_ACC_NDS) !=
               isw_acc_damage_state(vr, o->ds[m], ISW_ACC_NDS);
    return e;
}

isw_status isw_acc_compare(const isw_acc_opts *o, const isw_result *ref, const isw_result *cand,
                           size_t n, isw_acc_summary *out, isw_err *err)
{
    ISW_ASSERT(o && out && (n == 0 || (ref && cand)));
    isw_acc_summary s = {.n = n};
    *out = s;
    isw_status st = check_opts(o, err);
    if (st != ISW_OK) return st;
    double *e = NULL; /* e[m * n + k]: measure m's error of the k-th compared analysis */
    if (n > 0) {
        e = isw_alloc(ISW_NMEASURES * n * sizeof *e);
        if (!e) return isw_err_set(err, ISW_ERR_NOMEM, "accuracy: out of memory (%zu analyses)", n);
    }
    int within = 1;
    size_t k = 0;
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
        int any = 0;
        for (int m = 0; m < ISW_NMEASURES; m++) {
            int dd;
            double em = measure_err(o, m, r, c, &dd);
            stat_note(&s.err[m], em, i, k);
            e[(size_t)m * n + k] = em;
            if (!(em <= isw_acc_tol(o, m))) within = 0; /* written as !(<=): a NaN fails */
            s.ds_diff[m] += (size_t)dd;
            any |= dd;
        }
        s.ds_diff_any += (size_t)any;
        k++;
    }
    s.compared = k;
    for (int m = 0; k > 0 && m < ISW_NMEASURES; m++)
        s.err[m].q = isw_acc_quantile(e + (size_t)m * n, k, o->quantile);
    s.meets = within && s.failed_new == 0;
    isw_free(e);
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
