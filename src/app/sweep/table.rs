//! `sweep.csv` (one row per case: the lift and the models beside it, with the statistics of
//! every number, docs/statistics.md) and `sweep_seeds.csv` (the seeds of each case
//! combined: weighted means, SEs and the chi-square check of their scatter).

use super::file::Sweep;
use crate::lift::experiment::LiftResult;
use crate::output::atomic::write_atomic;
use crate::stats::Average;
use std::path::Path;

/// Columns of `sweep.csv`: the original ones, then the statistics of every number (see
/// docs/statistics.md).
pub const COLUMNS: &str = "d_over_dp,rho_i_over_rho_p,theta_deg,y0_m,seed,lift,lift_se,spring_over_weight,dp_over_p0,dt_over_t0,eq32_33,f_bn_over_weight,jing,vdv_b130,vdv_b93,archimedes,phi,phi_i,i_theta,mu_bulk,neutral_rho_i_over_rho_p,window_start_s,window_end_s,averaging_s,flow_steady,\
lift_avg_s,lift_tau_s,lift_t_over_tau,lift_resolved,spring_over_weight_se,\
p1_pa,p1_pa_se,p1_pa_avg_s,p1_pa_tau_s,t1_j,t1_j_se,t1_j_avg_s,t1_j_tau_s,\
p0_pa,p0_pa_se,p0_pa_avg_s,p0_pa_tau_s,t0_j,t0_j_se,t0_j_avg_s,t0_j_tau_s,\
dp_over_p0_se,dp_over_p0_avg_s,dp_over_p0_resolved,dt_over_t0_se,dt_over_t0_avg_s,dt_over_t0_resolved,\
eq32_33_se,eq32_33_avg_s,eq32_33_resolved,f_bn_over_weight_se,f_bn_over_weight_avg_s,f_bn_over_weight_resolved,\
neutral_rho_i_over_rho_p_se,neutral_rho_i_over_rho_p_avg_s,\
jing_se,vdv_b130_se,vdv_b93_se,archimedes_se,\
intruders,min_gap_over_dp,gap_valid,\
phi_se,phi_avg_s,phi_tau_s,phi_i_se,phi_i_avg_s,phi_i_tau_s,i_theta_se,i_theta_avg_s,i_theta_tau_s,mu_bulk_se,mu_bulk_avg_s,mu_bulk_tau_s,\
p0_hydrostatic_pa,p0_hydrostatic_pa_se,lane_k_z";

