/* optim.c - objective, constraints, ranking and Pareto front over a cube's exceedance
 * probabilities (optim.h). The parsers take the short forms users type and name the piece
 * they could not read, so a long --constraint list fails at the right item. */
#include "isosweep/optim.h"

#include <ctype.h>
#include <gsl/gsl_cdf.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

void isw_opt_spec_init(isw_opt_spec *spec)
{
    memset(spec, 0, sizeof *spec);
    snprintf(spec->name, sizeof spec->name, "custom");
}

/* Copy text without blanks into buf; -1 when it does not fit. */
static int squeeze(const char *text, char *buf, size_t len)
{
    size_t n = 0;
    for (const char *s = text; *s; s++) {
        if (isspace((unsigned char)*s)) continue;
        if (n + 1 >= len) return -1;
        buf[n++] = *s;
    }
    buf[n] = '\0';
    return 0;
}

/* A term in blank-free text s[0..n). */
static isw_status term_n(const char *s, size_t n, const char *whole, isw_opt_term *out,
                         isw_err *err)
{
    char t[64];
    if (n == 0) return isw_err_set(err, ISW_ERR_PARSE, "'%s': empty term (e.g. P(acc>DS1))", whole);
    if (n >= sizeof t) return isw_err_set(err, ISW_ERR_PARSE, "'%s': term too long", whole);
    memcpy(t, s, n);
    t[n] = '\0';
    char *p = t;
    size_t len = n;
    int wrapped = 0;
    if ((p[0] == 'P' || p[0] == 'p') && p[1] == '(') {
        if (p[len - 1] != ')')
            return isw_err_set(err, ISW_ERR_PARSE, "'%s': '%s' lacks its closing ')'", whole, t);
        p += 2;
        len -= 3;
        p[len] = '\0';
        wrapped = 1;
    } else if (!strncasecmp(p, "mean(", 5)) {
        if (p[len - 1] != ')')
            return isw_err_set(err, ISW_ERR_PARSE, "'%s': '%s' lacks its closing ')'", whole, t);
        p += 5;
        len -= 6;
        p[len] = '\0';
        if (strchr(p, '>'))
            return isw_err_set(err, ISW_ERR_PARSE,
                               "'%s': mean(M) takes a measure only (the mean over DS1..DS4)",
                               whole);
    }
    char *gt = strchr(p, '>');
    size_t mlen = gt ? (size_t)(gt - p) : strlen(p);
    int m = mlen ? isw_measure_parse_n(p, mlen) : -1;
    if (m < 0) {
        char keys[128];
        return isw_err_set(err, ISW_ERR_PARSE, "'%s': unknown measure '%.*s' (%s)", whole,
                           (int)mlen, p, isw_measure_keys(", ", keys, sizeof keys));
    }
    out->measure = m;
    out->weight = 1.0;
    if (!gt) {
        if (wrapped)
            return isw_err_set(err, ISW_ERR_PARSE,
                               "'%s': P(...) needs a damage state, e.g. P(%s>DS1)", whole,
                               isw_measure_key(m));
        out->ds = ISW_OPT_MEAN;
        return ISW_OK;
    }
    const char *d = gt + 1;
    out->ds = -1;
    for (int k = 0; k < ISW_NDS; k++)
        if (strcasecmp(d, isw_ds_name(k)) == 0) out->ds = k;
    if (out->ds < 0)
        return isw_err_set(err, ISW_ERR_PARSE, "'%s': no damage state '%s' (DS1..DS%d)", whole, d,
                           ISW_NDS);
    return ISW_OK;
}

isw_status isw_opt_parse_term(const char *text, isw_opt_term *out, isw_err *err)
{
    char buf[128];
    if (squeeze(text, buf, sizeof buf) != 0)
        return isw_err_set(err, ISW_ERR_PARSE, "'%s': term too long", text);
    return term_n(buf, strlen(buf), text, out, err);
}

void isw_opt_term_str(const isw_opt_term *t, char *buf, size_t len)
{
    if (t->ds == ISW_OPT_MEAN)
        snprintf(buf, len, "mean(%s)", isw_measure_key(t->measure));
    else
        snprintf(buf, len, "P(%s>DS%d)", isw_measure_key(t->measure), t->ds + 1);
}

