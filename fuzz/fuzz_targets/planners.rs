#![no_main]
//! Fuzz target `planners`: see `fuzz/harness.rs`.

mod harness {
    include!("../harness.rs");
}

libfuzzer_sys::fuzz_target!(|data: &[u8]| harness::planners(data));
