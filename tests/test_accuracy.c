/* test_accuracy.c - the accuracy module on made-up results: damage states at their strict
 * thresholds, floored relative errors, nearest-rank quantiles, a comparison whose every
 * statistic is known by construction (including excluded and failed analyses), the pass/fail
 * against MODEL.md's tolerances, every measure row of schema.h compared on its own, and the
 * stratified design's coverage and determinism. */
#include "check.h"
#include "isosweep/accuracy.h"

static isw_result res(double acc, double disp, double resid)
{
    isw_result r = {0};
    r.peak_acc_mps2 = acc;
    r.peak_disp_m = disp;
    r.residual_m = resid;
    return r;
}

static void test_states(void)
{
    const isw_acc_opts o = isw_acc_opts_default();
    /* strictly greater */
    CHECK(isw_acc_damage_state(0.25, o.ds[ISW_MEASURE_ACC], ISW_ACC_NDS) == 0);
    CHECK(isw_acc_damage_state(0.2500001, o.ds[ISW_MEASURE_ACC], ISW_ACC_NDS) == 1);
    CHECK(isw_acc_damage_state(0.8, o.ds[ISW_MEASURE_ACC], ISW_ACC_NDS) == 3);
    CHECK(isw_acc_damage_state(5.0, o.ds[ISW_MEASURE_ACC], ISW_ACC_NDS) == 4);
    CHECK(isw_acc_damage_state(0.1, o.ds[ISW_MEASURE_RESID], ISW_ACC_NDS) == 3);
    CHECK(isw_acc_damage_state(NAN, o.ds[ISW_MEASURE_DISP], ISW_ACC_NDS) == 0);
    CHECK_NEAR(isw_acc_rel_err(1.01, 1.0, 0.01), 0.01, 1e-12);
    CHECK_NEAR(isw_acc_rel_err(-0.99, -1.0, 0.01), 0.01, 1e-12);
    /* below the floor the error is absolute over the floor */
    CHECK_NEAR(isw_acc_rel_err(2e-5, 1e-5, 1e-3), 1e-2, 1e-12);
}

static void test_quantile(void)
{
    double v[100];
    for (int i = 0; i < 100; i++)
        v[i] = (double)((i * 37) % 100 + 1); /* 1..100 shuffled */
    CHECK(isw_acc_quantile(v, 100, 0.99) == 99);
    CHECK(isw_acc_quantile(v, 100, 1.0) == 100);
    CHECK(isw_acc_quantile(v, 100, 0.5) == 50);
    CHECK(isw_acc_quantile(v, 100, 0.001) == 1);
    CHECK(isw_acc_quantile(v, 100, 0.0) == 1);
    double w[3] = {3, NAN, 1};
    CHECK(isnan(isw_acc_quantile(w, 3, 1.0))); /* NaN sorts last and is never hidden */
    CHECK(isw_acc_quantile(w, 3, 0.5) == 3);
    double one = 7;
    CHECK(isw_acc_quantile(&one, 1, 0.99) == 7);
}

/* 200 analyses, every error planted: analysis i has relative peak errors i * 1e-5 (acc) and
 * i * 2e-5 (disp) and a residual error of i * 1e-5 m; then a few special ones. */
