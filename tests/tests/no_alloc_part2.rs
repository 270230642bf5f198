//! Chapters 8, 9, 10 and 13 (domain operators, occlusion, antialiasing, procedural materials)
//! allocate nothing per frame either: their packet paths (the domain forms, AO and AA in
//! packets, Cook-Torrance and the patterns in lanes) keep everything on the stack or in the
//! chapter's buffers. The counting allocator of `no_alloc.rs`, in a binary of its own (the
//! counter is global). Chapter 1 is not here: its tiny-skia overlay builds its paths and panel
//! text anew each frame (a few small blocks, freed again; its memory stays flat).

use sdf_tests::alloc::{assert_chapters_allocate_nothing, per_frame, Counting};

#[global_allocator]
static GLOBAL: Counting = Counting;

fn parse<A: clap::Parser>(name: &str) -> A {
    A::parse_from([name, "--width", "160", "--height", "90"])
}

#[test]
fn part_two_chapters_render_without_allocating() {
    assert_chapters_allocate_nothing(|| {
        let ch08 = ch08_domain::Demo::new(&parse("ch08-domain")).unwrap();
        let ch09 = ch09_occlusion::Demo::new(&parse("ch09-occlusion")).unwrap();
        let ch10 = ch10_antialiasing::Demo::new(&parse("ch10-antialiasing")).unwrap();
        let ch13 = ch13_materials::Demo::new(&parse("ch13-materials")).unwrap();
        [
            ("ch08-domain", per_frame(ch08, 20)),
            ("ch09-occlusion", per_frame(ch09, 20)),
            ("ch10-antialiasing", per_frame(ch10, 20)),
            ("ch13-materials", per_frame(ch13, 20)),
        ]
    });
}
