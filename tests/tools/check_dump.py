"""Independent reader of a LAMMPS text dump (the format OVITO and LAMMPS' read_dump accept),
written from the LAMMPS `dump` documentation, not from granlift's writer."""
import sys

path, expect_n = sys.argv[1], int(sys.argv[2])
lines = open(path).read().split("\n")
i, frames = 0, []
while i < len(lines) and lines[i].strip():
    assert lines[i] == "ITEM: TIMESTEP", lines[i]
    step = int(lines[i + 1]); i += 2
    assert lines[i] == "ITEM: NUMBER OF ATOMS"
    n = int(lines[i + 1]); i += 2
    assert lines[i].startswith("ITEM: BOX BOUNDS"), lines[i]
    flags = lines[i].split()[3:]
    assert flags == ["pp", "ff", "pp"], flags
    bounds = [tuple(map(float, lines[i + 1 + k].split())) for k in range(3)]
    assert all(lo < hi for lo, hi in bounds), bounds
    i += 4
    cols = lines[i].split()[2:]
    want = ["id", "type", "x", "y", "z", "ix", "iy", "iz", "vx", "vy", "vz",
            "fx", "fy", "fz", "omegax", "omegay", "omegaz", "radius"]
    assert cols == want, cols
    c = {name: k for k, name in enumerate(cols)}
    i += 1
    atoms = [lines[i + k].split() for k in range(n)]
    i += n
    assert all(len(a) == len(want) for a in atoms)
    assert sorted(int(a[c["id"]]) for a in atoms) == list(range(1, n + 1)), "ids are 1..n"
    for a in atoms:
        x, z = float(a[c["x"]]), float(a[c["z"]])
        assert bounds[0][0] <= x <= bounds[0][1] and bounds[2][0] <= z <= bounds[2][1], a
        assert float(a[c["radius"]]) > 0
        assert int(a[c["iy"]]) == 0, "y is not periodic"
        int(a[c["ix"]]), int(a[c["iz"]])
    frames.append((step, n))
assert frames and all(n == expect_n for _, n in frames), frames
steps = [s for s, _ in frames]
assert steps == sorted(set(steps)), f"steps increase without duplicates: {steps}"
print(f"OK {path}: {len(frames)} frames of {expect_n} atoms")
