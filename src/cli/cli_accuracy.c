/* cli_accuracy.c - see cli_accuracy.h. Every measure of schema.h's table is printed; a relative
 * error in %, an absolute one in thousandths of its unit (mm for m). */
#include "cli_accuracy.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"

/* The unit of measure m as a JSON key's tail: prefix, then its letters and digits with '/' as
 * 'p' ("m/s^2" -> "mps2"). */
static char *unit_id(int m, const char *prefix, char *buf, size_t len)
{
    size_t n = (size_t)snprintf(buf, len, "%s", prefix);
    for (const char *u = isw_measure_unit(m); *u && n + 1 < len; u++)
        if (*u == '/')
            buf[n++] = 'p';
        else if (*u != '^')
            buf[n++] = *u;
    buf[n < len ? n : len - 1] = '\0';
    return buf;
}

/* How measure m's error is printed: "%" (relative, x 100) or the unit's thousandth (x 1e3). */
static const char *err_unit(int m, char *buf, size_t len)
{
    if (isw_acc_relative(m)) return "%";
    snprintf(buf, len, "m%s", isw_measure_unit(m));
    return buf;
}

/* The JSON floors of the relative measures and tolerances ("peak_rel" for every relative error,
 * one per absolute measure), from inside "floors": { on. */
static void json_limits(const isw_acc_opts *ao)
{
    char key[32], id[48];
    for (int m = 0, n = 0; m < ISW_NMEASURES; m++) {
        snprintf(key, sizeof key, "%s_", isw_measure_key(m));
        if (isw_acc_relative(m))
            printf("%s\"%s\": %g", n++ ? ", " : "", unit_id(m, key, id, sizeof id), ao->floor[m]);
    }
    printf("}, \"tolerances\": {\"peak_rel\": %g", ao->tol_rel);
    for (int m = 0; m < ISW_NMEASURES; m++) {
        snprintf(key, sizeof key, "%s_", isw_measure_key(m));
        if (!isw_acc_relative(m))
            printf(", \"%s\": %g", unit_id(m, key, id, sizeof id), ao->tol_abs[m]);
    }
    printf("}");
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
    isw_json_string(stdout, isw_study_record(s, st->worst)->name);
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

void isw_cli_acc_json(const isw_study *s, const isw_study_candidate *ref,
                      const isw_study_candidate *c, size_t nc, size_t ncases, size_t nlevels)
{
    double na = (double)s->nan, npts = s->mean_npts;
    size_t still = s->never_slip;
    const isw_acc_opts *ao = &s->ao;
    printf("{\"records_spec\": ");
    if (s->spec)
        isw_json_string(stdout, s->spec);
    else
        printf("null");
    printf(", \"start_large\": %s", s->start_large ? "true" : "false");
    printf(", \"records\": %zu, \"synthetic\": %s, \"mean_npts\": %.1f, \"analyses\": %zu, "
           "\"law\": \"%s\", \"cases_per_record\": %zu, \"levels_per_case\": %zu, \"never_slip\": "
           "%zu, "
           "\"floors\": {",
           s->nrec, s->synthetic ? "true" : "false", npts, s->nan, isw_law_key(s->law), ncases,
           nlevels, still);
    json_limits(ao);
    printf(", \"quantile\": %g, ", ao->quantile);
    printf("\"reference\": {\"name\": ");
    isw_json_string(stdout, ref->name);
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
        isw_json_string(stdout, x->name);
        printf(", \"method\": \"%s\", \"substeps\": %d, \"path\": \"%s\", \"ns_per_step\": "
               "%.4g, \"s_per_analysis\": %.4g, \"steps_per_analysis\": %.1f, "
               "\"compared\": %zu, \"failed_ref\": %zu, \"failed_new\": %zu, "
               "\"unsettled\": %zu, ",
               isw_method_name(x->o.method), x->o.substeps, isw_study_path_name(x),
               x->steps > 0 ? 1e9 * x->seconds / x->steps : 0.0, x->seconds / na, x->steps / na,
               u->compared, u->failed_ref, u->failed_new, u->unsettled);
        for (int m = 0; m < ISW_NMEASURES; m++) {
            const isw_acc_stat *e = &u->err[m];
            const char *key = isw_measure_key(m), *kind = isw_acc_relative(m) ? "rel" : "abs";
            char unit[16] = "";
            if (!isw_acc_relative(m)) unit_id(m, "_", unit, sizeof unit);
            printf("%s\"%s_%s_max%s\": ", m ? ", " : "", key, kind, unit);
            json_num(e->max);
            printf(", \"%s_%s_p99%s\": ", key, kind, unit);
            json_num(e->q);
        }
        printf(", \"ds_diff_frac\": {");
        for (int m = 0; m < ISW_NMEASURES; m++)
            printf("\"%s\": %.6g, ", isw_measure_key(m), (double)u->ds_diff[m] / cmp);
        printf("\"any\": %.6g}, \"meets_model\": %s, \"worst\": {", (double)u->ds_diff_any / cmp,
               u->meets ? "true" : "false");
        for (int m = 0; u->compared > 0 && m < ISW_NMEASURES; m++)
            json_where(s, isw_measure_key(m), &u->err[m], m == ISW_NMEASURES - 1);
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
        char unit[16];
        snprintf(h, sizeof h, "%s %s", isw_measure_key(m), err_unit(m, unit, sizeof unit));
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
        const isw_acc_stat *e = &u->err[m];
        double mult = isw_acc_relative(m) ? 100 : 1e3;
        printf(" %9.3g %9.3g |", mult * e->max, mult * e->q);
    }
    for (int m = 0; m < ISW_NMEASURES; m++)
        printf(" %6.2f", 100.0 * (double)u->ds_diff[m] / cmp);
    printf(" %6.2f | %s\n", 100.0 * (double)u->ds_diff_any / cmp, u->meets ? "yes" : "no");
}

