//! The per-sample stage: interpolate, depth-test, shade, write.
//!
//! Input: a projected triangle ([`Projected`] corners), the [`Span`]s the
//! rasterizer produces for it, and a [`SampleShader`]. Output: colour,
//! depth, coverage and fragment counts in the [`Target`].
//!
//! Screen-space barycentrics `b` interpolate depth (z/w is linear on the
//! screen); attributes use perspective-correct weights `bᵢ/wᵢ / Σ bⱼ/wⱼ`.
//! `q = b/w` is linear along a span, so a shader interpolates numerators
//! `Σ qᵢ·xᵢ` by one multiply-add per sample from values set up once per
//! triangle (`TriSetup`) and once per span, and divides by `Σq` only
//! what is not renormalised anyway. The loop is generic over the shader
//! and over whether a depth test runs, so each plan is its own
//! straight-line loop. Cost per sample: one fragment count, a depth
//! compare (when planned), a division, the shader; per span a few
//! multiply-adds; the counters and the dirty rectangle once per triangle.

mod quad;

use glam::{Vec2, Vec3, Vec3A, Vec4};
pub use quad::Lanes3;

use crate::raster::Span;
use crate::shade::{Facing, Lighting, LightingSimd, illuminate_facing};
use crate::target::{Rect, Target};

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

/// Computes a sample's colour along a span.
///
/// Perspective-correct weights are `q / Σq` with `q = b / w`, and `q` is
/// linear on the screen: `q = q0 + k·dq` at the k-th sample of a span,
/// with `dq` the same for every span of a triangle. A shader sets up what
/// it interpolates in the same linear form: the steps once per triangle
/// ([`SampleShader::triangle`]), the start once per span
/// ([`SampleShader::span`]); a sample then costs it one multiply-add per
/// attribute and, where the attribute is not renormalised anyway, one
/// multiply by `1/Σq`.
pub trait SampleShader {
    /// What the shader precomputes for one triangle.
    type Tri;
    /// What the shader precomputes for one span.
    type Span;
    /// Set up a triangle from the change of `q` per step along a row.
    fn triangle(&self, dq: Vec3A) -> Self::Tri;
    /// Set up a span from `q` at its first sample.
    fn span(&self, tri: &Self::Tri, q0: Vec3A) -> Self::Span;
    /// The colour at step `k` of the span, where `Σq` is `sum` (so the
    /// corner weights are `(q0 + k·dq)/sum`; they sum to 1). A shader
    /// divides by it only where it needs the weights themselves
    /// ([`recip_sum`]): a renormalised direction does not.
    fn shade(&self, tri: &Self::Tri, span: &Self::Span, k: f32, sum: f32) -> Vec3A;
    /// Whether [`SampleShader::shade4`] computes in lanes of its own: the
    /// span writer then shades four samples at a time (`fragment::quad`).
    const LANES: bool = false;
    /// [`SampleShader::shade`] for four samples at once, at steps `k` where
    /// `Σq` is `sum`: each lane bit for bit what `shade` gives.
    #[inline(always)]
    fn shade4(&self, tri: &Self::Tri, span: &Self::Span, k: Vec4, sum: Vec4) -> Lanes3 {
        quad::shade_each(self, tri, span, k, sum)
    }
    /// Record in `c` what shading `n` samples cost.
    fn count(&self, c: &mut Counters, n: u64);
}

/// `1/Σq`, or 0 where `Σq ≤ 0`: spans only cover samples inside the
/// triangle, where `Σ b/w > 0`; the guard keeps an overhanging scanline
/// sample finite.
#[must_use]
#[inline(always)]
pub fn recip_sum(sum: f32) -> f32 {
    if sum > 0.0 { 1.0 / sum } else { 0.0 }
}

/// Interpolate three corner values with weights `q`: `Σ qᵢ·mᵢ`.
#[inline(always)]
fn lin(m: &[Vec3A; 3], q: Vec3A) -> Vec3A {
    m[0] * q.x + m[1] * q.y + m[2] * q.z
}

/// What is constant over a triangle's spans: its corners' depth and `1/w`,
/// the steps of `q` and `Σq` along a row, and the shader's own
/// per-triangle state. Built from the first span (every span of a
/// triangle has the same `dbary`).
struct TriSetup<T> {
    z: Vec3A,
    inv_w: Vec3A,
    dsum: f32,
    shader: T,
}

impl<T> TriSetup<T> {
    /// The setup for the triangle with these corners whose spans step
    /// their barycentrics by `dbary`.
    #[inline]
    fn new<S: SampleShader<Tri = T>>(corners: &[Projected; 3], dbary: Vec3A, shader: &S) -> Self {
        let z = Vec3A::new(corners[0].z, corners[1].z, corners[2].z);
        let inv_w = Vec3A::new(corners[0].inv_w, corners[1].inv_w, corners[2].inv_w);
        let db = dbary;
        let dq = db * inv_w;
        TriSetup {
            z,
            inv_w,
            dsum: dq.element_sum(),
            shader: shader.triangle(dq),
        }
    }
}

