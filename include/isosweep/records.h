/* records.h - the pipelines of `isosweep records`: loading record specs, their response spectra,
 * their scale factors to a design target (through the one scaled-suite path, suite.h), the
 * built-in synthetic suites written as record libraries, raw statistics with a suite summary,
 * and export and packing of records. The commands parse their options, call one of these and
 * print; nothing here prints (progress aside, progress.h).
 *
 * A record spec is what isw_recsrc_load reads (a file, a folder, LIB.h5, LIB.h5:NAME, @LIST or
 * a synth: string). Messages name the file and carry no command name: the caller prefixes it.
 * Not thread-safe (HDF5, and the FFTW planner of the synthetic suites). */
#ifndef ISOSWEEP_RECORDS_H
#define ISOSWEEP_RECORDS_H

#include <stddef.h>
#include <stdint.h>

#include "isosweep/gmstats.h"
#include "isosweep/job.h"
#include "isosweep/record.h"
#include "isosweep/recsrc.h"
#include "isosweep/scale.h"
#include "isosweep/spectrum.h"
#include "isosweep/status.h"
#include "isosweep/suite.h"
#include "isosweep/synth.h"
#include "isosweep/target.h"

/* ---- loading ---------------------------------------------------------------------------- */

/* The records of specs[0..nspecs), in the given order, read with o (NULL: defaults). On success
 * *out is a new array of *n records (isw_records_free); on failure *out is NULL, *n 0 and the
 * message is that of the first spec that failed (isw_recsrc_load's errors, ISW_ERR_NOMEM). */
isw_status isw_records_load_all(const char *const *specs, size_t nspecs, const isw_recsrc_opts *o,
                                isw_record ***out, size_t *n, isw_err *err);

/* Spec lists as `records spectrum` and `records scale` take them: each of specs[0..nspecs) is a
 * spec or a comma list of specs. A string naming an existing path, or without a comma, is one
 * spec; otherwise it is cut at its commas, except that a piece continuing a synth: string
 * (KEY=VALUE...) stays with it. *out is a new array of *n new strings (isw_records_specs_free).
 * Errors: ISW_ERR_NOMEM. */
isw_status isw_records_specs_split(const char *const *specs, size_t nspecs, char ***out, size_t *n,
                                   isw_err *err);
void isw_records_specs_free(char **specs, size_t n); /* NULL-safe */

/* ---- the design target ------------------------------------------------------------------ */

/* The target of `records scale` and `records synth`: a table file, or the GB 50011-2010 design
 * spectrum of a site class and design group at a damping ratio and PGA. */
typedef struct isw_records_target {
    const char *file; /* a two-column 'T_s Sa_g' table (isw_target_load); NULL: GB 50011 */
    const char *site; /* I0, I1, II, III, IV */
    long group;       /* design group 1, 2, 3 */
    double zeta;      /* damping ratio of the target (and of the records' spectra) */
    double pga_g;     /* design PGA; alpha_max = 2.25 pga_g */
    isw_gb_tail tail; /* beyond 6 s */
} isw_records_target;

/* GB 50011 site III, group 1, 5 % damping, PGA 1 g, the default tail. */
isw_records_target isw_records_target_default(void);

/* Make the target. A group outside 1..3 and a GB 50011 value out of range are ISW_ERR_USAGE (a
 * bad option, not bad data); a table file's errors are isw_target_load's. */
isw_status isw_records_target_make(const isw_records_target *t, isw_target **out, isw_err *err);

/* ---- spectra ---------------------------------------------------------------------------- */

typedef struct isw_records_spectra {
    isw_record **recs; /* [nrec], in the specs' order */
    size_t nrec;
    double *psa_g; /* [nrec * nper] pseudo-spectral acceleration, one row per record, g */
} isw_records_spectra;

/* The spectra at periods[0..nper) of the records of specs (comma lists as
 * isw_records_specs_split; default text options). Errors: the loaders' (the file named),
 * isw_psa_record's, ISW_ERR_NOMEM; *out is zeroed on failure. */
isw_status isw_records_spectra_compute(const char *const *specs, size_t nspecs,
                                       const double *periods, size_t nper, const isw_psa_opts *o,
                                       isw_records_spectra *out, isw_err *err);
void isw_records_spectra_free(isw_records_spectra *s); /* NULL-safe; zeroes it */

/* ---- scale factors ---------------------------------------------------------------------- */

typedef struct isw_records_scaled {
    isw_suite suite;             /* the records, their factors and spectra, the target */
    double mean_factor;          /* arithmetic mean of the factors */
    double pga_min_g, pga_max_g; /* range of the scaled PGAs */
    size_t nplot;                /* the plot grid (0: none asked) */
    double *plot_period_s;       /* [nplot] */
    double *plot_target_g;       /* [nplot] target Sa; NaN where it is undefined */
    double *plot_mean_g;         /* [nplot] arithmetic mean of the scaled PSA */
    double *plot_scaled_g;       /* [nrec * nplot] factor * PSA, one row per record */
} isw_records_scaled;

