//! The development of a run's flow, from `steady.csv` (`granlift steady RUN`) and
//! `thermo.csv`: mean u_x against time, the thermo samples as a line and the window means with
//! their SEs as points; the legend names the first window from which u_x alone has no
//! resolved drift (the verdict of `granlift steady`, in the CSV header, also needs the
//! kinetic energy flat).

use super::*;
use crate::output::reader::Table;

/// `fig_steady_ux.svg` when the run folder holds `steady.csv`.
pub(super) fn plot_steady(dir: &Path, files: &mut Vec<String>) -> Result<(), String> {
    let Some(st) = Table::read_if_present(&dir.join("steady.csv"))? else {
        return Ok(());
    };
    let (t0, t1, m, se) = (
        st.column("t0_s")?,
        st.column("t1_s")?,
        st.column("ux_mean")?,
        st.column("ux_se")?,
    );
    let (b, be) = (
        st.column("ux_tail_slope_per_s")?,
        st.column("ux_tail_slope_se_per_s")?,
    );
    let lo = t0.first().copied().unwrap_or(0.0);
    let hi = t1.last().copied().unwrap_or(lo);
    let mut series = vec![];
    if let Some(th) = Table::read_if_present(&dir.join("thermo.csv"))? {
        let (t, u) = (th.column("t_s")?, th.column("mean_ux_m_s")?);
        series.push(Series::Line {
            label: "thermo.csv, every sample".into(),
            xy: t
                .iter()
                .zip(&u)
                .filter(|(t, _)| **t >= lo && **t <= hi)
                .map(|(t, u)| (*t, *u))
                .collect(),
            color: RGBColor(150, 150, 150),
            dashed: false,
        });
    }
    let first = b
        .iter()
        .zip(&be)
        .position(|(b, e)| b.is_finite() && b.abs() <= 2.0 * e);
    series.push(Series::Points {
        label: match first {
            Some(k) => format!(
                "window means ± SE; u_x drift from {:.1} s on {:+.3} ± {:.3} %/s",
                t0[k],
                100.0 * b[k],
                100.0 * be[k]
            ),
            None => "window means ± SE (drifting throughout)".into(),
        },
        xy: (0..m.len())
            .map(|k| (0.5 * (t0[k] + t1[k]), m[k], se[k]))
            .collect(),
        color: DEM,
        filled: true,
    });
    draw(
        &dir.join("fig_steady_ux.svg"),
        &Figure {
            title: "Development of the flow: mean u_x".into(),
            x_label: "t [s]".into(),
            y_label: "mean u_x [m/s]".into(),
            series,
        },
    )?;
    files.push("fig_steady_ux.svg".into());
    Ok(())
}
