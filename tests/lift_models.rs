//! The lift-model evaluators against `tests/reference/models.json` (computed independently by
//! `../shared/reference/models.py`) to 1e-9 relative — they are closed forms, so only rounding
//! separates the two implementations — and the radical Voronoi volume against exact results.

mod common;
use common::reference;
use glam::DVec3;
use granlift::lift::models::*;
use granlift::lift::voronoi::{Bounds, Site, radical_cell_volume};

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * b.abs().max(1e-12)
}

fn key_value(k: &str) -> f64 {
    k.rsplit('=').next().unwrap().parse().unwrap()
}

#[test]
fn eq32_and_eq33_grids() {
    let m = reference("models.json");
    for row in m["eq32"]["grid_rows_dT_over_T0_cols_dP_over_P0"]
        .as_array()
        .unwrap()
    {
        let dt = row["dT/T0"].as_f64().unwrap();
        for (k, v) in row.as_object().unwrap() {
            if k.starts_with("dP/P0=") {
                let x = exponent(dt, key_value(k));
                assert!(close(eq32(x), v.as_f64().unwrap()), "eq32 dT {dt} {k}");
            }
        }
    }
    let key = "neutral_density_ratio_rho_I_over_rho_p = 2 - exp(-dT/T0 + dP/P0) (None: no neutral density, always sinks)";
    for row in m["eq33"][key].as_array().unwrap() {
        let dt = row["dT/T0"].as_f64().unwrap();
        for (k, v) in row.as_object().unwrap() {
            if k.starts_with("dP/P0=") {
                let got = neutral_density_ratio(exponent(dt, key_value(k)));
                match v.as_f64() {
                    Some(r) => assert!(close(got.unwrap(), r), "neutral dT {dt} {k}"),
                    None => assert!(got.is_none(), "no neutral density at dT {dt} {k}"),
                }
            }
        }
    }
    for line in m["eq33"]["lines_vs_rho_p_over_rho_I"].as_array().unwrap() {
        let x = exponent(
            line["dT/T0"].as_f64().unwrap(),
            line["dP/P0"].as_f64().unwrap(),
        );
        for (r, v) in line["L_at_rho_p/rho_I"].as_object().unwrap() {
            assert!(close(eq33(x, r.parse().unwrap()), v.as_f64().unwrap()));
        }
    }
    // the neutral root is where Eq. (33) equals 1
    for x in [-0.5, -0.1, 0.0, 0.3] {
        let r = neutral_density_ratio(x).unwrap();
        assert!((eq33(x, 1.0 / r) - 1.0).abs() < 1e-14);
    }
}

#[test]
fn jing_table_and_landmarks() {
    let m = reference("models.json");
    let j = &m["jing_eq7"];
    for row in j["table_rho_I_eq_rho_p"].as_array().unwrap() {
        let d = row["D"].as_f64().unwrap();
        assert!(close(jing_f(d), row["f(D)"].as_f64().unwrap()), "f({d})");
        assert!(close(
            jing(d, 0.55, 1.0),
            row["L=f*phi, phi=0.55"].as_f64().unwrap()
        ));
        assert!(close(
            jing(d, 0.54, 1.0),
            row["L, phi=0.54"].as_f64().unwrap()
        ));
    }
    // the maximum and the rise-to-sink crossing (bisection on our f)
    let dmax = j["D_of_maximum"].as_f64().unwrap();
    let h = 1e-5;
    assert!(jing_f(dmax) > jing_f(dmax - h) && jing_f(dmax) > jing_f(dmax + h));
    let (mut a, mut b) = (3.0, 6.0);
    for _ in 0..200 {
        let c = 0.5 * (a + b);
        if jing(c, 0.55, 1.0) > 1.0 {
            a = c
        } else {
            b = c
        }
    }
    assert!(close(
        a,
        j["D_where_L_eq_1_phi_0.55 (rise->sink)"].as_f64().unwrap()
    ));
    assert!(close(archimedes(0.55, 1.0), 0.55));
}

