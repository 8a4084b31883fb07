#!/usr/bin/env bash
# run_signal.sh - SIGTERM (alone) and SIGUSR1 (forwarded by mpiexec) stop a run: the work in
# flight drains, the exit status is 75 (interrupted, resumable), and no output file (nor .tmp)
# is left; a usage error exits 2 and touches nothing.
set -euo pipefail
bin=${ISW_BIN:?}
mpiexec=${ISW_MPIEXEC:-mpiexec}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
# The demo job with the paper's 100 levels: long enough that the signal lands mid-sweep
# whatever the machine (a stop drains at most about a second of work per rank).
job=$tmp/long.job
sed 's/^pga *=.*/pga = 0.01:1.00:0.01/' "$ISW_SOURCE_DIR/jobs/demo.job" > "$job"
grep -q '^pga = 0.01:1.00:0.01' "$job" || { echo "demo.job has no pga line to widen"; exit 1; }
wait_for_progress() { # FILE PID: the run is past its set-up once it reports progress
  for _ in $(seq 6000); do   # up to 10 min: sanitizer builds on a busy machine are slow
    grep -q "analyses (" "$1" 2>/dev/null && return 0
    kill -0 "$2" 2>/dev/null || return 1
    sleep 0.1
  done
  return 1
}
"$bin" run "$job" -o "$tmp/a.h5" --progress 0.3 2>"$tmp/err" & pid=$!
if ! wait_for_progress "$tmp/err" $pid; then
  wait $pid || true
  grep -q "built without spectrum.h" "$tmp/err" && { echo "skip: no spectrum/synth yet"; exit 77; }
  echo "no progress"; cat "$tmp/err"; exit 1
fi
kill -TERM $pid
rc=0; wait $pid || rc=$?
cat "$tmp/err"
[ "$rc" = 75 ] || { echo "SIGTERM: exit $rc, expected 75"; exit 1; }
grep -q "interrupted after" "$tmp/err" || { echo "no interruption message"; exit 1; }
[ ! -e "$tmp/a.h5" ] && [ ! -e "$tmp/a.h5.tmp" ] || { echo "left a file behind"; exit 1; }

$mpiexec --allow-run-as-root --oversubscribe -n 2 "$bin" run "$job" -o "$tmp/b.h5" \
  --progress 0.3 2>"$tmp/err" & pid=$!
wait_for_progress "$tmp/err" $pid || { echo "mpi: no progress"; cat "$tmp/err"; exit 1; }
kill -USR1 $pid
rc=0; wait $pid || rc=$?
[ "$rc" = 75 ] || { echo "SIGUSR1 under mpiexec: exit $rc, expected 75"; cat "$tmp/err"; exit 1; }
[ ! -e "$tmp/b.h5" ] || { echo "mpi: left a file behind"; exit 1; }

rc=0; "$bin" run "$job" 2>"$tmp/err" || rc=$?
[ "$rc" = 2 ] && grep -q "missing -o OUT.h5" "$tmp/err" || { echo "usage: $rc"; exit 1; }
rc=0; "$bin" run "$tmp/nope.job" -o "$tmp/c.h5" 2>"$tmp/err" || rc=$?
[ "$rc" = 1 ] && [ ! -e "$tmp/c.h5" ] || { echo "missing job: $rc"; cat "$tmp/err"; exit 1; }
echo "run_signal: ok"
