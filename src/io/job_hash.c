/* job_hash.c - a job's canonical text and its hash (job.h): every effective value written
 * exactly (%a), in a fixed order, so that two job files meaning the same sweep hash alike and a
 * resume can refuse a journal or cube made for another one. */
#include <inttypes.h>
#include <stdarg.h>
#include <stdio.h>
#include <string.h>
#include <xxhash.h>

#include "job_impl.h"

typedef struct sbuf {
    char *s;
    size_t n, cap;
    int nomem;
} sbuf;

static void sb_printf(sbuf *b, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

static void sb_printf(sbuf *b, const char *fmt, ...)
{
    if (b->nomem) return;
    for (;;) {
        va_list ap;
        va_start(ap, fmt);
        int w = vsnprintf(b->s ? b->s + b->n : NULL, b->s ? b->cap - b->n : 0, fmt, ap);
        va_end(ap);
        if (w < 0) {
            b->nomem = 1;
            return;
        }
        if (b->s && b->n + (size_t)w < b->cap) {
            b->n += (size_t)w;
            return;
        }
        size_t cap = b->cap ? b->cap : 4096;
        while (cap <= b->n + (size_t)w)
            cap *= 2;
        char *ns = isw_realloc(b->s, cap);
        if (!ns) {
            b->nomem = 1;
            return;
        }
        b->s = ns;
        b->cap = cap;
    }
}

/* Exact value; -0 and 0 are one value. */
static void sb_num(sbuf *b, double v)
{
    sb_printf(b, " %a", v == 0 ? 0.0 : v);
}

static void sb_strs(sbuf *b, const char *tag, char **v, size_t n)
{
    sb_printf(b, "%s %zu", tag, n);
    for (size_t i = 0; i < n; i++)
        sb_printf(b, " %zu:%s", strlen(v[i]), v[i]);
    sb_printf(b, "\n");
}

isw_status isw_job_canonical(const isw_job *job, char **out, size_t *len, isw_err *err)
{
    sbuf b = {0};
    *out = NULL;
    if (len) *len = 0;
    sb_printf(&b, "isosweep-job 1\nmass"); /* bump the version when the meaning changes */
    sb_num(&b, job->mass_t);
    sb_printf(&b, "\ng");
    sb_num(&b, job->g_mps2);
    sb_printf(&b, "\ncases %zu\n", job->ncases);
    for (size_t i = 0; i < job->ncases; i++) {
        const isw_iso *q = &job->cases[i];
        sb_printf(&b, "%d", (int)q->law);
        sb_num(&b, q->mass_t);
        sb_num(&b, q->c_kns_m);
        sb_num(&b, q->k_kn_m);
        sb_num(&b, q->h1_m);
        sb_num(&b, q->h0_m);
        sb_num(&b, q->mu0);
        sb_num(&b, q->r_per_m);
        sb_num(&b, q->vd_per_m);
        sb_num(&b, q->g_mps2);
        sb_printf(&b, "\n");
    }
    sb_printf(&b, "levels %zu", job->nlevels);
    for (size_t i = 0; i < job->nlevels; i++)
        sb_num(&b, job->levels_g[i]);
    sb_printf(&b, "\nds");
    for (int m = 0; m < ISW_NMEASURES; m++)
        for (int d = 0; d < ISW_NDS; d++)
            sb_num(&b, job->ds[m][d]);
    const isw_job_records *r = &job->records;
    sb_printf(&b, "\nrecords %d %zu %" PRIu64 " %d %zu:%s\n", (int)r->source, r->count, r->seed,
              r->is_list, r->path ? strlen(r->path) : 0, r->path ? r->path : "");
    if (r->source == ISW_RECSRC_SYNTH) /* only then: other jobs' hashes stay what they were */
        sb_printf(&b, "synth-model %d\n", (int)r->model);
    if (r->source == ISW_RECSRC_SYNTH && r->model == ISW_SYNTH_MATCHED) { /* its options */
        sb_printf(&b, "synth_matched %zu", r->check_periods);
        sb_num(&b, r->lowcut_hz);
        sb_printf(&b, "\n");
    }
    sb_strs(&b, "include", r->include, r->ninclude);
    sb_strs(&b, "exclude", r->exclude, r->nexclude);
    sb_printf(&b, "format %d", (int)r->opts.format);
    sb_num(&b, r->opts.dt_s);
    sb_num(&b, r->opts.unit_g);
    const isw_job_target *t = &job->target;
    sb_printf(&b, "\ntarget %d %d %d %d", (int)t->kind, (int)t->site_class, t->design_group,
              (int)t->beyond_6s);
    sb_num(&b, t->damping);
    sb_printf(&b, " %zu:%s\n", t->file ? strlen(t->file) : 0, t->file ? t->file : "");
    const isw_job_scaling *c = &job->scaling;
    /* the peak convention always: a journal or cube of a job hashed without it was scaled with
     * in-step peaks, and no job written now matches it (a resume must not mix conventions) */
    sb_printf(&b, "scaling %d %d %zu peak %d", (int)c->method, (int)c->grid, c->periods,
              (int)c->peak);
    sb_num(&b, c->band_lo_s);
    sb_num(&b, c->band_hi_s);
    sb_num(&b, c->t1_s);
    sb_printf(&b, "\nintegration %d %d", (int)job->kopts.method, job->kopts.substeps);
    sb_num(&b, job->kopts.tail_s);
    sb_printf(&b, "\noutput %d %zu\n", job->keep_peaks, job->cases_per_item);
    if (job->case_stride > 1) /* only then: the hashes of unsampled jobs stay what they were */
        sb_printf(&b, "sample %zu %zu %zu\n", job->case_stride, job->case_offset, job->ncases_full);
    if (c->min_factor > 0 || c->max_factor > 0) { /* only then, as the sample */
        sb_printf(&b, "factor_limits %d", c->drop_outside);
        sb_num(&b, c->min_factor);
        sb_num(&b, c->max_factor);
        sb_printf(&b, "\n");
    }
    if (b.nomem) {
        isw_free(b.s);
        return isw_err_set(err, ISW_ERR_NOMEM, "%s: out of memory", job->path);
    }
    *out = b.s;
    if (len) *len = b.n;
    return ISW_OK;
}

uint64_t isw_job_hash(const isw_job *job)
{
    return job->hash;
}

size_t isw_job_analyses(const isw_job *job, size_t nrecords)
{
    size_t a;
    if (__builtin_mul_overflow(job->ncases, nrecords, &a) ||
        __builtin_mul_overflow(a, job->nlevels, &a))
        return SIZE_MAX;
    return a;
}

isw_status isw_job_hash_compute(isw_job *job, isw_err *err)
{
    char *canon = NULL;
    size_t clen = 0;
    isw_status st = isw_job_canonical(job, &canon, &clen, err);
    if (st != ISW_OK) return st;
    job->hash = (uint64_t)XXH3_64bits(canon, clen);
    isw_free(canon);
    return ISW_OK;
}
