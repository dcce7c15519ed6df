//! The interactive encoder: the fewest bytes that turn the last frame
//! written into the new one.
//!
//! Input: successive [`Grid`]s of the terminal's size. Output: one byte
//! buffer per frame, wrapped in synchronized update (`CSI ?2026h` …
//! `CSI ?2026l`) so the terminal never shows a half-drawn frame.
//!
//! The encoder remembers what the terminal shows (`screen`), the cursor
//! and the current SGR pen. For each changed cell it moves the cursor only
//! when the cell is not where the cursor already is — and for a short gap
//! it rewrites the unchanged cells in between instead, when that is
//! cheaper than a move — and changes the pen only when the colour changes.
//! With a `tolerance` > 0, a cell whose colours are within that many 8-bit
//! steps per channel of what the screen shows is left alone, and a cell
//! within it of the current pen reuses the pen: fewer escapes for changes
//! no one can see. What the screen shows is what was written, so it stays
//! within the tolerance of each frame's colours and never creeps away
//! (tested on drifting colours). The tolerance matters in truecolor only:
//! the 256 and 16 palettes' entries are further apart than any tolerance
//! the session uses (2). An unchanged frame costs just the wrapper.
//!
//! Cost: one pass over the cells; the buffer is reused. In truecolor a
//! cell the screen shows as it is costs one compare; in the palette modes
//! the screen holds quantized colours, so an unchanged cell is quantized
//! again before it compares equal (`same`): O(1) in 256 colours, a scan of
//! 16 entries in 16.

use super::ansi::push_decimal;
use super::ansi::{Pen, pen, set_pen};
use super::text::glyph;
use crate::cells::palette::ColorMode;
use crate::cells::{Cell, Grid, Rgb};

/// Begin synchronized update (DEC mode 2026).
pub const SYNC_BEGIN: &str = "\x1b[?2026h";
/// End synchronized update.
pub const SYNC_END: &str = "\x1b[?2026l";

/// Diffing encoder state.
#[derive(Clone, Debug)]
pub struct DiffEncoder {
    mode: ColorMode,
    tolerance: u8,
    /// What the terminal shows: displayed glyphs, quantized pens.
    screen: Option<Grid>,
    cursor: Option<(u32, u32)>,
    pen: Pen,
    buf: String,
}

impl DiffEncoder {
    /// An encoder for `mode`; `tolerance` is in 8-bit steps per channel.
    #[must_use]
    pub fn new(mode: ColorMode, tolerance: u8) -> Self {
        DiffEncoder {
            mode,
            tolerance,
            screen: None,
            cursor: None,
            pen: Pen::default(),
            buf: String::new(),
        }
    }

    /// Forget what the terminal shows: the next frame is a full redraw
    /// (after a resize, or on request).
    pub fn invalidate(&mut self) {
        self.screen = None;
        self.cursor = None;
    }

    fn close(&self, a: Option<Rgb>, b: Option<Rgb>) -> bool {
        match (a, b) {
            (None, None) => true,
            (Some(a), Some(b)) => (0..3).all(|i| a[i].abs_diff(b[i]) <= self.tolerance),
            _ => false,
        }
    }

    /// Whether the screen cell `s` (as displayed: glyph and quantized
    /// pen) can stay as it is for the new cell `c`. True when `c` is `s`:
    /// the displayed glyph and pen are fixed points of [`glyph`] and
    /// [`pen`] (a quantized colour quantizes to itself; with no colour the
    /// pen is empty, so a `▀` on screen has no background to turn it into
    /// `█`), and a reused pen is one within the tolerance.
    fn same(&self, s: &Cell, c: &Cell) -> bool {
        let pc = pen(self.mode, c);
        s.ch == glyph(c, self.mode) && self.close(s.fg, pc.fg) && self.close(s.bg, pc.bg)
    }

