/* cmd_bench.c - `isosweep bench`: how fast the integrator is. A fixed, deterministic set of
 * analyses (a uniform sample of the paper's Table 3 cases at 20 intensity levels on a few
 * records) is run once per method and kernel path on one thread; figures are integration steps
 * per second, ns per analysis-step and analyses per second. Then the same set on 1, 2, ... up to
 * all cores (OpenMP, chunks of analyses of one record handed out dynamically), which gives the
 * all-cores rate the paper-sweep projection is based on. Speed targets live here, not in timed
 * tests. Each row names its precision: double, or for event32 (the common slip step in float,
 * ISW_METHOD_EVENT32) single. */
#include <getopt.h>
#include <math.h>
#include <omp.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "cli_suite.h"
#include "isosweep/job.h"
#include "isosweep/kernel.h"
#include "isosweep/reclib.h"
#include "isosweep/spectrum.h"
#include "isosweep/synth.h"
#include "isosweep_version.h"

/* The paper's Table 3 (MODEL.md), parsed by the job reader so the case order is the job's. */
static const char table3_job[] = "[job]\nname = bench-table3\n"
                                 "[grid table3]\nC = 0:250:50\nK = 100:600:100\n"
                                 "h1h0 = 0.5/0.1, 0.5/0.2, 0.5/0.3, 0.5/0.4, 0.5/0.5, 1.0/0.1, "
                                 "1.0/0.2, 1.0/0.4, 1.0/0.6, 1.0/0.8, 1.0/1.0\n"
                                 "mu0 = 0.005, 0.01, 0.02, 0.1\nr = 0.01, 0.02, 0.03, 0.04, 0.1\n"
                                 "[records]\nsource = synth\n[levels]\npga = 0.05:1.00:0.05\n";

#define PAPER_ANALYSES 15840000.0 /* 7920 cases x 20 records x 100 levels */
#define SCALING_PASSES 3          /* interleaved passes over the thread counts (--passes) */
#define CHUNK ISW_LANES           /* analyses of one record per OpenMP task: one group */

static void help(FILE *fp)
{
    fprintf(fp,
            "usage: isosweep bench [--records SPEC] [--count N] [--cases N] [--threads N]\n"
            "                      [--path P] [--method M] [--passes N] [--json]\n"
            "                      [--history FILE]\n\n"
            "Runs a fixed set of analyses - a uniform sample of the paper's Table 3 cases at\n"
            "20 levels (0.05-1.00 g) on each record, records scaled to GB 50011 (site III,\n"
            "group 1) at PGA 1 g - once per method and kernel path on one thread, and prints\n"
            "steps/s, ns per analysis-step and analyses/s. Then the same analyses split over\n"
            "1, 2, 4, ... up to --threads OpenMP threads (chunks of %d analyses of one record,\n"
            "handed out dynamically), on the default method and path, --passes interleaved\n"
            "passes, best of each: analyses/s and speedup over one thread. Rows are in double\n"
            "precision but event32's (its common slip step in single precision; the scalar\n"
            "path has none, so event32 runs on the SIMD paths only). The machine may be shared:\n"
            "compare figures as ratios within one run; the load average is printed, and\n"
            "'cpu %%' (cpu_share) is the CPU time the threads got over threads x wall time:\n"
            "well below 100 %%, other processes took the cores (or, in a tiny run, there were\n"
            "fewer chunks than threads) and the figure is low; cpu_ns_per_step, the CPU\n"
            "time per analysis-step, is then the steadier figure (not a wall time).\n\n"
            "  --records SPEC  records to use (file, folder, LIB.h5, @LIST) instead of the\n"
            "                  built-in synthetic suite\n"
            "  --count N       synthetic records to generate (4)\n"
            "  --cases N       Table 3 cases in the sample (48)\n"
            "  --threads N     most threads in the scaling runs (default: the cores online)\n"
            "  --path P        only kernel path P (auto, scalar, generic, avx2, avx512); also\n"
            "                  the scaling runs' path (default: auto, the fastest)\n"
            "  --method M      only method M (event, paper, event32; abs1..abs4, scalar\n"
            "                  path, only when asked for); also the scaling runs' method\n"
            "                  (default: event, the converged one)\n"
            "  --passes N      interleaved scaling passes, best of each (%d): more passes make\n"
            "                  the speedup steadier on a host whose speed drifts\n"
            "  --json          one JSON object on stdout: runs[] (method, path, precision,\n"
            "                  ns_per_step, ...), scaling[] (threads, analyses_per_s,\n"
            "                  speedup), ns_per_step (the default method on the fastest path,\n"
            "                  per analysis-step per core), paper_table3_projected_s (the\n"
            "                  paper's 15.84 million analyses at the measured rate on the most\n"
            "                  threads, for records like these), paper_table3_projected_1t_s\n"
            "                  (at the one-thread rate times the cores), single_ns_per_step\n"
            "                  (event32's ns_per_step on its fastest path; 0 when not run)\n"
            "  --history FILE  append that object, with utc, git, host and loadavg, as one\n"
            "                  line to FILE (the repository keeps bench/history.jsonl)\n",
            CHUNK, SCALING_PASSES);
}

