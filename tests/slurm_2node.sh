#!/usr/bin/env bash
# slurm_2node.sh - isosweep on a two-node Slurm cluster built on this machine: nodes n1 and n2
# (and the controller, ctl) are process trees in their own UTS and network namespaces, joined
# by veth pairs to a private bridge; the file system and munge are shared. Root only (else
# skipped, exit 77); Slurm is installed when missing (tests/slurm_cluster.sh). One rank per
# node, through slurm/submit, every cube compared bit for bit with a local run:
#   a. the plain run with srun --mpi=pmix, and with mpirun inside the allocation; the cube's
#      /run/binding names both hosts;
#   b. a node failure mid-run (n2's slurmd and its tasks SIGKILLed, n2 marked down): the
#      requeued job (elastic, 1-2 nodes) restarts on n1 alone and resumes the journal;
#   c. a network partition of n1, the node of rank 0 and the batch script: the requeued job
#      runs on n2 and takes over the lock of the stale incarnation, which keeps running on n1
#      and stops without writing once it finds the lock lost;
#   d. srun and SIGTERM, SIGINT (from Slurm: scancel --signal) and SIGUSR1 (to srun): exit 75.
# Everything started here (namespaces, bridge, daemons) is stopped by PID; traffic stays on
# the bridge between these namespaces and the root namespace.
set -euo pipefail
bin=${ISW_BIN:?}
src=${ISW_SOURCE_DIR:?}
py=/usr/bin/python3
$py -c 'import h5py, numpy' 2>/dev/null || { echo "skip: no /usr/bin/python3 with h5py and numpy"; exit 77; }
t_start=$(date +%s)
deadline=$((t_start + ${ISW_SLURM_TEST_BUDGET:-900}))
. "$src/tests/slurm_cluster.sh"
rc=0; isw_slurm_install || rc=$?
[ $rc = 0 ] || exit $rc
for b in unshare nsenter ip ss; do
  command -v $b >/dev/null || { echo "skip: $b missing"; exit 77; }
