//! Chapter 12's volume in its scene: no volume is exactly the plain render with zero volume
//! work; the clouds leave the solids' work unchanged, dim what is behind them, and a thicker
//! cloud lets less through.

use sdf_app::{render_scene, render_shader, Counters, Frame};
use sdf_core::scene::Scene;
use sdf_core::scenes::CloudsScene;
use sdf_core::volume::{Volume, VolumeShader};
use sdf_core::Camera;

const W: u32 = 160;
const H: u32 = 90;

fn render(scene: &Scene<CloudsScene>) -> (Frame, Counters) {
    scene.validate().unwrap();
    scene.effects.validate_part2().unwrap();
    let mut f = Frame::new(W, H);
    let c = render_shader(&mut f, &VolumeShader::new(scene), false);
    (f, c)
}

fn primary_and_solid(c: &Counters) -> [u64; 6] {
    [
        c.primary_rays,
        c.primary_steps,
        c.hits,
        c.misses,
        c.sdf_evals,
        c.shadow_rays,
    ]
}

#[test]
fn no_volume_is_the_plain_render_with_zero_volume_work() {
    let s = CloudsScene::scene(None);
    let (f, c) = render(&s);
    let mut plain = Frame::new(W, H);
    let pc = render_scene(&mut plain, &s, false);
    assert_eq!(f, plain);
    assert_eq!(c, pc);
    assert_eq!((c.volume_steps, c.volume_light_steps), (0, 0));
}

#[test]
fn clouds_cost_only_volume_steps_and_dim_what_is_behind() {
    let (plain, pc) = render(&CloudsScene::scene(None));
    let (cloudy, cc) = render(&CloudsScene::scene(Some(CloudsScene::volume(0.0))));
    assert_eq!(primary_and_solid(&cc), primary_and_solid(&pc));
    assert!(cc.volume_steps > u64::from(W * H), "{}", cc.volume_steps);
    assert!(cc.volume_light_steps > 0);
    assert_eq!(cc.nonfinite_pixels, 0);
    // Rows below the horizon see the meadow without any cloud in between: unchanged.
    let row = |f: &Frame, y: u32| (0..W).map(|x| f.rgb(x, y)).collect::<Vec<_>>();
    assert_eq!(row(&cloudy, H - 1), row(&plain, H - 1));
    // The sky through the layer changed.
    let changed = (0..W * H / 3)
        .filter(|&i| cloudy.pixels[i as usize] != plain.pixels[i as usize])
        .count();
    assert!(changed as u32 > W * H / 6, "{changed}");
}

#[test]
fn the_solid_behind_a_cloud_is_seen_by_its_transmittance() {
    // A ray from the camera to the ball inside the layer: the volume march stops at the ball,
    // and a denser cloud lets less of it through.
    let cam: Camera = CloudsScene::orbit().camera().unwrap();
    let ray = sdf_core::Ray {
        origin: cam.eye,
        dir: (CloudsScene::BALL_CENTRE - cam.eye).normalize(),
    };
    let t_ball = (CloudsScene::BALL_CENTRE - cam.eye).length() - CloudsScene::BALL_RADIUS;
    let mut c = Counters::default();
    let mut last = 1.0;
    for density in [0.0, 1.0, 2.0, 4.0, 8.0] {
        let v = Volume {
            density,
            ..CloudsScene::volume(0.0)
        };
        let to_ball = v.transmittance(&ray, t_ball, &mut c);
        let beyond = v.transmittance(&ray, f32::INFINITY, &mut c);
        assert!(to_ball.transmittance <= last);
        assert!(beyond.transmittance <= to_ball.transmittance);
        if density == 0.0 {
            assert_eq!(to_ball.transmittance, 1.0);
        }
        last = to_ball.transmittance;
    }
    assert!(last < 1.0, "the ball sits in cloud: {last}");
}
