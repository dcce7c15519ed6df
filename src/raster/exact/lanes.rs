//! The rows of a narrow box, four columns per `f32` lane set.
//!
//! Input: a triangle's fixed-point corners and its box of candidate
//! samples, at most 8 columns wide. Output: the same [`Span`]s as the
//! `i64` setup and scalar scan (`Setup`, `narrow_rows`), weights bit for
//! bit, or `false` (nothing emitted) when this box cannot be done in
//! lanes.
//!
//! The edge values at the samples of the box are integers; when every
//! one of them is at most 2²⁴ in magnitude, `f32` holds them exactly, and
//! so do the lanes' sums (each is such a value). The triangle's extents
//! alone bound them (an edge value is twice the area of a triangle inside
//! the bounding box, so at most the box's area: [`exact`]), which costs
//! one product per triangle and refuses only tall slivers. Under that
//! bound the whole setup is exact in `f32` too ([`Small`]: corners
//! relative to a centre of the box, area, edges, biases), so a narrow
//! triangle needs no `i64` setup at all. A row then costs one
//! addition per edge and lane set, two minimums and a compare — the
//! covered columns as a bit mask, whose lowest and highest bits are the
//! span's ends (coverage in a row is contiguous) — where the scalar scan
//! walks in from both ends with a data-dependent branch per sample, which
//! a branch predictor misses about once per row. Lanes past the box's
//! last column are masked off: their values may round, they decide
//! nothing. Cost (callgrind, the sphere at 640×480): ~275 instructions
//! per triangle before its rows, the call from the triangle loop
//! included; ~45 a row; ~50 a span, whose weights are formed in `f64`
//! from the exact values, as the `i64` scan forms them.

use glam::{I64Vec2, Vec2, Vec3A, Vec4};

use super::{HALF, ONE, SampleBox, Span};

/// The triangle's box area in fixed-point units must stay below this for
/// its edge values to be exact in `f32` ([`exact`]).
const TERM: i64 = 1 << 24;

/// The rows of box `b` (at most 8 columns) of triangle `p`, calling
/// `span` as `narrow_rows` would (the same spans, weights bit for bit);
/// `false`, before any span, when a value in the box might not be exact
/// in `f32` or the box is wider. A zero-area triangle draws nothing.
#[inline(always)]
pub(super) fn fill(p: [I64Vec2; 3], b: SampleBox, span: &mut impl FnMut(&Span)) -> bool {
    match b.1 - b.0 {
        0..=3 => fill_in::<1>(p, b, span),
        4..=7 => fill_in::<2>(p, b, span),
        _ => false,
    }
}

