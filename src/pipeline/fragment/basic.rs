//! The shaders that read no light per sample: [`Flat`] (one colour a
//! triangle) and [`Gouraud`] (vertex colours interpolated).
//!
//! Input: a triangle's colour, or its three vertex colours (lit by the
//! shading stage once per triangle or vertex). Output: a
//! [`SampleShader`]. Cost per sample: nothing for `Flat`; for `Gouraud`
//! a multiply-add and the multiply by `1/Σq` ([`recip_sum`]).

use glam::{Vec3, Vec3A};

use super::{Counters, SampleShader, lin, recip_sum};

/// One colour for the whole triangle (flat shading, or unlit).
pub struct Flat(pub Vec3);

impl SampleShader for Flat {
    type Tri = ();
    type Span = ();
    fn triangle(&self, _: Vec3A) {}
    fn span(&self, _: &(), _: Vec3A) {}
    #[inline(always)]
    fn shade(&self, _: &(), _: &(), _: f32, _: f32) -> Vec3A {
        self.0.into()
    }
    fn count(&self, _: &mut Counters, _: u64) {}
}

/// Vertex colours, interpolated (Gouraud).
pub struct Gouraud(pub [Vec3; 3]);

impl SampleShader for Gouraud {
    /// `Σ dqᵢ·cᵢ`.
    type Tri = Vec3A;
    /// `Σ q0ᵢ·cᵢ`.
    type Span = Vec3A;
    fn triangle(&self, dq: Vec3A) -> Vec3A {
        lin(&self.0.map(Vec3A::from), dq)
    }
    fn span(&self, _: &Vec3A, q0: Vec3A) -> Vec3A {
        lin(&self.0.map(Vec3A::from), q0)
    }
    #[inline(always)]
    fn shade(&self, dc: &Vec3A, c0: &Vec3A, k: f32, sum: f32) -> Vec3A {
        (*c0 + *dc * k) * recip_sum(sum)
    }
    fn count(&self, c: &mut Counters, n: u64) {
        c.colors_interpolated += n;
    }
}
