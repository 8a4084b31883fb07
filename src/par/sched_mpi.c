/* sched_mpi.c - MPI master-worker dynamic self-scheduling, and the process-wide MPI runtime.
 * The only file that includes <mpi.h>. Rank 0 hands out guided chunks of items (fixed-size task
 * messages), keeps two tasks queued at every worker so that a worker's next task is already
 * there when it finishes one, and computes single items itself between polls, so that two
 * ranks on two cores keep both busy. Workers return each task as one contiguous block of
 * doubles: [item0, nitems, values...]. Every task gets exactly one reply: a result block or an
 * error message. Built without MPI (no <mpi.h> on the include path), everything here falls
 * back to one rank. */
#include <limits.h>
#include <stdio.h>
#include <string.h>

#include "sched_impl.h"

#if defined(__has_include)
#if __has_include(<mpi.h>)
#define ISW_HAVE_MPI 1
#endif
#endif

isw_status isw_sched_run(const isw_sweep *sw, isw_task_fn fn, void *user, const isw_sink *sink,
                         const isw_sched_opts *opts, isw_sched_stats *stats, isw_err *err)
{
    if (isw_par_size() > 1) return isw_sched_run_mpi(sw, fn, user, sink, opts, stats, err);
    return isw_sched_run_serial(sw, fn, user, sink, opts, stats, err);
}

#ifdef ISW_HAVE_MPI
#include <mpi.h>

/* Every message tag of the project. */
enum isw_tag {
    ISW_TAG_TASK = 101,   /* master -> worker: uint64 {item0, nitems}; nitems 0 = stop */
    ISW_TAG_RESULT = 102, /* worker -> master: double {item0, nitems, values...} */
    ISW_TAG_ERROR = 103,  /* worker -> master: struct errmsg (text empty: skipped task) */
    ISW_TAG_AGREE = 104   /* failing rank -> rank 0: its error text (isw_par_agree) */
};

typedef struct errmsg {
    int32_t code;
    char text[sizeof(((isw_err *)0)->msg)];
} errmsg;

static int we_initialised;

static int mpi_running(void)
{
    int init = 0, fin = 0;
    MPI_Initialized(&init);
    MPI_Finalized(&fin);
    return init && !fin;
}

isw_status isw_par_init(int *argc, char ***argv, isw_err *err)
{
    if (mpi_running()) return ISW_OK;
    int provided = 0;
    if (MPI_Init_thread(argc, argv, MPI_THREAD_FUNNELED, &provided) != MPI_SUCCESS)
        return isw_err_set(err, ISW_ERR_MPI, "MPI_Init_thread failed");
    we_initialised = 1;
    /* Errors come back as codes, so that the library can report them instead of dying. */
    MPI_Comm_set_errhandler(MPI_COMM_WORLD, MPI_ERRORS_RETURN);
    return ISW_OK;
}

void isw_par_finalize(void)
{
    if (we_initialised && mpi_running()) MPI_Finalize();
    we_initialised = 0;
}

int isw_par_rank(void)
{
    int r = 0;
    if (mpi_running()) MPI_Comm_rank(MPI_COMM_WORLD, &r);
    return r;
}

int isw_par_size(void)
{
    int n = 1;
    if (mpi_running()) MPI_Comm_size(MPI_COMM_WORLD, &n);
    return n;
}

void isw_par_local(int *nlocal, int *local_rank)
{
    *nlocal = 1;
    *local_rank = 0;
    if (!mpi_running()) return;
    MPI_Comm node;
    if (MPI_Comm_split_type(MPI_COMM_WORLD, MPI_COMM_TYPE_SHARED, 0, MPI_INFO_NULL, &node) !=
        MPI_SUCCESS)
        return;
    MPI_Comm_size(node, nlocal);
    MPI_Comm_rank(node, local_rank);
    MPI_Comm_free(&node);
}

