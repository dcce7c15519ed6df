//! The status line and the key overlay.
//!
//! Input: the [`State`], the frame's [`Stats`] and measured timings.
//! Output: text drawn on the last row (and, with `?`, a box of keys in the
//! middle) of the [`Grid`] the encoder sends.

use super::state::State;
use crate::cells::palette::ColorMode;
use crate::cells::{Cell, Grid};
use crate::pipeline::Stats;

/// What the last frames cost.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Timings {
    /// Render time of the last frame (transform … blit), milliseconds.
    pub render_ms: f64,
    /// Encode time of the last frame, milliseconds.
    pub encode_ms: f64,
    /// Bytes written for the last frame.
    pub bytes: usize,
    /// Frames per second over the last second or more; `None` until the
    /// first second has passed.
    pub fps: Option<f64>,
}

/// The frame rate's window: from a timed frame, the timed frames drawn
/// after it, over at least a second. The frame that opens a window is not
/// counted in it (counting it read 61 fps at 60, and 1.0 at 0.5), and a
/// stop opens a new one (else the stopped time counted as frames not
/// drawn).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Rate {
    window: Option<(std::time::Instant, u32)>,
}

impl Rate {
    /// A timed frame drawn at `now`: the rate over the window it closes,
    /// if it closes one.
    pub fn frame(&mut self, now: std::time::Instant) -> Option<f64> {
        let Some((since, n)) = &mut self.window else {
            self.window = Some((now, 0));
            return None;
        };
        *n += 1;
        let span = now.saturating_duration_since(*since);
        if span < std::time::Duration::from_secs(1) {
            return None;
        }
        let fps = f64::from(*n) / span.as_secs_f64();
        self.window = Some((now, 0));
        Some(fps)
    }

    /// Forget the open window (the session was stopped).
    pub fn restart(&mut self) {
        self.window = None;
    }
}

/// The status line text for a grid `width` wide: every field in full
/// where it fits; else each in its short form; else, still short, without
/// the least needed fields, as few as it takes — the key hint, the bytes,
/// the frame rate, the counts, the times, "paused" — and the mode cut at
/// the edge as a last resort. A dropped field does not come back in a
/// narrower one's place, and the numbers are padded to widths that do not
/// change from frame to frame (the counts to the digits of the triangle
/// total), so at one width the line keeps one layout.
#[must_use]
pub fn line(s: &State, stats: Option<&Stats>, color: ColorMode, t: &Timings, width: u32) -> String {
    let (drawn, culled, clipped) = stats.map_or((0, 0, 0), |i| (i.drawn, i.culled, i.clipped));
    let total = stats.map_or(0, |i| i.triangles);
    let n = total.max(drawn + culled + clipped).to_string().len();
    // Eight characters from 0 B to 999.99 MB.
    let bytes = match t.bytes {
        b if b >= 1_000_000 => format!("{:>5.2} MB", b as f64 / 1e6),
        b if b >= 10_000 => format!("{:>5.1} kB", b as f64 / 1e3),
        b => format!("{b:>6} B"),
    };
    let fps = match t.fps {
        None => "  – fps".to_string(),
        Some(f) if f < 9.95 => format!("{f:>3.1} fps"),
        Some(f) => format!("{f:>3.0} fps"),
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
    // gives way: 0 never (it is cut), else the higher the sooner).
    let mut fields: Vec<(String, Option<String>, u8)> = vec![
        (
            format!("{}{terms} {} {}", s.shading.name(), s.blit.name(), color.name()),
            None,
            0,
        ),
        (
            format!("drawn {drawn:>n$} culled {culled:>n$}{culled_view} clipped {clipped:>n$}"),
            Some(format!("drawn {drawn:>n$} culled {culled:>n$}{culled_view}")),
            3,
        ),
        (
            format!("render {r:>5.2} ms encode {e:>5.2} ms"),
            Some(format!("r {r:>5.2} e {e:>5.2} ms")),
            2,
        ),
        (bytes, None, 5),
        (fps, None, 4),
    ];
    if s.paused {
        fields.push(("paused".into(), None, 1));
    }
    fields.push(("? keys".into(), Some("?".into()), 6));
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
        let mut order: Vec<usize> = (0..fields.len()).filter(|&i| fields[i].2 > 0).collect();
        order.sort_by_key(|&i| std::cmp::Reverse(fields[i].2));
        for &i in &order {
            if fits(&join(true, &keep)) {
                break;
            }
            keep[i] = false;
        }
        join(true, &keep)
    };
    text.chars().take(width as usize).collect()
}

/// The keys, as the overlay and the README list them.
pub const KEYS: [(&str, &str); 15] = [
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
    ("? h", "this help (Esc closes it)"),
    ("q Esc", "quit"),
    ("Ctrl-C", "quit"),
    ("Ctrl-Z", "suspend (fg resumes)"),
    ("Ctrl-L", "redraw the whole screen"),
];

