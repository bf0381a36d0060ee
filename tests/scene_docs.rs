//! docs/scenes.md cannot drift from the schema: every field of every struct and enum
//! variant of the schema (`src/scene/schema/`, and the contact models' registration lines
//! in `src/contact/registry.rs`), and every field of the sweep file
//! (`src/app/sweep/file.rs`), is named in it as `` `field` `` or inside a `Type(field, ...)`
//! signature.

use std::path::Path;

fn read(p: &str) -> String {
    let path = Path::new(env!("CARGO_MANIFEST_DIR")).join(p);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

/// `pub name:` fields and `Variant { a: f64, b: f64 }` variant fields of a Rust source.
fn fields(src: &str) -> Vec<String> {
    let mut out = vec![];
    for line in src.lines() {
        let t = line.trim();
        if let Some(rest) = t.strip_prefix("pub ")
            && let Some((name, _)) = rest.split_once(':')
            && !name.contains(' ')
            && !name.contains('(')
        {
            out.push(name.to_string());
        }
        // enum variants with fields: `Hertz { k_n: f64 },`
        if let (Some(a), Some(b)) = (t.find('{'), t.rfind('}'))
            && a < b
            && t[..a].trim().chars().all(|c| c.is_ascii_alphanumeric())
        {
            for f in t[a + 1..b].split(',') {
                if let Some((name, _)) = f.split_once(':') {
                    out.push(name.trim().to_string());
                }
            }
        }
    }
    out
}

fn named(doc: &str, field: &str) -> bool {
    doc.contains(&format!("`{field}`"))
        || doc.contains(&format!("({field},"))
        || doc.contains(&format!(", {field},"))
        || doc.contains(&format!(", {field})"))
        || doc.contains(&format!("({field})"))
        || doc.contains(&format!("`{field}:"))
}

#[test]
fn every_schema_field_is_in_docs_scenes_md() {
    let doc = read("docs/scenes.md");
    // the schema's files, one per section, in name order
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("src/scene/schema");
    let mut files: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("{}: {e}", dir.display()))
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|x| x == "rs"))
        .collect();
    files.sort();
    let all: String = files
        .iter()
        .map(|p| std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display())))
        .collect();
    let mut schema = fields(&all);
    // the contact models' fields, one registration line each: `Hertz { k_n } => file::Model,`
    for line in read("src/contact/registry.rs").lines() {
        let t = line.trim();
        if let (Some(a), Some(b)) = (t.find('{'), t.find("} =>"))
            && a < b
            && t[..a].trim().chars().all(|c| c.is_ascii_alphanumeric())
        {
            schema.extend(t[a + 1..b].split(',').map(|f| f.trim().to_string()));
        }
    }
    assert!(
        schema.len() > 60,
        "only {} schema fields found",
        schema.len()
    );
    for must in [
        "lx",
        "k_n",
        "gamma_t",
        "mu_r",
        "histogram_bin_pa",
        "max_overlap_d",
    ] {
        assert!(
            schema.iter().any(|f| f == must),
            "{must} not found by the scan"
        );
    }
    let sweep_src = read("src/app/sweep/file.rs");
    let start = sweep_src
        .find("pub struct Sweep {")
        .expect("the Sweep struct");
    let end = start + sweep_src[start..].find("\n}").unwrap();
    let sweep = fields(&sweep_src[start..end]);
    assert!(sweep.len() >= 14, "only {} sweep fields", sweep.len());
    let missing: Vec<&String> = schema
        .iter()
        .chain(&sweep)
        .filter(|f| !named(&doc, f))
        .collect();
    assert!(
        missing.is_empty(),
        "fields not in docs/scenes.md: {missing:?}"
    );
    // the README section the lead pastes is there and short
    let a = doc.find("<!-- README -->").expect("the README section");
    let b = doc.find("<!-- /README -->").expect("its end");
    assert!(
        doc[a..b].lines().count() <= 16,
        "the README section is too long"
    );
}
