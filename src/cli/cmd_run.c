/* cmd_run.c - `isosweep run JOB -o OUT.h5`: a whole sweep, alone or under mpiexec (the
 * pipeline is run.h's). Every rank loads the job and the records (the same inputs give the same
 * bits; the engine checks a hash of them across ranks), rank 0 prints progress and the summary
 * and writes the cube. SIGTERM, SIGINT, SIGUSR1 and SIGXCPU stop the handing out of work; the
 * run drains and exits 75 (a second signal exits 75 at once). */
#include <getopt.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "isosweep/run.h"

#define CMD "run"

static volatile sig_atomic_t stop_flag;
static const char *status_file; /* --status-file: rank 0's exit status for the batch script */

static void on_signal(int sig)
{
    (void)sig;
    if (stop_flag) { /* a second signal: at once */
        isw_cli_status_put(ISW_EXIT_RESUMABLE);
        _exit(ISW_EXIT_RESUMABLE);
    }
    stop_flag = 1;
}

static void install_signals(void)
{
    struct sigaction sa;
    memset(&sa, 0, sizeof sa);
    sa.sa_handler = on_signal;
    sigemptyset(&sa.sa_mask);
    const int sigs[] = {SIGTERM, SIGINT, SIGUSR1, SIGXCPU};
    for (size_t i = 0; i < sizeof sigs / sizeof sigs[0]; i++)
        sigaction(sigs[i], &sa, NULL);
}

static void help(FILE *fp)
{
    fprintf(fp,
            "usage: isosweep run JOB -o OUT.h5 [--threads N] [--force] [--no-pin]\n"
            "                    [--progress SECONDS] [--quiet]\n"
            "       mpiexec -n RANKS isosweep run JOB -o OUT.h5 ...\n\n"
            "Runs every analysis of the job (cases x records x levels) and writes the\n"
            "fragility cube OUT.h5 (README: layout). Rank 0 hands out work items and computes\n"
            "too; each rank runs OpenMP threads, by default one per core it may use.\n\n"
            "  -o, --out OUT.h5    the cube; never overwritten without --force\n"
            "  --threads N         OpenMP threads per rank (default: OMP_NUM_THREADS, else the\n"
            "                      rank's cores)\n"
            "  --force             replace an existing OUT.h5\n"
            "  --no-pin            do not pin threads to cores\n"
            "  --progress SECONDS  interval of the progress lines on stderr (5)\n"
            "  --quiet             no progress lines\n"
            "  --no-journal        no resume journal (benchmarks only: not resumable)\n"
            "  --status-file FILE  rank 0 writes its exit status there (three digits), for\n"
            "                      launchers that report another one\n"
            "  --bench-engine      benchmark instead of a run (one rank): the job's analyses\n"
            "                      through the bare kernel and through the engine on the\n"
            "                      same threads, 5 interleaved passes; JSON on stdout\n\n"
            "Resume: finished work items go to OUT.h5.journal (fsync'd at least every\n"
            "checkpoint_interval seconds, [output] in the job, default 30). Rerunning the same\n"
            "command continues from it; OUT.h5 appears only when the sweep is complete, and\n"
            "then the journal is removed. A complete OUT.h5 of the same job and records: the\n"
            "run says so and exits 0. Another job's OUT.h5 or journal, changed records, or a\n"
            "corrupt journal: refused (exit 1) unless --force, which starts over.\n\n"
            "Exit status: 0 done, 1 failure, 2 usage, 75 stopped by SIGTERM/SIGINT/SIGUSR1/\n"
            "SIGXCPU before the end (work so far is in the journal: rerun the command).\n");
}

static void hms(double s, char *buf, size_t n)
{
    long t = (long)(s + 0.5);
    snprintf(buf, n, "%ld:%02ld:%02ld", t / 3600, t / 60 % 60, t % 60);
}

typedef struct prog {
    int tty;
} prog;

static void progress(void *user, const isw_progress *p)
{
    prog *pg = user;
    char eta[32], el[32];
    hms(p->eta_s, eta, sizeof eta);
    hms(p->elapsed_s, el, sizeof el);
    double pct = p->total ? 100.0 * (double)p->done / (double)p->total : 100.0;
    if (pg->tty) {
        fprintf(stderr, "\risosweep: run: %zu/%zu analyses (%5.1f %%), %.0f/s, %s, ETA %s  %s",
                p->done, p->total, pct, p->rate_aps, el, eta, p->final ? "\n" : "");
    } else if (!p->final) {
        fprintf(stderr, "isosweep: run: %zu/%zu analyses (%.1f %%), %.0f/s, elapsed %s, ETA %s\n",
                p->done, p->total, pct, p->rate_aps, el, eta);
    }
    fflush(stderr);
}

