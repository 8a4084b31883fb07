# slurm_cluster.sh - a private single-node Slurm (munged, slurmctld, slurmd) in one state
# directory, for tests/slurm_requeue.sh; sourced, not run. Follows ../shared/docs/local-slurm.md:
# everything lives in $ISW_SLURM_DIR (munge key and socket, slurm.conf, state, spool, logs), the
# node is "localhost", clients find the config through SLURM_CONF. Only the daemons started
# here are stopped, by the PIDs recorded in $ISW_SLURM_DIR/pids.
#
#   isw_slurm_install          0 when root and slurmctld/slurmd/munged are there (installs
#                              them with tools/deps --with-slurm); else prints why, returns 77
#   isw_slurm_start DIR        writes the config into DIR (new, empty, absolute) and starts the
#                              daemons; returns 0 once the node is idle, 1 (logs shown) if not
#   isw_slurm_stop             stops what isw_slurm_start started (slurmd, slurmctld, munged)
#   isw_slurm_wait SECONDS CMD...   polls CMD every 0.2 s; 1 after SECONDS

isw_slurm_wait() {
  local t=$1 end
  shift
  end=$(($(date +%s) + t))
  until "$@"; do
    [ "$(date +%s)" -lt "$end" ] || return 1
    sleep 0.2
  done
}

isw_slurm_install() {
  local need=0 b
  # slurmd runs jobs as their submitter by switching users: a private cluster needs root.
  if [ "$(id -u)" -ne 0 ]; then
    echo "skip: a private Slurm (slurmd) needs root"
    return 77
  fi
  for b in slurmctld slurmd munged mungekey sbatch scontrol; do
    command -v "$b" >/dev/null 2>&1 || need=1
  done
  [ $need = 0 ] && return 0
  if ! command -v apt-get >/dev/null 2>&1; then
    echo "skip: Slurm is not installed and there is no apt-get"
    return 77
  fi
  echo "slurm: installing slurmctld slurmd slurm-client munge (tools/deps --with-slurm)"
  if ! timeout 600 "$ISW_SOURCE_DIR/tools/deps" --with-slurm </dev/null; then
    echo "skip: installing Slurm failed (no registry?)"
    return 77
  fi
  for b in slurmctld slurmd munged mungekey sbatch scontrol; do
    command -v "$b" >/dev/null 2>&1 || { echo "skip: $b missing after the install"; return 77; }
  done
}

