//! Four samples of a span at a time: the per-sample stage in lanes.
//!
//! Input: one [`Span`] of a set-up triangle and a shader whose
//! [`SampleShader::LANES`] is true. Output: the same colour, depth and
//! coverage writes as the one-sample loop, bit for bit.
//!
//! The sample loop's arithmetic is three-vector maths (`Vec3A`), which
//! uses three of SSE's four lanes and then spends shuffles on every dot
//! product. Here each lane is a sample instead ([`Lanes3`]: x, y and z of
//! four samples), so a dot product is three multiplies and two adds for
//! four samples. Every lane performs the scalar path's IEEE operations in
//! the scalar path's order — `(x·x + y·y) + z·z` as glam's SSE2 `dot`
//! sums, `1/√`, the same power by squaring, `f32::clamp`'s NaN behaviour —
//! so on x86-64 the frames do not change (glam's other back ends sum a dot
//! product in another order, so there a zero's sign could differ).
//! Cost: the lanes past a span's end, and those that fail the depth test
//! in a group where another passes, are computed and thrown away, so a
//! span of one sample costs about what three one-sample passes do; the
//! writer takes only spans of at least [`LANES_FROM`](super::LANES_FROM)
//! samples. On the cube at 640×480 the sample stage's own instructions
//! fell from ~94 to ~53 per sample; a span of two or three costs more
//! instructions here than one sample at a time, but less time (the
//! samples' square roots and divisions run side by side).

use glam::{BVec4A, Vec3, Vec3A, Vec4};

use super::{Phong, PhongConst, PhongLinear, SampleShader, SpanCounts, TriSetup, geometry};
use crate::raster::Span;
use crate::shade::{LightingSimd, squaring};
use crate::target::Target;

/// The step of each lane within a group of four samples.
const LANE: Vec4 = Vec4::new(0.0, 1.0, 2.0, 3.0);

/// An object's lighting constants splatted for the lanes, once per object
/// ([`PhongConst::lanes`]): a triangle's lanes read them from memory,
/// where splatting each for every triangle cost ~40 instructions a
/// triangle (a shuffle and a spill each).
#[derive(Clone, Copy, Debug, Default)]
pub struct LanesConst {
    ambient: Lanes3,
    diffuse: Lanes3,
    specular: Lanes3,
    color: Lanes3,
    /// Constant L and V, and the eye's position.
    l: Lanes3,
    v: Lanes3,
    pub(super) eye: Lanes3,
    specular_cut: Vec4,
    f_att: Vec4,
}

impl LanesConst {
    /// The lanes of `k` and of the constant `l`, `v`, eye position and
    /// `f_att`.
    #[must_use]
    pub fn new(k: &LightingSimd, l: Vec3A, v: Vec3A, eye: Vec3A, f_att: f32) -> Self {
        LanesConst {
            ambient: Lanes3::splat(k.ambient),
            diffuse: Lanes3::splat(k.diffuse),
            specular: Lanes3::splat(k.specular),
            color: Lanes3::splat(k.color),
            l: Lanes3::splat(l),
            v: Lanes3::splat(v),
            eye: Lanes3::splat(eye),
            specular_cut: Vec4::splat(k.specular_cut),
            f_att: Vec4::splat(f_att),
        }
    }

    /// Those of `c`.
    #[must_use]
    pub fn of(c: &PhongConst) -> Self {
        Self::new(&c.k, c.l, c.v, c.eye_pos, c.f_att)
    }
}

/// Three coordinates of four samples, a lane each (structure of arrays).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Lanes3 {
    /// The four x.
    pub x: Vec4,
    /// The four y.
    pub y: Vec4,
    /// The four z.
    pub z: Vec4,
}

impl Lanes3 {
    /// `v` in every lane.
    #[must_use]
    #[inline(always)]
    pub fn splat(v: Vec3A) -> Self {
        Lanes3 {
            x: Vec4::splat(v.x),
            y: Vec4::splat(v.y),
            z: Vec4::splat(v.z),
        }
    }

    /// Four vectors, one a lane.
    #[must_use]
    #[inline(always)]
    pub fn from_vectors(v: [Vec3A; 4]) -> Self {
        Lanes3 {
            x: Vec4::new(v[0].x, v[1].x, v[2].x, v[3].x),
            y: Vec4::new(v[0].y, v[1].y, v[2].y, v[3].y),
            z: Vec4::new(v[0].z, v[1].z, v[2].z, v[3].z),
        }
    }

