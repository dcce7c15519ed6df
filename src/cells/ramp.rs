//! The density ramp: luma → glyph.
//!
//! Input: a covered cell's luma `Y` (from the blitter) and a [`Ramp`] of
//! `n` glyphs, darkest first ([`DEFAULT`] or `--ramp`). Output: one glyph.
//! Cost: per cell a rounding, a multiply, a floor and an index
//! ([`Ramp::glyph`]); [`Ramp::new`] checks each glyph once.
//!
//! The index is `min(floor(y·n), n − 1)` (DESIGN §3) for `y` the luma
//! rounded to four decimals, as a double ([`kept_luma`]): the value the
//! JSON frame writes, multiplied and floored as a script that reads it
//! would, so the script finds the same glyph, even where `y·n` rounds
//! below a whole number (0.58 · 50 = 28.999999999999996).
//!
//! Covered samples always get a ramp glyph (black is the first, `.` in
//! the default ramp) and uncovered cells are background (a space), so
//! with the default ramp a user sees a surface's outline even where it is
//! unlit. A `--ramp` may itself contain a space (`" .:"`): covered cells
//! in that band then print as a space too, indistinguishable from
//! background in text (their colour and luma still differ).

use super::kept_luma;
use crate::error::Error;

/// The default surface ramp, darkest first.
pub const DEFAULT: &str = ".:-=+*#%@";

/// A glyph ramp of at least one glyph.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Ramp {
    glyphs: Vec<char>,
}

impl Default for Ramp {
    fn default() -> Self {
        Ramp {
            glyphs: DEFAULT.chars().collect(),
        }
    }
}

impl Ramp {
    /// A ramp from a string of glyphs, darkest first. Control characters
    /// and an empty string are refused.
    pub fn new(s: &str) -> Result<Self, Error> {
        let glyphs: Vec<char> = s.chars().collect();
        if glyphs.is_empty() {
            return Err(Error::invalid("--ramp", "needs at least one glyph"));
        }
        if let Some(c) = glyphs.iter().find(|c| c.is_control()) {
            return Err(Error::invalid(
                "--ramp",
                format!("control character {c:?} is not a glyph"),
            ));
        }
        if let Some(&c) = glyphs.iter().find(|&&c| !single_width(c)) {
            return Err(Error::invalid(
                "--ramp",
                format!(
                    "{c:?} (U+{:04X}) does not take exactly one cell, and a ramp's glyphs must (or the rows go out of line)",
                    u32::from(c)
                ),
            ));
        }
        Ok(Ramp { glyphs })
    }

    /// The glyph for luma `y` rounded to four decimals (NaN and
    /// negatives give the darkest).
    #[must_use]
    #[inline]
    pub fn glyph(&self, y: f32) -> char {
        let n = self.glyphs.len();
        // In 0..=n, so the cast neither saturates nor wraps.
        self.glyphs[((kept_luma(y) * n as f64).floor() as usize).min(n - 1)]
    }

    /// Number of glyphs.
    #[must_use]
    pub fn len(&self) -> usize {
        self.glyphs.len()
    }

    /// Never true: a ramp has at least one glyph.
    #[must_use]
    pub fn is_empty(&self) -> bool {
        false
    }
}

/// Whether `c` takes one terminal cell: not a combining or zero-width
/// character, and not East Asian wide or an emoji (the ranges terminals
/// draw two cells wide). A conservative table of the common blocks, not
/// the whole of Unicode's width data: it refuses what is known to break
/// the grid and accepts the box, block, Braille and Latin glyphs ramps use.
fn single_width(c: char) -> bool {
    let u = u32::from(c);
    let zero = matches!(u,
        0x0300..=0x036F | 0x0483..=0x0489 | 0x0591..=0x05BD | 0x0610..=0x061A
        | 0x064B..=0x065F | 0x0E31 | 0x0E34..=0x0E3A | 0x1AB0..=0x1AFF
        | 0x1DC0..=0x1DFF | 0x200B..=0x200F | 0x202A..=0x202E | 0x2060..=0x2064
        | 0x20D0..=0x20FF | 0xFE00..=0xFE0F | 0xFE20..=0xFE2F | 0xFEFF
        | 0xE0100..=0xE01EF);
    let wide = matches!(u,
        0x1100..=0x115F | 0x2E80..=0x303E | 0x3041..=0x33FF | 0x3400..=0x4DBF
        | 0x4E00..=0x9FFF | 0xA000..=0xA4CF | 0xAC00..=0xD7A3 | 0xF900..=0xFAFF
        | 0xFE30..=0xFE4F | 0xFF00..=0xFF60 | 0xFFE0..=0xFFE6 | 0x1F300..=0x1F64F
        | 0x1F900..=0x1F9FF | 0x20000..=0x3FFFD);
    !(zero || wide)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn index_is_floor_of_y_times_n_clamped() {
        let r = Ramp::default();
        assert_eq!(r.glyph(0.0), '.');
        assert_eq!(r.glyph(0.999 / 9.0), '.');
        assert_eq!(r.glyph(0.1112), ':');
        // 1/9 keeps four decimals, 0.1111, which is below 1/9.
        assert_eq!(r.glyph(1.0 / 9.0), '.');
        // Just above a boundary in f32, but not in the four decimals.
        assert_eq!(r.glyph(4.0 / 9.0 + 3e-6), '=');
        assert_eq!(r.glyph(0.4445), '+');
        // As a script computes it from the frame's 0.58: floor(28.999…).
        let fifty = Ramp::new(&('A'..='Z').chain('a'..='x').collect::<String>()).unwrap();
        assert_eq!(fifty.len(), 50);
        assert_eq!(fifty.glyph(0.58), 'c');
        assert_eq!(fifty.glyph(0.6), 'e');
        assert_eq!(r.glyph(0.5), '+');
        assert_eq!(r.glyph(1.0), '@');
        assert_eq!(r.glyph(7.0), '@');
        assert_eq!(r.glyph(-1.0), '.');
        assert_eq!(r.glyph(f32::NAN), '.');
    }

    #[test]
    fn empty_and_control_ramps_are_refused() {
        assert!(Ramp::new("").is_err());
        assert!(Ramp::new("a\tb").is_err());
        assert_eq!(Ramp::new("ab").unwrap().glyph(0.6), 'b');
    }

    /// Glyphs two cells wide or none at all would push or pull the rest of
    /// their row out of the grid; box, block, Braille and Latin ones pass.
    #[test]
    fn wide_and_zero_width_glyphs_are_refused() {
        for bad in ["日本語", "a\u{301}b", "a\u{200b}", "🙂", "ｘ"] {
            assert!(Ramp::new(bad).is_err(), "{bad:?}");
        }
        for good in [" .:-=+*#%@", " ░▒▓█", "⠁⠃⠇⡇⣇⣧⣷⣿", "éüñ", "─│┼"] {
            assert!(Ramp::new(good).is_ok(), "{good:?}");
        }
    }
}
