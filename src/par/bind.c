/* bind.c - hwloc placement: threads per rank from the cores the rank may use, one thread per
 * core, pinned inside a parallel region (libgomp keeps its thread pool, so the pinning holds for
 * every later region of the same size). */
#include "isosweep/bind.h"

#include <hwloc.h>
#include <omp.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

static int runtime_binds(void)
{
    const char *pb = getenv("OMP_PROC_BIND");
    return pb && *pb && strcasecmp(pb, "false") != 0;
}

/* Append text to a bounded buffer, truncating quietly (the text is informative only). */
static void append(char *buf, size_t cap, const char *text)
{
    size_t len = strlen(buf);
    if (len + 1 < cap) snprintf(buf + len, cap - len, "%s", text);
}

/* The node in one line: "1 package, 2 cores, 2 PUs". */
static void describe_node(hwloc_topology_t topo, char *buf, size_t cap)
{
    int npkg = hwloc_get_nbobjs_by_type(topo, HWLOC_OBJ_PACKAGE);
    int ncore = hwloc_get_nbobjs_by_type(topo, HWLOC_OBJ_CORE);
    int npu = hwloc_get_nbobjs_by_type(topo, HWLOC_OBJ_PU);
    snprintf(buf, cap, "%d package%s, %d core%s, %d PU%s", npkg, npkg == 1 ? "" : "s", ncore,
             ncore == 1 ? "" : "s", npu, npu == 1 ? "" : "s");
}

/* This rank's share of its cpuset set: its units (cores, or PUs when it is bound to part of a
 * core) into mine, their type into *unit; returns how many. Ranks sharing one unrestricted node
 * split its cores; an explicit launcher binding (a cpuset smaller than the node) is already a
 * split and is kept. */
static int rank_share(hwloc_topology_t topo, hwloc_const_bitmap_t set, int nlocal, int local_rank,
                      hwloc_bitmap_t mine, hwloc_obj_type_t *unit)
{
    int nin = hwloc_get_nbobjs_inside_cpuset_by_type(topo, set, HWLOC_OBJ_CORE);
    *unit = HWLOC_OBJ_CORE;
    if (nin < 1) { /* bound to part of a core (one hyperthread): use PUs */
        *unit = HWLOC_OBJ_PU;
        nin = hwloc_get_nbobjs_inside_cpuset_by_type(topo, set, HWLOC_OBJ_PU);
    }
    if (nin < 1) nin = 1;
    int first = 0, count = nin;
    int whole = hwloc_bitmap_isequal(set, hwloc_topology_get_allowed_cpuset(topo));
    if (whole && nlocal > 1) {
        if (nlocal <= nin) {
            first = local_rank * nin / nlocal;
            count = (local_rank + 1) * nin / nlocal - first;
        } else {
            first = local_rank % nin; /* oversubscribed: ranks take turns on the cores */
            count = 1;
        }
    }
    hwloc_bitmap_zero(mine);
    for (int i = 0; i < count; i++) {
        hwloc_obj_t o =
            hwloc_get_obj_inside_cpuset_by_type(topo, set, *unit, (unsigned)(first + i));
        if (o) hwloc_bitmap_or(mine, mine, o->cpuset);
    }
    return count;
}

/* With OMP_PROC_BIND the runtime has already pinned this (initial) thread to its first place,
 * so the process binding looks like one core: the OpenMP place list is what this rank may use.
 * Replaces mine by the places' processors and returns their number (0: no places). */
static int runtime_places(hwloc_bitmap_t mine)
{
    int nplaces = omp_get_num_places();
    if (nplaces <= 0) return 0;
    hwloc_bitmap_zero(mine);
    for (int p = 0; p < nplaces; p++) {
        int n = omp_get_place_num_procs(p);
        int *ids = n > 0 ? isw_alloc((size_t)n * sizeof *ids) : NULL;
        if (!ids) continue;
        omp_get_place_proc_ids(p, ids);
        for (int k = 0; k < n; k++)
            hwloc_bitmap_set(mine, (unsigned)ids[k]);
        isw_free(ids);
    }
    return nplaces;
}

/* The thread count: --threads N, else OMP_NUM_THREADS, else one per unit of the rank (count);
 * *why names the source for the binding text. */
static int choose_threads(int threads_req, int count, const char **why)
{
    if (threads_req > 0) {
        *why = "--threads";
        return threads_req;
    }
    if (getenv("OMP_NUM_THREADS") && *getenv("OMP_NUM_THREADS")) {
        *why = "OMP_NUM_THREADS";
        return omp_get_max_threads();
    }
    *why = "cpuset";
    return count;
}

/* Inside one parallel region of threads threads: pin thread t to unit t % count of mine (when
 * we pin and the runtime does not), and record the PU each of the first nwhere threads runs on
 * in where[t] (-1: unknown). The region must be the size later regions use, so the runtime's
 * thread pool keeps the pinning. */
