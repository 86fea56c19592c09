#!/bin/bash
# A real one-node Slurm cluster in a scratch folder (Debian's slurm-wlm and munge; shared/docs/local-slurm.md):
# its own munged socket, slurm.conf, ports, spool and state folders, so that it disturbs nothing else on the
# machine. Source it, then: slurm_start <folder> (sets SLURM_CONF, returns 77 with a message when a tool is
# missing) ... slurm_stop. Every daemon is stopped by its own pid file.
slurm_missing() {
  local t
  for t in munged munge slurmctld slurmd sbatch sinfo squeue; do
    command -v "$t" > /dev/null 2>&1 || [ -x "/usr/sbin/$t" ] || { echo "$t"; return; }
  done
  [ -r /etc/munge/munge.key ] || echo "/etc/munge/munge.key"
}

slurm_start() {
  SLURM_DIR=$1
  local missing
  missing=$(slurm_missing)
  if [ -n "$missing" ]; then
    echo "SKIP: no $missing (install slurm-wlm and munge: bash tools/deps.sh)"
    return 77
  fi
  export PATH=$PATH:/usr/sbin
  mkdir -p "$SLURM_DIR"/{state,spool,log,munge} || return 1
  chmod 700 "$SLURM_DIR/munge"
  [ "$(id -u)" -eq 0 ] && chown munge: "$SLURM_DIR/munge" 2> /dev/null
  MUNGE_SOCKET=$SLURM_DIR/munge/munge.sock
  munged --force --socket="$MUNGE_SOCKET" --pid-file="$SLURM_DIR/munge/munged.pid" \
    --log-file="$SLURM_DIR/log/munged.log" --seed-file="$SLURM_DIR/munge/munge.seed" \
    --key-file=/etc/munge/munge.key > "$SLURM_DIR/log/munged.out" 2>&1 || { echo "FAIL: munged did not start"; cat "$SLURM_DIR/log/munged.out"; return 1; }
  munge -S "$MUNGE_SOCKET" -n | unmunge -S "$MUNGE_SOCKET" > /dev/null 2>&1 || { echo "FAIL: munge does not work"; return 1; }
  local host mem port
  host=$(hostname -s)
  mem=$(awk '/MemTotal/ { printf "%d", $2 / 1024 * 0.8 }' /proc/meminfo)
  port=$((20000 + RANDOM % 20000))  # ports of our own: another cluster on the machine keeps its 6817/6818
  export SLURM_CONF=$SLURM_DIR/slurm.conf
  cat > "$SLURM_CONF" << CONF
ClusterName=hditest
SlurmctldHost=$host
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
AuthInfo=socket=$MUNGE_SOCKET
CredType=cred/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
StateSaveLocation=$SLURM_DIR/state
SlurmdSpoolDir=$SLURM_DIR/spool
SlurmctldPidFile=$SLURM_DIR/slurmctld.pid
SlurmdPidFile=$SLURM_DIR/slurmd.pid
SlurmctldLogFile=$SLURM_DIR/log/slurmctld.log
SlurmdLogFile=$SLURM_DIR/log/slurmd.log
ReturnToService=2
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
NodeName=$host CPUs=$(nproc) RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
  slurmctld -f "$SLURM_CONF" || { echo "FAIL: slurmctld did not start"; tail "$SLURM_DIR/log/slurmctld.log"; return 1; }
  slurmd -f "$SLURM_CONF" || { echo "FAIL: slurmd did not start"; tail "$SLURM_DIR/log/slurmd.log"; return 1; }
  local k
  for ((k = 0; k < 300; k++)); do  # the node idle within 30 s
    sinfo -h -o %t 2> /dev/null | grep -q idle && return 0
    sleep 0.1
  done
  echo "FAIL: the Slurm node is not idle after 30 s: $(sinfo 2>&1)"
  tail -5 "$SLURM_DIR/log/slurmctld.log" "$SLURM_DIR/log/slurmd.log"
  return 1
}

slurm_stop() {
  local f pid k
  for f in "$SLURM_DIR/slurmd.pid" "$SLURM_DIR/slurmctld.pid" "$SLURM_DIR/munge/munged.pid"; do
    [ -f "$f" ] || continue
    pid=$(cat "$f")
    [ -n "$pid" ] || continue
    kill -TERM "$pid" 2> /dev/null
    for ((k = 0; k < 100; k++)); do kill -0 "$pid" 2> /dev/null || break; sleep 0.1; done
    kill -0 "$pid" 2> /dev/null && kill -KILL "$pid" 2> /dev/null
  done
  return 0
}
