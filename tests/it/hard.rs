//! The hard cases, each by name (ARCHITECTURE.md lists how each is
//! handled), plus property tests with adversarial floats and the fuzz
//! entry points on random bytes.

use cellrast::cells::blit::Blit;
use cellrast::mesh::{Mesh, builtin};
use cellrast::pipeline::{FrameInfo, RenderOptions, Renderer};
use cellrast::raster::RasterMode;
use cellrast::scene::{LightKind, Object, Scene};
use cellrast::shade::Shading;
use glam::{Vec2, Vec3};
use proptest::prelude::*;

use crate::common::{cases, coverage, run, run_cpu_timed, stdout_ok, temp};

fn scene_of(n: usize) -> Scene {
    Scene {
        objects: vec![
            Object {
                spin: [0.0; 3],
                ..Object::default()
            };
            n
        ],
        ..Scene::default()
    }
}

/// Render `mesh` in the default scene through every shading mode; check
/// that no sample is NaN and no luma leaves [0, 1].
fn sane(mesh: Mesh, rotate: [f32; 3]) -> Vec<FrameInfo> {
    let scene = scene_of(1);
    let mut infos = Vec::new();
    for shading in Shading::ALL {
        for raster in [RasterMode::Exact, RasterMode::Scanline] {
            let opts = RenderOptions {
                shading,
                raster,
                rotate,
                ..RenderOptions::default()
            };
            let mut r = Renderer::new(24, 10, &opts).unwrap();
            let info = r.render(&scene, std::slice::from_ref(&mesh), 0.0, &opts).unwrap();
            cellrast::fuzz::check_frame(&r);
            infos.push(info);
        }
    }
    infos
}

fn soup(points: &[[f32; 3]]) -> Mesh {
    let positions: Vec<Vec3> = points.iter().map(|&p| Vec3::from(p)).collect();
    let triangles = (0..positions.len() as u32 / 3)
        .map(|k| [3 * k, 3 * k + 1, 3 * k + 2])
        .collect();
    let normals = vec![Vec3::Z; positions.len()];
    Mesh::new(positions, normals, triangles)
}

#[test]
fn hard_zero_area_triangles_draw_nothing() {
    let collinear = soup(&[[-1.0, -1.0, 0.0], [0.0, 0.0, 0.0], [1.0, 1.0, 0.0]]);
    let repeated = soup(&[[0.5, 0.5, 0.0], [0.5, 0.5, 0.0], [-0.5, 0.2, 0.0]]);
    for m in [collinear, repeated] {
        for info in sane(m, [0.0; 3]) {
            assert_eq!(info.stats.drawn, 0);
            assert_eq!(info.stats.samples_shaded, 0);
        }
    }
}

#[test]
fn hard_slivers_of_1000_to_1_tile_without_cracks() {
    // A 40×20 rectangle cut into 500 strips of 40×0.04, each split along
    // its diagonal: 1000 triangles of aspect 1000:1.
    let mut tris = Vec::new();
    for k in 0..500 {
        let (y0, y1) = (k as f32 * 0.04, (k + 1) as f32 * 0.04);
        let (a, b, c, d) = (
            Vec2::new(0.0, y0),
            Vec2::new(40.0, y0),
            Vec2::new(40.0, y1),
            Vec2::new(0.0, y1),
        );
        tris.push([a, b, c]);
        tris.push([a, c, d]);
    }
    let c = coverage(&tris, 48, 24);
    for y in 0..24 {
        for x in 0..48 {
            let want = u32::from(x < 40 && y < 20);
            assert_eq!(c[(y * 48 + x) as usize], want, "sample ({x},{y})");
        }
    }
}

#[test]
fn hard_sub_pixel_triangles_tile_without_cracks() {
    // A 10×10 square of 0.1-sample quads: 20 000 triangles, most covering
    // no sample centre, and every centre exactly once.
    let mut tris = Vec::new();
    for i in 0..100 {
        for j in 0..100 {
            let p = |a: i32, b: i32| Vec2::new(3.0 + (i + a) as f32 * 0.1, 2.0 + (j + b) as f32 * 0.1);
            tris.push([p(0, 0), p(1, 0), p(1, 1)]);
            tris.push([p(0, 0), p(1, 1), p(0, 1)]);
        }
    }
    let c = coverage(&tris, 16, 14);
    for y in 0..14u32 {
        for x in 0..16u32 {
            let inside = (3..13).contains(&x) && (2..12).contains(&y);
            assert_eq!(c[(y * 16 + x) as usize], u32::from(inside), "sample ({x},{y})");
        }
    }
}

#[test]
fn hard_vertices_on_cell_corners_and_sample_centres() {
    for offset in [0.0f32, 0.5] {
        let c = Vec2::new(10.0, 8.0) + Vec2::splat(offset);
        let rim: Vec<Vec2> = (0..6)
            .map(|k| {
                (c + Vec2::from_angle(k as f32 * std::f32::consts::TAU / 6.0) * 6.0).round()
                    + Vec2::splat(offset)
            })
            .collect();
        let tris: Vec<[Vec2; 3]> = (0..6).map(|k| [c, rim[k], rim[(k + 1) % 6]]).collect();
        let cov = coverage(&tris, 24, 18);
        assert!(cov.iter().all(|&n| n <= 1), "offset {offset}");
        assert_eq!(cov[(8 * 24 + 10) as usize], 1, "the shared centre once");
    }
}

