/* gmstats.h - ground-motion statistics with one definition for every record (real or built-in),
 * and their suite summaries, so that a built-in suite can be compared with real records at a
 * glance (`isosweep records info` on a suite).
 *
 * Per record (samples in g at step dt, taken as piecewise linear in time, from rest):
 *   pga_g     max |a| of the record as given;
 *   pgv_mps, pgd_m  max |v| and max |d| at the samples, v and d the exact integrals of the
 *             baseline-corrected acceleration (see isw_gm_baseline);
 *   d5_95_s   Arias-intensity significant duration 5-95 % of the record as given (as in
 *             isw_record_d5_95_s);
 *   sd_m[k]   Sd(T) = PSA(T) / omega^2 at 5 % damping for T = 1, 4, 6, 10, 15 s
 *             (isw_psa_compute with its default options, over the record's own duration: no
 *             free-vibration tail is added), of the record as given, in m.
 * The baseline correction changes only PGV and PGD: PSA, PGA and D5-95 are of the record that a
 * sweep sees.
 *
 * Suite summaries are taken over records scaled to a target by the job's default scaling
 * (isw_scale_suite: one log least-squares factor per record over 0.1-6 s), so Sd is at the
 * target's level; the ratios PGV/PGA, PGD/PGA and Sd(T)/Sd(1 s) do not depend on the factor.
 * Percentiles are empirical, linearly interpolated between order statistics: for n sorted values
 * x_0 <= ... <= x_{n-1}, the p-quantile is x at position h = p (n - 1) (Hyndman & Fan type 7, the
 * default of R and NumPy); the median is p = 0.5, the range p = 0.16 and 0.84.
 *
 * Thread-safe, pure; arrays borrowed. */
#ifndef ISOSWEEP_GMSTATS_H
#define ISOSWEEP_GMSTATS_H

#include <stddef.h>

#include "isosweep/record.h"
#include "isosweep/spectrum.h"
#include "isosweep/status.h"

#define ISW_GM_NSD 5 /* Sd periods: 1, 4, 6, 10, 15 s */

/* The Sd periods (s), in the order of isw_gm_stats.sd_m; [0] is 1 s, the reference of the
 * Sd(T)/Sd(1 s) ratios. */
extern const double isw_gm_sd_period_s[ISW_GM_NSD];

typedef struct isw_gm_stats {
    double pga_g;
    double pgv_mps, pgd_m; /* after the baseline correction */
    double d5_95_s;
    double sd_m[ISW_GM_NSD];
} isw_gm_stats;

/* End velocity (g s) and end displacement (g s^2) from rest, exact for piecewise-linear a:
 * v += dt (a_i + a_i+1) / 2, d += dt v + dt^2 (a_i / 3 + a_i+1 / 6). n >= 1. */
void isw_gm_end_state(const double *acc_g, size_t n, double dt_s, double *v_end, double *d_end);

/* The exact baseline correction, in place: a_i -= c0 + c1 t_i / T (t_i = i dt, T = (n-1) dt),
 * with c0, c1 the one pair that makes the end velocity and the end displacement of the
 * integrals above exactly zero (up to rounding). A constant plus linear acceleration offset is
 * what a record's unknown initial velocity and a tilted or offset zero line leave; removing it
 * changes the displacement by a cubic, nothing else. n < 3 leaves the record unchanged. */
void isw_gm_baseline(double *acc_g, size_t n, double dt_s);

/* Statistics of one record. g_mps2 turns g into m/s^2. Allocates a copy for the correction.
 * Errors: ISW_ERR_RANGE (n < 2, dt <= 0, a sample not finite, g <= 0), ISW_ERR_NOMEM. */
isw_status isw_gm_stats_compute(const double *acc_g, size_t n, double dt_s, double g_mps2,
                                isw_gm_stats *out, isw_err *err);

/* The p-quantile (0 <= p <= 1) of x[0..n-1] by the rule above; work holds n doubles (sorted
 * copy). n == 0 gives NaN. */
double isw_gm_quantile(const double *x, size_t n, double p, double *work);

/* One summarised statistic over the records: median and the 16 and 84 % points. */
typedef struct isw_gm_range {
    double med, p16, p84;
} isw_gm_range;

typedef struct isw_gm_summary {
    size_t nrec;
    isw_gm_range pga_g;   /* scaled PGA */
    isw_gm_range pgv_pga; /* (m/s)/g */
    isw_gm_range pgd_pga; /* m/g */
    isw_gm_range d5_95_s;
    isw_gm_range sd_m[ISW_GM_NSD];     /* scaled, m */
    isw_gm_range sd_ratio[ISW_GM_NSD]; /* Sd(T) / Sd(1 s); [0] is 1 */
    /* Suite-mean log misfit to the target over the scaling band: for each record the root mean
     * square over the band's periods of ln(f PSA / target), then the mean over records. */
    double misfit_log;
    double band_lo_s, band_hi_s;
} isw_gm_summary;

/* Summarise nrec >= 1 records against tgt with scaling options o (isw_scale_opts_default for the
 * job's default). g_mps2 as above. Errors: those of isw_scale_suite and isw_gm_stats_compute
 * (the message names the record), ISW_ERR_NOMEM. */
isw_status isw_gm_summarise(const isw_record *const *recs, size_t nrec, const isw_target *tgt,
                            const isw_scale_opts *o, double g_mps2, isw_gm_summary *out,
                            isw_err *err);

#endif
