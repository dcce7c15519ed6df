//! Plain-text frames: glyphs only, no escapes.
//!
//! Input: a [`Grid`]. Output: H lines of W glyphs, each ending in `\n`.
//! Cost: one pass over the cells into a reused `String`.

use crate::cells::palette::ColorMode;
use crate::cells::{Cell, Grid};

/// The glyph to print for a cell in `mode`: a half block that needs its
/// background colour to mean "both halves covered" becomes a full block
/// when there are no colours.
#[must_use]
#[inline]
pub fn glyph(c: &Cell, mode: ColorMode) -> char {
    if mode == ColorMode::None && c.ch == '▀' && c.bg.is_some() {
        '█'
    } else {
        c.ch
    }
}

/// The glyphs of row `y` as text prints them.
pub fn row(grid: &Grid, y: u32) -> impl Iterator<Item = char> + '_ {
    (0..grid.width()).filter_map(move |x| grid.get(x, y).map(|c| glyph(c, ColorMode::None)))
}

/// Append `grid` as text lines to `out`.
pub fn encode(grid: &Grid, out: &mut String) {
    for y in 0..grid.height() {
        out.extend(row(grid, y));
        out.push('\n');
    }
}

/// Several frames as text, separated by form-feed lines.
#[must_use]
pub fn encode_frames(grids: &[crate::cells::Grid]) -> String {
    let mut out = String::new();
    for (k, g) in grids.iter().enumerate() {
        if k > 0 {
            out.push_str(super::FRAME_SEPARATOR);
        }
        encode(g, &mut out);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frames_are_lines_separated_by_form_feed() {
        let a = Grid::from_lines(&["ab", "cd"]);
        let b = Grid::from_lines(&["ef", "gh"]);
        assert_eq!(encode_frames(&[a, b]), "ab\ncd\n\u{c}\nef\ngh\n");
    }
}