/// [`fill`] with `G` lane sets (4·`G` columns) per row. The setup is
/// `exact::Setup`'s in `f32`: corners relative to the box's first sample
/// centre (each within the box's extents of it, so exact), twice the
/// area, the three edges opposite the corners of the counter-clockwise
/// order and their top-left biases — every value an integer the bound
/// keeps exact, so each equals its `i64` counterpart and the weights,
/// formed in `f64` from them, are the same bits.
#[inline(always)]
fn fill_in<const G: usize>(
    p: [I64Vec2; 3],
    (x_lo, x_hi, y_lo, y_hi): SampleBox,
    span: &mut impl FnMut(&Span),
) -> bool {
    if !exact(p[0].max(p[1]).max(p[2]) - p[0].min(p[1]).min(p[2])) {
        return false;
    }
    let Some(t) = Small::new(p, I64Vec2::new(x_lo * ONE + HALF, y_lo * ONE + HALF)) else {
        return true;
    };
    let Small {
        mut row,
        dx,
        dy,
        bias,
        inv_area,
        swapped,
    } = t;
    let caller = |w: [f32; 3]| match swapped {
        false => Vec3A::new(w[0], w[1], w[2]),
        true => Vec3A::new(w[0], w[2], w[1]),
    };
    let dbary = caller(dx.map(|d| (f64::from(d) * inv_area) as f32));
    let n = x_hi - x_lo;
    let mut lanes: [[Vec4; G]; 3] = [0, 1, 2].map(|i| columns(row[i], dx[i]));
    let step: [Vec4; 3] = dy.map(Vec4::splat);
    let in_box = (1u32 << (n + 1)) - 1;
    // Half-open (the box is within the grid, so `y_hi + 1` cannot
    // overflow): an inclusive range's iterator keeps an exhausted flag,
    // which cost ~8 instructions a row, 1.6–1.8% of the frame at 640×480.
    for y in y_lo..y_hi + 1 {
        let mut mask = 0;
        let [a, b, c] = &lanes;
        for (g, ((a, b), c)) in a.iter().zip(b).zip(c).enumerate() {
            mask |= a.min(*b).min(*c).cmpge(Vec4::ZERO).bitmask() << (4 * g);
        }
        let mask = mask & in_box;
        let e0 = row;
        for k in 0..3 {
            row[k] += dy[k];
        }
        for (l, s) in lanes.iter_mut().zip(&step) {
            for v in l.iter_mut() {
                *v += *s;
            }
        }
        if mask == 0 {
            continue;
        }
        let first = mask.trailing_zeros();
        let last = 31 - mask.leading_zeros();
        // Weighed from the first covered sample's edge values, less
        // their biases, as `Setup::span_from` weighs the `i64` ones.
        let w: [f32; 3] = std::array::from_fn(|k| {
            let e = e0[k] + dx[k] * first as f32 - bias[k];
            (f64::from(e) * inv_area) as f32
        });
        span(&Span {
            y: y as u32,
            x0: (x_lo + i64::from(first)) as u32,
            len: last - first + 1,
            bary: caller(w),
            dbary,
        });
    }
    true
}

/// `exact::Setup` in `f32`, for a triangle [`exact`] admits: its three
/// edges (opposite the corners of the counter-clockwise order) at a
/// sample centre `c0` of its box, their steps per column and row, their
/// top-left biases, `1/area` and whether the corners were reordered.
/// Every value is an integer the bound keeps exact, so each equals its
/// `i64` counterpart.
struct Small {
    /// Edge values at `c0`, biases included.
    row: [f32; 3],
    /// Their change per column (`ax·256`).
    dx: [f32; 3],
    /// Per row (`by·256`).
    dy: [f32; 3],
    /// 0 on a top or left edge, −1 elsewhere.
    bias: [f32; 3],
    inv_area: f64,
    /// Corners 1 and 2 swapped (the triangle was clockwise).
    swapped: bool,
}

impl Small {
    /// `None` for a zero-area triangle. Corners are taken relative to
    /// `c0`, within the box's extents of it, so exact in `f32`.
    #[inline(always)]
    fn new(p: [I64Vec2; 3], c0: I64Vec2) -> Option<Small> {
        let r = p.map(|v| (v - c0).as_vec2());
        let cross = |a: Vec2, b: Vec2| a.x * b.y - a.y * b.x;
        let area = cross(r[1] - r[0], r[2] - r[0]);
        if area == 0.0 {
            return None;
        }
        let (q, swapped) = match area < 0.0 {
            true => ([r[0], r[2], r[1]], true),
            false => (r, false),
        };
        // Edge k runs from `from[k]` to `to[k]`, opposite corner k.
        let (from, to) = ([q[1], q[2], q[0]], [q[2], q[0], q[1]]);
        let d: [Vec2; 3] = std::array::from_fn(|k| to[k] - from[k]);
        let bias = d.map(|d| {
            if d.y < 0.0 || (d.y == 0.0 && d.x > 0.0) {
                0.0
            } else {
                -1.0
            }
        });
        Some(Small {
            // `E = d.x·(c.y − a.y) − d.y·(c.x − a.x)` at the origin.
            row: std::array::from_fn(|k| d[k].y * from[k].x - d[k].x * from[k].y + bias[k]),
            // `from − to` rather than `−d`: +0, not −0, where the edge is
            // level (as the integer 0 converts), so the weights' steps
            // keep their bits.
            dx: std::array::from_fn(|k| (from[k].y - to[k].y) * ONE as f32),
            dy: d.map(|d| d.x * ONE as f32),
            bias,
            inv_area: 1.0 / f64::from(area.abs()),
            swapped,
        })
    }
}

