//! The character-cell framebuffer: what a terminal can show.
//!
//! Input: a [`Target`](crate::target::Target) of samples. Output: a [`Grid`]
//! of cells — a glyph, a foreground and an optional background colour, plus
//! per cell a colour and a luma the JSON frame reports (the ramp's glyph is
//! chosen from that luma; the other blitters' glyphs follow coverage or the
//! fragment count, and their luma is that of the cell's colour). The
//! encoders in [`crate::encode`] turn a grid into bytes.
//!
//! [`blit`] holds the blitters (samples → cells), [`ramp`] the density ramp
//! glyph choice, [`palette`] the colour depth (`--color`): quantization
//! to 256 or 16 colours and the `auto` decision.
//!
//! Colours are display values: a colour in 0..1 is an sRGB-encoded value,
//! as the terminal takes it, never linear light. The Phong sums of
//! `shade.rs` go straight to bytes ([`to_rgb`]) with no linearisation or
//! transfer curve, and the `--aa` average, the half blitter's mean of its
//! two halves and the Rec. 709 weights of [`luma`] are all applied to the
//! encoded values: `Y` is luma (Y′), not the luminance DESIGN §3 names.
//!
//! Cost: the blitters make one pass over the cells they blit (see
//! [`blit`]); a colour's conversion ([`to_rgb`]) and its [`luma`] are a
//! few arithmetic operations each, without a branch.

pub mod blit;
pub mod palette;
pub mod ramp;

use glam::{Vec3, Vec3A, Vec4};

/// An 8-bit sRGB-style colour as sent to the terminal.
pub type Rgb = [u8; 3];

/// Convert a 0..1 colour to 8 bits (clamped; NaN becomes 0).
#[must_use]
#[inline]
pub fn to_rgb(c: Vec3) -> Rgb {
    lane_bytes(rgb_lanes(c.into()))
}

/// 2²³: added to a float in [0, 2²³), it leaves the integer part in the
/// low mantissa bits.
const MAGIC: f32 = 8_388_608.0;

/// [`to_rgb`] in float lanes: each lane is `MAGIC` plus the 8-bit value,
/// so [`lane_bytes`] reads the bytes off the bits and callers can keep
/// computing in lanes (the half blitter averages two of them).
#[inline]
pub(crate) fn rgb_lanes(c: Vec3A) -> Vec3A {
    // Clamp (`max` keeps its second operand where the first is NaN, SSE
    // `maxps`, so NaN maps to 0), then round by + ½ and truncation, as
    // `(v.min(1) * 255 + 0.5) as u8` does. The truncation is done in the
    // float lanes — adding 2^23 rounds y ∈ [½, 255½] to an integer r, and
    // r − (r > y) is ⌊y⌋ — because a float → int conversion of each lane
    // costs more than the rest of the function (saturation and NaN checks).
    // The 1 is taken off `t = r + 2^23` itself (exact: `t` is an integer
    // under 2²⁴), which is `⌊y⌋ + 2^23` without adding 2^23 back.
    let y = c.max(Vec3A::ZERO).min(Vec3A::ONE) * 255.0 + Vec3A::splat(0.5);
    let t = y + Vec3A::splat(MAGIC);
    let r = t - Vec3A::splat(MAGIC);
    t - Vec3A::select(r.cmpgt(y), Vec3A::ONE, Vec3A::ZERO)
}

/// [`to_rgb`] for four colours at once: their twelve channels read as
/// three `Vec4` straight from memory (the conversion is the same for every
/// channel, so how the colours interleave in the lanes does not matter),
/// and the bytes taken off in the same order — the same bytes as four
/// [`to_rgb`], in about half the instructions (no `Vec3` → `Vec3A` load
/// per colour, four lanes used of four).
#[must_use]
#[inline]
pub(crate) fn to_rgb4(c: &[Vec3; 4]) -> [Rgb; 4] {
    let f: &[f32; 12] = bytemuck::cast_ref(c);
    let lanes = [0, 4, 8].map(|i| rgb_lanes4(Vec4::from_slice(&f[i..i + 4])).to_array());
    let b: [f32; 12] = bytemuck::cast(lanes);
    std::array::from_fn(|j| [0, 1, 2].map(|ch| b[3 * j + ch].to_bits() as u8))
}

/// [`rgb_lanes`] on four lanes.
#[inline(always)]
fn rgb_lanes4(c: Vec4) -> Vec4 {
    let y = c.max(Vec4::ZERO).min(Vec4::ONE) * 255.0 + Vec4::splat(0.5);
    let t = y + Vec4::splat(MAGIC);
    let r = t - Vec4::splat(MAGIC);
    t - Vec4::select(r.cmpgt(y), Vec4::ONE, Vec4::ZERO)
}

