//! The filled pass: the triangle loop for the exact rasterizer without
//! overlays, the common case.
//!
//! Input: a mesh's triangles, the frame's [`Snapped`] vertices and
//! triage lanes, and its clusters. Output: triangles culled (whole
//! clusters, four at a time by `triage`, or one by one), counted as drawn
//! with no sample, or handed with what was already rasterized of them
//! ([`Found`]) to the object's [`PhongDraw`](super::shading::PhongDraw),
//! or their samples queued when they are one-sample or one sample a row
//! and the object defers (`fragment::defer`; a one-sample triangle of a
//! tiny cluster with its span found by triage, `triage::Hits`; a
//! triangle of a cluster of small ones with the spans its box gave in
//! triage, `triage::Boxes`), or, covering three samples or more in a
//! box triage covers, drawn from planes over it by the object's
//! [`PlaneDraw`](super::shading::PlaneDraw) (`fragment::write_box`;
//! before any deferral, on every path alike) — or, without a `PhongDraw`, or where a
//! corner is outside the clip volume, to [`Renderer::triangle`]. The
//! option checks of the general path are out of the loop, and its two
//! most frequent counters stay in registers. Cost: per cluster ~100 flops
//! (`cull::cluster`); per triangle ~34 instructions in a tiny cluster's
//! triage, ~90 in a boxed cluster's (with its box's centres), 50–150 one
//! by one (and ~350 more for the exact fill of a box of several).

use glam::{Mat4, Vec4};

use super::fragment::{PLANES_FROM, SpanCounts, defer};
use super::shading::{Found, TriContext, corners};
use super::vertex::Snapped;
use super::{Renderer, Stats, triage};
use crate::cull::{self, cluster::ClusterCull};
use crate::mesh::Mesh;
use crate::mesh::cluster::Clusters;
use crate::pipeline::counters::Counters;
use crate::raster::{Span, exact};
use crate::target::Rect;

mod boxed;

