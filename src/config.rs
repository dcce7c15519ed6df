//! Raw flags + environment → a resolved configuration.
//!
//! The environment (variables, whether stdout is a terminal, its size) is
//! captured once in an [`Env`] value, and every decision that depends on
//! it is a pure function of that value, so tests can inject any
//! environment.

use std::collections::BTreeMap;
use std::io::IsTerminal;

use crate::cells::blit::Blit;
use crate::cells::palette::ColorMode;
use crate::cells::ramp::Ramp;
use crate::cli::{ColorChoice, SceneArgs};
use crate::error::Error;
use crate::mesh::Mesh;
use crate::pipeline::{CulledView, RenderOptions};
use crate::scene::{self, MeshSpec, Object, Projection, Scene};

/// What the process knows about where it runs.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Env {
    /// Environment variables.
    pub vars: BTreeMap<String, String>,
    /// Whether stdout is a terminal.
    pub stdout_tty: bool,
    /// The terminal's size in cells (columns, rows), when there is one.
    pub term_size: Option<(u16, u16)>,
}

impl Env {
    /// The real environment of this process.
    #[must_use]
    pub fn from_process() -> Self {
        let stdout_tty = std::io::stdout().is_terminal();
        Env {
            vars: std::env::vars().collect(),
            stdout_tty,
            term_size: if stdout_tty {
                crossterm::terminal::size().ok()
            } else {
                None
            },
        }
    }

    /// The environment `--color auto` is resolved against for headless
    /// frames in `format`: asking for ANSI frames is asking for their
    /// colours, so their stdout counts as a terminal even when it is a
    /// file or a pipe (`NO_COLOR` and `TERM=dumb` still turn colour off,
    /// and `COLORTERM` and `TERM` still pick the depth).
    #[must_use]
    pub fn for_frames(&self, format: crate::encode::Format) -> Env {
        Env {
            stdout_tty: self.stdout_tty || format == crate::encode::Format::Ansi,
            ..self.clone()
        }
    }

    /// A variable's value, if set and non-empty.
    #[must_use]
    pub fn var(&self, name: &str) -> Option<&str> {
        self.vars.get(name).map(String::as_str).filter(|v| !v.is_empty())
    }
}

/// The default headless grid when there is no terminal to measure.
pub const DEFAULT_SIZE: (u32, u32) = (DEFAULT_TERMINAL.0 as u32, DEFAULT_TERMINAL.1 as u32);

/// The terminal size assumed where none is known (columns, rows).
pub const DEFAULT_TERMINAL: (u16, u16) = (80, 24);

/// A grid size: the explicit one, else the terminal's (one row short, so
/// printing it does not scroll), else 80×24. Returns the size and whether
/// it was explicit.
#[must_use]
pub fn resolve_size(explicit: Option<(u32, u32)>, env: &Env) -> ((u32, u32), bool) {
    if let Some(s) = explicit {
        return (s, true);
    }
    match env.term_size {
        Some((w, h)) if env.stdout_tty && w > 0 && h > 1 => ((u32::from(w), u32::from(h) - 1), false),
        _ => (DEFAULT_SIZE, false),
    }
}

/// The interactive session's grid, from the size the terminal reports
/// and what `fallback` gives: a dimension reported as 0 (a serial line, a
/// pseudo-terminal nobody sized) is taken from `fallback`, so the session
/// draws instead of showing an empty screen.
#[must_use]
pub fn session_size(reported: (u16, u16), fallback: (u16, u16)) -> (u16, u16) {
    let pick = |r: u16, f: u16| if r > 0 { r } else { f };
    (pick(reported.0, fallback.0), pick(reported.1, fallback.1))
}

/// The size a terminal that reports none is taken to have: `COLUMNS` and
/// `LINES` where they are set to whole numbers from 1 to 65,535, else
/// 80×24.
#[must_use]
pub fn unsized_terminal(env: &Env) -> (u16, u16) {
    let var = |name: &str, default: u16| {
        env.var(name)
            .and_then(|v| v.trim().parse::<u16>().ok())
            .filter(|&n| n > 0)
            .unwrap_or(default)
    };
    let (w, h) = DEFAULT_TERMINAL;
    (var("COLUMNS", w), var("LINES", h))
}

