/* cmd_accuracy.c - `isosweep accuracy`: the integrators' accuracy/cost table. A deterministic,
 * stratified sample of analyses (the paper's Table 3 cases, intensity levels over 0.05-1.0 g,
 * records scaled to GB 50011 as in `isosweep bench`) is run once with a reference (the default
 * event method at 64 sub-steps, or with --reference independent the GSL integrator of
 * reference.h, which shares no code with the kernel) and once per candidate method on one
 * thread; each candidate's row gives its cost (ns per analysis-step of its own steps, s per
 * analysis) and its errors against the reference (accuracy.h), so the integrator is chosen by
 * measurement. MODEL.md's tolerances follow the reference: 0.1 % / 1 mm against the 16x finer
 * run, 0.5 % / 2 mm against the independent one. */
#include <getopt.h>
#include <math.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>

#include "cli.h"
#include "cli_suite.h"
#include "isosweep/accuracy.h"
#include "isosweep/kernel.h"
#include "isosweep/reclib.h"
#include "isosweep/recstart.h"
#include "isosweep/reference.h"
#include "isosweep/spectrum.h"
#include "isosweep/synth.h"

#ifndef ISW_SHARED_DIR_DEFAULT
#define ISW_SHARED_DIR_DEFAULT "../shared"
#endif
#define FEMA_DEFAULT ISW_SHARED_DIR_DEFAULT "/ground-motions/fema-p695-far-field"

/* The candidates of the table, one per line as METHOD:SUBSTEPS[:PATH]: a new method or
 * precision added to isw_method (and isw_method_parse) becomes a row by adding its line. */
static const char *const default_candidates[] = {
    "event:1", "event:2", "event:4", "event32:1", "paper:1", "paper:4", "paper:16", "paper:64",
};
#define NDEFAULT (sizeof default_candidates / sizeof default_candidates[0])
#define MAX_CANDIDATES 32

#define LEVEL_LO_G 0.05
#define LEVEL_HI_G 1.0

/* --law variable: the design's fifth dimension (r, 5 values in Table 3) becomes Vd of eq. 9,
 * over Section 7's range (0.001-0.003 1/m). */
static const double vd_values[] = {0.001, 0.0015, 0.002, 0.0025, 0.003};

