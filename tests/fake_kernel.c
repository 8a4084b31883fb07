/* fake_kernel.c - a stand-in for src/core/kernel.c, compiled into isw_core by
 * tests/engine.cmake only while the real kernel is not in the tree. A crude explicit
 * stick-slip step with the model's force laws: deterministic, and costs about what a real
 * step costs, which is all the engine's tests and benchmark need before the kernel lands. */
#include <math.h>
#include <string.h>

#include "isosweep/kernel.h"

isw_kopts isw_kopts_default(void)
{
    isw_kopts o = {ISW_METHOD_EVENT, 1, 60.0};
    return o;
}

int isw_method_parse(const char *name)
{
    if (strcmp(name, "event") == 0)
        return ISW_METHOD_EVENT;
    if (strcmp(name, "paper") == 0)
        return ISW_METHOD_PAPER;
    return -1;
}

const char *isw_method_name(isw_method m)
{
    return m == ISW_METHOD_PAPER ? "paper" : "event";
}

static void one(const isw_iso *p, double s, const double *acc, size_t npts, double dt,
                isw_result *out)
{
    double x = 0, v = 0, amax = 0, dmax = 0;
    uint32_t flags = 0;
    size_t ntail = (size_t)(2.0 / dt);
    for (size_t k = 0; k < npts + ntail; k++) {
        double ag = k < npts ? s * acc[k] : 0.0;
        double fs = isw_spring_fsh_kn(p->k_kn_m, p->h1_m, p->h0_m, x);
        double n = isw_normal_kn(p, x);
        if (!(n > 0))
            flags |= ISW_FLAG_UPLIFT;
        double ff = isw_friction_mu(p, x, NULL) * n;
        double as;
        if (v == 0.0 && fabs(p->mass_t * ag + fs) <= ff) {
            as = ag;
        } else {
            double dir = v != 0.0 ? (v > 0 ? 1.0 : -1.0) : (-(p->mass_t * ag + fs) > 0 ? 1.0 : -1.0);
            as = -(fs + p->c_kns_m * v + ff * dir) / p->mass_t;
            double vn = v + (as - ag) * dt;
            if (v != 0.0 && vn * v < 0)
                vn = 0.0;
            v = vn;
            x += v * dt;
        }
        double aa = fabs(as), ax = fabs(x);
        amax = aa > amax ? aa : amax;
        dmax = ax > dmax ? ax : dmax;
    }
    if (v != 0.0)
        flags |= ISW_FLAG_UNSETTLED;
    if (!isfinite(x) || !isfinite(amax))
        flags |= ISW_FLAG_NONFINITE;
    memset(out, 0, sizeof *out);
    out->peak_acc_mps2 = amax;
    out->peak_disp_m = dmax;
    out->residual_m = x;
    out->t_end_s = (double)(npts + ntail) * dt;
    out->flags = flags;
    out->steps = (uint32_t)(npts + ntail);
}

isw_status isw_kernel_run(const isw_kopts *o, const isw_iso *sets, const double *scale_mps2,
                          size_t n, const double *acc, size_t npts, double dt_s, isw_result *out,
                          isw_err *err)
{
    if (npts < 1 || !(dt_s > 0) || o->substeps < 1 || o->tail_s < 0)
        return isw_err_set(err, ISW_ERR_RANGE, "fake kernel: bad arguments");
    for (size_t i = 0; i < n; i++)
        one(&sets[i], scale_mps2[i], acc, npts, dt_s, &out[i]);
    return ISW_OK;
}

isw_status isw_kernel_simulate(const isw_kopts *o, const isw_iso *p, double scale_mps2,
                               const double *acc, size_t npts, double dt_s, isw_hist_fn fn,
                               void *user, isw_result *out, isw_err *err)
{
    (void)fn;
    (void)user;
    return isw_kernel_run(o, p, &scale_mps2, 1, acc, npts, dt_s, out, err);
}
