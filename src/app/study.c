/* study.c - see study.h. */
#include "isosweep/study.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>

#include "isosweep/bench.h"
#include "isosweep/reclib.h"
#include "isosweep/recstart.h"
#include "isosweep/reference.h"

/* The isw_study_candidates of the table, one per line as METHOD:SUBSTEPS[:PATH]: a new method or
 * precision added to isw_method (and isw_method_parse) becomes a row by adding its line. */
static const char *const default_candidates[] = {
    "event:1", "event:2", "event:4", "event32:1", "paper:1", "paper:4", "paper:16", "paper:64",
};
#define NDEFAULT (sizeof default_candidates / sizeof default_candidates[0])

/* A law other than Table 3's: the design's fifth dimension (r, 5 values in Table 3) becomes that
 * law's parameter, Vd of eq. 9 for the variable law, over Section 7's range (0.001-0.003 1/m). */
static const double vd_values[] = {0.001, 0.0015, 0.002, 0.0025, 0.003};

/* Parse "METHOD:SUBSTEPS[:PATH]". ISW_ERR_USAGE. */
static isw_status parse_candidate(const char *text, isw_study_candidate *c, isw_err *err)
{
    char buf[64], *save = NULL;
    if (strlen(text) >= sizeof buf || strlen(text) >= sizeof c->name)
        return isw_err_set(err, ISW_ERR_USAGE, "--candidates: '%s' is too long", text);
    strcpy(buf, text);
    char *m = strtok_r(buf, ":", &save), *s = strtok_r(NULL, ":", &save),
         *p = strtok_r(NULL, ":", &save), *extra = strtok_r(NULL, ":", &save);
    memset(c, 0, sizeof *c);
    c->o = isw_kopts_default();
    int method = m ? isw_method_parse(m) : -1;
    if (method < 0 || !s || extra)
        return isw_err_set(err, ISW_ERR_USAGE,
                           "--candidates: '%s' is not METHOD:SUBSTEPS[:PATH] with a known method",
                           text);
    char *end = NULL;
    errno = 0;
    long n = strtol(s, &end, 10);
    if (end == s || *end != '\0' || errno == ERANGE)
        return isw_err_set(err, ISW_ERR_USAGE, "--candidates: '%s' is not an integer", s);
    if (n < 1 || n > 4096)
        return isw_err_set(err, ISW_ERR_USAGE, "--candidates: '%s': substeps need 1 to 4096", text);
    c->o.method = (isw_method)method;
    c->o.substeps = (int)n;
    if (p) {
        int path = isw_kpath_parse(p);
        if (path < 0)
            return isw_err_set(err, ISW_ERR_USAGE, "--candidates: '%s': unknown kernel path '%s'",
                               text, p);
        if (!isw_kpath_available((isw_kpath)path))
            return isw_err_set(err, ISW_ERR_USAGE,
                               "--candidates: '%s': path '%s' is not available on this CPU", text,
                               p);
        c->o.path = (isw_kpath)path;
    }
    strcpy(c->name, text);
    return ISW_OK;
}

