/* spectrum.h - response spectra of ground-motion records, period grids, target spectra
 * (GB 50011-2010 seismic influence coefficient curve, or a user's table) and record scaling
 * to a target (MODEL.md "Intensity levels and records").
 *
 * Units: periods in s, accelerations in g, damping as a ratio of critical (0.05 = 5 %).
 * Every function here is pure and thread-safe unless it says otherwise; arrays passed in are
 * borrowed. */
#ifndef ISOSWEEP_SPECTRUM_H
#define ISOSWEEP_SPECTRUM_H

#include <stddef.h>

#include "isosweep/record.h"
#include "isosweep/status.h"

/* ---- Response spectra ------------------------------------------------------------------ */

/* How the peak |u| is taken. Either way the recurrence runs on sub-steps dt/k (below). */
typedef enum isw_peak_mode {
    /* Default: the largest |u| at the sub-step nodes, the convention of published (PEER)
     * spectra, which this reproduces. */
    ISW_PEAK_SUBSTEPS = 0,
    /* The true in-step maximum: besides the nodes, where the relative velocity changes sign
     * between two nodes, the peak of the cubic Hermite interpolant of (u, v) at both (4th-order
     * accurate: < 0.05 % error at 10 points per period). Never below the default, and up to
     * 1 - cos(pi/10) = 4.9 % above it at T near 10 dt, where only one node falls in each tenth
     * of a period. */
    ISW_PEAK_INSTEP
} isw_peak_mode;

/* Parse "sub-steps" or "in-step"; -1 when unknown. */
int isw_peak_mode_parse(const char *name);

/* "sub-steps" or "in-step" (the names isw_peak_mode_parse takes). */
const char *isw_peak_mode_name(isw_peak_mode mode);

typedef struct isw_psa_opts {
    double zeta;               /* damping ratio, 0 <= zeta < 1 */
    double min_pts_per_period; /* n: sub-steps dt/k <= T/n (10) */
    isw_peak_mode peak;
} isw_psa_opts;

/* zeta 0.05, 10 points per period, ISW_PEAK_SUBSTEPS. */
isw_psa_opts isw_psa_opts_default(void);

/* The sub-division of a step dt_s at period period_s > 0: the smallest whole k such that
 * dt_s / k <= period_s / min_pts (1 when dt_s <= period_s / min_pts). Decimal inputs rarely
 * divide exactly in binary (10 x 0.02 / 0.2 need not round to 1), so a quotient within 1e-9
 * (relative) above a whole number counts as that number: T = 10 dt gives k = 1. */
unsigned isw_psa_substeps(double dt_s, double period_s, double min_pts);

/* Pseudo-spectral acceleration PSA(T) = omega^2 max_t |u(t)| (g) of the linear oscillator
 * u'' + 2 zeta omega u' + omega^2 u = -a(t), at rest at t = 0, over the record's duration,
 * for each period periods_s[j] -> psa_g[j]. a(t) is the piecewise-linear interpolant of
 * acc_g (g) at step dt_s; the Nigam-Jennings recurrence is exact for it, its coefficients are
 * computed once per period. Each step is split into k = isw_psa_substeps(dt, T, min_pts) sub-steps
 * (the input is still exactly piecewise linear), so that short periods of coarse records are not
 * under-estimated; opts->peak says how the peak is taken. T = 0, or T < 1e-3 dt (where the
 * oscillator is rigid: PSA - PGA is of order 4 pi zeta T/dt PGA < 1e-3 PGA), gives the
 * peak |a|, i.e. the PGA.
 * No allocation. Errors: ISW_ERR_RANGE (dt <= 0, npts == 0, a period < 0 or not finite,
 * zeta outside [0, 1)). psa_g is unchanged on error. */
isw_status isw_psa_compute(const double *acc_g, size_t npts, double dt_s, const double *periods_s,
                           size_t nper, const isw_psa_opts *opts, double *psa_g, isw_err *err);

/* The same for a record (convenience). */
isw_status isw_psa_record(const isw_record *rec, const double *periods_s, size_t nper,
                          const isw_psa_opts *opts, double *psa_g, isw_err *err);

/* Relative displacement u (g s^2, multiply by ISW_G_MPS2 for m) and velocity v (g s) at the
 * record's samples, exact for piecewise-linear excitation (the recurrence above, no
 * sub-division): u_out[i], v_out[i] at t = i dt. For tests and plots. period_s > 0.
 * Errors: ISW_ERR_RANGE. */
