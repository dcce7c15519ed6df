//! The per-sample Phong shader: the model of `shade.rs` evaluated at each
//! sample of a span, on interpolated normals and positions.
//!
//! Input: a triangle's corners (normals, world positions, the face
//! normal) and its object's [`PhongConst`]. Output: a [`SampleShader`]
//! whose per-sample cost is what its plan switches on — terms (`D`, `S`),
//! smooth normals (`SMOOTH`), per-sample geometry (`GEOM`, a [`geometry`]
//! constant) — and nothing else: each combination is its own
//! monomorphised loop. Cost per sample: a normal's interpolation and
//! renormalisation when smooth, V's when the eye is a point, `R·V`, and
//! where the highlight is near (`R·V` at or above `specular_cut`) the
//! power: by squaring for a whole α from 1 to 256, `powf` otherwise; the
//! rest once per triangle. Four samples at a time in `quad.rs`.

use glam::{Vec3A, Vec4};

use super::{Counters, Lanes3, LanesConst, SampleShader, lin, quad, recip_sum, unit};
use crate::shade::{Facing, Lighting, LightingSimd, illuminate_facing};

/// Which per-sample geometry a [`Phong`] loop computes, fixed at compile
/// time for the two common plans so their loops carry no flags and fewer
/// live constants.
pub mod geometry {
    /// L, V and f_att constant: no per-sample L (a parallel light, or no
    /// diffuse or specular term), no per-sample V (an orthographic
    /// camera, or no specular term to read V — so also a perspective
    /// camera without one), no per-sample attenuation.
    pub const NONE: u8 = 0;
    /// V per sample only, towards an eye point (parallel light,
    /// perspective camera, a specular term).
    pub const VIEW: u8 = 1;
    /// Whatever the run-time flags say (point lights, attenuation, forced).
    pub const ANY: u8 = 2;

    /// The constant for a plan's flags (L, V, f_att per sample) and
    /// whether the eye is a point (`VIEW` then reads no direction).
    #[must_use]
    pub fn of(l: bool, v: bool, att: bool, eye_at_point: bool) -> u8 {
        match (l, v, att, eye_at_point) {
            (false, false, false, _) => NONE,
            (false, true, false, true) => VIEW,
            _ => ANY,
        }
    }
}

/// [`Phong::face_fallback`]: `face`, or where it is zero the face normal
/// of the corners `world`.
#[cold]
#[inline(never)]
fn face_fallback(face: Vec3A, world: [Vec3A; 3]) -> Vec3A {
    match face == Vec3A::ZERO {
        true => face_normal(&world),
        false => face,
    }
}

/// What a [`Phong`] shader reads that is constant over an object, in the
/// frame its triangles are lit in (world space, or the object's rigid
/// frame): built once per object, so a triangle's shader is its corners
/// and a reference to this.
#[derive(Clone, Copy, Debug)]
pub struct PhongConst<'a> {
    /// Material and light constants.
    pub lighting: &'a Lighting,
    /// The same, as SIMD vectors.
    pub k: LightingSimd,
    /// The light's position (point light).
    pub light_pos: Vec3A,
    /// The eye's position (perspective).
    pub eye_pos: Vec3A,
    /// Constant L (when not per sample).
    pub l: Vec3A,
    /// Constant V (when not per sample).
    pub v: Vec3A,
    /// `Some(−direction)` for a directional light: a per-sample L (forced)
    /// renormalises it instead of pointing at `light_pos`.
    pub light_dir: Option<Vec3A>,
    /// `Some(−d)` for an orthographic camera: likewise for a per-sample V.
    pub view_dir: Option<Vec3A>,
    /// Constant f_att (when not per sample).
    pub f_att: f32,
    /// L per sample (must agree with `GEOM`).
    pub per_sample_l: bool,
    /// V per sample.
    pub per_sample_v: bool,
    /// f_att per sample.
    pub per_sample_att: bool,
    /// `k`, `l`, `v`, `eye_pos` and `f_att` splatted for the lanes
    /// ([`PhongConst::with_lanes`]; made again where one of them changes).
    pub lanes: LanesConst,
}

impl PhongConst<'_> {
    /// These constants with their [`lanes`](Self::lanes) made from them.
    #[must_use]
    pub fn with_lanes(self) -> Self {
        PhongConst {
            lanes: LanesConst::of(&self),
            ..self
        }
    }

    /// The [`geometry`] constant its per-sample flags and eye call for.
    #[must_use]
    pub fn geometry(&self) -> u8 {
        geometry::of(
            self.per_sample_l,
            self.per_sample_v,
            self.per_sample_att,
            self.view_dir.is_none(),
        )
    }
}

