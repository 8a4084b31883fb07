/* run_impl.h - the records half of `isosweep run` (cmd_run_records.c), shared with cmd_run.c.
 * Not installed. */
#ifndef ISOSWEEP_RUN_IMPL_H
#define ISOSWEEP_RUN_IMPL_H

#include <stddef.h>

#include "isosweep/cube.h"
#include "isosweep/job.h"
#include "isosweep/record.h"
#include "isosweep/status.h"
#include "isosweep/sweep.h"

/* Load or generate the job's records and compute their scale factors at PGA 1 g. paths are
 * the record files of a files source (isw_job_record_files), NULL otherwise. On success *recs
 * (isw_records_free), *factor (isw_free) and *misfit_pct (the suite mean's worst misfit over
 * the band, for the summary) are set. Errors: those of the readers, the synthetic suite and
 * the scaling, with the record named. */
isw_status isw_run_load_records(const isw_job *job, char **paths, size_t npaths, isw_record ***recs,
                                size_t *n, double **factor, double *misfit_pct, isw_err *err);

/* Set what the cube says of the job's scaling: m's spectrum_peak (the records' spectral peak)
 * and level_measure, level_period_s, level_damping (what the levels measure). */
void isw_run_scaling_meta(const isw_job *job, isw_cube_meta *m);

/* For a built-in suite (source = synth), a new text (isw_free) naming its generator with its
 * parameters (and, for boore03, each record's scenario), for the cube's /records; *out NULL for
 * record files and libraries. Errors: those of the generator, ISW_ERR_NOMEM. */
isw_status isw_run_records_generator(const isw_job *job, char **out, isw_err *err);

/* The same for the cube, or NULL: a generator that fails here leaves the cube right but without
 * its description, which is said on stderr when warn (rank 0), never dropped silently. */
char *isw_run_records_describe(const isw_job *job, int warn);

/* The sweep over the job's cases and levels and the scaled records, as run executes it. The
 * sample-pointer arrays it borrows live in rs (isw_run_sweep_free); recs and factor are borrowed
 * and must outlive it. Errors: ISW_ERR_NOMEM, isw_sweep_init's. */
typedef struct isw_run_sweep {
    const double **acc;
    size_t *npts;
    double *dt;
    isw_sweep sw;
} isw_run_sweep;

isw_status isw_run_make_sweep(const isw_job *job, isw_record *const *recs, size_t nrec,
                              const double *factor, isw_run_sweep *rs, isw_err *err);
void isw_run_sweep_free(isw_run_sweep *rs);

#endif
