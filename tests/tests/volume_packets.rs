//! The volume's fast path (`sdf_core::volume_x8`) draws what the plain march draws, bit for
//! bit: the density noise in SIMD lanes against `value_noise3` / `fbm3` / `Volume::raw`, the
//! lockstep march of eight rays against `Volume::integrate` ray by ray (every setting the
//! chapter's keys reach), and chapter 12's frames against the pixel-by-pixel shader.

use glam::Vec3;
use proptest::prelude::*;
use sdf_app::frame::pack;
use sdf_app::{render_shader, Counters, Frame};
use sdf_core::packet::{Vec3x8, LANES};
use sdf_core::procedural::{fbm3, value_noise3};
use sdf_core::scenes::CloudsScene;
use sdf_core::shading::PixelShader;
use sdf_core::volume::{DensityField, Volume, VolumeSample, VolumeShader};
use sdf_core::volume_x8::{fbm3_x8, value_noise3_x8, CornerCache, Lattice};
use sdf_core::Ray;

fn same(a: f32, b: f32) -> bool {
    a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan())
}

/// The same transmittance, radiance (bit for bit) and step count.
fn same_sample(a: &VolumeSample, b: &VolumeSample) -> bool {
    same(a.transmittance, b.transmittance)
        && a.steps == b.steps
        && (0..3).all(|c| same(a.radiance[c], b.radiance[c]))
}

fn lanes(points: [Vec3; LANES]) -> Vec3x8 {
    Vec3x8::from_lanes(&points)
}

#[test]
fn noise_packets_equal_the_scalar_noise_at_awkward_points() {
    // Lattice points, signed zeros, cell edges, far away (the scalar fallback) and NaN.
    let awkward = [
        0.0,
        -0.0,
        1.0,
        -1.0,
        0.5,
        -0.5,
        1e-30,
        -1e-30,
        0.999_999_94,
        -0.999_999_94,
        8_388_607.5,
        -8_388_607.5,
        8_388_608.0,
        3e9,
        -3e9,
        f32::NAN,
    ];
    for (k, &a) in awkward.iter().enumerate() {
        let pts: [Vec3; LANES] = std::array::from_fn(|i| {
            let b = awkward[(k + i) % awkward.len()];
            Vec3::new(a, b, -b + i as f32)
        });
        let v = value_noise3_x8(lanes(pts)).to_array();
        for i in 0..LANES {
            assert!(
                same(v[i], value_noise3(pts[i])),
                "{:?}: {} vs {}",
                pts[i],
                v[i],
                value_noise3(pts[i])
            );
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(2000))]
    #[test]
    fn noise_and_fbm_packets_equal_the_scalar_ones(
        xs in prop::array::uniform8(-300.0f32..300.0),
        ys in prop::array::uniform8(-300.0f32..300.0),
        zs in prop::array::uniform8(-300.0f32..300.0),
        octaves in 1u32..8,
    ) {
        let pts: [Vec3; LANES] = std::array::from_fn(|i| Vec3::new(xs[i], ys[i], zs[i]));
        let n = value_noise3_x8(lanes(pts)).to_array();
        let f = fbm3_x8(lanes(pts), octaves).to_array();
        for i in 0..LANES {
            prop_assert!(same(n[i], value_noise3(pts[i])));
            prop_assert!(same(f[i], fbm3(pts[i], octaves)));
        }
    }

    #[test]
    fn raw_packets_equal_the_scalar_field(
        xs in prop::array::uniform8(-20.0f32..20.0),
        ys in prop::array::uniform8(0.0f32..6.0),
        zs in prop::array::uniform8(-10.0f32..30.0),
        time in 0.0f32..100.0,
        light in any::<bool>(),
    ) {
        let v = CloudsScene::volume(time);
        let cut = if light { sdf_core::volume::LIGHT_OCTAVES } else { u32::MAX };
        let pts: [Vec3; LANES] = std::array::from_fn(|i| Vec3::new(xs[i], ys[i], zs[i]));
        let r = v.raw_octaves_x8(lanes(pts), cut).to_array();
        for i in 0..LANES {
            prop_assert!(same(r[i], v.raw_octaves(pts[i], cut)));
        }
    }
}

