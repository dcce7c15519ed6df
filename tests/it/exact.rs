//! The exact rasterizer: watertight, top-left rule, order- and
//! translation-invariant, silent on degenerate input.

use cellrast::raster::exact::{self, snap};
use glam::{I64Vec2, Vec2};
use proptest::prelude::*;

use crate::common::{cases, coverage};

const W: u32 = 48;
const H: u32 = 40;

/// Exact orientation of sample centre (x, y) against a snapped edge a→b:
/// the sign of (b − a) × (p − a) in fixed point, in i128.
fn side(a: I64Vec2, b: I64Vec2, x: u32, y: u32) -> i128 {
    let p = (i128::from(x) * 256 + 128, i128::from(y) * 256 + 128);
    let (ax, ay, bx, by) = (a.x as i128, a.y as i128, b.x as i128, b.y as i128);
    (bx - ax) * (p.1 - ay) - (by - ay) * (p.0 - ax)
}

/// Whether sample (x, y) is strictly inside triangle t (either winding).
fn strictly_inside(t: [Vec2; 3], x: u32, y: u32) -> bool {
    let p = t.map(|v| snap(v).unwrap());
    let s = [
        side(p[0], p[1], x, y),
        side(p[1], p[2], x, y),
        side(p[2], p[0], x, y),
    ];
    s.iter().all(|&v| v > 0) || s.iter().all(|&v| v < 0)
}

/// Whether sample (x, y) lies on segment a→b (endpoints included).
fn on_segment(a: Vec2, b: Vec2, x: u32, y: u32) -> bool {
    let (a, b) = (snap(a).unwrap(), snap(b).unwrap());
    if side(a, b, x, y) != 0 {
        return false;
    }
    let p = I64Vec2::new(i64::from(x) * 256 + 128, i64::from(y) * 256 + 128);
    p.x >= a.x.min(b.x) && p.x <= a.x.max(b.x) && p.y >= a.y.min(b.y) && p.y <= a.y.max(b.y)
}

fn fan(centre: Vec2, rim: &[Vec2]) -> Vec<[Vec2; 3]> {
    (0..rim.len())
        .map(|k| [centre, rim[k], rim[(k + 1) % rim.len()]])
        .collect()
}

/// Every sample strictly inside a fan triangle, on a spoke (a shared edge),
/// or at the centre is covered exactly once; nothing is covered twice; a
/// sample off the fan and off its rim is not covered.
fn check_fan(centre: Vec2, rim: &[Vec2]) -> Result<(), TestCaseError> {
    let tris = fan(centre, rim);
    let counts = coverage(&tris, W, H);
    for y in 0..H {
        for x in 0..W {
            let n = counts[(y * W + x) as usize];
            prop_assert!(n <= 1, "sample ({x},{y}) covered {n} times");
            let inside = tris.iter().any(|&t| strictly_inside(t, x, y));
            let on_rim = (0..rim.len()).any(|k| on_segment(rim[k], rim[(k + 1) % rim.len()], x, y));
            let on_spoke = rim.iter().any(|&r| on_segment(centre, r, x, y));
            if (inside || on_spoke) && !on_rim {
                prop_assert_eq!(n, 1, "interior sample ({}, {}) not covered once", x, y);
            }
            if !inside && !on_rim && !on_spoke {
                prop_assert_eq!(n, 0, "outside sample ({}, {}) covered", x, y);
            }
        }
    }
    Ok(())
}

/// A convex fan: rim points at increasing angles around the centre.
fn fan_strategy(on_centres: bool) -> impl Strategy<Value = (Vec2, Vec<Vec2>)> {
    let jitter = if on_centres { 0.0..=0.0 } else { -0.5f32..=0.5 };
    (
        3usize..10,
        proptest::collection::vec((4.0f32..18.0, jitter.clone()), 10),
        0.0f32..1.0,
        jitter,
    )
        .prop_map(move |(n, radii, phase, cj)| {
            let c = Vec2::new(24.5, 20.5) + Vec2::splat(cj);
            let rim = (0..n)
                .map(|k| {
                    let a = std::f32::consts::TAU * (k as f32 + phase) / n as f32;
                    let (r, j) = radii[k];
                    let p = c + Vec2::new(a.cos(), a.sin()) * r;
                    if on_centres {
                        p.floor() + Vec2::splat(0.5)
                    } else {
                        p + Vec2::splat(j / 256.0)
                    }
                })
                .collect();
            (c, rim)
        })
}

