//! Site options of a SLURM sweep: where and how its jobs run. From the optional
//! `slurm: Slurm(...)` section of the sweep file, overridden field by field by the command
//! line (`--partition`, `--account`, ...).

use serde::{Deserialize, Serialize};

/// The `slurm` section of a sweep file (every field optional).
#[derive(Debug, Clone, Default, PartialEq, Serialize, Deserialize)]
#[serde(deny_unknown_fields, rename = "Slurm")]
pub struct Site {
    #[serde(default)]
    pub partition: Option<String>,
    #[serde(default)]
    pub account: Option<String>,
    #[serde(default)]
    pub qos: Option<String>,
    #[serde(default)]
    pub constraint: Option<String>,
    /// More `#SBATCH` options, each as sbatch takes it (`--exclusive`, `--gres=gpu:0`).
    #[serde(default)]
    pub sbatch_args: Vec<String>,
    /// Shell lines run before granlift in every batch script (`module load ...`).
    #[serde(default)]
    pub preamble: Option<String>,
    /// Time limit per task, `HH:MM:SS` or `D-HH:MM:SS` (default: from the estimate).
    #[serde(default)]
    pub time: Option<String>,
    /// Memory per task as sbatch takes it (`2G`, `800M`; default: from the estimate).
    #[serde(default)]
    pub mem: Option<String>,
    /// Array tasks running at once (`--array=...%M`; default unlimited).
    #[serde(default)]
    pub max_running: Option<usize>,
    /// Cases per array task (default 1).
    #[serde(default)]
    pub cases_per_task: Option<usize>,
    /// Seconds before the time limit at which SLURM sends the early warning (SIGUSR1).
    #[serde(default)]
    pub signal_lead_s: Option<u32>,
    /// Requeues a task may do before it stops with an error.
    #[serde(default)]
    pub max_requeues: Option<u32>,
}

/// Default lead of the early warning [s]: enough for a checkpoint of 10^6 particles on a
/// slow shared file system, and SLURM may send it up to a minute early anyway.
pub const SIGNAL_LEAD_S: u32 = 180;
/// Default cap on the requeues of one task.
pub const MAX_REQUEUES: u32 = 20;

impl Site {
    /// `self` with every field that `over` sets replaced (the command line over the file);
    /// `sbatch_args` are concatenated.
    pub fn overridden_by(&self, over: &Site) -> Site {
        fn pick<T: Clone>(a: &Option<T>, b: &Option<T>) -> Option<T> {
            b.clone().or_else(|| a.clone())
        }
        Site {
            partition: pick(&self.partition, &over.partition),
            account: pick(&self.account, &over.account),
            qos: pick(&self.qos, &over.qos),
            constraint: pick(&self.constraint, &over.constraint),
            sbatch_args: self
                .sbatch_args
                .iter()
                .chain(&over.sbatch_args)
                .cloned()
                .collect(),
            preamble: pick(&self.preamble, &over.preamble),
            time: pick(&self.time, &over.time),
            mem: pick(&self.mem, &over.mem),
            max_running: pick(&self.max_running, &over.max_running),
            cases_per_task: pick(&self.cases_per_task, &over.cases_per_task),
            signal_lead_s: pick(&self.signal_lead_s, &over.signal_lead_s),
            max_requeues: pick(&self.max_requeues, &over.max_requeues),
        }
    }

    /// Check the values sbatch would otherwise reject late or misread.
    pub fn validate(&self) -> Result<(), String> {
        if let Some(t) = &self.time {
            parse_time(t)?;
        }
        if let Some(m) = &self.mem {
            let ok = !m.is_empty()
                && m.trim_end_matches(['K', 'M', 'G', 'T'])
                    .chars()
                    .all(|c| c.is_ascii_digit())
                && m.chars().next().is_some_and(|c| c.is_ascii_digit());
            if !ok {
                return Err(format!(
                    "invalid --mem `{m}`: expected a whole number with an optional unit K, M, G or T (e.g. 800M, 2G)"
                ));
            }
        }
        if self.cases_per_task == Some(0) {
            return Err("invalid --cases-per-task 0: at least 1".into());
        }
        if self.max_running == Some(0) {
            return Err("invalid --max-running 0: at least 1 (leave it out for no limit)".into());
        }
        for (k, v) in [
            ("partition", &self.partition),
            ("account", &self.account),
            ("qos", &self.qos),
            ("constraint", &self.constraint),
        ] {
            if let Some(v) = v
                && (v.is_empty() || v.contains(char::is_whitespace))
            {
                return Err(format!("invalid --{k} `{v}`: a name without spaces"));
            }
        }
        for a in &self.sbatch_args {
            if !a.starts_with('-') || a.contains('\n') {
                return Err(format!(
                    "invalid --sbatch-arg `{a}`: one sbatch option starting with `-` (e.g. --sbatch-arg=--exclusive)"
                ));
            }
        }
        Ok(())
    }
}

