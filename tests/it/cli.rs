//! The command line: exit codes and messages.

use crate::common::run;

#[test]
fn bad_sizes_exit_2_with_a_message() {
    for size in ["0x0", "80", "x", "40000x40000", "100000x1"] {
        let out = run(&["demo", "fill-rules", "--size", size]);
        assert_eq!(out.status.code(), Some(2), "--size {size}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(
            err.contains("size") || err.contains("grid"),
            "message for {size}: {err}"
        );
    }
}

#[test]
fn unknown_demo_and_bad_aspect_exit_2() {
    assert_eq!(run(&["demo", "no-such-figure"]).status.code(), Some(2));
    for a in ["0", "nan", "inf", "-1"] {
        let out = run(&["demo", "fill-rules", "--cell-aspect", a]);
        assert_eq!(out.status.code(), Some(2), "--cell-aspect {a}");
    }
}

#[test]
fn a_one_cell_grid_works() {
    for name in ["bresenham-triangle", "scanline-triangle", "fill-rules"] {
        let out = run(&["demo", name, "--size", "1x1"]);
        assert_eq!(
            out.status.code(),
            Some(0),
            "{name}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        assert_eq!(out.stdout.iter().filter(|&&b| b == b'\n').count(), 1);
    }
}

#[test]
fn a_closed_pipe_is_success() {
    use std::io::Read;
    use std::process::{Command, Stdio};
    let mut child = Command::new(env!("CARGO_BIN_EXE_cellrast"))
        .args(["demo", "fill-rules", "--size", "2000x2000"])
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    let mut first = [0u8; 16];
    child.stdout.as_mut().unwrap().read_exact(&mut first).unwrap();
    drop(child.stdout.take());
    let status = child.wait().unwrap();
    assert_eq!(status.code(), Some(0));
}

/// Which of the binary's streams [`on_full`] sends to `/dev/full`.
enum Full {
    Stdout,
    Stderr,
}

/// `cellrast ARGS` with one stream on `/dev/full` (every write fails with
/// ENOSPC) and the other piped; `None` where there is no `/dev/full`.
fn on_full(args: &[&str], stream: Full) -> Option<std::process::Output> {
    use std::process::{Command, Stdio};
    let full = std::fs::OpenOptions::new().write(true).open("/dev/full").ok()?;
    let mut cmd = Command::new(env!("CARGO_BIN_EXE_cellrast"));
    cmd.args(args);
    match stream {
        Full::Stdout => cmd.stdout(full).stderr(Stdio::piped()),
        Full::Stderr => cmd.stdout(Stdio::piped()).stderr(full),
    };
    Some(cmd.output().unwrap())
}

/// A full or closed stderr is no reason to panic: the frames still go out,
/// and an error still gets its exit code.
#[test]
fn an_unwritable_stderr_changes_only_what_is_seen() {
    let Some(explain) = on_full(&["render", "--size", "8x4", "--explain"], Full::Stderr) else {
        return;
    };
    assert_eq!(explain.status.code(), Some(0));
    assert_eq!(explain.stdout.iter().filter(|&&b| b == b'\n').count(), 4);
    let missing = on_full(&["render", "--scene", "/no/such/scene.toml"], Full::Stderr).unwrap();
    assert_eq!(missing.status.code(), Some(2));
}

/// An output error names its cause once, in the same words whichever
/// command wrote the output.
#[test]
fn a_write_error_names_its_cause_once() {
    for args in [
        &["render", "--size", "8x4"][..],
        &["demo", "fill-rules", "--size", "16x8"][..],
        &["bench", "--frames", "1", "--size", "8x4"][..],
    ] {
        let Some(out) = on_full(args, Full::Stdout) else {
            return;
        };
        assert_eq!(out.status.code(), Some(1), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(err.matches("os error 28").count(), 1, "{args:?}: {err}");
        assert!(err.starts_with("cellrast: writing output: "), "{args:?}: {err}");
    }
}

/// Flags before a subcommand are refused with where they go instead.
#[test]
fn flags_before_a_subcommand_get_a_hint() {
    let out = run(&["--mesh", "torus", "render"]);
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(
        err.contains("tip: a subcommand's flags go after its name: cellrast render --mesh torus"),
        "{err}"
    );
    assert_eq!(run(&["--help"]).status.code(), Some(0));
}

/// An argument that is not UTF-8 is a usage error like any other: clap's
/// message and exit 2, not a panic where the hint reads the arguments.
#[test]
fn arguments_that_are_not_utf8_are_usage_errors() {
    use std::os::unix::ffi::OsStrExt;
    let bad = std::ffi::OsStr::from_bytes(b"\xff.obj");
    for args in [
        vec![bad],
        vec!["render".as_ref(), "--mesh".as_ref(), bad],
        vec!["demo".as_ref(), bad],
    ] {
        let out = std::process::Command::new(env!("CARGO_BIN_EXE_cellrast"))
            .args(&args)
            .output()
            .unwrap();
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(!err.contains("panicked"), "{args:?}: {err}");
        assert!(err.contains("error:"), "{args:?}: {err}");
    }
}

/// A negative number is a bad value for its flag, not an unknown flag
/// (clap takes `-1` for one unless told otherwise), and a size past the
/// limits names the real limit, in the cells asked for. (`--size -1x5`
/// stays clap's "unexpected argument": taking any value that starts with
/// `-` would take `--size --frames 3`'s `--frames` as the size, and then
/// report the `3`.)
#[test]
fn negative_and_huge_values_are_refused_by_their_flag() {
    for (args, says) in [
        (&["render", "--frames", "-1"][..], "for '--frames <FRAMES>'"),
        (&["bench", "--frames", "-2"][..], "for '--frames <FRAMES>'"),
        (
            &["render", "--cell-aspect", "-1"][..],
            "--cell-aspect: expected a number from 0.1 to 10",
        ),
        (
            &["render", "--size", "4294967296x1"][..],
            "at most 32768 samples a side",
        ),
        // The grid's limits are in samples; the message starts from cells.
        (
            &["render", "--blit", "half", "--size", "1x32768"][..],
            "grid 1x32768 is not usable: 1x65536 samples (1x2 a cell with the half blitter): each side",
        ),
        (
            &["render", "--aa", "4", "--size", "8192x4096"][..],
            "32768x16384 samples (4x4 a cell with the ramp blitter and --aa 4): at most",
        ),
    ] {
        let out = run(args);
        let err = String::from_utf8_lossy(&out.stderr);
        assert_eq!(out.status.code(), Some(2), "{args:?}: {err}");
        assert!(err.contains(says), "{args:?}: {err}");
        assert!(!err.contains("unexpected argument"), "{args:?}: {err}");
    }
}

/// Help that cannot be written is a failure; to a closed pipe it is not.
#[test]
fn help_to_a_full_disk_fails() {
    let Some(out) = on_full(&["--help"], Full::Stdout) else {
        return;
    };
    assert_eq!(out.status.code(), Some(1));
}
