/* cmd_bench.c - `isosweep bench`: how fast the integrator is. A fixed, deterministic set of
 * analyses (a uniform sample of the paper's Table 3 cases at 20 intensity levels on a few
 * records) is run once per method and kernel path on one thread; figures are integration steps
 * per second, ns per analysis-step and analyses per second. Speed targets live here, not in
 * timed tests. */
#include <getopt.h>
#include <math.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "cli.h"
#include "isosweep/job.h"
#include "isosweep/kernel.h"
#include "isosweep/reclib.h"
#include "isosweep/spectrum.h"
#include "isosweep/synth.h"

/* The paper's Table 3 (MODEL.md), parsed by the job reader so the case order is the job's. */
static const char table3_job[] = "[job]\nname = bench-table3\n"
                                 "[grid table3]\nC = 0:250:50\nK = 100:600:100\n"
                                 "h1h0 = 0.5/0.1, 0.5/0.2, 0.5/0.3, 0.5/0.4, 0.5/0.5, 1.0/0.1, "
                                 "1.0/0.2, 1.0/0.4, 1.0/0.6, 1.0/0.8, 1.0/1.0\n"
                                 "mu0 = 0.005, 0.01, 0.02, 0.1\nr = 0.01, 0.02, 0.03, 0.04, 0.1\n"
                                 "[records]\nsource = synth\n[levels]\npga = 0.05:1.00:0.05\n";

#define PAPER_ANALYSES 15840000.0 /* 7920 cases x 20 records x 100 levels */

