//! Reading a LAMMPS data file of `atom_style sphere`, as LAMMPS `write_data` writes it (and
//! `export-lammps`): plain text or gzip (recognised by its magic bytes, whatever the name).
//!
//! Layout (LAMMPS `read_data` documentation): a title line; header lines `N atoms`,
//! `N atom types`, `xlo xhi`, `ylo yhi`, `zlo zhi` (other counts must be 0; a tilted box
//! `xy xz yz` is refused); then sections, each a keyword line, and its body of data lines:
//! `Atoms # sphere` with `id type diameter density x y z [ix iy iz]` per atom and an optional
//! `Velocities` with `id vx vy vz wx wy wz`. `Masses`, `Pair Coeffs` and `PairIJ Coeffs` are
//! skipped; any other section is refused. `#` starts a comment. Every error names the file
//! and the 1-based line (and the column of the bad field).

use std::collections::BTreeMap;
use std::io::Read;
use std::path::Path;

/// One atom of the `Atoms` section.
#[derive(Debug, Clone, PartialEq)]
pub struct Atom {
    pub id: u64,
    pub ty: u32,
    /// Diameter [m] and density [kg/m³] (SI units).
    pub diameter: f64,
    pub density: f64,
    pub x: [f64; 3],
    /// Image flags, when the line has them.
    pub image: Option<[i64; 3]>,
    /// Velocity [m/s] and angular velocity [rad/s] from `Velocities` (zero without one).
    pub v: [f64; 3],
    pub w: [f64; 3],
    /// Line of the atom in the file (1-based).
    pub line: usize,
}

/// A parsed data file.
#[derive(Debug, Clone, PartialEq)]
pub struct DataFile {
    pub title: String,
    pub atom_types: u32,
    /// (lo, hi) of x, y, z [m].
    pub bounds: [(f64, f64); 3],
    /// In the file's order.
    pub atoms: Vec<Atom>,
    pub has_velocities: bool,
}

/// The text of a plain or gzipped file.
pub fn read_text(path: &Path) -> Result<String, String> {
    let bytes = std::fs::read(path).map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    if bytes.starts_with(&[0x1f, 0x8b]) {
        let mut s = String::new();
        flate2::read::MultiGzDecoder::new(&bytes[..])
            .read_to_string(&mut s)
            .map_err(|e| format!("{}: not a readable gzip file of text: {e}", path.display()))?;
        Ok(s)
    } else {
        String::from_utf8(bytes).map_err(|e| format!("{}: not a text file: {e}", path.display()))
    }
}

/// Read and parse a data file.
pub fn read(path: &Path) -> Result<DataFile, String> {
    parse(&read_text(path)?, &path.display().to_string())
}

const SECTIONS_SKIPPED: [&str; 3] = ["Masses", "Pair Coeffs", "PairIJ Coeffs"];

