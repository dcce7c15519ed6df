//! The per-object choice of how a Phong object's triangles are drawn:
//! the shader variant, monomorphised by terms, geometry and depth test,
//! as function pointers picked once per object ([`phong_draw`]), and the
//! types of those pointers and of what they take.
//!
//! Input: the object's [`Plan`], its [`Mesh`] and its constants
//! ([`PhongConst`]). Output: a [`PhongDraw`] (one triangle), a
//! [`PhongBatch`] (a boxed run's covered triangles, [`Batched`]), a
//! [`PlaneDraw`] where the object draws small triangles from planes, and
//! a [`Deferral`] where it defers its one-sample triangles. Cost: once
//! per object; a triangle then pays no dispatch.

use super::{Counters, Found, PhongSpace, Renderer, TriContext};
use crate::mesh::Mesh;
use crate::pipeline::fragment::{PhongConst, PlaneBox, geometry};
use crate::pipeline::triage::Boxes;
use crate::plan::Plan;
use crate::raster::Span;

/// Draws one triangle of an object that is inside the clip volume, Phong
/// shaded in the object's rigid frame ([`PhongSpace`] and its constants),
/// counting nothing in `Stats` (the caller does): the shader variant,
/// depth test included, chosen once per object ([`phong_draw`]).
pub(in crate::pipeline) type PhongDraw =
    fn(&mut Renderer, &TriContext, &PhongSpace, &PhongConst, [u32; 3], Found, &mut Counters);

/// Draws a run of triangles of an object inside the clip volume, each
/// with its covered samples' spans or its covered box, as [`PhongDraw`],
/// [`PlaneDraw`] and the deferral draw them one by one (`filled`'s boxed
/// runs).
pub(in crate::pipeline) type PhongBatch =
    fn(&mut Renderer, &TriContext, &PhongSpace, &PhongConst, &[Batched], (&[Span], &Boxes), &mut Counters);

/// Draws an unclipped triangle of a smooth object without a per-sample
/// light from its covered box (`fragment::write_box`), counting nothing
/// in `Stats`.
pub(in crate::pipeline) type PlaneDraw =
    fn(&mut Renderer, &TriContext, &PhongSpace, &PhongConst, [u32; 3], &PlaneBox, &mut Counters);

/// A triangle of a [`PhongBatch`] (its vertex indices): the range of its
/// spans in the batch's, or the index `4·g + l` of its box in triage's
/// records (lane `l` of four `g`).
#[derive(Clone, Copy, Debug)]
pub(in crate::pipeline) enum Batched {
    Spans { tri: [u32; 3], start: u32, end: u32 },
    Plane { tri: [u32; 3], four: u32 },
}

/// The [`PhongDraw`] for an object under this plan: its terms, whether
/// normals are interpolated on this mesh, its per-sample geometry and
/// depth test.
pub(in crate::pipeline) fn phong_draw(
    plan: &Plan,
    mesh: &Mesh,
    c: &PhongConst,
) -> (PhongDraw, PhongBatch, Option<PlaneDraw>, Option<Deferral>) {
    let geom = c.geometry();
    let depth = plan.depth_test;
    let no_zero_normal = mesh.every_normal_nonzero();
    macro_rules! pick {
        ($d:literal, $s:literal, $m:literal) => {
            match (geom, depth) {
                (geometry::NONE, true) => pick!($d, $s, $m, { geometry::NONE }, true),
                (geometry::NONE, false) => pick!($d, $s, $m, { geometry::NONE }, false),
                (geometry::VIEW, true) => pick!($d, $s, $m, { geometry::VIEW }, true),
                (geometry::VIEW, false) => pick!($d, $s, $m, { geometry::VIEW }, false),
                (_, true) => pick!($d, $s, $m, { geometry::ANY }, true),
                (_, false) => pick!($d, $s, $m, { geometry::ANY }, false),
            }
        };
        ($d:literal, $s:literal, $m:literal, $g:block, $depth:literal) => {
            (
                Renderer::phong_object_as::<$d, $s, $m, $g, $depth> as PhongDraw,
                Renderer::phong_batch_as::<$d, $s, $m, $g, $depth> as PhongBatch,
                // Smooth, with no per-sample light: small triangles of
                // several samples drawn from planes.
                ($m && $g != geometry::ANY).then_some(Renderer::plane_as::<$d, $s, $g, $depth> as PlaneDraw),
                // Smooth, with no per-sample light, and every vertex with
                // a non-zero normal (the resolve reads them without the
                // immediate shader's stand-in for a zero one): one-sample
                // triangles, and those of one sample a row, are deferred.
                ($m && $g != geometry::ANY && no_zero_normal).then_some(Deferral {
                    one: Renderer::defer_one_as::<$depth>,
                    rows: Renderer::defer_rows_as::<$depth>,
                    resolve: Renderer::resolve_as::<$d, $s, $g>,
                }),
            )
        };
    }
    by_terms!(plan.terms, plan.interpolate_normals && mesh.smooth, pick)
}

/// How an object defers the samples of its one-sample triangles and of
/// those with one sample a row (`fragment::defer`).
#[derive(Clone, Copy)]
pub(in crate::pipeline) struct Deferral {
    /// Draws a one-sample triangle: its sample queued.
    pub(in crate::pipeline) one: DrawOne,
    /// Draws a triangle whose spans are one sample each: its samples
    /// queued.
    pub(in crate::pipeline) rows: DrawRows,
    /// Lights the queue, at the end of the object.
    pub(in crate::pipeline) resolve: Resolve,
}

/// Queues the one covered sample of a triangle (vertex indices).
pub(in crate::pipeline) type DrawOne = fn(&mut Renderer, [u32; 3], Span, &mut Counters);

/// Queues the covered samples of a triangle whose spans are each one
/// sample long.
pub(in crate::pipeline) type DrawRows = fn(&mut Renderer, [u32; 3], &[Span], &mut Counters);

/// Lights what an object's [`DrawOne`] and [`DrawRows`] queued, at the
/// end of the object.
pub(in crate::pipeline) type Resolve = fn(&mut Renderer, &TriContext, &mut Counters);
