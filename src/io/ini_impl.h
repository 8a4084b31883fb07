/* ini_impl.h - the INI reader under job files (private to src/io): a text read through inih's
 * stream interface with every line counted, its sections and keys checked against a table the
 * caller gives, and typed values read from the stored keys with messages that name the file,
 * the line, the section and the key. A reader keeps only the first error; every function
 * returns 1 on success and 0 after an error (then nothing more is recorded).
 *
 * Thread-safety: one isw_ini per thread; the schema is read only. */
#ifndef ISOSWEEP_IO_INI_IMPL_H
#define ISOSWEEP_IO_INI_IMPL_H

#include <stddef.h>
#include <stdint.h>

#include "isosweep/status.h"

#define ISW_INI_MAX_KEYS 16 /* keys of one section, with the NULL end mark */

/* The sections a text may hold and the keys each accepts; anything else is an error. */
typedef struct isw_ini_schema {
    int nkinds;
    const char *const *names;                    /* section names, by kind */
    const char *const (*keys)[ISW_INI_MAX_KEYS]; /* keys[kind], NULL-terminated */
    int named_kind; /* the kind written "[kind NAME]", which may repeat with distinct names */
} isw_ini_schema;

typedef struct isw_ini_kv {
    const char *key; /* the schema's spelling (keys match case-insensitively) */
    char *val;       /* owned, trimmed, comment and quotes removed */
    int line;
} isw_ini_kv;

typedef struct isw_ini_sec {
    int kind;
    char *name;  /* the named kind's NAME (owned); NULL for the other kinds */
    char *label; /* "kind NAME" or the kind, for messages (owned) */
    int line;
    isw_ini_kv *kvs;
    size_t nkv, cap;
} isw_ini_sec;

typedef struct isw_ini {
    const isw_ini_schema *schema;
    const char *path; /* for messages */
    int has_path;     /* a path was given (else "<string>") */
    const char *text;
    size_t len, pos;
    int line; /* current line (1-based) */
    isw_ini_sec *secs;
    size_t nsecs, cap;
    isw_ini_sec *cur; /* section of the lines being read, NULL before the first header */
    int failed;
    int fail_line; /* line of the first error */
    isw_err err;   /* first error */
} isw_ini;

/* Set up a reader of text[0, len) (path NULL: "<string>"); nothing is read yet. */
void isw_ini_init(isw_ini *p, const isw_ini_schema *schema, const char *text, size_t len,
                  const char *path);
/* Read every section and key; 0 after the first error (in p->err). */
int isw_ini_read(isw_ini *p);
/* Release the sections; the error stays. */
void isw_ini_free(isw_ini *p);

/* The first section of a kind, NULL when absent; a key of a section (s may be NULL). */
isw_ini_sec *isw_ini_find(const isw_ini *p, int kind);
const isw_ini_kv *isw_ini_get(const isw_ini_sec *s, const char *key);

/* Record an error "path:line: what" (only the first one counts); return 0. */
int isw_ini_fail(isw_ini *p, isw_status st, int line, const char *fmt, ...)
    __attribute__((format(printf, 4, 5)));
/* The same as "path:line: [section] key 'k': what". */
int isw_ini_fail_kv(isw_ini *p, isw_status st, const isw_ini_sec *s, const isw_ini_kv *k,
                    const char *fmt, ...) __attribute__((format(printf, 5, 6)));

/* Small text helpers: a NUL-terminated copy of s[0, n) (NULL when out of memory), and [*b, *b+n)
 * trimmed of blanks (returns the new length and moves *b). */
char *isw_ini_dup(const char *s, size_t n);
size_t isw_ini_trim(const char **b, size_t n);

/* A decimal number as written: value = (neg ? -1 : 1) * mant * 10^exp10. exact is 0 when the
 * digits do not fit in 63 bits (then only v is meaningful). */
typedef struct isw_ini_decimal {
    int neg, exact;
    int64_t mant;
    int exp10;
    double v;
} isw_ini_decimal;

/* Strict decimal syntax: [+-] digits [. digits] [(e|E) [+-] digits], or [+-] . digits. No hex,
 * inf or nan, which strtod would accept. 0 when s[0, n) is not such a number. */
int isw_ini_decimal_parse(const char *s, size_t n, isw_ini_decimal *d);

typedef struct isw_ini_list {
    double *v; /* owned by the caller after success */
    size_t n;
} isw_ini_list;

/* A list: comma-separated items, each a number or a range start:stop:step (inclusive, exact in
 * decimal), at most max values, all distinct (a repeated value would repeat cases or levels). */
int isw_ini_list_parse(isw_ini *p, const isw_ini_sec *s, const isw_ini_kv *k, size_t max,
                       isw_ini_list *out);
/* All values >= 0 (strict: > 0); what names the value in the message. */
int isw_ini_list_min(isw_ini *p, const isw_ini_sec *s, const isw_ini_kv *k, const isw_ini_list *l,
                     int strict, const char *what);

/* A number; a number in (lo, hi] (lo_open) or [lo, hi]; a whole number in [lo, hi]. */
int isw_ini_number(isw_ini *p, const isw_ini_sec *s, const isw_ini_kv *k, double *out);
int isw_ini_number_in(isw_ini *p, const isw_ini_sec *s, const isw_ini_kv *k, double lo, int lo_open,
                      double hi, double *out);
int isw_ini_uint(isw_ini *p, const isw_ini_sec *s, const isw_ini_kv *k, uint64_t lo, uint64_t hi,
                 uint64_t *out);
/* One of names[] (NULL-terminated), case-insensitive; returns the index or -1 after failing. */
int isw_ini_word(isw_ini *p, const isw_ini_sec *s, const isw_ini_kv *k, const char *const *names);
/* Comma list of glob patterns, owned by the caller (also after a failure: *n are set). */
int isw_ini_globs(isw_ini *p, const isw_ini_sec *s, const isw_ini_kv *k, char ***out, size_t *n);

/* A key that has no effect in this configuration is an error: it would mislead the reader. */
int isw_ini_forbid(isw_ini *p, const isw_ini_sec *s, const char *key, const char *why);
/* A key that must be there; why (may be NULL) says what it is for. */
int isw_ini_require(isw_ini *p, const isw_ini_sec *s, const char *key, const isw_ini_kv **out,
                    const char *why);

/* The whole file at path, at most max bytes, in *buf (owned by the caller) and *n. */
isw_status isw_ini_slurp(const char *path, size_t max, char **buf, size_t *n, isw_err *err);

#endif
