/* job.c - job files (docs/job-format.md): the sections read by the INI reader (ini_impl.h) and
 * interpreted in full into an isw_job: the expanded case list (union of the grids, duplicates
 * dropped), the records, target, scaling, levels, damage states, integration and output, with
 * the defaults of the model and the paper's Table 2; the hash is job_hash.c's. */
#include "isosweep/job.h"

#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "ini_impl.h"
#include "isosweep/recsrc.h"
#include "isosweep/sweep.h"
#include "isosweep/units.h"
#include "job_impl.h"

/* ---------------------------------------------------------------------------------------------
 * Sections and keys */

static const char *const sec_names[ISW_JOB_NSECS] = {"job",           "grid",        "records",
                                                     "target",        "scaling",     "levels",
                                                     "damage_states", "integration", "output"};

/* The keys each section accepts; anything else is an error. NULL-terminated. */
static const char *const sec_keys[ISW_JOB_NSECS][ISW_INI_MAX_KEYS] = {
    [ISW_JOB_SEC_JOB] = {"name", "mass", "g", "case_stride", "case_offset", NULL},
    [ISW_JOB_SEC_GRID] = {"law", "C", "K", "h1h0", "h1", "h0", "mu0", "r", "vd", NULL},
    [ISW_JOB_SEC_RECORDS] = {"source", "count", "seed", "path", "include", "exclude", "format",
                             "dt", "unit", "max_pga", "model", "lowcut", "check_periods", NULL},
    [ISW_JOB_SEC_TARGET] = {"spectrum", "site_class", "design_group", "damping", "beyond_6s",
                            "file", NULL},
    [ISW_JOB_SEC_SCALING] = {"method", "band", "periods", "grid", "t1", "peak", "min_factor",
                             "max_factor", "outside", NULL},
    [ISW_JOB_SEC_LEVELS] = {"pga", "max_level", "sa", NULL},
#define ISW_X_(id, key, ...) key,
    [ISW_JOB_SEC_DS] = {ISW_MEASURE_LIST(ISW_X_) NULL},
#undef ISW_X_
    [ISW_JOB_SEC_INTEGRATION] = {"method", "substeps", "tail", NULL},
    [ISW_JOB_SEC_OUTPUT] = {"peaks", "checkpoint_interval", "cases_per_item", NULL},
};

static const isw_ini_schema job_schema = {ISW_JOB_NSECS, sec_names, sec_keys, ISW_JOB_SEC_GRID};

/* ---------------------------------------------------------------------------------------------
 * The job */

static char *path_join(const char *dir, const char *rel)
{
    if (rel[0] == '/' || strcmp(dir, ".") == 0) return isw_strdup(rel);
    size_t nd = strlen(dir), n = nd + strlen(rel) + 2;
    char *s = isw_alloc(n);
    if (s) snprintf(s, n, "%s%s%s", dir, nd && dir[nd - 1] == '/' ? "" : "/", rel);
    return s;
}

static char *dir_of(const char *path)
{
    const char *slash = strrchr(path, '/');
    if (!slash) return isw_strdup(".");
    if (slash == path) return isw_strdup("/");
    return isw_ini_dup(path, (size_t)(slash - path));
}

static char *stem_of(const char *path)
{
    const char *b = strrchr(path, '/');
    b = b ? b + 1 : path;
    size_t n = strlen(b);
    if (n > 4 && strcmp(b + n - 4, ".job") == 0) n -= 4;
    return isw_ini_dup(b, n ? n : 0);
}

static void free_strv(char **v, size_t n)
{
    if (!v) return;
    for (size_t i = 0; i < n; i++)
        isw_free(v[i]);
    isw_free(v);
}

void isw_job_free(isw_job *job)
{
    if (!job) return;
    isw_free(job->text);
    isw_free(job->path);
    isw_free(job->dir);
    isw_free(job->name);
    isw_free(job->cases);
    isw_free(job->case_grid);
    free_strv(job->grids, job->ngrids);
    isw_free(job->records.path);
    isw_free(job->records.path_abs);
    free_strv(job->records.include, job->records.ninclude);
    free_strv(job->records.exclude, job->records.nexclude);
    isw_free(job->target.file);
    isw_free(job->target.file_abs);
    isw_free(job->levels_g);
    isw_free(job);
}

