/* engine_drv.c - a whole engine run (isw_engine_run) on a tiny built-in sweep, without a job
 * file: the determinism and cube tests run it under mpiexec with different ranks, threads and
 * chunkings and compare the files.
 *   engine_drv OUT.h5 [--threads N] [--cpi CASES_PER_ITEM] [--chunk MAX_ITEMS] [--force]
 *              [--big] [--cases N] [--levels N] [--npts N]   (larger sweeps, for timing)
 *              [--bench SECONDS]   isw_bench_engine: bare kernel vs engine on this rank
 *              [--batch N]   analyses per kernel call
 *              [--fake]   no kernel: each item's values are made up (the master's capacity:
 *                         items per second handed out and reduced)
 *              [--master-idle]   rank 0 only hands out and reduces (computes no items)
 *              [--no-peaks]      counts only, as a big job (paper-table3.job) keeps them */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "fake_item.h"
#include "isosweep/engine.h"
#include "isosweep/units.h"
#include "isosweep/worker.h"

#define NREC 3
#define NPTS_MAX 20000
#define PI 3.14159265358979323846

/* A task without the kernel: values depend only on the analysis, as the kernel's would. */
static isw_status fake_task(const isw_task *t, double *vals, void *user, isw_err *err)
{
    (void)err;
    const isw_sweep *sw = user;
    for (size_t i = 0; i < t->nitems; i++)
        vals = fake_item(sw, t->item0 + i, vals);
    return ISW_OK;
}

static void progress(void *user, const isw_progress *p)
{
    (void)user;
    fprintf(stderr, "engine_drv: %zu/%zu analyses, %.0f/s%s\n", p->done, p->total, p->rate_aps,
            p->final ? " (final)" : "");
}