    /// Encode `grid` as the bytes that redraw the terminal; returns them
    /// (valid until the next call).
    pub fn encode(&mut self, grid: &Grid) -> &str {
        self.buf.clear();
        self.buf.push_str(SYNC_BEGIN);
        let full = self
            .screen
            .as_ref()
            .is_none_or(|s| s.width() != grid.width() || s.height() != grid.height());
        if full {
            // Unknown terminal state: reset the pen, home, clear.
            self.buf.push_str("\x1b[0m\x1b[H\x1b[2J");
            self.pen = Pen::default();
            self.cursor = Some((0, 0));
            self.screen = Some(Grid::new(grid.width(), grid.height()));
        }
        let mut screen = self
            .screen
            .take()
            .unwrap_or_else(|| Grid::new(grid.width(), grid.height()));
        let w = grid.width();
        for y in 0..grid.height() {
            let row = (y * w) as usize..((y + 1) * w) as usize;
            let mut x = 0;
            while x < w {
                if !full {
                    // In truecolor most cells are what the screen shows,
                    // as it shows them: skipped by a compare, before the
                    // pen's quantization and the tolerance (`same` holds
                    // for them: see there).
                    let (g, s) = (&grid.cells[row.clone()], &screen.cells[row.clone()]);
                    match g[x as usize..]
                        .iter()
                        .zip(&s[x as usize..])
                        .position(|(c, s)| c != s)
                    {
                        Some(k) => x += k as u32,
                        None => break,
                    }
                }
                let i = (y * w + x) as usize;
                let c = grid.cells[i];
                if !full && self.same(&screen.cells[i], &c) {
                    x += 1;
                    continue;
                }
                if full && c == Cell::BLANK && screen.cells[i] == Cell::BLANK {
                    x += 1; // the clear already drew it
                    continue;
                }
                self.move_to(x, y, grid, &mut screen);
                self.put(c, &mut screen, i);
                self.cursor = if x + 1 < w { Some((x + 1, y)) } else { None };
                x += 1;
            }
        }
        self.screen = Some(screen);
        self.buf.push_str(SYNC_END);
        &self.buf
    }

    /// Write one cell at the cursor with the right pen.
    fn put(&mut self, c: Cell, screen: &mut Grid, i: usize) {
        let mut want = pen(self.mode, &c);
        // Within tolerance of the current pen: reuse it.
        if self.close(self.pen.fg, want.fg) && self.close(self.pen.bg, want.bg) {
            want = self.pen;
        }
        set_pen(self.mode, self.pen, want, &mut self.buf);
        self.pen = want;
        let ch = glyph(&c, self.mode);
        self.buf.push(ch);
        screen.cells[i] = Cell {
            ch,
            fg: want.fg,
            bg: want.bg,
        };
    }

    /// Move the cursor to (x, y) as cheaply as possible: nothing if it is
    /// there, rewriting a short run of unchanged cells when that is shorter
    /// than an escape, else a relative or absolute move.
    fn move_to(&mut self, x: u32, y: u32, grid: &Grid, screen: &mut Grid) {
        if let Some((cx, cy)) = self.cursor {
            if (cx, cy) == (x, y) {
                return;
            }
            if cy == y && cx < x {
                let gap = x - cx;
                // Rewrite the gap when it is short and needs no pen change.
                let w = grid.width();
                let cheap = gap <= 3
                    && (cx..x).all(|gx| {
                        let s = screen.cells[(y * w + gx) as usize];
                        Pen { fg: s.fg, bg: s.bg } == self.pen && s.ch.is_ascii()
                    });
                if cheap {
                    for gx in cx..x {
                        self.buf.push(screen.cells[(y * w + gx) as usize].ch);
                    }
                } else {
                    self.buf.push_str("\x1b[");
                    push_decimal(&mut self.buf, gap);
                    self.buf.push('C');
                }
                return;
            }
        }
        self.buf.push_str("\x1b[");
        push_decimal(&mut self.buf, y + 1);
        self.buf.push(';');
        push_decimal(&mut self.buf, x + 1);
        self.buf.push('H');
    }
}

/// The naive redraw the diff is measured against: home, then every cell
/// with both colours set explicitly (the terminal default as black), as
/// a renderer that ignores what is on screen would send it.
#[must_use]
pub fn full_redraw_bytes(grid: &Grid, mode: ColorMode) -> usize {
    let mut s = String::from("\x1b[H");
    for y in 0..grid.height() {
        if y > 0 {
            s.push_str("\r\n");
        }
        for x in 0..grid.width() {
            let c = grid.get(x, y).copied().unwrap_or(Cell::BLANK);
            let p = pen(mode, &c);
            s.push_str("\x1b[");
            super::ansi::sgr(mode, p.fg.unwrap_or([0; 3]), true, &mut s);
            s.push(';');
            super::ansi::sgr(mode, p.bg.unwrap_or([0; 3]), false, &mut s);
            s.push('m');
            s.push(glyph(&c, mode));
        }
    }
    s.len()
}