fn csv_row(r: &LiftResult) -> String {
    let o = |v: Option<f64>| v.map(|x| format!("{x:.6e}")).unwrap_or_default();
    let mut row = format!(
        "{},{},{},{},{},{:.6e},{:.6e},{:.6e},{},{},{},{},{},{},{},{},{},{},{},{},{},{:.4},{:.4},{:.4},{}",
        r.d_over_dp,
        r.rho_i_over_rho_p,
        r.theta_deg,
        r.y0_m,
        r.seed,
        r.lift,
        r.lift_se,
        r.spring_over_weight,
        o(r.dp_over_p0),
        o(r.dt_over_t0),
        o(r.eq33),
        o(r.f_bn_over_weight),
        o(r.jing),
        o(r.vdv_b130),
        o(r.vdv_b93),
        o(r.archimedes),
        o(r.phi),
        o(r.phi_i),
        o(r.i_theta),
        o(r.mu_bulk),
        o(r.neutral_rho_i_over_rho_p),
        r.window_s[0],
        r.window_s[1],
        r.window_s[1] - r.window_s[0],
        r.flow_steady
    );
    row += &format!(
        ",{:.4},{:.6e},{:.1},{},{:.6e}",
        r.lift_avg_s, r.lift_tau_s, r.lift_t_over_tau, r.lift_resolved, r.lift_se
    );
    // a measured average: value, SE, averaging time, τ
    let m = |a: Option<Average>| match a {
        Some(a) => format!(
            ",{:.6e},{:.6e},{:.4},{:.6e}",
            a.mean, a.se, a.avg_s, a.tau_s
        ),
        None => ",,,,".into(),
    };
    for a in [r.p1, r.t1, r.p0, r.t0] {
        row += &m(a);
    }
    // a derived number: SE, averaging time (of its least resolved input), resolved
    let d = |a: Option<Average>, flag: bool| match a {
        Some(a) if flag => format!(",{:.6e},{:.4},{}", a.se, a.avg_s, a.resolved),
        Some(a) => format!(",{:.6e},{:.4}", a.se, a.avg_s),
        None if flag => ",,,".into(),
        None => ",,".into(),
    };
    for a in [r.dp_over_p0_avg, r.dt_over_t0_avg, r.eq33_avg, r.f_bn_avg] {
        row += &d(a, true);
    }
    row += &d(r.neutral_avg, false);
    // Jing, van der Vaart and Archimedes by propagation from φ, φ_I, I_θ, μ
    for a in [r.jing_avg, r.vdv_b130_avg, r.vdv_b93_avg, r.archimedes_avg] {
        row += &a
            .map(|a| format!(",{:.6e}", a.se))
            .unwrap_or_else(|| ",".into());
    }
    // the intruder lattice: its size, smallest surface gap over d_p, validity
    let n = r.lattice.map_or(1, |[nx, nz]| nx * nz);
    row += &format!(
        ",{n},{},{}",
        r.min_gap_over_dp
            .map(|g| format!("{g:.4}"))
            .unwrap_or_default(),
        r.gap_valid.map(|v| v.to_string()).unwrap_or_default()
    );
    // the model inputs' SEs, averaging times and τ (their values are the columns above)
    for a in [r.phi_avg, r.phi_i_avg, r.i_theta_avg, r.mu_avg] {
        row += &match a {
            Some(a) => format!(",{:.6e},{:.4},{:.6e}", a.se, a.avg_s, a.tau_s),
            None => ",,,".into(),
        };
    }
    row += &format!(
        ",{},{},{}",
        o(r.p0_hydrostatic_pa),
        o(r.p0_hydrostatic_avg.map(|a| a.se)),
        r.lane_k_z.unwrap_or(0.0)
    );
    row
}

/// Columns of `sweep_seeds.csv`.
pub const SEED_COLUMNS: &str = "d_over_dp,rho_i_over_rho_p,theta_deg,y0_m,seeds,lift,lift_se,lift_chi2,lift_dof,lift_p_value,dp_over_p0,dp_over_p0_se,dp_over_p0_chi2,dp_over_p0_p_value,dt_over_t0,dt_over_t0_se,dt_over_t0_chi2,dt_over_t0_p_value,lift_avg_s_total,all_resolved,intruders,lane_k_z";

/// The seeds of each (θ, y0, ρ_I/ρ_p, d_I/d_p) combined: weighted means, SEs and the
/// chi-square check of their scatter ([`crate::lift::seeds::combine`]).
pub fn seed_table(rs: &[&LiftResult]) -> String {
    use crate::lift::seeds::combine;
    let mut s = String::from(SEED_COLUMNS);
    s += "\n";
    let key = |r: &LiftResult| {
        (
            r.theta_deg,
            r.y0_m,
            r.rho_i_over_rho_p,
            r.d_over_dp,
            r.lattice.map_or(1, |[nx, nz]| nx * nz),
            r.lane_k_z.map(f64::to_bits),
        )
    };
    let mut k = 0;
    while k < rs.len() {
        let group: Vec<&LiftResult> = rs[k..]
            .iter()
            .take_while(|r| key(r) == key(rs[k]))
            .copied()
            .collect();
        k += group.len();
        let g0 = group[0];
        let c = |f: &dyn Fn(&LiftResult) -> Option<(f64, f64)>| {
            let xs: Option<Vec<(f64, f64)>> = group.iter().map(|r| f(r)).collect();
            xs.and_then(|x| combine(&x))
        };
        let lift = c(&|r| Some((r.lift, r.lift_se)));
        let dp = c(&|r| Some((r.dp_over_p0?, r.dp_over_p0_avg?.se)));
        let dt = c(&|r| Some((r.dt_over_t0?, r.dt_over_t0_avg?.se)));
        let e = |v: Option<crate::lift::seeds::Combined>, dof: bool| match v {
            Some(c) if dof => format!(
                ",{:.6e},{:.6e},{:.4},{},{:.4}",
                c.mean, c.se, c.chi2, c.dof, c.p_value
            ),
            Some(c) => format!(
                ",{:.6e},{:.6e},{:.4},{:.4}",
                c.mean, c.se, c.chi2, c.p_value
            ),
            None if dof => ",,,,,".into(),
            None => ",,,,".into(),
        };
        s += &format!(
            "{},{},{},{},{}",
            g0.d_over_dp,
            g0.rho_i_over_rho_p,
            g0.theta_deg,
            g0.y0_m,
            group.len()
        );
        s += &e(lift, true);
        s += &e(dp, false);
        s += &e(dt, false);
        s += &format!(
            ",{:.4},{},{},{}\n",
            group.iter().map(|r| r.lift_avg_s).sum::<f64>(),
            group.iter().all(|r| r.lift_resolved),
            g0.lattice.map_or(1, |[nx, nz]| nx * nz),
            g0.lane_k_z.unwrap_or(0.0)
        );
    }
    s
}