typedef struct bench_set {
    isw_record **recs;
    size_t nrec;
    double *factor; /* per record, at PGA 1 g */
    isw_job *job;   /* the Table 3 sample's cases and levels */
    size_t *cases;  /* indices into job->cases */
    size_t ncases;
} bench_set;

static void bench_set_free(bench_set *b)
{
    isw_records_free(b->recs, b->nrec);
    isw_free(b->factor);
    isw_job_free(b->job);
    isw_free(b->cases);
}

static isw_status prepare(const char *spec, size_t count, size_t ncases, bench_set *b, isw_err *err)
{
    isw_status st = isw_cli_suite_load(spec, count, &b->recs, &b->nrec, &b->factor, err);
    if (st == ISW_OK)
        st = isw_job_parse(table3_job, sizeof table3_job - 1, "<bench>", &b->job, err);
    if (st == ISW_OK) {
        size_t n = ncases < b->job->ncases ? ncases : b->job->ncases;
        if (!(b->cases = isw_alloc(n * sizeof *b->cases)))
            return isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
        for (size_t i = 0; i < n; i++) /* uniform over the case order, offset to the middle */
            b->cases[i] = (2 * i + 1) * b->job->ncases / (2 * n);
        b->ncases = n;
    }
    return st;
}

typedef struct bench_fig {
    double seconds, steps, analyses;
    double cpu_s; /* CPU time the threads got meanwhile: below threads x seconds when the
                     machine is shared and they were descheduled, or when threads ran out of
                     chunks and slept at the barrier */
} bench_fig;

/* CPU time of the calling thread, s. */
static double thread_cpu_s(void)
{
    struct timespec ts;
    if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts) != 0) return 0;
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* All analyses of the set laid out once, record-major: analysis i of record r at r * na + i. */
typedef struct bench_inputs {
    size_t na; /* analyses per record */
    isw_iso *sets;
    double *sc;
    isw_result *res;
} bench_inputs;

static void inputs_free(bench_inputs *in)
{
    isw_free(in->sets);
    isw_free(in->sc);
    isw_free(in->res);
}

static isw_status inputs_make(const bench_set *b, bench_inputs *in, isw_err *err)
{
    size_t nl = b->job->nlevels;
    in->na = b->ncases * nl;
    size_t n = in->na * b->nrec;
    in->sets = isw_alloc(n * sizeof *in->sets);
    in->sc = isw_alloc(n * sizeof *in->sc);
    in->res = isw_alloc(n * sizeof *in->res);
    if (!in->sets || !in->sc || !in->res) return isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
    for (size_t r = 0; r < b->nrec; r++)
        for (size_t c = 0; c < b->ncases; c++)
            for (size_t l = 0; l < nl; l++) {
                size_t i = r * in->na + c * nl + l;
                in->sets[i] = b->job->cases[b->cases[c]];
                in->sc[i] = b->factor[r] * b->job->levels_g[l] * b->job->g_mps2;
            }
    return ISW_OK;
}

