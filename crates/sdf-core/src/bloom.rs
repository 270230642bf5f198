//! Bloom on a linear HDR image (outlook "Teil 2": *Überstrahlung / Bloom*).
//!
//! Light brighter than the display can show bleeds into its surroundings in a real lens and
//! eye. Three passes over the linear radiance, before tone mapping:
//!
//! ```text
//! lum(c)    = 0.2126 r + 0.7152 g + 0.0722 b
//! bright(c) = c · max(lum(c) − threshold, 0) / lum(c)     the part above the threshold
//! blurred   = G_σ ⊛ bright                                separable Gaussian, Σ w = 1
//! out       = c + intensity · (blurred − bright)
//! ```
//!
//! With `intensity = 1` the energy above the threshold is not added but *moved*: what a pixel
//! gives away its neighbours receive, so the sum over the image is unchanged (up to the image
//! border, where the clamped kernel loses a little), like a lens's point-spread function. A
//! pixel below the threshold gives nothing; an image with nothing above it comes out
//! unchanged, bit for bit. The blur is two 1D passes (rows, then columns) of
//! `2 ⌈3σ⌉ + 1` taps; rows that are all zero are skipped. [`BloomBuffers`] keeps its scratch
//! images across frames, so a frame allocates nothing once the size is known.

use std::ops::Range;

use glam::Vec3;

/// Rec. 709 luminance weights.
pub const LUMINANCE: Vec3 = Vec3::new(0.2126, 0.7152, 0.0722);

/// Bloom settings.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Bloom {
    /// Luminance above which radiance blooms (linear units; the display's white is 1).
    pub threshold: f32,
    /// Gaussian σ as a fraction of the image height (so the glow scales with the image).
    pub radius: f32,
    /// Fraction in `[0, 1]` of the energy above the threshold that is spread out.
    pub intensity: f32,
}

impl Bloom {
    /// Check every field; the error names it.
    pub fn validate(&self) -> Result<(), String> {
        if !(self.threshold >= 0.0 && self.threshold.is_finite()) {
            return Err(format!(
                "bloom: threshold must be finite and >= 0, got {}",
                self.threshold
            ));
        }
        if !(self.radius > 0.0 && self.radius <= 0.25) {
            return Err(format!(
                "bloom: radius must be in (0, 0.25] of the image height, got {}",
                self.radius
            ));
        }
        if !(0.0..=1.0).contains(&self.intensity) {
            return Err(format!(
                "bloom: intensity must be in [0, 1], got {}",
                self.intensity
            ));
        }
        Ok(())
    }

    /// The blur's σ in pixels for an image `height` pixels tall (at least 0.5).
    #[inline]
    #[must_use]
    pub fn sigma_px(&self, height: u32) -> f32 {
        (self.radius * height as f32).max(0.5)
    }
}

/// The part of `c` above `threshold` in luminance, with `c`'s hue; zero at or below it.
#[inline]
#[must_use]
pub fn bright_part(c: Vec3, threshold: f32) -> Vec3 {
    let lum = c.dot(LUMINANCE);
    if lum > threshold && lum.is_finite() {
        c * ((lum - threshold) / lum)
    } else {
        Vec3::ZERO
    }
}

/// Fill `out` with the normalised Gaussian of `sigma` pixels: `2 ⌈3σ⌉ + 1` weights, centre
/// in the middle, summing to 1.
pub fn gaussian_kernel(sigma: f32, out: &mut Vec<f32>) {
    let sigma = sigma.max(1e-3);
    let half = (3.0 * sigma).ceil() as i32;
    out.clear();
    out.extend((-half..=half).map(|i| (-(i * i) as f32 / (2.0 * sigma * sigma)).exp()));
    let sum: f32 = out.iter().sum();
    for w in out.iter_mut() {
        *w /= sum;
    }
}

/// Scratch images and the kernel, kept across frames.
#[derive(Clone, Debug, Default)]
pub struct BloomBuffers {
    bright: Vec<Vec3>,
    tmp: Vec<Vec3>,
    kernel: Vec<f32>,
    kernel_sigma: f32,
    /// Per row, the columns `start..end` outside which `bright` is zero (empty: none).
    bright_spans: Vec<Range<usize>>,
    /// Per row, the columns outside which `tmp` (the row pass) is zero.
    tmp_spans: Vec<Range<usize>>,
}

impl BloomBuffers {
    /// Empty buffers (they grow on the first frame).
    #[must_use]
    pub fn new() -> BloomBuffers {
        BloomBuffers::default()
    }

    /// The kernel of the last [`BloomBuffers::apply`].
    #[must_use]
    pub fn kernel(&self) -> &[f32] {
        &self.kernel
    }

