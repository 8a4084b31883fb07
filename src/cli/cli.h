/* cli.h - the subcommands of the isosweep executable and their shared helpers. Each command
 * is int isw_cmd_NAME(int argc, char **argv) with argv[0] the command name; it returns the
 * process exit code (ISW_EXIT_*). Only rank 0 prints. */
#ifndef ISOSWEEP_CLI_H
#define ISOSWEEP_CLI_H

#include <stddef.h>
#include <stdio.h>

#include "isosweep/json.h"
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
int isw_cmd_records_info(int argc, char **argv);   /* cmd_records_info.c */
int isw_cmd_records_export(int argc, char **argv); /* cmd_records_io.c */
int isw_cmd_records_pack(int argc, char **argv);   /* cmd_records_io.c */
int isw_cmd_check(int argc, char **argv);
int isw_cmd_records_spectrum(int argc, char **argv); /* these three: cmd_records_NAME.c */
int isw_cmd_records_scale(int argc, char **argv);
int isw_cmd_records_synth(int argc, char **argv);
int isw_cmd_fragility(int argc, char **argv); /* cmd_fragility.c */
int isw_cmd_optimize(int argc, char **argv);  /* cmd_optimize.c */
int isw_cmd_report(int argc, char **argv);    /* cmd_report.c */
int isw_cmd_accuracy(int argc, char **argv);  /* cmd_accuracy.c */
int isw_cmd_export(int argc, char **argv);    /* cmd_export.c */

/* --status-file: rank 0's exit status as three digits in PATH, for launchers that report
 * another (mpirun exits 1 after SIGTERM). open writes 001 until put says otherwise; a path that
 * cannot be written is said and ignored. put is async-signal-safe, a no-op without open. */
void isw_cli_status_open(const char *cmd, const char *path);
void isw_cli_status_put(int rc);

/* "isosweep: CMD: message" on stderr. */
void isw_cli_error(const char *cmd, const char *fmt, ...) __attribute__((format(printf, 2, 3)));

/* Strict number parsing of an option value: the whole string must be a finite number.
 * On failure prints "isosweep: CMD: --OPT: 'TEXT' is not a number" and returns -1. */
int isw_cli_double(const char *cmd, const char *opt, const char *text, double *out);
int isw_cli_long(const char *cmd, const char *opt, const char *text, long *out);

/* The record-reading options every command that reads records accepts, spelled the same:
 * --unit UNIT (g|m/s2|cm/s2|gal|mm/s2), --max-pga G (the plausibility limit on a record's PGA
 * as read, g), and the deprecated --unit-g FACTOR. Call isw_cli_unit_opt for each option as
 * it is parsed (opt without dashes), then isw_cli_unit_apply once with the gravity that turns
 * m/s^2 into g. Both return 0, or -1 after a message. ISW_CLI_UNIT_HELP is their help text. */
typedef struct isw_record_opts isw_record_opts;
typedef struct isw_cli_unit {
    const char *unit; /* --unit as given, NULL when absent */
    int factor_given; /* --unit-g seen */
} isw_cli_unit;
int isw_cli_unit_opt(const char *cmd, const char *opt, const char *arg, isw_cli_unit *u,
                     isw_record_opts *o);
int isw_cli_unit_apply(const char *cmd, const isw_cli_unit *u, double g_mps2, isw_record_opts *o);
#define ISW_CLI_UNIT_HELP                                                                          \
    "  --unit U      unit of a text record's samples: g, m/s2, cm/s2 (or gal), mm/s2 (g)\n"        \
    "  --max-pga G   refuse a record whose PGA as read exceeds G g (5: above it the file is\n"     \
    "                almost surely in another unit; the message names the likely one)\n"           \
    "  --unit-g X    deprecated: a bare factor turning the samples into g (use --unit)\n"

/* Map a library status to an exit code (usage errors -> 2, others -> 1). */
int isw_cli_exit_for(isw_status st);

/* JSON string literals: isw_json_string (json.h). */

/* Print v[0..n) to fp as a JSON array of %.9g numbers. */
void isw_cli_json_array(FILE *fp, const double *v, size_t n);

/* The record-reading options of records info, export and pack: c is 'f' (--format or
 * --in-format), 'd' (--dt), 'U' (--unit), 'P' (--max-pga) or another (--unit-g). Returns 0, or
 * -1 after a message. */
int isw_cli_record_opt(const char *cmd, int c, const char *arg, isw_record_opts *o,
                       isw_cli_unit *u);

#endif
