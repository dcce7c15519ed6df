//! Clusters: runs of neighbouring triangles with similar normals, so a
//! whole run can be found back-facing by one test ([`crate::cull::cluster`]).
//!
//! Input: a [`Mesh`]. Output: [`Clusters`] — consecutive triangle ranges
//! (the mesh's order is kept, so drawing order and every tie it decides
//! stay as they were), each with a bounding sphere, a cone holding its unit
//! face normals, the range of its planes' offsets from the sphere's
//! centre, two measures of how thin its thinnest triangle is, and the
//! runs of four vertices (the vertex stage's unit) its triangles use. A
//! run grows while its normals stay within [`MAX_SPREAD`] of its first
//! one, up to [`MAX_TRIANGLES`]. Cost: one pass over the triangles and a
//! sort of each run's vertex indices, once per mesh; about 4 bytes per
//! triangle (a 112-byte record per run of up to 64, its list of runs of
//! four, a flag per run of four when drawn).
//!
//! Clusters are derived from positions and triangles, which a [`Mesh`]
//! keeps private for that reason: they cannot change under its clusters.

use glam::DVec3;

use super::Mesh;

/// Most triangles in one cluster.
pub const MAX_TRIANGLES: usize = 64;

/// Largest angle between a cluster's first face normal and any other, in
/// degrees: wider cones are culled only further behind the silhouette.
pub const MAX_SPREAD: f64 = 20.0;

/// One run of triangles.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Cluster {
    /// Triangles `start..end` of the mesh.
    pub start: u32,
    /// One past the last.
    pub end: u32,
    /// The runs of four vertices (`v / 4`) its triangles use — what the
    /// vertex stage transforms together: `Clusters::quads[q_start..q_end]`.
    pub q_start: u32,
    /// One past the last.
    pub q_end: u32,
    /// Bounding sphere centre (object space).
    pub centre: DVec3,
    /// Bounding sphere radius.
    pub radius: f64,
    /// Unit cone axis: every unit face normal is within the cone angle θ.
    pub axis: DVec3,
    /// cos θ.
    pub cos_cone: f64,
    /// The least and greatest `N̂ᵢ·(pᵢ − centre)` over the triangles (N̂ᵢ
    /// the unit face normal, pᵢ a corner): where each triangle's plane
    /// lies from the centre, so that `N̂ᵢ·(pᵢ − e)` for an eye `e` is
    /// bounded from the cone without the sphere's extent
    /// (`cull::cluster`).
    pub planes: (f64, f64),
    /// The least `2|N|` over the perimeter, over the triangles (`N` the
    /// unnormalised face normal): how far the thinnest is from a sliver,
    /// as a length. A snap moves each corner's term of the cross product
    /// by the opposite edge's length at most, so the perimeter is what
    /// bounds it, whichever corner the cross product is taken from (the
    /// two edges of the first corner, as it was, cost a sliver listed
    /// from its apex twice the margin; see `cull::cluster`).
    pub thinness: f64,
    /// The least `|N|`: twice the smallest triangle's area.
    pub min_normal: f64,
}

impl Cluster {
    /// Whether the fields the cluster test trusts without checking hold
    /// what [`Clusters::build`] makes them hold: a finite sphere, and for
    /// a cluster that can be culled (`thinness > 0`) a unit axis, a cone
    /// within `[−1, 1]` and plane offsets in order and within the radius
    /// (`|N̂·(p − c)| ≤ |p − c| ≤ r`, to a rounding). (`thinness` and
    /// `min_normal` it checks itself: a NaN, an infinity or a negative
    /// there is never culled.) A debug assertion in `ClusterCull::culls`
    /// checks this: a hand-built cluster that breaks it, say offsets of
    /// (1, 1) on a radius of 0.1, could be culled with triangles that
    /// face the eye.
    #[must_use]
    pub fn consistent(&self) -> bool {
        let ordered = self.start <= self.end && self.q_start <= self.q_end;
        let r = self.radius;
        let sphere = self.centre.is_finite() && r.is_finite() && r >= 0.0;
        if self.thinness.is_nan() || self.thinness <= 0.0 {
            // Never culled whole, whatever the rest holds.
            return ordered && sphere;
        }
        let slack = r * 1e-12;
        let (lo, hi) = self.planes;
        ordered
            && sphere
            && (self.axis.length() - 1.0).abs() < 1e-9
            && (-1.0..=1.0).contains(&self.cos_cone)
            && lo <= hi
            && lo >= -r - slack
            && hi <= r + slack
    }
}

