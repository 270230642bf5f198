//! Chapters 11 and 12's packet paths (lens rays in packets, the clouds' lockstep march with
//! its queue of dense samples) allocate nothing per frame: everything lives on the stack or in
//! the chapter's buffers. The counting allocator of `no_alloc.rs`, in a binary of its own
//! (the counter is global).

use sdf_tests::alloc::{assert_chapters_allocate_nothing, per_frame, Counting};

#[global_allocator]
static GLOBAL: Counting = Counting;

fn parse<A: clap::Parser>(name: &str) -> A {
    A::parse_from([name, "--width", "160", "--height", "90"])
}

#[test]
fn depth_of_field_and_cloud_packets_render_without_allocating() {
    assert_chapters_allocate_nothing(|| {
        let ch11 = ch11_camera_effects::Demo::new(&parse("ch11-camera-effects")).unwrap();
        let ch12 = ch12_clouds::Demo::new(&parse("ch12-clouds")).unwrap();
        [
            ("ch11-camera-effects", per_frame(ch11, 10)),
            ("ch12-clouds", per_frame(ch12, 10)),
        ]
    });
}
