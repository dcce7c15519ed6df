//! The report's scanline fill: snapped vertices, Bresenham edges, min–max
//! spans. (The report is the course report this project grew from; see
//! ARCHITECTURE.md. This is the classic textbook method.)
//!
//! Input: three vertices in sample coordinates. Output: one [`Span`] per
//! row between the lowest and highest snapped vertex.
//!
//! Each vertex is snapped to the sample whose square contains it (the
//! nearest sample centre), the three edges are walked as Bresenham lines,
//! and each row is filled from the smallest to the largest edge x,
//! inclusive. It is cheap — integer only, no per-sample tests — but
//! inexact: vertices move by up to half a sample, and the pixels of an edge
//! belong to *both* triangles that share it, so a mesh draws its shared
//! edges twice (see the `fill-rules` demo with the overdraw blitter).
//!
//! Per-row extremes come from [`row_extents`], so an edge far off-screen
//! costs the rows it crosses, not its length. Attributes are interpolated
//! with barycentrics of the unsnapped triangle; on the overhanging edge
//! pixels they extrapolate slightly beyond the vertices' values.

use glam::{DVec2, IVec2, Vec2, Vec3A};

use super::Span;
use super::exact::MAX_COORD;
use super::line::row_extents;

/// Reusable per-row scratch for the scanline fill.
#[derive(Clone, Debug, Default)]
pub struct Scanline {
    rows: Vec<(i64, i64)>,
}

/// Snap to the sample containing `v`, or `None` if not drawable.
#[must_use]
pub fn snap(v: Vec2) -> Option<IVec2> {
    let ok = |c: f32| c.is_finite() && c.abs() <= MAX_COORD;
    (ok(v.x) && ok(v.y)).then(|| IVec2::new(v.x.floor() as i32, v.y.floor() as i32))
}

impl Scanline {
    /// Fill one triangle; returns whether it was drawable (finite, in
    /// range, non-zero area before snapping).
    pub fn fill(&mut self, v: [Vec2; 3], width: u32, height: u32, mut span: impl FnMut(&Span)) -> bool {
        let (Some(a), Some(b), Some(c)) = (snap(v[0]), snap(v[1]), snap(v[2])) else {
            return false;
        };
        let f: [DVec2; 3] = v.map(|p| p.as_dvec2());
        let area = (f[1] - f[0]).perp_dot(f[2] - f[0]);
        if area == 0.0 {
            return false;
        }
        let y0 = a.y.min(b.y).min(c.y).max(0);
        // A height past i32::MAX holds every snapped row (no wrap to −1).
        let y1 =
            a.y.max(b.y)
                .max(c.y)
                .min(i32::try_from(height).unwrap_or(i32::MAX) - 1);
        if y0 > y1 {
            return true;
        }
        let rows = &mut self.rows;
        rows.clear();
        rows.resize((y1 - y0 + 1) as usize, (i64::MAX, i64::MIN));
        for (p, q) in [(a, b), (b, c), (c, a)] {
            row_extents(p, q, y0..y1 + 1, |y, lo, hi| {
                let r = &mut rows[(y - y0) as usize];
                r.0 = r.0.min(lo);
                r.1 = r.1.max(hi);
            });
        }

        // Barycentric planes of the unsnapped triangle: λk(x, y) is linear.
        let inv = 1.0 / area;
        let weight = |k: usize, p: DVec2| {
            let (e0, e1) = (f[(k + 1) % 3], f[(k + 2) % 3]);
            (e1 - e0).perp_dot(p - e0) * inv
        };
        let origin = DVec2::new(0.5, 0.5);
        let mut base = [0f64; 3];
        let mut dx = [0f64; 3];
        let mut dy = [0f64; 3];
        for k in 0..3 {
            base[k] = weight(k, origin);
            dx[k] = weight(k, origin + DVec2::X) - base[k];
            dy[k] = weight(k, origin + DVec2::Y) - base[k];
        }
        let dbary = Vec3A::new(dx[0] as f32, dx[1] as f32, dx[2] as f32);
        for (r, &(lo, hi)) in rows.iter().enumerate() {
            let lo = lo.max(0);
            let hi = hi.min(i64::from(width) - 1);
            if lo > hi {
                continue;
            }
            let y = y0 + r as i32;
            let at = |k: usize| (base[k] + dx[k] * lo as f64 + dy[k] * f64::from(y)) as f32;
            span(&Span {
                y: y as u32,
                x0: lo as u32,
                len: (hi - lo + 1) as u32,
                bary: Vec3A::new(at(0), at(1), at(2)),
                dbary,
            });
        }
        true
    }
}