/// Whether `f32` holds every edge value at the box's sample centres
/// exactly, bound from the triangle's extents `W × H` (fixed-point
/// units) alone. Those centres lie in the triangle's bounding box, and so
/// do both ends of each edge; a triangle inside a `W × H` rectangle has
/// at most half its area, so an edge value `E = (b − a) × (c − a)`, twice
/// the area of `(a, b, c)`, has `|E| ≤ W·H`. Below 2²⁴, then, every value
/// a lane of the box takes is an integer of at most 2²⁴ with its bias:
/// an `f32`. So are the setup's (the corners relative to a centre of the
/// box, the area and the products of edge vectors and corners are each
/// at most `W`, `H` or `W·H`). Steps are multiples of 256 (`d·256`, `|d|`
/// < 2²⁴), also exact, and a sum of exact terms whose result is an `f32`
/// is exact. One product per triangle.
#[inline(always)]
fn exact(extent: I64Vec2) -> bool {
    extent.x * extent.y < TERM
}

/// One edge's values at columns `0..4·G` of a row whose first value is `e`.
#[inline(always)]
fn columns<const G: usize>(e: f32, dx: f32) -> [Vec4; G] {
    let k = |g: usize| Vec4::new(0.0, 1.0, 2.0, 3.0) + Vec4::splat(4.0 * g as f32);
    std::array::from_fn(|g| Vec4::splat(e) + Vec4::splat(dx) * k(g))
}

#[cfg(test)]
mod tests {
    use glam::I64Vec2;

    use super::super::{NARROW, Setup, cross, lcg, narrow_rows, sample_box};
    use super::*;

    /// The spans of `p` in a 2²¹-sample grid, with their weights' bits, by
    /// lanes (`None` if they refused) and by the `i64` setup and scalar
    /// scan.
    #[allow(clippy::type_complexity)]
    fn both(p: [I64Vec2; 3]) -> Option<(Vec<(Span, [u32; 6])>, Vec<(Span, [u32; 6])>)> {
        let t = Setup::new(p)?;
        let b = sample_box(p, 1 << 21, 1 << 21)?;
        if b.1 - b.0 >= NARROW {
            return None;
        }
        let inv_area = t.inv_area();
        let w = (inv_area, t.dweights(inv_area));
        let (mut lanes, mut scalar) = (Vec::new(), Vec::new());
        let bits = |s: &Span| {
            let [a, b, c] = s.bary.to_array().map(f32::to_bits);
            let [d, e, f] = s.dbary.to_array().map(f32::to_bits);
            [a, b, c, d, e, f]
        };
        if !fill(p, b, &mut |s| lanes.push((*s, bits(s)))) {
            assert!(lanes.is_empty(), "{p:?}");
            return None;
        }
        narrow_rows(&t, b, w, &mut |s| scalar.push((*s, bits(s))));
        Some((lanes, scalar))
    }

