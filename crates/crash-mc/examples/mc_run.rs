//! Monte Carlo of examples/intersection.toml with ten uncertain inputs
//! (tests/common), for peak memory and instruction counts:
//!
//! ```text
//! cargo build --release -p crash-mc --example mc_run
//! /usr/bin/time -v target/release/examples/mc_run 1000000 2     # "Maximum resident set size"
//! /usr/bin/time -v target/release/examples/mc_run 10000000 2
//! valgrind --tool=callgrind target/release/examples/mc_run 0 1        # the pilot alone
//! valgrind --tool=callgrind target/release/examples/mc_run 100000 1
//! ```
//! Arguments: samples (0: the pilot only), threads (default: all cores).

#[path = "../tests/common/mod.rs"]
mod common;

fn main() {
    let mut args = std::env::args().skip(1);
    let samples: u64 = args.next().and_then(|a| a.parse().ok()).unwrap_or(1_000_000);
    let threads: Option<usize> = args.next().and_then(|a| a.parse().ok());
    let case = common::intersection_ten_inputs();
    let options = crash_mc::McOptions {
        samples: samples.max(1),
        seed: 1,
        threads,
        model_error: true,
        outputs: crash_mc::outputs::Selection::Default,
    };
    if samples == 0 {
        let plan = crash_mc::mc::Plan::new(&case, &options).expect("valid inputs");
        println!("pilot only: {} outputs", plan.outputs.len());
        return;
    }
    let start = std::time::Instant::now();
    let mc = crash_mc::run(&case, &options).expect("valid inputs");
    let t = start.elapsed().as_secs_f64();
    let dv = mc.output("vehicle[1].delta_v").expect("tracked");
    println!(
        "{samples} samples in {t:.3} s: {:.0} samples/s; vehicle 1 delta-V mean {:.3} sd {:.3} mph",
        samples as f64 / t,
        dv.mean.unwrap_or(f64::NAN),
        dv.sd.unwrap_or(f64::NAN)
    );
}
