/* job.c - job files (docs/job-format.md): INI syntax through inih, then strict interpretation
 * of every section into an isw_job: value lists with exact decimal ranges, the expanded case
 * list (union of the grids), defaults from MODEL.md and the paper's Table 2, and the hash of the
 * effective content.
 *
 * Debian's inih 55 does not pass line numbers to the handler and has no length-bounded string
 * parser, so the text goes through ini_parse_stream with our own line reader: inih handles each
 * line completely before it asks for the next one, so the reader's line counter is the line of
 * every handler call. The reader also sees every section header (inih reports a section only
 * with its first key), so empty and unknown sections are caught, and it removes indentation,
 * which would otherwise turn an indented key into a continuation of the previous value. */
#include "isosweep/job.h"

#include <ctype.h>
#include <errno.h>
#include <ini.h>
#include <inttypes.h>
#include <limits.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <xxhash.h>

#include "isosweep/recsrc.h"
#include "isosweep/units.h"

/* ---------------------------------------------------------------------------------------------
 * Sections and keys */

typedef enum sec_kind {
    SEC_JOB,
    SEC_GRID,
    SEC_RECORDS,
    SEC_TARGET,
    SEC_SCALING,
    SEC_LEVELS,
    SEC_DS,
    SEC_INTEGRATION,
    SEC_OUTPUT,
    SEC_NKINDS
} sec_kind;

static const char *const sec_names[SEC_NKINDS] = {"job",           "grid",        "records",
                                                  "target",        "scaling",     "levels",
                                                  "damage_states", "integration", "output"};

/* The keys each section accepts; anything else is an error. NULL-terminated. */
static const char *const sec_keys[SEC_NKINDS][14] = {
    [SEC_JOB] = {"name", "mass", "g", "case_stride", "case_offset", NULL},
    [SEC_GRID] = {"law", "C", "K", "h1h0", "h1", "h0", "mu0", "r", "vd", NULL},
    [SEC_RECORDS] = {"source", "count", "seed", "path", "include", "exclude", "format", "dt",
                     "unit", "max_pga", "model", "lowcut", "check_periods", NULL},
    [SEC_TARGET] = {"spectrum", "site_class", "design_group", "damping", "beyond_6s", "file", NULL},
    [SEC_SCALING] = {"method", "band", "periods", "grid", "t1", "peak", "min_factor", "max_factor",
                     "outside", NULL},
    [SEC_LEVELS] = {"pga", "max_level", "sa", NULL},
#define ISW_X_(id, key, ...) key,
    [SEC_DS] = {ISW_MEASURE_LIST(ISW_X_) NULL},
#undef ISW_X_
    [SEC_INTEGRATION] = {"method", "substeps", "tail", NULL},
    [SEC_OUTPUT] = {"peaks", "checkpoint_interval", "cases_per_item", NULL},
};

typedef struct kv {
    const char *key; /* the canonical spelling from sec_keys (keys match case-insensitively) */
    char *val;       /* owned, trimmed, comment and quotes removed */
    int line;
} kv;

typedef struct section {
    sec_kind kind;
    char *name;  /* grid name (owned); NULL for the other kinds */
    char *label; /* "grid NAME" or the kind, for messages (owned) */
    int line;
    kv *kvs;
    size_t nkv, cap;
} section;

typedef struct parser {
    const char *path; /* for messages */
    int has_path;     /* a path was given (else "<string>") */
    const char *text;
    size_t len, pos;
    int line; /* current line (1-based) */
    section *secs;
    size_t nsecs, cap;
    section *cur; /* section of the lines being read, NULL before the first header */
    int failed;
    int fail_line; /* line of the first error */
    isw_err err;   /* first error (the caller's err may be NULL) */
} parser;

static int fail_at(parser *p, isw_status st, int line, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));

static int fail_at(parser *p, isw_status st, int line, const char *fmt, ...)
{
    if (p->failed) return 0;
    char what[400];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    p->failed = 1;
    p->fail_line = line;
    isw_err_set(&p->err, st, "%s:%d: %s", p->path, line, what);
    return 0;
}

/* "path:line: [section] key 'k': what" */
static int fail_kv(parser *p, isw_status st, const section *s, const kv *k, const char *fmt, ...)
    __attribute__((format(printf, 5, 6)));

static int fail_kv(parser *p, isw_status st, const section *s, const kv *k, const char *fmt, ...)
{
    char what[320];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    return fail_at(p, st, k->line, "[%s] key '%s': %s", s->label, k->key, what);
}

static void section_free(section *s)
{
    for (size_t i = 0; i < s->nkv; i++)
        isw_free(s->kvs[i].val);
    isw_free(s->kvs);
    isw_free(s->name);
    isw_free(s->label);
}

static char *dup_range(const char *s, size_t n)
{
    char *d = isw_alloc(n + 1);
    if (d) {
        memcpy(d, s, n);
        d[n] = '\0';
    }
    return d;
}

static int is_blank(int c)
{
    return c == ' ' || c == '\t' || c == '\n' || c == '\r' || c == '\f' || c == '\v';
}

/* Trim [b, e) in place; returns the new length and moves *b. */
static size_t trim(const char **b, size_t n)
{
    const char *s = *b;
    while (n > 0 && is_blank((unsigned char)*s)) {
        s++;
        n--;
    }
    while (n > 0 && is_blank((unsigned char)s[n - 1]))
        n--;
    *b = s;
    return n;
}

static int name_ok(const char *s, size_t n)
{
    if (n == 0) return 0;
    for (size_t i = 0; i < n; i++) {
        unsigned char c = (unsigned char)s[i];
        if (!(isalnum(c) || c == '_' || c == '-' || c == '.')) return 0;
    }
    return 1;
}

/* A section header line "[kind]" or "[grid NAME]", seen by the reader before inih parses it. */
static void on_header(parser *p, const char *line)
{
    const char *close = strchr(line, ']');
    if (!close) return; /* inih reports the missing ']' as a syntax error */
    const char *rest = close + 1;
    size_t nrest = trim(&rest, strlen(rest));
    if (nrest > 0 && rest[0] != ';' && rest[0] != '#') {
        fail_at(p, ISW_ERR_PARSE, p->line, "text after the section header: '%.*s'", (int)nrest,
                rest);
        return;
    }
    const char *b = line + 1;
    size_t n = trim(&b, (size_t)(close - b));
    size_t nk = 0;
    while (nk < n && !is_blank((unsigned char)b[nk]))
        nk++;
    const char *nm = b + nk;
    size_t nn = trim(&nm, n - nk);
    int kind = -1;
    for (int k = 0; k < SEC_NKINDS; k++)
        if (strlen(sec_names[k]) == nk && strncasecmp(sec_names[k], b, nk) == 0) kind = k;
    if (kind < 0) {
        fail_at(p, ISW_ERR_PARSE, p->line,
                "unknown section [%.*s] (known: job, grid NAME, records, target, scaling, "
                "levels, damage_states, integration, output)",
                (int)n, b);
        return;
    }
    if (kind == SEC_GRID) {
        if (nn == 0) {
            fail_at(p, ISW_ERR_PARSE, p->line, "[grid] needs a name: [grid NAME]");
            return;
        }
        if (!name_ok(nm, nn)) {
            fail_at(p, ISW_ERR_PARSE, p->line,
                    "grid name '%.*s': use letters, digits, '_', '-' and '.' only", (int)nn, nm);
            return;
        }
    } else if (nn > 0) {
        fail_at(p, ISW_ERR_PARSE, p->line, "section [%s] takes no name (got '%.*s')",
                sec_names[kind], (int)nn, nm);
        return;
    }
    for (size_t i = 0; i < p->nsecs; i++) {
        section *o = &p->secs[i];
        if ((int)o->kind != kind) continue;
        if (kind != SEC_GRID) {
            fail_at(p, ISW_ERR_PARSE, p->line, "duplicate section [%s] (first at line %d)",
                    sec_names[kind], o->line);
            return;
        }
        if (strlen(o->name) == nn && memcmp(o->name, nm, nn) == 0) {
            fail_at(p, ISW_ERR_PARSE, p->line, "duplicate section [grid %s] (first at line %d)",
                    o->name, o->line);
            return;
        }
    }
    if (p->nsecs == p->cap) {
        size_t cap = p->cap ? 2 * p->cap : 8;
        section *s = isw_realloc(p->secs, cap * sizeof *s);
        if (!s) {
            fail_at(p, ISW_ERR_NOMEM, p->line, "out of memory");
            return;
        }
        p->secs = s;
        p->cap = cap;
    }
    section *s = &p->secs[p->nsecs];
    memset(s, 0, sizeof *s);
    s->kind = (sec_kind)kind;
    s->line = p->line;
    if (kind == SEC_GRID) {
        s->name = dup_range(nm, nn);
        s->label = isw_alloc(nn + 6);
        if (s->label) snprintf(s->label, nn + 6, "grid %s", s->name ? s->name : "");
    } else {
        s->label = isw_strdup(sec_names[kind]);
    }
    p->nsecs++; /* counted now so that section_free releases partial allocations */
    if ((kind == SEC_GRID && !s->name) || !s->label) {
        fail_at(p, ISW_ERR_NOMEM, p->line, "out of memory");
        return;
    }
    p->cur = s;
}

