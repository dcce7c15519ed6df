//! Command-line flags as clap parses them. Nothing here reads the
//! environment: [`crate::config`] resolves these raw flags against it.

use std::path::PathBuf;

use clap::{Args, Parser, Subcommand};

use crate::bench::report::BenchFormat;
use crate::cells::blit::Blit;
use crate::demo::Demo;
use crate::encode::Format;
use crate::plan::Force;
use crate::raster::RasterMode;
use crate::shade::{Shading, Terms};

/// A 3D software rasterizer whose framebuffer is your terminal.
#[derive(Debug, Parser)]
#[command(name = "cellrast", version, about, args_conflicts_with_subcommands = true)]
pub struct Cli {
    /// What to do; without one, `spin`.
    #[command(subcommand)]
    pub command: Option<Command>,
    /// Options of `spin` when no subcommand is named.
    #[command(flatten)]
    pub spin: SpinArgs,
}

/// The subcommands.
#[derive(Debug, Subcommand)]
pub enum Command {
    /// The interactive spinning cube (the default).
    Spin(SpinArgs),
    /// Headless frames to stdout: text, ANSI or JSON lines.
    Render(RenderArgs),
    /// Reproduce one of the report's figures.
    Demo(DemoArgs),
    /// What accuracy costs in time: the raster × shading × aa grid, or one
    /// setup timed with --frames.
    Bench(BenchArgs),
}

/// `cellrast bench`.
#[derive(Debug, Args, Clone)]
pub struct BenchArgs {
    /// The scene (grid mode: replaces the built-in scenes) and settings
    /// (grid mode: `--raster`, `--shading` and `--aa` each hold one axis of
    /// the grid at that value).
    #[command(flatten)]
    pub scene: SceneArgs,
    /// A short run: 40 timed frames a setting, one error time (about a
    /// second at the default size; the reference ray cast grows with
    /// --size and the mesh).
    #[arg(long, conflicts_with = "frames")]
    pub quick: bool,
    /// Output format.
    #[arg(long, value_enum, default_value_t = BenchFormat::Table)]
    pub format: BenchFormat,
    /// Grid size in cells, WxH.
    #[arg(long, value_parser = parse_size, default_value = "80x24")]
    pub size: (u32, u32),
    /// Time this one setup over N frames instead of running the grid.
    #[arg(long, allow_negative_numbers = true)]
    pub frames: Option<u32>,
}

/// What to draw and how: shared by `spin`, `render` and `bench`.
#[derive(Debug, Args, Clone, Default)]
pub struct SceneArgs {
    /// A scene file (TOML); without it, the classic cube.
    #[arg(long, value_name = "FILE.toml")]
    pub scene: Option<PathBuf>,
    /// Replace the scene's objects by one mesh: cube, sphere[:SxT],
    /// torus[:MxN] or PATH.obj.
    // The brackets are `--help` text, not links: escaped, they would show.
    #[allow(rustdoc::broken_intra_doc_links)]
    #[arg(long)]
    pub mesh: Option<String>,
    /// Where lighting is evaluated.
    #[arg(long, value_enum)]
    pub shading: Option<Shading>,
    /// Terms of the Phong model: a subset of ambient,diffuse,specular, or none.
    #[arg(long, value_parser = Terms::parse)]
    pub terms: Option<Terms>,
    /// Triangle rasterizer.
    #[arg(long, value_enum)]
    pub raster: Option<RasterMode>,
    /// N×N samples per sample position, averaged (1, 2 or 4).
    #[arg(long, allow_negative_numbers = true, value_parser = parse_aa)]
    pub aa: Option<u32>,
    /// How samples become cells.
    #[arg(long, value_enum)]
    pub blit: Option<Blit>,
    /// Glyph ramp for the ramp blitter, darkest first.
    #[arg(long)]
    pub ramp: Option<String>,
    /// Colour output: auto, truecolor, 256, 16 or none.
    #[arg(long, value_enum)]
    pub color: Option<ColorChoice>,
    /// Cell height / width of your terminal's font.
    #[arg(long, allow_negative_numbers = true)]
    pub cell_aspect: Option<f32>,
    /// Extra rotation of the objects, degrees X,Y,Z (applied X then Y then Z).
    #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true, value_name = "X,Y,Z")]
    pub rotate: Option<[f32; 3]>,
    /// Look along this direction through the origin, orthographically.
    #[arg(long, value_parser = parse_vec3, allow_hyphen_values = true, value_name = "X,Y,Z")]
    pub view_dir: Option<[f32; 3]>,
    /// Draw the culled triangles' edges (red, `·`) over the frame.
    #[arg(long)]
    pub show_culled: bool,
    /// Compute effects the plan would skip (to measure what skipping
    /// saves): a subset of depth,geometry,attenuation,terms.
    #[arg(long, value_parser = parse_force, value_name = "EFFECTS")]
    pub force: Option<Force>,
}

