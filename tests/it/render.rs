//! 3D frames as a user renders them: culling, clipping, aspect, formats.

use crate::common::{golden, run, stdout_ok};

fn json_frames(args: &[&str]) -> Vec<serde_json::Value> {
    let mut a = vec!["render", "--format", "json"];
    a.extend_from_slice(args);
    stdout_ok(&a)
        .lines()
        .map(|l| serde_json::from_str(l).expect("one JSON object per line"))
        .collect()
}

fn stat(f: &serde_json::Value, k: &str) -> u64 {
    f["stats"][k]
        .as_u64()
        .unwrap_or_else(|| panic!("stats.{k} in {}", f["stats"]))
}

fn temp(name: &str, contents: &str) -> std::path::PathBuf {
    crate::common::temp("it", name, contents)
}

#[test]
fn cube_frames_at_fixed_rotations() {
    golden("cube-0-0-0-40x16.txt", &stdout_ok(&["render", "--size", "40x16"]));
    golden(
        "cube-25-35-0-40x16.txt",
        &stdout_ok(&["render", "--size", "40x16", "--rotate", "25,35,0"]),
    );
    golden(
        "cube-show-culled-40x16.txt",
        &stdout_ok(&[
            "render",
            "--size",
            "40x16",
            "--rotate",
            "-20,40,10",
            "--show-culled",
        ]),
    );
    golden(
        "sphere-40x16.txt",
        &stdout_ok(&["render", "--size", "40x16", "--mesh", "sphere:16x8"]),
    );
}

#[test]
fn the_3d_demos() {
    for d in ["cube-wireframe", "cube-visibility", "cube-culled"] {
        golden(
            &format!("{d}-60x20.txt"),
            &stdout_ok(&["demo", d, "--size", "60x20"]),
        );
    }
}

#[test]
fn the_reports_view_sees_six_of_twelve_triangles() {
    let f = &json_frames(&["--view-dir", "0.5,-0.5,-1"])[0];
    assert_eq!(stat(f, "triangles"), 12);
    assert_eq!(stat(f, "culled"), 6);
    assert_eq!(stat(f, "drawn"), 6);
    let out = stdout_ok(&["demo", "cube-visibility", "--size", "80x24"]);
    // The picture is the 60 columns left of the legend.
    let picture: String = out.lines().flat_map(|l| l.chars().take(60)).collect();
    assert_eq!(picture.matches('o').count(), 6, "{out}");
    assert_eq!(picture.matches('x').count(), 6, "{out}");
    assert!(out.contains("visible   6") && out.contains("culled    6"));
}

#[test]
fn edge_on_faces_are_culled() {
    // Looking straight down −z orthographically: four side faces edge-on.
    let f = &json_frames(&["--view-dir", "0,0,-1"])[0];
    assert_eq!(stat(f, "drawn"), 2);
    assert_eq!(stat(f, "culled"), 10);
}

#[test]
fn culling_uses_the_eye_not_a_constant_view_vector() {
    // A cube off to the right of a wide camera: its −x face is edge-on to
    // the viewing direction (a constant view vector culls it) but faces
    // the eye, which sees it.
    let scene = temp(
        "side.toml",
        "[camera]\nposition = [0.0, 0.0, 0.0]\ntarget = [0.0, 0.0, -1.0]\nfov_y = 120.0\n\
         [[object]]\nposition = [4.0, 0.0, -4.0]\nspin = [0.0, 0.0, 0.0]\n",
    );
    let f = &json_frames(&["--scene", scene.to_str().unwrap()])[0];
    assert_eq!(stat(f, "drawn"), 4, "front and left faces");
}

#[test]
fn a_cube_face_seen_head_on_is_twice_as_many_cells_wide_as_tall() {
    let out = stdout_ok(&["render", "--size", "120x40"]);
    let rows: Vec<&str> = out.lines().filter(|l| l.trim() != "").collect();
    let widths: Vec<usize> = rows.iter().map(|l| l.trim().chars().count()).collect();
    let (w, h) = (widths[widths.len() / 2] as f32, rows.len() as f32);
    assert!((w / h - 2.0).abs() < 0.15, "{w} cells wide, {h} tall");
}

#[test]
fn frames_are_reproducible_and_turn() {
    let a = stdout_ok(&["render", "--size", "30x10", "--frames", "3", "--fps", "4"]);
    let b = stdout_ok(&["render", "--size", "30x10", "--frames", "3", "--fps", "4"]);
    assert_eq!(a, b);
    let frames: Vec<&str> = a.split("\u{c}\n").collect();
    assert_eq!(frames.len(), 3);
    assert!(frames.iter().all(|f| f.lines().count() == 10));
    assert_ne!(frames[0], frames[1]);
    assert_ne!(frames[1], frames[2]);
}

