//! Native timings of what the page asks the engine (docs/web.md, "Speed"):
//! the browser's are printed by crates/crash-cli/tests/web.rs on the same
//! case (examples/intersection.toml).

fn main() {
    divan::main();
}

const CASE: &str = include_str!("../../../examples/intersection.toml");

/// `bench_reconstruct(CASE, 100)`: parse once, then 100 reconstructions
/// (as the browser test times it; divide by 100).
#[divan::bench]
fn reconstruct() -> u32 {
    crash_wasm::bench_reconstruct(divan::black_box(CASE), 100)
}

/// The page's whole answer to an edit: `POST /api/run` (reconstruction,
/// pairs judged with their drivers, four diagrams, the JSON).
#[divan::bench]
fn api_run() -> u16 {
    crash_wasm::call("POST", "/api/run", divan::black_box(CASE)).status()
}
