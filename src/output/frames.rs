//! Particle frames for the tools users have:
//!
//! - VTK for ParaView: one `frames/frame_<step>.vtu` (UnstructuredGrid of vertex cells, ASCII)
//!   per frame with point data `id` (1-based, [`crate::output::tags`]), `type` (1 bed,
//!   2 glued, 3 intruder, 4 other), `radius` [m], `velocity` [m/s], `omega` [rad/s],
//!   `force` [N], plus `frames.pvd`, the time series that
//!   ParaView opens (Glyph filter, scale by `radius`, sphere source of radius 1).
//! - A LAMMPS-style text dump `dump.lammpstrj` that OVITO opens:
//!   `ITEM: TIMESTEP`, `ITEM: NUMBER OF ATOMS`, `ITEM: BOX BOUNDS pp ff pp`,
//!   `ITEM: ATOMS id type x y z ix iy iz vx vy vz fx fy fz omegax omegay omegaz radius`
//!   (ids 1-based; ix iy iz the periodic image counts, so that OVITO's *Unwrap trajectories*
//!   and LAMMPS' `read_dump ... box no replace yes` recover the unwrapped centres
//!   x + ix l_x, z + iz l_z; force [N] is the total force of the last evaluation).
//!
//! Glued spheres (zero velocity, force and image) and the intruder are included. Positions are
//! wrapped into the periodic box.
//! Both are read from the World (after `Sim::sync_world`), as an output system should.

use crate::sim::Sim;
use crate::world::components::*;
use glam::DVec3;
use std::io::Write;
use std::path::Path;

/// One particle of a frame.
struct Row {
    /// 1-based tag.
    id: u64,
    ty: u8,
    r: f64,
    x: DVec3,
    v: DVec3,
    w: DVec3,
    f: DVec3,
    image: [i32; 3],
}

fn rows(sim: &Sim) -> Vec<Row> {
    let w = &sim.world;
    let tags = crate::output::tags::Tags::of(&sim.state);
    let (lx, lz) = (sim.model.lx, sim.model.lz);
    let st = &sim.state;
    let mut out: Vec<Row> = Vec::new();
    for (id, x, v, om, f, r, bed, intr) in w
        .query::<(
            &ParticleId,
            &Position,
            &Velocity,
            &AngularVelocity,
            &Force,
            &Radius,
            Option<&Bed>,
            Option<&Intruder>,
        )>()
        .iter()
    {
        let slot = st.slot_of_id[id.0 as usize] as usize;
        out.push(Row {
            id: tags.tag(id.0),
            image: st.image_of(slot, lx, lz),
            ty: type_code(bed.is_some(), false, intr.is_some()),
            r: r.0,
            x: x.0,
            v: v.0,
            w: om.0,
            f: f.0,
        });
    }
    for (id, x, r, _) in w
        .query::<(&ParticleId, &Position, &Radius, &Glued)>()
        .iter()
    {
        out.push(Row {
            id: tags.tag(id.0),
            image: [0; 3],
            ty: 2,
            r: r.0,
            x: x.0,
            v: DVec3::ZERO,
            w: DVec3::ZERO,
            f: DVec3::ZERO,
        });
    }
    out.sort_by_key(|r| r.id);
    out
}

/// Bounds of the frame's y extent (for the dump's non-periodic direction) [m].
fn y_bounds(rows: &[Row]) -> (f64, f64) {
    let lo = rows.iter().map(|r| r.x.y - r.r).fold(0.0f64, f64::min);
    let hi = rows.iter().map(|r| r.x.y + r.r).fold(lo + 1e-3, f64::max);
    (lo, hi)
}

