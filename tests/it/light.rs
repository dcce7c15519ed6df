//! Light through the whole pipeline: the formula on screen, the effect
//! plan and its counters, forced effects, colour modes and blitters.

use cellrast::cells::blit::Blit;
use cellrast::mesh::Mesh;
use cellrast::pipeline::fragment::Counters;
use cellrast::pipeline::{CulledView, FrameInfo, RenderOptions, Renderer};
use cellrast::plan::Force;
use cellrast::scene::{Camera, LightKind, Object, Projection, Scene};
use cellrast::shade::{Shading, Terms};
use glam::{DVec3, Vec3};

use crate::common::{golden, stdout_ok};

fn frame(scene: &Scene, opts: &RenderOptions, w: u32, h: u32) -> (Renderer, FrameInfo) {
    let meshes = scene.load_meshes().unwrap();
    let mut r = Renderer::new(w, h, opts).unwrap();
    let info = r.render(scene, &meshes, 0.0, opts).unwrap();
    (r, info)
}

fn still(mesh: &str) -> Scene {
    Scene {
        objects: vec![Object {
            mesh: mesh.into(),
            spin: [0.0; 3],
            ..Object::default()
        }],
        ..Scene::default()
    }
}

fn opts(shading: Shading) -> RenderOptions {
    RenderOptions {
        shading,
        rotate: [25.0, 35.0, 0.0],
        ..RenderOptions::default()
    }
}

/// The model in f64, straight from DESIGN §1.4.
fn phong_f64(s: &Scene, p: DVec3, n: DVec3, eye: DVec3) -> DVec3 {
    let l = &s.light;
    let m = &s.objects[0].material;
    let v3 = |a: [f32; 3]| DVec3::from(a.map(f64::from));
    let to_l = v3(l.position) - p;
    let (ll, f_att) = match l.kind {
        LightKind::Directional => (-v3(l.direction).normalize(), 1.0),
        LightKind::Point => {
            let d = to_l.length();
            let c = v3(l.attenuation);
            (to_l / d, (1.0 / (c.x + c.y * d + c.z * d * d)).min(1.0))
        }
    };
    let v = (eye - p).normalize();
    let ndl = n.dot(ll);
    let mut direct = DVec3::ZERO;
    if ndl > 0.0 {
        let r = 2.0 * ndl * n - ll;
        direct = v3(l.diffuse) * v3(m.diffuse) * ndl
            + v3(l.specular) * v3(m.specular) * r.dot(v).max(0.0).powf(f64::from(m.shininess));
    }
    (v3(m.color) * (v3(l.ambient) * v3(m.ambient) + f_att * direct)).clamp(DVec3::ZERO, DVec3::ONE)
}

#[test]
fn phong_samples_match_the_formula() {
    // A single quad facing the camera, a point light with attenuation.
    let mut s = still("cube");
    s.light.attenuation = [0.5, 0.1, 0.02];
    s.objects[0].material.shininess = 12.0;
    let o = RenderOptions::default();
    let (w, h) = (40u32, 20u32);
    let (r, info) = frame(&s, &o, w, h);
    assert!(info.plan.attenuation && info.plan.per_sample_light_dir && info.plan.per_sample_view_dir);
    let t = r.target();
    let view = r.view(&s, &o).unwrap();
    let inv = view.view_proj.as_dmat4().inverse();
    let eye = DVec3::new(0.0, 0.0, 6.0);
    let mut checked = 0;
    for y in 0..h {
        for x in 0..w {
            let i = t.index(x, y);
            if !t.covered[i] {
                continue;
            }
            // The front face z = 1; the sample's ray meets it here.
            let ndc = DVec3::new(
                (f64::from(x) + 0.5) / f64::from(w) * 2.0 - 1.0,
                1.0 - (f64::from(y) + 0.5) / f64::from(h) * 2.0,
                0.5,
            );
            let dir = (inv.project_point3(ndc) - eye).normalize();
            let p = eye + dir * ((1.0 - eye.z) / dir.z);
            let expected = phong_f64(&s, p, DVec3::Z, eye);
            let got = t.color[i].as_dvec3();
            assert!(
                (got - expected).abs().max_element() < 2e-4,
                "({x},{y}): {got} vs {expected}"
            );
            checked += 1;
        }
    }
    assert!(checked > 50);
}

