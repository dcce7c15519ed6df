//! The report's 2D figures: the Bresenham triangle, its scanline fill, and
//! the fill-rule comparison.
//!
//! Input: a [`Layout`]. Output: a [`Grid`]. These draw straight into a
//! sample [`Target`] with one sample per cell, then blit, so what is shown
//! is exactly what the rasterizers produce.

use glam::{IVec2, Vec2, Vec3};

use super::Layout;
use crate::cells::blit::{Blit, blit};
use crate::cells::ramp::Ramp;
use crate::cells::{Grid, to_rgb};
use crate::error::Error;
use crate::raster::{RasterMode, Rasterizer, Span, bresenham_clipped};
use crate::target::Target;

/// The report's triangle a, b, c shifted into pixel space (y up).
pub const REPORT_TRIANGLE: [IVec2; 3] = [IVec2::new(151, 251), IVec2::new(301, 51), IVec2::new(1, 1)];

/// Extent of the report's pixel space: x and y in 0..=301 and 0..=251.
const EXTENT: Vec2 = Vec2::new(301.0, 251.0);

/// Line colour (white: the ramp's densest glyph).
const INK: Vec3 = Vec3::ONE;
/// Fill colour (the scene default's blue).
const FILL: Vec3 = Vec3::new(0.25, 0.5, 1.0);

/// Map a report pixel to the grid's pixel space, still y up (so lines are
/// drawn as the report draws them, ties included). With `--size 302x252`
/// and no shape keeping this is the identity.
fn to_grid(layout: &Layout, p: IVec2) -> IVec2 {
    let (w, h) = ((layout.width - 1) as f32, (layout.height - 1) as f32);
    let (sx, sy, ox, oy) = if layout.keep_shape {
        let s = (w / EXTENT.x).min(h * layout.cell_aspect / EXTENT.y);
        let sy = s / layout.cell_aspect;
        (s, sy, (w - EXTENT.x * s) / 2.0, (h - EXTENT.y * sy) / 2.0)
    } else {
        (w / EXTENT.x, h / EXTENT.y, 0.0, 0.0)
    };
    IVec2::new(
        (ox + p.x as f32 * sx).round() as i32,
        (oy + p.y as f32 * sy).round() as i32,
    )
}

/// Write every sample of a span: colour, coverage and fragment count.
fn write_span(t: &mut Target, s: &Span, color: Vec3) {
    for x in s.x0..s.x0 + s.len {
        let i = t.index(x, s.y);
        t.color[i] = color;
        t.covered[i] = true;
        t.count_fragments(i..i + 1);
    }
}

/// `bresenham-triangle` (three Bresenham lines) or `scanline-triangle`
/// (filled by the scanline method, outlined on top).
pub fn report_triangle(layout: &Layout, filled: bool) -> Result<Grid, Error> {
    let (w, h) = (layout.width, layout.height);
    // Drawn y up, in the report's pixel space, then flipped onto the grid.
    let mut t = Target::new(w, h)?;
    let v = REPORT_TRIANGLE.map(|p| to_grid(layout, p));
    if filled {
        let centres = v.map(|p| p.as_vec2() + Vec2::splat(0.5));
        Rasterizer::new(RasterMode::Scanline, w, h).fill(centres, |s| write_span(&mut t, s, FILL));
    } else {
        for k in 0..3 {
            for p in bresenham_clipped(v[k], v[(k + 1) % 3], w, h) {
                t.plot(p.x, p.y, INK);
            }
        }
    }
    t.flip_rows();
    let mut g = Grid::new(w, h);
    blit(&t, Blit::Ramp, 1, &Ramp::default(), &mut g);
    Ok(g)
}

/// `fill-rules`: one triangle fan through both rasterizers, side by side,
/// with the overdraw blitter: the scanline method's doubled shared edges
/// against the exact rasterizer's single coverage.
pub fn fill_rules(layout: &Layout) -> Result<Grid, Error> {
    let (w, h) = (layout.width, layout.height);
    let mut g = Grid::new(w, h);
    let labelled = h >= 4 && w >= 9;
    let (top, bottom) = if labelled { (1, 1) } else { (0, 0) };
    let pw = (w.saturating_sub(1) / 2).max(1);
    let ph = h - top - bottom;
    let mut counts = Vec::new();
    for (k, mode) in [RasterMode::Scanline, RasterMode::Exact].into_iter().enumerate() {
        let x = k as u32 * (pw + 1);
        if x >= w {
            break;
        }
        let (panel, doubled) = fan_panel(mode, pw.min(w - x), ph, layout.cell_aspect)?;
        g.paste(x, top, &panel);
        counts.push((x, mode, doubled));
    }
    if labelled {
        let grey = Some(to_rgb(Vec3::splat(0.7)));
        for y in 0..h {
            g.text(pw, y, "│", grey);
        }
        for &(x, mode, doubled) in &counts {
            let title = match mode {
                RasterMode::Scanline => "scanline (report)",
                RasterMode::Exact => "exact (top-left rule)",
            };
            g.text(x, 0, &fit(title, pw), None);
            g.text(x, h - 1, &fit(&format!("{doubled} cells hit 2+ times"), pw), grey);
        }
    }
    Ok(g)
}

fn fit(s: &str, width: u32) -> String {
    s.chars().take(width as usize).collect()
}

/// The number of triangles in the fill-rules fan.
pub const FAN_TRIANGLES: usize = 8;

/// One fan panel: its overdraw grid and how many cells got 2+ fragments.
fn fan_panel(mode: RasterMode, w: u32, h: u32, aspect: f32) -> Result<(Grid, usize), Error> {
    let mut t = Target::new(w, h)?;
    // Off-grid centre and phase: nothing lands exactly on a sample centre.
    let c = Vec2::new(w as f32 / 2.0 + 0.37, h as f32 / 2.0 + 0.21);
    let rx = (w as f32 / 2.0 - 1.0)
        .min((h as f32 / 2.0 - 0.5) * aspect)
        .max(0.5);
    let ry = rx / aspect;
    let rim: Vec<Vec2> = (0..FAN_TRIANGLES)
        .map(|k| {
            let a = 0.3 + std::f32::consts::TAU * k as f32 / FAN_TRIANGLES as f32;
            c + Vec2::new(rx * a.cos(), ry * a.sin())
        })
        .collect();
    let mut r = Rasterizer::new(mode, w, h);
    for k in 0..FAN_TRIANGLES {
        let tri = [c, rim[k], rim[(k + 1) % FAN_TRIANGLES]];
        r.fill(tri, |s| write_span(&mut t, s, FILL));
    }
    let doubled = t.frags.iter().filter(|&&n| n >= 2).count();
    let mut g = Grid::new(w, h);
    blit(&t, Blit::Overdraw, 1, &Ramp::default(), &mut g);
    Ok((g, doubled))
}
