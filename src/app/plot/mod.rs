//! `granlift plot DIR`: SVG figures of a run folder (Fig. 3 w study, Fig. 5 profiles,
//! Fig. 11 pressure histogram: `run_figures.rs`) or of a sweep folder (Figs. 6, 7, 8, 9, 12,
//! 13: `sweep_figures.rs`), with plotters. This file: the figure model (series, figure) and
//! its drawing (chart, error bars, the legend beside the chart, tick labels).

mod run_figures;
mod steady_figure;
mod sweep_figures;

pub use run_figures::plot_run;
pub use sweep_figures::plot_sweep;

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

pub(super) const DEM: RGBColor = RGBColor(0, 0, 0);
pub(super) const MODEL: RGBColor = RGBColor(200, 30, 30);
pub(super) const JING: RGBColor = RGBColor(30, 90, 200);
pub(super) const VDV: RGBColor = RGBColor(30, 150, 60);
pub(super) const GREY: RGBColor = RGBColor(120, 120, 120);

pub(super) fn span(xs: &[f64]) -> (f64, f64) {
    let lo = xs.iter().copied().fold(f64::INFINITY, f64::min);
    let hi = xs.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    (lo, hi)
}

pub(super) fn smooth(lo: f64, hi: f64, f: impl Fn(f64) -> f64) -> Vec<(f64, f64)> {
    (0..=100)
        .map(|k| lo + (hi - lo) * k as f64 / 100.0)
        .map(|x| (x, f(x)))
        .collect()
}
