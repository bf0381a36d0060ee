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
        "  estimated wall time   {} on 1 thread, {} on 2 (at {:.1e} and {:.1e} particle-steps/s: \
         chute25 on a 2-core Xeon; `granlift bench` measures this machine)\n",
        duration(d.wall_time_s[0]),
        duration(d.wall_time_s[1]),
        d.assumed_throughput[0],
        d.assumed_throughput[1]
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

/// A wall time for people: seconds, minutes or hours.
fn duration(s: f64) -> String {
    if s < 120.0 {
        format!("{s:.0} s")
    } else if s < 7200.0 {
        format!("{:.0} min", s / 60.0)
    } else {
        format!("{:.1} h", s / 3600.0)
    }
}

#[cfg(test)]
mod tests {
    use super::duration;

    #[test]
    fn durations_read_in_seconds_minutes_or_hours() {
        assert_eq!(duration(42.4), "42 s");
        assert_eq!(duration(4000.0), "67 min");
        assert_eq!(duration(5.0 * 3600.0), "5.0 h");
    }
}
