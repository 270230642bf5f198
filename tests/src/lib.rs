//! Helpers the workspace's tests share.
//!
//! - [`alloc`]: a counting global allocator and the per-frame allocation count.
//! - [`cli`]: run a chapter binary headless, read its `--stats`, check its errors.
//! - [`golden`]: compare a rendered frame against a checked-in PNG with a stated tolerance,
//!   and write the actual image and a diff next to the target folder when it fails.
//! - [`render`]: a shader rendered pixel by pixel and through the packet path.
//! - [`xwindow`]: start a chapter binary under the X display (Xvfb in CI), find its window,
//!   take a screenshot with ImageMagick's `import`, and press keys with `xdotool`.

pub mod alloc;
pub mod cli;
pub mod golden;
pub mod render;
pub mod xwindow;

use std::path::PathBuf;

/// The workspace root (the folder holding the top-level `Cargo.toml`).
#[must_use]
pub fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("tests/ sits in the workspace")
        .to_path_buf()
}