/// Samples written and fragments generated, to add to [`Counters`] once
/// per triangle.
#[derive(Clone, Copy, Debug, Default)]
pub struct SpanCounts {
    /// Fragments generated.
    pub fragments: u64,
    /// Samples written.
    pub shaded: u64,
}

impl SpanCounts {
    /// Add to the counters what the triangle's spans did.
    pub fn record<S: SampleShader>(self, shader: &S, depth: bool, c: &mut Counters) {
        c.fragments += self.fragments;
        if depth {
            c.depth_tests += self.fragments;
        }
        c.samples_shaded += self.shaded;
        shader.count(c, self.shaded);
    }
}

/// One span → samples, with or without a depth test (a one-off: the
/// triangle setup and the counting of [`write_spans`] around it).
pub fn write_span<S: SampleShader, const DEPTH: bool>(
    t: &mut Target,
    s: &Span,
    corners: &[Projected; 3],
    shader: &S,
    counters: &mut Counters,
) {
    let n = write_spans::<S, DEPTH>(t, std::slice::from_ref(s), corners, shader);
    n.record(shader, DEPTH, counters);
}

/// The width in samples from which a triangle is shaded in lanes
/// ([`quad`]; narrower ones have spans of one to three samples, where a
/// group of four costs more than its samples one at a time).
pub(crate) const LANES_FROM: f32 = 6.0;

/// All spans of one triangle → samples, with or without a depth test;
/// marks the target's dirty rectangle and returns the counts (the caller
/// records them). One call per triangle: the shader's constants are loaded
/// once, not once per span (on a dense mesh spans are two samples long,
/// and that loading was most of a span's cost).
#[inline(always)]
pub fn write_spans<S: SampleShader, const DEPTH: bool>(
    t: &mut Target,
    spans: &[Span],
    corners: &[Projected; 3],
    shader: &S,
) -> SpanCounts {
    let mut n = SpanCounts::default();
    let Some(first) = spans.first() else {
        return n;
    };
    let tri = TriSetup::new(corners, first.dbary, shader);
    // Both rasterizers emit rows in order: the rows are the first's to
    // the last's, and only the columns are gathered span by span.
    let last = spans[spans.len() - 1];
    let (mut x0, mut x1) = (u32::MAX, 0);
    // A triangle at least `LANES_FROM` samples wide goes in lanes, span
    // by span; a narrow one sample by sample. Chosen once per triangle, so
    // that each loop is compiled on its own (NaN corners are ignored by the
    // folds, and all NaN is narrow).
    let xs = corners.map(|c| c.screen.x);
    let wide = xs.into_iter().fold(f32::MIN, f32::max) - xs.into_iter().fold(f32::MAX, f32::min);
    if S::LANES && wide >= LANES_FROM {
        for s in spans {
            (x0, x1) = (x0.min(s.x0), x1.max(s.x0 + s.len));
            quad::write_span::<S, DEPTH>(t, s, &tri, shader, &mut n);
        }
    } else {
        for s in spans {
            (x0, x1) = (x0.min(s.x0), x1.max(s.x0 + s.len));
            write_span_in::<S, DEPTH>(t, s, &tri, shader, &mut n);
        }
    }
    debug_assert!(spans.windows(2).all(|w| w[0].y < w[1].y));
    t.mark_rect(Rect {
        x0,
        y0: first.y,
        x1,
        y1: last.y + 1,
    });
    n
}

/// [`write_spans`] for the one covered sample the pretest found (most
/// drawn triangles of a dense mesh at terminal sizes): the same arithmetic
/// at step 0, without the span machinery around it.
#[inline(always)]
pub fn write_one<S: SampleShader, const DEPTH: bool>(
    t: &mut Target,
    s: &Span,
    corners: &[Projected; 3],
    shader: &S,
) -> SpanCounts {
    debug_assert_eq!(s.len, 1);
    let tri = TriSetup::new(corners, s.dbary, shader);
    let i = t.index(s.x0, s.y);
    t.mark(s.x0, 1, s.y);
    t.count_fragments(i..i + 1);
    let mut n = SpanCounts {
        fragments: 1,
        shaded: 0,
    };
    let depth = s.bary.dot(tri.z);
    if DEPTH && depth >= t.depth[i] {
        return n;
    }
    let q0 = s.bary * tri.inv_w;
    let span = shader.span(&tri.shader, q0);
    t.color[i] = shader.shade(&tri.shader, &span, 0.0, q0.element_sum()).into();
    t.covered[i] = true;
    if DEPTH {
        t.depth[i] = depth;
    }
    n.shaded = 1;
    n
}