/* A number, or a percentage; -1 when text is not one. */
static int number(const char *s, double *v)
{
    char *end = NULL;
    double x = strtod(s, &end);
    if (end == s || !isfinite(x)) return -1;
    if (*end == '%' && end[1] == '\0')
        x /= 100.0;
    else if (*end != '\0')
        return -1;
    *v = x;
    return 0;
}

isw_status isw_opt_parse_weights(const char *text, isw_opt_spec *spec, isw_err *err)
{
    char buf[512];
    if (squeeze(text, buf, sizeof buf) != 0)
        return isw_err_set(err, ISW_ERR_PARSE, "--weights: list too long");
    isw_opt_term terms[ISW_OPT_MAX_TERMS];
    size_t n = 0;
    char *save = NULL;
    for (char *tok = strtok_r(buf, ",", &save); tok; tok = strtok_r(NULL, ",", &save)) {
        char *eq = strrchr(tok, '=');
        if (!eq)
            return isw_err_set(err, ISW_ERR_PARSE,
                               "--weights: '%s' is not TERM=WEIGHT (e.g. acc>DS1=1)", tok);
        if (n >= ISW_OPT_MAX_TERMS)
            return isw_err_set(err, ISW_ERR_PARSE, "--weights: more than %d terms",
                               ISW_OPT_MAX_TERMS);
        isw_opt_term t;
        isw_err e = {0};
        if (term_n(tok, (size_t)(eq - tok), tok, &t, &e) != ISW_OK)
            return isw_err_set(err, ISW_ERR_PARSE, "--weights: %s", e.msg);
        double w;
        if (number(eq + 1, &w) != 0)
            return isw_err_set(err, ISW_ERR_PARSE, "--weights: '%s': weight '%s' is not a number",
                               tok, eq + 1);
        if (w < 0)
            return isw_err_set(err, ISW_ERR_PARSE, "--weights: '%s': weight %g is negative", tok,
                               w);
        for (size_t i = 0; i < n; i++)
            if (terms[i].measure == t.measure && terms[i].ds == t.ds)
                return isw_err_set(err, ISW_ERR_PARSE, "--weights: '%s': term given twice", tok);
        t.weight = w;
        terms[n++] = t;
    }
    if (n == 0) return isw_err_set(err, ISW_ERR_PARSE, "--weights: no terms in '%s'", text);
    memcpy(spec->term, terms, n * sizeof *terms);
    spec->nterms = n;
    return ISW_OK;
}

isw_status isw_opt_add_constraint(const char *text, isw_opt_spec *spec, isw_err *err)
{
    char buf[128];
    if (squeeze(text, buf, sizeof buf) != 0)
        return isw_err_set(err, ISW_ERR_PARSE, "constraint '%s': too long", text);
    /* The operator is the first '<' or '>' after the term; inside P(...) a '>' belongs to the
     * term, so look after the closing parenthesis when there is one. */
    const char *from = buf;
    const char *close = strchr(buf, ')'), *gt = strchr(buf, '>');
    if (close)
        from = close + 1;
    else if (gt && strncasecmp(gt + 1, "DS", 2) == 0)
        from = gt + 1; /* acc>DS1<=0.05: skip the term's own '>' */
    const char *op = strpbrk(from, "<>");
    if (!op)
        return isw_err_set(err, ISW_ERR_PARSE,
                           "constraint '%s': no comparison (<=, <, >=, >), e.g. "
                           "'P(resid>DS1)<=0.05'",
                           text);
    isw_opt_constraint c;
    memset(&c, 0, sizeof c);
    isw_err e = {0};
    if (term_n(buf, (size_t)(op - buf), buf, &c.term, &e) != ISW_OK)
        return isw_err_set(err, ISW_ERR_PARSE, "constraint %s", e.msg);
    const char *num = op + 1;
    if (*op == '<')
        c.cmp = *num == '=' ? ISW_OPT_LE : ISW_OPT_LT;
    else
        c.cmp = *num == '=' ? ISW_OPT_GE : ISW_OPT_GT;
    if (*num == '=') num++;
    if (*num == '\0')
        return isw_err_set(err, ISW_ERR_PARSE, "constraint '%s': no bound after the comparison",
                           text);
    if (number(num, &c.bound) != 0)
        return isw_err_set(err, ISW_ERR_PARSE, "constraint '%s': bound '%s' is not a number", text,
                           num);
    if (c.bound < 0 || c.bound > 1)
        return isw_err_set(err, ISW_ERR_RANGE,
                           "constraint '%s': bound %g is not a probability (0..1, or 0%%..100%%)",
                           text, c.bound);
    if (spec->ncons >= ISW_OPT_MAX_CONS)
        return isw_err_set(err, ISW_ERR_RANGE, "constraint '%s': more than %d constraints", text,
                           ISW_OPT_MAX_CONS);
    static const char *const ops[4] = {"<=", "<", ">=", ">"};
    char ts[32];
    isw_opt_term_str(&c.term, ts, sizeof ts);
    snprintf(c.text, sizeof c.text, "%s%s%g", ts, ops[c.cmp], c.bound);
    spec->con[spec->ncons++] = c;
    return ISW_OK;
}

