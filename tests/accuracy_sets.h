/* accuracy_sets.h - the record sets of the accuracy tests (convergence, reference_fema), and the
 * analyses and the count that check MODEL.md's initial state on them. Header-only (static
 * functions); include after check.h.
 *
 * A set is "builtin": the default built-in suite generated here (the boore03 stochastic records
 * of stochastic.h, seed 1, SETS_SYNTH_COUNT records; deterministic, so every clone runs the same
 * analyses, and physical, as the records users sweep without downloading any), each record
 * with its three start-large variants (recstart.h); or "fema": the FEMA P695 far-field records
 * of ISW_SHARED_DIR (the test skips when they are absent), with the variants of every
 * SETS_FEMA_EVERY-th record. */
#ifndef ISW_TEST_ACCURACY_SETS_H
#define ISW_TEST_ACCURACY_SETS_H

#include <sys/stat.h>

#include "isosweep/kernel.h"
#include "isosweep/model.h"
#include "isosweep/reclib.h"
#include "isosweep/recstart.h"
#include "isosweep/spectrum.h"
#include "isosweep/stochastic.h"

#define SETS_SYNTH_COUNT 6
#define SETS_FEMA_EVERY 4

typedef struct recset {
    isw_record **recs;
    size_t n;
    int *variant; /* [n] -1: a record as loaded or generated; else its isw_recstart_kind */
    int fema;
    char what[160];
} recset;

static void recset_free(recset *s)
{
    isw_records_free(s->recs, s->n);
    free(s->variant);
}

/* Fill *s with the set `which` ("builtin" or "fema"). Returns 0, CHECK_SKIP (the FEMA records
 * are absent: the reason is printed) or 1 (an error, printed). */
static int recset_load(const char *which, recset *s)
{
    memset(s, 0, sizeof *s);
    isw_err err = {0};
    isw_record **base = NULL;
    size_t nbase = 0, every = 1;
    if (strcmp(which, "fema") == 0) {
        const char *shared = getenv("ISW_SHARED_DIR");
        char dir[1024];
        struct stat sb;
        snprintf(dir, sizeof dir, "%s/ground-motions/fema-p695-far-field", shared ? shared : "");
        if (!shared || stat(dir, &sb) != 0) {
            printf("skipped: the FEMA records are not here (%s)\n", dir);
            return CHECK_SKIP;
        }
        isw_record_opts ro = isw_record_opts_default();
        if (isw_records_load(dir, &ro, &base, &nbase, &err) != ISW_OK) {
            fprintf(stderr, "%s\n", err.msg);
            return 1;
        }
        s->fema = 1;
        every = SETS_FEMA_EVERY;
    } else if (strcmp(which, "builtin") == 0) {
        isw_stoch_opts so = isw_stoch_opts_default();
        so.count = SETS_SYNTH_COUNT;
        so.seed = 1;
        if (isw_stoch_suite(&so, &base, NULL, &err) != ISW_OK) {
            fprintf(stderr, "%s\n", err.msg);
            return 1;
        }
        nbase = so.count;
    } else {
        fprintf(stderr, "usage: test [builtin|fema]\n");
        return 1;
    }
    size_t nvar = (nbase + every - 1) / every * ISW_RECSTART_NKINDS;
    s->recs = calloc(nbase + nvar, sizeof *s->recs);
    s->variant = calloc(nbase + nvar, sizeof *s->variant);
    if (!s->recs || !s->variant) {
        fprintf(stderr, "out of memory\n");
        isw_records_free(base, nbase);
        return 1;
    }
    for (size_t i = 0; i < nbase; i++) {
        s->recs[s->n] = base[i];
        s->variant[s->n++] = -1;
    }
    int bad = 0;
    for (size_t i = 0; i < nbase && !bad; i += every)
        for (int k = 0; k < ISW_RECSTART_NKINDS && !bad; k++) {
            bad = isw_recstart_make(base[i], (isw_recstart_kind)k, &s->recs[s->n], &err) != ISW_OK;
            if (!bad) s->variant[s->n++] = k;
        }
    isw_free(base); /* the records now belong to s */
    if (bad) {
        fprintf(stderr, "%s\n", err.msg);
        return 1;
    }
    snprintf(s->what, sizeof s->what, "%zu %s records and %zu start-large variants (of every %s)",
             nbase, s->fema ? "FEMA" : "built-in (boore03, seed 1)", s->n - nbase,
             every == 1 ? "record" : "4th record");
    return 0;
}

