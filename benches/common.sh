# Shared by the bench scripts (sourced, not run): BIN must be set to the granlift binary.
# Paths are relative to the repository root (the scripts cd there first).

# The particle-steps/s of a `granlift bench --json` object read from stdin.
rate() {
    python3 -c 'import json,sys; print(json.load(sys.stdin)["particle_steps_per_s"])'
}

# Exit with a clear message when LAMMPS is not installed.
need_lammps() {
    command -v lmp >/dev/null || {
        echo "LAMMPS (lmp) not found: install Debian's package lammps (apt-get install lammps, as root), which has GRANULAR and MPI" >&2
        exit 2
    }
}

# Whether $1 holds a developed state: a checkpoint file, or a run folder with checkpoint.bin.
has_state() {
    [ -f "$1" ] || [ -f "$1/checkpoint.bin" ]
}

# Print the developed chute25 state to start from: $1 if it holds one. For the default
# runs/chute25 without one, the 8 s flow of runs/chute25_bench_state, developed now if it is
# not there yet (about 8 min on 2 cores); any other path without a state is an error.
developed_state() {
    local state=$1 fallback=runs/chute25_bench_state
    if has_state "$state"; then
        echo "$state"
        return 0
    fi
    if [ "$state" != runs/chute25 ]; then
        echo "no developed state at $state (a run folder with checkpoint.bin, or a checkpoint file)" >&2
        return 2
    fi
    if ! has_state "$fallback"; then
        echo "no developed state at $state: developing one in $fallback (8 s of flow)" >&2
        "$BIN" run scenes/chute25.ron --out "$fallback" --duration 8.0 --quiet --force >&2 || return 1
    fi
    echo "$fallback"
}
