//! Camera: view and projection matrices for a grid of non-square samples.
//!
//! Input: a [`scene::Camera`](crate::scene::Camera) and the sample grid
//! (size and sample aspect). Output: a [`View`] — the view-projection
//! matrix to clip space, the eye (or view direction) for culling and
//! lighting.
//!
//! Clip space is right-handed, depth 0 at the near plane and 1 at the far
//! plane (`0 ≤ z ≤ w`), `w = −z_view` for perspective and 1 for
//! orthographic. The sample aspect (height / width of one sample: the cell
//! aspect divided by the blitter's samples per cell) enters the horizontal
//! scale, so a cube looks like a cube on 2:1 cells.

use glam::{Mat4, Vec3, Vec4};

use crate::error::Error;
use crate::scene::{Camera, Projection};

/// Where the viewer is, for culling and for the specular term.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Eye {
    /// A point: perspective.
    At(Vec3),
    /// A direction the camera looks along (unit): orthographic, eye at
    /// infinity.
    Along(Vec3),
}

/// A camera resolved for one sample grid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct View {
    /// World → clip space.
    pub view_proj: Mat4,
    /// The eye, for culling and `V`.
    pub eye: Eye,
}

/// A right-handed look-at basis (right, up, back) from `eye` towards
/// `target`, or an error when they coincide. An `up` parallel to the view
/// direction is replaced by another axis rather than producing NaN.
pub fn look_at(eye: Vec3, target: Vec3, up: Vec3) -> Result<Mat4, Error> {
    let f = forward(eye, target)?;
    let r = f
        .cross(up)
        .try_normalize()
        .or_else(|| f.cross(Vec3::Y).try_normalize())
        .or_else(|| f.cross(Vec3::Z).try_normalize())
        .ok_or_else(|| Error::invalid("camera", "no usable up direction"))?;
    let u = r.cross(f);
    Ok(Mat4::from_cols(
        Vec4::new(r.x, u.x, -f.x, 0.0),
        Vec4::new(r.y, u.y, -f.y, 0.0),
        Vec4::new(r.z, u.z, -f.z, 0.0),
        Vec4::new(-r.dot(eye), -u.dot(eye), f.dot(eye), 1.0),
    ))
}

/// The unit view direction from `eye` to `target`, or the error that
/// names `camera.target` when they coincide (or are so far apart that
/// their difference overflows `f32`). Where its squared length overflows,
/// it is scaled to its largest component, so a camera 10²⁰ away still has
/// a direction.
fn forward(eye: Vec3, target: Vec3) -> Result<Vec3, Error> {
    let d = target - eye;
    if !d.is_finite() {
        return Err(Error::invalid(
            "camera.target",
            "too far from camera.position: their difference overflows f32",
        ));
    }
    direction(d).ok_or_else(|| Error::invalid("camera.target", "must differ from camera.position"))
}

/// `d` normalised, or `None` for a zero or non-finite vector. Where its
/// squared length overflows or underflows `f32` (components near 10¹⁹
/// or 10⁻¹⁹), `d` is first scaled to its largest component; only there,
/// so ordinary directions keep their bits.
#[must_use]
pub fn direction(d: Vec3) -> Option<Vec3> {
    d.try_normalize()
        .or_else(|| (d / d.abs().max_element()).try_normalize())
}

/// The narrowest perspective view, degrees. Narrower, the view is finer
/// than `f32` places the points it looks at (at 10⁻⁴° the default cube
/// spans about a hundred `f32` steps), and the projection's scale pushes
/// clip coordinates to where clipping's `f64` arithmetic loses whole
/// samples (`fov_y = 1e-18` drew half the cube's front face).
pub const MIN_FOV_Y: f32 = 1e-4;

/// Check the camera's numbers; each problem names its field.
pub fn validate(c: &Camera) -> Result<(), Error> {
    for (k, v) in [
        ("camera.position", c.position),
        ("camera.target", c.target),
        ("camera.up", c.up),
    ] {
        if !v.iter().all(|x| x.is_finite()) {
            return Err(Error::invalid(
                k,
                format!("must be finite, got {v:?}{}", crate::error::inf_note(&v)),
            ));
        }
    }
    if c.up == [0.0; 3] {
        return Err(Error::invalid("camera.up", "must not be the zero vector"));
    }
    forward(Vec3::from(c.position), Vec3::from(c.target))?;
    if !(c.fov_y.is_finite() && c.fov_y >= MIN_FOV_Y && c.fov_y < 180.0) {
        return Err(Error::invalid(
            "camera.fov_y",
            format!(
                "must be at least {MIN_FOV_Y} and under 180 degrees, got {}",
                crate::config::show_f32(c.fov_y)
            ),
        ));
    }
    if !(c.near.is_finite() && c.near > 0.0) {
        return Err(Error::invalid(
            "camera.near",
            format!("must be a positive finite number, got {}", c.near),
        ));
    }
    if !(c.far.is_finite() && c.far > c.near) {
        return Err(Error::invalid(
            "camera.far",
            format!(
                "must be finite and greater than camera.near ({}), got {}",
                c.near, c.far
            ),
        ));
    }
    if !(c.height.is_finite() && c.height > 0.0) {
        return Err(Error::invalid(
            "camera.height",
            format!("must be positive, got {}", c.height),
        ));
    }
    Ok(())
}

