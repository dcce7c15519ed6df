//! The deferred shader's queue: samples whose colour is due at the end
//! of their object.
//!
//! Input: what a deferred write ([`crate::pipeline::fragment::defer`])
//! leaves for a sample instead of a colour — its perspective weights and
//! the writing triangle — as one [`Deferred`] entry. Output: the same,
//! read once by the resolve at the end of the object, from the last entry
//! back (which of a sample's entries is live, the target's `covered`
//! says). Memory: 32 bytes per deferred sample.

use glam::Vec3A;

/// One deferred sample.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Deferred {
    /// The perspective weights `qᵢ = bᵢ/wᵢ` at the sample.
    pub q: Vec3A,
    /// The writing triangle's vertex indices (its corners are read at
    /// the resolve).
    pub tri: [u32; 3],
    /// The sample's index in the target.
    pub at: u32,
}

/// The queue of deferred samples.
#[derive(Clone, Debug, Default)]
pub struct GBuffer {
    /// The samples deferred since the last resolve, in write order.
    pub queue: Vec<Deferred>,
}
