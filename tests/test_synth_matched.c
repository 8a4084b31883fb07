/* test_synth_matched.c - the spectrum-matched generator's claims, checked from outside:
 * - its band check holds at every period: on an independent 40-point log grid over 0.1-6 s
 *   (PSA computed here with isw_psa_compute, not taken from the generator's report), every
 *   record of seed 1's 20-record suite, and the suite mean, stay within the deviations the
 *   generator reports and within its tolerances;
 * - its zero-phase low-cut: the records' Fourier amplitude below 0.03 Hz is small next to
 *   0.1-1 Hz;
 * - the target beyond 6 s is constant Sd by default;
 * - the former suite (linear tail, no low-cut, matching periods only) is still generated bit
 *   for bit: its samples hash to what the generator gave before the low-cut and the dense
 *   check existed (FNV-1a 64 of the little-endian samples of synth-01..20, seed 1), and on
 *   the 40-point grid it is outside what it reports (so the grid check is not vacuous). */
#include <math.h>
#include <stdint.h>
#include <string.h>

#include "check.h"
#include "isosweep/synth.h"

#define NGRID 40
#define PI 3.14159265358979323846

/* The former generator's seed 1, count 20 suite (GB 50011 III/1, 5 %, linear tail, in-step
 * spectral peaks). */
#define LEGACY_FNV 0xe1da69106ec57d6dULL

static uint64_t fnv_suite(isw_record **r, size_t n)
{
    uint64_t h = 0xcbf29ce484222325ULL;
    for (size_t i = 0; i < n; i++)
        for (size_t k = 0; k < r[i]->npts; k++) {
            uint64_t bits;
            memcpy(&bits, &r[i]->acc_g[k], sizeof bits);
            for (int b = 0; b < 8; b++) {
                h ^= (bits >> (8 * b)) & 0xffu;
                h *= 0x100000001b3ULL;
            }
        }
    return h;
}

/* Worst record deviation and worst suite-mean deviation (%) on the 40-point grid. */
static void grid_dev(isw_record **r, size_t n, const isw_target *tgt, double zeta,
                     double *rec_worst, double *per_rec, double *mean_worst)
{
    double p[NGRID], t[NGRID], psa[NGRID], sum[NGRID] = {0};
    isw_periods_fill(0.1, 6.0, NGRID, 1, p);
    for (int j = 0; j < NGRID; j++)
        t[j] = isw_target_sa_g(tgt, p[j]);
    isw_psa_opts po = isw_psa_opts_default();
    po.zeta = zeta;
    *rec_worst = 0.0;
    for (size_t i = 0; i < n; i++) {
        CHECK(isw_psa_compute(r[i]->acc_g, r[i]->npts, r[i]->dt_s, p, NGRID, &po, psa, NULL) ==
              ISW_OK);
        per_rec[i] = 0.0;
        for (int j = 0; j < NGRID; j++) {
            double d = 100.0 * fabs(psa[j] / t[j] - 1.0);
            per_rec[i] = d > per_rec[i] ? d : per_rec[i];
            sum[j] += psa[j];
        }
        *rec_worst = per_rec[i] > *rec_worst ? per_rec[i] : *rec_worst;
    }
    *mean_worst = 0.0;
    for (int j = 0; j < NGRID; j++) {
        double d = 100.0 * fabs(sum[j] / (double)n / t[j] - 1.0);
        *mean_worst = d > *mean_worst ? d : *mean_worst;
    }
}

static double fourier_mean(const isw_record *r, double f0, double f1, int nf);

/* The records' Fourier amplitude ratio (0.002-0.03 Hz over 0.1-1 Hz): mean and worst. */
static void lowfreq_ratio(isw_record **r, size_t n, double *mean, double *worst);

