/* test_frag.c - lognormal fragility fits: known theta and beta recovered from binomial samples
 * of a known lognormal (200 records tight, 20 records as in Baker 2015 loose), exact data, the
 * degenerate cases and their flags, the optimum against perturbed points and against an
 * independent Nelder-Mead search, strided input, and the input errors. */
#include <gsl/gsl_multimin.h>
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <time.h>

#include "check.h"
#include "isosweep/frag.h"

#define NLEV 20

static double levels[NLEV];

static double phi_cdf(double z)
{
    return 0.5 * erfc(-z * M_SQRT1_2);
}

static void sample(gsl_rng *rng, double theta, double beta, unsigned n, uint32_t *k)
{
    for (int l = 0; l < NLEV; l++)
        k[l] = gsl_ran_binomial(rng, phi_cdf(log(levels[l] / theta) / beta), n);
}

static void test_tight(gsl_rng *rng)
{
    /* 200 records: the standard errors of ln theta and beta are about 0.02: allow 4 sigma. */
    const double theta = 0.42, beta = 0.45;
    for (int rep = 0; rep < 5; rep++) {
        uint32_t k[NLEV];
        sample(rng, theta, beta, 200, k);
        isw_frag f;
        isw_err err = {0};
        CHECK(isw_frag_fit(levels, k, 1, NLEV, 200, &f, &err) == ISW_OK);
        CHECK_NEAR(log(f.theta_g / theta), 0.0, 0.08);
        CHECK_NEAR(f.beta / beta, 1.0, 0.15);
        CHECK(!(f.flags & ~(unsigned)ISW_FRAG_NONMONO)); /* binomial noise may dip */
        CHECK(f.iterations > 0 && f.iterations < 100);
    }
}

static void test_loose(gsl_rng *rng)
{
    /* 20 records as in the paper: each fit is rough, the estimator is nearly unbiased. */
    const double theta = 0.6, beta = 0.35;
    const int reps = 200;
    double sum_lt = 0, sum_b = 0;
    int within = 0, ok = 0;
    for (int rep = 0; rep < reps; rep++) {
        uint32_t k[NLEV];
        sample(rng, theta, beta, 20, k);
        isw_frag f;
        if (isw_frag_fit(levels, k, 1, NLEV, 20, &f, NULL) != ISW_OK || !isfinite(f.beta)) continue;
        ok++;
        sum_lt += log(f.theta_g / theta);
        sum_b += f.beta;
        within += fabs(log(f.theta_g / theta)) < 0.15 && fabs(f.beta / beta - 1) < 0.5;
    }
    CHECK(ok >= reps - 5); /* a separable sample is possible but rare */
    CHECK_NEAR(sum_lt / ok, 0.0, 0.02);
    CHECK_NEAR(sum_b / ok / beta, 1.0, 0.1);
    CHECK(within >= 0.9 * ok);
}

static void test_exact(void)
{
    /* Counts that are the rounded probabilities of a million records: the fit must land on the
     * generating values to the rounding. */
    const unsigned n = 1000000;
    uint32_t k[NLEV];
    for (int l = 0; l < NLEV; l++)
        k[l] = (uint32_t)lround(n * phi_cdf(log(levels[l] / 0.33) / 0.6));
    isw_frag f;
    CHECK(isw_frag_fit(levels, k, 1, NLEV, n, &f, NULL) == ISW_OK);
    CHECK_REL(f.theta_g, 0.33, 1e-4);
    CHECK_REL(f.beta, 0.6, 1e-4);
    CHECK(f.flags == 0);
}

static void test_many_levels(void)
{
    /* More levels than the fit's stack cache of ln x (256): the slow path gives the same fit. */
    enum { L = 300 };
    static double x[L];
    static uint32_t k[L];
    for (int l = 0; l < L; l++) {
        x[l] = 0.004 * (l + 1);
        k[l] = (uint32_t)lround(1000 * phi_cdf(log(x[l] / 0.45) / 0.5));
    }
    isw_frag a, b;
    CHECK(isw_frag_fit(x, k, 1, L, 1000, &a, NULL) == ISW_OK);
    CHECK(isw_frag_fit(x, k, 1, 256, 1000, &b, NULL) == ISW_OK);
    CHECK_REL(a.theta_g, 0.45, 2e-3);
    CHECK_REL(a.beta, 0.5, 5e-3);
    CHECK_REL(a.theta_g, b.theta_g, 5e-3);
}

/* The log-likelihood at the optimum is not below any perturbed point, and an independent
 * derivative-free search (GSL Nelder-Mead on ln theta, ln beta) finds the same optimum. */
