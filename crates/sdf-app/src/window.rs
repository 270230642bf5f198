//! The interactive window (minifb): one loop for every chapter.
//!
//! Keys every chapter shares: ESC quits, SPACE pauses the animation, H toggles the heat map
//! of steps per pixel (3D chapters). A left-button drag is passed to the chapter (orbit).
//! The title shows ms per frame and mean steps per pixel. Time is read once per frame.

use std::cell::RefCell;
use std::rc::Rc;
use std::time::{Duration, Instant};

use minifb::{InputCallback, Key, MouseButton, MouseMode, Window, WindowOptions};

use crate::frame::Frame;
use crate::stats::FrameStats;
use crate::{output, Chapter, CommonArgs, FrameContext};

/// Why no window could be opened, with the way out.
fn no_display(detail: &str) -> String {
    format!("no display available ({detail}); render headless instead with --png out.png")
}

/// Collects every key press as it arrives. Polling key state once per frame would lose a tap
/// whose press and release both fall between two frames of a slow scene.
struct KeyQueue(Rc<RefCell<Vec<Key>>>);

impl InputCallback for KeyQueue {
    fn add_char(&mut self, _uni_char: u32) {}

    fn set_key_state(&mut self, key: Key, down: bool) {
        if down {
            self.0.borrow_mut().push(key);
        }
    }
}

/// Apply one of the accuracy keys to `m`; returns the new settings as a line to print.
/// `[` divides epsilon by 10 (down to 1e-7), `]` multiplies it by 10 (up to 1), R toggles
/// over-relaxation (omega 1.6), P toggles the pixel-footprint epsilon (`1 / height`, about one
/// pixel's half-angle at zoom 1).
pub fn accuracy_key(m: &mut sdf_core::MarchSettings, key: Key, height: u32) -> String {
    match key {
        Key::LeftBracket => m.epsilon = (m.epsilon / 10.0).max(1e-7),
        Key::RightBracket => m.epsilon = (m.epsilon * 10.0).min(1.0),
        Key::R => m.relaxation = if m.relaxation > 1.0 { 1.0 } else { 1.6 },
        Key::P => {
            m.relative_epsilon = if m.relative_epsilon > 0.0 {
                0.0
            } else {
                1.0 / height.max(1) as f32
            }
        }
        _ => {}
    }
    march_label(m)
}

/// The march settings as the title shows them: `eps 1e-3 textbook`, `eps 1e-3 relaxed 1.6`,
/// and `+ footprint` when the pixel-footprint epsilon is on.
#[must_use]
pub fn march_label(m: &sdf_core::MarchSettings) -> String {
    let method = if m.relaxation > 1.0 {
        format!("relaxed {:.1}", m.relaxation)
    } else {
        "textbook".to_string()
    };
    let footprint = if m.relative_epsilon > 0.0 {
        " + footprint"
    } else {
        ""
    };
    format!("eps {:.0e} {method}{footprint}", m.epsilon)
}

