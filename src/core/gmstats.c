/* gmstats.c - per-record ground-motion statistics (PGA, baseline-corrected PGV and PGD, D5-95,
 * Sd at long periods) and their suite medians and 16-84 % ranges. Definitions in gmstats.h. */
#include "isosweep/gmstats.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

const double isw_gm_sd_period_s[ISW_GM_NSD] = {1.0, 4.0, 6.0, 10.0, 15.0};

void isw_gm_end_state(const double *a, size_t n, double dt, double *v_end, double *d_end)
{
    double v = 0.0, d = 0.0;
    for (size_t i = 0; i + 1 < n; i++) {
        d += dt * v + dt * dt * (a[i] / 3.0 + a[i + 1] / 6.0);
        v += 0.5 * dt * (a[i] + a[i + 1]);
    }
    *v_end = v;
    *d_end = d;
}

/* End state of the shapes 1 and t/T by the same sums (so the correction cancels the record's
 * end state to rounding, whatever the step count). */
static void shape_end(size_t n, double dt, int linear, double *v_end, double *d_end)
{
    double v = 0.0, d = 0.0, den = (double)(n - 1);
    for (size_t i = 0; i + 1 < n; i++) {
        double a0 = linear ? (double)i / den : 1.0, a1 = linear ? (double)(i + 1) / den : 1.0;
        d += dt * v + dt * dt * (a0 / 3.0 + a1 / 6.0);
        v += 0.5 * dt * (a0 + a1);
    }
    *v_end = v;
    *d_end = d;
}

void isw_gm_baseline(double *a, size_t n, double dt)
{
    if (n < 3) return;
    double v0, d0, v1, d1, vx, dx;
    shape_end(n, dt, 0, &v0, &d0);
    shape_end(n, dt, 1, &v1, &d1);
    isw_gm_end_state(a, n, dt, &vx, &dx);
    double det = v0 * d1 - v1 * d0;
    if (det == 0.0) return;
    double c0 = (vx * d1 - v1 * dx) / det, c1 = (v0 * dx - vx * d0) / det;
    double den = (double)(n - 1);
    for (size_t i = 0; i < n; i++)
        a[i] -= c0 + c1 * ((double)i / den);
}

isw_status isw_gm_stats_compute(const double *acc_g, size_t n, double dt, double g_mps2,
                                isw_gm_stats *out, isw_err *err)
{
    if (n < 2 || !(dt > 0.0) || !(g_mps2 > 0.0))
        return isw_err_set(err, ISW_ERR_RANGE, "gmstats: need >= 2 samples, dt > 0 and g > 0");
    double pga = 0.0;
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(acc_g[i]))
            return isw_err_set(err, ISW_ERR_RANGE, "gmstats: sample %zu is not finite", i);
        pga = fabs(acc_g[i]) > pga ? fabs(acc_g[i]) : pga;
    }
    double *c = isw_alloc(n * sizeof *c);
    if (!c) return isw_err_set(err, ISW_ERR_NOMEM, "gmstats: out of memory");
    memcpy(c, acc_g, n * sizeof *c);
    isw_gm_baseline(c, n, dt);
    double v = 0.0, d = 0.0, pgv = 0.0, pgd = 0.0;
    for (size_t i = 0; i + 1 < n; i++) {
        d += dt * v + dt * dt * (c[i] / 3.0 + c[i + 1] / 6.0);
        v += 0.5 * dt * (c[i] + c[i + 1]);
        pgv = fabs(v) > pgv ? fabs(v) : pgv;
        pgd = fabs(d) > pgd ? fabs(d) : pgd;
    }
    isw_free(c);
    out->pga_g = pga;
    out->pgv_mps = pgv * g_mps2;
    out->pgd_m = pgd * g_mps2;
    isw_record rec = {
        .name = NULL, .source = NULL, .dt_s = dt, .npts = n, .acc_g = (double *)acc_g};
    out->d5_95_s = isw_record_d5_95_s(&rec, NULL, NULL);
    isw_psa_opts po = isw_psa_opts_default();
    double psa[ISW_GM_NSD];
    isw_status st = isw_psa_compute(acc_g, n, dt, isw_gm_sd_period_s, ISW_GM_NSD, &po, psa, err);
    if (st != ISW_OK) return st;
    for (int k = 0; k < ISW_GM_NSD; k++) {
        double w = 2.0 * 3.14159265358979323846 / isw_gm_sd_period_s[k];
        out->sd_m[k] = psa[k] * g_mps2 / (w * w);
    }
    return ISW_OK;
}

