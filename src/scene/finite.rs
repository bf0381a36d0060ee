//! Every floating-point number of a scene, with its field path: the catch-all behind the
//! per-field ranges of [`super::validate`], so that no field (one added later included)
//! can carry NaN, ±inf or an absurd magnitude into a run.
//!
//! The typed scene is written as RON and read back as an untyped [`ron::Value`] tree; struct
//! fields become map keys, lists and tuples sequences, so the walk needs no list of fields.

use super::schema::Scene;
use ron::Value;

/// `(path, value)` of every floating-point number in the scene, e.g.
/// `(["species[1]", "diameter"], 0.01)` or `(["particles[0]", "position[1]"], 0.02)`.
pub fn floats(scene: &Scene) -> Vec<(Vec<String>, f64)> {
    let mut out = vec![];
    let Ok(text) = ron::to_string(scene) else {
        return out;
    };
    let Ok(v) = super::load::ron_options().from_str::<Value>(&text) else {
        return out;
    };
    walk(&v, &mut vec![], &mut out);
    out
}

fn walk(v: &Value, path: &mut Vec<String>, out: &mut Vec<(Vec<String>, f64)>) {
    match v {
        Value::Number(n) => {
            use ron::value::Number as N;
            if matches!(n, N::F32(_) | N::F64(_)) {
                out.push((path.clone(), n.into_f64()));
            }
        }
        Value::Option(Some(b)) => walk(b, path, out),
        Value::Map(m) => {
            for (k, x) in m.iter() {
                let key = match k {
                    Value::String(s) => s.clone(),
                    other => format!("{other:?}"),
                };
                path.push(key);
                walk(x, path, out);
                path.pop();
            }
        }
        Value::Seq(xs) => {
            // `name[i]`: the last path part takes the index (what `locate` understands)
            let Some(last) = path.pop() else {
                for x in xs {
                    walk(x, path, out);
                }
                return;
            };
            for (i, x) in xs.iter().enumerate() {
                path.push(format!("{last}[{i}]"));
                walk(x, path, out);
                path.pop();
            }
            path.push(last);
        }
        _ => {}
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_float_is_found_with_its_path() {
        let text = std::fs::read_to_string(
            std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("scenes/chute25.ron"),
        )
        .unwrap();
        let scene: Scene = super::super::load::ron_options().from_str(&text).unwrap();
        let f = floats(&scene);
        let get = |p: &str| {
            f.iter()
                .find(|(k, _)| k.join(".") == p)
                .map(|(_, v)| *v)
                .unwrap_or_else(|| panic!("{p} not found in {f:?}"))
        };
        assert_eq!(get("domain.lx"), 0.1);
        assert_eq!(get("species[1].diameter"), 0.01);
        assert_eq!(get("contact.normal.k_n"), 6.41e4);
        assert_eq!(get("probes.point.reference_diameters[1]"), 0.04);
        assert_eq!(get("probes.w_study.w_d[7]"), 4.0);
        assert_eq!(get("time.settle.theta_deg"), 0.0);
    }
}
