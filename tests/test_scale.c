/* test_scale.c - scaling to each record's own Sa(T1) (the levels are Sa(T1)): the scaled
 * records' PSA at T1, computed afresh from their samples, equals the level; the factor limits
 * refuse or drop a record as scale.h says; the other methods keep their factors. */
#include <string.h>

#include "check.h"
#include "isosweep/scale.h"
#include "isosweep/stochastic.h"
#include "isosweep/synth.h"

#define NREC 6

static isw_record **suite(void)
{
    isw_stoch_opts so = isw_stoch_opts_default();
    so.count = NREC;
    so.seed = 7;
    isw_record **recs = NULL;
    isw_err err;
    if (isw_stoch_suite(&so, &recs, NULL, &err) != ISW_OK) {
        fprintf(stderr, "stochastic suite: %s\n", err.msg);
        return NULL;
    }
    return recs;
}

/* PSA(T) of rec scaled by s (the sweep's a_g = factor x level x samples), from scratch. */
static double scaled_psa(const isw_record *rec, double s, double t_s, const isw_psa_opts *po)
{
    double *a = isw_alloc(rec->npts * sizeof *a), psa = NAN;
    if (!a) return NAN;
    for (size_t i = 0; i < rec->npts; i++)
        a[i] = s * rec->acc_g[i];
    if (isw_psa_compute(a, rec->npts, rec->dt_s, &t_s, 1, po, &psa, NULL) != ISW_OK) psa = NAN;
    isw_free(a);
    return psa;
}

static void test_sa_levels(isw_record **recs, const isw_target *tgt)
{
    static const double levels[] = {0.05, 0.3, 1.0, 2.7};
    static const double t1s[] = {0.5, 2.8};
    static const double zetas[] = {0.05, 0.02};
    for (int k = 0; k < 2; k++) {
        isw_scale_opts o = isw_scale_opts_default();
        o.method = ISW_SCALE_SA;
        o.t1_s = t1s[k];
        o.psa.zeta = zetas[k];
        o.psa.peak = k ? ISW_PEAK_INSTEP : ISW_PEAK_SUBSTEPS;
        isw_scale_result *r = NULL;
        CHECK(isw_scale_suite((const isw_record *const *)recs, NREC, tgt, &o, &r, NULL) == ISW_OK);
        if (!r) continue;
        CHECK(r->nkept == NREC);
        double worst = 0;
        for (size_t i = 0; i < NREC; i++)
            for (size_t l = 0; l < sizeof levels / sizeof levels[0]; l++) {
                double sa = scaled_psa(recs[i], r->factor[i] * levels[l], o.t1_s, &o.psa);
                double e = fabs(sa / levels[l] - 1);
                worst = e > worst ? e : worst;
                CHECK_REL(sa, levels[l], 1e-6);
            }
        printf("Sa(T1 = %g s, zeta %g): worst |Sa/level - 1| = %.2e over %d records x 4 levels\n",
               o.t1_s, o.psa.zeta, worst, NREC);
        /* a record's own spectrum differs from another's: the factors are not all equal */
        CHECK(fabs(r->factor[0] / r->factor[1] - 1) > 1e-3);
        isw_scale_result_free(r);
    }
}

