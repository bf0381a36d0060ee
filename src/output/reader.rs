//! Strict readers of granlift's own outputs, used by every command that reads them back
//! (`lift`, `plot`, the sweep's collection): CSV tables (`#` comment lines, a column header
//! line, rows of numbers) and JSON documents.
//!
//! A malformed or missing value is an error naming the file, the line and the column (the
//! 1-based character position of the field, and the column's name) and what was found —
//! never a NaN, a zero or a skipped row. What counts as a number is what Rust's `f64` parser
//! reads, so the `NaN` and `inf` that granlift itself writes for an undefined figure are
//! values (they are not malformed); an empty field, a word, or a row with fewer or more
//! fields than the header are errors. Empty lines are ignored.

use serde::de::DeserializeOwned;
use std::path::{Path, PathBuf};

/// A CSV table of numbers.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    pub path: PathBuf,
    /// Column names, from the header line.
    pub columns: Vec<String>,
    /// One entry per data row, each with one value per column.
    pub rows: Vec<Vec<f64>>,
    /// The 1-based line number of each row in the file.
    pub lines: Vec<usize>,
}

impl Table {
    /// Read a table; every row must have a number in every column.
    pub fn read(path: &Path) -> Result<Table, String> {
        let text = std::fs::read_to_string(path)
            .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
        Table::parse(path, &text)
    }

    /// Read a table that a run may not have written: `None` when the file does not exist,
    /// an error when it exists and is malformed.
    pub fn read_if_present(path: &Path) -> Result<Option<Table>, String> {
        if !path.exists() {
            return Ok(None);
        }
        Table::read(path).map(Some)
    }

    /// Parse the text of a table (`path` names it in errors).
    pub fn parse(path: &Path, text: &str) -> Result<Table, String> {
        let at = |line: usize, col: usize, what: String| {
            format!("{}:{line}:{col}: {what}", path.display())
        };
        let mut lines = text
            .lines()
            .enumerate()
            .map(|(k, l)| (k + 1, l.strip_suffix('\r').unwrap_or(l)))
            .filter(|(_, l)| !l.starts_with('#') && !l.trim().is_empty());
        let Some((head_line, head)) = lines.next() else {
            return Err(format!(
                "{}: no column header line (the file is empty or has only # comments)",
                path.display()
            ));
        };
        let columns: Vec<String> = head.split(',').map(|s| s.trim().to_string()).collect();
        for (k, c) in columns.iter().enumerate() {
            if c.is_empty() {
                return Err(at(
                    head_line,
                    field_start(head, k),
                    format!("column {} of the header has no name", k + 1),
                ));
            }
        }
        let mut rows = vec![];
        let mut numbers = vec![];
        for (n, line) in lines {
            let fields: Vec<&str> = line.split(',').collect();
            if fields.len() > columns.len() {
                return Err(at(
                    n,
                    field_start(line, columns.len()),
                    format!(
                        "{} fields, but the header has {} columns (the last is `{}`)",
                        fields.len(),
                        columns.len(),
                        columns[columns.len() - 1]
                    ),
                ));
            }
            let mut row = Vec::with_capacity(columns.len());
            for (k, name) in columns.iter().enumerate() {
                let Some(f) = fields.get(k) else {
                    return Err(at(
                        n,
                        line.chars().count() + 1,
                        format!(
                            "missing value for column {} `{name}` (the row ends after {} of {} fields)",
                            k + 1,
                            fields.len(),
                            columns.len()
                        ),
                    ));
                };
                let v = f.trim();
                let col = field_start(line, k);
                if v.is_empty() {
                    return Err(at(
                        n,
                        col,
                        format!("missing value for column {} `{name}` (empty field)", k + 1),
                    ));
                }
                let x = v.parse::<f64>().map_err(|_| {
                    at(
                        n,
                        col,
                        format!("`{v}` in column {} `{name}` is not a number", k + 1),
                    )
                })?;
                row.push(x);
            }
            rows.push(row);
            numbers.push(n);
        }
        Ok(Table {
            path: path.to_path_buf(),
            columns,
            rows,
            lines: numbers,
        })
    }

    /// Whether the table has a column.
    pub fn has(&self, name: &str) -> bool {
        self.columns.iter().any(|c| c == name)
    }

    /// The index of a column; an error naming the file and the columns it has.
    pub fn index(&self, name: &str) -> Result<usize, String> {
        self.columns.iter().position(|c| c == name).ok_or_else(|| {
            format!(
                "{}: no column `{name}` (it has: {})",
                self.path.display(),
                self.columns.join(", ")
            )
        })
    }

    /// The values of a column, one per row.
    pub fn column(&self, name: &str) -> Result<Vec<f64>, String> {
        let k = self.index(name)?;
        Ok(self.rows.iter().map(|r| r[k]).collect())
    }
}

