/* test_sched.c - the scheduler with a fake task, under mpiexec -n 2 (also runs alone): every
 * item reaches the sink exactly once, both ranks compute, the cube equals a serial one, a
 * worker's error arrives as "rank 1: ...", a stop drains and reports ISW_ERR_INTERRUPTED, and
 * a resume over the skipped items completes the same cube. */
#include <string.h>
#include <time.h>

#include "check.h"
#include "fake_item.h"
#include "isosweep/sched.h"
#include "isosweep/sweep.h"

static isw_iso cases[37];
static double levels[10];

typedef struct fake {
    const isw_sweep *sw;
    long fail_item; /* an item whose task fails on rank 1, or -1 */
    double spin_s;  /* busy time per item */
} fake;

static void spin(double s)
{
    struct timespec t0, t1;
    clock_gettime(CLOCK_MONOTONIC, &t0);
    do
        clock_gettime(CLOCK_MONOTONIC, &t1);
    while ((double)(t1.tv_sec - t0.tv_sec) + 1e-9 * (double)(t1.tv_nsec - t0.tv_nsec) < s);
}

static isw_status fake_task(const isw_task *t, double *vals, void *user, isw_err *err)
{
    fake *f = user;
    for (size_t i = 0; i < t->nitems; i++) {
        size_t item = t->item0 + i;
        if ((long)item == f->fail_item && isw_par_rank() == 1)
            return isw_err_set(err, ISW_ERR_NUMERIC, "item %zu went non-finite", item);
        vals = fake_item(f->sw, item, vals);
        spin(f->spin_s);
    }
    return ISW_OK;
}

typedef struct collect {
    isw_tally *t;
    const isw_sweep *sw;
    size_t by_rank[2];
    size_t calls;
    size_t stop_after; /* set *stop after this many items (0: never) */
    volatile sig_atomic_t *stop;
    size_t abort_after; /* sink fails after this many (0: never) */
    int flushed;
} collect;

static int on_item(void *user, size_t item, const double *vals, int rank, isw_err *err)
{
    collect *c = user;
    int applied = 0;
    c->calls++;
    if (c->abort_after && c->calls == c->abort_after) {
        isw_err_set(err, ISW_ERR_IO, "journal: disk full");
        return -1;
    }
    if (isw_tally_apply(c->t, c->sw, item, vals, &applied, err) != ISW_OK || !applied)
        return -1; /* a duplicate delivery is a scheduler bug */
    c->by_rank[rank > 0]++;
    if (c->stop_after && c->calls == c->stop_after) *c->stop = 1;
    return 0;
}

static int on_flush(void *user, isw_err *err)
{
    (void)err;
    ((collect *)user)->flushed++;
    return 0;
}

static int same_cube(const isw_tally *a, const isw_tally *b)
{
    size_t n = a->ncases * a->nlevels;
    return memcmp(a->counts, b->counts, n * ISW_NMEASURES * ISW_NDS * sizeof *a->counts) == 0 &&
           memcmp(a->failed, b->failed, n * sizeof *a->failed) == 0;
}

