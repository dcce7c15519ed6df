//! The sample framebuffer the rasterizers write into.
//!
//! Input: fragments (sample index, colour, depth) from the pipeline. Output:
//! per-sample colour, depth, coverage and fragment count, read by the
//! blitters in [`crate::cells`].
//!
//! Storage is structure-of-arrays (one `Vec` per quantity, row-major), so a
//! clear is a few `fill`s and the depth test touches one dense array. The
//! target also keeps the rectangle its writes touched ([`Target::dirty`]),
//! so the pipeline clears and blits only that: an object covering a
//! quarter of the screen costs a quarter of a full clear and blit. Memory
//! is 21 bytes per sample (and, once a frame defers lighting, a 32-byte
//! entry per queued sample: [`GBuffer`]); [`Target::new`] refuses
//! grids that would not fit the limits in [`MAX_SIDE`] and [`MAX_SAMPLES`]
//! instead of aborting.

mod gbuffer;

use glam::Vec3;

pub use gbuffer::{Deferred, GBuffer};

use crate::error::Error;

/// The largest width or height, in samples. Keeps the rasterizers'
/// fixed-point arithmetic inside its proven range (see `raster::exact`).
pub const MAX_SIDE: u32 = 1 << 15;

/// The largest number of samples in one target (64 Mi samples, 1.3 GiB).
pub const MAX_SAMPLES: u64 = 1 << 26;

/// A W×H grid of samples: colour, depth, coverage and fragment count.
#[derive(Clone, Debug)]
pub struct Target {
    width: u32,
    height: u32,
    /// Linear RGB, nominally 0..1.
    pub color: Vec<Vec3>,
    /// Depth in [0, 1], smaller is nearer; `f32::INFINITY` where empty.
    pub depth: Vec<f32>,
    /// Whether any fragment passed the depth test here.
    pub covered: Vec<bool>,
    /// Fragments generated here before any depth test (overdraw); zero
    /// after [`Target::stop_counting_fragments`].
    pub frags: Vec<u32>,
    /// Whether the pipeline counts fragments into `frags` (only the
    /// overdraw blitter reads them: a renderer for a terminal turns this
    /// off otherwise, saving a read-modify-write per sample and the
    /// counts' clear).
    counts_fragments: bool,
    /// The samples written through [`Target::mark`] since the last clear.
    dirty: Rect,
    /// The deferred shader's inputs (empty until a frame defers).
    pub gbuf: GBuffer,
    /// The index offset of bit `k` of a box of 8×8 samples
    /// (`8·row + column`) from its first sample: `row·width + column` (a
    /// load where the index took a shift, a mask, a product and two sums).
    pub(crate) box_offsets: [u32; 64],
}

/// A rectangle of samples or cells: columns `x0..x1`, rows `y0..y1`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Rect {
    /// First column.
    pub x0: u32,
    /// First row.
    pub y0: u32,
    /// One past the last column.
    pub x1: u32,
    /// One past the last row.
    pub y1: u32,
}

impl Rect {
    /// The empty rectangle (the identity of [`Rect::union`]).
    pub const EMPTY: Rect = Rect {
        x0: u32::MAX,
        y0: u32::MAX,
        x1: 0,
        y1: 0,
    };

    /// All of a `width × height` grid.
    #[must_use]
    #[inline]
    pub fn full(width: u32, height: u32) -> Rect {
        Rect {
            x0: 0,
            y0: 0,
            x1: width,
            y1: height,
        }
    }

    /// The `len` cells of row `y` from column `x0`.
    #[must_use]
    #[inline]
    pub fn row(x0: u32, len: u32, y: u32) -> Rect {
        Rect {
            x0,
            y0: y,
            x1: x0 + len,
            y1: y + 1,
        }
    }

    /// Whether it holds nothing.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        self.x0 >= self.x1 || self.y0 >= self.y1
    }

    /// The smallest rectangle holding both.
    #[must_use]
    pub fn union(self, o: Rect) -> Rect {
        Rect {
            x0: self.x0.min(o.x0),
            y0: self.y0.min(o.y0),
            x1: self.x1.max(o.x1),
            y1: self.y1.max(o.y1),
        }
    }

    /// The cells `cw × ch` samples each that this rectangle touches.
    #[must_use]
    pub fn to_cells(self, cw: u32, ch: u32) -> Rect {
        if self.is_empty() {
            return Rect::EMPTY;
        }
        Rect {
            x0: self.x0 / cw,
            y0: self.y0 / ch,
            x1: self.x1.div_ceil(cw),
            y1: self.y1.div_ceil(ch),
        }
    }
}

