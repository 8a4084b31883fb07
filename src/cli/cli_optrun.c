/* cli_optrun.c - the work of `isosweep optimize` as the commands show it (optimize_impl.h):
 * the options of one ranking into optimize.h's call, and its results as text, HTML (report's
 * page), JSON and CSV. Shared by optimize and report. */
#include <math.h>
#include <string.h>

#include "cli.h"
#include "isosweep/optimize.h"
#include "optimize_impl.h"

void isw_optrun_init(isw_optrun *o)
{
    memset(o, 0, sizeof *o);
    isw_opt_spec_init(&o->spec);
    o->pga_g = NAN;
    o->hazard_lo_g = o->hazard_hi_g = NAN;
    o->top = 10;
}

/* Text into out, HTML-escaped when html. */
static void put(FILE *out, int html, const char *t)
{
    for (; *t; t++) {
        if (html && (*t == '<' || *t == '>' || *t == '&'))
            fputs(*t == '<' ? "&lt;" : *t == '>' ? "&gt;" : "&amp;", out);
        else
            fputc(*t, out);
    }
}

static void spec_line(const isw_opt_spec *s, FILE *out, int html)
{
    char t[32], line[2048];
    size_t n = 0;
    n += (size_t)snprintf(line + n, sizeof line - n, "objective (%s): minimise ", s->name);
    for (size_t i = 0; i < s->nterms && n < sizeof line; i++) {
        isw_opt_term_str(&s->term[i], t, sizeof t);
        n += (size_t)snprintf(line + n, sizeof line - n, "%s%g*%s", i ? " + " : "",
                              s->term[i].weight, t);
    }
    if (s->ncons && n < sizeof line) {
        n += (size_t)snprintf(line + n, sizeof line - n, "; subject to ");
        for (size_t i = 0; i < s->ncons && n < sizeof line; i++)
            n += (size_t)snprintf(line + n, sizeof line - n, "%s%s", i ? ", " : "", s->con[i].text);
    } else if (n < sizeof line) {
        snprintf(line + n, sizeof line - n, "; no constraints");
    }
    put(out, html, line);
    fputc('\n', out);
}

/* The isw_iso field of each case parameter (ISW_ISO_PARAM_LIST), for the CSV's column names:
 * the key with the field's unit suffix (K_kn_m, mu0). */
static const char *const param_field[ISW_NISO_PARAMS] = {
#define ISW_X_(key, field, ...) #field,
    ISW_ISO_PARAM_LIST(ISW_X_)
#undef ISW_X_
};

static void csv_header(FILE *fp)
{
    fprintf(fp, "rank,case,grid,law");
    for (int i = 0; i < ISW_NISO_PARAMS; i++) {
        const char *suffix = strchr(param_field[i], '_');
        fprintf(fp, ",%s%s", isw_iso_param_key(i), suffix ? suffix : "");
    }
    fprintf(fp, ",objective,feasible,pareto");
    for (int m = 0; m < ISW_NMEASURES; m++)
        for (int k = 0; k < ISW_NDS; k++)
            fprintf(fp, ",P_%s_%s", isw_measure_key(m), isw_ds_name(k));
    for (int m = 0; m < ISW_NMEASURES; m++)
        fprintf(fp, ",mean_%s", isw_measure_key(m));
    fprintf(fp, "\n");
}

static void csv_row(FILE *fp, long rank, const isw_cube *cu, size_t c, double obj, int feas,
                    int par, const double *p12)
{
    const isw_iso *q = &cu->cases[c];
    if (rank > 0) fprintf(fp, "%ld", rank);
    fprintf(fp, ",%zu,%s,%s", c, cu->case_grid ? cu->case_grid[c] : "", isw_law_key(q->law));
    for (int i = 0; i < ISW_NISO_PARAMS; i++)
        fprintf(fp, ",%.10g", isw_iso_param_get(q, i));
    fprintf(fp, ",%.10g,%d,%d", obj, feas, par);
    for (int j = 0; j < ISW_OPT_NP; j++)
        fprintf(fp, ",%.10g", p12[j]);
    for (int m = 0; m < ISW_NMEASURES; m++) {
        isw_opt_term t = {m, ISW_OPT_MEAN, 1.0};
        fprintf(fp, ",%.10g", isw_opt_term_value(&t, p12));
    }
    fprintf(fp, "\n");
}

/* The columns printed after the parameters: J, then each distinct term of the objective and
 * of the constraints, then the Pareto criteria. */
