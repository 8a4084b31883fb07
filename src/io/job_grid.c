/* job_grid.c - a job's case list (job.h): every [grid NAME] section expanded into the Cartesian
 * product of its value lists, the grids' union without duplicates, then [job] case_stride. */
#include <stdio.h>
#include <string.h>

#include "ini_impl.h"
#include "job_impl.h"

/* The cases so far, with the grid of each (grown as needed). */
typedef struct cases_buf {
    isw_iso *v;
    size_t *grid;
    size_t n, cap;
} cases_buf;

/* [job] case_stride: keep the cases at case_offset + i * case_stride of the union, in order. */
static int sample_cases(isw_ini *p, isw_job *job, cases_buf *cb)
{
    job->ncases_full = cb->n;
    if (job->case_stride == 1) return 1;
    size_t n = 0;
    for (size_t i = job->case_offset; i < cb->n; i += job->case_stride, n++) {
        cb->v[n] = cb->v[i];
        cb->grid[n] = cb->grid[i];
    }
    if (n == 0) {
        isw_ini_sec *s = isw_ini_find(p, ISW_JOB_SEC_JOB);
        const isw_ini_kv *k = isw_ini_get(s, "case_offset");
        return isw_ini_fail_kv(p, ISW_ERR_RANGE, s, k ? k : isw_ini_get(s, "case_stride"),
                               "case_offset %zu: the job has only %zu cases", job->case_offset,
                               cb->n);
    }
    cb->n = n;
    return 1;
}

/* One grid's value lists; pair1[i], pair0[i] are the (h1, h0) pairs. */
typedef struct grid_lists {
    int law;
    isw_ini_list c, k, h1, h0, mu, fr;
    double *pair1, *pair0;
    size_t npair;
    const isw_ini_kv *kh; /* the key the pairs came from, for messages about a case */
} grid_lists;

static void grid_lists_free(grid_lists *g)
{
    isw_free(g->c.v);
    isw_free(g->k.v);
    isw_free(g->h1.v);
    isw_free(g->h0.v);
    isw_free(g->mu.v);
    isw_free(g->fr.v);
    isw_free(g->pair1);
    isw_free(g->pair0);
}

/* One item b[0, len) of h1h0 = H1/H0, ...: checked and appended to the pairs. */
static int pair_item(isw_ini *p, const isw_ini_sec *s, const char *b, size_t len, grid_lists *g)
{
    const isw_ini_kv *kh = g->kh;
    const char *sl = len ? memchr(b, '/', len) : NULL;
    isw_ini_decimal d1, d0;
    if (len == 0)
        return isw_ini_fail_kv(p, ISW_ERR_PARSE, s, kh, "empty item in the list '%s'", kh->val);
    if (!sl)
        return isw_ini_fail_kv(p, ISW_ERR_PARSE, s, kh, "'%.*s' is not a pair H1/H0", (int)len, b);
    const char *b1 = b, *b0 = sl + 1;
    size_t n1 = isw_ini_trim(&b1, (size_t)(sl - b));
    size_t n0 = isw_ini_trim(&b0, (size_t)(b + len - sl - 1));
    if (!isw_ini_decimal_parse(b1, n1, &d1) || !isw_ini_decimal_parse(b0, n0, &d0))
        return isw_ini_fail_kv(p, ISW_ERR_PARSE, s, kh, "pair '%.*s': H1/H0 must be two numbers",
                               (int)len, b);
    if (!(d1.v > 0) || !(d0.v >= 0))
        return isw_ini_fail_kv(p, ISW_ERR_RANGE, s, kh, "pair '%.*s': h1 must be > 0 and h0 >= 0",
                               (int)len, b);
    for (size_t j = 0; j < g->npair; j++)
        if (g->pair1[j] == d1.v && g->pair0[j] == d0.v)
            return isw_ini_fail_kv(p, ISW_ERR_PARSE, s, kh, "pair '%.*s' appears twice", (int)len,
                                   b);
    g->pair1[g->npair] = d1.v;
    g->pair0[g->npair] = d0.v;
    g->npair++;
    return 1;
}

