//! The real binary on a pseudo-terminal (util-linux `script`): it spins,
//! keys change the picture, and every way out restores the terminal.

use std::io::{Read, Write};
use std::process::{Command, Stdio};
use std::time::Duration;

use crate::vt::Vt;

/// Run `cellrast ARGS` on an 80×24 pty, typing `keys` (each after its
/// delay, counted from the first frame on); returns everything the pty
/// printed.
fn session(args: &str, env: &str, keys: &[(u64, &str)]) -> Vec<u8> {
    let bin = bin();
    shell(&format!("{env} {bin} {args}"), keys)
}

/// The cellrast binary's path as one word of a shell command.
fn bin() -> String {
    sh_quote(env!("CARGO_BIN_EXE_cellrast"))
}

/// `word` as one word of a shell command, whatever it holds: a path to
/// the binary or a scratch file has a space in it where the checkout,
/// target or temporary directory has one.
fn sh_quote(word: impl std::fmt::Display) -> String {
    format!("'{}'", word.to_string().replace('\'', r"'\''"))
}

/// The sequence that enters the alternate screen: a session has started
/// (or resumed) drawing once the pty has printed it.
const ENTER: &str = "\x1b[?1049h";

/// What the test types, in order.
enum Step<'a> {
    /// Wait until the pty has printed [`ENTER`] this many times, and then
    /// a little more (the first frame after it).
    Entered(usize),
    /// Wait this many milliseconds, then type the text.
    Key(u64, &'a str),
    /// Wait up to 10 s for the pty to print this text; if it does not,
    /// [`NOT_SEEN`] and the text go into the output for the test to find.
    Await(&'a str),
}

/// What an [`Step::Await`] that timed out leaves in the output.
const NOT_SEEN: &str = "\n[test: not seen in 10 s] ";

/// Run the shell command `run` as [`session`] runs cellrast, then print
/// `EXIT=` its status and whether the pty is in canonical mode. The
/// delays count from the first frame: a loaded machine may take seconds
/// to start the binary, and a key typed before that would be typed into
/// the cooked terminal instead of the session.
fn shell(run: &str, keys: &[(u64, &str)]) -> Vec<u8> {
    let mut steps = vec![Step::Entered(1)];
    steps.extend(keys.iter().map(|&(delay, k)| Step::Key(delay, k)));
    steps_in(run, &steps)
}

/// `script` running the shell command `cmd` on a new pty, its input and
/// output piped to the test. `script` runs `$SHELL -c`: here always a
/// POSIX shell without job control, whatever the caller's shell and
/// options are. A job-control shell (a CI runner's bash with `monitor` in
/// SHELLOPTS, say) puts cellrast in a process group of its own that the
/// shell can resume, and a Ctrl-Z then stops it (exit 147 to the shell):
/// the orphaned case of the Ctrl-Z test would not be orphaned.
fn pty(cmd: &str) -> Command {
    let mut c = Command::new("script");
    c.args(["-qefc", cmd, "/dev/null"])
        .env("TERM", "xterm-256color")
        .env("SHELL", "/bin/sh")
        .env_remove("SHELLOPTS")
        .env_remove("BASH_ENV")
        .env_remove("ENV")
        // Colour as each test asks for it, not as the caller's environment.
        .env_remove("FORCE_COLOR")
        .env_remove("CLICOLOR_FORCE")
        .env_remove("NO_COLOR")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::null());
    c
}

