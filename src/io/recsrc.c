/* recsrc.c - the record-source resolver (rules in recsrc.h): a source string is first resolved
 * into items (a text file, a whole library, one library record, a synth: string), then the
 * items are read. isw_recsrc_files stops after the first step. */
#include "isosweep/recsrc.h"

#include <ctype.h>
#include <dirent.h>
#include <errno.h>
#include <fnmatch.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>

#include "isosweep/reclib.h"
#include "isosweep/stochastic.h"
#include "isosweep/synth.h"

isw_recsrc_opts isw_recsrc_opts_default(void)
{
    isw_recsrc_opts o;
    memset(&o, 0, sizeof o);
    o.rec = isw_record_opts_default();
    return o;
}

/* ---- a job's [records] ---------------------------------------------------------------------- */

isw_recsrc_opts isw_recsrc_job_opts(const isw_job *job)
{
    const isw_job_records *r = &job->records;
    isw_recsrc_opts o = isw_recsrc_opts_default();
    o.rec = r->opts;
    o.include = r->include;
    o.ninclude = r->ninclude;
    o.exclude = r->exclude;
    o.nexclude = r->nexclude;
    return o;
}

char *isw_recsrc_job_spec(const isw_job *job)
{
    const isw_job_records *r = &job->records;
    if (!r->path_abs) return NULL;
    size_t n = strlen(r->path_abs) + 2;
    char *s = isw_alloc(n);
    if (s) snprintf(s, n, "%s%s", r->is_list ? "@" : "", r->path_abs);
    return s;
}

isw_recsrc_synth isw_recsrc_job_synth(const isw_job *job)
{
    isw_recsrc_synth sy = isw_recsrc_synth_default();
    sy.seed = job->records.seed;
    sy.count = job->records.count;
    sy.site = job->target.site_class;
    sy.group = job->target.design_group;
    sy.damping = job->target.damping;
    sy.beyond_6s = job->target.beyond_6s;
    sy.peak = job->scaling.peak;
    sy.model = job->records.model;
    sy.lowcut_hz = job->records.lowcut_hz;
    sy.check_periods = job->records.check_periods;
    sy.target_file = job->target.kind == ISW_TARGET_TABLE ? job->target.file_abs : NULL;
    return sy;
}

/* ---- items ----------------------------------------------------------------------------------- */

typedef enum item_kind { IT_TEXT, IT_LIB, IT_LIBREC, IT_SYNTH } item_kind;

typedef struct item {
    item_kind kind;
    char *path; /* file, library, or the whole synth: string */
    char *name; /* IT_LIBREC: the record's name */
} item;

typedef struct items {
    item *v;
    size_t n, cap;
} items;

static void items_free(items *it)
{
    for (size_t i = 0; i < it->n; i++) {
        isw_free(it->v[i].path);
        isw_free(it->v[i].name);
    }
    isw_free(it->v);
    memset(it, 0, sizeof *it);
}

/* Takes path and name (freed on failure). */
static isw_status items_push(items *it, item_kind k, char *path, char *name, isw_err *err)
{
    if (path && it->n == it->cap) {
        size_t cap = it->cap ? 2 * it->cap : 32;
        item *nv = isw_realloc(it->v, cap * sizeof *nv);
        if (nv) {
            it->v = nv;
            it->cap = cap;
        }
    }
    if (!path || it->n == it->cap) {
        isw_free(path);
        isw_free(name);
        return isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
    }
    it->v[it->n++] = (item){k, path, name};
    return ISW_OK;
}

static int ends_with_ci(const char *s, const char *suf)
{
    size_t a = strlen(s), b = strlen(suf);
    return a > b && strcasecmp(s + a - b, suf) == 0;
}

static int cmp_str(const void *a, const void *b)
{
    return strcmp(*(char *const *)a, *(char *const *)b);
}

static char *join_path(const char *dir, const char *name)
{
    if (name[0] == '/') return isw_strdup(name);
    size_t n = strlen(dir) + strlen(name) + 2;
    char *p = isw_alloc(n);
    if (p) snprintf(p, n, "%s%s%s", dir, dir[0] && dir[strlen(dir) - 1] == '/' ? "" : "/", name);
    return p;
}