#[test]
fn flat_and_gouraud_on_a_flat_face_in_parallel_light_are_the_formula() {
    let mut s = still("cube");
    s.light.kind = LightKind::Directional;
    s.light.direction = [-0.3, -0.5, -1.0];
    s.camera = Camera {
        projection: Projection::Orthographic,
        ..Camera::default()
    };
    let d = DVec3::new(-0.3, -0.5, -1.0).normalize();
    // Orthographic along −z: V = +z everywhere; N = +z; L constant.
    let expected = {
        let l = -d;
        let n = DVec3::Z;
        let r = 2.0 * n.dot(l) * n - l;
        let m = &s.objects[0].material;
        let mc = DVec3::from(m.color.map(f64::from));
        mc * (0.15 + 0.8 * n.dot(l) + 0.5 * r.dot(DVec3::Z).max(0.0).powf(32.0))
    };
    for shading in [Shading::Flat, Shading::Gouraud, Shading::Phong] {
        let o = RenderOptions {
            shading,
            ..RenderOptions::default()
        };
        let (r, info) = frame(&s, &o, 30, 12);
        assert_eq!(info.stats.drawn, 2);
        let t = r.target();
        let lit: Vec<Vec3> = t
            .color
            .iter()
            .zip(&t.covered)
            .filter(|c| *c.1)
            .map(|c| *c.0)
            .collect();
        assert!(lit.len() > 50);
        for c in lit {
            assert!(
                (c.as_dvec3() - expected).abs().max_element() < 1e-5,
                "{shading:?}: {c} vs {expected}"
            );
        }
    }
}

/// A forced effect says it was forced, and why the plan would have
/// skipped it; nothing forced gives the scene's own reason.
#[test]
fn forced_effects_are_explained_as_forced() {
    use cellrast::plan::Plan;
    let mut s = still("sphere:16x8");
    s.light.kind = LightKind::Directional;
    s.camera.projection = Projection::Orthographic;
    let meshes = s.load_meshes().unwrap();
    let explain = |shading, force| Plan::new(&s, &meshes, shading, Terms::default(), force).explain();
    let force = Force {
        per_sample_geometry: true,
        attenuation: true,
        depth_test: true,
        ..Force::default()
    };
    let forced = explain(Shading::Phong, force);
    for line in [
        "per_sample_light_dir:  on  — forced on (directional light: L is constant)",
        "per_sample_view_dir:   on  — forced on (orthographic camera: V is constant)",
        "depth_test:            on  — forced on (one convex mesh: visible faces never overlap)",
        "attenuation:           off — directional light: f_att = 1",
        "interpolate_world:     on  — forced on (L and V are constant)",
    ] {
        assert!(forced.contains(line), "{line}\nin\n{forced}");
    }
    let mut dull = s.clone();
    dull.objects[0].material.specular = [0.0; 3];
    let zero_terms = Force {
        zero_terms: true,
        ..Force::default()
    };
    let forced = Plan::new(&dull, &meshes, Shading::Phong, Terms::default(), zero_terms).explain();
    assert!(
        forced.contains("specular:              on  — forced on (every material has ks = 0)"),
        "{forced}"
    );
    let planned = explain(Shading::Phong, Force::default());
    assert!(planned.contains("per_sample_light_dir:  off — directional light: L is constant"));
    assert!(!planned.contains("forced"), "{planned}");
    let wire = explain(Shading::Wireframe, Force::default());
    assert!(wire.contains("per_sample_light_dir:  off — wireframe shading evaluates no light"));
}