/// Draw the key overlay centred on `g`, above its last row (the status
/// line's). Where it does not fit, it gives way: first its title, then
/// keys from the end of the list (the quit line stays, moved up to the
/// last one shown), and descriptions are cut with `…` to the width.
pub fn overlay(g: &mut Grid) {
    let rows = g.height().saturating_sub(1);
    let width = g.width();
    if rows < 3 || width < 8 {
        return;
    }
    // Title and a blank line, if there is room for them and every key.
    let titled = KEYS.len() as u32 + 4 <= rows;
    let room = (rows - 2 - if titled { 2 } else { 0 }) as usize;
    let mut shown: Vec<(&str, &str)> = KEYS.to_vec();
    if shown.len() > room {
        let quit = shown
            .iter()
            .position(|(k, _)| k.starts_with('q'))
            .expect("a quit key");
        let quit = shown.remove(quit);
        shown.truncate(room.saturating_sub(1));
        shown.push(quit);
    }
    let line = |(k, v): &(&str, &str)| format!("{k:<7} {v}");
    let inner = shown.iter().map(|e| line(e).chars().count()).max().unwrap_or(0) as u32;
    let bw = (inner + 4).min(width);
    let bh = shown.len() as u32 + 2 + if titled { 2 } else { 0 };
    let x0 = (width - bw) / 2;
    let y0 = (rows - bh) / 2;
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
    // Text within the border and a space each side; cut with `…`.
    let fits = bw.saturating_sub(4) as usize;
    let put = |g: &mut Grid, y: u32, s: &str| {
        let n = s.chars().count();
        let text: String = match n > fits {
            true => s.chars().take(fits.saturating_sub(1)).chain(['…']).collect(),
            false => s.to_string(),
        };
        for (k, ch) in text.chars().enumerate() {
            g.set((x0 + 2 + k as u32) as i32, y as i32, Cell { ch, fg, bg });
        }
    };
    let first = match titled {
        true => {
            put(g, y0 + 1, "keys");
            y0 + 3
        }
        false => y0 + 1,
    };
    for (i, e) in shown.iter().enumerate() {
        put(g, first + i as u32, &line(e));
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The overlay at pane sizes from roomy to tiny: inside the pane and
    /// above its status row, the quit line always shown, and text cut
    /// with `…` rather than mid-word at the border.
    #[test]
    fn the_overlay_gives_way_in_small_panes_and_keeps_the_quit_line() {
        let text = |g: &Grid, y: u32| g.row_text(y);
        for (w, h) in [(80, 24), (60, 20), (50, 15), (30, 10), (20, 6)] {
            let mut g = Grid::new(w, h);
            overlay(&mut g);
            let rows: Vec<String> = (0..h).map(|y| text(&g, y)).collect();
            assert!(
                rows.iter().any(|r| r.contains("q Esc   quit")),
                "{w}x{h}: {rows:#?}"
            );
            assert_eq!(
                rows[h as usize - 1].trim(),
                "",
                "{w}x{h}: the status row is left alone"
            );
            let top = rows.iter().position(|r| r.contains("+-")).expect("a border");
            let bottom = rows.iter().rposition(|r| r.contains("+-")).expect("a border");
            assert!(top < bottom, "{w}x{h}: {rows:#?}");
            for r in &rows[top..=bottom] {
                let t = r.trim();
                assert!(
                    t.starts_with(['+', '|']) && t.ends_with(['+', '|']),
                    "{w}x{h}: {r:?}"
                );
            }
            let all = rows.len() > KEYS.len() + 4;
            assert_eq!(rows.iter().any(|r| r.contains("| keys")), all, "{w}x{h}");
        }
        let mut g = Grid::new(30, 10);
        overlay(&mut g);
        assert!((0..10).any(|y| text(&g, y).contains("pause / resume th…")));
        // Too small for a box: nothing.
        let mut g = Grid::new(6, 3);
        overlay(&mut g);
        assert!((0..3).all(|y| text(&g, y).trim().is_empty()));
    }

    #[test]
    fn the_rate_counts_the_frames_after_the_first() {
        let t0 = std::time::Instant::now();
        let at = |s: f64| t0 + std::time::Duration::from_secs_f64(s);
        let mut r = Rate::default();
        let rates: Vec<f64> = (0..=120)
            .filter_map(|i| r.frame(at(f64::from(i) / 60.0)))
            .collect();
        assert_eq!(rates.len(), 2);
        assert!(rates.iter().all(|&f| (f - 60.0).abs() < 1e-6), "{rates:?}");
        let mut slow = Rate::default();
        assert_eq!(slow.frame(at(0.0)), None);
        assert_eq!(slow.frame(at(2.0)), Some(0.5));
        // A stop of 10 s between two frames is no frame rate.
        slow.restart();
        assert_eq!(slow.frame(at(12.0)), None);
        assert_eq!(slow.frame(at(14.0)), Some(0.5));
    }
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

    fn timings(bytes: usize, fps: f64) -> Timings {
        Timings {
            render_ms: 0.06,
            encode_ms: 0.03,
            bytes,
            fps: Some(fps),
        }
    }

    /// At 80 columns the short forms keep every field, the frame rate and
    /// the bytes included; narrower, the key hint, the bytes, the frame
    /// rate, the counts, the times and "paused" go, in that order, and
    /// none comes back in a narrower field's place.
    #[test]
    fn the_status_line_fits_its_width_by_shortening_then_dropping() {
        let s = State::new(&RenderOptions::default());
        let t = timings(12_345, 60.0);
        let wide = line(&s, None, ColorMode::C256, &t, 200);
        assert_eq!(
            wide,
            " phong ramp 256 │ drawn 0 culled 0 clipped 0 │ render  0.06 ms encode  0.03 ms │  12.3 kB │  60 fps │ ? keys"
        );
        let at80 = line(&s, None, ColorMode::C256, &t, 80);
        assert_eq!(
            at80,
            " phong ramp 256 │ drawn 0 culled 0 │ r  0.06 e  0.03 ms │  12.3 kB │  60 fps │ ?"
        );
        let s = s
            .on_key(Key::Char('3'))
            .on_key(Key::Char('c'))
            .on_key(Key::Char(' '));
        let busy = line(&s, None, ColorMode::C256, &t, 80);
        assert!(busy.chars().count() <= 80, "{busy}");
        for want in ["[ambient,diffuse]", "r  0.06 e  0.03 ms", "paused"] {
            assert!(busy.contains(want), "{want} in {busy}");
        }
        let s = State::new(&RenderOptions::default()).on_key(Key::Char(' '));
        let narrow = line(&s, None, ColorMode::C256, &t, 64);
        assert_eq!(
            narrow,
            " phong ramp 256 │ drawn 0 culled 0 │ r  0.06 e  0.03 ms │ paused"
        );
        // Without the counts, the frame rate and the key hint would fit
        // again; being less needed, they stay out.
        let narrower = line(&s, None, ColorMode::C256, &t, 63);
        assert_eq!(narrower, " phong ramp 256 │ r  0.06 e  0.03 ms │ paused");
        // Then the times give way to "paused", and the mode is cut last.
        assert_eq!(
            line(&s, None, ColorMode::C256, &t, 30),
            " phong ramp 256 │ paused"
        );
        assert_eq!(line(&s, None, ColorMode::C256, &t, 10), " phong ram");
    }

    /// The layout at a width does not depend on how many digits this
    /// frame's numbers have: a byte count of 99 or 9,999, a frame rate of
    /// 0.2, 5 or 60, counts of 6 or 10,000 of a mesh's 39,600 triangles
    /// keep the same fields, at the same columns, and so do 9,999 B, 12.3
    /// kB and 1.23 MB, and times of 0.06 and 99.99 ms.
    #[test]
    fn the_status_line_keeps_one_layout_at_one_width() {
        let s = State::new(&RenderOptions::default());
        let info = |drawn: u64| Stats {
            triangles: 39_600,
            drawn,
            culled: 39_600 - drawn,
            ..Stats::default()
        };
        for width in 1..=140 {
            let lines: Vec<String> = [
                (99, 60.0, 6, 0.06),
                (9_999, 5.0, 10_000, 12.5),
                (116, 0.2, 999, 0.1),
                (12_345, 60.0, 6, 99.99),
                (1_234_567, 60.0, 6, 3.0),
            ]
            .iter()
            .map(|&(b, f, d, r)| {
                let t = Timings {
                    render_ms: r,
                    ..timings(b, f)
                };
                line(&s, Some(&info(d)), ColorMode::C256, &t, width)
            })
            .collect();
            let bars = |l: &String| {
                l.char_indices()
                    .filter(|&(_, c)| c == '│')
                    .map(|(i, _)| i)
                    .collect::<Vec<_>>()
            };
            assert!(
                lines.iter().all(|l| bars(l) == bars(&lines[0])),
                "at {width}: {lines:#?}"
            );
            assert!(
                lines
                    .iter()
                    .all(|l| l.chars().count() == lines[0].chars().count()),
                "{lines:#?}"
            );
        }
        let before = line(&s, None, ColorMode::C256, &Timings::default(), 200);
        assert!(before.contains("  – fps"), "{before}");
        assert!(line(&s, None, ColorMode::C256, &timings(0, 0.2), 200).contains(" 0.2 fps"));
    }
}
