//! From a validated [`Scene`] to the numbers the engine runs on: the species table, the
//! per pair-type contact parameters (mixing), gravity, time stepping.
//!
//! This is the one place where scene options become kernel parameters; the kernel itself
//! ([`crate::contact::kernel`]) only sees [`PairParams`].

use super::schema::*;
pub use crate::contact::damping_restitution::beta_of_restitution;
pub use crate::contact::law_spec::LawSpec;
use crate::contact::params::PairParams;
pub use crate::contact::registry::{DampingKind, NormalKind, RollingKind, TangentialKind};
use glam::DVec3;
use std::f64::consts::PI;

/// Derived properties of one species.
#[derive(Debug, Clone, PartialEq)]
pub struct SpeciesProps {
    pub name: String,
    pub diameter: f64,
    pub radius: f64,
    pub density: f64,
    /// m = ρ π d³/6 [kg].
    pub mass: f64,
    pub inv_mass: f64,
    /// 1/I with I = 2/5 m r² [1/(kg m²)].
    pub inv_inertia: f64,
}

impl SpeciesProps {
    pub fn new(name: &str, diameter: f64, density: f64) -> Self {
        let radius = 0.5 * diameter;
        let mass = density * PI * diameter.powi(3) / 6.0;
        SpeciesProps {
            name: name.to_string(),
            diameter,
            radius,
            density,
            mass,
            inv_mass: 1.0 / mass,
            inv_inertia: 1.0 / (0.4 * mass * radius * radius),
        }
    }
}

/// A flat wall y = `y`; particles live above it if `up`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct WallSpec {
    pub y: f64,
    pub up: bool,
}

/// Everything the engine needs, in numbers.
#[derive(Debug, Clone)]
pub struct Model {
    pub species: Vec<SpeciesProps>,
    pub bed_species: Option<usize>,
    pub intruder_species: Option<usize>,
    pub law: LawSpec,
    /// Mobile–mobile pair parameters, index `a * ns + b`.
    pub pair: Vec<PairParams>,
    /// Mobile (a) against glued (b), index `a * ns + b`: m* = m_a.
    pub pair_glued: Vec<PairParams>,
    /// Mobile species against a flat wall: R* = R_a, m* = m_a.
    pub wall_params: Vec<PairParams>,
    pub walls: Vec<WallSpec>,
    pub lx: f64,
    pub lz: f64,
    /// Gravity after settling [m/s²].
    pub gravity: DVec3,
    /// Gravity during settling [m/s²].
    pub gravity_settle: DVec3,
    /// Number of settling steps.
    pub settle_steps: u64,
    pub dt: f64,
    /// Total steps of the run (settling included).
    pub total_steps: u64,
    /// Verlet skin [m].
    pub skin: f64,
    pub rebuild: Rebuild,
    pub block: usize,
    /// Reference diameter d_p: the bed species, else the smallest mobile species [m].
    pub d_ref: f64,
    /// ρ_p of the reference species [kg/m³].
    pub rho_ref: f64,
    /// Per species: mass [kg], 1/m, 1/I (dense, for the hot loops).
    pub sp_mass: Vec<f64>,
    /// Radius per species [m] (every particle has its species' radius).
    pub sp_radius: Vec<f64>,
    pub sp_inv_mass: Vec<f64>,
    pub sp_inv_inertia: Vec<f64>,
}

impl Model {
    pub fn ns(&self) -> usize {
        self.species.len()
    }
    /// Gravity at step `step`.
    pub fn gravity_at(&self, step: u64) -> DVec3 {
        if step < self.settle_steps {
            self.gravity_settle
        } else {
            self.gravity
        }
    }
}

/// Gravity vector in the chute frame for inclination θ.
pub fn gravity_vector(g: f64, theta_deg: f64) -> DVec3 {
    let t = theta_deg.to_radians();
    DVec3::new(g * t.sin(), -g * t.cos(), 0.0)
}

/// The species list of a scene, with the intruder appended as species "intruder".
pub fn species_table(scene: &Scene) -> (Vec<SpeciesProps>, Option<usize>) {
    let mut v: Vec<SpeciesProps> = scene
        .species
        .iter()
        .map(|s| SpeciesProps::new(&s.name, s.diameter, s.density))
        .collect();
    let intr = scene.intruder.as_ref().map(|i| {
        v.push(SpeciesProps::new("intruder", i.diameter, i.density));
        v.len() - 1
    });
    (v, intr)
}

/// Index of a species by name.
pub fn species_index(scene: &Scene, name: &str) -> Option<usize> {
    scene.species.iter().position(|s| s.name == name)
}

/// Contact parameters for a pair with effective radius `rstar` and mass `mstar`: each slot's
/// model mixes its own (`contact::registry`).
pub fn pair_params(c: &Contact, rstar: f64, mstar: f64) -> PairParams {
    let mut p = PairParams {
        inv_4rstar: if rstar.is_finite() {
            1.0 / (4.0 * rstar)
        } else {
            0.0
        },
        fn_min: if c.limit_force {
            0.0
        } else {
            f64::NEG_INFINITY
        },
        roll: c
            .rolling
            .as_ref()
            .map(|r| r.mix(rstar, mstar))
            .unwrap_or_default(),
        ..PairParams::default()
    };
    c.normal.mix(&mut p, rstar, mstar);
    c.damping.mix(&c.normal, &mut p, rstar, mstar);
    c.tangential.mix(&mut p, rstar, mstar);
    p
}

