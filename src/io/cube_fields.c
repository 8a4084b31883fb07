/* cube_fields.c - see cube_fields.h. HDF5's error printing is off here; failures come back as
 * isw_status naming the path and the dataset. */
#include "isosweep/cube_fields.h"

#include <hdf5.h>
#include <stdio.h>
#include <string.h>

typedef struct walk {
    size_t ncases, per_case;
    char **names;
    size_t n, cap;
    int nomem;
} walk;

/* H5Literate callback: collect the names of the datasets of the wanted size. */
static herr_t collect(hid_t g, const char *name, const H5L_info_t *info, void *data)
{
    (void)info;
    walk *w = data;
    hid_t d = H5Dopen2(g, name, H5P_DEFAULT); /* fails (quietly) on a group */
    hid_t sp = d >= 0 ? H5Dget_space(d) : -1;
    hsize_t dims[8] = {0};
    int rank = sp >= 0 ? H5Sget_simple_extent_ndims(sp) : -1;
    int ok = rank >= 1 && rank <= 8 && H5Sget_simple_extent_dims(sp, dims, NULL) == rank &&
             dims[0] == w->ncases &&
             (size_t)H5Sget_simple_extent_npoints(sp) == w->ncases * w->per_case;
    if (sp >= 0) H5Sclose(sp);
    if (d >= 0) H5Dclose(d);
    if (!ok) return 0;
    if (w->n == w->cap) {
        size_t cap = w->cap ? 2 * w->cap : 8;
        char **nn = isw_realloc(w->names, cap * sizeof *nn);
        if (!nn) return w->nomem = 1, -1;
        w->names = nn;
        w->cap = cap;
    }
    if (!(w->names[w->n] = isw_strdup(name))) return w->nomem = 1, -1;
    w->n++;
    return 0;
}

static char *attr_text(hid_t d, const char *name)
{
    if (H5Aexists(d, name) <= 0) return NULL;
    hid_t a = H5Aopen(d, name, H5P_DEFAULT);
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, H5T_VARIABLE);
    char *raw = NULL, *out = NULL;
    if (a >= 0 && H5Aread(a, t, &raw) >= 0 && raw) {
        out = isw_strdup(raw);
        H5free_memory(raw);
    }
    H5Tclose(t);
    if (a >= 0) H5Aclose(a);
    return out;
}

/* CF flag_masks + flag_meanings (space-separated), when the dataset has both. 0 or -1. */
static int read_flags(hid_t d, isw_cube_field *f)
{
    if (H5Aexists(d, "flag_masks") <= 0) return 0;
    char *mean = attr_text(d, "flag_meanings");
    if (!mean) return 0;
    hid_t a = H5Aopen(d, "flag_masks", H5P_DEFAULT);
    hid_t sp = H5Aget_space(a);
    hssize_t n = H5Sget_simple_extent_npoints(sp);
    H5Sclose(sp);
    int rc = 0;
    f->flag_mask = isw_alloc((n > 0 ? (size_t)n : 1) * sizeof *f->flag_mask);
    f->flag_meaning = isw_calloc(n > 0 ? (size_t)n : 1, sizeof *f->flag_meaning);
    if (!f->flag_mask || !f->flag_meaning || H5Aread(a, H5T_NATIVE_UINT32, f->flag_mask) < 0)
        rc = -1;
    char *save = NULL, *tok = rc ? NULL : strtok_r(mean, " ", &save);
    for (; tok && f->nflags < (size_t)n && !rc; tok = strtok_r(NULL, " ", &save))
        if (!(f->flag_meaning[f->nflags++] = isw_strdup(tok))) rc = -1;
    H5Aclose(a);
    isw_free(mean);
    return rc;
}

static int read_field(hid_t g, const char *name, size_t count, isw_cube_field *f)
{
    hid_t d = H5Dopen2(g, name, H5P_DEFAULT);
    if (d < 0) return -1;
    hid_t t = H5Dget_type(d);
    f->integer = H5Tget_class(t) == H5T_INTEGER;
    H5Tclose(t);
    f->units = attr_text(d, "units");
    f->v = isw_alloc((count ? count : 1) * sizeof *f->v);
    int rc = f->v && H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, f->v) >= 0
                 ? read_flags(d, f)
                 : -1;
    H5Dclose(d);
    return rc;
}

isw_status isw_cube_fields_read(const char *path, const char *group, size_t ncases, size_t per_case,
                                isw_cube_field **out, size_t *n, int *present, isw_err *err)
{
    *out = NULL;
    *n = 0;
    *present = 0;
    H5E_auto2_t ofn;
    void *odata;
    H5Eget_auto2(H5E_DEFAULT, &ofn, &odata);
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    isw_status st = ISW_OK;
    walk w = {ncases, per_case, NULL, 0, 0, 0};
    isw_cube_field *f = NULL;
    hid_t file = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT), g = -1;
    if (file < 0) {
        st = isw_err_set(err, ISW_ERR_IO, "%s: cannot open", path);
        goto out;
    }
    if (H5Lexists(file, group, H5P_DEFAULT) <= 0) goto out;
    *present = 1;
    g = H5Gopen2(file, group, H5P_DEFAULT);
    if (g < 0 || H5Literate(g, H5_INDEX_NAME, H5_ITER_INC, NULL, collect, &w) < 0) {
        st = w.nomem ? isw_err_set(err, ISW_ERR_NOMEM, "%s: out of memory", path)
                     : isw_err_set(err, ISW_ERR_IO, "%s: cannot list /%s", path, group);
        goto out;
    }
    f = isw_calloc(w.n ? w.n : 1, sizeof *f);
    if (!f) {
        st = isw_err_set(err, ISW_ERR_NOMEM, "%s: out of memory", path);
        goto out;
    }
    for (size_t i = 0; i < w.n && st == ISW_OK; i++) {
        f[i].name = w.names[i];
        w.names[i] = NULL;
        if (read_field(g, f[i].name, ncases * per_case, &f[i]) != 0)
            st = isw_err_set(err, ISW_ERR_IO, "%s: cannot read /%s/%s", path, group, f[i].name);
    }
out:
    for (size_t i = 0; i < w.n; i++)
        isw_free(w.names[i]);
    isw_free(w.names);
    if (g >= 0) H5Gclose(g);
    if (file >= 0) H5Fclose(file);
    H5Eset_auto2(H5E_DEFAULT, ofn, odata);
    if (st == ISW_OK) {
        *out = f;
        *n = w.n;
    } else {
        isw_cube_fields_free(f, w.n);
    }
    return st;
}

void isw_cube_fields_free(isw_cube_field *f, size_t n)
{
    if (!f) return;
    for (size_t i = 0; i < n; i++) {
        isw_free(f[i].name);
        isw_free(f[i].units);
        for (size_t k = 0; k < f[i].nflags; k++)
            isw_free(f[i].flag_meaning[k]);
        isw_free(f[i].flag_meaning);
        isw_free(f[i].flag_mask);
        isw_free(f[i].v);
    }
    isw_free(f);
}
