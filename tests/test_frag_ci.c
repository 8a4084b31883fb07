/* test_frag_ci.c - bootstrap intervals of fragility fits (frag_ci.h): coverage on synthetic
 * incremental-dynamic-analysis data with a known theta and beta, measured over many seeds for
 * both methods (records resampled from peaks; parametric from the fit), and shown to fail when
 * the intervals are narrowed; the percentile rule with unbounded replicates; determinism;
 * peaks that contradict the counts; option errors.
 *
 * The synthetic data are what a cube holds: n records, each with a lognormal capacity C_r
 * (ln C ~ N(ln theta, beta^2)), scaled to every level; the record's peak at level x is x / C_r
 * (threshold 1), so it exceeds exactly at the levels above its capacity. Each level's count is
 * binomial(n, Phi(ln(x / theta) / beta)), but the levels share the records. */
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>

#include "check.h"
#include "isosweep/frag_ci.h"

#define NLEV 20
#define NRECMAX 40
#define NS (ISW_NMEASURES * ISW_NDS)

/* The scenario: true median and dispersion, records per case. */
static double THETA = 0.5, BETA = 0.4;
static unsigned NREC = 20;

static double levels[NLEV];
static double ds[ISW_NMEASURES][ISW_NDS];

/* One synthetic case: peaks [record][level][measure] (only acceleration DS1 can be exceeded;
 * the other series never are), its counts [level][measure][DS] and point fits. */
typedef struct synth_case {
    double peaks[NRECMAX * NLEV * ISW_NMEASURES];
    uint32_t counts[NLEV * NS];
    isw_frag fits[NS];
} synth_case;

static void make_case(gsl_rng *rng, synth_case *sc)
{
    memset(sc->counts, 0, sizeof sc->counts);
    for (unsigned r = 0; r < NREC; r++) {
        double cap = THETA * exp(BETA * gsl_ran_ugaussian(rng));
        for (unsigned l = 0; l < NLEV; l++) {
            double *p = &sc->peaks[(r * NLEV + l) * ISW_NMEASURES];
            p[0] = levels[l] / cap;
            p[1] = p[2] = 0.0;
            sc->counts[l * NS] += p[0] > 1.0;
        }
    }
    for (int j = 0; j < NS; j++) {
        isw_err e = {0};
        isw_frag_fit(levels, sc->counts + j, NS, NLEV, NREC, &sc->fits[j], &e);
    }
}

typedef struct tally {
    int n, theta, beta, theta_half, beta_half, unbounded;
    double lw_theta, lw_beta; /* mean width of ln theta's interval and of beta's */
} tally;

/* Covered at full width, and at half the width about the point estimate (the check that the
 * coverage test can fail: a too-narrow interval must be caught). */
static void score(tally *t, const isw_frag *f, const isw_frag_ci *ci)
{
    t->n++;
    if (!(ci->theta_lo_g <= ci->theta_hi_g)) return; /* no interval: a miss */
    if (isinf(ci->theta_hi_g) || ci->theta_lo_g == 0 || isinf(ci->beta_hi)) t->unbounded++;
    t->theta += ci->theta_lo_g <= THETA && THETA <= ci->theta_hi_g;
    t->beta += ci->beta_lo <= BETA && BETA <= ci->beta_hi;
    double lt = log(f->theta_g), llo = log(ci->theta_lo_g), lhi = log(ci->theta_hi_g);
    double hlo = lt + 0.5 * (llo - lt), hhi = lt + 0.5 * (lhi - lt), lT = log(THETA);
    t->theta_half += hlo <= lT && lT <= hhi;
    double blo = f->beta + 0.5 * (ci->beta_lo - f->beta),
           bhi = f->beta + 0.5 * (ci->beta_hi - f->beta);
    t->beta_half += blo <= BETA && BETA <= bhi;
    if (isfinite(lhi - llo)) t->lw_theta += lhi - llo;
    if (isfinite(ci->beta_hi - ci->beta_lo)) t->lw_beta += ci->beta_hi - ci->beta_lo;
}

static void report(const char *what, const tally *t, double level)
{
    double se = sqrt(level * (1 - level) / t->n), floor_ = level - 2 * se;
    double ct = (double)t->theta / t->n, cb = (double)t->beta / t->n;
    double ht = (double)t->theta_half / t->n, hb = (double)t->beta_half / t->n;
    printf("%s: %d seeds, nominal %.0f%%: coverage theta %.1f%%, beta %.1f%% (binomial SE %.1f%%; "
           "pass >= %.1f%%); at half width theta %.1f%%, beta %.1f%%; mean width ln theta "
           "%.3f, beta %.3f; %d unbounded\n",
           what, t->n, 100 * level, 100 * ct, 100 * cb, 100 * se, 100 * floor_, 100 * ht, 100 * hb,
           t->lw_theta / t->n, t->lw_beta / t->n, t->unbounded);
    CHECK(ct >= floor_);
    CHECK(cb >= floor_);
    /* Not absurdly conservative either (an interval as wide as the levels would pass). */
    CHECK(ct <= 0.995 && cb <= 0.995);
    /* Halving the width must fail the same test, else the test could not catch a narrow
     * interval. */
    CHECK(ht < floor_);
    CHECK(hb < floor_);
}

