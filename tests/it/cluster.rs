//! Cluster culling changes nothing but the work done: every frame, with a
//! mesh's clusters and without them, is the same bit for bit — colour,
//! depth, coverage, fragment counts, statistics and counters — across
//! cameras close and far, objects straddling the near plane and the guard
//! band, tiny and huge scales, every shading and the depth test forced.

use cellrast::mesh::{Mesh, builtin};
use cellrast::pipeline::{RenderOptions, Renderer};
use cellrast::plan::Force;
use cellrast::scene::{Object, Scene};
use cellrast::shade::Shading;

/// A deterministic generator of floats in [0, 1).
fn rng(mut s: u64) -> impl FnMut() -> f32 {
    move || {
        s = s
            .wrapping_mul(6364136223846793005)
            .wrapping_add(1442695040888963407);
        (s >> 40) as f32 / (1u64 << 24) as f32
    }
}

/// The same mesh without clusters.
fn unclustered(m: &Mesh) -> Mesh {
    let c = m.without_clusters();
    assert!(c.clusters().is_none());
    c
}

#[test]
fn frames_with_and_without_clusters_are_identical() {
    // An OBJ file's order (a torus written row by row, no normals: its
    // clusters are the file's runs, its normals averaged).
    let t = builtin::torus(36, 18).unwrap();
    let mut obj = String::new();
    for p in t.positions() {
        obj.push_str(&format!("v {} {} {}\n", p.x, p.y, p.z));
    }
    for tri in t.triangles() {
        obj.push_str(&format!("f {} {} {}\n", tri[0] + 1, tri[1] + 1, tri[2] + 1));
    }
    let from_obj = cellrast::mesh::obj::parse(&obj, std::path::Path::new("t.obj")).unwrap();
    assert!(from_obj.clusters().is_some());
    let meshes = [
        builtin::sphere(200, 100).unwrap(),
        builtin::sphere(24, 12).unwrap(),
        builtin::torus(256, 128).unwrap(),
        builtin::torus(40, 20).unwrap(),
        builtin::cube(),
        from_obj,
    ];
    let mut r = rng(0x5eed);
    let (mut frames, mut culled) = (0, 0u64);
    let n: usize = std::env::var("CELLRAST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(60);
    for case in 0..n {
        let mesh = &meshes[(r() * meshes.len() as f32) as usize % meshes.len()];
        let plain = unclustered(mesh);
        let mut scene = Scene::default();
        // From far away to inside the near plane, off-centre.
        let dist = [0.05, 0.6, 1.5, 3.0, 8.0, 40.0][case % 6] * (0.8 + 0.4 * r());
        scene.camera.position = [(r() - 0.5) * dist, (r() - 0.5) * dist, dist];
        scene.camera.target = [(r() - 0.5) * 2.0, (r() - 0.5) * 2.0, 0.0];
        scene.camera.fov_y = 20.0 + 100.0 * r();
        scene.objects = vec![Object {
            // Partly off screen, into the guard band and beyond.
            position: [(r() - 0.5) * 4.0, (r() - 0.5) * 3.0, (r() - 0.5) * 2.0],
            rotation: [360.0 * r(), 360.0 * r(), 360.0 * r()],
            spin: [0.0; 3],
            scale: [0.001, 0.3, 1.0, 2.5, 1000.0][case % 5] * (0.5 + r()),
            ..Object::default()
        }];
        let size = [(160, 48), (640, 240), (37, 11), (1, 1), (200, 60)][case % 5];
        let opts = RenderOptions {
            shading: Shading::ALL[1 + case % 3],
            force: Force {
                depth_test: case % 2 == 0,
                per_sample_geometry: case % 7 == 3,
                ..Force::default()
            },
            aa: [1, 1, 2][case % 3],
            ..RenderOptions::default()
        };
        let mut a = Renderer::new(size.0, size.1, &opts).unwrap();
        let mut b = Renderer::new(size.0, size.1, &opts).unwrap();
        for t in [0.0, 0.37] {
            let ia = a.render(&scene, std::slice::from_ref(mesh), t, &opts).unwrap();
            let ib = b.render(&scene, std::slice::from_ref(&plain), t, &opts).unwrap();
            let what = format!("case {case} t {t}: {:?}", scene.camera);
            assert_eq!(ib.stats, ia.stats, "{what}");
            assert_eq!(ib.counters, ia.counters, "{what}");
            assert_eq!(ib.plan, ia.plan, "{what}");
            let (ta, tb) = (a.target(), b.target());
            let bits = |v: &[glam::Vec3]| {
                v.iter()
                    .flat_map(|c| c.to_array().map(f32::to_bits))
                    .collect::<Vec<_>>()
            };
            assert_eq!(ta.covered, tb.covered, "{what}");
            assert_eq!(ta.frags, tb.frags, "{what}");
            let depth = |v: &[f32]| v.iter().map(|d| d.to_bits()).collect::<Vec<_>>();
            assert_eq!(depth(&ta.depth), depth(&tb.depth), "{what}");
            // Colours only where covered: elsewhere they are stale by design.
            let live = |t: &cellrast::target::Target| {
                let c = bits(&t.color);
                c.chunks(3)
                    .zip(&t.covered)
                    .filter(|(_, k)| **k)
                    .flat_map(|(c, _)| c.to_vec())
                    .collect::<Vec<_>>()
            };
            assert_eq!(live(ta), live(tb), "{what}");
            assert_eq!(a.grid(), b.grid(), "{what}");
            assert_eq!(b.cluster_culled(), 0);
            culled += a.cluster_culled();
            frames += 1;
        }
    }
    // The comparison means something: clusters were culled, often.
    assert!(
        culled > 100 * frames as u64,
        "{culled} triangles in {frames} frames"
    );
}

#[test]
fn vertices_no_triangle_uses_still_say_whether_anything_needs_clipping() {
    // Four unused vertices behind the eye, then a sphere: its back is
    // culled a cluster at a time, but the plan must still see a vertex
    // outside the clip volume, as it does without clusters.
    let s = builtin::sphere(48, 24).unwrap();
    let mut positions = vec![glam::Vec3::new(0.0, 0.0, 50.0); 4];
    positions.extend_from_slice(s.positions());
    let mut normals = vec![glam::Vec3::Z; 4];
    normals.extend_from_slice(s.normals());
    let tris = s.triangles().iter().map(|t| t.map(|i| i + 4)).collect();
    let mut m = Mesh::new(positions, normals, tris);
    m.smooth = true;
    let scene = Scene {
        objects: vec![Object {
            spin: [0.0; 3],
            ..Object::default()
        }],
        ..Scene::default()
    };
    let opts = RenderOptions::default();
    let (mut a, mut b) = (
        Renderer::new(80, 24, &opts).unwrap(),
        Renderer::new(80, 24, &opts).unwrap(),
    );
    let ia = a.render(&scene, std::slice::from_ref(&m), 0.0, &opts).unwrap();
    let ib = b.render(&scene, &[m.without_clusters()], 0.0, &opts).unwrap();
    assert!(a.cluster_culled() > 0);
    assert!(ib.plan.near_clip);
    assert_eq!(ia.plan, ib.plan);
    assert_eq!(ia.stats, ib.stats);
}
