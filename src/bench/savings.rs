//! Plan savings: what each effect the plan skips for a scene would cost
//! if it were forced on.
//!
//! Input: a [`BenchScene`], its render options and an [`Effort`]. Output:
//! one [`Saving`] per effect the plan actually skips (depth test,
//! per-sample L and V, attenuation, zero-coefficient terms), each the
//! median ms per frame as planned and forced, timed in alternation at
//! the same animation times. Cost: two renders per timed frame per
//! effect.

use std::time::Instant;

use super::{BenchScene, Effort, FPS, median};
use crate::cells::blit::Blit;
use crate::error::Error;
use crate::pipeline::{RenderOptions, Renderer};
use crate::plan::Force;

/// What a skipped effect would cost if computed anyway.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Saving {
    /// Scene name.
    pub scene: String,
    /// The effect forced on.
    pub effect: String,
    /// Median ms per frame as planned.
    pub planned_ms: f64,
    /// Median ms per frame with the effect forced on.
    pub forced_ms: f64,
}

/// The grid the plan savings are measured on: the interactive mode's
/// 200×60 half blocks, where per-sample work dominates.
pub const SAVINGS_SIZE: (u32, u32) = (200, 60);

/// Median ms per frame of two settings, rendered at the same animation
/// times in alternating order, so drift in the machine's speed and the
/// scene's own variation hit both alike.
fn time_pair(
    s: &BenchScene,
    a: &RenderOptions,
    b: &RenderOptions,
    size: (u32, u32),
    effort: &Effort,
) -> Result<(f64, f64), Error> {
    let mut ra = Renderer::new(size.0, size.1, a)?;
    let mut rb = Renderer::new(size.0, size.1, b)?;
    for i in 0..effort.warmup {
        ra.render(&s.scene, &s.meshes, i as f32 / FPS, a)?;
        rb.render(&s.scene, &s.meshes, i as f32 / FPS, b)?;
    }
    let (mut ta, mut tb) = (Vec::new(), Vec::new());
    // Both at the same animation times, in alternating order.
    for i in 0..effort.frames {
        let t = i as f32 / FPS;
        for first in [i % 2 == 0, i % 2 != 0] {
            let (r, o, v) = if first {
                (&mut ra, a, &mut ta)
            } else {
                (&mut rb, b, &mut tb)
            };
            let t0 = Instant::now();
            r.render(&s.scene, &s.meshes, t, o)?;
            v.push(t0.elapsed().as_secs_f64() * 1e3);
        }
    }
    Ok((median(ta), median(tb)))
}

/// Time the scene under `base` as planned and with each skippable effect
/// forced on, on [`SAVINGS_SIZE`] in half blocks.
pub(super) fn plan_savings(
    s: &BenchScene,
    base: &RenderOptions,
    effort: &Effort,
) -> Result<Vec<Saving>, Error> {
    let base = &RenderOptions {
        blit: Blit::Half,
        ..base.clone()
    };
    // One effect forced at a time.
    let only = |set: fn(&mut Force)| {
        let mut f = Force::default();
        set(&mut f);
        f
    };
    let forces = [
        ("depth test", only(|f| f.depth_test = true)),
        ("per-sample L and V", only(|f| f.per_sample_geometry = true)),
        ("attenuation", only(|f| f.attenuation = true)),
        ("zero-coefficient terms", only(|f| f.zero_terms = true)),
    ];
    let plan = |force| crate::plan::Plan::new(&s.scene, &s.meshes, base.shading, base.terms, force);
    let planned = plan(Force::default());
    let mut out = Vec::new();
    for (name, force) in forces {
        // Only effects the plan actually skips for this scene.
        if plan(force) == planned {
            continue;
        }
        let opts = RenderOptions {
            force,
            ..base.clone()
        };
        let (planned_ms, forced_ms) = time_pair(s, base, &opts, SAVINGS_SIZE, effort)?;
        out.push(Saving {
            scene: s.name.clone(),
            effect: name.into(),
            planned_ms,
            forced_ms,
        });
    }
    Ok(out)
}