/* The presets: a name, the objective's weights and up to two constraints. */
static const struct {
    const char *name, *weights, *cons[2];
} presets[] = {
    {"museum", "acc>DS1=1,acc=0.1", {"P(disp>DS4)<=0.10", "P(resid>DS2)<=0.20"}},
    {"displacement", "disp=1,resid=1", {"P(acc>DS3)<=0.50", NULL}},
};

isw_status isw_opt_preset(const char *name, isw_opt_spec *spec, isw_err *err)
{
    isw_opt_spec s;
    isw_opt_spec_init(&s);
    size_t i = 0, n = sizeof presets / sizeof presets[0];
    while (i < n && strcasecmp(name, presets[i].name) != 0)
        i++;
    if (i == n)
        return isw_err_set(err, ISW_ERR_USAGE, "no preset '%s' (%s, %s)", name, presets[0].name,
                           presets[1].name);
    isw_status st = isw_opt_parse_weights(presets[i].weights, &s, err);
    for (int k = 0; k < 2 && st == ISW_OK && presets[i].cons[k]; k++)
        st = isw_opt_add_constraint(presets[i].cons[k], &s, err);
    if (st != ISW_OK) return st;
    snprintf(s.name, sizeof s.name, "%s", presets[i].name);
    *spec = s;
    return ISW_OK;
}

double isw_opt_term_value(const isw_opt_term *t, const double *p12)
{
    const double *p = p12 + t->measure * ISW_NDS;
    if (t->ds != ISW_OPT_MEAN) return p[t->ds];
    double sum = 0.0;
    for (int k = 0; k < ISW_NDS; k++)
        sum += p[k];
    return sum / ISW_NDS;
}

double isw_opt_objective(const isw_opt_spec *spec, const double *p12)
{
    double j = 0.0;
    for (size_t i = 0; i < spec->nterms; i++)
        if (spec->term[i].weight != 0)
            j += spec->term[i].weight * isw_opt_term_value(&spec->term[i], p12);
    return j;
}

int isw_opt_feasible(const isw_opt_spec *spec, const double *p12, size_t *violated)
{
    for (size_t i = 0; i < spec->ncons; i++) {
        const isw_opt_constraint *c = &spec->con[i];
        double v = isw_opt_term_value(&c->term, p12);
        int ok = c->cmp == ISW_OPT_LE   ? v <= c->bound
                 : c->cmp == ISW_OPT_LT ? v < c->bound
                 : c->cmp == ISW_OPT_GE ? v >= c->bound
                                        : v > c->bound; /* NaN compares false: fails */
        if (!ok) {
            if (violated) *violated = i;
            return 0;
        }
    }
    return 1;
}

typedef struct keyed {
    double j;
    size_t c;
} keyed;

static int by_objective(const void *a, const void *b)
{
    const keyed *x = a, *y = b;
    if (x->j < y->j) return -1;
    if (x->j > y->j) return 1;
    return x->c < y->c ? -1 : x->c > y->c;
}

isw_status isw_opt_rank(const isw_opt_spec *spec, const double *p, size_t ncases, double *obj,
                        size_t *order, size_t *nfeasible, isw_err *err)
{
    *nfeasible = 0;
    if (spec->nterms == 0)
        return isw_err_set(err, ISW_ERR_USAGE, "no objective: give --weights or a --preset");
    keyed *k = isw_alloc((ncases ? ncases : 1) * sizeof *k);
    if (!k) return isw_err_set(err, ISW_ERR_NOMEM, "out of memory ranking %zu cases", ncases);
    size_t n = 0;
    for (size_t c = 0; c < ncases; c++) {
        const double *pc = p + c * ISW_OPT_NP;
        obj[c] = isw_opt_objective(spec, pc);
        if (isfinite(obj[c]) && isw_opt_feasible(spec, pc, NULL)) k[n++] = (keyed){obj[c], c};
    }
    qsort(k, n, sizeof *k, by_objective);
    for (size_t i = 0; i < n; i++)
        order[i] = k[i].c;
    *nfeasible = n;
    isw_free(k);
    return ISW_OK;
}

