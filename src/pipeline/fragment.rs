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
//! straight-line loop. Cost per sample: one fragment count, the depth
//! interpolation and compare (when planned), the shader (the loop itself
//! never divides; a shader divides by `Σq` only where it needs the
//! weights, [`recip_sum`]); per span a few multiply-adds; the counters and
//! the dirty rectangle once per triangle.
//!
//! The shaders: [`Flat`] and [`Gouraud`] in `basic.rs`, [`Phong`] in `phong.rs`;
//! a span of at least two samples (`LANES_FROM`) under a Phong shader
//! without a per-sample light goes four samples at a time (`quad.rs`, the
//! same writes bit for bit); a one-sample triangle of a smooth object under
//! such a shader, one with one sample a row, and the one-sample spans of
//! its other triangles ([`write_spans_queueing`]) are queued and lit at
//! the end of its object (`defer.rs`, the same colours bit for bit); and
//! a small triangle of such an object whose box triage covers, with three
//! samples or more, is drawn from planes over its box, any four of its
//! samples at a time ([`write_box`] in `plane.rs`: the same samples,
//! colours within rounding of the span writers').

mod basic;
pub mod defer;
mod phong;
mod plane;
mod quad;

pub use basic::{Flat, Gouraud};
use glam::{Vec3A, Vec4};
pub use phong::{Phong, PhongConst, PhongLinear, face_normal, geometry};
pub use plane::{PLANES_FROM, PlaneBox, STEADY, write_box};
pub use quad::{Lanes3, LanesConst};

pub use crate::pipeline::counters::Counters;
pub use crate::pipeline::vertex::Projected;

use crate::raster::Span;
use crate::target::{Rect, Target};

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
/// the step of the barycentrics along a row (read from here, not from
/// each span: a span then loads and splats two vectors, not three),
/// the steps of `q` and `Σq` along a row, and the shader's own
/// per-triangle state. Built from the first span (every span of a
/// triangle has the same `dbary`).
struct TriSetup<T> {
    z: Vec3A,
    db: Vec3A,
    inv_w: Vec3A,
    dsum: f32,
    shader: T,
}

impl<T> TriSetup<T> {
    /// A span's start, as both span writers take it: the shader's span
    /// state from `q` at its first sample, `Σq` there, and the span's first
    /// index in `t` (its fragments counted).
    #[inline(always)]
    fn start<S: SampleShader<Tri = T>>(&self, t: &mut Target, s: &Span, shader: &S) -> (S::Span, f32, usize) {
        let q0 = s.bary * self.inv_w;
        let start = t.index(s.x0, s.y);
        t.count_fragments(start..start + s.len as usize);
        (shader.span(&self.shader, q0), q0.element_sum(), start)
    }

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
            db,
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
        self.record_work(depth, c);
        shader.count(c, self.shaded);
    }

    /// [`SpanCounts::record`] without the shading: the fragments, their
    /// depth tests and the samples written (a deferred write's, whose
    /// lighting `defer::resolve` counts).
    pub fn record_work(self, depth: bool, c: &mut Counters) {
        c.fragments += self.fragments;
        if depth {
            c.depth_tests += self.fragments;
        }
        c.samples_shaded += self.shaded;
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

/// The length from which a span is shaded in lanes ([`quad`]), whatever
/// its triangle's width. A span of one sample is cheaper one sample at a
/// time (the lanes compute four and keep one); from two, the lanes win in
/// time though not in instructions: a sample's chain of square roots and
/// divisions is long, and the lanes run up to four such chains in one
/// where the one-sample loop runs them one after another (PERFORMANCE.md:
/// the sphere at 640×480 −8% CPU time against a choice per triangle, by
/// its width, for +3% instructions on the torus).
const LANES_FROM: u32 = 2;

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
    write_spans_in::<S, DEPTH, false>(t, spans, corners, shader, [0; 3]).0
}

