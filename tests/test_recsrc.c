/* test_recsrc.c - the record-source resolver: the folder rule (what is read, what is skipped
 * and told, what is an error), a library through the same entry points, and synth: strings
 * (written form, and every malformed form refused before anything is generated). */
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "isosweep/reclib.h"
#include "isosweep/recsrc.h"

static void put(const char *dir, const char *name, const char *text)
{
    char p[1024];
    snprintf(p, sizeof p, "%s/%s", dir, name);
    FILE *fp = fopen(p, "w");
    CHECK(fp != NULL);
    if (fp) {
        fputs(text, fp);
        fclose(fp);
    }
}

typedef struct notes {
    int n;
    char seen[512];
} notes;

static void note(void *user, const char *path, const char *why)
{
    notes *ns = user;
    const char *b = strrchr(path, '/');
    ns->n++;
    CHECK(why && *why);
    snprintf(ns->seen + strlen(ns->seen), sizeof ns->seen - strlen(ns->seen), "%s ",
             b ? b + 1 : path);
}

static void test_folder(const char *dir)
{
    char d[1024], sub[1100];
    snprintf(d, sizeof d, "%s/recs", dir);
    mkdir(d, 0700);
    snprintf(sub, sizeof sub, "%s/inner", d);
    mkdir(sub, 0700);
    put(d, "b.txt", "0 0.1\n0.01 -0.2\n0.02 0\n");
    put(d, "a.dat", "# one record\n0 0.3\n0.01 0\n");
    put(d, "MetaData.txt", "RSN,File,PGA\n1,b.txt,0.2\n");
    put(d, "README.md", "records\n");
    put(d, "table.csv", "0 1\n1 2\n");
    put(d, ".hidden.txt", "0 0\n0.01 0\n");
    put(sub, "c.txt", "0 0\n0.01 0\n");
    notes ns = {0};
    isw_recsrc_opts o = isw_recsrc_opts_default();
    o.skipped = note;
    o.user = &ns;
    isw_record **recs = NULL;
    size_t n = 0;
    isw_err err = {0};
    CHECK(isw_recsrc_load(d, &o, &recs, &n, &err) == ISW_OK);
    CHECK(n == 2);
    if (n == 2) CHECK(!strcmp(recs[0]->name, "a") && !strcmp(recs[1]->name, "b"));
    isw_records_free(recs, n);
    /* told, in name order: MetaData.txt (content), README.md and table.csv (names) */
    CHECK(ns.n == 3);
    CHECK(!strcmp(ns.seen, "MetaData.txt README.md table.csv "));
    /* the same files for the job's listing, whatever the text format but at2 */
    o.rec.format = ISW_FMT_TXT2;
    char **paths = NULL;
    CHECK(isw_recsrc_files(d, &o, &paths, &n, &err) == ISW_OK && n == 2);
    if (n == 2) CHECK_STR_CONTAINS(paths[0], "recs/a.dat");
    isw_recsrc_paths_free(paths, n);
    o.rec.format = ISW_FMT_AT2; /* every .txt must be an AT2 record then */
    CHECK(isw_recsrc_files(d, &o, &paths, &n, &err) == ISW_OK && n == 3);
    isw_recsrc_paths_free(paths, n);
    CHECK(isw_recsrc_load(d, &o, &recs, &n, &err) == ISW_ERR_PARSE && recs == NULL && n == 0);
    /* filters, and a selection that leaves nothing */
    o = isw_recsrc_opts_default();
    char *inc[] = {"b*"}, *none[] = {"*.AT2"};
    o.include = inc;
    o.ninclude = 1;
    CHECK(isw_recsrc_files(d, &o, &paths, &n, &err) == ISW_OK && n == 1);
    isw_recsrc_paths_free(paths, n);
    o.include = none;
    CHECK(isw_recsrc_files(d, &o, &paths, &n, &err) == ISW_ERR_PARSE && paths == NULL);
    CHECK_STR_CONTAINS(err.msg, "match include/exclude");
    /* a file that looks like a record but is malformed is an error, not skipped */
    put(d, "c.txt", "0 0.1\n0.01\n");
    o = isw_recsrc_opts_default();
    CHECK(isw_recsrc_load(d, &o, &recs, &n, &err) == ISW_ERR_PARSE);
    CHECK_STR_CONTAINS(err.msg, "c.txt:2:");
}

