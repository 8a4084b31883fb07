/* sched.h - who computes which work items: a serial loop, or MPI master-worker dynamic
 * self-scheduling (rank 0 is the master and computes too). Both back-ends call the same task
 * function and deliver every finished item, in completion order, to one sink on rank 0, which
 * is where the cube reduction and the resume journal hook in. No MPI type appears here:
 * src/par/sched_mpi.c is the only file that includes <mpi.h>. Without MPI support compiled in,
 * or in a run of one rank, isw_sched_run is the serial loop.
 *
 * Rank 0 hands out tasks (contiguous item ranges) whose size shrinks toward the end (guided:
 * remaining / (2 x ranks), at least 1, at most about task_s seconds of work), keeps up to two
 * tasks queued at each worker so a worker never waits for the master, and runs one item at a
 * time itself between polls. */
#ifndef ISOSWEEP_SCHED_H
#define ISOSWEEP_SCHED_H

#include <signal.h>
#include <stddef.h>
#include <stdint.h>

#include "isosweep/status.h"
#include "isosweep/sweep.h"

/* A contiguous range of work items [item0, item0 + nitems). */
typedef struct isw_task {
    size_t item0;
    size_t nitems;
} isw_task;

/* Compute a task's result blocks, laid end to end, into vals (isw_sweep_range_nvals doubles).
 * Called by one thread of a rank at a time (it may run OpenMP inside). Returns ISW_OK or an
 * error with its text in err; on a worker rank the text travels to rank 0 as "rank N: ...". */
typedef isw_status (*isw_task_fn)(const isw_task *t, double *vals, void *user, isw_err *err);

/* Where finished items go: rank 0 only, one thread, completion order (not item order).
 * on_item returns 0 on success, < 0 to abort the run (text in err): nothing more is handed
 * out, items in flight are received and dropped, and on_item is not called again.
 * flush is called once when the schedule ends, finished or stopped (may be NULL); it returns
 * 0 or < 0 with err set. vals holds isw_sweep_item_nvals(item) doubles, borrowed. */
typedef struct isw_sink {
    int (*on_item)(void *user, size_t item, const double *vals, int rank, isw_err *err);
    int (*flush)(void *user, isw_err *err);
    void *user;
} isw_sink;

typedef struct isw_sched_opts {
    const uint8_t *skip;         /* [nitems]: items already done (resume), or NULL */
    volatile sig_atomic_t *stop; /* set (by a signal handler): rank 0 stops handing out
                                    work, collects what is in flight, and the run returns
                                    ISW_ERR_INTERRUPTED; NULL: never */
    size_t max_chunk;            /* items per task at most; 0: as memory allows (16 MiB
                                    of results per task) */
    int master_computes;         /* rank 0 computes items too (default 1: -1 means no) */
    int queue_depth;             /* tasks kept queued per worker: 0 means 2 */
    double task_s;               /* aim for tasks of about this much work, s (0: 1 s),
                                    judged from rank 0's own item times, so results and
                                    progress flow steadily and a killed worker loses
                                    little; chunks are 1 item until rank 0 has timed one */
} isw_sched_opts;

/* Defaults: no skip, no stop flag, chunk by memory, master computes, depth 2. */
isw_sched_opts isw_sched_opts_default(void);

typedef struct isw_sched_stats {
    size_t tasks;         /* tasks handed out (the master's own included) */
    size_t items_master;  /* items rank 0 computed */
    size_t items_workers; /* items the other ranks computed */
    double wall_s;        /* time inside the scheduler on this rank */
    double busy_s;        /* time this rank spent inside the task function */
} isw_sched_stats;

/* Run every item of sw not in opts->skip. Collective over all ranks when MPI is running: each
 * rank calls it with the same sw (check with isw_par_check_hash first). sink is used on rank 0
 * and ignored elsewhere. Returns on rank 0: ISW_OK when all items reached the sink,
 * ISW_ERR_INTERRUPTED after a stop (drained, flushed), or the first error (a task's, prefixed
 * "rank N: ", the sink's, or ISW_ERR_MPI). On other ranks: ISW_OK, or their own task's error
 * (already sent to rank 0). stats may be NULL; filled on every rank (counts on rank 0). */
isw_status isw_sched_run(const isw_sweep *sw, isw_task_fn fn, void *user, const isw_sink *sink,
                         const isw_sched_opts *opts, isw_sched_stats *stats, isw_err *err);

/* The same two back-ends by name (isw_sched_run picks MPI when more than one rank runs). */
isw_status isw_sched_run_serial(const isw_sweep *sw, isw_task_fn fn, void *user,
                                const isw_sink *sink, const isw_sched_opts *opts,
                                isw_sched_stats *stats, isw_err *err);
isw_status isw_sched_run_mpi(const isw_sweep *sw, isw_task_fn fn, void *user, const isw_sink *sink,
                             const isw_sched_opts *opts, isw_sched_stats *stats, isw_err *err);

/* The guided chunk size: max(1, remaining / (2 nranks)), at most max_chunk. Pure. */
size_t isw_sched_chunk(size_t remaining, int nranks, size_t max_chunk);

/* Process-wide parallel runtime (MPI when compiled in). isw_par_init initialises MPI with
 * MPI_THREAD_FUNNELED (a singleton run without mpiexec is one rank); call it first in main and
 * isw_par_finalize last. Without MPI they do nothing and there is one rank. */
isw_status isw_par_init(int *argc, char ***argv, isw_err *err);
void isw_par_finalize(void);
int isw_par_rank(void);
int isw_par_size(void);
/* Ranks on this node and this rank's index among them (for thread placement). */
void isw_par_local(int *nlocal, int *local_rank);
/* Collective: every rank passes its status; all return ISW_OK only if all were ISW_OK, else
 * the lowest failing rank's status, with err on rank 0 holding "rank N: its message" (its
 * own message when N is 0). Lets every rank stop together after a local failure. */
isw_status isw_par_agree(isw_status st, isw_err *err);
/* Collective: refuse (ISW_ERR_STALE on every rank) unless every rank computed the same hash
 * of its inputs. */
isw_status isw_par_check_hash(uint64_t h, isw_err *err);
/* Collective: rank 0 receives every rank's text joined as "rank 0: ...\nrank 1: ...";
 * *all is NULL elsewhere. Free with isw_free. */
isw_status isw_par_gather_text(const char *mine, char **all, isw_err *err);
/* Collective max and sum of a double over ranks (wall and busy times). */
double isw_par_max(double x);
double isw_par_sum(double x);

#endif
