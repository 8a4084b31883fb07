/* fragility.h - a whole cube's fragility curves: every case x measure x damage state of a
 * complete cube fitted by frag.h (independent fits, spread over OpenMP threads), and the
 * tally of their flags that the commands print. Results only: printing is the caller's. */
#ifndef ISOSWEEP_FRAGILITY_H
#define ISOSWEEP_FRAGILITY_H

#include <stddef.h>

#include "isosweep/cube.h"
#include "isosweep/cube_frag.h"
#include "isosweep/frag.h"

/* What a set of fits holds: counts over fits[0..nfits). */
typedef struct isw_fragility_tally {
    size_t nfits;
    size_t regular;                  /* flags == 0 */
    size_t optimised;                /* iterations > 0 */
    size_t iterations;               /* summed over the fits */
    size_t flagged[ISW_FRAG_NFLAGS]; /* fits carrying flag bit b */
} isw_fragility_tally;

void isw_fragility_tally_of(const isw_frag *fits, size_t nfits, isw_fragility_tally *out);

/* Fit every (case, measure, DS) of cube cu into fits[case * ISW_FRAG_PER_CASE + m * ISW_NDS + k]
 * (caller-allocated, cu->ncases * ISW_FRAG_PER_CASE), and flag the medians out of DS order
 * (isw_frag_flag_crossing). Levels <= 0 (a job may include PGA 0) carry no information and are
 * skipped. threads <= 0: OpenMP's default (OMP_NUM_THREADS or all); *threads_used (may be
 * NULL) receives the count used, *seconds (may be NULL) the wall time of the fits. On a failed
 * fit the error names the lowest failing case, its measure and DS. */
isw_status isw_fragility_fit_cube(const isw_cube *cu, int threads, isw_frag *fits,
                                  int *threads_used, double *seconds, isw_err *err);

#endif
