//! The vertex stage: every mesh vertex transformed once per frame.
//!
//! Input: object-space positions ([`PositionLanes`]), the object's
//! model-view-projection matrix and, from cluster culling, which runs of
//! four vertices are needed (the others are skipped). Output, per vertex:
//! its outcode (a byte); inside the clip volume, its position in the exact
//! rasterizer's fixed point ([`Snapped`]); a [`Projected`]: sample
//! coordinates, depth and 1/w; and the triage's copy of the fixed-point
//! position as `f32` ([`Lanes`], NaN where unusable). The position and the
//! projection are meaningful only where the outcode is 0. Clip coordinates are not kept: the rare triangles that
//! need them (clipping, culled outlines) recompute them with [`clip_of`].
//!
//! Four vertices go through together, one per SIMD lane (glam's `Vec4`,
//! SSE2 on x86-64): the transform, the six plane tests, the divide and the
//! fixed-point rounding each run once per four vertices ([`snap_lanes`]
//! rounds in `f32` lanes to the integers `exact::to_fixed` gives in
//! `f64`), and so does the conversion to `i32`, on the positions
//! interleaved two vertices a vector ([`lane_ints`]). Every lane
//! performs the very operations, in the same order, of the scalar
//! [`clip_of`], [`clip::outcode`], [`project`] and `exact::snap` (tested
//! bit for bit), so a vertex lands on the same fixed-point position
//! whether it came through here or through the clipper — the mesh stays
//! watertight across clipped and unclipped triangles. The positions come
//! four at a time ([`PositionLanes`], built once per mesh), so a lane
//! set's coordinates are three loads, and the outputs are stored a vector
//! at a time: the outcodes as one 4-byte store, the positions two to a
//! vector (the outcode is not in [`Snapped`], which would break that).
//! Cost: about 47 instructions per vertex (the scalar stage takes 112).

use glam::{I64Vec2, Mat4, Vec2, Vec3, Vec4};

use crate::clip::{self, GUARD};
use crate::mesh::lanes::PositionLanes;
#[cfg(test)]
use crate::raster::exact;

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

/// A vertex's snapped position, meaningful where its outcode (kept
/// beside it, one byte per vertex) is 0. Eight bytes, so that the stage
/// stores two of them with one vector store.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, bytemuck::Pod, bytemuck::Zeroable)]
#[repr(C)]
pub struct Snapped {
    /// Fixed-point x (8 fractional bits).
    pub x: i32,
    /// Fixed-point y.
    pub y: i32,
}

impl Snapped {
    /// The fixed-point position as the rasterizer takes it.
    #[must_use]
    #[inline]
    pub fn fixed(self) -> I64Vec2 {
        I64Vec2::new(i64::from(self.x), i64::from(self.y))
    }
}

/// `exact::to_fixed` of four coordinates at once, as `f32`: bit for bit
/// the same integers. `c·256` is exact (a power of two), and rounding it
/// half away from zero is the truncation of `t ± pred(½)` (the float just
/// below ½, with the sign of `t`) in `f32` arithmetic: under 2²², the sum
/// rounds across an integer exactly where `t + ½` reaches it; in [2²²,
/// 2²³), where a step is ½, `k` stays `k` and `k + ½` goes to `k + 1`; at
/// and above 2²³ `t` is an integer and the sum rounds back to it; and
/// rounding is symmetric in sign (checked on every coordinate of the guard
/// band, `snap_lanes_is_to_fixed_on_every_float`). The `+ 0` makes a
/// zero positive, as the integer is: SSE2's truncation never gives −0,
/// but NEON's (`vrndq_f32`) keeps the sign of −0.3. (Five operations fewer
/// a vector than truncating `t` and adding ±1 where the fraction is at
/// least ½.)
#[must_use]
#[inline]
pub fn snap_lanes(c: Vec4) -> Vec4 {
    let t = c * Vec4::splat(256.0);
    (t + Vec4::splat(BELOW_HALF).copysign(t)).trunc() + Vec4::ZERO
}

/// The largest `f32` below ½ ([`snap_lanes`]).
const BELOW_HALF: f32 = 0.499_999_97;

