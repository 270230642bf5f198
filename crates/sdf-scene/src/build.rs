//! From the parsed text to the `sdf_core` scene model: every value checked against a stated
//! limit (the error names the field), the shape tree compiled into a [`Program`].

use std::collections::HashMap;

use glam::{Mat3, Vec2, Vec3};
use sdf_core::camera::OrbitCamera;
use sdf_core::operators::SmoothKind;
use sdf_core::scene::{
    Effects, Fog, Light, Material, Reflections, Scene, ShadingModel, Shadows, Sky, MAX_BOUNCES,
    MAX_LIGHTS, MAX_MATERIALS,
};
use sdf_core::{MarchSettings, MaterialId, NormalMethod};

use crate::error::SceneError;
use crate::format::{
    CameraDef, EffectsDef, FileDef, FogDef, LightDef, MarchDef, MaterialDef, Node, NormalsDef,
    ShadingDef, ShadowsDef, SmoothDef, SmoothKindDef, V3,
};
use crate::program::{Animation, Combine, Op, Prim, Program, STACK};
use crate::SceneFile;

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

type R<T> = Result<T, SceneError>;

fn err<T>(path: &str, msg: impl Into<String>) -> R<T> {
    Err(SceneError::field(path, msg))
}

fn v3(v: V3) -> Vec3 {
    Vec3::new(v.0, v.1, v.2)
}

fn join(path: &str, field: &str) -> String {
    if path.is_empty() {
        field.to_string()
    } else {
        format!("{path}.{field}")
    }
}

/// A finite number within ±[`MAX_COORD`].
fn finite(path: &str, v: f32) -> R<f32> {
    if !v.is_finite() {
        return err(path, format!("must be a finite number, got {v}"));
    }
    if v.abs() > MAX_COORD {
        return err(path, format!("must be within ±{MAX_COORD:e}, got {v}"));
    }
    Ok(v)
}

/// A size: `> 0`, finite, at most [`MAX_COORD`].
fn positive(path: &str, v: f32) -> R<f32> {
    finite(path, v)?;
    if !(v > 0.0) {
        return err(path, format!("must be > 0, got {v}"));
    }
    Ok(v)
}

/// `>= 0`, finite, at most [`MAX_COORD`].
fn non_negative(path: &str, v: f32) -> R<f32> {
    finite(path, v)?;
    if !(v >= 0.0) {
        return err(path, format!("must be >= 0, got {v}"));
    }
    Ok(v)
}

fn in_range(path: &str, v: f32, lo: f32, hi: f32) -> R<f32> {
    if !(v >= lo && v <= hi) {
        return err(path, format!("must be in [{lo}, {hi}], got {v}"));
    }
    Ok(v)
}

fn point(path: &str, v: V3) -> R<Vec3> {
    for (i, c) in [v.0, v.1, v.2].into_iter().enumerate() {
        finite(&format!("{path}[{i}]"), c)?;
    }
    Ok(v3(v))
}

fn sizes(path: &str, v: V3) -> R<Vec3> {
    for (i, c) in [v.0, v.1, v.2].into_iter().enumerate() {
        positive(&format!("{path}[{i}]"), c)?;
    }
    Ok(v3(v))
}

fn colour(path: &str, v: V3) -> R<Vec3> {
    for (i, c) in [v.0, v.1, v.2].into_iter().enumerate() {
        non_negative(&format!("{path}[{i}]"), c)?;
    }
    Ok(v3(v))
}

fn unit_dir(path: &str, v: V3) -> R<Vec3> {
    let d = point(path, v)?;
    match d.try_normalize() {
        Some(n) => Ok(n),
        None => err(path, "must be a non-zero direction"),
    }
}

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
    })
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

