//! Solutions of ch06-1 (smooth union) and ch06-2 (subtraction).

/// ch06-1: `min(a, b) - h² k / 4` with `h = max(k - |a - b|, 0) / k`; sharp for `k <= 0`.
#[must_use]
pub fn smooth_union(a: f32, b: f32, k: f32) -> f32 {
    if k.is_nan() || k <= 0.0 || k.is_infinite() {
        return a.min(b);
    }
    let h = (k - (a - b).abs()).max(0.0) / k;
    a.min(b) - h * h * k * 0.25
}

/// ch06-2: `max(keep, -remove)`: `keep` with `remove` cut out.
#[must_use]
pub fn subtract(keep: f32, remove: f32) -> f32 {
    keep.max(-remove)
}
