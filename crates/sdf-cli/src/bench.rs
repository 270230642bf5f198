//! `sdf bench`: render chapter scenes headless for N frames and print what a frame costs.
//!
//! Each chapter is built from its default flags (as `cargo run -p NAME` would), rendered once
//! to warm up, then `--frames` times; the table gives the median. The machine is shared and
//! noisy: compare variants in one run, interleaved, and quote medians.

use std::time::Instant;

use clap::{Args, Parser};
use sdf_app::{Chapter, Counters, Frame, FrameContext};
use serde::Serialize;

/// Every chapter `sdf bench` knows, in order, and `basic-objects`: the target
/// scene (chapter 4's basic objects, Blinn-Phong, one point light with a hard shadow).
pub const CHAPTERS: [&str; 14] = [
    "ch01-2d",
    "ch02-3d",
    "basic-objects",
    "ch03-lighting",
    "ch04-shadows",
    "ch05-reflections",
    "ch06-booleans",
    "ch07-terrain",
    "ch08-domain",
    "ch09-occlusion",
    "ch10-antialiasing",
    "ch11-camera-effects",
    "ch12-clouds",
    "ch13-materials",
];

/// Flags of `sdf bench`.
#[derive(Args, Debug)]
pub struct BenchArgs {
    /// Chapters to measure (default: all): ch01-2d, ch02-3d, basic-objects (chapter 4 with
    /// hard shadows), ch03-lighting, ch04-shadows, ch05-reflections, ch06-booleans,
    /// ch07-terrain, ch08-domain, ch09-occlusion, ch10-antialiasing, ch11-camera-effects,
    /// ch12-clouds, ch13-materials.
    scenes: Vec<String>,
    /// Frames to time per chapter (after one warm-up frame).
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u32).range(1..=10_000))]
    frames: u32,
    /// Image width in pixels.
    #[arg(long, default_value_t = 640, value_parser = clap::value_parser!(u32).range(1..=8192))]
    width: u32,
    /// Image height in pixels.
    #[arg(long, default_value_t = 360, value_parser = clap::value_parser!(u32).range(1..=8192))]
    height: u32,
    /// Render threads (default: all cores), to measure scaling.
    #[arg(long, value_parser = clap::value_parser!(u16).range(1..=1024))]
    threads: Option<u16>,
    /// Print a JSON list of rows instead of a table.
    #[arg(long)]
    json: bool,
    /// Skip the textbook frames (every fast path off: ray by ray, whole scene) that give the
    /// speedup column.
    #[arg(long)]
    no_textbook: bool,
    /// Chapter flags after `--`, given to every named chapter as if on its command line
    /// (`sdf bench ch12-clouds -- --step 0.5`): what a knob of the chapter costs.
    #[arg(last = true, value_name = "CHAPTER FLAGS")]
    chapter_flags: Vec<String>,
}

/// One row of the table.
#[derive(Serialize, Debug, Clone, PartialEq)]
pub struct BenchRow {
    /// Chapter name.
    pub scene: String,
    /// Frames per second at the median frame time.
    pub fps: f64,
    /// Median milliseconds per frame.
    pub ms_median: f64,
    /// Fastest frame.
    pub ms_min: f64,
    /// Slowest frame.
    pub ms_max: f64,
    /// Rays of every kind (primary, shadow, reflection) per second, in millions.
    pub mrays_per_s: f64,
    /// SDF evaluations per second, in millions.
    pub mevals_per_s: f64,
    /// Mean primary steps per pixel.
    pub steps_per_px: f64,
    /// SDF evaluations per pixel.
    pub evals_per_px: f64,
    /// Render threads.
    pub threads: usize,
    /// Image size.
    pub width: u32,
    /// Image size.
    pub height: u32,
    /// Frames timed.
    pub frames: u32,
    /// Median milliseconds per frame with every fast path off (the textbook loop), timed
    /// interleaved with the fast frames; `None` with `--no-textbook`.
    pub textbook_ms: Option<f64>,
    /// `textbook_ms / ms_median`.
    pub speedup: Option<f64>,
    /// The chapter flags the row was measured with (empty: the chapter's defaults).
    pub flags: Vec<String>,
}

