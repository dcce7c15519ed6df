//! JSON frames (DESIGN §6): one object per line.
//!
//! Input: a [`Grid`] and the frame's [`FrameInfo`]. Output: one line of
//! JSON with `frame`, `width`, `height`, `rows`, `rgb`, `luma`, `stats`,
//! `plan` and the per-path `counters`. Non-finite numbers cannot occur
//! (lumas are clamped in the blitter); serde_json would write them as
//! `null`, never as `NaN`.

use serde::Serialize;

use crate::cells::{Grid, Rgb};
use crate::pipeline::fragment::Counters;
use crate::pipeline::{FrameInfo, Stats};

#[derive(Serialize)]
struct Frame<'a> {
    frame: u64,
    width: u32,
    height: u32,
    rows: Vec<String>,
    rgb: Vec<&'a [Rgb]>,
    luma: Vec<Vec<f32>>,
    stats: Stats,
    plan: serde_json::Map<String, serde_json::Value>,
    counters: Counters,
}

/// Append frame `index` as one JSON line to `out`. Frames without a 3D
/// pass (the 2D figures) have zero stats and an empty plan.
pub fn encode(index: u64, grid: &Grid, info: Option<&FrameInfo>, out: &mut String) {
    let w = grid.width() as usize;
    let frame = Frame {
        frame: index,
        width: grid.width(),
        height: grid.height(),
        rows: grid.lines(),
        rgb: grid.rgb.chunks(w.max(1)).collect(),
        // Four decimals are finer than any ramp step; keeps lines short.
        luma: grid
            .luma
            .chunks(w.max(1))
            .map(|r| r.iter().map(|&l| (l * 1e4).round() / 1e4).collect())
            .collect(),
        stats: info.map(|i| i.stats).unwrap_or_default(),
        plan: info
            .map(|i| i.plan.flags())
            .unwrap_or_default()
            .into_iter()
            .map(|(k, v)| (k.to_string(), serde_json::Value::Bool(v)))
            .collect(),
        counters: info.map(|i| i.counters).unwrap_or_default(),
    };
    // Serializing plain numbers, strings and maps cannot fail.
    if let Ok(s) = serde_json::to_string(&frame) {
        out.push_str(&s);
    }
    out.push('\n');
}
