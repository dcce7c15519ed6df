//! The exact triangle rasterizer: sub-pixel fixed point, top-left rule.
//!
//! Input: three vertices in sample coordinates (sample (i, j) is centred at
//! (i + ½, j + ½), y down). Output: one [`Span`] per covered row.
//!
//! Vertices are snapped to 8 fractional bits (round to nearest), so every
//! edge function `E(p) = (b − a) × (p − a)` is an exact integer, computed in
//! `i64`. A sample is covered when each edge function is positive at its
//! centre, or zero there for a *top* or *left* edge (the top-left rule; the
//! vertices are first put in positive-area order, see `exact/edge.rs`). Two
//! triangles that share an edge see exactly opposite edge functions, so
//! triangles that tile a region cover each sample centre inside it exactly
//! once (a centre on the region's outline is covered only where the
//! outline is a top or left edge): no cracks, no doubles. (A closed convex
//! mesh's front faces tile its outline on the screen, and so do its back
//! faces: unculled, each centre inside is covered twice.)
//!
//! Per row, each edge bounds the span by one exact integer division (the
//! first and last sample the edge admits: `E ≥ 0` on a top or left edge,
//! `E > 0` on the others, by the bias) rather than by testing every sample
//! of the bounding box; in a box of at most 8 columns, where a division
//! costs more than a few tests, a row's samples are tested four at a time
//! in exact `f32` lanes (`exact/lanes.rs`: no branch per sample), or,
//! where the edge values are too large for `f32`, the row is scanned from
//! both ends with edge values stepped from one evaluation at the box's
//! corner. Steps are exact (integers, or integers below 2²⁴ in `f32`), so
//! nothing drifts along a tall triangle.
//! Cost: setup plus three divisions (or a few additions and tests) per
//! row, then one callback per row. [`candidates`] settles triangles with
//! at most two candidate samples before any of that.
//!
//! Range: coordinates must be finite and within ±[`MAX_COORD`] samples
//! (the pipeline's guard band guarantees it). Then fixed-point coordinates
//! fit in 30 bits, edge deltas in 31, and edge function terms in 62: no
//! `i64` overflow is possible. Anything else, and zero-area triangles, draw
//! nothing.

use glam::{I64Vec2, Vec2, Vec3A};

use super::Span;

mod edge;
mod lanes;

use edge::Setup;

/// Fractional bits of the fixed-point vertex coordinates.
pub const SUBPIXEL_BITS: u32 = 8;
const ONE: i64 = 1 << SUBPIXEL_BITS;
const HALF: i64 = ONE / 2;

/// The largest accepted vertex coordinate magnitude, in samples.
pub const MAX_COORD: f32 = (1u32 << 21) as f32;

/// Snap a coordinate to fixed point, or `None` if it is not drawable.
#[must_use]
pub fn snap(v: Vec2) -> Option<I64Vec2> {
    // One compare per coordinate: NaN and ±inf fail it too.
    let a = v.abs();
    if !(a.x <= MAX_COORD && a.y <= MAX_COORD) {
        return None;
    }
    Some(I64Vec2::new(to_fixed(v.x), to_fixed(v.y)))
}

/// One coordinate in fixed point, rounded to nearest (half away from
/// zero); `c` must be finite and within ±[`MAX_COORD`] (what [`snap`]
/// checks).
#[must_use]
#[inline(always)]
pub fn to_fixed(c: f32) -> i64 {
    // f64 holds c·256 exactly (c has 24 significant bits, |c·256| < 2^30),
    // and c·256 ± ½ too when |c| ≥ 2^-38; for smaller c the sum may round,
    // but stays within 2^-30 of ±½ and truncates to 0, the nearest
    // integer. So this rounds half away from zero, like `round`, without
    // its libm call on targets lacking SSE4.1.
    let t = f64::from(c) * ONE as f64;
    (t + 0.5f64.copysign(t)) as i64
}

/// Rasterize one triangle into `width × height` samples, calling `span`
/// for every row with covered samples. Returns whether it was drawable
/// (finite, in range, non-zero area); either winding is accepted.
pub fn fill(v: [Vec2; 3], width: u32, height: u32, span: impl FnMut(&Span)) -> bool {
    let (Some(p0), Some(p1), Some(p2)) = (snap(v[0]), snap(v[1]), snap(v[2])) else {
        return false;
    };
    fill_fixed([p0, p1, p2], width, height, span)
}