    /// Bloom the `width × height` linear image `hdr` (row-major) in place; return the number
    /// of pixels above the threshold.
    ///
    /// # Panics
    /// When `hdr.len() != width * height`.
    pub fn apply(&mut self, hdr: &mut [Vec3], width: u32, height: u32, bloom: &Bloom) -> u64 {
        let (w, h) = (width as usize, height as usize);
        assert_eq!(hdr.len(), w * h, "image size");
        self.bright.resize(w * h, Vec3::ZERO);
        self.tmp.resize(w * h, Vec3::ZERO);
        self.bright_spans.resize(h, 0..0);
        self.tmp_spans.resize(h, 0..0);
        let mut count = 0u64;
        for (y, (src, dst)) in hdr.chunks(w).zip(self.bright.chunks_mut(w)).enumerate() {
            let mut span = w..0;
            for (x, (c, b)) in src.iter().zip(dst.iter_mut()).enumerate() {
                *b = bright_part(*c, bloom.threshold);
                if *b != Vec3::ZERO {
                    span = span.start.min(x)..x + 1;
                    count += 1;
                }
            }
            self.bright_spans[y] = if span.is_empty() { 0..0 } else { span };
        }
        if count == 0 || bloom.intensity == 0.0 {
            return count;
        }
        let sigma = bloom.sigma_px(height);
        if self.kernel.is_empty() || self.kernel_sigma != sigma {
            gaussian_kernel(sigma, &mut self.kernel);
            self.kernel_sigma = sigma;
        }
        let half = self.kernel.len() / 2;
        // Rows: bright → tmp. A column farther than `half` from the row's bright span sums
        // only zeros (its sum is +0, as the fill); inside it, every tap in order as before.
        for y in 0..h {
            let dst = &mut self.tmp[y * w..(y + 1) * w];
            let bright = &self.bright_spans[y];
            let span = if bright.is_empty() {
                0..0
            } else {
                bright.start.saturating_sub(half)..(bright.end + half).min(w)
            };
            dst[..span.start].fill(Vec3::ZERO);
            dst[span.end..].fill(Vec3::ZERO);
            let src = &self.bright[y * w..(y + 1) * w];
            for (x, d) in dst.iter_mut().enumerate().take(span.end).skip(span.start) {
                let mut sum = Vec3::ZERO;
                for (k, &wk) in self.kernel.iter().enumerate() {
                    let sx = (x as isize + k as isize - half as isize).clamp(0, w as isize - 1);
                    sum += wk * src[sx as usize];
                }
                *d = sum;
            }
            self.tmp_spans[y] = span;
        }
        // Columns: tmp → composite into hdr, row by row (cache friendly), each source row
        // only where it is not zero (adding its zeros changes no pixel: at most the sign of
        // a zero).
        let k = bloom.intensity;
        for y in 0..h {
            let out = &mut hdr[y * w..(y + 1) * w];
            for (j, &wk) in self.kernel.iter().enumerate() {
                let sy = (y as isize + j as isize - half as isize).clamp(0, h as isize - 1);
                let (sy, span) = (sy as usize, self.tmp_spans[sy as usize].clone());
                let src = &self.tmp[sy * w + span.start..sy * w + span.end];
                for (o, s) in out[span].iter_mut().zip(src) {
                    *o += (k * wk) * *s;
                }
            }
            let span = self.bright_spans[y].clone();
            let bright = &self.bright[y * w + span.start..y * w + span.end];
            for (o, b) in out[span].iter_mut().zip(bright) {
                *o -= k * *b;
            }
        }
        count
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const B: Bloom = Bloom {
        threshold: 1.0,
        radius: 0.03,
        intensity: 1.0,
    };

    fn image(w: usize, h: usize, f: impl Fn(usize, usize) -> Vec3) -> Vec<Vec3> {
        (0..w * h).map(|i| f(i % w, i / w)).collect()
    }

    fn energy(img: &[Vec3]) -> f64 {
        img.iter().map(|c| f64::from(c.dot(LUMINANCE))).sum()
    }

    #[test]
    fn the_kernel_sums_to_one_and_is_symmetric() {
        let mut k = Vec::new();
        for sigma in [0.5, 1.0, 2.7, 8.0, 20.0] {
            gaussian_kernel(sigma, &mut k);
            assert_eq!(k.len(), 2 * (3.0_f32 * sigma).ceil() as usize + 1);
            let sum: f32 = k.iter().sum();
            assert!((sum - 1.0).abs() < 1e-5, "sigma {sigma}: {sum}");
            for i in 0..k.len() / 2 {
                assert_eq!(k[i], k[k.len() - 1 - i]);
                assert!(k[i] < k[i + 1]);
            }
        }
    }

    #[test]
    fn nothing_above_the_threshold_is_the_identity() {
        let (w, h) = (64, 40);
        let orig = image(w, h, |x, y| {
            Vec3::new(x as f32 / w as f32, y as f32 / h as f32, 0.5) * 0.9
        });
        let mut img = orig.clone();
        let n = BloomBuffers::new().apply(&mut img, w as u32, h as u32, &B);
        assert_eq!(n, 0);
        assert_eq!(img, orig);
    }

    /// The bloom as its definition reads: both passes, every tap, over the whole image.
    fn plain_bloom(hdr: &[Vec3], w: usize, h: usize, bloom: &Bloom) -> Vec<Vec3> {
        let bright: Vec<Vec3> = hdr
            .iter()
            .map(|c| bright_part(*c, bloom.threshold))
            .collect();
        let mut kernel = Vec::new();
        gaussian_kernel(bloom.sigma_px(h as u32), &mut kernel);
        let half = (kernel.len() / 2) as isize;
        let at = |v: usize, k: usize, n: usize| {
            (v as isize + k as isize - half).clamp(0, n as isize - 1) as usize
        };
        let rows: Vec<Vec3> = (0..w * h)
            .map(|i| {
                let (x, y) = (i % w, i / w);
                let mut sum = Vec3::ZERO;
                for (k, &wk) in kernel.iter().enumerate() {
                    sum += wk * bright[y * w + at(x, k, w)];
                }
                sum
            })
            .collect();
        (0..w * h)
            .map(|i| {
                let (x, y) = (i % w, i / w);
                let mut o = hdr[i];
                for (j, &wj) in kernel.iter().enumerate() {
                    o += (bloom.intensity * wj) * rows[at(y, j, h) * w + x];
                }
                o - bloom.intensity * bright[i]
            })
            .collect()
    }

    #[test]
    fn skipping_the_zero_rows_and_columns_is_the_plain_bloom_bit_for_bit() {
        let mut buf = BloomBuffers::new();
        // Bright pixels at every edge and corner, two far apart in one row, none in most
        // rows; then a smaller image through the same buffers.
        for (w, h, spots) in [
            (
                90,
                70,
                &[
                    (0, 0),
                    (89, 69),
                    (0, 35),
                    (89, 10),
                    (45, 0),
                    (3, 40),
                    (80, 40),
                    (44, 69),
                ][..],
            ),
            (40, 30, &[(20, 15), (21, 15), (39, 29)][..]),
        ] {
            let orig = image(w, h, |x, y| {
                if spots.contains(&(x, y)) {
                    Vec3::new(12.0, 5.0 + x as f32 * 0.1, 2.0)
                } else {
                    Vec3::splat(0.1 + 0.5 * ((x * 7 + y * 3) % 11) as f32 / 11.0)
                }
            });
            let mut img = orig.clone();
            let n = buf.apply(&mut img, w as u32, h as u32, &B);
            assert_eq!(n, spots.len() as u64);
            assert_eq!(img, plain_bloom(&orig, w, h, &B), "{w}x{h}");
            assert_ne!(img, orig);
        }
    }

    #[test]
    fn bloom_moves_energy_without_creating_it() {
        let (w, h) = (120, 100);
        // Two bright spots well inside the image, on a dim gradient.
        let orig = image(w, h, |x, y| {
            let base = Vec3::splat(0.2 + 0.3 * x as f32 / w as f32);
            if (x, y) == (40, 50) || (70..73).contains(&x) && (30..33).contains(&y) {
                Vec3::new(30.0, 20.0, 10.0)
            } else {
                base
            }
        });
        let mut img = orig.clone();
        let mut buf = BloomBuffers::new();
        let n = buf.apply(&mut img, w as u32, h as u32, &B);
        assert_eq!(n, 10);
        let (e0, e1) = (energy(&orig), energy(&img));
        assert!(((e1 - e0) / e0).abs() < 1e-5, "{e0} -> {e1}");
        // The spot lost energy to its neighbours, which are brighter now; far pixels unchanged.
        assert!(img[50 * w + 40].dot(LUMINANCE) < orig[50 * w + 40].dot(LUMINANCE));
        assert!(img[50 * w + 43].x > orig[50 * w + 43].x + 0.01);
        assert_eq!(img[95 * w + 5], orig[95 * w + 5]);
        // No pixel goes negative, nothing is NaN.
        assert!(img.iter().all(|c| c.is_finite() && c.min_element() >= 0.0));
        // Half the intensity spreads half the energy.
        let mut half = orig.clone();
        buf.apply(
            &mut half,
            w as u32,
            h as u32,
            &Bloom {
                intensity: 0.5,
                ..B
            },
        );
        let d_full = img[50 * w + 43].x - orig[50 * w + 43].x;
        let d_half = half[50 * w + 43].x - orig[50 * w + 43].x;
        assert!((d_half / d_full - 0.5).abs() < 1e-3);
    }

    #[test]
    fn the_remaining_core_keeps_exactly_the_threshold_luminance() {
        let c = Vec3::new(4.0, 3.0, 1.0);
        let rest = c - bright_part(c, 1.5);
        assert!((rest.dot(LUMINANCE) - 1.5).abs() < 1e-5);
        assert_eq!(bright_part(Vec3::splat(0.5), 1.0), Vec3::ZERO);
        assert_eq!(bright_part(Vec3::splat(f32::NAN), 1.0), Vec3::ZERO);
    }

    #[test]
    fn bad_settings_name_the_field() {
        assert!(B.validate().is_ok());
        for (bad, word) in [
            (
                Bloom {
                    threshold: -1.0,
                    ..B
                },
                "threshold",
            ),
            (Bloom { radius: 0.0, ..B }, "radius"),
            (
                Bloom {
                    intensity: 1.5,
                    ..B
                },
                "intensity",
            ),
        ] {
            assert!(bad.validate().unwrap_err().contains(word));
        }
    }
}
