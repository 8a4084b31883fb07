/* cube_frag.c - /fragility in the cube: the lognormal fits of frag.h written into an existing
 * cube (read-write, the group replaced as a whole) and read back for optimize and report.
 * HDF5's own error printing is off here; failures come back as isw_status with the path. */
#include "isosweep/cube_frag.h"

#include <hdf5.h>
#include <hdf5_hl.h>
#include <math.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

#include "isosweep_version.h"

#define GROUP "fragility"

typedef struct quiet {
    H5E_auto2_t fn;
    void *data;
} quiet;

static void quiet_on(quiet *q)
{
    H5Eget_auto2(H5E_DEFAULT, &q->fn, &q->data);
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
}

static void quiet_off(const quiet *q)
{
    H5Eset_auto2(H5E_DEFAULT, q->fn, q->data);
}

static int attr_str(hid_t obj, const char *name, const char *val)
{
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, H5T_VARIABLE);
    H5Tset_cset(t, H5T_CSET_UTF8);
    hid_t sp = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(obj, name, t, sp, H5P_DEFAULT, H5P_DEFAULT);
    int rc = a < 0 || H5Awrite(a, t, &val) < 0 ? -1 : 0;
    if (a >= 0) H5Aclose(a);
    H5Sclose(sp);
    H5Tclose(t);
    return rc;
}

static int attr_vec(hid_t obj, const char *name, hid_t ftype, hid_t mtype, size_t n, const void *v)
{
    hsize_t d = n;
    hid_t sp = n == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &d, NULL);
    hid_t a = H5Acreate2(obj, name, ftype, sp, H5P_DEFAULT, H5P_DEFAULT);
    int rc = a < 0 || H5Awrite(a, mtype, v) < 0 ? -1 : 0;
    if (a >= 0) H5Aclose(a);
    H5Sclose(sp);
    return rc;
}

/* The cube's scales of a /fragility dataset's three axes. */
static const char *const lab[3] = {"case", "measure", "damage_state"};

/* Attach the cube's /case, /measure and /damage_state scales to the axes when it has them (a
 * cube written by a script or an older isosweep may not); labels are set in any case. */
static int label(hid_t f, hid_t d)
{
    for (unsigned i = 0; i < 3; i++) {
        if (H5DSset_label(d, i, lab[i]) < 0) return -1;
        if (H5Lexists(f, lab[i], H5P_DEFAULT) <= 0) continue;
        hid_t s = H5Dopen2(f, lab[i], H5P_DEFAULT);
        if (s < 0) continue;
        if (H5DSis_scale(s) > 0) H5DSattach_scale(d, s, i);
        H5Dclose(s);
    }
    return 0;
}

/* Unlink the dataset name of g, detached first from the scales label attached: a scale lists its
 * datasets in its REFERENCE_LIST attribute, and a dataset deleted while attached would stay
 * there as a reference to freed space (h5py and h5dump then fail to dereference it). */
static int drop(hid_t f, hid_t g, const char *name)
{
    hid_t d = H5Dopen2(g, name, H5P_DEFAULT);
    for (unsigned i = 0; d >= 0 && i < 3; i++) {
        hid_t s = H5Lexists(f, lab[i], H5P_DEFAULT) > 0 ? H5Dopen2(f, lab[i], H5P_DEFAULT) : -1;
        if (s >= 0 && H5DSis_attached(d, s, i) > 0) H5DSdetach_scale(d, s, i);
        if (s >= 0) H5Dclose(s);
    }
    if (d >= 0) H5Dclose(d);
    return H5Ldelete(g, name, H5P_DEFAULT) < 0 ? -1 : 0;
}

/* Unlink the group /fragility of f, each of its datasets dropped first; 0 when it is gone. */
static int drop_group(hid_t f)
{
    if (H5Lexists(f, GROUP, H5P_DEFAULT) <= 0) return 0;
    hid_t g = H5Gopen2(f, GROUP, H5P_DEFAULT);
    H5G_info_t info;
    int rc = g < 0 || H5Gget_info(g, &info) < 0 ? -1 : 0;
    /* (by index from the end: dropping a link renumbers only those after it) */
    for (hsize_t k = rc ? 0 : info.nlinks; k-- > 0 && !rc;) {
        char name[64];
        ssize_t n = H5Lget_name_by_idx(g, ".", H5_INDEX_NAME, H5_ITER_INC, k, name, sizeof name,
                                       H5P_DEFAULT);
        rc = n < 0 || (size_t)n >= sizeof name ? -1 : drop(f, g, name);
    }
    if (g >= 0) H5Gclose(g);
    return rc || H5Ldelete(f, GROUP, H5P_DEFAULT) < 0 ? -1 : 0;
}

