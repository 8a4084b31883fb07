/* journal.c - the append-only resume journal (format and rules in journal.h). Plain POSIX
 * I/O: batches go out with write() and fsync(), a new file is made as PATH.tmp and renamed,
 * and reading back stops at the first record that does not check out, which is accepted only
 * when it is the file's torn tail. */
#define _GNU_SOURCE /* usleep, fdatasync prototypes with -std=c11 */
#include "isosweep/journal.h"
#include "isosweep/lock.h"

#include <errno.h>
#include <fcntl.h>
#include <libgen.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <time.h>
#include <unistd.h>
#include <xxhash.h>

#include "isosweep/afile.h"
#include "isosweep/faults.h"

#define JMAGIC "ISWJRNL"
#define RMAGIC 0x52575349u
#define ENDIAN 0x01020304u
#define REC_FIXED 32u                  /* magic, zero, item, nvals, checksum */
#define MAX_PENDING ((size_t)64 << 20) /* write a batch early beyond this */

struct isw_journal {
    char *path;
    int fd;
    int broken; /* a write failed: refuse further appends */
    const isw_sweep *sw;
    double interval_s;
    unsigned char *buf; /* pending records */
    size_t len, cap;
    size_t pending_items;
    double oldest_s; /* monotonic time of the oldest pending record */
    size_t items_synced, syncs;
    uint64_t bytes_written;
    double busy_s;  /* wall time inside append and sync: the journal's cost */
    isw_lock *lock; /* checked before every batch (NULL: none) */
};

/* ---- ids ---- */

isw_journal_id isw_journal_id_make(const isw_sweep *sw, uint64_t job_hash, uint64_t records_hash)
{
    isw_journal_id id;
    memset(&id, 0, sizeof id);
    id.job_hash = job_hash;
    id.records_hash = records_hash;
    id.sweep_hash = isw_sweep_hash(sw);
    id.ncases = sw->def.ncases;
    id.nrecords = sw->def.nrecords;
    id.nlevels = sw->def.nlevels;
    id.nitems = sw->nitems;
    id.cases_per_item =
        sw->def.cases_per_item ? sw->def.cases_per_item : ISW_CASES_PER_ITEM_DEFAULT;
    id.nvals = ISW_SWEEP_NVALS;
    id.keep_peaks = sw->def.keep_peaks != 0;
    return id;
}

uint64_t isw_journal_records_hash(const uint64_t *record_hash, const double *scale, size_t n)
{
    XXH3_state_t *s = XXH3_createState();
    if (!s) return 0;
    XXH3_64bits_reset(s);
    uint64_t nn = n;
    XXH3_64bits_update(s, &nn, sizeof nn);
    for (size_t r = 0; r < n; r++) {
        double sc = scale ? scale[r] : 1.0;
        XXH3_64bits_update(s, &record_hash[r], sizeof record_hash[r]);
        XXH3_64bits_update(s, &sc, sizeof sc);
    }
    uint64_t h = XXH3_64bits_digest(s);
    XXH3_freeState(s);
    return h;
}

static void header_encode(unsigned char *b, const isw_journal_id *id)
{
    memset(b, 0, ISW_JOURNAL_HEADER_BYTES);
    memcpy(b, JMAGIC, 8);
    uint32_t v = ISW_JOURNAL_VERSION, e = ENDIAN;
    memcpy(b + 8, &v, 4);
    memcpy(b + 12, &e, 4);
    const uint64_t f[] = {id->job_hash, id->records_hash, id->sweep_hash, id->ncases,
                          id->nrecords, id->nlevels,      id->nitems,     id->cases_per_item,
                          id->nvals,    id->keep_peaks};
    memcpy(b + 16, f, sizeof f);
    uint64_t h = XXH3_64bits(b, ISW_JOURNAL_HEADER_BYTES - 8);
    memcpy(b + ISW_JOURNAL_HEADER_BYTES - 8, &h, 8);
}

