//! Axes: value-to-pixel mapping and tick generation (log decades, nice linear steps).

/// Values beyond this magnitude on a linear axis are skipped, so spans stay finite.
pub(super) const LINEAR_LIMIT: f64 = 1e300;

/// One axis after ranging: the range in axis space (log10 of the value on a log axis) and
/// the major ticks as (axis-space position, label).
#[derive(Clone, Debug)]
pub(super) struct Axis {
    pub(super) log: bool,
    pub(super) lo: f64,
    pub(super) hi: f64,
    pub(super) ticks: Vec<(f64, String)>,
    /// Minor tick positions (axis space), unlabelled; the 2..9 multiples on log axes.
    pub(super) minor: Vec<f64>,
}

impl Axis {
    /// `v` in axis space, or `None` when it cannot be shown on this axis.
    pub(super) fn to_axis(log: bool, v: f64) -> Option<f64> {
        if !v.is_finite() {
            None
        } else if log {
            (v > 0.0).then(|| v.log10()).filter(|t| t.is_finite())
        } else {
            (v.abs() <= LINEAR_LIMIT).then_some(v)
        }
    }

    /// The axis covering axis-space values `ts` (any may be absent: empty data is padded).
    pub(super) fn new(log: bool, ts: impl Iterator<Item = f64>) -> Axis {
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        for t in ts {
            lo = lo.min(t);
            hi = hi.max(t);
        }
        if lo > hi {
            // No data: one decade, or the unit interval.
            (lo, hi) = (0.0, 1.0);
        } else if hi - lo <= 1e-12 * lo.abs().max(hi.abs()).max(1e-300) {
            let pad = if log {
                0.5
            } else if lo == 0.0 {
                1.0
            } else {
                0.1 * lo.abs()
            };
            (lo, hi) = (lo - pad, hi + pad);
        }
        if log {
            let (lo, hi, ticks, minor) = log_ticks(lo, hi);
            Axis {
                log,
                lo,
                hi,
                ticks,
                minor,
            }
        } else {
            let (lo, hi, ticks) = linear_ticks(lo, hi);
            Axis {
                log,
                lo,
                hi,
                ticks,
                minor: Vec::new(),
            }
        }
    }

    /// Fraction `[0, 1]` along the axis of axis-space value `t`.
    pub(super) fn frac(&self, t: f64) -> f64 {
        let span = self.hi - self.lo;
        if span > 0.0 && span.is_finite() {
            (t - self.lo) / span
        } else {
            0.5
        }
    }
}

/// Decade ticks covering log10-range `[lo, hi]`: the range snapped out to whole decades (in
/// steps of several decades when the range is huge), the labelled ticks and the minor ticks.
pub(super) fn log_ticks(lo: f64, hi: f64) -> (f64, f64, Vec<(f64, String)>, Vec<f64>) {
    let lo = lo.floor().clamp(-400.0, 400.0);
    let hi = hi.ceil().clamp(-400.0, 400.0).max(lo + 1.0);
    let decades = (hi - lo) as i64;
    let step = (decades + 9) / 10; // at most ~10 labelled decades
    let (first, last) = (lo as i64, hi as i64);
    let first = first.div_euclid(step) * step;
    let last = (last + step - 1).div_euclid(step) * step;
    let ticks = (first..=last)
        .step_by(step as usize)
        .map(|e| (e as f64, decade_label(e)))
        .collect();
    let minor = if step == 1 && decades <= 8 {
        (first..last)
            .flat_map(|e| (2..10).map(move |m| e as f64 + f64::from(m).log10()))
            .collect()
    } else {
        Vec::new()
    };
    (first as f64, last as f64, ticks, minor)
}

/// `10^e` written compactly: `0.01`, `0.1`, `1`, `10`, `100`, `1000`, otherwise `1e-3`.
pub(super) fn decade_label(e: i64) -> String {
    match e {
        -2 => "0.01".into(),
        -1 => "0.1".into(),
        0..=3 => 10u32.pow(e as u32).to_string(),
        _ => format!("1e{e}"),
    }
}

/// 4–6 round ticks covering `[lo, hi]`: the range snapped out to the ticks, and the ticks.
pub(super) fn linear_ticks(lo: f64, hi: f64) -> (f64, f64, Vec<(f64, String)>) {
    let span = hi - lo;
    let mut best: Option<(f64, i64, i64)> = None; // (step, first index, last index)
    let mut best_score = f64::INFINITY;
    if span > 0.0 && span.is_finite() {
        let e0 = span.log10().floor() as i32;
        for e in (e0 - 2)..=(e0 + 1) {
            for m in [1.0, 2.0, 2.5, 5.0] {
                let step = m * 10f64.powi(e);
                if !(step > 0.0 && step.is_finite()) {
                    continue;
                }
                let (a, b) = ((lo / step).floor(), (hi / step).ceil());
                let n = b - a + 1.0;
                if !(4.0..=6.0).contains(&n) {
                    continue;
                }
                // Prefer 5 ticks, then the tightest fit, then 1/2/5 over 2.5.
                let waste = (b - a) * step / span - 1.0;
                let score = (n - 5.0).abs() + waste + if m == 2.5 { 1.5 } else { 0.0 };
                if score < best_score {
                    best_score = score;
                    best = Some((step, a as i64, b as i64));
                }
            }
        }
    }
    let Some((step, a, b)) = best else {
        // Cannot happen for a finite positive span; draw the ends alone.
        return (
            lo,
            hi,
            vec![(lo, fmt_num(lo, span)), (hi, fmt_num(hi, span))],
        );
    };
    let ticks = (a..=b)
        .map(|i| {
            let v = i as f64 * step;
            (v, fmt_num(v, step))
        })
        .collect();
    (a as f64 * step, b as f64 * step, ticks)
}

/// `v` with as many decimals as tick spacing `step` needs; exponent form for huge or tiny.
pub(super) fn fmt_num(v: f64, step: f64) -> String {
    if v == 0.0 || !v.is_finite() {
        return if v.is_finite() {
            "0".into()
        } else {
            "?".into()
        };
    }
    let mag = v.abs();
    if mag >= 1e6 || step < 1e-4 {
        // Mantissa with enough digits to tell neighbouring ticks apart.
        let e = mag.log10().floor();
        let digits = (e - step.log10().floor()).clamp(0.0, 6.0) as usize;
        let s = format!("{:.*e}", digits, v);
        return tidy_exp(&s);
    }
    let mut decimals = (-step.log10().floor()).max(0.0) as usize;
    // 2.5-style steps need one more digit.
    let scaled = step / 10f64.powi(step.log10().floor() as i32);
    if (scaled - 2.5).abs() < 1e-9 {
        decimals += 1;
    }
    let s = format!("{:.*}", decimals.min(8), v);
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        "0".into()
    } else {
        s
    }
}

/// `1.50e3` → `1.5e3`, `2.00e-5` → `2e-5`.
pub(super) fn tidy_exp(s: &str) -> String {
    match s.split_once('e') {
        Some((m, e)) if m.contains('.') => {
            let m = m.trim_end_matches('0').trim_end_matches('.');
            format!("{m}e{e}")
        }
        _ => s.to_string(),
    }
}
