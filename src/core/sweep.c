/* sweep.c - the item <-> (record, case block) mapping, the kernel inputs of each analysis
 * (a_g = record_scale x level x g x samples, MODEL.md "Intensity levels and records"), and the
 * reduction into exceedance counts (MODEL.md "Damage states": strictly greater; |residual|). */
#include "isosweep/sweep.h"

#include <math.h>
#include <string.h>
#include <xxhash.h>

static size_t cases_per_item(const isw_sweep_def *d)
{
    return d->cases_per_item ? d->cases_per_item : ISW_CASES_PER_ITEM_DEFAULT;
}

static int mul_overflows(size_t a, size_t b, size_t *out)
{
    if (a && b > SIZE_MAX / a) return 1;
    *out = a * b;
    return 0;
}

isw_status isw_sweep_init(isw_sweep *sw, const isw_sweep_def *def, isw_err *err)
{
    ISW_ASSERT(sw && def);
    memset(sw, 0, sizeof *sw);
    if (def->ncases == 0 || def->nlevels == 0 || def->nrecords == 0)
        return isw_err_set(err, ISW_ERR_RANGE, "empty sweep: %zu cases, %zu records, %zu levels",
                           def->ncases, def->nrecords, def->nlevels);
    if (!(def->g_mps2 > 0.0) || !isfinite(def->g_mps2))
        return isw_err_set(err, ISW_ERR_RANGE, "g = %g m/s^2 must be > 0", def->g_mps2);
    for (size_t l = 0; l < def->nlevels; l++)
        if (!(def->levels_g[l] >= 0.0) || !isfinite(def->levels_g[l]))
            return isw_err_set(err, ISW_ERR_RANGE, "level %zu = %g g must be >= 0", l,
                               def->levels_g[l]);
    for (size_t r = 0; r < def->nrecords; r++) {
        if (def->record_scale && (!(def->record_scale[r] > 0.0) || !isfinite(def->record_scale[r])))
            return isw_err_set(err, ISW_ERR_RANGE, "record %zu: scale factor %g must be > 0", r,
                               def->record_scale[r]);
        if (def->acc_g) {
            if (!def->acc_g[r] || def->npts[r] == 0)
                return isw_err_set(err, ISW_ERR_RANGE, "record %zu has no samples", r);
            if (!(def->dt_s[r] > 0.0) || !isfinite(def->dt_s[r]))
                return isw_err_set(err, ISW_ERR_RANGE, "record %zu: dt = %g s must be > 0", r,
                                   def->dt_s[r]);
        }
    }
    size_t cpi = cases_per_item(def);
    size_t nblocks = def->ncases / cpi + (def->ncases % cpi != 0);
    size_t nitems, ncr, nan;
    if (mul_overflows(nblocks, def->nrecords, &nitems) ||
        mul_overflows(def->ncases, def->nrecords, &ncr) || mul_overflows(ncr, def->nlevels, &nan) ||
        nan > SIZE_MAX / (ISW_SWEEP_NVALS * sizeof(double)))
        return isw_err_set(err, ISW_ERR_RANGE, "sweep too large: %zu x %zu x %zu analyses",
                           def->ncases, def->nrecords, def->nlevels);
    sw->def = *def;
    sw->def.cases_per_item = cpi;
    if (sw->def.batch == 0) sw->def.batch = ISW_LANES;
    sw->nblocks = nblocks;
    sw->nitems = nitems;
    sw->nanalyses = nan;
    return ISW_OK;
}

size_t isw_sweep_item_index(const isw_sweep *sw, size_t record, size_t block)
{
    ISW_ASSERT(record < sw->def.nrecords && block < sw->nblocks);
    return block * sw->def.nrecords + record;
}

void isw_sweep_item_span(const isw_sweep *sw, size_t item, size_t *record, size_t *c0, size_t *c1)
{
    ISW_ASSERT(item < sw->nitems);
    size_t block = item / sw->def.nrecords;
    size_t cpi = sw->def.cases_per_item;
    *record = item % sw->def.nrecords;
    *c0 = block * cpi;
    *c1 = *c0 + cpi < sw->def.ncases ? *c0 + cpi : sw->def.ncases;
}

size_t isw_sweep_item_analyses(const isw_sweep *sw, size_t item)
{
    size_t r, c0, c1;
    isw_sweep_item_span(sw, item, &r, &c0, &c1);
    return (c1 - c0) * sw->def.nlevels;
}

size_t isw_sweep_item_nvals(const isw_sweep *sw, size_t item)
{
    return isw_sweep_item_analyses(sw, item) * ISW_SWEEP_NVALS;
}