/// [`shell`] with the waits spelled out.
fn steps_in(run: &str, steps: &[Step]) -> Vec<u8> {
    let cmd =
        format!("stty rows 24 cols 80; {run}; rc=$?; echo; echo EXIT=$rc; stty -a | grep -o -- '-\\?icanon'");
    let mut child = pty(&cmd).spawn().expect("util-linux `script` runs the pty");
    let mut stdin = child.stdin.take().unwrap();
    let mut stdout = child.stdout.take().unwrap();
    let seen = std::sync::Arc::new(std::sync::Mutex::new(Vec::new()));
    let sink = std::sync::Arc::clone(&seen);
    let reader = std::thread::spawn(move || {
        let mut buf = [0u8; 4096];
        while let Ok(n) = stdout.read(&mut buf) {
            if n == 0 {
                break;
            }
            sink.lock().unwrap().extend_from_slice(&buf[..n]);
        }
    });
    for step in steps {
        match *step {
            Step::Entered(n) => {
                // Up to 20 s: far more than any start, and a session that
                // never draws fails its own assertions on the output.
                for _ in 0..400 {
                    let entered = text(&seen.lock().unwrap()).matches(ENTER).count();
                    if entered >= n || child.try_wait().ok().flatten().is_some() {
                        break;
                    }
                    std::thread::sleep(Duration::from_millis(50));
                }
                std::thread::sleep(Duration::from_millis(200));
            }
            Step::Key(delay, k) => {
                std::thread::sleep(Duration::from_millis(delay));
                let _ = stdin.write_all(k.as_bytes());
                let _ = stdin.flush();
            }
            Step::Await(want) => {
                let seen_it = (0..200).any(|_| {
                    let found = text(&seen.lock().unwrap()).contains(want);
                    if !found {
                        std::thread::sleep(Duration::from_millis(50));
                    }
                    found
                });
                if !seen_it {
                    let mut out = seen.lock().unwrap();
                    out.extend_from_slice(NOT_SEEN.as_bytes());
                    out.extend_from_slice(want.as_bytes());
                }
            }
        }
    }
    // Give it a moment to exit, then make sure it does.
    for _ in 0..50 {
        if child.try_wait().ok().flatten().is_some() {
            break;
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    let _ = child.kill();
    drop(stdin);
    let _ = child.wait();
    reader.join().unwrap();
    std::sync::Arc::try_unwrap(seen).unwrap().into_inner().unwrap()
}

/// What the pty printed after the session last left the alternate screen
/// (its error or panic message, and the `EXIT=` line), for a failing
/// assertion's message: the whole output is too long to be read.
fn ending(out: &str) -> String {
    let from = out.rfind("\x1b[?1049l").unwrap_or(0);
    out[from..]
        .chars()
        .take(600)
        .collect::<String>()
        .escape_debug()
        .to_string()
}

fn text(out: &[u8]) -> String {
    String::from_utf8_lossy(out).into_owned()
}

fn restored(out: &str) {
    let Some(at) = out.rfind(ENTER) else {
        panic!("never entered the alternate screen: {}", ending(out));
    };
    let tail = &out[at..];
    assert!(tail.contains("\x1b[?1049l"), "left the alternate screen");
    assert!(tail.contains("\x1b[?25h"), "showed the cursor again");
    let Some(exit) = tail.rfind("EXIT=") else {
        panic!("the shell never printed the exit status: {}", ending(out));
    };
    let after = &tail[exit..];
    assert!(
        after.contains("icanon") && !after.contains("-icanon"),
        "raw mode is off: {after:?}"
    );
}

#[test]
fn it_spins_c_shows_culled_faces_and_q_quits_cleanly() {
    let out = session("--fps 30", "COLORTERM=truecolor", &[(1200, "c"), (700, "q")]);
    let s = text(&out);
    let mut vt = Vt::new(80, 24);
    vt.feed(&out);
    assert!(vt.frames.len() > 10, "{} frames", vt.frames.len());
    // Spinning: the picture changes between early frames.
    assert_ne!(vt.frames[2].lines()[..23], vt.frames[8].lines()[..23]);
    let last = vt.frames.last().unwrap();
    assert!(last.lines().concat().contains('·'), "culled outlines after `c`");
    assert!(!vt.frames[3].lines().concat().contains('·'), "none before");
    assert!(
        last.row_text(23).contains("culled"),
        "status line: {}",
        last.row_text(23)
    );
    assert!(s.contains("EXIT=0"), "{}", ending(&s));
    restored(&s);
}

/// A pty that reports 0×0 (nobody sized it, as on a serial line) is drawn
/// at `COLUMNS`×`LINES` where they are set, else at 80×24: not an empty
/// screen.
#[test]
fn a_terminal_that_reports_no_size_is_drawn_at_columns_by_lines_or_80x24() {
    for (vars, (w, h)) in [
        ("-u COLUMNS -u LINES", (80, 24)),
        ("COLUMNS=60 LINES=20", (60, 20)),
    ] {
        let run = format!("stty rows 0 cols 0; env {vars} {}", bin());
        let out = shell(&run, &[(600, "q")]);
        let s = text(&out);
        let mut vt = Vt::new(80, 24);
        vt.feed(&out);
        let last = vt
            .frames
            .last()
            .unwrap_or_else(|| panic!("{vars}: no frame: {}", ending(&s)));
        let status = last.row_text(h - 1);
        // Its first field (the shading) is there at any width.
        assert!(
            status.starts_with(" phong "),
            "{vars}: the status line on row {h}: {status:?}"
        );
        assert!(
            status.trim_end().chars().count() <= w,
            "{vars}: {w} columns: {status:?}"
        );
        assert!(s.contains("EXIT=0"), "{vars}: {}", ending(&s));
        restored(&s);
    }
}

/// A terminal too large to render (65535×65535 cells would be 51 GB of
/// cells alone) is refused with the limit, exit 2, and the terminal
/// restored: not an allocation failure that aborts in raw mode.
#[test]
fn a_terminal_too_large_to_render_is_refused_and_restored() {
    let out = shell(&format!("stty rows 65535 cols 65535; {}", bin()), &[]);
    let s = text(&out);
    assert!(s.contains("each side is at most 32768 samples"), "{}", ending(&s));
    assert!(s.contains("EXIT=2"), "{}", ending(&s));
    restored(&s);
}

/// A paste longer than one read of the session's buffer is read to its
/// end: an arrow cut off at the 1 KiB mark is an arrow, not Esc (which
/// quit the session), and a key at the end of 2000 bytes is seen without
/// waiting for another.
#[test]
fn a_long_paste_is_read_to_its_end() {
    let arrow = format!("{}\x1b[A", "x".repeat(1023));
    let space = format!("{} ", "x".repeat(2000));
    let out = text(&steps_in(
        &bin(),
        &[
            Step::Entered(1),
            Step::Key(300, &arrow),
            Step::Key(600, &space),
            Step::Await("paused"),
            Step::Key(100, "q"),
        ],
    ));
    assert!(
        !out.contains(NOT_SEEN),
        "the space after the paste paused the spin before another key: {}",
        ending(&out)
    );
    assert_eq!(out.matches(ENTER).count(), 1);
    assert!(out.contains("EXIT=0"), "{}", ending(&out));
    restored(&out);
}

/// The help overlay is drawn over the scene, and the status row shows
/// the status only (the overlay's border and text once showed through
/// after the status line's end).
#[test]
fn the_help_overlay_leaves_the_status_row_to_the_status() {
    let out = text(&shell(
        &format!("stty rows 10 cols 60; {}", bin()),
        &[(300, "?"), (300, " "), (600, "q")],
    ));
    let mut vt = Vt::new(60, 10);
    vt.feed(out.as_bytes());
    let last = vt.frames.last().expect("frames");
    let border = (0..9).any(|y| last.row_text(y).contains("+---"));
    assert!(border, "the overlay is shown: {:?}", last.lines());
    let status = last.row_text(9);
    assert!(status.contains("paused"), "{status:?}");
    assert!(
        !status.contains(['|', '+', '-']),
        "nothing of the overlay: {status:?}"
    );
    assert!(out.contains("EXIT=0"), "{}", ending(&out));
}

/// A recording plays back as the session ran: its times are the time
/// the session ran, not frame / `--fps`, which ran ahead (played back
/// too fast) when the session could not reach `--fps`.
#[test]
fn a_recording_of_the_session_keeps_its_times() {
    let dir = crate::common::temp_dir("cast");
    let cast = dir.join("spin.cast");
    let _ = std::fs::remove_file(&cast);
    // A mesh no build draws at 1000 fps at 80x24.
    let args = format!(
        "--fps 1000 --mesh sphere:400x200 --record {}",
        sh_quote(cast.display())
    );
    let begun = std::time::Instant::now();
    let out = text(&session(&args, "", &[(1500, "q")]));
    let ran = begun.elapsed().as_secs_f64();
    assert!(out.contains("EXIT=0"), "{}", ending(&out));
    let lines = std::fs::read_to_string(&cast).unwrap();
    let times: Vec<f64> = lines
        .lines()
        .skip(1)
        .map(|l| {
            serde_json::from_str::<serde_json::Value>(l).unwrap()[0]
                .as_f64()
                .unwrap()
        })
        .collect();
    assert!(times.windows(2).all(|w| w[0] <= w[1]), "monotonic");
    let last = *times.last().unwrap();
    // The keys went 1.5 s after the first frame; the whole run took `ran`.
    assert!(
        last >= 1.0 && last <= ran,
        "last event at {last} s of a {ran:.2} s run, {} events",
        times.len()
    );
}

/// A key is drawn when it is pressed, not at the next frame of the clock:
/// at `--fps 0.2` that would be five seconds away.
#[test]
fn keys_are_drawn_at_once_at_a_low_frame_rate() {
    let out = session("--fps 0.2", "", &[(900, "s"), (600, "q")]);
    let s = text(&out);
    let mut vt = Vt::new(80, 24);
    vt.feed(&out);
    assert!(vt.frames.len() >= 2, "{} frames", vt.frames.len());
    let (first, last) = (&vt.frames[0], vt.frames.last().unwrap());
    assert!(
        !first.row_text(23).contains("wireframe"),
        "{}",
        first.row_text(23)
    );
    assert!(
        last.row_text(23).contains("wireframe"),
        "status after `s`: {}",
        last.row_text(23)
    );
    assert!(s.contains("EXIT=0"), "{}", ending(&s));
    restored(&s);
    // A lone Esc is the Esc key after 50 ms, not at the next frame (ten
    // seconds away here; the session gives up after five).
    let s = text(&session("--fps 0.1", "", &[(900, "\x1b")]));
    assert!(s.contains("EXIT=0"), "Esc quit at once: {}", ending(&s));
    restored(&s);
}

/// Another program writing over the screen (a background job, `wall`):
/// the session sends only the cells that change, so what it wrote over
/// cells that stay the same would stay; Ctrl-L redraws every cell. The
/// job waits for the session's recording to start, then writes at row 3,
/// column 2 (blank background there: the cube is in the middle), once
/// the spin is paused.
#[test]
fn ctrl_l_redraws_what_another_program_wrote_over_the_screen() {
    let dir = crate::common::temp_dir("ctrl-l");
    let rec = sh_quote(dir.join("rec.cast").display());
    let run = format!(
        "(while [ ! -s {rec} ]; do sleep 0.05; done; sleep 1; printf '\\033[3;2HGARBAGE' >/dev/tty) & {} --record {rec}",
        bin()
    );
    let steps = [
        Step::Entered(1),
        Step::Key(200, " "),
        Step::Await("GARBAGE"),
        Step::Key(400, "\x0c"),
        Step::Key(400, "q"),
    ];
    let out = text(&steps_in(&run, &steps));
    assert!(!out.contains(NOT_SEEN), "the job wrote: {}", ending(&out));
    let mut vt = Vt::new(80, 24);
    vt.feed(out.as_bytes());
    let shows = |g: &cellrast::cells::Grid| (0..24).any(|y| g.row_text(y).contains("GARBAGE"));
    assert!(vt.frames.iter().any(shows), "the job's text was on the screen");
    let last = vt.frames.last().expect("frames");
    assert!(!shows(last), "after Ctrl-L: {:?}", last.lines());
    assert!(out.contains("EXIT=0"), "{}", ending(&out));
    restored(&out);
}

/// In a portrait pane (a side-by-side split) the cube fits across: the
/// field of view spans the pane's width there, so its first and last
/// columns stay blank, as the top and bottom rows do in a landscape pane.
#[test]
fn a_portrait_pane_shows_the_whole_cube() {
    let out = text(&shell(
        &format!("stty rows 50 cols 40; {}", bin()),
        &[(300, " "), (300, "q")],
    ));
    let mut vt = Vt::new(40, 50);
    vt.feed(out.as_bytes());
    let last = vt.frames.last().expect("frames");
    let rows: Vec<String> = (0..49).map(|y| last.row_text(y)).collect();
    assert!(
        rows.iter().any(|r| r.trim().len() > 10),
        "the cube is drawn: {rows:?}"
    );
    let edge = |r: &String| r.starts_with(' ') && r.ends_with(' ');
    assert!(rows.iter().all(edge), "its edges are inside the pane: {rows:?}");
    assert!(out.contains("EXIT=0"), "{}", ending(&out));
}

#[test]
fn escape_and_ctrl_c_quit_too() {
    for key in ["\x1b", "\x03"] {
        let s = text(&session("", "", &[(800, key)]));
        assert!(s.contains("EXIT=0"), "key {key:?}: {}", ending(&s));
        restored(&s);
    }
}

#[test]
fn a_panic_restores_the_terminal_before_its_message() {
    let s = text(&session("", "CELLRAST_TEST_PANIC_AFTER_FRAMES=3", &[(800, "")]));
    assert!(s.contains("EXIT=101"), "{}", ending(&s));
    let restore_at = s.rfind("\x1b[?1049l").expect("restored");
    let message_at = s
        .find("CELLRAST_TEST_PANIC_AFTER_FRAMES reached")
        .expect("panic message");
    assert!(restore_at < message_at, "restore first, then the message");
    restored(&s);
}

#[test]
fn not_a_terminal_is_exit_2_pointing_to_render() {
    let out = Command::new(env!("CARGO_BIN_EXE_cellrast"))
        .stdin(Stdio::null())
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("cellrast render"));
}

/// Signals whose default would end the process at once (leaving raw mode
/// and the alternate screen behind) end the session through its restore.
#[test]
fn signals_that_would_kill_it_restore_the_terminal_first() {
    let bin = bin();
    // Linux signal numbers: the SigCgt bit of signal n is bit n − 1.
    for (sig, n) in [("QUIT", 3), ("TERM", 15), ("USR1", 10)] {
        let pid_file = crate::common::temp_dir("sig").join(sig);
        let f = sh_quote(pid_file.display());
        let _ = std::fs::remove_file(&pid_file);
        let start = sh_quote(format!("echo $$ > {f}; exec {bin}"));
        // The killer waits for the PID, then for the process to catch the
        // signal (its bit in /proc's SigCgt mask: on a slow machine a
        // fixed delay could signal before the handler is in place), then
        // for a few frames, and signals.
        let bit = n - 1;
        let run = format!(
            "( while [ ! -s {f} ]; do sleep 0.05; done; p=$(cat {f}); \
               while [ $(( 0x$(awk '/SigCgt/ {{print $2}}' /proc/$p/status) >> {bit} & 1 )) -eq 0 ]; \
               do sleep 0.05; done; sleep 0.3; kill -{sig} $p ) & \
             sh -c {start}"
        );
        let out = text(&shell(&run, &[]));
        let _ = std::fs::remove_file(&pid_file);
        restored(&out);
        // And the process ends by the signal, as if it had not caught it.
        assert!(
            out.contains(&format!("EXIT={}", 128 + n)),
            "{sig}: {}",
            ending(&out)
        );
    }
}

/// Run `job` in a job-control shell script (`set -m`), type Ctrl-Z once
/// it draws, and `q` once `fg` has brought it back; the script writes the
/// terminal's mode while the job is stopped. Returns that mode and the
/// pty's output.
fn stopped_and_continued(tag: &str, job: &str) -> (String, String) {
    let dir = crate::common::temp_dir(tag);
    let seen = dir.join("seen");
    let _ = std::fs::remove_file(&seen);
    let script = dir.join("job.sh");
    std::fs::write(
        &script,
        format!(
            "set -m\n{job}\nstty -a < /dev/tty | grep -o -- '-\\?icanon' > {}\nfg\n",
            sh_quote(seen.display())
        ),
    )
    .unwrap();
    let out = text(&steps_in(
        &format!("bash {}", sh_quote(script.display())),
        &[
            Step::Entered(1),
            Step::Key(300, "\x1a"),
            Step::Entered(2),
            Step::Key(300, "q"),
        ],
    ));
    (std::fs::read_to_string(&seen).unwrap_or_default(), out)
}

/// Ctrl-Z gives the terminal back before the process stops (a shell job's
/// prompt would land in raw mode on the alternate screen otherwise), and
/// SIGCONT takes it again and redraws: `q` then quits as usual. Under a
/// job-control shell (`set -m`: the job has its own process group) the
/// shell runs `stty` while the job is stopped, then `fg`. Without job
/// control (the group is orphaned, as under `exec` or a tmux pane's
/// command) nothing could resume it, so Ctrl-Z is ignored, as the kernel
/// ignores a terminal stop there.
#[test]
fn ctrl_z_suspends_with_the_terminal_restored_and_resumes() {
    let bin = bin();
    let (mode, out) = stopped_and_continued("tstp", &bin);
    assert_eq!(
        mode.trim(),
        "icanon",
        "the terminal was restored while stopped: {}",
        ending(&out)
    );
    let first = out.find(ENTER).expect("entered");
    let left = first + out[first..].find("\x1b[?1049l").expect("left before the stop");
    assert!(out[left..].contains(ENTER), "entered again on SIGCONT");
    restored(&out);
    assert!(out.contains("EXIT=0"), "{}", ending(&out));

    // Orphaned: Ctrl-Z is no stop, and the session runs on to `q`. (`set
    // +m`: the shell that runs it has no job control, see [`pty`].)
    let out = text(&shell(&format!("set +m; {bin}"), &[(300, "\x1a"), (800, "q")]));
    assert_eq!(out.matches(ENTER).count(), 1, "entered once: no stop and resume");
    restored(&out);
    assert!(out.contains("EXIT=0"), "{}", ending(&out));
}

/// A wrapper in the job (`sh -c 'cellrast; echo AFTER'`: the job shell
/// waits on `sh`, not on cellrast) stops with it, so the shell sees the job
/// stop, and `fg` resumes both: cellrast stops its whole process group, as
/// the terminal's Ctrl-Z does.
#[test]
fn ctrl_z_stops_the_whole_job_when_a_wrapper_runs_it() {
    let (mode, out) = stopped_and_continued("tstp-wrap", &format!("sh -c \"{}; echo AFTER\"", bin()));
    assert_eq!(
        mode.trim(),
        "icanon",
        "the job stopped, the terminal restored: {}",
        ending(&out)
    );
    assert_eq!(
        out.matches(ENTER).count(),
        2,
        "entered again on `fg`: {}",
        ending(&out)
    );
    restored(&out);
    let last = out.rfind(ENTER).unwrap();
    assert!(
        out[last..].contains("AFTER"),
        "the wrapper went on: {}",
        ending(&out)
    );
    assert!(out.contains("EXIT=0"), "{}", ending(&out));
}

#[test]
fn a_terminal_that_goes_away_ends_the_session() {
    // `exec` makes the shell's PID cellrast's; killing `script` closes the
    // pty, which must end the session instead of leaving it spinning.
    let bin = bin();
    let cmd = format!("stty rows 24 cols 80; echo PID=$$; exec {bin}");
    let mut child = pty(&cmd).spawn().unwrap();
    let mut out = child.stdout.take().unwrap();
    let mut buf = vec![0u8; 4096];
    let mut seen = Vec::new();
    let pid = loop {
        let n = out.read(&mut buf).unwrap();
        assert!(n > 0, "no PID line");
        seen.extend_from_slice(&buf[..n]);
        let s = String::from_utf8_lossy(&seen);
        if let Some(at) = s.find("PID=") {
            let digits: String = s[at + 4..].chars().take_while(char::is_ascii_digit).collect();
            if s[at + 4 + digits.len()..].starts_with(['\r', '\n']) {
                break digits.parse::<u32>().unwrap();
            }
        }
    };
    // It must be up and drawing before the hang-up, or the test below
    // would pass on a cellrast that never ran.
    while !String::from_utf8_lossy(&seen).contains(ENTER) {
        let n = out.read(&mut buf).unwrap();
        assert!(
            n > 0,
            "cellrast ended before it drew: {:?}",
            String::from_utf8_lossy(&seen)
        );
        seen.extend_from_slice(&buf[..n]);
    }
    // Keep draining the pty so its output never blocks cellrast.
    let drain = std::thread::spawn(move || while out.read(&mut buf).is_ok_and(|n| n > 0) {});
    std::thread::sleep(Duration::from_millis(800));
    let alive = || {
        std::path::Path::new(&format!("/proc/{pid}")).exists()
            && !std::fs::read_to_string(format!("/proc/{pid}/stat"))
                .unwrap_or_default()
                .contains(") Z")
    };
    let comm = std::fs::read_to_string(format!("/proc/{pid}/comm")).unwrap_or_default();
    assert!(
        alive() && comm.trim() == "cellrast",
        "cellrast (pid {pid}) was not running before the hang-up: {comm:?}"
    );
    child.kill().unwrap();
    let _ = child.wait();
    let _ = drain.join();
    for _ in 0..50 {
        if !alive() {
            return;
        }
        std::thread::sleep(Duration::from_millis(100));
    }
    panic!("cellrast (pid {pid}) still runs after its terminal closed");
}
