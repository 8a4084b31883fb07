/* test_spectrum_fema.c - the peak convention on a real record: RSN1633 MANJIL ABBAR--L
 * (dt 0.02 s) of the FEMA P695 far-field set near T = 0.2 s = 10 dt, where one node falls in each
 * tenth of a period. The default (published-spectrum) peak is the maximum over the nodes, the
 * in-step option the true maximum. How much higher that is depends on where the peak falls
 * between two nodes: 0.6 % at 0.2 s itself, about 4 % at 0.216 s. Skipped (77) when the folder
 * is absent. */
#include <stdlib.h>
#include <sys/stat.h>

#include "check.h"
#include "isosweep/record.h"
#include "isosweep/spectrum.h"

int main(void)
{
    const char *shared = getenv("ISW_SHARED_DIR");
    char path[2400];
    snprintf(path, sizeof path, "%s/ground-motions/fema-p695-far-field/RSN1633_MANJIL_ABBAR--L.txt",
             shared ? shared : "");
    struct stat sb;
    if (!shared || stat(path, &sb) != 0) {
        printf("skipped: %s not found (set ISW_SHARED_DIR to the shared folder)\n", path);
        return CHECK_SKIP;
    }
    isw_record *r = NULL;
    isw_err err = {0};
    CHECK(isw_record_load(path, NULL, &r, &err) == ISW_OK);
    if (!r) {
        fprintf(stderr, "  %s\n", err.msg);
        return check_report("spectrum_fema");
    }
    CHECK_NEAR(r->dt_s, 0.02, 1e-12);
    const double t = 0.2;
    isw_psa_opts def = isw_psa_opts_default(), in = def;
    in.peak = ISW_PEAK_INSTEP;
    double p_def = 0, p_in = 0;
    CHECK(isw_psa_record(r, &t, 1, &def, &p_def, NULL) == ISW_OK);
    CHECK(isw_psa_record(r, &t, 1, &in, &p_in, NULL) == ISW_OK);

    /* the default against the largest nodal |u| of the bare recurrence (k = 1 at T = 10 dt) */
    double *u = malloc(r->npts * sizeof *u), *v = malloc(r->npts * sizeof *v), umax = 0;
    CHECK(u && v);
    if (u && v) {
        CHECK(isw_sdof_response(r->acc_g, r->npts, r->dt_s, t, def.zeta, u, v, NULL) == ISW_OK);
        for (size_t i = 0; i < r->npts; i++)
            umax = fabs(u[i]) > umax ? fabs(u[i]) : umax;
        double w = 2 * 3.14159265358979323846 / t;
        CHECK_REL(p_def, w * w * umax, 1e-12);
    }
    double d = 100 * (p_in / p_def - 1);
    CHECK(d > 0.3 && d < 1.0);
    /* 0.2-0.25 s (k = 1): the in-step peak is never below, and at most a few % above */
    enum { NP = 64 };
    double ts[NP], a[NP], b[NP], worst = 0, t_worst = 0;
    int below = 0;
    isw_periods_fill(0.2, 0.25, NP, 1, ts);
    CHECK(isw_psa_record(r, ts, NP, &def, a, NULL) == ISW_OK);
    CHECK(isw_psa_record(r, ts, NP, &in, b, NULL) == ISW_OK);
    for (int j = 0; j < NP; j++) {
        below |= b[j] < a[j] * (1 - 1e-12);
        if (b[j] / a[j] - 1 > worst) {
            worst = b[j] / a[j] - 1;
            t_worst = ts[j];
        }
    }
    CHECK(!below);
    CHECK(worst > 0.03 && worst < 0.05);
    printf("spectrum_fema: RSN1633 MANJIL ABBAR--L, PSA(0.2 s, 5 %%): sub-steps %.5f g, in-step "
           "%.5f g (+%.2f %%); over 0.2-0.25 s in-step is up to +%.2f %% (at %.4f s)\n",
           p_def, p_in, d, 100 * worst, t_worst);
    free(u);
    free(v);
    isw_record_free(r);
    return check_report("spectrum_fema");
}
