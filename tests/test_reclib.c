/* test_reclib.c - HDF5 record libraries (write, read all in order, read one, attributes,
 * no-clobber) and the general loader (file, LIB.h5, LIB.h5:NAME, directory, @list). */
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "isosweep/reclib.h"

static char fixture[1024];

static const char *fx(const char *name)
{
    const char *src = getenv("ISW_SOURCE_DIR");
    snprintf(fixture, sizeof fixture, "%s/tests/data/records/%s", src ? src : ".", name);
    return fixture;
}

static isw_record *make(const char *name, size_t n, double dt, double seed)
{
    isw_record *r = NULL;
    char src[64];
    snprintf(src, sizeof src, "made:%s", name);
    if (isw_record_create(name, src, dt, NULL, n, &r, NULL) != ISW_OK) return NULL;
    for (size_t i = 0; i < n; i++)
        r->acc_g[i] = seed * sin(0.37 * (double)i + seed) / 3.0;
    return r;
}

static void test_library(const char *dir)
{
    char lib[1024], spec[1200];
    snprintf(lib, sizeof lib, "%s/suite.h5", dir);
    /* not alphabetical, and one bigger than a chunk */
    isw_record *recs[3] = {make("zeta", 40000, 0.01, 1.0), make("alpha", 5, 0.005, 2.0),
                           make("mid", 1, 0.02, 3.0)};
    const isw_reclib_attr attrs[3] = {
        {.name = "seed", .kind = ISW_RECLIB_ATTR_INT, .i = 42},
        {.name = "target", .kind = ISW_RECLIB_ATTR_STRING, .s = "GB50011 III/1 5%"},
        {.name = "pga_g", .kind = ISW_RECLIB_ATTR_DOUBLE, .d = 1.0 / 3.0}};
    isw_err err = {0};
    CHECK(isw_reclib_write(lib, (const isw_record *const *)recs, 3, attrs, 3, 0, &err) == ISW_OK);
    CHECK(isw_reclib_is_library(lib));
    char tmp[1100];
    snprintf(tmp, sizeof tmp, "%s.tmp", lib);
    CHECK(access(tmp, F_OK) != 0);
    /* no clobber, unless asked */
    CHECK(isw_reclib_write(lib, (const isw_record *const *)recs, 1, NULL, 0, 0, &err) ==
          ISW_ERR_EXISTS);
    CHECK_STR_CONTAINS(err.msg, "suite.h5");

    isw_record **got = NULL;
    size_t n = 0;
    CHECK(isw_reclib_read_all(lib, &got, &n, &err) == ISW_OK);
    CHECK(n == 3);
    for (size_t i = 0; i < n && i < 3; i++) {
        CHECK(strcmp(got[i]->name, recs[i]->name) == 0);
        CHECK(got[i]->npts == recs[i]->npts);
        CHECK(got[i]->dt_s == recs[i]->dt_s);
        CHECK(memcmp(got[i]->acc_g, recs[i]->acc_g, recs[i]->npts * sizeof(double)) == 0);
        CHECK(isw_record_hash(got[i]) == isw_record_hash(recs[i]));
        snprintf(spec, sizeof spec, "%s:%s", lib, recs[i]->name);
        CHECK(strcmp(got[i]->source, spec) == 0);
    }
    isw_records_free(got, n);

    char **names = NULL;
    CHECK(isw_reclib_names(lib, &names, &n, &err) == ISW_OK);
    CHECK(n == 3 && strcmp(names[0], "zeta") == 0 && strcmp(names[2], "mid") == 0);
    isw_reclib_names_free(names, n);

    isw_reclib_attr_kind kind;
    char *s = NULL;
    double d = 0;
    long long iv = 0;
    CHECK(isw_reclib_attr_read(lib, "seed", &kind, NULL, &d, &iv, &err) == ISW_OK);
    CHECK(kind == ISW_RECLIB_ATTR_INT && iv == 42 && d == 42.0);
    CHECK(isw_reclib_attr_read(lib, "target", &kind, &s, NULL, NULL, &err) == ISW_OK);
    CHECK(kind == ISW_RECLIB_ATTR_STRING && s && strcmp(s, "GB50011 III/1 5%") == 0);
    isw_free(s);
    CHECK(isw_reclib_attr_read(lib, "pga_g", &kind, NULL, &d, NULL, &err) == ISW_OK);
    CHECK(kind == ISW_RECLIB_ATTR_DOUBLE && d == 1.0 / 3.0);
    CHECK(isw_reclib_attr_read(lib, "count", &kind, NULL, &d, &iv, &err) == ISW_OK);
    CHECK(iv == 3);
    CHECK(isw_reclib_attr_read(lib, "nope", &kind, NULL, &d, &iv, &err) == ISW_ERR_PARSE);
    CHECK_STR_CONTAINS(err.msg, "nope");

    /* one record by name, directly and as LIB.h5:NAME */
    isw_record *one = NULL;
    CHECK(isw_reclib_read_one(lib, "alpha", &one, &err) == ISW_OK);
    CHECK(one && one->npts == 5 && one->acc_g[4] == recs[1]->acc_g[4]);
    isw_record_free(one);
    CHECK(isw_reclib_read_one(lib, "nope", &one, &err) == ISW_ERR_PARSE);
    CHECK(one == NULL);
    CHECK_STR_CONTAINS(err.msg, "suite.h5: no record 'nope'");
    snprintf(spec, sizeof spec, "%s:mid", lib);
    CHECK(isw_record_open(spec, NULL, &one, &err) == ISW_OK);
    CHECK(one && one->npts == 1 && strcmp(one->name, "mid") == 0);
    isw_record_free(one);
    CHECK(isw_record_open(lib, NULL, &one, &err) == ISW_ERR_USAGE);
    CHECK_STR_CONTAINS(err.msg, "3 records");
    CHECK(isw_records_load(spec, NULL, &got, &n, &err) == ISW_OK);
    CHECK(n == 1);
    isw_records_free(got, n);
    CHECK(isw_records_load(lib, NULL, &got, &n, &err) == ISW_OK);
    CHECK(n == 3 && strcmp(got[1]->name, "alpha") == 0);
    isw_records_free(got, n);
    snprintf(spec, sizeof spec, "%s:nope", lib);
    CHECK(isw_records_load(spec, NULL, &got, &n, &err) == ISW_ERR_PARSE);
    CHECK(got == NULL && n == 0);

    /* overwrite with a smaller library; bad names */
    CHECK(isw_reclib_write(lib, (const isw_record *const *)recs + 1, 2, NULL, 0,
                           ISW_RECLIB_OVERWRITE, &err) == ISW_OK);
    CHECK(isw_reclib_read_all(lib, &got, &n, &err) == ISW_OK);
    CHECK(n == 2);
    isw_records_free(got, n);
    char lib2[1100];
    snprintf(lib2, sizeof lib2, "%s/bad.h5", dir);
    const isw_record *dup[2] = {recs[1], recs[1]};
    CHECK(isw_reclib_write(lib2, dup, 2, NULL, 0, 0, &err) == ISW_ERR_USAGE);
    CHECK_STR_CONTAINS(err.msg, "twice");
    isw_free(recs[2]->name);
    recs[2]->name = isw_strdup("a/b");
    CHECK(isw_reclib_write(lib2, (const isw_record *const *)recs + 2, 1, NULL, 0, 0, &err) ==
          ISW_ERR_USAGE);
    const isw_reclib_attr reserved = {.name = "count", .kind = ISW_RECLIB_ATTR_INT, .i = 1};
    CHECK(isw_reclib_write(lib2, (const isw_record *const *)recs, 1, &reserved, 1, 0, &err) ==
          ISW_ERR_USAGE);
    CHECK(access(lib2, F_OK) != 0);
    /* an empty library is valid to write and read, but names no records to load */
    CHECK(isw_reclib_write(lib2, NULL, 0, NULL, 0, 0, &err) == ISW_OK);
    CHECK(isw_reclib_read_all(lib2, &got, &n, &err) == ISW_OK && n == 0);
    isw_records_free(got, n);
    CHECK(isw_records_load(lib2, NULL, &got, &n, &err) == ISW_ERR_PARSE);
    /* a text file is not a library */
    CHECK(isw_reclib_read_all(fx("twocol.txt"), &got, &n, &err) == ISW_ERR_IO);
    CHECK_STR_CONTAINS(err.msg, "twocol.txt");
    unlink(lib);
    unlink(lib2);
    for (int i = 0; i < 3; i++)
        isw_record_free(recs[i]);
}