#[test]
fn json_frames_have_the_documented_shape() {
    let fs = json_frames(&["--size", "12x5", "--frames", "2"]);
    assert_eq!(fs.len(), 2);
    for (i, f) in fs.iter().enumerate() {
        assert_eq!(f["frame"], i as u64);
        assert_eq!((f["width"].as_u64(), f["height"].as_u64()), (Some(12), Some(5)));
        let rows = f["rows"].as_array().unwrap();
        assert_eq!(rows.len(), 5);
        assert!(rows.iter().all(|r| r.as_str().unwrap().chars().count() == 12));
        let rgb = f["rgb"].as_array().unwrap();
        assert!(rgb.len() == 5 && rgb.iter().all(|r| r.as_array().unwrap().len() == 12));
        assert!(rgb[2][6].as_array().unwrap().len() == 3);
        let luma = f["luma"].as_array().unwrap();
        assert!(
            luma.iter()
                .flat_map(|r| r.as_array().unwrap())
                .all(|l| (0.0..=1.0).contains(&l.as_f64().unwrap()))
        );
        for k in ["triangles", "culled", "clipped", "drawn", "samples_shaded"] {
            stat(f, k);
        }
        for k in ["depth_test", "specular", "diffuse", "attenuation", "near_clip"] {
            assert!(f["plan"][k].is_boolean(), "plan.{k}");
        }
    }
}

/// The glyph of every covered cell is the ramp's `floor(luma · n)` for the
/// `luma` the frame writes (DESIGN §6: "the value the glyph was chosen
/// from"). A luma of 0.33334 is written as 0.3333, so its glyph is `-`;
/// chosen from the unrounded value it was `=`.
#[test]
fn json_luma_is_the_value_the_glyph_was_chosen_from() {
    // Every covered cell's glyph, found again as a script would: floor of
    // the frame's luma times the ramp's length, in doubles.
    let check = |frames: &[serde_json::Value], ramp: &[char]| -> usize {
        let n = ramp.len();
        let mut covered = 0;
        for f in frames {
            let rows = f["rows"].as_array().unwrap();
            for (row, lumas) in rows.iter().zip(f["luma"].as_array().unwrap()) {
                for (ch, l) in row.as_str().unwrap().chars().zip(lumas.as_array().unwrap()) {
                    if ch == ' ' {
                        continue;
                    }
                    covered += 1;
                    let l = l.as_f64().unwrap();
                    let want = ramp[((l * n as f64).floor() as usize).min(n - 1)];
                    assert_eq!(ch, want, "luma {l} in frame {}", f["frame"]);
                }
            }
        }
        covered
    };
    let nine: Vec<char> = ".:-=+*#%@".chars().collect();
    let grey = |k: f32| {
        temp(
            &format!("grey{k}.toml"),
            &format!(
                "[[object]]\nspin = [0.0, 0.0, 0.0]\n[object.material]\ncolor = [1.0, 1.0, 1.0]\n\
                 ambient = [{k}, {k}, {k}]\ndiffuse = [0.0, 0.0, 0.0]\nspecular = [0.0, 0.0, 0.0]\n"
            ),
        )
    };
    let third = grey(0.33334);
    let f = json_frames(&["--scene", third.to_str().unwrap(), "--size", "16x6"]);
    assert!(check(&f, &nine) > 0);
    assert!(f[0]["rows"][3].as_str().unwrap().contains('-'));
    // 0.58 · 50 is 28.999999999999996 in doubles: glyph 28, not 29.
    let fifty: String = ('A'..='Z').chain('a'..='x').collect();
    let odd = grey(0.58);
    let f = json_frames(&[
        "--scene",
        odd.to_str().unwrap(),
        "--size",
        "16x6",
        "--ramp",
        &fifty,
    ]);
    assert!(check(&f, &fifty.chars().collect::<Vec<_>>()) > 0);
    assert!(f[0]["rows"][3].as_str().unwrap().contains('c'));
    let spheres = json_frames(&[
        "--mesh", "sphere", "--size", "60x20", "--frames", "24", "--rotate", "10,0,0",
    ]);
    assert!(check(&spheres, &nine) > 24 * 100);
}

/// A fan of eight triangles facing the camera at the origin (looking −z),
/// with one rim vertex moved to `rim0`.
fn fan_obj(rim0: [f32; 3]) -> String {
    let mut s = String::from("v 0.13 0.07 -4\n");
    for k in 0..8 {
        let a = std::f32::consts::TAU * (k as f32 + 0.3) / 8.0;
        let p = if k == 0 {
            rim0
        } else {
            [3.0 * a.cos(), 2.0 * a.sin(), -4.0]
        };
        s.push_str(&format!("v {} {} {}\n", p[0], p[1], p[2]));
    }
    for k in 0..8 {
        s.push_str(&format!("f 1 {} {}\n", k + 2, (k + 1) % 8 + 2));
    }
    s
}

