//! Bresenham lines: integer pixels from two integer endpoints.
//!
//! Input: two [`IVec2`] endpoints. Output: an iterator of [`IVec2`] pixels,
//! `from` first and `to` last, exactly `max(|Δx|, |Δy|) + 1` of them,
//! 8-connected, each within half a pixel of the ideal line along the minor
//! axis.
//!
//! The walk is the report's decision rule (the course report this project
//! grew from; see ARCHITECTURE.md), generalised to all eight octants by
//! symmetry: along the *major* axis (the one with the larger Δ) every step
//! moves one pixel; the decision parameter `p0 = 2Δminor − Δmajor` chooses
//! between a major step only (the first octant's *E*: minor unchanged,
//! `p += 2Δminor`) and a major and a minor step (its *NE*:
//! `p += 2Δminor − 2Δmajor`). Only integer additions and comparisons
//! run per pixel; the state is kept in `i64` so any pair of `i32` endpoints
//! works without overflow.
//!
//! **Reversal.** Walking from `from` to `to` and from `to` to `from` gives
//! the *same set* of pixels, in opposite order. The report's rule breaks a
//! tie (the ideal line passing exactly half-way between two pixels, `p = 0`)
//! towards NE; read backwards that would pick the other pixel. So the rule
//! `p ≥ 0 → NE` is used when the major coordinate increases, and its mirror
//! `p > 0 → NE` when it decreases. Shared edges of a wireframe therefore
//! look the same whichever triangle draws them.
//!
//! **Clipping.** [`bresenham_clipped`] yields only the pixels inside a
//! rectangle, and exactly those the unclipped walk would yield there, in
//! time proportional to the visible pixels: the walk starts at the first
//! visible step, whose decision parameter has a closed form. A line from
//! `-1e9` to `1e9` costs what its on-screen part costs.
//! [`row_extents`] gives, per row, the leftmost and rightmost pixel of a line
//! in O(rows) — what the scanline fill needs — with the same closed form.

use glam::IVec2;

/// A line prepared for walking: major/minor axes, deltas and step signs.
#[derive(Clone, Copy, Debug)]
struct Setup {
    origin: IVec2,
    /// Step along the major axis (+1 or −1 in its coordinate).
    major_step: IVec2,
    /// Step along the minor axis (+1 or −1 in its coordinate, or 0).
    minor_step: IVec2,
    /// |Δ| along the major axis.
    dmaj: i64,
    /// |Δ| along the minor axis (≤ `dmaj`).
    dmin: i64,
    /// Ties (`p == 0`) step the minor axis: true when walking in the
    /// canonical direction (major coordinate increasing).
    tie_steps: bool,
}

impl Setup {
    fn new(from: IVec2, to: IVec2) -> Self {
        let dx = i64::from(to.x) - i64::from(from.x);
        let dy = i64::from(to.y) - i64::from(from.y);
        let sx = dx.signum() as i32;
        let sy = dy.signum() as i32;
        let x_major = dx.abs() >= dy.abs();
        let (dmaj, dmin, major_step, minor_step, major_delta) = if x_major {
            (dx.abs(), dy.abs(), IVec2::new(sx, 0), IVec2::new(0, sy), dx)
        } else {
            (dy.abs(), dx.abs(), IVec2::new(0, sy), IVec2::new(sx, 0), dy)
        };
        Setup {
            origin: from,
            major_step,
            minor_step,
            dmaj,
            dmin,
            tie_steps: major_delta >= 0,
        }
    }

    /// Minor-axis offset of pixel `k` (0 ≤ k ≤ dmaj): `k·dmin/dmaj` rounded
    /// half up (canonical direction) or half down (reversed).
    fn minor_at(&self, k: i64) -> i64 {
        if self.dmaj == 0 {
            return 0;
        }
        // i128: k·dmin reaches 2^64 for lines across the whole i32 range.
        let num = 2 * i128::from(k) * i128::from(self.dmin);
        let (dmaj, den) = (i128::from(self.dmaj), 2 * i128::from(self.dmaj));
        let m = if self.tie_steps {
            (num + dmaj).div_euclid(den)
        } else {
            -((dmaj - num).div_euclid(den))
        };
        m as i64
    }

