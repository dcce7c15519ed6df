//! The diffing encoder, replayed through the terminal model.

use cellrast::cells::palette::{ColorMode, quantize};
use cellrast::cells::{Cell, Grid};
use cellrast::encode::diff::{DiffEncoder, SYNC_BEGIN, SYNC_END, full_redraw_bytes};
use cellrast::encode::text::glyph;
use proptest::prelude::*;

use crate::common::cases;
use crate::vt::Vt;

/// What a terminal should show for `g` in `mode`.
fn expected(g: &Grid, mode: ColorMode) -> Vec<Cell> {
    g.cells
        .iter()
        .map(|c| {
            let q = |x: Option<[u8; 3]>| {
                if mode == ColorMode::None {
                    None
                } else {
                    x.map(|v| quantize(mode, v))
                }
            };
            Cell {
                ch: glyph(c, mode),
                fg: q(c.fg),
                bg: q(c.bg),
            }
        })
        .collect()
}

fn cell() -> impl Strategy<Value = Cell> {
    let colour = proptest::option::weighted(0.8, any::<[u8; 3]>());
    let glyphs = prop::sample::select(vec![' ', '.', '#', '@', '▀', '▄', '·', 'x', '⣿']);
    (
        glyphs,
        colour.clone(),
        proptest::option::weighted(0.4, any::<[u8; 3]>()),
    )
        .prop_map(|(ch, fg, bg)| {
            if ch == ' ' && fg.is_none() {
                Cell::BLANK
            } else {
                Cell { ch, fg, bg }
            }
        })
}

fn grid(w: u32, h: u32) -> impl Strategy<Value = Grid> {
    proptest::collection::vec(cell(), (w * h) as usize).prop_map(move |cells| {
        let mut g = Grid::new(w, h);
        g.cells = cells;
        g
    })
}

fn mode() -> impl Strategy<Value = ColorMode> {
    prop::sample::select(vec![
        ColorMode::Truecolor,
        ColorMode::C256,
        ColorMode::C16,
        ColorMode::None,
    ])
}

/// A sequence of frames: a random first grid, then random edits to it.
fn sequence() -> impl Strategy<Value = (u32, u32, Vec<Grid>)> {
    (1u32..12, 1u32..6).prop_flat_map(|(w, h)| {
        let edits = proptest::collection::vec(proptest::collection::vec((0..w * h, cell()), 0..8), 1..6);
        (Just(w), Just(h), grid(w, h), edits).prop_map(|(w, h, first, edits)| {
            let mut frames = vec![first.clone()];
            let mut g = first;
            for e in edits {
                for (i, c) in e {
                    g.cells[i as usize] = c;
                }
                frames.push(g.clone());
            }
            (w, h, frames)
        })
    })
}

proptest! {
    #![proptest_config(cases(256))]

    #[test]
    fn replayed_bytes_reproduce_every_frame((w, h, frames) in sequence(), mode in mode()) {
        let mut enc = DiffEncoder::new(mode, 0);
        let mut vt = Vt::new(w, h);
        vt.in_alt = true;
        for (k, g) in frames.iter().enumerate() {
            let bytes = enc.encode(g).to_string();
            prop_assert!(bytes.starts_with(SYNC_BEGIN) && bytes.ends_with(SYNC_END));
            vt.feed(bytes.as_bytes());
            prop_assert_eq!(&vt.alt.cells, &expected(g, mode), "frame {} in {:?}", k, mode);
        }
    }

    #[test]
    fn an_unchanged_frame_costs_only_the_wrapper(g in grid(9, 4), mode in mode()) {
        let mut enc = DiffEncoder::new(mode, 0);
        enc.encode(&g);
        let again = enc.encode(&g).to_string();
        prop_assert_eq!(again, format!("{SYNC_BEGIN}{SYNC_END}"));
    }
}

/// Colours that drift a few steps a frame, as a slowly turning face's do:
/// under a tolerance the screen keeps what it shows until a change shows,
/// so what it shows must stay within the tolerance of every frame's
/// colours — it must not creep away from them step by step.
fn drifting() -> impl Strategy<Value = (u32, Vec<Grid>)> {
    (1u32..10, any::<[u8; 3]>()).prop_flat_map(|(w, start)| {
        let steps = proptest::collection::vec(proptest::collection::vec(any::<[i8; 3]>(), w as usize), 2..40);
        (Just(w), steps).prop_map(move |(w, steps)| {
            let mut colours = vec![start; w as usize];
            let frames = steps.iter().map(|step| {
                for (c, d) in colours.iter_mut().zip(step) {
                    for k in 0..3 {
                        c[k] = (i16::from(c[k]) + i16::from(d[k] % 4)).clamp(0, 255) as u8;
                    }
                }
                let mut g = Grid::new(w, 1);
                for (x, &c) in colours.iter().enumerate() {
                    g.cells[x] = Cell {
                        ch: '▀',
                        fg: Some(c),
                        bg: Some(c.map(|v| v / 2)),
                    };
                }
                g
            });
            (w, frames.collect())
        })
    })
}

