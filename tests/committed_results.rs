//! The campaign's committed reference flow (`docs/results/campaign25/fig12/ref_th25_s1_y0.1/`,
//! the developed chute25 flow continued 5 s without intruder) obeys the two closed-form
//! balances of a steady, uniform chute flow, and `granlift plot` draws the report's figures
//! from the committed files.
//!
//! Momentum balance of a steady flow uniform in x and z: dσ_xy/dy = −ρφ g_x and
//! dσ_yy/dy = −ρφ g_y, both vanishing at the free surface, so σ_xy/σ_yy = g_x/g_y = tan θ at
//! every height, and σ_yy equals the weight above per unit area. Tolerances: the CG stress
//! (w = d_p, 16 centres × 1000 samples over 5 s) scatters by about 1 % at one height (the
//! rows of the report), so 2 % on the ratio averaged over the core (10 to 30 d_p) and 3 % on
//! σ_yy at each height of the core; a flow still accelerating or a stress off by a factor
//! (the kinetic part, a missing 1/2) breaks either by far more.

use std::path::Path;
use std::process::Command;

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

const REF: &str = "docs/results/campaign25/fig12/ref_th25_s1_y0.1";

fn profiles() -> (Vec<String>, Vec<Vec<f64>>) {
    let t = granlift::output::reader::Table::read(&root().join(REF).join("profiles.csv"))
        .expect("the committed profiles.csv reads");
    (t.columns, t.rows)
}

#[test]
fn the_reference_flow_obeys_the_chute_momentum_balance() {
    let (h, rows) = profiles();
    let c = |n: &str| h.iter().position(|x| x == n).unwrap();
    let (y, sxy, syy, w) = (
        c("y_m"),
        c("cg_sxy_pa"),
        c("cg_syy_pa"),
        c("weight_above_pa"),
    );
    let d_p = 0.005;
    let core: Vec<&Vec<f64>> = rows
        .iter()
        .filter(|r| r[y] >= 10.0 * d_p && r[y] <= 30.0 * d_p)
        .collect();
    assert!(core.len() >= 35, "{} core slabs", core.len());
    let ratio = core.iter().map(|r| -r[sxy] / r[syy]).sum::<f64>() / core.len() as f64;
    let tan = 25f64.to_radians().tan();
    assert!(
        (ratio / tan - 1.0).abs() < 0.02,
        "σ_xy/σ_yy = {ratio} over the core, tan θ = {tan}"
    );
    for r in &core {
        assert!(
            (r[syy] / r[w] - 1.0).abs() < 0.03,
            "σ_yy {} Pa against the weight above {} Pa at y = {} m",
            r[syy],
            r[w],
            r[y]
        );
    }
}

#[test]
fn the_report_figures_are_drawn_from_the_committed_files() {
    let dir = std::env::temp_dir().join(format!("granlift-committed-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    for e in std::fs::read_dir(root().join(REF)).unwrap() {
        let e = e.unwrap();
        std::fs::copy(e.path(), dir.join(e.file_name())).unwrap();
    }
    let o = Command::new(env!("CARGO_BIN_EXE_granlift"))
        .args(["plot"])
        .arg(&dir)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    for f in [
        "fig3a_syy_vs_w.svg",
        "fig3b_temperature_vs_w.svg",
        "fig5a_pressure.svg",
        "fig5b_solid_fraction.svg",
        "fig5c_temperature.svg",
        "fig5d_velocity.svg",
    ] {
        let svg = std::fs::read_to_string(dir.join(f)).unwrap_or_default();
        assert!(svg.contains("<svg") && svg.contains("DEM"), "{f}");
    }
    let _ = std::fs::remove_dir_all(dir);
}
