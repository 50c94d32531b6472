#!/usr/bin/env bash
# A single-node Slurm cluster on this machine, for catcher's Slurm tests (tests/slurm.rs).
#
# Installs slurm-wlm and munge from Debian's packages when missing, writes /etc/slurm/slurm.conf
# (one node with `nproc` CPUs, proctrack/linuxproc, task/none, select/cons_tres, no
# accounting), starts munged, slurmctld and slurmd by hand (no systemd needed) and waits until
# `sinfo` shows the node idle. Needs root. Idempotent: a cluster already up is left alone.
# Exit status 0 when the cluster is up; anything else means the Slurm tests cannot run.
set -euo pipefail

log() { echo "slurm-up: $*" >&2; }

node_idle() { sinfo -h -o '%t' 2>/dev/null | grep -qx 'idle'; }

if [ "$(id -u)" != 0 ]; then
    log "needs root (installs packages and starts daemons)"
    exit 1
fi

if command -v sbatch >/dev/null && node_idle; then
    log "already up: $(sinfo -h -o '%N %c CPUs %t')"
    exit 0
fi

if ! command -v slurmctld >/dev/null || ! command -v munged >/dev/null; then
    log "installing slurm-wlm and munge (apt-get)"
    apt-get update -qq
    DEBIAN_FRONTEND=noninteractive apt-get install -y -qq slurm-wlm munge >/dev/null
fi

host=$(hostname -s)
cpus=$(nproc)

# munge: a key and a running daemon.
mkdir -p /etc/munge /var/lib/munge /var/log/munge /run/munge
if [ ! -s /etc/munge/munge.key ]; then
    dd if=/dev/urandom bs=1 count=1024 of=/etc/munge/munge.key status=none
fi
chown -R munge:munge /etc/munge /var/lib/munge /var/log/munge /run/munge
chmod 0700 /etc/munge /var/lib/munge /var/log/munge
chmod 0755 /run/munge
chmod 0400 /etc/munge/munge.key
if ! munge -n >/dev/null 2>&1; then
    log "starting munged"
    runuser -u munge -- /usr/sbin/munged --force
    for _ in $(seq 50); do munge -n >/dev/null 2>&1 && break; sleep 0.1; done
fi
munge -n | unmunge >/dev/null

mkdir -p /etc/slurm /var/spool/slurmctld /var/spool/slurmd /var/log/slurm
cat >/etc/slurm/slurm.conf <<CONF
# Written by catcher's ci/slurm-up.sh: a single-node test cluster.
ClusterName=catcher-ci
SlurmctldHost=${host}
SlurmUser=root
SlurmdUser=root
AuthType=auth/munge
CredType=cred/munge
MpiDefault=none
ProctrackType=proctrack/linuxproc
TaskPlugin=task/none
SelectType=select/cons_tres
SelectTypeParameters=CR_CPU
SchedulerType=sched/backfill
AccountingStorageType=accounting_storage/none
JobAcctGatherType=jobacct_gather/none
JobCompType=jobcomp/none
ReturnToService=2
MinJobAge=600
SlurmctldTimeout=30
SlurmdTimeout=60
StateSaveLocation=/var/spool/slurmctld
SlurmdSpoolDir=/var/spool/slurmd
SlurmctldPidFile=/run/slurmctld.pid
SlurmdPidFile=/run/slurmd.pid
SlurmctldLogFile=/var/log/slurm/slurmctld.log
SlurmdLogFile=/var/log/slurm/slurmd.log
NodeName=${host} CPUs=${cpus} State=UNKNOWN
PartitionName=debug Nodes=${host} Default=YES MaxTime=INFINITE State=UP
CONF

if ! pgrep -x slurmctld >/dev/null; then
    log "starting slurmctld"
    /usr/sbin/slurmctld
fi
if ! pgrep -x slurmd >/dev/null; then
    log "starting slurmd"
    /usr/sbin/slurmd
fi

for _ in $(seq 120); do
    if node_idle; then
        log "up: $(sinfo -h -o '%N %c CPUs %t')"
        exit 0
    fi
    # A node left DOWN by an earlier run: bring it back.
    if sinfo -h -o '%t' 2>/dev/null | grep -Eq '^(down|drain)'; then
        scontrol update NodeName="${host}" State=RESUME >/dev/null 2>&1 || true
    fi
    sleep 0.5
done
log "the node did not become idle within 60 s: $(sinfo 2>&1 | tail -n 3)"
tail -n 20 /var/log/slurm/slurmctld.log /var/log/slurm/slurmd.log >&2 || true
exit 1