static int do_job(isw_ini *p, isw_job *job)
{
    isw_ini_sec *s = isw_ini_find(p, ISW_JOB_SEC_JOB);
    const isw_ini_kv *k;
    job->mass_t = 300.0;
    job->g_mps2 = ISW_G_MPS2;
    if ((k = isw_ini_get(s, "mass")) && !isw_ini_number_in(p, s, k, 0, 1, 1e9, &job->mass_t))
        return 0;
    if ((k = isw_ini_get(s, "g")) && !isw_ini_number_in(p, s, k, 0, 1, 1e3, &job->g_mps2)) return 0;
    if ((k = isw_ini_get(s, "name"))) {
        if (!*k->val) return isw_ini_fail_kv(p, ISW_ERR_PARSE, s, k, "empty name");
        for (const char *t = k->val; *t; t++)
            if ((unsigned char)*t < 0x20)
                return isw_ini_fail_kv(p, ISW_ERR_PARSE, s, k, "control character in the name");
        job->name = isw_strdup(k->val);
    } else {
        job->name = p->has_path ? stem_of(job->path) : isw_strdup("job");
    }
    if (!job->name) return isw_ini_fail(p, ISW_ERR_NOMEM, s ? s->line : 1, "out of memory");
    uint64_t u;
    job->case_stride = 1;
    job->case_offset = 0;
    if ((k = isw_ini_get(s, "case_stride"))) {
        if (!isw_ini_uint(p, s, k, 1, ISW_JOB_MAX_CASES, &u)) return 0;
        job->case_stride = (size_t)u;
    }
    if ((k = isw_ini_get(s, "case_offset"))) {
        if (job->case_stride == 1)
            return isw_ini_fail_kv(p, ISW_ERR_PARSE, s, k, "no effect without case_stride > 1");
        if (!isw_ini_uint(p, s, k, 0, job->case_stride - 1, &u)) return 0;
        job->case_offset = (size_t)u;
    }
    return 1;
}

/* [records] source = synth: the built-in suite's generator and its options. */
static int records_synth(isw_ini *p, const isw_ini_sec *s, isw_job_records *r)
{
    const isw_ini_kv *k;
    uint64_t v = 20;
    if (!isw_ini_forbid(p, s, "path", "with source = files or library") ||
        !isw_ini_forbid(p, s, "include", "with source = files or library") ||
        !isw_ini_forbid(p, s, "exclude", "with source = files or library") ||
        !isw_ini_forbid(p, s, "format", "with source = files") ||
        !isw_ini_forbid(p, s, "dt", "with source = files") ||
        !isw_ini_forbid(p, s, "unit", "with source = files") ||
        !isw_ini_forbid(p, s, "max_pga", "with source = files"))
        return 0;
    if ((k = isw_ini_get(s, "count")) && !isw_ini_uint(p, s, k, 1, 100000, &v)) return 0;
    r->count = (size_t)v;
    r->seed = 1;
    if ((k = isw_ini_get(s, "seed")) && !isw_ini_uint(p, s, k, 0, UINT64_MAX - 10, &r->seed))
        return 0;
    static const char *const models[] = {"boore03", "matched", NULL};
    int m = ISW_SYNTH_BOORE03;
    if ((k = isw_ini_get(s, "model")) && (m = isw_ini_word(p, s, k, models)) < 0) return 0;
    r->model = (isw_synth_model)m;
    if (m != ISW_SYNTH_MATCHED &&
        (!isw_ini_forbid(p, s, "lowcut", "with model = boore03 (its low-cut is the model's)") ||
         !isw_ini_forbid(p, s, "check_periods", "with model = boore03 (it is not matched)")))
        return 0;
    /* the matched generator's low-cut (Hz, at most 1/6 s: the band's end) and check grid */
    r->lowcut_hz = 0.05;
    if ((k = isw_ini_get(s, "lowcut")) &&
        !isw_ini_number_in(p, s, k, 0, 0, 1.0 / 6.0, &r->lowcut_hz))
        return 0;
    r->check_periods = 391;
    if ((k = isw_ini_get(s, "check_periods"))) {
        if (!isw_ini_uint(p, s, k, 0, 100000, &v)) return 0;
        if (v == 1) return isw_ini_fail_kv(p, ISW_ERR_RANGE, s, k, "give 0 (none) or 2 to 100000");
        r->check_periods = (size_t)v;
    }
    return 1;
}