typedef struct cols {
    isw_opt_term t[ISW_OPT_MAX_TERMS + ISW_OPT_MAX_CONS + ISW_NMEASURES];
    size_t n;
} cols;

static void add_col(cols *c, const isw_opt_term *t)
{
    for (size_t i = 0; i < c->n; i++)
        if (c->t[i].measure == t->measure && c->t[i].ds == t->ds) return;
    c->t[c->n++] = *t;
}

static cols make_cols(const isw_opt_spec *s, const isw_opt_term crit[ISW_NMEASURES])
{
    cols cl = {.n = 0};
    for (size_t i = 0; i < s->nterms; i++)
        add_col(&cl, &s->term[i]);
    for (size_t i = 0; i < s->ncons; i++)
        add_col(&cl, &s->con[i].term);
    for (int m = 0; m < ISW_NMEASURES; m++)
        add_col(&cl, &crit[m]);
    return cl;
}

/* A table's head: FIRST, case, law, every case parameter (ISW_ISO_PARAM_LIST; in HTML with its
 * unit), J and the columns' terms. */
static void table_head(FILE *out, const cols *cl, int html, const char *first)
{
    char t[32];
    if (html) {
        fprintf(out, "<table>\n<tr><th>%s</th><th>case</th><th>law</th>", first);
        for (int i = 0; i < ISW_NISO_PARAMS; i++) {
            const char *u = isw_iso_param_unit(i);
            fprintf(out, "<th>%s%s%s</th>", isw_iso_param_key(i), strcmp(u, "1") ? " " : "",
                    strcmp(u, "1") ? u : "");
        }
        fputs("<th>J</th>", out);
    } else {
        fprintf(out, "%5s %6s %-8s", first, "case", "law");
        for (int i = 0; i < ISW_NISO_PARAMS; i++)
            fprintf(out, " %6s", isw_iso_param_key(i));
        fprintf(out, " %8s", "J");
    }
    for (size_t i = 0; i < cl->n; i++) {
        isw_opt_term_str(&cl->t[i], t, sizeof t);
        if (html) {
            fputs("<th>", out);
            put(out, 1, t);
            fputs("</th>", out);
        } else {
            fprintf(out, " %13s", t);
        }
    }
    fputs(html ? "</tr>\n" : "\n", out);
}

/* One ranking row's cells, as text columns or as an HTML table row: one format per cell kind. */
typedef struct row_format {
    const char *head, *param, *obj, *term, *end;
} row_format;
static const row_format row_fmt[2] = {{"%5ld %6zu %-8s", " %6g", " %8.4f", " %12.1f%%", "\n"},
                                      {"<tr><td>%ld</td><td>%zu</td><td>%s</td>", "<td>%g</td>",
                                       "<td>%.4f</td>", "<td>%.1f%%</td>", "</tr>\n"}};

static void table_row(FILE *out, const cols *cl, int html, long rank, const isw_cube *cu, size_t c,
                      double obj, const double *p12)
{
    const isw_iso *q = &cu->cases[c];
    const row_format *f = &row_fmt[html != 0];
    fprintf(out, f->head, rank, c, isw_law_key(q->law));
    for (int i = 0; i < ISW_NISO_PARAMS; i++)
        fprintf(out, f->param, isw_iso_param_get(q, i));
    fprintf(out, f->obj, obj);
    for (size_t i = 0; i < cl->n; i++)
        fprintf(out, f->term, 100.0 * isw_opt_term_value(&cl->t[i], p12));
    fputs(f->end, out);
}

/* Every selected case (ranked first, then the infeasible) or only the Pareto set, as CSV. */
static int write_csv(const char *cmd, const char *path, const isw_cube *cu,
                     const isw_optimize_result *r, int pareto_only)
{
    FILE *fp = fopen(path, "w");
    if (!fp) {
        isw_cli_error(cmd, "%s: cannot write", path);
        return -1;
    }
    csv_header(fp);
    for (size_t i = 0; i < r->nfeasible; i++) {
        size_t c = r->order[i];
        if (!pareto_only || r->front[c])
            csv_row(fp, (long)i + 1, cu, c, r->obj[c], 1, r->front[c], r->p + c * ISW_OPT_NP);
    }
    if (!pareto_only)
        for (size_t c = 0; c < cu->ncases; c++)
            if (r->selected[c] && !r->feasible[c])
                csv_row(fp, 0, cu, c, r->obj[c], 0, 0, r->p + c * ISW_OPT_NP);
    if (fclose(fp) != 0) {
        isw_cli_error(cmd, "%s: write failed", path);
        return -1;
    }
    return 0;
}

