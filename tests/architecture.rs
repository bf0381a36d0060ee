//! The code's shape, as `docs/architecture.md` states it (issue 26): no file of `src/` over
//! 600 lines, and no import cycle between modules at any depth, the top-level folders
//! included. The cycle check is `docs/tools/module_cycles.py` (an SCC search over the code's
//! `crate::` references), run here with the system's python3; without python3 the test fails.

use std::path::Path;
use std::process::Command;

const MAX_LINES: usize = 600;

fn rust_files(dir: &Path, out: &mut Vec<std::path::PathBuf>) {
    for e in std::fs::read_dir(dir).unwrap() {
        let p = e.unwrap().path();
        if p.is_dir() {
            rust_files(&p, out);
        } else if p.extension().is_some_and(|x| x == "rs") {
            out.push(p);
        }
    }
}

#[test]
fn no_source_file_is_over_600_lines() {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = vec![];
    rust_files(&root.join("src"), &mut files);
    assert!(
        files.len() > 100,
        "found only {} files under src/",
        files.len()
    );
    let long: Vec<String> = files
        .iter()
        .filter_map(|p| {
            let n = std::fs::read_to_string(p).unwrap().lines().count();
            (n > MAX_LINES).then(|| format!("{} ({n} lines)", p.display()))
        })
        .collect();
    assert!(long.is_empty(), "files over {MAX_LINES} lines: {long:?}");
}

fn cycles_at(depth: u32, layers: bool) -> String {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut cmd = Command::new("python3");
    cmd.arg("docs/tools/module_cycles.py")
        .arg(depth.to_string());
    if layers {
        cmd.arg("--layers");
    }
    let out = cmd
        .current_dir(root)
        .output()
        .expect("python3 runs docs/tools/module_cycles.py (install python3)");
    assert!(
        out.status.success(),
        "module_cycles.py failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn no_import_cycle_at_any_depth() {
    for depth in 1..=4 {
        let out = cycles_at(depth, false);
        assert!(
            out.trim().is_empty(),
            "import cycles at depth {depth}:\n{out}"
        );
    }
}

/// The layers of `docs/architecture.md` are the ones the code has: a new import that moves a
/// top-level module to another layer, a module added or removed, fails here until the page's
/// list says so (the `layer N: ...` lines of the page, compared line for line).
#[test]
fn the_top_level_layers_are_those_the_architecture_page_states() {
    let out = cycles_at(1, true);
    let page =
        std::fs::read_to_string(Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/architecture.md"))
            .unwrap();
    let code: Vec<&str> = out.lines().collect();
    let stated: Vec<&str> = page
        .lines()
        .filter(|l| l.starts_with("layer ") && l.contains(": "))
        .collect();
    assert!(code.len() >= 5, "expected several layers, got:\n{out}");
    assert_eq!(
        stated, code,
        "docs/architecture.md's layers (left) differ from `module_cycles.py 1 --layers` (right)"
    );
}

/// The checker finds a cycle when there is one (so that an empty answer above means
/// something): a copy of two modules that import each other.
#[test]
fn the_cycle_checker_finds_a_planted_cycle() {
    let dir = std::env::temp_dir().join(format!("granlift-cycles-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(dir.join("src/a")).unwrap();
    std::fs::create_dir_all(dir.join("src/b")).unwrap();
    std::fs::write(dir.join("src/lib.rs"), "pub mod a;\npub mod b;\n").unwrap();
    std::fs::write(
        dir.join("src/a/mod.rs"),
        "use crate::b::Y;\npub struct X;\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("src/b/mod.rs"),
        "use crate::a::X;\npub struct Y;\n",
    )
    .unwrap();
    let script = Path::new(env!("CARGO_MANIFEST_DIR")).join("docs/tools/module_cycles.py");
    let out = Command::new("python3")
        .arg(&script)
        .arg("1")
        .current_dir(&dir)
        .output()
        .expect("python3 runs");
    let text = String::from_utf8(out.stdout).unwrap();
    std::fs::remove_dir_all(&dir).unwrap();
    assert!(text.contains("cycle of 2 modules: a, b"), "got: {text}");
}
