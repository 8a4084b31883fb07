#!/usr/bin/env bash
# resume_crash.sh - the resume crash tests: kill -9 the whole run (alone and under mpiexec -n 2)
# at many moments, seeded random ones (some inside slowed-down journal writes) and named
# points (ISW_DEBUG_KILL_AT: around the journal's writes and fsyncs, during the final HDF5
# write, after the rename before the journal's removal), resume each time, and compare the
# final cube with an uninterrupted one bit for bit. SIGTERM/SIGUSR1: exit 75 and every
# finished analysis is in the journal. Also measures the most finished work a kill lost
# (reported by the progress lines vs found in the journal by the resume).
set -uo pipefail
bin=${ISW_BIN:?}
mpiexec=${ISW_MPIEXEC:-mpiexec}
cmp_py=$ISW_SOURCE_DIR/tests/resume_compare.py
tmp=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill -9 -- -"$p" 2>/dev/null; kill -9 "$p" 2>/dev/null; done
  rm -rf "$tmp"
}
trap cleanup EXIT
fail() { echo "FAIL: $*"; exit 1; }
[ -x /usr/bin/python3 ] && /usr/bin/python3 -c 'import h5py' 2>/dev/null ||
  { echo "skip: /usr/bin/python3 with h5py needed"; exit 77; }
RANDOM=20261214 # seeded: the same moments every run (on a machine of the same speed)
interval=1      # checkpoint_interval of the test job, s

# A small job of its own (demo-like; independent of jobs/demo.job's size): 192 cases x 12
# records x 120 levels, 1152 items, about 2.5 s on 2 cores. Its records are the synthetic suite made once
# into a library (generating it takes longer than the sweep). The run must last several
# journal batches (one every half checkpoint interval) for the named batch points below, and
# about as long as the random kill moments (0.3-3 s): when the kernel gets faster, this job
# must grow, or the runs end in too few batches and batch-before-write:2 is never reached.
job=$tmp/crash.job
"$bin" records synth -o "$tmp/lib.h5" --count 12 2>"$tmp/lib.err" || { cat "$tmp/lib.err"; fail "records synth"; }
cat >"$job" <<EOF
[job]
name = crash

[grid demo]
C = 0:250:50
K = 100, 200, 300, 400
h1h0 = 0.5/0.4, 1.0/0.8
mu0 = 0.005, 0.02
r = 0, 0.01

[records]
source = library
path = $tmp/lib.h5

[levels]
pga = 0.0125:1.50:0.0125

[output]
peaks = yes
EOF
printf 'checkpoint_interval = %s\ncases_per_item = 2\n' "$interval" >>"$job"
nlevels=120 # the job's levels (a journal record holds 2 cases x nlevels x 4 values)

"$bin" run "$job" -o "$tmp/ref.h5" --quiet 2>"$tmp/ref.err" || { cat "$tmp/ref.err"; fail "reference run"; }
[ ! -e "$tmp/ref.h5.journal" ] || fail "the journal outlived a finished run"

