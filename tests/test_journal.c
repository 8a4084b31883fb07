/* test_journal.c - the resume journal (journal.h) on a fake sweep: items written in a shuffled
 * order and replayed give the same tally bit for bit; a torn tail is dropped and appending
 * continues after it; corruption in the middle, a duplicate item, an item out of range and a
 * damaged header are refused with their byte offset; another job or sweep shape is
 * ISW_ERR_STALE. */
#include <stdint.h>
#include <stdio.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>

#include "check.h"
#include "isosweep/journal.h"
#include "isosweep/sweep.h"

static isw_iso cases[13];
static double levels[5];

/* Deterministic fake results of an item: finite measures, some above the damage states, and
 * flags 0/2 (unsettled), so counts and peaks both depend on every value. */
static void fake_vals(const isw_sweep *sw, size_t item, double *v)
{
    size_t n = isw_sweep_item_analyses(sw, item);
    uint64_t s = item * 0x9e3779b97f4a7c15ull + 1;
    for (size_t a = 0; a < n; a++) {
        for (int m = 0; m < 3; m++) {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            double u = (double)(s >> 11) / 9007199254740992.0;
            v[a * ISW_SWEEP_NVALS + (size_t)m] = m == 2 ? (u - 0.5) * 0.2 : u * (m ? 0.4 : 12.0);
        }
        v[a * ISW_SWEEP_NVALS + ISW_V_FLAGS] = (s & 7) == 0 ? 2.0 : 0.0;
    }
}

static long file_size(const char *p)
{
    struct stat sb;
    return stat(p, &sb) == 0 ? (long)sb.st_size : -1;
}

static void flip_byte(const char *p, long off)
{
    FILE *f = fopen(p, "r+b");
    if (!f) return;
    fseek(f, off, SEEK_SET);
    int c = fgetc(f);
    fseek(f, off, SEEK_SET);
    fputc(c ^ 0x04, f);
    fclose(f);
}

static void copy_file(const char *from, const char *to, long nbytes)
{
    FILE *a = fopen(from, "rb"), *b = fopen(to, "wb");
    char buf[4096];
    size_t n;
    long left = nbytes < 0 ? 1L << 40 : nbytes;
    while (a && b && left > 0 && (n = fread(buf, 1, sizeof buf, a)) > 0) {
        size_t w = (long)n > left ? (size_t)left : n;
        fwrite(buf, 1, w, b);
        left -= (long)w;
    }
    if (a) fclose(a);
    if (b) fclose(b);
}

static int tallies_equal(const isw_tally *a, const isw_tally *b, const isw_sweep *sw)
{
    size_t nc = sw->def.ncases * sw->def.nlevels * ISW_NMEASURES * ISW_NDS;
    size_t np = sw->def.ncases * sw->def.nrecords * sw->def.nlevels * ISW_NMEASURES;
    return a->items_done == b->items_done && a->analyses_done == b->analyses_done &&
           memcmp(a->counts, b->counts, nc * sizeof *a->counts) == 0 &&
           memcmp(a->unsettled, b->unsettled,
                  sw->def.ncases * sw->def.nlevels * sizeof *a->unsettled) == 0 &&
           memcmp(a->peaks, b->peaks, np * sizeof *a->peaks) == 0 &&
           memcmp(a->item_done, b->item_done, sw->nitems) == 0;
}

