//! The compiled evaluator computes what the `sdf_core` functions compute: every primitive,
//! operator and transform of the format against the direct calls, at many points.

use glam::{Mat3, Vec2, Vec3};
use sdf_core::operators::{
    op_repeat, op_repeat_limited, op_smooth_intersect_with, op_smooth_subtract_with,
    op_smooth_union_with, SmoothKind,
};
use sdf_core::primitives::*;
use sdf_core::Sdf;
use sdf_scene::{parse, Program};

fn program(shapes: &str) -> Program {
    let text = format!(
        "(camera: Orbit(eye: (0, 1, -5), target: (0, 0, 0)),\n materials: [(name: \"a\", albedo: (1, 0, 0)), (name: \"b\", albedo: (0, 0, 1))],\n shapes: [{shapes}])"
    );
    parse(&text)
        .unwrap_or_else(|e| panic!("{e}\n{text}"))
        .scene
        .sdf
}

fn points() -> impl Iterator<Item = Vec3> {
    (0..4000).map(|i| {
        let t = i as f32 * 0.0173;
        Vec3::new(
            3.0 * (1.3 * t).sin(),
            2.5 * (0.71 * t).cos(),
            3.0 * (0.93 * t + 1.0).sin(),
        )
    })
}

#[track_caller]
fn same(shapes: &str, f: impl Fn(Vec3) -> f32, tol: f32) {
    let p = program(shapes);
    for q in points() {
        let (a, b) = (p.distance(q), f(q));
        assert!((a - b).abs() <= tol, "{shapes} at {q}: file {a}, code {b}");
    }
}

#[test]
fn every_primitive_is_the_core_function() {
    let c = Vec3::new(0.3, -0.2, 0.5);
    same("Plane(height: 0.5)", |p| sd_plane(p, 0.5), 0.0);
    same(
        "Plane(normal: (0, 0, 2), height: 0.5)",
        |p| sd_plane_normal(p, Vec3::Z, -0.5),
        0.0,
    );
    same(
        "Sphere(radius: 1.2, at: (0.3, -0.2, 0.5))",
        |p| sd_sphere(p - c, 1.2),
        0.0,
    );
    same(
        "Box(half: (1, 0.5, 0.25), at: (0.3, -0.2, 0.5))",
        |p| sd_box(p - c, Vec3::new(1.0, 0.5, 0.25)),
        0.0,
    );
    same(
        "RoundBox(half: (1, 0.5, 0.25), radius: 0.1)",
        |p| sd_round_box(p, Vec3::new(1.0, 0.5, 0.25), 0.1),
        0.0,
    );
    same(
        "Torus(major: 1, minor: 0.25)",
        |p| sd_torus(p, 1.0, 0.25),
        0.0,
    );
    same(
        "Capsule(a: (0, 0, 0), b: (1, 2, 0), radius: 0.3)",
        |p| sd_capsule(p, Vec3::ZERO, Vec3::new(1.0, 2.0, 0.0), 0.3),
        0.0,
    );
    same("Cylinder(radius: 0.7)", |p| sd_cylinder(p, 0.7), 0.0);
    same(
        "CappedCylinder(radius: 0.7, half_height: 1.1)",
        |p| sd_capped_cylinder(p, 0.7, 1.1),
        0.0,
    );
    same(
        "Cone(radius: 0.8, height: 1.5)",
        |p| sd_cone(p, 0.8, 1.5),
        0.0,
    );
    same(
        "Ellipsoid(radii: (1, 0.5, 0.8))",
        |p| sd_ellipsoid(p, Vec3::new(1.0, 0.5, 0.8)),
        0.0,
    );
    same("Octahedron(size: 1.3)", |p| sd_octahedron(p, 1.3), 0.0);
    same(
        "HexPrism(apothem: 0.6, half_length: 1)",
        |p| sd_hex_prism(p, Vec2::new(0.6, 1.0)),
        0.0,
    );
}

