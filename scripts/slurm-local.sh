#!/usr/bin/env bash
# A single-node Slurm on this machine, for running and testing `spurlab slurm` without a cluster.
#
#   scripts/slurm-local.sh start    install (Debian: apt-get install slurm-wlm munge) if needed,
#                                   write a minimal slurm.conf for this host, start munged,
#                                   slurmctld and slurmd, wait until the node is idle.
#                                   Idempotent: a running cluster is left as it is.
#   scripts/slurm-local.sh stop     stop the three daemons, by the PIDs they recorded
#   scripts/slurm-local.sh status   print sinfo; exit 0 when the node answers, 1 otherwise
#
# Needs root (there is no sudo here) and a Debian-like system. It writes /etc/slurm/slurm.conf
# only if there is none or it is one this script wrote (marked below): a real cluster's
# configuration is never replaced.
set -euo pipefail

CONF=/etc/slurm/slurm.conf
MARK="# written by spurlab scripts/slurm-local.sh"
MUNGE_PID=/run/munge/munged.pid
CTLD_PID=/run/slurmctld.pid
SLURMD_PID=/run/slurmd.pid

say() { echo "slurm-local: $*" >&2; }

# Whether the process whose PID is in file $1 is alive.
alive() { [[ -s $1 ]] && kill -0 "$(cat "$1")" 2>/dev/null; }

# Whether slurmctld answers and the node can run jobs.
answers() {
    local state
    state=$(sinfo -h -o %T 2>/dev/null | head -n1) || return 1
    [[ $state =~ ^(idle|mixed|allocated|completing) ]]
}

install() {
    if command -v slurmctld >/dev/null && command -v slurmd >/dev/null \
        && command -v munged >/dev/null && command -v sbatch >/dev/null; then
        return
    fi
    [[ $(id -u) == 0 ]] || { say "installing Slurm needs root"; exit 1; }
    command -v apt-get >/dev/null || { say "no apt-get: install slurm-wlm and munge by hand"; exit 1; }
    say "installing slurm-wlm and munge"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >/dev/null
}

write_conf() {
    if [[ -f $CONF ]] && ! ours; then
        say "$CONF exists and was not written by this script: left alone"
        return
    fi
    local host cpus mem
    host=$(hostname -s)
    cpus=$(nproc)
    mem=$(( $(free -m | awk '/^Mem/{print $2}') - 1024 ))
    mkdir -p /etc/slurm
    local new
    new=$(cat <<CONF
$MARK
ClusterName=local
SlurmctldHost=$host
AuthType=auth/munge
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SchedulerType=sched/backfill
SelectType=select/cons_tres
SelectTypeParameters=CR_Core
ReturnToService=2
SlurmctldPidFile=$CTLD_PID
SlurmdPidFile=$SLURMD_PID
SlurmdSpoolDir=/var/spool/slurmd
StateSaveLocation=/var/spool/slurmctld
SlurmUser=root
JobAcctGatherType=jobacct_gather/none
AccountingStorageType=accounting_storage/none
SlurmctldLogFile=/var/log/slurmctld.log
SlurmdLogFile=/var/log/slurmd.log
NodeName=$host CPUs=$cpus RealMemory=$mem State=UNKNOWN
PartitionName=debug Nodes=$host Default=YES MaxTime=INFINITE State=UP
CONF
)
    if [[ ! -f $CONF ]] || [[ $(cat "$CONF") != "$new" ]]; then
        echo "$new" > "$CONF"
        say "wrote $CONF ($host, $cpus CPUs, $mem MB)"
    fi
}

# Whether slurm.conf is this script's.
ours() { [[ -f $CONF ]] && grep -qF "$MARK" "$CONF"; }

start() {
    # A cluster that is not ours answers without a slurmd here; ours needs its slurmd alive
    # (slurmctld reports a dead one as idle for minutes).
    if answers && { ! ours || alive "$SLURMD_PID"; }; then
        say "already running"
        sinfo
        return
    fi
    install
    write_conf
    mkdir -p /var/spool/slurmd /var/spool/slurmctld /run/munge
    [[ -f /etc/munge/munge.key ]] || mungekey -c
    chown munge:munge /etc/munge/munge.key /run/munge
    chmod 400 /etc/munge/munge.key
    # Each daemon is started only if it does not answer already (whoever started it).
    if ! munge -n </dev/null >/dev/null 2>&1; then
        say "starting munged"
        runuser -u munge -- /usr/sbin/munged
    fi
    if ! alive "$CTLD_PID" && ! scontrol ping 2>/dev/null | grep -q UP; then
        say "starting slurmctld"
        /usr/sbin/slurmctld
    fi
    # slurmd registers with slurmctld, so slurmctld must be up first.
    for _ in $(seq 50); do scontrol ping 2>/dev/null | grep -q UP && break; sleep 0.2; done
    if ! alive "$SLURMD_PID"; then
        say "starting slurmd"
        /usr/sbin/slurmd
    fi
    local host
    host=$(hostname -s)
    for i in $(seq 60); do
        if answers; then
            sinfo
            return
        fi
        # A node left down or drained by an earlier run comes back.
        if [[ $i == 10 ]] && sinfo -h -o %T 2>/dev/null | grep -Eq '^(down|drain)'; then
            scontrol update nodename="$host" state=resume || true
        fi
        sleep 0.5
    done
    say "the node did not become idle; see /var/log/slurmctld.log and /var/log/slurmd.log"
    sinfo || true
    exit 1
}

stop_one() {
    local name=$1 pidfile=$2
    if alive "$pidfile"; then
        local pid
        pid=$(cat "$pidfile")
        say "stopping $name ($pid)"
        kill "$pid"
        for _ in $(seq 50); do kill -0 "$pid" 2>/dev/null || return 0; sleep 0.2; done
        say "$name ($pid) did not stop"
        return 1
    fi
}

stop() {
    stop_one slurmd "$SLURMD_PID"
    stop_one slurmctld "$CTLD_PID"
    stop_one munged "$MUNGE_PID"
}

status() {
    if answers && { ! ours || alive "$SLURMD_PID"; }; then
        sinfo
        return 0
    fi
    say "no Slurm answers here"
    for f in "$MUNGE_PID" "$CTLD_PID" "$SLURMD_PID"; do
        if alive "$f"; then say "$(basename "$f" .pid) runs ($(cat "$f"))"; fi
    done
    return 1
}

case ${1:-} in
    start) start ;;
    stop) stop ;;
    status) status ;;
    *) echo "usage: $0 start|stop|status" >&2; exit 2 ;;
esac
