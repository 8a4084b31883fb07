/* cmd_run_records.c - the records of a run: the built-in synthetic suite matched to the
 * target, record files, or an HDF5 library (filtered by name), and their scale factors at
 * PGA 1 g (MODEL.md "Intensity levels and records"). */
#include <stdio.h>
#include <string.h>

#include "isosweep/progress.h"
#include "isosweep/reclib.h"
#include "isosweep/recsrc.h"
#include "isosweep/sched.h"
#include "isosweep/spectrum.h"
#include "isosweep/stochastic.h"
#include "isosweep/synth.h"
#include "run_impl.h"

static isw_status make_target(const isw_job_target *t, isw_target **tgt, isw_err *err)
{
    if (t->kind == ISW_TARGET_TABLE) return isw_target_load(t->file_abs, tgt, err);
    return isw_target_gb50011(isw_job_site_name(t->site_class), t->design_group, t->damping, 1.0,
                              t->beyond_6s, tgt, err);
}

static isw_status load(const isw_job *job, char **paths, size_t npaths, isw_record ***out,
                       size_t *nout, const isw_target *tgt, isw_err *err)
{
    const isw_job_records *jr = &job->records;
    isw_record **recs = NULL;
    size_t n = 0;
    isw_status st = ISW_OK;
    if (jr->source == ISW_RECSRC_SYNTH) {
        /* Each record's source becomes the synth: string that regenerates it (recsrc.h). */
        isw_recsrc_synth sy = isw_recsrc_job_synth(job);
        st = isw_recsrc_synth_suite(&sy, tgt, &recs, err);
        n = st == ISW_OK ? jr->count : 0;
    } else if (jr->source == ISW_RECSRC_FILES) {
        /* paths are the resolver's (isw_job_record_files); each is read by the one reader */
        recs = isw_calloc(npaths, sizeof *recs);
        if (!recs) st = isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
        for (size_t i = 0; i < npaths && st == ISW_OK; i++) {
            st = isw_record_load(paths[i], &jr->opts, &recs[i], err);
            n += st == ISW_OK;
            isw_progress_report("reading records", (double)i + 1, (double)npaths);
        }
    } else {
        char *spec = isw_recsrc_job_spec(job);
        isw_recsrc_opts o = isw_recsrc_job_opts(job);
        st = spec ? isw_recsrc_load(spec, &o, &recs, &n, err)
                  : isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
        isw_free(spec);
    }
    if (st != ISW_OK) {
        isw_records_free(recs, n);
        return st;
    }
    *out = recs;
    *nout = n;
    return ISW_OK;
}

/* The records the factor limits keep, in order, each dropped one said on stderr by rank 0;
 * sr's factors follow them. */
static void keep_within_limits(const isw_job *job, isw_scale_result *sr, isw_record **recs,
                               size_t *n)
{
    size_t k = 0;
    for (size_t i = 0; i < *n; i++) {
        if (!sr->keep[i]) {
            if (isw_par_rank() == 0)
                fprintf(stderr, "isosweep: %s: [scaling] %s\n", job->path, sr->why[i]);
            isw_record_free(recs[i]);
            continue;
        }
        sr->factor[k] = sr->factor[i];
        recs[k++] = recs[i];
    }
    *n = k;
}

isw_status isw_run_load_records(const isw_job *job, char **paths, size_t npaths,
                                isw_record ***recs_out, size_t *n_out, double **factor_out,
                                double *misfit_pct, isw_err *err)
{
    *recs_out = NULL;
    *n_out = 0;
    *factor_out = NULL;
    isw_target *tgt = NULL;
    isw_record **recs = NULL;
    size_t n = 0;
    isw_scale_result *sr = NULL;
    isw_status st = make_target(&job->target, &tgt, err);
    if (st == ISW_OK) st = load(job, paths, npaths, &recs, &n, tgt, err);
    if (st == ISW_OK) {
        isw_scale_opts o = isw_scale_opts_default();
        o.method = job->scaling.method;
        /* pga and sat1 have no band of their own (the job leaves it at 0): the suite's spectra,
         * reported beside the factors, keep the default band */
        if (job->scaling.periods > 0) {
            o.band_lo_s = job->scaling.band_lo_s;
            o.band_hi_s = job->scaling.band_hi_s;
            o.nper = job->scaling.periods;
            o.log_grid = job->scaling.grid == ISW_PGRID_LOG;
        }
        if (job->scaling.t1_s > 0) o.t1_s = job->scaling.t1_s;
        o.psa.zeta = job->target.damping;
        o.psa.peak = job->scaling.peak;
        o.min_factor = job->scaling.min_factor;
        o.max_factor = job->scaling.max_factor;
        o.drop_outside = job->scaling.drop_outside;
        o.level_lo_g = job->levels_g[0];
        o.level_hi_g = job->levels_g[job->nlevels - 1];
        st = isw_scale_suite((const isw_record *const *)recs, n, tgt, &o, &sr, err);
        if (st == ISW_OK) keep_within_limits(job, sr, recs, &n);
    }
    if (st == ISW_OK) {
        double *f = isw_alloc(n * sizeof *f);
        if (!f) {
            st = isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
        } else {
            memcpy(f, sr->factor, n * sizeof *f);
            *factor_out = f;
            *misfit_pct = sr->misfit_max_pct;
            *recs_out = recs;
            *n_out = n;
            recs = NULL;
        }
    }
    isw_scale_result_free(sr);
    isw_records_free(recs, n);
    isw_target_free(tgt);
    return st;
}

