//! Every kind of bad scene file is refused with a message naming the field (or, for syntax,
//! the position), the value and the limit; semantic errors carry the line and column of the
//! offending value.

use sdf_scene::{parse, SceneError};

const CAMERA: &str = "camera: Orbit(eye: (0, 1, -5), target: (0, 0, 0)),";

/// A file with `extra` top-level fields and `shapes`, one item per line starting at line 3.
fn file(extra: &str, shapes: &str) -> String {
    format!("(\n    {CAMERA} {extra}\n    shapes: [\n{shapes}\n    ],\n)")
}

fn error(text: &str) -> SceneError {
    match parse(text) {
        Ok(_) => panic!("accepted:\n{text}"),
        Err(e) => e,
    }
}

#[track_caller]
fn assert_error(text: &str, path: &str, message: &str) -> SceneError {
    let e = error(text);
    assert_eq!(e.path, path, "{e}");
    assert!(e.message.contains(message), "want `{message}`, got: {e}");
    assert!(e.line > 0 && e.col > 0, "no position: {e}");
    e
}

#[test]
fn a_valid_minimal_file_parses() {
    let f = parse(&file("", "        Sphere(radius: 1),")).unwrap();
    assert_eq!(f.scene.materials.len(), 1, "only the default material");
    assert_eq!(f.material_names, vec!["default".to_string()]);
}

#[test]
fn negative_and_zero_sizes_name_the_field_and_its_position() {
    let text = file(
        "",
        "        Sphere(radius: 1),\n        Box(half: (1, 1, 1)),\n        Sphere(radius: -1),",
    );
    let e = assert_error(&text, "shapes[2].radius", "must be > 0, got -1");
    assert_eq!((e.line, e.col), (6, 24), "{e}");
    assert_eq!(e.to_string(), "6:24: shapes[2].radius: must be > 0, got -1");
    assert_error(
        &file("", "Torus(major: 1, minor: 0)"),
        "shapes[0].minor",
        "must be > 0, got 0",
    );
    let e = assert_error(
        &file("", "Box(half: (1, 0, 1))"),
        "shapes[0].half[1]",
        "must be > 0, got 0",
    );
    assert_eq!(e.line, 4);
    assert_error(
        &file(
            "",
            "Union(shapes: [Sphere(radius: 1), Capsule(a: (0,0,0), b: (0,1,0), radius: -0.5)])",
        ),
        "shapes[0].shapes[1].radius",
        "must be > 0, got -0.5",
    );
    assert_error(
        &file("", "RoundBox(half: (1, 0.5, 1), radius: 0.6)"),
        "shapes[0].radius",
        "at most the smallest half extent 0.5",
    );
}

#[test]
fn nan_and_infinity_are_refused() {
    assert_error(
        &file("", "Sphere(radius: NaN)"),
        "shapes[0].radius",
        "must be a finite number, got NaN",
    );
    assert_error(
        &file("", "Sphere(radius: inf)"),
        "shapes[0].radius",
        "finite number, got inf",
    );
    assert_error(
        &file("", "Translate(by: (0, -inf, 0), shape: Sphere(radius: 1))"),
        "shapes[0].by[1]",
        "finite number, got -inf",
    );
    assert_error(
        &file(
            "materials: [(name: \"m\", albedo: (NaN, 0, 0))],",
            "Sphere(radius: 1)",
        ),
        "materials[0].albedo[0]",
        "finite",
    );
    assert_error(
        &file("march: (epsilon: NaN),", "Sphere(radius: 1)"),
        "march.epsilon",
        "finite",
    );
}

#[test]
fn unknown_shapes_and_fields_are_syntax_errors_with_position() {
    let e = error(&file("", "        Blob(radius: 1)"));
    assert!(e.message.contains("Blob") && e.path.is_empty(), "{e}");
    assert_eq!(e.line, 4, "{e}");
    let e = error(&file("", "        Sphere(radius: 1, colour: 3)"));
    assert!(
        e.message.contains("colour") && e.message.contains("radius"),
        "{e}"
    );
    assert_eq!(e.line, 4, "{e}");
    let e = error(&file("fog: 3,", "Sphere(radius: 1)"));
    assert!(e.message.contains("fog"), "{e}");
    let e = error(&file("", "Sphere()"));
    assert!(e.message.contains("radius"), "missing field named: {e}");
    let e = error("(camera: Orbit(eye: (0, 1, -5), target: (0, 0, 0)), shapes: [Sphere(radius: 1)");
    assert!(e.line == 1 && e.col > 1, "{e}");
    let e = error("");
    assert!(e.line >= 1, "{e}");
}

#[test]
fn missing_material_is_named() {
    let text = file(
        "materials: [(name: \"red\", albedo: (1, 0, 0)), (name: \"blue\", albedo: (0, 0, 1))],",
        "Plane(material: \"red\"),\n Sphere(radius: 1, material: \"gold\")",
    );
    let e = assert_error(
        &text,
        "shapes[1].material",
        "no material named `gold` (defined: blue, red)",
    );
    assert_eq!(e.line, 5);
    assert_error(
        &file("", "Union(material: \"x\", shapes: [Sphere(radius: 1)])"),
        "shapes[0].material",
        "no material named `x` (defined: none)",
    );
    assert_error(
        &file(
            "materials: [(name: \"a\", albedo: (1, 0, 0)), (name: \"a\", albedo: (0, 0, 1))],",
            "Sphere(radius: 1)",
        ),
        "materials[1].name",
        "defined twice",
    );
    assert_error(
        &file(
            "materials: [(name: \"a\", albedo: (1, 0, 0), roughness: 2)],",
            "Sphere(radius: 1)",
        ),
        "materials[0].roughness",
        "must be in [0, 1], got 2",
    );
}