isw_status isw_sdof_response(const double *acc_g, size_t npts, double dt_s, double period_s,
                             double zeta, double *u_out, double *v_out, isw_err *err);

/* ---- Period grids ---------------------------------------------------------------------- */

/* Parse a period grid:
 *   "A:B:Nlog"  N log-spaced periods from A to B inclusive (0 < A < B, N >= 2)
 *   "A:B:N"     N uniformly spaced periods from A to B inclusive (0 <= A < B, N >= 2)
 *   "A,B,C"     an explicit list (each >= 0; any order kept as given); one value is a list
 * *out_s is a new array (isw_free) of *n periods. Errors: ISW_ERR_PARSE with the offending
 * text, ISW_ERR_RANGE (N > 100000, bad bounds), ISW_ERR_NOMEM; *out_s NULL on error. */
isw_status isw_periods_parse(const char *spec, double **out_s, size_t *n, isw_err *err);

/* Fill out_s[0..n-1] with n >= 2 log-spaced (log_spaced != 0) or uniform periods from lo_s to
 * hi_s inclusive; the end points are exact. n == 1 gives lo_s. */
void isw_periods_fill(double lo_s, double hi_s, size_t n, int log_spaced, double *out_s);

/* ---- Target spectra -------------------------------------------------------------------- */

/* What GB 50011's curve does beyond its 6 s end (the code defines it to 6 s only). The
 * default is ISW_GB_TAIL_SD: constant spectral displacement, Sa(T) = Sa(6 s) (6/T)^2, the form
 * of ASCE 7's T_L and Eurocode 8's T_D branches, started at the code's own end. The values are
 * fixed (they appear in job hashes); ISW_GB_TAIL_DEFAULT names the default. */
typedef enum isw_gb_tail {
    ISW_GB_TAIL_LINEAR = 0, /* continue the last linear branch to 10 s, constant after */
    ISW_GB_TAIL_CLAMP = 1,  /* the 6 s value for every T > 6 s */
    ISW_GB_TAIL_NONE = 2,   /* undefined (NaN) beyond 6 s */
    ISW_GB_TAIL_SD = 3      /* constant spectral displacement: Sa(6 s) (6/T)^2 */
} isw_gb_tail;

#define ISW_GB_TAIL_DEFAULT ISW_GB_TAIL_SD

/* Parse "constant_sd", "linear", "clamp", "none"; -1 when unknown. */
int isw_gb_tail_parse(const char *name);

/* The name isw_gb_tail_parse accepts for a tail ("?" for a value outside the enum). */
const char *isw_gb_tail_name(isw_gb_tail tail);

/* The GB 50011-2010 seismic influence coefficient curve (its Figure 5.1.5). */
typedef struct isw_gb50011 {
    double pga_g;     /* design PGA; alpha_max = 2.25 pga_g */
    double zeta;      /* damping ratio */
    double tg_s;      /* characteristic period (Table 5.1.4-2) */
    double alpha_max; /* 2.25 pga_g */
    double gamma;     /* decay exponent, 0.9 + (0.05-zeta)/(0.3+6 zeta) */
    double eta1;      /* slope of the linear branch, 0.02 + (0.05-zeta)/(4+32 zeta), >= 0 */
    double eta2;      /* damping adjustment, 1 + (0.05-zeta)/(0.08+1.6 zeta), >= 0.55 */
    isw_gb_tail tail;
} isw_gb50011;

/* Tg (s) for site class "I0", "I1", "II", "III", "IV" and design group 1..3; <0 if unknown. */
double isw_gb50011_tg_s(const char *site, int group);

/* Set up the curve. Errors: ISW_ERR_RANGE (unknown site or group, zeta outside (0, 1),
 * pga_g <= 0) with a message naming the bad value. */
isw_status isw_gb50011_init(isw_gb50011 *gb, const char *site, int group, double zeta, double pga_g,
                            isw_gb_tail tail, isw_err *err);

/* Sa(T) in g = alpha(T) (alpha is Sa/g). T < 0 or NaN gives NaN; never negative. */
double isw_gb50011_sa_g(const isw_gb50011 *gb, double period_s);

typedef enum isw_target_kind { ISW_TARGET_GB50011 = 0, ISW_TARGET_TABLE } isw_target_kind;

