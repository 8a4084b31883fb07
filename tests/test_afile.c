/* test_afile.c - afile.h: a new file is linked into place and an existing one refused, with
 * replace it is renamed over, PATH.tmp never stays behind, and errors name the file. */
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "isosweep/afile.h"

static void put(const char *path, const char *text)
{
    FILE *f = fopen(path, "w");
    CHECK(f != NULL);
    if (!f) return;
    fputs(text, f);
    CHECK(fclose(f) == 0);
}

static int read_is(const char *path, const char *text)
{
    char buf[64] = "";
    FILE *f = fopen(path, "r");
    if (!f) return 0;
    size_t n = fread(buf, 1, sizeof buf - 1, f);
    fclose(f);
    buf[n] = '\0';
    return strcmp(buf, text) == 0;
}

static int exists(const char *path)
{
    struct stat sb;
    return stat(path, &sb) == 0;
}

int main(void)
{
    isw_err err = {ISW_OK, ""};
    char dir[] = "/tmp/isw_afile_XXXXXX";
    CHECK(mkdtemp(dir) != NULL);
    char path[256], tmp[300], small[8];
    snprintf(path, sizeof path, "%s/out.txt", dir);
    CHECK(isw_afile_tmp(path, tmp, sizeof tmp, &err) == ISW_OK);
    CHECK(strcmp(tmp + strlen(path), ".tmp") == 0 && strncmp(tmp, path, strlen(path)) == 0);
    CHECK(isw_afile_tmp(path, small, sizeof small, &err) == ISW_ERR_RANGE);
    CHECK_STR_CONTAINS(err.msg, "path too long");

    /* A new file: in place, the tmp gone. */
    put(tmp, "one\n");
    CHECK(isw_afile_commit(tmp, path, 0, &err) == ISW_OK);
    CHECK(read_is(path, "one\n") && !exists(tmp));

    /* Without replace an existing file stays, the new content is dropped with its tmp. */
    put(tmp, "two\n");
    CHECK(isw_afile_commit(tmp, path, 0, &err) == ISW_ERR_EXISTS);
    CHECK_STR_CONTAINS(err.msg, path);
    CHECK_STR_CONTAINS(err.msg, "exists (use --force");
    CHECK(read_is(path, "one\n") && !exists(tmp));

    /* With replace it is renamed over. */
    put(tmp, "three\n");
    CHECK(isw_afile_commit(tmp, path, ISW_AFILE_REPLACE, &err) == ISW_OK);
    CHECK(read_is(path, "three\n") && !exists(tmp));

    /* A tmp that is not there: the fsync step fails and names the tmp. */
    CHECK(isw_afile_commit(tmp, path, ISW_AFILE_REPLACE, &err) == ISW_ERR_IO);
    CHECK_STR_CONTAINS(err.msg, tmp);
    CHECK_STR_CONTAINS(err.msg, "fsync");
    CHECK(read_is(path, "three\n"));

    /* A folder that is not there for the target: the link step fails and names the target. */
    char bad[300];
    snprintf(bad, sizeof bad, "%s/no-such-dir/out.txt", dir);
    put(tmp, "four\n");
    CHECK(isw_afile_commit(tmp, bad, 0, &err) == ISW_ERR_IO);
    CHECK_STR_CONTAINS(err.msg, bad);
    CHECK_STR_CONTAINS(err.msg, "cannot create");
    CHECK(!exists(tmp));
    put(tmp, "five\n");
    CHECK(isw_afile_commit(tmp, bad, ISW_AFILE_REPLACE, &err) == ISW_ERR_IO);
    CHECK_STR_CONTAINS(err.msg, "cannot rename");
    CHECK(!exists(tmp));

    isw_afile_sync_dir(path); /* best effort: must not fail or crash on a plain folder */
    unlink(path);
    rmdir(dir);
    return check_report("afile");
}
