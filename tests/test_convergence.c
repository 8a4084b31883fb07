/* test_convergence.c - MODEL.md's accuracy on real-like records: the default method against a
 * run at a 16x finer step, over a spread of the paper's Table 3 cases and intensities, and the
 * paper's explicit scheme on the same runs, which must be clearly worse. The record set is the
 * argument (accuracy_sets.h): "builtin", the default built-in suite (boore03) generated in the test
 * (runs everywhere), or "fema", the FEMA P695 far-field records (skipped when ../shared is
 * absent); each with start-large variants (recstart.h) that also run the initial-state cases of
 * accuracy_sets.h, where friction cannot hold a large first sample and where it can; the stuck-
 * side |a_g(0)| of an analysis that breaks away at t = 0 must never be its peak (MODEL.md
 * "Initial state"). Prints the worst cases. */
#include "check.h"
#include "isosweep/kernel.h"

#include "accuracy_sets.h"

typedef struct worst {
    double err;
    char where[256];
} worst;

static void note(worst *w, double err, const isw_record *rec, const isw_iso *p, double level)
{
    if (!(err > w->err) && w->where[0]) return;
    w->err = err;
    snprintf(w->where, sizeof w->where, "%s K=%g C=%g h1=%g h0=%g mu0=%g r=%g%s at %.2f g",
             rec->name, p->k_kn_m, p->c_kns_m, p->h1_m, p->h0_m, p->mu0,
             p->law == ISW_LAW_VAR ? p->vd_per_m : p->r_per_m,
             p->law == ISW_LAW_VAR ? " (Vd, variable law)" : "", level);
}

/* The worst errors of a group of analyses: the default method and the paper's scheme against
 * the 16x refined run. */
typedef struct acc_run {
    worst wa, wd, wr, pa, pd, pr;
    worst xa[3], xd[3], xr[3]; /* abs2, abs3, abs4 */
    long n, mis;
} acc_run;

static const double ds_resid[4] = {0.02, 0.04, 0.08, 0.16};

/* One analysis at level_g (log-grid spectrum matching gives scaled PGAs about 1.2 x the
 * target): its errors into *g and, when given, its initial state into the counts. */
static void one(acc_run *g, const isw_record *rec, int variant, const isw_iso *p, double pga,
                double level_g, start_count *c1, start_count *cf, start_count *cp)
{
    double sc = level_g * 1.2 * p->g_mps2 / pga;
    isw_kopts o = isw_kopts_default();
    isw_result r1, rf, rp;
    CHECK(isw_kernel_run(&o, p, &sc, 1, rec->acc_g, rec->npts, rec->dt_s, &r1, NULL) == ISW_OK);
    o.substeps = 16;
    CHECK(isw_kernel_run(&o, p, &sc, 1, rec->acc_g, rec->npts, rec->dt_s, &rf, NULL) == ISW_OK);
    o.substeps = 1;
    o.method = ISW_METHOD_PAPER;
    CHECK(isw_kernel_run(&o, p, &sc, 1, rec->acc_g, rec->npts, rec->dt_s, &rp, NULL) == ISW_OK);
    CHECK(!(r1.flags & ISW_FLAG_FAILED) && !(rf.flags & ISW_FLAG_FAILED));
    for (int m = 0; m < 3; m++) { /* the abs methods at one step per sample */
        isw_result ra;
        o.method = (isw_method)(ISW_METHOD_ABS2 + m);
        CHECK(isw_kernel_run(&o, p, &sc, 1, rec->acc_g, rec->npts, rec->dt_s, &ra, NULL) == ISW_OK);
        CHECK(!(ra.flags & ISW_FLAG_FAILED));
        double fd0 = rf.peak_disp_m > 1e-6 ? rf.peak_disp_m : 1e-6;
        note(&g->xa[m], fabs(ra.peak_acc_mps2 - rf.peak_acc_mps2) / rf.peak_acc_mps2, rec, p,
             level_g);
        note(&g->xd[m], fabs(ra.peak_disp_m - rf.peak_disp_m) / fd0, rec, p, level_g);
        note(&g->xr[m], fabs(ra.residual_m - rf.residual_m), rec, p, level_g);
    }
    double fa = rf.peak_acc_mps2, fd = rf.peak_disp_m > 1e-6 ? rf.peak_disp_m : 1e-6;
    note(&g->wa, fabs(r1.peak_acc_mps2 - fa) / fa, rec, p, level_g);
    note(&g->wd, fabs(r1.peak_disp_m - rf.peak_disp_m) / fd, rec, p, level_g);
    note(&g->wr, fabs(r1.residual_m - rf.residual_m), rec, p, level_g);
    note(&g->pa, fabs(rp.peak_acc_mps2 - fa) / fa, rec, p, level_g);
    note(&g->pd, fabs(rp.peak_disp_m - rf.peak_disp_m) / fd, rec, p, level_g);
    note(&g->pr, fabs(rp.residual_m - rf.residual_m), rec, p, level_g);
    int k1 = 0, k2 = 0;
    for (int q = 0; q < 4; q++) {
        k1 += fabs(rp.residual_m) > ds_resid[q];
        k2 += fabs(rf.residual_m) > ds_resid[q];
    }
    g->mis += k1 != k2;
    g->n++;
    if (c1) {
        start_note(c1, rec, variant, p, sc, level_g, &r1);
        start_note(cf, rec, variant, p, sc, level_g, &rf);
        start_note(cp, rec, variant, p, sc, level_g, &rp);
    }
}

