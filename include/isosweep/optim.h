/* optim.h - choosing an isolator from a fragility cube: an objective over the
 * exceedance probabilities of the measures, constraints, ranking, the Pareto set.
 *
 * Probabilities of one case are 12 numbers p[m * 4 + k] = P(measure m > DS(k+1)) with m in the
 * cube's order (0 acceleration, 1 displacement, 2 residual), at one PGA or averaged over a
 * range of PGAs, from the counts (empirical) or from the fitted curves (frag.h).
 *
 * A *term* picks one number per case from a measure: P(m > DSk) for one damage state, or the
 * mean over DS1..DS4, which is the expected number of the four damage states exceeded divided
 * by 4 (it rewards a case for staying below the higher states too). The objective is
 *
 *     J(case) = sum over terms t of  w_t * value_t(case)        (minimised)
 *
 * and a constraint bounds one term: value_t(case) <= bound (or <, >=, >). Text forms:
 *     term:        P(acc>DS1)   acc>DS1   acc            (acc|acceleration, disp|displacement,
 *                                                          resid|residual; DS1..DS4)
 *     weights:     "acc>DS1=1,disp=0.5,resid=1"
 *     constraint:  "P(resid>DS1)<=0.05"   "disp>DS3 < 10%"
 *
 * Presets (docs/optimize.md justifies the numbers):
 *     museum        minimise P(acc > DS1) + 0.1 mean(acc)
 *                   subject to P(disp > DS4) <= 0.10, P(resid > DS2) <= 0.20
 *     displacement  minimise mean_k P(disp > DSk) + mean_k P(resid > DSk)
 *                   subject to P(acc > DS3) <= 0.50
 *
 * Pure C; every function is reentrant. */
#ifndef ISOSWEEP_OPTIM_H
#define ISOSWEEP_OPTIM_H

#include <stddef.h>
#include <stdint.h>

#include "isosweep/frag.h"
#include "isosweep/frag_ci.h"
#include "isosweep/schema.h"
#include "isosweep/status.h"

#define ISW_OPT_NP (ISW_NMEASURES * ISW_NDS) /* probabilities per case: measures x DS */
#define ISW_OPT_MEAN (-1)                    /* a term's ds: the mean over DS1..DS4 */
#define ISW_OPT_MAX_TERMS 12
#define ISW_OPT_MAX_CONS 16

typedef struct isw_opt_term {
    int measure;   /* 0 acceleration, 1 displacement, 2 residual */
    int ds;        /* 0..3 for DS1..DS4, or ISW_OPT_MEAN */
    double weight; /* >= 0 (objective terms only) */
} isw_opt_term;

typedef enum isw_opt_cmp { ISW_OPT_LE = 0, ISW_OPT_LT, ISW_OPT_GE, ISW_OPT_GT } isw_opt_cmp;

typedef struct isw_opt_constraint {
    isw_opt_term term; /* weight unused */
    isw_opt_cmp cmp;
    double bound;  /* a probability, 0..1 */
    char text[96]; /* canonical text, e.g. "P(resid>DS1)<=0.05" */
} isw_opt_constraint;

typedef struct isw_opt_spec {
    char name[32]; /* preset name or "custom" */
    isw_opt_term term[ISW_OPT_MAX_TERMS];
    size_t nterms;
    isw_opt_constraint con[ISW_OPT_MAX_CONS];
    size_t ncons;
} isw_opt_spec;

/* An empty spec named "custom" (no terms, no constraints). */
void isw_opt_spec_init(isw_opt_spec *spec);

/* Replace spec by a preset ("museum", "displacement"). ISW_ERR_USAGE for other names. */
isw_status isw_opt_preset(const char *name, isw_opt_spec *spec, isw_err *err);

/* Parse one term ("P(acc>DS1)", "acc>DS1", "acc"); ISW_ERR_PARSE naming the problem. */
isw_status isw_opt_parse_term(const char *text, isw_opt_term *out, isw_err *err);

/* Replace the objective's terms by a weight list "TERM=W,...". ISW_ERR_PARSE (bad term, bad or
 * negative weight, a term twice, no term, too many), naming the item. */
isw_status isw_opt_parse_weights(const char *text, isw_opt_spec *spec, isw_err *err);

/* Parse "TERM OP BOUND" (OP <=, <, >=, >; BOUND a number in 0..1 or a percentage "5%") and
 * append it. ISW_ERR_PARSE naming the problem, ISW_ERR_RANGE (bound outside 0..1, too many). */