/* (h1, h0) as explicit pairs, h1h0 = H1/H0, ... as in Table 3. */
static int pairs_explicit(isw_ini *p, const isw_ini_sec *s, grid_lists *g)
{
    const isw_ini_kv *k, *kh = g->kh;
    if ((k = isw_ini_get(s, "h1")) || (k = isw_ini_get(s, "h0")))
        return isw_ini_fail_kv(p, ISW_ERR_PARSE, s, k, "give either h1h0 or h1 and h0, not both");
    size_t cap = 1;
    for (const char *t = kh->val; *t; t++)
        cap += *t == ',';
    g->pair1 = isw_alloc(cap * sizeof *g->pair1);
    g->pair0 = isw_alloc(cap * sizeof *g->pair0);
    if (!g->pair1 || !g->pair0) return isw_ini_fail_kv(p, ISW_ERR_NOMEM, s, kh, "out of memory");
    const char *t = kh->val;
    if (!*t) return isw_ini_fail_kv(p, ISW_ERR_PARSE, s, kh, "empty list");
    for (size_t i = 0; i < cap; i++) {
        const char *cm = strchr(t, ',');
        size_t len = cm ? (size_t)(cm - t) : strlen(t);
        const char *b = t;
        len = isw_ini_trim(&b, len);
        if (!pair_item(p, s, b, len, g)) return 0;
        t = cm ? cm + 1 : t + len;
    }
    return 1;
}

/* (h1, h0) as the full product of h1 = LIST and h0 = LIST, h1 outer. */
static int pairs_product(isw_ini *p, const isw_ini_sec *s, grid_lists *g)
{
    const isw_ini_kv *k1, *k0;
    if (!isw_ini_require(p, s, "h1", &k1, "(or h1h0 = H1/H0, ... pairs)") ||
        !isw_ini_require(p, s, "h0", &k0, "(or h1h0 = H1/H0, ... pairs)"))
        return 0;
    if (!isw_ini_list_parse(p, s, k1, ISW_JOB_MAX_LIST, &g->h1) ||
        !isw_ini_list_min(p, s, k1, &g->h1, 1, "h1") ||
        !isw_ini_list_parse(p, s, k0, ISW_JOB_MAX_LIST, &g->h0) ||
        !isw_ini_list_min(p, s, k0, &g->h0, 0, "h0"))
        return 0;
    g->kh = k0;
    g->npair = g->h1.n * g->h0.n;
    g->pair1 = isw_alloc(g->npair * sizeof *g->pair1);
    g->pair0 = isw_alloc(g->npair * sizeof *g->pair0);
    if (!g->pair1 || !g->pair0) return isw_ini_fail_kv(p, ISW_ERR_NOMEM, s, k0, "out of memory");
    for (size_t i = 0; i < g->h1.n; i++)
        for (size_t j = 0; j < g->h0.n; j++) {
            g->pair1[i * g->h0.n + j] = g->h1.v[i];
            g->pair0[i * g->h0.n + j] = g->h0.v[j];
        }
    return 1;
}

/* A required non-negative list key. */
static int nonneg_list(isw_ini *p, const isw_ini_sec *s, const char *key, isw_ini_list *l)
{
    const isw_ini_kv *k;
    return isw_ini_require(p, s, key, &k, NULL) &&
           isw_ini_list_parse(p, s, k, ISW_JOB_MAX_LIST, l) && isw_ini_list_min(p, s, k, l, 0, key);
}

/* The friction law's lists, from its row of schema.h: mu0 when the law uses it and the law's
 * own parameter are required; another law's own parameter is refused (a parameter two laws
 * share is the chosen law's). */
static int grid_friction(isw_ini *p, const isw_ini_sec *s, grid_lists *g)
{
    int law = g->law;
    for (int i = 0; i < ISW_NISO_PARAMS; i++) {
        if (!isw_law_owns(i) || isw_law_uses(law, i)) continue;
        int owner = 0; /* the first law whose own parameter i is */
        while (isw_law_param_index(owner) != i)
            owner++;
        char why[96];
        snprintf(why, sizeof why, "with law = %s (law %s takes %s)", isw_law_key(owner),
                 isw_law_key(law), isw_law_param(law));
        if (!isw_ini_forbid(p, s, isw_iso_param_key(i), why)) return 0;
    }
    if (isw_law_uses_mu0(law)) {
        if (!nonneg_list(p, s, "mu0", &g->mu)) return 0;
    } else if (isw_ini_get(s, "mu0")) {
        /* mu0 cancels out of this law; it is accepted, and kept in the case table, because
         * the paper quotes it (mu0 = 0.001 in Section 7). */
        if (!nonneg_list(p, s, "mu0", &g->mu)) return 0;
    } else {
        g->mu.v = isw_calloc(1, sizeof *g->mu.v);
        if (!g->mu.v) return isw_ini_fail(p, ISW_ERR_NOMEM, s->line, "out of memory");
        g->mu.n = 1;
    }
    return nonneg_list(p, s, isw_law_param(law), &g->fr);
}