#[test]
fn van_der_vaart_terms() {
    let m = reference("models.json");
    let v = &m["vdv_eq5_6"];
    let (i, mu) = (0.17, 25f64.to_radians().tan());
    for row in v["table"].as_array().unwrap() {
        let d = row["D"].as_f64().unwrap();
        for (b0, s) in [(130.0, VdvSaffman::VDV), (93.0, VdvSaffman::REFIT)] {
            let len = s.length(d, 0.005, i, mu);
            assert!(
                (len - row[&format!("L_saff_length_m_b0={b0}")].as_f64().unwrap()).abs() < 1e-12,
                "length D {d}"
            );
            let per_sigma = VdvSaffman { sigma: 1.0, ..s }.normalised(d, i, mu, 1.0);
            let want = row[&format!("Fsaff_norm_per_unit_Sigma_b0={b0}")]
                .as_f64()
                .unwrap();
            assert!(
                (per_sigma - want).abs() <= 1e-9 * want.abs().max(1e-12),
                "per Σ D {d}"
            );
            let s1 = s.normalised(d, i, mu, 1.0);
            assert!(
                (s1 - row[&format!("Fsaff_norm_readingS1_b0={b0}")]
                    .as_f64()
                    .unwrap())
                .abs()
                    <= 1e-9 * s1.abs().max(1e-12)
            );
            let phi_i = row["phi_I_shell_ASSUMED"].as_f64().unwrap();
            let l = van_der_vaart(d, 0.55, phi_i, i, mu, 1.0, &s);
            assert!(
                close(l, row[&format!("L_vdV_S1_b0={b0}_shell")].as_f64().unwrap()),
                "L D {d}"
            );
        }
    }
}

#[test]
fn eq28_eq30_and_the_fit_of_a() {
    // F_bn/F_s(Eq. 30) = φ, and a fit recovers a planted a
    let x = -0.2;
    let (rho, phi, gy, vi) = (2500.0, 0.55, 8.89, volume(0.01));
    assert!(close(
        f_bn(x, rho, phi, gy, vi) / f_s_eq30(x, rho, gy, vi),
        phi
    ));
    let pts: Vec<(f64, f64)> = [0.1, 0.3, -0.2, 0.5]
        .iter()
        .map(|&f| (f, f / 0.55))
        .collect();
    let (a, se) = fit_a(&pts).unwrap();
    assert!(close(a, 0.55) && se < 1e-12);
}

/// A perfect FCC packing: every radical (= ordinary, equal radii) Voronoi cell is a rhombic
/// dodecahedron of volume a³/4, a the cubic lattice constant.
#[test]
fn voronoi_volume_in_fcc_is_exact() {
    let (a, n) = (1.0, 3);
    let mut sites = vec![];
    for i in 0..n {
        for j in 0..n {
            for k in 0..n {
                for off in [
                    DVec3::ZERO,
                    DVec3::new(0.0, 0.5, 0.5),
                    DVec3::new(0.5, 0.0, 0.5),
                    DVec3::new(0.5, 0.5, 0.0),
                ] {
                    sites.push(Site {
                        x: (DVec3::new(i as f64, j as f64, k as f64) + off) * a,
                        r: 0.3535,
                    });
                }
            }
        }
    }
    let b = Bounds {
        lo: DVec3::ZERO,
        hi: DVec3::splat(n as f64 * a),
        periodic: [true; 3],
    };
    for i in [0, 5, 17, sites.len() - 1] {
        let v = radical_cell_volume(i, &sites, &b);
        assert!((v - a * a * a / 4.0).abs() < 1e-12, "cell {i}: {v}");
    }
}

/// A random periodic packing of unequal spheres: the radical cells tile the box.
#[test]
fn voronoi_cells_of_a_random_packing_sum_to_the_box() {
    let mut seed = 99u64;
    let mut rnd = || {
        seed = seed
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (seed >> 11) as f64 / (1u64 << 53) as f64
    };
    let l = 1.0;
    let mut sites: Vec<Site> = vec![];
    while sites.len() < 60 {
        let s = Site {
            x: DVec3::new(rnd(), rnd(), rnd()) * l,
            r: 0.05 + 0.07 * rnd(),
        };
        let ok = sites.iter().all(|o| {
            let mut d = s.x - o.x;
            d -= (d / l).round() * l;
            d.length() > s.r + o.r
        });
        if ok {
            sites.push(s);
        }
    }
    let b = Bounds {
        lo: DVec3::ZERO,
        hi: DVec3::splat(l),
        periodic: [true; 3],
    };
    let total: f64 = (0..sites.len())
        .map(|i| radical_cell_volume(i, &sites, &b))
        .sum();
    assert!((total - l * l * l).abs() < 1e-9, "Σ cells = {total}");
}
