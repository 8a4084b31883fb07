/* cube.c - the fragility cube in HDF5 (layout in cube.h and docs/cube-format.md): written to
 * PATH.tmp, fsync'd and linked into place, so PATH is never a torn file; read back for `show`.
 * One table of datasets (rows[] below) drives the writer, the reader and isw_cube_free. HDF5's
 * own error printing is switched off here: failures come back as isw_status with the path. */
#include "isosweep/cube.h"

#include <errno.h>
#include <fcntl.h>
#include <hdf5.h>
#include <hdf5_hl.h>
#include <libgen.h>
#include <stddef.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <xxhash.h>

#include "isosweep/afile.h"
#include "isosweep/faults.h"
#include "isosweep/lock.h"

#include "isosweep_version.h"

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

/* ---- the dataset table: one row per dataset, driving the writer, the reader and free ---- */

enum { AX_CASE, AX_RECORD, AX_LEVEL, AX_MEASURE, AX_DS, AX_N };
/* Axis labels (h5py's dims[i].label) and the NAME of each axis' dimension scale. */
static const char *const axis_name[AX_N] = {"case", "record", "level", "measure", "damage_state"};

enum { T_F64, T_U32, T_U64, T_I8, T_I64, T_STR };

#define R_SCALE 0x001u  /* the dimension scale of its one axis (a netCDF coordinate variable) */
#define R_INDEX 0x002u  /* holds the axis index 0..n-1: written, never read */
#define R_LABEL 0x004u  /* holds the axis' names from schema.h: written, never read */
#define R_CHUNK 0x008u  /* chunked by whole cases, shuffle + deflate */
#define R_OPT 0x010u    /* may be absent (reader: field stays NULL; writer: NULL data skips it) */
#define R_LAZY 0x020u   /* not read by isw_cube_open (isw_cube_read_peaks reads it) */
#define R_NREC 0x040u   /* carries the attribute nrecords (P(exceed) = counts / nrecords) */
#define R_INLINE 0x080u /* the isw_cube field is the array itself, not a pointer to it */
#define R_GUNIT 0x100u  /* units: the job's g as a UDUNITS string ("9.81 m/s^2") */
#define R_MUNIT 0x200u  /* one unit per measure: attribute measure_units instead of units */
#define R_LAWS 0x400u   /* the friction laws' values and keys as CF flag_values/flag_meanings */
#define R_MLIST 0x800u  /* long_name: + each measure's name and unit, from schema.h */

#define NOFF ((size_t)-1)
#define LAW_PARAM ISW_NISO_PARAMS /* row.param: the case's friction law (int8) */

typedef struct cube_row {
    const char *path;  /* HDF5 path: the contract name */
    const char *coord; /* root-level alias (a soft link): a CF auxiliary coordinate of every root
                        * dataset on its axis, so netCDF readers see it beside the data; NULL */
    int rank;
    unsigned char axes[4];
    unsigned char type;
    unsigned flags;
    int param;         /* -1, or a case parameter (ISW_ISO_PARAM_LIST) or LAW_PARAM: gathered
                        * from / scattered into isw_cube.cases */
    size_t off;        /* offsetof(isw_cube, field), or NOFF */
    const char *units; /* UDUNITS string, NULL: none */
    const char *long_name;
} cube_row;

/* ROW(path, coord, type, flags, param, field offset, units, long_name, rank, axes...) */
#define ROW(path, coord, type, flags, param, off, units, desc, rank, ...)                          \
    {                                                                                              \
        path, coord, rank, {__VA_ARGS__}, type, flags, param, off, units, desc                     \
    }
