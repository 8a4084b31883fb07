/* bench.c - see bench.h. */
#include "isosweep/bench.h"
#include "isosweep/suite.h"

#include <omp.h>
#include <stdio.h>
#include <string.h>
#include <time.h>
#include <unistd.h>

#include "isosweep/json.h"
#include "isosweep/reclib.h"
#include "isosweep/spectrum.h"
#include "isosweep/synth.h"
#include "isosweep_version.h"

/* The paper's Table 3, parsed by the job reader so the case order is the job's. */
static const char table3_job[] = "[job]\nname = bench-table3\n"
                                 "[grid table3]\nC = 0:250:50\nK = 100:600:100\n"
                                 "h1h0 = 0.5/0.1, 0.5/0.2, 0.5/0.3, 0.5/0.4, 0.5/0.5, 1.0/0.1, "
                                 "1.0/0.2, 1.0/0.4, 1.0/0.6, 1.0/0.8, 1.0/1.0\n"
                                 "mu0 = 0.005, 0.01, 0.02, 0.1\nr = 0.01, 0.02, 0.03, 0.04, 0.1\n"
                                 "[records]\nsource = synth\n[levels]\npga = 0.05:1.00:0.05\n";

isw_status isw_bench_suite_load(const char *spec, size_t count, isw_record ***recs, size_t *nrec,
                                double **factor, isw_err *err)
{
    *recs = NULL;
    *nrec = 0;
    *factor = NULL;
    isw_suite s;
    isw_status st = isw_suite_standard(spec, count, &s, err);
    if (st == ISW_OK && !(*factor = isw_alloc(s.nrec * sizeof **factor)))
        st = isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
    if (st == ISW_OK) {
        memcpy(*factor, s.factor, s.nrec * sizeof **factor);
        *recs = s.recs; /* the records move to the caller */
        *nrec = s.nrec;
        s.recs = NULL;
        s.nrec = 0;
    }
    isw_suite_free(&s);
    return st;
}

void isw_bench_set_free(isw_bench_set *b)
{
    isw_records_free(b->recs, b->nrec);
    isw_free(b->factor);
    isw_job_free(b->job);
    isw_free(b->cases);
    isw_free(b->sets);
    isw_free(b->sc);
    isw_free(b->res);
    memset(b, 0, sizeof *b);
}

static isw_status inputs_make(isw_bench_set *b, isw_err *err)
{
    size_t nl = b->job->nlevels;
    b->na = b->ncases * nl;
    size_t n = b->na * b->nrec;
    b->sets = isw_alloc(n * sizeof *b->sets);
    b->sc = isw_alloc(n * sizeof *b->sc);
    b->res = isw_alloc(n * sizeof *b->res);
    if (!b->sets || !b->sc || !b->res) return isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
    for (size_t r = 0; r < b->nrec; r++)
        for (size_t c = 0; c < b->ncases; c++)
            for (size_t l = 0; l < nl; l++) {
                size_t i = r * b->na + c * nl + l;
                b->sets[i] = b->job->cases[b->cases[c]];
                b->sc[i] = b->factor[r] * b->job->levels_g[l] * b->job->g_mps2;
            }
    b->mean_npts = 0;
    for (size_t r = 0; r < b->nrec; r++)
        b->mean_npts += (double)b->recs[r]->npts;
    b->mean_npts /= (double)b->nrec;
    return ISW_OK;
}

isw_status isw_bench_prepare(const char *spec, size_t count, size_t ncases, isw_bench_set *b,
                             isw_err *err)
{
    memset(b, 0, sizeof *b);
    isw_status st = isw_bench_suite_load(spec, count, &b->recs, &b->nrec, &b->factor, err);
    if (st == ISW_OK)
        st = isw_job_parse(table3_job, sizeof table3_job - 1, "<bench>", &b->job, err);
    if (st != ISW_OK) return st;
    size_t n = ncases < b->job->ncases ? ncases : b->job->ncases;
    if (!(b->cases = isw_alloc(n * sizeof *b->cases)))
        return isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
    for (size_t i = 0; i < n; i++) /* uniform over the case order, offset to the middle */
        b->cases[i] = (2 * i + 1) * b->job->ncases / (2 * n);
    b->ncases = n;
    return inputs_make(b, err);
}

/* CPU time of the calling thread, s. */
static double thread_cpu_s(void)
{
    struct timespec ts;
    if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts) != 0) return 0;
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Every analysis once with options o on this thread, one kernel call per record. */
static isw_status run_set(const isw_bench_set *b, const isw_kopts *o, isw_bench_fig *f,
                          isw_err *err)
{
    isw_status st = ISW_OK;
    memset(f, 0, sizeof *f);
    for (size_t r = 0; st == ISW_OK && r < b->nrec; r++) {
        const isw_record *rec = b->recs[r];
        size_t i0 = r * b->na;
        double t0 = isw_now_s(), c0 = thread_cpu_s();
        st = isw_kernel_run(o, b->sets + i0, b->sc + i0, b->na, rec->acc_g, rec->npts, rec->dt_s,
                            b->res + i0, err);
        f->cpu_s += thread_cpu_s() - c0;
        f->seconds += isw_now_s() - t0;
        for (size_t i = 0; i < b->na; i++)
            f->steps += b->res[i0 + i].steps;
        f->analyses += (double)b->na;
    }
    return st;
}

