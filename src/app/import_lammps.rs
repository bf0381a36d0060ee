//! `granlift import-lammps DATA --template SCENE --out SCENE_OUT [--type 1=bed --type 2=base:glued]`:
//! a scene whose particles are those of a LAMMPS data file ([`crate::app::lammps_data`]).
//!
//! The written scene is the template with its particle sources (`bed`, `base`, `particles`,
//! `glued`) replaced by the file's atoms: each atom type maps to a species of the template,
//! mobile (`particles`, with the file's velocities and angular velocities) or glued (`glued`,
//! velocities ignored); both lists in atom-id order, so that the run's 1-based tags
//! ([`crate::output::tags`]) are the file's ids when they are 1..n_mobile then the glued
//! atoms (as `export-lammps` writes them). Everything else (contact law, time, outputs,
//! probes, an intruder) is the template's. The box: l_x = xhi − xlo, l_z = zhi − zlo
//! (periodic), x and z shifted by xlo, zlo and wrapped into [0, l); y is kept (granlift's
//! plate is y = `plate_y`, LAMMPS' `wall/gran ... yplane` in `benches/lammps/chute25.in`).
//! A template `base` (the rough base) is replaced by its plate, `Wall(y: plate_y, facing:
//! Up)`, the glued atoms being the base. Image flags are not kept: the imported run counts
//! its own images from zero.
//!
//! Every atom's diameter and density are checked against its species to a relative 1e-9:
//! LAMMPS stores a sphere's mass and radius, and `write_data` writes the density back as
//! m / (π d³/6), which rounds in the last digits; a real mismatch (another species, mm for
//! m) is far larger. The written scene is validated as `granlift run` would before it is
//! written (atomically); an existing file is kept unless `force`.

use crate::app::lammps_data::{self, DataFile};
use crate::output::atomic::write_atomic;
use crate::scene::schema::{Facing, Glued, Particle, Scene, Wall};
use crate::state::wrap_coord;
use std::path::Path;

/// Relative tolerance of the diameter and density checks (see the module doc).
const REL_TOL: f64 = 1e-9;

/// What an atom type becomes.
#[derive(Debug, Clone, PartialEq)]
pub struct TypeMap {
    pub ty: u32,
    pub species: String,
    pub glued: bool,
}

/// Parse `T=SPECIES` or `T=SPECIES:glued`.
pub fn parse_type_map(s: &str) -> Result<TypeMap, String> {
    let bad = || {
        format!(
            "--type `{s}`: expected TYPE=SPECIES or TYPE=SPECIES:glued (e.g. `1=bed`, `2=base:glued`)"
        )
    };
    let (t, rest) = s.split_once('=').ok_or_else(bad)?;
    let ty: u32 = t.trim().parse().ok().filter(|&t| t >= 1).ok_or_else(bad)?;
    let (species, glued) = match rest.split_once(':') {
        None => (rest, false),
        Some((sp, "glued")) => (sp, true),
        Some((_, flag)) => {
            return Err(format!(
                "--type `{s}`: unknown flag `{flag}` (the only flag is `glued`)"
            ));
        }
    };
    if species.trim().is_empty() {
        return Err(bad());
    }
    Ok(TypeMap {
        ty,
        species: species.trim().to_string(),
        glued,
    })
}

/// The scene of `data` on `template` (not yet validated).
pub fn scene_of(
    data: &DataFile,
    file: &str,
    template: &Scene,
    types: &[TypeMap],
) -> Result<Scene, String> {
    for (i, m) in types.iter().enumerate() {
        if types[..i].iter().any(|o| o.ty == m.ty) {
            return Err(format!("--type {} is given twice", m.ty));
        }
        if m.ty > data.atom_types {
            return Err(format!(
                "--type {}: {file} has {} atom types",
                m.ty, data.atom_types
            ));
        }
        if !template.species.iter().any(|s| s.name == m.species) {
            return Err(format!(
                "--type {}={}: the template has no species `{}` (it has: {})",
                m.ty,
                m.species,
                m.species,
                species_list(template)
            ));
        }
    }
    let mut s = template.clone();
    let [(xlo, xhi), _, (zlo, zhi)] = data.bounds;
    let (lx, lz) = (xhi - xlo, zhi - zlo);
    s.domain.lx = lx;
    s.domain.lz = lz;
    s.bed = None;
    if let Some(b) = s.base.take()
        && !s
            .walls
            .iter()
            .any(|w| w.y == b.plate_y && w.facing == Facing::Up)
    {
        s.walls.push(Wall {
            y: b.plate_y,
            facing: Facing::Up,
        });
    }
    s.particles.clear();
    s.glued.clear();
    // checked in the file's order (the first bad line is reported), built in id order
    for a in &data.atoms {
        check_atom(a, file, template, types)?;
    }
    let mut atoms: Vec<&lammps_data::Atom> = data.atoms.iter().collect();
    atoms.sort_by_key(|a| a.id);
    for a in atoms {
        let m = check_atom(a, file, template, types)?;
        let x = (
            wrap_coord(a.x[0] - xlo, lx),
            a.x[1],
            wrap_coord(a.x[2] - zlo, lz),
        );
        if m.glued {
            s.glued.push(Glued {
                species: m.species.clone(),
                position: x,
            });
        } else {
            s.particles.push(Particle {
                species: m.species.clone(),
                position: x,
                velocity: (a.v[0], a.v[1], a.v[2]),
                omega: (a.w[0], a.w[1], a.w[2]),
            });
        }
    }
    Ok(s)
}