static isw_status header_decode(const unsigned char *b, size_t n, const char *path,
                                isw_journal_id *id, isw_err *err)
{
    if (n < ISW_JOURNAL_HEADER_BYTES)
        return isw_err_set(err, ISW_ERR_PARSE,
                           "%s: byte %zu: the journal header is cut short (%zu of %d bytes)", path,
                           n, n, ISW_JOURNAL_HEADER_BYTES);
    if (memcmp(b, JMAGIC, 8) != 0)
        return isw_err_set(err, ISW_ERR_PARSE, "%s: byte 0: not an isosweep journal (bad magic)",
                           path);
    uint32_t v, e;
    memcpy(&v, b + 8, 4);
    memcpy(&e, b + 12, 4);
    if (e != ENDIAN)
        return isw_err_set(err, ISW_ERR_PARSE,
                           "%s: byte 12: journal written with another byte order", path);
    if (v != ISW_JOURNAL_VERSION)
        return isw_err_set(err, ISW_ERR_PARSE, "%s: byte 8: journal version %u (this is %d)", path,
                           v, ISW_JOURNAL_VERSION);
    uint64_t h, want = XXH3_64bits(b, ISW_JOURNAL_HEADER_BYTES - 8);
    memcpy(&h, b + ISW_JOURNAL_HEADER_BYTES - 8, 8);
    if (h != want)
        return isw_err_set(err, ISW_ERR_PARSE, "%s: byte %d: journal header checksum mismatch",
                           path, ISW_JOURNAL_HEADER_BYTES - 8);
    uint64_t f[10];
    memcpy(f, b + 16, sizeof f);
    id->job_hash = f[0];
    id->records_hash = f[1];
    id->sweep_hash = f[2];
    id->ncases = f[3];
    id->nrecords = f[4];
    id->nlevels = f[5];
    id->nitems = f[6];
    id->cases_per_item = f[7];
    id->nvals = f[8];
    id->keep_peaks = f[9];
    return ISW_OK;
}

static isw_status id_compare(const char *path, const isw_journal_id *have,
                             const isw_journal_id *want, isw_err *err)
{
    if (have->job_hash != want->job_hash)
        return isw_err_set(err, ISW_ERR_STALE,
                           "%s: journal of another job (job hash %016llx, this job %016llx); "
                           "use --force to start over",
                           path, (unsigned long long)have->job_hash,
                           (unsigned long long)want->job_hash);
    if (have->records_hash != want->records_hash)
        return isw_err_set(err, ISW_ERR_STALE,
                           "%s: the records changed since the journal was started (records "
                           "hash %016llx, now %016llx); use --force to start over",
                           path, (unsigned long long)have->records_hash,
                           (unsigned long long)want->records_hash);
    if (have->ncases != want->ncases || have->nrecords != want->nrecords ||
        have->nlevels != want->nlevels || have->nitems != want->nitems ||
        have->cases_per_item != want->cases_per_item || have->nvals != want->nvals ||
        have->keep_peaks != want->keep_peaks)
        return isw_err_set(err, ISW_ERR_STALE,
                           "%s: journal of a sweep of another shape (%llu cases x %llu records "
                           "x %llu levels, %llu items; this one %llu x %llu x %llu, %llu); use "
                           "--force to start over",
                           path, (unsigned long long)have->ncases,
                           (unsigned long long)have->nrecords, (unsigned long long)have->nlevels,
                           (unsigned long long)have->nitems, (unsigned long long)want->ncases,
                           (unsigned long long)want->nrecords, (unsigned long long)want->nlevels,
                           (unsigned long long)want->nitems);
    if (have->sweep_hash != want->sweep_hash)
        return isw_err_set(err, ISW_ERR_STALE,
                           "%s: the sweep's inputs or the integrator's revision changed since "
                           "the journal was started (input hash %016llx, now %016llx; this "
                           "isosweep's kernel revision is %d); use --force to start over",
                           path, (unsigned long long)have->sweep_hash,
                           (unsigned long long)want->sweep_hash, ISW_KERNEL_REVISION);
    return ISW_OK;
}

/* ---- low-level I/O ---- */

static int write_all(int fd, const unsigned char *p, size_t n)
{
    while (n > 0) {
        ssize_t w = write(fd, p, n);
        if (w < 0) {
            if (errno == EINTR) continue;
            return -1;
        }
        if (w == 0) {
            errno = ENOSPC;
            return -1;
        }
        p += w;
        n -= (size_t)w;
    }
    return 0;
}

