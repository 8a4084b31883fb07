/* record.h - ground-motion records: PEER NGA .AT2 (both header styles), two-column "time acc"
 * text (uniform step required) and one-column text with a given dt. Samples are kept in the
 * file's unit converted to g. Every malformed input is an ISW_ERR_PARSE with "path:line: what";
 * never a partial record. */
#ifndef ISOSWEEP_RECORD_H
#define ISOSWEEP_RECORD_H

#include <stddef.h>

#include "isosweep/status.h"

typedef struct isw_record {
    char *name;    /* short name (file stem, or the library's record name); owned */
    char *source;  /* where it came from: a path, or LIB.h5:NAME; owned */
    double dt_s;   /* uniform sample step */
    size_t npts;   /* number of samples, >= 1 */
    double *acc_g; /* samples in g (64-byte aligned); owned */
} isw_record;

typedef enum isw_record_format {
    ISW_FMT_AUTO = 0, /* by content: NGA header -> AT2; two numbers a line -> TXT2; one -> TXT1 */
    ISW_FMT_AT2,
    ISW_FMT_TXT2,
    ISW_FMT_TXT1
} isw_record_format;

typedef struct isw_record_opts {
    isw_record_format format;
    double dt_s;   /* sample step for ISW_FMT_TXT1 (required there, ignored elsewhere) */
    double unit_g; /* factor that turns the file's samples into g (1 for files in g) */
} isw_record_opts;

/* AUTO, dt 0, unit 1. */
isw_record_opts isw_record_opts_default(void);

/* Parse "auto", "at2", "txt2", "txt1"; -1 when unknown. */
int isw_record_format_parse(const char *name);

/* Load a record file. Errors: ISW_ERR_IO (cannot open/read), ISW_ERR_PARSE (with path:line),
 * ISW_ERR_RANGE (dt <= 0, too many samples), ISW_ERR_NOMEM. *out is NULL on failure. */
isw_status isw_record_load(const char *path, const isw_record_opts *o, isw_record **out,
                           isw_err *err);

/* Parse a record from memory; name is used in messages ("name:line: what") and as the
 * record's source. For tests and fuzzing. */
isw_status isw_record_parse(const char *text, size_t len, const char *name,
                            const isw_record_opts *o, isw_record **out, isw_err *err);

/* A new record owning copies of the given name, source and samples. */
isw_status isw_record_create(const char *name, const char *source, double dt_s,
                             const double *acc_g, size_t npts, isw_record **out, isw_err *err);

void isw_record_free(isw_record *rec); /* NULL-safe */

/* Peak ground acceleration, max |acc_g| (g). */
double isw_record_pga_g(const isw_record *rec);

/* Largest record accepted, in samples (a guard against huge or runaway files). */
#define ISW_RECORD_MAX_NPTS ((size_t)1 << 26)

#endif
