/* synth.c - spectrum-compatible artificial accelerograms (the built-in suite): portable PRNG,
 * envelope, SIMQKE-style frequency-domain correction with FFTW, exact baseline correction.
 * See synth.h for the method and the determinism rules. */
#include "isosweep/synth.h"

#include <fftw3.h>
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "isosweep/progress.h"
#include "isosweep/units.h"

/* ---- PRNG: splitmix64 seeds xoshiro256** (Blackman & Vigna), integer-only, portable ---- */

static uint64_t splitmix64(uint64_t *x)
{
    uint64_t z = (*x += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
}

void isw_rng_seed(isw_rng *r, uint64_t seed)
{
    uint64_t x = seed;
    for (int i = 0; i < 4; i++)
        r->s[i] = splitmix64(&x);
}

static uint64_t rotl(uint64_t x, int k)
{
    return (x << k) | (x >> (64 - k));
}

uint64_t isw_rng_next(isw_rng *r)
{
    uint64_t *s = r->s;
    uint64_t result = rotl(s[1] * 5, 7) * 9;
    uint64_t t = s[1] << 17;
    s[2] ^= s[0];
    s[3] ^= s[1];
    s[1] ^= s[2];
    s[0] ^= s[3];
    s[2] ^= t;
    s[3] = rotl(s[3], 45);
    return result;
}

double isw_rng_uniform(isw_rng *r)
{
    return (double)(isw_rng_next(r) >> 11) * 0x1.0p-53;
}

/* Approximately standard normal without libm: Irwin-Hall sum of 12 uniforms minus 6 (exact
 * mean 0, variance 1; the tails are bounded at +-6, irrelevant once the spectrum is shaped). */
static double gauss12(isw_rng *r)
{
    double s = 0.0;
    for (int i = 0; i < 12; i++)
        s += isw_rng_uniform(r);
    return s - 6.0;
}

/* ---- options and report --------------------------------------------------------------- */

isw_synth_opts isw_synth_opts_default(void)
{
    isw_synth_opts o = {.count = 20,
                        .seed = 1,
                        .dt_s = 0.01,
                        .npts = 4096,
                        .zeta = 0.05,
                        .peak = ISW_PEAK_SUBSTEPS,
                        .band_lo_s = 0.1,
                        .band_hi_s = 6.0,
                        .nper = 100,
                        .long_lo_s = 6.0,
                        .long_hi_s = 10.0,
                        .tol_record = 0.10,
                        .tol_mean = 0.05,
                        .passes = 20,
                        .refine = 6,
                        .lowcut_hz = 0.05,
                        .check_n = 391};
    return o;
}

void isw_synth_report_free(isw_synth_report *r)
{
    if (!r) return;
    isw_free(r->worst_pct);
    isw_free(r->long_worst_pct);
    isw_free(r->dip_pct);
    isw_free(r->pga_g);
    isw_free(r->end_vel_mps);
    isw_free(r->end_disp_m);
    isw_free(r->t_rise_s);
    isw_free(r->t_strong_s);
    isw_free(r->decay_per_s);
    isw_free(r);
}

void isw_synth_free_suite(isw_record **recs, size_t n)
{
    if (!recs) return;
    for (size_t i = 0; i < n; i++)
        isw_record_free(recs[i]);
    isw_free(recs);
}

/* ---- the generator -------------------------------------------------------------------- */

#define CTRL_LO_S 0.05  /* control periods reach down to here (high frequencies follow) */
#define CTRL_HI_S 15.0  /* and up to here; longer periods are tapered out to 0 at 2 x 15 s */
#define LONG_N 30       /* periods of the long band check */
#define MAX_ATTEMPTS 12 /* noise streams tried per record before giving up */
/* Wavelet refinement covers 4 s to the long band's end (10 s): there the frequency-domain
 * correction leaves a +-20 % period-to-period scatter (few cycles of response in a 40 s
 * record), which the wavelets bring to a few %. Below 4 s they would fight the
 * frequency-domain match (neighbouring wavelets nearly collinear), so they stay out. */
#define WAVELET_MIN_S 4.0
#define WAVELET_LAMBDA 0.1 /* Tikhonov weight, relative to the mean |C_ii| */

typedef struct gen {
    const isw_synth_opts *o;
    size_t made;           /* records generated so far, regenerations included (for the progress) */
    const isw_target *tgt; /* borrowed */
    size_t nfft, nbin, nctrl, kband; /* the band grid is ctrl_p[kband .. kband + nper - 1] */
    size_t nlong;                    /* periods of the long band check (0: none) */
    double *s;                       /* [nfft] work signal (fftw_malloc) */
    fftw_complex *spec;              /* [nbin] */
    fftw_plan fwd, inv;
    double *x, *best;    /* [npts] the record, the best pass so far */
    double *env;         /* [npts] initial envelope */
    double *win;         /* [npts] start and end tapers kept after each correction */
    double *phi1, *phi2; /* [npts] baseline correction shapes */
    double *ctrl_p, *ctrl_t, *ctrl_psa, *ctrl_lr; /* [nctrl] */
    size_t *bin_lo;                               /* [nbin] control index below the bin's period */
    double *bin_w;               /* [nbin] weight of bin_lo+1 (log-period interpolation) */
    double *bin_taper;           /* [nbin] 1 inside the control range, tapering to 0 above it */
    double *bin_lc;              /* [nbin] low-cut gain |H|^2 (NULL: no low-cut) */
    size_t nchk;                 /* check periods beyond the matching ones (o->check_n) */
    double *chk_psa;             /* [nchk] PSA of the current record there */
    size_t nb;                   /* the band grid as reported: nper matching + nchk check periods */
    double *band_p, *band_t;     /* [nb] its periods and target */
    double *long_p, *long_t;     /* long band grid and target */
    double *band_psa, *long_psa; /* [count * nb], [count * nlong] final spectra */
    isw_psa_opts psa;
    /* wavelet refinement over control periods kband .. kband + wm - 1 */
    size_t wm, ws;     /* wavelet periods ctrl_p[ws .. ws + wm - 1] */
    double *imp;       /* [wm * npts] displacement at node n after a unit hat at node 1 */
    double *wav;       /* [wm * npts] wavelet shapes of the current iteration */
    size_t *wlo, *whi; /* [wm] support of each wavelet */
    size_t *kpk;       /* [wm] node of each oscillator's peak */
    double *cm;        /* [wm * wm] response of oscillator i at its peak to wavelet j */
    double *nrm;       /* [wm * wm] the regularised normal equations */
    double *dlt, *amp; /* [wm] misfits (displacement units) and wavelet amplitudes */
    double *u;         /* [npts] response history */
} gen;

/* End velocity (trapezoid) and end displacement (exact for piecewise-linear a) from rest. */
static void end_state(const double *a, size_t n, double dt, double *v_end, double *d_end)
{
    double v = 0.0, d = 0.0;
    for (size_t i = 0; i + 1 < n; i++) {
        d += dt * v + dt * dt * (a[i] / 3.0 + a[i + 1] / 6.0);
        v += 0.5 * dt * (a[i] + a[i + 1]);
    }
    *v_end = v;
    *d_end = d;
}

/* x -= c1 phi1 + c2 phi2 with c chosen so that the end velocity and displacement are zero:
 * both are linear in x, so two envelope-shaped low-frequency shapes solve it exactly. */
static void baseline(gen *g)
{
    size_t n = g->o->npts;
    double dt = g->o->dt_s;
    double v1, d1, v2, d2, vx, dx;
    end_state(g->phi1, n, dt, &v1, &d1);
    end_state(g->phi2, n, dt, &v2, &d2);
    end_state(g->x, n, dt, &vx, &dx);
    double det = v1 * d2 - v2 * d1;
    if (det == 0.0) return;
    double c1 = (vx * d2 - v2 * dx) / det, c2 = (v1 * dx - vx * d1) / det;
    for (size_t i = 0; i < n; i++)
        g->x[i] -= c1 * g->phi1[i] + c2 * g->phi2[i];
}

/* The zero-phase low-cut alone (when there is one), on the zero-padded record, then the
 * record's start and end tapers; the caller does the baseline correction. */
static void lowcut(gen *g)
{
    if (!g->bin_lc) return;
    size_t n = g->o->npts;
    memcpy(g->s, g->x, n * sizeof(double));
    memset(g->s + n, 0, (g->nfft - n) * sizeof(double));
    fftw_execute(g->fwd);
    double inv_n = 1.0 / (double)g->nfft;
    for (size_t k = 0; k < g->nbin; k++) {
        double f = g->bin_lc[k] * inv_n;
        g->spec[k][0] *= f;
        g->spec[k][1] *= f;
    }
    fftw_execute(g->inv);
    for (size_t i = 0; i < n; i++)
        g->x[i] = g->s[i] * g->win[i];
}

/* One correction of the record: its Fourier amplitudes (zero-padded to 4x, so the spread of
 * the correction does not wrap around) times target/PSA at their periods and the low-cut's
 * gain, truncated back to the record with its start and end tapers, then the baseline
 * correction. */
static void correct(gen *g)
{
    size_t n = g->o->npts;
    for (size_t j = 0; j < g->nctrl; j++)
        g->ctrl_lr[j] = g->ctrl_psa[j] > 0.0 ? g->ctrl_t[j] / g->ctrl_psa[j] : 1.0;
    memcpy(g->s, g->x, n * sizeof(double));
    memset(g->s + n, 0, (g->nfft - n) * sizeof(double));
    fftw_execute(g->fwd);
    double inv_n = 1.0 / (double)g->nfft;
    g->spec[0][0] = g->spec[0][1] = 0.0; /* no DC */
    for (size_t k = 1; k < g->nbin; k++) {
        size_t lo = g->bin_lo[k];
        double w = g->bin_w[k];
        double r = lo + 1 < g->nctrl ? (1.0 - w) * g->ctrl_lr[lo] + w * g->ctrl_lr[lo + 1]
                                     : g->ctrl_lr[g->nctrl - 1];
        double f = r * g->bin_taper[k] * inv_n;
        if (g->bin_lc) f *= g->bin_lc[k];
        g->spec[k][0] *= f;
        g->spec[k][1] *= f;
    }
    fftw_execute(g->inv);
    for (size_t i = 0; i < n; i++)
        g->x[i] = g->s[i] * g->win[i];
    baseline(g);
}

static double max_dev_pct(const double *psa, const double *tgt, size_t n)
{
    double m = 0.0;
    for (size_t j = 0; j < n; j++) {
        double d = 100.0 * fabs(psa[j] / tgt[j] - 1.0);
        m = d > m ? d : m;
    }
    return m;
}

/* Suite-mean deviations over a grid: max and average, arithmetic mean of the records. */
static void mean_dev(const double *psa, size_t count, size_t n, const double *tgt, double *mx,
                     double *avg)
{
    *mx = 0.0;
    *avg = 0.0;
    for (size_t j = 0; j < n; j++) {
        double s = 0.0;
        for (size_t i = 0; i < count; i++)
            s += psa[i * n + j];
        double d = 100.0 * fabs(s / (double)count / tgt[j] - 1.0);
        *mx = d > *mx ? d : *mx;
        *avg += d / (double)n;
    }
}

static void gen_free(gen *g)
{
    if (g->fwd) fftw_destroy_plan(g->fwd);
    if (g->inv) fftw_destroy_plan(g->inv);
    fftw_free(g->s);
    fftw_free(g->spec);
    isw_free(g->x);
    isw_free(g->best);
    isw_free(g->env);
    isw_free(g->win);
    isw_free(g->phi1);
    isw_free(g->phi2);
    isw_free(g->ctrl_p);
    isw_free(g->ctrl_t);
    isw_free(g->ctrl_psa);
    isw_free(g->ctrl_lr);
    isw_free(g->bin_lo);
    isw_free(g->bin_w);
    isw_free(g->bin_taper);
    isw_free(g->bin_lc);
    isw_free(g->chk_psa);
    isw_free(g->band_p);
    isw_free(g->band_t);
    isw_free(g->long_p);
    isw_free(g->long_t);
    isw_free(g->band_psa);
    isw_free(g->long_psa);
    isw_free(g->imp);
    isw_free(g->wav);
    isw_free(g->wlo);
    isw_free(g->whi);
    isw_free(g->kpk);
    isw_free(g->cm);
    isw_free(g->nrm);
    isw_free(g->dlt);
    isw_free(g->amp);
    isw_free(g->u);
}

/* Target values on a grid. Inside the band (and the long band) the target must be defined;
 * on the control grid outside it (clamp != 0) an undefined value takes the nearest defined
 * one, so the correction has a ratio everywhere. */
static isw_status target_on(const isw_target *tgt, const double *p, size_t n, int clamp,
                            double *out, isw_err *err)
{
    for (size_t j = 0; j < n; j++)
        out[j] = isw_target_sa_g(tgt, p[j]);
    for (size_t j = 0; j < n; j++) {
        if (out[j] > 0.0) continue;
        if (!clamp)
            return isw_err_set(err, ISW_ERR_RANGE, "synth: target %s is undefined or zero at %g s",
                               tgt->name, p[j]);
        size_t best = n;
        for (size_t k = 0; k < n; k++)
            if (isw_target_sa_g(tgt, p[k]) > 0.0 &&
                (best == n || fabs((double)k - (double)j) < fabs((double)best - (double)j)))
                best = k;
        if (best == n)
            return isw_err_set(err, ISW_ERR_RANGE, "synth: target %s is undefined over %g-%g s",
                               tgt->name, p[0], p[n - 1]);
        out[j] = isw_target_sa_g(tgt, p[best]);
    }
    return ISW_OK;
}

/* The FFT and control-grid sizes from the options. Zero padding to 4x the record (a power of
 * two): the correction's spread does not wrap, and the frequency resolution 1/(4 duration)
 * gives 6-10 s periods ~10 bins. The control grid is the band's log grid (step *lq in log
 * period) extended at the same spacing to 0.05-15 s, so every check period is also a control
 * period. */
static isw_status gen_sizes(gen *g, double *lq, isw_err *err)
{
    const isw_synth_opts *o = g->o;
    size_t nfft = 1;
    while (nfft < 4 * o->npts)
        nfft <<= 1;
    g->nfft = nfft;
    g->nbin = nfft / 2 + 1;
    double q = log(o->band_hi_s / o->band_lo_s) / (double)(o->nper - 1);
    size_t klo = o->band_lo_s > CTRL_LO_S ? (size_t)ceil(log(o->band_lo_s / CTRL_LO_S) / q) : 0;
    size_t khi = o->band_hi_s < CTRL_HI_S ? (size_t)ceil(log(CTRL_HI_S / o->band_hi_s) / q) : 0;
    if (klo + khi > 5000)
        return isw_err_set(err, ISW_ERR_RANGE, "synth: band grid too coarse or too fine");
    *lq = q;
    g->kband = klo;
    g->nctrl = klo + o->nper + khi;
    g->nlong = o->long_hi_s > 0.0 ? LONG_N : 0;
    g->nchk = o->check_n;
    g->nb = o->nper + g->nchk;
    return ISW_OK;
}

/* The record-sized and grid-sized buffers (sizes from gen_sizes) and the two FFTW plans. */
static isw_status gen_alloc(gen *g, isw_err *err)
{
    const isw_synth_opts *o = g->o;
    size_t n = o->npts, count = o->count, nc = g->nctrl, nlong = g->nlong, nfft = g->nfft;
    g->s = fftw_malloc(nfft * sizeof(double));
    g->spec = fftw_malloc(g->nbin * sizeof(fftw_complex));
    g->x = isw_alloc(n * sizeof(double));
    g->best = isw_alloc(n * sizeof(double));
    g->env = isw_alloc(n * sizeof(double));
    g->win = isw_alloc(n * sizeof(double));
    g->phi1 = isw_alloc(n * sizeof(double));
    g->phi2 = isw_alloc(n * sizeof(double));
    g->ctrl_p = isw_alloc(nc * sizeof(double));
    g->ctrl_t = isw_alloc(nc * sizeof(double));
    g->ctrl_psa = isw_alloc(nc * sizeof(double));
    g->ctrl_lr = isw_alloc(nc * sizeof(double));
    g->bin_lo = isw_alloc(g->nbin * sizeof(size_t));
    g->bin_w = isw_alloc(g->nbin * sizeof(double));
    g->bin_taper = isw_alloc(g->nbin * sizeof(double));
    g->long_p = isw_alloc((nlong + 1) * sizeof(double));
    g->long_t = isw_alloc((nlong + 1) * sizeof(double));
    g->band_psa = isw_alloc(count * g->nb * sizeof(double));
    g->band_p = isw_alloc(g->nb * sizeof(double));
    g->band_t = isw_alloc(g->nb * sizeof(double));
    g->chk_psa = isw_alloc((g->nchk + 1) * sizeof(double));
    if (o->lowcut_hz > 0.0) g->bin_lc = isw_alloc(g->nbin * sizeof(double));
    g->long_psa = isw_alloc((count * nlong + 1) * sizeof(double));
    if (!g->s || !g->spec || !g->x || !g->best || !g->env || !g->win || !g->phi1 || !g->phi2 ||
        !g->ctrl_p || !g->ctrl_t || !g->ctrl_psa || !g->ctrl_lr || !g->bin_lo || !g->bin_w ||
        !g->bin_taper || !g->long_p || !g->long_t || !g->band_psa || !g->long_psa || !g->band_p ||
        !g->band_t || !g->chk_psa || (o->lowcut_hz > 0.0 && !g->bin_lc))
        return isw_err_set(err, ISW_ERR_NOMEM, "synth: out of memory");
    /* FFTW_ESTIMATE: no timing, so the plan (and its rounding) does not depend on the load;
     * FFTW_NO_SIMD: the same scalar codelets whatever the CPU's vector units. */
    unsigned flags = FFTW_ESTIMATE | FFTW_NO_SIMD;
    g->fwd = fftw_plan_dft_r2c_1d((int)nfft, g->s, g->spec, flags);
    g->inv = fftw_plan_dft_c2r_1d((int)nfft, g->spec, g->s, flags | FFTW_DESTROY_INPUT);
    if (!g->fwd || !g->inv)
        return isw_err_set(err, ISW_ERR_NOMEM, "synth: FFTW could not plan size %zu", nfft);
    return ISW_OK;
}

/* The control, band and long-band periods (lq: the control grid's log step) and the target on
 * each; fails when the target is undefined where it must be matched or checked. */
static isw_status gen_targets(gen *g, double lq, isw_err *err)
{
    const isw_synth_opts *o = g->o;
    const isw_target *tgt = g->tgt;
    size_t nc = g->nctrl, klo = g->kband, nlong = g->nlong;
    for (size_t j = 0; j < nc; j++)
        g->ctrl_p[j] = o->band_lo_s * exp(((double)j - (double)klo) * lq);
    isw_periods_fill(o->band_lo_s, o->band_hi_s, o->nper, 1, g->ctrl_p + klo); /* exact ends */
    isw_status st = target_on(tgt, g->ctrl_p, nc, 1, g->ctrl_t, err);
    if (st == ISW_OK)
        st = target_on(tgt, g->ctrl_p + klo, o->nper, 0, g->ctrl_psa, err); /* a check only */
    /* the band as checked: the matching periods, then the check periods */
    memcpy(g->band_p, g->ctrl_p + klo, o->nper * sizeof(double));
    if (g->nchk) isw_periods_fill(o->band_lo_s, o->band_hi_s, g->nchk, 1, g->band_p + o->nper);
    if (st == ISW_OK) st = target_on(tgt, g->band_p, g->nb, 0, g->band_t, err);
    if (st == ISW_OK && nlong) {
        isw_periods_fill(o->long_lo_s, o->long_hi_s, nlong, 1, g->long_p);
        st = target_on(tgt, g->long_p, nlong, 0, g->long_t, err);
    }
    return st;
}

/* Per FFT bin: the control period below the bin's period and the log-period interpolation
 * weight to the next, the cosine taper beyond the last control period (0 from twice it) and
 * the low-cut's gain, so a correction is one pass over the bins. */
static void gen_bins(gen *g)
{
    const isw_synth_opts *o = g->o;
    size_t nc = g->nctrl;
    double duration = (double)g->nfft * o->dt_s;
    double p0 = g->ctrl_p[0], plast = g->ctrl_p[nc - 1];
    g->bin_lo[0] = 0;
    g->bin_w[0] = 0.0;
    g->bin_taper[0] = 0.0;
    size_t j = 0;
    for (size_t k = g->nbin - 1; k >= 1; k--) { /* increasing period */
        double t = duration / (double)k;
        if (t <= p0) {
            g->bin_lo[k] = 0;
            g->bin_w[k] = 0.0;
        } else if (t >= plast) {
            g->bin_lo[k] = nc - 1;
            g->bin_w[k] = 0.0;
        } else {
            while (j + 2 < nc && g->ctrl_p[j + 1] <= t)
                j++;
            g->bin_lo[k] = j;
            g->bin_w[k] = log(t / g->ctrl_p[j]) / log(g->ctrl_p[j + 1] / g->ctrl_p[j]);
        }
        double taper = 1.0;
        if (t >= 2.0 * plast)
            taper = 0.0;
        else if (t > plast)
            taper = 0.5 * (1.0 + cos(3.14159265358979323846 * (t - plast) / plast));
        g->bin_taper[k] = taper;
        if (g->bin_lc) /* 4th-order Butterworth high-pass, forward and backward */
            g->bin_lc[k] = 1.0 / (1.0 + pow(o->lowcut_hz * duration / (double)k, 8.0));
    }
    if (g->bin_lc) g->bin_lc[0] = 0.0;
}

/* The wavelet periods (control periods from WAVELET_MIN_S to the end of the band or the long
 * band, whichever is longer), the refinement's buffers, and each wavelet oscillator's response
 * to a unit hat at node 1, from which refine builds its matrix. */
static isw_status gen_wavelets(gen *g, isw_err *err)
{
    const isw_synth_opts *o = g->o;
    size_t n = o->npts, nc = g->nctrl;
    double whi_s = o->long_hi_s > o->band_hi_s ? o->long_hi_s : o->band_hi_s;
    size_t ws = g->kband;
    while (ws < nc && g->ctrl_p[ws] < WAVELET_MIN_S)
        ws++;
    size_t wm = 0;
    while (ws + wm < nc && g->ctrl_p[ws + wm] <= whi_s * (1.0 + 1e-12))
        wm++;
    g->wm = wm;
    g->ws = ws;
    g->imp = isw_alloc(wm * n * sizeof(double));
    g->wav = isw_alloc(wm * n * sizeof(double));
    g->wlo = isw_alloc(wm * sizeof(size_t));
    g->whi = isw_alloc(wm * sizeof(size_t));
    g->kpk = isw_alloc(wm * sizeof(size_t));
    g->cm = isw_alloc(wm * wm * sizeof(double));
    g->nrm = isw_alloc(wm * wm * sizeof(double));
    g->dlt = isw_alloc(wm * sizeof(double));
    g->amp = isw_alloc(wm * sizeof(double));
    g->u = isw_alloc(n * sizeof(double));
    if (!g->imp || !g->wav || !g->wlo || !g->whi || !g->kpk || !g->cm || !g->nrm || !g->dlt ||
        !g->amp || !g->u)
        return isw_err_set(err, ISW_ERR_NOMEM, "synth: out of memory");
    double *hat = g->u; /* scratch: a unit hat at node 1 (a full hat over [0, 2 dt]) */
    memset(hat, 0, n * sizeof(double));
    hat[1] = 1.0;
    double *vtmp = g->wav; /* scratch for velocities */
    for (size_t i = 0; i < wm; i++) {
        isw_status st = isw_sdof_response(hat, n, o->dt_s, g->ctrl_p[ws + i], o->zeta,
                                          g->imp + i * n, vtmp, err);
        if (st != ISW_OK) return st;
    }
    return ISW_OK;
}

/* The generator for target tgt and options o (both borrowed, they must outlive g): grids,
 * targets, FFT plans and wavelet responses. On failure g holds what was allocated so far,
 * which gen_free releases. */
static isw_status gen_setup(gen *g, const isw_target *tgt, const isw_synth_opts *o, isw_err *err)
{
    memset(g, 0, sizeof *g);
    g->o = o;
    g->tgt = tgt;
    g->psa = isw_psa_opts_default();
    g->psa.zeta = o->zeta;
    g->psa.peak = o->peak;
    double lq = 0.0;
    isw_status st = gen_sizes(g, &lq, err);
    if (st == ISW_OK) st = gen_alloc(g, err);
    if (st == ISW_OK) st = gen_targets(g, lq, err);
    if (st != ISW_OK) return st;
    gen_bins(g);
    return gen_wavelets(g, err);
}

/* Envelope of the initial noise: quadratic rise to t1, plateau to t2, exp(-c (t - t2))
 * decay. The window kept through the corrections: 0.5 s cosine rise, 2 s cosine end taper,
 * so the record starts and ends at rest. */
static void make_envelope(gen *g, double t1, double t2, double c)
{
    size_t n = g->o->npts;
    double dt = g->o->dt_s, tend = (double)(n - 1) * dt;
    const double pi = 3.14159265358979323846;
    for (size_t i = 0; i < n; i++) {
        double t = (double)i * dt, e, w = 1.0;
        if (t < t1)
            e = (t / t1) * (t / t1);
        else if (t <= t2)
            e = 1.0;
        else
            e = exp(-c * (t - t2));
        if (t < 0.5) w = 0.5 * (1.0 - cos(pi * t / 0.5));
        if (t > tend - 2.0) w *= 0.5 * (1.0 - cos(pi * (tend - t) / 2.0));
        g->env[i] = e * w;
        g->win[i] = w;
        g->phi1[i] = e * w;
        g->phi2[i] = e * w * t / tend;
    }
}

static double quantize(double x)
{
    /* multiples of 2^-32 g: exact scaling by powers of two, then round to nearest */
    return nearbyint(x * 4294967296.0) / 4294967296.0;
}

/* Solve the wm x wm system a x = b in place (Gaussian elimination, partial pivoting); b holds x
 * on return. Returns -1 if singular. */
static int solve(double *a, double *b, size_t n)
{
    for (size_t c = 0; c < n; c++) {
        size_t piv = c;
        for (size_t r = c + 1; r < n; r++)
            if (fabs(a[r * n + c]) > fabs(a[piv * n + c])) piv = r;
        if (a[piv * n + c] == 0.0) return -1;
        if (piv != c) {
            for (size_t k = 0; k < n; k++) {
                double t = a[c * n + k];
                a[c * n + k] = a[piv * n + k];
                a[piv * n + k] = t;
            }
            double t = b[c];
            b[c] = b[piv];
            b[piv] = t;
        }
        for (size_t r = c + 1; r < n; r++) {
            double f = a[r * n + c] / a[c * n + c];
            if (f == 0.0) continue;
            for (size_t k = c; k < n; k++)
                a[r * n + k] -= f * a[c * n + k];
            b[r] -= f * b[c];
        }
    }
    for (size_t c = n; c-- > 0;) {
        double s = b[c];
        for (size_t k = c + 1; k < n; k++)
            s -= a[c * n + k] * b[k];
        b[c] = s / a[c * n + c];
    }
    return 0;
}

/* For each wavelet i: the peak node of its oscillator's response to g->x (g->kpk), the misfit
 * there against the target (g->dlt, displacement units) and the wavelet's shape and support
 * (g->wav, g->wlo, g->whi), centred dtj before the peak so that oscillator i itself peaks at
 * that node. */
static isw_status place_wavelets(gen *g, isw_err *err)
{
    const isw_synth_opts *o = g->o;
    size_t n = o->npts, wm = g->wm, kb = g->ws;
    double dt = o->dt_s, zeta = o->zeta;
    const double pi = 3.14159265358979323846;
    double *vtmp = g->s; /* scratch: nfft >= npts */
    for (size_t i = 0; i < wm; i++) {
        double t = g->ctrl_p[kb + i], w = 2.0 * pi / t;
        isw_status st = isw_sdof_response(g->x, n, dt, t, zeta, g->u, vtmp, err);
        if (st != ISW_OK) return st;
        size_t k = 0;
        double um = 0.0;
        for (size_t q = 0; q < n; q++)
            if (fabs(g->u[q]) > um) {
                um = fabs(g->u[q]);
                k = q;
            }
        g->kpk[i] = k;
        /* misfit against the continuous peak (Hermite PSA from the last evaluation) */
        double psa = g->ctrl_psa[kb + i];
        double sgn = g->u[k] >= 0.0 ? 1.0 : -1.0;
        g->dlt[i] = sgn * (g->ctrl_t[kb + i] - psa) / (w * w);
        /* the wavelet, centred dtj before the peak so that oscillator i itself peaks at t_i */
        double f = 1.0 / t, sq = sqrt(1.0 - zeta * zeta), wp = w * sq;
        double gam = 1.178 * pow(f, -0.93);
        double dtj = atan(sq / zeta) / wp;
        double tc = (double)k * dt - dtj;
        double span = 4.0 * gam;
        double lo = (tc - span) / dt, hi = (tc + span) / dt;
        size_t ilo = lo <= 0.0 ? 0 : (size_t)lo;
        size_t ihi = hi >= (double)(n - 1) ? n - 1 : (size_t)hi;
        if (ihi < ilo) ihi = ilo;
        g->wlo[i] = ilo;
        g->whi[i] = ihi;
        double *wv = g->wav + i * n;
        for (size_t q = ilo; q <= ihi; q++) {
            double tt = (double)q * dt - tc;
            wv[q] = cos(wp * tt) * exp(-(tt / gam) * (tt / gam)) * g->win[q];
        }
    }
    return ISW_OK;
}

/* The wavelet amplitudes' system from the placed wavelets: C (g->cm), then the regularised
 * normal equations, matrix into g->nrm and right-hand side C' d into g->amp, for solve. */
static void wavelet_system(gen *g)
{
    size_t n = g->o->npts, wm = g->wm;
    /* C_ij = sum_q imp_i(k_i - q) wav_j(q), q <= k_i (the response is causal) */
    for (size_t i = 0; i < wm; i++) {
        const double *h = g->imp + i * n;
        size_t ki = g->kpk[i];
        for (size_t j = 0; j < wm; j++) {
            const double *wv = g->wav + j * n;
            size_t qhi = g->whi[j] < ki ? g->whi[j] : ki;
            double sum = 0.0;
            /* node 0 is a half hat, and zero anyway (the start taper): q >= 1 keeps
             * ki - q + 1 <= npts - 1 */
            for (size_t q = g->wlo[j] > 0 ? g->wlo[j] : 1; q <= qhi; q++)
                sum += h[ki - q + 1] * wv[q]; /* hat at node q seen at node ki */
            g->cm[i * wm + j] = sum;
        }
    }
    /* Neighbouring wavelets are nearly collinear: Tikhonov-regularised normal equations
     * (C'C + lambda^2 I) b = C' d, lambda a fraction of the typical diagonal |C_ii|. */
    double diag = 0.0;
    for (size_t i = 0; i < wm; i++)
        diag += fabs(g->cm[i * wm + i]) / (double)wm;
    double lam2 = WAVELET_LAMBDA * diag;
    lam2 *= lam2;
    double *A = g->nrm;
    for (size_t i = 0; i < wm; i++) {
        double r = 0.0;
        for (size_t k = 0; k < wm; k++)
            r += g->cm[k * wm + i] * g->dlt[k];
        g->amp[i] = r;
        for (size_t j = 0; j < wm; j++) {
            double sum = 0.0;
            for (size_t k = 0; k < wm; k++)
                sum += g->cm[k * wm + i] * g->cm[k * wm + j];
            A[i * wm + j] = sum + (i == j ? lam2 : 0.0);
        }
    }
}

/* Time-domain refinement (Al Atik & Abrahamson 2010, improved tapered cosine wavelets): for
 * each wavelet period, the oscillator's peak time t_i; a wavelet per period placed so that
 * its own oscillator peaks at t_i; the amplitudes solve C b = target - peak at those times
 * (C_ij: response of oscillator i at t_i to wavelet j, from its impulse response). Fixes
 * the period-to-period scatter that a frequency-domain correction cannot reach. */
static isw_status refine(gen *g, isw_err *err)
{
    size_t n = g->o->npts, wm = g->wm;
    isw_status st = place_wavelets(g, err);
    if (st != ISW_OK) return st;
    wavelet_system(g);
    if (solve(g->nrm, g->amp, wm) != 0) return ISW_OK; /* degenerate: leave the record as it is */
    for (size_t j = 0; j < wm; j++) {
        const double *wv = g->wav + j * n;
        double a = g->amp[j];
        if (!isfinite(a)) return ISW_OK;
        for (size_t q = g->wlo[j]; q <= g->whi[j]; q++)
            g->x[q] += a * wv[q];
    }
    lowcut(g);
    baseline(g);
    return ISW_OK;
}

/* The deviation d (%) found on the check grid, raised where the record's spectrum dips
 * between check periods (reported, not enforced: see synth.h). PSA(T) is a maximum over time
 * of response peaks that each vary smoothly with T: its maxima are smooth (a 1 % grid sees
 * them to about 0.1 %), but where two peaks trade places it has a V-shaped minimum that can
 * fall several per cent below both neighbouring grid points. So at each local minimum of
 * PSA/target below 1, and each maximum above 1, that could exceed d (its distance beyond the
 * grid point is at most the larger step to a neighbour), a golden-section search over the two
 * neighbouring intervals (log period, DIP_ITERS steps) finds the extreme. psa holds the PSA at
 * the check periods. */
#define DIP_ITERS 12
static isw_status dip_dev(gen *g, const double *psa, double d, double *out, isw_err *err)
{
    const isw_synth_opts *o = g->o;
    const double *p = g->band_p + o->nper, *t = g->band_t + o->nper;
    const double gr = 0.61803398874989484820;
    for (size_t k = 1; k + 1 < g->nchk; k++) {
        double r0 = psa[k - 1] / t[k - 1], r = psa[k] / t[k], r1 = psa[k + 1] / t[k + 1];
        /* sgn 1: a minimum below the target; -1: a maximum above it (smooth, a small gain) */
        double sgn = r < 1.0 && r <= r0 && r <= r1   ? 1.0
                     : r > 1.0 && r >= r0 && r >= r1 ? -1.0
                                                     : 0.0;
        if (sgn == 0.0) continue;
        double rise = fabs(r0 - r) > fabs(r1 - r) ? fabs(r0 - r) : fabs(r1 - r);
        if (!(100.0 * (fabs(r - 1.0) + rise) > d)) continue;
        /* golden-section search for the minimum of sgn * PSA/target over [T(k-1), T(k+1)] */
        double a = log(p[k - 1]), b = log(p[k + 1]), best = sgn * r;
        double x1 = b - gr * (b - a), x2 = a + gr * (b - a), f1 = NAN, f2 = NAN;
        for (int it = 0; it < DIP_ITERS; it++) {
            for (int side = 0; side < 2; side++) { /* the point(s) not yet evaluated */
                double *f = side ? &f2 : &f1, x = side ? x2 : x1;
                if (!isnan(*f)) continue;
                double tt = exp(x), v;
                isw_status st = isw_psa_compute(g->x, o->npts, o->dt_s, &tt, 1, &g->psa, &v, err);
                if (st != ISW_OK) return st;
                *f = sgn * v / isw_target_sa_g(g->tgt, tt);
                best = *f < best ? *f : best;
            }
            if (f1 <= f2) { /* the extreme is in [a, x2] */
                b = x2;
                x2 = x1;
                f2 = f1;
                x1 = b - gr * (b - a);
                f1 = NAN;
            } else {
                a = x1;
                x1 = x2;
                f1 = f2;
                x2 = a + gr * (b - a);
                f2 = NAN;
            }
        }
        double dd = 100.0 * fabs(sgn * best - 1.0);
        d = dd > d ? dd : d;
    }
    *out = d;
    return ISW_OK;
}

/* The worst deviation (%) of the record g->x over the band, from g->ctrl_psa (computed by the
 * caller for g->x) at the matching periods and, unless that alone already reaches bound (then
 * the record cannot be chosen, and the value returned is a lower bound), from the check
 * periods as well. */
static isw_status band_dev(gen *g, double bound, double *dev, isw_err *err)
{
    const isw_synth_opts *o = g->o;
    double d = max_dev_pct(g->ctrl_psa + g->kband, g->ctrl_t + g->kband, o->nper);
    if (g->nchk && d < bound) {
        isw_status st = isw_psa_compute(g->x, o->npts, o->dt_s, g->band_p + o->nper, g->nchk,
                                        &g->psa, g->chk_psa, err);
        if (st != ISW_OK) return st;
        double dc = max_dev_pct(g->chk_psa, g->band_t + o->nper, g->nchk);
        d = dc > d ? dc : d;
    }
    *dev = d;
    return ISW_OK;
}

/* One record from one noise stream: passes of PSA + correction; the pass with the smallest
 * worst deviation over the band is kept in g->best. Returns that deviation (%). */
static isw_status gen_record(gen *g, isw_rng *rng, double *t1, double *strong, double *c,
                             double *best_pct, isw_err *err)
{
    const isw_synth_opts *o = g->o;
    double duration = (double)(o->npts - 1) * o->dt_s;
    /* durations varied a little per record (MODEL.md leaves them open) */
    *t1 = 1.5 + 1.0 * isw_rng_uniform(rng);
    *strong = 10.0 + 5.0 * isw_rng_uniform(rng);
    *c = 0.16 + 0.08 * isw_rng_uniform(rng);
    if (*t1 + *strong > 0.6 * duration) *strong = 0.6 * duration - *t1;
    make_envelope(g, *t1, *t1 + *strong, *c);
    for (size_t k = 0; k < o->npts; k++)
        g->x[k] = g->env[k] * gauss12(rng);
    lowcut(g);
    baseline(g);
    *best_pct = INFINITY;
    for (unsigned p = 0; p < o->passes; p++) {
        isw_status st =
            isw_psa_compute(g->x, o->npts, o->dt_s, g->ctrl_p, g->nctrl, &g->psa, g->ctrl_psa, err);
        if (st != ISW_OK) return st;
        double dev;
        st = band_dev(g, *best_pct, &dev, err);
        if (st != ISW_OK) return st;
        if (dev < *best_pct) {
            *best_pct = dev;
            memcpy(g->best, g->x, o->npts * sizeof(double));
        }
        if (p + 1 < o->passes) correct(g);
    }
    /* Then wavelet refinement from the best frequency-domain record. An iterate replaces the
     * best if it improves the worst deviation over band and long band together without
     * pushing the band outside its tolerance (or beyond the best band deviation so far). */
    memcpy(g->x, g->best, o->npts * sizeof(double));
    size_t l0 = g->kband + o->nper, nl = g->ws + g->wm > l0 ? g->ws + g->wm - l0 : 0;
    double best_comb = INFINITY;
    for (unsigned r = 0; r <= o->refine && g->wm > 0; r++) {
        isw_status st =
            isw_psa_compute(g->x, o->npts, o->dt_s, g->ctrl_p, g->nctrl, &g->psa, g->ctrl_psa, err);
        if (st != ISW_OK) return st;
        double ldev = nl ? max_dev_pct(g->ctrl_psa + l0, g->ctrl_t + l0, nl) : 0.0;
        double dev;
        /* an iterate whose long band alone is no better cannot be chosen */
        st = band_dev(g, r == 0 ? INFINITY : ldev < best_comb ? best_comb : 0.0, &dev, err);
        if (st != ISW_OK) return st;
        double comb = dev > ldev ? dev : ldev;
        if (r == 0) {
            best_comb = comb;
        } else if (comb < best_comb && (dev <= 100.0 * o->tol_record || dev <= *best_pct)) {
            best_comb = comb;
            *best_pct = dev;
            memcpy(g->best, g->x, o->npts * sizeof(double));
        }
        if (r < o->refine) {
            st = refine(g, err);
            if (st != ISW_OK) return st;
        }
    }
    return ISW_OK;
}

/* Record i (name synth-NN) from noise streams att0, att0 + 1, ... until one meets the band
 * tolerance (at most MAX_ATTEMPTS); replaces *slot, fills its row of the final spectra and
 * its report entries. *att_used is the stream used. */
static isw_status make_one(gen *g, size_t i, unsigned att0, unsigned *att_used, int width,
                           isw_record **slot, isw_synth_report *rep, isw_err *err)
{
    const isw_synth_opts *o = g->o;
    size_t nlong = g->nlong;
    double t1 = 0, strong = 0, c = 0, dev = INFINITY;
    unsigned att = att0;
    for (; att < att0 + MAX_ATTEMPTS; att++) {
        /* an independent stream per record and attempt: the seed and both numbers, mixed;
         * a stream whose record does not converge into the band is replaced by the next */
        isw_rng rng;
        isw_rng_seed(&rng, o->seed ^ (0xD1B54A32D192ED03ULL * (uint64_t)(i + 1)) ^
                               (0x8CB92BA72F3D8DD7ULL * (uint64_t)att));
        isw_status st = gen_record(g, &rng, &t1, &strong, &c, &dev, err);
        if (st != ISW_OK) return st;
        if (dev <= 100.0 * o->tol_record) break;
    }
    *att_used = att < att0 + MAX_ATTEMPTS ? att : att - 1;
    for (size_t k = 0; k < o->npts; k++)
        g->x[k] = quantize(g->best[k]);
    char name[32];
    snprintf(name, sizeof name, "synth-%0*zu", width, i + 1);
    isw_record_free(*slot);
    *slot = NULL;
    isw_status st =
        isw_record_create(name, "isosweep records synth", o->dt_s, g->x, o->npts, slot, err);
    if (st != ISW_OK) return st;
    if (++g->made <= o->count) /* (regenerations for the suite mean come after the count) */
        isw_progress_report("matching records to the target", (double)g->made, (double)o->count);
    double *bp = g->band_psa + i * g->nb;
    st = isw_psa_compute(g->x, o->npts, o->dt_s, g->band_p, g->nb, &g->psa, bp, err);
    if (st == ISW_OK && nlong)
        st = isw_psa_compute(g->x, o->npts, o->dt_s, g->long_p, nlong, &g->psa,
                             g->long_psa + i * nlong, err);
    if (st != ISW_OK) return st;
    rep->worst_pct[i] = max_dev_pct(bp, g->band_t, g->nb);
    rep->dip_pct[i] = rep->worst_pct[i];
    if (g->nchk) {
        st = dip_dev(g, bp + o->nper, rep->worst_pct[i], &rep->dip_pct[i], err);
        if (st != ISW_OK) return st;
    }
    rep->long_worst_pct[i] = nlong ? max_dev_pct(g->long_psa + i * nlong, g->long_t, nlong) : NAN;
    rep->pga_g[i] = isw_record_pga_g(*slot);
    double ve, de;
    end_state(g->x, o->npts, o->dt_s, &ve, &de);
    rep->end_vel_mps[i] = ve * ISW_G_MPS2;
    rep->end_disp_m[i] = de * ISW_G_MPS2;
    rep->t_rise_s[i] = t1;
    rep->t_strong_s[i] = strong;
    rep->decay_per_s[i] = c;
    return ISW_OK;
}

/* The options' ranges, checked before anything is allocated. */
static isw_status check_opts(const isw_synth_opts *o, isw_err *err)
{
    if (o->count < 1 || o->count > 9999)
        return isw_err_set(err, ISW_ERR_RANGE, "synth: count %zu must be in [1, 9999]", o->count);
    if (!(o->dt_s > 0.0 && o->dt_s <= 0.05) || o->npts < 256 || o->npts > ((size_t)1 << 22))
        return isw_err_set(err, ISW_ERR_RANGE,
                           "synth: need 0 < dt <= 0.05 s (got %g) and 256 to 2^22 samples (got "
                           "%zu)",
                           o->dt_s, o->npts);
    if (!(o->zeta > 0.0 && o->zeta < 1.0) || o->nper < 2 || o->nper > 10000 ||
        !(o->band_lo_s > 0.0 && o->band_hi_s > o->band_lo_s) ||
        (o->long_hi_s > 0.0 && !(o->long_lo_s > 0.0 && o->long_hi_s > o->long_lo_s)) ||
        o->passes < 1 || o->passes > 1000)
        return isw_err_set(err, ISW_ERR_RANGE, "synth: bad damping, band or pass count");
    if (!(o->lowcut_hz >= 0.0 && o->lowcut_hz <= 1.0 / o->band_hi_s))
        return isw_err_set(err, ISW_ERR_RANGE,
                           "synth: low-cut %g Hz must be in [0, %g] Hz (0: none; at most the "
                           "band's longest period's frequency)",
                           o->lowcut_hz, 1.0 / o->band_hi_s);
    if (o->check_n == 1 || o->check_n > 100000)
        return isw_err_set(err, ISW_ERR_RANGE,
                           "synth: %zu check periods: give 0 (none) or 2 to 100000", o->check_n);
    double duration = (double)(o->npts - 1) * o->dt_s;
    if (duration < 20.0)
        return isw_err_set(err, ISW_ERR_RANGE, "synth: records of %g s are too short (>= 20 s)",
                           duration);
    return ISW_OK;
}

/* A report for count records with every per-record array allocated; NULL when out of memory. */
static isw_synth_report *report_new(size_t count)
{
    isw_synth_report *rep = isw_calloc(1, sizeof *rep);
    if (!rep) return NULL;
    rep->count = count;
    rep->worst_pct = isw_alloc(count * sizeof(double));
    rep->long_worst_pct = isw_alloc(count * sizeof(double));
    rep->dip_pct = isw_alloc(count * sizeof(double));
    rep->pga_g = isw_alloc(count * sizeof(double));
    rep->end_vel_mps = isw_alloc(count * sizeof(double));
    rep->end_disp_m = isw_alloc(count * sizeof(double));
    rep->t_rise_s = isw_alloc(count * sizeof(double));
    rep->t_strong_s = isw_alloc(count * sizeof(double));
    rep->decay_per_s = isw_alloc(count * sizeof(double));
    if (!rep->worst_pct || !rep->long_worst_pct || !rep->dip_pct || !rep->pga_g ||
        !rep->end_vel_mps || !rep->end_disp_m || !rep->t_rise_s || !rep->t_strong_s ||
        !rep->decay_per_s) {
        isw_synth_report_free(rep);
        return NULL;
    }
    return rep;
}

/* The suite mean: while it is outside its tolerance (at most 2 x count times), the record that
 * pushes hardest in the direction of the mean's worst deviation is regenerated from its next
 * stream (att[i]: the stream record i was made from). */
static isw_status fit_mean(gen *g, unsigned *att, int width, isw_record **recs,
                           isw_synth_report *rep, isw_err *err)
{
    const isw_synth_opts *o = g->o;
    for (size_t k = 0; k < 2 * o->count; k++) {
        size_t jw = 0;
        double worst = 0.0, sgn = 1.0;
        for (size_t j = 0; j < g->nb; j++) {
            double m = 0.0;
            for (size_t i = 0; i < o->count; i++)
                m += g->band_psa[i * g->nb + j];
            double d = m / (double)o->count / g->band_t[j] - 1.0;
            if (fabs(d) > worst) {
                worst = fabs(d);
                jw = j;
                sgn = d >= 0.0 ? 1.0 : -1.0;
            }
        }
        if (worst <= o->tol_mean || o->count == 1) break;
        size_t iw = 0;
        double push = -INFINITY;
        for (size_t i = 0; i < o->count; i++) {
            double q = sgn * (g->band_psa[i * g->nb + jw] / g->band_t[jw] - 1.0);
            if (q > push) {
                push = q;
                iw = i;
            }
        }
        isw_status st = make_one(g, iw, att[iw] + 1, &att[iw], width, &recs[iw], rep, err);
        if (st != ISW_OK) return st;
    }
    return ISW_OK;
}

/* The suite's summary entries of rep, from its per-record entries and the final spectra. */
static void summarize(const gen *g, isw_synth_report *rep)
{
    const isw_synth_opts *o = g->o;
    size_t nlong = g->nlong;
    rep->record_worst_pct = 0.0;
    rep->record_dip_pct = 0.0;
    rep->long_record_worst_pct = nlong ? 0.0 : NAN;
    for (size_t i = 0; i < o->count; i++) {
        double w = rep->worst_pct[i];
        rep->record_worst_pct = w > rep->record_worst_pct ? w : rep->record_worst_pct;
        if (rep->dip_pct[i] > rep->record_dip_pct) rep->record_dip_pct = rep->dip_pct[i];
        if (nlong) {
            double l = rep->long_worst_pct[i];
            rep->long_record_worst_pct =
                l > rep->long_record_worst_pct ? l : rep->long_record_worst_pct;
        }
    }
    mean_dev(g->band_psa, o->count, g->nb, g->band_t, &rep->mean_worst_pct, &rep->mean_avg_pct);
    if (nlong)
        mean_dev(g->long_psa, o->count, nlong, g->long_t, &rep->long_mean_worst_pct,
                 &rep->long_mean_avg_pct);
    else
        rep->long_mean_worst_pct = rep->long_mean_avg_pct = NAN;
}

/* The suite fails when a record is outside the band tolerance (the first one is named) or,
 * failing that, when the suite mean is outside its own. */
static isw_status check_tol(const isw_synth_opts *o, isw_record *const *recs,
                            const isw_synth_report *rep, isw_err *err)
{
    for (size_t i = 0; i < o->count; i++)
        if (rep->worst_pct[i] > 100.0 * o->tol_record)
            return isw_err_set(err, ISW_ERR_RANGE,
                               "synth: %s deviates %.1f %% from the target over %g-%g s "
                               "(tolerance %g %%) after %u passes",
                               recs[i]->name, rep->worst_pct[i], o->band_lo_s, o->band_hi_s,
                               100.0 * o->tol_record, o->passes);
    if (rep->mean_worst_pct > 100.0 * o->tol_mean)
        return isw_err_set(
            err, ISW_ERR_RANGE,
            "synth: the suite mean deviates %.1f %% from the target (tolerance %g %%)",
            rep->mean_worst_pct, 100.0 * o->tol_mean);
    return ISW_OK;
}

isw_status isw_synth_suite(const isw_target *tgt, const isw_synth_opts *opts,
                           isw_record ***recs_out, isw_synth_report **rep_out, isw_err *err)
{
    *recs_out = NULL;
    if (rep_out) *rep_out = NULL;
    const isw_synth_opts *o = opts;
    isw_status st = check_opts(o, err);
    if (st != ISW_OK) return st;

    gen g;
    isw_record **recs = NULL;
    isw_synth_report *rep = NULL;
    unsigned *att = NULL;
    st = gen_setup(&g, tgt, o, err);
    if (st != ISW_OK) goto done;
    recs = isw_calloc(o->count, sizeof *recs);
    rep = report_new(o->count);
    att = isw_calloc(o->count, sizeof *att);
    if (!recs || !rep || !att) {
        st = isw_err_set(err, ISW_ERR_NOMEM, "synth: out of memory");
        goto done;
    }
    int width = o->count >= 1000 ? 4 : o->count >= 100 ? 3 : 2;
    for (size_t i = 0; i < o->count && st == ISW_OK; i++)
        st = make_one(&g, i, 0, &att[i], width, &recs[i], rep, err);
    if (st == ISW_OK) st = fit_mean(&g, att, width, recs, rep, err);
    if (st == ISW_OK) {
        summarize(&g, rep);
        st = check_tol(o, recs, rep, err);
    }
done:
    isw_free(att);
    gen_free(&g);
    if (st == ISW_OK) {
        *recs_out = recs;
        recs = NULL;
        if (rep_out) {
            *rep_out = rep;
            rep = NULL;
        }
    }
    isw_synth_free_suite(recs, o->count);
    isw_synth_report_free(rep);
    return st;
}