/// The 1-based character column where field `k` of `line` starts.
fn field_start(line: &str, k: usize) -> usize {
    let mut col = 1;
    for (i, f) in line.split(',').enumerate() {
        if i == k {
            return col;
        }
        col += f.chars().count() + 1;
    }
    col
}

/// Read a JSON document as `T`; a syntax error, a missing field or a value of the wrong
/// type is an error with the file, line and column (serde_json's position).
pub fn read_json<T: DeserializeOwned>(path: &Path) -> Result<T, String> {
    let text = std::fs::read_to_string(path)
        .map_err(|e| format!("cannot read {}: {e}", path.display()))?;
    serde_json::from_str(&text).map_err(|e| {
        format!(
            "{}:{}:{}: {}",
            path.display(),
            e.line(),
            e.column(),
            // serde_json appends " at line L column C" itself; the position leads instead
            e.to_string()
                .rsplit_once(" at line ")
                .map_or(e.to_string(), |(m, _)| m.to_string())
        )
    })
}

/// [`read_json`] of a file a run may not have written (`None` when it does not exist).
pub fn read_json_if_present<T: DeserializeOwned>(path: &Path) -> Result<Option<T>, String> {
    if !path.exists() {
        return Ok(None);
    }
    read_json(path).map(Some)
}

/// A number field of a JSON object: `Ok(None)` for `null` (granlift writes an undefined
/// figure so) and, unless `required`, for an absent key; an error for an absent required key
/// or a value that is not a number.
pub fn f64_field(
    doc: &serde_json::Value,
    key: &str,
    path: &Path,
    required: bool,
) -> Result<Option<f64>, String> {
    match doc.get(key) {
        None if required => Err(format!("{}: no field `{key}`", path.display())),
        None | Some(serde_json::Value::Null) => Ok(None),
        Some(v) => v.as_f64().map(Some).ok_or_else(|| {
            format!(
                "{}: field `{key}` is {v}, which is not a number",
                path.display()
            )
        }),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn parse(text: &str) -> Result<Table, String> {
        Table::parse(Path::new("t.csv"), text)
    }

    #[test]
    fn a_well_formed_table_is_read_with_its_line_numbers() {
        let t = parse("# granlift\n# more\nt_s,x\n0,1.5\n\n1e-3,NaN\n").unwrap();
        assert_eq!(t.columns, ["t_s", "x"]);
        assert_eq!(t.lines, [4, 6]);
        assert_eq!(t.column("t_s").unwrap(), [0.0, 1e-3]);
        assert!(
            t.column("x").unwrap()[1].is_nan(),
            "granlift's own NaN is a value"
        );
        let e = t.column("y").unwrap_err();
        assert!(e.contains("no column `y`") && e.contains("t_s, x"), "{e}");
    }

    #[test]
    fn every_malformed_value_names_file_line_column_and_name() {
        for (text, want) in [
            (
                "a,b\n1,abc\n",
                "t.csv:2:3: `abc` in column 2 `b` is not a number",
            ),
            (
                "a,b\n1,\n",
                "t.csv:2:3: missing value for column 2 `b` (empty field)",
            ),
            ("a,b\n1\n", "t.csv:2:2: missing value for column 2 `b`"),
            (
                "a,b\n1,2,3\n",
                "t.csv:2:5: 3 fields, but the header has 2 columns",
            ),
            ("a,,c\n", "t.csv:1:3: column 2 of the header has no name"),
            ("# only\n", "t.csv: no column header line"),
        ] {
            let e = parse(text).unwrap_err();
            assert!(e.starts_with(want), "{text:?}: {e}");
        }
    }

    #[test]
    fn json_errors_carry_line_and_column() {
        let d = std::env::temp_dir().join(format!("granlift-reader-{}", std::process::id()));
        std::fs::create_dir_all(&d).unwrap();
        let p = d.join("s.json");
        std::fs::write(&p, "{\n  \"steps\": 12,\n  \"x\": 1.5.3\n}\n").unwrap();
        let e = read_json::<serde_json::Value>(&p).unwrap_err();
        assert!(e.contains("s.json:3:"), "{e}");
        std::fs::write(&p, "{\"a\": null, \"b\": \"x\", \"c\": 2.5}").unwrap();
        let v: serde_json::Value = read_json(&p).unwrap();
        assert_eq!(f64_field(&v, "a", &p, true).unwrap(), None);
        assert_eq!(f64_field(&v, "c", &p, true).unwrap(), Some(2.5));
        assert_eq!(f64_field(&v, "z", &p, false).unwrap(), None);
        assert!(
            f64_field(&v, "z", &p, true)
                .unwrap_err()
                .contains("no field `z`")
        );
        assert!(
            f64_field(&v, "b", &p, false)
                .unwrap_err()
                .contains("not a number")
        );
        assert!(
            read_json_if_present::<serde_json::Value>(&d.join("no.json"))
                .unwrap()
                .is_none()
        );
        let _ = std::fs::remove_dir_all(&d);
    }
}