/// The integers held by four integer-valued lanes within ±2²⁹ (what
/// [`snap_lanes`] gives inside the guard band). Under 2²² in magnitude —
/// 16,384 samples, which on a grid under about 1,000 samples wide covers
/// the whole guard band — adding
/// 1.5·2²³ puts each in the binade where one unit is one ulp, so its bits
/// less those of 1.5·2²³ are the integer: one add and one integer
/// subtract for four lanes, where `as i32` costs six instructions per lane
/// (saturation and NaN checks). Anything larger is converted lane by
/// lane, exactly.
#[must_use]
#[inline]
pub fn lane_ints(v: Vec4) -> [i32; 4] {
    if v.abs().cmplt(Vec4::splat(TRIAGE_RANGE)).all() {
        let sums: [f32; 4] = (v + Vec4::splat(ROUND_MAGIC)).to_array();
        sums.map(from_magic_sum)
    } else {
        v.to_array().map(|x| x as i32)
    }
}

/// The clip-space position of `p` under `m`, exactly as the vertex stage
/// computes it.
#[must_use]
#[inline]
pub fn clip_of(m: &Mat4, p: Vec3) -> Vec4 {
    *m * p.extend(1.0)
}

/// The perspective divide and the viewport transform: divide by w, then
/// map NDC (x right, y up, both in [−1, 1] on screen) to sample
/// coordinates of a `w × h` sample grid, x right and y down. NDC x = −1 is
/// the grid's left edge (0) and +1 its right edge (`w`); y is flipped
/// (`1 − ndc.y`), so NDC y = +1, the top, is row 0. `z` is the depth z/w,
/// in [0, 1] from the near plane to the far one (the clip volume's
/// `0 ≤ z ≤ w`). Only called for points inside the clip volume, where
/// w > 0 (w ≥ near in perspective, 1 in orthographic).
#[must_use]
#[inline]
pub fn project(clip: Vec4, w: f32, h: f32) -> Projected {
    let inv_w = 1.0 / clip.w;
    let ndc = clip.truncate() * inv_w;
    Projected {
        screen: Vec2::new((ndc.x + 1.0) * 0.5 * w, (1.0 - ndc.y) * 0.5 * h),
        z: ndc.z,
        inv_w,
    }
}

/// One lane set's outputs: four [`Snapped`], outcodes, [`Projected`] and
/// triage positions.
type Out4<'a> = (
    &'a mut [Snapped],
    &'a mut [u8],
    &'a mut [Projected],
    &'a mut [[f32; 2]],
);

/// The triage's copy of the snapped positions: `xy[i]` is vertex i's
/// fixed-point `[x, y]` as `f32`, or NaN. The pair is one 8-byte load,
/// where two arrays took two (triage gathers three corners of four
/// triangles at a time). A power of two long, at least the vertex count,
/// so an index masked by [`Lanes::mask`] needs no bounds check (entries
/// beyond the mesh are never read).
#[derive(Clone, Debug, Default)]
pub struct Lanes {
    /// `[x, y]` per vertex.
    pub xy: Vec<[f32; 2]>,
}

impl Lanes {
    /// Room for `n` vertices, rounded up to a power of two.
    fn resize(&mut self, n: usize) {
        self.xy.resize(n.next_power_of_two(), [f32::NAN; 2]);
    }

    /// `len − 1`: what a vertex index is masked with.
    #[must_use]
    pub fn mask(&self) -> usize {
        self.xy.len().saturating_sub(1)
    }
}

/// Fixed-point coordinates under this magnitude (2²², 16,384 samples) are
/// also given to the triage as `f32` (`pipeline::triage`, which needs
/// their differences and `(c − 128)/256` exact); under it, too,
/// [`ROUND_MAGIC`] rounds exactly.
pub const TRIAGE_RANGE: f32 = 4_194_304.0;

/// 1.5·2²³: added to a float under 2²² in magnitude, it rounds it to an
/// integer, which the sum's low mantissa bits then hold.
pub const ROUND_MAGIC: f32 = 12_582_912.0;

/// The integer a float under 2²² in magnitude rounded to, from `sum`, its
/// sum with [`ROUND_MAGIC`]: the sum's bits less the constant's.
#[must_use]
#[inline(always)]
pub fn from_magic_sum(sum: f32) -> i32 {
    sum.to_bits().wrapping_sub(ROUND_MAGIC.to_bits()) as i32
}

