/* cmd_accuracy.c - `isosweep accuracy`: the integrators' accuracy/cost table, so the integrator
 * is chosen by measurement. The sample, the runs and the comparison are study.h's; this file
 * parses the options and prints the table or JSON. MODEL.md's tolerances follow the reference:
 * 0.1 % / 1 mm against the 16x finer run, 0.5 % / 2 mm against the independent one. */
#include <getopt.h>
#include <math.h>
#include <string.h>
#include <sys/stat.h>

#include "cli.h"
#include "isosweep/study.h"

#ifndef ISW_SHARED_DIR_DEFAULT
#define ISW_SHARED_DIR_DEFAULT "../shared"
#endif
#define FEMA_DEFAULT ISW_SHARED_DIR_DEFAULT "/ground-motions/fema-p695-far-field"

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

static void json_num(double v)
{
    if (isfinite(v))
        printf("%.6g", v);
    else
        printf("null");
}

/* 1 when parameter i enters law l: mu0 where the law uses it, a law's parameter for its own
 * law only, the mass not at all (the sample's is fixed). */
static int param_shown(int i, int l)
{
    if (i == ISW_ISO_mass_t) return 0;
    if (i == ISW_ISO_mu0) return isw_law_uses_mu0(l);
    for (int k = 0; k < ISW_NLAWS; k++)
        if (i == isw_iso_param_find(isw_law_param(k))) return k == l;
    return 1;
}

static void json_where(const isw_study *s, const char *key, const isw_acc_stat *st, int last)
{
    const isw_study_analysis *a = &s->an[st->worst];
    printf("\"%s\": {\"err\": ", key);
    json_num(st->max);
    printf(", \"record\": ");
    isw_cli_json_string(stdout, isw_study_record(s, st->worst)->name);
    for (int i = 0; i < ISW_NISO_PARAMS; i++) /* a parameter its law ignores is 0 */
        if (i != ISW_ISO_mass_t)
            printf(", \"%s\": %g", isw_iso_param_key(i), isw_iso_param_get(&a->iso, i));
    printf(", \"level_g\": %g}%s", a->level_g, last ? "" : ", ");
}

static void text_where(const isw_study *s, const char *what, const isw_acc_stat *st, double mult,
                       const char *unit)
{
    const isw_study_analysis *a = &s->an[st->worst];
    printf("  %-10s %10.3g %-3s %s", what, st->max * mult, unit,
           isw_study_record(s, st->worst)->name);
    for (int i = 0; i < ISW_NISO_PARAMS; i++)
        if (param_shown(i, a->iso.law))
            printf(" %s=%g", isw_iso_param_key(i), isw_iso_param_get(&a->iso, i));
    printf(" at %.2f g\n", a->level_g);
}

static void print_json(const isw_study *s, const isw_study_candidate *ref,
                       const isw_study_candidate *c, size_t nc, size_t ncases, size_t nlevels)
{
    double na = (double)s->nan, npts = s->mean_npts;
    size_t still = s->never_slip;
    const isw_acc_opts *ao = &s->ao;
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
           ref->independent ? 0 : ref->o.substeps, isw_study_path_name(ref),
           ref->steps > 0 ? 1e9 * ref->seconds / ref->steps : 0.0, ref->seconds / na,
           ref->steps / na);
    for (size_t k = 0; k < nc; k++) {
        const isw_study_candidate *x = &c[k];
        const isw_acc_summary *u = &x->sum;
        double cmp = u->compared > 0 ? (double)u->compared : 1.0;
        printf("%s{\"name\": ", k ? ", " : "");
        isw_cli_json_string(stdout, x->name);
        printf(", \"method\": \"%s\", \"substeps\": %d, \"path\": \"%s\", \"ns_per_step\": "
               "%.4g, \"s_per_analysis\": %.4g, \"steps_per_analysis\": %.1f, "
               "\"compared\": %zu, \"failed_ref\": %zu, \"failed_new\": %zu, "
               "\"unsettled\": %zu, ",
               isw_method_name(x->o.method), x->o.substeps, isw_study_path_name(x),
               x->steps > 0 ? 1e9 * x->seconds / x->steps : 0.0, x->seconds / na, x->steps / na,
               u->compared, u->failed_ref, u->failed_new, u->unsettled);
        for (int m = 0; m < ISW_NMEASURES; m++) {
            const isw_acc_stat *e = isw_acc_summary_stat(u, m);
            const char *key = isw_measure_key(m), *kind = isw_acc_relative(m) ? "rel" : "abs",
                       *unit = isw_acc_relative(m) ? "" : "_m";
            printf("%s\"%s_%s_max%s\": ", m ? ", " : "", key, kind, unit);
            json_num(e->max);
            printf(", \"%s_%s_p99%s\": ", key, kind, unit);
            json_num(e->q);
        }
        printf(", \"ds_diff_frac\": {");
        for (int m = 0; m < ISW_NMEASURES; m++)
            printf("\"%s\": %.6g, ", isw_measure_key(m),
                   (double)isw_acc_summary_ds_diff(u, m) / cmp);
        printf("\"any\": %.6g}, \"meets_model\": %s, \"worst\": {", (double)u->ds_diff_any / cmp,
               u->meets ? "true" : "false");
        for (int m = 0; u->compared > 0 && m < ISW_NMEASURES; m++)
            json_where(s, isw_measure_key(m), isw_acc_summary_stat(u, m), m == ISW_NMEASURES - 1);
        printf("}}");
    }
    printf("]}\n");
}

