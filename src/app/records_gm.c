/* records_gm.c - the ground-motion pipelines of records.h: spec lists, the design target,
 * spectra, scale factors (through suite.h) and the built-in synthetic suites as libraries. */
#include <ctype.h>
#include <math.h>
#include <string.h>
#include <sys/stat.h>

#include "isosweep/reclib.h"
#include "isosweep/records.h"
#include "isosweep/stochastic.h"

/* ---- spec lists ------------------------------------------------------------------------- */

/* s starts with KEY=, KEY a word (the next key of a synth: string). */
static int is_key_value(const char *s)
{
    size_t n = 0;
    while (isalnum((unsigned char)s[n]) || s[n] == '_')
        n++;
    return n > 0 && s[n] == '=';
}

static isw_status push_spec(const char *s, size_t len, char ***out, size_t *n, isw_err *err)
{
    char **grown = isw_realloc(*out, (*n + 1) * sizeof *grown);
    char *copy = grown ? isw_alloc(len + 1) : NULL;
    if (grown) *out = grown;
    if (!copy) return isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
    memcpy(copy, s, len);
    copy[len] = '\0';
    (*out)[(*n)++] = copy;
    return ISW_OK;
}

/* One string: the whole of it, or its comma-separated pieces. */
static isw_status split_one(const char *spec, char ***out, size_t *n, isw_err *err)
{
    struct stat sb;
    if (stat(spec, &sb) == 0 || !strchr(spec, ','))
        return push_spec(spec, strlen(spec), out, n, err);
    isw_status st = ISW_OK;
    /* A synth: source string has commas of its own (synth:seed=1,count=20:3): a piece that
     * continues it (KEY=VALUE...) stays with it. */
    for (const char *tok = spec; tok && st == ISW_OK;) {
        const char *end = strchr(tok, ',');
        while (end && strncmp(tok, "synth:", 6) == 0 && is_key_value(end + 1))
            end = strchr(end + 1, ',');
        st = push_spec(tok, end ? (size_t)(end - tok) : strlen(tok), out, n, err);
        tok = end ? end + 1 : NULL;
    }
    return st;
}

isw_status isw_records_specs_split(const char *const *specs, size_t nspecs, char ***out, size_t *n,
                                   isw_err *err)
{
    isw_status st = ISW_OK;
    *out = NULL;
    *n = 0;
    for (size_t i = 0; i < nspecs && st == ISW_OK; i++)
        st = split_one(specs[i], out, n, err);
    if (st != ISW_OK) {
        isw_records_specs_free(*out, *n);
        *out = NULL;
        *n = 0;
    }
    return st;
}

void isw_records_specs_free(char **specs, size_t n)
{
    for (size_t i = 0; specs && i < n; i++)
        isw_free(specs[i]);
    isw_free(specs);
}

/* ---- the design target ------------------------------------------------------------------ */

isw_records_target isw_records_target_default(void)
{
    isw_records_target t = {NULL, "III", 1, 0.05, 1.0, ISW_GB_TAIL_DEFAULT};
    return t;
}

isw_status isw_records_target_make(const isw_records_target *t, isw_target **out, isw_err *err)
{
    if (t->file) return isw_target_load(t->file, out, err);
    if (t->group < 1 || t->group > 3)
        return isw_err_set(err, ISW_ERR_USAGE, "--group %ld: design group must be 1, 2 or 3",
                           t->group);
    isw_status st =
        isw_target_gb50011(t->site, (int)t->group, t->zeta, t->pga_g, t->tail, out, err);
    return st == ISW_ERR_RANGE ? ISW_ERR_USAGE : st; /* a bad option, not bad data */
}

/* ---- spectra ---------------------------------------------------------------------------- */

/* The records of specs with comma lists cut (default text options). */
static isw_status load_lists(const char *const *specs, size_t nspecs, isw_record ***recs, size_t *n,
                             isw_err *err)
{
    char **list = NULL;
    size_t nlist = 0;
    isw_status st = isw_records_specs_split(specs, nspecs, &list, &nlist, err);
    if (st == ISW_OK)
        st = isw_records_load_all((const char *const *)list, nlist, NULL, recs, n, err);
    isw_records_specs_free(list, nlist);
    return st;
}

