//! The d_I/d_p = 1 null test of ΔP and ΔT (docs/delta-p.md): a tethered bed-like particle
//! must give ΔP/P0 and ΔT/T0 consistent with 0 under the chosen reading (Eq. 10 as written,
//! P0 and T0 from the reference run's sphere centred on bed particles).
//!
//! A real sweep (`scenes/tests/null_d1.ron`, the quick sweep's 2,000-particle chute): one
//! developed state, from it the intruder-free reference and the d_I = d_p case, the case's
//! probe window [1.05, 1.85] s (320 samples), the reference restricted to the same window. The
//! quick chute is still accelerating after 1 s (mean u_x grows by ~50 % over the window, T
//! with it), so the two runs must be compared over the same window: then the drift cancels
//! and only the intruder differs. The check is |x| < 3 SE with the block-averaging SE of each
//! mean (`lift::delta_p`), propagated over the two independent runs; the drift inflates the
//! block SE a little, which makes the test conservative, not blind: on this window the SE of
//! ΔP/P0 is about 0.06 and of ΔT/T0 about 0.08 (printed), and the test also requires both to
//! be below 0.15, so a bias of the size of the fixed-point estimator's (−0.13 for ΔP/P0 at
//! d_I = d_p in the quick sweep's snapshot) is what it can just begin to see.

use std::path::{Path, PathBuf};
use std::process::Command;

fn tmp(name: &str) -> PathBuf {
    let p = std::env::temp_dir().join(format!("granlift-dpnull-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&p);
    p
}

#[test]
fn a_tethered_bed_particle_gives_no_delta_p_and_no_delta_t() {
    let d = tmp("d1");
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let o = Command::new(env!("CARGO_BIN_EXE_granlift"))
        .current_dir(root)
        .args([
            "sweep",
            "scenes/tests/null_d1.ron",
            "--jobs",
            "2",
            "--threads",
            "1",
            "--quiet",
        ])
        .arg("--out")
        .arg(d.join("out"))
        .arg("--cache")
        .arg(d.join("cache"))
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let case = d.join("out/case_d1_r1_th25_y0.04_s1");
    let reference = d.join("out/ref_th25_s1_y0.04");
    // the case's probe window (develop + equilibrate .. + measure), both runs
    let window = [1.05, 1.85 + 1e-9];
    let r =
        granlift::lift::delta_p::evaluate(&case, &reference, 0.005, window, window, None).unwrap();
    eprintln!("{}", granlift::lift::delta_p::report(&r));
    assert_eq!(r.samples_run, 321, "samples every 250 steps over 0.8 s");
    for (name, x) in [("dP/P0", r.dp_over_p0), ("dT/T0", r.dt_over_t0)] {
        assert!(
            x.se.is_finite() && x.se > 0.0 && x.se < 0.15,
            "{name}: SE {} cannot resolve a null result",
            x.se
        );
        assert!(
            x.value.abs() < 3.0 * x.se,
            "{name} = {} ± {} is not consistent with 0",
            x.value,
            x.se
        );
    }
    let _ = std::fs::remove_dir_all(d);
}