done
# Jobs take the environment: the tests' single-node Open MPI settings would keep the ranks
# on loopback.
unset OMPI_MCA_btl OMPI_MCA_oob_tcp_if_include OMPI_MCA_rmaps_base_oversubscribe
NET=10.254.$((100 + $$ % 100))
BR=isw$$
R=$(mktemp -d /tmp/isw-2n.XXXXXX)
chmod 755 "$R"
mkdir -p -m 755 "$R/munge" "$R/ctld" "$R/log" "$R/run" "$R/pid" "$R/work"
for n in n1 n2; do mkdir -p -m 755 "$R/spool/$n" "$R/tmp/$n"; done
export SLURM_CONF=$R/slurm.conf
ip_of() { case $1 in root) echo "$NET.1" ;; ctl) echo "$NET.2" ;; n1) echo "$NET.11" ;; n2) echo "$NET.12" ;; esac; }
alive() { local s; s=$(awk '{print $3}' "/proc/$1/stat" 2>/dev/null) && [ -n "$s" ] && [ "$s" != Z ]; }
netns() { ps -o netns= -p "$1" 2>/dev/null | tr -d ' '; }
in_node() { # PIDs in node N's network namespace, except its holder
  local h ns
  h=$(cat "$R/pid/holder.$1" 2>/dev/null) || return 0
  alive "$h" || return 0
  ns=$(netns "$h")
  case $ns in '' | *[!0-9]*) return 0 ;; esac
  [ "$ns" = "$(netns $$)" ] && return 0
  ps -eo pid=,netns= | awk -v ns="$ns" -v h="$h" '$2 == ns && $1 != h && $1 > 1 {print $1}'
}
stop_pid() { # PID NAME: TERM, then KILL, only if it is still NAME
  local p=$1
  alive "$p" || return 0
  [ "$(cat "/proc/$p/comm" 2>/dev/null)" = "$2" ] || return 0
  kill -TERM "$p" 2>/dev/null || true
  for _ in $(seq 100); do alive "$p" || break; sleep 0.1; done
  alive "$p" && kill -KILL "$p" 2>/dev/null || true
  wait "$p" 2>/dev/null || true
}
teardown() {
  local p n
  for n in n1 n2; do p=$(cat "$R/pid/slurmd.$n" 2>/dev/null) && stop_pid "$p" slurmd; done
  for n in n1 n2; do
    p=$(in_node $n | tr '\n' ' ')
    [ -z "$p" ] || kill -KILL $p 2>/dev/null || true
  done
  p=$(cat "$R/pid/slurmctld" 2>/dev/null) && stop_pid "$p" slurmctld
  p=$(cat "$R/pid/munged" 2>/dev/null) && stop_pid "$p" munged
  for n in ctl n1 n2; do p=$(cat "$R/pid/holder.$n" 2>/dev/null) && stop_pid "$p" sleep; done
  ip link show "$BR" >/dev/null 2>&1 && ip link del "$BR" 2>/dev/null || true
  for n in ctl n1 n2; do ip link del "$BR$n" 2>/dev/null || true; done
}
cleanup() {
  local rc=$?
  trap - EXIT INT TERM
  teardown
  if [ $rc != 0 ] && [ $rc != 77 ]; then
    for f in "$R"/work/*.log "$R"/log/slurmctld.log; do
      [ -f "$f" ] && { echo "---- $f (last lines)"; tail -n 30 "$f"; }
    done
  fi
  rm -rf "$R"
  exit $rc
}
trap cleanup EXIT
trap 'exit 1' INT TERM HUP
fail() { echo "FAIL: $*"; exit 1; }
waitfor() { # SECONDS WHAT CMD...
  local t=$1 what=$2 end
  shift 2
  end=$(($(date +%s) + t))
  [ $end -le $deadline ] || end=$deadline
  until "$@" >/dev/null 2>&1; do
    [ "$(date +%s)" -lt $end ] || fail "timed out ($t s): $what"
    sleep 0.2
  done
}

# ---- the cluster ----
t0=$(date +%s.%N)
mungekey --create --keyfile="$R/munge/munge.key"
cat > "$SLURM_CONF" <<EOF
ClusterName=isw2n
SlurmctldHost=ctl($(ip_of ctl))
SlurmUser=root
SlurmdUser=root
SlurmctldPort=6817
SlurmdPort=6818
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=$R/munge/munge.sock,cred_expire=10
StateSaveLocation=$R/ctld
SlurmdSpoolDir=$R/spool/%n
SlurmctldPidFile=$R/run/slurmctld.pid
SlurmdPidFile=$R/run/slurmd.%n.pid
SlurmctldLogFile=$R/log/slurmctld.log
SlurmdLogFile=$R/log/slurmd.%n.log
TmpFS=$R/tmp/%n
MailProg=/bin/true
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
SchedulerParameters=sched_interval=5,bf_interval=5
MpiDefault=pmix
ReturnToService=2
SlurmdTimeout=10
JobRequeue=1
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
KillWait=5
InactiveLimit=0
MinJobAge=300
NodeName=n1 NodeAddr=$(ip_of n1) CPUs=1 RealMemory=1000 State=UNKNOWN
NodeName=n2 NodeAddr=$(ip_of n2) CPUs=1 RealMemory=1000 State=UNKNOWN
PartitionName=debug Nodes=n1,n2 Default=YES MaxTime=INFINITE State=UP
EOF
ip link add "$BR" type bridge stp_state 0 forward_delay 0 || { echo "skip: cannot create a bridge"; exit 77; }
ip addr add "$(ip_of root)/24" dev "$BR"
ip link set "$BR" up
for n in ctl n1 n2; do
  unshare --uts --net -- sleep infinity < /dev/null > /dev/null 2>&1 &
  h=$!
  echo $h > "$R/pid/holder.$n"
  waitfor 10 "namespace $n" sh -c "[ \"\$(readlink /proc/$h/ns/net)\" != \"\$(readlink /proc/$$/ns/net)\" ] && [ \"\$(cat /proc/$h/comm)\" = sleep ]"
  nsenter -t $h -u -- hostname $n
  ip link add "$BR$n" type veth peer name eth0 netns $h
  ip link set "$BR$n" master "$BR" up
  nsenter -t $h -n -- sh -c "ip link set lo up && ip addr add $(ip_of $n)/24 dev eth0 && ip link set eth0 up"
done
munged -F --key-file="$R/munge/munge.key" --socket="$R/munge/munge.sock" \
  --pid-file="$R/munge/munged.pid" --seed-file="$R/munge/munged.seed" > "$R/log/munged.log" 2>&1 < /dev/null &
echo $! > "$R/pid/munged"
waitfor 30 "munged" test -S "$R/munge/munge.sock"
nsenter -t "$(cat "$R/pid/holder.ctl")" -u -n -- slurmctld -D -f "$SLURM_CONF" > "$R/log/slurmctld.out" 2>&1 < /dev/null &
echo $! > "$R/pid/slurmctld"
waitfor 30 "slurmctld" sh -c 'scontrol ping | grep -q UP'
node_start() {
  rm -rf "$R/spool/$1"/stepd.slurm.pmix.* "$R/spool/$1"/pmix.* "$R/tmp/$1"/spmix_appdir_*
  nsenter -t "$(cat "$R/pid/holder.$1")" -u -n -- slurmd -D -N "$1" -f "$SLURM_CONF" \
    >> "$R/log/slurmd.$1.out" 2>&1 < /dev/null &
  echo $! > "$R/pid/slurmd.$1"
}
node_start n1
node_start n2
idle() { [ "$(sinfo -h -N -o '%N %T' | sort | tr '\n' ' ')" = "n1 idle n2 idle " ]; }
waitfor 60 "both nodes idle" idle
echo "slurm_2node: $(slurmctld -V), two nodes idle in $($py -c "import sys,time; print(f'{time.time()-float(sys.argv[1]):.1f}')" "$t0") s"

# ---- jobs and the local reference ----
W=$R/work
sed -e 's/^pga *=.*/pga = 0.05:1.00:0.05/' -e 's/^peaks = yes$/peaks = yes\ncheckpoint_interval = 2/' \
  "$src/jobs/demo.job" > "$W/small.job"
grep -q '^checkpoint_interval = 2$' "$W/small.job" || fail "demo.job has no 'peaks = yes' line"
"$bin" run "$W/small.job" -o "$W/ref.h5" --quiet < /dev/null
field() { scontrol show job "$1" 2>/dev/null | tr ' ' '\n' | sed -n "s/^$2=//p" | head -n 1; }
gone() { [ -z "$(squeue -h -j "$1" 2>/dev/null)" ]; }
running() { [ "$(field "$1" JobState)" = RUNNING ]; }
items() { [ "$(stat -c %s "$1" 2>/dev/null || echo 0)" -gt $((104 + $2 * 5000)) ]; }
submit() { "$src/slurm/submit" --isosweep "$bin" --progress 1 --nodes 2 --tasks 2 --time 10 "$@"; }
same() { $py "$src/tests/resume_compare.py" "$1" "$W/ref.h5" || fail "$1 differs from the local run"; }
binding() { $py -c 'import sys, h5py; b = h5py.File(sys.argv[1], "r")["run/binding"][()]; print(b.decode() if isinstance(b, bytes) else b)' "$1"; }
ended_ok() { # ID: COMPLETED 0:0
  local s e
  s=$(field "$1" JobState) e=$(field "$1" ExitCode)
  [ "$s" = COMPLETED ] && [ "$e" = 0:0 ] || fail "job $1 ended $s, exit $e"
}
since() { echo $(($(date +%s) - $1)); }

# ---- a. plain runs: srun, then mpirun in the allocation ----
for l in srun mpirun; do
  t=$(date +%s)
  id=$(submit "$W/small.job" -o "$W/a-$l.h5" --launcher $l --name a-$l)
  waitfor 300 "job $id ($l) ends" gone "$id"
  ended_ok "$id"
  same "$W/a-$l.h5"
  b=$(binding "$W/a-$l.h5")
  echo "$b"
  grep -q "^rank 0: .*; host n1$" <<<"$b" && grep -q "^rank 1: .*; host n2$" <<<"$b" ||
    fail "$l: /run/binding does not show rank 0 on n1 and rank 1 on n2"
  echo "slurm_2node: a. $l, one rank per node: bit-identical in $(since $t) s"
done

# ---- b. n2 fails mid-run: the job restarts on n1 and resumes ----
t=$(date +%s)
elastic=(--sbatch-arg=--nodes=1-2 --sbatch-arg=--overcommit --sbatch-arg=--spread-job)
id=$(submit "$W/small.job" -o "$W/b.h5" "${elastic[@]}" --name b)
waitfor 60 "job $id starts" running "$id"
waitfor 120 "job $id's journal shows progress" items "$W/b.h5.journal" 3
[ "$(field "$id" NodeList)" = "n[1-2]" ] || fail "job $id is on $(field "$id" NodeList), not n[1-2]"
tk=$(date +%s)
p=$(in_node n2 | tr '\n' ' ')
kill -KILL $p
scontrol update nodename=n2 state=down reason=simulated_crash
echo "slurm_2node: b. killed n2's slurmd and tasks ($p) at $(stat -c %s "$W/b.h5.journal") journal bytes"
restarted() { [ "$(field "$1" Restarts)" = 1 ] && running "$1"; }
waitfor 120 "job $id restarts" restarted "$id"
tr=$(since $tk)
echo "slurm_2node: b. job $id running again ${tr} s after the crash, on $(field "$id" NodeList)"
waitfor 300 "job $id ends" gone "$id"
ended_ok "$id"
grep -Eq "resuming from .*: [1-9][0-9]* of [0-9]+ work items" "$W/b.log" || fail "b: the restarted run did not resume"
grep -q "took over the lock .* earlier run (restart 0) of this Slurm job $id" "$W/b.log" ||
  fail "b: the restart did not take over the first run's lock"
same "$W/b.h5"
node_start n2
waitfor 60 "n2 back" idle
echo "slurm_2node: b. node failure: restarted on n1 after $tr s, resumed, bit-identical ($(since $t) s)"

# ---- c. n1 (rank 0, the batch script) is cut off ----
t=$(date +%s)
id=$(submit "$W/small.job" -o "$W/c.h5" "${elastic[@]}" --name c)
waitfor 60 "job $id starts" running "$id"
waitfor 120 "job $id's journal shows progress" items "$W/c.h5.journal" 3
grep -q '^host=n1$' "$W/c.h5.lock" || fail "c: the lock is not n1's: $(head -3 "$W/c.h5.lock")"
ino=$(stat -c %i "$W/c.h5.journal")
tp=$(date +%s)
ip link set "${BR}n1" down
scontrol update nodename=n1 state=down reason=simulated_partition
echo "slurm_2node: c. n1 cut off at $(stat -c %s "$W/c.h5.journal") journal bytes"
waitfor 120 "job $id restarts" restarted "$id"
tr=$(since $tp)
echo "slurm_2node: c. job $id running again ${tr} s after the partition, on $(field "$id" NodeList)"
newlock() { grep -q '^host=n2$' "$W/c.h5.lock"; }
waitfor 60 "the restarted run takes the lock" newlock
tl=$(since $tp)
[ "$(stat -c %i "$W/c.h5.journal")" != "$ino" ] || fail "c: the journal was not moved to a new inode"
stale_said() { grep -q "writes nothing more" "$W/c.log"; }
waitfor 60 "the stale run on n1 stops" stale_said
ts=$(since $tp)
waitfor 300 "job $id ends" gone "$id"
ended_ok "$id"
grep -q "took over the lock .* earlier run (restart 0) of this Slurm job $id" "$W/c.log" ||
  fail "c: the restart did not take over the stale run's lock"
same "$W/c.h5"
ip link set "${BR}n1" up
scontrol update nodename=n1 state=resume 2>/dev/null || true
waitfor 90 "n1 back" idle
echo "slurm_2node: c. partition: restarted on n2 after $tr s, lock taken over at $tl s, the stale run stopped writing at $ts s; bit-identical ($(since $t) s)"

# ---- d. srun and signals ----
# SIGUSR1 to srun is passed on to the tasks. SIGTERM and SIGINT come from Slurm itself
# (scancel --signal, as requeue, preemption and time limits send them to the tasks). A SIGTERM
# to srun itself cancels the step instead: its tasks were SIGKILLed within 2.3 s (rank 0 001).
sed 's/^pga *=.*/pga = 0.01:1.00:0.01/' "$src/jobs/demo.job" > "$W/long.job"
for sig in TERM INT USR1; do
  rm -f "$W/d.h5.journal" "$W/d.status"
  srun -N2 -n2 --mpi=pmix -J d-$sig "$bin" run "$W/long.job" -o "$W/d.h5" --progress 0.5 \
    --status-file "$W/d.status" > "$W/d.out" 2>&1 & pid=$!
  for _ in $(seq 600); do grep -q "analyses (" "$W/d.out" && break; sleep 0.1; done
  if [ $sig = USR1 ]; then
    kill -USR1 $pid
  else
    scancel --signal=$sig "$(squeue -h -n d-$sig -o %i)"
  fi
  rc=0; wait $pid || rc=$?
  own=$(cat "$W/d.status" 2>/dev/null || echo none)
  echo "slurm_2node: d. srun, SIG$sig: srun exit $rc, rank 0 $own"
  [ "$own" = 075 ] && [ "$rc" = 75 ] || { cat "$W/d.out"; fail "d: SIG$sig: srun $rc, rank 0 $own (expected 75, 075)"; }
  [ ! -e "$W/d.h5" ] || fail "d: a cube after SIG$sig"
done
echo "slurm_2node: ok in $(since $t_start) s"
