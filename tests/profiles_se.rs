//! `profiles_se.csv`: the standard error of every row of `profiles.csv` (docs/statistics.md,
//! "The model inputs"). A real run of the quick scene (2,000 particles, 0.2 s of profiles)
//! with CG profiles every 100 steps: one row per profile row at the same heights, and an SE
//! for every quantity in the dense core of the bed, where each one fluctuates.

use std::path::Path;
use std::process::Command;

#[test]
fn every_profile_row_has_its_standard_error() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let out = std::env::temp_dir().join(format!("granlift-prof-se-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&out);
    let o = Command::new(env!("CARGO_BIN_EXE_granlift"))
        .current_dir(root)
        .args(["run", "scenes/quick.ron", "--quiet", "--out"])
        .arg(&out)
        .args([
            "--set",
            "probes.profiles=CgProfiles(every: 100, start: 0.4)",
        ])
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let prof = granlift::output::reader::Table::read(&out.join("profiles.csv")).unwrap();
    let text = std::fs::read_to_string(out.join("profiles_se.csv")).unwrap();
    assert!(
        text.contains("# slab rows: ") && text.contains("# CG rows: "),
        "{text}"
    );
    // empty fields (rows outside the bed) are allowed there: read the table by hand
    let mut lines = text.lines().filter(|l| !l.starts_with('#'));
    let head: Vec<&str> = lines.next().unwrap().split(',').collect();
    let rows: Vec<Vec<&str>> = lines.map(|l| l.split(',').collect()).collect();
    let y = prof.column("y_m").unwrap();
    assert_eq!(rows.len(), y.len(), "one row per profiles.csv row");
    let col = |n: &str| head.iter().position(|h| *h == n).unwrap();
    for (k, r) in rows.iter().enumerate() {
        let yk: f64 = r[0].parse().unwrap();
        assert!((yk - y[k]).abs() < 1e-9, "row {k}: y {yk} against {}", y[k]);
        // the core of the quick bed (h_c ≈ 0.096 m): 3–8 d_p above the plate
        if yk > 0.015 && yk < 0.04 {
            for q in [
                "phi",
                "ux_m_s",
                "weight_above_pa",
                "cg_p_pa",
                "cg_syy_pa",
                "cg_t_j",
                "mu_bulk",
            ] {
                let v: f64 = r[col(&format!("{q}_se"))].parse().unwrap_or(f64::NAN);
                assert!(v.is_finite() && v > 0.0, "row {k} (y {yk}): {q}_se = {v}");
                let n: f64 = r[col(&format!("{q}_t_over_tau"))].parse().unwrap();
                assert!(n > 0.0, "row {k}: {q}_t_over_tau = {n}");
            }
        }
    }
    let _ = std::fs::remove_dir_all(&out);
}