#[test]
fn absurd_sizes_hit_the_stated_limits() {
    assert_error(
        &file("march: (max_steps: 20000),", "Sphere(radius: 1)"),
        "march.max_steps",
        "1..=10000, got 20000",
    );
    assert_error(
        &file("march: (max_steps: 0),", "Sphere(radius: 1)"),
        "march.max_steps",
        "got 0",
    );
    assert_error(
        &file(
            "",
            "Repeat(period: (2, 2, 2), count: (1, 1001, 1), shape: Sphere(radius: 0.5))",
        ),
        "shapes[0].count[1]",
        "at most 1000 copies per side, got 1001",
    );
    assert_error(
        &file("", "Sphere(radius: 1e7)"),
        "shapes[0].radius",
        "within ±1e6",
    );
    assert_error(
        &file("effects: (shadow_steps: 100000),", "Sphere(radius: 1)"),
        "effects.shadow_steps",
        "1..=10000",
    );
    assert_error(
        &file(
            "effects: (reflections: (bounces: 17)),",
            "Sphere(radius: 1)",
        ),
        "effects.reflections.bounces",
        "at most 16",
    );
    let lights = (0..9)
        .map(|_| "Point(position: (0, 5, 0), radius: 1)")
        .collect::<Vec<_>>()
        .join(", ");
    assert_error(
        &file(&format!("lights: [{lights}],"), "Sphere(radius: 1)"),
        "lights",
        "at most 8 lights, got 9",
    );
    // Nesting deeper than the evaluator's stacks.
    let mut deep = "Sphere(radius: 1)".to_string();
    for _ in 0..40 {
        deep = format!("Translate(by: (0, 0, 0), shape: Round(radius: 0, shape: {deep}))");
    }
    let e = error(&file("", &deep));
    assert!(
        e.message.contains("deeper than 30") || e.message.contains("recursion"),
        "{e}"
    );
    // More nodes than the limit.
    let many = (0..10_001)
        .map(|_| "Sphere(radius: 1)")
        .collect::<Vec<_>>()
        .join(",");
    assert_error(
        &file("", &format!("Union(shapes: [{many}])")),
        "shapes[0].shapes[9999]",
        "more than 10000 nodes",
    );
    let huge = " ".repeat(sdf_scene::MAX_TEXT_BYTES + 1);
    assert!(error(&huge).message.contains("more than the limit"));
}

#[test]
fn camera_lights_and_effects_are_checked() {
    let text = "(camera: Orbit(eye: (0, 0, 0), target: (0, 0, 0)), shapes: [Sphere(radius: 1)])";
    assert_error(text, "camera.target", "eye and target must differ");
    let text =
        "(camera: Orbit(eye: (0, 1, -5), target: (0, 0, 0), zoom: 0), shapes: [Sphere(radius: 1)])";
    assert_error(text, "camera.zoom", "must be > 0");
    assert_error(
        &file(
            "lights: [Directional(toward: (0, 0, 0))],",
            "Sphere(radius: 1)",
        ),
        "lights[0].toward",
        "non-zero direction",
    );
    assert_error(
        &file(
            "lights: [Point(position: (0, 5, 0), radius: 1, shadows: Soft(k: -1))],",
            "Sphere(radius: 1)",
        ),
        "lights[0].shadows.k",
        "got -1",
    );
    assert_error(
        &file("effects: (gamma: 0),", "Sphere(radius: 1)"),
        "effects.gamma",
        "must be in [0.1, 10]",
    );
    assert_error(
        &file(
            "effects: (fog: Height(density: 0.1, falloff: 0, colour: (1, 1, 1))),",
            "Sphere(radius: 1)",
        ),
        "effects.fog.falloff",
        "must be > 0",
    );
    assert_error(&file("", ""), "shapes", "at least one shape");
    assert_error(
        &file("", "Union(shapes: [])"),
        "shapes[0].shapes",
        "at least one shape",
    );
    assert_error(
        &file("", "Repeat(period: (0, 0, 0), shape: Sphere(radius: 1))"),
        "shapes[0].period",
        "at least one axis",
    );
    assert_error(
        &file("", "Scale(factor: 0, shape: Sphere(radius: 1))"),
        "shapes[0].factor",
        "must be in",
    );
}

#[test]
fn resolution_must_fit_in_memory() {
    let ok = parse(&file("resolution: (320, 180),", "Sphere(radius: 1)")).unwrap();
    assert_eq!(ok.resolution, Some((320, 180)));
    assert_error(
        &file("resolution: (0, 180),", "Sphere(radius: 1)"),
        "resolution[0]",
        "1..=16384 pixels, got 0",
    );
    assert_error(
        &file("resolution: (16384, 8193),", "Sphere(radius: 1)"),
        "resolution",
        "more than the limit of 67108864 (64 Mpixel)",
    );
}
