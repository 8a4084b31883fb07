/* stochastic.c - the stochastic method of Boore (2003) for the default built-in suite: scenario
 * draws, the point-source Fourier amplitude spectrum, the soft-soil amplification, windowed
 * noise shaped in the frequency domain with FFTW, the zero-phase low-cut and the baseline
 * correction, each record checked before it is accepted. Model and sources in stochastic.h. */
#include "isosweep/stochastic.h"

#include <fftw3.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "isosweep/gmstats.h"
#include "isosweep/synth.h"
#include "isosweep/units.h"

static const double PI = 3.14159265358979323846;

#define T_LEAD_S 3.0 /* quiet lead before the noise window */
#define T_TAIL_S 8.0 /* free tail after it */
#define TAPER0_S 0.5 /* half-cosine taper at the start (the filter's precursor) */
#define TAPER1_S 2.0 /* and at the end */
#define MAX_ATTEMPTS 8
#define NAMP 256 /* site amplification table: log-spaced 0.01-100 Hz */

isw_stoch_opts isw_stoch_opts_default(void)
{
    isw_stoch_opts o = {.count = 20,
                        .seed = 1,
                        .dt_s = 0.01,
                        .m_lo = 6.5,
                        .m_hi = 7.6,
                        .r_lo_km = 10.0,
                        .r_hi_km = 30.0,
                        .stress_bar = 100.0,
                        .kappa_s = 0.065,
                        .q0 = 180.0,
                        .q_eta = 0.45,
                        .beta_kms = 3.5,
                        .rho_gcc = 2.8,
                        .vs30_mps = 255.0,
                        .lowcut_hz = 0.05,
                        .lowcut_order = 4};
    return o;
}

double isw_stoch_m0_dyncm(double mw)
{
    return pow(10.0, 1.5 * mw + 16.05);
}

double isw_stoch_fc_hz(double beta_kms, double stress_bar, double m0_dyncm)
{
    return 4.906e6 * beta_kms * cbrt(stress_bar / m0_dyncm);
}

double isw_stoch_lowcut_gain(double f, double f0, int order)
{
    if (!(f > 0.0)) return 0.0;
    return 1.0 / (1.0 + pow(f0 / f, 2.0 * (double)order));
}

/* ---- site: a soft-soil column over the generic rock profile ---------------------------- */

/* Boore & Joyner (1997) generic rock shear velocity (km/s) at depth z (km), continued at the
 * source velocity 3.5 km/s below 8 km. */
static double rock_beta(double z)
{
    if (z <= 0.001) return 0.245;
    if (z <= 0.03) return 2.206 * pow(z, 0.272);
    if (z <= 0.19) return 3.542 * pow(z, 0.407);
    if (z <= 4.0) return 2.505 * pow(z, 0.199);
    if (z <= 8.0) return 2.927 * pow(z, 0.086);
    return 3.5;
}

/* The soil column: beta = a sqrt(z) (a gradient typical of young soft sediments), at least
 * SOIL_MIN_KMS, until it meets the rock profile (about 0.5 km down for Vs30 255 m/s); below,
 * rock. a is chosen so that the column's Vs30 is the one asked for. */
#define SOIL_MIN_KMS 0.15

static double col_beta(double a, double z)
{
    double s = a * sqrt(z), r = rock_beta(z);
    s = s > SOIL_MIN_KMS ? s : SOIL_MIN_KMS;
    return s < r ? s : r;
}

/* Density (g/cm^3): 1.8 in the soil (beta < 0.3 km/s), then rising linearly from 2.5 at
 * 0.3 km/s to 2.8 at 3.5 km/s (a simplified form of Boore & Joyner's 1997 relation). */
static double col_rho(double beta)
{
    if (beta < 0.3) return 1.8;
    if (beta >= 3.5) return 2.8;
    return 2.5 + 0.3 * (beta - 0.3) / 3.2;
}

/* Travel time (s) from the surface to 30 m through the column with gradient a (closed form
 * while the soil is above the rock, which it is in the top 30 m for the Vs30 of interest). */
static double soil_tt30(double a)
{
    double zb = (SOIL_MIN_KMS / a) * (SOIL_MIN_KMS / a);
    if (zb >= 0.03) return 0.03 / SOIL_MIN_KMS;
    return zb / SOIL_MIN_KMS + 2.0 * (sqrt(0.03) - sqrt(zb)) / a;
}

