/* record.c - ground-motion record objects, the text readers (PEER NGA .AT2 in both header
 * styles, two-column "time acc", one-column with a given dt) and writers, the record hash, and
 * the record measures (PGV, PGD, Arias intensity, D5-95). Samples are stored in g. The format
 * rules are in record.h. Readers stream line by line so that a huge file is rejected at the
 * limit instead of being read into memory. */
#include "isosweep/record.h"
#include "isosweep/units.h"

#include <errno.h>
#include <float.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

#define XXH_STATIC_LINKING_ONLY
#include <xxhash.h>

isw_record_opts isw_record_opts_default(void)
{
    isw_record_opts o = {.format = ISW_FMT_AUTO,
                         .dt_s = 0.0,
                         .unit_g = 1.0,
                         .unit = ISW_UNIT_G,
                         .max_pga_g = 0.0,
                         .max_npts = 0};
    return o;
}

/* Samples per g-sample: the unit's size in m/s^2 over g (g itself: 1). */
static const char *const unit_names[] = {"g", "m/s2", "cm/s2", "mm/s2", "factor"};
static const char *const unit_spelled[] = {"g", "m/s^2", "cm/s^2", "mm/s^2", "factor"};
static const double unit_mps2[] = {0.0, 1.0, 0.01, 0.001};

int isw_record_unit_parse(const char *name)
{
    if (strcasecmp(name, "gal") == 0) return ISW_UNIT_CMPS2;
    for (int i = 0; i < ISW_UNIT_FACTOR; i++)
        if (strcasecmp(name, unit_names[i]) == 0) return i;
    return -1;
}

const char *isw_record_unit_name(isw_record_unit u)
{
    return (unsigned)u <= ISW_UNIT_FACTOR ? unit_names[u] : "unknown";
}

static double unit_factor(isw_record_unit u, double g_mps2)
{
    return u == ISW_UNIT_G ? 1.0 : unit_mps2[u] / g_mps2;
}

isw_status isw_record_opts_unit(isw_record_opts *o, const char *name, double g_mps2, isw_err *err)
{
    int u = isw_record_unit_parse(name);
    if (u < 0)
        return isw_err_set(err, ISW_ERR_USAGE, "unit '%s' is not one of " ISW_RECORD_UNITS, name);
    if (!(g_mps2 > 0) || !isfinite(g_mps2))
        return isw_err_set(err, ISW_ERR_USAGE, "g = %g m/s^2 must be > 0", g_mps2);
    o->unit = (isw_record_unit)u;
    o->unit_g = unit_factor(o->unit, g_mps2);
    return ISW_OK;
}

/* A PGA as read above the limit is refused with the unit that would have made it plausible:
 * the coarsest unit finer than the one used that brings the PGA within the limit (g taken as
 * ISW_G_MPS2 for the suggestion; the ratios between units are what matter). */
static isw_status check_pga(const char *name, const isw_record *rec, const isw_record_opts *o,
                            isw_err *err)
{
    double lim = o->max_pga_g > 0 ? o->max_pga_g : ISW_RECORD_MAX_PGA_G;
    double pga = isw_record_pga_g(rec);
    if (pga <= lim) return ISW_OK;
    double raw = pga / o->unit_g; /* the file's own numbers */
    const char *as = o->unit == ISW_UNIT_FACTOR ? "with the given factor" : NULL;
    char asbuf[48];
    if (!as) {
        snprintf(asbuf, sizeof asbuf, "in %s", unit_spelled[o->unit]);
        as = asbuf;
    }
    int hint = -1;
    for (int u = ISW_UNIT_G; u < ISW_UNIT_FACTOR && hint < 0; u++) {
        double f = unit_factor((isw_record_unit)u, ISW_G_MPS2);
        if (f < o->unit_g * (1 - 1e-9) && raw * f <= lim) hint = u;
    }
    if (hint < 0)
        return isw_err_set(err, ISW_ERR_RANGE,
                           "%s: PGA %.3g g as read %s: implausible (limit %g g), and no unit "
                           "makes it plausible; is it a ground-motion record?",
                           name, pga, as, lim);
    return isw_err_set(err, ISW_ERR_RANGE,
                       "%s: PGA %.3g g as read %s: implausible (limit %g g); is the file in "
                       "%s? (unit = %s, or --unit %s; PGA %.3g g)",
                       name, pga, as, lim, unit_spelled[hint], unit_names[hint], unit_names[hint],
                       raw * unit_factor((isw_record_unit)hint, ISW_G_MPS2));
}

/* ---- line source: a FILE or a memory buffer, one line at a time ------------------------------ */

typedef struct lsrc {
    FILE *fp;
    const char *mem;
    size_t len, pos;
    const char *name;
    long lineno;
    long long nbytes;
    char buf[ISW_RECORD_MAX_LINE + 2];
} lsrc;

/* 1: a line in s->buf (line end stripped), 0: end of input, -1: error (err set). */
static int lsrc_next(lsrc *s, isw_err *err)
{
    size_t n = 0;
    int got = 0;
    for (;;) {
        int c;
        if (s->fp) {
            c = getc(s->fp);
            if (c == EOF) {
                if (ferror(s->fp)) {
                    isw_err_set(err, ISW_ERR_IO, "%s:%ld: read error: %s", s->name, s->lineno + 1,
                                strerror(errno));
                    return -1;
                }
                break;
            }
        } else {
            if (s->pos >= s->len) break;
            c = (unsigned char)s->mem[s->pos++];
        }
        got = 1;
        if (++s->nbytes > ISW_RECORD_MAX_BYTES) {
            isw_err_set(err, ISW_ERR_PARSE, "%s:%ld: file larger than %lld bytes: not a record",
                        s->name, s->lineno + 1, (long long)ISW_RECORD_MAX_BYTES);
            return -1;
        }
        if (c == '\n') break;
        if (c == '\0') {
            isw_err_set(err, ISW_ERR_PARSE, "%s:%ld: NUL byte: binary data, not a text record",
                        s->name, s->lineno + 1);
            return -1;
        }
        if (n >= ISW_RECORD_MAX_LINE + 1) {
            isw_err_set(err, ISW_ERR_PARSE, "%s:%ld: line longer than %d bytes", s->name,
                        s->lineno + 1, ISW_RECORD_MAX_LINE);
            return -1;
        }
        s->buf[n++] = (char)c;
    }
    if (!got) return 0;
    if (n > 0 && s->buf[n - 1] == '\r') n--;
    if (n > ISW_RECORD_MAX_LINE) {
        isw_err_set(err, ISW_ERR_PARSE, "%s:%ld: line longer than %d bytes", s->name, s->lineno + 1,
                    ISW_RECORD_MAX_LINE);
        return -1;
    }
    s->buf[n] = '\0';
    s->lineno++;
    return 1;
}

