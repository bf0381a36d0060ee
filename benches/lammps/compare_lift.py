#!/usr/bin/env python3
"""The lift on the tethered intruder in LAMMPS and in granlift (benches/lammps/lift_d8.sh).

    compare_lift.py WORK OUT D_I RHO_I T_SKIP T_END

WORK holds granlift/tether.csv (t_s, y_m, spring_force_n; time from the flow's t = 70 s) and
lammps_tether.txt (fix ave/time: step, intruder height, spring force; steps from the same
state). Both series are taken over the same flow time [T_SKIP, T_END] (seconds after the
insertion) and every 100 steps. The lift L = 1 - <F_s,y>/(m_I g_y), m_I = rho_I pi d_I^3/6,
g_y = 9.81 cos 25 deg, with SE(L) = SE(F_s,y)/(m_I g_y) by compare_profiles.mean_se (Geyer's
initial positive sequence, independent of granlift's stats.rs). Writes OUT/lift_d8.json
and prints the table of docs/validation.md.
"""
import json
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from compare_profiles import mean_se  # noqa: E402

T0 = 70.0  # the flow time of the committed state [s]
DT = 1e-5


def granlift_series(path, t_skip, t_end):
    head, fs = None, []
    with open(path) as f:
        for line in f:
            if line.startswith("#"):
                continue
            p = line.strip().split(",")
            if head is None:
                head = p
                continue
            row = dict(zip(head, p))
            t = float(row["t_s"]) - T0
            if t_skip - 1e-9 <= t <= t_end + 1e-9:
                fs.append(float(row["spring_force_n"]))
    return fs


def lammps_series(path, t_skip, t_end):
    fs = []
    with open(path) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            step, _y, f_s = line.split()[:3]
            t = int(step) * DT
            if t_skip - 1e-9 <= t <= t_end + 1e-9:
                fs.append(float(f_s))
    return fs


def main():
    if len(sys.argv) != 7:
        sys.exit(__doc__)
    work, out = sys.argv[1], sys.argv[2]
    d_i, rho_i, t_skip, t_end = map(float, sys.argv[3:7])
    weight = rho_i * math.pi * d_i**3 / 6.0 * 9.81 * math.cos(math.radians(25.0))
    res = {}
    for code, fs in (
        ("granlift", granlift_series(os.path.join(work, "granlift", "tether.csv"), t_skip, t_end)),
        ("lammps", lammps_series(os.path.join(work, "lammps_tether.txt"), t_skip, t_end)),
    ):
        if len(fs) < 32:
            sys.exit(f"{code}: only {len(fs)} samples in [{t_skip}, {t_end}] s")
        m, se, t_over_tau = mean_se(fs)
        res[code] = {
            "lift": 1.0 - m / weight,
            "lift_se": se / weight,
            "samples": len(fs),
            "averaging_s": t_end - t_skip,
            "t_over_tau": t_over_tau,
        }
    g, lmp = res["granlift"], res["lammps"]
    diff = g["lift"] - lmp["lift"]
    comb = math.hypot(g["lift_se"], lmp["lift_se"])
    res["difference"] = {"granlift_minus_lammps": diff, "se": comb, "z": diff / comb}
    res["setup"] = {
        "d_i_m": d_i,
        "rho_i": rho_i,
        "window_s_after_insertion": [t_skip, t_end],
        "m_i_g_y_n": weight,
        "estimator": "SE = sqrt(var 2 tau / N), tau by Geyer's initial positive sequence (compare_profiles.mean_se)",
    }
    os.makedirs(out, exist_ok=True)
    tmp = os.path.join(out, "lift_d8.json.part")
    with open(tmp, "w") as f:
        json.dump(res, f, indent=2)
    os.replace(tmp, os.path.join(out, "lift_d8.json"))
    print(f"lift on a d_I = {d_i} m intruder, {t_skip}-{t_end} s after the insertion")
    print("| code | lift ± SE | T [s] | T/tau | samples |")
    print("|---|---|---|---|---|")
    for code in ("granlift", "lammps"):
        r = res[code]
        print(f"| {code} | {r['lift']:.4f} ± {r['lift_se']:.4f} | {r['averaging_s']:.2f} | {r['t_over_tau']:.0f} | {r['samples']} |")
    print(f"difference granlift - LAMMPS: {diff:+.4f} ± {comb:.4f} (z = {diff / comb:+.2f})")


if __name__ == "__main__":
    main()
