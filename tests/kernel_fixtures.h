/* kernel_fixtures.h - inputs shared by the kernel's and the reference's tests: a deterministic,
 * band-limited random "earthquake" and an isolator from its main parameters. Header-only (static
 * functions); include after check.h and isosweep/kernel.h. */
#ifndef ISW_TEST_KERNEL_FIXTURES_H
#define ISW_TEST_KERNEL_FIXTURES_H

#include <math.h>
#include <stdlib.h>

#define PI 3.14159265358979323846

/* A deterministic, band-limited random "earthquake": a sum of sines under an envelope. */
static inline double *quake(size_t n, double dt, unsigned seed, double pga_mps2)
{
    double *a = malloc(n * sizeof *a);
    unsigned long long st = seed * 0x9E3779B97F4A7C15ull + 1;
    double f[12], ph[12], w[12];
    for (int j = 0; j < 12; j++) {
        st = st * 6364136223846793005ull + 1442695040888963407ull;
        f[j] = 0.2 + 4.0 * (double)(st >> 11) / 9007199254740992.0;
        st = st * 6364136223846793005ull + 1442695040888963407ull;
        ph[j] = 2 * PI * (double)(st >> 11) / 9007199254740992.0;
        w[j] = 1.0 / (1.0 + f[j]);
    }
    double peak = 0;
    for (size_t i = 0; i < n; i++) {
        double t = (double)i * dt, T = (double)(n - 1) * dt;
        double env = t < 2 ? t / 2 : (t > 0.6 * T ? exp(-(t - 0.6 * T) / (0.1 * T)) : 1.0);
        double s = 0;
        for (int j = 0; j < 12; j++)
            s += w[j] * sin(2 * PI * f[j] * t + ph[j]);
        a[i] = env * s;
        peak = fabs(a[i]) > peak ? fabs(a[i]) : peak;
    }
    for (size_t i = 0; i < n; i++)
        a[i] *= pga_mps2 / peak;
    return a;
}

static inline isw_iso iso(double k, double c, double h1, double h0, double mu0, double r)
{
    isw_iso p = isw_iso_default();
    p.k_kn_m = k;
    p.c_kns_m = c;
    p.h1_m = h1;
    p.h0_m = h0;
    p.mu0 = mu0;
    p.r_per_m = r;
    return p;
}

/* n isolators over the kernel's corners, 10 levels each (case i / 10): K 100-600, C 0-250,
 * h1 0.5 and 1.0, h0/h1 0-0.4, mu0 0.005-0.1, r 0-0.03, and every seventh case on the variable
 * law (Vd 0.003, h0/h1 0.8); sc[i] = lvl * (1 + i % 10) m/s^2. The batched-fallback and the
 * at-rest tests run these through every path. */
static inline void mixed_cases(isw_iso *ps, double *sc, int n, double lvl)
{
    static const double ks[] = {100, 300, 600}, cs[] = {0, 50, 250}, mus[] = {0.005, 0.02, 0.1};
    for (int i = 0; i < n; i++) {
        int c = i / 10;
        isw_iso p = isw_iso_default();
        p.k_kn_m = ks[c % 3];
        p.c_kns_m = cs[(c / 3) % 3];
        p.h1_m = c % 2 ? 0.5 : 1.0;
        p.h0_m = 0.1 * (c % 5) * p.h1_m;
        p.mu0 = mus[(c / 2) % 3];
        p.r_per_m = 0.01 * (c % 4);
        if (c % 7 == 3) {
            p.law = ISW_LAW_VAR;
            p.vd_per_m = 0.003;
            p.h0_m = 0.8 * p.h1_m;
        }
        ps[i] = p;
        sc[i] = lvl * (double)(1 + i % 10);
    }
}

#endif
