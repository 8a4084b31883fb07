/* cli_target.h - the target options `records scale` and `records synth` share (--target,
 * --target-file, --site, --group, --damping, --pga, --tail, --peak), their help text, and the
 * --peak parser `records spectrum` uses too. */
#ifndef ISOSWEEP_CLI_TARGET_H
#define ISOSWEEP_CLI_TARGET_H

#include "isosweep/records.h"
#include "isosweep/spectrum.h"

typedef struct isw_cli_target {
    isw_records_target t; /* what the app makes the target from */
    isw_peak_mode peak;   /* how the records' spectra take their peak */
} isw_cli_target;

/* GB 50011 III, group 1, 5 %, 1 g, the default tail; sub-step peaks. */
isw_cli_target isw_cli_target_default(void);

/* The getopt_long entries of the target options (their values 1001..1008), for an option
 * table's initialiser. */
#define ISW_CLI_TARGET_LONGOPTS                                                                    \
    {"target", required_argument, NULL, 1001}, {"target-file", required_argument, NULL, 1002},     \
        {"site", required_argument, NULL, 1003}, {"group", required_argument, NULL, 1004},         \
        {"damping", required_argument, NULL, 1005}, {"pga", required_argument, NULL, 1006},        \
        {"tail", required_argument, NULL, 1007},                                                   \
    {                                                                                              \
        "peak", required_argument, NULL, 1008                                                      \
    }

/* The help text of the target options. */
const char *isw_cli_target_help(void);

/* 1 if option c (arg its value) was a target option, now in *t; 0 if it was not; -1 after a
 * message on a bad value. */
int isw_cli_target_opt(const char *cmd, int c, const char *arg, isw_cli_target *t);

/* --peak sub-steps|in-step; 0, or -1 after a message. */
int isw_cli_peak(const char *cmd, const char *arg, isw_peak_mode *out);

#endif