/* The interval the brief warns against, as a negative control: a parametric bootstrap on the
 * fit's own likelihood, each level's count drawn as an independent binomial from the fit
 * (levels treated as independent trials), bounds by the same rule. */
static void naive_ci(gsl_rng *rng, const isw_frag *f, unsigned B, isw_frag_ci *ci)
{
    double th[1024], be[1024];
    uint32_t k[NLEV];
    for (unsigned b = 0; b < B; b++) {
        for (int l = 0; l < NLEV; l++)
            k[l] = gsl_ran_binomial(
                rng, 0.5 * erfc(-log(levels[l] / f->theta_g) / f->beta * 0.70710678118654752440),
                NREC);
        isw_frag r;
        isw_err e = {0};
        isw_frag_fit(levels, k, 1, NLEV, NREC, &r, &e);
        isw_frag_ci_replicate_value(&r, &th[b], &be[b]);
    }
    isw_frag_ci_percentile(th, be, B, ISW_FRAG_CI_LEVEL_DEFAULT, NREC, f->beta, ci);
}

static void test_coverage(double theta, double beta, unsigned nrec, int nseeds, unsigned B)
{
    THETA = theta;
    BETA = beta;
    NREC = nrec;
    isw_frag_ci_opts o = {ISW_FRAG_CI_LEVEL_DEFAULT, B, 12345};
    tally rec = {0}, par = {0}, nai = {0};
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    synth_case *sc = malloc(sizeof *sc);
    for (int s = 0; s < nseeds; s++) {
        gsl_rng_set(rng, 1000u + (unsigned long)s);
        make_case(rng, sc);
        isw_frag_ci ci[NS], cp;
        isw_err e = {0};
        CHECK(isw_frag_ci_records(levels, NLEV, sc->peaks, NLEV * ISW_NMEASURES, NREC, ds,
                                  sc->counts, sc->fits, &o, (uint64_t)s, ci, &e) == ISW_OK);
        CHECK(isw_frag_ci_parametric(levels, NLEV, NREC, &sc->fits[0], &o, (uint64_t)s, &cp, &e) ==
              ISW_OK);
        score(&rec, &sc->fits[0], &ci[0]);
        score(&par, &sc->fits[0], &cp);
        if (nrec == 20) {
            isw_frag_ci cn;
            naive_ci(rng, &sc->fits[0], B, &cn);
            score(&nai, &sc->fits[0], &cn);
        }
        for (int j = 1; j < NS; j++) /* never exceeded: no interval */
            CHECK(isnan(ci[j].theta_lo_g) && isnan(ci[j].beta_hi));
    }
    printf("synthetic IDA: theta %g g, beta %g, %d records, %d levels %g..%g g, B = %u\n", THETA,
           BETA, NREC, NLEV, levels[0], levels[NLEV - 1], B);
    report("records bootstrap", &rec, o.level);
    report("parametric bootstrap", &par, o.level);
    if (nai.n) { /* the independent-levels bootstrap must fail the coverage test */
        double se = sqrt(o.level * (1 - o.level) / nai.n);
        printf("independent-levels binomial bootstrap (not used): coverage theta %.1f%%, beta "
               "%.1f%%; mean width ln theta %.3f, beta %.3f\n",
               100.0 * nai.theta / nai.n, 100.0 * nai.beta / nai.n, nai.lw_theta / nai.n,
               nai.lw_beta / nai.n);
        CHECK((double)nai.theta / nai.n < o.level - 2 * se);
    }
    free(sc);
    gsl_rng_free(rng);
}

