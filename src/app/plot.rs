//! `granlift plot DIR`: SVG figures of a run folder (Fig. 5 profiles, Fig. 11 pressure
//! histogram) or of a sweep folder (Figs. 6, 7, 8, 9, 12, 13), with plotters.

use crate::lift::experiment::LiftResult;
use crate::lift::models::{eq32, exponent, jing, neutral_density_ratio};
use crate::output::reader::{Table, f64_field, read_json_if_present};
use plotters::prelude::*;
use std::path::Path;

/// One data series of a figure.
pub enum Series {
    /// Markers with optional symmetric error bars.
    Points {
        label: String,
        xy: Vec<(f64, f64, f64)>,
        color: RGBColor,
        filled: bool,
    },
    /// A polyline.
    Line {
        label: String,
        xy: Vec<(f64, f64)>,
        color: RGBColor,
        dashed: bool,
    },
}

/// A figure: title, axis labels with units, series.
pub struct Figure {
    pub title: String,
    pub x_label: String,
    pub y_label: String,
    pub series: Vec<Series>,
}

fn bounds(f: &Figure) -> (f64, f64, f64, f64) {
    let (mut x0, mut x1, mut y0, mut y1) = (
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    );
    for s in &f.series {
        match s {
            Series::Points { xy, .. } => {
                for &(x, y, e) in xy {
                    if x.is_finite() && y.is_finite() {
                        x0 = x0.min(x);
                        x1 = x1.max(x);
                        y0 = y0.min(y - e.abs());
                        y1 = y1.max(y + e.abs());
                    }
                }
            }
            Series::Line { xy, .. } => {
                for &(x, y) in xy {
                    if x.is_finite() && y.is_finite() {
                        x0 = x0.min(x);
                        x1 = x1.max(x);
                        y0 = y0.min(y);
                        y1 = y1.max(y);
                    }
                }
            }
        }
    }
    if !x0.is_finite() {
        return (0.0, 1.0, 0.0, 1.0);
    }
    let px = 0.05 * (x1 - x0).max(1e-12);
    let py = 0.08 * (y1 - y0).max(1e-12 * y1.abs().max(1.0));
    (x0 - px, x1 + px, y0 - py, y1 + py)
}

/// Draw a figure to an SVG file: the chart on the left, the legend beside it (outside the
/// data), fonts sized to stay legible when the figure is scaled to a journal column
/// (8.5 cm wide: the 860 px canvas at about 1/10 scale keeps 17 px labels near 7 pt).
pub fn draw(path: &Path, f: &Figure) -> Result<(), String> {
    let root = SVGBackend::new(path, (860, 500)).into_drawing_area();
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let (plot_area, legend_area) = root.split_horizontally(580);
    let (x0, x1, y0, y1) = bounds(f);
    let mut chart = ChartBuilder::on(&plot_area)
        .caption(&f.title, ("sans-serif", 19))
        .margin(12)
        .x_label_area_size(52)
        .y_label_area_size(78)
        .build_cartesian_2d(x0..x1, y0..y1)
        .map_err(|e| e.to_string())?;
    let (fx, fy) = (tick_format(x1 - x0), tick_format(y1 - y0));
    chart
        .configure_mesh()
        .x_label_formatter(&|v| fx(*v))
        .y_label_formatter(&|v| fy(*v))
        .x_desc(&f.x_label)
        .y_desc(&f.y_label)
        .axis_desc_style(("sans-serif", 18))
        .label_style(("sans-serif", 16))
        .light_line_style(RGBColor(235, 235, 235))
        .draw()
        .map_err(|e| e.to_string())?;
    for s in &f.series {
        match s {
            Series::Points {
                xy, color, filled, ..
            } => {
                let c = *color;
                let pts: Vec<(f64, f64, f64)> = xy
                    .iter()
                    .copied()
                    .filter(|p| p.0.is_finite() && p.1.is_finite())
                    .collect();
                for &(x, y, e) in &pts {
                    if e > 0.0 {
                        // the error bar with caps
                        let cap = 0.008 * (x1 - x0);
                        for seg in [
                            vec![(x, y - e), (x, y + e)],
                            vec![(x - cap, y - e), (x + cap, y - e)],
                            vec![(x - cap, y + e), (x + cap, y + e)],
                        ] {
                            chart
                                .draw_series(std::iter::once(PathElement::new(seg, c)))
                                .map_err(|e| e.to_string())?;
                        }
                    }
                }
                let style = if *filled {
                    c.filled()
                } else {
                    c.stroke_width(2)
                };
                chart
                    .draw_series(pts.iter().map(|&(x, y, _)| Circle::new((x, y), 5, style)))
                    .map_err(|e| e.to_string())?;
            }
            Series::Line {
                xy, color, dashed, ..
            } => {
                let c = *color;
                let pts: Vec<(f64, f64)> = xy
                    .iter()
                    .copied()
                    .filter(|p| p.0.is_finite() && p.1.is_finite())
                    .collect();
                if *dashed {
                    chart
                        .draw_series(DashedLineSeries::new(pts, 8, 5, c.stroke_width(2)))
                        .map_err(|e| e.to_string())?;
                } else {
                    chart
                        .draw_series(LineSeries::new(pts, c.stroke_width(2)))
                        .map_err(|e| e.to_string())?;
                }
            }
        }
    }
    draw_legend(&legend_area, f)?;
    root.present().map_err(|e| e.to_string())
}

