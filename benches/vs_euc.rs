//! cellrast against the `euc` software renderer (0.5.3), on the same work.
//!
//! Both renderers draw, single thread, 100 frames of one object each:
//!
//! - meshes: the UV sphere of radius 1 with 200 slices × 100 stacks (seam
//!   vertices duplicated, degenerate pole triangles dropped: 39,600
//!   triangles, `--mesh sphere:200x100`), the torus of radii 0.7 / 0.3 with
//!   256 × 128 segments (65,536 triangles, `--mesh torus:256x128`) and the
//!   classic cube (12 triangles). euc gets the very positions, normals and
//!   indices of the cellrast meshes; the hard-edged cube, whose cellrast
//!   mesh has no vertex normals, is handed to euc with its vertices split
//!   per triangle and each carrying its face normal, which is what cellrast
//!   shades it with.
//! - camera at (0, 0, 3) looking at the origin, fov_y 60°, near 0.1, far
//!   100, square samples; the object turned by rotY(t)·rotX(t) with
//!   t = 2π·i/100 in frame i = 0..99.
//! - one directional light travelling along −(1, 1, 1) (L = normalize(1, 1,
//!   1)), per-sample Phong `c ⊗ (ka + kd·max(N·L, 0) + ks·max(R·V, 0)^α)`
//!   with c = (0.25, 0.5, 1.0), ka 0.15, kd 0.8, ks 0.5, α 32 and V towards
//!   the eye per sample; z-buffer and back-face culling on; colour and depth
//!   cleared every frame.
//! - sample grids 160×96 (cellrast `--size 160x48 --blit half`) and 640×480
//!   (`--size 640x240 --blit half`).
//!
//! cellrast is timed through its public API, `Renderer::render`: transform,
//! cull, clip, raster, shade and blit into cells (no terminal encoding),
//! with the depth test forced on (`Force::depth_test`) although its plan
//! would skip it for the convex sphere and cube. euc draws into an RGBA
//! `u32` `Buffer2d` with a `Buffer2d<f32>` depth buffer through a `Pipeline`
//! whose vertex shader transforms position and normal and whose fragment
//! shader evaluates the same Phong model. (euc runs its vertex shader for
//! each corner of each triangle; that is how it works, not a handicap added
//! here.)
//!
//! Run it with `cargo bench --bench vs_euc` (a few minutes). First it
//! compares the two images of every case at frames 0 and 17: samples
//! covered by each renderer and by both, mean colours, and the mean colour
//! difference where both covered a sample. Then it runs one Criterion group
//! per scene and grid (`sphere_160x96`, …) with the functions `euc` and
//! `cellrast`, each iteration rendering all 100 frames (throughput: 100
//! elements, so the reported rate is frames per second). At the end it
//! prints a table of the median ms per frame of five timed pairs of runs
//! of the 100 frames (`std::time::Instant`; `VS_EUC_RUNS=N` for another
//! odd number), the two renderers back to back in each pair and taking
//! turns to go first, with the ratio cellrast / euc as the median of the
//! pairs' ratios and their range; the column `cpu` is the median of the
//! same pairs' ratios by CPU time (`cellrast::bench::cpu`: the thread's
//! run time, which leaves out the time the host of a virtual machine took
//! away). The target is cellrast ≤ 1/5 of euc's time per frame.
//!
//! `cargo bench --bench vs_euc -- --quick` shortens the Criterion part,
//! `cargo bench --bench vs_euc -- torus` runs only the matching groups (the
//! table is always complete), and `VS_EUC_TABLE_ONLY=1 cargo bench --bench
//! vs_euc` skips Criterion and prints only the comparison and the table.
//! Under `cargo test --benches` only the comparison and Criterion's
//! one-iteration test run happen.

use std::hint::black_box;
use std::time::{Duration, Instant};

use criterion::{Criterion, SamplingMode, Throughput};
use euc::buffer::Buffer2d;
use euc::rasterizer::{BackfaceCullingEnabled, Triangles};
use euc::{Interpolate, Pipeline, Target as _};
use glam::{Mat3, Mat4, Vec3};

