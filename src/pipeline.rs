//! One frame: transform → cull → clip → raster → shade → blit.
//!
//! Input: a [`Scene`], its [`Mesh`]es, the animation time and the
//! [`RenderOptions`]. Output: the [`Grid`] of cells (held by the
//! [`Renderer`]) and the frame's [`FrameInfo`] (counts, counters, plan).
//!
//! First, whole clusters of triangles that are certainly back-facing are
//! culled (`cull::cluster`; the filled pass only), and the vertices no
//! other cluster uses are left out. Every other mesh vertex is transformed
//! once per frame, four at a time (`vertex`: outcode, projection,
//! fixed-point position). In clusters of tiny triangles, four at a time are
//! then triaged (`triage`): most are certainly culled or certainly cover no
//! sample, and stop there. Each remaining triangle is then culled — on its
//! snapped screen area when no corner needs clipping, which settles most
//! triangles of a dense mesh in a few integer operations (`cull`,
//! [`candidates`](crate::raster::exact::candidates)), else by its
//! world-space face normal — clipped only if a corner is outside a plane
//! (`clip`), rasterized (`raster`) and shaded per sample (`fragment`) along
//! the path the [`Plan`] picks. Unclipped Phong triangles are lit in their
//! object's rigid frame (`shading::PhongSpace`), so their corners come
//! straight from the mesh. Culled triangles are kept for the
//! `--show-culled` overlays, drawn on the cells at the end (`overlay`).
//!
//! Only the rectangle of samples the last frame wrote is cleared, and only
//! it and this frame's are blitted ([`Target::dirty`]). Sample, vertex and
//! clipping buffers are reused once the first frame has sized them; per
//! frame only the plan (a dozen short reason strings) is rebuilt.

pub mod counters;
mod filled;
pub mod fragment;
pub mod overlay;
mod shading;
mod triage;
mod triangle;
pub mod vertex;

use glam::{Mat3, Mat4, Vec3};

use crate::camera::{self, View};
use crate::cells::Grid;
use crate::cells::blit::{Blit, blit_rect};
use crate::cells::ramp::Ramp;
use crate::clip::ClipVertex;
use crate::error::Error;
use crate::mesh::Mesh;
use crate::plan::{Force, Plan};
use crate::raster::{RasterMode, Rasterizer, Span};
use crate::scene::{Object, Scene};
use crate::shade::{Lighting, Shading, Terms};
use crate::target::{Rect, Target};
use counters::Counters;
pub use overlay::CulledView;
use shading::{Found, PhongSpace, TriContext};
use vertex::{Projected, Snapped};

/// Everything about how to draw, independent of the scene.
#[derive(Clone, Debug, PartialEq)]
pub struct RenderOptions {
    /// Where lighting is evaluated.
    pub shading: Shading,
    /// Which terms of the model are on.
    pub terms: Terms,
    /// Which triangle rasterizer.
    pub raster: RasterMode,
    /// How samples become cells.
    pub blit: Blit,
    /// Samples per sample position per axis (1, 2, 4).
    pub aa: u32,
    /// The glyph ramp.
    pub ramp: Ramp,
    /// Cell height / width.
    pub cell_aspect: f32,
    /// How culled triangles are shown.
    pub culled: CulledView,
    /// Extra rotation of every object, degrees X, Y, Z.
    pub rotate: [f32; 3],
    /// Effects forced on that the plan would skip.
    pub force: Force,
}

impl Default for RenderOptions {
    fn default() -> Self {
        RenderOptions {
            shading: Shading::Phong,
            terms: Terms::default(),
            raster: RasterMode::Exact,
            blit: Blit::Ramp,
            aa: 1,
            ramp: Ramp::default(),
            cell_aspect: 2.0,
            culled: CulledView::Hidden,
            rotate: [0.0; 3],
            force: Force::default(),
        }
    }
}

/// Triangle counts of one frame (DESIGN §6 `stats`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct Stats {
    /// Triangles in the scene.
    pub triangles: u64,
    /// Culled as back-facing or edge-on.
    pub culled: u64,
    /// Visible triangles that crossed a clip plane (cut or dropped).
    pub clipped: u64,
    /// Visible triangles that reached the rasterizer.
    pub drawn: u64,
    /// Samples written.
    pub samples_shaded: u64,
}

