//! The reference renderer: what the cell grid would show with unlimited
//! accuracy, to measure every faster setting against.
//!
//! Input: the same scene, meshes, time and options as the pipeline.
//! Output: a [`Grid`] blitted exactly as the pipeline's is, from a
//! [`Target`] with `n × n` samples per sample position, on an ordered
//! grid: the centres of the position's `n × n` sub-cells (no jitter),
//! the same layout `--aa` uses.
//!
//! It shares no raster or shading code with the pipeline: every sample is
//! a ray from the eye through its centre, intersected in f64 with every
//! visible triangle whose screen box covers it (Möller–Trumbore), and the
//! nearest hit is lit with the Phong model in f64 — interpolated normals on
//! smooth meshes, the face normal on hard ones, L, V and attenuation at the
//! hit point. Barycentrics of a ray hit are perspective-correct by
//! construction, coverage is exact at each sample centre, and there is no
//! fixed point, no snapping and no guard band. Culling follows the same
//! rule in f64. Cost: rays × triangles per screen tile; seconds, not
//! milliseconds — a yardstick, not a renderer.

use glam::{DMat3, DMat4, DVec3, DVec4, Vec3};

use crate::camera::{self, Eye};
use crate::cells::Grid;
use crate::cells::blit::blit;
use crate::error::Error;
use crate::mesh::Mesh;
use crate::pipeline::{RenderOptions, model_matrix};
use crate::scene::{Light, LightKind, Material, Scene};
use crate::shade::Terms;
use crate::target::Target;

/// Samples per sample position per axis in the reference.
pub const SAMPLES: u32 = 16;

struct Tri {
    p: [DVec3; 3],
    n: [DVec3; 3],
    face: DVec3,
    object: usize,
}

fn d3(a: [f32; 3]) -> DVec3 {
    DVec3::new(f64::from(a[0]), f64::from(a[1]), f64::from(a[2]))
}

/// The Phong model of DESIGN §1.4 in f64.
#[must_use]
pub fn phong(light: &Light, m: &Material, terms: Terms, p: DVec3, n: DVec3, v: DVec3) -> DVec3 {
    let (l, f_att) = match light.kind {
        LightKind::Directional => ((-d3(light.direction)).normalize_or_zero(), 1.0),
        LightKind::Point => {
            let to = d3(light.position) - p;
            let d = to.length();
            let c = d3(light.attenuation);
            let den = c.x + c.y * d + c.z * d * d;
            (
                to.try_normalize().unwrap_or(n),
                if den > 1.0 { 1.0 / den } else { 1.0 },
            )
        }
    };
    let mut sum = if terms.ambient {
        d3(light.ambient) * d3(m.ambient)
    } else {
        DVec3::ZERO
    };
    let ndl = n.dot(l);
    if ndl > 0.0 {
        let mut direct = DVec3::ZERO;
        if terms.diffuse {
            direct += d3(light.diffuse) * d3(m.diffuse) * ndl;
        }
        if terms.specular {
            let r = 2.0 * ndl * n - l;
            direct +=
                d3(light.specular) * d3(m.specular) * r.dot(v).clamp(0.0, 1.0).powf(f64::from(m.shininess));
        }
        sum += f_att * direct;
    }
    (d3(m.color) * sum).clamp(DVec3::ZERO, DVec3::ONE)
}

/// Ray–triangle intersection: distance along `dir` and the weights of
/// p1 and p2, or `None`.
fn intersect(o: DVec3, dir: DVec3, p: &[DVec3; 3]) -> Option<(f64, f64, f64)> {
    let (e1, e2) = (p[1] - p[0], p[2] - p[0]);
    let h = dir.cross(e2);
    let a = e1.dot(h);
    if a.abs() < 1e-300 {
        return None;
    }
    let f = 1.0 / a;
    let s = o - p[0];
    let u = f * s.dot(h);
    if !(0.0..=1.0).contains(&u) {
        return None;
    }
    let q = s.cross(e1);
    let v = f * dir.dot(q);
    if v < 0.0 || u + v > 1.0 {
        return None;
    }
    let t = f * e2.dot(q);
    (t > 0.0).then_some((t, u, v))
}

