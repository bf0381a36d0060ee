//! Reading a scene file: RON parsing with spanned errors, then the validation pass.
//!
//! Every error names the file, line and column, shows the offending line, says what was
//! expected and what is allowed. Nothing here panics on bad input.

use super::locate::locate;
use super::memory;
use super::overrides::{self, Override, Patch};
use super::schema::Scene;
use super::validate::{Issue, Severity, validate};
use miette::{Diagnostic, NamedSource, SourceSpan};
use std::path::{Path, PathBuf};

/// A scene file's text, kept to point errors at it.
#[derive(Debug, Clone)]
pub struct SceneSource {
    pub path: PathBuf,
    pub text: String,
}

/// An error in a scene file, rendered by miette with the offending line.
#[derive(Debug, thiserror::Error, Diagnostic)]
#[error("{message}")]
pub struct SceneError {
    pub message: String,
    #[source_code]
    pub src: Option<NamedSource<String>>,
    #[label("{label}")]
    pub span: Option<SourceSpan>,
    pub label: String,
    #[help]
    pub help: Option<String>,
    /// Further problems found in the same pass.
    #[related]
    pub others: Vec<SceneError>,
}

impl SceneError {
    fn plain(message: String) -> Self {
        SceneError {
            message,
            src: None,
            span: None,
            label: String::new(),
            help: None,
            others: vec![],
        }
    }
}

/// Options every granlift scene is parsed with: `Some(...)` may be omitted around optional
/// values (`intruder: Intruder(...)` works as well as `intruder: Some(Intruder(...))`).
pub fn ron_options() -> ron::Options {
    ron::Options::default().with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
}

/// Parse a scene from text without validating it.
pub fn parse(src: &SceneSource) -> Result<Scene, SceneError> {
    ron_options()
        .from_str::<Scene>(&src.text)
        .map_err(|e| ron_error(src, &e))
}

/// What a command adds to a scene file: `--set` overrides and the memory override.
#[derive(Debug, Clone, Default, PartialEq)]
pub struct LoadOptions {
    /// `key=value` arguments of `--set`, applied in order.
    pub sets: Vec<String>,
    /// Skip the check of the estimated memory against the machine's (`--allow-large`).
    pub allow_large: bool,
}

/// Read, parse and validate a scene file. Warnings are returned beside the scene.
pub fn load(path: &Path) -> Result<(Scene, SceneSource, Vec<String>), SceneError> {
    load_with(path, &LoadOptions::default())
}

/// [`load`] with `--set` overrides and `--allow-large`.
pub fn load_with(
    path: &Path,
    opts: &LoadOptions,
) -> Result<(Scene, SceneSource, Vec<String>), SceneError> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        SceneError::plain(format!("cannot read scene file {}: {e}", path.display()))
    })?;
    load_text_with(path, text, opts)
}

/// Parse and validate scene text that came from `path`.
pub fn load_text(
    path: &Path,
    text: String,
) -> Result<(Scene, SceneSource, Vec<String>), SceneError> {
    load_text_with(path, text, &LoadOptions::default())
}

/// A file's text with the `--set` overrides applied, and where each landed.
pub struct Patched {
    pub src: SceneSource,
    pub overrides: Vec<Override>,
    pub patches: Vec<Patch>,
}

/// Apply `sets` to `text`; an unreadable argument or a key that leads nowhere is an error
/// naming the argument.
pub fn patch(path: &Path, text: String, sets: &[String]) -> Result<Patched, SceneError> {
    let mut overrides = vec![];
    for a in sets {
        overrides.push(overrides::parse(a).map_err(|m| set_error(a, &m, None))?);
    }
    let (text, patches) = overrides::apply(&text, &overrides)
        .map_err(|(k, m)| set_error(&overrides[k].arg, &m, None))?;
    Ok(Patched {
        src: SceneSource {
            path: path.to_path_buf(),
            text,
        },
        overrides,
        patches,
    })
}

/// Parse and validate scene text that came from `path`, with `--set` overrides.
pub fn load_text_with(
    path: &Path,
    text: String,
    opts: &LoadOptions,
) -> Result<(Scene, SceneSource, Vec<String>), SceneError> {
    let p = patch(path, text, &opts.sets)?;
    let scene = parse(&p.src).map_err(|e| attribute_parse_error(e, &p))?;
    let mut issues = validate(&scene);
    if !issues.iter().any(|i| i.severity == Severity::Error)
        && let Some(i) = memory::check(&scene, memory::machine_bytes(), opts.allow_large)
    {
        issues.push(i);
    }
    let warnings = report(&p, issues)?;
    Ok((scene, p.src, warnings))
}