fn fan_overdraw(rim0: [f32; 3]) -> (String, serde_json::Value) {
    let obj = temp(
        &format!("fan-{}-{}-{}.obj", rim0[0], rim0[1], rim0[2]),
        &fan_obj(rim0),
    );
    let scene = temp(
        "fan.toml",
        "[camera]\nposition = [0.0, 0.0, 0.0]\ntarget = [0.0, 0.0, -1.0]\nfov_y = 90.0\n",
    );
    let args = [
        "render",
        "--scene",
        scene.to_str().unwrap(),
        "--mesh",
        obj.to_str().unwrap(),
        "--blit",
        "overdraw",
        "--size",
        "60x24",
    ];
    let text = stdout_ok(&args);
    let mut j = args.to_vec();
    j.extend(["--format", "json"]);
    let json: serde_json::Value = serde_json::from_str(stdout_ok(&j).lines().next().unwrap()).unwrap();
    (text, json)
}

#[test]
fn clipped_fans_stay_watertight() {
    // Plain, one rim vertex behind the eye, one far off-screen.
    for rim0 in [[3.0, 0.9, -4.0], [2.0, 0.5, 3.0], [3e5, 1e5, -4.0]] {
        let (text, json) = fan_overdraw(rim0);
        assert!(
            text.chars().all(|c| matches!(c, ' ' | '1' | '\n')),
            "rim {rim0:?}:\n{text}"
        );
        assert!(
            text.matches('1').count() > 200,
            "the fan covers the view:\n{text}"
        );
        if rim0[2] > 0.0 || rim0[0] > 1e3 {
            assert!(
                stat(&json, "clipped") >= 2,
                "rim {rim0:?} clips: {}",
                json["stats"]
            );
            assert_eq!(json["plan"]["near_clip"], true);
        }
    }
}

#[test]
fn the_camera_inside_the_cube_and_geometry_behind_it_render() {
    let inside = temp(
        "inside.toml",
        "[camera]\nposition = [0.2, 0.1, 0.3]\ntarget = [0.0, 0.0, -1.0]\n",
    );
    let f = &json_frames(&["--scene", inside.to_str().unwrap(), "--size", "20x8"])[0];
    // From inside, every face's outside is turned away: all culled.
    assert_eq!(stat(f, "culled"), 12);
    let behind = temp(
        "behind.toml",
        "[camera]\nposition = [0.0, 0.0, -6.0]\ntarget = [0.0, 0.0, -12.0]\n",
    );
    let f = &json_frames(&["--scene", behind.to_str().unwrap(), "--size", "20x8"])[0];
    assert_eq!(stat(f, "samples_shaded"), 0);
    let straddle = temp(
        "straddle.toml",
        "[camera]\nposition = [0.0, 0.0, 2.0]\nnear = 0.5\n",
    );
    let f = &json_frames(&[
        "--scene",
        straddle.to_str().unwrap(),
        "--size",
        "20x8",
        "--rotate",
        "30,30,0",
    ])[0];
    assert!(stat(f, "clipped") > 0);
    assert!(stat(f, "samples_shaded") > 0);
}

