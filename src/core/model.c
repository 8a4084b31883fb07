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
    struct {
        const char *name;
        double v;
        int strict; /* 1: must be > 0; 0: must be >= 0 */
    } f[] = {{"mass", p->mass_t, 1}, {"K", p->k_kn_m, 0},   {"C", p->c_kns_m, 0},
             {"h1", p->h1_m, 1},     {"h0", p->h0_m, 0},    {"mu0", p->mu0, 0},
             {"r", p->r_per_m, 0},   {"vd", p->vd_per_m, 0}, {"g", p->g_mps2, 1}};
    for (size_t i = 0; i < sizeof f / sizeof f[0]; i++) {
        if (!isfinite(f[i].v))
            return isw_err_set(err, ISW_ERR_RANGE, "%s is not a finite number", f[i].name);
        if (f[i].strict ? !(f[i].v > 0.0) : !(f[i].v >= 0.0))
            return isw_err_set(err, ISW_ERR_RANGE, "%s = %g must be %s 0", f[i].name, f[i].v,
                               f[i].strict ? ">" : ">=");
    }
    if (p->law != ISW_LAW_CONST && p->law != ISW_LAW_VAR)
        return isw_err_set(err, ISW_ERR_RANGE, "unknown friction law %d", (int)p->law);
    /* N(x) is smallest at x = 0 when the spring is compressed there (h0 > h1). */
    if (!(isw_normal_kn(p, 0.0) > 0.0))
        return isw_err_set(err, ISW_ERR_RANGE,
                           "normal force m g + K (h1 - h0) = %g kN is not positive (uplift at rest)",
                           isw_normal_kn(p, 0.0));
    return ISW_OK;
}
