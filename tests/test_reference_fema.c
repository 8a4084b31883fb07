/* test_reference_fema.c (slow) - MODEL.md's second accuracy criterion: the default method
 * (event, 1 sub-step) and the paper's scheme against the independent reference (reference.h),
 * over a stratified sample of Table 3 cases at two levels per case plus the initial-state cases
 * of accuracy_sets.h (the variable law of the paper's Section 7 at 0.8 g, mu0 = 0.005 at high
 * levels, mu0 = 0.1 at low ones); and the reference against itself at ten times tighter
 * settings (is it converged?). The record set is the argument (accuracy_sets.h): "builtin",
 * the default built-in suite (boore03) generated in the test, or "fema", the real FEMA P695
 * far-field records (skipped when they are absent); both with start-large variants (recstart.h).
 * Neither integrator may count the stuck-side |a_g(0)| of an analysis that breaks away at t = 0 as
 * a peak (MODEL.md "Initial state"). Prints the statistics (accuracy.h's). */
#include "check.h"
#include "isosweep/accuracy.h"
#include "isosweep/kernel.h"
#include "isosweep/reference.h"

#include "accuracy_sets.h"

typedef struct an {
    size_t rec;
    isw_iso p;
    double level_g, scale;
} an;

static void print_sum(const char *what, const isw_acc_summary *s, const an *a, isw_record **recs)
{
    printf("%s: %zu compared (%zu failed in the reference, %zu only in the candidate, %zu "
           "unsettled)\n",
           what, s->compared, s->failed_ref, s->failed_new, s->unsettled);
    for (int m = 0; m < ISW_NMEASURES; m++)
        printf("%s %s %s max %.3e p99 %.3e%s", m ? " |" : " ", isw_measure_key(m),
               isw_acc_relative(m) ? "rel" : "abs", s->err[m].max, s->err[m].q,
               m == ISW_NMEASURES - 1 ? "\n" : "");
    printf("  damage state differs:");
    for (int m = 0; m < ISW_NMEASURES; m++)
        printf(" %s %zu,", isw_measure_key(m), s->ds_diff[m]);
    printf(" any %zu; within 0.5 %% / 2 mm: %s\n", s->ds_diff_any, s->meets ? "yes" : "no");
    for (int m = 0; m < ISW_NMEASURES && s->compared; m++) {
        const an *w = &a[s->err[m].worst];
        printf("  worst %-5s %s K=%g C=%g h1=%g h0=%g mu0=%g r=%g vd=%g law=%d at %.2f g\n",
               isw_measure_key(m), recs[w->rec]->name, w->p.k_kn_m, w->p.c_kns_m, w->p.h1_m,
               w->p.h0_m, w->p.mu0, w->p.r_per_m, w->p.vd_per_m, (int)w->p.law, w->level_g);
    }
}