double isw_opt_violation(const isw_opt_spec *spec, const double *p12)
{
    double sum = 0.0;
    for (size_t i = 0; i < spec->ncons; i++) {
        const isw_opt_constraint *c = &spec->con[i];
        double v = isw_opt_term_value(&c->term, p12);
        if (isnan(v)) return INFINITY;
        double miss = c->cmp == ISW_OPT_LE || c->cmp == ISW_OPT_LT ? v - c->bound : c->bound - v;
        sum += miss > 0 ? miss : 0.0;
    }
    return sum;
}

typedef struct keyed2 {
    double v, j;
    size_t c;
} keyed2;

static int by_violation(const void *a, const void *b)
{
    const keyed2 *x = a, *y = b;
    if (x->v != y->v) return x->v < y->v ? -1 : 1;
    if (x->j != y->j) return x->j < y->j ? -1 : 1;
    return x->c < y->c ? -1 : x->c > y->c;
}

isw_status isw_opt_rank_violation(const isw_opt_spec *spec, const double *p, size_t ncases,
                                  size_t *order, size_t *n, isw_err *err)
{
    *n = 0;
    keyed2 *k = isw_alloc((ncases ? ncases : 1) * sizeof *k);
    if (!k) return isw_err_set(err, ISW_ERR_NOMEM, "out of memory ranking %zu cases", ncases);
    size_t m = 0;
    for (size_t c = 0; c < ncases; c++) {
        const double *pc = p + c * ISW_OPT_NP;
        double j = isw_opt_objective(spec, pc), v = isw_opt_violation(spec, pc);
        if (isfinite(j) && isfinite(v)) k[m++] = (keyed2){v, j, c};
    }
    qsort(k, m, sizeof *k, by_violation);
    for (size_t i = 0; i < m; i++)
        order[i] = k[i].c;
    *n = m;
    isw_free(k);
    return ISW_OK;
}

void isw_opt_pareto_criteria(const isw_opt_spec *spec, isw_opt_term crit[ISW_NMEASURES])
{
    for (int m = 0; m < ISW_NMEASURES; m++) {
        crit[m] = (isw_opt_term){m, ISW_OPT_MEAN, 1.0};
        int found = 0;
        for (size_t i = 0; i < spec->nterms && !found; i++)
            if (spec->term[i].measure == m) {
                crit[m].ds = spec->term[i].ds;
                found = 1;
            }
        for (size_t i = 0; i < spec->ncons && !found; i++)
            if (spec->con[i].term.measure == m) {
                crit[m].ds = spec->con[i].term.ds;
                found = 1;
            }
    }
}

typedef struct pt {
    const double *x;
    size_t dim, i;
} pt;

static int lex(const void *a, const void *b)
{
    const pt *p = a, *q = b;
    for (size_t d = 0; d < p->dim; d++) {
        if (p->x[d] < q->x[d]) return -1;
        if (p->x[d] > q->x[d]) return 1;
    }
    return p->i < q->i ? -1 : p->i > q->i;
}

/* a dominates b: no worse anywhere, better somewhere. */
static int dominates(const double *a, const double *b, size_t dim)
{
    int better = 0;
    for (size_t d = 0; d < dim; d++) {
        if (a[d] > b[d]) return 0;
        better |= a[d] < b[d];
    }
    return better;
}

