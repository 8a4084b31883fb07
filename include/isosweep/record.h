/* record.h - ground-motion records: PEER NGA .AT2 (both header styles), two-column "time acc"
 * text (uniform step required) and one-column text with a given dt, plus the record measures of
 * `isosweep records info` (PGV, PGD, Arias intensity, D5-95) and the record hash.
 *
 * Samples are kept in g (the file's unit times opts->unit_g). Every malformed file is an
 * ISW_ERR_PARSE whose message reads "path:line: what"; a failed load never returns a partial
 * record. All functions are thread-safe on distinct objects (no globals besides the allocation
 * test hook of status.h).
 *
 * Accepted text, all formats:
 *   - lines at most ISW_RECORD_MAX_LINE bytes (CR LF accepted), no NUL bytes, files at most
 *     ISW_RECORD_MAX_BYTES bytes and ISW_RECORD_MAX_NPTS samples (checked while reading, so a
 *     huge file is rejected without being held in memory);
 *   - numbers in decimal notation ("-.1234E-03", "1.5", "2e-4", Fortran "1.0D-03"); "nan",
 *     "inf" and overflowing values are rejected, as are hexadecimal floats.
 * AT2 (PEER NGA): lines 1-3 free text; line 4 either NGA-West2 style "NPTS=  5991, DT=   .0050 SEC"
 *   (case, spacing, ',' ':' '=' variants tolerated, NPTS and DT in either order) or the older
 *   style "5991 0.005 [text]" (npts then dt); then exactly NPTS samples, any number per line,
 *   separated by blanks. Fixed-width values that touch ("-.12E-03-.34E-03") are split when the
 *   first has an exponent. Blank lines are skipped.
 * TXT2: "time acc" per line, separated by blanks and/or one comma. Blank lines and lines whose
 *   first non-blank character is '#' are skipped. There is no free-text header line: a line of
 *   words is an error (prefix it with '#'). At least 2 samples; time strictly increasing and
 *   uniform: each time must lie within tol of the least-squares line through all times, where
 *   tol = 1e-6 dt + q(t), capped at dt/4; q(t) is the printed resolution of the column, the
 *   coarser of 10^-D (D the most decimals seen) and one unit in the P-th significant digit of t
 *   (P the most significant digits seen). The worst line is reported. This accepts times
 *   printed with %g or %.3f rounding and rejects a missing, doubled or visibly shifted sample.
 *   The record's dt_s is (t_last - t_first) / (n - 1), or the least-squares slope when the two
 *   differ by more than 1e-9 relative (coarsely rounded end times).
 * TXT1: one number per line (same comment rules); dt from opts->dt_s (required).
 * AUTO: the first line that is not blank or a comment decides: all numeric with 2 values ->
 *   TXT2, 1 value -> TXT1; text -> AT2 when line 4 is an AT2 header; anything else is
 *   ISW_ERR_PARSE "not a ground-motion record". AUTO reads the first lines twice, so the file
 *   must be seekable (a pipe needs an explicit format). */
#ifndef ISOSWEEP_RECORD_H
#define ISOSWEEP_RECORD_H

#include <stddef.h>
#include <stdint.h>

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
    ISW_FMT_TXT1,
    ISW_NFMTS /* the count: record.c's format table has a row for each */
} isw_record_format;

/* The unit of a text record's samples. ISW_UNIT_FACTOR: a bare factor to g (no name). */
typedef enum isw_record_unit {
    ISW_UNIT_G = 0,
    ISW_UNIT_MPS2,  /* m/s^2 */
    ISW_UNIT_CMPS2, /* cm/s^2 (gal) */
    ISW_UNIT_MMPS2, /* mm/s^2 */
    ISW_UNIT_FACTOR
} isw_record_unit;

