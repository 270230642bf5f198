//! The matrix-free look-at camera: orthonormal, right-handed frames for random cameras, and
//! pixel rays at the angles the zoom implies.
//!
//! Tolerances: the frame is built from f32 normalisations and cross products of unit vectors,
//! each good to a few ulps (1 ulp at 1.0 is 1.2e-7), so unit lengths and dot products are
//! checked to 1e-6. Where the result depends on `world_up x forward`, its rounding is divided
//! by that vector's length, which the tests keep above 0.05 (2e-5). Angles are computed in
//! f64 with `atan2(|a x b|, a.b)` (well conditioned near 0, unlike `acos`) and compared to
//! 2e-6 rad: the ray direction is an f32 normalisation of `forward * zoom + uv.x * right +
//! uv.y * up`, off by a few ulps per component.

mod common;

use common::*;
use glam::{Vec2, Vec3};
use sdf_core::camera::MAX_PITCH;
use sdf_core::{Camera, OrbitCamera};

fn angle(a: Vec3, b: Vec3) -> f64 {
    let (a, b) = (a.as_dvec3(), b.as_dvec3());
    a.cross(b).length().atan2(a.dot(b))
}

fn assert_orthonormal(c: &Camera) {
    for (name, v) in [("forward", c.forward), ("right", c.right), ("up", c.up)] {
        assert!(
            v.is_finite() && (v.length() - 1.0).abs() < 1e-6,
            "{name} = {v} is not unit: {c:?}"
        );
    }
    assert!(c.forward.dot(c.right).abs() < 1e-6, "{c:?}");
    assert!(c.forward.dot(c.up).abs() < 1e-6, "{c:?}");
    assert!(c.right.dot(c.up).abs() < 1e-6, "{c:?}");
    // Right-handed in the documented order: right x up = forward (up = forward x right).
    assert!(
        (c.right.cross(c.up) - c.forward).length() < 2e-6,
        "frame is not right-handed: {c:?}"
    );
}

#[test]
fn random_look_at_cameras_have_orthonormal_frames() {
    let mut rng = Rng::new(501);
    let mut checked = 0;
    for i in 0..20_000 {
        let eye = rng.in_box(Vec3::splat(10.0));
        let target = rng.in_box(Vec3::splat(10.0));
        if (eye - target).length() < 1e-2 {
            continue;
        }
        let world_up = if i % 2 == 0 { Vec3::Y } else { rng.unit_vec3() };
        let zoom = rng.range_f32(0.2, 5.0);
        let c = Camera::look_at(eye, target, world_up, zoom).unwrap();
        assert_eq!((c.eye, c.zoom), (eye, zoom));
        let expect = (target.as_dvec3() - eye.as_dvec3()).normalize().as_vec3();
        assert!(angle(c.forward, expect) < 2e-6, "{c:?}");
        // A world_up (nearly) parallel to the view is the subject of
        // `looking_nearly_along_world_up_gives_an_orthonormal_frame` (a known bug); here
        // the two are at least ~3 degrees apart.
        if world_up.cross(c.forward).length() > 0.05 {
            assert_orthonormal(&c);
            // Right is horizontal with respect to world_up, and up leans towards it.
            assert!(c.right.dot(world_up).abs() < 2e-5, "{c:?}");
            assert!(c.up.dot(world_up) > 0.0, "{c:?}");
            checked += 1;
        }
    }
    assert!(checked > 15_000);
}

#[test]
fn looking_exactly_along_an_axis_world_up_gives_a_frame() {
    // world_up x forward is exactly zero: the documented fallback picks another up vector.
    let mut rng = Rng::new(502);
    for _ in 0..2000 {
        let target = rng.in_box(Vec3::splat(5.0));
        let d = rng.range_f32(0.1, 10.0);
        for up in [Vec3::X, Vec3::Y, Vec3::Z, -Vec3::Y] {
            for eye in [target + up * d, target - up * d] {
                let c = Camera::look_at(eye, target, up, 1.0).unwrap();
                assert_orthonormal(&c);
            }
        }
    }
}

