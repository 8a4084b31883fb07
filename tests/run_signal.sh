#!/usr/bin/env bash
# run_signal.sh - SIGTERM, SIGINT and SIGUSR1 stop a run, alone and under mpiexec: the work in
# flight drains, the exit status is 75 (interrupted, resumable; mpiexec reports 1 after SIGTERM
# and SIGINT, rank 0's --status-file 75), and no output file (nor .tmp, nor the lock) is left;
# a usage error exits 2 and touches nothing. Under srun: tests/slurm_2node.sh.
set -euo pipefail
bin=${ISW_BIN:?}
mpiexec=${ISW_MPIEXEC:-mpiexec}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# The demo job with 400 levels (about 25 s on two idle cores): long enough that the signal
# lands mid-sweep whatever the machine, also under mpiexec, which passes SIGTERM and SIGINT on
# only after odls_base_sigkill_timeout (5 s below). A stop drains at most about a second of
# work per rank, so the length costs nothing.
job=$tmp/long.job
sed 's/^pga *=.*/pga = 0.0025:1.00:0.0025/' "$ISW_SOURCE_DIR/jobs/demo.job" > "$job"
grep -q '^pga = 0.0025:1.00:0.0025' "$job" || { echo "demo.job has no pga line to widen"; exit 1; }
wait_for_progress() { # FILE PID: the run is past its set-up once it reports progress
  for _ in $(seq 6000); do   # up to 10 min: sanitizer builds on a busy machine are slow
    grep -q "analyses (" "$1" 2>/dev/null && return 0
    kill -0 "$2" 2>/dev/null || return 1
    sleep 0.1
  done
  return 1
}
# stop NAME RC_WANTED SIGNAL CMD...: start CMD (a run writing $tmp/NAME.h5 with
# --status-file), send SIGNAL to it once it reports progress,
# and check its exit status, rank 0's status file (075) and that no output was left.
stop() {
  local name=$1 want=$2 sig=$3 rc=0 pid
  shift 3
  "$@" -o "$tmp/$name.h5" --progress 0.3 --status-file "$tmp/$name.status" 2>"$tmp/err" & pid=$!
  if ! wait_for_progress "$tmp/err" $pid; then
    wait $pid || true
    grep -q "built without spectrum.h" "$tmp/err" && { echo "skip: no spectrum/synth yet"; exit 77; }
    echo "$name: no progress"; cat "$tmp/err"; exit 1
  fi
  kill -"$sig" "$pid"
  wait $pid || rc=$?
  [ "$rc" = "$want" ] || { echo "$name: SIG$sig: exit $rc, expected $want"; cat "$tmp/err"; exit 1; }
  [ "$(cat "$tmp/$name.status")" = 075 ] || { echo "$name: status file '$(cat "$tmp/$name.status")', expected 075"; cat "$tmp/err"; exit 1; }
  grep -q "interrupted after" "$tmp/err" || { echo "$name: no interruption message"; cat "$tmp/err"; exit 1; }
  [ ! -e "$tmp/$name.h5" ] && [ ! -e "$tmp/$name.h5.tmp" ] && [ ! -e "$tmp/$name.h5.lock" ] ||
    { echo "$name: left a file behind"; ls "$tmp"; exit 1; }
  echo "run_signal: $name: SIG$sig -> exit $rc, rank 0 075"
}
for sig in TERM INT USR1; do
  stop "alone-$sig" 75 "$sig" "$bin" run "$job"
done
# mpiexec passes SIGUSR1 on and returns the ranks' 75. After SIGTERM or SIGINT it ends the job
# itself: its SIGTERM reaches the ranks after odls_base_sigkill_timeout, SIGKILL as long again
# later, and it exits 1 whatever they returned; the status file keeps rank 0's 75 (what
# slurm/isosweep.sbatch reads). The timeout leaves the drain time.
mpi=($mpiexec --allow-run-as-root --oversubscribe -n 2)
stop mpiexec-USR1 75 USR1 "${mpi[@]}" "$bin" run "$job"
for sig in TERM INT; do
  OMPI_MCA_odls_base_sigkill_timeout=5 stop "mpiexec-$sig" 1 "$sig" "${mpi[@]}" "$bin" run "$job"
done

rc=0; "$bin" run "$job" 2>"$tmp/err" || rc=$?
[ "$rc" = 2 ] && grep -q "missing -o OUT.h5" "$tmp/err" || { echo "usage: $rc"; exit 1; }
rc=0; "$bin" run "$tmp/nope.job" -o "$tmp/c.h5" 2>"$tmp/err" || rc=$?
[ "$rc" = 1 ] && [ ! -e "$tmp/c.h5" ] || { echo "missing job: $rc"; cat "$tmp/err"; exit 1; }
echo "run_signal: ok"