/// Resolve the camera for a grid of `width × height` samples, each
/// `sample_aspect` times taller than wide.
pub fn view(c: &Camera, width: u32, height: u32, sample_aspect: f32) -> Result<View, Error> {
    validate(c)?;
    let (eye, target) = (Vec3::from(c.position), Vec3::from(c.target));
    let view = look_at(eye, target, Vec3::from(c.up))?;
    // Width / height of the image as the viewer sees it.
    let image_aspect = width as f32 / (height as f32 * sample_aspect);
    let (n, f) = (c.near, c.far);
    let proj = match c.projection {
        Projection::Perspective => {
            let fy = 1.0 / (c.fov_y.to_radians() * 0.5).tan();
            let fx = fy / image_aspect;
            Mat4::from_cols(
                Vec4::new(fx, 0.0, 0.0, 0.0),
                Vec4::new(0.0, fy, 0.0, 0.0),
                Vec4::new(0.0, 0.0, f / (n - f), -1.0),
                Vec4::new(0.0, 0.0, f * n / (n - f), 0.0),
            )
        }
        Projection::Orthographic => {
            let sy = 2.0 / c.height;
            let sx = sy / image_aspect;
            Mat4::from_cols(
                Vec4::new(sx, 0.0, 0.0, 0.0),
                Vec4::new(0.0, sy, 0.0, 0.0),
                Vec4::new(0.0, 0.0, -1.0 / (f - n), 0.0),
                Vec4::new(0.0, 0.0, -n / (f - n), 1.0),
            )
        }
    };
    let eye = match c.projection {
        Projection::Perspective => Eye::At(eye),
        // validate + look_at guarantee target ≠ position.
        Projection::Orthographic => Eye::Along((target - eye).normalize_or_zero()),
    };
    Ok(View {
        view_proj: proj * view,
        eye,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    fn ndc(v: &View, p: Vec3) -> Vec3 {
        let c = v.view_proj * p.extend(1.0);
        c.truncate() / c.w
    }

    #[test]
    fn perspective_maps_near_to_0_far_to_1_and_target_to_centre() {
        let c = Camera::default();
        let v = view(&c, 80, 24, 2.0).unwrap();
        let at = ndc(&v, Vec3::ZERO);
        assert!(at.x.abs() < 1e-6 && at.y.abs() < 1e-6);
        let near = ndc(&v, Vec3::new(0.0, 0.0, 6.0 - c.near));
        let far = ndc(&v, Vec3::new(0.0, 0.0, 6.0 - c.far));
        assert!(near.z.abs() < 1e-5 && (far.z - 1.0).abs() < 1e-4);
    }

    #[test]
    fn cell_aspect_makes_a_square_twice_as_many_cells_wide() {
        let v = view(&Camera::default(), 80, 24, 2.0).unwrap();
        let p = ndc(&v, Vec3::new(1.0, 1.0, 0.0));
        // In cells: x spans W/2·ndc, y spans H/2·ndc.
        let (cols, rows) = (p.x * 40.0, p.y * 12.0);
        assert!((cols / rows - 2.0).abs() < 1e-4, "{cols} cols for {rows} rows");
    }

    /// A view narrower than `f32` can place points in is refused (at
    /// 1e-18° clipping lost half the cube's front face); the narrowest
    /// allowed one still draws the face whole.
    #[test]
    fn views_narrower_than_f32_resolves_are_refused() {
        for fov_y in [1e-18, 1e-5, 0.0] {
            let c = Camera {
                fov_y,
                ..Camera::default()
            };
            assert!(
                validate(&c).unwrap_err().to_string().contains("at least 0.0001"),
                "{fov_y}"
            );
        }
        let c = Camera {
            fov_y: MIN_FOV_Y,
            ..Camera::default()
        };
        assert!(validate(&c).is_ok());
    }

    #[test]
    fn degenerate_cameras_are_refused_or_repaired() {
        let mut c = Camera {
            target: [0.0, 0.0, 6.0],
            ..Camera::default()
        };
        assert!(view(&c, 10, 10, 2.0).is_err());
        c.target = [0.0, 0.0, 0.0];
        c.up = [0.0, 0.0, 1.0]; // parallel to the view direction
        let v = view(&c, 10, 10, 2.0).unwrap();
        assert!(v.view_proj.is_finite());
        for fov in [0.0, 180.0, f32::NAN] {
            let c = Camera {
                fov_y: fov,
                ..Camera::default()
            };
            assert!(view(&c, 10, 10, 2.0).is_err());
        }
        let c = Camera {
            near: 5.0,
            far: 5.0,
            ..Camera::default()
        };
        assert!(view(&c, 10, 10, 2.0).is_err());
        // Far away, the direction survives (the squared length overflows,
        // the scaled one does not); a difference that overflows, or a zero
        // up, is refused by name.
        for z in [1e20, 1e30, -3e38] {
            let c = Camera {
                position: [0.0, 0.0, z],
                ..Camera::default()
            };
            assert!(validate(&c).is_ok(), "{z}");
            assert_eq!(
                forward(Vec3::from(c.position), Vec3::ZERO).unwrap(),
                Vec3::new(0.0, 0.0, -z.signum())
            );
        }
        let c = Camera {
            position: [0.0, 0.0, 3e38],
            target: [0.0, 0.0, -3e38],
            ..Camera::default()
        };
        assert!(
            validate(&c)
                .unwrap_err()
                .to_string()
                .starts_with("camera.target: too far")
        );
        let c = Camera {
            up: [0.0; 3],
            ..Camera::default()
        };
        assert!(validate(&c).unwrap_err().to_string().starts_with("camera.up"));
    }
}