/// The mapping of atom `a`, its diameter and density checked against the species.
fn check_atom<'a>(
    a: &lammps_data::Atom,
    file: &str,
    template: &Scene,
    types: &'a [TypeMap],
) -> Result<&'a TypeMap, String> {
    let m = types.iter().find(|m| m.ty == a.ty).ok_or_else(|| {
        format!(
            "{file}:{}: atom {} has type {}, which no --type maps to a species; give --type {}=SPECIES[:glued] (the template's species: {})",
            a.line,
            a.id,
            a.ty,
            a.ty,
            species_list(template)
        )
    })?;
    let sp = template
        .species
        .iter()
        .find(|s| s.name == m.species)
        .ok_or_else(|| format!("no species {}", m.species))?;
    for (what, unit, got, want) in [
        ("diameter", "m", a.diameter, sp.diameter),
        ("density", "kg/m³", a.density, sp.density),
    ] {
        if (got - want).abs() > REL_TOL * want.abs() {
            return Err(format!(
                "{file}:{}: atom {} (type {} → species `{}`) has {what} {got} {unit}, the species has {want} {unit}",
                a.line, a.id, a.ty, sp.name
            ));
        }
    }
    Ok(m)
}

fn species_list(s: &Scene) -> String {
    s.species
        .iter()
        .map(|s| s.name.as_str())
        .collect::<Vec<_>>()
        .join(", ")
}

/// Carry out the command: read, map, validate, write. Returns a one-line report.
pub fn import(
    data_path: &Path,
    template_path: &Path,
    out: &Path,
    types: &[TypeMap],
    force: bool,
) -> Result<String, String> {
    if out.exists() && !force {
        return Err(format!(
            "{} exists; give --force to replace it",
            out.display()
        ));
    }
    let (template, _, _) = crate::scene::load(template_path)
        .map_err(|e| format!("the template {}: {}", template_path.display(), e.message))?;
    let file = data_path.display().to_string();
    let data = lammps_data::read(data_path)?;
    let scene = scene_of(&data, &file, &template, types)?;
    let text = format!(
        "// imported by granlift import-lammps from {file} ({}) on the template {}\n{}\n",
        data.title,
        template_path.display(),
        crate::scene::to_ron(&scene)
    );
    crate::scene::load_text(out, text.clone()).map_err(|e| {
        format!(
            "the imported scene does not validate: {}{}",
            e.message,
            e.help.map(|h| format!(" ({h})")).unwrap_or_default()
        )
    })?;
    write_atomic(out, text.as_bytes()).map_err(|e| format!("writing {}: {e}", out.display()))?;
    Ok(format!(
        "{}: {} mobile and {} glued particles{} from {file}",
        out.display(),
        scene.particles.len(),
        scene.glued.len(),
        if data.has_velocities {
            " with velocities"
        } else {
            " (no Velocities section: at rest)"
        }
    ))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn type_maps_parse_and_bad_ones_are_explained() {
        assert_eq!(
            parse_type_map("2=base:glued").unwrap(),
            TypeMap {
                ty: 2,
                species: "base".into(),
                glued: true
            }
        );
        assert!(!parse_type_map("1=bed").unwrap().glued);
        for bad in ["1", "0=bed", "x=bed", "1=", "1=bed:frozen"] {
            assert!(parse_type_map(bad).is_err(), "{bad}");
        }
    }
}