isw_status isw_records_spectra_compute(const char *const *specs, size_t nspecs,
                                       const double *periods, size_t nper, const isw_psa_opts *o,
                                       isw_records_spectra *out, isw_err *err)
{
    memset(out, 0, sizeof *out);
    isw_status st = load_lists(specs, nspecs, &out->recs, &out->nrec, err);
    if (st == ISW_OK && !(out->psa_g = isw_alloc(out->nrec * nper * sizeof *out->psa_g)))
        st = isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
    for (size_t i = 0; i < out->nrec && st == ISW_OK; i++)
        st = isw_psa_record(out->recs[i], periods, nper, o, out->psa_g + i * nper, err);
    if (st != ISW_OK) isw_records_spectra_free(out);
    return st;
}

void isw_records_spectra_free(isw_records_spectra *s)
{
    if (!s) return;
    isw_records_free(s->recs, s->nrec);
    isw_free(s->psa_g);
    memset(s, 0, sizeof *s);
}

/* ---- scale factors ---------------------------------------------------------------------- */

/* The scaled suite's spectra on the plot grid: the target, each scaled record, their mean. */
static isw_status scale_plot(isw_records_scaled *s, const char *plot_spec, const isw_psa_opts *po,
                             isw_err *err)
{
    const isw_suite *su = &s->suite;
    size_t np = 0, nr = su->nrec;
    double *psa = NULL;
    isw_status st = isw_periods_parse(plot_spec, &s->plot_period_s, &np, err);
    if (st == ISW_ERR_PARSE || st == ISW_ERR_RANGE) return ISW_ERR_USAGE;
    if (st != ISW_OK) return st;
    s->nplot = np;
    s->plot_target_g = isw_alloc(np * sizeof *s->plot_target_g);
    s->plot_mean_g = isw_alloc(np * sizeof *s->plot_mean_g);
    s->plot_scaled_g = isw_alloc(nr * np * sizeof *s->plot_scaled_g);
    psa = isw_alloc(nr * np * sizeof *psa);
    if (!s->plot_target_g || !s->plot_mean_g || !s->plot_scaled_g || !psa)
        st = isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
    for (size_t i = 0; st == ISW_OK && i < nr; i++)
        st = isw_psa_record(su->recs[i], s->plot_period_s, np, po, psa + i * np, err);
    for (size_t j = 0; st == ISW_OK && j < np; j++) {
        double m = 0;
        for (size_t i = 0; i < nr; i++) {
            s->plot_scaled_g[i * np + j] = su->factor[i] * psa[i * np + j];
            m += s->plot_scaled_g[i * np + j];
        }
        s->plot_mean_g[j] = m / (double)nr;
        s->plot_target_g[j] = isw_target_sa_g(su->target, s->plot_period_s[j]);
    }
    isw_free(psa);
    return st;
}

isw_status isw_records_scale(const char *const *specs, size_t nspecs, const isw_records_target *t,
                             const isw_scale_opts *o, const char *plot_spec,
                             isw_records_scaled *out, isw_err *err)
{
    memset(out, 0, sizeof *out);
    isw_target *tgt = NULL;
    char **list = NULL;
    size_t nlist = 0;
    isw_status st = isw_records_target_make(t, &tgt, err);
    if (st == ISW_OK) st = isw_records_specs_split(specs, nspecs, &list, &nlist, err);
    if (st == ISW_OK) {
        st = isw_suite_from_specs((const char *const *)list, nlist, tgt, o, &out->suite, err);
        tgt = NULL; /* the suite's, whatever the outcome */
    }
    isw_records_specs_free(list, nlist);
    isw_target_free(tgt);
    if (st == ISW_OK && plot_spec) st = scale_plot(out, plot_spec, &o->psa, err);
    if (st != ISW_OK) {
        isw_records_scaled_free(out);
        return st;
    }
    const isw_scale_result *r = out->suite.scale;
    double fsum = 0, pmin = INFINITY, pmax = 0;
    for (size_t i = 0; i < r->nrec; i++) {
        fsum += r->factor[i];
        pmin = r->scaled_pga_g[i] < pmin ? r->scaled_pga_g[i] : pmin;
        pmax = r->scaled_pga_g[i] > pmax ? r->scaled_pga_g[i] : pmax;
    }
    out->mean_factor = fsum / (double)r->nrec;
    out->pga_min_g = pmin;
    out->pga_max_g = pmax;
    return ISW_OK;
}

void isw_records_scaled_free(isw_records_scaled *s)
{
    if (!s) return;
    isw_suite_free(&s->suite);
    isw_free(s->plot_period_s);
    isw_free(s->plot_target_g);
    isw_free(s->plot_mean_g);
    isw_free(s->plot_scaled_g);
    memset(s, 0, sizeof *s);
}