typedef struct isw_target {
    isw_target_kind kind;
    char *name;       /* e.g. "gb50011 III/1 zeta=0.05 pga=1g" or the file path; owned */
    isw_gb50011 gb;   /* kind GB50011 */
    size_t n;         /* kind TABLE: n >= 2 points, periods strictly increasing, > 0 */
    double *period_s; /* owned */
    double *sa_g;     /* owned, > 0 */
} isw_target;

/* A GB 50011 target (see isw_gb50011_init for the errors). *out NULL on error. */
isw_status isw_target_gb50011(const char *site, int group, double zeta, double pga_g,
                              isw_gb_tail tail, isw_target **out, isw_err *err);

/* A user's target from a text file of two columns "T_s Sa_g" (whitespace or comma separated;
 * '#' comments and blank lines skipped), periods > 0 strictly increasing, Sa > 0, at least
 * two points. Interpolated log-log in between; NaN outside [first, last] period.
 * Errors: ISW_ERR_IO, ISW_ERR_PARSE / ISW_ERR_RANGE as "path:line: what", ISW_ERR_NOMEM. */
isw_status isw_target_load(const char *path, isw_target **out, isw_err *err);

/* The same from memory; name stands for the path in messages. */
isw_status isw_target_parse(const char *text, size_t len, const char *name, isw_target **out,
                            isw_err *err);

/* Sa (g) of the target at period_s; NaN where the target is undefined. */
double isw_target_sa_g(const isw_target *t, double period_s);

void isw_target_free(isw_target *t); /* NULL-safe */

/* ---- Scaling --------------------------------------------------------------------------- */

typedef enum isw_scale_method {
    ISW_SCALE_LOGLS = 0, /* least squares of ln(target/PSA) over the band: ln f = mean(...) */
    ISW_SCALE_PGA,       /* f = target_pga_g / PGA */
    ISW_SCALE_SAT1       /* f = target Sa(T1) / PSA(T1) */
} isw_scale_method;

/* Parse "logls", "pga", "sat1"; -1 when unknown. */
int isw_scale_method_parse(const char *name);

typedef struct isw_scale_opts {
    isw_scale_method method;
    double band_lo_s, band_hi_s; /* band of the fit and of the misfit (0.1, 6) */
    size_t nper;                 /* periods in the band (100) */
    int log_grid;                /* 1: log-spaced (default), 0: uniform (MODEL.md: matters) */
    double t1_s;                 /* period for ISW_SCALE_SAT1 (1.0) */
    double target_pga_g;         /* for ISW_SCALE_PGA (1.0: the target is at PGA 1 g) */
    isw_psa_opts psa;            /* damping etc. of the records' spectra */
} isw_scale_opts;

/* LOGLS, band 0.1-6 s, 100 log-spaced periods, T1 1 s, target PGA 1 g, default PSA options. */
isw_scale_opts isw_scale_opts_default(void);

/* Factors matching a suite to a target, and the suite's mean-spectrum misfit. All arrays are
 * owned by the result (isw_scale_result_free). The suite mean is the ARITHMETIC mean of the
 * scaled PSA at each band period; the misfit is |mean/target - 1| in %, its max and its mean
 * over the band periods. */
typedef struct isw_scale_result {
    size_t nrec, nper;
    double *period_s;      /* [nper] band grid */
    double *target_g;      /* [nper] target Sa */
    double *psa_g;         /* [nrec * nper] unscaled PSA, one row per record */
    double *factor;        /* [nrec] */
    double *pga_g;         /* [nrec] unscaled PGA */
    double *scaled_pga_g;  /* [nrec] factor * PGA */
    double *mean_scaled_g; /* [nper] arithmetic mean of factor * PSA */
    double misfit_max_pct, misfit_mean_pct;
    double worst_period_s; /* where the max misfit is */
} isw_scale_result;

/* Compute the factors for nrec >= 1 records (borrowed). Errors: ISW_ERR_RANGE (bad band,
 * target undefined or <= 0 in the band or at T1, a record with zero PSA or PGA: the message
 * names it), ISW_ERR_NOMEM. *out NULL on error. */
isw_status isw_scale_suite(const isw_record *const *recs, size_t nrec, const isw_target *tgt,
                           const isw_scale_opts *o, isw_scale_result **out, isw_err *err);

void isw_scale_result_free(isw_scale_result *r); /* NULL-safe */

/* The closed form of ISW_SCALE_LOGLS on given arrays: exp(mean(ln target - ln psa)).
 * Requires n >= 1 and every value > 0 (else returns NaN). */
double isw_scale_logls(const double *psa_g, const double *target_g, size_t n);

#endif