/* inih's reader callback: one line per call, de-indented, with the line counted. */
static char *read_line(char *str, int num, void *stream)
{
    parser *p = stream;
    if (p->failed || p->pos >= p->len) return NULL;
    size_t start = p->pos, end = start;
    while (end < p->len && p->text[end] != '\n')
        end++;
    p->pos = end < p->len ? end + 1 : end;
    p->line++;
    if (p->line == 1 && end - start >= 3 && memcmp(p->text + start, "\xEF\xBB\xBF", 3) == 0)
        start += 3; /* UTF-8 byte-order mark */
    if (memchr(p->text + start, '\0', end - start)) {
        fail_at(p, ISW_ERR_PARSE, p->line, "NUL byte in the line");
        return NULL;
    }
    while (start < end && is_blank((unsigned char)p->text[start]))
        start++;
    size_t n = end - start;
    if (num < 3 || n + 2 > (size_t)num) { /* room for '\n' and NUL */
        fail_at(p, ISW_ERR_PARSE, p->line, "line longer than %d characters (split long lists)",
                num - 2);
        return NULL;
    }
    memcpy(str, p->text + start, n);
    str[n] = '\n';
    str[n + 1] = '\0';
    if (str[0] == '[') {
        on_header(p, str);
        if (p->failed) return NULL;
    }
    return str;
}

/* inih's handler: store one key of the current section. */
static int on_key(void *user, const char *section_name, const char *name, const char *value)
{
    parser *p = user;
    (void)section_name; /* the reader tracks sections itself, with their lines */
    if (p->failed) return 0;
    if (!p->cur)
        return fail_at(p, ISW_ERR_PARSE, p->line, "key '%s' before any section header (e.g. [job])",
                       name);
    section *s = p->cur;
    if (!*name) return fail_at(p, ISW_ERR_PARSE, p->line, "[%s]: empty key before '='", s->label);
    const char *key = NULL;
    for (const char *const *k = sec_keys[s->kind]; *k; k++)
        if (strcasecmp(*k, name) == 0) key = *k;
    if (!key)
        return fail_at(p, ISW_ERR_PARSE, p->line, "[%s] key '%s': unknown key", s->label, name);
    for (size_t i = 0; i < s->nkv; i++)
        if (s->kvs[i].key == key)
            return fail_at(p, ISW_ERR_PARSE, p->line,
                           "[%s] key '%s': duplicate key (first at line %d)", s->label, key,
                           s->kvs[i].line);
    /* inih strips ' ;' comments; strip ' #' ones too, then surrounding quotes. */
    const char *v = value;
    size_t n = strlen(v);
    for (size_t i = 0; i < n; i++)
        if (v[i] == '#' && (i == 0 || is_blank((unsigned char)v[i - 1]))) {
            n = i;
            break;
        }
    n = trim(&v, n);
    if (n >= 2 && v[0] == '"' && v[n - 1] == '"') {
        v++;
        n -= 2;
        n = trim(&v, n);
    }
    if (s->nkv == s->cap) {
        size_t cap = s->cap ? 2 * s->cap : 8;
        kv *k = isw_realloc(s->kvs, cap * sizeof *k);
        if (!k) return fail_at(p, ISW_ERR_NOMEM, p->line, "out of memory");
        s->kvs = k;
        s->cap = cap;
    }
    kv *k = &s->kvs[s->nkv];
    k->key = key;
    k->line = p->line;
    k->val = dup_range(v, n);
    if (!k->val) return fail_at(p, ISW_ERR_NOMEM, p->line, "out of memory");
    s->nkv++;
    return 1;
}

static const kv *get(const section *s, const char *key)
{
    if (!s) return NULL;
    for (size_t i = 0; i < s->nkv; i++)
        if (strcmp(s->kvs[i].key, key) == 0) return &s->kvs[i];
    return NULL;
}

/* The text of line `line` (for syntax-error messages). */
static void line_text(const char *text, size_t len, int line, const char **b, size_t *n)
{
    size_t i = 0;
    for (int l = 1; l < line && i < len; i++)
        if (text[i] == '\n') l++;
    size_t e = i;
    while (e < len && text[e] != '\n')
        e++;
    *b = text + i;
    *n = trim(b, e - i);
}

/* ---------------------------------------------------------------------------------------------
 * Values: decimal numbers, lists with ranges, integers, words */

/* A decimal number as written: value = (neg ? -1 : 1) * mant * 10^exp10. exact is 0 when the
 * digits do not fit in 63 bits (then only v is meaningful). */
typedef struct decimal {
    int neg, exact;
    int64_t mant;
    int exp10;
    double v;
} decimal;

/* Strict decimal syntax: [+-] digits [. digits] [(e|E) [+-] digits], or [+-] . digits. No hex,
 * inf or nan, which strtod would accept. */
static int parse_decimal(const char *s, size_t n, decimal *d)
{
    char buf[80];
    size_t i = 0;
    int ndig = 0, frac = 0, exp = 0;
    uint64_t m = 0;
    int exact = 1;
    if (n == 0 || n >= sizeof buf) return 0;
    memset(d, 0, sizeof *d);
    if (s[i] == '+' || s[i] == '-') d->neg = s[i++] == '-';
    for (int dot = 0; i < n; i++) {
        if (s[i] == '.' && !dot) {
            dot = 1;
            continue;
        }
        if (!isdigit((unsigned char)s[i])) break;
        ndig++;
        if (m > (UINT64_C(1) << 62) / 10)
            exact = 0;
        else
            m = m * 10 + (uint64_t)(s[i] - '0');
        if (dot) frac++;
        if (!exact && !dot) frac--; /* digits dropped before the point still scale the value */
    }
    if (ndig == 0) return 0;
    if (i < n && (s[i] == 'e' || s[i] == 'E')) {
        i++;
        int eneg = 0, edig = 0;
        if (i < n && (s[i] == '+' || s[i] == '-')) eneg = s[i++] == '-';
        for (; i < n && isdigit((unsigned char)s[i]); i++, edig++)
            if (exp < 100000) exp = exp * 10 + (s[i] - '0');
        if (edig == 0) return 0;
        if (eneg) exp = -exp;
    }
    if (i != n) return 0;
    memcpy(buf, s, n);
    buf[n] = '\0';
    errno = 0;
    d->v = strtod(buf, NULL);
    if (!isfinite(d->v) || errno == ERANGE) return 0;
    d->exact = exact && exp > -10000 && exp < 10000;
    d->mant = (int64_t)m;
    d->exp10 = exp - frac;
    return 1;
}

/* Exact a:b:s with b - a a whole number of steps: each value is the decimal a + i s, rounded
 * once (strtod), so 0.01:1.00:0.01 gives exactly the doubles of 0.01, 0.02, ..., 1.00. */
static int range_exact(const decimal *a, const decimal *b, const decimal *st, double *vals,
                       size_t cap, size_t *n, const char **why)
{
    if (!a->exact || !b->exact || !st->exact) return -1;
    int e = a->exp10;
    if (b->exp10 < e) e = b->exp10;
    if (st->exp10 < e) e = st->exp10;
    int64_t iv[3];
    const decimal *src[3] = {a, b, st};
    for (int k = 0; k < 3; k++) {
        int64_t v = src[k]->mant;
        for (int z = src[k]->exp10; z > e; z--)
            if (__builtin_mul_overflow(v, 10, &v)) return -1;
        iv[k] = src[k]->neg ? -v : v;
    }
    if (iv[2] <= 0) {
        *why = "step must be > 0";
        return 0;
    }
    if (iv[1] < iv[0]) {
        *why = "stop is below start";
        return 0;
    }
    int64_t span;
    if (__builtin_sub_overflow(iv[1], iv[0], &span)) return -1;
    if (span % iv[2] != 0) {
        *why = "stop - start is not a whole number of steps";
        return 0;
    }
    int64_t cnt = span / iv[2] + 1;
    if ((uint64_t)cnt > cap) {
        *why = "too many values";
        return 0;
    }
    for (int64_t i = 0; i < cnt; i++) {
        char buf[48];
        snprintf(buf, sizeof buf, "%" PRId64 "e%d", iv[0] + i * iv[2], e);
        vals[i] = strtod(buf, NULL);
    }
    *n = (size_t)cnt;
    return 1;
}

/* The same in floating point, for numbers beyond 63-bit decimal precision. */
static int range_float(double a, double b, double st, double *vals, size_t cap, size_t *n,
                       const char **why)
{
    if (!(st > 0)) {
        *why = "step must be > 0";
        return 0;
    }
    if (b < a) {
        *why = "stop is below start";
        return 0;
    }
    double q = (b - a) / st;
    double k = nearbyint(q);
    if (fabs(q - k) > 1e-9 * (k > 1 ? k : 1)) {
        *why = "stop - start is not a whole number of steps";
        return 0;
    }
    if (k + 1 > (double)cap) {
        *why = "too many values";
        return 0;
    }
    size_t cnt = (size_t)k + 1;
    for (size_t i = 0; i < cnt; i++)
        vals[i] = a + (double)i * st;
    vals[cnt - 1] = b;
    *n = cnt;
    return 1;
}

