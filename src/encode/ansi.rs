//! ANSI frames: glyphs with SGR colour escapes, written byte by byte here
//! (not through crossterm's colour commands) so output is byte-stable.
//!
//! Input: a [`Grid`] and a [`ColorMode`]. Output: H lines; an SGR sequence
//! only where the colours change from the previous cell, and a reset
//! (`ESC[0m`) before each newline so a line never bleeds colour. Cost: one
//! pass, one reused `String`.

use super::text::glyph;
use crate::cells::palette::{ColorMode, quantize, to_16, to_256};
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

/// Append the SGR parameters that set the foreground (`fg`) or
/// background colour `c` in `mode` (nothing for [`ColorMode::None`]).
pub fn sgr(mode: ColorMode, c: Rgb, fg: bool, out: &mut String) {
    let base = if fg { "38" } else { "48" };
    match mode {
        ColorMode::Truecolor => {
            out.push_str(base);
            out.push_str(";2");
            for v in c {
                out.push(';');
                push_decimal(out, u32::from(v));
            }
        }
        ColorMode::C256 => {
            out.push_str(base);
            out.push_str(";5;");
            push_decimal(out, u32::from(to_256(c)));
        }
        ColorMode::C16 => {
            let i = u32::from(to_16(c));
            let code = match (fg, i < 8) {
                (true, true) => 30 + i,
                (true, false) => 90 + i - 8,
                (false, true) => 40 + i,
                (false, false) => 100 + i - 8,
            };
            push_decimal(out, code);
        }
        ColorMode::None => {}
    }
}

/// Append `v` in decimal, as `{}` formats it, without the formatter's
/// machinery: the escapes' numbers are written several times a cell
/// that changes colour, and `core::fmt` spent ~60 instructions on each.
pub fn push_decimal(out: &mut String, v: u32) {
    let mut digits = [0u8; 10];
    let mut n = v;
    let mut i = digits.len();
    loop {
        i -= 1;
        digits[i] = b'0' + (n % 10) as u8;
        n /= 10;
        if n == 0 {
            break;
        }
    }
    for &d in &digits[i..] {
        out.push(char::from(d));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn push_decimal_writes_what_display_writes() {
        let mut s = String::new();
        for v in (0..=20_000).chain([99_999, 100_000, 1 << 31, u32::MAX]) {
            s.clear();
            push_decimal(&mut s, v);
            assert_eq!(s, v.to_string());
        }
    }

    #[test]
    fn sgr_codes() {
        let mut s = String::new();
        sgr(ColorMode::Truecolor, [1, 2, 3], true, &mut s);
        assert_eq!(s, "38;2;1;2;3");
        s.clear();
        sgr(ColorMode::C256, [255, 0, 0], false, &mut s);
        assert_eq!(s, "48;5;196");
        s.clear();
        sgr(ColorMode::C16, [255, 0, 0], true, &mut s);
        assert_eq!(s, "91");
    }
}
