/* test_stoch.c - the Boore (2003) stochastic generator of stochastic.h: the source constants
 * (Hanks-Kanamori moment, Brune corner frequency, the spectrum's low-frequency level), the
 * zero-phase low-cut (its gain, a symmetric pulse staying symmetric), the suite's determinism and
 * independence of count, each record's checks, and the default suite's figures against the FEMA
 * P695 records (fema_gmstats.h): for count 20, seed 1, the medians of PGV/PGA, PGD/PGA, D5-95
 * and Sd(T)/Sd(1 s) at 4, 6, 10, 15 s inside the FEMA 16-84 % ranges and the suite-mean log
 * misfit over 0.1-6 s no larger than the FEMA records'. */
#include "check.h"
#include "fema_gmstats.h"
#include "isosweep/gmstats.h"
#include "isosweep/reclib.h"
#include "isosweep/stochastic.h"
#include "isosweep/synth.h"
#include "isosweep/units.h"

static const double PI = 3.14159265358979323846;

static void source(void)
{
    /* M0 = 10^(1.5 M + 16.05) dyne-cm; fc = 4.906e6 beta (dsigma / M0)^(1/3) */
    CHECK_REL(isw_stoch_m0_dyncm(6.0), 1.1220184543019653e25, 1e-12);
    CHECK_REL(isw_stoch_m0_dyncm(7.0), 3.5481338923357603e26, 1e-12);
    /* M 7, 100 bar, 3.5 km/s: 4.906e6 * 3.5 * (100 / 3.548e26)^(1/3) = 0.1126 Hz */
    double fc = isw_stoch_fc_hz(3.5, 100.0, isw_stoch_m0_dyncm(7.0));
    CHECK_REL(fc, 4.906e6 * 3.5 * pow(100.0 / 3.5481338923357603e26, 1.0 / 3.0), 1e-12);
    CHECK_NEAR(fc, 0.1126, 5e-4);
    /* one magnitude unit lowers fc by 10^(-0.5) */
    CHECK_REL(isw_stoch_fc_hz(3.5, 100.0, isw_stoch_m0_dyncm(6.0)) / fc, pow(10.0, 0.5), 1e-12);

    /* The spectrum far below fc: C M0 (2 pi f)^2 Z(R) exp(-pi f R / (Q beta)) G exp(-pi kappa f)
     * with C = 0.55 (1/sqrt 2) 2 / (4 pi rho beta^3 R0) in cgs (beta cm/s, R0 = 1 km). */
    isw_stoch_opts o = isw_stoch_opts_default();
    double m = 7.0, rjb = 20.0, f = 0.002;
    double h = pow(10.0, -0.05 + 0.15 * m), r = sqrt(rjb * rjb + h * h);
    double c = 0.55 * (1.0 / sqrt(2.0)) * 2.0 / (4.0 * PI * 2.8 * pow(3.5e5, 3.0) * 1e5);
    double src = c * isw_stoch_m0_dyncm(m) * pow(2.0 * PI * f, 2.0);
    src /= 1.0 + pow(f / isw_stoch_fc_hz(3.5, 100.0, isw_stoch_m0_dyncm(m)), 2.0);
    double want = src / r * exp(-PI * f * r / (180.0 * pow(f, 0.45) * 3.5)) *
                  isw_stoch_site_amp(&o, f) * exp(-PI * 0.065 * f);
    CHECK_REL(isw_stoch_fas(&o, m, rjb, f), want, 1e-9);
    CHECK(isw_stoch_fas(&o, m, rjb, 0.0) == 0.0);
    /* the soft-soil site: no amplification at long periods, growing to a few at 1-10 Hz */
    CHECK_NEAR(isw_stoch_site_amp(&o, 0.01), 1.0, 0.1);
    double g1 = isw_stoch_site_amp(&o, 1.0), g5 = isw_stoch_site_amp(&o, 5.0);
    CHECK(g1 > 1.5 && g1 < g5 && g5 < 6.5);
    printf("stoch: M7 fc %.4f Hz; site amplification %.2f at 0.1 Hz, %.2f at 1 Hz, %.2f at 5 Hz\n",
           fc, isw_stoch_site_amp(&o, 0.1), g1, g5);
}

static void lowcut(void)
{
    CHECK_NEAR(isw_stoch_lowcut_gain(0.05, 0.05, 4), 0.5, 1e-15);
    CHECK_REL(isw_stoch_lowcut_gain(0.1, 0.05, 4), 1.0 / (1.0 + pow(0.5, 8.0)), 1e-14);
    CHECK(isw_stoch_lowcut_gain(0.0, 0.05, 4) == 0.0);
    /* a symmetric pulse stays symmetric about its centre (zero phase), loses its mean */
    size_t n = 4001, cidx = 2000;
    double dt = 0.01, *x = malloc(n * sizeof *x);
    for (size_t i = 0; i < n; i++) {
        double t = ((double)i - (double)cidx) * dt;
        x[i] = exp(-t * t / (2.0 * 0.5 * 0.5)); /* 0.5 s Gaussian: mostly below 1 Hz */
    }
    double sum0 = 0.0, sum1 = 0.0, asym = 0.0, peak = 0.0;
    for (size_t i = 0; i < n; i++)
        sum0 += x[i];
    isw_err err = {0};
    CHECK(isw_stoch_lowcut(x, n, dt, 0.05, 4, &err) == ISW_OK);
    for (size_t i = 0; i < n; i++) {
        sum1 += x[i];
        peak = fabs(x[i]) > peak ? fabs(x[i]) : peak;
    }
    for (size_t k = 1; k <= cidx; k++)
        asym = fmax(asym, fabs(x[cidx + k] - x[cidx - k]));
    CHECK(asym < 1e-12 * peak);
    CHECK(fabs(sum1) < 0.2 * fabs(sum0)); /* the DC bin is gone; what is left lies outside */
    CHECK(isw_stoch_lowcut(x, 1, dt, 0.05, 4, &err) == ISW_ERR_RANGE);
    free(x);
}

