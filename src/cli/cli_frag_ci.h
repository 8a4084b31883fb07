/* cli_frag_ci.h - the confidence intervals of `isosweep fragility`: options, the run over the
 * cube (fragility_ci.h), and the printing of the fits with their intervals. Not installed. */
#ifndef ISOSWEEP_CLI_FRAG_CI_H
#define ISOSWEEP_CLI_FRAG_CI_H

#include <getopt.h>
#include <stddef.h>
#include <stdio.h>

#include "cli_select.h"
#include "isosweep/cube.h"
#include "isosweep/frag_ci.h"

/* The long options (letters 'L', 'B', 'S', 'N'), for a getopt_long table. */
#define ISW_CLI_FRAG_CI_OPTIONS                                                                    \
    {"ci-level", required_argument, NULL, 'L'}, {"replicates", required_argument, NULL, 'B'},      \
        {"seed", required_argument, NULL, 'S'},                                                    \
    {                                                                                              \
        "no-ci", no_argument, NULL, 'N'                                                            \
    }

/* The options and, after isw_cli_frag_ci, the intervals (ci NULL: none computed). */
typedef struct isw_cli_ci {
    isw_frag_ci_opts o;
    isw_frag_ci *ci; /* [ncases][ISW_FRAG_PER_CASE], owned (isw_free) */
    isw_frag_ci_method method;
    double secs;
} isw_cli_ci;
#define ISW_CLI_CI_INIT                                                                            \
    {                                                                                              \
        {ISW_FRAG_CI_LEVEL_DEFAULT, ISW_FRAG_CI_REPLICATES_DEFAULT, ISW_FRAG_CI_SEED_DEFAULT},     \
            NULL, ISW_FRAG_CI_NONE, 0.0                                                            \
    }

/* --ci-level, --replicates, --seed, --no-ci (option letters 'L', 'B', 'S', 'N'; --no-ci sets
 * replicates 0) into o. Returns 0, or -1 after a message. */
int isw_cli_frag_ci_option(int c, const char *arg, isw_frag_ci_opts *o);

/* The intervals (fragility_ci.h) into a new s->ci unless s->o.replicates is 0: when printing
 * only (nowrite) of the cases --case (case_i >= 0) or --where (wh) select, else of all. Sets
 * s->method and s->secs. Returns an exit code after a message. */
int isw_cli_frag_ci(const char *path, const isw_cube *cu, const isw_frag *fits, int nowrite,
                    long case_i, const isw_where *wh, int nwh, int threads, isw_cli_ci *s);

/* The summary line of the intervals (nothing when none were computed). */
void isw_cli_frag_ci_summary(FILE *fp, const isw_cli_ci *s);

/* The fits table: its header; the rows of case c (measure meas only when >= 0) from
 * fits[ncases][ISW_FRAG_PER_CASE] (ci, same shape; NULL: no intervals, printed as "-").
 * Case c's fits (and intervals) as one JSON object, after a comma unless first. */
void isw_cli_frag_table_header(void);
void isw_cli_frag_rows(const isw_frag *fits, const isw_frag_ci *ci, size_t c, int meas);
void isw_cli_frag_json_case(const isw_cube *cu, const isw_frag *fits, const isw_frag_ci *ci,
                            size_t c, int meas, int first);

#endif
