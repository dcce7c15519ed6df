//! Shading dispatch: a visible, projected triangle to the sample shader
//! its plan calls for.
//!
//! Input: a [`Drawn`] triangle and the object's [`TriContext`]. Output:
//! samples written through [`write_spans`] with the shader —
//! [`Flat`], [`Gouraud`] or one of the [`Phong`] variants, chosen by the
//! plan's terms and whether normals are interpolated — or, for wireframe,
//! its edges. Cost: a per-triangle setup; the per-sample work is the
//! shader's.
//!
//! Once per object, [`phong_draw`] picks the Phong variant ([`PhongDraw`],
//! by terms, geometry and depth test) and whether the object defers
//! ([`Deferral`]): `defer_one_as` and `defer_rows_as` queue the samples of
//! one-sample triangles and of those with one sample a row (not drawn
//! from planes),
//! `phong_object_as` the one-sample spans of the object's other
//! triangles, and `resolve_as` lights the queue at the end of the object
//! (`fragment::defer`); `plane_as` ([`PlaneDraw`], for smooth objects
//! without a per-sample light) draws a small triangle from planes over
//! its covered box (`fragment::write_box`). The choice and the pointers'
//! types are `draw.rs`.

mod context;
mod space;

pub(super) use context::{Drawn, Found, TriContext, corners};
pub(super) use space::PhongSpace;

use glam::{I64Vec2, Vec3, Vec3A};

use super::Renderer;
use super::counters::Counters;
use super::fragment::{
    Flat, Gouraud, Phong, PhongConst, PlaneBox, SampleShader, SpanCounts, defer, face_normal, geometry,
    write_box, write_one, write_spans, write_spans_queueing,
};
use super::triage::Boxes;
use super::vertex::Projected;
use crate::raster::Span;
use crate::shade::Shading;
use crate::target::Rect;

/// `$go!(DIFFUSE, SPECULAR, SMOOTH)` for the plan's terms and whether
/// normals are interpolated: the seven Phong variants (with neither term
/// on, nothing reads the normal).
macro_rules! by_terms {
    ($terms:expr, $smooth:expr, $go:ident) => {
        match ($terms.diffuse, $terms.specular, $smooth) {
            (true, true, true) => $go!(true, true, true),
            (true, true, false) => $go!(true, true, false),
            (true, false, true) => $go!(true, false, true),
            (true, false, false) => $go!(true, false, false),
            (false, true, true) => $go!(false, true, true),
            (false, true, false) => $go!(false, true, false),
            (false, false, _) => $go!(false, false, false),
        }
    };
}

mod draw;

pub(super) use draw::{Batched, Deferral, PhongBatch, PhongDraw, PlaneDraw, phong_draw};

impl Renderer {
    /// Hand a projected triangle to the shading path.
    pub(super) fn draw(&mut self, ctx: &TriContext, tri: &Drawn, counters: &mut Counters) {
        let Drawn {
            c, proj, fixed, flat, ..
        } = *tri;
        let depth = ctx.plan.depth_test;
        match ctx.opts.shading {
            Shading::Wireframe => {
                let t = &mut self.target;
                let (w, h) = (t.width(), t.height());
                crate::raster::outline(proj.map(|p| p.screen), w, h, |p| t.plot(p.x, p.y, flat));
            }
            Shading::Flat => self.fill(proj, fixed, tri.found, &Flat(flat), depth, counters),
            Shading::Gouraud => self.fill(
                proj,
                fixed,
                tri.found,
                &Gouraud(c.map(|v| v.color)),
                depth,
                counters,
            ),
            Shading::Phong => self.phong(ctx, tri, depth, counters),
        }
    }

    fn fill<S: SampleShader>(
        &mut self,
        proj: [Projected; 3],
        fixed: Option<[I64Vec2; 3]>,
        found: Found,
        s: &S,
        depth: bool,
        counters: &mut Counters,
    ) {
        match depth {
            true => self.fill_as::<S, true>(proj, fixed, found, s, counters),
            false => self.fill_as::<S, false>(proj, fixed, found, s, counters),
        }
    }

