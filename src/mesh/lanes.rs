//! The mesh's positions four at a time, for the vertex stage.
//!
//! Input: a [`Mesh`](super::Mesh)'s positions. Output: a
//! [`PositionLanes`], structure of arrays, built once with the mesh (its
//! positions are private, so the copy cannot go stale). Cost: 12 bytes a
//! vertex beside the positions; per frame, a lane set's coordinates are
//! three loads where gathering them from four `Vec3` took twelve.

use glam::{Vec3, Vec4};

/// Object-space positions four at a time, structure of arrays (x, y and z
/// of four vertices, a `Vec4` each; the last four padded with copies of
/// their first): built once per mesh, so that the vertex stage loads a
/// coordinate of four vertices in one instruction rather than gathering
/// it from four (12 bytes more per vertex in the mesh).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct PositionLanes {
    quads: Vec<[Vec4; 3]>,
    len: usize,
}

impl PositionLanes {
    /// The lanes of `positions`.
    #[must_use]
    pub fn new(positions: &[Vec3]) -> Self {
        let quads = positions
            .chunks(4)
            .map(|c| {
                let p: [Vec3; 4] = std::array::from_fn(|k| c.get(k).copied().unwrap_or(c[0]));
                [0, 1, 2].map(|a| Vec4::new(p[0][a], p[1][a], p[2][a], p[3][a]))
            })
            .collect();
        PositionLanes {
            quads,
            len: positions.len(),
        }
    }

    /// How many positions.
    #[must_use]
    pub fn len(&self) -> usize {
        self.len
    }

    /// The lane sets: x, y and z of positions `4k..4k + 4`.
    #[must_use]
    pub fn quads(&self) -> &[[Vec4; 3]] {
        &self.quads
    }

    /// Whether there are none.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}