/* [records] format: one of the record formats' names (record.h), case-insensitive. */
static int records_format(isw_ini *p, const isw_ini_sec *s, const isw_ini_kv *k)
{
    const char *names[ISW_NFMTS + 1];
    for (int i = 0; i < ISW_NFMTS; i++)
        names[i] = isw_record_format_name((isw_record_format)i);
    names[ISW_NFMTS] = NULL;
    return isw_ini_word(p, s, k, names);
}

static int do_records(isw_ini *p, isw_job *job)
{
    static const char *const srcs[] = {"synth", "files", "library", NULL};
    isw_ini_sec *s = isw_ini_find(p, ISW_JOB_SEC_RECORDS);
    isw_job_records *r = &job->records;
    const isw_ini_kv *k;
    r->opts = isw_record_opts_default();
    if (!s)
        return isw_ini_fail(p, ISW_ERR_PARSE, 1,
                            "missing section [records] (source = synth|files|"
                            "library)");
    int src;
    if (!isw_ini_require(p, s, "source", &k, "(synth|files|library)") ||
        (src = isw_ini_word(p, s, k, srcs)) < 0)
        return 0;
    r->source = (isw_recsrc)src;
    if (src == ISW_RECSRC_SYNTH) return records_synth(p, s, r);
    if (!isw_ini_forbid(p, s, "count", "with source = synth") ||
        !isw_ini_forbid(p, s, "seed", "with source = synth") ||
        !isw_ini_forbid(p, s, "model", "with source = synth") ||
        !isw_ini_forbid(p, s, "lowcut", "with source = synth") ||
        !isw_ini_forbid(p, s, "check_periods", "with source = synth"))
        return 0;
    if (!isw_ini_require(p, s, "path", &k,
                         src == ISW_RECSRC_FILES ? "(a folder, a file or @LIST)" : "(LIB.h5)"))
        return 0;
    const char *pth = k->val;
    if (src == ISW_RECSRC_FILES && pth[0] == '@') {
        r->is_list = 1;
        pth++;
    }
    if (!*pth) return isw_ini_fail_kv(p, ISW_ERR_PARSE, s, k, "empty path");
    r->path = isw_strdup(pth);
    r->path_abs = r->path ? path_join(job->dir, pth) : NULL;
    if (!r->path_abs) return isw_ini_fail_kv(p, ISW_ERR_NOMEM, s, k, "out of memory");
    if (r->is_list && (!isw_ini_forbid(p, s, "include", "with a folder or a library (not @LIST)") ||
                       !isw_ini_forbid(p, s, "exclude", "with a folder or a library (not @LIST)")))
        return 0;
    if ((k = isw_ini_get(s, "include")) && !isw_ini_globs(p, s, k, &r->include, &r->ninclude))
        return 0;
    if ((k = isw_ini_get(s, "exclude")) && !isw_ini_globs(p, s, k, &r->exclude, &r->nexclude))
        return 0;
    if (src == ISW_RECSRC_LIBRARY) {
        /* A library stores samples in g with their own dt. */
        return isw_ini_forbid(p, s, "format", "with source = files") &&
               isw_ini_forbid(p, s, "dt", "with source = files") &&
               isw_ini_forbid(p, s, "unit", "with source = files") &&
               isw_ini_forbid(p, s, "max_pga", "with source = files");
    }
    int f = ISW_FMT_AUTO;
    if ((k = isw_ini_get(s, "format")) && (f = records_format(p, s, k)) < 0) return 0;
    r->opts.format = (isw_record_format)f;
    if ((k = isw_ini_get(s, "dt"))) {
        if (f != ISW_FMT_TXT1 && f != ISW_FMT_AUTO)
            return isw_ini_fail_kv(p, ISW_ERR_PARSE, s, k,
                                   "only valid with format = %s or %s (the file has its own step)",
                                   isw_record_format_name(ISW_FMT_TXT1),
                                   isw_record_format_name(ISW_FMT_AUTO));
        if (!isw_ini_number_in(p, s, k, 0, 1, 10, &r->opts.dt_s)) return 0;
    } else if (f == ISW_FMT_TXT1) {
        return isw_ini_fail(p, ISW_ERR_PARSE, s->line,
                            "[records]: missing key 'dt' (one-column files need the sample step)");
    }
    /* The factor that turns the file's samples into g; the job's g is the one the model uses.
     * The record reader refuses a PGA as read above max_pga (its default limit otherwise). */
    if ((k = isw_ini_get(s, "unit")) &&
        isw_record_opts_unit(&r->opts, k->val, job->g_mps2, NULL) != ISW_OK)
        return isw_ini_fail_kv(p, ISW_ERR_PARSE, s, k, "'%s' is not one of " ISW_RECORD_UNITS,
                               k->val);
    if ((k = isw_ini_get(s, "max_pga")) &&
        !isw_ini_number_in(p, s, k, 0, 1, 1000, &r->opts.max_pga_g))
        return 0;
    return 1;
}

