//! # Workshop exercises, two per chapter
//!
//! Each exercise is a starting point in `src/chNN/` that compiles but is wrong (a placeholder),
//! a reference solution in `src/solutions/chNN.rs`, and a check in `src/checks/chNN.rs` that
//! compares your code with an independent reference (a closed form, f64, or `sdf_core`) and
//! says which sample or pixel is off, expected against got, and by how much.
//!
//! ```sh
//! cargo run --release -p exercises -- list
//! cargo run --release -p exercises -- check ch03-2            # your code
//! cargo run --release -p exercises -- check ch03-2 --png out.png   # and look at it
//! cargo run --release -p exercises -- check all --solution    # the reference solutions
//! cargo test --release -p exercises ch03_blinn_phong
//! ```
//!
//! `pristine-hashes.txt` holds a fingerprint of every untouched starting point, so the tests
//! know whether a file is still the starting point (its check must fail) or has been edited
//! (its check is then yours to pass); see `tests/exercises.rs`.

pub mod check;
pub mod checks;
pub mod common;
pub mod picture;
pub mod solutions;

pub mod ch01;
pub mod ch02;
pub mod ch03;
pub mod ch04;
pub mod ch05;
pub mod ch06;
pub mod ch07;

use check::{fingerprint, guarded, Report};
use picture::Picture;

/// Whose code a check runs: the starting point (as you have edited it) or the solution.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Variant {
    /// The file in `src/chNN/` the participant edits.
    Starter,
    /// The reference solution in `src/solutions/`.
    Solution,
}

/// One exercise: where it lives, how long it takes, its check and (for visual ones) its
/// pictures.
#[derive(Clone, Copy)]
pub struct Exercise {
    /// The id the `exercises` binary takes, e.g. `ch03-2`.
    pub id: &'static str,
    /// The test in `tests/exercises.rs`, e.g. `ch03_blinn_phong`.
    pub test_name: &'static str,
    /// The chapter, 1 to 7.
    pub chapter: u8,
    /// A short title.
    pub title: &'static str,
    /// The starting point, relative to the workspace root.
    pub file: &'static str,
    /// The reference solution, relative to the workspace root.
    pub solution: &'static str,
    /// The starting point's text as compiled (to tell a pristine file from an edited one).
    pub source: &'static str,
    /// Suggested minutes in the workshop.
    pub minutes: u32,
    /// The check.
    pub check: fn(Variant) -> Report,
    /// Your picture and the reference picture, for the visual exercises.
    pub pictures: Option<fn(Variant) -> (Picture, Picture)>,
}

impl std::fmt::Debug for Exercise {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Exercise")
            .field("id", &self.id)
            .finish_non_exhaustive()
    }
}

impl Exercise {
    /// Run the check on `variant`; a panic (e.g. `todo!()`) is reported as not implemented.
    #[must_use]
    pub fn run(&self, variant: Variant) -> Report {
        guarded(|| (self.check)(variant))
    }

    /// The fingerprint of the starting point as compiled now.
    #[must_use]
    pub fn fingerprint(&self) -> u64 {
        fingerprint(self.source)
    }

    /// True when the starting point is still the pristine one listed in
    /// `pristine-hashes.txt`.
    #[must_use]
    pub fn is_pristine(&self) -> bool {
        pristine_hash(self.id) == Some(self.fingerprint())
    }
}

/// The checked-in manifest of pristine starting points: `id hash file` per line.
pub const PRISTINE_HASHES: &str = include_str!("../pristine-hashes.txt");

/// The pristine fingerprint of exercise `id` from [`PRISTINE_HASHES`].
#[must_use]
pub fn pristine_hash(id: &str) -> Option<u64> {
    PRISTINE_HASHES.lines().find_map(|line| {
        let mut f = line.split_whitespace();
        (f.next() == Some(id))
            .then(|| f.next().and_then(|h| u64::from_str_radix(h, 16).ok()))
            .flatten()
    })
}

/// The manifest for the starting points as compiled now (what `UPDATE_EXERCISE_HASHES=1`
/// writes).
#[must_use]
pub fn manifest() -> String {
    let mut s = String::from(
        "# Fingerprints (FNV-1a 64) of the pristine starting points; regenerate with\n\
         # UPDATE_EXERCISE_HASHES=1 cargo test --release -p exercises --test exercises\n",
    );
    for e in EXERCISES {
        s.push_str(&format!("{} {:016x} {}\n", e.id, e.fingerprint(), e.file));
    }
    s
}

/// The exercise with id `id`.
#[must_use]
pub fn find(id: &str) -> Option<&'static Exercise> {
    EXERCISES.iter().find(|e| e.id == id)
}

macro_rules! starter {
    ($path:literal) => {
        (
            concat!("crates/exercises/src/", $path),
            include_str!(concat!(env!("CARGO_MANIFEST_DIR"), "/src/", $path)),
        )
    };
}

