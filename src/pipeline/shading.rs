//! Shading dispatch: a visible, projected triangle to the sample shader
//! its plan calls for.
//!
//! Input: a [`Drawn`] triangle and the object's [`TriContext`]. Output:
//! samples written through [`write_span`] with the shader —
//! [`Flat`], [`Gouraud`] or one of the [`Phong`] variants, chosen by the
//! plan's terms and whether normals are interpolated — or, for wireframe,
//! its edges. Cost: a per-triangle setup; the per-sample work is the
//! shader's.

use glam::{I64Vec2, Mat3, Mat4, Vec3};

use super::fragment::{Counters, Flat, Gouraud, Phong, Projected, SampleShader, write_span};
use super::{RenderOptions, Renderer};
use crate::camera::{Eye, View};
use crate::clip::ClipVertex;
use crate::mesh::Mesh;
use crate::plan::Plan;
use crate::raster::Span;
use crate::scene::{LightKind, Scene};
use crate::shade::{Lighting, Shading, illuminate_dyn};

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
            Shading::Flat => self.fill(proj, fixed, tri.single, &Flat(flat), depth, counters),
            Shading::Gouraud => self.fill(
                proj,
                fixed,
                tri.single,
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
        single: Option<Span>,
        s: &S,
        depth: bool,
        counters: &mut Counters,
    ) {
        let t = &mut self.target;
        if let Some(sp) = single {
            // The pretest already found the one covered sample.
            match depth {
                true => write_span::<S, true>(t, &sp, &proj, s, counters),
                false => write_span::<S, false>(t, &sp, &proj, s, counters),
            }
            return;
        }
        let screen = proj.map(|p| p.screen);
        let r = &mut self.raster;
        match (fixed, depth) {
            (Some(f), true) => {
                r.fill_snapped(f, screen, |sp| write_span::<S, true>(t, sp, &proj, s, counters))
            }
            (Some(f), false) => {
                r.fill_snapped(f, screen, |sp| write_span::<S, false>(t, sp, &proj, s, counters))
            }
            (None, true) => r.fill(screen, |sp| write_span::<S, true>(t, sp, &proj, s, counters)),
            (None, false) => r.fill(screen, |sp| write_span::<S, false>(t, sp, &proj, s, counters)),
        };
    }

    fn phong(&mut self, ctx: &TriContext, tri: &Drawn, depth: bool, counters: &mut Counters) {
        let Drawn {
            c, proj, fixed, face, ..
        } = *tri;
        let plan = ctx.plan;
        let light = &ctx.scene.light;
        let light_dir = match light.kind {
            LightKind::Directional => Some(-Vec3::from(light.direction)),
            LightKind::Point => None,
        };
        // Constant L and V where the plan says they are constant (the
        // per-sample flags override them otherwise).
        let l = light_dir.map_or(Vec3::Z, Vec3::normalize_or_zero);
        let f_att = match light.kind {
            LightKind::Directional => 1.0,
            LightKind::Point => ctx.lighting.attenuation_at(0.0),
        };
        let (eye_pos, view_dir) = match ctx.view.eye {
            Eye::At(e) => (e, None),
            Eye::Along(d) => (Vec3::ZERO, Some(-d)),
        };
        let v = view_dir.unwrap_or(Vec3::Z);
        macro_rules! go {
            ($d:literal, $s:literal, $m:literal) => {{
                let shader = Phong::<$d, $s, $m> {
                    lighting: ctx.lighting,
                    normals: c.map(|v| v.normal),
                    face,
                    world: c.map(|v| v.world),
                    light_pos: Vec3::from(light.position),
                    eye_pos,
                    l,
                    v,
                    light_dir,
                    view_dir,
                    f_att,
                    per_sample_l: plan.per_sample_light_dir,
                    per_sample_v: plan.per_sample_view_dir,
                    per_sample_att: plan.attenuation,
                };
                self.fill(proj, fixed, tri.single, &shader, depth, counters)
            }};
        }
        let t = plan.terms;
        let smooth = plan.interpolate_normals && ctx.smooth;
        match (t.diffuse, t.specular, smooth) {
            (true, true, true) => go!(true, true, true),
            (true, true, false) => go!(true, true, false),
            (true, false, true) => go!(true, false, true),
            (true, false, false) => go!(true, false, false),
            (false, true, true) => go!(false, true, true),
            (false, true, false) => go!(false, true, false),
            (false, false, _) => go!(false, false, false),
        }
    }
}

/// A triangle ready to shade: corners, their projections (and snapped
/// positions when no clipping happened), face normal, flat colour.
#[derive(Clone, Copy)]
pub(super) struct Drawn {
    pub(super) c: [ClipVertex; 3],
    pub(super) proj: [Projected; 3],
    pub(super) fixed: Option<[I64Vec2; 3]>,
    /// The triangle's only covered sample, found by the pretest.
    pub(super) single: Option<Span>,
    pub(super) face: Vec3,
    pub(super) flat: Vec3,
}

/// Per-object constants shared by its triangles.
pub(super) struct TriContext<'a> {
    pub(super) scene: &'a Scene,
    pub(super) view: &'a View,
    pub(super) plan: &'a Plan,
    pub(super) lighting: &'a Lighting,
    pub(super) opts: &'a RenderOptions,
    pub(super) smooth: bool,
    pub(super) mesh: &'a Mesh,
    pub(super) model: Mat4,
    pub(super) nmat: Mat3,
}

impl TriContext<'_> {
    /// The world-space unit normal of mesh vertex `i` (zero where the mesh
    /// has none, or the model is singular), computed when a corner needs it.
    #[inline]
    pub(super) fn normal(&self, i: u32) -> Vec3 {
        if !self.smooth {
            return Vec3::ZERO;
        }
        let n = self.mesh.normals.get(i as usize).copied().unwrap_or(Vec3::ZERO);
        (self.nmat * n).try_normalize().unwrap_or(Vec3::ZERO)
    }

    /// The model evaluated at one point with normal `n` (flat, Gouraud).
    pub(super) fn light_at(&self, p: Vec3, n: Vec3) -> Vec3 {
        let light = &self.scene.light;
        let (l, f_att) = match light.kind {
            LightKind::Directional => ((-Vec3::from(light.direction)).normalize_or_zero(), 1.0),
            LightKind::Point => {
                let d = Vec3::from(light.position) - p;
                let f = if self.plan.attenuation {
                    self.lighting.attenuation_at(d.length())
                } else {
                    self.lighting.attenuation_at(0.0)
                };
                (d.try_normalize().unwrap_or(n), f)
            }
        };
        let v = match self.view.eye {
            Eye::At(e) => (e - p).try_normalize().unwrap_or(n),
            Eye::Along(d) => -d,
        };
        illuminate_dyn(self.lighting, self.plan.terms, n, l, v, f_att)
    }
}
