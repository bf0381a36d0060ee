#!/usr/bin/env python3
"""The campaign's tables for docs/validation.md, from the committed results.

    python3 docs/results/campaign25/tables.py [docs/results/campaign25]

Reads every `<sweep>/sweep.csv` under the folder (standard library only) and prints one
markdown table per sweep: each case's lift with its SE, averaging time T, correlation time tau,
T/tau and the resolved flag; Delta P/P0, Delta T/T0 and Eq. (32) with their SEs (delta
method); the models' predictions; the lattice and its smallest surface gap. An empty cell is
a number that was not measured.
"""
import csv
import json
import math
import os
import sys


def read(path):
    with open(path, newline="") as f:
        rows = [l for l in f.read().splitlines() if l.strip() and not l.startswith("#")]
    head = next(csv.reader([rows[0]]))
    out = []
    for l in rows[1:]:
        out.append(dict(zip(head, next(csv.reader([l])))))
    return out


def num(r, k):
    v = r.get(k, "")
    if v in ("", None):
        return None
    if v in ("true", "false"):
        return v == "true"
    return float(v)


def pm(r, k, se_key, digits=3):
    v, e = num(r, k), num(r, se_key)
    if v is None:
        return ""
    if e is None:
        return f"{v:.{digits}f}"
    return f"{v:.{digits}f} ± {e:.{digits}f}"


def f(r, k, digits=3):
    v = num(r, k)
    return "" if v is None else f"{v:.{digits}f}"


def table(name, rows):
    print(f"### {name}\n")
    print("| d_I/d_p | ρ_I/ρ_p | y0 [m] | N | lift ± SE | T [s] | τ [s] | T/τ | resolved | ΔP/P0 ± SE | ΔT/T0 ± SE | Eq. (32) ± SE | Jing | vdV b0=130 | vdV b0=93 | φ_I | min gap/d_p |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        tau = num(r, "lift_tau_s")
        print(
            "| "
            + " | ".join(
                [
                    f(r, "d_over_dp", 1),
                    f(r, "rho_i_over_rho_p", 3),
                    f(r, "y0_m", 3),
                    r.get("intruders", "1") or "1",
                    pm(r, "lift", "lift_se"),
                    f(r, "lift_avg_s", 1),
                    "" if tau is None else f"{tau:.3f}",
                    f(r, "lift_t_over_tau", 0),
                    r.get("lift_resolved", ""),
                    pm(r, "dp_over_p0", "dp_over_p0_se"),
                    pm(r, "dt_over_t0", "dt_over_t0_se"),
                    pm(r, "eq32_33", "eq32_33_se"),
                    f(r, "jing"),
                    f(r, "vdv_b130"),
                    f(r, "vdv_b93"),
                    f(r, "phi_i"),
                    f(r, "min_gap_over_dp", 2),
                ]
            )
            + " |"
        )
    print()


def chosen_table(name, folder):
    """Delta P/P0 and Delta T/T0 under the chosen reading (Eq. 10 as written against P0, T0
    centred on bed particles, docs/delta-p.md) from the cases' lift_*.json, with the three
    P0s."""
    rows = []
    for fn in sorted(os.listdir(folder)):
        if fn.startswith("lift_") and fn.endswith(".json"):
            with open(os.path.join(folder, fn)) as f:
                r = json.load(f)
            r["_case"] = fn[len("lift_"):-len(".json")]
            rows.append(r)
    if not rows:
        return
    rows.sort(key=lambda r: (r.get("y0_m", 0), r.get("rho_i_over_rho_p", 0), r.get("d_over_dp", 0), r["_case"]))
    print(f"### {name}: ΔP/P0 and ΔT/T0 under the chosen reading\n")
    print("| case | d_I/d_p | ρ_I/ρ_p | y0 [m] | ΔP/P0 ± SE | ΔT/T0 ± SE | P0 centred [Pa] | P0 fixed point [Pa] | P0 hydrostatic [Pa] | P1 [Pa] |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for r in rows:
        d = r.get("delta_p") or {}
        e = lambda k: d.get(k) or {}
        def v(x):
            return "" if x.get("value") is None else (
                f"{x['value']:.3f} ± {x['se']:.3f}" if x.get("se") is not None else f"{x['value']:.3f}")
        eq10 = next((x for x in d.get("readings", []) if x.get("reading") == "all/bed/sphere"), {})
        p0c = eq10.get("p0_centred_pa") or {}
        hyd = r.get("p0_hydrostatic_pa")
        print("| " + " | ".join([
            r["_case"], f"{r['d_over_dp']:.1f}", f"{r['rho_i_over_rho_p']:.3f}", f"{r['y0_m']:.3f}",
            v(e("dp_over_p0")), v(e("dt_over_t0")),
            "" if p0c.get("value") is None else f"{p0c['value']:.0f} ± {p0c['se']:.0f}",
            "" if e("p0_point_pa").get("value") is None else f"{e('p0_point_pa')['value']:.0f} ± {e('p0_point_pa')['se']:.0f}",
            "" if hyd is None else f"{hyd:.0f}",
            f"{r.get('p1_pa', float('nan')):.0f}",
        ]) + " |")
    print()


def main():
    root = sys.argv[1] if len(sys.argv) > 1 else os.path.dirname(os.path.abspath(__file__))
    for name in sorted(os.listdir(root)):
        p = os.path.join(root, name, "sweep.csv")
        if os.path.isfile(p):
            table(name, read(p))
            chosen_table(name, os.path.join(root, name))


if __name__ == "__main__":
    main()
