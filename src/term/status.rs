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

/// The status line text for a grid `width` wide.
#[must_use]
pub fn line(s: &State, info: Option<&FrameInfo>, color: ColorMode, t: &Timings, width: u32) -> String {
    let (drawn, culled, clipped) =
        info.map_or((0, 0, 0), |i| (i.stats.drawn, i.stats.culled, i.stats.clipped));
    let bytes = if t.bytes >= 10_000 {
        format!("{:.1} kB", t.bytes as f64 / 1000.0)
    } else {
        format!("{} B", t.bytes)
    };
    let pause = if s.paused { "paused │ " } else { "" };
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
    let text = format!(
        " {}{terms} {} {} │ drawn {drawn} culled {culled}{culled_view} clipped {clipped} │ render {:.2} ms encode {:.2} ms │ {bytes} │ {:.0} fps │ {pause}? keys",
        s.shading.name(),
        s.blit.name(),
        color.name(),
        t.render_ms,
        t.encode_ms,
        t.fps,
    );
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
}
