//! Golden-image comparison with a stated tolerance.
//!
//! Renders are deterministic on one machine, but `sin`, `powf` and friends may round
//! differently on another CPU or libm, which moves a few edge pixels by a level or two. The
//! [`Tolerance`] says how much of that is accepted; [`Tolerance::STRICT_RENDER`] is the one the
//! golden tests use. Set `UPDATE_GOLDEN=1` to rewrite the checked-in images from the current
//! renders (then look at them before committing).

use std::path::{Path, PathBuf};

use sdf_app::Frame;

/// How far an image may be from its golden reference.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tolerance {
    /// A channel differing by more than this many levels (of 255) makes the pixel "off".
    pub channel_levels: u8,
    /// At most this fraction of pixels may be off.
    pub max_off_fraction: f64,
    /// The mean absolute channel difference over the image may be at most this many levels.
    pub max_mean_levels: f64,
}

impl Tolerance {
    /// For renders of the same code: 0.2 % of pixels may differ by more than 8 levels, and the
    /// mean difference stays under half a level. A one-pixel shift of an edge, a changed
    /// colour or a moved object all fail it.
    pub const STRICT_RENDER: Tolerance = Tolerance {
        channel_levels: 8,
        max_off_fraction: 0.002,
        max_mean_levels: 0.5,
    };

    /// For a screenshot of a window against a headless render of the same frame: the same
    /// pixels are expected (the window shows the frame buffer unscaled), with room for a
    /// display that drops to fewer colour bits.
    pub const SCREENSHOT: Tolerance = Tolerance {
        channel_levels: 12,
        max_off_fraction: 0.005,
        max_mean_levels: 1.5,
    };
}

/// The outcome of a comparison.
#[derive(Clone, Debug, PartialEq)]
pub struct Comparison {
    /// Fraction of pixels with a channel off by more than the tolerance.
    pub off_fraction: f64,
    /// Mean absolute channel difference in levels.
    pub mean_levels: f64,
    /// Largest channel difference.
    pub max_levels: u8,
    /// The first off pixel, if any.
    pub first_off: Option<(u32, u32)>,
}

impl Comparison {
    /// Whether the comparison is within `tol`.
    #[must_use]
    pub fn within(&self, tol: &Tolerance) -> bool {
        self.off_fraction <= tol.max_off_fraction && self.mean_levels <= tol.max_mean_levels
    }
}

/// Compare two RGB8 images of the same size.
///
/// # Panics
/// When the sizes differ (a test failure with a message).
#[must_use]
pub fn compare(
    actual: &image::RgbImage,
    expected: &image::RgbImage,
    tol: &Tolerance,
) -> Comparison {
    assert_eq!(
        actual.dimensions(),
        expected.dimensions(),
        "image sizes differ"
    );
    let mut off = 0u64;
    let mut sum = 0u64;
    let mut max = 0u8;
    let mut first_off = None;
    for (x, y, a) in actual.enumerate_pixels() {
        let e = expected.get_pixel(x, y);
        let mut pixel_off = false;
        for c in 0..3 {
            let d = a[c].abs_diff(e[c]);
            sum += u64::from(d);
            max = max.max(d);
            pixel_off |= d > tol.channel_levels;
        }
        if pixel_off {
            off += 1;
            first_off.get_or_insert((x, y));
        }
    }
    let n = u64::from(actual.width()) * u64::from(actual.height());
    Comparison {
        off_fraction: off as f64 / n as f64,
        mean_levels: sum as f64 / (3 * n) as f64,
        max_levels: max,
        first_off,
    }
}

/// A frame as an `image` RGB buffer.
#[must_use]
pub fn frame_image(frame: &Frame) -> image::RgbImage {
    image::RgbImage::from_raw(frame.width, frame.height, frame.to_rgb8())
        .expect("frame size matches")
}

/// Assert that two rendered frames agree within `tol` (the comparison is in the message).
pub fn assert_frames_within(a: &Frame, b: &Frame, tol: &Tolerance, label: &str) {
    let cmp = compare(&frame_image(a), &frame_image(b), tol);
    assert!(cmp.within(tol), "{label}: {cmp:?}");
}

/// Where the golden image called `name` lives (`tests/golden/NAME.png`).
#[must_use]
pub fn golden_path(name: &str) -> PathBuf {
    crate::workspace_root()
        .join("tests")
        .join("golden")
        .join(format!("{name}.png"))
}

fn failure_dir() -> PathBuf {
    crate::workspace_root()
        .join("target")
        .join("golden-failures")
}

/// Assert that `frame` matches the golden image `name` within `tol`. On failure the actual
/// image and an amplified difference are written to `target/golden-failures/` and the message
/// names the first pixel that is off. With `UPDATE_GOLDEN=1` the golden image is rewritten.
///
/// # Panics
/// When the images differ beyond `tol`, or the golden image is missing.
pub fn assert_golden(frame: &Frame, name: &str, tol: &Tolerance) {
    let actual = frame_image(frame);
    let path = golden_path(name);
    if std::env::var_os("UPDATE_GOLDEN").is_some_and(|v| v == "1") {
        std::fs::create_dir_all(path.parent().unwrap()).unwrap();
        actual.save(&path).unwrap();
        eprintln!("updated {}", path.display());
        return;
    }
    let expected = match image::open(&path) {
        Ok(img) => img.to_rgb8(),
        Err(e) => panic!(
            "golden image {} cannot be read ({e}); run with UPDATE_GOLDEN=1 to create it",
            path.display()
        ),
    };
    let cmp = compare(&actual, &expected, tol);
    if !cmp.within(tol) {
        let dir = failure_dir();
        std::fs::create_dir_all(&dir).unwrap();
        let actual_path = dir.join(format!("{name}.actual.png"));
        actual.save(&actual_path).unwrap();
        save_diff(&actual, &expected, &dir.join(format!("{name}.diff.png")));
        panic!(
            "{name}: {:.3} % of pixels off by more than {} levels (allowed {:.3} %), mean {:.3} levels \
             (allowed {:.3}), max {}, first at {:?}; actual image in {}",
            cmp.off_fraction * 100.0,
            tol.channel_levels,
            tol.max_off_fraction * 100.0,
            cmp.mean_levels,
            tol.max_mean_levels,
            cmp.max_levels,
            cmp.first_off,
            actual_path.display()
        );
    }
}

fn save_diff(a: &image::RgbImage, b: &image::RgbImage, path: &Path) {
    let diff = image::RgbImage::from_fn(a.width(), a.height(), |x, y| {
        let (p, q) = (a.get_pixel(x, y), b.get_pixel(x, y));
        image::Rgb([0, 1, 2].map(|c| p[c].abs_diff(q[c]).saturating_mul(8)))
    });
    let _ = diff.save(path);
}
