/* target.c - the GB 50011-2010 target curve and user target tables (target.h). */
#include "isosweep/target.h"

#include <errno.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

/* ---- GB 50011-2010 --------------------------------------------------------------------- */

int isw_gb_tail_parse(const char *name)
{
    if (strcmp(name, "constant_sd") == 0) return ISW_GB_TAIL_SD;
    if (strcmp(name, "linear") == 0) return ISW_GB_TAIL_LINEAR;
    if (strcmp(name, "clamp") == 0) return ISW_GB_TAIL_CLAMP;
    if (strcmp(name, "none") == 0) return ISW_GB_TAIL_NONE;
    return -1;
}

const char *isw_gb_tail_name(isw_gb_tail tail)
{
    static const char *names[] = {"linear", "clamp", "none", "constant_sd"};
    return (unsigned)tail < sizeof names / sizeof names[0] ? names[tail] : "?";
}

double isw_gb50011_tg_s(const char *site, int group)
{
    /* GB 50011-2010 Table 5.1.4-2: characteristic period Tg (s) */
    static const char *sites[5] = {"I0", "I1", "II", "III", "IV"};
    static const double tg[3][5] = {{0.20, 0.25, 0.35, 0.45, 0.65},
                                    {0.25, 0.30, 0.40, 0.55, 0.75},
                                    {0.30, 0.35, 0.45, 0.65, 0.90}};
    if (group < 1 || group > 3 || !site) return -1.0;
    for (int i = 0; i < 5; i++)
        if (strcmp(site, sites[i]) == 0) return tg[group - 1][i];
    return -1.0;
}

isw_status isw_gb50011_init(isw_gb50011 *gb, const char *site, int group, double zeta, double pga_g,
                            isw_gb_tail tail, isw_err *err)
{
    double tg = isw_gb50011_tg_s(site, group);
    if (tg < 0.0)
        return isw_err_set(err, ISW_ERR_RANGE,
                           "GB 50011: unknown site class '%s' or design group %d (site I0, I1, "
                           "II, III, IV; group 1, 2, 3)",
                           site ? site : "(null)", group);
    if (!(zeta > 0.0 && zeta < 1.0))
        return isw_err_set(err, ISW_ERR_RANGE, "GB 50011: damping ratio %g must be in (0, 1)",
                           zeta);
    if (!(pga_g > 0.0) || !isfinite(pga_g))
        return isw_err_set(err, ISW_ERR_RANGE, "GB 50011: PGA %g g must be > 0", pga_g);
    gb->pga_g = pga_g;
    gb->zeta = zeta;
    gb->tg_s = tg;
    gb->alpha_max = 2.25 * pga_g;
    /* GB 50011-2010 eqs. 5.1.5-1 to 5.1.5-3 */
    gb->gamma = 0.9 + (0.05 - zeta) / (0.3 + 6.0 * zeta);
    double eta1 = 0.02 + (0.05 - zeta) / (4.0 + 32.0 * zeta);
    gb->eta1 = eta1 < 0.0 ? 0.0 : eta1;
    double eta2 = 1.0 + (0.05 - zeta) / (0.08 + 1.6 * zeta);
    gb->eta2 = eta2 < 0.55 ? 0.55 : eta2;
    gb->tail = tail;
    return ISW_OK;
}

double isw_gb50011_sa_g(const isw_gb50011 *gb, double t)
{
    double am = gb->alpha_max, tg = gb->tg_s, e2 = gb->eta2;
    if (!(t >= 0.0)) return NAN;
    if (t > 6.0) {
        if (gb->tail == ISW_GB_TAIL_NONE) return NAN;
        if (gb->tail == ISW_GB_TAIL_SD) /* Sd(T) = Sd(6 s): Sa scales as T^-2 */
            return isw_gb50011_sa_g(gb, 6.0) * (6.0 / t) * (6.0 / t);
        if (gb->tail == ISW_GB_TAIL_CLAMP)
            t = 6.0;
        else if (t > 10.0)
            t = 10.0; /* the linear extension stops at 10 s; constant after */
    }
    double a;
    if (t < 0.1)
        a = (0.45 + (e2 - 0.45) * t / 0.1) * am;
    else if (t <= tg)
        a = e2 * am;
    else if (t <= 5.0 * tg)
        a = pow(tg / t, gb->gamma) * e2 * am;
    else
        a = (e2 * pow(0.2, gb->gamma) - gb->eta1 * (t - 5.0 * tg)) * am;
    return a > 0.0 ? a : 0.0;
}