/// What a triangle's bounding box holds, found before any raster setup.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Candidates {
    /// No sample centre is covered.
    None,
    /// Exactly one sample covered, of a box of one candidate or two: its
    /// span (what [`fill_fixed`] would produce, bit for bit, as for the
    /// two below).
    One(Span),
    /// Two candidates side by side, both covered: their span.
    Row(Span),
    /// Two candidates one above the other, both covered: the spans of the
    /// two rows, top first.
    Column(Span, Span),
    /// Three candidates or more in this box (columns and rows `x_lo, x_hi,
    /// y_lo, y_hi`): let the fill decide ([`fill_in_box`]).
    Many(SampleBox),
}

/// The sample columns and rows `(x_lo, x_hi, y_lo, y_hi)` whose centres a
/// triangle's bounding box holds, clipped to the grid.
pub type SampleBox = (i64, i64, i64, i64);

/// Classify a snapped, non-degenerate triangle by the sample centres its
/// bounding box holds (a cheap test that settles most triangles of a dense
/// mesh — two candidates, one or none — without the fill's setup).
#[must_use]
#[inline(always)]
pub fn candidates(p: [I64Vec2; 3], width: u32, height: u32) -> Candidates {
    candidates_of::<true>(p, width, height)
}

/// [`candidates`], with a box of two candidates settled (`TWO`) or left
/// to the fill as [`Candidates::Many`] (where the test's code would cost
/// more than it saves: the tiny clusters' walk, whose boxes of one triage
/// has settled).
#[must_use]
#[inline(always)]
pub fn candidates_of<const TWO: bool>(p: [I64Vec2; 3], width: u32, height: u32) -> Candidates {
    let Some((x_lo, x_hi, y_lo, y_hi)) = sample_box(p, width, height) else {
        return Candidates::None;
    };
    // Two candidates (side by side or one above the other) are settled
    // here too: at 640×480, 41% of the torus's triangles with a box of
    // several candidates cover one sample or none, most of them in such a
    // box, and the fill's setup for rows cost them ~250 instructions.
    let two = TWO && (x_hi - x_lo) + (y_hi - y_lo) == 1;
    if !two && (x_lo < x_hi || y_lo < y_hi) {
        return Candidates::Many((x_lo, x_hi, y_lo, y_hi));
    }
    // Test each candidate with the fill's own edges and top-left rule, and
    // weigh a lone covered one exactly as the fill would. Most candidates
    // fail the test, and then no division is paid.
    let Some(t) = Setup::new(p) else {
        return Candidates::None;
    };
    let centre = |x: i64, y: i64| (x * ONE + HALF, y * ONE + HALF);
    let inside = |(xc, yc): (i64, i64)| t.edges.iter().all(|e| e.value(xc, yc) + e.bias >= 0);
    let (first, second) = (inside(centre(x_lo, y_lo)), two && inside(centre(x_hi, y_hi)));
    let span = |x: i64, y: i64, len: u32, inv_area: f64| {
        let (xc, yc) = centre(x, y);
        Span {
            y: y as u32,
            x0: x as u32,
            len,
            bary: t.weights(xc, yc, inv_area),
            dbary: t.dweights(inv_area),
        }
    };
    match (first, second) {
        (false, false) => Candidates::None,
        (true, false) => Candidates::One(span(x_lo, y_lo, 1, t.inv_area())),
        (false, true) => Candidates::One(span(x_hi, y_hi, 1, t.inv_area())),
        // Both: one span of two, or one sample in each of two rows.
        (true, true) => {
            let inv_area = t.inv_area();
            match y_lo == y_hi {
                true => Candidates::Row(span(x_lo, y_lo, 2, inv_area)),
                false => Candidates::Column(span(x_lo, y_lo, 1, inv_area), span(x_lo, y_hi, 1, inv_area)),
            }
        }
    }
}

