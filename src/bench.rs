//! `cellrast bench`: what accuracy costs in time.
//!
//! Input: benchmark scenes (built in, or the user's `--scene`/`--mesh`)
//! and a grid size. Output: for every raster × shading × `--aa` setting the
//! median render time per frame (single thread, after a warm-up) and its
//! error against the [`reference`](mod@crate::reference) renderer on the cell
//! grid; plus what each effect the plan skips would cost if forced on.
//! [`report`] formats the result as a table with a scatter plot, CSV or
//! JSON. With `--frames N` it times one setup instead (render and encode
//! separately, and the render's CPU time: [`cpu`]), for comparisons with
//! other renderers.

pub mod cpu;
pub mod report;
mod savings;
mod single;

use savings::plan_savings;
pub use savings::{SAVINGS_SIZE, Saving};
pub use single::{Single, run_single};

use std::io::{IsTerminal, Write};
use std::time::Instant;

use crate::cells::blit::Blit;
use crate::error::Error;
use crate::mesh::Mesh;
use crate::pipeline::{RenderOptions, Renderer};
use crate::raster::RasterMode;
use crate::reference::{self, CellError};
use crate::scene::{Camera, Material, Object, Scene};
use crate::shade::Shading;

/// One scene of the grid.
#[derive(Clone, Debug)]
pub struct BenchScene {
    /// Short name for the table.
    pub name: String,
    /// The scene.
    pub scene: Scene,
    /// Its meshes.
    pub meshes: Vec<Mesh>,
}

/// The built-in scenes: a cube with a sharp highlight on flat faces, a
/// coarse smooth sphere (where Gouraud misses highlights), a thin torus
/// (slivers and small triangles).
pub fn builtin_scenes() -> Result<Vec<BenchScene>, Error> {
    let make = |name: &str, mesh: &str, rotation: [f32; 3], shininess: f32, distance: f32| {
        let scene = Scene {
            camera: Camera {
                position: [0.0, 0.0, distance],
                ..Camera::default()
            },
            objects: vec![Object {
                mesh: mesh.into(),
                rotation,
                material: Material {
                    shininess,
                    ..Material::default()
                },
                ..Object::default()
            }],
            ..Scene::default()
        };
        let meshes = scene.load_meshes()?;
        Ok::<_, Error>(BenchScene {
            name: name.into(),
            scene,
            meshes,
        })
    };
    Ok(vec![
        make("cube", "cube", [25.0, 35.0, 0.0], 64.0, 4.5)?,
        make("sphere", "sphere:12x6", [0.0, 10.0, 0.0], 48.0, 3.2)?,
        make("torus", "torus:48x12", [60.0, 0.0, 0.0], 32.0, 2.6)?,
    ])
}

/// A scene the plan can simplify a lot: a matte (ks = 0) smooth sphere
/// in parallel light under an orthographic camera. Only for the savings.
pub fn plan_scene() -> Result<BenchScene, Error> {
    use crate::scene::{Light, LightKind, Projection};
    let scene = Scene {
        camera: Camera {
            projection: Projection::Orthographic,
            height: 2.4,
            ..Camera::default()
        },
        light: Light {
            kind: LightKind::Directional,
            ..Light::default()
        },
        objects: vec![Object {
            mesh: "sphere:48x24".into(),
            material: Material {
                specular: [0.0; 3],
                ..Material::default()
            },
            ..Object::default()
        }],
        ..Scene::default()
    };
    let meshes = scene.load_meshes()?;
    Ok(BenchScene {
        name: "matte".into(),
        scene,
        meshes,
    })
}

/// A measured figure in JSON: six decimals, which is finer than any
/// timing here is repeatable and keeps `0.0204` from reading
/// `0.020400000000000001`.
pub(crate) fn six_decimals<S: serde::Serializer>(v: &f64, s: S) -> Result<S::Ok, S::Error> {
    s.serialize_f64((v * 1e6).round() / 1e6)
}

/// [`six_decimals`] for a figure that may be missing (`null`).
pub(crate) fn six_decimals_opt<S: serde::Serializer>(v: &Option<f64>, s: S) -> Result<S::Ok, S::Error> {
    match v {
        Some(v) => six_decimals(v, s),
        None => s.serialize_none(),
    }
}

