//! The HDR frame: linear radiance per pixel (with depth of field), bloom, then display.

use glam::Vec3;
use rayon::prelude::*;
use sdf_app::frame::{pack, pack_span};
use sdf_app::{render_scene, Counters, Frame};
use sdf_core::bloom::BloomBuffers;
use sdf_core::camera_effects::{span_radiance_with, LensTables};
use sdf_core::packet::LANES;
use sdf_core::render::SceneShader;
use sdf_core::scene::Scene;
use sdf_core::shading::heat_colour;
use sdf_core::Sdf;

/// The linear image and the bloom's scratch, kept across frames (no allocation per frame
/// once the size is known).
#[derive(Clone, Debug, Default)]
pub struct HdrBuffers {
    /// Linear radiance, row-major.
    pub hdr: Vec<Vec3>,
    /// The bloom's scratch images and kernel.
    pub bloom: BloomBuffers,
    /// The lens rays' spiral points and the pixels' rotations.
    pub lens: LensTables,
}

/// Render `scene` into `frame` with the camera effects its `effects` ask for. Without depth
/// of field and bloom this is [`render_scene`] itself (bit-identical, no HDR pass). Otherwise:
/// every pixel's linear radiance (the mean of its lens rays) into `buf.hdr` on all cores,
/// bloom over it, then the scene's display chain and packing. The heat map shows the primary
/// steps per lens ray.
pub fn render_effects<S: Sdf>(
    frame: &mut Frame,
    scene: &Scene<S>,
    heat_map: bool,
    buf: &mut HdrBuffers,
) -> Counters {
    let e = &scene.effects;
    if e.depth_of_field.is_none() && e.bloom.is_none() {
        return render_scene(frame, scene, heat_map);
    }
    let (w, h) = (frame.width, frame.height);
    let shader = SceneShader::new(scene);
    let dof = e.depth_of_field.as_ref();
    let rays = dof.map_or(1, |d| d.rays_per_pixel()) as f32;
    let budget = scene.march.max_steps.max(1) as f32 * rays;
    buf.hdr.resize(w as usize * h as usize, Vec3::ZERO);
    buf.lens.prepare(dof, w, h);
    let lens = &buf.lens;
    let mut counters = frame
        .pixels
        .par_chunks_mut(w as usize)
        .zip(buf.hdr.par_chunks_mut(w as usize))
        .enumerate()
        .map(|(y, (px_row, hdr_row))| {
            let mut c = Counters::default();
            // Eight pixels at a time: each lens ray of the eight marches as one packet
            // (`span_radiance_with`, equal to `pixel_radiance` pixel by pixel).
            let mut steps = [0u32; LANES];
            for (k, (px, out)) in px_row
                .chunks_mut(LANES)
                .zip(hdr_row.chunks_mut(LANES))
                .enumerate()
            {
                let x0 = (k * LANES) as u32;
                let s = &mut steps[..out.len()];
                let (y, tables) = (y as u32, Some(lens));
                span_radiance_with(&shader, dof, tables, x0, y, w, h, out, s, &mut c);
                if heat_map {
                    for (p, &n) in px.iter_mut().zip(s.iter()) {
                        *p = pack(heat_colour(n as f32 / budget), &mut c);
                    }
                }
            }
            c
        })
        .reduce(Counters::default, Counters::merge);
    if heat_map {
        return counters;
    }
    if let Some(b) = &e.bloom {
        counters.bloom_pixels += buf.bloom.apply(&mut buf.hdr, w, h, b);
    }
    let packed = frame
        .pixels
        .par_chunks_mut(w as usize)
        .zip(buf.hdr.par_chunks(w as usize))
        .enumerate()
        .map(|(y, (px_row, hdr_row))| {
            let mut c = Counters::default();
            // Eight pixels at a time: `shader.display` and `pack` of each in SIMD lanes
            // (`display_span`, `pack_span`: bit-equal to them pixel by pixel).
            for (k, (px, linear)) in px_row
                .chunks_mut(LANES)
                .zip(hdr_row.chunks(LANES))
                .enumerate()
            {
                let mut shown = [Vec3::ZERO; LANES];
                let shown = &mut shown[..linear.len()];
                shader.display_span((k * LANES) as u32, y as u32, w, h, linear, shown);
                pack_span(shown, px, &mut c);
            }
            c
        })
        .reduce(Counters::default, Counters::merge);
    counters.merge(packed)
}