#[test]
fn plans_for_representative_scenes() {
    let cube = still("cube");
    let (_, f) = frame(&cube, &opts(Shading::Phong), 20, 10);
    let p = &f.plan;
    assert!(!p.depth_test, "one convex mesh needs no depth test");
    assert!(p.terms.specular && p.terms.diffuse && p.terms.ambient);
    assert!(!p.attenuation, "c1 = c2 = 0");
    assert!(p.per_sample_light_dir && p.per_sample_view_dir && p.interpolate_world);
    assert!(!p.interpolate_normals, "the cube is hard-edged");
    assert!(!p.near_clip);

    let mut dull = still("sphere:16x8");
    dull.objects[0].material.specular = [0.0; 3];
    let (_, f) = frame(&dull, &opts(Shading::Phong), 20, 10);
    assert!(!f.plan.terms.specular && !f.plan.per_sample_view_dir);
    assert!(f.plan.interpolate_normals);
    assert_eq!(f.counters.specular, 0);
    assert!(f.counters.diffuse > 0 && f.counters.view_dirs == 0);
    assert!(
        f.plan
            .explain()
            .contains("specular:              off — every material has ks = 0")
    );

    let (_, f) = frame(&cube, &opts(Shading::Wireframe), 20, 10);
    assert!(!f.plan.terms.ambient && !f.plan.terms.diffuse && !f.plan.depth_test);
    assert_eq!(f.counters.illuminations, 0);

    let (_, f) = frame(&still("torus:12x8"), &opts(Shading::Phong), 20, 10);
    assert!(f.plan.depth_test, "a torus overlaps itself");
    assert!(f.counters.depth_tests > 0);

    let mut two = still("cube");
    two.objects.push(Object {
        position: [3.0, 0.0, 0.0],
        ..two.objects[0].clone()
    });
    let (_, f) = frame(&two, &opts(Shading::Flat), 20, 10);
    assert!(f.plan.depth_test);

    let mut par = still("cube");
    par.light.kind = LightKind::Directional;
    par.camera.projection = Projection::Orthographic;
    let (_, f) = frame(&par, &opts(Shading::Phong), 20, 10);
    assert!(!f.plan.per_sample_light_dir && !f.plan.per_sample_view_dir && !f.plan.interpolate_world);
    assert_eq!(
        (
            f.counters.light_dirs,
            f.counters.view_dirs,
            f.counters.world_interpolated
        ),
        (0, 0, 0)
    );
    assert!(f.counters.illuminations > 0);

    let mut att = still("cube");
    att.light.attenuation = [1.0, 0.1, 0.0];
    let (_, f) = frame(&att, &opts(Shading::Phong), 20, 10);
    assert!(f.plan.attenuation && f.counters.attenuation > 0);

    let ambient = RenderOptions {
        terms: Terms::parse("ambient").unwrap(),
        ..opts(Shading::Phong)
    };
    let (_, f) = frame(&still("sphere:16x8"), &ambient, 20, 10);
    assert!(
        !f.plan.interpolate_normals,
        "only ambient: normals are not needed"
    );
    assert_eq!((f.counters.diffuse, f.counters.normals_interpolated), (0, 0));

    let (_, f) = frame(&still("sphere:16x8"), &opts(Shading::Gouraud), 20, 10);
    assert!(f.plan.interpolate_color && !f.plan.interpolate_normals);
    assert_eq!(
        f.counters.illuminations, 0,
        "Gouraud lights vertices, not samples"
    );
    assert!(f.counters.colors_interpolated > 0);
}

#[test]
fn forcing_a_skipped_effect_changes_no_pixel() {
    let mut par = still("cube");
    par.light.kind = LightKind::Directional;
    par.camera.projection = Projection::Orthographic;
    let cases: [(Scene, Force); 3] = [
        (
            still("cube"),
            Force {
                depth_test: true,
                ..Force::default()
            },
        ),
        (
            par,
            Force {
                per_sample_geometry: true,
                ..Force::default()
            },
        ),
        (
            still("cube"),
            Force {
                attenuation: true,
                ..Force::default()
            },
        ),
    ];
    for (scene, force) in cases {
        let planned = opts(Shading::Phong);
        let forced = RenderOptions {
            force,
            ..planned.clone()
        };
        let (a, fa) = frame(&scene, &planned, 40, 16);
        let (b, fb) = frame(&scene, &forced, 40, 16);
        assert_ne!(fa.counters, fb.counters, "{force:?} did something");
        for (x, y) in a.target().color.iter().zip(&b.target().color) {
            assert!((*x - *y).abs().max_element() < 1e-6, "{force:?}: {x} vs {y}");
        }
        assert_eq!(a.grid(), b.grid(), "{force:?}");
    }
}

#[test]
fn zero_and_cancelling_normals_never_reach_a_sample_as_nan() {
    let obj = crate::common::temp(
        "normals",
        "zero.obj",
        "v -1 -1 0\nv 1 -1 0\nv 0 1 0\nvn 0 0 0\nvn 0 0 5\nf 1//1 2//2 3//1\n",
    );
    for shading in [Shading::Flat, Shading::Gouraud, Shading::Phong] {
        let s = still(obj.to_str().unwrap());
        let (r, _) = frame(
            &s,
            &RenderOptions {
                shading,
                ..RenderOptions::default()
            },
            20,
            10,
        );
        assert!(r.target().color.iter().all(|c| c.is_finite()));
        assert!(r.grid().luma.iter().all(|l| l.is_finite()));
    }
    let mut m = Mesh::new(
        vec![Vec3::ZERO, Vec3::X, Vec3::Y, Vec3::ZERO],
        Vec::new(),
        vec![[0, 1, 2], [0, 2, 1]],
    );
    m.average_normals();
    assert!(
        m.normals().iter().all(|n| n.is_finite()),
        "opposite faces cancel to zero, not NaN"
    );
}

