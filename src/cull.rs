//! Visible-surface detection: the sign of a dot product (DESIGN §1.3).
//!
//! Input: a triangle's face normal (from its winding, counter-clockwise =
//! outward) and one of its vertices, in world space, and the [`Eye`].
//! Output: visible or culled. Perspective: visible iff `n · (eye − p) > 0`
//! — the vector to the eye from the face itself, never a constant view
//! vector, which misjudges faces near the edge of a wide view. Orthographic
//! along `d`: visible iff `n · d < 0`. Exactly 0 (edge-on) and NaN are
//! culled. Cost: one dot product per triangle, before any clipping or
//! rasterization.

use glam::Vec3;

use crate::camera::Eye;

/// Whether a face with normal `n` through point `p` faces the eye.
#[must_use]
#[inline]
pub fn visible(eye: Eye, n: Vec3, p: Vec3) -> bool {
    match eye {
        Eye::At(e) => n.dot(e - p) > 0.0,
        Eye::Along(d) => n.dot(d) < 0.0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn facing_edge_on_and_away() {
        let eye = Eye::At(Vec3::new(0.0, 0.0, 5.0));
        assert!(visible(eye, Vec3::Z, Vec3::ZERO));
        assert!(!visible(eye, -Vec3::Z, Vec3::ZERO));
        assert!(!visible(eye, Vec3::X, Vec3::ZERO), "edge-on is culled");
        assert!(!visible(eye, Vec3::NAN, Vec3::ZERO));
        let along = Eye::Along(-Vec3::Z);
        assert!(visible(along, Vec3::Z, Vec3::ZERO));
        assert!(!visible(along, Vec3::X, Vec3::ZERO));
    }

    #[test]
    fn a_constant_view_vector_would_misjudge_a_face_off_centre() {
        // The eye at the origin looking down −z; a face at x = 3, z = −1
        // whose normal points at −x, towards the eye's side... but also
        // along the view direction: a constant view vector (0, 0, −1)
        // gives n·v = 0.6 > 0 (back-facing), while the face does face the
        // eye: n · (eye − p) = 2.4 − 0.8 > 0.
        let n = Vec3::new(-0.8, 0.0, -0.6);
        let p = Vec3::new(3.0, 0.0, -1.0);
        assert!(
            n.dot(Vec3::new(0.0, 0.0, -1.0)) > 0.0,
            "the constant vector says: culled"
        );
        assert!(visible(Eye::At(Vec3::ZERO), n, p), "eye − p says: visible");
    }
}
