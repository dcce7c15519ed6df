//! A small triangle's covered samples shaded from planes, four at a time
//! whatever their rows: the Phong writer of covered boxes.
//!
//! Input: a [`PlaneBox`] (a triangle's box of up to eight by eight sample
//! centres as triage covers it: its first centre, the exact path's
//! weights there and their steps per column and row, and the covered
//! centres as a mask and their count), the
//! triangle's [`Projected`] corners and a smooth [`Phong`] shader without
//! a per-sample light. Output: colour, depth and coverage for every
//! covered sample, and the counts (as [`write_spans`](super::write_spans)
//! gives them).
//!
//! Every value a sample needs is affine on the screen: the barycentrics
//! `b`, `q = b/w`, the numerators `Σ qᵢ·nᵢ` and `Σ qᵢ·pᵢ`, `Σq` and the
//! depth `b·z`. Each is set up once per triangle as a plane over the box,
//! `v₀ + c·v_c + r·v_r` at column `c` and row `r` of the box (`v₀` from
//! the exact path's weights of the edge values at the box's first
//! centre, the steps from their steps per column and row); a sample's
//! lanes then need only its column and row, so any four covered samples
//! of the triangle share a group of lanes, however its rows are cut. The
//! span writers set up each span (~150 instructions with the span itself
//! on a dense mesh at 640×480, where spans are one to three samples
//! long) and light a span's samples in groups of their own, a span of
//! one queued for the resolve.
//!
//! Cost: a sample's values are two products more a coordinate than a
//! span's step; its depth, colour and coverage are read and written lane
//! by lane (the four may lie in different rows), at indices read from the
//! target's table of a box's 64 offsets (~266 instructions a group of
//! four, ~460 a triangle's set-up, at 640×480). Accuracy: the values
//! differ from the span writers' in rounding only (a plane stepped up to
//! seven columns and rows from the box's first centre, against a span's
//! weights at its own first sample); the frames of the sphere and the
//! torus at 640×480 differ in a few channel steps of 255 (PERFORMANCE.md).
//! Every path draws a triangle that qualifies so — triage's boxes, and
//! the fill one triangle at a time (`triage::plane_box`) — so the frames
//! do not depend on the path. Slivers keep their spans (triage's box test
//! counts none for the planes where a weight could pass [`STEADY`]). The
//! bound on the weights does
//! not cover how unequal the corners' `1/w` are; on triangles of a few
//! samples they hardly differ.
//!
//! Counters: the planes come before the deferral, so a triangle of one
//! sample a row, or the one-sample spans of another, that covers three
//! samples or more is lit when written; where a later triangle of the
//! object hides one of its samples, that lighting is counted, where the
//! resolve would have skipped it (`illuminations` on
//! `examples/two-objects.toml` at 160×60 braille: 20,813 → 20,839; the
//! 18 checked configurations: the same). Keeping the triangles of one
//! sample a row deferred (a flag from triage's lanes, the same test one
//! by one) cost the sphere at 640×480 +1.1% and the torus +0.8%
//! instructions.

use glam::{Vec3, Vec3A, Vec4};

use super::quad::{Lanes3, smooth_lanes};
use super::{Phong, Projected, SpanCounts, geometry, lin};
use crate::target::{Rect, Target};

/// A triangle's covered box, as triage's lanes cover it, with its
/// barycentric weights as a plane, `b₀ + c·b_c + r·b_r` at column `c`
/// and row `r` (`triage::Boxes::plane`: the exact path's weights of the
/// same integers).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct PlaneBox {
    /// The box's first sample column and row.
    pub x0: u32,
    /// See `x0`.
    pub y0: u32,
    /// The weights at the first centre, `(E as f64 · (1 / A)) as f32` of
    /// the edge values opposite corners 0, 1 and 2.
    pub b0: Vec3A,
    /// Their steps per column, the same of the edges' steps.
    pub bx: Vec3A,
    /// Their steps per row.
    pub by: Vec3A,
    /// The covered centres: bit `8·row + column` of the box.
    pub mask: u64,
    /// How many: `mask`'s bits, counted in triage's lanes.
    pub count: u32,
}

