/* sched_serial.c - the one-rank scheduler: the same cursor and sink as the MPI master, with
 * tasks small enough that the sink (progress, journal) hears of work every few items. */
#include "sched_impl.h"

/* A serial task: a few items, so OpenMP threads flow from one item's batches into the next
 * (worker.c uses nowait loops) while the sink still sees work often. */
#define ISW_SERIAL_CHUNK 8

isw_sched_opts isw_sched_opts_default(void)
{
    isw_sched_opts o = {NULL, NULL, 0, 1, 2};
    return o;
}

size_t isw_sched_chunk(size_t remaining, int nranks, size_t max_chunk)
{
    size_t den = 2 * (size_t)(nranks > 0 ? nranks : 1);
    size_t c = remaining / den;
    if (c < 1)
        c = 1;
    if (max_chunk && c > max_chunk)
        c = max_chunk;
    return c;
}

isw_status isw_sched_run_serial(const isw_sweep *sw, isw_task_fn fn, void *user,
                                const isw_sink *sink, const isw_sched_opts *opts,
                                isw_sched_stats *stats, isw_err *err)
{
    isw_err local;
    if (!err)
        err = &local;
    isw_err_clear(err);
    isw_sched_opts o = opts ? *opts : isw_sched_opts_default();
    isw_sched_stats s = {0, 0, 0, 0.0};
    double t0 = isw_now_s();
    isw_cursor cur;
    isw_cursor_init(&cur, sw, &o);
    size_t cap = cur.max_chunk < ISW_SERIAL_CHUNK ? cur.max_chunk : ISW_SERIAL_CHUNK;
    double *vals = isw_alloc(cap * isw_sweep_max_item_nvals(sw) * sizeof *vals);
    if (!vals)
        return isw_err_set(err, ISW_ERR_NOMEM, "scheduler: out of memory");
    isw_status st = ISW_OK;
    isw_task t;
    while (isw_cursor_take(&cur, isw_sched_chunk(cur.remaining, 1, cap), &t)) {
        st = fn(&t, vals, user, err);
        if (st != ISW_OK)
            break;
        s.tasks++;
        s.items_master += t.nitems;
        if (isw_sink_task(sink, sw, &t, vals, 0, err) < 0) {
            st = err->code != ISW_OK ? err->code : isw_err_set(err, ISW_ERR_IO, "sink failed");
            break;
        }
        if (o.stop && *o.stop) {
            st = cur.remaining ? ISW_ERR_INTERRUPTED : ISW_OK;
            if (st != ISW_OK)
                isw_err_set(err, st, "stopped by a signal with %zu items left", cur.remaining);
            break;
        }
    }
    isw_free(vals);
    if (sink && sink->flush) {
        isw_err ferr = {ISW_OK, ""};
        if (sink->flush(sink->user, &ferr) < 0 && (st == ISW_OK || st == ISW_ERR_INTERRUPTED)) {
            st = ferr.code != ISW_OK ? ferr.code : ISW_ERR_IO;
            isw_err_set(err, st, "%s", ferr.msg);
        }
    }
    s.wall_s = isw_now_s() - t0;
    if (stats)
        *stats = s;
    return st;
}