static int lsrc_rewind(lsrc *s, isw_err *err)
{
    s->lineno = 0;
    s->nbytes = 0;
    s->pos = 0;
    if (s->fp && fseek(s->fp, 0L, SEEK_SET) != 0) {
        isw_err_set(err, ISW_ERR_IO, "%s: cannot rewind: %s", s->name, strerror(errno));
        return -1;
    }
    return 0;
}

/* ---- tokens and numbers ---------------------------------------------------------------------- */

static int is_blank(char c)
{
    return c == ' ' || c == '\t' || c == '\f' || c == '\v';
}

static int blank_or_comment(const char *line)
{
    while (is_blank(*line))
        line++;
    return *line == '\0' || *line == '#';
}

/* Length of the decimal number at p ([+-] digits [. digits] [eEdD [+-] digits]), 0 if none.
 * Fills the number's digit statistics: decimals (digits after the point minus the exponent),
 * significant digits, and whether it had an exponent. */
typedef struct numinfo {
    int decimals, sig, has_exp;
} numinfo;

static size_t scan_number(const char *p, numinfo *ni)
{
    size_t i = 0;
    int ndig = 0, frac = 0, sig = 0, lead = 1;
    long ex = 0;
    if (p[i] == '+' || p[i] == '-') i++;
    while (p[i] >= '0' && p[i] <= '9') {
        if (p[i] != '0' || !lead) {
            lead = 0;
            sig++;
        }
        i++;
        ndig++;
    }
    if (p[i] == '.') {
        i++;
        while (p[i] >= '0' && p[i] <= '9') {
            if (p[i] != '0' || !lead) {
                lead = 0;
                sig++;
            }
            i++;
            ndig++;
            frac++;
        }
    }
    if (ndig == 0) return 0;
    ni->has_exp = 0;
    if (p[i] == 'e' || p[i] == 'E' || p[i] == 'd' || p[i] == 'D') {
        size_t j = i + 1;
        int neg = 0;
        if (p[j] == '+' || p[j] == '-') neg = p[j++] == '-';
        if (p[j] >= '0' && p[j] <= '9') {
            while (p[j] >= '0' && p[j] <= '9') {
                if (ex < 100000) ex = ex * 10 + (p[j] - '0');
                j++;
            }
            ex = neg ? -ex : ex;
            ni->has_exp = 1;
            i = j;
        }
    }
    long dec = frac - ex;
    ni->decimals = dec > 400 ? 400 : dec < -400 ? -400 : (int)dec;
    ni->sig = sig > 0 ? sig : 1;
    return i;
}

/* Convert the n characters at p (a scanned number, within one line) to a double; Fortran D
 * exponents allowed. */
static double to_double(const char *p, size_t n)
{
    char tmp[ISW_RECORD_MAX_LINE + 1];
    if (n >= sizeof tmp) n = sizeof tmp - 1;
    memcpy(tmp, p, n);
    tmp[n] = '\0';
    for (size_t i = 0; i < n; i++)
        if (tmp[i] == 'd' || tmp[i] == 'D') tmp[i] = 'e';
    return strtod(tmp, NULL);
}

static int starts_nonfinite(const char *t)
{
    if (*t == '+' || *t == '-') t++;
    return strncasecmp(t, "nan", 3) == 0 || strncasecmp(t, "inf", 3) == 0;
}

/* Copy a token for a message, quoted by the caller, at most 40 characters. */
static void token_text(const char *p, char *out, size_t outlen)
{
    size_t n = 0;
    while (p[n] && !is_blank(p[n]) && p[n] != ',' && n + 4 < outlen && n < 40)
        n++;
    memcpy(out, p, n);
    out[n] = '\0';
    if (p[n] && !is_blank(p[n]) && p[n] != ',') strcat(out, "...");
}

/* Parse the numbers of a line into vals (at most maxv; the count goes to *nv, which may exceed
 * maxv: then only the first maxv are stored). commas: ',' separates like a blank. touching:
 * split "1E-03-2E-03". Returns 0, or -1 with err set ("name:line: ..."). */
static int parse_numbers(const char *line, const lsrc *s, int commas, int touching, double *vals,
                         size_t maxv, size_t *nv, numinfo *infos, isw_err *err)
{
    const char *p = line;
    size_t count = 0;
    for (;;) {
        while (is_blank(*p) || (commas && *p == ','))
            p++;
        if (*p == '\0') break;
        numinfo ni = {0, 0, 0};
        size_t n = scan_number(p, &ni);
        char tok[64];
        int bad = n == 0;
        if (!bad) {
            char next = p[n];
            int sep = next == '\0' || is_blank(next) || (commas && next == ',');
            int split = touching && ni.has_exp && (next == '-' || next == '+');
            bad = !sep && !split;
        }
        if (bad) {
            token_text(p, tok, sizeof tok);
            if (starts_nonfinite(p))
                isw_err_set(err, ISW_ERR_PARSE, "%s:%ld: non-finite value '%s'", s->name, s->lineno,
                            tok);
            else
                isw_err_set(err, ISW_ERR_PARSE, "%s:%ld: non-numeric token '%s'", s->name,
                            s->lineno, tok);
            return -1;
        }
        double v = to_double(p, n);
        if (!isfinite(v)) {
            token_text(p, tok, sizeof tok);
            isw_err_set(err, ISW_ERR_PARSE, "%s:%ld: value '%s' overflows a double (Inf)", s->name,
                        s->lineno, tok);
            return -1;
        }
        if (count < maxv) {
            vals[count] = v;
            if (infos) infos[count] = ni;
        }
        count++;
        p += n;
    }
    *nv = count;
    return 0;
}