/// Transform, classify, project and snap `positions` for a `w × h` sample
/// grid into `snapped`, `codes` (outcodes), `proj` and `xy` (resized to
/// match, `xy` to a power of two; `xy` holds the fixed-point position as
/// `f32`, NaN where the vertex is outside or at or beyond
/// [`TRIAGE_RANGE`]). Returns whether any
/// vertex is outside the clip volume. With `needed` (one flag per run of
/// four vertices), a run not needed is skipped, its entries left as they
/// were (only triangles of culled clusters use them; see
/// `cull::cluster`).
pub fn transform(
    m: &Mat4,
    positions: &PositionLanes,
    (w, h): (f32, f32),
    (snapped, codes): (&mut Vec<Snapped>, &mut Vec<u8>),
    proj: &mut Vec<Projected>,
    xy: &mut Lanes,
    needed: Option<&[bool]>,
) -> bool {
    let n = positions.len();
    // Sized once per mesh size, then overwritten in place: no pushes.
    snapped.resize(n, Snapped::default());
    codes.resize(n, 0);
    proj.resize(n, Projected::default());
    xy.resize(n);
    let mut any = 0u8;
    let (body, tail) = (n / 4 * 4, n % 4);
    let xy4 = xy.xy[..body].chunks_exact_mut(4);
    let quads = positions.quads();
    let lanes = quads[..body / 4].iter().zip(
        snapped[..body]
            .chunks_exact_mut(4)
            .zip(codes[..body].chunks_exact_mut(4))
            .zip(proj[..body].chunks_exact_mut(4))
            .zip(xy4),
    );
    match needed {
        None => {
            for (p, (((s, c), q), xy)) in lanes {
                any |= four(m, p, (w, h), (s, c, q, xy));
            }
        }
        Some(needed) => {
            for ((p, (((s, c), q), xy)), &n) in lanes.zip(needed) {
                if n {
                    any |= four(m, p, (w, h), (s, c, q, xy));
                }
            }
        }
    }
    if tail > 0 {
        // The last one to three vertices (padded with copies of the first).
        let p = &quads[body / 4];
        let (mut s, mut q) = ([Snapped::default(); 4], [Projected::default(); 4]);
        let (mut c, mut g) = ([0u8; 4], [[0.0; 2]; 4]);
        any |= four(m, p, (w, h), (&mut s, &mut c, &mut q, &mut g));
        snapped[body..].copy_from_slice(&s[..tail]);
        codes[body..].copy_from_slice(&c[..tail]);
        proj[body..].copy_from_slice(&q[..tail]);
        xy.xy[body..n].copy_from_slice(&g[..tail]);
    }
    any != 0
}

/// Where `clip::outcode` of the clip positions `(cx, cy, cz, cw)` is 0:
/// its six plane tests, all lanes at once, each pair `g + c ≥ 0 ∧ g − c ≥
/// 0` as `g − |c| ≥ 0`. That is the same test for every float: for c < 0
/// it is `g + c` itself and the other member follows (g ≥ |c|), as it
/// does for c ≥ 0; NaN fails both forms, and so does `g = c = ∞` (∞ − ∞).
/// Four planes' instructions instead of six (tested against `outcode` on
/// every combination of the special values).
#[inline(always)]
fn inside_lanes(cx: Vec4, cy: Vec4, cz: Vec4, cw: Vec4) -> glam::BVec4A {
    let g = Vec4::splat(GUARD) * cw;
    let zero = Vec4::ZERO;
    cz.cmpge(zero) & (cw - cz).cmpge(zero) & (g - cx.abs()).cmpge(zero) & (g - cy.abs()).cmpge(zero)
}