typedef struct dlist {
    double *v;
    size_t n;
} dlist;

/* A list: comma-separated items, each a number or a range start:stop:step (inclusive). Values
 * must be distinct (a repeated value would repeat cases or levels). */
static int parse_list(parser *p, const section *s, const kv *k, dlist *out)
{
    const char *t = k->val;
    size_t cap = 16, n = 0;
    double *v = NULL;
    out->v = NULL;
    out->n = 0;
    if (!*t) return fail_kv(p, ISW_ERR_PARSE, s, k, "empty list");
    v = isw_alloc(cap * sizeof *v);
    if (!v) return fail_kv(p, ISW_ERR_NOMEM, s, k, "out of memory");
    for (;;) {
        const char *comma = strchr(t, ',');
        size_t len = comma ? (size_t)(comma - t) : strlen(t);
        const char *item = t;
        len = trim(&item, len);
        if (len == 0) {
            isw_free(v);
            return fail_kv(p, ISW_ERR_PARSE, s, k, "empty item in the list '%s'", k->val);
        }
        const char *c1 = memchr(item, ':', len);
        if (!c1) {
            decimal d;
            if (!parse_decimal(item, len, &d)) {
                isw_free(v);
                return fail_kv(p, ISW_ERR_PARSE, s, k, "'%.*s' is not a number", (int)len, item);
            }
            if (n == cap) {
                cap *= 2;
                double *nv = isw_realloc(v, cap * sizeof *nv);
                if (!nv) {
                    isw_free(v);
                    return fail_kv(p, ISW_ERR_NOMEM, s, k, "out of memory");
                }
                v = nv;
            }
            v[n++] = d.v;
        } else {
            const char *c2 = memchr(c1 + 1, ':', (size_t)(item + len - c1 - 1));
            decimal d[3];
            const char *pb[3];
            size_t pn[3];
            if (!c2 || memchr(c2 + 1, ':', (size_t)(item + len - c2 - 1))) {
                isw_free(v);
                return fail_kv(p, ISW_ERR_PARSE, s, k, "range '%.*s' must be start:stop:step",
                               (int)len, item);
            }
            pb[0] = item;
            pn[0] = (size_t)(c1 - item);
            pb[1] = c1 + 1;
            pn[1] = (size_t)(c2 - c1 - 1);
            pb[2] = c2 + 1;
            pn[2] = (size_t)(item + len - c2 - 1);
            for (int j = 0; j < 3; j++) {
                pn[j] = trim(&pb[j], pn[j]);
                if (!parse_decimal(pb[j], pn[j], &d[j])) {
                    isw_free(v);
                    return fail_kv(p, ISW_ERR_PARSE, s, k, "range '%.*s': '%.*s' is not a number",
                                   (int)len, item, (int)pn[j], pb[j]);
                }
            }
            size_t room = ISW_JOB_MAX_LIST - n, got = 0, want = room;
            const char *why = "";
            /* Room for the range's values (+1 against rounding), at most what the list may
             * still hold; the exact count is checked by the range functions. */
            double q = (d[1].v - d[0].v) / d[2].v;
            if (d[2].v > 0 && q >= 0 && q + 2 < (double)room) want = (size_t)q + 2;
            double *tmp = isw_alloc(want * sizeof *tmp);
            if (!tmp) {
                isw_free(v);
                return fail_kv(p, ISW_ERR_NOMEM, s, k, "out of memory");
            }
            int r = range_exact(&d[0], &d[1], &d[2], tmp, want, &got, &why);
            if (r < 0) r = range_float(d[0].v, d[1].v, d[2].v, tmp, want, &got, &why);
            if (!r) {
                isw_free(tmp);
                isw_free(v);
                if (strcmp(why, "too many values") == 0)
                    return fail_kv(p, ISW_ERR_RANGE, s, k, "range '%.*s': more than %zu values",
                                   (int)len, item, ISW_JOB_MAX_LIST);
                return fail_kv(p, ISW_ERR_PARSE, s, k, "range '%.*s': %s", (int)len, item, why);
            }
            if (n + got > cap) {
                while (n + got > cap)
                    cap *= 2;
                double *nv = isw_realloc(v, cap * sizeof *nv);
                if (!nv) {
                    isw_free(tmp);
                    isw_free(v);
                    return fail_kv(p, ISW_ERR_NOMEM, s, k, "out of memory");
                }
                v = nv;
            }
            memcpy(v + n, tmp, got * sizeof *tmp);
            n += got;
            isw_free(tmp);
        }
        if (n > ISW_JOB_MAX_LIST) {
            isw_free(v);
            return fail_kv(p, ISW_ERR_RANGE, s, k, "more than %zu values", ISW_JOB_MAX_LIST);
        }
        if (!comma) break;
        t = comma + 1;
    }
    /* Distinct values: a quadratic check is fine for lists of parameters, but levels and long
     * ranges can hold thousands, so sort a copy. */
    double *c = isw_alloc(n * sizeof *c);
    if (!c) {
        isw_free(v);
        return fail_kv(p, ISW_ERR_NOMEM, s, k, "out of memory");
    }
    memcpy(c, v, n * sizeof *c);
    for (size_t i = 1; i < n; i++) { /* insertion sort: lists are short or already ordered */
        double x = c[i];
        size_t j = i;
        while (j > 0 && c[j - 1] > x) {
            c[j] = c[j - 1];
            j--;
        }
        c[j] = x;
    }
    for (size_t i = 1; i < n; i++)
        if (c[i] == c[i - 1]) {
            double dupv = c[i];
            isw_free(c);
            isw_free(v);
            return fail_kv(p, ISW_ERR_PARSE, s, k, "value %.15g appears twice", dupv);
        }
    isw_free(c);
    out->v = v;
    out->n = n;
    return 1;
}

/* All values >= 0 (strict: > 0). */
static int list_min(parser *p, const section *s, const kv *k, const dlist *l, int strict,
                    const char *what)
{
    for (size_t i = 0; i < l->n; i++)
        if (strict ? !(l->v[i] > 0) : !(l->v[i] >= 0))
            return fail_kv(p, ISW_ERR_RANGE, s, k, "%s = %.15g must be %s 0", what, l->v[i],
                           strict ? ">" : ">=");
    return 1;
}

static int get_number(parser *p, const section *s, const kv *k, double *out)
{
    decimal d;
    if (!parse_decimal(k->val, strlen(k->val), &d))
        return fail_kv(p, ISW_ERR_PARSE, s, k, "'%s' is not a number", k->val);
    *out = d.v;
    return 1;
}

/* A number in (lo, hi] or [lo, hi] (lo_open) with a unit for the message. */
static int get_number_in(parser *p, const section *s, const kv *k, double lo, int lo_open,
                         double hi, double *out)
{
    if (!get_number(p, s, k, out)) return 0;
    if ((lo_open ? !(*out > lo) : !(*out >= lo)) || !(*out <= hi))
        return fail_kv(p, ISW_ERR_RANGE, s, k, "%s is outside %s%g, %g]", k->val,
                       lo_open ? "(" : "[", lo, hi);
    return 1;
}

static int get_uint(parser *p, const section *s, const kv *k, uint64_t lo, uint64_t hi,
                    uint64_t *out)
{
    const char *t = k->val;
    uint64_t v = 0;
    if (!*t) return fail_kv(p, ISW_ERR_PARSE, s, k, "empty value (expected a whole number)");
    for (; *t; t++) {
        if (!isdigit((unsigned char)*t))
            return fail_kv(p, ISW_ERR_PARSE, s, k, "'%s' is not a whole number", k->val);
        if (v > (UINT64_MAX - 9) / 10)
            return fail_kv(p, ISW_ERR_RANGE, s, k, "'%s' is too large", k->val);
        v = v * 10 + (uint64_t)(*t - '0');
    }
    if (v < lo || v > hi)
        return fail_kv(p, ISW_ERR_RANGE, s, k, "%s is outside [%" PRIu64 ", %" PRIu64 "]", k->val,
                       lo, hi);
    *out = v;
    return 1;
}

/* One of names[] (NULL-terminated), case-insensitive; returns the index or -1 after failing. */
static int get_word(parser *p, const section *s, const kv *k, const char *const *names)
{
    for (int i = 0; names[i]; i++)
        if (strcasecmp(names[i], k->val) == 0) return i;
    char opts[160] = "";
    for (int i = 0; names[i]; i++) {
        if (i) strncat(opts, "|", sizeof opts - strlen(opts) - 1);
        strncat(opts, names[i], sizeof opts - strlen(opts) - 1);
    }
    fail_kv(p, ISW_ERR_PARSE, s, k, "'%s' is not one of %s", k->val, opts);
    return -1;
}