/* The units of the cube's levels (theta is a level), "g" when /levels has none. */
static void level_units(hid_t f, char *buf, size_t len)
{
    snprintf(buf, len, "g");
    hid_t d = H5Lexists(f, "levels", H5P_DEFAULT) > 0 ? H5Dopen2(f, "levels", H5P_DEFAULT) : -1;
    hid_t a = d >= 0 && H5Aexists(d, "units") > 0 ? H5Aopen(d, "units", H5P_DEFAULT) : -1;
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, H5T_VARIABLE);
    char *v = NULL;
    if (a >= 0 && H5Aread(a, t, &v) >= 0 && v) {
        snprintf(buf, len, "%s", v);
        H5free_memory(v);
    }
    H5Tclose(t);
    if (a >= 0) H5Aclose(a);
    if (d >= 0) H5Dclose(d);
}

static int write_one(hid_t f, hid_t g, const char *name, hid_t ftype, hid_t mtype, size_t nc,
                     const void *data, const char *units, const char *desc, hid_t *keep)
{
    hsize_t dims[3] = {nc, ISW_NMEASURES, ISW_NDS};
    hsize_t rows = nc < 4096 ? nc : 4096;
    hsize_t chunk[3] = {rows ? rows : 1, ISW_NMEASURES, ISW_NDS};
    hid_t sp = H5Screate_simple(3, dims, NULL);
    hid_t pl = H5Pcreate(H5P_DATASET_CREATE);
    H5Pset_chunk(pl, 3, chunk);
    H5Pset_shuffle(pl);
    H5Pset_deflate(pl, 4);
    hid_t d = H5Dcreate2(g, name, ftype, sp, H5P_DEFAULT, pl, H5P_DEFAULT);
    H5Pclose(pl);
    H5Sclose(sp);
    if (d < 0) return -1;
    int rc = H5Dwrite(d, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0 ? -1 : 0;
    if (!rc && units) rc = attr_str(d, "units", units);
    if (!rc) rc = attr_str(d, "long_name", desc);
    if (!rc) rc = label(f, d);
    if (keep && !rc)
        *keep = d;
    else
        H5Dclose(d);
    return rc;
}

static int flag_attrs(hid_t d)
{
    uint32_t masks[ISW_FRAG_NFLAGS];
    char meanings[256] = "", desc[4096] = "";
    size_t n = 0, lm = 0, ld = 0;
    for (unsigned bit = 1; n < ISW_FRAG_NFLAGS; bit <<= 1) {
        const char *key = isw_frag_flag_key(bit);
        if (!key) continue;
        masks[n++] = bit;
        lm += (size_t)snprintf(meanings + lm, sizeof meanings - lm, "%s%s", lm ? " " : "", key);
        ld += (size_t)snprintf(desc + ld, sizeof desc - ld, "%u %s: %s\n", bit, key,
                               isw_frag_flag_text(bit));
        if (lm >= sizeof meanings || ld >= sizeof desc) return -1;
    }
    return attr_vec(d, "flag_masks", H5T_STD_U32LE, H5T_NATIVE_UINT32, n, masks) |
           attr_str(d, "flag_meanings", meanings) | attr_str(d, "flag_descriptions", desc);
}

/* The datasets of the fits, one row per stored isw_frag field, in the group's order: name,
 * the field's offset, 1 for the uint32 flag field (the others are double), 1 when its units
 * are those of /levels (theta is a level) else units (NULL: none), long_name. The writer and
 * the reader iterate over it. */
typedef struct fit_field {
    const char *name;
    size_t off;
    int is_flag, level_units;
    const char *units;
    const char *desc;
} fit_field;

#define NFIT_FIELDS 4

static const fit_field fit_fields[NFIT_FIELDS] = {
    {"theta", offsetof(isw_frag, theta_g), 0, 1, NULL,
     "median PGA of the fragility (NaN: not identifiable, see flag)"},
    {"beta", offsetof(isw_frag, beta), 0, 0, "1",
     "lognormal dispersion (NaN: not identifiable, see flag)"},
    {"loglik", offsetof(isw_frag, loglik), 0, 0, "1",
     "binomial log-likelihood at the optimum, with ln C(n, k) (supremum for separable data; 0 "
     "for never/always exceeded)"},
    {"flag", offsetof(isw_frag, flags), 1, 0, NULL,
     "fit flags (0: regular fit); bits in flag_masks/flag_meanings"},
};

/* Field ff of the n fits into buf (n doubles, or n uint32 for the flag field). */
static void fit_gather(const isw_frag *fits, size_t n, const fit_field *ff, void *buf)
{
    for (size_t i = 0; i < n; i++) {
        const char *fi = (const char *)&fits[i] + ff->off;
        if (ff->is_flag)
            ((uint32_t *)buf)[i] = *(const unsigned *)(const void *)fi;
        else
            ((double *)buf)[i] = *(const double *)(const void *)fi;
    }
}

/* buf (as fit_gather fills it) back into field ff of the n fits. */
static void fit_scatter(isw_frag *fits, size_t n, const fit_field *ff, const void *buf)
{
    for (size_t i = 0; i < n; i++) {
        char *fi = (char *)&fits[i] + ff->off;
        if (ff->is_flag)
            *(unsigned *)(void *)fi = ((const uint32_t *)buf)[i];
        else
            *(double *)(void *)fi = ((const double *)buf)[i];
    }
}

/* Open the cube at path read-write into *f, when it is a complete cube (root attribute
 * complete = 1) whose /counts has ncases cases: fits of a partial run or of another sweep
 * are refused. On failure *f is left open (or -1) for the caller to close. */
static isw_status open_complete(const char *path, size_t ncases, hid_t *f, isw_err *err)
{
    if (access(path, R_OK | W_OK) != 0 || H5Fis_hdf5(path) <= 0)
        return isw_err_set(err, ISW_ERR_IO, "%s: not a writable HDF5 file", path);
    *f = H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT);
    if (*f < 0) return isw_err_set(err, ISW_ERR_IO, "%s: cannot open read-write", path);
    long complete = 0;
    if (H5Aexists(*f, "complete") > 0) {
        hid_t a = H5Aopen(*f, "complete", H5P_DEFAULT);
        if (a < 0 || H5Aread(a, H5T_NATIVE_LONG, &complete) < 0) complete = 0;
        if (a >= 0) H5Aclose(a);
    }
    if (complete != 1)
        return isw_err_set(err, ISW_ERR_RANGE,
                           "%s: the cube is not complete (root attribute complete != 1): "
                           "refusing to fit a partial run",
                           path);
    hid_t d = H5Lexists(*f, "counts", H5P_DEFAULT) > 0 ? H5Dopen2(*f, "counts", H5P_DEFAULT) : -1;
    hsize_t dims[4] = {0, 0, 0, 0};
    int ok = d >= 0;
    if (ok) {
        hid_t sp = H5Dget_space(d);
        ok = H5Sget_simple_extent_ndims(sp) == 4 &&
             H5Sget_simple_extent_dims(sp, dims, NULL) == 4 && dims[0] == ncases;
        H5Sclose(sp);
        H5Dclose(d);
    }
    if (!ok)
        return isw_err_set(err, ISW_ERR_PARSE, "%s: /counts missing or not [%zu][...]", path,
                           ncases);
    return ISW_OK;
}

