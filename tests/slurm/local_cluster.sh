#!/usr/bin/env bash
# A one-node Slurm cluster on the loopback address, every file of it in one
# folder: source this file, then `cluster_start DIR` (writes DIR/slurm.conf
# and a munge key, starts munged, slurmctld and slurmd as our own processes,
# exports SLURM_CONF, waits until the node takes jobs) and `cluster_stop DIR`
# (stops each daemon by the PID it recorded, then removes DIR). No systemd,
# no cgroups, no file outside DIR; ports are picked free at start.
#   ASAA_SLURM_CPUS  CPUs of the node (default 2)

# a free TCP port on 127.0.0.1
cluster_free_port() {
  python3 -c 'import socket; s = socket.socket(); s.bind(("127.0.0.1", 0)); print(s.getsockname()[1])'
}

# waits up to $2 s for the command $3... to succeed (each try at most 5 s)
cluster_wait() {
  local what=$1 seconds=$2
  shift 2
  local deadline=$((SECONDS + seconds))
  while ((SECONDS < deadline)); do
    if timeout 5 "$@" >/dev/null 2>&1; then return 0; fi
    sleep 0.2
  done
  echo "local_cluster: $what did not come up within ${seconds} s" >&2
  return 1
}

# the PID recorded in file $1 (empty when there is none)
cluster_pid() { [[ -s "$1" ]] && tr -dc '0-9' <"$1" || true; }

cluster_start() {
  local dir=$1 cpus=${ASAA_SLURM_CPUS:-2}
  mkdir -p "$dir"/{state,spool,log,munge}
  chmod 700 "$dir" "$dir/munge"
  local user ctld_port slurmd_port
  user=$(id -un)
  ctld_port=$(cluster_free_port)
  slurmd_port=$(cluster_free_port)
  while [[ "$slurmd_port" == "$ctld_port" ]]; do slurmd_port=$(cluster_free_port); done

  # munge: our own key, socket, database and log
  head -c 1024 /dev/urandom >"$dir/munge/munge.key"
  chmod 400 "$dir/munge/munge.key"
  local munge_socket="$dir/munge/munge.socket"
  munged --force --socket="$munge_socket" --key-file="$dir/munge/munge.key" \
    --pid-file="$dir/munge/munged.pid" --log-file="$dir/munge/munged.log" \
    --seed-file="$dir/munge/munged.seed" || { echo "local_cluster: munged did not start ($dir/munge/munged.log)" >&2; return 1; }
  cluster_wait "munged" 10 test -S "$munge_socket" || return 1

  cat >"$dir/slurm.conf" <<CONF
# a one-node cluster on 127.0.0.1 (tests/slurm/local_cluster.sh)
ClusterName=asaalocal
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$ctld_port
SlurmdPort=$slurmd_port
SlurmUser=$user
SlurmdUser=$user
AuthType=auth/munge
AuthInfo=socket=$munge_socket
CredType=cred/munge
StateSaveLocation=$dir/state
SlurmdSpoolDir=$dir/spool
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SwitchType=switch/none
MpiDefault=none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
JobCompType=jobcomp/none
ReturnToService=2
SchedulerType=sched/backfill
SlurmctldTimeout=30
SlurmdTimeout=30
InactiveLimit=0
MinJobAge=2
KillWait=5
PlugStackConfig=$dir/plugstack.conf
NodeName=localhost NodeAddr=127.0.0.1 NodeHostname=localhost CPUs=$cpus State=UNKNOWN
PartitionName=local Nodes=localhost Default=YES MaxTime=INFINITE State=UP
CONF
  : >"$dir/plugstack.conf"
  export SLURM_CONF="$dir/slurm.conf"

  # -i: ignore any state a previous cluster left (there is none: DIR is new)
  slurmctld -f "$SLURM_CONF" -i || { echo "local_cluster: slurmctld did not start ($dir/log/slurmctld.log)" >&2; return 1; }
  cluster_wait "slurmctld" 30 scontrol ping || return 1
  slurmd -f "$SLURM_CONF" -N localhost || { echo "local_cluster: slurmd did not start ($dir/log/slurmd.log)" >&2; return 1; }
  cluster_wait "the node" 60 bash -c 'sinfo -h -N -o %t | grep -qE "^(idle|mix|alloc)"' || {
    sinfo -N >&2 || true
    tail -n 20 "$dir/log/slurmd.log" "$dir/log/slurmctld.log" >&2 || true
    return 1
  }
}

# cancels the jobs left in the cluster, stops the daemons of DIR by their
# recorded PIDs (TERM, then KILL), removes DIR
cluster_stop() {
  local dir=$1 f pid i
  [[ -d "$dir" ]] || return 0
  # jobs still there (a test that failed or was stopped): cancel them first, so
  # no job's processes outlive the daemons
  if [[ -s "$dir/slurmctld.pid" ]] && kill -0 "$(cluster_pid "$dir/slurmctld.pid")" 2>/dev/null; then
    if [[ -n "$(SLURM_CONF="$dir/slurm.conf" squeue --noheader --format=%i 2>/dev/null)" ]]; then
      SLURM_CONF="$dir/slurm.conf" scancel --user="$(id -un)" 2>/dev/null || true
      for ((i = 0; i < 75; ++i)); do
        [[ -z "$(SLURM_CONF="$dir/slurm.conf" squeue --noheader --format=%i 2>/dev/null)" ]] && break
        sleep 0.2
      done
    fi
  fi
  for f in "$dir/slurmd.pid" "$dir/slurmctld.pid" "$dir/munge/munged.pid"; do
    pid=$(cluster_pid "$f")
    [[ -n "$pid" ]] || continue
    kill -TERM "$pid" 2>/dev/null || continue
    for ((i = 0; i < 50; ++i)); do
      kill -0 "$pid" 2>/dev/null || break
      sleep 0.2
    done
    kill -KILL "$pid" 2>/dev/null || true
  done
  rm -rf "$dir"
}
