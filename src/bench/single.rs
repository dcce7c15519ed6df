//! One setup timed (`cellrast bench --frames N`): render and encode per
//! frame measured separately, for comparisons with other renderers.
//!
//! Input: a resolved scene and options, a size, a frame count. Output: a
//! [`Single`] with medians. Render time is transform … blit; encode time is
//! the interactive diff encoder's. The frames are then rendered once more
//! between two readings of the thread's CPU time ([`super::cpu`]), whose
//! mean leaves out the time a virtual machine's host took away.

use std::time::Instant;

use super::{FPS, cpu, median};
use crate::config::Resolved;
use crate::encode::diff::DiffEncoder;
use crate::error::Error;
use crate::pipeline::Renderer;

/// One setup timed: render and encode per frame, bytes per frame.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Single {
    /// Grid size in cells.
    pub size: (u32, u32),
    /// Frames timed.
    pub frames: u32,
    /// Median render ms per frame (transform … blit).
    #[serde(serialize_with = "super::six_decimals")]
    pub ms_per_frame: f64,
    /// Mean render CPU ms per frame over a second pass of the frames (the
    /// thread's run time, without the host's steal); `None` where the
    /// kernel does not report it.
    #[serde(serialize_with = "super::six_decimals_opt")]
    pub render_cpu_ms_per_frame: Option<f64>,
    /// Median encode ms per frame (the interactive diff encoder).
    #[serde(serialize_with = "super::six_decimals")]
    pub encode_ms_per_frame: f64,
    /// Mean bytes per frame the interactive encoder would write.
    #[serde(serialize_with = "super::six_decimals")]
    pub bytes_per_frame: f64,
    /// Triangles per frame.
    pub triangles: u64,
    /// Mean triangles per frame culled with their whole cluster, before
    /// their vertices were transformed (part of the culled ones).
    #[serde(serialize_with = "super::six_decimals")]
    pub cluster_culled: f64,
}

/// Time one setup over `frames` frames (after a warm-up of 10).
pub fn run_single(r: &Resolved, size: (u32, u32), frames: u32) -> Result<Single, Error> {
    crate::config::check_frames(frames)?;
    // Timed as the terminal uses it: cells only.
    let mut renderer = Renderer::new(size.0, size.1, &r.opts)?.without_cell_values();
    let mut enc = DiffEncoder::new(r.color, crate::term::TOLERANCE);
    for i in 0..10 {
        renderer.render(&r.scene, &r.meshes, i as f32 / FPS, &r.opts)?;
    }
    let (mut render, mut encode, mut bytes, mut tris) = (Vec::new(), Vec::new(), 0usize, 0);
    let mut whole = 0u64;
    for i in 0..frames {
        let t0 = Instant::now();
        let info = renderer.render(&r.scene, &r.meshes, i as f32 / FPS, &r.opts)?;
        let t1 = Instant::now();
        bytes += enc.encode(renderer.grid()).len();
        let t2 = Instant::now();
        render.push((t1 - t0).as_secs_f64() * 1e3);
        encode.push((t2 - t1).as_secs_f64() * 1e3);
        tris = info.stats.triangles;
        whole += renderer.cluster_culled();
    }
    let cpu0 = cpu::thread_cpu();
    for i in 0..frames {
        renderer.render(&r.scene, &r.meshes, i as f32 / FPS, &r.opts)?;
    }
    let cpu1 = cpu::thread_cpu();
    Ok(Single {
        size,
        frames,
        ms_per_frame: median(render),
        render_cpu_ms_per_frame: cpu::ms_per(cpu0, cpu1, frames),
        encode_ms_per_frame: median(encode),
        bytes_per_frame: bytes as f64 / f64::from(frames),
        triangles: tris,
        cluster_culled: whole as f64 / f64::from(frames),
    })
}
