/* optimize.c - see optimize.h. */
#include "isosweep/optimize.h"

#include <math.h>
#include <stdio.h>
#include <string.h>

#include "isosweep/cube_frag.h"

void isw_optimize_result_free(isw_optimize_result *r)
{
    isw_free(r->p);
    isw_free(r->obj);
    isw_free(r->order);
    isw_free(r->closest);
    isw_free(r->selected);
    isw_free(r->feasible);
    isw_free(r->front);
    memset(r, 0, sizeof *r);
    r->best_case = r->closest_case = -1;
}

static isw_status alloc_result(size_t nc, isw_optimize_result *r, isw_err *err)
{
    r->p = isw_alloc(nc * ISW_OPT_NP * sizeof *r->p);
    r->obj = isw_alloc(nc * sizeof *r->obj);
    r->order = isw_alloc(nc * sizeof *r->order);
    r->closest = isw_alloc(nc * sizeof *r->closest);
    r->selected = isw_calloc(nc, 1);
    r->feasible = isw_calloc(nc, 1);
    r->front = isw_calloc(nc, 1);
    if (!r->p || !r->obj || !r->order || !r->closest || !r->selected || !r->feasible || !r->front)
        return isw_err_set(err, ISW_ERR_NOMEM, "out of memory for %zu cases", nc);
    return ISW_OK;
}

/* The levels the probabilities come from: empirical values at the nearest level (or the levels
 * of the hazard range); fitted ones at exactly the PGA (or those levels). *elo, *ehi: the
 * empirical range. */
static void choose_levels(const isw_cube *cu, const isw_optimize_opts *o, isw_optimize_result *r,
                          double *elo, double *ehi)
{
    size_t nl = cu->nlevels;
    r->requested_g = r->nearest_g = NAN;
    if (!isnan(o->hazard_lo_g)) {
        r->lo_g = *elo = o->hazard_lo_g;
        r->hi_g = *ehi = o->hazard_hi_g;
        return;
    }
    double top = cu->levels_g[nl - 1];
    double pga = isnan(o->pga_g) ? (0.8 <= top ? 0.8 : top) : o->pga_g;
    size_t l = 0;
    for (size_t i = 1; i < nl; i++)
        if (fabs(cu->levels_g[i] - pga) < fabs(cu->levels_g[l] - pga)) l = i;
    if (!o->fitted && fabs(cu->levels_g[l] - pga) > 1e-9 * fmax(1.0, pga)) {
        r->requested_g = pga;
        r->nearest_g = cu->levels_g[l];
    }
    r->lo_g = r->hi_g = o->fitted ? pga : cu->levels_g[l];
    *elo = *ehi = cu->levels_g[l];
}

/* rank_upper: r->p replaced by upper confidence bounds: with fitted from /fragility's theta and
 * beta bounds at the levels xs[0..nx-1], elsewhere (and where a fit has no interval)
 * Clopper-Pearson on the empirical pe. */
static isw_status upper_probs(const isw_cube *cu, const char *cube_path, int fitted,
                              const double *xs, size_t nx, const double *pe, isw_optimize_result *r,
                              isw_err *err)
{
    size_t n = cu->ncases * ISW_OPT_NP;
    isw_frag_ci *ci = NULL;
    r->upper_level = ISW_FRAG_CI_LEVEL_DEFAULT;
    r->upper_binom = 0;
    if (fitted) {
        isw_err e = {0};
        int present = 0;
        ci = isw_alloc(n * sizeof *ci);
        isw_status st = ci ? isw_cube_read_fragility_ci(cube_path, cu->ncases, ci, &present,
                                                        &r->upper_level, &e)
                           : isw_err_set(&e, ISW_ERR_NOMEM, "out of memory");
        if (st == ISW_OK && !present)
            st = isw_err_set(&e, ISW_ERR_RANGE,
                             "%s has no confidence bounds in /fragility: run 'isosweep "
                             "fragility %s' (without --no-ci) first, or --rank point",
                             cube_path, cube_path);
        if (st != ISW_OK) {
            isw_free(ci);
            return isw_err_set(err, st, "--rank upper: %s", e.msg);
        }
        isw_opt_probs_fitted_upper(ci, cu->ncases, xs, nx, r->p);
    }
    for (size_t i = 0; i < n; i++)
        if (!ci || isnan(r->p[i])) {
            r->p[i] = isw_opt_binomial_upper(pe[i], cu->nrecords, r->upper_level);
            r->upper_binom++;
        }
    isw_free(ci);
    return ISW_OK;
}