static void test_loader(const char *dir)
{
    isw_record **got = NULL;
    size_t n = 0;
    isw_err err = {0};
    /* a directory: records sorted by name, MetaData.txt and notes.md skipped */
    CHECK(isw_records_load(fx("dir"), NULL, &got, &n, &err) == ISW_OK);
    CHECK(n == 2);
    if (n == 2) {
        CHECK(strcmp(got[0]->name, "a_rec") == 0);
        CHECK(strcmp(got[1]->name, "b_rec") == 0);
        CHECK(got[1]->npts == 7);
    }
    isw_records_free(got, n);
    /* a list, relative to its folder */
    char spec[1200];
    snprintf(spec, sizeof spec, "@%s", fx("list.txt"));
    CHECK(isw_records_load(spec, NULL, &got, &n, &err) == ISW_OK);
    CHECK(n == 2 && strcmp(got[0]->name, "ngaw2") == 0 && strcmp(got[1]->name, "twocol") == 0);
    isw_records_free(got, n);
    /* a single file */
    CHECK(isw_records_load(fx("ngaw2.AT2"), NULL, &got, &n, &err) == ISW_OK);
    CHECK(n == 1);
    isw_records_free(got, n);
    CHECK(isw_records_load(fx("nothing-here"), NULL, &got, &n, &err) == ISW_ERR_IO);
    CHECK_STR_CONTAINS(err.msg, "nothing-here");

    /* a malformed .AT2 in a directory is an error, naming the file and line */
    char sub[1100], p[1150];
    snprintf(sub, sizeof sub, "%.900s/d", dir);
    CHECK(mkdir(sub, 0755) == 0);
    snprintf(p, sizeof p, "%.1000s/broken.AT2", sub);
    FILE *fp = fopen(p, "w");
    fputs("a\nb\nc\nNPTS=3, DT=0.01\n1 2\n", fp);
    fclose(fp);
    CHECK(isw_records_load(sub, NULL, &got, &n, &err) == ISW_ERR_PARSE);
    CHECK_STR_CONTAINS(err.msg, "broken.AT2:5:");
    CHECK(got == NULL && n == 0);
    unlink(p);
    /* a .txt that looks like a record but is malformed is an error too */
    snprintf(p, sizeof p, "%.1000s/rec.txt", sub);
    fp = fopen(p, "w");
    fputs("0 1\n0.01 x\n", fp);
    fclose(fp);
    CHECK(isw_records_load(sub, NULL, &got, &n, &err) == ISW_ERR_PARSE);
    CHECK_STR_CONTAINS(err.msg, "rec.txt:2:");
    unlink(p);
    /* an empty directory has no records; a bad list line is reported with the list's line */
    CHECK(isw_records_load(sub, NULL, &got, &n, &err) == ISW_ERR_PARSE);
    snprintf(p, sizeof p, "%.1000s/l.txt", dir);
    fp = fopen(p, "w");
    fprintf(fp, "%s\nmissing.AT2\n", fx("ngaw2.AT2"));
    fclose(fp);
    snprintf(spec, sizeof spec, "@%s", p);
    CHECK(isw_records_load(spec, NULL, &got, &n, &err) == ISW_ERR_IO);
    CHECK_STR_CONTAINS(err.msg, "l.txt:2:");
    CHECK_STR_CONTAINS(err.msg, "missing.AT2");
    unlink(p);
    rmdir(sub);
}

