//! The frame buffer and the parallel renderer.
//!
//! Pixels are `0x00RRGGBB` words, the format minifb shows directly. [`render_shader`] renders
//! a [`PixelShader`] row by row on all cores (rayon), counting the work per row and summing it:
//! no locks, no allocation per pixel or per frame.

use glam::Vec3;
use rayon::prelude::*;
use sdf_core::packet::LANES;
use sdf_core::shading::{heat_colour, PixelShader};
use sdf_core::Counters;

/// An RGB image in `0x00RRGGBB` words, row 0 at the top.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Frame {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// `width * height` pixels, row-major.
    pub pixels: Vec<u32>,
}

impl Frame {
    /// A black frame of `width × height`.
    #[must_use]
    pub fn new(width: u32, height: u32) -> Frame {
        Frame {
            width,
            height,
            pixels: vec![0; width as usize * height as usize],
        }
    }

    /// The pixel at `(x, y)` as `[r, g, b]`.
    #[must_use]
    pub fn rgb(&self, x: u32, y: u32) -> [u8; 3] {
        unpack(self.pixels[y as usize * self.width as usize + x as usize])
    }

    /// The whole frame as packed RGB bytes (for PNG output and image comparisons).
    #[must_use]
    pub fn to_rgb8(&self) -> Vec<u8> {
        self.pixels.iter().flat_map(|&p| unpack(p)).collect()
    }
}

/// Pack a display colour (components in `[0, 1]`) into `0x00RRGGBB`. A NaN or infinite
/// component becomes 0 and is counted in `counters.nonfinite_pixels`, so a bug shows in the
/// stats instead of as garbage.
#[inline]
#[must_use]
pub fn pack(c: Vec3, counters: &mut Counters) -> u32 {
    let c = if c.is_finite() {
        c
    } else {
        counters.nonfinite_pixels += 1;
        Vec3::ZERO
    };
    let q = |v: f32| (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u32;
    (q(c.x) << 16) | (q(c.y) << 8) | q(c.z)
}

/// Unpack `0x00RRGGBB` into `[r, g, b]`.
#[inline]
#[must_use]
pub fn unpack(p: u32) -> [u8; 3] {
    [(p >> 16) as u8, (p >> 8) as u8, p as u8]
}

/// Render `shader` into `frame` on all cores; with `heat_map`, colour each pixel by its
/// primary step count instead (0 to the shader's step budget).
pub fn render_shader<S: PixelShader>(frame: &mut Frame, shader: &S, heat_map: bool) -> Counters {
    let (w, h) = (frame.width, frame.height);
    let budget = shader.max_steps().max(1) as f32;
    frame
        .pixels
        .par_chunks_mut(w as usize)
        .enumerate()
        .map(|(y, row)| {
            let mut c = Counters::default();
            let mut colours = [Vec3::ZERO; LANES];
            let mut steps = [0u32; LANES];
            for (span, px) in row.chunks_mut(LANES).enumerate() {
                let n = px.len();
                let x0 = (span * LANES) as u32;
                shader.shade_span(
                    x0,
                    y as u32,
                    w,
                    h,
                    &mut colours[..n],
                    &mut steps[..n],
                    &mut c,
                );
                for i in 0..n {
                    let colour = if heat_map {
                        heat_colour(steps[i] as f32 / budget)
                    } else {
                        colours[i]
                    };
                    px[i] = pack(colour, &mut c);
                }
            }
            c
        })
        .reduce(Counters::default, Counters::merge)
}

/// Render `scene` into `frame` by its render plan (see [`sdf_core::render`]).
pub fn render_scene<S: sdf_core::Sdf>(
    frame: &mut Frame,
    scene: &sdf_core::scene::Scene<S>,
    heat_map: bool,
) -> Counters {
    render_shader(frame, &sdf_core::render::SceneShader::new(scene), heat_map)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pack_round_trips_and_sanitises() {
        let mut c = Counters::default();
        assert_eq!(
            unpack(pack(Vec3::new(1.0, 0.5, 0.0), &mut c)),
            [255, 128, 0]
        );
        assert_eq!(pack(Vec3::new(f32::NAN, 0.0, 0.0), &mut c), 0);
        assert_eq!(pack(Vec3::splat(f32::INFINITY), &mut c), 0);
        assert_eq!(c.nonfinite_pixels, 2);
        assert_eq!(unpack(pack(Vec3::splat(-3.0), &mut c)), [0, 0, 0]);
    }
}