static double soil_gradient(double vs30_mps)
{
    double lo = 0.1, hi = 100.0, want = 0.03 / (vs30_mps / 1000.0);
    for (int i = 0; i < 200; i++) { /* tt30 decreases with a */
        double mid = 0.5 * (lo + hi);
        if (soil_tt30(mid) > want)
            lo = mid;
        else
            hi = mid;
    }
    return 0.5 * (lo + hi);
}

#define NZ 4000 /* depth grid, log-spaced 1e-5 - 40 km */

/* Quarter-wavelength amplification at each of nf frequencies. */
static void qwl_amp(const isw_stoch_opts *o, const double *f, size_t nf, double *amp)
{
    double a = soil_gradient(o->vs30_mps);
    double zlo = 1e-5, zhi = 40.0, q = log(zhi / zlo) / (double)(NZ - 1);
    double z0 = 0.0, tt = 0.0, mass = 0.0;
    double b0 = col_beta(a, 0.0);
    double r0 = col_rho(b0);
    double zs[NZ], tts[NZ], ms[NZ];
    for (int j = 0; j < NZ; j++) {
        double z = zlo * exp(q * (double)j), b = col_beta(a, z), r = col_rho(b);
        tt += 0.5 * (z - z0) * (1.0 / b0 + 1.0 / b);
        mass += 0.5 * (z - z0) * (r0 + r);
        zs[j] = z;
        tts[j] = tt;
        ms[j] = mass;
        z0 = z;
        b0 = b;
        r0 = r;
    }
    for (size_t k = 0; k < nf; k++) {
        double want = f[k] > 0.0 ? 1.0 / (4.0 * f[k]) : INFINITY;
        if (want >= tts[NZ - 1]) {
            amp[k] = sqrt(o->rho_gcc * o->beta_kms /
                          (ms[NZ - 1] / zs[NZ - 1] * (zs[NZ - 1] / tts[NZ - 1])));
            continue;
        }
        int j = 0;
        while (j + 1 < NZ && tts[j + 1] < want)
            j++;
        double w = tts[j + 1] > tts[j] ? (want - tts[j]) / (tts[j + 1] - tts[j]) : 0.0;
        if (want < tts[0]) {
            j = 0;
            w = 0.0;
        }
        double z = zs[j] + w * (zs[j + 1] - zs[j]);
        double m = ms[j] + w * (ms[j + 1] - ms[j]);
        double bbar = z / want, rbar = m / z;
        amp[k] = sqrt(o->rho_gcc * o->beta_kms / (rbar * bbar));
    }
}

double isw_stoch_site_amp(const isw_stoch_opts *o, double f_hz)
{
    double a;
    qwl_amp(o, &f_hz, 1, &a);
    return a;
}

/* ---- the spectrum ----------------------------------------------------------------------- */

typedef struct scen {
    double m, rjb, r, m0, fc, dur;
} scen;

static scen scenario(const isw_stoch_opts *o, double m, double rjb)
{
    scen s;
    s.m = m;
    s.rjb = rjb;
    double h = pow(10.0, -0.05 + 0.15 * m);
    s.r = sqrt(rjb * rjb + h * h);
    s.m0 = isw_stoch_m0_dyncm(m);
    s.fc = isw_stoch_fc_hz(o->beta_kms, o->stress_bar, s.m0);
    s.dur = 1.0 / s.fc + 0.05 * s.r;
    return s;
}

/* A(f) without the site term (cm/s). */
static double fas_path(const isw_stoch_opts *o, const scen *s, double f)
{
    if (!(f > 0.0)) return 0.0;
    double beta_cms = o->beta_kms * 1e5, r0_cm = 1e5;
    double c = 0.55 * (1.0 / sqrt(2.0)) * 2.0 /
               (4.0 * PI * o->rho_gcc * beta_cms * beta_cms * beta_cms * r0_cm);
    double w = 2.0 * PI * f;
    double src = c * s->m0 * w * w / (1.0 + (f / s->fc) * (f / s->fc));
    double z = s->r <= 40.0 ? 1.0 / s->r : 1.0 / sqrt(40.0 * s->r);
    double q = o->q0 * pow(f, o->q_eta);
    double path = exp(-PI * f * s->r / (q * o->beta_kms));
    return src * z * path * exp(-PI * o->kappa_s * f);
}

