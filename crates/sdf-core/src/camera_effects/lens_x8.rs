//! Lens ray `i` of eight pixels in SIMD lanes: [`LensPixel::ray`] lane-wise, with the same
//! operations in the same order (`Vec2::rotate`, the offset on the lens, `normalize_or`), so
//! every lane is the pixel's ray bit for bit.

use glam::Vec2;
use wide::{CmpEq, CmpGt, CmpLt};

use super::{pixel_rotation, DepthOfField, LensPixel};
use crate::camera::Camera;
use crate::packet::{Vec3x8, F8, LANES};
use crate::ray::Ray;

/// What the lens rays of eight pixels share, one lane per pixel ([`LensPixel`] in SoA form).
#[derive(Clone, Copy, Debug)]
pub struct LensSpan {
    pinhole_origin: Vec3x8,
    pinhole_dir: Vec3x8,
    focus: Vec3x8,
    cos: F8,
    sin: F8,
}

impl LensSpan {
    /// The eight pixels' shared parts.
    #[inline]
    #[must_use]
    pub fn new(pixels: &[LensPixel; LANES]) -> LensSpan {
        LensSpan {
            pinhole_origin: Vec3x8::from_lanes(&std::array::from_fn(|k| pixels[k].pinhole.origin)),
            pinhole_dir: Vec3x8::from_lanes(&std::array::from_fn(|k| pixels[k].pinhole.dir)),
            focus: Vec3x8::from_lanes(&std::array::from_fn(|k| pixels[k].focus)),
            cos: F8::from(std::array::from_fn::<f32, LANES, _>(|k| {
                pixels[k].rotation.x
            })),
            sin: F8::from(std::array::from_fn::<f32, LANES, _>(|k| {
                pixels[k].rotation.y
            })),
        }
    }

    /// [`Self::new`] of the pixels `xs[k]` of row `y` ([`LensPixel::new`] of each), in
    /// SIMD lanes where it is arithmetic: the pinhole directions ([`Camera::dirs_x8`]) and
    /// their points on the focus plane with the same operations in the same order (bit for
    /// bit); each pixel's rotation (`sin_cos` of its hashed angle) per lane.
    #[must_use]
    pub fn of_row(
        camera: &Camera,
        dof: &DepthOfField,
        xs: [u32; LANES],
        y: u32,
        width: u32,
        height: u32,
    ) -> LensSpan {
        let rotation = xs.map(|x| Vec2::from_angle(pixel_rotation(x, y)));
        Self::of_row_turned(camera, dof, xs, y, width, height, rotation)
    }

    /// [`Self::of_row`] with each pixel's rotation given (`Vec2::from_angle` of its
    /// `pixel_rotation`, as [`super::LensTables`] keeps them).
    #[must_use]
    pub fn of_row_turned(
        camera: &Camera,
        dof: &DepthOfField,
        xs: [u32; LANES],
        y: u32,
        width: u32,
        height: u32,
        rotation: [Vec2; LANES],
    ) -> LensSpan {
        let dir = camera.dirs_x8(xs, y, width, height);
        let origin = Vec3x8::splat(camera.eye);
        // `pinhole.origin + pinhole.dir * (focus_distance / pinhole.dir.dot(forward))`.
        let s = F8::splat(dof.focus_distance) / dir.dot(Vec3x8::splat(camera.forward));
        LensSpan {
            pinhole_origin: origin,
            pinhole_dir: dir,
            focus: origin + dir * s,
            cos: F8::from(rotation.map(|r| r.x)),
            sin: F8::from(rotation.map(|r| r.y)),
        }
    }

    /// `pixels[k].ray(camera, dof, spiral)` for each of the eight pixels.
    #[inline]
    #[must_use]
    pub fn rays(&self, camera: &Camera, dof: &DepthOfField, spiral: Vec2) -> [Ray; LANES] {
        rays_of(self.lanes(camera, dof, spiral))
    }

