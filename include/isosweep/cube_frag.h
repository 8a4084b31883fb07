/* cube_frag.h - the fitted fragility curves stored beside the counts in a cube:
 *
 *   /fragility/theta   [case][measure][DS] float64, g    median PGA (NaN: not identifiable)
 *   /fragility/beta    [case][measure][DS] float64, 1    lognormal dispersion (NaN likewise)
 *   /fragility/loglik  [case][measure][DS] float64, 1    binomial log-likelihood at the optimum
 *   /fragility/flag    [case][measure][DS] uint32        ISW_FRAG_* bits (frag.h)
 *
 * with attributes units, long_name, and on flag: flag_masks (uint32 list), flag_meanings
 * (space-separated keys, CF style) and flag_descriptions (one line per bit). The group has
 * model, method, nrecords, nlevels, isosweep_version. Only rank 0 / single-process callers. */
#ifndef ISOSWEEP_CUBE_FRAG_H
#define ISOSWEEP_CUBE_FRAG_H

#include <stddef.h>

#include "isosweep/frag.h"
#include "isosweep/schema.h"
#include "isosweep/status.h"

/* Measures and damage states per case in the arrays: 3 x 4 = 12, [measure][DS] row-major. */
#define ISW_FRAG_PER_CASE (ISW_NMEASURES * ISW_NDS)

/* Open the cube read-write, replace any existing /fragility group by the fits
 * ([ncases][ISW_FRAG_PER_CASE], borrowed), and close. Refuses a cube whose root attribute
 * complete is not 1 (ISW_ERR_RANGE), a cube whose /counts case axis is not ncases
 * (ISW_ERR_PARSE); ISW_ERR_IO for HDF5 failures (with the path), ISW_ERR_NOMEM.
 * Replacing a group leaves its old space unused in the file (h5repack reclaims it). */
isw_status isw_cube_write_fragility(const char *path, size_t ncases, const isw_frag *fits,
                                    size_t nrecords, size_t nlevels, isw_err *err);

/* Read /fragility into fits ([ncases][ISW_FRAG_PER_CASE], caller-allocated; iterations 0).
 * *present is 0 (and fits untouched) when the cube has no /fragility group. ISW_ERR_PARSE when
 * a dataset is missing or has the wrong size, ISW_ERR_IO. */
isw_status isw_cube_read_fragility(const char *path, size_t ncases, isw_frag *fits, int *present,
                                   isw_err *err);

#endif