double isw_stoch_fas(const isw_stoch_opts *o, double m, double rjb_km, double f_hz)
{
    scen s = scenario(o, m, rjb_km);
    return fas_path(o, &s, f_hz) * isw_stoch_site_amp(o, f_hz);
}

/* ---- FFT workspace ---------------------------------------------------------------------- */

typedef struct work {
    size_t nfft, nbin;
    double *s;
    fftw_complex *spec;
    fftw_plan fwd, inv;
    double amp_f[NAMP], amp_g[NAMP]; /* site table, log-log interpolated */
} work;

static void work_free(work *w)
{
    if (w->fwd) fftw_destroy_plan(w->fwd);
    if (w->inv) fftw_destroy_plan(w->inv);
    fftw_free(w->s);
    fftw_free(w->spec);
}

static isw_status work_init(work *w, size_t nfft, isw_err *err)
{
    memset(w, 0, sizeof *w);
    w->nfft = nfft;
    w->nbin = nfft / 2 + 1;
    w->s = fftw_malloc(nfft * sizeof(double));
    w->spec = fftw_malloc(w->nbin * sizeof(fftw_complex));
    if (!w->s || !w->spec) return isw_err_set(err, ISW_ERR_NOMEM, "stochastic: out of memory");
    /* FFTW_ESTIMATE: the plan does not depend on timing; FFTW_NO_SIMD: the same codelets on
     * every CPU (synth.h) */
    unsigned flags = FFTW_ESTIMATE | FFTW_NO_SIMD;
    w->fwd = fftw_plan_dft_r2c_1d((int)nfft, w->s, w->spec, flags);
    w->inv = fftw_plan_dft_c2r_1d((int)nfft, w->spec, w->s, flags | FFTW_DESTROY_INPUT);
    if (!w->fwd || !w->inv)
        return isw_err_set(err, ISW_ERR_NOMEM, "stochastic: FFTW could not plan size %zu", nfft);
    return ISW_OK;
}

static size_t pow2_at_least(size_t n)
{
    size_t p = 1;
    while (p < n)
        p <<= 1;
    return p;
}

isw_status isw_stoch_lowcut(double *x, size_t n, double dt, double f0, int order, isw_err *err)
{
    if (n < 2 || !(dt > 0.0) || !(f0 > 0.0) || order < 1)
        return isw_err_set(err, ISW_ERR_RANGE, "stochastic: bad low-cut arguments");
    work w;
    isw_status st = work_init(&w, pow2_at_least(2 * n), err);
    if (st == ISW_OK) {
        memcpy(w.s, x, n * sizeof(double));
        memset(w.s + n, 0, (w.nfft - n) * sizeof(double));
        fftw_execute(w.fwd);
        double df = 1.0 / ((double)w.nfft * dt);
        for (size_t k = 0; k < w.nbin; k++) {
            double g = isw_stoch_lowcut_gain((double)k * df, f0, order) / (double)w.nfft;
            w.spec[k][0] *= g;
            w.spec[k][1] *= g;
        }
        fftw_execute(w.inv);
        memcpy(x, w.s, n * sizeof(double));
    }
    work_free(&w);
    return st;
}

/* ---- one record ------------------------------------------------------------------------- */

/* Irwin-Hall: the sum of 12 uniforms minus 6, mean 0, variance 1, no libm (synth.c does the
 * same); the spectrum shaping makes the sum's bounded tails irrelevant. */
static double gauss12(isw_rng *r)
{
    double s = 0.0;
    for (int i = 0; i < 12; i++)
        s += isw_rng_uniform(r);
    return s - 6.0;
}

static double quantize(double x)
{
    return nearbyint(x * 4294967296.0) / 4294967296.0; /* multiples of 2^-32 g */
}

static double site_interp(const work *w, double f)
{
    if (f <= w->amp_f[0]) return w->amp_g[0];
    if (f >= w->amp_f[NAMP - 1]) return w->amp_g[NAMP - 1];
    double q = log(f / w->amp_f[0]) / log(w->amp_f[NAMP - 1] / w->amp_f[0]) * (NAMP - 1);
    size_t j = (size_t)q;
    if (j >= NAMP - 1) j = NAMP - 2;
    double t = q - (double)j;
    return exp((1.0 - t) * log(w->amp_g[j]) + t * log(w->amp_g[j + 1]));
}