kills=0 maxlost=0 maxlost_s=0 points=""
# start OUT ENVVARS... : a run in its own process group (so kill -9 takes the whole run)
start() {
  local out=$1 mode=$2; shift 2
  if [ "$mode" = mpi ]; then
    env "$@" setsid "$mpiexec" --allow-run-as-root --oversubscribe -n 2 \
      "$bin" run "$job" -o "$out" --progress 0.2 >"$tmp/run.out" 2>"$tmp/run.err" &
  else
    env "$@" setsid "$bin" run "$job" -o "$out" --progress 0.2 >"$tmp/run.out" 2>"$tmp/run.err" &
  fi
  pid=$!
  pids+=("$pid")
}
# The whole run: its process group, and the MPI ranks, which Open MPI starts in process groups
# of their own (a rank left alive still holds OUT.h5.lock, and the next run is rightly refused);
# every process of this test's runs has $tmp in its command line.
killall_run() {
  kill -9 -- -"$pid" 2>/dev/null || kill -9 "$pid" 2>/dev/null
  pkill -9 -f -- "$tmp/" 2>/dev/null || true
  wait "$pid" 2>/dev/null
  for _ in $(seq 50); do
    if ! pgrep -g "$pid" >/dev/null && ! pgrep -f -- "$tmp/" >/dev/null; then return 0; fi
    pkill -9 -f -- "$tmp/" 2>/dev/null || true
    sleep 0.1
  done
  fail "processes of run $pid survived kill -9"
}
# The analyses the last progress line reported done, and its rate (0 0 if none).
reported() {
  grep -o '[0-9]*/[0-9]* analyses ([0-9. ]*%), [0-9]*/s' "$tmp/run.err" | tail -1 |
    sed -E 's|^([0-9]+)/[0-9]+ analyses \([0-9. ]+%\), ([0-9]+)/s$|\1 \2|' | grep . || echo "0 0"
}
# After a resume: compare its journal's analyses with what the killed run had reported.
account_loss() { # REPORTED RATE
  local rep=$1 rate=$2 had
  had=$(grep -o 'work items ([0-9]* analyses) done' "$tmp/run.err" | grep -o '[0-9]*' | head -1)
  [ -n "$had" ] || return 1 # this run died before it read the journal: not known yet
  if [ "$rep" -gt "$had" ]; then
    local lost=$((rep - had))
    [ "$lost" -gt "$maxlost" ] && maxlost=$lost
    if [ "$rate" -gt 0 ]; then
      local s
      s=$(awk -v l="$lost" -v r="$rate" 'BEGIN{printf "%.2f", l / r}')
      awk -v s="$s" -v m="$maxlost_s" 'BEGIN{exit !(s > m)}' && maxlost_s=$s
      awk -v s="$s" -v i="$interval" 'BEGIN{exit !(s > i + 1.5)}' &&
        fail "a kill lost $lost analyses ($s s of work) with checkpoint_interval $interval"
    fi
  fi
}
compare() { # OUT WHAT
  [ -e "$1.journal" ] && fail "$2: journal left next to a finished cube"
  /usr/bin/python3 "$cmp_py" "$tmp/ref.h5" "$1" || fail "$2: cube differs from the uninterrupted one"
}
# Run to completion (maybe after more kills), accounting the previous kill's loss.
finish() { # OUT MODE WHAT REP RATE
  local out=$1 mode=$2 what=$3 rep=$4 rate=$5
  start "$out" "$mode"
  wait "$pid"; local rc=$?
  account_loss "$rep" "$rate"
  [ "$rc" = 0 ] || { cat "$tmp/run.err"; fail "$what: resume exited $rc"; }
  compare "$out" "$what"
}

# 1. Random moments, chained: each resumed run is killed again, N kills in all (a run that
# finishes before its kill is compared and the chain starts afresh).
chain() { # MODE N
  local mode=$1 n=$2 out=$tmp/chain-$1.h5 k=0 rep=0 rate=0 envs
  rm -f "$out" "$out".*
  while [ $k -lt "$n" ]; do
    envs=(ISW_X=1)
    [ $((RANDOM % 2)) = 1 ] && envs=(ISW_DEBUG_SLOW_JOURNAL=40) # kills inside batch writes
    start "$out" "$mode" "${envs[@]}"
    local delay
    delay=$(awk -v r=$RANDOM 'BEGIN{printf "%.2f", 0.3 + 2.7 * r / 32767}')
    sleep "$delay"
    if kill -0 "$pid" 2>/dev/null; then
      local rr
      rr=$(reported)
      killall_run
      # The loss of the kill before this one, known once this run had read the journal.
      if account_loss "$rep" "$rate" || [ "$rep" = 0 ]; then
        read -r rep rate <<<"$rr"
      fi
      k=$((k + 1)) kills=$((kills + 1))
      points="$points $mode@${delay}s"
    else
      wait "$pid"; local rc=$?
      account_loss "$rep" "$rate"
      [ "$rc" = 0 ] || { cat "$tmp/run.err"; fail "$mode chain: run exited $rc"; }
      compare "$out" "$mode chain (after $k kills)"
      rm -f "$out" "$out".*
      rep=0 rate=0
    fi
  done
  start "$out" "$mode"
  wait "$pid"; local rc=$?
  account_loss "$rep" "$rate"
  [ "$rc" = 0 ] || { cat "$tmp/run.err"; fail "$mode chain: the last resume exited $rc"; }
  compare "$out" "$mode chain ($k kills)"
}
# (ISW_CRASH_QUICK=1 skips sections 1 and 2 when working on the later ones; never in CI.)
quick=${ISW_CRASH_QUICK:-}
if [ -z "$quick" ]; then
chain serial 10
chain mpi 6
fi