/* A note of the pipeline (rank 0). */
static void say(void *user, const char *line)
{
    (void)user;
    fprintf(stderr, "isosweep: run: %s\n", line);
}

/* Options into *o and *job; returns -1 to go on, else the exit code. */
static int parse_args(int argc, char **argv, isw_run_opts *o, const char **job)
{
    static const struct option opts[] = {{"help", no_argument, NULL, 'h'},
                                         {"out", required_argument, NULL, 'o'},
                                         {"threads", required_argument, NULL, 't'},
                                         {"force", no_argument, NULL, 'f'},
                                         {"no-pin", no_argument, NULL, 'P'},
                                         {"progress", required_argument, NULL, 'p'},
                                         {"quiet", no_argument, NULL, 'q'},
                                         {"bench-engine", no_argument, NULL, 'B'},
                                         {"no-journal", no_argument, NULL, 'J'},
                                         {"status-file", required_argument, NULL, 'S'},
                                         {NULL, 0, NULL, 0}};
    long threads = 0;
    int c;
    while ((c = getopt_long(argc, argv, "ho:", opts, NULL)) != -1) {
        if (c == 'h') {
            help(stdout);
            return ISW_EXIT_OK;
        } else if (c == 'o') {
            o->out = optarg;
        } else if (c == 't') {
            if (isw_cli_long(CMD, "threads", optarg, &threads) != 0) return ISW_EXIT_USAGE;
            if (threads < 1 || threads > 4096) {
                isw_cli_error(CMD, "--threads %ld: need 1..4096", threads);
                return ISW_EXIT_USAGE;
            }
            o->threads = (int)threads;
        } else if (c == 'p') {
            if (isw_cli_double(CMD, "progress", optarg, &o->progress_interval_s) != 0)
                return ISW_EXIT_USAGE;
            if (!(o->progress_interval_s > 0)) {
                isw_cli_error(CMD, "--progress must be > 0 seconds");
                return ISW_EXIT_USAGE;
            }
        } else if (c == 'f') {
            o->force = 1;
        } else if (c == 'P') {
            o->pin = 0;
        } else if (c == 'q') {
            o->quiet = 1;
        } else if (c == 'B') {
            o->bench = 1;
        } else if (c == 'J') {
            o->journal = 0;
        } else if (c == 'S') {
            status_file = optarg;
        } else {
            help(stderr);
            return ISW_EXIT_USAGE;
        }
    }
    if (o->bench && !o->out) o->out = "/dev/null";
    if (optind + 1 != argc || !o->out) {
        isw_cli_error(CMD, optind >= argc      ? "missing JOB (see --help)"
                           : optind + 1 < argc ? "one JOB at a time (see --help)"
                                               : "missing -o OUT.h5 (see --help)");
        return ISW_EXIT_USAGE;
    }
    *job = argv[optind];
    return -1;
}

/* --bench-engine: the job's own analyses, bare kernel vs engine; JSON on stdout. */
static isw_status bench_engine(const isw_run *r, const isw_run_opts *o, isw_err *err)
{
    if (isw_par_size() > 1)
        return isw_err_set(err, ISW_ERR_USAGE, "--bench-engine runs on one rank");
    isw_binding b;
    isw_bench_engine_result res;
    isw_status st = isw_run_bench(r, o->threads, o->pin, &res, &b, err);
    if (st != ISW_OK) return st;
    printf("{\"analyses\": %zu, \"threads\": %d, \"kernel_aps\": %.1f, \"engine_aps\": %.1f, "
           "\"overhead\": %.4f, \"binding\": ",
           res.analyses, res.threads, res.kernel_aps, res.engine_aps, res.overhead);
    isw_json_string(stdout, b.binding);
    printf("}\n");
    return ISW_OK;
}

static const char *recsrc(int s)
{
    return s == 0 ? "synthetic suite" : s == 1 ? "files" : "library";
}

