/* job.h - sweep definitions: the job file (docs/job-format.md), an INI text read with inih and
 * validated in full before any work starts, expanded into an owning isw_job: the case list
 * (MODEL.md "The paper's parameter space"), the record suite, the target spectrum and scaling
 * rule, the intensity levels, the damage states (paper Table 2), integration and output options,
 * and a hash of the job's effective content for resume checks.
 *
 * Case order (the cube's case axis): grids in file order; inside a grid the Cartesian product
 * with mu0 outermost, then C, then K, then the (h1, h0) pairs in the order written (or h1 outer,
 * h0 inner for h1 = LIST / h0 = LIST), and r (law = const) or vd (law = variable) innermost.
 * A case equal in every parameter to an earlier one (from another grid) is dropped: the list is
 * the union, each case keeping its first position. Neighbouring cases therefore differ first in
 * the friction increment, which changes the cost of an analysis least.
 *
 * Thread-safety: a parsed job is immutable; all functions may run concurrently on distinct jobs
 * and the accessors on one job. inih is used only through its reentrant stream interface. */
#ifndef ISOSWEEP_JOB_H
#define ISOSWEEP_JOB_H

#include <stddef.h>
#include <stdint.h>

#include "isosweep/kernel.h"
#include "isosweep/model.h"
#include "isosweep/record.h"
#include "isosweep/spectrum.h"
#include "isosweep/status.h"

#define ISW_JOB_MAX_LIST ((size_t)100000)    /* values in one list after ranges expand */
#define ISW_JOB_MAX_CASES ((size_t)10000000) /* cases of one job, all grids */
#define ISW_JOB_MAX_LEVEL_G 3.0 /* highest level, g, unless [levels] max_level says more */

typedef enum isw_recsrc {
    ISW_RECSRC_SYNTH = 0,  /* the built-in synthetic suite (count, seed) */
    ISW_RECSRC_FILES = 1,  /* a directory, one file, or @LIST (a file naming one record a line) */
    ISW_RECSRC_LIBRARY = 2 /* an HDF5 record library LIB.h5 */
} isw_recsrc;

/* The built-in suite's generator (source = synth; key model). */
typedef enum isw_synth_model {
    ISW_SYNTH_BOORE03 = 0, /* "boore03": the stochastic method (stochastic.h), the default */
    ISW_SYNTH_MATCHED = 1  /* "matched": spectrum-compatible records (synth.h) */
} isw_synth_model;

typedef struct isw_job_records {
    isw_recsrc source;
    isw_synth_model model; /* synth */
    size_t count;         /* synth: records generated (>= 1); 0 for files/library (known on load) */
    uint64_t seed;        /* synth */
    double lowcut_hz;     /* synth: the matched generator's zero-phase low-cut (0.05; 0 none) */
    size_t check_periods; /* synth: its check periods over the band (391; 0 none) */
    char *path;           /* files/library: as written, without a leading '@'; NULL for synth */
    char *path_abs;       /* path resolved against the job file's folder; NULL for synth */
    int is_list;          /* files: path is a list file (written path = @LIST) */
    char **include;       /* glob patterns of file names (directory) or record names (library) */
    size_t ninclude;      /* 0: everything */
    char **exclude;       /* glob patterns skipped after include */
    size_t nexclude;
    isw_record_opts opts; /* files: format, dt_s (txt1/auto), unit and unit_g, max_pga_g */
} isw_job_records;

typedef enum isw_site_class {
    ISW_SITE_I0 = 0,
    ISW_SITE_I1 = 1,
    ISW_SITE_II = 2,
    ISW_SITE_III = 3,
    ISW_SITE_IV = 4
} isw_site_class;

typedef struct isw_job_target {
    isw_target_kind kind;      /* ISW_TARGET_GB50011, or ISW_TARGET_TABLE (a file) */
    isw_site_class site_class; /* gb50011 */
    int design_group;          /* gb50011: 1..3 */
    double damping;            /* ratio of critical, 0 < damping < 1 (default 0.05) */
    isw_gb_tail beyond_6s;     /* gb50011 (spectrum.h; default ISW_GB_TAIL_DEFAULT) */
    char *file;                /* file: as written; NULL for gb50011 */
    char *file_abs;            /* file resolved against the job file's folder */
} isw_job_target;

typedef enum isw_period_grid { ISW_PGRID_LOG = 0, ISW_PGRID_UNIFORM = 1 } isw_period_grid;

typedef struct isw_job_scaling {
    isw_scale_method method;
    double band_lo_s, band_hi_s; /* logls: period band (default 0.1-6 s) */
    size_t periods;              /* logls: periods in the band (default 100) */
    isw_period_grid grid;        /* logls: spacing (default log) */
    double t1_s;                 /* sat1, sa: the period T1; 0 otherwise */
    isw_peak_mode peak;          /* the records' spectral peak (default ISW_PEAK_SUBSTEPS); also
                                  * the built-in suite's matching */

    double min_factor, max_factor; /* limits on factor x level (scale.h); 0: none */
    int drop_outside;              /* 1: a record outside them is dropped, 0: refused */
} isw_job_scaling;