/// Parse `--force depth,geometry,attenuation,terms`.
pub fn parse_force(s: &str) -> Result<Force, String> {
    let mut f = Force::default();
    for w in s.split(',').map(str::trim) {
        match w {
            "depth" => f.depth_test = true,
            "geometry" => f.per_sample_geometry = true,
            "attenuation" => f.attenuation = true,
            "terms" => f.zero_terms = true,
            _ => {
                return Err(format!(
                    "expected a subset of depth,geometry,attenuation,terms, got {w:?}"
                ));
            }
        }
    }
    Ok(f)
}

/// `cellrast spin`.
#[derive(Debug, Args, Clone, Default)]
pub struct SpinArgs {
    /// The scene and how to draw it.
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Frames per second.
    #[arg(long, default_value_t = 60.0, allow_negative_numbers = true)]
    pub fps: f32,
    /// Record the session as asciicast v2.
    #[arg(long, value_name = "FILE.cast")]
    pub record: Option<PathBuf>,
}

/// `cellrast render`.
#[derive(Debug, Args, Clone)]
pub struct RenderArgs {
    /// The scene and how to draw it.
    #[command(flatten)]
    pub scene: SceneArgs,
    /// Grid size in cells, WxH.
    #[arg(long, value_parser = parse_size, default_value = "80x24")]
    pub size: (u32, u32),
    /// Number of frames; frame i is drawn at time i / fps.
    #[arg(long, default_value_t = 1, allow_negative_numbers = true)]
    pub frames: u32,
    /// Animation frames per second (sets the time step between frames).
    #[arg(long, default_value_t = 30.0, allow_negative_numbers = true)]
    pub fps: f32,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
    /// Print the effect plan (stage: on/off and why) to stderr.
    #[arg(long)]
    pub explain: bool,
    /// Also record the frames as asciicast v2 (the bytes the interactive
    /// encoder would send a terminal of this size).
    #[arg(long, value_name = "FILE.cast")]
    pub record: Option<PathBuf>,
}

/// `cellrast demo NAME`.
#[derive(Debug, Args, Clone)]
pub struct DemoArgs {
    /// Which figure.
    #[arg(value_enum)]
    pub name: Demo,
    /// Grid size in cells, WxH (default: the terminal, or 80x24). An
    /// explicit size stretches the 2D figures to fill it.
    #[arg(long, value_parser = parse_size)]
    pub size: Option<(u32, u32)>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
    /// Colour output: auto, truecolor, 256, 16 or none.
    #[arg(long, value_enum, default_value_t = ColorChoice::Auto)]
    pub color: ColorChoice,
    /// Cell height / width of your terminal's font.
    #[arg(long, default_value_t = 2.0, allow_negative_numbers = true)]
    pub cell_aspect: f32,
}

/// `--color`.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, clap::ValueEnum)]
pub enum ColorChoice {
    /// Decide from the environment.
    #[default]
    Auto,
    /// 24-bit colour.
    Truecolor,
    /// The xterm 256-colour palette.
    #[value(name = "256")]
    C256,
    /// The 16 ANSI colours.
    #[value(name = "16")]
    C16,
    /// Glyphs only.
    None,
}

