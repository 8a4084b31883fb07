/* test_synth.c - the built-in suite: its records meet the +-10 % (each record) and
 * +-5 % (suite mean) bands over 0.1-6 s (on the first 6 records), end at rest, and the same seed
 * gives byte-identical samples; a different seed gives different ones. Also the PRNG's reference
 * values. */
#include <stdint.h>
#include <time.h>

#include "check.h"
#include "isosweep/synth.h"

static double now_ms(void)
{
    struct timespec t;
    clock_gettime(CLOCK_MONOTONIC, &t);
    return (double)t.tv_sec * 1e3 + (double)t.tv_nsec * 1e-6;
}

static void test_rng(void)
{
    /* xoshiro256** is integer-only: its stream is a fixed function of the seed. The first
     * values for seed 0 via splitmix64 (reference: Vigna's splitmix64.c / xoshiro256starstar.c) */
    isw_rng r;
    isw_rng_seed(&r, 0);
    CHECK(r.s[0] == 0xe220a8397b1dcdafULL);
    CHECK(r.s[1] == 0x6e789e6aa1b965f4ULL);
    uint64_t a = isw_rng_next(&r);
    isw_rng r2;
    isw_rng_seed(&r2, 0);
    CHECK(isw_rng_next(&r2) == a);
    double u = isw_rng_uniform(&r);
    CHECK(u >= 0.0 && u < 1.0);
}

int main(void)
{
    test_rng();
    isw_target *tgt = NULL;
    CHECK(isw_target_gb50011("III", 1, 0.05, 1.0, ISW_GB_TAIL_DEFAULT, &tgt, NULL) == ISW_OK);
    if (!tgt) return check_report("synth");
    isw_synth_opts o = isw_synth_opts_default();
    /* The default suite is 20 records (~3-5 s here); the unit test runs the same algorithm
     * for a 6-record suite, and the CLI script test (records_gm_cli) checks the full default
     * suite. ISW_SYNTH_TEST_COUNT overrides. */
    o.count = 6;
    const char *env = getenv("ISW_SYNTH_TEST_COUNT");
    if (env && atoi(env) > 0) o.count = (size_t)atoi(env);
    isw_record **a = NULL, **b = NULL, **c = NULL;
    isw_synth_report *rep = NULL;
    isw_err err = {0};
    double t0 = now_ms();
    isw_status st = isw_synth_suite(tgt, &o, &a, &rep, &err);
    double t1 = now_ms();
    CHECK(st == ISW_OK);
    if (st != ISW_OK) fprintf(stderr, "synth: %s\n", err.msg);
    if (rep) {
        fprintf(stderr,
                "synth: %zu records in %.0f ms; 0.1-6 s: worst record %.2f %%, mean worst %.2f %% "
                "(avg %.2f %%); 6-10 s: worst record %.2f %%, mean worst %.2f %% (avg %.2f %%)\n",
                o.count, t1 - t0, rep->record_worst_pct, rep->mean_worst_pct, rep->mean_avg_pct,
                rep->long_record_worst_pct, rep->long_mean_worst_pct, rep->long_mean_avg_pct);
        double vmax = 0, dmax = 0, pmin = 1e9, pmax = 0;
        for (size_t i = 0; i < o.count; i++) {
            CHECK(rep->worst_pct[i] <= 10.0);
            vmax = fabs(rep->end_vel_mps[i]) > vmax ? fabs(rep->end_vel_mps[i]) : vmax;
            dmax = fabs(rep->end_disp_m[i]) > dmax ? fabs(rep->end_disp_m[i]) : dmax;
            pmin = rep->pga_g[i] < pmin ? rep->pga_g[i] : pmin;
            pmax = rep->pga_g[i] > pmax ? rep->pga_g[i] : pmax;
        }
        fprintf(stderr,
                "synth: PGA %.3f-%.3f g; |end velocity| <= %.2g m/s, |end disp| <= %.2g m\n", pmin,
                pmax, vmax, dmax);
        CHECK(rep->mean_worst_pct <= 5.0);
        /* 6-10 s is outside the required band, but the isolated systems live there: the
         * suite mean must stay close (measured ~4-8 %; without the wavelet stage ~8-14 %) */
        CHECK(rep->long_mean_worst_pct <= 10.0);
        CHECK(vmax < 1e-4 && dmax < 1e-4);
        CHECK(pmin > 0.5 && pmax < 2.0);
    }
    if (a) {
        CHECK(strcmp(a[0]->name, "synth-01") == 0);
        CHECK(a[0]->npts == o.npts && a[0]->dt_s == o.dt_s);
        CHECK(a[0]->acc_g[0] == 0.0 && a[0]->acc_g[o.npts - 1] == 0.0);
    }
    /* same seed, byte-identical; another seed, different samples */
    isw_synth_opts ob = o;
    CHECK(isw_synth_suite(tgt, &ob, &b, NULL, NULL) == ISW_OK);
    isw_synth_opts o2 = o;
    o2.seed = 2;
    o2.count = 1;
    o2.tol_mean = o2.tol_record; /* a one-record suite's mean is that record */
    CHECK(isw_synth_suite(tgt, &o2, &c, NULL, NULL) == ISW_OK);
    if (a && b && c) {
        int same = 1;
        for (size_t i = 0; i < ob.count && i < o.count; i++)
            same &= memcmp(a[i]->acc_g, b[i]->acc_g, o.npts * sizeof(double)) == 0 &&
                    strcmp(a[i]->name, b[i]->name) == 0;
        CHECK(same);
        CHECK(memcmp(a[0]->acc_g, c[0]->acc_g, o.npts * sizeof(double)) != 0);
        /* records differ from each other */
        if (o.count > 1) CHECK(memcmp(a[0]->acc_g, a[1]->acc_g, o.npts * sizeof(double)) != 0);
    }
    /* a tolerance that cannot be met is an error naming the record */
    isw_synth_opts o3 = o2;
    o3.tol_record = 1e-4;
    isw_record **d = NULL;
    CHECK(isw_synth_suite(tgt, &o3, &d, NULL, &err) == ISW_ERR_RANGE && d == NULL);
    CHECK_STR_CONTAINS(err.msg, "synth-01 deviates");
    o3 = o2;
    o3.npts = 1000; /* 10 s */
    CHECK(isw_synth_suite(tgt, &o3, &d, NULL, &err) == ISW_ERR_RANGE);
    CHECK_STR_CONTAINS(err.msg, "too short");
    /* out-of-memory paths give NOMEM and leak nothing (two cheap passes, loose bands) */
    o2.passes = 2;
    o2.tol_record = o2.tol_mean = 10.0;
    for (long k = 1; k < 40; k++) {
        isw_alloc_fail_after(k);
        st = isw_synth_suite(tgt, &o2, &d, NULL, NULL);
        isw_alloc_fail_after(0);
        CHECK(st == ISW_OK || st == ISW_ERR_NOMEM);
        CHECK((st == ISW_OK) == (d != NULL));
        isw_synth_free_suite(d, o2.count);
        d = NULL;
        if (st == ISW_OK) break;
    }
    isw_synth_free_suite(a, o.count);
    isw_synth_free_suite(b, ob.count);
    isw_synth_free_suite(c, o2.count);
    isw_synth_report_free(rep);
    isw_target_free(tgt);
    return check_report("synth");
}
