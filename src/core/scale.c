/* scale.c - the factors that scale a suite of records (scale.h). */
#include "isosweep/scale.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#define ISW_MAX_PERIODS 100000 /* as isw_periods_parse */

int isw_scale_method_parse(const char *name) {
  if (strcmp(name, "logls") == 0)
    return ISW_SCALE_LOGLS;
  if (strcmp(name, "pga") == 0)
    return ISW_SCALE_PGA;
  if (strcmp(name, "sat1") == 0)
    return ISW_SCALE_SAT1;
  return -1;
}

isw_scale_opts isw_scale_opts_default(void) {
  isw_scale_opts o = {.method = ISW_SCALE_LOGLS,
                      .band_lo_s = 0.1,
                      .band_hi_s = 6.0,
                      .nper = 100,
                      .log_grid = 1,
                      .t1_s = 1.0,
                      .target_pga_g = 1.0,
                      .psa = isw_psa_opts_default()};
  return o;
}

double isw_scale_logls(const double *psa_g, const double *target_g, size_t n) {
  if (n == 0)
    return NAN;
  double s = 0.0;
  for (size_t i = 0; i < n; i++) {
    if (!(psa_g[i] > 0.0) || !(target_g[i] > 0.0))
      return NAN;
    s += log(target_g[i] / psa_g[i]);
  }
  return exp(s / (double)n);
}

void isw_scale_result_free(isw_scale_result *r) {
  if (!r)
    return;
  isw_free(r->period_s);
  isw_free(r->target_g);
  isw_free(r->psa_g);
  isw_free(r->factor);
  isw_free(r->pga_g);
  isw_free(r->scaled_pga_g);
  isw_free(r->mean_scaled_g);
  isw_free(r);
}

isw_status isw_scale_suite(const isw_record *const *recs, size_t nrec,
                           const isw_target *tgt, const isw_scale_opts *o,
                           isw_scale_result **out, isw_err *err) {
  *out = NULL;
  if (nrec == 0)
    return isw_err_set(err, ISW_ERR_RANGE, "scaling: no records");
  if (o->nper < 1 || o->nper > ISW_MAX_PERIODS || !(o->band_lo_s > 0.0) ||
      !(o->band_hi_s >= o->band_lo_s) ||
      (o->nper > 1 && !(o->band_hi_s > o->band_lo_s)))
    return isw_err_set(err, ISW_ERR_RANGE,
                       "scaling: bad band %g-%g s with %zu periods",
                       o->band_lo_s, o->band_hi_s, o->nper);
  if (nrec > ((size_t)1 << 24) / o->nper)
    return isw_err_set(err, ISW_ERR_RANGE,
                       "scaling: %zu records x %zu periods is too many", nrec,
                       o->nper);
  isw_status st = ISW_OK;
  size_t np = o->nper;
  isw_scale_result *r = isw_calloc(1, sizeof *r);
  if (r) {
    r->period_s = isw_alloc(np * sizeof(double));
    r->target_g = isw_alloc(np * sizeof(double));
    r->psa_g = isw_alloc(nrec * np * sizeof(double));
    r->factor = isw_alloc(nrec * sizeof(double));
    r->pga_g = isw_alloc(nrec * sizeof(double));
    r->scaled_pga_g = isw_alloc(nrec * sizeof(double));
    r->mean_scaled_g = isw_calloc(np, sizeof(double));
  }
  if (!r || !r->period_s || !r->target_g || !r->psa_g || !r->factor ||
      !r->pga_g || !r->scaled_pga_g || !r->mean_scaled_g) {
    st = isw_err_set(err, ISW_ERR_NOMEM, "scaling: out of memory");
    goto done;
  }
  r->nrec = nrec;
  r->nper = np;
  isw_periods_fill(o->band_lo_s, o->band_hi_s, np, o->log_grid, r->period_s);
  for (size_t j = 0; j < np; j++) {
    r->target_g[j] = isw_target_sa_g(tgt, r->period_s[j]);
    if (!(r->target_g[j] > 0.0)) {
      st = isw_err_set(err, ISW_ERR_RANGE,
                       "scaling: target %s is undefined or zero at T = %g s",
                       tgt->name, r->period_s[j]);
      goto done;
    }
  }
  double sa_t1_target = NAN;
  if (o->method == ISW_SCALE_SAT1) {
    sa_t1_target = isw_target_sa_g(tgt, o->t1_s);
    if (!(o->t1_s > 0.0) || !(sa_t1_target > 0.0)) {
      st = isw_err_set(err, ISW_ERR_RANGE,
                       "scaling: target %s is undefined or zero at T1 = %g s",
                       tgt->name, o->t1_s);
      goto done;
    }
  }
  if (o->method == ISW_SCALE_PGA && !(o->target_pga_g > 0.0)) {
    st = isw_err_set(err, ISW_ERR_RANGE, "scaling: target PGA %g g must be > 0",
                     o->target_pga_g);
    goto done;
  }
  for (size_t i = 0; i < nrec; i++) {
    const isw_record *rec = recs[i];
    double *row = r->psa_g + i * np;
    st = isw_psa_record(rec, r->period_s, np, &o->psa, row, err);
    if (st != ISW_OK)
      goto done;
    r->pga_g[i] = isw_record_pga_g(rec);
    double f = NAN;
    if (o->method == ISW_SCALE_LOGLS) {
      f = isw_scale_logls(row, r->target_g, np);
    } else if (o->method == ISW_SCALE_PGA) {
      f = r->pga_g[i] > 0.0 ? o->target_pga_g / r->pga_g[i] : NAN;
    } else {
      double p1;
      st = isw_psa_record(rec, &o->t1_s, 1, &o->psa, &p1, err);
      if (st != ISW_OK)
        goto done;
      f = p1 > 0.0 ? sa_t1_target / p1 : NAN;
    }
    if (!(f > 0.0) || !isfinite(f)) {
      st = isw_err_set(
          err, ISW_ERR_RANGE,
          "scaling: %s has zero response in the band (a silent record?)",
          rec->name);
      goto done;
    }
    r->factor[i] = f;
    r->scaled_pga_g[i] = f * r->pga_g[i];
    for (size_t j = 0; j < np; j++)
      r->mean_scaled_g[j] += f * row[j];
  }
  double sum = 0.0;
  r->misfit_max_pct = -1.0;
  for (size_t j = 0; j < np; j++) {
    r->mean_scaled_g[j] /= (double)nrec;
    double dev = 100.0 * fabs(r->mean_scaled_g[j] / r->target_g[j] - 1.0);
    sum += dev;
    if (dev > r->misfit_max_pct) {
      r->misfit_max_pct = dev;
      r->worst_period_s = r->period_s[j];
    }
  }
  r->misfit_mean_pct = sum / (double)np;
done:
  if (st == ISW_OK) {
    *out = r;
    r = NULL;
  }
  isw_scale_result_free(r);
  return st;
}