/* ---- growable aligned sample buffers --------------------------------------------------------- */

typedef struct dvec {
    double *v;
    size_t n, cap;
} dvec;

static int dvec_push(dvec *d, double x)
{
    if (d->n == d->cap) {
        size_t cap = d->cap ? d->cap * 2 : 4096;
        double *nv = isw_alloc_aligned(cap * sizeof(double));
        if (!nv) return -1;
        if (d->n) memcpy(nv, d->v, d->n * sizeof(double));
        isw_free(d->v);
        d->v = nv;
        d->cap = cap;
    }
    d->v[d->n++] = x;
    return 0;
}

typedef struct lvec {
    long *v;
    size_t n, cap;
} lvec;

static int lvec_push(lvec *d, long x)
{
    if (d->n == d->cap) {
        size_t cap = d->cap ? d->cap * 2 : 4096;
        long *nv = isw_realloc(d->v, cap * sizeof(long));
        if (!nv) return -1;
        d->v = nv;
        d->cap = cap;
    }
    d->v[d->n++] = x;
    return 0;
}

/* ---- format readers -------------------------------------------------------------------------- */

typedef struct rdctx {
    lsrc *s;
    size_t max_npts;
    double unit_g;
    double dt_opt;
    dvec acc;
    double dt_s;
} rdctx;

static isw_status nomem(const rdctx *c, isw_err *err)
{
    return isw_err_set(err, ISW_ERR_NOMEM, "%s:%ld: out of memory", c->s->name, c->s->lineno);
}

static isw_status too_many(const rdctx *c, isw_err *err)
{
    return isw_err_set(err, ISW_ERR_PARSE, "%s:%ld: more than %zu samples: file too large",
                       c->s->name, c->s->lineno, c->max_npts);
}

/* Find a case-insensitive keyword (not inside a longer word); returns a pointer after it. */
static const char *find_key(const char *line, const char *key)
{
    size_t k = strlen(key);
    for (const char *p = line; *p; p++) {
        if (strncasecmp(p, key, k) != 0) continue;
        int before = p > line && ((p[-1] >= 'A' && p[-1] <= 'Z') || (p[-1] >= 'a' && p[-1] <= 'z'));
        char a = p[k];
        int after = (a >= 'A' && a <= 'Z') || (a >= 'a' && a <= 'z');
        if (!before && !after) return p + k;
    }
    return NULL;
}

/* The value after "KEY" [blanks] [=|:] [blanks]; returns 0 and *v, or -1. */
static int key_value(const char *line, const char *key, double *v, char *tok, size_t toklen)
{
    const char *p = find_key(line, key);
    if (!p) return -1;
    while (is_blank(*p))
        p++;
    if (*p == '=' || *p == ':') p++;
    while (is_blank(*p))
        p++;
    numinfo ni;
    size_t n = scan_number(p, &ni);
    token_text(p, tok, toklen);
    if (n == 0) return -2;
    *v = to_double(p, n);
    return 0;
}

typedef enum { HDR_NONE = 0, HDR_NGAW2, HDR_OLD } hdr_style;

/* Recognise an AT2 header line. On HDR_*, *npts_d and *dt are the raw values (checked by the
 * caller, so that "NPTS=0" is reported as a bad value rather than a missing header). */
static hdr_style at2_header(const char *line, double *npts_d, double *dt)
{
    char tok[64];
    if (find_key(line, "NPTS")) {
        double a = 0, b = 0;
        if (key_value(line, "NPTS", &a, tok, sizeof tok) == 0 &&
            key_value(line, "DT", &b, tok, sizeof tok) == 0) {
            *npts_d = a;
            *dt = b;
            return HDR_NGAW2;
        }
    }
    /* Older style: the line starts with an integer and a number. */
    const char *p = line;
    while (is_blank(*p))
        p++;
    numinfo ni;
    size_t n = scan_number(p, &ni);
    if (n == 0 || !(is_blank(p[n]) || p[n] == ',')) return HDR_NONE;
    for (size_t i = 0; i < n; i++)
        if (!(p[i] >= '0' && p[i] <= '9')) return HDR_NONE;
    double a = to_double(p, n);
    p += n;
    while (is_blank(*p) || *p == ',')
        p++;
    size_t m = scan_number(p, &ni);
    if (m == 0 || !(p[m] == '\0' || is_blank(p[m]) || p[m] == ',')) return HDR_NONE;
    *npts_d = a;
    *dt = to_double(p, m);
    return HDR_OLD;
}

