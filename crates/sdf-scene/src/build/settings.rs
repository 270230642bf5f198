//! Materials, lights, camera, march settings and effects: checked and converted.

use std::collections::HashMap;

use sdf_core::camera::OrbitCamera;
use sdf_core::scene::{
    Effects, Fog, Light, Material, Reflections, ShadingModel, Shadows, Sky, MAX_BOUNCES,
    MAX_MATERIALS,
};
use sdf_core::{MarchSettings, MaterialId};

use super::check::{colour, err, in_range, join, non_negative, point, positive, unit_dir, v3, R};
use super::{MAX_SHADOW_STEPS, MAX_STEPS, MAX_ZOOM, PLACEHOLDER};
use crate::format::{
    CameraDef, EffectsDef, FogDef, LightDef, MarchDef, MaterialDef, ShadingDef, ShadowsDef,
};

pub(super) fn materials(defs: &[MaterialDef]) -> R<(Vec<Material>, HashMap<String, MaterialId>)> {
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
            // Procedural patterns (chapter 13) are not part of the file format yet.
            procedural: None,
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

pub(super) fn shadows(path: &str, s: ShadowsDef) -> R<Shadows> {
    let k = |k: f32| in_range(&join(path, "k"), k, 1e-3, 1e4);
    Ok(match s {
        ShadowsDef::None => Shadows::None,
        ShadowsDef::Hard => Shadows::Hard,
        ShadowsDef::Soft { k: v } => Shadows::Soft { k: k(v)? },
        ShadowsDef::Improved { k: v } => Shadows::Improved { k: k(v)? },
    })
}

pub(super) fn light(path: &str, l: &LightDef) -> R<Light> {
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

pub(super) fn camera(c: &CameraDef) -> R<OrbitCamera> {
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

pub(super) fn march(m: &MarchDef) -> R<MarchSettings> {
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

pub(super) fn effects(e: &EffectsDef) -> R<Effects> {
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
        // Part 2's effects (ambient occlusion, depth of field, bloom, volumes) are not part
        // of the file format yet: a file's scene asks for none of them.
        ..Effects::default()
    })
}