/// The sample columns and rows `(x_lo, x_hi, y_lo, y_hi)` whose centres
/// lie in the triangle's bounding box, clipped to the grid; `None` when
/// there are none. Floor and ceiling division by 256 are shifts.
#[inline]
fn sample_box(p: [I64Vec2; 3], width: u32, height: u32) -> Option<SampleBox> {
    let min = p[0].min(p[1]).min(p[2]);
    let max = p[0].max(p[1]).max(p[2]);
    let x_lo = (-((HALF - min.x) >> SUBPIXEL_BITS)).max(0);
    let x_hi = ((max.x - HALF) >> SUBPIXEL_BITS).min(i64::from(width) - 1);
    let y_lo = (-((HALF - min.y) >> SUBPIXEL_BITS)).max(0);
    let y_hi = ((max.y - HALF) >> SUBPIXEL_BITS).min(i64::from(height) - 1);
    (x_lo <= x_hi && y_lo <= y_hi).then_some((x_lo, x_hi, y_lo, y_hi))
}

/// Whether any sample centre of the grid is covered or may be (see
/// [`candidates`]).
#[cfg(test)]
fn covers_a_sample(p: [I64Vec2; 3], width: u32, height: u32) -> bool {
    candidates(p, width, height) != Candidates::None
}

/// Boxes whose last column is less than this many past their first (at
/// most 8 columns: `x_hi − x_lo < NARROW`) test each sample of a row
/// directly (additions only) instead of dividing per edge: the same exact
/// inequality, cheaper for the small triangles of dense meshes.
const NARROW: i64 = 8;

/// [`fill`] for vertices already snapped by [`snap`] (the pipeline snaps
/// each vertex once, in its vertex stage).
pub fn fill_fixed(p: [I64Vec2; 3], width: u32, height: u32, span: impl FnMut(&Span)) -> bool {
    fill_with(p, width, height, NARROW, span)
}

/// The fill with the narrow-box threshold as a parameter (tests compare
/// both row strategies on the same triangles).
fn fill_with(
    p: [I64Vec2; 3],
    width: u32,
    height: u32,
    narrow_below: i64,
    mut span: impl FnMut(&Span),
) -> bool {
    let Some(t) = Setup::new(p) else {
        return false;
    };
    let Some(b) = sample_box(p, width, height) else {
        return true;
    };
    rows(&t, b, narrow_below, &mut span);
    true
}

/// [`fill_fixed`] for a triangle whose [`candidates`] were
/// [`Candidates::Many`] in box `b`: the same spans, without finding the
/// box again.
pub fn fill_in_box(p: [I64Vec2; 3], b: SampleBox, mut span: impl FnMut(&Span)) {
    if let Some(t) = Setup::new(p) {
        rows(&t, b, NARROW, &mut span);
    }
}

/// The rows of box `b`, by the strategy its width calls for.
#[inline(always)]
fn rows(t: &Setup, b: SampleBox, narrow_below: i64, span: &mut impl FnMut(&Span)) {
    let inv_area = t.inv_area();
    let dbary = t.dweights(inv_area);
    match b.1 - b.0 < narrow_below {
        true => {
            if !lanes::rows(t, b, (inv_area, dbary), span) {
                narrow_rows(t, b, (inv_area, dbary), span);
            }
        }
        false => divided_rows(t, b, (inv_area, dbary), span),
    }
}

/// The three edge values after `m` steps of `d`.
#[inline(always)]
fn step3(e: [i64; 3], d: [i64; 3], m: i64) -> [i64; 3] {
    [e[0] + d[0] * m, e[1] + d[1] * m, e[2] + d[2] * m]
}