/* The group's attributes: the model, the method, the data it was fitted to, the axes (their
 * measure and damage-state names from schema.h). 0 or -1. */
static int group_attrs(hid_t g, size_t nrecords, size_t nlevels)
{
    long nr = (long)nrecords, nl = (long)nlevels;
    char axes[256];
    size_t len = (size_t)snprintf(axes, sizeof axes, "[case][measure][DS]; measures");
    for (int m = 0; m < ISW_NMEASURES && len < sizeof axes; m++)
        len += (size_t)snprintf(axes + len, sizeof axes - len, "%s %s", m ? "," : "",
                                isw_measure_name(m));
    if (len < sizeof axes)
        len += (size_t)snprintf(axes + len, sizeof axes - len, "; %s..%s of /damage_states",
                                isw_ds_name(0), isw_ds_name(ISW_NDS - 1));
    if (len >= sizeof axes) return -1;
    int rc = attr_str(g, "model", "P(exceed DS | PGA) = Phi(ln(PGA / theta) / beta)");
    rc |= attr_str(g, "method",
                   "binomial maximum likelihood over all levels (Baker 2015, Earthquake "
                   "Spectra 31(1)); GSL BFGS on the probit coefficients");
    rc |= attr_vec(g, "nrecords", H5T_STD_I64LE, H5T_NATIVE_LONG, 1, &nr);
    rc |= attr_vec(g, "nlevels", H5T_STD_I64LE, H5T_NATIVE_LONG, 1, &nl);
    rc |= attr_str(g, "isosweep_version", ISW_VERSION " (" ISW_GIT_REV ")");
    rc |= attr_str(g, "axes", axes);
    return rc;
}