impl std::ops::AddAssign for Stats {
    fn add_assign(&mut self, o: Self) {
        // Destructured, so that a new count cannot be left out.
        let Stats {
            triangles,
            culled,
            clipped,
            drawn,
            samples_shaded,
        } = o;
        self.triangles += triangles;
        self.culled += culled;
        self.clipped += clipped;
        self.drawn += drawn;
        self.samples_shaded += samples_shaded;
    }
}

/// What a frame did.
#[derive(Clone, Debug, PartialEq)]
pub struct FrameInfo {
    /// Triangle counts.
    pub stats: Stats,
    /// Per-path work counters.
    pub counters: Counters,
    /// The plan the frame followed.
    pub plan: Plan,
}

/// A renderer for one cell-grid size and blitter: the sample target, the
/// rasterizer and all scratch buffers.
#[derive(Debug)]
pub struct Renderer {
    target: Target,
    raster: Rasterizer,
    grid: Grid,
    blit: Blit,
    aa: u32,
    /// Per mesh vertex: fixed-point position, outcode (all culling
    /// reads), and the projection (read for triangles that are drawn).
    snapped: Vec<Snapped>,
    codes: Vec<u8>,
    proj: Vec<Projected>,
    vcolor: Vec<Option<Vec3>>,
    poly: Vec<ClipVertex>,
    scratch: crate::clip::Scratch,
    /// Per mesh vertex: the fixed-point position as `f32` (the triage's).
    xy: vertex::Lanes,
    /// One triangle's spans, between the rasterizer and the shader.
    spans: Vec<Span>,
    /// A run's covered boxes' spans and triangles, drawn in one call
    /// (`shading::PhongBatch`).
    batch_spans: Vec<Span>,
    batch: Vec<shading::Batched>,
    /// Per four triangles of a run: those triage passed on (bits).
    rest: Vec<u8>,
    /// What triage found covering the one centre of a box, in order.
    hits: triage::Hits,
    /// Triage's covered boxes (`triage::Kind::Boxes`), in order.
    boxes: triage::Boxes,
    /// The kept clusters' triangles: runs of consecutive clusters of one
    /// kind of triage, and single clusters drawn one by one.
    runs: Vec<(std::ops::Range<usize>, triage::Kind)>,
    /// Per cluster of the current mesh: culled whole this frame.
    cluster_culled: Vec<bool>,
    /// Per run of four vertices: used by a cluster that is not culled
    /// whole.
    needed: Vec<bool>,
    /// Triangles culled with their whole cluster in the last frame.
    cluster_culled_tris: u64,
    /// Triangles of the last frame drawn from a box covered in triage.
    boxed_tris: u64,
    /// Triangles drawn from planes in the last frame.
    plane_tris: u64,
    overlay: overlay::Overlay,
    /// Whether the last frame drew an overlay on the cells.
    overlay_drawn: bool,
    /// Whether the blit stores each cell's colour and luma too.
    cell_values: bool,
    /// Whether one-sample triangles of smooth Phong objects are lit at the
    /// end of their object (`fragment::defer`).
    defers: bool,
    /// Whether clusters of small triangles have their boxes covered in
    /// triage (`triage::Kind::Boxes`).
    boxes_on: bool,
    /// Whether small triangles of smooth objects are drawn from planes
    /// (`fragment::write_box`).
    planes_on: bool,
}

/// Rotation by degrees about X, then Y, then Z.
#[must_use]
pub fn rotation_xyz(deg: Vec3) -> Mat4 {
    let r = deg.to_array().map(f32::to_radians);
    Mat4::from_rotation_z(r[2]) * Mat4::from_rotation_y(r[1]) * Mat4::from_rotation_x(r[0])
}