#[test]
fn hard_a_1000_gon_from_obj() {
    let mut s = String::new();
    for k in 0..1000 {
        let a = k as f32 * std::f32::consts::TAU / 1000.0;
        s.push_str(&format!("v {} {} 0\n", a.cos(), a.sin()));
    }
    s.push('f');
    for k in 1..=1000 {
        s.push_str(&format!(" {k}"));
    }
    s.push('\n');
    let m = cellrast::mesh::obj::parse(&s, std::path::Path::new("gon.obj")).unwrap();
    assert_eq!(m.triangles().len(), 998);
    // `sane` renders wireframe, flat, Gouraud, Phong, each exact then
    // scanline. The disc faces the camera: every filled mode draws it, the
    // exact rasterizer the same samples whatever the shading, the
    // scanline one at least as many (it writes shared edges twice).
    let infos = sane(m, [0.0; 3]);
    let shaded: Vec<u64> = infos.iter().map(|i| i.stats.samples_shaded).collect();
    let (exact, scan) = (shaded[2], shaded[3]);
    assert!(exact > 0, "the disc drew nothing: {shaded:?}");
    assert!(scan >= exact, "{shaded:?}");
    assert_eq!(shaded[2..], [exact, scan, exact, scan, exact, scan], "{shaded:?}");
    assert!(infos.iter().all(|i| i.stats.drawn + i.stats.culled == 998));

    // The same fan in 2D, big: its 998 slivers cover every sample centre
    // of the disc exactly once — none twice, none missed — and nothing
    // outside it (the polygon lies within 1e-4 samples of the circle).
    let (c, r) = (Vec2::new(40.0, 40.0), 30.0f32);
    let p = |k: usize| {
        let a = k as f32 * std::f32::consts::TAU / 1000.0;
        c + r * Vec2::new(a.cos(), a.sin())
    };
    let tris: Vec<[Vec2; 3]> = (1..999).map(|k| [p(0), p(k), p(k + 1)]).collect();
    let counts = coverage(&tris, 80, 80);
    for (i, &n) in counts.iter().enumerate() {
        let centre = Vec2::new((i % 80) as f32 + 0.5, (i / 80) as f32 + 0.5);
        let d = centre.distance(c);
        assert!(n <= 1, "sample {centre} covered {n} times");
        if d < r - 0.01 {
            assert_eq!(n, 1, "sample {centre} inside the disc missed");
        } else if d > r + 0.01 {
            assert_eq!(n, 0, "sample {centre} outside the disc covered");
        }
    }
}

