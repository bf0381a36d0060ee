//! `granlift export-lammps`: a run's state as a LAMMPS data file (`atom_style sphere`, SI
//! units), so LAMMPS can start from exactly the same particles (benches/vs_lammps.sh).
//! Atom types: 1 mobile particles, 2 glued spheres, 3 the intruder. Ids are the 1-based tags
//! of every output ([`crate::output::tags`]: mobile 1..n in id order, then the glued ones).
//! Positions are wrapped into the box, without image flags. Contact histories are not
//! exported. `import-lammps` reads the file back (`--type 1=SPECIES --type 2=SPECIES:glued`).

use crate::output::tags::Tags;
use crate::scene::Scene;
use crate::sim::checkpoint;
use crate::state::{State, wrap_point};
use std::fmt::Write;

/// The data file text for the checkpoint at `ck_path` of `scene`.
pub fn lammps_data(scene: &Scene, ck_path: &std::path::Path) -> Result<String, String> {
    let ck = checkpoint::read_for(ck_path, scene).map_err(|e| e.to_string())?;
    Ok(data_of_state(scene, &ck.state))
}

/// The data file text of a scene's initial state, as `run` builds it (before any step).
pub fn lammps_data_initial(scene: &Scene) -> Result<String, String> {
    let model = crate::scene::resolve(scene);
    let world = crate::world::build_world(scene, &model).map_err(|e| e.to_string())?;
    Ok(data_of_state(scene, &State::from_world(&world, &model)))
}

/// The data file text of state `st` of `scene`.
pub fn data_of_state(scene: &Scene, st: &State) -> String {
    let model = crate::scene::resolve(scene);
    let tags = Tags::of(st);
    let n = st.n() + st.glued.len();
    let top = (0..st.n())
        .map(|a| st.kin[a].x.y + st.radius[a])
        .fold(0.0, f64::max);
    let mut s = String::new();
    let _ = writeln!(
        s,
        "LAMMPS data file from granlift {} (scene {}, step {})\n",
        env!("CARGO_PKG_VERSION"),
        scene.name,
        st.step
    );
    let _ = writeln!(s, "{n} atoms\n3 atom types\n");
    let _ = writeln!(
        s,
        "0 {:e} xlo xhi\n{:e} {:e} ylo yhi\n0 {:e} zlo zhi\n",
        model.lx,
        -0.001,
        (2.0 * top).max(0.5),
        model.lz
    );
    let _ = writeln!(s, "Atoms # sphere\n");
    let mut order: Vec<usize> = (0..st.n()).collect();
    order.sort_by_key(|&a| st.id[a]);
    let intr = model.intruder_species.map(|i| i as u8);
    for &a in &order {
        let tag = tags.tag(st.id[a]);
        let sp = &model.species[st.species[a] as usize];
        let ty = if Some(st.species[a]) == intr { 3 } else { 1 };
        let x = wrap_point(st.kin[a].x, model.lx, model.lz);
        let _ = writeln!(
            s,
            "{tag} {ty} {:e} {:e} {:e} {:e} {:e}",
            sp.diameter, sp.density, x.x, x.y, x.z
        );
    }
    for g in 0..st.glued.len() {
        let tag = tags.tag(st.glued.id[g]);
        let sp = &model.species[st.glued.species[g] as usize];
        let x = st.glued.x[g];
        let _ = writeln!(
            s,
            "{tag} 2 {:e} {:e} {:e} {:e} {:e}",
            sp.diameter, sp.density, x.x, x.y, x.z
        );
    }
    let _ = writeln!(s, "\nVelocities\n");
    for &a in &order {
        let tag = tags.tag(st.id[a]);
        let (v, w) = (st.kin[a].v, st.kin[a].w);
        let _ = writeln!(
            s,
            "{tag} {:e} {:e} {:e} {:e} {:e} {:e}",
            v.x, v.y, v.z, w.x, w.y, w.z
        );
    }
    for g in 0..st.glued.len() {
        let _ = writeln!(s, "{} 0 0 0 0 0 0", tags.tag(st.glued.id[g]));
    }
    s
}
