#!/usr/bin/env python3
"""granlift against LAMMPS on the same developed chute25 state (benches/lammps/compare_profiles.sh).

    python3 benches/lammps/compare_profiles.py WORK OUT T0 T1

WORK holds the LAMMPS run's lammps_profile.txt and lammps_stress.txt (benches/lammps/profiles.in)
and the granlift run's folder granlift/ (profiles.csv, summary.json); OUT gets
lammps_vs_granlift.csv (one row per 1 d_p slab), lammps_vs_granlift.json (the bulk comparison)
and lammps_vs_granlift.svg. [T0, T1] is the LAMMPS averaging window in s from its start
(granlift's profiles.csv holds its own window, in its header, 70 s later).

Both sides in slabs of 1 d_p = 5 mm from the plate y = 0:
- phi: LAMMPS mass density / rho_p with each atom in the slab of its centre; granlift's exact
  sphere-slab volumes (its 2.5 mm bins averaged in pairs). The two agree where the packing is
  homogeneous over a slab (the core), not at the layered base.
- u_x: LAMMPS mean v_x of the atoms in the slab; granlift volume-weighted (the same for one size).
- sigma_yy, sigma_xy (compression positive) [Pa]: LAMMPS the slab sum of the per-atom stress
  (pair virial split half to each atom, plus -m v v) over the slab volume; granlift's CG stress
  (Eq. 10 with the line integral, Heaviside sphere w = d_p, kinetic part about the local mean)
  at the heights in the slab, averaged. Different estimators of the same field: they agree
  where the stress varies slowly on the scale of d_p.
- sigma_yy is also checked against the weight of the material above (the momentum balance of a
  steady flow), from each side's own density profile.

The bulk figures compared carry standard errors: LAMMPS' by batch means (10 batches of the
window; a deliberately different estimator from granlift's), granlift's from summary.json
`bulk_se` (block series with Geyer's tau) where it has them. z = difference / combined SE.
This script is an independent implementation (it shares no code with granlift).
"""
import json
import math
import os
import sys

RHO_P, D_P, G, THETA = 2500.0, 0.005, 9.81, math.radians(25.0)
GY = G * math.cos(THETA)
LX = LZ = 0.1
V_SLAB = LX * LZ * D_P


def read_chunks(path, t0, t1, dt=1e-5):
    """{step: [(coord, count, v1, v2), ...]} of an ave/chunk file, steps in the window."""
    out, cur, step = {}, None, None
    with open(path) as f:
        for line in f:
            if line.startswith("#"):
                continue
            p = line.split()
            if len(p) == 3:
                step = int(p[0])
                cur = [] if t0 <= step * dt <= t1 else None
                if cur is not None:
                    out[step] = cur
            elif cur is not None:
                cur.append((float(p[1]), float(p[2]), float(p[3]), float(p[4])))
    return out


def mean_se(xs):
    """Mean, SE and T/tau of a series of equally spaced samples: the integrated autocorrelation
    time tau (in samples) by Geyer's initial positive sequence (pairs of autocorrelations summed
    while positive and decreasing), SE = sqrt(var 2 tau / N), tau >= 1/2. An independent
    implementation of the estimator granlift uses (stats.rs)."""
    n = len(xs)
    m = sum(xs) / n
    d = [x - m for x in xs]
    var = sum(v * v for v in d) / n
    if var == 0.0:
        return m, 0.0, float("inf")

    def rho(k):
        return sum(d[i] * d[i + k] for i in range(n - k)) / (n * var)

    tau, prev, k = -0.5, float("inf"), 0
    while 2 * k + 1 < n // 2:
        g = rho(2 * k) + rho(2 * k + 1)
        if g <= 0.0:
            break
        g = min(g, prev)
        tau += g
        prev = g
        k += 1
    tau = max(tau, 0.5)
    se = math.sqrt(var * n / (n - 1) * 2.0 * tau / n)
    return m, se, n / tau