isw_status isw_opt_add_constraint(const char *text, isw_opt_spec *spec, isw_err *err);

/* Canonical text of a term ("P(acc>DS1)", "mean(acc)") into buf. */
void isw_opt_term_str(const isw_opt_term *t, char *buf, size_t len);

/* The value of a term for one case's 12 probabilities (NaN if one it uses is NaN). */
double isw_opt_term_value(const isw_opt_term *t, const double *p12);

/* The objective J for one case (NaN if a term is NaN; 0 without terms). */
double isw_opt_objective(const isw_opt_spec *spec, const double *p12);

/* 1 when the case satisfies every constraint; otherwise 0 and *violated (may be NULL) is the
 * index of the first constraint it fails (a NaN value fails). */
int isw_opt_feasible(const isw_opt_spec *spec, const double *p12, size_t *violated);

/* How far a case is from feasible: the sum over constraints of the amount by which each is
 * missed (v - bound for <= and <, bound - v for >= and >; 0 when met; strict bounds count as
 * met at equality here). INFINITY when a value is NaN; 0 for a feasible case. */
double isw_opt_violation(const isw_opt_spec *spec, const double *p12);

/* When no case is feasible: the cases with a finite J in order of violation, then J, then
 * index, into order[0..*n-1]. ISW_ERR_NOMEM. */
isw_status isw_opt_rank_violation(const isw_opt_spec *spec, const double *p, size_t ncases,
                                  size_t *order, size_t *n, isw_err *err);

/* Rank cases: p is [ncases][12]. obj[ncases] receives J of every case; order[0..*nfeasible-1]
 * the feasible cases with a finite J, by J ascending, ties by case index (deterministic).
 * Errors: ISW_ERR_USAGE (no objective terms), ISW_ERR_NOMEM. */
isw_status isw_opt_rank(const isw_opt_spec *spec, const double *p, size_t ncases, double *obj,
                        size_t *order, size_t *nfeasible, isw_err *err);

/* The three criteria of the Pareto front for a spec: per measure, the DS of its first
 * objective term, else of its first constraint, else ISW_OPT_MEAN. */
void isw_opt_pareto_criteria(const isw_opt_spec *spec, isw_opt_term crit[ISW_NMEASURES]);

/* Non-dominated points among pts[n][dim] (all minimised) restricted to consider[i] != 0
 * (NULL: all). front[i] = 1 for members; a point with a NaN coordinate is neither a member nor
 * dominates. Equal points are all members. O(n log n + n * front). ISW_ERR_NOMEM. */
isw_status isw_opt_pareto(const double *pts, size_t n, size_t dim, const unsigned char *consider,
                          unsigned char *front, size_t *nfront, isw_err *err);

/* Empirical probabilities from counts [case][level][3][4] out of nrecords: the mean over the
 * levels x_l with lo <= x_l <= hi (to 1e-9 relative) of count / nrecords, into p[ncases][12].
 * Returns the number of levels averaged (0: none in range, p untouched). */
size_t isw_opt_probs_counts(const uint32_t *counts, size_t ncases, const double *levels_g,
                            size_t nlevels, size_t nrecords, double lo_g, double hi_g, double *p);

/* Fitted probabilities: the mean of isw_frag_prob over x_g[0..nx-1] for fits [ncases][12],
 * into p[ncases][12] (NaN where a fit gives NaN). */
void isw_opt_probs_fitted(const isw_frag *fits, size_t ncases, const double *x_g, size_t nx,
                          double *p);

/* Upper confidence bounds of the fitted probabilities: for each fit with finite bounds in ci
 * (frag_ci.h), the mean over x_g[0..nx-1] of the largest P(x) = Phi(ln(x / theta) / beta) over
 * the box theta_lo..theta_hi x beta_lo..beta_hi (theta_lo with beta_lo above it, beta_hi below
 * it: a bound at least as high as the level's joint region gives); NaN where a fit has no
 * interval. Equal to isw_opt_probs_fitted where the box is a point. ci is [ncases][12], into
 * p[ncases][12]. */
void isw_opt_probs_fitted_upper(const isw_frag_ci *ci, size_t ncases, const double *x_g, size_t nx,
                                double *p);

/* The upper end of the two-sided Clopper-Pearson interval at level for a proportion p of n
 * records (k = p n, not necessarily an integer for a mean over levels): the (1 + level) / 2
 * quantile of Beta(k + 1, n - k), 1 when k = n. NaN for a NaN p or n = 0. */
double isw_opt_binomial_upper(double p, size_t n, double level);

#endif