/// The mean of two [`rgb_lanes`] values, rounding up, in the same form:
/// `⌊(a + b + 1)/2⌋`. The sum is an integer, so `s/2 − ¼` is a quarter off
/// an integer and rounds, on adding `MAGIC`, to the floor of `s/2`.
#[inline]
pub(crate) fn mean_lanes(a: Vec3A, b: Vec3A) -> Vec3A {
    let s = (a - Vec3A::splat(MAGIC)) + (b - Vec3A::splat(MAGIC)) + Vec3A::ONE;
    (s * 0.5 - Vec3A::splat(0.25)) + Vec3A::splat(MAGIC)
}

/// The three bytes of an [`rgb_lanes`] value.
#[inline]
pub(crate) fn lane_bytes(v: Vec3A) -> Rgb {
    let bits = v.to_array().map(f32::to_bits);
    [bits[0] as u8, bits[1] as u8, bits[2] as u8]
}

/// Rec. 709 luma of a 0..1 colour: `Y = 0.2126 R + 0.7152 G + 0.0722 B`.
#[must_use]
pub fn luma(c: Vec3) -> f32 {
    0.2126 * c.x + 0.7152 * c.y + 0.0722 * c.z
}

/// Steps of 1 in the luma a cell keeps: four decimals, finer than any ramp.
pub const LUMA_STEPS: u32 = 10_000;

/// A luma clamped to 0..1 and rounded to four decimals (NaN counts as 0),
/// as the double a reader of the decimal gets. The ramp chooses its glyph
/// from this value and the JSON frame writes it, so a script that reads
/// `luma` finds the glyph again with `floor(luma · n)`.
#[must_use]
#[inline]
pub fn kept_luma(y: f32) -> f64 {
    let steps = if y > 0.0 {
        (y.min(1.0) * LUMA_STEPS as f32).round()
    } else {
        0.0
    };
    f64::from(steps) / f64::from(LUMA_STEPS)
}

/// One character cell.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct Cell {
    /// The glyph.
    pub ch: char,
    /// Foreground colour; `None` is the terminal's default.
    pub fg: Option<Rgb>,
    /// Background colour; `None` is the terminal's default.
    pub bg: Option<Rgb>,
}

impl Cell {
    /// An empty cell: a space in the default colours.
    pub const BLANK: Cell = Cell {
        ch: ' ',
        fg: None,
        bg: None,
    };
}

/// A W×H grid of cells, with per cell the colour and luma it came from.
#[derive(Clone, Debug, PartialEq)]
pub struct Grid {
    width: u32,
    height: u32,
    /// Row-major cells.
    pub cells: Vec<Cell>,
    /// Row-major colour before palette quantization (JSON `rgb`).
    pub rgb: Vec<Rgb>,
    /// Row-major luma (JSON `luma`): the one the ramp chose its glyph
    /// from; for the other blitters that of the cell's colour.
    pub luma: Vec<f32>,
}

impl Grid {
    /// A blank grid.
    #[must_use]
    pub fn new(width: u32, height: u32) -> Self {
        let n = width as usize * height as usize;
        Grid {
            width,
            height,
            cells: vec![Cell::BLANK; n],
            rgb: vec![[0; 3]; n],
            luma: vec![0.0; n],
        }
    }

    /// A grid from text lines (as tests draw expected frames); lines are
    /// padded with spaces to the longest.
    #[must_use]
    pub fn from_lines<S: AsRef<str>>(lines: &[S]) -> Self {
        let w = lines
            .iter()
            .map(|l| l.as_ref().chars().count())
            .max()
            .unwrap_or(0);
        let mut g = Grid::new(w as u32, lines.len() as u32);
        for (y, l) in lines.iter().enumerate() {
            g.text(0, y as u32, l.as_ref(), None);
        }
        g
    }

    /// Width in cells.
    #[must_use]
    pub fn width(&self) -> u32 {
        self.width
    }

    /// Height in cells.
    #[must_use]
    pub fn height(&self) -> u32 {
        self.height
    }

    /// The cell at (x, y), if inside.
    #[must_use]
    pub fn get(&self, x: u32, y: u32) -> Option<&Cell> {
        (x < self.width && y < self.height).then(|| &self.cells[(y * self.width + x) as usize])
    }