#[test]
fn operators_are_the_core_operators() {
    let a = |p: Vec3| sd_sphere(p - Vec3::X * 0.4, 1.0);
    let b = |p: Vec3| sd_box(p + Vec3::X * 0.4, Vec3::splat(0.8));
    let pair = "Sphere(radius: 1, at: (0.4, 0, 0)), Box(half: (0.8, 0.8, 0.8), at: (-0.4, 0, 0))";
    same(&format!("Union(shapes: [{pair}])"), |p| a(p).min(b(p)), 0.0);
    same(
        &format!("Intersect(shapes: [{pair}])"),
        |p| a(p).max(b(p)),
        0.0,
    );
    same(
        "Subtract(keep: Sphere(radius: 1, at: (0.4, 0, 0)), remove: Box(half: (0.8, 0.8, 0.8), at: (-0.4, 0, 0)))",
        |p| a(p).max(-b(p)),
        0.0,
    );
    for (name, kind) in [
        ("Quadratic", SmoothKind::Quadratic),
        ("Cubic", SmoothKind::Cubic),
        ("Exponential", SmoothKind::Exponential),
        ("Root", SmoothKind::Root),
        ("Round", SmoothKind::Round),
        ("Chamfer", SmoothKind::Chamfer),
    ] {
        let s = format!("smooth: (kind: {name}, k: 0.3)");
        same(
            &format!("Union(shapes: [{pair}], {s})"),
            |p| op_smooth_union_with(kind, a(p), b(p), 0.3),
            0.0,
        );
        same(
            &format!("Intersect(shapes: [{pair}], {s})"),
            |p| op_smooth_intersect_with(kind, a(p), b(p), 0.3),
            0.0,
        );
        same(
            &format!("Subtract(keep: Sphere(radius: 1, at: (0.4, 0, 0)), remove: Box(half: (0.8, 0.8, 0.8), at: (-0.4, 0, 0)), {s})"),
            |p| op_smooth_subtract_with(kind, a(p), b(p), 0.3),
            0.0,
        );
    }
    same(
        "Invert(shape: Sphere(radius: 2))",
        |p| -sd_sphere(p, 2.0),
        0.0,
    );
    same(
        "Round(radius: 0.2, shape: Box(half: (1, 1, 1)))",
        |p| sd_box(p, Vec3::ONE) - 0.2,
        0.0,
    );
}

#[test]
fn transforms_move_turn_and_scale_the_point() {
    same(
        "Translate(by: (1, 2, 3), shape: Torus(major: 1, minor: 0.2))",
        |p| sd_torus(p - Vec3::new(1.0, 2.0, 3.0), 1.0, 0.2),
        0.0,
    );
    // Turned 90° about y, a box long in x is long in z.
    same(
        "Rotate(axis: (0, 1, 0), degrees: 90, shape: Box(half: (2, 0.5, 0.25)))",
        |p| sd_box(p, Vec3::new(0.25, 0.5, 2.0)),
        1e-5,
    );
    let r = Mat3::from_rotation_z(0.5) * Mat3::from_rotation_y(0.3) * Mat3::from_rotation_x(0.2);
    same(
        "RotateEuler(degrees: (11.459156, 17.188734, 28.64789), shape: Box(half: (2, 0.5, 0.25)))",
        |p| sd_box(r.transpose() * p, Vec3::new(2.0, 0.5, 0.25)),
        1e-4,
    );
    // Uniform scale: still the exact distance.
    same(
        "Scale(factor: 2, shape: Sphere(radius: 1))",
        |p| sd_sphere(p, 2.0),
        1e-5,
    );
    same(
        "Scale(factor: 0.5, shape: Box(half: (1, 2, 1)))",
        |p| sd_box(p, Vec3::new(0.5, 1.0, 0.5)),
        1e-5,
    );
    same(
        "Repeat(period: (2, 0, 2), shape: Sphere(radius: 0.5))",
        |p| sd_sphere(op_repeat(p, Vec3::new(2.0, 0.0, 2.0)), 0.5),
        0.0,
    );
    same(
        "Repeat(period: (1, 1, 1), count: (2, 0, 1), shape: Sphere(radius: 0.3))",
        |p| {
            sd_sphere(
                op_repeat_limited(p, Vec3::ONE, Vec3::new(2.0, 0.0, 1.0)),
                0.3,
            )
        },
        0.0,
    );
}

