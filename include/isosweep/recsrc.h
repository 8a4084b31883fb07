/* recsrc.h - the one resolver of record sources: every command that accepts records (a job's
 * [records], records info/export/pack, simulate, bench, accuracy) turns its source string into
 * records here, by the same rules (docs/records.md).
 *
 * A source string (SPEC) is one of:
 *   FILE         one record file (.AT2, two-column or one-column text; isw_record_load);
 *   LIB.h5       all records of an HDF5 record library (any HDF5 file, whatever its name);
 *   LIB.h5:NAME  one record of a library;
 *   DIR          a folder, scanned by the folder rule below;
 *   @LIST        a text file naming one SPEC per line (not another @LIST), relative to the
 *                list's folder; blank lines and '#' comments skipped;
 *   synth:KEYS[:I]  the built-in synthetic suite (all of it, or its record at 0-based position
 *                I, named synth-(I+1)); KEYS are comma-separated key=value pairs, each optional:
 *                seed (1), count (20), site (III), group (1), damping (0.05), beyond_6s
 *                (extend|clamp|none) for the GB 50011 target, or target=FILE (a period/Sa
 *                table without ',' in its path) instead. This is the string a run writes to
 *                the cube's /records/source for each synthetic record, so that record can be
 *                regenerated anywhere a record is accepted.
 *
 * The folder rule: hidden names (a leading '.'), subfolders and anything not a regular file
 * are ignored; include/exclude patterns (when given) select by file name; of the rest, a name
 * ending in .AT2 (any case) must be a record (a malformed one is an error); a name ending in
 * .txt or .dat (any case) is read unless its first data line is text without an AT2 header
 * (isw_record_detect: "clearly not a record", e.g. PEER's MetaData.txt), when it is skipped
 * (whatever the format, except at2: then it must be an AT2 record);
 * any other name (README, .md, .csv, .h5, ...) is skipped. Skipped files are told to the
 * caller's note function (verbose output), never an error. The records are used in byte order
 * of their file names. A folder without records is ISW_ERR_PARSE.
 *
 * Every record read from text is checked by the record reader (record.h): a PGA as read above
 * opts.rec.max_pga_g (5 g by default) is an error naming the file and the likely unit.
 * Not thread-safe (HDF5, and the FFTW planner for synth). */
#ifndef ISOSWEEP_RECSRC_H
#define ISOSWEEP_RECSRC_H

#include <stddef.h>
#include <stdint.h>

#include "isosweep/job.h"
#include "isosweep/record.h"
#include "isosweep/spectrum.h"
#include "isosweep/status.h"

/* Told of each file a folder scan skips: its path and why ("not a record file name", "not a
 * ground-motion record: ..."). */
typedef void (*isw_recsrc_note_fn)(void *user, const char *path, const char *why);

typedef struct isw_recsrc_opts {
    isw_record_opts rec;  /* how text records are read (format, dt, unit, max_pga_g) */
    char *const *include; /* glob patterns: a folder's file names, a library's record */
    size_t ninclude;      /* names (0: all) */
    char *const *exclude; /* patterns skipped after include */
    size_t nexclude;
    isw_recsrc_note_fn skipped; /* may be NULL */
    void *user;
} isw_recsrc_opts;

/* Defaults: isw_record_opts_default, no patterns, no note. */
isw_recsrc_opts isw_recsrc_opts_default(void);

/* The records SPEC names, in order (a folder's in byte order of the names, a library's in its
 * written order, a list's in its lines' order). o may be NULL. On success *out is a new array
 * of *n >= 1 records (isw_records_free); on failure *out is NULL, *n 0 and the message names the
 * file (and a list's line). Errors: ISW_ERR_IO (missing or unreadable), ISW_ERR_PARSE (not a
 * record, empty folder/list/selection, malformed synth: string), ISW_ERR_RANGE (implausible
 * PGA; synth generation), ISW_ERR_NOMEM. */
isw_status isw_recsrc_load(const char *spec, const isw_recsrc_opts *o, isw_record ***out, size_t *n,
                           isw_err *err);

/* Exactly one record: ISW_ERR_USAGE when SPEC names several (use LIB.h5:NAME, synth:...:I). */
isw_status isw_recsrc_open(const char *spec, const isw_recsrc_opts *o, isw_record **out,
                           isw_err *err);

/* The record files of a FILE, DIR or @LIST spec by the same rules, without reading the records
 * (the folder rule reads only first lines). *paths is owned by the caller (isw_recsrc_paths_free).
 * ISW_ERR_USAGE when SPEC (or a list line) names a library or synth: (those are not files). */
isw_status isw_recsrc_files(const char *spec, const isw_recsrc_opts *o, char ***paths, size_t *n,
                            isw_err *err);
void isw_recsrc_paths_free(char **paths, size_t n);

/* The synthetic suite a synth: string names. */
typedef struct isw_recsrc_synth {
    isw_synth_model model; /* the generator; a string without model= is the matched suite */
    uint64_t seed;
    size_t count;
    double dt_s;             /* boore03: the sample step (0.01) */
    isw_site_class site;     /* GB 50011 target (when target_file is NULL) */
    int group;               /* design group 1..3 */
    double damping;          /* of the target and of the matched spectra */
    isw_gb_tail beyond_6s;   /* GB 50011 beyond 6 s */
    const char *target_file; /* a period/Sa table instead of GB 50011; borrowed; NULL: none */
    isw_peak_mode peak;      /* the spectral peak convention the matching uses */
    double lowcut_hz;        /* matched: the low-cut of every pass (0.05; 0: none) */
    size_t check_periods;    /* matched: the dense band-check grid (391; 0: none) */
} isw_recsrc_synth;

/* The defaults of a synth: string (model matched, seed 1, count 20, dt 0.01, GB 50011 III group
 * 1, 0.05, constant_sd, sub-steps, low-cut 0.05 Hz, 391 check periods). */
isw_recsrc_synth isw_recsrc_synth_default(void);

/* A job's [records] as the resolver sees them. Files or library: the SPEC (path_abs, '@' first
 * for a list; a new string, isw_free; NULL when out of memory or synth) and the options (text
 * options and include/exclude, borrowed from the job). Synth: the suite, with the job's target
 * (target_file borrowed from the job). */
char *isw_recsrc_job_spec(const isw_job *job);
isw_recsrc_opts isw_recsrc_job_opts(const isw_job *job);
isw_recsrc_synth isw_recsrc_job_synth(const isw_job *job);

/* Generate the suite matched to tgt (the target sy describes, built by the caller) and set
 * each record's source to its synth: string. *recs is a new array of sy->count records
 * (isw_records_free). Errors: isw_synth_suite's, ISW_ERR_NOMEM. */
isw_status isw_recsrc_synth_suite(const isw_recsrc_synth *sy, const isw_target *tgt,
                                  isw_record ***recs, isw_err *err);

/* The synth: string of record i of the suite: model, seed and count always; for boore03 dt when
 * not 0.01 s (its records depend on nothing else); for the matched suite its generator's choices
 * always (the target's tail or target=FILE, peak, lowcut, check_periods) and site, group and
 * damping when not GB 50011 III, 1, 0.05. Returns the length snprintf would write. */
int isw_recsrc_synth_source(const isw_recsrc_synth *sy, size_t i, char *buf, size_t len);

#endif