    /// Smallest step `k` whose minor offset is at least `m` (m ≥ 1).
    fn first_k_with_minor(&self, m: i64) -> i64 {
        // Canonical: 2k·dmin + dmaj ≥ 2m·dmaj  ⇔ k ≥ (2m−1)·dmaj / (2·dmin).
        // Reversed:  2k·dmin − dmaj > 2(m−1)·dmaj ⇔ k > (2m−1)·dmaj / (2·dmin).
        let num = (2 * i128::from(m) - 1) * i128::from(self.dmaj);
        let den = 2 * i128::from(self.dmin);
        let k = if self.tie_steps {
            -((-num).div_euclid(den))
        } else {
            num.div_euclid(den) + 1
        };
        k as i64
    }

    /// The decision parameter that chooses pixel `k + 1` from pixel `k`.
    ///
    /// Closed form: `p` starts at `2·dmin − dmaj`, gains `2·dmin` on every
    /// one of the `k` major steps and loses `2·dmaj` on every one of the `m`
    /// minor steps, so `p_k = 2·dmin·(k + 1) − dmaj − 2·dmaj·m`. That is
    /// `2·dmaj·(dmin·(k + 1)/dmaj − (m + ½))`: twice `dmaj` times how far
    /// the ideal line at step `k + 1` passes beyond the midpoint between
    /// minor offsets `m` and `m + 1`; `p ≥ 0` (or `> 0` reversed) steps minor.
    fn decision_at(&self, k: i64, m: i64) -> i64 {
        // Bounded by 2·dmaj in magnitude, though its terms are not.
        let (k, m) = (i128::from(k), i128::from(m));
        let (dmaj, dmin) = (i128::from(self.dmaj), i128::from(self.dmin));
        (2 * dmin * (k + 1) - dmaj - 2 * dmaj * m) as i64
    }

    fn pixel(&self, k: i64, m: i64) -> IVec2 {
        // The pixel lies between the endpoints, so it fits in i32; the
        // offsets alone may not.
        let p =
            self.origin.as_i64vec2() + self.major_step.as_i64vec2() * k + self.minor_step.as_i64vec2() * m;
        IVec2::new(p.x as i32, p.y as i32)
    }

    fn walk(self, k0: i64, k1: i64) -> Bresenham {
        let m = self.minor_at(k0);
        Bresenham {
            pos: self.pixel(k0, m),
            p: self.decision_at(k0, m),
            remaining: (k1 - k0 + 1).max(0) as u64,
            setup: self,
        }
    }
}

/// Iterator over the pixels of a Bresenham line; see [`bresenham`].
#[derive(Clone, Debug)]
pub struct Bresenham {
    setup: Setup,
    pos: IVec2,
    p: i64,
    remaining: u64,
}

impl Iterator for Bresenham {
    type Item = IVec2;

    fn next(&mut self) -> Option<IVec2> {
        if self.remaining == 0 {
            return None;
        }
        self.remaining -= 1;
        let out = self.pos;
        if self.remaining > 0 {
            let s = &self.setup;
            self.pos += s.major_step;
            let step_minor = if s.tie_steps { self.p >= 0 } else { self.p > 0 };
            if step_minor {
                self.pos += s.minor_step;
                self.p += 2 * s.dmin - 2 * s.dmaj;
            } else {
                self.p += 2 * s.dmin;
            }
        }
        Some(out)
    }

    fn size_hint(&self) -> (usize, Option<usize>) {
        let n = usize::try_from(self.remaining).unwrap_or(usize::MAX);
        (n, usize::try_from(self.remaining).ok())
    }
}

/// The pixels of the line from `from` to `to`, both included.
#[must_use]
pub fn bresenham(from: IVec2, to: IVec2) -> Bresenham {
    let s = Setup::new(from, to);
    let n = s.dmaj;
    s.walk(0, n)
}

/// The pixels of the line from `from` to `to` that lie in `0..width` ×
/// `0..height`, exactly as [`bresenham`] would yield them, in the same order,
/// without walking the invisible part.
#[must_use]
pub fn bresenham_clipped(from: IVec2, to: IVec2, width: u32, height: u32) -> Bresenham {
    let s = Setup::new(from, to);
    let (k0, k1) = visible_steps(&s, width, height).unwrap_or((1, 0));
    s.walk(k0, k1)
}