use cellrast::bench::cpu;
use cellrast::cells::blit::Blit;
use cellrast::mesh::{Mesh, builtin};
use cellrast::pipeline::{RenderOptions, Renderer};
use cellrast::plan::Force;
use cellrast::scene::{Camera, Light, LightKind, Material, Object, Scene};
use cellrast::shade::Shading;

/// Frames per iteration: one full turn.
const FRAMES: u32 = 100;
/// Timed pairs of runs of [`FRAMES`] frames for the table, unless
/// `VS_EUC_RUNS` says otherwise (the medians are shown).
const RUNS: usize = 5;
/// The target: cellrast's time per frame at most this fraction of euc's.
const TARGET_RATIO: f64 = 0.2;
/// The cube at 160×96 has a target of its own as well: at most this many
/// ms per frame.
const CUBE_160_MS: f64 = 0.02;

const EYE: [f32; 3] = [0.0, 0.0, 3.0];
const FOV_Y_DEG: f32 = 60.0;
const NEAR: f32 = 0.1;
const FAR: f32 = 100.0;
/// The way the light travels; L = normalize(−LIGHT_DIRECTION).
const LIGHT_DIRECTION: [f32; 3] = [-1.0, -1.0, -1.0];
const COLOR: [f32; 3] = [0.25, 0.5, 1.0];
const KA: f32 = 0.15;
const KD: f32 = 0.8;
const KS: f32 = 0.5;
const SHININESS: f32 = 32.0;

/// Sample grids (width, height); cellrast's half blitter puts two samples
/// in a cell, one above the other.
const GRIDS: [(u32, u32); 2] = [(160, 96), (640, 480)];

/// euc's clear colour (and "not covered").
const BACKGROUND: u32 = 0;

/// The rotation angle of frame `i`, radians.
fn angle(i: u32) -> f32 {
    std::f32::consts::TAU * i as f32 / FRAMES as f32
}

// ---------------------------------------------------------------- euc ---

/// A mesh in the form euc draws: vertex arrays and a flat index list, three
/// indices per triangle.
struct EucMesh {
    positions: Vec<Vec3>,
    normals: Vec<Vec3>,
    indices: Vec<u32>,
}

impl EucMesh {
    /// The same geometry as a cellrast mesh. Smooth meshes keep their
    /// vertices, normals and indices; a hard-edged one (the cube: cellrast
    /// shades it with face normals) gets three vertices per triangle, each
    /// with the triangle's face normal.
    fn from_cellrast(m: &Mesh) -> Self {
        if m.smooth {
            return EucMesh {
                positions: m.positions().to_vec(),
                normals: m.normals().to_vec(),
                indices: m.triangles().iter().flatten().copied().collect(),
            };
        }
        let mut out = EucMesh {
            positions: Vec::with_capacity(3 * m.len()),
            normals: Vec::with_capacity(3 * m.len()),
            indices: Vec::with_capacity(3 * m.len()),
        };
        for &t in m.triangles() {
            let n = m.face_normal(t).normalize_or_zero();
            for i in t {
                out.indices.push(out.positions.len() as u32);
                out.positions.push(m.positions()[i as usize]);
                out.normals.push(n);
            }
        }
        out
    }
}

/// What euc's vertex shader hands to the fragment shader.
#[derive(Clone, Copy)]
struct Varying {
    world: Vec3,
    normal: Vec3,
}

impl Interpolate for Varying {
    #[inline(always)]
    fn lerp2(a: Self, b: Self, x: f32, y: f32) -> Self {
        Varying {
            world: a.world * x + b.world * y,
            normal: a.normal * x + b.normal * y,
        }
    }

    #[inline(always)]
    fn lerp3(a: Self, b: Self, c: Self, x: f32, y: f32, z: f32) -> Self {
        Varying {
            world: a.world * x + b.world * y + c.world * z,
            normal: a.normal * x + b.normal * y + c.normal * z,
        }
    }
}

/// One frame's uniforms and the mesh: a per-sample Phong pipeline.
struct PhongPipeline<'a> {
    mvp: Mat4,
    model: Mat4,
    normal_matrix: Mat3,
    positions: &'a [Vec3],
    normals: &'a [Vec3],
    eye: Vec3,
    to_light: Vec3,
}