static char *dir_of(const char *path)
{
    const char *slash = strrchr(path, '/');
    if (!slash) return isw_strdup(".");
    size_t n = slash == path ? 1 : (size_t)(slash - path);
    char *d = isw_alloc(n + 1);
    if (d) {
        memcpy(d, path, n);
        d[n] = '\0';
    }
    return d;
}

static int selected(const isw_recsrc_opts *o, const char *name)
{
    int in = o->ninclude == 0;
    for (size_t i = 0; !in && i < o->ninclude; i++)
        in = fnmatch(o->include[i], name, 0) == 0;
    for (size_t i = 0; in && i < o->nexclude; i++)
        in = fnmatch(o->exclude[i], name, 0) != 0;
    return in;
}

static void note(const isw_recsrc_opts *o, const char *path, const char *why)
{
    if (o->skipped) o->skipped(o->user, path, why);
}

/* The entries of folder dir not starting with '.', sorted by name, into *names[*n] (the
 * caller frees each and the array, also on failure). */
static isw_status list_dir(const char *dir, char ***names, size_t *n, isw_err *err)
{
    *names = NULL;
    *n = 0;
    DIR *d = opendir(dir);
    if (!d) return isw_err_set(err, ISW_ERR_IO, "%s: cannot open folder: %s", dir, strerror(errno));
    size_t cap = 0;
    isw_status st = ISW_OK;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.') continue;
        if (*n == cap) {
            cap = cap ? cap * 2 : 64;
            char **nn = isw_realloc(*names, cap * sizeof *nn);
            if (!nn) {
                st = isw_err_set(err, ISW_ERR_NOMEM, "%s: out of memory", dir);
                break;
            }
            *names = nn;
        }
        if (!((*names)[*n] = isw_strdup(e->d_name))) {
            st = isw_err_set(err, ISW_ERR_NOMEM, "%s: out of memory", dir);
            break;
        }
        (*n)++;
    }
    closedir(d);
    if (st == ISW_OK && *n) qsort(*names, *n, sizeof **names, cmp_str);
    return st;
}

/* Why files of a folder were left out, for the message when none is left. */
typedef struct dir_skips {
    int filtered;                          /* include/exclude left one out */
    char first[sizeof((isw_err *)0)->msg]; /* why the first .txt/.dat was not a record */
} dir_skips;

/* Folder entry name of dir: pushed onto it when it is a regular, selected record file; else
 * noted (o->skipped) and recorded in sk. Errors only for memory and unreadable files. */
static isw_status add_entry(items *it, const char *dir, const char *name, const isw_recsrc_opts *o,
                            dir_skips *sk, isw_err *err)
{
    char *p = join_path(dir, name);
    struct stat sb;
    if (!p) return isw_err_set(err, ISW_ERR_NOMEM, "%s: out of memory", dir);
    if (stat(p, &sb) != 0 || !S_ISREG(sb.st_mode)) {
        isw_free(p);
        return ISW_OK;
    }
    if (!selected(o, name)) {
        sk->filtered = 1;
        isw_free(p);
        return ISW_OK;
    }
    int at2 = ends_with_ci(name, ".at2");
    if (!at2 && !ends_with_ci(name, ".txt") && !ends_with_ci(name, ".dat")) {
        note(o, p, "not a record file name (*.AT2, *.txt, *.dat)");
        isw_free(p);
        return ISW_OK;
    }
    /* With format = at2 every .txt/.dat must be an AT2 record: its text lines are expected. */
    if (!at2 && o->rec.format != ISW_FMT_AT2) {
        isw_record_format fmt;
        isw_err tmp = {0};
        isw_status ds = isw_record_detect(p, &fmt, &tmp);
        if (ds == ISW_ERR_PARSE) { /* clearly not a record, e.g. MetaData.txt */
            const char *why = strstr(tmp.msg, "not a ground-motion record");
            note(o, p, why ? why : tmp.msg);
            if (!sk->first[0]) snprintf(sk->first, sizeof sk->first, "%s", tmp.msg);
            isw_free(p);
            return ISW_OK;
        }
        if (ds != ISW_OK) {
            isw_free(p);
            return isw_err_set(err, ds, "%s", tmp.msg);
        }
    }
    return items_push(it, IT_TEXT, p, NULL, err);
}

