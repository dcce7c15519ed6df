//! Typed library errors. The binary reports them and picks the exit code:
//! [`Error::is_input`] errors exit 2, the rest 1.

use std::path::PathBuf;

/// Everything the library can refuse.
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// A grid that is empty or too large to allocate.
    #[error("grid {width}x{height} is not usable: {why}")]
    Size { width: u32, height: u32, why: String },

    /// A flag or value out of its range.
    #[error("{what}: {why}")]
    Invalid { what: String, why: String },

    /// An input file that could not be read or parsed, or a file named on
    /// the command line that could not be created (`--record`).
    #[error("{}{}: {why}", path.display(), line.map(|l| format!(":{l}")).unwrap_or_default())]
    Input {
        path: PathBuf,
        line: Option<usize>,
        why: String,
    },

    /// Writing output failed (other than a closed pipe, which is success).
    #[error("writing output: {0}")]
    Io(#[from] std::io::Error),
}

impl Error {
    /// Whether this is bad usage or a bad input file (exit code 2).
    #[must_use]
    pub fn is_input(&self) -> bool {
        !matches!(self, Error::Io(_))
    }

    /// Shorthand for an [`Error::Invalid`].
    pub fn invalid(what: impl Into<String>, why: impl Into<String>) -> Self {
        Error::Invalid {
            what: what.into(),
            why: why.into(),
        }
    }
}
