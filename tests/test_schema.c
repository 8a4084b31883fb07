/* test_schema.c - every row of schema.h's lists, end to end: its names parse back to it, and
 * job text naming it -> `isosweep run` -> cube -> isw_cube_open -> `isosweep show` carries it.
 * The test iterates ISW_LAW_LIST and ISW_MEASURE_LIST, so a new row is covered without
 * editing this file. The CLI part needs ISW_BIN (set by ctest); without it that part is
 * skipped and the test returns 77. */
#define _POSIX_C_SOURCE 200809L
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <unistd.h>

#include "check.h"
#include "isosweep/cube.h"
#include "isosweep/schema.h"

/* Thresholds for measure m that no default has: Table 2's times 1.5 (still increasing). */
static void test_thresholds(double ds[ISW_NMEASURES][ISW_NDS])
{
    isw_measure_default_ds(ds);
    for (int m = 0; m < ISW_NMEASURES; m++)
        for (int k = 0; k < ISW_NDS; k++)
            ds[m][k] *= 1.5;
}

static void test_names(void)
{
    for (int m = 0; m < ISW_NMEASURES; m++) {
        CHECK(isw_measure_parse(isw_measure_key(m)) == m);
        CHECK(isw_measure_parse(isw_measure_name(m)) == m);
        CHECK(isw_measure_unit(m) && isw_measure_unit(m)[0]);
        for (int o = 0; o < m; o++) {
            CHECK(strcmp(isw_measure_key(m), isw_measure_key(o)) != 0);
            CHECK(strcmp(isw_measure_name(m), isw_measure_name(o)) != 0);
        }
    }
    CHECK(isw_measure_key(ISW_NMEASURES) == NULL && isw_measure_key(-1) == NULL);
    CHECK(isw_measure_parse("nonsense") == -1);
    CHECK(isw_measure_parse_n("accxyz", 3) == ISW_MEASURE_ACC);
    double ds[ISW_NMEASURES][ISW_NDS];
    isw_measure_default_ds(ds);
    for (int m = 0; m < ISW_NMEASURES; m++)
        for (int k = 1; k < ISW_NDS; k++)
            CHECK(ds[m][k] > ds[m][k - 1]);
    for (int k = 0; k < ISW_NDS; k++) {
        char want[8];
        snprintf(want, sizeof want, "DS%d", k + 1);
        CHECK(isw_ds_name(k) && strcmp(isw_ds_name(k), want) == 0);
    }
    for (int l = 0; l < ISW_NLAWS; l++) {
        CHECK(isw_law_parse(isw_law_key(l)) == l);
        CHECK(isw_law_name(l) && isw_law_param(l));
        /* Keys differ; parameters may be shared (the CLI and the grids take the first law of a
         * shared parameter, or the named one). */
        for (int o = 0; o < l; o++)
            CHECK(strcmp(isw_law_key(l), isw_law_key(o)) != 0);
        /* The parameter list: the law's own parameter, mu0 as the row says, nothing else. */
        int own = isw_law_param_index(l);
        CHECK(own >= 0 && strcmp(isw_iso_param_key(own), isw_law_param(l)) == 0);
        CHECK(isw_law_owns(own) && !isw_law_owns(ISW_ISO_mu0));
        for (int i = 0; i < ISW_NISO_PARAMS; i++)
            CHECK(isw_law_uses(l, i) == (i == own || (i == ISW_ISO_mu0 && isw_law_uses_mu0(l))));
    }
    CHECK(isw_law_parse("nonsense") == -1 && isw_law_key(ISW_NLAWS) == NULL);
    CHECK(isw_law_param_index(ISW_NLAWS) == -1 && !isw_law_uses(ISW_NLAWS, 0) && !isw_law_owns(-1));
    char keys[128], want[128] = "";
    for (int l = 0; l < ISW_NLAWS; l++)
        snprintf(want + strlen(want), sizeof want - strlen(want), "%s%s", l ? "|" : "",
                 isw_law_key(l));
    CHECK(strcmp(isw_law_keys("|", keys, sizeof keys), want) == 0);
}

static char *slurp_cmd(const char *cmd)
{
    FILE *p = popen(cmd, "r");
    if (!p) return NULL;
    size_t cap = 1 << 16, n = 0;
    char *buf = malloc(cap);
    size_t got;
    while (buf && (got = fread(buf + n, 1, cap - 1 - n, p)) > 0) {
        n += got;
        if (n + 1 >= cap) {
            char *nb = realloc(buf, cap *= 2);
            if (!nb) {
                free(buf);
                buf = NULL;
            }
            buf = nb;
        }
    }
    int rc = pclose(p);
    if (buf) buf[n] = '\0';
    if (rc != 0) {
        fprintf(stderr, "'%s' exited with %d\n", cmd, rc);
        free(buf);
        return NULL;
    }
    return buf;
}

