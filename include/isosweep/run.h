/* run.h - `isosweep run`'s pipeline: a job file -> its scaled suite (suite.h) -> the sweep
 * (sweep.h) -> the engine on every rank (engine.h), with the resume journal (journal.h) as a
 * second sink -> the fragility cube (cube.h); and the run-time estimate `isosweep check` prints.
 *
 * Every rank loads the same job and records (the engine checks a hash of the inputs across
 * ranks). The resume rules: with force, an existing OUT.h5 and its journal are removed and the
 * run starts over; otherwise an existing OUT.h5 must be the complete cube of this job and these
 * records (then nothing is run), and an existing OUT.h5.journal of this job and records is
 * continued. The end of a run is ordered so that a crash between any two steps is recovered by
 * running again: journal fsync'd, cube renamed into place, journal removed.
 *
 * The library never prints: rank 0's notes (resuming, a warning) go to the caller's say
 * function, the progress reports to its progress function. */
#ifndef ISOSWEEP_RUN_H
#define ISOSWEEP_RUN_H

#include <signal.h>
#include <stddef.h>
#include <stdint.h>

#include "isosweep/engine.h"
#include "isosweep/job.h"
#include "isosweep/lock.h"
#include "isosweep/recsrc.h"
#include "isosweep/status.h"
#include "isosweep/suite.h"
#include "isosweep/sweep.h"
#include "isosweep/worker.h"

/* A note for the user: one line, without the program's prefix or a newline. */
typedef void (*isw_run_say_fn)(void *user, const char *line);

typedef struct isw_run_opts {
    const char *out; /* OUT.h5 (required) */
    int force;       /* replace an existing OUT.h5 and journal: start over */
    int journal;     /* keep the resume journal OUT.h5.journal (1); 0: not resumable */
    int bench;       /* prepared for isw_run_bench only: OUT.h5 is not looked at */
    int quiet;       /* no resume note */
    int threads;     /* per rank; 0: OMP_NUM_THREADS or the rank's cores */
    int pin;         /* pin threads to cores (1) */
    double progress_interval_s;
    volatile sig_atomic_t *stop; /* a signal handler's flag (NULL: none); stopped: resumable */
    void (*progress)(void *user, const isw_progress *p); /* rank 0; NULL: silent */
    void *progress_user;
    isw_run_say_fn say; /* rank 0's notes; NULL: none */
    void *say_user;
} isw_run_opts;

/* Defaults: journal 1, pin 1, progress every 5 s, everything else 0 or NULL. */
isw_run_opts isw_run_opts_default(void);

/* A sweep over a job's cases and levels and a suite's scaled records, with the sample-pointer
 * arrays it borrows from the suite's records (the suite must outlive it). */
typedef struct isw_run_sweep {
    const double **acc;
    size_t *npts;
    double *dt;
    isw_sweep sw;
} isw_run_sweep;

/* Errors: ISW_ERR_NOMEM, isw_sweep_init's. rs is always safe to free after. */
isw_status isw_run_make_sweep(const isw_job *job, const isw_suite *s, isw_run_sweep *rs,
                              isw_err *err);
void isw_run_sweep_free(isw_run_sweep *rs); /* safe on a zeroed one */

/* A prepared run: everything the engine needs, loaded on every rank. */
typedef struct isw_run {
    isw_job *job;
    char **paths; /* a files source's record files (isw_suite_job_files), else NULL */
    size_t npaths;
    isw_suite suite;
    isw_run_sweep rs;                   /* rs.sw is the sweep */
    const char **grid, **rname, **rsrc; /* the cube's per-case grid and per-record names */
    isw_lock *lock; /* rank 0: OUT.h5's lock (lock.h), held until isw_run_free; else NULL */
} isw_run;

/* Collective. Load the job at job_path; on rank 0 refuse at once a missing or read-only folder
 * of OUT.h5, and an existing OUT.h5 unless the journal or force leaves it to the resume rules
 * (bench: OUT.h5 is not looked at); resolve, load and scale the records; build the sweep.
 * Every rank returns the same status; the message is rank 0's (a records resolution error is
 * prefixed with the job's path and "[records]").
 * isw_run_free(r) afterwards, whatever the outcome. */
isw_status isw_run_prepare(const char *job_path, const isw_run_opts *o, isw_run *r, isw_err *err);
void isw_run_free(isw_run *r); /* NULL-safe, and safe on a zeroed run */

typedef struct isw_run_result {
    isw_engine_result engine; /* zero when complete */
    int complete;             /* OUT.h5 was already this job's complete cube: nothing was run */
    size_t replayed;          /* analyses taken from the journal (they took no time) */
    size_t journal_syncs;     /* rank 0: journal batches fsync'd, bytes, time spent in it */
    uint64_t journal_bytes;
    double journal_busy_s;
} isw_run_result;

/* Collective, after isw_run_prepare succeeded. The resume verdict (with o->journal), then the
 * engine, then the end-of-run ordering; the cube carries the job's text and hash, the record
 * names and sources and, for a built-in suite, its generator (when that cannot be described the
 * cube goes without it and rank 0 says so). Returns the engine's statuses (ISW_ERR_INTERRUPTED
 * when stopped: the work so far is in the journal), ISW_ERR_STALE (OUT.h5 or the journal
 * belongs to another job or other records, or is not readable), the journal's errors. */
isw_status isw_run_execute(isw_run *r, const isw_run_opts *o, isw_run_result *res, isw_err *err);

/* One rank only: the job's own analyses through the bare kernel and through the engine on the
 * same threads (isw_bench_engine), after placing the threads (isw_bind_setup); *b is the
 * placement. Errors: those of the placement and the benchmark. */
isw_status isw_run_bench(const isw_run *r, int threads, int pin, isw_bench_engine_result *res,
                         isw_binding *b, isw_err *err);

typedef struct isw_run_estimate_result {
    size_t nrec;    /* records loaded */
    double total_s; /* estimated wall time of the whole job on this machine */
    double prep_s;  /* of which: loading (or generating) and scaling the records */
    long cores;     /* this machine's online cores, as the operating system tells them */
} isw_run_estimate_result;

/* The estimate from a short calibration: the job's suite is made as by a run (paths as for
 * isw_suite_from_job), up to 8 work items spread over the job are run through the kernel on one
 * thread, and the time per analysis is scaled by the job's analyses and this machine's cores.
 * Errors: isw_suite_from_job's, the kernel's, ISW_ERR_NOMEM. */
isw_status isw_run_estimate(const isw_job *job, char *const *paths, size_t npaths,
                            isw_run_estimate_result *e, isw_err *err);

/* What `check` says about a job's size: the records (the built-in suite's count from the job,
 * files counted by the resolver, a library's known only once read), the analyses, and with
 * estimate the estimate (then every source's records are read and known). skipped (may be
 * NULL) is told the files a records folder skips. Errors: those of the records, unprefixed. */
typedef struct isw_run_plan {
    size_t nrec;
    int rec_known;
    size_t analyses; /* when rec_known, else 0 */
    int est_known;
    isw_run_estimate_result est;
} isw_run_plan;

isw_status isw_run_plan_job(const isw_job *job, int estimate, isw_recsrc_note_fn skipped,
                            void *user, isw_run_plan *p, isw_err *err);

#endif