static void pin_threads(hwloc_topology_t topo, hwloc_const_bitmap_t mine, hwloc_obj_type_t unit,
                        int count, int threads, int pin, int rt, int *where, int nwhere)
{
    for (int i = 0; i < nwhere; i++)
        where[i] = -1;
#pragma omp parallel num_threads(threads)
    {
        int t = omp_get_thread_num();
        hwloc_bitmap_t cur = hwloc_bitmap_alloc();
        if (cur) {
            if (!rt && pin) {
                hwloc_obj_t o =
                    hwloc_get_obj_inside_cpuset_by_type(topo, mine, unit, (unsigned)(t % count));
                if (o) hwloc_set_cpubind(topo, o->cpuset, HWLOC_CPUBIND_THREAD);
            }
            if (t < nwhere && hwloc_get_last_cpu_location(topo, cur, HWLOC_CPUBIND_THREAD) == 0)
                where[t] = hwloc_bitmap_first(cur);
            if (t < nwhere && (pin || rt) &&
                hwloc_get_cpubind(topo, cur, HWLOC_CPUBIND_THREAD) == 0 &&
                hwloc_bitmap_weight(cur) == 1)
                where[t] = hwloc_bitmap_first(cur);
            hwloc_bitmap_free(cur);
        }
    }
}

/* Append each thread's core and PU (where[i], from pin_threads) and how it is pinned to
 * out->binding. */
static void describe_threads(hwloc_topology_t topo, const int *where, int nthr, isw_binding *out)
{
    for (int i = 0; i < nthr; i++) {
        hwloc_obj_t pu =
            where[i] >= 0 ? hwloc_get_pu_obj_by_os_index(topo, (unsigned)where[i]) : NULL;
        hwloc_obj_t core = pu ? hwloc_get_ancestor_obj_by_type(topo, HWLOC_OBJ_CORE, pu) : NULL;
        char one[64];
        if (core)
            snprintf(one, sizeof one, " t%d core %u (PU %d)%s", i, core->logical_index, where[i],
                     i + 1 < nthr ? "," : "");
        else
            snprintf(one, sizeof one, " t%d ?%s", i, i + 1 < nthr ? "," : "");
        append(out->binding, sizeof out->binding, one);
    }
    append(out->binding, sizeof out->binding,
           out->bound == 1   ? " [pinned]"
           : out->bound == 2 ? " [OMP_PROC_BIND]"
                             : " [not pinned]");
}

isw_status isw_bind_setup(int threads_req, int nlocal, int local_rank, int pin, isw_binding *out,
                          isw_err *err)
{
    memset(out, 0, sizeof *out);
    if (threads_req < 0)
        return isw_err_set(err, ISW_ERR_RANGE, "--threads %d must be >= 1", threads_req);
    hwloc_topology_t topo;
    if (hwloc_topology_init(&topo) != 0)
        return isw_err_set(err, ISW_ERR_IO, "hwloc: cannot initialise the topology");
    if (hwloc_topology_load(topo) != 0) {
        hwloc_topology_destroy(topo);
        return isw_err_set(err, ISW_ERR_IO, "hwloc: cannot read the topology");
    }
    describe_node(topo, out->topology, sizeof out->topology);

    hwloc_bitmap_t set = hwloc_bitmap_alloc();
    hwloc_bitmap_t mine = hwloc_bitmap_alloc();
    isw_status st = ISW_OK;
    if (!set || !mine) {
        st = isw_err_set(err, ISW_ERR_NOMEM, "hwloc: out of memory");
        goto done;
    }
    if (hwloc_get_cpubind(topo, set, HWLOC_CPUBIND_PROCESS) != 0)
        hwloc_bitmap_copy(set, hwloc_topology_get_allowed_cpuset(topo));
    hwloc_bitmap_and(set, set, hwloc_topology_get_allowed_cpuset(topo));
    hwloc_obj_type_t unit;
    int count = rank_share(topo, set, nlocal, local_rank, mine, &unit);
    int rt = runtime_binds();
    if (rt) {
        int nplaces = runtime_places(mine);
        if (nplaces > 0) count = nplaces;
    }
    out->cores = count;

    const char *why;
    int threads = choose_threads(threads_req, count, &why);
    omp_set_num_threads(threads);
    out->threads = threads;
    char *list = NULL;
    hwloc_bitmap_list_asprintf(&list, mine);
    snprintf(out->binding, sizeof out->binding, "cpuset %s, %d thread%s (%s):", list ? list : "?",
             threads, threads == 1 ? "" : "s", why);
    free(list);

    out->bound = rt ? 2 : (pin ? 1 : 0);
    int where[64];
    int nthr = threads < 64 ? threads : 64;
    pin_threads(topo, mine, unit, count, threads, pin, rt, where, nthr);
    describe_threads(topo, where, nthr, out);
done:
    hwloc_bitmap_free(set);
    hwloc_bitmap_free(mine);
    hwloc_topology_destroy(topo);
    return st;
}
