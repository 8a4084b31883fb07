/* cube_frag.h - the fitted fragility curves stored beside the counts in a cube:
 *
 *   /fragility/theta   [case][measure][DS] float64, g    median PGA (NaN: not identifiable)
 *   /fragility/beta    [case][measure][DS] float64, 1    lognormal dispersion (NaN likewise)
 *   /fragility/loglik  [case][measure][DS] float64, 1    binomial log-likelihood at the optimum
 *   /fragility/flag    [case][measure][DS] uint32        ISW_FRAG_* bits (frag.h)
 *
 *   /fragility/theta_lo, theta_hi, beta_lo, beta_hi  [case][measure][DS] float64 (g, g, 1, 1)
 *                      confidence bounds (frag_ci.h), when computed; attributes level (the
 *                      two-sided nominal level), method ("records" or "parametric"),
 *                      method_description, replicates, seed
 *
 * with attributes units, long_name, and on flag: flag_masks (uint32 list), flag_meanings
 * (space-separated keys, CF style) and flag_descriptions (one line per bit). The group has
 * model, method, nrecords, nlevels, isosweep_version. Only rank 0 / single-process callers. */
#ifndef ISOSWEEP_CUBE_FRAG_H
#define ISOSWEEP_CUBE_FRAG_H

#include <stddef.h>

#include "isosweep/cube.h"
#include "isosweep/frag.h"
#include "isosweep/frag_ci.h"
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

/* Write (or replace) the confidence bounds ci[ncases][ISW_FRAG_PER_CASE] into the cube's
 * existing /fragility group (write the fits first: isw_cube_write_fragility replaces the whole
 * group, bounds included), with the method and options as attributes. ISW_ERR_IO (no group,
 * HDF5 failure), ISW_ERR_NOMEM. */
isw_status isw_cube_write_fragility_ci(const char *path, size_t ncases, const isw_frag_ci *ci,
                                       isw_frag_ci_method method, const isw_frag_ci_opts *o,
                                       isw_err *err);

/* Read the bounds into ci[ncases][ISW_FRAG_PER_CASE] and their level (may be NULL). *present
 * is 0 (ci untouched) when the cube has no /fragility/theta_lo. ISW_ERR_PARSE (a bounds
 * dataset missing or of the wrong size, no level attribute), ISW_ERR_IO, ISW_ERR_NOMEM. */
isw_status isw_cube_read_fragility_ci(const char *path, size_t ncases, isw_frag_ci *ci,
                                      int *present, double *level, isw_err *err);

/* The peaks of cases c0..c0+n-1, [case][record][level][measure], into out (one read: the
 * bootstrap over records takes them a block of cases at a time). ISW_ERR_RANGE (no peaks, cases
 * out of range), ISW_ERR_IO. */
isw_status isw_cube_read_peaks_block(const char *path, const isw_cube *cube, size_t c0, size_t n,
                                     double *out, isw_err *err);

#endif