/* Mean Fourier amplitude |sum a_k exp(-2 pi i f t_k)| dt over nf frequencies in [f0, f1]. */
static double fourier_mean(const isw_record *r, double f0, double f1, int nf)
{
    double s = 0.0;
    for (int q = 0; q < nf; q++) {
        double f = f0 + (f1 - f0) * (q + 0.5) / nf, re = 0.0, im = 0.0;
        for (size_t k = 0; k < r->npts; k++) {
            double ph = 2.0 * PI * f * (double)k * r->dt_s;
            re += r->acc_g[k] * cos(ph);
            im -= r->acc_g[k] * sin(ph);
        }
        s += hypot(re, im) * r->dt_s;
    }
    return s / nf;
}

static void lowfreq_ratio(isw_record **r, size_t n, double *mean, double *worst)
{
    *mean = *worst = 0.0;
    for (size_t i = 0; i < n; i++) {
        double q = fourier_mean(r[i], 0.002, 0.03, 14) / fourier_mean(r[i], 0.1, 1.0, 45);
        *worst = q > *worst ? q : *worst;
        *mean += q / (double)n;
    }
}

static void test_default_suite(void)
{
    isw_target *tgt = NULL;
    CHECK(isw_target_gb50011("III", 1, 0.05, 1.0, ISW_GB_TAIL_DEFAULT, &tgt, NULL) == ISW_OK);
    if (!tgt) return;
    CHECK(tgt->gb.tail == ISW_GB_TAIL_SD);
    isw_synth_opts o = isw_synth_opts_default();
    CHECK(o.count == 20 && o.seed == 1 && o.lowcut_hz == 0.05 && o.check_n >= NGRID);
    isw_record **r = NULL;
    isw_synth_report *rep = NULL;
    isw_err err = {0};
    isw_status st = isw_synth_suite(tgt, &o, &r, &rep, &err);
    CHECK(st == ISW_OK);
    if (st != ISW_OK) {
        fprintf(stderr, "synth: %s\n", err.msg);
        isw_target_free(tgt);
        return;
    }
    double per[20], worst, mean;
    grid_dev(r, o.count, tgt, o.zeta, &worst, per, &mean);
    fprintf(stderr,
            "matched: reported worst record %.2f %%, suite mean %.2f %%; on the independent "
            "40-point grid %.2f %% and %.2f %%\n",
            rep->record_worst_pct, rep->mean_worst_pct, worst, mean);
    const double eps = 1e-9;
    for (size_t i = 0; i < o.count; i++) {
        if (per[i] > rep->worst_pct[i] + eps)
            fprintf(stderr, "%s: %.3f %% on the grid, %.3f %% reported\n", r[i]->name, per[i],
                    rep->worst_pct[i]);
        CHECK(per[i] <= rep->worst_pct[i] + eps);
        CHECK(per[i] <= 100.0 * o.tol_record);
    }
    CHECK(worst <= rep->record_worst_pct + eps);
    CHECK(mean <= rep->mean_worst_pct + eps && mean <= 100.0 * o.tol_mean);

    /* Between the check periods the spectrum can dip (V-shaped minima); the report's dip
     * search must find at least what a fine independent scan (2000 log periods) finds. */
    {
        enum { NF = 2000 };
        static double p[NF], psa[NF];
        isw_periods_fill(0.1, 6.0, NF, 1, p);
        isw_psa_opts po = isw_psa_opts_default();
        po.zeta = o.zeta;
        double fine = 0.0;
        for (size_t i = 0; i < o.count; i++) {
            CHECK(isw_psa_compute(r[i]->acc_g, r[i]->npts, r[i]->dt_s, p, NF, &po, psa, NULL) ==
                  ISW_OK);
            double w = 0.0;
            for (int j = 0; j < NF; j++) {
                double d = 100.0 * fabs(psa[j] / isw_target_sa_g(tgt, p[j]) - 1.0);
                w = d > w ? d : w;
            }
            if (w > rep->dip_pct[i] + 0.05)
                fprintf(stderr, "%s: %.3f %% on 2000 periods, dip search %.3f %%, grid %.3f %%\n",
                        r[i]->name, w, rep->dip_pct[i], rep->worst_pct[i]);
            CHECK(w <= rep->dip_pct[i] + 0.05);
            CHECK(rep->dip_pct[i] >= rep->worst_pct[i]);
            fine = w > fine ? w : fine;
        }
        fprintf(stderr, "matched: on 2000 periods %.2f %%; the report's dip search %.2f %%\n", fine,
                rep->record_dip_pct);
    }

    /* the low-cut: little below 0.03 Hz next to 0.1-1 Hz (each record, and the worst) */
    double rsum, rmax;
    lowfreq_ratio(r, o.count, &rsum, &rmax);
    fprintf(stderr,
            "matched: Fourier amplitude 0-0.03 Hz / 0.1-1 Hz: mean %.4f, worst record %.4f\n", rsum,
            rmax);
    CHECK(rsum < 0.05 && rmax < 0.15);
    isw_synth_free_suite(r, o.count);
    isw_synth_report_free(rep);
    isw_target_free(tgt);
}

