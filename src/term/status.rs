//! The status line and the key overlay.
//!
//! Input: the [`State`], the frame's [`FrameInfo`] and measured timings.
//! Output: text drawn on the last row (and, with `?`, a box of keys in the
//! middle) of the [`Grid`] the encoder sends.

use super::state::State;
use crate::cells::palette::ColorMode;
use crate::cells::{Cell, Grid};
use crate::pipeline::FrameInfo;

/// What the last frames cost.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Timings {
    /// Render time of the last frame (transform … blit), milliseconds.
    pub render_ms: f64,
    /// Encode time of the last frame, milliseconds.
    pub encode_ms: f64,
    /// Bytes written for the last frame.
    pub bytes: usize,
    /// Frames per second over the last second.
    pub fps: f64,
}

/// The status line text for a grid `width` wide: every field in full
/// where it fits; else each in its short form; else, still short, without
/// the least needed fields (the key hint, then the
/// bytes, the frame rate, the counts) until it fits; cut at the edge as a
/// last resort.
#[must_use]
pub fn line(s: &State, info: Option<&FrameInfo>, color: ColorMode, t: &Timings, width: u32) -> String {
    let (drawn, culled, clipped) =
        info.map_or((0, 0, 0), |i| (i.stats.drawn, i.stats.culled, i.stats.clipped));
    let bytes = if t.bytes >= 10_000 {
        format!("{:.1} kB", t.bytes as f64 / 1000.0)
    } else {
        format!("{} B", t.bytes)
    };
    let culled_view = match s.culled {
        crate::pipeline::CulledView::Hidden => String::new(),
        c => format!(" ({})", c.name()),
    };
    // Keys 1 2 3 toggle terms: say which remain when not all are on.
    let terms = if s.terms == crate::shade::Terms::default() {
        String::new()
    } else {
        format!(" [{}]", s.terms.label())
    };
    let (r, e) = (t.render_ms, t.encode_ms);
    // In display order: (full form, short form where it has one, when it
    // gives way: 0 never, else the higher the sooner).
    let mut fields: Vec<(String, Option<String>, u8)> = vec![
        (
            format!("{}{terms} {} {}", s.shading.name(), s.blit.name(), color.name()),
            None,
            0,
        ),
        (
            format!("drawn {drawn} culled {culled}{culled_view} clipped {clipped}"),
            Some(format!("drawn {drawn} culled {culled}{culled_view}")),
            1,
        ),
        (
            format!("render {r:.2} ms encode {e:.2} ms"),
            Some(format!("r {r:.2} e {e:.2} ms")),
            0,
        ),
        (bytes, None, 3),
        (format!("{:.0} fps", t.fps), None, 2),
    ];
    if s.paused {
        fields.push(("paused".into(), None, 0));
    }
    fields.push(("? keys".into(), Some("?".into()), 4));
    let join = |short: bool, keep: &[bool]| {
        let parts: Vec<&str> = fields
            .iter()
            .zip(keep)
            .filter(|&(_, &k)| k)
            .map(|((full, brief, _), _)| match (short, brief) {
                (true, Some(b)) => b.as_str(),
                _ => full.as_str(),
            })
            .collect();
        format!(" {}", parts.join(" │ "))
    };
    let fits = |t: &String| t.chars().count() <= width as usize;
    let mut keep = vec![true; fields.len()];
    let full = join(false, &keep);
    let text = if fits(&full) {
        full
    } else {
        // Drop fields in their order until the short line fits, then take
        // back any dropped one (the most needed first) that still fits.
        let mut order: Vec<usize> = (0..fields.len()).filter(|&i| fields[i].2 > 0).collect();
        order.sort_by_key(|&i| std::cmp::Reverse(fields[i].2));
        let mut dropped = Vec::new();
        for &i in &order {
            if fits(&join(true, &keep)) {
                break;
            }
            keep[i] = false;
            dropped.push(i);
        }
        for &i in dropped.iter().rev() {
            keep[i] = true;
            if !fits(&join(true, &keep)) {
                keep[i] = false;
            }
        }
        join(true, &keep)
    };
    text.chars().take(width as usize).collect()
}

/// The keys, as the overlay and the README list them.
pub const KEYS: [(&str, &str); 13] = [
    ("← →", "yaw"),
    ("↑ ↓", "pitch"),
    ("[ ]", "roll"),
    ("space", "pause / resume the spin"),
    ("+ -", "zoom"),
    ("s", "shading: wireframe, flat, Gouraud, Phong"),
    ("c", "culled faces: hidden, outlined, markers"),
    ("b", "blitter: ramp, half, braille, overdraw"),
    ("1 2 3", "ambient, diffuse, specular on/off"),
    ("r", "reset"),
    ("? h", "this help"),
    ("q Esc", "quit"),
    ("Ctrl-C", "quit"),
];

