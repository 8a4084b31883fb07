/* run_journal.c - the resume rules of a run (run_journal.h). */
#include "run_journal.h"

#include <errno.h>
#include <inttypes.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <xxhash.h>

#include "isosweep/cube.h"
#include "isosweep/faults.h"

static int exists(const char *path)
{
    struct stat sb;
    return lstat(path, &sb) == 0;
}

isw_status isw_run_lock(const isw_run_opts *o, isw_lock **lk, isw_err *err)
{
    char jpath[4200], note[1024];
    snprintf(jpath, sizeof jpath, "%s.journal", o->out);
    const char *fence[] = {jpath, NULL};
    /* A drain takes about one task (a second); a stale run still alive 10 s after losing the
     * output is stuck (an unreachable rank) and ends itself. */
    isw_lock_opts lo = {0, fence, o->stop, 10.0};
    isw_status st = isw_lock_acquire(o->out, &lo, lk, note, sizeof note, err);
    if (st == ISW_OK && note[0] && !o->quiet && o->say) o->say(o->say_user, note);
    return st;
}

isw_status isw_run_journal_init(isw_run_journal *rj, const isw_run_opts *o, double interval_s,
                                const isw_journal_id *id, isw_err *err)
{
    memset(rj, 0, sizeof *rj);
    if ((size_t)snprintf(rj->path, sizeof rj->path, "%s.journal", o->out) >= sizeof rj->path - 8)
        return isw_err_set(err, ISW_ERR_RANGE, "%s: path too long", o->out);
    rj->out = o->out;
    rj->say = o->say;
    rj->say_user = o->say_user;
    rj->force = o->force;
    rj->quiet = o->quiet;
    rj->interval_s = interval_s;
    rj->id = *id;
    return ISW_OK;
}

/* Is the cube at rj->out the complete result of this sweep? ISW_OK, or ISW_ERR_STALE with
 * what differs. */
static isw_status cube_matches(const isw_run_journal *rj, const isw_sweep *sw, isw_err *err)
{
    isw_cube *c = NULL;
    isw_err e = {ISW_OK, ""};
    if (isw_cube_open(rj->out, &c, &e) != ISW_OK)
        return isw_err_set(err, ISW_ERR_STALE,
                           "%s exists and is not a readable isosweep cube (%s); use --force to "
                           "replace it",
                           rj->out, e.msg);
    char want[32];
    snprintf(want, sizeof want, "%016" PRIx64, rj->id.job_hash);
    isw_status st = ISW_OK;
    const isw_sweep_def *d = &sw->def;
    if (!c->job_hash || strcmp(c->job_hash, want) != 0) {
        st = isw_err_set(err, ISW_ERR_STALE,
                         "%s is the cube of another job (job hash %s, this job %s); use "
                         "--force to replace it",
                         rj->out, c->job_hash ? c->job_hash : "none", want);
    } else if (c->ncases != d->ncases || c->nlevels != d->nlevels || c->nrecords != d->nrecords) {
        st = isw_err_set(err, ISW_ERR_STALE,
                         "%s: %zu cases x %zu records x %zu levels, the job now has %zu x %zu x "
                         "%zu; use --force to replace it",
                         rj->out, c->ncases, c->nrecords, c->nlevels, d->ncases, d->nrecords,
                         d->nlevels);
    } else if (!c->complete) {
        st = isw_err_set(err, ISW_ERR_STALE, "%s is an incomplete cube; use --force to replace it",
                         rj->out);
    } else {
        for (size_t r = 0; r < d->nrecords && st == ISW_OK; r++) {
            double sc = d->record_scale ? d->record_scale[r] : 1.0;
            uint64_t h = d->acc_g ? XXH3_64bits(d->acc_g[r], d->npts[r] * sizeof(double)) : 0;
            if (memcmp(&sc, &c->record_scale[r], sizeof sc) != 0 || h != c->record_hash[r] ||
                (d->npts && c->record_npts[r] != d->npts[r]))
                st = isw_err_set(err, ISW_ERR_STALE,
                                 "%s: record %zu (%s) differs from the one the cube was made "
                                 "with (samples or scale changed); use --force to recompute",
                                 rj->out, r + 1, c->record_name ? c->record_name[r] : "?");
        }
    }
    isw_cube_free(c);
    return st;
}

