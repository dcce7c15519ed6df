//! The interactive state and its keys, as pure functions: a key and a
//! state give the next state, so every binding is tested without a
//! terminal.

use crate::cells::blit::Blit;
use crate::pipeline::{CulledView, RenderOptions};
use crate::scene::Camera;
use crate::shade::{Shading, Terms};

/// A key, as the session sees it (decoupled from crossterm's events).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Key {
    /// ←.
    Left,
    /// →.
    Right,
    /// ↑.
    Up,
    /// ↓.
    Down,
    /// Escape.
    Esc,
    /// Ctrl-C (raw mode delivers it as a key, not a signal).
    CtrlC,
    /// Ctrl-Z (likewise a key in raw mode): suspend, as a shell job.
    CtrlZ,
    /// Ctrl-L: redraw every cell (the screen's contents are not trusted).
    CtrlL,
    /// A printable character.
    Char(char),
}

/// Degrees per arrow or bracket press.
pub const STEP_DEG: f32 = 10.0;
/// Zoom factor per `+` / `-`.
pub const ZOOM_STEP: f32 = 1.15;

/// Everything the keys change.
#[derive(Clone, Debug, PartialEq)]
pub struct State {
    /// Degrees about the world Y axis (← →).
    pub yaw: f32,
    /// Degrees about the world X axis (↑ ↓).
    pub pitch: f32,
    /// Degrees about the world Z axis (`[` `]`).
    pub roll: f32,
    /// Camera distance divisor (`+` `-`), 1 = the scene's.
    pub zoom: f32,
    /// Spin paused (space).
    pub paused: bool,
    /// Shading mode (`s`).
    pub shading: Shading,
    /// How culled faces are shown (`c`).
    pub culled: CulledView,
    /// Blitter (`b`).
    pub blit: Blit,
    /// Illumination terms (`1` `2` `3`).
    pub terms: Terms,
    /// Key overlay shown (`?` `h`).
    pub help: bool,
    /// Quit requested.
    pub quit: bool,
    /// Suspend requested (Ctrl-Z); the session clears it once back.
    pub suspend: bool,
    /// A redraw of every cell requested (Ctrl-L): another program wrote
    /// over the screen, which the encoder, sending only what changed,
    /// would never mend. The session clears it.
    pub repaint: bool,
    /// Seconds the spin has run (the animation time), advanced by the
    /// wall clock between frames, so the scene spins at its speed
    /// whatever the frame rate reached.
    pub spin_time: f64,
    initial: Box<Option<State>>,
}

/// The longest step of the spin clock between two frames, seconds.
pub const MAX_STEP: f64 = 0.25;

/// The initial tilt: a little from above, so the top face shows.
pub const INITIAL_PITCH: f32 = 25.0;

impl State {
    /// The state at start (and after `r`), from the resolved options.
    #[must_use]
    pub fn new(opts: &RenderOptions) -> Self {
        let s = State {
            yaw: 0.0,
            pitch: INITIAL_PITCH,
            roll: 0.0,
            zoom: 1.0,
            paused: false,
            shading: opts.shading,
            culled: opts.culled,
            blit: opts.blit,
            terms: opts.terms,
            help: false,
            quit: false,
            suspend: false,
            repaint: false,
            spin_time: 0.0,
            initial: Box::new(None),
        };
        State {
            initial: Box::new(Some(s.clone())),
            ..s
        }
    }

