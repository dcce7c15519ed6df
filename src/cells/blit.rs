//! Blitters: samples → cells.
//!
//! Input: a [`Target`] whose size is the grid size times
//! [`Blit::samples_per_cell`] times the anti-aliasing factor `aa` on each
//! axis. Output: the [`Grid`] cells, colours and lumas.
//!
//! - `ramp` — one sample position per cell, glyph from the density ramp.
//! - `half` — two sample positions per cell (upper, lower): `▀` with the
//!   upper colour as foreground and the lower as background; square pixels.
//! - `braille` — 2×4 sample positions per cell, one dot each; for edges.
//! - `overdraw` — the fragment count at the cell's sample: `1`..`9`, `+`.
//!
//! With `aa > 1` each sample position is an `aa × aa` block of samples,
//! averaged (uncovered samples count as black, so silhouettes blend; the
//! average is of display values, see [`crate::cells`]); a position with no
//! covered sample is background. The overdraw blitter does not average:
//! with `aa > 1` it shows the largest count in the cell's block, where
//! DESIGN §3 says "the cell's sample" (there are `aa²` of them; the most
//! drawn one is what a fill rule's mistake shows as).
//!
//! The luma a cell keeps (JSON `luma`) is what the ramp chose its glyph
//! from. The other blitters choose their glyph by coverage (half,
//! braille) or by the count (overdraw), and keep the luma of the cell's
//! colour: half, the mean of its two halves (an uncovered half black,
//! averaged in floats, while its `rgb` is the mean of the halves' bytes);
//! braille, the mean of its covered dots; overdraw, its count's colour. Cost: one pass over the
//! samples, no allocation; [`blit_rect`] blits only a rectangle of cells
//! (the pipeline's dirty region).

use glam::{Vec3, Vec3A};

use super::ramp::Ramp;
use super::{Cell, Grid, Rgb, lane_bytes, luma, mean_lanes, rgb_lanes, to_rgb, to_rgb4};
use std::ops::Range;

use crate::target::{Rect, Target};

/// How samples become cells.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, clap::ValueEnum, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum Blit {
    /// One glyph per cell from a density ramp.
    #[default]
    Ramp,
    /// Upper-half blocks: two square pixels per cell, in colour.
    Half,
    /// Braille dots: 2×4 per cell.
    Braille,
    /// Fragments generated per sample, before the depth test.
    Overdraw,
}

impl Blit {
    /// Sample positions per cell (columns, rows).
    #[must_use]
    pub fn samples_per_cell(self) -> (u32, u32) {
        match self {
            Blit::Ramp | Blit::Overdraw => (1, 1),
            Blit::Half => (1, 2),
            Blit::Braille => (2, 4),
        }
    }

    /// The CLI name.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            Blit::Ramp => "ramp",
            Blit::Half => "half",
            Blit::Braille => "braille",
            Blit::Overdraw => "overdraw",
        }
    }
}

/// The averaged colour of one sample position, or `None` if uncovered.
#[inline]
fn position(t: &Target, x0: u32, y0: u32, aa: u32) -> Option<Vec3> {
    if aa == 1 {
        let i = t.index(x0, y0);
        return t.covered[i].then(|| t.color[i]);
    }
    let mut sum = Vec3::ZERO;
    let mut any = false;
    for y in y0..y0 + aa {
        for x in x0..x0 + aa {
            let i = t.index(x, y);
            if t.covered[i] {
                any = true;
                sum += t.color[i];
            }
        }
    }
    any.then(|| sum / (aa * aa) as f32)
}

/// Turn `target` into `grid` with the given blitter. The target must be
/// `grid.width() · sx · aa` by `grid.height() · sy · aa` samples.
pub fn blit(target: &Target, mode: Blit, aa: u32, ramp: &Ramp, grid: &mut Grid) {
    let all = Rect::full(grid.width(), grid.height());
    blit_rect(target, mode, aa, ramp, grid, all, true);
}