/* ---- Targets --------------------------------------------------------------------------- */

void isw_target_free(isw_target *t)
{
    if (!t) return;
    isw_free(t->name);
    isw_free(t->period_s);
    isw_free(t->sa_g);
    isw_free(t);
}

isw_status isw_target_gb50011(const char *site, int group, double zeta, double pga_g,
                              isw_gb_tail tail, isw_target **out, isw_err *err)
{
    *out = NULL;
    isw_gb50011 gb;
    isw_status st = isw_gb50011_init(&gb, site, group, zeta, pga_g, tail, err);
    if (st != ISW_OK) return st;
    isw_target *t = isw_calloc(1, sizeof *t);
    char name[128];
    snprintf(name, sizeof name, "GB 50011-2010 site %s group %d zeta %g PGA %g g tail %s", site,
             group, zeta, pga_g, isw_gb_tail_name(tail));
    if (t) t->name = isw_strdup(name);
    if (!t || !t->name) {
        isw_target_free(t);
        return isw_err_set(err, ISW_ERR_NOMEM, "target: out of memory");
    }
    t->kind = ISW_TARGET_GB50011;
    t->gb = gb;
    *out = t;
    return ISW_OK;
}

/* Next line of text[pos..len): sets *line and *llen (without the newline); 0 at the end. */
static int next_line(const char *text, size_t len, size_t *pos, const char **line, size_t *llen)
{
    if (*pos >= len) return 0;
    const char *s = text + *pos;
    const char *nl = memchr(s, '\n', len - *pos);
    size_t n = nl ? (size_t)(nl - s) : len - *pos;
    *line = s;
    *llen = n;
    *pos += n + (nl ? 1 : 0);
    return 1;
}

/* One line of a target table, in buf (modified): '#' starts a comment, commas and tabs
 * separate. A blank line sets *blank; otherwise *tp and *sa are its period and Sa, both
 * finite and > 0 (the interpolation is log-log). */
static isw_status parse_row(char *buf, const char *name, size_t lineno, int *blank, double *tp,
                            double *sa, isw_err *err)
{
    char *hash = strchr(buf, '#');
    if (hash) *hash = '\0';
    for (char *c = buf; *c; c++)
        if (*c == ',' || *c == '\t' || *c == '\r') *c = ' ';
    char *p = buf;
    while (*p == ' ')
        p++;
    *blank = *p == '\0';
    if (*blank) return ISW_OK;
    char *e1 = NULL, *e2 = NULL;
    errno = 0;
    *tp = strtod(p, &e1);
    *sa = e1 != p ? strtod(e1, &e2) : 0.0;
    if (e1 == p || e2 == e1 || errno == ERANGE)
        return isw_err_set(err, ISW_ERR_PARSE, "%s:%zu: expected two numbers 'T_s Sa_g'", name,
                           lineno);
    while (*e2 == ' ')
        e2++;
    if (*e2 != '\0')
        return isw_err_set(err, ISW_ERR_PARSE, "%s:%zu: unexpected text '%s' after two numbers",
                           name, lineno, e2);
    if (!(*tp > 0.0) || !isfinite(*tp) || !(*sa > 0.0) || !isfinite(*sa))
        return isw_err_set(err, ISW_ERR_RANGE,
                           "%s:%zu: period %g s and Sa %g g must be > 0 (log-log "
                           "interpolation)",
                           name, lineno, *tp, *sa);
    return ISW_OK;
}

/* Appends the point (tp, sa) to table t (capacity *cap, grown as needed); the periods must
 * increase. */
