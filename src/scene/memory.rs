//! The estimated memory of a run against the machine's: a scene that would not fit is an
//! error before anything is allocated, unless the user says `--allow-large` (the estimate is
//! a fit, and swap or a later, larger machine may be what the user has in mind).

use super::derived::estimated_memory;
use super::resolve::species_table;
use super::schema::Scene;
use super::validate::{Issue, Severity};

/// The memory a new process can use [B] and where that figure comes from: `MemAvailable`
/// of `/proc/meminfo` (free plus reclaimable), else `MemTotal`; `None` where there is no
/// `/proc/meminfo` (the check is then skipped: nothing to compare with).
pub fn machine_bytes() -> Option<(f64, &'static str)> {
    let text = std::fs::read_to_string("/proc/meminfo").ok()?;
    parse_meminfo(&text)
}

/// `MemAvailable` (or `MemTotal`) of a `/proc/meminfo` text, in bytes.
pub fn parse_meminfo(text: &str) -> Option<(f64, &'static str)> {
    let field = |name: &str| {
        text.lines().find_map(|l| {
            let rest = l.strip_prefix(name)?.strip_prefix(':')?;
            let kb: f64 = rest.trim().trim_end_matches("kB").trim().parse().ok()?;
            Some(kb * 1024.0)
        })
    };
    field("MemAvailable")
        .map(|b| (b, "MemAvailable"))
        .or_else(|| field("MemTotal").map(|b| (b, "MemTotal")))
}

/// The error for a scene whose estimated peak memory exceeds `available` bytes, unless
/// `allow_large`.
pub fn check(
    scene: &Scene,
    available: Option<(f64, &'static str)>,
    allow_large: bool,
) -> Option<Issue> {
    let (avail, source) = available?;
    if allow_large {
        return None;
    }
    let (species, _) = species_table(scene);
    let need = estimated_memory(scene, &species);
    if need <= avail {
        return None;
    }
    let path = if scene.bed.is_some() {
        vec!["bed".to_string(), "count".to_string()]
    } else {
        vec!["particles".to_string()]
    };
    Some(Issue {
        severity: Severity::Error,
        path,
        message: format!(
            "the run needs an estimated {:.3} GB of memory, more than this machine has \
             ({:.3} GB, {source} in /proc/meminfo); allowed: at most the machine's memory",
            need / 1e9,
            avail / 1e9
        ),
        help: Some(
            "use fewer particles, or pass --allow-large to run anyway (the estimate is a fit \
             to measured runs; see docs/scenes.md)"
                .into(),
        ),
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn meminfo_prefers_available_over_total() {
        let t = "MemTotal:       16000000 kB\nMemFree: 1 kB\nMemAvailable:    8000000 kB\n";
        assert_eq!(parse_meminfo(t), Some((8000000.0 * 1024.0, "MemAvailable")));
        let t = "MemTotal:       16000000 kB\n";
        assert_eq!(parse_meminfo(t), Some((16000000.0 * 1024.0, "MemTotal")));
        assert_eq!(parse_meminfo("nothing"), None);
    }

    #[test]
    fn a_scene_larger_than_the_machine_is_refused_unless_allowed() {
        let text = std::fs::read_to_string(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/chute25.ron"),
        )
        .unwrap();
        let scene: Scene = super::super::load::ron_options().from_str(&text).unwrap();
        // chute25 needs about 25 MB
        let small = Some((1e6, "MemAvailable"));
        let e = check(&scene, small, false).expect("refused on a 1 MB machine");
        assert_eq!(e.path, ["bed", "count"]);
        assert!(e.message.contains("0.001 GB"), "{}", e.message);
        assert!(check(&scene, small, true).is_none());
        assert!(check(&scene, Some((1e9, "MemTotal")), false).is_none());
        assert!(check(&scene, None, false).is_none());
    }
}
