/* cube_fields.h - every dataset of one cube group with the same per-case shape, read without
 * knowing their names: for tables that must carry whatever the group holds (the fits of
 * /fragility and any per-fit field added beside them). */
#ifndef ISOSWEEP_CUBE_FIELDS_H
#define ISOSWEEP_CUBE_FIELDS_H

#include <stddef.h>
#include <stdint.h>

#include "isosweep/status.h"

typedef struct isw_cube_field {
    char *name;          /* the dataset's name in the group */
    char *units;         /* its `units` attribute; NULL without one */
    int integer;         /* 1 when stored as an integer type (flags, counts) */
    char **flag_meaning; /* CF flag_masks/flag_meanings: nflags keys, bit flag_mask[i] */
    uint32_t *flag_mask;
    size_t nflags;
    double *v; /* [ncases * per_case], row-major as stored; integers exact up to 2^53 */
} isw_cube_field;

/* Read every dataset directly in GROUP of path with exactly ncases * per_case elements whose
 * first axis has ncases entries, in name order, into *out (*n of them; free with
 * isw_cube_fields_free). Datasets of other sizes are left out. *present is 0 (and *n 0) when
 * the cube has no such group. ISW_ERR_IO (cannot open or read, with the path and dataset),
 * ISW_ERR_NOMEM. */
isw_status isw_cube_fields_read(const char *path, const char *group, size_t ncases, size_t per_case,
                                isw_cube_field **out, size_t *n, int *present, isw_err *err);
void isw_cube_fields_free(isw_cube_field *f, size_t n); /* NULL-safe */

#endif
