//! One frame: transform → cull → clip → raster → shade → blit.
//!
//! Input: a [`Scene`], its [`Mesh`]es, the animation time and the
//! [`RenderOptions`]. Output: the [`Grid`] of cells (held by the
//! [`Renderer`]) and the frame's [`FrameInfo`] (counts, counters, plan).
//!
//! First, whole clusters of triangles that are certainly back-facing are
//! culled (`cull::cluster`; the filled pass only), and the vertices no
//! other cluster uses are left out. Every other mesh vertex is
//! transformed once per frame, four at a time (`vertex`: outcode,
//! projection, fixed-point position). In clusters of tiny triangles,
//! four at a time are then triaged (`triage`): most are certainly culled
//! or certainly cover no sample, and stop there. Each remaining triangle
//! is then culled — on its snapped screen area when no corner needs
//! clipping, which settles most triangles of a dense mesh in a few integer
//! operations (`cull`, [`exact::candidates`]), else by its world-space
//! face normal — clipped only if a corner is outside a plane (`clip`),
//! rasterized (`raster`) and shaded per sample (`fragment`) along the
//! path the [`Plan`] picks. Unclipped Phong triangles are lit in their
//! object's rigid frame (`shading::PhongSpace`), so their corners come
//! straight from the mesh. Culled triangles are kept for the
//! `--show-culled` overlays, drawn on the cells at the end (`overlay`).
//!
//! Only the rectangle of samples the last frame wrote is cleared, and only
//! it and this frame's are blitted ([`Target::dirty`]). Sample, vertex and
//! clipping buffers are reused once the first frame has sized them; per
//! frame only the plan (a dozen short reason strings) is rebuilt.

pub mod fragment;
pub mod overlay;
mod shading;
mod triage;
pub mod vertex;

use glam::{Mat3, Mat4, Vec3, Vec4};

use crate::camera::{self, View};
use crate::cells::Grid;
use crate::cells::blit::{Blit, blit_rect};
use crate::cells::ramp::Ramp;
use crate::clip::{self, ClipVertex};
use crate::cull::{self, cluster::ClusterCull};
use crate::error::Error;
use crate::mesh::Mesh;
use crate::mesh::cluster::Clusters;
use crate::plan::{Force, Plan};
use crate::raster::{RasterMode, Rasterizer, Span, exact};
use crate::scene::{Object, Scene};
use crate::shade::{Lighting, Shading, Terms};
use crate::target::{Rect, Target};
use fragment::{Counters, Projected};
pub use overlay::CulledView;
use shading::{Drawn, Found, PhongSpace, TriContext};
use vertex::Snapped;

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
    /// Per mesh vertex: outcode and fixed-point position (all culling
    /// reads), and the projection (read for triangles that are drawn).
    snapped: Vec<Snapped>,
    proj: Vec<Projected>,
    vcolor: Vec<Option<Vec3>>,
    poly: Vec<ClipVertex>,
    scratch: Vec<ClipVertex>,
    /// Per mesh vertex: the fixed-point position as `f32` (the triage's).
    xy: vertex::Lanes,
    /// One triangle's spans, between the rasterizer and the shader.
    spans: Vec<Span>,
    /// Per four triangles of a run: those triage passed on (bits).
    rest: Vec<u8>,
    /// Per cluster of the current mesh: culled whole this frame.
    cluster_culled: Vec<bool>,
    /// Per vertex: used by a cluster that is not culled whole.
    needed: Vec<bool>,
    /// Triangles culled with their whole cluster in the last frame.
    cluster_culled_tris: u64,
    overlay: overlay::Overlay,
    /// Whether the last frame drew an overlay on the cells.
    overlay_drawn: bool,
    /// Whether the blit stores each cell's colour and luma too.
    cell_values: bool,
}

/// Rotation by degrees about X, then Y, then Z.
#[must_use]
pub fn rotation_xyz(deg: Vec3) -> Mat4 {
    let r = deg.to_array().map(f32::to_radians);
    Mat4::from_rotation_z(r[2]) * Mat4::from_rotation_y(r[1]) * Mat4::from_rotation_x(r[0])
}

/// The model matrix of an object at time `t`: scale, its own rotation and
/// spin, then the extra rotation (`--rotate`, the interactive keys) about
/// world axes through its position, then translation.
#[must_use]
pub fn model_matrix(o: &Object, t: f32, extra: [f32; 3]) -> Mat4 {
    let own = rotation_xyz(Vec3::from(o.rotation) + Vec3::from(o.spin) * t);
    Mat4::from_translation(Vec3::from(o.position))
        * rotation_xyz(Vec3::from(extra))
        * own
        * Mat4::from_scale(Vec3::splat(o.scale))
}

