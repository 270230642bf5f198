//! Small images the visual checks render with your function and with the reference, compare
//! pixel by pixel (naming the worst pixel) and write as PNG.

use std::path::Path;

use glam::Vec3;
use image::{codecs::png::PngEncoder, ExtendedColorType, ImageEncoder};

use crate::check::num;

/// A linear RGB image, components nominally in `[0, 1]`, row 0 at the top.
#[derive(Clone, Debug, PartialEq)]
pub struct Picture {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Row-major pixels.
    pub pixels: Vec<Vec3>,
}

impl Picture {
    /// Render `width × height` pixels with `shade(x, y)`.
    #[must_use]
    pub fn render(width: u32, height: u32, mut shade: impl FnMut(u32, u32) -> Vec3) -> Picture {
        let mut pixels = Vec::with_capacity((width * height) as usize);
        for y in 0..height {
            for x in 0..width {
                pixels.push(shade(x, y));
            }
        }
        Picture {
            width,
            height,
            pixels,
        }
    }

    /// The pixel at `(x, y)`.
    #[must_use]
    pub fn at(&self, x: u32, y: u32) -> Vec3 {
        self.pixels[(y * self.width + x) as usize]
    }

    /// 8-bit RGB bytes, clamped; NaN becomes magenta so it shows.
    #[must_use]
    pub fn to_rgb8(&self) -> Vec<u8> {
        let byte = |c: f32| (c.clamp(0.0, 1.0) * 255.0 + 0.5) as u8;
        self.pixels
            .iter()
            .flat_map(|p| {
                if p.is_finite() {
                    [byte(p.x), byte(p.y), byte(p.z)]
                } else {
                    [255, 0, 255]
                }
            })
            .collect()
    }

    /// Write as PNG, atomically (a temporary file renamed over `path`).
    pub fn write_png(&self, path: &Path) -> Result<(), String> {
        let rgb = self.to_rgb8();
        sdf_app::output::write_atomic(path, |w| {
            PngEncoder::new(w)
                .write_image(&rgb, self.width, self.height, ExtendedColorType::Rgb8)
                .map_err(std::io::Error::other)
        })
    }

    /// Compare `self` (your render) with `reference` as shown (clamped to `[0, 1]`): `Ok`
    /// when no pixel differs by more than `tolerance` (largest component difference; NaN
    /// counts as infinitely off), else
    /// `Err` naming the worst pixel, expected against got, and how many pixels are off.
    pub fn compare(
        &self,
        reference: &Picture,
        tolerance: f32,
        what: &str,
    ) -> Result<String, String> {
        assert_eq!(
            (self.width, self.height),
            (reference.width, reference.height),
            "pictures of different sizes"
        );
        let mut worst: Option<(f32, u32, u32)> = None;
        let mut bad = 0usize;
        for y in 0..self.height {
            for x in 0..self.width {
                // Compared as shown: clamped to [0, 1] like the PNG.
                let shown = |c: Vec3| c.clamp(Vec3::ZERO, Vec3::ONE);
                let off = (shown(self.at(x, y)) - shown(reference.at(x, y)))
                    .abs()
                    .max_element();
                let off = if off.is_nan() { f32::INFINITY } else { off };
                if off > tolerance {
                    bad += 1;
                    if worst.map_or(true, |(w, _, _)| off > w) {
                        worst = Some((off, x, y));
                    }
                }
            }
        }
        let total = self.pixels.len();
        match worst {
            None => Ok(format!(
                "{what}: all {total} pixels of the {}x{} image within {} of the reference",
                self.width,
                self.height,
                num(f64::from(tolerance))
            )),
            Some((off, x, y)) => {
                let rgb = |c: Vec3| {
                    format!(
                        "({}, {}, {})",
                        num(f64::from(c.x)),
                        num(f64::from(c.y)),
                        num(f64::from(c.z))
                    )
                };
                Err(format!(
                    "{what}: {bad} of {total} pixels differ from the reference by more than {}; \
                     the worst is pixel ({x}, {y}) (x from the left, y from the top): got {}, \
                     expected {} (off by {})",
                    num(f64::from(tolerance)),
                    rgb(self.at(x, y)),
                    rgb(reference.at(x, y)),
                    num(f64::from(off))
                ))
            }
        }
    }
}

/// A colour for a 2D distance `d` (after iq's palette): orange outside, blue inside, bands of
/// iso-distance every 0.25 units (coarse enough for the small pictures), white on the surface.
#[must_use]
pub fn field_colour(d: f32) -> Vec3 {
    if !d.is_finite() {
        return Vec3::new(f32::NAN, 0.0, 0.0);
    }
    let base = if d > 0.0 {
        Vec3::new(0.9, 0.6, 0.3)
    } else {
        Vec3::new(0.65, 0.85, 1.0)
    };
    let fade = 1.0 - (-6.0 * d.abs()).exp();
    let bands = 0.8 + 0.2 * (std::f32::consts::TAU * 4.0 * d).cos();
    let c = base * fade * bands;
    let rim = 1.0 - ((d.abs() - 0.02).max(0.0) / 0.02).min(1.0);
    c.lerp(Vec3::ONE, rim)
}
