//! cellrast: a 3D software rasterizer whose framebuffer is a terminal.
//!
//! One pipeline fills a grid of samples; a blitter turns samples into
//! character cells; an encoder turns cells into bytes.
//!
//! The pipeline is the textbook chain:
//!
//! ```text
//! transform → outcode → cull → clip → divide → viewport → rasterize → shade → blit → encode
//! ```
//!
//! Transform, outcode, divide and viewport are [`pipeline::vertex`] (with
//! [`clip::outcode`]); cull is [`cull`] — on the snapped screen area where
//! no plane cuts the triangle, in world space before clipping where one
//! does —, clip [`clip`], rasterize
//! [`raster`]; shade (with the depth test) is [`pipeline::fragment`] calling
//! [`shade`]; blit is [`cells::blit`], encode [`encode`]. The fast paths —
//! triage, clusters culled whole, deferred one-sample triangles, candidate
//! boxes — are shortcuts within this chain: each skips work the chain
//! would do for nothing, and the frames stay the same bit for bit. The
//! stages in full, with what passes between them:
//!
//! ```text
//!  Scene + Mesh ──plan──▶ Plan
//!  clusters ──cull::cluster──▶ back-facing runs skipped whole
//!  vertices ──pipeline::vertex (once each)──▶ snapped fixed point + outcode + Projected
//!  triangles of tiny clusters ──pipeline::triage (4 at a time)──▶ culled | no sample | passed on
//!  passed on ──cull::visible_fixed (snapped area)──▶ visible triangles
//!    (a corner outside: ──clip (near, far, guard band)──▶ fan)
//!  ──raster::{exact, scanline}──▶ Span
//!  Span ──pipeline::fragment (interpolate, depth test, shade::illuminate)──▶ target::Target
//!       (one-sample triangles of smooth objects, and those of one sample a row:
//!        depth test, queue ──end of object: light──▶)
//!  culled faces (when shown) ──pipeline::overlay──▶ outlines over the cells
//!  Target ──cells::blit (ramp | half | braille | overdraw)──▶ cells::Grid
//!  Grid ──encode::{text, ansi, json} | encode::diff──▶ bytes (headless | term)
//! ```
//!
//! Start with [`raster::line`] (Bresenham), then [`raster::scanline`]
//! (the classic fill) and [`raster::exact`] (the watertight one), then
//! [`cull`], [`clip`] and [`shade`]; [`pipeline`] puts them together for
//! one frame. The `demo` figures ([`demo`]) show each stage on its own.
//!
//! Words used throughout:
//!
//! - *sample*: one point of the framebuffer grid (the rasterizer's pixel),
//!   centred at (i + ½, j + ½); a *cell* is one terminal character, made
//!   by a blitter from one or more samples (two for `half`, 2×4 for
//!   `braille`).
//! - *clip space*: a vertex after the model-view-projection matrix, `(x,
//!   y, z, w)` before the divide; *NDC* (normalized device coordinates) is
//!   `(x, y, z)/w`, the screen being x, y in [−1, 1] and depth z in [0, 1].
//! - *outcode*: a byte with one bit per clip plane a vertex is outside of
//!   (0: inside all six); a triangle whose three outcodes are 0 needs no
//!   clipping.
//! - *guard band*: the x and y planes at ±32·w instead of ±w, so triangles
//!   that merely overhang the screen are not cut, yet stay in the
//!   fixed-point range ([`clip::GUARD`]).
//! - *lane set*: four values handled together in one SIMD vector (glam's
//!   `Vec4`), e.g. four vertices or four samples.
//! - *cluster*: a run of up to 64 neighbouring triangles of a mesh, with a
//!   bounding sphere and a normal cone, culled whole when certainly
//!   back-facing ([`cull::cluster`]).
//! - *triage*: the test of four tiny triangles at a time that sorts them
//!   into culled, covering no sample, or passed on (`pipeline/triage.rs`).
//! - *candidates*: the sample centres inside a triangle's bounding box;
//!   a box of one or two is settled without the fill's setup
//!   ([`raster::exact::candidates`]).
//! - *span*: a run of covered samples in one row, with the triangle's
//!   barycentric weights at its first sample and their step per column
//!   ([`raster::Span`]).
//! - *q, Σq*: a corner's perspective weight at a sample, `qᵢ = bᵢ/wᵢ`
//!   (the screen barycentric over the corner's w). It is linear on the
//!   screen, so it steps along a span, and `qᵢ/Σq` are the
//!   perspective-correct weights ([`pipeline::fragment`]).
//! - *rigid frame*: an object's own frame, its rotation and translation
//!   undone but its uniform scale kept (`Rᵀ(p − t)`). An unclipped Phong
//!   object is lit there, its corners read straight from the mesh
//!   (`pipeline/shading/space.rs`).
//! - *geometry `NONE`, `VIEW`, `ANY`*: what a Phong loop computes per
//!   sample, fixed at compile time: nothing (L, V and f_att constant), V
//!   only (towards an eye point), or whatever the run-time flags say
//!   ([`pipeline::fragment::geometry`]).
//! - *live entry*: a deferred sample still due its colour: the last
//!   deferred write at its sample, with no immediate write there since
//!   ([`pipeline::fragment::defer`]).
//! - *pen*: the foreground and background colours the terminal's last SGR
//!   escape set; an encoder writes an escape only when a cell needs
//!   another pen ([`encode::ansi::Pen`]).
//! - *luma, luminance*: luma (Y′) is the Rec. 709 weighting of encoded
//!   (sRGB) values, which is what [`cells::luma`] computes; luminance,
//!   DESIGN's word, would weigh linear light.
//! - *redmean*: a colour distance that weights squared channel
//!   differences by 2 + r/256, 4 and 2 + (255 − r)/256, r the wanted
//!   red; the nearest of the 256 colours is chosen by it
//!   ([`cells::palette`]).

pub mod bench;
pub mod camera;
pub mod cells;
pub mod cli;
pub mod clip;
pub mod config;
pub mod cull;
pub mod demo;
pub mod encode;
pub mod error;
pub mod fuzz;
pub mod headless;
pub mod mesh;
pub mod pipeline;
pub mod plan;
pub mod raster;
pub mod reference;
pub mod scene;
pub mod shade;
pub mod target;
pub mod term;

pub use error::Error;
