//! `sdf view FILE`: a scene file in the chapters' window, reloaded within a moment of a save.
//!
//! The file is watched through its parent directory (editors save by writing a new file and
//! renaming it over the old one, which a watch on the file itself would lose). Events are
//! debounced ([`DEBOUNCE`]); then the file is parsed again. A good file replaces the scene (the
//! orbit the mouse set is kept unless the file's camera changed); a bad one keeps the last
//! good scene on screen and shows the error, with line and column, in the title and on
//! stderr. A bad file at startup is an error (exit 2).

use std::path::{Path, PathBuf};
use std::sync::mpsc::{channel, Receiver};
use std::time::{Duration, Instant};

use clap::Args;
use notify::{Event, EventKind, RecommendedWatcher, RecursiveMode, Watcher};
use sdf_app::{output, render_once, render_scene, Chapter, CommonArgs, Counters, Frame};
use sdf_app::{FrameContext, Key};
use sdf_core::OrbitCamera;
use sdf_scene::SceneFile;

/// Quiet time after the last file event before the file is read again.
pub const DEBOUNCE: Duration = Duration::from_millis(50);

/// Flags of `sdf view`.
#[derive(Args, Debug)]
pub struct ViewArgs {
    /// The scene file (RON, see docs/scene-format.md).
    pub file: PathBuf,
    /// Flags every chapter shares.
    #[command(flatten)]
    pub common: CommonArgs,
}

/// A scene file as a chapter: the window loop renders it, the watcher reloads it.
pub struct FileScene {
    path: PathBuf,
    label: String,
    file: SceneFile,
    orbit: OrbitCamera,
    error: Option<String>,
    watch: Option<(RecommendedWatcher, Receiver<notify::Result<Event>>)>,
    /// When the first file event of the burst now waiting arrived, and the last one.
    pending: Option<(Instant, Instant)>,
    /// A reload happened: when its first file event arrived (for the latency line).
    reloaded: Option<Instant>,
}

impl FileScene {
    /// Load `path`; the error is one line `path:line:col: ...`.
    pub fn load(path: &Path) -> Result<FileScene, String> {
        let file = sdf_scene::load(path)?;
        let label = path.file_name().map_or_else(
            || path.display().to_string(),
            |n| n.to_string_lossy().into(),
        );
        Ok(FileScene {
            path: path.to_path_buf(),
            label,
            orbit: file.orbit,
            file,
            error: None,
            watch: None,
            pending: None,
            reloaded: None,
        })
    }

    /// Start watching the file's directory for saves.
    pub fn watch(&mut self) -> Result<(), String> {
        let dir = match self.path.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let (tx, rx) = channel();
        let mut w = notify::recommended_watcher(tx)
            .map_err(|e| format!("cannot watch {}: {e}", dir.display()))?;
        w.watch(&dir, RecursiveMode::NonRecursive)
            .map_err(|e| format!("cannot watch {}: {e}", dir.display()))?;
        self.watch = Some((w, rx));
        Ok(())
    }

    /// Take the file events that arrived; reload once they have been quiet for [`DEBOUNCE`].
    /// Returns whether the file was read again.
    fn poll(&mut self) -> bool {
        if let Some((_, rx)) = &self.watch {
            let name = self.path.file_name();
            for event in rx.try_iter().flatten() {
                let ours = event.paths.iter().any(|p| p.file_name() == name);
                if ours && !matches!(event.kind, EventKind::Access(_)) {
                    let now = Instant::now();
                    let first = self.pending.map_or(now, |(first, _)| first);
                    self.pending = Some((first, now));
                }
            }
        }
        match self.pending {
            Some((first, last)) if last.elapsed() >= DEBOUNCE => {
                self.pending = None;
                self.reload(first);
                true
            }
            _ => false,
        }
    }

