//! The `cellrast` binary: parse flags, resolve them against the
//! environment, dispatch, and map errors to exit codes (0 success — also
//! when stdout is closed early —, 2 bad usage or input, 1 anything else).

use std::io::Write;
use std::process::ExitCode;

use clap::Parser;

use cellrast::cli::{Cli, Command, DemoArgs, SpinArgs};
use cellrast::config::{self, Env};
use cellrast::demo::{self, Demo, Layout};
use cellrast::encode::{Format, text};

fn main() -> ExitCode {
    let cli = Cli::parse();
    let env = Env::from_process();
    let result = match cli.command {
        Some(Command::Demo(args)) => run_demo(&args, &env),
        Some(Command::Spin(args)) => run_spin(&args, &env),
        None => run_spin(&cli.spin, &env),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => report(&e),
    }
}

/// Print an error and choose the exit code.
fn report(e: &anyhow::Error) -> ExitCode {
    if let Some(io) = e.downcast_ref::<std::io::Error>()
        && io.kind() == std::io::ErrorKind::BrokenPipe
    {
        return ExitCode::SUCCESS;
    }
    eprintln!("cellrast: {e:#}");
    let input = e
        .downcast_ref::<cellrast::Error>()
        .is_some_and(cellrast::Error::is_input);
    ExitCode::from(if input { 2 } else { 1 })
}

fn write_out(s: &str) -> anyhow::Result<()> {
    let mut out = std::io::stdout().lock();
    out.write_all(s.as_bytes())?;
    out.flush()?;
    Ok(())
}

fn run_demo(args: &DemoArgs, env: &Env) -> anyhow::Result<()> {
    let cell_aspect = config::check_cell_aspect(args.cell_aspect)?;
    let ((width, height), explicit) = config::resolve_size(args.size, env);
    let layout = Layout {
        width,
        height,
        keep_shape: !explicit,
        cell_aspect,
    };
    let frames = demo::render(args.name, &layout)?;
    match args.format {
        Format::Text => write_out(&text::encode_frames(&frames)),
    }
}

/// Until the interactive cube exists: the fill-rules demo at terminal size.
fn run_spin(args: &SpinArgs, env: &Env) -> anyhow::Result<()> {
    let cell_aspect = config::check_cell_aspect(args.cell_aspect)?;
    let ((width, height), _) = config::resolve_size(None, env);
    let layout = Layout {
        width,
        height,
        keep_shape: true,
        cell_aspect,
    };
    let frames = demo::render(Demo::FillRules, &layout)?;
    write_out(&text::encode_frames(&frames))
}
