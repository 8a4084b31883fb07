/* cmd_optimize.c - `isosweep optimize CUBE.h5`: rank a cube's cases by an objective over the
 * exceedance probabilities (optim.h) at one PGA or over a hazard range, empirical (counts) or
 * fitted (/fragility), with constraints, and the Pareto set of the three measures. */
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_cube.h"
#include "isosweep/cube_frag.h"
#include "optimize_impl.h"

#define CMD "optimize"

void isw_optrun_init(isw_optrun *o)
{
    memset(o, 0, sizeof *o);
    isw_opt_spec_init(&o->spec);
    o->pga_g = NAN;
    o->hazard_lo_g = o->hazard_hi_g = NAN;
    o->top = 10;
}

static void help(FILE *fp)
{
    fprintf(fp,
            "usage: isosweep optimize CUBE.h5 [--pga G | --hazard LO:HI] [--fitted] [--json]\n"
            "         [--preset museum|displacement] [--weights LIST] [--constraint C ...]\n"
            "         [--where 'K=100,...'] [--top N] [--csv FILE] [--pareto FILE.csv]\n\n"
            "Ranks the cases by J = sum of w * term over the exceedance probabilities of the\n"
            "three measures (minimised), keeping the cases that satisfy every constraint, and\n"
            "prints the top cases with every parameter and the Pareto set (non-dominated cases\n"
            "in acceleration, displacement, residual) of the feasible cases.\n\n"
            "A term is P(M>DSk) (one damage state) or M alone / mean(M) (the mean over\n"
            "DS1..DS4 = expected number of exceeded damage states / 4); M is acc, disp or\n"
            "resid.\n\n"
            "  --pga G           probabilities at the cube level nearest G g (default 0.8, or\n"
            "                    the highest level when the cube stops below 0.8)\n"
            "  --hazard LO:HI    the mean probability over the cube's levels in [LO, HI] g\n"
            "  --rank point|upper  rank (and constrain) the probabilities themselves (point,\n"
            "                    the default) or upper confidence bounds of them (upper): with\n"
            "                    --fitted from /fragility's theta and beta bounds (the largest\n"
            "                    P over their box), elsewhere Clopper-Pearson on the counts\n"
            "  --fitted          probabilities from the fitted curves (/fragility, written by\n"
            "                    'isosweep fragility'): at exactly G, or at the same levels\n"
            "                    for --hazard; where a fit is not identifiable (NaN) the\n"
            "                    empirical value is used and counted\n"
            "  --preset P        museum: minimise P(acc>DS1) + 0.1 mean(acc) s.t.\n"
            "                    P(disp>DS4)<=0.10, P(resid>DS2)<=0.20;\n"
            "                    displacement: minimise mean(disp)+mean(resid) s.t.\n"
            "                    P(acc>DS3)<=0.50  (docs/optimize.md explains the numbers)\n"
            "  --weights LIST    the objective: 'acc>DS1=1,disp=0.5' (replaces the preset's)\n"
            "  --constraint C    'P(resid>DS1)<=0.05' (also <, >=, >, and 5%%); repeatable\n"
            "                    (added to the preset's)\n"
            "  --no-preset-constraints  drop the preset's constraints (keep its objective)\n"
            "  --where LIST      only the cases matching every KEY=VALUE (as in show)\n"
            "  --top N           rows of the ranked table (10)\n"
            "  --csv FILE        every selected case: rank (empty: infeasible), parameters,\n"
            "                    J, feasible, pareto, the 12 probabilities, 3 means\n"
            "  --pareto FILE     the Pareto set, same columns\n"
            "  --json            print one JSON object instead of the text: the cube, the\n"
            "                    probabilities' source, the objective and constraints\n"
            "                    applied, feasible (count), best (case or null), ranked (top\n"
            "                    N), closest (when none is feasible), the Pareto set\n\n"
            "What is applied: with none of --preset, --weights and --constraint, the museum\n"
            "preset; --preset P starts from P. Without --preset, --weights and --constraint\n"
            "are the whole problem: no preset constraint is added (the objective is museum's\n"
            "only when --weights is missing). The header line (and --json) states the\n"
            "objective and every constraint applied.\n\n"
            "Exit status: 0 with at least one feasible case; 3 when no case satisfies the\n"
            "constraints (the output then lists the closest to feasible, which are not\n"
            "solutions); 1 bad data or I/O; 2 usage.\n");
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

static void csv_header(FILE *fp)
{
    fprintf(fp, "rank,case,grid,law,mass_t,K_kn_m,C_kns_m,h1_m,h0_m,mu0,r_per_m,vd_per_m,"
                "objective,feasible,pareto");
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
    fprintf(fp, ",%zu,%s,%s,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%.10g,%d,%d", c,
            cu->case_grid ? cu->case_grid[c] : "", isw_law_key(q->law), q->mass_t, q->k_kn_m,
            q->c_kns_m, q->h1_m, q->h0_m, q->mu0, q->r_per_m, q->vd_per_m, obj, feas, par);
    for (int j = 0; j < ISW_OPT_NP; j++)
        fprintf(fp, ",%.10g", p12[j]);
    for (int m = 0; m < ISW_NMEASURES; m++) {
        isw_opt_term t = {m, ISW_OPT_MEAN, 1.0};
        fprintf(fp, ",%.10g", isw_opt_term_value(&t, p12));
    }
    fprintf(fp, "\n");
}

/* The columns printed after the parameters: J, then each distinct term of the objective and
 * of the constraints. */
typedef struct cols {
    isw_opt_term t[ISW_OPT_MAX_TERMS + ISW_OPT_MAX_CONS];
    size_t n;
} cols;

static void add_col(cols *c, const isw_opt_term *t)
{
    for (size_t i = 0; i < c->n; i++)
        if (c->t[i].measure == t->measure && c->t[i].ds == t->ds) return;
    c->t[c->n++] = *t;
}

static void table_head(FILE *out, const cols *cl, int html, const char *first)
{
    char t[32];
    if (html) {
        fprintf(out,
                "<table>\n<tr><th>%s</th><th>case</th><th>law</th><th>K kN/m</th>"
                "<th>C kN s/m</th><th>h1 m</th><th>h0 m</th><th>mu0</th><th>r 1/m</th>"
                "<th>Vd 1/m</th><th>J</th>",
                first);
        for (size_t i = 0; i < cl->n; i++) {
            isw_opt_term_str(&cl->t[i], t, sizeof t);
            fputs("<th>", out);
            put(out, 1, t);
            fputs("</th>", out);
        }
        fprintf(out, "</tr>\n");
        return;
    }
    fprintf(out, "%5s %6s %-8s %5s %5s %5s %5s %6s %5s %6s %8s", first, "case", "law", "K", "C",
            "h1", "h0", "mu0", "r", "Vd", "J");
    for (size_t i = 0; i < cl->n; i++) {
        isw_opt_term_str(&cl->t[i], t, sizeof t);
        fprintf(out, " %13s", t);
    }
    fprintf(out, "\n");
}

static void table_row(FILE *out, const cols *cl, int html, long rank, const isw_cube *cu, size_t c,
                      double obj, const double *p12)
{
    const isw_iso *q = &cu->cases[c];
    const char *law = isw_law_key(q->law);
    if (html) {
        fprintf(out,
                "<tr><td>%ld</td><td>%zu</td><td>%s</td><td>%g</td><td>%g</td><td>%g</td>"
                "<td>%g</td><td>%g</td><td>%g</td><td>%g</td><td>%.4f</td>",
                rank, c, law, q->k_kn_m, q->c_kns_m, q->h1_m, q->h0_m, q->mu0, q->r_per_m,
                q->vd_per_m, obj);
        for (size_t i = 0; i < cl->n; i++)
            fprintf(out, "<td>%.1f%%</td>", 100.0 * isw_opt_term_value(&cl->t[i], p12));
        fprintf(out, "</tr>\n");
        return;
    }
    fprintf(out, "%5ld %6zu %-8s %5g %5g %5g %5g %6g %5g %6g %8.4f", rank, c, law, q->k_kn_m,
            q->c_kns_m, q->h1_m, q->h0_m, q->mu0, q->r_per_m, q->vd_per_m, obj);
    for (size_t i = 0; i < cl->n; i++)
        fprintf(out, " %12.1f%%", 100.0 * isw_opt_term_value(&cl->t[i], p12));
    fprintf(out, "\n");
}

static int write_csv(const char *cmd, const char *path, const isw_cube *cu, const size_t *order,
                     size_t nf, const unsigned char *sel, const unsigned char *feas,
                     const unsigned char *front, const double *obj, const double *p,
                     int pareto_only)
{
    FILE *fp = fopen(path, "w");
    if (!fp) {
        isw_cli_error(cmd, "%s: cannot write", path);
        return -1;
    }
    csv_header(fp);
    for (size_t i = 0; i < nf; i++) {
        size_t c = order[i];
        if (!pareto_only || front[c])
            csv_row(fp, (long)i + 1, cu, c, obj[c], 1, front[c], p + c * ISW_OPT_NP);
    }
    if (!pareto_only)
        for (size_t c = 0; c < cu->ncases; c++)
            if (sel[c] && !feas[c]) csv_row(fp, 0, cu, c, obj[c], 0, 0, p + c * ISW_OPT_NP);
    if (fclose(fp) != 0) {
        isw_cli_error(cmd, "%s: write failed", path);
        return -1;
    }
    return 0;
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
                      double obj, const double *p12, double violation)
{
    const isw_iso *q = &cu->cases[c];
    char t[32];
    fprintf(out, "{\"rank\": %ld, \"case\": %zu, \"grid\": ", rank, c);
    isw_cli_json_string(out, cu->case_grid ? cu->case_grid[c] : "");
    fprintf(out,
            ", \"law\": \"%s\", \"mass\": %.10g, \"K\": %.10g, \"C\": %.10g, \"h1\": %.10g, "
            "\"h0\": %.10g, \"mu0\": %.10g, \"r\": %.10g, \"vd\": %.10g, \"objective\": ",
            isw_law_key(q->law), q->mass_t, q->k_kn_m, q->c_kns_m, q->h1_m, q->h0_m, q->mu0,
            q->r_per_m, q->vd_per_m);
    jnum(out, obj);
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

int isw_optrun_exec(const char *cmd, isw_optrun *o, const isw_cube *cu, FILE *out)
{
    o->best_case = -1;
    o->closest_case = -1;
    o->nfeasible = 0;
    o->nfront = 0;
    size_t nc = cu->ncases, nl = cu->nlevels;
    int rc = ISW_EXIT_FAIL;
    double *p = isw_alloc(nc * ISW_OPT_NP * sizeof *p);
    double *pe = isw_alloc(nc * ISW_OPT_NP * sizeof *pe);
    double *obj = isw_alloc(nc * sizeof *obj);
    size_t *order = isw_alloc(nc * sizeof *order);
    unsigned char *sel = isw_calloc(nc, 1), *feas = isw_calloc(nc, 1), *front = isw_calloc(nc, 1);
    double *crit = isw_alloc(nc * ISW_NMEASURES * sizeof *crit);
    double *xs = isw_alloc(nl * sizeof *xs);
    isw_frag *fits = NULL;
    if (!p || !pe || !obj || !order || !sel || !feas || !front || !crit || !xs) {
        isw_cli_error(cmd, "out of memory for %zu cases", nc);
        goto out;
    }
    /* The levels the probabilities come from: empirical values at the nearest level (or the
     * levels of the hazard range); fitted ones at exactly the PGA (or those levels). */
    double lo, hi, elo, ehi;
    char where_txt[320];
    if (!isnan(o->hazard_lo_g)) {
        lo = elo = o->hazard_lo_g;
        hi = ehi = o->hazard_hi_g;
    } else {
        double pga =
            isnan(o->pga_g) ? (0.8 <= cu->levels_g[nl - 1] ? 0.8 : cu->levels_g[nl - 1]) : o->pga_g;
        size_t l = 0;
        for (size_t i = 1; i < nl; i++)
            if (fabs(cu->levels_g[i] - pga) < fabs(cu->levels_g[l] - pga)) l = i;
        if (!o->fitted && fabs(cu->levels_g[l] - pga) > 1e-9 * fmax(1.0, pga))
            fprintf(stderr, "isosweep: %s: no level at %g g: using the nearest, %g g\n", cmd, pga,
                    cu->levels_g[l]);
        lo = hi = o->fitted ? pga : cu->levels_g[l];
        elo = ehi = cu->levels_g[l];
    }
    size_t used =
        isw_opt_probs_counts(cu->counts, nc, cu->levels_g, nl, cu->nrecords, elo, ehi, pe);
    if (used == 0) {
        isw_cli_error(cmd, "no level of the cube in %g..%g g (levels %g..%g)", lo, hi,
                      cu->levels_g[0], cu->levels_g[nl - 1]);
        rc = ISW_EXIT_USAGE;
        goto out;
    }
    size_t nfallback = 0, nx = 0;
    if (o->fitted) {
        fits = isw_alloc(nc * ISW_FRAG_PER_CASE * sizeof *fits);
        int present = 0;
        isw_err err = {0};
        if (!fits) {
            isw_cli_error(cmd, "out of memory");
            goto out;
        }
        isw_status st = isw_cube_read_fragility(o->cube_path, nc, fits, &present, &err);
        if (st != ISW_OK) {
            isw_cli_error(cmd, "%s", err.msg);
            rc = isw_cli_exit_for(st);
            goto out;
        }
        if (!present) {
            isw_cli_error(cmd, "%s has no /fragility: run 'isosweep fragility %s' first",
                          o->cube_path, o->cube_path);
            goto out;
        }
        if (lo == hi) {
            xs[nx++] = lo;
        } else {
            for (size_t l = 0; l < nl; l++)
                if (cu->levels_g[l] >= lo - 1e-9 * fmax(1.0, lo) &&
                    cu->levels_g[l] <= hi + 1e-9 * fmax(1.0, hi))
                    xs[nx++] = cu->levels_g[l];
        }
        isw_opt_probs_fitted(fits, nc, xs, nx, p);
        for (size_t i = 0; i < nc * ISW_OPT_NP; i++)
            if (isnan(p[i])) {
                p[i] = pe[i];
                nfallback++;
            }
    } else {
        memcpy(p, pe, nc * ISW_OPT_NP * sizeof *p);
    }
    if (o->rank_upper && (rc = isw_optrun_upper(cmd, o, cu, xs, nx, pe, p)) != ISW_EXIT_OK)
        goto out;
    rc = ISW_EXIT_FAIL;
    if (lo == hi)
        snprintf(where_txt, sizeof where_txt, "%s at PGA %g g", o->fitted ? "fitted" : "empirical",
                 lo);
    else
        snprintf(where_txt, sizeof where_txt, "%s, mean over the %zu levels in %g..%g g",
                 o->fitted ? "fitted" : "empirical", used, lo, hi);
    isw_optrun_rank_text(o, where_txt + strlen(where_txt), sizeof where_txt - strlen(where_txt));

    size_t nsel = 0;
    for (size_t c = 0; c < nc; c++) {
        sel[c] = o->nwhere == 0 ||
                 isw_where_match(&cu->cases[c], cu->case_grid ? cu->case_grid[c] : NULL, o->where,
                                 o->nwhere);
        nsel += sel[c];
        if (!sel[c])
            for (int j = 0; j < ISW_OPT_NP; j++)
                p[c * ISW_OPT_NP + (size_t)j] = NAN; /* excluded from ranking and front */
    }
    if (nsel == 0) {
        isw_cli_error(cmd, "no case matches --where");
        goto out;
    }
    size_t nf = 0;
    isw_err err = {0};
    isw_status st = isw_opt_rank(&o->spec, p, nc, obj, order, &nf, &err);
    if (st != ISW_OK) {
        isw_cli_error(cmd, "%s", err.msg);
        rc = isw_cli_exit_for(st);
        goto out;
    }
    for (size_t i = 0; i < nf; i++)
        feas[order[i]] = 1;
    o->nfeasible = nf;
    o->best_case = nf ? (long)order[0] : -1;
    o->closest_case = o->best_case;
    isw_opt_term ct[ISW_NMEASURES];
    isw_opt_pareto_criteria(&o->spec, ct);
    for (size_t c = 0; c < nc; c++)
        for (int m = 0; m < ISW_NMEASURES; m++)
            crit[c * ISW_NMEASURES + (size_t)m] = isw_opt_term_value(&ct[m], p + c * ISW_OPT_NP);
    size_t nfront = 0;
    st = isw_opt_pareto(crit, nc, ISW_NMEASURES, feas, front, &nfront, &err);
    o->nfront = nfront;
    if (st != ISW_OK) {
        isw_cli_error(cmd, "%s", err.msg);
        goto out;
    }

    cols cl = {.n = 0};
    for (size_t i = 0; i < o->spec.nterms; i++)
        add_col(&cl, &o->spec.term[i]);
    for (size_t i = 0; i < o->spec.ncons; i++)
        add_col(&cl, &o->spec.con[i].term);
    for (int m = 0; m < ISW_NMEASURES; m++)
        add_col(&cl, &ct[m]);

    /* When no case is feasible, the cases closest to feasible (the constraints may be too
     * strict for this cube or this PGA); order is free for reuse then. */
    size_t nclose = 0;
    if (nf == 0 && o->spec.ncons) {
        st = isw_opt_rank_violation(&o->spec, p, nc, order, &nclose, &err);
        if (st != ISW_OK) {
            isw_cli_error(cmd, "%s", err.msg);
            goto out;
        }
        o->closest_case = nclose ? (long)order[0] : -1;
    }
    /* The Pareto criteria, one per measure: "a, b, c" and "\"a\", \"b\", \"c\"". */
    char crit_txt[ISW_NMEASURES * 36] = "", crit_json[ISW_NMEASURES * 36] = "";
    for (int m = 0; m < ISW_NMEASURES; m++) {
        char t[32];
        isw_opt_term_str(&ct[m], t, sizeof t);
        size_t lt = strlen(crit_txt), lj = strlen(crit_json);
        snprintf(crit_txt + lt, sizeof crit_txt - lt, "%s%s", m ? ", " : "", t);
        snprintf(crit_json + lj, sizeof crit_json - lj, "%s\"%s\"", m ? ", " : "", t);
    }
    if (o->json) {
        char t[32];
        fputs("{\"cube\": ", out);
        isw_cli_json_string(out, o->cube_path);
        fprintf(out, ", \"cases\": %zu, \"selected\": %zu, \"records\": %zu,\n", nc, nsel,
                cu->nrecords);
        fprintf(out, " \"probabilities\": {\"source\": \"%s\", \"pga_g\": ",
                o->fitted ? "fitted" : "empirical");
        if (lo == hi)
            fprintf(out, "%.10g, \"hazard_g\": null", lo);
        else
            fprintf(out, "null, \"hazard_g\": [%.10g, %.10g]", lo, hi);
        fprintf(out, ", \"levels\": %zu, \"empirical_fallbacks\": %zu", used, nfallback);
        isw_optrun_json_rank(out, o);
        fputs(" \"objective\": {\"name\": ", out);
        isw_cli_json_string(out, o->spec.name);
        fputs(", \"preset\": ", out);
        if (o->preset)
            isw_cli_json_string(out, o->preset);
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
            isw_cli_json_string(out, k->text);
            fprintf(out, ", \"term\": \"%s\", \"op\": \"%s\", \"bound\": %.10g}", t, opname[k->cmp],
                    k->bound);
        }
        fprintf(out, "],\n \"feasible\": %zu, \"best\": ", nf);
        if (nf)
            fprintf(out, "%zu", order[0]);
        else
            fputs("null", out);
        fputs(",\n \"ranked\": [", out);
        for (size_t i = 0; i < nf && (long)i < o->top; i++) {
            fputs(i ? ",\n  " : "\n  ", out);
            json_case(out, &cl, (long)i + 1, cu, order[i], obj[order[i]], p + order[i] * ISW_OPT_NP,
                      NAN);
        }
        fputs("],\n \"closest\": [", out);
        for (size_t i = 0; i < nclose && (long)i < o->top; i++) {
            fputs(i ? ",\n  " : "\n  ", out);
            json_case(out, &cl, (long)i + 1, cu, order[i], obj[order[i]], p + order[i] * ISW_OPT_NP,
                      isw_opt_violation(&o->spec, p + order[i] * ISW_OPT_NP));
        }
        fprintf(out, "],\n \"pareto_criteria\": [%s], \"pareto\": [", crit_json);
        size_t shown = 0;
        for (size_t i = 0; i < nf; i++)
            if (front[order[i]]) fprintf(out, "%s%zu", shown++ ? ", " : "", order[i]);
        fputs("]}\n", out);
        goto files;
    }
    const char *pre = o->html ? "<p>" : "", *post = o->html ? "</p>\n" : "\n";
    fputs(pre, out);
    put(out, o->html, o->cube_path);
    fprintf(out, ": %zu cases (%zu selected), %zu records; probabilities %s%s", nc, nsel,
            cu->nrecords, where_txt, post);
    if (nfallback)
        fprintf(out,
                "%s%zu of the fitted probabilities are not identifiable (NaN fits): "
                "empirical values used there%s",
                pre, nfallback, post);
    fputs(pre, out);
    spec_line(&o->spec, out, o->html);
    if (o->html) fputs("</p>\n", out);
    if (nf)
        fprintf(out, "%s%zu feasible case%s; ranked by J (ties by case index):%s", pre, nf,
                nf == 1 ? "" : "s", post);
    else
        fprintf(out, "%sno feasible case: no case satisfies the constraints%s", pre, post);
    if (nf) {
        table_head(out, &cl, o->html, "rank");
        for (size_t i = 0; i < nf && (long)i < o->top; i++)
            table_row(out, &cl, o->html, (long)i + 1, cu, order[i], obj[order[i]],
                      p + order[i] * ISW_OPT_NP);
        if (o->html) fputs("</table>\n", out);
    } else if (nclose) {
        fprintf(out,
                "%sclosest to feasible (by the total amount the constraints are "
                "missed, then J; none of these is a solution):%s",
                pre, post);
        table_head(out, &cl, o->html, "#");
        for (size_t i = 0; i < nclose && (long)i < o->top; i++)
            table_row(out, &cl, o->html, (long)i + 1, cu, order[i], obj[order[i]],
                      p + order[i] * ISW_OPT_NP);
        if (o->html) fputs("</table>\n", out);
    }
    fprintf(out, "%s%sPareto set of (%s) over the feasible cases: %zu case%s%s%s",
            o->html ? "" : "\n", pre, crit_txt, nfront, nfront == 1 ? "" : "s",
            nfront > 50 ? " (the first 50 by rank; all in --pareto)" : "", post);
    if (nfront) {
        table_head(out, &cl, o->html, "rank");
        size_t shown = 0;
        for (size_t i = 0; i < nf && shown < 50; i++)
            if (front[order[i]]) {
                table_row(out, &cl, o->html, (long)i + 1, cu, order[i], obj[order[i]],
                          p + order[i] * ISW_OPT_NP);
                shown++;
            }
        if (o->html) fputs("</table>\n", out);
    }
files:
    if (o->csv_path && write_csv(cmd, o->csv_path, cu, order, nf, sel, feas, front, obj, p, 0) != 0)
        goto out;
    if (o->pareto_path &&
        write_csv(cmd, o->pareto_path, cu, order, nf, sel, feas, front, obj, p, 1) != 0)
        goto out;
    rc = ISW_EXIT_OK;
out:
    isw_free(p);
    isw_free(pe);
    isw_free(obj);
    isw_free(order);
    isw_free(sel);
    isw_free(feas);
    isw_free(front);
    isw_free(crit);
    isw_free(xs);
    isw_free(fits);
    return rc;
}

int isw_cmd_optimize(int argc, char **argv)
{
    static const struct option opts[] = {{"help", no_argument, NULL, 'h'},
                                         {"pga", required_argument, NULL, 'p'},
                                         {"hazard", required_argument, NULL, 'H'},
                                         {"fitted", no_argument, NULL, 'f'},
                                         {"rank", required_argument, NULL, 'k'},
                                         {"preset", required_argument, NULL, 'P'},
                                         {"weights", required_argument, NULL, 'w'},
                                         {"constraint", required_argument, NULL, 'c'},
                                         {"no-preset-constraints", no_argument, NULL, 'N'},
                                         {"where", required_argument, NULL, 'W'},
                                         {"top", required_argument, NULL, 't'},
                                         {"csv", required_argument, NULL, 'C'},
                                         {"pareto", required_argument, NULL, 'R'},
                                         {"json", no_argument, NULL, 'J'},
                                         {NULL, 0, NULL, 0}};
    isw_optrun o;
    isw_optrun_init(&o);
    const char *preset = NULL, *weights = NULL, *where = NULL;
    const char *cons[ISW_OPT_MAX_CONS];
    int ncons = 0, drop_cons = 0, c;
    isw_err err = {0};
    while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1) {
        switch (c) {
        case 'h':
            help(stdout);
            return ISW_EXIT_OK;
        case 'p':
            if (isw_cli_double(CMD, "pga", optarg, &o.pga_g) != 0) return ISW_EXIT_USAGE;
            if (!(o.pga_g > 0)) {
                isw_cli_error(CMD, "--pga %g: must be > 0", o.pga_g);
                return ISW_EXIT_USAGE;
            }
            break;
        case 'H': {
            char *colon = strchr(optarg, ':'), *e1 = NULL, *e2 = NULL;
            if (colon) {
                o.hazard_lo_g = strtod(optarg, &e1);
                o.hazard_hi_g = strtod(colon + 1, &e2);
            }
            if (!colon || e1 != colon || e2 == colon + 1 || *e2 || !isfinite(o.hazard_lo_g) ||
                !isfinite(o.hazard_hi_g) || !(o.hazard_lo_g > 0) ||
                !(o.hazard_hi_g >= o.hazard_lo_g)) {
                isw_cli_error(CMD, "--hazard '%s': not LO:HI with 0 < LO <= HI (g)", optarg);
                return ISW_EXIT_USAGE;
            }
            break;
        }
        case 'f':
            o.fitted = 1;
            break;
        case 'k':
            if (isw_optrun_parse_rank(CMD, optarg, &o) != 0) return ISW_EXIT_USAGE;
            break;
        case 'P':
            preset = optarg;
            break;
        case 'w':
            weights = optarg;
            break;
        case 'c':
            if (ncons >= ISW_OPT_MAX_CONS) {
                isw_cli_error(CMD, "more than %d --constraint", ISW_OPT_MAX_CONS);
                return ISW_EXIT_USAGE;
            }
            cons[ncons++] = optarg;
            break;
        case 'N':
            drop_cons = 1;
            break;
        case 'W':
            where = optarg;
            break;
        case 't':
            if (isw_cli_long(CMD, "top", optarg, &o.top) != 0) return ISW_EXIT_USAGE;
            if (o.top < 0) {
                isw_cli_error(CMD, "--top %ld: must be >= 0", o.top);
                return ISW_EXIT_USAGE;
            }
            break;
        case 'C':
            o.csv_path = optarg;
            break;
        case 'R':
            o.pareto_path = optarg;
            break;
        case 'J':
            o.json = 1;
            break;
        default:
            help(stderr);
            return ISW_EXIT_USAGE;
        }
    }
    if (isw_cli_one_cube(CMD, optind, argc) != ISW_EXIT_OK) return ISW_EXIT_USAGE;
    if (!isnan(o.pga_g) && !isnan(o.hazard_lo_g)) {
        isw_cli_error(CMD, "--pga and --hazard exclude each other");
        return ISW_EXIT_USAGE;
    }
    /* What is applied: --preset P starts from P (its objective and constraints; --weights
     * replaces the objective, --constraint adds to the constraints). Without --preset,
     * --weights and --constraint define the problem alone: no preset constraint is added
     * (the objective is museum's only when no --weights is given). With none of them, the
     * museum preset. The header, the JSON and the report print the set applied. */
    int own = weights || ncons;
    if (isw_opt_preset(preset ? preset : "museum", &o.spec, &err) != ISW_OK) {
        isw_cli_error(CMD, "--preset: %s", err.msg);
        return ISW_EXIT_USAGE;
    }
    if (drop_cons || (own && !preset)) o.spec.ncons = 0;
    if (weights && isw_opt_parse_weights(weights, &o.spec, &err) != ISW_OK) {
        isw_cli_error(CMD, "%s", err.msg);
        return ISW_EXIT_USAGE;
    }
    for (int i = 0; i < ncons; i++)
        if (isw_opt_add_constraint(cons[i], &o.spec, &err) != ISW_OK) {
            isw_cli_error(CMD, "--constraint: %s", err.msg);
            return ISW_EXIT_USAGE;
        }
    if (preset || !own) {
        o.preset = preset ? preset : "museum";
        if (weights || drop_cons)
            snprintf(o.spec.name, sizeof o.spec.name, "custom from %.12s", o.preset);
        else
            snprintf(o.spec.name, sizeof o.spec.name, "%.12s%s", o.preset, ncons ? "+" : "");
    } else {
        snprintf(o.spec.name, sizeof o.spec.name, "%s",
                 weights ? "custom" : "custom, museum objective");
    }
    if (where && isw_where_parse(CMD, where, o.where, &o.nwhere) != 0) return ISW_EXIT_USAGE;
    o.cube_path = argv[optind];
    isw_cube *cu = NULL;
    int rc = isw_cli_cube_open(CMD, o.cube_path, 1, &cu);
    if (rc != ISW_EXIT_OK) return rc;
    rc = isw_optrun_exec(CMD, &o, cu, stdout);
    if (rc == ISW_EXIT_OK && o.nfeasible == 0) rc = ISW_EXIT_INFEASIBLE;
    isw_cube_free(cu);
    return rc;
}
