/* test_corpus.c - corpus replay: every file of tests/corpus/at2/ through each record
 * reader and every file of tests/corpus/job/ through the job parser must come back cleanly:
 * ISW_OK with a usable result, or an error with a message and nothing handed back. The corpus
 * holds the seeds and any input the libFuzzer targets (tests/fuzz/) ever crashed on, so a
 * fixed crash stays fixed; under ASan/UBSan this also checks for leaks and undefined
 * behaviour on those inputs. */
#include <dirent.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "isosweep/job.h"
#include "isosweep/record.h"

static char *slurp(const char *path, size_t *len)
{
    FILE *f = fopen(path, "rb");
    if (!f) return NULL;
    size_t cap = 4096, n = 0, r;
    char *buf = malloc(cap);
    while (buf && (r = fread(buf + n, 1, cap - n, f)) > 0) {
        n += r;
        if (n == cap) {
            char *nb = realloc(buf, cap *= 2);
            if (!nb) {
                free(buf);
                buf = NULL;
            }
            buf = nb;
        }
    }
    fclose(f);
    *len = n;
    return buf;
}

static int ok_files, err_files;

static void one_record(const char *path, const char *text, size_t len)
{
    static const isw_record_format fmts[] = {ISW_FMT_AUTO, ISW_FMT_AT2, ISW_FMT_TXT2, ISW_FMT_TXT1};
    for (size_t k = 0; k < sizeof fmts / sizeof fmts[0]; k++) {
        isw_record_opts o = isw_record_opts_default();
        o.format = fmts[k];
        o.dt_s = 0.01;
        o.max_npts = (size_t)1 << 16;
        isw_record *rec = NULL;
        isw_err err = {ISW_OK, ""};
        isw_status st = isw_record_parse(text, len, path, &o, &rec, &err);
        if (st == ISW_OK) {
            CHECK(rec && rec->npts > 0 && rec->dt_s > 0);
            ok_files++;
        } else {
            CHECK(rec == NULL);
            CHECK(err.msg[0] != '\0');
            err_files++;
        }
        isw_record_free(rec);
    }
}

static void one_job(const char *path, const char *text, size_t len)
{
    isw_job *job = NULL;
    isw_err err = {ISW_OK, ""};
    isw_status st = isw_job_parse(text, len, path, &job, &err);
    if (st == ISW_OK) {
        CHECK(job && job->ncases > 0 && job->nlevels > 0);
        ok_files++;
    } else {
        CHECK(job == NULL);
        CHECK(err.msg[0] != '\0');
        CHECK_STR_CONTAINS(err.msg, path); /* errors name the file */
        err_files++;
    }
    isw_job_free(job);
}

static int replay(const char *root, const char *sub, void (*fn)(const char *, const char *, size_t))
{
    char dir[4096];
    snprintf(dir, sizeof dir, "%s/tests/corpus/%s", root, sub);
    DIR *d = opendir(dir);
    CHECK(d != NULL);
    if (!d) return 0;
    int n = 0;
    struct dirent *e;
    while ((e = readdir(d)) != NULL) {
        if (e->d_name[0] == '.') continue;
        char path[8192];
        snprintf(path, sizeof path, "%s/%s", dir, e->d_name);
        size_t len = 0;
        char *text = slurp(path, &len);
        CHECK(text != NULL);
        if (text) fn(path, text, len);
        free(text);
        n++;
    }
    closedir(d);
    return n;
}

int main(void)
{
    const char *root = getenv("ISW_SOURCE_DIR");
    if (!root) {
        fprintf(stderr, "test_corpus: ISW_SOURCE_DIR not set\n");
        return CHECK_SKIP;
    }
    int nrec = replay(root, "at2", one_record);
    int okrec = ok_files;
    int njob = replay(root, "job", one_job);
    fprintf(stderr, "corpus: %d record files (%d parses ok), %d job files; %d ok, %d refused\n",
            nrec, okrec, njob, ok_files, err_files);
    CHECK(nrec >= 5 && njob >= 3);
    CHECK(okrec > 0 && ok_files > okrec); /* the seeds include valid records and jobs */
    CHECK(err_files > 0);                 /* and malformed ones */
    return check_report("corpus");
}