static isw_status read_at2(rdctx *c, isw_err *err)
{
    lsrc *s = c->s;
    int r = 0;
    for (int i = 0; i < 4; i++) {
        r = lsrc_next(s, err);
        if (r < 0) return err ? err->code : ISW_ERR_PARSE;
        if (r == 0) {
            if (s->lineno == 0)
                return isw_err_set(err, ISW_ERR_PARSE, "%s:1: empty file: no AT2 header", s->name);
            return isw_err_set(err, ISW_ERR_PARSE,
                               "%s:%ld: missing AT2 header: the file ends before line 4 "
                               "(NPTS=..., DT=...)",
                               s->name, s->lineno);
        }
    }
    double npts_d = 0, dt = 0;
    if (at2_header(s->buf, &npts_d, &dt) == HDR_NONE)
        return isw_err_set(err, ISW_ERR_PARSE,
                           "%s:4: missing AT2 header: expected 'NPTS= n, DT= s' or 'n dt' on "
                           "line 4",
                           s->name);
    if (!(npts_d >= 1) || npts_d != floor(npts_d))
        return isw_err_set(err, ISW_ERR_PARSE, "%s:4: NPTS %g must be a positive integer", s->name,
                           npts_d);
    if (npts_d > (double)c->max_npts)
        return isw_err_set(err, ISW_ERR_PARSE,
                           "%s:4: NPTS %.0f is more than %zu samples: "
                           "file too large",
                           s->name, npts_d, c->max_npts);
    if (!(dt > 0) || !isfinite(dt))
        return isw_err_set(err, ISW_ERR_PARSE, "%s:4: DT %g must be > 0", s->name, dt);
    size_t npts = (size_t)npts_d;
    c->dt_s = dt;
    double vals[ISW_RECORD_MAX_LINE / 2 + 1];
    while ((r = lsrc_next(s, err)) == 1) {
        size_t nv = 0;
        if (parse_numbers(s->buf, s, 0, 1, vals, sizeof vals / sizeof vals[0], &nv, NULL, err))
            return err ? err->code : ISW_ERR_PARSE;
        for (size_t i = 0; i < nv; i++) {
            if (c->acc.n == npts)
                return isw_err_set(err, ISW_ERR_PARSE, "%s:%ld: more values than NPTS=%zu", s->name,
                                   s->lineno, npts);
            if (dvec_push(&c->acc, vals[i] * c->unit_g)) return nomem(c, err);
        }
    }
    if (r < 0) return err ? err->code : ISW_ERR_PARSE;
    if (c->acc.n < npts)
        return isw_err_set(err, ISW_ERR_PARSE, "%s:%ld: only %zu values, NPTS=%zu", s->name,
                           s->lineno, c->acc.n, npts);
    return ISW_OK;
}

static long ipow10_floor(double x)
{
    return (long)floor(log10(x));
}

/* The time column of a two-column record as read: each time's line (for the messages) and the
 * most decimals and significant digits printed, which set the tolerance of a uniform step. */
typedef struct tcol {
    dvec t;
    lvec lines;
    int maxdec, maxsig;
} tcol;

/* The data lines of a one- or two-column record (ncol numbers each): accelerations into c->acc,
 * times into tc, which must increase. Stops at the first bad line with its message. */
static isw_status read_rows(rdctx *c, int ncol, tcol *tc, isw_err *err)
{
    lsrc *s = c->s;
    int r;
    while ((r = lsrc_next(s, err)) == 1) {
        if (blank_or_comment(s->buf)) continue;
        double v[3];
        numinfo ni[3];
        size_t nv = 0;
        if (parse_numbers(s->buf, s, 1, 0, v, 3, &nv, ni, err))
            return err ? err->code : ISW_ERR_PARSE;
        if ((int)nv != ncol)
            return isw_err_set(err, ISW_ERR_PARSE,
                               ncol == 2 ? "%s:%ld: expected 2 numbers (time acc), found %zu"
                                         : "%s:%ld: expected 1 number (one-column record), "
                                           "found %zu",
                               s->name, s->lineno, nv);
        if (c->acc.n == c->max_npts) return too_many(c, err);
        if (ncol == 2) {
            if (tc->t.n > 0 && !(v[0] > tc->t.v[tc->t.n - 1]))
                return isw_err_set(err, ISW_ERR_PARSE,
                                   "%s:%ld: time %.17g is not after the previous %.17g: time "
                                   "must increase",
                                   s->name, s->lineno, v[0], tc->t.v[tc->t.n - 1]);
            tc->maxdec = ni[0].decimals > tc->maxdec ? ni[0].decimals : tc->maxdec;
            tc->maxsig = ni[0].sig > tc->maxsig ? ni[0].sig : tc->maxsig;
            if (dvec_push(&tc->t, v[0]) || lvec_push(&tc->lines, s->lineno)) return nomem(c, err);
        }
        if (dvec_push(&c->acc, v[ncol - 1] * c->unit_g)) return nomem(c, err);
    }
    if (r < 0) return err ? err->code : ISW_ERR_PARSE;
    return ISW_OK;
}

/* c->dt_s of a two-column record from its times (at least one): the step must be uniform
 * within record.h's tolerance, measured from the least-squares line t = tm + b (i - im), not
 * the end points, so that rounding of the first and last times does not tilt the reference;
 * the worst line is reported, since that is where the step is wrong. */
static isw_status txt_step(rdctx *c, const tcol *tc, isw_err *err)
{
    lsrc *s = c->s;
    const double *t = tc->t.v;
    size_t n = tc->t.n;
    if (n < 2)
        return isw_err_set(err, ISW_ERR_PARSE,
                           "%s:%ld: a two-column record needs at least 2 samples to give dt",
                           s->name, tc->lines.v[0]);
    double dt = (t[n - 1] - t[0]) / (double)(n - 1);
    if (!(dt > 0) || !isfinite(dt))
        return isw_err_set(err, ISW_ERR_PARSE, "%s:%ld: time step %g must be > 0", s->name,
                           tc->lines.v[n - 1], dt);
    double im = 0.5 * (double)(n - 1), tm = 0.0, sit = 0.0;
    for (size_t i = 0; i < n; i++)
        tm += t[i];
    tm /= (double)n;
    for (size_t i = 0; i < n; i++)
        sit += ((double)i - im) * (t[i] - tm);
    double nn = (double)n;
    double b = sit / (nn * (nn * nn - 1.0) / 12.0);
    double qdec = pow(10.0, -(double)tc->maxdec);
    size_t worst = 0;
    double worst_ratio = -1.0, worst_dev = 0.0, worst_tol = 0.0;
    for (size_t i = 0; i < n; i++) {
        double ti = t[i];
        double qsig =
            ti != 0.0 ? pow(10.0, (double)(ipow10_floor(fabs(ti)) - tc->maxsig + 1)) : 0.0;
        double q = qdec > qsig ? qdec : qsig;
        double tol = 1e-6 * dt + q + 8.0 * DBL_EPSILON * fabs(ti);
        tol = tol < 0.25 * dt ? tol : 0.25 * dt;
        double dev = ti - (tm + b * ((double)i - im));
        if (fabs(dev) / tol > worst_ratio) {
            worst_ratio = fabs(dev) / tol;
            worst = i;
            worst_dev = dev;
            worst_tol = tol;
        }
    }
    if (worst_ratio > 1.0)
        return isw_err_set(err, ISW_ERR_PARSE,
                           "%s:%ld: non-uniform time step: time %.10g is %.3g s off the uniform "
                           "grid of step %.10g s (tolerance %.3g s)",
                           s->name, tc->lines.v[worst], t[worst], worst_dev, dt, worst_tol);
    /* Exactly printed times give dt from the end points (0.005, not 0.005000000000000001);
     * coarsely rounded ones (%.3f of a 0.0025 s grid) the far better least-squares slope. */
    c->dt_s = fabs(b - dt) <= 1e-9 * dt ? dt : b;
    return ISW_OK;
}