impl Renderer {
    /// Test `mesh`'s clusters for this frame (when the filled pass draws
    /// it and it has clusters): which are culled whole
    /// (`self.cluster_culled`) and which runs of four vertices the others
    /// use (`self.needed`). `None` when every triangle is to be tested.
    pub(super) fn cull_clusters<'m>(
        &mut self,
        mesh: &'m Mesh,
        vp: &Mat4,
        fast: bool,
    ) -> Option<&'m Clusters> {
        let cl = mesh.clusters().filter(|_| fast)?;
        let cc = ClusterCull::new(vp, self.target.width(), self.target.height())?.with_bound(&cl.bound);
        self.cluster_culled.clear();
        self.cluster_culled.extend(cl.list.iter().map(|c| cc.culls(c)));
        self.needed.clear();
        self.needed.resize(mesh.positions().len().div_ceil(4), false);
        for (c, _) in cl
            .list
            .iter()
            .zip(&self.cluster_culled)
            .filter(|(_, gone)| !**gone)
        {
            for &q in &cl.quads[c.q_start as usize..c.q_end as usize] {
                self.needed[q as usize] = true;
            }
        }
        // Used by no triangle, but their outcodes count (`any_clip`).
        for &q in &cl.unused {
            self.needed[q as usize] = true;
        }
        Some(cl)
    }

    /// [`Self::pretest`] and [`Self::triangle`] over a whole mesh, for the
    /// common case of the exact rasterizer filling without an overlay: the
    /// same decisions in the same order, with the option checks out of
    /// the loop and the two counters it bumps for most triangles (culled,
    /// drawn with nothing to draw) in registers.
    pub(super) fn filled_pass(
        &mut self,
        ctx: &TriContext,
        clusters: Option<&Clusters>,
        stats: &mut Stats,
        counters: &mut Counters,
    ) {
        let (mut culled, mut empty) = (0u64, 0u64);
        let all = &ctx.mesh.triangles();
        match clusters {
            None => self.filled_range(
                ctx,
                all,
                triage::Kind::OneByOne,
                (&mut culled, &mut empty),
                stats,
                counters,
            ),
            Some(cl) => {
                let tiny = triage::Tiny::new(&ctx.vp, (self.target.width(), self.target.height()));
                let gone = std::mem::take(&mut self.cluster_culled);
                // Consecutive tiny clusters are triaged as one run (their
                // triangles are consecutive): one setup for the run.
                let mut runs = std::mem::take(&mut self.runs);
                runs.clear();
                for (c, &g) in cl.list.iter().zip(&gone) {
                    let (start, end) = (c.start as usize, c.end as usize);
                    if g {
                        // Every one would be culled by the test below.
                        culled += (end - start) as u64;
                        self.cluster_culled_tris += (end - start) as u64;
                        continue;
                    }
                    let kind = match tiny.holds(c) {
                        triage::Kind::Boxes if !self.boxes_on => triage::Kind::OneByOne,
                        k => k,
                    };
                    let last = runs
                        .last_mut()
                        .filter(|(r, _)| r.end == start && end - r.start <= triage::MAX_RUN);
                    match last.and_then(|(r, k)| Some((k.then(kind)?, r, k))) {
                        Some((both, r, k)) => (r.end, *k) = (end, both),
                        None => runs.push((start..end, kind)),
                    }
                }
                for (r, kind) in runs.drain(..) {
                    let counts = (&mut culled, &mut empty);
                    self.filled_range(ctx, &all[r], kind, counts, stats, counters);
                }
                self.runs = runs;
                self.cluster_culled = gone;
            }
        }
        stats.culled += culled;
        stats.drawn += empty;
    }

    /// [`Self::filled_pass`] over some of the mesh's triangles.
    #[inline(always)]
    fn filled_range(
        &mut self,
        ctx: &TriContext,
        tris: &[[u32; 3]],
        kind: triage::Kind,
        (culled, empty): (&mut u64, &mut u64),
        stats: &mut Stats,
        counters: &mut Counters,
    ) {
        let pairs = match kind {
            triage::Kind::OneByOne => {
                for &tri in tris {
                    self.one_by_one::<false>(ctx, tri, (culled, empty), stats, counters);
                }
                return;
            }
            triage::Kind::Boxes => return self.boxed_range(ctx, tris, (culled, empty), stats, counters),
            triage::Kind::Tiny { pairs } => pairs,
        };
        let (w, h) = (self.target.width(), self.target.height());
        // Tiny triangles are mostly settled four at a time (`triage`), the
        // rest one by one. Where the object defers one-sample triangles,
        // triage also hands over those it finds covering one sample, the
        // one centre of their box or one of its two (`triage::Hits`): the
        // exact path would find the same sample and weights, after a
        // second facing test, an `i64` box and an edge setup (or the
        // fill's, for a box of two).
        let (mut rest, mut hits) = (std::mem::take(&mut self.rest), std::mem::take(&mut self.hits));
        let t = match ctx.defer.is_some() && ctx.object_draw().is_some() {
            true => triage::triage::<true>(&self.xy, tris, (w, h), &mut rest, &mut hits, pairs),
            false => triage::triage::<false>(&self.xy, tris, (w, h), &mut rest, &mut hits, pairs),
        };
        (*culled, *empty) = (*culled + t.culled, *empty + t.empty);
        // The hits' samples' least and greatest column and row, marked
        // dirty once for the run (a mark per hit was 20 instructions), and
        // the hits and the samples they wrote, counted once for the run. A
        // hit is a deferred one-sample triangle, as `unclipped_one` would
        // draw it, with its tests of the object's deferral left out: there
        // are hits only where it defers.
        let (mut least, mut drawn, mut shaded) = (Vec4::INFINITY, 0, 0);
        let depth = ctx.plan.depth_test;
        // Eight fours' masks a word, so that the many fours with nothing
        // passed on are skipped eight at a time.
        let words = t.groups.div_ceil(8);
        rest.resize(rest.len().max(8 * words), 0);
        rest[t.groups..8 * words].fill(0);
        for (j, eight) in rest[..8 * words].chunks_exact(8).enumerate() {
            let word = u64::from_le_bytes(eight.try_into().expect("eight bytes"));
            // Bit `8g + l`: lane l of four g of the eight passed on; bit
            // `8g + 4 + l`: a hit.
            let mut m = (word | word >> 4) & 0x0f0f_0f0f_0f0f_0f0f;
            while m != 0 {
                let b = m.trailing_zeros() as usize;
                m &= m - 1;
                let tri = tris[32 * j + (b >> 3 << 2) + (b & 7)];
                match word >> (b + 4) & 1 == 1 {
                    true => {
                        let (span, at) = hits.span(8 * j + (b >> 3), b & 7);
                        least = least.min(at);
                        let (t, proj) = (&mut self.target, corners(&self.proj, tri));
                        let n = match depth {
                            true => defer::defer_one_in::<true, false>(t, &span, &proj, tri),
                            false => defer::defer_one_in::<false, false>(t, &span, &proj, tri),
                        };
                        (drawn, shaded) = (drawn + 1, shaded + n.shaded);
                    }
                    false => self.one_by_one::<true>(ctx, tri, (culled, empty), stats, counters),
                }
            }
        }
        stats.drawn += drawn;
        let hits_did = SpanCounts {
            fragments: drawn,
            shaded,
        };
        hits_did.record_work(depth, counters);
        if least.x.is_finite() {
            // Integers under 2²² (sample positions), exact.
            self.target.mark_rect(Rect {
                x0: least.x as u32,
                y0: least.y as u32,
                x1: -least.z as u32 + 1,
                y1: -least.w as u32 + 1,
            });
        }
        (self.rest, self.hits) = (rest, hits);
    }

    /// One triangle of [`Self::filled_range`]: clipped, culled on its
    /// snapped area, settled by its candidate samples, or drawn. `INLINE`
    /// (the tiny clusters' walk): a deferred one-sample triangle's write is
    /// inlined here (see [`Self::unclipped_one`]).
    #[inline(always)]
    fn one_by_one<const INLINE: bool>(
        &mut self,
        ctx: &TriContext,
        tri: [u32; 3],
        (culled, empty): (&mut u64, &mut u64),
        stats: &mut Stats,
        counters: &mut Counters,
    ) {
        let (w, h) = (self.target.width(), self.target.height());
        if corners(&self.codes, tri) != [0; 3] {
            return self.triangle(ctx, tri, Found::Nothing, stats, counters);
        }
        let p = corners(&self.snapped, tri).map(Snapped::fixed);
        if !cull::visible_fixed(p[0], p[1], p[2]) {
            *culled += 1;
            return;
        }
        // A box of two candidates is settled here out of the tiny
        // clusters' walk only: there the test's code cost the torus at
        // 160×96 2% (its boxes of one are triage's), where elsewhere it
        // saves the fill's setup.
        let candidates = match INLINE {
            true => exact::candidates_of::<false>(p, w, h),
            false => exact::candidates_of::<true>(p, w, h),
        };
        match candidates {
            exact::Candidates::None => *empty += 1,
            exact::Candidates::One(span) => self.unclipped_one::<INLINE>(ctx, tri, span, stats, counters),
            exact::Candidates::Row(span) => self.two(ctx, tri, &[span], stats, counters),
            exact::Candidates::Column(a, b) => self.two(ctx, tri, &[a, b], stats, counters),
            exact::Candidates::Many(b) => self.several(ctx, tri, b, stats, counters),
        }
    }

    /// A triangle whose box holds several candidate samples: rasterized
    /// here, before any shading setup, so that one covering no sample
    /// costs its fill only, one covering one sample takes the one-sample
    /// path, and one of one sample a row may be deferred
    /// ([`Self::unclipped_spans`]).
    #[inline(never)]
    fn several(
        &mut self,
        ctx: &TriContext,
        tri: [u32; 3],
        b: exact::SampleBox,
        stats: &mut Stats,
        counters: &mut Counters,
    ) {
        // Read again, not passed: the loop then keeps them in registers.
        let p = corners(&self.snapped, tri).map(Snapped::fixed);
        let spans = &mut self.spans;
        spans.clear();
        exact::fill_in_box(p, b, |s| spans.push(*s));
        match spans[..] {
            [] => stats.drawn += 1,
            [one] if one.len == 1 => self.unclipped_one::<false>(ctx, tri, one, stats, counters),
            _ => self.unclipped_spans(ctx, tri, stats, counters),
        }
    }

    /// A triangle whose box of two candidates has both covered (`spans`,
    /// as the fill gives them: [`exact::Candidates::Row`] and
    /// [`exact::Candidates::Column`]): drawn as [`Self::several`] would
    /// draw them, without the fill's setup for rows (~250 instructions).
    /// Out of line: inlined into the triangle loop it cost the 640×480
    /// frames 0.4–0.5% more instructions.
    #[inline(never)]
    fn two(
        &mut self,
        ctx: &TriContext,
        tri: [u32; 3],
        spans: &[Span],
        stats: &mut Stats,
        counters: &mut Counters,
    ) {
        self.spans.clear();
        self.spans.extend_from_slice(spans);
        self.unclipped_spans(ctx, tri, stats, counters);
    }

    /// [`Self::unclipped`] for a triangle of several covered samples in
    /// `self.spans`: drawn from planes where the boxed runs would draw it
    /// so ([`triage::plane_box`]: the same box, count and sliver test),
    /// else deferred when each is one a row (every sample the first of
    /// its span, deferred as it is, bit for bit: `fragment::defer`) and
    /// the object defers, else drawn at once.
    #[inline(always)]
    fn unclipped_spans(
        &mut self,
        ctx: &TriContext,
        tri: [u32; 3],
        stats: &mut Stats,
        counters: &mut Counters,
    ) {
        let samples = || self.spans.iter().map(|s| s.len).sum::<u32>();
        if let (Some(draw), Some((_, object, c))) = (ctx.planes, ctx.object_draw())
            && samples() >= PLANES_FROM
        {
            let size = (self.target.width(), self.target.height());
            // Drawn from planes unless a sliver, as the batch decides (the
            // box test's count, none for a sliver).
            if let Some(bx) = triage::plane_box(&self.xy, tri, size) {
                stats.drawn += 1;
                return draw(self, ctx, object, c, tri, &bx, counters);
            }
        }
        match (ctx.defer, ctx.object_draw()) {
            (Some(d), Some(_)) if self.spans.iter().all(|s| s.len == 1) => {
                stats.drawn += 1;
                let spans = std::mem::take(&mut self.spans);
                (d.rows)(self, tri, &spans, counters);
                self.spans = spans;
            }
            _ => self.unclipped(ctx, tri, Found::Spans, stats, counters),
        }
    }

    /// [`Self::unclipped`] for a triangle whose one covered sample is
    /// `span`: deferred, when the object defers such triangles — with
    /// `INLINE`, by the writer inlined (in the tiny clusters' walk, where
    /// most deferred triangles are: the call and its reloads cost ~25
    /// instructions), else through the object's
    /// [`DrawOne`](super::shading::DrawOne) (inlined in every loop, it
    /// cost the 640×480 frames +0.6%).
    #[inline(always)]
    fn unclipped_one<const INLINE: bool>(
        &mut self,
        ctx: &TriContext,
        tri: [u32; 3],
        span: Span,
        stats: &mut Stats,
        counters: &mut Counters,
    ) {
        match (ctx.defer, ctx.object_draw()) {
            (Some(d), Some(_)) => {
                stats.drawn += 1;
                match (INLINE, ctx.plan.depth_test) {
                    (false, _) => (d.one)(self, tri, span, counters),
                    (true, true) => self.defer_one_as::<true>(tri, span, counters),
                    (true, false) => self.defer_one_as::<false>(tri, span, counters),
                }
            }
            _ => self.unclipped(ctx, tri, Found::One(span), stats, counters),
        }
    }

    /// Draw a triangle inside the clip volume: by the object's
    /// [`PhongDraw`](super::shading::PhongDraw) when it has one, else by
    /// [`Self::triangle`].
    #[inline(always)]
    fn unclipped(
        &mut self,
        ctx: &TriContext,
        tri: [u32; 3],
        found: Found,
        stats: &mut Stats,
        counters: &mut Counters,
    ) {
        match ctx.object_draw() {
            Some((draw, object, c)) => {
                stats.drawn += 1;
                draw(self, ctx, object, c, tri, found, counters);
            }
            None => self.triangle(ctx, tri, found, stats, counters),
        }
    }
}