/* The same analyses on `threads` OpenMP threads: chunks of ISW_BENCH_CHUNK analyses of one
 * record, scheduled dynamically (costs differ a lot between cases and levels). Wall time of the
 * whole parallel loop. */
static isw_status run_threads(const isw_bench_set *b, const isw_kopts *o, int threads,
                              isw_bench_fig *f, isw_err *err)
{
    const long per_rec = (long)((b->na + ISW_BENCH_CHUNK - 1) / ISW_BENCH_CHUNK);
    const long ntask = per_rec * (long)b->nrec;
    isw_status st = ISW_OK;
    isw_err first = {ISW_OK, ""};
    double t0 = isw_now_s(), cpu = 0;
#pragma omp parallel num_threads(threads) reduction(+ : cpu)
    {
        double c0 = thread_cpu_s();
#pragma omp for schedule(dynamic)
        for (long k = 0; k < ntask; k++) {
            size_t r = (size_t)(k / per_rec), a0 = (size_t)(k % per_rec) * ISW_BENCH_CHUNK;
            size_t a1 = a0 + ISW_BENCH_CHUNK < b->na ? a0 + ISW_BENCH_CHUNK : b->na;
            const isw_record *rec = b->recs[r];
            size_t i0 = r * b->na + a0;
            isw_err e;
            isw_status s = isw_kernel_run(o, b->sets + i0, b->sc + i0, a1 - a0, rec->acc_g,
                                          rec->npts, rec->dt_s, b->res + i0, &e);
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
    for (size_t i = 0; i < b->na * b->nrec; i++)
        f->steps += b->res[i].steps;
    f->analyses = (double)(b->na * b->nrec);
    return ISW_OK;
}

/* The methods the kernel runs on its scalar path only: the paper's scheme and abs1..abs4. */
static int scalar_only(int m)
{
    return m == ISW_METHOD_PAPER || m >= ISW_METHOD_ABS1;
}

isw_status isw_bench_check(int method, int path, isw_err *err)
{
    if (path > 0 && !isw_kpath_available((isw_kpath)path))
        return isw_err_set(err, ISW_ERR_USAGE, "--path %s: not available on this CPU or build",
                           isw_kpath_name((isw_kpath)path));
    if (scalar_only(method) && path > ISW_KPATH_SCALAR)
        return isw_err_set(err, ISW_ERR_USAGE, "--method %s runs on the scalar path only",
                           isw_method_name((isw_method)method));
    if (method == ISW_METHOD_EVENT32 && path == ISW_KPATH_SCALAR)
        return isw_err_set(err, ISW_ERR_USAGE,
                           "--method event32 runs on the SIMD paths only (on the scalar path "
                           "it is the event method)");
    return ISW_OK;
}

isw_kopts isw_bench_scaling_kopts(int method, int path)
{
    isw_kopts so = isw_kopts_default();
    so.method = method >= 0 ? (isw_method)method : ISW_METHOD_EVENT;
    so.path = isw_kpath_resolve(
        path > 0 ? (isw_kpath)path : (scalar_only(so.method) ? ISW_KPATH_SCALAR : ISW_KPATH_AUTO));
    return so;
}

/* 1 when the one-thread row (m, p) is measured under o. */
static int selected(const isw_bench_opts *o, int m, int p)
{
    if (o->method >= 0 ? m != o->method : m >= ISW_METHOD_ABS1) return 0; /* absN if asked */
    if (!isw_kpath_available((isw_kpath)p)) return 0;
    if (scalar_only(m) && p != ISW_KPATH_SCALAR) return 0;          /* its only path */
    if (m == ISW_METHOD_EVENT32 && p == ISW_KPATH_SCALAR) return 0; /* there: the event method */
    if (o->path > 0 && p != o->path) return 0;
    if (o->path == ISW_KPATH_AUTO && p != (int)isw_kpath_resolve(ISW_KPATH_AUTO) && !scalar_only(m))
        return 0;
    return 1;
}

/* The one-thread rows, and the best figures among them. */
static isw_status measure_runs(const isw_bench_set *b, const isw_bench_opts *o,
                               isw_bench_result *out, isw_err *err)
{
    for (int m = 0; m <= ISW_METHOD_ABS4; m++)
        for (int p = ISW_KPATH_SCALAR; p <= ISW_KPATH_AVX512; p++) {
            if (!selected(o, m, p) || out->nruns == ISW_BENCH_MAX_RUNS) continue;
            isw_bench_run *r = &out->runs[out->nruns];
            isw_kopts ko = isw_kopts_default();
            r->method = ko.method = (isw_method)m;
            r->path = ko.path = (isw_kpath)p;
            isw_status st = run_set(b, &ko, &r->fig, err);
            if (st != ISW_OK) return st;
            out->nruns++;
            const isw_bench_fig *f = &r->fig;
            double ns = 1e9 * f->seconds / f->steps;
            if (m == ISW_METHOD_EVENT && (out->best_ns == 0 || ns < out->best_ns)) {
                out->best_ns = ns;
                out->best_cpu_ns = 1e9 * f->cpu_s / f->steps;
                out->best_aps = f->analyses / f->seconds;
                out->best_path = (isw_kpath)p;
            }
            if (m == ISW_METHOD_EVENT && p == ISW_KPATH_SCALAR) out->scalar_ns = ns;
            if (m == ISW_METHOD_EVENT32 && (out->single_ns == 0 || ns < out->single_ns))
                out->single_ns = ns;
            if (o->on_run) o->on_run(r, o->user);
        }
    if (out->nruns == 0)
        return isw_err_set(err, ISW_ERR_USAGE, "no run matches --path and --method");
    return ISW_OK;
}

/* Scaling: thread counts 1, 2, 4, ... and the most, interleaved passes, best time of each. */
static isw_status measure_scaling(const isw_bench_set *b, const isw_bench_opts *o,
                                  isw_bench_result *out, isw_err *err)
{
    int ntc = 0;
    for (int t = 1; t < o->max_threads && ntc < ISW_BENCH_MAX_THREAD_COUNTS - 1; t *= 2)
        out->threads[ntc++] = t;
    out->threads[ntc++] = o->max_threads;
    out->nthreads = ntc;
    omp_set_dynamic(0);
    for (int pass = 0; pass < o->passes; pass++)
        for (int i = 0; i < ntc; i++) {
            isw_bench_fig f;
            isw_status st = run_threads(b, &out->scaling, out->threads[i], &f, err);
            if (st != ISW_OK) return st;
            isw_bench_fig *best = &out->scaling_fig[i];
            if (best->seconds == 0 || f.seconds < best->seconds) *best = f;
        }
    if (out->best_ns == 0) { /* no event row (--method paper): the one-thread scaling figures */
        const isw_bench_fig *f = &out->scaling_fig[0];
        out->best_ns = 1e9 * f->seconds / f->steps;
        out->best_cpu_ns = 1e9 * f->cpu_s / f->steps;
        out->best_aps = f->analyses / f->seconds;
        out->best_path = out->scaling.path;
    }
    const isw_bench_fig *f1 = &out->scaling_fig[0], *fn = &out->scaling_fig[ntc - 1];
    out->cores = isw_bench_cores();
    out->aps1 = f1->analyses / f1->seconds;
    out->apsn = fn->analyses / fn->seconds;
    out->projected = ISW_BENCH_PAPER_ANALYSES / out->apsn;
    out->projected_1t = ISW_BENCH_PAPER_ANALYSES / (out->best_aps * (double)out->cores);
    return ISW_OK;
}

isw_status isw_bench_measure(const isw_bench_set *b, const isw_bench_opts *o, isw_bench_result *out,
                             isw_err *err)
{
    memset(out, 0, sizeof *out);
    out->scaling = isw_bench_scaling_kopts(o->method, o->path);
    isw_status st = measure_runs(b, o, out, err);
    if (st == ISW_OK) st = measure_scaling(b, o, out, err);
    return st;
}

void isw_bench_loadavg(double la[3])
{
    la[0] = la[1] = la[2] = -1;
    FILE *fp = fopen("/proc/loadavg", "r");
    if (!fp) return;
    if (fscanf(fp, "%lf %lf %lf", &la[0], &la[1], &la[2]) != 3) la[0] = la[1] = la[2] = -1;
    fclose(fp);
}

long isw_bench_cores(void)
{
    long cores = sysconf(_SC_NPROCESSORS_ONLN);
    return cores > 0 ? cores : 1;
}

/* A JSON string literal (quoted, escaped). */
isw_status isw_bench_append_history(const char *path, const char *json, const double la[3],
                                    isw_err *err)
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
    size_t n = strlen(json);
    fwrite(json, 1, n - 1, fp); /* without the closing brace */
    fprintf(fp, ", \"utc\": \"%s\", \"git\": ", utc);
    isw_json_string(fp, git);
    fprintf(fp, ", \"version\": \"%s\", \"host\": ", ISW_VERSION);
    isw_json_string(fp, host);
    fprintf(fp, ", \"loadavg\": [%.2f, %.2f, %.2f]}\n", la[0], la[1], la[2]);
    if (ferror(fp) | (fclose(fp) != 0))
        return isw_err_set(err, ISW_ERR_IO, "%s: write failed", path);
    return ISW_OK;
}
