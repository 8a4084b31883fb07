/* frag_mkcube.c - a synthetic fragility cube written with the engine's own writer
 * (isw_cube_write), for the fragility/optimize/report script tests while no real run is at
 * hand. Counts come from a response model with the paper's trends (looser spring: less
 * acceleration, more residual; more damping: less displacement, more acceleration; the
 * variable law: no residual), with one latent record factor per (case, record, measure) so
 * that, as in a real cube, a record that exceeds at one level also exceeds at the higher ones
 * (except the residual, which gets level noise and is non-monotone).
 *
 *   frag_mkcube OUT.h5 [--table3 | --section7 | --crossing] [--records N] [--seed S]
 *               [--incomplete] [--peaks]
 *
 * Default: 72 cases (C 0/50/100, K 100/300, h1/h0 1.0/0.1,0.4,0.8 and 0.5/0.4, mu0 0.005 and
 * r 0/0.01 constant law; plus 3 variable-law cases), 20 records, levels 0.05:1.00:0.05. With
 * --table3: the paper's 7920 cases x 100 levels (for timing the fits). With --section7: the
 * paper's Section 7 design, variable law (mu0 0.001, Vd 0.001/0.003, C 0/10, K 100, h1/h0
 * 1.0/0.8) beside the constant-law reference case, where the presets' best cases are
 * variable-law ones. With --crossing: the default cases, but case 0's displacement DS4 counts
 * are replaced by its DS1 counts, so that the fitted DS4 median falls far below DS2's and
 * DS3's: fitted curves that cross. (Counts of nested thresholds from one set of peaks cannot
 * do that; real crossings come from the fits, e.g. extrapolated ones. The flag only looks at
 * the fitted medians, so forged counts test it as well.) */
#include <gsl/gsl_randist.h>
#include <gsl/gsl_rng.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "isosweep/cube.h"

/* Median response at PGA 1 g and its exponent in PGA: R = a * pga^b * exp(s * eps). */
static void model(const isw_iso *p, int m, double *a, double *b, double *s)
{
    double kr = p->k_kn_m / 100.0, rel = p->h0_m / p->h1_m;
    double mu = p->law == ISW_LAW_VAR ? 0.002 : p->mu0 + 0.5 * p->r_per_m;
    switch (m) {
    case ISW_MEASURE_ACC: /* m/s^2 */
        *a = 0.22 * pow(kr, 0.35) * (1.0 + p->c_kns_m / 120.0) * (1.6 - 0.6 * rel) *
             (1.0 + 8.0 * mu);
        *b = 0.8;
        *s = 0.4;
        break;
    case ISW_MEASURE_DISP: /* m */
        *a =
            1.1 / (pow(kr, 0.3) * (1.0 + p->c_kns_m / 90.0) * (1.0 + 6.0 * mu)) * (0.7 + 0.5 * rel);
        *b = 1.25;
        *s = 0.5;
        break;
    default: /* the residual (m), and any further measure */
        *a = p->law == ISW_LAW_VAR ? 1e-6
                                   : 0.09 * pow(rel, 1.5) / pow(kr, 0.5) * (1.0 + 20 * mu) /
                                         (1.0 + p->c_kns_m / 300.0);
        *b = 1.0;
        *s = 0.8;
        break;
    }
}

