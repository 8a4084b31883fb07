/* reclib.c - HDF5 record libraries (layout in reclib.h); the general record loader is the
 * resolver's (recsrc.c). Only this file of the record code touches HDF5; the text formats
 * live in core/record.c. */
#include "isosweep/reclib.h"

#include "isosweep/afile.h"
#include "isosweep/recsrc.h"

#include <dirent.h>
#include <errno.h>
#include <fcntl.h>
#include <hdf5.h>
#include <limits.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/stat.h>
#include <unistd.h>

#define RECLIB_FORMAT "isosweep-reclib"
#define RECLIB_VERSION 1
#define CHUNK_PTS 16384

static void quiet_hdf5(void)
{
    /* Library code never prints: HDF5 failures become ISW_ERR_IO messages instead. */
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
}

int isw_reclib_is_library(const char *path)
{
    static const unsigned char sig[8] = {0x89, 'H', 'D', 'F', '\r', '\n', 0x1a, '\n'};
    unsigned char b[8];
    FILE *fp = fopen(path, "rb");
    if (!fp) return 0;
    size_t n = fread(b, 1, 8, fp);
    fclose(fp);
    return n == 8 && memcmp(b, sig, 8) == 0;
}

/* ---- writing --------------------------------------------------------------------------------- */

static int name_ok(const char *s)
{
    if (!s || !*s || strcmp(s, ".") == 0 || strcmp(s, "..") == 0) return 0;
    for (const unsigned char *p = (const unsigned char *)s; *p; p++)
        if (*p == '/' || *p == ':' || *p < 0x20 || *p == 0x7f) return 0;
    return 1;
}

static hid_t str_type(size_t len)
{
    hid_t t = H5Tcopy(H5T_C_S1);
    if (t < 0) return t;
    if (H5Tset_size(t, len > 0 ? len : 1) < 0 || H5Tset_strpad(t, H5T_STR_NULLTERM) < 0) {
        H5Tclose(t);
        return -1;
    }
    return t;
}

static int attr_write(hid_t loc, const char *name, hid_t ftype, hid_t mtype, const void *v)
{
    hid_t sp = H5Screate(H5S_SCALAR);
    if (sp < 0) return -1;
    hid_t a = H5Acreate2(loc, name, ftype, sp, H5P_DEFAULT, H5P_DEFAULT);
    int rc = a >= 0 && H5Awrite(a, mtype, v) >= 0 ? 0 : -1;
    if (a >= 0) H5Aclose(a);
    H5Sclose(sp);
    return rc;
}

static int attr_str(hid_t loc, const char *name, const char *s)
{
    hid_t t = str_type(strlen(s) + 1);
    if (t < 0) return -1;
    int rc = attr_write(loc, name, t, t, s);
    H5Tclose(t);
    return rc;
}

static int attr_dbl(hid_t loc, const char *name, double d)
{
    return attr_write(loc, name, H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, &d);
}

static int attr_i64(hid_t loc, const char *name, long long i)
{
    return attr_write(loc, name, H5T_STD_I64LE, H5T_NATIVE_LLONG, &i);
}