#[test]
fn cached_packets_equal_the_scalar_field_near_and_far_from_the_origin() {
    // The cached noise tests once whether every octave's cells are floored exactly (below
    // 2^(24 - octaves) - 32 at the first); around that limit, past 2²³ and for NaN each
    // octave tests again or the lanes take the scalar function.
    let base = CloudsScene::volume(0.0);
    let mut cache = CornerCache::default();
    for (k, scale) in [
        1.0f32,
        1.0e5,
        2_097_100.0,
        2_097_200.0,
        4.2e6,
        8.4e6,
        3e9,
        f32::NAN,
    ]
    .into_iter()
    .enumerate()
    {
        for octaves in [1, 3, 4, 6] {
            let v = Volume {
                field: DensityField::Clouds {
                    frequency: 1.0,
                    octaves,
                    coverage: 0.1,
                    falloff: 0.5,
                    offset: Vec3::ZERO,
                },
                ..base
            };
            let pts: [Vec3; LANES] = std::array::from_fn(|i| {
                let f = i as f32 / 8.0;
                Vec3::new(
                    scale * (1.0 - f * 1e-3),
                    3.0 + f,
                    -scale + i as f32 * 0.37 + k as f32,
                )
            });
            let r = v.raw_cached_x8(lanes(pts), &mut cache).to_array();
            for i in 0..LANES {
                assert!(
                    same(r[i], v.raw(pts[i])),
                    "{:?} octaves {octaves}: {} vs {}",
                    pts[i],
                    r[i],
                    v.raw(pts[i])
                );
            }
        }
    }
}

/// Every setting chapter 12's flags and keys reach, and a slab.
fn volumes() -> Vec<Volume> {
    let base = CloudsScene::volume(1.5);
    let mut v = vec![base];
    for adaptive in [false, true] {
        for light_march in [false, true] {
            for (step, density) in [(0.05, 2.0), (0.2, 8.0), (0.6, 0.5)] {
                v.push(Volume {
                    adaptive,
                    light_march,
                    step,
                    density,
                    ..base
                });
            }
        }
    }
    v.push(Volume {
        light_steps: 20,
        light_step: 0.07,
        min_transmittance: 0.0,
        max_steps: 500,
        ..base
    });
    // Clouds packed to `raw >= 1` (the light march's octaves left cannot change a density
    // that is already full) and sparse ones (most samples settle as plain empty steps before
    // their last octave): `integrate_x8` stops the noise early there, and must still agree.
    for (coverage, falloff, octaves) in [(1.1, 0.3, 3), (-0.35, 1.3, 3), (0.0, 0.8, 5)] {
        if let DensityField::Clouds {
            frequency, offset, ..
        } = base.field
        {
            v.push(Volume {
                field: DensityField::Clouds {
                    frequency,
                    octaves,
                    coverage,
                    falloff,
                    offset,
                },
                ..base
            });
        }
    }
    v.push(Volume {
        field: DensityField::Slab {
            bottom: 2.8,
            top: 3.6,
        },
        ..base
    });
    v
}

#[test]
fn eight_rays_in_lockstep_equal_the_plain_march_ray_by_ray() {
    let cam = CloudsScene::orbit().camera().unwrap();
    let suns = [
        None,
        Some((
            Vec3::new(0.45, 0.55, 0.7).normalize(),
            Vec3::new(2.6, 2.4, 2.1),
        )),
    ];
    let mut packets = 0;
    // The lattice tables: filled for the volume, left from another wind offset (cells shifted:
    // part of the march falls back to hashing), and empty. Each gives the same march.
    let mut stale = Lattice::default();
    stale.fill(&CloudsScene::volume(40.0));
    for v in volumes() {
        v.validate().unwrap();
        let mut fresh = Lattice::default();
        fresh.fill(&v);
        for sun in suns {
            for k in 0..40 {
                // Eight neighbouring pixels, some rays stopped early by a solid, one lane off.
                let rays: [Ray; LANES] = std::array::from_fn(|i| {
                    cam.ray_for_pixel((k * 37 + i as u32 * 3) % 320, (k * 11) % 180, 320, 180)
                });
                let t_max: [f32; LANES] = std::array::from_fn(|i| {
                    if (i + k as usize) % 3 == 0 {
                        9.0 + i as f32
                    } else {
                        f32::INFINITY
                    }
                });
                let active = if k % 5 == 0 { 0b1011_1111 } else { 0xff };
                let (mut cp, mut cs) = (Counters::default(), Counters::default());
                let got = v.integrate_x8(&rays, &t_max, active, sun, &mut cp);
                for i in 0..LANES {
                    if active & (1 << i) == 0 {
                        continue;
                    }
                    let want = v.integrate(&rays[i], t_max[i], sun, &mut cs);
                    assert!(
                        same_sample(&got[i], &want),
                        "{v:?} sun {sun:?} packet {k} lane {i}: {:?} vs {want:?}",
                        got[i]
                    );
                }
                assert_eq!(cp, cs, "{v:?} packet {k}");
                for lattice in [&fresh, &stale] {
                    let mut cl = Counters::default();
                    let with =
                        v.integrate_lattice_x8(&rays, &t_max, active, sun, Some(lattice), &mut cl);
                    for i in 0..LANES {
                        assert!(
                            same_sample(&with[i], &got[i]),
                            "{v:?} sun {sun:?} packet {k} lane {i} with a lattice"
                        );
                    }
                    assert_eq!(cl, cp, "{v:?} packet {k} with a lattice");
                }
                packets += 1;
            }
        }
    }
    assert!(packets > 500);
}

