//! Depth of field with a thin lens (outlook "Teil 2": *Tiefenunschärfe / Depth-of-field*).
//!
//! A pinhole camera sees everything sharp. A real lens of radius `a` focused at distance `f`
//! sees only the plane `forward · (x − eye) = f` sharp: every ray through the pixel's point on
//! that plane, from anywhere on the lens disk, lands on the same pixel. A point at depth `z`
//! is smeared into a disk (the circle of confusion) of radius `a · |z − f| / z` on the image
//! plane (in units of the lens radius at `z`).
//!
//! ```text
//! d        = normalize(forward · zoom + uv.x · right + uv.y · up)      the pinhole ray
//! P_focus  = eye + d · f / (d · forward)                              on the focus plane
//! origin   = eye + a · (s.x · right + s.y · up)                       s on the unit disk
//! dir      = normalize(P_focus − origin)
//! ```
//!
//! The lens samples `s` are a Vogel (golden-angle) spiral, `r = sqrt((i + ½) / N)`,
//! `θ = i · 137.5°`: N points spread evenly over the disk, the same every frame so PNGs are
//! deterministic. Each pixel rotates the spiral by a hashed angle of its coordinates, so the
//! few samples do not print N ghost copies of the scene but a fine, fixed grain.

mod lens_x8;

use glam::{Vec2, Vec3};

pub use lens_x8::LensSpan;

use crate::camera::Camera;
use crate::packet::{Vec3x8, F8, LANES};
use crate::ray::Ray;
use crate::render::SceneShader;

/// The golden angle `π (3 − √5)` in radians (about 137.5°).
pub const GOLDEN_ANGLE: f32 = 2.399_963_3;

/// Most lens samples per pixel accepted.
pub const MAX_DOF_SAMPLES: u32 = 256;

/// A thin lens: aperture radius, focus distance, and lens samples per pixel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DepthOfField {
    /// Lens radius in world units; 0 is a pinhole (one ray per pixel, no extra work).
    pub aperture: f32,
    /// Distance along `forward` of the plane that is in focus.
    pub focus_distance: f32,
    /// Rays per pixel on the lens disk, `1..=MAX_DOF_SAMPLES`.
    pub samples: u32,
}

impl DepthOfField {
    /// Check every field; the error names it.
    pub fn validate(&self) -> Result<(), String> {
        if !(self.aperture >= 0.0 && self.aperture.is_finite()) {
            return Err(format!(
                "depth of field: aperture must be finite and >= 0, got {}",
                self.aperture
            ));
        }
        if !(self.focus_distance > 0.0 && self.focus_distance.is_finite()) {
            return Err(format!(
                "depth of field: focus distance must be positive, got {}",
                self.focus_distance
            ));
        }
        if !(1..=MAX_DOF_SAMPLES).contains(&self.samples) {
            return Err(format!(
                "depth of field: samples must be in 1..={MAX_DOF_SAMPLES}, got {}",
                self.samples
            ));
        }
        Ok(())
    }

    /// Rays actually cast per pixel: `samples`, or 1 for a pinhole (aperture 0).
    #[inline]
    #[must_use]
    pub fn rays_per_pixel(&self) -> u32 {
        if self.aperture > 0.0 {
            self.samples.max(1)
        } else {
            1
        }
    }
}

/// Point `i` of an `n`-point Vogel spiral on the unit disk, rotated by `rotation` radians:
/// the unrotated point ([`vogel_spiral`]) turned by the rotation's cosine and sine, so a
/// pixel's rays share one `sin_cos` of its rotation and the rays `i` of many pixels one of
/// the spiral's angle.
#[inline]
#[must_use]
pub fn vogel_disk(i: u32, n: u32, rotation: f32) -> Vec2 {
    Vec2::from_angle(rotation).rotate(vogel_spiral(i, n))
}

/// Point `i` of an `n`-point Vogel spiral on the unit disk, unrotated:
/// `r = sqrt((i + ½) / n)` at the angle `i · GOLDEN_ANGLE`.
#[inline]
#[must_use]
pub fn vogel_spiral(i: u32, n: u32) -> Vec2 {
    let n = n.max(1) as f32;
    let r = ((i as f32 + 0.5) / n).sqrt();
    let (s, c) = (i as f32 * GOLDEN_ANGLE).sin_cos();
    Vec2::new(r * c, r * s)
}