/* p from /fragility at the PGA or the range's levels, the empirical pe where a fit is NaN;
 * upper bounds of them when rank_upper. */
static isw_status fitted_probs(const isw_cube *cu, const char *cube_path, int rank_upper,
                               const double *pe, isw_optimize_result *r, isw_err *err)
{
    size_t nc = cu->ncases, nl = cu->nlevels, nx = 0;
    isw_frag *fits = isw_alloc(nc * ISW_FRAG_PER_CASE * sizeof *fits);
    double *xs = isw_alloc(nl * sizeof *xs);
    int present = 0;
    isw_status st = ISW_OK;
    if (!fits || !xs) st = isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
    if (st == ISW_OK) st = isw_cube_read_fragility(cube_path, nc, fits, &present, err);
    if (st == ISW_OK && !present)
        st = isw_err_set(err, ISW_ERR_PARSE,
                         "%s has no /fragility: run 'isosweep fragility %s' first", cube_path,
                         cube_path);
    if (st == ISW_OK) {
        double lo = r->lo_g, hi = r->hi_g;
        if (lo == hi)
            xs[nx++] = lo;
        else
            for (size_t l = 0; l < nl; l++)
                if (cu->levels_g[l] >= lo - 1e-9 * fmax(1.0, lo) &&
                    cu->levels_g[l] <= hi + 1e-9 * fmax(1.0, hi))
                    xs[nx++] = cu->levels_g[l];
        isw_opt_probs_fitted(fits, nc, xs, nx, r->p);
        for (size_t i = 0; i < nc * ISW_OPT_NP; i++)
            if (isnan(r->p[i])) {
                r->p[i] = pe[i];
                r->nfallback++;
            }
        if (rank_upper) st = upper_probs(cu, cube_path, 1, xs, nx, pe, r, err);
    }
    isw_free(fits);
    isw_free(xs);
    return st;
}

/* r->p: the probabilities of every case, NaN for those left out (excluded from the ranking
 * and the front). */
static isw_status probabilities(const isw_cube *cu, const char *cube_path,
                                const isw_optimize_opts *o, isw_optimize_result *r, isw_err *err)
{
    size_t nc = cu->ncases, nl = cu->nlevels;
    double elo, ehi;
    choose_levels(cu, o, r, &elo, &ehi);
    double *pe = isw_alloc(nc * ISW_OPT_NP * sizeof *pe);
    if (!pe) return isw_err_set(err, ISW_ERR_NOMEM, "out of memory for %zu cases", nc);
    isw_status st = ISW_OK;
    r->nlevels = isw_opt_probs_counts(cu->counts, nc, cu->levels_g, nl, cu->nrecords, elo, ehi, pe);
    if (r->nlevels == 0)
        st = isw_err_set(err, ISW_ERR_USAGE, "no level of the cube in %g..%g g (levels %g..%g)",
                         r->lo_g, r->hi_g, cu->levels_g[0], cu->levels_g[nl - 1]);
    else if (o->fitted)
        st = fitted_probs(cu, cube_path, o->rank_upper, pe, r, err);
    else if (o->rank_upper)
        st = upper_probs(cu, cube_path, 0, NULL, 0, pe, r, err);
    else
        memcpy(r->p, pe, nc * ISW_OPT_NP * sizeof *pe);
    isw_free(pe);
    for (size_t c = 0; st == ISW_OK && c < nc; c++) {
        r->selected[c] = !o->select || o->select[c];
        r->nselected += r->selected[c];
        if (!r->selected[c])
            for (int j = 0; j < ISW_OPT_NP; j++)
                r->p[c * ISW_OPT_NP + (size_t)j] = NAN;
    }
    if (st == ISW_OK && r->nselected == 0)
        st = isw_err_set(err, ISW_ERR_RANGE, "no case matches --where");
    return st;
}

