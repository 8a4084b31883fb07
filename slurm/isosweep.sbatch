#!/bin/bash
# isosweep.sbatch - one isosweep sweep as a hybrid MPI/OpenMP Slurm batch job (slurm/README.md).
# A template: slurm/submit fills in every @...@ placeholder (or copy it and fill them by hand).
#
# What it does:
#   - one MPI rank per Slurm task, --cpus-per-task OpenMP threads per rank, each thread on
#     its own core (OMP_PLACES=cores, OMP_PROC_BIND=close: the same placement as
#     isosweep's own hwloc pinning, thread i on core i of the rank's cpuset; see
#     docs/engine.md "Threads and binding");
#   - `isosweep run JOB -o OUT` always resumes: a requeued or resubmitted job continues from
#     OUT.journal, and the finished cube is bit-identical to an uninterrupted run;
#   - --signal=B:USR1@GRACE: Slurm sends SIGUSR1 to this shell GRACE s (or up to a minute more)
#     before the time limit; the trap forwards it to the job step, whose ranks finish the work
#     in flight, fsync the journal and exit 75 (interrupted, resumable). SIGUSR1 rather than
#     SIGTERM because mpirun passes SIGUSR1 on and exits 75, but ends the job itself after
#     SIGTERM and exits 1;
#   - rank 0 writes its own exit status to OUT.status (--status-file): when the launcher reports
#     something else (mpirun's 1 after SIGTERM, srun's 0 for a step that never ran), that
#     file decides;
#   - --requeue: a preempted job, or one requeued by `scontrol requeue` or a node failure,
#     starts again with the same job ID and resumes (Slurm signals the step with SIGTERM
#     itself; KillWait must leave the ranks a few seconds to drain);
#   - after a time-limit stop the job exits 75 (state FAILED, ExitCode 75): submit the same
#     command again and it continues. With SELF_REQUEUE=1 it instead requeues itself
#     (`scontrol requeue`), but only if this run added to the journal, so a run too short to
#     get anywhere cannot loop.
# Exit status: 0 the cube is complete, 75 interrupted (resumable), else isosweep's failure.
#SBATCH --job-name=@NAME@
#SBATCH --nodes=@NODES@
#SBATCH --ntasks=@TASKS@
#SBATCH --cpus-per-task=@THREADS@
#SBATCH --time=@TIME@
#SBATCH --signal=B:USR1@@GRACE@
#SBATCH --requeue
#SBATCH --open-mode=append
#SBATCH --output=@LOG@
@SBATCH_EXTRA@

# The binary (the same path on every node), the job file, the cube (OUT.journal next to it
# holds the progress; the directory must be shared by the nodes).
isosweep=@ISOSWEEP@
job=@JOB@
out=@OUT@
# srun (PMIx direct launch), mpirun (inside the allocation) or auto (srun if it has pmix).
launcher=@LAUNCHER@
# Seconds between progress lines in the log; 1: requeue itself after a time-limit stop.
progress=@PROGRESS@
self_requeue=@SELF_REQUEUE@

set -u
say() { echo "isosweep.sbatch: $(date -u +%Y-%m-%dT%H:%M:%SZ) job ${SLURM_JOB_ID:-?}: $*"; }
journal_bytes() { stat -c %s "$out.journal" 2>/dev/null || echo 0; }

# Signals: the handlers only count and forward (builtins only; docs/local-slurm.md saw a trap
# using $(date) get lost once). SIGTERM (requeue, preemption, scancel, the time limit itself)
# reaches the step from Slurm directly: forwarding it too would be a second signal, which
# makes isosweep exit at once instead of draining.
nsig=0
why=
step=
trap 'nsig=$((nsig + 1)); why=${why:-USR1}; [ -n "$step" ] && kill -USR1 "$step" 2>/dev/null' USR1
trap 'nsig=$((nsig + 1)); why=${why:-TERM}' TERM

export OMP_NUM_THREADS=${SLURM_CPUS_PER_TASK:-1}
export OMP_PLACES=cores
export OMP_PROC_BIND=close

if [ "$launcher" = auto ]; then
  launcher=mpirun
  srun --mpi=list 2>&1 | grep -q pmix && launcher=srun
fi
case $launcher in
  # Slurm 22.05's srun does not inherit --cpus-per-task from the allocation: pass it.
  srun) launch=(srun --mpi=pmix --cpus-per-task="$OMP_NUM_THREADS" --cpu-bind=cores) ;;
  # mpirun signals the ranks itself only odls_base_sigkill_timeout after a SIGTERM (then
  # SIGKILL as long again later); the ranks have Slurm's SIGTERM already: leave them the drain.
  mpirun) launch=(mpirun --map-by "slot:PE=$OMP_NUM_THREADS" --bind-to core
                  --mca odls_base_sigkill_timeout 20
                  -x OMP_NUM_THREADS -x OMP_PLACES -x OMP_PROC_BIND)
          [ "$(id -u)" = 0 ] && launch+=(--allow-run-as-root) ;;
  *) say "unknown launcher '$launcher' (srun, mpirun or auto)"; exit 2 ;;
esac

restarts=${SLURM_RESTART_COUNT:-0}
before=$(journal_bytes)
say "start: restart count $restarts, ${SLURM_NTASKS:-?} tasks x $OMP_NUM_THREADS threads on" \
    "${SLURM_JOB_NODELIST:-?}, launcher $launcher, journal $before bytes"
status=$out.status
rm -f "$status"
say "${launch[*]} $isosweep run $job -o $out --progress $progress --status-file $status"

"${launch[@]}" "$isosweep" run "$job" -o "$out" --progress "$progress" --status-file "$status" &
step=$!
# wait returns early (> 128) when a trapped signal arrives; the step is then still draining:
# wait again (bash keeps the step's status if it ended in between).
while :; do
  n=$nsig
  rc=0
  wait "$step" || rc=$?
  [ "$rc" -gt 128 ] && [ "$nsig" != "$n" ] && continue
  break
done
after=$(journal_bytes)
# Rank 0's own status (three digits), when the launcher's differs from it.
own=$(cat "$status" 2>/dev/null || true)
rm -f "$status"
if [[ $own =~ ^[0-9]{3}$ ]] && [ "$((10#$own))" != "$rc" ]; then
  say "the launcher reported exit status $rc, rank 0 exited $((10#$own)): taking rank 0's"
  rc=$((10#$own))
elif [ "$rc" = 0 ] && [ -z "$own" ]; then
  say "the launcher reported 0 but isosweep did not run (no $status)"
  rc=1
fi

case $rc in
  0)
    say "done: $out is complete (restart count $restarts)"
    exit 0 ;;
  75)
    say "interrupted by SIG${why:-?}: the journal grew from $before to $after bytes"
    if [ "$why" = USR1 ] && [ "$self_requeue" = 1 ]; then
      if [ "$after" -gt "$before" ]; then
        say "requeueing itself to continue"
        scontrol requeue "$SLURM_JOB_ID" && exit 0
        say "scontrol requeue failed"
      else
        say "no progress in this run: not requeueing"
      fi
    fi
    [ "$why" = TERM ] || say "submit the same command again to continue from $out.journal"
    exit 75 ;;
  *)
    say "isosweep failed with exit status $rc (signal ${why:-none})"
    exit "$rc" ;;
esac