void isw_cli_acc_text(const isw_study *s, const isw_study_candidate *ref,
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
    printf("errors against the reference: peaks relative to max(|ref|, ");
    for (int m = 0, n = 0; m < ISW_NMEASURES; m++)
        if (isw_acc_relative(m))
            printf("%s%g %s", n++ ? " | " : "", ao->floor[m], isw_measure_unit(m));
    printf("), p99 = nearest-rank 99th percentile;\nDS = share of analyses in a different Table 2 "
           "damage state; MODEL.md = all within %g %% (peaks)",
           100 * ao->tol_rel);
    for (int m = 0; m < ISW_NMEASURES; m++)
        if (!isw_acc_relative(m))
            printf(" and %g m%s (%s)", 1e3 * ao->tol_abs[m], isw_measure_unit(m),
                   isw_measure_name(m));
    printf("\n\n");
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
            char unit[16];
            int rel = isw_acc_relative(m);
            snprintf(what, sizeof what, rel ? "peak %s" : "%s",
                     rel ? isw_measure_key(m) : isw_measure_name(m));
            text_where(s, what, &u->err[m], rel ? 100 : 1e3, err_unit(m, unit, sizeof unit));
        }
    }
}

void isw_cli_acc_help_measures(FILE *fp)
{
    isw_acc_opts ev = isw_acc_opts_default(), ind = isw_acc_opts_independent();
    for (int m = 0; m < ISW_NMEASURES; m++) {
        char u[16];
        const char *unit = isw_measure_unit(m), *eu = err_unit(m, u, sizeof u);
        double mult = isw_acc_relative(m) ? 100 : 1e3;
        fprintf(fp, "  %-13s ", isw_measure_name(m));
        if (isw_acc_relative(m))
            fprintf(fp, "peak, relative, floor %g %s", ev.floor[m], unit);
        else
            fprintf(fp, "absolute, in %s", eu);
        fprintf(fp, "; within %g %s / %g %s\n", mult * isw_acc_tol(&ev, m), eu,
                mult * isw_acc_tol(&ind, m), eu);
    }
}