static isw_status push_row(isw_target *t, size_t *cap, double tp, double sa, const char *name,
                           size_t lineno, isw_err *err)
{
    if (t->n > 0 && !(tp > t->period_s[t->n - 1]))
        return isw_err_set(err, ISW_ERR_RANGE,
                           "%s:%zu: period %g s is not greater than the previous %g s", name,
                           lineno, tp, t->period_s[t->n - 1]);
    if (t->n == *cap) {
        size_t nc = *cap ? 2 * *cap : 64;
        double *np = isw_realloc(t->period_s, nc * sizeof *np);
        if (np) t->period_s = np;
        double *ns = np ? isw_realloc(t->sa_g, nc * sizeof *ns) : NULL;
        if (ns) t->sa_g = ns;
        if (!np || !ns)
            return isw_err_set(err, ISW_ERR_NOMEM, "%s:%zu: out of memory", name, lineno);
        *cap = nc;
    }
    t->period_s[t->n] = tp;
    t->sa_g[t->n] = sa;
    t->n++;
    return ISW_OK;
}

isw_status isw_target_parse(const char *text, size_t len, const char *name, isw_target **out,
                            isw_err *err)
{
    *out = NULL;
    isw_status st = ISW_OK;
    isw_target *t = isw_calloc(1, sizeof *t);
    size_t cap = 0;
    if (!t || !(t->name = isw_strdup(name))) {
        st = isw_err_set(err, ISW_ERR_NOMEM, "%s: out of memory", name);
        goto done;
    }
    t->kind = ISW_TARGET_TABLE;
    size_t pos = 0, lineno = 0, llen;
    const char *line;
    while (st == ISW_OK && next_line(text, len, &pos, &line, &llen)) {
        char buf[256];
        lineno++;
        if (llen >= sizeof buf) {
            st = isw_err_set(err, ISW_ERR_PARSE, "%s:%zu: line too long", name, lineno);
            break;
        }
        memcpy(buf, line, llen);
        buf[llen] = '\0';
        int blank = 0;
        double tp = 0.0, sa = 0.0;
        st = parse_row(buf, name, lineno, &blank, &tp, &sa, err);
        if (st == ISW_OK && !blank) st = push_row(t, &cap, tp, sa, name, lineno, err);
    }
    if (st == ISW_OK && t->n < 2)
        st = isw_err_set(err, ISW_ERR_PARSE, "%s:%zu: need at least two 'T_s Sa_g' lines, got %zu",
                         name, lineno, t->n);
done:
    if (st == ISW_OK) {
        *out = t;
        t = NULL;
    }
    isw_target_free(t);
    return st;
}

isw_status isw_target_load(const char *path, isw_target **out, isw_err *err)
{
    *out = NULL;
    FILE *fp = fopen(path, "rb");
    if (!fp) return isw_err_set(err, ISW_ERR_IO, "%s: %s", path, strerror(errno));
    char *text = NULL;
    size_t len = 0, cap = 0;
    isw_status st = ISW_OK;
    for (;;) {
        if (len + 4096 > cap) {
            size_t nc = cap ? 2 * cap : 65536;
            if (nc > ((size_t)1 << 30)) {
                st = isw_err_set(err, ISW_ERR_RANGE, "%s: file too large for a target", path);
                break;
            }
            char *nt = isw_realloc(text, nc);
            if (!nt) {
                st = isw_err_set(err, ISW_ERR_NOMEM, "%s: out of memory", path);
                break;
            }
            text = nt;
            cap = nc;
        }
        size_t got = fread(text + len, 1, cap - len, fp);
        len += got;
        if (got == 0) {
            if (ferror(fp)) st = isw_err_set(err, ISW_ERR_IO, "%s: read error", path);
            break;
        }
    }
    fclose(fp);
    if (st == ISW_OK) st = isw_target_parse(text, len, path, out, err);
    isw_free(text);
    return st;
}

double isw_target_sa_g(const isw_target *t, double period_s)
{
    if (t->kind == ISW_TARGET_GB50011) return isw_gb50011_sa_g(&t->gb, period_s);
    if (!(period_s >= t->period_s[0] && period_s <= t->period_s[t->n - 1])) return NAN;
    size_t lo = 0, hi = t->n - 1;
    while (hi - lo > 1) {
        size_t mid = (lo + hi) / 2;
        if (t->period_s[mid] <= period_s)
            lo = mid;
        else
            hi = mid;
    }
    if (period_s == t->period_s[lo]) return t->sa_g[lo];
    if (period_s == t->period_s[hi]) return t->sa_g[hi];
    double x = log(period_s / t->period_s[lo]) / log(t->period_s[hi] / t->period_s[lo]);
    return t->sa_g[lo] * exp(x * log(t->sa_g[hi] / t->sa_g[lo]));
}