/* The records of specs (comma lists as isw_records_specs_split; default text options) scaled
 * to the target t with o (isw_suite_from_specs), and, when plot_spec is not NULL, their
 * spectra on that period grid (isw_periods_parse; o->psa). The target is made first, then the
 * records are read and scaled, then the plot grid is parsed (a bad one is ISW_ERR_USAGE).
 * Errors: isw_records_target_make's, isw_suite_from_specs', isw_psa_record's, ISW_ERR_NOMEM;
 * *out is zeroed on failure. */
isw_status isw_records_scale(const char *const *specs, size_t nspecs, const isw_records_target *t,
                             const isw_scale_opts *o, const char *plot_spec,
                             isw_records_scaled *out, isw_err *err);
void isw_records_scaled_free(isw_records_scaled *s); /* NULL-safe; zeroes it */

/* ---- the synthetic suites --------------------------------------------------------------- */

typedef struct isw_records_synth_opts {
    isw_synth_model model;     /* boore03 (stochastic.h) or matched (synth.h) */
    isw_synth_opts synth;      /* count, seed, dt_s for both; the rest for matched only */
    isw_records_target target; /* matched: the spectrum matched to; its zeta is the synth's */
    const char *out;           /* the library to write */
    int force;                 /* overwrite an existing out */
} isw_records_synth_opts;

typedef struct isw_records_synth_result {
    size_t count;
    double pga_min_g, pga_max_g; /* unscaled PGA range */
    /* boore03: the ranges of the drawn scenarios and of the record lengths */
    double m_min, m_max, rjb_min_km, rjb_max_km;
    size_t npts_min, npts_max;
    /* matched: how well the suite matched */
    isw_synth_report *report;
} isw_records_synth_result;

/* Generate the suite and write it as a record library (reclib.h) with its generator's
 * parameters as root attributes (boore03: also the model's description and each record's
 * scenario). A one-record matched suite holds its mean to the record's tolerance. An existing
 * out is ISW_ERR_EXISTS unless force, before anything is generated. Errors: those of the target,
 * the generator and isw_reclib_write; *res is zeroed on failure. */
isw_status isw_records_synth(const isw_records_synth_opts *o, isw_records_synth_result *res,
                             isw_err *err);
void isw_records_synth_result_free(isw_records_synth_result *r); /* NULL-safe; zeroes it */

/* ---- statistics ------------------------------------------------------------------------- */

typedef struct isw_records_info {
    isw_record **recs; /* [nrec], in the specs' order */
    size_t nrec;
    isw_record_stats *stats; /* [nrec] raw: no baseline correction */
    uint64_t *hash;          /* [nrec] isw_record_hash */
    isw_target *target;      /* after isw_records_info_summarise: the target scaled to */
    isw_gm_summary summary;  /* after isw_records_info_summarise */
} isw_records_info;

/* Read every spec with o (a bad record fails the whole call) and each record's statistics at
 * gravity g_mps2 > 0. Errors: isw_records_load_all's; *out is zeroed on failure. */
isw_status isw_records_info_load(const char *const *specs, size_t nspecs, const isw_recsrc_opts *o,
                                 double g_mps2, isw_records_info *out, isw_err *err);

/* The suite summary of in's records (gmstats.h): each scaled by one factor to the GB 50011
 * site III, group 1 spectrum at 5 % damping and PGA 1 g with the linear tail, by the default
 * scaling. Sets in->target and in->summary. Errors: isw_gm_summarise's. */
isw_status isw_records_info_summarise(isw_records_info *in, double g_mps2, isw_err *err);
void isw_records_info_free(isw_records_info *in); /* NULL-safe; zeroes it */

/* ---- export and pack -------------------------------------------------------------------- */

/* Write each record of spec (read with o) as DIR/NAME.txt (fmt ISW_FMT_TXT2) or DIR/NAME.AT2
 * (ISW_FMT_AT2); DIR is created when missing. Every output is checked first, so a refused
 * export writes nothing: two records of one name are ISW_ERR_PARSE, an existing file
 * ISW_ERR_EXISTS unless force, a DIR that is not a folder or cannot be made ISW_ERR_IO. On
 * success *n is the number of files written and *ext their extension ("txt" or "AT2").
 * Errors: also the loader's and isw_record_save's. */
isw_status isw_records_export(const char *spec, const isw_record_opts *o, isw_record_format fmt,
                              const char *dir, int force, size_t *n, const char **ext,
                              isw_err *err);

/* Collect the records of specs (read with o) into one record library at out, in order. Names
 * must be unique and valid (ISW_ERR_PARSE: the records, not the call, are at fault); an
 * existing out is ISW_ERR_EXISTS unless force. On success *n is the number of records written.
 * Errors: also the loaders' and isw_reclib_write's. */
isw_status isw_records_pack(const char *const *specs, size_t nspecs, const isw_record_opts *o,
                            const char *out, int force, size_t *n, isw_err *err);

#endif