/* A one-column (ncol 1: dt from the caller's option) or two-column (time, acceleration) text
 * record into c. */
static isw_status read_txt(rdctx *c, int ncol, isw_err *err)
{
    lsrc *s = c->s;
    tcol tc = {.maxdec = -400, .maxsig = 1};
    isw_status st = read_rows(c, ncol, &tc, err);
    if (st == ISW_OK && c->acc.n == 0)
        st = isw_err_set(err, ISW_ERR_PARSE, "%s:%ld: empty file: no samples", s->name,
                         s->lineno > 0 ? s->lineno : 1);
    if (st == ISW_OK) {
        if (ncol == 1)
            c->dt_s = c->dt_opt;
        else
            st = txt_step(c, &tc, err);
    }
    isw_free(tc.t.v);
    isw_free(tc.lines.v);
    return st;
}

/* ---- the text formats: one row each ------------------------------------------------------- */

/* What detection looks at: the first data line, and line 4 when that one is text. */
typedef struct probe {
    size_t nv;      /* numbers on the first data line when it holds only numbers, else 0 */
    int at2_header; /* line 4 is an AT2 header (NPTS=..., DT=...) */
} probe;

static int detect_at2(const probe *p)
{
    return p->at2_header;
}

static int detect_txt2(const probe *p)
{
    return p->nv == 2;
}

static int detect_txt1(const probe *p)
{
    return p->nv == 1;
}

static isw_status read_txt2(rdctx *c, isw_err *err)
{
    return read_txt(c, 2, err);
}

static isw_status read_txt1(rdctx *c, isw_err *err)
{
    return read_txt(c, 1, err);
}

/* The shortest %.{15,16,17}g (or E) text that reads back as v. */
static void fmt_exact(char *buf, size_t len, double v, char conv)
{
    for (int p = 15; p <= 17; p++) {
        if (conv == 'E')
            snprintf(buf, len, "%.*E", p - 1, v);
        else
            snprintf(buf, len, "%.*g", p, v);
        if (strtod(buf, NULL) == v) return;
    }
}

/* "time acc" lines, time = i * dt_s. */
static void write_txt2(FILE *fp, const isw_record *rec)
{
    char a[40], b[40];
    for (size_t i = 0; i < rec->npts; i++) {
        fmt_exact(a, sizeof a, (double)i * rec->dt_s, 'g');
        fmt_exact(b, sizeof b, rec->acc_g[i], 'g');
        fprintf(fp, "%s %s\n", a, b);
    }
}

/* An NGA-style file: four header lines, then five samples a line. */
static void write_at2(FILE *fp, const isw_record *rec)
{
    char a[40], b[40];
    fmt_exact(a, sizeof a, rec->dt_s, 'g');
    fprintf(fp,
            "isosweep record %s\nsource: %s\nACCELERATION TIME SERIES IN UNITS OF G\n"
            "NPTS= %zu, DT= %s SEC\n",
            rec->name, rec->source, rec->npts, a);
    for (size_t i = 0; i < rec->npts; i++) {
        fmt_exact(b, sizeof b, rec->acc_g[i], 'E');
        fprintf(fp, "%s%24s", i % 5 ? "" : (i ? "\n" : ""), b);
    }
    fputc('\n', fp);
}

/* The record formats, by isw_record_format: the name (job files, options, messages), whether
 * content is of this format (AUTO tries the rows in order), its reader and its writer (NULL:
 * not written). Adding a format is one row here, its enum value and its functions. */
typedef struct fmt_row {
    const char *name;
    int (*detect)(const probe *p);
    isw_status (*read)(rdctx *c, isw_err *err);
    void (*write)(FILE *fp, const isw_record *rec);
} fmt_row;

static const fmt_row formats[ISW_NFMTS] = {
    [ISW_FMT_AUTO] = {"auto", NULL, NULL, NULL},
    [ISW_FMT_AT2] = {"at2", detect_at2, read_at2, write_at2},
    [ISW_FMT_TXT2] = {"txt2", detect_txt2, read_txt2, write_txt2},
    [ISW_FMT_TXT1] = {"txt1", detect_txt1, read_txt1, NULL},
};

int isw_record_format_parse(const char *name)
{
    for (int i = 0; i < ISW_NFMTS; i++)
        if (strcmp(name, formats[i].name) == 0) return i;
    return -1;
}

const char *isw_record_format_name(isw_record_format f)
{
    return (unsigned)f < ISW_NFMTS ? formats[f].name : "unknown";
}

int isw_record_format_writable(isw_record_format f)
{
    return (unsigned)f < ISW_NFMTS && formats[f].write != NULL;
}

