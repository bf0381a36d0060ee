#!/bin/sh
# Put the committed developed chute25 flow (θ = 25°, seed 1, 70 s from the packing) into a
# sweep cache, so that a sweep with `develop: 70.0` on scenes/chute25.ron (fig7_short and
# the campaign25 sweeps) starts from it instead of redeveloping (about 2.6 core-hours).
#
#   sh docs/results/states/restore.sh CACHE     e.g. runs/campaign25/cache
#
# CACHE is the sweep's cache folder (`--cache`, default <out>/../cache). The checkpoint's own
# SHA-256 (format 2) is checked by granlift when it is read; this script also checks the
# decompressed file against checkpoint.bin.sha256.
set -eu
CACHE=${1:?usage: restore.sh CACHE}
HERE=$(cd "$(dirname "$0")" && pwd)
SRC="$HERE/chute25_dev_th25_s1"
DST="$CACHE/dev_afe77d330680cb7b"
if [ -f "$DST/checkpoint.bin" ]; then
    echo "$DST already holds a checkpoint; not replaced" >&2
    exit 1
fi
mkdir -p "$DST"
xz -dc "$SRC/checkpoint.bin.xz" > "$DST/checkpoint.bin.part"
sum=$(sha256sum "$DST/checkpoint.bin.part" | cut -d' ' -f1)
if [ "$sum" != "$(cat "$SRC/checkpoint.bin.sha256")" ]; then
    rm -f "$DST/checkpoint.bin.part"
    echo "checkpoint.bin.xz does not decompress to the recorded checkpoint" >&2
    exit 1
fi
mv "$DST/checkpoint.bin.part" "$DST/checkpoint.bin"
cp "$SRC/summary.json" "$SRC/scene.ron" "$SRC/input.ron" "$DST/"
echo "restored $DST"
