//! Back-face culling of whole clusters, before their vertices are
//! transformed.
//!
//! Input: an object's object → clip matrix, the sample grid, and its
//! mesh's [`Cluster`]s. Output: for each cluster, whether every one of
//! its triangles is certainly culled — then its triangles are not touched
//! this frame, nor the runs of four vertices only it uses. The test must never
//! cull a triangle the per-triangle test ([`super::visible_fixed`] on the
//! snapped vertices) would draw, so it is a bound, not an estimate:
//!
//! - With `(x, y, w) = Q·p + t` the clip rows of a point and `e = −Q⁻¹t`
//!   the eye in object space, a triangle's exact screen area is
//!   `cross = −(W·H/4)·det Q·(p₀ − e)·N / (w₀w₁w₂)`, `N` its unnormalised
//!   normal (`(x, y, w)(p) = Q(p − e)`, and a determinant of three points
//!   so mapped is `det Q` times theirs). It is culled when `cross ≥ 0`.
//! - `(p₀ − e)·N` is the same from any point of the triangle's plane, so
//!   with `c` the cluster's centre it is `|N|·(N̂·(p₀ − c) + N̂·(c − e))`.
//!   The first term lies in `Cluster::planes` (the planes' offsets from
//!   the centre, once per mesh); every unit normal is within θ of the
//!   axis, and the axis at α from `k·(c − e)` (k = −sign det Q), so the
//!   second is at least `|c − e|·cos(α + θ)` for `k·N̂`. Their sum,
//!   `behind`, bounds `k·(p₀ − e)·N ≥ behind·|N|` from below: exact for the
//!   cone, where bounding the angle to `p₀ − e` by `α + θ + φ` (φ the
//!   sphere's angular radius, as this test did) also paid for the
//!   sphere's extent twice, in φ and in `|p₀ − e| ≥ |c − e| − r`.
//! - Snapping moves each screen coordinate by at most δ = 1/512 plus the
//!   vertex stage's `f32` error (bounded from the matrix and the
//!   cluster's extent), which changes `cross` by at most
//!   `δ(‖e₁‖₁ + ‖e₂‖₁ + ‖e₃‖₁) + 4δ²`: a corner's move changes it by its
//!   dot product with the opposite edge turned a right angle, and the
//!   moves' own product is twice the area of a triangle inside a square
//!   of side 2δ. The edges' screen lengths (L1) are bounded by the
//!   projection's derivative over the cluster, its x and y together
//!   (`max |a ± b|` of their rows' gradients, not `|a| + |b|`: √2 less at
//!   the screen's centre, and `x/w`'s and `y/w`'s terms added in
//!   quadrature for a camera's rows); `Cluster::thinness` holds the
//!   perimeter.
//! - The cluster is culled when the smallest possible `cross` exceeds the
//!   largest possible change (`cos(α + θ)` less 1e-7, the rest with 1e-9
//!   to spare for the f64 evaluation of these bounds; the row terms under
//!   1e30, where
//!   the vertex stage's `f32` neither overflows nor underflows), and its
//!   bounding sphere lies inside the guard-band clip volume with a margin
//!   for rounding (so every vertex has outcode 0 and none of the skipped
//!   vertices could have needed clipping).
//!
//! - The clip-volume and snap bounds come from a sphere holding the
//!   cluster. The whole mesh's sphere ([`Bound`], taken once a frame by
//!   [`ClusterCull::with_bound`]) holds every cluster's, and its bounds
//!   hold for each: a cluster they cull needs no bounds of its own, and
//!   one they do not is tested with its own, so the decisions are the
//!   same either way (tested).
//!
//! Cost (callgrind, the sphere at 160×96): 25 instructions for a cluster
//! facing the eye, 90 for one facing away that the angles keep, and
//! about 115 for one culled with the mesh's bounds (307 of the frame's
//! 400), ~430 with its own; a cluster of 16–64 triangles would cost the
//! per-triangle path 25–30 instructions per triangle and 56 per vertex.

use glam::{DMat3, DVec3, DVec4, Mat4};

use crate::clip::GUARD;
use crate::mesh::cluster::{Bound, Cluster};

/// One object's constants for testing its clusters this frame.
#[derive(Clone, Copy, Debug)]
pub struct ClusterCull {
    /// Clip rows x, y, z, w as functions of object-space points.
    rows: [DVec4; 4],
    /// The lengths of the gradients of the outcode's six plane functions
    /// (near, far, the guard band's four sides: `z`, `w − z`, `g·w ± x`,
    /// `g·w ± y`), whose values `culls` forms from the rows' values.
    planes: [f64; 6],
    /// The eye in object space.
    eye: DVec3,
    /// −sign det Q: culled iff `k·(p₀ − e)·N ≥ 0`.
    k: f64,
    /// `W·H/4·|det Q|`.
    area: f64,
    /// Half the grid, in samples.
    half: (f64, f64),
    /// Lengths of the x, y, w rows' gradients.
    norms: (f64, f64, f64),
    /// For `c = W/2·X ± H/2·Y` (the x and y rows' gradients, W the w
    /// row's), `|c|²` and `|c·W|`: what bounds a unit object-space step's
    /// L1 length on the screen (see [`Self::culls`]).
    steps: [(f64, f64); 2],
    /// The snap's bounds over the whole mesh's sphere, this frame
    /// ([`Self::with_bound`]).
    fast: Option<SnapBounds>,
}

