//! The report's cube figures: the wireframe of A–H, visibility by
//! triangle, and culled faces at several rotations.
//!
//! Input: a [`Layout`]. Output: a [`Grid`]. `cube-wireframe` projects the
//! twelve cube edges itself (lines, not triangles); the other two run the
//! real pipeline with its culled-triangle overlays, so the figure is what
//! `cellrast render --show-culled` computes.

use glam::{IVec2, Vec3, Vec4};

use super::{Figure, Layout, fitted_camera, label_for, panel};
use crate::camera;
use crate::cells::blit::Blit;
use crate::cells::{Cell, Grid, Rgb, to_rgb};
use crate::clip::clip_segment;
use crate::error::Error;
use crate::mesh::builtin::{self, CUBE_CORNER_NAMES};
use crate::pipeline::overlay::{CULLED_MARK, GREEN, RED, VISIBLE_MARK};
use crate::pipeline::{CulledView, RenderOptions, rotation_xyz};
use crate::raster::bresenham_clipped;
use crate::scene::{Camera, Object, Projection, Scene};
use crate::shade::Shading;

/// The report's viewing direction for the visibility figure.
pub const REPORT_VIEW_DIR: Vec3 = Vec3::new(0.5, -0.5, -1.0);

/// The cube's twelve edges, as the report lists its four loops.
pub const CUBE_EDGES: [(usize, usize); 12] = [
    (0, 1),
    (1, 3),
    (3, 2),
    (2, 0), // back: A B D C
    (4, 5),
    (5, 7),
    (7, 6),
    (6, 4), // front: E F H G
    (0, 4),
    (1, 5),
    (2, 6),
    (3, 7), // joining back to front
];

/// A glyph that follows a line's direction on screen (cells are
/// `aspect` times taller than wide).
fn slope_glyph(d: IVec2, aspect: f32) -> char {
    let (dx, dy) = (d.x as f32, -d.y as f32 * aspect);
    let a = dy.atan2(dx).to_degrees().rem_euclid(180.0);
    match a {
        a if !(22.5..157.5).contains(&a) => '-',
        a if a < 67.5 => '/',
        a if a < 112.5 => '|',
        _ => '\\',
    }
}

/// A clip-space point (in front of the camera) in cell coordinates.
fn to_cell(c: Vec4, w: u32, h: u32) -> IVec2 {
    let (x, y) = (c.x / c.w, c.y / c.w);
    IVec2::new(
        ((x + 1.0) * 0.5 * w as f32).floor() as i32,
        ((1.0 - y) * 0.5 * h as f32).floor() as i32,
    )
}

/// Bounding radius of the cube (half its diagonal) with a small margin.
const CUBE_RADIUS: f32 = 1.8;

/// `cube-wireframe`: the cube's twelve edges in perspective, corners named.
pub fn cube_wireframe(layout: &Layout) -> Result<Grid, Error> {
    let (w, h) = (layout.width, layout.height);
    let cam = fitted_camera(CUBE_RADIUS, w, h, layout.cell_aspect);
    let view = camera::view(&cam, w, h, layout.cell_aspect)?;
    // The report's plot looks from the front right, a little above.
    let model = rotation_xyz(Vec3::new(20.0, -30.0, 0.0));
    let cube = builtin::cube();
    let clip: Vec<Vec4> = cube
        .positions()
        .iter()
        .map(|&p| view.view_proj * model * p.extend(1.0))
        .collect();
    let mut g = Grid::new(w, h);
    let ink = Some(to_rgb(Vec3::new(0.4, 0.7, 1.0)));
    for &(a, b) in &CUBE_EDGES {
        if let Some((p, q)) = clip_segment(clip[a], clip[b]) {
            let (p, q) = (to_cell(p, w, h), to_cell(q, w, h));
            let ch = slope_glyph(q - p, layout.cell_aspect);
            for c in bresenham_clipped(p, q, w, h) {
                g.draw_over(
                    c.x,
                    c.y,
                    Cell {
                        ch,
                        fg: ink,
                        bg: None,
                    },
                );
            }
        }
    }
    let label = Some([255, 255, 255]);
    for (k, &c) in clip.iter().enumerate() {
        if c.w > 0.0 {
            let p = to_cell(c, w, h);
            g.draw_over(
                p.x,
                p.y,
                Cell {
                    ch: CUBE_CORNER_NAMES[k],
                    fg: label,
                    bg: None,
                },
            );
        }
    }
    Ok(g)
}

