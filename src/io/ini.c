/* ini.c - the INI reader under job files (contract in ini_impl.h): inih for the syntax, then
 * sections and keys checked against the caller's table, and typed values with exact decimal
 * ranges.
 *
 * Debian's inih 55 does not pass line numbers to the handler and has no length-bounded string
 * parser, so the text goes through ini_parse_stream with our own line reader: inih handles each
 * line completely before it asks for the next one, so the reader's line counter is the line of
 * every handler call. The reader also sees every section header (inih reports a section only
 * with its first key), so empty and unknown sections are caught, and it removes indentation,
 * which would otherwise turn an indented key into a continuation of the previous value. */
#include "ini_impl.h"

#include <ctype.h>
#include <errno.h>
#include <ini.h>
#include <inttypes.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

/* ---------------------------------------------------------------------------------------------
 * Errors and text */

int isw_ini_fail(isw_ini *p, isw_status st, int line, const char *fmt, ...)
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

int isw_ini_fail_kv(isw_ini *p, isw_status st, const isw_ini_sec *s, const isw_ini_kv *k,
                    const char *fmt, ...)
{
    char what[320];
    va_list ap;
    va_start(ap, fmt);
    vsnprintf(what, sizeof what, fmt, ap);
    va_end(ap);
    return isw_ini_fail(p, st, k->line, "[%s] key '%s': %s", s->label, k->key, what);
}

static void section_free(isw_ini_sec *s)
{
    for (size_t i = 0; i < s->nkv; i++)
        isw_free(s->kvs[i].val);
    isw_free(s->kvs);
    isw_free(s->name);
    isw_free(s->label);
}

char *isw_ini_dup(const char *s, size_t n)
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

size_t isw_ini_trim(const char **b, size_t n)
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

/* ---------------------------------------------------------------------------------------------
 * Sections and keys */

/* "job, grid NAME, records, ...": the schema's sections, for the unknown-section message. */
static void known_sections(const isw_ini_schema *sc, char *buf, size_t cap)
{
    buf[0] = '\0';
    for (int k = 0; k < sc->nkinds; k++) {
        size_t used = strlen(buf);
        snprintf(buf + used, cap - used, "%s%s%s", k ? ", " : "", sc->names[k],
                 k == sc->named_kind ? " NAME" : "");
    }
}

/* The kind of a header "[kind]" or "[kind NAME]" (b[0, n) is the text inside the brackets) and
 * its name in *nm, *nn; -1 after failing. */
static int header_kind(isw_ini *p, const char *b, size_t n, const char **nm, size_t *nn)
{
    const isw_ini_schema *sc = p->schema;
    size_t nk = 0;
    while (nk < n && !is_blank((unsigned char)b[nk]))
        nk++;
    *nm = b + nk;
    *nn = isw_ini_trim(nm, n - nk);
    int kind = -1;
    for (int k = 0; k < sc->nkinds; k++)
        if (strlen(sc->names[k]) == nk && strncasecmp(sc->names[k], b, nk) == 0) kind = k;
    if (kind < 0) {
        char known[400];
        known_sections(sc, known, sizeof known);
        isw_ini_fail(p, ISW_ERR_PARSE, p->line, "unknown section [%.*s] (known: %s)", (int)n, b,
                     known);
        return -1;
    }
    const char *kn = sc->names[kind];
    if (kind == sc->named_kind && *nn == 0) {
        isw_ini_fail(p, ISW_ERR_PARSE, p->line, "[%s] needs a name: [%s NAME]", kn, kn);
        return -1;
    }
    if (kind == sc->named_kind && !name_ok(*nm, *nn)) {
        isw_ini_fail(p, ISW_ERR_PARSE, p->line,
                     "%s name '%.*s': use letters, digits, '_', '-' and '.' only", kn, (int)*nn,
                     *nm);
        return -1;
    }
    if (kind != sc->named_kind && *nn > 0) {
        isw_ini_fail(p, ISW_ERR_PARSE, p->line, "section [%s] takes no name (got '%.*s')", kn,
                     (int)*nn, *nm);
        return -1;
    }
    return kind;
}

