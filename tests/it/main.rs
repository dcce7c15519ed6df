//! cellrast's integration tests: one binary, one module per stage.
//!
//! Property tests run `CELLRAST_CASES` cases each (default: a modest
//! number, so `cargo test` stays fast); set it higher for a long run:
//! `CELLRAST_CASES=20000 cargo test --release`.

mod common;

mod bench;
mod bresenham;
mod cli;
mod cluster;
mod demos;
mod encoder;
mod exact;
mod hard;
mod interactive;
mod interp;
mod light;
mod render;
mod scanline;
mod vt;