/// Four vertices, one per lane. Returns the OR of their outcodes.
#[inline(always)]
fn four(m: &Mat4, &[x, y, z]: &[Vec4; 3], (w, h): (f32, f32), (s, out_codes, q, xy): Out4) -> u8 {
    // Row r of the clip position: ((m0r·x + m1r·y) + m2r·z) + m3r·1, the
    // order of glam's matrix × vector.
    let row = |r: usize| {
        let c = |k: usize| Vec4::splat(m.col(k)[r]);
        ((c(0) * x + c(1) * y) + c(2) * z) + c(3) * Vec4::ONE
    };
    let (cx, cy, cz, cw) = (row(0), row(1), row(2), row(3));
    let inside = inside_lanes(cx, cy, cz, cw);
    let zero = Vec4::ZERO;
    // `project`, four lanes.
    let inv_w = Vec4::ONE / cw;
    let sx = (cx * inv_w + Vec4::ONE) * Vec4::splat(0.5) * Vec4::splat(w);
    let sy = (Vec4::ONE - cy * inv_w) * Vec4::splat(0.5) * Vec4::splat(h);
    let sz = cz * inv_w;
    // The snap of `exact::snap` (its range check is implied by the guard
    // band), in lanes; 0 where the vertex is outside.
    let fx = Vec4::select(inside, snap_lanes(sx), zero);
    let fy = Vec4::select(inside, snap_lanes(sy), zero);
    let mut codes = [0u8; 4];
    let mut any = 0;
    let inside_bits = inside.bitmask();
    if inside_bits != 0b1111 {
        for (k, code) in codes.iter_mut().enumerate() {
            if inside_bits >> k & 1 == 0 {
                *code = clip::outcode(Vec4::new(cx[k], cy[k], cz[k], cw[k]));
                any |= *code;
            }
        }
    }
    out_codes[..4].copy_from_slice(&codes);
    // Positions interleaved, `[x, y]` per vertex: two vector stores for
    // the four, as integers and (for the triage) as `f32`, NaN where a
    // lane is outside or too far out for f32 to step it exactly.
    let (lo, hi) = (
        Vec4::new(fx.x, fy.x, fx.y, fy.y),
        Vec4::new(fx.z, fy.z, fx.w, fy.w),
    );
    let ints: &mut [i32] = bytemuck::cast_slice_mut(&mut s[..4]);
    ints[0..4].copy_from_slice(&lane_ints(lo));
    ints[4..8].copy_from_slice(&lane_ints(hi));
    let near = Vec4::splat(TRIAGE_RANGE);
    let exact = inside & fx.abs().cmplt(near) & fy.abs().cmplt(near);
    let (gx, gy) = (
        Vec4::select(exact, fx, Vec4::NAN),
        Vec4::select(exact, fy, Vec4::NAN),
    );
    let f: &mut [f32] = bytemuck::cast_slice_mut(&mut xy[..4]);
    Vec4::new(gx.x, gy.x, gx.y, gy.y).write_to_slice(&mut f[0..4]);
    Vec4::new(gx.z, gy.z, gx.w, gy.w).write_to_slice(&mut f[4..8]);
    let cols = Mat4::from_cols(sx, sy, sz, inv_w).transpose();
    for (k, q) in q[..4].iter_mut().enumerate() {
        let c = cols.col(k);
        *q = Projected {
            screen: Vec2::new(c.x, c.y),
            z: c.z,
            inv_w: c.w,
        };
    }
    any
}

/// The scalar definition the lanes follow, for tests.
#[cfg(test)]
fn reference(m: &Mat4, p: Vec3, (w, h): (f32, f32)) -> (Snapped, u8, Option<Projected>) {
    let c = clip_of(m, p);
    let code = clip::outcode(c);
    if code != 0 {
        return (Snapped { x: 0, y: 0 }, code, None);
    }
    let q = project(c, w, h);
    let f = exact::snap(q.screen).expect("inside the guard band the snap succeeds");
    let s = Snapped {
        x: f.x as i32,
        y: f.y as i32,
    };
    (s, code, Some(q))
}

#[cfg(test)]
mod lane_int_tests {
    use super::*;

