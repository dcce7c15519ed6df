//! Bresenham lines: the report's rule in all eight octants.

use std::collections::HashSet;

use cellrast::raster::line::row_extents;
use cellrast::raster::{bresenham, bresenham_clipped};
use glam::IVec2;
use proptest::prelude::*;

use crate::common::cases;

fn pts(a: (i32, i32), b: (i32, i32)) -> Vec<(i32, i32)> {
    bresenham(IVec2::new(a.0, a.1), IVec2::new(b.0, b.1))
        .map(|p| (p.x, p.y))
        .collect()
}

/// Draw a line into a small picture, `#` for each pixel, row 0 on top.
fn picture(a: (i32, i32), b: (i32, i32), w: usize, h: usize) -> Vec<String> {
    let mut rows = vec![vec!['.'; w]; h];
    for (x, y) in pts(a, b) {
        rows[y as usize][x as usize] = '#';
    }
    rows.into_iter().map(|r| r.into_iter().collect()).collect()
}

#[test]
fn first_octant_follows_the_reports_decision_rule() {
    // Δx = 6, Δy = 2: p0 = 2·2 − 6 = −2 → E; then p = 2 → NE; −6 → E; …
    assert_eq!(
        pts((0, 0), (6, 2)),
        [(0, 0), (1, 0), (2, 1), (3, 1), (4, 1), (5, 2), (6, 2)]
    );
    assert_eq!(picture((0, 0), (6, 2), 7, 3), ["##.....", "..###..", ".....##"]);
}

#[test]
fn every_octant_is_the_mirror_of_the_first() {
    let base = pts((0, 0), (7, 3));
    // (x, y) → each of the eight symmetries of the square.
    type Sym = fn((i32, i32)) -> (i32, i32);
    let maps: [Sym; 8] = [
        |(x, y)| (x, y),
        |(x, y)| (y, x),
        |(x, y)| (-y, x),
        |(x, y)| (-x, y),
        |(x, y)| (-x, -y),
        |(x, y)| (-y, -x),
        |(x, y)| (y, -x),
        |(x, y)| (x, -y),
    ];
    for m in maps {
        let line = pts((0, 0), m((7, 3)));
        let expected: Vec<_> = base.iter().map(|&p| m(p)).collect();
        assert_eq!(line, expected, "octant of {:?}", m((7, 3)));
    }
}

#[test]
fn special_lines() {
    assert_eq!(pts((3, 4), (3, 4)), [(3, 4)]);
    assert_eq!(pts((0, 0), (3, 0)), [(0, 0), (1, 0), (2, 0), (3, 0)]);
    assert_eq!(pts((0, 2), (0, -1)), [(0, 2), (0, 1), (0, 0), (0, -1)]);
    assert_eq!(pts((0, 0), (3, 3)), [(0, 0), (1, 1), (2, 2), (3, 3)]);
    assert_eq!(pts((0, 0), (-3, 3)), [(0, 0), (-1, 1), (-2, 2), (-3, 3)]);
    assert_eq!(picture((0, 3), (3, 0), 4, 4), ["...#", "..#.", ".#..", "#..."]);
}

#[test]
fn a_tie_is_the_same_pixel_from_both_ends() {
    // Δx = 2, Δy = 1: the ideal line crosses x = 1 exactly at y = 0.5.
    let fwd = pts((0, 0), (2, 1));
    assert_eq!(fwd, [(0, 0), (1, 1), (2, 1)]);
    let mut back = pts((2, 1), (0, 0));
    back.reverse();
    assert_eq!(back, fwd);
}

#[test]
fn extreme_endpoints_do_not_overflow() {
    let a = IVec2::new(i32::MIN, i32::MIN);
    let b = IVec2::new(i32::MAX, i32::MAX);
    let n = bresenham(a, b).size_hint().0 as u64;
    assert_eq!(n, u64::from(u32::MAX) + 1);
    // Clipped to a 10×10 grid, only the diagonal's visible part is walked.
    let visible: Vec<_> = bresenham_clipped(a, b, 10, 10).collect();
    assert_eq!(visible.len(), 10);
    assert_eq!(visible[0], IVec2::ZERO);
}

fn coord() -> impl Strategy<Value = i32> {
    -200i32..200
}