/// Bit `k = 8·row + column` of a box's column (`rows` false) or row, as
/// a float, for every `k`.
const fn coordinates(rows: bool) -> [f32; 64] {
    let mut c = [0.0; 64];
    let mut k = 0;
    while k < 64 {
        c[k] = if rows { k / 8 } else { k % 8 } as f32;
        k += 1;
    }
    c
}

/// The column of each bit of a box ([`coordinates`]).
const COLUMN: [f32; 64] = coordinates(false);
/// The row of each bit of a box.
const ROW: [f32; 64] = coordinates(true);

/// The set bits of each four-bit number.
const ONES: [u8; 16] = [0, 1, 1, 2, 1, 2, 2, 3, 1, 2, 2, 3, 2, 3, 3, 4];

/// The fewest covered samples for which a triangle is drawn from planes:
/// a plane's setup (~460 instructions) pays where a triangle has several
/// spans. Callgrind at 640×480, sphere and torus: from 2, 17.99 and 27.55
/// M a frame; from 3, 18.06 and 26.41 M; from 4, 18.21 and 27.16 M; from
/// 8, 19.09 and 28.00 M (most of the torus's triangles cover two or three
/// samples, where the spans and the resolve's queue cost less than a
/// plane's setup). Measured as the
/// count was read from the masks; counted in the lanes now (`triage`'s
/// `BoxFour`), from 3: 18.34 and 26.33 M.
pub const PLANES_FROM: u32 = 3;

/// The largest weight a plane may reach within seven columns and rows
/// of its box's first centre, in magnitude: a value there rounds to
/// within about 4·2⁻²⁴ of this, ~3·10⁻⁵ in a weight, where a colour
/// channel's step is 1/255. A sliver whose weights could pass it (its
/// covered samples would cancel large terms) is left to its spans,
/// whose weights are exact at each span's first sample: triage's box
/// test counts its samples as none for the planes (`triage::Boxes::count`,
/// estimated in `f32` lanes, a bound of the box's largest extent, not
/// its own), on every path alike.
pub const STEADY: f32 = 128.0;

/// A three-vector plane over the box, in lanes: `o + c·x + r·y`.
#[derive(Clone, Copy)]
struct Plane3 {
    o: Lanes3,
    x: Lanes3,
    y: Lanes3,
}

impl Plane3 {
    /// `Σ mᵢ·qᵢ` as a plane, from `q`'s value and steps.
    #[inline(always)]
    fn new(m: &[Vec3A; 3], (q0, qx, qy): (Vec3A, Vec3A, Vec3A)) -> Self {
        Plane3 {
            o: Lanes3::splat(lin(m, q0)),
            x: Lanes3::splat(lin(m, qx)),
            y: Lanes3::splat(lin(m, qy)),
        }
    }

    /// The values at columns `c` and rows `r`.
    #[inline(always)]
    fn at(&self, c: Vec4, r: Vec4) -> Lanes3 {
        Lanes3 {
            x: (self.o.x + self.x.x * c) + self.y.x * r,
            y: (self.o.y + self.x.y * c) + self.y.y * r,
            z: (self.o.z + self.x.z * c) + self.y.z * r,
        }
    }
}

/// A scalar plane, in lanes.
#[derive(Clone, Copy)]
struct Plane1 {
    o: Vec4,
    x: Vec4,
    y: Vec4,
}

impl Plane1 {
    #[inline(always)]
    fn new(o: f32, x: f32, y: f32) -> Self {
        Plane1 {
            o: Vec4::splat(o),
            x: Vec4::splat(x),
            y: Vec4::splat(y),
        }
    }

    #[inline(always)]
    fn at(&self, c: Vec4, r: Vec4) -> Vec4 {
        (self.o + self.x * c) + self.y * r
    }
}