/// Draw the key overlay centred on `g` (clipped to what fits).
pub fn overlay(g: &mut Grid) {
    let inner = KEYS.iter().map(|(_, v)| 8 + v.chars().count()).max().unwrap_or(0) as u32;
    let (bw, bh) = (inner + 4, KEYS.len() as u32 + 4);
    let x0 = g.width().saturating_sub(bw) / 2;
    let y0 = g.height().saturating_sub(bh) / 2;
    let fg = Some([255, 255, 255]);
    let bg = Some([30, 30, 46]);
    for y in 0..bh {
        for x in 0..bw {
            let edge = y == 0 || y == bh - 1 || x == 0 || x == bw - 1;
            let ch = match (edge, y == 0 || y == bh - 1, x == 0 || x == bw - 1) {
                (true, true, true) => '+',
                (true, true, false) => '-',
                (true, false, _) => '|',
                _ => ' ',
            };
            g.set((x0 + x) as i32, (y0 + y) as i32, Cell { ch, fg, bg });
        }
    }
    let put = |g: &mut Grid, x: u32, y: u32, s: &str| {
        for (k, ch) in s.chars().enumerate() {
            g.set((x + k as u32) as i32, y as i32, Cell { ch, fg, bg });
        }
    };
    put(g, x0 + 2, y0 + 1, "keys");
    for (i, (k, v)) in KEYS.iter().enumerate() {
        put(g, x0 + 2, y0 + 3 + i as u32, &format!("{k:<7} {v}"));
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::pipeline::RenderOptions;
    use crate::term::state::Key;

    #[test]
    fn the_status_line_names_the_terms_left_on() {
        let s = State::new(&RenderOptions::default());
        let t = Timings::default();
        assert!(line(&s, None, ColorMode::None, &t, 200).starts_with(" phong ramp none │"));
        let s = s.on_key(Key::Char('3'));
        assert!(line(&s, None, ColorMode::None, &t, 200).starts_with(" phong [ambient,diffuse] ramp"));
        assert_eq!(line(&s, None, ColorMode::None, &t, 5).chars().count(), 5);
    }

    /// At 80 columns the short forms keep every field, the frame rate and
    /// the bytes included; narrower, the key hint, the bytes, the frame
    /// rate and the counts go, in that order, before the timings do.
    #[test]
    fn the_status_line_fits_its_width_by_shortening_then_dropping() {
        let s = State::new(&RenderOptions::default());
        let t = Timings {
            render_ms: 0.06,
            encode_ms: 0.03,
            bytes: 12_345,
            fps: 60.0,
        };
        let wide = line(&s, None, ColorMode::C256, &t, 200);
        assert_eq!(
            wide,
            " phong ramp 256 │ drawn 0 culled 0 clipped 0 │ render 0.06 ms encode 0.03 ms │ 12.3 kB │ 60 fps │ ? keys"
        );
        let at80 = line(&s, None, ColorMode::C256, &t, 80);
        assert_eq!(
            at80,
            " phong ramp 256 │ drawn 0 culled 0 │ r 0.06 e 0.03 ms │ 12.3 kB │ 60 fps │ ?"
        );
        let s = s
            .on_key(Key::Char('3'))
            .on_key(Key::Char('c'))
            .on_key(Key::Char(' '));
        let busy = line(&s, None, ColorMode::C256, &t, 80);
        assert!(busy.chars().count() <= 80, "{busy}");
        for want in ["[ambient,diffuse]", "r 0.06 e 0.03 ms", "fps", "paused"] {
            assert!(busy.contains(want), "{want} in {busy}");
        }
        let s = State::new(&RenderOptions::default()).on_key(Key::Char(' '));
        let narrow = line(&s, None, ColorMode::C256, &t, 62);
        assert_eq!(
            narrow,
            " phong ramp 256 │ drawn 0 culled 0 │ r 0.06 e 0.03 ms │ paused"
        );
        let narrower = line(&s, None, ColorMode::C256, &t, 61);
        // Without the counts, the frame rate and the key hint fit again.
        assert_eq!(
            narrower,
            " phong ramp 256 │ r 0.06 e 0.03 ms │ 60 fps │ paused │ ?"
        );
    }
}