/// Run `sdf bench`.
pub fn run(args: &BenchArgs) -> Result<(), String> {
    let names: Vec<&str> = if args.scenes.is_empty() {
        CHAPTERS.to_vec()
    } else {
        args.scenes.iter().map(String::as_str).collect()
    };
    for n in &names {
        if !CHAPTERS.contains(n) {
            return Err(format!(
                "unknown chapter `{n}`; known: {}",
                CHAPTERS.join(", ")
            ));
        }
    }
    if let Some(n) = args.threads {
        rayon::ThreadPoolBuilder::new()
            .num_threads(usize::from(n))
            .build_global()
            .map_err(|e| format!("cannot start {n} render threads: {e}"))?;
    }
    let threads = rayon::current_num_threads();
    let mut rows = Vec::new();
    for name in names {
        let row = bench_named(name, args)?;
        if !args.json {
            eprintln!("{name}: {:.1} ms", row.ms_median);
        }
        rows.push(BenchRow { threads, ..row });
    }
    if args.json {
        println!(
            "{}",
            serde_json::to_string_pretty(&rows).map_err(|e| e.to_string())?
        );
    } else {
        print_table(&rows);
    }
    Ok(())
}

fn size_flags(args: &BenchArgs) -> [String; 4] {
    [
        "--width".into(),
        args.width.to_string(),
        "--height".into(),
        args.height.to_string(),
    ]
}

/// Build chapter `name` from its default flags at the bench's size and measure it.
fn bench_named(name: &str, args: &BenchArgs) -> Result<BenchRow, String> {
    let mut argv = vec![name.to_string()];
    argv.extend(size_flags(args));
    argv.extend(args.chapter_flags.iter().cloned());
    macro_rules! chapter {
        ($krate:ident, $ty:ident) => {{
            let a = $krate::Args::try_parse_from(&argv)
                .map_err(|e| format!("{name}: {}", e.to_string().trim_end()))?;
            measure(name, $krate::$ty::new(&a)?, args)
        }};
    }
    if name == "basic-objects" {
        argv[0] = "ch04-shadows".into();
        argv.extend(["--shadows".to_string(), "hard".to_string()]);
    }
    Ok(match name {
        "ch01-2d" => chapter!(ch01_2d, Basics2d),
        "ch02-3d" => chapter!(ch02_3d, BasicObjectsChapter),
        "basic-objects" => chapter!(ch04_shadows, Demo),
        "ch03-lighting" => chapter!(ch03_lighting, Demo),
        "ch04-shadows" => chapter!(ch04_shadows, Demo),
        "ch05-reflections" => chapter!(ch05_reflections, Demo),
        "ch06-booleans" => chapter!(ch06_booleans, Demo),
        "ch07-terrain" => chapter!(ch07_terrain, Demo),
        "ch08-domain" => chapter!(ch08_domain, Demo),
        "ch09-occlusion" => chapter!(ch09_occlusion, Demo),
        "ch10-antialiasing" => chapter!(ch10_antialiasing, Demo),
        "ch11-camera-effects" => chapter!(ch11_camera_effects, Demo),
        "ch12-clouds" => chapter!(ch12_clouds, Demo),
        "ch13-materials" => chapter!(ch13_materials, Demo),
        other => return Err(format!("unknown chapter `{other}`")),
    })
}

/// Render `chapter` once to warm up, then `args.frames` times at time 0; summarise.
///
/// One measurement runs at a time in a process: the textbook switch
/// ([`sdf_core::accel::set_textbook`]) is process-wide, so a second measurement running
/// alongside would render its fast frames with the fast paths off (and the two would share the
/// cores anyway, which spoils both timings).
fn measure<C: Chapter>(name: &str, mut chapter: C, args: &BenchArgs) -> BenchRow {
    static ONE_AT_A_TIME: std::sync::Mutex<()> = std::sync::Mutex::new(());
    // A measurement that panicked may have left the switch on: start from the fast paths.
    let _turn = ONE_AT_A_TIME
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    sdf_core::accel::set_textbook(false);
    let mut frame = Frame::new(args.width, args.height);
    let ctx = FrameContext {
        time: 0.0,
        heat_map: false,
        mouse: None,
    };
    let _ = chapter.render(&mut frame, &ctx);
    let mut ms = Vec::with_capacity(args.frames as usize);
    let mut textbook = Vec::with_capacity(args.frames as usize);
    let mut counters = Counters::default();
    // Fast and textbook frames alternate, so a noisy neighbour slows both alike.
    for _ in 0..args.frames {
        let start = Instant::now();
        counters = chapter.render(&mut frame, &ctx);
        ms.push(start.elapsed().as_secs_f64() * 1e3);
        if !args.no_textbook {
            sdf_core::accel::set_textbook(true);
            let start = Instant::now();
            let _ = chapter.render(&mut frame, &ctx);
            textbook.push(start.elapsed().as_secs_f64() * 1e3);
            sdf_core::accel::set_textbook(false);
        }
    }
    ms.sort_by(f64::total_cmp);
    textbook.sort_by(f64::total_cmp);
    let median = ms[ms.len() / 2];
    let textbook_ms = textbook.get(textbook.len() / 2).copied();
    let pixels = f64::from(args.width) * f64::from(args.height);
    let rays = (counters.primary_rays + counters.shadow_rays + counters.reflection_rays) as f64;
    let seconds = median / 1e3;
    BenchRow {
        scene: name.to_string(),
        fps: 1e3 / median,
        ms_median: median,
        ms_min: ms[0],
        ms_max: ms[ms.len() - 1],
        mrays_per_s: rays / seconds / 1e6,
        mevals_per_s: counters.sdf_evals as f64 / seconds / 1e6,
        steps_per_px: counters.steps_mean(),
        evals_per_px: counters.sdf_evals as f64 / pixels,
        threads: rayon::current_num_threads(),
        width: args.width,
        height: args.height,
        frames: args.frames,
        textbook_ms,
        speedup: textbook_ms.map(|t| t / median),
        flags: args.chapter_flags.clone(),
    }
}

