//! The one validation pass over a parsed scene: physical sense, fit in the box, stability.
//! Each issue carries the path of the offending field (to point at its line), what is wrong
//! and, where there is one, the fix.

use super::derived::{V_REF, estimated_h_c, pair_types};
use super::resolve::{resolve, species_table};
use super::schema::*;

/// Error or warning.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Severity {
    Error,
    Warning,
}

/// One problem with a scene.
#[derive(Debug, Clone)]
pub struct Issue {
    pub severity: Severity,
    /// Field path, e.g. `["contact", "normal", "k_n"]` or `["species[1]", "diameter"]`.
    pub path: Vec<String>,
    pub message: String,
    pub help: Option<String>,
}

struct Checker {
    issues: Vec<Issue>,
}

impl Checker {
    fn push(&mut self, sev: Severity, path: &[&str], message: String, help: Option<String>) {
        self.issues.push(Issue {
            severity: sev,
            path: path.iter().map(|s| s.to_string()).collect(),
            message,
            help,
        });
    }
    fn err(&mut self, path: &[&str], message: impl Into<String>, help: impl Into<Option<String>>) {
        self.push(Severity::Error, path, message.into(), help.into());
    }
    fn warn(&mut self, path: &[&str], message: impl Into<String>, help: impl Into<Option<String>>) {
        self.push(Severity::Warning, path, message.into(), help.into());
    }
    /// `v` must be finite and > 0.
    fn positive(&mut self, path: &[&str], v: f64, what: &str) -> bool {
        if !(v.is_finite() && v > 0.0) {
            self.err(
                path,
                format!("{what} must be a positive number, found {v}"),
                None,
            );
            return false;
        }
        true
    }
    fn non_negative(&mut self, path: &[&str], v: f64, what: &str) -> bool {
        if !(v.is_finite() && v >= 0.0) {
            self.err(
                path,
                format!("{what} must be zero or positive, found {v}"),
                None,
            );
            return false;
        }
        true
    }
    fn species_exists(&mut self, scene: &Scene, path: &[&str], name: &str) -> Option<usize> {
        let i = scene.species.iter().position(|s| s.name == name);
        if i.is_none() {
            let names: Vec<&str> = scene.species.iter().map(|s| s.name.as_str()).collect();
            let close = names
                .iter()
                .map(|n| (strsim::jaro_winkler(name, n), *n))
                .filter(|(s, _)| *s > 0.8)
                .max_by(|a, b| a.0.total_cmp(&b.0));
            let mut help = format!(
                "defined species: {}",
                names
                    .iter()
                    .map(|n| format!("\"{n}\""))
                    .collect::<Vec<_>>()
                    .join(", ")
            );
            if let Some((_, c)) = close {
                help = format!("did you mean \"{c}\"? {help}");
            }
            self.err(path, format!("unknown species \"{name}\""), Some(help));
        }
        i
    }
}

/// Validate a scene. Returns every problem found (errors and warnings).
pub fn validate(scene: &Scene) -> Vec<Issue> {
    let mut c = Checker { issues: vec![] };
    check_basic(scene, &mut c);
    if c.issues.iter().any(|i| i.severity == Severity::Error) {
        // derived checks below need sane basic numbers
        return c.issues;
    }
    check_fit(scene, &mut c);
    check_time(scene, &mut c);
    c.issues
}