#[test]
fn odd_lanes_and_lanes_spent_at_different_steps_equal_the_plain_march() {
    // Rays along the axes (zero direction components: infinite slab bounds, NaN ones on a
    // face), from inside the box and from its faces, NaN directions, and `t_max` of NaN, 0,
    // −∞ and ∞; dense clouds with a transmittance floor, so the lanes are spent (the
    // lane-wise `T`) at different steps while others march on.
    let base = CloudsScene::volume(2.0);
    let sun = Some((Vec3::new(0.0, 1.0, 0.0), Vec3::splat(2.5)));
    let dirs = [
        Vec3::X,
        -Vec3::Y,
        Vec3::new(0.0, -0.0, 1.0),
        Vec3::new(0.6, 0.0, 0.8),
        Vec3::new(f32::NAN, 0.0, 1.0),
        Vec3::new(0.3, -0.4, 0.866).normalize(),
        Vec3::new(-0.0, 1.0, 0.0),
        Vec3::new(0.5, 0.1, -0.86).normalize(),
    ];
    let t_maxes = [f32::INFINITY, f32::NAN, 0.0, f32::NEG_INFINITY, 3.0, 40.0];
    let (mut spent, mut mixed) = (0, 0);
    for (density, floor) in [(1.5, 0.0), (8.0, 0.05), (30.0, 0.3)] {
        let v = Volume {
            density,
            min_transmittance: floor,
            ..base
        };
        v.validate().unwrap();
        let mut lattice = Lattice::default();
        lattice.fill(&v);
        for k in 0..24_usize {
            let rays: [Ray; LANES] = std::array::from_fn(|i| {
                let f = (k * LANES + i) as f32 * 0.173;
                let origin = match (k + i) % 3 {
                    // On the box's bottom face, inside it, and outside it.
                    0 => Vec3::new(f.sin() * 5.0, v.min.y, f.cos() * 5.0),
                    1 => Vec3::new(f.cos() * 4.0, 2.0 + f.sin(), -3.0),
                    _ => Vec3::new(-12.0, 2.5, f.sin() * 4.0),
                };
                Ray {
                    origin,
                    dir: dirs[(k + i * 3) % dirs.len()],
                }
            });
            let t_max: [f32; LANES] = std::array::from_fn(|i| t_maxes[(k * 5 + i) % t_maxes.len()]);
            let (mut cp, mut cs) = (Counters::default(), Counters::default());
            let got = v.integrate_lattice_x8(&rays, &t_max, 0xff, sun, Some(&lattice), &mut cp);
            let mut steps = Vec::new();
            for i in 0..LANES {
                let want = v.integrate(&rays[i], t_max[i], sun, &mut cs);
                assert!(
                    same_sample(&got[i], &want),
                    "density {density} packet {k} lane {i} {:?}: {:?} vs {want:?}",
                    rays[i],
                    got[i]
                );
                if floor > 0.0 && want.transmittance < floor {
                    spent += 1;
                    steps.push(want.steps);
                }
            }
            assert_eq!(cp, cs, "density {density} packet {k}");
            // Spent lanes of one packet at different steps.
            mixed += usize::from(steps.iter().any(|&s| s != steps[0]));
        }
    }
    assert!(
        spent > 20 && mixed > 5,
        "{spent} lanes spent, {mixed} packets mixed"
    );
}

#[test]
fn chapter_12_frames_equal_the_pixel_by_pixel_shader() {
    const W: u32 = 160;
    const H: u32 = 90;
    for v in [
        Some(CloudsScene::volume(0.0)),
        Some(Volume {
            adaptive: false,
            light_march: false,
            ..CloudsScene::volume(3.0)
        }),
        None,
    ] {
        let scene = CloudsScene::scene(v);
        let shader = VolumeShader::new(&scene);
        let mut lattice = Lattice::default();
        if let Some(v) = &v {
            lattice.fill(v);
        }
        let mut plain = Frame::new(W, H);
        let mut pc = Counters::default();
        for y in 0..H {
            for x in 0..W {
                let colour = shader.shade(x, y, W, H, &mut pc);
                plain.pixels[(y * W + x) as usize] = pack(colour, &mut pc);
            }
        }
        let mut fast = Frame::new(W, H);
        let fc = render_shader(&mut fast, &shader, false);
        assert_eq!(fast, plain, "{v:?}");
        assert_eq!(fc, pc, "{v:?}");
        // The chapter's shader, its corners from the lattice table.
        let mut tabled = Frame::new(W, H);
        let tc = render_shader(
            &mut tabled,
            &VolumeShader::with_lattice(&scene, &lattice),
            false,
        );
        assert_eq!(tabled, plain, "{v:?} with a lattice");
        assert_eq!(tc, pc, "{v:?} with a lattice");
    }
}
