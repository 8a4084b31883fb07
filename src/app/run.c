/* run.c - `isosweep run`'s pipeline and its estimate (run.h). */
#include "isosweep/run.h"

#include <inttypes.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "isosweep/bind.h"
#include "isosweep/cube.h"
#include "isosweep/progress.h"
#include "isosweep/reclib.h"
#include "isosweep/sched.h"
#include "run_journal.h"

isw_run_opts isw_run_opts_default(void)
{
    isw_run_opts o;
    memset(&o, 0, sizeof o);
    o.journal = 1;
    o.pin = 1;
    o.progress_interval_s = 5.0;
    return o;
}

isw_status isw_run_make_sweep(const isw_job *job, const isw_suite *s, isw_run_sweep *rs,
                              isw_err *err)
{
    size_t nrec = s->nrec;
    memset(rs, 0, sizeof *rs);
    rs->acc = isw_calloc(nrec, sizeof *rs->acc);
    rs->npts = isw_calloc(nrec, sizeof *rs->npts);
    rs->dt = isw_calloc(nrec, sizeof *rs->dt);
    if (!rs->acc || !rs->npts || !rs->dt) return isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
    for (size_t r = 0; r < nrec; r++) {
        rs->acc[r] = s->recs[r]->acc_g;
        rs->npts[r] = s->recs[r]->npts;
        rs->dt[r] = s->recs[r]->dt_s;
    }
    isw_sweep_def d;
    memset(&d, 0, sizeof d);
    d.cases = job->cases;
    d.ncases = job->ncases;
    d.levels_g = job->levels_g;
    d.nlevels = job->nlevels;
    d.acc_g = rs->acc;
    d.npts = rs->npts;
    d.dt_s = rs->dt;
    d.record_scale = s->factor;
    d.nrecords = nrec;
    d.g_mps2 = job->g_mps2;
    memcpy(d.ds, job->ds, sizeof d.ds);
    d.kopts = job->kopts;
    d.cases_per_item = job->cases_per_item;
    d.keep_peaks = job->keep_peaks;
    return isw_sweep_init(&rs->sw, &d, err);
}

void isw_run_sweep_free(isw_run_sweep *rs)
{
    isw_free(rs->acc);
    isw_free(rs->npts);
    isw_free(rs->dt);
    memset(rs, 0, sizeof *rs);
}

/* The job, the output check and the scaled records: the inputs every rank must agree on. */
static isw_status load_inputs(const char *job_path, const isw_run_opts *o, isw_run *r, isw_err *err)
{
    isw_status st = isw_job_load(job_path, &r->job, err);
    /* Refuse an existing output before the records are generated or read (the engine checks
     * again, and the final link() refuses atomically); with the journal or force an existing
     * OUT.h5 is judged by the resume rules once the records are loaded. */
    if (st == ISW_OK && isw_par_rank() == 0 && !o->bench)
        st = isw_cube_check_output(o->out, o->force || o->journal, err);
    if (st == ISW_OK && isw_par_rank() == 0 && !o->bench) /* one writer per output */
        st = isw_run_lock(o, &r->lock, err);
    st = isw_par_agree(st, err); /* a second run on the output is refused at once */
    if (st == ISW_OK && r->job->records.source == ISW_RECSRC_FILES) {
        st = isw_suite_job_files(r->job, NULL, NULL, &r->paths, &r->npaths, err);
        if (st != ISW_OK) {
            char m[sizeof err->msg];
            snprintf(m, sizeof m, "%s", err->msg);
            isw_err_set(err, st, "%s: [records]: %s", r->job->path, m);
        }
    }
    if (st == ISW_OK) st = isw_suite_from_job(r->job, r->paths, r->npaths, &r->suite, err);
    return st;
}

isw_status isw_run_prepare(const char *job_path, const isw_run_opts *o, isw_run *r, isw_err *err)
{
    memset(r, 0, sizeof *r);
    isw_status st = load_inputs(job_path, o, r, err);
    /* Every rank stops here together if any could not load its inputs. */
    st = isw_par_agree(st, err);
    if (st != ISW_OK) return st;
    const isw_job *job = r->job;
    size_t nrec = r->suite.nrec;
    st = isw_run_make_sweep(job, &r->suite, &r->rs, err);
    r->grid = isw_calloc(job->ncases, sizeof *r->grid);
    r->rname = isw_calloc(nrec, sizeof *r->rname);
    r->rsrc = isw_calloc(nrec, sizeof *r->rsrc);
    if (st == ISW_OK && (!r->grid || !r->rname || !r->rsrc))
        st = isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
    if (st == ISW_OK) {
        for (size_t i = 0; i < nrec; i++) {
            r->rname[i] = r->suite.recs[i]->name;
            r->rsrc[i] = r->suite.recs[i]->source;
        }
        for (size_t i = 0; i < job->ncases; i++)
            r->grid[i] = job->grids[job->case_grid[i]];
    }
    return isw_par_agree(st, err);
}