    /// Set the cell at (x, y); outside is ignored. Its values (`rgb`,
    /// `luma`) stay: see [`Grid::draw_over`].
    pub fn set(&mut self, x: i32, y: i32, cell: Cell) {
        if let Some(i) = self.index(x, y) {
            self.cells[i] = cell;
        }
    }

    /// Set a cell drawn over the frame (culled edges, markers, labels):
    /// with a foreground colour, that colour and its luma become the
    /// cell's values, so the JSON frame's `rgb` is what is drawn; without
    /// one they stay.
    pub fn draw_over(&mut self, x: i32, y: i32, cell: Cell) {
        if let Some(i) = self.index(x, y) {
            self.cells[i] = cell;
            if let Some(c) = cell.fg {
                self.rgb[i] = c;
                self.luma[i] = luma(Vec3::from(c.map(f32::from)) / 255.0).clamp(0.0, 1.0);
            }
        }
    }

    fn index(&self, x: i32, y: i32) -> Option<usize> {
        (x >= 0 && y >= 0 && (x as u32) < self.width && (y as u32) < self.height)
            .then(|| (y as u32 * self.width + x as u32) as usize)
    }

    /// Write `s` from (x, y) rightwards, clipped to the grid (as
    /// [`Grid::draw_over`]).
    pub fn text(&mut self, x: u32, y: u32, s: &str, fg: Option<Rgb>) {
        for (k, ch) in s.chars().enumerate() {
            self.draw_over(x as i32 + k as i32, y as i32, Cell { ch, fg, bg: None });
        }
    }

    /// Copy `other` into this grid with its top-left corner at (x, y).
    pub fn paste(&mut self, x: u32, y: u32, other: &Grid) {
        for oy in 0..other.height {
            for ox in 0..other.width {
                let (tx, ty) = (x + ox, y + oy);
                if tx < self.width && ty < self.height {
                    let (i, j) = ((ty * self.width + tx) as usize, (oy * other.width + ox) as usize);
                    self.cells[i] = other.cells[j];
                    self.rgb[i] = other.rgb[j];
                    self.luma[i] = other.luma[j];
                }
            }
        }
    }

    /// The glyphs of row `y` as a string.
    #[must_use]
    pub fn row_text(&self, y: u32) -> String {
        let w = self.width as usize;
        self.cells[y as usize * w..(y as usize + 1) * w]
            .iter()
            .map(|c| c.ch)
            .collect()
    }

    /// All rows as strings.
    #[must_use]
    pub fn lines(&self) -> Vec<String> {
        (0..self.height).map(|y| self.row_text(y)).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn to_rgb_clamps_rounds_and_maps_nan_to_zero() {
        // The scalar definition, value by value.
        let q = |v: f32| {
            if v > 0.0 {
                (v.min(1.0) * 255.0 + 0.5) as u8
            } else {
                0
            }
        };
        let mut vals = vec![
            f32::NAN,
            f32::INFINITY,
            f32::NEG_INFINITY,
            -0.0,
            1e-30,
            1.0,
            1.5,
            -2.0,
        ];
        vals.extend((0..=4096).map(|i| i as f32 / 4096.0));
        vals.extend((0..=255).map(|i| (i as f32 + 0.5) / 255.0));
        // Every 997th float from 0 to 1 (ties and near-ties included).
        vals.extend((0..=1.0f32.to_bits()).step_by(997).map(f32::from_bits));
        for &v in &vals {
            let c = Vec3::new(v, 1.0 - v, v * 0.5);
            assert_eq!(to_rgb(c), [q(c.x), q(c.y), q(c.z)], "{c}");
        }
        assert_eq!(to_rgb(Vec3::NAN), [0; 3]);
        // Four at a time: each colour's bytes where its channels fall in
        // any lane of the three vectors.
        for (i, w) in vals.windows(7).enumerate().step_by(3) {
            let c: [Vec3; 4] = std::array::from_fn(|j| Vec3::new(w[j], w[j + 1], w[(j + 2 + i) % 7]));
            assert_eq!(to_rgb4(&c), c.map(to_rgb), "{c:?}");
        }
    }

    #[test]
    fn the_lane_mean_is_the_byte_mean_rounding_up() {
        // Every pair of bytes, in all three lanes.
        for a in 0..=255u8 {
            for b in 0..=255u8 {
                let byte = |v: u8| Vec3A::splat(f32::from(v) + MAGIC);
                let want = ((u16::from(a) + u16::from(b) + 1) >> 1) as u8;
                assert_eq!(lane_bytes(mean_lanes(byte(a), byte(b))), [want; 3], "{a} {b}");
            }
        }
    }
}