/// Draw the covered samples of box `b` of a triangle with corners `proj`
/// under `shader`, with or without a depth test; marks the dirty
/// rectangle and returns the counts (the caller records them).
#[inline(always)]
pub fn write_box<const D: bool, const S: bool, const G: u8, const DEPTH: bool>(
    t: &mut Target,
    b: &PlaneBox,
    proj: &[Projected; 3],
    shader: &Phong<'_, D, S, true, G>,
) -> SpanCounts {
    debug_assert_ne!(G, geometry::ANY);
    debug_assert_ne!(b.mask, 0);
    let z = Vec3A::new(proj[0].z, proj[1].z, proj[2].z);
    let inv_w = Vec3A::new(proj[0].inv_w, proj[1].inv_w, proj[2].inv_w);
    let (b0, bx, by) = (b.b0, b.bx, b.by);
    let q = (b0 * inv_w, bx * inv_w, by * inv_w);
    let n = Plane3::new(&shader.normals, q);
    // The vector to the eye, `Σ qᵢ·(e − pᵢ)` (= `e·Σq − Σ qᵢ·pᵢ`), one
    // plane: no product by `Σq` a sample.
    let e_pos = shader.c.eye_pos;
    let to_eye = Plane3::new(&shader.world.map(|p| e_pos - p), q);
    let sum = Plane1::new(q.0.element_sum(), q.1.element_sum(), q.2.element_sum());
    let depth = Plane1::new(b0.dot(z), bx.dot(z), by.dot(z));
    let base = b.y0 as usize * t.width() as usize + b.x0 as usize;
    let eye = shader.c.lanes.eye;
    let (all, first) = (b.mask, b.mask.trailing_zeros());
    // The per-sample arrays cut to one length: an index is checked once,
    // not once an array.
    let len = t.covered.len();
    let offsets = &t.box_offsets;
    let (colors, covered, depths) = (&mut t.color[..len], &mut t.covered[..len], &mut t.depth[..len]);
    let mut mask = all;
    let mut shaded = 0u32;
    while mask != 0 {
        // The next four covered centres (bit indices); past the last, a
        // copy of the first (inside the grid), never written.
        let mut bits = [first; 4];
        let mut live = 0u32;
        for (j, bit) in bits.iter_mut().enumerate() {
            if mask != 0 {
                *bit = mask.trailing_zeros();
                live |= 1 << j;
                mask &= mask - 1;
            }
        }
        let at = bits.map(|k| base + offsets[k as usize & 63] as usize);
        let (c, r) = (
            Vec4::from_array(bits.map(|k| COLUMN[k as usize & 63])),
            Vec4::from_array(bits.map(|k| ROW[k as usize & 63])),
        );
        let d = depth.at(c, r);
        let mut pass = live;
        if DEPTH {
            let old = Vec4::from_array(at.map(|i| depths[i]));
            pass &= (!d.cmpge(old)).bitmask();
        }
        if pass == 0 {
            continue;
        }
        let s = sum.at(c, r);
        let (nu, ok) = n.at(c, r).unit();
        let nu = match ok.all() {
            true => nu,
            false => nu.select(ok, Lanes3::splat(shader.face_fallback())),
        };
        let to_eye = match G {
            geometry::VIEW => to_eye.at(c, r).pick(s.cmpgt(Vec4::ZERO), eye),
            _ => Lanes3::splat(Vec3A::ZERO),
        };
        let col = smooth_lanes::<D, S, G>(shader.c, nu, to_eye);
        let mut four = [Vec3::ZERO; 4];
        col.store(&mut four);
        for j in (0..4).filter(|j| pass >> j & 1 == 1) {
            let i = at[j];
            colors[i] = four[j];
            covered[i] = true;
            if DEPTH {
                depths[i] = d[j];
            }
        }
        // A four's count from a table (SSE2 has no population count).
        shaded += u32::from(ONES[pass as usize]);
    }
    if t.counts_fragments() {
        let mut m = all;
        while m != 0 {
            let i = base + t.box_offsets[m.trailing_zeros() as usize & 63] as usize;
            t.count_fragments(i..i + 1);
            m &= m - 1;
        }
    }
    // The rows and columns the covered centres span.
    let cols = all | all >> 32;
    let cols = cols | cols >> 16;
    let cols = (cols | cols >> 8) as u32 & 255;
    t.mark_rect(Rect {
        x0: b.x0 + cols.trailing_zeros(),
        y0: b.y0 + first / 8,
        x1: b.x0 + 32 - cols.leading_zeros(),
        y1: b.y0 + (63 - all.leading_zeros()) / 8 + 1,
    });
    SpanCounts {
        fragments: u64::from(b.count),
        shaded: u64::from(shaded),
    }
}
