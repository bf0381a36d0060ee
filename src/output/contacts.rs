//! The contact network at a cadence (`output.contacts: Contacts(every: N)`), in the layout of
//! LAMMPS `dump local`, so that scripts that read `compute pair/local` dumps read it:
//!
//! ```text
//! ITEM: TIMESTEP
//! <step>
//! ITEM: NUMBER OF ENTRIES
//! <contacts>
//! ITEM: BOX BOUNDS pp ff pp
//! 0 <l_x>
//! <ylo> <yhi>
//! 0 <l_z>
//! ITEM: ENTRIES id1 id2 kind2 cx cy cz bx by bz fnx fny fnz ftx fty ftz overlap sliding
//! ...one line per contact
//! ```
//!
//! Columns (SI units; [`COLUMNS`] is the list written to `contacts_columns.txt` beside it):
//! `id1` the mobile particle's tag (1-based, [`crate::output::tags`]); `id2` the partner's tag,
//! or for a wall its 1-based index in `walls` (the plate of a rough base included);
//! `kind2` 1 mobile, 2 glued, 3 wall; `c` the contact point, x_1 − (R_1 − δ/2) n, wrapped
//! into the box [m]; `b` the branch vector x_1 − x_2 (periodic image applied; for a wall
//! from the plane's foot point to x_1) [m]; `fn` and `ft` the normal and tangential force
//! on particle 1 [N] (the force on 2 is the opposite); `overlap` δ = R_1 + R_2 − |b| (wall:
//! R_1 − |b|) [m]; `sliding` 1 when |F_t| is at the Coulomb cap μ|F_n| (to a relative 1e-9:
//! the kernel scales a capped F_t to exactly μ|F_n|, which splitting F along n recovers to
//! rounding), else 0. Entries are sorted by (id1, kind2, id2).
//!
//! The forces are the engine's own: the records of the step's diagnostic force evaluation
//! ([`crate::systems::contact_pass::forces::ContactRecord`]), i.e. the contact kernels' outputs
//! for this very state, not a re-evaluation. So the step of a contact frame is evaluated with
//! diagnostics (which changes no result), and `run` counts it as observed.

use crate::output::tags::Tags;
use crate::sim::Sim;
use crate::state::wrap_point;
use crate::systems::contact_pass::forces::PartnerKind;
use glam::DVec3;

/// Relative tolerance of the sliding flag (see the module doc).
const SLIDE_TOL: f64 = 1e-9;

/// Column names and meanings.
pub const COLUMNS: [(&str, &str); 17] = [
    ("id1", "tag (1-based id) of the mobile particle 1"),
    (
        "id2",
        "tag of the partner 2; for a wall its 1-based index in the scene's walls (the plate first)",
    ),
    ("kind2", "partner kind: 1 mobile, 2 glued, 3 wall"),
    ("cx", "contact point x_1 - (R_1 - overlap/2) n, x [m]"),
    ("cy", "contact point y [m]"),
    ("cz", "contact point z [m]"),
    (
        "bx",
        "branch vector x_1 - x_2 (periodic image; wall: from the plane to x_1), x [m]",
    ),
    ("by", "branch vector y [m]"),
    ("bz", "branch vector z [m]"),
    ("fnx", "normal force on 1, x [N]"),
    ("fny", "normal force on 1, y [N]"),
    ("fnz", "normal force on 1, z [N]"),
    ("ftx", "tangential force on 1, x [N]"),
    ("fty", "tangential force on 1, y [N]"),
    ("ftz", "tangential force on 1, z [N]"),
    ("overlap", "overlap delta [m]"),
    (
        "sliding",
        "1 when |F_t| is at the Coulomb cap mu |F_n|, else 0",
    ),
];

/// One contact of a frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Entry {
    pub id1: u64,
    pub id2: u64,
    /// 1 mobile, 2 glued, 3 wall.
    pub kind2: u8,
    pub point: DVec3,
    pub branch: DVec3,
    pub f_n: DVec3,
    pub f_t: DVec3,
    pub overlap: f64,
    pub sliding: bool,
}

