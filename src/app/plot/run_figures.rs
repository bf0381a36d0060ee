//! The figures of a run folder: Fig. 3 (σ_yy and T against the CG radius, from
//! `w_study.csv`), Fig. 5 (profiles of P against hydrostatic, φ, T, u_x against the Bagnold
//! fit) and Fig. 11 (the point probe's pressure histogram). Every file is optional (a run
//! writes what its scene asks for), but one that is there must be well formed.

use super::*;
use crate::output::reader::{Table, f64_field, read_json_if_present};

/// Fig. 3 from a run's `w_study.csv`: σ_yy and T at one height against the CG radius w.
/// The paper: σ_yy rises with w for w < d_p and is constant beyond; T grows about as w²
/// (T ~ γ̇² w²), shown by the least-squares c w² through the points with w ≥ d_p.
fn plot_w_study(dir: &Path, d_p: f64, files: &mut Vec<String>) -> Result<(), String> {
    let Some(tab) = Table::read_if_present(&dir.join("w_study.csv"))? else {
        return Ok(());
    };
    let (w, syy, t) = (
        tab.column("w_m")?,
        tab.column("syy_pa")?,
        tab.column("temperature_j")?,
    );
    let wd: Vec<f64> = w.iter().map(|w| w / d_p).collect();
    let points = |v: &[f64]| -> Vec<(f64, f64, f64)> {
        wd.iter().zip(v).map(|(&x, &y)| (x, y, 0.0)).collect()
    };
    draw(
        &dir.join("fig3a_syy_vs_w.svg"),
        &Figure {
            title: "Fig. 3a: σ_yy against the CG radius".into(),
            x_label: "w / d_p".into(),
            y_label: "σ_yy [Pa]".into(),
            series: vec![Series::Points {
                label: "DEM, Eq. (10), Heaviside sphere (no SE)".into(),
                xy: points(&syy),
                color: DEM,
                filled: true,
            }],
        },
    )?;
    files.push("fig3a_syy_vs_w.svg".into());
    // c = Σ T w² / Σ w⁴ over w ≥ d_p
    let (num, den) = wd
        .iter()
        .zip(&t)
        .filter(|(x, _)| **x >= 1.0)
        .fold((0.0, 0.0), |(a, b), (x, y)| (a + y * x * x, b + x.powi(4)));
    let mut series = vec![Series::Points {
        label: "DEM, Eq. (11) (no SE)".into(),
        xy: points(&t),
        color: DEM,
        filled: true,
    }];
    if den > 0.0 {
        let c = num / den;
        let hi = wd.iter().copied().fold(0.0, f64::max);
        series.push(Series::Line {
            label: "c (w/d_p)², fitted for w ≥ d_p".into(),
            xy: smooth(0.0, hi, |x| c * x * x),
            color: MODEL,
            dashed: true,
        });
    }
    draw(
        &dir.join("fig3b_temperature_vs_w.svg"),
        &Figure {
            title: "Fig. 3b: T against the CG radius".into(),
            x_label: "w / d_p".into(),
            y_label: "T [J]".into(),
            series,
        },
    )?;
    files.push("fig3b_temperature_vs_w.svg".into());
    Ok(())
}

