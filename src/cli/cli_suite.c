/* cli_suite.c - see cli_suite.h. */
#include "cli_suite.h"

#include <string.h>

#include "isosweep/suite.h"

isw_status isw_cli_suite_load(const char *spec, size_t count, isw_record ***recs, size_t *nrec,
                              double **factor, isw_err *err)
{
    *recs = NULL;
    *nrec = 0;
    *factor = NULL;
    isw_suite s;
    isw_status st = isw_suite_standard(spec, count, &s, err);
    if (st == ISW_OK && !(*factor = isw_alloc(s.nrec * sizeof **factor)))
        st = isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
    if (st == ISW_OK) {
        memcpy(*factor, s.factor, s.nrec * sizeof **factor);
        *recs = s.recs; /* the records move to the caller */
        *nrec = s.nrec;
        s.recs = NULL;
        s.nrec = 0;
    }
    isw_suite_free(&s);
    return st;
}
