#!/bin/sh
# Copy the small-box sweeps' results (small text files only) from their work folders into
# docs/results/small_box/<sweep>/: sweep.csv, sweep_seeds.csv, lift_*.json,
# missing.txt; each finished run's summary.json; a reference run's profiles, w study,
# histogram and scene; a case's probe histogram (its thermo.csv, probe.csv and
# tether.csv are large and stay in WORK). Then the Fig. 11 table and the combined seeds. The
# figures: `granlift plot docs/results/small_box/<sweep>` (one point per case).
#   sh docs/results/small_box/collect.sh WORK
set -eu
WORK=${1:?usage: collect.sh WORK}
HERE=$(cd "$(dirname "$0")" && pwd)
REPO=$(cd "$HERE/../../.." && pwd)
for s in fig7_small_box lanes_d2_small_box fig7_small_box_d1; do
    [ -d "$WORK/$s" ] || continue
    dst="$HERE/$s"
    mkdir -p "$dst"
    for f in "$WORK/$s"/sweep.csv "$WORK/$s"/sweep_seeds.csv "$WORK/$s"/lift_*.json "$WORK/$s"/missing.txt; do
        [ -f "$f" ] && cp "$f" "$dst/"
    done
    for c in "$WORK/$s"/case_* "$WORK/$s"/ref_*; do
        [ -f "$c/summary.json" ] && [ -f "$c/done.json" ] || continue
        mkdir -p "$dst/$(basename "$c")"
        cp "$c/summary.json" "$dst/$(basename "$c")/"
        case "$c" in
            *ref_*) keep="profiles.csv w_study.csv probe_histogram.csv scene.ron" ;;
            *) keep="probe_histogram.csv" ;;
        esac
        for f in $keep; do [ -f "$c/$f" ] && cp "$c/$f" "$dst/$(basename "$c")/"; done
    done
done
# Fig. 11 as numbers from the finished single free intruders' probe series (WORK only)
cases=""
for c in "$WORK"/fig7_small_box/case_d* "$WORK"/fig7_small_box_d1/case_d*; do
    n=$(basename "$c")
    [ -f "$c/done.json" ] && [ -f "$(dirname "$c")/lift_${n#case_}.json" ] && cases="$cases $c"
done
if [ -n "$cases" ]; then
    python3 "$REPO/docs/tools/fig11_table.py" 50 $cases > "$HERE/fig11_pressure_at_intruder.csv.tmp"
    mv "$HERE/fig11_pressure_at_intruder.csv.tmp" "$HERE/fig11_pressure_at_intruder.csv"
fi
# the seeds of the free single intruders combined (combine_seeds.py rejects a seed counted twice)
cd "$REPO"
set --
for s in fig7_small_box fig7_small_box_d1; do
    if [ -f "docs/results/small_box/$s/sweep.csv" ]; then set -- "$@" "docs/results/small_box/$s/sweep.csv"; fi
done
if [ "$#" -gt 0 ]; then
    python3 "$HERE/combine_seeds.py" "$@" > "$HERE/combined_seeds.csv.tmp"
    mv "$HERE/combined_seeds.csv.tmp" "$HERE/combined_seeds.csv"
fi