    #[test]
    fn lanes_find_the_scalar_scans_spans() {
        let mut next = lcg(0x3c6e_f372_fe94_f82bu64);
        let (mut tested, mut refused, mut spans) = (0, 0, 0);
        for _ in 0..40_000 {
            // Narrow boxes of every height, anywhere in the range, and
            // slivers whose values come near the bound.
            let w = [300, 1200, 2300][next(3) as usize];
            let h = [300, 2300, 9000, 40_000][next(4) as usize];
            let base = I64Vec2::new(next(1 << 29), next(1 << 29));
            let p = [0, 1, 2].map(|_| base + I64Vec2::new(next(w), next(h)));
            if cross(p[1] - p[0], p[2] - p[0]) == 0 {
                continue;
            }
            match both(p) {
                Some((lanes, scalar)) => {
                    assert_eq!(lanes, scalar, "{p:?}");
                    tested += 1;
                    spans += lanes.len();
                }
                None => refused += 1,
            }
        }
        assert!(tested > 20_000 && spans > 100_000, "{tested} {spans}");
        // The tallest slivers are refused, not tested inexactly.
        assert!(refused > 1_000, "{refused}");
    }

    #[test]
    fn every_value_the_bound_admits_is_exact_in_the_lanes() {
        let mut next = lcg(0x5be0_cd19_137e_2179u64);
        let (mut admitted, mut clipped, mut near) = (0, 0, 0);
        for round in 0..20_000 {
            // Boxes up to 8 columns whose area comes near the bound, and
            // long triangles cut to a few columns by the grid's left edge
            // (large W, small H), where the box says little of the values.
            // Also boxes up to eight times the bound, which it must refuse.
            let (w, h) = match round % 4 {
                0 => (2300, 1 << 12),
                1 => (1 << 13, 256 << next(2)),
                2 => (2300, 1 << 15),
                _ => (1 << 9, 1 << 14),
            };
            let base = I64Vec2::new(next(3 * 256), next(1 << 20));
            let mut p = [0, 1, 2].map(|_| base + I64Vec2::new(next(w) - w / 2, next(h)));
            if round % 4 == 1 {
                // One corner on the grid, the others far to its left.
                p[0].x = next(8 * 256);
                p[1].x = -next(w);
            }
            let (Some(t), Some(b)) = (Setup::new(p), sample_box(p, 8, 1 << 21)) else {
                continue;
            };
            let extent = p[0].max(p[1]).max(p[2]) - p[0].min(p[1]).min(p[2]);
            if b.1 - b.0 > 7 || !exact(extent) {
                continue;
            }
            admitted += 1;
            clipped += usize::from(extent.x > 8 * 256);
            near += usize::from(extent.x * extent.y > 1 << 23);
            // The `f32` setup equals the `i64` one, and the lanes as
            // `fill_in` steps them hold every sample centre's exact value.
            let c0 = I64Vec2::new(b.0 * ONE + HALF, b.2 * ONE + HALF);
            let s = Small::new(p, c0).expect("a non-zero area");
            assert_eq!(s.inv_area.to_bits(), t.inv_area().to_bits(), "{p:?}");
            assert_eq!(s.swapped, t.order != [0, 1, 2], "{p:?}");
            for (i, e) in t.edges.iter().enumerate() {
                let (dx, dy) = (e.ax * ONE, e.by * ONE);
                let ints = [s.row[i], s.dx[i], s.dy[i], s.bias[i]].map(|v| v as i64);
                assert_eq!(ints, [e.value(c0.x, c0.y) + e.bias, dx, dy, e.bias], "{p:?}");
                let mut lanes = columns::<2>(s.row[i], s.dx[i]);
                for j in 0..=b.3 - b.2 {
                    for k in 0..=b.1 - b.0 {
                        let want = e.value(c0.x + k * ONE, c0.y + j * ONE) + e.bias;
                        let got = lanes[k as usize / 4].to_array()[k as usize % 4];
                        assert_eq!(got as i64, want, "{p:?} {k} {j}");
                        assert_eq!(got, want as f32, "{p:?} {k} {j}");
                    }
                    for v in &mut lanes {
                        *v += Vec4::splat(s.dy[i]);
                    }
                }
            }
        }
        assert!(
            admitted > 5_000 && clipped > 1_000 && near > 500,
            "{admitted} admitted, {clipped} cut by the grid, {near} near the bound"
        );
    }
}