# 2. Named points: the process kills itself there; resume must complete it. A run has at least
# two journal batches (its first item waits for the second task's), so batch points use N <= 2.
named() { # MODE POINT
  local mode=$1 point=$2 out=$tmp/named.h5
  rm -f "$out" "$out".*
  start "$out" "$mode" ISW_DEBUG_KILL_AT="$point"
  wait "$pid"; local rc=$?
  [ "$rc" = 0 ] && fail "$mode $point: the kill point was never reached"
  for _ in $(seq 50); do pgrep -g "$pid" >/dev/null || break; sleep 0.1; done
  local rr; rr=$(reported)
  [ -e "$out" ] && [ "$point" != cube-renamed ] && fail "$mode $point: OUT.h5 exists after a crash"
  kills=$((kills + 1)) points="$points $mode:$point"
  finish "$out" "$mode" "$mode $point" $rr
  if [ "$point" = cube-renamed ]; then
    grep -q "already the complete cube" "$tmp/run.err" || fail "cube-renamed: not recognised as complete"
  fi
}
[ -z "$quick" ] && for p in journal-created batch-before-write:2 batch-mid-write:1 batch-mid-write:2 \
  batch-before-fsync:2 batch-after-fsync:1 journal-complete cube-create cube-tmp cube-renamed; do
  named serial "$p"
done
if [ -z "$quick" ]; then
named mpi batch-mid-write:2
named mpi cube-tmp
fi

# 3. Signals: exit 75 with everything finished in the journal; a second signal exits at once.
signal_case() { # MODE SIGNAL TWICE
  local mode=$1 sig=$2 twice=$3 out=$tmp/sig.h5
  rm -f "$out" "$out".*
  start "$out" "$mode"
  # Early in the sweep (its tasks are about 1 s of work each): once the journal exists.
  for _ in $(seq 600); do [ -s "$out.journal" ] && break; sleep 0.05; done
  sleep 0.3
  kill -"$sig" "$pid"
  [ "$twice" = 1 ] && { sleep 0.05; kill -"$sig" "$pid"; }
  wait "$pid"; local rc=$?
  [ "$rc" = 75 ] || { cat "$tmp/run.err"; fail "$mode $sig: exit $rc, expected 75"; }
  [ -e "$out" ] && fail "$mode $sig: OUT.h5 exists after an interruption"
  [ -s "$out.journal" ] || fail "$mode $sig: no journal"
  local said
  said=$(grep -o 'interrupted after [0-9]*' "$tmp/run.err" | grep -o '[0-9]*$')
  cp "$out.journal" "$tmp/saved.journal"
  start "$out" "$mode"
  wait "$pid" || { cat "$tmp/run.err"; fail "$mode $sig: resume failed"; }
  local had
  had=$(grep -o 'work items ([0-9]* analyses) done' "$tmp/run.err" | grep -o '[0-9]*' | head -1)
  if [ "$twice" = 0 ]; then
    [ -n "$said" ] && [ "$said" = "$had" ] ||
      fail "$mode $sig: the run said $said analyses were done, the journal had ${had:-none}"
  fi
  compare "$out" "$mode $sig"
}
signal_case serial TERM 0
cp "$tmp/saved.journal" "$tmp/term.journal" # for the corruption tests below
signal_case serial INT 1
signal_case mpi USR1 0
signal_case serial XCPU 0