/* A new section of a kind (name nm[0, nn) for the named kind) after the duplicate check. */
static void header_add(isw_ini *p, int kind, const char *nm, size_t nn)
{
    const char *kn = p->schema->names[kind];
    int named = kind == p->schema->named_kind;
    for (size_t i = 0; i < p->nsecs; i++) {
        isw_ini_sec *o = &p->secs[i];
        if (o->kind != kind) continue;
        if (!named) {
            isw_ini_fail(p, ISW_ERR_PARSE, p->line, "duplicate section [%s] (first at line %d)", kn,
                         o->line);
            return;
        }
        if (strlen(o->name) == nn && memcmp(o->name, nm, nn) == 0) {
            isw_ini_fail(p, ISW_ERR_PARSE, p->line, "duplicate section [%s %s] (first at line %d)",
                         kn, o->name, o->line);
            return;
        }
    }
    if (p->nsecs == p->cap) {
        size_t cap = p->cap ? 2 * p->cap : 8;
        isw_ini_sec *s = isw_realloc(p->secs, cap * sizeof *s);
        if (!s) {
            isw_ini_fail(p, ISW_ERR_NOMEM, p->line, "out of memory");
            return;
        }
        p->secs = s;
        p->cap = cap;
    }
    isw_ini_sec *s = &p->secs[p->nsecs];
    memset(s, 0, sizeof *s);
    s->kind = kind;
    s->line = p->line;
    if (named) {
        s->name = isw_ini_dup(nm, nn);
        size_t cap = strlen(kn) + nn + 2;
        s->label = isw_alloc(cap);
        if (s->label) snprintf(s->label, cap, "%s %s", kn, s->name ? s->name : "");
    } else {
        s->label = isw_strdup(kn);
    }
    p->nsecs++; /* counted now so that section_free releases partial allocations */
    if ((named && !s->name) || !s->label) {
        isw_ini_fail(p, ISW_ERR_NOMEM, p->line, "out of memory");
        return;
    }
    p->cur = s;
}

/* A section header line "[kind]" or "[kind NAME]", seen by the reader before inih parses it. */
static void on_header(isw_ini *p, const char *line)
{
    const char *close = strchr(line, ']');
    if (!close) return; /* inih reports the missing ']' as a syntax error */
    const char *rest = close + 1;
    size_t nrest = isw_ini_trim(&rest, strlen(rest));
    if (nrest > 0 && rest[0] != ';' && rest[0] != '#') {
        isw_ini_fail(p, ISW_ERR_PARSE, p->line, "text after the section header: '%.*s'", (int)nrest,
                     rest);
        return;
    }
    const char *b = line + 1, *nm;
    size_t n = isw_ini_trim(&b, (size_t)(close - b)), nn;
    int kind = header_kind(p, b, n, &nm, &nn);
    if (kind >= 0) header_add(p, kind, nm, nn);
}