proptest! {
    #![proptest_config(cases(256))]

    #[test]
    fn what_the_screen_shows_stays_within_the_tolerance((w, frames) in drifting()) {
        let mut enc = DiffEncoder::new(ColorMode::Truecolor, 2);
        let mut vt = Vt::new(w, 1);
        vt.in_alt = true;
        for (k, g) in frames.iter().enumerate() {
            vt.feed(enc.encode(g).as_bytes());
            for (shown, want) in vt.alt.cells.iter().zip(&g.cells) {
                prop_assert_eq!(shown.ch, want.ch);
                for (a, b) in [(shown.fg, want.fg), (shown.bg, want.bg)] {
                    let (a, b) = (a.unwrap(), b.unwrap());
                    prop_assert!((0..3).all(|i| a[i].abs_diff(b[i]) <= 2), "frame {k}: {a:?} for {b:?}");
                }
            }
        }
    }
}

#[test]
fn a_resize_redraws_everything() {
    let mut enc = DiffEncoder::new(ColorMode::Truecolor, 0);
    let mut a = Grid::new(5, 2);
    a.text(0, 0, "hello", Some([200, 10, 10]));
    enc.encode(&a);
    let mut b = Grid::new(3, 3);
    b.text(0, 2, "abc", Some([10, 200, 10]));
    let bytes = enc.encode(&b).to_string();
    let mut vt = Vt::new(3, 3);
    vt.in_alt = true;
    vt.feed(bytes.as_bytes());
    assert_eq!(vt.alt.cells, expected(&b, ColorMode::Truecolor));
}

#[test]
fn tolerance_skips_invisible_colour_changes_but_not_glyphs() {
    let mut enc = DiffEncoder::new(ColorMode::Truecolor, 2);
    let mut a = Grid::new(4, 1);
    a.text(0, 0, "####", Some([100, 100, 100]));
    enc.encode(&a);
    let mut b = a.clone();
    b.text(0, 0, "####", Some([101, 99, 102]));
    assert_eq!(enc.encode(&b), format!("{SYNC_BEGIN}{SYNC_END}"));
    b.text(1, 0, "@", Some([101, 99, 102]));
    let bytes = enc.encode(&b).to_string();
    assert!(
        bytes.contains('@') && !bytes.contains("38;2"),
        "the pen is close enough: {bytes:?}"
    );
}

#[test]
fn spinning_cube_bytes_are_a_fraction_of_a_full_redraw() {
    use cellrast::cli::SceneArgs;
    use cellrast::config::{Env, resolve};
    use cellrast::pipeline::Renderer;
    let args = SceneArgs {
        blit: Some(cellrast::cells::blit::Blit::Half),
        color: Some(cellrast::cli::ColorChoice::Truecolor),
        rotate: Some([25.0, 0.0, 0.0]),
        ..SceneArgs::default()
    };
    let r = resolve(&args, &Env::default(), true).unwrap();
    let mut renderer = Renderer::new(100, 30, &r.opts).unwrap();
    let mut enc = DiffEncoder::new(ColorMode::Truecolor, 0);
    let (mut diff, mut naive) = (0usize, 0usize);
    for i in 0..60 {
        renderer
            .render(&r.scene, &r.meshes, i as f32 / 60.0, &r.opts)
            .unwrap();
        let g = renderer.grid();
        let n = enc.encode(g).len();
        if i > 0 {
            diff += n;
            naive += full_redraw_bytes(g, ColorMode::Truecolor);
        }
    }
    assert!(
        diff * 4 < naive,
        "diff {diff} B vs naive {naive} B over 59 frames"
    );
}