size_t isw_sweep_max_item_nvals(const isw_sweep *sw)
{
    size_t cpi = sw->def.cases_per_item;
    size_t c = cpi < sw->def.ncases ? cpi : sw->def.ncases;
    return c * sw->def.nlevels * ISW_SWEEP_NVALS;
}

size_t isw_sweep_range_nvals(const isw_sweep *sw, size_t item0, size_t n)
{
    ISW_ASSERT(item0 + n <= sw->nitems);
    /* Only the last block can be short; count its items apart. */
    size_t full = isw_sweep_max_item_nvals(sw);
    size_t last_block0 = (sw->nblocks - 1) * sw->def.nrecords;
    size_t end = item0 + n;
    if (end <= last_block0) return n * full;
    size_t nshort = end - (item0 > last_block0 ? item0 : last_block0);
    return (n - nshort) * full + nshort * isw_sweep_item_nvals(sw, last_block0);
}

void isw_sweep_analysis(const isw_sweep *sw, size_t item, size_t a, isw_iso *set,
                        double *scale_mps2)
{
    size_t r, c0, c1;
    isw_sweep_item_span(sw, item, &r, &c0, &c1);
    size_t nl = sw->def.nlevels;
    ISW_ASSERT(a < (c1 - c0) * nl);
    *set = sw->def.cases[c0 + a / nl];
    set->g_mps2 = sw->def.g_mps2;
    double rs = sw->def.record_scale ? sw->def.record_scale[r] : 1.0;
    /* One product order everywhere, so a cell never depends on who computed it. */
    *scale_mps2 = rs * sw->def.levels_g[a % nl] * sw->def.g_mps2;
}

isw_status isw_sweep_run_analyses(const isw_sweep *sw, size_t item, size_t a0, size_t a1,
                                  isw_iso *sets, double *scales, isw_result *res, double *vals,
                                  isw_err *err)
{
    ISW_ASSERT(sw->def.acc_g && a0 <= a1);
    size_t r, c0, c1;
    isw_sweep_item_span(sw, item, &r, &c0, &c1);
    size_t n = a1 - a0;
    for (size_t i = 0; i < n; i++)
        isw_sweep_analysis(sw, item, a0 + i, &sets[i], &scales[i]);
    isw_status st = isw_kernel_run(&sw->def.kopts, sets, scales, n, sw->def.acc_g[r],
                                   sw->def.npts[r], sw->def.dt_s[r], res, err);
    if (st != ISW_OK) return st;
    for (size_t i = 0; i < n; i++) {
        double *v = vals + i * ISW_SWEEP_NVALS;
#define ISW_X_(id, key, name, unit, field, ...) v[ISW_MEASURE_##id] = res[i].field;
        ISW_MEASURE_LIST(ISW_X_)
#undef ISW_X_
        v[ISW_V_FLAGS] = (double)res[i].flags;
    }
    return ISW_OK;
}

isw_status isw_tally_create(const isw_sweep *sw, isw_tally **out, isw_err *err)
{
    *out = NULL;
    isw_tally *t = isw_calloc(1, sizeof *t);
    if (!t) return isw_err_set(err, ISW_ERR_NOMEM, "tally: out of memory");
    const isw_sweep_def *d = &sw->def;
    t->ncases = d->ncases;
    t->nrecords = d->nrecords;
    t->nlevels = d->nlevels;
    t->nitems = sw->nitems;
    size_t ncl = d->ncases * d->nlevels; /* no overflow: checked by isw_sweep_init */
    t->counts = isw_calloc(ncl * ISW_NMEASURES * ISW_NDS, sizeof *t->counts);
    t->failed = isw_calloc(ncl, sizeof *t->failed);
    t->unsettled = isw_calloc(ncl, sizeof *t->unsettled);
    t->item_done = isw_calloc(sw->nitems, 1);
    if (d->keep_peaks) {
        size_t np = sw->nanalyses * ISW_NMEASURES;
        t->peaks = isw_alloc(np * sizeof *t->peaks);
        if (t->peaks)
            for (size_t i = 0; i < np; i++)
                t->peaks[i] = NAN;
    }
    if (!t->counts || !t->failed || !t->unsettled || !t->item_done ||
        (d->keep_peaks && !t->peaks)) {
        isw_tally_free(t);
        return isw_err_set(err, ISW_ERR_NOMEM, "tally of %zu analyses: out of memory",
                           sw->nanalyses);
    }
    *out = t;
    return ISW_OK;
}