static void test_compare(void)
{
    enum { N = 200 };
    static isw_result ref[N], cand[N];
    for (int i = 0; i < N; i++) {
        double a = 0.3 + 0.001 * i, d = 0.05 + 0.001 * i, r = 0.001 * i - 0.1;
        ref[i] = res(a, d, r);
        cand[i] = res(a * (1 + 1e-5 * i), d * (1 - 2e-5 * i), r + 1e-5 * i);
    }
    isw_acc_opts o = isw_acc_opts_default();
    isw_acc_summary s;
    CHECK(isw_acc_compare(&o, ref, cand, N, &s, NULL) == ISW_OK);
    CHECK(s.n == N && s.compared == N && s.failed_ref == 0 && s.failed_new == 0);
    CHECK_NEAR(s.err[ISW_MEASURE_ACC].max, 199e-5, 1e-12);
    CHECK(s.err[ISW_MEASURE_ACC].worst == 199);
    CHECK_NEAR(s.err[ISW_MEASURE_ACC].q, 197e-5, 1e-12); /* rank ceil(0.99 * 200) = 198 of 0..199 */
    CHECK_NEAR(s.err[ISW_MEASURE_DISP].max, 398e-5, 1e-12);
    CHECK_NEAR(s.err[ISW_MEASURE_DISP].q, 394e-5, 1e-12);
    CHECK_NEAR(s.err[ISW_MEASURE_RESID].max, 199e-5, 1e-12);
    CHECK(s.err[ISW_MEASURE_RESID].worst == 199);
    CHECK(!s.meets); /* 0.2 % acc error exceeds 0.1 % */
    /* count damage-state changes independently of the module */
    size_t da = 0, dd = 0, dr = 0, any = 0;
    for (int i = 0; i < N; i++) {
        int a = isw_acc_damage_state(ref[i].peak_acc_mps2, o.ds[ISW_MEASURE_ACC], 4) !=
                isw_acc_damage_state(cand[i].peak_acc_mps2, o.ds[ISW_MEASURE_ACC], 4);
        int d = isw_acc_damage_state(ref[i].peak_disp_m, o.ds[ISW_MEASURE_DISP], 4) !=
                isw_acc_damage_state(cand[i].peak_disp_m, o.ds[ISW_MEASURE_DISP], 4);
        int r = isw_acc_damage_state(fabs(ref[i].residual_m), o.ds[ISW_MEASURE_RESID], 4) !=
                isw_acc_damage_state(fabs(cand[i].residual_m), o.ds[ISW_MEASURE_RESID], 4);
        da += (size_t)a, dd += (size_t)d, dr += (size_t)r, any += (size_t)(a | d | r);
    }
    CHECK(s.ds_diff[ISW_MEASURE_ACC] == da && s.ds_diff[ISW_MEASURE_DISP] == dd &&
          s.ds_diff[ISW_MEASURE_RESID] == dr);
    CHECK(s.ds_diff_any == any);
    CHECK(isw_acc_relative(ISW_MEASURE_ACC) && isw_acc_relative(ISW_MEASURE_DISP));
    CHECK(!isw_acc_relative(ISW_MEASURE_RESID));
    CHECK(dr > 0); /* the planted residual errors cross 0.02/0.04/0.08 somewhere */

    /* within tolerance everywhere: meets; no state changes away from thresholds */
    for (int i = 0; i < N; i++)
        cand[i] = res(ref[i].peak_acc_mps2 * (1 + 5e-4), ref[i].peak_disp_m * (1 - 5e-4),
                      ref[i].residual_m + 5e-4);
    CHECK(isw_acc_compare(&o, ref, cand, N, &s, NULL) == ISW_OK);
    CHECK(s.meets);
    CHECK_NEAR(s.err[ISW_MEASURE_RESID].max, 5e-4, 1e-12);
    /* one residual 1.5 mm off: fails */
    cand[42].residual_m = ref[42].residual_m + 1.5e-3;
    CHECK(isw_acc_compare(&o, ref, cand, N, &s, NULL) == ISW_OK);
    CHECK(!s.meets && s.err[ISW_MEASURE_RESID].worst == 42);
    CHECK_NEAR(s.err[ISW_MEASURE_RESID].max, 1.5e-3, 1e-12);
    cand[42].residual_m = ref[42].residual_m;

    /* failed analyses: a reference failure is excluded, a new failure fails the candidate */
    ref[3].flags = ISW_FLAG_UPLIFT;
    cand[3].peak_acc_mps2 = 1e9; /* would dominate if it were compared */
    CHECK(isw_acc_compare(&o, ref, cand, N, &s, NULL) == ISW_OK);
    CHECK(s.compared == N - 1 && s.failed_ref == 1 && s.meets);
    CHECK(s.err[ISW_MEASURE_ACC].max < 1e-3);
    cand[5].flags = ISW_FLAG_NONFINITE;
    cand[6].flags = ISW_FLAG_UNSETTLED;
    CHECK(isw_acc_compare(&o, ref, cand, N, &s, NULL) == ISW_OK);
    CHECK(s.compared == N - 2 && s.failed_new == 1 && s.unsettled == 1 && !s.meets);

    /* the floor: a structure that barely moves is judged against 1 mm */
    isw_result r1 = res(0.02, 2e-6, 0), c1 = res(0.02, 4e-6, 0);
    CHECK(isw_acc_compare(&o, &r1, &c1, 1, &s, NULL) == ISW_OK);
    CHECK_NEAR(s.err[ISW_MEASURE_DISP].max, 2e-3, 1e-12);
    CHECK_NEAR(s.err[ISW_MEASURE_DISP].q, 2e-3, 1e-12);

    /* NaN in a non-failed result cannot pass */
    c1.peak_acc_mps2 = NAN;
    CHECK(isw_acc_compare(&o, &r1, &c1, 1, &s, NULL) == ISW_OK);
    CHECK(!s.meets && isnan(s.err[ISW_MEASURE_ACC].max));

    CHECK(isw_acc_compare(&o, NULL, NULL, 0, &s, NULL) == ISW_OK);
    CHECK(s.n == 0 && s.compared == 0 && s.meets);

    isw_err err = {0};
    isw_acc_opts bad = o;
    bad.quantile = 1.5;
    CHECK(isw_acc_compare(&bad, ref, cand, N, &s, &err) == ISW_ERR_RANGE);
    CHECK_STR_CONTAINS(err.msg, "quantile");
    bad = o;
    bad.ds[ISW_MEASURE_DISP][2] = 0.1;
    CHECK(isw_acc_compare(&bad, ref, cand, N, &s, &err) == ISW_ERR_RANGE);
    CHECK_STR_CONTAINS(err.msg, "ascending");
    bad = o;
    bad.floor[ISW_MEASURE_DISP] = 0;
    CHECK(isw_acc_compare(&bad, ref, cand, N, &s, &err) == ISW_ERR_RANGE);
    isw_alloc_fail_after(1);
    CHECK(isw_acc_compare(&o, ref, cand, N, &s, &err) == ISW_ERR_NOMEM);
    isw_alloc_fail_after(0);
}

