/* cli_iso.h - isolator parameters from command-line options. */
#ifndef ISOSWEEP_CLI_ISO_H
#define ISOSWEEP_CLI_ISO_H

#include "cli.h"
#include "isosweep/model.h"

/* Long options for the isolator, one per case parameter of ISW_ISO_PARAM_LIST and --g; append
 * to a command's option table (values are 1000 and up, isw_cli_iso_opt goes by the name). */
#define ISW_CLI_ISO_OPT_(key, field, ...) {key, required_argument, NULL, 1000 + ISW_ISO_##field},
#define ISW_CLI_ISO_LONGOPTS                                                                       \
    ISW_ISO_PARAM_LIST(ISW_CLI_ISO_OPT_)                                                           \
    {                                                                                              \
        "g", required_argument, NULL, 1000 + ISW_NISO_PARAMS                                       \
    }

/* If name is an isolator option, parse value into p and return 1; return 0 when it is not
 * one; -1 after printing an error. law_seen tracks --r/--vd exclusivity (start at 0). */
int isw_cli_iso_opt(const char *cmd, const char *name, const char *value, isw_iso *p,
                    int *law_seen);

/* After the options: the parameters of every law but p's that were not given are 0 (the
 * defaults are the constant law's: --vd alone leaves no r behind). */
void isw_cli_iso_finish(isw_iso *p, int law_seen);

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
