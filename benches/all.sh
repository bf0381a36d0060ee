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
# within minutes and adjacent runs see the same drift; the fastest run of each kind is printed
# beside them. TRIPLES (default 6) rounds of one one-thread run alone, two at once and one
# two-thread run measure the machine's own two-core bound at that hour (two processes that
# share nothing but the machine): on a VM whose two vCPUs change speed independently, the
# speed-up of any code is capped by it; the two-thread run's core-to-core round trip (before /
# after) says whether the host had the vCPUs on near or far cores. The log goes to $LOG (default
# benches/all.log, not committed). SPEED_ERROR=0 skips the speed-vs-error report (about 10
# min; it rewrites docs/speed-vs-error.md and .svg). Needs `apt-get install lammps`. About 26
# min on 2 cores with PAIRS = 10 (2026-12-22, AMD VM; 12 with SPEED_ERROR=0), plus 8 min when
# the default state must be developed. PAIRS and TRIPLES must be at least 1.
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
TRIPLES=${TRIPLES:-6}
[ "$PAIRS" -ge 1 ] && [ "$TRIPLES" -ge 1 ] || { echo "all.sh: PAIRS and TRIPLES must be at least 1" >&2; exit 2; }
tmp_a=$(mktemp); tmp_b=$(mktemp)
trap 'rm -f "$tmp_a" "$tmp_b"' EXIT
# One timed chute25 run from the developed state on $1 threads: its particle-steps/s (its
# JSON also into file $2 when given).
bench_rate() {
    "$BIN" bench scenes/chute25.ron --from "$STATE" --warmup 0.003 --steps 3000 --threads "$1" --json 2> >(grep -v "^note:" >&2) | tee "${2:-/dev/null}" | rate
}
{
    echo "== $(date -u '+%Y-%m-%d %H:%M UTC'), granlift $(git rev-parse --short HEAD 2>/dev/null || echo '?'), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores, state $STATE"
    echo "== granlift against LAMMPS on chute25: benches/vs_lammps.sh $STATE 3000 3"
    benches/vs_lammps.sh "$STATE" 3000 3
    for t in 1 2; do
        echo "== breakdown, $t thread(s): granlift bench scenes/chute25.ron --from $STATE --warmup 0.003 --steps 3000 --threads $t"
        "$BIN" bench scenes/chute25.ron --from "$STATE" --warmup 0.003 --steps 3000 --threads "$t"
    done
    echo "== 1 -> 2 threads, $PAIRS adjacent pairs of bench scenes/chute25.ron --from $STATE --warmup 0.003 --steps 3000"
    ratios=""; ones=""; twos=""
    for i in $(seq "$PAIRS"); do
        one=$(bench_rate 1)
        two=$(bench_rate 2)
        r=$(python3 -c "print('%.3f' % ($two / $one))")
        printf "pair %d: 1 thread %.4e, 2 threads %.4e, speed-up %s\n" "$i" "$one" "$two" "$r"
        ratios="$ratios $r"; ones="$ones $one"; twos="$twos $two"
    done
    python3 -c "import statistics,sys; v=[float(x) for x in sys.argv[1:]]; print('speed-up median %.3f (min %.3f, max %.3f; %d of %d pairs >= 1.8)' % (statistics.median(v), min(v), max(v), sum(x >= 1.8 for x in v), len(v)))" $ratios
    python3 -c "import sys; o=[float(x) for x in sys.argv[1].split()]; t=[float(x) for x in sys.argv[2].split()]; print('fastest of the pairs: 1 thread %.4e, 2 threads %.4e, speed-up %.3f (a slow spell only slows a run down, so the fastest runs are the closest to the code on an undisturbed machine)' % (max(o), max(t), max(t) / max(o)))" "$ones" "$twos"
    echo "== the machine's own two-core bound, $TRIPLES triples: one run alone, two one-thread runs at once (separate processes, nothing shared), one two-thread run"
    jobs_over=""; team_over_jobs=""
    for i in $(seq "$TRIPLES"); do
        one=$(bench_rate 1)
        bench_rate 1 >"$tmp_a" &
        pid=$!
        bench_rate 1 >"$tmp_b"
        wait "$pid"
        a=$(cat "$tmp_a"); b=$(cat "$tmp_b")
        [ -n "$a" ] && [ -n "$b" ] || { echo "all.sh: a one-thread run of triple $i gave no rate" >&2; exit 1; }
        two=$(bench_rate 2 "$tmp_a")
        rtt=$(python3 -c "import json,sys; r=json.load(open(sys.argv[1])).get('core_round_trip_ns'); print('%.0f / %.0f ns' % tuple(r) if r else '-')" "$tmp_a")
        read -r jr tj < <(python3 -c "print('%.3f %.3f' % (($a + $b) / $one, $two / ($a + $b)))")
        printf "triple %d: alone %.4e; at once %.4e + %.4e = %.3f x alone; 2 threads %.4e = %.3f x alone, %.3f x the two at once (core round trip %s)\n" \
            "$i" "$one" "$a" "$b" "$jr" "$two" "$(python3 -c "print('%.3f' % ($two / $one))")" "$tj" "$rtt"
        jobs_over="$jobs_over $jr"; team_over_jobs="$team_over_jobs $tj"
    done
    python3 -c "import statistics,sys; j=[float(x) for x in sys.argv[1].split()]; t=[float(x) for x in sys.argv[2].split()]; print('two one-thread runs at once: median %.3f x one alone (%.3f-%.3f); the two-thread run: median %.3f x those two (%.3f-%.3f)' % (statistics.median(j), min(j), max(j), statistics.median(t), min(t), max(t)))" "$jobs_over" "$team_over_jobs"
    echo "== scaling: LAMMPS=1 REPEATS=${REPEATS:-1} benches/scaling.sh $STATE 200 1 2"
    LAMMPS=1 benches/scaling.sh "$STATE" 200 1 2
    if [ "${SPEED_ERROR:-1}" = 1 ]; then
        echo "== speed against error: granlift report speed-error"
        "$BIN" report speed-error
    fi
} 2>&1 | tee "$LOG"