/// A mesh's clusters.
#[derive(Clone, Debug, Default)]
pub struct Clusters {
    /// The runs, in triangle order, covering every triangle.
    pub list: Vec<Cluster>,
    /// Each cluster's distinct runs of four vertices, concatenated.
    pub quads: Vec<u32>,
    /// Runs holding a vertex no triangle uses: always transformed (such a
    /// vertex is in no cluster, and its outcode still says whether
    /// anything is outside the clip volume).
    pub unused: Vec<u32>,
    /// A sphere holding every cluster's sphere, and the greatest
    /// `|centre| + radius` of theirs, per axis: the whole mesh's bounds,
    /// from which the cluster test takes its per-frame fast path
    /// (`cull::cluster::ClusterCull::with_bound`).
    pub bound: Bound,
}

/// A sphere around a mesh's clusters' spheres (see [`Clusters::bound`]).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Bound {
    /// Centre (object space).
    pub centre: DVec3,
    /// Radius: every cluster's sphere is inside.
    pub radius: f64,
    /// Per axis, the greatest `|centre| + radius` over the clusters.
    pub reach: DVec3,
}

impl Bound {
    /// The bound of `list`; zero radius and reach when it is empty or not
    /// finite (then no fast path applies: see `ClusterCull::with_bound`).
    #[must_use]
    fn of(list: &[Cluster]) -> Bound {
        let (lo, hi) = list
            .iter()
            .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), c| {
                (lo.min(c.centre - c.radius), hi.max(c.centre + c.radius))
            });
        let centre = (lo + hi) * 0.5;
        let radius = list
            .iter()
            .map(|c| c.centre.distance(centre) + c.radius)
            .fold(0.0, f64::max);
        // The greatest `|c| + r` per axis is the box's farther side: `c + r`
        // where `c ≥ 0`, `−(c − r)` where not (the same float, the rounding
        // being symmetric), and for `c ≥ 0` never under `r − c`.
        let reach = hi.max(-lo);
        match centre.is_finite() && radius.is_finite() && reach.is_finite() {
            true => Bound {
                centre,
                radius,
                reach,
            },
            false => Bound::default(),
        }
    }
}

/// Derived data: meshes with equal positions and triangles have equal
/// clusters.
impl PartialEq for Clusters {
    fn eq(&self, _: &Clusters) -> bool {
        true
    }
}

/// The unnormalised face normal of triangle `t`, in f64 (exact
/// differences of f32 positions, products rounded once).
fn face(mesh: &Mesh, t: [u32; 3]) -> DVec3 {
    let p = t.map(|i| mesh.positions[i as usize].as_dvec3());
    (p[1] - p[0]).cross(p[2] - p[0])
}

impl Clusters {
    /// The clusters of `mesh`.
    #[must_use]
    pub fn build(mesh: &Mesh) -> Clusters {
        let mut out = Clusters::default();
        let spread = MAX_SPREAD.to_radians().cos();
        let mut start = 0;
        while start < mesh.triangles.len() {
            let first = face(mesh, mesh.triangles[start]).try_normalize();
            let mut end = start + 1;
            while end < mesh.triangles.len() && end - start < MAX_TRIANGLES {
                let n = face(mesh, mesh.triangles[end]).try_normalize();
                match (first, n) {
                    (Some(f), Some(n)) if f.dot(n) >= spread => end += 1,
                    _ => break,
                }
            }
            let c = out.cluster(mesh, start, end);
            out.list.push(c);
            start = end;
        }
        let mut used = vec![false; mesh.positions.len()];
        for t in &mesh.triangles {
            for &v in t {
                used[v as usize] = true;
            }
        }
        out.unused = (0..used.len() as u32)
            .filter(|&v| !used[v as usize])
            .map(|v| v / 4)
            .collect();
        out.unused.dedup();
        out.bound = Bound::of(&out.list);
        out
    }

