/* frag_ci.h - confidence intervals for the lognormal fragility fits of frag.h.
 *
 * What the data support: a cube's counts come from an incremental dynamic analysis (IDA), the
 * same n records scaled to every level, so the counts at different levels are not independent
 * binomial trials: only the n records are independent. Treating the levels as independent
 * (a profile likelihood or a parametric bootstrap on the fit's binomial likelihood) counts
 * every record once per level and gives intervals far too narrow. Both methods here therefore
 * resample records, and refit every replicate with isw_frag_fit (the same estimator):
 *
 *   ISW_FRAG_CI_RECORDS     nonparametric bootstrap over records, when the per-analysis peaks
 *                           are kept: draw n records with replacement, recount every level from
 *                           their peaks, refit. The same draw serves the 12 fits of a case.
 *   ISW_FRAG_CI_PARAMETRIC  parametric bootstrap of the IDA, when only the counts are kept:
 *                           draw n record capacities C_r from the fitted lognormal
 *                           (ln C ~ N(ln theta, beta^2)); record r exceeds at level x when
 *                           x > C_r (every level at once, as in an IDA); refit.
 *
 * The bounds, from the B refits at the two-sided level L, for n records:
 *   - the level is first expanded for the small-sample narrowness of bootstrap intervals
 *     (Hesterberg's expanded percentile interval): L' = 1 - 2 Phi(sqrt(n / (n-1)) t_{(1-L)/2,
 *     n-1}), e.g. 90 % -> 92.4 % for 20 records;
 *   - the order statistics k and B + 1 - k of the replicates, k = floor((B + 1) (1 - L') / 2)
 *     (at least 1), give theta's bounds directly (percentile interval); beta's interval is
 *     the hull of the percentile interval [q_lo, q_hi] and of the basic interval on the log
 *     scale about the point estimate b, [b^2 / q_hi, b^2 / q_lo]: the fit's beta is biased
 *     low with few records, and on synthetic data neither interval alone reached its nominal
 *     coverage in every scenario tried, while the hull did.
 * Measured coverage on synthetic IDA data (tests/test_frag_ci.c): see docs/optimize.md.
 * A replicate whose refit has no theta (never / always exceeded: theta above / below the
 * levels) counts as theta +inf / 0; a separable (step) replicate as beta 0; a replicate with
 * no usable value (decreasing, no data) counts against both bounds (as 0 for the lower, +inf
 * for the upper), so a bound can be 0 or +inf when the data do not bound it.
 *
 * Intervals are computed for fits with a finite theta and beta (flagged nonmonotone,
 * extrapolated, noconverge or crossing included); for the others (never, always, step,
 * decreasing, nodata) the bounds are NaN. Results depend only on the data, the options and
 * the stream number (not on threads or call order). Reentrant; thread-safe. */
#ifndef ISOSWEEP_FRAG_CI_H
#define ISOSWEEP_FRAG_CI_H

#include <stddef.h>
#include <stdint.h>

#include "isosweep/frag.h"
#include "isosweep/schema.h"
#include "isosweep/status.h"

typedef enum isw_frag_ci_method {
    ISW_FRAG_CI_NONE = 0,   /* no interval computed */
    ISW_FRAG_CI_RECORDS,    /* nonparametric bootstrap over records (peaks kept) */
    ISW_FRAG_CI_PARAMETRIC, /* parametric IDA bootstrap from the fit (counts only) */
} isw_frag_ci_method;

typedef struct isw_frag_ci_opts {
    double level;        /* two-sided confidence level, 0 < level < 1 (e.g. 0.90) */
    unsigned replicates; /* bootstrap replicates B (needs (B + 1) (1 - level) / 2 >= 1) */
    uint64_t seed;       /* base seed; each case / fit draws from its own stream */
} isw_frag_ci_opts;

#define ISW_FRAG_CI_LEVEL_DEFAULT 0.90
#define ISW_FRAG_CI_REPLICATES_DEFAULT 200u
#define ISW_FRAG_CI_SEED_DEFAULT 1u

typedef struct isw_frag_ci {
    double theta_lo_g, theta_hi_g; /* bounds of the median, g (NaN: none; may be 0 / +inf) */
    double beta_lo, beta_hi;       /* bounds of the dispersion (NaN: none; may be 0 / +inf) */
} isw_frag_ci;

/* Short key ("records", "parametric", "none") and a one-line description of a method. */
const char *isw_frag_ci_method_key(isw_frag_ci_method m);
const char *isw_frag_ci_method_text(isw_frag_ci_method m);

/* Check the options: ISW_ERR_RANGE naming the problem (level outside (0, 1), no replicates,
 * too few replicates for the level). */
isw_status isw_frag_ci_check(const isw_frag_ci_opts *o, isw_err *err);

/* All-NaN bounds. */
void isw_frag_ci_nan(isw_frag_ci *ci);

/* Bootstrap over records for the ISW_NMEASURES x ISW_NDS fits of one case (ISW_FRAG_CI_RECORDS).
 * x_g[0..nlevels-1] the levels fitted (> 0, increasing); peaks of record r at level l and
 * measure m at peaks[r * rec_stride + l * ISW_NMEASURES + m] (NaN: a failed analysis, which
 * exceeds nothing), compared with ds[m][k] as the counts were (strictly greater; |value| for
 * the measures isw_measure_abs says); counts[(l * ISW_NMEASURES + m) * ISW_NDS + k] the case's
 * counts at those levels, which the peaks must reproduce; fits[m * ISW_NDS + k] the point fits.
 * stream selects the random stream (the case index). Fills ci[0..11]. Errors: ISW_ERR_RANGE
 * (bad options; peaks that do not reproduce the counts, naming the level and series),
 * ISW_ERR_NOMEM, and those of isw_frag_fit. */
isw_status isw_frag_ci_records(const double *x_g, size_t nlevels, const double *peaks,
                               size_t rec_stride, size_t nrecords,
                               const double ds[ISW_NMEASURES][ISW_NDS], const uint32_t *counts,
                               const isw_frag *fits, const isw_frag_ci_opts *o, uint64_t stream,
                               isw_frag_ci *ci, isw_err *err);

/* Parametric IDA bootstrap of one fit (ISW_FRAG_CI_PARAMETRIC): n_records capacities per
 * replicate drawn from fit's lognormal, counts at x_g[0..nlevels-1], refit. stream selects
 * the random stream (e.g. case * 12 + measure * 4 + DS). Fills *ci. Errors: ISW_ERR_RANGE
 * (bad options), ISW_ERR_NOMEM, and those of isw_frag_fit. */
isw_status isw_frag_ci_parametric(const double *x_g, size_t nlevels, uint32_t n_records,
                                  const isw_frag *fit, const isw_frag_ci_opts *o, uint64_t stream,
                                  isw_frag_ci *ci, isw_err *err);

/* The bounds above from nrep replicate values of theta (g) and beta (overwritten and
 * reordered), the point estimate beta_hat of beta, the nominal level and the number of
 * records: the building block of both methods, exposed for tests. */
void isw_frag_ci_percentile(double *theta, double *beta, size_t nrep, double level, size_t nrecords,
                            double beta_hat, isw_frag_ci *ci);

/* The expanded level L' above (L itself for fewer than 2 records). */
double isw_frag_ci_expanded_level(double level, size_t nrecords);

/* The replicate values of one refit: theta (g) and beta, mapped as described above. */
void isw_frag_ci_replicate_value(const isw_frag *f, double *theta, double *beta);

#endif
