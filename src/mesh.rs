//! Triangle meshes: indexed positions, vertex normals, outward winding.
//!
//! Input: a generator ([`builtin`]) or a file ([`obj`]). Output: a
//! [`Mesh`] the pipeline transforms once per vertex per frame. Triangles
//! are counter-clockwise seen from outside; face normals are not stored but
//! derived from the winding after transformation, so they are always the
//! normals the culling test sees.

pub mod builtin;
pub mod cluster;
pub mod lanes;
pub mod obj;

use glam::{Vec3, Vec3A};

use lanes::PositionLanes;

/// The most triangles one mesh may have (bounded memory; see `builtin`).
pub const MAX_TRIANGLES: usize = 1 << 23;

/// An indexed triangle mesh.
///
/// Positions and triangles are fixed once the mesh is made ([`Mesh::new`],
/// or [`Mesh::with_triangles`] for a new mesh on the same positions): the
/// mesh's [`cluster::Clusters`] are derived from them, and culling trusts
/// them to be current.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Mesh {
    /// Vertex positions in object space.
    positions: Vec<Vec3>,
    /// Unit vertex normals (or zero where none can be defined), one per
    /// position; read only when the mesh is smooth.
    normals: Vec<Vec3>,
    /// Triangles as indices into `positions`, counter-clockwise from outside.
    triangles: Vec<[u32; 3]>,
    /// Whether vertex normals describe a smooth surface (sphere, torus, OBJ
    /// `vn`, `smooth = true`); otherwise shading uses face normals.
    pub smooth: bool,
    /// Whether the mesh is known to be a closed convex surface (cube,
    /// sphere): with back faces culled, no two of its visible triangles
    /// overlap, so it needs no depth test.
    pub convex: bool,
    /// Runs of triangles culled as a whole when back-facing.
    clusters: cluster::Clusters,
    /// The positions four at a time, for the vertex stage.
    lanes: PositionLanes,
    /// Each vertex's position and normal side by side, for shading.
    attribs: Vec<Attribs>,
    /// Whether every vertex a triangle uses has a normal, none of them
    /// zero.
    normals_nonzero: bool,
}

/// A vertex's position and normal (zero where it has none) side by side:
/// what shading reads at a triangle's corners. Two arrays cost two cache
/// misses a corner on a mesh too large for the cache, where this costs
/// one (a derived copy, 32 bytes per vertex, kept with the mesh).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Attribs {
    /// Object-space position.
    pub position: Vec3A,
    /// Unit normal, or zero.
    pub normal: Vec3A,
}

impl Mesh {
    /// A mesh of these positions, normals (one per position, or none) and
    /// triangles (indices into `positions`, counter-clockwise from outside);
    /// not smooth, not known to be convex. Its clusters are built here.
    ///
    /// # Panics
    /// If a triangle indexes past `positions` (the loaders check).
    #[must_use]
    pub fn new(positions: Vec<Vec3>, normals: Vec<Vec3>, triangles: Vec<[u32; 3]>) -> Mesh {
        let mut m = Mesh {
            positions,
            normals,
            triangles,
            ..Mesh::default()
        };
        m.clusters = cluster::Clusters::build(&m);
        m.lanes = PositionLanes::new(&m.positions);
        m.derive_attribs();
        m
    }

    /// The data derived from the positions and normals: every vertex's
    /// [`Attribs`], and whether the used normals are all non-zero.
    fn derive_attribs(&mut self) {
        let normal = |i: usize| self.normals.get(i).copied().unwrap_or(Vec3::ZERO);
        let attribs = |(i, &p): (usize, &Vec3)| Attribs {
            position: p.into(),
            normal: normal(i).into(),
        };
        self.attribs = self.positions.iter().enumerate().map(attribs).collect();
        let nonzero = |i: &u32| {
            self.attribs
                .get(*i as usize)
                .is_some_and(|a| a.normal != Vec3A::ZERO)
        };
        self.normals_nonzero = self.triangles.iter().flatten().all(nonzero);
    }

    /// Unit vertex normals (or zero where none can be defined), one per
    /// position (or none); read only when the mesh is smooth.
    #[must_use]
    pub fn normals(&self) -> &[Vec3] {
        &self.normals
    }

    /// Replace the vertex normals (one per position, or fewer: the rest
    /// are zero).
    pub fn set_normals(&mut self, normals: Vec<Vec3>) {
        self.normals = normals;
        self.derive_attribs();
    }

    /// Whether every vertex a triangle uses has a normal and none is zero
    /// (where some shading paths need no stand-in).
    #[must_use]
    pub fn every_normal_nonzero(&self) -> bool {
        self.normals_nonzero
    }

    /// Position and normal per vertex, as shading reads them.
    #[must_use]
    pub fn attribs(&self) -> &[Attribs] {
        &self.attribs
    }

    /// The same positions, normals and flags with other triangles.
    #[must_use]
    pub fn with_triangles(&self, triangles: Vec<[u32; 3]>) -> Mesh {
        Mesh {
            smooth: self.smooth,
            convex: self.convex,
            ..Mesh::new(self.positions.clone(), self.normals.clone(), triangles)
        }
    }