void isw_tally_free(isw_tally *t)
{
    if (!t) return;
    isw_free(t->counts);
    isw_free(t->failed);
    isw_free(t->unsettled);
    isw_free(t->peaks);
    isw_free(t->item_done);
    isw_free(t);
}

isw_status isw_tally_apply(isw_tally *t, const isw_sweep *sw, size_t item, const double *vals,
                           int *applied, isw_err *err)
{
    if (applied) *applied = 0;
    if (item >= sw->nitems || t->nitems != sw->nitems)
        return isw_err_set(err, ISW_ERR_RANGE, "item %zu outside the sweep's %zu items", item,
                           sw->nitems);
    if (t->item_done[item]) return ISW_OK;
    size_t r, c0, c1;
    isw_sweep_item_span(sw, item, &r, &c0, &c1);
    const isw_sweep_def *d = &sw->def;
    size_t nl = d->nlevels;
    /* Validate the whole block before touching the tally, so a bad block changes nothing. */
    size_t na = (c1 - c0) * nl;
    for (size_t a = 0; a < na; a++) {
        double f = vals[a * ISW_SWEEP_NVALS + ISW_V_FLAGS];
        if (!(f >= 0.0 && f <= 4294967295.0) || f != floor(f))
            return isw_err_set(err, ISW_ERR_RANGE, "item %zu analysis %zu: bad flags %g", item, a,
                               f);
    }
    for (size_t a = 0; a < na; a++) {
        const double *v = vals + a * ISW_SWEEP_NVALS;
        size_t c = c0 + a / nl, l = a % nl;
        uint32_t flags = (uint32_t)v[ISW_V_FLAGS];
        if (t->peaks)
            for (int m = 0; m < ISW_NMEASURES; m++)
                t->peaks[isw_peaks_index(t->nrecords, nl, c, r, l, m)] = v[m];
        if (flags & ISW_FLAG_UNSETTLED) t->unsettled[c * nl + l]++;
        if (flags & ISW_FLAG_FAILED) {
            /* Uplift or non-finite response: outside the model, so it exceeds nothing here;
             * /failed reports it beside the counts. */
            t->failed[c * nl + l]++;
            continue;
        }
        for (int m = 0; m < ISW_NMEASURES; m++) {
            double x = isw_measure_abs(m) ? fabs(v[m]) : v[m];
            for (int k = 0; k < ISW_NDS; k++)
                t->counts[isw_counts_index(nl, c, l, m, k)] += x > d->ds[m][k];
        }
    }
    t->item_done[item] = 1;
    t->items_done++;
    t->analyses_done += na;
    if (applied) *applied = 1;
    return ISW_OK;
}

void isw_sweep_default_ds(double ds[ISW_NMEASURES][ISW_NDS])
{
    isw_measure_default_ds(ds);
}

static uint64_t hash_doubles(uint64_t h, const double *x, size_t n)
{
    return x ? XXH3_64bits_withSeed(x, n * sizeof *x, h) : XXH3_64bits_withSeed("", 0, h + 1);
}

uint64_t isw_sweep_hash(const isw_sweep *sw)
{
    const isw_sweep_def *d = &sw->def;
    uint64_t sizes[7] = {d->ncases,
                         d->nlevels,
                         d->nrecords,
                         d->cases_per_item,
                         (uint64_t)d->keep_peaks,
                         (uint64_t)d->kopts.method,
                         ISW_KERNEL_REVISION}; /* the integrator's results, too */
    uint64_t h = XXH3_64bits(sizes, sizeof sizes);
    for (size_t c = 0; c < d->ncases; c++) {
        /* Field by field: isw_iso has padding bytes. */
        const isw_iso *p = &d->cases[c];
        double v[9] = {p->mass_t, p->k_kn_m,  p->c_kns_m,  p->h1_m,       p->h0_m,
                       p->mu0,    p->r_per_m, p->vd_per_m, (double)p->law};
        h = hash_doubles(h, v, 9);
    }
    h = hash_doubles(h, d->levels_g, d->nlevels);
    h = hash_doubles(h, d->record_scale, d->nrecords);
    double misc[3] = {d->g_mps2, (double)d->kopts.substeps, d->kopts.tail_s};
    h = hash_doubles(h, misc, 3);
    h = hash_doubles(h, &d->ds[0][0], ISW_NMEASURES * ISW_NDS);
    if (d->acc_g)
        for (size_t r = 0; r < d->nrecords; r++) {
            h = hash_doubles(h, &d->dt_s[r], 1);
            h = hash_doubles(h, d->acc_g[r], d->npts[r]);
        }
    return h;
}