/// Parse data file text; `file` names it in errors.
pub fn parse(text: &str, file: &str) -> Result<DataFile, String> {
    let at = |line: usize, msg: String| format!("{file}:{line}: {msg}");
    let lines: Vec<&str> = text.lines().collect();
    let title = lines
        .first()
        .map(|s| s.trim().to_string())
        .unwrap_or_default();
    let strip = |s: &str| -> String {
        match s.find('#') {
            Some(k) => s[..k].trim().to_string(),
            None => s.trim().to_string(),
        }
    };
    let (mut natoms, mut ntypes) = (None, None);
    let mut bounds: [Option<(f64, f64)>; 3] = [None; 3];
    let mut k = 1;
    // header: until the first section keyword
    while k < lines.len() {
        let l = strip(lines[k]);
        if l.is_empty() {
            k += 1;
            continue;
        }
        if l.starts_with(|c: char| c.is_ascii_alphabetic()) {
            break;
        }
        let words: Vec<&str> = l.split_whitespace().collect();
        let num = |i: usize| -> Result<f64, String> {
            let w = words[i];
            w.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    at(
                        k + 1,
                        format!(
                            "column {}: `{w}` is not a finite number",
                            col_of(lines[k], i)
                        ),
                    )
                })
        };
        // the keyword: the words after the count (1 number) or the bounds (2) or tilts (3)
        let numbers = words
            .iter()
            .take_while(|w| w.parse::<f64>().is_ok())
            .count();
        let rest = words[numbers.min(words.len())..].join(" ");
        match rest.as_str() {
            "atoms" | "atom types" if numbers != 1 => {
                return Err(at(k + 1, format!("expected `N {rest}`, found `{l}`")));
            }
            "atoms" | "atom types" => {
                let n: u64 = words[0].parse().map_err(|_| {
                    at(
                        k + 1,
                        format!("`{}` is not a count (a whole number ≥ 0)", words[0]),
                    )
                })?;
                if rest == "atoms" {
                    natoms = Some(n as usize);
                } else {
                    ntypes = Some(n as u32);
                }
            }
            "xlo xhi" | "ylo yhi" | "zlo zhi" => {
                if words.len() != 4 || numbers != 2 {
                    return Err(at(k + 1, format!("expected `LO HI {rest}`, found `{l}`")));
                }
                let (lo, hi) = (num(0)?, num(1)?);
                if hi <= lo {
                    return Err(at(k + 1, format!("{rest}: hi {hi} must exceed lo {lo}")));
                }
                bounds[usize::from(rest.as_bytes()[0] - b'x')] = Some((lo, hi));
            }
            "xy xz yz" => {
                return Err(at(
                    k + 1,
                    "a triclinic (tilted) box is not supported: granlift's box is orthogonal"
                        .into(),
                ));
            }
            _ => {
                let zero = words[0].parse::<u64>() == Ok(0);
                if !zero || words.len() < 2 {
                    return Err(at(
                        k + 1,
                        format!(
                            "unsupported header line `{l}` (allowed: N atoms, N atom types, LO HI xlo xhi / ylo yhi / zlo zhi, and zero counts of anything else)"
                        ),
                    ));
                }
            }
        }
        k += 1;
    }
    let natoms = natoms.ok_or_else(|| format!("{file}: the header has no `N atoms` line"))?;
    let ntypes = ntypes.ok_or_else(|| format!("{file}: the header has no `N atom types` line"))?;
    let mut b = [(0.0, 0.0); 3];
    for (d, name) in ["xlo xhi", "ylo yhi", "zlo zhi"].iter().enumerate() {
        b[d] = bounds[d].ok_or_else(|| format!("{file}: the header has no `LO HI {name}` line"))?;
    }
    let mut atoms: Vec<Atom> = Vec::new();
    let mut index: BTreeMap<u64, usize> = BTreeMap::new();
    let mut has_velocities = false;
    let mut seen_atoms = false;
    while k < lines.len() {
        let raw = lines[k];
        let l = strip(raw);
        if l.is_empty() {
            k += 1;
            continue;
        }
        let keyword = l.clone();
        let style = raw.find('#').map(|c| raw[c + 1..].trim().to_string());
        let header_line = k + 1;
        k += 1;
        // the section's data lines: up to the next line that starts with a letter
        let mut body: Vec<(usize, &str)> = Vec::new();
        while k < lines.len() {
            let s = strip(lines[k]);
            if s.starts_with(|c: char| c.is_ascii_alphabetic()) {
                break;
            }
            if !s.is_empty() {
                body.push((k + 1, lines[k]));
            }
            k += 1;
        }
        match keyword.as_str() {
            "Atoms" => {
                if let Some(st) = style.as_deref()
                    && !st.is_empty()
                    && st != "sphere"
                {
                    return Err(at(
                        header_line,
                        format!(
                            "`Atoms # {st}`: only atom_style sphere is read (id type diameter density x y z)"
                        ),
                    ));
                }
                if body.len() != natoms {
                    return Err(at(
                        header_line,
                        format!(
                            "the header says {natoms} atoms, the Atoms section has {} lines",
                            body.len()
                        ),
                    ));
                }
                for (line, text) in body {
                    let a = atom_line(text, line, ntypes, &at)?;
                    if index.insert(a.id, atoms.len()).is_some() {
                        return Err(at(line, format!("atom id {} appears twice", a.id)));
                    }
                    atoms.push(a);
                }
                seen_atoms = true;
            }
            "Velocities" => {
                if !seen_atoms {
                    return Err(at(
                        header_line,
                        "the Velocities section comes before the Atoms section".into(),
                    ));
                }
                if body.len() != natoms {
                    return Err(at(
                        header_line,
                        format!(
                            "the header says {natoms} atoms, the Velocities section has {} lines",
                            body.len()
                        ),
                    ));
                }
                for (line, text) in body {
                    let f = fields(text, 7, line, "id vx vy vz wx wy wz", &at)?;
                    let id = id_of(&f[0], line, text, &at)?;
                    let nums = floats(&f[1..], 1, line, text, &at)?;
                    let &slot = index.get(&id).ok_or_else(|| {
                        at(
                            line,
                            format!("velocity of atom id {id}, which Atoms does not list"),
                        )
                    })?;
                    atoms[slot].v = [nums[0], nums[1], nums[2]];
                    atoms[slot].w = [nums[3], nums[4], nums[5]];
                }
                has_velocities = true;
            }
            s if SECTIONS_SKIPPED.contains(&s) => {}
            s => {
                return Err(at(
                    header_line,
                    format!(
                        "section `{s}` is not supported (atom_style sphere files have Atoms and Velocities; Masses and Pair Coeffs are skipped)"
                    ),
                ));
            }
        }
    }
    if !seen_atoms {
        return Err(format!("{file}: no `Atoms # sphere` section"));
    }
    Ok(DataFile {
        title,
        atom_types: ntypes,
        bounds: b,
        atoms,
        has_velocities,
    })
}