void isw_run_free(isw_run *r)
{
    if (!r) return;
    isw_run_sweep_free(&r->rs);
    isw_free(r->grid);
    isw_free(r->rname);
    isw_free(r->rsrc);
    isw_suite_free(&r->suite);
    isw_job_paths_free(r->paths, r->npaths);
    isw_job_free(r->job);
    isw_lock_release(r->lock);
    memset(r, 0, sizeof *r);
}

/* The built-in suite's generator for the cube, or NULL: a generator that fails here leaves the
 * cube right but without its description, which is said (warn: rank 0), never dropped. */
static char *describe_records(const isw_job *job, const isw_run_opts *o, int warn)
{
    char *text = NULL;
    isw_err err = {ISW_OK, ""};
    if (isw_suite_job_generator(job, &text, &err) != ISW_OK && warn && o->say) {
        char line[sizeof err.msg + 64];
        snprintf(line, sizeof line, "warning: the cube gets no /records generator: %s", err.msg);
        o->say(o->say_user, line);
    }
    return text;
}

/* The resume verdict before the engine (rank 0's, for all): the journal's identity is the
 * sweep, the job's hash and the records' hashes with their factors. */
static isw_status journal_start(const isw_run *r, const isw_run_opts *o, isw_run_journal *rj,
                                int *complete, isw_err *err)
{
    const isw_sweep *sw = &r->rs.sw;
    size_t nrec = r->suite.nrec;
    isw_status st = ISW_OK;
    uint64_t *rh = isw_calloc(nrec ? nrec : 1, sizeof *rh);
    if (!rh) {
        st = isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
    } else {
        for (size_t i = 0; i < nrec; i++)
            rh[i] = isw_record_hash(r->suite.recs[i]);
        isw_journal_id jid = isw_journal_id_make(
            sw, isw_job_hash(r->job), isw_journal_records_hash(rh, r->suite.factor, nrec));
        isw_free(rh);
        st = isw_run_journal_init(rj, o, r->job->checkpoint_interval_s, &jid, err);
        rj->lock = r->lock;
    }
    if (isw_par_rank() == 0 && st == ISW_OK) st = isw_run_journal_check(rj, sw, complete, err);
    st = isw_par_agree(st, err);
    *complete = isw_par_max((double)*complete) > 0;
    return st;
}

static isw_engine_opts engine_opts(const isw_run_opts *o)
{
    isw_engine_opts e = isw_engine_opts_default();
    e.out_path = o->out;
    e.force = o->force;
    e.threads = o->threads;
    e.pin = o->pin;
    e.stop = o->stop;
    e.progress_interval_s = o->progress_interval_s;
    e.progress = o->progress;
    e.progress_user = o->progress_user;
    return e;
}

/* The engine, then (rank 0, with the journal) the journal closed: its error counts unless the
 * engine's came first. */
static isw_status run_engine(const isw_run *r, const isw_run_opts *o, const isw_engine_opts *eo,
                             const isw_cube_meta *m, isw_run_journal *rj, isw_run_result *res,
                             isw_err *err)
{
    isw_status st = isw_engine_run(&r->rs.sw, eo, m, &res->engine, err);
    if (isw_par_rank() == 0 && o->journal) {
        isw_err cerr = {ISW_OK, ""};
        isw_status cs = isw_run_journal_close(rj, &cerr);
        if (cs != ISW_OK && (st == ISW_OK || st == ISW_ERR_INTERRUPTED)) {
            st = cs;
            *err = cerr;
        }
    }
    return st;
}

isw_status isw_run_execute(isw_run *r, const isw_run_opts *o, isw_run_result *res, isw_err *err)
{
    memset(res, 0, sizeof *res);
    const isw_job *job = r->job;
    char hash[32];
    snprintf(hash, sizeof hash, "%016" PRIx64, isw_job_hash(job));
    isw_cube_meta m;
    memset(&m, 0, sizeof m);
    m.job_text = job->text;
    m.job_path = job->path;
    m.job_hash = hash;
    m.case_grid = r->grid;
    m.record_name = r->rname;
    m.record_source = r->rsrc;
    isw_suite_job_meta(job, &m);
    char *gen = describe_records(job, o, isw_par_rank() == 0);
    m.records_generator = gen;
    m.lock = r->lock;
    isw_engine_opts eo = engine_opts(o);
    /* The resume journal is the engine's second sink (run_journal.h). */
    isw_run_journal rj;
    memset(&rj, 0, sizeof rj);
    isw_sink jsink = {isw_run_journal_on_item, isw_run_journal_flush, &rj};
    isw_status st = ISW_OK;
    if (o->journal) {
        st = journal_start(r, o, &rj, &res->complete, err);
        eo.extra_sink = &jsink;
        eo.resume_prepare = isw_run_journal_prepare;
        eo.resume_done = isw_run_journal_done;
        eo.resume_user = &rj;
    }
    if (st == ISW_OK && !res->complete) st = run_engine(r, o, &eo, &m, &rj, res, err);
    res->replayed = rj.scan.analyses;
    res->journal_syncs = rj.syncs;
    res->journal_bytes = rj.bytes;
    res->journal_busy_s = rj.busy_s;
    isw_free(gen);
    return st;
}

