//! Homogeneous clipping: near and far planes and a guard band.
//!
//! Input: triangles of [`ClipVertex`] in clip space. Output: a convex
//! polygon (up to 9 vertices) inside `0 ≤ z ≤ w` and `|x|, |y| ≤ G·w`,
//! fanned into triangles by the caller. Clipping happens before the divide
//! by `w`, so nothing behind the eye is ever divided; the guard band keeps
//! screen coordinates within the fixed-point rasterizer's proven range
//! while triangles that merely overhang the screen are not cut (the
//! rasterizer clips those to the grid for free).
//!
//! Intersections are always interpolated from the inside vertex towards the
//! outside one, so the two triangles that share an edge produce
//! bit-identical new vertices: clipping keeps a mesh watertight.
//!
//! Cost: an outcode per vertex (the vertex stage tests all six planes for
//! four vertices at once and calls [`outcode`] only for those outside); the polygon clip only for
//! the rare triangles that cross a plane.

use glam::{Vec3, Vec4};

/// The guard band in NDC units: vertices within `±G` are never cut. At the
/// largest grid (2^15 samples) this is ±2^20 samples, inside the exact
/// rasterizer's ±2^21.
pub const GUARD: f32 = 32.0;

/// A vertex with the attributes that are interpolated through clipping.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClipVertex {
    /// Clip-space position.
    pub clip: Vec4,
    /// World position.
    pub world: Vec3,
    /// Normal (unit, or zero).
    pub normal: Vec3,
    /// Vertex colour (Gouraud).
    pub color: Vec3,
}

impl ClipVertex {
    fn lerp(&self, o: &ClipVertex, t: f32) -> ClipVertex {
        ClipVertex {
            clip: self.clip + (o.clip - self.clip) * t,
            world: self.world + (o.world - self.world) * t,
            normal: self.normal + (o.normal - self.normal) * t,
            color: self.color + (o.color - self.color) * t,
        }
    }
}

/// Signed distances to the six planes (≥ 0 inside).
#[inline]
fn distances(c: Vec4) -> [f32; 6] {
    let g = GUARD * c.w;
    [c.z, c.w - c.z, g + c.x, g - c.x, g + c.y, g - c.y]
}

/// One bit per plane the point is outside of. A NaN distance (from a NaN
/// coordinate, or inf − inf) counts as outside; a NaN point is outside
/// every plane.
#[must_use]
#[inline]
pub fn outcode(c: Vec4) -> u8 {
    // The six distances as two SIMD compares, `!(d >= 0)`.
    let d = distances(c);
    let a = Vec4::new(d[0], d[1], d[2], d[3]);
    let b = Vec4::new(d[4], d[5], 0.0, 0.0);
    let inside = a.cmpge(Vec4::ZERO).bitmask() | (b.cmpge(Vec4::ZERO).bitmask() << 4);
    (!inside & 0x3f) as u8
}

/// Clip a triangle to all six planes into `out` (cleared first). Returns
/// false when nothing remains.
pub fn clip_triangle(
    tri: &[ClipVertex; 3],
    out: &mut Vec<ClipVertex>,
    scratch: &mut Vec<ClipVertex>,
) -> bool {
    out.clear();
    out.extend_from_slice(tri);
    if tri.iter().any(|v| !v.clip.is_finite()) {
        out.clear();
        return false;
    }
    for plane in 0..6 {
        scratch.clear();
        let n = out.len();
        for i in 0..n {
            let (a, b) = (&out[i], &out[(i + 1) % n]);
            let (da, db) = (distances(a.clip)[plane], distances(b.clip)[plane]);
            if da >= 0.0 {
                scratch.push(*a);
            }
            if (da >= 0.0) != (db >= 0.0) {
                // From the inside vertex, so shared edges cut identically.
                let (inside, outside, di, dout) = if da >= 0.0 { (a, b, da, db) } else { (b, a, db, da) };
                scratch.push(inside.lerp(outside, di / (di - dout)));
            }
        }
        std::mem::swap(out, scratch);
        if out.len() < 3 {
            out.clear();
            return false;
        }
    }
    true
}

