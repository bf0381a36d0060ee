#!/usr/bin/env python3
"""What the lane spring did in a case, from its tether.csv (docs/validation.md, "The lane spring").

    python3 docs/results/campaign25/lane_diagnostics.py D_P_M CASE_DIR... > lanes.csv

For each case folder of a sweep (a run with `intruder.k_z > 0`) and each intruder k, over
the case's averaging window (`window_s` of the sweep's lift_<case>.json beside the folder):
- dz_rms_over_dp, dz_max_over_dp: the intruder's offset from its lane z - z0 (rms, largest);
- lane_force_over_weight, its _se: the mean lane force F_z over m_I g_y, and its standard
  error by batch means (20 batches, each far longer than the force's correlation time of a
  few ms; the SE is that of the 20 batch means);
- and per case: min_gap_over_dp, the smallest surface gap over the window, and
  gap_below_2dp_fraction, the fraction of rows with a gap below 2 d_p.
If the spring only removes lateral wandering (the flow is symmetric in z), the mean lane force
is zero within its SE. Standard library only; the intruder's weight is computed from the
scene.ron in the folder (rho_I, d_I, g, theta).
"""
import csv
import json
import math
import os
import re
import sys


def scene_numbers(path):
    text = open(path).read()
    d = float(re.search(r"intruder:\s*Some\(Intruder\(\s*diameter:\s*([0-9.eE+-]+)", text).group(1))
    rho = float(re.search(r"intruder:\s*Some\(Intruder\([^)]*?density:\s*([0-9.eE+-]+)", text, re.S).group(1))
    g = float(re.search(r"gravity:\s*Gravity\(\s*g:\s*([0-9.eE+-]+)", text).group(1))
    th = float(re.search(r"theta_deg:\s*([0-9.eE+-]+)", text).group(1))
    return d, rho, g * math.cos(math.radians(th))


def batch_se(x, nb=20):
    n = len(x) // nb
    if n < 2:
        return float("nan")
    means = [sum(x[i * n:(i + 1) * n]) / n for i in range(nb)]
    m = sum(means) / nb
    return math.sqrt(sum((v - m) ** 2 for v in means) / (nb - 1) / nb)


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    dp = float(sys.argv[1])
    w = csv.writer(sys.stdout, lineterminator="\n")
    print("# lane spring diagnostics (lane_diagnostics.py): per case and intruder over the case's"
          " averaging window (lift_<case>.json window_s); dz = z - z0 of the lane [d_p]; lane"
          " force F_z over m_I g_y, SE by 20 batch means; gaps are surface gaps [d_p]")
    w.writerow(["case", "intruder", "rows", "window_start_s", "window_end_s", "dz_rms_over_dp",
                "dz_max_over_dp", "lane_force_over_weight", "lane_force_over_weight_se",
                "min_gap_over_dp", "gap_below_2dp_fraction"])
    for case in sys.argv[2:]:
        name = os.path.basename(os.path.normpath(case))
        lift = os.path.join(os.path.dirname(os.path.normpath(case)), "lift_%s.json" % name[len("case_"):])
        start, end = json.load(open(lift))["window_s"]
        d, rho, gy = scene_numbers(os.path.join(case, "scene.ron"))
        weight = rho * math.pi / 6 * d ** 3 * gy
        with open(os.path.join(case, "tether.csv"), newline="") as f:
            lines = [l for l in f if not l.startswith("#")]
        rows = [r for r in csv.DictReader(lines) if start <= float(r["t_s"]) <= end]
        if not rows:
            sys.exit("%s: no rows in %g-%g s" % (case, start, end))
        ks = sorted(int(k[len("dz_m_"):]) for k in rows[0] if k.startswith("dz_m_"))
        if not ks and "dz_m" in rows[0]:
            ks = [0]
        gaps = [float(r["min_gap_m"]) / dp for r in rows if r.get("min_gap_m") not in (None, "")]
        mg = min(gaps) if gaps else float("nan")
        below = sum(1 for g in gaps if g < 2.0) / len(gaps) if gaps else float("nan")
        for k in ks:
            sfx = "_%d" % k if k else ""
            dz = [float(r["dz_m" + sfx]) / dp for r in rows]
            fz = [float(r["lane_force_n" + sfx]) / weight for r in rows]
            w.writerow([name, k or 1, len(rows),
                        rows[0]["t_s"], rows[-1]["t_s"],
                        "%.4f" % math.sqrt(sum(v * v for v in dz) / len(dz)),
                        "%.4f" % max(abs(v) for v in dz),
                        "%.5f" % (sum(fz) / len(fz)), "%.5f" % batch_se(fz),
                        "%.3f" % mg if gaps else "", "%.4f" % below if gaps else ""])


if __name__ == "__main__":
    main()
