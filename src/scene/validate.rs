//! The one validation pass over a parsed scene: physical sense, fit in the box, stability.
//! Each issue carries the path of the offending field (to point at its line), what is wrong
//! and, where there is one, the fix.

use super::derived::{V_REF, base_top, estimated_h_c, pair_types};
use super::limits::*;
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
    /// `v` must be finite and > 0, at most `hi`.
    fn positive(&mut self, path: &[&str], v: f64, what: &str) -> bool {
        self.positive_max(path, v, what, MAX_ANY, "")
    }
    fn positive_max(
        &mut self,
        path: &[&str],
        v: f64,
        what: &str,
        hi: f64,
        unit: &'static str,
    ) -> bool {
        let r = Range::positive(hi, unit);
        if !r.contains(v) {
            let v = Num(v);
            self.err(
                path,
                format!("{what} must be a positive number, found {v}; allowed: {r}"),
                None,
            );
            return false;
        }
        true
    }
    fn non_negative_max(
        &mut self,
        path: &[&str],
        v: f64,
        what: &str,
        hi: f64,
        unit: &'static str,
    ) -> bool {
        let r = Range::non_negative(hi, unit);
        if !r.contains(v) {
            let v = Num(v);
            self.err(
                path,
                format!("{what} must be zero or positive, found {v}; allowed: {r}"),
                None,
            );
            return false;
        }
        true
    }
    /// `v` must lie in `r`.
    fn within(&mut self, path: &[&str], v: f64, what: &str, r: Range) -> bool {
        if !r.contains(v) {
            let v = Num(v);
            self.err(path, format!("{what} must be in {r}, found {v}"), None);
            return false;
        }
        true
    }
    /// A cadence [steps] must be at least 1.
    fn cadence(&mut self, path: &[&str], v: u64) {
        if v == 0 {
            self.err(
                path,
                "a cadence must be at least 1 step, found 0; allowed: 1 or more steps",
                None,
            );
        }
    }
    /// The start of an averaging window [s]: in [0, duration).
    fn start(&mut self, path: &[&str], v: Option<f64>, duration: f64) {
        if let Some(t) = v {
            self.within(
                path,
                t,
                "the start of the averaging window [s]",
                Range::half_open(0.0, duration, "s (the run's duration)"),
            );
        }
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
    match scene.contact.normal {
        NormalModel::Hertz { k_n } | NormalModel::Hooke { k_n } => {
            c.positive_max(
                &["contact", "normal", "k_n"],
                k_n,
                "the normal stiffness k_n [N/m]",
                MAX_STIFFNESS,
                "N/m",
            );
        }
    }
    match scene.contact.damping {
        DampingModel::Eq8 { gamma_n } => {
            c.non_negative_max(
                &["contact", "damping", "gamma_n"],
                gamma_n,
                "the normal damping γ_n [(N/m)^(1/2)]",
                MAX_DAMPING,
                "(N/m)^(1/2)",
            );
        }
        DampingModel::Restitution { e } => {
            if !(e > 0.0 && e <= 1.0) {
                c.err(&["contact", "damping", "e"], format!("the restitution e must be in (0, 1], found {}", Num(e)),
                    Some("e = 1 is elastic; for no damping at all you may also write `damping: Undamped`".into()));
            }
        }
        DampingModel::Undamped => {}
    }
    match scene.contact.tangential {
        TangentialModel::Eq9History { k_t, gamma_t, mu } => {
            c.non_negative_max(
                &["contact", "tangential", "k_t"],
                k_t,
                "the tangential stiffness k_t [N/m]",
                MAX_STIFFNESS,
                "N/m",
            );
            c.non_negative_max(
                &["contact", "tangential", "gamma_t"],
                gamma_t,
                "the tangential damping γ_t",
                MAX_DAMPING,
                "(N/m)^(1/2)",
            );
            check_mu(c, mu);
        }
        TangentialModel::LinearHistory { k_t, eta_t, mu } => {
            c.non_negative_max(
                &["contact", "tangential", "k_t"],
                k_t,
                "the tangential stiffness k_t [N/m]",
                MAX_STIFFNESS,
                "N/m",
            );
            c.non_negative_max(
                &["contact", "tangential", "eta_t"],
                eta_t,
                "the tangential dashpot η_t [kg/s]",
                MAX_DAMPING,
                "kg/s",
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
    for (path, v) in super::finite::floats(scene) {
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

/// An inclination [°] within ±90°.
fn check_angle(c: &mut Checker, path: &[&str], v: f64) {
    if !(v.is_finite() && v.abs() <= 90.0) {
        let v = Num(v);
        c.err(
            path,
            format!("the inclination must be within ±90°, found {v}; allowed: [-90, 90] °"),
            None,
        );
    }
}

/// Each component of a vector field finite and within ±`max`.
fn vector(
    c: &mut Checker,
    key: &str,
    field: &str,
    v: (f64, f64, f64),
    max: f64,
    unit: &'static str,
) {
    for (i, x) in [v.0, v.1, v.2].into_iter().enumerate() {
        c.within(
            &[key, &format!("{field}[{i}]")],
            x,
            &format!("component {i} of `{field}`"),
            Range::closed(-max, max, unit),
        );
    }
}

fn check_mu(c: &mut Checker, mu: f64) {
    if !Range::non_negative(MAX_MU, "").contains(mu) {
        c.err(
            &["contact", "tangential", "mu"],
            format!(
                "the friction coefficient μ must be ≥ 0, found {}; allowed: [0, {MAX_MU}]",
                Num(mu)
            ),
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
    // the grid is allocated whole: bound its columns (a huge box against small particles)
    let columns = (scene.domain.lx / cell).floor() * (scene.domain.lz / cell).floor();
    if columns > MAX_COLUMNS {
        c.err(
            &["domain", "lx"],
            format!(
                "the {} × {} m box holds {columns:.3e} neighbour-cell columns of {cell:.4} m \
                 (d + skin); allowed: at most {MAX_COLUMNS:e} (l_x l_z ≤ {:.3e} m²)",
                scene.domain.lx,
                scene.domain.lz,
                MAX_COLUMNS * cell * cell
            ),
            Some("a box this size needs more memory than any machine; check the units".into()),
        );
    }
    if let Some(b) = scene.output.profiles.bin
        && b < MIN_BIN_D * model.d_ref
    {
        c.err(
            &["output", "profiles", "bin"],
            format!(
                "a slab width of {b} m is below {MIN_BIN_D} bed diameters; allowed: [{:.3e}, {MAX_LENGTH}] m",
                MIN_BIN_D * model.d_ref
            ),
            None,
        );
    }
    check_heights(scene, &species, c);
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
        intruder_lattice(c, scene, intr, model.d_ref);
        let reach = 0.5 * intr.diameter + 0.5 * model.d_ref + skin;
        let half = 0.5 * scene.domain.lx.min(scene.domain.lz);
        if reach >= half {
            c.err(&["intruder", "diameter"], format!("an intruder of {} m does not fit in the periodic box: it would touch its own images (r_I + r_p + skin = {reach:.4} m ≥ half the box, {half:.4} m)", intr.diameter),
                Some(format!("use d_I < {:.4} m or a wider box", 2.0 * (half - 0.5 * model.d_ref - skin))));
        }
        let floor = base_top(scene, &species);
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
        if p.centres > MAX_CENTRES {
            c.err(
                &["probes", "profiles", "centres"],
                format!(
                    "{} centres per direction; allowed: [1, {MAX_CENTRES}]",
                    p.centres
                ),
                None,
            );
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
        for (i, d) in diams.into_iter().enumerate() {
            let key = format!("reference_diameters[{i}]");
            let path: &[&str] = if scene.intruder.is_some() {
                &["intruder", "diameter"]
            } else {
                &["probes", "point", &key]
            };
            check_w(c, path, 0.5 * d + dp);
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
        for (i, w) in s.w_d.iter().enumerate() {
            check_w(c, &["probes", "w_study", &format!("w_d[{i}]")], w * dp);
        }
        if s.centres > MAX_CENTRES {
            c.err(
                &["probes", "w_study", "centres"],
                format!(
                    "{} centres per direction; allowed: [1, {MAX_CENTRES}]",
                    s.centres
                ),
                None,
            );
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

/// The probe heights inside the domain: above the floor (the base top or the plate) and
/// below a ceiling wall, else an error; above the estimated surface h_c a warning (P and T
/// are about zero there, which is a measurement, not a mistake, and h_c is an estimate).
fn check_heights(scene: &Scene, species: &[super::resolve::SpeciesProps], c: &mut Checker) {
    let floor = base_top(scene, species);
    let ceiling = scene
        .walls
        .iter()
        .filter(|w| w.facing == Facing::Down)
        .map(|w| w.y)
        .fold(f64::INFINITY, f64::min);
    let h = estimated_h_c(scene, species);
    let mut heights: Vec<(&[&str], f64)> = vec![];
    if scene.intruder.is_none()
        && let Some(y) = scene.probes.point.as_ref().and_then(|p| p.y)
    {
        heights.push((&["probes", "point", "y"], y));
    }
    if let Some(s) = &scene.probes.w_study {
        heights.push((&["probes", "w_study", "y"], s.y));
    }
    for (path, y) in heights {
        if y < floor || y > ceiling {
            let hi = if ceiling.is_finite() {
                format!("{ceiling:.4}")
            } else {
                format!("{MAX_LENGTH}")
            };
            c.err(
                path,
                format!(
                    "the probe height {y} m is outside the domain; allowed: [{floor:.4}, {hi}] m \
                     (from the base top or floor to the ceiling wall or the height limit)"
                ),
                None,
            );
        } else if let Some(h) = h
            && y > h
        {
            c.warn(
                path,
                format!("the probe height {y} m is above the estimated surface h_c ≈ {h:.4} m"),
                Some("P and T are about zero above the surface".into()),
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

/// The intruder lattice: 1 to 16 intruders along each axis, spaced so that neighbours start at
/// least [`MIN_GAP_DP`] bed diameters apart (surface to surface).
fn intruder_lattice(c: &mut Checker, scene: &Scene, intr: &Intruder, d_p: f64) {
    use crate::world::intruder_lattice::{MIN_GAP_DP, initial_gaps};
    let Some(l) = intr.lattice else { return };
    for (k, n) in [("nx", l.nx), ("nz", l.nz)] {
        if !(1..=16).contains(&n) {
            c.err(
                &["intruder", "lattice", k],
                format!("the lattice needs 1 to 16 intruders along each axis, found {k} = {n}"),
                None,
            );
            return;
        }
    }
    let (gx, gz) = initial_gaps(intr, scene.domain.lx, scene.domain.lz);
    for (k, g, len, n) in [
        ("nx", gx, scene.domain.lx, l.nx),
        ("nz", gz, scene.domain.lz, l.nz),
    ] {
        if let Some(g) = g
            && g < MIN_GAP_DP * d_p
        {
            let most = ((len / (intr.diameter + MIN_GAP_DP * d_p)).floor() as u32).max(1);
            c.err(
                &["intruder", "lattice", k],
                format!(
                    "{n} intruders of {} m along a box of {len} m leave a surface gap of {g:.4} m, under {MIN_GAP_DP} d_p = {:.4} m",
                    intr.diameter,
                    MIN_GAP_DP * d_p
                ),
                Some(format!("use {k} ≤ {most}, or a wider box")),
            );
        }
    }
}