/* inih's reader callback: one line per call, de-indented, with the line counted. */
static char *read_line(char *str, int num, void *stream)
{
    isw_ini *p = stream;
    if (p->failed || p->pos >= p->len) return NULL;
    size_t start = p->pos, end = start;
    while (end < p->len && p->text[end] != '\n')
        end++;
    p->pos = end < p->len ? end + 1 : end;
    p->line++;
    if (p->line == 1 && end - start >= 3 && memcmp(p->text + start, "\xEF\xBB\xBF", 3) == 0)
        start += 3; /* UTF-8 byte-order mark */
    if (memchr(p->text + start, '\0', end - start)) {
        isw_ini_fail(p, ISW_ERR_PARSE, p->line, "NUL byte in the line");
        return NULL;
    }
    while (start < end && is_blank((unsigned char)p->text[start]))
        start++;
    size_t n = end - start;
    if (num < 3 || n + 2 > (size_t)num) { /* room for '\n' and NUL */
        isw_ini_fail(p, ISW_ERR_PARSE, p->line, "line longer than %d characters (split long lists)",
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

/* A value as stored: inih strips ' ;' comments; strip ' #' ones too, then surrounding quotes.
 * Returns the length and moves *v. */
static size_t clean_value(const char **v)
{
    size_t n = strlen(*v);
    for (size_t i = 0; i < n; i++)
        if ((*v)[i] == '#' && (i == 0 || is_blank((unsigned char)(*v)[i - 1]))) {
            n = i;
            break;
        }
    n = isw_ini_trim(v, n);
    if (n >= 2 && (*v)[0] == '"' && (*v)[n - 1] == '"') {
        (*v)++;
        n -= 2;
        n = isw_ini_trim(v, n);
    }
    return n;
}

/* inih's handler: store one key of the current section. */
static int on_key(void *user, const char *section_name, const char *name, const char *value)
{
    isw_ini *p = user;
    (void)section_name; /* the reader tracks sections itself, with their lines */
    if (p->failed) return 0;
    if (!p->cur)
        return isw_ini_fail(p, ISW_ERR_PARSE, p->line,
                            "key '%s' before any section header (e.g. [%s])", name,
                            p->schema->names[0]);
    isw_ini_sec *s = p->cur;
    if (!*name)
        return isw_ini_fail(p, ISW_ERR_PARSE, p->line, "[%s]: empty key before '='", s->label);
    const char *key = NULL;
    for (const char *const *k = p->schema->keys[s->kind]; *k; k++)
        if (strcasecmp(*k, name) == 0) key = *k;
    if (!key)
        return isw_ini_fail(p, ISW_ERR_PARSE, p->line, "[%s] key '%s': unknown key", s->label,
                            name);
    for (size_t i = 0; i < s->nkv; i++)
        if (s->kvs[i].key == key)
            return isw_ini_fail(p, ISW_ERR_PARSE, p->line,
                                "[%s] key '%s': duplicate key (first at line %d)", s->label, key,
                                s->kvs[i].line);
    const char *v = value;
    size_t n = clean_value(&v);
    if (s->nkv == s->cap) {
        size_t cap = s->cap ? 2 * s->cap : 8;
        isw_ini_kv *k = isw_realloc(s->kvs, cap * sizeof *k);
        if (!k) return isw_ini_fail(p, ISW_ERR_NOMEM, p->line, "out of memory");
        s->kvs = k;
        s->cap = cap;
    }
    isw_ini_kv *k = &s->kvs[s->nkv];
    k->key = key;
    k->line = p->line;
    k->val = isw_ini_dup(v, n);
    if (!k->val) return isw_ini_fail(p, ISW_ERR_NOMEM, p->line, "out of memory");
    s->nkv++;
    return 1;
}

isw_ini_sec *isw_ini_find(const isw_ini *p, int kind)
{
    for (size_t i = 0; i < p->nsecs; i++)
        if (p->secs[i].kind == kind) return &p->secs[i];
    return NULL;
}

const isw_ini_kv *isw_ini_get(const isw_ini_sec *s, const char *key)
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
    *n = isw_ini_trim(b, e - i);
}

void isw_ini_init(isw_ini *p, const isw_ini_schema *schema, const char *text, size_t len,
                  const char *path)
{
    memset(p, 0, sizeof *p);
    p->schema = schema;
    p->path = path ? path : "<string>";
    p->has_path = path != NULL;
    p->text = text;
    p->len = len;
    isw_err_clear(&p->err);
}

int isw_ini_read(isw_ini *p)
{
    int rc = ini_parse_stream(read_line, p, on_key, p);
    if (rc > 0 && (!p->failed || rc < p->fail_line)) {
        /* inih found a line that is neither a header nor key = value before our first error. */
        const char *b;
        size_t n;
        line_text(p->text, p->len, rc, &b, &n);
        p->failed = 0;
        isw_ini_fail(p, ISW_ERR_PARSE, rc,
                     "syntax error: expected '[section]' or 'key = value', "
                     "got '%.*s'",
                     (int)(n > 60 ? 60 : n), b);
    } else if (rc < 0 && !p->failed) {
        isw_ini_fail(p, ISW_ERR_NOMEM, 0, "out of memory (ini parser)");
    }
    return !p->failed;
}

void isw_ini_free(isw_ini *p)
{
    for (size_t i = 0; i < p->nsecs; i++)
        section_free(&p->secs[i]);
    isw_free(p->secs);
    p->secs = NULL;
    p->nsecs = p->cap = 0;
    p->cur = NULL;
}

isw_status isw_ini_slurp(const char *path, size_t max, char **out, size_t *nout, isw_err *err)
{
    *out = NULL;
    *nout = 0;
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
            if (cap >= max) {
                st = isw_err_set(err, ISW_ERR_RANGE, "%s: larger than %zu bytes: not a job file",
                                 path, max);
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
    if (st != ISW_OK) {
        isw_free(buf);
        return st;
    }
    *out = buf;
    *nout = n;
    return ISW_OK;
}

/* ---------------------------------------------------------------------------------------------
 * Values: decimal numbers, lists with ranges, integers, words */

int isw_ini_decimal_parse(const char *s, size_t n, isw_ini_decimal *d)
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
static int range_exact(const isw_ini_decimal *a, const isw_ini_decimal *b,
                       const isw_ini_decimal *st, double *vals, size_t cap, size_t *n,
                       const char **why)
{
    if (!a->exact || !b->exact || !st->exact) return -1;
    int e = a->exp10;
    if (b->exp10 < e) e = b->exp10;
    if (st->exp10 < e) e = st->exp10;
    int64_t iv[3];
    const isw_ini_decimal *src[3] = {a, b, st};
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

/* A growing list of values being read (l->v has room for cap). */
typedef struct vbuf {
    double *v;
    size_t n, cap;
} vbuf;

static int vbuf_add(vbuf *l, const double *v, size_t n)
{
    if (l->n + n > l->cap) {
        size_t cap = l->cap;
        while (l->n + n > cap)
            cap *= 2;
        double *nv = isw_realloc(l->v, cap * sizeof *nv);
        if (!nv) return 0;
        l->v = nv;
        l->cap = cap;
    }
    memcpy(l->v + l->n, v, n * sizeof *v);
    l->n += n;
    return 1;
}

/* One range item[0, len) = start:stop:step (c1 its first ':') appended to l. */
static int list_range(isw_ini *p, const isw_ini_sec *s, const isw_ini_kv *k, const char *item,
                      size_t len, const char *c1, size_t max, vbuf *l)
{
    const char *c2 = memchr(c1 + 1, ':', (size_t)(item + len - c1 - 1));
    isw_ini_decimal d[3];
    if (!c2 || memchr(c2 + 1, ':', (size_t)(item + len - c2 - 1)))
        return isw_ini_fail_kv(p, ISW_ERR_PARSE, s, k, "range '%.*s' must be start:stop:step",
                               (int)len, item);
    const char *pb[3] = {item, c1 + 1, c2 + 1};
    size_t pn[3] = {(size_t)(c1 - item), (size_t)(c2 - c1 - 1), (size_t)(item + len - c2 - 1)};
    for (int j = 0; j < 3; j++) {
        pn[j] = isw_ini_trim(&pb[j], pn[j]);
        if (!isw_ini_decimal_parse(pb[j], pn[j], &d[j]))
            return isw_ini_fail_kv(p, ISW_ERR_PARSE, s, k, "range '%.*s': '%.*s' is not a number",
                                   (int)len, item, (int)pn[j], pb[j]);
    }
    size_t room = max - l->n, got = 0, want = room;
    const char *why = "";
    /* Room for the range's values (+1 against rounding), at most what the list may still
     * hold; the exact count is checked by the range functions. */
    double q = (d[1].v - d[0].v) / d[2].v;
    if (d[2].v > 0 && q >= 0 && q + 2 < (double)room) want = (size_t)q + 2;
    double *tmp = isw_alloc(want * sizeof *tmp);
    if (!tmp) return isw_ini_fail_kv(p, ISW_ERR_NOMEM, s, k, "out of memory");
    int r = range_exact(&d[0], &d[1], &d[2], tmp, want, &got, &why);
    if (r < 0) r = range_float(d[0].v, d[1].v, d[2].v, tmp, want, &got, &why);
    if (!r) {
        isw_free(tmp);
        if (strcmp(why, "too many values") == 0)
            return isw_ini_fail_kv(p, ISW_ERR_RANGE, s, k, "range '%.*s': more than %zu values",
                                   (int)len, item, max);
        return isw_ini_fail_kv(p, ISW_ERR_PARSE, s, k, "range '%.*s': %s", (int)len, item, why);
    }
    int ok = vbuf_add(l, tmp, got);
    isw_free(tmp);
    return ok ? 1 : isw_ini_fail_kv(p, ISW_ERR_NOMEM, s, k, "out of memory");
}

/* Distinct values: a quadratic check is fine for lists of parameters, but levels and long
 * ranges can hold thousands, so sort a copy. */
static int list_distinct(isw_ini *p, const isw_ini_sec *s, const isw_ini_kv *k, const double *v,
                         size_t n)
{
    double *c = isw_alloc(n * sizeof *c);
    if (!c) return isw_ini_fail_kv(p, ISW_ERR_NOMEM, s, k, "out of memory");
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
            return isw_ini_fail_kv(p, ISW_ERR_PARSE, s, k, "value %.15g appears twice", dupv);
        }
    isw_free(c);
    return 1;
}

/* One item[0, len) of a list: a number or a range, appended to l. */
static int list_item(isw_ini *p, const isw_ini_sec *s, const isw_ini_kv *k, const char *item,
                     size_t len, size_t max, vbuf *l)
{
    if (len == 0)
        return isw_ini_fail_kv(p, ISW_ERR_PARSE, s, k, "empty item in the list '%s'", k->val);
    const char *c1 = memchr(item, ':', len);
    if (c1) return list_range(p, s, k, item, len, c1, max, l);
    isw_ini_decimal d;
    if (!isw_ini_decimal_parse(item, len, &d))
        return isw_ini_fail_kv(p, ISW_ERR_PARSE, s, k, "'%.*s' is not a number", (int)len, item);
    return vbuf_add(l, &d.v, 1) ? 1 : isw_ini_fail_kv(p, ISW_ERR_NOMEM, s, k, "out of memory");
}

int isw_ini_list_parse(isw_ini *p, const isw_ini_sec *s, const isw_ini_kv *k, size_t max,
                       isw_ini_list *out)
{
    const char *t = k->val;
    vbuf l = {NULL, 0, 16};
    out->v = NULL;
    out->n = 0;
    if (!*t) return isw_ini_fail_kv(p, ISW_ERR_PARSE, s, k, "empty list");
    l.v = isw_alloc(l.cap * sizeof *l.v);
    if (!l.v) return isw_ini_fail_kv(p, ISW_ERR_NOMEM, s, k, "out of memory");
    int ok = 1;
    for (;;) {
        const char *comma = strchr(t, ',');
        size_t len = comma ? (size_t)(comma - t) : strlen(t);
        const char *item = t;
        len = isw_ini_trim(&item, len);
        if (!(ok = list_item(p, s, k, item, len, max, &l))) break;
        if (l.n > max) {
            ok = isw_ini_fail_kv(p, ISW_ERR_RANGE, s, k, "more than %zu values", max);
            break;
        }
        if (!comma) break;
        t = comma + 1;
    }
    if (!ok || !list_distinct(p, s, k, l.v, l.n)) {
        isw_free(l.v);
        return 0;
    }
    out->v = l.v;
    out->n = l.n;
    return 1;
}

int isw_ini_list_min(isw_ini *p, const isw_ini_sec *s, const isw_ini_kv *k, const isw_ini_list *l,
                     int strict, const char *what)
{
    for (size_t i = 0; i < l->n; i++)
        if (strict ? !(l->v[i] > 0) : !(l->v[i] >= 0))
            return isw_ini_fail_kv(p, ISW_ERR_RANGE, s, k, "%s = %.15g must be %s 0", what, l->v[i],
                                   strict ? ">" : ">=");
    return 1;
}

int isw_ini_number(isw_ini *p, const isw_ini_sec *s, const isw_ini_kv *k, double *out)
{
    isw_ini_decimal d;
    if (!isw_ini_decimal_parse(k->val, strlen(k->val), &d))
        return isw_ini_fail_kv(p, ISW_ERR_PARSE, s, k, "'%s' is not a number", k->val);
    *out = d.v;
    return 1;
}

int isw_ini_number_in(isw_ini *p, const isw_ini_sec *s, const isw_ini_kv *k, double lo, int lo_open,
                      double hi, double *out)
{
    if (!isw_ini_number(p, s, k, out)) return 0;
    if ((lo_open ? !(*out > lo) : !(*out >= lo)) || !(*out <= hi))
        return isw_ini_fail_kv(p, ISW_ERR_RANGE, s, k, "%s is outside %s%g, %g]", k->val,
                               lo_open ? "(" : "[", lo, hi);
    return 1;
}

int isw_ini_uint(isw_ini *p, const isw_ini_sec *s, const isw_ini_kv *k, uint64_t lo, uint64_t hi,
                 uint64_t *out)
{
    const char *t = k->val;
    uint64_t v = 0;
    if (!*t)
        return isw_ini_fail_kv(p, ISW_ERR_PARSE, s, k, "empty value (expected a whole number)");
    for (; *t; t++) {
        if (!isdigit((unsigned char)*t))
            return isw_ini_fail_kv(p, ISW_ERR_PARSE, s, k, "'%s' is not a whole number", k->val);
        if (v > (UINT64_MAX - 9) / 10)
            return isw_ini_fail_kv(p, ISW_ERR_RANGE, s, k, "'%s' is too large", k->val);
        v = v * 10 + (uint64_t)(*t - '0');
    }
    if (v < lo || v > hi)
        return isw_ini_fail_kv(p, ISW_ERR_RANGE, s, k, "%s is outside [%" PRIu64 ", %" PRIu64 "]",
                               k->val, lo, hi);
    *out = v;
    return 1;
}

int isw_ini_word(isw_ini *p, const isw_ini_sec *s, const isw_ini_kv *k, const char *const *names)
{
    for (int i = 0; names[i]; i++)
        if (strcasecmp(names[i], k->val) == 0) return i;
    char opts[160] = "";
    for (int i = 0; names[i]; i++) {
        if (i) strncat(opts, "|", sizeof opts - strlen(opts) - 1);
        strncat(opts, names[i], sizeof opts - strlen(opts) - 1);
    }
    isw_ini_fail_kv(p, ISW_ERR_PARSE, s, k, "'%s' is not one of %s", k->val, opts);
    return -1;
}

int isw_ini_forbid(isw_ini *p, const isw_ini_sec *s, const char *key, const char *why)
{
    const isw_ini_kv *k = isw_ini_get(s, key);
    if (k) return isw_ini_fail_kv(p, ISW_ERR_PARSE, s, k, "only valid %s", why);
    return 1;
}

int isw_ini_require(isw_ini *p, const isw_ini_sec *s, const char *key, const isw_ini_kv **out,
                    const char *why)
{
    *out = isw_ini_get(s, key);
    if (!*out)
        return isw_ini_fail(p, ISW_ERR_PARSE, s->line, "[%s]: missing key '%s'%s%s", s->label, key,
                            why ? " " : "", why ? why : "");
    return 1;
}

int isw_ini_globs(isw_ini *p, const isw_ini_sec *s, const isw_ini_kv *k, char ***out, size_t *n)
{
    size_t cnt = 1;
    for (const char *t = k->val; *t; t++)
        cnt += *t == ',';
    char **g = isw_calloc(cnt, sizeof *g);
    if (!g) return isw_ini_fail_kv(p, ISW_ERR_NOMEM, s, k, "out of memory");
    *out = g;
    *n = 0;
    const char *t = k->val;
    for (size_t i = 0; i < cnt; i++) {
        const char *c = strchr(t, ',');
        size_t len = c ? (size_t)(c - t) : strlen(t);
        const char *b = t;
        len = isw_ini_trim(&b, len);
        if (len == 0)
            return isw_ini_fail_kv(p, ISW_ERR_PARSE, s, k, "empty pattern in '%s'", k->val);
        g[i] = isw_ini_dup(b, len);
        if (!g[i]) return isw_ini_fail_kv(p, ISW_ERR_NOMEM, s, k, "out of memory");
        *n = i + 1;
        t = c ? c + 1 : t + len;
    }
    return 1;
}
