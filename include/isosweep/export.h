/* export.h - a cube's results as long CSV tables for spreadsheets, pandas and fragility/loss
 * tools (column names in docs/export.md; they are a contract):
 *
 *   counts   one row per case x level x measure x DS: the case's parameters, the level, the
 *            threshold, count, nrecords, p_exceed, failed, unsettled
 *   peaks    one row per case x record x level (the cube must keep peaks): one column per measure
 *   fits     one row per case x measure x DS: every per-fit dataset of /fragility (written by
 *            `isosweep fragility`), whatever the group holds, and the flag's meanings
 *   ranking  one row per case: the optimiser's objective, feasibility and rank (museum
 *            preset by default) at one level, with the 12 probabilities it used
 *
 * Numbers are written so that they read back to the same double (shortest round-trip form);
 * text fields are quoted per RFC 4180 when they need it. */
#ifndef ISOSWEEP_EXPORT_H
#define ISOSWEEP_EXPORT_H

#include <stddef.h>

#include "isosweep/status.h"

typedef enum isw_export_what {
    ISW_EXPORT_COUNTS,
    ISW_EXPORT_PEAKS,
    ISW_EXPORT_FITS,
    ISW_EXPORT_RANKING,
    ISW_EXPORT_NTABLES
} isw_export_what;

/* "counts", "peaks", "fits", "ranking"; NULL outside. */
const char *isw_export_name(int what);
/* Name -> table; -1 when s names none. */
int isw_export_parse(const char *s);

typedef struct isw_export_opts {
    int what;           /* one table, or -1: every table the cube has, into the folder out */
    const char *out;    /* a file (one table; NULL: stdout) or a folder (every table) */
    const char *preset; /* ranking: the optimiser's preset (NULL: museum) */
    double pga_g;       /* ranking: the level nearest this PGA (NaN: 0.8 g) */
} isw_export_opts;

typedef struct isw_export_result {
    char path[ISW_EXPORT_NTABLES][4096]; /* file written per table ("-" stdout, "" none) */
    size_t rows[ISW_EXPORT_NTABLES];
    int incomplete; /* the cube is not complete: its counts are partial */
    double pga_g;   /* ranking: the level used */
} isw_export_result;

/* Export the cube at path. One table: ISW_ERR_RANGE when the cube lacks it (peaks not kept,
 * no /fragility), naming what produces it. Every table: the folder is created when missing;
 * peaks and fits are left out (path "") when the cube lacks them. Files are written to
 * NAME.tmp and renamed, so a table is whole or absent. ISW_ERR_IO (with the path),
 * ISW_ERR_PARSE (not a cube), ISW_ERR_USAGE (unknown preset), ISW_ERR_NOMEM. */
isw_status isw_export(const char *path, const isw_export_opts *o, isw_export_result *res,
                      isw_err *err);

#endif
