//! Scenes: the RON schema, parsing with spanned errors, validation, and resolution into the
//! numbers the engine runs on.

pub mod derived;
pub mod finite;
pub mod intruder_lattice;
pub mod load;
pub mod locate;
pub mod memory;
pub mod overrides;
pub mod resolve;
pub mod schema;
pub mod validate;

pub use load::{LoadOptions, SceneError, SceneSource, load, load_text, load_text_with, load_with};
pub use resolve::{Model, resolve};
pub use schema::*;

/// The scene as RON text with every default filled in (what a run writes to `scene.ron`).
pub fn to_ron(scene: &Scene) -> String {
    let cfg = ron::ser::PrettyConfig::new()
        .depth_limit(6)
        .struct_names(true);
    ron::ser::to_string_pretty(scene, cfg)
        .unwrap_or_else(|e| format!("// cannot serialise scene: {e}"))
}
