//! ANSI frames: glyphs with SGR colour escapes, written byte by byte here
//! (not through crossterm's colour commands) so output is byte-stable.
//!
//! Input: a [`Grid`] and a [`ColorMode`]. Output: H lines; an SGR sequence
//! only where the colours change from the previous cell, and a reset
//! (`ESC[0m`) before each newline so a line never bleeds colour. Cost: one
//! pass, one reused `String`.

use super::text::glyph;
use crate::cells::palette::{ColorMode, quantize, sgr};
use crate::cells::{Cell, Grid, Rgb};

/// The colours an SGR sequence has set.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Pen {
    /// Foreground.
    pub fg: Option<Rgb>,
    /// Background.
    pub bg: Option<Rgb>,
}

/// Append the SGR that moves the terminal from `from` to `to` (nothing if
/// equal). A colour returning to the default resets and re-sets.
pub fn set_pen(mode: ColorMode, from: Pen, to: Pen, out: &mut String) {
    if from == to || mode == ColorMode::None {
        return;
    }
    out.push_str("\x1b[");
    let reset = (from.fg.is_some() && to.fg.is_none()) || (from.bg.is_some() && to.bg.is_none());
    let mut first = true;
    let mut sep = |out: &mut String| {
        if !first {
            out.push(';');
        }
        first = false;
    };
    if reset {
        sep(out);
        out.push('0');
    }
    if let Some(c) = to.fg
        && (reset || from.fg != to.fg)
    {
        sep(out);
        sgr(mode, c, true, out);
    }
    if let Some(c) = to.bg
        && (reset || from.bg != to.bg)
    {
        sep(out);
        sgr(mode, c, false, out);
    }
    out.push('m');
}

/// The pen a cell needs in `mode`: colours quantized to the palette, so
/// two colours that map to the same entry need no new escape.
#[must_use]
pub fn pen(mode: ColorMode, c: &Cell) -> Pen {
    let q = |x: Option<Rgb>| x.map(|v| quantize(mode, v));
    match mode {
        ColorMode::None => Pen::default(),
        _ => Pen {
            fg: q(c.fg),
            bg: q(c.bg),
        },
    }
}

/// Append `grid` as ANSI lines to `out`.
pub fn encode(grid: &Grid, mode: ColorMode, out: &mut String) {
    for y in 0..grid.height() {
        let mut cur = Pen::default();
        for x in 0..grid.width() {
            let Some(c) = grid.get(x, y) else { continue };
            let p = pen(mode, c);
            set_pen(mode, cur, p, out);
            cur = p;
            out.push(glyph(c, mode));
        }
        set_pen(mode, cur, Pen::default(), out);
        out.push('\n');
    }
}