/* A key that has no effect in this configuration is an error: it would mislead the reader. */
static int forbid(parser *p, const section *s, const char *key, const char *why)
{
    const kv *k = get(s, key);
    if (k) return fail_kv(p, ISW_ERR_PARSE, s, k, "only valid %s", why);
    return 1;
}

static int require(parser *p, const section *s, const char *key, const kv **out, const char *why)
{
    *out = get(s, key);
    if (!*out)
        return fail_at(p, ISW_ERR_PARSE, s->line, "[%s]: missing key '%s'%s%s", s->label, key,
                       why ? " " : "", why ? why : "");
    return 1;
}

/* Comma list of glob patterns. */
static int get_globs(parser *p, const section *s, const kv *k, char ***out, size_t *n)
{
    size_t cnt = 1;
    for (const char *t = k->val; *t; t++)
        cnt += *t == ',';
    char **g = isw_calloc(cnt, sizeof *g);
    if (!g) return fail_kv(p, ISW_ERR_NOMEM, s, k, "out of memory");
    *out = g;
    *n = 0;
    const char *t = k->val;
    for (size_t i = 0; i < cnt; i++) {
        const char *c = strchr(t, ',');
        size_t len = c ? (size_t)(c - t) : strlen(t);
        const char *b = t;
        len = trim(&b, len);
        if (len == 0) return fail_kv(p, ISW_ERR_PARSE, s, k, "empty pattern in '%s'", k->val);
        g[i] = dup_range(b, len);
        if (!g[i]) return fail_kv(p, ISW_ERR_NOMEM, s, k, "out of memory");
        *n = i + 1;
        t = c ? c + 1 : t + len;
    }
    return 1;
}

/* ---------------------------------------------------------------------------------------------
 * The job */

static char *path_join(const char *dir, const char *rel)
{
    if (rel[0] == '/' || strcmp(dir, ".") == 0) return isw_strdup(rel);
    size_t nd = strlen(dir), n = nd + strlen(rel) + 2;
    char *s = isw_alloc(n);
    if (s) snprintf(s, n, "%s%s%s", dir, nd && dir[nd - 1] == '/' ? "" : "/", rel);
    return s;
}

static char *dir_of(const char *path)
{
    const char *slash = strrchr(path, '/');
    if (!slash) return isw_strdup(".");
    if (slash == path) return isw_strdup("/");
    return dup_range(path, (size_t)(slash - path));
}

static char *stem_of(const char *path)
{
    const char *b = strrchr(path, '/');
    b = b ? b + 1 : path;
    size_t n = strlen(b);
    if (n > 4 && strcmp(b + n - 4, ".job") == 0) n -= 4;
    return dup_range(b, n ? n : 0);
}

static void free_strv(char **v, size_t n)
{
    if (!v) return;
    for (size_t i = 0; i < n; i++)
        isw_free(v[i]);
    isw_free(v);
}

void isw_job_free(isw_job *job)
{
    if (!job) return;
    isw_free(job->text);
    isw_free(job->path);
    isw_free(job->dir);
    isw_free(job->name);
    isw_free(job->cases);
    isw_free(job->case_grid);
    free_strv(job->grids, job->ngrids);
    isw_free(job->records.path);
    isw_free(job->records.path_abs);
    free_strv(job->records.include, job->records.ninclude);
    free_strv(job->records.exclude, job->records.nexclude);
    isw_free(job->target.file);
    isw_free(job->target.file_abs);
    isw_free(job->levels_g);
    isw_free(job);
}

static section *find_sec(parser *p, sec_kind kind)
{
    for (size_t i = 0; i < p->nsecs; i++)
        if (p->secs[i].kind == kind) return &p->secs[i];
    return NULL;
}

static int do_job(parser *p, isw_job *job)
{
    section *s = find_sec(p, SEC_JOB);
    const kv *k;
    job->mass_t = 300.0;
    job->g_mps2 = ISW_G_MPS2;
    if ((k = get(s, "mass")) && !get_number_in(p, s, k, 0, 1, 1e9, &job->mass_t)) return 0;
    if ((k = get(s, "g")) && !get_number_in(p, s, k, 0, 1, 1e3, &job->g_mps2)) return 0;
    if ((k = get(s, "name"))) {
        if (!*k->val) return fail_kv(p, ISW_ERR_PARSE, s, k, "empty name");
        for (const char *t = k->val; *t; t++)
            if ((unsigned char)*t < 0x20)
                return fail_kv(p, ISW_ERR_PARSE, s, k, "control character in the name");
        job->name = isw_strdup(k->val);
    } else {
        job->name = p->has_path ? stem_of(job->path) : isw_strdup("job");
    }
    if (!job->name) return fail_at(p, ISW_ERR_NOMEM, s ? s->line : 1, "out of memory");
    uint64_t u;
    job->case_stride = 1;
    job->case_offset = 0;
    if ((k = get(s, "case_stride"))) {
        if (!get_uint(p, s, k, 1, ISW_JOB_MAX_CASES, &u)) return 0;
        job->case_stride = (size_t)u;
    }
    if ((k = get(s, "case_offset"))) {
        if (job->case_stride == 1)
            return fail_kv(p, ISW_ERR_PARSE, s, k, "no effect without case_stride > 1");
        if (!get_uint(p, s, k, 0, job->case_stride - 1, &u)) return 0;
        job->case_offset = (size_t)u;
    }
    return 1;
}

/* One grid: value lists, then the Cartesian product appended to cases (grow as needed). */
typedef struct cases_buf {
    isw_iso *v;
    size_t *grid;
    size_t n, cap;
} cases_buf;

/* [job] case_stride: keep the cases at case_offset + i * case_stride of the union, in order. */
static int sample_cases(parser *p, isw_job *job, cases_buf *cb)
{
    job->ncases_full = cb->n;
    if (job->case_stride == 1) return 1;
    size_t n = 0;
    for (size_t i = job->case_offset; i < cb->n; i += job->case_stride, n++) {
        cb->v[n] = cb->v[i];
        cb->grid[n] = cb->grid[i];
    }
    if (n == 0) {
        section *s = find_sec(p, SEC_JOB);
        return fail_kv(p, ISW_ERR_RANGE, s,
                       get(s, "case_offset") ? get(s, "case_offset") : get(s, "case_stride"),
                       "case_offset %zu: the job has only %zu cases", job->case_offset, cb->n);
    }
    cb->n = n;
    return 1;
}