typedef struct nmdata {
    const uint32_t *k;
    unsigned n;
} nmdata;
static double nm_f(const gsl_vector *v, void *p)
{
    const nmdata *d = p;
    return -isw_frag_loglik(levels, d->k, 1, NLEV, d->n, exp(gsl_vector_get(v, 0)),
                            exp(gsl_vector_get(v, 1)));
}

static void test_optimum(gsl_rng *rng)
{
    uint32_t k[NLEV];
    sample(rng, 0.5, 0.5, 20, k);
    isw_frag f;
    CHECK(isw_frag_fit(levels, k, 1, NLEV, 20, &f, NULL) == ISW_OK);
    CHECK(isfinite(f.theta_g) && isfinite(f.beta));
    CHECK_NEAR(f.loglik, isw_frag_loglik(levels, k, 1, NLEV, 20, f.theta_g, f.beta), 1e-12);
    static const double d[] = {-0.1, -0.01, -1e-4, 0, 1e-4, 0.01, 0.1};
    int worse = 0, total = 0;
    for (size_t i = 0; i < 7; i++)
        for (size_t j = 0; j < 7; j++) {
            if (d[i] == 0 && d[j] == 0) continue;
            double ll = isw_frag_loglik(levels, k, 1, NLEV, 20, f.theta_g * (1 + d[i]),
                                        f.beta * (1 + d[j]));
            total++;
            worse += ll <= f.loglik + 1e-12;
        }
    CHECK(worse == total);

    nmdata nd = {k, 20};
    gsl_multimin_function fn = {nm_f, 2, &nd};
    gsl_vector *x = gsl_vector_alloc(2), *step = gsl_vector_alloc(2);
    gsl_vector_set(x, 0, log(0.3));
    gsl_vector_set(x, 1, log(0.3));
    gsl_vector_set_all(step, 0.3);
    gsl_multimin_fminimizer *nm =
        gsl_multimin_fminimizer_alloc(gsl_multimin_fminimizer_nmsimplex2, 2);
    gsl_multimin_fminimizer_set(nm, &fn, x, step);
    for (int it = 0; it < 2000; it++) {
        gsl_multimin_fminimizer_iterate(nm);
        if (gsl_multimin_test_size(gsl_multimin_fminimizer_size(nm), 1e-10) == GSL_SUCCESS) break;
    }
    CHECK_REL(exp(gsl_vector_get(nm->x, 0)), f.theta_g, 1e-5);
    CHECK_REL(exp(gsl_vector_get(nm->x, 1)), f.beta, 1e-5);
    CHECK(-nm->fval <= f.loglik + 1e-9);
    gsl_multimin_fminimizer_free(nm);
    gsl_vector_free(x);
    gsl_vector_free(step);
}