/// Whether the terminal `TERM` names can run the interactive session,
/// which moves the cursor and switches to the alternate screen: not a
/// `dumb` one (Emacs shells, some CI logs), which would print the escapes
/// as text.
pub fn check_interactive_term(env: &Env) -> Result<(), Error> {
    match env.vars.get("TERM").map(String::as_str) {
        Some("dumb") => Err(Error::invalid(
            "spin",
            "TERM=dumb: this terminal cannot move the cursor; for frames as text use `cellrast render`",
        )),
        _ => Ok(()),
    }
}

/// A float as an error message shows it: plain where that is short,
/// else in exponent form (`1e-30`, not thirty decimals).
#[must_use]
pub fn show_f32(x: f32) -> String {
    if x != 0.0 && x.is_finite() && !(1e-4..1e7).contains(&x.abs()) {
        format!("{x:e}")
    } else {
        format!("{x}")
    }
}

/// Validate `--cell-aspect`.
pub fn check_cell_aspect(a: f32) -> Result<f32, Error> {
    if a.is_finite() && (0.1..=10.0).contains(&a) {
        Ok(a)
    } else {
        Err(Error::invalid(
            "--cell-aspect",
            format!("expected a number from 0.1 to 10, got {}", show_f32(a)),
        ))
    }
}

/// A scene with its meshes, the options to draw it and the colour depth.
#[derive(Clone, Debug)]
pub struct Resolved {
    /// The scene, after `--mesh` and `--view-dir`.
    pub scene: Scene,
    /// One mesh per object.
    pub meshes: Vec<Mesh>,
    /// How to draw.
    pub opts: RenderOptions,
    /// The colour depth of the output.
    pub color: ColorMode,
    /// `TERM`, for an interactive recording's header (`xterm-256color`
    /// where unset).
    pub term: String,
    /// The files read: the scene file and its OBJ files (a `--record`
    /// must not overwrite one).
    pub inputs: Vec<std::path::PathBuf>,
}

/// The `TERM` a recording names when there is none (and the one a
/// headless recording always names: its bytes are the same for any).
pub const DEFAULT_TERM: &str = "xterm-256color";

/// How far from the origin a `--view-dir` camera sits.
const VIEW_DIR_DISTANCE: f32 = 10.0;

/// Resolve the scene flags against the environment. `interactive` picks
/// the default blitter: `half` on truecolor terminals, else `ramp`.
pub fn resolve(args: &SceneArgs, env: &Env, interactive: bool) -> Result<Resolved, Error> {
    let mut scene = match &args.scene {
        Some(p) => scene::load::load(p)?,
        None => Scene::default(),
    };
    if let Some(m) = &args.mesh {
        MeshSpec::parse(m)?;
        let first = scene.objects.first().cloned().unwrap_or_default();
        scene.objects = vec![Object {
            mesh: m.clone(),
            smooth: None,
            ..first
        }];
        // A --mesh path is relative to where the user is, not the scene.
        scene.base_dir = std::path::PathBuf::new();
    } else if args.scene.is_some() {
        scene::load::check_obj_paths(&scene)?;
    }
    if let Some(d) = args.view_dir {
        let d = crate::camera::direction(glam::Vec3::from(d))
            .ok_or_else(|| Error::invalid("--view-dir", "must not be the zero vector"))?;
        let c = &mut scene.camera;
        c.projection = Projection::Orthographic;
        c.position = (-d * VIEW_DIR_DISTANCE).to_array();
        c.target = [0.0; 3];
    }
    crate::camera::validate(&scene.camera)?;
    let meshes = scene.load_meshes()?;
    let inputs = args.scene.iter().cloned().chain(scene.obj_paths()).collect();
    let color = color_mode(args.color.unwrap_or(ColorChoice::Auto), env);
    let blit = args
        .blit
        .unwrap_or(if interactive && color == ColorMode::Truecolor {
            Blit::Half
        } else {
            Blit::Ramp
        });
    let ramp = match &args.ramp {
        Some(r) => Ramp::new(r)?,
        None => Ramp::default(),
    };
    let opts = RenderOptions {
        shading: args.shading.unwrap_or_default(),
        terms: args.terms.unwrap_or_default(),
        raster: args.raster.unwrap_or_default(),
        blit,
        aa: check_aa(args.aa.unwrap_or(1))?,
        ramp,
        cell_aspect: check_cell_aspect(args.cell_aspect.unwrap_or(2.0))?,
        culled: if args.show_culled {
            CulledView::Outline
        } else {
            CulledView::Hidden
        },
        rotate: args.rotate.unwrap_or([0.0; 3]),
        force: args.force.unwrap_or_default(),
    };
    Ok(Resolved {
        scene,
        meshes,
        opts,
        color,
        term: env
            .vars
            .get("TERM")
            .filter(|t| !t.is_empty())
            .map_or_else(|| DEFAULT_TERM.to_string(), Clone::clone),
        inputs,
    })
}

