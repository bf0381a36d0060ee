//! `granlift check`: validate a scene and print the numbers derived from it, without running.

use crate::scene::Scene;
use crate::scene::derived::{V_REF, derive};

/// The report `granlift check` prints.
pub fn report(scene: &Scene, warnings: &[String]) -> String {
    let d = derive(scene);
    let mut s = String::new();
    s += &format!("scene \"{}\": valid\n", scene.name);
    s += &format!("  mobile particles      {}\n", d.mobile);
    s += &format!(
        "  glued particles       {} (base estimate from the coverage)\n",
        d.glued
    );
    s += &format!(
        "  time step dt          {:.3e} s, {} steps ({} s)\n",
        d.dt, d.steps, scene.time.duration
    );
    s += &format!("  contact durations at a {V_REF} m/s impact (t_c ∝ v^-1/5 for Hertz):\n");
    for p in &d.pairs {
        s += &format!(
            "    {:<28} t_c = {:.4e} s   t_c/dt = {:>6.1}   e = {:.6}   δmax = {:.3e} m\n",
            p.label,
            p.collision.t_c,
            p.collision.t_c / d.dt,
            p.collision.e,
            p.collision.delta_max
        );
    }
    if let Some(h) = d.h_c {
        s += &format!("  estimated h_c         {h:.4} m (φ = 0.55)\n");
    }
    s += &format!("  estimated memory      {:.0} MB\n", d.memory_bytes / 1e6);
    s += &format!(
        "  estimated wall time   {:.0} s on 1 thread at {:.0e} particle-steps/s\n",
        d.wall_time_s, d.assumed_throughput
    );
    if warnings.is_empty() {
        s += "  no warnings\n";
    } else {
        for w in warnings {
            s += &format!("  {w}\n");
        }
    }
    s
}