static void test_stratified(void)
{
    enum { N = 37, D = 5 };
    static const size_t nv[D] = {6, 6, 11, 4, 5};
    static size_t a[N * D], b[N * D], c[N * D];
    CHECK(isw_acc_stratified(N, nv, D, 1, a, NULL) == ISW_OK);
    CHECK(isw_acc_stratified(N, nv, D, 1, b, NULL) == ISW_OK);
    CHECK(isw_acc_stratified(N, nv, D, 2, c, NULL) == ISW_OK);
    CHECK(memcmp(a, b, sizeof a) == 0);
    CHECK(memcmp(a, c, sizeof a) != 0);
    for (size_t d = 0; d < D; d++) {
        for (size_t blk = 0; blk + nv[d] <= N; blk += nv[d]) {
            int seen[11] = {0};
            for (size_t k = 0; k < nv[d]; k++) {
                size_t v = a[(blk + k) * D + d];
                CHECK(v < nv[d]);
                if (v < nv[d]) seen[v]++;
            }
            for (size_t v = 0; v < nv[d]; v++)
                CHECK(seen[v] == 1);
        }
    }
    /* the two 6-valued dimensions are shuffled independently */
    int same = 1;
    for (size_t j = 0; j < N; j++)
        same &= a[j * D + 0] == a[j * D + 1];
    CHECK(!same);
    isw_err err = {0};
    static const size_t empty[2] = {3, 0};
    CHECK(isw_acc_stratified(N, empty, 2, 1, a, &err) == ISW_ERR_RANGE);
    CHECK_STR_CONTAINS(err.msg, "dimension 1");
    CHECK(isw_acc_stratified(N, nv, 0, 1, a, &err) == ISW_ERR_RANGE);
    isw_alloc_fail_after(1);
    CHECK(isw_acc_stratified(N, nv, D, 1, a, &err) == ISW_ERR_NOMEM);
    isw_alloc_fail_after(0);
}

/* Table 3's dimensions: 6 x 6 x 11 x 4 x 5 = 7920 cases (MODEL.md), and its corner values. */
static void test_table3(void)
{
    size_t n = 1;
    for (int d = 0; d < ISW_ACC_T3_DIMS; d++)
        n *= isw_acc_t3_nvalues[d];
    CHECK(n == 7920);
    isw_iso p = isw_iso_default();
    double m = p.mass_t;
    size_t lo[ISW_ACC_T3_DIMS] = {0, 0, 0, 0, 0}, hi[ISW_ACC_T3_DIMS];
    for (int d = 0; d < ISW_ACC_T3_DIMS; d++)
        hi[d] = isw_acc_t3_nvalues[d] - 1;
    isw_acc_t3_case(lo, &p);
    CHECK(p.c_kns_m == 0 && p.k_kn_m == 100 && p.h1_m == 0.5 && p.h0_m == 0.1 && p.mu0 == 0.005 &&
          p.r_per_m == 0.01);
    isw_acc_t3_case(hi, &p);
    CHECK(p.c_kns_m == 250 && p.k_kn_m == 600 && p.h1_m == 1.0 && p.h0_m == 1.0 && p.mu0 == 0.1 &&
          p.r_per_m == 0.1);
    CHECK(p.mass_t == m); /* the rest of p untouched */
}

