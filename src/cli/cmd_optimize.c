/* cmd_optimize.c - `isosweep optimize CUBE.h5`: rank a cube's cases by an objective over the
 * exceedance probabilities (optim.h) at one PGA or over a hazard range, empirical (counts) or
 * fitted (/fragility), with constraints, and the Pareto set over the measures. The ranking
 * and the problem are optimize.h's, the printing cli_optrun.c's; this file parses the options. */
#include <getopt.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>

#include "cli.h"
#include "cli_cube.h"
#include "isosweep/optimize.h"
#include "optimize_impl.h"

#define CMD "optimize"

static void help(FILE *fp)
{
    char keys[128];
    isw_measure_keys(", ", keys, sizeof keys);
    fprintf(fp,
            "usage: isosweep optimize CUBE.h5 [--pga G | --hazard LO:HI] [--fitted] [--json]\n"
            "         [--preset museum|displacement] [--weights LIST] [--constraint C ...]\n"
            "         [--where 'K=100,...'] [--top N] [--csv FILE] [--pareto FILE.csv]\n\n"
            "Ranks the cases by J = sum of w * term over the exceedance probabilities of the\n"
            "measures (minimised), keeping the cases that satisfy every constraint, and\n"
            "prints the top cases with every parameter and the Pareto set (non-dominated cases\n"
            "in every measure) of the feasible cases.\n\n"
            "A term is P(M>DSk) (one damage state) or M alone / mean(M) (the mean over\n"
            "DS1..DS4 = expected number of exceeded damage states / 4); M is one of\n"
            "%s.\n\n"
            "  --pga G           probabilities at the cube level nearest G g (default 0.8, or\n"
            "                    the highest level when the cube stops below 0.8)\n"
            "  --hazard LO:HI    the mean probability over the cube's levels in [LO, HI] g\n"
            "  --rank point|upper  rank (and constrain) the probabilities themselves (point,\n"
            "                    the default) or upper confidence bounds of them (upper): with\n"
            "                    --fitted from /fragility's theta and beta bounds (the largest\n"
            "                    P over their box), elsewhere Clopper-Pearson on the counts\n"
            "  --fitted          probabilities from the fitted curves (/fragility, written by\n"
            "                    'isosweep fragility'): at exactly G, or at the same levels\n"
            "                    for --hazard; where a fit is not identifiable (NaN) the\n"
            "                    empirical value is used and counted\n"
            "  --preset P        museum: minimise P(acc>DS1) + 0.1 mean(acc) s.t.\n"
            "                    P(disp>DS4)<=0.10, P(resid>DS2)<=0.20;\n"
            "                    displacement: minimise mean(disp)+mean(resid) s.t.\n"
            "                    P(acc>DS3)<=0.50  (docs/optimize.md explains the numbers)\n"
            "  --weights LIST    the objective: 'acc>DS1=1,disp=0.5' (replaces the preset's)\n"
            "  --constraint C    'P(resid>DS1)<=0.05' (also <, >=, >, and 5%%); repeatable\n"
            "                    (added to the preset's)\n"
            "  --no-preset-constraints  drop the preset's constraints (keep its objective)\n"
            "  --where LIST      only the cases matching every KEY=VALUE (as in show)\n"
            "  --top N           rows of the ranked table (10)\n"
            "  --csv FILE        every selected case: rank (empty: infeasible), parameters,\n"
            "                    J, feasible, pareto, the 12 probabilities, 3 means\n"
            "  --pareto FILE     the Pareto set, same columns\n"
            "  --json            print one JSON object instead of the text: the cube, the\n"
            "                    probabilities' source, the objective and constraints\n"
            "                    applied, feasible (count), best (case or null), ranked (top\n"
            "                    N), closest (when none is feasible), the Pareto set\n\n"
            "What is applied: with none of --preset, --weights and --constraint, the museum\n"
            "preset; --preset P starts from P. Without --preset, --weights and --constraint\n"
            "are the whole problem: no preset constraint is added (the objective is museum's\n"
            "only when --weights is missing). The header line (and --json) states the\n"
            "objective and every constraint applied.\n\n"
            "Exit status: 0 with at least one feasible case; 3 when no case satisfies the\n"
            "constraints (the output then lists the closest to feasible, which are not\n"
            "solutions); 1 bad data or I/O; 2 usage.\n",
            keys);
}

typedef struct opt_args {
    const char *preset, *weights, *where;
    const char *cons[ISW_OPT_MAX_CONS];
    int ncons, drop_cons;
} opt_args;

/* --hazard LO:HI into o; 0, or -1 after the message. */
static int parse_hazard(const char *arg, isw_optrun *o)
{
    char *colon = strchr(arg, ':'), *e1 = NULL, *e2 = NULL;
    if (colon) {
        o->hazard_lo_g = strtod(arg, &e1);
        o->hazard_hi_g = strtod(colon + 1, &e2);
    }
    if (!colon || e1 != colon || e2 == colon + 1 || *e2 || !isfinite(o->hazard_lo_g) ||
        !isfinite(o->hazard_hi_g) || !(o->hazard_lo_g > 0) || !(o->hazard_hi_g >= o->hazard_lo_g)) {
        isw_cli_error(CMD, "--hazard '%s': not LO:HI with 0 < LO <= HI (g)", arg);
        return -1;
    }
    return 0;
}