isw_status isw_par_agree(isw_status st, isw_err *err)
{
    if (isw_par_size() == 1) return st;
    int me = isw_par_rank();
    int mine = st != ISW_OK ? me : INT_MAX, first = INT_MAX;
    if (MPI_Allreduce(&mine, &first, 1, MPI_INT, MPI_MIN, MPI_COMM_WORLD) != MPI_SUCCESS)
        return isw_err_set(err, ISW_ERR_MPI, "MPI_Allreduce failed");
    if (first == INT_MAX) return ISW_OK;
    int code = (int)st;
    MPI_Bcast(&code, 1, MPI_INT, first, MPI_COMM_WORLD);
    if (first != 0) {
        char text[sizeof err->msg];
        if (me == first) {
            snprintf(text, sizeof text, "%s", err ? err->msg : "");
            MPI_Send(text, (int)sizeof text, MPI_CHAR, 0, ISW_TAG_AGREE, MPI_COMM_WORLD);
        } else if (me == 0) {
            MPI_Recv(text, (int)sizeof text, MPI_CHAR, first, ISW_TAG_AGREE, MPI_COMM_WORLD,
                     MPI_STATUS_IGNORE);
            text[sizeof text - 1] = '\0';
            isw_err_set(err, (isw_status)code, "rank %d: %s", first, text);
        }
    }
    if (me != 0 && me != first) isw_err_set(err, (isw_status)code, "rank %d failed", first);
    return (isw_status)code;
}

isw_status isw_par_check_hash(uint64_t h, isw_err *err)
{
    if (isw_par_size() == 1) return ISW_OK;
    unsigned long long v = h, lo = 0, hi = 0;
    if (MPI_Allreduce(&v, &lo, 1, MPI_UNSIGNED_LONG_LONG, MPI_MIN, MPI_COMM_WORLD) != MPI_SUCCESS ||
        MPI_Allreduce(&v, &hi, 1, MPI_UNSIGNED_LONG_LONG, MPI_MAX, MPI_COMM_WORLD) != MPI_SUCCESS)
        return isw_err_set(err, ISW_ERR_MPI, "MPI_Allreduce failed");
    if (lo != hi)
        return isw_err_set(err, ISW_ERR_STALE,
                           "ranks loaded different inputs (input hashes %016llx .. %016llx): "
                           "are the job and records the same on every node?",
                           lo, hi);
    return ISW_OK;
}

isw_status isw_par_gather_text(const char *mine, char **all, isw_err *err)
{
    *all = NULL;
    int n = isw_par_size(), me = isw_par_rank();
    int len = (int)strlen(mine) + 1;
    int *lens = NULL, *offs = NULL;
    char *buf = NULL;
    isw_status st = ISW_OK;
    if (me == 0) {
        lens = isw_calloc((size_t)n, sizeof *lens);
        offs = isw_calloc((size_t)n, sizeof *offs);
    }
    /* Everyone takes part even when rank 0 ran out of memory, so no rank hangs. */
    if (MPI_Gather(&len, 1, MPI_INT, lens ? lens : &len, 1, MPI_INT, 0, MPI_COMM_WORLD) !=
        MPI_SUCCESS)
        st = isw_err_set(err, ISW_ERR_MPI, "MPI_Gather failed");
    size_t total = 0;
    if (me == 0 && lens && offs && st == ISW_OK) {
        for (int i = 0; i < n; i++) {
            offs[i] = (int)total;
            total += (size_t)lens[i];
        }
        buf = isw_alloc(total);
    }
    char dummy = 0;
    if (MPI_Gatherv(mine, len, MPI_CHAR, buf ? buf : &dummy, lens, offs, MPI_CHAR, 0,
                    MPI_COMM_WORLD) != MPI_SUCCESS &&
        st == ISW_OK)
        st = isw_err_set(err, ISW_ERR_MPI, "MPI_Gatherv failed");
    if (me == 0 && st == ISW_OK) {
        char *out = buf ? isw_alloc(total + (size_t)n * 16) : NULL;
        if (!out) {
            st = isw_err_set(err, ISW_ERR_NOMEM, "gather: out of memory");
        } else {
            size_t pos = 0;
            for (int i = 0; i < n; i++)
                pos += (size_t)sprintf(out + pos, "%srank %d: %s", i ? "\n" : "", i, buf + offs[i]);
            *all = out;
        }
    }
    isw_free(lens);
    isw_free(offs);
    isw_free(buf);
    return st;
}

