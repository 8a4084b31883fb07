/* lock.h - one writer per output: the run that owns OUT.h5 (and its journal) holds
 * OUT.h5.lock. Designed for shared file systems on which fcntl/flock locks may be missing,
 * local to one client or left behind by a dead node, so ownership rests on the lock file
 * itself and a lease:
 *
 *   - Taking it: the lock file is written complete under a private name and link()ed into
 *     place, which fails if a lock exists (atomic on local file systems and NFS). The file
 *     (512 bytes of text) records the holder: host, boot id, pid and its start tick, start
 *     time, the Slurm job and restart count, the lease length, a heartbeat count and a random
 *     token.
 *   - Holding it: a thread rewrites the heartbeat in place every lease/4 (pwrite, fdatasync:
 *     the file's mtime moves on the file server's clock). Before it writes, it checks that
 *     the path still leads to its own file with its own token. The holder counts itself the
 *     owner only until 3/4 of a lease after the start of its last good heartbeat;
 *     isw_lock_check (before every journal batch and before the cube's final link) fails after
 *     that, or once the path holds another token (the lock was lost), and the stop flag is set.
 *   - Judging a lock found in place (a holder is alive or dead):
 *       1. an earlier incarnation of the same Slurm job (same SLURM_JOB_ID, lower
 *          SLURM_RESTART_COUNT): stale, because Slurm only restarts a job once it has given up
 *          on the previous run (it may still run on a partitioned node): taken over at once;
 *       2. the same host (hostname and boot id): alive while it holds a flock on the file or
 *          its pid runs with the recorded start tick; else dead: taken over at once. The same
 *          hostname with another boot id: the host restarted, dead;
 *       3. another host: alive while its lease is fresh. The lease's age is the lock file's
 *          mtime against the mtime of a probe file this run writes next to it, both set by the
 *          file system (no agreement between the hosts' clocks is needed). Older than the
 *          holder's lease: dead, taken over at once. So a dead node's lock is taken over at
 *          most one lease (ISW_LOCK_LEASE_S, default 60 s) after its last heartbeat.
 *     A live holder: the acquisition fails at once with ISW_ERR_LOCKED naming it.
 *   - Taking over: under a short mutex (OUT.h5.lock.takeover, made with link()), the holder's
 *     token is read again, and the new lock is renamed over the old one. When the old holder
 *     may still run (cases 1 and 3), the files in the fence list (the journal) are first
 *     copied to a new inode and renamed into place, so that a stale writer's late appends go
 *     to its orphaned copy and never reach the live journal.
 *   - Losing it: a holder that finds another token, or cannot heartbeat before its lease ends,
 *     sets *stop (the run drains without writing: every write checks first) and, if the
 *     process still runs fail_stop_s later (a drain stuck on an unreachable rank), the thread
 *     ends the process with exit status 1 after a message on stderr.
 *
 * What remains: a holder checks and then writes; a takeover landing in the microseconds in
 * between is not excluded for the cube's final link (the journal is fenced). Rank 0 only. */
#ifndef ISOSWEEP_LOCK_H
#define ISOSWEEP_LOCK_H

#include <signal.h>
#include <stddef.h>

#include "isosweep/status.h"

#define ISW_LOCK_LEASE_DEFAULT_S 60.0

typedef struct isw_lock isw_lock;

typedef struct isw_lock_opts {
    double lease_s;              /* 0: ISW_LOCK_LEASE_S from the environment, else 60 */
    const char *const *fence;    /* NULL-terminated files to move to a new inode on a
                                  * takeover from a holder that may still run; NULL: none */
    volatile sig_atomic_t *stop; /* set to 1 when the lock is lost; NULL: none */
    double fail_stop_s;          /* after a loss, end the process this much later (0: never) */
} isw_lock_opts;

/* Take the lock of output out (OUT.lock). *note (when not NULL, n bytes) says how: empty for a
 * fresh lock, else whose lock was taken over and why. Errors: ISW_ERR_LOCKED (a live holder,
 * named with its host, pid, start, Slurm job and heartbeat age), ISW_ERR_IO (with the path),
 * ISW_ERR_RANGE (path too long), ISW_ERR_NOMEM. */
isw_status isw_lock_acquire(const char *out, const isw_lock_opts *o, isw_lock **lk, char *note,
                            size_t n, isw_err *err);

/* Still the owner? ISW_OK, or ISW_ERR_LOCKED (lost to another holder, or the lease ran out
 * without a heartbeat) with the reason; then the stop flag is set too. NULL-safe (ISW_OK). */
isw_status isw_lock_check(isw_lock *lk, isw_err *err);

/* Stop the heartbeat and remove the lock file if it is still this holder's. NULL-safe. */
void isw_lock_release(isw_lock *lk);

/* The lock file's path (OUT.lock). */
const char *isw_lock_path(const isw_lock *lk);

#endif