    #[test]
    fn lane_integers_are_the_conversions_at_every_magnitude() {
        // Both sides of each power of two up to 2²⁹, both signs, and the
        // switch between the two methods at 2²².
        let mut vals = vec![0.0f32, -0.0, 1.0, -1.0];
        for e in 0..=29 {
            let p = (1u32 << e) as f32;
            for v in [p - 1.0, p, p + 1.0] {
                vals.extend([v, -v]);
            }
        }
        for chunk in vals.chunks(4) {
            let mut a = [0.0f32; 4];
            a[..chunk.len()].copy_from_slice(chunk);
            assert_eq!(lane_ints(Vec4::from_array(a)), a.map(|x| x as i32), "{a:?}");
        }
        // All four under the bound, one over: the fallback keeps all exact.
        let a = [5.0, -7.0, 4_194_304.0, 3.0];
        assert_eq!(lane_ints(Vec4::from_array(a)), [5, -7, 4_194_304, 3]);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::camera;
    use crate::scene::Camera;

    #[test]
    fn lane_rounding_is_to_fixed_on_ties_and_at_every_scale() {
        let mut cs = Vec::new();
        for k in -2000i32..2000 {
            // Exact ties (k + ½)/256, and one ulp either side of them.
            let tie = (k as f32 + 0.5) / 256.0;
            cs.extend([tie, tie.next_up(), tie.next_down(), k as f32 / 256.0]);
        }
        for e in 0..31 {
            // Up to the guard band's ±2²¹ samples, where c·256 ≥ 2²³ is
            // already an integer.
            let big = (1u64 << e) as f32 / 256.0 * 3.0;
            cs.extend([big, -big, big.next_up(), -big.next_down(), big + 0.5 / 256.0]);
        }
        cs.extend([0.0, -0.0, 1e-30, -1e-30]);
        for c in cs.chunks(4) {
            let mut lanes = [0.0; 4];
            lanes[..c.len()].copy_from_slice(c);
            let r = snap_lanes(Vec4::from_array(lanes));
            for (k, &c) in c.iter().enumerate() {
                if c.abs() <= exact::MAX_COORD {
                    assert_eq!(r[k] as i64, exact::to_fixed(c), "{c}");
                    assert_eq!(r[k], exact::to_fixed(c) as f32, "{c}");
                }
            }
        }
    }

    /// [`snap_lanes`] is `to_fixed`, bit for bit (signed zeros included),
    /// on every float coordinate within ±[`exact::MAX_COORD`], both signs:
    /// about 2.2·10⁹ of them. Some seconds in a release build: `cargo test
    /// --release -- --ignored snap_lanes_is_to_fixed_on_every_float`.
    #[test]
    #[ignore = "every coordinate of the guard band: run by hand in a release build"]
    fn snap_lanes_is_to_fixed_on_every_float() {
        assert_eq!(BELOW_HALF, f32::from_bits(0.5f32.to_bits() - 1));
        let top = exact::MAX_COORD.to_bits();
        let mut wrong = 0u64;
        for sign in [0, 1 << 31] {
            for b in (0..=top).step_by(4) {
                let c = [0, 1, 2, 3].map(|k| f32::from_bits((b + k).min(top) | sign));
                let r = snap_lanes(Vec4::from_array(c));
                for (k, &c) in c.iter().enumerate() {
                    wrong += u64::from(r[k].to_bits() != (exact::to_fixed(c) as f32).to_bits());
                }
            }
        }
        assert_eq!(wrong, 0);
    }

    /// [`snap_lanes`] against `to_fixed` on a million coordinates spread
    /// over every binade up to the guard band, both signs: random ones,
    /// and ties with the floats either side of them (the exhaustive check
    /// above is run by hand).
    #[test]
    fn snap_lanes_is_to_fixed_across_the_binades() {
        let mut next = crate::raster::exact::lcg(0x6a09_e667_f3bc_c909);
        let mut checked = 0;
        for _ in 0..250_000 {
            // A random float below 2²¹ samples: a random exponent and mantissa.
            let bits = (next(148) as u32 + 1) << 23 | next(1 << 23) as u32;
            let c = f32::from_bits(bits.min(exact::MAX_COORD.to_bits()));
            let c = if next(2) == 1 { -c } else { c };
            // A tie of c's binade (on c's side of zero), and the floats
            // either side of it.
            let tie = ((c * 256.0).trunc() + 0.5f32.copysign(c)) / 256.0;
            let lanes = [c, tie.next_down(), tie, tie.next_up()];
            let r = snap_lanes(Vec4::from_array(lanes));
            for (k, &c) in lanes.iter().enumerate() {
                if c.abs() <= exact::MAX_COORD {
                    assert_eq!(r[k].to_bits(), (exact::to_fixed(c) as f32).to_bits(), "{c:e}");
                    checked += 1;
                }
            }
        }
        assert!(checked > 990_000, "{checked}");
    }

    /// The lanes' inside test is `outcode == 0` on every combination of
    /// signed zeros, infinities, NaN, the guard band's edges and their
    /// neighbours, and ordinary values.
    #[test]
    fn the_inside_lanes_are_outcode_zero_on_special_values() {
        let up = |v: f32| f32::from_bits(v.to_bits() + 1);
        // With cw = 1 and 2 the band's edges are ±GUARD and ±2·GUARD.
        let vals = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            2.0,
            GUARD,
            -GUARD,
            up(GUARD),
            -up(GUARD),
            2.0 * GUARD,
            f32::MIN_POSITIVE,
            f32::MAX,
            -f32::MAX,
            f32::INFINITY,
            f32::NEG_INFINITY,
            f32::NAN,
        ];
        let mut checked = 0;
        for &cw in &vals {
            for &cz in &vals {
                for &cy in &vals {
                    for cx in vals.chunks_exact(4).map(Vec4::from_slice) {
                        let (y, z, w) = (Vec4::splat(cy), Vec4::splat(cz), Vec4::splat(cw));
                        let got = inside_lanes(cx, y, z, w).bitmask();
                        for k in 0..4 {
                            let want = clip::outcode(Vec4::new(cx[k], cy, cz, cw)) == 0;
                            assert_eq!(got >> k & 1 == 1, want, "({}, {cy}, {cz}, {cw})", cx[k]);
                            checked += 1;
                        }
                    }
                }
            }
        }
        assert_eq!(checked, 16usize.pow(4));
    }