static void help(FILE *fp)
{
    fprintf(fp,
            "usage: isosweep accuracy [--records SPEC | --synthetic] [--records-max N]\n"
            "                         [--cases N] [--levels N] [--ref-substeps N]\n"
            "                         [--reference event|independent] [--law const|variable]\n"
            "                         [--candidates LIST] [--seed N] [--count N] [--start-large]\n"
            "                         [--json]\n\n"
            "Accuracy and cost of integration methods, measured: a deterministic sample of\n"
            "analyses is run with a reference (the default event method at --ref-substeps\n"
            "sub-steps per record interval) and with every candidate, on one thread. Per\n"
            "candidate: ns per analysis-step (its own steps, tail included; this thread's\n"
            "CPU time, so other load on the machine does not count; one kernel call per\n"
            "record of cases x levels analyses, best a multiple of the kernel's %d lanes),\n"
            "ms per analysis; and against the reference the max and the 99th percentile\n"
            "(nearest rank) of the relative error of peak |a_s| and peak |x| (relative to\n"
            "max(|reference|, floor), floors 0.01 m/s^2 and 1 mm) and of the absolute\n"
            "residual error, the share of analyses whose Table 2 damage state differs (per\n"
            "measure and in any), and whether MODEL.md's accuracy holds (every analysis\n"
            "within 0.1 %% on both peaks and 1 mm on the residual; against --reference\n"
            "independent within 0.5 %% and 2 mm).\n\n"
            "The sample: per record, N Table 3 cases from a stratified design over the\n"
            "records (every C, K, h1/h0, mu0, r value appears once per design block, so all\n"
            "appear when records x cases >= 11), each at L levels, level l drawn in the l-th\n"
            "of L equal bands of 0.05-1.0 g and rounded to 0.01 g. Records are scaled to\n"
            "GB 50011 (site III, group 1) at PGA 1 g, as in 'isosweep bench'. With --law\n"
            "variable the cases use the variable friction law (eqs. 8-9) and the design's r\n"
            "values become Vd = 0.001, 0.0015, 0.002, 0.0025, 0.003 1/m (Section 7's range).\n\n"
            "  --records SPEC     records (file, folder, LIB.h5, @LIST); default\n"
            "                     " FEMA_DEFAULT "\n"
            "                     when it exists, else the built-in synthetic suite\n"
            "  --synthetic        use the built-in synthetic suite\n"
            "  --count N          synthetic records to generate (4)\n"
            "  --records-max N    use at most N records, spread evenly over the set (all)\n"
            "  --cases N          Table 3 cases per record (16)\n"
            "  --levels N         intensity levels per case (4)\n"
            "  --ref-substeps N   the reference's sub-steps (64)\n"
            "  --reference KIND   event: the event method at --ref-substeps (default; MODEL.md\n"
            "                     tolerances 0.1 %% and 1 mm); independent: the GSL rk8pd\n"
            "                     integrator with bisected events that shares no code with\n"
            "                     the kernel (tolerances 0.5 %% and 2 mm; tens of ms per\n"
            "                     analysis)\n"
            "  --law LAW          the cases' friction law: const (Table 3's, the default) or\n"
            "                     variable\n"
            "  --candidates LIST  comma-separated METHOD:SUBSTEPS[:PATH], PATH one of\n"
            "                     auto scalar generic avx2 avx512 (default:\n"
            "                     event:1,event:2,event:4,event32:1,paper:1,paper:4,paper:16,\n"
            "                     paper:64)\n"
            "  --seed N           the sample design's seed (1)\n"
            "  --start-large      add three variants of every used record whose first sample\n"
            "                     is large (NAME@peak: from its largest sample on; NAME+step:\n"
            "                     plus 0.25 x PGA at t = 0 decaying as exp(-t / 1 s);\n"
            "                     NAME@peak-2s: the first 2 s of NAME@peak), each scaled by its\n"
            "                     record's factor: they test the initial state (friction holds\n"
            "                     the structure at the first sample, or it breaks away there)\n"
            "  --json             one JSON object on stdout instead of the table\n",
            ISW_LANES);
}

typedef struct candidate {
    char name[48];
    isw_kopts o;
    int independent; /* the reference.h integrator instead of the kernel (reference only) */
    /* filled by the run */
    double seconds, steps;
    isw_result *res; /* [analyses] */
    isw_acc_summary sum;
} candidate;

/* Parse "METHOD:SUBSTEPS[:PATH]". Returns 0 or -1 with a message. */
static int parse_candidate(const char *cmd, const char *text, candidate *c)
{
    char buf[64], *save = NULL;
    if (strlen(text) >= sizeof buf || strlen(text) >= sizeof c->name) {
        isw_cli_error(cmd, "--candidates: '%s' is too long", text);
        return -1;
    }
    strcpy(buf, text);
    char *m = strtok_r(buf, ":", &save), *s = strtok_r(NULL, ":", &save),
         *p = strtok_r(NULL, ":", &save), *extra = strtok_r(NULL, ":", &save);
    memset(c, 0, sizeof *c);
    c->o = isw_kopts_default();
    int method = m ? isw_method_parse(m) : -1;
    if (method < 0 || !s || extra) {
        isw_cli_error(cmd,
                      "--candidates: '%s' is not METHOD:SUBSTEPS[:PATH] with a known "
                      "method",
                      text);
        return -1;
    }
    long n;
    if (isw_cli_long(cmd, "candidates", s, &n) != 0) return -1;
    if (n < 1 || n > 4096) {
        isw_cli_error(cmd, "--candidates: '%s': substeps need 1 to 4096", text);
        return -1;
    }
    c->o.method = (isw_method)method;
    c->o.substeps = (int)n;
    if (p) {
        int path = isw_kpath_parse(p);
        if (path < 0) {
            isw_cli_error(cmd, "--candidates: '%s': unknown kernel path '%s'", text, p);
            return -1;
        }
        if (!isw_kpath_available((isw_kpath)path)) {
            isw_cli_error(cmd, "--candidates: '%s': path '%s' is not available on this CPU", text,
                          p);
            return -1;
        }
        c->o.path = (isw_kpath)path;
    }
    strcpy(c->name, text);
    return 0;
}

