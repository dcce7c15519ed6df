//! `cellrast bench` and the reference renderer.

use cellrast::bench::{self, Effort};
use cellrast::cells::blit::Blit;
use cellrast::pipeline::{RenderOptions, Renderer};
use cellrast::raster::RasterMode;
use cellrast::reference;
use cellrast::shade::Shading;

use crate::common::{run, stdout_ok};

#[test]
fn quick_bench_json_has_every_setting_with_its_figures() {
    let out = stdout_ok(&["bench", "--quick", "--format", "json", "--size", "40x12"]);
    let rows: Vec<serde_json::Value> = serde_json::from_str(out.trim()).expect("one JSON array");
    assert_eq!(rows.len(), 3 * 2 * 3 * 3, "3 scenes × raster × shading × aa");
    for r in &rows {
        for k in [
            "scene",
            "raster",
            "shading",
            "aa",
            "ms_per_frame",
            "luma_mae",
            "luma_max",
            "glyph_mismatch",
        ] {
            assert!(!r[k].is_null(), "{k} in {r}");
        }
        let g = r["glyph_mismatch"].as_f64().unwrap();
        assert!((0.0..=1.0).contains(&g));
        assert!(r["ms_per_frame"].as_f64().unwrap() > 0.0);
    }
    // Every scene has a Pareto front, and its cheapest setting is on it:
    // of the settings that tie for the least time (medians of a clock's
    // ticks can be equal at this size), the one with the least error is.
    for scene in ["cube", "sphere", "torus"] {
        let of: Vec<&serde_json::Value> = rows.iter().filter(|r| r["scene"] == scene).collect();
        let ms = |r: &serde_json::Value| r["ms_per_frame"].as_f64().unwrap();
        let least = of.iter().map(|r| ms(r)).fold(f64::INFINITY, f64::min);
        let cheapest: Vec<_> = of.iter().filter(|r| ms(r) == least).collect();
        assert!(!cheapest.is_empty(), "{scene}");
        assert!(
            cheapest.iter().any(|r| r["pareto"] == true),
            "{scene}: {cheapest:?}"
        );
    }
}

#[test]
fn quick_bench_table_and_csv() {
    let t = stdout_ok(&["bench", "--quick", "--size", "30x10", "--mesh", "sphere:8x4"]);
    assert!(t.contains("Pareto front:") && t.contains("ms/frame (log)"), "{t}");
    let c = stdout_ok(&[
        "bench", "--quick", "--size", "30x10", "--mesh", "cube", "--format", "csv",
    ]);
    let lines: Vec<&str> = c.lines().collect();
    assert!(lines[0].starts_with("scene,raster,shading,aa,ms_per_frame,luma_mae,luma_max,glyph_mismatch"));
    assert_eq!(lines.len(), 1 + 18);
}

/// `--raster`, `--shading` and `--aa` hold the grid's axes at one value
/// each (they were silently ignored); wireframe has nothing to measure.
#[test]
fn the_grids_axes_are_held_by_their_flags() {
    let csv = |extra: &[&str]| {
        let mut a = vec![
            "bench", "--quick", "--size", "30x10", "--mesh", "cube", "--format", "csv",
        ];
        a.extend_from_slice(extra);
        stdout_ok(&a)
            .lines()
            .skip(1)
            .map(String::from)
            .collect::<Vec<_>>()
    };
    let flat = csv(&["--shading", "flat", "--raster", "exact"]);
    assert_eq!(flat.len(), 3);
    assert!(flat.iter().all(|l| l.contains(",exact,flat,")), "{flat:?}");
    let aa2 = csv(&["--aa", "2"]);
    assert_eq!(aa2.len(), 6);
    assert!(aa2.iter().all(|l| l.split(',').nth(3) == Some("2")), "{aa2:?}");
    let out = run(&["bench", "--quick", "--shading", "wireframe"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("wireframe"));
    // Overdraw cells count fragments: no shading error to rank.
    let out = run(&["bench", "--quick", "--blit", "overdraw"]);
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("overdraw"));
}