/// The angle `rotation + spin·t`, degrees. In `f32` where that is exact
/// enough (under 2¹⁸ degrees, where an `f32` step is under 1/32°); past
/// it — a long session, a huge `spin` — reduced modulo 360 in `f64`, so
/// the picture neither jitters nor goes blank (`3e38·2` overflows `f32`
/// to ∞, and a rotation by ∞ is NaN). `t` is finite: the frame clocks
/// refuse rates that would make it infinite.
#[must_use]
pub fn spun(rotation: f32, spin: f32, t: f32) -> f32 {
    let a = rotation + spin * t;
    if a.abs() < 262_144.0 {
        return a;
    }
    let wide = f64::from(rotation) + f64::from(spin) * f64::from(t);
    if wide.is_finite() {
        wide.rem_euclid(360.0) as f32
    } else {
        0.0
    }
}

/// The model matrix of an object at time `t`: scale, its own rotation and
/// spin, then the extra rotation (`--rotate`, the interactive keys) about
/// world axes through its position, then translation.
#[must_use]
pub fn model_matrix(o: &Object, t: f32, extra: [f32; 3]) -> Mat4 {
    let own = rotation_xyz(Vec3::from_array(std::array::from_fn(|k| {
        spun(o.rotation[k], o.spin[k], t)
    })));
    Mat4::from_translation(Vec3::from(o.position))
        * rotation_xyz(Vec3::from(extra))
        * own
        * Mat4::from_scale(Vec3::splat(o.scale))
}

impl Renderer {
    /// A renderer for `width × height` cells.
    pub fn new(width: u32, height: u32, opts: &RenderOptions) -> Result<Self, Error> {
        crate::config::check_aa(opts.aa)?;
        crate::target::check_size(width, height)?;
        let (sx, sy) = opts.blit.samples_per_cell();
        // Samples per cell.
        let (cx, cy) = (sx * opts.aa, sy * opts.aa);
        let tw = u64::from(width) * u64::from(cx);
        let th = u64::from(height) * u64::from(cy);
        let (tw, th) = (
            u32::try_from(tw).unwrap_or(u32::MAX),
            u32::try_from(th).unwrap_or(u32::MAX),
        );
        // Past the limits in samples, not in cells: say so in the cells
        // asked for.
        let target = Target::new(tw, th).map_err(|e| match e {
            Error::Size { why, .. } if (cx, cy) != (1, 1) => Error::Size {
                width,
                height,
                why: format!(
                    "{tw}x{th} samples ({cx}x{cy} a cell with the {} blitter{}): {why}",
                    opts.blit.name(),
                    if opts.aa > 1 {
                        format!(" and --aa {}", opts.aa)
                    } else {
                        String::new()
                    },
                ),
            },
            other => other,
        })?;
        Ok(Renderer {
            raster: Rasterizer::new(opts.raster, tw, th),
            target,
            grid: Grid::new(width, height),
            blit: opts.blit,
            aa: opts.aa,
            snapped: Vec::new(),
            codes: Vec::new(),
            proj: Vec::new(),
            vcolor: Vec::new(),
            poly: Vec::new(),
            scratch: crate::clip::Scratch::default(),
            xy: vertex::Lanes::default(),
            spans: Vec::new(),
            batch_spans: Vec::new(),
            batch: Vec::new(),
            rest: Vec::new(),
            hits: triage::Hits::default(),
            boxes: triage::Boxes::default(),
            runs: Vec::new(),
            cluster_culled: Vec::new(),
            needed: Vec::new(),
            cluster_culled_tris: 0,
            boxed_tris: 0,
            plane_tris: 0,
            overlay: overlay::Overlay::default(),
            overlay_drawn: false,
            cell_values: true,
            defers: true,
            boxes_on: true,
            planes_on: true,
        })
    }

    /// This renderer without the cells' 8-bit colour and luma
    /// ([`Grid::rgb`], [`Grid::luma`]: what JSON frames and the accuracy
    /// report read, not the terminal encoders): with the half blitter
    /// without anti-aliasing they stay zero, and a covered cell costs
    /// about a third less to blit (other blitters still fill them). Nor
    /// does it count fragments per sample ([`Target::frags`]) unless its
    /// blitter is the overdraw blitter, the one that reads them.
    #[must_use]
    pub fn without_cell_values(mut self) -> Self {
        self.cell_values = false;
        if self.blit != Blit::Overdraw {
            self.target.stop_counting_fragments();
        }
        self
    }