/// Parse `X,Y,Z` (finite numbers).
pub fn parse_vec3(s: &str) -> Result<[f32; 3], String> {
    let err = || format!("expected three finite numbers X,Y,Z, got {s:?}");
    let v: Vec<f32> = s
        .split(',')
        .map(|p| p.trim().parse::<f32>().map_err(|_| err()))
        .collect::<Result<_, _>>()?;
    match v.as_slice() {
        [x, y, z] if v.iter().all(|c| c.is_finite()) => Ok([*x, *y, *z]),
        _ => Err(err()),
    }
}

/// Parse `WxH` (each at least 1).
pub fn parse_size(s: &str) -> Result<(u32, u32), String> {
    parse_dims(s).map_err(|e| match e {
        DimsError::Malformed => format!("expected WxH with whole numbers ≥ 1, like 80x24, got {s:?}"),
        DimsError::TooLarge => format!(
            "{s:?} is too large: a grid is at most {} samples a side",
            crate::target::MAX_SIDE
        ),
    })
}

/// Why `AxB` is not two whole numbers ≥ 1.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum DimsError {
    /// Not of that form, or a zero.
    Malformed,
    /// A number past `u32`.
    TooLarge,
}

/// The message for a mesh's segment count past `u32` (a grid size names
/// the grid's own limit: [`parse_size`]).
#[must_use]
pub fn too_large(s: &str) -> String {
    format!("{s:?} is too large (at most {} each)", u32::MAX)
}

/// `AxB` (or `AXB`) as two whole numbers ≥ 1: a grid size, a mesh's
/// segment counts.
pub fn parse_dims(s: &str) -> Result<(u32, u32), DimsError> {
    let (w, h) = s.split_once(['x', 'X']).ok_or(DimsError::Malformed)?;
    let number = |t: &str| {
        t.trim().parse::<u32>().map_err(|e| match e.kind() {
            std::num::IntErrorKind::PosOverflow => DimsError::TooLarge,
            _ => DimsError::Malformed,
        })
    };
    match (number(w)?, number(h)?) {
        (0, _) | (_, 0) => Err(DimsError::Malformed),
        dims => Ok(dims),
    }
}

/// `--aa`: what [`crate::config::check_aa`] takes, with its message for
/// every other value, a number or not (clap's own said "-1 is not in
/// 0..=4294967295" for a negative one).
fn parse_aa(s: &str) -> Result<u32, String> {
    s.trim()
        .parse::<u32>()
        .ok()
        .and_then(|n| crate::config::check_aa(n).ok())
        .ok_or_else(|| crate::config::aa_why(s))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn sizes_parse_and_zero_is_refused() {
        assert_eq!(parse_size("80x24"), Ok((80, 24)));
        assert_eq!(parse_size("302X252"), Ok((302, 252)));
        assert!(parse_size("0x0").is_err());
        assert!(parse_size("80").is_err());
        assert!(parse_size("ax3").is_err());
        assert!(parse_size("-1x3").is_err());
    }

    #[test]
    fn aa_takes_one_two_or_four_and_says_so_otherwise() {
        assert_eq!(parse_aa("2"), Ok(2));
        for bad in ["-1", "3", "0", "x", "4294967296"] {
            assert_eq!(parse_aa(bad), Err(format!("must be 1, 2 or 4, got {bad}")));
        }
    }

    #[test]
    fn no_subcommand_means_spin() {
        let cli = Cli::try_parse_from(["cellrast", "--cell-aspect", "2.5"]).unwrap();
        assert!(cli.command.is_none());
        assert_eq!(cli.spin.scene.cell_aspect, Some(2.5));
    }

    #[test]
    fn vectors_parse_and_non_finite_is_refused() {
        assert_eq!(parse_vec3("0.5,-0.5,-1"), Ok([0.5, -0.5, -1.0]));
        assert!(parse_vec3("1,2").is_err());
        assert!(parse_vec3("1,2,nan").is_err());
        assert!(parse_vec3("1,2,inf").is_err());
        let cli = Cli::try_parse_from(["cellrast", "render", "--rotate", "-30,20,0"]).unwrap();
        let Some(Command::Render(r)) = cli.command else {
            panic!()
        };
        assert_eq!(r.scene.rotate, Some([-30.0, 20.0, 0.0]));
    }
}