isw_status isw_study_candidates(const char *list, isw_study_candidate *c, size_t *n, isw_err *err)
{
    *n = 0;
    if (!list) {
        for (size_t k = 0; k < NDEFAULT; k++) {
            isw_status st = parse_candidate(default_candidates[k], &c[(*n)++], err);
            if (st != ISW_OK) return st;
        }
        return ISW_OK;
    }
    char buf[1024], *save = NULL;
    if (strlen(list) >= sizeof buf)
        return isw_err_set(err, ISW_ERR_USAGE, "--candidates: list too long");
    strcpy(buf, list);
    for (char *t = strtok_r(buf, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
        if (*n == ISW_STUDY_MAX_CANDIDATES)
            return isw_err_set(err, ISW_ERR_USAGE, "--candidates: at most %d",
                               ISW_STUDY_MAX_CANDIDATES);
        isw_status st = parse_candidate(t, &c[*n], err);
        if (st != ISW_OK) return st;
        (*n)++;
    }
    if (*n == 0) return isw_err_set(err, ISW_ERR_USAGE, "--candidates: empty list");
    return ISW_OK;
}

void isw_study_reference(int independent, int substeps, isw_study_candidate *ref)
{
    memset(ref, 0, sizeof *ref);
    ref->o = isw_kopts_default();
    ref->o.substeps = substeps;
    ref->independent = independent;
    if (independent)
        snprintf(ref->name, sizeof ref->name, "independent");
    else
        snprintf(ref->name, sizeof ref->name, "%s:%d", isw_method_name(ref->o.method), substeps);
}

/* The kernel runs the paper's scheme and the abs methods on its scalar path only. */
const char *isw_study_path_name(const isw_study_candidate *c)
{
    const isw_kopts *o = &c->o;
    if (c->independent) return "gsl-rk8pd";
    if (o->method == ISW_METHOD_PAPER || o->method >= ISW_METHOD_ABS1) return "scalar";
    return isw_kpath_name(isw_kpath_resolve(o->path));
}

static void sample_free(isw_study *s)
{
    isw_records_free(s->recs, s->nloaded);
    isw_free(s->use);
    isw_free(s->factor);
    isw_free(s->an);
}

static isw_status load_records(const char *spec, size_t count, size_t maxrec, isw_study *s,
                               isw_err *err)
{
    double *factor_all = NULL;
    isw_status st = isw_bench_suite_load(spec, count, &s->recs, &s->nloaded, &factor_all, err);
    s->synthetic = spec == NULL;
    if (st == ISW_OK) {
        s->nrec = maxrec > 0 && maxrec < s->nloaded ? maxrec : s->nloaded;
        s->use = isw_alloc(s->nrec * sizeof *s->use);
        s->factor = isw_alloc(s->nrec * sizeof *s->factor);
        if (!s->use || !s->factor) st = isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
    }
    for (size_t k = 0; st == ISW_OK && k < s->nrec; k++) { /* spread evenly over the set */
        s->use[k] = (2 * k + 1) * s->nloaded / (2 * s->nrec);
        s->factor[k] = factor_all[s->use[k]];
    }
    isw_free(factor_all);
    return st;
}

/* --start-large: append the ISW_RECSTART_NKINDS variants of every used record, used too, each
 * with its record's factor (a variant is that record, changed; its own spectrum match would
 * scale a 2 s cut by its few cycles). */
static isw_status add_variants(isw_study *s, isw_err *err)
{
    size_t nadd = s->nrec * ISW_RECSTART_NKINDS, nrec = s->nrec + nadd;
    isw_record **recs = isw_calloc(s->nloaded + nadd, sizeof *recs);
    size_t *use = isw_alloc(nrec * sizeof *use);
    double *factor = isw_alloc(nrec * sizeof *factor);
    if (!recs || !use || !factor) {
        isw_free(recs);
        isw_free(use);
        isw_free(factor);
        return isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
    }
    memcpy(recs, s->recs, s->nloaded * sizeof *recs);
    memcpy(use, s->use, s->nrec * sizeof *use);
    memcpy(factor, s->factor, s->nrec * sizeof *factor);
    isw_free(s->recs);
    isw_free(s->use);
    isw_free(s->factor);
    s->recs = recs;
    s->use = use;
    s->factor = factor;
    isw_status st = ISW_OK;
    for (size_t r = 0, base = s->nrec; st == ISW_OK && r < base; r++)
        for (int k = 0; st == ISW_OK && k < ISW_RECSTART_NKINDS; k++) {
            st = isw_recstart_make(s->recs[s->use[r]], (isw_recstart_kind)k, &s->recs[s->nloaded],
                                   err);
            if (st != ISW_OK) break;
            s->use[s->nrec] = s->nloaded++;
            s->factor[s->nrec++] = s->factor[r];
        }
    s->start_large = 1;
    return st;
}

/* The stratified design: dimensions C, K, h1/h0, mu0, r, and one more for the position of
 * the levels inside their bands. */
static isw_status make_sample(size_t ncases, size_t nlevels, uint64_t seed, int law, isw_study *s,
                              isw_err *err)
{
    enum { D = 6 };
    const size_t nbands = 1000; /* positions inside a level band, stratified too */
    const size_t nv[D] = {isw_acc_t3_nvalues[0], isw_acc_t3_nvalues[1], isw_acc_t3_nvalues[2],
                          isw_acc_t3_nvalues[3], isw_acc_t3_nvalues[4], nbands};
    size_t ncase_all = s->nrec * ncases;
    size_t *idx = isw_alloc(ncase_all * D * sizeof *idx);
    s->nan = ncase_all * nlevels;
    s->an = isw_alloc(s->nan * sizeof *s->an);
    if (!idx || !s->an) {
        isw_free(idx);
        return isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
    }
    isw_status st = isw_acc_stratified(ncase_all, nv, D, seed, idx, err);
    for (size_t j = 0; st == ISW_OK && j < ncase_all; j++) {
        const size_t *x = &idx[j * D];
        isw_iso p = isw_iso_default(); /* m = 300 t, g = 9.81, constant-increment law */
        isw_acc_t3_case(x, &p);
        s->law = law;
        if (law != (int)p.law) { /* the law's own parameter takes the design's fifth dimension */
            *isw_iso_param_ptr(&p, isw_iso_param_find(isw_law_param((int)p.law))) = 0.0;
            *isw_iso_param_ptr(&p, isw_iso_param_find(isw_law_param(law))) =
                vd_values[x[4] % (sizeof vd_values / sizeof vd_values[0])];
            p.law = (isw_law)law;
        }
        size_t r = j / ncases;
        for (size_t l = 0; l < nlevels; l++) {
            /* band l of nlevels, at a position that the design varies from case to case;
             * rotated per level so that the levels of one case are not in lock step */
            double u = ((double)((x[5] + l * 618) % nbands) + 0.5) / (double)nbands;
            double lv = ISW_STUDY_LEVEL_LO_G + (ISW_STUDY_LEVEL_HI_G - ISW_STUDY_LEVEL_LO_G) *
                                                   ((double)l + u) / (double)nlevels;
            lv = round(lv * 100.0) / 100.0; /* the paper's 0.01 g grid */
            isw_study_analysis *a = &s->an[j * nlevels + l];
            a->rec = r;
            a->iso = p;
            a->level_g = lv;
            a->scale_mps2 = s->factor[r] * lv * p.g_mps2;
        }
    }
    isw_free(idx);
    return st;
}

/* CPU seconds of this thread. The machine is shared: wall time (isw_now_s) would charge a
 * isw_study_candidate for whatever else ran meanwhile, the thread's CPU time does not. */
static double thread_cpu_s(void)
{
    struct timespec ts;
    if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts) != 0) return isw_now_s();
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Run the analyses [i, i + n) of the sample, all on one record, with options o on this
 * thread in one kernel call (as a sweep does); add the time and steps to *c. */
