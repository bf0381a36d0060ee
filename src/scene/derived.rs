//! Numbers derived from a scene without running it: contact durations of every pair type,
//! dt/t_c, particle counts, an estimate of the settled height, memory and wall time.
//! Used by the validation pass and by `granlift check`.

use super::resolve::{LawSpec, Model, SpeciesProps, resolve};
use super::schema::Scene;
use crate::contact::kernel::pair_force;
use crate::contact::params::PairParams;
use crate::contact::traits::{Law, Normal};
use crate::contact::with_law;
use glam::DVec3;

/// Reference impact speed for contact durations reported by `check` and used by the dt
/// validation [m/s]. For Hertz t_c ∝ v^(−1/5): at 5 m/s contacts are 28 % shorter.
pub const V_REF: f64 = 1.0;

/// Outcome of a head-on binary collision under the normal law alone.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Collision {
    /// Contact duration (δ > 0) [s].
    pub t_c: f64,
    /// Restitution −u_out/u_in.
    pub e: f64,
    /// Largest overlap [m].
    pub delta_max: f64,
}

/// Normal force F_n [N] of the law `L` at overlap δ = `delta` [m] and overlap rate
/// dδ/dt = `ddelta` [m/s] in a head-on collision, from the law's own kernel
/// ([`pair_force`]): r along x with |r| = 1, so n = x exactly and u_n = −dδ/dt, no rotation
/// and no tangential motion. No force for δ ≤ 0 (an RK4 stage may probe just past the
/// separation): the kernel is called at δ = 0 there.
fn normal_force<L: Law>(p: &PairParams, delta: f64, ddelta: f64) -> f64 {
    let (mut hist, mut rhist) = (DVec3::ZERO, DVec3::ZERO);
    let dv = DVec3::new(-ddelta, 0.0, 0.0);
    let o = pair_force::<L>(
        p,
        DVec3::X,
        1.0,
        delta.max(0.0),
        dv,
        DVec3::ZERO,
        DVec3::ZERO,
        &mut hist,
        &mut rhist,
        0.0,
    );
    o.fn_
}

/// Integrate m* δ'' = −F_n(δ, δ') from δ = 0, δ' = v0 (RK4, about 160,000 steps per
/// contact) until δ returns to zero, with the normal force of the scene's own kernel
/// (`law`, dispatched by [`with_law!`]). The reference values in
/// `../shared/reference/contact_reference.json` are reproduced to ~2e-8 in e.
pub fn binary_collision(law: &LawSpec, p: &PairParams, mstar: f64, v0: f64) -> Collision {
    with_law!(*law, L => binary_collision_of::<L>(p, mstar, v0))
}

/// [`binary_collision`] for the law `L`.
fn binary_collision_of<L: Law>(p: &PairParams, mstar: f64, v0: f64) -> Collision {
    let tau = <L::N as Normal>::time_scale(p, mstar, v0);
    let h = tau / 50000.0;
    let acc = |d: f64, dd: f64| -normal_force::<L>(p, d, dd) / mstar;
    let (mut d, mut dd, mut t, mut dmax) = (0.0f64, v0, 0.0f64, 0.0f64);
    for _ in 0..10_000_000 {
        let (k1d, k1v) = (dd, acc(d, dd));
        let (k2d, k2v) = (
            dd + 0.5 * h * k1v,
            acc(d + 0.5 * h * k1d, dd + 0.5 * h * k1v),
        );
        let (k3d, k3v) = (
            dd + 0.5 * h * k2v,
            acc(d + 0.5 * h * k2d, dd + 0.5 * h * k2v),
        );
        let (k4d, k4v) = (dd + h * k3v, acc(d + h * k3d, dd + h * k3v));
        let nd = d + h / 6.0 * (k1d + 2.0 * k2d + 2.0 * k3d + k4d);
        let ndd = dd + h / 6.0 * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
        if nd <= 0.0 && t > 0.0 {
            // linear interpolation of the crossing
            let frac = d / (d - nd);
            let v_out = dd + frac * (ndd - dd);
            return Collision {
                t_c: t + frac * h,
                e: -v_out / v0,
                delta_max: dmax,
            };
        }
        d = nd;
        dd = ndd;
        t += h;
        dmax = dmax.max(d);
    }
    Collision {
        t_c: f64::INFINITY,
        e: 0.0,
        delta_max: dmax,
    }
}

/// One pair type present in a scene.
#[derive(Debug, Clone)]
pub struct PairType {
    pub label: String,
    pub mstar: f64,
    pub params: PairParams,
    pub collision: Collision,
}