fn materials(defs: &[MaterialDef]) -> R<(Vec<Material>, HashMap<String, MaterialId>)> {
    let mut out = vec![PLACEHOLDER];
    let mut names = HashMap::new();
    for (i, m) in defs.iter().enumerate() {
        let path = format!("materials[{i}]");
        let name_path = join(&path, "name");
        if m.name.is_empty() {
            return err(&name_path, "a material needs a non-empty name");
        }
        if names.contains_key(&m.name) {
            return err(
                &name_path,
                format!("material `{}` is defined twice", m.name),
            );
        }
        let mat = Material {
            albedo: colour(&join(&path, "albedo"), m.albedo)?,
            specular: colour(&join(&path, "specular"), m.specular)?,
            shininess: in_range(&join(&path, "shininess"), m.shininess, 0.0, 1e4)?,
            roughness: in_range(&join(&path, "roughness"), m.roughness, 0.0, 1.0)?,
            metallic: in_range(&join(&path, "metallic"), m.metallic, 0.0, 1.0)?,
            reflectivity: in_range(&join(&path, "reflectivity"), m.reflectivity, 0.0, 1.0)?,
        };
        let id = if m.name == "default" {
            out[0] = mat;
            0
        } else {
            if out.len() >= MAX_MATERIALS {
                return err(
                    "materials",
                    format!("at most {MAX_MATERIALS} materials, got {}", defs.len()),
                );
            }
            out.push(mat);
            (out.len() - 1) as MaterialId
        };
        names.insert(m.name.clone(), id);
    }
    Ok((out, names))
}

fn shadows(path: &str, s: ShadowsDef) -> R<Shadows> {
    let k = |k: f32| in_range(&join(path, "k"), k, 1e-3, 1e4);
    Ok(match s {
        ShadowsDef::None => Shadows::None,
        ShadowsDef::Hard => Shadows::Hard,
        ShadowsDef::Soft { k: v } => Shadows::Soft { k: k(v)? },
        ShadowsDef::Improved { k: v } => Shadows::Improved { k: k(v)? },
    })
}

fn light(path: &str, l: &LightDef) -> R<Light> {
    Ok(match *l {
        LightDef::Point {
            position,
            colour: c,
            intensity,
            radius,
            shadows: s,
        } => Light::point(
            point(&join(path, "position"), position)?,
            colour(&join(path, "colour"), c)?,
            non_negative(&join(path, "intensity"), intensity)?,
            positive(&join(path, "radius"), radius)?,
            shadows(&join(path, "shadows"), s)?,
        ),
        LightDef::Directional {
            toward,
            colour: c,
            intensity,
            shadows: s,
        } => Light::directional(
            // Checked here, normalised once by `Light::directional`, as the code scenes do.
            unit_dir(&join(path, "toward"), toward).map(|_| v3(toward))?,
            colour(&join(path, "colour"), c)?,
            non_negative(&join(path, "intensity"), intensity)?,
            shadows(&join(path, "shadows"), s)?,
        ),
    })
}

fn camera(c: &CameraDef) -> R<OrbitCamera> {
    let CameraDef::Orbit { eye, target, zoom } = *c;
    let eye = point("camera.eye", eye)?;
    let target = point("camera.target", target)?;
    let zoom = positive("camera.zoom", zoom)?;
    if zoom > MAX_ZOOM {
        return err(
            "camera.zoom",
            format!("must be at most {MAX_ZOOM}, got {zoom}"),
        );
    }
    if (eye - target).length() < 1e-3 {
        return err("camera.target", "eye and target must differ");
    }
    Ok(OrbitCamera::from_eye(eye, target, zoom))
}

fn march(m: &MarchDef) -> R<MarchSettings> {
    let epsilon = positive("march.epsilon", m.epsilon)?;
    if epsilon > 1.0 {
        return err("march.epsilon", format!("must be at most 1, got {epsilon}"));
    }
    if !(m.relative_epsilon >= 0.0 && m.relative_epsilon < 1.0) {
        return err(
            "march.relative_epsilon",
            format!("must be in [0, 1), got {}", m.relative_epsilon),
        );
    }
    if m.max_steps == 0 || m.max_steps > MAX_STEPS {
        return err(
            "march.max_steps",
            format!("must be in 1..={MAX_STEPS}, got {}", m.max_steps),
        );
    }
    let max_distance = positive("march.max_distance", m.max_distance)?;
    if !(m.step_factor > 0.0 && m.step_factor < 2.0) {
        return err(
            "march.step_factor",
            format!("must be in (0, 2), got {}", m.step_factor),
        );
    }
    if !(m.relaxation >= 1.0 && m.relaxation < 2.0) {
        return err(
            "march.relaxation",
            format!("must be in [1, 2), got {}", m.relaxation),
        );
    }
    Ok(MarchSettings {
        epsilon,
        relative_epsilon: m.relative_epsilon,
        max_steps: m.max_steps,
        max_distance,
        step_factor: m.step_factor,
        relaxation: m.relaxation,
    })
}

