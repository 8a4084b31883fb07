/* fragility_ci.c - the whole-cube loop of the fit intervals (fragility_ci.h). */
#include "isosweep/fragility_ci.h"

#include <stdio.h>

#include "isosweep/sweep.h"

#define BLOCK 64 /* cases whose peaks are in memory at once */

/* One case: records bootstrap when peaks (its [record][level][measure]) are given, else the
 * parametric bootstrap of each fit. l0: the first level > 0. */
static isw_status one_case(const isw_cube *cu, size_t c, size_t l0, const double *peaks,
                           const isw_frag *fits, const isw_frag_ci_opts *o, isw_frag_ci *ci,
                           isw_err *err)
{
    size_t nl = cu->nlevels - l0;
    const double *x = cu->levels_g + l0;
    if (peaks)
        return isw_frag_ci_records(
            x, nl, peaks + l0 * ISW_NMEASURES, cu->nlevels * ISW_NMEASURES, cu->nrecords, cu->ds,
            cu->counts + isw_counts_index(cu->nlevels, c, l0, 0, 0), fits, o, c, ci, err);
    isw_status st = ISW_OK;
    for (size_t j = 0; j < ISW_FRAG_PER_CASE && st == ISW_OK; j++)
        st = isw_frag_ci_parametric(x, nl, (uint32_t)cu->nrecords, &fits[j], o,
                                    c * ISW_FRAG_PER_CASE + j, &ci[j], err);
    return st;
}

isw_status isw_fragility_ci(const char *path, const isw_cube *cu, const isw_frag *fits,
                            const unsigned char *only, const isw_frag_ci_opts *o, int threads,
                            isw_frag_ci *ci, isw_frag_ci_method *method, isw_err *err)
{
    *method = cu->has_peaks ? ISW_FRAG_CI_RECORDS : ISW_FRAG_CI_PARAMETRIC;
    isw_status st = isw_frag_ci_check(o, err);
    if (st != ISW_OK) return st;
    size_t l0 = 0, per = cu->nrecords * cu->nlevels * ISW_NMEASURES;
    while (l0 < cu->nlevels && !(cu->levels_g[l0] > 0))
        l0++;
    double *peaks = cu->has_peaks ? isw_alloc(BLOCK * per * sizeof *peaks) : NULL;
    if (cu->has_peaks && !peaks)
        return isw_err_set(err, ISW_ERR_NOMEM, "out of memory for the peaks of %d cases", BLOCK);
    for (size_t c0 = 0; c0 < cu->ncases && st == ISW_OK; c0 += BLOCK) {
        long nb = (long)(cu->ncases - c0 < BLOCK ? cu->ncases - c0 : BLOCK), bad = -1;
        if (peaks) st = isw_cube_read_peaks_block(path, cu, c0, (size_t)nb, peaks, err);
        if (st != ISW_OK) break;
#pragma omp parallel for schedule(dynamic, 1) num_threads(threads) if (threads != 1)
        for (long i = 0; i < nb; i++) {
            size_t c = c0 + (size_t)i;
            if (only && !only[c]) {
                for (size_t j = 0; j < ISW_FRAG_PER_CASE; j++)
                    isw_frag_ci_nan(&ci[c * ISW_FRAG_PER_CASE + j]);
                continue;
            }
            isw_err e = {0};
            isw_status s =
                one_case(cu, c, l0, peaks ? peaks + (size_t)i * per : NULL,
                         fits + c * ISW_FRAG_PER_CASE, o, ci + c * ISW_FRAG_PER_CASE, &e);
            if (s != ISW_OK) {
#pragma omp critical(isw_frag_ci_err)
                if (bad < 0 || i < bad) {
                    bad = i;
                    st = isw_err_set(err, s, "case %zu: %s", c, e.msg);
                }
            }
        }
    }
    isw_free(peaks);
    return st;
}