    /// Rasterize and shade one triangle: the shader is set up on its first
    /// span, the dirty rectangle and the counters are updated once.
    #[inline(always)]
    fn fill_as<S: SampleShader, const DEPTH: bool>(
        &mut self,
        proj: [Projected; 3],
        fixed: Option<[I64Vec2; 3]>,
        found: Found,
        s: &S,
        counters: &mut Counters,
    ) {
        if let Found::One(sp) = found {
            // The pretest already found the one covered sample.
            let n = write_one::<S, DEPTH>(&mut self.target, &sp, &proj, s);
            return n.record(s, DEPTH, counters);
        }
        if let Found::Nothing = found {
            // The rasterizer fills the reused span buffer (unless the
            // triangle loop already did); the spans are then shaded in
            // one call.
            self.rasterize(proj, fixed);
        }
        let n = write_spans::<S, DEPTH>(&mut self.target, &self.spans, &proj, s);
        n.record(s, DEPTH, counters);
    }

    /// The triangle's spans into the reused span buffer.
    #[inline(always)]
    fn rasterize(&mut self, proj: [Projected; 3], fixed: Option<[I64Vec2; 3]>) {
        self.spans.clear();
        let screen = proj.map(|p| p.screen);
        let spans = &mut self.spans;
        let push = |sp: &Span| spans.push(*sp);
        match fixed {
            Some(f) => self.raster.fill_snapped(f, screen, push),
            None => self.raster.fill(screen, push),
        };
    }

    fn phong(&mut self, ctx: &TriContext, tri: &Drawn, depth: bool, counters: &mut Counters) {
        let corners = Corners {
            normals: tri.c.map(|v| v.normal),
            face: tri.face,
            world: tri.c.map(|v| v.world),
        };
        self.phong_in(
            ctx,
            &ctx.world_const,
            &corners,
            tri.proj,
            tri.fixed,
            tri.found,
            depth,
            counters,
        );
    }

    /// Draw an unclipped triangle with Phong shading in its object's rigid
    /// frame: corners straight from the mesh, no matrix per corner. The
    /// shader variant is fixed per object ([`PhongDraw`]), so a triangle
    /// pays no dispatch, and a smooth mesh's face normal is computed only
    /// where a corner has no normal.
    fn phong_object_as<const D: bool, const S: bool, const SMOOTH: bool, const G: u8, const DEPTH: bool>(
        &mut self,
        ctx: &TriContext,
        object: &PhongSpace,
        c: &PhongConst,
        tri: [u32; 3],
        found: Found,
        counters: &mut Counters,
    ) {
        if let Found::Nothing = found {
            let fixed = tri.map(|i| self.snapped[i as usize].fixed());
            self.rasterize(corners(&self.proj, tri), Some(fixed));
        }
        let one = match found {
            Found::One(sp) => Some(sp),
            _ => None,
        };
        let spans = std::mem::take(&mut self.spans);
        self.phong_object_in::<D, S, SMOOTH, G, DEPTH>(ctx, object, c, tri, one, &spans, counters);
        self.spans = spans;
    }

    /// [`Self::phong_object_as`] for a triangle whose one covered sample
    /// is `one`, else whose spans are `spans`.
    #[allow(clippy::too_many_arguments)]
    #[inline(always)]
    fn phong_object_in<const D: bool, const S: bool, const SMOOTH: bool, const G: u8, const DEPTH: bool>(
        &mut self,
        ctx: &TriContext,
        object: &PhongSpace,
        c: &PhongConst,
        tri: [u32; 3],
        one: Option<Span>,
        spans: &[Span],
        counters: &mut Counters,
    ) {
        let proj = corners(&self.proj, tri);
        let (normals, face, world) = shader_corners::<SMOOTH>(ctx, object, tri);
        let shader = Phong::<D, S, SMOOTH, G>::new(c, normals, face, world);
        let t = &mut self.target;
        if let Some(sp) = one {
            return write_one::<_, DEPTH>(t, &sp, &proj, &shader).record(&shader, DEPTH, counters);
        }
        // Where the object defers (smooth, no per-sample light, no zero
        // normal: `phong_draw`), a span of one sample is queued.
        if SMOOTH && G != geometry::ANY && ctx.defer.is_some() {
            let (n, queued) = write_spans_queueing::<_, DEPTH>(t, spans, &proj, &shader, tri);
            n.record(&shader, DEPTH, counters);
            return queued.record_work(DEPTH, counters);
        }
        write_spans::<_, DEPTH>(t, spans, &proj, &shader).record(&shader, DEPTH, counters);
    }

