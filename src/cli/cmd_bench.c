/* cmd_bench.c - `isosweep bench`: how fast the integrator is (bench.h measures: one thread per
 * method and kernel path, then the scaling over threads). Speed targets live here, not in timed
 * tests. This file parses the options and prints the figures as text or JSON. */
#include <getopt.h>
#include <stdlib.h>

#include "cli.h"
#include "isosweep/bench.h"

#define SCALING_PASSES 3 /* interleaved passes over the thread counts (--passes) */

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
            ISW_BENCH_CHUNK, SCALING_PASSES);
}

typedef struct bench_args {
    const char *spec, *history;
    long count, ncases, threads, passes;
    int path;   /* -1: every available path */
    int method; /* -1: every method */
    int json;
} bench_args;

/* A numeric option's value into *v within [lo, hi]; 0, or -1 after the message. */
static int parse_long(const char *opt, long lo, long hi, long *v)
{
    if (isw_cli_long("bench", opt, optarg, v) != 0 || *v < lo || *v > hi) {
        isw_cli_error("bench", "--%s: need %ld to %ld", opt, lo, hi);
        return -1;
    }
    return 0;
}

/* The options into *a; -1 to go on, else the exit code. */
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
    int c, bad = 0;
    while (!bad && (c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        switch (c) {
        case 'h':
            help(stdout);
            return ISW_EXIT_OK;
        case 'r':
            a->spec = optarg;
            break;
        case 'n':
            bad = parse_long("count", 1, 100, &a->count);
            break;
        case 'c':
            bad = parse_long("cases", 1, 7920, &a->ncases);
            break;
        case 't':
            bad = parse_long("threads", 1, 4096, &a->threads);
            break;
        case 'P':
            bad = parse_long("passes", 1, 50, &a->passes);
            break;
        case 'p':
            if ((bad = -((a->path = isw_kpath_parse(optarg)) < 0)))
                isw_cli_error(cmd, "--path '%s': need auto, scalar, generic, avx2 or avx512",
                              optarg);
            break;
        case 'm':
            if ((bad = -((a->method = isw_method_parse(optarg)) < 0)))
                isw_cli_error(cmd, "--method '%s': need event, paper, event32, absN", optarg);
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
    if (bad) return ISW_EXIT_USAGE;
    if (optind < argc) {
        isw_cli_error(cmd, "unexpected argument '%s'", argv[optind]);
        return ISW_EXIT_USAGE;
    }
    return -1; /* go on */
}

/* A one-thread row as text (the isw_bench_opts callback: rows appear as they are measured). */
static void text_run(const isw_bench_run *r, void *user)
{
    (void)user;
    const isw_bench_fig *f = &r->fig;
    printf("%-7s %-8s %-6s %10.2f %12.4g %12.4g %6.0f\n", isw_method_name(r->method),
           isw_kpath_name(r->path), r->method == ISW_METHOD_EVENT32 ? "single" : "double",
           1e9 * f->seconds / f->steps, f->steps / f->seconds, f->analyses / f->seconds,
           100 * f->cpu_s / f->seconds);
}

static void text_head(const isw_bench_set *b, const double la0[3])
{
    printf("%zu records (mean %.0f samples), %zu Table 3 cases x %zu levels = %zu analyses "
           "per run; load average %.2f %.2f %.2f\n\none thread\n"
           "%-7s %-8s %-6s %10s %12s %12s %6s\n",
           b->nrec, b->mean_npts, b->ncases, b->job->nlevels, b->na * b->nrec, la0[0], la0[1],
           la0[2], "method", "path", "prec", "ns/step", "steps/s", "analyses/s", "cpu %");
}

static void text_scaling(const isw_bench_result *r, long passes)
{
    printf("\nscaling: method %s, path %s, %d passes, best of each\n"
           "%7s %12s %12s %8s %6s\n",
           isw_method_name(r->scaling.method), isw_kpath_name(r->scaling.path), (int)passes,
           "threads", "analyses/s", "ns/step/core", "speedup", "cpu %");
    for (int i = 0; i < r->nthreads; i++) {
        const isw_bench_fig *f = &r->scaling_fig[i];
        double aps = f->analyses / f->seconds, nspc = 1e9 * f->seconds * r->threads[i] / f->steps;
        printf("%7d %12.4g %12.2f %8.2f %6.0f\n", r->threads[i], aps, nspc, aps / r->aps1,
               100 * f->cpu_s / (f->seconds * r->threads[i]));
    }
}

static void text_tail(const isw_bench_result *r, int method, const double la1[3])
{
    const char *best_path = isw_kpath_name(r->best_path);
    if (r->scalar_ns > 0)
        printf("\ndefault method, %s path: %.2f ns per analysis-step (%.2fx the scalar path); "
               "%.2f ns of CPU time\n",
               best_path, r->best_ns, r->scalar_ns / r->best_ns, r->best_cpu_ns);
    else
        printf("\n%s path: %.2f ns per analysis-step; %.2f ns of CPU time\n", best_path, r->best_ns,
               r->best_cpu_ns);
    if (r->single_ns > 0 && r->best_ns > 0 && method < 0)
        printf("event32 (the common slip step in single precision): %.2f ns per "
               "analysis-step, %.2fx the default method\n",
               r->single_ns, r->best_ns / r->single_ns);
    printf("projected paper Table 3 sweep (15.84e6 analyses on records like these):\n"
           "  %.0f s at the measured %d-thread rate (%.4g analyses/s, %ld cores online)\n"
           "  %.0f s at the one-thread rate x %ld cores\n"
           "load average after: %.2f %.2f %.2f\n",
           r->projected, r->threads[r->nthreads - 1], r->apsn, r->cores, r->projected_1t, r->cores,
           la1[0], la1[1], la1[2]);
}

/* The JSON object (one line): printed with --json, appended with --history. */
static void json_write(FILE *jf, const isw_bench_set *b, const isw_bench_result *r, long passes,
                       const double la0[3], const double la1[3])
{
    fprintf(jf, "{\"records\": %zu, \"mean_npts\": %.1f, \"analyses\": %zu, \"runs\": [", b->nrec,
            b->mean_npts, b->na * b->nrec);
    for (size_t k = 0; k < r->nruns; k++) {
        const isw_bench_fig *f = &r->runs[k].fig;
        isw_method m = r->runs[k].method;
        fprintf(jf,
                "%s{\"method\": \"%s\", \"path\": \"%s\", \"precision\": \"%s\", "
                "\"ns_per_step\": %.3f, \"steps_per_s\": %.4g, \"analyses_per_s\": %.4g, "
                "\"seconds\": %.3f, \"cpu_share\": %.3f, \"cpu_ns_per_step\": %.3f}",
                k ? ", " : "", isw_method_name(m), isw_kpath_name(r->runs[k].path),
                m == ISW_METHOD_EVENT32 ? "single" : "double", 1e9 * f->seconds / f->steps,
                f->steps / f->seconds, f->analyses / f->seconds, f->seconds, f->cpu_s / f->seconds,
                1e9 * f->cpu_s / f->steps);
    }
    fprintf(jf,
            "], \"scaling_method\": \"%s\", \"scaling_path\": \"%s\", \"scaling_passes\": %ld, "
            "\"scaling\": [",
            isw_method_name(r->scaling.method), isw_kpath_name(r->scaling.path), passes);
    for (int i = 0; i < r->nthreads; i++) {
        const isw_bench_fig *f = &r->scaling_fig[i];
        double aps = f->analyses / f->seconds, nspc = 1e9 * f->seconds * r->threads[i] / f->steps;
        fprintf(jf,
                "%s{\"threads\": %d, \"analyses_per_s\": %.4g, \"ns_per_step_per_core\": %.3f, "
                "\"speedup\": %.3f, \"seconds\": %.3f, \"cpu_share\": %.3f}",
                i ? ", " : "", r->threads[i], aps, nspc, aps / r->aps1, f->seconds,
                f->cpu_s / (f->seconds * r->threads[i]));
    }
    fprintf(jf,
            "], \"ns_per_step\": %.3f, \"cpu_ns_per_step\": %.3f, \"path\": \"%s\", "
            "\"precision\": \"double\", \"single_ns_per_step\": %.3f, "
            "\"simd_speedup\": %.3f, \"cores\": %ld, \"threads\": %d, "
            "\"analyses_per_s_all_threads\": %.4g, \"paper_table3_projected_s\": %.1f, "
            "\"paper_table3_projected_1t_s\": %.1f, \"load_before\": %.2f, \"load_after\": %.2f}",
            r->best_ns, r->best_cpu_ns, isw_kpath_name(r->best_path), r->single_ns,
            r->scalar_ns > 0 ? r->scalar_ns / r->best_ns : 0.0, r->cores,
            r->threads[r->nthreads - 1], r->apsn, r->projected, r->projected_1t, la0[0], la1[0]);
}

/* Print (text, or JSON with --json) and append to --history; the exit code. */
static int report(const bench_args *a, const isw_bench_set *b, const isw_bench_result *r,
                  const double la0[3], const double la1[3])
{
    if (!a->json) {
        text_scaling(r, a->passes);
        text_tail(r, a->method, la1);
    }
    /* The buffer is libc's (open_memstream): released with free(). */
    char *js = NULL;
    size_t jslen = 0;
    FILE *jf = open_memstream(&js, &jslen);
    if (jf) json_write(jf, b, r, a->passes, la0, la1);
    if (!jf || fclose(jf) != 0 || !js) {
        isw_cli_error("bench", "out of memory");
        free(js);
        return ISW_EXIT_FAIL;
    }
    if (a->json) printf("%s\n", js);
    isw_err err = {0};
    isw_status st = ISW_OK;
    if (a->history && (st = isw_bench_append_history(a->history, js, la1, &err)) != ISW_OK)
        isw_cli_error("bench", "%s", err.msg);
    free(js);
    return st == ISW_OK ? ISW_EXIT_OK : isw_cli_exit_for(st);
}

int isw_cmd_bench(int argc, char **argv)
{
    bench_args a = {NULL, NULL, 4, 48, 0, SCALING_PASSES, -1, -1, 0};
    int rc = parse_args(argc, argv, &a);
    if (rc >= 0) return rc;
    isw_err err = {0};
    if (isw_bench_check(a.method, a.path, &err) != ISW_OK) {
        isw_cli_error("bench", "%s", err.msg);
        return ISW_EXIT_USAGE;
    }
    double la0[3], la1[3];
    isw_bench_loadavg(la0);
    isw_bench_set b;
    isw_bench_result r;
    isw_status st = isw_bench_prepare(a.spec, (size_t)a.count, (size_t)a.ncases, &b, &err);
    if (st == ISW_OK) {
        if (!a.json) text_head(&b, la0);
        isw_bench_opts o = {.method = a.method,
                            .path = a.path,
                            .passes = (int)a.passes,
                            .max_threads = (int)(a.threads ? a.threads : isw_bench_cores()),
                            .on_run = a.json ? NULL : text_run};
        st = isw_bench_measure(&b, &o, &r, &err);
    }
    if (st == ISW_OK) {
        isw_bench_loadavg(la1);
        rc = report(&a, &b, &r, la0, la1);
    } else {
        isw_cli_error("bench", "%s", err.msg);
        rc = isw_cli_exit_for(st);
    }
    isw_bench_set_free(&b);
    return rc;
}