static int parse_candidates(const char *cmd, const char *list, candidate *c, size_t *n)
{
    char buf[1024], *save = NULL;
    if (strlen(list) >= sizeof buf) {
        isw_cli_error(cmd, "--candidates: list too long");
        return -1;
    }
    strcpy(buf, list);
    *n = 0;
    for (char *t = strtok_r(buf, ",", &save); t; t = strtok_r(NULL, ",", &save)) {
        if (*n == MAX_CANDIDATES) {
            isw_cli_error(cmd, "--candidates: at most %d", MAX_CANDIDATES);
            return -1;
        }
        if (parse_candidate(cmd, t, &c[*n]) != 0) return -1;
        (*n)++;
    }
    if (*n == 0) {
        isw_cli_error(cmd, "--candidates: empty list");
        return -1;
    }
    return 0;
}

/* The kernel runs the paper's scheme and the abs methods on its scalar path only. */
static const char *path_name(const candidate *c)
{
    const isw_kopts *o = &c->o;
    if (c->independent) return "gsl-rk8pd";
    if (o->method == ISW_METHOD_PAPER || o->method >= ISW_METHOD_ABS1) return "scalar";
    return isw_kpath_name(isw_kpath_resolve(o->path));
}

/* One analysis of the sample. */
typedef struct analysis {
    size_t rec; /* index into the used records */
    isw_iso iso;
    double level_g;
    double scale_mps2;
} analysis;

typedef struct sample {
    isw_record **recs;
    size_t nloaded; /* records loaded (all freed) */
    size_t *use;    /* [nrec] indices of the used records */
    size_t nrec;
    double *factor; /* [nrec] spectrum-matching factor at PGA 1 g */
    analysis *an;   /* [nan], grouped by record */
    size_t nan;
    int synthetic;
    int start_large;  /* variants of the used records appended (recstart.h) */
    int law;          /* the cases' friction law (isw_law) */
    const char *spec; /* the records' spec (borrowed), NULL for the synthetic suite */
} sample;

static void sample_free(sample *s)
{
    isw_records_free(s->recs, s->nloaded);
    isw_free(s->use);
    isw_free(s->factor);
    isw_free(s->an);
}

