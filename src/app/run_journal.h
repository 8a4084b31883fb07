/* run_journal.h - the resume side of a run (run.h): what an existing OUT.h5 or OUT.h5.journal
 * means, the journal as the engine's extra sink, and the ordering of the end of a run (journal
 * fsync'd, cube renamed into place, then the journal removed), so a crash between any two
 * steps is recoverable by rerunning the same command. Rank 0 only. Private to src/app. */
#ifndef ISOSWEEP_RUN_JOURNAL_H
#define ISOSWEEP_RUN_JOURNAL_H

#include <stddef.h>

#include "isosweep/journal.h"
#include "isosweep/run.h"
#include "isosweep/status.h"
#include "isosweep/sweep.h"

typedef struct isw_run_journal {
    char path[4096];    /* OUT.h5.journal */
    const char *out;    /* OUT.h5 */
    isw_run_say_fn say; /* the resume note (unless quiet); may be NULL */
    void *say_user;
    int force, quiet;
    double interval_s; /* the job's checkpoint_interval_s */
    isw_journal_id id;
    isw_journal *j; /* open while the run goes */
    isw_lock *lock; /* the output's lock (borrowed), checked before every batch; NULL: none */
    isw_journal_scan scan;
    int resumed;  /* the journal was continued (scan is valid) */
    size_t syncs; /* this process's: batches fsync'd, bytes, time in the journal */
    uint64_t bytes;
    double busy_s;
} isw_run_journal;

/* Rank 0, before anything is read or written: take OUT.h5.lock (lock.h), with the journal
 * fenced on a takeover from a run that may still be alive; a takeover is said through o->say
 * unless quiet. *o->stop is set if the lock is lost later. Errors: isw_lock_acquire's. */
isw_status isw_run_lock(const isw_run_opts *o, isw_lock **lk, isw_err *err);

/* Set up rj for o->out with o's force, quiet and notes (borrowed). ISW_ERR_RANGE when the
 * path is too long. */
isw_status isw_run_journal_init(isw_run_journal *rj, const isw_run_opts *o, double interval_s,
                                const isw_journal_id *id, isw_err *err);

/* Before the engine: with force, remove OUT.h5 and its journal (the run starts over).
 * Otherwise an existing OUT.h5 must be a complete cube of this job and these records
 * (*complete = 1: nothing to do; a journal left by a crash after the cube's rename is
 * removed), or the run is refused with ISW_ERR_STALE. No OUT.h5: *complete = 0. */
isw_status isw_run_journal_check(isw_run_journal *rj, const isw_sweep *sw, int *complete,
                                 isw_err *err);

/* The engine hooks (user = rj): prepare continues an existing journal (replay into t) or
 * starts a new one; done removes it once the cube is in place. */
isw_status isw_run_journal_prepare(void *user, const isw_sweep *sw, isw_tally *t, isw_err *err);
isw_status isw_run_journal_done(void *user, isw_err *err);
/* The extra sink (isw_sink's on_item and flush). */
int isw_run_journal_on_item(void *user, size_t item, const double *vals, int rank, isw_err *err);
int isw_run_journal_flush(void *user, isw_err *err);

/* After the engine: sync and close whatever is still open. NULL-safe. */
isw_status isw_run_journal_close(isw_run_journal *rj, isw_err *err);

#endif