isw_record_format_text isw_record_formats(const char *sep, int writable)
{
    isw_record_format_text t = {""};
    size_t n = 0, cap = sizeof t.s;
    for (int i = 0; i < ISW_NFMTS; i++) {
        if (writable && !formats[i].write) continue;
        int w = snprintf(t.s + n, cap - n, "%s%s", n ? sep : "", formats[i].name);
        if (w > 0) n += (size_t)w;
        if (n >= cap) n = cap - 1;
    }
    return t;
}

/* What detection needs of s: the first data line's numbers, and line 4 when that line is text
 * (first: the first data line's number; *firstline: its start, for messages). */
static isw_status probe_of(lsrc *s, probe *pr, long *first, char *firstline, size_t cap,
                           isw_err *err)
{
    int r;
    memset(pr, 0, sizeof *pr);
    while ((r = lsrc_next(s, err)) == 1) {
        if (blank_or_comment(s->buf)) continue;
        *first = s->lineno;
        break;
    }
    if (r < 0) return err ? err->code : ISW_ERR_PARSE;
    if (r == 0)
        return isw_err_set(err, ISW_ERR_PARSE, "%s:%ld: empty file: no samples", s->name,
                           s->lineno > 0 ? s->lineno : 1);
    double v[3];
    size_t nv = 0;
    isw_err tmp = {0};
    if (parse_numbers(s->buf, s, 1, 0, v, 3, &nv, NULL, &tmp) == 0 && (nv == 1 || nv == 2)) {
        pr->nv = nv;
        return ISW_OK;
    }
    if (tmp.code == ISW_OK) /* all numbers, but 3 or more of them */
        return isw_err_set(err, ISW_ERR_PARSE,
                           "%s:%ld: not a ground-motion record: %zu numbers on the first data "
                           "line (1 or 2 expected; or give the format)",
                           s->name, *first, nv);
    snprintf(firstline, cap, "%.60s", s->buf);
    while (s->lineno < 4 && (r = lsrc_next(s, err)) == 1)
        ;
    if (r < 0) return err ? err->code : ISW_ERR_PARSE;
    double a, b;
    pr->at2_header = s->lineno == 4 && at2_header(s->buf, &a, &b) != HDR_NONE;
    return ISW_OK;
}

/* The format of the content by the AUTO rules: the first row that detects it; s is rewound by
 * the caller. */
static isw_status detect(lsrc *s, isw_record_format *fmt, isw_err *err)
{
    probe pr;
    long first = 0;
    char firstline[96] = "";
    isw_status st = probe_of(s, &pr, &first, firstline, sizeof firstline, err);
    if (st != ISW_OK) return st;
    for (int i = 0; i < ISW_NFMTS; i++)
        if (formats[i].detect && formats[i].detect(&pr)) {
            *fmt = (isw_record_format)i;
            return ISW_OK;
        }
    return isw_err_set(err, ISW_ERR_PARSE,
                       "%s:%ld: not a ground-motion record: text line '%.40s' and no AT2 header "
                       "(NPTS=..., DT=...) on line 4 (a text header of a two-column file must "
                       "start with '#')",
                       s->name, first, firstline);
}

/* The file stem: basename without its last extension. */
static char *stem_of(const char *path)
{
    const char *b = strrchr(path, '/');
    b = b ? b + 1 : path;
    const char *dot = strrchr(b, '.');
    size_t n = dot && dot != b ? (size_t)(dot - b) : strlen(b);
    char *s = isw_alloc(n + 1);
    if (s) {
        memcpy(s, b, n);
        s[n] = '\0';
    }
    return s;
}

static isw_status read_any(lsrc *s, const isw_record_opts *o, isw_record **out, isw_err *err)
{
    isw_record_opts def = isw_record_opts_default();
    if (!o) o = &def;
    *out = NULL;
    if (!(o->unit_g > 0) || !isfinite(o->unit_g))
        return isw_err_set(err, ISW_ERR_USAGE, "%s: unit factor %g must be > 0", s->name,
                           o->unit_g);
    if (!(o->max_pga_g >= 0))
        return isw_err_set(err, ISW_ERR_USAGE, "%s: PGA limit %g g must be >= 0", s->name,
                           o->max_pga_g);
    if ((unsigned)o->unit > ISW_UNIT_FACTOR)
        return isw_err_set(err, ISW_ERR_USAGE, "%s: unknown unit %d", s->name, (int)o->unit);
    isw_record_format fmt = o->format;
    if ((unsigned)fmt >= ISW_NFMTS)
        return isw_err_set(err, ISW_ERR_USAGE, "%s: unknown record format %d", s->name, (int)fmt);
    if (fmt == ISW_FMT_AUTO) {
        isw_status st = detect(s, &fmt, err);
        if (st != ISW_OK) return st;
        if (lsrc_rewind(s, err)) return ISW_ERR_IO;
    }
    if (fmt == ISW_FMT_TXT1 && (!(o->dt_s > 0) || !isfinite(o->dt_s)))
        return isw_err_set(err, ISW_ERR_USAGE,
                           "%s: a one-column record needs its time step (dt > 0, e.g. --dt)",
                           s->name);
    rdctx c = {.s = s,
               .max_npts = o->max_npts && o->max_npts < ISW_RECORD_MAX_NPTS ? o->max_npts
                                                                            : ISW_RECORD_MAX_NPTS,
               .unit_g = o->unit_g,
               .dt_opt = o->dt_s};
    isw_status st = formats[fmt].read(&c, err);
    if (st == ISW_OK && c.acc.n > c.max_npts) st = too_many(&c, err);
    if (st == ISW_OK) {
        isw_record *rec = isw_calloc(1, sizeof *rec);
        char *nm = stem_of(s->name), *src = isw_strdup(s->name);
        if (!rec || !nm || !src) {
            isw_free(rec);
            isw_free(nm);
            isw_free(src);
            st = isw_err_set(err, ISW_ERR_NOMEM, "%s: out of memory", s->name);
        } else {
            rec->name = nm;
            rec->source = src;
            rec->dt_s = c.dt_s;
            rec->npts = c.acc.n;
            rec->acc_g = c.acc.v; /* ownership moves to the record */
            c.acc.v = NULL;
            st = check_pga(s->name, rec, o, err);
            if (st == ISW_OK)
                *out = rec;
            else
                isw_record_free(rec);
        }
    }
    isw_free(c.acc.v);
    return st;
}

