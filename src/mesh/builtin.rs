//! The built-in meshes: the report's cube, a UV sphere, a torus.
//!
//! Input: segment counts. Output: a [`Mesh`], counter-clockwise from
//! outside. Sphere and torus carry analytic unit normals (the limit of
//! averaging adjacent face normals, and without a crease at the seam, whose
//! vertices are duplicated); the cube is hard-edged and is shaded with its
//! face normals. Cost: O(segments), once per scene load.

use glam::Vec3;

use super::{MAX_TRIANGLES, Mesh};
use crate::error::Error;

/// The report's corner names, in index order.
pub const CUBE_CORNER_NAMES: [char; 8] = ['A', 'B', 'C', 'D', 'E', 'F', 'G', 'H'];

/// The classic cube: corners (±1, ±1, ±1), A..H = back-bottom-left,
/// back-bottom-right, back-top-left, back-top-right, then z = +1 for E..H.
/// Twelve triangles, two per face, wound outward.
#[must_use]
pub fn cube() -> Mesh {
    let positions = vec![
        Vec3::new(-1.0, -1.0, -1.0), // A
        Vec3::new(1.0, -1.0, -1.0),  // B
        Vec3::new(-1.0, 1.0, -1.0),  // C
        Vec3::new(1.0, 1.0, -1.0),   // D
        Vec3::new(-1.0, -1.0, 1.0),  // E
        Vec3::new(1.0, -1.0, 1.0),   // F
        Vec3::new(-1.0, 1.0, 1.0),   // G
        Vec3::new(1.0, 1.0, 1.0),    // H
    ];
    const A: u32 = 0;
    const B: u32 = 1;
    const C: u32 = 2;
    const D: u32 = 3;
    const E: u32 = 4;
    const F: u32 = 5;
    const G: u32 = 6;
    const H: u32 = 7;
    let triangles = vec![
        [E, F, H], // front, z = +1
        [E, H, G],
        [A, C, D], // back, z = −1
        [A, D, B],
        [B, D, H], // right, x = +1
        [B, H, F],
        [A, E, G], // left, x = −1
        [A, G, C],
        [C, G, H], // top, y = +1
        [C, H, D],
        [A, B, F], // bottom, y = −1
        [A, F, E],
    ];
    Mesh {
        convex: true,
        ..Mesh::new(positions, vec![Vec3::ZERO; CUBE_CORNER_NAMES.len()], triangles)
    }
}

/// Check that a sphere (`torus == false`) or torus of `a × b` segments can
/// be built: enough segments for a closed surface, few enough to fit.
pub fn check(torus: bool, a: u32, b: u32) -> Result<(), Error> {
    let tris = triangles(torus, a, b);
    match torus {
        true => check_segments("torus", a, b, (3, 3), tris),
        false => check_segments("sphere", a, b, (3, 2), tris),
    }
}

/// The triangles of a torus (`2·a·b`) or a sphere (`2·a·(b − 1)`) of
/// `a × b` segments, saturating.
#[must_use]
pub fn triangles(torus: bool, a: u32, b: u32) -> u64 {
    let rings = if torus { b } else { b.max(1) - 1 };
    2u64.saturating_mul(u64::from(a)).saturating_mul(u64::from(rings))
}

fn check_segments(what: &str, a: u32, b: u32, min: (u32, u32), triangles: u64) -> Result<(), Error> {
    if a < min.0 || b < min.1 {
        return Err(Error::invalid(
            "mesh",
            format!("{what} needs at least {}x{} segments, got {a}x{b}", min.0, min.1),
        ));
    }
    if triangles > MAX_TRIANGLES as u64 {
        return Err(Error::invalid(
            "mesh",
            format!("{what}:{a}x{b} would have {triangles} triangles; the limit is {MAX_TRIANGLES}"),
        ));
    }
    Ok(())
}

