/* afile.h - a file put in place atomically: its content is written to PATH.tmp, which is then
 * fsync'd and linked (a new file: an existing PATH is never replaced) or renamed (replace) onto
 * PATH, and PATH's folder is fsync'd. A reader or a crash therefore sees either no PATH (or the
 * old one) or the complete new file, never a torn one.
 *
 * Usage: isw_afile_tmp names PATH.tmp; the caller writes and closes it; isw_afile_commit puts it
 * in place (or removes it on failure). Code below the io layer keeps its own copy of these steps.
 *
 * Thread-safety: reentrant; two writers of one PATH at a time share PATH.tmp and must not. */
#ifndef ISOSWEEP_AFILE_H
#define ISOSWEEP_AFILE_H

#include <stddef.h>

#include "isosweep/status.h"

#define ISW_AFILE_REPLACE 1u /* rename over an existing PATH instead of refusing it */

/* "PATH.tmp" into tmp[cap]. ISW_ERR_RANGE when it does not fit. */
isw_status isw_afile_tmp(const char *path, char *tmp, size_t cap, isw_err *err);

/* Put the complete, closed file tmp in place as path: fsync tmp, link it (or with
 * ISW_AFILE_REPLACE rename it) onto path, remove tmp, fsync path's folder (best effort: some
 * file systems refuse it). tmp is removed on failure too. Errors name the file and the step:
 * ISW_ERR_EXISTS (path exists, no REPLACE), ISW_ERR_IO. */
isw_status isw_afile_commit(const char *tmp, const char *path, unsigned flags, isw_err *err);

/* fsync the folder holding path, best effort (after a rename or an unlink in it). */
void isw_afile_sync_dir(const char *path);

#endif