    /// `a + b·k` for each lane's `k` (a linear attribute along a span).
    #[must_use]
    #[inline(always)]
    pub fn step(a: Vec3A, b: Vec3A, k: Vec4) -> Self {
        Lanes3 {
            x: Vec4::splat(a.x) + Vec4::splat(b.x) * k,
            y: Vec4::splat(a.y) + Vec4::splat(b.y) * k,
            z: Vec4::splat(a.z) + Vec4::splat(b.z) * k,
        }
    }

    /// Each lane's dot product, summed as `Vec3A::dot` sums it.
    #[must_use]
    #[inline(always)]
    pub fn dot(self, o: Self) -> Vec4 {
        (self.x * o.x + self.y * o.y) + self.z * o.z
    }

    /// Each lane scaled by its `s`.
    #[must_use]
    #[inline(always)]
    pub fn scale(self, s: Vec4) -> Self {
        Lanes3 {
            x: self.x * s,
            y: self.y * s,
            z: self.z * s,
        }
    }

    /// `self` where `m` holds, else `o`.
    #[must_use]
    #[inline(always)]
    pub fn select(self, m: BVec4A, o: Self) -> Self {
        Lanes3 {
            x: Vec4::select(m, self.x, o.x),
            y: Vec4::select(m, self.y, o.y),
            z: Vec4::select(m, self.z, o.z),
        }
    }

    /// [`Lanes3::select`] with the uniform masks — all lanes or none, most
    /// groups of four — taken by a branch instead of three ops per
    /// coordinate (SSE2 has no blend).
    #[must_use]
    #[inline(always)]
    pub fn pick(self, m: BVec4A, o: Self) -> Self {
        match m.bitmask() {
            0b1111 => self,
            0 => o,
            _ => self.select(m, o),
        }
    }

    /// Each lane clamped to [0, 1] as `Vec3A::clamp` does (NaN → 0).
    #[must_use]
    #[inline(always)]
    fn saturate(self) -> Self {
        let c = |v: Vec4| v.max(Vec4::ZERO).min(Vec4::ONE);
        Lanes3 {
            x: c(self.x),
            y: c(self.y),
            z: c(self.z),
        }
    }

    /// [`unit`](super::unit) in each lane: the unit vector, and where it
    /// exists (`1/|v|` finite and positive; the other lanes hold garbage).
    #[must_use]
    #[inline(always)]
    pub fn unit(self) -> (Self, BVec4A) {
        let rcp = Vec4::ONE / self.dot(self).sqrt();
        let ok = rcp.cmpgt(Vec4::ZERO) & rcp.cmplt(Vec4::INFINITY);
        (self.scale(rcp), ok)
    }

    /// The four lanes as four vectors: twelve floats in a row in memory,
    /// so three vector stores (`bytemuck` views the `Vec3`s as floats)
    /// instead of twelve extracts and scalar stores.
    #[inline(always)]
    pub fn store(&self, out: &mut [Vec3]) {
        let (x, y, z) = (self.x, self.y, self.z);
        let f: &mut [f32] = bytemuck::cast_slice_mut(&mut out[..4]);
        Vec4::new(x[0], y[0], z[0], x[1]).write_to_slice(&mut f[0..4]);
        Vec4::new(y[1], z[1], x[2], y[2]).write_to_slice(&mut f[4..8]);
        Vec4::new(z[2], x[3], y[3], z[3]).write_to_slice(&mut f[8..12]);
    }

    /// Lane `j` as a vector.
    #[must_use]
    #[inline(always)]
    pub fn lane(&self, j: usize) -> Vec3 {
        Vec3::new(self.x[j], self.y[j], self.z[j])
    }
}

impl std::ops::Add for Lanes3 {
    type Output = Self;
    #[inline(always)]
    fn add(self, o: Self) -> Self {
        Lanes3 {
            x: self.x + o.x,
            y: self.y + o.y,
            z: self.z + o.z,
        }
    }
}

impl std::ops::Sub for Lanes3 {
    type Output = Self;
    #[inline(always)]
    fn sub(self, o: Self) -> Self {
        Lanes3 {
            x: self.x - o.x,
            y: self.y - o.y,
            z: self.z - o.z,
        }
    }
}

