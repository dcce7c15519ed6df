//! `cellrast demo NAME`: the report's figures, reproduced.
//!
//! Input: a demo name and a cell-grid size. Output: one or more
//! [`Figure`]s — a [`Grid`] and what each pipeline pass drawn into it
//! did — encoded like any headless frame. Each figure lives with the stage it
//! shows: [`figures2d`] for lines and triangle fills, [`figures3d`] for
//! the cube and visible-surface detection.

pub mod figures2d;
pub mod figures3d;
pub mod light;

use crate::cells::Grid;
use crate::error::Error;
use crate::pipeline::{FrameInfo, RenderOptions, Renderer};
use crate::scene::{Camera, Scene};

/// The report's figures (`cellrast demo NAME`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Demo {
    /// The report's triangle drawn as three Bresenham lines.
    BresenhamTriangle,
    /// The same triangle filled by the scanline method.
    ScanlineTriangle,
    /// A triangle fan through both rasterizers, shown as overdraw.
    FillRules,
    /// The cube's twelve edges in perspective, corners A–H named.
    CubeWireframe,
    /// The cube along [0.5, −0.5, −1]: visible and culled triangles marked.
    CubeVisibility,
    /// Visible faces filled, culled ones outlined, at several rotations.
    CubeCulled,
    /// The Phong model's terms one by one, in six labelled panels.
    PhongTerms,
    /// A coarse sphere with a tight highlight, Gouraud beside Phong.
    GouraudVsPhong,
}

/// How the figure is fitted to the grid.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Layout {
    /// Grid width in cells.
    pub width: u32,
    /// Grid height in cells.
    pub height: u32,
    /// Keep the figure's shape (cells are `cell_aspect` times taller than
    /// wide) instead of stretching it to the whole grid.
    pub keep_shape: bool,
    /// Cell height / width.
    pub cell_aspect: f32,
}

/// One frame of a demo: the grid, and the stats, plan and counters of
/// each pipeline pass drawn into it, in drawing order (none for the 2D
/// figures and the hand-projected wireframe).
#[derive(Clone, Debug)]
pub struct Figure {
    /// The cells.
    pub grid: Grid,
    /// What each panel's render did.
    pub passes: Vec<FrameInfo>,
}

impl From<Grid> for Figure {
    fn from(grid: Grid) -> Self {
        Figure {
            grid,
            passes: Vec::new(),
        }
    }
}

/// Render a demo into its frames.
pub fn render(demo: Demo, layout: &Layout) -> Result<Vec<Figure>, Error> {
    crate::target::check_size(layout.width, layout.height)?;
    Ok(vec![match demo {
        Demo::BresenhamTriangle => figures2d::report_triangle(layout, false)?.into(),
        Demo::ScanlineTriangle => figures2d::report_triangle(layout, true)?.into(),
        Demo::FillRules => figures2d::fill_rules(layout)?.into(),
        Demo::CubeWireframe => figures3d::cube_wireframe(layout)?.into(),
        Demo::CubeVisibility => figures3d::cube_visibility(layout)?,
        Demo::CubeCulled => figures3d::cube_culled(layout)?,
        Demo::PhongTerms => light::phong_terms(layout)?,
        Demo::GouraudVsPhong => light::gouraud_vs_phong(layout)?,
    }])
}

/// A default-fov camera on +z far enough that a sphere of `radius` around
/// the origin fits a `w × h` cell panel in both directions.
pub fn fitted_camera(radius: f32, w: u32, h: u32, aspect: f32) -> Camera {
    let c = Camera::default();
    let half_y = (c.fov_y * 0.5).to_radians();
    let image_aspect = w as f32 / (h as f32 * aspect);
    let half_x = (half_y.tan() * image_aspect).atan();
    let dist = radius / half_y.min(half_x).sin();
    Camera {
        position: [0.0, 0.0, dist],
        ..c
    }
}

/// The first of `forms` (longest first) that fits a panel `width` cells
/// wide with a blank column to spare, so neighbouring panels' labels stay
/// apart.
pub fn label_for(forms: &[&str], width: u32) -> Option<String> {
    forms
        .iter()
        .find(|f| f.chars().count() < width as usize)
        .map(|f| (*f).to_string())
}

/// Render a scene at time 0 with the pipeline into a `w × h` grid.
pub fn panel(w: u32, h: u32, scene: &Scene, opts: &RenderOptions) -> Result<(Grid, FrameInfo), Error> {
    let mut r = Renderer::new(w, h, opts)?;
    let meshes = scene.load_meshes()?;
    let info = r.render(scene, &meshes, 0.0, opts)?;
    Ok((r.grid().clone(), info))
}
