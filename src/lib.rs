//! cellrast: a 3D software rasterizer whose framebuffer is a terminal.
//!
//! One pipeline fills a grid of samples; a blitter turns samples into
//! character cells; an encoder turns cells into bytes.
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