    /// Draw an unclipped triangle of a smooth object (no per-sample
    /// light) whose covered box is `bx`, from planes
    /// (`fragment::write_box`): the [`PlaneDraw`] of such objects (and,
    /// inlined, the batch's).
    #[inline(always)]
    pub(super) fn plane_as<const D: bool, const S: bool, const G: u8, const DEPTH: bool>(
        &mut self,
        ctx: &TriContext,
        object: &PhongSpace,
        c: &PhongConst,
        tri: [u32; 3],
        bx: &PlaneBox,
        counters: &mut Counters,
    ) {
        self.plane_tris += 1;
        let proj = corners(&self.proj, tri);
        let (normals, face, world) = shader_corners::<true>(ctx, object, tri);
        let shader = Phong::<D, S, true, G>::new(c, normals, face, world);
        write_box::<D, S, G, DEPTH>(&mut self.target, bx, &proj, &shader).record(&shader, DEPTH, counters);
    }

    /// A run's triangles covered in triage's boxes (`batch`: each with its
    /// range of `spans`, or its box in `boxes` to draw from planes), drawn
    /// in order as `filled`'s one-sample, one-sample-a-row, plane and
    /// other paths draw them one by one, in one call: the object's
    /// constants are loaded and spilled once a run, not once a triangle
    /// (~60 instructions a triangle).
    #[allow(clippy::too_many_arguments)]
    fn phong_batch_as<const D: bool, const S: bool, const SMOOTH: bool, const G: u8, const DEPTH: bool>(
        &mut self,
        ctx: &TriContext,
        object: &PhongSpace,
        c: &PhongConst,
        batch: &[Batched],
        (spans, boxes): (&[Span], &Boxes),
        counters: &mut Counters,
    ) {
        let defers = ctx.defer.is_some();
        for &b in batch {
            let (tri, start, end) = match b {
                Batched::Spans { tri, start, end } => (tri, start, end),
                Batched::Plane { tri, four } => {
                    // Only objects with a `PlaneDraw` batch boxes so: smooth,
                    // no per-sample light (`phong_draw`).
                    debug_assert!(SMOOTH && G != geometry::ANY);
                    let bx = boxes.plane(four as usize / 4, four as usize % 4);
                    if SMOOTH && G != geometry::ANY {
                        self.plane_as::<D, S, G, DEPTH>(ctx, object, c, tri, &bx, counters);
                    }
                    continue;
                }
            };
            let sp = &spans[start as usize..end as usize];
            match sp {
                [one] if one.len == 1 && defers => self.defer_one_as::<DEPTH>(tri, *one, counters),
                _ if defers && sp.iter().all(|s| s.len == 1) => {
                    self.defer_rows_as::<DEPTH>(tri, sp, counters)
                }
                [one] if one.len == 1 => self.phong_object_in::<D, S, SMOOTH, G, DEPTH>(
                    ctx,
                    object,
                    c,
                    tri,
                    Some(*one),
                    &[],
                    counters,
                ),
                _ => self.phong_object_in::<D, S, SMOOTH, G, DEPTH>(ctx, object, c, tri, None, sp, counters),
            }
        }
    }

    /// [`Self::phong_object_as`] for a one-sample triangle (`sp`, its
    /// sample) of an object that defers them (`fragment::defer`: a smooth
    /// object under the geometries `NONE` and `VIEW`, no normal zero): the
    /// sample is queued for [`Self::resolve_as`] at the end of the object.
    /// Only the depth test varies: the terms and the geometry are the
    /// resolve's.
    #[inline(always)]
    pub(super) fn defer_one_as<const DEPTH: bool>(
        &mut self,
        tri: [u32; 3],
        sp: Span,
        counters: &mut Counters,
    ) {
        let proj = corners(&self.proj, tri);
        let n = defer::defer_one::<DEPTH>(&mut self.target, &sp, &proj, tri);
        n.record_work(DEPTH, counters);
    }