static int write_names(hid_t f, const isw_record *const *recs, size_t n)
{
    size_t w = 1;
    for (size_t i = 0; i < n; i++) {
        size_t l = strlen(recs[i]->name) + 1;
        w = l > w ? l : w;
    }
    char *buf = isw_calloc(n ? n : 1, w);
    if (!buf) return -2;
    for (size_t i = 0; i < n; i++)
        memcpy(buf + i * w, recs[i]->name, strlen(recs[i]->name));
    hsize_t dims[1] = {(hsize_t)n};
    hid_t t = str_type(w), sp = H5Screate_simple(1, dims, NULL), d = -1;
    int rc = -1;
    if (t >= 0 && sp >= 0) {
        d = H5Dcreate2(f, "names", t, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        rc = d >= 0 && (n == 0 || H5Dwrite(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) >= 0) ? 0 : -1;
    }
    if (d >= 0) H5Dclose(d);
    if (sp >= 0) H5Sclose(sp);
    if (t >= 0) H5Tclose(t);
    isw_free(buf);
    return rc;
}

static int write_record(hid_t grp, const isw_record *r)
{
    hid_t g = H5Gcreate2(grp, r->name, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (g < 0) return -1;
    int rc = -1;
    hsize_t dims[1] = {(hsize_t)r->npts};
    hsize_t chunk[1] = {(hsize_t)(r->npts < CHUNK_PTS ? r->npts : CHUNK_PTS)};
    hid_t sp = H5Screate_simple(1, dims, NULL), dcpl = H5Pcreate(H5P_DATASET_CREATE), d = -1;
    if (sp >= 0 && dcpl >= 0 && H5Pset_chunk(dcpl, 1, chunk) >= 0 && H5Pset_shuffle(dcpl) >= 0 &&
        H5Pset_deflate(dcpl, 4) >= 0) {
        d = H5Dcreate2(g, "acc_g", H5T_IEEE_F64LE, sp, H5P_DEFAULT, dcpl, H5P_DEFAULT);
        if (d >= 0 &&
            H5Dwrite(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, r->acc_g) >= 0 &&
            attr_dbl(g, "dt_s", r->dt_s) == 0 && attr_i64(g, "npts", (long long)r->npts) == 0 &&
            attr_str(g, "source", r->source ? r->source : "") == 0)
            rc = 0;
    }
    if (d >= 0) H5Dclose(d);
    if (dcpl >= 0) H5Pclose(dcpl);
    if (sp >= 0) H5Sclose(sp);
    H5Gclose(g);
    return rc;
}

/* The records' names must be usable as dataset names and unique. */
static isw_status check_names(const char *path, const isw_record *const *recs, size_t n,
                              isw_err *err)
{
    for (size_t i = 0; i < n; i++) {
        if (!name_ok(recs[i]->name))
            return isw_err_set(err, ISW_ERR_USAGE,
                               "%s: record name '%s' is empty or has '/', ':' or control "
                               "characters",
                               path, recs[i]->name ? recs[i]->name : "");
        for (size_t j = 0; j < i; j++)
            if (strcmp(recs[i]->name, recs[j]->name) == 0)
                return isw_err_set(err, ISW_ERR_USAGE, "%s: record name '%s' appears twice", path,
                                   recs[i]->name);
    }
    return ISW_OK;
}

/* The caller's root attributes must be named, unique and not the library's own. */
static isw_status check_attrs(const char *path, const isw_reclib_attr *attrs, size_t nattrs,
                              isw_err *err)
{
    for (size_t i = 0; i < nattrs; i++) {
        const char *an = attrs[i].name;
        if (!an || !*an || strchr(an, '/') || strcmp(an, "format") == 0 ||
            strcmp(an, "format_version") == 0 || strcmp(an, "count") == 0)
            return isw_err_set(err, ISW_ERR_USAGE, "%s: attribute name '%s' is reserved or empty",
                               path, an ? an : "");
        for (size_t j = 0; j < i; j++)
            if (strcmp(an, attrs[j].name) == 0)
                return isw_err_set(err, ISW_ERR_USAGE, "%s: attribute '%s' appears twice", path,
                                   an);
    }
    return ISW_OK;
}

/* Everything of the library into the open file f (named tmp in messages): the root
 * attributes, /names and one dataset per record under /records. */
static isw_status write_contents(hid_t f, const char *tmp, const isw_record *const *recs, size_t n,
                                 const isw_reclib_attr *attrs, size_t nattrs, isw_err *err)
{
    if (attr_str(f, "format", RECLIB_FORMAT) || attr_i64(f, "format_version", RECLIB_VERSION) ||
        attr_i64(f, "count", (long long)n))
        return isw_err_set(err, ISW_ERR_IO, "%s: cannot write the root attributes", tmp);
    for (size_t i = 0; i < nattrs; i++) {
        const isw_reclib_attr *a = &attrs[i];
        int rc = a->kind == ISW_RECLIB_ATTR_STRING   ? attr_str(f, a->name, a->s ? a->s : "")
                 : a->kind == ISW_RECLIB_ATTR_DOUBLE ? attr_dbl(f, a->name, a->d)
                                                     : attr_i64(f, a->name, a->i);
        if (rc)
            return isw_err_set(err, ISW_ERR_IO, "%s: cannot write attribute '%s'", tmp, a->name);
    }
    int rc = write_names(f, recs, n);
    if (rc)
        return rc == -2 ? isw_err_set(err, ISW_ERR_NOMEM, "%s: out of memory", tmp)
                        : isw_err_set(err, ISW_ERR_IO, "%s: cannot write /names", tmp);
    hid_t g = H5Gcreate2(f, "records", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (g < 0) return isw_err_set(err, ISW_ERR_IO, "%s: cannot create /records", tmp);
    isw_status st = ISW_OK;
    for (size_t i = 0; i < n && st == ISW_OK; i++)
        if (write_record(g, recs[i]))
            st = isw_err_set(err, ISW_ERR_IO, "%s: cannot write record '%s'", tmp, recs[i]->name);
    H5Gclose(g);
    return st;
}

isw_status isw_reclib_write(const char *path, const isw_record *const *recs, size_t n,
                            const isw_reclib_attr *attrs, size_t nattrs, unsigned flags,
                            isw_err *err)
{
    quiet_hdf5();
    int overwrite = (flags & ISW_RECLIB_OVERWRITE) != 0;
    isw_status st = check_names(path, recs, n, err);
    if (st == ISW_OK) st = check_attrs(path, attrs, nattrs, err);
    if (st != ISW_OK) return st;
    if (!overwrite && access(path, F_OK) == 0)
        return isw_err_set(err, ISW_ERR_EXISTS, "%s: exists (use --force to overwrite)", path);
    size_t plen = strlen(path);
    char *tmp = isw_alloc(plen + 5);
    if (!tmp) return isw_err_set(err, ISW_ERR_NOMEM, "%s: out of memory", path);
    memcpy(tmp, path, plen);
    memcpy(tmp + plen, ".tmp", 5);

    hid_t f = H5Fcreate(tmp, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (f < 0) {
        st = isw_err_set(err, ISW_ERR_IO, "%s: cannot create HDF5 file", tmp);
        goto out;
    }
    st = write_contents(f, tmp, recs, n, attrs, nattrs, err);
    if (H5Fclose(f) < 0 && st == ISW_OK)
        st = isw_err_set(err, ISW_ERR_IO, "%s: cannot close HDF5 file", tmp);
    if (st == ISW_OK)
        st = isw_afile_commit(tmp, path, overwrite ? ISW_AFILE_REPLACE : 0, err);
    else
        unlink(tmp);
out:
    isw_free(tmp);
    return st;
}

/* ---- reading --------------------------------------------------------------------------------- */

static isw_status open_lib(const char *path, hid_t *f, isw_err *err)
{
    quiet_hdf5();
    *f = -1;
    if (access(path, R_OK) != 0)
        return isw_err_set(err, ISW_ERR_IO, "%s: cannot open: %s", path, strerror(errno));
    if (!isw_reclib_is_library(path))
        return isw_err_set(err, ISW_ERR_IO, "%s: not an HDF5 file", path);
    hid_t h = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    if (h < 0) return isw_err_set(err, ISW_ERR_IO, "%s: cannot open HDF5 file", path);
    char fmt[32] = "";
    int ok = 0;
    if (H5Aexists(h, "format") > 0) {
        hid_t a = H5Aopen(h, "format", H5P_DEFAULT);
        hid_t t = str_type(sizeof fmt);
        if (a >= 0 && t >= 0) {
            hid_t ft = H5Aget_type(a);
            if (ft >= 0 && H5Tget_class(ft) == H5T_STRING && !H5Tis_variable_str(ft) &&
                H5Tget_size(ft) <= sizeof fmt && H5Aread(a, t, fmt) >= 0)
                ok = strcmp(fmt, RECLIB_FORMAT) == 0;
            if (ft >= 0) H5Tclose(ft);
        }
        if (t >= 0) H5Tclose(t);
        if (a >= 0) H5Aclose(a);
    }
    if (!ok) {
        H5Fclose(h);
        return isw_err_set(err, ISW_ERR_PARSE,
                           "%s: not an isosweep record library (no format='%s' attribute)", path,
                           RECLIB_FORMAT);
    }
    *f = h;
    return ISW_OK;
}

static isw_status read_names(hid_t f, const char *path, char ***names, size_t *n, isw_err *err)
{
    *names = NULL;
    *n = 0;
    isw_status st = ISW_OK;
    hid_t d = H5Dopen2(f, "names", H5P_DEFAULT), sp = -1, ft = -1, mt = -1;
    char *buf = NULL;
    char **out = NULL;
    if (d < 0) return isw_err_set(err, ISW_ERR_PARSE, "%s: library has no /names dataset", path);
    sp = H5Dget_space(d);
    ft = H5Dget_type(d);
    hsize_t dims[1] = {0};
    if (sp < 0 || ft < 0 || H5Sget_simple_extent_ndims(sp) != 1 ||
        H5Sget_simple_extent_dims(sp, dims, NULL) < 0 || H5Tget_class(ft) != H5T_STRING ||
        H5Tis_variable_str(ft)) {
        st = isw_err_set(err, ISW_ERR_PARSE, "%s: /names is not a 1-D fixed-length string list",
                         path);
        goto done;
    }
    size_t w = H5Tget_size(ft), cnt = (size_t)dims[0];
    if (w == 0 || w > 4096 || cnt > ((size_t)1 << 24)) {
        st = isw_err_set(err, ISW_ERR_PARSE, "%s: /names has an unreasonable shape", path);
        goto done;
    }
    mt = str_type(w);
    buf = isw_calloc(cnt ? cnt : 1, w + 1);
    out = isw_calloc(cnt ? cnt : 1, sizeof *out);
    if (mt < 0 || !buf || !out) {
        st = isw_err_set(err, ISW_ERR_NOMEM, "%s: out of memory", path);
        goto done;
    }
    if (cnt && H5Dread(d, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, buf) < 0) {
        st = isw_err_set(err, ISW_ERR_IO, "%s: cannot read /names", path);
        goto done;
    }
    for (size_t i = 0; i < cnt; i++) {
        char tmp[4097];
        memcpy(tmp, buf + i * w, w);
        tmp[w] = '\0';
        out[i] = isw_strdup(tmp);
        if (!out[i]) {
            st = isw_err_set(err, ISW_ERR_NOMEM, "%s: out of memory", path);
            isw_reclib_names_free(out, i);
            out = NULL;
            goto done;
        }
    }
    *names = out;
    *n = cnt;
    out = NULL;
done:
    isw_free(out);
    isw_free(buf);
    if (mt >= 0) H5Tclose(mt);
    if (ft >= 0) H5Tclose(ft);
    if (sp >= 0) H5Sclose(sp);
    H5Dclose(d);
    return st;
}

void isw_reclib_names_free(char **names, size_t n)
{
    if (!names) return;
    for (size_t i = 0; i < n; i++)
        isw_free(names[i]);
    isw_free(names);
}

static int attr_read_num(hid_t loc, const char *name, hid_t mtype, void *v)
{
    if (H5Aexists(loc, name) <= 0) return -1;
    hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
    if (a < 0) return -1;
    hid_t sp = H5Aget_space(a);
    int rc = sp >= 0 && H5Sget_simple_extent_npoints(sp) == 1 && H5Aread(a, mtype, v) >= 0 ? 0 : -1;
    if (sp >= 0) H5Sclose(sp);
    H5Aclose(a);
    return rc;
}

static isw_status read_record(hid_t f, const char *path, const char *name, isw_record **out,
                              isw_err *err)
{
    *out = NULL;
    if (!name_ok(name))
        return isw_err_set(err, ISW_ERR_PARSE, "%s: bad record name '%s'", path, name);
    if (H5Lexists(f, "records", H5P_DEFAULT) <= 0)
        return isw_err_set(err, ISW_ERR_PARSE, "%s: library has no /records group", path);
    hid_t grp = H5Gopen2(f, "records", H5P_DEFAULT);
    if (grp < 0) return isw_err_set(err, ISW_ERR_IO, "%s: cannot open /records", path);
    isw_status st = ISW_OK;
    hid_t g = -1, d = -1, sp = -1;
    isw_record *rec = NULL;
    if (H5Lexists(grp, name, H5P_DEFAULT) <= 0) {
        st = isw_err_set(err, ISW_ERR_PARSE, "%s: no record '%s'", path, name);
        goto done;
    }
    g = H5Gopen2(grp, name, H5P_DEFAULT);
    double dt = 0.0;
    long long npts = 0;
    if (g < 0 || attr_read_num(g, "dt_s", H5T_NATIVE_DOUBLE, &dt) ||
        attr_read_num(g, "npts", H5T_NATIVE_LLONG, &npts)) {
        st = isw_err_set(err, ISW_ERR_PARSE, "%s: record '%s' lacks dt_s or npts", path, name);
        goto done;
    }
    if (!(dt > 0) || !isfinite(dt) || npts < 1 || (unsigned long long)npts > ISW_RECORD_MAX_NPTS) {
        st = isw_err_set(err, ISW_ERR_PARSE, "%s: record '%s': dt_s %g or npts %lld out of range",
                         path, name, dt, npts);
        goto done;
    }
    d = H5Dopen2(g, "acc_g", H5P_DEFAULT);
    hsize_t dims[1] = {0};
    sp = d >= 0 ? H5Dget_space(d) : -1;
    if (sp < 0 || H5Sget_simple_extent_ndims(sp) != 1 ||
        H5Sget_simple_extent_dims(sp, dims, NULL) < 0 || dims[0] != (hsize_t)npts) {
        st = isw_err_set(err, ISW_ERR_PARSE,
                         "%s: record '%s': acc_g missing or not %lld samples (npts)", path, name,
                         npts);
        goto done;
    }
    size_t sl = strlen(path) + strlen(name) + 2;
    char *src = isw_alloc(sl);
    if (!src) {
        st = isw_err_set(err, ISW_ERR_NOMEM, "%s: out of memory", path);
        goto done;
    }
    snprintf(src, sl, "%s:%s", path, name);
    st = isw_record_create(name, src, dt, NULL, (size_t)npts, &rec, err);
    isw_free(src);
    if (st != ISW_OK) goto done;
    if (H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, rec->acc_g) < 0) {
        st = isw_err_set(err, ISW_ERR_IO, "%s: cannot read record '%s'", path, name);
        goto done;
    }
    for (size_t i = 0; i < rec->npts; i++)
        if (!isfinite(rec->acc_g[i])) {
            st = isw_err_set(err, ISW_ERR_PARSE, "%s: record '%s': sample %zu is not finite", path,
                             name, i);
            goto done;
        }
    *out = rec;
    rec = NULL;
done:
    isw_record_free(rec);
    if (sp >= 0) H5Sclose(sp);
    if (d >= 0) H5Dclose(d);
    if (g >= 0) H5Gclose(g);
    H5Gclose(grp);
    return st;
}

isw_status isw_reclib_names(const char *path, char ***names, size_t *n, isw_err *err)
{
    hid_t f;
    *names = NULL;
    *n = 0;
    isw_status st = open_lib(path, &f, err);
    if (st != ISW_OK) return st;
    st = read_names(f, path, names, n, err);
    H5Fclose(f);
    return st;
}

void isw_records_free(isw_record **recs, size_t n)
{
    if (!recs) return;
    for (size_t i = 0; i < n; i++)
        isw_record_free(recs[i]);
    isw_free(recs);
}

isw_status isw_reclib_read_all(const char *path, isw_record ***out, size_t *n, isw_err *err)
{
    *out = NULL;
    *n = 0;
    hid_t f;
    isw_status st = open_lib(path, &f, err);
    if (st != ISW_OK) return st;
    char **names = NULL;
    size_t cnt = 0;
    isw_record **recs = NULL;
    st = read_names(f, path, &names, &cnt, err);
    if (st == ISW_OK) {
        recs = isw_calloc(cnt ? cnt : 1, sizeof *recs);
        if (!recs) st = isw_err_set(err, ISW_ERR_NOMEM, "%s: out of memory", path);
    }
    for (size_t i = 0; st == ISW_OK && i < cnt; i++)
        st = read_record(f, path, names[i], &recs[i], err);
    if (st == ISW_OK) {
        *out = recs;
        *n = cnt;
        recs = NULL;
    }
    isw_records_free(recs, cnt);
    isw_reclib_names_free(names, cnt);
    H5Fclose(f);
    return st;
}

isw_status isw_reclib_read_one(const char *path, const char *name, isw_record **out, isw_err *err)
{
    *out = NULL;
    hid_t f;
    isw_status st = open_lib(path, &f, err);
    if (st != ISW_OK) return st;
    st = read_record(f, path, name, out, err);
    H5Fclose(f);
    return st;
}

isw_status isw_reclib_attr_read(const char *path, const char *name, isw_reclib_attr_kind *kind_out,
                                char **s_out, double *d_out, long long *i_out, isw_err *err)
{
    if (s_out) *s_out = NULL;
    hid_t f;
    isw_status st = open_lib(path, &f, err);
    if (st != ISW_OK) return st;
    hid_t a = -1, t = -1, mt = -1;
    if (H5Aexists(f, name) <= 0 || (a = H5Aopen(f, name, H5P_DEFAULT)) < 0) {
        st = isw_err_set(err, ISW_ERR_PARSE, "%s: no root attribute '%s'", path, name);
        goto done;
    }
    t = H5Aget_type(a);
    H5T_class_t cls = t >= 0 ? H5Tget_class(t) : H5T_NO_CLASS;
    if (cls == H5T_STRING && !H5Tis_variable_str(t)) {
        size_t w = H5Tget_size(t);
        char *s = isw_alloc(w + 1);
        mt = str_type(w);
        if (!s || mt < 0) {
            isw_free(s);
            st = isw_err_set(err, ISW_ERR_NOMEM, "%s: out of memory", path);
            goto done;
        }
        if (H5Aread(a, mt, s) < 0) {
            isw_free(s);
            st = isw_err_set(err, ISW_ERR_IO, "%s: cannot read attribute '%s'", path, name);
            goto done;
        }
        s[w] = '\0';
        if (kind_out) *kind_out = ISW_RECLIB_ATTR_STRING;
        if (s_out)
            *s_out = s;
        else
            isw_free(s);
    } else if (cls == H5T_INTEGER || cls == H5T_FLOAT) {
        double d = 0;
        long long i = 0;
        if (H5Aread(a, H5T_NATIVE_DOUBLE, &d) < 0 ||
            (cls == H5T_INTEGER && H5Aread(a, H5T_NATIVE_LLONG, &i) < 0)) {
            st = isw_err_set(err, ISW_ERR_IO, "%s: cannot read attribute '%s'", path, name);
            goto done;
        }
        if (cls == H5T_FLOAT) i = d == floor(d) && fabs(d) < 9e18 ? (long long)d : 0;
        if (kind_out) *kind_out = cls == H5T_INTEGER ? ISW_RECLIB_ATTR_INT : ISW_RECLIB_ATTR_DOUBLE;
        if (d_out) *d_out = d;
        if (i_out) *i_out = i;
    } else
        st = isw_err_set(err, ISW_ERR_PARSE, "%s: attribute '%s' is not a string or a number", path,
                         name);
done:
    if (mt >= 0) H5Tclose(mt);
    if (t >= 0) H5Tclose(t);
    if (a >= 0) H5Aclose(a);
    H5Fclose(f);
    return st;
}

/* ---- the general loader: the resolver's (recsrc.c), with text options only ------------------ */

isw_status isw_records_load(const char *spec, const isw_record_opts *o, isw_record ***out,
                            size_t *n, isw_err *err)
{
    isw_recsrc_opts ro = isw_recsrc_opts_default();
    if (o) ro.rec = *o;
    return isw_recsrc_load(spec, &ro, out, n, err);
}

isw_status isw_record_open(const char *spec, const isw_record_opts *o, isw_record **out,
                           isw_err *err)
{
    isw_recsrc_opts ro = isw_recsrc_opts_default();
    if (o) ro.rec = *o;
    return isw_recsrc_open(spec, &ro, out, err);
}