double isw_par_max(double x)
{
    double y = x;
    if (isw_par_size() > 1) MPI_Allreduce(&x, &y, 1, MPI_DOUBLE, MPI_MAX, MPI_COMM_WORLD);
    return y;
}

double isw_par_sum(double x)
{
    double y = x;
    if (isw_par_size() > 1) MPI_Allreduce(&x, &y, 1, MPI_DOUBLE, MPI_SUM, MPI_COMM_WORLD);
    return y;
}

#define MPI_OK(call) ((call) == MPI_SUCCESS)

typedef struct master {
    const isw_sweep *sw;
    const isw_sink *sink;
    isw_sched_opts o;
    isw_cursor cur;
    int nranks;
    int *outstanding; /* tasks queued at each worker */
    int total_out;
    int stopping;    /* no more dispatch: a signal, an error or the sink's abort */
    int interrupted; /* the stop flag caused it */
    int sink_dead;
    isw_status st; /* first failure */
    double *rbuf;
    size_t rcap;   /* doubles in rbuf */
    double item_s; /* rank 0's time per item (running mean), 0 until measured */
    size_t timed;  /* items in that mean */
    isw_sched_stats s;
    isw_err *err;
} master;

static void check_stop(master *m)
{
    if (m->o.stop && *m->o.stop && !m->stopping) {
        m->stopping = 1;
        m->interrupted = 1;
    }
}

static void fail(master *m, isw_status st)
{
    if (m->st == ISW_OK) m->st = st;
    m->stopping = 1;
}

static void send_next(master *m, int w)
{
    check_stop(m);
    if (m->stopping) return;
    isw_task t;
    /* Guided, capped at about task_s of work once an item has been timed: a big first chunk
     * would hold results (progress, journal) back for a quarter of the run. */
    size_t cap = m->o.master_computes >= 0 ? 1 : 8;
    if (m->item_s > 0) {
        double c = (m->o.task_s > 0 ? m->o.task_s : 1.0) / m->item_s;
        cap = c < 1 ? 1 : c > (double)m->cur.max_chunk ? m->cur.max_chunk : (size_t)c;
    }
    if (!isw_cursor_take(&m->cur, isw_sched_chunk(m->cur.remaining, m->nranks, cap), &t)) return;
    uint64_t msg[2] = {t.item0, t.nitems};
    if (!MPI_OK(MPI_Send(msg, 2, MPI_UINT64_T, w, ISW_TAG_TASK, MPI_COMM_WORLD))) {
        fail(m, isw_err_set(m->err, ISW_ERR_MPI, "sending a task to rank %d failed", w));
        return;
    }
    m->outstanding[w]++;
    m->total_out++;
    m->s.tasks++;
}