#[test]
fn non_uniform_scale_is_a_bound() {
    // An ellipsoid made by stretching a sphere: never more than the true distance (checked
    // against the distance to points on the surface), and 1-Lipschitz.
    let p = program("ScaleXyz(factors: (2, 1, 0.5), shape: Sphere(radius: 1))");
    let surface: Vec<Vec3> = (0..4000)
        .map(|i| {
            let (a, b) = (i as f32 * 0.0123, i as f32 * 0.0371);
            Vec3::new(2.0 * a.cos() * b.sin(), b.cos(), 0.5 * a.sin() * b.sin())
        })
        .collect();
    for q in points() {
        let d = p.distance(q);
        let outside = d > 0.0;
        let nearest = surface
            .iter()
            .map(|s| (q - *s).length())
            .fold(f32::INFINITY, f32::min);
        if outside {
            assert!(d <= nearest + 1e-3, "at {q}: {d} > {nearest}");
        }
        let e = 1e-3;
        let g = Vec3::new(
            p.distance(q + Vec3::X * e) - p.distance(q - Vec3::X * e),
            p.distance(q + Vec3::Y * e) - p.distance(q - Vec3::Y * e),
            p.distance(q + Vec3::Z * e) - p.distance(q - Vec3::Z * e),
        ) / (2.0 * e);
        assert!(g.length() <= 1.01, "gradient {} at {q}", g.length());
    }
}

#[test]
fn materials_follow_the_sharp_operator() {
    let p = program(
        "Subtract(keep: Sphere(radius: 1, material: \"a\"), remove: Sphere(radius: 1, at: (1, 0, 0), material: \"b\"))",
    );
    // The cut face (inside a, on b's surface) has b's material; a's far side has a's.
    assert_eq!(p.sample(Vec3::new(0.0, 0.0, 0.0)).material, 2);
    assert_eq!(p.sample(Vec3::new(-1.0, 0.0, 0.0)).material, 1);
    let p = program("Union(material: \"b\", shapes: [Sphere(radius: 1), Sphere(radius: 1, at: (3, 0, 0), material: \"a\")])");
    assert_eq!(
        p.sample(Vec3::new(-1.0, 0.0, 0.0)).material,
        2,
        "inherited from the union"
    );
    assert_eq!(
        p.sample(Vec3::new(4.0, 0.0, 0.0)).material,
        1,
        "its own wins"
    );
    let p = program("Sphere(radius: 1)");
    assert_eq!(p.sample(Vec3::ZERO).material, 0, "default");
}

#[test]
fn bounded_skips_far_away_and_is_exact_near() {
    let text = "Bounded(bound: Sphere(radius: 1.5), margin: 0.5, shape: Subtract(keep: Sphere(radius: 1.5), remove: Box(half: (2, 0.3, 0.3))))";
    let p = program(text);
    for q in points() {
        let bound = sd_sphere(q, 1.5);
        let inner = sd_sphere(q, 1.5).max(-sd_box(q, Vec3::new(2.0, 0.3, 0.3)));
        let want = if bound > 0.5 { bound } else { inner };
        assert_eq!(p.distance(q), want, "{q}");
        assert!(p.distance(q) <= inner + 1e-6, "a bound");
    }
}

#[test]
fn animation_follows_the_time() {
    let mut p = program(
        "Oscillate(amplitude: (0, 0.3, 0), speed: 0.7, shape: Wobble(amplitude: 0.1, frequency: 2, speed: (1, 0.5, 2), shape: Sphere(radius: 1)))",
    );
    for t in [0.0f32, 0.8, 2.5] {
        p.set_time(t);
        for q in points().take(500) {
            let c = q - Vec3::new(0.0, 0.3, 0.0) * (0.7 * t).sin();
            let w = 0.1
                * (2.0 * c.x + t).sin()
                * (2.0 * c.y + 0.5 * t).sin()
                * (2.0 * c.z + 2.0 * t).sin();
            let want = (sd_sphere(c, 1.0) + w) / (1.0 + 0.1 * 2.0 * 3f32.sqrt());
            assert!((p.distance(q) - want).abs() < 1e-5, "t {t} at {q}");
        }
    }
}
