//! Benchmarks of the pipeline, one Criterion group per stage, on realistic
//! inputs and through the public API only.
//!
//! - `line`: `raster::bresenham` over 100 pseudo-random lines of 10 to 300
//!   pixels (throughput: pixels), and `raster::bresenham_clipped` of long
//!   lines that are almost entirely off an 80×24 grid — the closed form
//!   should make them cost only their visible pixels.
//! - `fill`: `raster::Rasterizer`, `exact` and `scanline`, on a 200×120
//!   grid: a fan of 64 small triangles, one triangle covering the whole
//!   grid, and 1000 thin slivers (throughput: triangles). The span callback
//!   only sums span lengths, so this is rasterization alone.
//! - `shade`: a whole `pipeline::Renderer::render` of the default scene with
//!   `--mesh sphere:48x24` at 160×48 cells, half blocks, for each shading
//!   mode (throughput: samples shaded in the frame, where there are any).
//!   Vertex stage, culling and blitting are included; the differences
//!   between modes are the per-sample shading cost.
//! - `blit`: `cells::blit::blit` of a rendered sphere target into a 160×48
//!   grid with the ramp (aa 1), half-block (aa 1) and ramp (aa 4) blitters
//!   (throughput: cells).
//! - `encode`: `encode::diff::DiffEncoder` over 60 consecutive frames of the
//!   spinning cube at 200×60 cells, half blocks, truecolor, with colour
//!   tolerance 0 and 2 (frames rendered once beforehand; a fresh encoder per
//!   iteration, so the first frame is a full redraw; throughput: frames),
//!   plus `encode::ansi::encode` and `encode::text::encode` of one frame.
//!
//! Run all of them with `cargo bench --bench stages`, one group with e.g.
//! `cargo bench --bench stages -- fill`, and a fast smoke run with
//! `cargo bench --bench stages -- --quick`.

use std::hint::black_box;
use std::time::Duration;

use criterion::{
    BenchmarkGroup, Criterion, Throughput, criterion_group, criterion_main, measurement::WallTime,
};
use glam::{IVec2, Vec2};

use cellrast::cells::Grid;
use cellrast::cells::blit::{Blit, blit};
use cellrast::cells::palette::ColorMode;
use cellrast::cli::{ColorChoice, SceneArgs};
use cellrast::config::{Env, Resolved, resolve};
use cellrast::encode::diff::DiffEncoder;
use cellrast::encode::{ansi, text};
use cellrast::pipeline::Renderer;
use cellrast::raster::{RasterMode, Rasterizer, bresenham, bresenham_clipped};
use cellrast::shade::Shading;

/// A tiny deterministic LCG (Knuth's MMIX constants), so the inputs are the
/// same on every run without a `rand` dependency.
struct Lcg(u64);

impl Lcg {
    fn next_u32(&mut self) -> u32 {
        self.0 = self
            .0
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (self.0 >> 33) as u32
    }

    /// Uniform in `[0, 1)`.
    fn unit(&mut self) -> f32 {
        (self.next_u32() >> 8) as f32 / (1u32 << 23) as f32
    }

    /// Uniform in `[lo, hi)`.
    fn range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.unit()
    }
}

fn group<'a>(c: &'a mut Criterion, name: &str) -> BenchmarkGroup<'a, WallTime> {
    let mut g = c.benchmark_group(name);
    g.measurement_time(Duration::from_secs(2))
        .warm_up_time(Duration::from_millis(500))
        .sample_size(20);
    g
}

/// Resolve scene flags as the CLI would, in a fixed environment.
fn scene(args: SceneArgs) -> Resolved {
    resolve(&args, &Env::default(), false).expect("benchmark scene resolves")
}

fn sphere(shading: Shading, blit: Blit, aa: u32) -> Resolved {
    scene(SceneArgs {
        mesh: Some("sphere:48x24".into()),
        shading: Some(shading),
        blit: Some(blit),
        aa: Some(aa),
        ..Default::default()
    })
}

/// A renderer for `r` at `w × h` cells that has drawn one frame at time `t`.
fn rendered(r: &Resolved, w: u32, h: u32, t: f32) -> (Renderer, u64) {
    let mut renderer = Renderer::new(w, h, &r.opts).expect("renderer");
    let info = renderer.render(&r.scene, &r.meshes, t, &r.opts).expect("render");
    (renderer, info.stats.samples_shaded)
}