fn check_basic(scene: &Scene, c: &mut Checker) {
    if scene.name.trim().is_empty() {
        c.err(
            &["name"],
            "the scene name is empty",
            Some("give the scene a short name".into()),
        );
    }
    c.positive(
        &["domain", "lx"],
        scene.domain.lx,
        "the periodic length l_x [m]",
    );
    c.positive(
        &["domain", "lz"],
        scene.domain.lz,
        "the periodic length l_z [m]",
    );
    c.non_negative(&["gravity", "g"], scene.gravity.g, "|g| [m/s²]");
    if !(scene.gravity.theta_deg.is_finite() && scene.gravity.theta_deg.abs() <= 90.0) {
        c.err(
            &["gravity", "theta_deg"],
            format!(
                "the inclination must be within ±90°, found {}",
                scene.gravity.theta_deg
            ),
            None,
        );
    }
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
        c.positive(
            &[&key, "diameter"],
            s.diameter,
            &format!("the diameter of species \"{}\" [m]", s.name),
        );
        c.positive(
            &[&key, "density"],
            s.density,
            &format!("the density of species \"{}\" [kg/m³]", s.name),
        );
        if scene.species[..i].iter().any(|o| o.name == s.name) {
            c.err(
                &[&key, "name"],
                format!("species \"{}\" is defined twice", s.name),
                None,
            );
        }
    }
    match scene.contact.normal {
        NormalModel::Hertz { k_n } | NormalModel::Hooke { k_n } => {
            c.positive(
                &["contact", "normal", "k_n"],
                k_n,
                "the normal stiffness k_n [N/m]",
            );
        }
    }
    match scene.contact.damping {
        DampingModel::Eq8 { gamma_n } => {
            c.non_negative(
                &["contact", "damping", "gamma_n"],
                gamma_n,
                "the normal damping γ_n [(N/m)^(1/2)]",
            );
        }
        DampingModel::Restitution { e } => {
            if !(e > 0.0 && e <= 1.0) {
                c.err(&["contact", "damping", "e"], format!("the restitution e must be in (0, 1], found {e}"),
                    Some("e = 1 is elastic; for no damping at all you may also write `damping: Undamped`".into()));
            }
        }
        DampingModel::Undamped => {}
    }
    match scene.contact.tangential {
        TangentialModel::Eq9History { k_t, gamma_t, mu } => {
            c.non_negative(
                &["contact", "tangential", "k_t"],
                k_t,
                "the tangential stiffness k_t [N/m]",
            );
            c.non_negative(
                &["contact", "tangential", "gamma_t"],
                gamma_t,
                "the tangential damping γ_t",
            );
            check_mu(c, mu);
        }
        TangentialModel::LinearHistory { k_t, eta_t, mu } => {
            c.non_negative(
                &["contact", "tangential", "k_t"],
                k_t,
                "the tangential stiffness k_t [N/m]",
            );
            c.non_negative(
                &["contact", "tangential", "eta_t"],
                eta_t,
                "the tangential dashpot η_t [kg/s]",
            );
            check_mu(c, mu);
        }
        TangentialModel::Frictionless => {}
    }
    if let Some(r) = &scene.contact.rolling {
        // the model's own checks (`systems/contact/rolling_*.rs`), then the combinations the
        // engine compiles rolling resistance for (`systems::contact::with_law!`)
        r.validate(&mut c.issues);
        if scene.contact.tangential == TangentialModel::Frictionless {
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
        if !(p.jitter_d.is_finite() && p.jitter_d >= 0.0) {
            c.err(
                &["bed", "packing", "jitter_d"],
                format!("the jitter must be ≥ 0, found {}", p.jitter_d),
                None,
            );
        } else if !(p.spacing_d.is_finite() && p.spacing_d > 1.0 + 2.0 * p.jitter_d) {
            c.err(
                &["bed", "packing", "spacing_d"],
                format!(
                    "lattice spacing {} d with jitter ±{} d lets particles overlap",
                    p.spacing_d, p.jitter_d
                ),
                Some(format!(
                    "use spacing_d > 1 + 2 jitter_d = {}",
                    1.0 + 2.0 * p.jitter_d
                )),
            );
        }
        c.non_negative(
            &["bed", "packing", "speed"],
            p.speed,
            "the initial random speed [m/s]",
        );
        if let Some(g) = p.gap {
            c.non_negative(
                &["bed", "packing", "gap"],
                g,
                "the gap below the lattice [m]",
            );
        }
    }
    for (i, p) in scene.particles.iter().enumerate() {
        let key = format!("particles[{i}]");
        c.species_exists(scene, &[&key, "species"], &p.species);
        let all = [
            p.position.0,
            p.position.1,
            p.position.2,
            p.velocity.0,
            p.velocity.1,
            p.velocity.2,
            p.omega.0,
            p.omega.1,
            p.omega.2,
        ];
        if all.iter().any(|v| !v.is_finite()) {
            c.err(
                &[&key],
                "position, velocity and omega must be finite numbers",
                None,
            );
        }
    }
    for (i, g) in scene.glued.iter().enumerate() {
        let key = format!("glued[{i}]");
        c.species_exists(scene, &[&key, "species"], &g.species);
    }
    if let Some(b) = &scene.base {
        c.species_exists(scene, &["base", "species"], &b.species);
        if !(b.coverage > 0.0 && b.coverage <= 0.54) {
            c.err(
                &["base", "coverage"],
                format!(
                    "the base coverage must be in (0, 0.54], found {}",
                    b.coverage
                ),
                Some(
                    "random sequential addition of discs jams at 0.547; 0.4–0.5 gives a rough base"
                        .into(),
                ),
            );
        }
    }
    if let Some(intr) = &scene.intruder {
        c.positive(
            &["intruder", "diameter"],
            intr.diameter,
            "the intruder diameter d_I [m]",
        );
        c.positive(
            &["intruder", "density"],
            intr.density,
            "the intruder density ρ_I [kg/m³]",
        );
        c.non_negative(
            &["intruder", "k_s"],
            intr.k_s,
            "the tether stiffness k_s [N/m]",
        );
        if !intr.y0.is_finite() {
            c.err(&["intruder", "y0"], "y0 must be a finite height [m]", None);
        }
    }
    c.positive(&["time", "dt"], scene.time.dt, "the time step dt [s]");
    c.positive(
        &["time", "duration"],
        scene.time.duration,
        "the duration [s]",
    );
    if let Some(u) = &scene.time.until_se {
        c.positive(
            &["time", "until_se", "se"],
            u.se,
            "the target SE of the lift",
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
    if let Some(s) = &scene.time.settle {
        c.non_negative(
            &["time", "settle", "duration"],
            s.duration,
            "the settling time [s]",
        );
        if s.duration >= scene.time.duration {
            c.warn(
                &["time", "settle", "duration"],
                format!(
                    "the settling phase ({} s) covers the whole run ({} s)",
                    s.duration, scene.time.duration
                ),
                None,
            );
        }
    }
    if let Some(skin) = scene.neighbour.skin {
        c.positive(&["neighbour", "skin"], skin, "the Verlet skin [m]");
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
    for (k, v) in [
        ("thermo_every", o.thermo_every),
        ("tether_every", o.tether_every),
    ] {
        if v == 0 {
            c.err(&["output", k], "a cadence must be at least 1 step", None);
        }
    }
    if o.profiles.every == 0 {
        c.err(
            &["output", "profiles", "every"],
            "a cadence must be at least 1 step",
            None,
        );
    }
    if let Some(b) = o.profiles.bin {
        c.positive(&["output", "profiles", "bin"], b, "the slab width [m]");
    }
    if let Some(f) = &o.frames
        && f.every == 0
    {
        c.err(
            &["output", "frames", "every"],
            "a cadence must be at least 1 step",
            None,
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
    if !(o.checkpoint_wall_s > 0.0) {
        c.err(
            &["output", "checkpoint_wall_s"],
            "the checkpoint interval must be positive [s]",
            None,
        );
    }
    let w = &scene.watchdog;
    if !(w.max_overlap_d > 0.0 && w.max_overlap_d < 1.0) {
        c.err(
            &["watchdog", "max_overlap_d"],
            format!(
                "the overlap bound must be in (0, 1) diameters, found {}",
                w.max_overlap_d
            ),
            None,
        );
    }
    if w.every == 0 {
        c.err(
            &["watchdog", "every"],
            "a cadence must be at least 1 step",
            None,
        );
    }
    if scene.bed.is_none() && scene.particles.is_empty() && scene.intruder.is_none() {
        c.err(
            &["name"],
            "the scene has no mobile particles",
            Some("add a `bed`, `particles` or an `intruder`".into()),
        );
    }
}

fn check_mu(c: &mut Checker, mu: f64) {
    if !(mu.is_finite() && mu >= 0.0) {
        c.err(
            &["contact", "tangential", "mu"],
            format!("the friction coefficient μ must be ≥ 0, found {mu}"),
            Some("use `tangential: Frictionless` for no friction".into()),
        );
    }
}

fn check_fit(scene: &Scene, c: &mut Checker) {
    let (species, _) = species_table(scene);
    let model = resolve(scene);
    let skin = model.skin;
    if skin >= model.d_ref {
        c.warn(
            &["neighbour", "skin"],
            format!(
                "a skin of {skin} m is larger than a bed diameter ({} m): many idle list entries",
                model.d_ref
            ),
            None,
        );
    }
    // the cell list needs three cells per periodic direction
    let dmax = species
        .iter()
        .map(|s| s.diameter)
        .fold(model.d_ref, |a, b| {
            if b <= 1.5 * model.d_ref { a.max(b) } else { a }
        });
    let cell = dmax + skin;
    for (k, l) in [("lx", scene.domain.lx), ("lz", scene.domain.lz)] {
        if l < 3.0 * cell {
            c.err(&["domain", k], format!("the periodic length {l} m is shorter than three neighbour cells (3 × (d + skin) = {:.4} m)", 3.0 * cell),
                Some("enlarge the box or reduce the skin".into()));
        }
    }
    if let Some(b) = &scene.bed
        && let Some(i) = scene.species.iter().position(|s| s.name == b.species)
    {
        let a = b.packing.spacing_d * species[i].diameter;
        let per_layer = (scene.domain.lx / a).floor() * (scene.domain.lz / a).floor();
        if per_layer < 1.0 {
            c.err(
                &["bed", "packing", "spacing_d"],
                format!(
                    "a lattice spacing of {a} m does not fit in the {} × {} m box",
                    scene.domain.lx, scene.domain.lz
                ),
                Some("the box must be at least one lattice spacing wide".into()),
            );
        }
    }
    if let Some(intr) = &scene.intruder {
        let reach = 0.5 * intr.diameter + 0.5 * model.d_ref + skin;
        let half = 0.5 * scene.domain.lx.min(scene.domain.lz);
        if reach >= half {
            c.err(&["intruder", "diameter"], format!("an intruder of {} m does not fit in the periodic box: it would touch its own images (r_I + r_p + skin = {reach:.4} m ≥ half the box, {half:.4} m)", intr.diameter),
                Some(format!("use d_I < {:.4} m or a wider box", 2.0 * (half - 0.5 * model.d_ref - skin))));
        }
        let floor = super::derived::base_top(scene, &species);
        if intr.y0 - 0.5 * intr.diameter < floor {
            c.err(
                &["intruder", "y0"],
                format!(
                    "the intruder at y0 = {} m reaches below the base top ({floor:.4} m)",
                    intr.y0
                ),
                Some(format!(
                    "place it at y0 ≥ {:.4} m",
                    floor + 0.5 * intr.diameter
                )),
            );
        }
        if let Some(h) = estimated_h_c(scene, &species)
            && intr.y0 + 0.5 * intr.diameter > h
        {
            c.err(&["intruder", "y0"], format!("the intruder at y0 = {} m sticks out of the bed (estimated surface h_c ≈ {h:.4} m)", intr.y0),
                Some(format!("place it at y0 ≤ {:.4} m or use more bed particles", h - 0.5 * intr.diameter)));
        }
    }
    let dp = model.d_ref;
    let box_half = 0.5 * scene.domain.lx.min(scene.domain.lz);
    let check_w = |c: &mut Checker, path: &[&str], w: f64| {
        if !(w.is_finite() && w >= 0.1 * dp) {
            c.err(path, format!("a CG radius of {w} m is below a tenth of a bed diameter ({:.5} m): it samples almost nothing", 0.1 * dp), None);
        } else if w >= box_half {
            c.err(path, format!("a CG radius of {w} m reaches half the periodic box ({box_half} m): the sphere would see its own images"), Some("use a smaller w or a wider box".into()));
        }
    };
    if let Some(p) = &scene.probes.profiles {
        if let Some(w) = p.w {
            check_w(c, &["probes", "profiles", "w"], w);
        }
        if p.every == 0 || p.centres == 0 {
            c.err(
                &["probes", "profiles"],
                "`every` and `centres` must be at least 1",
                None,
            );
        }
    }
    if let Some(p) = &scene.probes.point {
        if p.every == 0 {
            c.err(
                &["probes", "point", "every"],
                "a cadence must be at least 1 step",
                None,
            );
        }
        c.positive(
            &["probes", "point", "histogram_bin_pa"],
            p.histogram_bin_pa,
            "the histogram bin [Pa]",
        );
        let diams: Vec<f64> = match &scene.intruder {
            Some(i) => vec![i.diameter],
            None => p.reference_diameters.clone(),
        };
        for d in diams {
            check_w(c, &["probes", "point"], 0.5 * d + dp);
            for s in &p.w_scan {
                if !(s.is_finite() && *s > 0.0) {
                    c.err(
                        &["probes", "point", "w_scan"],
                        format!("a w scan factor of {s} is not a positive number"),
                        Some("use factors of w_P = (d_I + d_p)/2 such as 0.9 ... 1.3".into()),
                    );
                } else {
                    check_w(c, &["probes", "point", "w_scan"], s * 0.5 * (d + dp));
                }
            }
        }
    }
    if let Some(s) = &scene.probes.w_study {
        for w in &s.w_d {
            check_w(c, &["probes", "w_study", "w_d"], w * dp);
        }
        if s.every == 0 || s.centres == 0 {
            c.err(
                &["probes", "w_study"],
                "`every` and `centres` must be at least 1",
                None,
            );
        }
    }
}

fn check_time(scene: &Scene, c: &mut Checker) {
    let model = resolve(scene);
    let pairs = pair_types(scene, &model);
    let Some(worst) = pairs
        .iter()
        .min_by(|a, b| a.collision.t_c.total_cmp(&b.collision.t_c))
    else {
        return;
    };
    let tc = worst.collision.t_c;
    let dt = scene.time.dt;
    if dt > tc / 10.0 && !scene.time.unsafe_dt {
        c.err(&["time", "dt"],
            format!("dt = {dt:e} s is larger than t_c/10 for the {} contact (t_c = {tc:.4e} s at {V_REF} m/s impact, t_c/dt = {:.1})", worst.label, tc / dt),
            Some(format!("suggested dt: {:.2e} s (t_c/20); or set `unsafe_dt: true` for a deliberate stability study", tc / 20.0)));
    } else if dt > tc / 20.0 {
        c.warn(
            &["time", "dt"],
            format!(
                "t_c/dt = {:.1} for the {} contact: restitution errors of a few per cent",
                tc / dt,
                worst.label
            ),
            Some(format!("dt ≤ {:.2e} s gives t_c/dt ≥ 30", tc / 30.0)),
        );
    }
}