/// Seconds of a SLURM time limit `[D-]HH:MM:SS` (also `MM:SS`).
pub fn parse_time(s: &str) -> Result<u64, String> {
    let bad = || {
        format!("invalid --time `{s}`: expected HH:MM:SS or D-HH:MM:SS (e.g. 02:00:00, 1-12:00:00)")
    };
    let (days, rest) = match s.split_once('-') {
        Some((d, r)) => (d.parse::<u64>().map_err(|_| bad())?, r),
        None => (0, s),
    };
    let parts = rest
        .split(':')
        .map(|p| {
            if p.is_empty() {
                Err(bad())
            } else {
                p.parse::<u64>().map_err(|_| bad())
            }
        })
        .collect::<Result<Vec<_>, _>>()?;
    let (h, m, sec) = match parts[..] {
        [h, m, s] => (h, m, s),
        [m, s] => (0, m, s),
        _ => return Err(bad()),
    };
    if m >= 60 || sec >= 60 {
        return Err(bad());
    }
    let total = ((days * 24 + h) * 60 + m) * 60 + sec;
    if total == 0 {
        return Err(format!("invalid --time `{s}`: must be more than zero"));
    }
    Ok(total)
}

/// A SLURM time limit for `seconds`, rounded up to whole minutes (SLURM's resolution).
pub fn format_time(seconds: u64) -> String {
    let min = seconds.div_ceil(60).max(1);
    let (d, h, m) = (min / 1440, (min / 60) % 24, min % 60);
    if d > 0 {
        format!("{d}-{h:02}:{m:02}:00")
    } else {
        format!("{h:02}:{m:02}:00")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn times_parse_and_format_in_whole_minutes() {
        assert_eq!(parse_time("02:00:00").unwrap(), 7200);
        assert_eq!(parse_time("1-12:00:00").unwrap(), 129_600);
        assert_eq!(parse_time("05:30").unwrap(), 330);
        for bad in ["", "2h", "00:00:00", "01:60:00", "1:2:3:4", "-1:00:00"] {
            assert!(parse_time(bad).is_err(), "{bad}");
        }
        assert_eq!(format_time(61), "00:02:00");
        assert_eq!(format_time(1), "00:01:00");
        assert_eq!(format_time(129_600), "1-12:00:00");
    }

    #[test]
    fn the_command_line_overrides_the_file() {
        let file = Site {
            partition: Some("long".into()),
            account: Some("a1".into()),
            sbatch_args: vec!["--exclusive".into()],
            ..Site::default()
        };
        let cli = Site {
            partition: Some("short".into()),
            sbatch_args: vec!["--nice=10".into()],
            ..Site::default()
        };
        let s = file.overridden_by(&cli);
        assert_eq!(s.partition.as_deref(), Some("short"));
        assert_eq!(s.account.as_deref(), Some("a1"));
        assert_eq!(s.sbatch_args, ["--exclusive", "--nice=10"]);
    }

    #[test]
    fn bad_site_values_are_refused() {
        for s in [
            Site {
                mem: Some("lots".into()),
                ..Site::default()
            },
            Site {
                cases_per_task: Some(0),
                ..Site::default()
            },
            Site {
                partition: Some("a b".into()),
                ..Site::default()
            },
            Site {
                sbatch_args: vec!["exclusive".into()],
                ..Site::default()
            },
        ] {
            assert!(s.validate().is_err(), "{s:?}");
        }
        assert!(
            Site {
                mem: Some("800M".into()),
                time: Some("00:10:00".into()),
                ..Site::default()
            }
            .validate()
            .is_ok()
        );
    }
}