/// The results in the table's order: θ, y0, ρ_I/ρ_p, d_I/d_p, lattice size, lane spring, seed
/// (so that the seeds of one case are adjacent, as `seed_table` needs).
fn sorted(results: &[LiftResult]) -> Vec<&LiftResult> {
    let mut rs: Vec<&LiftResult> = results.iter().collect();
    rs.sort_by(|a, b| {
        let n = |r: &LiftResult| r.lattice.map_or(1, |[nx, nz]| nx * nz);
        (
            a.theta_deg,
            a.y0_m,
            a.rho_i_over_rho_p,
            a.d_over_dp,
            n(a),
            a.lane_k_z.unwrap_or(0.0),
            a.seed,
        )
            .partial_cmp(&(
                b.theta_deg,
                b.y0_m,
                b.rho_i_over_rho_p,
                b.d_over_dp,
                n(b),
                b.lane_k_z.unwrap_or(0.0),
                b.seed,
            ))
            .unwrap_or(std::cmp::Ordering::Equal)
    });
    rs
}

/// Write `sweep.csv` from the results (sorted by the case parameters).
/// `threads`: the threads of each case's run (the header's provenance).
pub fn write_table(
    out: &Path,
    sw: &Sweep,
    results: &[LiftResult],
    threads: usize,
) -> std::io::Result<()> {
    let mut s = format!(
        "# granlift {} sweep {}: one row per case; forces normalised by m_I g_y\n",
        env!("CARGO_PKG_VERSION"),
        sw.name
    );
    s += &format!(
        "# {} (per case)\n",
        crate::output::provenance::Provenance::with_threads(threads).header_line_with_threads()
    );
    s += "# lift = F_lift/(m_I g_y) = 1 - <F_s,y>/(m_I g_y), lift_se its standard error s sqrt(2 tau/N) with tau the integrated autocorrelation time; spring_over_weight = -<F_s,y>/(m_I g_y) (paper's F_s, Fig. 6)\n";
    s += "# <x>_se: standard error; <x>_avg_s: averaging time [s] (derived numbers: of their least resolved input); <x>_tau_s: integrated autocorrelation time [s]; lift_t_over_tau = T/tau; <x>_resolved: T/tau >= 50 and the block-averaging cross-check agrees (docs/statistics.md)\n";
    s += "# p1_pa, t1_j: the intruder run's probe P [Pa] and T [J] over the window; p0_pa, t0_j: the reference run's at the fixed point y0 (not what dp_over_p0 divides by); SEs of dp_over_p0, dt_over_t0, eq32_33, f_bn_over_weight, neutral_rho_i_over_rho_p by the delta method (P1, T1 through their joint series); jing_se, vdv_*_se, archimedes_se by propagation from phi, i_theta, mu_bulk (the reference run's block series, bounded together as one run's) and phi_i (this run's phi_i.csv over the window, in quadrature); phi_i is the window mean where the run wrote phi_i.csv, else the final state's\n";
    s += "# intruders: nx*nz of the case's lattice; min_gap_over_dp: their smallest surface gap over the whole run over d_p, gap_valid: it stayed >= 2; lane_k_z: the intruders' lane spring in z [N/m] (0: free in z, the paper's set-up)\n";
    s += "# dp_over_p0, dt_over_t0: intruder run minus reference run at the intruder position, over P0 and T0 of the reference run centred on bed particles (the chosen reading, docs/delta-p.md; lift_*.json p0_basis says which P0 a case used); eq32_33 = (2 - exp(-dT/T0 + dP/P0)) rho_p/rho_I\n";
    s += &format!(
        "# jing: Eq. (7) times phi; vdv_*: van der Vaart Eq. (5)-(6) with phi_I from the radical Voronoi cell, Saffman scale Sigma = {:.6} (S = Sigma rho_p g_y d_p^2)\n",
        sw.vdv_sigma.unwrap_or(std::f64::consts::PI / 6.0)
    );
    s += COLUMNS;
    s += "\n";
    let rs = sorted(results);
    for r in &rs {
        s += &csv_row(r);
        s += "\n";
    }
    // the paper's set-up only: intruders free in z (a lane spring is a different experiment)
    let (pts, fit) =
        crate::lift::experiment::fit_a_over(rs.iter().copied().filter(|r| r.lane_k_z.is_none()));
    if let Some((a, se)) = fit {
        s += &format!(
            "# Eq. (29) York errors-in-variables fit through the origin over the {} cases: F_s = F_bn / a, a = {a:.4} +- {se:.4} (paper: 0.55 +- 0.035)\n",
            pts.len()
        );
    }
    for f in crate::lift::density_fit::density_fits(&rs) {
        s += &format!(
            "# Fig. 12 weighted fit through the origin at d_I/d_p = {}, theta = {} deg, y0 = {} m over {} density ratios: lift = s rho_p/rho_I, s = neutral rho_I/rho_p = {:.4} +- {:.4}, chi2 = {:.2} on {} dof, p = {:.3}\n",
            f.d_over_dp, f.theta_deg, f.y0_m, f.n, f.slope, f.slope_se, f.chi2, f.dof, f.p_value
        );
    }
    write_atomic(&out.join("sweep.csv"), s.as_bytes())?;
    let mut t = format!(
        "# granlift {} sweep {}: the seeds of each case combined\n",
        env!("CARGO_PKG_VERSION"),
        sw.name
    );
    t += "# <x>: inverse-variance weighted mean over the seeds, <x>_se = 1/sqrt(sum 1/se_i^2); <x>_chi2 = sum ((x_i - mean)/se_i)^2 with lift_dof = seeds - 1 degrees of freedom, <x>_p_value = P(chi2_dof >= chi2) (small: the quoted SEs understate the seeds' scatter; 1 with one seed)\n";
    t += "# lift_avg_s_total: the seeds' averaging times added [s]; all_resolved: every seed's lift average resolved (T/tau >= 50); intruders, lane_k_z: the group's lattice size and lane spring [N/m] (0: free in z)\n";
    t += &seed_table(&rs);
    write_atomic(&out.join("sweep_seeds.csv"), t.as_bytes())
}

