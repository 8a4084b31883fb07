#!/usr/bin/env bash
# slurm_requeue.sh - isosweep under a real Slurm. Installs Slurm when it is missing
# (root and apt only; else skip, exit 77, with the reason), starts a private single-node
# cluster (tests/slurm_cluster.sh), and submits through the project's own slurm/submit and
# slurm/isosweep.sbatch:
#   1. jobs/demo.job with 2 tasks; `scontrol requeue` once the journal shows progress; the
#      requeued run (SLURM_RESTART_COUNT 1) resumes the journal and completes;
#   2. a longer variant of it (60 s or more on one core), 1 task, 1-minute limit: the time
#      limit's --signal=B:USR1 stops it (exit 75, a journal, no cube); a resubmission of the same command (1 task x 2
#      threads) resumes and completes it;
#   3. the same with --self-requeue, alongside case 2: the job requeues itself after the
#      signal, and its next run (given a longer limit) resumes and completes it;
#   4. the demo with --launcher mpirun: SIGUSR1 to the batch shell (scancel -b, as the time
#      limit sends it) stops it with exit 75; a resubmission (1 rank x 2 threads) completes it.
# Every cube must be bit-identical (/counts, /failed, /unsettled, /peaks) to plain local runs
# of the same jobs, and their threads placed as the template says. The daemons started here
# are stopped and their state removed whatever happens (trap). Every wait has a timeout and
# the whole script a deadline well inside the ctest TIMEOUT. About 4 minutes on 2 cores (227 to 290 s measured).
set -euo pipefail
bin=${ISW_BIN:?}
src=${ISW_SOURCE_DIR:?}
py=/usr/bin/python3
$py -c 'import h5py, numpy' 2>/dev/null || { echo "skip: no /usr/bin/python3 with h5py and numpy"; exit 77; }
t_start=$(date +%s)
deadline=$((t_start + ${ISW_SLURM_TEST_BUDGET:-1200}))
. "$src/tests/slurm_cluster.sh"

# ---- install, then a private cluster ----
rc=0; isw_slurm_install || rc=$?
[ $rc = 0 ] || exit $rc
echo "slurm: $(slurmctld -V) ($(( $(date +%s) - t_start )) s to here)"