fn bench_line(c: &mut Criterion) {
    let mut g = group(c, "line");

    // 100 lines of length 10..300 in random directions, on and around a
    // 400×400 area.
    let mut rng = Lcg(0x5eed_1e55);
    let lines: Vec<(IVec2, IVec2)> = (0..100)
        .map(|_| {
            let from = Vec2::new(rng.range(0.0, 400.0), rng.range(0.0, 400.0));
            let len = rng.range(10.0, 300.0);
            let a = rng.range(0.0, std::f32::consts::TAU);
            let to = from + Vec2::from_angle(a) * len;
            (from.round().as_ivec2(), to.round().as_ivec2())
        })
        .collect();
    let pixels: u64 = lines.iter().map(|&(a, b)| bresenham(a, b).count() as u64).sum();
    g.throughput(Throughput::Elements(pixels));
    g.bench_function("bresenham/100_random", |b| {
        b.iter(|| {
            let mut acc = 0i64;
            for &(p, q) in black_box(&lines) {
                for px in bresenham(p, q) {
                    acc = acc.wrapping_add(i64::from(px.x ^ px.y));
                }
            }
            black_box(acc)
        });
    });

    // Long lines mostly off an 80×24 grid: shallow ones crossing it, steep
    // ones crossing it, and ones that miss it entirely.
    let (w, h) = (80u32, 24u32);
    let mut long = Vec::new();
    for k in 0..8 {
        long.push((IVec2::new(-100_000, 3 + k), IVec2::new(100_000, 40 - 2 * k)));
        long.push((IVec2::new(10 + 7 * k, -100_000), IVec2::new(60 - 5 * k, 100_000)));
        long.push((IVec2::new(-100_000, -50 - k), IVec2::new(100_000, -30 + k)));
    }
    let visible: u64 = long
        .iter()
        .map(|&(a, b)| bresenham_clipped(a, b, w, h).count() as u64)
        .sum();
    g.throughput(Throughput::Elements(visible));
    g.bench_function("bresenham_clipped/24_long_80x24", |b| {
        b.iter(|| {
            let mut acc = 0i64;
            for &(p, q) in black_box(&long) {
                for px in bresenham_clipped(p, q, w, h) {
                    acc = acc.wrapping_add(i64::from(px.x ^ px.y));
                }
            }
            black_box(acc)
        });
    });
    g.finish();
}

fn bench_fill(c: &mut Criterion) {
    let mut g = group(c, "fill");
    let (w, h) = (200u32, 120u32);

    // (a) A fan of 64 small triangles around the grid's centre.
    let centre = Vec2::new(100.3, 60.7);
    let fan: Vec<[Vec2; 3]> = (0..64)
        .map(|i| {
            let a0 = i as f32 / 64.0 * std::f32::consts::TAU;
            let a1 = (i + 1) as f32 / 64.0 * std::f32::consts::TAU;
            let r = Vec2::new(45.0, 40.0);
            [
                centre,
                centre + Vec2::from_angle(a0) * r,
                centre + Vec2::from_angle(a1) * r,
            ]
        })
        .collect();
    // (b) One triangle whose interior covers the whole grid.
    let large = vec![[
        Vec2::new(-2.0, -2.0),
        Vec2::new(420.0, -2.0),
        Vec2::new(-2.0, 260.0),
    ]];
    // (c) 1000 slivers: 20 to 150 samples long, under one sample wide.
    let mut rng = Lcg(0xf111);
    let slivers: Vec<[Vec2; 3]> = (0..1000)
        .map(|_| {
            let a = Vec2::new(rng.range(0.0, w as f32), rng.range(0.0, h as f32));
            let dir = Vec2::from_angle(rng.range(0.0, std::f32::consts::TAU));
            let b = a + dir * rng.range(20.0, 150.0);
            let c = a.lerp(b, rng.unit()) + dir.perp() * rng.range(0.2, 0.9);
            [a, b, c]
        })
        .collect();

    for (name, tris) in [
        ("fan64", &fan),
        ("large_200x120", &large),
        ("slivers1000", &slivers),
    ] {
        g.throughput(Throughput::Elements(tris.len() as u64));
        for mode in [RasterMode::Exact, RasterMode::Scanline] {
            let mut r = Rasterizer::new(mode, w, h);
            g.bench_function(format!("{}/{name}", mode.name()), |b| {
                b.iter(|| {
                    let mut samples = 0u64;
                    for &t in black_box(tris) {
                        r.fill(t, |s| samples += u64::from(s.len));
                    }
                    black_box(samples)
                });
            });
        }
    }
    g.finish();
}

