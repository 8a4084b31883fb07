/* test_gmstats.c - the ground-motion statistics of gmstats.h on closed-form signals (a cosine's
 * PGV/PGA and PGD/PGA, a constant's D5-95, the baseline correction's zero end state, Sd as
 * PSA/omega^2, the type-7 quantile), and the FEMA P695 suite figures of fema_gmstats.h
 * recomputed from the shared folder when it is present (that part says skipped otherwise). */
#include <stdlib.h>
#include <sys/stat.h>

#include "check.h"
#include "fema_gmstats.h"
#include "isosweep/gmstats.h"
#include "isosweep/reclib.h"
#include "isosweep/units.h"

static const double PI = 3.14159265358979323846;

static void closed_forms(void)
{
    /* a = cos(w t) over 10 full cycles from rest: v = sin(w t) / w, d = (1 - cos(w t)) / w^2,
     * both end at zero, so the baseline correction changes nothing and PGV/PGA = g P / (2 pi),
     * PGD/PGA = 2 g / w^2 (peaks fall on samples: P / 4 is a whole number of steps). */
    double p = 1.0, dt = 0.001, w = 2.0 * PI / p;
    size_t n = 10000 + 1;
    double *a = malloc(n * sizeof *a);
    for (size_t i = 0; i < n; i++)
        a[i] = cos(w * (double)i * dt);
    isw_gm_stats s;
    isw_err err = {0};
    CHECK(isw_gm_stats_compute(a, n, dt, ISW_G_MPS2, &s, &err) == ISW_OK);
    CHECK_REL(s.pga_g, 1.0, 1e-12);
    CHECK_REL(s.pgv_mps / s.pga_g, ISW_G_MPS2 * p / (2.0 * PI), 1e-5);
    CHECK_REL(s.pgd_m / s.pga_g, 2.0 * ISW_G_MPS2 / (w * w), 1e-5);

    /* a = sin(w t): from rest it drifts (v has mean 1/w, d grows); the correction brings the
     * end velocity and displacement to zero up to rounding */
    for (size_t i = 0; i < n; i++)
        a[i] = sin(w * (double)i * dt);
    double v0, d0, v1, d1;
    isw_gm_end_state(a, n, dt, &v0, &d0);
    CHECK(d0 > 1.0); /* 10 cycles x P / (2 pi) of drift: the case is not trivial */
    isw_gm_baseline(a, n, dt);
    isw_gm_end_state(a, n, dt, &v1, &d1);
    CHECK(fabs(v1) < 1e-12);
    CHECK(fabs(d1) < 1e-11);

    /* a constant: the Arias integral grows linearly, D5-95 = 0.9 of the duration */
    for (size_t i = 0; i < n; i++)
        a[i] = 0.3;
    CHECK(isw_gm_stats_compute(a, n, dt, ISW_G_MPS2, &s, &err) == ISW_OK);
    CHECK_REL(s.d5_95_s, 0.9 * (double)(n - 1) * dt, 1e-9);

    /* Sd = PSA / omega^2 at 5 % of the record as given */
    for (size_t i = 0; i < n; i++)
        a[i] = sin(2.0 * PI * (double)i * dt / 4.0) * exp(-0.1 * (double)i * dt);
    CHECK(isw_gm_stats_compute(a, n, dt, ISW_G_MPS2, &s, &err) == ISW_OK);
    isw_psa_opts po = isw_psa_opts_default();
    double psa[ISW_GM_NSD];
    CHECK(isw_psa_compute(a, n, dt, isw_gm_sd_period_s, ISW_GM_NSD, &po, psa, &err) == ISW_OK);
    for (int k = 0; k < ISW_GM_NSD; k++) {
        double wk = 2.0 * PI / isw_gm_sd_period_s[k];
        CHECK_REL(s.sd_m[k], psa[k] * ISW_G_MPS2 / (wk * wk), 1e-14);
    }
    CHECK(isw_gm_sd_period_s[0] == 1.0 && isw_gm_sd_period_s[4] == 15.0);

    a[5] = NAN;
    CHECK(isw_gm_stats_compute(a, n, dt, ISW_G_MPS2, &s, &err) == ISW_ERR_RANGE);
    free(a);

    /* type-7 quantiles: position p (n - 1) between order statistics */
    double x[5] = {5, 1, 4, 2, 3}, work[5];
    CHECK_NEAR(isw_gm_quantile(x, 5, 0.5, work), 3.0, 1e-15);
    CHECK_NEAR(isw_gm_quantile(x, 5, 0.16, work), 1.64, 1e-14);
    CHECK_NEAR(isw_gm_quantile(x, 5, 0.84, work), 4.36, 1e-14);
    CHECK_NEAR(isw_gm_quantile(x, 4, 0.5, work), 3.0, 1e-15); /* {5,1,4,2}: (2+4)/2 */
    CHECK(isnan(isw_gm_quantile(x, 0, 0.5, work)));
}

