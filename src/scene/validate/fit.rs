//! The geometric fit: what the scene asks for fits in its box with the numbers resolved
//! (the packing's height and count, large spheres and walls, the intruder and its lattice
//! inside the flow, the probe heights between the floor and the estimated surface h_c).

use super::checker::Checker;
use super::lattice::intruder_lattice;
use crate::limits::*;
use crate::scene::derived::{base_top, estimated_h_c};
use crate::scene::resolve::{resolve, species_table};
use crate::scene::schema::*;

pub(super) fn check_fit(scene: &Scene, c: &mut Checker) {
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
fn check_heights(scene: &Scene, species: &[crate::scene::resolve::SpeciesProps], c: &mut Checker) {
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
