//! Reconstruct examples/intersection.toml N times, for instruction counts
//! under valgrind (steady on a noisy machine, unlike wall time):
//!
//! ```text
//! cargo build --release -p crash --example callgrind_loop
//! valgrind --tool=callgrind target/release/examples/callgrind_loop 0
//! valgrind --tool=callgrind target/release/examples/callgrind_loop 10000
//! ```
//! (difference of the two totals) / 10000 = instructions per reconstruction.

fn main() {
    let text = include_str!("../../../examples/intersection.toml");
    let case = crash_case::parse_case(text, crash_case::Format::Toml).expect("the example parses");
    let n: usize = std::env::args().nth(1).and_then(|a| a.parse().ok()).unwrap_or(10_000);
    let mut sum = 0.0;
    for _ in 0..n {
        let r = crash_core::reconstruct::reconstruct(std::hint::black_box(&case));
        sum += r.site.vehicles[0].delta_v.unwrap_or(0.0);
    }
    println!("{sum}");
}
