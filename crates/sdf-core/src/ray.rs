//! The ray of slide ④: `p(t) = ro + t * rd`.

use glam::Vec3;

/// A half-line `origin + t * dir` for `t >= 0`; `dir` is unit length.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Where the ray starts (`ro`).
    pub origin: Vec3,
    /// Unit direction (`rd`).
    pub dir: Vec3,
}

impl Ray {
    /// A ray from `origin` along `dir`, which is normalised here.
    ///
    /// Returns `None` when either vector is not finite or `dir` has (near) zero length, so no
    /// NaN can enter a march through a ray.
    #[must_use]
    pub fn new(origin: Vec3, dir: Vec3) -> Option<Ray> {
        if !origin.is_finite() || !dir.is_finite() {
            return None;
        }
        let len = dir.length();
        if !(len > 1e-20) || !len.is_finite() {
            return None;
        }
        Some(Ray {
            origin,
            dir: dir / len,
        })
    }

    /// The point at parameter `t`: `ro + t * rd`.
    #[inline]
    #[must_use]
    pub fn at(&self, t: f32) -> Vec3 {
        self.origin + t * self.dir
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rejects_degenerate_directions() {
        assert!(Ray::new(Vec3::ZERO, Vec3::ZERO).is_none());
        assert!(Ray::new(Vec3::ZERO, Vec3::new(f32::NAN, 0.0, 1.0)).is_none());
        assert!(Ray::new(Vec3::splat(f32::INFINITY), Vec3::X).is_none());
        assert!(Ray::new(Vec3::ZERO, Vec3::new(f32::INFINITY, 0.0, 0.0)).is_none());
        let r = Ray::new(Vec3::ZERO, Vec3::new(0.0, 0.0, 5.0)).unwrap();
        assert!((r.dir.length() - 1.0).abs() < 1e-6);
        assert_eq!(r.at(2.0), Vec3::new(0.0, 0.0, 2.0));
    }
}