/* Every measure row of schema.h is compared: it has a floor (relative) or tolerances
 * (absolute), its own isw_result field, and an error planted in it alone shows in its
 * statistic alone, judged by its own tolerance and thresholds. Iterates the table, so a new
 * row without its accuracy columns fails here. */
static void test_each_measure(void)
{
    const isw_acc_opts o = isw_acc_opts_default(), ind = isw_acc_opts_independent();
    CHECK(o.tol_rel == 1e-3 && ind.tol_rel == 5e-3); /* MODEL.md's 0.1 % and 0.5 % */
    CHECK(o.floor[ISW_MEASURE_ACC] == 0.01 && o.floor[ISW_MEASURE_DISP] == 0.001);
    CHECK(o.tol_abs[ISW_MEASURE_RESID] == 1e-3 && ind.tol_abs[ISW_MEASURE_RESID] == 2e-3);
    for (int m = 0; m < ISW_NMEASURES; m++) {
        int rel = isw_acc_relative(m);
        double fl = isw_measure_acc_floor(m), t0 = isw_measure_acc_tol(m, 0),
               t1 = isw_measure_acc_tol(m, 1);
        CHECK(rel == (fl > 0));
        CHECK(rel ? t0 == 0 && t1 == 0 : t0 > 0 && t1 >= t0); /* one kind, with its limits */
        CHECK(isw_acc_tol(&o, m) == (rel ? o.tol_rel : t0));
        CHECK(isw_acc_tol(&ind, m) == (rel ? ind.tol_rel : t1));
        for (int q = 0; q < m; q++) { /* a field of its own */
            isw_result r = {0};
            *isw_measure_ptr(&r, m) = 1.0;
            CHECK(isw_measure_value(&r, q) == 0.0 && isw_measure_value(&r, m) == 1.0);
        }
        /* two analyses: the second's measure m is off by 3 tolerances (tu, in the unit) and
         * crosses DS1 (a signed measure on the negative side, as its |x| counts) */
        enum { N = 2 };
        isw_result ref[N] = {{0}}, cand[N];
        double sign = isw_measure_abs(m) ? -1.0 : 1.0, ds1 = o.ds[m][0];
        double tu = rel ? o.tol_rel * ds1 : t0, v0 = ds1 - 1.5 * tu;
        for (int q = 0; q < ISW_NMEASURES; q++)
            for (int i = 0; i < N; i++)
                *isw_measure_ptr(&ref[i], q) = 0.5 * o.ds[q][0];
        *isw_measure_ptr(&ref[1], m) = sign * v0;
        memcpy(cand, ref, sizeof ref);
        *isw_measure_ptr(&cand[1], m) = sign * (v0 + 3 * tu);
        double want = rel ? 3 * tu / fmax(v0, o.floor[m]) : 3 * tu;
        isw_acc_summary s;
        CHECK(isw_acc_compare(&o, ref, cand, N, &s, NULL) == ISW_OK);
        CHECK(s.compared == N && !s.meets);
        CHECK_NEAR(s.err[m].max, want, 1e-12 * want);
        CHECK(s.err[m].worst == 1 && s.ds_diff[m] == 1 && s.ds_diff_any == 1);
        for (int q = 0; q < ISW_NMEASURES; q++)
            CHECK(q == m || (s.err[q].max == 0 && s.ds_diff[q] == 0));
        *isw_measure_ptr(&cand[1], m) = sign * (v0 + 0.5 * tu); /* half a tolerance */
        CHECK(isw_acc_compare(&o, ref, cand, N, &s, NULL) == ISW_OK);
        CHECK(s.meets && s.ds_diff_any == 0);
    }
}

int main(void)
{
    test_table3();
    test_states();
    test_quantile();
    test_compare();
    test_each_measure();
    test_stratified();
    return check_report("accuracy");
}