/// 1-based column of the `i`-th whitespace-separated field of `line`.
fn col_of(line: &str, i: usize) -> usize {
    let mut n = 0;
    let mut inside = false;
    for (c, ch) in line.char_indices() {
        if ch.is_whitespace() {
            inside = false;
        } else if !inside {
            if n == i {
                return line[..c].chars().count() + 1;
            }
            n += 1;
            inside = true;
        }
    }
    line.chars().count() + 1
}

type At<'a> = dyn Fn(usize, String) -> String + 'a;

fn fields(text: &str, n: usize, line: usize, layout: &str, at: &At) -> Result<Vec<String>, String> {
    let body = text.split('#').next().unwrap_or("");
    let f: Vec<String> = body.split_whitespace().map(str::to_string).collect();
    if f.len() != n {
        return Err(at(
            line,
            format!("expected {n} fields ({layout}), found {}", f.len()),
        ));
    }
    Ok(f)
}

fn id_of(w: &str, line: usize, text: &str, at: &At) -> Result<u64, String> {
    w.parse::<u64>().ok().filter(|&i| i > 0).ok_or_else(|| {
        at(
            line,
            format!(
                "column {}: atom id `{w}` is not a whole number ≥ 1",
                col_of(text, 0)
            ),
        )
    })
}

fn floats(
    ws: &[String],
    first: usize,
    line: usize,
    text: &str,
    at: &At,
) -> Result<Vec<f64>, String> {
    ws.iter()
        .enumerate()
        .map(|(i, w)| {
            w.parse::<f64>()
                .ok()
                .filter(|v| v.is_finite())
                .ok_or_else(|| {
                    at(
                        line,
                        format!(
                            "column {}: `{w}` is not a finite number",
                            col_of(text, first + i)
                        ),
                    )
                })
        })
        .collect()
}