/// One measured setting.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Row {
    /// Scene name.
    pub scene: String,
    /// Rasterizer.
    pub raster: RasterMode,
    /// Shading mode.
    pub shading: Shading,
    /// Samples per sample position per axis.
    pub aa: u32,
    /// Median render time per frame.
    #[serde(serialize_with = "six_decimals")]
    pub ms_per_frame: f64,
    /// Mean absolute luma difference from the reference.
    #[serde(serialize_with = "six_decimals")]
    pub luma_mae: f64,
    /// Largest luma difference.
    #[serde(serialize_with = "six_decimals")]
    pub luma_max: f64,
    /// Fraction of cells with another glyph than the reference's.
    #[serde(serialize_with = "six_decimals")]
    pub glyph_mismatch: f64,
    /// No other setting of this scene is both faster and closer (by the
    /// blitter's [`Ranking`]).
    pub pareto: bool,
}

/// The whole grid.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Report {
    /// Grid size in cells.
    pub size: (u32, u32),
    /// The blitter.
    pub blit: Blit,
    /// Every setting.
    pub rows: Vec<Row>,
    /// Plan savings.
    pub savings: Vec<Saving>,
}

/// How much work a run does.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Effort {
    /// Untimed frames first.
    pub warmup: u32,
    /// Timed frames (the median is reported).
    pub frames: u32,
    /// Animation times at which the error is measured.
    pub error_times: &'static [f32],
}

impl Effort {
    /// `--quick`: 40 timed frames a setting and one error time (about a
    /// second at the default size and scenes on a 2-core machine; the
    /// f64 reference grows with the cells and the mesh: 400×400 cells
    /// take over a minute).
    pub const QUICK: Effort = Effort {
        warmup: 5,
        frames: 40,
        error_times: &[0.0],
    };
    /// The full run: well under a minute here.
    pub const FULL: Effort = Effort {
        warmup: 30,
        frames: 600,
        error_times: &[0.0, 0.4, 0.9],
    };
}

/// The animation clock of the timed frames.
const FPS: f32 = 60.0;

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    if v.is_empty() { 0.0 } else { v[v.len() / 2] }
}

/// Median ms per frame of rendering `frames` frames after `warmup`.
pub fn time_render(
    s: &BenchScene,
    opts: &RenderOptions,
    size: (u32, u32),
    effort: &Effort,
) -> Result<f64, Error> {
    let mut r = Renderer::new(size.0, size.1, opts)?;
    for i in 0..effort.warmup {
        r.render(&s.scene, &s.meshes, i as f32 / FPS, opts)?;
    }
    let mut times = Vec::with_capacity(effort.frames as usize);
    for i in 0..effort.frames {
        let t0 = Instant::now();
        r.render(&s.scene, &s.meshes, i as f32 / FPS, opts)?;
        times.push(t0.elapsed().as_secs_f64() * 1e3);
    }
    Ok(median(times))
}

/// Mean error over the effort's times against precomputed references.
fn error(
    s: &BenchScene,
    opts: &RenderOptions,
    size: (u32, u32),
    at: &[f32],
    refs: &[crate::cells::Grid],
) -> Result<CellError, Error> {
    let mut r = Renderer::new(size.0, size.1, opts)?;
    let mut sum = CellError::default();
    let times = refs.len().max(1) as f64;
    for (&t, reference) in at.iter().zip(refs) {
        r.render(&s.scene, &s.meshes, t, opts)?;
        let e = reference::compare(r.grid(), reference);
        sum.luma_mae += e.luma_mae / times;
        sum.luma_max = sum.luma_max.max(e.luma_max);
        sum.glyph_mismatch += e.glyph_mismatch / times;
    }
    Ok(sum)
}

