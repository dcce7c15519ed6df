//! The terminal guard: raw mode, alternate screen and hidden cursor on
//! entry; all of it undone on drop, on panic and on signals.
//!
//! [`Guard::enter`] installs a panic hook that restores the terminal before
//! the panic message prints (then calls the previous hook), and
//! [`restore`] is idempotent, so every exit path — return, `?`, panic —
//! leaves the terminal as it was. Signals whose default is to end the
//! process and that a user or the system sends ([`ENDING`]: SIGTERM,
//! SIGHUP, SIGINT, SIGQUIT, SIGUSR1/2, the timers', the resource limits')
//! set a flag the frame loop checks, so they exit through the same drop.

use std::io::Write;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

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

/// Holds the terminal in raw mode on the alternate screen until dropped.
#[derive(Debug)]
pub struct Guard {
    /// Set when one of [`ENDING`] arrives.
    pub signalled: Arc<AtomicBool>,
    /// Set when SIGWINCH arrives (the terminal was resized).
    pub resized: Arc<AtomicBool>,
}

impl Guard {
    /// Enter raw mode and the alternate screen, hide the cursor.
    pub fn enter() -> std::io::Result<Guard> {
        let signalled = Arc::new(AtomicBool::new(false));
        for sig in ENDING {
            signal_hook::flag::register(sig, Arc::clone(&signalled))?;
        }
        let resized = Arc::new(AtomicBool::new(false));
        signal_hook::flag::register(signal_hook::consts::SIGWINCH, Arc::clone(&resized))?;
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            restore();
            previous(info);
        }));
        crossterm::terminal::enable_raw_mode()?;
        ACTIVE.store(true, Ordering::SeqCst);
        let mut out = std::io::stdout();
        out.write_all(b"\x1b[?1049h\x1b[?25l\x1b[H\x1b[2J")?;
        out.flush()?;
        Ok(Guard { signalled, resized })
    }
}

impl Drop for Guard {
    fn drop(&mut self) {
        restore();
    }
}