/// [`SampleShader::shade4`] one lane at a time (what a shader without
/// lanes of its own does, and the reference the lane shaders are tested
/// against).
#[must_use]
#[inline(always)]
pub fn shade_each<S: SampleShader + ?Sized>(
    s: &S,
    tri: &S::Tri,
    span: &S::Span,
    k: Vec4,
    sum: Vec4,
) -> Lanes3 {
    Lanes3::from_vectors(std::array::from_fn(|j| s.shade(tri, span, k[j], sum[j])))
}

/// One span of a set-up triangle → samples, four at a time; the same
/// writes as the one-sample loop.
#[inline(always)]
pub(super) fn write_span<S: SampleShader, const DEPTH: bool>(
    t: &mut Target,
    s: &Span,
    tri: &TriSetup<S::Tri>,
    shader: &S,
    n: &mut SpanCounts,
) {
    let (b0, db) = (s.bary, tri.db);
    let (span, sum0, start) = tri.start(t, s, shader);
    let (sum0, dsum) = (Vec4::splat(sum0), Vec4::splat(tri.dsum));
    let len = s.len as usize;
    let z = Lanes3::splat(tri.z);
    let depths = &mut t.depth[start..start + len];
    let (colors, covered) = (
        &mut t.color[start..start + len],
        &mut t.covered[start..start + len],
    );
    let mut shaded = 0;
    let mut i = 0;
    while i < len {
        let k = Vec4::splat(i as f32) + LANE;
        // Depth from the sample's own weights, as the one-sample loop has it.
        let depth = Lanes3::step(b0, db, k).dot(z);
        let full = i + 4 <= len;
        let pass = match (DEPTH, full) {
            (true, true) => !depth.cmpge(Vec4::from_slice(&depths[i..i + 4])),
            (true, false) => {
                let d = std::array::from_fn(|j| depths.get(i + j).copied().unwrap_or(f32::INFINITY));
                k.cmplt(Vec4::splat(len as f32)) & !depth.cmpge(Vec4::from_array(d))
            }
            (false, _) => k.cmplt(Vec4::splat(len as f32)),
        };
        let bits = pass.bitmask();
        if bits != 0 {
            let c = shader.shade4(&tri.shader, &span, k, sum0 + dsum * k);
            if bits == 0b1111 {
                // All four: straight stores, no lane tests.
                c.store(&mut colors[i..i + 4]);
                covered[i..i + 4].fill(true);
                if DEPTH {
                    depth.write_to_slice(&mut depths[i..i + 4]);
                }
            } else {
                for j in (0..4).filter(|j| bits >> j & 1 == 1) {
                    colors[i + j] = c.lane(j);
                    covered[i + j] = true;
                    if DEPTH {
                        depths[i + j] = depth[j];
                    }
                }
            }
            shaded += bits.count_ones();
        }
        i += 4;
    }
    n.fragments += u64::from(s.len);
    n.shaded += u64::from(shaded);
}

/// The Phong model in lanes: [`illuminate_facing`](crate::shade::illuminate_facing)
/// for four samples whose `N·L`, `R` and `V` are `ndl`, `r` and `v`.
#[must_use]
#[inline(always)]
fn illuminate<const D: bool, const S: bool>(
    k: &LightingSimd,
    kl: &LanesConst,
    ndl: Vec4,
    r: Lanes3,
    v: Lanes3,
) -> Lanes3 {
    let ambient = kl.ambient;
    let mut sum = ambient;
    if D || S {
        let mut direct = Lanes3::splat(Vec3A::ZERO);
        if D {
            direct = direct + kl.diffuse.scale(ndl);
        }
        if S {
            // `f32::clamp`: NaN stays NaN, and fails the cut.
            let rv = r.dot(v);
            let rv = Vec4::select(rv.cmplt(Vec4::ZERO), Vec4::ZERO, rv);
            let rv = Vec4::select(rv.cmpgt(Vec4::ONE), Vec4::ONE, rv);
            let on = rv.cmpge(kl.specular_cut);
            if on.any() {
                let p = match k.shininess_int {
                    0 => rv.to_array().map(|x| x.powf(k.shininess)).into(),
                    e => squaring(rv, Vec4::ONE, e),
                };
                direct = (direct + kl.specular.scale(p)).pick(on, direct);
            }
        }
        let lit = ndl.cmpgt(Vec4::ZERO);
        sum = (ambient + direct.scale(kl.f_att)).pick(lit, ambient);
    }
    let color = kl.color;
    Lanes3 {
        x: color.x * sum.x,
        y: color.y * sum.y,
        z: color.z * sum.z,
    }
    .saturate()
}