/// Validate `--aa`.
pub fn check_aa(n: u32) -> Result<u32, Error> {
    if matches!(n, 1 | 2 | 4) {
        Ok(n)
    } else {
        Err(Error::invalid("--aa", aa_why(&n.to_string())))
    }
}

/// Why an `--aa` value, `got` as written, is refused.
#[must_use]
pub fn aa_why(got: &str) -> String {
    format!("must be 1, 2 or 4, got {got}")
}

/// The lowest frame rate `render` and `spin` take: one frame in 1,000 s,
/// so frame i's time i / fps stays finite for every frame count (a rate
/// of 1e-45 made it ∞, and the frames blank).
pub const MIN_FPS: f32 = 0.001;

/// Validate `--fps`: finite, at least [`MIN_FPS`], and at most `max`
/// where the command has one (`spin`: 1000).
pub fn check_fps(fps: f32, max: Option<f32>) -> Result<f32, Error> {
    if fps.is_finite() && fps >= MIN_FPS && max.is_none_or(|m| fps <= m) {
        return Ok(fps);
    }
    let why = match max {
        Some(m) => format!("must be a number from {MIN_FPS} to {m}, got {}", show_f32(fps)),
        None => format!(
            "must be a finite number of at least {MIN_FPS}, got {}{}",
            show_f32(fps),
            crate::error::inf_note(&[fps])
        ),
    };
    Err(Error::invalid("--fps", why))
}

/// Validate `--frames`.
pub fn check_frames(n: u32) -> Result<u32, Error> {
    if n == 0 {
        Err(Error::invalid("--frames", "must be at least 1"))
    } else {
        Ok(n)
    }
}