isw_status isw_run_bench(const isw_run *r, int threads, int pin, isw_bench_engine_result *res,
                         isw_binding *b, isw_err *err)
{
    isw_status st = isw_bind_setup(threads, 1, 0, pin, b, err);
    return st == ISW_OK ? isw_bench_engine(&r->rs.sw, 0.0, res, err) : st;
}

/* Time up to 8 work items spread evenly over the item range (items vary by record and case)
 * on this thread: *t_s for *nan analyses. */
static isw_status time_items(const isw_sweep *sw, double *t_s, size_t *nan, isw_err *err)
{
    size_t ns = sw->nitems < 8 ? sw->nitems : 8, maxa = 0;
    for (size_t k = 0; k < ns; k++) {
        size_t a = isw_sweep_item_analyses(sw, (2 * k + 1) * sw->nitems / (2 * ns));
        maxa = a > maxa ? a : maxa;
    }
    isw_iso *sets = isw_alloc(maxa * sizeof *sets);
    double *scales = isw_alloc(maxa * sizeof *scales);
    isw_result *res = isw_alloc(maxa * sizeof *res);
    double *vals = isw_alloc(maxa * ISW_SWEEP_NVALS * sizeof *vals);
    isw_status st = ISW_OK;
    if (!sets || !scales || !res || !vals) st = isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
    *t_s = 0;
    *nan = 0;
    for (size_t k = 0; st == ISW_OK && k < ns; k++) {
        size_t item = (2 * k + 1) * sw->nitems / (2 * ns);
        size_t a = isw_sweep_item_analyses(sw, item);
        double t1 = isw_now_s();
        st = isw_sweep_run_analyses(sw, item, 0, a, sets, scales, res, vals, err);
        *t_s += isw_now_s() - t1;
        *nan += a;
        isw_progress_report("timing a sample of the work items", (double)k + 1, (double)ns);
    }
    isw_free(sets);
    isw_free(scales);
    isw_free(res);
    isw_free(vals);
    return st;
}

isw_status isw_run_estimate(const isw_job *job, char *const *paths, size_t npaths,
                            isw_run_estimate_result *e, isw_err *err)
{
    memset(e, 0, sizeof *e);
    isw_suite s;
    isw_run_sweep rs;
    memset(&rs, 0, sizeof rs);
    double t0 = isw_now_s();
    isw_status st = isw_suite_from_job(job, paths, npaths, &s, err);
    e->prep_s = isw_now_s() - t0;
    if (st == ISW_OK) st = isw_run_make_sweep(job, &s, &rs, err);
    double tsum = 0;
    size_t nan = 0;
    if (st == ISW_OK) st = time_items(&rs.sw, &tsum, &nan, err);
    if (st == ISW_OK) {
        e->cores = sysconf(_SC_NPROCESSORS_ONLN);
        long cores = e->cores > 0 ? e->cores : 1;
        e->nrec = s.nrec;
        e->total_s = e->prep_s + tsum / (double)nan * (double)rs.sw.nanalyses / (double)cores;
    }
    isw_run_sweep_free(&rs);
    isw_suite_free(&s);
    return st;
}

isw_status isw_run_plan_job(const isw_job *job, int estimate, isw_recsrc_note_fn skipped,
                            void *user, isw_run_plan *p, isw_err *err)
{
    memset(p, 0, sizeof *p);
    char **paths = NULL;
    size_t npaths = 0;
    isw_status st = ISW_OK;
    p->rec_known = 1;
    if (job->records.source == ISW_RECSRC_SYNTH) {
        p->nrec = job->records.count;
    } else if (job->records.source == ISW_RECSRC_FILES) {
        st = isw_suite_job_files(job, skipped, user, &paths, &npaths, err);
        p->nrec = npaths;
    } else {
        p->rec_known = 0; /* a library's count is known once it is read (by the estimate) */
    }
    if (st == ISW_OK && estimate) {
        st = isw_run_estimate(job, paths, npaths, &p->est, err);
        p->nrec = p->est.nrec;
        p->est_known = p->rec_known = st == ISW_OK;
    }
    isw_job_paths_free(paths, npaths);
    if (st == ISW_OK && p->rec_known) p->analyses = isw_job_analyses(job, p->nrec);
    return st;
}
