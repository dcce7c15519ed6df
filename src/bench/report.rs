//! The bench report: a table sorted by time, a scatter plot of error
//! against time with the Pareto front, the plan's savings; or CSV / JSON.
//!
//! Input: a [`Report`] or a [`Single`]. Output: text.

use std::fmt::Write;

use super::{Ranking, Report, Row, Single};

/// Output format of `cellrast bench`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum BenchFormat {
    /// Tables and plots for people.
    #[default]
    Table,
    /// One row per setting.
    Csv,
    /// One array of rows (or one object for a single setup).
    Json,
}

/// Width and height of the scatter plot.
const PLOT: (usize, usize) = (60, 14);

fn label(r: &Row) -> String {
    format!("{} {} aa{}", r.raster.name(), r.shading.name(), r.aa)
}

/// The plot glyph of a row: shading initial, upper case for exact.
fn mark(r: &Row) -> char {
    let c = r.shading.name().chars().next().unwrap_or('?');
    if r.raster == crate::raster::RasterMode::Exact {
        c.to_ascii_uppercase()
    } else {
        c
    }
}

/// The table and plot for people.
#[must_use]
pub fn table(rep: &Report) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "cellrast bench — {}x{} cells, {} blitter, single thread; error against a 16×16-sample f64 ray-cast reference",
        rep.size.0,
        rep.size.1,
        rep.blit.name()
    );
    let ranking = Ranking::for_blit(rep.blit);
    if ranking == Ranking::Luma {
        let _ = writeln!(
            s,
            "({} glyphs show only coverage, so the front and the plot rank by luma MAE)",
            rep.blit.name()
        );
    }
    let mut scenes: Vec<&str> = rep.rows.iter().map(|r| r.scene.as_str()).collect();
    scenes.dedup();
    for scene in scenes {
        let mut rows: Vec<&Row> = rep.rows.iter().filter(|r| r.scene == scene).collect();
        rows.sort_by(|a, b| a.ms_per_frame.total_cmp(&b.ms_per_frame));
        let cheapest = rows.first().map_or(1.0, |r| r.ms_per_frame).max(1e-9);
        let _ = writeln!(s, "\nscene: {scene}");
        let _ = writeln!(
            s,
            "  {:<24} {:>9} {:>7} {:>9} {:>9} {:>9}  pareto",
            "setting", "ms/frame", "time", "luma MAE", "luma max", "glyphs ≠"
        );
        for r in &rows {
            let _ = writeln!(
                s,
                "  {:<24} {:>9.3} {:>6.1}× {:>9.4} {:>9.3} {:>8.1}%  {}",
                label(r),
                r.ms_per_frame,
                r.ms_per_frame / cheapest,
                r.luma_mae,
                r.luma_max,
                r.glyph_mismatch * 100.0,
                if r.pareto { "◆" } else { "" }
            );
        }
        s.push_str(&plot(&rows, ranking));
        let front: Vec<String> = rows.iter().filter(|r| r.pareto).map(|r| label(r)).collect();
        let _ = writeln!(s, "  Pareto front: {}", front.join(", "));
    }
    if !rep.savings.is_empty() {
        let _ = writeln!(
            s,
            "\nwhat the effect plan saves ({}x{} cells, half blocks; effect forced on vs planned off):",
            super::SAVINGS_SIZE.0,
            super::SAVINGS_SIZE.1
        );
        for v in &rep.savings {
            let _ = writeln!(
                s,
                "  {:<8} {:<24} planned {:>7.3} ms   forced {:>7.3} ms   ({:+.0}%)",
                v.scene,
                v.effect,
                v.planned_ms,
                v.forced_ms,
                (v.forced_ms / v.planned_ms.max(1e-9) - 1.0) * 100.0
            );
        }
    }
    s
}

/// The plot's mark for a cell that two or more settings off the front
/// share (whatever their marks).
const SEVERAL: char = '*';