/// The errors among `issues` as one spanned error (the first, the others related), or the
/// rendered warnings.
pub fn report(p: &Patched, issues: Vec<Issue>) -> Result<Vec<String>, SceneError> {
    let (errors, warnings): (Vec<Issue>, Vec<Issue>) = issues
        .into_iter()
        .partition(|i| i.severity == Severity::Error);
    if !errors.is_empty() {
        let mut rendered: Vec<SceneError> = errors.iter().map(|i| issue_error(p, i)).collect();
        let mut first = rendered.remove(0);
        if !rendered.is_empty() {
            first.message = format!(
                "{} (and {} more problem(s) below)",
                first.message,
                rendered.len()
            );
        }
        first.others = rendered;
        return Err(first);
    }
    Ok(warnings.iter().map(|w| render_warning(&p.src, w)).collect())
}

/// An error about a `--set` argument, shown with the argument as its source.
fn set_error(arg: &str, message: &str, help: Option<String>) -> SceneError {
    let eq = arg.find('=').map_or(0, |e| e + 1);
    SceneError {
        message: format!("--set {arg}: {message}"),
        src: Some(NamedSource::new("--set", arg.to_string())),
        span: Some(SourceSpan::new(eq.into(), (arg.len() - eq).max(1))),
        label: message.to_string(),
        help,
        others: vec![],
    }
}

/// The override (if any) an error at bytes `span` of the patched text, or about field
/// `path`, came from.
fn override_of(p: &Patched, span: Option<(usize, usize)>, path: Option<&str>) -> Option<usize> {
    if let Some(path) = path {
        // the issue's field is the override's key, lies inside it or contains it
        let hit = p.overrides.iter().rposition(|o| {
            path == o.key
                || path.starts_with(&format!("{}.", o.key))
                || path.starts_with(&format!("{}[", o.key))
        });
        if hit.is_some() {
            return hit;
        }
    }
    span.and_then(|(s, e)| overrides::origin(&p.patches, s, e))
}

/// A parse error inside a patched region is the `--set` argument's.
pub fn attribute_parse_error(e: SceneError, p: &Patched) -> SceneError {
    // the parser may point just before a value (at the `:` or the blank after it)
    let span = e.span.map(|s| {
        let skip = p.src.text[s.offset().min(p.src.text.len())..]
            .find(|c: char| !(c.is_whitespace() || c == ':'))
            .unwrap_or(0);
        (s.offset() + skip, s.offset() + skip + s.len())
    });
    let Some(k) = override_of(p, span, None) else {
        return e;
    };
    // drop the `path:line:col: ` prefix of the file
    let what = e
        .message
        .strip_prefix(&p.src.path.display().to_string())
        .and_then(|r| r.splitn(4, ':').nth(3))
        .map(|r| r.trim_start().to_string())
        .unwrap_or(e.message.clone());
    set_error(&p.overrides[k].arg, &what, e.help)
}

fn named(src: &SceneSource) -> NamedSource<String> {
    NamedSource::new(src.path.display().to_string(), src.text.clone())
}

/// Byte offset of a 1-based (line, column) position, columns counted in characters.
pub fn offset_of(text: &str, line: usize, col: usize) -> usize {
    let mut off = 0;
    for (i, l) in text.split_inclusive('\n').enumerate() {
        if i + 1 == line {
            let within: usize = l
                .chars()
                .take(col.saturating_sub(1))
                .map(char::len_utf8)
                .sum();
            return (off + within).min(text.len());
        }
        off += l.len();
    }
    text.len()
}

/// 1-based (line, column) of a byte offset.
pub fn line_col(text: &str, offset: usize) -> (usize, usize) {
    let before = &text[..offset.min(text.len())];
    let line = before.matches('\n').count() + 1;
    let col = before
        .rsplit('\n')
        .next()
        .map(|s| s.chars().count())
        .unwrap_or(0)
        + 1;
    (line, col)
}

fn suggest(found: &str, expected: &[&str]) -> Option<String> {
    expected
        .iter()
        .map(|e| (strsim::jaro_winkler(found, e), *e))
        .filter(|(s, _)| *s > 0.8)
        .max_by(|a, b| a.0.total_cmp(&b.0))
        .map(|(_, e)| e.to_string())
}

