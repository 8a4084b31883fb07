/* test_cube.c - the cube file round trip: write a tally, read it back (every array, the case
 * table, the records, the metadata, one case's peaks), and the failure paths: an existing
 * output without force, a missing folder, a file that is not a cube, a missing contract name. */
#include <hdf5.h>
#include <math.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "isosweep/cube.h"

int main(void)
{
    char dir[] = "/tmp/isw_cube_XXXXXX";
    if (!mkdtemp(dir)) return 1;
    char path[256], other[256];
    snprintf(path, sizeof path, "%s/c.h5", dir);
    snprintf(other, sizeof other, "%s/nocube.h5", dir);

    isw_iso cases[3];
    for (int c = 0; c < 3; c++) {
        cases[c] = isw_iso_default();
        cases[c].k_kn_m = 100.0 * (c + 1);
    }
    cases[2].law = ISW_LAW_VAR;
    cases[2].vd_per_m = 0.002;
    double levels[2] = {0.4, 0.8};
    double acc0[4] = {0.1, -0.2, 0.3, 0.0}, acc1[3] = {0.05, 0.1, -0.1};
    const double *acc[2] = {acc0, acc1};
    size_t npts[2] = {4, 3};
    double dt[2] = {0.01, 0.02}, scale[2] = {1.5, 0.75};
    isw_sweep_def d;
    memset(&d, 0, sizeof d);
    d.cases = cases;
    d.ncases = 3;
    d.levels_g = levels;
    d.nlevels = 2;
    d.acc_g = acc;
    d.npts = npts;
    d.dt_s = dt;
    d.record_scale = scale;
    d.nrecords = 2;
    d.g_mps2 = 9.81;
    d.keep_peaks = 1;
    d.cases_per_item = 2;
    d.kopts = isw_kopts_default();
    isw_sweep_default_ds(d.ds);
    isw_sweep sw;
    isw_err err;
    CHECK(isw_sweep_init(&sw, &d, &err) == ISW_OK);
    isw_tally *t = NULL;
    CHECK(isw_tally_create(&sw, &t, &err) == ISW_OK);
    double v[2 * 2 * ISW_SWEEP_NVALS];
    for (size_t it = 0; it < sw.nitems; it++) {
        size_t na = isw_sweep_item_analyses(&sw, it);
        for (size_t a = 0; a < na; a++) {
            double *x = v + a * ISW_SWEEP_NVALS;
            for (int q = 0; q < ISW_NMEASURES; q++)
                x[q] = 0.3 * (double)(it + a);
            x[ISW_MEASURE_DISP] = 0.5 * (double)a;
            x[ISW_MEASURE_RESID] = -0.03 * (double)(it + 1);
            x[ISW_V_FLAGS] = a == 1 ? (double)ISW_FLAG_UNSETTLED : 0.0;
        }
        CHECK(isw_tally_apply(t, &sw, it, v, NULL, &err) == ISW_OK);
    }
    const char *grid[3] = {"a", "a", "var"};
    const char *names[2] = {"rec-a", "rec-b"}, *src[2] = {"x/a.AT2", "lib.h5:b"};
    isw_cube_meta m;
    memset(&m, 0, sizeof m);
    m.job_text = "[job]\nname = t\n";
    m.job_hash = "0123456789abcdef";
    m.case_grid = grid;
    m.record_name = names;
    m.record_source = src;
    m.spectrum_peak = "sub-steps";
    m.start_time = "2026-01-01T00:00:00Z";
    m.ranks = 2;
    m.threads = 3;
    m.topology = "1 package, 2 cores, 2 PUs";
    m.binding = "rank 0: x\nrank 1: y";
    m.wall_s = 1.5;
    m.complete = 1;

    CHECK(isw_cube_check_output(path, 0, &err) == ISW_OK);
    CHECK(isw_cube_write(path, &sw, t, &m, 0, &err) == ISW_OK);
    CHECK(access(path, R_OK) == 0);
    char tmp[300];
    snprintf(tmp, sizeof tmp, "%s.tmp", path);
    CHECK(access(tmp, F_OK) != 0);
    /* Never overwritten without force; with force it is. */
    CHECK(isw_cube_check_output(path, 0, &err) == ISW_ERR_EXISTS);
    CHECK_STR_CONTAINS(err.msg, "--force");
    CHECK(isw_cube_write(path, &sw, t, &m, 0, &err) == ISW_ERR_EXISTS);
    CHECK(access(tmp, F_OK) != 0);
    CHECK(isw_cube_check_output(path, 1, &err) == ISW_OK);
    m.ranks = 4;
    CHECK(isw_cube_write(path, &sw, t, &m, 1, &err) == ISW_OK);
    char missing[300];
    snprintf(missing, sizeof missing, "%s/no/such/dir/c.h5", dir);
    CHECK(isw_cube_check_output(missing, 0, &err) == ISW_ERR_IO);
    CHECK(isw_cube_write(missing, &sw, t, &m, 0, &err) == ISW_ERR_IO);

    isw_cube *cu = NULL;
    CHECK(isw_cube_open(path, &cu, &err) == ISW_OK);
    if (cu) {
        CHECK(cu->ncases == 3 && cu->nrecords == 2 && cu->nlevels == 2);
        CHECK(cu->complete == 1 && cu->has_peaks && cu->ranks == 4 && cu->threads == 3);
        CHECK(cu->levels_g[1] == 0.8);
        CHECK(cu->cases[1].k_kn_m == 200.0 && cu->cases[2].law == ISW_LAW_VAR);
        CHECK(cu->cases[2].vd_per_m == 0.002 && cu->cases[0].mass_t == 300.0);
        CHECK(!strcmp(cu->case_grid[2], "var") && !strcmp(cu->record_name[1], "rec-b"));
        CHECK(!strcmp(cu->record_source[1], "lib.h5:b"));
        CHECK(cu->record_scale[0] == 1.5 && cu->record_dt_s[1] == 0.02);
        CHECK(cu->record_npts[0] == 4 && cu->record_hash[0] != cu->record_hash[1]);
        CHECK(cu->ds[ISW_MEASURE_RESID][ISW_NDS - 1] == 0.16);
        CHECK(memcmp(cu->counts, t->counts, 3 * 2 * ISW_NMEASURES * ISW_NDS * sizeof(uint32_t)) ==
              0);
        CHECK(memcmp(cu->unsettled, t->unsettled, 6 * sizeof(uint32_t)) == 0);
        CHECK(!strcmp(cu->job_text, m.job_text) && !strcmp(cu->job_hash, m.job_hash));
        CHECK(!strcmp(cu->topology, m.topology) && !strcmp(cu->binding, m.binding));
        CHECK(cu->wall_s == 1.5 && !strcmp(cu->method, "event"));
        CHECK(cu->spectrum_peak && !strcmp(cu->spectrum_peak, "sub-steps"));
        double pk[2 * 2 * ISW_NMEASURES];
        CHECK(isw_cube_read_peaks(path, cu, 1, pk, &err) == ISW_OK);
        CHECK(memcmp(pk, t->peaks + isw_peaks_index(2, 2, 1, 0, 0, 0), sizeof pk) == 0);
        CHECK(isw_cube_read_peaks(path, cu, 3, pk, &err) == ISW_ERR_RANGE);
    }
    isw_cube_free(cu);

    /* Every allocation failure of the reader is ISW_ERR_NOMEM, leak-free (ASan). */
    int nomem_ok = 1;
    for (long n = 1; n < 200; n++) {
        isw_alloc_fail_after(n);
        isw_status s = isw_cube_open(path, &cu, &err);
        isw_alloc_fail_after(0);
        if (s == ISW_OK) {
            isw_cube_free(cu);
            break;
        }
        nomem_ok &= s == ISW_ERR_NOMEM && cu == NULL;
    }
    CHECK(nomem_ok);
    /* And of the writer: an error, no file, no .tmp. */
    char p2[300];
    snprintf(p2, sizeof p2, "%s/w.h5", dir);
    int wr_ok = 1;
    for (long n = 1; n < 50; n++) {
        isw_alloc_fail_after(n);
        isw_status s = isw_cube_write(p2, &sw, t, &m, 0, &err);
        isw_alloc_fail_after(0);
        if (s == ISW_OK) break;
        wr_ok &= s != ISW_OK && access(p2, F_OK) != 0;
    }
    CHECK(wr_ok && access(p2, F_OK) == 0);
    unlink(p2);

    /* A cube as written before the netCDF view (no /case, /record index scales, no root
     * aliases of the coordinates) reads the same; one without a contract dataset is refused
     * with the file and the dataset named. */
    hid_t fo = H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT);
    static const char *const view[] = {"case", "record", "mass", "law", "grid", "record_name"};
    for (size_t i = 0; i < sizeof view / sizeof view[0]; i++)
        CHECK(H5Ldelete(fo, view[i], H5P_DEFAULT) >= 0);
    H5Fclose(fo);
    cu = NULL;
    CHECK(isw_cube_open(path, &cu, &err) == ISW_OK);
    if (cu) {
        CHECK(cu->ncases == 3 && cu->cases[2].law == ISW_LAW_VAR && cu->cases[1].k_kn_m == 200.0);
        CHECK(memcmp(cu->counts, t->counts, 3 * 2 * ISW_NMEASURES * ISW_NDS * sizeof(uint32_t)) ==
              0);
    }
    isw_cube_free(cu);
    fo = H5Fopen(path, H5F_ACC_RDWR, H5P_DEFAULT);
    CHECK(H5Ldelete(fo, "records/hash", H5P_DEFAULT) >= 0);
    H5Fclose(fo);
    cu = NULL;
    CHECK(isw_cube_open(path, &cu, &err) == ISW_ERR_PARSE && cu == NULL);
    CHECK_STR_CONTAINS(err.msg, path);
    CHECK_STR_CONTAINS(err.msg, "/records/hash is missing");

    /* Not a cube: an HDF5 file without the names; and not HDF5 at all. */
    hid_t f = H5Fcreate(other, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    H5Fclose(f);
    cu = NULL;
    CHECK(isw_cube_open(other, &cu, &err) == ISW_ERR_PARSE && cu == NULL);
    CHECK_STR_CONTAINS(err.msg, "/levels is missing");
    FILE *fp = fopen(other, "w");
    fputs("text\n", fp);
    fclose(fp);
    CHECK(isw_cube_open(other, &cu, &err) == ISW_ERR_IO);
    CHECK_STR_CONTAINS(err.msg, "not an HDF5 file");
    CHECK(isw_cube_open(missing, &cu, &err) == ISW_ERR_IO);

    isw_tally_free(t);
    unlink(path);
    unlink(other);
    rmdir(dir);
    return check_report("cube");
}
