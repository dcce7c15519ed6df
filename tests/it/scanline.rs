//! The scanline fill: covers the interior, stays inside the grid.

use cellrast::raster::RasterMode;
use glam::Vec2;
use proptest::prelude::*;

use crate::common::{cases, coverage_by};

fn counts(t: [Vec2; 3], w: u32, h: u32) -> Vec<u32> {
    coverage_by(RasterMode::Scanline, &[t], w, h)
}

/// Distance from p to the line through a and b, signed inward.
fn inward(a: Vec2, b: Vec2, c: Vec2, p: Vec2) -> f32 {
    let n = (b - a).perp().normalize();
    let s = n.dot(c - a).signum();
    s * n.dot(p - a)
}

fn tri(v: &[(f32, f32)]) -> [Vec2; 3] {
    [
        Vec2::new(v[0].0, v[0].1),
        Vec2::new(v[1].0, v[1].1),
        Vec2::new(v[2].0, v[2].1),
    ]
}

proptest! {
    #![proptest_config(cases(256))]

    #[test]
    fn covers_every_sample_more_than_a_pixel_inside(v in proptest::collection::vec((0.0f32..60.0, 0.0f32..40.0), 3)) {
        let t = tri(&v);
        prop_assume!((t[1] - t[0]).perp_dot(t[2] - t[0]).abs() > 1.0);
        let c = counts(t, 60, 40);
        for y in 0..40u32 {
            for x in 0..60u32 {
                let p = Vec2::new(x as f32 + 0.5, y as f32 + 0.5);
                let d = (0..3).map(|k| inward(t[k], t[(k + 1) % 3], t[(k + 2) % 3], p)).fold(f32::INFINITY, f32::min);
                if d > 1.0 {
                    prop_assert_eq!(c[(y * 60 + x) as usize], 1, "sample ({}, {}) is {} inside", x, y, d);
                }
            }
        }
    }

    #[test]
    fn never_writes_outside_the_grid(
        v in proptest::collection::vec((-1e5f32..1e5, -1e5f32..1e5), 3),
        w in 1u32..50, h in 1u32..50,
    ) {
        // The assertion inside `counts` checks every span.
        let _ = counts(tri(&v), w, h);
    }
}

#[test]
fn a_shared_edge_is_drawn_by_both_triangles() {
    let (a, b, c, d) = (
        Vec2::new(1.5, 1.5),
        Vec2::new(8.5, 1.5),
        Vec2::new(8.5, 6.5),
        Vec2::new(1.5, 6.5),
    );
    let mut total = vec![0u32; 100];
    for t in [[a, b, c], [a, c, d]] {
        for (k, n) in counts(t, 10, 10).into_iter().enumerate() {
            total[k] += n;
        }
    }
    // The diagonal a–c: every one of its Bresenham pixels is doubled.
    for p in cellrast::raster::bresenham(glam::IVec2::new(1, 1), glam::IVec2::new(8, 6)) {
        assert_eq!(total[(p.y * 10 + p.x) as usize], 2, "diagonal pixel {p}");
    }
}

#[test]
fn degenerate_and_non_finite_triangles_draw_nothing() {
    let p = Vec2::new(2.5, 2.5);
    for t in [
        [p, p, p],
        [p, Vec2::new(f32::NAN, 0.0), p + Vec2::ONE],
        [p, Vec2::splat(1e30), p + Vec2::X],
    ] {
        assert!(counts(t, 10, 10).iter().all(|&n| n == 0), "{t:?}");
    }
}

proptest! {
    #![proptest_config(cases(256))]

    /// Both rasterizers emit at most one span per row, rows in increasing
    /// order (the per-sample stage takes a triangle's dirty rows from its
    /// first and last span), including triangles that leave the grid.
    #[test]
    fn spans_come_one_per_row_in_order(v in proptest::collection::vec((-20.0f32..80.0, -20.0f32..60.0), 3)) {
        let t = tri(&v);
        for mode in [RasterMode::Exact, RasterMode::Scanline] {
            let mut rows = Vec::new();
            cellrast::raster::Rasterizer::new(mode, 60, 40).fill(t, |s| rows.push(s.y));
            prop_assert!(rows.windows(2).all(|w| w[0] < w[1]), "{mode:?} {t:?}: {rows:?}");
        }
    }
}

/// A grid taller than `i32::MAX` fills a triangle as a small grid does
/// (its last row was `height as i32 − 1`, wrapped to a negative bound).
#[test]
fn a_grid_past_i32_max_fills_as_a_small_one() {
    let t = tri(&[(1.0, 1.0), (9.0, 2.0), (3.0, 7.0)]);
    let samples = |h: u32| {
        let mut n = 0;
        cellrast::raster::scanline::Scanline::default().fill(t, 20, h, |s| n += s.len);
        n
    };
    assert!(samples(20) > 0);
    assert_eq!(samples(3_000_000_000), samples(20));
}