static size_t record_npts(const isw_stoch_opts *o, const scen *s)
{
    double len = T_LEAD_S + 2.0 * s->dur + T_TAIL_S;
    size_t n = (size_t)ceil(len / o->dt_s);
    return (n + 255) / 256 * 256;
}

/* Checks a generated record must pass: finite samples, a non-zero peak, the end velocity and
 * displacement zero to 1e-6 of the peaks after rounding, and the strong motion (5-95 % of the
 * Arias intensity) ending before the end taper. Returns NULL or what failed. */
static const char *check_record(const double *x, size_t n, double dt)
{
    double pga = 0.0;
    for (size_t i = 0; i < n; i++) {
        if (!isfinite(x[i])) return "a sample is not finite";
        pga = fabs(x[i]) > pga ? fabs(x[i]) : pga;
    }
    if (!(pga > 0.0)) return "the record is zero";
    double v = 0.0, d = 0.0, pv = 0.0, pd = 0.0;
    for (size_t i = 0; i + 1 < n; i++) {
        d += dt * v + dt * dt * (x[i] / 3.0 + x[i + 1] / 6.0);
        v += 0.5 * dt * (x[i] + x[i + 1]);
        pv = fabs(v) > pv ? fabs(v) : pv;
        pd = fabs(d) > pd ? fabs(d) : pd;
    }
    if (fabs(v) > 1e-6 * pv || fabs(d) > 1e-6 * pd) return "the end velocity or displacement";
    isw_record rec = {.dt_s = dt, .npts = n, .acc_g = (double *)x};
    double t95 = 0.0;
    isw_record_d5_95_s(&rec, NULL, &t95);
    if (t95 > (double)(n - 1) * dt - TAPER1_S) return "the strong motion reaches the end";
    return NULL;
}

/* Record i from stream att: the scenario, the noise, the spectrum, the low-cut, the tapers,
 * the baseline and the rounding. Writes x[0..*npts-1] (capacity w->nfft). */
static void make_record(const isw_stoch_opts *o, work *w, size_t i, unsigned att, scen *sc,
                        size_t *npts, double *x)
{
    isw_rng rng;
    isw_rng_seed(&rng, o->seed ^ (0xD1B54A32D192ED03ULL * (uint64_t)(i + 1)) ^
                           (0x8CB92BA72F3D8DD7ULL * (uint64_t)att) ^ 0xB003B003B003B003ULL);
    double m = o->m_lo + (o->m_hi - o->m_lo) * isw_rng_uniform(&rng);
    double rjb = o->r_lo_km + (o->r_hi_km - o->r_lo_km) * isw_rng_uniform(&rng);
    *sc = scenario(o, m, rjb);
    size_t n = record_npts(o, sc);
    *npts = n;
    double dt = o->dt_s, tw = 2.0 * sc->dur;
    /* Saragoni-Hart window (Boore 2003 eq. 11): eps 0.2, eta 0.05 */
    const double eps = 0.2, eta = 0.05;
    double b = -eps * log(eta) / (1.0 + eps * (log(eps) - 1.0)), c = b / eps;
    double a = pow(exp(1.0) / eps, b);
    double ss = 0.0;
    for (size_t j = 0; j < w->nfft; j++) {
        double t = (double)j * dt - T_LEAD_S, v = 0.0;
        if (t > 0.0 && j < n) {
            double u = t / tw;
            v = a * pow(u, b) * exp(-c * u) * gauss12(&rng);
        }
        w->s[j] = v;
        ss += v * v;
    }
    fftw_execute(w->fwd);
    double df = 1.0 / ((double)w->nfft * dt);
    double norm = 1.0 / (sqrt(ss) * (double)w->nfft * dt * 980.665); /* cm/s^2 -> g */
    w->spec[0][0] = w->spec[0][1] = 0.0;
    for (size_t k = 1; k < w->nbin; k++) {
        double f = (double)k * df;
        double g = fas_path(o, sc, f) * site_interp(w, f) *
                   isw_stoch_lowcut_gain(f, o->lowcut_hz, o->lowcut_order) * norm;
        w->spec[k][0] *= g;
        w->spec[k][1] *= g;
    }
    fftw_execute(w->inv);
    size_t n0 = (size_t)(TAPER0_S / dt), n1 = (size_t)(TAPER1_S / dt);
    for (size_t j = 0; j < n; j++) {
        double tp = 1.0;
        if (j < n0)
            tp = 0.5 * (1.0 - cos(PI * (double)j / (double)n0));
        else if (j + n1 >= n)
            tp = 0.5 * (1.0 - cos(PI * (double)(n - 1 - j) / (double)n1));
        x[j] = w->s[j] * tp;
    }
    isw_gm_baseline(x, n, dt);
    for (size_t j = 0; j < n; j++)
        x[j] = quantize(x[j]);
}

