/* test_kernel_rest.c - lanes at rest for good leave the SIMD group early (retire_at_rest,
 * kernel.c): a stuck lane whose friction holds against every sample still to come, and
 * against a_g = 0 in the tail, is given its final result without further steps, and a group
 * whose lanes have all left stops before the record's end. The shortcut must be exact: every
 * SIMD path gives the scalar reference's bits (which steps every sample), for records where
 * lanes come to rest for good early, where they stick and break away again after a long
 * quiet stretch, and with sub-steps (where the shortcut is off); and it must have been taken
 * (a hook counts retired lanes and groups that stopped early). kernel.c is compiled into
 * the test, as in test_kernel_batch. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static long retired, stopped;
#define RETIRE_HOOK(nrest, any) (retired += (nrest), stopped += !(any))
#include "kernel.c"

#include "check.h"
#include "kernel_fixtures.h"

/* Sine pulses of 1 m/s^2 (period 0.6 s, three cycles) at t0 and, if t1 > 0, at t1, on
 * low-level noise with a non-zero mean (so a stuck lane's margin differs by sign). */
static double *pulse_record(size_t n, double dt, double t0, double t1)
{
    double *a = malloc(n * sizeof *a);
    uint64_t r = 88172645463325252u;
    for (size_t i = 0; i < n; i++) {
        double t = (double)i * dt;
        r ^= r << 13;
        r ^= r >> 7;
        r ^= r << 17;
        double u = (double)(r >> 11) * 0x1p-53;
        a[i] = 0.004 * (u - 0.3);
        if (t >= t0 && t < t0 + 1.8) a[i] += sin(2 * 3.14159265358979 * (t - t0) / 0.6);
        if (t1 > 0 && t >= t1 && t < t1 + 1.8) a[i] += sin(2 * 3.14159265358979 * (t - t1) / 0.6);
    }
    return a;
}

enum { NA = 290 }; /* a full group and a partial one (ISW_LANES 256) */

/* The fixture's mixed cases; the partial group (ISW_LANES 256 lanes in the first) damped, of
 * high friction and the constant law: all of its lanes come to rest early. */
static void cases(isw_iso *ps, double *sc)
{
    mixed_cases(ps, sc, NA, 9.81 * 0.15);
    for (int i = 256; i < NA; i++) {
        ps[i].law = ISW_LAW_CONST;
        ps[i].c_kns_m = 250;
        ps[i].mu0 = 0.1;
    }
}

/* Every available SIMD path against the scalar path, bit for bit; returns the paths compared. */
static int compare(const isw_kopts *base, const isw_iso *ps, const double *sc, const double *acc,
                   size_t n, const char *what)
{
    static isw_result ref[NA], got[NA];
    isw_kopts o = *base;
    o.path = ISW_KPATH_SCALAR;
    CHECK(isw_kernel_run(&o, ps, sc, NA, acc, n, 0.01, ref, NULL) == ISW_OK);
    long events = 0;
    for (int i = 0; i < NA; i++)
        events += ref[i].events;
    CHECK(events > NA);
    int compared = 0;
    for (int path = ISW_KPATH_GENERIC; path <= ISW_KPATH_AVX512; path++) {
        if (!isw_kpath_available((isw_kpath)path)) {
            CHECK_SKIP_CASE("%s, path %s not available on this CPU: not compared", what,
                            isw_kpath_name((isw_kpath)path));
            continue;
        }
        o.path = (isw_kpath)path;
        CHECK(isw_kernel_run(&o, ps, sc, NA, acc, n, 0.01, got, NULL) == ISW_OK);
        int same = 1;
        for (int i = 0; i < NA; i++)
            same &= memcmp(&ref[i], &got[i], sizeof ref[i]) == 0;
        CHECK(same);
        fprintf(stderr, "%s, path %s: %s\n", what, isw_kpath_name((isw_kpath)path),
                same ? "bit-identical to scalar" : "DIFFERS");
        compared++;
    }
    return compared;
}

int main(void)
{
    static isw_iso ps[NA];
    static double sc[NA];
    cases(ps, sc);
    isw_kopts o = isw_kopts_default();
    size_t n = 3000;

    /* One pulse early, then 26 s of weak noise: lanes come to rest for good. */
    double *early = pulse_record(n, 0.01, 1.0, 0.0);
    retired = stopped = 0;
    int k = compare(&o, ps, sc, early, n, "early pulse");
    CHECK(k >= 1);
    CHECK(retired > (long)k * NA / 2);
    CHECK(stopped >= k);
    fprintf(stderr, "early pulse: %ld lanes retired, %ld groups stopped early\n", retired, stopped);

    /* A second pulse after 20 s of quiet: stuck lanes must wait for it, not leave. */
    double *twice = pulse_record(n, 0.01, 1.0, 22.0);
    long late = 0;
    static isw_result ref[NA];
    o.path = ISW_KPATH_SCALAR;
    CHECK(isw_kernel_run(&o, ps, sc, NA, twice, n, 0.01, ref, NULL) == ISW_OK);
    static isw_result one[NA];
    CHECK(isw_kernel_run(&o, ps, sc, NA, early, n, 0.01, one, NULL) == ISW_OK);
    for (int i = 0; i < NA; i++)
        late += ref[i].events > one[i].events;
    CHECK(late > NA / 4); /* the second pulse moves lanes that the first left at rest */
    o = isw_kopts_default();
    retired = 0;
    compare(&o, ps, sc, twice, n, "two pulses");
    fprintf(stderr, "two pulses: %ld lanes retired (after the second), %ld lanes moved again\n",
            retired, late);

    /* The record ends on a plateau (a baseline offset): lanes pushed aside by it stick there,
     * held against the plateau, and slip back in the tail (a_g = 0); they must not leave. */
    double *plateau = pulse_record(n, 0.01, 1.0, 0.0);
    for (size_t i = 1500; i < n; i++)
        plateau[i] += 0.05;
    o = isw_kopts_default();
    o.path = ISW_KPATH_SCALAR;
    CHECK(isw_kernel_run(&o, ps, sc, NA, plateau, n, 0.01, ref, NULL) == ISW_OK);
    long back = 0;
    for (int i = 0; i < NA; i++)
        back += ref[i].t_end_s > 0.01 * (double)(n - 1);
    CHECK(back > NA / 10); /* lanes that moved in the tail */
    compare(&o, ps, sc, plateau, n, "plateau");
    fprintf(stderr, "plateau: %ld lanes moved again in the tail\n", back);

    /* Sub-steps: no shortcut, the same bits. */
    o.substeps = 2;
    retired = 0;
    compare(&o, ps, sc, early, n, "early pulse, 2 sub-steps");
    CHECK(retired == 0);

    free(early);
    free(twice);
    free(plateau);
    return check_report("kernel_rest");
}
