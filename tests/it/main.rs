//! The command line's integration tests, one module per topic, in one
//! binary: they run the built `waterline`. The tests that measure the whole
//! process (the soak's allocator and resident memory, the live object
//! counts) keep binaries of their own: `tests/soak.rs`, `tests/lifetime.rs`.
//! The renderer's and the lab's integration tests are in their crates
//! (`crates/waterline/tests/it`, `crates/lab/tests/it`).

#[path = "../common/mod.rs"]
mod common;

mod bad_input;
mod bench;
mod scenes;
mod tradeoff;
mod window;