/// What snapping can do to a cluster's triangles, from a sphere holding
/// them: a triangle's cross product is at least `scale·behind·|N|`
/// (`behind` the least `k·N̂ᵢ·(pᵢ − e)`), and a snap changes it by at most
/// `edge·|N|/thinness + square·|N|/min_normal`.
#[derive(Clone, Copy, Debug)]
struct SnapBounds {
    /// `W·H/4·|det Q| / w_max³`.
    scale: f64,
    /// `2δ·edge`: δ the snap's and the vertex stage's move, `edge` the
    /// screen's L1 length per unit of object length.
    edge: f64,
    /// `4δ²`.
    square: f64,
}

impl SnapBounds {
    /// Whether no snap can turn a triangle of `c` to face the eye.
    #[inline(always)]
    fn culls(&self, c: &Cluster, behind: f64) -> bool {
        // The smallest |cross| per unit of |N| (`lhs`), against the largest
        // change per unit of |N|: for a triangle of perimeter P,
        // `δ·edge·P + 4δ²` over |N|, at most `2δ·edge/thinness +
        // 4δ²/min_normal` — both terms together, not each taking half of
        // `lhs` (which asked twice the margin of the larger term: clusters
        // of slivers, such as a UV sphere's near its poles, failed it for
        // 20° past the silhouette). Multiplied out by the two positive
        // measures. The bounds are evaluated in f64 from exact inputs (f32
        // positions and matrix entries), to about 1e-15; 1e-9 more covers
        // that.
        let lhs = self.scale * behind;
        let slack = 1.0 + 1e-9;
        let change = self.edge * c.min_normal + self.square * c.thinness;
        // Both measures positive and their product finite (as
        // `Clusters::build` makes them, or zero; an infinite one would
        // make this ∞ ≥ ∞). As `f64::is_finite` on each, LLVM's bit tests
        // cost 35 instructions a cluster.
        let tm = c.thinness * c.min_normal;
        c.min_normal > 0.0 && tm < f64::MAX && lhs * tm >= change * slack
    }
}

/// The unit roundoff of `f32`.
const U: f64 = 1.0 / 16_777_216.0;

impl ClusterCull {
    /// The test for an object drawn with `m` (object → clip) on a
    /// `width × height` sample grid; `None` where it does not apply (an
    /// orthographic camera, a singular or non-finite matrix).
    #[must_use]
    pub fn new(m: &Mat4, width: u32, height: u32) -> Option<ClusterCull> {
        let rows = [0, 1, 2, 3].map(|r| m.row(r).as_dvec4());
        let [x, y, z, w] = rows;
        let q = DMat3::from_cols(x.truncate(), y.truncate(), w.truncate()).transpose();
        let det = q.determinant();
        if !det.is_finite() || det.abs() < 1e-12 {
            return None;
        }
        let eye = -(q.inverse() * DVec3::new(x.w, y.w, w.w));
        if !eye.is_finite() {
            return None;
        }
        let g = f64::from(GUARD);
        let planes = [z, w - z, w * g + x, w * g - x, w * g + y, w * g - y].map(|p| p.truncate().length());
        let half = (f64::from(width) / 2.0, f64::from(height) / 2.0);
        let (sx, sy) = (x.truncate() * half.0, y.truncate() * half.1);
        Some(ClusterCull {
            rows,
            planes,
            eye,
            k: -det.signum(),
            area: half.0 * half.1 * det.abs(),
            half,
            norms: (
                x.truncate().length(),
                y.truncate().length(),
                w.truncate().length(),
            ),
            steps: [sx + sy, sx - sy].map(|c| (c.length_squared(), c.dot(w.truncate()).abs())),
            fast: None,
        })
    }

    /// Whether every triangle of `c` is certainly culled, and every vertex
    /// inside the clip volume. `c` must bound its triangles as
    /// [`Clusters::build`](crate::mesh::cluster::Clusters::build) makes
    /// it ([`Cluster::consistent`] checks what can be checked).
    #[must_use]
    pub fn culls(&self, c: &Cluster) -> bool {
        // The bounds below hold for what `Clusters::build` makes; a
        // cluster built otherwise must keep the same invariants.
        debug_assert!(c.consistent(), "an inconsistent cluster: {c:?}");
        if c.thinness <= 0.0 {
            return false;
        }
        let Some(behind) = self.behind(c) else {
            return false;
        };
        let (centre, r) = (c.centre, c.radius);
        // The whole mesh's bounds first (one product and a compare, where
        // the sphere's own take ~240 instructions): they hold for every
        // cluster, and suffice for most of those culled.
        if let Some(f) = &self.fast
            && f.culls(c, behind)
        {
            return true;
        }
        let Some(s) = self.snap_bounds(centre, r, centre.abs() + DVec3::splat(r)) else {
            return false;
        };
        s.culls(c, behind)
    }