int main(int argc, char **argv)
{
    isw_err err;
    if (isw_par_init(&argc, &argv, &err) != ISW_OK) {
        fprintf(stderr, "%s\n", err.msg);
        return 1;
    }
    int rank = isw_par_rank(), n = isw_par_size();
    for (int c = 0; c < 37; c++)
        cases[c] = isw_iso_default();
    for (int l = 0; l < 10; l++)
        levels[l] = 0.1 * (l + 1);
    isw_sweep_def d;
    memset(&d, 0, sizeof d);
    d.cases = cases;
    d.ncases = 37;
    d.levels_g = levels;
    d.nlevels = 10;
    d.nrecords = 6;
    d.g_mps2 = 9.81;
    d.cases_per_item = 2;
    isw_sweep_default_ds(d.ds);
    isw_sweep sw;
    CHECK(isw_sweep_init(&sw, &d, &err) == ISW_OK);
    CHECK(sw.nitems == 19 * 6);
    CHECK(isw_par_check_hash(isw_sweep_hash(&sw), &err) == ISW_OK);
    CHECK(isw_par_check_hash((uint64_t)rank, &err) == (n > 1 ? ISW_ERR_STALE : ISW_OK));

    /* Guided chunks shrink to 1. */
    CHECK(isw_sched_chunk(1000, 2, 0) == 250 && isw_sched_chunk(3, 2, 0) == 1);
    CHECK(isw_sched_chunk(1000, 2, 16) == 16 && isw_sched_chunk(0, 4, 0) == 1);

    fake f = {&sw, -1, 2e-4};
    /* Reference: the serial back-end, on every rank, without MPI traffic. */
    collect ref = {0};
    ref.sw = &sw;
    CHECK(isw_tally_create(&sw, &ref.t, &err) == ISW_OK);
    isw_sink rsink = {on_item, on_flush, &ref};
    CHECK(isw_sched_run_serial(&sw, fake_task, &f, &rsink, NULL, NULL, &err) == ISW_OK);
    CHECK(ref.t->items_done == sw.nitems && ref.flushed == 1);

    /* 1. A full run. */
    collect c1 = {0};
    c1.sw = &sw;
    CHECK(isw_tally_create(&sw, &c1.t, &err) == ISW_OK);
    isw_sink s1 = {on_item, on_flush, &c1};
    isw_sched_stats stats;
    isw_status st = isw_sched_run(&sw, fake_task, &f, &s1, NULL, &stats, &err);
    CHECK(st == ISW_OK);
    if (st != ISW_OK) fprintf(stderr, "rank %d: %s\n", rank, err.msg);
    if (rank == 0) {
        CHECK(c1.t->items_done == sw.nitems && c1.calls == sw.nitems && c1.flushed == 1);
        CHECK(same_cube(c1.t, ref.t));
        CHECK(stats.items_master + stats.items_workers == sw.nitems);
        CHECK(stats.items_master > 0);
        if (n > 1) CHECK(stats.items_workers > 0 && c1.by_rank[1] == stats.items_workers);
        fprintf(stderr, "run: %zu tasks, %zu items on rank 0, %zu on workers, %.3f s\n",
                stats.tasks, stats.items_master, stats.items_workers, stats.wall_s);
    } else {
        CHECK(c1.calls == 0); /* the sink lives on rank 0 only */
    }

    /* 2. A worker's error reaches rank 0 with its rank. */
    if (n > 1) {
        fake fe = {&sw, 60, 2e-4};
        collect c2 = {0};
        c2.sw = &sw;
        CHECK(isw_tally_create(&sw, &c2.t, &err) == ISW_OK);
        isw_sink s2 = {on_item, on_flush, &c2};
        isw_sched_opts o = isw_sched_opts_default();
        o.master_computes = -1; /* so that item 60 is certainly computed by rank 1 */
        st = isw_sched_run(&sw, fake_task, &fe, &s2, &o, NULL, &err);
        CHECK(st == ISW_ERR_NUMERIC);
        if (rank == 0) CHECK_STR_CONTAINS(err.msg, "rank 1: item 60 went non-finite");
        isw_tally_free(c2.t);
    }

    /* 3. Stop after 20 items: drained, flushed, interrupted; resume completes the cube. */
    volatile sig_atomic_t stop = 0;
    collect c3 = {0};
    c3.sw = &sw;
    c3.stop = &stop;
    c3.stop_after = 20;
    CHECK(isw_tally_create(&sw, &c3.t, &err) == ISW_OK);
    isw_sink s3 = {on_item, on_flush, &c3};
    isw_sched_opts o3 = isw_sched_opts_default();
    o3.stop = &stop;
    o3.task_s = 1e-3; /* small tasks, so that a stop leaves work undone */
    st = isw_sched_run(&sw, fake_task, &f, &s3, &o3, NULL, &err);
    if (rank == 0) {
        CHECK(st == ISW_ERR_INTERRUPTED);
        CHECK(c3.flushed == 1);
        CHECK(c3.t->items_done >= 20 && c3.t->items_done < sw.nitems);
        fprintf(stderr, "stop: %zu items done when stopped after 20\n", c3.t->items_done);
    }
    /* Resume: skip what is done (rank 0 knows; tell the others). */
    uint8_t *skip = calloc(sw.nitems, 1);
    if (rank == 0) memcpy(skip, c3.t->item_done, sw.nitems);
    /* Every rank needs the same skip map; the scheduler only reads it on rank 0 but the
     * chunk cap is computed everywhere, so passing rank 0's map suffices. */
    stop = 0;
    c3.stop_after = 0;
    o3.skip = skip;
    st = isw_sched_run(&sw, fake_task, &f, &s3, &o3, NULL, &err);
    CHECK(st == ISW_OK);
    if (rank == 0) {
        CHECK(c3.t->items_done == sw.nitems);
        CHECK(same_cube(c3.t, ref.t));
    }
    free(skip);

    /* 4. The sink fails (a full disk): the run stops with the sink's error. */
    collect c4 = {0};
    c4.sw = &sw;
    c4.abort_after = 5;
    CHECK(isw_tally_create(&sw, &c4.t, &err) == ISW_OK);
    isw_sink s4 = {on_item, on_flush, &c4};
    st = isw_sched_run(&sw, fake_task, &f, &s4, NULL, NULL, &err);
    if (rank == 0) {
        CHECK(st == ISW_ERR_IO);
        CHECK_STR_CONTAINS(err.msg, "disk full");
        CHECK(c4.calls == 5);
    }

    /* 5. Agreement: rank n-1 fails locally, everyone learns it. */
    isw_err_clear(&err);
    isw_status mine = ISW_OK;
    if (rank == n - 1) mine = isw_err_set(&err, ISW_ERR_PARSE, "job.job:3: bad key");
    st = isw_par_agree(mine, &err);
    CHECK(st == ISW_ERR_PARSE);
    if (rank == 0 && n > 1) CHECK_STR_CONTAINS(err.msg, "rank 1: job.job:3: bad key");
    char *all = NULL;
    CHECK(isw_par_gather_text(rank ? "worker" : "master", &all, &err) == ISW_OK);
    if (rank == 0) {
        CHECK_STR_CONTAINS(all, "rank 0: master");
        if (n > 1) CHECK_STR_CONTAINS(all, "rank 1: worker");
    }
    isw_free(all);

    isw_tally_free(ref.t);
    isw_tally_free(c1.t);
    isw_tally_free(c3.t);
    isw_tally_free(c4.t);
    int rc = check_report(rank ? "sched (worker)" : "sched");
    isw_par_finalize();
    return rc;
}