static isw_status run_record(const isw_study *s, size_t i, size_t n, isw_iso *sets, double *sc,
                             isw_study_candidate *c, isw_err *err)
{
    for (size_t k = 0; k < n; k++) {
        sets[k] = s->an[i + k].iso;
        sc[k] = s->an[i + k].scale_mps2;
    }
    const isw_record *rec = s->recs[s->use[s->an[i].rec]];
    double t0 = thread_cpu_s();
    isw_status st = ISW_OK;
    if (c->independent) {
        isw_ref_opts ro = isw_ref_opts_default();
        ro.tail_s = c->o.tail_s;
        for (size_t k = 0; st == ISW_OK && k < n; k++)
            st = isw_reference_run(&ro, &sets[k], sc[k], rec->acc_g, rec->npts, rec->dt_s,
                                   c->res + i + k, err);
    } else {
        st = isw_kernel_run(&c->o, sets, sc, n, rec->acc_g, rec->npts, rec->dt_s, c->res + i, err);
    }
    c->seconds += thread_cpu_s() - t0;
    for (size_t k = 0; st == ISW_OK && k < n; k++)
        c->steps += c->res[i + k].steps;
    return st;
}

/* Reference and isw_study_candidates record by record, so that a change in the machine's load
 * during the run shifts every row alike. */
