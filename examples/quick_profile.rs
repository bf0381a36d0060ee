//! Build a small chute in code, run it through the library API and print its profiles.
//!
//! ```sh
//! cargo run --release --example quick_profile                       # 0.5 s, about 10 s
//! cargo run --release --example quick_profile -- --duration 0.05 --out runs/qp
//! ```
//!
//! The scene is written as RON text from the parameters below (the same text a scene file
//! holds), parsed and validated by [`granlift::scene::load_text`] and run by
//! [`granlift::app::run::run`], which writes the usual run folder (`profiles.csv`,
//! `summary.json`, ...). The profiles are then read back from `profiles.csv` and printed:
//! solid fraction φ, mean u_x and the coarse-grained pressure P and temperature T per height.

use granlift::app::run::{RunOptions, run};
use std::path::{Path, PathBuf};

/// The scene: `count` particles of d_p = 5 mm on a rough base, inclined at `theta_deg`,
/// settled for `settle` s at θ = 0 and run to `duration` s; the profiles average the second
/// half of the run.
fn scene_text(count: usize, theta_deg: f64, settle: f64, duration: f64) -> String {
    format!(
        r#"Scene(
    name: "quick_profile",
    seed: 5,
    domain: Domain(lx: 0.05, lz: 0.025),
    gravity: Gravity(g: 9.81, theta_deg: {theta_deg}),
    species: [
        Species(name: "bed", diameter: 0.005, density: 2500.0),
        Species(name: "base", diameter: 0.01, density: 2500.0),
    ],
    contact: Contact(
        normal: Hertz(k_n: 6.41e4),
        damping: Eq8(gamma_n: 23.01),
        tangential: Eq9History(k_t: 18314.285714285714, gamma_t: 11.505, mu: 0.5),
    ),
    bed: Bed(species: "bed", count: {count}),
    base: RoughBase(species: "base", coverage: 0.5),
    time: Time(dt: 1e-5, duration: {duration}, settle: Settle(duration: {settle}, theta_deg: 0.0)),
    neighbour: Neighbour(block: 256),
    output: Output(thermo_every: 1000, profiles: SlabProfiles(every: 100, start: {start})),
    probes: Probes(profiles: CgProfiles(every: 200, start: {start})),
)"#,
        start = 0.5 * duration
    )
}

/// The rows of a granlift CSV file (`#` comment lines, then a header line) by column name.
fn read_csv(path: &Path) -> Result<(Vec<String>, Vec<Vec<f64>>), String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let head: Vec<String> = lines
        .next()
        .ok_or_else(|| format!("{}: no header line", path.display()))?
        .split(',')
        .map(str::to_string)
        .collect();
    let mut rows = vec![];
    for (k, l) in lines.enumerate() {
        let row = l
            .split(',')
            .map(|v| v.trim().parse::<f64>())
            .collect::<Result<Vec<f64>, _>>()
            .map_err(|e| format!("{}: data row {}: {e}", path.display(), k + 1))?;
        rows.push(row);
    }
    Ok((head, rows))
}

fn main() -> Result<(), String> {
    let mut duration: f64 = 0.5;
    let mut out = PathBuf::from("runs/quick_profile");
    let mut args = std::env::args().skip(1);
    while let Some(a) = args.next() {
        match a.as_str() {
            "--duration" => {
                duration = args
                    .next()
                    .and_then(|v| v.parse().ok())
                    .ok_or("--duration takes seconds")?
            }
            "--out" => out = args.next().ok_or("--out takes a folder")?.into(),
            _ => {
                return Err(format!(
                    "unknown argument {a} (use --duration S, --out DIR)"
                ));
            }
        }
    }
    let settle = (0.2 * duration).min(0.1);
    let text = scene_text(1000, 25.0, settle, duration);
    let (scene, _, warnings) = granlift::scene::load_text(Path::new("<quick_profile>"), text)
        .map_err(|e| format!("the scene does not validate: {}", e.message))?;
    for w in warnings {
        eprintln!("warning: {w}");
    }
    let opts = RunOptions {
        out: out.clone(),
        duration: None,
        threads: 1,
        quiet: true,
        resume: false,
        // the example's own folder: each run replaces the previous one's outputs
        force: true,
        stop_after_steps: None,
        from: None,
    };
    let summary = run(scene, Path::new("<quick_profile>"), &opts).map_err(|e| e.to_string())?;
    println!(
        "quick_profile: {} particles, {} steps, t = {:.3} s, h_c = {} m, bulk phi = {}",
        summary.mobile_particles,
        summary.steps,
        summary.sim_time_s,
        summary.h_c_m.map_or("-".into(), |h| format!("{h:.4}")),
        summary.phi_bulk.map_or("-".into(), |p| format!("{p:.3}")),
    );
    let (head, rows) = read_csv(&out.join("profiles.csv"))?;
    let col = |name: &str| head.iter().position(|h| h == name);
    let (y, phi, ux) = (
        col("y_m").ok_or("profiles.csv has no y_m")?,
        col("phi").ok_or("profiles.csv has no phi")?,
        col("ux_m_s").ok_or("profiles.csv has no ux_m_s")?,
    );
    let (p, t) = (col("cg_p_pa"), col("cg_t_j"));
    println!("profiles ({}):", out.join("profiles.csv").display());
    println!(
        "{:>8} {:>6} {:>8} {:>9} {:>10}",
        "y [m]", "phi", "ux [m/s]", "P [Pa]", "T [J]"
    );
    let show = |r: &[f64], k: Option<usize>, w: usize| match k.and_then(|k| r.get(k)) {
        Some(v) if v.is_finite() => format!("{v:>w$.3e}"),
        _ => format!("{:>w$}", "-"),
    };
    for r in rows.iter().filter(|r| r[phi] > 0.0).step_by(2) {
        println!(
            "{:>8.4} {:>6.3} {:>8.3} {} {}",
            r[y],
            r[phi],
            r[ux],
            show(r, p, 9),
            show(r, t, 10)
        );
    }
    Ok(())
}
