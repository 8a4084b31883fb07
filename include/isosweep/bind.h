/* bind.h - thread count and placement of one rank from the hardware topology (hwloc): how many
 * OpenMP threads this rank runs and which core each thread runs on, and the text the output
 * file records about it. Call once, after isw_par_init and before the first parallel region. */
#ifndef ISOSWEEP_BIND_H
#define ISOSWEEP_BIND_H

#include "isosweep/status.h"

typedef struct isw_binding {
    int threads;        /* OpenMP threads this rank runs (omp_set_num_threads was called) */
    int cores;          /* cores this rank may use (its share of the node when ranks share
                           an unrestricted cpuset) */
    int bound;          /* 1: threads pinned by us; 2: by the OpenMP runtime (OMP_PROC_BIND);
                           0: not pinned */
    char topology[128]; /* the node: "1 package, 2 cores, 2 PUs" */
    char binding[512];  /* this rank: "cpuset 0-1, 2 threads (cpuset): t0 core 0 (PU 0), ..." */
} isw_binding;

/* Choose and apply this rank's threads and placement.
 * threads_req > 0 is an explicit --threads N; 0 means OMP_NUM_THREADS when set, else the
 * cores this rank may use. nlocal and local_rank (isw_par_local) split an unrestricted node
 * between the ranks on it; a launcher's binding (mpiexec --bind-to core, srun) is respected
 * as it is. pin = 0 records the placement without pinning. With OMP_PROC_BIND set (not
 * "false") the OpenMP runtime pins: the rank's cores are its OpenMP places, taken as they are
 * (the launcher must give each rank its own, e.g. srun --cpus-per-task), and this only
 * records. Errors: ISW_ERR_IO when hwloc cannot
 * read the topology, ISW_ERR_RANGE for threads_req < 0. Not thread-safe (call from main). */
isw_status isw_bind_setup(int threads_req, int nlocal, int local_rank, int pin, isw_binding *out,
                          isw_err *err);

#endif