int isw_optrun_parse_rank(const char *cmd, const char *arg, isw_optrun *o)
{
    if (strcmp(arg, "point") && strcmp(arg, "upper")) {
        isw_cli_error(cmd, "--rank '%s': not point or upper", arg);
        return -1;
    }
    o->rank_upper = arg[0] == 'u';
    return 0;
}

/* What the ranking used, appended to the header's probability text. */
static void rank_text(const isw_optrun *o, const isw_optimize_result *r, char *buf, size_t len)
{
    if (!o->rank_upper)
        snprintf(buf, len, "; ranked on the point values");
    else if (o->fitted)
        snprintf(buf, len,
                 "; ranked on upper %g%% confidence bounds (from the fits' theta and beta "
                 "bounds; %zu from Clopper-Pearson on the counts)",
                 100 * r->upper_level, r->upper_binom);
    else
        snprintf(buf, len, "; ranked on upper %g%% confidence bounds (Clopper-Pearson)",
                 100 * r->upper_level);
}

/* The JSON members "rank", ... that close the "probabilities" object. */
static void json_rank(FILE *out, const isw_optrun *o, const isw_optimize_result *r)
{
    fprintf(out, ", \"rank\": \"%s\"", o->rank_upper ? "upper" : "point");
    if (o->rank_upper)
        fprintf(out, ", \"upper_level\": %g, \"upper_binomial\": %zu", r->upper_level,
                r->upper_binom);
    fputs("},\n", out);
}

static void jnum(FILE *out, double v)
{
    if (isfinite(v))
        fprintf(out, "%.10g", v);
    else
        fputs("null", out);
}

/* One case as a JSON object: parameters, J, the values of the columns' terms. */
static void json_case(FILE *out, const cols *cl, long rank, const isw_cube *cu, size_t c,
                      const isw_optimize_result *r, double violation)
{
    const isw_iso *q = &cu->cases[c];
    const double *p12 = r->p + c * ISW_OPT_NP;
    char t[32];
    fprintf(out, "{\"rank\": %ld, \"case\": %zu, \"grid\": ", rank, c);
    isw_json_string(out, cu->case_grid ? cu->case_grid[c] : "");
    fprintf(out, ", \"law\": \"%s\"", isw_law_key(q->law));
    for (int i = 0; i < ISW_NISO_PARAMS; i++)
        fprintf(out, ", \"%s\": %.10g", isw_iso_param_key(i), isw_iso_param_get(q, i));
    fputs(", \"objective\": ", out);
    jnum(out, r->obj[c]);
    if (!isnan(violation)) {
        fputs(", \"violation\": ", out);
        jnum(out, violation);
    }
    for (size_t i = 0; i < cl->n; i++) {
        isw_opt_term_str(&cl->t[i], t, sizeof t);
        fprintf(out, ", \"%s\": ", t);
        jnum(out, isw_opt_term_value(&cl->t[i], p12));
    }
    fputc('}', out);
}

/* The JSON object's head: the cube, where the probabilities are, the objective and
 * constraints applied. */
static void json_head(FILE *out, const isw_optrun *o, const isw_cube *cu,
                      const isw_optimize_result *r)
{
    char t[32];
    fputs("{\"cube\": ", out);
    isw_json_string(out, o->cube_path);
    fprintf(out, ", \"cases\": %zu, \"selected\": %zu, \"records\": %zu,\n", r->ncases,
            r->nselected, cu->nrecords);
    fprintf(out, " \"probabilities\": {\"source\": \"%s\", \"pga_g\": ",
            o->fitted ? "fitted" : "empirical");
    if (r->lo_g == r->hi_g)
        fprintf(out, "%.10g, \"hazard_g\": null", r->lo_g);
    else
        fprintf(out, "null, \"hazard_g\": [%.10g, %.10g]", r->lo_g, r->hi_g);
    fprintf(out, ", \"levels\": %zu, \"empirical_fallbacks\": %zu", r->nlevels, r->nfallback);
    json_rank(out, o, r);
    fputs(" \"objective\": {\"name\": ", out);
    isw_json_string(out, o->spec.name);
    fputs(", \"preset\": ", out);
    if (o->preset)
        isw_json_string(out, o->preset);
    else
        fputs("null", out);
    fputs(", \"terms\": [", out);
    for (size_t i = 0; i < o->spec.nterms; i++) {
        isw_opt_term_str(&o->spec.term[i], t, sizeof t);
        fprintf(out, "%s{\"term\": \"%s\", \"weight\": %.10g}", i ? ", " : "", t,
                o->spec.term[i].weight);
    }
    fputs("]},\n \"constraints\": [", out);
    static const char *const opname[4] = {"<=", "<", ">=", ">"};
    for (size_t i = 0; i < o->spec.ncons; i++) {
        const isw_opt_constraint *k = &o->spec.con[i];
        isw_opt_term_str(&k->term, t, sizeof t);
        fprintf(out, "%s{\"text\": ", i ? ", " : "");
        isw_json_string(out, k->text);
        fprintf(out, ", \"term\": \"%s\", \"op\": \"%s\", \"bound\": %.10g}", t, opname[k->cmp],
                k->bound);
    }
}