impl Pipeline for PhongPipeline<'_> {
    type Vertex = u32;
    type VsOut = Varying;
    type Pixel = u32;

    #[inline(always)]
    fn vert(&self, &i: &u32) -> ([f32; 4], Varying) {
        let p = self.positions[i as usize];
        let clip = self.mvp * p.extend(1.0);
        (
            clip.to_array(),
            Varying {
                world: self.model.transform_point3(p),
                normal: self.normal_matrix * self.normals[i as usize],
            },
        )
    }

    #[inline(always)]
    fn frag(&self, v: &Varying) -> u32 {
        let n = v.normal.normalize_or_zero();
        let l = self.to_light;
        let mut sum = KA;
        let ndl = n.dot(l);
        if ndl > 0.0 {
            let r = 2.0 * ndl * n - l;
            let to_eye = (self.eye - v.world).normalize_or_zero();
            let rv = r.dot(to_eye).clamp(0.0, 1.0);
            sum += KD * ndl + KS * rv.powf(SHININESS);
        }
        let c = (Vec3::from(COLOR) * sum).clamp(Vec3::ZERO, Vec3::ONE);
        let byte = |x: f32| (x * 255.0 + 0.5) as u32;
        byte(c.x) | byte(c.y) << 8 | byte(c.z) << 16 | 0xff << 24
    }
}

/// The camera of the work, shared by both renderers.
fn camera() -> Camera {
    Camera {
        position: EYE,
        target: [0.0; 3],
        up: [0.0, 1.0, 0.0],
        fov_y: FOV_Y_DEG,
        near: NEAR,
        far: FAR,
        ..Camera::default()
    }
}

/// euc with its buffers, camera and mesh.
struct EucRenderer {
    color: Buffer2d<u32>,
    depth: Buffer2d<f32>,
    view_proj: Mat4,
    mesh: EucMesh,
}

impl EucRenderer {
    fn new(mesh: &Mesh, (w, h): (u32, u32)) -> Self {
        // cellrast's own camera matrix (square samples): both renderers
        // transform by the very same matrix.
        let view = cellrast::camera::view(&camera(), w, h, 1.0).expect("a valid camera");
        EucRenderer {
            color: Buffer2d::new([w as usize, h as usize], BACKGROUND),
            depth: Buffer2d::new([w as usize, h as usize], 1.0),
            view_proj: view.view_proj,
            mesh: EucMesh::from_cellrast(mesh),
        }
    }

    /// Clear both buffers and draw frame `i`.
    fn frame(&mut self, i: u32) {
        self.color.clear(BACKGROUND);
        self.depth.clear(1.0);
        let a = angle(i);
        let model = Mat4::from_rotation_y(a) * Mat4::from_rotation_x(a);
        let pipeline = PhongPipeline {
            mvp: self.view_proj * model,
            model,
            normal_matrix: Mat3::from_mat4(model).inverse().transpose(),
            positions: &self.mesh.positions,
            normals: &self.mesh.normals,
            eye: Vec3::from(EYE),
            to_light: (-Vec3::from(LIGHT_DIRECTION)).normalize(),
        };
        pipeline.draw::<Triangles<Buffer2d<f32>, BackfaceCullingEnabled>, _>(
            &self.mesh.indices,
            &mut self.color,
            Some(&mut self.depth),
        );
    }

    /// Per sample (row-major): covered, and its colour 0..255.
    fn samples(&self) -> impl Iterator<Item = Option<[f64; 3]>> + '_ {
        self.color
            .as_ref()
            .iter()
            .map(|&p| (p != BACKGROUND).then(|| [p & 0xff, p >> 8 & 0xff, p >> 16 & 0xff].map(f64::from)))
    }
}

// ----------------------------------------------------------- cellrast ---

/// cellrast's renderer with its scene and options.
struct CellRenderer {
    scene: Scene,
    meshes: Vec<Mesh>,
    opts: RenderOptions,
    renderer: Renderer,
}