# 4. A damaged journal (from the SIGTERM run): torn tails are accepted, the rest refused.
out=$tmp/dmg.h5
size=$(stat -c %s "$tmp/term.journal")
[ "$size" -gt 3000 ] || fail "the SIGTERM journal is too small ($size bytes) to damage"
flip() { # FILE OFFSET: invert one byte
  /usr/bin/python3 -c "import sys
f=open(sys.argv[1],'r+b'); f.seek(int(sys.argv[2])); b=f.read(1); f.seek(int(sys.argv[2]))
f.write(bytes([b[0]^0x10])); f.close()" "$1" "$2"
}
refused() { # WHAT PATTERN
  rm -f "$out"
  local before; before=$(md5sum <"$out.journal")
  local rc=0
  "$bin" run "$job" -o "$out" --quiet 2>"$tmp/dmg.err" || rc=$?
  [ "$rc" = 1 ] || { cat "$tmp/dmg.err"; fail "$1: exit $rc, expected 1"; }
  grep -q -- "$2" "$tmp/dmg.err" || { cat "$tmp/dmg.err"; fail "$1: message lacks '$2'"; }
  [ ! -e "$out" ] || fail "$1: OUT.h5 written"
  [ "$(md5sum <"$out.journal")" = "$before" ] || fail "$1: the refused journal was changed"
}
accepted() { # WHAT
  "$bin" run "$job" -o "$out" 2>"$tmp/dmg.err" || { cat "$tmp/dmg.err"; fail "$1: refused"; }
  grep -q "dropped a torn last record" "$tmp/dmg.err" || { cat "$tmp/dmg.err"; fail "$1: no torn-tail note"; }
  compare "$out" "$1"
}
rm -f "$out"*; cp "$tmp/term.journal" "$out.journal"; truncate -s $((size - 77)) "$out.journal"
accepted "truncated journal"
rm -f "$out"*; cp "$tmp/term.journal" "$out.journal"; flip "$out.journal" $((size - 20))
accepted "bit flip in the last record"
rm -f "$out"*; cp "$tmp/term.journal" "$out.journal"; flip "$out.journal" 150
refused "bit flip in record 1" "byte 104 (record 1, item [0-9]*): checksum mismatch"
rm -f "$out"*; cp "$tmp/term.journal" "$out.journal"; flip "$out.journal" $((size / 2))
refused "bit flip in the middle" "(record [0-9]*, item [0-9]*): checksum mismatch"
rm -f "$out"*; cp "$tmp/term.journal" "$out.journal"; flip "$out.journal" 40
refused "bit flip in the header" "byte 96: journal header checksum mismatch"
rm -f "$out"*; cp "$tmp/term.journal" "$out.journal"; flip "$out.journal" 119
refused "item index damaged" "byte 104 (record 1): item [0-9]* out of range"
rm -f "$out"*; head -c 50 "$tmp/term.journal" >"$out.journal"
refused "header cut short" "journal header is cut short"
rm -f "$out"*; cp "$tmp/term.journal" "$out.journal"; tail -c +105 "$tmp/term.journal" | head -c $((32 + 8 * 2 * nlevels * 4)) >>"$out.journal"
refused "duplicate item" "appears twice"
"$bin" run "$job" -o "$out" --force --quiet 2>"$tmp/dmg.err" || fail "--force did not start over"
compare "$out" "--force over a corrupt journal"

# 5. A job or record changed between runs is refused; another job's cube is refused.
sed 's/^pga = .*/pga = 0.10:1.00:0.10/' "$job" >"$tmp/other.job"
rm -f "$out"*; cp "$tmp/term.journal" "$out.journal"
rc=0; "$bin" run "$tmp/other.job" -o "$out" --quiet 2>"$tmp/st.err" || rc=$?
[ "$rc" = 1 ] && grep -q "journal of another job" "$tmp/st.err" || { cat "$tmp/st.err"; fail "changed job: $rc"; }
cp "$tmp/ref.h5" "$tmp/keep.h5"
rc=0; "$bin" run "$tmp/other.job" -o "$tmp/keep.h5" --quiet 2>"$tmp/st.err" || rc=$?
[ "$rc" = 1 ] && grep -q "cube of another job" "$tmp/st.err" || { cat "$tmp/st.err"; fail "other job's cube: $rc"; }
cmp -s "$tmp/ref.h5" "$tmp/keep.h5" || fail "a refused run touched the existing cube"
rc=0; "$bin" run "$job" -o "$tmp/keep.h5" 2>"$tmp/st.err" || rc=$?
[ "$rc" = 0 ] && grep -q "already the complete cube" "$tmp/st.err" || { cat "$tmp/st.err"; fail "complete cube: $rc"; }
cmp -s "$tmp/ref.h5" "$tmp/keep.h5" || fail "rerunning a complete job touched the cube"
echo "garbage" >"$tmp/junk.h5"
rc=0; "$bin" run "$job" -o "$tmp/junk.h5" --quiet 2>"$tmp/st.err" || rc=$?
[ "$rc" = 1 ] && grep -q "not a readable isosweep cube" "$tmp/st.err" || { cat "$tmp/st.err"; fail "junk output: $rc"; }

# Records from files: change one sample between runs.
mkdir -p "$tmp/recs"
for i in 1 2 3; do
  awk -v i=$i 'BEGIN{for(k=0;k<400;k++) printf "%.3f %.6f\n", k*0.01, 0.3*sin(k*0.05*i)*exp(-k/200.0)}' \
    >"$tmp/recs/r$i.txt"