static void print_json(FILE *out, const isw_optrun *o, const isw_cube *cu,
                       const isw_optimize_result *r, const cols *cl)
{
    json_head(out, o, cu, r);
    fprintf(out, "],\n \"feasible\": %zu, \"best\": ", r->nfeasible);
    if (r->nfeasible)
        fprintf(out, "%zu", r->order[0]);
    else
        fputs("null", out);
    fputs(",\n \"ranked\": [", out);
    for (size_t i = 0; i < r->nfeasible && (long)i < o->top; i++) {
        fputs(i ? ",\n  " : "\n  ", out);
        json_case(out, cl, (long)i + 1, cu, r->order[i], r, NAN);
    }
    fputs("],\n \"closest\": [", out);
    for (size_t i = 0; i < r->nclosest && (long)i < o->top; i++) {
        fputs(i ? ",\n  " : "\n  ", out);
        json_case(out, cl, (long)i + 1, cu, r->closest[i], r,
                  isw_opt_violation(&o->spec, r->p + r->closest[i] * ISW_OPT_NP));
    }
    fputs("],\n \"pareto_criteria\": [", out);
    for (int m = 0; m < ISW_NMEASURES; m++) {
        char t[32];
        isw_opt_term_str(&r->crit[m], t, sizeof t);
        fprintf(out, "%s\"%s\"", m ? ", " : "", t);
    }
    fputs("], \"pareto\": [", out);
    size_t shown = 0;
    for (size_t i = 0; i < r->nfeasible; i++)
        if (r->front[r->order[i]]) fprintf(out, "%s%zu", shown++ ? ", " : "", r->order[i]);
    fputs("]}\n", out);
}

/* Rows list[0..n) (at most max) as a table whose first column is FIRST (rank or #). */
static void print_table(FILE *out, const isw_optrun *o, const isw_cube *cu,
                        const isw_optimize_result *r, const cols *cl, const char *first,
                        const size_t *list, size_t n)
{
    table_head(out, cl, o->html, first);
    for (size_t i = 0; i < n && (long)i < o->top; i++)
        table_row(out, cl, o->html, (long)i + 1, cu, list[i], r->obj[list[i]],
                  r->p + list[i] * ISW_OPT_NP);
    if (o->html) fputs("</table>\n", out);
}

/* The header lines: the cube, where the probabilities are, the objective and constraints. */
static void text_head(FILE *out, const isw_optrun *o, const isw_cube *cu,
                      const isw_optimize_result *r, const char *pre, const char *post)
{
    char where_txt[320];
    const char *src = o->fitted ? "fitted" : "empirical";
    if (r->lo_g == r->hi_g)
        snprintf(where_txt, sizeof where_txt, "%s at %s %g g", src, isw_cube_level_name(cu),
                 r->lo_g);
    else
        snprintf(where_txt, sizeof where_txt, "%s, mean over the %zu levels in %g..%g g", src,
                 r->nlevels, r->lo_g, r->hi_g);
    size_t n = strlen(where_txt);
    rank_text(o, r, where_txt + n, sizeof where_txt - n);
    fputs(pre, out);
    put(out, o->html, o->cube_path);
    fprintf(out, ": %zu cases (%zu selected), %zu records; probabilities %s%s", r->ncases,
            r->nselected, cu->nrecords, where_txt, post);
    if (r->nfallback)
        fprintf(out,
                "%s%zu of the fitted probabilities are not identifiable (NaN fits): "
                "empirical values used there%s",
                pre, r->nfallback, post);
    fputs(pre, out);
    spec_line(&o->spec, out, o->html);
    if (o->html) fputs("</p>\n", out);
}

