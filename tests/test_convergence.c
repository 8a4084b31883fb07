/* test_convergence.c - MODEL.md's accuracy on real records: the default method against a run
 * at a 16x finer step, on the FEMA P695 far-field records (skipped when ../shared is absent),
 * over a spread of the paper's Table 3 cases and intensities; and the paper's explicit scheme
 * on the same runs, which must be clearly worse. Prints the worst cases. */
#include <sys/stat.h>

#include "check.h"
#include "isosweep/kernel.h"
#include "isosweep/reclib.h"

typedef struct worst {
    double err;
    char where[256];
} worst;

static void note(worst *w, double err, const isw_record *rec, const isw_iso *p, double level)
{
    if (!(err > w->err) && w->where[0])
        return;
    w->err = err;
    snprintf(w->where, sizeof w->where, "%s K=%g C=%g h1=%g h0=%g mu0=%g r=%g at %.1f g",
             rec->name, p->k_kn_m, p->c_kns_m, p->h1_m, p->h0_m, p->mu0, p->r_per_m, level);
}

int main(void)
{
    const char *shared = getenv("ISW_SHARED_DIR");
    char dir[1024];
    snprintf(dir, sizeof dir, "%s/ground-motions/fema-p695-far-field", shared ? shared : "");
    isw_record **recs = NULL;
    size_t nrec = 0;
    isw_record_opts ro = isw_record_opts_default();
    isw_err err = {0};
    struct stat sb;
    if (!shared || stat(dir, &sb) != 0) {
        printf("skipped: the FEMA records are not here (%s)\n", dir);
        return CHECK_SKIP;
    }
    if (isw_records_load(dir, &ro, &recs, &nrec, &err) != ISW_OK) {
        fprintf(stderr, "%s\n", err.msg);
        return 1;
    }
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
    worst wa = {0}, wd = {0}, wr = {0}, pa = {0}, pd = {0}, pr = {0};
    long n = 0, mis = 0;
    static const double ds_resid[4] = {0.02, 0.04, 0.08, 0.16};
    for (size_t ir = 0; ir < nrec; ir++) {
        const isw_record *rec = recs[ir];
        double pga = isw_record_pga_g(rec);
        /* every 8th case, a different offset per record: all cases are used over the suite */
        for (int ic = (int)(ir % 8); ic < nc; ic += 8) {
            for (int il = 0; il < 4; il++) {
                /* log-grid spectrum matching gives scaled PGAs about 1.2 x the target */
                double sc = levels[il] * 1.2 * cases[ic].g_mps2 / pga;
                isw_kopts o = isw_kopts_default();
                isw_result r1, rf, rp;
                isw_kernel_run(&o, &cases[ic], &sc, 1, rec->acc_g, rec->npts, rec->dt_s, &r1,
                               NULL);
                o.substeps = 16;
                isw_kernel_run(&o, &cases[ic], &sc, 1, rec->acc_g, rec->npts, rec->dt_s, &rf,
                               NULL);
                o.substeps = 1;
                o.method = ISW_METHOD_PAPER;
                isw_kernel_run(&o, &cases[ic], &sc, 1, rec->acc_g, rec->npts, rec->dt_s, &rp,
                               NULL);
                CHECK(!(r1.flags & ISW_FLAG_FAILED) && !(rf.flags & ISW_FLAG_FAILED));
                double fa = rf.peak_acc_mps2, fd = rf.peak_disp_m > 1e-6 ? rf.peak_disp_m : 1e-6;
                note(&wa, fabs(r1.peak_acc_mps2 - fa) / fa, rec, &cases[ic], levels[il]);
                note(&wd, fabs(r1.peak_disp_m - rf.peak_disp_m) / fd, rec, &cases[ic],
                     levels[il]);
                note(&wr, fabs(r1.residual_m - rf.residual_m), rec, &cases[ic], levels[il]);
                note(&pa, fabs(rp.peak_acc_mps2 - fa) / fa, rec, &cases[ic], levels[il]);
                note(&pd, fabs(rp.peak_disp_m - rf.peak_disp_m) / fd, rec, &cases[ic],
                     levels[il]);
                note(&pr, fabs(rp.residual_m - rf.residual_m), rec, &cases[ic], levels[il]);
                int k1 = 0, k2 = 0;
                for (int q = 0; q < 4; q++) {
                    k1 += fabs(rp.residual_m) > ds_resid[q];
                    k2 += fabs(rf.residual_m) > ds_resid[q];
                }
                mis += k1 != k2;
                n++;
            }
        }
    }
    printf("%ld analyses on %zu FEMA records, default method vs 16x refined:\n", n, nrec);
    printf("  peak acc   worst %.3e  (%s)\n", wa.err, wa.where);
    printf("  peak disp  worst %.3e  (%s)\n", wd.err, wd.where);
    printf("  residual   worst %.3e m (%s)\n", wr.err, wr.where);
    printf("paper's explicit scheme vs the same refined runs:\n");
    printf("  peak acc   worst %.3e  (%s)\n", pa.err, pa.where);
    printf("  peak disp  worst %.3e  (%s)\n", pd.err, pd.where);
    printf("  residual   worst %.3e m (%s)\n", pr.err, pr.where);
    printf("  residual damage state differs in %ld of %ld analyses (%.2f %%)\n", mis, n,
           100.0 * (double)mis / (double)n);
    CHECK(wa.err <= 1e-3);
    CHECK(wd.err <= 1e-3);
    CHECK(wr.err <= 1e-3);
    CHECK(pa.err > 10 * wa.err && pd.err > 10 * wd.err && pr.err > 10 * wr.err);
    isw_records_free(recs, nrec);
    return check_report("convergence");
}