done
cat >"$tmp/files.job" <<EOF
[job]
name = files
[grid g]
C = 0, 50
K = 100
h1h0 = 0.5/0.4
mu0 = 0.01
r = 0
[records]
source = files
path = recs
format = txt2
unit = g
[levels]
pga = 0.1:1.0:0.1
[output]
checkpoint_interval = 0.1
EOF
"$bin" run "$tmp/files.job" -o "$tmp/f.h5" --quiet 2>"$tmp/f.err" || { cat "$tmp/f.err"; fail "files job"; }
ISW_DEBUG_KILL_AT=journal-complete "$bin" run "$tmp/files.job" -o "$tmp/g.h5" --quiet 2>/dev/null
[ -s "$tmp/g.h5.journal" ] || fail "files job: no journal after a kill"
sed -i '7s/ [-0-9.]*$/ 0.123456/' "$tmp/recs/r2.txt"
rc=0; "$bin" run "$tmp/files.job" -o "$tmp/g.h5" --quiet 2>"$tmp/f.err" || rc=$?
[ "$rc" = 1 ] && grep -q "records changed since the journal was started" "$tmp/f.err" ||
  { cat "$tmp/f.err"; fail "changed record with a journal: $rc"; }
rc=0; "$bin" run "$tmp/files.job" -o "$tmp/f.h5" --quiet 2>"$tmp/f.err" || rc=$?
[ "$rc" = 1 ] && grep -q "record 2 (.*) differs" "$tmp/f.err" ||
  { cat "$tmp/f.err"; fail "changed record with a complete cube: $rc"; }

# 6. Disk full and a read-only output directory.
mnt=$tmp/mnt
mkdir -p "$mnt"
if mount -t tmpfs -o size=200k tmpfs "$mnt" 2>/dev/null; then
  how="a 200 KiB tmpfs"
  trap 'umount "$mnt" 2>/dev/null; cleanup' EXIT
  cp "$tmp/f.h5" "$mnt/earlier.h5" # an earlier result that must survive
  rc=0; "$bin" run "$job" -o "$mnt/full.h5" --quiet 2>"$tmp/full.err" || rc=$?
  [ "$rc" = 1 ] && grep -q "No space left on device" "$tmp/full.err" ||
    { cat "$tmp/full.err"; fail "disk full: exit $rc"; }
  cmp -s "$tmp/f.h5" "$mnt/earlier.h5" || fail "disk full damaged an earlier result"
  [ ! -e "$mnt/full.h5" ] || fail "disk full: a cube appeared"
  mount -o remount,ro "$mnt"
  rc=0; "$bin" run "$job" -o "$mnt/full.h5" --quiet 2>"$tmp/ro.err" || rc=$?
  [ "$rc" = 1 ] && grep -qi "read-only\|not writable" "$tmp/ro.err" || { cat "$tmp/ro.err"; fail "read-only: exit $rc"; }
  mount -o remount,rw,size=24m "$mnt"
  "$bin" run "$job" -o "$mnt/full.h5" 2>"$tmp/full.err" || { cat "$tmp/full.err"; fail "resume after disk full"; }
  grep -q "resuming from" "$tmp/full.err" || fail "after disk full the run did not resume"
  compare "$mnt/full.h5" "resume after disk full"
  cmp -s "$tmp/f.h5" "$mnt/earlier.h5" || fail "the earlier result changed"
  umount "$mnt"
else
  how="ulimit -f 200 (no mount here), read-only directory not tested"
  rc=0; (trap '' XFSZ; ulimit -f 200; exec "$bin" run "$job" -o "$tmp/full.h5" --quiet) 2>"$tmp/full.err" || rc=$?
  [ "$rc" = 1 ] && grep -q "File too large" "$tmp/full.err" || { cat "$tmp/full.err"; fail "ulimit -f: exit $rc"; }
  "$bin" run "$job" -o "$tmp/full.h5" 2>"$tmp/full.err" || fail "resume after ulimit -f"
  compare "$tmp/full.h5" "resume after ulimit -f"
fi

[ -n "$quick" ] || [ "$kills" -ge 20 ] || fail "only $kills kills landed (need 20)"
echo "kill points ($kills):$points"
echo "max finished work lost by a kill: $maxlost analyses = $maxlost_s s of work (checkpoint_interval $interval s)"
echo "disk full simulated with $how"
echo "resume_crash: ok"