#[test]
fn one_setup_reports_render_and_encode_separately() {
    let out = stdout_ok(&[
        "bench",
        "--mesh",
        "torus:16x8",
        "--size",
        "40x12",
        "--blit",
        "half",
        "--frames",
        "5",
        "--format",
        "json",
    ]);
    let v: serde_json::Value = serde_json::from_str(out.trim()).unwrap();
    assert!(v["ms_per_frame"].as_f64().unwrap() > 0.0);
    assert!(v["encode_ms_per_frame"].as_f64().unwrap() > 0.0);
    // The CPU-time pass: a positive mean on Linux, null where the kernel
    // does not report a thread's run time.
    match v["render_cpu_ms_per_frame"].as_f64() {
        Some(ms) => assert!(ms > 0.0),
        None => assert!(v["render_cpu_ms_per_frame"].is_null() && !cfg!(target_os = "linux")),
    }
    assert_eq!(v["triangles"], 256);
    // Figures with six decimals at most, not 0.020400000000000001.
    for (k, x) in v.as_object().unwrap() {
        if let Some(f) = x.as_f64() {
            let text = x.to_string();
            let decimals = text.split('.').nth(1).map_or(0, str::len);
            assert!(decimals <= 6 && ((f * 1e6).round() / 1e6) == f, "{k}: {text}");
        }
    }
    assert_eq!(run(&["bench", "--frames", "0"]).status.code(), Some(2));
    let one = stdout_ok(&["bench", "--mesh", "cube", "--size", "20x6", "--frames", "1"]);
    assert!(
        one.starts_with("20x6 cells, 12 triangles, 1 frame (single thread)"),
        "{one}"
    );
    // Each figure on its own labelled line, the two render times told apart.
    for label in [
        "  render  ",
        "  render CPU ",
        "  encode ",
        "  bytes ",
        "  culled whole ",
    ] {
        assert_eq!(
            one.lines().filter(|l| l.starts_with(label)).count(),
            1,
            "{label:?} in\n{one}"
        );
    }
}

#[test]
fn the_reference_agrees_with_high_quality_and_ranks_the_settings() {
    let scenes = bench::builtin_scenes().unwrap();
    let sphere = &scenes[1];
    let (w, h) = (40, 14);
    let base = RenderOptions::default();
    let reference = reference::render(
        &sphere.scene,
        &sphere.meshes,
        0.0,
        &base,
        w,
        h,
        reference::SAMPLES,
    )
    .unwrap();
    let err = |shading, aa| {
        let o = RenderOptions {
            shading,
            aa,
            raster: RasterMode::Exact,
            ..base.clone()
        };
        let mut r = Renderer::new(w, h, &o).unwrap();
        r.render(&sphere.scene, &sphere.meshes, 0.0, &o).unwrap();
        reference::compare(r.grid(), &reference)
    };
    let best = err(Shading::Phong, 4);
    assert!(best.glyph_mismatch < 0.03 && best.luma_mae < 0.002, "{best:?}");
    // On a coarse sphere, per-sample Phong is closer than Gouraud, and
    // Gouraud than flat; more samples are closer than fewer.
    let (p, g, f) = (
        err(Shading::Phong, 1),
        err(Shading::Gouraud, 1),
        err(Shading::Flat, 1),
    );
    assert!(
        p.luma_mae < g.luma_mae && g.luma_mae < f.luma_mae,
        "{p:?} {g:?} {f:?}"
    );
    assert!(best.luma_mae < p.luma_mae);
    // The reference is not the pipeline: it differs from every setting.
    assert!(best.luma_mae > 0.0);
}

#[test]
fn pareto_marking() {
    use cellrast::bench::{Ranking, Row, mark_pareto};
    let row = |ms, g, luma| Row {
        scene: "s".into(),
        raster: RasterMode::Exact,
        shading: Shading::Phong,
        aa: 1,
        ms_per_frame: ms,
        luma_mae: luma,
        luma_max: 0.0,
        glyph_mismatch: g,
        pareto: false,
    };
    let front = |ranking| {
        // Glyphs rank 1, 2, 4 on the front; luma ranks 1, 3, 4 (the second
        // has fewer glyphs wrong than the first but more luma error).
        let mut rows = vec![
            row(1.0, 0.5, 0.5),
            row(2.0, 0.2, 0.6),
            row(3.0, 0.3, 0.2),
            row(4.0, 0.1, 0.1),
        ];
        mark_pareto(&mut rows, ranking);
        rows.iter().map(|r| r.pareto).collect::<Vec<bool>>()
    };
    assert_eq!(front(Ranking::Glyphs), [true, true, false, true]);
    assert_eq!(front(Ranking::Luma), [true, false, true, true]);
    assert_eq!(Ranking::for_blit(Blit::Ramp), Ranking::Glyphs);
    assert_eq!(Ranking::for_blit(Blit::Half), Ranking::Luma);
    assert_eq!(Ranking::for_blit(Blit::Braille), Ranking::Luma);
    let _ = Effort::QUICK;
}