/// Per-sample Phong: `DIFFUSE`/`SPECULAR` select the terms compiled in,
/// `SMOOTH` whether normals are interpolated, `GEOM` (a [`geometry`]
/// constant) the per-sample geometry; anything off is skipped entirely.
pub struct Phong<'a, const DIFFUSE: bool, const SPECULAR: bool, const SMOOTH: bool, const GEOM: u8> {
    /// The object's constants.
    pub c: &'a PhongConst<'a>,
    /// `N·L` and `R` of the face normal and the constant L: what a flat
    /// normal under a constant L needs, computed once per triangle.
    pub flat: Facing,
    /// Corner normals (unit or zero).
    pub normals: [Vec3A; 3],
    /// The face normal (unit), used where interpolation gives zero — or
    /// zero, for a smooth triangle whose corners all have normals: then
    /// computed from `world` only where needed (it must be that
    /// triangle's, in the frame `world` is in). Never zero unless `SMOOTH`.
    pub face: Vec3A,
    /// Corner world positions.
    pub world: [Vec3A; 3],
}

/// The unit normal of the triangle with these corners (`Z` when it has no
/// area): bit for bit what `Vec3`'s cross product and `try_normalize`
/// give, on the default x86-64 target (with the `fma` target feature,
/// glam's `Vec3A::cross` fuses its products and rounds differently).
#[must_use]
#[inline]
pub fn face_normal(p: &[Vec3A; 3]) -> Vec3A {
    (p[1] - p[0])
        .cross(p[2] - p[0])
        .try_normalize()
        .unwrap_or(Vec3A::Z)
}

/// The vector to the eye under `geometry::VIEW`, from the numerators:
/// `e·Σq − Σqᵢpᵢ` (it points where `e − p` does, with no division by
/// `Σq`), or `e` where `Σq ≤ 0`. One formula for the sample loop and the
/// deferred writer, whose colours must agree bit for bit.
#[must_use]
#[inline(always)]
pub(super) fn to_eye(eye: Vec3A, sum: f32, num_p: Vec3A) -> Vec3A {
    if sum > 0.0 { eye * sum - num_p } else { eye }
}

impl<'a, const D: bool, const S: bool, const SMOOTH: bool, const G: u8> Phong<'a, D, S, SMOOTH, G> {
    /// A triangle's shader under `c`: its corners' normals (unit or zero),
    /// face normal (see [`Phong::face`]) and positions.
    #[must_use]
    #[inline(always)]
    pub fn new(c: &'a PhongConst<'a>, normals: [Vec3A; 3], face: Vec3A, world: [Vec3A; 3]) -> Self {
        Phong {
            c,
            // Read only for a flat normal (under a constant L).
            flat: match SMOOTH {
                true => Facing {
                    ndl: 0.0,
                    r: Vec3A::ZERO,
                },
                false => Facing::new(face, c.l),
            },
            normals,
            face,
            world,
        }
    }

    /// The face normal, where an interpolated normal is zero (out of line
    /// and cold, so that it is not hoisted out of the sample loop and
    /// computed for every triangle after all; its inputs by value, so
    /// that the shader need not be stored to memory for a call that
    /// rarely happens: a dozen stores a triangle).
    #[inline(always)]
    pub(super) fn face_fallback(&self) -> Vec3A {
        face_fallback(self.face, self.world)
    }

    #[inline(always)]
    fn l_per_sample(&self) -> bool {
        G == geometry::ANY && self.c.per_sample_l
    }
    #[inline(always)]
    fn v_per_sample(&self) -> bool {
        G == geometry::VIEW || (G == geometry::ANY && self.c.per_sample_v)
    }
    #[inline(always)]
    fn att_per_sample(&self) -> bool {
        G == geometry::ANY && self.c.per_sample_att
    }
    #[inline(always)]
    fn needs_world(&self) -> bool {
        self.l_per_sample() || self.v_per_sample() || self.att_per_sample()
    }
}

/// The numerators `Σ qᵢ·xᵢ` of the normal and the world position, per
/// step ([`Phong`]'s triangle state) or at a span's first sample (its span
/// state); zero where not needed.
#[derive(Clone, Copy, Debug)]
pub struct PhongLinear {
    pub(super) n: Vec3A,
    pub(super) p: Vec3A,
}

impl<const D: bool, const S: bool, const SMOOTH: bool, const G: u8> Phong<'_, D, S, SMOOTH, G> {
    #[inline(always)]
    fn linear(&self, q: Vec3A) -> PhongLinear {
        PhongLinear {
            n: if SMOOTH {
                lin(&self.normals, q)
            } else {
                Vec3A::ZERO
            },
            p: if self.needs_world() {
                lin(&self.world, q)
            } else {
                Vec3A::ZERO
            },
        }
    }
}