#[cfg(test)]
mod stats_columns {
    use super::*;
    use crate::app::sweep::{case_scene, cases, load_sweep};
    use crate::scene::schema::IntruderLattice;
    use crate::scene::{load, to_ron};

    fn result(d: f64, seed: u64, lift: f64, se: f64) -> LiftResult {
        let a = Average {
            mean: 0.1,
            se: 0.01,
            avg_s: 5.0,
            tau_s: 0.05,
            t_over_tau: 100.0,
            tau_block_s: None,
            resolved: true,
            samples: 500,
        };
        LiftResult {
            d_over_dp: d,
            seed,
            lift,
            lift_se: se,
            lift_avg_s: 5.0,
            lift_resolved: true,
            dp_over_p0: Some(0.1),
            dp_over_p0_avg: Some(a),
            p1: Some(a),
            neutral_avg: Some(a),
            ..Default::default()
        }
    }

    /// `lattices` is a case dimension: a 1 × 1 case keeps the single intruder's tag and scene
    /// (and so its folder and hash), a 2 × 2 one gets `_L2x2` and the lattice.
    #[test]
    fn a_sweep_runs_each_case_with_each_lattice() {
        let dir = std::env::temp_dir().join(format!("granlift-sweep-lat-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("l.ron");
        std::fs::write(&p, "Sweep(name: \"l\", base: \"b.ron\", d_over_dp: [2.0], develop: 1.0, equilibrate: 0.1, measure: 5.0, reference_measure: 1.0, lattices: [IntruderLattice(nx: 1, nz: 1), IntruderLattice(nx: 2, nz: 2)])").unwrap();
        let sw = load_sweep(&p).unwrap();
        let (base, _, _) =
            load::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/quick.ron")).unwrap();
        let cs = cases(&sw, &base);
        assert_eq!(cs.len(), 2);
        assert_eq!(cs[0].tag(), "d2_r1_th25_y0.1_s1");
        assert_eq!(cs[1].tag(), "d2_r1_th25_y0.1_s1_L2x2");
        let single = case_scene(&sw, &base, &cs[0]);
        assert_eq!(single.intruder.as_ref().unwrap().lattice, None);
        assert!(
            !to_ron(&single).contains("lattice"),
            "the single case's scene is unchanged"
        );
        assert_eq!(
            case_scene(&sw, &base, &cs[1]).intruder.unwrap().lattice,
            Some(IntruderLattice { nx: 2, nz: 2 })
        );
        let _ = std::fs::remove_dir_all(dir);
    }

    /// `lane_k_z` is a case dimension too: 0 keeps the free intruder's tag and scene, k_z > 0
    /// gets `_kz{k_z}` and the intruder's `k_z`; a negative one is refused at its index.
    #[test]
    fn a_sweep_runs_each_case_with_each_lane_spring() {
        let dir = std::env::temp_dir().join(format!("granlift-sweep-lane-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let p = dir.join("l.ron");
        let text = |kz: &str| {
            format!(
                "Sweep(name: \"l\", base: \"b.ron\", d_over_dp: [2.0], develop: 1.0, equilibrate: 0.1, measure: 5.0, reference_measure: 1.0, lattices: [IntruderLattice(nx: 1, nz: 3)], lane_k_z: [{kz}])"
            )
        };
        std::fs::write(&p, text("0.0, 80.0")).unwrap();
        let sw = load_sweep(&p).unwrap();
        let (base, _, _) =
            load::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/quick.ron")).unwrap();
        let cs = cases(&sw, &base);
        assert_eq!(cs.len(), 2);
        assert_eq!(cs[0].tag(), "d2_r1_th25_y0.1_s1_L1x3");
        assert_eq!(cs[1].tag(), "d2_r1_th25_y0.1_s1_L1x3_kz80");
        let free = case_scene(&sw, &base, &cs[0]);
        assert_eq!(free.intruder.as_ref().unwrap().k_z, None);
        assert!(
            !to_ron(&free).contains("k_z"),
            "the free case's scene is unchanged"
        );
        assert_eq!(
            case_scene(&sw, &base, &cs[1]).intruder.unwrap().k_z,
            Some(80.0)
        );
        std::fs::write(&p, text("0.0, -5.0")).unwrap();
        let err = load_sweep(&p).unwrap_err();
        assert!(err.contains("lane_k_z[1]"), "{err}");
        let _ = std::fs::remove_dir_all(dir);
    }

    #[test]
    fn a_sweep_passes_its_adaptive_stop_to_the_cases() {
        let dir = std::env::temp_dir().join(format!("granlift-sweep-until-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        let write = |name: &str, extra: &str| {
            let p = dir.join(name);
            let text = format!(
                "Sweep(name: \"u\", base: \"b.ron\", d_over_dp: [2.0], develop: 1.0, equilibrate: 0.1, measure: 5.0, reference_measure: 1.0{extra})"
            );
            std::fs::write(&p, text).unwrap();
            p
        };
        let sw = load_sweep(&write(
            "ok.ron",
            ", until_se: UntilSe(se: 0.05, check_every: 5000)",
        ))
        .unwrap();
        assert_eq!(sw.until_se.as_ref().map(|u| u.se), Some(0.05));
        let (base, _, _) =
            load::load(&Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/quick.ron")).unwrap();
        let c = &cases(&sw, &base)[0];
        assert_eq!(case_scene(&sw, &base, c).time.until_se, sw.until_se);
        let e = load_sweep(&write(
            "bad.ron",
            ", until_se: UntilSe(se: 0.05, check_every: 15)",
        ))
        .unwrap_err();
        assert!(e.contains("bad.ron") && e.contains("multiple of 10"), "{e}");
        let e = load_sweep(&write("neg.ron", ", until_se: UntilSe(se: -1.0)")).unwrap_err();
        assert!(e.contains("positive number"), "{e}");
        let e = load_sweep(&write(
            "tau.ron",
            ", until_se: UntilSe(se: 0.05, min_t_over_tau: -3.0)",
        ))
        .unwrap_err();
        assert!(
            e.contains("min_t_over_tau and min_avg_s zero or positive"),
            "{e}"
        );
        let _ = std::fs::remove_dir_all(dir);
    }

    #[test]
    fn every_row_has_every_column() {
        let n = COLUMNS.split(',').count();
        for r in [result(2.0, 1, 1.0, 0.1), LiftResult::default()] {
            assert_eq!(csv_row(&r).split(',').count(), n);
        }
        let names: Vec<&str> = COLUMNS.split(',').collect();
        let mut dedup = names.clone();
        dedup.sort();
        dedup.dedup();
        assert_eq!(dedup.len(), names.len(), "column names are unique");
    }

    /// Two seeds × two lane springs: the table's order puts each case's seeds together, so
    /// `sweep_seeds.csv` has one row per lane spring with both seeds.
    #[test]
    fn seeds_are_combined_per_lane_spring() {
        let with = |seed, kz: Option<f64>| LiftResult {
            lane_k_z: kz,
            ..result(2.0, seed, 1.0, 0.1)
        };
        // in the sweep's case order: the lane spring innermost, the seed outermost
        let rs = [
            with(1, None),
            with(1, Some(80.0)),
            with(2, None),
            with(2, Some(80.0)),
        ];
        let t = seed_table(&sorted(&rs));
        let lines: Vec<&str> = t.lines().collect();
        assert_eq!(lines.len(), 3, "{t}");
        let head: Vec<&str> = lines[0].split(',').collect();
        let col = |line: &str, n: &str| {
            line.split(',')
                .nth(head.iter().position(|h| *h == n).unwrap())
                .unwrap()
                .to_string()
        };
        assert_eq!(col(lines[1], "seeds"), "2");
        assert_eq!(col(lines[2], "seeds"), "2");
        assert_eq!(col(lines[1], "lane_k_z"), "0");
        assert_eq!(col(lines[2], "lane_k_z"), "80");
    }

    #[test]
    fn seeds_are_combined_per_case() {
        // two seeds at d = 2 (1.0 ± 0.1 and 1.4 ± 0.1: mean 1.2, SE 0.1/sqrt 2, χ² = 8),
        // one at d = 4
        let rs = [
            result(2.0, 1, 1.0, 0.1),
            result(2.0, 2, 1.4, 0.1),
            result(4.0, 1, 0.9, 0.05),
        ];
        let refs: Vec<&LiftResult> = rs.iter().collect();
        let t = seed_table(&refs);
        let lines: Vec<&str> = t.lines().collect();
        assert_eq!(lines.len(), 3);
        let head: Vec<&str> = lines[0].split(',').collect();
        let row: Vec<&str> = lines[1].split(',').collect();
        assert_eq!(row.len(), head.len());
        let f = |n: &str| {
            row[head.iter().position(|h| *h == n).unwrap()]
                .parse::<f64>()
                .unwrap()
        };
        assert_eq!(f("seeds"), 2.0);
        // printed to 7 significant digits: ±1e-6
        assert!((f("lift") - 1.2).abs() < 1e-6);
        assert!((f("lift_se") - 0.1 / 2f64.sqrt()).abs() < 1e-6);
        assert!((f("lift_chi2") - 8.0).abs() < 1e-6);
        // P(χ²_1 ≥ 8) = erfc(2) = 0.004678
        assert!((f("lift_p_value") - 0.0047).abs() < 1e-4);
        assert!(lines[2].starts_with("4,"));
    }
}
