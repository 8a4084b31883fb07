#!/usr/bin/env bash
# run_lock.sh - one writer per output (OUT.h5.lock, lock.h):
#   1. two runs at once on one output: the second refuses at once (exit 1), naming the first's
#      host and pid;
#   2. kill -9 of the writer, then the same command: it takes over the dead run's lock, resumes
#      the journal and the cube is bit-identical to an uninterrupted run;
#   3. a writer on another "node" (its own UTS and network namespace: another hostname, no
#      network): while its lease is fresh a local run refuses, naming that host; once the node
#      hangs (SIGSTOP: no heartbeat) and its lease has run out, a local run takes over (the
#      journal moved to a new inode); the hung writer, woken, finds its lock lost and stops
#      without writing (exit 1, "writes nothing more"); the cube is bit-identical.
# Part 3 needs unshare (root, or unprivileged user namespaces); without it that part says skipped.
set -euo pipefail
bin=${ISW_BIN:?}
src=${ISW_SOURCE_DIR:?}
py=/usr/bin/python3
$py -c 'import h5py, numpy' 2>/dev/null || { echo "skip: no /usr/bin/python3 with h5py and numpy"; exit 77; }
tmp=$(mktemp -d)
pids=()
cleanup() {
  for p in ${pids[@]+"${pids[@]}"} ${gp:-}; do
    kill -CONT "$p" 2>/dev/null || true
    kill -KILL "$p" 2>/dev/null || true
  done
  rm -rf "$tmp"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; for f in "$tmp"/*.err; do [ -f "$f" ] && { echo "-- $f"; tail -n 5 "$f"; }; done; exit 1; }
# 20 levels and a journal batch every second: short runs that show progress early.
sed -e 's/^pga *=.*/pga = 0.05:1.00:0.05/' -e 's/^peaks = yes$/peaks = yes\ncheckpoint_interval = 2/' \
  "$src/jobs/demo.job" > "$tmp/small.job"
grep -q '^checkpoint_interval = 2$' "$tmp/small.job" || fail "demo.job has no 'peaks = yes' line"
export ISW_LOCK_LEASE_S=3
journal_items() { # FILE: records in the journal (104-byte header, 32 + 8 x 4 x 40 x 8 bytes each at most)
  local s
  s=$(stat -c %s "$1" 2>/dev/null || echo 0)
  echo $(((s > 104 ? s - 104 : 0) / 1000))
}
wait_items() { # FILE PID: until the journal has records (PID still running)
  for _ in $(seq 600); do
    [ "$(journal_items "$1")" -gt 0 ] && return 0
    kill -0 "$2" 2>/dev/null || return 1
    sleep 0.1
  done
  return 1
}
now() { date +%s.%N; }
since() { $py -c "import sys; print(f'{float(sys.argv[2]) - float(sys.argv[1]):.2f}')" "$1" "$(now)"; }

"$bin" run "$tmp/small.job" -o "$tmp/ref.h5" --quiet

# The writers that another run must meet while they run have every journal batch slowed by
# 2 x 1 s (faults.h), so a fast machine cannot finish them before the other run starts.
slow=ISW_DEBUG_SLOW_JOURNAL=1000

# ---- 1. two runs at once ----
out=$tmp/out.h5
env $slow "$bin" run "$tmp/small.job" -o "$out" --progress 0.5 2> "$tmp/a.err" & a=$!
pids+=("$a")
wait_items "$out.journal" "$a" || fail "the first run made no progress"
t=$(now)
rc=0; "$bin" run "$tmp/small.job" -o "$out" 2> "$tmp/b.err" || rc=$?
dt=$(since "$t")
cat "$tmp/b.err"
[ "$rc" = 1 ] || fail "second run: exit $rc, expected 1"
grep -q "is being written by another run (host $(hostname), pid $a," "$tmp/b.err" ||
  fail "the refusal does not name host $(hostname) pid $a"
$py -c "import sys; sys.exit(float(sys.argv[1]) > 5)" "$dt" || fail "the refusal took $dt s"
kill -0 "$a" || fail "the first run did not survive the second"
echo "run_lock: 1. the second run refused in $dt s"

# ---- 2. kill -9, then the same command ----
kill -KILL "$a"; wait "$a" 2>/dev/null || true
[ -e "$out.lock" ] || fail "no lock left behind by the killed run (expected one)"
t=$(now)
"$bin" run "$tmp/small.job" -o "$out" --progress 100 2> "$tmp/c.err" || fail "the rerun failed"
cat "$tmp/c.err"
grep -q "took over the lock .* from a run whose process is gone (host $(hostname), pid $a," "$tmp/c.err" ||
  fail "the rerun did not say it took over pid $a's lock"
grep -Eq "resuming from .*: [1-9][0-9]* of [0-9]+ work items" "$tmp/c.err" || fail "the rerun did not resume"
[ ! -e "$out.lock" ] && [ ! -e "$out.journal" ] || fail "lock or journal left after the run"
$py "$src/tests/resume_compare.py" "$out" "$tmp/ref.h5" || fail "the cube differs from an uninterrupted run"
echo "run_lock: 2. kill -9 and rerun: taken over, bit-identical ($(since "$t") s)"

# ---- 3. a writer on a node cut off ----
node() { unshare --uts --net -- sh -c 'hostname ghost-node && ip link set lo up && exec "$@"' sh "$@"; }
if ! node true 2>/dev/null; then
  echo "run_lock: 3. skipped: unshare --uts --net is not allowed here"
  echo "run_lock: ok (part 3 skipped)"
  exit 0
fi
out=$tmp/node.h5
node env $slow "$bin" run "$tmp/small.job" -o "$out" --progress 0.5 2> "$tmp/g.err" & g=$!
pids+=("$g")
wait_items "$out.journal" "$g" || fail "the node's run made no progress"
grep -q '^host=ghost-node$' "$out.lock" || fail "the lock does not name host ghost-node: $(head -3 "$out.lock")"
rc=0; "$bin" run "$tmp/small.job" -o "$out" 2> "$tmp/h.err" || rc=$?
[ "$rc" = 1 ] && grep -q "another run (host ghost-node, pid" "$tmp/h.err" ||
  { cat "$tmp/h.err"; fail "a live node's lock was not refused (exit $rc)"; }
echo "run_lock: 3. refused while the node's lease is fresh: $(cut -c1-160 "$tmp/h.err")"
# The node hangs: its heartbeat stops. Its process is on this kernel here, but another host's
# lock is judged by its lease only.
gp=$(sed -n 's/^pid=//p' "$out.lock")
kill -STOP "$gp"
t=$(now)
before=$(stat -c %i "$out.journal")
said() { grep -Eq "is being written by another run|took over the lock" "$1"; }
for _ in $(seq 30); do # until the lease (3 s) has run out
  "$bin" run "$tmp/small.job" -o "$out" --progress 100 2> "$tmp/i.err" & i=$!
  pids+=("$i")
  for _ in $(seq 200); do said "$tmp/i.err" && break; kill -0 "$i" 2>/dev/null || break; sleep 0.05; done
  grep -q "is being written by another run" "$tmp/i.err" || break
  wait "$i" || true
  sleep 0.5
done
grep -q "took over the lock .* from a run on another host whose lease (3 s) expired" "$tmp/i.err" ||
  { wait "$i" || true; cat "$tmp/i.err"; fail "no takeover of the hung node's lock"; }
took=$(since "$t")
[ "$(stat -c %i "$out.journal")" != "$before" ] || fail "the journal was not moved to a new inode"
kill -CONT "$gp" # the node comes back
rc=0; wait "$g" || rc=$?
cat "$tmp/g.err" | grep -v "analyses (" || true
[ "$rc" = 1 ] || fail "the stale writer exited $rc, expected 1"
grep -q "writes nothing more" "$tmp/g.err" || fail "the stale writer did not say it lost the output"
wait "$i" || fail "the taking-over run failed"
cat "$tmp/i.err"
[ ! -e "$out.lock" ] && [ ! -e "$out.journal" ] || fail "lock or journal left after the run"
$py "$src/tests/resume_compare.py" "$out" "$tmp/ref.h5" || fail "the cube differs from an uninterrupted run"
echo "run_lock: 3. hung node: taken over $took s after it stopped; the stale writer stopped; bit-identical"
echo "run_lock: ok"