fn effects(e: &EffectsDef) -> R<Effects> {
    let fog = match e.fog {
        None => None,
        Some(FogDef::Exponential { density, colour: c }) => Some(Fog::Exponential {
            density: non_negative("effects.fog.density", density)?,
            colour: colour("effects.fog.colour", c)?,
        }),
        Some(FogDef::Height {
            density,
            falloff,
            colour: c,
        }) => Some(Fog::Height {
            density: non_negative("effects.fog.density", density)?,
            falloff: positive("effects.fog.falloff", falloff)?,
            colour: colour("effects.fog.colour", c)?,
        }),
    };
    if e.reflections.bounces > MAX_BOUNCES {
        return err(
            "effects.reflections.bounces",
            format!(
                "must be at most {MAX_BOUNCES}, got {}",
                e.reflections.bounces
            ),
        );
    }
    if e.shadow_steps == 0 || e.shadow_steps > MAX_SHADOW_STEPS {
        return err(
            "effects.shadow_steps",
            format!("must be in 1..={MAX_SHADOW_STEPS}, got {}", e.shadow_steps),
        );
    }
    let vignette = match e.vignette {
        Some(v) => Some(in_range("effects.vignette", v, 0.0, 10.0)?),
        None => None,
    };
    Ok(Effects {
        shading: match e.shading {
            ShadingDef::Flat => ShadingModel::Flat,
            ShadingDef::Lambert => ShadingModel::Lambert,
            ShadingDef::BlinnPhong => ShadingModel::BlinnPhong,
            ShadingDef::Pbr => ShadingModel::Pbr,
        },
        ambient: colour("effects.ambient", e.ambient)?,
        fog,
        reflections: Reflections {
            bounces: e.reflections.bounces,
            fresnel: e.reflections.fresnel,
            min_weight: in_range(
                "effects.reflections.min_weight",
                e.reflections.min_weight,
                0.0,
                1.0,
            )?,
        },
        vignette,
        tone_map: e.tone_map,
        gamma: in_range("effects.gamma", e.gamma, 0.1, 10.0)?,
        sky: Sky {
            horizon: colour("effects.sky.horizon", e.sky.horizon)?,
            zenith: colour("effects.sky.zenith", e.sky.zenith)?,
        },
        shadow_steps: e.shadow_steps,
    })
}

fn smooth_kind(k: SmoothKindDef) -> SmoothKind {
    match k {
        SmoothKindDef::Quadratic => SmoothKind::Quadratic,
        SmoothKindDef::Cubic => SmoothKind::Cubic,
        SmoothKindDef::Exponential => SmoothKind::Exponential,
        SmoothKindDef::Root => SmoothKind::Root,
        SmoothKindDef::Round => SmoothKind::Round,
        SmoothKindDef::Chamfer => SmoothKind::Chamfer,
    }
}

/// The shape-tree compiler.
struct Compiler<'a> {
    names: &'a HashMap<String, MaterialId>,
    ops: Vec<Op>,
    animations: Vec<Animation>,
    nodes: usize,
    /// A bounded subtree ends here: the leaf before it must not be merged with what follows.
    no_merge_at: usize,
}

