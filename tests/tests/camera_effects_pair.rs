//! Chapter 11's lens rays two packets at once (`accel::march2_layout_lanes_x8`, fed by
//! `camera_effects::span_radiance` for rays `i` and `i + 1`): each packet's results equal its
//! own `march_layout_lanes_x8` call bit for bit, through the chapter's layout with its
//! split-off floor and parts, with rays from below the floor, NaN and infinite lanes, idle
//! packets, short reaches and step budgets from 1 up. (`camera_effects_packets.rs` holds the
//! shaded pixels and counters of the whole path equal to the plain loop's.)

use proptest::prelude::*;
use sdf_core::accel::{march2_layout_lanes_x8, march_layout_lanes_x8, Layout, RayLanes};
use sdf_core::march::{MarchResult, MarchSettings, Outcome};
use sdf_core::packet::{Vec3x8, F8, LANES};
use sdf_core::scenes::CameraEffectsScene;
use sdf_core::{Sdf, Vec3};

/// Each lane's result as bits (`PartialEq` compares `t` and `distance` as floats).
fn bits(r: &[MarchResult; LANES]) -> Vec<(Outcome, u32, u32, u32, u32)> {
    r.iter()
        .map(|r| {
            (
                r.outcome,
                r.steps,
                r.evals,
                r.t.to_bits(),
                r.distance.to_bits(),
            )
        })
        .collect()
}

/// A result to start `out` with (both calls must overwrite every lane).
fn result(outcome: Outcome, t: f32, steps: u32) -> MarchResult {
    MarchResult {
        outcome,
        t,
        steps,
        evals: steps + 1,
        distance: 3.0,
    }
}

/// The two packets marched at once against each alone.
fn assert_pair_is_each_alone(
    sdf: &CameraEffectsScene,
    layout: &Layout,
    lanes: [&RayLanes; 2],
    active: [u32; 2],
    settings: &MarchSettings,
) {
    let junk = result(Outcome::Hit, -7.0, 99);
    let (mut a, mut b) = ([junk; LANES], [junk; LANES]);
    let pair = [(lanes[0], active[0]), (lanes[1], active[1])];
    march2_layout_lanes_x8(sdf, layout, None, pair, settings, [&mut a, &mut b]);
    for (k, got) in [a, b].iter().enumerate() {
        let mut want = [result(Outcome::StepLimit, 1.0, 1); LANES];
        march_layout_lanes_x8(sdf, layout, None, lanes[k], active[k], settings, &mut want);
        assert_eq!(
            bits(got),
            bits(&want),
            "packet {k}, active {:#x}",
            active[k]
        );
    }
}

/// Eight rays from `origin` plus a per-lane offset, along `dirs` (normalised; a zero or
/// non-finite one stays as it is), each with its reach.
fn lanes(
    origin: Vec3,
    offsets: [f32; LANES],
    dirs: [Vec3; LANES],
    reach: [f32; LANES],
) -> RayLanes {
    let o = std::array::from_fn(|i| origin + Vec3::new(offsets[i], offsets[i] * 0.5, 0.0));
    let d = dirs.map(|d| {
        let n = d.normalize();
        if n.is_finite() {
            n
        } else {
            d
        }
    });
    RayLanes {
        o: Vec3x8::from_lanes(&o),
        d: Vec3x8::from_lanes(&d),
        reach: F8::from(reach),
    }
}

fn scene_sdf() -> (CameraEffectsScene, Layout) {
    let scene = CameraEffectsScene::scene(Some(CameraEffectsScene::DOF), None);
    let layout = scene.sdf.layout().expect("chapter 11 has a layout");
    (scene.sdf, layout)
}

#[test]
fn two_lens_packets_at_once_keep_nan_inf_below_floor_and_idle_lanes() {
    let (sdf, layout) = scene_sdf();
    let nan = f32::NAN;
    let inf = f32::INFINITY;
    let odd = [
        Vec3::new(nan, 0.0, 1.0),
        Vec3::new(0.0, -inf, 1.0),
        Vec3::ZERO,
        Vec3::new(0.0, -0.2, 1.0),
        Vec3::new(0.0, -1.0, 0.0),
        Vec3::new(0.1, 0.0, 1.0),
        Vec3::new(0.0, 1.0, 0.0),
        Vec3::new(-0.05, -0.1, 1.0),
    ];
    let towards = std::array::from_fn(|i| Vec3::new(i as f32 * 0.04 - 0.15, -0.12, 1.0));
    let reaches = [
        [100.0; LANES],
        [inf; LANES],
        [nan, 0.0, 3.0, 8.0, inf, 100.0, -1.0, 6.5],
    ];
    let eye = Vec3::new(0.0, 1.6, -6.0);
    let below = Vec3::new(0.0, -0.5, -6.0);
    for reach in reaches {
        for steps in [1, 2, 4, 40, 128, 4096] {
            let settings = MarchSettings {
                max_steps: steps,
                ..MarchSettings::default()
            };
            let a = lanes(eye, [0.0; LANES], odd, reach);
            let b = lanes(eye, [0.1; LANES], towards, reach);
            let c = lanes(
                below,
                [0.0, 0.2, -0.3, 0.0, 0.1, 0.0, 0.4, 0.0],
                towards,
                reach,
            );
            let nan_origin = lanes(Vec3::new(nan, 1.0, -6.0), [0.0; LANES], towards, reach);
            for (x, y) in [(&a, &b), (&b, &a), (&b, &c), (&c, &a), (&nan_origin, &b)] {
                for active in [[0xff, 0xff], [0xff, 0], [0, 0xff], [0x5a, 0x81], [0, 0]] {
                    assert_pair_is_each_alone(&sdf, &layout, [x, y], active, &settings);
                    let floorless = Layout {
                        floor: None,
                        ..layout
                    };
                    assert_pair_is_each_alone(&sdf, &floorless, [x, y], active, &settings);
                }
            }
        }
    }
}

proptest! {
    #[test]
    fn two_lens_packets_at_once_march_as_each_alone(
        da in prop::array::uniform8((-0.6f32..0.6, -0.6f32..0.2, 0.3f32..1.0)),
        db in prop::array::uniform8((-1.0f32..1.0, -1.0f32..1.0, -1.0f32..1.0)),
        offsets in prop::array::uniform8(-0.4f32..0.4),
        eye_y in -0.3f32..3.0,
        reach in prop::array::uniform8(0.5f32..120.0),
        steps in 1u32..200,
        active in (0u32..256, 0u32..256),
    ) {
        let (sdf, layout) = scene_sdf();
        let v = |d: [(f32, f32, f32); LANES]| d.map(|(x, y, z)| Vec3::new(x, y, z));
        let eye = Vec3::new(0.2, eye_y, -6.5);
        let a = lanes(eye, offsets, v(da), reach);
        let b = lanes(eye + Vec3::new(0.0, 0.0, 3.0), [0.0; LANES], v(db), [100.0; LANES]);
        let settings = MarchSettings { max_steps: steps, ..MarchSettings::default() };
        assert_pair_is_each_alone(&sdf, &layout, [&a, &b], [active.0, active.1], &settings);
    }
}