static int do_grid(parser *p, const section *s, size_t gi, isw_job *job, cases_buf *cb)
{
#define ISW_X_(id, key, ...) key,
    static const char *const laws[] = {ISW_LAW_LIST(ISW_X_) NULL}; /* the word's index is the law */
#undef ISW_X_
    const kv *k, *kh = NULL;
    dlist c = {0}, kk = {0}, h1 = {0}, h0 = {0}, mu = {0}, fr = {0};
    double *pair1 = NULL, *pair0 = NULL;
    size_t npair = 0;
    int ok = 0;
    int law = ISW_LAW_CONST;
    if ((k = get(s, "law")) && (law = get_word(p, s, k, laws)) < 0) goto out;
    if (!require(p, s, "C", &k, NULL) || !parse_list(p, s, k, &c) || !list_min(p, s, k, &c, 0, "C"))
        goto out;
    if (!require(p, s, "K", &k, NULL) || !parse_list(p, s, k, &kk) ||
        !list_min(p, s, k, &kk, 0, "K"))
        goto out;
    /* (h1, h0): explicit pairs as in Table 3, or the full product of two lists. */
    kh = get(s, "h1h0");
    if (kh) {
        if ((k = get(s, "h1")) || (k = get(s, "h0"))) {
            fail_kv(p, ISW_ERR_PARSE, s, k, "give either h1h0 or h1 and h0, not both");
            goto out;
        }
        size_t cap = 1;
        for (const char *t = kh->val; *t; t++)
            cap += *t == ',';
        pair1 = isw_alloc(cap * sizeof *pair1);
        pair0 = isw_alloc(cap * sizeof *pair0);
        if (!pair1 || !pair0) {
            fail_kv(p, ISW_ERR_NOMEM, s, kh, "out of memory");
            goto out;
        }
        const char *t = kh->val;
        if (!*t) {
            fail_kv(p, ISW_ERR_PARSE, s, kh, "empty list");
            goto out;
        }
        for (size_t i = 0; i < cap; i++) {
            const char *cm = strchr(t, ',');
            size_t len = cm ? (size_t)(cm - t) : strlen(t);
            const char *b = t;
            len = trim(&b, len);
            const char *sl = len ? memchr(b, '/', len) : NULL;
            decimal d1, d0;
            if (len == 0) {
                fail_kv(p, ISW_ERR_PARSE, s, kh, "empty item in the list '%s'", kh->val);
                goto out;
            }
            if (!sl) {
                fail_kv(p, ISW_ERR_PARSE, s, kh, "'%.*s' is not a pair H1/H0", (int)len, b);
                goto out;
            }
            const char *b1 = b, *b0 = sl + 1;
            size_t n1 = trim(&b1, (size_t)(sl - b)), n0 = trim(&b0, (size_t)(b + len - sl - 1));
            if (!parse_decimal(b1, n1, &d1) || !parse_decimal(b0, n0, &d0)) {
                fail_kv(p, ISW_ERR_PARSE, s, kh, "pair '%.*s': H1/H0 must be two numbers", (int)len,
                        b);
                goto out;
            }
            if (!(d1.v > 0) || !(d0.v >= 0)) {
                fail_kv(p, ISW_ERR_RANGE, s, kh, "pair '%.*s': h1 must be > 0 and h0 >= 0",
                        (int)len, b);
                goto out;
            }
            for (size_t j = 0; j < npair; j++)
                if (pair1[j] == d1.v && pair0[j] == d0.v) {
                    fail_kv(p, ISW_ERR_PARSE, s, kh, "pair '%.*s' appears twice", (int)len, b);
                    goto out;
                }
            pair1[npair] = d1.v;
            pair0[npair] = d0.v;
            npair++;
            t = cm ? cm + 1 : t + len;
        }
    } else {
        const kv *k1, *k0;
        if (!require(p, s, "h1", &k1, "(or h1h0 = H1/H0, ... pairs)") ||
            !require(p, s, "h0", &k0, "(or h1h0 = H1/H0, ... pairs)"))
            goto out;
        if (!parse_list(p, s, k1, &h1) || !list_min(p, s, k1, &h1, 1, "h1") ||
            !parse_list(p, s, k0, &h0) || !list_min(p, s, k0, &h0, 0, "h0"))
            goto out;
        kh = k0;
        npair = h1.n * h0.n;
        pair1 = isw_alloc(npair * sizeof *pair1);
        pair0 = isw_alloc(npair * sizeof *pair0);
        if (!pair1 || !pair0) {
            fail_kv(p, ISW_ERR_NOMEM, s, k0, "out of memory");
            goto out;
        }
        for (size_t i = 0; i < h1.n; i++)
            for (size_t j = 0; j < h0.n; j++) {
                pair1[i * h0.n + j] = h1.v[i];
                pair0[i * h0.n + j] = h0.v[j];
            }
    }
    const kv *kmu = NULL, *kfr = NULL;
    /* Each law takes its own parameter (required) and no other law's. */
    for (int o = 0; o < ISW_NLAWS; o++) {
        char why[96];
        snprintf(why, sizeof why, "with law = %s (law %s takes %s)", isw_law_key(o),
                 isw_law_key(law), isw_law_param(law));
        if (o != law && !forbid(p, s, isw_law_param(o), why)) goto out;
    }
    if (isw_law_uses_mu0(law)) {
        if (!require(p, s, "mu0", &kmu, NULL) || !parse_list(p, s, kmu, &mu) ||
            !list_min(p, s, kmu, &mu, 0, "mu0"))
            goto out;
    } else {
        /* mu0 cancels out of this law (MODEL.md); it is accepted, and kept in the case
         * table, because the paper quotes it (mu0 = 0.001 in Section 7). */
        if ((kmu = get(s, "mu0"))) {
            if (!parse_list(p, s, kmu, &mu) || !list_min(p, s, kmu, &mu, 0, "mu0")) goto out;
        } else {
            mu.v = isw_calloc(1, sizeof *mu.v);
            if (!mu.v) {
                fail_at(p, ISW_ERR_NOMEM, s->line, "out of memory");
                goto out;
            }
            mu.n = 1;
        }
    }
    const char *pk = isw_law_param(law);
    if (!require(p, s, pk, &kfr, NULL) || !parse_list(p, s, kfr, &fr) ||
        !list_min(p, s, kfr, &fr, 0, pk))
        goto out;
    /* Size check before the product: the lists are bounded, their product may not be. */
    double total = (double)mu.n * (double)c.n * (double)kk.n * (double)npair * (double)fr.n;
    if (total + (double)cb->n > (double)ISW_JOB_MAX_CASES) {
        fail_at(p, ISW_ERR_RANGE, s->line, "[%s]: %.0f cases: more than %zu in the job", s->label,
                total, ISW_JOB_MAX_CASES);
        goto out;
    }
    size_t add = (size_t)total;
    if (cb->n + add > cb->cap) {
        size_t cap = cb->cap ? cb->cap : 64;
        while (cap < cb->n + add)
            cap *= 2;
        isw_iso *nv = isw_realloc(cb->v, cap * sizeof *nv);
        if (nv) cb->v = nv;
        size_t *ng = nv ? isw_realloc(cb->grid, cap * sizeof *ng) : NULL;
        if (ng) cb->grid = ng;
        if (!nv || !ng) {
            fail_at(p, ISW_ERR_NOMEM, s->line, "out of memory");
            goto out;
        }
        cb->cap = cap;
    }
    /* Case order: mu0, C, K, (h1, h0), r|vd, the last fastest (see job.h). */
    for (size_t a = 0; a < mu.n; a++)
        for (size_t b = 0; b < c.n; b++)
            for (size_t d = 0; d < kk.n; d++)
                for (size_t e = 0; e < npair; e++)
                    for (size_t f = 0; f < fr.n; f++) {
                        isw_iso q;
                        memset(&q, 0, sizeof q); /* padding too: cases are compared bytewise */
                        q.mass_t = job->mass_t;
                        q.g_mps2 = job->g_mps2;
                        q.law = (isw_law)law;
                        q.mu0 = mu.v[a];
                        q.c_kns_m = c.v[b];
                        q.k_kn_m = kk.v[d];
                        q.h1_m = pair1[e];
                        q.h0_m = pair0[e];
#define ISW_X_(id, key, alias, name, field, ...)                                                   \
    if (law == ISW_LAW_##id) q.field = fr.v[f];
                        ISW_LAW_LIST(ISW_X_)
#undef ISW_X_
                        isw_err ce;
                        if (isw_iso_check(&q, &ce) != ISW_OK) {
                            fail_kv(p, ISW_ERR_RANGE, s, kh,
                                    "case C=%g K=%g h1=%g h0=%g mu0=%g %s=%g: %s", q.c_kns_m,
                                    q.k_kn_m, q.h1_m, q.h0_m, q.mu0, isw_law_param(law), fr.v[f],
                                    ce.msg);
                            goto out;
                        }
                        cb->v[cb->n] = q;
                        cb->grid[cb->n] = gi;
                        cb->n++;
                    }
    ok = 1;
out:
    isw_free(c.v);
    isw_free(kk.v);
    isw_free(h1.v);
    isw_free(h0.v);
    isw_free(mu.v);
    isw_free(fr.v);
    isw_free(pair1);
    isw_free(pair0);
    return ok;
}

/* Exact, total order on cases for duplicate detection. */
static int case_cmp(const isw_iso *a, const isw_iso *b)
{
    const double fa[] = {a->mass_t, a->k_kn_m,  a->c_kns_m,  a->h1_m,  a->h0_m,
                         a->mu0,    a->r_per_m, a->vd_per_m, a->g_mps2};
    const double fb[] = {b->mass_t, b->k_kn_m,  b->c_kns_m,  b->h1_m,  b->h0_m,
                         b->mu0,    b->r_per_m, b->vd_per_m, b->g_mps2};
    if (a->law != b->law) return a->law < b->law ? -1 : 1;
    for (size_t i = 0; i < sizeof fa / sizeof fa[0]; i++)
        if (fa[i] != fb[i]) return fa[i] < fb[i] ? -1 : 1;
    return 0;
}

/* Drop cases equal to an earlier one, keeping first positions. */
static isw_status dedupe(cases_buf *cb, size_t *ndup)
{
    *ndup = 0;
    if (cb->n < 2) return ISW_OK;
    size_t *idx = isw_alloc(cb->n * sizeof *idx);
    unsigned char *drop = isw_calloc(cb->n, 1);
    if (!idx || !drop) {
        isw_free(idx);
        isw_free(drop);
        return ISW_ERR_NOMEM;
    }
    for (size_t i = 0; i < cb->n; i++)
        idx[i] = i;
    /* Stable merge sort of indices (qsort has no context pointer and is not stable). */
    size_t *tmp = isw_alloc(cb->n * sizeof *tmp);
    if (!tmp) {
        isw_free(idx);
        isw_free(drop);
        return ISW_ERR_NOMEM;
    }
    for (size_t w = 1; w < cb->n; w *= 2) {
        for (size_t lo = 0; lo < cb->n; lo += 2 * w) {
            size_t mid = lo + w < cb->n ? lo + w : cb->n;
            size_t hi = lo + 2 * w < cb->n ? lo + 2 * w : cb->n;
            size_t i = lo, j = mid, o = lo;
            while (i < mid && j < hi) {
                int c = case_cmp(&cb->v[idx[i]], &cb->v[idx[j]]);
                tmp[o++] = (c < 0 || (c == 0 && idx[i] < idx[j])) ? idx[i++] : idx[j++];
            }
            while (i < mid)
                tmp[o++] = idx[i++];
            while (j < hi)
                tmp[o++] = idx[j++];
        }
        memcpy(idx, tmp, cb->n * sizeof *idx);
    }
    isw_free(tmp);
    for (size_t i = 1; i < cb->n; i++)
        if (case_cmp(&cb->v[idx[i]], &cb->v[idx[i - 1]]) == 0) {
            drop[idx[i]] = 1; /* stable order: idx[i-1] < idx[i], the first one stays */
            (*ndup)++;
        }
    size_t o = 0;
    for (size_t i = 0; i < cb->n; i++)
        if (!drop[i]) {
            cb->v[o] = cb->v[i];
            cb->grid[o] = cb->grid[i];
            o++;
        }
    cb->n = o;
    isw_free(idx);
    isw_free(drop);
    return ISW_OK;
}

static int do_records(parser *p, isw_job *job)
{
    static const char *const srcs[] = {"synth", "files", "library", NULL};
    static const char *const fmts[] = {"auto", "at2", "txt2", "txt1", NULL};
    section *s = find_sec(p, SEC_RECORDS);
    isw_job_records *r = &job->records;
    const kv *k;
    r->opts = isw_record_opts_default();
    if (!s)
        return fail_at(p, ISW_ERR_PARSE, 1,
                       "missing section [records] (source = synth|files|"
                       "library)");
    int src;
    if (!require(p, s, "source", &k, "(synth|files|library)") ||
        (src = get_word(p, s, k, srcs)) < 0)
        return 0;
    r->source = (isw_recsrc)src;
    if (src == ISW_RECSRC_SYNTH) {
        uint64_t v = 20;
        if (!forbid(p, s, "path", "with source = files or library") ||
            !forbid(p, s, "include", "with source = files or library") ||
            !forbid(p, s, "exclude", "with source = files or library") ||
            !forbid(p, s, "format", "with source = files") ||
            !forbid(p, s, "dt", "with source = files") ||
            !forbid(p, s, "unit", "with source = files") ||
            !forbid(p, s, "max_pga", "with source = files"))
            return 0;
        if ((k = get(s, "count")) && !get_uint(p, s, k, 1, 100000, &v)) return 0;
        r->count = (size_t)v;
        r->seed = 1;
        if ((k = get(s, "seed")) && !get_uint(p, s, k, 0, UINT64_MAX - 10, &r->seed)) return 0;
        static const char *const models[] = {"boore03", "matched", NULL};
        int m = ISW_SYNTH_BOORE03;
        if ((k = get(s, "model")) && (m = get_word(p, s, k, models)) < 0) return 0;
        r->model = (isw_synth_model)m;
        if (m != ISW_SYNTH_MATCHED &&
            (!forbid(p, s, "lowcut", "with model = boore03 (its low-cut is the model's)") ||
             !forbid(p, s, "check_periods", "with model = boore03 (it is not matched)")))
            return 0;
        /* the matched generator's low-cut (Hz, at most 1/6 s: the band's end) and check grid */
        r->lowcut_hz = 0.05;
        if ((k = get(s, "lowcut")) && !get_number_in(p, s, k, 0, 0, 1.0 / 6.0, &r->lowcut_hz))
            return 0;
        r->check_periods = 391;
        if ((k = get(s, "check_periods"))) {
            if (!get_uint(p, s, k, 0, 100000, &v)) return 0;
            if (v == 1) return fail_kv(p, ISW_ERR_RANGE, s, k, "give 0 (none) or 2 to 100000");
            r->check_periods = (size_t)v;
        }
        return 1;
    }
    if (!forbid(p, s, "count", "with source = synth") ||
        !forbid(p, s, "seed", "with source = synth") ||
        !forbid(p, s, "model", "with source = synth") ||
        !forbid(p, s, "lowcut", "with source = synth") ||
        !forbid(p, s, "check_periods", "with source = synth"))
        return 0;
    if (!require(p, s, "path", &k,
                 src == ISW_RECSRC_FILES ? "(a folder, a file or @LIST)" : "(LIB.h5)"))
        return 0;
    const char *pth = k->val;
    if (src == ISW_RECSRC_FILES && pth[0] == '@') {
        r->is_list = 1;
        pth++;
    }
    if (!*pth) return fail_kv(p, ISW_ERR_PARSE, s, k, "empty path");
    r->path = isw_strdup(pth);
    r->path_abs = r->path ? path_join(job->dir, pth) : NULL;
    if (!r->path_abs) return fail_kv(p, ISW_ERR_NOMEM, s, k, "out of memory");
    if (r->is_list && (!forbid(p, s, "include", "with a folder or a library (not @LIST)") ||
                       !forbid(p, s, "exclude", "with a folder or a library (not @LIST)")))
        return 0;
    if ((k = get(s, "include")) && !get_globs(p, s, k, &r->include, &r->ninclude)) return 0;
    if ((k = get(s, "exclude")) && !get_globs(p, s, k, &r->exclude, &r->nexclude)) return 0;
    if (src == ISW_RECSRC_LIBRARY) {
        /* A library stores samples in g with their own dt. */
        return forbid(p, s, "format", "with source = files") &&
               forbid(p, s, "dt", "with source = files") &&
               forbid(p, s, "unit", "with source = files") &&
               forbid(p, s, "max_pga", "with source = files");
    }
    int f = ISW_FMT_AUTO;
    if ((k = get(s, "format")) && (f = get_word(p, s, k, fmts)) < 0) return 0;
    r->opts.format = (isw_record_format)f;
    if ((k = get(s, "dt"))) {
        if (f != ISW_FMT_TXT1 && f != ISW_FMT_AUTO)
            return fail_kv(p, ISW_ERR_PARSE, s, k,
                           "only valid with format = txt1 or auto (the file has its own step)");
        if (!get_number_in(p, s, k, 0, 1, 10, &r->opts.dt_s)) return 0;
    } else if (f == ISW_FMT_TXT1) {
        return fail_at(p, ISW_ERR_PARSE, s->line,
                       "[records]: missing key 'dt' (one-column files need the sample step)");
    }
    /* The factor that turns the file's samples into g; the job's g is the one the model uses.
     * The record reader refuses a PGA as read above max_pga (its default limit otherwise). */
    if ((k = get(s, "unit")) && isw_record_opts_unit(&r->opts, k->val, job->g_mps2, NULL) != ISW_OK)
        return fail_kv(p, ISW_ERR_PARSE, s, k, "'%s' is not one of " ISW_RECORD_UNITS, k->val);
    if ((k = get(s, "max_pga")) && !get_number_in(p, s, k, 0, 1, 1000, &r->opts.max_pga_g))
        return 0;
    return 1;
}

static int do_target(parser *p, isw_job *job)
{
    static const char *const kinds[] = {"gb50011", "file", NULL};
    static const char *const sites[] = {"I0", "I1", "II", "III", "IV", NULL};
    /* indices 0-3 are the isw_gb_tail values; "linear" is extend's other name */
    static const char *const beyond[] = {"extend", "clamp", "none", "constant_sd", "linear", NULL};
    section *s = find_sec(p, SEC_TARGET);
    isw_job_target *t = &job->target;
    const kv *k;
    int v;
    uint64_t u;
    t->kind = ISW_TARGET_GB50011;
    t->site_class = ISW_SITE_III;
    t->design_group = 1;
    t->damping = 0.05;
    t->beyond_6s = ISW_GB_TAIL_DEFAULT;
    if (!s) return 1;
    if ((k = get(s, "spectrum")) && (v = get_word(p, s, k, kinds)) >= 0)
        t->kind = (isw_target_kind)v;
    if (p->failed) return 0;
    if ((k = get(s, "damping")) && !get_number_in(p, s, k, 0, 1, 0.99, &t->damping)) return 0;
    if (t->kind == ISW_TARGET_TABLE) {
        if (!forbid(p, s, "site_class", "with spectrum = gb50011") ||
            !forbid(p, s, "design_group", "with spectrum = gb50011") ||
            !forbid(p, s, "beyond_6s", "with spectrum = gb50011") ||
            !require(p, s, "file", &k, "(spectrum = file needs a two-column period/Sa file)"))
            return 0;
        if (!*k->val) return fail_kv(p, ISW_ERR_PARSE, s, k, "empty path");
        t->file = isw_strdup(k->val);
        t->file_abs = t->file ? path_join(job->dir, k->val) : NULL;
        if (!t->file_abs) return fail_kv(p, ISW_ERR_NOMEM, s, k, "out of memory");
        return 1;
    }
    if (!forbid(p, s, "file", "with spectrum = file")) return 0;
    if ((k = get(s, "site_class"))) {
        if ((v = get_word(p, s, k, sites)) < 0) return 0;
        t->site_class = (isw_site_class)v;
    }
    if ((k = get(s, "design_group"))) {
        if (!get_uint(p, s, k, 1, 3, &u)) return 0;
        t->design_group = (int)u;
    }
    if ((k = get(s, "beyond_6s"))) {
        if ((v = get_word(p, s, k, beyond)) < 0) return 0;
        t->beyond_6s = v == 4 ? ISW_GB_TAIL_LINEAR : (isw_gb_tail)v;
    }
    return 1;
}

/* [scaling] min_factor, max_factor, outside: limits on every analysis's factor (scale.h). */
static int do_factor_limits(parser *p, const section *s, isw_job_scaling *c)
{
    static const char *const outside[] = {"refuse", "drop", NULL};
    const kv *k;
    int v;
    if ((k = get(s, "min_factor")) && !get_number_in(p, s, k, 0, 1, 1e6, &c->min_factor)) return 0;
    if ((k = get(s, "max_factor")) && !get_number_in(p, s, k, 0, 1, 1e6, &c->max_factor)) return 0;
    if (k && c->min_factor > c->max_factor)
        return fail_kv(p, ISW_ERR_RANGE, s, k, "%s is below min_factor %g", k->val, c->min_factor);
    if (!(k = get(s, "outside"))) return 1;
    if (!c->min_factor && !c->max_factor)
        return fail_kv(p, ISW_ERR_PARSE, s, k, "only valid with min_factor or max_factor");
    if ((v = get_word(p, s, k, outside)) < 0) return 0;
    c->drop_outside = v;
    return 1;
}

static int do_scaling(parser *p, isw_job *job)
{
    static const char *const methods[] = {"logls", "pga", "sat1", "sa", NULL};
    static const char *const grids[] = {"log", "uniform", NULL};
    static const char *const peaks[] = {"sub-steps", "in-step", NULL}; /* isw_peak_mode order */
    section *s = find_sec(p, SEC_SCALING);
    isw_job_scaling *c = &job->scaling;
    const kv *k;
    int v;
    c->method = ISW_SCALE_LOGLS;
    c->band_lo_s = 0.1;
    c->band_hi_s = 6.0;
    c->periods = 100;
    c->grid = ISW_PGRID_LOG;
    c->t1_s = 0;
    c->peak = ISW_PEAK_SUBSTEPS;
    if (!s) return 1;
    if ((k = get(s, "peak"))) {
        if ((v = get_word(p, s, k, peaks)) < 0) return 0;
        c->peak = (isw_peak_mode)v;
    }
    if ((k = get(s, "method"))) {
        if ((v = get_word(p, s, k, methods)) < 0) return 0;
        c->method = (isw_scale_method)v;
    }
    if (!do_factor_limits(p, s, c)) return 0;
    if (c->method != ISW_SCALE_LOGLS) {
        if (!forbid(p, s, "band", "with method = logls") ||
            !forbid(p, s, "periods", "with method = logls") ||
            !forbid(p, s, "grid", "with method = logls"))
            return 0;
    }
    int by_t1 = c->method == ISW_SCALE_SAT1 || c->method == ISW_SCALE_SA;
    if (!by_t1 && !forbid(p, s, "t1", "with method = sat1 or sa")) return 0;
    if (by_t1) {
        if (!require(p, s, "t1", &k, "(the period of Sa(T1), s)") ||
            !get_number_in(p, s, k, 0, 1, 100, &c->t1_s))
            return 0;
        c->band_lo_s = c->band_hi_s = 0;
        c->periods = 0;
        return 1;
    }
    if (c->method == ISW_SCALE_PGA) {
        c->band_lo_s = c->band_hi_s = 0;
        c->periods = 0;
        return 1;
    }
    if ((k = get(s, "band"))) {
        const char *col = strchr(k->val, ':');
        decimal lo, hi;
        const char *b0 = k->val, *b1 = col ? col + 1 : NULL;
        size_t n0 = col ? trim(&b0, (size_t)(col - k->val)) : 0;
        size_t n1 = col ? trim(&b1, strlen(b1)) : 0;
        if (!col || !parse_decimal(b0, n0, &lo) || !parse_decimal(b1, n1, &hi))
            return fail_kv(p, ISW_ERR_PARSE, s, k, "'%s' is not a band LO:HI (s)", k->val);
        if (!(lo.v > 0) || !(hi.v > lo.v) || hi.v > 100)
            return fail_kv(p, ISW_ERR_RANGE, s, k, "band %s needs 0 < LO < HI <= 100 s", k->val);
        c->band_lo_s = lo.v;
        c->band_hi_s = hi.v;
    }
    if ((k = get(s, "periods"))) {
        uint64_t u;
        if (!get_uint(p, s, k, 2, 100000, &u)) return 0;
        c->periods = (size_t)u;
    }
    if ((k = get(s, "grid"))) {
        if ((v = get_word(p, s, k, grids)) < 0) return 0;
        c->grid = (isw_period_grid)v;
    }
    return 1;
}

/* The factor limits must leave room for a record over the levels: max/min >= hi/lo. */
static int check_factor_span(parser *p, const isw_job *job)
{
    const isw_job_scaling *c = &job->scaling;
    double lo = job->levels_g[0], hi = job->levels_g[job->nlevels - 1];
    if (!(c->min_factor > 0 && c->max_factor > 0) || c->max_factor * lo >= c->min_factor * hi)
        return 1;
    section *s = find_sec(p, SEC_SCALING);
    return fail_kv(p, ISW_ERR_RANGE, s, get(s, "max_factor"),
                   "no record can keep its factor within %g-%g at every level %g-%g g (a "
                   "record's factor at the highest level is %g times that at the lowest)",
                   c->min_factor, c->max_factor, lo, hi, hi / lo);
}

static int do_levels(parser *p, isw_job *job)
{
    section *s = find_sec(p, SEC_LEVELS);
    const kv *k;
    dlist l;
    int sa = job->scaling.method == ISW_SCALE_SA; /* the levels are each record's Sa(T1) */
    const char *key = sa ? "sa" : "pga";
    if (!s) return fail_at(p, ISW_ERR_PARSE, 1, "missing section [levels] (pga = 0.01:1.00:0.01)");
    const kv *km = get(s, "max_level");
    double maxl = ISW_JOB_MAX_LEVEL_G;
    if (km && !get_number_in(p, s, km, 0, 1, 1000, &maxl)) return 0;
    if (!forbid(p, s, sa ? "pga" : "sa",
                sa ? "without [scaling] method = sa (with it the levels are Sa(T1): sa = ...)"
                   : "with [scaling] method = sa (the levels are then each record's Sa(T1))") ||
        !require(p, s, key, &k, sa ? "(Sa(T1) levels, g)" : "(target PGA levels, g)") ||
        !parse_list(p, s, k, &l))
        return 0;
    job->levels_g = l.v;
    job->nlevels = l.n;
    if (!list_min(p, s, k, &l, 1, "level")) return 0;
    for (size_t i = 1; i < l.n; i++)
        if (!(l.v[i] > l.v[i - 1]))
            return fail_kv(p, ISW_ERR_RANGE, s, k, "levels must increase (%.15g follows %.15g)",
                           l.v[i], l.v[i - 1]);
    /* Levels are in g: a list written in percent of g (10:100:10) would ask for 10-100 g. */
    if (l.v[l.n - 1] > maxl)
        return fail_kv(p, ISW_ERR_RANGE, s, k,
                       "levels up to %.15g g exceed %g g: levels are in g, not percent of g "
                       "(10 %% of g is 0.1); max_level = G allows more",
                       l.v[l.n - 1], maxl);
    return check_factor_span(p, job);
}

static int do_ds(parser *p, isw_job *job)
{
    section *s = find_sec(p, SEC_DS);
    isw_measure_default_ds(job->ds);
    for (int m = 0; m < ISW_NMEASURES; m++) {
        const kv *k = get(s, isw_measure_key(m));
        dlist l;
        if (!k) continue;
        if (!parse_list(p, s, k, &l)) return 0;
        if (l.n != ISW_NDS) {
            isw_free(l.v);
            return fail_kv(p, ISW_ERR_RANGE, s, k, "needs exactly %d thresholds DS1..DS%d, got %zu",
                           ISW_NDS, ISW_NDS, l.n);
        }
        int ok = list_min(p, s, k, &l, 1, "threshold");
        for (size_t i = 1; ok && i < l.n; i++)
            if (!(l.v[i] > l.v[i - 1]))
                ok = fail_kv(p, ISW_ERR_RANGE, s, k, "thresholds must increase DS1 < ... < DS4");
        if (ok) memcpy(job->ds[m], l.v, sizeof job->ds[m]);
        isw_free(l.v);
        if (!ok) return 0;
    }
    return 1;
}

static int do_integration(parser *p, isw_job *job)
{
    /* (in isw_method's order: the word's index is the method) */
    static const char *const methods[] = {"event", "paper", "event32", NULL};
    section *s = find_sec(p, SEC_INTEGRATION);
    const kv *k;
    int v;
    uint64_t u;
    /* kernel.h's isw_kopts_default values, spelled out: io must not need the kernel object. */
    job->kopts.method = ISW_METHOD_EVENT;
    job->kopts.substeps = 1;
    job->kopts.tail_s = 60.0;
    if ((k = get(s, "method"))) {
        if ((v = get_word(p, s, k, methods)) < 0) return 0;
        job->kopts.method = (isw_method)v;
    }
    if ((k = get(s, "substeps"))) {
        if (!get_uint(p, s, k, 1, 4096, &u)) return 0;
        job->kopts.substeps = (int)u;
    }
    if ((k = get(s, "tail")) && !get_number_in(p, s, k, 0, 0, 86400, &job->kopts.tail_s)) return 0;
    return 1;
}

static int do_output(parser *p, isw_job *job)
{
    static const char *const bools[] = {"no", "yes", "false", "true", "0", "1", "off", "on", NULL};
    section *s = find_sec(p, SEC_OUTPUT);
    const kv *k;
    int v;
    uint64_t u;
    job->keep_peaks = 0;
    job->checkpoint_interval_s = 30.0;
    job->cases_per_item = 8;
    if ((k = get(s, "peaks"))) {
        if ((v = get_word(p, s, k, bools)) < 0) return 0;
        job->keep_peaks = v & 1;
    }
    if ((k = get(s, "checkpoint_interval")) &&
        !get_number_in(p, s, k, 0, 1, 86400, &job->checkpoint_interval_s))
        return 0;
    if ((k = get(s, "cases_per_item"))) {
        if (!get_uint(p, s, k, 1, 1000000, &u)) return 0;
        job->cases_per_item = (size_t)u;
    }
    return 1;
}

/* ---------------------------------------------------------------------------------------------
 * Canonical form and hash */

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

/* ---------------------------------------------------------------------------------------------
 * Entry points */

isw_status isw_job_parse(const char *text, size_t len, const char *path, isw_job **out,
                         isw_err *err)
{
    parser p;
    isw_job *job = NULL;
    cases_buf cb = {0};
    *out = NULL;
    ISW_ASSERT(text != NULL || len == 0);
    if (!text) text = "";
    memset(&p, 0, sizeof p);
    p.path = path ? path : "<string>";
    p.has_path = path != NULL;
    p.text = text;
    p.len = len;
    isw_err_clear(&p.err);

    job = isw_calloc(1, sizeof *job);
    if (!job) return isw_err_set(err, ISW_ERR_NOMEM, "%s: out of memory", p.path);
    job->text = dup_range(text, len);
    job->text_len = len;
    job->path = isw_strdup(p.path);
    job->dir = path ? dir_of(path) : isw_strdup(".");
    if (!job->text || !job->path || !job->dir) {
        fail_at(&p, ISW_ERR_NOMEM, 0, "out of memory");
        goto done;
    }

    int rc = ini_parse_stream(read_line, &p, on_key, &p);
    if (rc > 0 && (!p.failed || rc < p.fail_line)) {
        /* inih found a line that is neither a header nor key = value before our first error. */
        const char *b;
        size_t n;
        line_text(text, len, rc, &b, &n);
        p.failed = 0;
        fail_at(&p, ISW_ERR_PARSE, rc,
                "syntax error: expected '[section]' or 'key = value', "
                "got '%.*s'",
                (int)(n > 60 ? 60 : n), b);
    } else if (rc < 0 && !p.failed) {
        fail_at(&p, ISW_ERR_NOMEM, 0, "out of memory (ini parser)");
    }
    if (p.failed) goto done;

    /* Interpret: [job] first (mass and g go into every case), then the grids in file order. */
    if (!do_job(&p, job)) goto done;
    size_t ngrid = 0;
    for (size_t i = 0; i < p.nsecs; i++)
        ngrid += p.secs[i].kind == SEC_GRID;
    if (ngrid == 0) {
        fail_at(&p, ISW_ERR_PARSE, 1, "no [grid NAME] section: the job has no cases");
        goto done;
    }
    job->grids = isw_calloc(ngrid, sizeof *job->grids);
    if (!job->grids) {
        fail_at(&p, ISW_ERR_NOMEM, 0, "out of memory");
        goto done;
    }
    for (size_t i = 0; i < p.nsecs; i++) {
        section *s = &p.secs[i];
        if (s->kind != SEC_GRID) continue;
        job->grids[job->ngrids] = isw_strdup(s->name);
        if (!job->grids[job->ngrids]) {
            fail_at(&p, ISW_ERR_NOMEM, s->line, "out of memory");
            goto done;
        }
        job->ngrids++;
        if (s->nkv == 0) {
            fail_at(&p, ISW_ERR_PARSE, s->line, "[%s]: empty grid", s->label);
            goto done;
        }
        if (!do_grid(&p, s, job->ngrids - 1, job, &cb)) goto done;
    }
    if (dedupe(&cb, &job->nduplicates) != ISW_OK) {
        fail_at(&p, ISW_ERR_NOMEM, 0, "out of memory");
        goto done;
    }
    if (!sample_cases(&p, job, &cb)) goto done;
    job->cases = cb.v;
    job->case_grid = cb.grid;
    job->ncases = cb.n;
    cb.v = NULL;
    cb.grid = NULL;
    if (!do_records(&p, job) || !do_target(&p, job) || !do_scaling(&p, job) ||
        !do_levels(&p, job) || !do_ds(&p, job) || !do_integration(&p, job) || !do_output(&p, job))
        goto done;

    char *canon = NULL;
    size_t clen = 0;
    if (isw_job_canonical(job, &canon, &clen, &p.err) != ISW_OK) {
        p.failed = 1;
        goto done;
    }
    job->hash = (uint64_t)XXH3_64bits(canon, clen);
    isw_free(canon);

done:
    for (size_t i = 0; i < p.nsecs; i++)
        section_free(&p.secs[i]);
    isw_free(p.secs);
    isw_free(cb.v);
    isw_free(cb.grid);
    if (p.failed) {
        isw_job_free(job);
        if (err) *err = p.err;
        return p.err.code;
    }
    *out = job;
    isw_err_clear(err);
    return ISW_OK;
}

#define ISW_JOB_MAX_BYTES ((size_t)16 << 20) /* a job file is text a person writes */

isw_status isw_job_load(const char *path, isw_job **out, isw_err *err)
{
    *out = NULL;
    FILE *fp = fopen(path, "rb");
    if (!fp) return isw_err_set(err, ISW_ERR_IO, "%s: %s", path, strerror(errno));
    size_t cap = 4096, n = 0;
    char *buf = isw_alloc(cap);
    isw_status st = ISW_OK;
    if (!buf) {
        fclose(fp);
        return isw_err_set(err, ISW_ERR_NOMEM, "%s: out of memory", path);
    }
    for (;;) {
        if (n == cap) {
            if (cap >= ISW_JOB_MAX_BYTES) {
                st = isw_err_set(err, ISW_ERR_RANGE, "%s: larger than %zu bytes: not a job file",
                                 path, ISW_JOB_MAX_BYTES);
                break;
            }
            char *nb = isw_realloc(buf, cap * 2);
            if (!nb) {
                st = isw_err_set(err, ISW_ERR_NOMEM, "%s: out of memory", path);
                break;
            }
            buf = nb;
            cap *= 2;
        }
        size_t got = fread(buf + n, 1, cap - n, fp);
        n += got;
        if (got == 0) {
            if (ferror(fp)) st = isw_err_set(err, ISW_ERR_IO, "%s: read error", path);
            break;
        }
    }
    fclose(fp);
    if (st == ISW_OK) st = isw_job_parse(buf, n, path, out, err);
    isw_free(buf);
    return st;
}

/* ---------------------------------------------------------------------------------------------
 * Record files of a source = files job: the resolver's (recsrc.h), so a job reads a folder by
 * the same rule as every other command. */

void isw_job_paths_free(char **paths, size_t n)
{
    free_strv(paths, n);
}

isw_status isw_job_record_files(const isw_job *job, char ***paths, size_t *n, isw_err *err)
{
    const isw_job_records *r = &job->records;
    *paths = NULL;
    *n = 0;
    if (r->source != ISW_RECSRC_FILES)
        return isw_err_set(err, ISW_ERR_USAGE, "%s: records are not files (source = %s)", job->path,
                           isw_job_recsrc_name(r->source));
    char *spec = isw_recsrc_job_spec(job);
    if (!spec) return isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
    isw_recsrc_opts o = isw_recsrc_job_opts(job);
    isw_status st = isw_recsrc_files(spec, &o, paths, n, err);
    isw_free(spec);
    return st;
}

const char *isw_job_site_name(isw_site_class s)
{
    static const char *const names[] = {"I0", "I1", "II", "III", "IV"};
    return (unsigned)s < 5 ? names[s] : "?";
}

const char *isw_job_synth_model_name(isw_synth_model m)
{
    return m == ISW_SYNTH_BOORE03 ? "boore03" : m == ISW_SYNTH_MATCHED ? "matched" : "?";
}

const char *isw_job_recsrc_name(isw_recsrc s)
{
    static const char *const names[] = {"synth", "files", "library"};
    return (unsigned)s < 3 ? names[s] : "?";
}
