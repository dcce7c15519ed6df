//! `cellrast spin`: the interactive session.
//!
//! Input: a resolved scene and options, the frame rate, an optional
//! recording path, the size to take where the terminal reports none. Output: frames on the terminal until a quit key or a
//! signal. Each frame: drain input (pure [`state::State::on_key`]), render
//! at the spin clock's time (wall-clock seconds spun, so the scene turns at
//! its speed whatever frame rate is reached), compose the status line, encode
//! the difference from the last frame ([`DiffEncoder`]), write it in one
//! `write`, then wait for the next deadline with `poll` (so keys are seen
//! at once). The [`guard::Guard`] restores the terminal on every exit.

pub mod guard;
pub mod input;
pub mod job;
pub mod state;
pub mod status;

use std::io::{IsTerminal, Write};
use std::path::Path;
use std::sync::atomic::Ordering;
use std::time::{Duration, Instant};

use crate::cells::Grid;
use crate::config::Resolved;
use crate::encode::diff::DiffEncoder;
use crate::error::Error;
use crate::pipeline::{FrameInfo, Renderer};
use input::{Input, Reader};
use state::State;
use status::Timings;

/// Environment variable that makes the session panic after that many
/// frames: a test hook for the panic-restores-the-terminal path.
pub const PANIC_HOOK_VAR: &str = "CELLRAST_TEST_PANIC_AFTER_FRAMES";

/// Truecolor steps per channel under which a colour change is not redrawn.
pub const TOLERANCE: u8 = 2;

/// The session's render side: renderer sized to the terminal, encoder,
/// the composed grid.
struct Screen {
    size: (u16, u16),
    renderer: Option<Renderer>,
    blit: crate::cells::blit::Blit,
    grid: Grid,
    /// The scene, copied once; each frame sets its camera.
    scene: Option<crate::scene::Scene>,
}

impl Screen {
    fn new(size: (u16, u16)) -> Self {
        Screen {
            size,
            renderer: None,
            blit: crate::cells::blit::Blit::Ramp,
            // Made by `render`, once the renderer has accepted the size.
            grid: Grid::new(0, 0),
            scene: None,
        }
    }

    /// The composed grid at `w × h`, kept from frame to frame (every cell
    /// is written again: the scene's rows by the paste, the status row
    /// whole).
    fn grid_of(&mut self, w: u32, h: u32) {
        if (self.grid.width(), self.grid.height()) != (w, h) {
            self.grid = Grid::new(w, h);
        }
    }

    /// Render the scene part (all rows but the status line).
    fn render(&mut self, r: &Resolved, s: &State) -> Result<Option<FrameInfo>, Error> {
        let (w, h) = (u32::from(self.size.0), u32::from(self.size.1));
        let scene_h = h.saturating_sub(1);
        if w == 0 || scene_h == 0 {
            self.grid_of(w, h);
            return Ok(None);
        }
        let opts = s.options(&r.opts);
        if self.renderer.is_none() || self.blit != opts.blit {
            // The terminal encoder reads only the cells. A terminal past
            // the target's limits is refused here, before its cells are
            // allocated (65535×65535 cells would be 51 GB).
            self.renderer = Some(Renderer::new(w, scene_h, &opts)?.without_cell_values());
            self.blit = opts.blit;
        }
        self.grid_of(w, h);
        let scene = self.scene.get_or_insert_with(|| r.scene.clone());
        // Fitted to the pane: a portrait pane widens the field of view to
        // span its width (`state::fit_to_pane`).
        let aspect = w as f32 / (scene_h as f32 * opts.cell_aspect);
        scene.camera = state::fit_to_pane(s.camera(&r.scene.camera), aspect);
        let Some(renderer) = self.renderer.as_mut() else {
            return Ok(None);
        };
        let info = renderer.render(scene, &r.meshes, s.time(), &opts)?;
        self.grid.paste(0, 0, renderer.grid());
        Ok(Some(info))
    }
}

/// The terminal's size, `no_size`'s where it reports none
/// ([`crate::config::session_size`]).
fn terminal_size(no_size: (u16, u16)) -> std::io::Result<(u16, u16)> {
    Ok(crate::config::session_size(crossterm::terminal::size()?, no_size))
}