/// The pair types of a scene (mobile–mobile, mobile–glued, mobile–wall), each with its
/// binary collision at [`V_REF`].
pub fn pair_types(scene: &Scene, model: &Model) -> Vec<PairType> {
    let ns = model.ns();
    let mut mobile = vec![false; ns];
    // how many mobile particles each species has (a lone particle meets no other of its kind)
    let mut count = vec![0usize; ns];
    let mut glued = vec![false; ns];
    let idx = |n: &str| scene.species.iter().position(|s| s.name == n);
    if let Some(b) = scene.bed.as_ref()
        && let Some(i) = idx(&b.species)
    {
        mobile[i] = true;
        count[i] += b.count;
    }
    for p in &scene.particles {
        if let Some(i) = idx(&p.species) {
            mobile[i] = true;
            count[i] += 1;
        }
    }
    if let Some(i) = model.intruder_species {
        mobile[i] = true;
        count[i] += 1;
    }
    for g in &scene.glued {
        if let Some(i) = idx(&g.species) {
            glued[i] = true;
        }
    }
    if let Some(i) = scene.base.as_ref().and_then(|b| idx(&b.species)) {
        glued[i] = true;
    }
    let sp = &model.species;
    let mut out = vec![];
    let mut push = |label: String, mstar: f64, params: PairParams| {
        let collision = binary_collision(&model.law, &params, mstar, V_REF);
        out.push(PairType {
            label,
            mstar,
            params,
            collision,
        });
    };
    for a in 0..ns {
        if !mobile[a] {
            continue;
        }
        for b in a..ns {
            // a lone particle never meets another of its species
            if mobile[b] && !(a == b && count[a] < 2) {
                let m = sp[a].mass * sp[b].mass / (sp[a].mass + sp[b].mass);
                push(
                    format!("{}–{}", sp[a].name, sp[b].name),
                    m,
                    model.pair[a * ns + b],
                );
            }
        }
        for b in 0..ns {
            if glued[b] {
                push(
                    format!("{}–{} (glued)", sp[a].name, sp[b].name),
                    sp[a].mass,
                    model.pair_glued[a * ns + b],
                );
            }
        }
        if !model.walls.is_empty() {
            push(
                format!("{}–wall", sp[a].name),
                sp[a].mass,
                model.wall_params[a],
            );
        }
    }
    out
}

/// The shortest contact duration of any pair type at [`V_REF`] [s].
pub fn shortest_contact(scene: &Scene, model: &Model) -> Option<(String, f64)> {
    pair_types(scene, model)
        .into_iter()
        .map(|p| (p.label, p.collision.t_c))
        .min_by(|a, b| a.1.total_cmp(&b.1))
}

/// Number of mobile particles (bed + explicit + intruder) and glued ones (explicit; the
/// random base's count follows from its coverage).
pub fn counts(scene: &Scene, species: &[SpeciesProps]) -> (usize, usize) {
    let mobile = scene.bed.as_ref().map(|b| b.count).unwrap_or(0)
        + scene.particles.len()
        + usize::from(scene.intruder.is_some());
    let mut glued = scene.glued.len();
    if let Some(b) = &scene.base
        && let Some(i) = scene.species.iter().position(|s| s.name == b.species)
    {
        let r = species[i].radius;
        glued += (b.coverage * scene.domain.lx * scene.domain.lz / (std::f64::consts::PI * r * r))
            .round() as usize;
    }
    (mobile, glued)
}

/// Height of the top of the base (or plate) on which the bed rests [m].
pub fn base_top(scene: &Scene, species: &[SpeciesProps]) -> f64 {
    let plate = scene
        .walls
        .iter()
        .filter(|w| w.facing == super::schema::Facing::Up)
        .map(|w| w.y)
        .fold(f64::NEG_INFINITY, f64::max);
    match &scene.base {
        Some(b) => {
            let d = scene
                .species
                .iter()
                .position(|s| s.name == b.species)
                .map(|i| species[i].diameter)
                .unwrap_or(0.0);
            b.plate_y + d
        }
        None if plate.is_finite() => plate,
        None => 0.0,
    }
}

/// Settled height estimate h_c ≈ base top − half a base diameter + N V_p / (φ l_x l_z),
/// with φ = 0.55 (the paper's bulk solid fraction) [m]. The base spheres sit half-sunk in
/// the bed, so half of their diameter counts as bed height.
pub fn estimated_h_c(scene: &Scene, species: &[SpeciesProps]) -> Option<f64> {
    let bed = scene.bed.as_ref()?;
    let i = scene.species.iter().position(|s| s.name == bed.species)?;
    let vp = std::f64::consts::PI * species[i].diameter.powi(3) / 6.0;
    let mut h = bed.count as f64 * vp / (0.55 * scene.domain.lx * scene.domain.lz);
    let top = base_top(scene, species);
    if let Some(b) = &scene.base {
        let dw = top - b.plate_y;
        h += b.plate_y + 0.5 * dw;
    } else {
        h += top.max(0.0);
    }
    Some(h)
}