pub fn ron_error(src: &SceneSource, e: &ron::error::SpannedError) -> SceneError {
    use ron::error::Error as E;
    let start = offset_of(&src.text, e.span.start.line, e.span.start.col);
    let end = offset_of(&src.text, e.span.end.line, e.span.end.col).max(start);
    let (line, col) = (e.span.start.line, e.span.start.col);
    let list = |xs: &[&str]| {
        xs.iter()
            .map(|x| format!("`{x}`"))
            .collect::<Vec<_>>()
            .join(", ")
    };
    let (what, label, help) = match &e.code {
        E::NoSuchStructField {
            expected,
            found,
            outer,
        } => {
            let within = outer
                .as_deref()
                .map(|o| format!(" in `{o}`"))
                .unwrap_or_default();
            let mut help = format!("allowed fields{within}: {}", list(expected));
            if let Some(s) = suggest(found, expected) {
                help = format!("did you mean `{s}`? {help}");
            }
            (
                format!("unknown field `{found}`{within}"),
                "unknown field".to_string(),
                Some(help),
            )
        }
        E::NoSuchEnumVariant {
            expected,
            found,
            outer,
        } => {
            let within = outer
                .as_deref()
                .map(|o| format!(" for `{o}`"))
                .unwrap_or_default();
            let mut help = format!("allowed{within}: {}", list(expected));
            if let Some(s) = suggest(found, expected) {
                help = format!("did you mean `{s}`? {help}");
            }
            (
                format!("unknown variant `{found}`{within}"),
                "unknown variant".to_string(),
                Some(help),
            )
        }
        E::MissingStructField { field, outer } => {
            let within = outer
                .as_deref()
                .map(|o| format!(" `{o}`"))
                .unwrap_or_default();
            (
                format!("missing field `{field}` in{within}"),
                "this struct ends without it".to_string(),
                Some(format!(
                    "add `{field}: ...` (see the README's scene reference for its units)"
                )),
            )
        }
        E::DuplicateStructField { field, .. } => (
            format!("field `{field}` is given twice"),
            "second occurrence".to_string(),
            None,
        ),
        E::InvalidValueForType { expected, found } => (
            format!("expected {expected}, found {found}"),
            format!("expected {expected}"),
            None,
        ),
        other => (other.to_string(), "here".to_string(), None),
    };
    SceneError {
        message: format!("{}:{line}:{col}: {what}", src.path.display()),
        src: Some(named(src)),
        span: Some(SourceSpan::new(start.into(), (end - start).max(1))),
        label,
        help,
        others: vec![],
    }
}

fn issue_span(src: &SceneSource, issue: &Issue) -> Option<(usize, usize)> {
    let path: Vec<&str> = issue.path.iter().map(String::as_str).collect();
    locate(&src.text, &path)
}

/// A validation issue as a spanned error: at its field in the file, or at the `--set`
/// argument that gave the field its value.
pub fn issue_error(p: &Patched, issue: &Issue) -> SceneError {
    let src = &p.src;
    let span = issue_span(src, issue);
    let key = issue.path.join(".");
    if let Some(k) = override_of(p, span, Some(&key)) {
        let mut e = set_error(
            &p.overrides[k].arg,
            &format!("{key}: {}", issue.message),
            issue.help.clone(),
        );
        e.label = issue.message.clone();
        return e;
    }
    let at = match span {
        Some((s, _)) => {
            let (l, c) = line_col(&src.text, s);
            format!("{}:{l}:{c}", src.path.display())
        }
        None => src.path.display().to_string(),
    };
    SceneError {
        message: format!("{at}: {key}: {}", issue.message),
        src: Some(named(src)),
        span: span.map(|(s, e)| SourceSpan::new(s.into(), (e - s).max(1))),
        label: issue.message.clone(),
        help: issue.help.clone(),
        others: vec![],
    }
}

fn render_warning(src: &SceneSource, issue: &Issue) -> String {
    let at = match issue_span(src, issue) {
        Some((s, _)) => {
            let (l, c) = line_col(&src.text, s);
            format!("{}:{l}:{c}", src.path.display())
        }
        None => src.path.display().to_string(),
    };
    match &issue.help {
        Some(h) => format!(
            "warning: {at}: {}: {} ({h})",
            issue.path.join("."),
            issue.message
        ),
        None => format!("warning: {at}: {}: {}", issue.path.join("."), issue.message),
    }
}
