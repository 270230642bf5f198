//! # sdf-core: the sphere-tracing toolbox
//!
//! Everything the chapters of the talk "Sphere-Tracing/Ray-Marching in C++" teach, as plain
//! Rust, with no windowing or file output. Modules follow the slides:
//!
//! | module | slide |
//! | --- | --- |
//! | [`primitives2d`], [`march`](mod@march) (`march_2d`) | ③ Grundlagen in 2D |
//! | [`ray`], [`camera`] | ④ Schritt nach 3D: the ray `ro + t * rd`, matrix-free projection |
//! | [`march`](mod@march), [`sdf`], [`primitives`], [`normals`] | ⑤ Kernalgorithmus & Objektdefinitionen |
//! | [`scene`], [`lighting`] | ⑥ Beleuchtungsmodelle: the scene model, Lambert, Blinn-Phong, PBR |
//! | [`shadows`] | ⑦ Licht & Schatten: hard and soft shadows |
//! | [`render`] | the render plan: only the effects a scene asks for |
//! | [`packet`] | eight rays per SIMD packet: the fast path, equal to the plain loop bit for bit |
//! | [`accel`] | marching less: an analytic floor and a bounding box |
//! | [`relaxed`] | over-relaxed sphere tracing (Keinert et al. 2014) with its safe fallback |
//! | [`post`] | fog, vignette (post effects) |
//! | [`operators`] | ⑧ Boolesche Operationen (sharp, and smooth: `SmoothKind`), domain repetition |
//! | [`scenes`], [`shading`] | the chapters' scenes and chapter 2's simple shading |
//! | [`analytic`] | closed-form intersections the tests and the accuracy tool compare against |
//! | [`domain`] | part 2: repetition, mirroring, folding, twist and bend of space |
//! | [`occlusion`] | part 2: ambient occlusion along the normal (contact shadows) |
//! | [`antialias`] | part 2: supersampling patterns, adaptive refinement, cone coverage |
//! | [`camera_effects`], [`bloom`] | ⑩ Aussicht auf Teil 2: Tiefenunschärfe (thin lens), Überstrahlung |
//! | [`volume`] | ⑩ Aussicht auf Teil 2: volumetrische Effekte (clouds, Beer-Lambert) |
//! | [`procedural`] | ⑩ Aussicht auf Teil 2: bessere Materialien (wood, marble, metal, plastic, leather) |
//!
//! Conventions (after Inigo Quilez's catalogue and hg_sdf): `sd_*` are distance functions,
//! centred at the origin, y up, each documented as **exact** (the true Euclidean distance) or
//! a **bound** (never larger than the true distance, so the march stays safe); `op_*` combine
//! distances. Everything is statically dispatched: a scene is a closure or a struct that
//! implements [`Sdf`], and the march is generic over it.

// `!(x > 0.0)` is written on purpose throughout: unlike `x <= 0.0` it is also true for NaN,
// so a NaN setting or distance takes the safe branch.
#![allow(clippy::neg_cmp_op_on_partial_ord)]

pub mod accel;
pub mod analytic;
pub mod antialias;
pub mod bloom;
pub mod camera;
pub mod camera_effects;
pub mod counters;
pub mod domain;
pub mod lighting;
pub mod lighting_x8;
pub mod march;
pub mod noise;
pub mod normals;
pub mod occlusion;
pub mod operators;
pub mod operators_x8;
pub mod packet;
pub mod post;
pub mod primitives;
pub mod primitives2d;
pub mod procedural;
pub mod ray;
pub mod relaxed;
pub mod render;
pub mod scene;
pub mod scenes;
pub mod sdf;
pub mod shading;
pub mod shadows;
pub mod terrain;
pub mod volume;
pub mod volume_x8;

pub use camera::{Camera, CameraError, OrbitCamera};
pub use counters::Counters;
pub use march::{march, march_2d, march_along, MarchResult, MarchSettings, Outcome};
pub use normals::{normal, NormalMethod};
pub use ray::Ray;
pub use sdf::{MaterialId, Sample, Sdf};

/// Re-export of the vector types every signature uses.
pub use glam::{Vec2, Vec3};
