#!/usr/bin/env bash
# A one-node SLURM cluster on loopback (Debian/Ubuntu: `apt-get install slurm-wlm`), all its
# state under one folder, for trying `granlift sweep --slurm` on a laptop:
#   tests/slurm/cluster.sh start DIR [CTLD_PORT SLURMD_PORT]   # then: export SLURM_CONF=DIR/slurm.conf
#   tests/slurm/cluster.sh stop DIR
# `start` waits until the node is idle (at most 60 s) and otherwise prints the daemons' logs and
# exits 1. `stop` ends the two daemons by the pids in their pid files.
set -euo pipefail
cmd=${1:?usage: cluster.sh start|stop DIR [CTLD_PORT SLURMD_PORT]}
dir=${2:?usage: cluster.sh start|stop DIR [CTLD_PORT SLURMD_PORT]}
here=$(cd "$(dirname "$0")" && pwd)
case "$cmd" in
start)
    ctld_port=${3:-16817}
    slurmd_port=${4:-16818}
    mkdir -p "$dir/state" "$dir/spool"
    dir=$(cd "$dir" && pwd)
    cpus=$(nproc)
    mem_mb=$(awk '/^MemTotal:/ { printf "%d", $2 / 1024 * 0.9 }' /proc/meminfo)
    sed -e "s|@DIR@|$dir|g" -e "s|@CPUS@|$cpus|g" -e "s|@MEM_MB@|$mem_mb|g" -e "s|@USER@|$(id -un)|g" \
        -e "s|@CTLD_PORT@|$ctld_port|g" -e "s|@SLURMD_PORT@|$slurmd_port|g" \
        "$here/slurm.conf.in" >"$dir/slurm.conf"
    export SLURM_CONF="$dir/slurm.conf"
    slurmctld -f "$SLURM_CONF"
    slurmd -f "$SLURM_CONF" -N localhost
    for _ in $(seq 1 120); do
        if [ "$(sinfo -h -o %T 2>/dev/null | head -n1)" = idle ]; then
            echo "cluster up: export SLURM_CONF=$SLURM_CONF"
            exit 0
        fi
        sleep 0.5
    done
    echo "the cluster did not come up within 60 s; sinfo says: $(sinfo 2>&1 || true)" >&2
    for f in slurmctld.log slurmd.log; do
        echo "==== $dir/$f" >&2
        tail -n 50 "$dir/$f" >&2 || true
    done
    exit 1
    ;;
stop)
    for f in slurmd.pid slurmctld.pid; do
        if [ -s "$dir/$f" ]; then
            kill "$(cat "$dir/$f")" 2>/dev/null || true
        fi
    done
    ;;
*)
    echo "usage: cluster.sh start|stop DIR [CTLD_PORT SLURMD_PORT]" >&2
    exit 2
    ;;
esac
