//! Find where a field of a scene lives in the RON text, so that validation errors (which
//! are found after parsing, on the typed scene) can point at a line and column.
//!
//! A path is a list of field names, optionally indexed: `["species[1]", "diameter"]`.
//! The search is lexical: comments and string contents are masked, then each key is looked
//! up as `key:` inside the extent of the previous one.

/// Byte range `(start, end)` of the value at `path`, or of the deepest part of the path
/// that could be found. `None` if not even the first key is present.
pub fn locate(text: &str, path: &[&str]) -> Option<(usize, usize)> {
    let masked = mask(text.as_bytes());
    let mut lo = 0usize;
    let mut hi = masked.len();
    let mut found: Option<(usize, usize)> = None;
    for part in path {
        let (key, index) = match part.find('[') {
            Some(b) => (
                &part[..b],
                part[b + 1..part.len() - 1].parse::<usize>().ok(),
            ),
            None => (*part, None),
        };
        let Some(after_colon) = find_key(&masked, lo, hi, key) else {
            return found;
        };
        let vstart = skip_ws(&masked, after_colon);
        let vend = value_end(&masked, vstart, hi);
        let key_start = after_colon - 1 - key.len();
        let (mut s, mut e) = (vstart, vend);
        if let Some(i) = index {
            match nth_element(&masked, vstart, vend, i) {
                Some((es, ee)) => {
                    s = es;
                    e = ee;
                }
                None => return Some((key_start, vend)),
            }
        }
        found = Some((s, e));
        lo = s;
        hi = e;
    }
    found.map(|(s, e)| (s, trim_end(&masked, s, e)))
}

/// [`mask`] of a text, as text (comments and strings are blanked whole, so it stays UTF-8).
pub fn mask_text(text: &str) -> String {
    let m = mask(text.as_bytes());
    String::from_utf8(m).unwrap_or_else(|e| String::from_utf8_lossy(e.as_bytes()).into_owned())
}

/// The text with comments and string contents blanked (same length, newlines kept), so a
/// lexical search sees only the RON structure.
pub(crate) fn mask(b: &[u8]) -> Vec<u8> {
    let mut out = b.to_vec();
    let mut i = 0;
    while i < b.len() {
        if b[i] == b'/' && i + 1 < b.len() && b[i + 1] == b'/' {
            while i < b.len() && b[i] != b'\n' {
                out[i] = b' ';
                i += 1;
            }
        } else if b[i] == b'/' && i + 1 < b.len() && b[i + 1] == b'*' {
            while i < b.len() && !(b[i] == b'*' && i + 1 < b.len() && b[i + 1] == b'/') {
                if b[i] != b'\n' {
                    out[i] = b' ';
                }
                i += 1;
            }
            for c in &mut out[i..(i + 2).min(b.len())] {
                *c = b' ';
            }
            i += 2;
        } else if b[i] == b'"' {
            i += 1;
            while i < b.len() && b[i] != b'"' {
                if b[i] == b'\\' {
                    out[i] = b' ';
                    i += 1;
                }
                if i < b.len() {
                    out[i] = b' ';
                }
                i += 1;
            }
            i += 1;
        } else {
            i += 1;
        }
    }
    out
}

fn is_ident(c: u8) -> bool {
    c.is_ascii_alphanumeric() || c == b'_'
}

/// Position just after the `:` of the first `key:` in `[lo, hi)`.
fn find_key(m: &[u8], lo: usize, hi: usize, key: &str) -> Option<usize> {
    let k = key.as_bytes();
    let mut i = lo;
    while i + k.len() <= hi {
        if &m[i..i + k.len()] == k && (i == 0 || !is_ident(m[i - 1])) {
            let j = skip_ws(m, i + k.len());
            if j < hi && m[j] == b':' && (i + k.len() >= m.len() || !is_ident(m[i + k.len()])) {
                return Some(j + 1);
            }
        }
        i += 1;
    }
    None
}

fn skip_ws(m: &[u8], mut i: usize) -> usize {
    while i < m.len() && m[i].is_ascii_whitespace() {
        i += 1;
    }
    i
}

/// End of the value starting at `s`: the first top-level `,` or closing bracket.
fn value_end(m: &[u8], s: usize, hi: usize) -> usize {
    let mut depth = 0i32;
    let mut i = s;
    while i < hi {
        match m[i] {
            b'(' | b'[' | b'{' => depth += 1,
            b')' | b']' | b'}' => {
                if depth == 0 {
                    return i;
                }
                depth -= 1;
                if depth == 0 {
                    return i + 1;
                }
            }
            b',' if depth == 0 => return i,
            _ => {}
        }
        i += 1;
    }
    hi
}

/// The `n`-th element of a list `[a, b, ...]` spanning `[s, e)`.
fn nth_element(m: &[u8], s: usize, e: usize, n: usize) -> Option<(usize, usize)> {
    if s >= e || !(m[s] == b'[' || m[s] == b'(') {
        return None;
    }
    let mut i = s + 1;
    let mut k = 0;
    loop {
        i = skip_ws(m, i);
        if i >= e || m[i] == b']' || m[i] == b')' {
            return None;
        }
        let end = value_end(m, i, e);
        if k == n {
            return Some((i, end));
        }
        k += 1;
        i = end;
        if i < e && m[i] == b',' {
            i += 1;
        }
    }
}

fn trim_end(m: &[u8], s: usize, mut e: usize) -> usize {
    while e > s && m[e - 1].is_ascii_whitespace() {
        e -= 1;
    }
    e
}

#[cfg(test)]
mod tests {
    use super::*;

    const T: &str = r#"Scene(
    name: "a: b", // contact: fake
    contact: Contact(normal: Hertz(k_n: -5.0), damping: Eq8(gamma_n: 1.0)),
    species: [Species(name: "bed", diameter: 0.005, density: 2500.0), Species(name: "x", diameter: -1.0, density: 1.0)],
)"#;

    fn at(path: &[&str]) -> &'static str {
        let (s, e) = locate(T, path).unwrap();
        &T[s..e]
    }

    #[test]
    fn finds_nested_fields_and_ignores_comments_and_strings() {
        assert_eq!(at(&["contact", "normal", "k_n"]), "-5.0");
        assert_eq!(at(&["contact", "damping"]), "Eq8(gamma_n: 1.0)");
        assert_eq!(at(&["species[1]", "diameter"]), "-1.0");
        assert_eq!(at(&["species[0]", "density"]), "2500.0");
    }

    #[test]
    fn missing_keys_fall_back_to_the_deepest_found() {
        assert_eq!(
            at(&["contact", "nope"]),
            "Contact(normal: Hertz(k_n: -5.0), damping: Eq8(gamma_n: 1.0))"
        );
        assert!(locate(T, &["absent"]).is_none());
    }
}
