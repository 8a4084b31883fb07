/* synth.h - the built-in record suite: spectrum-compatible artificial accelerograms generated
 * from a seed (so isosweep needs no downloaded data). Stationary Gaussian noise from a
 * portable PRNG (xoshiro256**), shaped by a per-record time envelope (quadratic rise,
 * strong-motion plateau, exponential decay), iteratively corrected in the frequency domain
 * (the record's zero-padded Fourier amplitudes times target/PSA, interpolated in log period
 * between control periods 0.05-15 s that include every check period of the band; content
 * beyond 15 s tapered out by 30 s), with fixed start/end tapers and an exact baseline
 * correction (end velocity and end displacement zero) after every pass. The pass with the
 * smallest worst deviation over the band is kept. Then, for 4-10 s, where a 40 s record's
 * few response cycles leave a +-20 % period-to-period scatter the frequency domain cannot
 * reach, time-domain wavelet refinement (Al Atik & Abrahamson 2010 tapered cosines, Tikhonov-
 * regularised) brings the long band to a few %. If the band is still outside +-tol_record,
 * the record is regenerated from the next noise stream (up to 12 streams). Last, while the
 * suite mean is outside +-tol_mean, the record pushing hardest in the direction of the mean's
 * worst deviation is regenerated from its next stream (at most 2 x count times).
 *
 * Inside every pass (frequency-domain correction and wavelet iteration alike) the record goes
 * through a zero-phase low-cut (lowcut_hz, 0.05 Hz: a 4th-order Butterworth high-pass applied
 * forward and backward, |H(f)|^2 = 1 / (1 + (fc/f)^8), on the zero-padded record, as in PEER's
 * acausal processing), then the record's start and end tapers, then the exact baseline
 * correction: the band check always sees the record as it is returned. The band check measures
 * each record, and the suite mean, on the matching periods and on a denser log grid (check_n
 * periods over the band), so the deviations it reports, and the tolerances it enforces, hold
 * between the matching periods too, to within the spacing of the check grid. Between check
 * periods a spectrum can still dip sharply where two response peaks trade places (a V-shaped
 * minimum): the report gives each record's deepest such dip as well (dip_pct, a local search
 * at the grid's minima), which the tolerance does not cover. lowcut_hz = 0 and check_n = 0 give the
 * former generator, bit for bit (with the target it was given: GB 50011 with the linear tail).
 *
 * Determinism: a fixed number of passes (never a data-dependent stop), FFTW_ESTIMATE |
 * FFTW_NO_SIMD plans, no rand(), and samples rounded to multiples of 2^-32 g at the end, so the
 * same seed gives byte-identical suites across runs and, as far as libm's exp/sin/cos agree,
 * across machines (only a deviation within rounding of a tolerance could change a choice). */
#ifndef ISOSWEEP_SYNTH_H
#define ISOSWEEP_SYNTH_H

#include <stddef.h>
#include <stdint.h>

#include "isosweep/record.h"
#include "isosweep/spectrum.h"
#include "isosweep/status.h"

typedef struct isw_synth_opts {
    size_t count;       /* records (20) */
    uint64_t seed;      /* (1) */
    double dt_s;        /* sample step (0.01) */
    size_t npts;        /* samples per record (4096: 40.96 s) */
    double zeta;        /* damping of the matched spectrum (0.05) */
    isw_peak_mode peak; /* how the matched spectrum takes its peak (ISW_PEAK_SUBSTEPS) */
    double band_lo_s;   /* matching band (0.1 s) */
    double band_hi_s;   /* (6 s) */
    size_t nper;        /* log-spaced check periods in the band (100) */
    double long_lo_s;   /* long-period band that is also measured (6 s) */
    double long_hi_s;   /* (10 s; 0 to skip) */
    double tol_record;  /* each record within +-tol_record of the target in the band (0.10) */
    double tol_mean;    /* the suite's arithmetic mean within +-tol_mean (0.05) */
    unsigned passes;    /* correction passes per noise stream, fixed for determinism (20) */
    unsigned refine;    /* wavelet refinement iterations after them (6; 0: none) */
    double lowcut_hz;   /* zero-phase low-cut corner inside every pass (0.05; 0: none) */
    size_t check_n;     /* log-spaced periods over the band also checked (391; 0: none) */
} isw_synth_opts;

/* The defaults above. */
isw_synth_opts isw_synth_opts_default(void);

/* How well the suite matched (all deviations are |PSA/target - 1| in %, log-spaced periods:
 * over the band, the matching periods and the check_n check periods together). */
typedef struct isw_synth_report {
    size_t count;
    double *worst_pct;      /* [count] max deviation of each record over the band */
    double *long_worst_pct; /* [count] the same over the long band (NaN if not measured) */
    double *dip_pct;        /* [count] worst_pct, or deeper where the spectrum dips between
                             * check periods (found by a local search; not enforced) */
    double *pga_g;          /* [count] */
    double *end_vel_mps;    /* [count] velocity at the last sample (m/s) */
    double *end_disp_m;     /* [count] displacement at the last sample (m) */
    double *t_rise_s, *t_strong_s, *decay_per_s; /* [count] envelope parameters */
    double record_worst_pct;                     /* max of worst_pct */
    double record_dip_pct;                       /* max of dip_pct */
    double mean_worst_pct;        /* max deviation of the suite mean (arithmetic) over the band */
    double mean_avg_pct;          /* mean deviation of the suite mean over the band */
    double long_record_worst_pct; /* max of long_worst_pct */
    double long_mean_worst_pct;   /* the suite mean's max deviation over the long band */
    double long_mean_avg_pct;
} isw_synth_report;

void isw_synth_report_free(isw_synth_report *r); /* NULL-safe */

/* Generate opts->count records named synth-01, synth-02, ... (zero-padded to the width of
 * count, at least 2 digits) matching tgt (borrowed; it must be defined over the band, and over
 * the long band if measured, and over 0.04-15 s where it controls the correction; it is
 * clamped to its ends elsewhere). On success *recs_out is a new array of new records
 * (isw_synth_free_suite) and *rep_out a new report (may be NULL if not wanted).
 * Not thread-safe against other FFTW planner calls (FFTW's planner is global).
 * Errors: ISW_ERR_RANGE (bad options, target undefined; or a record / the mean outside its
 * tolerance after the passes: the message names it and the deviation), ISW_ERR_NOMEM. */
isw_status isw_synth_suite(const isw_target *tgt, const isw_synth_opts *opts,
                           isw_record ***recs_out, isw_synth_report **rep_out, isw_err *err);

void isw_synth_free_suite(isw_record **recs, size_t n); /* NULL-safe; frees the array too */

/* The portable generator (exposed for tests): xoshiro256** seeded by splitmix64. */
typedef struct isw_rng {
    uint64_t s[4];
} isw_rng;
void isw_rng_seed(isw_rng *r, uint64_t seed);
uint64_t isw_rng_next(isw_rng *r);
double isw_rng_uniform(isw_rng *r); /* [0, 1), 53 bits */

#endif