isw_slurm_start() {
  local R=$1
  export ISW_SLURM_DIR=$R
  mkdir -p "$R/munge" "$R/ctld" "$R/spool" "$R/log"
  : > "$R/pids"
  chmod 755 "$R" "$R/munge" # munged refuses a socket directory others cannot search
  local d=$R
  while d=$(dirname "$d"); [ "$d" != / ]; do
    [ "$(( 0$(stat -c %a "$d") & 1 ))" = 1 ] ||
      { echo "slurm: munged needs $d searchable by all (chmod o+x)"; return 1; }
  done
  mungekey --create --keyfile="$R/munge/munge.key" || return 1
  # The node as slurmd sees it (CPUs, sockets, cores, threads), named localhost, with a bit
  # less memory than detected (more would drain the node).
  local node mem
  node=$(slurmd -C 2>/dev/null | grep -m1 '^NodeName=') || { echo "slurm: slurmd -C failed"; return 1; }
  mem=$(sed -n 's/.*RealMemory=\([0-9]*\).*/\1/p' <<<"$node")
  node=$(sed -e 's/^NodeName=[^ ]*/NodeName=localhost NodeAddr=127.0.0.1/' \
             -e "s/RealMemory=[0-9]*/RealMemory=$((mem * 9 / 10))/" -e 's/ *UpTime=.*//' <<<"$node")
  # Ports: the standard ones unless taken (the doc found them free; a second private cluster
  # on the same machine would need others).
  local cport=${ISW_SLURM_PORT:-6817}
  sed "s|@R@|$R|g; s|@NODE@|$node|g; s|@CPORT@|$cport|g; s|@DPORT@|$((cport + 1))|g" \
    > "$R/slurm.conf" <<'EOF'
ClusterName=iswtest
SlurmctldHost=localhost(127.0.0.1)
SlurmUser=root
SlurmdUser=root
SlurmctldPort=@CPORT@
SlurmdPort=@DPORT@
AuthType=auth/munge
CredType=cred/munge
AuthInfo=socket=@R@/munge/munge.sock,cred_expire=30
StateSaveLocation=@R@/ctld
SlurmdSpoolDir=@R@/spool
SlurmctldPidFile=@R@/slurmctld.pid
SlurmdPidFile=@R@/slurmd.pid
SlurmctldLogFile=@R@/log/slurmctld.log
SlurmdLogFile=@R@/log/slurmd.log
MailProg=/bin/true
ProctrackType=proctrack/linuxproc
TaskPlugin=task/affinity
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
SchedulerType=sched/backfill
SchedulerParameters=sched_interval=5,bf_interval=5
MpiDefault=pmix
ReturnToService=2
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
KillWait=5
InactiveLimit=0
MinJobAge=300
@NODE@ State=UNKNOWN
PartitionName=debug Nodes=ALL Default=YES MaxTime=INFINITE State=UP
EOF
  export SLURM_CONF=$R/slurm.conf
  # ISW_SLURM_MARK marks the daemons and what they fork (slurmstepd), for the final sweep.
  ISW_SLURM_MARK=$R munged -F --key-file="$R/munge/munge.key" --socket="$R/munge/munge.sock" \
    --pid-file="$R/munge/munged.pid" --seed-file="$R/munge/munged.seed" \
    > "$R/log/munged.log" 2>&1 < /dev/null &
  local mpid=$!
  echo "munged $mpid" >> "$R/pids"
  if ! isw_slurm_wait 30 sh -c "[ -S '$R/munge/munge.sock' ] || ! kill -0 $mpid"; then
    echo "slurm: munged did not start"; cat "$R/log/munged.log"; return 1
  fi
  if ! kill -0 $mpid 2>/dev/null; then
    echo "slurm: munged did not start"; cat "$R/log/munged.log"; return 1
  fi
  ISW_SLURM_MARK=$R slurmctld -D -f "$SLURM_CONF" > "$R/log/slurmctld.out" 2>&1 < /dev/null &
  echo "slurmctld $!" >> "$R/pids"
  if ! isw_slurm_wait 30 sh -c 'scontrol ping 2>/dev/null | grep -q UP'; then
    echo "slurm: slurmctld did not come up"; tail -n 30 "$R/log/slurmctld.out" "$R/log/slurmctld.log"
    return 1
  fi
  ISW_SLURM_MARK=$R slurmd -D -N localhost -f "$SLURM_CONF" > "$R/log/slurmd.out" 2>&1 < /dev/null &
  echo "slurmd $!" >> "$R/pids"
  if ! isw_slurm_wait 30 sh -c '[ "$(sinfo -h -n localhost -o %T 2>/dev/null)" = idle ]'; then
    echo "slurm: the node did not become idle"; sinfo 2>&1
    tail -n 30 "$R/log/slurmd.out" "$R/log/slurmd.log"
    return 1
  fi
}

isw_slurm_stop() {
  local R=${ISW_SLURM_DIR:-}
  [ -n "$R" ] && [ -f "$R/pids" ] || return 0
  export SLURM_CONF=$R/slurm.conf
  # Jobs first: their slurmstepd would outlive slurmd. Then the daemons in reverse order.
  if scontrol ping 2>/dev/null | grep -q UP; then
    scancel --quiet --full --user="$(id -un)" 2>/dev/null || true
    isw_slurm_wait 30 sh -c '[ -z "$(squeue -h 2>/dev/null)" ]' ||
      echo "slurm: jobs still listed after scancel: $(squeue -h 2>&1)"
  fi
  local name pid d p
  for d in slurmd slurmctld munged; do
    while read -r name pid; do
      [ "$name" = "$d" ] || continue
      kill -TERM "$pid" 2>/dev/null || continue
      for _ in $(seq 150); do kill -0 "$pid" 2>/dev/null || break; sleep 0.1; done
      kill -0 "$pid" 2>/dev/null && kill -KILL "$pid" 2>/dev/null
      wait "$pid" 2>/dev/null || true
    done < "$R/pids"
  done
  : > "$R/pids"
  # Anything the daemons forked that is still there (a step daemon of a killed job).
  for p in /proc/[0-9]*; do
    pid=${p#/proc/}
    [ "$pid" != $$ ] || continue
    if tr '\0' '\n' 2>/dev/null < "$p/environ" | grep -qxF "ISW_SLURM_MARK=$R"; then
      echo "slurm: killing leftover $pid: $(tr '\0' ' ' < "$p/cmdline" 2>/dev/null)"
      kill -KILL "$pid" 2>/dev/null || true
    fi
  done
}
