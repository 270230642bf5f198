//! Run a chapter's window under X (Xvfb in CI) and look at it like a user would.
//!
//! Needs `DISPLAY`, `xdotool` and ImageMagick's `import` (`.ci/run` installs them and runs the
//! tests under `xvfb-run -a` with a 24-bit screen). Where no display is available the window
//! tests skip with a message, except under CI (`CI` set), where they fail.

use std::path::Path;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// Whether window tests can run; panics under CI when they cannot.
///
/// # Panics
/// Under CI (`CI` set) without a display or the X tools.
#[must_use]
pub fn display_available() -> bool {
    let display = std::env::var_os("DISPLAY").is_some_and(|d| !d.is_empty());
    let tools = ["xdotool", "import"].iter().all(|t| {
        Command::new("sh")
            .args(["-c", &format!("command -v {t}")])
            .stdout(Stdio::null())
            .status()
            .is_ok_and(|s| s.success())
    });
    if display && tools {
        return true;
    }
    assert!(
        std::env::var_os("CI").is_none(),
        "window tests need an X display with xdotool and imagemagick: run under `xvfb-run -a` (see .ci/run)"
    );
    eprintln!("skipping window test: no DISPLAY or no xdotool/import (run under xvfb-run -a)");
    false
}

/// A chapter binary with its window open.
pub struct AppWindow {
    child: Child,
    keeper: Option<Child>,
    id: String,
}

impl AppWindow {
    /// Start `bin` with `args` and wait (up to 20 s) until its window shows a rendered frame
    /// (the runtime puts the frame time, " ms", in the title after the first frame). The
    /// pointer is moved to the screen's corner first.
    ///
    /// # Panics
    /// When the window does not appear.
    pub fn open(bin: &Path, args: &[&str], name: &str) -> AppWindow {
        // Park the pointer in the screen corner, outside where the window will appear, so a
        // chapter that follows the mouse starts from its default state. The xdotool process
        // stays connected (`sleep`): Xvfb resets, and re-centres the pointer, whenever its last
        // client disconnects.
        let keeper = Command::new("xdotool")
            .args(["mousemove", "0", "0", "sleep", "120"])
            .stdout(Stdio::null())
            .stderr(Stdio::null())
            .spawn()
            .ok();
        std::thread::sleep(Duration::from_millis(200));
        let child = Command::new(bin)
            .args(args)
            .stdout(Stdio::null())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap_or_else(|e| panic!("cannot start {}: {e}", bin.display()));
        let mut w = AppWindow {
            child,
            keeper,
            id: String::new(),
        };
        let deadline = Instant::now() + Duration::from_secs(20);
        while Instant::now() < deadline {
            if let Ok(Some(status)) = w.child.try_wait() {
                panic!("{name} exited before its window appeared: {status}");
            }
            let out = Command::new("xdotool")
                .args(["search", "--name", &format!("^{name} .* ms")])
                .output();
            if let Ok(out) = out {
                if let Some(id) = String::from_utf8_lossy(&out.stdout).lines().next() {
                    w.id = id.trim().to_string();
                    // One more frame interval so the buffer on screen is complete.
                    std::thread::sleep(Duration::from_millis(300));
                    return w;
                }
            }
            std::thread::sleep(Duration::from_millis(100));
        }
        panic!("no window titled `{name} ... ms` appeared within 20 s");
    }

    /// The window title now.
    #[must_use]
    pub fn title(&self) -> String {
        let out = Command::new("xdotool")
            .args(["getwindowname", &self.id])
            .output()
            .expect("xdotool runs");
        String::from_utf8_lossy(&out.stdout).trim().to_string()
    }

    /// A screenshot of the window's contents.
    ///
    /// # Panics
    /// When `import` fails.
    #[must_use]
    pub fn screenshot(&self) -> image::RgbImage {
        let out = Command::new("import")
            .args(["-window", &self.id, "png:-"])
            .output()
            .expect("import runs");
        assert!(
            out.status.success(),
            "import failed: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        image::load_from_memory(&out.stdout)
            .expect("import wrote a PNG")
            .to_rgb8()
    }

    /// Press and release `key` (an X keysym name such as `Escape` or `h`) with the pointer
    /// over the window, so the key goes to it.
    pub fn press(&self, key: &str) {
        let ok = Command::new("xdotool")
            .args([
                "mousemove",
                "--window",
                &self.id,
                "20",
                "20",
                "key",
                "--delay",
                "60",
                key,
            ])
            .status()
            .is_ok_and(|s| s.success());
        assert!(ok, "xdotool could not press {key}");
    }

    /// Wait up to `timeout` for the program to exit; returns its exit status and stderr.
    ///
    /// # Panics
    /// When it is still running after `timeout` (it is killed first).
    pub fn wait_exit(mut self, timeout: Duration) -> (std::process::ExitStatus, String) {
        let deadline = Instant::now() + timeout;
        loop {
            if let Some(status) = self.child.try_wait().expect("try_wait") {
                let mut err = String::new();
                if let Some(mut e) = self.child.stderr.take() {
                    let _ = std::io::Read::read_to_string(&mut e, &mut err);
                }
                return (status, err);
            }
            if Instant::now() > deadline {
                let _ = self.child.kill();
                panic!("the program did not exit within {timeout:?}");
            }
            std::thread::sleep(Duration::from_millis(50));
        }
    }
}

impl Drop for AppWindow {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
        if let Some(k) = &mut self.keeper {
            let _ = k.kill();
            let _ = k.wait();
        }
    }
}

/// Open `bin` paused at 160x90 in a window titled `name`, check the title contains
/// `before`, press `key`, check it then contains `after`, and close it with ESC (a clean
/// exit). Returns without doing anything when no display is available.
///
/// # Panics
/// When a title or the exit is not as expected.
pub fn assert_key_changes_title(bin: &str, name: &str, before: &str, key: &str, after: &str) {
    if !display_available() {
        return;
    }
    let w = AppWindow::open(
        Path::new(bin),
        &["--paused", "--width", "160", "--height", "90"],
        name,
    );
    assert!(w.title().contains(before), "{}", w.title());
    w.press(key);
    std::thread::sleep(Duration::from_millis(1500));
    assert!(
        w.title().contains(after),
        "title after {key}: {}",
        w.title()
    );
    w.press("Escape");
    let (status, err) = w.wait_exit(Duration::from_secs(10));
    assert!(status.success(), "{status}: {err}");
}