/// A deterministic rotation angle in `[0, 2π)` for pixel `(x, y)` (hash of the coordinates).
#[inline]
#[must_use]
pub fn pixel_rotation(x: u32, y: u32) -> f32 {
    let mut h = x.wrapping_mul(0x8da6_b343) ^ y.wrapping_mul(0xd816_3841);
    h ^= h >> 15;
    h = h.wrapping_mul(0x2c1b_3c6d);
    h ^= h >> 12;
    (h >> 8) as f32 * (std::f32::consts::TAU / 16_777_216.0)
}

/// The thin-lens ray through image-plane point `uv` from lens point `lens` (on the unit
/// disk, scaled by `aperture`), focused at `focus_distance` along `camera.forward`. With
/// `lens = 0` (or aperture 0) it is the pinhole ray `camera.ray(uv)` exactly.
#[inline]
#[must_use]
pub fn thin_lens_ray(
    camera: &Camera,
    uv: Vec2,
    lens: Vec2,
    aperture: f32,
    focus_distance: f32,
) -> Ray {
    let pinhole = camera.ray(uv);
    let offset = aperture * (lens.x * camera.right + lens.y * camera.up);
    if offset == Vec3::ZERO {
        return pinhole;
    }
    // d · forward > 0 for every pixel (the image plane is in front of the eye).
    let focus = pinhole.origin + pinhole.dir * (focus_distance / pinhole.dir.dot(camera.forward));
    let origin = camera.eye + offset;
    Ray {
        origin,
        dir: (focus - origin).normalize_or(pinhole.dir),
    }
}

/// What the lens rays of one pixel share ([`lens_ray`] split in two): the pinhole ray, its
/// point on the focus plane, and the pixel's rotation of the spiral (as its cosine and sine).
/// [`LensPixel::ray`] is `lens_ray` bit for bit (the same operations on the same values), the
/// per-pixel part done once instead of once per ray.
#[derive(Clone, Copy, Debug)]
pub struct LensPixel {
    pinhole: Ray,
    focus: Vec3,
    rotation: Vec2,
}

impl LensPixel {
    /// The shared part of pixel `(x, y)`'s lens rays.
    #[inline]
    #[must_use]
    pub fn new(
        camera: &Camera,
        dof: &DepthOfField,
        x: u32,
        y: u32,
        width: u32,
        height: u32,
    ) -> Self {
        let uv = Camera::pixel_uv(x as f32, y as f32, width, height);
        let pinhole = camera.ray(uv);
        LensPixel {
            pinhole,
            focus: pinhole.origin
                + pinhole.dir * (dof.focus_distance / pinhole.dir.dot(camera.forward)),
            rotation: Vec2::from_angle(pixel_rotation(x, y)),
        }
    }

    /// `lens_ray(camera, dof, x, y, width, height, i)` for a lens with more than one ray per
    /// pixel, given `spiral = vogel_spiral(i, dof.rays_per_pixel())` (the same for every
    /// pixel).
    #[inline]
    #[must_use]
    pub fn ray(&self, camera: &Camera, dof: &DepthOfField, spiral: Vec2) -> Ray {
        let lens = self.rotation.rotate(spiral);
        let offset = dof.aperture * (lens.x * camera.right + lens.y * camera.up);
        if offset == Vec3::ZERO {
            return self.pinhole;
        }
        let origin = camera.eye + offset;
        Ray {
            origin,
            dir: (self.focus - origin).normalize_or(self.pinhole.dir),
        }
    }
}

/// Ray `i` of pixel `(x, y)` in a `width × height` image under `dof`: the pinhole ray when
/// `dof.rays_per_pixel() == 1`, else a thin-lens ray from the pixel's rotated Vogel spiral.
#[inline]
#[must_use]
pub fn lens_ray(
    camera: &Camera,
    dof: &DepthOfField,
    x: u32,
    y: u32,
    width: u32,
    height: u32,
    i: u32,
) -> Ray {
    let uv = Camera::pixel_uv(x as f32, y as f32, width, height);
    let n = dof.rays_per_pixel();
    if n == 1 {
        return camera.ray(uv);
    }
    let lens = vogel_disk(i, n, pixel_rotation(x, y));
    thin_lens_ray(camera, uv, lens, dof.aperture, dof.focus_distance)
}

