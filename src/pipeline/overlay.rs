//! Overlays on the cells: culled triangles' outlines and centroid markers.
//!
//! Input: clip-space triangles as the pipeline culls or keeps them. Output:
//! glyphs drawn on the [`Grid`] after blitting, so they show *through* the
//! solid faces — the report's pictures of visible and invisible faces.
//! Edges are clipped in homogeneous space (never divided behind the eye)
//! and drawn with Bresenham at cell resolution. Cost: only when shown.

use glam::{IVec2, Vec4};

use crate::cells::{Cell, Grid, Rgb};
use crate::clip::{self, clip_segment};
use crate::raster::bresenham_clipped;

/// How culled triangles are shown (`--show-culled`, key `c`).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash, serde::Serialize)]
#[serde(rename_all = "lowercase")]
pub enum CulledView {
    /// Not at all.
    #[default]
    Hidden,
    /// Their edges, in [`CULLED_GLYPH`] and red.
    Outline,
    /// A marker at every triangle's centroid: [`VISIBLE_MARK`] green for
    /// visible, [`CULLED_MARK`] red for culled.
    Markers,
    /// Outlines and markers (the `cube-visibility` figure).
    Both,
}

impl CulledView {
    /// The next in the interactive cycle (hidden → outline → markers).
    #[must_use]
    pub fn next(self) -> Self {
        match self {
            CulledView::Hidden => CulledView::Outline,
            CulledView::Outline => CulledView::Markers,
            CulledView::Markers | CulledView::Both => CulledView::Hidden,
        }
    }

    /// A short name for the status line.
    #[must_use]
    pub fn name(self) -> &'static str {
        match self {
            CulledView::Hidden => "hidden",
            CulledView::Outline => "outline",
            CulledView::Markers => "markers",
            CulledView::Both => "outline+markers",
        }
    }

    fn outline(self) -> bool {
        matches!(self, CulledView::Outline | CulledView::Both)
    }

    fn markers(self) -> bool {
        matches!(self, CulledView::Markers | CulledView::Both)
    }
}

/// Glyph of a culled triangle's edge.
pub const CULLED_GLYPH: char = '·';
/// Marker of a visible triangle.
pub const VISIBLE_MARK: char = 'o';
/// Marker of a culled triangle.
pub const CULLED_MARK: char = 'x';
/// Red, for culled.
pub const RED: Rgb = [235, 64, 52];
/// Green, for visible.
pub const GREEN: Rgb = [64, 210, 96];

/// The overlay items of one frame.
#[derive(Clone, Debug, Default)]
pub struct Overlay {
    edges: Vec<[Vec4; 2]>,
    markers: Vec<(Vec4, bool)>,
}

impl Overlay {
    /// Forget the last frame's items.
    pub fn clear(&mut self) {
        self.edges.clear();
        self.markers.clear();
    }

    /// Record a triangle (clip-space corners) as `mode` asks.
    pub fn add(&mut self, mode: CulledView, c: [Vec4; 3], visible: bool) {
        if mode.outline() && !visible {
            for k in 0..3 {
                self.edges.push([c[k], c[(k + 1) % 3]]);
            }
        }
        if mode.markers() {
            self.markers.push(((c[0] + c[1] + c[2]) / 3.0, visible));
        }
    }

    /// Draw onto `grid`: culled edges, then culled markers, then visible
    /// markers on top; with `values`, their colours become the cells'
    /// values too ([`Grid::draw_over`]). Returns whether there was
    /// anything to draw.
    pub fn draw(&self, grid: &mut Grid, values: bool) -> bool {
        if self.edges.is_empty() && self.markers.is_empty() {
            return false;
        }
        let (w, h) = (grid.width(), grid.height());
        let to_cell = |c: Vec4| {
            let (x, y) = (c.x / c.w, c.y / c.w);
            let col = ((x + 1.0) * 0.5 * w as f32).floor();
            let row = ((1.0 - y) * 0.5 * h as f32).floor();
            // Clipped to the guard band, so these are finite and small.
            IVec2::new(col as i32, row as i32)
        };
        let put = |grid: &mut Grid, p: IVec2, ch: char, fg: Rgb| {
            if let Some(old) = grid.get(p.x as u32, p.y as u32).copied()
                && p.x >= 0
                && p.y >= 0
            {
                let cell = Cell {
                    ch,
                    fg: Some(fg),
                    bg: old.bg,
                };
                match values {
                    true => grid.draw_over(p.x, p.y, cell),
                    false => grid.set(p.x, p.y, cell),
                }
            }
        };
        for &[a, b] in &self.edges {
            if let Some((a, b)) = clip_segment(a, b) {
                for p in bresenham_clipped(to_cell(a), to_cell(b), w, h) {
                    put(grid, p, CULLED_GLYPH, RED);
                }
            }
        }
        for pass in [false, true] {
            for &(c, visible) in self.markers.iter().filter(|m| m.1 == pass) {
                if clip::outcode(c) == 0 {
                    let (ch, fg) = if visible {
                        (VISIBLE_MARK, GREEN)
                    } else {
                        (CULLED_MARK, RED)
                    };
                    put(grid, to_cell(c), ch, fg);
                }
            }
        }
        true
    }
}