/// The kernel choice of a contact block.
pub fn law_spec(c: &Contact, integrator: Integrator) -> LawSpec {
    LawSpec {
        normal: c.normal.kind(),
        damping: c.damping.kind(),
        tangential: c.tangential.kind(),
        sync: integrator == Integrator::Synchronized,
        rolling: c.rolling.as_ref().map(|r| r.kind()).unwrap_or_default(),
    }
}

/// The reference diameter d_p of a scene: the bed species, else the smallest species.
pub fn reference_species(scene: &Scene, species: &[SpeciesProps]) -> usize {
    if let Some(b) = scene
        .bed
        .as_ref()
        .and_then(|b| species_index(scene, &b.species))
    {
        return b;
    }
    let mobile: Vec<usize> = scene
        .particles
        .iter()
        .filter_map(|p| species_index(scene, &p.species))
        .collect();
    let pool: Vec<usize> = if mobile.is_empty() {
        (0..scene.species.len()).collect()
    } else {
        mobile
    };
    pool.into_iter()
        .min_by(|&a, &b| species[a].diameter.total_cmp(&species[b].diameter))
        .unwrap_or(0)
}

/// Resolve a validated scene.
pub fn resolve(scene: &Scene) -> Model {
    let (species, intruder_species) = species_table(scene);
    let ns = species.len();
    let mut pair = Vec::with_capacity(ns * ns);
    let mut pair_glued = Vec::with_capacity(ns * ns);
    for a in &species {
        for b in &species {
            let rstar = a.radius * b.radius / (a.radius + b.radius);
            let mstar = a.mass * b.mass / (a.mass + b.mass);
            pair.push(pair_params(&scene.contact, rstar, mstar));
            pair_glued.push(pair_params(&scene.contact, rstar, a.mass));
        }
    }
    let wall_params = species
        .iter()
        .map(|a| pair_params(&scene.contact, a.radius, a.mass))
        .collect();
    let mut walls: Vec<WallSpec> = scene
        .walls
        .iter()
        .map(|w| WallSpec {
            y: w.y,
            up: w.facing == Facing::Up,
        })
        .collect();
    if let Some(b) = &scene.base {
        // the base rests on a plate; add it unless the scene already has that floor
        if !walls.iter().any(|w| w.up && w.y == b.plate_y) {
            walls.push(WallSpec {
                y: b.plate_y,
                up: true,
            });
        }
    }
    let rs = reference_species(scene, &species);
    let d_ref = species.get(rs).map(|s| s.diameter).unwrap_or(1.0);
    let rho_ref = species.get(rs).map(|s| s.density).unwrap_or(1.0);
    let dt = scene.time.dt;
    let settle_steps = scene
        .time
        .settle
        .as_ref()
        .map(|s| (s.duration / dt).round() as u64)
        .unwrap_or(0);
    let gravity = gravity_vector(scene.gravity.g, scene.gravity.theta_deg);
    let gravity_settle = scene
        .time
        .settle
        .as_ref()
        .map(|s| gravity_vector(scene.gravity.g, s.theta_deg))
        .unwrap_or(gravity);
    Model {
        bed_species: scene
            .bed
            .as_ref()
            .and_then(|b| species_index(scene, &b.species)),
        intruder_species,
        law: law_spec(&scene.contact, scene.time.integrator),
        pair,
        pair_glued,
        wall_params,
        walls,
        lx: scene.domain.lx,
        lz: scene.domain.lz,
        gravity,
        gravity_settle,
        settle_steps,
        dt,
        total_steps: (scene.time.duration / dt).round() as u64,
        skin: scene.neighbour.skin.unwrap_or(0.4 * d_ref),
        rebuild: scene.neighbour.rebuild,
        block: scene.neighbour.block,
        d_ref,
        rho_ref,
        sp_mass: species.iter().map(|s| s.mass).collect(),
        sp_radius: species.iter().map(|s| s.radius).collect(),
        sp_inv_mass: species.iter().map(|s| s.inv_mass).collect(),
        sp_inv_inertia: species.iter().map(|s| s.inv_inertia).collect(),
        species,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn restitution_maps_to_table1_gamma() {
        // LIGGGHTS' formula at e = 0.88 gives γ_n = 23.01702 for k_n = 6.41e4
        // (`../shared/reference/contact_reference.json`, liggghts_formula).
        let g = 5f64.sqrt() * beta_of_restitution(0.88).abs() * 6.41e4f64.sqrt();
        assert!((g - 23.017022818226636).abs() < 1e-9);
    }

    #[test]
    fn gravity_in_chute_frame() {
        let g = gravity_vector(9.81, 25.0);
        assert!((g.x - 9.81 * 25f64.to_radians().sin()).abs() < 1e-15);
        assert!((g.y + 9.81 * 25f64.to_radians().cos()).abs() < 1e-15);
    }
}
