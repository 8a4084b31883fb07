/* cli_suite.c - see cli_suite.h. */
#include "cli_suite.h"

#include <string.h>

#include "isosweep/reclib.h"
#include "isosweep/spectrum.h"
#include "isosweep/synth.h"

isw_status isw_cli_suite_load(const char *spec, size_t count, isw_record ***recs, size_t *nrec,
                              double **factor, isw_err *err)
{
    *recs = NULL;
    *nrec = 0;
    *factor = NULL;
    isw_target *tgt = NULL;
    isw_status st = isw_target_gb50011("III", 1, 0.05, 1.0, ISW_GB_TAIL_DEFAULT, &tgt, err);
    if (st == ISW_OK && spec) {
        isw_record_opts ro = isw_record_opts_default();
        st = isw_records_load(spec, &ro, recs, nrec, err);
    } else if (st == ISW_OK) {
        isw_synth_opts so = isw_synth_opts_default();
        so.count = count;
        /* a few records cannot hold the suite-mean band; speed and accuracy need only their
         * shape */
        so.tol_mean = so.tol_record = 1.0;
        st = isw_synth_suite(tgt, &so, recs, NULL, err);
        *nrec = st == ISW_OK ? count : 0;
    }
    /* The log least-squares factor of a record depends on that record alone, so a subset of
     * the set keeps its records' factors. */
    isw_scale_result *sr = NULL;
    if (st == ISW_OK) {
        isw_scale_opts sco = isw_scale_opts_default();
        st = isw_scale_suite((const isw_record *const *)*recs, *nrec, tgt, &sco, &sr, err);
    }
    if (st == ISW_OK && !(*factor = isw_alloc(*nrec * sizeof **factor)))
        st = isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
    if (st == ISW_OK) memcpy(*factor, sr->factor, *nrec * sizeof **factor);
    isw_scale_result_free(sr);
    isw_target_free(tgt);
    if (st != ISW_OK) {
        isw_records_free(*recs, *nrec);
        *recs = NULL;
        *nrec = 0;
    }
    return st;
}