static isw_status run_all(const isw_study *s, isw_study_candidate *ref, isw_study_candidate *c,
                          size_t nc, isw_iso *sets, double *sc, isw_err *err)
{
    isw_status st = ISW_OK;
    for (size_t i = 0; st == ISW_OK && i < s->nan;) {
        size_t n = 0;
        while (i + n < s->nan && s->an[i + n].rec == s->an[i].rec)
            n++;
        st = run_record(s, i, n, sets, sc, ref, err);
        for (size_t k = 0; st == ISW_OK && k < nc; k++)
            st = run_record(s, i, n, sets, sc, &c[k], err);
        i += n;
    }
    return st;
}

const isw_record *isw_study_record(const isw_study *s, size_t i)
{
    return s->recs[s->use[s->an[i].rec]];
}

void isw_study_free(isw_study *s, isw_study_candidate *ref, isw_study_candidate *c, size_t nc)
{
    for (size_t k = 0; k < nc; k++) {
        isw_free(c[k].res);
        c[k].res = NULL;
    }
    isw_free(ref->res);
    ref->res = NULL;
    sample_free(s);
    memset(s, 0, sizeof *s);
}

static isw_status alloc_results(isw_study_candidate *ref, isw_study_candidate *c, size_t nc,
                                size_t nan, isw_err *err)
{
    if (!(ref->res = isw_alloc(nan * sizeof *ref->res)))
        return isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
    for (size_t k = 0; k < nc; k++)
        if (!(c[k].res = isw_alloc(nan * sizeof *c[k].res)))
            return isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
    return ISW_OK;
}

isw_status isw_study_run(const isw_study_opts *o, isw_study_candidate *ref, isw_study_candidate *c,
                         size_t nc, isw_study *s, isw_err *err)
{
    memset(s, 0, sizeof *s);
    s->spec = o->spec;
    isw_status st = load_records(o->spec, o->count, o->maxrec, s, err);
    if (st == ISW_OK && o->start_large) st = add_variants(s, err);
    if (st == ISW_OK) st = make_sample(o->ncases, o->nlevels, o->seed, o->law, s, err);
    size_t per_rec = o->ncases * o->nlevels;
    isw_iso *sets = NULL;
    double *sc = NULL;
    if (st == ISW_OK) {
        sets = isw_alloc(per_rec * sizeof *sets);
        sc = isw_alloc(per_rec * sizeof *sc);
        if (!sets || !sc) st = isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
    }
    if (st == ISW_OK) st = alloc_results(ref, c, nc, s->nan, err);
    if (st == ISW_OK) st = run_all(s, ref, c, nc, sets, sc, err);
    isw_free(sets);
    isw_free(sc);
    /* MODEL.md's tolerances against the 16x finer run, and "with an independent high-accuracy
     * reference to within 0.5 % and 2 mm" */
    s->ao = ref->independent ? isw_acc_opts_independent() : isw_acc_opts_default();
    size_t nv = sizeof vd_values / sizeof vd_values[0];
    if (o->law != (int)isw_iso_default().law)
        snprintf(s->law_text, sizeof s->law_text, " (%s law, %s %g-%g)", isw_law_key(o->law),
                 isw_law_param(o->law), vd_values[0], vd_values[nv - 1]);
    for (size_t k = 0; st == ISW_OK && k < nc; k++)
        st = isw_acc_compare(&s->ao, ref->res, c[k].res, s->nan, &c[k].sum, err);
    if (st != ISW_OK) return st;
    for (size_t r = 0; r < s->nrec; r++)
        s->mean_npts += (double)s->recs[s->use[r]]->npts;
    s->mean_npts /= (double)s->nrec;
    for (size_t i = 0; i < s->nan; i++)
        s->never_slip += ref->res[i].peak_disp_m == 0.0;
    return ISW_OK;
}