static isw_journal *journal_new(const char *path, const isw_sweep *sw, double interval_s)
{
    isw_journal *j = isw_calloc(1, sizeof *j);
    if (!j) return NULL;
    j->path = isw_strdup(path);
    if (!j->path) {
        isw_free(j);
        return NULL;
    }
    j->fd = -1;
    j->sw = sw;
    j->interval_s = interval_s > 0 ? interval_s : 0;
    return j;
}

static void journal_free(isw_journal *j)
{
    if (!j) return;
    if (j->fd >= 0) close(j->fd);
    isw_free(j->buf);
    isw_free(j->path);
    isw_free(j);
}

isw_status isw_journal_create(const char *path, const isw_journal_id *id, const isw_sweep *sw,
                              double interval_s, isw_journal **out, isw_err *err)
{
    *out = NULL;
    char tmp[4096];
    if ((size_t)snprintf(tmp, sizeof tmp, "%s.tmp", path) >= sizeof tmp)
        return isw_err_set(err, ISW_ERR_RANGE, "%s: path too long", path);
    isw_journal *j = journal_new(path, sw, interval_s);
    if (!j) return isw_err_set(err, ISW_ERR_NOMEM, "journal: out of memory");
    unsigned char h[ISW_JOURNAL_HEADER_BYTES];
    header_encode(h, id);
    int fd = open(tmp, O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
    if (fd < 0) {
        isw_status st = isw_err_set(err, ISW_ERR_IO, "%s: %s", tmp, strerror(errno));
        journal_free(j);
        return st;
    }
    if (write_all(fd, h, sizeof h) != 0 || fsync(fd) != 0) {
        isw_status st = isw_err_set(err, ISW_ERR_IO, "%s: writing the journal header: %s", tmp,
                                    strerror(errno));
        close(fd);
        unlink(tmp);
        journal_free(j);
        return st;
    }
    isw_faults_point("journal-created");
    isw_status st = isw_afile_commit(tmp, path, ISW_AFILE_REPLACE, err);
    close(fd);
    if (st != ISW_OK) {
        journal_free(j);
        return st;
    }
    j->fd = open(path, O_WRONLY | O_APPEND | O_CLOEXEC);
    if (j->fd < 0) {
        st = isw_err_set(err, ISW_ERR_IO, "%s: %s", path, strerror(errno));
        journal_free(j);
        return st;
    }
    *out = j;
    return ISW_OK;
}

isw_status isw_journal_read_id(const char *path, isw_journal_id *id, isw_err *err)
{
    int fd = open(path, O_RDONLY | O_CLOEXEC);
    if (fd < 0) return isw_err_set(err, ISW_ERR_IO, "%s: %s", path, strerror(errno));
    unsigned char h[ISW_JOURNAL_HEADER_BYTES];
    size_t got = 0;
    while (got < sizeof h) {
        ssize_t r = read(fd, h + got, sizeof h - got);
        if (r < 0 && errno == EINTR) continue;
        if (r <= 0) break;
        got += (size_t)r;
    }
    close(fd);
    return header_decode(h, got, path, id, err);
}

/* Where a record starts and how many came before it, for the messages. */
typedef struct rec_pos {
    const char *path;
    uint64_t off;
    size_t n;
} rec_pos;

/* Check the fixed header of the record at pos (its first 24 bytes, in rec) against the sweep:
 * magic, item in range, the item's value count. *item and *nvals from the header. */
static isw_status check_header(const unsigned char *rec, const rec_pos *pos, const isw_sweep *sw,
                               uint64_t *item, uint64_t *nvals, isw_err *err)
{
    uint32_t magic;
    memcpy(&magic, rec, 4);
    memcpy(item, rec + 8, 8);
    memcpy(nvals, rec + 16, 8);
    unsigned long long off = (unsigned long long)pos->off;
    if (magic != RMAGIC)
        return isw_err_set(err, ISW_ERR_PARSE, "%s: byte %llu (record %zu): bad record magic",
                           pos->path, off, pos->n + 1);
    if (*item >= sw->nitems)
        return isw_err_set(err, ISW_ERR_PARSE,
                           "%s: byte %llu (record %zu): item %llu out of range (%zu items)",
                           pos->path, off, pos->n + 1, (unsigned long long)*item, sw->nitems);
    size_t want = isw_sweep_item_nvals(sw, (size_t)*item);
    if (*nvals != want)
        return isw_err_set(err, ISW_ERR_PARSE,
                           "%s: byte %llu (record %zu): item %llu has %llu values, expected %zu",
                           pos->path, off, pos->n + 1, (unsigned long long)*item,
                           (unsigned long long)*nvals, want);
    return ISW_OK;
}

/* Read the record at pos (left bytes remain in the file) into rec and check it. Sets *rlen to
 * its length, or to 0 when it is a torn tail (cut short, or the very last record with a bad
 * checksum: a write the crash interrupted), which is not an error. */
static isw_status read_record(FILE *fp, const rec_pos *pos, uint64_t left, const isw_sweep *sw,
                              unsigned char *rec, uint64_t *item, size_t *rlen, isw_err *err)
{
    *rlen = 0;
    if (left < 24) return ISW_OK; /* the fixed record header is cut: a torn tail */
    if (fread(rec, 1, 24, fp) != 24)
        return isw_err_set(err, ISW_ERR_IO, "%s: byte %llu: read failed", pos->path,
                           (unsigned long long)pos->off);
    uint64_t nvals;
    isw_status st = check_header(rec, pos, sw, item, &nvals, err);
    if (st != ISW_OK) return st;
    size_t len = REC_FIXED + 8 * (size_t)nvals;
    if (left < len) return ISW_OK; /* cut inside the values: a torn tail */
    if (fread(rec + 24, 1, len - 24, fp) != len - 24)
        return isw_err_set(err, ISW_ERR_IO, "%s: byte %llu: read failed", pos->path,
                           (unsigned long long)pos->off);
    uint64_t h, want = XXH3_64bits(rec, len - 8);
    memcpy(&h, rec + len - 8, 8);
    if (h != want) {
        if (left == len) return ISW_OK; /* the very last record: torn */
        return isw_err_set(err, ISW_ERR_PARSE,
                           "%s: byte %llu (record %zu, item %llu): checksum mismatch "
                           "(corrupt journal; --force starts over)",
                           pos->path, (unsigned long long)pos->off, pos->n + 1,
                           (unsigned long long)*item);
    }
    *rlen = len;
    return ISW_OK;
}

/* Apply the values of a checked record (rec, nvals of item) to the tally t. */
static isw_status apply_record(isw_tally *t, const isw_sweep *sw, uint64_t item,
                               const unsigned char *rec, size_t nvals, isw_err *err)
{
    double *vals = isw_alloc(8 * nvals + 8);
    if (!vals) return isw_err_set(err, ISW_ERR_NOMEM, "journal: out of memory");
    memcpy(vals, rec + 24, 8 * nvals); /* alignment: copy out */
    isw_status st = isw_tally_apply(t, sw, (size_t)item, vals, NULL, err);
    isw_free(vals);
    return st;
}

/* Read the records of an open journal (positioned after the header), applying each to t when
 * t is not NULL. Fills scan; a torn tail is reported in scan->torn_bytes, not as an error. */
static isw_status scan_records(FILE *fp, const char *path, uint64_t size, const isw_sweep *sw,
                               isw_tally *t, isw_journal_scan *scan, isw_err *err)
{
    isw_status st = ISW_OK;
    size_t maxrec = REC_FIXED + 8 * isw_sweep_max_item_nvals(sw);
    unsigned char *rec = isw_alloc(maxrec);
    uint8_t *seen = isw_calloc(sw->nitems ? sw->nitems : 1, 1);
    if (!rec || !seen) {
        st = isw_err_set(err, ISW_ERR_NOMEM, "journal: out of memory");
        goto out;
    }
    rec_pos pos = {path, ISW_JOURNAL_HEADER_BYTES, 0};
    for (;;) {
        uint64_t left = size - pos.off, item;
        if (left == 0) break;
        size_t rlen;
        st = read_record(fp, &pos, left, sw, rec, &item, &rlen, err);
        if (st != ISW_OK) goto out;
        if (rlen == 0) {
            scan->torn_bytes = left;
            break;
        }
        if (seen[item]) {
            st = isw_err_set(err, ISW_ERR_PARSE,
                             "%s: byte %llu (record %zu): item %llu appears twice", path,
                             (unsigned long long)pos.off, pos.n + 1, (unsigned long long)item);
            goto out;
        }
        seen[item] = 1;
        if (t) {
            st = apply_record(t, sw, item, rec, (rlen - REC_FIXED) / 8, err);
            if (st != ISW_OK) goto out;
        }
        scan->records++;
        scan->analyses += isw_sweep_item_analyses(sw, (size_t)item);
        pos.off += rlen;
        pos.n++;
    }
    scan->bytes = pos.off;
out:
    isw_free(rec);
    isw_free(seen);
    return st;
}

static isw_status open_scan(const char *path, const isw_journal_id *id, const isw_sweep *sw,
                            isw_tally *t, isw_journal_scan *scan, isw_err *err)
{
    memset(scan, 0, sizeof *scan);
    FILE *fp = fopen(path, "rb");
    if (!fp) return isw_err_set(err, ISW_ERR_IO, "%s: %s", path, strerror(errno));
    struct stat sb;
    isw_status st = ISW_OK;
    unsigned char h[ISW_JOURNAL_HEADER_BYTES];
    isw_journal_id have;
    if (fstat(fileno(fp), &sb) != 0) {
        st = isw_err_set(err, ISW_ERR_IO, "%s: %s", path, strerror(errno));
        goto out;
    }
    size_t got = fread(h, 1, sizeof h, fp);
    st = header_decode(h, got, path, &have, err);
    if (st == ISW_OK) st = id_compare(path, &have, id, err);
    if (st == ISW_OK) st = scan_records(fp, path, (uint64_t)sb.st_size, sw, t, scan, err);
out:
    fclose(fp);
    return st;
}

isw_status isw_journal_verify(const char *path, const isw_journal_id *id, const isw_sweep *sw,
                              isw_journal_scan *scan, isw_err *err)
{
    isw_journal_scan s;
    isw_status st = open_scan(path, id, sw, NULL, &s, err);
    if (scan) *scan = s;
    return st;
}

isw_status isw_journal_resume(const char *path, const isw_journal_id *id, const isw_sweep *sw,
                              isw_tally *t, double interval_s, isw_journal **out,
                              isw_journal_scan *scan, isw_err *err)
{
    *out = NULL;
    ISW_ASSERT(t && t->items_done == 0);
    isw_journal_scan s;
    isw_status st = open_scan(path, id, sw, t, &s, err);
    if (scan) *scan = s;
    if (st != ISW_OK) return st;
    isw_journal *j = journal_new(path, sw, interval_s);
    if (!j) return isw_err_set(err, ISW_ERR_NOMEM, "journal: out of memory");
    j->fd = open(path, O_WRONLY | O_APPEND | O_CLOEXEC);
    if (j->fd < 0) {
        st = isw_err_set(err, ISW_ERR_IO, "%s: %s", path, strerror(errno));
        journal_free(j);
        return st;
    }
    /* Cut a torn tail away before appending, so new records follow whole ones. */
    if (s.torn_bytes && (ftruncate(j->fd, (off_t)s.bytes) != 0 || fsync(j->fd) != 0)) {
        st = isw_err_set(err, ISW_ERR_IO, "%s: dropping the torn tail: %s", path, strerror(errno));
        journal_free(j);
        return st;
    }
    j->items_synced = s.records;
    *out = j;
    return ISW_OK;
}

/* Write the pending batch and fsync it. */
static isw_status flush_batch(isw_journal *j, isw_err *err)
{
    if (j->broken) return isw_err_set(err, ISW_ERR_IO, "%s: the journal failed earlier", j->path);
    if (j->len == 0) return ISW_OK;
    isw_status lst = isw_lock_check(j->lock, err);
    if (lst != ISW_OK) {
        j->broken = 1; /* the output is another run's now */
        return lst;
    }
    isw_faults_point("batch-before-write");
    int rc;
    if (isw_faults_armed()) {
        /* Two halves, so a kill can land between them (a torn record). */
        size_t half = j->len / 2;
        rc = write_all(j->fd, j->buf, half);
        if (rc == 0) {
            isw_faults_point("batch-mid-write");
            isw_faults_pause();
            rc = write_all(j->fd, j->buf + half, j->len - half);
        }
    } else {
        rc = write_all(j->fd, j->buf, j->len);
    }
    if (rc == 0) {
        isw_faults_point("batch-before-fsync");
        isw_faults_pause();
        rc = fdatasync(j->fd);
    }
    if (rc != 0) {
        int e = errno;
        j->broken = 1;
        return isw_err_set(err, ISW_ERR_IO, "%s: writing the journal: %s%s", j->path, strerror(e),
                           e == ENOSPC || e == EFBIG || e == EDQUOT
                               ? " (disk full or file size limit: free space and rerun the "
                                 "same command to continue)"
                               : "");
    }
    isw_faults_point("batch-after-fsync");
    j->bytes_written += j->len;
    j->items_synced += j->pending_items;
    j->syncs++;
    j->len = 0;
    j->pending_items = 0;
    if (j->items_synced == j->sw->nitems) isw_faults_point("journal-complete");
    return ISW_OK;
}

static isw_status append(isw_journal *j, size_t item, const double *vals, isw_err *err);

isw_status isw_journal_append(isw_journal *j, size_t item, const double *vals, isw_err *err)
{
    if (j->broken) return isw_err_set(err, ISW_ERR_IO, "%s: the journal failed earlier", j->path);
    double t0 = isw_now_s();
    isw_status st = append(j, item, vals, err);
    j->busy_s += isw_now_s() - t0;
    return st;
}

static isw_status append(isw_journal *j, size_t item, const double *vals, isw_err *err)
{
    if (item >= j->sw->nitems)
        return isw_err_set(err, ISW_ERR_RANGE, "journal: item %zu out of range", item);
    size_t nvals = isw_sweep_item_nvals(j->sw, item);
    size_t rlen = REC_FIXED + 8 * nvals;
    if (j->len + rlen > j->cap) {
        size_t cap = j->cap ? 2 * j->cap : 65536;
        while (cap < j->len + rlen)
            cap *= 2;
        unsigned char *nb = isw_realloc(j->buf, cap);
        if (!nb) return isw_err_set(err, ISW_ERR_NOMEM, "journal: out of memory");
        j->buf = nb;
        j->cap = cap;
    }
    unsigned char *p = j->buf + j->len;
    uint32_t magic = RMAGIC, zero = 0;
    uint64_t it = item, nv = nvals;
    memcpy(p, &magic, 4);
    memcpy(p + 4, &zero, 4);
    memcpy(p + 8, &it, 8);
    memcpy(p + 16, &nv, 8);
    memcpy(p + 24, vals, 8 * nvals);
    uint64_t h = XXH3_64bits(p, rlen - 8);
    memcpy(p + rlen - 8, &h, 8);
    double now = isw_now_s();
    if (j->pending_items == 0) j->oldest_s = now;
    j->len += rlen;
    j->pending_items++;
    /* Due at half the interval: items arrive at least every task_s (about 1 s), so nothing
     * finished waits longer than the interval before it is on disk. */
    if (now - j->oldest_s >= 0.5 * j->interval_s || j->len >= MAX_PENDING)
        return flush_batch(j, err);
    return ISW_OK;
}

void isw_journal_set_lock(isw_journal *j, isw_lock *lk)
{
    j->lock = lk;
}

isw_status isw_journal_sync(isw_journal *j, isw_err *err)
{
    double t0 = isw_now_s();
    isw_status st = flush_batch(j, err);
    j->busy_s += isw_now_s() - t0;
    return st;
}

void isw_journal_stats(const isw_journal *j, uint64_t *bytes, double *busy_s)
{
    *bytes = j->bytes_written;
    *busy_s = j->busy_s;
}

size_t isw_journal_items_synced(const isw_journal *j)
{
    return j->items_synced;
}

size_t isw_journal_syncs(const isw_journal *j)
{
    return j->syncs;
}

isw_status isw_journal_close(isw_journal *j, isw_err *err)
{
    if (!j) return ISW_OK;
    isw_status st = j->broken ? ISW_OK : flush_batch(j, err);
    journal_free(j);
    return st;
}

isw_status isw_journal_remove(const char *path, isw_err *err)
{
    if (unlink(path) != 0 && errno != ENOENT)
        return isw_err_set(err, ISW_ERR_IO, "%s: %s", path, strerror(errno));
    isw_afile_sync_dir(path);
    return ISW_OK;
}