impl<const D: bool, const S: bool, const SMOOTH: bool, const G: u8> Phong<'_, D, S, SMOOTH, G> {
    /// [`SampleShader::shade`] for four samples at steps `k`; only for the
    /// geometries without a per-sample light (`G` not `ANY`).
    #[inline(always)]
    pub(super) fn shade_lanes(&self, d: &PhongLinear, s: &PhongLinear, k: Vec4, sum: Vec4) -> Lanes3 {
        debug_assert_ne!(G, geometry::ANY);
        let n = match SMOOTH {
            true => {
                let (n, ok) = Lanes3::step(s.n, d.n, k).unit();
                match ok.all() {
                    true => n,
                    false => n.select(ok, Lanes3::splat(self.face_fallback())),
                }
            }
            false => Lanes3::splat(self.face),
        };
        if SMOOTH {
            let to_eye = match G {
                geometry::VIEW => self.to_eye(d, s, k, sum),
                _ => Lanes3::splat(Vec3A::ZERO),
            };
            return smooth_lanes::<D, S, G>(self.c, n, to_eye);
        }
        let v = match G {
            geometry::VIEW => {
                let (v, ok) = self.to_eye(d, s, k, sum).unit();
                v.pick(ok, n)
            }
            _ => self.c.lanes.v,
        };
        let (ndl, r) = (Vec4::splat(self.flat.ndl), Lanes3::splat(self.flat.r));
        illuminate::<D, S>(&self.c.k, &self.c.lanes, ndl, r, v)
    }

    /// `e·Σq − Σqᵢpᵢ` in lanes, or `e` where `Σq ≤ 0` (as the scalar path).
    #[inline(always)]
    fn to_eye(&self, d: &PhongLinear, s: &PhongLinear, k: Vec4, sum: Vec4) -> Lanes3 {
        let num_p = Lanes3::step(s.p, d.p, k);
        let eye = self.c.lanes.eye;
        (eye.scale(sum) - num_p).pick(sum.cmpgt(Vec4::ZERO), eye)
    }
}

/// The colour of four samples with unit normals `n` (an interpolated
/// normal's lanes) under `c`, `to_eye` their vectors to the eye under
/// `geometry::VIEW` (else unused): the smooth shader's lighting, shared
/// by the immediate lanes and the deferred resolve.
#[must_use]
#[inline(always)]
pub(super) fn smooth_lanes<const D: bool, const S: bool, const G: u8>(
    c: &PhongConst,
    n: Lanes3,
    to_eye: Lanes3,
) -> Lanes3 {
    let v = match G {
        geometry::VIEW => {
            let (v, ok) = to_eye.unit();
            v.pick(ok, n)
        }
        _ => c.lanes.v,
    };
    let l = c.lanes.l;
    let ndl = n.dot(l);
    let r = n.scale(Vec4::splat(2.0) * ndl) - l;
    illuminate::<D, S>(&c.k, &c.lanes, ndl, r, v)
}

#[cfg(test)]
mod tests {
    use super::super::phong::tests::{lighting, view_const};
    use super::super::{Projected, write_span_in};
    use super::*;
    use crate::shade::{Lighting, specular_cut, whole_power};

    /// The bits of each lane of each coordinate.
    fn bits(c: &Lanes3) -> [[u32; 4]; 3] {
        [c.x, c.y, c.z].map(|v| v.to_array().map(f32::to_bits))
    }

    /// Random values in [−1, 1), with a generator as the other tests'.
    fn uniform(seed: u64) -> impl FnMut() -> f32 {
        let mut next = crate::raster::exact::lcg(seed);
        move || next(1 << 20) as f32 / (1 << 19) as f32 - 1.0
    }

