//! The filled pass over a run of clusters of small triangles that are not
//! tiny (`triage::Kind::Boxes`): triage covers their boxes four at a
//! time, and the covered triangles are drawn a run at a time by the
//! object's `PhongBatch` — from their spans, or from planes over their
//! boxes (`fragment::write_box`) — the passed-on ones one by one, in order.
//!
//! Input: a run of mesh triangles and the frame's triage lanes. Output:
//! the triangles culled or settled empty, and the covered ones drawn.
//! Cost: ~90 instructions a triangle for its box test (a quarter of a
//! four's), ~100 more a covered one for its record and its spans.

use crate::pipeline::counters::Counters;
use crate::pipeline::fragment::{PLANES_FROM, PhongConst};
use crate::pipeline::shading::{self, TriContext};
use crate::pipeline::{Renderer, Stats, triage};
use crate::raster::Span;

impl Renderer {
    /// [`Self::filled_range`] over a run of clusters of small triangles
    /// that are not tiny ([`triage::Kind::Boxes`]): triaged, each box of up
    /// to eight by eight sample centres covered in lanes
    /// ([`triage::triage_boxes`]). A triangle found covering some is drawn
    /// from the spans its box gives, as [`Self::several`] draws the fill's
    /// (the same spans, bit for bit) — or, covering [`PLANES_FROM`]
    /// samples or more under the object's [`PlaneDraw`](super::shading::PlaneDraw),
    /// from planes over its box, as [`Self::unclipped_spans`] draws it —
    /// the rest one by one. Where the object
    /// has a [`PhongDraw`](super::shading::PhongDraw), the covered
    /// triangles go to its [`PhongBatch`](super::shading::PhongBatch) a
    /// run of them at a time, in order (the batch drawn before any
    /// triangle passed on, so that writes keep their order and ties
    /// their winner): the object's constants are then loaded once a run,
    /// not once a triangle. Out of line: called once a run.
    #[inline(never)]
    pub(super) fn boxed_range(
        &mut self,
        ctx: &TriContext,
        tris: &[[u32; 3]],
        (culled, empty): (&mut u64, &mut u64),
        stats: &mut Stats,
        counters: &mut Counters,
    ) {
        let (w, h) = (self.target.width(), self.target.height());
        let (mut rest, mut boxes) = (std::mem::take(&mut self.rest), std::mem::take(&mut self.boxes));
        let t = triage::triage_boxes(&self.xy, tris, (w, h), &mut rest, &mut boxes);
        (*culled, *empty) = (*culled + t.culled, *empty + t.empty);
        // With the object's `PhongBatch`, the covered triangles drawn a
        // run of them at a time, in order: the batch is drawn before a
        // triangle passed on. Without, each drawn as it is found.
        match (ctx.batch, ctx.object_draw()) {
            (Some(b), Some((_, object, c))) => {
                let batch = Some((b, (object, c)));
                self.boxed_walk::<true>(
                    ctx,
                    tris,
                    &rest[..t.groups],
                    &boxes,
                    batch,
                    (culled, empty),
                    stats,
                    counters,
                )
            }
            _ => self.boxed_walk::<false>(
                ctx,
                tris,
                &rest[..t.groups],
                &boxes,
                None,
                (culled, empty),
                stats,
                counters,
            ),
        }
        (self.rest, self.boxes) = (rest, boxes);
    }

    /// [`Self::boxed_range`]'s walk over the triage's masks (`rest`) and
    /// records (`boxes`): with `BATCH` (and `batch`, the object's
    /// [`PhongBatch`](shading::PhongBatch) and constants) the covered
    /// triangles gathered and drawn a run at a time, else each as found.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn boxed_walk<const BATCH: bool>(
        &mut self,
        ctx: &TriContext,
        tris: &[[u32; 3]],
        rest: &[u8],
        boxes: &triage::Boxes,
        batch: Option<(shading::PhongBatch, (&shading::PhongSpace, &PhongConst))>,
        (culled, empty): (&mut u64, &mut u64),
        stats: &mut Stats,
        counters: &mut Counters,
    ) {
        let (mut spans, mut list) = (
            std::mem::take(&mut self.batch_spans),
            std::mem::take(&mut self.batch),
        );
        spans.clear();
        list.clear();
        let planes = ctx.planes.is_some();
        for (g, &mask) in rest.iter().enumerate() {
            // Bit l: passed on; bit 4 + l: covered.
            let mut m = u32::from(mask | mask >> 4) & 15;
            while m != 0 {
                let l = m.trailing_zeros() as usize;
                m &= m - 1;
                let tri = tris[4 * g + l];
                match (mask >> (l + 4) & 1 == 1, BATCH) {
                    (true, true) => {
                        // Several samples, and the object draws such
                        // triangles from planes: its box is what it needs.
                        if planes && boxes.count(g, l) >= PLANES_FROM as f32 {
                            let four = (4 * g + l) as u32;
                            list.push(shading::Batched::Plane { tri, four });
                            continue;
                        }
                        let start = spans.len() as u32;
                        boxes.spans(g, l, |s| spans.push(s));
                        let end = spans.len() as u32;
                        list.push(shading::Batched::Spans { tri, start, end });
                    }
                    (true, false) => {
                        self.boxed_tris += 1;
                        self.spans.clear();
                        let spans = &mut self.spans;
                        boxes.spans(g, l, |s| spans.push(s));
                        match self.spans[..] {
                            [one] if one.len == 1 => {
                                self.unclipped_one::<true>(ctx, tri, one, stats, counters)
                            }
                            _ => self.unclipped_spans(ctx, tri, stats, counters),
                        }
                    }
                    (false, _) => {
                        if let Some((b, o)) = batch.filter(|_| BATCH && !list.is_empty()) {
                            self.draw_batch(b, ctx, o, (&mut spans, &mut list, boxes), stats, counters);
                        }
                        self.one_by_one::<false>(ctx, tri, (culled, empty), stats, counters);
                    }
                }
            }
        }
        if let Some((b, o)) = batch {
            self.draw_batch(b, ctx, o, (&mut spans, &mut list, boxes), stats, counters);
        }
        (self.batch_spans, self.batch) = (spans, list);
    }

    /// Draw a batch of [`Self::boxed_range`]'s covered triangles (`list`:
    /// their spans in `spans`, or their boxes in `boxes`) and empty it,
    /// counting them drawn.
    #[inline(always)]
    fn draw_batch(
        &mut self,
        batch: shading::PhongBatch,
        ctx: &TriContext,
        (object, c): (&shading::PhongSpace, &PhongConst),
        (spans, list, boxes): (&mut Vec<Span>, &mut Vec<shading::Batched>, &triage::Boxes),
        stats: &mut Stats,
        counters: &mut Counters,
    ) {
        batch(self, ctx, object, c, list, (spans, boxes), counters);
        stats.drawn += list.len() as u64;
        self.boxed_tris += list.len() as u64;
        spans.clear();
        list.clear();
    }
}
