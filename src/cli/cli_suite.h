/* cli_suite.h - the record set of the speed and accuracy commands (bench, accuracy), as the
 * arrays they take: isw_suite_standard (suite.h), records from a spec or the built-in synthetic
 * suite, each with its factor to the GB 50011 target (site III, group 1) at PGA 1 g. */
#ifndef ISOSWEEP_CLI_SUITE_H
#define ISOSWEEP_CLI_SUITE_H

#include <stddef.h>

#include "isosweep/record.h"
#include "isosweep/status.h"

/* spec (a file, folder, LIB.h5 or @LIST; NULL: `count` synthetic records). On success the
 * caller owns *recs (isw_records_free(*recs, *nrec)) and *factor (isw_free); on failure
 * both are NULL. */
isw_status isw_cli_suite_load(const char *spec, size_t count, isw_record ***recs, size_t *nrec,
                              double **factor, isw_err *err);

#endif
