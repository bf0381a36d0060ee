#!/usr/bin/env bash
# Every figure of the performance issue, measured in one go on this machine, into one log:
# granlift against LAMMPS on chute25 (1 thread / 1 rank, 2 threads / 2 ranks), the breakdown
# by system, adjacent pairs of 1- and 2-thread runs (the speed-up), the scaling table with
# LAMMPS beside it, and the speed-vs-error report.
#
#   benches/all.sh [CHUTE25_RUN_DIR] [PAIRS]
#
# The run folder holds a developed chute25 flow (checkpoint.bin and scene.ron): a finished or
# interrupted `granlift run scenes/chute25.ron` (default runs/chute25), or a sweep's developed
# flow (runs/cache/dev_*); without one at the default, the 8 s flow of benches/vs_lammps.sh
# (benches/common.sh). PAIRS (default 6) adjacent pairs of `bench --threads 1` and
# `--threads 2` runs give the speed-up: their median, because this VM's speed drifts by ±15 %
# within minutes and adjacent runs see the same drift. The log goes to $LOG (default
# benches/all.log, not committed). SPEED_ERROR=0 skips the speed-vs-error report (about 8 min;
# it rewrites docs/speed-vs-error.md and .svg). Needs `apt-get install lammps`. About 14 min
# on 2 cores (2026-12-15; 8 with SPEED_ERROR=0), plus 8 min when the default state must be
# developed.
set -euo pipefail
cd "$(dirname "$0")/.."
STATE=${1:-runs/chute25}
PAIRS=${2:-6}
LOG=${LOG:-benches/all.log}
cargo build --release --quiet
BIN=target/release/granlift
. benches/common.sh
need_lammps
STATE=$(developed_state "$STATE") || exit $?
{
    echo "== $(date -u '+%Y-%m-%d %H:%M UTC'), granlift $(git rev-parse --short HEAD 2>/dev/null || echo '?'), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores, state $STATE"
    echo "== granlift against LAMMPS on chute25: benches/vs_lammps.sh $STATE 3000 3"
    benches/vs_lammps.sh "$STATE" 3000 3
    for t in 1 2; do
        echo "== breakdown, $t thread(s): granlift bench scenes/chute25.ron --from $STATE --warmup 0.003 --steps 3000 --threads $t"
        "$BIN" bench scenes/chute25.ron --from "$STATE" --warmup 0.003 --steps 3000 --threads "$t"
    done
    echo "== 1 -> 2 threads, $PAIRS adjacent pairs of bench scenes/chute25.ron --from $STATE --warmup 0.003 --steps 3000"
    ratios=""
    for i in $(seq "$PAIRS"); do
        one=$("$BIN" bench scenes/chute25.ron --from "$STATE" --warmup 0.003 --steps 3000 --threads 1 --json 2> >(grep -v "^note:" >&2) | rate)
        two=$("$BIN" bench scenes/chute25.ron --from "$STATE" --warmup 0.003 --steps 3000 --threads 2 --json 2> >(grep -v "^note:" >&2) | rate)
        r=$(python3 -c "print('%.3f' % ($two / $one))")
        printf "pair %d: 1 thread %.4e, 2 threads %.4e, speed-up %s\n" "$i" "$one" "$two" "$r"
        ratios="$ratios $r"
    done
    python3 -c "import statistics,sys; v=[float(x) for x in sys.argv[1:]]; print('speed-up median %.3f (min %.3f, max %.3f; %d of %d pairs >= 1.8)' % (statistics.median(v), min(v), max(v), sum(x >= 1.8 for x in v), len(v)))" $ratios
    echo "== scaling: LAMMPS=1 REPEATS=${REPEATS:-1} benches/scaling.sh $STATE 200 1 2"
    LAMMPS=1 benches/scaling.sh "$STATE" 200 1 2
    if [ "${SPEED_ERROR:-1}" = 1 ]; then
        echo "== speed against error: granlift report speed-error"
        "$BIN" report speed-error
    fi
} 2>&1 | tee "$LOG"
