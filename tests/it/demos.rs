//! The report's figures, as the user prints them.

use std::collections::HashSet;

use cellrast::raster::bresenham;
use glam::IVec2;

use crate::common::{golden, stdout_ok};

fn cells_with(frame: &str, glyph: char) -> HashSet<(i32, i32)> {
    let mut s = HashSet::new();
    for (row, line) in frame.lines().enumerate() {
        for (col, ch) in line.chars().enumerate() {
            if ch == glyph {
                s.insert((col as i32, row as i32));
            }
        }
    }
    s
}

#[test]
fn bresenham_triangle_at_full_size_is_the_reports_pixels() {
    let out = stdout_ok(&["demo", "bresenham-triangle", "--size", "302x252"]);
    assert_eq!(out.lines().count(), 252);
    assert!(out.lines().all(|l| l.chars().count() == 302));
    // The report's triangle in pixel space, y up: row = 251 − y.
    let v = [IVec2::new(151, 251), IVec2::new(301, 51), IVec2::new(1, 1)];
    let mut expected = HashSet::new();
    for k in 0..3 {
        for p in bresenham(v[k], v[(k + 1) % 3]) {
            expected.insert((p.x, 251 - p.y));
        }
    }
    assert_eq!(cells_with(&out, '@'), expected);
    assert!(expected.contains(&(151, 0)) && expected.contains(&(301, 200)) && expected.contains(&(1, 250)));
}

#[test]
fn scanline_triangle_at_full_size_fills_between_the_edges() {
    let out = stdout_ok(&["demo", "scanline-triangle", "--size", "302x252"]);
    let filled = cells_with(&out, '+');
    // Every row from the lowest to the highest vertex has one run, from the
    // leftmost to the rightmost edge pixel.
    for row in 0..=250 {
        let xs: Vec<i32> = filled.iter().filter(|p| p.1 == row).map(|p| p.0).collect();
        let (lo, hi) = (*xs.iter().min().unwrap(), *xs.iter().max().unwrap());
        assert_eq!(xs.len() as i32, hi - lo + 1, "row {row} is one run");
    }
    assert!(filled.contains(&(151, 0)) && filled.contains(&(301, 200)) && filled.contains(&(1, 250)));
    assert!(!cells_with(&out, '+').iter().any(|p| p.1 == 251));
}

#[test]
fn small_demo_frames() {
    golden(
        "bresenham-triangle-31x14.txt",
        &stdout_ok(&["demo", "bresenham-triangle", "--size", "31x14"]),
    );
    golden(
        "scanline-triangle-31x14.txt",
        &stdout_ok(&["demo", "scanline-triangle", "--size", "31x14"]),
    );
    golden(
        "fill-rules-60x16.txt",
        &stdout_ok(&["demo", "fill-rules", "--size", "60x16"]),
    );
}

#[test]
fn fill_rules_shows_doubled_edges_only_for_scanline() {
    let out = stdout_ok(&["demo", "fill-rules", "--size", "80x24"]);
    let lines: Vec<&str> = out.lines().collect();
    let sep = lines[1].chars().position(|c| c == '│').expect("a separator");
    let (mut left, mut right) = (0, 0);
    for l in &lines[1..lines.len() - 1] {
        for (i, c) in l.chars().enumerate() {
            if c.is_ascii_digit() && c != '1' {
                if i < sep { left += 1 } else { right += 1 }
            }
        }
    }
    assert!(left > 10, "the scanline fan doubles its spokes ({left} cells)");
    assert_eq!(right, 0, "the exact fan covers every sample once");
    assert!(
        lines
            .last()
            .unwrap()
            .contains(&format!("{left} cells hit 2+ times"))
    );
}

#[test]
fn demo_without_size_off_a_terminal_is_80x24_and_keeps_its_shape() {
    let out = stdout_ok(&["demo", "bresenham-triangle"]);
    assert_eq!(out.lines().count(), 24);
    let at = cells_with(&out, '@');
    let (x0, x1) = (
        at.iter().map(|p| p.0).min().unwrap(),
        at.iter().map(|p| p.0).max().unwrap(),
    );
    let (y0, y1) = (
        at.iter().map(|p| p.1).min().unwrap(),
        at.iter().map(|p| p.1).max().unwrap(),
    );
    // Width / (height · cell aspect 2) ≈ the report's 301 / 251.
    let shape = (x1 - x0) as f32 / ((y1 - y0) as f32 * 2.0);
    assert!((shape - 301.0 / 251.0).abs() < 0.1, "shape {shape}");
}