/// Resolve `--color` against the environment (DESIGN §3): `NO_COLOR`
/// (non-empty) or `FORCE_COLOR=0|false` → none; `CLICOLOR_FORCE` /
/// `FORCE_COLOR` (non-empty, not `0`) force colour even off a terminal; otherwise no terminal or
/// `TERM=dumb` → none; then `COLORTERM=truecolor|24bit` or `FORCE_COLOR=3`
/// → truecolor, `TERM` containing `256` or `FORCE_COLOR=2` → 256, else 16.
#[must_use]
pub fn color_mode(choice: ColorChoice, env: &Env) -> ColorMode {
    match choice {
        ColorChoice::Truecolor => return ColorMode::Truecolor,
        ColorChoice::C256 => return ColorMode::C256,
        ColorChoice::C16 => return ColorMode::C16,
        ColorChoice::None => return ColorMode::None,
        ColorChoice::Auto => {}
    }
    if env.var("NO_COLOR").is_some() {
        return ColorMode::None;
    }
    // `FORCE_COLOR=0` (or `false`) asks for no colour, on a terminal too,
    // as Node's tools read it.
    if env
        .var("FORCE_COLOR")
        .is_some_and(|v| matches!(v.trim(), "0" | "false"))
    {
        return ColorMode::None;
    }
    let forced = ["CLICOLOR_FORCE", "FORCE_COLOR"]
        .iter()
        .any(|k| env.var(k).is_some_and(|v| v != "0" && v != "false"));
    let term = env.var("TERM").unwrap_or("");
    if !forced && (!env.stdout_tty || term == "dumb") {
        return ColorMode::None;
    }
    let colorterm = env.var("COLORTERM").unwrap_or("").to_ascii_lowercase();
    // `FORCE_COLOR=2` and `3` also name a depth, as Node's tools read them.
    let level = env.var("FORCE_COLOR").map_or(0, |v| match v.trim() {
        "3" => 3,
        "2" => 2,
        _ => 0,
    });
    if colorterm == "truecolor" || colorterm == "24bit" || level == 3 {
        ColorMode::Truecolor
    } else if term.contains("256") || level == 2 {
        ColorMode::C256
    } else {
        ColorMode::C16
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `--fps 1e300` parses as `inf`: the message says why it shows `inf`.
    #[test]
    fn fps_past_f32_is_said_to_read_as_inf() {
        let why = check_fps(f32::INFINITY, None).unwrap_err().to_string();
        assert!(why.contains("got inf (a number past ±3.4e38"), "{why}");
        let why = check_fps(0.0, None).unwrap_err().to_string();
        assert!(!why.contains("reads as inf"), "{why}");
        assert_eq!(check_fps(30.0, Some(1000.0)).unwrap(), 30.0);
    }

    #[test]
    fn size_comes_from_flag_then_terminal_then_default() {
        let mut env = Env::default();
        assert_eq!(resolve_size(None, &env), ((80, 24), false));
        env.stdout_tty = true;
        env.term_size = Some((120, 40));
        assert_eq!(resolve_size(None, &env), ((120, 39), false));
        assert_eq!(resolve_size(Some((10, 5)), &env), ((10, 5), true));
        env.term_size = Some((1, 1));
        assert_eq!(resolve_size(None, &env), ((80, 24), false));
    }

    #[test]
    fn a_terminal_reporting_no_size_is_taken_as_columns_and_lines_or_80x24() {
        let mut env = Env::default();
        assert_eq!(unsized_terminal(&env), (80, 24));
        env.vars.insert("COLUMNS".into(), "132".into());
        env.vars.insert("LINES".into(), " 43 ".into());
        assert_eq!(unsized_terminal(&env), (132, 43));
        for bad in ["0", "-5", "abc", "65536", ""] {
            env.vars.insert("LINES".into(), bad.into());
            assert_eq!(unsized_terminal(&env), (132, 24), "LINES={bad:?}");
        }
        let fallback = (132, 43);
        assert_eq!(session_size((0, 0), fallback), (132, 43));
        assert_eq!(session_size((100, 0), fallback), (100, 43));
        assert_eq!(session_size((0, 30), fallback), (132, 30));
        assert_eq!(session_size((1, 1), fallback), (1, 1), "a real 1x1 stays");
    }

    #[test]
    fn cell_aspect_must_be_finite_and_sane() {
        assert!(check_cell_aspect(2.0).is_ok());
        assert!(check_cell_aspect(0.0).is_err());
        assert!(check_cell_aspect(f32::NAN).is_err());
        assert!(check_cell_aspect(f32::INFINITY).is_err());
    }

    #[test]
    fn floats_in_messages_are_short() {
        assert_eq!(show_f32(2.5), "2.5");
        assert_eq!(show_f32(0.0), "0");
        assert_eq!(show_f32(1e-30), "1e-30");
        assert_eq!(show_f32(-3e38), "-3e38");
        assert_eq!(show_f32(f32::INFINITY), "inf");
        assert!(
            check_cell_aspect(1e-30)
                .unwrap_err()
                .to_string()
                .ends_with("got 1e-30")
        );
    }

    #[test]
    fn a_dumb_terminal_cannot_spin_and_the_rest_can() {
        let with = |term: Option<&str>| {
            let mut env = Env::default();
            if let Some(t) = term {
                env.vars.insert("TERM".into(), t.into());
            }
            check_interactive_term(&env)
        };
        let err = with(Some("dumb")).unwrap_err().to_string();
        assert!(err.contains("cellrast render"), "{err}");
        for ok in [
            None,
            Some("xterm-256color"),
            Some("tmux-256color"),
            Some("linux"),
            Some(""),
        ] {
            assert!(with(ok).is_ok(), "{ok:?}");
        }
    }
    fn env(tty: bool, vars: &[(&str, &str)]) -> Env {
        Env {
            vars: vars.iter().map(|(k, v)| (k.to_string(), v.to_string())).collect(),
            stdout_tty: tty,
            term_size: None,
        }
    }

    #[test]
    fn auto_follows_the_environment_branch_by_branch() {
        let auto = |e: &Env| color_mode(ColorChoice::Auto, e);
        let tc = [("COLORTERM", "truecolor"), ("TERM", "xterm-256color")];
        assert_eq!(auto(&env(true, &tc)), ColorMode::Truecolor);
        assert_eq!(auto(&env(true, &[("COLORTERM", "24bit")])), ColorMode::Truecolor);
        assert_eq!(auto(&env(true, &[("TERM", "xterm-256color")])), ColorMode::C256);
        assert_eq!(auto(&env(true, &[("TERM", "xterm")])), ColorMode::C16);
        assert_eq!(auto(&env(true, &[])), ColorMode::C16);
        // NO_COLOR wins over everything, but only when non-empty.
        assert_eq!(auto(&env(true, &[("NO_COLOR", "1"), tc[0]])), ColorMode::None);
        assert_eq!(auto(&env(true, &[("NO_COLOR", ""), tc[0]])), ColorMode::Truecolor);
        assert_eq!(
            auto(&env(true, &[("NO_COLOR", "1"), ("CLICOLOR_FORCE", "1")])),
            ColorMode::None
        );
        // Not a terminal, or a dumb one: none, unless forced.
        assert_eq!(auto(&env(false, &tc)), ColorMode::None);
        assert_eq!(auto(&env(true, &[("TERM", "dumb")])), ColorMode::None);
        assert_eq!(
            auto(&env(false, &[("CLICOLOR_FORCE", "1"), tc[0]])),
            ColorMode::Truecolor
        );
        assert_eq!(
            auto(&env(false, &[("FORCE_COLOR", "1"), ("TERM", "dumb")])),
            ColorMode::C16
        );
        assert_eq!(auto(&env(false, &[("FORCE_COLOR", "0")])), ColorMode::None);
        // `FORCE_COLOR=0` turns colour off on a terminal too.
        assert_eq!(auto(&env(true, &[("FORCE_COLOR", "0"), tc[0]])), ColorMode::None);
        assert_eq!(auto(&env(true, &[("FORCE_COLOR", "false")])), ColorMode::None);
        // FORCE_COLOR's levels name a depth; a terminal's own is not lowered.
        assert_eq!(auto(&env(false, &[("FORCE_COLOR", "2")])), ColorMode::C256);
        assert_eq!(auto(&env(false, &[("FORCE_COLOR", "3")])), ColorMode::Truecolor);
        assert_eq!(
            auto(&env(true, &[("FORCE_COLOR", "2"), tc[0]])),
            ColorMode::Truecolor
        );
        assert_eq!(auto(&env(true, &[("FORCE_COLOR", "true")])), ColorMode::C16);
        // An explicit choice ignores the environment.
        assert_eq!(
            color_mode(ColorChoice::C256, &env(false, &[("NO_COLOR", "1")])),
            ColorMode::C256
        );
    }
}