/* ---- the synthetic suites --------------------------------------------------------------- */

static isw_status refuse_existing(const char *out, int force, isw_err *err)
{
    struct stat sb;
    if (!force && stat(out, &sb) == 0)
        return isw_err_set(err, ISW_ERR_EXISTS, "%s: exists (use --force to overwrite)", out);
    return ISW_OK;
}

static isw_status write_lib(const char *out, isw_record **recs, size_t n,
                            const isw_reclib_attr *attrs, size_t nattrs, int force, isw_err *err)
{
    return isw_reclib_write(out, (const isw_record *const *)recs, n, attrs, nattrs,
                            force ? ISW_RECLIB_OVERWRITE : 0u, err);
}

/* The boore03 suite as a library: the model, its parameters and each record's scenario as
 * root attributes. */
static isw_status boore_write(const isw_records_synth_opts *ro, const isw_stoch_opts *o,
                              isw_record **recs, const char *desc, isw_err *err)
{
    const isw_reclib_attr attrs[] = {
        {.name = "generator", .kind = ISW_RECLIB_ATTR_STRING, .s = "isosweep records synth"},
        {.name = "model", .kind = ISW_RECLIB_ATTR_STRING, .s = ISW_STOCH_MODEL},
        {.name = "model_description", .kind = ISW_RECLIB_ATTR_STRING, .s = desc},
        {.name = "seed", .kind = ISW_RECLIB_ATTR_INT, .i = (long long)o->seed},
        {.name = "dt_s", .kind = ISW_RECLIB_ATTR_DOUBLE, .d = o->dt_s},
        {.name = "m_lo", .kind = ISW_RECLIB_ATTR_DOUBLE, .d = o->m_lo},
        {.name = "m_hi", .kind = ISW_RECLIB_ATTR_DOUBLE, .d = o->m_hi},
        {.name = "rjb_lo_km", .kind = ISW_RECLIB_ATTR_DOUBLE, .d = o->r_lo_km},
        {.name = "rjb_hi_km", .kind = ISW_RECLIB_ATTR_DOUBLE, .d = o->r_hi_km},
        {.name = "stress_bar", .kind = ISW_RECLIB_ATTR_DOUBLE, .d = o->stress_bar},
        {.name = "kappa_s", .kind = ISW_RECLIB_ATTR_DOUBLE, .d = o->kappa_s},
        {.name = "q0", .kind = ISW_RECLIB_ATTR_DOUBLE, .d = o->q0},
        {.name = "q_eta", .kind = ISW_RECLIB_ATTR_DOUBLE, .d = o->q_eta},
        {.name = "site_vs30_mps", .kind = ISW_RECLIB_ATTR_DOUBLE, .d = o->vs30_mps},
        {.name = "lowcut_hz", .kind = ISW_RECLIB_ATTR_DOUBLE, .d = o->lowcut_hz},
        {.name = "lowcut_order", .kind = ISW_RECLIB_ATTR_INT, .i = o->lowcut_order},
    };
    return write_lib(ro->out, recs, o->count, attrs, sizeof attrs / sizeof attrs[0], ro->force,
                     err);
}

static isw_status synth_boore(const isw_records_synth_opts *ro, isw_records_synth_result *res,
                              isw_err *err)
{
    isw_stoch_opts o = isw_stoch_opts_default();
    o.count = ro->synth.count;
    o.seed = ro->synth.seed;
    o.dt_s = ro->synth.dt_s;
    isw_record **recs = NULL;
    isw_stoch_event *ev = NULL;
    char *desc = NULL;
    isw_status st = refuse_existing(ro->out, ro->force, err);
    if (st == ISW_OK) st = isw_stoch_suite(&o, &recs, &ev, err);
    if (st == ISW_OK) st = isw_stoch_describe(&o, ev, o.count, &desc, err);
    if (st == ISW_OK) st = boore_write(ro, &o, recs, desc, err);
    if (st == ISW_OK) {
        res->pga_min_g = res->m_min = res->rjb_min_km = INFINITY;
        res->npts_min = (size_t)-1;
        for (size_t i = 0; i < o.count; i++) {
            res->pga_min_g = fmin(res->pga_min_g, ev[i].pga_g);
            res->pga_max_g = fmax(res->pga_max_g, ev[i].pga_g);
            res->m_min = fmin(res->m_min, ev[i].m);
            res->m_max = fmax(res->m_max, ev[i].m);
            res->rjb_min_km = fmin(res->rjb_min_km, ev[i].rjb_km);
            res->rjb_max_km = fmax(res->rjb_max_km, ev[i].rjb_km);
            res->npts_min = recs[i]->npts < res->npts_min ? recs[i]->npts : res->npts_min;
            res->npts_max = recs[i]->npts > res->npts_max ? recs[i]->npts : res->npts_max;
        }
    }
    isw_synth_free_suite(recs, o.count);
    isw_free(ev);
    isw_free(desc);
    return st;
}

