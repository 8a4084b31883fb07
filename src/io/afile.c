/* afile.c - a file put in place atomically (afile.h). */
#include "isosweep/afile.h"

#include <errno.h>
#include <fcntl.h>
#include <libgen.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>

isw_status isw_afile_tmp(const char *path, char *tmp, size_t cap, isw_err *err)
{
    if ((size_t)snprintf(tmp, cap, "%s.tmp", path) >= cap)
        return isw_err_set(err, ISW_ERR_RANGE, "%s: path too long", path);
    return ISW_OK;
}

/* 0, or -1 with errno set. */
static int fsync_path(const char *path, int dir)
{
    int fd = open(path, dir ? O_RDONLY | O_DIRECTORY : O_RDONLY);
    if (fd < 0) return -1;
    int rc = fsync(fd);
    int e = errno;
    close(fd);
    errno = e;
    return rc;
}

void isw_afile_sync_dir(const char *path)
{
    char d[4096];
    if ((size_t)snprintf(d, sizeof d, "%s", path) >= sizeof d) return;
    (void)fsync_path(dirname(d), 1);
}

isw_status isw_afile_commit(const char *tmp, const char *path, unsigned flags, isw_err *err)
{
    isw_status st = ISW_OK;
    if (fsync_path(tmp, 0) != 0) {
        st = isw_err_set(err, ISW_ERR_IO, "%s: fsync: %s", tmp, strerror(errno));
    } else if (flags & ISW_AFILE_REPLACE) {
        if (rename(tmp, path) != 0)
            st = isw_err_set(err, ISW_ERR_IO, "%s: cannot rename %s onto it: %s", path, tmp,
                             strerror(errno));
    } else if (link(tmp, path) != 0) { /* link() refuses an existing name atomically */
        int e = errno;
        st = e == EEXIST
                 ? isw_err_set(err, ISW_ERR_EXISTS, "%s exists (use --force to overwrite it)", path)
                 : isw_err_set(err, ISW_ERR_IO, "%s: cannot create: %s", path, strerror(e));
    }
    unlink(tmp); /* after link(), or after a failure; a no-op after rename() */
    if (st == ISW_OK) isw_afile_sync_dir(path);
    return st;
}
