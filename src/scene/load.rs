//! Reading a scene file: RON parsing with spanned errors, then the validation pass.
//!
//! Every error names the file, line and column, shows the offending line, says what was
//! expected and what is allowed. Nothing here panics on bad input.

use super::locate::locate;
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

/// Read, parse and validate a scene file. Warnings are returned beside the scene.
pub fn load(path: &Path) -> Result<(Scene, SceneSource, Vec<String>), SceneError> {
    let text = std::fs::read_to_string(path).map_err(|e| {
        SceneError::plain(format!("cannot read scene file {}: {e}", path.display()))
    })?;
    load_text(path, text)
}

/// Parse and validate scene text that came from `path`.
pub fn load_text(
    path: &Path,
    text: String,
) -> Result<(Scene, SceneSource, Vec<String>), SceneError> {
    let src = SceneSource {
        path: path.to_path_buf(),
        text,
    };
    let scene = parse(&src)?;
    let issues = validate(&scene);
    let (errors, warnings): (Vec<Issue>, Vec<Issue>) = issues
        .into_iter()
        .partition(|i| i.severity == Severity::Error);
    if !errors.is_empty() {
        let mut rendered: Vec<SceneError> = errors.iter().map(|i| issue_error(&src, i)).collect();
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
    let warnings = warnings.iter().map(|w| render_warning(&src, w)).collect();
    Ok((scene, src, warnings))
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

fn ron_error(src: &SceneSource, e: &ron::error::SpannedError) -> SceneError {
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

fn issue_error(src: &SceneSource, issue: &Issue) -> SceneError {
    let span = issue_span(src, issue);
    let at = match span {
        Some((s, _)) => {
            let (l, c) = line_col(&src.text, s);
            format!("{}:{l}:{c}", src.path.display())
        }
        None => src.path.display().to_string(),
    };
    SceneError {
        message: format!("{at}: {}: {}", issue.path.join("."), issue.message),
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
