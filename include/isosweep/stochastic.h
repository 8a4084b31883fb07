/* stochastic.h - the default built-in record suite: the stochastic method of Boore (2003,
 * "Simulation of ground motion using the stochastic method", Pure and Applied Geophysics 160,
 * 635-676) for far-field scenarios on soft soil. Each record is windowed Gaussian white noise
 * whose spectrum, normalised to unit mean-square amplitude, is multiplied by the Fourier
 * amplitude spectrum of a point source:
 *
 *   A(f) = C M0 (2 pi f)^2 / (1 + (f/fc)^2) * Z(R) * exp(-pi f R / (Q(f) beta)) * G(f)
 *          * exp(-pi kappa f)                                           (cm/s, R in km)
 *
 *   C    = R_tp V F / (4 pi rho beta^3 R0): radiation 0.55, partition 1/sqrt 2, free surface 2,
 *          rho 2.8 g/cm^3, beta 3.5 km/s, R0 = 1 km (Boore 2003, eq. 3-5);
 *   M0   = 10^(1.5 M + 16.05) dyne-cm (Hanks & Kanamori 1979, as in Boore 2003);
 *   fc   = 4.906e6 beta (dsigma / M0)^(1/3), beta km/s, dsigma bar (Brune 1970, Boore 2003
 *          eq. 4), dsigma 100 bar (the upper end of the 50-100 bar used for active crustal
 *          regions with a single-corner source; see docs/records.md);
 *   Z(R) = 1/R to 40 km, then 1/sqrt(40 R) (Raoof, Herrmann & Malagnini 1999, southern
 *          California), R = sqrt(Rjb^2 + h^2), h = 10^(-0.05 + 0.15 M) km, the pseudo-depth
 *          that stands for a finite fault (Atkinson & Silva 2000);
 *   Q(f) = 180 f^0.45 (Raoof et al. 1999);
 *   G(f) = quarter-wavelength amplification (Joyner, Warrick & Fumal 1981; Boore 2003 eq. 19)
 *          sqrt(rho_s beta_s / (rho(z_f) beta(z_f))), the averages over the depth z_f a wave of
 *          frequency f travels in a quarter period, of a soft-soil column (see stochastic.c)
 *          over the generic rock profile of Boore & Joyner (1997);
 *   kappa = 0.065 s (Anderson & Hough 1984 form; Boore & Joyner 1997 use 0.035 s for generic
 *          rock, soft soils carry more near-surface damping; see docs/records.md).
 * Duration T = 1/fc + 0.05 R (Boore 2003 for WNA, after Herrmann 1985); the noise window is
 * Saragoni & Hart (1974) as in Boore 2003 eq. 11 (eps 0.2, eta 0.05) over 2 T.
 * Then a zero-phase low-cut (the gain 1/(1 + (f0/f)^(2n)) of an n-th order Butterworth applied
 * forward and backward, f0 0.05 Hz, n 4, in the frequency domain) and the exact baseline
 * correction of gmstats.h. Scenarios: M uniform in [6.5, 7.6], Rjb uniform in [10, 30] km, one
 * per record from its own stream of the seed.
 *
 * Determinism: the noise comes from xoshiro256** (synth.h) by an Irwin-Hall sum (no libm),
 * FFTW_ESTIMATE | FFTW_NO_SIMD plans, a fixed order of operations, and samples rounded to
 * multiples of 2^-32 g, so a seed gives byte-identical suites across runs and thread counts. */
#ifndef ISOSWEEP_STOCHASTIC_H
#define ISOSWEEP_STOCHASTIC_H

#include <stddef.h>
#include <stdint.h>

#include "isosweep/record.h"
#include "isosweep/status.h"

/* The model's name in record libraries, cubes and record source strings. */
#define ISW_STOCH_MODEL "boore03"

