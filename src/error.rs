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
    #[error("{}{}: {why}", shown(path), line.map(|l| format!(":{l}")).unwrap_or_default())]
    Input {
        path: PathBuf,
        line: Option<usize>,
        why: String,
    },

    /// Writing a recording (`--record FILE`) failed.
    #[error("writing recording {}: {source}", path.display())]
    Recording { path: PathBuf, source: std::io::Error },

    /// Writing output failed (other than a closed pipe, which is success).
    #[error("writing output: {0}")]
    Io(#[from] std::io::Error),
}

impl Error {
    /// Whether this is bad usage or a bad input file (exit code 2).
    #[must_use]
    pub fn is_input(&self) -> bool {
        !matches!(self, Error::Io(_) | Error::Recording { .. })
    }

    /// Shorthand for an [`Error::Invalid`].
    pub fn invalid(what: impl Into<String>, why: impl Into<String>) -> Self {
        Error::Invalid {
            what: what.into(),
            why: why.into(),
        }
    }
}

/// A path as a message shows it: control characters (a NUL, an escape,
/// a newline that a scene's `mesh = "a\u0000b"` can put in a file name)
/// escaped as Rust writes them, so a message is one line of text that
/// cannot drive the terminal; the rest as [`std::path::Path::display`].
#[must_use]
pub fn shown(path: &std::path::Path) -> String {
    path.display()
        .to_string()
        .chars()
        .map(|c| match c.is_control() {
            true => c.escape_debug().to_string(),
            false => c.to_string(),
        })
        .collect()
}

/// The 1-based line of byte `offset` of `text` (clamped to its end): how
/// loaders place a parse error or the first byte that is not UTF-8.
/// What to add to a "must be finite" message about `v`: a number past
/// f32's range (±3.4e38, say `1e39`) was read as infinity, and the message
/// shows `inf` where the file wrote a number.
pub(crate) fn inf_note(v: &[f32]) -> &'static str {
    match v.iter().any(|x| x.is_infinite()) {
        true => " (a number past ±3.4e38, f32's range, reads as inf)",
        false => "",
    }
}

pub(crate) fn line_at(text: &[u8], offset: usize) -> usize {
    1 + text[..offset.min(text.len())]
        .iter()
        .filter(|&&b| b == b'\n')
        .count()
}

/// The whole of an input file of at most `cap` bytes, for a loader that
/// calls it `what` in errors. A device (`/dev/zero`, a terminal) is
/// refused before reading, a regular file over the cap by its size, and a
/// pipe by reading one byte past the cap — never an unbounded read.
pub(crate) fn read_input(path: &std::path::Path, what: &str, cap: u64) -> Result<Vec<u8>, Error> {
    use std::io::Read;
    let fail = |why: String| Error::Input {
        path: path.to_path_buf(),
        line: None,
        why,
    };
    let too_big = || fail(format!("{what} is larger than {} MiB", cap >> 20));
    let file = std::fs::File::open(path).map_err(|e| fail(format!("cannot read {what}: {e}")))?;
    let meta = file
        .metadata()
        .map_err(|e| fail(format!("cannot read {what}: {e}")))?;
    let kind = meta.file_type();
    if kind.is_dir() {
        return Err(fail(format!("cannot read {what}: it is a directory")));
    }
    #[cfg(unix)]
    {
        use std::os::unix::fs::FileTypeExt;
        if kind.is_char_device() || kind.is_block_device() || kind.is_socket() {
            return Err(fail(format!("cannot read {what}: not a file or a pipe")));
        }
    }
    if meta.len() > cap {
        return Err(too_big());
    }
    let mut bytes = Vec::new();
    file.take(cap + 1)
        .read_to_end(&mut bytes)
        .map_err(|e| fail(format!("cannot read {what}: {e}")))?;
    if bytes.len() as u64 > cap {
        return Err(too_big());
    }
    Ok(bytes)
}