/// Write `frames/frame_<step>.vtu` and refresh `frames.pvd` (listing the frames up to this
/// step, so a resumed run that rewrites later frames keeps the series consistent).
pub fn write_vtu(dir: &Path, sim: &Sim, frame_steps: &[u64]) -> std::io::Result<()> {
    let rows = rows(sim);
    let fdir = dir.join("frames");
    std::fs::create_dir_all(&fdir)?;
    let n = rows.len();
    let mut s = String::with_capacity(n * 200 + 2000);
    s += "<?xml version=\"1.0\"?>\n<VTKFile type=\"UnstructuredGrid\" version=\"0.1\" byte_order=\"LittleEndian\">\n<UnstructuredGrid>\n";
    s += &format!(
        "<Piece NumberOfPoints=\"{n}\" NumberOfCells=\"{n}\">\n<PointData Scalars=\"radius\" Vectors=\"velocity\">\n"
    );
    let scalar = |s: &mut String, name: &str, ty: &str, vals: &mut dyn Iterator<Item = String>| {
        *s += &format!("<DataArray type=\"{ty}\" Name=\"{name}\" format=\"ascii\">\n");
        for v in vals {
            *s += &v;
            s.push('\n');
        }
        *s += "</DataArray>\n";
    };
    let vector = |s: &mut String, name: &str, vals: &mut dyn Iterator<Item = DVec3>| {
        *s += &format!(
            "<DataArray type=\"Float64\" Name=\"{name}\" NumberOfComponents=\"3\" format=\"ascii\">\n"
        );
        for v in vals {
            *s += &format!("{:e} {:e} {:e}\n", v.x, v.y, v.z);
        }
        *s += "</DataArray>\n";
    };
    scalar(
        &mut s,
        "id",
        "Int64",
        &mut rows.iter().map(|r| r.id.to_string()),
    );
    scalar(
        &mut s,
        "type",
        "Int32",
        &mut rows.iter().map(|r| r.ty.to_string()),
    );
    scalar(
        &mut s,
        "radius",
        "Float64",
        &mut rows.iter().map(|r| format!("{:e}", r.r)),
    );
    vector(&mut s, "velocity", &mut rows.iter().map(|r| r.v));
    vector(&mut s, "omega", &mut rows.iter().map(|r| r.w));
    vector(&mut s, "force", &mut rows.iter().map(|r| r.f));
    s += "</PointData>\n<Points>\n";
    vector(&mut s, "Points", &mut rows.iter().map(|r| r.x));
    s += "</Points>\n<Cells>\n";
    scalar(
        &mut s,
        "connectivity",
        "Int64",
        &mut (0..n).map(|k| k.to_string()),
    );
    scalar(
        &mut s,
        "offsets",
        "Int64",
        &mut (1..=n).map(|k| k.to_string()),
    );
    scalar(
        &mut s,
        "types",
        "UInt8",
        &mut (0..n).map(|_| "1".to_string()),
    );
    s += "</Cells>\n</Piece>\n</UnstructuredGrid>\n</VTKFile>\n";
    let step = sim.state.step;
    crate::output::atomic::write_atomic(&fdir.join(format!("frame_{step:09}.vtu")), s.as_bytes())?;
    let mut pvd = String::from(
        "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n",
    );
    for &k in frame_steps.iter().filter(|&&k| k <= step) {
        pvd += &format!(
            "<DataSet timestep=\"{:e}\" part=\"0\" file=\"frames/frame_{k:09}.vtu\"/>\n",
            k as f64 * sim.model.dt
        );
    }
    pvd += "</Collection>\n</VTKFile>\n";
    crate::output::atomic::write_atomic(&dir.join("frames.pvd"), pvd.as_bytes())
}

/// Append one frame to a LAMMPS text dump.
pub fn append_dump(out: &mut impl Write, sim: &Sim) -> std::io::Result<()> {
    let rows = rows(sim);
    let (ylo, yhi) = y_bounds(&rows);
    let mut s = String::with_capacity(rows.len() * 120 + 200);
    s += &format!(
        "ITEM: TIMESTEP\n{}\nITEM: NUMBER OF ATOMS\n{}\n",
        sim.state.step,
        rows.len()
    );
    s += &format!(
        "ITEM: BOX BOUNDS pp ff pp\n0 {:e}\n{:e} {:e}\n0 {:e}\n",
        sim.model.lx, ylo, yhi, sim.model.lz
    );
    s += "ITEM: ATOMS id type x y z ix iy iz vx vy vz fx fy fz omegax omegay omegaz radius\n";
    for r in &rows {
        let [ix, iy, iz] = r.image;
        s += &format!(
            "{} {} {:e} {:e} {:e} {ix} {iy} {iz} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e} {:e}\n",
            r.id,
            r.ty,
            r.x.x,
            r.x.y,
            r.x.z,
            r.v.x,
            r.v.y,
            r.v.z,
            r.f.x,
            r.f.y,
            r.f.z,
            r.w.x,
            r.w.y,
            r.w.z,
            r.r
        );
    }
    out.write_all(s.as_bytes())
}
