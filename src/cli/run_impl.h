/* run_impl.h - the records half of `isosweep run` (cmd_run_records.c), shared with cmd_run.c.
 * Not installed. */
#ifndef ISOSWEEP_RUN_IMPL_H
#define ISOSWEEP_RUN_IMPL_H

#include <stddef.h>

#include "isosweep/job.h"
#include "isosweep/record.h"
#include "isosweep/status.h"

/* Load or generate the job's records and compute their scale factors at PGA 1 g. paths are
 * the record files of a files source (isw_job_record_files), NULL otherwise. On success *recs
 * (isw_records_free), *factor (isw_free) and *misfit_pct (the suite mean's worst misfit over
 * the band, for the summary) are set. Errors: those of the readers, the synthetic suite and
 * the scaling, with the record named. */
isw_status isw_run_load_records(const isw_job *job, char **paths, size_t npaths,
                                isw_record ***recs, size_t *n, double **factor,
                                double *misfit_pct, isw_err *err);

#endif
