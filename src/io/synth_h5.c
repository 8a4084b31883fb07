/* synth_h5.c - interim HDF5 record library for the synthetic suite (see synth_h5.h; replaced
 * by the isw_reclib_* API at merge). HDF5's automatic error printing is off inside these
 * calls: library code does not print, failures come back as isw_status with the path. */
#include "isosweep/synth_h5.h"

#include <errno.h>
#include <hdf5.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

/* Suspend HDF5's error printing for the duration of a call. */
typedef struct h5_quiet {
    H5E_auto2_t fn;
    void *data;
} h5_quiet;

static h5_quiet quiet_on(void)
{
    h5_quiet q;
    H5Eget_auto2(H5E_DEFAULT, &q.fn, &q.data);
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    return q;
}

static void quiet_off(h5_quiet q)
{
    H5Eset_auto2(H5E_DEFAULT, q.fn, q.data);
}

static int attr_double(hid_t loc, const char *name, double v)
{
    hid_t sp = H5Screate(H5S_SCALAR);
    hid_t a = sp < 0 ? -1 : H5Acreate2(loc, name, H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT);
    int rc = a < 0 || H5Awrite(a, H5T_NATIVE_DOUBLE, &v) < 0 ? -1 : 0;
    if (a >= 0)
        H5Aclose(a);
    if (sp >= 0)
        H5Sclose(sp);
    return rc;
}

static int attr_u64(hid_t loc, const char *name, unsigned long long v)
{
    hid_t sp = H5Screate(H5S_SCALAR);
    hid_t a = sp < 0 ? -1 : H5Acreate2(loc, name, H5T_STD_U64LE, sp, H5P_DEFAULT, H5P_DEFAULT);
    int rc = a < 0 || H5Awrite(a, H5T_NATIVE_ULLONG, &v) < 0 ? -1 : 0;
    if (a >= 0)
        H5Aclose(a);
    if (sp >= 0)
        H5Sclose(sp);
    return rc;
}

/* Variable-length UTF-8 string: h5py reads it as str. */
static int attr_str(hid_t loc, const char *name, const char *s)
{
    hid_t t = H5Tcopy(H5T_C_S1);
    if (t < 0)
        return -1;
    H5Tset_size(t, H5T_VARIABLE);
    H5Tset_cset(t, H5T_CSET_UTF8);
    hid_t sp = H5Screate(H5S_SCALAR);
    hid_t a = sp < 0 ? -1 : H5Acreate2(loc, name, t, sp, H5P_DEFAULT, H5P_DEFAULT);
    int rc = a < 0 || H5Awrite(a, t, &s) < 0 ? -1 : 0;
    if (a >= 0)
        H5Aclose(a);
    if (sp >= 0)
        H5Sclose(sp);
    H5Tclose(t);
    return rc;
}

static int write_record(hid_t grp, const isw_record *r, const isw_synth_report *rep, size_t i)
{
    hsize_t dims[1] = {(hsize_t)r->npts};
    hid_t sp = H5Screate_simple(1, dims, NULL);
    hid_t d = sp < 0 ? -1
                     : H5Dcreate2(grp, r->name, H5T_IEEE_F64LE, sp, H5P_DEFAULT, H5P_DEFAULT,
                                  H5P_DEFAULT);
    int rc = d < 0 || H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, r->acc_g) < 0
                 ? -1
                 : 0;
    if (rc == 0)
        rc = attr_double(d, "dt_s", r->dt_s) | attr_str(d, "units", "g") |
             attr_str(d, "source", r->source);
    if (rc == 0 && rep)
        rc = attr_double(d, "t_rise_s", rep->t_rise_s[i]) |
             attr_double(d, "t_strong_s", rep->t_strong_s[i]) |
             attr_double(d, "decay_per_s", rep->decay_per_s[i]) |
             attr_double(d, "worst_dev_pct", rep->worst_pct[i]);
    if (d >= 0)
        H5Dclose(d);
    if (sp >= 0)
        H5Sclose(sp);
    return rc;
}

