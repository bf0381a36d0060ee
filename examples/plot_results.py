#!/usr/bin/env python3
"""Plot a granlift sweep and a run: Fig. 5 (profiles) and Fig. 7 (lift against size).

    python3 examples/plot_results.py --sweep runs/fig7/sweep.csv --profiles runs/chute25/profiles.csv [--out figs]

Reads granlift's CSV files with the standard library only (`#` comment lines, then a header
line; every value a number, or true/false). With matplotlib installed it writes
`fig5_profiles.png` and `fig7_lift_vs_size.png` into --out (default: the current folder);
without it (or with --text) it prints the same data as text tables. Either input may be
left out.
"""
import argparse
import csv
import math
import os
import sys


def read_table(path):
    """The columns of a granlift CSV file as {name: [values]}; a bad value is an error that
    names the file, line and column."""
    with open(path, newline="") as f:
        lines = [(k + 1, l) for k, l in enumerate(f.read().splitlines())]
    body = [(k, l) for k, l in lines if l.strip() and not l.startswith("#")]
    if not body:
        sys.exit(f"{path}: no header line")
    (hline, header), rows = body[0], body[1:]
    names = next(csv.reader([header]))
    cols = {n: [] for n in names}
    for k, l in rows:
        vals = next(csv.reader([l]))
        if len(vals) < len(names):
            # profiles.csv leaves the coarse-grained columns out where they are missing
            vals = vals + ["nan"] * (len(names) - len(vals))
        for c, (n, v) in enumerate(zip(names, vals)):
            v = v.strip()
            if v == "":
                # sweep.csv leaves a value empty where it does not apply (its header says so)
                x = float("nan")
            elif v in ("true", "false"):
                x = 1.0 if v == "true" else 0.0
            else:
                try:
                    x = float(v)
                except ValueError:
                    sys.exit(f"{path}:{k}: column {c + 1} ({n}): `{v}` is not a number")
            cols[n].append(x)
    return cols


def fig5(prof):
    """Fig. 5: pressure, solid fraction, temperature and velocity against height."""
    y = prof["y_m"]
    panels = [
        ("P [Pa]", prof.get("cg_p_pa") or prof.get("weight_above_pa")),
        ("phi", prof.get("cg_phi") or prof["phi"]),
        ("T [J]", prof.get("cg_t_j")),
        ("u_x [m/s]", prof.get("cg_ux_m_s") or prof["ux_m_s"]),
    ]
    return y, [(name, v) for name, v in panels if v is not None]


def fig7(sweep):
    """Fig. 7: lift against d_I/d_p, mean and standard error over the seeds of each size,
    with the Eq. (32)-(33) model beside it."""
    by = {}
    for k, d in enumerate(sweep["d_over_dp"]):
        by.setdefault(d, []).append(k)
    out = []
    for d in sorted(by):
        ks = by[d]
        lift = [sweep["lift"][k] for k in ks]
        se = [sweep["lift_se"][k] for k in ks]
        m = sum(lift) / len(lift)
        e = math.sqrt(sum(s * s for s in se)) / len(se)
        model = sum(sweep["eq32_33"][k] for k in ks) / len(ks) if "eq32_33" in sweep else float("nan")
        out.append((d, m, e, model, len(ks)))
    return out


def text(prof, sweep):
    if prof is not None:
        y, panels = fig5(prof)
        print("Fig. 5 (profiles): " + ", ".join(n for n, _ in panels) + " against y")
        print("  " + " ".join(f"{h:>12}" for h in ["y [m]"] + [n for n, _ in panels]))
        for k in range(len(y)):
            if prof["phi"][k] <= 0:
                continue
            print("  " + " ".join(f"{v:>12.4g}" for v in [y[k]] + [p[k] for _, p in panels]))
    if sweep is not None:
        print("Fig. 7 (lift against d_I/d_p): mean +- standard error over seeds, Eq. (32)-(33)")
        print(f"  {'d_I/d_p':>8} {'lift':>9} {'se':>9} {'eq32_33':>9} {'cases':>5}")
        for d, m, e, model, n in fig7(sweep):
            print(f"  {d:>8.3g} {m:>9.3f} {e:>9.3f} {model:>9.3f} {n:>5}")


def plots(prof, sweep, out):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    written = []
    if prof is not None:
        y, panels = fig5(prof)
        fig, axes = plt.subplots(1, len(panels), figsize=(3 * len(panels), 4), sharey=True)
        for ax, (name, v) in zip(axes, panels):
            ax.plot(v, y, ".-")
            ax.set_xlabel(name)
        axes[0].set_ylabel("y [m]")
        fig.suptitle("Fig. 5: profiles")
        fig.tight_layout()
        p = os.path.join(out, "fig5_profiles.png")
        fig.savefig(p)
        written.append(p)
    if sweep is not None:
        rows = fig7(sweep)
        fig, ax = plt.subplots(figsize=(5, 4))
        ax.errorbar([r[0] for r in rows], [r[1] for r in rows], yerr=[r[2] for r in rows], fmt="o", label="granlift")
        ax.plot([r[0] for r in rows], [r[3] for r in rows], "-", label="Eq. (32)-(33)")
        ax.axhline(1.0, color="grey", lw=0.5)
        ax.set_xlabel("d_I / d_p")
        ax.set_ylabel("lift = F_lift / (m_I g_y)")
        ax.legend()
        fig.suptitle("Fig. 7: lift against intruder size")
        fig.tight_layout()
        p = os.path.join(out, "fig7_lift_vs_size.png")
        fig.savefig(p)
        written.append(p)
    for p in written:
        print(f"wrote {p}")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sweep", help="a sweep's sweep.csv")
    ap.add_argument("--profiles", help="a run's profiles.csv")
    ap.add_argument("--out", default=".", help="folder for the figures")
    ap.add_argument("--text", action="store_true", help="print tables, draw nothing")
    a = ap.parse_args()
    if not a.sweep and not a.profiles:
        ap.error("give --sweep, --profiles or both")
    prof = read_table(a.profiles) if a.profiles else None
    sweep = read_table(a.sweep) if a.sweep else None
    if sweep is not None:
        for c in ("d_over_dp", "lift", "lift_se"):
            if c not in sweep:
                sys.exit(f"{a.sweep}: no column {c} (is it a granlift sweep.csv?)")
    if prof is not None and "y_m" not in prof:
        sys.exit(f"{a.profiles}: no column y_m (is it a granlift profiles.csv?)")
    text(prof, sweep)
    if a.text:
        return
    try:
        import matplotlib  # noqa: F401
    except ImportError:
        print("matplotlib is not installed: text only (pip install matplotlib for figures)")
        return
    os.makedirs(a.out, exist_ok=True)
    plots(prof, sweep, a.out)


if __name__ == "__main__":
    main()
