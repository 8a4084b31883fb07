/* cmd_run.c - `isosweep run JOB -o OUT.h5`: a whole sweep, alone or under mpiexec. Every rank
 * loads the job and the records (the same inputs give the same bits; the engine checks a hash
 * of them across ranks), rank 0 prints progress and the summary and writes the cube.
 * SIGTERM, SIGINT, SIGUSR1 and SIGXCPU stop the handing out of work; the run drains and exits
 * 75 (a second signal exits 75 at once). */
#include <getopt.h>
#include <inttypes.h>
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "cli.h"
#include "isosweep/engine.h"
#include "isosweep/job.h"
#include "isosweep/reclib.h"
#include "isosweep/worker.h"
#include "run_impl.h"
#include "run_journal.h"

#define CMD "run"

static volatile sig_atomic_t stop_flag;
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

/* --bench-engine: the job's own analyses, bare kernel vs engine (isw_bench_engine). */
static isw_status bench_engine(const isw_sweep *sw, int threads, int pin, isw_err *err)
{
    if (isw_par_size() > 1)
        return isw_err_set(err, ISW_ERR_USAGE, "--bench-engine runs on one rank");
    isw_binding b;
    isw_bench_engine_result r;
    isw_status st = isw_bind_setup(threads, 1, 0, pin, &b, err);
    if (st == ISW_OK) st = isw_bench_engine(sw, 0.0, &r, err);
    if (st != ISW_OK) return st;
    printf("{\"analyses\": %zu, \"threads\": %d, \"kernel_aps\": %.1f, \"engine_aps\": %.1f, "
           "\"overhead\": %.4f, \"binding\": ",
           r.analyses, r.threads, r.kernel_aps, r.engine_aps, r.overhead);
    isw_cli_json_string(stdout, b.binding);
    printf("}\n");
    return ISW_OK;
}

static const char *recsrc(int s)
{
    return s == 0 ? "synthetic suite" : s == 1 ? "files" : "library";
}

