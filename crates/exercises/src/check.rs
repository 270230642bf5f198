//! What a check says: right or wrong, with the sample or pixel that is off, expected against
//! got and by how much.

use std::cell::RefCell;
use std::panic::{catch_unwind, AssertUnwindSafe};

use glam::{DVec3, Vec3};

/// The verdict of one check.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Verdict {
    /// Every sample and pixel within tolerance.
    Right,
    /// Something is off; the message says what.
    Wrong,
    /// The code panicked (`todo!()`, an index out of bounds...): not implemented yet.
    NotImplemented,
}

/// The outcome of a check: the verdict and a message for the participant.
#[derive(Clone, Debug, PartialEq)]
pub struct Report {
    /// Right, wrong or not implemented.
    pub verdict: Verdict,
    /// What was compared (when right) or what is off (otherwise), one finding per line.
    pub message: String,
}

impl Report {
    /// A passing report.
    #[must_use]
    pub fn right(message: impl Into<String>) -> Report {
        Report {
            verdict: Verdict::Right,
            message: message.into(),
        }
    }

    /// A failing report.
    #[must_use]
    pub fn wrong(message: impl Into<String>) -> Report {
        Report {
            verdict: Verdict::Wrong,
            message: message.into(),
        }
    }

    /// True when the verdict is [`Verdict::Right`].
    #[must_use]
    pub fn passed(&self) -> bool {
        self.verdict == Verdict::Right
    }

    /// Combine findings: right only when every part is right; the messages are joined.
    #[must_use]
    pub fn all(parts: Vec<Result<String, String>>) -> Report {
        let failed: Vec<&String> = parts.iter().filter_map(|p| p.as_ref().err()).collect();
        if failed.is_empty() {
            let ok: Vec<&String> = parts.iter().filter_map(|p| p.as_ref().ok()).collect();
            Report::right(join(&ok))
        } else {
            Report::wrong(join(&failed))
        }
    }
}

fn join(lines: &[&String]) -> String {
    lines
        .iter()
        .map(|s| s.as_str())
        .collect::<Vec<_>>()
        .join("\n")
}

thread_local! {
    static LAST_PANIC: RefCell<Option<String>> = const { RefCell::new(None) };
}

/// Replace the panic hook by one that prints nothing and remembers where the panic happened,
/// so [`guarded`] can report it in one line (the `exercises` binary calls this once).
pub fn quiet_panics() {
    std::panic::set_hook(Box::new(|info| {
        let at = info
            .location()
            .map(|l| format!(" at {}:{}", l.file(), l.line()))
            .unwrap_or_default();
        LAST_PANIC.with(|p| *p.borrow_mut() = Some(at));
    }));
}

/// Run `check`; a panic inside it becomes a [`Verdict::NotImplemented`] report with the panic
/// message (and its location when [`quiet_panics`] is installed), never a crash.
#[must_use]
pub fn guarded(check: impl FnOnce() -> Report) -> Report {
    guarded_value(check).unwrap_or_else(|message| Report {
        verdict: Verdict::NotImplemented,
        message,
    })
}

/// Run `f`; a panic inside it becomes `Err("not implemented yet: the code panicked ...")`.
pub fn guarded_value<T>(f: impl FnOnce() -> T) -> Result<T, String> {
    LAST_PANIC.with(|p| *p.borrow_mut() = None);
    catch_unwind(AssertUnwindSafe(f)).map_err(|payload| {
        let text = payload
            .downcast_ref::<&str>()
            .map(|s| (*s).to_string())
            .or_else(|| payload.downcast_ref::<String>().cloned())
            .unwrap_or_else(|| "(no message)".to_string());
        let at = LAST_PANIC
            .with(|p| p.borrow_mut().take())
            .unwrap_or_default();
        format!("not implemented yet: the code panicked{at}: {text}")
    })
}

/// Collects samples `got` against `expected` and reports the worst one.
#[derive(Debug)]
pub struct Samples {
    tolerance: f64,
    total: usize,
    bad: usize,
    worst: Option<(f64, String)>,
}

impl Samples {
    /// A collector that accepts samples off by at most `tolerance`.
    #[must_use]
    pub fn new(tolerance: f64) -> Samples {
        Samples {
            tolerance,
            total: 0,
            bad: 0,
            worst: None,
        }
    }

    fn record(&mut self, off: f64, describe: impl FnOnce(f64) -> String) {
        self.total += 1;
        // NaN is off by infinity.
        let off = if off.is_nan() { f64::INFINITY } else { off };
        if off > self.tolerance {
            self.bad += 1;
            if self.worst.as_ref().map_or(true, |(w, _)| off > *w) {
                self.worst = Some((off, describe(off)));
            }
        }
    }