/// Radius of the circle of confusion, in image-plane units (`uv` units at zoom `zoom`), of a
/// point at depth `z` along `forward` for a lens of radius `aperture` focused at `focus`.
#[inline]
#[must_use]
pub fn circle_of_confusion(aperture: f32, focus: f32, z: f32, zoom: f32) -> f32 {
    aperture * zoom * (1.0 / z - 1.0 / focus).abs()
}

/// Linear radiance of pixel `(x, y)` seen through `dof` (the pinhole ray when `dof` is
/// `None` or a pinhole): the mean over the lens rays of `shader.radiance`. Each ray past the
/// first is counted in `c.dof_samples`.
#[inline]
pub fn pixel_radiance<S: crate::Sdf>(
    shader: &SceneShader<'_, S>,
    dof: Option<&DepthOfField>,
    x: u32,
    y: u32,
    width: u32,
    height: u32,
    c: &mut crate::Counters,
) -> Vec3 {
    let camera = shader.camera();
    match dof {
        Some(d) if d.rays_per_pixel() > 1 => {
            let n = d.rays_per_pixel();
            let mut sum = Vec3::ZERO;
            for i in 0..n {
                sum += shader.radiance(&lens_ray(camera, d, x, y, width, height, i), c);
            }
            c.dof_samples += u64::from(n - 1);
            sum / n as f32
        }
        _ => shader.radiance(&camera.ray_for_pixel(x, y, width, height), c),
    }
}

/// [`pixel_radiance`] of the pixels `x0 .. x0 + out.len()` (at most [`LANES`]) of row `y`
/// into `out`, and each pixel's primary steps over all its lens rays into `steps`: ray `i`
/// of the eight pixels marches as one packet ([`SceneShader::radiance_of_rays_x8`]), and each pixel
/// sums its rays in the plain order, so `out` equals `pixel_radiance` bit for bit, with the
/// same counts. Under [`crate::accel::textbook`] the packets are ray by ray.
#[allow(clippy::too_many_arguments)]
pub fn span_radiance<S: crate::Sdf>(
    shader: &SceneShader<'_, S>,
    dof: Option<&DepthOfField>,
    x0: u32,
    y: u32,
    width: u32,
    height: u32,
    out: &mut [Vec3],
    steps: &mut [u32],
    c: &mut crate::Counters,
) {
    span_radiance_with(shader, dof, None, x0, y, width, height, out, steps, c);
}

/// What the lens rays of a frame's spans share, kept across frames: the spiral's points
/// (`vogel_spiral(i, n)` of each ray `i`) and each pixel's rotation (`Vec2::from_angle` of
/// its `pixel_rotation`), made again only when the ray count or the image size changes (no
/// allocation per frame once sized).
#[derive(Clone, Debug, Default)]
pub struct LensTables {
    rays: u32,
    width: u32,
    height: u32,
    spiral: Vec<Vec2>,
    rotations: Vec<Vec2>,
}

impl LensTables {
    /// Make the tables fit `dof` (with more than one ray per pixel) at `width × height`.
    pub fn prepare(&mut self, dof: Option<&DepthOfField>, width: u32, height: u32) {
        let rays = dof.map_or(1, DepthOfField::rays_per_pixel);
        if rays <= 1 {
            return;
        }
        if self.rays != rays {
            self.spiral.clear();
            self.spiral.extend((0..rays).map(|i| vogel_spiral(i, rays)));
            self.rays = rays;
        }
        if (self.width, self.height) != (width, height) {
            self.rotations.clear();
            let pixels = (0..height).flat_map(|y| (0..width).map(move |x| (x, y)));
            self.rotations
                .extend(pixels.map(|(x, y)| Vec2::from_angle(pixel_rotation(x, y))));
            (self.width, self.height) = (width, height);
        }
    }

    /// Whether the tables hold `rays` rays per pixel at `width × height`.
    fn fit(&self, rays: u32, width: u32, height: u32) -> bool {
        self.rays == rays
            && (self.width, self.height) == (width, height)
            && self.spiral.len() == rays as usize
            && self.rotations.len() == width as usize * height as usize
    }
}