    /// A lower bound of `k·N̂ᵢ·(pᵢ − e)` over `c`'s triangles (N̂ᵢ the unit
    /// face normal, pᵢ a corner, e the eye), where it is positive: every
    /// triangle then faces away by at least that distance, before any
    /// snap. `None` where it is not (or the eye is inside the sphere).
    #[must_use]
    #[inline(always)]
    // `!(x > 0)` on purpose: a NaN anywhere must fail the test.
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    fn behind(&self, c: &Cluster) -> Option<f64> {
        let (centre, r) = (c.centre, c.radius);
        // The angles first (most clusters face the eye and leave here):
        // α (the axis to the centre's direction), θ (the cone). The least
        // `k·N̂ᵢ·(pᵢ − e)` over the triangles is at least `behind`: the
        // planes' least offset from the centre (`k·N̂ᵢ·(pᵢ − c)`), plus the
        // least `k·N̂·(c − e)` over the cone, `dist·cos(α + θ)`.
        let d = centre - self.eye;
        let along = self.k * c.axis.dot(d);
        if !(along > 0.0) {
            return None;
        }
        let dist2 = d.length_squared();
        if !(dist2 > r * r) {
            return None;
        }
        let dist = dist2.sqrt();
        // One division, not two (the divider is shared by every lane:
        // ~5 cycles each on this machine); the products round within 1e-15
        // of the quotients, far inside the 1e-7 below.
        let inv_dist = 1.0 / dist;
        let cos_a = along * inv_dist;
        // From the cross product, not √(1 − cos²), which cancels to 0
        // when α is tiny.
        let sin_a = (c.axis.cross(d).length() * inv_dist).min(1.0);
        let cos_t = c.cos_cone - 1e-9;
        let sin_t = (1.0 - cos_t * cos_t).max(0.0).sqrt();
        // Less an absolute 1e-7 for the rounding of the terms above, and
        // 1e-9 of the lengths for that of the offsets and the eye.
        let cos_at = cos_a * cos_t - sin_a * sin_t - 1e-7;
        let offset = if self.k > 0.0 { c.planes.0 } else { -c.planes.1 };
        let behind = offset + dist * cos_at - 1e-9 * (dist + r);
        (behind > 0.0).then_some(behind)
    }

    /// The snap's bounds over a sphere of centre `centre` and radius `r`
    /// (`reach` bounds `|p|` per axis over what it holds), for any cluster
    /// inside it; `None` where the sphere is not certainly inside the clip
    /// volume.
    #[must_use]
    #[inline(always)]
    // `!(x > 0)` on purpose: a NaN anywhere must fail the test.
    #[allow(clippy::neg_cmp_op_on_partial_ord)]
    fn snap_bounds(&self, centre: DVec3, r: f64, reach: DVec3) -> Option<SnapBounds> {
        // Inside the clip volume, with a margin for the vertex stage's
        // rounding: |row|·(|centre| + r) + |translation| bounds a row's
        // terms, and so that rounding.
        let at = centre.extend(1.0);
        let [tx, ty, tz, tw] = self.rows.map(|row| row.truncate().abs().dot(reach) + row.w.abs());
        let g = f64::from(GUARD);
        // Far from f32 overflow and underflow, where the vertex stage's
        // rounding is what the error terms below assume.
        if !(tx.max(ty).max(tz).max(tw) < 1e30) {
            return None;
        }
        let slack = 1e-5 * (g * tw + tx + ty + tz + tw);
        // The planes' values at the centre from the rows' (four dot
        // products, not nine; the two ways round differ by f64 roundings
        // of these terms, far inside the slack).
        let [xc, yc, zc, wc] = self.rows.map(|row| row.dot(at));
        let gw = g * wc;
        let values = [zc, wc - zc, gw + xc, gw - xc, gw + yc, gw - yc];
        if !self.planes.iter().zip(values).all(|(&n, v)| v - r * n > slack) {
            return None;
        }
        let nw = self.norms.2;
        let (w_min, w_max) = (wc - r * nw, wc + r * nw);
        if !(w_min > 1e-30) {
            return None;
        }
        // Screen edges per unit of object length (L1), and δ. (1/w_min
        // once: products, not five divisions, within 1e-15 of them.)
        let inv_w = 1.0 / w_min;
        let (edge, u_max, v_max) = self.screen_edge(xc, yc, r, inv_w);
        let (hw, hh) = self.half;
        let ew = 6.0 * U * tw;
        let err = |half: f64, t: f64, m: f64| {
            half * ((6.0 * U * t + m * ew) * inv_w + 2.0 * U * m) + 3.0 * U * half * (m + 1.0)
        };
        let delta = 1.0 / 512.0 + err(hw, tx, u_max).max(err(hh, ty, v_max));
        Some(SnapBounds {
            scale: self.area / (w_max * w_max * w_max),
            edge: 2.0 * delta * edge,
            square: 4.0 * delta * delta,
        })
    }

    /// The test with the mesh's [`Bound`] (its sphere holds every
    /// cluster's), for this frame: clusters it culls, [`Self::culls`]
    /// culls without their own bounds. A bound whose sphere is not
    /// certainly inside the clip volume adds nothing.
    #[must_use]
    pub fn with_bound(self, b: &Bound) -> ClusterCull {
        let fast = match b.radius > 0.0 {
            true => self.snap_bounds(b.centre, b.radius, b.reach),
            false => None,
        };
        ClusterCull { fast, ..self }
    }

