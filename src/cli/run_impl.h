/* run_impl.h - what cmd_run.c (which sees job.h) hands to cmd_run_records.c (which sees
 * spectrum.h, synth.h and reclib.h): the record suite, target and scaling of a job in plain
 * values. The two halves live in separate files because job.h and spectrum.h both define
 * isw_target_kind and isw_scale_method. Not installed. */
#ifndef ISOSWEEP_RUN_IMPL_H
#define ISOSWEEP_RUN_IMPL_H

#include <stddef.h>
#include <stdint.h>

#include "isosweep/record.h"
#include "isosweep/status.h"

typedef struct isw_run_inputs {
    int source;                /* 0 synth, 1 files, 2 HDF5 library */
    size_t count;              /* synth */
    uint64_t seed;             /* synth */
    char **paths;              /* files: the record files in order (borrowed) */
    size_t npaths;
    const char *library;       /* library path (borrowed) */
    char **include, **exclude; /* library: glob patterns of record names (borrowed) */
    size_t ninclude, nexclude;
    isw_record_opts ropts;
    const char *target_file;   /* NULL: GB 50011 */
    const char *site;          /* "III" */
    int design_group;
    double damping;
    const char *beyond_6s;     /* "linear", "clamp", "none" */
    const char *method;        /* "logls", "pga", "sat1" */
    double band_lo_s, band_hi_s, t1_s;
    size_t periods;
    int log_grid;
} isw_run_inputs;

/* Load or generate the records and compute their scale factors at PGA 1 g. On success *recs
 * (isw_records_free), *factor (isw_free) and *misfit_pct (the suite mean's worst misfit over
 * the band, for the summary) are set. Errors: those of the readers, the synthetic suite and
 * the scaling, with the record named. */
isw_status isw_run_load_records(const isw_run_inputs *in, isw_record ***recs, size_t *n,
                                double **factor, double *misfit_pct, isw_err *err);

#endif
