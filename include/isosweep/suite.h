/* suite.h - a scaled record suite: the records of a run or a study, each with its scale factor
 * to a design target, and where they came from. This is the one path from a job's [records]
 * and [target], or from record specs and a target, to scaled records; run, check, bench,
 * accuracy and records scale take their records here.
 *
 * A record's factor is the one that brings it to the target at the target's PGA (1 g for a
 * job: the sweep's levels multiply it; with method = sa, the one that brings the record's own
 * Sa(T1) to 1 g); how it is found is the job's or the caller's scaling options (scale.h,
 * isw_scale_opts). Each record keeps its name and its source string (record.h), so a built-in
 * synthetic record says the synth: string that regenerates it (recsrc.h). Not thread-safe
 * (HDF5, and the FFTW planner for the synthetic suite). */
#ifndef ISOSWEEP_SUITE_H
#define ISOSWEEP_SUITE_H

#include <stddef.h>

#include "isosweep/cube.h"
#include "isosweep/job.h"
#include "isosweep/record.h"
#include "isosweep/recsrc.h"
#include "isosweep/scale.h"
#include "isosweep/status.h"

typedef struct isw_suite {
    isw_record **recs; /* [nrec], in the source's order */
    size_t nrec;
    const double *factor;    /* [nrec] = scale->factor */
    double misfit_max_pct;   /* the scaled suite mean's worst misfit over the band */
    isw_scale_result *scale; /* the factors, the spectra and the misfit (scale.h) */
    isw_target *target;      /* the target matched to */
} isw_suite;

/* Free everything the suite owns and zero it. NULL-safe, and safe on a zeroed suite. */
void isw_suite_free(isw_suite *s);

/* Scale the records recs[0..n) to tgt with o. The suite takes ownership of recs (the array
 * and its records) and of tgt whatever the outcome (freed on failure). Errors:
 * isw_scale_suite's (the record named), ISW_ERR_NOMEM. On failure *s is zeroed. */
isw_status isw_suite_scale(isw_record **recs, size_t n, isw_target *tgt, const isw_scale_opts *o,
                           isw_suite *s, isw_err *err);

/* The records of the specs (isw_records_load each: a file, folder, LIB.h5, LIB.h5:NAME,
 * @LIST or synth: string; default text options), in the given order, scaled to tgt with o
 * (isw_suite_scale; ownership of tgt passes as there). nspecs >= 1. Errors: the loaders'
 * (the file named), isw_suite_scale's. */
isw_status isw_suite_from_specs(const char *const *specs, size_t nspecs, isw_target *tgt,
                                const isw_scale_opts *o, isw_suite *s, isw_err *err);

/* The suite of the speed and accuracy studies: the records of spec, or (spec NULL) `count`
 * records of the built-in matched synthetic suite with relaxed match tolerances (a few records
 * cannot hold the suite-mean band, and the studies need only their shape), each scaled to the
 * GB 50011 target of site III, group 1, 5 % damping at PGA 1 g by the default scaling (log
 * least squares: a record's factor depends on that record alone, so a subset of the suite keeps
 * its records' factors). */
isw_status isw_suite_standard(const char *spec, size_t count, isw_suite *s, isw_err *err);

/* The record files of a job whose records are files (source = files), by the one resolver
 * (recsrc.h: folder rule, @LIST, include/exclude). *paths is owned by the caller
 * (isw_job_paths_free). When skipped is not NULL and the files resolve, the same scan is made
 * again telling it each file the folder rule skips (its errors ignored). Errors: the
 * resolver's, unprefixed (the caller names the job's [records]). */
isw_status isw_suite_job_files(const isw_job *job, isw_recsrc_note_fn skipped, void *user,
                               char ***paths, size_t *npaths, isw_err *err);

/* The job's suite: its target ([target]), its records ([records]: the built-in synthetic
 * suite matched to that target, the files paths[0..npaths) from isw_suite_job_files, or a
 * library filtered by name) and the factors at level 1 g by its [scaling]; with factor limits
 * and outside = drop, the records outside them are left out (each said on stderr by rank 0).
 * paths is NULL unless the source is files. Errors: those of the target, the readers, the synthetic
 * suite and the scaling, with the record named. */
isw_status isw_suite_from_job(const isw_job *job, char *const *paths, size_t npaths, isw_suite *s,
                              isw_err *err);

/* Set what the cube says of the job's scaling: m's spectrum_peak (the records' spectral peak)
 * and level_measure, level_period_s, level_damping (what the levels measure). */
void isw_suite_job_meta(const isw_job *job, isw_cube_meta *m);

/* For a built-in suite (source = synth), a new text (isw_free) naming its generator with its
 * parameters (and, for boore03, each record's scenario), for the cube's /records; *out NULL for
 * record files and libraries. Errors: those of the generator, ISW_ERR_NOMEM. */
isw_status isw_suite_job_generator(const isw_job *job, char **out, isw_err *err);

#endif