fn bench_shade(c: &mut Criterion) {
    let mut g = group(c, "shade");
    let t = 0.75;
    // Wireframe first: it may shade no samples, and a group's throughput
    // cannot be unset once set.
    for shading in Shading::ALL {
        let r = sphere(shading, Blit::Half, 1);
        let (mut renderer, samples) = rendered(&r, 160, 48, t);
        if samples > 0 {
            g.throughput(Throughput::Elements(samples));
        }
        g.bench_function(
            format!("render_sphere48x24_160x48_half/{}", shading.name()),
            |b| {
                b.iter(|| {
                    let info = renderer
                        .render(black_box(&r.scene), &r.meshes, black_box(t), &r.opts)
                        .expect("render");
                    black_box(info.stats.samples_shaded)
                });
            },
        );
    }
    g.finish();
}

fn bench_blit(c: &mut Criterion) {
    let mut g = group(c, "blit");
    let (w, h) = (160u32, 48u32);
    g.throughput(Throughput::Elements(u64::from(w * h)));
    for (name, mode, aa) in [
        ("ramp_aa1", Blit::Ramp, 1),
        ("half_aa1", Blit::Half, 1),
        ("ramp_aa4", Blit::Ramp, 4),
    ] {
        let r = sphere(Shading::Phong, mode, aa);
        let (renderer, _) = rendered(&r, w, h, 0.75);
        let target = renderer.target();
        let mut grid = Grid::new(w, h);
        g.bench_function(name, |b| {
            b.iter(|| {
                blit(black_box(target), mode, aa, &r.opts.ramp, &mut grid);
                black_box(&grid);
            });
        });
    }
    g.finish();
}

fn bench_encode(c: &mut Criterion) {
    let mut g = group(c, "encode");
    let (w, h, fps) = (200u32, 60u32, 60.0f32);
    let r = scene(SceneArgs {
        blit: Some(Blit::Half),
        color: Some(ColorChoice::Truecolor),
        shading: Some(Shading::Phong),
        rotate: Some([25.0, 0.0, 0.0]),
        ..Default::default()
    });
    let mut renderer = Renderer::new(w, h, &r.opts).expect("renderer");
    let frames: Vec<Grid> = (0..60)
        .map(|i| {
            renderer
                .render(&r.scene, &r.meshes, i as f32 / fps, &r.opts)
                .expect("render");
            renderer.grid().clone()
        })
        .collect();

    g.throughput(Throughput::Elements(frames.len() as u64));
    for tolerance in [0u8, 2] {
        g.bench_function(
            format!("diff_60_frames_200x60_half_truecolor/tol{tolerance}"),
            |b| {
                b.iter(|| {
                    let mut enc = DiffEncoder::new(ColorMode::Truecolor, tolerance);
                    let mut bytes = 0usize;
                    for f in black_box(&frames) {
                        bytes += enc.encode(f).len();
                    }
                    black_box(bytes)
                });
            },
        );
    }

    g.throughput(Throughput::Elements(1));
    let one = &frames[frames.len() / 2];
    let mut out = String::new();
    g.bench_function("ansi_1_frame_200x60_truecolor", |b| {
        b.iter(|| {
            out.clear();
            ansi::encode(black_box(one), ColorMode::Truecolor, &mut out);
            black_box(out.len())
        });
    });
    g.bench_function("text_1_frame_200x60", |b| {
        b.iter(|| {
            out.clear();
            text::encode(black_box(one), &mut out);
            black_box(out.len())
        });
    });
    g.finish();
}

criterion_group!(
    stages,
    bench_line,
    bench_fill,
    bench_shade,
    bench_blit,
    bench_encode
);
criterion_main!(stages);