    /// Triangles `start..end` as one cluster; its runs of four vertices
    /// are appended.
    fn cluster(&mut self, mesh: &Mesh, start: usize, end: usize) -> Cluster {
        let tris = &mesh.triangles[start..end];
        let mut own: Vec<u32> = tris.iter().flatten().copied().collect();
        own.sort_unstable();
        own.dedup();
        let q_start = self.quads.len();
        let mut quads: Vec<u32> = own.iter().map(|v| v / 4).collect();
        quads.dedup();
        self.quads.extend(quads);
        let verts = &own;
        let pos = |i: u32| mesh.positions[i as usize].as_dvec3();
        let (lo, hi) = verts
            .iter()
            .fold((DVec3::INFINITY, DVec3::NEG_INFINITY), |(lo, hi), &v| {
                (lo.min(pos(v)), hi.max(pos(v)))
            });
        let centre = (lo + hi) * 0.5;
        let radius = verts.iter().map(|&v| pos(v).distance(centre)).fold(0.0, f64::max);
        let mut sum = DVec3::ZERO;
        let (mut thinness, mut min_normal) = (f64::INFINITY, f64::INFINITY);
        let mut planes = (f64::INFINITY, f64::NEG_INFINITY);
        for &t in tris {
            let p = t.map(pos);
            let l = [p[1] - p[0], p[2] - p[0], p[2] - p[1]].map(DVec3::length);
            let n = face(mesh, t);
            let unit = n.normalize_or_zero();
            sum += unit;
            thinness = thinness.min(2.0 * n.length() / (l[0] + l[1] + l[2]));
            min_normal = min_normal.min(n.length());
            let offset = unit.dot(p[0] - centre);
            planes = (planes.0.min(offset), planes.1.max(offset));
        }
        let axis = sum.try_normalize().unwrap_or(DVec3::ZERO);
        let cos_cone = tris
            .iter()
            .map(|&t| face(mesh, t).try_normalize().map_or(-1.0, |n| n.dot(axis)))
            .fold(1.0, f64::min)
            .clamp(-1.0, 1.0);
        // A degenerate triangle, a non-finite position or a cone wider
        // than a hemisphere: never culled as a whole (zero thinness).
        let finite = verts.iter().all(|&v| mesh.positions[v as usize].is_finite())
            && centre.is_finite()
            && radius.is_finite()
            && axis != DVec3::ZERO;
        let usable = finite
            && cos_cone > 0.0
            && thinness.is_finite()
            && min_normal > 0.0
            && planes.0.is_finite()
            && planes.1.is_finite();
        Cluster {
            start: start as u32,
            end: end as u32,
            q_start: q_start as u32,
            q_end: self.quads.len() as u32,
            centre: if finite { centre } else { DVec3::ZERO },
            radius: if finite { radius } else { 0.0 },
            axis,
            cos_cone,
            planes: if usable { planes } else { (0.0, 0.0) },
            thinness: if usable { thinness } else { 0.0 },
            min_normal: if usable { min_normal } else { 0.0 },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::mesh::builtin;

    #[test]
    fn vertices_no_triangle_uses_are_listed_by_their_run_of_four() {
        // Twelve vertices, 5 and 9 unused: runs 1 and 2 must be transformed
        // for their outcodes even where no kept cluster needs them.
        let p = |x: f32, y: f32| glam::Vec3::new(x, y, 0.0);
        let positions: Vec<glam::Vec3> = (0..12).map(|i| p(i as f32, (i % 3) as f32)).collect();
        let tris = vec![[0, 1, 2], [2, 3, 4], [4, 6, 7], [7, 8, 10], [10, 11, 0]];
        let m = Mesh::new(positions, vec![glam::Vec3::Z; 12], tris);
        assert_eq!(Clusters::build(&m).unused, [1, 2]);
    }

    #[test]
    fn clusters_cover_the_mesh_in_order_and_bound_their_triangles() {
        for m in [
            builtin::sphere(200, 100).unwrap(),
            builtin::torus(64, 32).unwrap(),
            builtin::cube(),
        ] {
            let c = Clusters::build(&m);
            let mut next = 0;
            for cl in &c.list {
                assert_eq!(cl.start, next);
                assert!(cl.end > cl.start && (cl.end - cl.start) as usize <= MAX_TRIANGLES);
                next = cl.end;
                let quads = &c.quads[cl.q_start as usize..cl.q_end as usize];
                // The least over its triangles, as the cluster test's bound
                // needs: never above a triangle's `2|N|` over its perimeter
                // (what bounds a snap's change) or its `|N|`, and reached.
                let (mut thinnest, mut smallest) = (f64::INFINITY, f64::INFINITY);
                for t in &m.triangles[cl.start as usize..cl.end as usize] {
                    let p = t.map(|i| m.positions[i as usize].as_dvec3());
                    let n = (p[1] - p[0]).cross(p[2] - p[0]).length();
                    let perimeter = p[0].distance(p[1]) + p[1].distance(p[2]) + p[2].distance(p[0]);
                    assert!(cl.thinness <= 2.0 * n / perimeter * (1.0 + 1e-12));
                    assert!(cl.min_normal <= n * (1.0 + 1e-12));
                    (thinnest, smallest) = (thinnest.min(2.0 * n / perimeter), smallest.min(n));
                }
                assert!(
                    cl.thinness >= thinnest * (1.0 - 1e-12),
                    "{} {thinnest}",
                    cl.thinness
                );
                assert!(cl.min_normal >= smallest * (1.0 - 1e-12));
                let (mut lo, mut hi) = (f64::MAX, f64::MIN);
                for t in &m.triangles[cl.start as usize..cl.end as usize] {
                    for &v in t {
                        assert!(quads.binary_search(&(v / 4)).is_ok(), "vertex {v} missing");
                        let d = m.positions[v as usize].as_dvec3().distance(cl.centre);
                        assert!(d <= cl.radius + 1e-12);
                    }
                    let p = t.map(|i| m.positions[i as usize].as_dvec3());
                    let n = (p[1] - p[0]).cross(p[2] - p[0]).normalize();
                    assert!(n.dot(cl.axis) >= cl.cos_cone - 1e-12);
                    // The plane's offset from the centre, from any corner,
                    // within the cluster's range.
                    let offsets = p.map(|q| n.dot(q - cl.centre));
                    for offset in offsets {
                        assert!((cl.planes.0 - 1e-12..=cl.planes.1 + 1e-12).contains(&offset));
                    }
                    (lo, hi) = (lo.min(offsets[0]), hi.max(offsets[0]));
                }
                // Both ends reached.
                assert!((lo - cl.planes.0).abs() < 1e-12 && (hi - cl.planes.1).abs() < 1e-12);
                assert!(quads.windows(2).all(|w| w[0] < w[1]));
            }
            assert_eq!(next as usize, m.triangles.len());
            // The mesh's bound holds every cluster's sphere and reach, and
            // is reached (by one sphere, and on each axis).
            let b = c.bound;
            let (mut touch, mut most) = (0.0f64, DVec3::ZERO);
            for cl in &c.list {
                let out = cl.centre.distance(b.centre) + cl.radius;
                assert!(out <= b.radius * (1.0 + 1e-12));
                let reach = cl.centre.abs() + DVec3::splat(cl.radius);
                assert!(reach.cmple(b.reach).all());
                (touch, most) = (touch.max(out), most.max(reach));
            }
            assert!(touch >= b.radius * (1.0 - 1e-12) && most == b.reach);
        }
    }

    #[test]
    fn new_triangles_get_new_clusters() {
        let m = builtin::sphere(8, 4).unwrap();
        let flipped = m.with_triangles(m.triangles().iter().map(|&[a, b, c]| [a, c, b]).collect());
        let (a, b) = (m.clusters().unwrap(), flipped.clusters().unwrap());
        assert_eq!(a.list.len(), b.list.len());
        for (x, y) in a.list.iter().zip(&b.list) {
            assert!((x.axis + y.axis).length() < 1e-12, "{} vs {}", x.axis, y.axis);
        }
        assert!(Mesh::default().clusters().is_none());
    }

    #[test]
    fn degenerate_triangles_make_their_cluster_uncullable() {
        let mut m = builtin::cube();
        m.positions[1] = m.positions[0]; // collapses every triangle on A–B
        let c = Clusters::build(&m);
        let with_ab = |cl: &Cluster| {
            m.triangles[cl.start as usize..cl.end as usize]
                .iter()
                .any(|t| t.contains(&0) && t.contains(&1))
        };
        for cl in c.list.iter().filter(|cl| with_ab(cl)) {
            assert_eq!((cl.thinness, cl.min_normal), (0.0, 0.0));
        }
        assert!(c.list.iter().all(Cluster::consistent));
    }

    /// What `build` makes is consistent — builtin meshes, a mesh scaled
    /// far down and far off the origin, one with a NaN corner — and
    /// clusters that break an invariant the cluster test relies on are
    /// not.
    #[test]
    fn built_clusters_are_consistent_and_broken_ones_are_not() {
        let far = builtin::sphere(40, 20).unwrap();
        let far = Mesh::new(
            far.positions
                .iter()
                .map(|p| *p * 1e-3 + glam::Vec3::splat(1e4))
                .collect(),
            far.normals.clone(),
            far.triangles.clone(),
        );
        let mut nan = builtin::torus(16, 8).unwrap();
        nan.positions[5].y = f32::NAN;
        let mut usable = 0;
        for m in [
            builtin::sphere(200, 100).unwrap(),
            builtin::torus(256, 128).unwrap(),
            builtin::cube(),
            far,
            nan,
        ] {
            for cl in &Clusters::build(&m).list {
                assert!(cl.consistent(), "{cl:?}");
                usable += u32::from(cl.thinness > 0.0);
            }
        }
        assert!(usable > 1_000, "{usable}");
        let good = Clusters::build(&builtin::sphere(20, 10).unwrap()).list[3];
        assert!(good.thinness > 0.0 && good.consistent());
        let broken: [fn(&mut Cluster); 8] = [
            |c| c.planes = (c.radius * 2.0, c.radius * 2.0),
            |c| c.planes = (c.planes.1 + 1e-6, c.planes.0),
            |c| c.planes.0 = f64::NAN,
            |c| c.radius = f64::INFINITY,
            |c| c.centre.x = f64::NAN,
            |c| c.axis *= 2.0,
            |c| c.cos_cone = 1.5,
            |c| c.end = c.start - 1,
        ];
        for (i, f) in broken.iter().enumerate() {
            let mut c = good;
            f(&mut c);
            assert!(!c.consistent(), "{i}: {c:?}");
        }
    }
}
