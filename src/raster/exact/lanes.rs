//! The rows of a narrow box, four columns per `f32` lane set.
//!
//! Input: a set-up triangle and its box of candidate samples, at most 8
//! columns wide. Output: the same [`Span`]s as the scalar scan
//! (`narrow_rows`), weights bit for bit, or `false` (nothing emitted)
//! when this box cannot be tested in lanes.
//!
//! The edge values at the samples of the box are integers; when every
//! one of them is at most 2²⁴ in magnitude, `f32` holds them exactly, and
//! so do the lanes' sums (each is such a value). The triangle's extents
//! alone bound them (an edge value is twice the area of a triangle inside
//! the bounding box, so at most the box's area: [`values_fit_f32`]), which
//! costs one product per triangle and refuses only tall slivers. A row then
//! costs one addition per edge and lane set, two minimums and a compare — the
//! covered columns as a bit mask, whose lowest and highest bits are the
//! span's ends (coverage in a row is contiguous) — where the scalar scan
//! walks in from both ends with a data-dependent branch per sample, which
//! a branch predictor misses about once per row. Lanes past the box's
//! last column are masked off: their values may round, they decide
//! nothing. Cost: about 180 instructions per triangle of the sphere at
//! 640×480, rows and spans included (callgrind), a third of them the
//! span weights, which come from the exact `i64` edge values in `f64`,
//! as the scalar scan computes them.

use glam::{Vec3A, Vec4};

use super::{HALF, ONE, SampleBox, Setup, Span, step3};

/// The triangle's box area in fixed-point units must stay below this for
/// its edge values to be exact in `f32` ([`values_fit_f32`]).
const TERM: i64 = 1 << 24;

/// The rows of box `b` (at most 8 columns) in lanes, calling `span` as
/// `narrow_rows` would; `false`, before any span, when a value in the box
/// might not be exact in `f32` or the box is wider.
#[inline(always)]
pub(super) fn rows(
    t: &Setup,
    b: SampleBox,
    (inv_area, dbary): (f64, Vec3A),
    span: &mut impl FnMut(&Span),
) -> bool {
    match b.1 - b.0 {
        0..=3 => rows_in::<1>(t, b, (inv_area, dbary), span),
        4..=7 => rows_in::<2>(t, b, (inv_area, dbary), span),
        _ => false,
    }
}

/// [`rows`] with `G` lane sets (4·`G` columns) per row.
#[inline(always)]
fn rows_in<const G: usize>(
    t: &Setup,
    (x_lo, x_hi, y_lo, y_hi): SampleBox,
    (inv_area, dbary): (f64, Vec3A),
    span: &mut impl FnMut(&Span),
) -> bool {
    if !values_fit_f32(t) {
        return false;
    }
    let edges = &t.edges;
    let (dx, dy) = (edges.map(|e| e.kx * ONE), edges.map(|e| e.ky * ONE));
    let n = x_hi - x_lo;
    let (x0c, y0c) = (x_lo * ONE + HALF, y_lo * ONE + HALF);
    let mut row = edges.map(|e| e.value(x0c, y0c) + e.bias);
    let mut lanes: [[Vec4; G]; 3] = [0, 1, 2].map(|i| columns(row[i], dx[i]));
    let step: [Vec4; 3] = dy.map(|d| Vec4::splat(d as f32));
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
        row = step3(row, dy, 1);
        for (l, s) in lanes.iter_mut().zip(&step) {
            for v in l.iter_mut() {
                *v += *s;
            }
        }
        if mask == 0 {
            continue;
        }
        let first = i64::from(mask.trailing_zeros());
        let last = i64::from(31 - mask.leading_zeros());
        // Weighed from the first covered sample's exact edge values.
        span(&t.span_from(
            step3(e0, dx, first),
            (y, x_lo + first, last - first + 1),
            (inv_area, dbary),
        ));
    }
    true
}

/// Whether `f32` holds every edge value at the box's sample centres
/// exactly, bound from the triangle's extents `W × H` (fixed-point
/// units) alone. Those centres lie in the triangle's bounding box, and so
/// do both ends of each edge; a triangle inside a `W × H` rectangle has
/// at most half its area, so an edge value `E = (b − a) × (c − a)`, twice
/// the area of `(a, b, c)`, has `|E| ≤ W·H`. Below 2²⁴, then, every value
/// a lane of the box takes is an integer of at most 2²⁴ with its bias:
/// an `f32`. Steps are multiples of 256 (`d·256`, `|d|` < 2²⁴), also
/// exact, and a sum of exact terms whose result is an `f32` is exact.
/// `W` is the largest `|d.x|` (`|ky|`) of the three edges (the two
/// corners farthest apart in x share an edge), `H` the largest `|d.y|`
/// (`|kx|`): six magnitudes and one product per triangle, where bounding
/// each edge's terms took nine products.
#[inline(always)]
fn values_fit_f32(t: &Setup) -> bool {
    let [w, h] = [t.edges.map(|e| e.ky.abs()), t.edges.map(|e| e.kx.abs())].map(|v| v[0].max(v[1]).max(v[2]));
    w * h < TERM
}

/// One edge's values at columns `0..4·G` of a row whose first value is `e`.
#[inline(always)]
fn columns<const G: usize>(e: i64, dx: i64) -> [Vec4; G] {
    let k = |g: usize| Vec4::new(0.0, 1.0, 2.0, 3.0) + Vec4::splat(4.0 * g as f32);
    std::array::from_fn(|g| Vec4::splat(e as f32) + Vec4::splat(dx as f32) * k(g))
}

#[cfg(test)]
mod tests {
    use glam::I64Vec2;

    use super::super::{NARROW, cross, lcg, narrow_rows, sample_box};
    use super::*;

    /// The spans of `p` in a 2²¹-sample grid, with their weights' bits, by
    /// lanes (`None` if they refused) and by the scalar scan.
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
        // The weights' and their steps' bits.
        let bits = |s: &Span| {
            let [a, b, c] = s.bary.to_array().map(f32::to_bits);
            let [d, e, f] = s.dbary.to_array().map(f32::to_bits);
            [a, b, c, d, e, f]
        };
        if !rows(&t, b, w, &mut |s| lanes.push((*s, bits(s)))) {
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
            if b.1 - b.0 > 7 || !values_fit_f32(&t) {
                continue;
            }
            admitted += 1;
            let extent =
                |f: fn(I64Vec2) -> i64| p.map(f).iter().max().unwrap() - p.map(f).iter().min().unwrap();
            clipped += usize::from(extent(|v| v.x) > 8 * 256);
            near += usize::from(extent(|v| v.x) * extent(|v| v.y) > 1 << 23);
            // The lanes as `rows_in` forms them, against i64 at every
            // sample centre of the box.
            let (x0c, y0c) = (b.0 * ONE + HALF, b.2 * ONE + HALF);
            for e in &t.edges {
                let (dx, dy) = (e.kx * ONE, e.ky * ONE);
                let mut lanes = columns::<2>(e.value(x0c, y0c) + e.bias, dx);
                for j in 0..=b.3 - b.2 {
                    for k in 0..=b.1 - b.0 {
                        let want = e.value(x0c + k * ONE, y0c + j * ONE) + e.bias;
                        let got = lanes[k as usize / 4].to_array()[k as usize % 4];
                        assert_eq!(got as i64, want, "{p:?} {k} {j}");
                        assert_eq!(got, want as f32, "{p:?} {k} {j}");
                    }
                    for v in &mut lanes {
                        *v += Vec4::splat(dy as f32);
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