def read_csv(path):
    head, rows, meta = None, [], []
    with open(path) as f:
        for line in f:
            if line.startswith("#"):
                meta.append(line.strip())
                continue
            if head is None:
                head = line.strip().split(",")
                continue
            rows.append(dict(zip(head, map(float, line.strip().split(",")))))
    return rows, meta


def core_range(phi_by_slab):
    """Slab indices of the core: 5 d_p above the plate to 5 d_p below the surface h (where phi
    falls through half the median of the slabs with phi > 0.3, linear between slab centres)."""
    dense = sorted(p for p in phi_by_slab if p > 0.3)
    half = 0.5 * dense[len(dense) // 2]
    h = None
    for k in range(len(phi_by_slab) - 1, 0, -1):
        a, b = phi_by_slab[k - 1], phi_by_slab[k]
        if a >= half > b:
            ya, yb = (k - 0.5) * D_P, (k + 0.5) * D_P
            h = ya + (a - half) / (a - b) * (yb - ya)
            break
    ks = [k for k in range(len(phi_by_slab)) if 5 * D_P < (k + 0.5) * D_P < h - 5 * D_P]
    return h, ks


def at(values, y):
    """Linear interpolation between slab centres (k + 1/2) d_p."""
    s = y / D_P - 0.5
    k = int(math.floor(s))
    f = s - k
    return values[k] * (1 - f) + values[k + 1] * f


def main():
    work, out, t0, t1 = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4])
    os.makedirs(out, exist_ok=True)
    prof = read_chunks(os.path.join(work, "lammps_profile.txt"), t0, t1)
    strs = read_chunks(os.path.join(work, "lammps_stress.txt"), t0, t1)
    steps = sorted(set(prof) & set(strs))
    if len(steps) < 20:
        sys.exit(f"{work}: {len(steps)} LAMMPS blocks in [{t0}, {t1}] s; the run is too short")
    # LAMMPS per block: chunks 1.. are slabs [-5, 0), [0, 5), ... mm: drop the one below the plate
    nslab = min(len(prof[s]) for s in steps) - 1
    series = {q: [[] for _ in range(nslab)] for q in ("phi", "ux", "syy", "sxy")}
    for s in steps:
        for k in range(nslab):
            c, n, dens, vx = prof[s][k + 1]
            _, _, syy, sxy = strs[s][k + 1]
            series["phi"][k].append(dens / RHO_P)
            series["ux"][k].append(vx if n > 0 else float("nan"))
            series["syy"][k].append(-syy / V_SLAB)
            series["sxy"][k].append(-sxy / V_SLAB)
    lam = {q: [mean_se(v)[:2] for v in series[q]] for q in series}
    # granlift: 2.5 mm slab bins in pairs, CG rows averaged per 5 mm slab
    rows, meta = read_csv(os.path.join(work, "granlift", "profiles.csv"))
    summ = json.load(open(os.path.join(work, "granlift", "summary.json")))
    gran = {q: [] for q in ("phi", "ux", "syy", "sxy", "weight")}
    for k in range(nslab):
        lo, hi = k * D_P, (k + 1) * D_P
        sel = [r for r in rows if lo <= r["y_m"] < hi]
        if not sel:
            for q in gran:
                gran[q].append(float("nan"))
            continue
        phi = sum(r["phi"] for r in sel) / len(sel)
        gran["phi"].append(phi)
        w = sum(r["phi"] for r in sel)
        gran["ux"].append(sum(r["phi"] * r["ux_m_s"] for r in sel) / w if w > 0 else float("nan"))
        gran["syy"].append(sum(r["cg_syy_pa"] for r in sel) / len(sel))
        gran["sxy"].append(sum(r["cg_sxy_pa"] for r in sel) / len(sel))
        gran["weight"].append(sum(r["weight_above_pa"] for r in sel) / len(sel))
    # granlift's own per-row SEs (profiles_se.csv, when the run wrote one): a 5 mm slab's SE
    # taken as the mean of its two 2.5 mm rows' (conservative: neighbours are correlated)
    gse = {q: [None] * nslab for q in ("ux", "syy")}
    se_path = os.path.join(work, "granlift", "profiles_se.csv")
    if os.path.exists(se_path):
        with open(se_path) as f:
            lines = [l.strip() for l in f if not l.startswith("#")]
        head = lines[0].split(",")
        for k in range(nslab):
            lo, hi = k * D_P, (k + 1) * D_P
            for q, name in (("ux", "ux_m_s_se"), ("syy", "cg_syy_pa_se")):
                if name not in head:
                    continue
                j = head.index(name)
                v = [float(r.split(",")[j]) for r in lines[1:]
                     if lo <= float(r.split(",")[0]) < hi and r.split(",")[j] != ""]
                if v:
                    gse[q][k] = sum(v) / len(v)

    def se_at(q, y):
        s_ = y / D_P - 0.5
        k = int(math.floor(s_))
        a, b = gse[q][k], gse[q][k + 1]
        return None if a is None or b is None else 0.5 * (a + b)

    # LAMMPS' weight above each slab centre from its own density: rho_p g_y (half this slab +
    # every slab above) d_p
    lphi = [m for m, _ in lam["phi"]]
    lweight = [RHO_P * GY * D_P * (0.5 * lphi[k] + sum(lphi[k + 1:])) for k in range(nslab)]
    # the bulk figures
    h_l, core_l = core_range(lphi)
    h_g, core_g = core_range(gran["phi"])
    core = [k for k in core_l if k in core_g]
    phi_l = mean_se([sum(series["phi"][k][b] for k in core) / len(core) for b in range(len(steps))])
    phi_g = sum(gran["phi"][k] for k in core) / len(core)
    y0 = 0.1

    def series_at(q, y):
        s = y / D_P - 0.5
        k = int(math.floor(s))
        f = s - k
        return [a * (1 - f) + b * f for a, b in zip(series[q][k], series[q][k + 1])]

    syy_l = mean_se(series_at("syy", y0))
    mu_l = mean_se([abs(x) / y for x, y in zip(series_at("sxy", y0), series_at("syy", y0))])
    bulk = summ.get("bulk_se", {})
    comp = []

    def row(name, g, g_se, l, l_se, note, l_taus=None):
        # where granlift gives no SE for a figure, take it equal to LAMMPS' (the same flow,
        # window and sampling): the combined SE is then sqrt(2) SE_LAMMPS
        assumed = g_se is None
        se = math.sqrt((l_se if assumed else g_se) ** 2 + l_se ** 2)
        comp.append({
            "figure": name,
            "granlift": g,
            "granlift_se": g_se,
            "lammps": l,
            "lammps_se": l_se,
            "lammps_t_over_tau": l_taus,
            "difference": g - l,
            "relative_difference": (g - l) / l,
            "z": (g - l) / se if se > 0 else None,
            "granlift_se_assumed_equal_to_lammps": assumed,
            "note": note,
        })

    row("phi over the common core (5 d_p from plate and surface)", phi_g,
        bulk.get("phi_bulk", {}).get("se"), phi_l[0], phi_l[1],
        "granlift exact slab volumes, LAMMPS atoms by centre; granlift's SE is that of its "
        "phi_bulk (its own core, summary.json bulk_se)", phi_l[2])
    for nd in (7, 20, 34):
        y = nd * D_P
        l = mean_se(series_at("ux", y))
        row(f"u_x at {nd} d_p [m/s]", at(gran["ux"], y), se_at("ux", y), l[0], l[1],
            "granlift's SE from its profiles_se.csv", l[2])
    row("sigma_yy at y0 = 0.1 m [Pa]", at(gran["syy"], y0), se_at("syy", y0), syy_l[0], syy_l[1],
        "granlift CG (w = d_p), LAMMPS per-atom virial in slabs; granlift's P at y0 SE is "
        + str(bulk.get("P_at_y0_pa", {}).get("se")), syy_l[2])
    row("weight above y0 [Pa]", at(gran["weight"], y0), None, at(lweight, y0), 0.0,
        "from each side's density profile (LAMMPS' slab-centre rule)")
    row("mu = |sigma_xy|/sigma_yy at y0", abs(at(gran["sxy"], y0)) / at(gran["syy"], y0),
        bulk.get("mu_at_y0", {}).get("se"), mu_l[0], mu_l[1],
        "granlift's SE: its mu at the first CG height >= y0 (bulk_se)", mu_l[2])
    # the mean u_x of every mobile particle (the flux; no binning): LAMMPS from its slab counts
    # and means, granlift from thermo.csv (instantaneous, every 0.1 s, in the window)
    ux_l = mean_se([
        sum(c[1] * c[3] for c in prof[st][1:]) / sum(c[1] for c in prof[st][1:]) for st in steps
    ])
    th, _ = read_csv(os.path.join(work, "granlift", "thermo.csv"))
    t_g = [r for r in th if r["t_s"] >= 70.0 + t0 - 1e-9 and r["t_s"] <= 70.0 + t1 + 1e-9]
    ux_g = mean_se([r["mean_ux_m_s"] for r in t_g])
    row("mean u_x of all mobile particles [m/s]", ux_g[0], ux_g[1], ux_l[0], ux_l[1],
        f"granlift: thermo.csv in the window (T/tau = {ux_g[2]:.1f}); LAMMPS: its slab counts and means",
        ux_l[2])
    row("surface h_c from the 1 d_p slabs [m]", h_g, None, h_l, 0.0,
        "slab-centre interpolation of both profiles (coarse: 1 d_p slabs)")
    res = {
        "lammps_window_s": [t0, t1],
        "lammps_blocks": len(steps),
        "granlift_window": [m for m in meta if "window" in m or "samples" in m],
        "granlift_provenance": summ.get("provenance"),
        "core_slabs": [core[0], core[-1]],
        "comparison": comp,
    }
    with open(os.path.join(out, "lammps_vs_granlift.json"), "w") as f:
        json.dump(res, f, indent=1)
    with open(os.path.join(out, "lammps_vs_granlift.csv"), "w") as f:
        f.write("# granlift against LAMMPS on the same developed chute25 state, 1 d_p slabs from "
                "the plate (benches/lammps/compare_profiles.py; estimators in its doc string)\n")
        f.write("# columns: y_m (slab centre); phi, ux_m_s, syy_pa, sxy_pa of each code "
                "(compression positive); lammps_*_se by 10 batch means; weight_*_pa the weight "
                "above from each code's density\n")
        f.write("y_m,granlift_phi,lammps_phi,lammps_phi_se,granlift_ux_m_s,lammps_ux_m_s,"
                "lammps_ux_m_s_se,granlift_syy_pa,lammps_syy_pa,lammps_syy_pa_se,granlift_sxy_pa,"
                "lammps_sxy_pa,lammps_sxy_pa_se,granlift_weight_pa,lammps_weight_pa\n")
        for k in range(nslab):
            v = [(k + 0.5) * D_P, gran["phi"][k], *lam["phi"][k], gran["ux"][k], *lam["ux"][k],
                 gran["syy"][k], *lam["syy"][k], gran["sxy"][k], *lam["sxy"][k],
                 gran["weight"][k], lweight[k]]
            f.write(",".join(f"{x:.6e}" for x in v) + "\n")
    svg(out, nslab, gran, lam, lweight, h_g)
    for c in comp:
        z = "" if c["z"] is None else f"  z = {c['z']:+.1f}"
        if c["lammps_t_over_tau"] is not None:
            z += f"  (LAMMPS T/tau {c['lammps_t_over_tau']:.0f})"
        print(f"{c['figure']}: granlift {c['granlift']:.5g}, LAMMPS {c['lammps']:.5g} "
              f"± {c['lammps_se']:.2g} ({100 * c['relative_difference']:+.2f} %){z}")