/* The options' ranges, checked before anything is allocated. */
static isw_status check_opts(const isw_stoch_opts *o, isw_err *err)
{
    if (o->count < 1 || o->count > 9999)
        return isw_err_set(err, ISW_ERR_RANGE, "stochastic: count %zu must be in [1, 9999]",
                           o->count);
    if (!(o->dt_s >= 0.001 && o->dt_s <= 0.02) ||
        !(o->m_lo >= 4.0 && o->m_hi >= o->m_lo && o->m_hi <= 8.5) ||
        !(o->r_lo_km >= 0.0 && o->r_hi_km >= o->r_lo_km && o->r_hi_km <= 300.0) ||
        !(o->stress_bar > 0.0) || !(o->kappa_s >= 0.0) || !(o->q0 > 0.0) || !(o->beta_kms > 0.0) ||
        !(o->rho_gcc > 0.0) || !(o->vs30_mps >= 150.0 && o->vs30_mps <= 600.0) ||
        !(o->lowcut_hz > 0.0) || o->lowcut_order < 1 || o->lowcut_order > 8)
        return isw_err_set(err, ISW_ERR_RANGE,
                           "stochastic: bad options (dt 0.001-0.02 s, M 4-8.5, R 0-300 km, "
                           "Vs30 150-600 m/s, positive stress, Q, beta, rho and low-cut)");
    return ISW_OK;
}

/* Record i (name synth-NN, NN width digits) into *rec with its scenario in *ev: from streams
 * 0, 1, ... until one passes check_record (at most MAX_ATTEMPTS). x is scratch of w->nfft. */
static isw_status make_one(const isw_stoch_opts *o, work *w, size_t i, int width, double *x,
                           isw_record **rec, isw_stoch_event *ev, isw_err *err)
{
    scen sc;
    size_t n = 0;
    const char *why = NULL;
    unsigned att = 0;
    for (; att < MAX_ATTEMPTS; att++) {
        make_record(o, w, i, att, &sc, &n, x);
        if (!(why = check_record(x, n, o->dt_s))) break;
    }
    char name[32];
    snprintf(name, sizeof name, "synth-%0*zu", width, i + 1);
    if (why)
        return isw_err_set(err, ISW_ERR_RANGE,
                           "stochastic: %s fails its checks on %d streams "
                           "(last: %s)",
                           name, MAX_ATTEMPTS, why);
    char src[128];
    isw_stoch_source(o, i, src, sizeof src);
    isw_status st = isw_record_create(name, src, o->dt_s, x, n, rec, err);
    if (st != ISW_OK) return st;
    ev->m = sc.m;
    ev->rjb_km = sc.rjb;
    ev->r_km = sc.r;
    ev->m0_dyncm = sc.m0;
    ev->fc_hz = sc.fc;
    ev->dur_s = sc.dur;
    ev->pga_g = isw_record_pga_g(*rec);
    ev->attempt = att;
    return ISW_OK;
}