impl CellRenderer {
    fn new(spec: &str, mesh: &Mesh, (w, h): (u32, u32)) -> Self {
        let scene = Scene {
            camera: camera(),
            light: Light {
                kind: LightKind::Directional,
                direction: LIGHT_DIRECTION,
                ambient: [1.0; 3],
                diffuse: [1.0; 3],
                specular: [1.0; 3],
                ..Light::default()
            },
            objects: vec![Object {
                mesh: spec.into(),
                rotation: [0.0; 3],
                scale: 1.0,
                spin: [0.0; 3],
                material: Material {
                    color: COLOR,
                    ambient: [KA; 3],
                    diffuse: [KD; 3],
                    specular: [KS; 3],
                    shininess: SHININESS,
                },
                ..Object::default()
            }],
            ..Scene::default()
        };
        let opts = RenderOptions {
            shading: Shading::Phong,
            blit: Blit::Half,
            aa: 1,
            // Square samples: 2:1 cells, two samples per cell vertically.
            cell_aspect: 2.0,
            force: Force {
                depth_test: true,
                ..Force::default()
            },
            ..RenderOptions::default()
        };
        let (sx, sy) = Blit::Half.samples_per_cell();
        // Cells, as the terminal takes them (not the JSON frames' values).
        let renderer = Renderer::new(w / sx, h / sy, &opts)
            .expect("renderer")
            .without_cell_values();
        CellRenderer {
            scene,
            meshes: vec![mesh.clone()],
            opts,
            renderer,
        }
    }

    /// Draw frame `i`: rotate = [t, t, 0] degrees (X, then Y) is Ry(t)·Rx(t).
    fn frame(&mut self, i: u32) {
        let deg = angle(i).to_degrees();
        self.opts.rotate = [deg, deg, 0.0];
        let info = self
            .renderer
            .render(&self.scene, &self.meshes, 0.0, &self.opts)
            .expect("render");
        black_box(info);
    }

    /// Per sample (row-major): covered, and its colour 0..255.
    fn samples(&self) -> impl Iterator<Item = Option<[f64; 3]>> + '_ {
        let t = self.renderer.target();
        t.covered
            .iter()
            .zip(&t.color)
            .map(|(&c, rgb)| c.then(|| rgb.to_array().map(|x| f64::from(x.clamp(0.0, 1.0)) * 255.0)))
    }
}

// ------------------------------------------------------------ harness ---

/// One scene at one grid size, both renderers.
struct Case {
    scene: &'static str,
    grid: (u32, u32),
    triangles: usize,
    euc: EucRenderer,
    cellrast: CellRenderer,
}

impl Case {
    fn name(&self) -> String {
        format!("{}_{}x{}", self.scene, self.grid.0, self.grid.1)
    }
}

fn cases() -> Vec<Case> {
    let meshes = [
        (
            "sphere",
            "sphere:200x100",
            builtin::sphere(200, 100).expect("sphere"),
            39_600,
        ),
        (
            "torus",
            "torus:256x128",
            builtin::torus(256, 128).expect("torus"),
            65_536,
        ),
        ("cube", "cube", builtin::cube(), 12),
    ];
    let mut out = Vec::new();
    for (scene, spec, mesh, expected) in &meshes {
        assert_eq!(mesh.len(), *expected, "{scene}: triangle count");
        for grid in GRIDS {
            out.push(Case {
                scene,
                grid,
                triangles: mesh.len(),
                euc: EucRenderer::new(mesh, grid),
                cellrast: CellRenderer::new(spec, mesh, grid),
            });
        }
    }
    out
}

/// Frames the images are compared at: the first (the torus face-on) and
/// one at 61° about X and Y, where the torus hides parts of itself.
const CHECK_FRAMES: [u32; 2] = [0, 17];