/// [`span_radiance`] with the frame's [`LensTables`] (where they fit the lens and the image;
/// otherwise the spiral points and rotations are worked out here): the same bits.
#[allow(clippy::too_many_arguments)]
pub fn span_radiance_with<S: crate::Sdf>(
    shader: &SceneShader<'_, S>,
    dof: Option<&DepthOfField>,
    tables: Option<&LensTables>,
    x0: u32,
    y: u32,
    width: u32,
    height: u32,
    out: &mut [Vec3],
    steps: &mut [u32],
    c: &mut crate::Counters,
) {
    let camera = shader.camera();
    let len = out.len().min(LANES);
    let rays_per_pixel = dof.map_or(1, DepthOfField::rays_per_pixel);
    let mut total = [0u32; LANES];
    let x = |k: usize| x0 + k.min(len.max(1) - 1) as u32;
    let tables = tables.filter(|t| t.fit(rays_per_pixel, width, height));
    let lens = dof.filter(|_| rays_per_pixel > 1).map(|d| {
        let xs: [u32; LANES] = std::array::from_fn(x);
        let row = y as usize * width as usize;
        let rotation = xs.map(|x| {
            let kept = tables.and_then(|t| t.rotations.get(row + x as usize).copied());
            kept.unwrap_or_else(|| Vec2::from_angle(pixel_rotation(x, y)))
        });
        (
            d,
            LensSpan::of_row_turned(camera, d, xs, y, width, height, rotation),
        )
    });
    let Some((d, span)) = lens else {
        // The pinhole ray's radiance as it is.
        let rays = std::array::from_fn(|k| camera.ray_for_pixel(x(k), y, width, height));
        let (linear, s) = shader.radiance_of_rays_x8(&rays, len, c);
        put(out, steps, &linear, &s);
        return;
    };
    // Each pixel's sum over its rays in the plain order, the eight pixels in SIMD lanes.
    let mut sum = Vec3x8::splat(Vec3::ZERO);
    // Ray `i` of the eight pixels, in SIMD lanes from the spiral's point (once for all).
    let lanes_of = |i: u32| {
        let kept = tables.and_then(|t| t.spiral.get(i as usize).copied());
        let spiral = kept.unwrap_or_else(|| vogel_spiral(i, rays_per_pixel));
        let lanes = span.lanes(camera, d, spiral);
        (lens_x8::rays_of(lanes), lanes)
    };
    let mut add = |(linear, s): ([Vec3; LANES], [u32; LANES])| {
        sum = sum + Vec3x8::from_lanes(&linear);
        for k in 0..len {
            total[k] += s[k];
        }
    };
    // Rays `i` and `i + 1` march two packets at once (each lane as alone), summed in order.
    let mut i = 0;
    while i + 1 < rays_per_pixel {
        let ((rays_a, lanes_a), (rays_b, lanes_b)) = (lanes_of(i), lanes_of(i + 1));
        let [a, b] =
            shader.radiance2_of_ray_lanes_x8([&rays_a, &rays_b], [&lanes_a, &lanes_b], len, c);
        add(a);
        add(b);
        i += 2;
    }
    if i < rays_per_pixel {
        let (rays, lanes) = lanes_of(i);
        add(shader.radiance_of_ray_lanes_x8(&rays, Some(&lanes), len, c));
    }
    c.dof_samples += u64::from(rays_per_pixel - 1) * len as u64;
    let n = F8::splat(rays_per_pixel as f32);
    let mean = Vec3x8 {
        x: sum.x / n,
        y: sum.y / n,
        z: sum.z / n,
    };
    put(out, steps, &mean.to_lanes(), &total);
}

