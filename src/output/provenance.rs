//! Provenance: what made an output, recorded in every `summary.json`, `lift.json`, the
//! `sweep.csv` header, the CSV headers of a run, and printed by `granlift --version`.
//!
//! - `git_commit`, `git_dirty`: the commit the binary was built from, and whether its compiled
//!   sources (src/, build.rs, Cargo.toml, Cargo.lock) differed from it at build time
//!   (build.rs; "unknown" / `null` without git, e.g. from a crate tarball);
//! - `rustc`: `rustc -V` of the compiler that built it;
//! - `simd`: the contact kernel chosen at run time (`avx512f`, `avx2`, `scalar`; see
//!   [`crate::systems::contact_pass::scan::simd_path`]; all give the same bits);
//! - `threads`: the worker threads of the process (its rayon pool);
//! - `cpu`: the host's CPU model (`model name` of /proc/cpuinfo, "unknown" where there is none).
//!
//! The append-only CSV streams of a run (thermo.csv, tether.csv) and its other CSV files are
//! bit-identical for every thread count (a tested property), so their header line leaves the
//! thread count out; `summary.json` beside them has it.

use serde::{Deserialize, Serialize};

/// What made an output.
#[derive(Debug, Clone, Default, Serialize, Deserialize, PartialEq)]
pub struct Provenance {
    pub granlift_version: String,
    /// Full commit hash, or "unknown".
    pub git_commit: String,
    /// Whether the compiled sources differed from the commit; `None` when unknown.
    pub git_dirty: Option<bool>,
    pub rustc: String,
    pub simd: String,
    pub threads: usize,
    pub cpu: String,
}

impl Provenance {
    /// The provenance of this process, with the thread count of the current rayon pool.
    pub fn current() -> Provenance {
        Provenance::with_threads(rayon::current_num_threads())
    }

    /// The provenance of this process with a given thread count (e.g. a sweep's per-case
    /// threads).
    pub fn with_threads(threads: usize) -> Provenance {
        Provenance {
            granlift_version: env!("CARGO_PKG_VERSION").into(),
            git_commit: env!("GRANLIFT_GIT_COMMIT").into(),
            git_dirty: match env!("GRANLIFT_GIT_DIRTY") {
                "true" => Some(true),
                "false" => Some(false),
                _ => None,
            },
            rustc: env!("GRANLIFT_RUSTC").into(),
            simd: crate::systems::contact_pass::scan::simd_path().into(),
            threads,
            cpu: cpu_model(),
        }
    }

    fn dirty(&self) -> &'static str {
        match self.git_dirty {
            Some(true) => "dirty",
            Some(false) => "clean",
            None => "unknown",
        }
    }

    /// One header line (without the `# `) of everything but the thread count.
    pub fn header_line(&self) -> String {
        format!(
            "provenance: granlift {} commit {} ({}) {} simd {} cpu {}",
            self.granlift_version,
            self.git_commit,
            self.dirty(),
            self.rustc,
            self.simd,
            self.cpu
        )
    }

    /// [`Provenance::header_line`] with the thread count.
    pub fn header_line_with_threads(&self) -> String {
        format!("{} threads {}", self.header_line(), self.threads)
    }

    /// What `granlift --version` prints after the program name.
    pub fn version_text(&self) -> String {
        format!(
            "{}\ncommit: {} ({})\nrustc: {}\nsimd: {}\nthreads: {}\ncpu: {}",
            self.granlift_version,
            self.git_commit,
            self.dirty(),
            self.rustc,
            self.simd,
            self.threads,
            self.cpu
        )
    }
}

/// The first `model name` of /proc/cpuinfo, or "unknown" (read once per process).
pub fn cpu_model() -> String {
    static MODEL: std::sync::OnceLock<String> = std::sync::OnceLock::new();
    MODEL.get_or_init(read_cpu_model).clone()
}

fn read_cpu_model() -> String {
    std::fs::read_to_string("/proc/cpuinfo")
        .ok()
        .and_then(|t| {
            t.lines()
                .filter_map(|l| l.split_once(':'))
                .find(|(k, _)| k.trim() == "model name")
                .map(|(_, v)| v.trim().to_string())
        })
        .filter(|m| !m.is_empty())
        .unwrap_or_else(|| "unknown".into())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_field_is_filled() {
        let p = Provenance::with_threads(3);
        assert_eq!(p.threads, 3);
        assert!(
            p.rustc.starts_with("rustc ") || p.rustc == "unknown",
            "{}",
            p.rustc
        );
        assert!(
            p.git_commit == "unknown"
                || (p.git_commit.len() == 40
                    && p.git_commit.bytes().all(|b| b.is_ascii_hexdigit())),
            "{}",
            p.git_commit
        );
        assert!(["avx512f", "avx2", "scalar"].contains(&p.simd.as_str()));
        assert!(!p.cpu.is_empty());
        let line = p.header_line_with_threads();
        assert!(
            line.contains(&p.git_commit) && line.ends_with("threads 3"),
            "{line}"
        );
        assert!(!p.header_line().contains("threads"));
    }
}
