//! Visible-surface detection: the sign of a dot product (the rule of
//! DESIGN §1.3, stated below).
//!
//! Input: a triangle's face normal (from its winding: counter-clockwise
//! seen from outside means the normal points outward) and one of its
//! vertices, in world space, and the [`Eye`].
//! Output: visible or culled. Perspective: visible iff `n · (eye − p) > 0`
//! — the vector to the eye from the face itself, never a constant view
//! vector, which misjudges faces near the edge of a wide view. Orthographic
//! along `d`: visible iff `n · d < 0`. Exactly 0 (edge-on) and NaN are
//! culled. Cost: one dot product per triangle, before any clipping or
//! rasterization.
//!
//! [`visible_fixed`] evaluates the same rule on the rasterizer's own
//! snapped coordinates: for a triangle in front of the eye, `n · (eye − p)`
//! has the sign of its projected area (the determinant of the projection),
//! and the exact fixed-point area is that sign without rounding. The
//! pipeline uses it for every triangle that needs no clipping, on the
//! vertices the vertex stage has already snapped, so a triangle is culled
//! or drawn by one decision made on the coordinates it is drawn with: a
//! closed mesh cannot crack along its silhouette because two float
//! computations disagreed. Triangles that cross a clip plane
//! (where the projected area means nothing) use [`visible`].
//!
//! Two shortcuts take the same decision for many triangles at once, and
//! decide nothing this rule would decide otherwise: [`cluster`] culls a
//! run of triangles whose every member is certainly back-facing on the
//! snapped coordinates, and `pipeline::triage` tests the snapped area's
//! sign of four triangles at a time in `f32` lanes (exact in sign).

pub mod cluster;

use glam::{I64Vec2, Vec3};

use crate::camera::Eye;
use crate::raster::exact;

/// Whether a face with normal `n` through point `p` faces the eye.
#[must_use]
#[inline]
pub fn visible(eye: Eye, n: Vec3, p: Vec3) -> bool {
    match eye {
        Eye::At(e) => n.dot(e - p) > 0.0,
        Eye::Along(d) => n.dot(d) < 0.0,
    }
}

/// Whether a projected triangle faces the eye, decided on the exact
/// rasterizer's snapped fixed-point coordinates ([`exact::snap`]; sample
/// space, y down): front faces have *negative area*,
/// `cross(b − a, c − a) < 0` (the convention of `raster/exact/edge.rs`).
/// They look counter-clockwise on the screen, as in NDC (y up): the
/// viewport's y flip changes the sign of the area, not what is seen.
/// Zero area (edge-on) is culled.
#[must_use]
#[inline]
pub fn visible_fixed(a: I64Vec2, b: I64Vec2, c: I64Vec2) -> bool {
    exact::cross(b - a, c - a) < 0
}

#[cfg(test)]
mod tests {
    use super::*;
    use glam::Vec2;

    /// [`visible_fixed`] on unsnapped points; unsnappable ones are culled.
    fn visible_on_screen(a: Vec2, b: Vec2, c: Vec2) -> bool {
        match (exact::snap(a), exact::snap(b), exact::snap(c)) {
            (Some(a), Some(b), Some(c)) => visible_fixed(a, b, c),
            _ => false,
        }
    }

    #[test]
    fn screen_rule_matches_the_world_rule() {
        use crate::camera;
        use crate::scene::Camera;
        let view = camera::view(&Camera::default(), 80, 24, 2.0).unwrap();
        let project = |p: Vec3| {
            let c = view.view_proj * p.extend(1.0);
            Vec2::new((c.x / c.w + 1.0) * 40.0, (1.0 - c.y / c.w) * 12.0)
        };
        let cube = crate::mesh::builtin::cube();
        for &t in cube.triangles() {
            for rot in [0.3f32, 1.1, 2.5] {
                let m = glam::Mat3::from_rotation_y(rot) * glam::Mat3::from_rotation_x(rot * 0.7);
                let p = t.map(|i| m * cube.positions()[i as usize]);
                let n = (p[1] - p[0]).cross(p[2] - p[0]);
                let world = visible(Eye::At(Vec3::new(0.0, 0.0, 6.0)), n, p[0]);
                assert_eq!(
                    world,
                    visible_on_screen(project(p[0]), project(p[1]), project(p[2]))
                );
            }
        }
    }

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
        // eye: n · (eye − p) = 2.4 − 0.6 = 1.8 > 0.
        let n = Vec3::new(-0.8, 0.0, -0.6);
        let p = Vec3::new(3.0, 0.0, -1.0);
        assert!(
            n.dot(Vec3::new(0.0, 0.0, -1.0)) > 0.0,
            "the constant vector says: culled"
        );
        assert!(visible(Eye::At(Vec3::ZERO), n, p), "eye − p says: visible");
    }
}