int main(int argc, char **argv)
{
    isw_err err;
    if (isw_par_init(&argc, &argv, &err) != ISW_OK) {
        fprintf(stderr, "engine_drv: %s\n", err.msg);
        return 1;
    }
    const char *out = NULL;
    int threads = 0, force = 0, big = 0, fake = 0, master_idle = 0, peaks = 1;
    size_t cpi = 0, chunk = 0, batch = 0, ncases = 14, nlev = 6, npts0 = 600;
    double bench_s = 0;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--threads") && i + 1 < argc)
            threads = atoi(argv[++i]);
        else if (!strcmp(argv[i], "--cpi") && i + 1 < argc)
            cpi = (size_t)atol(argv[++i]);
        else if (!strcmp(argv[i], "--chunk") && i + 1 < argc)
            chunk = (size_t)atol(argv[++i]);
        else if (!strcmp(argv[i], "--force"))
            force = 1;
        else if (!strcmp(argv[i], "--batch") && i + 1 < argc)
            batch = (size_t)atol(argv[++i]);
        else if (!strcmp(argv[i], "--fake"))
            fake = 1;
        else if (!strcmp(argv[i], "--master-idle"))
            master_idle = 1;
        else if (!strcmp(argv[i], "--no-peaks"))
            peaks = 0;
        else if (!strcmp(argv[i], "--big"))
            big = 1;
        else if (!strcmp(argv[i], "--cases") && i + 1 < argc)
            ncases = (size_t)atol(argv[++i]);
        else if (!strcmp(argv[i], "--levels") && i + 1 < argc)
            nlev = (size_t)atol(argv[++i]);
        else if (!strcmp(argv[i], "--npts") && i + 1 < argc)
            npts0 = (size_t)atol(argv[++i]);
        else if (!strcmp(argv[i], "--bench") && i + 1 < argc)
            bench_s = atof(argv[++i]);
        else
            out = argv[i];
    }
    if (big) {
        ncases = 96;
        nlev = 20;
    }
    if (npts0 < 100 || npts0 > NPTS_MAX || ncases < 1 || nlev < 1) out = NULL;
    if (!out && bench_s > 0) out = "/dev/null";
    if (!out) {
        fprintf(stderr, "usage: engine_drv OUT.h5 [--threads N] [--cpi N] [--chunk N]\n");
        isw_par_finalize();
        return 2;
    }
    /* Cases: a small grid around the paper's reference case, both laws. */
    isw_iso *cases = calloc(ncases, sizeof *cases);
    const char **grid = calloc(ncases, sizeof *grid);
    for (size_t c = 0; c < ncases; c++) {
        cases[c] = isw_iso_default();
        cases[c].k_kn_m = 100.0 + 100.0 * (double)(c % 6);
        cases[c].c_kns_m = 50.0 * (double)(c % 3);
        cases[c].mu0 = c % 4 == 0 ? 0.005 : 0.02;
        cases[c].r_per_m = 0.01 * (double)(c % 5);
        cases[c].h0_m = c % 2 ? 0.8 : 0.2;
        if (c % 7 == 6) {
            cases[c].law = ISW_LAW_VAR;
            cases[c].vd_per_m = 0.001 * (double)(1 + c % 3);
        }
        grid[c] = c % 7 == 6 ? "variable" : "table3";
    }
    double *levels = calloc(nlev, sizeof *levels);
    for (size_t l = 0; l < nlev; l++)
        levels[l] = 1.2 * (double)(l + 1) / (double)nlev;
    /* Records: decaying sums of sines, deterministic. */
    static double acc[NREC][NPTS_MAX];
    const double *accp[NREC];
    size_t npts[NREC];
    double dt[NREC], scale[NREC] = {1.3, 0.9, 1.1};
    const char *names[NREC] = {"sine-a", "sine-b", "sine-c"};
    const char *src[NREC] = {"engine_drv:0", "engine_drv:1", "engine_drv:2"};
    for (int r = 0; r < NREC; r++) {
        npts[r] = npts0 - npts0 / 6 * (size_t)r;
        dt[r] = 0.01;
        for (size_t k = 0; k < npts[r]; k++) {
            double t = (double)k * dt[r];
            acc[r][k] = 0.4 * exp(-0.4 * t) * sin(2.0 * PI * (0.7 + 0.3 * r) * t) +
                        0.2 * sin(2.0 * PI * 2.3 * t + r);
        }
        accp[r] = acc[r];
    }
    isw_sweep_def d;
    memset(&d, 0, sizeof d);
    d.cases = cases;
    d.ncases = ncases;
    d.levels_g = levels;
    d.nlevels = nlev;
    d.acc_g = accp;
    d.npts = npts;
    d.dt_s = dt;
    d.record_scale = scale;
    d.nrecords = NREC;
    d.g_mps2 = ISW_G_MPS2;
    isw_sweep_default_ds(d.ds);
    d.kopts = isw_kopts_default();
    d.cases_per_item = cpi;
    d.keep_peaks = peaks;
    d.batch = batch;
    isw_sweep sw;
    isw_status st = isw_sweep_init(&sw, &d, &err);
    if (st == ISW_OK && bench_s > 0) {
        int nlocal, lrank;
        isw_binding b;
        isw_par_local(&nlocal, &lrank);
        st = isw_bind_setup(threads, nlocal, lrank, 1, &b, &err);
        isw_bench_engine_result br;
        if (st == ISW_OK) st = isw_bench_engine(&sw, bench_s, &br, &err);
        if (st == ISW_OK)
            printf("{\"threads\": %d, \"analyses\": %zu, \"kernel_aps\": %.1f, "
                   "\"engine_aps\": %.1f, \"overhead\": %.4f, \"binding\": \"%s\"}\n",
                   br.threads, br.analyses, br.kernel_aps, br.engine_aps, br.overhead, b.binding);
    } else if (st == ISW_OK) {
        isw_engine_opts o = isw_engine_opts_default();
        o.out_path = out;
        o.force = force;
        o.threads = threads;
        o.progress = progress;
        o.progress_interval_s = 1.0;
        o.sched.max_chunk = chunk;
        if (master_idle) o.sched.master_computes = -1;
        if (fake) {
            o.task = fake_task;
            o.task_user = &sw;
        }
        isw_cube_meta m;
        memset(&m, 0, sizeof m);
        m.job_text = "# engine_drv built-in sweep\n";
        m.job_path = "(built-in)";
        m.job_hash = "0";
        m.case_grid = grid;
        m.record_name = names;
        m.record_source = src;
        isw_engine_result res;
        st = isw_engine_run(&sw, &o, &m, &res, &err);
        if (isw_par_rank() == 0 && st == ISW_OK)
            fprintf(stderr,
                    "engine_drv: %d ranks x %d threads, %zu analyses in %.3f s (%.0f/s, %.0f "
                    "items/s, busy %.1f %%); %zu tasks, %zu items on rank 0, %zu on workers; "
                    "schedule %.3f s: %.0f items/s, %.0f tasks/s\n",
                    res.ranks, res.binding.threads, res.analyses_done, res.wall_s,
                    (double)res.analyses_done / res.wall_s,
                    (double)(res.sched.items_master + res.sched.items_workers) / res.wall_s,
                    100.0 * res.busy, res.sched.tasks, res.sched.items_master,
                    res.sched.items_workers, res.sched.wall_s,
                    (double)(res.sched.items_master + res.sched.items_workers) / res.sched.wall_s,
                    (double)res.sched.tasks / res.sched.wall_s);
        fprintf(stderr, "engine_drv: rank %d binding: %s\n", isw_par_rank(), res.binding.binding);
    }
    if (st != ISW_OK && isw_par_rank() == 0) fprintf(stderr, "engine_drv: %s\n", err.msg);
    free(cases);
    free(grid);
    free(levels);
    isw_par_finalize();
    return st == ISW_OK ? 0 : (st == ISW_ERR_EXISTS ? 3 : 1);
}
