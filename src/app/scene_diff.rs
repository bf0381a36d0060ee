//! Which fields differ between two scene texts (to explain a refused resume).

use ron::Value;

fn walk(path: &str, a: &Value, b: &Value, out: &mut Vec<String>) {
    match (a, b) {
        (Value::Map(ma), Value::Map(mb)) => {
            for (k, va) in ma.iter() {
                let key = match k {
                    Value::String(s) => s.clone(),
                    other => format!("{other:?}"),
                };
                let p = if path.is_empty() {
                    key
                } else {
                    format!("{path}.{key}")
                };
                match mb.get(k) {
                    Some(vb) => walk(&p, va, vb, out),
                    None => out.push(p),
                }
            }
            for (k, _) in mb.iter() {
                if ma.get(k).is_none() {
                    out.push(format!("{path}.{k:?}"));
                }
            }
        }
        (Value::Seq(sa), Value::Seq(sb)) if sa.len() == sb.len() => {
            for (i, (x, y)) in sa.iter().zip(sb).enumerate() {
                walk(&format!("{path}[{i}]"), x, y, out);
            }
        }
        (Value::Option(Some(x)), Value::Option(Some(y))) => walk(path, x, y, out),
        _ => {
            if a != b {
                out.push(path.to_string());
            }
        }
    }
}

/// Dotted paths of the fields that differ, ignoring `time.duration` and
/// `output.checkpoint_wall_s`.
pub fn differences(old: &str, new: &str) -> Vec<String> {
    let opts = crate::scene::load::ron_options();
    let (Ok(a), Ok(b)) = (opts.from_str::<Value>(old), opts.from_str::<Value>(new)) else {
        return vec![];
    };
    let mut out = vec![];
    walk("", &a, &b, &mut out);
    out.retain(|p| p != "time.duration" && p != "output.checkpoint_wall_s");
    out
}