static void test_library(const char *dir)
{
    char lib[1024], spec[1100];
    snprintf(lib, sizeof lib, "%s/lib.h5", dir);
    isw_record *r[2] = {NULL, NULL};
    const double a[3] = {0.1, -0.2, 0.05};
    CHECK(isw_record_create("one", "x", 0.01, a, 3, &r[0], NULL) == ISW_OK);
    CHECK(isw_record_create("two", "x", 0.01, a, 2, &r[1], NULL) == ISW_OK);
    CHECK(isw_reclib_write(lib, (const isw_record *const *)r, 2, NULL, 0, 0, NULL) == ISW_OK);
    isw_record_free(r[0]);
    isw_record_free(r[1]);
    isw_recsrc_opts o = isw_recsrc_opts_default();
    char *exc[] = {"one"};
    o.exclude = exc;
    o.nexclude = 1;
    isw_record **recs = NULL;
    size_t n = 0;
    isw_err err = {0};
    CHECK(isw_recsrc_load(lib, &o, &recs, &n, &err) == ISW_OK && n == 1);
    if (n == 1) CHECK(!strcmp(recs[0]->name, "two"));
    isw_records_free(recs, n);
    snprintf(spec, sizeof spec, "%s:two", lib);
    isw_record *one = NULL;
    CHECK(isw_recsrc_open(spec, NULL, &one, &err) == ISW_OK && one && one->npts == 2);
    if (one) CHECK_STR_CONTAINS(one->source, "lib.h5:two");
    isw_record_free(one);
    char **paths = NULL;
    CHECK(isw_recsrc_files(lib, NULL, &paths, &n, &err) == ISW_ERR_USAGE && paths == NULL);
    CHECK_STR_CONTAINS(err.msg, "record library");
}

static void test_synth_strings(void)
{
    char buf[256];
    isw_recsrc_synth sy = isw_recsrc_synth_default();
    isw_recsrc_synth_source(&sy, 0, buf, sizeof buf);
    CHECK(!strcmp(buf, "synth:model=matched,seed=1,count=20,beyond_6s=constant_sd,peak=sub-steps,"
                       "lowcut=0.05,check_periods=391:0"));
    sy.seed = 3;
    sy.count = 5;
    sy.site = ISW_SITE_II;
    sy.group = 2;
    sy.damping = 0.07;
    sy.beyond_6s = ISW_GB_TAIL_CLAMP;
    isw_recsrc_synth_source(&sy, 4, buf, sizeof buf);
    CHECK(!strcmp(buf, "synth:model=matched,seed=3,count=5,site=II,group=2,beyond_6s=clamp,"
                       "damping=0.07,peak=sub-steps,lowcut=0.05,check_periods=391:4"));
    sy.target_file = "/t/sa.txt";
    isw_recsrc_synth_source(&sy, 1, buf, sizeof buf);
    CHECK(!strcmp(buf, "synth:model=matched,seed=3,count=5,target=/t/sa.txt,damping=0.07,"
                       "peak=sub-steps,lowcut=0.05,check_periods=391:1"));
    /* boore03 records depend on neither the target nor the peak convention */
    sy.model = ISW_SYNTH_BOORE03;
    sy.peak = ISW_PEAK_INSTEP;
    isw_recsrc_synth_source(&sy, 2, buf, sizeof buf);
    CHECK(!strcmp(buf, "synth:model=boore03,seed=3,count=5:2"));
    sy.dt_s = 0.005;
    isw_recsrc_synth_source(&sy, 2, buf, sizeof buf);
    CHECK(!strcmp(buf, "synth:model=boore03,seed=3,count=5,dt=0.005:2"));
    /* refused before a suite is generated */
    static const struct {
        const char *spec;
        isw_status st;
        const char *what;
    } bad[] = {
        {"synth:seed=1:20", ISW_ERR_PARSE, "outside the suite of 20"},
        {"synth:count=3:3", ISW_ERR_PARSE, "outside the suite of 3"},
        {"synth:cnt=3:1", ISW_ERR_PARSE, "unknown key 'cnt'"},
        {"synth:seed=x:1", ISW_ERR_PARSE, "bad seed 'x'"},
        {"synth:seed=1:abc", ISW_ERR_PARSE, "not a record position"},
        {"synth:seed=1,site=V:0", ISW_ERR_PARSE, "bad site"},
        {"synth:damping=1:0", ISW_ERR_PARSE, "bad damping"},
        {"synth:seed:0", ISW_ERR_PARSE, "not KEY=VALUE"},
        {"synth:model=boore:0", ISW_ERR_PARSE, "bad model"},
        {"synth:seed=1", ISW_ERR_USAGE, "whole suite of 20"},
        {"synth:count=0:0", ISW_ERR_PARSE, "bad count"},
    };
    for (size_t i = 0; i < sizeof bad / sizeof bad[0]; i++) {
        isw_record *r = (isw_record *)1;
        isw_err err = {0};
        isw_status st = isw_recsrc_open(bad[i].spec, NULL, &r, &err);
        if (st != bad[i].st) fprintf(stderr, "%s: %d %s\n", bad[i].spec, (int)st, err.msg);
        CHECK(st == bad[i].st && r == NULL);
        CHECK_STR_CONTAINS(err.msg, bad[i].spec);
        CHECK_STR_CONTAINS(err.msg, bad[i].what);
    }
}

int main(void)
{
    char dir[] = "/tmp/isw_test_recsrc_XXXXXX";
    if (!mkdtemp(dir)) {
        CHECK(0);
        return check_report("recsrc");
    }
    test_folder(dir);
    test_library(dir);
    test_synth_strings();
    char cmd[128];
    snprintf(cmd, sizeof cmd, "rm -rf '%s'", dir);
    CHECK(system(cmd) == 0);
    return check_report("recsrc");
}
