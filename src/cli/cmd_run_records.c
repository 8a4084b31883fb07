/* cmd_run_records.c - the records of a run: the built-in synthetic suite matched to the
 * target, record files, or an HDF5 library (filtered by name), and their scale factors at
 * PGA 1 g (MODEL.md "Intensity levels and records"). */
#if defined(__has_include) && !__has_include("isosweep/synth.h")
/* TODO(h4-engine): drop this fallback once spectrum.h and synth.h are on main (#4). */
#include "run_impl.h"
isw_status isw_run_load_records(const isw_run_inputs *in, isw_record ***recs, size_t *n,
                                double **factor, double *misfit_pct, isw_err *err)
{
    (void)in;
    (void)misfit_pct;
    *recs = NULL;
    *n = 0;
    *factor = NULL;
    return isw_err_set(err, ISW_ERR_USAGE, "built without spectrum.h/synth.h: cannot scale");
}
#else
#include <fnmatch.h>
#include <stdio.h>
#include <string.h>

#include "isosweep/reclib.h"
#include "isosweep/spectrum.h"
#include "isosweep/synth.h"
#include "run_impl.h"

static int wanted(const isw_run_inputs *in, const char *name)
{
    int inc = in->ninclude == 0;
    for (size_t i = 0; i < in->ninclude && !inc; i++)
        inc = fnmatch(in->include[i], name, 0) == 0;
    for (size_t i = 0; i < in->nexclude && inc; i++)
        inc = fnmatch(in->exclude[i], name, 0) != 0;
    return inc;
}

static isw_status make_target(const isw_run_inputs *in, isw_target **tgt, isw_err *err)
{
    if (in->target_file)
        return isw_target_load(in->target_file, tgt, err);
    int tail = isw_gb_tail_parse(in->beyond_6s);
    if (tail < 0)
        return isw_err_set(err, ISW_ERR_RANGE, "[target] beyond_6s '%s' is not supported",
                           in->beyond_6s);
    return isw_target_gb50011(in->site, in->design_group, in->damping, 1.0, (isw_gb_tail)tail,
                              tgt, err);
}

isw_status isw_run_load_records(const isw_run_inputs *in, isw_record ***recs_out, size_t *n_out,
                                double **factor_out, double *misfit_pct, isw_err *err)
{
    *recs_out = NULL;
    *n_out = 0;
    *factor_out = NULL;
    isw_target *tgt = NULL;
    isw_record **recs = NULL;
    size_t n = 0;
    isw_scale_result *sr = NULL;
    isw_status st = make_target(in, &tgt, err);
    if (st != ISW_OK)
        return st;
    if (in->source == 0) {
        isw_synth_opts so = isw_synth_opts_default();
        so.count = in->count;
        so.seed = in->seed;
        so.zeta = in->damping;
        st = isw_synth_suite(tgt, &so, &recs, NULL, err);
        n = st == ISW_OK ? in->count : 0;
        for (size_t r = 0; r < n && st == ISW_OK; r++) {
            char src[96];
            snprintf(src, sizeof src, "synth:seed=%llu:%zu", (unsigned long long)in->seed, r);
            char *s = isw_strdup(src);
            if (!s) {
                st = isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
                break;
            }
            isw_free(recs[r]->source);
            recs[r]->source = s;
        }
    } else if (in->source == 1) {
        recs = isw_calloc(in->npaths, sizeof *recs);
        if (!recs)
            st = isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
        for (size_t i = 0; i < in->npaths && st == ISW_OK; i++) {
            st = isw_record_load(in->paths[i], &in->ropts, &recs[i], err);
            n += st == ISW_OK;
        }
    } else {
        isw_record **all = NULL;
        size_t nall = 0;
        st = isw_records_load(in->library, &in->ropts, &all, &nall, err);
        if (st == ISW_OK) {
            recs = isw_calloc(nall, sizeof *recs);
            if (!recs)
                st = isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
            for (size_t i = 0; i < nall && recs; i++)
                if (wanted(in, all[i]->name)) {
                    recs[n++] = all[i];
                    all[i] = NULL;
                }
            if (st == ISW_OK && n == 0)
                st = isw_err_set(err, ISW_ERR_PARSE, "%s: no record matches the job's filters",
                                 in->library);
        }
        isw_records_free(all, nall);
    }
    if (st == ISW_OK) {
        isw_scale_opts o = isw_scale_opts_default();
        int m = isw_scale_method_parse(in->method);
        if (m < 0)
            st = isw_err_set(err, ISW_ERR_RANGE, "[scaling] method '%s' is not supported",
                             in->method);
        o.method = (isw_scale_method)(m < 0 ? 0 : m);
        o.band_lo_s = in->band_lo_s;
        o.band_hi_s = in->band_hi_s;
        o.nper = in->periods;
        o.log_grid = in->log_grid;
        if (in->t1_s > 0)
            o.t1_s = in->t1_s;
        o.psa.zeta = in->damping;
        if (st == ISW_OK)
            st = isw_scale_suite((const isw_record *const *)recs, n, tgt, &o, &sr, err);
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
    if (recs) {
        if (in->source == 0)
            isw_synth_free_suite(recs, n);
        else
            isw_records_free(recs, n);
    }
    isw_target_free(tgt);
    return st;
}
#endif
