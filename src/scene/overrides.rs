//! `--set key=value`: one field of a scene (or sweep) file changed from the command line.
//!
//! The key is a dotted path with list indices (`time.dt`, `species[1].density`,
//! `contact.normal`), the value is RON (`5e-6`, `Hooke(k_n: 2e5)`). The override is applied
//! to the file's text before it is parsed: the path is followed through the RON structure
//! (comments and strings masked, fields looked up at their own nesting depth only) and the
//! value found there is replaced, or, where the field is absent (a default), inserted; an
//! absent struct on the way is inserted as `key: (...)`. The patched text is then parsed,
//! typed and validated exactly like a file, so an override gets the same checks and the
//! same messages; an unknown key is answered by the parser's `did you mean`. Every patch is
//! remembered, so an error inside one names the `--set` argument instead of the file.

use super::locate::mask;

/// One `--set key=value` argument.
#[derive(Debug, Clone, PartialEq)]
pub struct Override {
    /// The argument as given.
    pub arg: String,
    /// The dotted key, e.g. `species[1].density`.
    pub key: String,
    /// `(field, index)` per path part.
    pub path: Vec<(String, Option<usize>)>,
    /// The RON value text.
    pub value: String,
}

/// Where an override landed in the patched text: bytes `[start, end)` came from
/// `overrides[index]`.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Patch {
    pub start: usize,
    pub end: usize,
    pub index: usize,
}

fn is_ident(s: &str) -> bool {
    let mut c = s.chars();
    c.next()
        .is_some_and(|f| f.is_ascii_alphabetic() || f == '_')
        && c.all(|x| x.is_ascii_alphanumeric() || x == '_')
}

/// Parse `key=value`.
pub fn parse(arg: &str) -> Result<Override, String> {
    let Some((key, value)) = arg.split_once('=') else {
        return Err("expected key=value, e.g. --set time.dt=5e-6".into());
    };
    let (key, value) = (key.trim(), value.trim());
    if value.is_empty() {
        return Err(format!("no value after `{key}=`"));
    }
    let mut path = vec![];
    for part in key.split('.') {
        let (name, index) = match part.split_once('[') {
            Some((n, rest)) => {
                let Some(i) = rest.strip_suffix(']') else {
                    return Err(format!("`{part}`: an index is written `name[N]`"));
                };
                let i: usize = i
                    .parse()
                    .map_err(|_| format!("`{part}`: the index `{i}` is not a whole number"))?;
                (n, Some(i))
            }
            None => (part, None),
        };
        if !is_ident(name) {
            return Err(format!(
                "`{key}`: `{name}` is not a field name (letters, digits, `_`; parts joined by `.`)"
            ));
        }
        path.push((name.to_string(), index));
    }
    // the value must be one complete RON value
    if let Err(e) = super::load::ron_options().from_str::<ron::Value>(value) {
        return Err(format!(
            "the value `{value}` is not one RON value: {} (at column {})",
            e.code, e.span.start.col
        ));
    }
    Ok(Override {
        arg: arg.to_string(),
        key: key.to_string(),
        path,
        value: value.to_string(),
    })
}

/// Index just after the bracket matching the one at `open`.
fn close_of(m: &[u8], open: usize) -> usize {
    let mut depth = 0i32;
    for (i, &c) in m.iter().enumerate().skip(open) {
        match c {
            b'(' | b'[' | b'{' => depth += 1,
            b')' | b']' | b'}' => {
                depth -= 1;
                if depth == 0 {
                    return i + 1;
                }
            }
            _ => {}
        }
    }
    m.len()
}

fn skip_ws(m: &[u8], mut i: usize, hi: usize) -> usize {
    while i < hi && m[i].is_ascii_whitespace() {
        i += 1;
    }
    i
}

fn ident_end(m: &[u8], mut i: usize, hi: usize) -> usize {
    while i < hi && (m[i].is_ascii_alphanumeric() || m[i] == b'_') {
        i += 1;
    }
    i
}

/// The entries of a bracket's content `[lo, hi)` split at its top-level commas, trimmed,
/// empty ones (a trailing comma) dropped.
fn entries(m: &[u8], lo: usize, hi: usize) -> Vec<(usize, usize)> {
    let mut out = vec![];
    let mut depth = 0i32;
    let mut start = lo;
    for i in lo..=hi {
        let c = if i < hi { m[i] } else { b',' };
        match c {
            b'(' | b'[' | b'{' => depth += 1,
            b')' | b']' | b'}' => depth -= 1,
            b',' if depth == 0 => {
                let s = skip_ws(m, start, i);
                let mut e = i;
                while e > s && m[e - 1].is_ascii_whitespace() {
                    e -= 1;
                }
                if s < e {
                    out.push((s, e));
                }
                start = i + 1;
            }
            _ => {}
        }
    }
    out
}

