//! Shading dispatch: a visible, projected triangle to the sample shader
//! its plan calls for.
//!
//! Input: a [`Drawn`] triangle and the object's [`TriContext`]. Output:
//! samples written through [`write_spans`] with the shader —
//! [`Flat`], [`Gouraud`] or one of the [`Phong`] variants, chosen by the
//! plan's terms and whether normals are interpolated — or, for wireframe,
//! its edges. Cost: a per-triangle setup; the per-sample work is the
//! shader's.

use glam::{I64Vec2, Mat3, Mat4, Vec3, Vec3A, Vec4};

use super::fragment::{
    Counters, Flat, Gouraud, Phong, PhongConst, Projected, SampleShader, defer, face_normal, geometry,
    write_one, write_spans,
};
use super::{RenderOptions, Renderer};
use crate::camera::{Eye, View};
use crate::clip::ClipVertex;
use crate::mesh::Mesh;
use crate::plan::Plan;
use crate::raster::Span;
use crate::scene::{LightKind, Scene};
use crate::shade::{Lighting, LightingSimd, Shading, illuminate_dyn};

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
            self.spans.clear();
            let screen = proj.map(|p| p.screen);
            let spans = &mut self.spans;
            let push = |sp: &Span| spans.push(*sp);
            match fixed {
                Some(f) => self.raster.fill_snapped(f, screen, push),
                None => self.raster.fill(screen, push),
            };
        }
        let n = write_spans::<S, DEPTH>(&mut self.target, &self.spans, &proj, s);
        n.record(s, DEPTH, counters);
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
        let proj = tri.map(|i| self.proj[i as usize]);
        let world = object.world_of(ctx.mesh, tri);
        let normals = tri.map(|i| Vec3A::from(ctx.mesh_normal(i)));
        // A smooth triangle whose corners all have normals reads its face
        // normal only where they interpolate to zero: computed then.
        let face = match SMOOTH && !normals.contains(&Vec3A::ZERO) {
            true => Vec3A::ZERO,
            false => face_normal(&world),
        };
        let sign = object.normal_sign;
        let normals = normals.map(|n| if n == Vec3A::ZERO { face } else { n * sign });
        let shader = Phong::<D, S, SMOOTH, G>::new(c, normals, face, world);
        let fixed = match found {
            Found::Nothing => Some(tri.map(|i| self.snapped[i as usize].fixed())),
            _ => None,
        };
        self.fill_as::<_, DEPTH>(proj, fixed, found, &shader, counters);
    }

    /// [`Self::phong_object_as`] for a one-sample triangle (`sp`, its
    /// sample) of an object that defers them (`fragment::defer`: a smooth
    /// object under the geometries `NONE` and `VIEW`): the sample is
    /// queued for [`Self::resolve_as`] at the end of the object. One with
    /// a corner without a normal (the face normal stands in for it) is
    /// shaded at once.
    fn defer_one_as<const D: bool, const S: bool, const G: u8, const DEPTH: bool>(
        &mut self,
        ctx: &TriContext,
        object: &PhongSpace,
        c: &PhongConst,
        tri: [u32; 3],
        sp: Span,
        counters: &mut Counters,
    ) {
        let normals = tri.map(|i| Vec3A::from(ctx.mesh_normal(i)));
        if normals.contains(&Vec3A::ZERO) {
            let found = Found::One(sp);
            return self.phong_object_as::<D, S, true, G, DEPTH>(ctx, object, c, tri, found, counters);
        }
        let proj = tri.map(|i| self.proj[i as usize]);
        let corners = defer::Corners {
            normals: normals.map(|n| n * object.normal_sign),
            world: match G {
                geometry::VIEW => object.world_of(ctx.mesh, tri),
                _ => [Vec3A::ZERO; 3],
            },
        };
        let n = defer::defer_one::<G, DEPTH>(&mut self.target, &sp, &proj, &corners, c.eye_pos, tri);
        n.record_work(DEPTH, counters);
    }

    /// Light what the object's [`Self::defer_one_as`] queued.
    fn resolve_as<const D: bool, const S: bool, const G: u8>(
        &mut self,
        ctx: &TriContext,
        counters: &mut Counters,
    ) {
        let (Some(object), Some(c)) = (ctx.object.as_ref(), ctx.object_const.as_ref()) else {
            return;
        };
        let face = |tri| face_normal(&object.world_of(ctx.mesh, tri));
        defer::resolve::<D, S, G>(&mut self.target, c, face, counters);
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

/// Draws one triangle of an object that is inside the clip volume, Phong
/// shaded in the object's rigid frame ([`PhongSpace`] and its constants),
/// counting nothing in `Stats` (the caller does): the shader variant,
/// depth test included, chosen once per object ([`phong_draw`]).
pub(super) type PhongDraw =
    fn(&mut Renderer, &TriContext, &PhongSpace, &PhongConst, [u32; 3], Found, &mut Counters);

/// The [`PhongDraw`] for an object under this plan: its terms, whether
/// normals are interpolated on this mesh, its per-sample geometry and
/// depth test.
pub(super) fn phong_draw(plan: &Plan, mesh: &Mesh, c: &PhongConst) -> (PhongDraw, Option<Deferral>) {
    let geom = c.geometry();
    let depth = plan.depth_test;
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
                // Smooth, with no per-sample light: one-sample triangles
                // are deferred.
                ($m && $g != geometry::ANY).then_some(Deferral {
                    one: Renderer::defer_one_as::<$d, $s, $g, $depth>,
                    resolve: Renderer::resolve_as::<$d, $s, $g>,
                }),
            )
        };
    }
    by_terms!(plan.terms, plan.interpolate_normals && mesh.smooth, pick)
}