static int cmp_double(const void *a, const void *b)
{
    double x = *(const double *)a, y = *(const double *)b;
    return (x > y) - (x < y);
}

double isw_gm_quantile(const double *x, size_t n, double p, double *work)
{
    if (n == 0) return NAN;
    memcpy(work, x, n * sizeof *work);
    qsort(work, n, sizeof *work, cmp_double);
    double h = p * (double)(n - 1);
    if (h <= 0.0) return work[0];
    if (h >= (double)(n - 1)) return work[n - 1];
    size_t i = (size_t)h;
    double w = h - (double)i;
    return work[i] + w * (work[i + 1] - work[i]);
}

static isw_gm_range range_of(const double *x, size_t n, double *work)
{
    isw_gm_range r = {isw_gm_quantile(x, n, 0.5, work), isw_gm_quantile(x, n, 0.16, work),
                      isw_gm_quantile(x, n, 0.84, work)};
    return r;
}

isw_status isw_gm_summarise(const isw_record *const *recs, size_t nrec, const isw_target *tgt,
                            const isw_scale_opts *o, double g_mps2, isw_gm_summary *out,
                            isw_err *err)
{
    memset(out, 0, sizeof *out);
    if (nrec < 1) return isw_err_set(err, ISW_ERR_RANGE, "gmstats: no records to summarise");
    isw_scale_result *sr = NULL;
    isw_status st = isw_scale_suite(recs, nrec, tgt, o, &sr, err);
    if (st != ISW_OK) return st;
    /* columns: pga, pgv/pga, pgd/pga, d5-95, sd[5], sd ratio[5], work */
    enum { NCOL = 4 + 2 * ISW_GM_NSD };
    double *col = isw_alloc((NCOL + 1) * nrec * sizeof *col);
    if (!col) {
        isw_scale_result_free(sr);
        return isw_err_set(err, ISW_ERR_NOMEM, "gmstats: out of memory");
    }
    double misfit = 0.0;
    for (size_t i = 0; i < nrec && st == ISW_OK; i++) {
        isw_gm_stats s;
        st = isw_gm_stats_compute(recs[i]->acc_g, recs[i]->npts, recs[i]->dt_s, g_mps2, &s, err);
        if (st != ISW_OK) {
            char why[sizeof err->msg];
            snprintf(why, sizeof why, "%s", err ? err->msg : "bad record");
            isw_err_set(err, st, "%s: %s", recs[i]->name, why);
            break;
        }
        double f = sr->factor[i];
        col[0 * nrec + i] = f * s.pga_g;
        col[1 * nrec + i] = s.pgv_mps / s.pga_g;
        col[2 * nrec + i] = s.pgd_m / s.pga_g;
        col[3 * nrec + i] = s.d5_95_s;
        for (int k = 0; k < ISW_GM_NSD; k++) {
            col[(size_t)(4 + k) * nrec + i] = f * s.sd_m[k];
            col[(size_t)(4 + ISW_GM_NSD + k) * nrec + i] = s.sd_m[k] / s.sd_m[0];
        }
        double ss = 0.0;
        for (size_t j = 0; j < sr->nper; j++) {
            double l = log(f * sr->psa_g[i * sr->nper + j] / sr->target_g[j]);
            ss += l * l;
        }
        misfit += sqrt(ss / (double)sr->nper) / (double)nrec;
    }
    if (st == ISW_OK) {
        double *work = col + NCOL * nrec;
        out->nrec = nrec;
        out->pga_g = range_of(col, nrec, work);
        out->pgv_pga = range_of(col + nrec, nrec, work);
        out->pgd_pga = range_of(col + 2 * nrec, nrec, work);
        out->d5_95_s = range_of(col + 3 * nrec, nrec, work);
        for (int k = 0; k < ISW_GM_NSD; k++) {
            out->sd_m[k] = range_of(col + (size_t)(4 + k) * nrec, nrec, work);
            out->sd_ratio[k] = range_of(col + (size_t)(4 + ISW_GM_NSD + k) * nrec, nrec, work);
        }
        out->misfit_log = misfit;
        out->band_lo_s = o->band_lo_s;
        out->band_hi_s = o->band_hi_s;
    }
    isw_free(col);
    isw_scale_result_free(sr);
    return st;
}