/// Run the interactive session until quit. Returns the signal that ended
/// it, if one did: the caller ends the process by it
/// ([`guard::end_by`]) once everything is written. A terminal that reports
/// 0 columns or rows is taken to have `no_size`'s
/// ([`crate::config::session_size`]).
pub fn run(r: &Resolved, fps: f32, record: Option<&Path>, no_size: (u16, u16)) -> Result<Option<i32>, Error> {
    if !std::io::stdin().is_terminal() || !std::io::stdout().is_terminal() {
        return Err(Error::invalid(
            "spin",
            "needs a terminal on stdin and stdout; for frames in a pipe or file use `cellrast render`",
        ));
    }
    crate::config::check_fps(fps, Some(1000.0))?;
    let size = terminal_size(no_size)?;
    let mut cast = match record {
        Some(p) => Some(crate::encode::cast::create(
            p,
            (u32::from(size.0), u32::from(size.1)),
            &r.term,
            &r.inputs,
        )?),
        None => None,
    };
    let guard = guard::Guard::enter()?;
    let result = frame_loop(r, fps, (size, no_size), &guard, cast.as_mut());
    let signal = guard.signalled.load(Ordering::SeqCst);
    drop(guard);
    if let Some(c) = cast {
        c.finish()?;
    }
    // A signal that ended the session decides how it ends, even when the
    // terminal it took away failed the last write.
    match i32::try_from(signal).ok().filter(|&s| s > 0) {
        Some(s) => Ok(Some(s)),
        None => result.map(|()| None),
    }
}