/* Every allocation failure while writing and reading a library is a clean ISW_ERR_NOMEM. */
static void test_nomem(const char *dir)
{
    char lib[1100];
    snprintf(lib, sizeof lib, "%s/m.h5", dir);
    isw_record *r = make("r", 10, 0.01, 1.0);
    isw_err err;
    CHECK(isw_reclib_write(lib, (const isw_record *const *)&r, 1, NULL, 0, 0, &err) == ISW_OK);
    int ok = 0;
    for (long k = 1; k < 60 && !ok; k++) {
        isw_record **got = NULL;
        size_t n = 0;
        isw_alloc_fail_after(k);
        isw_status st = isw_records_load(lib, NULL, &got, &n, &err);
        isw_alloc_fail_after(0);
        if (st == ISW_OK)
            ok = 1;
        else
            CHECK(st == ISW_ERR_NOMEM);
        isw_records_free(got, n);
    }
    CHECK(ok);
    unlink(lib);
    isw_record_free(r);
}

int main(void)
{
    char dir[] = "/tmp/isw_test_reclib_XXXXXX";
    if (!mkdtemp(dir)) {
        perror("mkdtemp");
        return 1;
    }
    test_library(dir);
    test_loader(dir);
    test_nomem(dir);
    rmdir(dir);
    return check_report("reclib");
}
