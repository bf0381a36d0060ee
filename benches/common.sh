# Shared by the bench scripts (sourced, not run): BIN must be set to the granlift binary.

# Exit with a clear message when LAMMPS is not installed.
need_lammps() {
    command -v lmp >/dev/null || {
        echo "LAMMPS (lmp) not found: install Debian's package lammps (apt-get install lammps, as root), which has GRANULAR and MPI" >&2
        exit 2
    }
}

# Print the developed chute25 state to start from: $1 if it holds one (a run folder with
# checkpoint.bin, or a checkpoint file), else an 8 s flow developed now into
# runs/chute25_bench_state (about 8 min on 2 cores).
developed_state() {
    local state=$1
    if [ ! -e "$state" ] || { [ -d "$state" ] && [ ! -e "$state/checkpoint.bin" ]; }; then
        echo "no developed state at $state: developing one (8 s of flow)" >&2
        "$BIN" run scenes/chute25.ron --out runs/chute25_bench_state --duration 8.0 --quiet >&2
        state=runs/chute25_bench_state
    fi
    echo "$state"
}
