/* test_kernel_rest.c - lanes at rest for good leave the SIMD group early (retire_at_rest,
 * kernel.c): a stuck lane whose friction holds against every sample still to come, and
 * against a_g = 0 in the tail, is given its final result without further steps, and a group
 * whose lanes have all left stops before the record's end. The shortcut must be exact: every
 * SIMD path gives the scalar reference's bits (which steps every sample), for records where
 * lanes come to rest for good early, where they stick and break away again after a long
 * quiet stretch, and with sub-steps (where the shortcut is off); and it must have been taken
 * (a hook counts retired lanes and groups that stopped early). The same pass parks lanes
 * that stay stuck through the next steps and brings them back when their stay ends: again
 * every SIMD path must give the scalar bits, for the event method, and the group's bits
 * without parking, for event32 (whose float groups have no scalar reference), on a record
 * where parked lanes come back and break away again; and lanes must have been parked and
 * brought back (a second hook counts them). The lanes' order in a group (group_order, which
 * gathers the retired ones at the group's end, past which no a_g is computed) must not change
 * a bit either: both methods against the reverse order. kernel.c is compiled into the test, as
 * in test_kernel_batch, with parking and the reverse order switched by variables. */
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static long retired, stopped, parked, woken, tailwoken, shortened;
static int park_on = 1, order_rev;
#define RETIRE_HOOK(nrest, any) (retired += (nrest), stopped += !(any))
#define PARK_HOOK(npark, nwake) (parked += (npark), woken += (nwake))
#define PARK_TAIL_HOOK(n) (tailwoken += (n))
#define PARK_ON park_on
#define NCHL_HOOK(nchl, nch) (shortened += (nchl) < (nch))
#include <stddef.h>
static void reverse(size_t *idx, int n)
{
    for (int i = 0, j = n - 1; order_rev && i < j; i++, j--) {
        size_t t = idx[i];
        idx[i] = idx[j];
        idx[j] = t;
    }
}
#define GROUP_ORDER_HOOK(idx, n) reverse(idx, n)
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

/* The pulse at 1 s, then in the quiet stretch single-sample spikes of both signs and uneven
 * sizes at every tenth multiple of 32 samples from 8 s on, and a second pulse at 22 s: stuck
 * lanes are parked in the quiet, and a spike (just after a pass, no other in the 256 samples
 * after it) must bring them back to break away at its sample. */
static double *spike_record(size_t n, double dt)
{
    static const double size[] = {0.4, -0.1, 0.25, -0.05, 0.15, -0.3};
    double *a = pulse_record(n, dt, 1.0, 22.0);
    for (size_t q = 0; q < 6; q++)
        a[32 * (25 + 10 * q)] += size[q];
    return a;
}

enum { NA = ISW_LANES + 34 }; /* a full group of ISW_LANES and a partial one */

/* The fixture's mixed cases; the partial group (ISW_LANES lanes in the first) damped, of
 * high friction and the constant law: all of its lanes come to rest early. */