static isw_status open_src(const char *path, lsrc *s, isw_err *err)
{
    memset(s, 0, offsetof(lsrc, buf));
    s->name = path;
    s->fp = fopen(path, "rb");
    if (!s->fp) return isw_err_set(err, ISW_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
    struct stat sb;
    if (fstat(fileno(s->fp), &sb) == 0) {
        if (S_ISDIR(sb.st_mode)) {
            fclose(s->fp);
            s->fp = NULL;
            return isw_err_set(err, ISW_ERR_IO, "%s: is a directory, not a record file", path);
        }
        if (S_ISREG(sb.st_mode) && (long long)sb.st_size > ISW_RECORD_MAX_BYTES) {
            fclose(s->fp);
            s->fp = NULL;
            return isw_err_set(err, ISW_ERR_PARSE,
                               "%s:1: file of %lld bytes is larger than %lld: not a record", path,
                               (long long)sb.st_size, (long long)ISW_RECORD_MAX_BYTES);
        }
    }
    return ISW_OK;
}

isw_status isw_record_load(const char *path, const isw_record_opts *o, isw_record **out,
                           isw_err *err)
{
    *out = NULL;
    lsrc *s = isw_alloc(sizeof *s);
    if (!s) return isw_err_set(err, ISW_ERR_NOMEM, "%s: out of memory", path);
    isw_status st = open_src(path, s, err);
    if (st == ISW_OK) {
        st = read_any(s, o, out, err);
        fclose(s->fp);
    }
    isw_free(s);
    return st;
}

isw_status isw_record_parse(const char *text, size_t len, const char *name,
                            const isw_record_opts *o, isw_record **out, isw_err *err)
{
    *out = NULL;
    lsrc *s = isw_alloc(sizeof *s);
    if (!s) return isw_err_set(err, ISW_ERR_NOMEM, "%s: out of memory", name);
    memset(s, 0, offsetof(lsrc, buf));
    s->mem = text;
    s->len = len;
    s->name = name;
    isw_status st = read_any(s, o, out, err);
    isw_free(s);
    return st;
}

isw_status isw_record_detect(const char *path, isw_record_format *fmt, isw_err *err)
{
    lsrc *s = isw_alloc(sizeof *s);
    if (!s) return isw_err_set(err, ISW_ERR_NOMEM, "%s: out of memory", path);
    isw_status st = open_src(path, s, err);
    if (st == ISW_OK) {
        st = detect(s, fmt, err);
        fclose(s->fp);
    }
    isw_free(s);
    return st;
}

/* ---- writers --------------------------------------------------------------------------------- */

/* Written as PATH.tmp, fsync'd, then linked or renamed into place: the steps of the io layer's
 * afile.h, repeated here because core sits below io and must not call it. */
isw_status isw_record_save(const char *path, const isw_record *rec, isw_record_format fmt,
                           int overwrite, isw_err *err)
{
    if (!isw_record_format_writable(fmt))
        return isw_err_set(err, ISW_ERR_USAGE, "%s: can write only %s records", path,
                           isw_record_formats(" or ", 1).s);
    if (!overwrite && access(path, F_OK) == 0)
        return isw_err_set(err, ISW_ERR_EXISTS, "%s: exists (use --force to overwrite)", path);
    size_t plen = strlen(path);
    char *tmp = isw_alloc(plen + 5);
    if (!tmp) return isw_err_set(err, ISW_ERR_NOMEM, "%s: out of memory", path);
    memcpy(tmp, path, plen);
    memcpy(tmp + plen, ".tmp", 5);
    isw_status st = ISW_OK;
    FILE *fp = fopen(tmp, "wb");
    if (!fp) {
        st = isw_err_set(err, ISW_ERR_IO, "%s: cannot create: %s", tmp, strerror(errno));
        isw_free(tmp);
        return st;
    }
    formats[fmt].write(fp, rec);
    int bad = ferror(fp) != 0;
    bad |= fflush(fp) != 0;
    bad |= fsync(fileno(fp)) != 0;
    bad |= fclose(fp) != 0;
    if (bad)
        st = isw_err_set(err, ISW_ERR_IO, "%s: write failed: %s", tmp, strerror(errno));
    else if (!overwrite && link(tmp, path) != 0) {
        /* link() refuses an existing target atomically, unlike rename(). */
        st = errno == EEXIST
                 ? isw_err_set(err, ISW_ERR_EXISTS, "%s: exists (use --force to overwrite)", path)
                 : isw_err_set(err, ISW_ERR_IO, "%s: cannot create: %s", path, strerror(errno));
    } else if (overwrite && rename(tmp, path) != 0)
        st = isw_err_set(err, ISW_ERR_IO, "%s: cannot rename %s: %s", path, tmp, strerror(errno));
    unlink(tmp); /* after link(), or after a failure; a no-op after rename() */
    isw_free(tmp);
    return st;
}

/* ---- objects --------------------------------------------------------------------------------- */

void isw_record_free(isw_record *rec)
{
    if (!rec) return;
    isw_free(rec->name);
    isw_free(rec->source);
    isw_free(rec->acc_g);
    isw_free(rec);
}

isw_status isw_record_create(const char *name, const char *source, double dt_s, const double *acc_g,
                             size_t npts, isw_record **out, isw_err *err)
{
    *out = NULL;
    if (!(dt_s > 0.0) || !isfinite(dt_s))
        return isw_err_set(err, ISW_ERR_RANGE, "%s: time step %g must be > 0", name, dt_s);
    if (npts < 1 || npts > ISW_RECORD_MAX_NPTS)
        return isw_err_set(err, ISW_ERR_RANGE, "%s: %zu samples (need 1 to %zu)", name, npts,
                           (size_t)ISW_RECORD_MAX_NPTS);
    isw_record *rec = isw_calloc(1, sizeof *rec);
    if (!rec) return isw_err_set(err, ISW_ERR_NOMEM, "%s: out of memory", name);
    rec->name = isw_strdup(name);
    rec->source = isw_strdup(source);
    rec->acc_g = isw_alloc_aligned(npts * sizeof(double));
    if (!rec->name || !rec->source || !rec->acc_g) {
        isw_record_free(rec);
        return isw_err_set(err, ISW_ERR_NOMEM, "%s: out of memory for %zu samples", name, npts);
    }
    if (acc_g)
        memcpy(rec->acc_g, acc_g, npts * sizeof(double));
    else
        memset(rec->acc_g, 0, npts * sizeof(double));
    rec->dt_s = dt_s;
    rec->npts = npts;
    *out = rec;
    return ISW_OK;
}

double isw_record_pga_g(const isw_record *rec)
{
    double m = 0.0;
    for (size_t i = 0; i < rec->npts; i++) {
        double a = fabs(rec->acc_g[i]);
        m = a > m ? a : m;
    }
    return m;
}

/* ---- hash ------------------------------------------------------------------------------------ */

static void put_le64(unsigned char *p, uint64_t x)
{
    for (int i = 0; i < 8; i++)
        p[i] = (unsigned char)(x >> (8 * i));
}

static uint64_t bits_of(double v)
{
    uint64_t u;
    memcpy(&u, &v, sizeof u);
    return u;
}

uint64_t isw_record_hash(const isw_record *rec)
{
    XXH3_state_t st;
    unsigned char buf[8 * 512];
    XXH3_64bits_reset(&st);
    put_le64(buf, bits_of(rec->dt_s));
    put_le64(buf + 8, (uint64_t)rec->npts);
    XXH3_64bits_update(&st, buf, 16);
    size_t k = 0;
    for (size_t i = 0; i < rec->npts; i++) {
        put_le64(buf + 8 * k, bits_of(rec->acc_g[i]));
        if (++k == 512) {
            XXH3_64bits_update(&st, buf, sizeof buf);
            k = 0;
        }
    }
    if (k) XXH3_64bits_update(&st, buf, 8 * k);
    return (uint64_t)XXH3_64bits_digest(&st);
}

/* ---- measures -------------------------------------------------------------------------------- */

double isw_record_pgv_mps(const isw_record *rec, double g_mps2)
{
    double v = 0.0, m = 0.0, h = 0.5 * rec->dt_s * g_mps2;
    for (size_t i = 1; i < rec->npts; i++) {
        v += h * (rec->acc_g[i - 1] + rec->acc_g[i]);
        double av = fabs(v);
        m = av > m ? av : m;
    }
    return m;
}

double isw_record_pgd_m(const isw_record *rec, double g_mps2)
{
    double v = 0.0, d = 0.0, m = 0.0, dt = rec->dt_s;
    for (size_t i = 1; i < rec->npts; i++) {
        double a0 = rec->acc_g[i - 1] * g_mps2, a1 = rec->acc_g[i] * g_mps2;
        /* exact for a linear in the step: d(t+dt) = d + v dt + dt^2 (2 a0 + a1) / 6 */
        d += dt * v + dt * dt * (2.0 * a0 + a1) / 6.0;
        v += 0.5 * dt * (a0 + a1);
        double ad = fabs(d);
        m = ad > m ? ad : m;
    }
    return m;
}

/* Trapezoid integral of (a g)^2 over the whole record, m^2/s^3. */
static double int_a2(const isw_record *rec, double g_mps2)
{
    double s = 0.0;
    for (size_t i = 1; i < rec->npts; i++) {
        double a0 = rec->acc_g[i - 1] * g_mps2, a1 = rec->acc_g[i] * g_mps2;
        s += 0.5 * rec->dt_s * (a0 * a0 + a1 * a1);
    }
    return s;
}

double isw_record_arias_mps(const isw_record *rec, double g_mps2)
{
    return 3.14159265358979323846 / (2.0 * g_mps2) * int_a2(rec, g_mps2);
}

double isw_record_d5_95_s(const isw_record *rec, double *t5_s, double *t95_s)
{
    /* The g factor and pi / 2g cancel in the fractions, so the samples in g serve. */
    double total = int_a2(rec, 1.0), t5 = 0.0, t95 = 0.0;
    if (total > 0.0) {
        double lo = 0.05 * total, hi = 0.95 * total, s = 0.0;
        int have5 = 0;
        for (size_t i = 1; i < rec->npts; i++) {
            double a0 = rec->acc_g[i - 1], a1 = rec->acc_g[i];
            double ds = 0.5 * rec->dt_s * (a0 * a0 + a1 * a1), s1 = s + ds;
            double t0 = (double)(i - 1) * rec->dt_s;
            if (!have5 && s1 >= lo) {
                t5 = t0 + (ds > 0 ? (lo - s) / ds : 0.0) * rec->dt_s;
                have5 = 1;
            }
            if (s1 >= hi) {
                t95 = t0 + (ds > 0 ? (hi - s) / ds : 0.0) * rec->dt_s;
                break;
            }
            s = s1;
        }
    }
    if (t5_s) *t5_s = t5;
    if (t95_s) *t95_s = t95;
    return t95 - t5;
}

void isw_record_stats_compute(const isw_record *rec, double g_mps2, isw_record_stats *out)
{
    out->npts = rec->npts;
    out->dt_s = rec->dt_s;
    out->duration_s = (double)(rec->npts - 1) * rec->dt_s;
    out->pga_g = isw_record_pga_g(rec);
    out->pgv_mps = isw_record_pgv_mps(rec, g_mps2);
    out->pgd_m = isw_record_pgd_m(rec, g_mps2);
    out->arias_mps = isw_record_arias_mps(rec, g_mps2);
    out->d5_95_s = isw_record_d5_95_s(rec, &out->t5_s, &out->t95_s);
}
