/* engine.c - a sweep run end to end on every rank: bind, agree on the inputs, schedule the
 * kernel worker, reduce on rank 0 with progress reports, write the cube on rank 0. */
#include "isosweep/engine.h"

#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "isosweep/worker.h"
#include "sched_impl.h"

isw_engine_opts isw_engine_opts_default(void)
{
    isw_engine_opts o;
    memset(&o, 0, sizeof o);
    o.pin = 1;
    o.progress_interval_s = 5.0;
    o.sched = isw_sched_opts_default();
    return o;
}

typedef struct run_sink {
    isw_tally *tally;
    const isw_sweep *sw;
    const isw_engine_opts *o;
    double t0, last;
    size_t done0; /* analyses already done when the run started (skipped items) */
} run_sink;

static void report(run_sink *s, int final)
{
    if (!s->o->progress) return;
    double now = isw_now_s();
    isw_progress p;
    p.done = s->tally->analyses_done;
    p.total = s->sw->nanalyses;
    p.elapsed_s = now - s->t0;
    size_t fresh = p.done - s->done0;
    p.rate_aps = p.elapsed_s > 0 ? (double)fresh / p.elapsed_s : 0.0;
    p.eta_s = p.rate_aps > 0 ? (double)(p.total - p.done) / p.rate_aps : 0.0;
    p.final = final;
    s->last = now;
    s->o->progress(s->o->progress_user, &p);
}

static int on_item(void *user, size_t item, const double *vals, int rank, isw_err *err)
{
    run_sink *s = user;
    if (isw_tally_apply(s->tally, s->sw, item, vals, NULL, err) != ISW_OK) return -1;
    const isw_sink *x = s->o->extra_sink;
    if (x && x->on_item && x->on_item(x->user, item, vals, rank, err) < 0) return -1;
    double iv = s->o->progress_interval_s > 0 ? s->o->progress_interval_s : 5.0;
    if (isw_now_s() - s->last >= iv) report(s, 0);
    return 0;
}

static int on_flush(void *user, isw_err *err)
{
    run_sink *s = user;
    const isw_sink *x = s->o->extra_sink;
    if (x && x->flush && x->flush(x->user, err) < 0) return -1;
    return 0;
}

static void utc_now(char *buf, size_t n)
{
    time_t t = time(NULL);
    struct tm tm;
    gmtime_r(&t, &tm);
    strftime(buf, n, "%Y-%m-%dT%H:%M:%SZ", &tm);
}

/* Every rank's binding with its host (the cube's /run/binding), gathered on rank 0. */
static isw_status gather_bindings(const isw_binding *b, char **all, isw_err *err)
{
    char mine[sizeof b->binding + 300], host[256] = "?";
    gethostname(host, sizeof host - 1);
    snprintf(mine, sizeof mine, "%s; host %s", b->binding, host);
    return isw_par_gather_text(mine, all, err);
}

/* Placement, then the checks every rank must pass together: the same inputs everywhere, an
 * output that may be written, the tally (rank 0: *tally, with the journal replayed). The
 * bindings of all ranks into *bindings (rank 0). Collective; every rank returns the same. */
static isw_status prepare(const isw_sweep *sw, const isw_engine_opts *o, isw_engine_result *r,
                          char **bindings, isw_tally **tally, isw_err *err)
{
    int nlocal, lrank;
    isw_par_local(&nlocal, &lrank);
    isw_status st = isw_bind_setup(o->threads, nlocal, lrank, o->pin, &r->binding, err);
    st = isw_par_agree(st, err);
    if (st != ISW_OK) return st;
    st = gather_bindings(&r->binding, bindings, err);
    st = isw_par_agree(st, err);
    if (st != ISW_OK) return st;
    st = isw_par_check_hash(isw_sweep_hash(sw), err);
    if (st != ISW_OK) return st;
    if (isw_par_rank() == 0) {
        st = isw_cube_check_output(o->out_path, o->force, err);
        if (st == ISW_OK) st = isw_tally_create(sw, tally, err);
        if (st == ISW_OK && o->resume_prepare) /* replay the journal */
            st = o->resume_prepare(o->resume_user, sw, *tally, err);
    }
    return isw_par_agree(st, err);
}

