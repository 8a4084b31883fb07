/* optimize_upper.c - `isosweep optimize --rank upper`: the probabilities replaced by upper
 * confidence bounds, and the text saying which ranking was used (optimize_impl.h). */
#include <math.h>
#include <stdio.h>
#include <string.h>

#include "cli.h"
#include "isosweep/cube_frag.h"
#include "optimize_impl.h"

/* --rank upper: replace p by upper confidence bounds: from /fragility's bounds where the fits
 * have them (--fitted, at the levels xs[0..nx-1]), else Clopper-Pearson on the empirical pe. */
int isw_optrun_upper(const char *cmd, isw_optrun *o, const isw_cube *cu, const double *xs,
                     size_t nx, const double *pe, double *p)
{
    size_t n = cu->ncases * ISW_OPT_NP;
    isw_frag_ci *ci = NULL;
    o->upper_level = ISW_FRAG_CI_LEVEL_DEFAULT;
    o->upper_binom = 0;
    if (o->fitted) {
        isw_err err = {0};
        int present = 0;
        ci = isw_alloc(n * sizeof *ci);
        isw_status st = ci ? isw_cube_read_fragility_ci(o->cube_path, cu->ncases, ci, &present,
                                                        &o->upper_level, &err)
                           : isw_err_set(&err, ISW_ERR_NOMEM, "out of memory");
        if (st == ISW_OK && !present)
            st = isw_err_set(&err, ISW_ERR_RANGE,
                             "%s has no confidence bounds in /fragility: run 'isosweep "
                             "fragility %s' (without --no-ci) first, or --rank point",
                             o->cube_path, o->cube_path);
        if (st != ISW_OK) {
            isw_cli_error(cmd, "--rank upper: %s", err.msg);
            isw_free(ci);
            return isw_cli_exit_for(st);
        }
        isw_opt_probs_fitted_upper(ci, cu->ncases, xs, nx, p);
    }
    for (size_t i = 0; i < n; i++)
        if (!ci || isnan(p[i])) {
            p[i] = isw_opt_binomial_upper(pe[i], cu->nrecords, o->upper_level);
            o->upper_binom++;
        }
    isw_free(ci);
    return ISW_EXIT_OK;
}

/* What the ranking used, appended to the header's probability text. */
void isw_optrun_rank_text(const isw_optrun *o, char *buf, size_t len)
{
    if (!o->rank_upper) {
        snprintf(buf, len, "; ranked on the point values");
        return;
    }
    if (o->fitted)
        snprintf(buf, len,
                 "; ranked on upper %g%% confidence bounds (from the fits' theta and beta "
                 "bounds; %zu from Clopper-Pearson on the counts)",
                 100 * o->upper_level, o->upper_binom);
    else
        snprintf(buf, len, "; ranked on upper %g%% confidence bounds (Clopper-Pearson)",
                 100 * o->upper_level);
}

void isw_optrun_json_rank(FILE *out, const isw_optrun *o)
{
    fprintf(out, ", \"rank\": \"%s\"", o->rank_upper ? "upper" : "point");
    if (o->rank_upper)
        fprintf(out, ", \"upper_level\": %g, \"upper_binomial\": %zu", o->upper_level,
                o->upper_binom);
    fputs("},\n", out);
}

int isw_optrun_parse_rank(const char *cmd, const char *arg, isw_optrun *o)
{
    if (strcmp(arg, "point") && strcmp(arg, "upper")) {
        isw_cli_error(cmd, "--rank '%s': not point or upper", arg);
        return -1;
    }
    o->rank_upper = arg[0] == 'u';
    return 0;
}
