//! Perspective-correct interpolation: attributes follow the surface, not
//! the screen.

use cellrast::camera;
use cellrast::pipeline::fragment::{Counters, Projected, SampleShader, recip_sum, write_span};
use cellrast::raster::exact;
use cellrast::scene::Camera;
use cellrast::target::Target;
use glam::{Vec2, Vec3, Vec3A};
use std::cell::RefCell;

/// Records the world point its weights interpolate at every sample.
struct Probe {
    world: [Vec3; 3],
    seen: RefCell<Vec<Vec3>>,
}

impl SampleShader for Probe {
    type Tri = Vec3A;
    type Span = Vec3A;
    fn triangle(&self, dq: Vec3A) -> Vec3A {
        dq
    }
    fn span(&self, _: &Vec3A, q0: Vec3A) -> Vec3A {
        q0
    }
    fn shade(&self, &dq: &Vec3A, &q0: &Vec3A, k: f32, sum: f32) -> Vec3A {
        // The corner weights write_span hands a shader, used directly.
        let w = (q0 + dq * k) * recip_sum(sum);
        assert!((w.element_sum() - 1.0).abs() < 1e-5, "weights sum to 1: {w}");
        let p = self.world[0] * w.x + self.world[1] * w.y + self.world[2] * w.z;
        self.seen.borrow_mut().push(p);
        Vec3A::ONE
    }
    fn count(&self, _: &mut Counters, _: u64) {}
}

#[test]
fn interpolated_world_points_lie_where_the_sample_ray_meets_the_triangle() {
    let (w, h) = (64u32, 48u32);
    let cam = Camera::default();
    let view = camera::view(&cam, w, h, 1.0).unwrap();
    // A triangle receding steeply in depth, built back from screen points
    // on the rasterizer's 1/256 grid, so snapping moves nothing and the
    // only error left is the interpolation's.
    let inv = view.view_proj.inverse();
    let screen = [
        Vec2::new(5.25, 40.5),
        Vec2::new(60.125, 30.75),
        Vec2::new(20.5, 3.375),
    ];
    let depth = [0.80f32, 0.97, 0.93];
    let world = [0, 1, 2].map(|k| {
        let s = screen[k];
        let ndc = Vec2::new(s.x / w as f32 * 2.0 - 1.0, 1.0 - s.y / h as f32 * 2.0);
        inv.project_point3(ndc.extend(depth[k]))
    });
    let proj = world.map(|p| {
        let c = view.view_proj * p.extend(1.0);
        let inv_w = 1.0 / c.w;
        Projected {
            screen: Vec2::new(
                (c.x * inv_w + 1.0) * 0.5 * w as f32,
                (1.0 - c.y * inv_w) * 0.5 * h as f32,
            ),
            z: c.z * inv_w,
            inv_w,
        }
    });
    let probe = Probe {
        world,
        seen: RefCell::new(Vec::new()),
    };
    let mut t = Target::new(w, h).unwrap();
    let mut counters = Counters::default();
    let mut samples = Vec::new();
    exact::fill(proj.map(|p| p.screen), w, h, |s| {
        for k in 0..s.len {
            samples.push(Vec2::new((s.x0 + k) as f32 + 0.5, s.y as f32 + 0.5));
        }
        write_span::<Probe, false>(&mut t, s, &proj, &probe, &mut counters);
    });
    let seen = probe.seen.into_inner();
    assert!(seen.len() > 300, "{} samples", seen.len());
    // The analytic point: the ray from the eye through the sample centre
    // intersected with the triangle's plane.
    // Two references in f64. (1) The definition: screen barycentrics λ of
    // the sample in the (exactly representable) screen triangle, weighted
    // by 1/w. (2) Geometry: where the sample's ray meets the triangle's
    // plane; f32 vertex data limit this one to ~1e-5 on a steep plane.
    let sd = screen.map(|p| p.as_dvec2());
    let area = (sd[1] - sd[0]).perp_dot(sd[2] - sd[0]);
    let inv_w = proj.map(|p| f64::from(p.inv_w));
    let inv = view.view_proj.as_dmat4().inverse();
    let eye = Vec3::from(cam.position).as_dvec3();
    let wd = world.map(|p| p.as_dvec3());
    let n = (wd[1] - wd[0]).cross(wd[2] - wd[0]);
    let (mut worst, mut worst_ray) = (0f64, 0f64);
    for (s, p) in samples.iter().zip(&seen) {
        let q = s.as_dvec2();
        let l = [0, 1, 2].map(|k| (sd[(k + 2) % 3] - sd[(k + 1) % 3]).perp_dot(q - sd[(k + 1) % 3]) / area);
        let pw = [0, 1, 2].map(|k| l[k] * inv_w[k]);
        let sum = pw[0] + pw[1] + pw[2];
        let exact = (wd[0] * pw[0] + wd[1] * pw[1] + wd[2] * pw[2]) / sum;
        // Relative to the point's distance along its ray (its natural scale;
        // a point near the world origin has no meaningful relative error).
        let scale = (exact - eye).length();
        worst = worst.max((p.as_dvec3() - exact).length() / scale);

        let ndc = glam::DVec3::new(
            q.x / f64::from(w) * 2.0 - 1.0,
            1.0 - q.y / f64::from(h) * 2.0,
            0.5,
        );
        let dir = (inv.project_point3(ndc) - eye).normalize();
        let on_plane = eye + dir * (n.dot(wd[0] - eye) / n.dot(dir));
        worst_ray = worst_ray.max((p.as_dvec3() - on_plane).length() / scale);
    }
    assert!(
        worst_ray < 1e-4,
        "off the sample's ray by {worst_ray} (affine interpolation is ~1e-1)"
    );
    assert!(worst < 1e-5, "worst relative error {worst}");
}
