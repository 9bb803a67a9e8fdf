#![no_main]
//! Fuzz target `plan_check`: see `fuzz/harness.rs`.

mod harness {
    include!("../harness.rs");
}

libfuzzer_sys::fuzz_target!(|data: &[u8]| harness::plan_check(data));