fn demo_json(name: &str) -> serde_json::Value {
    let out = stdout_ok(&["demo", name, "--size", "90x24", "--format", "json"]);
    serde_json::from_str(out.lines().next().unwrap()).expect("a JSON frame")
}

/// A figure of panels carries each panel's stats and plan (DESIGN §6:
/// every frame says what its pipeline did), and at the top their sums and
/// the effects any panel ran; a 2D figure has no pass to report.
#[test]
fn demo_json_frames_carry_their_panels_stats_and_plans() {
    let culled = demo_json("cube-culled");
    let text = stdout_ok(&["demo", "cube-culled", "--size", "90x24"]);
    let panels = culled["panels"].as_array().expect("panels");
    assert_eq!(panels.len(), 3);
    let sum = |k: &str| {
        panels
            .iter()
            .map(|p| p["stats"][k].as_u64().unwrap())
            .sum::<u64>()
    };
    for k in ["triangles", "culled", "drawn", "samples_shaded"] {
        assert_eq!(culled["stats"][k].as_u64(), Some(sum(k)), "stats.{k}");
    }
    assert_eq!(sum("triangles"), 36);
    for p in panels {
        let (d, c) = (&p["stats"]["drawn"], &p["stats"]["culled"]);
        assert!(
            text.contains(&format!("{d} drawn, {c} culled")),
            "{d}, {c} in\n{text}"
        );
    }
    assert!(culled["counters"]["samples_shaded"].as_u64().unwrap() > 0);

    let terms = demo_json("phong-terms");
    let panels = terms["panels"].as_array().expect("panels");
    assert_eq!(panels.len(), 6);
    let plan = |p: &serde_json::Value, k: &str| p["plan"][k].as_bool().unwrap();
    assert!(plan(&panels[0], "ambient") && !plan(&panels[0], "diffuse"));
    assert!(!plan(&panels[0], "specular") && plan(&panels[2], "specular"));
    assert!(plan(&terms, "ambient") && plan(&terms, "diffuse") && plan(&terms, "specular"));

    let visibility = demo_json("cube-visibility");
    assert_eq!(visibility["stats"]["triangles"], 12);
    assert!(visibility.get("panels").is_none(), "one pass, no panels");

    let lines = demo_json("bresenham-triangle");
    assert_eq!(lines["stats"]["triangles"], 0);
    // Every key DESIGN §6 lists is there, off, as in any other frame.
    let keys = visibility["plan"].as_object().unwrap();
    let plan2d = lines["plan"].as_object().unwrap();
    assert_eq!(plan2d.keys().collect::<Vec<_>>(), keys.keys().collect::<Vec<_>>());
    assert!(plan2d.values().all(|v| v == false), "{plan2d:?}");
    for k in ["depth_test", "specular", "diffuse", "attenuation"] {
        assert!(plan2d.contains_key(k), "{k}");
    }
}

/// Narrow figures shorten their labels instead of running them into each
/// other ("6 draw6 draw6 draw", "Gouraud (per vertePhong (per sample)").
#[test]
fn narrow_figures_keep_their_labels_apart() {
    let out = stdout_ok(&["demo", "cube-culled", "--size", "20x8"]);
    let last = out.lines().last().unwrap();
    assert_eq!(
        last.split_whitespace().collect::<Vec<_>>(),
        ["6/6", "6/6", "6/6"],
        "{last:?}"
    );
    // The light demos drop their labels' "(…)" where it does not fit.
    let out = stdout_ok(&["demo", "gouraud-vs-phong", "--size", "36x8"]);
    let last = out.lines().last().unwrap();
    assert_eq!(
        last.split_whitespace().collect::<Vec<_>>(),
        ["Gouraud", "Phong"],
        "{last:?}"
    );
}
