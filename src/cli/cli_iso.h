/* cli_iso.h - isolator parameters from command-line options. */
#ifndef ISOSWEEP_CLI_ISO_H
#define ISOSWEEP_CLI_ISO_H

#include "cli.h"
#include "isosweep/model.h"

/* Long options for the isolator, one per case parameter of ISW_ISO_PARAM_LIST, --g and --law;
 * append to a command's option table (values are 1000 and up, isw_cli_iso_opt goes by the
 * name). */
#define ISW_CLI_ISO_OPT_(key, field, ...) {key, required_argument, NULL, 1000 + ISW_ISO_##field},
#define ISW_CLI_ISO_LONGOPTS                                                                       \
    ISW_ISO_PARAM_LIST(ISW_CLI_ISO_OPT_){"g", required_argument, NULL, 1000 + ISW_NISO_PARAMS},    \
    {                                                                                              \
        "law", required_argument, NULL, 1001 + ISW_NISO_PARAMS                                     \
    }

/* What the options said about the friction law, for isw_cli_iso_finish (zero-initialise). */
typedef struct isw_cli_iso_seen {
    int law;         /* --law's law + 1; 0: not given */
    unsigned params; /* bit i: case parameter i was given */
} isw_cli_iso_seen;

/* If name is an isolator option, parse value into p (or seen, for --law) and return 1; return
 * 0 when it is not one; -1 after printing an error (an unknown --law names the laws). */
int isw_cli_iso_opt(const char *cmd, const char *name, const char *value, isw_iso *p,
                    isw_cli_iso_seen *seen);

/* After the options, p's friction law: --law's; without --law, the first law of schema.h's
 * table that uses every law parameter given (--r: the first law taking r), or p's own (the
 * default case's) when none was given. A law's own parameter given to a law that does not use
 * it is an error naming the option (mu0 is accepted by every law, as in a job's grid). The
 * parameters owned by other laws that were not given are then 0 (the defaults are the default
 * law's: --vd alone leaves no r behind). 0, or -1 after printing an error. */
int isw_cli_iso_finish(const char *cmd, isw_iso *p, const isw_cli_iso_seen *seen);

/* The options that describe case p to another isosweep command (forces, simulate), the
 * inverse of isw_cli_iso_opt: --mass --K --C --h1 --h0 --g, --law KEY, then the parameters that
 * enter the law only (isw_law_uses: for a law that ignores mu0, no --mu0). Values are printed
 * with %.17g (exact round trip) into vals; the option names, the law's key and vals are
 * appended to argv from argv[0]. Returns the number of entries written (at most
 * ISW_CLI_ISO_MAXARGV); argv is not NULL-terminated. */
#define ISW_CLI_ISO_MAXARGV (2 * (ISW_NISO_PARAMS + 2))
int isw_cli_iso_argv(const isw_iso *p, char vals[ISW_CLI_ISO_MAXARGV / 2][32], char **argv);

/* The help paragraph for these options. */
const char *isw_cli_iso_help(void);

#endif
