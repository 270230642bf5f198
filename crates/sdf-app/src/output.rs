//! Files the runtime writes: PNG frames and stats JSON, always atomically.
//!
//! Each file is written to a temporary file in the destination's folder and renamed over the
//! destination only when complete, so a reader never sees half a file and a failed write
//! leaves nothing behind (the temporary file is removed when dropped).

use std::io::Write;
use std::path::Path;

use image::{codecs::png::PngEncoder, ExtendedColorType, ImageEncoder};

use crate::frame::Frame;
use crate::stats::FrameStats;

/// Fail early, before rendering, when `path` cannot be written: a folder, or a missing or
/// unwritable parent folder.
pub fn check_writable(path: &Path) -> Result<(), String> {
    if path.is_dir() {
        return Err(format!("cannot write {}: it is a folder", path.display()));
    }
    let dir = parent_dir(path);
    if !dir.is_dir() {
        return Err(format!(
            "cannot write {}: folder {} does not exist",
            path.display(),
            dir.display()
        ));
    }
    // Probe with a temporary file: permissions alone do not tell (root, read-only mounts).
    tempfile::NamedTempFile::new_in(dir)
        .map(drop)
        .map_err(|e| format!("cannot write {}: {e}", path.display()))
}

fn parent_dir(path: &Path) -> &Path {
    match path.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => Path::new("."),
    }
}

/// Write `bytes` to `path` atomically (temporary file in the same folder, then rename).
pub fn write_atomic(
    path: &Path,
    write: impl FnOnce(&mut dyn Write) -> std::io::Result<()>,
) -> Result<(), String> {
    let err = |e: &dyn std::fmt::Display| format!("cannot write {}: {e}", path.display());
    let dir = parent_dir(path);
    let mut tmp = tempfile::Builder::new()
        .prefix(".sdf-")
        .suffix(".tmp")
        .tempfile_in(dir)
        .map_err(|e| err(&e))?;
    {
        let mut w = std::io::BufWriter::new(tmp.as_file_mut());
        write(&mut w).map_err(|e| err(&e))?;
        w.flush().map_err(|e| err(&e))?;
    }
    tmp.as_file().sync_all().map_err(|e| err(&e))?;
    // Temporary files are created private (0600); the result is an ordinary file.
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        tmp.as_file()
            .set_permissions(std::fs::Permissions::from_mode(0o644))
            .map_err(|e| err(&e))?;
    }
    tmp.persist(path).map_err(|e| err(&e.error))?;
    Ok(())
}

/// Encode `frame` as an 8-bit RGB PNG and write it atomically to `path`.
pub fn write_png_atomic(path: &Path, frame: &Frame) -> Result<(), String> {
    let rgb = frame.to_rgb8();
    write_atomic(path, |w| {
        PngEncoder::new(w)
            .write_image(&rgb, frame.width, frame.height, ExtendedColorType::Rgb8)
            .map_err(std::io::Error::other)
    })
}

/// Write `stats` as pretty JSON to `path`, or to stdout when `path` is `-`.
pub fn write_stats(path: &Path, stats: &FrameStats) -> Result<(), String> {
    let json =
        serde_json::to_string_pretty(stats).map_err(|e| format!("cannot encode stats: {e}"))?;
    if path == Path::new("-") {
        println!("{json}");
        return Ok(());
    }
    write_atomic(path, |w| writeln!(w, "{json}"))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unwritable_paths_are_clear_errors_and_leave_nothing() {
        let dir = tempfile::tempdir().unwrap();
        let missing = dir.path().join("no/such/folder/out.png");
        let e = check_writable(&missing).unwrap_err();
        assert!(e.contains("does not exist"), "{e}");
        let e = check_writable(dir.path()).unwrap_err();
        assert!(e.contains("folder"), "{e}");
        let frame = Frame::new(4, 3);
        assert!(write_png_atomic(&missing, &frame).is_err());
        let ok = dir.path().join("ok.png");
        write_png_atomic(&ok, &frame).unwrap();
        let names: Vec<_> = std::fs::read_dir(dir.path())
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(
            names,
            vec![std::ffi::OsString::from("ok.png")],
            "no temporary file left behind"
        );
        let img = image::open(&ok).unwrap();
        assert_eq!((img.width(), img.height()), (4, 3));
    }
}
