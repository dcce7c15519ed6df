//! The sample framebuffer the rasterizers write into.
//!
//! Input: fragments (sample index, colour, depth) from the pipeline. Output:
//! per-sample colour, depth, coverage and fragment count, read by the
//! blitters in [`crate::cells`].
//!
//! Storage is structure-of-arrays (one `Vec` per quantity, row-major), so a
//! clear is four `fill`s and the depth test touches one dense array. Memory
//! is 24 bytes per sample; [`Target::new`] refuses grids that would not fit
//! the limits in [`MAX_SIDE`] and [`MAX_SAMPLES`] instead of aborting.

use glam::Vec3;

use crate::error::Error;

/// The largest width or height, in samples. Keeps the rasterizers'
/// fixed-point arithmetic inside its proven range (see `raster::exact`).
pub const MAX_SIDE: u32 = 1 << 15;

/// The largest number of samples in one target (64 Mi samples, 1.5 GiB).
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
    /// Fragments generated here before any depth test (overdraw).
    pub frags: Vec<u32>,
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
        })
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

    /// Reset every sample to empty, keeping the allocation. Colour is not
    /// cleared: it is only read where `covered` is set, and every write
    /// that sets `covered` writes the colour too.
    pub fn clear(&mut self) {
        self.depth.fill(f32::INFINITY);
        self.covered.fill(false);
        self.frags.fill(0);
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
        self.color[i] = color;
        self.covered[i] = true;
        self.frags[i] += 1;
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
