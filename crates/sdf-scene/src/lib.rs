//! # sdf-scene: scene files in RON
//!
//! A text format for the same scene model the chapters build in code
//! ([`sdf_core::scene::Scene`]: shapes, materials, lights, camera, effects, march settings).
//! [`parse`] reads a file's text, checks every value against a stated limit (errors carry the
//! line, column and field path, see [`SceneError`]) and compiles the shape tree into a
//! [`Program`]: a flat instruction list evaluated by one `match` loop with fixed-size stacks,
//! no allocation per evaluation. `Program` implements [`sdf_core::Sdf`] with materials, so a
//! file renders through the same [`sdf_core::render::SceneShader`] as the chapters.
//!
//! The format, with an example of every feature, is in `docs/scene-format.md`.

// `!(x > 0.0)` is written on purpose: unlike `x <= 0.0` it is also true for NaN.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod build;
pub mod error;
pub mod format;
pub mod program;
pub mod spans;

use std::path::Path;

use sdf_core::camera::OrbitCamera;
use sdf_core::scene::Scene;

pub use error::SceneError;
pub use program::Program;

/// Largest scene file accepted, in bytes (1 MiB).
pub const MAX_TEXT_BYTES: usize = 1 << 20;
/// Deepest nesting of brackets the RON parser follows.
pub const RECURSION_LIMIT: usize = 96;

/// A loaded scene file: the scene model with its compiled distance function.
#[derive(Clone, Debug)]
pub struct SceneFile {
    /// The scene, ready for `sdf_core::render::SceneShader`.
    pub scene: Scene<Program>,
    /// The camera as an orbit (the window turns it with the mouse).
    pub orbit: OrbitCamera,
    /// Material names by id (`material_names[0]` is `default`).
    pub material_names: Vec<String>,
    /// The image size the file asks for, if any (checked against the limits).
    pub resolution: Option<(u32, u32)>,
}

/// Parse, check and compile the scene file `text`.
///
/// # Errors
/// A [`SceneError`] with line, column and, for a bad value, the field path and the accepted
/// range.
pub fn parse(text: &str) -> Result<SceneFile, SceneError> {
    if text.len() > MAX_TEXT_BYTES {
        return Err(SceneError {
            line: 1,
            col: 1,
            path: String::new(),
            message: format!(
                "the file has {} bytes, more than the limit of {MAX_TEXT_BYTES}",
                text.len()
            ),
        });
    }
    let options = ron::Options::default()
        .with_default_extension(ron::extensions::Extensions::IMPLICIT_SOME)
        .with_recursion_limit(RECURSION_LIMIT);
    let def: format::FileDef = options.from_str(text).map_err(|e| SceneError::syntax(&e))?;
    build::build(&def).map_err(|mut e| {
        if let Some((line, col)) = spans::Spans::scan(text).find(&e.path) {
            e.line = line;
            e.col = col;
        }
        e
    })
}

/// Read and [`parse`] the file at `path`; the error is one line starting with `path:line:col:`.
///
/// # Errors
/// When the file cannot be read or is not a valid scene.
pub fn load(path: &Path) -> Result<SceneFile, String> {
    let text = std::fs::read(path).map_err(|e| format!("{}: cannot read: {e}", path.display()))?;
    if text.len() > MAX_TEXT_BYTES {
        return Err(format!(
            "{}: the file has {} bytes, more than the limit of {MAX_TEXT_BYTES}",
            path.display(),
            text.len()
        ));
    }
    let text =
        String::from_utf8(text).map_err(|e| format!("{}: not UTF-8 text: {e}", path.display()))?;
    parse(&text).map_err(|e| format!("{}:{e}", path.display()))
}
