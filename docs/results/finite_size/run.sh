#!/bin/sh
# The finite-size check of issue 27 (docs/validation.md, "What is left"): the d_I/d_p = 8 case
# in a box twice as wide in x and z (64,000 bed particles) against the 20 d_p box's 0.715 +-
# 0.009 (fig7_large_dev70). Two runs, each resumable (run this script again after an
# interruption: a finished run is skipped, an interrupted one resumes from its checkpoint):
#   1. the developed 70 s chute25 flow tiled 2 x 2 (--tile-from) and decorrelated for 5 s
#      (the copies separate by roundoff, a factor e per contact time);
#   2. the d_I/d_p = 8 intruder inserted at y0 = 0.1 m, 10 s of equilibration, averaged over
#      the last 5 s (to t = 20 s).
# Then `granlift lift --json` of run 2 goes to docs/results/finite_size/lift_d8_64k.json, with
# both runs' summary.json. About 1.5-2 h on the project's 2 cores under nice -n 19.
#   sh docs/results/finite_size/run.sh BIN WORK [THREADS]
# BIN: a granlift binary of one named commit; WORK/cache/dev_afe77d330680cb7b: the developed
# flow (docs/results/states/restore.sh WORK/cache puts it there).
set -eu
BIN=${1:?usage: run.sh BIN WORK [THREADS]}
WORK=${2:?usage: run.sh BIN WORK [THREADS]}
THREADS=${3:-2}
HERE=$(cd "$(dirname "$0")" && pwd)
REPO=$(cd "$HERE/../../.." && pwd)
DEV=$WORK/cache/dev_afe77d330680cb7b
S1=$WORK/fs64k
S2=$WORK/fs64k_d8
# whether a run folder's summary records all STEPS steps
finished() { python3 -c "import json,sys; sys.exit(0 if json.load(open('$1/summary.json')).get('steps') == $2 else 1)" 2>/dev/null; }
# --resume with a checkpoint; --force without one (a run killed before its first checkpoint
# leaves only its start, which granlift would otherwise refuse to replace)
resume() { if [ -f "$1/checkpoint.bin" ]; then echo --resume; elif [ -d "$1" ]; then echo --force; fi; }
log() { echo "$(date -u +%FT%TZ) $*"; }
if finished "$S1" 500000; then
    log "decorrelation run finished"
else
    log "decorrelation run $(resume "$S1")"
    nice -n 19 "$BIN" run "$REPO/scenes/scaling/chute_64k.ron" --tile-from "$DEV" --out "$S1" \
        --threads "$THREADS" --quiet --set time.duration=5.0 --set output.profiles.start=4.0 $(resume "$S1")
fi
if finished "$S2" 2000000; then
    log "intruder run finished"
else
    log "intruder run $(resume "$S2")"
    if [ -f "$S2/checkpoint.bin" ]; then
        nice -n 19 "$BIN" run "$S2/scene.ron" --out "$S2" --threads "$THREADS" --quiet --resume
    else
        nice -n 19 "$BIN" run "$S1/scene.ron" --from "$S1" --out "$S2" --threads "$THREADS" --quiet $(resume "$S2") \
            --set 'intruder=Some(Intruder(diameter: 0.04, density: 2500.0, y0: 0.1, k_s: 80.0, x: None, z: None))' \
            --set time.duration=20.0 --set output.profiles.start=15.0
    fi
fi
"$BIN" lift "$S2" --json > "$HERE/lift_d8_64k.json.tmp" && mv "$HERE/lift_d8_64k.json.tmp" "$HERE/lift_d8_64k.json"
cp "$S1/summary.json" "$HERE/decorrelation_summary.json"
cp "$S2/summary.json" "$HERE/intruder_summary.json"
log "done: $HERE/lift_d8_64k.json"