/// The rows of a narrow box, each sample tested directly. Edge values
/// (bias included) are stepped by exact integer additions — one per
/// column scanned, one per row — from one evaluation at the box's first
/// sample; the covered samples of a row are contiguous (the triangle is
/// convex), so a row is scanned from its left end to the first covered
/// sample and from its right end to the last.
#[inline(always)]
fn narrow_rows(
    t: &Setup,
    (x_lo, x_hi, y_lo, y_hi): SampleBox,
    (inv_area, dbary): (f64, Vec3A),
    span: &mut impl FnMut(&Span),
) {
    let edges = &t.edges;
    let (dx, dy) = (edges.map(|e| e.kx * ONE), edges.map(|e| e.ky * ONE));
    let n = x_hi - x_lo;
    let (x0c, y0c) = (x_lo * ONE + HALF, y_lo * ONE + HALF);
    let mut row = edges.map(|e| e.value(x0c, y0c) + e.bias);
    // All three edge values ≥ 0 ⟺ their OR has no sign bit.
    let inside = |e: [i64; 3]| (e[0] | e[1] | e[2]) >= 0;
    // Half-open ranges, as in `lanes::rows_in` (cheaper to iterate).
    for y in y_lo..y_hi + 1 {
        let e0 = row;
        row = step3(row, dy, 1);
        let (mut e, mut first) = (e0, None);
        for k in 0..n + 1 {
            if inside(e) {
                first = Some(k);
                break;
            }
            e = step3(e, dx, 1);
        }
        let Some(first) = first else { continue };
        let (mut back, mut last) = (step3(e0, dx, n), first);
        for k in (first..n + 1).rev() {
            if inside(back) {
                last = k;
                break;
            }
            back = step3(back, dx, -1);
        }
        span(&t.span_from(e, (y, x_lo + first, last - first + 1), (inv_area, dbary)));
    }
}

/// The rows of a wide box, each bounded by one exact division per edge.
#[inline(always)]
fn divided_rows(
    t: &Setup,
    (x_lo, x_hi, y_lo, y_hi): SampleBox,
    (inv_area, dbary): (f64, Vec3A),
    span: &mut impl FnMut(&Span),
) {
    for y in y_lo..y_hi + 1 {
        let yc = y * ONE + HALF;
        let (mut lo, mut hi) = (x_lo, x_hi);
        for e in &t.edges {
            match e.columns(yc) {
                Some((a, b)) => {
                    lo = lo.max(a);
                    hi = hi.min(b);
                }
                None => {
                    hi = lo - 1;
                    break;
                }
            }
        }
        if lo > hi {
            continue;
        }
        span(&Span {
            y: y as u32,
            x0: lo as u32,
            len: (hi - lo + 1) as u32,
            bary: t.weights(lo * ONE + HALF, yc, inv_area),
            dbary,
        });
    }
}

/// The 2D cross product `a.x·b.y − a.y·b.x`: twice the signed area of the
/// triangle (0, a, b), exact in `i64` for the coordinates the rasterizer
/// accepts.
#[must_use]
#[inline]
pub(crate) fn cross(a: I64Vec2, b: I64Vec2) -> i64 {
    a.x * b.y - a.y * b.x
}

