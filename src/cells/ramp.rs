//! The density ramp: luma → glyph.
//!
//! Index `min(floor(Y·n), n − 1)` into a ramp of `n` glyphs, darkest first.
//! Covered samples always get a ramp glyph (black is `.`); only uncovered
//! cells are background (a space), so a user sees a surface's outline even
//! where it is unlit.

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
        Ok(Ramp { glyphs })
    }

    /// The glyph for luma `y` (NaN and negatives give the darkest).
    #[must_use]
    #[inline]
    pub fn glyph(&self, y: f32) -> char {
        let n = self.glyphs.len();
        // NaN fails the comparison and maps to 0, like a negative luma.
        let i = if y > 0.0 {
            ((y * n as f32) as usize).min(n - 1)
        } else {
            0
        };
        self.glyphs[i]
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

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn index_is_floor_of_y_times_n_clamped() {
        let r = Ramp::default();
        assert_eq!(r.glyph(0.0), '.');
        assert_eq!(r.glyph(0.999 / 9.0), '.');
        assert_eq!(r.glyph(1.0 / 9.0), ':');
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
}
