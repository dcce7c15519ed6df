//! The frame's counters: what each plan path computed.
//!
//! Input: the counts the span writers, shaders and the deferred resolve
//! add as they work (`pipeline::fragment`). Output: one [`Counters`] per
//! frame, in [`FrameInfo`](crate::pipeline::FrameInfo) and the JSON frame's
//! `counters`. Cost: a few additions per triangle (the span writers count
//! per triangle, not per sample).

/// What each plan path did, counted per sample shaded: the proof that a
/// skipped effect was not computed.
///
/// Under deferral (`fragment/defer.rs`) the two kinds of count part: a queued
/// sample is counted in `samples_shaded` (and `fragments`, `depth_tests`)
/// when its depth passes, but `illuminations` and the counts of what the
/// lighting computes (`diffuse` to `world_interpolated`) only for the
/// entries still live when the queue is lit at the end of the object. A
/// queued sample a later triangle hides is written but never lit, so
/// there `illuminations` can be below `samples_shaded`; written at once,
/// every sample is lit when written, hidden later or not.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct Counters {
    /// Fragments generated (before any depth test).
    pub fragments: u64,
    /// Depth comparisons made.
    pub depth_tests: u64,
    /// Samples written.
    pub samples_shaded: u64,
    /// Evaluations of the illumination model (any term).
    pub illuminations: u64,
    /// Evaluations that included the diffuse term.
    pub diffuse: u64,
    /// Evaluations that included the specular term.
    pub specular: u64,
    /// Distance attenuations computed.
    pub attenuation: u64,
    /// Per-sample light directions computed.
    pub light_dirs: u64,
    /// Per-sample view directions computed.
    pub view_dirs: u64,
    /// Normals interpolated and renormalised.
    pub normals_interpolated: u64,
    /// World positions interpolated.
    pub world_interpolated: u64,
    /// Colours interpolated.
    pub colors_interpolated: u64,
}

impl std::ops::AddAssign for Counters {
    fn add_assign(&mut self, o: Self) {
        // Destructured, so that a new counter cannot be left out.
        let Counters {
            fragments,
            depth_tests,
            samples_shaded,
            illuminations,
            diffuse,
            specular,
            attenuation,
            light_dirs,
            view_dirs,
            normals_interpolated,
            world_interpolated,
            colors_interpolated,
        } = o;
        self.fragments += fragments;
        self.depth_tests += depth_tests;
        self.samples_shaded += samples_shaded;
        self.illuminations += illuminations;
        self.diffuse += diffuse;
        self.specular += specular;
        self.attenuation += attenuation;
        self.light_dirs += light_dirs;
        self.view_dirs += view_dirs;
        self.normals_interpolated += normals_interpolated;
        self.world_interpolated += world_interpolated;
        self.colors_interpolated += colors_interpolated;
    }
}