/// [`blit`] for the cells of `cells` only (clipped to the grid); the
/// others keep what they hold. Without `values`, the half blitter (no
/// anti-aliasing) leaves the cells' `rgb` and `luma` as they were — the
/// terminal encoders read only the cells — and saves about a third of its
/// work per covered cell. Cost: proportional to the rectangle.
pub fn blit_rect(
    target: &Target,
    mode: Blit,
    aa: u32,
    ramp: &Ramp,
    grid: &mut Grid,
    cells: Rect,
    values: bool,
) {
    let (sx, sy) = mode.samples_per_cell();
    debug_assert_eq!(target.width(), grid.width() * sx * aa);
    debug_assert_eq!(target.height(), grid.height() * sy * aa);
    let w = grid.width();
    let (x1, y1) = (cells.x1.min(w), cells.y1.min(grid.height()));
    if mode == Blit::Half && aa == 1 {
        return match values {
            true => half_rows::<true>(target, grid, cells.x0..x1, cells.y0..y1),
            false => half_rows::<false>(target, grid, cells.x0..x1, cells.y0..y1),
        };
    }
    for cy in cells.y0..y1 {
        for cx in cells.x0..x1 {
            let i = (cy * w + cx) as usize;
            let (x0, y0) = (cx * sx * aa, cy * sy * aa);
            let (cell, rgb, y) = match mode {
                Blit::Ramp => ramp_cell(target, x0, y0, aa, ramp),
                Blit::Half => half_cell(target, x0, y0, aa),
                Blit::Braille => braille_cell(target, x0, y0, aa),
                Blit::Overdraw => overdraw_cell(target, x0, y0, aa),
            };
            grid.cells[i] = cell;
            grid.rgb[i] = rgb;
            grid.luma[i] = y;
        }
    }
}

/// The half blitter without anti-aliasing, row by row over slices (the
/// interactive default, and the benchmarks'): no per-cell index maths or
/// bounds checks; the same cells as [`half_cell`] (and, with `VALUES`,
/// the same colours and luma). Without `VALUES`, four cells at a time:
/// their eight colours converted in six `Vec4` ([`to_rgb4`]), each cell
/// assembled by selects (~30 instructions a cell against ~40).
fn half_rows<const VALUES: bool>(t: &Target, grid: &mut Grid, xs: Range<u32>, ys: Range<u32>) {
    if xs.is_empty() {
        return;
    }
    let w = grid.width() as usize;
    let (x0, x1) = (xs.start as usize, xs.end as usize);
    for cy in ys.map(|y| y as usize) {
        let (up, lo) = (2 * cy * w, (2 * cy + 1) * w);
        let cells = &mut grid.cells[cy * w + x0..cy * w + x1];
        let rgb = &mut grid.rgb[cy * w + x0..cy * w + x1];
        let luma = &mut grid.luma[cy * w + x0..cy * w + x1];
        let (cu, cl) = (&t.covered[up + x0..up + x1], &t.covered[lo + x0..lo + x1]);
        let (pu, pl) = (&t.color[up + x0..up + x1], &t.color[lo + x0..lo + x1]);
        // Cells only: four at a time, unless all eight halves are empty.
        let mut start = 0;
        while !VALUES && start + 4 <= cells.len() {
            let k = start..start + 4;
            let (u4, l4) = (&cu[k.clone()], &cl[k.clone()]);
            start += 4;
            if u4 == [false; 4] && l4 == [false; 4] {
                cells[k].fill(Cell::BLANK);
                continue;
            }
            let four = |p: &[Vec3]| to_rgb4(p.try_into().expect("four colours"));
            let (ru, rl) = (four(&pu[k.clone()]), four(&pl[k.clone()]));
            for (j, cell) in cells[k].iter_mut().enumerate() {
                // The four cases as selects (an empty cell is `BLANK`).
                let (u, l) = (u4[j], l4[j]);
                *cell = Cell {
                    ch: if u {
                        '▀'
                    } else if l {
                        '▄'
                    } else {
                        ' '
                    },
                    fg: (u || l).then_some(if u { ru[j] } else { rl[j] }),
                    bg: (u && l).then_some(rl[j]),
                };
            }
        }
        for k in start..cells.len() {
            if VALUES {
                let (up, lo) = (cu[k].then(|| pu[k]), cl[k].then(|| pl[k]));
                (cells[k], rgb[k], luma[k]) = half_of(up, lo);
            } else {
                // Only the covered halves are converted: a cell is most
                // often all covered or all empty, so the branch predicts.
                cells[k] = match (cu[k], cl[k]) {
                    (false, false) => Cell::BLANK,
                    (true, false) => half_cell_in('▀', pu[k], None),
                    (false, true) => half_cell_in('▄', pl[k], None),
                    (true, true) => half_cell_in('▀', pu[k], Some(pl[k])),
                };
            }
        }
    }
}

/// A cell with the colour it came from: 8-bit colour and clamped luma.
type Blitted = (Cell, Rgb, f32);

/// A cell with nothing in it.
const BLANK: Blitted = (Cell::BLANK, [0; 3], 0.0);

/// Glyph `ch` in colour `c`, on the default background.
fn glyph_in(ch: char, c: Vec3) -> Blitted {
    let rgb = to_rgb(c);
    let cell = Cell {
        ch,
        fg: Some(rgb),
        bg: None,
    };
    (cell, rgb, luma(c).clamp(0.0, 1.0))
}