int isw_cmd_run(int argc, char **argv)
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
    const char *status_file = NULL;
    const char *out = NULL;
    long threads = 0;
    int force = 0, pin = 1, quiet = 0, bench = 0, nojournal = 0, c;
    double interval = 5.0;
    while ((c = getopt_long(argc, argv, "ho:", opts, NULL)) != -1) {
        switch (c) {
        case 'h':
            help(stdout);
            return ISW_EXIT_OK;
        case 'o':
            out = optarg;
            break;
        case 't':
            if (isw_cli_long(CMD, "threads", optarg, &threads) != 0) return ISW_EXIT_USAGE;
            if (threads < 1 || threads > 4096) {
                isw_cli_error(CMD, "--threads %ld: need 1..4096", threads);
                return ISW_EXIT_USAGE;
            }
            break;
        case 'f':
            force = 1;
            break;
        case 'P':
            pin = 0;
            break;
        case 'p':
            if (isw_cli_double(CMD, "progress", optarg, &interval) != 0) return ISW_EXIT_USAGE;
            if (!(interval > 0)) {
                isw_cli_error(CMD, "--progress must be > 0 seconds");
                return ISW_EXIT_USAGE;
            }
            break;
        case 'q':
            quiet = 1;
            break;
        case 'B':
            bench = 1;
            break;
        case 'J':
            nojournal = 1;
            break;
        case 'S':
            status_file = optarg;
            break;
        default:
            help(stderr);
            return ISW_EXIT_USAGE;
        }
    }
    if (bench && !out) out = "/dev/null";
    if (optind + 1 != argc || !out) {
        isw_cli_error(CMD, optind >= argc      ? "missing JOB (see --help)"
                           : optind + 1 < argc ? "one JOB at a time (see --help)"
                                               : "missing -o OUT.h5 (see --help)");
        return ISW_EXIT_USAGE;
    }
    const char *jobpath = argv[optind];

    isw_err err = {ISW_OK, ""};
    isw_status st = isw_par_init(&argc, &argv, &err);
    if (st != ISW_OK) {
        isw_cli_error(CMD, "%s", err.msg);
        return ISW_EXIT_FAIL;
    }
    install_signals();
    int rank = isw_par_rank();
    if (rank == 0 && status_file) isw_cli_status_open(CMD, status_file);
    isw_job *job = NULL;
    isw_record **recs = NULL;
    size_t nrec = 0;
    double *factor = NULL, misfit = 0;
    char **paths = NULL;
    size_t npaths = 0;
    const char **grid = NULL, **rname = NULL, **rsrc = NULL;
    char *rgen = NULL; /* the built-in suite's generator, for the cube */
    isw_lock *lock = NULL;

    st = isw_job_load(jobpath, &job, &err);
    /* Refuse an existing output before the records are generated or read (the engine checks
     * again, and the final link() refuses atomically). */
    if (st == ISW_OK && rank == 0 && !bench)
        st = isw_cube_check_output(out, force || !nojournal, &err); /* an existing OUT.h5 is
                                      judged by isw_run_journal_check once records load */
    if (st == ISW_OK && rank == 0 && !bench) /* one writer per output, refused at once */
        st = isw_run_lock(CMD, out, quiet, &stop_flag, &lock, &err);
    st = isw_par_agree(st, &err);
    if (st == ISW_OK && job->records.source == ISW_RECSRC_FILES) {
        st = isw_job_record_files(job, &paths, &npaths, &err);
        if (st != ISW_OK) {
            char m[sizeof err.msg];
            snprintf(m, sizeof m, "%s", err.msg);
            isw_err_set(&err, st, "%s: [records]: %s", job->path, m);
        }
    }
    if (st == ISW_OK)
        st = isw_run_load_records(job, paths, npaths, &recs, &nrec, &factor, &misfit, &err);
    /* Every rank stops here together if any could not load its inputs. */
    st = isw_par_agree(st, &err);
    if (st != ISW_OK) goto out;

    /* The sweep over the job's cases, levels and the scaled records. */
    isw_run_sweep rsw;
    st = isw_run_make_sweep(job, recs, nrec, factor, &rsw, &err);
    const isw_sweep sw = rsw.sw;
    grid = isw_calloc(job->ncases, sizeof *grid);
    rname = isw_calloc(nrec, sizeof *rname);
    rsrc = isw_calloc(nrec, sizeof *rsrc);
    if (st == ISW_OK && (!grid || !rname || !rsrc))
        st = isw_err_set(&err, ISW_ERR_NOMEM, "out of memory");
    if (st == ISW_OK) {
        for (size_t r = 0; r < nrec; r++) {
            rname[r] = recs[r]->name;
            rsrc[r] = recs[r]->source;
        }
        for (size_t i = 0; i < job->ncases; i++)
            grid[i] = job->grids[job->case_grid[i]];
    }
    st = isw_par_agree(st, &err);
    if (st == ISW_OK && bench)
        st = bench_engine(&sw, (int)threads, pin, &err);
    else if (st == ISW_OK) {
        if (rank == 0 && !quiet)
            fprintf(stderr,
                    "isosweep: run: %s: %zu cases x %zu records (%s, mean spectrum <= %.1f %% "
                    "off target) x %zu levels = %zu analyses, %zu work items, %d rank%s\n",
                    job->path, job->ncases, nrec, recsrc((int)job->records.source), misfit,
                    job->nlevels, sw.nanalyses, sw.nitems, isw_par_size(),
                    isw_par_size() == 1 ? "" : "s");
        char hash[32];
        snprintf(hash, sizeof hash, "%016" PRIx64, isw_job_hash(job));
        isw_cube_meta m;
        memset(&m, 0, sizeof m);
        m.job_text = job->text;
        m.job_path = job->path;
        m.job_hash = hash;
        m.case_grid = grid;
        m.record_name = rname;
        m.record_source = rsrc;
        m.spectrum_peak = isw_peak_mode_name(job->scaling.peak);
        m.records_generator = rgen = isw_run_records_describe(job, rank == 0);
        m.lock = lock;
        isw_engine_opts o = isw_engine_opts_default();
        o.out_path = out;
        o.force = force;
        o.threads = (int)threads;
        o.pin = pin;
        o.stop = &stop_flag;
        o.progress_interval_s = interval;
        prog pg = {isatty(2)};
        o.progress = quiet ? NULL : progress;
        o.progress_user = &pg;
        isw_engine_result res;
        memset(&res, 0, sizeof res);
        /* The run, with the resume journal (run_journal.h) as a second sink unless --no-journal. */
        isw_run_journal rj;
        memset(&rj, 0, sizeof rj);
        isw_sink jsink = {isw_run_journal_on_item, isw_run_journal_flush, &rj};
        int complete = 0;
        if (!nojournal) {
            uint64_t *rh = isw_calloc(nrec ? nrec : 1, sizeof *rh);
            if (!rh) {
                st = isw_err_set(&err, ISW_ERR_NOMEM, "out of memory");
            } else {
                for (size_t r = 0; r < nrec; r++)
                    rh[r] = isw_record_hash(recs[r]);
                isw_journal_id jid = isw_journal_id_make(
                    &sw, isw_job_hash(job), isw_journal_records_hash(rh, factor, nrec));
                isw_free(rh);
                st = isw_run_journal_init(&rj, CMD, out, force, quiet, job->checkpoint_interval_s,
                                          &jid, &err);
                rj.lock = lock;
            }
            if (rank == 0 && st == ISW_OK) st = isw_run_journal_check(&rj, &sw, &complete, &err);
            st = isw_par_agree(st, &err);
            complete = isw_par_max((double)complete) > 0; /* rank 0's verdict for all */
            o.extra_sink = &jsink;
            o.resume_prepare = isw_run_journal_prepare;
            o.resume_done = isw_run_journal_done;
            o.resume_user = &rj;
        }
        if (st == ISW_OK && complete) {
            if (rank == 0)
                fprintf(stderr,
                        "isosweep: run: %s is already the complete cube of this job; "
                        "nothing to do\n",
                        out);
        } else if (st == ISW_OK) {
            st = isw_engine_run(&sw, &o, &m, &res, &err);
            if (rank == 0 && !nojournal) {
                isw_err cerr = {ISW_OK, ""};
                isw_status cs = isw_run_journal_close(&rj, &cerr);
                if (cs != ISW_OK && (st == ISW_OK || st == ISW_ERR_INTERRUPTED)) {
                    st = cs;
                    err = cerr;
                }
            }
        }
        if (rank == 0 && st == ISW_OK && !complete && res.binding.threads > res.binding.cores)
            fprintf(stderr, "isosweep: run: note: %d threads per rank on %d core%s (%s)\n",
                    res.binding.threads, res.binding.cores, res.binding.cores == 1 ? "" : "s",
                    res.binding.binding);
        if (rank == 0 && st == ISW_OK && !complete && !quiet)
            fprintf(stderr,
                    "isosweep: run: %zu analyses in %.1f s (%.0f/s) on %d rank%s x %d "
                    "thread%s, ranks busy %.1f %% of the time; failed %llu, unsettled %llu; "
                    "wrote %s\n",
                    res.analyses_done, res.wall_s,
                    res.wall_s > 0
                        ? (double)(res.analyses_done - (nojournal ? 0 : rj.scan.analyses)) /
                              res.wall_s
                        : 0.0, /* replayed analyses took no time */
                    res.ranks, res.ranks == 1 ? "" : "s", res.binding.threads,
                    res.binding.threads == 1 ? "" : "s", 100.0 * res.busy,
                    (unsigned long long)res.failed, (unsigned long long)res.unsettled, out);
        if (rank == 0 && st == ISW_OK && !complete && !quiet && !nojournal)
            fprintf(stderr,
                    "isosweep: run: journal: %.1f MiB in %zu fsync'd batches, %.3f s on rank 0 "
                    "(%.2f %% of the sweep's wall time)\n",
                    (double)rj.bytes / 1048576.0, rj.syncs, rj.busy_s,
                    res.wall_s > 0 ? 100.0 * rj.busy_s / res.wall_s : 0.0);
        if (rank == 0 && st == ISW_ERR_INTERRUPTED)
            fprintf(stderr,
                    "isosweep: run: interrupted after %zu of %zu analyses; %s "
                    "(rerun the same command to continue)\n",
                    res.analyses_done, sw.nanalyses,
                    nojournal ? "nothing kept" : "progress kept in the journal");
    }
    isw_run_sweep_free(&rsw);
out:
    if (rank == 0 && st != ISW_OK && st != ISW_ERR_INTERRUPTED) isw_cli_error(CMD, "%s", err.msg);
    isw_free(grid);
    isw_free(rname);
    isw_free(rsrc);
    isw_free(rgen);
    isw_free(factor);
    isw_records_free(recs, nrec);
    isw_job_paths_free(paths, npaths);
    isw_job_free(job);
    isw_lock_release(lock); /* after the cube and the journal's removal */
    isw_par_finalize();
    int rc = st == ISW_ERR_INTERRUPTED ? ISW_EXIT_RESUMABLE
             : st == ISW_ERR_EXISTS    ? ISW_EXIT_FAIL
                                       : isw_cli_exit_for(st);
    isw_cli_status_put(rc);
    return rc;
}