    /// A scalar sample: `call` is how it was computed, e.g. `sd_torus((1.2, 0.3, 0.0), R=1, r=0.25)`.
    pub fn scalar(&mut self, call: impl FnOnce() -> String, got: f32, expected: f64) {
        let off = (f64::from(got) - expected).abs();
        self.record(off, |off| {
            format!(
                "{} = {}, expected {} (off by {})",
                call(),
                num(f64::from(got)),
                num(expected),
                num(off)
            )
        });
    }

    /// A vector sample; off is the length of the difference.
    pub fn vector(&mut self, call: impl FnOnce() -> String, got: Vec3, expected: DVec3) {
        let off = (got.as_dvec3() - expected).length();
        self.record(off, |off| {
            format!(
                "{} = {}, expected {} (off by {})",
                call(),
                vec3(got.as_dvec3()),
                vec3(expected),
                num(off)
            )
        });
    }

    /// A sample that is right or wrong, with its own description of what is wrong.
    pub fn truth(&mut self, ok: bool, describe: impl FnOnce() -> String) {
        self.record(if ok { 0.0 } else { f64::INFINITY }, |_| describe());
    }

    /// `Ok` with a summary when every sample is within tolerance, else `Err` with the worst
    /// sample, how many were off, and `hint`.
    pub fn finish(self, what: &str, hint: &str) -> Result<String, String> {
        match self.worst {
            None if self.tolerance == 0.0 => {
                Ok(format!("{what}: all {} samples right", self.total))
            }
            None => Ok(format!(
                "{what}: all {} samples within {}",
                self.total,
                num(self.tolerance)
            )),
            Some((_, worst)) if self.tolerance == 0.0 => Err(format!(
                "{what}: {worst}; {} of {} samples wrong\n  hint: {hint}",
                self.bad, self.total
            )),
            Some((_, worst)) => Err(format!(
                "{what}: {worst}; {} of {} samples off by more than {}\n  hint: {hint}",
                self.bad,
                self.total,
                num(self.tolerance)
            )),
        }
    }
}

/// A number with 4 significant digits, or the special value's name.
#[must_use]
pub fn num(x: f64) -> String {
    if x.is_nan() {
        "NaN".into()
    } else if x.is_infinite() {
        if x > 0.0 { "inf" } else { "-inf" }.into()
    } else if x == 0.0 {
        "0".into()
    } else if x.abs() >= 1e-3 && x.abs() < 1e5 {
        let digits = (3 - x.abs().log10().floor() as i32).max(0) as usize;
        let s = format!("{x:.digits$}");
        if s.contains('.') {
            s.trim_end_matches('0').trim_end_matches('.').to_string()
        } else {
            s
        }
    } else {
        let s = format!("{x:.3e}");
        match s.split_once('e') {
            Some((m, e)) if m.contains('.') => {
                format!("{}e{e}", m.trim_end_matches('0').trim_end_matches('.'))
            }
            _ => s,
        }
    }
}

/// `(x, y, z)` with [`num`] for each component.
#[must_use]
pub fn vec3(v: DVec3) -> String {
    format!("({}, {}, {})", num(v.x), num(v.y), num(v.z))
}

/// `(x, y)` with [`num`] for each component.
#[must_use]
pub fn vec2(x: f32, y: f32) -> String {
    format!("({}, {})", num(f64::from(x)), num(f64::from(y)))
}

/// FNV-1a (64 bit) of `text` with `\r\n` read as `\n`: the fingerprint of a pristine
/// starting point in `pristine-hashes.txt`.
#[must_use]
pub fn fingerprint(text: &str) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    let bytes = text.as_bytes();
    for (i, &b) in bytes.iter().enumerate() {
        if b == b'\r' && bytes.get(i + 1) == Some(&b'\n') {
            continue;
        }
        h ^= u64::from(b);
        h = h.wrapping_mul(0x0000_0100_0000_01b3);
    }
    h
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_print_short() {
        assert_eq!(num(0.110_63), "0.1106");
        assert_eq!(num(0.5), "0.5");
        assert_eq!(num(0.389_4), "0.3894");
        assert_eq!(num(12.0), "12");
        assert_eq!(num(f64::NAN), "NaN");
        assert_eq!(num(1e-4), "1e-4");
        assert_eq!(num(2.5e-5), "2.5e-5");
    }

    #[test]
    fn a_nan_sample_is_off() {
        let mut s = Samples::new(1e-3);
        s.scalar(|| "f(0)".into(), f32::NAN, 1.0);
        let e = s.finish("f", "h").unwrap_err();
        assert!(e.contains("f(0) = NaN, expected 1 (off by inf)"), "{e}");
    }

    #[test]
    fn fingerprints_ignore_crlf() {
        assert_eq!(fingerprint("a\r\nb\n"), fingerprint("a\nb\n"));
        assert_ne!(fingerprint("a\nb\n"), fingerprint("a\nc\n"));
    }
}
