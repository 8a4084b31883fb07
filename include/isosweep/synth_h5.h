/* synth_h5.h - an interim HDF5 record library writer/reader for the built-in synthetic suite.
 *
 * TODO(h2-spectra): the project's record library API (isw_reclib_*, branch h1-records)
 * replaces this at merge (#3); it is isolated here so that `records synth` and the readers
 * switch by changing one call each. Layout written (all datasets float64):
 *   /                  attrs format = "isosweep record library", version = 1, generator,
 *                      seed (uint64), count, dt_s, npts, zeta, passes, target
 *   /records/NAME      [npts] samples in g; attrs dt_s, units = "g", source, t_rise_s,
 *                      t_strong_s, decay_per_s, worst_dev_pct
 * Records are stored in name order (the order of creation). */
#ifndef ISOSWEEP_SYNTH_H5_H
#define ISOSWEEP_SYNTH_H5_H

#include <stddef.h>

#include "isosweep/record.h"
#include "isosweep/status.h"
#include "isosweep/synth.h"

/* Write n records (borrowed) to path, with the generation parameters (o, rep: borrowed; rep may
 * be NULL) and the target's name. Writes path.tmp and renames it over path, so a failed write
 * leaves no partial library. An existing path is an ISW_ERR_EXISTS unless overwrite != 0.
 * Errors: ISW_ERR_EXISTS, ISW_ERR_IO (HDF5 failures, with the path), ISW_ERR_NOMEM. */
isw_status isw_synth_h5_write(const char *path, isw_record *const *recs, size_t n,
                              const isw_synth_opts *o, const isw_synth_report *rep,
                              const char *target_name, int overwrite, isw_err *err);

/* Read records from such a library: every record (name NULL) or the one named. *recs_out is a
 * new array of *n new records (isw_synth_free_suite). Errors: ISW_ERR_IO (not HDF5, not a
 * record library, no such record: the message names path and record), ISW_ERR_RANGE
 * (dt <= 0, empty), ISW_ERR_NOMEM. */
isw_status isw_synth_h5_read(const char *path, const char *name, isw_record ***recs_out,
                             size_t *n, isw_err *err);

/* 1 if path is an HDF5 file (by signature), else 0. */
int isw_synth_h5_is_hdf5(const char *path);

#endif