/// How an object defers the samples of its one-sample triangles
/// (`fragment::defer`).
#[derive(Clone, Copy)]
pub(super) struct Deferral {
    /// Draws a one-sample triangle: its sample queued.
    pub(super) one: DrawOne,
    /// Lights the queue, at the end of the object.
    pub(super) resolve: Resolve,
}

/// [`PhongDraw`] for a triangle whose one covered sample is known.
pub(super) type DrawOne =
    fn(&mut Renderer, &TriContext, &PhongSpace, &PhongConst, [u32; 3], Span, &mut Counters);

/// Lights what an object's [`DrawOne`] queued, at the end of the object.
pub(super) type Resolve = fn(&mut Renderer, &TriContext, &mut Counters);

/// What Phong interpolates over one triangle, in the coordinates of its
/// [`PhongSpace`].
struct Corners {
    normals: [Vec3; 3],
    face: Vec3,
    world: [Vec3; 3],
}

/// The per-object constants of Phong shading in one coordinate frame:
/// world space (clipped triangles), or the object's rigid frame `q =
/// Rᵀ(p − t)`, which undoes the object's rotation R and translation t but
/// keeps its uniform scale s. Dot products and distances are the same in
/// both (a rigid motion preserves them), so both give the same colours up
/// to rounding; in the rigid frame a corner is `s·p` and its normal
/// `sign(s)·n` straight from the mesh — no matrix per corner, which on a
/// dense mesh is most of the cost of a triangle that reaches shading.
#[derive(Clone, Copy, Debug)]
pub(super) struct PhongSpace {
    /// The uniform scale s (1 in world space).
    pub(super) scale: f32,
    /// sign(s): normals transform by the inverse transpose, R/s.
    pub(super) normal_sign: f32,
    light_pos: Vec3,
    eye_pos: Vec3,
    /// Constant L and V (the per-sample flags override them).
    l: Vec3,
    v: Vec3,
    light_dir: Option<Vec3>,
    view_dir: Option<Vec3>,
    f_att: f32,
}