static void fema(void)
{
    const char *shared = getenv("ISW_SHARED_DIR");
    char dir[2048];
    snprintf(dir, sizeof dir, "%s/ground-motions/fema-p695-far-field", shared ? shared : "");
    struct stat sb;
    if (!shared || stat(dir, &sb) != 0) {
        printf("gmstats: FEMA part skipped: %s not found\n", dir);
        return;
    }
    isw_record **recs = NULL;
    size_t n = 0;
    isw_err err = {0};
    isw_target *tgt = NULL;
    CHECK(isw_records_load(dir, NULL, &recs, &n, &err) == ISW_OK);
    CHECK(n == FEMA_NREC);
    CHECK(isw_target_gb50011("III", 1, 0.05, 1.0, ISW_GB_TAIL_LINEAR, &tgt, &err) == ISW_OK);
    isw_scale_opts so = isw_scale_opts_default();
    isw_gm_summary sm;
    CHECK(isw_gm_summarise((const isw_record *const *)recs, n, tgt, &so, ISW_G_MPS2, &sm, &err) ==
          ISW_OK);
    /* the constants carry 6 digits; 2e-3 leaves room for a change of the PSA peak rule */
    const double rel = 2e-3;
    const isw_gm_range *got[3] = {&sm.pgv_pga, &sm.pgd_pga, &sm.d5_95_s};
    const double *want[3] = {fema_pgv_pga, fema_pgd_pga, fema_d5_95};
    for (int q = 0; q < 3; q++) {
        CHECK_REL(got[q]->med, want[q][0], rel);
        CHECK_REL(got[q]->p16, want[q][1], rel);
        CHECK_REL(got[q]->p84, want[q][2], rel);
    }
    for (int k = 0; k < 4; k++) {
        CHECK_REL(sm.sd_ratio[k + 1].med, fema_sd_ratio[k][0], rel);
        CHECK_REL(sm.sd_ratio[k + 1].p16, fema_sd_ratio[k][1], rel);
        CHECK_REL(sm.sd_ratio[k + 1].p84, fema_sd_ratio[k][2], rel);
    }
    for (int k = 0; k < 5; k++) {
        CHECK_REL(sm.sd_m[k].med, fema_sd_m[k][0], rel);
        CHECK_REL(sm.sd_m[k].p16, fema_sd_m[k][1], rel);
        CHECK_REL(sm.sd_m[k].p84, fema_sd_m[k][2], rel);
    }
    CHECK_REL(sm.misfit_log, fema_misfit_log, rel);
    printf("gmstats: FEMA medians PGV/PGA %.3f (m/s)/g, PGD/PGA %.3f m/g, D5-95 %.2f s, "
           "Sd(6 s) %.3f m, Sd(15 s) %.3f m, log misfit %.3f\n",
           sm.pgv_pga.med, sm.pgd_pga.med, sm.d5_95_s.med, sm.sd_m[2].med, sm.sd_m[4].med,
           sm.misfit_log);
    isw_target_free(tgt);
    isw_records_free(recs, n);
}

int main(void)
{
    closed_forms();
    fema();
    return check_report("gmstats");
}