fn atom_line(text: &str, line: usize, ntypes: u32, at: &At) -> Result<Atom, String> {
    let body = text.split('#').next().unwrap_or("");
    let n = body.split_whitespace().count();
    let layout = "id type diameter density x y z [ix iy iz]";
    let f = match n {
        7 | 10 => fields(text, n, line, layout, at)?,
        5 | 8 => {
            return Err(at(
                line,
                format!(
                    "{n} fields: this looks like atom_style atomic (id type x y z); expected atom_style sphere ({layout})"
                ),
            ));
        }
        _ => {
            return Err(at(
                line,
                format!("expected 7 or 10 fields ({layout}), found {n}"),
            ));
        }
    };
    let id = id_of(&f[0], line, text, at)?;
    let ty = f[1]
        .parse::<u32>()
        .ok()
        .filter(|&t| t >= 1 && t <= ntypes)
        .ok_or_else(|| {
            at(
                line,
                format!(
                    "column {}: atom type `{}` is not in 1..={ntypes} (the header's atom types)",
                    col_of(text, 1),
                    f[1]
                ),
            )
        })?;
    let nums = floats(&f[2..7], 2, line, text, at)?;
    for (i, what) in [(0, "diameter"), (1, "density")] {
        if nums[i] <= 0.0 {
            return Err(at(
                line,
                format!(
                    "column {}: the {what} of atom {id} must be > 0, found {}",
                    col_of(text, 2 + i),
                    nums[i]
                ),
            ));
        }
    }
    let image = if n == 10 {
        let mut im = [0i64; 3];
        for d in 0..3 {
            im[d] = f[7 + d].parse::<i64>().map_err(|_| {
                at(
                    line,
                    format!(
                        "column {}: image flag `{}` is not a whole number",
                        col_of(text, 7 + d),
                        f[7 + d]
                    ),
                )
            })?;
        }
        Some(im)
    } else {
        None
    };
    Ok(Atom {
        id,
        ty,
        diameter: nums[0],
        density: nums[1],
        x: [nums[2], nums[3], nums[4]],
        image,
        v: [0.0; 3],
        w: [0.0; 3],
        line,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const GOOD: &str = "title\n\n2 atoms\n1 atom types\n\n0 1 xlo xhi\n0 2 ylo yhi\n0 1 zlo zhi\n\nAtoms # sphere\n\n2 1 0.1 2500 0.5 0.5 0.5 0 0 0\n1 1 0.1 2500 0.2 0.3 0.4\n\nVelocities\n\n1 1 2 3 4 5 6\n2 0 0 0 0 0 0\n";

    #[test]
    fn a_sphere_file_is_read_with_velocities_by_id() {
        let d = parse(GOOD, "f").unwrap();
        assert_eq!(d.atoms.len(), 2);
        assert_eq!(d.atoms[1].id, 1);
        assert_eq!(d.atoms[1].v, [1.0, 2.0, 3.0]);
        assert_eq!(d.atoms[1].w, [4.0, 5.0, 6.0]);
        assert_eq!(d.atoms[0].image, Some([0, 0, 0]));
        assert_eq!(d.atoms[1].line, 13);
        assert_eq!(d.bounds[1], (0.0, 2.0));
        assert!(d.has_velocities);
    }

    /// Each malformation gives an error with the file and line (and column where a field is
    /// bad).
    #[test]
    fn malformed_files_name_the_line() {
        let cases = [
            (
                GOOD.replace("0.2 0.3 0.4", "0.2 nan 0.4"),
                "f:13: column 18",
            ),
            (
                GOOD.replace("0.2 0.3 0.4", "0.2 0.3"),
                "f:13: expected 7 or 10",
            ),
            (
                GOOD.replace("2 1 0.1 2500 0.5", "2 3 0.1 2500 0.5"),
                "f:12: column 3: atom type",
            ),
            (
                GOOD.replace("Atoms # sphere", "Atoms # atomic"),
                "f:10: `Atoms # atomic`",
            ),
            (
                GOOD.replace("2 atoms", "3 atoms"),
                "f:10: the header says 3 atoms",
            ),
            (
                GOOD.replace("1 1 2 3 4 5 6", "7 1 2 3 4 5 6"),
                "f:17: velocity of atom id 7",
            ),
            (
                GOOD.replace("0 2 ylo yhi", "2 0 ylo yhi"),
                "f:7: ylo yhi: hi 0",
            ),
            (
                GOOD.replace("0 1 zlo zhi", "0 1 zlo zhi\n0 0 0 xy xz yz"),
                "f:9: a triclinic",
            ),
            (
                GOOD.replace("1 atom types", "1 atom types\n3 bonds"),
                "f:5: unsupported header",
            ),
            (GOOD.replace("Velocities", "Bonds"), "f:15: section `Bonds`"),
            (
                GOOD.replace("0.1 2500 0.2", "-0.1 2500 0.2"),
                "f:13: column 5: the diameter",
            ),
        ];
        for (text, want) in cases {
            let e = parse(&text, "f").unwrap_err();
            assert!(e.starts_with(want), "want `{want}`, got `{e}`");
        }
    }
}
