//! The contact network output (`output.contacts`, src/output/contacts.rs): its forces are the
//! engine's (they sum to the force on every particle; a settled column's floor carries its
//! weight), the sliding flag marks a sphere sliding on a wall and not one at rest, and a run
//! with the contact dump is bit-identical to one without (the dump's steps are observed, so
//! they are not fused, and diagnostics change no result).

mod common;

use glam::DVec3;
use granlift::output::contacts::{self, Entry};
use granlift::sim::Sim;
use std::path::{Path, PathBuf};
use std::process::Command;

/// Σ of the contact forces on each mobile tag (1-based), from the entries: +F on id1, −F on a
/// mobile id2 (Newton's third law), with the sum of |F| for the rounding bound.
fn sums(sim: &Sim, entries: &[Entry]) -> Vec<(DVec3, f64)> {
    let mut s = vec![(DVec3::ZERO, 0.0); sim.state.n() + 1];
    for e in entries {
        let f = e.f_n + e.f_t;
        s[e.id1 as usize].0 += f;
        s[e.id1 as usize].1 += f.length();
        if e.kind2 == 1 {
            s[e.id2 as usize].0 -= f;
            s[e.id2 as usize].1 += f.length();
        }
    }
    s
}

/// A column of 60 spheres settled on a flat floor: for every particle, m g plus the sum of
/// its contact forces is the force the engine computed, and the floor's contacts carry the
/// column's weight.
#[test]
fn contact_forces_sum_to_the_engine_force_and_a_settled_column_is_in_equilibrium() {
    let text = format!(
        "Scene(name: \"column\", seed: 3, domain: Domain(lx: 0.025, lz: 0.025),
        gravity: Gravity(theta_deg: 0.0),
        species: [Species(name: \"b\", diameter: 0.005, density: 2500.0)],
        contact: {},
        bed: Bed(species: \"b\", count: 60),
        walls: [Wall(y: 0.0, facing: Up)],
        time: Time(dt: 1e-5, duration: 1.0),
        neighbour: Neighbour(block: 64))",
        common::TABLE1
    );
    let mut sim = common::sim(&text);
    for _ in 0..60_000 {
        sim.step(false);
    }
    sim.step(true);
    assert!(sim.forces.diag_valid);
    let e = contacts::entries(&sim);
    assert!(e.len() > 60, "a packed column: {} contacts", e.len());
    let st = &sim.state;
    let g = sim.model.gravity_at(st.step);
    let tags = granlift::output::tags::Tags::of(st);
    let s = sums(&sim, &e);
    let mut weight = DVec3::ZERO;
    for a in 0..st.n() {
        let m = sim.model.species[st.species[a] as usize].mass;
        let (fc, scale) = s[tags.tag(st.id[a]) as usize];
        let total = fc + g * m;
        // the same terms summed in another order: rounding of a few ulps of the largest
        // term per contact (a particle has at most ~12); 1e-12 of their sum bounds it
        assert!(
            (total - st.f[a]).length() <= 1e-12 * (scale + m * g.length()),
            "particle {a}: Σ contacts + m g = {total}, engine {}",
            st.f[a]
        );
        weight += g * m;
    }
    let floor: DVec3 = e
        .iter()
        .filter(|c| c.kind2 == 3)
        .map(|c| c.f_n + c.f_t)
        .sum();
    // settled for 0.6 s (the kinetic energy has decayed by orders of magnitude): the
    // floor carries the weight to within 1 %
    assert!(
        (floor + weight).length() < 0.01 * weight.length(),
        "floor {floor}, weight {weight}"
    );
    for c in &e {
        assert!(c.overlap > 0.0 && c.overlap < 0.01 * 0.005, "{c:?}");
        assert!(c.f_n.dot(c.branch) > 0.0, "repulsive normal force: {c:?}");
        // F_t lies in the tangent plane: F_t·b is rounding of F·b (a few ulps of |F||b|)
        let f = (c.f_n + c.f_t).length();
        assert!(
            c.f_t.dot(c.branch).abs() <= 1e-12 * f * c.branch.length(),
            "{c:?}"
        );
    }
}

/// A sphere launched along a floor at 1 m/s slides (it rolls only after 2 v/(7 μ g) = 58 ms);
/// one at rest beside it does not.
#[test]
fn a_sphere_sliding_on_the_floor_is_flagged_and_one_at_rest_is_not() {
    let text = format!(
        "Scene(name: \"slide\", domain: Domain(lx: 0.04, lz: 0.04),
        gravity: Gravity(theta_deg: 0.0),
        species: [Species(name: \"b\", diameter: 0.005, density: 2500.0)],
        contact: {},
        particles: [
            Particle(species: \"b\", position: (0.01, 0.0025, 0.01), velocity: (1.0, 0.0, 0.0)),
            Particle(species: \"b\", position: (0.03, 0.0025, 0.03)),
        ],
        walls: [Wall(y: 0.0, facing: Up)],
        time: Time(dt: 1e-5, duration: 1.0))",
        common::TABLE1
    );
    let mut sim = common::sim(&text);
    let (mut sliding, mut resting) = (0, 0);
    for k in 0..2000 {
        sim.step(true);
        for c in contacts::entries(&sim) {
            assert_eq!(c.kind2, 3, "only floor contacts");
            if c.id1 == 1 && k >= 10 {
                assert!(c.sliding, "step {k}: {c:?}");
                // at the cap: |F_t| = μ |F_n| to rounding
                let r = c.f_t.length() / (0.5 * c.f_n.length());
                assert!((r - 1.0).abs() < 1e-9, "{r}");
                sliding += 1;
            }
            if c.id1 == 2 {
                assert!(!c.sliding, "step {k}: {c:?}");
                resting += 1;
            }
        }
    }
    assert!(sliding > 1000 && resting > 1000, "{sliding} {resting}");
}

fn bin() -> &'static str {
    env!("CARGO_BIN_EXE_granlift")
}

fn root() -> &'static Path {
    Path::new(env!("CARGO_MANIFEST_DIR"))
}

fn run(scene: &Path, out: &Path) {
    let o = Command::new(bin())
        .current_dir(root())
        .args(["run", scene.to_str().unwrap(), "--quiet", "--threads", "1"])
        .args(["--duration", "0.12", "--out", out.to_str().unwrap()])
        .output()
        .expect("granlift runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
}

/// scenes/tests/resume.ron (every output, an intruder) with and without a contact frame every
/// 7 steps: every output and the final state are the same bits; the dump has LAMMPS' layout.
#[test]
fn the_contact_dump_changes_no_result_and_has_the_dump_local_layout() {
    let dir: PathBuf =
        std::env::temp_dir().join(format!("granlift-contacts-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).unwrap();
    let base = std::fs::read_to_string(root().join("scenes/tests/resume.ron")).unwrap();
    let with = base.replace(
        "frames: Frames(every: 2500),",
        "frames: Frames(every: 2500), contacts: Contacts(every: 7),",
    );
    assert_ne!(with, base);
    let (pa, pb) = (dir.join("a.ron"), dir.join("b.ron"));
    std::fs::write(&pa, &base).unwrap();
    std::fs::write(&pb, &with).unwrap();
    let (a, b) = (dir.join("a"), dir.join("b"));
    run(&pa, &a);
    run(&pb, &b);
    for f in [
        "thermo.csv",
        "tether.csv",
        "profiles.csv",
        "probe.csv",
        "dump.lammpstrj",
    ] {
        let (x, y) = (
            std::fs::read(a.join(f)).unwrap(),
            std::fs::read(b.join(f)).unwrap(),
        );
        assert!(x == y, "{f} differs with the contact dump");
    }
    let read = |d: &Path, p: &Path| {
        let s = granlift::scene::load(p).unwrap().0;
        granlift::output::checkpoint::read_for(&d.join("checkpoint.bin"), &s).unwrap()
    };
    let (ca, cb) = (read(&a, &pa), read(&b, &pb));
    assert_eq!(ca.state, cb.state, "final state");
    assert_eq!(ca.history, cb.history, "final contact histories");
    // the layout: frames at every 7th step, entry counts as announced, 17 named columns
    let text = std::fs::read_to_string(b.join("contacts.dump")).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let n_mobile = ca.state.n() as u64;
    let n_all = n_mobile + ca.state.glued.len() as u64;
    let (mut i, mut steps) = (0, vec![]);
    while i < lines.len() {
        assert_eq!(lines[i], "ITEM: TIMESTEP");
        steps.push(lines[i + 1].parse::<u64>().unwrap());
        assert_eq!(lines[i + 2], "ITEM: NUMBER OF ENTRIES");
        let n: usize = lines[i + 3].parse().unwrap();
        assert_eq!(lines[i + 4], "ITEM: BOX BOUNDS pp ff pp");
        let cols: Vec<&str> = lines[i + 8].split_whitespace().skip(2).collect();
        assert_eq!(lines[i + 8].split_whitespace().nth(1), Some("ENTRIES"));
        assert_eq!(cols.len(), 17);
        for l in &lines[i + 9..i + 9 + n] {
            let w: Vec<&str> = l.split_whitespace().collect();
            assert_eq!(w.len(), 17, "{l}");
            let (id1, id2, kind): (u64, u64, u8) = (
                w[0].parse().unwrap(),
                w[1].parse().unwrap(),
                w[2].parse().unwrap(),
            );
            assert!((1..=n_mobile).contains(&id1), "{l}");
            match kind {
                1 => assert!((1..=n_mobile).contains(&id2), "{l}"),
                2 => assert!((n_mobile + 1..=n_all).contains(&id2), "{l}"),
                3 => assert_eq!(id2, 1, "the plate: {l}"),
                _ => panic!("kind {kind}: {l}"),
            }
            assert!(w[15].parse::<f64>().unwrap() > 0.0, "overlap: {l}");
            assert!(w[16] == "0" || w[16] == "1", "{l}");
        }
        i += 9 + n;
    }
    let want: Vec<u64> = (1..=12000).filter(|s| s % 7 == 0).collect();
    assert_eq!(steps, want);
    let cols = std::fs::read_to_string(b.join("contacts_columns.txt")).unwrap();
    assert!(
        cols.contains("17 sliding:") && cols.contains("resume"),
        "{cols}"
    );
    let _ = std::fs::remove_dir_all(dir);
}