proptest! {
    #![proptest_config(cases(64))]

    #[test]
    fn fans_are_watertight((c, rim) in fan_strategy(false)) {
        check_fan(c, &rim)?;
    }

    #[test]
    fn fans_on_sample_centres_are_watertight((c, rim) in fan_strategy(true)) {
        check_fan(c, &rim)?;
    }

    #[test]
    fn fans_a_256th_off_sample_centres_are_watertight((c, rim) in fan_strategy(true), dx in -1i32..=1, dy in -1i32..=1) {
        let shift = Vec2::new(dx as f32, dy as f32) / 256.0;
        let rim: Vec<Vec2> = rim.iter().map(|&p| p + shift).collect();
        check_fan(c + shift, &rim)?;
    }

    #[test]
    fn quads_cover_the_same_samples_whichever_diagonal_splits_them(
        pts in proptest::collection::vec((2.0f32..46.0, 2.0f32..38.0), 4),
        snap_to_centres in any::<bool>(),
    ) {
        let mut q: Vec<Vec2> = pts.iter().map(|&(x, y)| Vec2::new(x, y)).collect();
        if snap_to_centres {
            for p in &mut q { *p = p.floor() + Vec2::splat(0.5); }
        }
        // Order the points around their centroid so the quad is simple.
        let m = q.iter().copied().sum::<Vec2>() / 4.0;
        q.sort_by(|a, b| (*a - m).to_angle().total_cmp(&(*b - m).to_angle()));
        // Convex as the rasterizer sees it: on the snapped corners, in
        // exact integers. (Tested on the floats, a corner turning by 0.015
        // there became concave once snapped — (3.7324245, 37.944183),
        // (2, 2), (30.033278, 30.61176), (17.609125, 34.07608) — and the
        // two diagonals then overlap by design.)
        let s = q.iter().map(|&v| snap(v).unwrap()).collect::<Vec<I64Vec2>>();
        let convex = (0..4).all(|k| {
            let (d, e) = (s[(k + 1) % 4] - s[k], s[(k + 2) % 4] - s[(k + 1) % 4]);
            d.x * e.y - d.y * e.x > 0
        });
        prop_assume!(convex);
        let a = coverage(&[[q[0], q[1], q[2]], [q[0], q[2], q[3]]], W, H);
        let b = coverage(&[[q[0], q[1], q[3]], [q[1], q[2], q[3]]], W, H);
        prop_assert!(a.iter().all(|&n| n <= 1));
        prop_assert_eq!(&a, &b);
        // And every sample strictly inside either triangle is covered.
        for y in 0..H {
            for x in 0..W {
                if strictly_inside([q[0], q[1], q[2]], x, y) || strictly_inside([q[0], q[2], q[3]], x, y) {
                    prop_assert_eq!(a[(y * W + x) as usize], 1);
                }
            }
        }
    }

    #[test]
    fn vertex_order_changes_nothing(v in proptest::collection::vec((-10.0f32..60.0, -10.0f32..50.0), 3)) {
        let t = [Vec2::new(v[0].0, v[0].1), Vec2::new(v[1].0, v[1].1), Vec2::new(v[2].0, v[2].1)];
        let base = coverage(&[t], W, H);
        for perm in [[1, 2, 0], [2, 0, 1], [0, 2, 1], [2, 1, 0], [1, 0, 2]] {
            let p = perm.map(|k| t[k]);
            prop_assert_eq!(&coverage(&[p], W, H), &base);
        }
    }

    #[test]
    fn integer_translation_shifts_coverage_exactly(
        v in proptest::collection::vec((0i32..20 * 4096, 0i32..16 * 4096), 3),
        dx in 0u32..20, dy in 0u32..16,
    ) {
        // Multiples of 1/4096, so adding a whole number is exact in f32
        // (any f32 rounding would move the snapped vertex, not a bug).
        let q = |(x, y): (i32, i32)| Vec2::new(x as f32, y as f32) / 4096.0;
        let t = [q(v[0]), q(v[1]), q(v[2])];
        let d = Vec2::new(dx as f32, dy as f32);
        let a = coverage(&[t], W, H);
        let b = coverage(&[t.map(|p| p + d)], W, H);
        for y in 0..H - dy {
            for x in 0..W - dx {
                prop_assert_eq!(a[(y * W + x) as usize], b[((y + dy) * W + x + dx) as usize]);
            }
        }
        prop_assert_eq!(a.iter().sum::<u32>(), b.iter().sum::<u32>());
    }

    #[test]
    fn barycentrics_interpolate_the_vertices(v in proptest::collection::vec((0.0f32..48.0, 0.0f32..40.0), 3)) {
        let t = [Vec2::new(v[0].0, v[0].1), Vec2::new(v[1].0, v[1].1), Vec2::new(v[2].0, v[2].1)];
        let p = t.map(|q| snap(q).unwrap().as_vec2() / 256.0);
        exact::fill(t, W, H, |s| {
            for k in 0..s.len {
                let b = s.bary_at(k);
                assert!((b.x + b.y + b.z - 1.0).abs() < 1e-4);
                assert!(b.min_element() > -1e-4, "sample inside has weights ≥ 0: {b}");
                let at = p[0] * b.x + p[1] * b.y + p[2] * b.z;
                let centre = Vec2::new((s.x0 + k) as f32 + 0.5, s.y as f32 + 0.5);
                assert!((at - centre).length() < 1e-2, "weights reproduce the sample position");
            }
        });
    }
}

