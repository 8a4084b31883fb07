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
#pragma omp parallel
    {
        isw_iso sets[ISW_WORKER_MAX_BATCH];
        double scales[ISW_WORKER_MAX_BATCH];
        isw_result res[ISW_WORKER_MAX_BATCH];
        for (size_t i = 0; i < t->nitems; i++) {
            size_t item = t->item0 + i;
            /* Items before the last block all have `full` values: offsets without a scan. */
            size_t off = item <= last_block0 ? i * full
                                             : isw_sweep_range_nvals(sw, t->item0, i);
            size_t na = isw_sweep_item_analyses(sw, item);
            long nb = (long)((na + b - 1) / b);
#pragma omp for schedule(dynamic) nowait
            for (long k = 0; k < nb; k++) {
                size_t a0 = (size_t)k * b, a1 = a0 + b < na ? a0 + b : na;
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
    if (st != ISW_OK)
        return isw_err_set(err, st, "%s", first.msg);
    return ISW_OK;
}

static double now_s(void)
{
    struct timespec ts;
    clock_gettime(CLOCK_MONOTONIC, &ts);
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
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
    /* Bare kernel: the same analyses in the same batches, written nowhere. */
    isw_status st = ISW_OK;
    double best_k = 0, best_e = 0;
    for (int pass = 0; pass < 2; pass++) {
        double t0 = now_s(), dt;
        size_t reps = 0;
        do {
            long nbt = 0;
            size_t per_item = (isw_sweep_max_item_nvals(sw) / ISW_SWEEP_NVALS + b - 1) / b;
            nbt = (long)(sw->nitems * per_item);
#pragma omp parallel
            {
                isw_iso sets[ISW_WORKER_MAX_BATCH];
                double scales[ISW_WORKER_MAX_BATCH];
                isw_result res[ISW_WORKER_MAX_BATCH];
#pragma omp for schedule(dynamic)
                for (long k = 0; k < nbt; k++) {
                    size_t item = (size_t)k / per_item;
                    size_t na = isw_sweep_item_analyses(sw, item);
                    size_t a0 = ((size_t)k % per_item) * b;
                    if (a0 >= na)
                        continue;
                    size_t a1 = a0 + b < na ? a0 + b : na, r, c0, c1;
                    isw_sweep_item_span(sw, item, &r, &c0, &c1);
                    for (size_t a = a0; a < a1; a++)
                        isw_sweep_analysis(sw, item, a, &sets[a - a0], &scales[a - a0]);
                    isw_kernel_run(&sw->def.kopts, sets, scales, a1 - a0, sw->def.acc_g[r],
                                   sw->def.npts[r], sw->def.dt_s[r], res, NULL);
                }
            }
            reps++;
            dt = now_s() - t0;
        } while (dt < min_s);
        double k_aps = (double)(reps * sw->nanalyses) / dt;
        best_k = k_aps > best_k ? k_aps : best_k;
        /* Engine: scheduler (serial back-end on this rank), worker, reduction into a tally. */
        t0 = now_s();
        reps = 0;
        do {
            isw_tally *tl = NULL;
            st = isw_tally_create(sw, &tl, err);
            if (st != ISW_OK)
                return st;
            void *ctx[2] = {tl, (void *)sw};
            isw_sink sink = {on_item, NULL, ctx};
            st = isw_sched_run_serial(sw, isw_worker_task, (void *)sw, &sink, NULL, NULL, err);
            isw_tally_free(tl);
            if (st != ISW_OK)
                return st;
            reps++;
            dt = now_s() - t0;
        } while (dt < min_s);
        double e_aps = (double)(reps * sw->nanalyses) / dt;
        best_e = e_aps > best_e ? e_aps : best_e;
    }
    out->kernel_aps = best_k;
    out->engine_aps = best_e;
    out->overhead = 1.0 - best_e / best_k;
    return ISW_OK;
}