static int do_target(isw_ini *p, isw_job *job)
{
    static const char *const kinds[] = {"gb50011", "file", NULL};
    static const char *const sites[] = {"I0", "I1", "II", "III", "IV", NULL};
    /* indices 0-3 are the isw_gb_tail values; "linear" is extend's other name */
    static const char *const beyond[] = {"extend", "clamp", "none", "constant_sd", "linear", NULL};
    isw_ini_sec *s = isw_ini_find(p, ISW_JOB_SEC_TARGET);
    isw_job_target *t = &job->target;
    const isw_ini_kv *k;
    int v;
    uint64_t u;
    t->kind = ISW_TARGET_GB50011;
    t->site_class = ISW_SITE_III;
    t->design_group = 1;
    t->damping = 0.05;
    t->beyond_6s = ISW_GB_TAIL_DEFAULT;
    if (!s) return 1;
    if ((k = isw_ini_get(s, "spectrum")) && (v = isw_ini_word(p, s, k, kinds)) >= 0)
        t->kind = (isw_target_kind)v;
    if (p->failed) return 0;
    if ((k = isw_ini_get(s, "damping")) && !isw_ini_number_in(p, s, k, 0, 1, 0.99, &t->damping))
        return 0;
    if (t->kind == ISW_TARGET_TABLE) {
        if (!isw_ini_forbid(p, s, "site_class", "with spectrum = gb50011") ||
            !isw_ini_forbid(p, s, "design_group", "with spectrum = gb50011") ||
            !isw_ini_forbid(p, s, "beyond_6s", "with spectrum = gb50011") ||
            !isw_ini_require(p, s, "file", &k,
                             "(spectrum = file needs a two-column period/Sa file)"))
            return 0;
        if (!*k->val) return isw_ini_fail_kv(p, ISW_ERR_PARSE, s, k, "empty path");
        t->file = isw_strdup(k->val);
        t->file_abs = t->file ? path_join(job->dir, k->val) : NULL;
        if (!t->file_abs) return isw_ini_fail_kv(p, ISW_ERR_NOMEM, s, k, "out of memory");
        return 1;
    }
    if (!isw_ini_forbid(p, s, "file", "with spectrum = file")) return 0;
    if ((k = isw_ini_get(s, "site_class"))) {
        if ((v = isw_ini_word(p, s, k, sites)) < 0) return 0;
        t->site_class = (isw_site_class)v;
    }
    if ((k = isw_ini_get(s, "design_group"))) {
        if (!isw_ini_uint(p, s, k, 1, 3, &u)) return 0;
        t->design_group = (int)u;
    }
    if ((k = isw_ini_get(s, "beyond_6s"))) {
        if ((v = isw_ini_word(p, s, k, beyond)) < 0) return 0;
        t->beyond_6s = v == 4 ? ISW_GB_TAIL_LINEAR : (isw_gb_tail)v;
    }
    return 1;
}