#[test]
fn hard_huge_overflowing_nan_and_infinite_coordinates() {
    let big = 1e30f32;
    let cases: Vec<Mesh> = vec![
        soup(&[[-1.0, -1.0, 0.0], [big, -1.0, 0.0], [0.0, 1.0, 0.0]]),
        soup(&[[-1.0, -1.0, 0.0], [3.4e38, 3.4e38, 0.0], [0.0, 1.0, 0.0]]),
        soup(&[[-1.0, -1.0, 0.0], [f32::INFINITY, 0.0, 0.0], [0.0, 1.0, 0.0]]),
        soup(&[[-1.0, -1.0, 0.0], [1.0, f32::NEG_INFINITY, 0.0], [0.0, 1.0, 0.0]]),
        soup(&[[f32::NAN, -1.0, 0.0], [1.0, -1.0, 0.0], [0.0, 1.0, 0.0]]),
        soup(&[[-1.0, -1.0, 0.0], [1.0, -1.0, f32::NAN], [0.0, 1.0, 0.0]]),
        soup(&[[1e-40, 1e-41, 0.0], [1.0, -1e-42, 0.0], [0.0, 1.0, 1e-39]]), // subnormals
    ];
    for m in cases {
        sane(m, [0.0; 3]);
    }
    let mut nan_normals = soup(&[[-1.0, -1.0, 0.0], [1.0, -1.0, 0.0], [0.0, 1.0, 0.0]]);
    nan_normals.set_normals(vec![Vec3::NAN, Vec3::INFINITY, Vec3::ZERO]);
    nan_normals.smooth = true;
    sane(nan_normals, [0.0; 3]);
    // 1e39 overflows f32 in an OBJ: refused with the line, not rendered.
    let obj = temp("hard", "overflow.obj", "v 0 0 0\nv 1e39 0 0\nv 0 1 0\nf 1 2 3\n");
    let out = run(&["render", "--mesh", obj.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("overflow.obj:2"));
}

/// A square in the plane z = 0 facing the camera, its half-size from 10
/// (inside the guard band, not clipped) to 10¹⁰ (clipped on four planes):
/// every size fills the whole view with the same picture, the highlight
/// included. Clipped in `f32`, 10¹⁰ lost half the view (the cuts landed at
/// the centre) and 10⁹ its highlight (its corners' world positions).
#[test]
fn hard_huge_triangles_are_cut_where_the_planes_are() {
    let frame = |half: &str| {
        let text = format!(
            "v {half} -{half} 0\nv {half} {half} 0\nv -{half} {half} 0\nv -{half} -{half} 0\nvn 0 0 1\n\
             f 1//1 2//1 3//1 4//1\n"
        );
        let obj = temp("hard", &format!("square-{half}.obj"), text);
        let out = run(&[
            "render",
            "--mesh",
            obj.to_str().unwrap(),
            "--size",
            "30x8",
            "--format",
            "json",
        ]);
        assert_eq!(out.status.code(), Some(0), "{half}");
        let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        (
            json["rows"].clone(),
            json["stats"]["clipped"].as_u64(),
            json["stats"]["samples_shaded"].as_u64(),
        )
    };
    let (rows, clipped, shaded) = frame("10");
    assert_eq!((clipped, shaded), (Some(0), Some(240)));
    assert!(rows.to_string().contains('*'), "the highlight: {rows}");
    for half in ["1e5", "1e7", "1e9", "1e10"] {
        let (r, c, n) = frame(half);
        assert_eq!((c, n), (Some(2), Some(240)), "{half}");
        assert_eq!(r, rows, "{half}");
    }
}

#[test]
fn hard_smooth_mesh_with_missing_or_zero_normals_draws_as_without_deferral() {
    // Marked smooth with fewer normals than vertices, or with some zero,
    // in the light and camera under which one-sample triangles are
    // deferred (parallel light, perspective eye): the immediate shader
    // lets the face normal stand in for a zero corner, which the deferred
    // resolve does not, so such meshes must not defer. Drawn, and the
    // same frame as with deferral off.
    let mut scene = scene_of(1);
    scene.light.kind = LightKind::Directional;
    let opts = RenderOptions {
        shading: Shading::Phong,
        ..RenderOptions::default()
    };
    let mut missing = builtin::sphere(64, 32).unwrap();
    missing.set_normals(missing.normals()[..10].to_vec());
    let mut zeros = builtin::sphere(64, 32).unwrap();
    zeros.set_normals(
        zeros
            .normals()
            .iter()
            .enumerate()
            .map(|(i, &n)| if i % 7 == 0 { Vec3::ZERO } else { n })
            .collect(),
    );
    for mesh in [missing, zeros] {
        assert!(!mesh.every_normal_nonzero());
        let frame = |r: Renderer| {
            let mut r = r;
            let info = r.render(&scene, std::slice::from_ref(&mesh), 0.0, &opts).unwrap();
            cellrast::fuzz::check_frame(&r);
            assert!(info.plan.per_sample_view_dir && !info.plan.per_sample_light_dir);
            (info.stats.samples_shaded, r.target().color.clone())
        };
        let deferring = frame(Renderer::new(40, 16, &opts).unwrap());
        let immediate = frame(Renderer::new(40, 16, &opts).unwrap().without_deferral());
        assert!(deferring.0 > 30, "{}", deferring.0);
        assert!(deferring == immediate, "the deferring frame differs");
    }
}

#[test]
fn hard_scale_zero_and_non_finite_rotation_draw_nothing_without_nan() {
    let scene = Scene {
        objects: vec![Object {
            scale: 0.0,
            spin: [0.0; 3],
            ..Object::default()
        }],
        ..Scene::default()
    };
    let meshes = scene.load_meshes().unwrap();
    let opts = RenderOptions::default();
    let mut r = Renderer::new(20, 8, &opts).unwrap();
    let info = r.render(&scene, &meshes, 0.0, &opts).unwrap();
    assert_eq!(info.stats.samples_shaded, 0);
    assert!(r.target().color.iter().all(|c| c.is_finite()));
    let nan_rot = RenderOptions {
        rotate: [f32::NAN, 0.0, 0.0],
        ..opts
    };
    let info = r.render(&scene_of(1), &meshes, 0.0, &nan_rot).unwrap();
    assert_eq!(info.stats.samples_shaded, 0);
}

fn scene_file(name: &str, text: &str) -> String {
    temp("hard", name, text).to_str().unwrap().to_string()
}

#[test]
fn hard_cameras_are_handled_or_refused_never_nan() {
    for (name, text, ok) in [
        (
            "eq.toml",
            "[camera]\nposition = [0.0, 0.0, 0.0]\ntarget = [0.0, 0.0, 0.0]\n",
            false,
        ),
        ("up.toml", "[camera]\nup = [0.0, 0.0, -1.0]\n", true),
        ("fov0.toml", "[camera]\nfov_y = 0.0\n", false),
        ("fov180.toml", "[camera]\nfov_y = 180.0\n", false),
        ("nearfar.toml", "[camera]\nnear = 10.0\nfar = 1.0\n", false),
        ("nearzero.toml", "[camera]\nnear = 0.0\n", false),
        (
            "ortho0.toml",
            "[camera]\nprojection = \"orthographic\"\nheight = 0.0\n",
            false,
        ),
    ] {
        let f = scene_file(name, text);
        let out = run(&["render", "--scene", &f, "--format", "json", "--size", "20x8"]);
        if ok {
            assert_eq!(out.status.code(), Some(0), "{name}");
            assert!(
                !String::from_utf8_lossy(&out.stdout).contains("null"),
                "{name}: no NaN in JSON"
            );
        } else {
            assert_eq!(out.status.code(), Some(2), "{name}");
            let err = String::from_utf8_lossy(&out.stderr);
            assert!(err.contains(name) && err.lines().count() == 1, "{name}: {err}");
        }
    }
    assert_eq!(run(&["render", "--view-dir", "0,0,0"]).status.code(), Some(2));
}

/// A view direction whose squared length overflows or underflows `f32` is
/// still a direction: the same frame as a plain one, not "the zero vector".
#[test]
fn hard_view_directions_of_huge_and_tiny_components() {
    let frame = |d: &str| stdout_ok(&["render", &format!("--view-dir={d}"), "--size", "40x12"]);
    for (odd, plain) in [
        ("1e20,0,-1e20", "1,0,-1"),
        ("3e38,3e38,3e38", "1,1,1"),
        ("1e-45,0,0", "1,0,0"),
        ("-2e-40,1e-41,0", "-20,1,0"),
    ] {
        assert_eq!(frame(odd), frame(plain), "{odd}");
    }
}

#[test]
fn hard_lights_on_and_behind_the_surface() {
    for (name, text) in [
        (
            "on.toml",
            "[light]\nposition = [0.0, 0.0, 1.0]\nattenuation = [0.0, 1.0, 0.0]\n",
        ),
        (
            "on-c0.toml",
            "[light]\nposition = [0.0, 0.0, 1.0]\nattenuation = [0.0, 0.0, 1.0]\n",
        ),
        (
            "behind.toml",
            "[light]\nkind = \"directional\"\ndirection = [0.0, 0.0, 1.0]\n",
        ),
        (
            "shiny0.toml",
            "[[object]]\nspin = [0.0, 0.0, 0.0]\n[object.material]\nshininess = 0.0\n",
        ),
        (
            "shiny-huge.toml",
            "[[object]]\nspin = [0.0, 0.0, 0.0]\n[object.material]\nshininess = 1e30\n",
        ),
        (
            "bright.toml",
            "[light]\ndiffuse = [5.0, 5.0, 5.0]\n[[object]]\n[object.material]\ncolor = [3.0, 2.0, 9.0]\ndiffuse = [4.0, 4.0, 4.0]\n",
        ),
    ] {
        let f = scene_file(name, text);
        let out = run(&["render", "--scene", &f, "--format", "json", "--size", "20x8"]);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
        let luma: Vec<f64> = v["luma"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(|r| r.as_array().unwrap().iter().map(|l| l.as_f64().unwrap()))
            .collect();
        assert!(luma.iter().all(|l| (0.0..=1.0).contains(l)), "{name}");
        if name == "behind.toml" {
            // Lit from behind: the front face has only its ambient term.
            let lit: Vec<f64> = luma.iter().copied().filter(|&l| l > 0.0).collect();
            let ambient = 0.15 * (0.2126 * 0.25 + 0.7152 * 0.5 + 0.0722 * 1.0);
            assert!(
                lit.iter().all(|&l| (l - ambient).abs() < 2e-3),
                "{lit:?} vs {ambient}"
            );
        }
    }
    let f = scene_file(
        "zero-dir.toml",
        "[light]\nkind = \"directional\"\ndirection = [0.0, 0.0, 0.0]\n",
    );
    assert_eq!(run(&["render", "--scene", &f]).status.code(), Some(2));
}

#[test]
fn hard_tiny_and_huge_grids() {
    for size in ["1x1", "2x1", "1x2", "3x1"] {
        for blit in ["ramp", "half", "braille", "overdraw"] {
            for shading in ["wireframe", "phong"] {
                let out = run(&[
                    "render",
                    "--size",
                    size,
                    "--blit",
                    blit,
                    "--shading",
                    shading,
                    "--aa",
                    "4",
                ]);
                assert_eq!(out.status.code(), Some(0), "{size} {blit} {shading}");
            }
        }
    }
    for (size, aa) in [("40000x40000", "1"), ("8000x8000", "4"), ("32768x1", "4")] {
        let (out, cpu) = run_cpu_timed(&["render", "--size", size, "--aa", aa, "--blit", "half"]);
        assert_eq!(out.status.code(), Some(2), "{size} aa {aa}");
        assert!(
            cpu.as_secs() < 5,
            "refused up front, not after allocating: {cpu:?} of CPU"
        );
    }
    for aa in ["0", "3", "8", "-1", "x"] {
        assert_eq!(run(&["render", "--aa", aa]).status.code(), Some(2), "--aa {aa}");
    }
}

#[test]
fn hard_malformed_scene_files() {
    for (name, text, line) in [
        ("syntax.toml", "[camera\nfov_y = 1\n", Some(1)),
        ("unknown.toml", "[camera]\nfov = 45.0\n", Some(2)),
        ("type.toml", "[light]\nkind = 3\n", Some(2)),
        ("short.toml", "[[object]]\nposition = [1.0]\n", Some(2)),
        (
            "long.toml",
            "[[object]]\nrotation = [1.0, 2.0, 3.0, 4.0]\n",
            Some(2),
        ),
        ("nan.toml", "[[object]]\nposition = [nan, 0.0, 0.0]\n", Some(2)),
        ("kind.toml", "[light]\nkind = \"spot\"\n", Some(2)),
        ("mesh.toml", "[[object]]\nmesh = \"torus:2x2\"\n", Some(2)),
        ("binary.toml", "\u{0}\u{1}\u{2}garbage", None),
        // The second object names an OBJ that is not there: its line.
        (
            "missing-obj.toml",
            "[[object]]\nmesh = \"cube\"\n[[object]]\nmesh = \"no-such-mesh.obj\"\n",
            Some(4),
        ),
    ] {
        rejected_with_its_place("--scene", name, text, line);
    }
    let out = run(&["render", "--scene", "/no/such.toml"]);
    assert_eq!(out.status.code(), Some(2));
    // A built-in's name misspelt is told apart from a missing file; and
    // --mesh replacing a scene's missing OBJ leaves nothing to refuse.
    let f = scene_file("caps.toml", "[[object]]\nmesh = \"CUBE\"\n");
    let err = String::from_utf8_lossy(&run(&["render", "--scene", &f]).stderr).into_owned();
    assert!(
        err.contains("caps.toml:2: object[0].mesh: no such file CUBE, and not a built-in mesh"),
        "{err}"
    );
    let f = scene_file("replaced.toml", "[[object]]\nmesh = \"gone.obj\"\n");
    let out = run(&["render", "--scene", &f, "--mesh", "cube", "--size", "8x4"]);
    assert_eq!(
        out.status.code(),
        Some(0),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
}

/// `render FLAG FILE` with `text` in a file called `name` exits 2 with a
/// one-line message naming the file, and the line when `line` is given.
fn rejected_with_its_place(flag: &str, name: &str, text: &str, line: Option<u32>) {
    let f = scene_file(name, text);
    let out = run(&["render", flag, &f]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{name}: {err}");
    assert_eq!(err.lines().count(), 1, "{name}: one line: {err}");
    match line {
        Some(l) => assert!(err.contains(&format!("{name}:{l}")), "{name}: {err}"),
        None => assert!(err.contains(name), "{name}: {err}"),
    }
}

#[test]
fn hard_malformed_obj_files() {
    let long = format!("v 0 0 0\nv 1 0 0\nv 0 1 0\n# {}\nf 1 2 9\n", "x".repeat(1 << 20));
    for (name, text, line) in [
        ("range.obj", "v 0 0 0\nv 1 0 0\nf 1 2 3\n".to_string(), Some(3)),
        (
            "zero.obj",
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 0 1 2\n".to_string(),
            Some(4),
        ),
        ("two.obj", "v 0 0 0\nv 1 0 0\nf 1 2\n".to_string(), Some(3)),
        ("word.obj", "v 0 zero 0\n".to_string(), Some(1)),
        ("empty.obj", String::new(), None),
        ("long.obj", long, Some(5)),
        ("neg.obj", "v 0 0 0\nf -1 -2 -3\n".to_string(), Some(2)),
    ] {
        rejected_with_its_place("--mesh", name, &text, line);
    }
    let bin = temp(
        "hard",
        "garbage.obj",
        [0xffu8, 0xfe, 0x00, 0x9c, b'\n', b'f', 0x80],
    );
    let out = run(&["render", "--mesh", bin.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("garbage.obj:1"));
}

#[test]
fn hard_out_of_range_flags() {
    for args in [
        &["render", "--size", "0x0"][..],
        &["render", "--aa", "0"],
        &["render", "--cell-aspect", "0"],
        &["render", "--cell-aspect", "nan"],
        &["render", "--ramp", ""],
        &["render", "--frames", "0"],
        &["render", "--rotate", "nan,0,0"],
        &["render", "--rotate", "1e39,0,0"],
        &["render", "--fps", "0"],
        &["render", "--fps", "-3"],
        &["render", "--terms", "ambient,glow"],
        &["render", "--mesh", ""],
        &["bench", "--frames", "0"],
        &["demo", "fill-rules", "--size", "0x3"],
    ] {
        let out = run(args);
        assert_eq!(
            out.status.code(),
            Some(2),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
    // Each refusal says what is wrong with the value given.
    for (args, says) in [
        (
            &["render", "--fps", "-1"][..],
            "must be a finite number of at least 0.001, got -1",
        ),
        (&["render", "--fps", "1e-45"], "at least 0.001"),
        (&["render", "--fps", "inf"], "got inf"),
        (&["render", "--size", "99999999999x1"], "too large"),
        (
            &["render", "--mesh", "CUBE"],
            "not a built-in mesh (cube, sphere[:SxT], torus[:MxN])",
        ),
        (&["render", "--ramp", "日本"], "does not take exactly one cell"),
        (&["bench", "--quick", "--frames", "3"], "cannot be used with"),
    ] {
        let out = run(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
    }
}

/// Floats a fuzzer would pick: ordinary, NaN, ±inf, subnormal, ±f32::MAX,
/// a hair off a sample centre.
fn adversarial() -> impl Strategy<Value = f32> {
    prop_oneof![
        4 => -3.0f32..3.0,
        1 => Just(f32::NAN),
        1 => Just(f32::INFINITY),
        1 => Just(f32::NEG_INFINITY),
        1 => Just(1e-40f32),
        1 => Just(f32::MAX),
        1 => Just(f32::MIN),
        1 => (-20i32..20).prop_map(|k| k as f32 * 0.05 + f32::EPSILON),
    ]
}

/// A closed convex mesh with its winding reversed: its back faces.
fn flipped(m: &Mesh) -> Mesh {
    m.with_triangles(m.triangles().iter().map(|&[a, b, c]| [a, c, b]).collect())
}

proptest! {
    #![proptest_config(cases(48))]

    #[test]
    fn adversarial_triangle_soups_never_panic_or_go_nan(
        pts in proptest::collection::vec([adversarial(), adversarial(), adversarial()], 3..24),
    ) {
        let n = pts.len() / 3 * 3;
        sane(soup(&pts[..n]), [10.0, 20.0, 0.0]);
    }

    #[test]
    fn closed_convex_meshes_cover_each_sample_once_front_or_back(
        rx in -180.0f32..180.0, ry in -180.0f32..180.0, rz in -180.0f32..180.0,
        which in 0usize..3, blit in prop::sample::select(vec![Blit::Ramp, Blit::Half]),
        x in -1.5f32..1.5, y in -1.0f32..1.0, z in -3.0f32..2.0,
    ) {
        let mesh = [builtin::cube(), builtin::sphere(12, 6).unwrap(), builtin::sphere(7, 3).unwrap()][which].clone();
        let mut scene = scene_of(1);
        scene.objects[0].position = [x, y, z];
        let opts = RenderOptions { blit, rotate: [rx, ry, rz], ..RenderOptions::default() };
        let (front, back) = front_and_back(&mesh, &scene, &opts);
        // Once per sample, except beside a front face seen so nearly
        // edge-on that snapping can fold it over a neighbour
        // (`an_edge_on_quad_folds_front_and_back_alike`).
        let boxes = slivers(&mesh, &scene, &opts);
        prop_assert!(twice_only_in(&front, &boxes), "a front sample covered twice");
        let boxes = slivers(&flipped(&mesh), &scene, &opts);
        prop_assert!(twice_only_in(&back, &boxes), "a back sample covered twice");
        prop_assert_eq!(front, back, "front and back faces cover the same silhouette");
    }

    #[test]
    fn fuzz_entry_points_survive_random_bytes(data in proptest::collection::vec(any::<u8>(), 0..600)) {
        cellrast::fuzz::obj(&data);
        cellrast::fuzz::scene(&data);
        cellrast::fuzz::pipeline(&data);
    }

    #[test]
    fn fuzz_obj_survives_obj_like_text(lines in proptest::collection::vec(
        prop_oneof![
            Just("v 0 0 0".to_string()), Just("v 1 0 0".to_string()), Just("v 0 1 1".to_string()),
            Just("vn 0 0 1".to_string()), Just("vn 0 0 0".to_string()), Just("f 1 2 3".to_string()),
            Just("f -1 -2 -3".to_string()), Just("f 1//1 2//2 3//1 1//2".to_string()), Just("f 1/1/1".to_string()),
            (0i64..20, -20i64..20, 0i64..99999).prop_map(|(a, b, c)| format!("f {a} {b} {c}")),
            "[ -~]{0,20}".prop_map(|s| s),
        ], 0..30)) {
        cellrast::fuzz::obj(lines.join("\n").as_bytes());
    }
}

/// The sample boxes (one sample of margin) of `mesh`'s front faces as
/// projected for `opts` on a 30×12-cell renderer, in `f32` like the
/// pipeline, whose area is within what snapping can change it by (its
/// longest edge × 1/128 sample): the slivers snapping can fold over a
/// neighbour.
fn slivers(mesh: &Mesh, scene: &Scene, opts: &RenderOptions) -> Vec<(Vec2, Vec2)> {
    let r = Renderer::new(30, 12, opts).unwrap();
    let (w, h) = (r.target().width() as f32, r.target().height() as f32);
    let vp = r.view(scene, opts).unwrap().view_proj
        * cellrast::pipeline::model_matrix(&scene.objects[0], 0.0, opts.rotate);
    let screen = |i: u32| {
        let c = vp * mesh.positions()[i as usize].extend(1.0);
        Vec2::new((c.x / c.w + 1.0) * 0.5 * w, (1.0 - c.y / c.w) * 0.5 * h)
    };
    mesh.triangles()
        .iter()
        .map(|t| t.map(screen))
        // Front faces are negative in this y-down frame; thin where the
        // area is within what snapping (1/256 sample) moves it by.
        .filter(|[a, b, c]| {
            let longest = (*b - *a).length().max((*c - *b).length()).max((*a - *c).length());
            (-longest / 64.0..0.0).contains(&(*b - *a).perp_dot(*c - *a))
        })
        .map(|[a, b, c]| (a.min(b).min(c) - Vec2::ONE, a.max(b).max(c) + Vec2::ONE))
        .collect()
}

/// Whether every sample of the 30×24 target counted more than once lies
/// in one of the boxes.
fn twice_only_in(frags: &[u32], boxes: &[(Vec2, Vec2)]) -> bool {
    frags.iter().enumerate().filter(|(_, n)| **n > 1).all(|(i, _)| {
        let p = Vec2::new((i % 30) as f32 + 0.5, (i / 30) as f32 + 0.5);
        boxes
            .iter()
            .any(|(lo, hi)| p.cmpge(*lo).all() && p.cmple(*hi).all())
    })
}

/// One object at `position`, turned by `rotate`, half blocks: the
/// property test's view.
fn view_of(position: [f32; 3], rotate: [f32; 3]) -> (Scene, RenderOptions) {
    let mut scene = scene_of(1);
    scene.objects[0].position = position;
    let opts = RenderOptions {
        blit: Blit::Half,
        rotate,
        ..RenderOptions::default()
    };
    (scene, opts)
}

/// Fragments per sample of `mesh` and of its back faces (the winding
/// reversed) on a 30×12-cell renderer.
fn front_and_back(mesh: &Mesh, scene: &Scene, opts: &RenderOptions) -> (Vec<u32>, Vec<u32>) {
    let frags = |m: Mesh| {
        let mut r = Renderer::new(30, 12, opts).unwrap();
        r.render(scene, &[m], 0.0, opts).unwrap();
        r.target().frags.clone()
    };
    (frags(mesh.clone()), frags(flipped(mesh)))
}

/// A quad seen exactly edge-on at the silhouette folds once its corners
/// are snapped: its two halves are slivers of 0.002 samples² along one
/// line, and a front face beyond them covers a sample they cover too.
/// Watertightness is not at stake: the back faces fold the same way, so
/// front and back coverage stay equal sample for sample (found by the long
/// run of the property test below, which therefore checks "once" only
/// where no triangle is that thin).
#[test]
fn an_edge_on_quad_folds_front_and_back_alike() {
    let mesh = builtin::sphere(12, 6).unwrap();
    let position = [-0.3937953, -0.041551188, -1.0095272];
    let (scene, opts) = view_of(position, [-113.165245, 170.45882, -37.02193]);
    let (front, back) = front_and_back(&mesh, &scene, &opts);
    let twice: Vec<usize> = (0..front.len()).filter(|&i| front[i] > 1).collect();
    assert_eq!(twice, [280], "the fold covers one sample twice");
    assert_eq!(front, back);
    let boxes = slivers(&mesh, &scene, &opts);
    assert!(!boxes.is_empty() && twice_only_in(&front, &boxes));
    assert!(!twice_only_in(&front, &[]));
}

/// The UV sphere's seam: its duplicated vertices are the same points as
/// the ones they duplicate, so the two triangles either side share their
/// edge exactly. (Computed from the angle 2π, they were 1.7e-7 off, and
/// this view counted the sample on that edge twice: found by the long run
/// of the property test above.)
#[test]
fn the_seam_of_a_sphere_is_watertight() {
    let mesh = builtin::sphere(7, 3).unwrap();
    let position = [0.9808563, -0.005292448, -1.9278647];
    let (scene, opts) = view_of(position, [147.54437, -65.40628, 154.48096]);
    let (front, back) = front_and_back(&mesh, &scene, &opts);
    let covered = front.iter().filter(|&&n| n == 1).count();
    assert!(front.iter().all(|&n| n <= 1) && covered > 20, "{covered}");
    assert_eq!(front, back);
}

/// A scene's objects together are capped as one mesh is: at most
/// 2^23 triangles and 2^16 objects, refused before any mesh is built
/// (exit 2, quickly, at the line of the object that crosses the cap).
/// Unchecked, 40 of the largest spheres asked for ~23 GB and aborted.
#[test]
fn hard_scenes_too_large_for_memory_are_refused_before_building() {
    let refused = |name: &str, text: &str, at: &str, part: &str| {
        let f = scene_file(name, text);
        let (out, cpu) = run_cpu_timed(&["render", "--scene", &f, "--size", "8x4"]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{name}: {err}");
        assert!(
            cpu.as_secs() < 20,
            "{name}: refused up front, not after {cpu:?} of CPU"
        );
        assert!(
            err.contains(&format!("{name}:{at}")) && err.contains(part),
            "{name}: {err}"
        );
    };
    // Each sphere is within the cap of one mesh (8,386,816); the second
    // crosses the scene's.
    let spheres = "[[object]]\nmesh = \"sphere:2896x1449\"\n".repeat(40);
    refused("spheres.toml", &spheres, "4", "object[1].mesh: with this object");
    let bare = "[[object]]\n".repeat(cellrast::scene::MAX_OBJECTS + 1);
    let line = cellrast::scene::MAX_OBJECTS + 1;
    refused("bare.toml", &bare, &line.to_string(), "at most 65536 objects");
    // An OBJ file first gets what the built-ins after it leave, and the
    // one that takes one triangle more is refused at its object's line,
    // without building the sphere.
    let sphere = cellrast::scene::MeshSpec::parse("sphere:2896x1448").unwrap();
    let left = cellrast::scene::MAX_SCENE_TRIANGLES - 12 - sphere.triangles().unwrap() as usize;
    let mut fan = String::from("v 0 0 0\n");
    for k in 0..=left + 1 {
        let a = k as f32 / (left + 1) as f32 * 3.0;
        fan += &format!("v {} {} 0\n", a.cos(), a.sin());
    }
    (0..=left).for_each(|k| fan += &format!("f 1 {} {}\n", k + 2, k + 3));
    temp("hard", "fan.obj", fan);
    refused(
        "budget.toml",
        "[[object]]\nmesh = \"cube\"\n[[object]]\nmesh = \"fan.obj\"\n[[object]]\nmesh = \"sphere:2896x1448\"\n",
        "4",
        &format!(
            "object[1].mesh: the scene's meshes would have more than {}",
            cellrast::scene::MAX_SCENE_TRIANGLES
        ),
    );
    // At the caps exactly, nothing is refused.
    let dir = crate::common::temp_dir("hard");
    let most = "[[object]]\n".repeat(cellrast::scene::MAX_OBJECTS);
    assert!(cellrast::scene::load::parse(&most, &dir.join("most.toml")).is_ok());
}

/// The `rows` of a render of scene `text` (exit 0 required).
fn rows_of(name: &str, text: &str, extra: &[&str]) -> Vec<String> {
    let f = scene_file(name, text);
    let mut args = vec!["render", "--scene", &f, "--format", "json", "--size", "24x10"];
    args.extend_from_slice(extra);
    let out = run(&args);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(0), "{name}: {err}");
    let v: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    v["rows"]
        .as_array()
        .unwrap()
        .iter()
        .map(|r| r.as_str().unwrap().to_string())
        .collect()
}

/// A directional light of huge or tiny components lights as the same
/// direction of ordinary size does: reduced to its largest component
/// when the scene loads. Unreduced, its squared length overflowed (or
/// underflowed) to a zero `L`, and the frame was ambient only.
#[test]
fn hard_light_vectors_of_huge_and_tiny_components() {
    let lit = |d: &str| {
        let text =
            format!("[light]\nkind = \"directional\"\ndirection = {d}\n[[object]]\nspin = [0.0, 0.0, 0.0]\n");
        rows_of("dir.toml", &text, &["--rotate", "20,30,0", "--shading", "flat"])
    };
    let want = lit("[-1.0, -1.0, -1.0]");
    let ambient = rows_of(
        "amb.toml",
        "[light]\nkind = \"directional\"\ndirection = [-1.0, -1.0, -1.0]\n[[object]]\nspin = [0.0, 0.0, 0.0]\n",
        &["--rotate", "20,30,0", "--shading", "flat", "--terms", "ambient"],
    );
    assert_ne!(want, ambient);
    for d in [
        "[-1e20, -1e20, -1e20]",
        "[-1e-25, -1e-25, -1e-25]",
        "[-3e38, -3e38, -3e38]",
        "[-1e-45, -1e-45, -1e-45]",
    ] {
        assert_eq!(lit(d), want, "{d}");
    }
    // A point light so far that squared distances overflow f32 is
    // refused at its line, pointing to the directional light it acts as;
    // within the bound it lights the cube.
    let f = scene_file("far.toml", "[light]\nposition = [4e19, 5e19, 6e19]\n");
    let out = run(&["render", "--scene", &f]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("far.toml:2: light.position must be within ±1e18")
            && err.contains("direction = [-4e19, -5e19, -6e19]"),
        "{err}"
    );
    // The suggestion is TOML to paste: a zero coordinate is `0.0`, not `-0e0`.
    let f = scene_file("axis.toml", "[light]\nposition = [1e19, 0.0, 0.0]\n");
    let err = String::from_utf8_lossy(&run(&["render", "--scene", &f]).stderr).into_owned();
    assert!(err.contains("direction = [-1e19, 0.0, 0.0]"), "{err}");
    let near = rows_of(
        "near.toml",
        "[light]\nposition = [4e17, 5e17, 6e17]\n[[object]]\nspin = [0.0, 0.0, 0.0]\n",
        &["--rotate", "20,30,0", "--shading", "flat"],
    );
    assert_ne!(near, ambient);
}

/// A scene's OBJ that cannot be loaded — a directory, a path through a
/// file (or, not as root, an unreadable file), a missing one, one with a
/// bad line, a name with control characters — is refused as the scene's
/// error at that object's line, with the absolute path tried, on one
/// line of text with nothing unescaped. Before, a directory or an
/// unreadable file named only itself, and a NUL reached stderr raw.
#[test]
fn hard_scene_mesh_errors_name_the_scene_line_and_the_path_tried() {
    let dir = crate::common::temp_dir("hard");
    let abs = std::path::absolute(&dir).unwrap();
    temp("hard", "one-bad-line.obj", "v 0 0 0\nf 1 2 3\n");
    let dir_s = abs.display().to_string();
    for (name, mesh, part) in [
        (
            "m-dir.toml",
            dir_s.clone(),
            format!("{dir_s}: cannot read OBJ file: it is a directory"),
        ),
        (
            "m-notdir.toml",
            "one-bad-line.obj/x.obj".into(),
            format!("{dir_s}/one-bad-line.obj/x.obj: cannot read OBJ file"),
        ),
        (
            "m-gone.toml",
            "gone.obj".into(),
            format!("no such file {dir_s}/gone.obj"),
        ),
        (
            "m-line.toml",
            "one-bad-line.obj".into(),
            format!("{dir_s}/one-bad-line.obj:2: face index 2 is out of range"),
        ),
        (
            "m-nul.toml",
            "a\\u0000b\\u001b[2J.obj".into(),
            format!("{dir_s}/a\\0b\\u{{1b}}[2J.obj: cannot read OBJ file"),
        ),
    ] {
        let f = scene_file(
            name,
            &format!("[camera]\nfov_y = 40.0\n\n[[object]]\nmesh = \"{mesh}\"\n"),
        );
        let out = run(&["render", "--scene", &f, "--size", "8x4"]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{name}: {err}");
        assert!(
            err.contains(&format!("{name}:5: object[0].mesh: {part}")),
            "{name}: {err}"
        );
        assert_eq!(err.lines().count(), 1, "{name}: {err}");
        assert!(!err.trim_end().chars().any(char::is_control), "{name}: {err:?}");
    }
    // A scene from a pipe, which cannot be read a second time, gets its
    // line too.
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_cellrast"))
        .args(["render", "--scene", "/dev/stdin", "--size", "8x4"])
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::null())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    let mut stdin = child.stdin.take().unwrap();
    std::io::Write::write_all(&mut stdin, b"\n\n[[object]]\nmesh = \"gone.obj\"\n").unwrap();
    drop(stdin);
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("/dev/stdin:4: object[0].mesh: no such file"),
        "{err}"
    );
    // Not as root, an unreadable file too.
    let unread = temp("hard", "unread.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    use std::os::unix::fs::PermissionsExt;
    std::fs::set_permissions(&unread, std::fs::Permissions::from_mode(0o000)).unwrap();
    if std::fs::read(&unread).is_err() {
        let f = scene_file("m-unread.toml", "[[object]]\nmesh = \"unread.obj\"\n");
        let err = String::from_utf8_lossy(&run(&["render", "--scene", &f]).stderr).into_owned();
        assert!(
            err.contains(&format!(
                "m-unread.toml:2: object[0].mesh: {dir_s}/unread.obj: cannot read"
            )),
            "{err}"
        );
    }
    // A --mesh path still names itself as given.
    let out = run(&["render", "--mesh", dir.join("one-bad-line.obj").to_str().unwrap()]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.starts_with(&format!(
            "cellrast: {}:2: face index",
            dir.join("one-bad-line.obj").display()
        )),
        "{err}"
    );
}

/// `direction` on a point light and `position` on a directional one are
/// refused at their line: each was silently ignored.
#[test]
fn hard_light_keys_of_the_other_kind() {
    for (name, text, line, part) in [
        (
            "l-dir.toml",
            "[light]\nposition = [1.0, 2.0, 3.0]\ndirection = [0.0, 0.0, -1.0]\n",
            3,
            "light.direction does not apply to a point light",
        ),
        (
            "l-pos.toml",
            "[light]\nkind = \"directional\"\ndirection = [0.0, 0.0, -1.0]\nposition = [1.0, 2.0, 3.0]\n",
            4,
            "light.position does not apply to a directional light",
        ),
    ] {
        let f = scene_file(name, text);
        let out = run(&["render", "--scene", &f]);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{name}: {err}");
        assert!(err.contains(&format!("{name}:{line}: {part}")), "{name}: {err}");
    }
}