/// [`write_spans`] for a triangle (vertex indices `tri`) of an object
/// that defers: its spans of one sample are queued for
/// [`defer::resolve`] as [`defer::defer_one`] queues a one-sample
/// triangle's (each is the first of its span, where the span writer's
/// values are the sample's own, so its colour is the same bit for bit),
/// the others shaded at once. The counts of the samples shaded and of
/// those queued, apart: the resolve counts the lighting of the queued.
///
/// Why: a span of one sample is shaded on its own, a square root and a
/// division after another; queued, it is lit in full lanes with three
/// other queued samples (PERFORMANCE.md).
#[inline(always)]
pub fn write_spans_queueing<S: SampleShader, const DEPTH: bool>(
    t: &mut Target,
    spans: &[Span],
    corners: &[Projected; 3],
    shader: &S,
    tri: [u32; 3],
) -> (SpanCounts, SpanCounts) {
    write_spans_in::<S, DEPTH, true>(t, spans, corners, shader, tri)
}

/// [`write_spans`], and with `QUEUE` [`write_spans_queueing`].
#[inline(always)]
fn write_spans_in<S: SampleShader, const DEPTH: bool, const QUEUE: bool>(
    t: &mut Target,
    spans: &[Span],
    corners: &[Projected; 3],
    shader: &S,
    tri_at: [u32; 3],
) -> (SpanCounts, SpanCounts) {
    let (mut n, mut queued) = (SpanCounts::default(), SpanCounts::default());
    let Some(first) = spans.first() else {
        return (n, queued);
    };
    let tri = TriSetup::new(corners, first.dbary, shader);
    // Both rasterizers emit rows in order: the rows are the first's to
    // the last's, and only the columns are gathered span by span.
    let last = spans[spans.len() - 1];
    let (mut x0, mut x1) = (u32::MAX, 0);
    for s in spans {
        (x0, x1) = (x0.min(s.x0), x1.max(s.x0 + s.len));
        match (S::LANES && s.len >= LANES_FROM, QUEUE && s.len == 1) {
            (true, _) => quad::write_span::<S, DEPTH>(t, s, &tri, shader, &mut n),
            (false, true) => {
                let q = defer::defer_one_in::<DEPTH, false>(t, s, corners, tri_at);
                queued.fragments += q.fragments;
                queued.shaded += q.shaded;
            }
            (false, false) => write_span_in::<S, DEPTH>(t, s, &tri, shader, &mut n),
        }
    }
    debug_assert!(spans.windows(2).all(|w| w[0].y < w[1].y));
    t.mark_rect(Rect {
        x0,
        y0: first.y,
        x1,
        y1: last.y + 1,
    });
    (n, queued)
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
    let tri = TriSetup::new(corners, s.dbary, shader);
    let (i, mut n) = one_fragment::<true>(t, s);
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

/// The sample of a one-sample span: its index, marked dirty (with `MARK`;
/// else the caller marks it), its fragment counted (`write_one`'s and
/// `defer::defer_one`'s start).
#[inline(always)]
fn one_fragment<const MARK: bool>(t: &mut Target, s: &Span) -> (usize, SpanCounts) {
    debug_assert_eq!(s.len, 1);
    let i = t.index(s.x0, s.y);
    if MARK {
        t.mark(s.x0, 1, s.y);
    }
    t.count_fragments(i..i + 1);
    let n = SpanCounts {
        fragments: 1,
        shaded: 0,
    };
    (i, n)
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
    let (b0, db) = (s.bary, tri.db);
    // q = b/w is linear along the span: first value and step, then one
    // multiply-add per sample. Depth is b·z from the sample's own weights,
    // as the rasterizer defines them, not stepped: the scanline
    // rasterizer draws shared edges twice, and a stepped depth would
    // round differently in the two triangles and move the tie.
    let (span, sum0, start) = tri.start(t, s, shader);
    let (dsum, end) = (tri.dsum, start + s.len as usize);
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

#[cfg(test)]
mod tests {
    use super::*;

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
}
