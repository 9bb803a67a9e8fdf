#![no_main]
//! Fuzz target `diff_png`: see `fuzz/harness.rs`.

mod harness {
    include!("../harness.rs");
}

libfuzzer_sys::fuzz_target!(|data: &[u8]| harness::diff_png(data));
