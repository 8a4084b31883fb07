/* test_sweep.c - the item mapping is a bijection onto the analysis space, and the reduction
 * counts strictly-greater exceedances (|residual|), skips failed analyses, keeps peaks by index
 * and gives the same bits in any order. */
#include <stdint.h>
#include <string.h>

#include "check.h"
#include "isosweep/sweep.h"

static isw_iso cases[11];
static double levels[3] = {0.1, 0.5, 1.0};
static double scale[5] = {1.0, 2.0, 0.5, 1.5, 3.0};

static void make_def(isw_sweep_def *d, size_t cpi)
{
    memset(d, 0, sizeof *d);
    for (int c = 0; c < 11; c++) {
        cases[c] = isw_iso_default();
        cases[c].k_kn_m = 100.0 + c;
    }
    d->cases = cases;
    d->ncases = 11;
    d->levels_g = levels;
    d->nlevels = 3;
    d->record_scale = scale;
    d->nrecords = 5;
    d->g_mps2 = 9.81;
    d->cases_per_item = cpi;
    d->keep_peaks = 1;
    isw_sweep_default_ds(d->ds);
}

/* A result value that depends only on the analysis: lets the test check placement. */
static void fake_vals(const isw_sweep *sw, size_t item, double *v)
{
    size_t r, c0, c1;
    isw_sweep_item_span(sw, item, &r, &c0, &c1);
    size_t na = isw_sweep_item_analyses(sw, item);
    for (size_t a = 0; a < na; a++) {
        size_t c = c0 + a / sw->def.nlevels, l = a % sw->def.nlevels;
        double *x = v + a * ISW_SWEEP_NVALS;
        for (int q = 0; q < ISW_NMEASURES; q++) /* every measure, then three by hand */
            x[q] = 0.1 * (double)(c + r + l);
        x[ISW_MEASURE_ACC] = 0.1 * (double)(c + r + l); /* crosses 0.25..1.00 */
        x[ISW_MEASURE_DISP] = 0.2 * (double)l + 0.05 * (double)r;
        x[ISW_MEASURE_RESID] =
            (r % 2 ? -1.0 : 1.0) * 0.04 * (double)(l + 1); /* 0.04 is DS2 exactly */
        x[ISW_V_FLAGS] = (c == 3 && r == 1)   ? (double)ISW_FLAG_UPLIFT
                         : (c == 4 && l == 2) ? (double)ISW_FLAG_UNSETTLED
                                              : 0.0;
    }
}