    /// Every shader variant with lanes, under a whole and a fractional
    /// shininess, over random steps and starts: among them normals that
    /// interpolate to zero (the face fallback), `Σq ≤ 0` (V from the eye)
    /// and `R·V` on both sides of the cut. Each lane must be what the
    /// one-sample shader gives, bit for bit.
    #[test]
    fn lanes_shade_as_the_sample_path_bit_for_bit() {
        fn check<const D: bool, const S: bool, const M: bool, const G: u8>(
            k: &Lighting,
            seen: &mut [u32; 4],
        ) {
            let l = Vec3A::new(0.2, 0.3, 1.0).normalize();
            let mut c = view_const(k, l);
            c.per_sample_v = G == geometry::VIEW;
            c.v = Vec3A::new(0.1, -0.2, 1.0).normalize();
            let c = c.with_lanes();
            let world = [Vec3A::ZERO, Vec3A::new(1.0, 0.0, 0.5), Vec3A::Y];
            let mut f = uniform(0x9e37_79b9_7f4a_7c15 ^ u64::from(G) ^ (u64::from(M) << 8));
            for case in 0..3_000 {
                // A third of the triangles have opposed corner normals, so
                // that some samples interpolate to zero or near it.
                let normals = match case % 3 {
                    0 => [Vec3A::Z, -Vec3A::Z, Vec3A::X],
                    _ => [(); 3].map(|_| Vec3A::new(f(), f(), f()).normalize_or(Vec3A::Z)),
                };
                let face = if case % 2 == 0 {
                    Vec3A::ZERO
                } else {
                    face_of(&world)
                };
                let face = if M { face } else { face_of(&world) };
                let shader = Phong::<D, S, M, G>::new(&c, normals, face, world);
                let dq = Vec3A::new(f(), f(), f()) * 0.2;
                let q0 = match case % 3 {
                    0 => Vec3A::new(0.5, 0.5, 0.0) - dq * 2.0,
                    _ => Vec3A::new(f(), f(), f()),
                };
                // Every fifth: Σq exactly 0 at k = 2, the edge of V's fallback.
                let (q0, dq) = match case % 5 {
                    4 => (Vec3A::new(-0.5, 0.0, 0.0), Vec3A::new(0.25, 0.0, 0.0)),
                    _ => (q0, dq),
                };
                let tri = shader.triangle(dq);
                let span = shader.span(&tri, q0);
                let k = Vec4::splat((f().abs() * 8.0).floor()) + LANE;
                let sum = Vec4::splat(q0.element_sum()) + Vec4::splat(dq.element_sum()) * k;
                let got = shader.shade4(&tri, &span, k, sum);
                let want = shade_each(&shader, &tri, &span, k, sum);
                assert_eq!(bits(&got), bits(&want), "{case}: {got:?} {want:?}");
                seen[0] += sum.cmple(Vec4::ZERO).bitmask().count_ones();
                seen[1] += got.x.cmpgt(Vec4::splat(0.75)).bitmask().count_ones();
                seen[2] += 1;
                seen[3] += sum.cmpeq(Vec4::ZERO).bitmask().count_ones();
            }
        }
        fn face_of(world: &[Vec3A; 3]) -> Vec3A {
            super::super::face_normal(world)
        }
        macro_rules! all {
            ($k:expr, $seen:expr, $($d:literal $s:literal $m:literal),*) => {$(
                check::<$d, $s, $m, { geometry::NONE }>($k, $seen);
                check::<$d, $s, $m, { geometry::VIEW }>($k, $seen);
            )*};
        }
        for alpha in [8.0, 7.5] {
            let mut k = lighting();
            (k.shininess, k.specular_cut, k.shininess_int) = (alpha, specular_cut(alpha), whole_power(alpha));
            let mut seen = [0; 4];
            all!(&k, &mut seen, true true true, true true false, true false true, false true true,
                 false true false, false false false);
            // Some lanes had Σq ≤ 0, some a highlight.
            assert!(
                seen[0] > 1_000 && seen[1] > 1_000 && seen[3] > 100,
                "{alpha}: {seen:?}"
            );
            assert_eq!(seen[2], 12 * 3_000);
        }
    }

    /// The model in lanes at its edges, against `illuminate_facing`: `R·V`
    /// a rounding above 1, at and around the cut, negative and NaN; `N·L`
    /// zero, negative and positive.
    #[test]
    fn the_model_in_lanes_keeps_the_scalar_clamps() {
        let mut k = lighting();
        let cut = k.specular_cut;
        let rvs = [1.0 + 4e-7, 1.0, cut, cut * 0.999, -0.2, f32::NAN, 0.5, 0.0];
        for alpha in [8.0, 7.5] {
            (k.shininess, k.specular_cut, k.shininess_int) = (alpha, specular_cut(alpha), whole_power(alpha));
            let ks = LightingSimd::from(&k);
            for ndl in [-0.5, 0.0, 0.3, 1.0] {
                for four in rvs.chunks(4) {
                    // R along x, V = (rv, ·, ·): R·V is exactly rv.
                    let v = Lanes3 {
                        x: Vec4::from_slice(four),
                        y: Vec4::splat(0.3),
                        z: Vec4::ZERO,
                    };
                    let r = Vec3A::X;
                    let kl = LanesConst::new(&ks, Vec3A::ZERO, Vec3A::ZERO, Vec3A::ZERO, 0.75);
                    let got = illuminate::<true, true>(&ks, &kl, Vec4::splat(ndl), Lanes3::splat(r), v);
                    for (j, rv) in four.iter().enumerate() {
                        let f = crate::shade::Facing { ndl, r };
                        let want =
                            crate::shade::illuminate_facing::<true, true>(&ks, f, v.lane(j).into(), 0.75);
                        let got = got.lane(j);
                        assert_eq!(
                            got.to_array().map(f32::to_bits),
                            want.to_array().map(f32::to_bits),
                            "{alpha} {ndl} {rv}"
                        );
                    }
                }
            }
        }
    }