/// A UV sphere of radius 1 around the y axis: `slices` around, `stacks`
/// from pole to pole; the seam's vertices are duplicated and the pole
/// triangles that would be degenerate are left out, so it has
/// `2·slices·(stacks − 1)` triangles.
pub fn sphere(slices: u32, stacks: u32) -> Result<Mesh, Error> {
    check(false, slices, stacks)?;
    let tris = triangles(false, slices, stacks);
    let (s, t) = (slices as usize, stacks as usize);
    let mut positions = Vec::with_capacity((s + 1) * (t + 1));
    for i in 0..=t {
        let theta = std::f32::consts::PI * i as f32 / t as f32;
        for j in 0..=s {
            // The seam's duplicates (j = s) take j = 0's angle, so that
            // they are the same points bit for bit: TAU's sine in f32 is
            // 1.7e-7, not 0, and the seam's triangles would then share an
            // edge only nearly, which the exact rasterizer can count twice.
            let phi = std::f32::consts::TAU * (j % s) as f32 / s as f32;
            let p = if i == 0 || i == t {
                Vec3::new(0.0, theta.cos().signum(), 0.0)
            } else {
                Vec3::new(theta.sin() * phi.cos(), theta.cos(), theta.sin() * phi.sin())
            };
            positions.push(p);
        }
    }
    let at = |i: usize, j: usize| (i * (s + 1) + j) as u32;
    let mut triangles = Vec::with_capacity(tris as usize);
    for (i, j) in blocks(t, s) {
        let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
        if i != t - 1 {
            triangles.push([a, c, b]);
        }
        if i != 0 {
            triangles.push([a, d, c]);
        }
    }
    Ok(Mesh {
        smooth: true,
        convex: true,
        ..Mesh::new(positions.clone(), positions, triangles)
    })
}

/// Torus major radius.
pub const TORUS_MAJOR: f32 = 0.7;
/// Torus minor (tube) radius.
pub const TORUS_MINOR: f32 = 0.3;

/// A torus around the z axis (so the default camera looks through its
/// hole): `major` segments around the ring, `minor` around the tube,
/// `2·major·minor` triangles.
pub fn torus(major: u32, minor: u32) -> Result<Mesh, Error> {
    check(true, major, minor)?;
    let tris = triangles(true, major, minor);
    let (m, n) = (major as usize, minor as usize);
    let mut positions = Vec::with_capacity((m + 1) * (n + 1));
    let mut normals = Vec::with_capacity((m + 1) * (n + 1));
    for i in 0..=m {
        // Both seams' duplicates take index 0's angle (as the sphere's).
        let u = std::f32::consts::TAU * (i % m) as f32 / m as f32;
        for j in 0..=n {
            let v = std::f32::consts::TAU * (j % n) as f32 / n as f32;
            let normal = Vec3::new(v.cos() * u.cos(), v.cos() * u.sin(), v.sin());
            let centre = Vec3::new(u.cos(), u.sin(), 0.0) * TORUS_MAJOR;
            positions.push(centre + normal * TORUS_MINOR);
            normals.push(normal);
        }
    }
    let at = |i: usize, j: usize| (i * (n + 1) + j) as u32;
    let mut triangles = Vec::with_capacity(tris as usize);
    for (i, j) in blocks(m, n) {
        let (a, b, c, d) = (at(i, j), at(i + 1, j), at(i + 1, j + 1), at(i, j + 1));
        triangles.push([a, b, c]);
        triangles.push([a, c, d]);
    }
    Ok(Mesh {
        smooth: true,
        ..Mesh::new(positions, normals, triangles)
    })
}