/* One option into o / a; -1 to go on, else the exit code. */
static int parse_opt(int c, isw_optrun *o, opt_args *a)
{
    switch (c) {
    case 'h':
        help(stdout);
        return ISW_EXIT_OK;
    case 'p':
        if (isw_cli_double(CMD, "pga", optarg, &o->pga_g) != 0) return ISW_EXIT_USAGE;
        if (!(o->pga_g > 0)) {
            isw_cli_error(CMD, "--pga %g: must be > 0", o->pga_g);
            return ISW_EXIT_USAGE;
        }
        return -1;
    case 'H':
        return parse_hazard(optarg, o) != 0 ? ISW_EXIT_USAGE : -1;
    case 'f':
        o->fitted = 1;
        return -1;
    case 'k':
        return isw_optrun_parse_rank(CMD, optarg, o) != 0 ? ISW_EXIT_USAGE : -1;
    case 'P':
        a->preset = optarg;
        return -1;
    case 'w':
        a->weights = optarg;
        return -1;
    case 'c':
        if (a->ncons >= ISW_OPT_MAX_CONS) {
            isw_cli_error(CMD, "more than %d --constraint", ISW_OPT_MAX_CONS);
            return ISW_EXIT_USAGE;
        }
        a->cons[a->ncons++] = optarg;
        return -1;
    case 'N':
        a->drop_cons = 1;
        return -1;
    case 'W':
        a->where = optarg;
        return -1;
    case 't':
        if (isw_cli_long(CMD, "top", optarg, &o->top) != 0) return ISW_EXIT_USAGE;
        if (o->top < 0) {
            isw_cli_error(CMD, "--top %ld: must be >= 0", o->top);
            return ISW_EXIT_USAGE;
        }
        return -1;
    case 'C':
        o->csv_path = optarg;
        return -1;
    case 'R':
        o->pareto_path = optarg;
        return -1;
    case 'J':
        o->json = 1;
        return -1;
    default:
        help(stderr);
        return ISW_EXIT_USAGE;
    }
}

/* The options into o; -1 to go on, else the exit code. */
static int parse_args(int argc, char **argv, isw_optrun *o)
{
    static const struct option opts[] = {{"help", no_argument, NULL, 'h'},
                                         {"pga", required_argument, NULL, 'p'},
                                         {"hazard", required_argument, NULL, 'H'},
                                         {"fitted", no_argument, NULL, 'f'},
                                         {"rank", required_argument, NULL, 'k'},
                                         {"preset", required_argument, NULL, 'P'},
                                         {"weights", required_argument, NULL, 'w'},
                                         {"constraint", required_argument, NULL, 'c'},
                                         {"no-preset-constraints", no_argument, NULL, 'N'},
                                         {"where", required_argument, NULL, 'W'},
                                         {"top", required_argument, NULL, 't'},
                                         {"csv", required_argument, NULL, 'C'},
                                         {"pareto", required_argument, NULL, 'R'},
                                         {"json", no_argument, NULL, 'J'},
                                         {NULL, 0, NULL, 0}};
    opt_args a = {0};
    int c, rc;
    while ((c = getopt_long(argc, argv, "h", opts, NULL)) != -1)
        if ((rc = parse_opt(c, o, &a)) >= 0) return rc;
    if (isw_cli_one_cube(CMD, optind, argc) != ISW_EXIT_OK) return ISW_EXIT_USAGE;
    if (!isnan(o->pga_g) && !isnan(o->hazard_lo_g)) {
        isw_cli_error(CMD, "--pga and --hazard exclude each other");
        return ISW_EXIT_USAGE;
    }
    /* What is applied (optimize.h): the header, the JSON and the report print the set. */
    isw_err err = {0};
    if (isw_optimize_problem(a.preset, a.weights, a.cons, (size_t)a.ncons, a.drop_cons, &o->spec,
                             &o->preset, &err) != ISW_OK) {
        isw_cli_error(CMD, "%s", err.msg);
        return ISW_EXIT_USAGE;
    }
    if (a.where && isw_where_parse(CMD, a.where, o->where, &o->nwhere) != 0) return ISW_EXIT_USAGE;
    o->cube_path = argv[optind];
    return -1;
}

int isw_cmd_optimize(int argc, char **argv)
{
    isw_optrun o;
    isw_optrun_init(&o);
    int rc = parse_args(argc, argv, &o);
    if (rc >= 0) return rc;
    isw_cube *cu = NULL;
    rc = isw_cli_cube_open(CMD, o.cube_path, 1, &cu);
    if (rc != ISW_EXIT_OK) return rc;
    rc = isw_optrun_exec(CMD, &o, cu, stdout);
    if (rc == ISW_EXIT_OK && o.nfeasible == 0) rc = ISW_EXIT_INFEASIBLE;
    isw_cube_free(cu);
    return rc;
}