/* The analyses that exercise the initial state (MODEL.md), run on every record of a set
 * besides the Table 3 sample: friction cannot hold a large first sample with the variable law
 * of the paper's Section 7 (mu(0) = 0: any non-zero first sample breaks away) nor with
 * mu0 = 0.005 at high levels; mu0 = 0.1 at low levels holds it (on the variants that start at
 * their PGA at 0.05 g, on the +step variants also at 0.2 g). */
typedef struct start_case {
    isw_law law;
    double k, c, h1, h0, mu0, r, vd, level_g;
} start_case;
static const start_case start_cases[] = {
    {ISW_LAW_VAR, 100, 0, 1.0, 0.8, 0.001, 0, 0.001, 0.8},
    {ISW_LAW_VAR, 100, 0, 1.0, 0.8, 0.001, 0, 0.002, 0.8},
    {ISW_LAW_VAR, 100, 0, 1.0, 0.8, 0.001, 0, 0.003, 0.8},
    {ISW_LAW_VAR, 100, 10, 1.0, 0.8, 0.001, 0, 0.003, 0.8},
    {ISW_LAW_CONST, 100, 0, 1.0, 0.8, 0.005, 0.01, 0, 0.8},
    {ISW_LAW_CONST, 300, 0, 1.0, 0.8, 0.005, 0.01, 0, 1.0},
    {ISW_LAW_CONST, 300, 0, 1.0, 0.8, 0.1, 0.02, 0, 0.05},
    {ISW_LAW_CONST, 300, 0, 1.0, 0.8, 0.1, 0.02, 0, 0.2},
};
#define NSTART (sizeof start_cases / sizeof start_cases[0])

static isw_iso start_iso(const start_case *c)
{
    isw_iso p = isw_iso_default();
    p.law = c->law;
    p.k_kn_m = c->k;
    p.c_kns_m = c->c;
    p.h1_m = c->h1;
    p.h0_m = c->h0;
    p.mu0 = c->mu0;
    p.r_per_m = c->r;
    p.vd_per_m = c->vd;
    return p;
}

/* MODEL.md's initial state, counted over runs: an analysis whose first sample friction cannot
 * hold (m |a_g(0)| > F_f(0)) breaks away at t = 0, so the stuck-side |a_g(0)| is not a peak.
 * When no other sample of the record has the same |value|, a peak |a_s| equal to it to the
 * bit can only be that value counted anyway (a stuck a_s is a_g at a sample, or at an interior
 * event instant; a slipping a_s is a force balance). */
typedef struct start_count {
    long breaks, held;   /* analyses with a_g(0) != 0 */
    long counted;        /* breaks whose peak is the stuck-side |a_g(0)| */
    long counted_loaded; /* of those, on records as loaded (not variants) */
    char example[256];
} start_count;

static int first_unique(const isw_record *rec)
{
    double a0 = fabs(rec->acc_g[0]);
    for (size_t i = 1; i < rec->npts; i++)
        if (fabs(rec->acc_g[i]) == a0) return 0;
    return a0 > 0.0;
}

static void start_note(start_count *c, const isw_record *rec, int variant, const isw_iso *p,
                       double scale, double level_g, const isw_result *r)
{
    double ag0 = scale * rec->acc_g[0];
    if (ag0 == 0.0) return; /* no jump at t = 0 */
    if (!(p->mass_t * fabs(ag0) > isw_friction_ffh_kn(p, 0.0))) {
        c->held++;
        return;
    }
    c->breaks++;
    if (first_unique(rec) && r->peak_acc_mps2 == fabs(ag0)) {
        c->counted_loaded += variant < 0;
        if (!c->counted++)
            snprintf(c->example, sizeof c->example,
                     "%s law=%s K=%g C=%g h0=%g mu0=%g vd=%g at %.2f g: |a_g(0)| %.4g m/s^2 > "
                     "F_f(0)/m %.4g, peak |a_s| %.4g, peak |x| %.4g m",
                     rec->name, p->law == ISW_LAW_VAR ? "var" : "const", p->k_kn_m, p->c_kns_m,
                     p->h0_m, p->mu0, p->vd_per_m, level_g, fabs(ag0),
                     isw_friction_ffh_kn(p, 0.0) / p->mass_t, r->peak_acc_mps2, r->peak_disp_m);
    }
}

static void start_print(const char *what, const start_count *c)
{
    printf("  %s: %ld analyses break away at t = 0, %ld held; peak |a_s| = the stuck-side "
           "|a_g(0)| in %ld (must be 0; %ld on records as loaded)%s%s\n",
           what, c->breaks, c->held, c->counted, c->counted_loaded, c->counted ? ", e.g. " : "",
           c->example);
}

#endif