/* The ranking, the Pareto set over the feasible cases, and the closest to feasible. */
static isw_status rank(const isw_opt_spec *spec, size_t nc, isw_optimize_result *r, isw_err *err)
{
    isw_status st = isw_opt_rank(spec, r->p, nc, r->obj, r->order, &r->nfeasible, err);
    if (st != ISW_OK) return st;
    for (size_t i = 0; i < r->nfeasible; i++)
        r->feasible[r->order[i]] = 1;
    r->best_case = r->nfeasible ? (long)r->order[0] : -1;
    r->closest_case = r->best_case;
    isw_opt_pareto_criteria(spec, r->crit);
    double *crit = isw_alloc(nc * ISW_NMEASURES * sizeof *crit);
    if (!crit) return isw_err_set(err, ISW_ERR_NOMEM, "out of memory for %zu cases", nc);
    for (size_t c = 0; c < nc; c++)
        for (int m = 0; m < ISW_NMEASURES; m++)
            crit[c * ISW_NMEASURES + (size_t)m] =
                isw_opt_term_value(&r->crit[m], r->p + c * ISW_OPT_NP);
    st = isw_opt_pareto(crit, nc, ISW_NMEASURES, r->feasible, r->front, &r->nfront, err);
    isw_free(crit);
    /* When no case is feasible, the cases closest to feasible (the constraints may be too
     * strict for this cube or this PGA). */
    if (st == ISW_OK && r->nfeasible == 0 && spec->ncons) {
        st = isw_opt_rank_violation(spec, r->p, nc, r->closest, &r->nclosest, err);
        if (st == ISW_OK) r->closest_case = r->nclosest ? (long)r->closest[0] : -1;
    }
    return st;
}

isw_status isw_optimize_run(const isw_cube *cu, const char *cube_path, const isw_optimize_opts *o,
                            isw_optimize_result *out, isw_err *err)
{
    memset(out, 0, sizeof *out);
    out->best_case = out->closest_case = -1;
    out->ncases = cu->ncases;
    isw_status st = alloc_result(cu->ncases, out, err);
    if (st == ISW_OK) st = probabilities(cu, cube_path, o, out, err);
    if (st == ISW_OK) st = rank(&o->spec, cu->ncases, out, err);
    return st;
}

isw_status isw_optimize_problem(const char *preset, const char *weights, const char *const *cons,
                                size_t ncons, int drop_preset_cons, isw_opt_spec *spec,
                                const char **preset_used, isw_err *err)
{
    isw_err e = {0};
    int own = weights || ncons;
    *preset_used = NULL;
    isw_opt_spec_init(spec);
    if (isw_opt_preset(preset ? preset : "museum", spec, &e) != ISW_OK)
        return isw_err_set(err, ISW_ERR_USAGE, "--preset: %s", e.msg);
    if (drop_preset_cons || (own && !preset)) spec->ncons = 0;
    if (weights && isw_opt_parse_weights(weights, spec, &e) != ISW_OK)
        return isw_err_set(err, ISW_ERR_USAGE, "%s", e.msg);
    for (size_t i = 0; i < ncons; i++)
        if (isw_opt_add_constraint(cons[i], spec, &e) != ISW_OK)
            return isw_err_set(err, ISW_ERR_USAGE, "--constraint: %s", e.msg);
    if (preset || !own) {
        *preset_used = preset ? preset : "museum";
        if (weights || drop_preset_cons)
            snprintf(spec->name, sizeof spec->name, "custom from %.12s", *preset_used);
        else
            snprintf(spec->name, sizeof spec->name, "%.12s%s", *preset_used, ncons ? "+" : "");
    } else {
        snprintf(spec->name, sizeof spec->name, "%s",
                 weights ? "custom" : "custom, museum objective");
    }
    return ISW_OK;
}
