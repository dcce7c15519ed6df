//! asciicast v2 recordings (`--record FILE.cast`).
//!
//! Input: the exact bytes a terminal receives per frame, with the frame
//! clock's time. Output: a header line (`version`, `width`, `height`, the
//! `TERM` it was made for) and one `[time, "o", data]` event per frame —
//! with a `[time, "r", "COLSxROWS"]` event where the terminal was resized
//! — as `asciinema cat` and `asciinema play` read them. `render`'s times come from the frame
//! clock, never the wall clock, so its recording is reproducible; the
//! interactive session's are the time it has run (less any time stopped),
//! so that it plays back as it ran.

use std::io::Write;

/// Writes an asciicast v2 stream.
#[derive(Debug)]
pub struct CastWriter<W: Write> {
    out: W,
}

impl<W: Write> CastWriter<W> {
    /// Start a recording of a `width × height` terminal of type `term`.
    pub fn new(mut out: W, width: u32, height: u32, term: &str) -> std::io::Result<Self> {
        let header = serde_json::json!({
            "version": 2,
            "width": width,
            "height": height,
            "env": {"TERM": term},
        });
        writeln!(out, "{header}")?;
        Ok(CastWriter { out })
    }

    /// Record `data` as output at `time` seconds.
    pub fn frame(&mut self, time: f64, data: &str) -> std::io::Result<()> {
        let event = serde_json::json!([(time * 1e6).round() / 1e6, "o", data]);
        writeln!(self.out, "{event}")
    }

    /// Record that the terminal became `width × height` at `time` seconds
    /// (the frames after it are drawn for that size).
    pub fn resize(&mut self, time: f64, width: u32, height: u32) -> std::io::Result<()> {
        let event = serde_json::json!([(time * 1e6).round() / 1e6, "r", format!("{width}x{height}")]);
        writeln!(self.out, "{event}")
    }

    /// Flush and hand back the writer.
    pub fn finish(mut self) -> std::io::Result<W> {
        self.out.flush()?;
        Ok(self.out)
    }
}

/// A recording file: `FILE.cast`, buffered; a failure to write it names
/// the file.
#[derive(Debug)]
pub struct CastFile {
    writer: CastWriter<std::io::BufWriter<std::fs::File>>,
    path: std::path::PathBuf,
}

/// A failure to write the recording at `path`.
fn failed(path: &std::path::Path) -> impl FnOnce(std::io::Error) -> crate::Error + '_ {
    move |source| crate::Error::Recording {
        path: path.to_path_buf(),
        source,
    }
}

impl CastFile {
    fn named<T>(&self, r: std::io::Result<T>) -> Result<T, crate::Error> {
        r.map_err(failed(&self.path))
    }

    /// [`CastWriter::frame`].
    pub fn frame(&mut self, time: f64, data: &str) -> Result<(), crate::Error> {
        let r = self.writer.frame(time, data);
        self.named(r)
    }

    /// [`CastWriter::resize`].
    pub fn resize(&mut self, time: f64, width: u32, height: u32) -> Result<(), crate::Error> {
        let r = self.writer.resize(time, width, height);
        self.named(r)
    }

    /// Flush the file.
    pub fn finish(self) -> Result<(), crate::Error> {
        self.writer.finish().map(drop).map_err(failed(&self.path))
    }
}

/// Create `path` and start a recording of a `width × height` terminal of
/// type `term`. A file that cannot be created, or one of the run's
/// `inputs` (the scene or an OBJ it reads: `--record scene.toml` would
/// destroy it), is an input error naming it.
pub fn create(
    path: &std::path::Path,
    (width, height): (u32, u32),
    term: &str,
    inputs: &[std::path::PathBuf],
) -> Result<CastFile, crate::Error> {
    let refuse = |why: String| crate::Error::Input {
        path: path.to_path_buf(),
        line: None,
        why,
    };
    if let Some(input) = inputs.iter().find(|i| same_file(path, i)) {
        return Err(refuse(format!(
            "is an input of this run ({}); a recording there would overwrite it",
            input.display()
        )));
    }
    let f = std::fs::File::create(path).map_err(|e| refuse(format!("cannot create recording: {e}")))?;
    let writer = CastWriter::new(std::io::BufWriter::new(f), width, height, term).map_err(failed(path))?;
    Ok(CastFile {
        writer,
        path: path.to_path_buf(),
    })
}

/// Whether `a` and `b` are one existing file (device and inode: through
/// links, `./`, and relative against absolute paths alike).
fn same_file(a: &std::path::Path, b: &std::path::Path) -> bool {
    use std::os::unix::fs::MetadataExt;
    match (std::fs::metadata(a), std::fs::metadata(b)) {
        (Ok(x), Ok(y)) => (x.dev(), x.ino()) == (y.dev(), y.ino()),
        _ => false,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn header_and_events_are_json_lines() {
        let mut w = CastWriter::new(Vec::new(), 80, 24, "xterm-256color").unwrap();
        w.frame(0.0, "\x1b[Hhi").unwrap();
        w.frame(1.0 / 60.0, "x\"y").unwrap();
        let s = String::from_utf8(w.finish().unwrap()).unwrap();
        let lines: Vec<serde_json::Value> = s.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
        assert_eq!(lines[0]["version"], 2);
        assert_eq!(
            (lines[0]["width"].as_u64(), lines[0]["height"].as_u64()),
            (Some(80), Some(24))
        );
        assert_eq!(lines[1][1], "o");
        assert_eq!(lines[1][2], "\x1b[Hhi");
        assert!((lines[2][0].as_f64().unwrap() - 0.016667).abs() < 1e-9);
        assert_eq!(lines[2][2], "x\"y");
    }

    /// A resize is an `r` event between the frames of the two sizes, and
    /// the header names the terminal type it was given.
    #[test]
    fn a_resize_is_recorded_where_it_happened() {
        let mut w = CastWriter::new(Vec::new(), 60, 20, "tmux-256color").unwrap();
        w.frame(0.0, "a").unwrap();
        w.resize(0.5, 150, 45).unwrap();
        w.frame(0.5, "b").unwrap();
        let s = String::from_utf8(w.finish().unwrap()).unwrap();
        let lines: Vec<serde_json::Value> = s.lines().map(|l| serde_json::from_str(l).unwrap()).collect();
        assert_eq!(lines[0]["env"]["TERM"], "tmux-256color");
        assert_eq!(lines[2], serde_json::json!([0.5, "r", "150x45"]));
        assert_eq!(lines[3][2], "b");
    }
}
