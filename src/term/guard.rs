//! The terminal guard: raw mode, alternate screen and hidden cursor on
//! entry; all of it undone on drop, on panic and on signals.
//!
//! [`Guard::enter`] installs a panic hook that restores the terminal before
//! the panic message prints (then calls the previous hook), and
//! [`restore`] is idempotent, so every exit path — return, `?`, panic —
//! leaves the terminal as it was. Signals whose default is to end the
//! process and that a user or the system sends ([`ENDING`]: SIGTERM,
//! SIGHUP, SIGINT, SIGQUIT, SIGUSR1/2, the timers', the resource limits')
//! set a flag the frame loop checks, so they exit through the same drop;
//! the process then ends by that signal ([`end_by`]), so that a shell
//! sees 128 + n as if it had not been caught.
//! A stop (Ctrl-Z, SIGTSTP) restores the terminal before the process
//! stops, and SIGCONT enters our modes again ([`suspend`], [`resume`]):
//! a stopped session leaves the shell a usable terminal.

use std::io::Write;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

/// Whether the terminal is currently in our modes.
static ACTIVE: AtomicBool = AtomicBool::new(false);

/// What undoes entry: end any synchronized update, reset colours, show the
/// cursor, leave the alternate screen.
pub const RESTORE: &str = "\x1b[?2026l\x1b[0m\x1b[?25h\x1b[?1049l";

/// Restore the terminal if it is in our modes (safe to call many times).
pub fn restore() {
    if ACTIVE.swap(false, Ordering::SeqCst) {
        let mut out = std::io::stdout();
        let _ = out.write_all(RESTORE.as_bytes());
        let _ = out.flush();
        let _ = crossterm::terminal::disable_raw_mode();
    }
}

/// The signals that end the session (through [`restore`]) instead of the
/// process: those whose default action terminates it and that users and
/// systems send — from the keyboard (INT, QUIT), `kill` (TERM, USR1,
/// USR2), a closed terminal (HUP), timers (ALRM, VTALRM, PROF) and resource
/// limits (XCPU, XFSZ). Not caught: the faults (SEGV, BUS, ILL, FPE, TRAP,
/// SYS, ABRT), which mean the process is broken, and the panic hook
/// restores the terminal for what Rust turns into panics; SIGPIPE, which
/// Rust ignores; SIGKILL and SIGSTOP, which cannot be caught; real-time
/// signals, which nothing sends a terminal program.
pub const ENDING: [i32; 11] = [
    signal_hook::consts::SIGTERM,
    signal_hook::consts::SIGHUP,
    signal_hook::consts::SIGINT,
    signal_hook::consts::SIGQUIT,
    signal_hook::consts::SIGUSR1,
    signal_hook::consts::SIGUSR2,
    signal_hook::consts::SIGALRM,
    signal_hook::consts::SIGVTALRM,
    signal_hook::consts::SIGPROF,
    signal_hook::consts::SIGXCPU,
    signal_hook::consts::SIGXFSZ,
];

/// What puts the terminal in our modes: the alternate screen (cleared),
/// the cursor hidden and at home.
pub const ENTER: &str = "\x1b[?1049h\x1b[?25l\x1b[H\x1b[2J";

/// Holds the terminal in raw mode on the alternate screen until dropped.
#[derive(Debug)]
pub struct Guard {
    /// The number of the last of [`ENDING`] to arrive, 0 before any:
    /// the session ends, and then the process, by that signal
    /// ([`end_by`]).
    pub signalled: Arc<AtomicUsize>,
    /// Set when SIGWINCH arrives (the terminal was resized).
    pub resized: Arc<AtomicBool>,
    /// Set when SIGTSTP arrives (a stop request from outside: the job
    /// control of a shell, `kill -TSTP`): the session [`suspend`]s.
    pub stop: Arc<AtomicBool>,
    /// Set when SIGCONT arrives: after a stop this session did not see
    /// coming (SIGSTOP), the shell may have reset the terminal, so the
    /// session [`resume`]s and redraws everything.
    pub continued: Arc<AtomicBool>,
}

/// Give the terminal back and stop as a shell job does: restore, then
/// stop until SIGCONT (the caller then [`resume`]s). The terminal is in
/// its own modes while the job is stopped. As the kernel does for a
/// terminal stop, nothing happens where no job control could resume the
/// process ([`super::job::resumable`]): a session started by `exec`, `ssh
/// -t host cellrast` or as a tmux pane's command would stay stopped for
/// good. `job`: the stop is the Ctrl-Z key, which in raw mode the
/// terminal does not signal, so SIGTSTP goes to the whole process group
/// as the terminal's would (a wrapper in the job, `sh -c 'cellrast; …'`,
/// `make`, stops too, or the shell waiting on it would never see the job
/// stop); a SIGTSTP sent to this process alone stops it alone. Either
/// way the process itself stops by SIGSTOP, since it catches SIGTSTP:
/// the caller clears the stop flag its own SIGTSTP set. Returns whether
/// it stopped.
pub fn suspend(job: bool) -> bool {
    if !super::job::resumable() {
        return false;
    }
    restore();
    if job {
        let _ = rustix::process::kill_current_process_group(rustix::process::Signal::TSTP);
    }
    let _ = signal_hook::low_level::raise(signal_hook::consts::SIGSTOP);
    true
}

/// End the process by `signal`'s default action, as if the session had
/// not caught it: the terminal is restored first, and a shell then sees
/// 128 + `signal`, not a clean exit. Returns only if the signal's default
/// is not to end the process.
pub fn end_by(signal: i32) {
    restore();
    let _ = signal_hook::low_level::emulate_default_handler(signal);
}

/// Enter (again) raw mode, the alternate screen and the hidden cursor.
pub fn resume() -> std::io::Result<()> {
    crossterm::terminal::enable_raw_mode()?;
    ACTIVE.store(true, Ordering::SeqCst);
    let mut out = std::io::stdout();
    out.write_all(ENTER.as_bytes())?;
    out.flush()
}

impl Guard {
    /// Enter raw mode and the alternate screen, hide the cursor.
    pub fn enter() -> std::io::Result<Guard> {
        let signalled = Arc::new(AtomicUsize::new(0));
        for sig in ENDING {
            signal_hook::flag::register_usize(sig, Arc::clone(&signalled), sig as usize)?;
        }
        let resized = Arc::new(AtomicBool::new(false));
        signal_hook::flag::register(signal_hook::consts::SIGWINCH, Arc::clone(&resized))?;
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            restore();
            previous(info);
        }));
        let stop = Arc::new(AtomicBool::new(false));
        signal_hook::flag::register(signal_hook::consts::SIGTSTP, Arc::clone(&stop))?;
        let continued = Arc::new(AtomicBool::new(false));
        signal_hook::flag::register(signal_hook::consts::SIGCONT, Arc::clone(&continued))?;
        resume()?;
        Ok(Guard {
            signalled,
            resized,
            stop,
            continued,
        })
    }
}

impl Drop for Guard {
    fn drop(&mut self) {
        restore();
    }
}
