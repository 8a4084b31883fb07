/* cli.h - the subcommands of the isosweep executable and their shared helpers. Each command
 * is int isw_cmd_NAME(int argc, char **argv) with argv[0] the command name; it returns the
 * process exit code (ISW_EXIT_*). Only rank 0 prints. */
#ifndef ISOSWEEP_CLI_H
#define ISOSWEEP_CLI_H

#include <stdio.h>

#include "isosweep/status.h"

enum {
    ISW_EXIT_OK = 0,
    ISW_EXIT_FAIL = 1,       /* runtime failure: bad input data, I/O, numerics */
    ISW_EXIT_USAGE = 2,      /* bad command line */
    ISW_EXIT_INFEASIBLE = 3, /* optimize: ran, but no case satisfies the constraints */
    ISW_EXIT_RESUMABLE = 75  /* stopped early by a signal; rerun the same command to resume */
};

int isw_cmd_simulate(int argc, char **argv);
int isw_cmd_forces(int argc, char **argv);
int isw_cmd_bench(int argc, char **argv);
int isw_cmd_records(int argc, char **argv);
int isw_cmd_run(int argc, char **argv);
int isw_cmd_show(int argc, char **argv);
int isw_cmd_records_info(int argc, char **argv);   /* cmd_records_io.c */
int isw_cmd_records_export(int argc, char **argv); /* cmd_records_io.c */
int isw_cmd_records_pack(int argc, char **argv);   /* cmd_records_io.c */
int isw_cmd_check(int argc, char **argv);
int isw_cmd_records_spectrum(int argc, char **argv); /* cmd_records_gm.c */
int isw_cmd_records_scale(int argc, char **argv);
int isw_cmd_records_synth(int argc, char **argv);
int isw_cmd_fragility(int argc, char **argv); /* cmd_fragility.c */
int isw_cmd_optimize(int argc, char **argv);  /* cmd_optimize.c */
int isw_cmd_report(int argc, char **argv);    /* cmd_report.c */
int isw_cmd_accuracy(int argc, char **argv);  /* cmd_accuracy.c */

/* "isosweep: CMD: message" on stderr. */
void isw_cli_error(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Strict number parsing of an option value: the whole string must be a finite number.
 * On failure prints "isosweep: CMD: --OPT: 'TEXT' is not a number" and returns -1. */
int isw_cli_double(const char *cmd, const char *opt, const char *text, double *out);
int isw_cli_long(const char *cmd, const char *opt, const char *text, long *out);

/* Map a library status to an exit code (usage errors -> 2, others -> 1). */
int isw_cli_exit_for(isw_status st);

/* Print a JSON string literal (quoted, escaped) to fp. */
void isw_cli_json_string(FILE *fp, const char *s);

#endif