impl<const D: bool, const S: bool, const SMOOTH: bool, const G: u8> SampleShader
    for Phong<'_, D, S, SMOOTH, G>
{
    type Tri = PhongLinear;
    type Span = PhongLinear;

    fn triangle(&self, dq: Vec3A) -> PhongLinear {
        self.linear(dq)
    }

    fn span(&self, _: &PhongLinear, q0: Vec3A) -> PhongLinear {
        self.linear(q0)
    }

    /// In lanes for the geometries `NONE` and `VIEW` (not `ANY`).
    const LANES: bool = G != geometry::ANY;

    #[inline(always)]
    fn shade4(&self, d: &PhongLinear, s: &PhongLinear, k: Vec4, sum: Vec4) -> Lanes3 {
        match G {
            geometry::ANY => quad::shade_each(self, d, s, k, sum),
            _ => self.shade_lanes(d, s, k, sum),
        }
    }

    #[inline(always)]
    fn shade(&self, d: &PhongLinear, s: &PhongLinear, k: f32, sum: f32) -> Vec3A {
        // The normal is renormalised, so its numerator needs no 1/Σq.
        let n = if SMOOTH {
            unit(s.n + d.n * k).unwrap_or_else(|| self.face_fallback())
        } else {
            self.face
        };
        // `Σ qᵢ·pᵢ`. `VIEW` reads the position only through V, a direction:
        // `e − p/Σq` points where `e·Σq − p` does, with no division by `Σq`.
        let num_p = s.p + d.p * k;
        let p = if self.needs_world() && G != geometry::VIEW {
            num_p * recip_sum(sum)
        } else {
            Vec3A::ZERO
        };
        let to_light = self.c.light_pos - p;
        let l = if self.l_per_sample() {
            unit(self.c.light_dir.unwrap_or(to_light)).unwrap_or(n)
        } else {
            self.c.l
        };
        let v = if self.v_per_sample() {
            // `VIEW` has an eye point (`view_dir` is `None`).
            let to_eye = match G {
                geometry::VIEW => to_eye(self.c.eye_pos, sum, num_p),
                _ => self.c.view_dir.unwrap_or(self.c.eye_pos - p),
            };
            unit(to_eye).unwrap_or(n)
        } else {
            self.c.v
        };
        let f_att = if self.att_per_sample() {
            self.c.lighting.attenuation_at(to_light.length())
        } else {
            self.c.f_att
        };
        let facing = if !SMOOTH && !self.l_per_sample() {
            self.flat
        } else {
            Facing::new(n, l)
        };
        illuminate_facing::<D, S>(&self.c.k, facing, v, f_att)
    }

    fn count(&self, c: &mut Counters, n: u64) {
        c.illuminations += n;
        if D {
            c.diffuse += n;
        }
        if S {
            c.specular += n;
        }
        if SMOOTH {
            c.normals_interpolated += n;
        }
        if self.needs_world() {
            c.world_interpolated += n;
        }
        if self.l_per_sample() {
            c.light_dirs += n;
        }
        if self.v_per_sample() {
            c.view_dirs += n;
        }
        if self.att_per_sample() {
            c.attenuation += n;
        }
    }
}

#[cfg(test)]
pub(super) mod tests {
    use super::super::lin;
    use super::*;
    use crate::shade::{illuminate, specular_cut, whole_power};
    use glam::Vec3;

    pub(in crate::pipeline::fragment) fn lighting() -> Lighting {
        Lighting {
            color: Vec3::ONE,
            ambient: Vec3::splat(0.1),
            diffuse: Vec3::splat(0.7),
            specular: Vec3::splat(0.5),
            shininess: 8.0,
            attenuation: Vec3::X,
            specular_cut: specular_cut(8.0),
            shininess_int: whole_power(8.0),
        }
    }