fn print_table(rows: &[BenchRow]) {
    println!(
        "{:<18} {:>8} {:>9} {:>9} {:>9} {:>10} {:>9} {:>9} {:>10} {:>8}",
        "scene",
        "fps",
        "ms",
        "min ms",
        "Mrays/s",
        "Mevals/s",
        "steps/px",
        "evals/px",
        "textbook",
        "speedup"
    );
    for r in rows {
        let (tb, sp) = match (r.textbook_ms, r.speedup) {
            (Some(t), Some(s)) => (format!("{t:.2}"), format!("{s:.1}x")),
            _ => ("-".into(), "-".into()),
        };
        println!(
            "{:<18} {:>8.1} {:>9.2} {:>9.2} {:>9.2} {:>10.1} {:>9.1} {:>9.1} {:>10} {:>8}",
            r.scene,
            r.fps,
            r.ms_median,
            r.ms_min,
            r.mrays_per_s,
            r.mevals_per_s,
            r.steps_per_px,
            r.evals_per_px,
            tb,
            sp
        );
    }
    if let Some(r) = rows.first() {
        println!(
            "{}x{}, {} threads, median of {} frames after one warm-up; textbook = every fast path off (ray by ray, whole scene), frames interleaved",
            r.width, r.height, r.threads, r.frames
        );
        if !r.flags.is_empty() {
            println!("chapter flags: {}", r.flags.join(" "));
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_chapter_is_known_and_measured() {
        let args =
            BenchArgs::parse_from_for_test(&["--frames", "1", "--width", "32", "--height", "18"]);
        for name in CHAPTERS {
            let row = bench_named(name, &args).unwrap();
            assert_eq!(row.scene, name);
            assert!(row.fps > 0.0 && row.fps.is_finite(), "{row:?}");
            assert!(row.ms_min <= row.ms_median && row.ms_median <= row.ms_max);
            assert!(row.evals_per_px > 0.0);
            let speedup = row.speedup.expect("textbook frames are timed by default");
            assert!(speedup > 0.0 && speedup.is_finite(), "{row:?}");
        }
        assert!(bench_named("ch99", &args).is_err());
    }

    #[test]
    fn chapter_flags_reach_the_chapter_and_bad_ones_are_named() {
        let base = [
            "--frames",
            "1",
            "--width",
            "32",
            "--height",
            "18",
            "--no-textbook",
        ];
        let plain = BenchArgs::parse_from_for_test(&base);
        let flagged =
            BenchArgs::parse_from_for_test(&[&base[..], &["--", "--dof-samples", "2"]].concat());
        let (a, b) = (
            bench_named("ch11-camera-effects", &plain).unwrap(),
            bench_named("ch11-camera-effects", &flagged).unwrap(),
        );
        assert_eq!(b.flags, ["--dof-samples", "2"]);
        // Two lens rays per pixel instead of six: fewer evaluations.
        assert!(
            b.evals_per_px < a.evals_per_px,
            "{} {}",
            b.evals_per_px,
            a.evals_per_px
        );
        let bad =
            BenchArgs::parse_from_for_test(&[&base[..], &["--", "--dof-samples", "x"]].concat());
        let e = bench_named("ch11-camera-effects", &bad).unwrap_err();
        assert!(
            e.starts_with("ch11-camera-effects: ") && e.contains("--dof-samples"),
            "{e}"
        );
        let unknown = BenchArgs::parse_from_for_test(&[&base[..], &["--", "--step", "1"]].concat());
        assert!(bench_named("ch02-3d", &unknown)
            .unwrap_err()
            .contains("--step"));
    }

    impl BenchArgs {
        fn parse_from_for_test(flags: &[&str]) -> BenchArgs {
            #[derive(Parser)]
            struct Wrap {
                #[command(flatten)]
                b: BenchArgs,
            }
            let mut argv = vec!["bench"];
            argv.extend_from_slice(flags);
            Wrap::parse_from(argv).b
        }
    }
}