static void test_degenerate(void)
{
    uint32_t k[NLEV];
    isw_frag f;
    isw_err err = {0};
    char buf[128];

    memset(k, 0, sizeof k); /* never */
    CHECK(isw_frag_fit(levels, k, 1, NLEV, 20, &f, &err) == ISW_OK);
    CHECK(f.flags == ISW_FRAG_NEVER && isnan(f.theta_g) && isnan(f.beta) && f.loglik == 0);
    CHECK(isw_frag_prob(&f, 0.5) == 0.0);

    for (int l = 0; l < NLEV; l++) /* always */
        k[l] = 20;
    CHECK(isw_frag_fit(levels, k, 1, NLEV, 20, &f, &err) == ISW_OK);
    CHECK(f.flags == ISW_FRAG_ALWAYS && isnan(f.theta_g) && isnan(f.beta) && f.loglik == 0);
    CHECK(isw_frag_prob(&f, 0.01) == 1.0);

    for (int l = 0; l < NLEV; l++) /* a clean step between levels 7 and 8 (0.40, 0.45 g) */
        k[l] = l < 8 ? 0 : 20;
    CHECK(isw_frag_fit(levels, k, 1, NLEV, 20, &f, &err) == ISW_OK);
    CHECK(f.flags == ISW_FRAG_STEP && isnan(f.beta));
    CHECK_REL(f.theta_g, sqrt(0.40 * 0.45), 1e-12);
    CHECK(f.theta_g > 0.40 && f.theta_g < 0.45);
    CHECK(f.loglik == 0);
    CHECK(isw_frag_prob(&f, 0.40) == 0.0 && isw_frag_prob(&f, 0.45) == 1.0);
    isw_frag_flags_str(f.flags, buf, sizeof buf);
    CHECK_STR_CONTAINS(buf, "step");

    k[8] = 7; /* one partial level between the zeros and the ones: still separable */
    CHECK(isw_frag_fit(levels, k, 1, NLEV, 20, &f, &err) == ISW_OK);
    CHECK(f.flags == ISW_FRAG_STEP && isnan(f.beta));
    CHECK_REL(f.theta_g, 0.45, 1e-12);
    CHECK_NEAR(f.loglik, log(77520.0) + 7 * log(7 / 20.0) + 13 * log(13 / 20.0), 1e-9);

    /* Overlap at two levels: identifiable (a sharp but finite beta). */
    k[7] = 2;
    CHECK(isw_frag_fit(levels, k, 1, NLEV, 20, &f, &err) == ISW_OK);
    CHECK(f.flags == 0 && isfinite(f.beta) && f.beta > 0 && f.beta < 0.2);
    CHECK(f.theta_g > 0.40 && f.theta_g < 0.50);

    /* Non-monotone: fitted and flagged. */
    for (int l = 0; l < NLEV; l++)
        k[l] = (uint32_t)lround(20 * phi_cdf(log(levels[l] / 0.5) / 0.4));
    uint32_t t = k[10];
    k[10] = k[11];
    k[11] = t;
    CHECK(k[10] > k[11]);
    CHECK(isw_frag_fit(levels, k, 1, NLEV, 20, &f, &err) == ISW_OK);
    CHECK(f.flags == ISW_FRAG_NONMONO);
    CHECK(isfinite(f.theta_g) && isfinite(f.beta));
    CHECK_NEAR(log(f.theta_g / 0.5), 0, 0.1);
    isw_frag_flags_str(f.flags, buf, sizeof buf);
    CHECK(strcmp(buf, "nonmonotone") == 0);

    /* Falling data (exceedance only at low levels), separable and not. */
    for (int l = 0; l < NLEV; l++)
        k[l] = l < 5 ? 20 : 0;
    CHECK(isw_frag_fit(levels, k, 1, NLEV, 20, &f, &err) == ISW_OK);
    CHECK((f.flags & ISW_FRAG_DECREASING) && isnan(f.theta_g) && isnan(f.beta));
    CHECK(isnan(isw_frag_prob(&f, 0.3)));
    for (int l = 0; l < NLEV; l++)
        k[l] = (uint32_t)(20 - l);
    CHECK(isw_frag_fit(levels, k, 1, NLEV, 20, &f, &err) == ISW_OK);
    CHECK((f.flags & ISW_FRAG_DECREASING) && (f.flags & ISW_FRAG_NONMONO));
    CHECK(isnan(f.theta_g) && isfinite(f.loglik));

    /* theta beyond the levels: only the top level has exceedances. */
    memset(k, 0, sizeof k);
    k[NLEV - 1] = 1;
    k[NLEV - 2] = 1;
    k[NLEV - 3] = 0;
    k[NLEV - 5] = 1;
    CHECK(isw_frag_fit(levels, k, 1, NLEV, 20, &f, &err) == ISW_OK);
    CHECK((f.flags & ISW_FRAG_EXTRAP) && f.theta_g > 1.0);

    /* Nothing to fit. */
    CHECK(isw_frag_fit(levels, k, 1, NLEV, 0, &f, &err) == ISW_OK);
    CHECK(f.flags == ISW_FRAG_NODATA && isnan(f.theta_g) && isnan(f.loglik));
    CHECK(isw_frag_fit(levels, k, 1, 0, 20, &f, &err) == ISW_OK && f.flags == ISW_FRAG_NODATA);

    /* A single level: one partial count is the step limit. */
    uint32_t one = 3;
    double x1 = 0.7;
    CHECK(isw_frag_fit(&x1, &one, 1, 1, 20, &f, &err) == ISW_OK);
    CHECK(f.flags == ISW_FRAG_STEP && f.theta_g == 0.7 && isnan(f.beta));
}

static void test_errors(void)
{
    uint32_t k[3] = {0, 5, 21};
    double x[3] = {0.1, 0.2, 0.3};
    isw_frag f;
    isw_err err = {0};
    CHECK(isw_frag_fit(x, k, 1, 3, 20, &f, &err) == ISW_ERR_RANGE);
    CHECK_STR_CONTAINS(err.msg, "level 2: 21 exceedances of 20 records");
    CHECK(isnan(f.theta_g));
    k[2] = 20;
    x[1] = 0.0;
    CHECK(isw_frag_fit(x, k, 1, 3, 20, &f, &err) == ISW_ERR_RANGE);
    CHECK_STR_CONTAINS(err.msg, "level 1 is 0 g");
    x[1] = 0.35;
    CHECK(isw_frag_fit(x, k, 1, 3, 20, &f, &err) == ISW_ERR_RANGE);
    CHECK_STR_CONTAINS(err.msg, "levels must increase");
    CHECK(isw_frag_flag_key(ISW_FRAG_STEP) && !strcmp(isw_frag_flag_key(ISW_FRAG_STEP), "step"));
    CHECK(isw_frag_flag_key(3u) == NULL && isw_frag_flag_text(1024u) == NULL);
    char buf[8];
    isw_frag_flags_str(ISW_FRAG_NEVER | ISW_FRAG_NONMONO | ISW_FRAG_EXTRAP, buf, sizeof buf);
    CHECK(strlen(buf) < sizeof buf); /* truncated, terminated */
}