int main(int argc, char **argv)
{
    recset set;
    int rc = recset_load(argc > 1 ? argv[1] : "builtin", &set);
    if (rc != 0) return rc;
    isw_record **recs = set.recs;
    size_t nrec = set.n;
    isw_err err = {0};
    enum { CPR = 4, LPC = 2, D = 6 };
    size_t nc = nrec * CPR, n3 = nc * LPC, nall = n3 + nrec * NSTART;
    size_t nv[D] = {isw_acc_t3_nvalues[0], isw_acc_t3_nvalues[1], isw_acc_t3_nvalues[2],
                    isw_acc_t3_nvalues[3], isw_acc_t3_nvalues[4], 100};
    size_t *idx = malloc(nc * D * sizeof *idx);
    an *a = malloc(nall * sizeof *a);
    isw_result *ref = malloc(nall * sizeof *ref), *ev = malloc(nall * sizeof *ev),
               *pp = malloc(nall * sizeof *pp);
    CHECK(isw_acc_stratified(nc, nv, D, 7, idx, &err) == ISW_OK);
    for (size_t j = 0; j < nc; j++) {
        const size_t *x = &idx[j * D];
        isw_iso p = isw_iso_default();
        isw_acc_t3_case(x, &p);
        for (size_t l = 0; l < LPC; l++) { /* one level in 0.05-0.5 g, one in 0.5-1.0 g */
            an *q = &a[j * LPC + l];
            q->rec = j / CPR;
            q->p = p;
            q->level_g = round(100 * (0.05 + 0.5 * (double)l + 0.45 * (double)x[5] / 100)) / 100;
        }
    }
    /* the initial-state cases, among them the paper's Section 7 (variable law, mu0 0.001,
     * K 100, h1 1.0, h0 0.8, 0.8 g) */
    for (size_t r = 0; r < nrec; r++)
        for (size_t i = 0; i < NSTART; i++) {
            an *q = &a[n3 + r * NSTART + i];
            q->rec = r;
            q->p = start_iso(&start_cases[i]);
            q->level_g = start_cases[i].level_g;
        }
    isw_ref_opts o = isw_ref_opts_default(), tight = o;
    tight.abs_tol = 1e-13;
    tight.rel_tol = 1e-12;
    tight.hmax_s = 0.001;
    tight.event_tol_s = 1e-13;
    tight.peak_tol_s = 1e-11;
    double worst_self = 0, worst_self_res = 0;
    size_t nself = 0;
    for (size_t i = 0; i < nall; i++) {
        const isw_record *rec = recs[a[i].rec];
        /* log-grid spectrum matching gives scaled PGAs about 1.2 x the target (MODEL.md) */
        a[i].scale = a[i].level_g * 1.2 * a[i].p.g_mps2 / isw_record_pga_g(rec);
        CHECK(isw_reference_run(&o, &a[i].p, a[i].scale, rec->acc_g, rec->npts, rec->dt_s, &ref[i],
                                &err) == ISW_OK);
        isw_kopts ko = isw_kopts_default();
        CHECK(isw_kernel_run(&ko, &a[i].p, &a[i].scale, 1, rec->acc_g, rec->npts, rec->dt_s, &ev[i],
                             &err) == ISW_OK);
        ko.method = ISW_METHOD_PAPER;
        CHECK(isw_kernel_run(&ko, &a[i].p, &a[i].scale, 1, rec->acc_g, rec->npts, rec->dt_s, &pp[i],
                             &err) == ISW_OK);
        CHECK(!(ref[i].flags & (ISW_FLAG_FAILED | ISW_FLAG_EVENTCAP)));
        if (i % 8 == 0) { /* the reference against itself, tighter everywhere */
            isw_result t;
            CHECK(isw_reference_run(&tight, &a[i].p, a[i].scale, rec->acc_g, rec->npts, rec->dt_s,
                                    &t, &err) == ISW_OK);
            double e1 = isw_acc_rel_err(ref[i].peak_acc_mps2, t.peak_acc_mps2, 0.01);
            double e2 = isw_acc_rel_err(ref[i].peak_disp_m, t.peak_disp_m, 0.001);
            double e3 = fabs(ref[i].residual_m - t.residual_m);
            worst_self = fmax(worst_self, fmax(e1, e2));
            worst_self_res = fmax(worst_self_res, e3);
            nself++;
        }
    }
    isw_acc_opts ao = isw_acc_opts_independent(); /* MODEL.md: 0.5 % and 2 mm */
    isw_acc_summary s3, sv, p3;
    CHECK(isw_acc_compare(&ao, ref, ev, n3, &s3, &err) == ISW_OK);
    CHECK(isw_acc_compare(&ao, ref + n3, ev + n3, nall - n3, &sv, &err) == ISW_OK);
    CHECK(isw_acc_compare(&ao, ref, pp, n3, &p3, &err) == ISW_OK);
    start_count ce = {0}, cr = {0}, cp = {0};
    for (size_t i = n3; i < nall; i++) {
        const isw_record *rec = recs[a[i].rec];
        start_note(&ce, rec, set.variant[a[i].rec], &a[i].p, a[i].scale, a[i].level_g, &ev[i]);
        start_note(&cr, rec, set.variant[a[i].rec], &a[i].p, a[i].scale, a[i].level_g, &ref[i]);
        start_note(&cp, rec, set.variant[a[i].rec], &a[i].p, a[i].scale, a[i].level_g, &pp[i]);
    }
    printf("%s: %s; %zu Table 3 analyses (%d cases per record, %d levels each), %zu "
           "initial-state analyses (variable law of Section 7 at 0.8 g, mu0 0.005 at 0.8-1.0 g, "
           "mu0 0.1 at 0.05-0.2 g)\n",
           argc > 1 ? argv[1] : "builtin", set.what, n3, CPR, LPC, nall - n3);
    print_sum("event:1 vs reference, Table 3", &s3, a, recs);
    print_sum("event:1 vs reference, initial-state cases", &sv, a + n3, recs);
    print_sum("paper:1 vs reference, Table 3", &p3, a, recs);
    printf("reference vs itself at 10x tighter tolerances (%zu analyses): peaks %.3e, residual "
           "%.3e m\n",
           nself, worst_self, worst_self_res);
    printf("the initial state (initial-state cases):\n");
    start_print("event:1", &ce);
    start_print("reference", &cr);
    start_print("paper:1", &cp);
    CHECK(cr.breaks > 0 && cr.held > 0); /* both sides of the rule are exercised */
    CHECK(ce.counted == 0);
    CHECK(cr.counted == 0);
    CHECK(s3.compared == n3 && s3.meets);
    CHECK(sv.compared == nall - n3 && sv.meets);
    CHECK(!p3.meets); /* the paper's scheme is measurably off (MODEL.md: up to 5 % / 30 %) */
    CHECK(worst_self < 1e-6 && worst_self_res < 1e-6);
    free(idx);
    free(a);
    free(ref);
    free(ev);
    free(pp);
    recset_free(&set);
    return check_report(set.fema ? "reference_fema" : "reference_builtin");
}