typedef struct isw_record_opts {
    isw_record_format format;
    double dt_s;          /* sample step for ISW_FMT_TXT1 (required there, ignored elsewhere), s */
    double unit_g;        /* factor that turns the file's samples into g (1 for files in g); > 0 */
    isw_record_unit unit; /* the unit unit_g stands for, named in messages (ISW_UNIT_G) */
    double max_pga_g;     /* plausibility limit on the PGA as read, g; 0 means
                           * ISW_RECORD_MAX_PGA_G, INFINITY none */
    size_t max_npts;      /* sample limit; 0 means ISW_RECORD_MAX_NPTS (smaller values: tests) */
} isw_record_opts;

/* The default plausibility limit on a record's PGA as read, g. The strongest recorded ground
 * motions reach about 3-4 g; a PGA above this is a file read in the wrong unit far more often
 * than a real record, so it is an error unless the caller raises max_pga_g. */
#define ISW_RECORD_MAX_PGA_G 5.0

/* Largest record accepted, in samples (a guard against huge or runaway files). */
#define ISW_RECORD_MAX_NPTS ((size_t)1 << 26)
/* Largest record file accepted, in bytes. */
#define ISW_RECORD_MAX_BYTES ((long long)1 << 31)
/* Longest text line accepted, in bytes (without the line end). */
#define ISW_RECORD_MAX_LINE 4096

/* AUTO, dt 0, unit g (factor 1), max_pga_g 0 (the default limit), max_npts 0. */
isw_record_opts isw_record_opts_default(void);

/* The unit names every reader accepts: "g", "m/s2", "cm/s2" (also "gal"), "mm/s2"; -1 when
 * unknown. */
int isw_record_unit_parse(const char *name);
/* The canonical name of a unit ("g", "m/s2", "cm/s2", "mm/s2"; "factor" for ISW_UNIT_FACTOR). */
const char *isw_record_unit_name(isw_record_unit u);
/* Set o->unit and o->unit_g for a named unit with gravity g_mps2 (the factor turning one
 * sample into g: 1, 1/g, 0.01/g, 0.001/g). ISW_ERR_USAGE naming the accepted units when
 * name is unknown. */
isw_status isw_record_opts_unit(isw_record_opts *o, const char *name, double g_mps2, isw_err *err);
/* "g|m/s2|cm/s2|gal|mm/s2", for help texts and messages. */
#define ISW_RECORD_UNITS "g|m/s2|cm/s2|gal|mm/s2"

/* A format by its name (record.c's format table: "auto", "at2", ...); -1 when unknown. */
int isw_record_format_parse(const char *name);
/* The name of a format ("unknown" out of range). */
const char *isw_record_format_name(isw_record_format f);
/* 1 when isw_record_save writes the format. */
int isw_record_format_writable(isw_record_format f);
/* Every format's name (writable: only those isw_record_save writes) joined by sep, for help
 * texts and messages (cut to fit in s). */
typedef struct isw_record_format_text {
    char s[64];
} isw_record_format_text;
isw_record_format_text isw_record_formats(const char *sep, int writable);

/* Load a record file; its name is the file stem (basename without its last extension).
 * o may be NULL (defaults). On success *out is a new record owned by the caller
 * (isw_record_free). Errors: ISW_ERR_IO (cannot open/read: "path: reason"), ISW_ERR_PARSE
 * ("path:line: what": every malformed file, including dt <= 0 in a header, too many samples or
 * bytes), ISW_ERR_USAGE (bad opts: TXT1 without dt_s > 0, unit_g not > 0, max_pga_g < 0),
 * ISW_ERR_RANGE (a PGA as read above the plausibility limit: "path: PGA 474 g as read in g:
 * implausible (limit 5 g); is the file in cm/s^2? (unit = cm/s2)", naming the coarsest unit
 * that brings it within the limit), ISW_ERR_NOMEM. *out is NULL on failure. */
isw_status isw_record_load(const char *path, const isw_record_opts *o, isw_record **out,
                           isw_err *err);