/// Clip a segment to the near/far planes and guard band, for outlines.
#[must_use]
pub fn clip_segment(mut a: Vec4, mut b: Vec4) -> Option<(Vec4, Vec4)> {
    if !(a.is_finite() && b.is_finite()) {
        return None;
    }
    for plane in 0..6 {
        let (da, db) = (distances(a)[plane], distances(b)[plane]);
        match (da >= 0.0, db >= 0.0) {
            (true, true) => {}
            (false, false) => return None,
            (true, false) => b = a + (b - a) * (da / (da - db)),
            (false, true) => a = b + (a - b) * (db / (db - da)),
        }
    }
    Some((a, b))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn v(x: f32, y: f32, z: f32, w: f32) -> ClipVertex {
        ClipVertex {
            clip: Vec4::new(x, y, z, w),
            world: Vec3::ZERO,
            normal: Vec3::ZERO,
            color: Vec3::ZERO,
        }
    }

    #[test]
    fn a_triangle_straddling_the_near_plane_loses_its_back() {
        let tri = [
            v(0.0, 0.0, 0.5, 1.0),
            v(1.0, 0.0, 0.5, 1.0),
            v(0.0, 0.0, -0.5, 1.0),
        ];
        let (mut out, mut s) = (Vec::new(), Vec::new());
        assert!(clip_triangle(&tri, &mut out, &mut s));
        assert_eq!(out.len(), 4);
        assert!(out.iter().all(|p| p.clip.z >= 0.0 && p.clip.w > 0.0));
    }

    #[test]
    fn behind_the_eye_is_gone_and_nan_is_gone() {
        let tri = [
            v(0.0, 0.0, -1.0, -1.0),
            v(1.0, 0.0, -1.0, -1.0),
            v(0.0, 1.0, -1.0, -1.0),
        ];
        let (mut out, mut s) = (Vec::new(), Vec::new());
        assert!(!clip_triangle(&tri, &mut out, &mut s));
        let tri = [
            v(f32::NAN, 0.0, 0.5, 1.0),
            v(1.0, 0.0, 0.5, 1.0),
            v(0.0, 1.0, 0.5, 1.0),
        ];
        assert!(!clip_triangle(&tri, &mut out, &mut s));
        assert_eq!(outcode(Vec4::NAN), 0x3f);
    }

    #[test]
    fn shared_edges_are_cut_identically() {
        let (a, b) = (v(0.3, 0.1, 0.7, 1.0), v(-0.2, 0.4, -0.9, 1.0));
        let (c, d) = (v(0.9, -0.5, 0.2, 1.0), v(-0.7, -0.6, 0.3, 1.0));
        let (mut o1, mut o2, mut s) = (Vec::new(), Vec::new(), Vec::new());
        clip_triangle(&[a, b, c], &mut o1, &mut s);
        clip_triangle(&[b, a, d], &mut o2, &mut s);
        let cut = |o: &[ClipVertex]| o.iter().find(|p| p.clip.z == 0.0).map(|p| p.clip.to_array());
        assert_eq!(cut(&o1), cut(&o2));
        assert!(cut(&o1).is_some());
    }

    #[test]
    fn the_outcode_has_one_bit_per_negative_distance() {
        let vals = [
            0.0,
            -0.0,
            1.0,
            -1.0,
            0.5,
            31.9,
            32.0,
            40.0,
            -40.0,
            1e30,
            f32::NAN,
            f32::INFINITY,
        ];
        let mut n = 0;
        for &x in &vals {
            for &y in &vals {
                for &z in &vals {
                    for &w in &vals {
                        let c = Vec4::new(x, y, z, w);
                        let want = distances(c)
                            .iter()
                            .enumerate()
                            .fold(0u8, |m, (k, d)| if *d >= 0.0 { m } else { m | 1 << k });
                        assert_eq!(outcode(c), want, "{c:?}");
                        n += 1;
                    }
                }
            }
        }
        assert_eq!(n, vals.len().pow(4));
    }
}