void isw_run_scaling_meta(const isw_job *job, isw_cube_meta *m)
{
    isw_scale_method sm = job->scaling.method;
    m->spectrum_peak = isw_peak_mode_name(job->scaling.peak);
    /* pga makes each record's PGA the level; logls and sat1 scale to the target at its PGA */
    m->level_measure = sm == ISW_SCALE_SA ? "sa" : sm == ISW_SCALE_PGA ? "pga" : "target_pga";
    m->level_period_s = sm == ISW_SCALE_SA ? job->scaling.t1_s : 0.0;
    m->level_damping = sm == ISW_SCALE_SA ? job->target.damping : 0.0;
}

isw_status isw_run_records_generator(const isw_job *job, char **out, isw_err *err)
{
    const isw_job_records *jr = &job->records;
    *out = NULL;
    if (jr->source != ISW_RECSRC_SYNTH) return ISW_OK;
    if (jr->model == ISW_SYNTH_MATCHED) {
        char buf[256];
        snprintf(buf, sizeof buf,
                 "matched: spectrum-compatible artificial accelerograms, seed %llu, "
                 "matched to the job's target\n",
                 (unsigned long long)jr->seed);
        *out = isw_strdup(buf);
        return *out ? ISW_OK : isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
    }
    isw_stoch_opts so = isw_stoch_opts_default();
    so.count = jr->count;
    so.seed = jr->seed;
    isw_record **recs = NULL;
    isw_stoch_event *ev = NULL;
    isw_status st = isw_stoch_suite(&so, &recs, &ev, err);
    if (st == ISW_OK) st = isw_stoch_describe(&so, ev, so.count, out, err);
    isw_records_free(recs, recs ? so.count : 0);
    isw_free(ev);
    return st;
}

char *isw_run_records_describe(const isw_job *job, int warn)
{
    char *text = NULL;
    isw_err err = {0};
    if (isw_run_records_generator(job, &text, &err) != ISW_OK && warn)
        fprintf(stderr, "isosweep: run: warning: the cube gets no /records generator: %s\n",
                err.msg);
    return text;
}

isw_status isw_run_make_sweep(const isw_job *job, isw_record *const *recs, size_t nrec,
                              const double *factor, isw_run_sweep *rs, isw_err *err)
{
    memset(rs, 0, sizeof *rs);
    rs->acc = isw_calloc(nrec, sizeof *rs->acc);
    rs->npts = isw_calloc(nrec, sizeof *rs->npts);
    rs->dt = isw_calloc(nrec, sizeof *rs->dt);
    if (!rs->acc || !rs->npts || !rs->dt) return isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
    for (size_t r = 0; r < nrec; r++) {
        rs->acc[r] = recs[r]->acc_g;
        rs->npts[r] = recs[r]->npts;
        rs->dt[r] = recs[r]->dt_s;
    }
    isw_sweep_def d;
    memset(&d, 0, sizeof d);
    d.cases = job->cases;
    d.ncases = job->ncases;
    d.levels_g = job->levels_g;
    d.nlevels = job->nlevels;
    d.acc_g = rs->acc;
    d.npts = rs->npts;
    d.dt_s = rs->dt;
    d.record_scale = factor;
    d.nrecords = nrec;
    d.g_mps2 = job->g_mps2;
    memcpy(d.ds, job->ds, sizeof d.ds);
    d.kopts = job->kopts;
    d.cases_per_item = job->cases_per_item;
    d.keep_peaks = job->keep_peaks;
    return isw_sweep_init(&rs->sw, &d, err);
}

void isw_run_sweep_free(isw_run_sweep *rs)
{
    isw_free(rs->acc);
    isw_free(rs->npts);
    isw_free(rs->dt);
    memset(rs, 0, sizeof *rs);
}
