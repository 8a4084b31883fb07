/* recstart.c - see recstart.h. */
#include "isosweep/recstart.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

const char *isw_recstart_kind_name(isw_recstart_kind k)
{
    switch (k) {
    case ISW_RECSTART_PEAK:
        return "peak";
    case ISW_RECSTART_STEP:
        return "step";
    case ISW_RECSTART_SHORT:
        return "short";
    }
    return NULL;
}

isw_status isw_recstart_make(const isw_record *rec, isw_recstart_kind k, isw_record **out,
                             isw_err *err)
{
    *out = NULL;
    if (!isw_recstart_kind_name(k))
        return isw_err_set(err, ISW_ERR_RANGE, "%s: unknown start variant %d", rec->name, (int)k);
    size_t ipk = 0;
    for (size_t i = 1; i < rec->npts; i++)
        if (fabs(rec->acc_g[i]) > fabs(rec->acc_g[ipk])) ipk = i;
    double pga = fabs(rec->acc_g[ipk]);
    if (!(pga > 0.0) || !isfinite(pga))
        return isw_err_set(err, ISW_ERR_RANGE,
                           "%s: no start variant of a record without a finite non-zero sample",
                           rec->name);
    size_t first = 0, n = rec->npts;
    static const char *const suffix[ISW_RECSTART_NKINDS] = {"@peak", "+step", "@peak-2s"};
    if (k != ISW_RECSTART_STEP) {
        first = ipk;
        n = rec->npts - ipk;
    }
    if (k == ISW_RECSTART_SHORT) {
        size_t ns = (size_t)ceil(ISW_RECSTART_SHORT_S / rec->dt_s - 1e-9) + 1;
        n = n < ns ? n : ns;
    }
    size_t len = strlen(rec->name) + strlen(suffix[k]) + 1;
    size_t slen = strlen(rec->source ? rec->source : "") + 32;
    char *name = isw_alloc(len), *src = isw_alloc(slen);
    isw_status st = ISW_OK;
    if (!name || !src) {
        st = isw_err_set(err, ISW_ERR_NOMEM, "%s: out of memory", rec->name);
    } else {
        snprintf(name, len, "%s%s", rec->name, suffix[k]);
        snprintf(src, slen, "%s (%s variant)", rec->source ? rec->source : "",
                 isw_recstart_kind_name(k));
        st = isw_record_create(name, src, rec->dt_s, rec->acc_g + first, n, out, err);
    }
    if (st == ISW_OK && k == ISW_RECSTART_STEP)
        for (size_t i = 0; i < n; i++)
            (*out)->acc_g[i] += 0.25 * pga * exp(-(double)i * rec->dt_s / 1.0);
    isw_free(name);
    isw_free(src);
    return st;
}
