/* engine.h - one whole sweep run on every rank: placement (bind.h), the input check across
 * ranks, the schedule (sched.h) with the kernel worker (worker.h), the reduction into a tally
 * (sweep.h) with progress reports, and the cube file (cube.h) written by rank 0. The run
 * pipeline (run.h) builds the sweep from a job and calls this; tests call it directly. */
#ifndef ISOSWEEP_ENGINE_H
#define ISOSWEEP_ENGINE_H

#include <signal.h>
#include <stdint.h>

#include "isosweep/bind.h"
#include "isosweep/cube.h"
#include "isosweep/sched.h"
#include "isosweep/sweep.h"

typedef struct isw_progress {
    size_t done, total; /* analyses */
    double elapsed_s;
    double rate_aps; /* analyses per second so far */
    double eta_s;    /* at that rate; 0 when done */
    int final;       /* the last report of the run */
} isw_progress;

typedef struct isw_engine_opts {
    const char *out_path;        /* the cube (required) */
    int force;                   /* overwrite an existing out_path */
    int threads;                 /* per rank; 0: OMP_NUM_THREADS or the rank's cores */
    int pin;                     /* pin threads to cores (default 1) */
    volatile sig_atomic_t *stop; /* a signal handler's flag (NULL: none) */
    double progress_interval_s;  /* 0: 5 s */
    void (*progress)(void *user, const isw_progress *p); /* rank 0; NULL: silent */
    void *progress_user;
    isw_sched_opts sched;       /* skip map, chunk limits (its stop is set from stop) */
    const isw_sink *extra_sink; /* rank 0: also gets every item (the resume journal); or NULL */
    isw_task_fn task;           /* NULL: the kernel (isw_worker_task with the sweep); tests
                                   and the master-capacity benchmark pass a fake */
    void *task_user;
    /* Resume hooks (rank 0; NULL: none). resume_prepare runs after the tally is
     * made and before the schedule: the items it applies to the tally (a journal's replay)
     * are skipped. resume_done runs after the cube is in place (the journal's removal). */
    isw_status (*resume_prepare)(void *user, const isw_sweep *sw, isw_tally *t, isw_err *err);
    isw_status (*resume_done)(void *user, isw_err *err);
    void *resume_user;
} isw_engine_opts;

/* Defaults: pin 1, progress every 5 s, scheduler defaults. out_path must be set. */
isw_engine_opts isw_engine_opts_default(void);

typedef struct isw_engine_result {
    isw_sched_stats sched;
    isw_binding binding;  /* this rank's */
    size_t analyses_done; /* rank 0 */
    uint64_t failed;      /* rank 0: analyses with ISW_FLAG_FAILED */
    uint64_t unsettled;   /* rank 0: analyses with ISW_FLAG_UNSETTLED */
    double wall_s;        /* the sweep, every rank's max */
    double busy;          /* fraction of ranks x wall spent computing (1: no rank ever
                             waited for work); a measure of the scheduler, not the machine */
    int ranks;
    int written; /* rank 0: the cube was written */
} isw_engine_result;

/* Collective. meta supplies the job text/hash, case grids, record names and sources; the
 * engine fills in times, ranks, threads, topology, binding and wall time. The cube is written
 * only when every analysis finished (complete = 1). Every rank returns the same status:
 * ISW_OK, ISW_ERR_INTERRUPTED (stopped by the flag; nothing written), ISW_ERR_EXISTS (the
 * output exists, checked before any work), ISW_ERR_STALE (ranks loaded different inputs) or
 * the first error (its text on rank 0, "rank N: ..." when a worker's). */
isw_status isw_engine_run(const isw_sweep *sw, const isw_engine_opts *o, const isw_cube_meta *meta,
                          isw_engine_result *res, isw_err *err);

#endif
