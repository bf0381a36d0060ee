#!/usr/bin/env bash
# The lift on a d_I/d_p = 8 intruder in LAMMPS and in granlift, from the same state
# (docs/validation.md, "Independent code"): granlift inserts the intruder into the committed
# 70 s chute25 flow (docs/results/states/) as its campaign case does (y0 = 0.1 m, rho_I =
# rho_p, k_s = 80 N/m: scenes/sweeps/campaign25/fig7_large.ron), `granlift export-lammps`
# writes that state, and both codes run it for the same flow time: 10 s of equilibration (the
# flow adapts to so large an intruder over seconds) and 5 s of averaging by default. The lift
# L = 1 - <F_s,y>/(m_I g_y) of each, with its SE (Geyer's tau, benches/lammps/compare_profiles.py,
# an implementation independent of granlift's), goes to docs/results/lammps/lift_d8.{txt,json}.
#
#   benches/lammps/lift_d8.sh WORK [STEPS] [SKIP_STEPS]
#
# WORK: run folders (kept); STEPS: flow time of both runs in steps of 1e-5 s (default 1500000
# = 15 s); SKIP_STEPS: the start of the averaging (default 1000000 = 10 s). One LAMMPS rank and
# one granlift thread, side by side: about 2.5 h for the defaults on the project's 2-core VM
# (LAMMPS is the slower). granlift's run is its campaign case (fig7_large_dev70, d = 8) with
# fewer outputs; LAMMPS starts without the tangential contact histories, which the 10 s of
# equilibration forgets.
# Needs: cargo, python3, xz, and `apt-get install lammps`.
set -euo pipefail
cd "$(dirname "$0")/../.."
WORK=${1:?usage: lift_d8.sh WORK [STEPS] [SKIP_STEPS]}
STEPS=${2:-1500000}
SKIP=${3:-1000000}
mkdir -p "$WORK"
WORK=$(cd "$WORK" && pwd)
. benches/common.sh
need_lammps
cargo build --release --quiet
BIN=target/release/granlift
STATE="$WORK/cache/dev_afe77d330680cb7b"
[ -f "$STATE/checkpoint.bin" ] || sh docs/results/states/restore.sh "$WORK/cache"
D_I=0.04 RHO=2500.0 Y0=0.1 KS=80.0
INTRUDER="Some(Intruder(diameter: $D_I, density: $RHO, y0: $Y0, k_s: $KS, x: None, z: None))"
T_END=$(python3 -c "print(70 + $STEPS * 1e-5)")
T_SKIP=$(python3 -c "print(70 + $SKIP * 1e-5)")
# the inserted state: granlift inserts the intruder into the 70 s flow (as its campaign case
# does) and takes one step; both codes start from that state
"$BIN" run scenes/chute25.ron --from "$STATE" --out "$WORK/inserted" --force \
    --set "intruder=$INTRUDER" --set "time.duration=70.00001" \
    --set "output.profiles=SlabProfiles(every: 1, start: 70.0)" \
    --set "probes.profiles=None" --set "probes.point=None" --set "probes.w_study=None" \
    --threads 1 --quiet
# granlift from it to the end, with its tether series every 100 steps (in the background)
"$BIN" run scenes/chute25.ron --from "$WORK/inserted" --out "$WORK/granlift" --force \
    --set "intruder=$INTRUDER" --set "time.duration=$T_END" --set "output.tether_every=100" \
    --set "output.profiles=SlabProfiles(every: 1000, start: $T_SKIP)" \
    --set "probes.profiles=None" --set "probes.point=None" --set "probes.w_study=None" \
    --threads 1 --quiet &
GPID=$!
"$BIN" export-lammps "$WORK/inserted/scene.ron" "$WORK/inserted" "$WORK/d8.data"
# the intruder's pair coefficients (lift.in): R* = R_a R_I / (R_a + R_I)
read -r KN13 KT13 KN23 KT23 < <(python3 - <<PY
kn, kt = 6.41e4, 2.0 / 7.0 * 6.41e4
ri, rp, rb = $D_I / 2, 2.5e-3, 5e-3
coef = []
for ra in (rp, rb):
    rs = ra * ri / (ra + ri)
    coef += [f"{kn / (2 * rs):.6e}", f"{kt / (2 * rs):.6e}"]
print(" ".join(coef))
PY
)
rm -f "$WORK/lammps_tether.txt"
(cd "$WORK" && lmp -in "$OLDPWD/benches/lammps/chute25.in" -var data d8.data \
    -var steps "$STEPS" -var extra "$OLDPWD/benches/lammps/lift.in" -var out "$WORK" \
    -var ks "$KS" -var y0 "$Y0" -var kn13 "$KN13" -var kt13 "$KT13" -var kn23 "$KN23" \
    -var kt23 "$KT23" -log lammps_lift.log -screen none)
[ -s "$WORK/lammps_tether.txt" ] || { echo "LAMMPS wrote no lammps_tether.txt (see $WORK/lammps_lift.log)" >&2; exit 1; }
wait "$GPID"
mkdir -p docs/results/lammps
python3 benches/lammps/compare_lift.py "$WORK" docs/results/lammps "$D_I" "$RHO" \
    "$(python3 -c "print($SKIP * 1e-5)")" "$(python3 -c "print($STEPS * 1e-5)")" \
    | tee docs/results/lammps/lift_d8.txt
grep -E "^(LAMMPS \(|Loop time)" "$WORK/lammps_lift.log" > docs/results/lammps/lift_d8_lammps_log_excerpt.txt || true