#[test]
fn colour_modes_as_ansi_bytes() {
    for mode in ["truecolor", "256", "16", "none"] {
        let out = stdout_ok(&[
            "render", "--size", "24x8", "--rotate", "25,35,0", "--format", "ansi", "--color", mode,
        ]);
        golden(&format!("cube-ansi-{mode}-24x8.txt"), &out);
        match mode {
            "truecolor" => assert!(out.contains("\x1b[38;2;")),
            "256" => assert!(out.contains("\x1b[38;5;") && !out.contains("38;2;")),
            "16" => {
                assert!(out.contains("\x1b[3") && !out.contains("38;5;"));
                // Nothing drawn is black (30, 40): on a dark terminal the
                // face lit by ambient light alone would vanish.
                let params = out.split("\x1b[").skip(1).filter_map(|e| e.split_once('m'));
                let params: Vec<&str> = params.flat_map(|(p, _)| p.split(';')).collect();
                assert!(params.contains(&"34"), "the dark face keeps its hue: {params:?}");
                assert!(!params.iter().any(|p| *p == "30" || *p == "40"), "{params:?}");
            }
            _ => assert!(!out.contains('\x1b')),
        }
    }
    // Every line returns to the default colours.
    let out = stdout_ok(&[
        "render",
        "--size",
        "24x8",
        "--format",
        "ansi",
        "--color",
        "truecolor",
    ]);
    for l in out.lines().filter(|l| l.contains('\x1b')) {
        let last = &l[l.rfind('\x1b').unwrap()..];
        assert!(last.starts_with("\x1b[0m"), "{l:?}");
    }
}

/// `--format ansi` into a pipe is coloured by `--color auto` (asking for
/// ANSI frames asks for their colours): the depth from `COLORTERM` and
/// `TERM`, none with `NO_COLOR` or a dumb terminal.
#[test]
fn ansi_frames_into_a_pipe_are_coloured_by_auto() {
    let with = |vars: &[(&str, &str)]| {
        let mut c = std::process::Command::new(env!("CARGO_BIN_EXE_cellrast"));
        c.args(["render", "--size", "24x8", "--format", "ansi"]);
        for k in ["NO_COLOR", "CLICOLOR_FORCE", "FORCE_COLOR", "COLORTERM", "TERM"] {
            c.env_remove(k);
        }
        c.envs(vars.iter().copied());
        let out = c.output().unwrap();
        assert!(out.status.success());
        String::from_utf8(out.stdout).unwrap()
    };
    assert!(with(&[("COLORTERM", "truecolor")]).contains("\x1b[38;2;"));
    let c256 = with(&[("TERM", "xterm-256color")]);
    assert!(c256.contains("\x1b[38;5;") && !c256.contains("38;2;"));
    let c16 = with(&[("TERM", "xterm")]);
    assert!(c16.contains("\x1b[") && !c16.contains("38;5;") && !c16.contains("38;2;"));
    assert!(!with(&[("NO_COLOR", "1"), ("COLORTERM", "truecolor")]).contains('\x1b'));
    assert!(!with(&[("TERM", "dumb")]).contains('\x1b'));
    // Text frames stay plain.
    let text = stdout_ok(&["render", "--size", "24x8"]);
    assert!(!text.contains('\x1b'));
}