    /// Spans written in lanes leave the target as the one-sample loop
    /// does — colours, depths, coverage and counts — with and without a
    /// depth test, over spans of 1 to 20 samples on a depth buffer that
    /// some of them pass and some not; among them NaN depths (which pass,
    /// as `!(depth >= d)` has it) and spans drawn a second time (all ties,
    /// which fail).
    #[test]
    fn a_span_in_lanes_writes_what_the_sample_loop_writes() {
        fn check<const DEPTH: bool>() -> [u64; 3] {
            let k = lighting();
            let c = view_const(&k, Vec3A::new(0.2, 0.3, 1.0).normalize());
            let world = [Vec3A::ZERO, Vec3A::new(1.0, 0.0, 0.5), Vec3A::Y];
            let normals = [Vec3A::Z, Vec3A::new(0.6, 0.0, 0.8), Vec3A::new(0.0, 0.6, 0.8)];
            let shader = Phong::<true, true, true, { geometry::VIEW }>::new(&c, normals, Vec3A::ZERO, world);
            let mut f = uniform(0x2545_f491_4f6c_dd1d);
            let mut seen = [0; 3];
            for case in 0..2_000 {
                let mut corners = [(); 3].map(|_| Projected {
                    screen: glam::Vec2::ZERO,
                    z: f().abs(),
                    inv_w: 0.2 + f().abs(),
                });
                if case % 7 == 0 {
                    corners[1].z = f32::NAN;
                }
                let mut a = Target::new(24, 2).expect("a small target");
                for (i, d) in a.depth.iter_mut().enumerate() {
                    *d = if i % 5 == 0 { f32::INFINITY } else { f().abs() };
                }
                let len = 1 + case % 20;
                let bary = Vec3A::new(f(), f(), f()).abs();
                let s = Span {
                    y: 1,
                    x0: (f().abs() * (24 - len) as f32) as u32,
                    len,
                    bary: bary / bary.element_sum(),
                    dbary: Vec3A::new(f(), f(), f()) * 0.02,
                };
                let tri = TriSetup::new(&corners, s.dbary, &shader);
                if case % 4 == 1 {
                    write_span_in::<_, DEPTH>(&mut a, &s, &tri, &shader, &mut SpanCounts::default());
                }
                let mut b = a.clone();
                let (mut na, mut nb) = (SpanCounts::default(), SpanCounts::default());
                write_span::<_, DEPTH>(&mut a, &s, &tri, &shader, &mut na);
                write_span_in::<_, DEPTH>(&mut b, &s, &tri, &shader, &mut nb);
                let px = |t: &Target| {
                    let c: Vec<_> = t.color.iter().map(|c| c.to_array().map(f32::to_bits)).collect();
                    (
                        c,
                        t.depth.iter().map(|d| d.to_bits()).collect::<Vec<_>>(),
                        t.covered.clone(),
                    )
                };
                assert_eq!(px(&a), px(&b), "{case}: {s:?}");
                assert_eq!((na.fragments, na.shaded), (nb.fragments, nb.shaded));
                seen[0] += na.shaded;
                seen[1] += na.fragments - na.shaded;
                seen[2] += u64::from(case % 7 == 0) * na.shaded;
            }
            seen
        }
        let [shaded, refused, nan] = check::<true>();
        assert!(
            shaded > 5_000 && refused > 5_000 && nan > 1_000,
            "{shaded} {refused} {nan}"
        );
        let [shaded, refused, _] = check::<false>();
        assert!(shaded == 21_000 && refused == 0, "{shaded} {refused}");
    }
}