/// One span of a set-up triangle → samples.
#[inline(always)]
fn write_span_in<S: SampleShader, const DEPTH: bool>(
    t: &mut Target,
    s: &Span,
    tri: &TriSetup<S::Tri>,
    shader: &S,
    n: &mut SpanCounts,
) {
    let (b0, db) = (s.bary, s.dbary);
    // q = b/w is linear along the span: first value and step, then one
    // multiply-add per sample. Depth is b·z from the sample's own weights,
    // as the rasterizer defines them, not stepped: the scanline
    // rasterizer draws shared edges twice, and a stepped depth would
    // round differently in the two triangles and move the tie.
    let q0 = b0 * tri.inv_w;
    let (sum0, dsum) = (q0.element_sum(), tri.dsum);
    let span = shader.span(&tri.shader, q0);
    let start = t.index(s.x0, s.y);
    let end = start + s.len as usize;
    t.count_fragments(start..end);
    // Slices of the span's length: no bounds checks inside the loop.
    let depths = &mut t.depth[start..end];
    let (colors, covered) = (&mut t.color[start..end], &mut t.covered[start..end]);
    let mut shaded = 0u64;
    let mut k = 0f32;
    for (d, (c, cov)) in depths.iter_mut().zip(colors.iter_mut().zip(covered.iter_mut())) {
        let (kf, depth) = (k, (b0 + db * k).dot(tri.z));
        k += 1.0;
        if DEPTH && depth >= *d {
            continue;
        }
        *c = shader.shade(&tri.shader, &span, kf, sum0 + dsum * kf).into();
        *cov = true;
        if DEPTH {
            *d = depth;
        }
        shaded += 1;
    }
    n.fragments += u64::from(s.len);
    n.shaded += shaded;
}

/// [`Vec3A::try_normalize`], bit for bit, with its test — `1/|v|` finite
/// and positive — as one unsigned compare: the positive finite non-zero
/// floats are exactly the bit patterns 1 to `0x7f7f_ffff`, so one less
/// is below `0x7f7f_ffff` (zero wraps round, infinity, NaN and the
/// negatives lie above). glam's test compiles to 14 instructions, run per
/// sample for each vector the Phong loop normalises.
#[must_use]
#[inline(always)]
pub fn unit(v: Vec3A) -> Option<Vec3A> {
    let rcp = v.length_recip();
    (rcp.to_bits().wrapping_sub(1) < 0x7f7f_ffff).then(|| v * rcp)
}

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

/// Which per-sample geometry a [`Phong`] loop computes, fixed at compile
/// time for the two common plans so their loops carry no flags and fewer
/// live constants.
pub mod geometry {
    /// L, V and f_att constant (parallel light, orthographic camera).
    pub const NONE: u8 = 0;
    /// V per sample only, towards an eye point (parallel light,
    /// perspective camera).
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
}

impl PhongConst<'_> {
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
    /// Their material and light, held by value: the sample loop reads
    /// them for every sample.
    pub k: LightingSimd,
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

impl<'a, const D: bool, const S: bool, const SMOOTH: bool, const G: u8> Phong<'a, D, S, SMOOTH, G> {
    /// A triangle's shader under `c`: its corners' normals (unit or zero),
    /// face normal (see [`Phong::face`]) and positions.
    #[must_use]
    #[inline(always)]
    pub fn new(c: &'a PhongConst<'a>, normals: [Vec3A; 3], face: Vec3A, world: [Vec3A; 3]) -> Self {
        Phong {
            c,
            k: c.k,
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
    /// computed for every triangle after all).
    #[cold]
    #[inline(never)]
    fn face_fallback(&self) -> Vec3A {
        match self.face == Vec3A::ZERO {
            true => face_normal(&self.world),
            false => self.face,
        }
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
    n: Vec3A,
    p: Vec3A,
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
                geometry::VIEW if sum > 0.0 => self.c.eye_pos * sum - num_p,
                geometry::VIEW => self.c.eye_pos,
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
        illuminate_facing::<D, S>(&self.k, facing, v, f_att)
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
mod tests {
    use super::*;
    use crate::shade::{illuminate, specular_cut, whole_power};

    #[test]
    fn unit_is_try_normalize() {
        let special = [
            0.0,
            -0.0,
            1e-30,
            1e-20,
            1e-19,
            1e19,
            1e20,
            3e38,
            f32::MIN_POSITIVE,
            1e-45,
            f32::INFINITY,
            f32::NAN,
            1.0,
            -2.5,
        ];
        let mut all = Vec::new();
        for &x in &special {
            for &y in &special {
                all.push(Vec3A::new(x, y, 0.0));
                all.push(Vec3A::new(-x, 0.5, y));
            }
        }
        let mut s = 1u32;
        all.extend((0..20_000).map(|_| {
            let mut f = || {
                s = s.wrapping_mul(747_796_405).wrapping_add(2_891_336_453);
                f32::from_bits(s)
            };
            Vec3A::new(f(), f(), f())
        }));
        let (mut some, mut none) = (0, 0);
        for v in all {
            let (a, b) = (v.try_normalize(), unit(v));
            assert_eq!(
                a.map(|a| a.to_array().map(f32::to_bits)),
                b.map(|b| b.to_array().map(f32::to_bits)),
                "{v:?}"
            );
            match a {
                Some(_) => some += 1,
                None => none += 1,
            }
        }
        assert!(some > 1000 && none > 1000, "{some} {none}");
    }

    pub(super) fn lighting() -> Lighting {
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
    pub(super) fn view_const(lighting: &Lighting, l: Vec3A) -> PhongConst<'_> {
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
        }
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
            k: c.k,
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
