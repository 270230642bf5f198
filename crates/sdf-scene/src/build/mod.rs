//! From the parsed text to the `sdf_core` scene model: every value checked against a stated
//! limit (the error names the field), the shape tree compiled into a [`Program`].

//!
//! `check.rs` has the value checks, `settings.rs` materials, lights, camera, march settings
//! and effects, `compile.rs` the shape-tree compiler.

pub mod bounds;
mod check;
mod compile;
mod settings;

use std::collections::HashMap;

use glam::Vec3;
use sdf_core::scene::{Material, Scene, MAX_LIGHTS};
use sdf_core::{MaterialId, NormalMethod};

use crate::error::SceneError;
use crate::format::{FileDef, NormalsDef};
use crate::program::{Combine, Program, STACK};
use crate::SceneFile;
use check::{err, R};
use compile::Compiler;
use settings::{camera, effects, light, march, materials};

/// Largest step budget a file may ask for.
pub const MAX_STEPS: u32 = 10_000;
/// Largest soft-shadow step budget.
pub const MAX_SHADOW_STEPS: u32 = 10_000;
/// Most copies per axis of a limited repetition (cells `-n..=n`).
pub const MAX_REPEAT: u32 = 1000;
/// Most nodes in the shape tree.
pub const MAX_NODES: usize = 10_000;
/// Deepest nesting of the shape tree (the evaluator's stacks hold [`STACK`] entries).
pub const MAX_DEPTH: usize = 30;
/// Largest magnitude of any coordinate, size or distance (1e6 scene units).
pub const MAX_COORD: f32 = 1e6;
/// Largest zoom (image-plane distance).
pub const MAX_ZOOM: f32 = 1000.0;

/// The placeholder material of id 0 when the file declares no `default`: the code scenes'
/// unused magenta.
const PLACEHOLDER: Material = Material::matte(Vec3::new(1.0, 0.0, 1.0));

/// Build the scene of `def`.
pub fn build(def: &FileDef) -> R<SceneFile> {
    let (materials, names) = materials(&def.materials)?;
    if def.lights.len() > MAX_LIGHTS {
        return err(
            "lights",
            format!("at most {MAX_LIGHTS} lights, got {}", def.lights.len()),
        );
    }
    let lights = def
        .lights
        .iter()
        .enumerate()
        .map(|(i, l)| light(&format!("lights[{i}]"), l))
        .collect::<R<Vec<_>>>()?;
    let orbit = camera(&def.camera)?;
    let camera = orbit
        .camera()
        .map_err(|e| SceneError::field("camera", e.to_string()))?;
    let march = march(&def.march)?;
    let effects = effects(&def.effects)?;
    let normals = match def.normals {
        NormalsDef::Forward => NormalMethod::Forward,
        NormalsDef::Central => NormalMethod::Central,
        NormalsDef::Tetrahedron => NormalMethod::Tetrahedron,
    };
    let mut c = Compiler {
        names: &names,
        ops: Vec::new(),
        animations: Vec::new(),
        nodes: 0,
        no_merge_at: usize::MAX,
    };
    if def.shapes.is_empty() {
        return err("shapes", "a scene needs at least one shape");
    }
    for (i, n) in def.shapes.iter().enumerate() {
        c.node(n, &format!("shapes[{i}]"), 0, 1)?;
        if i > 0 {
            c.combine(Combine::Union);
        }
    }
    let mut sdf = Program {
        ops: c.ops,
        animations: c.animations,
        time: 0.0,
        stack: STACK,
        layout: bounds::layout(&def.shapes),
    };
    let (values, points) = sdf.stack_depth();
    if values > STACK || points > STACK {
        return err(
            "shapes",
            format!(
                "the tree needs {values} value and {points} point stack entries, more than {STACK}"
            ),
        );
    }
    // The top of the value stack stays in a register; the array holds the rest and a dummy.
    sdf.stack = match values.max(points) {
        0..=4 => 4,
        5..=8 => 8,
        _ => STACK,
    };
    sdf.set_time(0.0);
    let scene = Scene {
        sdf,
        materials,
        lights,
        camera,
        march,
        normals,
        effects,
    };
    scene
        .validate()
        .map_err(|e| SceneError::field("", format!("the scene is invalid: {e}")))?;
    Ok(SceneFile {
        scene,
        orbit,
        material_names: names_by_id(&names),
        resolution: resolution(def.resolution)?,
    })
}

/// Largest image side a file may ask for (the chapters' `--width` / `--height` limit).
pub const MAX_SIDE: u32 = 16_384;
/// Most pixels a file may ask for (64 Mpixel: 256 MiB of frame buffer).
pub const MAX_PIXELS: u64 = 64 * 1024 * 1024;

fn resolution(r: Option<(u32, u32)>) -> R<Option<(u32, u32)>> {
    let Some((w, h)) = r else { return Ok(None) };
    for (i, side) in [w, h].into_iter().enumerate() {
        if side == 0 || side > MAX_SIDE {
            return err(
                &format!("resolution[{i}]"),
                format!("must be in 1..={MAX_SIDE} pixels, got {side}"),
            );
        }
    }
    let pixels = u64::from(w) * u64::from(h);
    if pixels > MAX_PIXELS {
        return err(
            "resolution",
            format!("{w}x{h} is {pixels} pixels, more than the limit of {MAX_PIXELS} (64 Mpixel)"),
        );
    }
    Ok(Some((w, h)))
}

fn names_by_id(names: &HashMap<String, MaterialId>) -> Vec<String> {
    let mut v = vec![String::new(); names.values().map(|&i| i as usize + 1).max().unwrap_or(1)];
    for (n, &i) in names {
        v[i as usize] = n.clone();
    }
    if v[0].is_empty() {
        v[0] = "default".into();
    }
    v
}