impl PhongSpace {
    /// The corners of mesh triangle `tri` in this frame: `s·p` (an
    /// object's rigid frame keeps its uniform scale).
    #[inline(always)]
    pub(super) fn world_of(&self, mesh: &Mesh, tri: [u32; 3]) -> [Vec3A; 3] {
        tri.map(|i| Vec3A::from(mesh.positions()[i as usize] * self.scale))
    }

    /// The constants in world space.
    pub(super) fn world(scene: &Scene, view: &View, lighting: &Lighting) -> Self {
        let light = &scene.light;
        let light_dir = match light.kind {
            LightKind::Directional => Some(-Vec3::from(light.direction)),
            LightKind::Point => None,
        };
        let f_att = match light.kind {
            LightKind::Directional => 1.0,
            LightKind::Point => lighting.attenuation_at(0.0),
        };
        let (eye_pos, view_dir) = match view.eye {
            Eye::At(e) => (e, None),
            Eye::Along(d) => (Vec3::ZERO, Some(-d)),
        };
        PhongSpace {
            scale: 1.0,
            normal_sign: 1.0,
            light_pos: Vec3::from(light.position),
            eye_pos,
            l: light_dir.map_or(Vec3::Z, Vec3::normalize_or_zero),
            v: view_dir.unwrap_or(Vec3::Z),
            light_dir,
            view_dir,
            f_att,
        }
    }

    /// What the Phong shaders of an object lit in this frame read.
    pub(super) fn constants<'a>(&self, lighting: &'a Lighting, plan: &Plan) -> PhongConst<'a> {
        PhongConst {
            lighting,
            k: LightingSimd::from(lighting),
            light_pos: self.light_pos.into(),
            eye_pos: self.eye_pos.into(),
            l: self.l.into(),
            v: self.v.into(),
            light_dir: self.light_dir.map(Vec3A::from),
            view_dir: self.view_dir.map(Vec3A::from),
            f_att: self.f_att,
            per_sample_l: plan.per_sample_light_dir,
            per_sample_v: plan.per_sample_view_dir,
            per_sample_att: plan.attenuation,
        }
    }

    /// The constants in the rigid frame of an object with this model
    /// matrix, or `None` unless the model is a similarity (rotation,
    /// uniform scale, translation — all a scene can express), where
    /// lighting in that frame would not equal lighting in world space.
    pub(super) fn object(world: &PhongSpace, model: Mat4) -> Option<Self> {
        let lin = Mat3::from_mat4(model);
        let det = lin.determinant();
        if !(det.is_finite() && det != 0.0) {
            return None;
        }
        let s = det.cbrt();
        let r = lin * (1.0 / s);
        let off = (r.transpose() * r - Mat3::IDENTITY).to_cols_array();
        if !off.iter().all(|e| e.abs() < 1e-4) {
            return None;
        }
        let (rt, t) = (r.transpose(), model.w_axis.truncate());
        let point = |p: Vec3| rt * (p - t);
        let (light_dir, view_dir) = (world.light_dir.map(|d| rt * d), world.view_dir.map(|d| rt * d));
        // Constant L and V normalised after rotating, exactly as a forced
        // per-sample L or V is, so forcing changes no pixel.
        let unit = |d: Option<Vec3>, or: Vec3| d.map_or(or, Vec3::normalize_or_zero);
        Some(PhongSpace {
            scale: s,
            normal_sign: s.signum(),
            light_pos: point(world.light_pos),
            eye_pos: point(world.eye_pos),
            l: unit(light_dir, rt * world.l),
            v: unit(view_dir, rt * world.v),
            light_dir,
            view_dir,
            f_att: world.f_att,
        })
    }
}

/// A triangle ready to shade: corners, their projections (and snapped
/// positions when no clipping happened), face normal, flat colour.
#[derive(Clone, Copy)]
pub(super) struct Drawn {
    pub(super) c: [ClipVertex; 3],
    pub(super) proj: [Projected; 3],
    pub(super) fixed: Option<[I64Vec2; 3]>,
    /// What the triangle loop already rasterized.
    pub(super) found: Found,
    pub(super) face: Vec3,
    pub(super) flat: Vec3,
}

