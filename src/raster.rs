//! Rasterization: lines and triangles to sample spans.
//!
//! Input: vertices in sample coordinates (x right, y down, sample (i, j)
//! centred at (i + ½, j + ½)). Output: [`Span`]s — a row, a run of
//! samples, and the barycentric weights of the triangle's vertices at the
//! first sample and per step — handed to a callback, which interpolates,
//! depth-tests and shades. The rasterizer never touches a framebuffer, so
//! it cannot write outside one; spans are clipped to the grid.
//!
//! Two triangle rasterizers sit behind [`Rasterizer`] (`--raster`):
//! - [`exact`] — 8-bit sub-pixel fixed point, top-left rule, watertight.
//! - [`scanline`] — the report's method (the classic one, from the course
//!   report this project grew from): snapped vertices, Bresenham edges,
//!   min–max spans. Cheaper setup, doubled shared edges.
//!
//! [`line`](mod@line) holds the Bresenham line both the scanline fill and every
//! wireframe use.

pub mod exact;
pub mod line;
pub mod scanline;

use glam::{I64Vec2, IVec2, Vec2, Vec3A};

pub use line::{bresenham, bresenham_clipped};

/// A run of covered samples in one row.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Span {
    /// Row.
    pub y: u32,
    /// First column.
    pub x0: u32,
    /// Number of samples (≥ 1).
    pub len: u32,
    /// Screen-space barycentric weights of the three vertices at `x0`, in
    /// the caller's vertex order. (A SIMD vector, written and read whole:
    /// three float stores read back as one vector load would stall.)
    pub bary: Vec3A,
    /// Change of `bary` per column.
    pub dbary: Vec3A,
}

impl Span {
    /// Barycentric weights at column `x0 + k`, computed (not accumulated).
    #[must_use]
    #[inline]
    pub fn bary_at(&self, k: u32) -> Vec3A {
        self.bary + self.dbary * k as f32
    }
}

/// Which triangle rasterizer to use.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum RasterMode {
    /// Sub-pixel fixed point, top-left rule, watertight.
    #[default]
    Exact,
    /// The classic method: snapped vertices, Bresenham edges, min–max spans.
    Scanline,
}

impl RasterMode {
    /// The CLI name.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            RasterMode::Exact => "exact",
            RasterMode::Scanline => "scanline",
        }
    }
}

/// A triangle rasterizer for a `width × height` sample grid, with its
/// scratch memory (reused across triangles, so no allocation per triangle).
#[derive(Clone, Debug)]
pub struct Rasterizer {
    mode: RasterMode,
    width: u32,
    height: u32,
    scanline: scanline::Scanline,
}

impl Rasterizer {
    /// A rasterizer of the given kind for a grid of `width × height`.
    #[must_use]
    pub fn new(mode: RasterMode, width: u32, height: u32) -> Self {
        Rasterizer {
            mode,
            width,
            height,
            scanline: scanline::Scanline::default(),
        }
    }

    /// The kind of rasterizer.
    #[must_use]
    pub fn mode(&self) -> RasterMode {
        self.mode
    }

    /// Fill a triangle, calling `span` for each covered row. Returns
    /// whether the triangle was drawable (finite, in range, non-zero area).
    pub fn fill(&mut self, v: [Vec2; 3], span: impl FnMut(&Span)) -> bool {
        match self.mode {
            RasterMode::Exact => exact::fill(v, self.width, self.height, span),
            RasterMode::Scanline => self.scanline.fill(v, self.width, self.height, span),
        }
    }

    /// [`Rasterizer::fill`] with the exact rasterizer's snapped vertices
    /// already computed (`fixed`, from [`exact::snap`]); the scanline
    /// rasterizer snaps `v` its own way.
    pub fn fill_snapped(&mut self, fixed: [I64Vec2; 3], v: [Vec2; 3], span: impl FnMut(&Span)) -> bool {
        match self.mode {
            RasterMode::Exact => exact::fill_fixed(fixed, self.width, self.height, span),
            RasterMode::Scanline => self.scanline.fill(v, self.width, self.height, span),
        }
    }
}

/// The three edges of a triangle as clipped Bresenham lines between the
/// vertices snapped to their samples. Non-finite vertices draw nothing.
pub fn outline(v: [Vec2; 3], width: u32, height: u32, mut plot: impl FnMut(IVec2)) {
    let (Some(a), Some(b), Some(c)) = (scanline::snap(v[0]), scanline::snap(v[1]), scanline::snap(v[2]))
    else {
        return;
    };
    for (p, q) in [(a, b), (b, c), (c, a)] {
        bresenham_clipped(p, q, width, height).for_each(&mut plot);
    }
}