/* [scaling] min_factor, max_factor, outside: limits on every analysis's factor (scale.h). */
static int do_factor_limits(isw_ini *p, const isw_ini_sec *s, isw_job_scaling *c)
{
    static const char *const outside[] = {"refuse", "drop", NULL};
    const isw_ini_kv *k;
    int v;
    if ((k = isw_ini_get(s, "min_factor")) &&
        !isw_ini_number_in(p, s, k, 0, 1, 1e6, &c->min_factor))
        return 0;
    if ((k = isw_ini_get(s, "max_factor")) &&
        !isw_ini_number_in(p, s, k, 0, 1, 1e6, &c->max_factor))
        return 0;
    if (k && c->min_factor > c->max_factor)
        return isw_ini_fail_kv(p, ISW_ERR_RANGE, s, k, "%s is below min_factor %g", k->val,
                               c->min_factor);
    if (!(k = isw_ini_get(s, "outside"))) return 1;
    if (!c->min_factor && !c->max_factor)
        return isw_ini_fail_kv(p, ISW_ERR_PARSE, s, k, "only valid with min_factor or max_factor");
    if ((v = isw_ini_word(p, s, k, outside)) < 0) return 0;
    c->drop_outside = v;
    return 1;
}

static int do_scaling(isw_ini *p, isw_job *job)
{
    const char *methods[ISW_NSCALE_METHODS + 1] = {NULL}; /* scale.h's names, in its order */
    for (int m = 0; m < ISW_NSCALE_METHODS; m++)
        methods[m] = isw_scale_method_name((isw_scale_method)m);
    static const char *const grids[] = {"log", "uniform", NULL};
    static const char *const peaks[] = {"sub-steps", "in-step", NULL}; /* isw_peak_mode order */
    isw_ini_sec *s = isw_ini_find(p, ISW_JOB_SEC_SCALING);
    isw_job_scaling *c = &job->scaling;
    const isw_ini_kv *k;
    int v;
    c->method = ISW_SCALE_LOGLS;
    c->band_lo_s = 0.1;
    c->band_hi_s = 6.0;
    c->periods = 100;
    c->grid = ISW_PGRID_LOG;
    c->t1_s = 0;
    c->peak = ISW_PEAK_SUBSTEPS;
    if (!s) return 1;
    if ((k = isw_ini_get(s, "peak"))) {
        if ((v = isw_ini_word(p, s, k, peaks)) < 0) return 0;
        c->peak = (isw_peak_mode)v;
    }
    if ((k = isw_ini_get(s, "method"))) {
        if ((v = isw_ini_word(p, s, k, methods)) < 0) return 0;
        c->method = (isw_scale_method)v;
    }
    if (!do_factor_limits(p, s, c)) return 0;
    if (c->method != ISW_SCALE_LOGLS) {
        if (!isw_ini_forbid(p, s, "band", "with method = logls") ||
            !isw_ini_forbid(p, s, "periods", "with method = logls") ||
            !isw_ini_forbid(p, s, "grid", "with method = logls"))
            return 0;
    }
    int by_t1 = c->method == ISW_SCALE_SAT1 || c->method == ISW_SCALE_SA;
    if (!by_t1 && !isw_ini_forbid(p, s, "t1", "with method = sat1 or sa")) return 0;
    if (by_t1) {
        if (!isw_ini_require(p, s, "t1", &k, "(the period of Sa(T1), s)") ||
            !isw_ini_number_in(p, s, k, 0, 1, 100, &c->t1_s))
            return 0;
        c->band_lo_s = c->band_hi_s = 0;
        c->periods = 0;
        return 1;
    }
    if (c->method == ISW_SCALE_PGA) {
        c->band_lo_s = c->band_hi_s = 0;
        c->periods = 0;
        return 1;
    }
    if ((k = isw_ini_get(s, "band"))) {
        const char *col = strchr(k->val, ':');
        isw_ini_decimal lo, hi;
        const char *b0 = k->val, *b1 = col ? col + 1 : NULL;
        size_t n0 = col ? isw_ini_trim(&b0, (size_t)(col - k->val)) : 0;
        size_t n1 = col ? isw_ini_trim(&b1, strlen(b1)) : 0;
        if (!col || !isw_ini_decimal_parse(b0, n0, &lo) || !isw_ini_decimal_parse(b1, n1, &hi))
            return isw_ini_fail_kv(p, ISW_ERR_PARSE, s, k, "'%s' is not a band LO:HI (s)", k->val);
        if (!(lo.v > 0) || !(hi.v > lo.v) || hi.v > 100)
            return isw_ini_fail_kv(p, ISW_ERR_RANGE, s, k, "band %s needs 0 < LO < HI <= 100 s",
                                   k->val);
        c->band_lo_s = lo.v;
        c->band_hi_s = hi.v;
    }
    if ((k = isw_ini_get(s, "periods"))) {
        uint64_t u;
        if (!isw_ini_uint(p, s, k, 2, 100000, &u)) return 0;
        c->periods = (size_t)u;
    }
    if ((k = isw_ini_get(s, "grid"))) {
        if ((v = isw_ini_word(p, s, k, grids)) < 0) return 0;
        c->grid = (isw_period_grid)v;
    }
    return 1;
}

