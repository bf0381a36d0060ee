//! The particle dump's image flags: two spheres crossing the periodic box several times, in
//! opposite directions and at different speeds (so the neighbour lists rebuild and wrap
//! them), read back from `dump.lammpstrj` frames as OVITO unwraps them: x + ix l_x and
//! z + iz l_z follow the straight, uniform motion without jumps.

mod common;

use granlift::output::frames::append_dump;
use std::collections::BTreeMap;

#[test]
fn unwrapped_dump_positions_follow_the_motion_across_the_periodic_box() {
    // no gravity, no contact between the two (8 d apart in y)
    let text = "Scene(name: \"images\", domain: Domain(lx: 0.025, lz: 0.025),
        gravity: Gravity(g: 0.0, theta_deg: 0.0),
        species: [Species(name: \"b\", diameter: 0.005, density: 2500.0)],
        contact: Contact(normal: Hooke(k_n: 1e4), damping: Undamped, tangential: Frictionless),
        particles: [
            Particle(species: \"b\", position: (0.01, 0.01, 0.01), velocity: (5.0, 0.0, -3.0)),
            Particle(species: \"b\", position: (0.02, 0.05, 0.005), velocity: (-2.0, 0.0, 1.0)),
        ],
        time: Time(dt: 1e-5, duration: 1.0), neighbour: Neighbour(skin: 0.001))";
    let mut sim = common::sim(text);
    let (lx, lz) = (sim.model.lx, sim.model.lz);
    let mut buf: Vec<u8> = Vec::new();
    let every = 50;
    for k in 1..=2000 {
        sim.step(false);
        if k % every == 0 {
            sim.sync_world();
            append_dump(&mut buf, &sim).unwrap();
        }
    }
    assert!(sim.lists.rebuilds > 2, "the lists rebuilt (and wrapped)");
    // the frames, parsed by column name
    let text = String::from_utf8(buf).unwrap();
    let lines: Vec<&str> = text.lines().collect();
    let mut track: BTreeMap<u64, Vec<(f64, f64, i64, i64)>> = BTreeMap::new();
    let mut i = 0;
    while i < lines.len() {
        assert_eq!(lines[i], "ITEM: TIMESTEP");
        let n: usize = lines[i + 3].parse().unwrap();
        let cols: Vec<&str> = lines[i + 8].split_whitespace().skip(2).collect();
        let c = |name: &str| cols.iter().position(|x| *x == name).unwrap();
        for l in &lines[i + 9..i + 9 + n] {
            let w: Vec<&str> = l.split_whitespace().collect();
            let x: f64 = w[c("x")].parse().unwrap();
            let z: f64 = w[c("z")].parse().unwrap();
            assert!(
                (0.0..lx).contains(&x) && (0.0..lz).contains(&z),
                "wrapped: {l}"
            );
            assert_eq!(w[c("iy")], "0");
            track.entry(w[c("id")].parse().unwrap()).or_default().push((
                x,
                z,
                w[c("ix")].parse().unwrap(),
                w[c("iz")].parse().unwrap(),
            ));
        }
        i += 9 + n;
    }
    let dt = every as f64 * 1e-5;
    // boxes crossed in x from the first frame (t = 0.5 ms) to the last (20 ms):
    // id 1 from x = 0.0125 to 0.11 m, id 2 from 0.019 to -0.02 m
    for (id, v, boxes) in [(1u64, (5.0, -3.0), 4), (2, (-2.0, 1.0), -1)] {
        let t = &track[&id];
        assert_eq!(t.len(), 40);
        let un: Vec<(f64, f64)> = t
            .iter()
            .map(|&(x, z, ix, iz)| (x + ix as f64 * lx, z + iz as f64 * lz))
            .collect();
        for w in un.windows(2) {
            // uniform motion: the step's displacement to rounding of positions of order
            // a few box lengths (1e-12 m is ~1e4 ulps of 0.1 m)
            assert!((w[1].0 - w[0].0 - v.0 * dt).abs() < 1e-12, "id {id}: {w:?}");
            assert!((w[1].1 - w[0].1 - v.1 * dt).abs() < 1e-12, "id {id}: {w:?}");
        }
        let crossed = t.last().unwrap().2 - t.first().unwrap().2;
        assert_eq!(crossed, boxes, "id {id}");
    }
}