isw_status isw_run_journal_check(isw_run_journal *rj, const isw_sweep *sw, int *complete,
                                 isw_err *err)
{
    *complete = 0;
    if (rj->force) {
        /* Start over: the old cube and journal go now, so that while this run goes, OUT.h5
         * does not exist and the journal is the only (recognisably partial) state. */
        if (unlink(rj->out) != 0 && errno != ENOENT)
            return isw_err_set(err, ISW_ERR_IO, "%s: %s", rj->out, strerror(errno));
        return isw_journal_remove(rj->path, err);
    }
    if (!exists(rj->out)) return ISW_OK;
    isw_status st = cube_matches(rj, sw, err);
    if (st != ISW_OK) return st;
    *complete = 1;
    if (exists(rj->path)) {
        /* A crash after the cube's rename and before the journal's removal. */
        isw_journal_id have;
        isw_err e = {ISW_OK, ""};
        if (isw_journal_read_id(rj->path, &have, &e) == ISW_OK && have.job_hash == rj->id.job_hash)
            st = isw_journal_remove(rj->path, err);
    }
    return st;
}

isw_status isw_run_journal_prepare(void *user, const isw_sweep *sw, isw_tally *t, isw_err *err)
{
    isw_run_journal *rj = user;
    isw_status st = isw_lock_check(rj->lock, err); /* the output is still ours */
    if (st != ISW_OK) return st;
    rj->resumed = exists(rj->path);
    if (rj->resumed)
        st = isw_journal_resume(rj->path, &rj->id, sw, t, rj->interval_s, &rj->j, &rj->scan, err);
    else
        st = isw_journal_create(rj->path, &rj->id, sw, rj->interval_s, &rj->j, err);
    if (st != ISW_OK) return st;
    isw_journal_set_lock(rj->j, rj->lock);
    if (!rj->resumed) return ISW_OK;
    if (!rj->quiet && rj->say) {
        char line[sizeof rj->path + 256], torn[80] = "";
        if (rj->scan.torn_bytes)
            snprintf(torn, sizeof torn, "; dropped a torn last record (%llu bytes)",
                     (unsigned long long)rj->scan.torn_bytes);
        snprintf(line, sizeof line, "resuming from %s: %zu of %zu work items (%zu analyses) done%s",
                 rj->path, rj->scan.records, sw->nitems, rj->scan.analyses, torn);
        rj->say(rj->say_user, line);
    }
    return ISW_OK;
}

static void keep_stats(isw_run_journal *rj)
{
    if (!rj->j) return;
    rj->syncs = isw_journal_syncs(rj->j);
    isw_journal_stats(rj->j, &rj->bytes, &rj->busy_s);
}

isw_status isw_run_journal_done(void *user, isw_err *err)
{
    isw_run_journal *rj = user;
    isw_faults_point("cube-renamed");
    keep_stats(rj);
    isw_status st = isw_journal_close(rj->j, err);
    rj->j = NULL;
    if (st == ISW_OK) st = isw_journal_remove(rj->path, err);
    return st;
}

int isw_run_journal_on_item(void *user, size_t item, const double *vals, int rank, isw_err *err)
{
    (void)rank;
    isw_run_journal *rj = user;
    return rj->j && isw_journal_append(rj->j, item, vals, err) != ISW_OK ? -1 : 0;
}

int isw_run_journal_flush(void *user, isw_err *err)
{
    isw_run_journal *rj = user;
    return rj->j && isw_journal_sync(rj->j, err) != ISW_OK ? -1 : 0;
}

isw_status isw_run_journal_close(isw_run_journal *rj, isw_err *err)
{
    if (!rj) return ISW_OK;
    keep_stats(rj);
    isw_status st = isw_journal_close(rj->j, err);
    rj->j = NULL;
    return st;
}
