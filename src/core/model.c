/* model.c - parameter defaults and validation for the isolator model (paper Table 3). */
#include "isosweep/model.h"
#include "isosweep/units.h"

isw_iso isw_iso_default(void)
{
    isw_iso p = {.mass_t = 300.0,
                 .k_kn_m = 100.0,
                 .c_kns_m = 0.0,
                 .h1_m = 1.0,
                 .h0_m = 0.8,
                 .mu0 = 0.005,
                 .r_per_m = 0.01,
                 .vd_per_m = 0.0,
                 .g_mps2 = ISW_G_MPS2,
                 .law = ISW_LAW_CONST};
    return p;
}

isw_status isw_iso_check(const isw_iso *p, isw_err *err)
{
    /* The case parameters of schema.h's list, then g (> 0). */
    for (int i = 0; i <= ISW_NISO_PARAMS; i++) {
        int last = i == ISW_NISO_PARAMS, strict = last || isw_iso_param_positive(i);
        const char *name = last ? "g" : isw_iso_param_key(i);
        double v = last ? p->g_mps2 : isw_iso_param_get(p, i);
        if (!isfinite(v)) return isw_err_set(err, ISW_ERR_RANGE, "%s is not a finite number", name);
        if (strict ? !(v > 0.0) : !(v >= 0.0))
            return isw_err_set(err, ISW_ERR_RANGE, "%s = %g must be %s 0", name, v,
                               strict ? ">" : ">=");
    }
    if ((int)p->law < 0 || (int)p->law >= ISW_NLAWS)
        return isw_err_set(err, ISW_ERR_RANGE, "unknown friction law %d", (int)p->law);
    /* N(x) is smallest at x = 0 when the spring is compressed there (h0 > h1). */
    if (!(isw_normal_kn(p, 0.0) > 0.0))
        return isw_err_set(
            err, ISW_ERR_RANGE,
            "normal force m g + K (h1 - h0) = %g kN is not positive (uplift at rest)",
            isw_normal_kn(p, 0.0));
    return ISW_OK;
}
