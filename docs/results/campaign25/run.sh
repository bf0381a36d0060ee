#!/bin/sh
# The θ = 25° campaign of issue 27 (docs/validation.md): four sweeps from one developed
# chute25 flow, in two lanes of one core each, each sweep resumable (run this script again
# after an interruption: finished cases are skipped, interrupted ones resume from their
# checkpoints). Results (small text files only) are copied to docs/results/campaign25/<sweep>_dev70/
# as each sweep finishes (the runs from the 70 s flow; the folders without the suffix hold the
# 2026-12-22 runs from the 23.71 s flow and are never overwritten); the run folders and
# checkpoints stay in WORK.
#
#   sh docs/results/campaign25/run.sh BIN WORK              # the four sweeps, two lanes
#   sh docs/results/campaign25/run.sh BIN WORK SWEEP...     # these sweeps, one lane of 2 threads
#   THREADS=1 sh docs/results/campaign25/run.sh BIN WORK SWEEP...   # ... of 1 thread
#   JOBS=2 THREADS=1 sh docs/results/campaign25/run.sh BIN WORK SWEEP... # two cases at once
#
# (e.g. `... BIN WORK lattice_d4 lattice_d2`, the lattice independence check.)
# BIN: a granlift binary built from one named commit (recorded in every summary.json under
# provenance.git_commit); WORK: the run folders and the shared cache of developed flows.
set -eu
BIN=${1:?usage: run.sh BIN WORK [SWEEP...]}
WORK=${2:?usage: run.sh BIN WORK [SWEEP...]}
shift 2
# THREADS and JOBS from the environment (threads per case, cases at once); the two-lane default
# below runs one single-thread case per lane
JOBS=${JOBS:-1}
HERE=$(cd "$(dirname "$0")" && pwd)
REPO=$(cd "$HERE/../../.." && pwd)
mkdir -p "$WORK"

# copy a finished sweep's results into the repository
collect() {
    s=$1
    dst="$HERE/${s}_dev70"
    mkdir -p "$dst"
    for f in "$WORK/$s"/sweep.csv "$WORK/$s"/sweep_seeds.csv "$WORK/$s"/lift_*.json "$WORK/$s"/*.svg "$WORK/$s"/missing.txt; do
        [ -f "$f" ] && cp "$f" "$dst/"
    done
    for c in "$WORK/$s"/case_* "$WORK/$s"/ref_*; do
        # finished runs only (an interrupted one has a summary.json too, but no done.json)
        [ -f "$c/summary.json" ] && [ -f "$c/done.json" ] || continue
        mkdir -p "$dst/$(basename "$c")"
        cp "$c/summary.json" "$dst/$(basename "$c")/"
        # a reference run's profiles, w study, histogram and thermo (small); its probe.csv and
        # a case's tether.csv are megabytes and stay in WORK
        for f in profiles.csv w_study.csv probe_histogram.csv thermo.csv scene.ron; do
            case "$c" in *ref_*) [ -f "$c/$f" ] && cp "$c/$f" "$dst/$(basename "$c")/" ;; esac
        done
    done
}

lane() {
    for s in "$@"; do
        echo "$(date -u +%FT%TZ) start $s"
        rc=0
        nice -n 19 "$BIN" sweep "$REPO/scenes/sweeps/campaign25/$s.ron" --out "$WORK/$s" \
            --cache "$WORK/cache" --jobs "$JOBS" --threads "$THREADS" --quiet || rc=$?
        collect "$s"
        if [ "$rc" -ne 0 ]; then
            echo "$(date -u +%FT%TZ) stopped $s (exit $rc)"
            return 1
        fi
        echo "$(date -u +%FT%TZ) done $s"
    done
}

if [ "$#" -gt 0 ]; then
    THREADS=${THREADS:-2}
    lane "$@" >> "$WORK/lane_$1.log" 2>&1
    exit
fi
THREADS=${THREADS:-1}
lane fig7_large fig7_small > "$WORK/lane1.log" 2>&1 &
lane fig12 fig8 > "$WORK/lane2.log" 2>&1 &
wait
