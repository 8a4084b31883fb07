/* recstart.h - variants of a record that start large: the ground is at rest before t = 0, so a
 * record's first sample is a jump of a_g from 0, and whether friction holds the structure at
 * that jump decides whether |a_g(0)| is a peak of |a_s| (MODEL.md "Initial state"). Processed
 * records start near zero, which leaves that rule untested; these variants, built from any
 * record, start with a large sample, for the accuracy checks (tests, `isosweep accuracy
 * --start-large`).
 *
 * Pure functions (core layer): no I/O. Thread-safe. */
#ifndef ISOSWEEP_RECSTART_H
#define ISOSWEEP_RECSTART_H

#include "isosweep/record.h"
#include "isosweep/status.h"

typedef enum isw_recstart_kind {
    /* The record from its largest |sample| on (the first such sample): it starts at its PGA.
     * Named NAME@peak. */
    ISW_RECSTART_PEAK = 0,
    /* The record plus an offset that jumps to 0.25 x PGA at t = 0 and decays as exp(-t / 1 s)
     * (a start like an uncorrected baseline step): a_g(0) = acc(0) + 0.25 PGA. Named
     * NAME+step. */
    ISW_RECSTART_STEP = 1,
    /* The first ISW_RECSTART_SHORT_S seconds of the NAME@peak variant (fewer samples when the
     * record ends sooner): a short record that starts at its PGA and ends in strong motion, so
     * a_g jumps back to 0 at its end too. Named NAME@peak-2s. */
    ISW_RECSTART_SHORT = 2
} isw_recstart_kind;
#define ISW_RECSTART_NKINDS 3
#define ISW_RECSTART_SHORT_S 2.0

/* The variant of kind k of rec (borrowed) as a new record (isw_record_free): same dt_s, name
 * as above, source "SOURCE (variant)". Errors: ISW_ERR_RANGE (an unknown kind, a record of
 * only zeros), ISW_ERR_NOMEM. */
isw_status isw_recstart_make(const isw_record *rec, isw_recstart_kind k, isw_record **out,
                             isw_err *err);

/* "peak", "step", "short"; NULL for an unknown kind. */
const char *isw_recstart_kind_name(isw_recstart_kind k);

#endif