/* min/max factor: refused with the record, the factor and the limit named; or dropped. */
static void test_limits(isw_record **recs, const isw_target *tgt)
{
    isw_scale_opts o = isw_scale_opts_default();
    o.method = ISW_SCALE_SA;
    o.t1_s = 1.5;
    isw_scale_result *r = NULL;
    CHECK(isw_scale_suite((const isw_record *const *)recs, NREC, tgt, &o, &r, NULL) == ISW_OK);
    if (!r) return;
    /* a max between the factors at level 1: the largest records are outside */
    double fmin = r->factor[0], fmax = r->factor[0];
    size_t imax = 0;
    for (size_t i = 1; i < NREC; i++) {
        fmin = r->factor[i] < fmin ? r->factor[i] : fmin;
        if (r->factor[i] > fmax) fmax = r->factor[i], imax = i;
    }
    isw_scale_result_free(r);
    r = NULL;
    CHECK(fmax > fmin * 1.01);
    o.level_lo_g = 0.5;
    o.level_hi_g = 1.0;
    o.max_factor = 0.5 * (fmin + fmax);
    isw_err err;
    CHECK(isw_scale_suite((const isw_record *const *)recs, NREC, tgt, &o, &r, &err) ==
          ISW_ERR_RANGE);
    CHECK(r == NULL);
    CHECK_STR_CONTAINS(err.msg, "is refused: factor ");
    CHECK_STR_CONTAINS(err.msg, "at level 1 g is above max_factor");
    o.drop_outside = 1;
    CHECK(isw_scale_suite((const isw_record *const *)recs, NREC, tgt, &o, &r, &err) == ISW_OK);
    if (r) {
        size_t kept = 0;
        for (size_t i = 0; i < NREC; i++) {
            int inside = r->factor[i] * 1.0 <= o.max_factor;
            CHECK(r->keep[i] == inside);
            CHECK((r->why[i] == NULL) == inside);
            kept += inside ? 1u : 0u;
        }
        CHECK(r->nkept == kept && kept >= 1 && kept < NREC && !r->keep[imax]);
        CHECK_STR_CONTAINS(r->why[imax], recs[imax]->name);
        CHECK_STR_CONTAINS(r->why[imax], "dropped: factor ");
        printf("max_factor %.4g drops %zu of %d records: %s\n", o.max_factor, (size_t)NREC - kept,
               NREC, r->why[imax]);
        isw_scale_result_free(r);
        r = NULL;
    }
    /* the minimum applies at the lowest level */
    o.max_factor = 0;
    o.min_factor = 0.5 * fmax; /* at level 0.5: only the largest factor's record is at it */
    CHECK(isw_scale_suite((const isw_record *const *)recs, NREC, tgt, &o, &r, &err) == ISW_OK);
    if (r) {
        CHECK(r->keep[imax] == 1 && r->nkept < NREC);
        for (size_t i = 0; i < NREC; i++)
            if (!r->keep[i]) CHECK_STR_CONTAINS(r->why[i], "at level 0.5 g is below min_factor");
        isw_scale_result_free(r);
        r = NULL;
    }
    /* every record outside: an error even when dropping */
    o.min_factor = 10 * fmax;
    CHECK(isw_scale_suite((const isw_record *const *)recs, NREC, tgt, &o, &r, &err) ==
          ISW_ERR_RANGE);
    CHECK_STR_CONTAINS(err.msg, "every record is outside the factor limits");
    /* limits that contradict themselves */
    o.min_factor = 2;
    o.max_factor = 1;
    CHECK(isw_scale_suite((const isw_record *const *)recs, NREC, tgt, &o, &r, &err) ==
          ISW_ERR_RANGE);
    CHECK_STR_CONTAINS(err.msg, "bad factor limits");
}

/* Sa levels against the target's Sa at T1 (sat1): the same records, factors in the ratio
 * 1 g / target Sa(T1); without limits the other methods keep every record. */
static void test_against_sat1(isw_record **recs, const isw_target *tgt)
{
    isw_scale_opts o = isw_scale_opts_default();
    o.t1_s = 1.2;
    isw_scale_result *a = NULL, *b = NULL;
    o.method = ISW_SCALE_SAT1;
    CHECK(isw_scale_suite((const isw_record *const *)recs, NREC, tgt, &o, &a, NULL) == ISW_OK);
    o.method = ISW_SCALE_SA;
    CHECK(isw_scale_suite((const isw_record *const *)recs, NREC, tgt, &o, &b, NULL) == ISW_OK);
    if (a && b) {
        double ratio = 1.0 / isw_target_sa_g(tgt, 1.2);
        for (size_t i = 0; i < NREC; i++)
            CHECK_REL(b->factor[i], a->factor[i] * ratio, 1e-12);
        CHECK(a->nkept == NREC && b->nkept == NREC);
        /* sa's misfit is against the target's shape at Sa(T1) = 1 g: sat1's misfit */
        CHECK_REL(b->misfit_max_pct, a->misfit_max_pct, 1e-9);
        CHECK_REL(b->misfit_mean_pct, a->misfit_mean_pct, 1e-9);
        CHECK_REL(b->target_g[0] * isw_target_sa_g(tgt, 1.2), a->target_g[0], 1e-12);
    }
    isw_scale_result_free(a);
    isw_scale_result_free(b);
    CHECK(isw_scale_method_parse("sa") == ISW_SCALE_SA);
}

/* Each method's name parses back to the method; unknown names and methods are refused. */
static void test_method_names(void)
{
    const isw_scale_method all[] = {ISW_SCALE_LOGLS, ISW_SCALE_PGA, ISW_SCALE_SAT1, ISW_SCALE_SA};
    for (size_t i = 0; i < sizeof all / sizeof all[0]; i++)
        CHECK(isw_scale_method_parse(isw_scale_method_name(all[i])) == (int)all[i]);
    CHECK(strcmp(isw_scale_method_name(ISW_SCALE_SAT1), "sat1") == 0);
    CHECK(strcmp(isw_scale_method_name((isw_scale_method)(ISW_SCALE_SA + 1)), "?") == 0);
    CHECK(isw_scale_method_parse("?") == -1);
}

int main(void)
{
    test_method_names();
    isw_record **recs = suite();
    isw_target *tgt = NULL;
    CHECK(isw_target_gb50011("III", 1, 0.05, 1.0, ISW_GB_TAIL_DEFAULT, &tgt, NULL) == ISW_OK);
    if (recs && tgt) {
        test_sa_levels(recs, tgt);
        test_limits(recs, tgt);
        test_against_sat1(recs, tgt);
    }
    CHECK(recs != NULL);
    isw_synth_free_suite(recs, NREC);
    isw_target_free(tgt);
    return check_report("scale");
}
