//! The frame a Phong object is lit in, and its constants there.
//!
//! Input: the scene's light and eye, and an object's model matrix.
//! Output: a [`PhongSpace`] — world space, or the object's rigid frame
//! when the model is a similarity — whose [`PhongSpace::constants`] the
//! shaders read. Cost: once per object; in the rigid frame a corner needs
//! no matrix at all (`s·p`, and `sign(s)·n`).

use glam::{Mat3, Mat4, Vec3, Vec3A};

use crate::camera::{Eye, View};
use crate::mesh::Attribs;
use crate::pipeline::fragment::{LanesConst, PhongConst};
use crate::plan::Plan;
use crate::scene::{LightKind, Scene};
use crate::shade::{Lighting, LightingSimd};

/// The per-object constants of Phong shading in one coordinate frame:
/// world space (clipped triangles), or the object's rigid frame `q =
/// Rᵀ(p − t)`, which undoes the object's rotation R and translation t but
/// keeps its uniform scale s. Dot products and distances are the same in
/// both (a rigid motion preserves them), so both give the same colours up
/// to rounding; in the rigid frame a corner is `s·p` and its normal
/// `sign(s)·n` straight from the mesh — no matrix per corner, which on a
/// dense mesh is most of the cost of a triangle that reaches shading.
#[derive(Clone, Copy, Debug)]
pub(in crate::pipeline) struct PhongSpace {
    /// The uniform scale s (1 in world space).
    pub(in crate::pipeline) scale: f32,
    /// sign(s): normals transform by the inverse transpose, R/s. A scene
    /// file cannot give a negative scale (`scene/load.rs` refuses it),
    /// but a library user can build a [`Scene`] whose `Object::scale` is
    /// negative (a mirror), so the sign is kept rather than assumed +1.
    pub(in crate::pipeline) normal_sign: f32,
    pub(super) light_pos: Vec3,
    pub(super) eye_pos: Vec3,
    /// Constant L and V (the per-sample flags override them).
    pub(super) l: Vec3,
    pub(super) v: Vec3,
    light_dir: Option<Vec3>,
    view_dir: Option<Vec3>,
    pub(super) f_att: f32,
}

impl PhongSpace {
    /// A triangle's corners (read from the mesh) in this frame: `s·p` (an
    /// object's rigid frame keeps its uniform scale), or `p` itself when
    /// `s` is 1 (the same values: `1·p` is `p`).
    #[inline(always)]
    pub(in crate::pipeline) fn scaled(&self, at: [Attribs; 3]) -> [Vec3A; 3] {
        match self.scale == 1.0 {
            true => at.map(|a| a.position),
            false => at.map(|a| a.position * self.scale),
        }
    }

    /// The constants in world space.
    pub(in crate::pipeline) fn world(scene: &Scene, view: &View, lighting: &Lighting) -> Self {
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
    pub(in crate::pipeline) fn constants<'a>(&self, lighting: &'a Lighting, plan: &Plan) -> PhongConst<'a> {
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
            lanes: LanesConst::default(),
        }
        .with_lanes()
    }

    /// The constants in the rigid frame of an object with this model
    /// matrix, or `None` unless the model is a similarity (rotation,
    /// uniform scale, translation — all a scene can express), where
    /// lighting in that frame would not equal lighting in world space.
    pub(in crate::pipeline) fn object(world: &PhongSpace, model: Mat4) -> Option<Self> {
        let lin = Mat3::from_mat4(model);
        let det = lin.determinant();
        if !(det.is_finite() && det != 0.0) {
            return None;
        }
        let s = det.cbrt();
        let r = lin * (1.0 / s);
        // r is orthonormal up to rounding for every matrix a scene can
        // express (rotation × uniform scale: rᵀr − I of order 10⁻⁷), and
        // 1e-4 leaves a wide margin over that. What fails it is a scale
        // whose cube is imprecise (subnormal: det, hence s, are off) —
        // lit in world space instead. A frame within 1e-4 of rigid would
        // change a length or cosine by ~10⁻⁴ relative, far under one
        // 8-bit step (1/255 ≈ 4·10⁻³).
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
