#![no_main]
//! Fuzz target `scenario`: see `fuzz/harness.rs`.

mod harness {
    include!("../harness.rs");
}

libfuzzer_sys::fuzz_target!(|data: &[u8]| harness::scenario(data));