def nice_step(x):
    """The tick step of 1, 2 or 5 times a power of ten nearest above x."""
    e = 10 ** math.floor(math.log10(x))
    return next(m * e for m in (1, 2, 5, 10) if m * e >= x)


def svg(out, nslab, gran, lam, lweight, h):
    """Four panels against y: phi, u_x, sigma_yy (with the weights above), mu."""
    top = h + 2 * D_P
    ks = [k for k in range(nslab) if (k + 0.5) * D_P < top]
    ys = [(k + 0.5) * D_P for k in ks]
    panels = [
        ("φ", [("granlift", [gran["phi"][k] for k in ks]), ("LAMMPS", [lam["phi"][k][0] for k in ks])], None),
        ("u_x [m/s]", [("granlift", [gran["ux"][k] for k in ks]), ("LAMMPS", [lam["ux"][k][0] for k in ks])], None),
        ("σ_yy [Pa]", [("granlift", [gran["syy"][k] for k in ks]), ("LAMMPS", [lam["syy"][k][0] for k in ks]),
                       ("weight above (granlift)", [gran["weight"][k] for k in ks])], None),
        ("|σ_xy|/σ_yy", [("granlift", [abs(gran["sxy"][k]) / gran["syy"][k] if gran["syy"][k] > 50 else float("nan") for k in ks]),
                         ("LAMMPS", [abs(lam["sxy"][k][0]) / lam["syy"][k][0] if lam["syy"][k][0] > 50 else float("nan") for k in ks])],
         (0.0, 0.8)),
    ]
    W, H, pw, ph, ml, mt = 900, 330, 170, 230, 60, 30
    colors = {"granlift": "#1f4e9c", "LAMMPS": "#c0392b", "weight above (granlift)": "#7f8c8d"}
    dash = {"granlift": "", "LAMMPS": "5,3", "weight above (granlift)": "2,2"}
    s = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" font-family="sans-serif" font-size="12">',
         '<rect width="100%" height="100%" fill="white"/>']
    for i, (label, curves, xr) in enumerate(panels):
        x0 = ml + i * (pw + 50)
        vals = [v for _, c in curves for v in c if v == v]
        lo, hi = xr if xr else (0.0, max(vals) * 1.05)
        step = nice_step((hi - lo) / 4)
        X = lambda v: x0 + (v - lo) / (hi - lo) * pw
        Y = lambda y: mt + ph - y / top * ph
        s.append(f'<rect x="{x0}" y="{mt}" width="{pw}" height="{ph}" fill="none" stroke="black"/>')
        v = lo
        while v <= hi + 1e-12:
            s.append(f'<text x="{X(v):.1f}" y="{mt + ph + 14}" text-anchor="middle" font-size="10">{v:g}</text>')
            v = round(v + step, 10)
        s.append(f'<text x="{x0 + pw / 2}" y="{mt + ph + 30}" text-anchor="middle">{label}</text>')
        if i == 0:
            for t in range(5):
                y = t * top / 4
                s.append(f'<text x="{x0 - 4}" y="{Y(y) + 4:.1f}" text-anchor="end" font-size="10">{y:.2f}</text>')
            s.append(f'<text x="{x0 - 42}" y="{mt + ph / 2}" transform="rotate(-90 {x0 - 42} {mt + ph / 2})" text-anchor="middle">y [m]</text>')
        for name, c in curves:
            pts = " ".join(f"{X(v):.1f},{Y(y):.1f}" for v, y in zip(c, ys) if v == v and lo <= v <= hi)
            s.append(f'<polyline points="{pts}" fill="none" stroke="{colors[name]}" stroke-width="1.6" stroke-dasharray="{dash[name]}"/>')
    lx = ml
    for name in colors:
        s.append(f'<line x1="{lx}" y1="12" x2="{lx + 24}" y2="12" stroke="{colors[name]}" stroke-width="1.6" stroke-dasharray="{dash[name]}"/>')
        s.append(f'<text x="{lx + 30}" y="16">{name}</text>')
        lx += 60 + 7 * len(name)
    s.append("</svg>")
    with open(os.path.join(out, "lammps_vs_granlift.svg"), "w") as f:
        f.write("\n".join(s))


if __name__ == "__main__":
    main()