/* The factor limits must leave room for a record over the levels: max/min >= hi/lo. */
static int check_factor_span(isw_ini *p, const isw_job *job)
{
    const isw_job_scaling *c = &job->scaling;
    double lo = job->levels_g[0], hi = job->levels_g[job->nlevels - 1];
    if (!(c->min_factor > 0 && c->max_factor > 0) || c->max_factor * lo >= c->min_factor * hi)
        return 1;
    isw_ini_sec *s = isw_ini_find(p, ISW_JOB_SEC_SCALING);
    return isw_ini_fail_kv(p, ISW_ERR_RANGE, s, isw_ini_get(s, "max_factor"),
                           "no record can keep its factor within %g-%g at every level %g-%g g (a "
                           "record's factor at the highest level is %g times that at the lowest)",
                           c->min_factor, c->max_factor, lo, hi, hi / lo);
}

static int do_levels(isw_ini *p, isw_job *job)
{
    isw_ini_sec *s = isw_ini_find(p, ISW_JOB_SEC_LEVELS);
    const isw_ini_kv *k;
    isw_ini_list l;
    int sa = job->scaling.method == ISW_SCALE_SA; /* the levels are each record's Sa(T1) */
    const char *key = sa ? "sa" : "pga";
    if (!s)
        return isw_ini_fail(p, ISW_ERR_PARSE, 1, "missing section [levels] (pga = 0.01:1.00:0.01)");
    const isw_ini_kv *km = isw_ini_get(s, "max_level");
    double maxl = ISW_JOB_MAX_LEVEL_G;
    if (km && !isw_ini_number_in(p, s, km, 0, 1, 1000, &maxl)) return 0;
    if (!isw_ini_forbid(
            p, s, sa ? "pga" : "sa",
            sa ? "without [scaling] method = sa (with it the levels are Sa(T1): sa = ...)"
               : "with [scaling] method = sa (the levels are then each record's Sa(T1))") ||
        !isw_ini_require(p, s, key, &k, sa ? "(Sa(T1) levels, g)" : "(target PGA levels, g)") ||
        !isw_ini_list_parse(p, s, k, ISW_JOB_MAX_LIST, &l))
        return 0;
    job->levels_g = l.v;
    job->nlevels = l.n;
    if (!isw_ini_list_min(p, s, k, &l, 1, "level")) return 0;
    for (size_t i = 1; i < l.n; i++)
        if (!(l.v[i] > l.v[i - 1]))
            return isw_ini_fail_kv(p, ISW_ERR_RANGE, s, k,
                                   "levels must increase (%.15g follows %.15g)", l.v[i],
                                   l.v[i - 1]);
    /* Levels are in g: a list written in percent of g (10:100:10) would ask for 10-100 g. */
    if (l.v[l.n - 1] > maxl)
        return isw_ini_fail_kv(
            p, ISW_ERR_RANGE, s, k,
            "levels up to %.15g g exceed %g g: levels are in g, not percent of g "
            "(10 %% of g is 0.1); max_level = G allows more",
            l.v[l.n - 1], maxl);
    return check_factor_span(p, job);
}