int main(void)
{
    isw_sweep_def d;
    isw_sweep sw;
    isw_err err;
    make_def(&d, 4);
    CHECK(isw_sweep_init(&sw, &d, &err) == ISW_OK);
    CHECK(sw.nblocks == 3 && sw.nitems == 15 && sw.nanalyses == 165);
    CHECK(isw_sweep_max_item_nvals(&sw) == 4 * 3 * ISW_SWEEP_NVALS);

    /* Bijection: every (case, record, level) exactly once. */
    unsigned char seen[11][5][3];
    memset(seen, 0, sizeof seen);
    size_t total_vals = 0;
    for (size_t it = 0; it < sw.nitems; it++) {
        size_t r, c0, c1;
        isw_sweep_item_span(&sw, it, &r, &c0, &c1);
        CHECK(isw_sweep_item_index(&sw, r, c0 / 4) == it);
        CHECK(c1 > c0 && c1 <= 11);
        for (size_t a = 0; a < isw_sweep_item_analyses(&sw, it); a++) {
            isw_iso s;
            double sc;
            isw_sweep_analysis(&sw, it, a, &s, &sc);
            size_t c = c0 + a / 3, l = a % 3;
            seen[c][r][l]++;
            CHECK(s.k_kn_m == 100.0 + (double)c);
            CHECK(sc == scale[r] * levels[l] * 9.81);
        }
        total_vals += isw_sweep_item_nvals(&sw, it);
        CHECK(isw_sweep_range_nvals(&sw, 0, it + 1) == total_vals);
    }
    int ok = 1;
    for (int c = 0; c < 11; c++)
        for (int r = 0; r < 5; r++)
            for (int l = 0; l < 3; l++)
                ok &= seen[c][r][l] == 1;
    CHECK(ok);
    CHECK(isw_sweep_range_nvals(&sw, 11, 4) == 4 * 3 * 3 * ISW_SWEEP_NVALS);
    CHECK(isw_sweep_range_nvals(&sw, 9, 4) == (1 * 4 + 3 * 3) * 3 * ISW_SWEEP_NVALS);
    /* Block-major: items 0..4 are block 0 of records 0..4. */
    size_t r, c0, c1;
    isw_sweep_item_span(&sw, 14, &r, &c0, &c1);
    CHECK(r == 4 && c0 == 8 && c1 == 11);

    /* Reduction, forward order. */
    isw_tally *a = NULL, *b = NULL;
    CHECK(isw_tally_create(&sw, &a, &err) == ISW_OK);
    CHECK(isw_tally_create(&sw, &b, &err) == ISW_OK);
    double v[4 * 3 * ISW_SWEEP_NVALS];
    for (size_t it = 0; it < sw.nitems; it++) {
        fake_vals(&sw, it, v);
        int applied = 0;
        CHECK(isw_tally_apply(a, &sw, it, v, &applied, &err) == ISW_OK && applied);
    }
    /* Reverse order with duplicates: same bits, duplicates ignored. */
    for (size_t k = sw.nitems; k-- > 0;) {
        fake_vals(&sw, k, v);
        int applied = -1;
        CHECK(isw_tally_apply(b, &sw, k, v, &applied, &err) == ISW_OK && applied == 1);
        CHECK(isw_tally_apply(b, &sw, k, v, &applied, &err) == ISW_OK && applied == 0);
    }
    CHECK(a->items_done == 15 && b->items_done == 15 && a->analyses_done == 165);
    size_t ncnt = 11 * 3 * ISW_NMEASURES * ISW_NDS;
    CHECK(memcmp(a->counts, b->counts, ncnt * sizeof *a->counts) == 0);
    CHECK(memcmp(a->peaks, b->peaks, sw.nanalyses * ISW_NMEASURES * sizeof *a->peaks) == 0);

    /* Hand-computed cells. Case 0, level 2: acc = 0.1 (0 + r + 2), r = 0..4 -> 0.2..0.6:
     * > 0.25: r >= 1 (0.3, 0.4, 0.5, 0.6) = 4; > 0.5: 0.6 only (0.5 is not > 0.5) = 1. */
    CHECK(a->counts[isw_counts_index(3, 0, 2, ISW_MEASURE_ACC, 0)] == 4);
    CHECK(a->counts[isw_counts_index(3, 0, 2, ISW_MEASURE_ACC, 1)] == 1);
    CHECK(a->counts[isw_counts_index(3, 0, 2, ISW_MEASURE_ACC, 2)] == 0);
    /* Residual |x| = 0.04 (l + 1): level 0 is exactly DS2's 0.04, so DS1 yes, DS2 no;
     * negative residuals (odd r) count the same. */
    CHECK(a->counts[isw_counts_index(3, 0, 0, ISW_MEASURE_RESID, 0)] == 5);
    CHECK(a->counts[isw_counts_index(3, 0, 0, ISW_MEASURE_RESID, 1)] == 0);
    CHECK(a->counts[isw_counts_index(3, 0, 1, ISW_MEASURE_RESID, 2)] == 0); /* 0.08 not > 0.08 */
    CHECK(a->counts[isw_counts_index(3, 0, 2, ISW_MEASURE_RESID, 2)] == 5); /* 0.12 > 0.08 */
    /* Failed analyses (case 3, record 1) are counted apart and exceed nothing. */
    CHECK(a->failed[3 * 3 + 0] == 1 && a->failed[3 * 3 + 2] == 1 && a->failed[2 * 3] == 0);
    CHECK(a->counts[isw_counts_index(3, 3, 0, ISW_MEASURE_RESID, 0)] == 4);
    CHECK(a->unsettled[4 * 3 + 2] == 5 && a->unsettled[4 * 3 + 1] == 0);
    /* Peaks by index, residual signed. */
    CHECK(a->peaks[isw_peaks_index(5, 3, 7, 3, 1, ISW_MEASURE_RESID)] == -0.08);
    CHECK(a->peaks[isw_peaks_index(5, 3, 7, 3, 1, ISW_MEASURE_ACC)] == 0.1 * (7 + 3 + 1));

    /* The same cube from another chunking (cases per item 3) is identical. */
    isw_sweep_def d3;
    isw_sweep sw3;
    make_def(&d3, 3);
    CHECK(isw_sweep_init(&sw3, &d3, &err) == ISW_OK);
    CHECK(sw3.nitems == 20);
    isw_tally *c = NULL;
    CHECK(isw_tally_create(&sw3, &c, &err) == ISW_OK);
    for (size_t it = 0; it < sw3.nitems; it++) {
        fake_vals(&sw3, it, v);
        CHECK(isw_tally_apply(c, &sw3, it, v, NULL, &err) == ISW_OK);
    }
    CHECK(memcmp(a->counts, c->counts, ncnt * sizeof *a->counts) == 0);
    CHECK(memcmp(a->failed, c->failed, 33 * sizeof *a->failed) == 0);
    CHECK(memcmp(a->peaks, c->peaks, sw.nanalyses * ISW_NMEASURES * sizeof *a->peaks) == 0);
    CHECK(isw_sweep_hash(&sw) != isw_sweep_hash(&sw3)); /* chunking is part of the hash */

    /* Bad flags are refused and change nothing. */
    isw_tally *e = NULL;
    CHECK(isw_tally_create(&sw, &e, &err) == ISW_OK);
    fake_vals(&sw, 0, v);
    v[ISW_V_FLAGS] = 0.5;
    CHECK(isw_tally_apply(e, &sw, 0, v, NULL, &err) == ISW_ERR_RANGE);
    CHECK(e->items_done == 0 && e->counts[0] == 0);
    CHECK(isw_tally_apply(e, &sw, 99, v, NULL, &err) == ISW_ERR_RANGE);

    /* Validation. */
    isw_sweep_def bad = d;
    bad.ncases = 0;
    CHECK(isw_sweep_init(&sw3, &bad, &err) == ISW_ERR_RANGE);
    bad = d;
    bad.g_mps2 = 0;
    CHECK(isw_sweep_init(&sw3, &bad, &err) == ISW_ERR_RANGE);
    double badlev[3] = {0.1, -1, 0.2};
    bad = d;
    bad.levels_g = badlev;
    CHECK(isw_sweep_init(&sw3, &bad, &err) == ISW_ERR_RANGE);
    CHECK_STR_CONTAINS(err.msg, "level 1");
    bad = d;
    bad.ncases = SIZE_MAX / 2;
    bad.nlevels = 3;
    CHECK(isw_sweep_init(&sw3, &bad, &err) == ISW_ERR_RANGE); /* overflow */

    /* Allocation failures: every one gives NOMEM and no leak. */
    for (long n = 1; n < 20; n++) {
        isw_tally *f = NULL;
        isw_alloc_fail_after(n);
        isw_status s = isw_tally_create(&sw, &f, &err);
        isw_alloc_fail_after(0);
        CHECK(s == ISW_OK || s == ISW_ERR_NOMEM);
        CHECK((s == ISW_OK) == (f != NULL));
        isw_tally_free(f);
        if (s == ISW_OK) break;
    }
    isw_tally_free(a);
    isw_tally_free(b);
    isw_tally_free(c);
    isw_tally_free(e);
    return check_report("sweep");
}