    /// [`Self::rays`] in SIMD lanes: `(origins, directions)`.
    #[inline]
    #[must_use]
    pub fn lanes(&self, camera: &Camera, dof: &DepthOfField, spiral: Vec2) -> (Vec3x8, Vec3x8) {
        let (sx, sy) = (F8::splat(spiral.x), F8::splat(spiral.y));
        // `rotation.rotate(spiral)`.
        let lx = self.cos * sx - self.sin * sy;
        let ly = self.sin * sx + self.cos * sy;
        // `aperture * (lens.x * right + lens.y * up)`.
        let a = F8::splat(dof.aperture);
        let axis = |r: f32, u: f32| a * (lx * F8::splat(r) + ly * F8::splat(u));
        let (right, up) = (camera.right, camera.up);
        let offset = Vec3x8 {
            x: axis(right.x, up.x),
            y: axis(right.y, up.y),
            z: axis(right.z, up.z),
        };
        let centre =
            offset.x.cmp_eq(F8::ZERO) & offset.y.cmp_eq(F8::ZERO) & offset.z.cmp_eq(F8::ZERO);
        let origin = offset + camera.eye;
        // `(focus − origin).normalize_or(pinhole.dir)`.
        let v = self.focus - origin;
        let rcp = F8::ONE / v.length();
        let ok = rcp.cmp_lt(F8::splat(f32::INFINITY)) & rcp.cmp_gt(F8::ZERO);
        // A lens point at the centre is the pinhole ray itself.
        let ray = |o: F8, d: F8, pin_o: F8, pin_d: F8| {
            (
                centre.blend(pin_o, o),
                centre.blend(pin_d, ok.blend(d * rcp, pin_d)),
            )
        };
        let (ox, dx) = ray(origin.x, v.x, self.pinhole_origin.x, self.pinhole_dir.x);
        let (oy, dy) = ray(origin.y, v.y, self.pinhole_origin.y, self.pinhole_dir.y);
        let (oz, dz) = ray(origin.z, v.z, self.pinhole_origin.z, self.pinhole_dir.z);
        let o = Vec3x8 {
            x: ox,
            y: oy,
            z: oz,
        };
        let d = Vec3x8 {
            x: dx,
            y: dy,
            z: dz,
        };
        (o, d)
    }
}

/// The eight rays of `(origins, directions)` in lanes.
#[inline]
#[must_use]
pub fn rays_of((o, d): (Vec3x8, Vec3x8)) -> [Ray; LANES] {
    let (o, d) = (o.to_lanes(), d.to_lanes());
    std::array::from_fn(|k| Ray {
        origin: o[k],
        dir: d[k],
    })
}

#[cfg(test)]
mod tests {
    use glam::Vec3;

    use super::*;
    use crate::camera_effects::vogel_spiral;

    /// Every lane of every field of a span, as bits.
    fn bits(s: &LensSpan) -> Vec<u32> {
        let v = |v: &Vec3x8| [v.x, v.y, v.z];
        [
            v(&s.pinhole_origin),
            v(&s.pinhole_dir),
            v(&s.focus),
            [s.cos, s.sin, s.sin],
        ]
        .iter()
        .flatten()
        .flat_map(|f| f.to_array().map(f32::to_bits))
        .collect()
    }

    #[test]
    fn eight_lens_rays_in_lanes_equal_each_pixels_ray_bit_for_bit() {
        let cam = Camera::look_at(
            Vec3::new(0.3, 1.5, -6.0),
            Vec3::new(0.0, 0.5, 0.0),
            Vec3::Y,
            1.8,
        )
        .unwrap();
        for (aperture, samples) in [(0.12, 6), (0.5, 17), (1e-30, 3), (0.0, 4)] {
            let dof = DepthOfField {
                aperture,
                focus_distance: 4.5,
                samples,
            };
            for (x0, y) in [(0, 0), (312, 179), (96, 40)] {
                let pixels: [LensPixel; LANES] =
                    std::array::from_fn(|k| LensPixel::new(&cam, &dof, x0 + k as u32, y, 320, 180));
                let span = LensSpan::new(&pixels);
                let xs = std::array::from_fn(|k| x0 + k as u32);
                let row = LensSpan::of_row(&cam, &dof, xs, y, 320, 180);
                assert_eq!(
                    bits(&row),
                    bits(&span),
                    "{aperture} {x0},{y}: the shared parts"
                );
                for i in 0..samples {
                    let spiral = vogel_spiral(i, samples);
                    let rays = span.rays(&cam, &dof, spiral);
                    for (k, (r, p)) in rays.iter().zip(&pixels).enumerate() {
                        let want = p.ray(&cam, &dof, spiral);
                        let bits = |r: &Ray| {
                            [r.origin.to_array(), r.dir.to_array()].map(|v| v.map(f32::to_bits))
                        };
                        assert_eq!(bits(r), bits(&want), "{aperture} {x0}+{k},{y} ray {i}");
                    }
                }
            }
        }
    }
}