    #[test]
    fn the_lanes_are_the_scalar_stage_bit_for_bit() {
        let view = camera::view(&Camera::default(), 160, 96, 1.0).unwrap();
        let m = view.view_proj * Mat4::from_rotation_y(0.7) * Mat4::from_scale(Vec3::splat(1.7));
        // A deterministic spread: inside, outside every plane, behind the
        // eye, on sample centres and half-way between fixed-point steps.
        let mut seed = 0x2545_f491_4f6c_dd1du64;
        let mut next = || {
            seed = seed.wrapping_mul(6_364_136_223_846_793_005).wrapping_add(1);
            ((seed >> 40) as f32 / (1u64 << 24) as f32) * 2.0 - 1.0
        };
        let mut pts: Vec<Vec3> = (0..4001)
            .map(|_| Vec3::new(next() * 3.0, next() * 3.0, next() * 8.0))
            .collect();
        pts.extend([
            Vec3::ZERO,
            Vec3::splat(f32::NAN),
            Vec3::new(0.0, 0.0, 6.0),
            Vec3::splat(1e30),
        ]);
        let (mut s, mut codes, mut q, mut xy) = (Vec::new(), Vec::new(), Vec::new(), Lanes::default());
        let lanes = PositionLanes::new(&pts);
        let any = transform(
            &m,
            &lanes,
            (160.0, 96.0),
            (&mut s, &mut codes),
            &mut q,
            &mut xy,
            None,
        );
        assert!(any);
        let (mut inside, mut outside) = (0, 0);
        for (k, &p) in pts.iter().enumerate() {
            let (rs, rc, rq) = reference(&m, p, (160.0, 96.0));
            assert_eq!((s[k], codes[k]), (rs, rc), "{p}");
            // The triage's copy: the same integers, or NaN.
            let near = |c: i32| rc == 0 && (c.abs() as f32) < TRIAGE_RANGE;
            match near(rs.x) && near(rs.y) {
                true => assert_eq!(xy.xy[k], [rs.x as f32, rs.y as f32], "{p}"),
                false => assert!(xy.xy[k][0].is_nan() && xy.xy[k][1].is_nan(), "{p}"),
            }
            if let Some(rq) = rq {
                assert_eq!(
                    q[k].screen.to_array().map(f32::to_bits),
                    rq.screen.to_array().map(f32::to_bits)
                );
                assert_eq!(
                    (q[k].z.to_bits(), q[k].inv_w.to_bits()),
                    (rq.z.to_bits(), rq.inv_w.to_bits())
                );
                inside += 1;
            } else {
                outside += 1;
            }
        }
        assert!(
            inside > 1000 && outside > 500,
            "{inside} inside, {outside} outside"
        );
    }
}