/* Rank 0's lines after the run: its outcome and, unless quiet, the summary. */
static void report(const isw_run *r, const isw_run_opts *o, const isw_run_result *rr, isw_status st)
{
    const isw_engine_result *res = &rr->engine;
    int done = st == ISW_OK && !rr->complete;
    if (st == ISW_OK && rr->complete)
        fprintf(stderr,
                "isosweep: run: %s is already the complete cube of this job; nothing to do\n",
                o->out);
    if (done && res->binding.threads > res->binding.cores)
        fprintf(stderr, "isosweep: run: note: %d threads per rank on %d core%s (%s)\n",
                res->binding.threads, res->binding.cores, res->binding.cores == 1 ? "" : "s",
                res->binding.binding);
    if (done && !o->quiet)
        fprintf(stderr,
                "isosweep: run: %zu analyses in %.1f s (%.0f/s) on %d rank%s x %d "
                "thread%s, ranks busy %.1f %% of the time; failed %llu, unsettled %llu; "
                "wrote %s\n",
                res->analyses_done, res->wall_s,
                res->wall_s > 0 ? (double)(res->analyses_done - rr->replayed) / res->wall_s
                                : 0.0, /* replayed analyses took no time */
                res->ranks, res->ranks == 1 ? "" : "s", res->binding.threads,
                res->binding.threads == 1 ? "" : "s", 100.0 * res->busy,
                (unsigned long long)res->failed, (unsigned long long)res->unsettled, o->out);
    if (done && !o->quiet && o->journal)
        fprintf(stderr,
                "isosweep: run: journal: %.1f MiB in %zu fsync'd batches, %.3f s on rank 0 "
                "(%.2f %% of the sweep's wall time)\n",
                (double)rr->journal_bytes / 1048576.0, rr->journal_syncs, rr->journal_busy_s,
                res->wall_s > 0 ? 100.0 * rr->journal_busy_s / res->wall_s : 0.0);
    if (st == ISW_ERR_INTERRUPTED)
        fprintf(stderr,
                "isosweep: run: interrupted after %zu of %zu analyses; %s "
                "(rerun the same command to continue)\n",
                res->analyses_done, r->rs.sw.nanalyses,
                o->journal ? "progress kept in the journal" : "nothing kept");
}

/* The sweep of a prepared run, with rank 0's lines before and after. */
static isw_status run(isw_run *r, const isw_run_opts *o, isw_err *err)
{
    const isw_job *job = r->job;
    const isw_sweep *sw = &r->rs.sw;
    int rank = isw_par_rank();
    if (rank == 0 && !o->quiet)
        fprintf(stderr,
                "isosweep: run: %s: %zu cases x %zu records (%s, mean spectrum <= %.1f %% "
                "off target) x %zu levels = %zu analyses, %zu work items, %d rank%s\n",
                job->path, job->ncases, r->suite.nrec, recsrc((int)job->records.source),
                r->suite.misfit_max_pct, job->nlevels, sw->nanalyses, sw->nitems, isw_par_size(),
                isw_par_size() == 1 ? "" : "s");
    isw_run_result res;
    isw_status st = isw_run_execute(r, o, &res, err);
    if (rank == 0) report(r, o, &res, st);
    return st;
}

int isw_cmd_run(int argc, char **argv)
{
    isw_run_opts o = isw_run_opts_default();
    const char *jobpath = NULL;
    int rc = parse_args(argc, argv, &o, &jobpath);
    if (rc >= 0) return rc;
    isw_err err = {ISW_OK, ""};
    isw_status st = isw_par_init(&argc, &argv, &err);
    if (st != ISW_OK) {
        isw_cli_error(CMD, "%s", err.msg);
        return ISW_EXIT_FAIL;
    }
    install_signals();
    if (isw_par_rank() == 0 && status_file) isw_cli_status_open(CMD, status_file);
    prog pg = {isatty(2)};
    o.stop = &stop_flag;
    o.progress = o.quiet ? NULL : progress;
    o.progress_user = &pg;
    o.say = say;
    isw_run r;
    st = isw_run_prepare(jobpath, &o, &r, &err);
    if (st == ISW_OK) st = o.bench ? bench_engine(&r, &o, &err) : run(&r, &o, &err);
    if (isw_par_rank() == 0 && st != ISW_OK && st != ISW_ERR_INTERRUPTED)
        isw_cli_error(CMD, "%s", err.msg);
    isw_run_free(&r); /* releases the output's lock, after the cube and the journal */
    isw_par_finalize();
    rc = st == ISW_ERR_INTERRUPTED ? ISW_EXIT_RESUMABLE
         : st == ISW_ERR_EXISTS    ? ISW_EXIT_FAIL
                                   : isw_cli_exit_for(st);
    isw_cli_status_put(rc);
    return rc;
}
