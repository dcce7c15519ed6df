//! The rows of a narrow box, four columns per `f32` lane set.
//!
//! Input: a set-up triangle and its box of candidate samples, at most 8
//! columns wide. Output: the same [`Span`]s as the scalar scan
//! (`narrow_rows`), weights bit for bit, or `false` (nothing emitted)
//! when this box cannot be tested in lanes.
//!
//! The edge values at the samples of the box are integers; when every
//! one of them is below 2²⁴ in magnitude, `f32` holds them exactly, and
//! so do the lanes' sums (each is such a value). A row then costs one
//! addition per edge and lane set, two minimums and a compare — the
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

/// Edge values must stay below this in magnitude to be exact in `f32`;
/// three terms each under a third of it keep every sum there.
const TERM: i64 = 1 << 22;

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
    let edges = &t.edges;
    let (dx, dy) = (edges.map(|e| e.ax * ONE), edges.map(|e| e.by * ONE));
    let (n, m) = (x_hi - x_lo, y_hi - y_lo);
    let (x0c, y0c) = (x_lo * ONE + HALF, y_lo * ONE + HALF);
    let mut row = edges.map(|e| e.value(x0c, y0c) + e.bias);
    if !exact(row, dx, dy, (n, m)) {
        return false;
    }
    let mut lanes: [[Vec4; G]; 3] = [0, 1, 2].map(|i| columns(row[i], dx[i]));
    let step: [Vec4; 3] = dy.map(|d| Vec4::splat(d as f32));
    let in_box = (1u32 << (n + 1)) - 1;
    for y in y_lo..=y_hi {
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

/// Whether `f32` holds every edge value of an `(n + 1) × (m + 1)` box
/// exactly: each is `row[i] + dx[i]·k + dy[i]·j` with `k ≤ n`, `j ≤ m`,
/// bounded by the sum of the three terms' magnitudes.
#[inline(always)]
fn exact(row: [i64; 3], dx: [i64; 3], dy: [i64; 3], (n, m): (i64, i64)) -> bool {
    let terms = [0, 1, 2].map(|i| row[i].abs() | (dx[i] * n).abs() | (dy[i] * m).abs());
    terms[0] | terms[1] | terms[2] < TERM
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
    fn both(p: [I64Vec2; 3]) -> Option<(Vec<(Span, [u32; 3])>, Vec<(Span, [u32; 3])>)> {
        let t = Setup::new(p)?;
        let b = sample_box(p, 1 << 21, 1 << 21)?;
        if b.1 - b.0 >= NARROW {
            return None;
        }
        let inv_area = t.inv_area();
        let w = (inv_area, t.dweights(inv_area));
        let (mut lanes, mut scalar) = (Vec::new(), Vec::new());
        let bits = |s: &Span| s.bary.to_array().map(f32::to_bits);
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
        // Magnitudes spread over every power of two up to 2²⁶, either sign.
        let value = |next: &mut dyn FnMut(i64) -> i64| {
            let bits = next(27);
            let v = next(1 << bits) | 1;
            if next(2) == 0 { v } else { -v }
        };
        let mut admitted = 0;
        for _ in 0..20_000 {
            let (e, dx, dy) = (value(&mut next), value(&mut next) & !255, value(&mut next) & !255);
            let (n, m) = (next(8), next(40));
            if !exact([e, 0, 0], [dx, 0, 0], [dy, 0, 0], (n, m)) {
                continue;
            }
            admitted += 1;
            let mut lanes = columns::<2>(e, dx);
            for j in 0..=m {
                for k in 0..=n {
                    let want = e + dx * k + dy * j;
                    let got = lanes[k as usize / 4].to_array()[k as usize % 4];
                    assert_eq!(got as i64, want, "{e} {dx} {dy} {k} {j}");
                }
                for v in &mut lanes {
                    *v += Vec4::splat(dy as f32);
                }
            }
        }
        assert!(admitted > 5_000, "{admitted}");
    }
}