/// One row of [`EXERCISES`] (a table row: every field is an argument).
#[allow(clippy::too_many_arguments)]
const fn exercise(
    id: &'static str,
    test_name: &'static str,
    chapter: u8,
    title: &'static str,
    (file, source): (&'static str, &'static str),
    solution: &'static str,
    minutes: u32,
    check: fn(Variant) -> Report,
    pictures: Option<fn(Variant) -> (Picture, Picture)>,
) -> Exercise {
    Exercise {
        id,
        test_name,
        chapter,
        title,
        file,
        solution,
        source,
        minutes,
        check,
        pictures,
    }
}

use checks::{ch01 as c1, ch02 as c2, ch03 as c3, ch04 as c4, ch05 as c5, ch06 as c6, ch07 as c7};

/// Every exercise, in workshop order.
pub static EXERCISES: &[Exercise] = &[
    exercise(
        "ch01-1",
        "ch01_shapes",
        1,
        "sd_circle and sd_box_2d",
        starter!("ch01/shapes.rs"),
        "crates/exercises/src/solutions/ch01.rs",
        10,
        c1::shapes_check,
        Some(c1::shapes_pictures),
    ),
    exercise(
        "ch01-2",
        "ch01_march",
        1,
        "the 2D march loop",
        starter!("ch01/march.rs"),
        "crates/exercises/src/solutions/ch01.rs",
        15,
        c1::march_check,
        Some(c1::march_pictures),
    ),
    exercise(
        "ch02-1",
        "ch02_torus",
        2,
        "sd_torus",
        starter!("ch02/torus.rs"),
        "crates/exercises/src/solutions/ch02.rs",
        10,
        c2::torus_check,
        Some(c2::torus_pictures),
    ),
    exercise(
        "ch02-2",
        "ch02_normal",
        2,
        "the central-difference normal",
        starter!("ch02/normal.rs"),
        "crates/exercises/src/solutions/ch02.rs",
        10,
        c2::normal_check,
        Some(c2::normal_pictures),
    ),
    exercise(
        "ch03-1",
        "ch03_lambert",
        3,
        "Lambert's diffuse term",
        starter!("ch03/lambert.rs"),
        "crates/exercises/src/solutions/ch03.rs",
        5,
        c3::lambert_check,
        Some(c3::lambert_pictures),
    ),
    exercise(
        "ch03-2",
        "ch03_blinn_phong",
        3,
        "the Blinn-Phong highlight",
        starter!("ch03/blinn_phong.rs"),
        "crates/exercises/src/solutions/ch03.rs",
        10,
        c3::blinn_phong_check,
        Some(c3::blinn_phong_pictures),
    ),
    exercise(
        "ch04-1",
        "ch04_hard_shadow",
        4,
        "the hard shadow march",
        starter!("ch04/hard_shadow.rs"),
        "crates/exercises/src/solutions/ch04.rs",
        10,
        c4::hard_check,
        Some(c4::hard_pictures),
    ),
    exercise(
        "ch04-2",
        "ch04_soft_shadow",
        4,
        "the soft shadow, min(k·h/t)",
        starter!("ch04/soft_shadow.rs"),
        "crates/exercises/src/solutions/ch04.rs",
        15,
        c4::soft_check,
        Some(c4::soft_pictures),
    ),
    exercise(
        "ch05-1",
        "ch05_reflect",
        5,
        "reflect the ray",
        starter!("ch05/reflect.rs"),
        "crates/exercises/src/solutions/ch05.rs",
        5,
        c5::reflect_check,
        Some(c5::reflect_pictures),
    ),
    exercise(
        "ch05-2",
        "ch05_fresnel",
        5,
        "Fresnel-Schlick",
        starter!("ch05/fresnel.rs"),
        "crates/exercises/src/solutions/ch05.rs",
        10,
        c5::fresnel_check,
        Some(c5::fresnel_pictures),
    ),
    exercise(
        "ch06-1",
        "ch06_smooth_union",
        6,
        "the polynomial smooth union",
        starter!("ch06/smooth_union.rs"),
        "crates/exercises/src/solutions/ch06.rs",
        10,
        c6::blend_check,
        Some(c6::blend_pictures),
    ),
    exercise(
        "ch06-2",
        "ch06_subtract",
        6,
        "subtraction and its argument order",
        starter!("ch06/subtract.rs"),
        "crates/exercises/src/solutions/ch06.rs",
        5,
        c6::cut_check,
        Some(c6::cut_pictures),
    ),
    exercise(
        "ch07-1",
        "ch07_fbm_octaves",
        7,
        "more octaves of fbm",
        starter!("ch07/fbm.rs"),
        "crates/exercises/src/solutions/ch07.rs",
        10,
        c7::fbm_check,
        Some(c7::fbm_pictures),
    ),
    exercise(
        "ch07-2",
        "ch07_terrain_normal",
        7,
        "the terrain normal from the height field",
        starter!("ch07/terrain_normal.rs"),
        "crates/exercises/src/solutions/ch07.rs",
        10,
        c7::normal_check,
        Some(c7::normal_pictures),
    ),
];
