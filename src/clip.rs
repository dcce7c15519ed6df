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
//! The polygon is clipped in `f64`, its `f32` corners widened exactly and
//! the result rounded once. In `f32` a triangle 10¹⁰ across lost the
//! guard band's `32·w` against its coordinates (`32·6 − 2.4·10¹⁰` rounds
//! to `−2.4·10¹⁰`), so its cuts landed at the centre of the screen and
//! half of it went missing; in `f64` they land on the planes. Each
//! original corner is still inside or outside exactly as its `f32`
//! [`outcode`] says: a distance's sign is that of the exact difference in
//! both widths (rounding is monotonic), so a vertex the vertex stage
//! snapped as inside is never cut off here, and the mesh stays watertight
//! across clipped and unclipped triangles.
//!
//! Cost: an outcode per vertex (the vertex stage tests all six planes for
//! four vertices at once and calls [`outcode`] only for those outside); the polygon clip only for
//! the rare triangles that cross a plane, in `f64` (a few dozen operations
//! per cut).

use glam::{DVec3, DVec4, Vec3, Vec4};

/// The guard band in NDC units: vertices within `±G` are never cut.
/// [`project`](crate::pipeline::vertex::project) maps NDC x to
/// `(x + 1)·½·width`, so at the largest grid (2^15 samples) the band
/// reaches `33·½·2^15` = 540,672 samples (about 2^19) on one side and
/// −507,904 on the other, inside the exact rasterizer's ±2^21.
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

/// A [`ClipVertex`] widened to `f64` while it is clipped.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Wide {
    clip: DVec4,
    world: DVec3,
    normal: DVec3,
    color: DVec3,
}

impl Wide {
    fn from(v: &ClipVertex) -> Wide {
        Wide {
            clip: v.clip.as_dvec4(),
            world: v.world.as_dvec3(),
            normal: v.normal.as_dvec3(),
            color: v.color.as_dvec3(),
        }
    }

    fn narrow(&self) -> ClipVertex {
        ClipVertex {
            clip: self.clip.as_vec4(),
            world: self.world.as_vec3(),
            normal: self.normal.as_vec3(),
            color: self.color.as_vec3(),
        }
    }

    fn lerp(&self, o: &Wide, t: f64) -> Wide {
        Wide {
            clip: self.clip + (o.clip - self.clip) * t,
            world: self.world + (o.world - self.world) * t,
            normal: self.normal + (o.normal - self.normal) * t,
            color: self.color + (o.color - self.color) * t,
        }
    }
}

/// The clipper's working polygons, kept between triangles so that
/// clipping allocates only while they grow.
#[derive(Clone, Debug, Default)]
pub struct Scratch {
    a: Vec<Wide>,
    b: Vec<Wide>,
}

/// Signed distances to the six planes (≥ 0 inside). Depth is kept in
/// `0 ≤ z ≤ w` (z/w in [0, 1] after the divide, as in Direct3D and Vulkan;
/// OpenGL uses `−w ≤ z ≤ w`), x and y in the guard band `|x|, |y| ≤ G·w`.
#[inline]
fn distances(c: Vec4) -> [f32; 6] {
    let g = GUARD * c.w;
    [c.z, c.w - c.z, g + c.x, g - c.x, g + c.y, g - c.y]
}

/// [`distances`] in `f64`: of an `f32` point, the same signs. `32·w` is
/// exact in `f64`, and in `f32` too unless |w| > `f32::MAX`/32, where it
/// is ±∞ there — but then |x|, |y| ≤ `f32::MAX` < 32·|w| and both widths
/// agree (inside for w > 0, outside for w < 0); otherwise each distance is
/// the rounding of the same exact difference, and rounding keeps a sign
/// (a non-zero difference never rounds to zero, nor overflows to the
/// other side).
#[inline]
fn distances_wide(c: DVec4) -> [f64; 6] {
    let g = f64::from(GUARD) * c.w;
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
pub fn clip_triangle(tri: &[ClipVertex; 3], out: &mut Vec<ClipVertex>, scratch: &mut Scratch) -> bool {
    out.clear();
    if tri.iter().any(|v| !v.clip.is_finite()) {
        return false;
    }
    let Scratch { a: poly, b: next } = scratch;
    poly.clear();
    poly.extend(tri.iter().map(Wide::from));
    for plane in 0..6 {
        next.clear();
        let n = poly.len();
        for i in 0..n {
            let (a, b) = (&poly[i], &poly[(i + 1) % n]);
            let (da, db) = (distances_wide(a.clip)[plane], distances_wide(b.clip)[plane]);
            if da >= 0.0 {
                next.push(*a);
            }
            if (da >= 0.0) != (db >= 0.0) {
                // A distance is linear along the edge, so it is zero at
                // t = di / (di − dout) of the way from the inside vertex
                // (di ≥ 0) to the outside one (dout < 0). From the inside
                // vertex, so shared edges cut identically.
                let (inside, outside, di, dout) = if da >= 0.0 { (a, b, da, db) } else { (b, a, db, da) };
                next.push(inside.lerp(outside, di / (di - dout)));
            }
        }
        std::mem::swap(poly, next);
        if poly.len() < 3 {
            return false;
        }
    }
    out.extend(poly.iter().map(Wide::narrow));
    true
}

/// Clip a segment to the near/far planes and guard band, for outlines.
#[must_use]
pub fn clip_segment(a: Vec4, b: Vec4) -> Option<(Vec4, Vec4)> {
    if !(a.is_finite() && b.is_finite()) {
        return None;
    }
    let (mut a, mut b) = (a.as_dvec4(), b.as_dvec4());
    for plane in 0..6 {
        let (da, db) = (distances_wide(a)[plane], distances_wide(b)[plane]);
        match (da >= 0.0, db >= 0.0) {
            (true, true) => {}
            (false, false) => return None,
            (true, false) => b = a + (b - a) * (da / (da - db)),
            (false, true) => a = b + (a - b) * (db / (db - da)),
        }
    }
    Some((a.as_vec4(), b.as_vec4()))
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
        let (mut out, mut s) = (Vec::new(), Scratch::default());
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
        let (mut out, mut s) = (Vec::new(), Scratch::default());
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
        let (mut o1, mut o2, mut s) = (Vec::new(), Vec::new(), Scratch::default());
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