    fn reload(&mut self, first_event: Instant) {
        match sdf_scene::load(&self.path) {
            Ok(new) => {
                // Keep the user's orbit unless the file moved the camera.
                if new.orbit != self.file.orbit {
                    self.orbit = new.orbit;
                }
                self.file = new;
                if self.error.take().is_some() {
                    eprintln!("{}: fixed", self.label);
                }
                self.reloaded = Some(first_event);
            }
            Err(e) => {
                eprintln!("error: {e} (keeping the last good scene)");
                self.error = Some(e);
            }
        }
    }
}

impl Chapter for FileScene {
    fn name(&self) -> &str {
        "sdf-view"
    }

    fn key_help(&self) -> Vec<&'static str> {
        vec!["save the file to reload it"]
    }

    fn render(&mut self, frame: &mut Frame, ctx: &FrameContext) -> Counters {
        self.poll();
        self.file.scene.sdf.set_time(ctx.time);
        if let Ok(c) = self.orbit.camera() {
            self.file.scene.camera = c;
        }
        let counters = render_scene(frame, &self.file.scene, ctx.heat_map);
        if let Some(first) = self.reloaded.take() {
            // The window shows this frame as soon as `render` returns.
            eprintln!(
                "reloaded {}: new frame {:.0} ms after the save was seen",
                self.label,
                first.elapsed().as_secs_f64() * 1e3
            );
        }
        counters
    }

    fn key(&mut self, _key: Key) -> Option<String> {
        None
    }

    fn drag(&mut self, dx: f32, dy: f32) {
        self.orbit.drag(dx, dy, 0.005);
    }

    fn status(&self) -> String {
        match &self.error {
            Some(e) => format!("ERROR {e}"),
            None => self.label.clone(),
        }
    }

    fn march_settings(&mut self) -> Option<&mut sdf_core::MarchSettings> {
        Some(&mut self.file.scene.march)
    }

    fn wants_redraw(&mut self) -> bool {
        self.poll()
    }
}

/// Set up the render threads as the chapters do.
fn threads(common: &CommonArgs) -> Result<(), String> {
    if let Some(n) = common.threads {
        rayon::ThreadPoolBuilder::new()
            .num_threads(usize::from(n))
            .build_global()
            .map_err(|e| format!("cannot set up {n} render threads: {e}"))?;
    }
    Ok(())
}

/// Render one frame of `scene` headless to `png` (and `--stats`), as the chapters' `--png`.
pub fn headless(scene: &mut FileScene, common: &CommonArgs, png: &Path) -> Result<(), String> {
    output::check_writable(png)?;
    let (frame, stats) = render_once(scene, common);
    output::write_png_atomic(png, &frame)?;
    eprintln!(
        "wrote {} ({}x{}, {:.1} ms, {:.1} steps/px mean, {} max)",
        png.display(),
        frame.width,
        frame.height,
        stats.render_ms,
        stats.steps_mean,
        stats.steps_max
    );
    if let Some(s) = &common.stats {
        output::write_stats(s, &stats)?;
    }
    Ok(())
}

/// The flags with the file's `resolution` where the command line gave no `--width` /
/// `--height` (a window keeps the size it opened with across reloads).
#[must_use]
pub fn with_resolution(common: &CommonArgs, scene: &FileScene) -> CommonArgs {
    let given = |flag: &str| {
        std::env::args_os().any(|a| {
            a.to_str()
                .is_some_and(|a| a == flag || a.starts_with(&format!("{flag}=")))
        })
    };
    let mut c = common.clone();
    if let Some((w, h)) = scene.file.resolution {
        if !given("--width") {
            c.width = w;
        }
        if !given("--height") {
            c.height = h;
        }
    }
    c
}

/// `sdf view`: the window (or, with `--png`, one headless frame).
pub fn run(args: &ViewArgs) -> Result<(), String> {
    args.common.validate()?;
    let mut scene = FileScene::load(&args.file)?;
    let common = with_resolution(&args.common, &scene);
    common.validate()?;
    threads(&common)?;
    match &common.png {
        Some(png) => headless(&mut scene, &common, png),
        None => {
            if let Err(e) = scene.watch() {
                eprintln!("warning: {e}; live reload is off");
            }
            sdf_app::window::run_window(&mut scene, &common)
        }
    }
}