    /// Shade every sample when it is written, none deferred to the end of
    /// its object (`fragment::defer`): the same frames bit for bit, more
    /// instructions, and each hidden sample's lighting counted — for
    /// tests and for measuring what deferring saves.
    #[must_use]
    pub fn without_deferral(mut self) -> Self {
        self.defers = false;
        self
    }

    /// Draw the clusters of small triangles that are not tiny one by one,
    /// none covered four at a time in triage (`triage::Kind::Boxes`):
    /// the same frames bit for bit, more instructions at 640×480 — for
    /// tests and for measuring what covering boxes saves.
    #[must_use]
    pub fn without_boxes(mut self) -> Self {
        self.boxes_on = false;
        self
    }

    /// Draw every triangle from its spans, none of a smooth object's
    /// small triangles from planes (`fragment::write_box`): frames that
    /// differ in rounding only — for tests and for measuring what the
    /// planes save.
    #[must_use]
    pub fn without_planes(mut self) -> Self {
        self.planes_on = false;
        self
    }

    /// The cells of the last frame.
    #[must_use]
    pub fn grid(&self) -> &Grid {
        &self.grid
    }

    /// The samples of the last frame.
    #[must_use]
    pub fn target(&self) -> &Target {
        &self.target
    }

    /// How many triangles of the last frame were culled with their whole
    /// cluster, before their vertices were transformed (counted in
    /// `culled` too).
    #[must_use]
    pub fn cluster_culled(&self) -> u64 {
        self.cluster_culled_tris
    }

    /// How many triangles of the last frame were drawn from a box covered
    /// in triage (`triage::Kind::Boxes`), without the exact fill.
    #[must_use]
    pub fn boxed(&self) -> u64 {
        self.boxed_tris
    }

    /// How many triangles of the last frame were drawn from planes
    /// (`fragment::write_box`).
    #[must_use]
    pub fn planed(&self) -> u64 {
        self.plane_tris
    }

    /// The camera for this renderer's sample grid.
    pub fn view(&self, scene: &Scene, opts: &RenderOptions) -> Result<View, Error> {
        let (sx, sy) = self.blit.samples_per_cell();
        let sample_aspect = opts.cell_aspect * sx as f32 / sy as f32;
        camera::view(
            &scene.camera,
            self.target.width(),
            self.target.height(),
            sample_aspect,
        )
    }