/// The first `out.len()` (at most [`LANES`]) pixels' radiance and steps into `out` and
/// `steps`.
#[inline]
fn put(out: &mut [Vec3], steps: &mut [u32], linear: &[Vec3; LANES], s: &[u32; LANES]) {
    for (o, v) in out.iter_mut().zip(linear) {
        *o = *v;
    }
    for (o, v) in steps.iter_mut().zip(s) {
        *o = *v;
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn camera() -> Camera {
        Camera::look_at(
            Vec3::new(0.3, 1.5, -6.0),
            Vec3::new(0.0, 0.5, 0.0),
            Vec3::Y,
            1.8,
        )
        .unwrap()
    }

    #[test]
    fn lens_centre_and_zero_aperture_give_the_pinhole_ray_exactly() {
        let cam = camera();
        for (x, y) in [(0, 0), (319, 179), (100, 37)] {
            let uv = Camera::pixel_uv(x as f32, y as f32, 320, 180);
            assert_eq!(thin_lens_ray(&cam, uv, Vec2::ZERO, 0.3, 4.0), cam.ray(uv));
            assert_eq!(
                thin_lens_ray(&cam, uv, Vec2::new(0.7, -0.2), 0.0, 4.0),
                cam.ray(uv)
            );
            let dof = DepthOfField {
                aperture: 0.0,
                focus_distance: 4.0,
                samples: 16,
            };
            assert_eq!(dof.rays_per_pixel(), 1);
            assert_eq!(
                lens_ray(&cam, &dof, x, y, 320, 180, 0),
                cam.ray_for_pixel(x, y, 320, 180)
            );
        }
    }

    #[test]
    fn every_lens_ray_of_a_pixel_meets_at_the_focus_plane() {
        let cam = camera();
        let f = 5.0;
        let dof = DepthOfField {
            aperture: 0.25,
            focus_distance: f,
            samples: 12,
        };
        let pin = cam.ray_for_pixel(200, 40, 320, 180);
        let target = pin.at(f / pin.dir.dot(cam.forward));
        for i in 0..12 {
            let r = lens_ray(&cam, &dof, 200, 40, 320, 180, i);
            assert!((r.dir.length() - 1.0).abs() < 1e-5);
            let t = (target - r.origin).dot(r.dir);
            assert!((r.at(t) - target).length() < 1e-4, "sample {i}");
            assert!((r.origin - cam.eye).length() <= 0.25 + 1e-6);
            // On the lens plane (perpendicular to forward).
            assert!((r.origin - cam.eye).dot(cam.forward).abs() < 1e-6);
        }
    }

    #[test]
    fn the_vogel_spiral_fills_the_disk_evenly() {
        let n = 64;
        let pts: Vec<Vec2> = (0..n).map(|i| vogel_disk(i, n, 0.3)).collect();
        assert!(pts.iter().all(|p| p.length() <= 1.0));
        // Mean near the centre, and a quarter of the points inside radius 1/2 (area 1/4).
        let mean = pts.iter().copied().sum::<Vec2>() / n as f32;
        assert!(mean.length() < 0.05, "{mean}");
        let inner = pts.iter().filter(|p| p.length() < 0.5).count();
        assert_eq!(inner, 16);
        // No two points closer than a fraction of the mean spacing.
        let spacing = (std::f32::consts::PI / n as f32).sqrt();
        for (i, a) in pts.iter().enumerate() {
            for b in &pts[i + 1..] {
                assert!((*a - *b).length() > 0.4 * spacing);
            }
        }
    }

    #[test]
    fn the_rotated_spiral_is_the_spiral_at_the_summed_angle() {
        for (i, n, rotation) in [(0, 6, 0.0), (3, 6, 1.3), (5, 6, 6.1), (100, 256, 3.0)] {
            let p = vogel_disk(i, n, rotation);
            let r = ((i as f32 + 0.5) / n as f32).sqrt();
            let (s, c) = (i as f32 * GOLDEN_ANGLE + rotation).sin_cos();
            assert!(
                (p - Vec2::new(r * c, r * s)).length() < 1e-5,
                "{i} {n} {rotation}"
            );
        }
    }

    #[test]
    fn circle_of_confusion_vanishes_at_the_focus_and_grows_away_from_it() {
        assert_eq!(circle_of_confusion(0.2, 4.0, 4.0, 1.8), 0.0);
        assert!(circle_of_confusion(0.2, 4.0, 8.0, 1.8) > circle_of_confusion(0.2, 4.0, 6.0, 1.8));
        assert_eq!(circle_of_confusion(0.0, 4.0, 9.0, 1.8), 0.0);
    }

    #[test]
    fn bad_settings_name_the_field() {
        let ok = DepthOfField {
            aperture: 0.1,
            focus_distance: 3.0,
            samples: 8,
        };
        assert!(ok.validate().is_ok());
        for (bad, word) in [
            (
                DepthOfField {
                    aperture: -0.1,
                    ..ok
                },
                "aperture",
            ),
            (
                DepthOfField {
                    aperture: f32::NAN,
                    ..ok
                },
                "aperture",
            ),
            (
                DepthOfField {
                    focus_distance: 0.0,
                    ..ok
                },
                "focus",
            ),
            (DepthOfField { samples: 0, ..ok }, "samples"),
            (
                DepthOfField {
                    samples: 1000,
                    ..ok
                },
                "samples",
            ),
        ] {
            assert!(bad.validate().unwrap_err().contains(word), "{bad:?}");
        }
    }
}
