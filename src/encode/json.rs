//! JSON frames (DESIGN §6): one object per line.
//!
//! Input: a [`Grid`] and the [`FrameInfo`] of each pipeline pass drawn
//! into it (one for a rendered frame, one per panel for a demo figure,
//! none for a 2D figure). Output: one line of JSON with `frame`, `width`,
//! `height`, `rows`, `rgb`, `luma`, `stats`, `plan` and the per-path
//! `counters`; a figure of several panels adds `panels`, each panel's own
//! `stats`, `plan` and `counters`, while the top-level ones are their
//! sums and the effects any panel ran. Cost: one pass over the cells,
//! allocating per frame (a string per row and the `rgb` and `luma` rows
//! as serde values) — a headless format, not the interactive path.
//! Non-finite numbers cannot occur
//! (lumas are clamped in the blitter); serde_json would write them as
//! `null`, never as `NaN`.

use serde::Serialize;

use crate::cells::{Grid, Rgb, kept_luma};
use crate::pipeline::counters::Counters;
use crate::pipeline::{FrameInfo, Stats};

#[derive(Serialize)]
struct Frame<'a> {
    frame: u64,
    width: u32,
    height: u32,
    rows: Vec<String>,
    rgb: Vec<&'a [Rgb]>,
    luma: Vec<Vec<f64>>,
    #[serde(flatten)]
    total: Pass,
    #[serde(skip_serializing_if = "Vec::is_empty")]
    panels: Vec<Pass>,
}

/// What one or more pipeline passes did.
#[derive(Default, Serialize)]
struct Pass {
    stats: Stats,
    plan: serde_json::Map<String, serde_json::Value>,
    counters: Counters,
}

impl Pass {
    /// Add `info`'s counts; an effect is on if it was on in any pass.
    fn add(&mut self, info: &FrameInfo) {
        self.stats += info.stats;
        self.counters += info.counters;
        for (k, on) in info.plan.flags() {
            let was = self.plan.get(k).and_then(serde_json::Value::as_bool);
            self.plan
                .insert(k.to_string(), serde_json::Value::Bool(on || was == Some(true)));
        }
    }
}

/// Append frame `index` as one JSON line to `out`. A frame without a 3D
/// pass (the 2D figures) has zero stats and every effect of its plan off.
pub fn encode(index: u64, grid: &Grid, passes: &[FrameInfo], out: &mut String) {
    let mut total = Pass::default();
    for p in passes {
        total.add(p);
    }
    if passes.is_empty() {
        for (k, on) in crate::plan::Plan::none().flags() {
            total.plan.insert(k.to_string(), serde_json::Value::Bool(on));
        }
    }
    let panels = match passes {
        [_, _, ..] => passes
            .iter()
            .map(|p| {
                let mut one = Pass::default();
                one.add(p);
                one
            })
            .collect(),
        _ => Vec::new(),
    };
    let w = grid.width() as usize;
    let frame = Frame {
        frame: index,
        width: grid.width(),
        height: grid.height(),
        // The glyphs `text` prints: the JSON frame has no per-half colours,
        // so a half block meaning "both halves" is written as the full one.
        rows: (0..grid.height())
            .map(|y| super::text::row(grid, y).collect())
            .collect(),
        rgb: grid.rgb.chunks(w.max(1)).collect(),
        // Four decimals: what the ramp chose its glyph from (the other
        // blitters' cells keep their colour's luma).
        luma: grid
            .luma
            .chunks(w.max(1))
            .map(|r| r.iter().map(|&l| kept_luma(l)).collect())
            .collect(),
        total,
        panels,
    };
    // Serializing plain numbers, strings and maps cannot fail.
    if let Ok(s) = serde_json::to_string(&frame) {
        out.push_str(&s);
    }
    out.push('\n');
}