/// The contacts of the last force evaluation, which must have been diagnostic
/// (`sim.forces.diag_valid`), with the state as it was evaluated.
pub fn entries(sim: &Sim) -> Vec<Entry> {
    let (st, m) = (&sim.state, &sim.model);
    let tags = Tags::of(st);
    let friction = m.law.history();
    let ns = m.ns();
    let mut out: Vec<Entry> = sim
        .forces
        .records()
        .map(|r| {
            let a = r.a as usize;
            let (sa, ra) = (st.species[a] as usize, st.radius[a]);
            let (id2, kind2, rb, pp) = match r.kind {
                PartnerKind::Mobile => {
                    let b = r.b as usize;
                    (
                        tags.tag(st.id[b]),
                        1,
                        Some(st.radius[b]),
                        &m.pair[sa * ns + st.species[b] as usize],
                    )
                }
                PartnerKind::Glued => {
                    let g = r.b as usize;
                    (
                        tags.tag(st.glued.id[g]),
                        2,
                        Some(st.glued.radius[g]),
                        &m.pair_glued[sa * ns + st.glued.species[g] as usize],
                    )
                }
                PartnerKind::Wall => (u64::from(r.b) + 1, 3, None, &m.wall_params[sa]),
            };
            let dist = r.r.length();
            let n = r.r / dist;
            let overlap = ra + rb.unwrap_or(0.0) - dist;
            let f_n = n * r.f.dot(n);
            let f_t = r.f - f_n;
            let (ft, fcap) = (f_t.length(), pp.mu * f_n.length());
            let xa = wrap_point(st.kin[a].x, m.lx, m.lz);
            Entry {
                id1: tags.tag(st.id[a]),
                id2,
                kind2,
                point: wrap_point(xa - n * (ra - 0.5 * overlap), m.lx, m.lz),
                branch: r.r,
                f_n,
                f_t,
                overlap,
                sliding: friction && ft > 0.0 && ft >= fcap * (1.0 - SLIDE_TOL),
            }
        })
        .collect();
    out.sort_by_key(|e| (e.id1, e.kind2, e.id2));
    out
}

/// The y extent of the particles for the box bounds [m] (as the particle dump's).
fn y_bounds(sim: &Sim) -> (f64, f64) {
    let st = &sim.state;
    let ys = (0..st.n())
        .map(|a| (st.kin[a].x.y, st.radius[a]))
        .chain((0..st.glued.len()).map(|g| (st.glued.x[g].y, st.glued.radius[g])));
    let (mut lo, mut hi) = (0.0f64, f64::NEG_INFINITY);
    for (y, r) in ys {
        lo = lo.min(y - r);
        hi = hi.max(y + r);
    }
    (lo, hi.max(lo + 1e-3))
}

/// One frame of the dump, as text.
pub fn frame(sim: &Sim) -> String {
    let e = entries(sim);
    let (ylo, yhi) = y_bounds(sim);
    let mut s = String::with_capacity(e.len() * 260 + 300);
    s += &format!(
        "ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ENTRIES\n{}\nITEM: BOX BOUNDS pp ff pp\n0 {:e}\n{ylo:e} {yhi:e}\n0 {:e}\nITEM: ENTRIES",
        sim.state.step,
        e.len(),
        sim.model.lx,
        sim.model.lz
    );
    for (name, _) in COLUMNS {
        s.push(' ');
        s += name;
    }
    s.push('\n');
    for c in &e {
        let v = [c.point, c.branch, c.f_n, c.f_t];
        s += &format!("{} {} {}", c.id1, c.id2, c.kind2);
        for p in v {
            s += &format!(" {:e} {:e} {:e}", p.x, p.y, p.z);
        }
        s += &format!(" {:e} {}\n", c.overlap, u8::from(c.sliding));
    }
    s
}

/// `contacts_columns.txt`: the scene, the cadence and what each column means (the dump
/// itself keeps LAMMPS' layout, which has no place for comments).
pub fn columns_text(sim: &Sim, every: u64) -> String {
    let mut s = format!(
        "# contacts.dump of scene {} (granlift {}): LAMMPS dump local layout, one frame every {every} steps (dt = {:e} s), SI units\n# ids are 1-based tags: mobile particles 1..n in id order, then the glued spheres\n",
        sim.scene.name,
        env!("CARGO_PKG_VERSION"),
        sim.model.dt
    );
    for (k, (name, what)) in COLUMNS.iter().enumerate() {
        s += &format!("{} {name}: {what}\n", k + 1);
    }
    s
}
