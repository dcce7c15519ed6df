//! cellrast: a 3D software rasterizer whose framebuffer is a terminal.
//!
//! One pipeline fills a grid of samples; a blitter turns samples into
//! character cells; an encoder turns cells into bytes.
//!
//! ```text
//!  vertices ──raster::line / raster::exact / raster::scanline──▶ Span
//!  Span ──(interpolate, depth test, shade)──▶ target::Target (samples)
//!  Target ──cells::blit (ramp | half | braille | overdraw)──▶ cells::Grid
//!  Grid ──encode::text──▶ bytes
//! ```
//!
//! Start with [`raster::line`] (Bresenham), then [`raster::scanline`]
//! (the classic fill) and [`raster::exact`] (the watertight one); the
//! `fill-rules` demo ([`demo::figures2d`]) shows the difference.

pub mod camera;
pub mod cells;
pub mod cli;
pub mod clip;
pub mod config;
pub mod cull;
pub mod demo;
pub mod encode;
pub mod error;
pub mod headless;
pub mod mesh;
pub mod pipeline;
pub mod plan;
pub mod raster;
pub mod scene;
pub mod shade;
pub mod target;
pub mod term;

pub use error::Error;