static void help(FILE *fp)
{
    fprintf(fp,
            "usage: isosweep bench [--records SPEC] [--count N] [--cases N] [--json]\n\n"
            "Runs a fixed set of analyses - a uniform sample of the paper's Table 3 cases at\n"
            "20 levels (0.05-1.00 g) on each record, records scaled to GB 50011 (site III,\n"
            "group 1) at PGA 1 g - once per method and kernel path on one thread, and prints\n"
            "steps/s, ns per analysis-step and analyses/s.\n\n"
            "  --records SPEC  records to use (file, folder, LIB.h5, @LIST) instead of the\n"
            "                  built-in synthetic suite\n"
            "  --count N       synthetic records to generate (4)\n"
            "  --cases N       Table 3 cases in the sample (48)\n"
            "  --json          one JSON object on stdout; ns_per_step is the default method on\n"
            "                  the fastest path, per core; paper_table3_projected_s the paper's\n"
            "                  15.84 million analyses at the measured one-thread rate divided\n"
            "                  by the cores, for records like these\n");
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

static isw_status prepare(const char *spec, size_t count, size_t ncases, bench_set *b,
                          isw_err *err)
{
    isw_status st;
    isw_target *tgt = NULL;
    st = isw_target_gb50011("III", 1, 0.05, 1.0, ISW_GB_TAIL_LINEAR, &tgt, err);
    if (st == ISW_OK && spec) {
        isw_record_opts ro = isw_record_opts_default();
        st = isw_records_load(spec, &ro, &b->recs, &b->nrec, err);
    } else if (st == ISW_OK) {
        isw_synth_opts so = isw_synth_opts_default();
        so.count = count;
        /* a few records cannot hold the suite-mean band; the benchmark only needs their shape */
        so.tol_mean = so.tol_record = 1.0;
        st = isw_synth_suite(tgt, &so, &b->recs, NULL, err);
        b->nrec = st == ISW_OK ? count : 0;
    }
    isw_scale_result *sr = NULL;
    if (st == ISW_OK) {
        isw_scale_opts sco = isw_scale_opts_default();
        st = isw_scale_suite((const isw_record *const *)b->recs, b->nrec, tgt, &sco, &sr, err);
    }
    if (st == ISW_OK && !(b->factor = isw_alloc(b->nrec * sizeof *b->factor)))
        st = isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
    if (st == ISW_OK)
        memcpy(b->factor, sr->factor, b->nrec * sizeof *b->factor);
    isw_scale_result_free(sr);
    isw_target_free(tgt);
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
} bench_fig;

/* Run every sampled (case, level) on every record once with options o on this thread. */
static isw_status run_set(const bench_set *b, const isw_kopts *o, bench_fig *f, isw_err *err)
{
    size_t nl = b->job->nlevels, na = b->ncases * nl;
    isw_iso *sets = isw_alloc(na * sizeof *sets);
    double *sc = isw_alloc(na * sizeof *sc);
    isw_result *res = isw_alloc(na * sizeof *res);
    isw_status st = ISW_OK;
    if (!sets || !sc || !res)
        st = isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
    memset(f, 0, sizeof *f);
    for (size_t r = 0; st == ISW_OK && r < b->nrec; r++) {
        const isw_record *rec = b->recs[r];
        for (size_t c = 0; c < b->ncases; c++)
            for (size_t l = 0; l < nl; l++) {
                sets[c * nl + l] = b->job->cases[b->cases[c]];
                sc[c * nl + l] = b->factor[r] * b->job->levels_g[l] * b->job->g_mps2;
            }
        double t0 = isw_now_s();
        st = isw_kernel_run(o, sets, sc, na, rec->acc_g, rec->npts, rec->dt_s, res, err);
        f->seconds += isw_now_s() - t0;
        for (size_t i = 0; i < na; i++)
            f->steps += res[i].steps;
        f->analyses += (double)na;
    }
    isw_free(sets);
    isw_free(sc);
    isw_free(res);
    return st;
}

int isw_cmd_bench(int argc, char **argv)
{
    static const struct option opts[] = {{"help", no_argument, NULL, 'h'},
                                         {"records", required_argument, NULL, 'r'},
                                         {"count", required_argument, NULL, 'n'},
                                         {"cases", required_argument, NULL, 'c'},
                                         {"json", no_argument, NULL, 'j'},
                                         {NULL, 0, NULL, 0}};
    const char *cmd = "bench", *spec = NULL;
    long count = 4, ncases = 48;
    int json = 0, c;
    while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        switch (c) {
        case 'h':
            help(stdout);
            return ISW_EXIT_OK;
        case 'r':
            spec = optarg;
            break;
        case 'n':
            if (isw_cli_long(cmd, "count", optarg, &count) != 0 || count < 1 || count > 100) {
                isw_cli_error(cmd, "--count: need 1 to 100");
                return ISW_EXIT_USAGE;
            }
            break;
        case 'c':
            if (isw_cli_long(cmd, "cases", optarg, &ncases) != 0 || ncases < 1 || ncases > 7920) {
                isw_cli_error(cmd, "--cases: need 1 to 7920");
                return ISW_EXIT_USAGE;
            }
            break;
        case 'j':
            json = 1;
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
    bench_set b = {0};
    isw_err err = {0};
    isw_status st = prepare(spec, (size_t)count, (size_t)ncases, &b, &err);
    if (st != ISW_OK) {
        isw_cli_error(cmd, "%s", err.msg);
        bench_set_free(&b);
        return isw_cli_exit_for(st);
    }
    double npts = 0;
    for (size_t r = 0; r < b.nrec; r++)
        npts += (double)b.recs[r]->npts;
    npts /= (double)b.nrec;
    long cores = sysconf(_SC_NPROCESSORS_ONLN);
    cores = cores > 0 ? cores : 1;
    if (!json)
        printf("%zu records (mean %.0f samples), %zu Table 3 cases x %zu levels = %zu analyses "
               "per run, one thread\n\n%-6s %-8s %10s %12s %12s\n",
               b.nrec, npts, b.ncases, b.job->nlevels, b.ncases * b.job->nlevels * b.nrec,
               "method", "path", "ns/step", "steps/s", "analyses/s");
    else
        printf("{\"records\": %zu, \"mean_npts\": %.1f, \"analyses\": %zu, \"runs\": [", b.nrec,
               npts, b.ncases * b.job->nlevels * b.nrec);
    double best_ns = 0, best_aps = 0, scalar_ns = 0;
    const char *best_path = "";
    int first = 1;
    for (int m = 0; m < 2 && st == ISW_OK; m++) {
        for (int p = ISW_KPATH_SCALAR; p <= ISW_KPATH_AVX512 && st == ISW_OK; p++) {
            if (!isw_kpath_available((isw_kpath)p) || (m == ISW_METHOD_PAPER && p != 1))
                continue; /* the paper's scheme has only the scalar path */
            isw_kopts o = isw_kopts_default();
            o.method = (isw_method)m;
            o.path = (isw_kpath)p;
            bench_fig f;
            st = run_set(&b, &o, &f, &err);
            if (st != ISW_OK)
                break;
            double ns = 1e9 * f.seconds / f.steps, aps = f.analyses / f.seconds;
            if (m == ISW_METHOD_EVENT && (best_ns == 0 || ns < best_ns)) {
                best_ns = ns;
                best_aps = aps;
                best_path = isw_kpath_name((isw_kpath)p);
            }
            if (m == ISW_METHOD_EVENT && p == ISW_KPATH_SCALAR)
                scalar_ns = ns;
            if (json)
                printf("%s{\"method\": \"%s\", \"path\": \"%s\", \"ns_per_step\": %.3f, "
                       "\"steps_per_s\": %.4g, \"analyses_per_s\": %.4g, \"seconds\": %.3f}",
                       first ? "" : ", ", isw_method_name((isw_method)m),
                       isw_kpath_name((isw_kpath)p), ns, f.steps / f.seconds, aps, f.seconds);
            else
                printf("%-6s %-8s %10.2f %12.4g %12.4g\n", isw_method_name((isw_method)m),
                       isw_kpath_name((isw_kpath)p), ns, f.steps / f.seconds, aps);
            first = 0;
        }
    }
    if (st != ISW_OK) {
        if (json)
            printf("]}\n");
        isw_cli_error(cmd, "%s", err.msg);
        bench_set_free(&b);
        return isw_cli_exit_for(st);
    }
    double projected = PAPER_ANALYSES / (best_aps * (double)cores);
    if (json)
        printf("], \"ns_per_step\": %.3f, \"path\": \"%s\", \"simd_speedup\": %.3f, "
               "\"cores\": %ld, \"paper_table3_projected_s\": %.1f}\n",
               best_ns, best_path, scalar_ns / best_ns, cores, projected);
    else
        printf("\ndefault method, %s path: %.2f ns per analysis-step (%.2fx the scalar path)\n"
               "projected paper Table 3 sweep (15.84e6 analyses on records like these, %ld "
               "cores at the one-thread rate): %.0f s\n",
               best_path, best_ns, scalar_ns / best_ns, cores, projected);
    bench_set_free(&b);
    return ISW_EXIT_OK;
}