/// The derived numbers `granlift check` prints.
#[derive(Debug, Clone)]
pub struct Derived {
    pub mobile: usize,
    pub glued: usize,
    pub pairs: Vec<PairType>,
    pub dt: f64,
    pub steps: u64,
    pub h_c: Option<f64>,
    pub memory_bytes: f64,
    /// Wall time at the assumed throughputs on 1 and 2 threads [s].
    pub wall_time_s: [f64; 2],
    pub assumed_throughput: [f64; 2],
}

/// Particle-steps per second assumed by the wall-time estimate on 1 and 2 threads: the
/// developed chute25 flow at the 1 mm skin, as `granlift bench scenes/chute25.ron --from RUN`
/// measures it (the machine and date: docs/performance.md).
pub const ASSUMED_THROUGHPUT: [f64; 2] = [1.6e7, 2.7e7];

/// Peak resident memory = `MEMORY_FIXED` + `MEMORY_PER_PARTICLE` × mobile particles [B]:
/// a fit to the measured peak RSS of the chute scenes at the 1 mm skin (25, 69, 258 and
/// 825 MB at 16k, 64k, 256k and 1M particles; README, Performance). Per particle: the state
/// (x, v, ω, f, τ, x_ref and the rest, ~170 B), the list (4.3 entries of index, owner and
/// ξ, 32 B each, twice: the previous rows are kept for the carry of the histories), the
/// build's row buffers, the cross shares, the sort and permutation buffers, the ECS world.
const MEMORY_FIXED: f64 = 12e6;
const MEMORY_PER_PARTICLE: f64 = 800.0;

/// Estimated peak resident memory of a run of `scene` [B] (see [`MEMORY_PER_PARTICLE`]).
pub fn estimated_memory(scene: &Scene, species: &[SpeciesProps]) -> f64 {
    let (mobile, _) = counts(scene, species);
    MEMORY_FIXED + MEMORY_PER_PARTICLE * mobile as f64
}

/// Compute the numbers of `granlift check`.
pub fn derive(scene: &Scene) -> Derived {
    let model = resolve(scene);
    let (mobile, glued) = counts(scene, &model.species);
    let steps = model.total_steps;
    let memory_bytes = estimated_memory(scene, &model.species);
    let particle_steps = mobile.max(1) as f64 * steps as f64;
    Derived {
        mobile,
        glued,
        pairs: pair_types(scene, &model),
        dt: model.dt,
        steps,
        h_c: estimated_h_c(scene, &model.species),
        memory_bytes,
        wall_time_s: ASSUMED_THROUGHPUT.map(|r| particle_steps / r),
        assumed_throughput: ASSUMED_THROUGHPUT,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::scene::resolve::{DampingKind, LawSpec, NormalKind, RollingKind, TangentialKind};

    #[test]
    fn table1_bed_bed_collision_matches_reference() {
        // contact_reference.json, bed-bed reading A at 1 m/s: e = 0.8800343807891734,
        // t_c = 3.1305755587e-4 s, δmax = 9.984278794e-5 m. RK4 at τ/50000 reproduces e to
        // 2e-8 (the (δ)^(1/4) damping is not smooth at the touch) and t_c to 1e-12 s.
        let law = LawSpec {
            normal: NormalKind::Hertz,
            damping: DampingKind::Eq8,
            tangential: TangentialKind::Frictionless,
            sync: false,
            rolling: RollingKind::None,
        };
        let m = 2500.0 * std::f64::consts::PI * 0.005f64.powi(3) / 6.0;
        let mstar = m / 2.0;
        let p = PairParams {
            inv_4rstar: 1.0 / (4.0 * 0.00125),
            kn: 6.41e4,
            cn: 23.01 * mstar.sqrt(),
            fn_min: f64::NEG_INFINITY,
            ..Default::default()
        };
        let c = binary_collision(&law, &p, mstar, 1.0);
        assert!((c.e - 0.8800343807891734).abs() < 5e-8, "e = {}", c.e);
        assert!(
            (c.t_c - 3.1305755587119954e-4).abs() < 1e-11,
            "t_c = {}",
            c.t_c
        );
        assert!((c.delta_max - 9.984278794278412e-05).abs() < 1e-10);
    }
}