/// A small deterministic generator for tests: `next(m)` is in `0..m`.
#[cfg(test)]
pub(crate) fn lcg(mut seed: u64) -> impl FnMut(i64) -> i64 {
    move |m| {
        seed = seed
            .wrapping_mul(6_364_136_223_846_793_005)
            .wrapping_add(1_442_695_040_888_963_407);
        ((seed >> 33) as i64).rem_euclid(m)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spans(p: [I64Vec2; 3], narrow_below: i64) -> Vec<(u32, u32, u32)> {
        spans_weighed(p, narrow_below)
            .into_iter()
            .map(|(s, _)| s)
            .collect()
    }

    /// Spans with the bits of their weights and weight steps.
    #[allow(clippy::type_complexity)]
    fn spans_weighed(p: [I64Vec2; 3], narrow_below: i64) -> Vec<((u32, u32, u32), [u32; 6])> {
        let mut v = Vec::new();
        fill_with(p, 40, 30, narrow_below, |s| {
            let (b, d) = (s.bary.to_array(), s.dbary.to_array());
            let bits = [b[0], b[1], b[2], d[0], d[1], d[2]].map(f32::to_bits);
            v.push(((s.y, s.x0, s.len), bits));
        });
        v
    }

    #[test]
    fn the_one_sample_pretest_agrees_with_the_fill() {
        let mut next = lcg(0x9e37_79b9_7f4a_7c15u64);
        for _ in 0..50_000 {
            let base = I64Vec2::new(next(20 * 256), next(20 * 256));
            let p = [0, 1, 2].map(|_| base + I64Vec2::new(next(300), next(300)));
            let covered = !spans(p, NARROW).is_empty();
            let area = cross(p[1] - p[0], p[2] - p[0]);
            if area != 0 {
                assert!(covers_a_sample(p, 40, 30) || !covered, "{p:?}");
                if covered != covers_a_sample(p, 40, 30) {
                    // Only a many-candidate box may say yes without cover.
                    let min = p[0].min(p[1]).min(p[2]);
                    let max = p[0].max(p[1]).max(p[2]);
                    assert!((max - min).max_element() >= ONE, "{p:?}");
                }
            }
        }
    }

    #[test]
    fn a_single_candidate_span_is_the_fills_span() {
        let mut next = lcg(0x0123_4567_89ab_cdefu64);
        let mut ones = 0;
        for _ in 0..50_000 {
            let base = I64Vec2::new(next(20 * 256), next(20 * 256));
            let p = [0, 1, 2].map(|_| base + I64Vec2::new(next(400), next(400)));
            if let Candidates::One(span) = candidates(p, 40, 30) {
                let mut got = Vec::new();
                fill_fixed(p, 40, 30, |s| got.push(*s));
                assert_eq!(got, [span], "{p:?}");
                ones += 1;
            }
        }
        assert!(ones > 1000);
    }

    #[test]
    fn a_box_of_two_candidates_is_settled_as_the_fill_settles_it() {
        let mut next = lcg(0x1f83_d9ab_fb41_bd6bu64);
        let mut seen = [0usize; 4];
        for _ in 0..200_000 {
            let base = I64Vec2::new(next(20 * 256), next(20 * 256));
            let p = [0, 1, 2].map(|_| base + I64Vec2::new(next(520), next(520)));
            let Some((x_lo, x_hi, y_lo, y_hi)) = sample_box(p, 40, 30) else {
                continue;
            };
            if (x_hi - x_lo) + (y_hi - y_lo) != 1 || cross(p[1] - p[0], p[2] - p[0]) == 0 {
                continue;
            }
            let mut fill = Vec::new();
            fill_fixed(p, 40, 30, |s| fill.push(*s));
            // Every outcome settled here, the spans the fill's bit for bit.
            let (k, got) = match candidates(p, 40, 30) {
                Candidates::None => (0, vec![]),
                Candidates::One(s) => (1, vec![s]),
                Candidates::Row(s) => (2, vec![s]),
                Candidates::Column(a, b) => (3, vec![a, b]),
                Candidates::Many(b) => panic!("two candidates left to the fill: {p:?} {b:?}"),
            };
            assert_eq!(got, fill, "{p:?}");
            seen[k] += 1;
        }
        assert!(seen.iter().all(|&n| n > 500), "{seen:?}");
    }

    #[test]
    fn a_many_candidate_box_fills_as_the_whole_fill() {
        let mut next = lcg(0x6a09_e667_f3bc_c908u64);
        let mut many = 0;
        for _ in 0..20_000 {
            let size = [300, 1200, 5000][next(3) as usize];
            let base = I64Vec2::new(next(50 * 256) - 5 * 256, next(40 * 256) - 5 * 256);
            let p = [0, 1, 2].map(|_| base + I64Vec2::new(next(size), next(size)));
            if let Candidates::Many(b) = candidates(p, 40, 30) {
                let (mut whole, mut boxed) = (Vec::new(), Vec::new());
                fill_fixed(p, 40, 30, |s| whole.push(*s));
                fill_in_box(p, b, |s| boxed.push(*s));
                assert_eq!(whole, boxed, "{p:?}");
                many += 1;
            }
        }
        assert!(many > 5000, "{many}");
    }

    #[test]
    fn direct_tests_and_divisions_find_the_same_spans() {
        // A small LCG: many triangles of every size, on and off the grid.
        let mut next = lcg(0x2545_f491_4f6c_dd1du64);
        for _ in 0..20_000 {
            let size = [4, 16, 64, 2400][next(4) as usize];
            let base = I64Vec2::new(next(48 * 256) - 1024, next(38 * 256) - 1024);
            let p = [0, 1, 2].map(|_| base + I64Vec2::new(next(size * 64), next(size * 64)));
            // The same samples, weighed bit for bit the same.
            assert_eq!(spans_weighed(p, 0), spans_weighed(p, i64::MAX), "{p:?}");
        }
    }
}