refpid=
tmp=$(mktemp -d /tmp/isw-slurm.XXXXXX)
chmod 755 "$tmp" # munged's socket directory must be searchable all the way up
cleanup() {
  local rc=$?
  trap - EXIT INT TERM
  if [ -n "${refpid:-}" ] && kill -0 "$refpid" 2>/dev/null; then # a local reference run
    kill -TERM "$refpid" 2>/dev/null
    wait "$refpid" 2>/dev/null || true
  fi
  isw_slurm_stop || true
  if [ $rc != 0 ] && [ $rc != 77 ] && [ -d "$tmp" ]; then
    for f in "$tmp"/*.log "$tmp"/slurm/log/slurmctld.log "$tmp"/slurm/log/slurmd.log; do
      [ -f "$f" ] && { echo "---- $f (last lines)"; tail -n 25 "$f"; }
    done
  fi
  rm -rf "$tmp"
  exit $rc
}
trap cleanup EXIT
trap 'exit 1' INT TERM HUP

# A free pair of ports (another cluster may run on this machine).
port=6817
if command -v ss >/dev/null; then
  while [ -n "$(ss -ltnH "( sport = :$port or sport = :$((port + 1)) )")" ]; do
    port=$((port + 2))
    [ $port -lt 6917 ] || { echo "skip: no free port pair in 6817..6916"; exit 77; }
  done
fi
export ISW_SLURM_PORT=$port
isw_slurm_start "$tmp/slurm" || { echo "FAIL: the private Slurm did not start"; exit 1; }
echo "slurm: cluster up on ports $port/$((port + 1)) ($(( $(date +%s) - t_start )) s)"

fail() { echo "FAIL: $*"; exit 1; }
# wait_for SECONDS WHAT CMD...: poll CMD, fail with WHAT after SECONDS or at the deadline.
wait_for() {
  local t=$1 what=$2 now
  shift 2
  now=$(date +%s)
  [ $((now + t)) -le $deadline ] || t=$((deadline - now))
  [ "$t" -gt 0 ] || fail "out of time budget before: $what"
  isw_slurm_wait "$t" "$@" || fail "timed out after ${t}s: $what"
}
field() { # JOBID FIELD: one field of scontrol show job
  scontrol show job "$1" 2>/dev/null | tr ' ' '\n' | sed -n "s/^$2=//p" | head -n 1
}
job_gone() { [ -z "$(squeue -h -j "$1" 2>/dev/null)" ]; }
running() { [ "$(field "$1" JobState)" = RUNNING ]; }
journal_has_items() { # FILE N: at least N item records (header 104 bytes)
  [ "$(stat -c %s "$1" 2>/dev/null || echo 0)" -gt $((104 + $2 * 10272)) ]
}
submit() { "$src/slurm/submit" --isosweep "$bin" --progress 1 "$@"; }
same_cube() { # A B
  $py "$src/tests/resume_compare.py" "$1" "$2" || fail "$1 differs from the local run $2"
  $py - "$1" "$2" <<'PY' || fail "job hash differs"
import sys, h5py
a, b = (h5py.File(p, "r") for p in sys.argv[1:3])
assert a.attrs["job_hash"] == b.attrs["job_hash"], (a.attrs["job_hash"], b.attrs["job_hash"])
PY
}
binding() { # CUBE: /run/binding
  $py -c 'import sys, h5py; b = h5py.File(sys.argv[1], "r")["run/binding"][()]; print(b.decode() if isinstance(b, bytes) else b)' "$1"
}
two_cores() { # CUBE WHO: one rank whose two threads ran on two different cores (PUs)
  local b
  b=$(binding "$1")
  echo "$b"
  $py - "$b" <<'PY' || fail "$2: the rank's two threads are not on two cores"
import re, sys
m = re.fullmatch(r"rank 0: cpuset (\S+), 2 threads \(OMP_NUM_THREADS\): t0 core \d+ \(PU (\d+)\), "
                 r"t1 core \d+ \(PU (\d+)\) \[OMP_PROC_BIND\]; host \S+", sys.argv[1].strip())
assert m and m.group(2) != m.group(3), m
PY
}

# The jobs. checkpoint_interval (not part of the job hash) at 2 s makes the journal show
# progress early. long.job has more levels (the paper's 100, or 200, 400, 800 levels: at
# least 60 s on one core by isosweep check's estimate) so that its run outlasts the
# time-limit signal however fast the kernel has become.
sed 's/^peaks = yes$/peaks = yes\ncheckpoint_interval = 2/' "$src/jobs/demo.job" > "$tmp/demo.job"
grep -q '^checkpoint_interval = 2$' "$tmp/demo.job" || fail "demo.job has no 'peaks = yes' line"
step=$("$bin" check --json "$src/jobs/demo.job" | $py -c '
import json, os, sys
j = json.load(sys.stdin)
aps1 = j["analyses"] / (j["estimated_s"] * os.cpu_count())  # analyses/s on one core
for levels, step in ((100, "0.01"), (200, "0.005"), (400, "0.0025"), (800, "0.00125")):
    if j["cases"] * j["records"] * levels >= 60 * aps1:
        break
print(step)') || fail "isosweep check --json demo.job"
# long.job keeps demo.job's constant-law grid only: the variable-law cases always run their full
# tail, and with them case 3 did not requeue within its window on a loaded 2-core machine.
sed -e "s/^pga *=.*/pga = $step:1.00:$step/" -e '/^\[grid section7\]/,/^$/d' "$tmp/demo.job" > "$tmp/long.job"
grep -q "^pga = $step:1.00:$step\$" "$tmp/long.job" || fail "demo.job has no pga line"
echo "slurm: long.job: $("$bin" check --no-estimate "$tmp/long.job" | grep -E '^(levels|analyses)' | tr -s ' \n' ' ')"

# The references: plain local runs of the unmodified demo job (now, beside case 1's first
# run) and of long.job (while case 1 waits to restart). The cube does not depend on ranks,
# threads or timing, so sharing the cores changes nothing but the times.
"$bin" run "$src/jobs/demo.job" -o "$tmp/ref-demo.h5" --quiet </dev/null &
refpid=$!

# ---- case 1: scontrol requeue in the middle ----
t1=$(date +%s)
id=$(submit "$tmp/demo.job" -o "$tmp/demo.h5" --tasks 2 --threads 1 --time 10 --name req)
[[ $id =~ ^[0-9]+$ ]] || fail "submit printed '$id', not a job ID"
grep -q -- '--signal=B:USR1@120' "$tmp/demo.sbatch" || fail "the written script has no --signal"
wait_for 60 "job $id starts" running "$id"
wait_for 120 "job $id's journal shows progress" journal_has_items "$tmp/demo.h5.journal" 3
[ ! -e "$tmp/demo.h5" ] || fail "the sweep finished before the requeue (too fast?)"
scontrol requeue "$id" || fail "scontrol requeue $id"
echo "slurm: requeued job $id at $(stat -c %s "$tmp/demo.h5.journal") journal bytes"
wait "$refpid" || fail "local reference run of demo.job"
"$bin" run "$tmp/long.job" -o "$tmp/ref-long.h5" --quiet </dev/null &
refpid=$!
restarted_and_gone() { [ "$(field "$1" Restarts)" = 1 ] && job_gone "$1"; }
wait_for 240 "job $id restarts and ends" restarted_and_gone "$id"
state=$(field "$id" JobState) ec=$(field "$id" ExitCode)
log=$tmp/demo.log
cat "$log"
[ "$state" = COMPLETED ] && [ "$ec" = 0:0 ] || fail "job $id ended $state, exit $ec"
grep -q "start: restart count 0," "$log" || fail "no first run in the log"
grep -q "interrupted by SIGTERM" "$log" || fail "the first run was not stopped by the requeue's SIGTERM"
grep -q "start: restart count 1," "$log" || fail "no restarted run (SLURM_RESTART_COUNT 1) in the log"
grep -Eq "resuming from .*: [1-9][0-9]* of [0-9]+ work items" "$log" || fail "the restarted run did not resume the journal"
grep -q "done: .* is complete (restart count 1)" "$log" || fail "no completion in the log"
[ ! -e "$tmp/demo.h5.journal" ] || fail "the journal is still there"
same_cube "$tmp/demo.h5" "$tmp/ref-demo.h5"
b=$(binding "$tmp/demo.h5")
echo "$b"
# One rank per core: srun's --cpu-bind=cores and OMP_PLACES agree with isosweep's placement.
$py - "$b" <<'PY' || fail "the ranks are not on one core each"
import re, sys
one = r"rank (\d): cpuset (\d+), 1 thread \(OMP_NUM_THREADS\): t0 core \d+ \(PU \2\) \[OMP_PROC_BIND\]; host \S+"
m = [re.fullmatch(one, l.strip()) for l in sys.argv[1].splitlines()]
assert len(m) == 2 and all(m), m
assert m[0].group(2) != m[1].group(2)
PY
echo "slurm: case 1 (requeue) ok in $(( $(date +%s) - t1 )) s"

# ---- case 2: the time limit's --signal, then a resubmission ----
wait "$refpid" || fail "local reference run of long.job"
t2=$(date +%s)
# --time 1 with --grace 45: SIGUSR1 is due 15 s after the start. slurmctld sends it at one of
# its time-limit checks (every 30 s), at most about 30 s late and possibly early (sbatch(1):
# "up to 60 seconds earlier"): 6 to 30 s in was seen, always within 45 s, while the sweep
# runs for 60 s or more on one core.
sub2=(--tasks 1 --time 1 --grace 45 --name lim)
id=$(submit "$tmp/long.job" -o "$tmp/long.h5" "${sub2[@]}" --threads 1)
[[ $id =~ ^[0-9]+$ ]] || fail "submit printed '$id', not a job ID"
# Case 3 at the same time on the other core: the same, but --self-requeue.
id3=$(submit "$tmp/long.job" -o "$tmp/self.h5" "${sub2[@]}" --threads 1 --self-requeue --name self)
[[ $id3 =~ ^[0-9]+$ ]] || fail "submit printed '$id3', not a job ID"
wait_for 150 "job $id ends" job_gone "$id"
state=$(field "$id" JobState) ec=$(field "$id" ExitCode)
log=$tmp/long.log
cat "$log"
[ -e "$tmp/long.h5" ] && fail "job $id finished the sweep before the time-limit signal (make long.job longer)"
[ "$state" = FAILED ] && [ "$ec" = 75:0 ] || fail "job $id ended $state, exit $ec (expected FAILED, 75:0)"
grep -q "interrupted by SIGUSR1" "$log" || fail "the run was not stopped by SIGUSR1"
grep -q "submit the same command again" "$log" || fail "no resubmission hint in the log"
journal_has_items "$tmp/long.h5.journal" 1 || fail "no progress in the journal"
echo "slurm: interrupted at $(stat -c %s "$tmp/long.h5.journal") journal bytes"
# Case 3 requeues itself; its next run gets a longer limit (root may change a job's limit).
log3=$tmp/self.log
wait_for 120 "job $id3 requeues itself" sh -c "[ \"\$(scontrol show job $id3 | grep -o 'Restarts=[0-9]*')\" = Restarts=1 ]"
grep -q "interrupted by SIGUSR1" "$log3" && grep -q "requeueing itself" "$log3" ||
  { cat "$log3"; fail "job $id3 did not requeue itself after SIGUSR1"; }
[ ! -e "$tmp/self.h5" ] || fail "job $id3 finished before the time-limit signal"
scontrol update JobId="$id3" TimeLimit=10 || fail "scontrol update JobId=$id3 TimeLimit=10"
id2=$(submit "$tmp/long.job" -o "$tmp/long.h5" "${sub2[@]}" --threads 2 --time 10)
[[ $id2 =~ ^[0-9]+$ ]] && [ "$id2" != "$id" ] || fail "resubmission printed '$id2'"
wait_for 240 "job $id2 ends" job_gone "$id2"
state=$(field "$id2" JobState) ec=$(field "$id2" ExitCode)
tail -n 8 "$log"
[ "$state" = COMPLETED ] && [ "$ec" = 0:0 ] || fail "job $id2 ended $state, exit $ec"
grep -Eq "resuming from .*: [1-9][0-9]* of [0-9]+ work items" "$log" || fail "the resubmission did not resume the journal"
grep -q "job $id2: done: .* is complete" "$log" || fail "no completion in the log"
same_cube "$tmp/long.h5" "$tmp/ref-long.h5"
two_cores "$tmp/long.h5" "srun 1x2"
echo "slurm: case 2 (time limit, resubmission) ok in $(( $(date +%s) - t2 )) s"

# ---- case 3: the time limit's --signal with --self-requeue ----
wait_for 300 "job $id3 ends" job_gone "$id3"
state=$(field "$id3" JobState) ec=$(field "$id3" ExitCode)
cat "$log3"
[ "$state" = COMPLETED ] && [ "$ec" = 0:0 ] || fail "job $id3 ended $state, exit $ec"
grep -q "start: restart count 1," "$log3" || fail "no restarted run of job $id3"
grep -Eq "resuming from .*: [1-9][0-9]* of [0-9]+ work items" "$log3" || fail "job $id3 did not resume"
grep -q "done: .* is complete (restart count 1)" "$log3" || fail "job $id3: no completion"
same_cube "$tmp/self.h5" "$tmp/ref-long.h5"
echo "slurm: case 3 (time limit, self-requeue) ok; cases 2 and 3 in $(( $(date +%s) - t2 )) s"

# ---- case 4: the mpirun launcher; SIGUSR1 as the time limit sends it (scancel -b) ----
t4=$(date +%s)
sub4=(--launcher mpirun --time 10 --name mpirun)
id=$(submit "$tmp/demo.job" -o "$tmp/mpirun.h5" "${sub4[@]}" --tasks 2 --threads 1)
[[ $id =~ ^[0-9]+$ ]] || fail "submit printed '$id', not a job ID"
wait_for 60 "job $id starts" running "$id"
wait_for 120 "job $id's journal shows progress" journal_has_items "$tmp/mpirun.h5.journal" 3
scancel -b -s USR1 "$id" || fail "scancel -b -s USR1 $id"
wait_for 120 "job $id ends" job_gone "$id"
state=$(field "$id" JobState) ec=$(field "$id" ExitCode)
log=$tmp/mpirun.log
cat "$log"
[ ! -e "$tmp/mpirun.h5" ] || fail "job $id finished before the signal"
[ "$state" = FAILED ] && [ "$ec" = 75:0 ] || fail "job $id ended $state, exit $ec (expected FAILED, 75:0)"
grep -q "launcher mpirun" "$log" && grep -q "interrupted by SIGUSR1" "$log" ||
  fail "job $id: not mpirun, or not stopped by SIGUSR1"
# The resubmission as 1 rank x 2 threads (mpirun --map-by slot:PE=2).
id2=$(submit "$tmp/demo.job" -o "$tmp/mpirun.h5" "${sub4[@]}" --tasks 1 --threads 2)
wait_for 180 "job $id2 ends" job_gone "$id2"
state=$(field "$id2" JobState) ec=$(field "$id2" ExitCode)
tail -n 6 "$log"
[ "$state" = COMPLETED ] && [ "$ec" = 0:0 ] || fail "job $id2 ended $state, exit $ec"
grep -Eq "resuming from .*: [1-9][0-9]* of [0-9]+ work items" "$log" || fail "job $id2 did not resume"
same_cube "$tmp/mpirun.h5" "$tmp/ref-demo.h5"
two_cores "$tmp/mpirun.h5" mpirun
echo "slurm: case 4 (mpirun, SIGUSR1, resubmission) ok in $(( $(date +%s) - t4 )) s"
echo "slurm_requeue: ok in $(( $(date +%s) - t_start )) s"