impl Renderer {
    /// A renderer for `width × height` cells.
    pub fn new(width: u32, height: u32, opts: &RenderOptions) -> Result<Self, Error> {
        if !matches!(opts.aa, 1 | 2 | 4) {
            return Err(Error::invalid(
                "--aa",
                format!("must be 1, 2 or 4, got {}", opts.aa),
            ));
        }
        crate::target::check_size(width, height)?;
        let (sx, sy) = opts.blit.samples_per_cell();
        let tw = u64::from(width) * u64::from(sx * opts.aa);
        let th = u64::from(height) * u64::from(sy * opts.aa);
        let (tw, th) = (
            u32::try_from(tw).unwrap_or(u32::MAX),
            u32::try_from(th).unwrap_or(u32::MAX),
        );
        let target = Target::new(tw, th)?;
        Ok(Renderer {
            raster: Rasterizer::new(opts.raster, tw, th),
            target,
            grid: Grid::new(width, height),
            blit: opts.blit,
            aa: opts.aa,
            snapped: Vec::new(),
            proj: Vec::new(),
            vcolor: Vec::new(),
            poly: Vec::new(),
            scratch: Vec::new(),
            xy: vertex::Lanes::default(),
            spans: Vec::new(),
            rest: Vec::new(),
            cluster_culled: Vec::new(),
            needed: Vec::new(),
            cluster_culled_tris: 0,
            overlay: overlay::Overlay::default(),
            overlay_drawn: false,
            cell_values: true,
        })
    }

