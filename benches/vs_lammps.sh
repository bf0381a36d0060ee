#!/usr/bin/env bash
# Throughput of granlift and LAMMPS on the same developed chute25 state, on this machine, in
# one go: 1 thread / 1 MPI rank, then 2 threads / 2 MPI ranks.
#
#   benches/vs_lammps.sh [RUN_DIR_OR_CHECKPOINT] [STEPS] [REPEATS]
#
# Each throughput is measured REPEATS times (default 3), granlift and LAMMPS alternating, and
# the medians are compared: on a shared VM the speed of either code drifts by ±15 % within
# minutes, and alternating runs see the same drift. Both codes first run WARM (default 300)
# untimed steps from the state (granlift `bench --warmup`, LAMMPS `-var warm`): on this VM the
# first ~100 steps on two cores can run up to 1.7x slower per step than the rest (one core
# running slower: the threads wait on each other, page faults are 0.4 % of a cold run), which
# cost cold two-thread runs of 3000 steps 1-11 %.
#
# The state defaults to runs/chute25 (a finished or interrupted `granlift run
# scenes/chute25.ron`); without one there, the 8 s flow of runs/chute25_bench_state is used,
# developed first when it is missing (about 8 min on 2 cores). A path given that holds no
# state is an error (benches/common.sh). Needs: cargo, and `apt-get install lammps` (Debian's
# package has GRANULAR and MPI).
set -euo pipefail
cd "$(dirname "$0")/.."
STATE=${1:-runs/chute25}
STEPS=${2:-3000}
REPEATS=${3:-3}
# untimed steps both codes run first (WARM=0: time from the first step); chute25's dt is 1e-5 s
WARM=${WARM:-300}
WORK=benches/lammps/work
mkdir -p "$WORK"
cargo build --release --quiet
BIN=target/release/granlift
. benches/common.sh
need_lammps
STATE=$(developed_state "$STATE") || exit $?
"$BIN" export-lammps scenes/chute25.ron "$STATE" "$WORK/chute25.data"
N=16000
# the same Verlet skin in both codes: the scene's (LAMMPS_SKIN=... overrides LAMMPS' alone, to
# see LAMMPS at another skin)
SKIN=$(sed -n 's/.*Neighbour(skin: *\([0-9.eE+-]*\).*/\1/p' scenes/chute25.ron | head -1)
LSKIN=${LAMMPS_SKIN:-$SKIN}
echo "skin: granlift $SKIN m, LAMMPS $LSKIN m"
echo "machine: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores; $STEPS timed steps after $WARM untimed ones, from $STATE"
gl() { "$BIN" bench scenes/chute25.ron --from "$STATE" --warmup "$(python3 -c "print($WARM * 1e-5)")" --steps "$STEPS" --threads "$1" --json 2>/dev/null | rate; }
lm() {
    local np=$1 log="$WORK/log.$1"
    if [ "$np" = 1 ]; then
        (cd "$WORK" && lmp -in ../chute25.in -var data chute25.data -var steps "$STEPS" -var warm "$WARM" -var skin "$LSKIN" -log "log.$np" -screen none)
    else
        (cd "$WORK" && mpirun --allow-run-as-root --oversubscribe -np "$np" lmp -in ../chute25.in -var data chute25.data -var steps "$STEPS" -var warm "$WARM" -var skin "$LSKIN" -log "log.$np" -screen none)
    fi
    # Loop time of T on P procs for S steps with A atoms
    python3 - "$log" "$N" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
m = re.findall(r"Loop time of ([0-9.eE+-]+) on (\d+) procs for (\d+) steps with (\d+) atoms", text)
t, p, s, a = m[-1]
print(int(sys.argv[2]) * int(s) / float(t))
PY
}
printf "%-28s %16s %16s %8s   %s\n" "" "granlift" "LAMMPS" "ratio" "(medians of $REPEATS; all runs)"
for k in 1 2; do
    gs=""; ls=""
    for _ in $(seq "$REPEATS"); do
        gs="$gs $(gl $k)"
        ls="$ls $(lm $k)"
    done
    python3 - "$k" "$gs" "$ls" <<'PY'
import statistics, sys
k, g, l = sys.argv[1], [float(v) for v in sys.argv[2].split()], [float(v) for v in sys.argv[3].split()]
gm, lm = statistics.median(g), statistics.median(l)
runs = " ".join(f"{a:.3e}/{b:.3e}" for a, b in zip(g, l))
print(f"{k + ' thread(s) / MPI rank(s)':<28} {gm:16.4e} {lm:16.4e} {gm / lm:8.2f}   {runs}")
PY
done
echo "(particle-steps/s counting the 16,000 mobile particles for both codes)"