/// The content `[lo, hi)` inside the parentheses of a struct value at `[s, e)`
/// (`Name(...)`, `(...)` or `Some(...)` around either); `None` if it is no struct.
fn struct_content(m: &[u8], s: usize, e: usize) -> Option<(usize, usize)> {
    let id = ident_end(m, s, e);
    let p = skip_ws(m, id, e);
    if p >= e || m[p] != b'(' {
        return None;
    }
    let close = close_of(m, p);
    if &m[s..id] == b"Some" {
        let inner = skip_ws(m, p + 1, close - 1);
        let mut ie = close - 1;
        while ie > inner && m[ie - 1].is_ascii_whitespace() {
            ie -= 1;
        }
        if let Some(c) = struct_content(m, inner, ie) {
            return Some(c);
        }
    }
    Some((p + 1, close - 1))
}

/// The value `[s, e)` of field `key` among the entries of a struct's content.
fn field(m: &[u8], lo: usize, hi: usize, key: &str) -> Option<(usize, usize)> {
    for (s, e) in entries(m, lo, hi) {
        let id = ident_end(m, s, e);
        let colon = skip_ws(m, id, e);
        if &m[s..id] == key.as_bytes() && colon < e && m[colon] == b':' {
            return Some((skip_ws(m, colon + 1, e), e));
        }
    }
    None
}

/// The top-level value of a file: after whitespace and `#![...]` attributes.
fn root(m: &[u8]) -> Option<(usize, usize)> {
    let mut i = skip_ws(m, 0, m.len());
    while m[i..].starts_with(b"#") {
        let open = m[i..].iter().position(|&c| c == b'[')? + i;
        i = skip_ws(m, close_of(m, open), m.len());
    }
    let mut e = m.len();
    while e > i && m[e - 1].is_ascii_whitespace() {
        e -= 1;
    }
    (i < e).then_some((i, e))
}

/// What to do to the text for one override: replace `[s, e)` with `text`.
fn edit(text: &str, o: &Override) -> Result<(usize, usize, String), String> {
    let m = mask(text.as_bytes());
    let (rs, re) = root(&m).ok_or("the file is empty")?;
    let (mut lo, mut hi) = struct_content(&m, rs, re).ok_or("the file is not a RON struct")?;
    let mut done = String::new();
    for (k, (name, index)) in o.path.iter().enumerate() {
        let here = if done.is_empty() {
            name.clone()
        } else {
            format!("{done}.{name}")
        };
        let last = k + 1 == o.path.len();
        let Some((mut s, mut e)) = field(&m, lo, hi, name) else {
            if index.is_some() {
                return Err(format!(
                    "`{here}` is not in the file, so it has no element {}; write the whole list: \
                     --set {here}=[...]",
                    index.unwrap_or(0)
                ));
            }
            // absent: insert `name: (rest...)` at the end of the struct
            let mut value = o.value.clone();
            for (n, _) in o.path[k + 1..].iter().rev() {
                value = format!("({n}: {value})");
            }
            let mut j = hi;
            while j > lo && m[j - 1].is_ascii_whitespace() {
                j -= 1;
            }
            let sep = if j > lo && m[j - 1] != b',' {
                ", "
            } else {
                " "
            };
            let nl = if value.contains("//") { "\n" } else { "" };
            return Ok((j, j, format!("{sep}{name}: {value}{nl}")));
        };
        if let Some(i) = *index {
            if m[s] != b'[' && m[s] != b'(' {
                return Err(format!("`{here}` is not a list, so it has no element {i}"));
            }
            let close = close_of(&m, s);
            let items = entries(&m, s + 1, close - 1);
            let Some(&(is, ie)) = items.get(i) else {
                return Err(format!(
                    "index {i} is out of range: `{here}` has {} element(s) (indices 0 to {})",
                    items.len(),
                    items.len().saturating_sub(1)
                ));
            };
            (s, e) = (is, ie);
        }
        let here = match index {
            Some(i) => format!("{here}[{i}]"),
            None => here,
        };
        if last {
            let nl = if o.value.contains("//") { "\n" } else { "" };
            return Ok((s, e, format!("{}{nl}", o.value)));
        }
        match struct_content(&m, s, e) {
            Some((l, h)) => (lo, hi) = (l, h),
            None => {
                return Err(format!(
                    "`{here}` is `{}`, which has no fields; set it whole, e.g. --set {here}=...",
                    &text[s..e]
                ));
            }
        }
        done = here;
    }
    Err("empty key".into())
}