static void test_percentile(void)
{
    /* B = 19 at 90 % for 1 record (no expansion): k = floor(20 * 0.05) = 1, the smallest and
     * largest values; beta the hull of [0.01, 0.19] and its reflection about 0.1 on the log
     * scale [0.01 / 0.19, 0.01 / 0.01]. */
    double th[19], be[19];
    for (int i = 0; i < 19; i++) {
        th[i] = 0.1 * (19 - i);
        be[i] = 0.01 * (i + 1);
    }
    isw_frag_ci ci;
    isw_frag_ci_percentile(th, be, 19, 0.90, 1, 0.1, &ci);
    CHECK_NEAR(ci.theta_lo_g, 0.1, 1e-12);
    CHECK_NEAR(ci.theta_hi_g, 1.9, 1e-12);
    CHECK_NEAR(ci.beta_lo, 0.01, 1e-12); /* the percentile's, below the basic 0.053 */
    CHECK_NEAR(ci.beta_hi, 1.0, 1e-12);
    /* 20 records widen 90 % to about 92.4 %. */
    CHECK_NEAR(isw_frag_ci_expanded_level(0.90, 20), 0.924, 0.001);
    CHECK(isw_frag_ci_expanded_level(0.90, 1) == 0.90);
    /* Unusable replicates (NaN) count against both bounds; never exceeded is theta +inf. */
    for (int i = 0; i < 19; i++) {
        th[i] = 0.1 * (i + 1);
        be[i] = 0.01 * (i + 1);
    }
    th[3] = NAN;
    be[5] = NAN;
    th[7] = INFINITY;
    isw_frag_ci_percentile(th, be, 19, 0.90, 1, 0.1, &ci);
    CHECK(ci.theta_lo_g == 0.0 && isinf(ci.theta_hi_g));
    CHECK(ci.beta_lo == 0.0 && isinf(ci.beta_hi));
    /* The mapping of refits to replicate values. */
    isw_frag f = {NAN, NAN, 0, ISW_FRAG_NEVER, 0};
    double t, b;
    isw_frag_ci_replicate_value(&f, &t, &b);
    CHECK(isinf(t) && isnan(b));
    f.flags = ISW_FRAG_ALWAYS;
    isw_frag_ci_replicate_value(&f, &t, &b);
    CHECK(t == 0.0 && isnan(b));
    f.flags = ISW_FRAG_STEP;
    f.theta_g = 0.3;
    isw_frag_ci_replicate_value(&f, &t, &b);
    CHECK(t == 0.3 && b == 0.0);
    f.flags = ISW_FRAG_DECREASING;
    f.theta_g = NAN;
    isw_frag_ci_replicate_value(&f, &t, &b);
    CHECK(isnan(t) && isnan(b));
}

static void test_determinism_and_errors(void)
{
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, 7);
    synth_case *sc = malloc(sizeof *sc);
    make_case(rng, sc);
    isw_frag_ci_opts o = {0.90, 99, 5};
    isw_frag_ci a[NS], b[NS], c[NS];
    isw_err e = {0};
    CHECK(isw_frag_ci_records(levels, NLEV, sc->peaks, NLEV * ISW_NMEASURES, NREC, ds, sc->counts,
                              sc->fits, &o, 3, a, &e) == ISW_OK);
    CHECK(isw_frag_ci_records(levels, NLEV, sc->peaks, NLEV * ISW_NMEASURES, NREC, ds, sc->counts,
                              sc->fits, &o, 3, b, &e) == ISW_OK);
    CHECK(isw_frag_ci_records(levels, NLEV, sc->peaks, NLEV * ISW_NMEASURES, NREC, ds, sc->counts,
                              sc->fits, &o, 4, c, &e) == ISW_OK);
    CHECK(memcmp(a, b, sizeof a) == 0);
    CHECK(a[0].theta_lo_g != c[0].theta_lo_g || a[0].theta_hi_g != c[0].theta_hi_g);
    CHECK(a[0].theta_lo_g < sc->fits[0].theta_g && sc->fits[0].theta_g < a[0].theta_hi_g);
    /* Peaks that do not give the counts are refused, naming the level and series. */
    sc->counts[5 * NS] += 1;
    CHECK(isw_frag_ci_records(levels, NLEV, sc->peaks, NLEV * ISW_NMEASURES, NREC, ds, sc->counts,
                              sc->fits, &o, 3, a, &e) == ISW_ERR_RANGE);
    CHECK(strstr(e.msg, "acceleration DS1") != NULL);
    /* Options. */
    isw_frag_ci_opts bad = {1.0, 99, 1};
    CHECK(isw_frag_ci_check(&bad, &e) == ISW_ERR_RANGE);
    bad.level = 0.95;
    bad.replicates = 10; /* k = floor(11 * 0.025) = 0 */
    CHECK(isw_frag_ci_check(&bad, &e) == ISW_ERR_RANGE && strstr(e.msg, "too few"));
    bad.replicates = 39;
    CHECK(isw_frag_ci_check(&bad, &e) == ISW_OK);
    free(sc);
    gsl_rng_free(rng);
}

int main(int argc, char **argv)
{
    for (int l = 0; l < NLEV; l++)
        levels[l] = 0.05 * (l + 1);
    for (int m = 0; m < ISW_NMEASURES; m++)
        for (int k = 0; k < ISW_NDS; k++)
            ds[m][k] = m == 0 && k == 0 ? 1.0 : 1e9;
    int nseeds = argc > 1 ? atoi(argv[1]) : 400;
    unsigned B = argc > 2 ? (unsigned)atoi(argv[2]) : 199;
    test_percentile();
    test_determinism_and_errors();
    test_coverage(0.5, 0.4, 20, nseeds, B);     /* 20 records, as in the demo and Baker's example */
    test_coverage(0.3, 0.6, 40, nseeds / 2, B); /* wider, more records, median low */
    return check_report("frag_ci");
}