    /// The state after `key`.
    #[must_use]
    pub fn on_key(&self, key: Key) -> State {
        let mut s = self.clone();
        // Caps Lock on: `Q` quits, `S` shades, as their lower case does.
        let key = match key {
            Key::Char(c) if c.is_ascii_uppercase() => Key::Char(c.to_ascii_lowercase()),
            other => other,
        };
        match key {
            Key::Left => s.yaw -= STEP_DEG,
            Key::Right => s.yaw += STEP_DEG,
            Key::Up => s.pitch -= STEP_DEG,
            Key::Down => s.pitch += STEP_DEG,
            // Esc closes the key overlay where it is shown, as a dialog's;
            // elsewhere it quits.
            Key::Esc if s.help => s.help = false,
            Key::Esc | Key::CtrlC | Key::Char('q') => s.quit = true,
            Key::CtrlZ => s.suspend = true,
            Key::CtrlL => s.repaint = true,
            Key::Char('[') => s.roll -= STEP_DEG,
            Key::Char(']') => s.roll += STEP_DEG,
            Key::Char(' ') => s.paused = !s.paused,
            Key::Char('+') | Key::Char('=') => s.zoom = (s.zoom * ZOOM_STEP).min(8.0),
            Key::Char('-') | Key::Char('_') => s.zoom = (s.zoom / ZOOM_STEP).max(0.2),
            Key::Char('s') => {
                s.shading = match s.shading {
                    Shading::Wireframe => Shading::Flat,
                    Shading::Flat => Shading::Gouraud,
                    Shading::Gouraud => Shading::Phong,
                    Shading::Phong => Shading::Wireframe,
                }
            }
            Key::Char('c') => s.culled = s.culled.next(),
            Key::Char('b') => {
                s.blit = match s.blit {
                    Blit::Ramp => Blit::Half,
                    Blit::Half => Blit::Braille,
                    Blit::Braille => Blit::Overdraw,
                    Blit::Overdraw => Blit::Ramp,
                }
            }
            Key::Char('1') => s.terms.ambient = !s.terms.ambient,
            Key::Char('2') => s.terms.diffuse = !s.terms.diffuse,
            Key::Char('3') => s.terms.specular = !s.terms.specular,
            Key::Char('?') | Key::Char('h') => s.help = !s.help,
            Key::Char('r') => {
                if let Some(init) = self.initial.as_ref().clone() {
                    s = State {
                        initial: Box::new(Some(init.clone())),
                        ..init
                    };
                }
            }
            Key::Char(_) => {}
        }
        s
    }

    /// Advance the spin by `dt` seconds, at most `max_step` (a stall — a
    /// slow frame, a lost second — does not jump the picture; the session
    /// passes [`MAX_STEP`] or 1.5 frame intervals, whichever is longer,
    /// so a low `--fps` still spins at the scene's speed), and not while
    /// paused.
    pub fn tick(&mut self, dt: f64, max_step: f64) {
        if !self.paused && dt.is_finite() && dt > 0.0 {
            self.spin_time += dt.min(max_step);
        }
    }

    /// Animation time, seconds.
    #[must_use]
    pub fn time(&self) -> f32 {
        self.spin_time as f32
    }

    /// The render options this state asks for.
    #[must_use]
    pub fn options(&self, base: &RenderOptions) -> RenderOptions {
        RenderOptions {
            shading: self.shading,
            culled: self.culled,
            blit: self.blit,
            terms: self.terms,
            rotate: [
                base.rotate[0] + self.pitch,
                base.rotate[1] + self.yaw,
                base.rotate[2] + self.roll,
            ],
            ..base.clone()
        }
    }

    /// The camera zoomed: a narrower field of view (perspective) or a
    /// smaller view height (orthographic), the camera where it stands. (It
    /// once moved towards its target, and at 8× walked into the object:
    /// the picture went blank, or broke into near-plane fragments.)
    #[must_use]
    pub fn camera(&self, base: &Camera) -> Camera {
        narrowed(base.clone(), self.zoom)
    }
}

/// Camera `c` with its field of view narrowed by `k`: the tangent of half
/// `fov_y` and an orthographic `height` divided by it (`k` under 1
/// widens). The zoom and the fit to a portrait pane are this one rule.
/// `k = 1` keeps `c` bit for bit (the round trip through tan and atan
/// moves 60° to 60.000004°).
fn narrowed(c: Camera, k: f32) -> Camera {
    if k == 1.0 {
        return c;
    }
    let half = (c.fov_y.to_radians() / 2.0).tan() / k;
    // Within (0°, 180°), and never past the scene's own extremes.
    let fov = (2.0 * half.atan()).to_degrees();
    Camera {
        fov_y: fov.clamp(c.fov_y.min(1e-3), c.fov_y.max(179.0)),
        // Finite and positive, as the scene's own is: a tiny height zoomed
        // in does not reach 0, nor a huge one widened ∞.
        height: (c.height / k).clamp(c.height.min(f32::MIN_POSITIVE), c.height.max(f32::MAX)),
        ..c
    }
}

