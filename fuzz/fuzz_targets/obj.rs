//! Fuzz target: raw bytes into `cellrast::fuzz::obj` (see src/fuzz.rs).
#![no_main]

libfuzzer_sys::fuzz_target!(|data: &[u8]| cellrast::fuzz::obj(data));
