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
set -euo pipefail
cd "$(dirname "$0")/.."
STATE=${1:-runs/chute25}
STEPS=${2:-500}
shift 2 || true
THREADS=${*:-1 2}
cargo build --release --quiet
BIN=target/release/granlift
echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores; $STEPS timed steps after 300 warm-up steps, from $STATE"
printf "%-10s %9s %8s %16s %14s %10s %10s %9s\n" scene particles threads "particle-steps/s" "peak RSS MB" "nb/part" "contact %" prefetch
for s in 16k 64k 256k 1m; do
    for t in $THREADS; do
        "$BIN" bench "scenes/scaling/chute_$s.ron" --tile-from "$STATE" --warmup 0.003 --steps "$STEPS" --threads "$t" --json |
            python3 -c '
import json, sys
r = json.load(sys.stdin)
c = 100 * r["breakdown_s"].get("contact", 0) / r["wall_s"]
print("%-10s %9d %8d %16.4e %14.0f %10.2f %10.1f %9s" % (sys.argv[1], r["particles"], r["threads"], r["particle_steps_per_s"], r["peak_rss_mb"] or float("nan"), r["neighbours_per_particle"], c, "on" if r.get("prefetch") else "off"))
' "chute_$s"
    done
done