static isw_status load_records(const char *spec, size_t count, size_t maxrec, sample *s,
                               isw_err *err)
{
    double *factor_all = NULL;
    isw_status st = isw_cli_suite_load(spec, count, &s->recs, &s->nloaded, &factor_all, err);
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
static isw_status add_variants(sample *s, isw_err *err)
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
static isw_status make_sample(size_t ncases, size_t nlevels, uint64_t seed, int law, sample *s,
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
        if (law == ISW_LAW_VAR) {
            p.law = ISW_LAW_VAR;
            p.vd_per_m = vd_values[x[4] % (sizeof vd_values / sizeof vd_values[0])];
            p.r_per_m = 0.0;
        }
        size_t r = j / ncases;
        for (size_t l = 0; l < nlevels; l++) {
            /* band l of nlevels, at a position that the design varies from case to case;
             * rotated per level so that the levels of one case are not in lock step */
            double u = ((double)((x[5] + l * 618) % nbands) + 0.5) / (double)nbands;
            double lv = LEVEL_LO_G + (LEVEL_HI_G - LEVEL_LO_G) * ((double)l + u) / (double)nlevels;
            lv = round(lv * 100.0) / 100.0; /* the paper's 0.01 g grid */
            analysis *a = &s->an[j * nlevels + l];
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
 * candidate for whatever else ran meanwhile, the thread's CPU time does not. */
static double thread_cpu_s(void)
{
    struct timespec ts;
    if (clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts) != 0) return isw_now_s();
    return (double)ts.tv_sec + 1e-9 * (double)ts.tv_nsec;
}

/* Run the analyses [i, i + n) of the sample, all on one record, with options o on this
 * thread in one kernel call (as a sweep does); add the time and steps to *c. */
static isw_status run_record(const sample *s, size_t i, size_t n, isw_iso *sets, double *sc,
                             candidate *c, isw_err *err)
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

/* Reference and candidates record by record, so that a change in the machine's load during
 * the run shifts every row alike. */
static isw_status run_all(const sample *s, candidate *ref, candidate *c, size_t nc, isw_iso *sets,
                          double *sc, isw_err *err)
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

static void json_num(double v)
{
    if (isfinite(v))
        printf("%.6g", v);
    else
        printf("null");
}

static void json_where(const sample *s, const char *key, const isw_acc_stat *st, int last)
{
    const analysis *a = &s->an[st->worst];
    printf("\"%s\": {\"err\": ", key);
    json_num(st->max);
    printf(", \"record\": ");
    isw_cli_json_string(stdout, s->recs[s->use[a->rec]]->name);
    printf(", \"C\": %g, \"K\": %g, \"h1\": %g, \"h0\": %g, \"mu0\": %g, \"r\": %g, "
           "\"vd\": %g, \"level_g\": %g}%s",
           a->iso.c_kns_m, a->iso.k_kn_m, a->iso.h1_m, a->iso.h0_m, a->iso.mu0, a->iso.r_per_m,
           a->iso.law == ISW_LAW_VAR ? a->iso.vd_per_m : 0.0, a->level_g, last ? "" : ", ");
}

static void text_where(const sample *s, const char *what, const isw_acc_stat *st, double mult,
                       const char *unit)
{
    const analysis *a = &s->an[st->worst];
    printf("  %-10s %10.3g %-3s %s K=%g C=%g h1=%g h0=%g ", what, st->max * mult, unit,
           s->recs[s->use[a->rec]]->name, a->iso.k_kn_m, a->iso.c_kns_m, a->iso.h1_m, a->iso.h0_m);
    if (a->iso.law == ISW_LAW_VAR)
        printf("Vd=%g at %.2f g\n", a->iso.vd_per_m, a->level_g);
    else
        printf("mu0=%g r=%g at %.2f g\n", a->iso.mu0, a->iso.r_per_m, a->level_g);
}

static void print_json(const sample *s, const candidate *ref, const candidate *c, size_t nc,
                       const isw_acc_opts *ao, double npts, size_t still, size_t ncases,
                       size_t nlevels)
{
    double na = (double)s->nan;
    printf("{\"records_spec\": ");
    if (s->spec)
        isw_cli_json_string(stdout, s->spec);
    else
        printf("null");
    printf(", \"start_large\": %s", s->start_large ? "true" : "false");
    printf(", \"records\": %zu, \"synthetic\": %s, \"mean_npts\": %.1f, \"analyses\": %zu, "
           "\"law\": \"%s\", \"cases_per_record\": %zu, \"levels_per_case\": %zu, \"never_slip\": "
           "%zu, "
           "\"floors\": {\"acc_mps2\": %g, \"disp_m\": %g}, "
           "\"tolerances\": {\"peak_rel\": %g, \"resid_m\": %g}, \"quantile\": %g, ",
           s->nrec, s->synthetic ? "true" : "false", npts, s->nan, isw_law_key(s->law), ncases,
           nlevels, still, ao->acc_floor_mps2, ao->disp_floor_m, ao->tol_peak_rel, ao->tol_resid_m,
           ao->quantile);
    printf("\"reference\": {\"name\": ");
    isw_cli_json_string(stdout, ref->name);
    printf(", \"independent\": %s", ref->independent ? "true" : "false");
    printf(", \"method\": \"%s\", \"substeps\": %d, \"path\": \"%s\", \"ns_per_step\": %.4g, "
           "\"s_per_analysis\": %.4g, \"steps_per_analysis\": %.1f}, \"candidates\": [",
           ref->independent ? "independent" : isw_method_name(ref->o.method),
           ref->independent ? 0 : ref->o.substeps, path_name(ref),
           ref->steps > 0 ? 1e9 * ref->seconds / ref->steps : 0.0, ref->seconds / na,
           ref->steps / na);
    for (size_t k = 0; k < nc; k++) {
        const candidate *x = &c[k];
        const isw_acc_summary *u = &x->sum;
        double cmp = u->compared > 0 ? (double)u->compared : 1.0;
        printf("%s{\"name\": ", k ? ", " : "");
        isw_cli_json_string(stdout, x->name);
        printf(", \"method\": \"%s\", \"substeps\": %d, \"path\": \"%s\", \"ns_per_step\": "
               "%.4g, \"s_per_analysis\": %.4g, \"steps_per_analysis\": %.1f, "
               "\"compared\": %zu, \"failed_ref\": %zu, \"failed_new\": %zu, "
               "\"unsettled\": %zu, ",
               isw_method_name(x->o.method), x->o.substeps, path_name(x),
               x->steps > 0 ? 1e9 * x->seconds / x->steps : 0.0, x->seconds / na, x->steps / na,
               u->compared, u->failed_ref, u->failed_new, u->unsettled);
        printf("\"acc_rel_max\": ");
        json_num(u->acc_rel.max);
        printf(", \"acc_rel_p99\": ");
        json_num(u->acc_rel.q);
        printf(", \"disp_rel_max\": ");
        json_num(u->disp_rel.max);
        printf(", \"disp_rel_p99\": ");
        json_num(u->disp_rel.q);
        printf(", \"resid_abs_max_m\": ");
        json_num(u->resid_abs_m.max);
        printf(", \"resid_abs_p99_m\": ");
        json_num(u->resid_abs_m.q);
        printf(", \"ds_diff_frac\": {\"acc\": %.6g, \"disp\": %.6g, \"resid\": %.6g, "
               "\"any\": %.6g}, \"meets_model\": %s, \"worst\": {",
               (double)u->ds_diff_acc / cmp, (double)u->ds_diff_disp / cmp,
               (double)u->ds_diff_resid / cmp, (double)u->ds_diff_any / cmp,
               u->meets ? "true" : "false");
        if (u->compared > 0) {
            json_where(s, isw_measure_key(ISW_MEASURE_ACC), &u->acc_rel, 0);
            json_where(s, isw_measure_key(ISW_MEASURE_DISP), &u->disp_rel, 0);
            json_where(s, isw_measure_key(ISW_MEASURE_RESID), &u->resid_abs_m, 1);
        }
        printf("}}");
    }
    printf("]}\n");
}

static void print_text(const sample *s, const candidate *ref, const candidate *c, size_t nc,
                       const isw_acc_opts *ao, double npts, size_t still, size_t ncases,
                       size_t nlevels)
{
    double na = (double)s->nan;
    if (s->spec)
        printf("records: %s\n", s->spec);
    else
        printf("records: the built-in synthetic suite\n");
    if (s->start_large)
        printf("with --start-large: each record and its @peak, +step and @peak-2s variants, "
               "which start large\n");
    printf("%zu %srecords (mean %.0f samples) x %zu Table 3 cases%s x %zu levels (0.05-1.0 g) "
           "= %zu analyses, %zu never slip\n",
           s->nrec, s->synthetic ? "synthetic " : "", npts, ncases,
           s->law == ISW_LAW_VAR ? " (variable law, Vd 0.001-0.003)" : "", nlevels, s->nan, still);
    printf("reference %s (%s%s): %.2f ns/step, %.0f steps/analysis, %.3g ms/analysis\n", ref->name,
           path_name(ref), ref->independent ? ", shares no code with the kernel" : " path",
           ref->steps > 0 ? 1e9 * ref->seconds / ref->steps : 0.0, ref->steps / na,
           1e3 * ref->seconds / na);
    printf("errors against the reference: peaks relative to max(|ref|, %g m/s^2 | %g m), "
           "p99 = nearest-rank 99th percentile;\nDS = share of analyses in a different Table 2 "
           "damage state; MODEL.md = all within %g %% (peaks) and %g mm (residual)\n\n",
           ao->acc_floor_mps2, ao->disp_floor_m, 100 * ao->tol_peak_rel, 1e3 * ao->tol_resid_m);
    printf("%-10s %-7s %8s %9s %8s | %9s %9s | %9s %9s | %9s %9s | %6s %6s %6s %6s | %s\n", "", "",
           "", "steps/", "ms/", "acc %", "acc %", "disp %", "disp %", "resid mm", "resid mm",
           "DS %", "DS %", "DS %", "DS %", "MODEL");
    printf("%-10s %-7s %8s %9s %8s | %9s %9s | %9s %9s | %9s %9s | %6s %6s %6s %6s | %s\n",
           "candidate", "path", "ns/step", "analysis", "analysis", "max", "p99", "max", "p99",
           "max", "p99", isw_measure_key(ISW_MEASURE_ACC), isw_measure_key(ISW_MEASURE_DISP),
           isw_measure_key(ISW_MEASURE_RESID), "any", "met");
    for (size_t k = 0; k < nc; k++) {
        const candidate *x = &c[k];
        const isw_acc_summary *u = &x->sum;
        double cmp = u->compared > 0 ? (double)u->compared : 1.0;
        printf("%-10s %-7s %8.2f %9.0f %8.3g | %9.3g %9.3g | %9.3g %9.3g | %9.3g %9.3g | "
               "%6.2f %6.2f %6.2f %6.2f | %s\n",
               x->name, path_name(x), x->steps > 0 ? 1e9 * x->seconds / x->steps : 0.0,
               x->steps / na, 1e3 * x->seconds / na, 100 * u->acc_rel.max, 100 * u->acc_rel.q,
               100 * u->disp_rel.max, 100 * u->disp_rel.q, 1e3 * u->resid_abs_m.max,
               1e3 * u->resid_abs_m.q, 100.0 * (double)u->ds_diff_acc / cmp,
               100.0 * (double)u->ds_diff_disp / cmp, 100.0 * (double)u->ds_diff_resid / cmp,
               100.0 * (double)u->ds_diff_any / cmp, u->meets ? "yes" : "no");
    }
    for (size_t k = 0; k < nc; k++) {
        const isw_acc_summary *u = &c[k].sum;
        if (u->failed_ref || u->failed_new || u->unsettled)
            printf("%s: %zu analyses failed in the reference (excluded), %zu failed only in "
                   "the candidate, %zu unsettled\n",
                   c[k].name, u->failed_ref, u->failed_new, u->unsettled);
    }
    printf("\nworst analyses:\n");
    for (size_t k = 0; k < nc; k++) {
        const isw_acc_summary *u = &c[k].sum;
        if (u->compared == 0) continue;
        printf("%s\n", c[k].name);
        text_where(s, "peak acc", &u->acc_rel, 100, "%");
        text_where(s, "peak disp", &u->disp_rel, 100, "%");
        text_where(s, isw_measure_name(ISW_MEASURE_RESID), &u->resid_abs_m, 1e3, "mm");
    }
}

int isw_cmd_accuracy(int argc, char **argv)
{
    static const struct option opts[] = {{"help", no_argument, NULL, 'h'},
                                         {"records", required_argument, NULL, 'r'},
                                         {"synthetic", no_argument, NULL, 'S'},
                                         {"count", required_argument, NULL, 'n'},
                                         {"records-max", required_argument, NULL, 'R'},
                                         {"cases", required_argument, NULL, 'c'},
                                         {"levels", required_argument, NULL, 'l'},
                                         {"ref-substeps", required_argument, NULL, 'f'},
                                         {"reference", required_argument, NULL, 'F'},
                                         {"candidates", required_argument, NULL, 'C'},
                                         {"seed", required_argument, NULL, 's'},
                                         {"json", no_argument, NULL, 'j'},
                                         {"law", required_argument, NULL, 'L'},
                                         {"start-large", no_argument, NULL, 'P'},
                                         {NULL, 0, NULL, 0}};
    const char *cmd = "accuracy", *spec = NULL, *list = NULL;
    long count = 4, maxrec = 0, ncases = 16, nlevels = 4, refsub = 64, seed = 1;
    int json = 0, synthetic = 0, independent = 0, law = ISW_LAW_CONST, start_large = 0, c;
    struct {
        long *v;
        long lo, hi;
        const char *name;
    } lim[] = {{&count, 1, 100, "count"},          {&maxrec, 1, 100000, "records-max"},
               {&ncases, 1, 7920, "cases"},        {&nlevels, 1, 100, "levels"},
               {&refsub, 1, 4096, "ref-substeps"}, {&seed, 0, 2147483647L, "seed"}};
    while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        int which = -1;
        switch (c) {
        case 'h':
            help(stdout);
            return ISW_EXIT_OK;
        case 'r':
            spec = optarg;
            break;
        case 'S':
            synthetic = 1;
            break;
        case 'n':
            which = 0;
            break;
        case 'R':
            which = 1;
            break;
        case 'c':
            which = 2;
            break;
        case 'l':
            which = 3;
            break;
        case 'f':
            which = 4;
            break;
        case 's':
            which = 5;
            break;
        case 'C':
            list = optarg;
            break;
        case 'F':
            if (strcmp(optarg, "independent") == 0) {
                independent = 1;
            } else if (strcmp(optarg, "event") == 0) {
                independent = 0;
            } else {
                isw_cli_error(cmd, "--reference: '%s' is not 'event' or 'independent'", optarg);
                return ISW_EXIT_USAGE;
            }
            break;
        case 'j':
            json = 1;
            break;
        case 'P':
            start_large = 1;
            break;
        case 'L':
            if ((law = isw_law_parse(optarg)) < 0) {
                isw_cli_error(cmd, "--law: '%s' is not 'const' or 'variable'", optarg);
                return ISW_EXIT_USAGE;
            }
            break;
        default:
            help(stderr);
            return ISW_EXIT_USAGE;
        }
        if (which >= 0) {
            if (isw_cli_long(cmd, lim[which].name, optarg, lim[which].v) != 0)
                return ISW_EXIT_USAGE;
            if (*lim[which].v < lim[which].lo || *lim[which].v > lim[which].hi) {
                isw_cli_error(cmd, "--%s: need %ld to %ld", lim[which].name, lim[which].lo,
                              lim[which].hi);
                return ISW_EXIT_USAGE;
            }
        }
    }
    if (optind < argc) {
        isw_cli_error(cmd, "unexpected argument '%s'", argv[optind]);
        return ISW_EXIT_USAGE;
    }
    if (spec && synthetic) {
        isw_cli_error(cmd, "--records and --synthetic exclude each other");
        return ISW_EXIT_USAGE;
    }
    static candidate cands[MAX_CANDIDATES];
    size_t nc = 0;
    if (list) {
        if (parse_candidates(cmd, list, cands, &nc) != 0) return ISW_EXIT_USAGE;
    } else {
        for (size_t k = 0; k < NDEFAULT; k++)
            if (parse_candidate(cmd, default_candidates[k], &cands[nc++]) != 0)
                return ISW_EXIT_FAIL; /* a bad built-in line: fails in the script test */
    }
    candidate ref;
    memset(&ref, 0, sizeof ref);
    ref.o = isw_kopts_default();
    ref.o.substeps = (int)refsub;
    ref.independent = independent;
    if (independent)
        snprintf(ref.name, sizeof ref.name, "independent");
    else
        snprintf(ref.name, sizeof ref.name, "%s:%ld", isw_method_name(ref.o.method), refsub);

    struct stat sb;
    if (!spec && !synthetic) {
        if (stat(FEMA_DEFAULT, &sb) == 0)
            spec = FEMA_DEFAULT;
        else
            isw_cli_error(cmd, "note: %s is absent; using the built-in synthetic suite",
                          FEMA_DEFAULT);
    }
    sample s;
    memset(&s, 0, sizeof s);
    s.spec = spec;
    isw_err err = {0};
    isw_status st = load_records(spec, (size_t)count, (size_t)maxrec, &s, &err);
    if (st == ISW_OK && start_large) st = add_variants(&s, &err);
    if (st == ISW_OK)
        st = make_sample((size_t)ncases, (size_t)nlevels, (uint64_t)seed, law, &s, &err);
    size_t per_rec = (size_t)ncases * (size_t)nlevels;
    isw_iso *sets = NULL;
    double *sc = NULL;
    if (st == ISW_OK) {
        sets = isw_alloc(per_rec * sizeof *sets);
        sc = isw_alloc(per_rec * sizeof *sc);
        ref.res = isw_alloc(s.nan * sizeof *ref.res);
        if (!sets || !sc || !ref.res) st = isw_err_set(&err, ISW_ERR_NOMEM, "out of memory");
    }
    for (size_t k = 0; st == ISW_OK && k < nc; k++)
        if (!(cands[k].res = isw_alloc(s.nan * sizeof *cands[k].res)))
            st = isw_err_set(&err, ISW_ERR_NOMEM, "out of memory");
    if (st == ISW_OK) st = run_all(&s, &ref, cands, nc, sets, sc, &err);
    isw_acc_opts ao = isw_acc_opts_default();
    if (independent) { /* MODEL.md: "with an independent high-accuracy reference to within
                          0.5 % and 2 mm" */
        ao.tol_peak_rel = 5e-3;
        ao.tol_resid_m = 2e-3;
    }
    for (size_t k = 0; st == ISW_OK && k < nc; k++)
        st = isw_acc_compare(&ao, ref.res, cands[k].res, s.nan, &cands[k].sum, &err);
    if (st == ISW_OK) {
        double npts = 0;
        for (size_t r = 0; r < s.nrec; r++)
            npts += (double)s.recs[s.use[r]]->npts;
        npts /= (double)s.nrec;
        size_t still = 0;
        for (size_t i = 0; i < s.nan; i++)
            still += ref.res[i].peak_disp_m == 0.0;
        if (json)
            print_json(&s, &ref, cands, nc, &ao, npts, still, (size_t)ncases, (size_t)nlevels);
        else
            print_text(&s, &ref, cands, nc, &ao, npts, still, (size_t)ncases, (size_t)nlevels);
    } else {
        isw_cli_error(cmd, "%s", err.msg);
    }
    for (size_t k = 0; k < nc; k++)
        isw_free(cands[k].res);
    isw_free(ref.res);
    isw_free(sets);
    isw_free(sc);
    sample_free(&s);
    return isw_cli_exit_for(st);
}