/// The camera `c` fitted to a pane `image_aspect` wide for each unit of
/// height (cells × their aspect): in a portrait pane (under 1) the
/// field of view — `fov_y`, or an orthographic `height` — is widened so
/// that it spans the pane's width instead of its height, and the scene
/// fits across as it fits up and down in a landscape one (the session
/// only: `render` keeps DESIGN's vertical field of view). A landscape or
/// square pane, or an aspect that is not a positive number, keeps `c` bit
/// for bit.
#[must_use]
pub fn fit_to_pane(c: Camera, image_aspect: f32) -> Camera {
    match image_aspect > 0.0 && image_aspect < 1.0 {
        true => narrowed(c, image_aspect),
        false => c,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A portrait pane widens the field of view so that it spans the
    /// width: the horizontal half-angle's tangent there is the vertical
    /// one's of a landscape pane; landscape panes keep the camera bit for
    /// bit, and extreme aspects stay finite and under 180°.
    #[test]
    fn a_portrait_pane_fits_the_scene_across() {
        let base = Camera::default();
        let tan = |fov: f32| (fov.to_radians() / 2.0).tan();
        for aspect in [1.0, 1.7, 4.0, f32::NAN, 0.0, -1.0, f32::INFINITY] {
            assert_eq!(fit_to_pane(base.clone(), aspect), base, "{aspect}");
        }
        for aspect in [0.9, 0.5, 0.2] {
            let c = fit_to_pane(base.clone(), aspect);
            // Horizontal half-angle = atan(tan(vertical) · aspect).
            assert!((tan(c.fov_y) * aspect - tan(base.fov_y)).abs() < 1e-5, "{aspect}");
            assert!((c.height * aspect - base.height).abs() < 1e-5, "{aspect}");
            assert_eq!(
                Camera {
                    fov_y: base.fov_y,
                    height: base.height,
                    ..c
                },
                base
            );
        }
        for aspect in [1e-30, f32::MIN_POSITIVE] {
            let c = fit_to_pane(
                Camera {
                    height: 1e30,
                    ..base.clone()
                },
                aspect,
            );
            assert!(c.fov_y < 180.0 && c.fov_y >= base.fov_y, "{}", c.fov_y);
            assert!(c.height.is_finite() && c.height >= 1e30, "{}", c.height);
        }
    }

    fn start() -> State {
        State::new(&RenderOptions::default())
    }

    fn press(s: &State, keys: &[Key]) -> State {
        keys.iter().fold(s.clone(), |s, &k| s.on_key(k))
    }

    #[test]
    fn arrows_and_brackets_rotate() {
        let s = press(&start(), &[Key::Left, Key::Left, Key::Up, Key::Char(']')]);
        assert_eq!((s.yaw, s.pitch, s.roll), (-20.0, INITIAL_PITCH - 10.0, 10.0));
        let o = s.options(&RenderOptions::default());
        assert_eq!(o.rotate, [INITIAL_PITCH - 10.0, -20.0, 10.0]);
    }

    #[test]
    fn cycles_and_toggles() {
        let s = press(&start(), &[Key::Char('s')]);
        assert_eq!(s.shading, Shading::Wireframe);
        let s = press(&s, &[Key::Char('s'), Key::Char('s'), Key::Char('s')]);
        assert_eq!(s.shading, Shading::Phong);
        let s = press(&s, &[Key::Char('c')]);
        assert_eq!(s.culled, CulledView::Outline);
        let s = press(&s, &[Key::Char('c')]);
        assert_eq!(s.culled, CulledView::Markers);
        let s = press(&s, &[Key::Char('c')]);
        assert_eq!(s.culled, CulledView::Hidden);
        let s = press(&s, &[Key::Char('b')]);
        assert_eq!(s.blit, Blit::Half);
        let s = press(&s, &[Key::Char('3'), Key::Char('1')]);
        assert!(!s.terms.specular && !s.terms.ambient && s.terms.diffuse);
        let s = press(&s, &[Key::Char('?')]);
        assert!(s.help);
    }

    #[test]
    fn space_pauses_the_spin_clock() {
        let mut s = start();
        s.tick(0.02, MAX_STEP);
        s.tick(0.03, MAX_STEP);
        s = s.on_key(Key::Char(' '));
        s.tick(0.1, MAX_STEP);
        assert_eq!(s.spin_time, 0.05);
        s = s.on_key(Key::Char(' '));
        s.tick(0.01, MAX_STEP);
        assert!((s.time() - 0.06).abs() < 1e-6);
        // A stall counts as one short step; a clock gone wrong as none.
        s.tick(30.0, MAX_STEP);
        assert!((s.time() - 0.31).abs() < 1e-6);
        for bad in [f64::NAN, -1.0, f64::INFINITY] {
            s.tick(bad, MAX_STEP);
        }
        assert!((s.time() - 0.31).abs() < 1e-6);
        // At one frame a second, a second is a step.
        s.tick(1.0, MAX_STEP.max(1.5));
        assert!((s.time() - 1.31).abs() < 1e-6);
    }

    #[test]
    fn ctrl_z_asks_to_suspend() {
        let s = start().on_key(Key::CtrlZ);
        assert!(s.suspend && !s.quit);
    }

    #[test]
    fn esc_closes_the_help_and_quits_elsewhere() {
        let s = start().on_key(Key::Char('?'));
        let s = s.on_key(Key::Esc);
        assert!(!s.help && !s.quit);
        assert!(s.on_key(Key::Esc).quit);
        assert!(start().on_key(Key::Char('?')).on_key(Key::Char('q')).quit);
    }

    #[test]
    fn ctrl_l_asks_for_a_redraw_and_changes_nothing_else() {
        let s = start().on_key(Key::CtrlL);
        assert!(s.repaint);
        assert_eq!(State { repaint: false, ..s }, start());
    }

    #[test]
    fn zoom_narrows_the_view_and_is_bounded() {
        let s = press(&start(), &[Key::Char('+')]);
        let base = Camera::default();
        let c = s.camera(&base);
        assert_eq!(c.position, base.position, "the camera stays outside the scene");
        let tan = |c: &Camera| (c.fov_y.to_radians() / 2.0).tan();
        assert!((tan(&base) / tan(&c) - ZOOM_STEP).abs() < 1e-4);
        assert!((base.height / c.height - ZOOM_STEP).abs() < 1e-5);
        let near = press(&start(), &[Key::Char('+'); 40]);
        assert!((near.zoom - 8.0).abs() < 1e-6);
        let c = near.camera(&base);
        assert!(crate::camera::validate(&c).is_ok() && c.fov_y > 0.0, "{c:?}");
        let far = press(&start(), &[Key::Char('-'); 40]);
        assert!((far.zoom - 0.2).abs() < 1e-6);
        // Unzoomed, the scene's camera as it is; zoomed out from a wide
        // view, still a valid one.
        for fov in [30.0, 60.0, 179.5, 0.0005] {
            let wide = Camera {
                fov_y: fov,
                ..Camera::default()
            };
            assert_eq!(start().camera(&wide), wide);
            let out = far.camera(&wide);
            assert!(
                crate::camera::validate(&out).is_ok() && out.fov_y >= fov,
                "{fov}: {out:?}"
            );
        }
    }

    #[test]
    fn reset_and_quit() {
        let s = press(
            &start(),
            &[Key::Left, Key::Char('s'), Key::Char('+'), Key::Char('r')],
        );
        assert_eq!(s, start());
        for k in [Key::Char('q'), Key::Esc, Key::CtrlC] {
            assert!(start().on_key(k).quit);
        }
        assert!(!start().on_key(Key::Char('z')).quit);
        // With Caps Lock on too.
        assert!(start().on_key(Key::Char('Q')).quit);
        assert_eq!(start().on_key(Key::Char('S')), start().on_key(Key::Char('s')));
    }

    /// An orthographic height the scene accepts stays one zoomed: finite
    /// and positive (a subnormal one zoomed in once reached 0, and the
    /// session ended on an invalid camera).
    #[test]
    fn zoom_keeps_tiny_and_huge_heights_valid() {
        let near = press(&start(), &[Key::Char('+'); 40]);
        let far = press(&start(), &[Key::Char('-'); 40]);
        for height in [1e-45, f32::MIN_POSITIVE, 3e38, f32::MAX] {
            let base = Camera {
                projection: crate::scene::Projection::Orthographic,
                height,
                ..Camera::default()
            };
            assert!(crate::camera::validate(&base).is_ok(), "{height}");
            for s in [&near, &far] {
                let c = s.camera(&base);
                assert!(
                    crate::camera::validate(&c).is_ok(),
                    "{height} at {}: {c:?}",
                    s.zoom
                );
            }
        }
    }
}
