/* worker.h - one rank's share of a sweep: a task's items run through the kernel by OpenMP
 * threads (parallel for, dynamic, over batches of analyses that share one record). No MPI. */
#ifndef ISOSWEEP_WORKER_H
#define ISOSWEEP_WORKER_H

#include "isosweep/sched.h"
#include "isosweep/sweep.h"

/* Largest batch of analyses per kernel call: one kernel group (its scratch arrays are on the
 * heap, one set per thread). */
#define ISW_WORKER_MAX_BATCH ISW_LANES

/* An isw_task_fn: user is the const isw_sweep * (whose records must be loaded). Runs items
 * [t->item0, +t->nitems) with omp_get_max_threads() threads into vals. Errors: the kernel's
 * (ISW_ERR_RANGE on a bad record). */
isw_status isw_worker_task(const isw_task *t, double *vals, void *user, isw_err *err);

/* The engine benchmark: analyses/s of the bare kernel (every thread calling
 * isw_kernel_run on fixed batches of one record) versus isw_worker_task over the same
 * analyses, on this rank's threads. min_s is the least time per measurement. */
typedef struct isw_bench_engine_result {
    double kernel_aps; /* analyses per second, bare kernel, omp threads */
    double engine_aps; /* analyses per second, isw_worker_task + reduction */
    double overhead;   /* 1 - engine_aps / kernel_aps */
    size_t analyses;   /* per measurement */
    int threads;
} isw_bench_engine_result;
isw_status isw_bench_engine(const isw_sweep *sw, double min_s, isw_bench_engine_result *out,
                            isw_err *err);

#endif