#[test]
fn blitters_half_braille_and_aa() {
    let half = stdout_ok(&[
        "render", "--size", "30x10", "--blit", "half", "--color", "none", "--rotate", "25,35,0",
    ]);
    assert!(half.contains('█') && (half.contains('▀') || half.contains('▄')));
    let braille = stdout_ok(&[
        "render",
        "--size",
        "30x10",
        "--blit",
        "braille",
        "--shading",
        "wireframe",
    ]);
    assert!(braille.chars().any(|c| ('\u{2801}'..='\u{28ff}').contains(&c)));

    // Ambient only and flat: one luma inside; with --aa 4 the silhouette
    // cells average in background and get darker, partial values.
    let luma = |aa: &str| -> Vec<f64> {
        let out = stdout_ok(&[
            "render",
            "--format",
            "json",
            "--size",
            "40x16",
            "--rotate",
            "25,35,0",
            "--terms",
            "ambient",
            "--shading",
            "flat",
            "--aa",
            aa,
        ]);
        let v: serde_json::Value = serde_json::from_str(out.lines().next().unwrap()).unwrap();
        v["luma"]
            .as_array()
            .unwrap()
            .iter()
            .flat_map(|r| r.as_array().unwrap().iter().map(|l| l.as_f64().unwrap()))
            .collect()
    };
    let one = luma("1");
    let full = one.iter().cloned().fold(0.0, f64::max);
    assert!(one.iter().all(|&l| l == 0.0 || l == full));
    let four = luma("4");
    let partial = four.iter().filter(|&&l| l > 0.0 && l < full - 1e-3).count();
    assert!(partial > 10, "{partial} silhouette cells blend");
    assert!(four.iter().all(|&l| l <= full + 1e-6));
}

#[test]
fn the_light_demos() {
    golden(
        "phong-terms-72x24.txt",
        &stdout_ok(&["demo", "phong-terms", "--size", "72x24"]),
    );
    golden(
        "gouraud-vs-phong-60x20.txt",
        &stdout_ok(&["demo", "gouraud-vs-phong", "--size", "60x20"]),
    );
}

#[test]
fn gouraud_misses_the_highlight_phong_finds() {
    let out = stdout_ok(&["demo", "gouraud-vs-phong", "--size", "80x24", "--format", "json"]);
    let v: serde_json::Value = serde_json::from_str(out.lines().next().unwrap()).unwrap();
    let rows = v["luma"].as_array().unwrap();
    let max_in = |x0: usize, x1: usize| {
        rows.iter()
            .flat_map(|r| r.as_array().unwrap()[x0..x1].iter().map(|l| l.as_f64().unwrap()))
            .fold(0.0, f64::max)
    };
    let (gouraud, phong) = (max_in(0, 40), max_in(40, 80));
    assert!(
        phong > gouraud + 0.05,
        "Phong's highlight {phong} vs Gouraud's {gouraud}"
    );
}

#[test]
fn blit_choice_follows_colour_for_spin_only() {
    use cellrast::cli::SceneArgs;
    use cellrast::config::{Env, resolve};
    let env = Env {
        vars: [("COLORTERM".to_string(), "truecolor".to_string())]
            .into_iter()
            .collect(),
        stdout_tty: true,
        term_size: Some((80, 24)),
    };
    let args = SceneArgs::default();
    assert_eq!(resolve(&args, &env, true).unwrap().opts.blit, Blit::Half);
    assert_eq!(resolve(&args, &env, false).unwrap().opts.blit, Blit::Ramp);
    let no_tc = Env {
        vars: Default::default(),
        ..env
    };
    assert_eq!(resolve(&args, &no_tc, true).unwrap().opts.blit, Blit::Ramp);
}

/// The samples of `s` lit in the object's rigid frame (the per-object
/// `PhongDraw`) and in world space (what an overlay forces), compared:
/// the same coverage and counts, colours within rounding.
fn object_frame_matches_world(s: &Scene, object: &RenderOptions, what: &str) -> usize {
    let world = RenderOptions {
        culled: CulledView::Outline,
        ..object.clone()
    };
    let (a, fa) = frame(s, object, 60, 30);
    let (b, fb) = frame(s, &world, 60, 30);
    assert_eq!(fa.plan, fb.plan, "{what}");
    assert_eq!(a.target().covered, b.target().covered, "{what}");
    let mut lit = 0;
    for (x, y) in a.target().color.iter().zip(&b.target().color) {
        assert!((*x - *y).abs().max_element() < 2e-5, "{what}: {x} vs {y}");
        lit += usize::from(x.max_element() > 0.1);
    }
    assert_eq!(fa.stats.samples_shaded, fb.stats.samples_shaded, "{what}");
    same_work_fewer_evaluations(&fa.counters, &fb.counters, what);
    lit
}