/* Room for add more cases. */
static int cases_grow(isw_ini *p, const isw_ini_sec *s, cases_buf *cb, size_t add)
{
    if (cb->n + add <= cb->cap) return 1;
    size_t cap = cb->cap ? cb->cap : 64;
    while (cap < cb->n + add)
        cap *= 2;
    isw_iso *nv = isw_realloc(cb->v, cap * sizeof *nv);
    if (nv) cb->v = nv;
    size_t *ng = nv ? isw_realloc(cb->grid, cap * sizeof *ng) : NULL;
    if (ng) cb->grid = ng;
    if (!nv || !ng) return isw_ini_fail(p, ISW_ERR_NOMEM, s->line, "out of memory");
    cb->cap = cap;
    return 1;
}

/* One case of the product (indices a..f into mu0, C, K, pairs, the law's parameter), checked. */
static int grid_case(isw_ini *p, const isw_ini_sec *s, const isw_job *job, const grid_lists *g,
                     const size_t ix[5], isw_iso *q)
{
    memset(q, 0, sizeof *q); /* padding too: cases are compared bytewise */
    q->mass_t = job->mass_t;
    q->g_mps2 = job->g_mps2;
    q->law = (isw_law)g->law;
    q->mu0 = g->mu.v[ix[0]];
    q->c_kns_m = g->c.v[ix[1]];
    q->k_kn_m = g->k.v[ix[2]];
    q->h1_m = g->pair1[ix[3]];
    q->h0_m = g->pair0[ix[3]];
    double fr = g->fr.v[ix[4]];
#define ISW_X_(id, key, alias, name, field, ...)                                                   \
    if (g->law == ISW_LAW_##id) q->field = fr;
    ISW_LAW_LIST(ISW_X_)
#undef ISW_X_
    isw_err ce;
    if (isw_iso_check(q, &ce) == ISW_OK) return 1;
    return isw_ini_fail_kv(p, ISW_ERR_RANGE, s, g->kh,
                           "case C=%g K=%g h1=%g h0=%g mu0=%g %s=%g: %s", q->c_kns_m, q->k_kn_m,
                           q->h1_m, q->h0_m, q->mu0, isw_law_param(g->law), fr, ce.msg);
}

/* The grid's Cartesian product appended to the cases. Case order: mu0, C, K, (h1, h0), the
 * law's parameter, the last fastest (see job.h). */
static int grid_expand(isw_ini *p, const isw_ini_sec *s, size_t gi, const isw_job *job,
                       const grid_lists *g, cases_buf *cb)
{
    /* Size check before the product: the lists are bounded, their product may not be. */
    double total =
        (double)g->mu.n * (double)g->c.n * (double)g->k.n * (double)g->npair * (double)g->fr.n;
    if (total + (double)cb->n > (double)ISW_JOB_MAX_CASES)
        return isw_ini_fail(p, ISW_ERR_RANGE, s->line, "[%s]: %.0f cases: more than %zu in the job",
                            s->label, total, ISW_JOB_MAX_CASES);
    if (!cases_grow(p, s, cb, (size_t)total)) return 0;
    size_t ix[5];
    for (ix[0] = 0; ix[0] < g->mu.n; ix[0]++)
        for (ix[1] = 0; ix[1] < g->c.n; ix[1]++)
            for (ix[2] = 0; ix[2] < g->k.n; ix[2]++)
                for (ix[3] = 0; ix[3] < g->npair; ix[3]++)
                    for (ix[4] = 0; ix[4] < g->fr.n; ix[4]++) {
                        if (!grid_case(p, s, job, g, ix, &cb->v[cb->n])) return 0;
                        cb->grid[cb->n] = gi;
                        cb->n++;
                    }
    return 1;
}

/* One grid: value lists, then the Cartesian product appended to cases. */
static int do_grid(isw_ini *p, const isw_ini_sec *s, size_t gi, isw_job *job, cases_buf *cb)
{
#define ISW_X_(id, key, ...) key,
    static const char *const laws[] = {ISW_LAW_LIST(ISW_X_) NULL}; /* the word's index is the law */
#undef ISW_X_
    const isw_ini_kv *k;
    grid_lists g;
    memset(&g, 0, sizeof g);
    g.law = isw_iso_default().law; /* a grid without 'law' is of the default case's */
    int ok = 0;
    if ((k = isw_ini_get(s, "law")) && (g.law = isw_ini_word(p, s, k, laws)) < 0) goto out;
    if (!nonneg_list(p, s, "C", &g.c) || !nonneg_list(p, s, "K", &g.k)) goto out;
    /* (h1, h0): explicit pairs as in Table 3, or the full product of two lists. */
    g.kh = isw_ini_get(s, "h1h0");
    if (!(g.kh ? pairs_explicit(p, s, &g) : pairs_product(p, s, &g))) goto out;
    if (!grid_friction(p, s, &g)) goto out;
    ok = grid_expand(p, s, gi, job, &g, cb);
out:
    grid_lists_free(&g);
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

/* Stable merge sort of the case indices idx[0, n) by case_cmp (tmp: scratch of n). */
static void sort_cases(const cases_buf *cb, size_t *idx, size_t *tmp)
{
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
}

/* Drop cases equal to an earlier one, keeping first positions. */
static isw_status dedupe(cases_buf *cb, size_t *ndup)
{
    *ndup = 0;
    if (cb->n < 2) return ISW_OK;
    size_t *idx = isw_alloc(cb->n * sizeof *idx);
    unsigned char *drop = isw_calloc(cb->n, 1);
    /* qsort has no context pointer and is not stable: a merge sort of indices */
    size_t *tmp = isw_alloc(cb->n * sizeof *tmp);
    if (!idx || !drop || !tmp) {
        isw_free(idx);
        isw_free(drop);
        isw_free(tmp);
        return ISW_ERR_NOMEM;
    }
    for (size_t i = 0; i < cb->n; i++)
        idx[i] = i;
    sort_cases(cb, idx, tmp);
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

/* Every grid in file order, its name kept, into cb. */
static int read_grids(isw_ini *p, isw_job *job, cases_buf *cb)
{
    size_t ngrid = 0;
    for (size_t i = 0; i < p->nsecs; i++)
        ngrid += p->secs[i].kind == ISW_JOB_SEC_GRID;
    if (ngrid == 0)
        return isw_ini_fail(p, ISW_ERR_PARSE, 1, "no [grid NAME] section: the job has no cases");
    job->grids = isw_calloc(ngrid, sizeof *job->grids);
    if (!job->grids) return isw_ini_fail(p, ISW_ERR_NOMEM, 0, "out of memory");
    for (size_t i = 0; i < p->nsecs; i++) {
        isw_ini_sec *s = &p->secs[i];
        if (s->kind != ISW_JOB_SEC_GRID) continue;
        job->grids[job->ngrids] = isw_strdup(s->name);
        if (!job->grids[job->ngrids])
            return isw_ini_fail(p, ISW_ERR_NOMEM, s->line, "out of memory");
        job->ngrids++;
        if (s->nkv == 0)
            return isw_ini_fail(p, ISW_ERR_PARSE, s->line, "[%s]: empty grid", s->label);
        if (!do_grid(p, s, job->ngrids - 1, job, cb)) return 0;
    }
    return 1;
}

int isw_job_read_cases(isw_ini *p, isw_job *job)
{
    cases_buf cb = {0};
    int ok = read_grids(p, job, &cb);
    if (ok && dedupe(&cb, &job->nduplicates) != ISW_OK)
        ok = isw_ini_fail(p, ISW_ERR_NOMEM, 0, "out of memory");
    if (ok) ok = sample_cases(p, job, &cb);
    if (ok) {
        job->cases = cb.v;
        job->case_grid = cb.grid;
        job->ncases = cb.n;
    } else {
        isw_free(cb.v);
        isw_free(cb.grid);
    }
    return ok;
}