typedef struct isw_stoch_opts {
    size_t count;             /* records (20) */
    uint64_t seed;            /* (1) */
    double dt_s;              /* sample step (0.01) */
    double m_lo, m_hi;        /* moment magnitude range (6.5, 7.6) */
    double r_lo_km, r_hi_km;  /* Joyner-Boore distance range (10, 30) */
    double stress_bar;        /* Brune stress parameter (100) */
    double kappa_s;           /* (0.065) */
    double q0, q_eta;         /* Q = q0 f^q_eta (180, 0.45) */
    double beta_kms, rho_gcc; /* source shear velocity and density (3.5, 2.8) */
    double vs30_mps;          /* of the soft-soil column (255) */
    double lowcut_hz;         /* (0.05) */
    int lowcut_order;         /* per pass (4) */
} isw_stoch_opts;

/* The defaults above. */
isw_stoch_opts isw_stoch_opts_default(void);

/* One record's scenario and the figures derived from it. */
typedef struct isw_stoch_event {
    double m, rjb_km, r_km; /* magnitude, Joyner-Boore and effective distance */
    double m0_dyncm, fc_hz, dur_s;
    double pga_g;     /* of the generated record (unscaled) */
    unsigned attempt; /* the stream used (0 unless a record failed its checks) */
} isw_stoch_event;

/* Hanks & Kanamori moment (dyne-cm) and the Brune corner frequency (Hz) for beta in km/s,
 * dsigma in bar, M0 in dyne-cm. */
double isw_stoch_m0_dyncm(double mw);
double isw_stoch_fc_hz(double beta_kms, double stress_bar, double m0_dyncm);

/* The acceleration Fourier amplitude A(f) (cm/s) of the model above at magnitude m and
 * Joyner-Boore distance rjb_km; 0 at f <= 0. */
double isw_stoch_fas(const isw_stoch_opts *o, double m, double rjb_km, double f_hz);

/* The site amplification G(f) of the soft-soil column for o->vs30_mps (1 at f -> 0). */
double isw_stoch_site_amp(const isw_stoch_opts *o, double f_hz);

/* Gain of the zero-phase low-cut at f: 1 / (1 + (f0/f)^(2n)); 0 at f <= 0. */
double isw_stoch_lowcut_gain(double f_hz, double f0_hz, int order);

/* Apply that low-cut to x[0..n-1] (step dt_s) in place, zero-padded to at least 2n so that the
 * filter's two-sided response does not wrap onto the record. Errors: ISW_ERR_NOMEM,
 * ISW_ERR_RANGE (n < 2, dt <= 0, f0 <= 0, order < 1). Not thread-safe against other FFTW planner
 * calls. */
isw_status isw_stoch_lowcut(double *x, size_t n, double dt_s, double f0_hz, int order,
                            isw_err *err);

/* Generate o->count records named synth-01, synth-02, ... (as synth.h). Record i depends only
 * on the options and i (not on count). *recs_out is a new array of new records
 * (isw_synth_free_suite), *ev_out (may be NULL) a new array [count] (isw_free). Not thread-safe
 * against other FFTW planner calls. Errors: ISW_ERR_RANGE (bad options; a record failing its
 * checks on every stream: the message names it), ISW_ERR_NOMEM. */
isw_status isw_stoch_suite(const isw_stoch_opts *o, isw_record ***recs_out,
                           isw_stoch_event **ev_out, isw_err *err);

/* The source string of record i (0-based) of the suite of o (the form recsrc.h reads):
 * "synth:model=boore03,seed=S,count=N:I", with ",dt=X" before ":I" when dt is not 0.01 s (every
 * other option at its default: the string is what reproduces the record). Writes at most n bytes.
 */
void isw_stoch_source(const isw_stoch_opts *o, size_t i, char *buf, size_t n);

/* A text description of the model and its parameters (one line), then one line per record
 * "NAME M 7.02 Rjb 18.3 km R 21.7 km fc 0.094 Hz T 11.7 s", for record libraries and cubes.
 * *out is a new string (isw_free). ev may be NULL (the parameter line only).
 * Errors: ISW_ERR_NOMEM. */
isw_status isw_stoch_describe(const isw_stoch_opts *o, const isw_stoch_event *ev, size_t count,
                              char **out, isw_err *err);

#endif
