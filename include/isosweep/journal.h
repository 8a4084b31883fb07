/* journal.h - the resume journal of a sweep run: an append-only file next to the
 * cube (OUT.h5.journal) holding every finished work item's result block exactly as the
 * engine's sink received it, so replaying it into a fresh tally gives the same counts and
 * peaks bit for bit.
 *
 * Format (native byte order; the header's endian mark refuses a foreign one), version 1:
 *
 *   header, 104 bytes:
 *     char     magic[8]        "ISWJRNL\0"
 *     uint32   version         1
 *     uint32   endian          0x01020304
 *     uint64   job_hash        isw_job_hash (the job's effective content)
 *     uint64   records_hash    isw_journal_records_hash (each record's content hash + scale)
 *     uint64   sweep_hash      isw_sweep_hash (every input of every analysis, and the
 *                              kernel's revision, ISW_KERNEL_REVISION)
 *     uint64   ncases, nrecords, nlevels, nitems, cases_per_item, nvals (per analysis),
 *              keep_peaks
 *     uint64   checksum        XXH3-64 of the 96 bytes before it
 *   then one record per finished item, 32 + 8 nvals bytes:
 *     uint32   magic           0x52575349 ("ISWR")
 *     uint32   zero
 *     uint64   item            < nitems, each item at most once
 *     uint64   nvals           isw_sweep_item_nvals(item)
 *     double   vals[nvals]     the item's result block (sweep.h), bit for bit
 *     uint64   checksum        XXH3-64 of the record's bytes before it
 *
 * Records are buffered and written in batches (write, then fsync): a batch goes out once its
 * oldest record is interval_s / 2 old (or 64 MiB are pending), and at isw_journal_sync, so a
 * kill -9 loses at most about interval_s of finished work. Earlier bytes are never rewritten.
 * A new journal is written as PATH.tmp (header, fsync) and renamed, so PATH always has a
 * whole header.
 *
 * Reading back: a short last record, or a bad checksum on a record that ends exactly at the
 * end of the file, is a torn tail (a batch cut by a crash): it is dropped and truncated away
 * before appending. Anything else (bad header, bad checksum or bad record header before the
 * last record, an item out of range, an item twice) is ISW_ERR_PARSE naming the byte offset
 * and the record number. Only rank 0 uses this (plain POSIX I/O, no MPI, no HDF5). */
#ifndef ISOSWEEP_JOURNAL_H
#define ISOSWEEP_JOURNAL_H

#include <stddef.h>
#include <stdint.h>

#include "isosweep/status.h"
#include "isosweep/sweep.h"

#define ISW_JOURNAL_VERSION 1
#define ISW_JOURNAL_HEADER_BYTES 104

/* What a journal belongs to: a resumed run must match it field by field. */
typedef struct isw_journal_id {
    uint64_t job_hash, records_hash, sweep_hash;
    uint64_t ncases, nrecords, nlevels, nitems, cases_per_item, nvals, keep_peaks;
} isw_journal_id;

/* The id of sw run from a job with the given hashes. */
isw_journal_id isw_journal_id_make(const isw_sweep *sw, uint64_t job_hash, uint64_t records_hash);

/* XXH3-64 over (content hash, scale factor bits) of every record, in order. scale may be NULL
 * (all 1). */
uint64_t isw_journal_records_hash(const uint64_t *record_hash, const double *scale, size_t n);

typedef struct isw_journal isw_journal;

/* What reading an existing journal found. */
typedef struct isw_journal_scan {
    size_t records;      /* whole, valid records replayed */
    size_t analyses;     /* their analyses */
    uint64_t bytes;      /* header + those records: where appending continues */
    uint64_t torn_bytes; /* a torn tail dropped (0: none) */
} isw_journal_scan;

/* Start a new journal at path for id (an old one at path is replaced; PATH.tmp is used on
 * the way). interval_s is the job's checkpoint_interval_s (0: every batch is written at
 * once). Errors: ISW_ERR_IO (with the path and errno text), ISW_ERR_NOMEM. */
isw_status isw_journal_create(const char *path, const isw_journal_id *id, const isw_sweep *sw,
                              double interval_s, isw_journal **out, isw_err *err);

/* Read only the header of the journal at path into *id. ISW_ERR_IO (cannot open),
 * ISW_ERR_PARSE (short, bad magic, version, byte order or checksum). */
isw_status isw_journal_read_id(const char *path, isw_journal_id *id, isw_err *err);

/* Open the journal at path to continue it: check its header against id (ISW_ERR_STALE with
 * the field that differs), replay every record into t (a fresh tally of sw: t->item_done is
 * then the scheduler's skip map), drop a torn tail (truncate, fsync) and open for
 * appending. scan may be NULL. Errors: ISW_ERR_STALE, ISW_ERR_PARSE (corruption: "path: byte
 * B (record N): what"), ISW_ERR_IO, ISW_ERR_NOMEM. Nothing is changed on disk on error. */
isw_status isw_journal_resume(const char *path, const isw_journal_id *id, const isw_sweep *sw,
                              isw_tally *t, double interval_s, isw_journal **out,
                              isw_journal_scan *scan, isw_err *err);

/* Verify a journal without a tally (tests, tools): the same checks as resume, nothing
 * written. */
isw_status isw_journal_verify(const char *path, const isw_journal_id *id, const isw_sweep *sw,
                              isw_journal_scan *scan, isw_err *err);

/* Queue one finished item (vals: isw_sweep_item_nvals(item) doubles, copied); writes and
 * fsyncs the pending batch when it is due. After a failed write the journal refuses further
 * appends (the file keeps what it had, plus at most a torn tail). ISW_ERR_IO, ISW_ERR_NOMEM,
 * ISW_ERR_RANGE (item out of range). */
isw_status isw_journal_append(isw_journal *j, size_t item, const double *vals, isw_err *err);

/* Check lk (lock.h) before every batch is written: a journal whose run lost its output writes
 * nothing more (ISW_ERR_LOCKED). NULL: no check. */
struct isw_lock;
void isw_journal_set_lock(isw_journal *j, struct isw_lock *lk);

/* Write and fsync everything pending. */
isw_status isw_journal_sync(isw_journal *j, isw_err *err);

/* Items written and fsync'd so far (by this process and replayed), and batches fsync'd. */
size_t isw_journal_items_synced(const isw_journal *j);
size_t isw_journal_syncs(const isw_journal *j);
/* Bytes of records written by this process, and the wall time spent in append and sync (the
 * journal's cost to the run: the sink runs on rank 0's scheduling thread). */
void isw_journal_stats(const isw_journal *j, uint64_t *bytes, double *busy_s);

/* Sync (unless the journal failed before) and close; NULL-safe. Returns the sync's status. */
isw_status isw_journal_close(isw_journal *j, isw_err *err);

/* Remove the journal at path and fsync its directory (ENOENT is fine). ISW_ERR_IO. */
isw_status isw_journal_remove(const char *path, isw_err *err);

#endif