int main(int argc, char **argv)
{
    const char *out = NULL;
    int table3 = 0, section7 = 0, crossing = 0, complete = 1, peaks = 0;
    unsigned long seed = 7;
    size_t nrec = 20;
    for (int i = 1; i < argc; i++) {
        if (!strcmp(argv[i], "--table3"))
            table3 = 1;
        else if (!strcmp(argv[i], "--section7"))
            section7 = 1;
        else if (!strcmp(argv[i], "--crossing"))
            crossing = 1;
        else if (!strcmp(argv[i], "--incomplete"))
            complete = 0;
        else if (!strcmp(argv[i], "--peaks"))
            peaks = 1;
        else if (!strcmp(argv[i], "--seed") && i + 1 < argc)
            seed = strtoul(argv[++i], NULL, 10);
        else if (!strcmp(argv[i], "--records") && i + 1 < argc)
            nrec = (size_t)atol(argv[++i]);
        else
            out = argv[i];
    }
    if (!out || nrec < 1) {
        fprintf(stderr, "usage: frag_mkcube OUT.h5 [--table3 | --section7 | --crossing] "
                        "[--records N] [--seed S] [--incomplete] [--peaks]\n");
        return 2;
    }
    size_t cap = 8000, nc = 0;
    isw_iso *cases = calloc(cap, sizeof *cases);
    const char **grid = calloc(cap, sizeof *grid);
    static const double hp[][2] = {{0.5, 0.1}, {0.5, 0.2}, {0.5, 0.3}, {0.5, 0.4},
                                   {0.5, 0.5}, {1.0, 0.1}, {1.0, 0.2}, {1.0, 0.4},
                                   {1.0, 0.6}, {1.0, 0.8}, {1.0, 1.0}};
    if (section7) {
        grid[nc] = "reference";
        cases[nc++] = isw_iso_default();
        for (int cc = 0; cc < 2; cc++)
            for (int v = 0; v < 2; v++) {
                isw_iso p = isw_iso_default();
                p.law = ISW_LAW_VAR;
                p.mu0 = 0.001;
                p.r_per_m = 0;
                p.vd_per_m = v ? 0.003 : 0.001;
                p.c_kns_m = 10.0 * cc;
                grid[nc] = "section7";
                cases[nc++] = p;
            }
    } else if (table3) {
        static const double mu0[] = {0.005, 0.01, 0.02, 0.1}, r[] = {0.01, 0.02, 0.03, 0.04, 0.1};
        for (int a = 0; a < 4; a++)
            for (int cc = 0; cc < 6; cc++)
                for (int k = 0; k < 6; k++)
                    for (int h = 0; h < 11; h++)
                        for (int q = 0; q < 5; q++) {
                            isw_iso p = isw_iso_default();
                            p.mu0 = mu0[a];
                            p.c_kns_m = 50.0 * cc;
                            p.k_kn_m = 100.0 * (k + 1);
                            p.h1_m = hp[h][0];
                            p.h0_m = hp[h][1];
                            p.r_per_m = r[q];
                            grid[nc] = "table3";
                            cases[nc++] = p;
                        }
    } else {
        static const int hsel[] = {5, 7, 9, 3};
        for (int cc = 0; cc < 3; cc++)
            for (int k = 0; k < 2; k++)
                for (int h = 0; h < 4; h++)
                    for (int mu = 0; mu < 1; mu++)
                        for (int q = 0; q < 2; q++)
                            for (int m0 = 0; m0 < 1; m0++) {
                                isw_iso p = isw_iso_default();
                                p.c_kns_m = 50.0 * cc;
                                p.k_kn_m = k ? 300.0 : 100.0;
                                p.h1_m = hp[hsel[h]][0];
                                p.h0_m = hp[hsel[h]][1];
                                p.mu0 = 0.005;
                                p.r_per_m = q ? 0.01 : 0.0;
                                grid[nc] = "demo";
                                cases[nc++] = p;
                            }
        /* pad to 72 with a second friction level */
        size_t base = nc;
        for (size_t i = 0; i < base && nc < 69; i++) {
            cases[nc] = cases[i];
            cases[nc].mu0 = 0.02;
            grid[nc++] = "demo";
        }
        for (int v = 1; v <= 3; v++) {
            isw_iso p = isw_iso_default();
            p.law = ISW_LAW_VAR;
            p.mu0 = 0.001;
            p.r_per_m = 0;
            p.vd_per_m = 0.001 * v;
            grid[nc] = "section7";
            cases[nc++] = p;
        }
    }
    size_t nl = table3 ? 100 : 20;
    double *levels = calloc(nl, sizeof *levels);
    for (size_t l = 0; l < nl; l++)
        levels[l] = table3 ? 0.01 * (double)(l + 1) : 0.05 * (double)(l + 1);

    isw_sweep_def d = {0};
    d.cases = cases;
    d.ncases = nc;
    d.levels_g = levels;
    d.nlevels = nl;
    d.nrecords = nrec;
    d.g_mps2 = 9.81;
    isw_sweep_default_ds(d.ds);
    d.keep_peaks = peaks;
    isw_sweep sw;
    isw_tally *t = NULL;
    isw_err err = {0};
    if (isw_sweep_init(&sw, &d, &err) != ISW_OK || isw_tally_create(&sw, &t, &err) != ISW_OK) {
        fprintf(stderr, "frag_mkcube: %s\n", err.msg);
        return 1;
    }
    gsl_rng *rng = gsl_rng_alloc(gsl_rng_mt19937);
    gsl_rng_set(rng, seed);
    for (size_t c = 0; c < nc; c++)
        for (int m = 0; m < ISW_NMEASURES; m++) {
            double a, b, s;
            model(&cases[c], m, &a, &b, &s);
            for (size_t r = 0; r < nrec; r++) {
                double eps = gsl_ran_gaussian(rng, 1.0);
                for (size_t l = 0; l < nl; l++) {
                    double noise = m == ISW_MEASURE_RESID ? 0.3 * gsl_ran_gaussian(rng, 1.0) : 0.0;
                    double resp = a * pow(levels[l], b) * exp(s * eps + noise);
                    if (peaks)
                        t->peaks[isw_peaks_index(nrec, nl, c, r, l, m)] =
                            m == ISW_MEASURE_RESID && (r % 2) ? -resp : resp;
                    for (int k = 0; k < ISW_NDS; k++)
                        t->counts[isw_counts_index(nl, c, l, m, k)] += resp > d.ds[m][k];
                }
            }
        }
    gsl_rng_free(rng);
    if (crossing)
        for (size_t l = 0; l < nl; l++)
            t->counts[isw_counts_index(nl, 0, l, ISW_MEASURE_DISP, ISW_NDS - 1)] =
                t->counts[isw_counts_index(nl, 0, l, ISW_MEASURE_DISP, 0)];
    char **names = calloc(nrec, sizeof *names), **src = calloc(nrec, sizeof *src);
    for (size_t r = 0; r < nrec; r++) {
        names[r] = malloc(32);
        src[r] = malloc(48);
        snprintf(names[r], 32, "synth%03zu", r + 1);
        snprintf(src[r], 48, "frag_mkcube:%lu:%zu", seed, r);
    }
    isw_cube_meta meta = {0};
    meta.job_text = "; synthetic cube from tests/frag_mkcube.c\n";
    meta.job_path = "frag_mkcube";
    meta.job_hash = "0";
    meta.case_grid = grid;
    meta.record_name = (const char *const *)names;
    meta.record_source = (const char *const *)src;
    meta.start_time = meta.end_time = "2026-01-01T00:00:00Z";
    meta.ranks = 1;
    meta.threads = 1;
    meta.topology = "synthetic";
    meta.binding = "";
    meta.complete = complete;
    isw_status st = isw_cube_write(out, &sw, t, &meta, 1, &err);
    if (st != ISW_OK) fprintf(stderr, "frag_mkcube: %s\n", err.msg);
    for (size_t r = 0; r < nrec; r++) {
        free(names[r]);
        free(src[r]);
    }
    free(names);
    free(src);
    isw_tally_free(t);
    free(levels);
    free(cases);
    free(grid);
    return st == ISW_OK ? 0 : 1;
}
