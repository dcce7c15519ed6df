//! Fuzz target: raw bytes into `cellrast::fuzz::pipeline` (see src/fuzz.rs).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| cellrast::fuzz::pipeline(data));