/// Both renderers' images compared: samples covered by each and by both,
/// the mean colour of each, and the mean largest channel difference where
/// both covered a sample. Panics if the coverage differs by more than 10%
/// at 640×480 (at 160×96 a silhouette is a large part of a small image).
fn check(cases: &mut [Case]) {
    println!(
        "images: samples covered (mean colour of the covered samples, 0..255); \
         |Δrgb|: mean largest channel difference where both covered"
    );
    println!(
        "  {:<16} {:>5} {:>26} {:>26} {:>9} {:>8} {:>7}",
        "case", "frame", "euc", "cellrast", "both", "Δ", "|Δrgb|"
    );
    for c in cases.iter_mut() {
        for frame in CHECK_FRAMES {
            c.euc.frame(frame);
            c.cellrast.frame(frame);
            let (mut ne, mut nc, mut both) = (0u64, 0u64, 0u64);
            let (mut se, mut sc, mut dist) = ([0.0; 3], [0.0; 3], 0.0);
            for (e, k) in c.euc.samples().zip(c.cellrast.samples()) {
                if let Some(e) = e {
                    ne += 1;
                    (0..3).for_each(|j| se[j] += e[j]);
                }
                if let Some(k) = k {
                    nc += 1;
                    (0..3).for_each(|j| sc[j] += k[j]);
                }
                if let (Some(e), Some(k)) = (e, k) {
                    both += 1;
                    dist += (0..3).map(|j| (e[j] - k[j]).abs()).fold(0.0, f64::max);
                }
            }
            let mean = |s: [f64; 3], n: u64| s.map(|x| x / n.max(1) as f64);
            let fmt = |n: u64, m: [f64; 3]| format!("{n} ({:.0}, {:.0}, {:.0})", m[0], m[1], m[2]);
            let diff = (nc as f64 - ne as f64) / ne.max(1) as f64;
            println!(
                "  {:<16} {:>5} {:>26} {:>26} {:>9} {:>+7.2}% {:>7.2}",
                c.name(),
                frame,
                fmt(ne, mean(se, ne)),
                fmt(nc, mean(sc, nc)),
                both,
                diff * 100.0,
                dist / both.max(1) as f64
            );
            assert!(ne > 0 && nc > 0, "{} frame {frame}: an empty image", c.name());
            if c.grid == (640, 480) {
                assert!(
                    diff.abs() <= 0.10,
                    "{} frame {frame}: coverage differs by {:.1}%",
                    c.name(),
                    diff * 100.0
                );
            }
        }
    }
    println!();
}

fn run_euc(c: &mut Case) {
    for i in 0..FRAMES {
        c.euc.frame(i);
    }
    black_box(c.euc.color.as_ref());
}

fn run_cellrast(c: &mut Case) {
    for i in 0..FRAMES {
        c.cellrast.frame(i);
    }
    black_box(c.cellrast.renderer.grid());
}