/// `Camera::look_at` falls back to another up vector only when `world_up x forward` is
/// exactly zero. When it is merely tiny (world_up not axis-aligned, eye placed along it, so
/// `forward` is `-world_up` up to rounding), the normalised cross product is rounding noise:
/// `right` is not perpendicular to `forward` and `up = forward x right` is not unit length.
/// Example: world_up = normalize(1, 2, 3), target (0.3, 0.1, 0.7), eye = target + world_up
/// gives forward . right = 0.19 and |up| = 0.982 (an 11 degree skew).
#[test]
fn looking_nearly_along_world_up_gives_an_orthonormal_frame() {
    let up = Vec3::new(1.0, 2.0, 3.0).normalize();
    let target = Vec3::new(0.3, 0.1, 0.7);
    let c = Camera::look_at(target + up, target, up, 1.0).unwrap();
    assert_orthonormal(&c);
    let mut rng = Rng::new(506);
    for _ in 0..2000 {
        let target = rng.in_box(Vec3::splat(5.0));
        let up = rng.unit_vec3();
        let d = rng.range_f32(0.1, 10.0);
        for eye in [target + up * d, target - up * d] {
            let c = Camera::look_at(eye, target, up, 1.0).unwrap();
            assert_orthonormal(&c);
        }
    }
}

#[test]
fn ray_angles_follow_the_zoom() {
    let mut rng = Rng::new(503);
    for _ in 0..5000 {
        let eye = rng.in_box(Vec3::splat(10.0));
        let target = eye + rng.unit_vec3() * rng.range_f32(0.5, 10.0);
        let zoom = rng.range_f32(0.3, 4.0);
        let aspect = rng.range_f32(0.5, 3.0);
        let c = Camera::look_at(eye, target, Vec3::Y, zoom).unwrap();
        let (z, a) = (f64::from(zoom), f64::from(aspect));

        // Centre: straight ahead.
        let r = c.ray(Vec2::ZERO);
        assert_eq!(r.origin, eye);
        assert!(angle(r.dir, c.forward) < 2e-6);
        // Left and right edge of the centre row: atan(aspect / zoom), in the right/forward
        // plane (no up component), on the correct side.
        for sx in [-1.0f32, 1.0] {
            let r = c.ray(Vec2::new(sx * aspect, 0.0));
            assert!((r.dir.length() - 1.0).abs() < 1e-6);
            let got = angle(r.dir, c.forward);
            assert!(
                (got - (a / z).atan()).abs() < 2e-6,
                "{got} vs atan({a}/{z})"
            );
            assert!(r.dir.dot(c.up).abs() < 1e-6);
            assert!(r.dir.dot(c.right) * sx > 0.0);
        }
        // Top and bottom of the centre column: atan(1 / zoom), half the vertical field of view.
        for sy in [-1.0f32, 1.0] {
            let r = c.ray(Vec2::new(0.0, sy));
            let got = angle(r.dir, c.forward);
            assert!((got - (1.0 / z).atan()).abs() < 2e-6);
            assert!(r.dir.dot(c.up) * sy > 0.0 && r.dir.dot(c.right).abs() < 1e-6);
        }
        // Image-plane corners: atan(sqrt(aspect^2 + 1) / zoom), in the right quadrant.
        for (sx, sy) in [(-1.0f32, -1.0f32), (-1.0, 1.0), (1.0, -1.0), (1.0, 1.0)] {
            let r = c.ray(Vec2::new(sx * aspect, sy));
            let got = angle(r.dir, c.forward);
            assert!((got - (a * a + 1.0).sqrt().atan2(z)).abs() < 2e-6);
            assert!(r.dir.dot(c.right) * sx > 0.0 && r.dir.dot(c.up) * sy > 0.0);
        }
    }
}