proptest! {
    #![proptest_config(cases(512))]

    #[test]
    fn line_properties(x0 in coord(), y0 in coord(), x1 in coord(), y1 in coord()) {
        let (a, b) = (IVec2::new(x0, y0), IVec2::new(x1, y1));
        let line: Vec<IVec2> = bresenham(a, b).collect();
        let (dx, dy) = ((x1 - x0).abs(), (y1 - y0).abs());
        prop_assert_eq!(line.len() as i32, dx.max(dy) + 1);
        prop_assert_eq!(line[0], a);
        prop_assert_eq!(*line.last().unwrap(), b);
        for w in line.windows(2) {
            let d = (w[1] - w[0]).abs();
            prop_assert!(d.max_element() == 1, "8-connected, one major step each");
        }
        // Within half a pixel of the ideal line along the minor axis.
        for p in &line {
            let err = if dx >= dy {
                if dx == 0 { 0.0 } else {
                    let t = f64::from(p.x - x0) / f64::from(x1 - x0);
                    (f64::from(y0) + t * f64::from(y1 - y0) - f64::from(p.y)).abs()
                }
            } else {
                let t = f64::from(p.y - y0) / f64::from(y1 - y0);
                (f64::from(x0) + t * f64::from(x1 - x0) - f64::from(p.x)).abs()
            };
            prop_assert!(err <= 0.5 + 1e-12, "pixel {p} is {err} off the line");
        }
        // Reversal: the same pixels in the opposite order.
        let mut back: Vec<IVec2> = bresenham(b, a).collect();
        back.reverse();
        prop_assert_eq!(&back, &line);
    }

    #[test]
    fn clipping_keeps_exactly_the_visible_pixels(
        x0 in -3000i32..3000, y0 in -3000i32..3000, x1 in -3000i32..3000, y1 in -3000i32..3000,
        w in 1u32..40, h in 1u32..40,
    ) {
        let (a, b) = (IVec2::new(x0, y0), IVec2::new(x1, y1));
        let inside = |p: &IVec2| p.x >= 0 && p.y >= 0 && (p.x as u32) < w && (p.y as u32) < h;
        let expected: Vec<IVec2> = bresenham(a, b).filter(inside).collect();
        let clipped: Vec<IVec2> = bresenham_clipped(a, b, w, h).collect();
        prop_assert_eq!(clipped, expected);
    }

    #[test]
    fn row_extents_match_the_walk(
        x0 in -500i32..500, y0 in -60i32..60, x1 in -500i32..500, y1 in -60i32..60,
        r0 in -70i32..70, rn in 0i32..80,
    ) {
        let (a, b) = (IVec2::new(x0, y0), IVec2::new(x1, y1));
        let rows = r0..r0 + rn;
        let mut expected = std::collections::BTreeMap::new();
        for p in bresenham(a, b).filter(|p| rows.contains(&p.y)) {
            let e = expected.entry(p.y).or_insert((i64::MAX, i64::MIN));
            e.0 = e.0.min(i64::from(p.x));
            e.1 = e.1.max(i64::from(p.x));
        }
        let mut got = std::collections::BTreeMap::new();
        row_extents(a, b, rows, |y, lo, hi| {
            assert!(got.insert(y, (lo, hi)).is_none(), "row {y} reported twice");
        });
        prop_assert_eq!(got, expected);
    }
}

#[test]
fn lines_are_sets_without_repeats() {
    let line = pts((0, 0), (17, -5));
    let set: HashSet<_> = line.iter().collect();
    assert_eq!(set.len(), line.len());
}

/// A clipping rectangle wider or taller than `i32::MAX` holds every pixel
/// of a line: its last column was computed as `width as i32 − 1`, which
/// wrapped to a negative bound and clipped the line away.
#[test]
fn clipping_to_a_rectangle_past_i32_max_keeps_the_line() {
    let (a, b) = (IVec2::new(0, 0), IVec2::new(5, 2));
    let all: Vec<IVec2> = bresenham(a, b).collect();
    for (w, h) in [(3_000_000_000, 10), (10, 3_000_000_000), (u32::MAX, u32::MAX)] {
        assert_eq!(bresenham_clipped(a, b, w, h).collect::<Vec<_>>(), all, "{w}×{h}");
    }
}