/// The figures of a run folder: the flow's development (`steady.csv`), Fig. 3 (the w
/// study), Fig. 5 (profiles) and Fig. 11 (pressure histogram).
pub fn plot_run(dir: &Path) -> Result<Vec<String>, String> {
    let mut files = vec![];
    super::steady_figure::plot_steady(dir, &mut files)?;
    // every file is optional (a run writes what its scene asks for), but one that is there
    // must be well formed: a malformed value is an error with file, line and column
    let sp = dir.join("summary.json");
    let summary: serde_json::Value = read_json_if_present(&sp)?.unwrap_or_default();
    let num = |key: &str| f64_field(&summary, key, &sp, false);
    let scene_path = dir.join("scene.ron");
    let scene: Option<crate::scene::Scene> = match std::fs::read_to_string(&scene_path) {
        Err(_) => None,
        Ok(t) => Some(
            crate::scene::load::ron_options()
                .from_str(&t)
                .map_err(|e| format!("{}:{}: {}", scene_path.display(), e.span, e.code))?,
        ),
    };
    if let (Some(tab), Some(scene)) = (
        Table::read_if_present(&dir.join("profiles.csv"))?,
        scene.as_ref(),
    ) {
        let (h, rows) = (&tab.columns, &tab.rows);
        let model = crate::scene::resolve(scene);
        let (d_p, rho) = (model.d_ref, model.rho_ref);
        let gy = model.gravity.y.abs();
        plot_w_study(dir, d_p, &mut files)?;
        let col = |n: &str| h.iter().position(|x| x == n);
        let get = |k: Option<usize>| -> Vec<(f64, f64)> {
            k.map(|k| {
                rows.iter()
                    .map(|r| (r[0] / d_p, r[k]))
                    .filter(|p| p.1.is_finite() && p.1 != 0.0)
                    .collect()
            })
            .unwrap_or_default()
        };
        let h_c = num("h_c_m")?;
        let phi = num("phi_bulk")?.unwrap_or(0.55);
        let ymax = h_c.unwrap_or(0.2) / d_p;
        let hydro: Vec<(f64, f64)> = h_c
            .map(|hc| vec![(0.0, rho * phi * gy * hc), (hc / d_p, 0.0)])
            .unwrap_or_default();
        let p_series = if col("cg_p_pa").is_some() {
            get(col("cg_p_pa"))
        } else {
            get(col("weight_above_pa"))
        };
        let plots = [
            (
                "fig5a_pressure.svg",
                "Fig. 5a: pressure",
                "P [Pa]",
                p_series,
                Some(("hydrostatic ρ_p φ g_y (h_c − y)", hydro)),
            ),
            (
                "fig5b_solid_fraction.svg",
                "Fig. 5b: solid fraction",
                "φ",
                get(col("phi")),
                None,
            ),
            (
                "fig5c_temperature.svg",
                "Fig. 5c: granular temperature",
                "T [J]",
                get(col("cg_t_j")),
                None,
            ),
            (
                "fig5d_velocity.svg",
                "Fig. 5d: velocity",
                "u_x [m/s]",
                get(col("ux_m_s")),
                None,
            ),
        ];
        for (file, title, ylab, data, extra) in plots {
            if data.is_empty() {
                continue;
            }
            let mut series = vec![Series::Points {
                label: "DEM (coarse grained / slabs)".into(),
                xy: data
                    .iter()
                    .filter(|p| p.0 <= ymax * 1.1)
                    .map(|p| (p.0, p.1, 0.0))
                    .collect(),
                color: DEM,
                filled: false,
            }];
            if let Some((label, xy)) = extra
                && !xy.is_empty()
            {
                series.push(Series::Line {
                    label: label.into(),
                    xy,
                    color: MODEL,
                    dashed: true,
                });
            }
            if file == "fig5d_velocity.svg"
                && let (Some(i), Some(hc)) = (num("I_theta")?, h_c)
            {
                let b = crate::probe::cg_profiles::Bagnold {
                    floor: 0.0,
                    h_c: hc,
                    phi,
                    gy,
                    d_p,
                    rho_p: rho,
                };
                series.push(Series::Line {
                    label: format!("Bagnold, I_θ = {i:.3}"),
                    xy: smooth(0.0, hc, |y| i * b.shape(y))
                        .into_iter()
                        .map(|(y, u)| (y / d_p, u))
                        .collect(),
                    color: MODEL,
                    dashed: true,
                });
            }
            // plotted with y vertical, as the paper
            let swapped: Vec<Series> = series
                .into_iter()
                .map(|s| match s {
                    Series::Points {
                        label,
                        xy,
                        color,
                        filled,
                    } => Series::Points {
                        label,
                        xy: xy.into_iter().map(|(y, v, e)| (v, y, e)).collect(),
                        color,
                        filled,
                    },
                    Series::Line {
                        label,
                        xy,
                        color,
                        dashed,
                    } => Series::Line {
                        label,
                        xy: xy.into_iter().map(|(y, v)| (v, y)).collect(),
                        color,
                        dashed,
                    },
                })
                .collect();
            draw(
                &dir.join(file),
                &Figure {
                    title: title.into(),
                    x_label: ylab.into(),
                    y_label: "y / d_p".into(),
                    series: swapped,
                },
            )?;
            files.push(file.to_string());
        }
    }
    // Fig. 11: histogram of the point-probe pressure
    if let Some(tab) = Table::read_if_present(&dir.join("probe.csv"))? {
        let rows = &tab.rows;
        let k = tab.index("p_pa")?;
        let kd = tab.index("d_i_m")?;
        let mut ds: Vec<f64> = rows.iter().map(|r| r[kd]).collect();
        ds.sort_by(f64::total_cmp);
        ds.dedup();
        for d in ds {
            let p: Vec<f64> = rows
                .iter()
                .filter(|r| (r[kd] - d).abs() < 1e-12)
                .map(|r| r[k])
                .collect();
            if p.len() < 10 {
                continue;
            }
            let (edges, counts, modal) = crate::probe::point::histogram(&p, 50.0);
            let n = p.len() as f64;
            let mean = p.iter().sum::<f64>() / n;
            let top = counts.iter().copied().max().unwrap_or(1) as f64 / n;
            let mut series = vec![Series::Line {
                label: "probability per 50 Pa bin".into(),
                xy: edges
                    .iter()
                    .zip(&counts)
                    .flat_map(|(e, c)| [(*e, *c as f64 / n), (*e + 50.0, *c as f64 / n)])
                    .collect(),
                color: DEM,
                dashed: false,
            }];
            series.push(Series::Line {
                label: format!("mean {mean:.0} Pa"),
                xy: vec![(mean, 0.0), (mean, top)],
                color: MODEL,
                dashed: true,
            });
            series.push(Series::Line {
                label: format!("modal {modal:.0} Pa"),
                xy: vec![(modal, 0.0), (modal, top)],
                color: JING,
                dashed: true,
            });
            if let Some(p0) = num("P_hydrostatic_at_y0_pa")? {
                series.push(Series::Line {
                    label: format!("hydrostatic {p0:.0} Pa"),
                    xy: vec![(p0, 0.0), (p0, top)],
                    color: DEM,
                    dashed: false,
                });
            }
            let file = format!("fig11_pressure_histogram_d{:.4}.svg", d);
            draw(
                &dir.join(&file),
                &Figure {
                    title: format!("Fig. 11: pressure at the probe, d_I = {:.1} mm", d * 1e3),
                    x_label: "P [Pa]".into(),
                    y_label: "probability".into(),
                    series,
                },
            )?;
            files.push(file);
        }
    }
    if files.is_empty() {
        return Err(format!(
            "nothing to plot in {}: it has no profiles.csv with its scene.ron (Figs. 5, 6) and no \
             probe.csv (Fig. 11); a run writes them when it ends or is interrupted after its \
             averaging window opened (the scene's probes and `output.profiles.start`)",
            dir.display()
        ));
    }
    Ok(files)
}