fn ramp_cell(t: &Target, x0: u32, y0: u32, aa: u32, ramp: &Ramp) -> Blitted {
    match position(t, x0, y0, aa) {
        Some(c) => {
            let y = luma(c);
            let rgb = to_rgb(c);
            let cell = Cell {
                ch: ramp.glyph(y),
                fg: Some(rgb),
                bg: None,
            };
            (cell, rgb, y.clamp(0.0, 1.0))
        }
        None => BLANK,
    }
}

fn half_cell(t: &Target, x0: u32, y0: u32, aa: u32) -> Blitted {
    half_of(position(t, x0, y0, aa), position(t, x0, y0 + aa, aa))
}

/// A half-block cell's glyph and colours from its upper and lower
/// colours (at least one of them covered), and the two halves as colours
/// and as [`rgb_lanes`]. An uncovered half is black in the cell's colour
/// (and converts to [0; 3]), so both halves are converted without
/// branching, and stay in float lanes until their bytes are stored.
#[inline(always)]
fn half_split(up: Option<Vec3>, lo: Option<Vec3>) -> (Cell, [Vec3A; 2], [Vec3A; 2]) {
    let (u, l) = (
        Vec3A::from(up.unwrap_or(Vec3::ZERO)),
        Vec3A::from(lo.unwrap_or(Vec3::ZERO)),
    );
    let (lu, ll) = (rgb_lanes(u), rgb_lanes(l));
    let (ru, rl) = (lane_bytes(lu), lane_bytes(ll));
    let (ch, fg, bg) = match (up.is_some(), lo.is_some()) {
        (true, false) => ('▀', ru, None),
        (false, true) => ('▄', rl, None),
        _ => ('▀', ru, Some(rl)),
    };
    (Cell { ch, fg: Some(fg), bg }, [u, l], [lu, ll])
}

/// A half-block cell of 8-bit colours.
#[inline(always)]
fn half_in(ch: char, fg: Rgb, bg: Option<Rgb>) -> Cell {
    Cell { ch, fg: Some(fg), bg }
}

/// A half-block cell: glyph `ch` in `fg`, on `bg` or the default (what
/// [`half_split`] gives for those halves, converting only these).
#[inline(always)]
fn half_cell_in(ch: char, fg: Vec3, bg: Option<Vec3>) -> Cell {
    half_in(ch, to_rgb(fg), bg.map(to_rgb))
}

/// A half-block cell from its upper and lower colours.
#[inline]
fn half_of(up: Option<Vec3>, lo: Option<Vec3>) -> Blitted {
    if up.is_none() && lo.is_none() {
        return BLANK;
    }
    let (cell, [u, l], [lu, ll]) = half_split(up, lo);
    // The cell's colour is the mean of its halves, averaged in 8 bits
    // (rounding up): within one step of averaging first.
    let rgb = lane_bytes(mean_lanes(lu, ll));
    (cell, rgb, luma(((u + l) * 0.5).into()).clamp(0.0, 1.0))
}

/// Braille dot bit for position (column 0..2, row 0..4) in a cell.
const BRAILLE_BITS: [[u32; 4]; 2] = [[0x01, 0x02, 0x04, 0x40], [0x08, 0x10, 0x20, 0x80]];

fn braille_cell(t: &Target, x0: u32, y0: u32, aa: u32) -> Blitted {
    let mut bits = 0;
    let mut sum = Vec3::ZERO;
    let mut n = 0;
    for (col, col_bits) in BRAILLE_BITS.iter().enumerate() {
        for (row, bit) in col_bits.iter().enumerate() {
            if let Some(c) = position(t, x0 + col as u32 * aa, y0 + row as u32 * aa, aa) {
                bits |= bit;
                sum += c;
                n += 1;
            }
        }
    }
    if n == 0 {
        return BLANK;
    }
    glyph_in(char::from_u32(0x2800 + bits).unwrap_or('?'), sum / n as f32)
}

/// Overdraw glyph and colour: the count, green for 1, yellow 2, red more.
fn overdraw_cell(t: &Target, x0: u32, y0: u32, aa: u32) -> Blitted {
    let mut n = 0;
    for y in y0..y0 + aa {
        for x in x0..x0 + aa {
            n = n.max(t.frags[t.index(x, y)]);
        }
    }
    if n == 0 {
        return BLANK;
    }
    let ch = if n >= 10 {
        '+'
    } else {
        char::from_digit(n, 10).unwrap_or('+')
    };
    let color = match n {
        1 => Vec3::new(0.3, 0.9, 0.3),
        2 => Vec3::new(1.0, 0.85, 0.2),
        _ => Vec3::new(1.0, 0.25, 0.2),
    };
    glyph_in(ch, color)
}