static int do_ds(isw_ini *p, isw_job *job)
{
    isw_ini_sec *s = isw_ini_find(p, ISW_JOB_SEC_DS);
    isw_measure_default_ds(job->ds);
    for (int m = 0; m < ISW_NMEASURES; m++) {
        const isw_ini_kv *k = isw_ini_get(s, isw_measure_key(m));
        isw_ini_list l;
        if (!k) continue;
        if (!isw_ini_list_parse(p, s, k, ISW_JOB_MAX_LIST, &l)) return 0;
        if (l.n != ISW_NDS) {
            isw_free(l.v);
            return isw_ini_fail_kv(p, ISW_ERR_RANGE, s, k,
                                   "needs exactly %d thresholds DS1..DS%d, got %zu", ISW_NDS,
                                   ISW_NDS, l.n);
        }
        int ok = isw_ini_list_min(p, s, k, &l, 1, "threshold");
        for (size_t i = 1; ok && i < l.n; i++)
            if (!(l.v[i] > l.v[i - 1]))
                ok = isw_ini_fail_kv(p, ISW_ERR_RANGE, s, k,
                                     "thresholds must increase DS1 < ... < DS4");
        if (ok) memcpy(job->ds[m], l.v, sizeof job->ds[m]);
        isw_free(l.v);
        if (!ok) return 0;
    }
    return 1;
}

static int do_integration(isw_ini *p, isw_job *job)
{
    const char *methods[ISW_NMETHODS + 1] = {NULL}; /* kernel.h's names: the index is the method */
    for (int m = 0; m < ISW_NMETHODS; m++)
        methods[m] = isw_method_name((isw_method)m);
    isw_ini_sec *s = isw_ini_find(p, ISW_JOB_SEC_INTEGRATION);
    const isw_ini_kv *k;
    int v;
    uint64_t u;
    /* kernel.h's isw_kopts_default values, spelled out: io must not need the kernel object. */
    job->kopts.method = ISW_METHOD_EVENT;
    job->kopts.substeps = 1;
    job->kopts.tail_s = 60.0;
    if ((k = isw_ini_get(s, "method"))) {
        if ((v = isw_ini_word(p, s, k, methods)) < 0) return 0;
        job->kopts.method = (isw_method)v;
    }
    if ((k = isw_ini_get(s, "substeps"))) {
        if (!isw_ini_uint(p, s, k, 1, 4096, &u)) return 0;
        job->kopts.substeps = (int)u;
    }
    if ((k = isw_ini_get(s, "tail")) &&
        !isw_ini_number_in(p, s, k, 0, 0, 86400, &job->kopts.tail_s))
        return 0;
    return 1;
}

static int do_output(isw_ini *p, isw_job *job)
{
    static const char *const bools[] = {"no", "yes", "false", "true", "0", "1", "off", "on", NULL};
    isw_ini_sec *s = isw_ini_find(p, ISW_JOB_SEC_OUTPUT);
    const isw_ini_kv *k;
    int v;
    uint64_t u;
    job->keep_peaks = 0;
    job->checkpoint_interval_s = 30.0;
    job->cases_per_item = ISW_CASES_PER_ITEM_DEFAULT;
    if ((k = isw_ini_get(s, "peaks"))) {
        if ((v = isw_ini_word(p, s, k, bools)) < 0) return 0;
        job->keep_peaks = v & 1;
    }
    if ((k = isw_ini_get(s, "checkpoint_interval")) &&
        !isw_ini_number_in(p, s, k, 0, 1, 86400, &job->checkpoint_interval_s))
        return 0;
    if ((k = isw_ini_get(s, "cases_per_item"))) {
        if (!isw_ini_uint(p, s, k, 1, 1000000, &u)) return 0;
        job->cases_per_item = (size_t)u;
    }
    return 1;
}

