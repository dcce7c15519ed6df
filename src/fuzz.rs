//! Fuzzing entry points: raw bytes into each input path, with the
//! pipeline's invariants checked.
//!
//! Input: arbitrary bytes. Output: nothing; a panic is a finding. The
//! cargo-fuzz targets in `fuzz/` call these, and the test suite runs them
//! on random and hand-picked inputs (`tests/it/hard.rs`), where the bytes
//! of any crash the fuzzer finds belong as a regression test.
//!
//! - [`obj`]: the bytes as an OBJ file (any UTF-8 or not).
//! - [`scene`]: the bytes as a TOML scene file.
//! - [`pipeline`]: the bytes as raw `f32` bit patterns — mesh positions,
//!   normals, a camera, a light, a rotation — rendered through every
//!   shading mode on a small grid; no sample may be NaN and no luma
//!   outside [0, 1] ([`check_frame`]).

use std::path::Path;

use glam::Vec3;

use crate::cells::blit::Blit;
use crate::mesh::Mesh;
use crate::pipeline::{RenderOptions, Renderer};
use crate::scene::{Camera, LightKind, Object, Projection, Scene};
use crate::shade::Shading;

/// Check a rendered frame's invariants (panics on a violation): finite
/// colours, no NaN depth, lumas in [0, 1].
pub fn check_frame(r: &Renderer) {
    let t = r.target();
    for (i, c) in t.color.iter().enumerate() {
        assert!(c.is_finite(), "colour {c} at sample {i}");
        assert!(!t.depth[i].is_nan(), "NaN depth at sample {i}");
    }
    for l in &r.grid().luma {
        assert!(l.is_finite() && (0.0..=1.0).contains(l), "luma {l}");
    }
}

/// Parse the bytes as an OBJ file; it must return, not panic.
pub fn obj(data: &[u8]) {
    if let Ok(text) = std::str::from_utf8(data)
        && let Ok(m) = crate::mesh::obj::parse(text, Path::new("fuzz.obj"))
    {
        let n = m.positions().len() as u32;
        assert!(
            m.triangles().iter().flatten().all(|&i| i < n),
            "index out of range"
        );
        assert_eq!(m.normals().len(), m.positions().len());
        assert!(m.normals().iter().all(|v| v.is_finite()));
        assert!(m.positions().iter().all(|v| v.is_finite()));
    }
}

/// Parse the bytes as a scene file; a scene that loads must render.
pub fn scene(data: &[u8]) {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let Ok(mut scene) = crate::scene::load::parse(text, Path::new("fuzz.toml")) else {
        return;
    };
    // Only built-in meshes of bounded size: a fuzzer must not read files.
    for o in &mut scene.objects {
        if !matches!(
            crate::scene::MeshSpec::parse(&o.mesh),
            Ok(crate::scene::MeshSpec::Cube)
        ) {
            o.mesh = "sphere:8x4".into();
        }
    }
    let Ok(meshes) = scene.load_meshes() else { return };
    let opts = RenderOptions::default();
    if let Ok(mut r) = Renderer::new(12, 6, &opts)
        && r.render(&scene, &meshes, 0.5, &opts).is_ok()
    {
        check_frame(&r);
    }
}

/// Read little-endian f32s (any bit pattern, NaN and inf included).
fn floats(data: &[u8]) -> Vec<f32> {
    data.chunks_exact(4)
        .map(|c| f32::from_le_bytes([c[0], c[1], c[2], c[3]]))
        .collect()
}

/// Render a mesh made of raw f32 bit patterns through every shading mode.
pub fn pipeline(data: &[u8]) {
    let f = floats(data);
    if f.len() < 16 {
        return;
    }
    let at = |i: usize| f[i];
    let v3 = |i: usize| Vec3::new(at(i), at(i + 1), at(i + 2));
    // Header: camera position, rotation, light position, flags.
    let flags = at(15).to_bits();
    let camera = Camera {
        projection: if flags & 1 == 0 {
            Projection::Perspective
        } else {
            Projection::Orthographic
        },
        position: v3(0).to_array(),
        ..Camera::default()
    };
    let mut scene = Scene {
        camera,
        objects: vec![Object {
            rotation: v3(3).to_array(),
            spin: [0.0; 3],
            ..Object::default()
        }],
        ..Scene::default()
    };
    scene.light.position = v3(6).to_array();
    if flags & 2 != 0 {
        scene.light.kind = LightKind::Directional;
        scene.light.direction = v3(9).to_array();
    }
    scene.objects[0].material.shininess = at(12);
    // The rest: triangles of three positions and three normals each.
    let body = &f[16..];
    let (mut positions, mut normals, mut triangles) = (Vec::new(), Vec::new(), Vec::new());
    for tri in body.chunks_exact(18).take(64) {
        let base = positions.len() as u32;
        for k in 0..3 {
            let p = Vec3::new(tri[k * 6], tri[k * 6 + 1], tri[k * 6 + 2]);
            let n = Vec3::new(tri[k * 6 + 3], tri[k * 6 + 4], tri[k * 6 + 5]);
            positions.push(p);
            normals.push(n.try_normalize().unwrap_or(Vec3::ZERO));
        }
        triangles.push([base, base + 1, base + 2]);
    }
    let mut mesh = Mesh::new(positions, normals, triangles);
    mesh.smooth = flags & 4 != 0;
    let meshes = [mesh];
    let raster = if flags & 8 == 0 {
        crate::raster::RasterMode::Exact
    } else {
        crate::raster::RasterMode::Scanline
    };
    for shading in Shading::ALL {
        for blit in [Blit::Ramp, Blit::Half] {
            let opts = RenderOptions {
                shading,
                blit,
                raster,
                ..RenderOptions::default()
            };
            let Ok(mut r) = Renderer::new(9, 5, &opts) else {
                return;
            };
            // Invalid cameras are refused with an error; that is fine.
            if r.render(&scene, &meshes, 0.0, &opts).is_ok() {
                check_frame(&r);
            }
        }
    }
}