fn cube_scene(camera: Camera) -> Scene {
    Scene {
        camera,
        objects: vec![Object {
            spin: [0.0; 3],
            ..Object::default()
        }],
        ..Scene::default()
    }
}

/// `cube-visibility`: the cube seen along [0.5, −0.5, −1], its twelve
/// triangles drawn, a marker at each centroid, the legend beside it.
pub fn cube_visibility(layout: &Layout) -> Result<Figure, Error> {
    let (w, h) = (layout.width, layout.height);
    let legend_w = if w >= 40 { 20 } else { 0 };
    let pw = w - legend_w;
    let d = REPORT_VIEW_DIR.normalize();
    let scene = cube_scene(Camera {
        projection: Projection::Orthographic,
        position: (-d * 10.0).to_array(),
        height: 4.0,
        ..Camera::default()
    });
    let opts = RenderOptions {
        shading: Shading::Wireframe,
        culled: CulledView::Both,
        cell_aspect: layout.cell_aspect,
        ..RenderOptions::default()
    };
    let (panel, info) = panel(pw, h, &scene, &opts)?;
    let stats = info.stats;
    let mut g = Grid::new(w, h);
    g.paste(0, 0, &panel);
    if legend_w > 0 {
        let visible = stats.triangles - stats.culled;
        let lines: [(String, Option<Rgb>); 5] = [
            ("view [0.5,-0.5,-1]".into(), None),
            (format!("{VISIBLE_MARK} visible  {visible:>2}"), Some(GREEN)),
            (format!("{CULLED_MARK} culled   {:>2}", stats.culled), Some(RED)),
            ("visible iff n·d < 0".into(), None),
            ("edge-on is culled".into(), None),
        ];
        for (k, (s, fg)) in lines.iter().enumerate() {
            g.text(pw + 1, 1 + k as u32, s, *fg);
        }
    }
    Ok(Figure {
        grid: g,
        passes: vec![info],
    })
}

/// Rotations shown by `cube-culled`.
pub const CULLED_ROTATIONS: [[f32; 3]; 3] = [[20.0, 30.0, 0.0], [-25.0, 140.0, 0.0], [50.0, -60.0, 15.0]];

/// `cube-culled`: visible faces filled, culled faces outlined in red, at
/// several rotations side by side.
pub fn cube_culled(layout: &Layout) -> Result<Figure, Error> {
    let (w, h) = (layout.width, layout.height);
    let n = CULLED_ROTATIONS.len() as u32;
    let pw = (w / n).max(1);
    let ph = h.saturating_sub(1).max(1);
    let scene = cube_scene(fitted_camera(CUBE_RADIUS, pw, ph, layout.cell_aspect));
    let mut g = Grid::new(w, h);
    let mut passes = Vec::new();
    for (k, rot) in CULLED_ROTATIONS.iter().enumerate() {
        let opts = RenderOptions {
            culled: CulledView::Outline,
            cell_aspect: layout.cell_aspect,
            rotate: *rot,
            blit: Blit::Ramp,
            ..RenderOptions::default()
        };
        let (panel, info) = panel(pw, ph, &scene, &opts)?;
        let stats = info.stats;
        passes.push(info);
        let x = k as u32 * pw;
        g.paste(x, 0, &panel);
        if h > 1 {
            let (d, c) = (stats.drawn, stats.culled);
            let forms = [
                format!("{d} drawn, {c} culled"),
                format!("{d} drawn {c} culled"),
                format!("{d}/{c}"),
            ];
            let forms: Vec<&str> = forms.iter().map(String::as_str).collect();
            let label = label_for(&forms, pw).unwrap_or_default();
            g.text(
                x + (pw.saturating_sub(label.chars().count() as u32)) / 2,
                h - 1,
                &label,
                None,
            );
        }
    }
    Ok(Figure { grid: g, passes })
}
