# Sourced by the Slurm tests: a private single-node Slurm on localhost, everything (munge key and
# socket, slurm.conf, spool, logs, PID files) under one temporary folder, so it neither needs nor
# touches a system-wide munge or Slurm, and stops only what it started. Needs root (slurmd runs jobs
# as their user), Debian's slurm-wlm 22.05 and munge; no systemd.
#   smc_cluster_start DIR   -> exports SLURM_CONF; returns 77 (skip) when root or a daemon is missing
#   smc_cluster_stop        -> kills the daemons started, waits for them
smc_cluster_dir=""

smc_cluster_start() {
  local dir=$1 tool
  if [ "$(id -u)" -ne 0 ]; then echo "SKIP: the local Slurm needs root"; return 77; fi
  for tool in munged mungekey slurmctld slurmd sbatch sinfo; do
    command -v "$tool" >/dev/null || { echo "SKIP: $tool not found (Debian slurm-wlm, munge)"; return 77; }
  done
  smc_cluster_dir=$dir
  mkdir -p "$dir/munge" "$dir/spool/ctld" "$dir/spool/d" "$dir/log"
  chmod 700 "$dir/munge"
  chmod 755 "$dir"  # munged wants the socket's folders searchable by all
  mungekey -c -k "$dir/munge/munge.key"
  munged -f --socket="$dir/munge/sock" --key-file="$dir/munge/munge.key" --log-file="$dir/munge/log" \
    --pid-file="$dir/munge/pid" --seed-file="$dir/munge/seed" || { echo "munged failed to start"; return 1; }
  # Ports away from Slurm's defaults, so a real cluster on this machine is not disturbed.
  local port=$((20000 + RANDOM % 20000))
  cat >"$dir/slurm.conf" <<CONF
ClusterName=smcci
SlurmctldHost=localhost(127.0.0.1)
SlurmctldPort=$port
SlurmdPort=$((port + 1))
SlurmUser=root
AuthType=auth/munge
AuthInfo=socket=$dir/munge/sock
CredType=cred/munge
StateSaveLocation=$dir/spool/ctld
SlurmdSpoolDir=$dir/spool/d
SlurmctldPidFile=$dir/slurmctld.pid
SlurmdPidFile=$dir/slurmd.pid
SlurmctldLogFile=$dir/log/slurmctld.log
SlurmdLogFile=$dir/log/slurmd.log
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SchedulerType=sched/builtin
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
MpiDefault=none
$(slurmd -C | head -1) NodeAddr=127.0.0.1 State=UNKNOWN
PartitionName=ci Nodes=ALL Default=YES MaxTime=INFINITE State=UP
CONF
  export SLURM_CONF=$dir/slurm.conf
  slurmctld -f "$SLURM_CONF" || { echo "slurmctld failed: $(tail -5 "$dir/log/slurmctld.log")"; return 1; }
  slurmd -f "$SLURM_CONF" || { echo "slurmd failed: $(tail -5 "$dir/log/slurmd.log")"; return 1; }
  local i
  for ((i = 0; i < 100; ++i)); do  # up to 20 s for the node to register as idle
    if sinfo -h -o %t 2>/dev/null | grep -q idle; then return 0; fi
    sleep 0.2
  done
  echo "the node did not become idle:"; sinfo; tail -5 "$dir/log/slurmctld.log" "$dir/log/slurmd.log"
  return 1
}

# A zombie (an exited daemon nobody reaped: PID 1 in a container may not) counts as gone.
smc_alive() { [ -r "/proc/$1/status" ] && ! grep -q '^State:[[:space:]]*Z' "/proc/$1/status"; }

smc_cluster_stop() {
  [ -n "$smc_cluster_dir" ] || return 0
  local f pid pids=()
  for f in slurmd.pid slurmctld.pid munge/pid; do
    [ -f "$smc_cluster_dir/$f" ] || continue
    pid=$(cat "$smc_cluster_dir/$f")
    kill "$pid" 2>/dev/null && pids+=("$pid")
  done
  for pid in "${pids[@]}"; do  # the daemons are not our children: poll until they are gone
    for ((i = 0; i < 50; ++i)); do smc_alive "$pid" || break; sleep 0.1; done
    ! smc_alive "$pid" || kill -9 "$pid" 2>/dev/null || true
  done
  smc_cluster_dir=""
}
