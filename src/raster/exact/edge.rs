//! Edge functions and the triangle setup of the exact rasterizer.
//!
//! Input: three snapped vertices (`I64Vec2`, 8 fractional bits). Output:
//! a [`Setup`] — three [`Edge`]s in the order that gives the triangle a
//! positive area, each with its top-left bias, twice the area, and the map
//! back to the caller's vertex order — from which the row scans find spans
//! and weigh their samples. Cost: a cross product, three edges (two
//! multiplies each) and a comparison per triangle; `1/area`, one `f64`
//! division, when its weights are first needed (at once for a box of
//! several candidates, only once the sample is found covered for a box of
//! one); for the wide boxes' rows, one integer division per edge and row
//! ([`Edge::columns`]).
//! Exact: edge values and the area are `i64` integers, with no overflow
//! in the rasterizer's coordinate range; a sample's weights are those
//! integers times `1/area` in `f64`, rounded once to `f32`.
//!
//! Orientation, defined once for the whole crate: in sample space (x
//! right, y down) a triangle `(a, b, c)` has *positive area* when
//! `cross(b − a, c − a) > 0`, *negative area* when it is `< 0`. On a
//! y-down screen a positive-area triangle looks clockwise: `a = (0, 0)`,
//! `b = (1, 0)`, `c = (0, 1)` has area +1 and runs top-left → top-right →
//! bottom-left. A negative-area one looks counter-clockwise. [`Setup::new`]
//! swaps two vertices of a negative-area triangle, so every edge below
//! belongs to a positive-area triangle: its inside is where `E ≥ 0`.

use glam::{I64Vec2, Vec3A};

use super::{HALF, ONE, cross};
use crate::raster::Span;

#[derive(Clone, Copy, Debug)]
pub(super) struct Edge {
    /// The edge function of edge `a → b`, `d = b − a`:
    /// `E(x, y) = kx·x + ky·y + c = cross(d, (x, y) − a)`, in fixed-point
    /// units. Positive on the inside of a positive-area triangle, zero on
    /// the edge's line. `kx = −d.y` is its change per unit of x,
    pub(super) kx: i64,
    /// `ky = d.x` its change per unit of y,
    pub(super) ky: i64,
    /// and `c = d.y·a.x − d.x·a.y` its value at the origin.
    pub(super) c: i64,
    /// 0 on top and left edges (a sample exactly on them is inside), −1
    /// elsewhere (the sample must be strictly inside).
    pub(super) bias: i64,
}

impl Edge {
    pub(super) fn new(a: I64Vec2, b: I64Vec2) -> Self {
        let d = b - a;
        // The top-left rule, for a positive-area triangle (y down, so it
        // looks clockwise): a *top* edge is horizontal with the triangle
        // below it, walked in +x (`d.y == 0, d.x > 0`); a *left* edge is
        // on the triangle's left side, walked upwards (`d.y < 0`). A
        // sample centre exactly on one of these (E = 0) is inside: bias 0;
        // on any other edge bias −1 asks for E ≥ 1, strictly inside. Two
        // triangles sharing an edge walk it in opposite directions, so it
        // is top or left for exactly one of them: its samples count once.
        let top_left = d.y < 0 || (d.y == 0 && d.x > 0);
        Edge {
            kx: -d.y,
            ky: d.x,
            c: d.y * a.x - d.x * a.y,
            bias: if top_left { 0 } else { -1 },
        }
    }

    /// Sample columns `lo..=hi` of row centre `yc` where this edge admits
    /// the sample; `None` when it admits none.
    pub(super) fn columns(&self, yc: i64) -> Option<(i64, i64)> {
        // E(i) = kx·256·i + k, with the sample centre at 256·i + 128.
        let k = self.kx * HALF + self.ky * yc + self.c + self.bias;
        let step = self.kx * ONE;
        match step.signum() {
            0 => (k >= 0).then_some((i64::MIN, i64::MAX)),
            // i ≥ −k / step, rounded up.
            1 => Some((ceil_div(-k, step), i64::MAX)),
            // i ≤ k / −step, rounded down.
            _ => Some((i64::MIN, k.div_euclid(-step))),
        }
    }

    pub(super) fn value(&self, xc: i64, yc: i64) -> i64 {
        self.kx * xc + self.ky * yc + self.c
    }
}

fn ceil_div(a: i64, b: i64) -> i64 {
    -((-a).div_euclid(b))
}

/// A triangle set up for edge tests: its vertices in positive-area order
/// (see the module doc), their edge functions, and the map back to the
/// caller's vertex order.
pub(super) struct Setup {
    /// Edge k is opposite vertex k, so `E_k / area` is vertex k's weight.
    pub(super) edges: [Edge; 3],
    /// `order[k]` = the caller's index of internal vertex k.
    pub(super) order: [usize; 3],
    /// Twice the area, in fixed-point units squared (> 0).
    pub(super) area: i64,
}

impl Setup {
    /// `None` for a zero-area triangle; either winding is accepted.
    #[inline]
    pub(super) fn new(mut p: [I64Vec2; 3]) -> Option<Setup> {
        let mut order = [0usize, 1, 2];
        let mut area = cross(p[1] - p[0], p[2] - p[0]);
        if area == 0 {
            return None;
        }
        if area < 0 {
            p.swap(1, 2);
            order.swap(1, 2);
            area = -area;
        }
        Some(Setup {
            edges: [
                Edge::new(p[1], p[2]),
                Edge::new(p[2], p[0]),
                Edge::new(p[0], p[1]),
            ],
            order,
            area,
        })
    }

    /// `1 / area`, computed where the weights are first needed: a box of
    /// one candidate asks for it only once its sample is covered (a
    /// division most of those triangles never pay for).
    #[inline]
    pub(super) fn inv_area(&self) -> f64 {
        1.0 / self.area as f64
    }

    /// The caller's vertex weights at sample centre (xc, yc).
    #[inline]
    pub(super) fn weights(&self, xc: i64, yc: i64, inv_area: f64) -> Vec3A {
        let w = self.edges.map(|e| (e.value(xc, yc) as f64 * inv_area) as f32);
        self.in_caller_order(w)
    }

    /// Their change per column.
    #[inline]
    pub(super) fn dweights(&self, inv_area: f64) -> Vec3A {
        let d = self.edges.map(|e| (e.kx as f64 * ONE as f64 * inv_area) as f32);
        self.in_caller_order(d)
    }

    /// The span of `len` samples from column `x0` of row `y` whose first
    /// sample has edge values `e` (bias included, as the scans step them),
    /// weighed as [`Setup::weights`] would weigh that sample.
    #[inline(always)]
    pub(super) fn span_from(
        &self,
        e: [i64; 3],
        (y, x0, len): (i64, i64, i64),
        (inv_area, dbary): (f64, Vec3A),
    ) -> Span {
        let w = [0, 1, 2].map(|i| ((e[i] - self.edges[i].bias) as f64 * inv_area) as f32);
        Span {
            y: y as u32,
            x0: x0 as u32,
            len: len as u32,
            bary: self.in_caller_order(w),
            dbary,
        }
    }

    /// Internal vertex order → the caller's, built in registers.
    #[inline]
    pub(super) fn in_caller_order(&self, w: [f32; 3]) -> Vec3A {
        match self.order {
            [0, 1, 2] => Vec3A::new(w[0], w[1], w[2]),
            _ => Vec3A::new(w[0], w[2], w[1]),
        }
    }
}