/// The quads `(i, j)` of a `rows × cols` grid in blocks of 4 × 4, row by
/// row within a block: each block's 32 triangles are neighbours with
/// normals within about 10° of each other on the default meshes, one
/// cluster (`mesh::cluster`) that can be culled whole (measured against
/// 4 × 8 blocks, 2% more instructions on the torus at 160×96, and 2 × 4,
/// 1.4% more). The exact
/// rasterizer draws the same picture in any order (a closed mesh covers
/// each sample once per layer); the scanline one, which writes shared
/// edges twice, may colour a few edge samples from the other triangle.
fn blocks(rows: usize, cols: usize) -> impl Iterator<Item = (usize, usize)> {
    const ROWS: usize = 4;
    const COLS: usize = 4;
    (0..rows).step_by(ROWS).flat_map(move |bi| {
        (0..cols).step_by(COLS).flat_map(move |bj| {
            (bi..(bi + ROWS).min(rows)).flat_map(move |i| (bj..(bj + COLS).min(cols)).map(move |j| (i, j)))
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Every face normal points away from `centre_of(p)`.
    fn outward(m: &Mesh, centre_of: impl Fn(Vec3) -> Vec3) {
        for &t in &m.triangles {
            let n = m.face_normal(t);
            assert!(n.length() > 0.0, "degenerate triangle {t:?}");
            let c = t.map(|i| m.positions[i as usize]).iter().sum::<Vec3>() / 3.0;
            assert!(n.dot(c - centre_of(c)) > 0.0, "triangle {t:?} is wound inward");
        }
    }

    #[test]
    fn cube_is_the_reports_twelve_outward_triangles() {
        let m = cube();
        assert_eq!(m.triangles.len(), 12);
        assert_eq!(m.positions[0], Vec3::new(-1.0, -1.0, -1.0));
        assert_eq!(m.positions[7], Vec3::ONE);
        outward(&m, |_| Vec3::ZERO);
        // Each face normal is an axis, and each axis is used twice.
        let mut axes: Vec<Vec3> = m
            .triangles
            .iter()
            .map(|&t| m.face_normal(t).normalize())
            .collect();
        axes.sort_by(|a, b| a.to_array().partial_cmp(&b.to_array()).unwrap());
        axes.dedup();
        assert_eq!(axes.len(), 6);
    }

    #[test]
    fn sphere_counts_and_winding() {
        let m = sphere(200, 100).unwrap();
        assert_eq!(m.triangles.len(), 39_600);
        let m = sphere(8, 4).unwrap();
        assert_eq!(m.triangles.len(), 2 * 8 * 3);
        outward(&m, |_| Vec3::ZERO);
        assert!(m.positions.iter().all(|p| (p.length() - 1.0).abs() < 1e-5));
    }

    #[test]
    fn torus_counts_and_winding() {
        let m = torus(256, 128).unwrap();
        assert_eq!(m.triangles.len(), 65_536);
        let m = torus(12, 6).unwrap();
        outward(&m, |c| Vec3::new(c.x, c.y, 0.0).normalize() * TORUS_MAJOR);
    }

    /// The seams' duplicated vertices are the points they duplicate, bit
    /// for bit (and so are their normals): a seam's two sides share their
    /// edges exactly, as the exact rasterizer needs them to.
    #[test]
    fn seam_duplicates_are_the_same_points() {
        let bits = |v: Vec3| v.to_array().map(f32::to_bits);
        for (s, t) in [(7, 3), (12, 6), (200, 100)] {
            let m = sphere(s, t).unwrap();
            let at = |i: u32, j: u32| (i * (s + 1) + j) as usize;
            for i in 0..=t {
                assert_eq!(
                    bits(m.positions[at(i, s)]),
                    bits(m.positions[at(i, 0)]),
                    "{s}x{t} row {i}"
                );
                assert_eq!(bits(m.normals()[at(i, s)]), bits(m.normals()[at(i, 0)]));
            }
        }
        for (a, b) in [(12, 6), (256, 128)] {
            let m = torus(a, b).unwrap();
            let at = |i: u32, j: u32| (i * (b + 1) + j) as usize;
            for i in 0..=a {
                assert_eq!(bits(m.positions[at(i, b)]), bits(m.positions[at(i, 0)]));
                assert_eq!(bits(m.normals()[at(i, b)]), bits(m.normals()[at(i, 0)]));
            }
            for j in 0..=b {
                assert_eq!(bits(m.positions[at(a, j)]), bits(m.positions[at(0, j)]));
                assert_eq!(bits(m.normals()[at(a, j)]), bits(m.normals()[at(0, j)]));
            }
        }
    }

    #[test]
    fn bad_segment_counts_are_errors() {
        assert!(sphere(2, 10).is_err());
        assert!(sphere(10, 1).is_err());
        assert!(torus(3, 2).is_err());
        assert!(sphere(100_000, 100_000).is_err());
        assert!(torus(u32::MAX, u32::MAX).is_err());
    }
}
