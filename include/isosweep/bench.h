/* bench.h - how fast the integrator is, measured: a fixed, deterministic set of analyses (a
 * uniform sample of the paper's Table 3 cases at 20 intensity levels, 0.05-1.00 g, on a few
 * records scaled to GB 50011, site III, group 1, at PGA 1 g) run once per method and kernel
 * path on one thread, then on 1, 2, 4, ... threads (OpenMP, chunks of ISW_BENCH_CHUNK analyses of
 * one record handed out dynamically). Results only: `isosweep bench` prints them.
 *
 * Also the record set shared with the accuracy study (isw_bench_suite_load). */
#ifndef ISOSWEEP_BENCH_H
#define ISOSWEEP_BENCH_H

#include <stddef.h>

#include "isosweep/job.h"
#include "isosweep/kernel.h"
#include "isosweep/record.h"
#include "isosweep/status.h"

#define ISW_BENCH_CHUNK ISW_LANES           /* analyses of one record per OpenMP task: one group */
#define ISW_BENCH_MAX_RUNS 16               /* one-thread rows (methods x paths) */
#define ISW_BENCH_MAX_THREAD_COUNTS 32      /* scaling rows */
#define ISW_BENCH_PAPER_ANALYSES 15840000.0 /* Table 3: 7920 cases x 20 records x 100 levels */

/* The records of the speed and accuracy measurements: spec (a file, folder, LIB.h5 or @LIST;
 * NULL: `count` synthetic records), each with its factor to the GB 50011 target (site III,
 * group 1) at PGA 1 g. On success the caller owns *recs (isw_records_free(*recs, *nrec)) and
 * *factor (isw_free); on failure both are NULL. The factor of a record depends on that record
 * alone, so a subset of the set keeps its records' factors. */
isw_status isw_bench_suite_load(const char *spec, size_t count, isw_record ***recs, size_t *nrec,
                                double **factor, isw_err *err);

/* The benchmark's analyses: records x cases x levels, laid out once, record-major (analysis i
 * of record r at r * na + i). */
typedef struct isw_bench_set {
    isw_record **recs;
    size_t nrec;
    double *factor; /* per record, at PGA 1 g */
    isw_job *job;   /* the Table 3 job: its cases and levels */
    size_t *cases;  /* the sample: indices into job->cases */
    size_t ncases;
    size_t na;        /* analyses per record: ncases x job->nlevels */
    double mean_npts; /* samples per record, mean */
    isw_iso *sets;    /* [na * nrec] */
    double *sc;       /* [na * nrec] scale factors, m/s^2 per unit record */
    isw_result *res;  /* [na * nrec] */
} isw_bench_set;

/* The set of `ncases` Table 3 cases (at most 7920, uniform over the case order) on the records
 * of spec / count (isw_bench_suite_load). isw_bench_set_free releases it (also after a failed
 * prepare). */
isw_status isw_bench_prepare(const char *spec, size_t count, size_t ncases, isw_bench_set *b,
                             isw_err *err);
void isw_bench_set_free(isw_bench_set *b);

/* One measurement: wall time, integration steps, analyses, and the CPU time the threads got
 * meanwhile (below threads x seconds when the machine is shared and they were descheduled, or
 * when threads ran out of chunks and slept at the barrier). */
typedef struct isw_bench_fig {
    double seconds, steps, analyses, cpu_s;
} isw_bench_fig;

/* A one-thread row. */
typedef struct isw_bench_run {
    isw_method method;
    isw_kpath path;
    isw_bench_fig fig;
} isw_bench_run;

/* What to measure. method / path -1: every one (path ISW_KPATH_AUTO: the fastest path, and
 * the paper's scheme on its scalar path). */
typedef struct isw_bench_opts {
    int method, path;
    int max_threads; /* the scaling runs' most threads, >= 1 */
    int passes;      /* interleaved scaling passes, best of each, >= 1 */
    /* called after each one-thread row (may be NULL) */
    void (*on_run)(const isw_bench_run *run, void *user);
    void *user;
} isw_bench_opts;

typedef struct isw_bench_result {
    isw_bench_run runs[ISW_BENCH_MAX_RUNS];
    size_t nruns;
    isw_kopts scaling; /* the scaling runs' method and path */
    int threads[ISW_BENCH_MAX_THREAD_COUNTS];
    isw_bench_fig scaling_fig[ISW_BENCH_MAX_THREAD_COUNTS]; /* best pass of each */
    int nthreads;
    /* The default method's fastest path (or, with no event row, the scaling runs' one-thread
     * figures): ns and CPU ns per analysis-step, analyses/s; the event method's scalar-path
     * ns (0: not run); event32's fastest ns (0: not run). */
    double best_ns, best_cpu_ns, best_aps, scalar_ns, single_ns;
    isw_kpath best_path;
    /* Analyses/s on one and on the most threads; the paper's Table 3 sweep
     * (ISW_BENCH_PAPER_ANALYSES) projected at the most threads' rate and at the one-thread rate
     * times the cores online, s. */
    double aps1, apsn, projected, projected_1t;
    long cores;
} isw_bench_result;

/* ISW_ERR_USAGE (with the message) for a method and path that cannot go together: a path this
 * CPU or build lacks, the paper's scheme off its scalar path, event32 on it. */
isw_status isw_bench_check(int method, int path, isw_err *err);

/* The scaling runs' options: the chosen method (-1: the event method) on the chosen path (-1 or
 * ISW_KPATH_AUTO: the fastest; the scalar one for the paper's scheme). */
isw_kopts isw_bench_scaling_kopts(int method, int path);

/* Every one-thread row o selects, then the scaling runs at 1, 2, 4, ... and o->max_threads.
 * ISW_ERR_USAGE when no row matches o's method and path; the kernel's errors. */
isw_status isw_bench_measure(const isw_bench_set *b, const isw_bench_opts *o, isw_bench_result *out,
                             isw_err *err);

/* The 1-, 5- and 15-minute load averages (Linux /proc/loadavg); -1 when unknown. */
void isw_bench_loadavg(double la[3]);

/* Cores online (at least 1). */
long isw_bench_cores(void);

/* Append the bench object json (one line, ending in '}') to the file path, with the UTC time,
 * git revision, version, host and the load averages la added. ISW_ERR_IO. */
isw_status isw_bench_append_history(const char *path, const char *json, const double la[3],
                                    isw_err *err);

#endif