/* Every row of fit_fields as a dataset of g (the flag's with its CF flag attributes), through
 * the scratch buf of n doubles. 0 or -1. */
static int write_fields(hid_t f, hid_t g, size_t ncases, const isw_frag *fits, void *buf)
{
    size_t n = ncases * ISW_FRAG_PER_CASE;
    char gunits[64];
    level_units(f, gunits, sizeof gunits);
    int rc = 0;
    for (int i = 0; i < NFIT_FIELDS && !rc; i++) {
        const fit_field *ff = &fit_fields[i];
        fit_gather(fits, n, ff, buf);
        hid_t d = -1;
        rc = write_one(f, g, ff->name, ff->is_flag ? H5T_STD_U32LE : H5T_IEEE_F64LE,
                       ff->is_flag ? H5T_NATIVE_UINT32 : H5T_NATIVE_DOUBLE, ncases, buf,
                       ff->level_units ? gunits : ff->units, ff->desc, &d);
        if (!rc && ff->is_flag) rc = flag_attrs(d);
        if (d >= 0) H5Dclose(d);
    }
    return rc;
}

isw_status isw_cube_write_fragility(const char *path, size_t ncases, const isw_frag *fits,
                                    size_t nrecords, size_t nlevels, isw_err *err)
{
    quiet q;
    quiet_on(&q);
    isw_status st = ISW_OK;
    double *buf = isw_alloc(ncases * ISW_FRAG_PER_CASE * sizeof *buf);
    hid_t f = -1, g = -1;
    if (!buf) {
        st = isw_err_set(err, ISW_ERR_NOMEM, "%s: out of memory", path);
        goto out;
    }
    st = open_complete(path, ncases, &f, err);
    if (st != ISW_OK) goto out;
    if (drop_group(f) < 0) {
        st = isw_err_set(err, ISW_ERR_IO, "%s: cannot remove the old /fragility", path);
        goto out;
    }
    g = H5Gcreate2(f, GROUP, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (g < 0 || group_attrs(g, nrecords, nlevels) || write_fields(f, g, ncases, fits, buf))
        st = isw_err_set(err, ISW_ERR_IO, "%s: writing /fragility failed", path);
out:
    if (g >= 0) H5Gclose(g);
    if (f >= 0 && H5Fclose(f) < 0 && st == ISW_OK)
        st = isw_err_set(err, ISW_ERR_IO, "%s: closing failed (disk full?)", path);
    quiet_off(&q);
    isw_free(buf);
    return st;
}

static int read_one(hid_t g, const char *name, hid_t mtype, size_t n, void *out)
{
    if (H5Lexists(g, name, H5P_DEFAULT) <= 0) return -1;
    hid_t d = H5Dopen2(g, name, H5P_DEFAULT);
    if (d < 0) return -1;
    hid_t sp = H5Dget_space(d);
    hssize_t np = H5Sget_simple_extent_npoints(sp);
    int rc = np < 0 || (size_t)np != n ? -2 : 0;
    if (!rc && H5Dread(d, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, out) < 0) rc = -1;
    H5Sclose(sp);
    H5Dclose(d);
    return rc;
}

isw_status isw_cube_read_fragility(const char *path, size_t ncases, isw_frag *fits, int *present,
                                   isw_err *err)
{
    *present = 0;
    quiet q;
    quiet_on(&q);
    isw_status st = ISW_OK;
    size_t n = ncases * ISW_FRAG_PER_CASE;
    double *buf = isw_alloc(n * sizeof *buf);
    isw_frag *got = isw_calloc(n ? n : 1, sizeof *got); /* fits stay untouched on failure */
    hid_t f = -1, g = -1;
    if (!buf || !got) {
        st = isw_err_set(err, ISW_ERR_NOMEM, "%s: out of memory", path);
        goto out;
    }
    f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    if (f < 0) {
        st = isw_err_set(err, ISW_ERR_IO, "%s: cannot open", path);
        goto out;
    }
    if (H5Lexists(f, GROUP, H5P_DEFAULT) <= 0) goto out;
    g = H5Gopen2(f, GROUP, H5P_DEFAULT);
    for (int i = 0; i < NFIT_FIELDS && st == ISW_OK; i++) {
        const fit_field *ff = &fit_fields[i];
        int rc = read_one(g, ff->name, ff->is_flag ? H5T_NATIVE_UINT32 : H5T_NATIVE_DOUBLE, n, buf);
        if (rc == -2)
            st = isw_err_set(err, ISW_ERR_PARSE, "%s: /fragility/%s is not [%zu][%d][%d]", path,
                             ff->name, ncases, ISW_NMEASURES, ISW_NDS);
        else if (rc)
            st = isw_err_set(err, ISW_ERR_PARSE, "%s: /fragility/%s is missing or unreadable", path,
                             ff->name);
        else
            fit_scatter(got, n, ff, buf);
    }
    if (st == ISW_OK) {
        if (n) memcpy(fits, got, n * sizeof *fits); /* iterations 0, from the calloc */
        *present = 1;
    }
out:
    if (g >= 0) H5Gclose(g);
    if (f >= 0) H5Fclose(f);
    quiet_off(&q);
    isw_free(buf);
    isw_free(got);
    return st;
}

/* The interval attributes of one bounds dataset. */
static int ci_attrs(hid_t d, isw_frag_ci_method method, const isw_frag_ci_opts *o)
{
    double level = o->level;
    long reps = (long)o->replicates;
    unsigned long long seed = (unsigned long long)o->seed;
    return attr_vec(d, "level", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 1, &level) |
           attr_str(d, "method", isw_frag_ci_method_key(method)) |
           attr_str(d, "method_description", isw_frag_ci_method_text(method)) |
           attr_vec(d, "replicates", H5T_STD_I64LE, H5T_NATIVE_LONG, 1, &reps) |
           attr_vec(d, "seed", H5T_STD_U64LE, H5T_NATIVE_ULLONG, 1, &seed);
}

static const char *const ci_names[4] = {"theta_lo", "theta_hi", "beta_lo", "beta_hi"};
/* The isw_frag_ci field stored as ci_names[i]. */
static const size_t ci_offs[4] = {offsetof(isw_frag_ci, theta_lo_g),
                                  offsetof(isw_frag_ci, theta_hi_g), offsetof(isw_frag_ci, beta_lo),
                                  offsetof(isw_frag_ci, beta_hi)};
#define CI_FIELD(c, i) (*(double *)((char *)(c) + ci_offs[i]))

isw_status isw_cube_write_fragility_ci(const char *path, size_t ncases, const isw_frag_ci *ci,
                                       isw_frag_ci_method method, const isw_frag_ci_opts *o,
                                       isw_err *err)
{
    static const char *const desc[4] = {
        "lower confidence bound of theta (g; NaN: no interval, see flag; 0: unbounded)",
        "upper confidence bound of theta (g; NaN: no interval, see flag; inf: unbounded)",
        "lower confidence bound of beta (NaN: no interval, see flag)",
        "upper confidence bound of beta (NaN: no interval, see flag; inf: unbounded)"};
    quiet q;
    quiet_on(&q);
    isw_status st = ISW_OK;
    size_t n = ncases * ISW_FRAG_PER_CASE;
    double *v = isw_alloc(n * sizeof *v);
    hid_t f = -1, g = -1;
    if (!v) {
        st = isw_err_set(err, ISW_ERR_NOMEM, "%s: out of memory", path);
        goto out;
    }
    f = H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT);
    g = f >= 0 && H5Lexists(f, GROUP, H5P_DEFAULT) > 0 ? H5Gopen2(f, GROUP, H5P_DEFAULT) : -1;
    if (g < 0) {
        st = isw_err_set(err, ISW_ERR_IO, "%s: cannot open /fragility read-write", path);
        goto out;
    }
    char gunits[64]; /* theta's bounds are levels: their units are /levels' */
    level_units(f, gunits, sizeof gunits);
    for (int i = 0; i < 4 && st == ISW_OK; i++) {
        for (size_t j = 0; j < n; j++)
            v[j] = CI_FIELD(&ci[j], i);
        hid_t d = -1;
        int rc = H5Lexists(g, ci_names[i], H5P_DEFAULT) > 0 && drop(f, g, ci_names[i]) < 0;
        if (!rc)
            rc = write_one(f, g, ci_names[i], H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, ncases, v,
                           i < 2 ? gunits : "1", desc[i], &d);
        if (!rc) rc = ci_attrs(d, method, o);
        if (d >= 0) H5Dclose(d);
        if (rc)
            st =
                isw_err_set(err, ISW_ERR_IO, "%s: writing /fragility/%s failed", path, ci_names[i]);
    }
out:
    if (g >= 0) H5Gclose(g);
    if (f >= 0 && H5Fclose(f) < 0 && st == ISW_OK)
        st = isw_err_set(err, ISW_ERR_IO, "%s: closing failed (disk full?)", path);
    quiet_off(&q);
    isw_free(v);
    return st;
}