static void suite(void)
{
    isw_stoch_opts o = isw_stoch_opts_default();
    isw_record **a = NULL, **b = NULL, **c = NULL;
    isw_stoch_event *ev = NULL;
    isw_err err = {0};
    CHECK(isw_stoch_suite(&o, &a, &ev, &err) == ISW_OK);
    CHECK(isw_stoch_suite(&o, &b, NULL, &err) == ISW_OK);
    isw_stoch_opts o3 = o;
    o3.count = 3;
    CHECK(isw_stoch_suite(&o3, &c, NULL, &err) == ISW_OK);
    if (!a || !b || !c) {
        fprintf(stderr, "  %s\n", err.msg);
        return;
    }
    for (size_t i = 0; i < o.count; i++) {
        CHECK(isw_record_hash(a[i]) == isw_record_hash(b[i]));
        if (i < 3) CHECK(isw_record_hash(a[i]) == isw_record_hash(c[i])); /* count-free */
        CHECK(ev[i].m >= 6.5 && ev[i].m <= 7.6);
        CHECK(ev[i].rjb_km >= 10.0 && ev[i].rjb_km <= 30.0);
        double v, d;
        isw_gm_end_state(a[i]->acc_g, a[i]->npts, a[i]->dt_s, &v, &d);
        isw_gm_stats s;
        CHECK(isw_gm_stats_compute(a[i]->acc_g, a[i]->npts, a[i]->dt_s, ISW_G_MPS2, &s, &err) ==
              ISW_OK);
        CHECK(fabs(v) * ISW_G_MPS2 <= 1e-6 * s.pgv_mps);
        CHECK(fabs(d) * ISW_G_MPS2 <= 1e-6 * s.pgd_m);
        for (size_t k = 0; k < a[i]->npts; k++) /* rounded to 2^-32 g */
            if (a[i]->acc_g[k] * 4294967296.0 != nearbyint(a[i]->acc_g[k] * 4294967296.0)) {
                CHECK(!"sample not a multiple of 2^-32 g");
                break;
            }
        CHECK(strncmp(a[i]->source, "synth:model=boore03,seed=1,count=", 33) == 0);
    }
    CHECK_STR_CONTAINS(a[11]->source, "synth:model=boore03,seed=1,count=20:11");
    o3.seed = 2;
    isw_synth_free_suite(c, 3);
    c = NULL;
    CHECK(isw_stoch_suite(&o3, &c, NULL, &err) == ISW_OK);
    if (c) CHECK(isw_record_hash(a[0]) != isw_record_hash(c[0]));

    /* the FEMA comparison (the figures of fema_gmstats.h) */
    isw_target *tgt = NULL;
    CHECK(isw_target_gb50011("III", 1, 0.05, 1.0, ISW_GB_TAIL_LINEAR, &tgt, &err) == ISW_OK);
    isw_scale_opts so = isw_scale_opts_default();
    isw_gm_summary sm;
    CHECK(isw_gm_summarise((const isw_record *const *)a, o.count, tgt, &so, ISW_G_MPS2, &sm,
                           &err) == ISW_OK);
    const double *fema[7] = {fema_pgv_pga,     fema_pgd_pga,     fema_d5_95,      fema_sd_ratio[0],
                             fema_sd_ratio[1], fema_sd_ratio[2], fema_sd_ratio[3]};
    const double got[7] = {sm.pgv_pga.med,     sm.pgd_pga.med,     sm.d5_95_s.med,
                           sm.sd_ratio[1].med, sm.sd_ratio[2].med, sm.sd_ratio[3].med,
                           sm.sd_ratio[4].med};
    const char *what[7] = {"PGV/PGA", "PGD/PGA",  "D5-95",   "Sd4/Sd1",
                           "Sd6/Sd1", "Sd10/Sd1", "Sd15/Sd1"};
    for (int q = 0; q < 7; q++) {
        int in = got[q] >= fema[q][1] && got[q] <= fema[q][2];
        CHECK(in);
        printf("stoch: median %-8s %.3f (FEMA %.3f, 16-84 %% %.3f-%.3f)%s\n", what[q], got[q],
               fema[q][0], fema[q][1], fema[q][2], in ? "" : " OUTSIDE");
    }
    CHECK(sm.misfit_log <= fema_misfit_log);
    printf("stoch: suite-mean log misfit %.3f (FEMA %.3f)\n", sm.misfit_log, fema_misfit_log);
    isw_target_free(tgt);
    isw_synth_free_suite(a, o.count);
    isw_synth_free_suite(b, o.count);
    isw_synth_free_suite(c, 3);
    isw_free(ev);

    o.count = 0;
    CHECK(isw_stoch_suite(&o, &a, NULL, &err) == ISW_ERR_RANGE);
    o = isw_stoch_opts_default();
    o.vs30_mps = 50.0;
    CHECK(isw_stoch_suite(&o, &a, NULL, &err) == ISW_ERR_RANGE);
}

int main(void)
{
    source();
    lowcut();
    suite();
    return check_report("stoch");
}
