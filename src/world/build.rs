//! Building the World of a scene: walls, the rough base, glued spheres, the intruder, the bed
//! packing and explicit particles. All random choices come from one PCG stream seeded by
//! the scene seed, in a fixed order, so the same scene gives the same World.
//!
//! Ids: mobile particles get 0..n_mobile (bed, then explicit particles, then the intruders),
//! glued spheres get `GLUED_ID_BASE + k`, so that adding an intruder to a bed does not
//! renumber the base.

use super::base::random_discs;
use super::components::*;
use super::packing::{Lattice, Obstacle, jittered_lattice};
use crate::scene::resolve::{Model, species_index};
use crate::scene::schema::Scene;
use glam::DVec3;
use hecs::World;
use rand::{Rng, SeedableRng};

/// First id of the glued spheres.
pub const GLUED_ID_BASE: u32 = 1 << 30;

/// A scene that validated but cannot be built (e.g. a base coverage that random addition
/// cannot reach).
#[derive(Debug, thiserror::Error)]
#[error("{0}")]
pub struct BuildError(pub String);

fn v3(t: (f64, f64, f64)) -> DVec3 {
    DVec3::new(t.0, t.1, t.2)
}

/// Build the World of a scene.
pub fn build_world(scene: &Scene, model: &Model) -> Result<World, BuildError> {
    let mut world = World::new();
    let mut rng = rand_pcg::Pcg64::seed_from_u64(scene.seed);
    let sp = &model.species;
    for w in &model.walls {
        world.spawn((Plane { y: w.y, up: w.up },));
    }
    // rough base
    let mut glued: Vec<(u8, DVec3)> = Vec::new();
    let mut base_top = model
        .walls
        .iter()
        .filter(|w| w.up)
        .map(|w| w.y)
        .fold(f64::NEG_INFINITY, f64::max);
    if let Some(b) = &scene.base {
        let s = species_index(scene, &b.species)
            .ok_or_else(|| BuildError(format!("unknown base species {}", b.species)))?;
        let r = sp[s].radius;
        let n =
            (b.coverage * model.lx * model.lz / (std::f64::consts::PI * r * r)).round() as usize;
        let discs = random_discs(&mut rng, n, r, model.lx, model.lz).ok_or_else(|| {
            BuildError(format!(
                "could not place {n} base spheres of diameter {} m at coverage {} by random sequential addition; use a coverage ≤ 0.5",
                sp[s].diameter, b.coverage
            ))
        })?;
        for (x, z) in discs {
            glued.push((s as u8, DVec3::new(x, b.plate_y + r, z)));
        }
        base_top = base_top.max(b.plate_y + 2.0 * r);
    }
    for g in &scene.glued {
        let s = species_index(scene, &g.species)
            .ok_or_else(|| BuildError(format!("unknown species {}", g.species)))?;
        glued.push((s as u8, v3(g.position)));
    }
    if !base_top.is_finite() {
        base_top = 0.0;
    }
    // mobile particles
    let mut next_id: u32 = 0;
    let mut obstacles = Vec::new();
    // the intruder, or the intruders of a lattice (`intruder_lattice.rs`)
    let intruders: Vec<(DVec3, &crate::scene::schema::Intruder)> = scene
        .intruder
        .as_ref()
        .map(|i| {
            crate::scene::intruder_lattice::centres(i, model.lx, model.lz)
                .into_iter()
                .map(|c| (crate::state::wrap_point(c, model.lx, model.lz), i))
                .collect()
        })
        .unwrap_or_default();
    for (c, i) in &intruders {
        obstacles.push(Obstacle {
            centre: *c,
            radius: 0.5 * i.diameter,
        });
    }
    for p in &scene.particles {
        let s = species_index(scene, &p.species)
            .ok_or_else(|| BuildError(format!("unknown species {}", p.species)))?;
        obstacles.push(Obstacle {
            centre: v3(p.position),
            radius: sp[s].radius,
        });
    }
    if let Some(bed) = &scene.bed {
        let s = species_index(scene, &bed.species)
            .ok_or_else(|| BuildError(format!("unknown bed species {}", bed.species)))?;
        let d = sp[s].diameter;
        let lat = Lattice {
            count: bed.count,
            diameter: d,
            spacing_d: bed.packing.spacing_d,
            jitter_d: bed.packing.jitter_d,
            y_first: base_top + bed.packing.gap.unwrap_or(d) + 0.5 * d,
            lx: model.lx,
            lz: model.lz,
        };
        let sites = jittered_lattice(&mut rng, &lat, &obstacles);
        if sites.len() < bed.count {
            return Err(BuildError(format!(
                "the packing placed only {} of {} bed particles",
                sites.len(),
                bed.count
            )));
        }
        let u = bed.packing.speed;
        for x in sites {
            let v = if u > 0.0 {
                DVec3::new(
                    rng.random_range(-u..=u),
                    rng.random_range(-u..=u),
                    rng.random_range(-u..=u),
                )
            } else {
                DVec3::ZERO
            };
            world.spawn((
                ParticleId(next_id),
                SpeciesId(s as u8),
                Position(x),
                Velocity(v),
                AngularVelocity(DVec3::ZERO),
                Force(DVec3::ZERO),
                Radius(sp[s].radius),
                Mass(sp[s].mass),
                Bed,
            ));
            next_id += 1;
        }
    }
    for p in &scene.particles {
        let s = species_index(scene, &p.species).unwrap_or(0);
        world.spawn((
            ParticleId(next_id),
            SpeciesId(s as u8),
            Position(v3(p.position)),
            Velocity(v3(p.velocity)),
            AngularVelocity(v3(p.omega)),
            Force(DVec3::ZERO),
            Radius(sp[s].radius),
            Mass(sp[s].mass),
        ));
        next_id += 1;
    }
    for (c, i) in intruders {
        let s = model.intruder_species.unwrap_or(0);
        world.spawn((
            ParticleId(next_id),
            SpeciesId(s as u8),
            Position(c),
            Velocity(DVec3::ZERO),
            AngularVelocity(DVec3::ZERO),
            Force(DVec3::ZERO),
            Radius(sp[s].radius),
            Mass(sp[s].mass),
            Intruder,
            Tether {
                k_s: i.k_s,
                y0: i.y0,
                k_z: i.k_z.unwrap_or(0.0),
                z0: c.z,
            },
        ));
        next_id += 1;
    }
    for (k, (s, x)) in glued.into_iter().enumerate() {
        world.spawn((
            ParticleId(GLUED_ID_BASE + k as u32),
            SpeciesId(s),
            Position(x),
            Radius(sp[s as usize].radius),
            Mass(sp[s as usize].mass),
            Glued,
        ));
    }
    Ok(world)
}
