//! What the shading stage is handed: an object's context, and each
//! triangle with what the triangle loop already found of it.
//!
//! Input: an object of the scene, its mesh, matrices and Phong constants,
//! gathered once per object by the pipeline ([`TriContext`]), and a
//! projected triangle ([`Drawn`], [`Found`]). Output: nothing computed
//! here but the helpers the shading paths call per corner — a mesh
//! normal (both paths), a world-space normal or clip position (one matrix
//! product each, the general path), the model evaluated at a point (flat
//! and Gouraud: its normalisations, attenuation and terms).
//!
//! Cost: a [`TriContext`] is built once per object (its Phong constants
//! once in each frame it lights in); per corner a helper costs a read, a
//! matrix product or one evaluation of the model, only on the path that
//! calls it.

use glam::{I64Vec2, Mat3, Mat4, Vec3, Vec4};

use super::{Deferral, PhongBatch, PhongDraw, PhongSpace, PlaneDraw};
use crate::camera::{Eye, View};
use crate::clip::ClipVertex;
use crate::mesh::Mesh;
use crate::pipeline::RenderOptions;
use crate::pipeline::fragment::PhongConst;
use crate::pipeline::vertex::Projected;
use crate::plan::Plan;
use crate::raster::Span;
use crate::scene::{LightKind, Scene};
use crate::shade::{Lighting, illuminate_dyn};

/// A triangle ready to shade: corners, their projections (and snapped
/// positions when no clipping happened), face normal, flat colour.
#[derive(Clone, Copy)]
pub(in crate::pipeline) struct Drawn {
    pub(in crate::pipeline) c: [ClipVertex; 3],
    pub(in crate::pipeline) proj: [Projected; 3],
    pub(in crate::pipeline) fixed: Option<[I64Vec2; 3]>,
    /// What the triangle loop already rasterized.
    pub(in crate::pipeline) found: Found,
    pub(in crate::pipeline) face: Vec3,
    pub(in crate::pipeline) flat: Vec3,
}

/// What the triangle loop has already rasterized of a triangle it hands
/// on to be shaded.
#[derive(Clone, Copy, Debug)]
pub(in crate::pipeline) enum Found {
    /// Nothing yet: rasterize it.
    Nothing,
    /// Its only covered sample.
    One(Span),
    /// Its spans, in the renderer's span buffer.
    Spans,
}

/// Per-object constants shared by its triangles.
pub(in crate::pipeline) struct TriContext<'a> {
    pub(in crate::pipeline) scene: &'a Scene,
    pub(in crate::pipeline) view: &'a View,
    pub(in crate::pipeline) plan: &'a Plan,
    pub(in crate::pipeline) lighting: &'a Lighting,
    pub(in crate::pipeline) opts: &'a RenderOptions,
    pub(in crate::pipeline) mesh: &'a Mesh,
    pub(in crate::pipeline) model: Mat4,
    /// Object → clip space.
    pub(in crate::pipeline) vp: Mat4,
    pub(in crate::pipeline) nmat: Mat3,
    /// Phong constants in world space.
    pub(in crate::pipeline) world: PhongSpace,
    /// Phong constants in the object's rigid frame, when it has one.
    pub(in crate::pipeline) object: Option<PhongSpace>,
    /// What the shaders read of `world`, built once per object.
    pub(in crate::pipeline) world_const: PhongConst<'a>,
    /// What they read of `object`.
    pub(in crate::pipeline) object_const: Option<PhongConst<'a>>,
    /// How an unclipped triangle is drawn in the object's frame, when it
    /// is (Phong shading, an object frame, no overlay).
    pub(in crate::pipeline) draw: Option<PhongDraw>,
    /// How a run of such triangles with their spans is drawn (with
    /// `draw`).
    pub(in crate::pipeline) batch: Option<PhongBatch>,
    /// How its small triangles of several samples are drawn from planes
    /// (smooth, no per-sample light), when they are.
    pub(in crate::pipeline) planes: Option<PlaneDraw>,
    /// How the object's one-sample triangles are deferred, when they are.
    pub(in crate::pipeline) defer: Option<Deferral>,
}

impl<'a> TriContext<'a> {
    /// The object's [`PhongDraw`] with the frame and constants it draws
    /// in, when it has one.
    #[inline(always)]
    pub(in crate::pipeline) fn object_draw(&self) -> Option<(PhongDraw, &PhongSpace, &PhongConst<'a>)> {
        Some((self.draw?, self.object.as_ref()?, self.object_const.as_ref()?))
    }

    /// The object-space normal of mesh vertex `i`: zero where the mesh is
    /// not smooth or has none.
    #[inline]
    pub(in crate::pipeline) fn mesh_normal(&self, i: u32) -> Vec3 {
        match self.mesh.smooth {
            true => self.mesh.normals().get(i as usize).copied().unwrap_or(Vec3::ZERO),
            false => Vec3::ZERO,
        }
    }

    /// The world-space unit normal of mesh vertex `i` (zero where the mesh
    /// has none, or the model is singular), computed when a corner needs it.
    #[inline]
    pub(in crate::pipeline) fn normal(&self, i: u32) -> Vec3 {
        let n = self.mesh_normal(i);
        if n == Vec3::ZERO {
            return Vec3::ZERO;
        }
        (self.nmat * n).try_normalize().unwrap_or(Vec3::ZERO)
    }

    /// The clip-space corners of mesh triangle `tri`.
    pub(in crate::pipeline) fn clips(&self, tri: [u32; 3]) -> [Vec4; 3] {
        tri.map(|i| crate::pipeline::vertex::clip_of(&self.vp, self.mesh.positions()[i as usize]))
    }

    /// The model evaluated at one point with normal `n` (flat, Gouraud).
    pub(in crate::pipeline) fn light_at(&self, p: Vec3, n: Vec3) -> Vec3 {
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

/// The entries of `v` at a triangle's three indices, with one bounds check
/// for the three (where indexing each cost one apiece). Panics as
/// indexing would, if an index is out of range.
#[inline(always)]
pub(in crate::pipeline) fn corners<T: Copy>(v: &[T], tri: [u32; 3]) -> [T; 3] {
    let top = tri[0].max(tri[1]).max(tri[2]) as usize;
    let v = &v[..=top];
    tri.map(|i| v[i as usize])
}