#[test]
fn pixel_rays_through_the_corners() {
    let mut rng = Rng::new(504);
    for _ in 0..2000 {
        // Odd heights have a pixel row exactly at the centre.
        let height = 2 * (rng.next_u64() % 300) as u32 + 1;
        let width = 1 + (rng.next_u64() % 900) as u32;
        let zoom = rng.range_f32(0.3, 4.0);
        let c = Camera::look_at(
            rng.in_box(Vec3::splat(5.0)),
            rng.in_box(Vec3::splat(5.0)) + Vec3::splat(20.0),
            Vec3::Y,
            zoom,
        )
        .unwrap();
        let (w, h, z) = (f64::from(width), f64::from(height), f64::from(zoom));
        // Pixel centres: the outermost columns are half a pixel inside the image edge, at
        // uv.x = +-(w - 1) / h; the outermost rows at uv.y = +-(h - 1) / h.
        let ux = (w - 1.0) / h;
        let uy = (h - 1.0) / h;
        let corners = [
            (0, 0, -1.0, 1.0),
            (width - 1, 0, 1.0, 1.0),
            (0, height - 1, -1.0, -1.0),
            (width - 1, height - 1, 1.0, -1.0),
        ];
        for (x, y, sx, sy) in corners {
            let r = c.ray_for_pixel(x, y, width, height);
            let got = angle(r.dir, c.forward);
            let expect = ux.hypot(uy).atan2(z);
            assert!(
                (got - expect).abs() < 2e-6,
                "pixel ({x}, {y}) of {width}x{height}: {got} vs {expect}"
            );
            // Row 0 is the top, column 0 the left.
            if width > 1 {
                assert!(f64::from(r.dir.dot(c.right)) * sx > 0.0);
            }
            if height > 1 {
                assert!(f64::from(r.dir.dot(c.up)) * sy > 0.0);
            }
        }
        // The centre row's last pixel: atan(((w - 1) / h) / zoom), horizontal.
        let r = c.ray_for_pixel(width - 1, height / 2, width, height);
        assert!((angle(r.dir, c.forward) - ux.atan2(z)).abs() < 2e-6);
        assert!(r.dir.dot(c.up).abs() < 1e-6);
        // As the image gets wide that tends to atan(aspect / zoom): the half-pixel inset is
        // 1 / h in uv, so the gap is at most the derivative times 1 / h.
        let aspect = w / h;
        let gap = ((aspect / z).atan() - ux.atan2(z)).abs();
        assert!(gap <= 1.0 / (h * z) + 1e-9, "{gap}");
    }
}

#[test]
fn orbit_camera_looks_at_its_target_from_its_distance() {
    let mut rng = Rng::new(505);
    for _ in 0..5000 {
        let o = OrbitCamera {
            target: rng.in_box(Vec3::splat(5.0)),
            yaw: rng.range_f32(-7.0, 7.0),
            pitch: rng.range_f32(-MAX_PITCH, MAX_PITCH),
            distance: rng.range_f32(0.5, 20.0),
            zoom: rng.range_f32(0.3, 4.0),
        };
        let eye = o.eye();
        let d = (eye - o.target).as_dvec3();
        assert!((d.length() - f64::from(o.distance)).abs() < 1e-5 * f64::from(o.distance));
        // Elevation: positive pitch puts the eye above the target.
        let elev = (d.y / d.length()).asin();
        assert!(
            (elev - f64::from(o.pitch)).abs() < 1e-4,
            "{elev} vs {}",
            o.pitch
        );
        let c = o.camera().unwrap();
        assert_orthonormal(&c);
        assert!(angle(c.forward, (-d).as_vec3()) < 1e-5);
        // from_eye recovers the same eye.
        let back = OrbitCamera::from_eye(eye, o.target, o.zoom);
        assert!(
            (back.eye() - eye).length() < 1e-4 * o.distance.max(1.0),
            "{:?} vs {eye}",
            back.eye()
        );
    }
}
