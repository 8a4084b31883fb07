/* cli_iso.h - isolator parameters from command-line options. */
#ifndef ISOSWEEP_CLI_ISO_H
#define ISOSWEEP_CLI_ISO_H

#include "cli.h"
#include "isosweep/model.h"

/* Long options for the isolator; append to a command's option table (values are 1000+i). */
#define ISW_CLI_ISO_LONGOPTS                                                                       \
    {"mass", required_argument, NULL, 1000}, {"K", required_argument, NULL, 1001},                 \
        {"C", required_argument, NULL, 1002}, {"h1", required_argument, NULL, 1003},               \
        {"h0", required_argument, NULL, 1004}, {"mu0", required_argument, NULL, 1005},             \
        {"r", required_argument, NULL, 1006}, {"vd", required_argument, NULL, 1007},               \
    {                                                                                              \
        "g", required_argument, NULL, 1008                                                         \
    }

/* If name is an isolator option, parse value into p and return 1; return 0 when it is not
 * one; -1 after printing an error. law_seen tracks --r/--vd exclusivity (start at 0). */
int isw_cli_iso_opt(const char *cmd, const char *name, const char *value, isw_iso *p,
                    int *law_seen);

/* The options that describe case p to another isosweep command (forces, simulate), the
 * inverse of isw_cli_iso_opt: --mass --K --C --h1 --h0 --g, then the friction law's own
 * parameters only (--mu0 --r for the constant law, --vd for the variable law, whose mu(x)
 * does not depend on mu0). Values are printed with %.17g (exact round trip) into vals; the
 * option names and vals are appended to argv from argv[0]. Returns the number of entries
 * written (at most ISW_CLI_ISO_MAXARGV); argv is not NULL-terminated. */
#define ISW_CLI_ISO_MAXARGV 18
int isw_cli_iso_argv(const isw_iso *p, char vals[ISW_CLI_ISO_MAXARGV / 2][32], char **argv);

/* The help paragraph for these options. */
const char *isw_cli_iso_help(void);

#endif
