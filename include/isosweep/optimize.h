/* optimize.h - a cube's cases ranked by an objective over their exceedance probabilities
 * (optim.h), at one PGA or averaged over a hazard range, empirical (counts) or fitted
 * (/fragility), or over upper confidence bounds of them, with constraints; the Pareto set of
 * the measures; and, when no case is feasible, the cases closest to feasible. Results in a
 * struct: printing is the caller's (`isosweep optimize`, `isosweep report`). */
#ifndef ISOSWEEP_OPTIMIZE_H
#define ISOSWEEP_OPTIMIZE_H

#include <stddef.h>

#include "isosweep/cube.h"
#include "isosweep/optim.h"

typedef struct isw_optimize_opts {
    isw_opt_spec spec;
    double pga_g; /* NaN: 0.8 g, or the highest level when the cube stops below */
    double hazard_lo_g, hazard_hi_g; /* both NaN: at one PGA */
    int fitted;                      /* probabilities from /fragility (read from cube_path) */
    const unsigned char *select;     /* [ncases]: 0 leaves a case out; NULL: every case */
    /* Rank and constrain upper confidence bounds of the probabilities instead of the values:
     * fitted, the largest P over each fit's theta x beta box from /fragility's bounds
     * (isw_opt_probs_fitted_upper; /fragility must hold bounds); elsewhere, and where a fit has
     * no interval, the Clopper-Pearson bound of the empirical value at the bounds' level
     * (/fragility's, or ISW_FRAG_CI_LEVEL_DEFAULT for empirical probabilities). */
    int rank_upper;
} isw_optimize_opts;

typedef struct isw_optimize_result {
    size_t ncases, nselected;
    /* Where the probabilities are: lo_g == hi_g one PGA, else a hazard range; nlevels the
     * cube levels they average (empirical values); nfallback the fitted probabilities that
     * were NaN (a fit not identifiable) and replaced by the empirical ones. nearest_g: the
     * level used for an empirical PGA with no level of its own, NaN otherwise (the PGA asked
     * for is requested_g). */
    double lo_g, hi_g, requested_g, nearest_g;
    size_t nlevels, nfallback;
    /* rank_upper: the two-sided level of the bounds, and how many of the p came from
     * Clopper-Pearson on the counts (every one for empirical probabilities). */
    double upper_level;
    size_t upper_binom;
    double *p;     /* [ncases][ISW_OPT_NP]; NaN for the cases left out */
    double *obj;   /* [ncases] the objective J */
    size_t *order; /* the feasible cases, ranked by J (ties by index): [nfeasible] */
    size_t nfeasible;
    size_t *closest; /* with no feasible case and some constraint: the cases by their
                        violation, then J, then index: [nclosest] */
    size_t nclosest;
    unsigned char *selected, *feasible, *front; /* [ncases] each */
    size_t nfront;                              /* Pareto set over the feasible cases */
    isw_opt_term crit[ISW_NMEASURES];           /* its criteria, one per measure */
    long best_case;                             /* order[0], -1 when none is feasible */
    long closest_case; /* best_case, or with none feasible closest[0] (-1: none) */
} isw_optimize_result;

/* The problem optimize's options describe, into *spec (its name says which) and *preset_used
 * (the preset started from, NULL: none). A preset starts from its objective and constraints:
 * weights (NULL: none) replaces the objective, cons[0..ncons) add constraints, and
 * drop_preset_cons keeps only its objective. Without a preset, weights and cons are the whole
 * problem: no preset constraint is added (the objective is museum's only when weights is
 * NULL). With none of them, the museum preset. ISW_ERR_USAGE, the message naming the option. */
isw_status isw_optimize_problem(const char *preset, const char *weights, const char *const *cons,
                                size_t ncons, int drop_preset_cons, isw_opt_spec *spec,
                                const char **preset_used, isw_err *err);

/* Rank the cases of cu (cube_path: the same cube, for /fragility when o->fitted). Errors
 * (out keeps what was computed, freed by isw_optimize_result_free): ISW_ERR_USAGE (no level of
 * the cube in the range asked for; no objective term), ISW_ERR_RANGE (no case selected),
 * ISW_ERR_PARSE (fitted without /fragility), ISW_ERR_RANGE (rank_upper fitted and /fragility
 * without bounds), the cube reader's, ISW_ERR_NOMEM. */
isw_status isw_optimize_run(const isw_cube *cu, const char *cube_path, const isw_optimize_opts *o,
                            isw_optimize_result *out, isw_err *err);
void isw_optimize_result_free(isw_optimize_result *r);

#endif