    /// For a sphere of radius `r` whose centre has clip x and y `(xc, yc)`
    /// and whose least w is `1 / inv_w > 0`: a bound on the screen length (L1,
    /// in samples) of a step of unit object-space length between two of
    /// its points, and the bounds on `|x/w|` and `|y/w|` it rests on.
    ///
    /// A step `d` moves the screen's x by `A·d / w` with `A = W/2·(X −
    /// u·W)` (rows X and W, u = x/w and w at some point of the step: the
    /// mean value theorem), and y by `B·d / w`, `B = H/2·(Y − v·W)` at
    /// another point. `|A·d| + |B·d| = max |(A ± B)·d|`, and `A ± B = c −
    /// s·W` with `c = W/2·X ± H/2·Y` and `|s| ≤ S = W/2·u_max + H/2·v_max`,
    /// so `|A ± B|² ≤ |c|² + 2S·|c·W| + S²·|W|²`. For a camera's rows,
    /// perpendicular, that is `√(|c|² + S²|W|²)`: at the screen's centre
    /// √2 less than bounding x and y apart, `|a| + |b| + S|W|`.
    #[must_use]
    #[inline(always)]
    fn screen_edge(&self, xc: f64, yc: f64, r: f64, inv_w: f64) -> (f64, f64, f64) {
        let (nx, ny, nw) = self.norms;
        let u_max = (xc.abs() + r * nx) * inv_w;
        let v_max = (yc.abs() + r * ny) * inv_w;
        let (hw, hh) = self.half;
        let big_s = hw * u_max + hh * v_max;
        let step2 = |(c2, cw): (f64, f64)| c2 + big_s * (2.0 * cw + big_s * nw * nw);
        let edge = step2(self.steps[0]).max(step2(self.steps[1])).sqrt() * inv_w;
        (edge, u_max, v_max)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::cull::visible_fixed;
    use crate::mesh::Mesh;
    use crate::pipeline::vertex;
    use glam::Vec3;

    /// A tiny deterministic generator of floats in [0, 1).
    fn rng(mut s: u64) -> impl FnMut() -> f64 {
        move || {
            s = s
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (s >> 11) as f64 / (1u64 << 53) as f64
        }
    }

    /// The default camera at `eye`, looking at the origin, on a `w × h`
    /// grid: its object → clip matrix.
    fn looking_at_origin(eye: Vec3, (w, h): (u32, u32)) -> Mat4 {
        let cam = crate::scene::Camera {
            position: eye.into(),
            target: [0.0; 3],
            ..crate::scene::Camera::default()
        };
        crate::camera::view(&cam, w, h, 1.0).unwrap().view_proj
    }

    /// `p`'s exact sample coordinates under `m` on a `w × h` grid (f64).
    fn exact_screen(m: &Mat4, p: DVec3, (w, h): (u32, u32)) -> glam::DVec2 {
        let c = m.as_dmat4() * p.extend(1.0);
        glam::DVec2::new(
            (c.x / c.w + 1.0) * f64::from(w) / 2.0,
            (1.0 - c.y / c.w) * f64::from(h) / 2.0,
        )
    }

    /// The vertex stage's snapped positions and outcodes for `mesh` under
    /// `m` on a `w × h` grid.
    fn snapped(m: &Mat4, mesh: &Mesh, (w, h): (u32, u32)) -> (Vec<vertex::Snapped>, Vec<u8>) {
        let (mut s, mut codes, mut q) = (Vec::new(), Vec::new(), Vec::new());
        let mut xy = vertex::Lanes::default();
        vertex::transform(
            m,
            mesh.position_lanes(),
            (w as f32, h as f32),
            (&mut s, &mut codes),
            &mut q,
            &mut xy,
            None,
        );
        (s, codes)
    }

    /// A back-facing patch of `radius` at distance `z` straight ahead of
    /// an eye at the origin looking down −z (near plane 0.1).
    fn patch(z: f64, radius: f64) -> Cluster {
        Cluster {
            start: 0,
            end: 1,
            q_start: 0,
            q_end: 0,
            centre: DVec3::new(0.0, 0.0, -z),
            radius,
            axis: DVec3::NEG_Z,
            cos_cone: 1.0,
            // Flat, through the centre.
            planes: (0.0, 0.0),
            thinness: radius * 0.2,
            min_normal: radius * radius * 0.1,
        }
    }

    /// The test for an eye at the origin looking down −z (the default
    /// camera's field of view and near plane) on a 160×96 grid.
    fn looking_ahead() -> ClusterCull {
        let cam = crate::scene::Camera {
            position: [0.0; 3],
            target: [0.0, 0.0, -1.0],
            ..crate::scene::Camera::default()
        };
        let m = crate::camera::view(&cam, 160, 96, 1.0).unwrap().view_proj;
        ClusterCull::new(&m, 160, 96).unwrap()
    }

    /// A cluster whose plane offsets lie outside its own sphere is refused
    /// where debug assertions run (the test trusts the offsets: here they
    /// would let it cull a patch whose planes pass in front of the eye).
    #[test]
    #[cfg(debug_assertions)]
    #[should_panic(expected = "an inconsistent cluster")]
    fn an_inconsistent_cluster_is_refused_in_debug_builds() {
        let _ = looking_ahead().culls(&Cluster {
            planes: (1.0, 1.0),
            ..patch(2.0, 0.1)
        });
    }

    #[test]
    fn a_back_facing_patch_is_culled_only_inside_the_clip_volume() {
        let cc = looking_ahead();
        assert!(cc.culls(&patch(2.0, 0.1)));
        // Straddling the near plane, or beyond the far one: its vertices
        // may need clipping, so it is left to the per-triangle path.
        assert!(!cc.culls(&patch(0.12, 0.05)));
        assert!(!cc.culls(&patch(99.99, 0.05)));
        // Facing the eye, edge-on, or around it: never.
        assert!(!cc.culls(&Cluster {
            axis: DVec3::Z,
            ..patch(2.0, 0.1)
        }));
        assert!(!cc.culls(&Cluster {
            axis: DVec3::X,
            ..patch(2.0, 0.1)
        }));
        assert!(!cc.culls(&patch(0.05, 0.1)));
        // A sliver or a degenerate triangle in it: never.
        assert!(!cc.culls(&Cluster {
            thinness: 0.0,
            ..patch(2.0, 0.1)
        }));
        // Measures no mesh has: never either.
        for (thinness, min_normal) in [
            (f64::INFINITY, 1e-3),
            (0.02, f64::INFINITY),
            (f64::NAN, 1e-3),
            (0.02, -1e-3),
        ] {
            let c = Cluster {
                thinness,
                min_normal,
                ..patch(2.0, 0.1)
            };
            assert!(!cc.culls(&c), "{thinness} {min_normal}");
        }
        assert!(!cc.culls(&Cluster {
            min_normal: 1e-30,
            ..patch(2.0, 0.1)
        }));
    }

    #[test]
    fn nearly_edge_on_sub_sample_triangles_culled_whole_are_culled_one_by_one() {
        // The bound where it is tight: single triangles of 0.02 to 3
        // samples, slivers among them, turned from 0.001° to 20° past
        // edge-on, anywhere on a
        // grid; whenever the cluster test culls one, the per-triangle test
        // on the vertex stage's own snapped positions must cull it too.
        let mut r = rng(29);
        let (w, h) = (160u32, 96u32);
        let eye = Vec3::new(0.3, -0.2, 3.0);
        let m = looking_at_origin(eye, (w, h));
        let cc = ClusterCull::new(&m, w, h).unwrap();
        // And with a loose bound holding every triangle below (as a mesh's
        // would): what it culls, each triangle's own bounds cull.
        let loose = cc.with_bound(&Bound {
            centre: DVec3::ZERO,
            radius: 2.3,
            reach: DVec3::new(1.7, 1.2, 1.2),
        });
        assert!(loose.fast.is_some());
        let (mut culled, mut tight, mut by_bound) = (0, 0, 0);
        let n = if cfg!(debug_assertions) { 20_000 } else { 200_000 };
        for _ in 0..n {
            let centre = Vec3::new(
                r() as f32 * 3.0 - 1.5,
                r() as f32 * 2.0 - 1.0,
                r() as f32 * 2.0 - 1.0,
            );
            let view = (centre - eye).normalize();
            // A normal `beta` past perpendicular to the view, away from the eye.
            let side = view.any_orthonormal_vector();
            let beta = (10f64.powf(-3.0 + 4.3 * r()) as f32).to_radians();
            let normal = side * beta.cos() + view * beta.sin();
            let (u, v) = (normal.any_orthonormal_pair().0, normal.any_orthonormal_pair().1);
            let size = 10f32.powf(-3.2 + 2.3 * r() as f32);
            let spin = r() as f32 * std::f32::consts::TAU;
            let (a, b) = (u * spin.cos() + v * spin.sin(), v * spin.cos() - u * spin.sin());
            // Slivers down to a hundredth as wide as long: where the
            // change a snap can make is nearly all its edges' term.
            let thin = 10f32.powf(-2.0 * r() as f32);
            let mut p = [centre, centre + a * size, centre + (a * 0.3 + b * thin) * size];
            if (p[1] - p[0]).cross(p[2] - p[0]).dot(normal) < 0.0 {
                p.swap(1, 2);
            }
            let mesh = Mesh::new(p.to_vec(), Vec::new(), vec![[0, 1, 2]]);
            let cl = mesh.clusters().unwrap().list[0];
            let gone = cc.culls(&cl);
            if loose.culls(&cl) {
                assert!(gone, "{p:?}: culled by the loose bound alone");
                by_bound += 1;
            }
            if !gone {
                continue;
            }
            culled += 1;
            // Exact screen positions, each moved by ±1/512 in x and y every
            // way (the snap's worst cases; the area is multilinear in them,
            // so its extremes are at these corners): never front-facing.
            let exact = p.map(|p| exact_screen(&m, p.as_dvec3(), (w, h)));
            for k in 0..64u32 {
                let d = |i: u32| {
                    if k >> i & 1 == 1 {
                        1.0 / 512.0
                    } else {
                        -1.0 / 512.0
                    }
                };
                let q = [0u32, 1, 2].map(|v| exact[v as usize] + glam::DVec2::new(d(2 * v), d(2 * v + 1)));
                let (e1, e2) = (q[1] - q[0], q[2] - q[0]);
                assert!(
                    e1.x * e2.y - e1.y * e2.x >= 0.0,
                    "{p:?}: a snap could make it visible"
                );
            }
            let (s, codes) = snapped(&m, &mesh, (w, h));
            assert!(codes.iter().all(|&c| c == 0));
            let f = [s[0].fixed(), s[1].fixed(), s[2].fixed()];
            assert!(
                !visible_fixed(f[0], f[1], f[2]),
                "{p:?}: culled whole, drawn alone"
            );
            let area = crate::raster::exact::cross(f[1] - f[0], f[2] - f[0]);
            if area < 256 * 16 {
                tight += 1;
            }
        }
        // It culls, and some of what it culls is within a sixteenth of a
        // square sample of edge-on (its snapped cross product).
        assert!(culled > n / 20 && tight > 0, "{culled} culled, {tight} tight");
        assert!(by_bound > culled / 4, "{by_bound} of {culled} by the bound");
    }

    #[test]
    fn the_screen_area_formula_has_the_snapped_areas_sign() {
        // Random cameras and triangles: wherever the exact formula is far
        // from zero, the snapped area the cull test reads agrees with it.
        let mut r = rng(11);
        let (w, h) = (160u32, 96u32);
        let mut checked = 0;
        for _ in 0..2000 {
            let eye = Vec3::new(
                r() as f32 * 6.0 - 3.0,
                r() as f32 * 6.0 - 3.0,
                2.0 + r() as f32 * 4.0,
            );
            let m = looking_at_origin(eye, (w, h));
            let cc = ClusterCull::new(&m, w, h).unwrap();
            let p = [0; 3].map(|_| Vec3::new(r() as f32 - 0.5, r() as f32 - 0.5, r() as f32 - 0.5));
            let clip = p.map(|p| vertex::clip_of(&m, p));
            if clip.iter().any(|c| crate::clip::outcode(*c) != 0) {
                continue;
            }
            let n = (p[1] - p[0]).cross(p[2] - p[0]).as_dvec3();
            let along = (p[0].as_dvec3() - cc.eye).dot(n);
            let ws: f64 = clip.iter().map(|c| f64::from(c.w)).product();
            let snapped = p.map(|p| {
                let q = vertex::project(vertex::clip_of(&m, p), w as f32, h as f32);
                crate::raster::exact::snap(q.screen).unwrap()
            });
            // |cross| well above what snapping can change: the signs agree.
            if cc.area * along.abs() / ws > 1.0 {
                checked += 1;
                let culled = cc.k * along > 0.0;
                assert_eq!(
                    !visible_fixed(snapped[0], snapped[1], snapped[2]),
                    culled,
                    "{p:?} from {eye}"
                );
            }
        }
        assert!(checked > 500, "{checked}");
    }

    #[test]
    fn a_snap_moves_the_cross_product_by_at_most_delta_times_the_perimeter() {
        // The bound the cluster test rests on, and that it is tight: over
        // the 64 snaps of every corner by ±δ in x and y (the change is
        // multilinear in them, so its extremes are there), the largest
        // change of the cross product is within 4δ² of δ times the
        // perimeter in the L1 norm: a corner's move meets the opposite
        // edge turned a right angle, and the moves' own product is twice
        // a triangle's area inside a square of side 2δ.
        let mut r = rng(7);
        let d = 1.0 / 512.0;
        let cross = |q: [glam::DVec2; 3]| (q[1] - q[0]).perp_dot(q[2] - q[0]);
        let l1 = |v: glam::DVec2| v.x.abs() + v.y.abs();
        for _ in 0..2_000 {
            let p = [(); 3].map(|_| glam::DVec2::new(r() * 4.0, r() * 0.5) * 10f64.powf(-2.0 * r()));
            let perimeter = l1(p[1] - p[0]) + l1(p[2] - p[1]) + l1(p[0] - p[2]);
            let worst = (0..64u32)
                .map(|k| {
                    let s = |i: u32| if k >> i & 1 == 1 { d } else { -d };
                    let q = [0u32, 1, 2].map(|v| p[v as usize] + glam::DVec2::new(s(2 * v), s(2 * v + 1)));
                    (cross(q) - cross(p)).abs()
                })
                .fold(0.0, f64::max);
            let slack = 1e-12;
            assert!(worst <= d * perimeter + 4.0 * d * d + slack, "{p:?}");
            assert!(worst >= d * perimeter - 4.0 * d * d - slack, "{p:?}");
        }
    }

    #[test]
    fn a_step_inside_a_cluster_moves_on_the_screen_at_most_its_length_times_the_edge_bound() {
        // The link from object-space edges to the screen's: for random
        // cameras and models (a non-uniform scale makes the rows' gradients
        // skew, so that `c·W` is not 0) and random spheres in front of the
        // eye, every step between two points of the sphere moves at most
        // `edge` times its length in the screen's L1 norm (exact f64
        // projection); and the bound is reached to within a fifth, in the
        // worst direction at the screen's centre.
        let mut r = rng(5);
        let (w, h) = (160u32, 96u32);
        for _ in 0..400 {
            let eye = Vec3::new(
                r() as f32 * 6.0 - 3.0,
                r() as f32 * 4.0 - 2.0,
                2.0 + r() as f32 * 4.0,
            );
            let vp = looking_at_origin(eye, (w, h));
            let scale = Vec3::new(0.5 + r() as f32, 0.5 + r() as f32, 0.5 + r() as f32);
            let turn = glam::Quat::from_euler(glam::EulerRot::XYZ, r() as f32 * 3.0, r() as f32 * 3.0, 0.0);
            let m = vp * Mat4::from_scale_rotation_translation(scale, turn, Vec3::ZERO);
            let cc = ClusterCull::new(&m, w, h).unwrap();
            let screen = |p: DVec3| exact_screen(&m, p, (w, h));
            let centre = DVec3::new(r() - 0.5, r() - 0.5, r() - 0.5) * 0.6;
            let radius = 0.2 * r();
            let [xc, yc, _, wc] = cc.rows.map(|row| row.dot(centre.extend(1.0)));
            let w_min = wc - radius * cc.norms.2;
            if w_min < 0.5 {
                continue;
            }
            let (edge, _, _) = cc.screen_edge(xc, yc, radius, 1.0 / w_min);
            let inside = |r: &mut dyn FnMut() -> f64| loop {
                let v = DVec3::new(r() * 2.0 - 1.0, r() * 2.0 - 1.0, r() * 2.0 - 1.0);
                if v.length() <= 1.0 {
                    return centre + v * radius;
                }
            };
            for _ in 0..50 {
                let (p, q) = (inside(&mut r), inside(&mut r));
                let moved = screen(q) - screen(p);
                let bound = edge * (q - p).length();
                assert!(moved.x.abs() + moved.y.abs() <= bound * (1.0 + 1e-9), "{p} {q}");
            }
        }
        // Straight ahead of a camera, along `W/2·X ± H/2·Y`, a short step
        // at the centre: nearly the bound.
        let cc = looking_ahead();
        let (c, r0) = (DVec3::new(0.0, 0.0, -2.0), 1e-3);
        let [xc, yc, _, wc] = cc.rows.map(|row| row.dot(c.extend(1.0)));
        let (edge, _, _) = cc.screen_edge(xc, yc, r0, 1.0 / (wc - r0 * cc.norms.2));
        let ((hw, hh), md) = (cc.half, cc.rows);
        let (sx, sy) = (md[0].truncate() * hw, md[1].truncate() * hh);
        let d = (sx + sy).normalize() * r0;
        let at = |p: DVec3| {
            let [x, y, _, w] = md.map(|row| row.dot(p.extend(1.0)));
            glam::DVec2::new(hw * x / w, hh * y / w)
        };
        let moved = at(c + d) - at(c - d);
        let worst = (moved.x.abs() + moved.y.abs()) / (edge * 2.0 * r0);
        assert!(worst > 0.8 && worst <= 1.0, "{worst}");
    }

    /// A sphere's, a torus's and a bumpy sheet's clusters: planes off
    /// their centres outward (every offset of the sphere positive), both
    /// ways (the torus's inner half is saddle-shaped), and varied from
    /// triangle to triangle (the sheet's ridges and valleys, slopes up to
    /// ~14°).
    fn curved_meshes() -> [Mesh; 3] {
        let n = 24;
        let mut bump = rng(3);
        let sheet: Vec<Vec3> = (0..=n * n + 2 * n)
            .map(|k| {
                let (i, j) = (k / (n + 1), k % (n + 1));
                let at = |v: usize| v as f32 / n as f32 * 2.0 - 1.0;
                Vec3::new(at(j), at(i), 0.02 * bump() as f32)
            })
            .collect();
        let quads = (0..n * n).map(|k| (k / n * (n + 1) + k % n) as u32);
        let tris = quads
            .flat_map(|a| {
                [
                    [a, a + 1, a + n as u32 + 2],
                    [a, a + n as u32 + 2, a + n as u32 + 1],
                ]
            })
            .collect();
        [
            crate::mesh::builtin::sphere(64, 32).unwrap(),
            crate::mesh::builtin::torus(64, 32).unwrap(),
            Mesh::new(sheet, Vec::new(), tris),
        ]
    }

    /// `behind`, the angle test's bound, against its exact value: the least
    /// `k·N̂ᵢ·(pᵢ − e)` over a cluster's triangles in f64, from the mesh's
    /// own positions. From random eyes — near (a cluster's sphere almost
    /// reached) and far, under skewed and mirrored models — it is never
    /// above, and it comes within 1% of it (the search reaches the tight
    /// cases). The end-to-end tests check the snapped triangles only; a
    /// review's direct check of this link found the `k = −1` branch of
    /// the offsets untested by them. Either branch swapped, or the cone
    /// widened by 1e-3, fails this. `CELLRAST_CASES` views (default 200).
    #[test]
    fn behind_never_exceeds_the_least_distance_of_a_clusters_planes_from_the_eye() {
        let views: usize = std::env::var("CELLRAST_CASES")
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(200);
        let mut r = rng(29);
        let meshes = curved_meshes();
        let (w, h) = (160u32, 96u32);
        let (mut checked, mut tight, mut signs) = (0u64, 0u64, [0u64; 2]);
        for _ in 0..views {
            let dir = Vec3::new(r() as f32 - 0.5, r() as f32 - 0.5, r() as f32 - 0.5).normalize_or(Vec3::Z);
            // From just outside the meshes (radius 1) to far away.
            let vp = looking_at_origin(dir * (1.05 + 6.0 * (r() * r()) as f32), (w, h));
            let turn = glam::Quat::from_euler(glam::EulerRot::YXZ, r() as f32 * 6.3, r() as f32 * 6.3, 0.0);
            // Per-axis scale from 1/3 to 3 (skewed normals), half mirrored.
            let mut scale = Vec3::new(r() as f32, r() as f32, r() as f32).map(|s| 3f32.powf(2.0 * s - 1.0));
            if r() < 0.5 {
                scale.x = -scale.x;
            }
            let m = vp * Mat4::from_quat(turn) * Mat4::from_scale(scale);
            let cc = ClusterCull::new(&m, w, h).unwrap();
            for mesh in &meshes {
                let cl = mesh.clusters().unwrap();
                for c in cl.list.iter().filter(|c| c.thinness > 0.0) {
                    let Some(behind) = cc.behind(c) else {
                        continue;
                    };
                    let exact = mesh.triangles()[c.start as usize..c.end as usize]
                        .iter()
                        .map(|t| {
                            let p = t.map(|v| mesh.positions()[v as usize].as_dvec3());
                            let n = (p[1] - p[0]).cross(p[2] - p[0]).normalize();
                            cc.k * n.dot(p[0] - cc.eye)
                        })
                        .fold(f64::INFINITY, f64::min);
                    assert!(behind <= exact, "{behind} > {exact}: {c:?}, eye {}", cc.eye);
                    checked += 1;
                    tight += u64::from(behind > 0.99 * exact);
                    signs[usize::from(cc.k > 0.0)] += 1;
                }
            }
        }
        assert!(checked > 2_000 && tight > 20, "{checked} {tight}");
        assert!(signs[0] > 100 && signs[1] > 100, "{signs:?}");
    }

    #[test]
    fn clusters_culled_whole_of_curved_meshes_hold_only_triangles_culled_one_by_one() {
        // Whole meshes, whose clusters' planes lie off their centres: a
        // sphere's outward (every offset positive), a torus's both ways
        // (its inner half is saddle-shaped). From random eyes and turns,
        // every triangle of a cluster culled whole is culled by the
        // per-triangle test on the vertex stage's own snapped positions;
        // and the test culls clusters that reach within a degree of the
        // silhouette (the cone's edge past edge-on by less than that). With
        // the mesh's bound (`with_bound`), every decision is the same.
        let mut r = rng(17);
        let (w, h) = (160u32, 96u32);
        let meshes = curved_meshes();
        let (mut culled, mut close, mut with_bound) = (0, 0, 0);
        // Half the models mirrored, so that det Q takes both signs: the
        // planes' least offset counts for k = 1, minus their greatest for
        // k = −1 (the sheet's varied offsets catch either one swapped; the
        // review of this test).
        let mut signs = [0; 2];
        for _ in 0..120 {
            let dir = Vec3::new(r() as f32 - 0.5, r() as f32 - 0.5, r() as f32 - 0.5).normalize_or(Vec3::Z);
            let vp = looking_at_origin(dir * (2.2 + 2.0 * r() as f32), (w, h));
            let turn = glam::Quat::from_euler(glam::EulerRot::YXZ, r() as f32 * 6.3, r() as f32 * 6.3, 0.0);
            let mirror = if r() < 0.5 {
                Vec3::new(-1.0, 1.0, 1.0)
            } else {
                Vec3::ONE
            };
            let m = vp * Mat4::from_quat(turn) * Mat4::from_scale(mirror);
            let cc = ClusterCull::new(&m, w, h).unwrap();
            signs[usize::from(cc.k > 0.0)] += 1;
            for mesh in &meshes {
                let (s, codes) = snapped(&m, mesh, (w, h));
                let cl = mesh.clusters().unwrap();
                // The mesh's bound decides as each cluster's own would.
                let fast = cc.with_bound(&cl.bound);
                with_bound += usize::from(fast.fast.is_some());
                for c in &cl.list {
                    let gone = cc.culls(c);
                    assert_eq!(fast.culls(c), gone, "{c:?}");
                    if !gone {
                        continue;
                    }
                    culled += 1;
                    for &t in &mesh.triangles()[c.start as usize..c.end as usize] {
                        assert!(t.iter().all(|&v| codes[v as usize] == 0));
                        let f = t.map(|v| s[v as usize].fixed());
                        assert!(!visible_fixed(f[0], f[1], f[2]), "{t:?} of {c:?}");
                    }
                    // How far the cone's nearest normal is past edge-on.
                    let d = (c.centre - cc.eye).normalize();
                    let past = (cc.k * c.axis.dot(d)).acos() + c.cos_cone.acos();
                    if past > std::f64::consts::FRAC_PI_2 - 1f64.to_radians() {
                        close += 1;
                    }
                }
            }
        }
        assert!(culled > 2_000 && close > 20, "{culled} culled, {close} close");
        assert!(
            with_bound > 200 && signs[0] > 30 && signs[1] > 30,
            "{with_bound} {signs:?}"
        );
    }

    /// A triangle of corners `uv` (in units, on two axes of its plane), 2
    /// units straight ahead of an eye at the origin looking down −z, its
    /// normal turned `beta` degrees past edge-on, away from the eye.
    fn turned(uv: [(f32, f32); 3], beta: f32) -> Cluster {
        let beta = beta.to_radians();
        let normal = Vec3::new(beta.cos(), 0.0, -beta.sin());
        let (a, c) = (Vec3::Y, Vec3::new(0.0, 0.0, -2.0));
        let b = normal.cross(a).normalize();
        let mut p = uv.map(|(u, v)| c + a * u + b * v);
        if (p[1] - p[0]).cross(p[2] - p[0]).dot(normal) < 0.0 {
            p.swap(1, 2);
        }
        Mesh::new(p.to_vec(), Vec::new(), vec![[0, 1, 2]])
            .clusters()
            .unwrap()
            .list[0]
    }

    /// The first angle past edge-on, in tenths of a degree up to 30°, at
    /// which `cc` culls the triangle `uv` whole.
    fn first_culled(cc: &ClusterCull, uv: [(f32, f32); 3]) -> Option<u32> {
        (1..300).find(|&k| cc.culls(&turned(uv, k as f32 / 10.0)))
    }

    #[test]
    fn slivers_are_culled_whole_eight_degrees_past_edge_on_from_any_corner() {
        // One sample long and a thirtieth wide at 160×96 (a UV sphere's
        // triangles near its poles are such): nearly all the change a snap
        // can make to its area is the term of its edges' lengths. With the
        // two terms of the change each given half the margin, and the edges
        // taken from the first corner, the apex of an isosceles sliver, it
        // was culled only from 21.8° past edge-on (a right-angled one from
        // there too); with both terms together and the perimeter (or the
        // two shortest edges), from 10.9°, whichever corner comes first;
        // with the screen's x and y steps bounded together (`screen_edge`,
        // √2 less at the screen's centre than each bounded alone), from
        // 7.7°; with the planes' offsets for the sphere's angular radius,
        // from 7.3°.
        let cc = looking_ahead();
        let (len, wid) = (0.024, 0.0008);
        let right = [(0.0, 0.0), (len, 0.0), (0.0, wid)];
        let apex = [(0.0, 0.0), (len, -wid / 2.0), (len, wid / 2.0)];
        let first = first_culled(&cc, right).expect("culled by 30°");
        assert!((70..=85).contains(&first), "{first}");
        for uv in [right, apex] {
            for k in 0..3 {
                let rotated = [uv[k], uv[(k + 1) % 3], uv[(k + 2) % 3]];
                let at = first_culled(&cc, rotated).expect("culled by 30°");
                assert!(at.abs_diff(first) <= 2, "{rotated:?}: {at} against {first}");
            }
        }
        // Still a bound: near edge-on, a snap could turn it.
        assert!(!cc.culls(&turned(right, 1.0)));
    }
}