/// The ranking's error (y: glyph mismatch or luma MAE) against time per
/// frame (x, log scale).
fn plot(rows: &[&Row], ranking: Ranking) -> String {
    let (w, h) = PLOT;
    let (tmin, tmax) = rows.iter().fold((f64::MAX, f64::MIN), |a, r| {
        (a.0.min(r.ms_per_frame), a.1.max(r.ms_per_frame))
    });
    let emax = rows
        .iter()
        .map(|r| ranking.error(r).0)
        .fold(0.0, f64::max)
        .max(1e-6);
    let (lt0, lt1) = (tmin.max(1e-6).ln(), tmax.max(1e-6).ln());
    let mut canvas = vec![vec![' '; w]; h];
    let mut place = |r: &Row| {
        let fx = if lt1 > lt0 {
            (r.ms_per_frame.max(1e-6).ln() - lt0) / (lt1 - lt0)
        } else {
            0.5
        };
        let fy = ranking.error(r).0 / emax;
        let x = ((fx * (w - 1) as f64).round() as usize).min(w - 1);
        let y = h - 1 - ((fy * (h - 1) as f64).round() as usize).min(h - 1);
        let cell = &mut canvas[y][x];
        // Two settings in one cell: `*`, unless one is on the front.
        *cell = match (*cell, r.pareto) {
            (_, true) | ('◆', _) => '◆',
            (' ', false) => mark(r),
            _ => SEVERAL,
        };
    };
    rows.iter().filter(|r| !r.pareto).for_each(|r| place(r));
    rows.iter().filter(|r| r.pareto).for_each(|r| place(r));
    let mut s = String::new();
    // The axes' corners sit in the vertical axis's column (19).
    let _ = match ranking {
        Ranking::Glyphs => writeln!(s, "\n  glyphs ≠ {:>6.1}% ┐", emax * 100.0),
        Ranking::Luma => writeln!(s, "\n  luma MAE {:>7.4} ┐", emax),
    };
    for row in canvas {
        let line: String = row.into_iter().collect();
        let _ = writeln!(s, "                   │{line}");
    }
    let _ = writeln!(
        s,
        "{:>18} └{}",
        if ranking == Ranking::Glyphs { "0%" } else { "0" },
        "─".repeat(w)
    );
    let _ = writeln!(
        s,
        "                    {:<w2$}{:>8.3} ms/frame (log)",
        format!("{tmin:.3}"),
        tmax,
        w2 = w - 8
    );
    let _ = writeln!(
        s,
        "                    f g p = flat gouraud phong (scanline), F G P (exact), ◆ Pareto front, {SEVERAL} several"
    );
    s
}

/// One line per row with a header.
#[must_use]
pub fn csv(rep: &Report) -> String {
    let mut s =
        String::from("scene,raster,shading,aa,ms_per_frame,luma_mae,luma_max,glyph_mismatch,pareto\n");
    for r in &rep.rows {
        let _ = writeln!(
            s,
            "{},{},{},{},{:.4},{:.5},{:.4},{:.4},{}",
            r.scene,
            r.raster.name(),
            r.shading.name(),
            r.aa,
            r.ms_per_frame,
            r.luma_mae,
            r.luma_max,
            r.glyph_mismatch,
            r.pareto
        );
    }
    s
}

/// The rows as one JSON array.
#[must_use]
pub fn json(rep: &Report) -> String {
    let mut s = serde_json::to_string(&rep.rows).unwrap_or_else(|_| "[]".into());
    s.push('\n');
    s
}