/* Print a group and check MODEL.md's 0.1 % / 1 mm on it. */
static void report(const char *what, const acc_run *g)
{
    printf("%ld analyses on %s, default method vs 16x refined:\n", g->n, what);
    printf("  peak acc   worst %.3e  (%s)\n", g->wa.err, g->wa.where);
    printf("  peak disp  worst %.3e  (%s)\n", g->wd.err, g->wd.where);
    printf("  residual   worst %.3e m (%s)\n", g->wr.err, g->wr.where);
    printf("paper's explicit scheme vs the same refined runs:\n");
    printf("  peak acc   worst %.3e  (%s)\n", g->pa.err, g->pa.where);
    printf("  peak disp  worst %.3e  (%s)\n", g->pd.err, g->pd.where);
    printf("  residual   worst %.3e m (%s)\n", g->pr.err, g->pr.where);
    printf("  residual damage state differs in %ld of %ld analyses (%.2f %%)\n", g->mis, g->n,
           100.0 * (double)g->mis / (double)(g->n ? g->n : 1));
    for (int m = 0; m < 3; m++) {
        printf("abs%d vs the same refined runs: peak acc %.3e, peak disp %.3e, residual %.3e m\n",
               m + 2, g->xa[m].err, g->xd[m].err, g->xr[m].err);
        CHECK(g->xa[m].err <= 1e-3 && g->xd[m].err <= 1e-3 && g->xr[m].err <= 1e-3);
    }
    CHECK(g->n > 0);
    CHECK(g->wa.err <= 1e-3);
    CHECK(g->wd.err <= 1e-3);
    CHECK(g->wr.err <= 1e-3);
    CHECK(g->pa.err > 10 * g->wa.err && g->pd.err > 10 * g->wd.err && g->pr.err > 10 * g->wr.err);
}

int main(int argc, char **argv)
{
    recset set;
    int rc = recset_load(argc > 1 ? argv[1] : "builtin", &set);
    if (rc != 0) return rc;
    static const double cs[] = {0, 100, 250}, ks[] = {100, 300, 600}, mus[] = {0.005, 0.1},
                        rs[] = {0.01, 0.1}, levels[] = {0.2, 0.5, 0.8, 1.0};
    static const double hh[][2] = {{0.5, 0.1}, {1.0, 0.8}, {1.0, 1.0}, {0.5, 0.5}};
    isw_iso cases[144];
    int nc = 0;
    for (int a = 0; a < 3; a++)
        for (int b = 0; b < 3; b++)
            for (int c = 0; c < 4; c++)
                for (int m = 0; m < 2; m++)
                    for (int r = 0; r < 2; r++) {
                        isw_iso p = isw_iso_default();
                        p.c_kns_m = cs[a];
                        p.k_kn_m = ks[b];
                        p.h1_m = hh[c][0];
                        p.h0_m = hh[c][1];
                        p.mu0 = mus[m];
                        p.r_per_m = rs[r];
                        cases[nc++] = p;
                    }
    acc_run all, var;
    memset(&all, 0, sizeof all);
    memset(&var, 0, sizeof var);
    start_count s1 = {0}, sf = {0}, sp = {0};
    for (size_t ir = 0; ir < set.n; ir++) {
        const isw_record *rec = set.recs[ir];
        double pga = isw_record_pga_g(rec);
        int v = set.variant[ir];
        acc_run *g = v < 0 ? &all : &var;
        /* every 8th case (16th on a variant), a different offset per record: all cases are
         * used over the set */
        int every = v < 0 ? 8 : 16;
        for (int ic = (int)(ir % (size_t)every); ic < nc; ic += every)
            for (int il = 0; il < 4; il++)
                one(g, rec, v, &cases[ic], pga, levels[il], NULL, NULL, NULL);
        for (size_t j = 0; j < NSTART; j++) {
            isw_iso p = start_iso(&start_cases[j]);
            one(g, rec, v, &p, pga, start_cases[j].level_g, &s1, &sf, &sp);
        }
    }
    printf("%s: %s\n", argc > 1 ? argv[1] : "builtin", set.what);
    report("the records as loaded", &all);
    report("the start-large variants", &var);
    printf("the initial state (Table 3 sample excluded):\n");
    start_print("event:1", &s1);
    start_print("event:16", &sf);
    start_print("paper:1", &sp);
    CHECK(s1.breaks > 0 && s1.held > 0); /* both sides of the rule are exercised */
    CHECK(s1.counted == 0);
    CHECK(sf.counted == 0);
    recset_free(&set);
    return check_report(set.fema ? "convergence_fema" : "convergence");
}