    /// Draw one frame at animation time `t` seconds.
    pub fn render(
        &mut self,
        scene: &Scene,
        meshes: &[Mesh],
        t: f32,
        opts: &RenderOptions,
    ) -> Result<FrameInfo, Error> {
        let view = self.view(scene, opts)?;
        let mut plan = Plan::new(scene, meshes, opts.shading, opts.terms, opts.force);
        // Only what the last frame wrote needs clearing, and only those
        // samples and the ones this frame writes need blitting: every
        // other cell is still blank.
        let stale = self.target.clear_dirty();
        self.cluster_culled_tris = 0;
        self.boxed_tris = 0;
        self.plane_tris = 0;
        self.overlay.clear();
        let mut stats = Stats::default();
        let mut counters = Counters::default();
        let mut any_clip = false;
        for (obj, mesh) in scene.objects.iter().zip(meshes) {
            let model = model_matrix(obj, t, opts.rotate);
            let vp = view.view_proj * model;
            let filled = opts.shading != Shading::Wireframe && opts.raster == RasterMode::Exact;
            let fast = filled && opts.culled == CulledView::Hidden;
            // The filled pass skips back-facing clusters, and the vertex
            // stage the vertices only they use.
            let clusters = self.cull_clusters(mesh, &vp, fast);
            any_clip |= self.vertex_stage(mesh, &vp, clusters.is_some());
            let lighting = Lighting::new(&scene.light, &obj.material, plan.terms);
            // Normals transform by the inverse transpose; a singular model
            // (scale 0) gives zero normals, never NaN.
            let det = model.determinant();
            let nmat = if det.is_finite() && det != 0.0 {
                Mat3::from_mat4(model).inverse().transpose()
            } else {
                Mat3::ZERO
            };
            let world = PhongSpace::world(scene, &view, &lighting);
            let object = PhongSpace::object(&world, model);
            let object_const = object.map(|o| o.constants(&lighting, &plan));
            let draw = object_const
                .as_ref()
                .filter(|_| opts.shading == Shading::Phong && opts.culled == CulledView::Hidden)
                .map(|c| shading::phong_draw(&plan, mesh, c));
            let ctx = TriContext {
                scene,
                view: &view,
                plan: &plan,
                lighting: &lighting,
                opts,
                mesh,
                model,
                vp,
                nmat,
                world_const: world.constants(&lighting, &plan),
                draw: draw.map(|d| d.0),
                batch: draw.map(|d| d.1),
                planes: draw.and_then(|d| d.2).filter(|_| self.planes_on),
                // Deferral rests on the exact rasterizer's weights (never
                // −0, `Σq > 0` at a covered sample: `fragment::defer`).
                defer: draw
                    .and_then(|d| d.3)
                    .filter(|_| self.defers && opts.raster == RasterMode::Exact),
                object_const,
                object,
                world,
            };
            if opts.shading == Shading::Gouraud {
                self.vcolor.clear();
                self.vcolor.resize(mesh.positions().len(), None);
            }
            stats.triangles += mesh.triangles().len() as u64;
            if fast {
                self.filled_pass(&ctx, clusters, &mut stats, &mut counters);
            } else {
                for &tri in mesh.triangles() {
                    if self.pretest(&ctx, tri, &mut stats) {
                        self.triangle(&ctx, tri, Found::Nothing, &mut stats, &mut counters);
                    }
                }
            }
            if let Some(d) = ctx.defer {
                (d.resolve)(self, &ctx, &mut counters);
            }
        }
        plan.set_near_clip(any_clip);
        stats.samples_shaded = counters.samples_shaded;
        let (sx, sy) = self.blit.samples_per_cell();
        let mut cells = stale
            .union(self.target.dirty())
            .to_cells(sx * self.aa, sy * self.aa);
        if self.overlay_drawn {
            // The last frame's overlay marked cells outside any sample.
            cells = Rect::full(self.grid.width(), self.grid.height());
        }
        blit_rect(
            &self.target,
            self.blit,
            self.aa,
            &opts.ramp,
            &mut self.grid,
            cells,
            self.cell_values,
        );
        self.overlay_drawn = self.overlay.draw(&mut self.grid, self.cell_values);
        Ok(FrameInfo {
            stats,
            counters,
            plan,
        })
    }

    /// Transform (and, inside the clip volume, project and snap) every
    /// vertex once; returns whether any needs clipping. World positions and
    /// normals are computed later, only for the corners of triangles that
    /// reach shading (on a dense mesh, a small fraction).
    fn vertex_stage(&mut self, mesh: &Mesh, vp: &Mat4, masked: bool) -> bool {
        let size = (self.target.width() as f32, self.target.height() as f32);
        let needed = masked.then_some(&self.needed[..]);
        vertex::transform(
            vp,
            mesh.position_lanes(),
            size,
            (&mut self.snapped, &mut self.codes),
            &mut self.proj,
            &mut self.xy,
            needed,
        )
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Angles in the ordinary range are the plain `f32` sum (frames stay
    /// as they were); huge ones are reduced, never ∞ or NaN, and a long
    /// run's angle is its remainder modulo 360.
    #[test]
    fn spun_angles_stay_finite_and_exact_enough() {
        assert_eq!(spun(10.0, 40.0, 0.5), 30.0);
        assert_eq!(spun(1.0, 40.0, 1.0 / 30.0), 1.0 + 40.0 * (1.0f32 / 30.0));
        for (spin, t) in [(3e38, 2.0), (-3e38, 3.0), (f32::MAX, f32::MAX), (1e30, 1e-3)] {
            let a = spun(0.0, spin, t);
            assert!(a.is_finite() && (0.0..360.0).contains(&a), "{spin}·{t}: {a}");
        }
        // A day at 40°/s: 3,456,000° is 0° modulo 360 (9,600 turns).
        assert_eq!(spun(0.0, 40.0, 86_400.0), 0.0);
        let m = model_matrix(
            &Object {
                spin: [3e38, 0.0, 0.0],
                ..Object::default()
            },
            2.0,
            [0.0; 3],
        );
        assert!(m.is_finite(), "{m:?}");
    }
}
