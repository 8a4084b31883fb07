/* cube.c - the fragility cube in HDF5 (layout in cube.h and the README): written to PATH.tmp,
 * fsync'd and linked into place, so PATH is never a torn file; read back for `show`. HDF5's
 * own error printing is switched off here: failures come back as isw_status with the path. */
#include "isosweep/cube.h"
#include "isosweep/lock.h"

#include <errno.h>
#include <fcntl.h>
#include <hdf5.h>
#include <hdf5_hl.h>
#include <libgen.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <xxhash.h>

#include "isosweep/journal.h" /* isw_debug_point */

#include "isosweep_version.h"

/* The label axes, from schema.h's lists. */
static const char *const measure_names[ISW_NMEASURES] = {
#define ISW_X_(id, key, name, ...) name,
    ISW_MEASURE_LIST(ISW_X_)
#undef ISW_X_
};

/* ---- small HDF5 helpers: each returns 0 or -1 ---- */

static hid_t vlen_str(void)
{
    hid_t t = H5Tcopy(H5T_C_S1);
    H5Tset_size(t, H5T_VARIABLE);
    H5Tset_cset(t, H5T_CSET_UTF8);
    return t;
}

static int attr_str(hid_t obj, const char *name, const char *val)
{
    hid_t t = vlen_str(), sp = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(obj, name, t, sp, H5P_DEFAULT, H5P_DEFAULT);
    const char *v = val ? val : "";
    int rc = a < 0 || H5Awrite(a, t, &v) < 0 ? -1 : 0;
    if (a >= 0) H5Aclose(a);
    H5Sclose(sp);
    H5Tclose(t);
    return rc;
}

static int attr_num(hid_t obj, const char *name, hid_t type, const void *val)
{
    hid_t sp = H5Screate(H5S_SCALAR);
    hid_t a = H5Acreate2(obj, name, type, sp, H5P_DEFAULT, H5P_DEFAULT);
    int rc = a < 0 || H5Awrite(a, type, val) < 0 ? -1 : 0;
    if (a >= 0) H5Aclose(a);
    H5Sclose(sp);
    return rc;
}

static int attr_long(hid_t obj, const char *name, long v)
{
    int64_t x = v;
    return attr_num(obj, name, H5T_NATIVE_INT64, &x);
}

static int attr_double(hid_t obj, const char *name, double v)
{
    return attr_num(obj, name, H5T_NATIVE_DOUBLE, &v);
}

/* A dataset of rank n, chunked and compressed (shuffle + deflate) when big enough to pay. */
static hid_t make_ds(hid_t loc, const char *name, hid_t ftype, int rank, const hsize_t *dims,
                     const hsize_t *chunk, unsigned level)
{
    hid_t sp = H5Screate_simple(rank, dims, NULL);
    hid_t pl = H5Pcreate(H5P_DATASET_CREATE);
    if (chunk) {
        H5Pset_chunk(pl, rank, chunk);
        H5Pset_shuffle(pl);
        H5Pset_deflate(pl, level);
    }
    hid_t d = H5Dcreate2(loc, name, ftype, sp, H5P_DEFAULT, pl, H5P_DEFAULT);
    H5Pclose(pl);
    H5Sclose(sp);
    return d;
}