impl Target {
    /// A cleared target of `width × height` samples.
    pub fn new(width: u32, height: u32) -> Result<Self, Error> {
        check_size(width, height)?;
        let n = width as usize * height as usize;
        Ok(Target {
            width,
            height,
            color: vec![Vec3::ZERO; n],
            depth: vec![f32::INFINITY; n],
            covered: vec![false; n],
            frags: vec![0; n],
            counts_fragments: true,
            dirty: Rect::EMPTY,
            gbuf: GBuffer::default(),
            box_offsets: std::array::from_fn(|k| (k as u32 >> 3) * width + (k as u32 & 7)),
        })
    }

    /// Whether fragments are counted into `frags`.
    #[must_use]
    #[inline]
    pub fn counts_fragments(&self) -> bool {
        self.counts_fragments
    }

    /// Count one fragment at each of samples `at` (indices), if fragments
    /// are counted.
    #[inline(always)]
    pub fn count_fragments(&mut self, at: std::ops::Range<usize>) {
        if self.counts_fragments {
            for f in &mut self.frags[at] {
                *f += 1;
            }
        }
    }

    /// Stop counting fragments: `frags` stays zero from now on.
    pub fn stop_counting_fragments(&mut self) {
        self.counts_fragments = false;
        self.frags.fill(0);
    }

    /// Width in samples.
    #[must_use]
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in samples.
    #[must_use]
    pub fn height(&self) -> u32 {
        self.height
    }

    /// Reset the samples marked since the last clear to empty (colour is
    /// not cleared: it is only read where `covered` is set, and every write
    /// that sets `covered` writes the colour too), and return their
    /// rectangle. Exact as long as every write went through
    /// [`Target::mark`] (the pipeline's do; [`Target::plot`] does).
    pub fn clear_dirty(&mut self) -> Rect {
        let r = std::mem::replace(&mut self.dirty, Rect::EMPTY);
        // Empty after every resolve; cleared here too, so that nothing an
        // interrupted frame deferred is ever resolved.
        self.gbuf.queue.clear();
        if r.is_empty() {
            return r;
        }
        let w = self.width as usize;
        for y in r.y0 as usize..r.y1 as usize {
            let row = y * w + r.x0 as usize..y * w + r.x1 as usize;
            self.depth[row.clone()].fill(f32::INFINITY);
            self.covered[row.clone()].fill(false);
            if self.counts_fragments {
                self.frags[row].fill(0);
            }
        }
        r
    }

    /// The rectangle of samples marked since the last clear.
    #[must_use]
    pub fn dirty(&self) -> Rect {
        self.dirty
    }

    /// Record a write to `len` samples of row `y` from column `x0`.
    #[inline]
    pub fn mark(&mut self, x0: u32, len: u32, y: u32) {
        self.mark_rect(Rect::row(x0, len, y));
    }

    /// Record writes anywhere in `r`.
    #[inline]
    pub fn mark_rect(&mut self, r: Rect) {
        self.dirty = self.dirty.union(r);
    }

    /// Row-major index of sample (x, y); callers guarantee it is inside.
    #[must_use]
    #[inline]
    pub fn index(&self, x: u32, y: u32) -> usize {
        debug_assert!(x < self.width && y < self.height);
        y as usize * self.width as usize + x as usize
    }

    /// Mirror the rows (top ↔ bottom): for figures drawn with y up.
    pub fn flip_rows(&mut self) {
        let w = self.width as usize;
        let h = self.height as usize;
        if !self.dirty.is_empty() {
            self.dirty = Rect::full(self.width, self.height);
        }
        for y in 0..h / 2 {
            let (a, b) = (y * w, (h - 1 - y) * w);
            for x in 0..w {
                self.color.swap(a + x, b + x);
                self.depth.swap(a + x, b + x);
                self.covered.swap(a + x, b + x);
                self.frags.swap(a + x, b + x);
            }
        }
    }

    /// Write a sample unconditionally (no depth test): lines and overlays.
    pub fn plot(&mut self, x: i32, y: i32, color: Vec3) {
        if x < 0 || y < 0 || x as u32 >= self.width || y as u32 >= self.height {
            return;
        }
        let i = self.index(x as u32, y as u32);
        self.mark(x as u32, 1, y as u32);
        self.color[i] = color;
        self.covered[i] = true;
        self.count_fragments(i..i + 1);
    }
}

/// Validate a grid size against the rasterizer and memory limits.
pub fn check_size(width: u32, height: u32) -> Result<(), Error> {
    if width == 0 || height == 0 {
        return Err(Error::Size {
            width,
            height,
            why: "both sides must be at least 1".into(),
        });
    }
    if width > MAX_SIDE || height > MAX_SIDE {
        return Err(Error::Size {
            width,
            height,
            why: format!("each side is at most {MAX_SIDE} samples"),
        });
    }
    if u64::from(width) * u64::from(height) > MAX_SAMPLES {
        return Err(Error::Size {
            width,
            height,
            why: format!("at most {MAX_SAMPLES} samples in all"),
        });
    }
    Ok(())
}