/* One law: a one-case job naming it and every measure's thresholds, run, read back, shown. */
static void test_law(const char *bin, const char *dir, int law)
{
    const double param = 0.002; /* r or Vd, 1/m: a value every law accepts */
    double ds[ISW_NMEASURES][ISW_NDS];
    test_thresholds(ds);
    char job[512], cube[512], cmd[2048];
    snprintf(job, sizeof job, "%s/%s.job", dir, isw_law_key(law));
    snprintf(cube, sizeof cube, "%s/%s.h5", dir, isw_law_key(law));
    FILE *f = fopen(job, "w");
    CHECK(f != NULL);
    if (!f) return;
    fprintf(f, "[job]\nname = rt\n\n[grid g]\nlaw = %s\nC = 50\nK = 200\nh1h0 = 1.0/0.8\n",
            isw_law_key(law));
    if (isw_law_uses_mu0(law)) fprintf(f, "mu0 = 0.02\n");
    fprintf(f, "%s = %g\n\n[records]\nsource = synth\ncount = 2\nseed = 1\n\n", isw_law_param(law),
            param);
    fprintf(f, "[levels]\npga = 0.2, 0.6\n\n[damage_states]\n");
    for (int m = 0; m < ISW_NMEASURES; m++) {
        fprintf(f, "%s =", isw_measure_key(m));
        for (int k = 0; k < ISW_NDS; k++)
            fprintf(f, "%s %.17g", k ? "," : "", ds[m][k]);
        fprintf(f, "\n");
    }
    fprintf(f, "\n[output]\npeaks = yes\n");
    fclose(f);

    snprintf(cmd, sizeof cmd, "'%s' run '%s' -o '%s' > '%s/run.log' 2>&1", bin, job, cube, dir);
    int rc = system(cmd);
    CHECK(rc == 0);
    if (rc != 0) {
        fprintf(stderr, "%s failed; see %s/run.log\n", cmd, dir);
        return;
    }

    isw_cube *cu = NULL;
    isw_err err = {0};
    CHECK(isw_cube_open(cube, &cu, &err) == ISW_OK);
    if (!cu) {
        fprintf(stderr, "%s: %s\n", cube, err.msg);
        return;
    }
    CHECK(cu->ncases == 1 && cu->nrecords == 2 && cu->nlevels == 2);
    CHECK(cu->cases[0].law == (isw_law)law);
    CHECK(isw_law_param_value(&cu->cases[0]) == param);
    for (int m = 0; m < ISW_NMEASURES; m++)
        for (int k = 0; k < ISW_NDS; k++)
            CHECK(cu->ds[m][k] == ds[m][k]);
    /* The counts agree with the peaks read back, measure by measure, |x| where the row says. */
    size_t nr = cu->nrecords, nl = cu->nlevels;
    double *pk = malloc(nr * nl * ISW_NMEASURES * sizeof *pk);
    CHECK(pk && isw_cube_read_peaks(cube, cu, 0, pk, &err) == ISW_OK);
    for (size_t l = 0; pk && l < nl; l++)
        for (int m = 0; m < ISW_NMEASURES; m++)
            for (int k = 0; k < ISW_NDS; k++) {
                uint32_t n = 0;
                for (size_t r = 0; r < nr; r++) {
                    double x = pk[(r * nl + l) * ISW_NMEASURES + (size_t)m];
                    n += (isw_measure_abs(m) ? fabs(x) : x) > ds[m][k];
                }
                CHECK(cu->counts[isw_counts_index(nl, 0, l, m, k)] == n);
            }
    free(pk);
    isw_cube_free(cu);

    snprintf(cmd, sizeof cmd, "'%s' show '%s' --case 0", bin, cube);
    char *out = slurp_cmd(cmd);
    CHECK(out != NULL);
    if (!out) return;
    char want[256];
    snprintf(want, sizeof want, "law %s (%s)", isw_law_key(law), isw_law_name(law));
    CHECK_STR_CONTAINS(out, want);
    snprintf(want, sizeof want, "%s %g 1/m", isw_law_param(law), param);
    CHECK_STR_CONTAINS(out, want);
    for (int m = 0; m < ISW_NMEASURES; m++) {
        int n = snprintf(want, sizeof want, "%s ", isw_measure_name(m));
        for (int k = 0; k < ISW_NDS; k++)
            n += snprintf(want + n, sizeof want - (size_t)n, "%s%g", k ? "/" : "", ds[m][k]);
        snprintf(want + n, sizeof want - (size_t)n, " %s", isw_measure_unit(m));
        CHECK_STR_CONTAINS(out, want);
    }
    for (int k = 0; k < ISW_NDS; k++)
        CHECK_STR_CONTAINS(out, isw_ds_name(k));
    free(out);
}

int main(void)
{
    test_names();
    const char *bin = getenv("ISW_BIN");
    if (!bin || !*bin || access(bin, X_OK) != 0) {
        fprintf(stderr, "test_schema: skipped the round trip: ISW_BIN (the isosweep binary) "
                        "is not set\n");
        check_report("test_schema");
        return check_failures_ ? 1 : CHECK_SKIP;
    }
    char dir[] = "/tmp/isw_schema_XXXXXX";
    CHECK(mkdtemp(dir) != NULL);
    for (int l = 0; l < ISW_NLAWS; l++)
        test_law(bin, dir, l);
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    if (!check_failures_ && system(cmd) != 0) fprintf(stderr, "could not remove %s\n", dir);
    return check_report("test_schema");
}