/// `a` (the object frame, whose one-sample triangles and those of one
/// sample a row light their samples at the end of the object) did the work `b` did, but lit each hidden
/// sample of theirs not at all: every count equal, except that each
/// evaluation count `b` made is less in `a` by the same number.
fn same_work_fewer_evaluations(a: &Counters, b: &Counters, what: &str) {
    let work = |c: &Counters| {
        (
            c.fragments,
            c.depth_tests,
            c.samples_shaded,
            c.colors_interpolated,
        )
    };
    assert_eq!(work(a), work(b), "{what}");
    let saved = b.illuminations - a.illuminations;
    let evals = |c: &Counters| {
        [
            c.diffuse,
            c.specular,
            c.attenuation,
            c.light_dirs,
            c.view_dirs,
            c.normals_interpolated,
            c.world_interpolated,
        ]
    };
    for (x, y) in evals(a).into_iter().zip(evals(b)) {
        assert!(y == x + saved || (x, y) == (0, 0), "{what}: {a:?} vs {b:?}");
    }
}

#[test]
fn phong_in_the_object_frame_is_phong_in_world_space() {
    // Unclipped triangles are lit in their object's rigid frame by a
    // shader variant chosen once per object (terms, smooth normals,
    // per-sample geometry, depth test), clipped ones (and all of them when
    // an overlay is drawn) in world space through a per-triangle dispatch:
    // on rotated, scaled, mirrored and moved objects, under every variant,
    // both must give the same samples. The torus needs its depth test, so
    // a variant with the wrong one changes its coverage.
    let terms = [
        "ambient,diffuse,specular",
        "ambient,diffuse",
        "ambient,specular",
        "diffuse",
        "specular",
        "ambient",
    ];
    let mut lit = 0;
    for (mesh, scale) in [("sphere:40x20", 1.3), ("torus:32x16", -0.8), ("cube", 0.6)] {
        for (light, projection) in [
            (LightKind::Point, Projection::Perspective),
            (LightKind::Directional, Projection::Perspective),
            (LightKind::Directional, Projection::Orthographic),
        ] {
            for (t, force_depth) in terms.iter().flat_map(|t| [(t, false), (t, true)]) {
                let mut s = still(mesh);
                s.light.kind = light;
                s.light.attenuation = [0.5, 0.2, 0.05];
                s.light.position = [2.0, 1.5, 3.0];
                s.light.direction = [-1.0, -0.5, -0.8];
                s.camera.projection = projection;
                s.objects[0].scale = scale;
                s.objects[0].position = [0.3, -0.2, 0.5];
                s.objects[0].rotation = [10.0, -70.0, 20.0];
                s.objects[0].material.shininess = 20.0;
                let mut o = opts(Shading::Phong);
                o.terms = Terms::parse(t).unwrap();
                o.force.depth_test = force_depth;
                let what = format!("{mesh} {light:?} {projection:?} {t} depth forced {force_depth}");
                lit += object_frame_matches_world(&s, &o, &what);
            }
        }
    }
    assert!(lit > 20_000, "{lit} lit samples");
}

#[test]
fn a_missing_corner_normal_is_the_face_normal_in_the_object_frame() {
    // A smooth mesh with one zero normal: that corner takes the face
    // normal (here exactly +z), so the frame is the one of the same
    // triangle with +z written there.
    let tri = |n1: &str| {
        let obj = format!("v -1 -1 0\nv 1 -1 0\nv -1 1 0\nvn {n1}\nvn 0.6 0 0.8\nf 1//1 2//2 3//2\n");
        crate::common::temp("facenormal", &format!("n{}.obj", n1.replace(' ', "_")), obj)
    };
    let (zero, given) = (tri("0 0 0"), tri("0 0 1"));
    let o = RenderOptions {
        rotate: [0.0; 3],
        ..opts(Shading::Phong)
    };
    let (a, _) = frame(&still(zero.to_str().unwrap()), &o, 120, 60);
    let (b, _) = frame(&still(given.to_str().unwrap()), &o, 120, 60);
    let bits = |r: &Renderer| {
        r.target()
            .color
            .iter()
            .map(|c| c.to_array().map(f32::to_bits))
            .collect::<Vec<_>>()
    };
    assert!(a.target().covered.iter().filter(|c| **c).count() > 200);
    assert_eq!(a.target().covered, b.target().covered);
    assert_eq!(bits(&a), bits(&b));
    // Not the same as leaving the corner out of the interpolation.
    let (c, _) = frame(&still(tri("0.6 0 0.8").to_str().unwrap()), &o, 120, 60);
    assert_ne!(bits(&a), bits(&c));
}