isw_status isw_cube_read_fragility_ci(const char *path, size_t ncases, isw_frag_ci *ci,
                                      int *present, double *level, isw_err *err)
{
    *present = 0;
    quiet q;
    quiet_on(&q);
    isw_status st = ISW_OK;
    size_t n = ncases * ISW_FRAG_PER_CASE;
    double *v = isw_alloc(n * sizeof *v);
    hid_t f = -1, g = -1;
    if (!v) {
        st = isw_err_set(err, ISW_ERR_NOMEM, "%s: out of memory", path);
        goto out;
    }
    f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    if (f < 0) {
        st = isw_err_set(err, ISW_ERR_IO, "%s: cannot open", path);
        goto out;
    }
    if (H5Lexists(f, GROUP, H5P_DEFAULT) <= 0) goto out;
    g = H5Gopen2(f, GROUP, H5P_DEFAULT);
    if (g < 0 || H5Lexists(g, ci_names[0], H5P_DEFAULT) <= 0) goto out;
    for (int i = 0; i < 4 && st == ISW_OK; i++) {
        int rc = read_one(g, ci_names[i], H5T_NATIVE_DOUBLE, n, v);
        if (rc) {
            st = isw_err_set(err, ISW_ERR_PARSE, "%s: /fragility/%s is %s", path, ci_names[i],
                             rc == -2 ? "not [case][measure][DS] of this cube"
                                      : "missing or unreadable");
            break;
        }
        for (size_t j = 0; j < n; j++)
            CI_FIELD(&ci[j], i) = v[j];
    }
    if (st == ISW_OK && level) {
        hid_t d = H5Dopen2(g, ci_names[0], H5P_DEFAULT);
        hid_t a = d >= 0 && H5Aexists(d, "level") > 0 ? H5Aopen(d, "level", H5P_DEFAULT) : -1;
        if (a < 0 || H5Aread(a, H5T_NATIVE_DOUBLE, level) < 0)
            st = isw_err_set(err, ISW_ERR_PARSE, "%s: /fragility/theta_lo has no level", path);
        if (a >= 0) H5Aclose(a);
        if (d >= 0) H5Dclose(d);
    }
    if (st == ISW_OK) *present = 1;
out:
    if (g >= 0) H5Gclose(g);
    if (f >= 0) H5Fclose(f);
    quiet_off(&q);
    isw_free(v);
    return st;
}