/* The folder rule (recsrc.h). */
static isw_status add_dir(items *it, const char *dir, const isw_recsrc_opts *o, isw_err *err)
{
    char **names;
    size_t n, before = it->n;
    isw_status st = list_dir(dir, &names, &n, err);
    dir_skips sk = {0, ""};
    for (size_t i = 0; st == ISW_OK && i < n; i++)
        st = add_entry(it, dir, names[i], o, &sk, err);
    for (size_t i = 0; i < n; i++)
        isw_free(names[i]);
    isw_free(names);
    if (st == ISW_OK && it->n == before)
        st = isw_err_set(
            err, ISW_ERR_PARSE, "%s: no record files in folder (*.AT2, *.txt, *.dat)%s%s%s", dir,
            sk.filtered ? " match include/exclude" : "", sk.first[0] ? "; skipped " : "", sk.first);
    return st;
}

static isw_status add_spec(items *it, const char *spec, const isw_recsrc_opts *o, int allow_list,
                           isw_err *err);

static isw_status add_list(items *it, const char *list, const isw_recsrc_opts *o, isw_err *err)
{
    FILE *fp = fopen(list, "r");
    if (!fp) return isw_err_set(err, ISW_ERR_IO, "%s: cannot open: %s", list, strerror(errno));
    char *dir = dir_of(list);
    if (!dir) {
        fclose(fp);
        return isw_err_set(err, ISW_ERR_NOMEM, "%s: out of memory", list);
    }
    char line[PATH_MAX + 2];
    long lineno = 0;
    size_t before = it->n;
    isw_status st = ISW_OK;
    while (st == ISW_OK && fgets(line, sizeof line, fp)) {
        lineno++;
        size_t len = strlen(line);
        if (len == sizeof line - 1 && line[len - 1] != '\n') {
            st = isw_err_set(err, ISW_ERR_PARSE, "%s:%ld: line too long", list, lineno);
            break;
        }
        while (len && (line[len - 1] == '\n' || line[len - 1] == '\r' || line[len - 1] == ' ' ||
                       line[len - 1] == '\t'))
            line[--len] = '\0';
        char *s = line;
        while (*s == ' ' || *s == '\t')
            s++;
        if (!*s || *s == '#') continue;
        if (*s == '@') {
            st = isw_err_set(err, ISW_ERR_PARSE, "%s:%ld: a list cannot name another list '%s'",
                             list, lineno, s);
            break;
        }
        char *p = strncmp(s, "synth:", 6) == 0 ? isw_strdup(s) : join_path(dir, s);
        if (!p) {
            st = isw_err_set(err, ISW_ERR_NOMEM, "%s: out of memory", list);
            break;
        }
        isw_err sub = {0};
        st = add_spec(it, p, o, 0, &sub);
        if (st != ISW_OK) isw_err_set(err, st, "%s:%ld: %s", list, lineno, sub.msg);
        isw_free(p);
    }
    if (st == ISW_OK && ferror(fp)) st = isw_err_set(err, ISW_ERR_IO, "%s: read error", list);
    if (st == ISW_OK && it->n == before)
        st = isw_err_set(err, ISW_ERR_PARSE, "%s: the list names no records", list);
    fclose(fp);
    isw_free(dir);
    return st;
}

static isw_status add_spec(items *it, const char *spec, const isw_recsrc_opts *o, int allow_list,
                           isw_err *err)
{
    if (spec[0] == '@' && allow_list) return add_list(it, spec + 1, o, err);
    if (strncmp(spec, "synth:", 6) == 0)
        return items_push(it, IT_SYNTH, isw_strdup(spec), NULL, err);
    struct stat sb;
    if (stat(spec, &sb) == 0) {
        if (S_ISDIR(sb.st_mode)) return add_dir(it, spec, o, err);
        return items_push(it, isw_reclib_is_library(spec) ? IT_LIB : IT_TEXT, isw_strdup(spec),
                          NULL, err);
    }
    int e = errno;
    const char *colon = strrchr(spec, ':');
    if (colon && colon != spec && colon[1]) {
        size_t n = (size_t)(colon - spec);
        char *lib = isw_alloc(n + 1);
        if (!lib) return isw_err_set(err, ISW_ERR_NOMEM, "%s: out of memory", spec);
        memcpy(lib, spec, n);
        lib[n] = '\0';
        if (stat(lib, &sb) == 0 && S_ISREG(sb.st_mode) && isw_reclib_is_library(lib))
            return items_push(it, IT_LIBREC, lib, isw_strdup(colon + 1), err);
        isw_free(lib);
    }
    return isw_err_set(err, ISW_ERR_IO, "%s: %s", spec, strerror(e));
}