/* The table's two header lines: cost, then per measure its error's max and p99 (% for a
 * relative error, mm for an absolute one), the damage-state differences, MODEL.md's verdict. */
static void table_head(void)
{
    printf("%-10s %-7s %8s %9s %8s |", "", "", "", "steps/", "ms/");
    for (int m = 0; m < ISW_NMEASURES; m++) {
        char h[32];
        snprintf(h, sizeof h, "%s %s", isw_measure_key(m), isw_acc_relative(m) ? "%" : "mm");
        printf(" %9s %9s |", h, h);
    }
    for (int m = 0; m <= ISW_NMEASURES; m++)
        printf(" %6s", "DS %");
    printf(" | %s\n%-10s %-7s %8s %9s %8s |", "MODEL", "candidate", "path", "ns/step", "analysis",
           "analysis");
    for (int m = 0; m < ISW_NMEASURES; m++)
        printf(" %9s %9s |", "max", "p99");
    for (int m = 0; m < ISW_NMEASURES; m++)
        printf(" %6s", isw_measure_key(m));
    printf(" %6s | %s\n", "any", "met");
}

static void table_row(const isw_study_candidate *x, double na)
{
    const isw_acc_summary *u = &x->sum;
    double cmp = u->compared > 0 ? (double)u->compared : 1.0;
    printf("%-10s %-7s %8.2f %9.0f %8.3g |", x->name, isw_study_path_name(x),
           x->steps > 0 ? 1e9 * x->seconds / x->steps : 0.0, x->steps / na, 1e3 * x->seconds / na);
    for (int m = 0; m < ISW_NMEASURES; m++) {
        const isw_acc_stat *e = isw_acc_summary_stat(u, m);
        double mult = isw_acc_relative(m) ? 100 : 1e3;
        printf(" %9.3g %9.3g |", mult * e->max, mult * e->q);
    }
    for (int m = 0; m < ISW_NMEASURES; m++)
        printf(" %6.2f", 100.0 * (double)isw_acc_summary_ds_diff(u, m) / cmp);
    printf(" %6.2f | %s\n", 100.0 * (double)u->ds_diff_any / cmp, u->meets ? "yes" : "no");
}

static void print_text(const isw_study *s, const isw_study_candidate *ref,
                       const isw_study_candidate *c, size_t nc, size_t ncases, size_t nlevels)
{
    double na = (double)s->nan, npts = s->mean_npts;
    size_t still = s->never_slip;
    const isw_acc_opts *ao = &s->ao;
    if (s->spec)
        printf("records: %s\n", s->spec);
    else
        printf("records: the built-in synthetic suite\n");
    if (s->start_large)
        printf("with --start-large: each record and its @peak, +step and @peak-2s variants, "
               "which start large\n");
    printf("%zu %srecords (mean %.0f samples) x %zu Table 3 cases%s x %zu levels (0.05-1.0 g) "
           "= %zu analyses, %zu never slip\n",
           s->nrec, s->synthetic ? "synthetic " : "", npts, ncases, s->law_text, nlevels, s->nan,
           still);
    printf("reference %s (%s%s): %.2f ns/step, %.0f steps/analysis, %.3g ms/analysis\n", ref->name,
           isw_study_path_name(ref),
           ref->independent ? ", shares no code with the kernel" : " path",
           ref->steps > 0 ? 1e9 * ref->seconds / ref->steps : 0.0, ref->steps / na,
           1e3 * ref->seconds / na);
    printf("errors against the reference: peaks relative to max(|ref|, %g m/s^2 | %g m), "
           "p99 = nearest-rank 99th percentile;\nDS = share of analyses in a different Table 2 "
           "damage state; MODEL.md = all within %g %% (peaks) and %g mm (residual)\n\n",
           ao->acc_floor_mps2, ao->disp_floor_m, 100 * ao->tol_peak_rel, 1e3 * ao->tol_resid_m);
    table_head();
    for (size_t k = 0; k < nc; k++)
        table_row(&c[k], na);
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
        for (int m = 0; m < ISW_NMEASURES; m++) {
            char what[32];
            int rel = isw_acc_relative(m);
            snprintf(what, sizeof what, rel ? "peak %s" : "%s",
                     rel ? isw_measure_key(m) : isw_measure_name(m));
            text_where(s, what, isw_acc_summary_stat(u, m), rel ? 100 : 1e3, rel ? "%" : "mm");
        }
    }
}

typedef struct acc_args {
    const char *spec, *list;
    long count, maxrec, ncases, nlevels, refsub, seed;
    int json, synthetic, independent, law, start_large;
} acc_args;