isw_status isw_opt_pareto(const double *pts, size_t n, size_t dim, const unsigned char *consider,
                          unsigned char *front, size_t *nfront, isw_err *err)
{
    *nfront = 0;
    memset(front, 0, n);
    pt *v = isw_alloc((n ? n : 1) * sizeof *v);
    size_t *members = isw_alloc((n ? n : 1) * sizeof *members);
    if (!v || !members) {
        isw_free(v);
        isw_free(members);
        return isw_err_set(err, ISW_ERR_NOMEM, "out of memory for the Pareto set of %zu points", n);
    }
    size_t m = 0;
    for (size_t i = 0; i < n; i++) {
        if (consider && !consider[i]) continue;
        int finite = 1;
        for (size_t d = 0; d < dim; d++)
            finite &= isfinite(pts[i * dim + d]) != 0;
        if (finite) v[m++] = (pt){pts + i * dim, dim, i};
    }
    /* In lexicographic order a point can only be dominated by one before it, and if any
     * earlier point dominates it, a front member does (dominance is transitive). */
    qsort(v, m, sizeof *v, lex);
    size_t nf = 0;
    for (size_t i = 0; i < m; i++) {
        int dom = 0;
        for (size_t f = 0; f < nf && !dom; f++)
            dom = dominates(pts + members[f] * dim, v[i].x, dim);
        if (!dom) {
            members[nf++] = v[i].i;
            front[v[i].i] = 1;
        }
    }
    *nfront = nf;
    isw_free(v);
    isw_free(members);
    return ISW_OK;
}

size_t isw_opt_probs_counts(const uint32_t *counts, size_t ncases, const double *levels_g,
                            size_t nlevels, size_t nrecords, double lo_g, double hi_g, double *p)
{
    size_t used = 0;
    double tol_lo = 1e-9 * fmax(1.0, fabs(lo_g)), tol_hi = 1e-9 * fmax(1.0, fabs(hi_g));
    for (size_t l = 0; l < nlevels; l++)
        used += levels_g[l] >= lo_g - tol_lo && levels_g[l] <= hi_g + tol_hi;
    if (used == 0 || nrecords == 0) return 0;
    /* Divide (not multiply by the reciprocal): k/n is then the double nearest the fraction,
     * the same as the bound a user writes for it (24/40 == 0.6, not 0.6000000000000001). */
    double denom = (double)used * (double)nrecords;
    for (size_t c = 0; c < ncases; c++) {
        double *pc = p + c * ISW_OPT_NP;
        for (int j = 0; j < ISW_OPT_NP; j++)
            pc[j] = 0.0;
        for (size_t l = 0; l < nlevels; l++) {
            if (!(levels_g[l] >= lo_g - tol_lo && levels_g[l] <= hi_g + tol_hi)) continue;
            const uint32_t *k = counts + (c * nlevels + l) * ISW_OPT_NP;
            for (int j = 0; j < ISW_OPT_NP; j++)
                pc[j] += (double)k[j];
        }
        for (int j = 0; j < ISW_OPT_NP; j++)
            pc[j] /= denom;
    }
    return used;
}

void isw_opt_probs_fitted(const isw_frag *fits, size_t ncases, const double *x_g, size_t nx,
                          double *p)
{
    for (size_t i = 0; i < ncases * ISW_OPT_NP; i++) {
        double s = 0.0;
        for (size_t l = 0; l < nx; l++)
            s += isw_frag_prob(&fits[i], x_g[l]);
        p[i] = nx ? s / (double)nx : NAN;
    }
}

/* The largest P(x) over the box of one fit's interval. */
static double box_upper(const isw_frag_ci *ci, double x_g)
{
    if (ci->theta_lo_g <= 0) return 1.0; /* the median is not bounded below */
    double z = log(x_g / ci->theta_lo_g);
    double beta = z >= 0 ? ci->beta_lo : ci->beta_hi;
    if (z == 0 || isinf(beta)) return 0.5;
    if (beta <= 0) return z > 0 ? 1.0 : 0.0;
    return 0.5 * erfc(-z / beta * 0.70710678118654752440); /* Phi(z / beta) */
}

void isw_opt_probs_fitted_upper(const isw_frag_ci *ci, size_t ncases, const double *x_g, size_t nx,
                                double *p)
{
    for (size_t i = 0; i < ncases * ISW_OPT_NP; i++) {
        const isw_frag_ci *b = &ci[i];
        if (isnan(b->theta_lo_g) || isnan(b->beta_lo) || isnan(b->beta_hi) || nx == 0) {
            p[i] = NAN;
            continue;
        }
        double s = 0.0;
        for (size_t l = 0; l < nx; l++)
            s += box_upper(b, x_g[l]);
        p[i] = s / (double)nx;
    }
}

double isw_opt_binomial_upper(double p, size_t n, double level)
{
    if (isnan(p) || n == 0) return NAN;
    double nn = (double)n, k = p * nn;
    if (k >= nn) return 1.0;
    return gsl_cdf_beta_Pinv(0.5 * (1.0 + level), k + 1.0, nn - k);
}
