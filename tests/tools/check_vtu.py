"""Independent check of granlift's VTK output: read a .pvd series and one .vtu frame with
meshio (not granlift code) and verify the fields a ParaView user relies on."""
import sys, os, xml.etree.ElementTree as ET
import meshio

run, expect_n = sys.argv[1], int(sys.argv[2])
pvd = ET.parse(os.path.join(run, "frames.pvd")).getroot()
sets = pvd.findall("./Collection/DataSet")
assert sets, "frames.pvd lists no frames"
times = [float(s.get("timestep")) for s in sets]
assert times == sorted(times), "frame times increase"
frame = os.path.join(run, sets[-1].get("file"))
m = meshio.read(frame)
assert m.points.shape == (expect_n, 3), m.points.shape
for name, comps in [("id", 1), ("type", 1), ("radius", 1), ("velocity", 3), ("omega", 3), ("force", 3)]:
    a = m.point_data[name]
    assert a.shape[0] == expect_n and (a.ndim == 1 if comps == 1 else a.shape[1] == comps), name
assert (m.point_data["radius"] > 0).all()
types = set(int(t) for t in m.point_data["type"])
assert types <= {1, 2, 3, 4} and 1 in types, types
ids = [int(i) for i in m.point_data["id"]]
types_of = [int(t) for t in m.point_data["type"]]
assert len(set(ids)) == expect_n, "ids are unique"
mobile = sorted(i for i, t in zip(ids, types_of) if t != 2)
assert mobile == list(range(1, len(mobile) + 1)), "mobile ids are 1..n_mobile (LAMMPS tags)"
assert sorted(ids) == list(range(1, expect_n + 1)), "glued ids follow the mobile ones"
assert m.cells[0].type == "vertex" and len(m.cells[0].data) == expect_n
print(f"OK {frame}: {expect_n} points, types {sorted(types)}, {len(sets)} frames")