static void handle(master *m, MPI_Status *ps)
{
    int src = ps->MPI_SOURCE;
    if (ps->MPI_TAG == ISW_TAG_RESULT) {
        int cnt = 0;
        MPI_Get_count(ps, MPI_DOUBLE, &cnt);
        if (cnt < 2 || (size_t)cnt > m->rcap) {
            fail(m,
                 isw_err_set(m->err, ISW_ERR_MPI, "rank %d sent a result of %d values", src, cnt));
            /* Still take it off the wire, into a scratch buffer, or the worker blocks. */
            double *tmp = isw_alloc((size_t)(cnt > 0 ? cnt : 1) * sizeof *tmp);
            MPI_Recv(tmp ? tmp : m->rbuf, tmp ? cnt : 0, MPI_DOUBLE, src, ISW_TAG_RESULT,
                     MPI_COMM_WORLD, MPI_STATUS_IGNORE);
            isw_free(tmp);
            m->outstanding[src]--;
            m->total_out--;
            return;
        }
        if (!MPI_OK(MPI_Recv(m->rbuf, cnt, MPI_DOUBLE, src, ISW_TAG_RESULT, MPI_COMM_WORLD,
                             MPI_STATUS_IGNORE))) {
            fail(m, isw_err_set(m->err, ISW_ERR_MPI, "receiving from rank %d failed", src));
            m->outstanding[src]--;
            m->total_out--;
            return;
        }
        m->outstanding[src]--;
        m->total_out--;
        isw_task t = {(size_t)m->rbuf[0], (size_t)m->rbuf[1]};
        if (t.item0 + t.nitems > m->sw->nitems ||
            (size_t)cnt != 2 + isw_sweep_range_nvals(m->sw, t.item0, t.nitems)) {
            fail(m, isw_err_set(m->err, ISW_ERR_MPI, "rank %d sent a malformed result", src));
            return;
        }
        m->s.items_workers += t.nitems;
        if (!m->sink_dead && m->st == ISW_OK &&
            isw_sink_task(m->sink, m->sw, &t, m->rbuf + 2, src, m->err) < 0) {
            m->sink_dead = 1;
            fail(m, m->err->code != ISW_OK ? m->err->code
                                           : isw_err_set(m->err, ISW_ERR_IO, "sink failed"));
        }
        send_next(m, src);
        return;
    }
    if (ps->MPI_TAG == ISW_TAG_ERROR) {
        errmsg e;
        MPI_Recv(&e, (int)sizeof e, MPI_BYTE, src, ISW_TAG_ERROR, MPI_COMM_WORLD,
                 MPI_STATUS_IGNORE);
        e.text[sizeof e.text - 1] = '\0';
        m->outstanding[src]--;
        m->total_out--;
        if (e.text[0] && m->st == ISW_OK)
            fail(m, isw_err_set(m->err, (isw_status)e.code, "rank %d: %s", src, e.text));
        m->stopping = 1;
        return;
    }
    /* A tag nobody sends here: take it off the wire and fail loudly. */
    char junk[64];
    MPI_Recv(junk, 0, MPI_BYTE, src, ps->MPI_TAG, MPI_COMM_WORLD, MPI_STATUS_IGNORE);
    fail(m, isw_err_set(m->err, ISW_ERR_MPI, "unexpected message tag %d from rank %d", ps->MPI_TAG,
                        src));
}

/* Serve every waiting message: a worker's next task matters more than ours. Blocks for one
 * while rank 0 has nothing to compute itself (computes = 0, or no work left to take). */
static void serve_workers(master *m, int computes)
{
    while (m->total_out > 0) {
        int can_compute = computes && !m->stopping && m->cur.remaining > 0;
        MPI_Status ps;
        int flag = 1;
        int rc = can_compute ? MPI_Iprobe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &flag, &ps)
                             : MPI_Probe(MPI_ANY_SOURCE, MPI_ANY_TAG, MPI_COMM_WORLD, &ps);
        if (!MPI_OK(rc)) {
            fail(m, isw_err_set(m->err, ISW_ERR_MPI, "MPI_Probe failed"));
            m->total_out = 0; /* cannot talk to the workers any more */
            return;
        }
        if (!flag) return;
        handle(m, &ps);
    }
}

/* Rank 0 takes one item itself and computes it into own (timed, for the chunk cap of
 * send_next), passing the result to the sink. */
static void compute_one(master *m, isw_task_fn fn, void *user, double *own)
{
    isw_task t;
    if (!isw_cursor_take(&m->cur, 1, &t)) return;
    isw_err e = {ISW_OK, ""};
    m->s.tasks++;
    double ts = isw_now_s();
    isw_status fs = fn(&t, own, user, &e);
    double took = isw_now_s() - ts;
    m->s.busy_s += took;
    m->timed++;
    m->item_s += (took - m->item_s) / (double)(m->timed < 16 ? m->timed : 16);
    if (fs != ISW_OK) {
        fail(m, isw_err_set(m->err, e.code, "rank 0: %s", e.msg));
        return;
    }
    m->s.items_master += t.nitems;
    if (!m->sink_dead && isw_sink_task(m->sink, m->sw, &t, own, 0, m->err) < 0) {
        m->sink_dead = 1;
        fail(m, m->err->code != ISW_OK ? m->err->code
                                       : isw_err_set(m->err, ISW_ERR_IO, "sink failed"));
    }
}

/* The end of a run: the stop message to every worker, the sink's flush, and the status of a
 * run a signal cut short. */