/// The legend in its own area right of the chart: one row per series, its marker or line
/// and its label (long labels wrap at about 28 characters).
fn draw_legend<DB: DrawingBackend>(
    area: &DrawingArea<DB, plotters::coord::Shift>,
    f: &Figure,
) -> Result<(), String> {
    let font = ("sans-serif", 15).into_font();
    let mut y = 60i32;
    for s in &f.series {
        let (label, color) = match s {
            Series::Points { label, color, .. } | Series::Line { label, color, .. } => {
                (label, *color)
            }
        };
        match s {
            Series::Points { filled, .. } => {
                let style = if *filled {
                    color.filled()
                } else {
                    color.stroke_width(2)
                };
                area.draw(&Circle::new((22, y), 5, style))
                    .map_err(|e| e.to_string())?;
            }
            Series::Line { dashed, .. } => {
                let pts = if *dashed {
                    vec![(8, y), (18, y)]
                } else {
                    vec![(8, y), (36, y)]
                };
                area.draw(&PathElement::new(pts, color.stroke_width(2)))
                    .map_err(|e| e.to_string())?;
                if *dashed {
                    area.draw(&PathElement::new(
                        vec![(26, y), (36, y)],
                        color.stroke_width(2),
                    ))
                    .map_err(|e| e.to_string())?;
                }
            }
        }
        for line in wrap(label, 28) {
            area.draw(&Text::new(line, (46, y - 8), font.clone()))
                .map_err(|e| e.to_string())?;
            y += 19;
        }
        y += 9;
    }
    Ok(())
}

/// Tick labels for an axis spanning `span`: fixed with enough decimals for spans from 0.01
/// to 1e5, scientific outside (a temperature of 1e-7 J must not print as 0.0).
fn tick_format(span: f64) -> impl Fn(f64) -> String {
    let sci = !(1e-2..1e5).contains(&span.abs());
    let decimals = if span.abs() >= 10.0 {
        0
    } else {
        (1.0 - span.abs().log10().floor()).clamp(1.0, 4.0) as usize
    };
    move |v: f64| {
        if sci {
            if v == 0.0 {
                "0".to_string()
            } else {
                format!("{v:.1e}")
            }
        } else {
            format!("{v:.decimals$}")
        }
    }
}

/// Split a label into lines of at most about `width` characters at spaces.
fn wrap(s: &str, width: usize) -> Vec<String> {
    let mut out = vec![];
    let mut line = String::new();
    for w in s.split(' ') {
        if !line.is_empty() && line.chars().count() + 1 + w.chars().count() > width {
            out.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(w);
    }
    if !line.is_empty() {
        out.push(line);
    }
    out
}

const DEM: RGBColor = RGBColor(0, 0, 0);
const MODEL: RGBColor = RGBColor(200, 30, 30);
const JING: RGBColor = RGBColor(30, 90, 200);
const VDV: RGBColor = RGBColor(30, 150, 60);
const GREY: RGBColor = RGBColor(120, 120, 120);

fn span(xs: &[f64]) -> (f64, f64) {
    let lo = xs.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (lo, hi)
}

fn smooth(lo: f64, hi: f64, f: impl Fn(f64) -> f64) -> Vec<(f64, f64)> {
    (0..=100)
        .map(|k| lo + (hi - lo) * k as f64 / 100.0)
        .map(|x| (x, f(x)))
        .collect()
}

/// The sweep figures; returns the files written.
pub fn plot_sweep(out: &Path, rs: &[LiftResult]) -> Result<Vec<String>, String> {
    let mut files = vec![];
    if rs.is_empty() {
        return Ok(files);
    }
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
                label: "DEM (tether), ± SE".into(),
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
                label: "DEM: rises (L > 1)".into(),
                xy: rs
                    .iter()
                    .filter(|r| r.lift > 1.0)
                    .map(|r| (r.d_over_dp, r.rho_i_over_rho_p, 0.0))
                    .collect(),
                color: MODEL,
                filled: true,
            },
            Series::Points {
                label: "DEM: sinks (L < 1)".into(),
                xy: rs
                    .iter()
                    .filter(|r| r.lift <= 1.0)
                    .map(|r| (r.d_over_dp, r.rho_i_over_rho_p, 0.0))
                    .collect(),
                color: JING,
                filled: false,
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

/// The figures of a run folder: Fig. 3 (the w study), Fig. 5 (profiles) and Fig. 11
/// (pressure histogram).
pub fn plot_run(dir: &Path) -> Result<Vec<String>, String> {
    let mut files = vec![];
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
