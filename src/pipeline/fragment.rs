//! The per-sample stage: interpolate, depth-test, shade, write.
//!
//! Input: a projected triangle ([`Projected`] corners), the [`Span`]s the
//! rasterizer produces for it, and a [`SampleShader`]. Output: colour,
//! depth, coverage and fragment counts in the [`Target`].
//!
//! Screen-space barycentrics `b` interpolate depth (z/w is linear on the
//! screen); attributes use perspective-correct weights `bᵢ/wᵢ / Σ bⱼ/wⱼ`.
//! The loop is generic over the shader and over whether a depth test runs,
//! so each plan is its own straight-line loop. Cost per sample: one
//! fragment count, a depth compare (when planned), the shader.

use glam::{Vec2, Vec3};

use crate::raster::Span;
use crate::shade::{Lighting, illuminate};
use crate::target::Target;

/// What each plan path did, counted per sample shaded: the proof that a
/// skipped effect was not computed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct Counters {
    /// Fragments generated (before any depth test).
    pub fragments: u64,
    /// Depth comparisons made.
    pub depth_tests: u64,
    /// Samples written.
    pub samples_shaded: u64,
    /// Evaluations of the illumination model (any term).
    pub illuminations: u64,
    /// Evaluations that included the diffuse term.
    pub diffuse: u64,
    /// Evaluations that included the specular term.
    pub specular: u64,
    /// Distance attenuations computed.
    pub attenuation: u64,
    /// Per-sample light directions computed.
    pub light_dirs: u64,
    /// Per-sample view directions computed.
    pub view_dirs: u64,
    /// Normals interpolated and renormalised.
    pub normals_interpolated: u64,
    /// World positions interpolated.
    pub world_interpolated: u64,
    /// Colours interpolated.
    pub colors_interpolated: u64,
}

/// One corner after projection: where it lands and what 1/w it has.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Projected {
    /// Sample coordinates.
    pub screen: Vec2,
    /// Depth z/w in [0, 1].
    pub z: f32,
    /// 1/w, for perspective-correct weights.
    pub inv_w: f32,
}

/// Computes a sample's colour from perspective-correct corner weights.
pub trait SampleShader {
    /// The colour at weights `w` (they sum to 1).
    fn shade(&self, w: Vec3) -> Vec3;
    /// Record in `c` what shading `n` samples cost.
    fn count(&self, c: &mut Counters, n: u64);
}

/// Rasterized spans → samples, with or without a depth test.
pub fn write_span<S: SampleShader, const DEPTH: bool>(
    t: &mut Target,
    s: &Span,
    corners: &[Projected; 3],
    shader: &S,
    counters: &mut Counters,
) {
    let z = Vec3::new(corners[0].z, corners[1].z, corners[2].z);
    let inv_w = Vec3::new(corners[0].inv_w, corners[1].inv_w, corners[2].inv_w);
    let start = t.index(s.x0, s.y);
    let end = start + s.len as usize;
    t.mark(s.x0, s.len, s.y);
    // Slices of the span's length: no bounds checks inside the loop.
    let (frags, depths) = (&mut t.frags[start..end], &mut t.depth[start..end]);
    let (colors, covered) = (&mut t.color[start..end], &mut t.covered[start..end]);
    let mut shaded = 0u64;
    for (k, ((f, d), (c, cov))) in frags
        .iter_mut()
        .zip(depths.iter_mut())
        .zip(colors.iter_mut().zip(covered.iter_mut()))
        .enumerate()
    {
        let b = s.bary_at(k as u32);
        *f += 1;
        let depth = b.dot(z);
        if DEPTH && depth >= *d {
            continue;
        }
        let pw = b * inv_w;
        let sum = pw.x + pw.y + pw.z;
        // Spans only cover samples inside the triangle, where Σ b/w > 0;
        // the guard keeps an overhanging scanline sample finite.
        let w = if sum > 0.0 {
            pw * (1.0 / sum)
        } else {
            Vec3::splat(1.0 / 3.0)
        };
        *c = shader.shade(w);
        *cov = true;
        if DEPTH {
            *d = depth;
        }
        shaded += 1;
    }
    counters.fragments += u64::from(s.len);
    if DEPTH {
        counters.depth_tests += u64::from(s.len);
    }
    counters.samples_shaded += shaded;
    shader.count(counters, shaded);
}

