/* reclib.h - HDF5 record libraries (a suite of records in one file) and the general record
 * loader (recsrc.h) that accepts a record file, a library, one of its records, a folder, a list
 * or a synth: string.
 *
 * Library layout (HDF5, version 1 of "isosweep-reclib"):
 *   /                  attributes: format = "isosweep-reclib" (string), format_version = 1,
 *                      count (int64), and the caller's generation attributes (isw_reclib_attr)
 *   /names             1-D fixed-length string dataset: the record names in the order written
 *                      (reading returns this order)
 *   /records/NAME      group with attributes dt_s (float64, s), npts (int64), source (string)
 *   /records/NAME/acc_g  1-D float64 dataset, samples in g, chunked and deflated
 *
 * All functions return ISW_OK or an error with a message naming the file: ISW_ERR_IO (HDF5 or
 * file system failure, not a library), ISW_ERR_PARSE (inconsistent library content),
 * ISW_ERR_EXISTS, ISW_ERR_USAGE, ISW_ERR_NOMEM, and the record readers' errors. HDF5's own
 * error printing is switched off by these functions. Not thread-safe (serial HDF5). */
#ifndef ISOSWEEP_RECLIB_H
#define ISOSWEEP_RECLIB_H

#include <stddef.h>

#include "isosweep/record.h"
#include "isosweep/status.h"

typedef enum isw_reclib_attr_kind {
    ISW_RECLIB_ATTR_STRING,
    ISW_RECLIB_ATTR_DOUBLE,
    ISW_RECLIB_ATTR_INT
} isw_reclib_attr_kind;

/* A root attribute of a library, e.g. {"seed", ISW_RECLIB_ATTR_INT, .i = 1}. Borrowed. */
typedef struct isw_reclib_attr {
    const char *name;
    isw_reclib_attr_kind kind;
    const char *s; /* ISW_RECLIB_ATTR_STRING */
    double d;      /* ISW_RECLIB_ATTR_DOUBLE */
    long long i;   /* ISW_RECLIB_ATTR_INT */
} isw_reclib_attr;

#define ISW_RECLIB_OVERWRITE 1u /* isw_reclib_write: replace an existing file */

/* Write n records (borrowed) and nattrs root attributes (attrs may be NULL when 0) to a new
 * library at path. Written to PATH.tmp, synced and renamed, so a crash leaves no torn library;
 * an existing path is ISW_ERR_EXISTS unless flags has ISW_RECLIB_OVERWRITE. Record names must
 * be unique, non-empty and free of '/', ':' and control characters (ISW_ERR_USAGE), attribute
 * names must not be format, format_version or count. n may be 0. */
isw_status isw_reclib_write(const char *path, const isw_record *const *recs, size_t n,
                            const isw_reclib_attr *attrs, size_t nattrs, unsigned flags,
                            isw_err *err);

/* All records of a library in the written order. On success *out is a new array of *n new
 * records, released with isw_records_free; on failure *out is NULL and *n 0. Each record's
 * source is "PATH:NAME". */
isw_status isw_reclib_read_all(const char *path, isw_record ***out, size_t *n, isw_err *err);

/* One record by name; ISW_ERR_PARSE "PATH: no record 'NAME'" when absent. */
isw_status isw_reclib_read_one(const char *path, const char *name, isw_record **out, isw_err *err);

/* The names of a library's records in order: *names is a new array of *n new strings, released
 * with isw_reclib_names_free. */
isw_status isw_reclib_names(const char *path, char ***names, size_t *n, isw_err *err);
void isw_reclib_names_free(char **names, size_t n);

/* Read one root attribute. For strings *s_out receives a new string (isw_free); numeric
 * attributes fill *d_out (as double) and *i_out (as integer when integral); pointers may be
 * NULL. ISW_ERR_PARSE when absent. *kind_out (may be NULL) tells which it was. */
isw_status isw_reclib_attr_read(const char *path, const char *name, isw_reclib_attr_kind *kind_out,
                                char **s_out, double *d_out, long long *i_out, isw_err *err);

/* Non-zero when path is an HDF5 file (by its signature). */
int isw_reclib_is_library(const char *path);

/* Load the records a spec names: isw_recsrc_load (recsrc.h: the source strings and the folder
 * rule) with text options o (NULL: defaults) and no filters. On success *out is a new array of
 * *n >= 1 new records (isw_records_free); on failure *out is NULL and *n 0. */
isw_status isw_records_load(const char *spec, const isw_record_opts *o, isw_record ***out,
                            size_t *n, isw_err *err);
void isw_records_free(isw_record **recs, size_t n); /* NULL-safe */

/* Exactly one record (isw_recsrc_open): a record file, LIB.h5:NAME, synth:...:I (a library
 * with a single record also serves). ISW_ERR_USAGE when the spec names several records. */
isw_status isw_record_open(const char *spec, const isw_record_opts *o, isw_record **out,
                           isw_err *err);

#endif
