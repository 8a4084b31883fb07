/* test_kernel_f32.c - ISW_METHOD_EVENT32, the event method with its common slip step in
 * single precision (kernel.c, before lanes_to_double):
 *   - every SIMD path gives the same bits (the same float and double operations in the same
 *     order, as for the event method);
 *   - on constant-law cases, including the loose spring h0 = h1 whose F_sh / x cancels near
 *     x = 0, it stays close to the event method's scalar reference: peaks within 2e-4 of
 *     them, the residual within 1e-4 of the peak displacement or of 1 m, whichever is larger
 *     (0.1 mm for peaks up to 1 m, a tenth of MODEL.md's 1 mm; measured 4.6e-5, 0.24 mm on a
 *     5 m peak), the same flags; and it is not the event method's bits (the float step ran);
 *   - a group with a lane of the variable law takes the double step: the event method's bits.
 * The scalar path has no float step: there event32 is the event method. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "isosweep/kernel.h"
#include "kernel_fixtures.h"

enum { NA = ISW_LANES + 44 }; /* a full group of ISW_LANES and a partial one */

/* mixed_cases on the constant law: every fifth case the loose spring, h0 = h1 */
static void const_cases(isw_iso *ps, double *sc, int n, double lvl)
{
    mixed_cases(ps, sc, n, lvl);
    for (int i = 0; i < n; i++) {
        ps[i].law = ISW_LAW_CONST;
        ps[i].vd_per_m = 0.0;
        if ((i / 10) % 5 == 2)
            ps[i].h0_m = ps[i].h1_m;
        else if (ps[i].h0_m > 0.4 * ps[i].h1_m)
            ps[i].h0_m = 0.4 * ps[i].h1_m;
    }
}

static int run(isw_method m, isw_kpath p, const isw_iso *ps, const double *sc, const double *acc,
               size_t n, isw_result *out)
{
    isw_kopts o = isw_kopts_default();
    o.method = m;
    o.path = p;
    return isw_kernel_run(&o, ps, sc, NA, acc, n, 0.01, out, NULL) == ISW_OK;
}

static int same_bits(const isw_result *a, const isw_result *b)
{
    int same = 1;
    for (int i = 0; i < NA; i++)
        same &= memcmp(&a[i], &b[i], sizeof a[i]) == 0;
    return same;
}

int main(void)
{
    size_t n = 3000;
    double *acc = quake(n, 0.01, 11, 1.0);
    static isw_iso ps[NA];
    static double sc[NA];
    static isw_result ref[NA], f32[NA], got[NA];
    const_cases(ps, sc, NA, 9.81 * 0.12);
    CHECK(run(ISW_METHOD_EVENT, ISW_KPATH_SCALAR, ps, sc, acc, n, ref));
    CHECK(isw_method_parse("event32") == ISW_METHOD_EVENT32);
    CHECK(strcmp(isw_method_name(ISW_METHOD_EVENT32), "event32") == 0);

    /* the float step on every SIMD path: the same bits as on the baseline one */
    CHECK(run(ISW_METHOD_EVENT32, ISW_KPATH_GENERIC, ps, sc, acc, n, f32));
    for (int path = ISW_KPATH_AVX2; path <= ISW_KPATH_AVX512; path++) {
        if (!isw_kpath_available((isw_kpath)path)) {
            CHECK_SKIP_CASE("path %s not available on this CPU: not compared",
                            isw_kpath_name((isw_kpath)path));
            continue;
        }
        CHECK(run(ISW_METHOD_EVENT32, (isw_kpath)path, ps, sc, acc, n, got));
        int same = same_bits(f32, got);
        CHECK(same);
        fprintf(stderr, "event32 on %s: %s\n", isw_kpath_name((isw_kpath)path),
                same ? "bit-identical to generic" : "DIFFERS from generic");
    }

    /* ...close to the double reference, and not equal to it */
    double wa = 0, wd = 0, wr = 0;
    int ndiff = 0, nslip = 0, flags_same = 1;
    for (int i = 0; i < NA; i++) {
        const isw_result *r = &ref[i], *f = &f32[i];
        double ea = fabs(f->peak_acc_mps2 - r->peak_acc_mps2) / r->peak_acc_mps2;
        double ed = fabs(f->peak_disp_m - r->peak_disp_m) / fmax(r->peak_disp_m, 1e-3);
        /* (the residual, a small difference of large motions, relative to the peak) */
        double er = fabs(f->residual_m - r->residual_m) / fmax(r->peak_disp_m, 1.0);
        wa = ea > wa ? ea : wa;
        wd = ed > wd ? ed : wd;
        wr = er > wr ? er : wr;
        ndiff += memcmp(r, f, sizeof *r) != 0;
        nslip += r->peak_disp_m > 1e-3;
        flags_same &= r->flags == f->flags;
    }
    fprintf(stderr,
            "event32 against the scalar event method: %d of %d analyses differ (%d slip over 1 "
            "mm); worst peak acceleration %.2g, peak displacement %.2g (relative), residual "
            "%.2g of the peak displacement (or of 1 m)\n",
            ndiff, NA, nslip, wa, wd, wr);
    CHECK(nslip > NA / 2);
    CHECK(ndiff > NA / 4);
    CHECK(wa <= 2e-4);
    CHECK(wd <= 2e-4);
    CHECK(wr <= 1e-4);
    CHECK(flags_same);

    /* a group with the variable law: the double step, the event method's bits */
    mixed_cases(ps, sc, NA, 9.81 * 0.12);
    ps[NA - 1].law = ISW_LAW_VAR; /* (mixed_cases has none in the partial group) */
    ps[NA - 1].vd_per_m = 0.003;
    ps[NA - 1].h0_m = 0.8 * ps[NA - 1].h1_m;
    int var = 0;
    for (int i = 0; i < NA; i++)
        var += ps[i].law == ISW_LAW_VAR;
    CHECK(var > 0);
    isw_kpath best = isw_kpath_resolve(ISW_KPATH_AUTO);
    CHECK(run(ISW_METHOD_EVENT, best, ps, sc, acc, n, ref));
    CHECK(run(ISW_METHOD_EVENT32, best, ps, sc, acc, n, got));
    CHECK(same_bits(ref, got));
    free(acc);
    return check_report("kernel_f32");
}