/// Apply the overrides in order. Returns the patched text and where each override landed,
/// or `(index of the override, what is wrong)`.
pub fn apply(text: &str, overrides: &[Override]) -> Result<(String, Vec<Patch>), (usize, String)> {
    let mut t = text.to_string();
    let mut patches: Vec<Patch> = vec![];
    for (k, o) in overrides.iter().enumerate() {
        let (s, e, new) = edit(&t, o).map_err(|m| (k, m))?;
        let delta = new.len() as isize - (e - s) as isize;
        let shift = |x: usize| (x as isize + delta) as usize;
        for p in &mut patches {
            if p.start >= e {
                p.start = shift(p.start);
                p.end = shift(p.end);
            } else if p.end > s {
                // the new edit is inside an earlier patch (or overlaps it): it grows
                p.end = shift(p.end.max(e));
            }
        }
        t.replace_range(s..e, &new);
        patches.push(Patch {
            start: s,
            end: s + new.len(),
            index: k,
        });
    }
    Ok((t, patches))
}

/// The override bytes `[start, end)` of the patched text came from (the latest one they
/// touch; an empty range counts as one byte).
pub fn origin(patches: &[Patch], start: usize, end: usize) -> Option<usize> {
    let end = end.max(start + 1);
    patches
        .iter()
        .rev()
        .find(|p| start < p.end.max(p.start + 1) && p.start < end)
        .map(|p| p.index)
}

#[cfg(test)]
mod tests {
    use super::*;

    const T: &str = r#"// a scene
Scene(
    name: "a: b", // time: Time(dt: 1)
    time: Time(settle: Settle(duration: 0.5), duration: 2.0, dt: 1e-5),
    species: [Species(name: "bed", diameter: 0.005, density: 2500.0), Species(name: "x", diameter: 1.0, density: 1.0)],
    contact: Contact(normal: Hertz(k_n: 5.0), damping: Undamped),
    bed: Some(Bed(species: "bed", count: 3)),
)"#;

    fn set(args: &[&str]) -> Result<String, (usize, String)> {
        let os: Vec<Override> = args.iter().map(|a| parse(a).unwrap()).collect();
        apply(T, &os).map(|(t, _)| t)
    }

    #[test]
    fn fields_are_found_at_their_own_depth_only() {
        // `duration` of `time`, not of `time.settle` which comes first
        let t = set(&["time.duration=7.0"]).unwrap();
        assert!(
            t.contains("Settle(duration: 0.5), duration: 7.0, dt"),
            "{t}"
        );
        let t = set(&["species[1].density=3000"]).unwrap();
        assert!(t.contains("diameter: 1.0, density: 3000)"), "{t}");
        let t = set(&["contact.normal=Hooke(k_n:2e5)"]).unwrap();
        assert!(t.contains("normal: Hooke(k_n:2e5), damping"), "{t}");
        let t = set(&["bed.count=9"]).unwrap();
        assert!(t.contains("count: 9))"), "{t}");
    }

    #[test]
    fn absent_fields_and_structs_are_inserted() {
        let t = set(&["time.unsafe_dt=true"]).unwrap();
        assert!(t.contains("dt: 1e-5, unsafe_dt: true)"), "{t}");
        let t = set(&["probes.point.y=0.1"]).unwrap();
        assert!(t.contains("probes: (point: (y: 0.1))"), "{t}");
    }

    #[test]
    fn bad_keys_and_values_are_explained() {
        assert!(
            set(&["species[2].density=1"])
                .unwrap_err()
                .1
                .contains("out of range")
        );
        assert!(
            set(&["contact.damping.e=0.5"])
                .unwrap_err()
                .1
                .contains("Undamped")
        );
        assert!(parse("time.dt").unwrap_err().contains("key=value"));
        assert!(
            parse("time.dt=1, x: 2")
                .unwrap_err()
                .contains("not one RON value")
        );
        assert!(
            parse("time..dt=1")
                .unwrap_err()
                .contains("not a field name")
        );
        assert!(
            parse("species[x].density=1")
                .unwrap_err()
                .contains("whole number")
        );
    }

    #[test]
    fn patches_follow_later_edits() {
        let os: Vec<Override> = ["time.dt=2e-5", "name=\"longer name\""]
            .iter()
            .map(|a| parse(a).unwrap())
            .collect();
        let (t, p) = apply(T, &os).unwrap();
        assert_eq!(&t[p[0].start..p[0].end], "2e-5");
        assert_eq!(&t[p[1].start..p[1].end], "\"longer name\"");
        assert_eq!(origin(&p, p[0].start, p[0].start), Some(0));
        assert_eq!(origin(&p, p[0].start - 2, p[0].start + 1), Some(0));
        assert_eq!(origin(&p, 0, 1), None);
    }
}
