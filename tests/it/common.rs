//! Helpers shared by the integration tests.

#![allow(dead_code)]

use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::sync::OnceLock;
use std::time::Duration;

use cellrast::raster::{RasterMode, Rasterizer};
use glam::Vec2;
use proptest::test_runner::Config;

/// A proptest config with `default` cases, or `CELLRAST_CASES` if set.
pub fn cases(default: u32) -> Config {
    let n = std::env::var("CELLRAST_CASES")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(default);
    Config {
        cases: n,
        // Some strategies reject (e.g. non-convex quads); keep the budget
        // proportional when CELLRAST_CASES raises the count.
        max_global_rejects: n.saturating_mul(4).max(1024),
        failure_persistence: None,
        ..Config::default()
    }
}

/// Compare `actual` with `tests/golden/NAME`; `UPDATE_GOLDEN=1` rewrites it.
pub fn golden(name: &str, actual: &str) {
    let path = PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("tests/golden")
        .join(name);
    if std::env::var_os("UPDATE_GOLDEN").is_some() {
        std::fs::write(&path, actual).unwrap();
        return;
    }
    let expected = std::fs::read_to_string(&path)
        .unwrap_or_else(|_| panic!("missing golden file {}; run with UPDATE_GOLDEN=1", path.display()));
    if expected != actual {
        panic!(
            "frame differs from {} (UPDATE_GOLDEN=1 to accept)\n--- expected\n{expected}\n--- actual\n{actual}",
            path.display()
        );
    }
}

/// This test process's scratch directory, `cellrast-test-PID-N` in the
/// temporary directory: made new on first use, never one an earlier run
/// left behind. A PID comes round again (a run in a fresh PID namespace,
/// a container's, gets the same one each time), and a reused directory
/// may hold a file made unreadable (`0o000`) or be another user's, which
/// a test then cannot write. The directories of test processes that have
/// ended (their PID gone from `/proc`) are removed first, so that runs do
/// not pile them up; one whose PID is alive may be a run in progress, and
/// stays.
fn scratch() -> &'static Path {
    static DIR: OnceLock<PathBuf> = OnceLock::new();
    DIR.get_or_init(|| {
        let base = std::env::temp_dir();
        let pid = std::process::id();
        sweep(&base);
        (0u32..)
            .map(|n| base.join(format!("cellrast-test-{pid}-{n}")))
            .find(|dir| match std::fs::create_dir(dir) {
                Ok(()) => true,
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => false,
                Err(e) => panic!("cannot make {}: {e}", dir.display()),
            })
            .unwrap()
    })
}

/// Remove the `cellrast-test-PID-N` directories in `base` of processes
/// that have ended. Best effort: another user's, or one another run is
/// removing at the same moment, is left as it is.
fn sweep(base: &Path) {
    let Ok(entries) = std::fs::read_dir(base) else {
        return;
    };
    for entry in entries.flatten() {
        let name = entry.file_name();
        let Some(rest) = name.to_str().and_then(|n| n.strip_prefix("cellrast-test-")) else {
            continue;
        };
        let Some(Ok(pid)) = rest.split('-').next().map(str::parse::<u32>) else {
            continue;
        };
        if !Path::new(&format!("/proc/{pid}")).exists() {
            let _ = std::fs::remove_dir_all(entry.path());
        }
    }
}

/// A scratch directory `TAG` in this process's own [`scratch`] directory
/// (one tag per test module, so parallel tests never share a file name).
pub fn temp_dir(tag: &str) -> PathBuf {
    let dir = scratch().join(tag);
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// Write `contents` to `name` in [`temp_dir`]`(tag)`; its path.
pub fn temp(tag: &str, name: &str, contents: impl AsRef<[u8]>) -> PathBuf {
    let p = temp_dir(tag).join(name);
    std::fs::write(&p, contents).unwrap();
    p
}

/// The cellrast binary with `args`, in an environment that forces no
/// colour choice (the caller's `NO_COLOR` and the like removed).
fn cellrast(args: &[&str]) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_cellrast"));
    c.args(args)
        .env_remove("NO_COLOR")
        .env_remove("CLICOLOR_FORCE")
        .env_remove("FORCE_COLOR");
    c
}

