/* frag.h - lognormal fragility functions fitted to exceedance counts by maximum likelihood
 * (Baker 2015, "Efficient analytical fragility function fitting using dynamic structural
 * analysis data", Earthquake Spectra 31(1), eq. 11): at levels x_l (PGA, g) n_exceed[l] of
 * n_records records exceed a damage state, and
 *
 *     P(exceed | x) = Phi(ln(x / theta) / beta)
 *
 * is fitted by maximising the binomial log-likelihood
 *
 *     LL = sum_l [ ln C(n, k_l) + k_l ln P(x_l) + (n - k_l) ln(1 - P(x_l)) ].
 *
 * The optimiser (GSL gsl_multimin, BFGS with the analytic gradient) works on the probit
 * coefficients (a, b) with P = Phi(a + b ln x), theta = exp(-a / b), beta = 1 / b: in (a, b)
 * the log-likelihood is concave (a probit GLM), so the optimum is unique whenever it exists,
 * and it exists exactly when the data are not separable (see ISW_FRAG_STEP).
 *
 * Thread-safety: every function is reentrant (no globals; GSL's error handler is not used). */
#ifndef ISOSWEEP_FRAG_H
#define ISOSWEEP_FRAG_H

#include <stddef.h>
#include <stdint.h>

#include "isosweep/status.h"

/* Flag bits of a fit (isw_frag.flags; the cube's /fragility/flag). 0: a regular fit. */
#define ISW_FRAG_FLAG_LIST(X)                                                                      \
    X(ISW_FRAG_NEVER, 1u, "never",                                                                 \
      "never exceeded at any level: theta above the levels, "                                      \
      "theta and beta NaN, P = 0 over the levels")                                                 \
    X(ISW_FRAG_ALWAYS, 2u, "always",                                                               \
      "exceeded by every record at every level: theta below "                                      \
      "the levels, theta and beta NaN, P = 1 over the levels")                                     \
    X(ISW_FRAG_STEP, 4u, "step",                                                                   \
      "separable data (no exceedance below, all records above some "                               \
      "level): beta -> 0 is not identifiable, beta NaN, theta the "                                \
      "geometric mid-point of the bracketing levels (or the one "                                  \
      "level with a partial count)")                                                               \
    X(ISW_FRAG_NONMONO, 8u, "nonmonotone",                                                         \
      "the exceedance count falls between two "                                                    \
      "consecutive levels somewhere: fitted anyway")                                               \
    X(ISW_FRAG_DECREASING, 16u, "decreasing",                                                      \
      "the data favour a fragility falling with "                                                  \
      "intensity (fitted b <= 0): theta, beta NaN")                                                \
    X(ISW_FRAG_EXTRAP, 32u, "extrapolated", "theta lies outside the range of the levels")          \
    X(ISW_FRAG_NOCONV, 64u, "noconverge",                                                          \
      "the optimiser stopped before its gradient test "                                            \
      "passed: the values are its last iterate")                                                   \
    X(ISW_FRAG_NODATA, 128u, "nodata", "no records or no levels: nothing to fit, all NaN")         \
    X(ISW_FRAG_CROSSING, 256u, "crossing",                                                         \
      "the fitted median is out of damage-state order with another "                               \
      "state's of the same case and measure (a lower state's larger, "                             \
      "or a higher state's smaller): the curves cross")

enum {
#define ISW_FX_(name, bit, key, text) name = bit,
    ISW_FRAG_FLAG_LIST(ISW_FX_)
#undef ISW_FX_
};
#define ISW_FRAG_NFLAGS 9

typedef struct isw_frag {
    double theta_g; /* median capacity, g (NaN where not identifiable) */
    double beta;    /* lognormal dispersion (NaN where not identifiable) */
    double loglik;  /* binomial log-likelihood at the optimum (its supremum for separable
                       data; 0 for never/always), including ln C(n, k) */
    unsigned flags; /* ISW_FRAG_* bits */
    int iterations; /* Fisher-scoring steps of the start plus minimiser iterations (0: none
                       needed, e.g. a flagged degenerate series) */
} isw_frag;

/* Fit one series: levels x_g[0..nlevels-1] (> 0, any order), counts n_exceed[l * stride]
 * (stride lets a caller pass one (case, measure, DS) column of the cube's counts directly;
 * stride >= 1) out of n_records each. Always fills *out (NaN and ISW_FRAG_NODATA when there is
 * nothing to fit). Errors (out still filled with NaN): ISW_ERR_RANGE (a level <= 0 or not
 * finite, a count above n_records), ISW_ERR_NOMEM (GSL workspace). */
isw_status isw_frag_fit(const double *x_g, const uint32_t *n_exceed, size_t stride, size_t nlevels,
                        uint32_t n_records, isw_frag *out, isw_err *err);

/* The binomial log-likelihood above for given theta (g, > 0) and beta (> 0); -inf when a level
 * with a count is given probability 0. Same data conventions as isw_frag_fit. */
double isw_frag_loglik(const double *x_g, const uint32_t *n_exceed, size_t stride, size_t nlevels,
                       uint32_t n_records, double theta_g, double beta);

/* Phi(ln(x / theta) / beta); for a flagged fit (theta or beta NaN) the limit the flag stands
 * for: never -> 0, always -> 1, step -> 0 below theta, 1 above, 0.5 at it; NaN otherwise. */
double isw_frag_prob(const isw_frag *f, double x_g);

/* Set ISW_FRAG_CROSSING on the fits f[0..nds-1] of one case and measure, in damage-state
 * order, whose finite median theta_g is out of order with another finite one: some lower
 * state's is larger or some higher state's is smaller (the fitted curves cross; the medians of
 * increasing thresholds should not decrease). Clears the bit on the others; fits with a NaN
 * theta are neither flagged nor compared. */
void isw_frag_flag_crossing(isw_frag *f, size_t nds);

/* Short key ("never", ...) and description of one flag bit; NULL for an unknown bit. */
const char *isw_frag_flag_key(unsigned bit);
const char *isw_frag_flag_text(unsigned bit);

/* Write the keys of the bits of flags, separated by '|', into buf ("ok" when 0). */
void isw_frag_flags_str(unsigned flags, char *buf, size_t len);

#endif