/// One setup, for people or machines.
#[must_use]
pub fn single(r: &Single, format: BenchFormat) -> String {
    let cpu = r.render_cpu_ms_per_frame;
    match format {
        BenchFormat::Json => serde_json::to_string(r).unwrap_or_default() + "\n",
        BenchFormat::Csv => format!(
            "width,height,frames,triangles,ms_per_frame,render_cpu_ms_per_frame,encode_ms_per_frame,bytes_per_frame,cluster_culled\n\
             {},{},{},{},{:.4},{},{:.4},{:.0},{:.0}\n",
            r.size.0,
            r.size.1,
            r.frames,
            r.triangles,
            r.ms_per_frame,
            cpu.map_or(String::new(), |c| format!("{c:.4}")),
            r.encode_ms_per_frame,
            r.bytes_per_frame,
            r.cluster_culled
        ),
        BenchFormat::Table => format!(
            "{}x{} cells, {} triangles, {} frame{} (single thread)\n\
             \x20 render       {:>9.3} ms/frame   median wall clock: transform … blit\n{}\
             \x20 encode       {:>9.3} ms/frame   median: the interactive diff encoder\n\
             \x20 bytes        {:>9.0} B/frame    what that encoder would write\n\
             \x20 culled whole {:>9.0} tri/frame  with their cluster (up to 64 neighbours all facing away), before any work per triangle\n",
            r.size.0,
            r.size.1,
            r.triangles,
            r.frames,
            if r.frames == 1 { "" } else { "s" },
            r.ms_per_frame,
            cpu.map_or(String::new(), |c| format!(
                "  render CPU   {c:>9.3} ms/frame   mean of a second pass: the thread's own CPU time, without the host's steal\n"
            )),
            r.encode_ms_per_frame,
            r.bytes_per_frame,
            r.cluster_culled
        ),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::raster::RasterMode;
    use crate::shade::Shading;

    fn row(raster: RasterMode, shading: Shading, ms: f64, glyphs: f64, pareto: bool) -> Row {
        Row {
            scene: "s".into(),
            raster,
            shading,
            aa: 1,
            ms_per_frame: ms,
            luma_mae: 0.0,
            luma_max: 0.0,
            glyph_mismatch: glyphs,
            pareto,
        }
    }

    /// Where each setting lands: the fastest in the first column, the
    /// slowest in the last, the worst on the top row, a perfect one on the
    /// bottom; the axes' corners in the vertical axis's column; two
    /// settings in one cell marked as several.
    #[test]
    fn plot_places_points_on_the_axes_it_draws() {
        let rows = [
            row(RasterMode::Exact, Shading::Flat, 0.01, 0.10, true),
            row(RasterMode::Scanline, Shading::Phong, 1.0, 0.0, false),
            row(RasterMode::Scanline, Shading::Gouraud, 0.1, 0.05, false),
            row(RasterMode::Exact, Shading::Phong, 0.1, 0.05, false),
        ];
        let s = plot(&rows.iter().collect::<Vec<_>>(), Ranking::Glyphs);
        let lines: Vec<Vec<char>> = s.lines().map(|l| l.chars().collect()).collect();
        let at = |c: char| lines.iter().position(|l| l.contains(&c)).unwrap();
        let (top, bottom) = (at('┐'), at('└'));
        let col = |line: usize, c: char| lines[line].iter().position(|&x| x == c).unwrap();
        assert_eq!(col(top, '┐'), 19);
        assert_eq!(col(bottom, '└'), 19);
        assert!((top + 1..bottom).all(|l| col(l, '│') == 19));
        let (w, h) = PLOT;
        assert_eq!(bottom - top - 1, h);
        assert_eq!(col(top + 1, '◆'), 20, "fastest, worst: first column, top row");
        assert_eq!(
            col(bottom - 1, 'p'),
            20 + w - 1,
            "slowest, exact: last column, bottom row"
        );
        let mid = top + 1 + (h - 1) / 2;
        let star = (top + 1..bottom).find(|&l| lines[l].contains(&SEVERAL)).unwrap();
        assert!(star.abs_diff(mid) <= 1, "both middle settings in one cell");
        let marks: String = (top + 1..bottom)
            .flat_map(|l| lines[l][20..].iter().copied())
            .filter(|&c| c != ' ')
            .collect();
        assert_eq!(marks, format!("◆{SEVERAL}p"), "\n{s}");
    }
}