/* Medians out of DS order get ISW_FRAG_CROSSING, both members of each out-of-order pair;
 * NaN medians are skipped; equal medians and a stale bit on an ordered set are not flags. */
static void test_crossing(void)
{
    isw_frag f[4] = {{.theta_g = 0.3}, {.theta_g = 0.6}, {.theta_g = 3.29}, {.theta_g = 2.50}};
    f[0].flags = ISW_FRAG_EXTRAP;
    isw_frag_flag_crossing(f, 4);
    CHECK(f[0].flags == ISW_FRAG_EXTRAP && f[1].flags == 0);
    CHECK(f[2].flags == ISW_FRAG_CROSSING && f[3].flags == ISW_FRAG_CROSSING);
    f[2].theta_g = NAN; /* DS3 not identifiable: DS4 2.50 is above DS2 0.6, in order */
    isw_frag_flag_crossing(f, 4);
    CHECK(f[2].flags == 0 && f[3].flags == 0);
    f[3].theta_g = 0.2; /* below DS1 and DS2: all three flagged, the NaN one not */
    isw_frag_flag_crossing(f, 4);
    CHECK((f[0].flags & ISW_FRAG_CROSSING) && (f[1].flags & ISW_FRAG_CROSSING));
    CHECK(f[2].flags == 0 && f[3].flags == ISW_FRAG_CROSSING);
    for (int k = 0; k < 4; k++)
        f[k].theta_g = 1.0; /* equal medians are in order */
    isw_frag_flag_crossing(f, 4);
    for (int k = 0; k < 4; k++)
        CHECK(!(f[k].flags & ISW_FRAG_CROSSING));
    CHECK(!strcmp(isw_frag_flag_key(ISW_FRAG_CROSSING), "crossing"));
}

static void test_stride(gsl_rng *rng)
{
    /* One (case, measure, DS) column of a [level][measure][DS] block: stride 12. */
    uint32_t k[NLEV], block[NLEV * 12];
    sample(rng, 0.3, 0.7, 20, k);
    for (int l = 0; l < NLEV; l++)
        for (int j = 0; j < 12; j++)
            block[l * 12 + j] = j == 5 ? k[l] : 20u - (uint32_t)(l % 3);
    isw_frag a, b;
    CHECK(isw_frag_fit(levels, k, 1, NLEV, 20, &a, NULL) == ISW_OK);
    CHECK(isw_frag_fit(levels, block + 5, 12, NLEV, 20, &b, NULL) == ISW_OK);
    CHECK(a.theta_g == b.theta_g && a.beta == b.beta && a.loglik == b.loglik && a.flags == b.flags);
}

static void test_speed(gsl_rng *rng)
{
    /* Not a pass/fail timing: a report (the cube's 95k fits are timed by the CLI test). */
    enum { N = 2000 };
    static uint32_t k[N][100];
    static double x[100];
    for (int l = 0; l < 100; l++)
        x[l] = 0.01 * (l + 1);
    for (int i = 0; i < N; i++)
        for (int l = 0; l < 100; l++)
            k[i][l] = gsl_ran_binomial(rng, phi_cdf(log(x[l] / (0.2 + 0.0004 * i)) / 0.5), 20);
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    int bad = 0;
    for (int i = 0; i < N; i++) {
        isw_frag f;
        bad += isw_frag_fit(x, k[i], 1, 100, 20, &f, NULL) != ISW_OK || !isfinite(f.beta);
    }
    clock_gettime(CLOCK_MONOTONIC, &t1);
    double s = (double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec);
    fprintf(stderr, "frag: %d fits of 100 levels x 20 records in %.3f s: %.0f fits/s\n", N, s,
            N / s);
    CHECK(bad == 0);
}

int main(void)
{
    for (int l = 0; l < NLEV; l++)
        levels[l] = 0.05 * (l + 1);
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 20150101);
    test_tight(rng);
    test_loose(rng);
    test_exact();
    test_many_levels();
    test_optimum(rng);
    test_degenerate();
    test_errors();
    test_crossing();
    test_stride(rng);
    test_speed(rng);
    gsl_rng_free(rng);
    return check_report("frag");
}
