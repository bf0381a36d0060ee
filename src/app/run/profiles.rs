//! `profiles.csv`: the slab profiles along y (solid fraction from exact sphere-slab
//! volumes, volume-weighted mean u_x, weight of the material above per unit area
//! |g_y| Σ m_above / (l_x l_z)) averaged over the window, and, with the CG probe, the coarse
//! grained stress, temperature, solid fraction and velocity (Eq. 10-11), the shear rate
//! γ̇ = d u_x/dy, the inertial number I = γ̇ d_p / sqrt(P/ρ_p) and μ = |σ_xy|/P. Rewritten
//! atomically from the accumulators at every checkpoint.

use crate::output::atomic::write_atomic;
use crate::output::provenance::Provenance;
use crate::probe::cg_profiles::CgProfiles;
use crate::probe::slab::{SlabAccumulator, SlabRow};
use crate::scene::schema::Scene;
use crate::sim::Sim;
use std::path::Path;

/// Write `profiles.csv` (atomically).
pub fn write_profiles(
    dir: &Path,
    scene: &Scene,
    sim: &Sim,
    slab: &SlabAccumulator,
    cg: Option<&CgProfiles>,
) -> std::io::Result<()> {
    let rows = slab.rows(sim.model.lx * sim.model.lz);
    let cg_rows = cg.map(|c| c.rows(sim.model.d_ref, sim.model.rho_ref));
    let mut s = String::new();
    s += &format!(
        "# granlift {} profiles along y\n",
        env!("CARGO_PKG_VERSION")
    );
    s += &format!("# {}\n", Provenance::current().header_line());
    s += &format!(
        "# scene {} seed {} theta {} deg\n",
        scene.name, scene.seed, scene.gravity.theta_deg
    );
    s += &format!(
        "# slabs: width {} m, {} samples every {} steps, window t = {:.4} .. {:.4} s\n",
        slab.bin, slab.samples, scene.output.profiles.every, slab.t_first, slab.t_last
    );
    s += "# y_m: slab centre; phi: solid fraction (exact sphere-slab volumes); ux_m_s: volume-weighted mean u_x;\n";
    s += "# weight_above_pa: weight of the material above y per unit area, |g_y| sum(m above)/(lx lz)\n";
    let mut head = String::from("y_m,phi,ux_m_s,weight_above_pa");
    if let Some(c) = cg {
        s += &format!(
            "# coarse graining (Eq. 10-11, Heaviside sphere): w = {} m, {} x {} centres per height, {} samples, window t = {:.4} .. {:.4} s\n",
            c.w, c.centres, c.centres, c.samples, c.t_first, c.t_last
        );
        s += "# cg_p_pa = tr(sigma)/3 (compression positive), cg_sxx/syy/szz/sxy_pa stress components (contact + kinetic) [Pa],\n";
        s += "# cg_t_j granular temperature Eq. (11) [J], cg_phi solid fraction (lens volumes), cg_ux_m_s mean u_x,\n";
        s += "# gamma_dot_per_s = d cg_ux/dy, inertial = gamma_dot d_p / sqrt(P/rho_p), mu_bulk = |sxy|/P\n";
        head += ",cg_p_pa,cg_sxx_pa,cg_syy_pa,cg_szz_pa,cg_sxy_pa,cg_t_j,cg_phi,cg_ux_m_s,gamma_dot_per_s,inertial,mu_bulk";
    }
    s += &head;
    s += "\n";
    for (k, r) in rows.iter().enumerate() {
        s += &format!(
            "{:.6e},{:.6e},{:.6e},{:.6e}",
            r.y, r.phi, r.ux, r.weight_above
        );
        if let Some(c) = cg_rows.as_ref().and_then(|v| v.get(k)) {
            s += &format!(
                ",{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e},{:.6e}",
                c.p,
                c.sxx,
                c.syy,
                c.szz,
                c.sxy,
                c.temperature,
                c.phi,
                c.ux,
                c.gamma_dot,
                c.inertial,
                c.mu
            );
        }
        s += "\n";
    }
    write_atomic(&dir.join("profiles.csv"), s.as_bytes())
}

/// The instantaneous slab profile of the current state.
pub(super) fn instant_profile(sim: &Sim, floor: f64, bin: f64) -> Vec<SlabRow> {
    let mut acc = SlabAccumulator::for_state(bin, &sim.state, floor);
    acc.sample(
        &sim.state,
        &sim.model,
        sim.time(),
        sim.model.gravity_at(sim.state.step).y,
    );
    acc.rows(sim.model.lx * sim.model.lz)
}