isw_status isw_stoch_suite(const isw_stoch_opts *o, isw_record ***recs_out,
                           isw_stoch_event **ev_out, isw_err *err)
{
    *recs_out = NULL;
    if (ev_out) *ev_out = NULL;
    isw_status st = check_opts(o, err);
    if (st != ISW_OK) return st;
    /* one FFT size for every record: twice the longest record the ranges allow */
    scen longest = scenario(o, o->m_hi, o->r_hi_km);
    size_t nmax = record_npts(o, &longest);
    work w;
    isw_record **recs = NULL;
    isw_stoch_event *ev = NULL;
    double *x = NULL;
    st = work_init(&w, pow2_at_least(2 * nmax), err);
    if (st == ISW_OK) {
        recs = isw_calloc(o->count, sizeof *recs);
        ev = isw_calloc(o->count, sizeof *ev);
        x = isw_alloc(w.nfft * sizeof *x);
        if (!recs || !ev || !x) st = isw_err_set(err, ISW_ERR_NOMEM, "stochastic: out of memory");
    }
    if (st == ISW_OK) {
        for (int k = 0; k < NAMP; k++)
            w.amp_f[k] = 0.01 * pow(1e4, (double)k / (NAMP - 1));
        qwl_amp(o, w.amp_f, NAMP, w.amp_g);
    }
    int width = o->count >= 1000 ? 4 : o->count >= 100 ? 3 : 2;
    for (size_t i = 0; i < o->count && st == ISW_OK; i++)
        st = make_one(o, &w, i, width, x, &recs[i], &ev[i], err);
    work_free(&w);
    isw_free(x);
    if (st != ISW_OK) {
        isw_synth_free_suite(recs, o->count);
        isw_free(ev);
        return st;
    }
    *recs_out = recs;
    if (ev_out)
        *ev_out = ev;
    else
        isw_free(ev);
    return ISW_OK;
}

void isw_stoch_source(const isw_stoch_opts *o, size_t i, char *buf, size_t n)
{
    if (o->dt_s == 0.01)
        snprintf(buf, n, "synth:model=%s,seed=%llu,count=%zu:%zu", ISW_STOCH_MODEL,
                 (unsigned long long)o->seed, o->count, i);
    else
        snprintf(buf, n, "synth:model=%s,seed=%llu,count=%zu,dt=%.17g:%zu", ISW_STOCH_MODEL,
                 (unsigned long long)o->seed, o->count, o->dt_s, i);
}

isw_status isw_stoch_describe(const isw_stoch_opts *o, const isw_stoch_event *ev, size_t count,
                              char **out, isw_err *err)
{
    size_t cap = 1024 + (ev ? count * 96 : 0), len = 0;
    char *s = isw_alloc(cap);
    if (!s) return isw_err_set(err, ISW_ERR_NOMEM, "stochastic: out of memory");
    int w = snprintf(s, cap,
                     "%s: stochastic method of Boore (2003, Pure Appl. Geophys. 160), Brune "
                     "omega-squared point source; seed %llu, dt %g s; M uniform %g-%g, Rjb "
                     "uniform %g-%g km, R = sqrt(Rjb^2 + h^2) with h = 10^(-0.05 + 0.15 M) km; "
                     "stress %g bar, beta %g km/s, rho %g g/cm^3; spreading 1/R to 40 km, then "
                     "R^-0.5; Q %g f^%g; kappa %g s; site soft soil Vs30 %g m/s "
                     "(quarter-wavelength over Boore-Joyner 1997 generic rock); duration 1/fc + "
                     "0.05 R, Saragoni-Hart window over 2 T; zero-phase low-cut %g Hz order %d "
                     "forward and backward; baseline a - c0 - c1 t\n",
                     ISW_STOCH_MODEL, (unsigned long long)o->seed, o->dt_s, o->m_lo, o->m_hi,
                     o->r_lo_km, o->r_hi_km, o->stress_bar, o->beta_kms, o->rho_gcc, o->q0,
                     o->q_eta, o->kappa_s, o->vs30_mps, o->lowcut_hz, o->lowcut_order);
    len = w > 0 && (size_t)w < cap ? (size_t)w : cap - 1;
    int width = count >= 1000 ? 4 : count >= 100 ? 3 : 2;
    for (size_t i = 0; ev && i < count && len + 1 < cap; i++) {
        w = snprintf(s + len, cap - len,
                     "synth-%0*zu M %.3f Rjb %.2f km R %.2f km fc %.4f Hz T %.2f s\n", width, i + 1,
                     ev[i].m, ev[i].rjb_km, ev[i].r_km, ev[i].fc_hz, ev[i].dur_s);
        if (w < 0) break;
        len += (size_t)w < cap - len ? (size_t)w : cap - len - 1;
    }
    *out = s;
    return ISW_OK;
}