    /// This renderer without the cells' 8-bit colour and luma
    /// ([`Grid::rgb`], [`Grid::luma`]: what JSON frames and the accuracy
    /// report read, not the terminal encoders): with the half blitter they
    /// stay zero, and a covered cell costs about a third less to blit.
    #[must_use]
    pub fn without_cell_values(mut self) -> Self {
        self.cell_values = false;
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
                object_const: object.map(|o| o.constants(&lighting, &plan)),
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
        self.overlay_drawn = self.overlay.draw(&mut self.grid);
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
            mesh.positions(),
            size,
            &mut self.snapped,
            &mut self.proj,
            &mut self.xy,
            needed,
        )
    }

    /// Test `mesh`'s clusters for this frame (when the filled pass draws
    /// it and it has clusters): which are culled whole
    /// (`self.cluster_culled`) and which vertices the others use
    /// (`self.needed`). `None` when every triangle is to be tested.
    fn cull_clusters<'m>(&mut self, mesh: &'m Mesh, vp: &Mat4, fast: bool) -> Option<&'m Clusters> {
        let cl = mesh.clusters().filter(|_| fast)?;
        let cc = ClusterCull::new(vp, self.target.width(), self.target.height())?;
        self.cluster_culled.clear();
        self.cluster_culled.extend(cl.list.iter().map(|c| cc.culls(c)));
        self.needed.clear();
        self.needed.resize(mesh.positions().len(), false);
        for (c, _) in cl
            .list
            .iter()
            .zip(&self.cluster_culled)
            .filter(|(_, gone)| !**gone)
        {
            for &v in &cl.vertices[c.v_start as usize..c.v_end as usize] {
                self.needed[v as usize] = true;
            }
        }
        // Used by no triangle, but their outcodes count (`any_clip`).
        for &v in &cl.unused {
            self.needed[v as usize] = true;
        }
        Some(cl)
    }

    /// [`Self::pretest`] and [`Self::triangle`] over a whole mesh, for the
    /// common case of the exact rasterizer filling without an overlay: the
    /// same decisions in the same order, with the option checks out of
    /// the loop and the two counters it bumps for most triangles (culled,
    /// drawn with nothing to draw) in registers.
    fn filled_pass(
        &mut self,
        ctx: &TriContext,
        clusters: Option<&Clusters>,
        stats: &mut Stats,
        counters: &mut Counters,
    ) {
        let (mut culled, mut empty) = (0u64, 0u64);
        let all = &ctx.mesh.triangles();
        let size = (self.target.width(), self.target.height());
        match clusters {
            None => self.filled_range(ctx, all, false, (&mut culled, &mut empty), stats, counters),
            Some(cl) => {
                let gone = std::mem::take(&mut self.cluster_culled);
                for (c, &g) in cl.list.iter().zip(&gone) {
                    let tris = &all[c.start as usize..c.end as usize];
                    match g {
                        // Every one would be culled by the test below.
                        true => {
                            culled += tris.len() as u64;
                            self.cluster_culled_tris += tris.len() as u64;
                        }
                        false => {
                            let tiny = triage::tiny(&ctx.vp, c, size);
                            self.filled_range(ctx, tris, tiny, (&mut culled, &mut empty), stats, counters)
                        }
                    }
                }
                self.cluster_culled = gone;
            }
        }
        stats.culled += culled;
        stats.drawn += empty;
    }

    /// [`Self::filled_pass`] over some of the mesh's triangles.
    #[inline(always)]
    fn filled_range(
        &mut self,
        ctx: &TriContext,
        tris: &[[u32; 3]],
        tiny: bool,
        (culled, empty): (&mut u64, &mut u64),
        stats: &mut Stats,
        counters: &mut Counters,
    ) {
        let (w, h) = (self.target.width(), self.target.height());
        if !tiny {
            for &tri in tris {
                self.one_by_one(ctx, tri, (culled, empty), stats, counters);
            }
            return;
        }
        // Tiny triangles are mostly settled four at a time (`triage`), the
        // rest one by one.
        let mut rest = std::mem::take(&mut self.rest);
        let t = triage::triage(&self.xy, tris, w, h, &mut rest);
        (*culled, *empty) = (*culled + t.culled, *empty + t.empty);
        for (k, &m) in rest[..t.groups].iter().enumerate() {
            let mut m = u32::from(m);
            while m != 0 {
                let tri = tris[4 * k + m.trailing_zeros() as usize];
                m &= m - 1;
                self.one_by_one(ctx, tri, (culled, empty), stats, counters);
            }
        }
        self.rest = rest;
    }

    /// One triangle of [`Self::filled_range`]: clipped, culled on its
    /// snapped area, settled by its candidate samples, or drawn.
    #[inline(always)]
    fn one_by_one(
        &mut self,
        ctx: &TriContext,
        tri: [u32; 3],
        (culled, empty): (&mut u64, &mut u64),
        stats: &mut Stats,
        counters: &mut Counters,
    ) {
        let (w, h) = (self.target.width(), self.target.height());
        let [a, b, c] = tri.map(|i| self.snapped[i as usize]);
        if a.code | b.code | c.code != 0 {
            return self.triangle(ctx, tri, Found::Nothing, stats, counters);
        }
        let p = [a.fixed(), b.fixed(), c.fixed()];
        if !cull::visible_fixed(p[0], p[1], p[2]) {
            *culled += 1;
            return;
        }
        match exact::candidates(p, w, h) {
            exact::Candidates::None => *empty += 1,
            exact::Candidates::One(span) => self.triangle(ctx, tri, Found::One(span), stats, counters),
            exact::Candidates::Many => self.several(ctx, tri, stats, counters),
        }
    }

    /// A triangle whose box holds several candidate samples: rasterized
    /// here, before any shading setup, so that one covering no sample
    /// costs its fill only, and one covering one sample takes the
    /// one-sample path.
    #[inline(never)]
    fn several(&mut self, ctx: &TriContext, tri: [u32; 3], stats: &mut Stats, counters: &mut Counters) {
        // Read again, not passed: the loop then keeps them in registers.
        let p = tri.map(|i| self.snapped[i as usize].fixed());
        let mut spans = std::mem::take(&mut self.spans);
        spans.clear();
        exact::fill_fixed(p, self.target.width(), self.target.height(), |s| spans.push(*s));
        let found = match spans[..] {
            [] => None,
            [one] if one.len == 1 => Some(Found::One(one)),
            _ => Some(Found::Spans),
        };
        self.spans = spans;
        match found {
            None => stats.drawn += 1,
            Some(found) => self.triangle(ctx, tri, found, stats, counters),
        }
    }

    /// The general per-triangle path's first step (overlays, wireframe,
    /// the scanline rasterizer; [`Self::filled_pass`] serves the rest):
    /// inside the clip volume, cull on the snapped area, recording a
    /// culled outline if one is shown. Whether the triangle goes on.
    #[inline(always)]
    fn pretest(&mut self, ctx: &TriContext, tri: [u32; 3], stats: &mut Stats) -> bool {
        let [a, b, c] = tri.map(|i| self.snapped[i as usize]);
        if a.code | b.code | c.code != 0 {
            return true;
        }
        if cull::visible_fixed(a.fixed(), b.fixed(), c.fixed()) {
            return true;
        }
        stats.culled += 1;
        if ctx.opts.culled != CulledView::Hidden {
            self.outline_culled(ctx, tri);
        }
        false
    }

    /// Record a culled triangle for the `--show-culled` overlay (out of
    /// line: the pretest's loop is hot, this is not).
    #[inline(never)]
    fn outline_culled(&mut self, ctx: &TriContext, tri: [u32; 3]) {
        self.overlay.add(ctx.opts.culled, ctx.clips(tri), false);
    }

    /// A triangle that may cover samples (or must be clipped, or shown as
    /// an overlay): world-space corners, culling, lighting setup, drawing.
    /// Out of line, so the pretest's loop around it stays small.
    #[inline(never)]
    fn triangle(
        &mut self,
        ctx: &TriContext,
        tri: [u32; 3],
        found: Found,
        stats: &mut Stats,
        counters: &mut Counters,
    ) {
        let codes = tri.map(|i| self.snapped[i as usize].code);
        let code = codes[0] | codes[1] | codes[2];
        if let (0, Shading::Phong, CulledView::Hidden, Some(object), Some(c)) = (
            code,
            ctx.opts.shading,
            ctx.opts.culled,
            &ctx.object,
            &ctx.object_const,
        ) {
            // Visible (the pretest culled on the snapped area) and inside
            // the clip volume: shade in the object's frame.
            stats.drawn += 1;
            self.phong_object(ctx, object, c, tri, found, counters);
            return;
        }
        // Clip coordinates are read only by the clipper and the overlays.
        let clips = match (code, ctx.opts.culled) {
            (0, CulledView::Hidden) => [Vec4::ZERO; 3],
            _ => ctx.clips(tri),
        };
        let world = tri.map(|i| ctx.model.transform_point3(ctx.mesh.positions()[i as usize]));
        let face = (world[1] - world[0]).cross(world[2] - world[0]);
        // One decision, on the coordinates the triangle is drawn with
        // (see `cull`); the world-space rule where clipping is needed.
        let visible = code == 0 || cull::visible(ctx.view.eye, face, world[0]);
        if !visible {
            stats.culled += 1;
            self.overlay.add(ctx.opts.culled, clips, false);
            return;
        }
        self.overlay.add(ctx.opts.culled, clips, true);
        if code != 0 {
            stats.clipped += 1;
            if codes[0] & codes[1] & codes[2] != 0 {
                return; // all outside one plane
            }
        }
        // Visible implies a non-zero face normal.
        let face = face.try_normalize().unwrap_or(Vec3::Z);
        let shading = ctx.opts.shading;
        // Corner normals are read by Gouraud's lighting and Phong's
        // interpolation (through the clipper) only.
        let normal = match shading {
            Shading::Gouraud | Shading::Phong => tri.map(|i| ctx.normal(i)),
            Shading::Flat | Shading::Wireframe => [Vec3::ZERO; 3],
        };
        let mut corners = [0, 1, 2].map(|k| ClipVertex {
            clip: clips[k],
            world: world[k],
            normal: if ctx.mesh.smooth && normal[k] != Vec3::ZERO {
                normal[k]
            } else {
                face
            },
            color: Vec3::ZERO,
        });
        let flat = match shading {
            Shading::Flat => {
                let c = (world[0] + world[1] + world[2]) / 3.0;
                ctx.light_at(c, face)
            }
            Shading::Wireframe => ctx.lighting.color,
            _ => Vec3::ZERO,
        };
        if shading == Shading::Gouraud {
            for (k, c) in corners.iter_mut().enumerate() {
                c.color = if ctx.mesh.smooth && normal[k] != Vec3::ZERO {
                    let slot = &mut self.vcolor[tri[k] as usize];
                    *slot.get_or_insert_with(|| ctx.light_at(world[k], normal[k]))
                } else {
                    ctx.light_at(world[k], face)
                };
            }
        }

        if code != 0 {
            let mut poly = std::mem::take(&mut self.poly);
            if clip::clip_triangle(&corners, &mut poly, &mut self.scratch) {
                stats.drawn += 1;
                let (w, h) = (self.target.width() as f32, self.target.height() as f32);
                for k in 1..poly.len() - 1 {
                    let c = [poly[0], poly[k], poly[k + 1]];
                    let proj = c.map(|x| vertex::project(x.clip, w, h));
                    let tri = Drawn {
                        c,
                        proj,
                        fixed: None,
                        found: Found::Nothing,
                        face,
                        flat,
                    };
                    self.draw(ctx, &tri, counters);
                }
            }
            self.poly = poly;
        } else {
            stats.drawn += 1;
            let fixed = tri.map(|i| self.snapped[i as usize].fixed());
            let tri = Drawn {
                c: corners,
                proj: tri.map(|i| self.proj[i as usize]),
                fixed: Some(fixed),
                found,
                face,
                flat,
            };
            self.draw(ctx, &tri, counters);
        }
    }
}