/* The matched suite as an HDF5 record library, with its generation parameters as root
 * attributes. */
static isw_status matched_write(const isw_records_synth_opts *ro, const isw_synth_opts *so,
                                isw_record **recs, const isw_target *tgt, isw_err *err)
{
    const char *tail = tgt->kind == ISW_TARGET_GB50011 ? isw_gb_tail_name(tgt->gb.tail) : "file";
    const isw_reclib_attr attrs[] = {
        {.name = "generator", .kind = ISW_RECLIB_ATTR_STRING, .s = "isosweep records synth"},
        {.name = "seed", .kind = ISW_RECLIB_ATTR_INT, .i = (long long)so->seed},
        {.name = "dt_s", .kind = ISW_RECLIB_ATTR_DOUBLE, .d = so->dt_s},
        {.name = "npts", .kind = ISW_RECLIB_ATTR_INT, .i = (long long)so->npts},
        {.name = "zeta", .kind = ISW_RECLIB_ATTR_DOUBLE, .d = so->zeta},
        {.name = "peak", .kind = ISW_RECLIB_ATTR_STRING, .s = isw_peak_mode_name(so->peak)},
        {.name = "passes", .kind = ISW_RECLIB_ATTR_INT, .i = (long long)so->passes},
        {.name = "band_lo_s", .kind = ISW_RECLIB_ATTR_DOUBLE, .d = so->band_lo_s},
        {.name = "band_hi_s", .kind = ISW_RECLIB_ATTR_DOUBLE, .d = so->band_hi_s},
        {.name = "target", .kind = ISW_RECLIB_ATTR_STRING, .s = tgt->name},
        {.name = "target_tail", .kind = ISW_RECLIB_ATTR_STRING, .s = tail},
        {.name = "lowcut_hz", .kind = ISW_RECLIB_ATTR_DOUBLE, .d = so->lowcut_hz},
        {.name = "check_periods", .kind = ISW_RECLIB_ATTR_INT, .i = (long long)so->check_n},
    };
    return write_lib(ro->out, recs, so->count, attrs, sizeof attrs / sizeof attrs[0], ro->force,
                     err);
}

static isw_status synth_matched(const isw_records_synth_opts *ro, isw_records_synth_result *res,
                                isw_err *err)
{
    isw_synth_opts so = ro->synth;
    if (so.count == 1) so.tol_mean = so.tol_record; /* a one-record suite's mean is the record */
    so.zeta = ro->target.zeta;
    isw_target *tgt = NULL;
    isw_record **recs = NULL;
    isw_status st = refuse_existing(ro->out, ro->force, err);
    if (st == ISW_OK) st = isw_records_target_make(&ro->target, &tgt, err);
    if (st == ISW_OK) st = isw_synth_suite(tgt, &so, &recs, &res->report, err);
    if (st == ISW_OK) st = matched_write(ro, &so, recs, tgt, err);
    if (st == ISW_OK) {
        double pmin = INFINITY, pmax = 0;
        for (size_t i = 0; i < so.count; i++) {
            pmin = res->report->pga_g[i] < pmin ? res->report->pga_g[i] : pmin;
            pmax = res->report->pga_g[i] > pmax ? res->report->pga_g[i] : pmax;
        }
        res->pga_min_g = pmin;
        res->pga_max_g = pmax;
    }
    isw_synth_free_suite(recs, so.count);
    isw_target_free(tgt);
    return st;
}

isw_status isw_records_synth(const isw_records_synth_opts *o, isw_records_synth_result *res,
                             isw_err *err)
{
    memset(res, 0, sizeof *res);
    res->count = o->synth.count;
    isw_status st =
        o->model == ISW_SYNTH_MATCHED ? synth_matched(o, res, err) : synth_boore(o, res, err);
    if (st != ISW_OK) isw_records_synth_result_free(res);
    return st;
}

void isw_records_synth_result_free(isw_records_synth_result *r)
{
    if (!r) return;
    isw_synth_report_free(r->report);
    memset(r, 0, sizeof *r);
}
