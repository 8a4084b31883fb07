/* worker.c - run work items through the kernel with OpenMP: one parallel region per task, a
 * dynamic loop per item over batches of analyses (same record, neighbouring levels and cases),
 * nowait so that threads finishing one item's batches go straight on to the next item's. */
#include "isosweep/worker.h"

#include <omp.h>
#include <string.h>
#include <time.h>

static size_t batch_of(const isw_sweep *sw)
{
    size_t b = sw->def.batch;
    return b > ISW_WORKER_MAX_BATCH ? ISW_WORKER_MAX_BATCH : (b ? b : 1);
}

isw_status isw_worker_task(const isw_task *t, double *vals, void *user, isw_err *err)
{
    const isw_sweep *sw = user;
    const size_t b = batch_of(sw);
    const size_t full = isw_sweep_max_item_nvals(sw);
    const size_t last_block0 = (sw->nblocks - 1) * sw->def.nrecords;
    isw_status st = ISW_OK;
    isw_err first = {ISW_OK, ""};
    /* A kernel group's inputs and results per thread: on the heap (too large for an OpenMP
     * thread's stack). */
    const size_t nth = (size_t)omp_get_max_threads();
    isw_iso *all_sets = isw_alloc(nth * b * sizeof *all_sets);
    double *all_scales = isw_alloc(nth * b * sizeof *all_scales);
    isw_result *all_res = isw_alloc(nth * b * sizeof *all_res);
    if (!all_sets || !all_scales || !all_res) {
        isw_free(all_sets);
        isw_free(all_scales);
        isw_free(all_res);
        return isw_err_set(err, ISW_ERR_NOMEM, "worker: out of memory");
    }
#pragma omp parallel
    {
        const size_t me = (size_t)omp_get_thread_num() * b;
        isw_iso *sets = all_sets + me;
        double *scales = all_scales + me;
        isw_result *res = all_res + me;
        for (size_t i = 0; i < t->nitems; i++) {
            size_t item = t->item0 + i;
            /* Items before the last block all have `full` values: offsets without a scan. */
            size_t off = item <= last_block0 ? i * full : isw_sweep_range_nvals(sw, t->item0, i);
            size_t na = isw_sweep_item_analyses(sw, item);
            /* batches of equal size, not b, b, ..., remainder: a small last batch would be a
             * small kernel group, whose stick/slip events fill the SIMD batch poorly */
            long nb = (long)((na + b - 1) / b);
            size_t per = nb ? (na + (size_t)nb - 1) / (size_t)nb : 0;
#pragma omp for schedule(dynamic) nowait
            for (long k = 0; k < nb; k++) {
                size_t a0 = (size_t)k * per, a1 = a0 + per < na ? a0 + per : na;
                if (a0 >= na) continue;
                isw_err e;
                isw_status s = isw_sweep_run_analyses(sw, item, a0, a1, sets, scales, res,
                                                      vals + off + a0 * ISW_SWEEP_NVALS, &e);
                if (s != ISW_OK) {
#pragma omp critical(isw_worker_err)
                    if (st == ISW_OK) {
                        st = s;
                        first = e;
                    }
                }
            }
        }
    }
    isw_free(all_sets);
    isw_free(all_scales);
    isw_free(all_res);
    if (st != ISW_OK) return isw_err_set(err, st, "%s", first.msg);
    return ISW_OK;
}

static int on_item(void *user, size_t item, const double *vals, int rank, isw_err *err)
{
    (void)rank;
    void **ctx = user;
    return isw_tally_apply(ctx[0], ctx[1], item, vals, NULL, err) == ISW_OK ? 0 : -1;
}

isw_status isw_bench_engine(const isw_sweep *sw, double min_s, isw_bench_engine_result *out,
                            isw_err *err)
{
    memset(out, 0, sizeof *out);
    const size_t b = batch_of(sw);
    out->threads = omp_get_max_threads();
    out->analyses = sw->nanalyses;
    /* Bare kernel: the same analyses in the same batches, their inputs laid out beforehand,
     * so that the timed loop is nothing but kernel calls on all threads. */
    size_t per_item = (isw_sweep_max_item_nvals(sw) / ISW_SWEEP_NVALS + b - 1) / b;
    long nbt = (long)(sw->nitems * per_item);
    size_t slot = per_item * b; /* analyses per item, padded */
    isw_iso *all_sets = isw_alloc(sw->nitems * slot * sizeof *all_sets);
    double *all_scales = isw_alloc(sw->nitems * slot * sizeof *all_scales);
    isw_result *all_res = isw_alloc((size_t)out->threads * b * sizeof *all_res); /* a thread's */
    if (!all_sets || !all_scales || !all_res) {
        isw_free(all_sets);
        isw_free(all_scales);
        isw_free(all_res);
        return isw_err_set(err, ISW_ERR_NOMEM, "bench: out of memory");
    }
    for (size_t it = 0; it < sw->nitems; it++)
        for (size_t a = 0; a < isw_sweep_item_analyses(sw, it); a++)
            isw_sweep_analysis(sw, it, a, &all_sets[it * slot + a], &all_scales[it * slot + a]);
    isw_status st = ISW_OK;
    double best_k = 0, best_e = 0;
    for (int pass = 0; pass < 5; pass++) { /* interleaved, best of each: the machine is shared */
        double t0 = isw_now_s(), dt;
        size_t reps = 0;
        do {
#pragma omp parallel
            {
                isw_result *res = all_res + (size_t)omp_get_thread_num() * b;
#pragma omp for schedule(dynamic)
                for (long k = 0; k < nbt; k++) {
                    size_t item = (size_t)k / per_item;
                    size_t na = isw_sweep_item_analyses(sw, item);
                    size_t a0 = ((size_t)k % per_item) * b;
                    if (a0 < na) {
                        size_t a1 = a0 + b < na ? a0 + b : na;
                        size_t r = item % sw->def.nrecords;
                        isw_kernel_run(&sw->def.kopts, all_sets + item * slot + a0,
                                       all_scales + item * slot + a0, a1 - a0, sw->def.acc_g[r],
                                       sw->def.npts[r], sw->def.dt_s[r], res, NULL);
                    }
                }
            }
            reps++;
            dt = isw_now_s() - t0;
        } while (dt < min_s);
        double k_aps = (double)(reps * sw->nanalyses) / dt;
        best_k = k_aps > best_k ? k_aps : best_k;
        /* Engine: scheduler (serial back-end on this rank), worker, reduction into a tally. */
        t0 = isw_now_s();
        reps = 0;
        do {
            isw_tally *tl = NULL;
            st = isw_tally_create(sw, &tl, err);
            if (st != ISW_OK) break;
            void *ctx[2] = {tl, (void *)sw};
            isw_sink sink = {on_item, NULL, ctx};
            st = isw_sched_run_serial(sw, isw_worker_task, (void *)sw, &sink, NULL, NULL, err);
            isw_tally_free(tl);
            if (st != ISW_OK) break;
            reps++;
            dt = isw_now_s() - t0;
        } while (dt < min_s);
        if (st != ISW_OK) break;
        double e_aps = (double)(reps * sw->nanalyses) / dt;
        best_e = e_aps > best_e ? e_aps : best_e;
    }
    isw_free(all_sets);
    isw_free(all_scales);
    isw_free(all_res);
    out->kernel_aps = best_k;
    out->engine_aps = best_e;
    out->overhead = best_k > 0 ? 1.0 - best_e / best_k : 0.0;
    return st;
}
