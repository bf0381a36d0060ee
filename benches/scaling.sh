#!/usr/bin/env bash
# Cost as the work grows: particle-steps/s and peak memory of the chute at 16k, 64k, 256k and
# 1M particles (scenes/scaling/, chute25 widened in x and z at the same depth), each started
# from the same developed chute25 flow tiled over the wider box (`bench --tile-from`), after an
# untimed warm-up that rebuilds the contact histories.
#
#   benches/scaling.sh [CHUTE25_RUN_DIR] [STEPS] [THREADS...]
#
# The run folder must hold checkpoint.bin and scene.ron of a developed chute25 run (a finished
# or interrupted `granlift run scenes/chute25.ron`, default runs/chute25); without one at the
# default, the 8 s flow of benches/vs_lammps.sh (benches/common.sh).
#
# STEPS is the number of timed steps at 1M; a scene with 1/k as many tiles per side runs k
# times as many (16k: 8 x STEPS), so that every size takes a similar time.
#
# REPEATS=N runs every size N times in rounds (all sizes once per round, so the VM's drift
# falls on all of them alike) and adds the medians; SIZES="16k 1m" picks the sizes. With
# LAMMPS=1 in the environment, each size also runs in LAMMPS (benches/lammps/chute25.in, the
# same state exported and replicated rx x 1 x rz like the tiles; 1 thread -> 1 MPI rank, 2 ->
# 2 ranks; 50 untimed steps, then as many timed steps as granlift) and the table gains
# LAMMPS' atom-steps/s (mobile atoms) and the ratio. Needs `apt-get install lammps`.
set -euo pipefail
cd "$(dirname "$0")/.."
STATE=${1:-runs/chute25}
STEPS=${2:-500}
shift 2 || true
THREADS=${*:-1 2}
cargo build --release --quiet
BIN=target/release/granlift
. benches/common.sh
STATE=$(developed_state "$STATE") || exit $?
WORK=benches/lammps/work
if [ "${LAMMPS:-0}" = 1 ]; then
    need_lammps
    mkdir -p "$WORK"
    "$BIN" export-lammps scenes/chute25.ron "$STATE" "$WORK/chute25.data"
fi
# the same Verlet skin in both codes: the scene's (LAMMPS_SKIN=... overrides LAMMPS' alone)
SKIN=$(sed -n 's/.*Neighbour(skin: *\([0-9.eE+-]*\).*/\1/p' scenes/scaling/chute_16k.ron | head -1)
LSKIN=${LAMMPS_SKIN:-$SKIN}
# LAMMPS atom-steps/s of the chute25 state replicated $1 x 1 x $1 on $2 ranks, $3 steps
lm() {
    local rep=$1 np=$2 steps=$3 log="log.scaling"
    local run=(lmp -in ../chute25.in -var data chute25.data -var steps "$steps" -var warm 50 -var skin "$LSKIN" -var rx "$rep" -var rz "$rep" -log "$log" -screen none)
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
echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores; timed steps: $STEPS x 8 / tiles per side (16k: $((STEPS * 8)), 1M: $STEPS) after 300 warm-up steps, from $STATE"
printf "%-10s %9s %8s %16s %14s %10s %10s %9s" scene particles threads "particle-steps/s" "peak RSS MB" "nb/part" "contact %" prefetch
[ "${LAMMPS:-0}" = 1 ] && printf " %16s %7s" "LAMMPS" ratio
echo
OUT=$(mktemp)
for round in $(seq "${REPEATS:-1}"); do
for s in ${SIZES:-16k 64k 256k 1m}; do
    # rep: the tiles per side; steps: STEPS x 8 / rep, so that the sizes take similar times
    case $s in 16k) rep=1 ;; 64k) rep=2 ;; 256k) rep=4 ;; 1m) rep=8 ;; esac
    steps=$((STEPS * 8 / rep))
    for t in $THREADS; do
        line=$("$BIN" bench "scenes/scaling/chute_$s.ron" --tile-from "$STATE" --warmup 0.003 --steps "$steps" --threads "$t" --json |
            python3 -c '
import json, sys
r = json.load(sys.stdin)
c = 100 * r["breakdown_s"].get("contact", 0) / r["wall_s"]
print("%-10s %9d %8d %16.4e %14.0f %10.2f %10.1f %9s" % (sys.argv[1], r["particles"], r["threads"], r["particle_steps_per_s"], r["peak_rss_mb"] or float("nan"), r["neighbours_per_particle"], c, "on" if r.get("prefetch") else "off"))
' "chute_$s")
        if [ "${LAMMPS:-0}" = 1 ]; then
            l=$(lm "$rep" "$t" "$steps")
            g=$(echo "$line" | awk '{print $4}')
            line="$line $(python3 -c 'import sys; g, l = float(sys.argv[1]), float(sys.argv[2]); print("%16.4e %7.2f" % (l, g / l))' "$g" "$l")"
        fi
        echo "$line" | tee -a "$OUT"
    done
done
done
if [ "${REPEATS:-1}" -gt 1 ]; then
    echo "medians over $REPEATS rounds (each round runs every size once, so the VM's drift falls on all sizes alike):"
    python3 - "$OUT" <<'PY'
import collections, statistics, sys
runs = collections.defaultdict(list)
for l in open(sys.argv[1]):
    f = l.split()
    runs[(f[0], int(f[2]))].append((float(f[3]), float(f[8]) if len(f) > 9 else None))
base, lbase = {}, {}
for (s, t), v in runs.items():
    g = statistics.median(x[0] for x in v)
    base.setdefault(t, g)
    line = "%-10s %2d threads: granlift %.4e (%3.0f %% of the first size)" % (s, t, g, 100 * g / base[t])
    if v[0][1] is not None:
        lm = statistics.median(x[1] for x in v)
        lbase.setdefault(t, lm)
        line += ", LAMMPS %.4e (%3.0f %%), ratio %.2f" % (lm, 100 * lm / lbase[t], g / lm)
    print(line)
PY
fi
rm -f "$OUT"