/* Parse a record from memory (text need not be NUL-terminated); name is used in messages
 * ("name:line: what"), as the record's source, and its stem as the record's name. Same rules
 * and errors as isw_record_load. For tests and fuzzing. */
isw_status isw_record_parse(const char *text, size_t len, const char *name,
                            const isw_record_opts *o, isw_record **out, isw_err *err);

/* The format AUTO would choose for a file, reading only its first lines. ISW_ERR_PARSE when
 * the content is clearly not a record (the rules of AUTO above), ISW_ERR_IO when unreadable.
 * Used to skip non-record files (e.g. PEER's MetaData.txt) in a directory. */
isw_status isw_record_detect(const char *path, isw_record_format *fmt, isw_err *err);

/* Write a record as text: ISW_FMT_TXT2 ("time acc" lines, time = i * dt_s) or ISW_FMT_AT2
 * (NGA-West2 header, 5 values a line). Values are printed with the fewest digits (15-17) that
 * read back to the same double, so export then load gives identical samples. Written to
 * PATH.tmp and renamed; an existing PATH is an ISW_ERR_EXISTS unless overwrite is non-zero.
 * Errors: ISW_ERR_IO, ISW_ERR_EXISTS, ISW_ERR_USAGE (other formats). */
isw_status isw_record_save(const char *path, const isw_record *rec, isw_record_format fmt,
                           int overwrite, isw_err *err);

/* A new record owning copies of the given name, source and samples (acc_g NULL: zeros).
 * ISW_ERR_RANGE for dt_s not > 0 or npts outside 1..ISW_RECORD_MAX_NPTS; ISW_ERR_NOMEM. */
isw_status isw_record_create(const char *name, const char *source, double dt_s, const double *acc_g,
                             size_t npts, isw_record **out, isw_err *err);

void isw_record_free(isw_record *rec); /* NULL-safe */

/* Peak ground acceleration, max |acc_g| (g). */
double isw_record_pga_g(const isw_record *rec);

/* XXH3-64 of the record's content: dt_s, npts and the samples, as little-endian IEEE-754
 * bytes (the same on every machine). Name and source are not included, so a renamed copy
 * hashes the same; changing any sample's bits changes the hash. */
uint64_t isw_record_hash(const isw_record *rec);

/* Record measures, raw (no baseline correction, no filtering): the samples are taken as
 * piecewise linear in time, starting from rest (v = d = 0 at the first sample).
 *   pgv_mps   max |v|, v the exact integral of a (the trapezoid rule), m/s;
 *   pgd_m     max |d|, d the exact integral of that v (d += dt v + dt^2 (2 a_i + a_i+1) / 6), m;
 *   arias_mps Arias intensity pi / (2 g) * integral of a^2 dt (trapezoid rule on a^2), m/s;
 *   t5_s, t95_s  times (from the first sample) where the cumulative Arias integral reaches 5 %
 *             and 95 %, linear within a step; d5_95_s = t95_s - t5_s (all 0 for a zero record).
 * g_mps2 turns g into m/s^2 (ISW_G_MPS2 by default). Pure functions, no allocation. */
typedef struct isw_record_stats {
    size_t npts;
    double dt_s, duration_s; /* duration = (npts - 1) dt */
    double pga_g, pgv_mps, pgd_m, arias_mps;
    double t5_s, t95_s, d5_95_s;
} isw_record_stats;

double isw_record_pgv_mps(const isw_record *rec, double g_mps2);
double isw_record_pgd_m(const isw_record *rec, double g_mps2);
double isw_record_arias_mps(const isw_record *rec, double g_mps2);
/* D5-95 in s; t5_s and t95_s may be NULL. */
double isw_record_d5_95_s(const isw_record *rec, double *t5_s, double *t95_s);
void isw_record_stats_compute(const isw_record *rec, double g_mps2, isw_record_stats *out);

#endif