#[test]
fn scene_and_obj_errors_name_the_file_and_line() {
    let bad = temp("bad.toml", "[camera]\nfov_y = 45.0\nzoom = 2\n");
    let out = run(&["render", "--scene", bad.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("bad.toml:3"), "{err}");
    assert!(err.contains("zoom"), "{err}");

    let obj = temp("bad.obj", "v 0 0 0\nv 1 0 0\nv 0 one 0\nf 1 2 3\n");
    let out = run(&["render", "--mesh", obj.to_str().unwrap()]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("bad.obj:3"), "{err}");

    let out = run(&["render", "--scene", "/no/such/scene.toml"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("/no/such/scene.toml"));

    for mesh in ["sphere:2x2", "torus:axb", "sphere:99999x99999"] {
        let out = run(&["render", "--mesh", mesh]);
        assert_eq!(out.status.code(), Some(2), "--mesh {mesh}");
    }
    for (flag, v) in [
        ("--view-dir", "0,0,0"),
        ("--frames", "0"),
        ("--aa", "3"),
        ("--ramp", ""),
    ] {
        let out = run(&["render", flag, v]);
        assert_eq!(
            out.status.code(),
            Some(2),
            "{flag} {v}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
    }
}

#[test]
fn an_obj_relative_to_its_scene_file_is_found() {
    let dir = crate::common::temp_dir("rel");
    std::fs::create_dir_all(dir.join("models")).unwrap();
    std::fs::write(
        dir.join("models/tri.obj"),
        "v -1 -1 0\nv 1 -1 0\nv 0 1 0\nf 1 2 3\n",
    )
    .unwrap();
    std::fs::write(
        dir.join("s.toml"),
        "[[object]]\nmesh = \"models/tri.obj\"\nspin = [0.0, 0.0, 0.0]\n",
    )
    .unwrap();
    let f = &json_frames(&["--scene", dir.join("s.toml").to_str().unwrap()])[0];
    assert_eq!(stat(f, "drawn"), 1);
}

#[test]
fn a_reused_renderer_draws_each_frame_as_a_fresh_one_would() {
    // The renderer clears and blits only the rectangle the last frame and
    // this one touched; any cell or sample it forgets would show here as
    // a difference from a renderer that draws only this frame.
    use cellrast::cells::blit::Blit;
    use cellrast::pipeline::{CulledView, RenderOptions, Renderer};
    use cellrast::scene::{Object, Scene};
    use cellrast::shade::Shading;
    let scene = |t: f32| Scene {
        objects: vec![Object {
            mesh: "torus:24x12".into(),
            // Moving and shrinking: the dirty rectangle shrinks and moves.
            position: [1.5 * (t * 2.0).sin(), 0.8 * t.cos(), -2.0 * t],
            scale: 1.2 - 0.3 * t,
            spin: [40.0, 70.0, 0.0],
            ..Object::default()
        }],
        ..Scene::default()
    };
    // The mesh is the same in every frame.
    let meshes = scene(0.0).load_meshes().unwrap();
    for (blit, aa) in [
        (Blit::Half, 1),
        (Blit::Ramp, 2),
        (Blit::Braille, 1),
        (Blit::Overdraw, 1),
    ] {
        let mut reused = None;
        // Cells only (as the terminal takes them): the same cells.
        let mut cells_only = None;
        let (mut drawn, mut counted) = (0, 0);
        for i in 0..12 {
            let t = i as f32 * 0.25;
            let s = scene(t);
            let opts = RenderOptions {
                blit,
                aa,
                shading: if i % 5 == 3 {
                    Shading::Wireframe
                } else {
                    Shading::Phong
                },
                culled: if i % 4 == 1 {
                    CulledView::Both
                } else {
                    CulledView::Hidden
                },
                ..RenderOptions::default()
            };
            let r = reused.get_or_insert_with(|| Renderer::new(50, 16, &opts).unwrap());
            r.render(&s, &meshes, t, &opts).unwrap();
            let mut fresh = Renderer::new(50, 16, &opts).unwrap();
            fresh.render(&s, &meshes, t, &opts).unwrap();
            assert_eq!(r.grid(), fresh.grid(), "{blit:?} aa {aa}, frame {i}");
            let c =
                cells_only.get_or_insert_with(|| Renderer::new(50, 16, &opts).unwrap().without_cell_values());
            c.render(&s, &meshes, t, &opts).unwrap();
            assert_eq!(c.grid().cells, fresh.grid().cells, "{blit:?} aa {aa}, frame {i}");
            if blit == Blit::Half {
                let g = c.grid();
                assert!(g.rgb.iter().all(|&v| v == [0; 3]) && g.luma.iter().all(|&y| y == 0.0));
                assert!(fresh.grid().luma.iter().any(|&y| y > 0.0), "frame {i}");
            }
            // Fragments are counted for the overdraw blitter only (its
            // cells above read them).
            match blit {
                Blit::Overdraw => assert_eq!(c.target().frags, fresh.target().frags, "frame {i}"),
                _ => assert!(c.target().frags.iter().all(|&n| n == 0), "{blit:?}, frame {i}"),
            }
            counted += usize::from(fresh.target().frags.iter().any(|&n| n > 0));
            assert_eq!(r.target().covered, fresh.target().covered, "frame {i}");
            assert_eq!(r.target().frags, fresh.target().frags, "frame {i}");
            drawn += usize::from(r.grid().cells.iter().any(|c| c.ch != ' '));
        }
        // Every frame shows the torus (the overdraw blitter, only where
        // it covers a sample) and most count fragments.
        assert!(
            drawn == 12 || (blit == Blit::Overdraw && drawn >= 9),
            "{blit:?} {drawn}"
        );
        assert!(counted >= 9, "{counted}");
    }
}

#[test]
fn the_filled_pass_counts_and_draws_as_the_general_path() {
    // Without an overlay, the exact rasterizer's triangles go through one
    // loop with the option checks hoisted (`filled_pass`); with culled
    // markers they take the general per-triangle path. Both must cull,
    // count and cover the same triangles and samples — on a dense mesh
    // most triangles are culled or cover no sample centre, and clipping
    // happens too. (Colours agree to rounding only: with an overlay,
    // Phong runs in world space rather than the object's frame.)
    use cellrast::pipeline::{CulledView, RenderOptions, Renderer};
    for (mesh, distance) in [
        ("sphere:60x30", 3.0),
        ("torus:64x32", 2.0),
        ("sphere:40x20", 1.05),
    ] {
        let scene = crate::common::one_object(mesh, [30.0, 20.0, 0.0], [0.0, 0.0, distance]);
        let meshes = scene.load_meshes().unwrap();
        let render = |culled| {
            let opts = RenderOptions {
                culled,
                ..RenderOptions::default()
            };
            let mut r = Renderer::new(40, 12, &opts).unwrap();
            let info = r.render(&scene, &meshes, 0.0, &opts).unwrap();
            (info, r.target().clone())
        };
        let ((fast, ft), (general, gt)) = (render(CulledView::Hidden), render(CulledView::Markers));
        assert_eq!(fast.stats, general.stats, "{mesh}");
        assert_eq!(fast.counters, general.counters, "{mesh}");
        assert!(
            ft.covered == gt.covered && ft.frags == gt.frags,
            "{mesh}: coverage"
        );
        assert!(ft.depth == gt.depth, "{mesh}: depth");
        let worst = ft
            .color
            .iter()
            .zip(&gt.color)
            .map(|(a, b)| (*a - *b).abs().max_element());
        assert!(worst.fold(0.0, f32::max) < 1e-5, "{mesh}: colour");
        let s = fast.stats;
        assert!(s.culled > s.triangles / 3 && s.drawn > 0, "{mesh}: {s:?}");
        if distance < 1.1 {
            assert!(s.clipped > 0, "{mesh}: {s:?}");
        }
    }
}

#[test]
fn the_scanline_rasterizer_defers_nothing() {
    // Deferral rests on the exact rasterizer's weights (never −0, `Σq > 0`
    // at a covered sample); the scanline fill's spans overhang and draw
    // shared edges twice, so there every sample is lit when written: the
    // same colours and counters with and without deferral, a torus that
    // hides part of itself (whose hidden samples' lighting a deferral
    // would leave uncounted) included.
    use cellrast::pipeline::{RenderOptions, Renderer};
    use cellrast::raster::RasterMode;
    use cellrast::scene::{Light, LightKind, Scene};
    // A parallel light: no light per sample, so the object would defer.
    let scene = Scene {
        light: Light {
            kind: LightKind::Directional,
            ..Light::default()
        },
        ..crate::common::one_object("torus:64x32", [255.0, 0.0, 0.0], [0.0, 0.3, 2.5])
    };
    let meshes = scene.load_meshes().unwrap();
    let opts = RenderOptions {
        raster: RasterMode::Scanline,
        ..RenderOptions::default()
    };
    let frame = |r: Renderer| {
        let mut r = r;
        let info = r.render(&scene, &meshes, 0.3, &opts).unwrap();
        (info.counters, r.target().color.clone())
    };
    let new = || Renderer::new(160, 48, &opts).unwrap();
    let (deferring, at_once) = (frame(new()), frame(new().without_deferral()));
    assert!(deferring.0.illuminations > 1000, "{:?}", deferring.0);
    assert_eq!(deferring, at_once);
}

#[test]
fn deferred_one_sample_triangles_change_no_sample() {
    // A smooth Phong object's one-sample triangles (and those of one
    // sample a row) light their samples at the end of the object (`fragment::defer`), four at a time; without
    // deferral each is lit when written. Same samples bit for bit, same
    // counts of work, and fewer evaluations where a queued sample was
    // hidden later (the torus overlaps itself).
    use cellrast::pipeline::{RenderOptions, Renderer};
    use cellrast::plan::Force;
    use cellrast::scene::{Light, LightKind, Scene};
    let mut hidden = 0;
    for (mesh, size, distance, rotation, force) in [
        ("sphere:200x100", (160, 48), 3.0, [30.0, 20.0, 0.0], true),
        ("torus:256x128", (160, 48), 3.0, [30.0, 20.0, 0.0], true),
        // Tilted away: the far side of the ring is drawn first.
        ("torus:256x128", (160, 48), 3.0, [255.0, 0.0, 0.0], true),
        ("torus:256x128", (80, 24), 2.0, [250.0, 10.0, 0.0], true),
        ("sphere:120x60", (100, 30), 1.5, [30.0, 20.0, 0.0], false),
        ("torus:64x32", (200, 60), 2.5, [30.0, 20.0, 0.0], true),
        // Larger: many triangles of one sample a row, deferred too.
        ("torus:256x128", (640, 240), 3.0, [255.0, 0.0, 0.0], true),
    ] {
        let mut scene = Scene {
            // A point light's L is per sample: nothing would be deferred.
            light: Light {
                kind: LightKind::Directional,
                ..Light::default()
            },
            ..crate::common::one_object(mesh, rotation, [0.0, 0.5, distance])
        };
        scene.objects[0].scale = 0.7;
        let meshes = scene.load_meshes().unwrap();
        let opts = RenderOptions {
            force: Force {
                depth_test: force,
                ..Force::default()
            },
            ..RenderOptions::default()
        };
        let render = |r: Renderer| {
            let mut r = r;
            let infos: Vec<_> = [0.0, 0.4, 0.9]
                .map(|t| {
                    let info = r.render(&scene, &meshes, t, &opts).unwrap();
                    let target = r.target().clone();
                    let bits: Vec<u32> = target
                        .color
                        .iter()
                        .flat_map(|c| c.to_array().map(f32::to_bits))
                        .collect();
                    let depth: Vec<u32> = target.depth.iter().map(|d| d.to_bits()).collect();
                    (info, bits, depth, target.covered)
                })
                .into();
            infos
        };
        let deferred = render(Renderer::new(size.0, size.1, &opts).unwrap());
        let at_once = render(Renderer::new(size.0, size.1, &opts).unwrap().without_deferral());
        for ((a, ca, da, va), (b, cb, db, vb)) in deferred.iter().zip(&at_once) {
            assert_eq!(a.stats, b.stats, "{mesh}");
            assert!(ca == cb && da == db && va == vb, "{mesh}: samples differ");
            let (x, y) = (&a.counters, &b.counters);
            assert_eq!(
                (x.fragments, x.depth_tests, x.samples_shaded),
                (y.fragments, y.depth_tests, y.samples_shaded),
                "{mesh}"
            );
            assert!(
                x.illuminations <= y.illuminations && x.illuminations > 0,
                "{mesh}"
            );
            hidden += y.illuminations - x.illuminations;
        }
    }
    assert!(hidden > 0, "no queued sample was hidden");
}

#[test]
fn boxes_covered_in_triage_draw_as_the_exact_fill() {
    // At 640×480 most visible triangles of a dense mesh cover a few
    // samples in a box of up to eight by eight: triage covers those boxes
    // four triangles at a time and draws each from the spans its box
    // gives (`triage::Kind::Boxes`). Without it they take the exact fill
    // one by one. Same samples, depth and counts bit for bit — Phong in
    // the object's frame, deferred or not, flat, and a point light (per
    // sample, never deferred); and the close torus crosses the near plane.
    use cellrast::pipeline::{RenderOptions, Renderer};
    use cellrast::scene::{Light, LightKind, Scene};
    use cellrast::shade::Shading;
    let mut boxed = 0;
    for (mesh, size, distance, shading, kind) in [
        (
            "sphere:200x100",
            (320, 120),
            3.0,
            Shading::Phong,
            LightKind::Directional,
        ),
        (
            "torus:256x128",
            (320, 120),
            2.2,
            Shading::Phong,
            LightKind::Directional,
        ),
        ("sphere:100x50", (200, 60), 2.0, Shading::Phong, LightKind::Point),
        (
            "torus:64x32",
            (320, 120),
            0.9,
            Shading::Flat,
            LightKind::Directional,
        ),
    ] {
        let scene = Scene {
            light: Light {
                kind,
                ..Light::default()
            },
            ..crate::common::one_object(mesh, [30.0, 20.0, 0.0], [0.0, 0.3, distance])
        };
        let meshes = scene.load_meshes().unwrap();
        let opts = RenderOptions {
            shading,
            ..RenderOptions::default()
        };
        let frames = |r: Renderer| {
            let mut r = r;
            [0.0, 0.3, 0.7].map(|t| {
                let info = r.render(&scene, &meshes, t, &opts).unwrap();
                let t = r.target();
                let bits: Vec<u32> = t
                    .color
                    .iter()
                    .flat_map(|c| c.to_array().map(f32::to_bits))
                    .collect();
                let depth: Vec<u32> = t.depth.iter().map(|d| d.to_bits()).collect();
                (info, bits, depth, t.covered.clone(), r.boxed())
            })
        };
        let new = || Renderer::new(size.0, size.1, &opts).unwrap();
        let (with, without) = (frames(new()), frames(new().without_boxes()));
        for ((a, ca, da, va, n), (b, cb, db, vb, m)) in with.iter().zip(&without) {
            assert_eq!((a.stats, a.counters), (b.stats, b.counters), "{mesh}");
            assert!(ca == cb && da == db && va == vb, "{mesh}: samples differ");
            assert_eq!(*m, 0, "{mesh}");
            boxed += n;
        }
        let s = with[0].0.stats;
        assert!(s.drawn > 0 && (distance > 1.0 || s.clipped > 0), "{mesh}: {s:?}");
    }
    assert!(boxed > 10_000, "{boxed} triangles drawn from covered boxes");
}

#[test]
fn a_triangle_of_one_sample_a_row_is_deferred_and_its_hidden_sample_never_lit() {
    // Triangle A covers samples (5, 5) and (5, 6) — two spans of one
    // sample, each the first of its span, so it is queued like a
    // one-sample triangle — and triangle B, nearer and drawn after it,
    // covers (5, 6) alone. Deferred, A's sample there is never lit: two
    // evaluations in all. Each lit when written: three. Same samples.
    use cellrast::mesh::Mesh;
    use cellrast::pipeline::{RenderOptions, Renderer};
    use cellrast::scene::{Light, LightKind, Object, Scene};
    use cellrast::shade::Shading;
    use glam::{Vec3, Vec4};
    let scene = Scene {
        objects: vec![Object {
            spin: [0.0; 3],
            ..Object::default()
        }],
        light: Light {
            kind: LightKind::Directional,
            ..Light::default()
        },
        ..Scene::default()
    };
    let opts = RenderOptions {
        shading: Shading::Phong,
        ..RenderOptions::default()
    };
    let probe = Renderer::new(16, 16, &opts).unwrap();
    let (w, h) = (probe.target().width() as f32, probe.target().height() as f32);
    let inv = probe.view(&scene, &opts).unwrap().view_proj.inverse();
    // The point of world plane z = `z` that lands on sample position (x, y).
    let at = |x: f32, y: f32, z: f32| {
        let ndc = |d: f32| {
            let p = inv * Vec4::new(2.0 * x / w - 1.0, 1.0 - 2.0 * y / h, d, 1.0);
            p.truncate() / p.w
        };
        let (a, b) = (ndc(0.2), ndc(0.6));
        a + (b - a) * ((z - a.z) / (b.z - a.z))
    };
    let positions = vec![
        at(5.2, 5.0, -0.5),
        at(5.5, 7.2, -0.5),
        at(5.8, 5.0, -0.5),
        at(5.1, 6.1, 0.5),
        at(5.5, 6.9, 0.5),
        at(5.9, 6.1, 0.5),
    ];
    let mut mesh = Mesh::new(positions, vec![Vec3::Z; 6], vec![[0, 1, 2], [3, 4, 5]]);
    mesh.smooth = true;
    let frame = |r: Renderer| {
        let mut r = r;
        let info = r.render(&scene, std::slice::from_ref(&mesh), 0.0, &opts).unwrap();
        let covered: Vec<usize> = (0..r.target().covered.len())
            .filter(|&i| r.target().covered[i])
            .collect();
        let bits: Vec<u32> = r
            .target()
            .color
            .iter()
            .flat_map(|c| c.to_array().map(f32::to_bits))
            .collect();
        (info, covered, bits)
    };
    let (deferred, cov_d, bits_d) = frame(Renderer::new(16, 16, &opts).unwrap());
    let (at_once, cov_i, bits_i) = frame(Renderer::new(16, 16, &opts).unwrap().without_deferral());
    let row = w as usize;
    assert_eq!(
        cov_d,
        [5 * row + 5, 6 * row + 5],
        "the samples the triangles cover"
    );
    assert_eq!(deferred.stats.drawn, 2);
    assert!(cov_d == cov_i && bits_d == bits_i, "the frames differ");
    assert_eq!(deferred.counters.depth_tests, 3);
    assert_eq!(
        (deferred.counters.illuminations, at_once.counters.illuminations),
        (2, 3)
    );
}

/// Cells drawn over the frame carry the colour they are drawn in (DESIGN
/// §6: `rgb` is the drawn colour before quantization): a culled edge's `·`
/// is red in the JSON as it is on the terminal, not the face beneath it.
#[test]
fn json_rgb_of_culled_edges_is_the_colour_they_are_drawn_in() {
    use cellrast::pipeline::overlay::RED;
    let f = &json_frames(&["--show-culled", "--rotate", "20,30,0", "--size", "40x14"])[0];
    let mut seen = 0;
    for (row, rgb) in f["rows"]
        .as_array()
        .unwrap()
        .iter()
        .zip(f["rgb"].as_array().unwrap())
    {
        for (ch, c) in row.as_str().unwrap().chars().zip(rgb.as_array().unwrap()) {
            if ch == '·' {
                seen += 1;
                assert_eq!(c, &serde_json::json!(RED));
            }
        }
    }
    assert!(seen > 10, "{seen} culled-edge cells");
}

/// A JSON frame's `rows` are the glyphs `text` prints: it carries one
/// colour a cell, so a half block whose halves are both covered (`▀` on a
/// coloured background in ANSI) is the full block there too.
#[test]
fn json_rows_are_the_text_frames_glyphs() {
    for blit in ["half", "ramp", "braille"] {
        let args = ["--mesh", "sphere", "--blit", blit, "--size", "30x10"];
        let text = stdout_ok(&[&["render"][..], &args].concat());
        let f = &json_frames(&args)[0];
        let rows: Vec<&str> = f["rows"]
            .as_array()
            .unwrap()
            .iter()
            .map(|r| r.as_str().unwrap())
            .collect();
        assert_eq!(rows, text.lines().collect::<Vec<_>>(), "{blit}");
        if blit == "half" {
            assert!(rows.concat().contains('█'));
        }
    }
}

#[test]
fn small_triangles_drawn_from_planes_differ_from_their_spans_in_rounding_only() {
    // A smooth Phong object's small triangles of three samples or more
    // are drawn from planes over their boxes (`fragment::write_box`),
    // four samples at a time across rows; without, from their spans.
    // The same samples covered, the same statistics and counters, and
    // depths and colours within rounding of each other — far below a
    // colour channel's step of 1/255 (colours within 5·10⁻⁵, depths within
    // 10⁻⁵) — with and without a depth test, and a second object in
    // front. A point light (L per sample) and Gouraud draw nothing from
    // planes.
    use cellrast::pipeline::{RenderOptions, Renderer};
    use cellrast::plan::Force;
    use cellrast::scene::{Light, LightKind, Object, Scene};
    use cellrast::shade::Shading;
    let mut planed = 0;
    let (mut most_color, mut most_depth) = (0f32, 0f32);
    for (mesh, size, distance, kind, shading, depth, expect) in [
        (
            "sphere:200x100",
            (320, 120),
            3.0,
            LightKind::Directional,
            Shading::Phong,
            false,
            true,
        ),
        (
            "torus:256x128",
            (320, 120),
            2.2,
            LightKind::Directional,
            Shading::Phong,
            true,
            true,
        ),
        (
            "sphere:100x50",
            (480, 180),
            2.5,
            LightKind::Directional,
            Shading::Phong,
            true,
            true,
        ),
        (
            "sphere:100x50",
            (320, 120),
            2.5,
            LightKind::Point,
            Shading::Phong,
            true,
            false,
        ),
        (
            "sphere:100x50",
            (320, 120),
            2.5,
            LightKind::Directional,
            Shading::Gouraud,
            true,
            false,
        ),
    ] {
        let mut scene = Scene {
            light: Light {
                kind,
                ..Light::default()
            },
            ..crate::common::one_object(mesh, [30.0, 20.0, 0.0], [0.0, 0.3, distance])
        };
        // A second, nearer object over part of the first.
        scene.objects.push(Object {
            mesh: "torus:64x32".into(),
            position: [0.4, 0.2, 0.8],
            scale: 0.4,
            ..Object::default()
        });
        let meshes = scene.load_meshes().unwrap();
        let opts = RenderOptions {
            shading,
            force: Force {
                depth_test: depth,
                ..Force::default()
            },
            ..RenderOptions::default()
        };
        let frames = |r: Renderer| {
            let mut r = r;
            [0.0, 0.3, 0.7].map(|t| {
                let info = r.render(&scene, &meshes, t, &opts).unwrap();
                (info, r.target().clone(), r.planed())
            })
        };
        let new = || Renderer::new(size.0, size.1, &opts).unwrap();
        let (with, without) = (frames(new()), frames(new().without_planes()));
        for ((a, ta, n), (b, tb, m)) in with.iter().zip(&without) {
            assert_eq!((a.stats, a.counters), (b.stats, b.counters), "{mesh}");
            assert!(ta.covered == tb.covered, "{mesh}: coverage differs");
            assert_eq!(*m, 0, "{mesh}");
            assert_eq!(*n > 0, expect, "{mesh} {kind:?} {shading:?}: {n} from planes");
            for (i, covered) in ta.covered.iter().enumerate() {
                if *covered {
                    let dc = (ta.color[i] - tb.color[i]).abs().max_element();
                    let dd = (ta.depth[i] - tb.depth[i]).abs();
                    most_color = most_color.max(dc);
                    most_depth = most_depth.max(if depth { dd } else { 0.0 });
                }
            }
            planed += n;
        }
    }
    assert!(planed > 10_000, "{planed} triangles drawn from planes");
    assert!(
        most_color < 5e-5 && most_depth < 1e-5,
        "{most_color} {most_depth}"
    );
    eprintln!("largest differences: colour {most_color:e}, depth {most_depth:e}");
}
