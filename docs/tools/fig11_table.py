#!/usr/bin/env python3
"""Fig. 11 as numbers: the distribution of the pressure at the intruder, per case and per size.

    python3 docs/tools/fig11_table.py BIN_PA CASE_DIR... > fig11.csv

For each intruder run folder (its probe.csv, and the sweep's lift_<case>.json beside it or
the folder's own lift.json, as `granlift sweep` and `granlift lift --json` leave them), over
the run's averaging window (`window_s`): the probe pressure P (column `p_pa`,
the chosen reading of Eq. 10, w_P = (d_I + d_p)/2) as the paper's Fig. 11 shows it: its
mean, modal value (the centre of the fullest bin of BIN_PA, as `granlift plot` draws the
histogram), median and skewness g1, against the hydrostatic P0 = rho_p phi g_y (h_c - y0) of
the reference run (lift.json `p0_hydrostatic_pa`). Then one row per d_I/d_p over the cases
given: the mean over them of each number with the SE of that mean from their scatter
(n - 1 in the variance; blank for one case), since a modal value has no closed-form SE.

The paper (theta = 24 deg, its bed, y0 = 0.1 m) reads modal / mean against 1153 Pa: 500 / 944
(d_I/d_p = 1), 800 / 987 (1.5), 900 / 1097 (2), 1210 / 1230 (4): the modal value far below
the mean for the small sizes (a skewed distribution), close to it at 4. Standard library only.
"""
import csv
import json
import math
import os
import sys


def stats(p, bin_pa):
    n = len(p)
    mean = sum(p) / n
    var = sum((v - mean) ** 2 for v in p) / n
    g1 = sum((v - mean) ** 3 for v in p) / n / var ** 1.5 if var > 0 else 0.0
    s = sorted(p)
    median = s[n // 2] if n % 2 else 0.5 * (s[n // 2 - 1] + s[n // 2])
    counts = {}
    for v in p:
        k = math.floor(v / bin_pa)
        counts[k] = counts.get(k, 0) + 1
    top = max(counts.values())
    # the highest of equally full bins, as the probe's histogram reports it (max_by_key)
    modal = (max(k for k, c in counts.items() if c == top) + 0.5) * bin_pa
    return mean, modal, median, g1


def mean_se(xs):
    m = sum(xs) / len(xs)
    if len(xs) < 2:
        return m, None
    return m, math.sqrt(sum((x - m) ** 2 for x in xs) / (len(xs) - 1) / len(xs))


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    bin_pa = float(sys.argv[1])
    out = csv.writer(sys.stdout, lineterminator="\n")
    print("# Fig. 11 as numbers (docs/tools/fig11_table.py): probe P at the intruder over each "
          "run's averaging window; modal = centre of the fullest %g Pa bin; g1 = skewness; "
          "p0_hyd = rho_p phi g_y (h_c - y0) of the reference run; rows 'all' = mean over the "
          "cases of that size, _se from their scatter" % bin_pa)
    out.writerow(["case", "d_over_dp", "samples", "mean_pa", "mean_pa_se", "modal_pa", "modal_pa_se",
                  "median_pa", "median_pa_se", "skewness", "skewness_se", "p0_hyd_pa",
                  "mean_over_p0_hyd", "modal_over_p0_hyd", "modal_over_mean"])
    by_d = {}
    for case in sys.argv[2:]:
        name = os.path.basename(os.path.normpath(case))
        beside = os.path.join(os.path.dirname(os.path.normpath(case)), "lift_%s.json" % name[len("case_"):])
        lift = json.load(open(beside if os.path.exists(beside) else os.path.join(case, "lift.json")))
        t0, t1 = lift["window_s"]
        d = lift["d_over_dp"]
        with open(os.path.join(case, "probe.csv"), newline="") as f:
            rows = csv.DictReader(l for l in f if not l.startswith("#"))
            p = [float(r["p_pa"]) for r in rows if t0 <= float(r["t_s"]) <= t1]
        if len(p) < 10:
            sys.exit("%s: %d probe samples in %g-%g s" % (case, len(p), t0, t1))
        mean, modal, median, g1 = stats(p, bin_pa)
        p0 = lift["p0_hydrostatic_pa"]
        by_d.setdefault(d, []).append((len(p), mean, modal, median, g1, p0))
        out.writerow([name, d, len(p), "%.1f" % mean, "",
                      "%.1f" % modal, "", "%.1f" % median, "", "%.3f" % g1, "", "%.1f" % p0,
                      "%.4f" % (mean / p0), "%.4f" % (modal / p0), "%.4f" % (modal / mean)])
    for d in sorted(by_d):
        rs = by_d[d]
        cols = [mean_se([r[i] for r in rs]) for i in (1, 2, 3, 4, 5)]
        fmt = lambda v, dig: "" if v is None else ("%." + str(dig) + "f") % v
        (m, mse), (mo, mose), (me, mese), (g, gse), (p0, _) = cols
        out.writerow(["all", d, sum(r[0] for r in rs), fmt(m, 1), fmt(mse, 1), fmt(mo, 1),
                      fmt(mose, 1), fmt(me, 1), fmt(mese, 1), fmt(g, 3), fmt(gse, 3), fmt(p0, 1),
                      "%.4f" % (m / p0), "%.4f" % (mo / p0), "%.4f" % (mo / m)])


if __name__ == "__main__":
    main()
