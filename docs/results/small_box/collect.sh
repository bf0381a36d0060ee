#!/bin/sh
# Copy the small-box sweeps' results (small text files only) from their work folders into
# docs/results/small_box/<sweep>/: sweep.csv, sweep_seeds.csv, lift_*.json, the figures,
# missing.txt; each finished run's summary.json; a reference run's profiles, w study,
# histogram and scene; a case's probe histogram (its thermo.csv, probe.csv and
# tether.csv are large and stay in WORK). Then the Fig. 11 table and the combined seeds.
#   sh docs/results/small_box/collect.sh WORK
set -eu
WORK=${1:?usage: collect.sh WORK}
HERE=$(cd "$(dirname "$0")" && pwd)
REPO=$(cd "$HERE/../../.." && pwd)
for s in fig7_small_box lanes_d2_small_box fig7_small_box_d1; do
    [ -d "$WORK/$s" ] || continue
    dst="$HERE/$s"
    mkdir -p "$dst"
    for f in "$WORK/$s"/sweep.csv "$WORK/$s"/sweep_seeds.csv "$WORK/$s"/lift_*.json "$WORK/$s"/*.svg "$WORK/$s"/missing.txt; do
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
# Fig. 11 as numbers from the single free intruders' probe series (WORK only)
if [ -d "$WORK/fig7_small_box" ]; then
    python3 "$REPO/docs/tools/fig11_table.py" 50 "$WORK"/fig7_small_box/case_d* \
        $(ls -d "$WORK"/fig7_small_box_d1/case_d* 2>/dev/null) > "$HERE/fig11_pressure_at_intruder.csv"
fi
set --
for s in fig7_small_box fig7_small_box_d1; do
    [ -f "$HERE/$s/sweep.csv" ] && set -- "$@" "$HERE/$s/sweep.csv"
done
[ "$#" -gt 0 ] && python3 "$HERE/combine_seeds.py" "$@" > "$HERE/combined_seeds.csv"