/// One colour for the whole triangle (flat shading, or unlit).
pub struct Flat(pub Vec3);

impl SampleShader for Flat {
    #[inline]
    fn shade(&self, _: Vec3) -> Vec3 {
        self.0
    }
    fn count(&self, _: &mut Counters, _: u64) {}
}

/// Vertex colours, interpolated (Gouraud).
pub struct Gouraud(pub [Vec3; 3]);

impl SampleShader for Gouraud {
    #[inline]
    fn shade(&self, w: Vec3) -> Vec3 {
        self.0[0] * w.x + self.0[1] * w.y + self.0[2] * w.z
    }
    fn count(&self, c: &mut Counters, n: u64) {
        c.colors_interpolated += n;
    }
}

/// Per-sample Phong: `DIFFUSE`/`SPECULAR` select the terms compiled in,
/// `SMOOTH` whether normals are interpolated; the flags select per-sample
/// geometry, each skipped entirely when off.
pub struct Phong<'a, const DIFFUSE: bool, const SPECULAR: bool, const SMOOTH: bool> {
    /// Material and light constants.
    pub lighting: &'a Lighting,
    /// Corner normals (unit or zero).
    pub normals: [Vec3; 3],
    /// The face normal (unit), used where interpolation gives zero.
    pub face: Vec3,
    /// Corner world positions.
    pub world: [Vec3; 3],
    /// The light's position (point light).
    pub light_pos: Vec3,
    /// The eye's position (perspective).
    pub eye_pos: Vec3,
    /// Constant L (when not per sample).
    pub l: Vec3,
    /// Constant V (when not per sample).
    pub v: Vec3,
    /// `Some(−direction)` for a directional light: a per-sample L (forced)
    /// renormalises it instead of pointing at `light_pos`.
    pub light_dir: Option<Vec3>,
    /// `Some(−d)` for an orthographic camera: likewise for a per-sample V.
    pub view_dir: Option<Vec3>,
    /// Constant f_att (when not per sample).
    pub f_att: f32,
    /// L per sample.
    pub per_sample_l: bool,
    /// V per sample.
    pub per_sample_v: bool,
    /// f_att per sample.
    pub per_sample_att: bool,
}

impl<const D: bool, const S: bool, const SMOOTH: bool> Phong<'_, D, S, SMOOTH> {
    fn needs_world(&self) -> bool {
        self.per_sample_l || self.per_sample_v || self.per_sample_att
    }
}

impl<const D: bool, const S: bool, const SMOOTH: bool> SampleShader for Phong<'_, D, S, SMOOTH> {
    #[inline]
    fn shade(&self, w: Vec3) -> Vec3 {
        let n = if SMOOTH {
            let m = self.normals;
            (m[0] * w.x + m[1] * w.y + m[2] * w.z)
                .try_normalize()
                .unwrap_or(self.face)
        } else {
            self.face
        };
        let p = if self.needs_world() {
            self.world[0] * w.x + self.world[1] * w.y + self.world[2] * w.z
        } else {
            Vec3::ZERO
        };
        let to_light = self.light_pos - p;
        let l = if self.per_sample_l {
            self.light_dir.unwrap_or(to_light).try_normalize().unwrap_or(n)
        } else {
            self.l
        };
        let v = if self.per_sample_v {
            self.view_dir
                .unwrap_or(self.eye_pos - p)
                .try_normalize()
                .unwrap_or(n)
        } else {
            self.v
        };
        let f_att = if self.per_sample_att {
            self.lighting.attenuation_at(to_light.length())
        } else {
            self.f_att
        };
        illuminate::<D, S>(self.lighting, n, l, v, f_att)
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
        if self.per_sample_l {
            c.light_dirs += n;
        }
        if self.per_sample_v {
            c.view_dirs += n;
        }
        if self.per_sample_att {
            c.attenuation += n;
        }
    }
}