static int write_ds(hid_t loc, const char *name, hid_t ftype, hid_t mtype, int rank,
                    const hsize_t *dims, const hsize_t *chunk, const void *data, const char *units,
                    const char *desc, hid_t *keep)
{
    /* Counts are mostly runs of equal integers (deflate 4 shrinks them ~10x); float64 peaks
     * shrink only ~13 %, so they get the cheapest level. */
    hid_t d = make_ds(loc, name, ftype, rank, dims, chunk, ftype == H5T_IEEE_F64LE ? 1 : 4);
    if (d < 0) return -1;
    int rc = H5Dwrite(d, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0 ? -1 : 0;
    if (rc == 0 && units) rc = attr_str(d, "units", units);
    if (rc == 0 && desc) rc = attr_str(d, "long_name", desc);
    if (keep && rc == 0)
        *keep = d;
    else
        H5Dclose(d);
    return rc;
}

static int write_strings(hid_t loc, const char *name, size_t n, const char *const *s,
                         const char *desc, hid_t *keep)
{
    const char **v = isw_calloc(n, sizeof *v);
    if (!v) return -1;
    for (size_t i = 0; i < n; i++)
        v[i] = s && s[i] ? s[i] : "";
    hid_t t = vlen_str();
    hsize_t dim = n;
    int rc = write_ds(loc, name, t, t, 1, &dim, NULL, v, NULL, desc, keep);
    H5Tclose(t);
    isw_free(v);
    return rc;
}

static int write_scalar_text(hid_t loc, const char *name, const char *text)
{
    hid_t t = vlen_str(), sp = H5Screate(H5S_SCALAR);
    hid_t d = H5Dcreate2(loc, name, t, sp, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    const char *v = text ? text : "";
    int rc = d < 0 || H5Dwrite(d, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, &v) < 0 ? -1 : 0;
    if (d >= 0) H5Dclose(d);
    H5Sclose(sp);
    H5Tclose(t);
    return rc;
}

static int label(hid_t d, const char *const *labels, int rank, const hid_t *scales)
{
    for (int i = 0; i < rank; i++) {
        if (H5DSset_label(d, (unsigned)i, labels[i]) < 0) return -1;
        if (scales && scales[i] >= 0 && H5DSattach_scale(d, scales[i], (unsigned)i) < 0) return -1;
    }
    return 0;
}

static hsize_t chunk_rows(size_t bytes_per_row, size_t rows)
{
    size_t target = (size_t)512 << 10; /* ~512 KiB chunks: big enough to compress well */
    size_t n = bytes_per_row ? target / bytes_per_row : rows;
    if (n < 1) n = 1;
    return n < rows ? n : rows;
}

isw_status isw_cube_check_output(const char *path, int force, isw_err *err)
{
    struct stat sb;
    if (!force && stat(path, &sb) == 0)
        return isw_err_set(err, ISW_ERR_EXISTS, "%s exists (use --force to overwrite it)", path);
    char dir[4096];
    snprintf(dir, sizeof dir, "%s", path);
    const char *d = dirname(dir);
    if (access(d, W_OK) != 0)
        return isw_err_set(err, ISW_ERR_IO, "%s: cannot write into %s: %s", path, d,
                           strerror(errno));
    return ISW_OK;
}

static int fsync_path(const char *path, int dir)
{
    int fd = open(path, dir ? O_RDONLY | O_DIRECTORY : O_RDONLY);
    if (fd < 0) return -1;
    int rc = fsync(fd);
    close(fd);
    return rc;
}

static int write_file(hid_t f, const isw_sweep *sw, const isw_tally *t, const isw_cube_meta *m)
{
    const isw_sweep_def *d = &sw->def;
    size_t nc = d->ncases, nr = d->nrecords, nl = d->nlevels;
    int rc = 0;
    hid_t s_level = -1, s_meas = -1, s_ds = -1, s_rec = -1;
    hid_t gc = -1, gr = -1, grun = -1;
    double *buf = isw_alloc((nc > nr ? nc : nr) * sizeof *buf);
    uint64_t *ubuf = isw_alloc(nr * sizeof *ubuf);
    if (!buf || !ubuf) {
        rc = -1;
        goto out;
    }

    /* Labels first: they become the dimension scales of everything else. */
    hsize_t dl = nl;
    rc |= write_ds(f, "levels", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 1, &dl, NULL, d->levels_g, "g",
                   "intensity level: target PGA", &s_level);
    rc |= write_strings(f, "measure", ISW_NMEASURES, measure_names,
                        "response measure: peak |a_s|, peak |x|, residual x", &s_meas);
    const char *ds_names[ISW_NDS];
    for (int k = 0; k < ISW_NDS; k++)
        ds_names[k] = isw_ds_name(k);
    rc |= write_strings(f, "damage_state", ISW_NDS, ds_names, "damage state", &s_ds);
    if (rc) goto out;
    rc |= H5DSset_scale(s_level, "level") < 0 || H5DSset_scale(s_meas, "measure") < 0 ||
          H5DSset_scale(s_ds, "damage_state") < 0;

    /* /cases: one 1-D dataset per parameter. */
    gc = H5Gcreate2(f, "cases", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (gc < 0) {
        rc = -1;
        goto out;
    }
    hsize_t dc = nc;
    for (int p = 0; p < ISW_NISO_PARAMS && !rc; p++) {
        for (size_t c = 0; c < nc; c++)
            buf[c] = isw_iso_param_get(&d->cases[c], p);
        hid_t ds = -1;
        rc |= write_ds(gc, isw_iso_param_key(p), H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 1, &dc, NULL,
                       buf, isw_iso_param_unit(p), isw_iso_param_desc(p), &ds);
        if (!rc) rc |= H5DSset_label(ds, 0, "case") < 0;
        if (ds >= 0) H5Dclose(ds);
    }
    if (rc) goto out;
    {
        int8_t *law = isw_alloc(nc);
        if (!law) {
            rc = -1;
            goto out;
        }
        for (size_t c = 0; c < nc; c++)
            law[c] = (int8_t)d->cases[c].law;
        hid_t ds = -1;
        rc |= write_ds(gc, "law", H5T_STD_I8LE, H5T_NATIVE_INT8, 1, &dc, NULL, law, "1",
                       "friction law: 0 constant increment (eq. 6), 1 variable (eqs. 8-9)", &ds);
        isw_free(law);
        if (!rc) rc |= H5DSset_label(ds, 0, "case") < 0;
        if (ds >= 0) H5Dclose(ds);
        rc |= write_strings(gc, "grid", nc, m->case_grid, "job grid the case comes from", NULL);
        rc |= attr_double(gc, "g_mps2", d->g_mps2);
    }
    if (rc) goto out;

    /* /records */
    gr = H5Gcreate2(f, "records", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (gr < 0) {
        rc = -1;
        goto out;
    }
    hsize_t dr = nr;
    rc |= write_strings(gr, "name", nr, m->record_name, "record name", &s_rec);
    rc |= write_strings(gr, "source", nr, m->record_source,
                        "where the record came from: a path, LIB.h5:NAME, or "
                        "synth:model=M,seed=S,count=N[,...]:I",
                        NULL);
    if (m->records_generator) rc |= attr_str(gr, "generator", m->records_generator);
    if (rc) goto out;
    rc |= H5DSset_scale(s_rec, "record") < 0;
    for (size_t r = 0; r < nr; r++)
        buf[r] = d->record_scale ? d->record_scale[r] : 1.0;
    rc |= write_ds(gr, "scale", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 1, &dr, NULL, buf, "1",
                   "factor at PGA 1 g: level p multiplies the record (in g) by scale * p", NULL);
    for (size_t r = 0; r < nr; r++)
        buf[r] = d->dt_s ? d->dt_s[r] : 0.0;
    rc |= write_ds(gr, "dt", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 1, &dr, NULL, buf, "s",
                   "sample step", NULL);
    for (size_t r = 0; r < nr; r++)
        ubuf[r] = d->npts ? d->npts[r] : 0;
    rc |= write_ds(gr, "npts", H5T_STD_U64LE, H5T_NATIVE_UINT64, 1, &dr, NULL, ubuf, "1",
                   "number of samples", NULL);
    for (size_t r = 0; r < nr; r++)
        ubuf[r] = d->acc_g ? XXH3_64bits(d->acc_g[r], d->npts[r] * sizeof(double)) : 0;
    rc |= write_ds(gr, "hash", H5T_STD_U64LE, H5T_NATIVE_UINT64, 1, &dr, NULL, ubuf, NULL,
                   "XXH3-64 of the samples in g as float64 (little-endian)", NULL);
    if (m->spectrum_peak) /* how the records' spectra behind /records/scale took their peak */
        rc |= attr_str(gr, "spectrum_peak", m->spectrum_peak);
    if (rc) goto out;

    /* /damage_states [measure][DS] */
    {
        hsize_t dd[2] = {ISW_NMEASURES, ISW_NDS};
        hid_t ds = -1;
        rc |= write_ds(f, "damage_states", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 2, dd, NULL,
                       &d->ds[0][0], "m/s^2, m, m",
                       "damage-state thresholds: exceeded when strictly greater (residual: |x|)",
                       &ds);
        static const char *const lab[2] = {"measure", "damage_state"};
        hid_t sc[2] = {s_meas, s_ds};
        if (!rc) rc |= label(ds, lab, 2, sc);
        if (ds >= 0) H5Dclose(ds);
    }
    /* /counts, /failed, /unsettled */
    {
        hsize_t dims[4] = {nc, nl, ISW_NMEASURES, ISW_NDS};
        hsize_t ch[4] = {chunk_rows(nl * ISW_NMEASURES * ISW_NDS * 4, nc), nl, ISW_NMEASURES,
                         ISW_NDS};
        hid_t ds = -1;
        rc |= write_ds(f, "counts", H5T_STD_U32LE, H5T_NATIVE_UINT32, 4, dims, ch, t->counts,
                       "records",
                       "records whose response exceeds the damage state (strictly greater; "
                       "residual |x|); failed analyses exceed nothing",
                       &ds);
        static const char *const lab[4] = {"case", "level", "measure", "damage_state"};
        hid_t sc[4] = {-1, s_level, s_meas, s_ds};
        if (!rc) rc |= label(ds, lab, 4, sc) | attr_long(ds, "nrecords", (long)nr);
        if (ds >= 0) H5Dclose(ds);
        hsize_t ch2[2] = {chunk_rows(nl * 4, nc), nl};
        static const char *const lab2[2] = {"case", "level"};
        hid_t sc2[2] = {-1, s_level};
        const uint32_t *arr[2] = {t->failed, t->unsettled};
        static const char *const nm[2] = {"failed", "unsettled"};
        static const char *const desc[2] = {
            "analyses outside the model (uplift N <= 0, or non-finite): not counted",
            "analyses still moving at the end of the tail (residual extrapolated)"};
        for (int k = 0; k < 2 && !rc; k++) {
            ds = -1;
            rc |= write_ds(f, nm[k], H5T_STD_U32LE, H5T_NATIVE_UINT32, 2, dims, ch2, arr[k],
                           "records", desc[k], &ds);
            if (!rc) rc |= label(ds, lab2, 2, sc2);
            if (ds >= 0) H5Dclose(ds);
        }
    }
    if (rc) goto out;
    /* /peaks [case][record][level][measure] */
    if (t->peaks) {
        hsize_t dims[4] = {nc, nr, nl, ISW_NMEASURES};
        hsize_t ch[4] = {chunk_rows(nr * nl * ISW_NMEASURES * 8, nc), nr, nl, ISW_NMEASURES};
        hid_t ds = -1;
        rc |= write_ds(f, "peaks", H5T_IEEE_F64LE, H5T_NATIVE_DOUBLE, 4, dims, ch, t->peaks,
                       "m/s^2, m, m",
                       "per analysis: peak |a_s|, peak |x|, signed residual x (NaN: not run)", &ds);
        static const char *const lab[4] = {"case", "record", "level", "measure"};
        hid_t sc[4] = {-1, s_rec, s_level, s_meas};
        if (!rc) rc |= label(ds, lab, 4, sc);
        if (ds >= 0) H5Dclose(ds);
    }
    if (rc) goto out;

    /* /run: metadata */
    grun = H5Gcreate2(f, "run", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (grun < 0) {
        rc = -1;
        goto out;
    }
    rc |= write_scalar_text(grun, "job_text", m->job_text);
    rc |= write_scalar_text(grun, "binding", m->binding);
    rc |= attr_str(grun, "job_path", m->job_path);
    rc |= attr_str(grun, "job_hash", m->job_hash);
    char hex[32];
    snprintf(hex, sizeof hex, "%016llx", (unsigned long long)isw_sweep_hash(sw));
    rc |= attr_str(grun, "input_hash", hex);
    rc |= attr_str(grun, "isosweep_version", ISW_VERSION);
    rc |= attr_str(grun, "git_revision", ISW_GIT_REV);
    rc |= attr_str(grun, "start_time", m->start_time);
    rc |= attr_str(grun, "end_time", m->end_time);
    rc |= attr_long(grun, "ranks", m->ranks);
    rc |= attr_long(grun, "threads", m->threads);
    rc |= attr_str(grun, "topology", m->topology);
    rc |= attr_double(grun, "wall_s", m->wall_s);
    rc |= attr_str(grun, "method", isw_method_name(d->kopts.method));
    rc |= attr_long(grun, "substeps", d->kopts.substeps);
    rc |= attr_double(grun, "tail_s", d->kopts.tail_s);
    rc |= attr_long(grun, "cases_per_item", (long)d->cases_per_item);
    rc |= attr_long(grun, "analyses", (long)sw->nanalyses);
    rc |= attr_long(grun, "analyses_done", (long)t->analyses_done);
    rc |= attr_long(f, "complete", m->complete ? 1 : 0);
    rc |= attr_str(f, "isosweep_version", ISW_VERSION);
    rc |= attr_str(f, "job_hash", m->job_hash);
out:
    if (s_level >= 0) H5Dclose(s_level);
    if (s_meas >= 0) H5Dclose(s_meas);
    if (s_ds >= 0) H5Dclose(s_ds);
    if (s_rec >= 0) H5Dclose(s_rec);
    if (gc >= 0) H5Gclose(gc);
    if (gr >= 0) H5Gclose(gr);
    if (grun >= 0) H5Gclose(grun);
    isw_free(buf);
    isw_free(ubuf);
    return rc ? -1 : 0;
}

isw_status isw_cube_write(const char *path, const isw_sweep *sw, const isw_tally *t,
                          const isw_cube_meta *meta, int force, isw_err *err)
{
    ISW_ASSERT(t->ncases == sw->def.ncases && t->nlevels == sw->def.nlevels);
    char tmp[4096];
    if ((size_t)snprintf(tmp, sizeof tmp, "%s.tmp", path) >= sizeof tmp)
        return isw_err_set(err, ISW_ERR_RANGE, "%s: path too long", path);
    H5E_auto2_t ofn;
    void *odata;
    H5Eget_auto2(H5E_DEFAULT, &ofn, &odata);
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    isw_status st = ISW_OK;
    /* Latest format: compact attribute storage without the 64 KiB object header limit. */
    hid_t fapl = H5Pcreate(H5P_FILE_ACCESS);
    H5Pset_libver_bounds(fapl, H5F_LIBVER_V18, H5F_LIBVER_LATEST);
    hid_t f = H5Fcreate(tmp, H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
    H5Pclose(fapl);
    if (f < 0) {
        st = isw_err_set(err, ISW_ERR_IO, "%s: cannot create the HDF5 file", tmp);
        goto out;
    }
    isw_debug_point("cube-create"); /* crash tests: journal.h */
    int rc = write_file(f, sw, t, meta);
    if (H5Fclose(f) < 0) rc = -1;
    isw_debug_point("cube-tmp"); /* crash tests: journal.h */
    if (rc) {
        unlink(tmp);
        st = isw_err_set(err, ISW_ERR_IO, "%s: writing the cube failed (disk full?)", tmp);
        goto out;
    }
    if (fsync_path(tmp, 0) != 0) {
        st = isw_err_set(err, ISW_ERR_IO, "%s: fsync: %s", tmp, strerror(errno));
        unlink(tmp);
        goto out;
    }
    st = isw_lock_check(meta->lock, err); /* a run that lost the output links nothing */
    if (st != ISW_OK) goto out;           /* PATH.tmp may be the new owner's now: left alone */
    if (force) {
        if (rename(tmp, path) != 0) {
            st = isw_err_set(err, ISW_ERR_IO, "%s: rename: %s", path, strerror(errno));
            unlink(tmp);
            goto out;
        }
    } else {
        /* link() refuses an existing name atomically: never clobber without --force. */
        if (link(tmp, path) != 0) {
            int e = errno;
            unlink(tmp);
            st = e == EEXIST ? isw_err_set(err, ISW_ERR_EXISTS,
                                           "%s exists (use --force to overwrite it)", path)
                             : isw_err_set(err, ISW_ERR_IO, "%s: %s", path, strerror(e));
            goto out;
        }
        unlink(tmp);
    }
    char dir[4096];
    snprintf(dir, sizeof dir, "%s", path);
    fsync_path(dirname(dir), 1); /* best effort: some file systems refuse fsync on a dir */
out:
    H5Eset_auto2(H5E_DEFAULT, ofn, odata);
    return st;
}

/* ---- reading ---- */

typedef struct reader {
    hid_t f;
    const char *path;
    isw_err *err;
    isw_status st;
} reader;

static int rfail(reader *r, isw_status s, const char *what)
{
    if (r->st == ISW_OK) r->st = isw_err_set(r->err, s, "%s: %s", r->path, what);
    return -1;
}

/* Read a dataset of n elements in the memory type; checks the element count. */
static int read_ds(reader *r, const char *name, hid_t mtype, size_t n, void *out)
{
    if (r->st != ISW_OK) return -1;
    if (H5Lexists(r->f, name, H5P_DEFAULT) <= 0) {
        char m[160];
        snprintf(m, sizeof m, "not an isosweep cube: /%s is missing", name);
        return rfail(r, ISW_ERR_PARSE, m);
    }
    hid_t d = H5Dopen2(r->f, name, H5P_DEFAULT);
    hid_t sp = d >= 0 ? H5Dget_space(d) : -1;
    hssize_t np = sp >= 0 ? H5Sget_simple_extent_npoints(sp) : -1;
    int rc = 0;
    if (np < 0 || (size_t)np != n) {
        char m[160];
        snprintf(m, sizeof m, "/%s has %lld elements, expected %zu", name, (long long)np, n);
        rc = rfail(r, ISW_ERR_PARSE, m);
    } else if (H5Dread(d, mtype, H5S_ALL, H5S_ALL, H5P_DEFAULT, out) < 0) {
        char m[160];
        snprintf(m, sizeof m, "cannot read /%s", name);
        rc = rfail(r, ISW_ERR_IO, m);
    }
    if (sp >= 0) H5Sclose(sp);
    if (d >= 0) H5Dclose(d);
    return rc;
}

static size_t ds_len(reader *r, const char *name)
{
    if (H5Lexists(r->f, name, H5P_DEFAULT) <= 0) {
        char m[160];
        snprintf(m, sizeof m, "not an isosweep cube: /%s is missing", name);
        rfail(r, ISW_ERR_PARSE, m);
        return 0;
    }
    hid_t d = H5Dopen2(r->f, name, H5P_DEFAULT);
    hid_t sp = H5Dget_space(d);
    hssize_t n = H5Sget_simple_extent_npoints(sp);
    H5Sclose(sp);
    H5Dclose(d);
    return n > 0 ? (size_t)n : 0;
}

static char **read_strings(reader *r, const char *name, size_t n)
{
    char **out = isw_calloc(n, sizeof *out);
    char **raw = isw_calloc(n, sizeof *raw);
    hid_t t = vlen_str();
    if (!out || !raw) {
        rfail(r, ISW_ERR_NOMEM, "out of memory");
    } else if (read_ds(r, name, t, n, raw) == 0) {
        for (size_t i = 0; i < n; i++) {
            out[i] = isw_strdup(raw[i] ? raw[i] : "");
            if (!out[i]) rfail(r, ISW_ERR_NOMEM, "out of memory");
        }
        hid_t sp = H5Screate_simple(1, (hsize_t[]){n}, NULL);
        H5Dvlen_reclaim(t, sp, H5P_DEFAULT, raw);
        H5Sclose(sp);
    }
    H5Tclose(t);
    isw_free(raw);
    return out;
}

static char *read_text(reader *r, hid_t loc, const char *name, int attr)
{
    hid_t t = vlen_str();
    char *raw = NULL, *out = NULL;
    hid_t o = attr ? H5Aopen(loc, name, H5P_DEFAULT) : H5Dopen2(loc, name, H5P_DEFAULT);
    if (o >= 0) {
        herr_t e = attr ? H5Aread(o, t, &raw) : H5Dread(o, t, H5S_ALL, H5S_ALL, H5P_DEFAULT, &raw);
        if (e >= 0 && raw) {
            out = isw_strdup(raw);
            H5free_memory(raw);
        }
        if (attr)
            H5Aclose(o);
        else
            H5Dclose(o);
    }
    H5Tclose(t);
    if (!out) out = isw_strdup("");
    if (!out) rfail(r, ISW_ERR_NOMEM, "out of memory");
    return out;
}

static double read_attr_num(hid_t loc, const char *name, double dflt)
{
    double v = dflt;
    if (H5Aexists(loc, name) > 0) {
        hid_t a = H5Aopen(loc, name, H5P_DEFAULT);
        if (H5Aread(a, H5T_NATIVE_DOUBLE, &v) < 0) v = dflt;
        H5Aclose(a);
    }
    return v;
}

isw_status isw_cube_open(const char *path, isw_cube **out, isw_err *err)
{
    *out = NULL;
    H5E_auto2_t ofn;
    void *odata;
    H5Eget_auto2(H5E_DEFAULT, &ofn, &odata);
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    reader r = {-1, path, err, ISW_OK};
    isw_cube *c = NULL;
    if (access(path, R_OK) != 0) {
        r.st = isw_err_set(err, ISW_ERR_IO, "%s: %s", path, strerror(errno));
        goto out;
    }
    if (H5Fis_hdf5(path) <= 0) {
        r.st = isw_err_set(err, ISW_ERR_IO, "%s: not an HDF5 file", path);
        goto out;
    }
    r.f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    if (r.f < 0) {
        r.st = isw_err_set(err, ISW_ERR_IO, "%s: cannot open", path);
        goto out;
    }
    c = isw_calloc(1, sizeof *c);
    if (!c) {
        rfail(&r, ISW_ERR_NOMEM, "out of memory");
        goto out;
    }
    size_t nl = ds_len(&r, "levels"), nc = ds_len(&r, "cases/K"), nr = ds_len(&r, "records/name");
    if (r.st != ISW_OK) goto out;
    c->nlevels = nl;
    c->ncases = nc;
    c->nrecords = nr;
    c->levels_g = isw_alloc(nl * sizeof *c->levels_g);
    c->cases = isw_calloc(nc, sizeof *c->cases);
    c->record_scale = isw_alloc(nr * sizeof(double));
    c->record_dt_s = isw_alloc(nr * sizeof(double));
    c->record_npts = isw_alloc(nr * sizeof(uint64_t));
    c->record_hash = isw_alloc(nr * sizeof(uint64_t));
    c->counts = isw_alloc(nc * nl * ISW_NMEASURES * ISW_NDS * sizeof(uint32_t));
    c->failed = isw_alloc(nc * nl * sizeof(uint32_t));
    c->unsettled = isw_alloc(nc * nl * sizeof(uint32_t));
    double *buf = isw_alloc(nc * sizeof *buf);
    int8_t *law = isw_alloc(nc);
    if (!c->levels_g || !c->cases || !c->record_scale || !c->record_dt_s || !c->record_npts ||
        !c->record_hash || !c->counts || !c->failed || !c->unsettled || !buf || !law) {
        isw_free(buf);
        isw_free(law);
        rfail(&r, ISW_ERR_NOMEM, "out of memory");
        goto out;
    }
    read_ds(&r, "levels", H5T_NATIVE_DOUBLE, nl, c->levels_g);
    for (int p = 0; p < ISW_NISO_PARAMS; p++) {
        char name[64];
        snprintf(name, sizeof name, "cases/%s", isw_iso_param_key(p));
        if (read_ds(&r, name, H5T_NATIVE_DOUBLE, nc, buf) == 0)
            for (size_t i = 0; i < nc; i++)
                *isw_iso_param_ptr(&c->cases[i], p) = buf[i];
    }
    if (read_ds(&r, "cases/law", H5T_NATIVE_INT8, nc, law) == 0)
        for (size_t i = 0; i < nc && r.st == ISW_OK; i++) {
            if (law[i] >= 0 && law[i] < ISW_NLAWS)
                c->cases[i].law = (isw_law)law[i];
            else
                rfail(&r, ISW_ERR_PARSE, "/cases/law: a value outside the known friction laws");
        }
    isw_free(buf);
    isw_free(law);
    hid_t gc = H5Gopen2(r.f, "cases", H5P_DEFAULT);
    c->g_mps2 = gc >= 0 ? read_attr_num(gc, "g_mps2", 9.81) : 9.81;
    if (gc >= 0) H5Gclose(gc);
    for (size_t i = 0; i < nc; i++)
        c->cases[i].g_mps2 = c->g_mps2;
    c->case_grid =
        H5Lexists(r.f, "cases/grid", H5P_DEFAULT) > 0 ? read_strings(&r, "cases/grid", nc) : NULL;
    c->record_name = read_strings(&r, "records/name", nr);
    c->record_source = read_strings(&r, "records/source", nr);
    read_ds(&r, "records/scale", H5T_NATIVE_DOUBLE, nr, c->record_scale);
    read_ds(&r, "records/dt", H5T_NATIVE_DOUBLE, nr, c->record_dt_s);
    read_ds(&r, "records/npts", H5T_NATIVE_UINT64, nr, c->record_npts);
    read_ds(&r, "records/hash", H5T_NATIVE_UINT64, nr, c->record_hash);
    hid_t grec = H5Gopen2(r.f, "records", H5P_DEFAULT);
    if (grec >= 0) {
        if (H5Aexists(grec, "spectrum_peak") > 0)
            c->spectrum_peak = read_text(&r, grec, "spectrum_peak", 1);
        H5Gclose(grec);
    }
    read_ds(&r, "damage_states", H5T_NATIVE_DOUBLE, ISW_NMEASURES * ISW_NDS, &c->ds[0][0]);
    read_ds(&r, "counts", H5T_NATIVE_UINT32, nc * nl * ISW_NMEASURES * ISW_NDS, c->counts);
    read_ds(&r, "failed", H5T_NATIVE_UINT32, nc * nl, c->failed);
    read_ds(&r, "unsettled", H5T_NATIVE_UINT32, nc * nl, c->unsettled);
    if (r.st != ISW_OK) goto out;
    c->has_peaks = H5Lexists(r.f, "peaks", H5P_DEFAULT) > 0;
    c->complete = read_attr_num(r.f, "complete", 0) == 1.0;
    hid_t g = H5Gopen2(r.f, "run", H5P_DEFAULT);
    if (g >= 0) {
        c->version = read_text(&r, g, "isosweep_version", 1);
        c->git_rev = read_text(&r, g, "git_revision", 1);
        c->job_hash = read_text(&r, g, "job_hash", 1);
        c->start_time = read_text(&r, g, "start_time", 1);
        c->end_time = read_text(&r, g, "end_time", 1);
        c->topology = read_text(&r, g, "topology", 1);
        c->method = read_text(&r, g, "method", 1);
        c->job_text = read_text(&r, g, "job_text", 0);
        c->binding = read_text(&r, g, "binding", 0);
        c->ranks = (long)read_attr_num(g, "ranks", 0);
        c->threads = (long)read_attr_num(g, "threads", 0);
        c->wall_s = read_attr_num(g, "wall_s", 0);
        H5Gclose(g);
    } else {
        rfail(&r, ISW_ERR_PARSE, "not an isosweep cube: /run is missing");
    }
out:
    if (r.f >= 0) H5Fclose(r.f);
    H5Eset_auto2(H5E_DEFAULT, ofn, odata);
    if (r.st == ISW_OK) {
        *out = c;
    } else {
        isw_cube_free(c);
    }
    return r.st;
}

static void free_strings(char **s, size_t n)
{
    if (!s) return;
    for (size_t i = 0; i < n; i++)
        isw_free(s[i]);
    isw_free(s);
}

void isw_cube_free(isw_cube *c)
{
    if (!c) return;
    isw_free(c->levels_g);
    isw_free(c->cases);
    free_strings(c->case_grid, c->ncases);
    free_strings(c->record_name, c->nrecords);
    free_strings(c->record_source, c->nrecords);
    isw_free(c->record_scale);
    isw_free(c->record_dt_s);
    isw_free(c->record_npts);
    isw_free(c->record_hash);
    isw_free(c->counts);
    isw_free(c->failed);
    isw_free(c->unsettled);
    isw_free(c->version);
    isw_free(c->git_rev);
    isw_free(c->job_hash);
    isw_free(c->start_time);
    isw_free(c->end_time);
    isw_free(c->topology);
    isw_free(c->method);
    isw_free(c->job_text);
    isw_free(c->binding);
    isw_free(c->spectrum_peak);
    isw_free(c);
}

isw_status isw_cube_read_peaks(const char *path, const isw_cube *cube, size_t c, double *out,
                               isw_err *err)
{
    if (!cube->has_peaks)
        return isw_err_set(err, ISW_ERR_RANGE, "%s keeps no per-analysis peaks", path);
    if (c >= cube->ncases)
        return isw_err_set(err, ISW_ERR_RANGE, "%s: case %zu out of range (%zu cases)", path, c,
                           cube->ncases);
    H5E_auto2_t ofn;
    void *odata;
    H5Eget_auto2(H5E_DEFAULT, &ofn, &odata);
    H5Eset_auto2(H5E_DEFAULT, NULL, NULL);
    isw_status st = ISW_OK;
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    hid_t d = f >= 0 ? H5Dopen2(f, "peaks", H5P_DEFAULT) : -1;
    hid_t fs = d >= 0 ? H5Dget_space(d) : -1;
    hsize_t start[4] = {c, 0, 0, 0}, cnt[4] = {1, cube->nrecords, cube->nlevels, ISW_NMEASURES};
    hid_t ms = H5Screate_simple(4, cnt, NULL);
    if (fs < 0 || H5Sselect_hyperslab(fs, H5S_SELECT_SET, start, NULL, cnt, NULL) < 0 ||
        H5Dread(d, H5T_NATIVE_DOUBLE, ms, fs, H5P_DEFAULT, out) < 0)
        st = isw_err_set(err, ISW_ERR_IO, "%s: cannot read /peaks of case %zu", path, c);
    H5Sclose(ms);
    if (fs >= 0) H5Sclose(fs);
    if (d >= 0) H5Dclose(d);
    if (f >= 0) H5Fclose(f);
    H5Eset_auto2(H5E_DEFAULT, ofn, odata);
    return st;
}