/* One option into *a (name: the long option's); -1 to go on, else the exit code. */
static int parse_opt(int c, const char *name, acc_args *a)
{
    const char *cmd = "accuracy";
    const struct {
        long *v;
        long lo, hi;
        const char *name;
    } lim[] = {{&a->count, 1, 100, "count"},          {&a->maxrec, 1, 100000, "records-max"},
               {&a->ncases, 1, 7920, "cases"},        {&a->nlevels, 1, 100, "levels"},
               {&a->refsub, 1, 4096, "ref-substeps"}, {&a->seed, 0, 2147483647L, "seed"}};
    for (size_t k = 0; name && k < sizeof lim / sizeof lim[0]; k++) {
        if (strcmp(name, lim[k].name) != 0) continue;
        if (isw_cli_long(cmd, lim[k].name, optarg, lim[k].v) != 0) return ISW_EXIT_USAGE;
        if (*lim[k].v < lim[k].lo || *lim[k].v > lim[k].hi) {
            isw_cli_error(cmd, "--%s: need %ld to %ld", lim[k].name, lim[k].lo, lim[k].hi);
            return ISW_EXIT_USAGE;
        }
        return -1;
    }
    switch (c) {
    case 'h':
        help(stdout);
        return ISW_EXIT_OK;
    case 'r':
        a->spec = optarg;
        return -1;
    case 'S':
        a->synthetic = 1;
        return -1;
    case 'C':
        a->list = optarg;
        return -1;
    case 'F':
        if (strcmp(optarg, "independent") != 0 && strcmp(optarg, "event") != 0) {
            isw_cli_error(cmd, "--reference: '%s' is not 'event' or 'independent'", optarg);
            return ISW_EXIT_USAGE;
        }
        a->independent = strcmp(optarg, "independent") == 0;
        return -1;
    case 'j':
        a->json = 1;
        return -1;
    case 'P':
        a->start_large = 1;
        return -1;
    case 'L':
        if ((a->law = isw_law_parse(optarg)) < 0) {
            isw_cli_error(cmd, "--law: '%s' is not 'const' or 'variable'", optarg);
            return ISW_EXIT_USAGE;
        }
        return -1;
    default:
        help(stderr);
        return ISW_EXIT_USAGE;
    }
}

/* The options into *a; -1 to go on, else the exit code. */
static int parse_args(int argc, char **argv, acc_args *a)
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
    int c, li = -1, rc;
    while ((c = getopt_long(argc, argv, "h", opts, &li)) != -1) {
        rc = parse_opt(c, c != '?' && c != 'h' && li >= 0 ? opts[li].name : NULL, a);
        if (rc >= 0) return rc;
        li = -1;
    }
    if (optind < argc) {
        isw_cli_error("accuracy", "unexpected argument '%s'", argv[optind]);
        return ISW_EXIT_USAGE;
    }
    if (a->spec && a->synthetic) {
        isw_cli_error("accuracy", "--records and --synthetic exclude each other");
        return ISW_EXIT_USAGE;
    }
    return -1;
}

int isw_cmd_accuracy(int argc, char **argv)
{
    const char *cmd = "accuracy";
    acc_args a = {
        .count = 4, .ncases = 16, .nlevels = 4, .refsub = 64, .seed = 1, .law = ISW_LAW_CONST};
    int rc = parse_args(argc, argv, &a);
    if (rc >= 0) return rc;
    static isw_study_candidate cands[ISW_STUDY_MAX_CANDIDATES];
    size_t nc = 0;
    isw_err err = {0};
    if (isw_study_candidates(a.list, cands, &nc, &err) != ISW_OK) {
        isw_cli_error(cmd, "%s", err.msg);
        return a.list ? ISW_EXIT_USAGE : ISW_EXIT_FAIL; /* a bad built-in line fails the test */
    }
    isw_study_candidate ref;
    isw_study_reference(a.independent, (int)a.refsub, &ref);
    struct stat sb;
    if (!a.spec && !a.synthetic) {
        if (stat(FEMA_DEFAULT, &sb) == 0)
            a.spec = FEMA_DEFAULT;
        else
            isw_cli_error(cmd, "note: %s is absent; using the built-in synthetic suite",
                          FEMA_DEFAULT);
    }
    isw_study_opts so = {a.spec,           (size_t)a.count,   (size_t)a.maxrec, a.start_large,
                         (size_t)a.ncases, (size_t)a.nlevels, (uint64_t)a.seed, a.law};
    isw_study s;
    isw_status st = isw_study_run(&so, &ref, cands, nc, &s, &err);
    if (st == ISW_OK && a.json)
        print_json(&s, &ref, cands, nc, so.ncases, so.nlevels);
    else if (st == ISW_OK)
        print_text(&s, &ref, cands, nc, so.ncases, so.nlevels);
    else
        isw_cli_error(cmd, "%s", err.msg);
    isw_study_free(&s, &ref, cands, nc);
    return isw_cli_exit_for(st);
}
