//! The numeric ranges: every field of the scene checked on its own (finite, positive where it
//! must be, within the limits of [`crate::limits`], cadences and start times sane,
//! species named that exist), in the order of the schema; then a catch-all over every float
//! of the scene, so that a field added later is at least finite.

use super::checker::{Checker, check_angle, vector};
use crate::limits::*;
use crate::scene::schema::*;

pub(super) fn check_basic(scene: &Scene, c: &mut Checker) {
    if scene.name.trim().is_empty() {
        c.err(
            &["name"],
            "the scene name is empty",
            Some("give the scene a short name".into()),
        );
    }
    c.positive_max(
        &["domain", "lx"],
        scene.domain.lx,
        "the periodic length l_x [m]",
        MAX_LENGTH,
        "m",
    );
    c.positive_max(
        &["domain", "lz"],
        scene.domain.lz,
        "the periodic length l_z [m]",
        MAX_LENGTH,
        "m",
    );
    c.non_negative_max(
        &["gravity", "g"],
        scene.gravity.g,
        "|g| [m/s²]",
        MAX_G,
        "m/s²",
    );
    check_angle(c, &["gravity", "theta_deg"], scene.gravity.theta_deg);
    if scene.species.is_empty() {
        c.err(
            &["species"],
            "no species defined",
            Some(
                "add e.g. `species: [Species(name: \"bed\", diameter: 0.005, density: 2500.0)]`"
                    .into(),
            ),
        );
    }
    for (i, s) in scene.species.iter().enumerate() {
        let key = format!("species[{i}]");
        c.positive_max(
            &[&key, "diameter"],
            s.diameter,
            &format!("the diameter of species \"{}\" [m]", s.name),
            MAX_DIAMETER,
            "m",
        );
        c.positive_max(
            &[&key, "density"],
            s.density,
            &format!("the density of species \"{}\" [kg/m³]", s.name),
            MAX_DENSITY,
            "kg/m³",
        );
        if scene.species[..i].iter().any(|o| o.name == s.name) {
            c.err(
                &[&key, "name"],
                format!("species \"{}\" is defined twice", s.name),
                None,
            );
        }
    }
    // each slot's model checks its own fields (`contact/<slot>_<model>.rs`)
    {
        use crate::contact::field_checks::SlotIssues;
        let k = &scene.contact;
        k.normal
            .validate(&mut SlotIssues::new(&mut c.issues, "normal"));
        k.damping
            .validate(&mut SlotIssues::new(&mut c.issues, "damping"));
        k.tangential
            .validate(&mut SlotIssues::new(&mut c.issues, "tangential"));
    }
    if let Some(r) = &scene.contact.rolling {
        // the model's own checks (`contact/rolling_*.rs`), then the combinations the
        // engine compiles rolling resistance for (`contact::with_law!`)
        r.validate(&mut crate::contact::field_checks::SlotIssues::new(
            &mut c.issues,
            "rolling",
        ));
        if !scene.contact.tangential.kind().history() {
            c.err(
                &["contact", "rolling"],
                "rolling resistance needs friction: a tangential model with history",
                Some(
                    "use `tangential: Eq9History(..)` or `LinearHistory(..)`, or remove `rolling`"
                        .into(),
                ),
            );
        }
        if scene.time.integrator == Integrator::Synchronized {
            c.err(
                &["contact", "rolling"],
                "rolling resistance is available with the common velocity-Verlet step only",
                Some("remove `integrator: Synchronized` or `rolling`".into()),
            );
        }
    }
    if let Some(b) = &scene.bed {
        c.species_exists(scene, &["bed", "species"], &b.species);
        if b.count == 0 {
            c.err(
                &["bed", "count"],
                "the bed has no particles",
                Some("set `count` > 0 or remove the bed".into()),
            );
        }
        let p = &b.packing;
        if !Range::closed(0.0, 1.0, "").contains(p.jitter_d) {
            c.err(
                &["bed", "packing", "jitter_d"],
                format!(
                    "the jitter must be ≥ 0, found {}; allowed: [0, 1] diameters",
                    Num(p.jitter_d)
                ),
                None,
            );
        } else if !(p.spacing_d.is_finite()
            && p.spacing_d > 1.0 + 2.0 * p.jitter_d
            && p.spacing_d <= MAX_LENGTH)
        {
            c.err(
                &["bed", "packing", "spacing_d"],
                format!(
                    "lattice spacing {} d with jitter ±{} d lets particles overlap or is not a \
                     number in range; allowed: ({}, {MAX_LENGTH}] diameters",
                    p.spacing_d,
                    p.jitter_d,
                    1.0 + 2.0 * p.jitter_d
                ),
                Some(format!(
                    "use spacing_d > 1 + 2 jitter_d = {}",
                    1.0 + 2.0 * p.jitter_d
                )),
            );
        }
        c.non_negative_max(
            &["bed", "packing", "speed"],
            p.speed,
            "the initial random speed [m/s]",
            MAX_SPEED,
            "m/s",
        );
        if let Some(g) = p.gap {
            c.non_negative_max(
                &["bed", "packing", "gap"],
                g,
                "the gap below the lattice [m]",
                MAX_LENGTH,
                "m",
            );
        }
    }
    for (i, p) in scene.particles.iter().enumerate() {
        let key = format!("particles[{i}]");
        c.species_exists(scene, &[&key, "species"], &p.species);
        vector(c, &key, "position", p.position, MAX_LENGTH, "m");
        vector(c, &key, "velocity", p.velocity, MAX_SPEED, "m/s");
        vector(c, &key, "omega", p.omega, MAX_OMEGA, "rad/s");
    }
    for (i, g) in scene.glued.iter().enumerate() {
        let key = format!("glued[{i}]");
        c.species_exists(scene, &[&key, "species"], &g.species);
        vector(c, &key, "position", g.position, MAX_LENGTH, "m");
    }
    if let Some(b) = &scene.base {
        c.species_exists(scene, &["base", "species"], &b.species);
        if !(b.coverage > 0.0 && b.coverage <= 0.54) {
            c.err(
                &["base", "coverage"],
                format!(
                    "the base coverage must be in (0, 0.54], found {}",
                    Num(b.coverage)
                ),
                Some(
                    "random sequential addition of discs jams at 0.547; 0.4–0.5 gives a rough base"
                        .into(),
                ),
            );
        }
        c.within(
            &["base", "plate_y"],
            b.plate_y,
            "the plate height [m]",
            Range::closed(-MAX_LENGTH, MAX_LENGTH, "m"),
        );
    }
    for (i, w) in scene.walls.iter().enumerate() {
        c.within(
            &[&format!("walls[{i}]"), "y"],
            w.y,
            "the wall height [m]",
            Range::closed(-MAX_LENGTH, MAX_LENGTH, "m"),
        );
    }
    if let Some(intr) = &scene.intruder {
        c.positive_max(
            &["intruder", "diameter"],
            intr.diameter,
            "the intruder diameter d_I [m]",
            MAX_DIAMETER,
            "m",
        );
        c.positive_max(
            &["intruder", "density"],
            intr.density,
            "the intruder density ρ_I [kg/m³]",
            MAX_DENSITY,
            "kg/m³",
        );
        c.non_negative_max(
            &["intruder", "k_s"],
            intr.k_s,
            "the tether stiffness k_s [N/m]",
            MAX_STIFFNESS,
            "N/m",
        );
        if let Some(k_z) = intr.k_z {
            c.positive_max(
                &["intruder", "k_z"],
                k_z,
                "the lane spring k_z [N/m] (leave it out for an intruder free in z)",
                MAX_STIFFNESS,
                "N/m",
            );
        }
        if !Range::closed(-MAX_LENGTH, MAX_LENGTH, "").contains(intr.y0) {
            c.err(
                &["intruder", "y0"],
                format!(
                    "y0 must be a finite height [m], found {}; allowed: [{}, {}] m",
                    Num(intr.y0),
                    -MAX_LENGTH,
                    MAX_LENGTH
                ),
                None,
            );
        }
        for (k, v, l) in [
            ("x", intr.x, scene.domain.lx),
            ("z", intr.z, scene.domain.lz),
        ] {
            if let Some(v) = v {
                c.within(
                    &["intruder", k],
                    v,
                    &format!("the intruder's initial {k} [m]"),
                    Range::half_open(0.0, l.max(0.0), "m (inside the periodic box)"),
                );
            }
        }
    }
    let t = &scene.time;
    let dt_ok = c.positive_max(&["time", "dt"], t.dt, "the time step dt [s]", 1.0, "s");
    let dur_ok = c.positive_max(
        &["time", "duration"],
        t.duration,
        "the duration [s]",
        MAX_ANY,
        "s",
    );
    if let Some(u) = &scene.time.until_se {
        c.positive(
            &["time", "until_se", "se"],
            u.se,
            "the target SE of the lift",
        );
        c.non_negative_max(
            &["time", "until_se", "min_avg_s"],
            u.min_avg_s,
            "the least averaging time [s]",
            1e9,
            "s",
        );
        c.non_negative_max(
            &["time", "until_se", "min_t_over_tau"],
            u.min_t_over_tau,
            "the least number of correlation times averaged over",
            1e6,
            "",
        );
        if scene.intruder.is_none() {
            c.err(
                &["time", "until_se"],
                "until_se needs an intruder (it stops on the lift's SE)",
                None,
            );
        }
        let te = scene.output.tether_every;
        if u.check_every == 0 || te == 0 || !u.check_every.is_multiple_of(te) {
            c.err(
                &["time", "until_se", "check_every"],
                format!(
                    "check_every ({}) must be a positive multiple of output.tether_every ({te})",
                    u.check_every
                ),
                None,
            );
        }
    }
    if dt_ok && dur_ok {
        let steps = t.duration / t.dt;
        if t.dt > t.duration {
            c.err(
                &["time", "dt"],
                format!(
                    "the time step dt = {} s is longer than the run ({} s); allowed: dt ≤ duration",
                    t.dt, t.duration
                ),
                None,
            );
        } else if steps > MAX_STEPS {
            c.err(
                &["time", "duration"],
                format!(
                    "a duration of {} s at dt = {} s is {steps:.3e} steps; allowed: at most \
                     {MAX_STEPS:e} steps",
                    t.duration, t.dt
                ),
                None,
            );
        }
    }
    if let Some(s) = &t.settle {
        c.non_negative_max(
            &["time", "settle", "duration"],
            s.duration,
            "the settling time [s]",
            MAX_ANY,
            "s",
        );
        check_angle(c, &["time", "settle", "theta_deg"], s.theta_deg);
        if s.duration >= t.duration {
            c.warn(
                &["time", "settle", "duration"],
                format!(
                    "the settling phase ({} s) covers the whole run ({} s)",
                    s.duration, t.duration
                ),
                None,
            );
        }
    }
    if let Some(skin) = scene.neighbour.skin {
        c.positive_max(
            &["neighbour", "skin"],
            skin,
            "the Verlet skin [m]",
            MAX_LENGTH,
            "m",
        );
    }
    if scene.neighbour.block < 64 {
        c.err(
            &["neighbour", "block"],
            format!(
                "the force block must hold at least 64 particles, found {}",
                scene.neighbour.block
            ),
            None,
        );
    }
    let o = &scene.output;
    c.cadence(&["output", "thermo_every"], o.thermo_every);
    c.cadence(&["output", "tether_every"], o.tether_every);
    c.cadence(&["output", "profiles", "every"], o.profiles.every);
    if let Some(b) = o.profiles.bin {
        c.positive_max(
            &["output", "profiles", "bin"],
            b,
            "the slab width [m]",
            MAX_LENGTH,
            "m",
        );
    }
    if let Some(k) = &o.contacts
        && k.every == 0
    {
        c.err(
            &["output", "contacts", "every"],
            "a cadence must be at least 1 step",
            None,
        );
    }
    c.start(
        &["output", "profiles", "start"],
        o.profiles.start,
        t.duration,
    );
    if let Some(f) = &o.frames {
        c.cadence(&["output", "frames", "every"], f.every);
    }
    if !Range::positive(MAX_WALL_S, "").contains(o.checkpoint_wall_s) {
        c.err(
            &["output", "checkpoint_wall_s"],
            format!(
                "the checkpoint interval must be positive [s], found {}; allowed: (0, {MAX_WALL_S:e}] s",
                Num(o.checkpoint_wall_s)
            ),
            None,
        );
    }
    let pr = &scene.probes;
    if let Some(p) = &pr.profiles {
        c.start(&["probes", "profiles", "start"], p.start, t.duration);
        if let Some(w) = p.w {
            c.positive_max(
                &["probes", "profiles", "w"],
                w,
                "the CG radius w [m]",
                MAX_LENGTH,
                "m",
            );
        }
    }
    if let Some(p) = &pr.point {
        c.start(&["probes", "point", "start"], p.start, t.duration);
        for (i, d) in p.reference_diameters.iter().enumerate() {
            c.positive_max(
                &["probes", "point", &format!("reference_diameters[{i}]")],
                *d,
                "a reference intruder diameter d_I [m]",
                MAX_DIAMETER,
                "m",
            );
        }
        if let Some(y) = p.y {
            c.within(
                &["probes", "point", "y"],
                y,
                "the probe height [m]",
                Range::closed(-MAX_LENGTH, MAX_LENGTH, "m"),
            );
        }
        c.within(
            &["probes", "point", "histogram_bin_pa"],
            p.histogram_bin_pa,
            "the histogram bin [Pa]",
            Range::closed(HIST_BIN_PA.0, HIST_BIN_PA.1, "Pa"),
        );
    }
    if let Some(s) = &pr.w_study {
        c.start(&["probes", "w_study", "start"], s.start, t.duration);
        c.within(
            &["probes", "w_study", "y"],
            s.y,
            "the w-study height [m]",
            Range::closed(-MAX_LENGTH, MAX_LENGTH, "m"),
        );
        if s.w_d.is_empty() {
            c.err(
                &["probes", "w_study", "w_d"],
                "the w study lists no CG radius",
                None,
            );
        }
        for (i, w) in s.w_d.iter().enumerate() {
            c.positive_max(
                &["probes", "w_study", &format!("w_d[{i}]")],
                *w,
                "a CG radius in bed diameters",
                MAX_LENGTH,
                "d_p",
            );
        }
    }
    let w = &scene.watchdog;
    if !(w.max_overlap_d > 0.0 && w.max_overlap_d < 1.0) {
        c.err(
            &["watchdog", "max_overlap_d"],
            format!(
                "the overlap bound must be in (0, 1) diameters, found {}",
                Num(w.max_overlap_d)
            ),
            None,
        );
    }
    c.cadence(&["watchdog", "every"], w.every);
    if scene.bed.is_none() && scene.particles.is_empty() && scene.intruder.is_none() {
        c.err(
            &["name"],
            "the scene has no mobile particles",
            Some("add a `bed`, `particles` or an `intruder`".into()),
        );
    }
    // the catch-all: any float not covered above (or added to the schema later)
    let flagged: Vec<String> = c.issues.iter().map(|i| i.path.join(".")).collect();
    for (path, v) in crate::scene::finite::floats(scene) {
        let p = path.join(".");
        if v.is_finite() && v.abs() <= MAX_ANY {
            continue;
        }
        let v = Num(v);
        if flagged
            .iter()
            .any(|f| p == *f || p.starts_with(&format!("{f}.")))
        {
            continue;
        }
        let parts: Vec<&str> = path.iter().map(String::as_str).collect();
        c.err(
            &parts,
            format!("every number must be finite and at most {MAX_ANY:e} in magnitude, found {v}"),
            None,
        );
    }
}
