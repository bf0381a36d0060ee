//! The figures of a sweep folder from its cases' results: Fig. 6 (F_s against F_bn), Fig. 7
//! (lift against size, with Eq. 32 from the measured ΔT/T0 and ΔP/P0, Jing, van der Vaart and
//! the limits), Fig. 8 (against height), Fig. 9 (ΔP/P0, ΔT/T0), Fig. 12 (against density
//! ratio), Fig. 13 (neutral buoyancy). Every DEM point carries its SE; the seeds of a case are
//! one point, their weighted mean ([`crate::lift::seed_points`]).

use super::*;
use crate::lift::experiment::LiftResult;
use crate::lift::models::{eq32, exponent, jing, neutral_density_ratio};

/// The sweep figures; returns the files written.
pub fn plot_sweep(out: &Path, rs: &[LiftResult]) -> Result<Vec<String>, String> {
    let mut files = vec![];
    if rs.is_empty() {
        return Ok(files);
    }
    // several seeds per case: one point each, their weighted mean (sweep_seeds.csv)
    let (merged, seeds) = crate::lift::seed_points::merge_seeds(rs);
    let rs = &merged[..];
    let dem = if seeds > 1 {
        "DEM (tether), mean of the seeds, ± SE"
    } else {
        "DEM (tether), ± SE"
    };
    let phi = rs.iter().filter_map(|r| r.phi).next().unwrap_or(0.55);
    let unit: Vec<&LiftResult> = rs
        .iter()
        .filter(|r| (r.rho_i_over_rho_p - 1.0).abs() < 1e-9)
        .collect();
    // Fig. 7: lift against d_I/d_p
    if unit.len() >= 2 {
        let ds: Vec<f64> = unit.iter().map(|r| r.d_over_dp).collect();
        let (lo, hi) = span(&ds);
        let mut series = vec![
            Series::Points {
                label: dem.into(),
                xy: unit
                    .iter()
                    .map(|r| (r.d_over_dp, r.lift, r.lift_se))
                    .collect(),
                color: DEM,
                filled: true,
            },
            Series::Points {
                label: "Eq. (32) from the measured ΔT/T0, ΔP/P0, ± SE".into(),
                xy: unit
                    .iter()
                    .filter_map(|r| {
                        r.eq33
                            .map(|l| (r.d_over_dp, l, r.eq33_avg.map_or(0.0, |a| a.se)))
                    })
                    .collect(),
                color: MODEL,
                filled: false,
            },
            Series::Line {
                label: "Jing et al. Eq. (7)".into(),
                xy: smooth(lo.min(1.0), hi, |d| jing(d, phi, 1.0)),
                color: JING,
                dashed: false,
            },
            Series::Points {
                label: "van der Vaart, b0 = 130".into(),
                xy: unit
                    .iter()
                    .filter_map(|r| r.vdv_b130.map(|l| (r.d_over_dp, l, 0.0)))
                    .collect(),
                color: VDV,
                filled: true,
            },
            Series::Points {
                label: "van der Vaart, b0 = 93".into(),
                xy: unit
                    .iter()
                    .filter_map(|r| r.vdv_b93.map(|l| (r.d_over_dp, l, 0.0)))
                    .collect(),
                color: VDV,
                filled: false,
            },
            Series::Line {
                label: "F_lift = m_I g_y (neutral)".into(),
                xy: vec![(lo.min(1.0), 1.0), (hi, 1.0)],
                color: GREY,
                dashed: false,
            },
            Series::Line {
                label: format!("continuum limit φ = {phi:.3} (paper: φ ≈ 0.55)"),
                xy: vec![(lo.min(1.0), phi), (hi, phi)],
                color: GREY,
                dashed: true,
            },
        ];
        series.retain(|s| match s {
            Series::Points { xy, .. } => !xy.is_empty(),
            Series::Line { xy, .. } => !xy.is_empty(),
        });
        let f = Figure {
            title: "Fig. 7: lift against intruder size (ρ_I = ρ_p)".into(),
            x_label: "d_I / d_p".into(),
            y_label: "F_lift / (ρ_I V_I g_y)".into(),
            series,
        };
        draw(&out.join("fig7_lift_vs_size.svg"), &f)?;
        files.push("fig7_lift_vs_size.svg".into());
        // Fig. 9: ΔP/P0 and ΔT/T0
        let f = Figure {
            title: "Fig. 9: pressure and temperature change at the intruder".into(),
            x_label: "d_I / d_p".into(),
            y_label: "ΔP/P0, ΔT/T0".into(),
            series: vec![
                Series::Points {
                    label: "ΔP/P0".into(),
                    xy: unit
                        .iter()
                        .filter_map(|r| {
                            r.dp_over_p0
                                .map(|v| (r.d_over_dp, v, r.dp_over_p0_avg.map_or(0.0, |a| a.se)))
                        })
                        .collect(),
                    color: JING,
                    filled: true,
                },
                Series::Points {
                    label: "ΔT/T0".into(),
                    xy: unit
                        .iter()
                        .filter_map(|r| {
                            r.dt_over_t0
                                .map(|v| (r.d_over_dp, v, r.dt_over_t0_avg.map_or(0.0, |a| a.se)))
                        })
                        .collect(),
                    color: MODEL,
                    filled: true,
                },
                Series::Line {
                    label: "0".into(),
                    xy: vec![(lo, 0.0), (hi, 0.0)],
                    color: GREY,
                    dashed: true,
                },
            ],
        };
        draw(&out.join("fig9_dP_dT.svg"), &f)?;
        files.push("fig9_dP_dT.svg".into());
    }
    // Fig. 6: F_s against F_bn with the fitted a
    let (pts, fit) = crate::lift::experiment::fit_a_over(rs);
    if pts.len() >= 2 {
        let (lo, hi) = span(&pts.iter().map(|p| p.0).collect::<Vec<_>>());
        let mut series = vec![Series::Points {
            label: "DEM cases".into(),
            xy: rs
                .iter()
                .filter_map(|r| {
                    r.f_bn_over_weight
                        .map(|b| (b, r.spring_over_weight, r.lift_se))
                })
                .collect(),
            color: DEM,
            filled: true,
        }];
        if let Some((a, se)) = fit {
            series.push(Series::Line {
                label: format!("F_s = F_bn / a, a = {a:.3} ± {se:.3}"),
                xy: vec![(lo, lo / a), (hi, hi / a)],
                color: MODEL,
                dashed: false,
            });
        }
        series.push(Series::Line {
            label: "paper a = 0.55".into(),
            xy: vec![(lo, lo / 0.55), (hi, hi / 0.55)],
            color: GREY,
            dashed: true,
        });
        draw(
            &out.join("fig6_fs_vs_fbn.svg"),
            &Figure {
                title: "Fig. 6: spring force against net buoyancy (Eq. 29)".into(),
                x_label: "F_bn / (m_I g_y)".into(),
                y_label: "F_s / (m_I g_y)".into(),
                series,
            },
        )?;
        files.push("fig6_fs_vs_fbn.svg".into());
    }
    // Fig. 8: lift against height
    let mut ys: Vec<f64> = rs.iter().map(|r| r.y0_m).collect();
    ys.sort_by(f64::total_cmp);
    ys.dedup();
    if ys.len() >= 2 {
        let f = Figure {
            title: "Fig. 8: lift against intruder height".into(),
            x_label: "y0 / d_p".into(),
            y_label: "F_lift / (ρ_I V_I g_y)".into(),
            series: vec![Series::Points {
                label: "DEM, ± SE".into(),
                xy: rs
                    .iter()
                    .map(|r| (r.y0_m / r.d_p_m, r.lift, r.lift_se))
                    .collect(),
                color: DEM,
                filled: true,
            }],
        };
        draw(&out.join("fig8_lift_vs_height.svg"), &f)?;
        files.push("fig8_lift_vs_height.svg".into());
    }
    // Fig. 12: lift against ρ_p/ρ_I with the Eq. (33) lines
    let mut rhos: Vec<f64> = rs.iter().map(|r| r.rho_i_over_rho_p).collect();
    rhos.sort_by(f64::total_cmp);
    rhos.dedup();
    if rhos.len() >= 2 {
        let mut ds: Vec<f64> = rs.iter().map(|r| r.d_over_dp).collect();
        ds.sort_by(f64::total_cmp);
        ds.dedup();
        let colours = [MODEL, JING, VDV, DEM];
        let all: Vec<&LiftResult> = rs.iter().collect();
        let fits = crate::lift::density_fit::density_fits(&all);
        crate::output::atomic::write_atomic(
            &out.join("fig12_density_fit.csv"),
            crate::lift::density_fit::density_fits_csv(&fits).as_bytes(),
        )
        .map_err(|e| format!("writing fig12_density_fit.csv: {e}"))?;
        files.push("fig12_density_fit.csv".into());
        let mut series = vec![];
        for (k, &d) in ds.iter().enumerate() {
            let c = colours[k % colours.len()];
            let sel: Vec<&LiftResult> = rs
                .iter()
                .filter(|r| (r.d_over_dp - d).abs() < 1e-9)
                .collect();
            series.push(Series::Points {
                label: format!("DEM d_I/d_p = {d}"),
                xy: sel
                    .iter()
                    .map(|r| (1.0 / r.rho_i_over_rho_p, r.lift, r.lift_se))
                    .collect(),
                color: c,
                filled: true,
            });
            // the DEM's own line through the origin (crate::lift::density_fit)
            if let Some(f) = fits.iter().find(|f| (f.d_over_dp - d).abs() < 1e-9) {
                let hi = sel
                    .iter()
                    .map(|r| 1.0 / r.rho_i_over_rho_p)
                    .fold(0.0, f64::max);
                series.push(Series::Line {
                    label: format!(
                        "DEM fit L = s ρ_p/ρ_I, s = {:.3} ± {:.3} (χ² p = {:.2})",
                        f.slope, f.slope_se, f.p_value
                    ),
                    xy: vec![(0.0, 0.0), (hi, f.slope * hi)],
                    color: c,
                    dashed: false,
                });
            }
            // the line of Eq. (33) through the mean measured exponent of this size
            let xs: Vec<f64> = sel
                .iter()
                .filter_map(|r| Some(exponent(r.dt_over_t0?, r.dp_over_p0?)))
                .collect();
            if !xs.is_empty() {
                let x = xs.iter().sum::<f64>() / xs.len() as f64;
                let (lo, hi) = span(
                    &sel.iter()
                        .map(|r| 1.0 / r.rho_i_over_rho_p)
                        .collect::<Vec<_>>(),
                );
                series.push(Series::Line {
                    label: format!("Eq. (33), d_I/d_p = {d}"),
                    xy: vec![(0.0, 0.0), (hi.max(lo), eq32(x) * hi.max(lo))],
                    color: c,
                    dashed: true,
                });
            }
        }
        draw(
            &out.join("fig12_lift_vs_density.svg"),
            &Figure {
                title: "Fig. 12: lift against density ratio".into(),
                x_label: "ρ_p / ρ_I".into(),
                y_label: "F_lift / (ρ_I V_I g_y)".into(),
                series,
            },
        )?;
        files.push("fig12_lift_vs_density.svg".into());
    }
    // Fig. 13: neutral buoyancy ρ_I/ρ_p = 2 − e^x against size, with rising/sinking cases
    let neutral: Vec<(f64, f64, f64)> = rs
        .iter()
        .filter_map(|r| {
            Some((
                r.d_over_dp,
                neutral_density_ratio(exponent(r.dt_over_t0?, r.dp_over_p0?))?,
                0.0,
            ))
        })
        .collect();
    if !neutral.is_empty() {
        let mut line: Vec<(f64, f64)> = neutral.iter().map(|p| (p.0, p.1)).collect();
        line.sort_by(|a, b| a.0.total_cmp(&b.0));
        let series = vec![
            Series::Line {
                label: "neutral buoyancy, Eq. (33)".into(),
                xy: line,
                color: DEM,
                dashed: false,
            },
            Series::Points {
                label: "DEM: rises (L − 2 SE > 1)".into(),
                xy: rs
                    .iter()
                    .filter(|r| r.lift - 2.0 * r.lift_se > 1.0)
                    .map(|r| (r.d_over_dp, r.rho_i_over_rho_p, 0.0))
                    .collect(),
                color: MODEL,
                filled: true,
            },
            Series::Points {
                label: "DEM: sinks (L + 2 SE < 1)".into(),
                xy: rs
                    .iter()
                    .filter(|r| r.lift + 2.0 * r.lift_se < 1.0)
                    .map(|r| (r.d_over_dp, r.rho_i_over_rho_p, 0.0))
                    .collect(),
                color: JING,
                filled: false,
            },
            Series::Points {
                label: "DEM: neither within 2 SE".into(),
                xy: rs
                    .iter()
                    .filter(|r| (r.lift - 1.0).abs() <= 2.0 * r.lift_se)
                    .map(|r| (r.d_over_dp, r.rho_i_over_rho_p, 0.0))
                    .collect(),
                color: VDV,
                filled: false,
            },
            Series::Points {
                label: "DEM neutral ρ_I/ρ_p (Fig. 12 fit), ± SE".into(),
                xy: crate::lift::density_fit::density_fits(&rs.iter().collect::<Vec<_>>())
                    .iter()
                    .map(|f| (f.d_over_dp, f.slope, f.slope_se))
                    .collect(),
                color: DEM,
                filled: true,
            },
        ];
        draw(
            &out.join("fig13_neutral_buoyancy.svg"),
            &Figure {
                title: "Fig. 13: neutral buoyancy limit".into(),
                x_label: "d_I / d_p".into(),
                y_label: "ρ_I / ρ_p".into(),
                series,
            },
        )?;
        files.push("fig13_neutral_buoyancy.svg".into());
    }
    Ok(files)
}
