//! Fuzz target: the body is [`modgen_fuzz::sweep_grid_toml`].
#![no_main]
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    modgen_fuzz::sweep_grid_toml(data);
});
