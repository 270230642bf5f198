//! The two ways of rendering a shader that the equality tests compare.

use sdf_app::frame::pack;
use sdf_app::{render_shader, Counters, Frame};
use sdf_core::shading::PixelShader;

/// A `w × h` frame pixel by pixel with `PixelShader::shade` (no packets), single-threaded.
pub fn render_plain<S: PixelShader>(shader: &S, w: u32, h: u32) -> (Frame, Counters) {
    let mut frame = Frame::new(w, h);
    let mut c = Counters::default();
    for y in 0..h {
        for x in 0..w {
            let colour = shader.shade(x, y, w, h, &mut c);
            frame.pixels[(y * w + x) as usize] = pack(colour, &mut c);
        }
    }
    (frame, c)
}

/// A `w × h` frame through `render_shader`: spans of eight pixels, the packet path where the
/// shader has one.
pub fn render_packets<S: PixelShader>(shader: &S, w: u32, h: u32) -> (Frame, Counters) {
    let mut frame = Frame::new(w, h);
    let c = render_shader(&mut frame, shader, false);
    (frame, c)
}