#[test]
fn top_left_rule_on_a_square_of_two_triangles() {
    // A 4×2 rectangle with corners on sample centres: the samples on its
    // left and top edges are inside, those on the right and bottom are not.
    let c = |x: f32, y: f32| Vec2::new(x + 0.5, y + 0.5);
    let (a, b, cc, d) = (c(1.0, 1.0), c(5.0, 1.0), c(5.0, 3.0), c(1.0, 3.0));
    let counts = coverage(&[[a, b, cc], [a, cc, d]], 7, 5);
    let pic: Vec<String> = (0..5)
        .map(|y| {
            (0..7)
                .map(|x| char::from_digit(counts[y * 7 + x], 10).unwrap())
                .collect()
        })
        .collect();
    assert_eq!(pic, ["0000000", "0111100", "0111100", "0000000", "0000000"]);
}

#[test]
fn degenerate_and_non_finite_triangles_draw_nothing() {
    let p = Vec2::new(3.5, 3.5);
    let q = Vec2::new(10.0, 7.0);
    let cases: Vec<[Vec2; 3]> = vec![
        [p, p, p],
        [p, q, p],
        [p, q, p + (q - p) * 2.0],
        [p, q, Vec2::new(f32::NAN, 1.0)],
        [p, q, Vec2::new(f32::INFINITY, 1.0)],
        [p, q, Vec2::new(1.0, f32::NEG_INFINITY)],
        [p, q, Vec2::new(1e30, 1.0)],
        [Vec2::splat(f32::MAX), q, Vec2::splat(f32::MIN)],
    ];
    for t in cases {
        let mut called = false;
        let drawn = exact::fill(t, 20, 20, |_| called = true);
        assert!(!drawn && !called, "{t:?} drew something");
    }
}

#[test]
fn off_grid_triangles_are_clipped_not_wrapped() {
    let huge = [Vec2::new(-2e6, -2e6), Vec2::new(2e6, -2e6), Vec2::new(0.0, 2e6)];
    let counts = coverage(&[huge], 30, 20);
    assert!(
        counts.iter().all(|&n| n == 1),
        "a screen-covering triangle covers every sample once"
    );
}
