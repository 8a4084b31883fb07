/* record.c - ground-motion record objects and the text readers (PEER NGA .AT2, two-column
 * "time acc", one-column with a given dt). Samples are stored in g. */
#include "isosweep/record.h"

#include <math.h>
#include <string.h>

isw_record_opts isw_record_opts_default(void)
{
    isw_record_opts o = {.format = ISW_FMT_AUTO, .dt_s = 0.0, .unit_g = 1.0};
    return o;
}

int isw_record_format_parse(const char *name)
{
    static const char *names[] = {"auto", "at2", "txt2", "txt1"};
    for (int i = 0; i < 4; i++)
        if (strcmp(name, names[i]) == 0)
            return i;
    return -1;
}

void isw_record_free(isw_record *rec)
{
    if (!rec)
        return;
    isw_free(rec->name);
    isw_free(rec->source);
    isw_free(rec->acc_g);
    isw_free(rec);
}

isw_status isw_record_create(const char *name, const char *source, double dt_s,
                             const double *acc_g, size_t npts, isw_record **out, isw_err *err)
{
    *out = NULL;
    if (!(dt_s > 0.0) || !isfinite(dt_s))
        return isw_err_set(err, ISW_ERR_RANGE, "%s: time step %g must be > 0", name, dt_s);
    if (npts < 1 || npts > ISW_RECORD_MAX_NPTS)
        return isw_err_set(err, ISW_ERR_RANGE, "%s: %zu samples (need 1 to %zu)", name, npts,
                           (size_t)ISW_RECORD_MAX_NPTS);
    isw_record *rec = isw_calloc(1, sizeof *rec);
    if (!rec)
        return isw_err_set(err, ISW_ERR_NOMEM, "%s: out of memory", name);
    rec->name = isw_strdup(name);
    rec->source = isw_strdup(source);
    rec->acc_g = isw_alloc_aligned(npts * sizeof(double));
    if (!rec->name || !rec->source || !rec->acc_g) {
        isw_record_free(rec);
        return isw_err_set(err, ISW_ERR_NOMEM, "%s: out of memory for %zu samples", name, npts);
    }
    if (acc_g)
        memcpy(rec->acc_g, acc_g, npts * sizeof(double));
    else
        memset(rec->acc_g, 0, npts * sizeof(double));
    rec->dt_s = dt_s;
    rec->npts = npts;
    *out = rec;
    return ISW_OK;
}

double isw_record_pga_g(const isw_record *rec)
{
    double m = 0.0;
    for (size_t i = 0; i < rec->npts; i++) {
        double a = fabs(rec->acc_g[i]);
        m = a > m ? a : m;
    }
    return m;
}