/// The range of steps `k` whose pixel lies inside the rectangle.
fn visible_steps(s: &Setup, width: u32, height: u32) -> Option<(i64, i64)> {
    if width == 0 || height == 0 {
        return None;
    }
    let lo = IVec2::ZERO;
    // Sizes past i32::MAX hold every i32 pixel (`as` would wrap them to −1).
    let last = |n: u32| i32::try_from(n - 1).unwrap_or(i32::MAX);
    let hi = IVec2::new(last(width), last(height));
    // Major axis: pixel coordinate origin + k·step must be in [lo, hi].
    let (omaj, smaj, lomaj, himaj) = axis(s.origin, s.major_step, lo, hi);
    let (mut k0, mut k1) = step_range(omaj, smaj, lomaj, himaj, s.dmaj)?;
    // Minor axis: monotone in k, so find the k range by the closed form.
    if s.dmin > 0 {
        let (omin, smin, lomin, himin) = axis(s.origin, s.minor_step, lo, hi);
        let (m0, m1) = step_range(omin, smin, lomin, himin, s.dmin)?;
        if m0 > 0 {
            k0 = k0.max(s.first_k_with_minor(m0));
        }
        if m1 < s.dmin {
            k1 = k1.min(s.first_k_with_minor(m1 + 1) - 1);
        }
    } else {
        let o = axis(s.origin, s.minor_step, lo, hi);
        let c = i64::from(o.0);
        if c < i64::from(o.2) || c > i64::from(o.3) {
            return None;
        }
    }
    (k0 <= k1).then_some((k0, k1))
}

/// Project origin, step and bounds onto the axis the step moves along
/// (x when the step is zero, which callers only use for the coordinate).
fn axis(origin: IVec2, step: IVec2, lo: IVec2, hi: IVec2) -> (i32, i32, i32, i32) {
    if step.y != 0 {
        (origin.y, step.y, lo.y, hi.y)
    } else if step.x != 0 {
        (origin.x, step.x, lo.x, hi.x)
    } else if origin.x < lo.x || origin.x > hi.x {
        // A point line: x is what matters for the major test, y for minor.
        (origin.x, 0, lo.x, hi.x)
    } else {
        (origin.y, 0, lo.y, hi.y)
    }
}

/// Steps `t` in `0..=n` with `lo ≤ origin + t·step ≤ hi`.
fn step_range(origin: i32, step: i32, lo: i32, hi: i32, n: i64) -> Option<(i64, i64)> {
    let o = i64::from(origin);
    let (lo, hi) = (i64::from(lo), i64::from(hi));
    let (t0, t1) = match step {
        0 => {
            if o < lo || o > hi {
                return None;
            }
            (0, n)
        }
        1 => (lo - o, hi - o),
        _ => (o - hi, o - lo),
    };
    let (t0, t1) = (t0.max(0), t1.min(n));
    (t0 <= t1).then_some((t0, t1))
}

/// For every row in `rows` that the line touches, call `f(row, xmin, xmax)`
/// with the leftmost and rightmost pixel of the line in that row — the same
/// pixels [`bresenham`] yields — in O(rows touched), however long the line.
pub fn row_extents(from: IVec2, to: IVec2, rows: std::ops::Range<i32>, mut f: impl FnMut(i32, i64, i64)) {
    let s = Setup::new(from, to);
    if s.major_step.x == 0 && s.dmaj > 0 {
        // y-major: one pixel per row; walk only the rows asked for.
        let (k0, k1) = match step_range(s.origin.y, s.major_step.y, rows.start, rows.end - 1, s.dmaj) {
            Some(r) => r,
            None => return,
        };
        for p in s.walk(k0, k1) {
            f(p.y, i64::from(p.x), i64::from(p.x));
        }
        return;
    }
    // x-major (or a point): each minor offset m covers a run of steps.
    if rows.is_empty() {
        return;
    }
    let sy = i64::from(s.minor_step.y);
    let Some((m0, m1)) = step_range(s.origin.y, s.minor_step.y, rows.start, rows.end - 1, s.dmin) else {
        return;
    };
    for m in m0..=m1 {
        let y = i64::from(s.origin.y) + sy * m;
        let ka = if m == 0 { 0 } else { s.first_k_with_minor(m) };
        let kb = if m == s.dmin {
            s.dmaj
        } else {
            s.first_k_with_minor(m + 1) - 1
        };
        let xa = i64::from(s.origin.x) + i64::from(s.major_step.x) * ka;
        let xb = i64::from(s.origin.x) + i64::from(s.major_step.x) * kb;
        f(y as i32, xa.min(xb), xa.max(xb));
    }
}