/// What the triangle loop has already rasterized of a triangle it hands
/// on to be shaded.
#[derive(Clone, Copy, Debug)]
pub(super) enum Found {
    /// Nothing yet: rasterize it.
    Nothing,
    /// Its only covered sample.
    One(Span),
    /// Its spans, in the renderer's span buffer.
    Spans,
}

/// Per-object constants shared by its triangles.
pub(super) struct TriContext<'a> {
    pub(super) scene: &'a Scene,
    pub(super) view: &'a View,
    pub(super) plan: &'a Plan,
    pub(super) lighting: &'a Lighting,
    pub(super) opts: &'a RenderOptions,
    pub(super) mesh: &'a Mesh,
    pub(super) model: Mat4,
    /// Object → clip space.
    pub(super) vp: Mat4,
    pub(super) nmat: Mat3,
    /// Phong constants in world space.
    pub(super) world: PhongSpace,
    /// Phong constants in the object's rigid frame, when it has one.
    pub(super) object: Option<PhongSpace>,
    /// What the shaders read of `world`, built once per object.
    pub(super) world_const: PhongConst<'a>,
    /// What they read of `object`.
    pub(super) object_const: Option<PhongConst<'a>>,
    /// How an unclipped triangle is drawn in the object's frame, when it
    /// is (Phong shading, an object frame, no overlay).
    pub(super) draw: Option<PhongDraw>,
    /// How the object's one-sample triangles are deferred, when they are.
    pub(super) defer: Option<Deferral>,
}

impl<'a> TriContext<'a> {
    /// The object's [`PhongDraw`] with the frame and constants it draws
    /// in, when it has one.
    #[inline(always)]
    pub(super) fn object_draw(&self) -> Option<(PhongDraw, &PhongSpace, &PhongConst<'a>)> {
        Some((self.draw?, self.object.as_ref()?, self.object_const.as_ref()?))
    }

    /// The object-space normal of mesh vertex `i`: zero where the mesh is
    /// not smooth or has none.
    #[inline]
    pub(super) fn mesh_normal(&self, i: u32) -> Vec3 {
        match self.mesh.smooth {
            true => self.mesh.normals.get(i as usize).copied().unwrap_or(Vec3::ZERO),
            false => Vec3::ZERO,
        }
    }

    /// The world-space unit normal of mesh vertex `i` (zero where the mesh
    /// has none, or the model is singular), computed when a corner needs it.
    #[inline]
    pub(super) fn normal(&self, i: u32) -> Vec3 {
        let n = self.mesh_normal(i);
        if n == Vec3::ZERO {
            return Vec3::ZERO;
        }
        (self.nmat * n).try_normalize().unwrap_or(Vec3::ZERO)
    }

    /// The clip-space corners of mesh triangle `tri`.
    pub(super) fn clips(&self, tri: [u32; 3]) -> [Vec4; 3] {
        tri.map(|i| super::vertex::clip_of(&self.vp, self.mesh.positions()[i as usize]))
    }

    /// The model evaluated at one point with normal `n` (flat, Gouraud).
    pub(super) fn light_at(&self, p: Vec3, n: Vec3) -> Vec3 {
        // The world-space constants Phong uses, evaluated at `p` where the
        // light or the eye is a point.
        let w = &self.world;
        let (l, f_att) = match self.scene.light.kind {
            LightKind::Directional => (w.l, w.f_att),
            LightKind::Point => {
                let d = w.light_pos - p;
                let f = if self.plan.attenuation {
                    self.lighting.attenuation_at(d.length())
                } else {
                    w.f_att
                };
                (d.try_normalize().unwrap_or(n), f)
            }
        };
        let v = match self.view.eye {
            Eye::At(e) => (e - p).try_normalize().unwrap_or(n),
            Eye::Along(_) => w.v,
        };
        illuminate_dyn(self.lighting, self.plan.terms, n, l, v, f_att)
    }
}