static isw_status resolve(const char *spec, const isw_recsrc_opts *o, items *it, isw_err *err)
{
    memset(it, 0, sizeof *it);
    isw_status st = add_spec(it, spec, o, 1, err);
    if (st != ISW_OK) items_free(it);
    return st;
}

/* ---- synth: strings -------------------------------------------------------------------------- */

static const char *const site_names[] = {"I0", "I1", "II", "III", "IV", NULL};
/* indexed by isw_gb_tail; "extend" is the job files' word for linear */
static const char *const tail_names[] = {"extend", "clamp", "none", "constant_sd", NULL};

isw_recsrc_synth isw_recsrc_synth_default(void)
{
    isw_recsrc_synth s = {.model = ISW_SYNTH_MATCHED,
                          .seed = 1,
                          .count = 20,
                          .dt_s = 0.01,
                          .site = ISW_SITE_III,
                          .group = 1,
                          .damping = 0.05,
                          .beyond_6s = ISW_GB_TAIL_DEFAULT,
                          .target_file = NULL,
                          .peak = ISW_PEAK_SUBSTEPS,
                          .lowcut_hz = 0.05,
                          .check_periods = 391};
    return s;
}

/* The shortest %g text that reads back as v. */
static void exact(char *buf, size_t len, double v)
{
    for (int p = 1; p <= 17; p++) {
        snprintf(buf, len, "%.*g", p, v);
        if (strtod(buf, NULL) == v) return;
    }
}

int isw_recsrc_synth_source(const isw_recsrc_synth *sy, size_t i, char *buf, size_t len)
{
    isw_recsrc_synth d = isw_recsrc_synth_default();
    char extra[PATH_MAX + 128] = "", num[40];
    size_t x = 0;
    if (sy->model == ISW_SYNTH_BOORE03) {
        if (sy->dt_s != d.dt_s) {
            exact(num, sizeof num, sy->dt_s);
            snprintf(extra, sizeof extra, ",dt=%s", num);
        }
    } else { /* the matched suite: its generator's choices always, so a default may change */
        if (sy->target_file) {
            x += (size_t)snprintf(extra + x, sizeof extra - x, ",target=%s", sy->target_file);
        } else {
            if (sy->site != d.site && (unsigned)sy->site < 5)
                x +=
                    (size_t)snprintf(extra + x, sizeof extra - x, ",site=%s", site_names[sy->site]);
            if (sy->group != d.group && x < sizeof extra)
                x += (size_t)snprintf(extra + x, sizeof extra - x, ",group=%d", sy->group);
            if ((unsigned)sy->beyond_6s < 4 && x < sizeof extra)
                x += (size_t)snprintf(extra + x, sizeof extra - x, ",beyond_6s=%s",
                                      tail_names[sy->beyond_6s]);
        }
        if (sy->damping != d.damping && x < sizeof extra) {
            exact(num, sizeof num, sy->damping);
            x += (size_t)snprintf(extra + x, sizeof extra - x, ",damping=%s", num);
        }
        exact(num, sizeof num, sy->lowcut_hz);
        if (x < sizeof extra)
            snprintf(extra + x, sizeof extra - x, ",peak=%s,lowcut=%s,check_periods=%zu",
                     isw_peak_mode_name(sy->peak), num, sy->check_periods);
    }
    return snprintf(buf, len, "synth:model=%s,seed=%llu,count=%zu%s:%zu",
                    isw_job_synth_model_name(sy->model), (unsigned long long)sy->seed, sy->count,
                    extra, i);
}

static int word(const char *v, const char *const *names)
{
    for (int i = 0; names[i]; i++)
        if (strcasecmp(v, names[i]) == 0) return i;
    return -1;
}