#define FLD(field) offsetof(isw_cube, field)
static const cube_row rows[] = {
    /* The axes' scales first: everything below attaches them. */
    ROW("case", NULL, T_I64, R_SCALE | R_INDEX, -1, NOFF, "1",
        "case index (0-based, the job's case order)", 1, AX_CASE),
    ROW("record", NULL, T_I64, R_SCALE | R_INDEX, -1, NOFF, "1",
        "record index (0-based, the suite's order)", 1, AX_RECORD),
    ROW("levels", NULL, T_F64, R_SCALE | R_GUNIT, -1, FLD(levels_g), NULL, "intensity level", 1,
        AX_LEVEL),
    ROW("measure", NULL, T_STR, R_SCALE | R_LABEL | R_MLIST, -1, NOFF, NULL, "response measure", 1,
        AX_MEASURE),
    ROW("damage_state", NULL, T_STR, R_SCALE | R_LABEL, -1, NOFF, NULL, "damage state", 1, AX_DS),
    ROW("cases/law", "law", T_I8, R_LAWS, LAW_PARAM, NOFF, NULL, "friction law", 1,
        AX_CASE), /* long_name: + each law's value and name (law_flags) */
    ROW("cases/grid", "grid", T_STR, R_OPT, -1, FLD(case_grid), NULL,
        "job grid the case comes from", 1, AX_CASE),
    ROW("records/name", "record_name", T_STR, 0, -1, FLD(record_name), NULL, "record name", 1,
        AX_RECORD),
    ROW("records/source", NULL, T_STR, 0, -1, FLD(record_source), NULL,
        "where the record came from: a path, LIB.h5:NAME, or synth:model=M,seed=S,count=N[,...]:I",
        1, AX_RECORD),
    ROW("records/scale", NULL, T_F64, 0, -1, FLD(record_scale), "1",
        "factor at level 1 g: level p multiplies the record (in g) by scale * p", 1, AX_RECORD),
    ROW("records/dt", NULL, T_F64, 0, -1, FLD(record_dt_s), "s", "sample step", 1, AX_RECORD),
    ROW("records/npts", NULL, T_U64, 0, -1, FLD(record_npts), "1", "number of samples", 1,
        AX_RECORD),
    ROW("records/hash", NULL, T_U64, 0, -1, FLD(record_hash), NULL,
        "XXH3-64 of the samples in g as float64 (little-endian)", 1, AX_RECORD),
    ROW("damage_states", NULL, T_F64, R_INLINE | R_MUNIT, -1, FLD(ds), NULL,
        "damage-state thresholds: exceeded when strictly greater (residual: |x|)", 2, AX_MEASURE,
        AX_DS),
    ROW("counts", NULL, T_U32, R_CHUNK | R_NREC, -1, FLD(counts), "1",
        "records whose response exceeds the damage state (strictly greater; residual |x|); "
        "failed analyses exceed nothing",
        4, AX_CASE, AX_LEVEL, AX_MEASURE, AX_DS),
    ROW("failed", NULL, T_U32, R_CHUNK, -1, FLD(failed), "1",
        "analyses outside the model (uplift N <= 0, or non-finite): not counted", 2, AX_CASE,
        AX_LEVEL),
    ROW("unsettled", NULL, T_U32, R_CHUNK, -1, FLD(unsettled), "1",
        "analyses still moving at the end of the tail (residual extrapolated)", 2, AX_CASE,
        AX_LEVEL),
    ROW("peaks", NULL, T_F64, R_CHUNK | R_OPT | R_LAZY | R_MUNIT, -1, FLD(peaks), NULL,
        "per analysis: each measure's value (peaks as magnitudes, signed measures with their sign; "
        "NaN: not run)",
        4, AX_CASE, AX_RECORD, AX_LEVEL, AX_MEASURE),
/* The case parameters, one 1-D dataset each. */
#define ISW_X_(key, field, unit, desc, pos)                                                        \
    ROW("cases/" key, key, T_F64, 0, ISW_ISO_##field, NOFF, unit, desc, 1, AX_CASE),
    ISW_ISO_PARAM_LIST(ISW_X_)
#undef ISW_X_
};
#undef FLD
#undef ROW
#define NROWS (sizeof rows / sizeof rows[0])

static hid_t ftype_of(int t)
{
    switch (t) {
    case T_F64:
        return H5T_IEEE_F64LE;
    case T_U32:
        return H5T_STD_U32LE;
    case T_U64:
        return H5T_STD_U64LE;
    case T_I8:
        return H5T_STD_I8LE;
    default:
        return H5T_STD_I64LE;
    }
}

static hid_t mtype_of(int t)
{
    switch (t) {
    case T_F64:
        return H5T_NATIVE_DOUBLE;
    case T_U32:
        return H5T_NATIVE_UINT32;
    case T_U64:
        return H5T_NATIVE_UINT64;
    case T_I8:
        return H5T_NATIVE_INT8;
    default:
        return H5T_NATIVE_INT64;
    }
}

static size_t tsize(int t)
{
    static const size_t sz[] = {8, 4, 8, 1, 8, sizeof(char *)};
    return sz[t];
}

/* Elements of row w for the axis lengths n. */
static size_t row_count(const cube_row *w, const size_t n[AX_N])
{
    size_t k = 1;
    for (int i = 0; i < w->rank; i++)
        k *= n[w->axes[i]];
    return k;
}

static int row_readable(const cube_row *w)
{
    return !(w->flags & (R_INDEX | R_LABEL | R_LAZY));
}

/* The isw_cube field of row w: the array (R_INLINE) or the pointer to it. */
static void *row_field(const cube_row *w, const isw_cube *c)
{
    return (char *)c + w->off;
}

static const char *axis_label_name(int axis, size_t i)
{
    return axis == AX_MEASURE ? isw_measure_name((int)i) : isw_ds_name((int)i);
}

/* "9.81 m/s^2": the job's g in a form UDUNITS parses (the shortest text that reads back). */
static void g_units(double g, char *buf, size_t len)
{
    for (int prec = 6; prec <= 17; prec++) {
        snprintf(buf, len, "%.*g", prec, g);
        if (strtod(buf, NULL) == g) break;
    }
    size_t k = strlen(buf);
    snprintf(buf + k, len - k, " m/s^2");
}

/* ---- writing ---- */

typedef struct writer {
    hid_t f;
    const isw_cube *v; /* the cube to write, as the reader would return it (borrowed) */
    size_t n[AX_N];
    hid_t scale[AX_N];
    void *scratch;        /* max axis length * 8 bytes */
    const char **strings; /* max axis length */
} writer;

/* Row w's data in memory: the field, or the axis index / labels / gathered case parameter in
 * scratch; NULL when the field is NULL (strings: written empty). */
static const void *row_data(writer *wr, const cube_row *w)
{
    size_t n = wr->n[w->axes[0]];
    if (w->flags & R_INDEX) {
        int64_t *x = wr->scratch;
        for (size_t i = 0; i < n; i++)
            x[i] = (int64_t)i;
        return x;
    }
    if (w->flags & R_LABEL) {
        for (size_t i = 0; i < n; i++)
            wr->strings[i] = axis_label_name(w->axes[0], i);
        return wr->strings;
    }
    if (w->param == LAW_PARAM) {
        int8_t *x = wr->scratch;
        for (size_t i = 0; i < n; i++)
            x[i] = (int8_t)wr->v->cases[i].law;
        return x;
    }
    if (w->param >= 0) {
        double *x = wr->scratch;
        for (size_t i = 0; i < n; i++)
            x[i] = isw_iso_param_get(&wr->v->cases[i], w->param);
        return x;
    }
    if (w->flags & R_INLINE) return row_field(w, wr->v);
    const void *p = *(void *const *)row_field(w, wr->v);
    if (w->type == T_STR) {
        const char *const *s = p;
        for (size_t i = 0; i < n; i++)
            wr->strings[i] = s && s[i] ? s[i] : "";
        return wr->strings;
    }
    return p;
}

/* The CF coordinates attribute of a root dataset: the aliases on its axes. */
static void coords_of(const cube_row *w, char *buf, size_t len)
{
    size_t k = 0;
    buf[0] = 0;
    for (size_t j = 0; j < NROWS; j++) {
        if (!rows[j].coord) continue;
        int on = 0;
        for (int i = 0; i < w->rank; i++)
            on |= w->axes[i] == rows[j].axes[0];
        if (on)
            k += (size_t)snprintf(buf + k, k < len ? len - k : 0, "%s%s", k ? " " : "",
                                  rows[j].coord);
    }
}

/* CF's form of an enumeration: flag_values 0..n-1 and their keys in flag_meanings; long_name
 * the row's followed by each value and law name ("friction law: 0 constant increment, eq. 6;
 * 1 ..."). */
static int law_flags(hid_t d, const char *long_name)
{
    int8_t v[ISW_NLAWS];
    char keys[256], name[512];
    size_t k = 0, m = (size_t)snprintf(name, sizeof name, "%s:", long_name);
    for (int l = 0; l < ISW_NLAWS; l++) {
        v[l] = (int8_t)l;
        k += (size_t)snprintf(keys + k, k < sizeof keys ? sizeof keys - k : 0, "%s%s", l ? " " : "",
                              isw_law_key(l));
        m += (size_t)snprintf(name + m, m < sizeof name ? sizeof name - m : 0, "%s %d %s",
                              l ? ";" : "", l, isw_law_name(l));
    }
    if (m >= sizeof name) return -1;
    hsize_t n = ISW_NLAWS;
    hid_t sp = H5Screate_simple(1, &n, NULL);
    hid_t a = H5Acreate2(d, "flag_values", H5T_STD_I8LE, sp, H5P_DEFAULT, H5P_DEFAULT);
    int rc = a < 0 || H5Awrite(a, H5T_NATIVE_INT8, v) < 0 || k >= sizeof keys ? -1 : 0;
    if (a >= 0) H5Aclose(a);
    H5Sclose(sp);
    return rc | attr_str(d, "flag_meanings", keys) | attr_str(d, "long_name", name);
}

/* long_name followed by each measure's name and unit ("response measure: acceleration (m/s^2),
 * ..."), so the attribute follows the measure table. */
static int measure_names(hid_t d, const char *long_name)
{
    char name[512];
    size_t m = (size_t)snprintf(name, sizeof name, "%s:", long_name);
    for (int i = 0; i < ISW_NMEASURES; i++)
        m += (size_t)snprintf(name + m, m < sizeof name ? sizeof name - m : 0, "%s %s (%s)",
                              i ? "," : "", isw_measure_name(i), isw_measure_unit(i));
    return m >= sizeof name ? -1 : attr_str(d, "long_name", name);
}

/* A friction parameter (mu0, a law's own parameter): attribute friction_laws, the keys of the
 * laws it enters, so that a reader knows which parameters describe a case of each law. None
 * on the parameters of every case. */
static int param_laws(hid_t d, int i)
{
    char keys[256];
    size_t k = 0;
    for (int l = 0; l < ISW_NLAWS; l++)
        if (isw_law_uses(l, i))
            k += (size_t)snprintf(keys + k, k < sizeof keys ? sizeof keys - k : 0, "%s%s",
                                  k ? " " : "", isw_law_key(l));
    if (!k) return 0;
    return k >= sizeof keys ? -1 : attr_str(d, "friction_laws", keys);
}

static int write_attrs(writer *wr, const cube_row *w, hid_t d)
{
    int rc = 0;
    char buf[256];
    if (w->flags & R_GUNIT) {
        g_units(wr->v->g_mps2, buf, sizeof buf);
        rc |= attr_str(d, "units", buf);
    } else if (w->units) {
        rc |= attr_str(d, "units", w->units);
    }
    if (w->flags & R_MUNIT) {
        size_t k = 0;
        for (int m = 0; m < ISW_NMEASURES; m++)
            k += (size_t)snprintf(buf + k, sizeof buf - k, "%s%s", m ? ", " : "",
                                  isw_measure_unit(m));
        rc |= attr_str(d, "measure_units", buf);
    }
    if (w->flags & R_LAWS)
        rc |= law_flags(d, w->long_name);
    else if (w->flags & R_MLIST)
        rc |= measure_names(d, w->long_name);
    else
        rc |= attr_str(d, "long_name", w->long_name);
    if (w->param >= 0 && w->param < ISW_NISO_PARAMS) rc |= param_laws(d, w->param);
    if (w->flags & R_NREC) rc |= attr_long(d, "nrecords", (long)wr->n[AX_RECORD]);
    if (w->flags & R_SCALE) return rc | (H5DSset_scale(d, axis_name[w->axes[0]]) < 0);
    for (int i = 0; i < w->rank && !rc; i++)
        rc |= H5DSset_label(d, (unsigned)i, axis_name[w->axes[i]]) < 0 ||
              H5DSattach_scale(d, wr->scale[w->axes[i]], (unsigned)i) < 0;
    if (!strchr(w->path, '/') && !rc) {
        coords_of(w, buf, sizeof buf);
        if (buf[0]) rc |= attr_str(d, "coordinates", buf);
    }
    return rc;
}

static int write_row(writer *wr, const cube_row *w)
{
    const void *data = row_data(wr, w);
    if (!data && (w->flags & R_OPT)) return 0;
    if (!data) return -1;
    hsize_t dims[4], chunk[4];
    size_t bytes = tsize(w->type);
    for (int i = 0; i < w->rank; i++) {
        dims[i] = chunk[i] = wr->n[w->axes[i]];
        if (i) bytes *= wr->n[w->axes[i]];
    }
    if (w->flags & R_CHUNK) chunk[0] = chunk_rows(bytes, wr->n[w->axes[0]]);
    hid_t st = w->type == T_STR ? vlen_str() : -1;
    hid_t ft = st >= 0 ? st : ftype_of(w->type), mt = st >= 0 ? st : mtype_of(w->type);
    /* Counts are mostly runs of equal integers (deflate 4 shrinks them ~10x); float64 peaks
     * shrink only ~13 %, so they get the cheapest level. */
    hid_t lcpl = H5Pcreate(H5P_LINK_CREATE);
    H5Pset_create_intermediate_group(lcpl, 1);
    hid_t sp = H5Screate_simple(w->rank, dims, NULL);
    hid_t pl = H5Pcreate(H5P_DATASET_CREATE);
    if (w->flags & R_CHUNK) {
        H5Pset_chunk(pl, w->rank, chunk);
        H5Pset_shuffle(pl);
        H5Pset_deflate(pl, w->type == T_F64 ? 1 : 4);
    }
    hid_t d = H5Dcreate2(wr->f, w->path, ft, sp, lcpl, pl, H5P_DEFAULT);
    H5Pclose(pl);
    H5Sclose(sp);
    H5Pclose(lcpl);
    int rc = d < 0 || H5Dwrite(d, mt, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0 ? -1 : 0;
    if (!rc) rc = write_attrs(wr, w, d);
    if (st >= 0) H5Tclose(st);
    if (!rc && (w->flags & R_SCALE))
        wr->scale[w->axes[0]] = d;
    else if (d >= 0)
        H5Dclose(d);
    return rc;
}

/* Every row, then the root aliases of the coordinates. */
static int write_rows(hid_t f, const isw_cube *v)
{
    writer wr = {f, v, {v->ncases, v->nrecords, v->nlevels, ISW_NMEASURES, ISW_NDS}, {0}, 0, 0};
    size_t mx = 1;
    for (int a = 0; a < AX_N; a++) {
        wr.scale[a] = -1;
        if (wr.n[a] > mx) mx = wr.n[a];
    }
    wr.scratch = isw_alloc(mx * 8);
    wr.strings = isw_alloc(mx * sizeof *wr.strings);
    int rc = wr.scratch && wr.strings ? 0 : -1;
    for (size_t j = 0; j < NROWS && !rc; j++)
        rc = write_row(&wr, &rows[j]);
    for (size_t j = 0; j < NROWS && !rc; j++) {
        char target[64];
        snprintf(target, sizeof target, "/%s", rows[j].path);
        if (rows[j].coord)
            rc = H5Lcreate_soft(target, f, rows[j].coord, H5P_DEFAULT, H5P_DEFAULT) < 0 ? -1 : 0;
    }
    for (int a = 0; a < AX_N; a++)
        if (wr.scale[a] >= 0) H5Dclose(wr.scale[a]);
    isw_free(wr.scratch);
    isw_free(wr.strings);
    return rc;
}

/* /run (the job and the run's metadata) and the root attributes. */
static int write_run(hid_t f, const isw_sweep *sw, const isw_tally *t, const isw_cube_meta *m)
{
    const isw_sweep_def *d = &sw->def;
    hid_t grun = H5Gcreate2(f, "run", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
    if (grun < 0) return -1;
    int rc = 0;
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
    H5Gclose(grun);
    rc |= attr_long(f, "complete", m->complete ? 1 : 0);
    rc |= attr_str(f, "isosweep_version", ISW_VERSION);
    rc |= attr_str(f, "job_hash", m->job_hash);
    rc |= attr_str(f, "Conventions", "CF-1.8");
    rc |= attr_str(f, "title", "isosweep fragility cube");
    return rc;
}

/* /levels' intensity measure (cube.h's isw_cube_meta), over the table row's long_name. */
static int write_level_measure(hid_t f, const isw_cube_meta *m)
{
    const char *im = m->level_measure ? m->level_measure : "target_pga";
    int sa = strcmp(im, "sa") == 0;
    char name[128];
    if (sa)
        snprintf(name, sizeof name,
                 "intensity level: each record's Sa(T1), T1 = %g s, %g %% damped",
                 m->level_period_s, 100.0 * m->level_damping);
    else
        snprintf(name, sizeof name, "intensity level: %s",
                 strcmp(im, "pga") == 0 ? "each record's PGA" : "target PGA");
    hid_t d = H5Dopen2(f, "levels", H5P_DEFAULT);
    if (d < 0) return -1;
    int rc = H5Adelete(d, "long_name") < 0;
    rc |= attr_str(d, "long_name", name) | attr_str(d, "intensity_measure", im);
    if (sa)
        rc |= attr_double(d, "period_s", m->level_period_s) |
              attr_double(d, "damping", m->level_damping);
    H5Dclose(d);
    return rc;
}

static int write_file(hid_t f, const isw_sweep *sw, const isw_tally *t, const isw_cube_meta *m)
{
    const isw_sweep_def *d = &sw->def;
    size_t nr = d->nrecords;
    /* The cube as isw_cube_open returns it, borrowing the sweep's arrays (never written
     * through); the record arrays a sweep may leave NULL get their documented defaults. */
    isw_cube v;
    memset(&v, 0, sizeof v);
    v.ncases = d->ncases;
    v.nrecords = nr;
    v.nlevels = d->nlevels;
    v.levels_g = (double *)d->levels_g;
    v.cases = (isw_iso *)d->cases;
    v.case_grid = (char **)m->case_grid;
    v.record_name = (char **)m->record_name;
    v.record_source = (char **)m->record_source;
    v.g_mps2 = d->g_mps2;
    memcpy(v.ds, d->ds, sizeof v.ds);
    v.counts = t->counts;
    v.failed = t->failed;
    v.unsettled = t->unsettled;
    v.peaks = t->peaks;
    v.record_scale = isw_alloc((nr ? nr : 1) * sizeof(double));
    v.record_dt_s = isw_alloc((nr ? nr : 1) * sizeof(double));
    v.record_npts = isw_alloc((nr ? nr : 1) * sizeof(uint64_t));
    v.record_hash = isw_alloc((nr ? nr : 1) * sizeof(uint64_t));
    int rc = v.record_scale && v.record_dt_s && v.record_npts && v.record_hash ? 0 : -1;
    for (size_t r = 0; r < nr && !rc; r++) {
        v.record_scale[r] = d->record_scale ? d->record_scale[r] : 1.0;
        v.record_dt_s[r] = d->dt_s ? d->dt_s[r] : 0.0;
        v.record_npts[r] = d->npts ? d->npts[r] : 0;
        v.record_hash[r] = d->acc_g ? XXH3_64bits(d->acc_g[r], d->npts[r] * sizeof(double)) : 0;
    }
    if (!rc) rc = write_rows(f, &v);
    if (!rc) rc = write_level_measure(f, m);
    isw_free(v.record_scale);
    isw_free(v.record_dt_s);
    isw_free(v.record_npts);
    isw_free(v.record_hash);
    if (rc) return -1;

    hid_t gc = H5Gopen2(f, "cases", H5P_DEFAULT), gr = H5Gopen2(f, "records", H5P_DEFAULT);
    rc |= gc < 0 || gr < 0 || attr_double(gc, "g_mps2", d->g_mps2);
    if (gr >= 0 && m->records_generator) rc |= attr_str(gr, "generator", m->records_generator);
    if (gr >= 0 && m->spectrum_peak) /* how the spectra behind /records/scale took their peak */
        rc |= attr_str(gr, "spectrum_peak", m->spectrum_peak);
    if (gc >= 0) H5Gclose(gc);
    if (gr >= 0) H5Gclose(gr);
    return rc || write_run(f, sw, t, m) ? -1 : 0;
}

/* HDF5 1.10 leaves a file whose H5Fclose failed (the final flush on a full disk) half released,
 * and its atexit clean-up then crashes on it after the error was reported. Every file here is
 * closed explicitly, so that clean-up has nothing to do: it is turned off before the library
 * starts (H5dont_atexit must precede any other HDF5 call). */
__attribute__((constructor)) static void no_hdf5_atexit(void)
{
    H5dont_atexit();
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
    isw_faults_point("cube-create"); /* crash tests: faults.h */
    int rc = write_file(f, sw, t, meta);
    if (H5Fclose(f) < 0) rc = -1;
    isw_faults_point("cube-tmp"); /* crash tests: faults.h */
    if (rc) {
        unlink(tmp);
        st = isw_err_set(err, ISW_ERR_IO, "%s: writing the cube failed (disk full?)", tmp);
        goto out;
    }
    st = isw_lock_check(meta->lock, err); /* a run that lost the output links nothing */
    if (st != ISW_OK) goto out;           /* PATH.tmp may be the new owner's now: left alone */
    st = isw_afile_commit(tmp, path, force ? ISW_AFILE_REPLACE : 0, err);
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

/* Row w into c: a pointer field gets a new array; parameters and the law go into c->cases. */
static void read_row(reader *r, const cube_row *w, isw_cube *c, const size_t n[AX_N], void *buf)
{
    size_t k = row_count(w, n);
    if ((w->flags & R_OPT) && H5Lexists(r->f, w->path, H5P_DEFAULT) <= 0) return;
    if (w->type == T_STR) {
        *(char ***)row_field(w, c) = read_strings(r, w->path, k);
        return;
    }
    if (w->flags & R_INLINE) {
        read_ds(r, w->path, mtype_of(w->type), k, row_field(w, c));
        return;
    }
    void *dst = buf;
    if (w->param < 0) {
        dst = isw_alloc((k ? k : 1) * tsize(w->type));
        *(void **)row_field(w, c) = dst;
        if (!dst) {
            rfail(r, ISW_ERR_NOMEM, "out of memory");
            return;
        }
    }
    if (read_ds(r, w->path, mtype_of(w->type), k, dst) != 0 || w->param < 0) return;
    for (size_t i = 0; i < k && r->st == ISW_OK; i++) {
        if (w->param != LAW_PARAM) {
            *isw_iso_param_ptr(&c->cases[i], w->param) = ((const double *)buf)[i];
        } else if (((const int8_t *)buf)[i] >= 0 && ((const int8_t *)buf)[i] < ISW_NLAWS) {
            c->cases[i].law = (isw_law)((const int8_t *)buf)[i];
        } else {
            char m[160];
            snprintf(m, sizeof m, "/%s: a value outside the known friction laws", w->path);
            rfail(r, ISW_ERR_PARSE, m);
        }
    }
}

/* The table's datasets: each axis' length from the first 1-D dataset read on it. */
static void read_rows(reader *r, isw_cube *c)
{
    size_t n[AX_N] = {0, 0, 0, ISW_NMEASURES, ISW_NDS};
    int known[AX_N] = {0, 0, 0, 1, 1};
    for (size_t j = 0; j < NROWS && r->st == ISW_OK; j++) {
        const cube_row *w = &rows[j];
        if (!row_readable(w) || (w->flags & R_OPT) || w->rank != 1 || known[w->axes[0]]) continue;
        n[w->axes[0]] = ds_len(r, w->path);
        known[w->axes[0]] = 1;
    }
    if (r->st != ISW_OK) return;
    c->ncases = n[AX_CASE];
    c->nrecords = n[AX_RECORD];
    c->nlevels = n[AX_LEVEL];
    c->cases = isw_calloc(c->ncases ? c->ncases : 1, sizeof *c->cases);
    void *buf = isw_alloc((c->ncases ? c->ncases : 1) * sizeof(double));
    if (!c->cases || !buf) rfail(r, ISW_ERR_NOMEM, "out of memory");
    for (size_t j = 0; j < NROWS && r->st == ISW_OK; j++)
        if (row_readable(&rows[j])) read_row(r, &rows[j], c, n, buf);
    isw_free(buf);
}

/* The attributes: g, the records' spectral peak, completeness and the run's metadata. */
static void read_meta(reader *r, isw_cube *c)
{
    hid_t gc = H5Gopen2(r->f, "cases", H5P_DEFAULT);
    c->g_mps2 = gc >= 0 ? read_attr_num(gc, "g_mps2", 9.81) : 9.81;
    if (gc >= 0) H5Gclose(gc);
    for (size_t i = 0; i < c->ncases; i++)
        c->cases[i].g_mps2 = c->g_mps2;
    hid_t grec = H5Gopen2(r->f, "records", H5P_DEFAULT);
    if (grec >= 0) {
        if (H5Aexists(grec, "spectrum_peak") > 0)
            c->spectrum_peak = read_text(r, grec, "spectrum_peak", 1);
        H5Gclose(grec);
    }
    hid_t dl = H5Dopen2(r->f, "levels", H5P_DEFAULT); /* no intensity_measure: older cubes */
    if (dl >= 0 && H5Aexists(dl, "intensity_measure") > 0)
        c->level_measure = read_text(r, dl, "intensity_measure", 1);
    if (dl >= 0) H5Dclose(dl);
    c->has_peaks = H5Lexists(r->f, "peaks", H5P_DEFAULT) > 0;
    c->complete = read_attr_num(r->f, "complete", 0) == 1.0;
    hid_t g = H5Gopen2(r->f, "run", H5P_DEFAULT);
    if (g < 0) {
        rfail(r, ISW_ERR_PARSE, "not an isosweep cube: /run is missing");
        return;
    }
    c->version = read_text(r, g, "isosweep_version", 1);
    c->git_rev = read_text(r, g, "git_revision", 1);
    c->job_hash = read_text(r, g, "job_hash", 1);
    c->start_time = read_text(r, g, "start_time", 1);
    c->end_time = read_text(r, g, "end_time", 1);
    c->topology = read_text(r, g, "topology", 1);
    c->method = read_text(r, g, "method", 1);
    c->job_text = read_text(r, g, "job_text", 0);
    c->binding = read_text(r, g, "binding", 0);
    c->ranks = (long)read_attr_num(g, "ranks", 0);
    c->threads = (long)read_attr_num(g, "threads", 0);
    c->wall_s = read_attr_num(g, "wall_s", 0);
    H5Gclose(g);
}

/* A cube of another measure list (a build with a measure more or less) is refused by name
 * before any dataset's size is: "/damage_states has 12 elements" alone would not say why. Cubes
 * older than the measure axis have no /measure and are left to the size checks. */
static int check_measures(reader *r)
{
    if (H5Lexists(r->f, "measure", H5P_DEFAULT) <= 0) return 0;
    size_t n = ds_len(r, "measure");
    if (n == ISW_NMEASURES) return 0;
    char m[320], keys[128];
    snprintf(m, sizeof m,
             "the cube has %zu response measures, this isosweep %d (%s): it was written by a "
             "version with another measure list",
             n, ISW_NMEASURES, isw_measure_keys(", ", keys, sizeof keys));
    return rfail(r, ISW_ERR_PARSE, m);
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
    } else if (H5Fis_hdf5(path) <= 0) {
        r.st = isw_err_set(err, ISW_ERR_IO, "%s: not an HDF5 file", path);
    } else if ((r.f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT)) < 0) {
        r.st = isw_err_set(err, ISW_ERR_IO, "%s: cannot open", path);
    } else if (!(c = isw_calloc(1, sizeof *c))) {
        rfail(&r, ISW_ERR_NOMEM, "out of memory");
    } else if (check_measures(&r) == 0) {
        read_rows(&r, c);
        if (r.st == ISW_OK) read_meta(&r, c);
    }
    if (r.f >= 0) H5Fclose(r.f);
    H5Eset_auto2(H5E_DEFAULT, ofn, odata);
    if (r.st == ISW_OK) {
        *out = c;
    } else {
        isw_cube_free(c);
    }
    return r.st;
}

const char *isw_cube_level_name(const isw_cube *cu)
{
    return cu->level_measure && strcmp(cu->level_measure, "sa") == 0 ? "Sa(T1)" : "PGA";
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
    size_t n[AX_N] = {c->ncases, c->nrecords, c->nlevels, ISW_NMEASURES, ISW_NDS};
    for (size_t j = 0; j < NROWS; j++) {
        const cube_row *w = &rows[j];
        if (w->off == NOFF || (w->flags & R_INLINE)) continue;
        if (w->type == T_STR)
            free_strings(*(char ***)row_field(w, c), n[w->axes[0]]);
        else
            isw_free(*(void **)row_field(w, c));
    }
    isw_free(c->cases);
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
    isw_free(c->level_measure);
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