/* The sweep: schedule the task over every item not done yet, tally on rank 0 (tally is NULL
 * on the other ranks) with progress reports; the times and counts into r. Collective. */
static isw_status sweep(const isw_sweep *sw, const isw_engine_opts *o, isw_tally *tally,
                        isw_engine_result *r, isw_err *err)
{
    run_sink rs = {tally, sw, o, isw_now_s(), 0, 0};
    rs.last = rs.t0;
    isw_sink sink = {on_item, on_flush, &rs};
    isw_sched_opts so = o->sched;
    so.stop = o->stop;
    if (tally && o->resume_prepare) { /* what the journal had is done */
        rs.done0 = tally->analyses_done;
        if (!so.skip) so.skip = tally->item_done;
    }
    double t0 = isw_now_s();
    isw_task_fn fn = o->task ? o->task : isw_worker_task;
    void *fu = o->task ? o->task_user : (void *)sw;
    isw_status st = isw_sched_run(sw, fn, fu, &sink, &so, &r->sched, err);
    r->wall_s = isw_par_max(isw_now_s() - t0);
    double busy = isw_par_sum(r->sched.busy_s);
    r->busy = r->wall_s > 0 ? busy / ((double)r->ranks * r->wall_s) : 0.0;
    if (isw_par_rank() == 0) {
        r->analyses_done = tally->analyses_done;
        for (size_t i = 0; i < sw->def.ncases * sw->def.nlevels; i++) {
            r->failed += tally->failed[i];
            r->unsettled += tally->unsettled[i];
        }
        report(&rs, 1);
    }
    return isw_par_agree(st, err);
}

/* The cube, on rank 0, with the run's provenance (start time, bindings, r), then the resume
 * hook's cleanup. Collective. */
static isw_status write_output(const isw_sweep *sw, const isw_engine_opts *o,
                               const isw_cube_meta *meta, const isw_tally *tally, const char *start,
                               const char *bindings, isw_engine_result *r, isw_err *err)
{
    isw_status st = ISW_OK;
    if (isw_par_rank() == 0) {
        char end[32];
        utc_now(end, sizeof end);
        isw_cube_meta m = *meta;
        m.start_time = start;
        m.end_time = end;
        m.ranks = r->ranks;
        m.threads = r->binding.threads;
        m.topology = r->binding.topology;
        m.binding = bindings;
        m.wall_s = r->wall_s;
        m.complete = tally->items_done == sw->nitems;
        st = isw_cube_write(o->out_path, sw, tally, &m, o->force, err);
        r->written = st == ISW_OK;
        if (st == ISW_OK && o->resume_done) /* the journal is no longer needed */
            st = o->resume_done(o->resume_user, err);
    }
    return isw_par_agree(st, err);
}

isw_status isw_engine_run(const isw_sweep *sw, const isw_engine_opts *o, const isw_cube_meta *meta,
                          isw_engine_result *res, isw_err *err)
{
    isw_err local;
    if (!err) err = &local;
    isw_err_clear(err);
    isw_engine_result r;
    memset(&r, 0, sizeof r);
    r.ranks = isw_par_size();
    char start[32];
    utc_now(start, sizeof start);
    char *bindings = NULL;
    isw_tally *tally = NULL;
    isw_status st = prepare(sw, o, &r, &bindings, &tally, err);
    if (st == ISW_OK) st = sweep(sw, o, tally, &r, err);
    if (st == ISW_OK) st = write_output(sw, o, meta, tally, start, bindings, &r, err);
    isw_tally_free(tally);
    isw_free(bindings);
    if (res) *res = r;
    return st;
}