/// Run the accuracy/time grid.
pub fn run_grid(
    scenes: &[BenchScene],
    base: &RenderOptions,
    size: (u32, u32),
    effort: &Effort,
    only: Only,
) -> Result<Report, Error> {
    let progress = std::io::stderr().is_terminal();
    if base.blit == Blit::Overdraw {
        return Err(Error::invalid(
            "--blit",
            "bench measures shading error, and overdraw cells show fragment counts (use ramp, half or braille; --frames times any blitter)",
        ));
    }
    let settings = only.settings()?;
    let total = scenes.len() * settings.len();
    let mut rows = Vec::new();
    let mut savings = Vec::new();
    for (si, s) in scenes.iter().enumerate() {
        let ref_opts = RenderOptions {
            shading: Shading::Phong,
            ..base.clone()
        };
        if progress {
            // The reference is most of a large run's time: say so.
            let _ = write!(
                std::io::stderr(),
                "\r\x1b[K[{}/{total}] {}: the f64 reference, {} time(s) of {}x{} cells…",
                si * settings.len() + 1,
                s.name,
                effort.error_times.len(),
                size.0,
                size.1
            );
        }
        let refs = effort.error_times[..]
            .iter()
            .map(|&t| {
                reference::render(
                    &s.scene,
                    &s.meshes,
                    t,
                    &ref_opts,
                    size.0,
                    size.1,
                    reference::SAMPLES,
                )
            })
            .collect::<Result<Vec<_>, _>>()?;
        for (k, &(raster, shading, aa)) in settings.iter().enumerate() {
            if progress {
                // Progress only: a stderr that cannot be written is ignored.
                let _ = write!(
                    std::io::stderr(),
                    "\r\x1b[K[{}/{total}] {} {} {} aa {aa}",
                    si * settings.len() + k + 1,
                    s.name,
                    raster.name(),
                    shading.name()
                );
            }
            let opts = RenderOptions {
                raster,
                shading,
                aa,
                ..base.clone()
            };
            let ms = time_render(s, &opts, size, effort)?;
            let e = error(s, &opts, size, effort.error_times, &refs)?;
            rows.push(Row {
                scene: s.name.clone(),
                raster,
                shading,
                aa,
                ms_per_frame: ms,
                luma_mae: e.luma_mae,
                luma_max: e.luma_max,
                glyph_mismatch: e.glyph_mismatch,
                pareto: false,
            });
        }
        savings.extend(plan_savings(s, base, effort)?);
    }
    if scenes.len() > 1 {
        savings.extend(plan_savings(&plan_scene()?, base, effort)?);
    }
    if progress {
        let _ = write!(std::io::stderr(), "\r\x1b[K");
    }
    mark_pareto(&mut rows, Ranking::for_blit(base.blit));
    Ok(Report {
        size,
        blit: base.blit,
        rows,
        savings,
    })
}

/// The part of the grid to run: each axis given (`--raster`, `--shading`,
/// `--aa`) is held at that value; the others take all theirs.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Only {
    /// One rasterizer, or both.
    pub raster: Option<RasterMode>,
    /// One shading, or flat, Gouraud and Phong.
    pub shading: Option<Shading>,
    /// One anti-aliasing factor, or 1, 2 and 4.
    pub aa: Option<u32>,
}

impl Only {
    /// The settings, rasterizer by shading by `aa`. Wireframe has no
    /// shading to measure and is refused.
    pub fn settings(self) -> Result<Vec<(RasterMode, Shading, u32)>, Error> {
        if self.shading == Some(Shading::Wireframe) {
            return Err(Error::invalid(
                "--shading",
                "bench measures lit surfaces: wireframe has no shading error (use flat, gouraud or phong)",
            ));
        }
        let mut settings = Vec::new();
        for r in [RasterMode::Scanline, RasterMode::Exact] {
            for s in [Shading::Flat, Shading::Gouraud, Shading::Phong] {
                for aa in [1, 2, 4] {
                    if self.raster.is_none_or(|o| o == r)
                        && self.shading.is_none_or(|o| o == s)
                        && self.aa.is_none_or(|o| o == aa)
                    {
                        settings.push((r, s, aa));
                    }
                }
            }
        }
        Ok(settings)
    }
}

/// Which error ranks the settings: the one a blitter's cells show.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Ranking {
    /// Glyph mismatch, ties broken by luma MAE: a ramp's glyph is its luma.
    Glyphs,
    /// Luma MAE, ties broken by glyph mismatch: half-block and Braille
    /// glyphs show only coverage, which rewards fat edges.
    Luma,
}

impl Ranking {
    /// The ranking for a blitter.
    #[must_use]
    pub fn for_blit(blit: Blit) -> Self {
        match blit {
            Blit::Ramp => Ranking::Glyphs,
            _ => Ranking::Luma,
        }
    }

    /// A row's error, in this ranking's order.
    #[must_use]
    pub fn error(self, r: &Row) -> (f64, f64) {
        match self {
            Ranking::Glyphs => (r.glyph_mismatch, r.luma_mae),
            Ranking::Luma => (r.luma_mae, r.glyph_mismatch),
        }
    }
}

/// Mark, per scene, the settings no other setting beats on both time and
/// error (as `ranking` orders it).
pub fn mark_pareto(rows: &mut [Row], ranking: Ranking) {
    let err = |r: &Row| ranking.error(r);
    let snapshot = rows.to_vec();
    for r in rows.iter_mut() {
        r.pareto = !snapshot.iter().any(|o| {
            o.scene == r.scene
                && o.ms_per_frame <= r.ms_per_frame
                && err(o) <= err(r)
                && (o.ms_per_frame < r.ms_per_frame || err(o) < err(r))
        });
    }
}

/// Write `s` to stdout (a closed pipe is the caller's success).
pub fn print(out: &mut dyn Write, s: &str) -> Result<(), Error> {
    out.write_all(s.as_bytes())?;
    out.flush()?;
    Ok(())
}
