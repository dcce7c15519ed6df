//! `cellrast render`: frames without a terminal.
//!
//! Input: a [`Resolved`] scene and options, a size, a frame count and rate,
//! a [`Format`]. Output: frames written to any `Write`, one at a time (a
//! long run streams; a closed pipe stops it). Frame `i` is drawn at time
//! `i / fps`, never the wall clock, so output is reproducible.

use std::io::Write;
use std::path::Path;

use crate::cells::Grid;
use crate::cells::palette::ColorMode;
use crate::config::Resolved;
use crate::encode::cast;
use crate::encode::diff::DiffEncoder;
use crate::encode::{FRAME_SEPARATOR, Format, ansi, json, text};
use crate::error::Error;
use crate::pipeline::{FrameInfo, Renderer};
use crate::plan::Plan;

/// Encode one frame (with the separator before it when `index > 0`).
pub fn encode_frame(
    index: u64,
    grid: &Grid,
    passes: &[FrameInfo],
    format: Format,
    color: ColorMode,
    out: &mut String,
) {
    match format {
        Format::Text | Format::Ansi if index > 0 => out.push_str(FRAME_SEPARATOR),
        _ => {}
    }
    match format {
        Format::Text => text::encode(grid, out),
        Format::Ansi => ansi::encode(grid, color, out),
        Format::Json => json::encode(index, grid, passes, out),
    }
}

/// Render `frames` frames of `width × height` cells to `out`; returns the
/// plan of the first frame (for `--explain`). With `record`, the frames
/// are also written there as asciicast v2: the bytes the interactive
/// encoder would send a terminal, at times `i / fps`.
pub fn render(
    r: &Resolved,
    (width, height): (u32, u32),
    frames: u32,
    fps: f32,
    format: Format,
    out: &mut dyn Write,
    record: Option<&Path>,
) -> Result<Option<Plan>, Error> {
    crate::config::check_frames(frames)?;
    crate::config::check_fps(fps, None)?;
    let mut renderer = Renderer::new(width, height, &r.opts)?;
    let mut cast = match record {
        Some(p) => Some((
            cast::create(p, (width, height), crate::config::DEFAULT_TERM, &r.inputs)?,
            DiffEncoder::new(r.color, 0),
        )),
        None => None,
    };
    let mut first = None;
    let mut buf = String::new();
    for i in 0..frames {
        let info = renderer.render(&r.scene, &r.meshes, i as f32 / fps, &r.opts)?;
        buf.clear();
        encode_frame(
            u64::from(i),
            renderer.grid(),
            std::slice::from_ref(&info),
            format,
            r.color,
            &mut buf,
        );
        out.write_all(buf.as_bytes())?;
        if let Some((w, enc)) = cast.as_mut() {
            w.frame(f64::from(i) / f64::from(fps), enc.encode(renderer.grid()))?;
        }
        if first.is_none() {
            first = Some(info.plan);
        }
    }
    out.flush()?;
    if let Some((w, _)) = cast {
        w.finish()?;
    }
    Ok(first)
}
