//! The frame buffer and the parallel renderer.
//!
//! Pixels are `0x00RRGGBB` words, the format minifb shows directly. [`render_shader`] renders
//! a [`PixelShader`] row by row on all cores (rayon), counting the work per row and summing it:
//! no locks, no allocation per pixel or per frame.

use glam::Vec3;
use rayon::prelude::*;
use sdf_core::packet::{Vec3x8, F8, LANES};
use sdf_core::shading::{heat_colour, PixelShader};
use sdf_core::Counters;
use wide::{i32x8 as I8, CmpEq};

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

/// [`pack`] of up to [`LANES`] colours into `out` (as many as `out` holds), eight at once in
/// SIMD lanes: the same clamp, scale and truncation, so each word equals `pack`'s (tested),
/// and the same count of non-finite colours.
#[inline]
pub fn pack_span(colours: &[Vec3], out: &mut [u32], counters: &mut Counters) {
    let n = out.len().min(colours.len()).min(LANES);
    if n == 0 {
        return;
    }
    let v = Vec3x8::from_lanes(&std::array::from_fn(|i| colours[i.min(n - 1)]));
    // A component is finite exactly when `x - x` is 0 (NaN and ±inf give NaN).
    let zero = F8::ZERO;
    #[allow(clippy::eq_op)] // `x - x` on purpose: the finiteness test above.
    let finite = (v.x - v.x).cmp_eq(zero) & (v.y - v.y).cmp_eq(zero) & (v.z - v.z).cmp_eq(zero);
    let bad = !(finite.move_mask() as u32) & ((1u32 << n) - 1);
    counters.nonfinite_pixels += u64::from(bad.count_ones());
    let q = |x: F8| {
        let c = finite.blend(x, zero).fast_max(zero).fast_min(F8::ONE);
        (c * F8::splat(255.0) + F8::splat(0.5)).trunc_int()
    };
    let (r, g, b): (I8, I8, I8) = (q(v.x), q(v.y), q(v.z));
    let words = ((r << 16_i32) | (g << 8_i32) | b).to_array();
    for (o, w) in out.iter_mut().zip(words).take(n) {
        *o = w as u32;
    }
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
            let mut colours = [[Vec3::ZERO; LANES]; 2];
            let mut steps = [[0u32; LANES]; 2];
            // Two spans at a time (a shader may march them together), the last maybe alone.
            for (pair, px) in row.chunks_mut(2 * LANES).enumerate() {
                let x0 = (pair * 2 * LANES) as u32;
                let n = px.len();
                let na = n.min(LANES);
                let [ca, cb] = &mut colours;
                let [sa, sb] = &mut steps;
                if n > LANES {
                    shader.shade_spans2(
                        [x0, x0 + LANES as u32],
                        y as u32,
                        w,
                        h,
                        [&mut ca[..na], &mut cb[..n - na]],
                        [&mut sa[..na], &mut sb[..n - na]],
                        &mut c,
                    );
                } else {
                    shader.shade_span(x0, y as u32, w, h, &mut ca[..na], &mut sa[..na], &mut c);
                }
                for (k, px) in px.chunks_mut(LANES).enumerate() {
                    let n = px.len();
                    if heat_map {
                        for i in 0..n {
                            px[i] = pack(heat_colour(steps[k][i] as f32 / budget), &mut c);
                        }
                    } else {
                        pack_span(&colours[k][..n], px, &mut c);
                    }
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
    fn pack_span_equals_pack_word_for_word() {
        let specials = [0.0, -0.0, -2.0, 1.0, 1.5, 0.5, f32::NAN, f32::INFINITY];
        let mut values: Vec<f32> = specials.to_vec();
        values.extend((0..3000).map(|k| k as f32 / 2900.0 - 0.01));
        let colours: Vec<Vec3> = values
            .windows(3)
            .map(|w| Vec3::new(w[0], w[2], w[1]))
            .collect();
        for n in 1..=LANES {
            let (mut a, mut b) = (Counters::default(), Counters::default());
            for chunk in colours.chunks(n) {
                let mut words = [0u32; LANES];
                pack_span(chunk, &mut words[..chunk.len()], &mut a);
                for (i, &col) in chunk.iter().enumerate() {
                    assert_eq!(words[i], pack(col, &mut b), "{col:?}");
                }
            }
            assert_eq!(a.nonfinite_pixels, b.nonfinite_pixels);
            assert!(a.nonfinite_pixels > 0);
        }
    }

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
