/* records_io.c - the record pipelines of records.h that read and write records as they are:
 * loading several specs, raw statistics with the suite summary, export to text files and
 * packing into a library. */
#include <errno.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "isosweep/reclib.h"
#include "isosweep/records.h"

isw_status isw_records_load_all(const char *const *specs, size_t nspecs, const isw_recsrc_opts *o,
                                isw_record ***out, size_t *n, isw_err *err)
{
    isw_recsrc_opts dflt = isw_recsrc_opts_default();
    isw_record **all = NULL;
    size_t nall = 0;
    isw_status st = ISW_OK;
    *out = NULL;
    *n = 0;
    for (size_t k = 0; k < nspecs && st == ISW_OK; k++) {
        isw_record **r = NULL, **grown = NULL;
        size_t m = 0;
        st = isw_recsrc_load(specs[k], o ? o : &dflt, &r, &m, err);
        if (st == ISW_OK && !(grown = isw_realloc(all, (nall + m) * sizeof *grown)))
            st = isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
        if (st != ISW_OK) {
            isw_records_free(r, m);
            break;
        }
        memcpy(grown + nall, r, m * sizeof *r);
        isw_free(r); /* the array only: its records moved */
        all = grown;
        nall += m;
    }
    if (st != ISW_OK) {
        isw_records_free(all, nall);
        return st;
    }
    *out = all;
    *n = nall;
    return ISW_OK;
}

/* ---- statistics ------------------------------------------------------------------------- */

isw_status isw_records_info_load(const char *const *specs, size_t nspecs, const isw_recsrc_opts *o,
                                 double g_mps2, isw_records_info *out, isw_err *err)
{
    memset(out, 0, sizeof *out);
    isw_status st = isw_records_load_all(specs, nspecs, o, &out->recs, &out->nrec, err);
    if (st != ISW_OK) return st;
    out->stats = isw_calloc(out->nrec, sizeof *out->stats);
    out->hash = isw_calloc(out->nrec, sizeof *out->hash);
    if (!out->stats || !out->hash) {
        isw_records_info_free(out);
        return isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
    }
    for (size_t i = 0; i < out->nrec; i++) {
        isw_record_stats_compute(out->recs[i], g_mps2, &out->stats[i]);
        out->hash[i] = isw_record_hash(out->recs[i]);
    }
    return ISW_OK;
}

isw_status isw_records_info_summarise(isw_records_info *in, double g_mps2, isw_err *err)
{
    isw_scale_opts so = isw_scale_opts_default();
    isw_target_free(in->target);
    in->target = NULL;
    isw_status st = isw_target_gb50011("III", 1, 0.05, 1.0, ISW_GB_TAIL_LINEAR, &in->target, err);
    if (st == ISW_OK)
        st = isw_gm_summarise((const isw_record *const *)in->recs, in->nrec, in->target, &so,
                              g_mps2, &in->summary, err);
    return st;
}

void isw_records_info_free(isw_records_info *in)
{
    if (!in) return;
    isw_records_free(in->recs, in->nrec);
    isw_free(in->stats);
    isw_free(in->hash);
    isw_target_free(in->target);
    memset(in, 0, sizeof *in);
}

/* ---- export ----------------------------------------------------------------------------- */

/* dir is a folder, made when missing. */
static isw_status make_dir(const char *dir, isw_err *err)
{
    struct stat sb;
    if (stat(dir, &sb) != 0) {
        if (mkdir(dir, 0777) != 0)
            return isw_err_set(err, ISW_ERR_IO, "%s: cannot create directory: %s", dir,
                               strerror(errno));
    } else if (!S_ISDIR(sb.st_mode)) {
        return isw_err_set(err, ISW_ERR_IO, "%s: not a directory", dir);
    }
    return ISW_OK;
}

/* Check every output first, so that a refused export writes nothing; then write them. */
static isw_status export_all(isw_record **recs, size_t n, isw_record_format fmt, const char *ext,
                             const char *dir, int force, char *path, size_t plen, isw_err *err)
{
    for (size_t i = 0; i < n; i++) {
        for (size_t j = 0; j < i; j++)
            if (strcmp(recs[i]->name, recs[j]->name) == 0)
                return isw_err_set(err, ISW_ERR_PARSE, "two records are named '%s' (%s, %s)",
                                   recs[i]->name, recs[j]->source, recs[i]->source);
        snprintf(path, plen, "%s/%s.%s", dir, recs[i]->name, ext);
        if (!force && access(path, F_OK) == 0)
            return isw_err_set(err, ISW_ERR_EXISTS,
                               "%s: exists (use --force to overwrite); nothing written", path);
    }
    isw_status st = ISW_OK;
    for (size_t i = 0; st == ISW_OK && i < n; i++) {
        snprintf(path, plen, "%s/%s.%s", dir, recs[i]->name, ext);
        st = isw_record_save(path, recs[i], fmt, force, err);
    }
    return st;
}

isw_status isw_records_export(const char *spec, const isw_record_opts *o, isw_record_format fmt,
                              const char *dir, int force, size_t *n, const char **ext, isw_err *err)
{
    isw_record **recs = NULL;
    size_t nrec = 0;
    *n = 0;
    *ext = fmt == ISW_FMT_TXT2 ? "txt" : "AT2";
    isw_status st = isw_records_load(spec, o, &recs, &nrec, err);
    if (st != ISW_OK) return st;
    size_t plen = strlen(dir) + 16;
    for (size_t i = 0; i < nrec; i++) {
        size_t l = strlen(recs[i]->name) + strlen(dir) + 16;
        plen = l > plen ? l : plen;
    }
    char *path = NULL;
    st = make_dir(dir, err);
    if (st == ISW_OK && !(path = isw_alloc(plen)))
        st = isw_err_set(err, ISW_ERR_NOMEM, "out of memory");
    if (st == ISW_OK) st = export_all(recs, nrec, fmt, *ext, dir, force, path, plen, err);
    if (st == ISW_OK) *n = nrec;
    isw_free(path);
    isw_records_free(recs, nrec);
    return st;
}

/* ---- pack ------------------------------------------------------------------------------- */

isw_status isw_records_pack(const char *const *specs, size_t nspecs, const isw_record_opts *o,
                            const char *out, int force, size_t *n, isw_err *err)
{
    isw_recsrc_opts ro = isw_recsrc_opts_default();
    isw_record **all = NULL;
    size_t nall = 0;
    *n = 0;
    if (o) ro.rec = *o;
    isw_status st = isw_records_load_all(specs, nspecs, &ro, &all, &nall, err);
    if (st != ISW_OK) return st;
    const isw_reclib_attr attrs[1] = {
        {.name = "generator", .kind = ISW_RECLIB_ATTR_STRING, .s = "isosweep records pack"}};
    st = isw_reclib_write(out, (const isw_record *const *)all, nall, attrs, 1,
                          force ? ISW_RECLIB_OVERWRITE : 0, err);
    if (st == ISW_ERR_USAGE) st = ISW_ERR_PARSE; /* names the records carry, not the call's */
    if (st == ISW_OK) *n = nall;
    isw_records_free(all, nall);
    return st;
}
