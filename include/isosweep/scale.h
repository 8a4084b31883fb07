/* scale.h - scaling a suite of records: one factor per record, to a target spectrum (log
 * least squares over a band, PGA, Sa(T1) of the target) or to the level's own intensity
 * measure (each record's Sa(T1)), with optional limits on the factors the levels apply
 * (MODEL.md "Intensity levels and records").
 *
 * Units: periods in s, accelerations in g. Every function here is pure and thread-safe; arrays
 * passed in are borrowed. */
#ifndef ISOSWEEP_SCALE_H
#define ISOSWEEP_SCALE_H

#include <stddef.h>

#include "isosweep/record.h"
#include "isosweep/spectrum.h"
#include "isosweep/status.h"
#include "isosweep/target.h"

typedef enum isw_scale_method {
    ISW_SCALE_LOGLS = 0, /* least squares of ln(target/PSA) over the band: ln f = mean(...) */
    ISW_SCALE_PGA,       /* f = target_pga_g / PGA */
    ISW_SCALE_SAT1,      /* f = target Sa(T1) / PSA(T1) */
    /* f = 1 g / PSA(T1): the levels are each record's own Sa(T1), level p (g) gives every
     * record PSA(T1) = p (the spectrum is linear in the record); the target plays no part */
    ISW_SCALE_SA
} isw_scale_method;
#define ISW_NSCALE_METHODS (ISW_SCALE_SA + 1)

/* Parse "logls", "pga", "sat1", "sa"; -1 when unknown. */
int isw_scale_method_parse(const char *name);
/* The name of a method, as isw_scale_method_parse reads it; "?" outside the enum. */
const char *isw_scale_method_name(isw_scale_method m);

typedef struct isw_scale_opts {
    isw_scale_method method;
    double band_lo_s, band_hi_s; /* band of the fit and of the misfit (0.1, 6) */
    size_t nper;                 /* periods in the band (100) */
    int log_grid;                /* 1: log-spaced (default), 0: uniform (MODEL.md: matters) */
    double t1_s;                 /* period for ISW_SCALE_SAT1 and ISW_SCALE_SA (1.0) */
    double target_pga_g;         /* for ISW_SCALE_PGA (1.0: the target is at PGA 1 g) */
    isw_psa_opts psa;            /* damping etc. of the records' spectra */
    /* Limits on the factor of every analysis: record i at level p is scaled by factor[i] * p,
     * which must lie in [min_factor, max_factor] for every level in [level_lo_g, level_hi_g]
     * (0: no limit on that side). A record outside them is an error (drop_outside 0) or is
     * left out of the suite (drop_outside 1: keep[i] = 0, why[i] says why). */
    double min_factor, max_factor;
    double level_lo_g, level_hi_g; /* the smallest and largest level (1, 1) */
    int drop_outside;
} isw_scale_opts;

/* LOGLS, band 0.1-6 s, 100 log-spaced periods, T1 1 s, target PGA 1 g, default PSA options,
 * no factor limits. */
isw_scale_opts isw_scale_opts_default(void);

/* Factors matching a suite to a target, and the suite's mean-spectrum misfit. All arrays are
 * owned by the result (isw_scale_result_free). The suite mean is the ARITHMETIC mean of the
 * scaled PSA at each band period over the records kept; the misfit is |mean/target - 1| in %,
 * its max and its mean over the band periods. */
typedef struct isw_scale_result {
    size_t nrec, nper;
    double *period_s;      /* [nper] band grid */
    double *target_g;      /* [nper] target Sa; ISW_SCALE_SA: scaled to Sa(T1) = 1 g (NaN
                            * where the target has no Sa(T1)) */
    double *psa_g;         /* [nrec * nper] unscaled PSA, one row per record */
    double *factor;        /* [nrec] */
    double *pga_g;         /* [nrec] unscaled PGA */
    double *scaled_pga_g;  /* [nrec] factor * PGA */
    double *mean_scaled_g; /* [nper] arithmetic mean of factor * PSA */
    double misfit_max_pct, misfit_mean_pct;
    double worst_period_s; /* where the max misfit is */
    unsigned char *keep;   /* [nrec] 1: within the factor limits; 0: dropped (drop_outside) */
    char **why;            /* [nrec] NULL, or why record i was dropped (names it and the limit) */
    size_t nkept;          /* records with keep[i] = 1, >= 1 */
} isw_scale_result;

/* Compute the factors for nrec >= 1 records (borrowed). Errors: ISW_ERR_RANGE (bad band,
 * target undefined or <= 0 in the band or at T1, a record with zero PSA or PGA, a record
 * outside the factor limits unless dropped, every record dropped: the message names the
 * record, its factor and the limit), ISW_ERR_NOMEM. *out NULL on error. */
isw_status isw_scale_suite(const isw_record *const *recs, size_t nrec, const isw_target *tgt,
                           const isw_scale_opts *o, isw_scale_result **out, isw_err *err);

void isw_scale_result_free(isw_scale_result *r); /* NULL-safe */

/* Whether record factor f, applied at levels level_lo_g..level_hi_g (f * p for each level p),
 * stays within o's limits: 1 when it does; 0 when not, with why (may be NULL) saying
 * "factor F at level P g is above max_factor M" or "below min_factor". */
int isw_scale_within_limits(const isw_scale_opts *o, double f, char *why, size_t why_len);

/* The closed form of ISW_SCALE_LOGLS on given arrays: exp(mean(ln target - ln psa)).
 * Requires n >= 1 and every value > 0 (else returns NaN). */
double isw_scale_logls(const double *psa_g, const double *target_g, size_t n);

#endif