static int whole(const char *v, unsigned long long lo, unsigned long long hi,
                 unsigned long long *out)
{
    if (!*v) return 0;
    for (const char *t = v; *t; t++)
        if (!isdigit((unsigned char)*t)) return 0;
    errno = 0;
    unsigned long long u = strtoull(v, NULL, 10);
    if (errno || u < lo || u > hi) return 0;
    *out = u;
    return 1;
}

/* Parse spec ("synth:KEYS[:I]") into *sy (target_file points into *buf, which the caller
 * frees) and *index (SIZE_MAX for the whole suite). */
static isw_status synth_parse(const char *spec, isw_recsrc_synth *sy, size_t *index, char **buf,
                              isw_err *err)
{
    *sy = isw_recsrc_synth_default();
    *index = SIZE_MAX;
    char *s = *buf = isw_strdup(spec + 6);
    if (!s) return isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
    char *colon = strrchr(s, ':');
    unsigned long long u = 0;
    if (colon) {
        if (!whole(colon + 1, 0, 100000, &u))
            return isw_err_set(err, ISW_ERR_PARSE,
                               "%s: '%s' is not a record position (0-based, after the last ':')",
                               spec, colon + 1);
        *index = (size_t)u;
        *colon = '\0';
    }
    for (char *kv = s; kv && *kv;) {
        char *next = strchr(kv, ',');
        if (next) *next++ = '\0';
        char *eq = strchr(kv, '=');
        if (!eq) return isw_err_set(err, ISW_ERR_PARSE, "%s: '%s' is not KEY=VALUE", spec, kv);
        *eq = '\0';
        const char *v = eq + 1;
        int ok = 1, w;
        if (strcmp(kv, "seed") == 0) {
            ok = whole(v, 0, UINT64_MAX - 10, &u);
            sy->seed = (uint64_t)u;
        } else if (strcmp(kv, "count") == 0) {
            ok = whole(v, 1, 100000, &u);
            sy->count = (size_t)u;
        } else if (strcmp(kv, "site") == 0) {
            ok = (w = word(v, site_names)) >= 0;
            sy->site = (isw_site_class)(ok ? w : 0);
        } else if (strcmp(kv, "group") == 0) {
            ok = whole(v, 1, 3, &u);
            sy->group = (int)u;
        } else if (strcmp(kv, "beyond_6s") == 0) {
            ok = (w = word(v, tail_names)) >= 0;
            sy->beyond_6s = (isw_gb_tail)(ok ? w : 0);
        } else if (strcmp(kv, "damping") == 0) {
            char *end;
            sy->damping = strtod(v, &end);
            ok = *v && !*end && sy->damping > 0 && sy->damping < 1;
        } else if (strcmp(kv, "target") == 0) {
            ok = *v != '\0';
            sy->target_file = v;
        } else if (strcmp(kv, "peak") == 0) {
            ok = (w = isw_peak_mode_parse(v)) >= 0;
            sy->peak = (isw_peak_mode)(ok ? w : 0);
        } else if (strcmp(kv, "model") == 0) {
            ok = strcmp(v, "boore03") == 0 || strcmp(v, "matched") == 0;
            sy->model = v[0] == 'b' ? ISW_SYNTH_BOORE03 : ISW_SYNTH_MATCHED;
        } else if (strcmp(kv, "dt") == 0) {
            char *end;
            sy->dt_s = strtod(v, &end);
            ok = *v && !*end && sy->dt_s > 0 && sy->dt_s <= 0.05;
        } else if (strcmp(kv, "lowcut") == 0) {
            char *end;
            sy->lowcut_hz = strtod(v, &end);
            ok = *v && !*end && sy->lowcut_hz >= 0 && sy->lowcut_hz <= 1.0 / 6.0;
        } else if (strcmp(kv, "check_periods") == 0) {
            ok = whole(v, 0, 100000, &u) && u != 1;
            sy->check_periods = (size_t)u;
        } else {
            return isw_err_set(err, ISW_ERR_PARSE,
                               "%s: unknown key '%s' (model, seed, count, dt, site, group, "
                               "damping, beyond_6s, target, peak, lowcut, check_periods)",
                               spec, kv);
        }
        if (!ok) return isw_err_set(err, ISW_ERR_PARSE, "%s: bad %s '%s'", spec, kv, v);
        kv = next;
    }
    if (*index != SIZE_MAX && *index >= sy->count)
        return isw_err_set(err, ISW_ERR_PARSE,
                           "%s: position %zu is outside the suite of %zu records (0-based)", spec,
                           *index, sy->count);
    return ISW_OK;
}

