//! The parser never panics: not on arbitrary text, not on the chapters' files with random
//! edits (characters deleted, inserted, numbers replaced by extreme ones). Whatever it
//! accepts evaluates to no NaN.

use glam::Vec3;
use proptest::prelude::*;
use sdf_core::Sdf;

fn chapter_files() -> Vec<String> {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../..");
    [
        "chapters/02-3d/scenes/basic-objects.ron",
        "chapters/03-lighting/scenes/pbr-playground.ron",
        "chapters/04-shadows/scenes/soft.ron",
        "chapters/05-reflections/scenes/mirror-room.ron",
        "chapters/06-booleans/scenes/booleans.ron",
    ]
    .iter()
    .map(|rel| std::fs::read_to_string(root.join(rel)).unwrap())
    .collect()
}

/// What a file that parsed must satisfy: no NaN distance anywhere we look.
fn check(text: &str) {
    if let Ok(f) = sdf_scene::parse(text) {
        assert!(f.scene.validate().is_ok());
        let mut sdf = f.scene.sdf;
        for t in [0.0, 1.3] {
            sdf.set_time(t);
            for i in 0..64 {
                let a = i as f32 * 0.7;
                let p = Vec3::new(4.0 * a.sin(), 2.0 + 2.0 * a.cos(), 3.0 * (0.3 * a).sin());
                let d = sdf.distance(p);
                assert!(!d.is_nan(), "NaN at {p} for\n{text}");
                // The distance-only path and the material path agree to the bit.
                assert_eq!(d.to_bits(), sdf.sample(p).distance.to_bits(), "at {p}");
            }
        }
    }
}

/// One edit of a text.
#[derive(Clone, Debug)]
enum Edit {
    Delete(usize, usize),
    Insert(usize, &'static str),
    Number(usize, &'static str),
}

fn edit() -> impl Strategy<Value = Edit> {
    let tokens = prop::sample::select(vec![
        "(",
        ")",
        "[",
        "]",
        ",",
        ":",
        "\"",
        "-",
        "Sphere(radius: 1)",
        "Union(shapes: [",
        "NaN",
        "inf",
        "1e38",
        "-1e38",
        "0",
        "//",
        "/*",
        "Some(",
        "radius:",
        "material: \"x\"",
    ]);
    let numbers = prop::sample::select(vec![
        "0",
        "-0",
        "-1",
        "1e-40",
        "3.4e38",
        "1e39",
        "NaN",
        "-inf",
        "4294967296",
        "1000",
        "10001",
    ]);
    prop_oneof![
        (any::<usize>(), 1usize..20).prop_map(|(a, n)| Edit::Delete(a, n)),
        (any::<usize>(), tokens).prop_map(|(a, t)| Edit::Insert(a, t)),
        (any::<usize>(), numbers).prop_map(|(a, t)| Edit::Number(a, t)),
    ]
}

fn apply(text: &str, e: &Edit) -> String {
    let chars: Vec<char> = text.chars().collect();
    let at = |a: usize| a % (chars.len() + 1);
    let s = |r: std::ops::Range<usize>| chars[r].iter().collect::<String>();
    match *e {
        Edit::Delete(a, n) => {
            let a = at(a);
            let b = (a + n).min(chars.len());
            s(0..a) + &s(b..chars.len())
        }
        Edit::Insert(a, t) => {
            let a = at(a);
            s(0..a) + t + &s(a..chars.len())
        }
        Edit::Number(a, t) => {
            // Replace the number that starts at or after `a`.
            let mut i = at(a);
            while i < chars.len() && !chars[i].is_ascii_digit() {
                i += 1;
            }
            let mut j = i;
            while j < chars.len() && (chars[j].is_ascii_digit() || chars[j] == '.') {
                j += 1;
            }
            s(0..i) + t + &s(j..chars.len())
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]

    #[test]
    fn arbitrary_text_never_panics(text in "\\PC{0,300}") {
        check(&text);
    }

    #[test]
    fn ron_like_text_never_panics(text in "[()\\[\\]{},:\"a-zA-Z0-9_. \n-]{0,200}") {
        check(&text);
    }

    #[test]
    fn edited_chapter_files_never_panic(
        which in 0usize..5,
        edits in prop::collection::vec(edit(), 1..6),
    ) {
        let files = chapter_files();
        let mut text = files[which].clone();
        for e in &edits {
            text = apply(&text, e);
        }
        check(&text);
    }
}

#[test]
fn the_unedited_files_parse() {
    for text in chapter_files() {
        sdf_scene::parse(&text).unwrap();
        check(&text);
    }
}