/* ---------------------------------------------------------------------------------------------
 * Entry points */

/* The whole job from the sections read: [job] first (mass and g go into every case), then the
 * grids in file order, then the other sections, then the hash. */
static int interpret(isw_ini *p, isw_job *job)
{
    if (!do_job(p, job) || !isw_job_read_cases(p, job)) return 0;
    if (!do_records(p, job) || !do_target(p, job) || !do_scaling(p, job) || !do_levels(p, job) ||
        !do_ds(p, job) || !do_integration(p, job) || !do_output(p, job))
        return 0;
    if (isw_job_hash_compute(job, &p->err) != ISW_OK) p->failed = 1;
    return !p->failed;
}

isw_status isw_job_parse(const char *text, size_t len, const char *path, isw_job **out,
                         isw_err *err)
{
    isw_ini p;
    *out = NULL;
    ISW_ASSERT(text != NULL || len == 0);
    if (!text) text = "";
    isw_ini_init(&p, &job_schema, text, len, path);
    isw_job *job = isw_calloc(1, sizeof *job);
    if (!job) return isw_err_set(err, ISW_ERR_NOMEM, "%s: out of memory", p.path);
    job->text = isw_ini_dup(text, len);
    job->text_len = len;
    job->path = isw_strdup(p.path);
    job->dir = path ? dir_of(path) : isw_strdup(".");
    if (!job->text || !job->path || !job->dir)
        isw_ini_fail(&p, ISW_ERR_NOMEM, 0, "out of memory");
    else if (isw_ini_read(&p))
        interpret(&p, job);
    isw_ini_free(&p);
    if (p.failed) {
        isw_job_free(job);
        if (err) *err = p.err;
        return p.err.code;
    }
    *out = job;
    isw_err_clear(err);
    return ISW_OK;
}

#define ISW_JOB_MAX_BYTES ((size_t)16 << 20) /* a job file is text a person writes */

isw_status isw_job_load(const char *path, isw_job **out, isw_err *err)
{
    char *buf;
    size_t n;
    *out = NULL;
    isw_status st = isw_ini_slurp(path, ISW_JOB_MAX_BYTES, &buf, &n, err);
    if (st != ISW_OK) return st;
    st = isw_job_parse(buf, n, path, out, err);
    isw_free(buf);
    return st;
}

/* ---------------------------------------------------------------------------------------------
 * Record files of a source = files job: the resolver's (recsrc.h), so a job reads a folder by
 * the same rule as every other command. */

void isw_job_paths_free(char **paths, size_t n)
{
    free_strv(paths, n);
}

isw_status isw_job_record_files(const isw_job *job, char ***paths, size_t *n, isw_err *err)
{
    const isw_job_records *r = &job->records;
    *paths = NULL;
    *n = 0;
    if (r->source != ISW_RECSRC_FILES)
        return isw_err_set(err, ISW_ERR_USAGE, "%s: records are not files (source = %s)", job->path,
                           isw_job_recsrc_name(r->source));
    char *spec = isw_recsrc_job_spec(job);
    if (!spec) return isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
    isw_recsrc_opts o = isw_recsrc_job_opts(job);
    isw_status st = isw_recsrc_files(spec, &o, paths, n, err);
    isw_free(spec);
    return st;
}

const char *isw_job_site_name(isw_site_class s)
{
    static const char *const names[] = {"I0", "I1", "II", "III", "IV"};
    return (unsigned)s < 5 ? names[s] : "?";
}

const char *isw_job_synth_model_name(isw_synth_model m)
{
    return m == ISW_SYNTH_BOORE03 ? "boore03" : m == ISW_SYNTH_MATCHED ? "matched" : "?";
}

const char *isw_job_recsrc_name(isw_recsrc s)
{
    static const char *const names[] = {"synth", "files", "library"};
    return (unsigned)s < 3 ? names[s] : "?";
}