/// Open the window and run the chapter until ESC or the window is closed.
pub fn run_window<C: Chapter>(chapter: &mut C, args: &CommonArgs) -> Result<(), String> {
    if std::env::var_os("DISPLAY").map_or(true, |d| d.is_empty()) {
        return Err(no_display("DISPLAY is not set"));
    }
    let (w, h) = (args.width as usize, args.height as usize);
    let mut window = Window::new(chapter.name(), w, h, WindowOptions::default())
        .map_err(|e| no_display(&format!("cannot open a window: {e}")))?;
    window.set_target_fps(0);
    let pressed = Rc::new(RefCell::new(Vec::new()));
    window.set_input_callback(Box::new(KeyQueue(Rc::clone(&pressed))));

    eprintln!(
        "{}: ESC quit, SPACE pause, H heat map, drag to orbit",
        chapter.name()
    );
    for line in chapter.key_help() {
        eprintln!("  {line}");
    }

    let mut frame = Frame::new(args.width, args.height);
    let mut heat = args.heat && chapter.has_heat_map();
    let mut paused = args.paused;
    let mut time = args.time;
    let mut last_tick = Instant::now();
    let mut last_mouse: Option<(f32, f32)> = None;
    let mut last_title = Instant::now() - Duration::from_secs(1);
    let mut ms_avg = 0.0_f64;
    let mut last_stats: Option<FrameStats> = None;
    // Whether the picture may differ from the one on screen; a paused, untouched scene is not
    // re-rendered, so a paused demo leaves the CPU idle.
    let mut dirty = true;
    let mut last_hover: Option<(f32, f32)> = None;
    let mut mouse_moved = false;
    let mut first_frame_done = false;

    'frames: while window.is_open() {
        // Time, once per frame.
        let now = Instant::now();
        if !paused {
            time += now.duration_since(last_tick).as_secs_f32();
            dirty = true;
        }
        last_tick = now;

        let keys: Vec<Key> = pressed.borrow_mut().drain(..).collect();
        for key in keys {
            dirty = true;
            // Show the key's effect in the title at once, even when paused (no later frame
            // would refresh it).
            last_title = Instant::now() - Duration::from_secs(1);
            match key {
                Key::Escape => break 'frames,
                Key::Space => paused = !paused,
                Key::H if chapter.has_heat_map() => heat = !heat,
                Key::LeftBracket | Key::RightBracket | Key::R | Key::P
                    if chapter.march_settings().is_some() =>
                {
                    if let Some(m) = chapter.march_settings() {
                        eprintln!("{}", accuracy_key(m, key, args.height));
                    }
                }
                other => {
                    if let Some(msg) = chapter.key(other) {
                        eprintln!("{msg}");
                    }
                }
            }
        }
        let mouse = window.get_mouse_pos(MouseMode::Discard);
        if mouse != last_hover {
            // minifb reports (0, 0) until the pointer first moves over the window; a chapter
            // that follows the mouse only hears of it once it has moved.
            if last_hover.is_some() || first_frame_done {
                mouse_moved = true;
            }
            last_hover = mouse;
            dirty = true;
        }
        first_frame_done = true;
        let mouse = if mouse_moved { mouse } else { None };
        if window.get_mouse_down(MouseButton::Left) {
            if let (Some((x0, y0)), Some((x1, y1))) = (last_mouse, mouse) {
                if x0 != x1 || y0 != y1 {
                    chapter.drag(x1 - x0, y1 - y0);
                }
            }
            last_mouse = mouse;
        } else {
            last_mouse = None;
        }
        if chapter.wants_redraw() {
            dirty = true;
            // Its title may have changed too (a reload error): refresh it with this frame.
            last_title = Instant::now() - Duration::from_secs(1);
        }
        if !dirty {
            std::thread::sleep(Duration::from_millis(10));
            window.update();
            continue;
        }
        dirty = false;

        let ctx = FrameContext {
            time,
            heat_map: heat,
            mouse,
        };
        let start = Instant::now();
        let counters = chapter.render(&mut frame, &ctx);
        let ms = start.elapsed().as_secs_f64() * 1e3;
        ms_avg = if ms_avg == 0.0 {
            ms
        } else {
            0.9 * ms_avg + 0.1 * ms
        };
        let stats = FrameStats::new(chapter.name(), &frame, &counters, time, ms);

        if last_title.elapsed() > Duration::from_millis(250) {
            let mut title = format!(
                "{} | {:.1} ms | {:.1} steps/px",
                chapter.name(),
                ms_avg,
                stats.steps_mean
            );
            let pixels = f64::from(args.width) * f64::from(args.height);
            title.push_str(&format!(
                " | {:.1} evals/px",
                stats.sdf_evals as f64 / pixels
            ));
            if let Some(m) = chapter.march_settings() {
                title.push_str(" | ");
                title.push_str(&march_label(m));
            }
            let status = chapter.status();
            if !status.is_empty() {
                title.push_str(" | ");
                title.push_str(&status);
            }
            if heat {
                title.push_str(" | heat map");
            }
            if sdf_core::accel::textbook() {
                title.push_str(" | --textbook: fast paths off");
            }
            if paused {
                title.push_str(" | paused");
            }
            window.set_title(&title);
            last_title = Instant::now();
        }
        last_stats = Some(stats);
        window
            .update_with_buffer(&frame.pixels, w, h)
            .map_err(|e| format!("the window stopped accepting frames: {e}"))?;
    }
    if let (Some(path), Some(stats)) = (&args.stats, &last_stats) {
        output::write_stats(path, stats)?;
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn accuracy_keys_change_the_settings_and_the_label_says_so() {
        let mut m = sdf_core::MarchSettings::default();
        assert_eq!(march_label(&m), "eps 1e-3 textbook");
        assert_eq!(
            accuracy_key(&mut m, Key::RightBracket, 360),
            "eps 1e-2 textbook"
        );
        accuracy_key(&mut m, Key::LeftBracket, 360);
        accuracy_key(&mut m, Key::LeftBracket, 360);
        assert!((m.epsilon - 1e-4).abs() < 1e-9);
        assert_eq!(accuracy_key(&mut m, Key::R, 360), "eps 1e-4 relaxed 1.6");
        assert!(m.validate().is_ok());
        assert_eq!(
            accuracy_key(&mut m, Key::P, 360),
            "eps 1e-4 relaxed 1.6 + footprint"
        );
        assert!((m.relative_epsilon - 1.0 / 360.0).abs() < 1e-9);
        accuracy_key(&mut m, Key::R, 360);
        accuracy_key(&mut m, Key::P, 360);
        assert_eq!(march_label(&m), "eps 1e-4 textbook");
        for _ in 0..20 {
            accuracy_key(&mut m, Key::LeftBracket, 360);
        }
        assert!(
            m.epsilon >= 1e-7 && m.validate().is_ok(),
            "epsilon stays valid: {}",
            m.epsilon
        );
    }
}
