//! Build-time provenance for `src/output/provenance.rs`: the git commit of the checkout, whether
//! its compiled sources differ from that commit, and the compiler's version, as the
//! environment variables `GRANLIFT_GIT_COMMIT`, `GRANLIFT_GIT_DIRTY` and `GRANLIFT_RUSTC`.
//! Without git (a crate tarball, git not installed, or the crate not at the top of its own
//! repository) the commit and the dirty flag are "unknown".
//!
//! Reruns when HEAD moves (the HEAD file and the branch ref it points to, or packed-refs),
//! when the index changes (a `git add`), and when a compiled source changes (src/, build.rs,
//! Cargo.toml, Cargo.lock), so the recorded commit and dirty flag are those of the sources
//! the binary was built from.

use std::path::{Path, PathBuf};
use std::process::Command;

/// The compiled sources whose state is the dirty flag.
const SOURCES: [&str; 4] = ["src", "build.rs", "Cargo.toml", "Cargo.lock"];

fn git(dir: &Path, args: &[&str]) -> Option<String> {
    let o = Command::new("git")
        .current_dir(dir)
        .args(args)
        .output()
        .ok()?;
    o.status
        .success()
        .then(|| String::from_utf8_lossy(&o.stdout).trim_end().to_string())
}

fn main() {
    let root = PathBuf::from(std::env::var("CARGO_MANIFEST_DIR").unwrap_or_else(|_| ".".into()));
    for s in SOURCES {
        println!("cargo:rerun-if-changed={s}");
    }
    let canonical = |p: &Path| std::fs::canonicalize(p).ok();
    // only this crate's own repository counts, not one that happens to contain it
    let own = git(&root, &["rev-parse", "--show-toplevel"])
        .is_some_and(|top| canonical(Path::new(&top)) == canonical(&root));
    let (mut commit, mut dirty) = ("unknown".to_string(), "unknown".to_string());
    if own {
        let abs = |p: String| {
            let p = PathBuf::from(p);
            if p.is_absolute() { p } else { root.join(p) }
        };
        if let (Some(git_dir), Some(common)) = (
            git(&root, &["rev-parse", "--git-dir"]).map(abs),
            git(&root, &["rev-parse", "--git-common-dir"]).map(abs),
        ) {
            let head = git_dir.join("HEAD");
            let mut watch = vec![
                head.clone(),
                git_dir.join("index"),
                common.join("packed-refs"),
            ];
            if let Some(r) = std::fs::read_to_string(&head)
                .ok()
                .and_then(|h| h.strip_prefix("ref: ").map(|r| r.trim().to_string()))
            {
                // the ref's folder too: a packed ref that becomes a loose file is a new file there
                let r = common.join(r);
                watch.extend(r.parent().map(Path::to_path_buf));
                watch.push(r);
            }
            // a path that does not exist would make cargo rerun this script on every build
            for w in watch.iter().filter(|w| w.exists()) {
                println!("cargo:rerun-if-changed={}", w.display());
            }
        }
        if let Some(c) = git(&root, &["rev-parse", "HEAD"]) {
            commit = c;
            // --no-optional-locks: status must not rewrite the index it is watched by
            let mut args = vec!["--no-optional-locks", "status", "--porcelain", "--"];
            args.extend(SOURCES);
            if let Some(s) = git(&root, &args) {
                dirty = (!s.is_empty()).to_string();
            }
        }
    }
    let rustc = std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into());
    let version = Command::new(rustc)
        .arg("-V")
        .output()
        .ok()
        .filter(|o| o.status.success())
        .map(|o| String::from_utf8_lossy(&o.stdout).trim().to_string())
        .unwrap_or_else(|| "unknown".into());
    println!("cargo:rustc-env=GRANLIFT_GIT_COMMIT={commit}");
    println!("cargo:rustc-env=GRANLIFT_GIT_DIRTY={dirty}");
    println!("cargo:rustc-env=GRANLIFT_RUSTC={version}");
}