isw_status isw_synth_h5_write(const char *path, isw_record *const *recs, size_t n,
                              const isw_synth_opts *o, const isw_synth_report *rep,
                              const char *target_name, int overwrite, isw_err *err)
{
    if (!overwrite && access(path, F_OK) == 0)
        return isw_err_set(err, ISW_ERR_EXISTS, "%s: exists (use --force to overwrite)", path);
    size_t plen = strlen(path);
    char *tmp = isw_alloc(plen + 5);
    if (!tmp)
        return isw_err_set(err, ISW_ERR_NOMEM, "%s: out of memory", path);
    memcpy(tmp, path, plen);
    memcpy(tmp + plen, ".tmp", 5);
    isw_status st = ISW_OK;
    h5_quiet q = quiet_on();
    hid_t gcpl = -1, grp = -1;
    hid_t f = H5Fcreate(tmp, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (f < 0) {
        st = isw_err_set(err, ISW_ERR_IO, "%s: cannot create HDF5 file", tmp);
        goto done;
    }
    int rc = attr_str(f, "format", "isosweep record library") | attr_u64(f, "version", 1) |
             attr_str(f, "generator", "isosweep records synth") |
             attr_u64(f, "count", (unsigned long long)n);
    if (o)
        rc |= attr_u64(f, "seed", (unsigned long long)o->seed) | attr_double(f, "dt_s", o->dt_s) |
              attr_u64(f, "npts", (unsigned long long)o->npts) | attr_double(f, "zeta", o->zeta) |
              attr_u64(f, "passes", o->passes) | attr_double(f, "band_lo_s", o->band_lo_s) |
              attr_double(f, "band_hi_s", o->band_hi_s) |
              attr_double(f, "tol_record", o->tol_record) |
              attr_double(f, "tol_mean", o->tol_mean);
    if (target_name)
        rc |= attr_str(f, "target", target_name);
    if (rep)
        rc |= attr_double(f, "record_worst_pct", rep->record_worst_pct) |
              attr_double(f, "mean_worst_pct", rep->mean_worst_pct) |
              attr_double(f, "long_record_worst_pct", rep->long_record_worst_pct) |
              attr_double(f, "long_mean_worst_pct", rep->long_mean_worst_pct);
    gcpl = H5Pcreate(H5P_GROUP_CREATE);
    if (gcpl >= 0)
        H5Pset_link_creation_order(gcpl, H5P_CRT_ORDER_TRACKED | H5P_CRT_ORDER_INDEXED);
    grp = rc || gcpl < 0 ? -1 : H5Gcreate2(f, "records", H5P_DEFAULT, gcpl, H5P_DEFAULT);
    if (grp < 0) {
        st = isw_err_set(err, ISW_ERR_IO, "%s: cannot write the library header", tmp);
        goto done;
    }
    for (size_t i = 0; i < n; i++)
        if (write_record(grp, recs[i], rep, i) != 0) {
            st = isw_err_set(err, ISW_ERR_IO, "%s: cannot write record %s", tmp, recs[i]->name);
            goto done;
        }
done:
    if (grp >= 0)
        H5Gclose(grp);
    if (gcpl >= 0)
        H5Pclose(gcpl);
    if (f >= 0 && H5Fclose(f) < 0 && st == ISW_OK)
        st = isw_err_set(err, ISW_ERR_IO, "%s: cannot close HDF5 file", tmp);
    quiet_off(q);
    if (st == ISW_OK && rename(tmp, path) != 0)
        st = isw_err_set(err, ISW_ERR_IO, "%s: cannot rename to %s: %s", tmp, path,
                         strerror(errno));
    if (st != ISW_OK)
        remove(tmp);
    isw_free(tmp);
    return st;
}

int isw_synth_h5_is_hdf5(const char *path)
{
    static const unsigned char sig[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
    unsigned char buf[8];
    FILE *fp = fopen(path, "rb");
    if (!fp)
        return 0;
    size_t got = fread(buf, 1, 8, fp);
    fclose(fp);
    return got == 8 && memcmp(buf, sig, 8) == 0;
}

static isw_status read_one(hid_t grp, const char *path, const char *name, isw_record **out,
                           isw_err *err)
{
    *out = NULL;
    isw_status st = ISW_OK;
    double *buf = NULL;
    hid_t sp = -1, a = -1;
    hid_t d = H5Dopen2(grp, name, H5P_DEFAULT);
    if (d < 0)
        return isw_err_set(err, ISW_ERR_IO, "%s: no record '%s' in /records", path, name);
    sp = H5Dget_space(d);
    hsize_t dims[1] = {0};
    if (sp < 0 || H5Sget_simple_extent_ndims(sp) != 1 ||
        H5Sget_simple_extent_dims(sp, dims, NULL) < 0) {
        st = isw_err_set(err, ISW_ERR_IO, "%s:%s: not a one-dimensional record", path, name);
        goto done;
    }
    double dt = 0.0;
    a = H5Aopen(d, "dt_s", H5P_DEFAULT);
    if (a < 0 || H5Aread(a, H5T_NATIVE_DOUBLE, &dt) < 0) {
        st = isw_err_set(err, ISW_ERR_IO, "%s:%s: no dt_s attribute", path, name);
        goto done;
    }
    if (dims[0] < 1 || dims[0] > ISW_RECORD_MAX_NPTS) {
        st = isw_err_set(err, ISW_ERR_RANGE, "%s:%s: %llu samples", path, name,
                         (unsigned long long)dims[0]);
        goto done;
    }
    size_t n = (size_t)dims[0];
    buf = isw_alloc(n * sizeof(double));
    if (!buf) {
        st = isw_err_set(err, ISW_ERR_NOMEM, "%s:%s: out of memory", path, name);
        goto done;
    }
    if (H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) < 0) {
        st = isw_err_set(err, ISW_ERR_IO, "%s:%s: cannot read samples", path, name);
        goto done;
    }
    char src[1024];
    snprintf(src, sizeof src, "%s:%s", path, name);
    st = isw_record_create(name, src, dt, buf, n, out, err);
done:
    isw_free(buf);
    if (a >= 0)
        H5Aclose(a);
    if (sp >= 0)
        H5Sclose(sp);
    H5Dclose(d);
    return st;
}

isw_status isw_synth_h5_read(const char *path, const char *name, isw_record ***recs_out,
                             size_t *n, isw_err *err)
{
    *recs_out = NULL;
    *n = 0;
    if (!isw_synth_h5_is_hdf5(path))
        return isw_err_set(err, ISW_ERR_IO, "%s: not an HDF5 file", path);
    isw_status st = ISW_OK;
    isw_record **recs = NULL;
    size_t cnt = 0;
    h5_quiet q = quiet_on();
    hid_t grp = -1;
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    if (f < 0) {
        st = isw_err_set(err, ISW_ERR_IO, "%s: cannot open HDF5 file", path);
        goto done;
    }
    grp = H5Gopen2(f, "records", H5P_DEFAULT);
    H5G_info_t info;
    if (grp < 0 || H5Gget_info(grp, &info) < 0) {
        st = isw_err_set(err, ISW_ERR_IO, "%s: not a record library (no /records group)", path);
        goto done;
    }
    size_t total = name ? 1 : (size_t)info.nlinks;
    if (total == 0) {
        st = isw_err_set(err, ISW_ERR_RANGE, "%s: the library holds no records", path);
        goto done;
    }
    recs = isw_calloc(total, sizeof *recs);
    if (!recs) {
        st = isw_err_set(err, ISW_ERR_NOMEM, "%s: out of memory", path);
        goto done;
    }
    if (name) {
        st = read_one(grp, path, name, &recs[0], err);
        cnt = st == ISW_OK ? 1 : 0;
        goto done;
    }
    for (size_t i = 0; i < total; i++) {
        char lname[256];
        ssize_t len = H5Lget_name_by_idx(grp, ".", H5_INDEX_CRT_ORDER, H5_ITER_INC, (hsize_t)i,
                                         lname, sizeof lname, H5P_DEFAULT);
        if (len < 0) /* a library written without creation order: name order */
            len = H5Lget_name_by_idx(grp, ".", H5_INDEX_NAME, H5_ITER_INC, (hsize_t)i, lname,
                                     sizeof lname, H5P_DEFAULT);
        if (len < 0 || (size_t)len >= sizeof lname) {
            st = isw_err_set(err, ISW_ERR_IO, "%s: cannot list record %zu", path, i + 1);
            goto done;
        }
        st = read_one(grp, path, lname, &recs[i], err);
        if (st != ISW_OK)
            goto done;
        cnt++;
    }
done:
    if (grp >= 0)
        H5Gclose(grp);
    if (f >= 0)
        H5Fclose(f);
    quiet_off(q);
    if (st == ISW_OK) {
        *recs_out = recs;
        *n = cnt;
        recs = NULL;
    }
    isw_synth_free_suite(recs, cnt);
    return st;
}
