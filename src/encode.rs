//! Encoders: cell grids → bytes.
//!
//! Input: one or more [`Grid`](crate::cells::Grid)s. Output: bytes, one
//! format per submodule — plain text (`text`), ANSI SGR bytes (`ansi`),
//! JSON lines (`json`), the interactive session's diffing encoder
//! (`diff`) and asciicast recordings (`cast`). This module holds what they
//! share: the [`Format`] names and the frame separator. Cost: each encoder
//! is one pass over the cells of a frame (see each submodule).
//!
//! Headless text is deterministic: a frame is H lines of W glyphs, and
//! consecutive frames are separated by a line holding one form feed
//! (U+000C, [`FRAME_SEPARATOR`] = `"\u{c}\n"`), so
//! `split("\u{c}\n")` recovers them exactly (splitting on the form feed
//! alone would leave a `\n` at the start of every frame after the first).

pub mod ansi;
pub mod cast;
pub mod diff;
pub mod json;
pub mod text;

/// Output format of headless frames (`--format`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum Format {
    /// Glyphs only, H lines per frame.
    #[default]
    Text,
    /// Glyphs with SGR colour escapes in the `--color` depth (`auto`
    /// colours them in a file or a pipe too).
    Ansi,
    /// One JSON object per frame per line (DESIGN §6).
    Json,
}

/// The line that separates consecutive headless frames.
pub const FRAME_SEPARATOR: &str = "\u{c}\n";