static void cases(isw_iso *ps, double *sc)
{
    mixed_cases(ps, sc, NA, 9.81 * 0.15);
    for (int i = ISW_LANES; i < NA; i++) {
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

/* event32 on every SIMD path with parking against the same path without, bit for bit (the
 * cases with the constant law: event32's float groups). */
static void compare32(const isw_iso *ps0, const double *sc, const double *acc, size_t n,
                      const char *what)
{
    static isw_iso ps[NA];
    static isw_result ref[NA], got[NA];
    for (int i = 0; i < NA; i++) {
        ps[i] = ps0[i];
        ps[i].law = ISW_LAW_CONST;
        ps[i].vd_per_m = 0.0;
    }
    isw_kopts o = isw_kopts_default();
    o.method = ISW_METHOD_EVENT32;
    for (int path = ISW_KPATH_GENERIC; path <= ISW_KPATH_AVX512; path++) {
        if (!isw_kpath_available((isw_kpath)path)) continue; /* (said by compare) */
        o.path = (isw_kpath)path;
        park_on = 0;
        CHECK(isw_kernel_run(&o, ps, sc, NA, acc, n, 0.01, ref, NULL) == ISW_OK);
        park_on = 1;
        parked = woken = 0;
        CHECK(isw_kernel_run(&o, ps, sc, NA, acc, n, 0.01, got, NULL) == ISW_OK);
        int same = 1;
        for (int i = 0; i < NA; i++)
            same &= memcmp(&ref[i], &got[i], sizeof ref[i]) == 0;
        CHECK(same);
        CHECK(parked > NA / 4 && woken > 0);
        fprintf(stderr, "%s, event32 on %s: %s, %ld lanes parked, %ld brought back\n", what,
                isw_kpath_name((isw_kpath)path),
                same ? "parking bit-identical to none" : "parking DIFFERS", parked, woken);
    }
}

/* Both methods on every SIMD path with the group's lanes in group_order's order against the
 * reverse order, bit for bit: a lane's bits do not depend on its place in the group, and the
 * chunks past the last live one (retire_at_rest's nchl; in the reverse order the retired lanes
 * gather at the group's start instead) need no a_g. */
static void compare_order(const isw_iso *ps0, const double *sc, const double *acc, size_t n,
                          const char *what)
{
    static isw_iso ps[NA];
    static isw_result ref[NA], got[NA];
    for (int m = 0; m < 2; m++) {
        for (int i = 0; i < NA; i++) { /* (event32's float groups: the constant law) */
            ps[i] = ps0[i];
            ps[i].law = m ? ISW_LAW_CONST : ps[i].law;
            ps[i].vd_per_m = m ? 0.0 : ps[i].vd_per_m;
        }
        isw_kopts o = isw_kopts_default();
        o.method = m ? ISW_METHOD_EVENT32 : ISW_METHOD_EVENT;
        for (int path = ISW_KPATH_GENERIC; path <= ISW_KPATH_AVX512; path++) {
            if (!isw_kpath_available((isw_kpath)path)) continue; /* (said by compare) */
            o.path = (isw_kpath)path;
            shortened = 0;
            CHECK(isw_kernel_run(&o, ps, sc, NA, acc, n, 0.01, ref, NULL) == ISW_OK);
            long sh = shortened;
            order_rev = 1;
            CHECK(isw_kernel_run(&o, ps, sc, NA, acc, n, 0.01, got, NULL) == ISW_OK);
            order_rev = 0;
            int same = 1;
            for (int i = 0; i < NA; i++)
                same &= memcmp(&ref[i], &got[i], sizeof ref[i]) == 0;
            CHECK(same);
            CHECK(sh > 0); /* (the shortcut was taken in group_order's order) */
            fprintf(stderr, "%s, %s on %s: %s; %ld passes with chunks past the last live one\n",
                    what, m ? "event32" : "event", isw_kpath_name((isw_kpath)path),
                    same ? "reverse order bit-identical" : "reverse order DIFFERS", sh);
        }
    }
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
    compare_order(ps, sc, early, n, "early pulse");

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
    retired = parked = woken = 0;
    k = compare(&o, ps, sc, twice, n, "two pulses");
    /* lanes stuck in the quiet stretch were parked, and came back before the second pulse */
    CHECK(parked > (long)k * NA / 4);
    CHECK(woken > (long)k * NA / 4);
    fprintf(stderr,
            "two pulses: %ld lanes retired (after the second), %ld lanes moved again, %ld lanes "
            "parked, %ld brought back\n",
            retired, late, parked, woken);
    /* ...and without parking, the same bits (the scalar path's) */
    park_on = 0;
    parked = 0;
    compare(&o, ps, sc, twice, n, "two pulses, not parked");
    CHECK(parked == 0);
    park_on = 1;
    compare32(ps, sc, twice, n, "two pulses");

    /* Spikes in the quiet stretch: lanes parked there come back for them. */
    double *spikes = spike_record(n, 0.01);
    parked = woken = 0;
    k = compare(&o, ps, sc, spikes, n, "spikes");
    CHECK(parked > (long)k * NA / 4 && woken > (long)k * NA / 4);
    compare32(ps, sc, spikes, n, "spikes");
    compare_order(ps, sc, spikes, n, "spikes");

    /* The record ends on a plateau (a baseline offset): lanes pushed aside by it stick there,
     * held against the plateau, and slip back in the tail (a_g = 0); they must not leave. Its
     * length a multiple of 32 samples, so that lanes parked by the pass before sample np - 33
     * stay parked to the record's last sample and come back for the tail. */
    size_t np = 3008;
    double *plateau = pulse_record(np, 0.01, 1.0, 0.0);
    for (size_t i = 1500; i < np; i++)
        plateau[i] += 0.05;
    o = isw_kopts_default();
    o.path = ISW_KPATH_SCALAR;
    CHECK(isw_kernel_run(&o, ps, sc, NA, plateau, np, 0.01, ref, NULL) == ISW_OK);
    long back = 0;
    for (int i = 0; i < NA; i++)
        back += ref[i].t_end_s > 0.01 * (double)(np - 1);
    CHECK(back > NA / 10); /* lanes that moved in the tail */
    tailwoken = 0;
    k = compare(&o, ps, sc, plateau, np, "plateau");
    CHECK(tailwoken > (long)k * NA / 10);
    fprintf(stderr, "plateau: %ld lanes moved again in the tail, %ld came back for it\n", back,
            tailwoken);
    compare32(ps, sc, plateau, np, "plateau");

    /* Sub-steps: no shortcut, the same bits. */
    o.substeps = 2;
    retired = parked = 0;
    compare(&o, ps, sc, early, n, "early pulse, 2 sub-steps");
    CHECK(retired == 0 && parked == 0);

    free(early);
    free(twice);
    free(spikes);
    free(plateau);
    return check_report("kernel_rest");
}