fn criterion_groups(cases: &mut [Case]) {
    let mut crit = Criterion::default()
        .sample_size(10)
        .warm_up_time(Duration::from_secs(1))
        .measurement_time(Duration::from_secs(5))
        .configure_from_args();
    for c in cases.iter_mut() {
        let name = c.name();
        let mut g = crit.benchmark_group(name);
        // One iteration is 100 frames (up to seconds for euc at 640×480):
        // the same iteration count in every sample keeps the run short.
        g.sampling_mode(SamplingMode::Flat)
            .throughput(Throughput::Elements(u64::from(FRAMES)));
        g.bench_function("euc", |b| b.iter(|| run_euc(c)));
        g.bench_function("cellrast", |b| b.iter(|| run_cellrast(c)));
        g.finish();
    }
    crit.final_summary();
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// For each case, [`runs`] runs of the 100 frames by each renderer in
/// pairs (which one goes first alternates, so that neither always runs
/// after the other has filled the caches), ms per frame: the median of
/// each renderer's times, and the median of the pairs' ratios with their
/// range. A pair runs back to back, so a burst of load on a shared host
/// slows both of its halves more often than one run of each.
fn table(cases: &mut [Case]) {
    let runs = runs();
    let mut rows = Vec::new();
    for c in cases.iter_mut() {
        let (mut te, mut tc) = (Vec::new(), Vec::new());
        // Per run: wall ms per frame, and CPU ms per frame (the thread's
        // run time, which leaves out what the host of a VM took away).
        let timed = |f: &mut dyn FnMut()| {
            let (c0, t0) = (cpu::thread_cpu(), Instant::now());
            f();
            let wall = t0.elapsed().as_secs_f64() * 1e3 / f64::from(FRAMES);
            (wall, cpu::ms_per(c0, cpu::thread_cpu(), FRAMES))
        };
        for r in 0..runs {
            if r % 2 == 0 {
                te.push(timed(&mut || run_euc(c)));
                tc.push(timed(&mut || run_cellrast(c)));
            } else {
                tc.push(timed(&mut || run_cellrast(c)));
                te.push(timed(&mut || run_euc(c)));
            }
        }
        let ratios: Vec<f64> = tc.iter().zip(&te).map(|(k, e)| k.0 / e.0).collect();
        let range = ratios
            .iter()
            .fold((f64::MAX, f64::MIN), |(lo, hi), &r| (lo.min(r), hi.max(r)));
        // The same pairs by CPU time, where every run has it.
        let cpu_ratios: Option<Vec<f64>> = tc.iter().zip(&te).map(|(k, e)| Some(k.1? / e.1?)).collect();
        rows.push((
            c.scene,
            c.grid,
            c.triangles,
            median(te.iter().map(|t| t.0).collect()),
            median(tc.iter().map(|t| t.0).collect()),
            median(ratios),
            range,
            cpu_ratios.map(median),
        ));
    }
    println!();
    println!(
        "vs_euc: {runs} paired runs of {FRAMES} frames, median ms per frame (single thread), \
         cellrast/euc the median of the pairs' ratios (their range after it); \
         target cellrast/euc ≤ {TARGET_RATIO} (and the cube at 160x96 ≤ {CUBE_160_MS} ms)"
    );
    println!(
        "  (cpu: the median of the same pairs' ratios of CPU time, which leaves out time the host of a \
         virtual machine took away)"
    );
    println!(
        "  {:<7} {:>8} {:>10} {:>10} {:>11} {:>13} {:>13} {:>13} {:>6}  target",
        "scene",
        "samples",
        "triangles",
        "euc ms",
        "cellrast ms",
        "cellrast/euc",
        "range",
        "euc/cellrast",
        "cpu"
    );
    for (scene, (w, h), tris, e, k, ratio, (lo, hi), cpu_ratio) in rows {
        let met = match (scene, w, h) {
            ("cube", 160, 96) if k > CUBE_160_MS => "missed (ms)",
            _ if ratio <= TARGET_RATIO => "met",
            _ => "missed",
        };
        println!(
            "  {:<7} {:>8} {:>10} {:>10.3} {:>11.3} {:>13.3} {:>13} {:>12.2}× {:>6}  {}",
            scene,
            format!("{w}x{h}"),
            tris,
            e,
            k,
            ratio,
            format!("{lo:.3}–{hi:.3}"),
            1.0 / ratio,
            cpu_ratio.map_or("–".to_string(), |r| format!("{r:.3}")),
            met
        );
    }
}

/// Timed pairs of runs for the table: `VS_EUC_RUNS` (odd, at least 1),
/// else [`RUNS`].
fn runs() -> usize {
    std::env::var("VS_EUC_RUNS")
        .ok()
        .and_then(|v| v.parse::<usize>().ok())
        .filter(|&n| n >= 1)
        .map_or(RUNS, |n| n | 1)
}

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let has = |flag: &str| {
        args.iter()
            .any(|a| a == flag || a.starts_with(&format!("{flag}=")))
    };
    let listing = has("--list");
    // As Criterion decides: benchmarks only under `cargo bench`
    // (`--bench`), a one-iteration test otherwise.
    let benchmarking = has("--bench") && !has("--test") && !listing && !has("--profile-time");
    let table_only = std::env::var_os("VS_EUC_TABLE_ONLY").is_some_and(|v| !v.is_empty() && v != "0");

    let mut cases = cases();
    if !listing {
        check(&mut cases);
    }
    if !table_only {
        criterion_groups(&mut cases);
    }
    if benchmarking || table_only {
        table(&mut cases);
    }
}
