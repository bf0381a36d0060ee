//! LAMMPS interchange on files written by LAMMPS itself: `tests/fixtures/lammps/fixture.data`
//! (and its `.gz` copy and the variant without Velocities) were made by Debian's `lmp` from
//! `tests/fixtures/lammps/make_fixture.in`. `import-lammps` must reproduce every atom's type,
//! diameter, density, position and velocity (checked against the file read here by a small
//! independent parser), the scene must run as it is, a wrong species is refused with the
//! atom, line and both values, and export -> import -> export is the identity.

use std::collections::BTreeMap;
use std::path::{Path, PathBuf};
use std::process::Command;

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_granlift")
}

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn fixture(name: &str) -> PathBuf {
    root().join("tests/fixtures/lammps").join(name)
}

fn tmp(name: &str) -> PathBuf {
    let p = std::env::temp_dir().join(format!("granlift-lmp-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&p);
    std::fs::create_dir_all(&p).unwrap();
    p
}

fn granlift(args: &[&str]) -> std::process::Output {
    Command::new(bin())
        .current_dir(root())
        .args(args)
        .output()
        .expect("granlift runs")
}

fn ok(o: &std::process::Output) {
    assert!(
        o.status.success(),
        "failed: {}{}",
        String::from_utf8_lossy(&o.stdout),
        String::from_utf8_lossy(&o.stderr)
    );
}

/// An atom as the data file states it: type, diameter, density, x, v, ω.
type FileAtom = (u32, f64, f64, [f64; 3], [f64; 3], [f64; 3]);

/// The atoms of a LAMMPS data file by id, read with the LAMMPS documentation's layout
/// (`Atoms # sphere`: id type diameter density x y z [ix iy iz]; `Velocities`: id vx vy vz
/// wx wy wz), independently of granlift's reader.
fn file_atoms(path: &Path) -> BTreeMap<u64, FileAtom> {
    let text = std::fs::read_to_string(path).unwrap();
    let mut atoms = BTreeMap::new();
    let mut section = "";
    for l in text.lines().skip(1) {
        let w: Vec<&str> = l.split_whitespace().collect();
        if w.is_empty() {
            continue;
        }
        if w[0].chars().next().unwrap().is_ascii_alphabetic() {
            section = if w[0] == "Atoms" {
                "a"
            } else if w[0] == "Velocities" {
                "v"
            } else {
                ""
            };
            continue;
        }
        let f = |k: usize| w[k].parse::<f64>().unwrap();
        match section {
            "a" => {
                atoms.insert(
                    w[0].parse().unwrap(),
                    (
                        w[1].parse().unwrap(),
                        f(2),
                        f(3),
                        [f(4), f(5), f(6)],
                        [0.0; 3],
                        [0.0; 3],
                    ),
                );
            }
            "v" => {
                let a: &mut FileAtom = atoms.get_mut(&w[0].parse().unwrap()).unwrap();
                a.4 = [f(1), f(2), f(3)];
                a.5 = [f(4), f(5), f(6)];
            }
            _ => {}
        }
    }
    atoms
}

fn import(data: &Path, out: &Path, types: &[&str]) -> std::process::Output {
    let mut args = vec![
        "import-lammps".to_string(),
        data.display().to_string(),
        "--template".into(),
        fixture("template.ron").display().to_string(),
        "--out".into(),
        out.display().to_string(),
    ];
    for t in types {
        args.push("--type".into());
        args.push(t.to_string());
    }
    let a: Vec<&str> = args.iter().map(String::as_str).collect();
    granlift(&a)
}

fn load(p: &Path) -> granlift::scene::Scene {
    granlift::scene::load(p)
        .unwrap_or_else(|e| panic!("{}", e.message))
        .0
}

/// Every atom of the LAMMPS-written file is in the scene, in atom-id order: the mobile type
/// as `particles` with its velocity and spin, the glued type as `glued`; positions, velocities
/// and the species' diameter and density are the file's exactly (the box starts at 0, so no
/// shift, and write_data writes atoms inside the box, so no wrap).
#[test]
fn the_lammps_written_file_imports_exactly_and_runs() {
    let dir = tmp("import");
    let out = dir.join("imported.ron");
    ok(&import(
        &fixture("fixture.data"),
        &out,
        &["1=bed", "2=base:glued"],
    ));
    let s = load(&out);
    let atoms = file_atoms(&fixture("fixture.data"));
    assert_eq!(atoms.len(), 340);
    let mobile: Vec<&FileAtom> = atoms.values().filter(|a| a.0 == 1).collect();
    let glued: Vec<&FileAtom> = atoms.values().filter(|a| a.0 == 2).collect();
    assert_eq!(
        (s.particles.len(), s.glued.len()),
        (mobile.len(), glued.len())
    );
    assert_eq!((mobile.len(), glued.len()), (324, 16));
    let sp = |name: &str| s.species.iter().find(|x| x.name == name).unwrap().clone();
    for (p, a) in s.particles.iter().zip(&mobile) {
        assert_eq!(p.species, "bed");
        assert_eq!((sp("bed").diameter, sp("bed").density), (a.1, a.2));
        assert_eq!(p.position, (a.3[0], a.3[1], a.3[2]));
        assert_eq!(p.velocity, (a.4[0], a.4[1], a.4[2]));
        assert_eq!(p.omega, (a.5[0], a.5[1], a.5[2]));
    }
    assert!(
        mobile.iter().any(|a| a.5 != [0.0; 3]),
        "the fixture has spins"
    );
    for (g, a) in s.glued.iter().zip(&glued) {
        assert_eq!(g.species, "base");
        assert_eq!((sp("base").diameter, sp("base").density), (a.1, a.2));
        assert_eq!(g.position, (a.3[0], a.3[1], a.3[2]));
    }
    assert!(s.bed.is_none() && s.base.is_none());
    assert_eq!(s.walls.len(), 1, "the template base's plate");
    assert_eq!((s.domain.lx, s.domain.lz), (0.05, 0.05));
    // the gzipped copy gives the same scene; without Velocities the particles are at rest
    let gz = dir.join("gz.ron");
    ok(&import(
        &fixture("fixture.data.gz"),
        &gz,
        &["1=bed", "2=base:glued"],
    ));
    assert_eq!(load(&gz), s);
    let nv = dir.join("novel.ron");
    ok(&import(
        &fixture("fixture_novel.data"),
        &nv,
        &["1=bed", "2=base:glued"],
    ));
    let snv = load(&nv);
    for (p, q) in snv.particles.iter().zip(&s.particles) {
        assert_eq!(p.position, q.position);
        assert_eq!((p.velocity, p.omega), ((0.0, 0.0, 0.0), (0.0, 0.0, 0.0)));
    }
    // it runs as it is, and the summary counts the explicit particles
    let run = dir.join("run");
    ok(&granlift(&[
        "run",
        out.to_str().unwrap(),
        "--quiet",
        "--out",
        run.to_str().unwrap(),
    ]));
    let sum: serde_json::Value =
        serde_json::from_str(&std::fs::read_to_string(run.join("summary.json")).unwrap()).unwrap();
    assert_eq!(sum["particles"], 324);
    assert_eq!(sum["mobile_particles"], 324);
    assert_eq!(sum["glued_particles"], 16);
    // the dump: 1-based tags, the mobile atoms first (in atom-id order), then the glued ones
    let dump = std::fs::read_to_string(run.join("dump.lammpstrj")).unwrap();
    let first: Vec<&str> = dump.lines().collect();
    let k = first
        .iter()
        .position(|l| l.starts_with("ITEM: ATOMS"))
        .unwrap();
    let ids: Vec<u64> = first[k + 1..k + 341]
        .iter()
        .map(|l| l.split_whitespace().next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(ids, (1..=340).collect::<Vec<u64>>());
    // the importer refuses to overwrite
    let again = import(&fixture("fixture.data"), &out, &["1=bed", "2=base:glued"]);
    assert_eq!(again.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&again.stderr).contains("--force"));
    round_trip(&dir, &out, &run);
    let _ = std::fs::remove_dir_all(dir);
}

/// export-lammps of a run -> import-lammps -> export-lammps of the imported scene's initial
/// state: the same file but for the title line (which names the step).
fn round_trip(dir: &Path, scene: &Path, run: &Path) {
    let d1 = dir.join("one.data");
    ok(&granlift(&[
        "export-lammps",
        scene.to_str().unwrap(),
        run.to_str().unwrap(),
        d1.to_str().unwrap(),
    ]));
    let s2 = dir.join("two.ron");
    ok(&import(&d1, &s2, &["1=bed", "2=base:glued"]));
    let d2 = dir.join("two.data");
    ok(&granlift(&[
        "export-lammps",
        s2.to_str().unwrap(),
        "--initial",
        d2.to_str().unwrap(),
    ]));
    let (a, b) = (
        std::fs::read_to_string(&d1).unwrap(),
        std::fs::read_to_string(&d2).unwrap(),
    );
    let body = |t: &str| t.lines().skip(1).map(str::to_string).collect::<Vec<_>>();
    assert!(a.lines().count() > 680, "atoms and velocities");
    assert_eq!(body(&a), body(&b), "export -> import -> export");
    // and the exported run state reads back with LAMMPS' layout
    assert_eq!(file_atoms(&d1).len(), 340);
}

/// A species that does not match the file is refused, naming the atom, its line and both
/// values; a type without a mapping names the type; bad input exits with 2.
#[test]
fn a_wrong_species_or_a_missing_type_is_refused_with_the_atom_and_line() {
    let dir = tmp("bad");
    let o = import(
        &fixture("fixture.data"),
        &dir.join("x.ron"),
        &["1=base", "2=base:glued"],
    );
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    // line 12 holds atom 25, the first of type 1 in the file
    assert!(
        err.contains("fixture.data:12: atom 25")
            && err.contains("diameter 0.005 m")
            && err.contains("the species has 0.01 m"),
        "{err}"
    );
    let o = import(&fixture("fixture.data"), &dir.join("y.ron"), &["1=bed"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(err.contains("type 2") && err.contains("--type 2="), "{err}");
    let o = import(&fixture("fixture.data"), &dir.join("z.ron"), &["1=sand"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("no species `sand`") && err.contains("bed, base"),
        "{err}"
    );
    // a malformed line of a real file: file and line
    let text = std::fs::read_to_string(fixture("fixture.data"))
        .unwrap()
        .replacen("0.005 2500", "0.005 2500 oops", 1);
    let bad = dir.join("bad.data");
    std::fs::write(&bad, text).unwrap();
    let o = import(&bad, &dir.join("w.ron"), &["1=bed", "2=base:glued"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert_eq!(o.status.code(), Some(2), "{err}");
    assert!(
        err.contains("bad.data:12: expected 7 or 10 fields"),
        "{err}"
    );
    assert!(!dir.join("w.ron").exists(), "nothing written on error");
    let _ = std::fs::remove_dir_all(dir);
}