static void print_text(FILE *out, const isw_optrun *o, const isw_cube *cu,
                       const isw_optimize_result *r, const cols *cl)
{
    const char *pre = o->html ? "<p>" : "", *post = o->html ? "</p>\n" : "\n";
    size_t nf = r->nfeasible, nfront = r->nfront;
    text_head(out, o, cu, r, pre, post);
    if (nf) {
        fprintf(out, "%s%zu feasible case%s; ranked by J (ties by case index):%s", pre, nf,
                nf == 1 ? "" : "s", post);
        print_table(out, o, cu, r, cl, "rank", r->order, nf);
    } else {
        fprintf(out, "%sno feasible case: no case satisfies the constraints%s", pre, post);
    }
    if (!nf && r->nclosest) {
        fprintf(out,
                "%sclosest to feasible (by the total amount the constraints are "
                "missed, then J; none of these is a solution):%s",
                pre, post);
        print_table(out, o, cu, r, cl, "#", r->closest, r->nclosest);
    }
    char crit_txt[ISW_NMEASURES * 36] = "";
    for (int m = 0; m < ISW_NMEASURES; m++) {
        char t[32];
        isw_opt_term_str(&r->crit[m], t, sizeof t);
        size_t lt = strlen(crit_txt);
        snprintf(crit_txt + lt, sizeof crit_txt - lt, "%s%s", m ? ", " : "", t);
    }
    fprintf(out, "%s%sPareto set of (%s) over the feasible cases: %zu case%s%s%s",
            o->html ? "" : "\n", pre, crit_txt, nfront, nfront == 1 ? "" : "s",
            nfront > 50 ? " (the first 50 by rank; all in --pareto)" : "", post);
    if (!nfront) return;
    table_head(out, cl, o->html, "rank");
    for (size_t i = 0, shown = 0; i < nf && shown < 50; i++)
        if (r->front[r->order[i]]) {
            table_row(out, cl, o->html, (long)i + 1, cu, r->order[i], r->obj[r->order[i]],
                      r->p + r->order[i] * ISW_OPT_NP);
            shown++;
        }
    if (o->html) fputs("</table>\n", out);
}

int isw_optrun_exec(const char *cmd, isw_optrun *o, const isw_cube *cu, FILE *out)
{
    o->best_case = o->closest_case = -1;
    o->nfeasible = o->nfront = 0;
    isw_optimize_opts oo = {o->spec,   o->pga_g, o->hazard_lo_g, o->hazard_hi_g,
                            o->fitted, NULL,     o->rank_upper};
    unsigned char *sel = NULL;
    if (o->nwhere && !(sel = isw_calloc(cu->ncases, 1))) {
        isw_cli_error(cmd, "out of memory for %zu cases", cu->ncases);
        return ISW_EXIT_FAIL;
    }
    for (size_t c = 0; sel && c < cu->ncases; c++)
        sel[c] = (unsigned char)isw_where_match(
            &cu->cases[c], cu->case_grid ? cu->case_grid[c] : NULL, o->where, o->nwhere);
    oo.select = sel;
    isw_optimize_result r;
    isw_err err = {0};
    isw_status st = isw_optimize_run(cu, o->cube_path, &oo, &r, &err);
    isw_free(sel);
    if (!isnan(r.nearest_g))
        fprintf(stderr, "isosweep: %s: no level at %g g: using the nearest, %g g\n", cmd,
                r.requested_g, r.nearest_g);
    int rc = ISW_EXIT_OK;
    if (st != ISW_OK) {
        isw_cli_error(cmd, "%s", err.msg);
        rc = isw_cli_exit_for(st);
    } else {
        o->nfeasible = r.nfeasible;
        o->best_case = r.best_case;
        o->closest_case = r.closest_case;
        o->nfront = r.nfront;
        cols cl = make_cols(&o->spec, r.crit);
        if (o->json)
            print_json(out, o, cu, &r, &cl);
        else
            print_text(out, o, cu, &r, &cl);
        if ((o->csv_path && write_csv(cmd, o->csv_path, cu, &r, 0) != 0) ||
            (o->pareto_path && write_csv(cmd, o->pareto_path, cu, &r, 1) != 0))
            rc = ISW_EXIT_FAIL;
    }
    isw_optimize_result_free(&r);
    return rc;
}