/* Every analysis once with options o on this thread, one kernel call per record. */
static isw_status run_set(const bench_set *b, const bench_inputs *in, const isw_kopts *o,
                          bench_fig *f, isw_err *err)
{
    isw_status st = ISW_OK;
    memset(f, 0, sizeof *f);
    for (size_t r = 0; st == ISW_OK && r < b->nrec; r++) {
        const isw_record *rec = b->recs[r];
        size_t i0 = r * in->na;
        double t0 = isw_now_s(), c0 = thread_cpu_s();
        st = isw_kernel_run(o, in->sets + i0, in->sc + i0, in->na, rec->acc_g, rec->npts, rec->dt_s,
                            in->res + i0, err);
        f->cpu_s += thread_cpu_s() - c0;
        f->seconds += isw_now_s() - t0;
        for (size_t i = 0; i < in->na; i++)
            f->steps += in->res[i0 + i].steps;
        f->analyses += (double)in->na;
    }
    return st;
}

/* The same analyses on `threads` OpenMP threads: chunks of CHUNK analyses of one record,
 * scheduled dynamically (costs differ a lot between cases and levels). Wall time of the whole
 * parallel loop. */
static isw_status run_threads(const bench_set *b, const bench_inputs *in, const isw_kopts *o,
                              int threads, bench_fig *f, isw_err *err)
{
    const long per_rec = (long)((in->na + CHUNK - 1) / CHUNK);
    const long ntask = per_rec * (long)b->nrec;
    isw_status st = ISW_OK;
    isw_err first = {ISW_OK, ""};
    double t0 = isw_now_s(), cpu = 0;
#pragma omp parallel num_threads(threads) reduction(+ : cpu)
    {
        double c0 = thread_cpu_s();
#pragma omp for schedule(dynamic)
        for (long k = 0; k < ntask; k++) {
            size_t r = (size_t)(k / per_rec), a0 = (size_t)(k % per_rec) * CHUNK;
            size_t a1 = a0 + CHUNK < in->na ? a0 + CHUNK : in->na;
            const isw_record *rec = b->recs[r];
            size_t i0 = r * in->na + a0;
            isw_err e;
            isw_status s = isw_kernel_run(o, in->sets + i0, in->sc + i0, a1 - a0, rec->acc_g,
                                          rec->npts, rec->dt_s, in->res + i0, &e);
            if (s != ISW_OK) {
#pragma omp critical(isw_bench_err)
                if (st == ISW_OK) {
                    st = s;
                    first = e;
                }
            }
        }
        cpu += thread_cpu_s() - c0; /* after the loop's barrier: idle threads spin, then sleep */
    }
    f->seconds = isw_now_s() - t0;
    f->cpu_s = cpu;
    if (st != ISW_OK) return isw_err_set(err, st, "%s", first.msg);
    f->steps = 0;
    for (size_t i = 0; i < in->na * b->nrec; i++)
        f->steps += in->res[i].steps;
    f->analyses = (double)(in->na * b->nrec);
    return ISW_OK;
}

/* The 1-, 5- and 15-minute load averages (Linux /proc/loadavg); -1 when unknown. */
static void loadavg(double la[3])
{
    la[0] = la[1] = la[2] = -1;
    FILE *fp = fopen("/proc/loadavg", "r");
    if (!fp) return;
    if (fscanf(fp, "%lf %lf %lf", &la[0], &la[1], &la[2]) != 3) la[0] = la[1] = la[2] = -1;
    fclose(fp);
}