    /// A parallel light `l` seen in perspective from (0, 0, 5).
    pub(in crate::pipeline::fragment) fn view_const(lighting: &Lighting, l: Vec3A) -> PhongConst<'_> {
        PhongConst {
            lighting,
            k: LightingSimd::from(lighting),
            light_pos: Vec3A::ZERO,
            eye_pos: Vec3A::new(0.0, 0.0, 5.0),
            l,
            v: Vec3A::Z,
            light_dir: None,
            view_dir: None,
            f_att: 1.0,
            per_sample_l: false,
            per_sample_v: true,
            per_sample_att: false,
            lanes: LanesConst::default(),
        }
        .with_lanes()
    }

    /// `VIEW` takes V from `e·Σq − Σ qᵢ·pᵢ`, without dividing by `Σq`: the
    /// colour of the model at the interpolated point `p = Σ qᵢ·pᵢ / Σq`, lit
    /// with V towards the eye, and V = the eye's direction where `Σq ≤ 0`.
    #[test]
    fn view_geometry_sees_the_interpolated_point_from_the_eye() {
        let lighting = lighting();
        let l = Vec3A::new(0.2, 0.3, 1.0).normalize();
        let c = view_const(&lighting, l);
        let world = [Vec3A::ZERO, Vec3A::new(1.0, 0.0, 0.5), Vec3A::Y];
        let shader = Phong::<true, true, true, { geometry::VIEW }>::new(
            &c,
            [Vec3A::Z, Vec3A::new(0.6, 0.0, 0.8), Vec3A::new(0.0, 0.6, 0.8)],
            Vec3A::ZERO,
            world,
        );
        let mut next = crate::raster::exact::lcg(0x1f83_d9ab_fb41_bd6bu64);
        let mut unit_f = || next(1 << 20) as f32 / (1 << 20) as f32;
        let (mut lit, mut checked) = (0, 0);
        for _ in 0..2_000 {
            let q0 = Vec3A::new(unit_f(), unit_f(), unit_f()) * 0.5;
            let dq = (Vec3A::new(unit_f(), unit_f(), unit_f()) - 0.5) * 0.1;
            let k = (unit_f() * 4.0).floor();
            let tri = shader.triangle(dq);
            let span = shader.span(&tri, q0);
            let q = q0 + dq * k;
            let sum = q.element_sum();
            let got = shader.shade(&tri, &span, k, sum);
            let n = lin(&shader.normals, q).normalize();
            let p = lin(&world, q) / sum;
            let v = (c.eye_pos - p).normalize();
            let want = illuminate::<true, true>(&lighting, n.into(), l.into(), v.into(), 1.0);
            assert!(
                (Vec3::from(got) - want).abs().max_element() < 2e-5,
                "{q0} {dq} {k}: {got} {want}"
            );
            lit += usize::from(want.x > 0.2);
            checked += 1;
        }
        assert!(checked == 2_000 && lit > 500, "{lit}");
        // Σq ≤ 0 (an overhanging scanline sample): V is the eye's direction,
        // here where the normal faces it and the highlight depends on V.
        let normals = [Vec3A::Z, -Vec3A::Z, Vec3A::X];
        let shader = Phong::<true, true, true, { geometry::VIEW }>::new(&c, normals, Vec3A::ZERO, world);
        let q0 = Vec3A::new(0.2, -0.5, 0.25);
        let tri = shader.triangle(Vec3A::ZERO);
        let got = shader.shade(&tri, &shader.span(&tri, q0), 0.0, q0.element_sum());
        let n = lin(&normals, q0).normalize();
        let want = illuminate::<true, true>(&lighting, n.into(), l.into(), Vec3::Z, 1.0);
        let off_axis = Vec3::new(-0.2, 0.0, 1.0).normalize();
        let other = illuminate::<true, true>(&lighting, n.into(), l.into(), off_axis, 1.0);
        assert!((want - other).abs().max_element() > 1e-3, "{want} {other}");
        assert!(
            (Vec3::from(got) - want).abs().max_element() < 2e-5,
            "{got} {want}"
        );
    }

    /// A smooth triangle built without its face normal computes it where
    /// the interpolated normal is zero: the same colour as with the face
    /// normal given.
    #[test]
    fn a_face_normal_left_out_is_computed_where_needed() {
        let lighting = lighting();
        let l = Vec3A::new(0.2, 0.3, 1.0).normalize();
        let c = view_const(&lighting, l);
        // Tilted, so its normal is not the fallback's Z.
        let world = [Vec3A::ZERO, Vec3A::new(1.0, 0.0, 0.5), Vec3A::Y];
        let face = face_normal(&world);
        assert!((face - Vec3A::new(-0.4472136, 0.0, 0.8944272)).length() < 1e-6);
        let shader = |face| Phong::<true, true, true, { geometry::VIEW }> {
            c: &c,
            flat: Facing::new(face, l),
            normals: [Vec3A::X, -Vec3A::X, Vec3A::Y],
            face,
            world,
        };
        let (given, left_out) = (shader(face), shader(Vec3A::ZERO));
        // Normals that cancel here: zero numerator at step 0.
        let zero = PhongLinear {
            n: Vec3A::ZERO,
            p: Vec3A::new(0.2, 0.3, 0.1),
        };
        let a = given.shade(&zero, &zero, 0.0, 1.0);
        let b = left_out.shade(&zero, &zero, 0.0, 1.0);
        assert_eq!(a, b);
        // The face normal decides the colour there: another one gives
        // another colour.
        assert_ne!(a, shader(Vec3A::Z).shade(&zero, &zero, 0.0, 1.0));
        // Elsewhere the face normal is not read.
        let some = PhongLinear {
            n: Vec3A::new(0.3, 0.1, 0.9),
            p: zero.p,
        };
        assert_eq!(
            given.shade(&zero, &some, 0.0, 1.0),
            left_out.shade(&zero, &some, 0.0, 1.0)
        );
    }
}