static void finish(master *m)
{
    uint64_t stopmsg[2] = {0, 0};
    for (int w = 1; w < m->nranks; w++)
        if (!MPI_OK(MPI_Send(stopmsg, 2, MPI_UINT64_T, w, ISW_TAG_TASK, MPI_COMM_WORLD)))
            fail(m, isw_err_set(m->err, ISW_ERR_MPI, "stopping rank %d failed", w));
    const isw_sink *sink = m->sink;
    if (sink && sink->flush) {
        isw_err ferr = {ISW_OK, ""};
        if (sink->flush(sink->user, &ferr) < 0 && m->st == ISW_OK)
            fail(m,
                 isw_err_set(m->err, ferr.code != ISW_OK ? ferr.code : ISW_ERR_IO, "%s", ferr.msg));
    }
    if (m->st == ISW_OK && m->interrupted && m->cur.remaining > 0)
        m->st = isw_err_set(m->err, ISW_ERR_INTERRUPTED, "stopped by a signal with %zu items left",
                            m->cur.remaining);
}

static isw_status run_master(const isw_sweep *sw, isw_task_fn fn, void *user, const isw_sink *sink,
                             const isw_sched_opts *o, int nranks, isw_sched_stats *stats,
                             isw_err *err)
{
    master m;
    memset(&m, 0, sizeof m);
    m.sw = sw;
    m.sink = sink;
    m.o = *o;
    m.nranks = nranks;
    m.err = err;
    double t0 = isw_now_s();
    isw_cursor_init(&m.cur, sw, o);
    size_t maxitem = isw_sweep_max_item_nvals(sw);
    m.rcap = 2 + m.cur.max_chunk * maxitem;
    m.rbuf = isw_alloc(m.rcap * sizeof *m.rbuf);
    double *own = isw_alloc(maxitem * sizeof *own);
    m.outstanding = isw_calloc((size_t)nranks, sizeof *m.outstanding);
    if (!m.rbuf || !own || !m.outstanding)
        fail(&m, isw_err_set(err, ISW_ERR_NOMEM, "scheduler: out of memory"));
    int depth = o->queue_depth > 0 ? o->queue_depth : 2;
    int computes = o->master_computes >= 0;
    for (int d = 0; d < depth; d++)
        for (int w = 1; w < nranks; w++)
            send_next(&m, w);
    for (;;) {
        check_stop(&m);
        serve_workers(&m, computes);
        check_stop(&m);
        int can_compute = computes && !m.stopping && m.cur.remaining > 0;
        if (!can_compute && m.total_out == 0) break;
        if (can_compute) compute_one(&m, fn, user, own);
    }
    finish(&m);
    isw_free(m.rbuf);
    isw_free(own);
    isw_free(m.outstanding);
    m.s.wall_s = isw_now_s() - t0;
    if (stats) *stats = m.s;
    return m.st;
}