isw_status isw_recsrc_synth_suite(const isw_recsrc_synth *sy, const isw_target *tgt,
                                  isw_record ***out, isw_err *err)
{
    *out = NULL;
    isw_record **recs = NULL;
    isw_status st;
    if (sy->model == ISW_SYNTH_BOORE03) {
        isw_stoch_opts so = isw_stoch_opts_default();
        so.count = sy->count;
        so.seed = sy->seed;
        so.dt_s = sy->dt_s;
        st = isw_stoch_suite(&so, &recs, NULL, err);
    } else {
        isw_synth_opts so = isw_synth_opts_default();
        so.count = sy->count;
        so.seed = sy->seed;
        so.zeta = sy->damping;
        so.peak = sy->peak;
        so.lowcut_hz = sy->lowcut_hz;
        so.check_n = sy->check_periods;
        st = isw_synth_suite(tgt, &so, &recs, NULL, err);
    }
    for (size_t r = 0; st == ISW_OK && r < sy->count; r++) {
        int len = isw_recsrc_synth_source(sy, r, NULL, 0);
        char *s = len > 0 ? isw_alloc((size_t)len + 1) : NULL;
        if (!s) {
            st = isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
            break;
        }
        isw_recsrc_synth_source(sy, r, s, (size_t)len + 1);
        isw_free(recs[r]->source);
        recs[r]->source = s;
    }
    if (st != ISW_OK) {
        isw_records_free(recs, recs ? sy->count : 0);
        return st;
    }
    *out = recs;
    return ISW_OK;
}

/* ---- reading --------------------------------------------------------------------------------- */

typedef struct recvec {
    isw_record **v;
    size_t n, cap;
} recvec;

static isw_status push_rec(recvec *rv, isw_record *r, isw_err *err)
{
    if (rv->n == rv->cap) {
        size_t cap = rv->cap ? rv->cap * 2 : 16;
        isw_record **nv = isw_realloc(rv->v, cap * sizeof *nv);
        if (!nv) {
            isw_record_free(r);
            return isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
        }
        rv->v = nv;
        rv->cap = cap;
    }
    rv->v[rv->n++] = r;
    return ISW_OK;
}

static isw_status read_synth(recvec *rv, const char *spec, isw_err *err)
{
    isw_recsrc_synth sy;
    size_t index;
    char *buf = NULL;
    isw_status st = synth_parse(spec, &sy, &index, &buf, err);
    isw_target *tgt = NULL;
    if (st == ISW_OK)
        st = sy.target_file ? isw_target_load(sy.target_file, &tgt, err)
                            : isw_target_gb50011(site_names[sy.site], sy.group, sy.damping, 1.0,
                                                 sy.beyond_6s, &tgt, err);
    isw_record **recs = NULL;
    if (st == ISW_OK) st = isw_recsrc_synth_suite(&sy, tgt, &recs, err);
    for (size_t r = 0; recs && r < sy.count; r++) {
        if (st == ISW_OK && (index == SIZE_MAX || r == index))
            st = push_rec(rv, recs[r], err);
        else
            isw_record_free(recs[r]);
    }
    isw_free(recs);
    isw_target_free(tgt);
    isw_free(buf);
    return st;
}

static isw_status read_item(recvec *rv, const item *t, const isw_recsrc_opts *o, isw_err *err)
{
    isw_record *r = NULL;
    isw_status st;
    switch (t->kind) {
    case IT_TEXT:
        st = isw_record_load(t->path, &o->rec, &r, err);
        return st == ISW_OK ? push_rec(rv, r, err) : st;
    case IT_LIBREC:
        st = isw_reclib_read_one(t->path, t->name, &r, err);
        return st == ISW_OK ? push_rec(rv, r, err) : st;
    case IT_SYNTH:
        return read_synth(rv, t->path, err);
    case IT_LIB:
    default: {
        isw_record **recs = NULL;
        size_t n = 0;
        st = isw_reclib_read_all(t->path, &recs, &n, err);
        for (size_t i = 0; i < n; i++) {
            if (st == ISW_OK && selected(o, recs[i]->name))
                st = push_rec(rv, recs[i], err);
            else
                isw_record_free(recs[i]);
        }
        isw_free(recs);
        return st;
    }
    }
}

