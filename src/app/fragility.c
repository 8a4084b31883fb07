/* fragility.c - see fragility.h. The fits are independent: one OpenMP loop over cases. */
#include "isosweep/fragility.h"

#include <omp.h>
#include <string.h>

void isw_fragility_tally_of(const isw_frag *fits, size_t nfits, isw_fragility_tally *out)
{
    memset(out, 0, sizeof *out);
    out->nfits = nfits;
    for (size_t i = 0; i < nfits; i++) {
        out->regular += fits[i].flags == 0;
        out->iterations += (size_t)fits[i].iterations;
        out->optimised += fits[i].iterations > 0;
        for (int b = 0; b < ISW_FRAG_NFLAGS; b++)
            out->flagged[b] += (fits[i].flags >> b) & 1u;
    }
}

static isw_status fit_all(const isw_cube *cu, isw_frag *fits, int threads, isw_err *err)
{
    size_t nl = cu->nlevels, l0 = 0;
    while (l0 < nl && !(cu->levels_g[l0] > 0))
        l0++;
    const size_t stride = ISW_NMEASURES * ISW_NDS;
    long nc = (long)cu->ncases, bad = -1;
    isw_status st = ISW_OK;
#pragma omp parallel for schedule(dynamic, 16) num_threads(threads) if (threads != 1)
    for (long c = 0; c < nc; c++) {
        for (int j = 0; j < (int)stride; j++) {
            const uint32_t *k =
                cu->counts + isw_counts_index(nl, (size_t)c, l0, j / ISW_NDS, j % ISW_NDS);
            isw_err e = {0};
            isw_status s =
                isw_frag_fit(cu->levels_g + l0, k, stride, nl - l0, (uint32_t)cu->nrecords,
                             &fits[(size_t)c * stride + (size_t)j], &e);
            if (j % ISW_NDS == ISW_NDS - 1) /* a measure's fits are done */
                isw_frag_flag_crossing(&fits[(size_t)c * stride + (size_t)(j + 1 - ISW_NDS)],
                                       ISW_NDS);
            if (s != ISW_OK) {
#pragma omp critical(isw_frag_err)
                if (bad < 0 || c < bad) {
                    bad = c;
                    st = isw_err_set(err, s, "case %ld, %s DS%d: %s", c,
                                     isw_measure_name(j / ISW_NDS), j % ISW_NDS + 1, e.msg);
                }
            }
        }
    }
    return st;
}

isw_status isw_fragility_fit_cube(const isw_cube *cu, int threads, isw_frag *fits,
                                  int *threads_used, double *seconds, isw_err *err)
{
    int n = threads > 0 ? threads : omp_get_max_threads();
    if (threads_used) *threads_used = n;
    double t0 = isw_now_s();
    isw_status st = fit_all(cu, fits, n, err);
    if (seconds) *seconds = isw_now_s() - t0;
    return st;
}