/// Run the cellrast binary with `args`.
pub fn run(args: &[&str]) -> Output {
    cellrast(args).output().expect("run cellrast")
}

/// [`run`], with the CPU time (user and system) the process used. A bound
/// on that holds on a loaded machine, where one on wall time does not:
/// starved of the CPU, a refusal that takes 0.07 s of it took over 20 s.
pub fn run_cpu_timed(args: &[&str]) -> (Output, Duration) {
    use rustix::process::{Pid, WaitId, WaitIdOptions, waitid};
    use std::io::Read;
    fn drain(mut r: impl Read + Send + 'static) -> std::thread::JoinHandle<std::io::Result<Vec<u8>>> {
        std::thread::spawn(move || {
            let mut v = Vec::new();
            r.read_to_end(&mut v).map(|_| v)
        })
    }
    let mut child = cellrast(args)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("run cellrast");
    let stdout = drain(child.stdout.take().unwrap());
    let stderr = drain(child.stderr.take().unwrap());
    // Wait for it to end without reaping it: until then its /proc stat
    // keeps its times (utime and stime, the 12th and 13th fields after
    // the command name, in the kernel's USER_HZ = 100 ticks a second).
    waitid(
        WaitId::Pid(Pid::from_child(&child)),
        WaitIdOptions::EXITED | WaitIdOptions::NOWAIT,
    )
    .unwrap();
    let stat = std::fs::read_to_string(format!("/proc/{}/stat", child.id())).unwrap();
    let ticks: u64 = stat[stat.rfind(')').unwrap() + 1..]
        .split_whitespace()
        .skip(11)
        .take(2)
        .map(|t| t.parse::<u64>().unwrap())
        .sum();
    let status = child.wait().unwrap();
    let out = Output {
        status,
        stdout: stdout.join().unwrap().unwrap(),
        stderr: stderr.join().unwrap().unwrap(),
    };
    (out, Duration::from_millis(ticks * 10))
}

/// Stdout of a run that must succeed.
pub fn stdout_ok(args: &[&str]) -> String {
    let out = run(args);
    assert!(
        out.status.success(),
        "cellrast {args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    String::from_utf8(out.stdout).expect("utf-8 output")
}

/// Per-sample fragment counts of a set of triangles.
pub fn coverage(tris: &[[Vec2; 3]], w: u32, h: u32) -> Vec<u32> {
    coverage_by(RasterMode::Exact, tris, w, h)
}

/// [`coverage`] with the rasterizer `mode`; every span must lie in the grid.
pub fn coverage_by(mode: RasterMode, tris: &[[Vec2; 3]], w: u32, h: u32) -> Vec<u32> {
    let mut counts = vec![0u32; (w * h) as usize];
    let mut r = Rasterizer::new(mode, w, h);
    for &t in tris {
        r.fill(t, |s| {
            assert!(
                s.len >= 1 && s.x0 + s.len <= w && s.y < h,
                "span outside the grid: {s:?}"
            );
            for x in s.x0..s.x0 + s.len {
                counts[(s.y * w + x) as usize] += 1;
            }
        });
    }
    counts
}

/// A scene of one object, mesh `mesh` turned by `rotation` (degrees), seen
/// from `eye` by the default camera (which looks at the origin); the rest
/// of the scene its defaults.
pub fn one_object(mesh: &str, rotation: [f32; 3], eye: [f32; 3]) -> cellrast::scene::Scene {
    use cellrast::scene::{Camera, Object, Scene};
    Scene {
        camera: Camera {
            position: eye,
            ..Camera::default()
        },
        objects: vec![Object {
            mesh: mesh.into(),
            rotation,
            ..Object::default()
        }],
        ..Scene::default()
    }
}