/* Append the bench object js (one line, ending in '}') to path with the time, build and host. */
static isw_status append_history(const char *path, const char *js, const double la[3], isw_err *err)
{
    char utc[32] = "", host[256] = "";
    time_t now = time(NULL);
    struct tm tm;
    if (gmtime_r(&now, &tm)) strftime(utc, sizeof utc, "%Y-%m-%dT%H:%M:%SZ", &tm);
    if (gethostname(host, sizeof host) != 0) host[0] = '\0';
    host[sizeof host - 1] = '\0';
    const char *git = strcmp(ISW_GIT_REV, "unknown") == 0 ? "" : ISW_GIT_REV;
    FILE *fp = fopen(path, "a");
    if (!fp) return isw_err_set(err, ISW_ERR_IO, "%s: cannot open for appending", path);
    size_t n = strlen(js);
    fwrite(js, 1, n - 1, fp); /* without the closing brace */
    fprintf(fp, ", \"utc\": \"%s\", \"git\": ", utc);
    isw_cli_json_string(fp, git);
    fprintf(fp, ", \"version\": \"%s\", \"host\": ", ISW_VERSION);
    isw_cli_json_string(fp, host);
    fprintf(fp, ", \"loadavg\": [%.2f, %.2f, %.2f]}\n", la[0], la[1], la[2]);
    if (ferror(fp) | (fclose(fp) != 0))
        return isw_err_set(err, ISW_ERR_IO, "%s: write failed", path);
    return ISW_OK;
}

typedef struct bench_args {
    const char *spec, *history;
    long count, ncases, threads, passes;
    int path;   /* -1: every available path */
    int method; /* -1: every method */
    int json;
} bench_args;

static int parse_args(int argc, char **argv, bench_args *a)
{
    static const struct option opts[] = {{"help", no_argument, NULL, 'h'},
                                         {"records", required_argument, NULL, 'r'},
                                         {"count", required_argument, NULL, 'n'},
                                         {"cases", required_argument, NULL, 'c'},
                                         {"threads", required_argument, NULL, 't'},
                                         {"path", required_argument, NULL, 'p'},
                                         {"method", required_argument, NULL, 'm'},
                                         {"json", no_argument, NULL, 'j'},
                                         {"history", required_argument, NULL, 'H'},
                                         {"passes", required_argument, NULL, 'P'},
                                         {NULL, 0, NULL, 0}};
    const char *cmd = "bench";
    int c;
    while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        switch (c) {
        case 'h':
            help(stdout);
            return ISW_EXIT_OK;
        case 'r':
            a->spec = optarg;
            break;
        case 'n':
            if (isw_cli_long(cmd, "count", optarg, &a->count) != 0 || a->count < 1 ||
                a->count > 100) {
                isw_cli_error(cmd, "--count: need 1 to 100");
                return ISW_EXIT_USAGE;
            }
            break;
        case 'c':
            if (isw_cli_long(cmd, "cases", optarg, &a->ncases) != 0 || a->ncases < 1 ||
                a->ncases > 7920) {
                isw_cli_error(cmd, "--cases: need 1 to 7920");
                return ISW_EXIT_USAGE;
            }
            break;
        case 't':
            if (isw_cli_long(cmd, "threads", optarg, &a->threads) != 0 || a->threads < 1 ||
                a->threads > 4096) {
                isw_cli_error(cmd, "--threads: need 1 to 4096");
                return ISW_EXIT_USAGE;
            }
            break;
        case 'p':
            if ((a->path = isw_kpath_parse(optarg)) < 0) {
                isw_cli_error(cmd, "--path '%s': need auto, scalar, generic, avx2 or avx512",
                              optarg);
                return ISW_EXIT_USAGE;
            }
            break;
        case 'm':
            if ((a->method = isw_method_parse(optarg)) < 0) {
                isw_cli_error(cmd, "--method '%s': need event, paper, event32, absN", optarg);
                return ISW_EXIT_USAGE;
            }
            break;
        case 'P':
            if (isw_cli_long(cmd, "passes", optarg, &a->passes) != 0 || a->passes < 1 ||
                a->passes > 50) {
                isw_cli_error(cmd, "--passes: need 1 to 50");
                return ISW_EXIT_USAGE;
            }
            break;
        case 'j':
            a->json = 1;
            break;
        case 'H':
            a->history = optarg;
            break;
        default:
            help(stderr);
            return ISW_EXIT_USAGE;
        }
    }
    if (optind < argc) {
        isw_cli_error(cmd, "unexpected argument '%s'", argv[optind]);
        return ISW_EXIT_USAGE;
    }
    return -1; /* go on */
}

#define scalar_only(m) ((m) == ISW_METHOD_PAPER || (m) >= ISW_METHOD_ABS1) /* (the kernel's) */