/// The figures for the README: bytes per frame of the spinning cube at
/// 200×60 half blocks, truecolor, 120 frames, against a naive redraw.
/// `cargo test --release -- --ignored bytes_per_frame_report --nocapture`
#[test]
#[ignore = "a report, not a check; run by hand"]
fn bytes_per_frame_report() {
    use cellrast::cli::SceneArgs;
    use cellrast::config::{Env, resolve};
    use cellrast::pipeline::Renderer;
    use cellrast::shade::Shading;
    for shading in [Shading::Phong, Shading::Flat] {
        for tolerance in [0u8, 2] {
            let args = SceneArgs {
                blit: Some(cellrast::cells::blit::Blit::Half),
                color: Some(cellrast::cli::ColorChoice::Truecolor),
                shading: Some(shading),
                rotate: Some([25.0, 0.0, 0.0]),
                ..SceneArgs::default()
            };
            let r = resolve(&args, &Env::default(), true).unwrap();
            let mut renderer = Renderer::new(200, 59, &r.opts).unwrap();
            let mut enc = DiffEncoder::new(ColorMode::Truecolor, tolerance);
            let (mut diff, mut naive, mut t) = (0usize, 0usize, std::time::Duration::ZERO);
            for i in 0..121 {
                renderer
                    .render(&r.scene, &r.meshes, i as f32 / 60.0, &r.opts)
                    .unwrap();
                let g = renderer.grid();
                let t0 = std::time::Instant::now();
                let n = enc.encode(g).len();
                t += t0.elapsed();
                if i > 0 {
                    diff += n;
                    naive += full_redraw_bytes(g, ColorMode::Truecolor);
                }
            }
            println!(
                "{shading:?} tolerance {tolerance}: {:.0} B/frame vs naive {:.0} B/frame = 1/{:.1}; encode {:.3} ms/frame",
                diff as f64 / 120.0,
                naive as f64 / 120.0,
                naive as f64 / diff as f64,
                t.as_secs_f64() * 1e3 / 121.0
            );
        }
    }
}

#[test]
fn render_records_an_asciicast_that_replays_to_the_frames() {
    let dir = crate::common::temp_dir("cast");
    let cast = dir.join("cube.cast");
    let text = crate::common::stdout_ok(&[
        "render",
        "--size",
        "30x10",
        "--frames",
        "4",
        "--fps",
        "8",
        "--color",
        "256",
        "--record",
        cast.to_str().unwrap(),
    ]);
    let lines: Vec<serde_json::Value> = std::fs::read_to_string(&cast)
        .unwrap()
        .lines()
        .map(|l| serde_json::from_str(l).unwrap())
        .collect();
    assert_eq!(lines[0]["version"], 2);
    assert_eq!(
        (lines[0]["width"].as_u64(), lines[0]["height"].as_u64()),
        (Some(30), Some(10))
    );
    assert_eq!(lines.len(), 5, "a header and one event per frame");
    let mut vt = Vt::new(30, 10);
    vt.in_alt = true;
    for (k, e) in lines[1..].iter().enumerate() {
        assert!(
            (e[0].as_f64().unwrap() - k as f64 / 8.0).abs() < 1e-9,
            "frame clock times"
        );
        assert_eq!(e[1], "o");
        vt.feed(e[2].as_str().unwrap().as_bytes());
    }
    // The last replayed screen shows the last text frame's glyphs.
    let last = text.split("\u{c}\n").last().unwrap();
    assert_eq!(vt.alt.lines().join("\n") + "\n", last);
}

/// `--record` onto a file the run reads (the scene, an OBJ it names,
/// through a link or another spelling of the path) would destroy it:
/// refused before anything is written, exit 2, naming both; a recording
/// that cannot be written names its file and exits 1.
#[test]
fn a_recording_never_overwrites_an_input_and_names_its_file() {
    let dir = crate::common::temp_dir("cast-inputs");
    let obj = crate::common::temp("cast-inputs", "tri.obj", "v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n");
    let scene = crate::common::temp("cast-inputs", "s.toml", "[[object]]\nmesh = \"tri.obj\"\n");
    let link = dir.join("link.cast");
    let _ = std::fs::remove_file(&link);
    std::os::unix::fs::symlink(&obj, &link).unwrap();
    let dotted = dir.join(".").join("s.toml");
    for (args, input) in [
        (vec!["--scene", scene.to_str().unwrap()], &scene),
        (vec!["--scene", scene.to_str().unwrap()], &obj),
        (vec!["--mesh", obj.to_str().unwrap()], &link),
        (vec!["--scene", scene.to_str().unwrap()], &dotted),
    ] {
        let before = std::fs::read(input).unwrap();
        let mut all = vec!["render", "--size", "8x4"];
        all.extend(&args);
        all.extend(["--record", input.to_str().unwrap()]);
        let out = crate::common::run(&all);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{all:?}: {err}");
        assert!(err.contains("is an input of this run"), "{err}");
        assert_eq!(std::fs::read(input).unwrap(), before, "{input:?} untouched");
    }
    let out = crate::common::run(&["render", "--size", "8x4", "--record", "/dev/full"]);
    let err = String::from_utf8_lossy(&out.stderr);
    assert_eq!(out.status.code(), Some(1), "{err}");
    assert!(err.contains("writing recording /dev/full"), "{err}");
}
