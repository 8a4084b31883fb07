/* sched_serial.c - the one-rank scheduler: the same cursor and sink as the MPI master, with
 * tasks small enough that the sink (progress, journal) hears of work every few items. */
#include "sched_impl.h"

/* Serial tasks need no balancing against other ranks, only regular sink calls (progress,
 * journal): about task_s of work each, timed on the first items; bigger tasks mean fewer
 * barriers at which OpenMP threads wait for the slowest batch (worker.c's loops are nowait
 * inside a task). */
#define ISW_SERIAL_MAX_CHUNK 256

isw_sched_opts isw_sched_opts_default(void)
{
    isw_sched_opts o = {NULL, NULL, 0, 1, 2, 1.0};
    return o;
}

size_t isw_sched_chunk(size_t remaining, int nranks, size_t max_chunk)
{
    size_t den = 2 * (size_t)(nranks > 0 ? nranks : 1);
    size_t c = remaining / den;
    if (c < 1) c = 1;
    if (max_chunk && c > max_chunk) c = max_chunk;
    return c;
}

isw_status isw_sched_run_serial(const isw_sweep *sw, isw_task_fn fn, void *user,
                                const isw_sink *sink, const isw_sched_opts *opts,
                                isw_sched_stats *stats, isw_err *err)
{
    isw_err local;
    if (!err) err = &local;
    isw_err_clear(err);
    isw_sched_opts o = opts ? *opts : isw_sched_opts_default();
    isw_sched_stats s = {0, 0, 0, 0.0, 0.0};
    double t0 = isw_now_s();
    isw_cursor cur;
    isw_cursor_init(&cur, sw, &o);
    size_t cap = cur.max_chunk < ISW_SERIAL_MAX_CHUNK ? cur.max_chunk : ISW_SERIAL_MAX_CHUNK;
    double *vals = isw_alloc(cap * isw_sweep_max_item_nvals(sw) * sizeof *vals);
    double task_s = o.task_s > 0 ? o.task_s : 1.0, item_s = 0;
    size_t want = 1; /* the first task times one item */
    if (!vals) return isw_err_set(err, ISW_ERR_NOMEM, "scheduler: out of memory");
    isw_status st = ISW_OK;
    isw_task t;
    while (isw_cursor_take(&cur, want, &t)) {
        double ts = isw_now_s();
        st = fn(&t, vals, user, err);
        if (st != ISW_OK) break;
        double took = isw_now_s() - ts;
        s.busy_s += took;
        double per = took / (double)t.nitems;
        item_s = item_s > 0 ? 0.5 * (item_s + per) : per;
        want = item_s > 0 && task_s / item_s < (double)cap ? (size_t)(task_s / item_s) : cap;
        want = want ? want : 1;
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
    if (stats) *stats = s;
    return st;
}
