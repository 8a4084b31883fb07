/* optimize_impl.h - the work of `isosweep optimize`, shared with `isosweep report` (which runs
 * both presets into its page). Not installed. */
#ifndef ISOSWEEP_OPTIMIZE_IMPL_H
#define ISOSWEEP_OPTIMIZE_IMPL_H

#include <stdio.h>

#include "cli_select.h"
#include "isosweep/cube.h"
#include "isosweep/optim.h"

typedef struct isw_optrun {
    const char *cube_path;
    isw_opt_spec spec;
    double pga_g;                    /* NaN: default (0.8 g, or the highest level below it) */
    double hazard_lo_g, hazard_hi_g; /* both NaN: no hazard range */
    int fitted;                      /* use /fragility */
    int rank_upper;          /* rank and constrain upper confidence bounds of the probabilities */
    long top;                /* rows of the ranked table */
    const char *csv_path;    /* every selected case, ranked first (NULL: none) */
    const char *pareto_path; /* the Pareto set (NULL: none) */
    isw_where where[ISW_WHERE_MAX];
    int nwhere;         /* 0: every case */
    int html;           /* text tables as HTML <table>s (report) */
    int json;           /* one JSON object to out instead of the text (the CSV files as usual) */
    const char *preset; /* the preset spec started from, for the JSON (NULL: none) */
    /* results */
    long best_case;    /* the top-ranked case, -1 when none is feasible */
    long closest_case; /* best_case, or when none is feasible the one that misses the
                          constraints least (-1: none) */
    size_t nfeasible, nfront;
} isw_optrun;

void isw_optrun_init(isw_optrun *o);

/* Rank, print the tables to out, write the CSV files. Prints its own diagnostics (prefix
 * "isosweep: CMD:") and returns an exit code. */
int isw_optrun_exec(const char *cmd, isw_optrun *o, const isw_cube *cu, FILE *out);

/* --rank point|upper into o->rank_upper; -1 after a message for anything else. */
int isw_optrun_parse_rank(const char *cmd, const char *arg, isw_optrun *o);

#endif