static void test_former_suite(void)
{
    isw_target *tgt = NULL;
    CHECK(isw_target_gb50011("III", 1, 0.05, 1.0, ISW_GB_TAIL_LINEAR, &tgt, NULL) == ISW_OK);
    if (!tgt) return;
    isw_synth_opts o = isw_synth_opts_default();
    o.lowcut_hz = 0.0;
    o.check_n = 0;
    o.peak = ISW_PEAK_INSTEP; /* the former spectra took the in-step maximum */
    isw_record **r = NULL;
    isw_synth_report *rep = NULL;
    CHECK(isw_synth_suite(tgt, &o, &r, &rep, NULL) == ISW_OK);
    if (r && rep) {
        uint64_t h = fnv_suite(r, o.count);
        fprintf(stderr, "former suite: FNV-1a %016llx (expected %016llx)\n", (unsigned long long)h,
                (unsigned long long)LEGACY_FNV);
        CHECK(h == LEGACY_FNV);
        double per[20], worst, mean;
        grid_dev(r, o.count, tgt, o.zeta, &worst, per, &mean);
        fprintf(stderr, "former suite: reported worst %.2f %%, on the 40-point grid %.2f %%\n",
                rep->record_worst_pct, worst);
        CHECK(worst > rep->record_worst_pct + 1.0); /* 12.4 % vs 9.9 % */
        double rsum, rmax;
        lowfreq_ratio(r, o.count, &rsum, &rmax);
        fprintf(stderr,
                "former suite: Fourier amplitude 0-0.03 Hz / 0.1-1 Hz: mean %.4f, worst "
                "record %.4f\n",
                rsum, rmax);
    }
    isw_synth_free_suite(r, o.count);
    isw_synth_report_free(rep);
    isw_target_free(tgt);
}

static void test_bad_options(void)
{
    isw_target *tgt = NULL;
    CHECK(isw_target_gb50011("III", 1, 0.05, 1.0, ISW_GB_TAIL_DEFAULT, &tgt, NULL) == ISW_OK);
    isw_synth_opts o = isw_synth_opts_default();
    isw_record **r = NULL;
    isw_err err = {0};
    o.lowcut_hz = -0.1;
    CHECK(isw_synth_suite(tgt, &o, &r, NULL, &err) == ISW_ERR_RANGE && !r);
    CHECK_STR_CONTAINS(err.msg, "low-cut -0.1 Hz");
    o = isw_synth_opts_default();
    o.check_n = 1;
    CHECK(isw_synth_suite(tgt, &o, &r, NULL, &err) == ISW_ERR_RANGE && !r);
    CHECK_STR_CONTAINS(err.msg, "1 check periods");
    isw_target_free(tgt);
}

int main(void)
{
    test_bad_options();
    test_default_suite();
    test_former_suite();
    return check_report("synth_matched");
}
