//! Chapter 11's packet path (`camera_effects::span_radiance`: lens ray `i` of eight
//! neighbouring pixels as one packet, `SceneShader::radiance_of_rays_x8`) against the plain
//! `pixel_radiance`, pixel by pixel: the same linear radiance bit for bit and the same counts,
//! for the lens settings the chapter's flags and keys reach (the golden images hold the
//! frames, bloom included).

use sdf_app::Counters;
use sdf_core::camera_effects::{pixel_radiance, span_radiance, DepthOfField};
use sdf_core::packet::LANES;
use sdf_core::render::SceneShader;
use sdf_core::scene::Scene;
use sdf_core::scenes::CameraEffectsScene;
use sdf_core::Vec3;

const W: u32 = 203; // not a multiple of eight: the last span of a row is short
const H: u32 = 60;

fn settings() -> Vec<Option<DepthOfField>> {
    let d = CameraEffectsScene::DOF;
    vec![
        Some(d),
        None,
        Some(DepthOfField { aperture: 0.0, ..d }),
        Some(DepthOfField { samples: 1, ..d }),
        Some(DepthOfField {
            samples: 13,
            aperture: 0.3,
            focus_distance: 12.0,
        }),
    ]
}

fn check(scene: &Scene<CameraEffectsScene>, label: &str) {
    let shader = SceneShader::new(scene);
    let dof = scene.effects.depth_of_field.as_ref();
    let (mut cp, mut cf) = (Counters::default(), Counters::default());
    let mut plain_steps = Vec::new();
    let mut fast_steps = Vec::new();
    for y in 0..H {
        let mut x0 = 0;
        while x0 < W {
            let n = LANES.min((W - x0) as usize);
            let mut out = [Vec3::ZERO; LANES];
            let mut steps = [0u32; LANES];
            span_radiance(
                &shader,
                dof,
                x0,
                y,
                W,
                H,
                &mut out[..n],
                &mut steps[..n],
                &mut cf,
            );
            for k in 0..n {
                let x = x0 + k as u32;
                let before = cp.primary_steps;
                let want = pixel_radiance(&shader, dof, x, y, W, H, &mut cp);
                plain_steps.push(cp.primary_steps - before);
                fast_steps.push(u64::from(steps[k]));
                assert!(
                    (0..3).all(|c| want[c].to_bits() == out[k][c].to_bits()),
                    "{label}: pixel ({x}, {y}): {} vs {want}",
                    out[k]
                );
            }
            x0 += n as u32;
        }
    }
    assert_eq!(cp, cf, "{label}: counters");
    assert_eq!(plain_steps, fast_steps, "{label}: steps per pixel");
}

#[test]
fn lens_ray_packets_equal_the_plain_pixel_radiance() {
    for dof in settings() {
        check(
            &CameraEffectsScene::scene(dof, Some(CameraEffectsScene::BLOOM)),
            &format!("{dof:?}"),
        );
    }
}