/* Damage-state measures (ISW_MEASURE_*, ISW_NMEASURES, ISW_NDS): schema.h's ISW_MEASURE_LIST,
 * in the order of ds[][] and of the cube's measure axis. */
#include "isosweep/schema.h"

typedef struct isw_job {
    char *text; /* the job file verbatim (NUL-terminated copy of what was parsed) */
    size_t text_len;
    char *path;    /* as given to parse/load ("<string>" when none) */
    char *dir;     /* folder of path, against which relative paths were resolved ("." if none) */
    char *name;    /* [job] name, default the file name without ".job" ("job" without a path) */
    double mass_t; /* [job] mass, also in every case */
    double g_mps2; /* [job] g, also in every case */

    isw_iso *cases;    /* ncases expanded cases, in case order (see top of this file) */
    size_t *case_grid; /* per case: index into grids[] of the grid that produced it */
    size_t ncases;
    char **grids; /* grid names in file order */
    size_t ngrids;
    size_t nduplicates; /* cases dropped because an earlier grid already had them */
    /* [job] case_stride / case_offset: a sample of the case list (a cheap run that stands in
     * for the whole job, tools/sample-run): of the union's cases, those at positions
     * case_offset, case_offset + case_stride, ... are kept, in order. Default 1 and 0 (all). */
    size_t case_stride, case_offset;
    size_t ncases_full; /* cases of the union before sampling (ncases when not sampled) */

    isw_job_records records;
    isw_job_target target;
    isw_job_scaling scaling;

    double *levels_g; /* levels (g), strictly increasing, > 0: the target's PGA, or each
                       * record's Sa(T1) with scaling method sa */
    size_t nlevels;

    double ds[ISW_NMEASURES][ISW_NDS]; /* thresholds in each measure's unit; strictly increasing */

    isw_kopts kopts;              /* integration: method, substeps, tail_s */
    int keep_peaks;               /* 1: per-analysis peaks are written */
    double checkpoint_interval_s; /* the most finished work a kill -9 may lose */
    size_t cases_per_item;        /* cases in one work item */

    uint64_t hash; /* XXH3-64 of the effective content (isw_job_hash) */
} isw_job;

/* Parse and validate a job from memory. path names the text in messages ("path:line: ...") and
 * its folder anchors relative paths (NULL: "<string>", relative to the working directory). The
 * text is copied. Errors: ISW_ERR_PARSE (syntax, unknown or duplicate section/key, malformed or
 * missing value), ISW_ERR_RANGE (a value that is well formed but impossible), ISW_ERR_NOMEM.
 * Messages read "path:line: [section] key 'k': problem". Does not touch the file system.
 * *out is NULL on failure; free with isw_job_free. */
isw_status isw_job_parse(const char *text, size_t len, const char *path, isw_job **out,
                         isw_err *err);

/* Read the file at path and parse it. Adds ISW_ERR_IO (cannot read). */
isw_status isw_job_load(const char *path, isw_job **out, isw_err *err);

void isw_job_free(isw_job *job); /* NULL-safe */

/* XXH3-64 of the job's effective content: the expanded cases (every parameter, in order), the
 * levels, the damage states, the record spec (source, count, seed, path as written, filters,
 * format, dt, unit), target, scaling, integration, keep_peaks and cases_per_item (work items
 * are the journal's unit). Not included: comments, layout, the order keys were written in,
 * values spelled differently ("0.10" vs "0.1", a range vs its list), the job and grid names,
 * and checkpoint_interval (none of them changes a result). Record contents are not in it:
 * the engine hashes every record it loads. */
uint64_t isw_job_hash(const isw_job *job);

/* The canonical text the hash is taken over (exact values in C99 hex floats), for diagnostics
 * and tests. *out is owned by the caller (isw_free). */
isw_status isw_job_canonical(const isw_job *job, char **out, size_t *len, isw_err *err);

/* Number of analyses: ncases x nrecords x nlevels (nrecords from the caller: the synth count,
 * or what was loaded). Saturates at SIZE_MAX. */
size_t isw_job_analyses(const isw_job *job, size_t nrecords);

/* For source = files: the record files, in the order they are used, by the record-source
 * resolver's rules (recsrc.h: a folder's record files by its folder rule and include/exclude,
 * a list file's lines, or the one file). Does not read the records. *paths (each string and the
 * array) is owned by the caller: free with isw_job_paths_free. Errors: ISW_ERR_IO (missing
 * folder/list/listed file), ISW_ERR_PARSE (empty suite), ISW_ERR_USAGE (source is not files),
 * ISW_ERR_NOMEM. */
isw_status isw_job_record_files(const isw_job *job, char ***paths, size_t *n, isw_err *err);
void isw_job_paths_free(char **paths, size_t n);

/* Names used in job files and messages. */
const char *isw_job_site_name(isw_site_class s);
const char *isw_job_recsrc_name(isw_recsrc s);
/* "boore03", "matched" ("?" if unknown). */
const char *isw_job_synth_model_name(isw_synth_model m);

#endif
