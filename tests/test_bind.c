/* test_bind.c - hwloc placement: the topology summary, threads from the cpuset or --threads,
 * ranks sharing an unrestricted node split its cores, and pinned threads report their core. */
#include <omp.h>
#include <stdlib.h>
#include <string.h>

#include "check.h"
#include "isosweep/bind.h"

int main(void)
{
    isw_binding b;
    isw_err err;
    CHECK(isw_bind_setup(-1, 1, 0, 1, &b, &err) == ISW_ERR_RANGE);
    CHECK(isw_bind_setup(3, 1, 0, 1, &b, &err) == ISW_OK);
    CHECK(b.threads == 3 && omp_get_max_threads() == 3);
    CHECK_STR_CONTAINS(b.topology, " core");
    CHECK_STR_CONTAINS(b.binding, "3 threads (--threads)");
    CHECK_STR_CONTAINS(b.binding, "t2 core");
    CHECK(b.cores >= 1);
    int all = b.cores;
    if (!getenv("OMP_NUM_THREADS")) {
        CHECK(isw_bind_setup(0, 1, 0, 1, &b, &err) == ISW_OK);
        CHECK(b.threads == all);
        CHECK_STR_CONTAINS(b.binding, "(cpuset)");
    }
    /* With OMP_PROC_BIND the runtime's places are taken as they are. */
    const char *pb = getenv("OMP_PROC_BIND");
    if (pb && *pb && strcmp(pb, "false") != 0) {
        CHECK_STR_CONTAINS(b.binding, "[OMP_PROC_BIND]");
        return check_report("bind");
    }
    /* Two ranks on this node: each gets its half (or a core each when oversubscribed). */
    CHECK(isw_bind_setup(0, 2, 1, 1, &b, &err) == ISW_OK);
    if (all >= 2)
        CHECK(b.cores == all - all / 2 || b.cores == all / 2);
    else
        CHECK(b.cores == 1);
    CHECK(isw_bind_setup(0, 8 * all, 8 * all - 1, 0, &b, &err) == ISW_OK);
    CHECK(b.cores == 1 && b.bound == 0);
    CHECK_STR_CONTAINS(b.binding, "[not pinned]");
    return check_report("bind");
}
