#!/usr/bin/env bash
# granlift against LAMMPS (Debian's lmp, GRANULAR) on the same developed chute25 state: both
# codes run the committed 70 s flow (docs/results/states/) for the same flow time, and their
# profiles of phi, u_x, sigma_yy and |sigma_xy|/sigma_yy are compared slab by slab and as bulk
# figures with standard errors (benches/lammps/compare_profiles.py says which estimator each
# side uses). Results go to docs/results/lammps/ (small text files and one SVG).
#
#   benches/lammps/compare_profiles.sh WORK [STEPS] [SKIP_STEPS]
#
# WORK: the run folders and the restored state (kept); STEPS: the flow time of both runs in
# steps of 1e-5 s (default 600000 = 6 s); SKIP_STEPS: the start of the averaging window
# (default 100000 = 1 s: LAMMPS starts without the tangential contact histories, which
# granlift's checkpoint carries). One LAMMPS rank and one granlift thread: 62 min and about
# 15 min for the defaults on the project's 2-core VM (2026-12-25, shared with other work).
# A 1.2 s run is too short: the whole bed's mean velocity has a correlation time of about
# 0.5 s (`granlift steady` on the base flow), which 1 s of averaging cannot resolve.
# Needs: cargo, python3, xz, and `apt-get install lammps`.
set -euo pipefail
cd "$(dirname "$0")/../.."
WORK=${1:?usage: compare_profiles.sh WORK [STEPS] [SKIP_STEPS]}
STEPS=${2:-600000}
SKIP=${3:-100000}
mkdir -p "$WORK"
WORK=$(cd "$WORK" && pwd)
. benches/common.sh
need_lammps
cargo build --release --quiet
BIN=target/release/granlift
STATE="$WORK/cache/dev_afe77d330680cb7b"
[ -f "$STATE/checkpoint.bin" ] || sh docs/results/states/restore.sh "$WORK/cache"
"$BIN" export-lammps scenes/chute25.ron "$STATE" "$WORK/chute25.data"
# LAMMPS: from t = 0 of its own clock
rm -f "$WORK/lammps_profile.txt" "$WORK/lammps_stress.txt"
(cd "$WORK" && lmp -in "$OLDPWD/benches/lammps/chute25.in" -var data chute25.data \
    -var steps "$STEPS" -var extra "$OLDPWD/benches/lammps/profiles.in" -var out "$WORK" \
    -log lammps.log -screen none)
for f in lammps_profile.txt lammps_stress.txt; do
    [ -s "$WORK/$f" ] || { echo "LAMMPS wrote no $f (see $WORK/lammps.log)" >&2; exit 1; }
done
# granlift: the state is at t = 70 s
T_END=$(python3 -c "print(70 + $STEPS * 1e-5)")
T_SKIP=$(python3 -c "print(70 + $SKIP * 1e-5)")
"$BIN" run scenes/chute25.ron --from "$STATE" --out "$WORK/granlift" --force \
    --set "time.duration=$T_END" --set "output.thermo_every=1000" \
    --set "output.profiles=SlabProfiles(every: 100, start: $T_SKIP)" \
    --set "probes.profiles=CgProfiles(every: 500, start: $T_SKIP)" \
    --set "probes.point=None" --set "probes.w_study=None" --threads 1 --quiet
mkdir -p docs/results/lammps
python3 benches/lammps/compare_profiles.py "$WORK" docs/results/lammps \
    "$(python3 -c "print($SKIP * 1e-5)")" "$(python3 -c "print($STEPS * 1e-5)")" \
    | tee docs/results/lammps/lammps_vs_granlift.txt
cp "$WORK/granlift/summary.json" docs/results/lammps/granlift_summary.json
grep -E "^(LAMMPS \(|Loop time)" "$WORK/lammps.log" > docs/results/lammps/lammps_log_excerpt.txt || true