fn frame_loop(
    r: &Resolved,
    fps: f32,
    (size, no_size): ((u16, u16), (u16, u16)),
    guard: &guard::Guard,
    mut cast: Option<&mut crate::encode::cast::CastFile>,
) -> Result<(), Error> {
    let interval = Duration::from_secs_f64(1.0 / f64::from(fps));
    // The spin clock's longest step: a stall, or 1.5 frames at a low rate.
    let longest = state::MAX_STEP.max(1.5 / f64::from(fps));
    let mut state = State::new(&r.opts);
    let mut screen = Screen::new(size);
    let mut encoder = DiffEncoder::new(r.color, TOLERANCE);
    let mut timings = Timings::default();
    let mut frame: u64 = 0;
    let mut rate = status::Rate::default();
    let mut deadline = Instant::now();
    let mut out = std::io::stdout();
    let mut reader = Reader::default();
    // Test hook: prove the panic path restores the terminal (tests/it).
    let panic_after: Option<u64> = std::env::var(PANIC_HOOK_VAR).ok().and_then(|v| v.parse().ok());
    // Whether this pass draws the frame the clock is due for (then the
    // spin advances after it) or redraws at once for a key.
    let mut timed = true;
    // When the last timed frame was drawn: the spin advances by the time
    // since.
    let mut last_timed = Instant::now();
    // A recording's times are the session's, less the time it was stopped:
    // played back, it runs as it ran, however far the frame rate fell
    // short of `--fps` (it once stamped frame / fps, and a session that
    // reached 31 of 60 fps played back twice as fast).
    let started = Instant::now();
    let mut stopped = Duration::ZERO;
    let mut this_pass = Instant::now();
    loop {
        if panic_after.is_some_and(|n| frame >= n) {
            panic!("{PANIC_HOOK_VAR} reached");
        }
        // When the last pass began (a stop from outside fell after it).
        let pass_began = std::mem::replace(&mut this_pass, Instant::now());
        // Read what input is pending (one read), without blocking.
        if apply(reader.wait(Duration::ZERO)?, &mut state).is_none() {
            return Ok(()); // the terminal is gone
        }
        if state.quit || guard.signalled.load(Ordering::SeqCst) != 0 {
            return Ok(());
        }
        // Ctrl-Z or SIGTSTP: give the terminal back and stop; SIGCONT
        // (ours, or after a SIGSTOP we could not see) enters our modes
        // again and redraws every cell, whatever the shell left there.
        let key = std::mem::take(&mut state.suspend);
        let stop = key | guard.stop.swap(false, Ordering::SeqCst);
        let stop_began = Instant::now();
        // How long the session was stopped, if it was.
        let was_stopped = if stop && guard::suspend(key) {
            // Our own SIGTSTP (the group's) set the flag again.
            guard.stop.store(false, Ordering::SeqCst);
            // Ended while stopped (a hang-up, SIGTERM): end now, by that
            // signal, without drawing again.
            if guard.signalled.load(Ordering::SeqCst) != 0 {
                return Ok(());
            }
            guard.continued.store(false, Ordering::SeqCst);
            Some(stop_began.elapsed())
        } else if guard.continued.swap(false, Ordering::SeqCst) {
            // Stopped from outside (SIGSTOP, then SIGCONT): the time since
            // the last pass, less a frame's wait, was stopped.
            Some(pass_began.elapsed().saturating_sub(interval))
        } else {
            None
        };
        if let Some(gap) = was_stopped {
            stopped += gap;
            rate.restart();
            last_timed = Instant::now();
            guard::resume()?;
            guard.resized.store(true, Ordering::SeqCst);
        }
        let stamp = started.elapsed().saturating_sub(stopped).as_secs_f64();
        if std::mem::take(&mut state.repaint) {
            encoder.invalidate();
        }
        if guard.resized.swap(false, Ordering::SeqCst) {
            let size = terminal_size(no_size)?;
            screen = Screen::new(size);
            encoder.invalidate();
            if let Some(c) = cast.as_deref_mut() {
                c.resize(stamp, u32::from(size.0), u32::from(size.1))?;
            }
        }
        let t0 = Instant::now();
        let info = screen.render(r, &state)?;
        let t1 = Instant::now();
        if state.help {
            status::overlay(&mut screen.grid);
        }
        let h = screen.grid.height();
        if h > 0 {
            let text = status::line(
                &state,
                info.as_ref().map(|i| &i.stats),
                r.color,
                &timings,
                screen.grid.width(),
            );
            let grey = Some([200, 200, 200]);
            // The whole row: the help overlay may have drawn on it.
            let w = screen.grid.width() as usize;
            screen.grid.text(0, h - 1, &format!("{text:<w$}"), grey);
        }
        let bytes = encoder.encode(&screen.grid);
        let t2 = Instant::now();
        out.write_all(bytes.as_bytes())?;
        out.flush()?;
        if let Some(c) = cast.as_deref_mut() {
            c.frame(stamp, bytes)?;
        }
        timings.render_ms = (t1 - t0).as_secs_f64() * 1e3;
        timings.encode_ms = (t2 - t1).as_secs_f64() * 1e3;
        timings.bytes = bytes.len();
        // The frame rate counts the clock's frames, not redraws for keys.
        if timed && let Some(fps) = rate.frame(t0) {
            timings.fps = Some(fps);
        }
        if timed {
            state.tick((t0 - last_timed).as_secs_f64(), longest);
            last_timed = t0;
            frame += 1;
            deadline += interval;
            let now = Instant::now();
            if deadline < now {
                deadline = now; // behind: do not try to catch up in a burst
            }
        }
        // Wait for the next deadline, waking for input at once: a key is
        // drawn now (at a low --fps the next frame may be seconds away),
        // without advancing the spin.
        timed = true;
        while let Some(left) = deadline.checked_duration_since(Instant::now()) {
            if left.is_zero() {
                break;
            }
            let Some(keys) = apply(reader.wait(left)?, &mut state) else {
                return Ok(());
            };
            let woken = [&guard.resized, &guard.stop, &guard.continued]
                .iter()
                .any(|f| f.load(Ordering::SeqCst))
                || guard.signalled.load(Ordering::SeqCst) != 0;
            if keys > 0 || woken {
                timed = false;
                break;
            }
        }
    }
}

/// Apply keys to the state: how many, or `None` when the terminal has
/// gone away.
fn apply(input: Input, state: &mut State) -> Option<usize> {
    match input {
        Input::Closed => None,
        Input::Keys(keys) => {
            for &k in &keys {
                *state = state.on_key(k);
            }
            Some(keys.len())
        }
    }
}