    /// [`Self::defer_one_as`] for a triangle of several samples, each the
    /// only one of its row (`spans`): each is the first of its span, where
    /// the span writer's values are the sample's own, so it is queued as
    /// it is.
    /// The dirty rectangle is marked and the counts recorded once for the
    /// triangle, not once a sample.
    fn defer_rows_as<const DEPTH: bool>(&mut self, tri: [u32; 3], spans: &[Span], counters: &mut Counters) {
        let proj = corners(&self.proj, tri);
        let (Some(first), Some(last)) = (spans.first(), spans.last()) else {
            return;
        };
        let (mut x0, mut x1, mut n) = (u32::MAX, 0, SpanCounts::default());
        for sp in spans {
            let k = defer::defer_one_in::<DEPTH, false>(&mut self.target, sp, &proj, tri);
            (x0, x1) = (x0.min(sp.x0), x1.max(sp.x0 + 1));
            (n.fragments, n.shaded) = (n.fragments + k.fragments, n.shaded + k.shaded);
        }
        self.target.mark_rect(Rect {
            x0,
            y0: first.y,
            x1,
            y1: last.y + 1,
        });
        n.record_work(DEPTH, counters);
    }

    /// Light what the object's [`Self::defer_one_as`] and
    /// [`Self::defer_rows_as`] queued.
    fn resolve_as<const D: bool, const S: bool, const G: u8>(
        &mut self,
        ctx: &TriContext,
        counters: &mut Counters,
    ) {
        let (Some(object), Some(c)) = (ctx.object.as_ref(), ctx.object_const.as_ref()) else {
            return;
        };
        let attribs = ctx.mesh.attribs();
        // The normals' sign is applied after interpolating (exact: a sign
        // commutes with rounding).
        let corners = |tri| {
            let at = corners(attribs, tri);
            defer::Corners {
                normals: at.map(|a| a.normal),
                world: object.scaled(at),
            }
        };
        defer::resolve::<D, S, G>(&mut self.target, c, object.normal_sign, corners, counters);
    }

    #[allow(clippy::too_many_arguments)]
    fn phong_in(
        &mut self,
        ctx: &TriContext,
        space: &PhongConst,
        corners: &Corners,
        proj: [Projected; 3],
        fixed: Option<[I64Vec2; 3]>,
        found: Found,
        depth: bool,
        counters: &mut Counters,
    ) {
        let plan = ctx.plan;
        let geom = space.geometry();
        macro_rules! go {
            ($d:literal, $s:literal, $m:literal) => {{
                match geom {
                    geometry::NONE => go!($d, $s, $m, { geometry::NONE }),
                    geometry::VIEW => go!($d, $s, $m, { geometry::VIEW }),
                    _ => go!($d, $s, $m, { geometry::ANY }),
                }
            }};
            ($d:literal, $s:literal, $m:literal, $g:block) => {{
                let shader = Phong::<$d, $s, $m, $g>::new(
                    space,
                    corners.normals.map(Vec3A::from),
                    corners.face.into(),
                    corners.world.map(Vec3A::from),
                );
                self.fill(proj, fixed, found, &shader, depth, counters)
            }};
        }
        by_terms!(plan.terms, plan.interpolate_normals && ctx.mesh.smooth, go)
    }
}

/// A Phong triangle's corner normals (signed by the object's frame), face
/// normal and positions in its object's rigid frame. A smooth triangle
/// whose corners all have normals (known per mesh where none of its
/// normals is zero, else tested here) reads its face normal only where
/// they interpolate to zero: computed then, and zero here. `SMOOTH` is
/// chosen for smooth meshes only (`phong_draw`).
#[inline(always)]
fn shader_corners<const SMOOTH: bool>(
    ctx: &TriContext,
    object: &PhongSpace,
    tri: [u32; 3],
) -> ([Vec3A; 3], Vec3A, [Vec3A; 3]) {
    let at = corners(ctx.mesh.attribs(), tri);
    let world = object.scaled(at);
    let sign = object.normal_sign;
    let normals = match SMOOTH || ctx.mesh.smooth {
        true => at.map(|a| a.normal),
        false => [Vec3A::ZERO; 3],
    };
    match SMOOTH && (ctx.mesh.every_normal_nonzero() || !normals.contains(&Vec3A::ZERO)) {
        true => (normals.map(|n| n * sign), Vec3A::ZERO, world),
        false => {
            let face = face_normal(&world);
            let normals = normals.map(|n| if n == Vec3A::ZERO { face } else { n * sign });
            (normals, face, world)
        }
    }
}

/// What Phong interpolates over one triangle, in the coordinates of its
/// [`PhongSpace`].
struct Corners {
    normals: [Vec3; 3],
    face: Vec3,
    world: [Vec3; 3],
}
