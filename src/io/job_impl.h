/* job_impl.h - what the job reader's files share (private to src/io): job.c reads the sections,
 * job_grid.c expands the grids into the case list, job_hash.c writes the canonical text. */
#ifndef ISOSWEEP_IO_JOB_IMPL_H
#define ISOSWEEP_IO_JOB_IMPL_H

#include "ini_impl.h"
#include "isosweep/job.h"

/* The sections of a job file, in the order of job.c's name table. */
typedef enum isw_job_sec {
    ISW_JOB_SEC_JOB,
    ISW_JOB_SEC_GRID,
    ISW_JOB_SEC_RECORDS,
    ISW_JOB_SEC_TARGET,
    ISW_JOB_SEC_SCALING,
    ISW_JOB_SEC_LEVELS,
    ISW_JOB_SEC_DS,
    ISW_JOB_SEC_INTEGRATION,
    ISW_JOB_SEC_OUTPUT,
    ISW_JOB_NSECS
} isw_job_sec;

/* The case list from every [grid NAME] of p, after [job] (mass, g, case_stride) was read:
 * sets job->grids, ngrids, cases, case_grid, ncases, ncases_full and nduplicates. 0 after an
 * error (in p). */
int isw_job_read_cases(isw_ini *p, isw_job *job);

/* Set job->hash from the canonical text of a fully interpreted job (isw_job_canonical).
 * ISW_ERR_NOMEM. */
isw_status isw_job_hash_compute(isw_job *job, isw_err *err);

#endif
