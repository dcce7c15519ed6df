//! The `cellrast` binary: parse flags, resolve them against the
//! environment, dispatch, and map errors to exit codes (0 success — also
//! when stdout is closed early —, 2 bad usage or input, 1 anything else).

use std::io::Write;
use std::process::ExitCode;

use clap::Parser;

use cellrast::bench::{self, report};
use cellrast::cli::{BenchArgs, Cli, Command, DemoArgs, RenderArgs, SpinArgs};
use cellrast::config::{self, Env};
use cellrast::demo::{self, Layout};
use cellrast::headless;

fn main() -> ExitCode {
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => return parse_error(&e),
    };
    let env = Env::from_process();
    let result = match cli.command {
        Some(Command::Demo(args)) => run_demo(&args, &env),
        Some(Command::Render(args)) => run_render(&args, &env),
        Some(Command::Spin(args)) => run_spin(&args, &env),
        Some(Command::Bench(args)) => run_bench(&args, &env),
        None => run_spin(&cli.spin, &env),
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => report(&e),
    }
}

/// Report a command-line error as clap does (help and version are not
/// errors), with a hint where scene flags came before a subcommand
/// (`cellrast --mesh torus render`): they belong after it.
fn parse_error(e: &clap::Error) -> ExitCode {
    let printed = e.print();
    if !e.use_stderr() {
        // Help or version on stdout: a closed pipe is success, any other
        // failure to write it is not.
        return match printed {
            Err(io) if io.kind() != std::io::ErrorKind::BrokenPipe => ExitCode::from(1),
            _ => ExitCode::SUCCESS,
        };
    }
    // `args_os`: `args` panics on an argument that is not UTF-8, which
    // clap has just reported as an error.
    let args: Vec<String> = std::env::args_os()
        .skip(1)
        .map(|a| a.to_string_lossy().into_owned())
        .collect();
    let cmd = <Cli as clap::CommandFactory>::command();
    let sub = args
        .iter()
        .position(|a| cmd.get_subcommands().any(|c| c.get_name() == a));
    if let (clap::error::ErrorKind::ArgumentConflict, Some(k)) = (e.kind(), sub)
        && k > 0
    {
        let mut moved = vec![args[k].clone()];
        moved.extend(
            args.iter()
                .enumerate()
                .filter(|&(i, _)| i != k)
                .map(|(_, a)| a.clone()),
        );
        let _ = writeln!(
            std::io::stderr(),
            "tip: a subcommand's flags go after its name: cellrast {}",
            moved.join(" ")
        );
    }
    ExitCode::from(2)
}

/// Print an error and choose the exit code.
fn report(e: &anyhow::Error) -> ExitCode {
    let broken_pipe = |io: &std::io::Error| io.kind() == std::io::ErrorKind::BrokenPipe;
    if e.downcast_ref::<std::io::Error>().is_some_and(broken_pipe) {
        return ExitCode::SUCCESS;
    }
    if let Some(cellrast::Error::Io(io)) = e.downcast_ref::<cellrast::Error>()
        && broken_pipe(io)
    {
        return ExitCode::SUCCESS;
    }
    // A library error's message already holds its cause; anything else
    // shows its chain. A failure to write the message itself (stderr
    // closed or full) changes nothing but what is seen.
    let message = match e.downcast_ref::<cellrast::Error>() {
        Some(ours) => format!("cellrast: {ours}\n"),
        None => format!("cellrast: {e:#}\n"),
    };
    let _ = std::io::stderr().write_all(message.as_bytes());
    let input = e
        .downcast_ref::<cellrast::Error>()
        .is_some_and(cellrast::Error::is_input);
    ExitCode::from(if input { 2 } else { 1 })
}

fn write_out(s: &str) -> anyhow::Result<()> {
    let mut out = std::io::stdout().lock();
    out.write_all(s.as_bytes())
        .and_then(|()| out.flush())
        .map_err(cellrast::Error::Io)?;
    Ok(())
}

fn run_render(args: &RenderArgs, env: &Env) -> anyhow::Result<()> {
    let resolved = config::resolve(&args.scene, &env.for_frames(args.format), false)?;
    let mut out = std::io::stdout().lock();
    let plan = headless::render(
        &resolved,
        args.size,
        args.frames,
        args.fps,
        args.format,
        &mut out,
        args.record.as_deref(),
    )?;
    if args.explain
        && let Some(plan) = plan
    {
        // --explain goes to stderr; if it cannot be written the frames
        // still were.
        let _ = std::io::stderr().write_all(plan.explain().as_bytes());
    }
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
    let color = config::color_mode(args.color, &env.for_frames(args.format));
    let frames = demo::render(args.name, &layout)?;
    let mut s = String::new();
    for (i, f) in frames.iter().enumerate() {
        headless::encode_frame(i as u64, &f.grid, &f.passes, args.format, color, &mut s);
    }
    write_out(&s)
}

fn run_spin(args: &SpinArgs, env: &Env) -> anyhow::Result<()> {
    config::check_interactive_term(env)?;
    let resolved = config::resolve(&args.scene, env, true)?;
    if let Some(signal) = cellrast::term::run(
        &resolved,
        args.fps,
        args.record.as_deref(),
        config::unsized_terminal(env),
    )? {
        cellrast::term::guard::end_by(signal);
    }
    Ok(())
}

fn run_bench(args: &BenchArgs, env: &Env) -> anyhow::Result<()> {
    let resolved = config::resolve(&args.scene, env, false)?;
    let mut out = std::io::stdout().lock();
    if let Some(frames) = args.frames {
        let single = bench::run_single(&resolved, args.size, frames)?;
        bench::print(&mut out, &report::single(&single, args.format))?;
        return Ok(());
    }
    let s = &args.scene;
    let scenes = if s.scene.is_some() || s.mesh.is_some() {
        let name = s.mesh.clone().unwrap_or_else(|| "scene".into());
        vec![bench::BenchScene {
            name,
            scene: resolved.scene.clone(),
            meshes: resolved.meshes.clone(),
        }]
    } else {
        bench::builtin_scenes()?
    };
    let effort = if args.quick {
        bench::Effort::QUICK
    } else {
        bench::Effort::FULL
    };
    let only = bench::Only {
        raster: s.raster,
        shading: s.shading,
        aa: s.aa,
    };
    let rep = bench::run_grid(&scenes, &resolved.opts, args.size, &effort, only)?;
    let text = match args.format {
        report::BenchFormat::Table => report::table(&rep),
        report::BenchFormat::Csv => report::csv(&rep),
        report::BenchFormat::Json => report::json(&rep),
    };
    bench::print(&mut out, &text)?;
    Ok(())
}