    /// Vertex positions in object space.
    #[must_use]
    pub fn positions(&self) -> &[Vec3] {
        &self.positions
    }

    /// The positions as the vertex stage reads them.
    #[must_use]
    pub fn position_lanes(&self) -> &PositionLanes {
        &self.lanes
    }

    /// Triangles as indices into [`Mesh::positions`].
    #[must_use]
    pub fn triangles(&self) -> &[[u32; 3]] {
        &self.triangles
    }

    /// The same mesh without clusters: every triangle is tested on its own
    /// (for measuring what clusters save, and for tests that they change
    /// nothing else).
    #[must_use]
    pub fn without_clusters(&self) -> Mesh {
        Mesh {
            clusters: cluster::Clusters::default(),
            ..self.clone()
        }
    }

    /// Its clusters (none for a mesh without triangles).
    #[must_use]
    pub fn clusters(&self) -> Option<&cluster::Clusters> {
        (!self.clusters.list.is_empty()).then_some(&self.clusters)
    }

    /// The unnormalised normal of triangle `t` (its winding's cross product).
    #[must_use]
    pub fn face_normal(&self, t: [u32; 3]) -> Vec3 {
        let [a, b, c] = t.map(|i| self.positions[i as usize]);
        (b - a).cross(c - a)
    }

    /// Replace the vertex normals by the normalised average of the unit
    /// normals of the faces around each vertex, each weighted by the angle
    /// its triangle makes at the vertex; a vertex whose face normals cancel
    /// (or that has none) gets a zero normal, which shading treats as "use
    /// the face normal". Marks the mesh smooth.
    ///
    /// The angle weights make the average one of faces, not of triangles:
    /// a flat face contributes the angle it spans at the vertex however it
    /// was cut into triangles. Unweighted, a cube corner shared by both
    /// triangles of one face and one triangle of each other face leaned
    /// towards the first, and Gouraud shading showed the diagonal.
    pub fn average_normals(&mut self) {
        let mut sum = vec![Vec3::ZERO; self.positions.len()];
        for &t in &self.triangles {
            let n = self.face_normal(t).try_normalize().unwrap_or(Vec3::ZERO);
            let p = t.map(|i| self.positions[i as usize]);
            for k in 0..3 {
                let (u, v) = (p[(k + 1) % 3] - p[k], p[(k + 2) % 3] - p[k]);
                // atan2 of |u × v| and u · v: finite for any finite input,
                // 0 for a degenerate corner.
                let angle = u.cross(v).length().atan2(u.dot(v));
                if angle.is_finite() {
                    sum[t[k] as usize] += n * angle;
                }
            }
        }
        self.set_normals(
            sum.into_iter()
                .map(|n| n.try_normalize().unwrap_or(Vec3::ZERO))
                .collect(),
        );
        self.smooth = true;
    }

    /// The number of triangles.
    #[must_use]
    pub fn len(&self) -> usize {
        self.triangles.len()
    }

    /// Whether the mesh has no triangles.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.triangles.is_empty()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Each corner of the averaged cube points along its diagonal: the
    /// three faces count alike, whichever of them have both their
    /// triangles at the corner. Triangle by triangle, corner E leaned
    /// towards the front face.
    #[test]
    fn averaged_normals_weigh_faces_not_triangles() {
        let mut cube = builtin::cube();
        cube.average_normals();
        for (p, n) in cube.positions.iter().zip(cube.normals()) {
            let d = p.normalize();
            assert!((*n - d).length() < 1e-6, "{p}: {n}, not {d}");
        }
        // A face cut into four triangles instead of two changes no corner.
        let mut fan = builtin::cube();
        let centre = fan.positions.len() as u32;
        fan.positions.push(Vec3::new(0.0, 0.0, 1.0));
        let front: Vec<usize> = (0..fan.triangles.len())
            .filter(|&t| {
                fan.triangles[t]
                    .iter()
                    .all(|&i| fan.positions[i as usize].z == 1.0)
            })
            .collect();
        assert_eq!(front.len(), 2);
        let mut rim: Vec<[u32; 3]> = Vec::new();
        for &t in &front {
            let [a, b, c] = fan.triangles[t];
            for (u, v) in [(a, b), (b, c), (c, a)] {
                let (pu, pv) = (fan.positions[u as usize], fan.positions[v as usize]);
                // The face's outline: edges that are not its diagonal.
                if pu.x == pv.x || pu.y == pv.y {
                    rim.push([u, v, centre]);
                }
            }
        }
        assert_eq!(rim.len(), 4);
        fan.triangles = fan
            .triangles
            .iter()
            .enumerate()
            .filter(|(t, _)| !front.contains(t))
            .map(|(_, &t)| t)
            .chain(rim)
            .collect();
        let positions = fan.positions.clone();
        let mut fan = Mesh::new(positions, Vec::new(), fan.triangles);
        fan.average_normals();
        for k in 0..8 {
            assert!(
                (fan.normals()[k] - cube.normals()[k]).length() < 1e-6,
                "corner {k}"
            );
        }
    }
}