isw_status isw_recsrc_load(const char *spec, const isw_recsrc_opts *o, isw_record ***out, size_t *n,
                           isw_err *err)
{
    isw_recsrc_opts def = isw_recsrc_opts_default();
    if (!o) o = &def;
    *out = NULL;
    *n = 0;
    items it;
    isw_status st = resolve(spec, o, &it, err);
    if (st != ISW_OK) return st;
    recvec rv = {0};
    for (size_t i = 0; st == ISW_OK && i < it.n; i++)
        st = read_item(&rv, &it.v[i], o, err);
    if (st == ISW_OK && rv.n == 0)
        st = isw_err_set(err, ISW_ERR_PARSE, "%s: no records%s", spec,
                         o->ninclude || o->nexclude ? " match include/exclude" : "");
    items_free(&it);
    if (st != ISW_OK) {
        isw_records_free(rv.v, rv.n);
        return st;
    }
    *out = rv.v;
    *n = rv.n;
    return ISW_OK;
}

isw_status isw_recsrc_open(const char *spec, const isw_recsrc_opts *o, isw_record **out,
                           isw_err *err)
{
    *out = NULL;
    if (strncmp(spec, "synth:", 6) == 0) { /* refuse a whole suite before generating it */
        isw_recsrc_synth sy;
        size_t index;
        char *buf = NULL;
        isw_status st = synth_parse(spec, &sy, &index, &buf, err);
        isw_free(buf);
        if (st != ISW_OK) return st;
        if (index == SIZE_MAX)
            return isw_err_set(err, ISW_ERR_USAGE,
                               "%s: names the whole suite of %zu records where one is needed "
                               "(synth:...:I, I the 0-based position)",
                               spec, sy.count);
    }
    isw_record **recs = NULL;
    size_t n = 0;
    isw_status st = isw_recsrc_load(spec, o, &recs, &n, err);
    if (st != ISW_OK) return st;
    if (n != 1) {
        isw_records_free(recs, n);
        return isw_err_set(err, ISW_ERR_USAGE,
                           "%s: names %zu records where one is needed (use LIB.h5:NAME or "
                           "synth:...:I)",
                           spec, n);
    }
    *out = recs[0];
    isw_free(recs);
    return ISW_OK;
}

isw_status isw_recsrc_files(const char *spec, const isw_recsrc_opts *o, char ***paths, size_t *n,
                            isw_err *err)
{
    isw_recsrc_opts def = isw_recsrc_opts_default();
    if (!o) o = &def;
    *paths = NULL;
    *n = 0;
    items it;
    isw_status st = resolve(spec, o, &it, err);
    if (st != ISW_OK) return st;
    char **v = isw_calloc(it.n ? it.n : 1, sizeof *v);
    if (!v) st = isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
    for (size_t i = 0; st == ISW_OK && i < it.n; i++) {
        if (it.v[i].kind != IT_TEXT) {
            st = isw_err_set(err, ISW_ERR_USAGE, "%s: %s is not a record file (%s)", spec,
                             it.v[i].path,
                             it.v[i].kind == IT_SYNTH ? "a synth: source"
                                                      : "a record library: source = library");
            break;
        }
        v[i] = it.v[i].path;
        it.v[i].path = NULL;
    }
    size_t cnt = it.n;
    items_free(&it);
    if (st != ISW_OK) {
        isw_recsrc_paths_free(v, cnt);
        return st;
    }
    *paths = v;
    *n = cnt;
    return ISW_OK;
}

void isw_recsrc_paths_free(char **paths, size_t n)
{
    if (!paths) return;
    for (size_t i = 0; i < n; i++)
        isw_free(paths[i]);
    isw_free(paths);
}
