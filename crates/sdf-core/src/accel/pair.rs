//! Two packets through a layout at once ([`march2_layout_lanes_x8`]): a packet march is one
//! dependent chain (each step's point waits for the last step's distance), so two
//! independent packets stepped in turn keep the core busy where one leaves it waiting.

use super::{layout_pieces_x8, march_segments, Layout, RayLanes};
use crate::march::{MarchResult, MarchSettings};
use crate::packet::{march2_x8_between, LANES};
use crate::sdf::Sdf;

/// [`march_layout_lanes_x8`] (without empty space) of two packets at once, each into its
/// `out`: both packets' pieces inside the box march together ([`march2_x8_between`], one
/// step of each in turn, so the two dependent chains overlap) where both have some, alone
/// otherwise. Every lane's result is bit for bit that of its packet's own call.
#[inline]
pub fn march2_layout_lanes_x8<S: Sdf + ?Sized>(
    sdf: &S,
    layout: &Layout,
    lanes: [&RayLanes; 2],
    active: [u32; 2],
    settings: &MarchSettings,
    out: [&mut [MarchResult; LANES]; 2],
) {
    let [oa, ob] = out;
    let a = layout_pieces_x8(sdf, layout, lanes[0], active[0], settings, oa);
    let b = layout_pieces_x8(sdf, layout, lanes[1], active[1], settings, ob);
    match (a.segments.active != 0, b.segments.active != 0) {
        (true, true) => {
            let [ia, ib] = march2_x8_between(sdf, &a.segments, &b.segments, settings);
            a.finish(&ia, oa);
            b.finish(&ib, ob);
        }
        (true, false) => a.finish(&march_segments(sdf, &a.segments, settings), oa),
        (false, true) => b.finish(&march_segments(sdf, &b.segments, settings), ob),
        (false, false) => {}
    }
}
