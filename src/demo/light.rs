//! The report's light figures: the Phong terms one by one, and Gouraud
//! against Phong on a coarse sphere.
//!
//! Input: a [`Layout`]. Output: a [`Grid`] of labelled panels, each drawn
//! by the real pipeline with `--terms` and `--shading` as a user would set
//! them.

use super::{Figure, Layout, fitted_camera, label_for, panel};
use crate::cells::Grid;
use crate::error::Error;
use crate::pipeline::{FrameInfo, RenderOptions};
use crate::scene::{Material, Object, Scene};
use crate::shade::{Shading, Terms};

const fn terms(ambient: bool, diffuse: bool, specular: bool) -> Terms {
    Terms {
        ambient,
        diffuse,
        specular,
    }
}

/// The panels of `phong-terms`: label, terms, modified parameters.
pub const PHONG_PANELS: [(&str, Terms, bool); 6] = [
    ("ambient", terms(true, false, false), false),
    ("diffuse", terms(false, true, false), false),
    ("specular", terms(false, false, true), false),
    ("ambient+diffuse", terms(true, true, false), false),
    ("all three", terms(true, true, true), false),
    ("modified", terms(true, true, true), true),
];

/// The report's "modified parameters" panel: a warmer, glossier surface.
fn modified() -> Material {
    Material {
        color: [1.0, 0.55, 0.25],
        ambient: [0.25; 3],
        diffuse: [0.6; 3],
        specular: [0.9; 3],
        shininess: 8.0,
    }
}

fn sphere_scene(mesh: &str, w: u32, h: u32, aspect: f32, material: Material) -> Scene {
    Scene {
        camera: fitted_camera(1.1, w, h, aspect),
        objects: vec![Object {
            mesh: mesh.into(),
            spin: [0.0; 3],
            material,
            ..Object::default()
        }],
        ..Scene::default()
    }
}

/// Lay out `n` labelled panels in `cols` columns, each drawn by `draw`.
fn panels(
    layout: &Layout,
    cols: u32,
    labels: &[&str],
    mut draw: impl FnMut(usize, u32, u32) -> Result<(Grid, FrameInfo), Error>,
) -> Result<Figure, Error> {
    let (w, h) = (layout.width, layout.height);
    let n = labels.len() as u32;
    let rows = n.div_ceil(cols);
    let pw = (w / cols).max(1);
    let ph = (h / rows).max(2);
    let mut g = Grid::new(w, h);
    let mut passes = Vec::new();
    for (k, label) in labels.iter().enumerate() {
        let (cx, cy) = (k as u32 % cols * pw, k as u32 / cols * ph);
        let (img, info) = draw(k, pw, ph - 1)?;
        passes.push(info);
        g.paste(cx, cy, &img);
        // The label, or its part before " (…)", else that part cut short.
        let short = label.split(" (").next().unwrap_or(label);
        let room = (pw as usize).saturating_sub(1).max(1);
        let label = label_for(&[label, short], pw).unwrap_or_else(|| short.chars().take(room).collect());
        let x = cx + (pw.saturating_sub(label.chars().count() as u32)) / 2;
        g.text(x, cy + ph - 1, &label, None);
    }
    Ok(Figure { grid: g, passes })
}

/// `phong-terms`: ambient, diffuse, specular, ambient+diffuse, all three,
/// and all three with modified parameters, on one smooth sphere.
pub fn phong_terms(layout: &Layout) -> Result<Figure, Error> {
    let labels: Vec<&str> = PHONG_PANELS.iter().map(|p| p.0).collect();
    panels(layout, 3, &labels, |k, w, h| {
        let (_, terms, modify) = PHONG_PANELS[k];
        let mat = if modify { modified() } else { Material::default() };
        let scene = sphere_scene("sphere:48x24", w, h, layout.cell_aspect, mat);
        let opts = RenderOptions {
            terms,
            cell_aspect: layout.cell_aspect,
            ..RenderOptions::default()
        };
        panel(w, h, &scene, &opts)
    })
}

/// The coarse sphere of `gouraud-vs-phong`.
pub const COARSE_SPHERE: &str = "sphere:10x6";

/// `gouraud-vs-phong`: a low-polygon sphere with a tight highlight, shaded
/// both ways: Gouraud only sees the highlight where it hits a vertex.
pub fn gouraud_vs_phong(layout: &Layout) -> Result<Figure, Error> {
    let labels = ["Gouraud (per vertex)", "Phong (per sample)"];
    panels(layout, 2, &labels, |k, w, h| {
        let mat = Material {
            color: [0.9, 0.9, 0.9],
            specular: [1.0; 3],
            shininess: 60.0,
            ..Material::default()
        };
        let mut scene = sphere_scene(COARSE_SPHERE, w, h, layout.cell_aspect, mat);
        // Turned so the highlight falls inside a face, between vertices.
        scene.objects[0].rotation = [0.0, 16.0, 0.0];
        let opts = RenderOptions {
            shading: if k == 0 { Shading::Gouraud } else { Shading::Phong },
            cell_aspect: layout.cell_aspect,
            ..RenderOptions::default()
        };
        panel(w, h, &scene, &opts)
    })
}
