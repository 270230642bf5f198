//! Closed-form ray intersections: the ground truth the march is tested and measured against.
//!
//! Each returns the smallest `t >= 0` where the ray meets the surface (for a ray starting
//! inside a solid that is the exit point), or `None`.

use glam::Vec3;

use crate::ray::Ray;

/// Ray against the sphere of radius `r` centred at `centre`.
#[must_use]
pub fn ray_sphere(ray: &Ray, centre: Vec3, r: f32) -> Option<f32> {
    // Solve |o + t d - c|^2 = r^2 in f64 so the reference is more accurate than the march.
    // `dir` is unit length only to f32 precision, so keep `a = d·d` instead of assuming 1.
    let o = ray.origin.as_dvec3() - centre.as_dvec3();
    let d = ray.dir.as_dvec3();
    let a = d.length_squared();
    let b = o.dot(d);
    let c = o.length_squared() - f64::from(r) * f64::from(r);
    let disc = b * b - a * c;
    if disc < 0.0 {
        return None;
    }
    let s = disc.sqrt();
    let (t0, t1) = ((-b - s) / a, (-b + s) / a);
    if t0 >= 0.0 {
        Some(t0 as f32)
    } else if t1 >= 0.0 {
        Some(t1 as f32)
    } else {
        None
    }
}

/// Ray against the plane `dot(x, n) + offset = 0` (`n` unit length).
#[must_use]
pub fn ray_plane(ray: &Ray, n: Vec3, offset: f32) -> Option<f32> {
    let denom = ray.dir.as_dvec3().dot(n.as_dvec3());
    let dist = ray.origin.as_dvec3().dot(n.as_dvec3()) + f64::from(offset);
    if denom == 0.0 {
        return if dist == 0.0 { Some(0.0) } else { None };
    }
    let t = -dist / denom;
    (t >= 0.0).then_some(t as f32)
}

/// Ray against the axis-aligned box with half extents `half` centred at `centre` (slab method).
#[must_use]
pub fn ray_box(ray: &Ray, centre: Vec3, half: Vec3) -> Option<f32> {
    let o = ray.origin.as_dvec3() - centre.as_dvec3();
    let d = ray.dir.as_dvec3();
    let h = half.as_dvec3();
    let mut t_near = f64::NEG_INFINITY;
    let mut t_far = f64::INFINITY;
    for i in 0..3 {
        if d[i] == 0.0 {
            if o[i].abs() > h[i] {
                return None;
            }
            continue;
        }
        let a = (-h[i] - o[i]) / d[i];
        let b = (h[i] - o[i]) / d[i];
        t_near = t_near.max(a.min(b));
        t_far = t_far.min(a.max(b));
    }
    if t_near > t_far || t_far < 0.0 {
        return None;
    }
    Some(if t_near >= 0.0 { t_near } else { t_far } as f32)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn known_intersections() {
        let r = Ray::new(Vec3::new(0.0, 0.0, -5.0), Vec3::Z).unwrap();
        assert_eq!(ray_sphere(&r, Vec3::ZERO, 1.0), Some(4.0));
        assert_eq!(ray_box(&r, Vec3::ZERO, Vec3::ONE), Some(4.0));
        let down = Ray::new(Vec3::new(0.0, 2.0, 0.0), -Vec3::Y).unwrap();
        assert_eq!(ray_plane(&down, Vec3::Y, 0.0), Some(2.0));
        let level = Ray::new(Vec3::new(0.0, 1.0, 0.0), Vec3::Z).unwrap();
        assert_eq!(ray_plane(&level, Vec3::Y, 0.0), None);
        let inside = Ray::new(Vec3::ZERO, Vec3::X).unwrap();
        assert_eq!(ray_sphere(&inside, Vec3::ZERO, 1.0), Some(1.0));
        assert_eq!(ray_box(&inside, Vec3::ZERO, Vec3::ONE), Some(1.0));
    }
}