/// Render the reference grid of `width × height` cells.
pub fn render(
    scene: &Scene,
    meshes: &[Mesh],
    time: f32,
    opts: &RenderOptions,
    width: u32,
    height: u32,
    n: u32,
) -> Result<Grid, Error> {
    let (sx, sy) = opts.blit.samples_per_cell();
    let (tw, th) = (width * sx * n, height * sy * n);
    let mut target = Target::new(tw, th)?;
    let sample_aspect = opts.cell_aspect * sx as f32 / sy as f32;
    let view = camera::view(&scene.camera, tw, th, sample_aspect)?;
    let vp = view.view_proj.as_dmat4();
    let inv = vp.inverse();

    // Visible triangles in f64 world space, with the same culling rule.
    let mut tris = Vec::new();
    for (k, (obj, mesh)) in scene.objects.iter().zip(meshes).enumerate() {
        let model: DMat4 = model_matrix(obj, time, opts.rotate).as_dmat4();
        let nmat = DMat3::from_mat4(model).inverse().transpose();
        let nfin = nmat.is_finite();
        for &t in mesh.triangles() {
            let p = t.map(|i| model.transform_point3(mesh.positions()[i as usize].as_dvec3()));
            let face = (p[1] - p[0]).cross(p[2] - p[0]);
            let visible = match view.eye {
                Eye::At(e) => face.dot(e.as_dvec3() - p[0]) > 0.0,
                Eye::Along(d) => face.dot(d.as_dvec3()) < 0.0,
            };
            let Some(face) = face.try_normalize().filter(|_| visible) else {
                continue;
            };
            let vn = |i: u32| {
                let v = mesh
                    .normals()
                    .get(i as usize)
                    .copied()
                    .unwrap_or(Vec3::ZERO)
                    .as_dvec3();
                if mesh.smooth && nfin {
                    (nmat * v).try_normalize().unwrap_or(face)
                } else {
                    face
                }
            };
            tris.push(Tri {
                p,
                n: t.map(vn),
                face,
                object: k,
            });
        }
    }

    // Bin by tile (one sample position = n × n samples).
    let (cols, rows) = (width * sx, height * sy);
    let mut bins: Vec<Vec<u32>> = vec![Vec::new(); (cols * rows) as usize];
    for (i, t) in tris.iter().enumerate() {
        let clip: Vec<DVec4> = t.p.iter().map(|p| vp * p.extend(1.0)).collect();
        let (mut x0, mut x1, mut y0, mut y1) = (0, cols - 1, 0, rows - 1);
        if clip.iter().all(|c| c.w > 0.0) {
            let s: Vec<(f64, f64)> = clip
                .iter()
                .map(|c| {
                    (
                        (c.x / c.w + 1.0) * 0.5 * f64::from(cols),
                        (1.0 - c.y / c.w) * 0.5 * f64::from(rows),
                    )
                })
                .collect();
            let (lo_x, hi_x) = s
                .iter()
                .fold((f64::MAX, f64::MIN), |a, p| (a.0.min(p.0), a.1.max(p.0)));
            let (lo_y, hi_y) = s
                .iter()
                .fold((f64::MAX, f64::MIN), |a, p| (a.0.min(p.1), a.1.max(p.1)));
            if hi_x < 0.0 || hi_y < 0.0 || lo_x >= f64::from(cols) || lo_y >= f64::from(rows) {
                continue;
            }
            x0 = lo_x.floor().max(0.0) as u32;
            y0 = lo_y.floor().max(0.0) as u32;
            x1 = (hi_x.floor() as u32).min(cols - 1);
            y1 = (hi_y.floor() as u32).min(rows - 1);
        }
        for by in y0..=y1 {
            for bx in x0..=x1 {
                bins[(by * cols + bx) as usize].push(i as u32);
            }
        }
    }

    let eye = match view.eye {
        Eye::At(e) => Some(e.as_dvec3()),
        Eye::Along(_) => None,
    };
    for y in 0..th {
        for x in 0..tw {
            let bin = &bins[((y / n) * cols + x / n) as usize];
            if bin.is_empty() {
                continue;
            }
            let ndc_x = (f64::from(x) + 0.5) / f64::from(tw) * 2.0 - 1.0;
            let ndc_y = 1.0 - (f64::from(y) + 0.5) / f64::from(th) * 2.0;
            let near = inv.project_point3(DVec3::new(ndc_x, ndc_y, 0.0));
            let far = inv.project_point3(DVec3::new(ndc_x, ndc_y, 1.0));
            let (o, dir) = (near, (far - near).normalize());
            let max_t = (far - near).length();
            let mut best: Option<(f64, u32, f64, f64)> = None;
            for &i in bin {
                if let Some((t, u, v)) = intersect(o, dir, &tris[i as usize].p)
                    && t <= max_t
                    && best.is_none_or(|b| t < b.0)
                {
                    best = Some((t, i, u, v));
                }
            }
            let Some((t, i, u, v)) = best else { continue };
            let tri = &tris[i as usize];
            let hit = o + dir * t;
            let w0 = 1.0 - u - v;
            let nrm = (tri.n[0] * w0 + tri.n[1] * u + tri.n[2] * v)
                .try_normalize()
                .unwrap_or(tri.face);
            let to_eye = match eye {
                Some(e) => (e - hit).try_normalize().unwrap_or(nrm),
                None => -dir,
            };
            let obj = &scene.objects[tri.object];
            let c = phong(&scene.light, &obj.material, opts.terms, hit, nrm, to_eye);
            let k = target.index(x, y);
            target.color[k] = c.as_vec3();
            target.covered[k] = true;
        }
    }
    let mut grid = Grid::new(width, height);
    blit(&target, opts.blit, n, &opts.ramp, &mut grid);
    Ok(grid)
}

/// How far a grid is from the reference, where the user sees it.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize)]
pub struct CellError {
    /// Mean absolute luma difference over all cells.
    pub luma_mae: f64,
    /// Largest absolute luma difference.
    pub luma_max: f64,
    /// Fraction of cells whose glyph differs (0..1).
    pub glyph_mismatch: f64,
}

/// Compare `grid` with `reference` cell by cell.
#[must_use]
pub fn compare(grid: &Grid, reference: &Grid) -> CellError {
    let n = grid.cells.len().max(1) as f64;
    let mut e = CellError::default();
    for i in 0..grid.cells.len().min(reference.cells.len()) {
        let d = f64::from((grid.luma[i] - reference.luma[i]).abs());
        e.luma_mae += d;
        e.luma_max = e.luma_max.max(d);
        if grid.cells[i].ch != reference.cells[i].ch {
            e.glyph_mismatch += 1.0;
        }
    }
    e.luma_mae /= n;
    e.glyph_mismatch /= n;
    e
}
