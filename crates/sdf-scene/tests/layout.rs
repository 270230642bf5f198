//! Scene files march less too: the floor plane analytically and a box around the other
//! top-level shapes (`sdf_scene::build::bounds`). The box must hold every surface: checked by
//! sampling each chapter's file, and shape by shape against the primitives' extents.

use glam::Vec3;
use sdf_core::accel::{layout_violation, Aabb};
use sdf_core::Sdf;

fn root() -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

fn file(rel: &str) -> sdf_scene::SceneFile {
    sdf_scene::load(&root().join(rel)).unwrap()
}

#[test]
fn chapter_files_have_layouts_that_bound_their_shapes() {
    let region = Aabb::new(Vec3::new(-8.0, -1.0, -8.0), Vec3::new(8.0, 8.0, 8.0));
    // The catalogue's non-uniform scale by (1.5, 1, 0.6) makes its field a bound that
    // underestimates the distance up to 1.5 / 0.6 = 2.5 times: allow that much.
    for (rel, slack) in [
        ("chapters/02-3d/scenes/basic-objects.ron", 1.0),
        ("chapters/02-3d/scenes/catalogue.ron", 2.5 * 1.01),
        ("chapters/03-lighting/scenes/pbr-playground.ron", 1.0),
        ("chapters/04-shadows/scenes/hard.ron", 1.0),
        ("chapters/06-booleans/scenes/booleans.ron", 1.0),
    ] {
        let f = file(rel);
        let layout = f
            .scene
            .sdf
            .layout()
            .unwrap_or_else(|| panic!("{rel}: no layout"));
        assert_eq!(layout.floor, Some(0.0), "{rel}");
        assert_eq!(
            layout_violation(&f.scene.sdf, &layout, region, 100_000, slack),
            None,
            "{rel}: a surface outside {:?}",
            layout.bounds
        );
    }
    // The mirror room is a complement (an inverted box): unbounded, so no layout.
    let room = file("chapters/05-reflections/scenes/mirror-room.ron");
    assert!(room.scene.sdf.layout().is_none());
}

fn layout_of(shapes: &str) -> Option<sdf_core::accel::Layout> {
    let text = format!("(shapes: [{shapes}], camera: Orbit(eye: (0, 2, -5), target: (0, 0, 0)))");
    sdf_scene::parse(&text)
        .unwrap_or_else(|e| panic!("{text}: {e}"))
        .scene
        .sdf
        .layout()
}

#[test]
fn boxes_follow_the_operators() {
    let b = |s: &str| layout_of(s).map(|l| l.bounds);
    let near = |a: Aabb, min: Vec3, max: Vec3| {
        (a.min - (min - 0.01)).abs().max_element() < 1e-4
            && (a.max - (max + 0.01)).abs().max_element() < 1e-4
    };
    let s = b("Sphere(radius: 1, at: (1, 2, 3))").unwrap();
    assert!(
        near(s, Vec3::new(0.0, 1.0, 2.0), Vec3::new(2.0, 3.0, 4.0)),
        "{s:?}"
    );
    let t = b("Translate(by: (0, 1, 0), shape: Box(half: (1, 2, 3)))").unwrap();
    assert!(
        near(t, Vec3::new(-1.0, -1.0, -3.0), Vec3::new(1.0, 3.0, 3.0)),
        "{t:?}"
    );
    let r = b("Repeat(period: (2, 0, 0), count: (3, 0, 0), shape: Sphere(radius: 0.5))").unwrap();
    assert!(
        near(r, Vec3::new(-6.5, -0.5, -0.5), Vec3::new(6.5, 0.5, 0.5)),
        "{r:?}"
    );
    let u = b(
        "Union(shapes: [Sphere(radius: 1), Sphere(radius: 1, at: (3, 0, 0))], smooth: (k: 0.5))",
    )
    .unwrap();
    assert!(
        near(u, Vec3::new(-1.5, -1.5, -1.5), Vec3::new(4.5, 1.5, 1.5)),
        "{u:?}"
    );
    // A quarter turn about y maps the long x side onto z.
    let q = b("Rotate(axis: (0, 1, 0), degrees: 90, shape: Box(half: (2, 1, 0.5)))").unwrap();
    assert!(q.max.z >= 1.999 && q.max.x >= 0.499, "{q:?}");
    // Unbounded shapes give no layout; a plane among bounded shapes is the floor.
    assert!(layout_of("Cylinder(radius: 1)").is_none());
    assert!(layout_of("Repeat(period: (2, 0, 2), shape: Sphere(radius: 0.5))").is_none());
    let l = layout_of("Plane(height: -1), Sphere(radius: 1)").unwrap();
    assert_eq!(l.floor, Some(-1.0));
    assert!(layout_of("Plane(height: 0), Plane(height: 1)").is_none());
}