impl Compiler<'_> {
    fn material(&self, path: &str, name: &Option<String>, inherited: MaterialId) -> R<MaterialId> {
        match name {
            None => Ok(inherited),
            Some(n) => self.names.get(n).copied().map_or_else(
                || {
                    let mut known: Vec<&str> = self.names.keys().map(String::as_str).collect();
                    known.sort_unstable();
                    err(
                        &join(path, "material"),
                        format!(
                            "no material named `{n}` (defined: {})",
                            if known.is_empty() {
                                "none".to_string()
                            } else {
                                known.join(", ")
                            }
                        ),
                    )
                },
                Ok,
            ),
        }
    }

    fn combine(&mut self, c: Combine) {
        if c == Combine::Union && self.ops.len() != self.no_merge_at {
            if let Some(op) = self.ops.last().and_then(|op| op.into_union()) {
                *self.ops.last_mut().expect("just read") = op;
                return;
            }
            if self.ops.last() == Some(&Op::PopPoint) {
                *self.ops.last_mut().expect("just read") = Op::PopUnion;
                return;
            }
        }
        self.ops.push(Op::Combine(c));
    }

    fn smooth(&self, path: &str, s: &Option<SmoothDef>) -> R<Option<(SmoothKind, f32)>> {
        match s {
            None => Ok(None),
            Some(s) => {
                let k = non_negative(&join(&join(path, "smooth"), "k"), s.k)?;
                Ok(Some((smooth_kind(s.kind), k)))
            }
        }
    }

    /// A primitive node (with the extra centre `offset` of an enclosing translate, used only
    /// when the primitive has no `at` of its own); `None` for other nodes.
    fn prim(
        &self,
        n: &Node,
        path: &str,
        offset: Option<Vec3>,
    ) -> R<Option<(Prim, Option<String>)>> {
        let f = |field: &str| join(path, field);
        let centre = |at: &Option<V3>| -> R<Vec3> {
            match (at, offset) {
                (Some(a), _) => point(&f("at"), *a),
                (None, Some(o)) => Ok(o),
                (None, None) => Ok(Vec3::ZERO),
            }
        };
        let fusable = |at: &Option<V3>| offset.is_none() || at.is_none();
        let p = match n {
            Node::Plane {
                height,
                normal,
                material,
            } if offset.is_none() => {
                let h = finite(&f("height"), *height)?;
                let prim = match normal {
                    None => Prim::Plane { h },
                    Some(nv) => Prim::PlaneNormal {
                        n: unit_dir(&f("normal"), *nv)?,
                        offset: -h,
                    },
                };
                (prim, material.clone())
            }
            Node::Sphere {
                radius,
                at,
                material,
            } if fusable(at) => (
                Prim::Sphere {
                    c: centre(at)?,
                    r: positive(&f("radius"), *radius)?,
                },
                material.clone(),
            ),
            Node::Box { half, at, material } if fusable(at) => (
                Prim::Box {
                    c: centre(at)?,
                    b: sizes(&f("half"), *half)?,
                },
                material.clone(),
            ),
            Node::RoundBox {
                half,
                radius,
                at,
                material,
            } if fusable(at) => {
                let b = sizes(&f("half"), *half)?;
                let r = non_negative(&f("radius"), *radius)?;
                if r > b.min_element() {
                    return err(
                        &f("radius"),
                        format!(
                            "must be at most the smallest half extent {}, got {r}",
                            b.min_element()
                        ),
                    );
                }
                (
                    Prim::RoundBox {
                        c: centre(at)?,
                        b,
                        r,
                    },
                    material.clone(),
                )
            }
            Node::Torus {
                major,
                minor,
                at,
                material,
            } if fusable(at) => (
                Prim::Torus {
                    c: centre(at)?,
                    major: positive(&f("major"), *major)?,
                    minor: positive(&f("minor"), *minor)?,
                },
                material.clone(),
            ),
            Node::Capsule {
                a,
                b,
                radius,
                material,
            } if offset.is_none() => (
                Prim::Capsule {
                    a: point(&f("a"), *a)?,
                    b: point(&f("b"), *b)?,
                    r: positive(&f("radius"), *radius)?,
                },
                material.clone(),
            ),
            Node::Cylinder {
                radius,
                at,
                material,
            } if fusable(at) => (
                Prim::Cylinder {
                    c: centre(at)?,
                    r: positive(&f("radius"), *radius)?,
                },
                material.clone(),
            ),
            Node::CappedCylinder {
                radius,
                half_height,
                at,
                material,
            } if fusable(at) => (
                Prim::CappedCylinder {
                    c: centre(at)?,
                    r: positive(&f("radius"), *radius)?,
                    h: positive(&f("half_height"), *half_height)?,
                },
                material.clone(),
            ),
            Node::Cone {
                radius,
                height,
                at,
                material,
            } if fusable(at) => (
                Prim::Cone {
                    c: centre(at)?,
                    r: positive(&f("radius"), *radius)?,
                    h: positive(&f("height"), *height)?,
                },
                material.clone(),
            ),
            Node::Ellipsoid {
                radii,
                at,
                material,
            } if fusable(at) => (
                Prim::Ellipsoid {
                    c: centre(at)?,
                    r: sizes(&f("radii"), *radii)?,
                },
                material.clone(),
            ),
            Node::Octahedron { size, at, material } if fusable(at) => (
                Prim::Octahedron {
                    c: centre(at)?,
                    s: positive(&f("size"), *size)?,
                },
                material.clone(),
            ),
            Node::HexPrism {
                apothem,
                half_length,
                at,
                material,
            } if fusable(at) => (
                Prim::HexPrism {
                    c: centre(at)?,
                    h: Vec2::new(
                        positive(&f("apothem"), *apothem)?,
                        positive(&f("half_length"), *half_length)?,
                    ),
                },
                material.clone(),
            ),
            _ => return Ok(None),
        };
        Ok(Some(p))
    }

    fn leaf(
        &mut self,
        n: &Node,
        path: &str,
        inherited: MaterialId,
        offset: Option<Vec3>,
    ) -> R<bool> {
        match self.prim(n, path, offset)? {
            Some((prim, material)) => {
                let m = self.material(path, &material, inherited)?;
                self.ops.push(prim.op(m, false));
                Ok(true)
            }
            None => Ok(false),
        }
    }

    /// Compile `n` at `path`, `depth` levels deep, with the material `inherited` from above.
    fn node(&mut self, n: &Node, path: &str, inherited: MaterialId, depth: usize) -> R<()> {
        self.nodes += 1;
        if self.nodes > MAX_NODES {
            return err(
                path,
                format!("the shape tree has more than {MAX_NODES} nodes"),
            );
        }
        if depth > MAX_DEPTH {
            return err(
                path,
                format!("the shape tree is nested deeper than {MAX_DEPTH} levels"),
            );
        }
        if self.leaf(n, path, inherited, None)? {
            return Ok(());
        }
        let f = |field: &str| join(path, field);
        let d = depth + 1;
        match n {
            Node::Union {
                shapes,
                smooth,
                material,
            }
            | Node::Intersect {
                shapes,
                smooth,
                material,
            } => {
                let m = self.material(path, material, inherited)?;
                let union = matches!(n, Node::Union { .. });
                if shapes.is_empty() {
                    return err(&f("shapes"), "needs at least one shape");
                }
                let c = match (self.smooth(path, smooth)?, union) {
                    (None, true) => Combine::Union,
                    (None, false) => Combine::Intersect,
                    (Some((kind, k)), true) => Combine::SmoothUnion(kind, k),
                    (Some((kind, k)), false) => Combine::SmoothIntersect(kind, k),
                };
                for (i, s) in shapes.iter().enumerate() {
                    self.node(s, &format!("{}[{i}]", f("shapes")), m, d)?;
                    if i > 0 {
                        self.combine(c);
                    }
                }
            }
            Node::Subtract {
                keep,
                remove,
                smooth,
                material,
            } => {
                let m = self.material(path, material, inherited)?;
                self.node(keep, &f("keep"), m, d)?;
                self.node(remove, &f("remove"), m, d)?;
                self.combine(match self.smooth(path, smooth)? {
                    None => Combine::Subtract,
                    Some((kind, k)) => Combine::SmoothSubtract(kind, k),
                });
            }
            Node::Invert { shape, material } => {
                let m = self.material(path, material, inherited)?;
                self.node(shape, &f("shape"), m, d)?;
                self.ops.push(Op::Negate);
            }
            Node::Round { radius, shape } => {
                let r = non_negative(&f("radius"), *radius)?;
                self.node(shape, &f("shape"), inherited, d)?;
                self.ops.push(Op::Offset(r));
            }
            Node::Translate { by, shape } => {
                let by = point(&f("by"), *by)?;
                // A primitive right under a translate takes the offset as its centre.
                self.nodes += 1;
                if !self.leaf(shape, &f("shape"), inherited, Some(by))? {
                    self.nodes -= 1;
                    self.ops.push(Op::Translate(by));
                    self.node(shape, &f("shape"), inherited, d)?;
                    self.ops.push(Op::PopPoint);
                }
            }
            Node::Rotate {
                axis,
                degrees,
                shape,
            } => {
                let axis = unit_dir(&f("axis"), *axis)?;
                let deg = finite(&f("degrees"), *degrees)?;
                let m = Mat3::from_axis_angle(axis, deg.to_radians()).transpose();
                self.ops.push(Op::Rotate(m));
                self.node(shape, &f("shape"), inherited, d)?;
                self.ops.push(Op::PopPoint);
            }
            Node::RotateEuler { degrees, shape } => {
                let a = point(&f("degrees"), *degrees)?;
                let r = Mat3::from_rotation_z(a.z.to_radians())
                    * Mat3::from_rotation_y(a.y.to_radians())
                    * Mat3::from_rotation_x(a.x.to_radians());
                self.ops.push(Op::Rotate(r.transpose()));
                self.node(shape, &f("shape"), inherited, d)?;
                self.ops.push(Op::PopPoint);
            }
            Node::Scale { factor, shape } => {
                let s = in_range(&f("factor"), *factor, 1e-6, MAX_COORD)?;
                self.ops.push(Op::Scale(Vec3::splat(1.0 / s)));
                self.node(shape, &f("shape"), inherited, d)?;
                self.ops.push(Op::MulDist(s));
                self.ops.push(Op::PopPoint);
            }
            Node::ScaleXyz { factors, shape } => {
                for (i, c) in [factors.0, factors.1, factors.2].into_iter().enumerate() {
                    in_range(&format!("{}[{i}]", f("factors")), c, 1e-6, MAX_COORD)?;
                }
                let s = v3(*factors);
                self.ops.push(Op::Scale(Vec3::ONE / s));
                self.node(shape, &f("shape"), inherited, d)?;
                // p / s has gradient at most 1 / min(s): multiplying by min(s) keeps a bound.
                self.ops.push(Op::MulDist(s.min_element()));
                self.ops.push(Op::PopPoint);
            }
            Node::Repeat {
                period,
                count,
                shape,
            } => {
                let p = v3(*period);
                for (i, c) in [p.x, p.y, p.z].into_iter().enumerate() {
                    non_negative(&format!("{}[{i}]", f("period")), c)?;
                }
                if p.max_element() <= 0.0 {
                    return err(&f("period"), "at least one axis needs a period > 0");
                }
                match count {
                    None => self.ops.push(Op::Repeat(p)),
                    Some((x, y, z)) => {
                        for (i, c) in [*x, *y, *z].into_iter().enumerate() {
                            if c > MAX_REPEAT {
                                return err(
                                    &format!("{}[{i}]", f("count")),
                                    format!(
                                        "must be at most {MAX_REPEAT} copies per side, got {c}"
                                    ),
                                );
                            }
                        }
                        let limit = Vec3::new(*x as f32, *y as f32, *z as f32);
                        self.ops.push(Op::RepeatLimited(p, limit));
                    }
                }
                self.node(shape, &f("shape"), inherited, d)?;
                self.ops.push(Op::PopPoint);
            }
            Node::Bounded {
                bound,
                margin,
                shape,
                material,
            } => {
                let m = self.material(path, material, inherited)?;
                let margin = non_negative(&f("margin"), *margin)?;
                self.node(bound, &f("bound"), m, d)?;
                let at = self.ops.len();
                self.ops.push(Op::Bound { margin, skip: 0 });
                self.node(shape, &f("shape"), m, d)?;
                let end = self.ops.len();
                self.ops[at] = Op::Bound {
                    margin,
                    skip: end as u32,
                };
                self.no_merge_at = end;
            }
            Node::Wobble {
                amplitude,
                frequency,
                speed,
                shape,
            } => {
                let amp = non_negative(&f("amplitude"), *amplitude)?;
                let freq = non_negative(&f("frequency"), *frequency)?;
                let speed = point(&f("speed"), *speed)?;
                self.node(shape, &f("shape"), inherited, d)?;
                let lipschitz = 1.0 + amp * freq * 3f32.sqrt();
                self.animations.push(Animation::Wobble {
                    op: self.ops.len(),
                    speed,
                });
                self.ops.push(Op::Wobble {
                    amp,
                    freq,
                    phase: Vec3::ZERO,
                    lipschitz,
                });
            }
            Node::Oscillate {
                amplitude,
                speed,
                shape,
            } => {
                let amplitude = point(&f("amplitude"), *amplitude)?;
                let speed = finite(&f("speed"), *speed)?;
                self.animations.push(Animation::Oscillate {
                    op: self.ops.len(),
                    amplitude,
                    speed,
                });
                self.ops.push(Op::Translate(Vec3::ZERO));
                self.node(shape, &f("shape"), inherited, d)?;
                self.ops.push(Op::PopPoint);
            }
            // Primitives were compiled by `leaf` above.
            _ => unreachable!("every primitive is a leaf"),
        }
        Ok(())
    }
}
