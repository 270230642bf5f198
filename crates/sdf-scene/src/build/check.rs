//! Value checks: each returns the value or an error naming the field and the accepted range.

use glam::Vec3;

use super::MAX_COORD;
use crate::error::SceneError;
use crate::format::V3;

pub(super) type R<T> = Result<T, SceneError>;

pub(super) fn err<T>(path: &str, msg: impl Into<String>) -> R<T> {
    Err(SceneError::field(path, msg))
}

pub(super) fn v3(v: V3) -> Vec3 {
    Vec3::new(v.0, v.1, v.2)
}

pub(super) fn join(path: &str, field: &str) -> String {
    if path.is_empty() {
        field.to_string()
    } else {
        format!("{path}.{field}")
    }
}

/// A finite number within ±[`MAX_COORD`].
pub(super) fn finite(path: &str, v: f32) -> R<f32> {
    if !v.is_finite() {
        return err(path, format!("must be a finite number, got {v}"));
    }
    if v.abs() > MAX_COORD {
        return err(path, format!("must be within ±{MAX_COORD:e}, got {v}"));
    }
    Ok(v)
}

/// A size: `> 0`, finite, at most [`MAX_COORD`].
pub(super) fn positive(path: &str, v: f32) -> R<f32> {
    finite(path, v)?;
    if !(v > 0.0) {
        return err(path, format!("must be > 0, got {v}"));
    }
    Ok(v)
}

/// `>= 0`, finite, at most [`MAX_COORD`].
pub(super) fn non_negative(path: &str, v: f32) -> R<f32> {
    finite(path, v)?;
    if !(v >= 0.0) {
        return err(path, format!("must be >= 0, got {v}"));
    }
    Ok(v)
}

pub(super) fn in_range(path: &str, v: f32, lo: f32, hi: f32) -> R<f32> {
    if !(v >= lo && v <= hi) {
        return err(path, format!("must be in [{lo}, {hi}], got {v}"));
    }
    Ok(v)
}

pub(super) fn point(path: &str, v: V3) -> R<Vec3> {
    for (i, c) in [v.0, v.1, v.2].into_iter().enumerate() {
        finite(&format!("{path}[{i}]"), c)?;
    }
    Ok(v3(v))
}

pub(super) fn sizes(path: &str, v: V3) -> R<Vec3> {
    for (i, c) in [v.0, v.1, v.2].into_iter().enumerate() {
        positive(&format!("{path}[{i}]"), c)?;
    }
    Ok(v3(v))
}

pub(super) fn colour(path: &str, v: V3) -> R<Vec3> {
    for (i, c) in [v.0, v.1, v.2].into_iter().enumerate() {
        non_negative(&format!("{path}[{i}]"), c)?;
    }
    Ok(v3(v))
}

pub(super) fn unit_dir(path: &str, v: V3) -> R<Vec3> {
    let d = point(path, v)?;
    match d.try_normalize() {
        Some(n) => Ok(n),
        None => err(path, "must be a non-zero direction"),
    }
}