isw_status isw_cube_read_peaks_block(const char *path, const isw_cube *cube, size_t c0, size_t n,
                                     double *out, isw_err *err)
{
    if (!cube->has_peaks)
        return isw_err_set(err, ISW_ERR_RANGE, "%s keeps no per-analysis peaks", path);
    if (c0 > cube->ncases || n > cube->ncases - c0)
        return isw_err_set(err, ISW_ERR_RANGE, "%s: cases %zu..%zu out of range (%zu cases)", path,
                           c0, c0 + n, cube->ncases);
    quiet q;
    quiet_on(&q);
    isw_status st = ISW_OK;
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    hid_t d = f >= 0 ? H5Dopen2(f, "peaks", H5P_DEFAULT) : -1;
    hid_t fs = d >= 0 ? H5Dget_space(d) : -1;
    hsize_t start[4] = {c0, 0, 0, 0}, cnt[4] = {n, cube->nrecords, cube->nlevels, ISW_NMEASURES};
    hid_t ms = H5Screate_simple(4, cnt, NULL);
    if (fs < 0 || H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, cnt, NULL) < 0 ||
        H5Dread(d, H5T_NATIVE_DOUBLE, ms, fs, H5P_DEFAULT, out) < 0)
        st = isw_err_set(err, ISW_ERR_IO, "%s: cannot read /peaks of cases %zu..%zu", path, c0,
                         c0 + n - 1);
    H5Sclose(ms);
    if (fs >= 0) H5Sclose(fs);
    if (d >= 0) H5Dclose(d);
    if (f >= 0) H5Fclose(f);
    quiet_off(&q);
    return st;
}
