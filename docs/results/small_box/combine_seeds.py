#!/usr/bin/env python3
"""Combine the seeds of several sweep.csv files of the same chute (fig7_small_box and its extra
d_I/d_p = 1 seeds, fig7_small_box_d1), as `sweep_seeds.csv` combines one sweep's seeds.

    python3 docs/results/small_box/combine_seeds.py SWEEP_CSV... > combined_seeds.csv

Rows are grouped by (d_I/d_p, rho_I/rho_p, theta, y0, intruders, lane_k_z); a seed that occurs
in two files is an error (the same flow counted twice). For lift, dp_over_p0, dt_over_t0 and
eq32_33 (Eq. 32 from the measured ΔT/T0, ΔP/P0):
the inverse-variance weighted mean over the seeds, its SE 1/sqrt(sum 1/SE_i^2), and the
chi-square of the seeds about it on n - 1 degrees of freedom with its p-value (a p-value
below 0.01 says the quoted SEs understate the scatter of independent flows;
docs/statistics.md, "Seeds"). Standard library only.
"""
import csv
import math
import sys


def read(path):
    with open(path, newline="") as f:
        lines = [l for l in f if l.strip() and not l.startswith("#")]
    return list(csv.DictReader(lines))


def gamma_q(a, x):
    """Regularised upper incomplete gamma Q(a, x) (series below a + 1, Lentz continued
    fraction above; Numerical Recipes' gammq), for the chi-square p-value Q(dof/2, chi2/2)."""
    if x <= 0:
        return 1.0
    gln = math.lgamma(a)
    if x < a + 1:
        s, term, n = 1.0 / a, 1.0 / a, a
        for _ in range(1000):
            n += 1
            term *= x / n
            s += term
            if abs(term) < abs(s) * 1e-15:
                break
        return 1.0 - s * math.exp(-x + a * math.log(x) - gln)
    tiny = 1e-300
    b = x + 1 - a
    c, d = 1 / tiny, 1 / b
    h = d
    for i in range(1, 1000):
        an = -i * (i - a)
        b += 2
        d = an * d + b
        d = tiny if abs(d) < tiny else d
        c = b + an / c
        c = tiny if abs(c) < tiny else c
        d = 1 / d
        h *= d * c
        if abs(d * c - 1) < 1e-15:
            break
    return math.exp(-x + a * math.log(x) - gln) * h


def combine(vals):
    """(mean, se, chi2, dof, p) of (value, se) pairs; None when a seed lacks the value or a
    positive SE (no honest weighted mean over the listed seeds exists; as sweep_seeds.csv)."""
    vs = list(vals)
    if not vs or any(v is None or e is None or not e > 0 for v, e in vs):
        return None
    w = [1 / e ** 2 for _, e in vs]
    m = sum(wi * v for wi, (v, _) in zip(w, vs)) / sum(w)
    se = 1 / math.sqrt(sum(w))
    chi2 = sum(((v - m) / e) ** 2 for v, e in vs)
    dof = len(vs) - 1
    p = gamma_q(dof / 2, chi2 / 2) if dof > 0 else 1.0
    return m, se, chi2, dof, p


def num(r, k):
    v = r.get(k, "")
    return None if v in ("", None) else float(v)


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    groups = {}
    for path in sys.argv[1:]:
        for r in read(path):
            key = tuple(r.get(k, "") for k in ("d_over_dp", "rho_i_over_rho_p", "theta_deg", "y0_m",
                                                "intruders", "lane_k_z"))
            g = groups.setdefault(key, {})
            s = r["seed"]
            if s in g:
                sys.exit("%s: seed %s of %s occurs twice" % (path, s, key))
            g[s] = r
    out = csv.writer(sys.stdout, lineterminator="\n")
    print("# seeds of %s combined (combine_seeds.py): weighted mean, its SE, chi-square of the "
          "seeds about it, dof = seeds - 1, p-value" % " ".join(sys.argv[1:]))
    head = ["d_over_dp", "rho_i_over_rho_p", "theta_deg", "y0_m", "intruders", "lane_k_z", "seeds"]
    for q in ("lift", "dp_over_p0", "dt_over_t0", "eq32_33"):
        head += [q, q + "_se", q + "_chi2", q + "_dof", q + "_p_value"]
    out.writerow(head)
    for key in sorted(groups, key=lambda k: tuple(float(x) if x else 0.0 for x in k)):
        g = groups[key]
        row = list(key) + [" ".join(sorted(g, key=int))]
        for q in ("lift", "dp_over_p0", "dt_over_t0", "eq32_33"):
            c = combine([(num(r, q), num(r, q + "_se")) for r in g.values()])
            row += ["", "", "", "", ""] if c is None else [
                "%.6e" % c[0], "%.6e" % c[1], "%.4f" % c[2], c[3], "%.4f" % c[4]]
        out.writerow(row)


if __name__ == "__main__":
    main()
