//! A problem with a scene, as validation reports it (file, field path, message, help): the
//! type the scene's own checks and the contact sub-models' validation (`contact`)
//! both return, so that neither depends on the other.

/// Error or warning.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Severity {
    Error,
    Warning,
}

/// One problem with a scene.
#[derive(Debug, Clone)]
pub struct Issue {
    pub severity: Severity,
    /// Field path, e.g. `["contact", "normal", "k_n"]` or `["species[1]", "diameter"]`.
    pub path: Vec<String>,
    pub message: String,
    pub help: Option<String>,
}
