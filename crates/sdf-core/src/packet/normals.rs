//! Surface normals of eight points at once: [`crate::normals`] lane by lane, bit for bit.

use glam::Vec3;

use super::vec::{Vec3x8, F8};
use crate::normals::NormalMethod;
use crate::sdf::Sdf;

/// Lane-wise [`crate::normals::gradient`]: the same stencil, the same operation order.
#[inline]
#[must_use]
pub fn gradient_x8<S: Sdf + ?Sized>(sdf: &S, p: Vec3x8, method: NormalMethod, h: f32) -> Vec3x8 {
    let f = |offset: Vec3| sdf.distance_x8(p + Vec3x8::splat(offset));
    match method {
        NormalMethod::Forward => {
            let d = sdf.distance_x8(p);
            let hh = F8::splat(h);
            Vec3x8 {
                x: (f(Vec3::X * h) - d) / hh,
                y: (f(Vec3::Y * h) - d) / hh,
                z: (f(Vec3::Z * h) - d) / hh,
            }
        }
        NormalMethod::Central => {
            let s = F8::splat(2.0 * h);
            Vec3x8 {
                x: (f(Vec3::X * h) - f(-(Vec3::X * h))) / s,
                y: (f(Vec3::Y * h) - f(-(Vec3::Y * h))) / s,
                z: (f(Vec3::Z * h) - f(-(Vec3::Z * h))) / s,
            }
        }
        NormalMethod::Tetrahedron => {
            let k = [
                Vec3::new(1.0, -1.0, -1.0),
                Vec3::new(-1.0, -1.0, 1.0),
                Vec3::new(-1.0, 1.0, -1.0),
                Vec3::new(1.0, 1.0, 1.0),
            ];
            let term = |k: Vec3| {
                let d = f(k * h);
                Vec3x8 {
                    x: F8::splat(k.x) * d,
                    y: F8::splat(k.y) * d,
                    z: F8::splat(k.z) * d,
                }
            };
            let g = term(k[0]) + term(k[1]) + term(k[2]) + term(k[3]);
            let s = F8::splat(4.0 * h);
            Vec3x8 {
                x: g.x / s,
                y: g.y / s,
                z: g.z / s,
            }
        }
    }
}

/// Lane-wise [`crate::normals::normal`]: the unit gradient, or the lane's `fallback` where
/// the gradient vanishes or is not finite.
#[inline]
#[must_use]
pub fn normal_x8<S: Sdf + ?Sized>(
    sdf: &S,
    p: Vec3x8,
    method: NormalMethod,
    h: f32,
    fallback: Vec3x8,
) -> Vec3x8 {
    gradient_x8(sdf, p, method, h).normalized_or(fallback)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::normals::{normal, DEFAULT_NORMAL_STEP};
    use crate::scenes::BasicObjects;

    #[test]
    fn every_lane_equals_the_scalar_normal() {
        let mut seed = 5u32;
        let mut rnd = || {
            seed = seed.wrapping_mul(1_664_525).wrapping_add(1_013_904_223);
            (seed >> 8) as f32 / (1 << 24) as f32 * 6.0 - 3.0
        };
        for method in [
            NormalMethod::Forward,
            NormalMethod::Central,
            NormalMethod::Tetrahedron,
        ] {
            for _ in 0..500 {
                let p: [Vec3; 8] = std::array::from_fn(|_| Vec3::new(rnd(), rnd() + 1.5, rnd()));
                let fb: [Vec3; 8] = std::array::from_fn(|i| Vec3::new(0.0, 0.0, i as f32));
                let got = normal_x8(
                    &BasicObjects,
                    Vec3x8::from_lanes(&p),
                    method,
                    DEFAULT_NORMAL_STEP,
                    Vec3x8::from_lanes(&fb),
                )
                .to_lanes();
                for i in 0..8 {
                    let want = normal(&BasicObjects, p[i], method, DEFAULT_NORMAL_STEP, fb[i]);
                    assert_eq!(
                        got[i].to_array().map(f32::to_bits),
                        want.to_array().map(f32::to_bits),
                        "{method:?} {}",
                        p[i]
                    );
                }
            }
        }
        // The fallback where the gradient vanishes (inside a flat region).
        let flat = |_: Vec3| 1.0f32;
        let n = normal_x8(
            &flat,
            Vec3x8::splat(Vec3::ZERO),
            NormalMethod::Central,
            1e-3,
            Vec3x8::splat(Vec3::Y),
        );
        assert_eq!(n.to_lanes()[3], Vec3::Y);
    }
}
