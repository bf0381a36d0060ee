//! Progress: a bar with simulated time, steps/s and ETA on a terminal; plain lines every
//! 10 s of wall time otherwise; nothing with `--quiet`.

use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
use std::io::IsTerminal;
use std::time::Instant;

/// How progress is shown.
pub enum Progress {
    Bar(ProgressBar),
    Lines {
        last: Instant,
        start: Instant,
        total: u64,
        first: u64,
    },
    Quiet,
}

impl Progress {
    /// `first` and `total` are step numbers; `dt` converts steps to simulated time.
    pub fn new(quiet: bool, first: u64, total: u64) -> Progress {
        if quiet {
            return Progress::Quiet;
        }
        if std::io::stderr().is_terminal() {
            let pb =
                ProgressBar::with_draw_target(Some(total), ProgressDrawTarget::stderr_with_hz(4));
            pb.set_style(
                ProgressStyle::with_template(
                    "{spinner} [{elapsed_precise}] {wide_bar} {msg} ETA {eta_precise}",
                )
                .unwrap_or_else(|_| ProgressStyle::default_bar()),
            );
            pb.set_position(first);
            pb.reset_eta();
            Progress::Bar(pb)
        } else {
            Progress::Lines {
                last: Instant::now(),
                start: Instant::now(),
                total,
                first,
            }
        }
    }

    /// Report that `step` steps are done at simulated time `t` [s].
    pub fn update(&mut self, step: u64, t: f64, t_end: f64, extra: &str) {
        match self {
            Progress::Bar(pb) => {
                pb.set_position(step);
                let rate = pb.per_sec();
                pb.set_message(format!(
                    "t = {t:.3}/{t_end:.3} s, {rate:.0} steps/s {extra}"
                ));
            }
            Progress::Lines {
                last,
                start,
                total,
                first,
            } => {
                if last.elapsed().as_secs_f64() >= 10.0 {
                    *last = Instant::now();
                    let el = start.elapsed().as_secs_f64();
                    let done = step.saturating_sub(*first) as f64;
                    let rate = done / el.max(1e-9);
                    let eta = (*total - step.min(*total)) as f64 / rate.max(1e-9);
                    eprintln!(
                        "t = {t:.3}/{t_end:.3} s, step {step}/{total}, {rate:.0} steps/s, ETA {eta:.0} s {extra}"
                    );
                }
            }
            Progress::Quiet => {}
        }
    }

    /// Print a message without breaking the bar.
    pub fn println(&self, msg: &str) {
        match self {
            Progress::Bar(pb) => pb.println(msg),
            Progress::Lines { .. } => eprintln!("{msg}"),
            Progress::Quiet => {}
        }
    }

    pub fn finish(&self) {
        if let Progress::Bar(pb) = self {
            pb.finish_and_clear();
        }
    }
}
