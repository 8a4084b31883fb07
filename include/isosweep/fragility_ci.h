/* fragility_ci.h - confidence intervals for every fit of a cube (frag_ci.h): the bootstrap over
 * records when the cube kept its peaks, else the parametric IDA bootstrap; cases in parallel
 * (OpenMP), the peaks read serially in blocks of cases. Results do not depend on the number of
 * threads (each case draws from its own stream). */
#ifndef ISOSWEEP_FRAGILITY_CI_H
#define ISOSWEEP_FRAGILITY_CI_H

#include "isosweep/cube.h"
#include "isosweep/cube_frag.h"
#include "isosweep/frag_ci.h"

/* Intervals for fits[ncases][ISW_FRAG_PER_CASE] (fitted over the cube's levels > 0, as
 * `isosweep fragility` does) into ci (same shape), for the cases with only[c] != 0 (only NULL:
 * every case; the others get NaN bounds); *method says which was used. path is the
 * cube cu was read from (for its peaks). threads: OpenMP threads (1: serial). Errors: bad
 * options (ISW_ERR_RANGE), peaks that do not reproduce the counts (ISW_ERR_RANGE, naming the
 * case), ISW_ERR_IO, ISW_ERR_NOMEM; the first failing case's message. */
isw_status isw_fragility_ci(const char *path, const isw_cube *cu, const isw_frag *fits,
                            const unsigned char *only, const isw_frag_ci_opts *o, int threads,
                            isw_frag_ci *ci, isw_frag_ci_method *method, isw_err *err);

#endif
