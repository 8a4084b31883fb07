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

#endif