int main(void)
{
    isw_err err = {ISW_OK, ""};
    for (int c = 0; c < 13; c++)
        cases[c] = isw_iso_default();
    for (int l = 0; l < 5; l++)
        levels[l] = 0.2 * (l + 1);
    isw_sweep_def d;
    memset(&d, 0, sizeof d);
    d.cases = cases;
    d.ncases = 13;
    d.levels_g = levels;
    d.nlevels = 5;
    d.nrecords = 3;
    d.g_mps2 = 9.81;
    d.cases_per_item = 4; /* the last block has 1 case: records of two sizes */
    d.keep_peaks = 1;
    isw_sweep_default_ds(d.ds);
    isw_sweep sw;
    CHECK(isw_sweep_init(&sw, &d, &err) == ISW_OK);
    CHECK(sw.nitems == 12);

    char dir[] = "/tmp/isw_journal_XXXXXX";
    CHECK(mkdtemp(dir) != NULL);
    char path[256], copy[256];
    snprintf(path, sizeof path, "%s/j", dir);
    snprintf(copy, sizeof copy, "%s/c", dir);
    uint64_t rh[3] = {11, 22, 33};
    double sc[3] = {1.5, 2.5, 3.5};
    isw_journal_id id = isw_journal_id_make(&sw, 0x1234, isw_journal_records_hash(rh, sc, 3));

    /* Reference: every item applied straight to a tally. */
    double v[4 * 5 * ISW_SWEEP_NVALS];
    isw_tally *ref = NULL;
    CHECK(isw_tally_create(&sw, &ref, &err) == ISW_OK);
    for (size_t i = 0; i < sw.nitems; i++) {
        fake_vals(&sw, i, v);
        CHECK(isw_tally_apply(ref, &sw, i, v, NULL, &err) == ISW_OK);
    }

    /* Write 8 items out of order with a sync in the middle, then close. */
    static const size_t order[12] = {5, 0, 11, 3, 7, 1, 10, 2, 9, 4, 6, 8};
    isw_journal *j = NULL;
    CHECK(isw_journal_create(path, &id, &sw, 3600, &j, &err) == ISW_OK);
    CHECK(file_size(path) == ISW_JOURNAL_HEADER_BYTES);
    for (size_t k = 0; k < 8 && j; k++) {
        fake_vals(&sw, order[k], v);
        CHECK(isw_journal_append(j, order[k], v, &err) == ISW_OK);
        if (k == 3) {
            CHECK(isw_journal_items_synced(j) == 0); /* interval not due: still buffered */
            CHECK(isw_journal_sync(j, &err) == ISW_OK);
            CHECK(isw_journal_items_synced(j) == 4);
        }
    }
    CHECK(isw_journal_append(j, 99, v, &err) == ISW_ERR_RANGE);
    CHECK(isw_journal_close(j, &err) == ISW_OK);
    long full = file_size(path);
    isw_journal_scan scan;
    CHECK(isw_journal_verify(path, &id, &sw, &scan, &err) == ISW_OK);
    CHECK(scan.records == 8 && scan.torn_bytes == 0 && (long)scan.bytes == full);
    copy_file(path, copy, -1);

    /* Torn tail: cut the last record; resume drops it, appends the rest, and the replayed
     * tally equals the reference bit for bit. */
    CHECK(truncate(path, full - 9) == 0);
    isw_tally *t = NULL;
    CHECK(isw_tally_create(&sw, &t, &err) == ISW_OK);
    j = NULL;
    CHECK(isw_journal_resume(path, &id, &sw, t, 0, &j, &scan, &err) == ISW_OK);
    CHECK(scan.records == 7 && scan.torn_bytes > 0);
    CHECK(file_size(path) == (long)scan.bytes);
    CHECK(t->items_done == 7);
    for (size_t i = 0; i < sw.nitems && j; i++) {
        if (t->item_done[i]) continue;
        fake_vals(&sw, i, v);
        CHECK(isw_tally_apply(t, &sw, i, v, NULL, &err) == ISW_OK);
        CHECK(isw_journal_append(j, i, v, &err) == ISW_OK); /* interval 0: written at once */
    }
    CHECK(j && isw_journal_items_synced(j) == 12 && isw_journal_syncs(j) == 5);
    CHECK(isw_journal_close(j, &err) == ISW_OK);
    CHECK(tallies_equal(t, ref, &sw));
    isw_tally_free(t);
    t = NULL;
    CHECK(isw_tally_create(&sw, &t, &err) == ISW_OK);
    j = NULL;
    CHECK(isw_journal_resume(path, &id, &sw, t, 0, &j, &scan, &err) == ISW_OK);
    CHECK(scan.records == 12 && scan.torn_bytes == 0);
    CHECK(tallies_equal(t, ref, &sw));
    CHECK(isw_journal_close(j, &err) == ISW_OK);
    isw_tally_free(t);

    /* A bad checksum on the very last record is a torn tail too. */
    copy_file(copy, path, -1);
    flip_byte(path, full - 30);
    CHECK(isw_journal_verify(path, &id, &sw, &scan, &err) == ISW_OK);
    CHECK(scan.records == 7 && scan.torn_bytes > 0);

    /* Middle corruption: refused with its offset and record number; the file is left as is. */
    copy_file(copy, path, -1);
    flip_byte(path, ISW_JOURNAL_HEADER_BYTES + 40);
    CHECK(isw_tally_create(&sw, &t, &err) == ISW_OK);
    j = NULL;
    CHECK(isw_journal_resume(path, &id, &sw, t, 0, &j, &scan, &err) == ISW_ERR_PARSE);
    CHECK_STR_CONTAINS(err.msg, "byte 104 (record 1, item 5): checksum mismatch");
    CHECK(j == NULL && file_size(path) == full);
    isw_tally_free(t);

    /* Item out of range (its most significant byte). */
    copy_file(copy, path, -1);
    flip_byte(path, ISW_JOURNAL_HEADER_BYTES + 15);
    CHECK(isw_journal_verify(path, &id, &sw, &scan, &err) == ISW_ERR_PARSE);
    CHECK_STR_CONTAINS(err.msg, "(record 1): item");
    CHECK_STR_CONTAINS(err.msg, "out of range");

    /* A duplicate item: the first record again at the end. */
    copy_file(copy, path, -1);
    {
        FILE *a = fopen(copy, "rb"), *b = fopen(path, "ab");
        size_t rlen = 32 + 8 * isw_sweep_item_nvals(&sw, 5);
        unsigned char rec[1024];
        CHECK(a && b && rlen <= sizeof rec);
        if (a && b && rlen <= sizeof rec) {
            fseek(a, ISW_JOURNAL_HEADER_BYTES, SEEK_SET);
            CHECK(fread(rec, 1, rlen, a) == rlen);
            fwrite(rec, 1, rlen, b);
        }
        if (a) fclose(a);
        if (b) fclose(b);
    }
    CHECK(isw_journal_verify(path, &id, &sw, &scan, &err) == ISW_ERR_PARSE);
    CHECK_STR_CONTAINS(err.msg, "(record 9): item 5 appears twice");

    /* Header damage and a cut header. */
    copy_file(copy, path, -1);
    flip_byte(path, 30);
    CHECK(isw_journal_verify(path, &id, &sw, &scan, &err) == ISW_ERR_PARSE);
    CHECK_STR_CONTAINS(err.msg, "header checksum mismatch");
    copy_file(copy, path, 60);
    CHECK(isw_journal_verify(path, &id, &sw, &scan, &err) == ISW_ERR_PARSE);
    CHECK_STR_CONTAINS(err.msg, "cut short");
    copy_file(copy, path, -1);
    flip_byte(path, 2);
    CHECK(isw_journal_read_id(path, &id, &err) == ISW_ERR_PARSE);
    CHECK_STR_CONTAINS(err.msg, "bad magic");

    /* Another job, other records, another shape: stale. */
    copy_file(copy, path, -1);
    isw_journal_id other = id;
    other.job_hash ^= 1;
    CHECK(isw_journal_verify(path, &other, &sw, &scan, &err) == ISW_ERR_STALE);
    CHECK_STR_CONTAINS(err.msg, "journal of another job");
    other = id;
    sc[1] = 2.5000001;
    other.records_hash = isw_journal_records_hash(rh, sc, 3);
    CHECK(other.records_hash != id.records_hash);
    CHECK(isw_journal_verify(path, &other, &sw, &scan, &err) == ISW_ERR_STALE);
    CHECK_STR_CONTAINS(err.msg, "records changed");
    other = id;
    other.nlevels = 6;
    CHECK(isw_journal_verify(path, &other, &sw, &scan, &err) == ISW_ERR_STALE);
    CHECK_STR_CONTAINS(err.msg, "another shape");
    /* Other inputs, or a journal of another kernel revision (its results differ): the sweep
     * hash covers both, and the message says so. */
    other = id;
    other.sweep_hash ^= 1;
    CHECK(isw_journal_verify(path, &other, &sw, &scan, &err) == ISW_ERR_STALE);
    CHECK_STR_CONTAINS(err.msg, "integrator's revision changed");
    {
        char rev[64];
        snprintf(rev, sizeof rev, "kernel revision is %d", ISW_KERNEL_REVISION);
        CHECK_STR_CONTAINS(err.msg, rev);
    }

    /* Remove: gone, and removing again is fine. */
    CHECK(isw_journal_remove(path, &err) == ISW_OK && file_size(path) < 0);
    CHECK(isw_journal_remove(path, &err) == ISW_OK);
    CHECK(isw_journal_create("/nonexistent-dir/j", &id, &sw, 1, &j, &err) == ISW_ERR_IO);
    CHECK_STR_CONTAINS(err.msg, "/nonexistent-dir/j.tmp");

    isw_tally_free(ref);
    unlink(copy);
    rmdir(dir);
    return check_report("journal");
}