static isw_status run_worker(const isw_sweep *sw, isw_task_fn fn, void *user,
                             const isw_sched_opts *o, isw_sched_stats *stats, isw_err *err)
{
    double t0 = isw_now_s(), busy = 0;
    isw_cursor cur; /* only for the chunk cap, computed the same way as on the master */
    isw_cursor_init(&cur, sw, o);
    size_t cap = 2 + cur.max_chunk * isw_sweep_max_item_nvals(sw);
    double *buf[2] = {isw_alloc(cap * sizeof(double)), isw_alloc(cap * sizeof(double))};
    MPI_Request req[2] = {MPI_REQUEST_NULL, MPI_REQUEST_NULL};
    isw_status mine = ISW_OK;
    if (!buf[0] || !buf[1]) mine = isw_err_set(err, ISW_ERR_NOMEM, "scheduler: out of memory");
    int k = 0;
    for (;;) {
        uint64_t msg[2];
        if (!MPI_OK(MPI_Recv(msg, 2, MPI_UINT64_T, 0, ISW_TAG_TASK, MPI_COMM_WORLD,
                             MPI_STATUS_IGNORE))) {
            mine = isw_err_set(err, ISW_ERR_MPI, "receiving a task failed");
            break;
        }
        if (msg[1] == 0) break;
        isw_task t = {(size_t)msg[0], (size_t)msg[1]};
        errmsg e;
        memset(&e, 0, sizeof e);
        if (mine == ISW_OK && (t.item0 + t.nitems > sw->nitems || t.nitems > cur.max_chunk))
            mine = isw_err_set(err, ISW_ERR_MPI, "malformed task [%zu, +%zu)", t.item0, t.nitems);
        else if (mine == ISW_OK) {
            MPI_Wait(&req[k], MPI_STATUS_IGNORE); /* this buffer's previous send is done */
            double ts = isw_now_s();
            mine = fn(&t, buf[k] + 2, user, err);
            busy += isw_now_s() - ts;
            if (mine == ISW_OK) {
                buf[k][0] = (double)t.item0;
                buf[k][1] = (double)t.nitems;
                int n = (int)(2 + isw_sweep_range_nvals(sw, t.item0, t.nitems));
                if (!MPI_OK(MPI_Isend(buf[k], n, MPI_DOUBLE, 0, ISW_TAG_RESULT, MPI_COMM_WORLD,
                                      &req[k])))
                    mine = isw_err_set(err, ISW_ERR_MPI, "sending a result failed");
                else {
                    k ^= 1;
                    continue;
                }
            }
            e.code = (int32_t)mine;
            snprintf(e.text, sizeof e.text, "%s",
                     err && err->msg[0] ? err->msg : isw_strerror(mine));
        }
        /* After a failure every further task is answered as skipped (empty text). */
        MPI_Send(&e, (int)sizeof e, MPI_BYTE, 0, ISW_TAG_ERROR, MPI_COMM_WORLD);
    }
    MPI_Waitall(2, req, MPI_STATUSES_IGNORE);
    isw_free(buf[0]);
    isw_free(buf[1]);
    if (stats) {
        stats->busy_s = busy;
        stats->wall_s = isw_now_s() - t0;
    }
    return mine;
}

isw_status isw_sched_run_mpi(const isw_sweep *sw, isw_task_fn fn, void *user, const isw_sink *sink,
                             const isw_sched_opts *opts, isw_sched_stats *stats, isw_err *err)
{
    isw_err local;
    if (!err) err = &local;
    isw_err_clear(err);
    isw_sched_opts o = opts ? *opts : isw_sched_opts_default();
    int n = isw_par_size();
    if (n == 1) return isw_sched_run_serial(sw, fn, user, sink, &o, stats, err);
    if (stats) memset(stats, 0, sizeof *stats);
    if (isw_par_rank() == 0) return run_master(sw, fn, user, sink, &o, n, stats, err);
    return run_worker(sw, fn, user, &o, stats, err);
}

#else /* no MPI: one rank */

isw_status isw_par_init(int *argc, char ***argv, isw_err *err)
{
    (void)argc;
    (void)argv;
    (void)err;
    return ISW_OK;
}
void isw_par_finalize(void) {}
int isw_par_rank(void)
{
    return 0;
}
int isw_par_size(void)
{
    return 1;
}
void isw_par_local(int *nlocal, int *local_rank)
{
    *nlocal = 1;
    *local_rank = 0;
}
isw_status isw_par_agree(isw_status st, isw_err *err)
{
    (void)err;
    return st;
}
isw_status isw_par_check_hash(uint64_t h, isw_err *err)
{
    (void)h;
    (void)err;
    return ISW_OK;
}
isw_status isw_par_gather_text(const char *mine, char **all, isw_err *err)
{
    size_t n = strlen(mine) + 16;
    *all = isw_alloc(n);
    if (!*all) return isw_err_set(err, ISW_ERR_NOMEM, "gather: out of memory");
    snprintf(*all, n, "rank 0: %s", mine);
    return ISW_OK;
}
double isw_par_max(double x)
{
    return x;
}
double isw_par_sum(double x)
{
    return x;
}
isw_status isw_sched_run_mpi(const isw_sweep *sw, isw_task_fn fn, void *user, const isw_sink *sink,
                             const isw_sched_opts *opts, isw_sched_stats *stats, isw_err *err)
{
    return isw_sched_run_serial(sw, fn, user, sink, opts, stats, err);
}
#endif
