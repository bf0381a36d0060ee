#!/usr/bin/env bash
# Cost as the work grows: particle-steps/s and peak memory of the chute at 16k, 64k, 256k and
# 1M particles (scenes/scaling/, chute25 widened in x and z at the same depth), each started
# from the same developed chute25 flow tiled over the wider box (`bench --tile-from`), after an
# untimed warm-up that rebuilds the contact histories.
#
#   benches/scaling.sh [CHUTE25_RUN_DIR] [STEPS] [THREADS...]
#
# The run folder must hold checkpoint.bin and scene.ron of a developed chute25 run (a finished
# or interrupted `granlift run scenes/chute25.ron`, default runs/chute25).
#
# With LAMMPS=1 in the environment, each size also runs in LAMMPS (benches/lammps/chute25.in,
# the same state exported and replicated rx x 1 x rz like the tiles; 1 thread -> 1 MPI rank,
# 2 -> 2 ranks; 50 untimed steps, then STEPS timed) and the table gains LAMMPS' atom-steps/s
# (mobile atoms) and the ratio. Needs `apt-get install lammps`.
set -euo pipefail
cd "$(dirname "$0")/.."
STATE=${1:-runs/chute25}
STEPS=${2:-500}
shift 2 || true
THREADS=${*:-1 2}
cargo build --release --quiet
BIN=target/release/granlift
WORK=benches/lammps/work
if [ "${LAMMPS:-0}" = 1 ]; then
    command -v lmp >/dev/null || { echo "LAMMPS not found: sudo apt-get install lammps" >&2; exit 2; }
    mkdir -p "$WORK"
    "$BIN" export-lammps scenes/chute25.ron "$STATE" "$WORK/chute25.data"
fi
# LAMMPS atom-steps/s of the chute25 state replicated $1 x 1 x $1 on $2 ranks
lm() {
    local rep=$1 np=$2 log="log.scaling"
    local run=(lmp -in ../chute25.in -var data chute25.data -var steps "$STEPS" -var warm 50 -var rx "$rep" -var rz "$rep" -log "$log" -screen none)
    if [ "$np" = 1 ]; then
        (cd "$WORK" && "${run[@]}")
    else
        (cd "$WORK" && mpirun --allow-run-as-root --oversubscribe -np "$np" "${run[@]}")
    fi
    python3 - "$WORK/$log" "$((16000 * rep * rep))" <<'PY'
import re, sys
m = re.findall(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps", open(sys.argv[1]).read())
t, p, s = m[-1]
print(int(sys.argv[2]) * int(s) / float(t))
PY
}
echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores; $STEPS timed steps after 300 warm-up steps, from $STATE"
printf "%-10s %9s %8s %16s %14s %10s %10s %9s" scene particles threads "particle-steps/s" "peak RSS MB" "nb/part" "contact %" prefetch
[ "${LAMMPS:-0}" = 1 ] && printf " %16s %7s" "LAMMPS" ratio
echo
for s in 16k 64k 256k 1m; do
    case $s in 16k) rep=1 ;; 64k) rep=2 ;; 256k) rep=4 ;; 1m) rep=8 ;; esac
    for t in $THREADS; do
        line=$("$BIN" bench "scenes/scaling/chute_$s.ron" --tile-from "$STATE" --warmup 0.003 --steps "$STEPS" --threads "$t" --json |
            python3 -c '
import json, sys
r = json.load(sys.stdin)
c = 100 * r["breakdown_s"].get("contact", 0) / r["wall_s"]
print("%-10s %9d %8d %16.4e %14.0f %10.2f %10.1f %9s" % (sys.argv[1], r["particles"], r["threads"], r["particle_steps_per_s"], r["peak_rss_mb"] or float("nan"), r["neighbours_per_particle"], c, "on" if r.get("prefetch") else "off"))
' "chute_$s")
        if [ "${LAMMPS:-0}" = 1 ]; then
            l=$(lm "$rep" "$t")
            g=$(echo "$line" | awk '{print $4}')
            line="$line $(python3 -c 'import sys; g, l = float(sys.argv[1]), float(sys.argv[2]); print("%16.4e %7.2f" % (l, g / l))' "$g" "$l")"
        fi
        echo "$line"
    done
done
