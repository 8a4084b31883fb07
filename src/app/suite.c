/* suite.c - scaled record suites (suite.h): a job's records (the built-in synthetic suite
 * matched to the target, record files, or an HDF5 library filtered by name), or record specs,
 * with their scale factors to the target. */
#include "isosweep/suite.h"

#include <stdio.h>
#include <string.h>

#include "isosweep/progress.h"
#include "isosweep/reclib.h"
#include "isosweep/records.h"
#include "isosweep/sched.h"
#include "isosweep/stochastic.h"
#include "isosweep/synth.h"

void isw_suite_free(isw_suite *s)
{
    if (!s) return;
    isw_records_free(s->recs, s->nrec);
    isw_scale_result_free(s->scale);
    isw_target_free(s->target);
    memset(s, 0, sizeof *s);
}

isw_status isw_suite_scale(isw_record **recs, size_t n, isw_target *tgt, const isw_scale_opts *o,
                           isw_suite *s, isw_err *err)
{
    memset(s, 0, sizeof *s);
    s->recs = recs;
    s->nrec = n;
    s->target = tgt;
    isw_status st = isw_scale_suite((const isw_record *const *)recs, n, tgt, o, &s->scale, err);
    if (st != ISW_OK) {
        isw_suite_free(s);
        return st;
    }
    s->factor = s->scale->factor;
    s->misfit_max_pct = s->scale->misfit_max_pct;
    return ISW_OK;
}

isw_status isw_suite_from_specs(const char *const *specs, size_t nspecs, isw_target *tgt,
                                const isw_scale_opts *o, isw_suite *s, isw_err *err)
{
    isw_record **recs = NULL;
    size_t n = 0;
    memset(s, 0, sizeof *s);
    isw_status st = isw_records_load_all(specs, nspecs, NULL, &recs, &n, err);
    if (st != ISW_OK) {
        isw_target_free(tgt);
        return st;
    }
    return isw_suite_scale(recs, n, tgt, o, s, err);
}

isw_status isw_suite_standard(const char *spec, size_t count, isw_suite *s, isw_err *err)
{
    memset(s, 0, sizeof *s);
    isw_target *tgt = NULL;
    isw_status st = isw_target_gb50011("III", 1, 0.05, 1.0, ISW_GB_TAIL_DEFAULT, &tgt, err);
    if (st != ISW_OK) return st;
    isw_scale_opts sco = isw_scale_opts_default();
    if (spec) return isw_suite_from_specs(&spec, 1, tgt, &sco, s, err);
    isw_synth_opts so = isw_synth_opts_default();
    so.count = count;
    so.tol_mean = so.tol_record = 1.0;
    isw_record **recs = NULL;
    st = isw_synth_suite(tgt, &so, &recs, NULL, err);
    if (st != ISW_OK) {
        isw_target_free(tgt);
        return st;
    }
    return isw_suite_scale(recs, count, tgt, &sco, s, err);
}

isw_status isw_suite_job_files(const isw_job *job, isw_recsrc_note_fn skipped, void *user,
                               char ***paths, size_t *npaths, isw_err *err)
{
    isw_status st = isw_job_record_files(job, paths, npaths, err);
    if (st != ISW_OK || !skipped) return st;
    char *spec = isw_recsrc_job_spec(job);
    isw_recsrc_opts ro = isw_recsrc_job_opts(job);
    ro.skipped = skipped;
    ro.user = user;
    char **again = NULL;
    size_t nagain = 0;
    isw_err ignored = {ISW_OK, ""};
    if (spec) isw_recsrc_files(spec, &ro, &again, &nagain, &ignored);
    isw_recsrc_paths_free(again, nagain);
    isw_free(spec);
    return ISW_OK;
}

static isw_status job_target(const isw_job_target *t, isw_target **tgt, isw_err *err)
{
    if (t->kind == ISW_TARGET_TABLE) return isw_target_load(t->file_abs, tgt, err);
    return isw_target_gb50011(isw_job_site_name(t->site_class), t->design_group, t->damping, 1.0,
                              t->beyond_6s, tgt, err);
}

static isw_status job_records(const isw_job *job, char *const *paths, size_t npaths,
                              const isw_target *tgt, isw_record ***out, size_t *nout, isw_err *err)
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
        /* paths are the resolver's (isw_suite_job_files); each is read by the one reader */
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

/* The job's [scaling] as scaling options. */
static isw_scale_opts job_scale_opts(const isw_job *job)
{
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
    return o;
}

/* The suite's records the factor limits keep, in order, each dropped one said on stderr by
 * rank 0 and freed; the suite's factors follow them (scale's per-record arrays keep the
 * original order). */
static void keep_within_limits(const isw_job *job, isw_suite *s)
{
    isw_scale_result *sr = s->scale;
    size_t k = 0;
    for (size_t i = 0; i < s->nrec; i++) {
        if (!sr->keep[i]) {
            if (isw_par_rank() == 0)
                fprintf(stderr, "isosweep: %s: [scaling] %s\n", job->path, sr->why[i]);
            isw_record_free(s->recs[i]);
            continue;
        }
        sr->factor[k] = sr->factor[i];
        s->recs[k++] = s->recs[i];
    }
    s->nrec = k;
}

isw_status isw_suite_from_job(const isw_job *job, char *const *paths, size_t npaths, isw_suite *s,
                              isw_err *err)
{
    memset(s, 0, sizeof *s);
    isw_target *tgt = NULL;
    isw_record **recs = NULL;
    size_t n = 0;
    isw_status st = job_target(&job->target, &tgt, err);
    if (st == ISW_OK) st = job_records(job, paths, npaths, tgt, &recs, &n, err);
    if (st != ISW_OK) {
        isw_target_free(tgt);
        return st;
    }
    isw_scale_opts o = job_scale_opts(job);
    st = isw_suite_scale(recs, n, tgt, &o, s, err);
    if (st == ISW_OK) keep_within_limits(job, s);
    return st;
}

void isw_suite_job_meta(const isw_job *job, isw_cube_meta *m)
{
    isw_scale_method sm = job->scaling.method;
    m->spectrum_peak = isw_peak_mode_name(job->scaling.peak);
    /* pga makes each record's PGA the level; logls and sat1 scale to the target at its PGA */
    m->level_measure = sm == ISW_SCALE_SA ? "sa" : sm == ISW_SCALE_PGA ? "pga" : "target_pga";
    m->level_period_s = sm == ISW_SCALE_SA ? job->scaling.t1_s : 0.0;
    m->level_damping = sm == ISW_SCALE_SA ? job->target.damping : 0.0;
}

isw_status isw_suite_job_generator(const isw_job *job, char **out, isw_err *err)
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