int isw_cmd_bench(int argc, char **argv)
{
    const char *cmd = "bench";
    bench_args a = {NULL, NULL, 4, 48, 0, SCALING_PASSES, -1, -1, 0};
    int rc = parse_args(argc, argv, &a);
    if (rc >= 0) return rc;
    long cores = sysconf(_SC_NPROCESSORS_ONLN);
    cores = cores > 0 ? cores : 1;
    int maxt = (int)(a.threads ? a.threads : cores);
    if (a.path > 0 && !isw_kpath_available((isw_kpath)a.path)) {
        isw_cli_error(cmd, "--path %s: not available on this CPU or build",
                      isw_kpath_name((isw_kpath)a.path));
        return ISW_EXIT_USAGE;
    }
    if (scalar_only(a.method) && a.path > ISW_KPATH_SCALAR) {
        isw_cli_error(cmd, "--method %s runs on the scalar path only", isw_method_name(a.method));
        return ISW_EXIT_USAGE;
    }
    if (a.method == ISW_METHOD_EVENT32 && a.path == ISW_KPATH_SCALAR) {
        isw_cli_error(cmd, "--method event32 runs on the SIMD paths only (on the scalar path "
                           "it is the event method)");
        return ISW_EXIT_USAGE;
    }
    /* The scaling runs: the chosen (or the default, converged) method on the chosen (or the
     * fastest) path. */
    isw_kopts so = isw_kopts_default();
    so.method = a.method >= 0 ? (isw_method)a.method : ISW_METHOD_EVENT;
    so.path = isw_kpath_resolve(a.path > 0
                                    ? (isw_kpath)a.path
                                    : (scalar_only(so.method) ? ISW_KPATH_SCALAR : ISW_KPATH_AUTO));
    double la0[3], la1[3];
    loadavg(la0);

    bench_set b = {0};
    bench_inputs in = {0};
    isw_err err = {0};
    isw_status st = prepare(a.spec, (size_t)a.count, (size_t)a.ncases, &b, &err);
    if (st == ISW_OK) st = inputs_make(&b, &in, &err);
    if (st != ISW_OK) {
        isw_cli_error(cmd, "%s", err.msg);
        inputs_free(&in);
        bench_set_free(&b);
        return isw_cli_exit_for(st);
    }
    double npts = 0;
    for (size_t r = 0; r < b.nrec; r++)
        npts += (double)b.recs[r]->npts;
    npts /= (double)b.nrec;
    size_t total = in.na * b.nrec;

    /* The JSON object is built in memory: printed with --json, appended with --history. The
     * buffer is libc's (open_memstream): released with free(). */
    char *js = NULL;
    size_t jslen = 0;
    FILE *jf = open_memstream(&js, &jslen);
    if (!jf) {
        isw_cli_error(cmd, "out of memory");
        inputs_free(&in);
        bench_set_free(&b);
        return ISW_EXIT_FAIL;
    }
    if (!a.json)
        printf("%zu records (mean %.0f samples), %zu Table 3 cases x %zu levels = %zu analyses "
               "per run; load average %.2f %.2f %.2f\n\none thread\n"
               "%-7s %-8s %-6s %10s %12s %12s %6s\n",
               b.nrec, npts, b.ncases, b.job->nlevels, total, la0[0], la0[1], la0[2], "method",
               "path", "prec", "ns/step", "steps/s", "analyses/s", "cpu %");
    fprintf(jf, "{\"records\": %zu, \"mean_npts\": %.1f, \"analyses\": %zu, \"runs\": [", b.nrec,
            npts, total);
    double best_ns = 0, best_aps = 0, scalar_ns = 0, best_cpu_ns = 0;
    const char *best_path = "";
    int first = 1;
    double single_ns = 0;
    for (int m = 0; m <= ISW_METHOD_ABS4 && st == ISW_OK; m++) {
        if (a.method >= 0 ? m != a.method : m >= ISW_METHOD_ABS1) continue; /* absN if asked */
        for (int p = ISW_KPATH_SCALAR; p <= ISW_KPATH_AVX512 && st == ISW_OK; p++) {
            if (!isw_kpath_available((isw_kpath)p) || (scalar_only(m) && p != 1))
                continue; /* the paper's scheme and the abs methods have only the scalar path */
            if (m == ISW_METHOD_EVENT32 && p == ISW_KPATH_SCALAR)
                continue; /* (event32 there is the event method) */
            if (a.path > 0 && p != a.path) continue;
            if (a.path == ISW_KPATH_AUTO && p != (int)isw_kpath_resolve(ISW_KPATH_AUTO) &&
                !scalar_only(m))
                continue;
            isw_kopts o = isw_kopts_default();
            o.method = (isw_method)m;
            o.path = (isw_kpath)p;
            bench_fig f;
            st = run_set(&b, &in, &o, &f, &err);
            if (st != ISW_OK) break;
            double ns = 1e9 * f.seconds / f.steps, aps = f.analyses / f.seconds;
            if (m == ISW_METHOD_EVENT && (best_ns == 0 || ns < best_ns)) {
                best_ns = ns;
                best_cpu_ns = 1e9 * f.cpu_s / f.steps;
                best_aps = aps;
                best_path = isw_kpath_name((isw_kpath)p);
            }
            if (m == ISW_METHOD_EVENT && p == ISW_KPATH_SCALAR) scalar_ns = ns;
            const char *prec = m == ISW_METHOD_EVENT32 ? "single" : "double";
            if (m == ISW_METHOD_EVENT32 && (single_ns == 0 || ns < single_ns)) single_ns = ns;
            fprintf(jf,
                    "%s{\"method\": \"%s\", \"path\": \"%s\", \"precision\": \"%s\", "
                    "\"ns_per_step\": %.3f, \"steps_per_s\": %.4g, \"analyses_per_s\": %.4g, "
                    "\"seconds\": %.3f, \"cpu_share\": %.3f, \"cpu_ns_per_step\": %.3f}",
                    first ? "" : ", ", isw_method_name((isw_method)m), isw_kpath_name((isw_kpath)p),
                    prec, ns, f.steps / f.seconds, aps, f.seconds, f.cpu_s / f.seconds,
                    1e9 * f.cpu_s / f.steps);
            if (!a.json)
                printf("%-7s %-8s %-6s %10.2f %12.4g %12.4g %6.0f\n",
                       isw_method_name((isw_method)m), isw_kpath_name((isw_kpath)p), prec, ns,
                       f.steps / f.seconds, aps, 100 * f.cpu_s / f.seconds);
            first = 0;
        }
    }
    if (st == ISW_OK && first)
        st = isw_err_set(&err, ISW_ERR_USAGE, "no run matches --path and --method");

    /* Scaling: thread counts 1, 2, 4, ... and maxt, interleaved passes, best time of each. */
    int tc[32], ntc = 0;
    for (int t = 1; t < maxt && ntc < 31; t *= 2)
        tc[ntc++] = t;
    tc[ntc++] = maxt;
    bench_fig sf[32];
    memset(sf, 0, sizeof sf);
    omp_set_dynamic(0);
    for (int pass = 0; pass < (int)a.passes && st == ISW_OK; pass++)
        for (int i = 0; i < ntc && st == ISW_OK; i++) {
            bench_fig f;
            st = run_threads(&b, &in, &so, tc[i], &f, &err);
            if (st == ISW_OK && (sf[i].seconds == 0 || f.seconds < sf[i].seconds)) sf[i] = f;
        }
    if (st != ISW_OK) {
        fclose(jf);
        free(js);
        isw_cli_error(cmd, "%s", err.msg);
        inputs_free(&in);
        bench_set_free(&b);
        return isw_cli_exit_for(st);
    }
    loadavg(la1);
    double aps1 = sf[0].analyses / sf[0].seconds;
    double apsn = sf[ntc - 1].analyses / sf[ntc - 1].seconds;
    if (best_ns == 0) { /* no event row (paper, absN): the scaling runs' one-thread figures */
        best_ns = 1e9 * sf[0].seconds / sf[0].steps;
        best_cpu_ns = 1e9 * sf[0].cpu_s / sf[0].steps;
        best_aps = aps1;
        best_path = isw_kpath_name(so.path);
    }
    fprintf(jf,
            "], \"scaling_method\": \"%s\", \"scaling_path\": \"%s\", \"scaling_passes\": %ld, "
            "\"scaling\": [",
            isw_method_name(so.method), isw_kpath_name(so.path), a.passes);
    if (!a.json)
        printf("\nscaling: method %s, path %s, %d passes, best of each\n"
               "%7s %12s %12s %8s %6s\n",
               isw_method_name(so.method), isw_kpath_name(so.path), (int)a.passes, "threads",
               "analyses/s", "ns/step/core", "speedup", "cpu %");
    for (int i = 0; i < ntc; i++) {
        double aps = sf[i].analyses / sf[i].seconds;
        double nspc = 1e9 * sf[i].seconds * tc[i] / sf[i].steps;
        fprintf(jf,
                "%s{\"threads\": %d, \"analyses_per_s\": %.4g, \"ns_per_step_per_core\": %.3f, "
                "\"speedup\": %.3f, \"seconds\": %.3f, \"cpu_share\": %.3f}",
                i ? ", " : "", tc[i], aps, nspc, aps / aps1, sf[i].seconds,
                sf[i].cpu_s / (sf[i].seconds * tc[i]));
        if (!a.json)
            printf("%7d %12.4g %12.2f %8.2f %6.0f\n", tc[i], aps, nspc, aps / aps1,
                   100 * sf[i].cpu_s / (sf[i].seconds * tc[i]));
    }
    double projected = PAPER_ANALYSES / apsn;
    double projected_1t = PAPER_ANALYSES / (best_aps * (double)cores);
    fprintf(jf,
            "], \"ns_per_step\": %.3f, \"cpu_ns_per_step\": %.3f, \"path\": \"%s\", "
            "\"precision\": \"double\", \"single_ns_per_step\": %.3f, "
            "\"simd_speedup\": %.3f, \"cores\": %ld, \"threads\": %d, "
            "\"analyses_per_s_all_threads\": %.4g, \"paper_table3_projected_s\": %.1f, "
            "\"paper_table3_projected_1t_s\": %.1f, \"load_before\": %.2f, \"load_after\": %.2f}",
            best_ns, best_cpu_ns, best_path, single_ns, scalar_ns > 0 ? scalar_ns / best_ns : 0.0,
            cores, maxt, apsn, projected, projected_1t, la0[0], la1[0]);
    int werr = fclose(jf) != 0;
    if (werr || !js) {
        isw_cli_error(cmd, "out of memory");
        free(js);
        inputs_free(&in);
        bench_set_free(&b);
        return ISW_EXIT_FAIL;
    }
    if (a.json) {
        printf("%s\n", js);
    } else {
        if (scalar_ns > 0)
            printf("\ndefault method, %s path: %.2f ns per analysis-step (%.2fx the scalar path); "
                   "%.2f ns of CPU time\n",
                   best_path, best_ns, scalar_ns / best_ns, best_cpu_ns);
        else
            printf("\n%s path: %.2f ns per analysis-step; %.2f ns of CPU time\n", best_path,
                   best_ns, best_cpu_ns);
        if (single_ns > 0 && best_ns > 0 && a.method < 0)
            printf("event32 (the common slip step in single precision): %.2f ns per "
                   "analysis-step, %.2fx the default method\n",
                   single_ns, best_ns / single_ns);
        printf("projected paper Table 3 sweep (15.84e6 analyses on records like these):\n"
               "  %.0f s at the measured %d-thread rate (%.4g analyses/s, %ld cores online)\n"
               "  %.0f s at the one-thread rate x %ld cores\n"
               "load average after: %.2f %.2f %.2f\n",
               projected, maxt, apsn, cores, projected_1t, cores, la1[0], la1[1], la1[2]);
    }
    if (a.history && (st = append_history(a.history, js, la1, &err)) != ISW_OK)
        isw_cli_error(cmd, "%s", err.msg);
    free(js);
    inputs_free(&in);
    bench_set_free(&b);
    return st == ISW_OK ? ISW_EXIT_OK : isw_cli_exit_for(st);
}
