//! Command-line flags as clap parses them. Nothing here reads the
//! environment: [`crate::config`] resolves these raw flags against it.

use clap::{Args, Parser, Subcommand};

use crate::demo::Demo;
use crate::encode::Format;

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
    /// Reproduce one of the report's figures.
    Demo(DemoArgs),
}

/// `cellrast spin`.
#[derive(Debug, Args, Clone, Default)]
pub struct SpinArgs {
    /// Cell height / width of your terminal's font.
    #[arg(long, default_value_t = 2.0)]
    pub cell_aspect: f32,
}

/// `cellrast demo NAME`.
#[derive(Debug, Args, Clone)]
pub struct DemoArgs {
    /// Which figure.
    #[arg(value_enum)]
    pub name: Demo,
    /// Grid size in cells, WxH (default: the terminal, or 80x24). An
    /// explicit size stretches the figure to fill it.
    #[arg(long, value_parser = parse_size)]
    pub size: Option<(u32, u32)>,
    /// Output format.
    #[arg(long, value_enum, default_value_t = Format::Text)]
    pub format: Format,
    /// Cell height / width of your terminal's font.
    #[arg(long, default_value_t = 2.0)]
    pub cell_aspect: f32,
}

/// Parse `WxH` (each at least 1).
pub fn parse_size(s: &str) -> Result<(u32, u32), String> {
    let err = || format!("expected WxH with whole numbers ≥ 1, like 80x24, got {s:?}");
    let (w, h) = s.split_once(['x', 'X']).ok_or_else(err)?;
    let w: u32 = w.trim().parse().map_err(|_| err())?;
    let h: u32 = h.trim().parse().map_err(|_| err())?;
    if w == 0 || h == 0 {
        return Err(err());
    }
    Ok((w, h))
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
    fn no_subcommand_means_spin() {
        let cli = Cli::try_parse_from(["cellrast", "--cell-aspect", "2.5"]).unwrap();
        assert!(cli.command.is_none());
        assert_eq!(cli.spin.cell_aspect, 2.5);
    }
}
