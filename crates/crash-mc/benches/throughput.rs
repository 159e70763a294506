//! Monte Carlo throughput on examples/intersection.toml with ten uncertain
//! inputs (both run-outs spinning, both vehicles damaged): samples per
//! second on one thread and on all threads, and the per-sample path alone
//! (draw, write in place, reconstruct, accumulate) without the pilot run,
//! the reconstruction alone, full and by the fast path's kernel, the
//! statistics alone (a block of samples gathered and accumulated), and the
//! revised spin solution alone: two samples' four run-outs by four scalar
//! solves, by one call in four SIMD lanes (`spin::solve_revised_x4`), and
//! by two calls in two lanes, each vehicle's pair together
//! (`spin::solve_revised_x2`, as `crash mc` did before the ninth session), and four samples'
//! eight run-outs by two calls in four lanes, each vehicle's four together
//! (as `fast::runouts_x4`, which `crash mc` uses).
//!
//! ```text
//! cargo bench -p crash-mc --bench throughput
//! ```
//! divan prints the time per run and, with the item counter, samples/s.

#[path = "../tests/common/mod.rs"]
mod common;

use crash_core::reconstruct::{reconstruct_codes_into, Reconstruction};
use crash_mc::mc::Plan;
use crash_mc::stats::{Block, BLOCK};
use crash_mc::{run, McOptions};
use divan::counter::ItemsCount;

/// Samples per measured run: the pilot (10 000) is about 5 % of it.
const SAMPLES: u64 = 200_000;

fn main() {
    divan::main();
}

/// The command's defaults: model error sampled, the default outputs.
fn options(threads: Option<usize>) -> McOptions {
    McOptions {
        samples: SAMPLES,
        seed: 1,
        threads,
        model_error: true,
        outputs: crash_mc::outputs::Selection::Default,
    }
}

fn bench_threads(bencher: divan::Bencher, threads: Option<usize>) {
    let case = common::intersection_ten_inputs();
    let options = options(threads);
    bencher
        .counter(ItemsCount::new(SAMPLES))
        .bench(|| run(divan::black_box(&case), &options).expect("valid inputs"));
}

/// The whole command's work on one thread: pilot, samples, summary.
#[divan::bench(sample_count = 10)]
fn one_thread(bencher: divan::Bencher) {
    bench_threads(bencher, Some(1));
}

/// The same on every core (2 on the reference machine).
#[divan::bench(sample_count = 10)]
fn all_threads(bencher: divan::Bencher) {
    bench_threads(bencher, None);
}

/// The per-sample path alone, one thread: one sample per iteration.
#[divan::bench(sample_size = 2000)]
fn per_sample(bencher: divan::Bencher) {
    let case = common::intersection_ten_inputs();
    let plan = Plan::new(&case, &options(None)).expect("valid inputs");
    let mut work = case.clone();
    let mut stats = plan.stats();
    let mut rng = crash_mc::mc::chunk_rng(1, 0);
    let mut rec = Reconstruction::blank(case.mode);
    bencher.counter(ItemsCount::new(1u64)).bench_local(|| {
        plan.sample_into(&mut rng, &mut work, &mut rec);
        stats.push(&plan.layout, &plan.outputs, &rec);
    });
}

/// The reconstruction alone on the same samples, for the share of the time it takes.
#[divan::bench(sample_size = 2000)]
fn reconstruct_only(bencher: divan::Bencher) {
    let case = common::intersection_ten_inputs();
    let plan = Plan::new(&case, &options(None)).expect("valid inputs");
    let mut work = case.clone();
    let mut rng = crash_mc::mc::chunk_rng(1, 0);
    let mut rec = Reconstruction::blank(case.mode);
    bencher.counter(ItemsCount::new(1u64)).bench_local(|| {
        plan.inputs.sample_into(&mut rng, &mut work);
        reconstruct_codes_into(divan::black_box(&work), &mut rec);
    });
}

/// The fast path's kernel alone (`crash_core::reconstruct::fast`) on the
/// same samples: against `reconstruct_only`, what the kernel saves.
#[divan::bench(sample_size = 2000)]
fn kernel_only(bencher: divan::Bencher) {
    let case = common::intersection_ten_inputs();
    let plan = Plan::new(&case, &options(None)).expect("valid inputs");
    let kernel = plan.kernel.clone().expect("the kernel supports the intersection");
    let mut work = case.clone();
    let mut rng = crash_mc::mc::chunk_rng(1, 0);
    let mut rec = Reconstruction::blank(case.mode);
    bencher.counter(ItemsCount::new(1u64)).bench_local(|| {
        plan.inputs.sample_into(&mut rng, &mut work);
        kernel.reconstruct_into(divan::black_box(&work), &mut rec).is_some()
    });
}

/// The statistics alone: the tracked outputs of a block of samples
/// gathered as the run gathers them (the default outputs in straight-line
/// code, `Block::for_outputs`) and accumulated (`Stats::push_block`, four
/// outputs at a time), per sample.
#[divan::bench(sample_size = 50)]
fn statistics_block(bencher: divan::Bencher) {
    statistics(bencher, Block::for_outputs);
}

/// [`statistics_block`] with the outputs read from one copy of the
/// result's fields (`Block::new`: the path of a selection other than the
/// default), for the gathering's share.
#[divan::bench(sample_size = 50)]
fn statistics_block_from_fields(bencher: divan::Bencher) {
    statistics(bencher, |outputs| Block::new(outputs.len()));
}

fn statistics(bencher: divan::Bencher, new_block: fn(&[crash_mc::outputs::Output]) -> Block) {
    let case = common::intersection_ten_inputs();
    let plan = Plan::new(&case, &options(None)).expect("valid inputs");
    let mut work = case.clone();
    let mut rng = crash_mc::mc::chunk_rng(1, 0);
    let results: Vec<Reconstruction> = (0..BLOCK)
        .map(|_| {
            let mut rec = Reconstruction::blank(case.mode);
            plan.sample_into(&mut rng, &mut work, &mut rec);
            rec
        })
        .collect();
    let mut stats = plan.stats();
    let mut block = new_block(&plan.outputs);
    bencher.counter(ItemsCount::new(BLOCK as u64)).bench_local(|| {
        for rec in &results {
            if !block.gather(&plan.outputs, divan::black_box(rec)) {
                stats.mark_missing(&mut block, &plan.outputs, rec);
            }
            block.advance();
        }
        stats.push_block(&plan.layout, &mut block);
    });
}

/// The run-outs of `n` samples of the intersection (both vehicles each:
/// trajectory, k, λ, cap), as the run draws them.
fn sampled_runouts(n: usize) -> Vec<(crash_core::case::Trajectory, f64, f64, f64)> {
    let case = common::intersection_ten_inputs();
    let plan = Plan::new(&case, &options(None)).expect("valid inputs");
    let mut work = case.clone();
    let mut rng = crash_mc::mc::chunk_rng(1, 0);
    let mut out = Vec::with_capacity(2 * n);
    for _ in 0..n {
        plan.inputs.sample_into(&mut rng, &mut work);
        for v in &work.vehicles {
            let lever = crash_core::spin::lever_arm(work.options.lever_arm, v.body.front_axle, v.body.rear_axle);
            let t = v.trajectory.clone().expect("both vehicles have a run-out");
            out.push((t, v.body.yaw_radius, lever, work.options.rho_cap));
        }
    }
    out
}

/// One sampled run-out as the lane solvers take it.
fn revised(run: &(crash_core::case::Trajectory, f64, f64, f64)) -> crash_core::spin::RevisedRunout<'_> {
    let (trajectory, yaw_radius, lever, rho_cap) = run;
    crash_core::spin::RevisedRunout {
        trajectory,
        yaw_radius: *yaw_radius,
        lever: *lever,
        rho_cap: *rho_cap,
    }
}

/// Four sampled run-outs by four scalar revised solves (per run-out).
#[divan::bench(sample_size = 2000)]
fn spin_four_scalar(bencher: divan::Bencher) {
    let runs = sampled_runouts(512);
    let mut i = 0;
    bencher.counter(ItemsCount::new(4u64)).bench_local(|| {
        let four = &runs[i..i + 4];
        i = (i + 4) % runs.len();
        let r: [_; 4] = std::array::from_fn(|l| {
            let (t, k, lever, cap) = divan::black_box(&four[l]);
            crash_core::spin::solve_revised(t, *k, *lever, *cap)
        });
        r
    });
}

/// The same four run-outs in one call in lanes (per run-out).
#[divan::bench(sample_size = 2000)]
fn spin_four_lanes(bencher: divan::Bencher) {
    let runs = sampled_runouts(512);
    let mut i = 0;
    bencher.counter(ItemsCount::new(4u64)).bench_local(|| {
        let four = divan::black_box(&runs[i..i + 4]);
        i = (i + 4) % runs.len();
        crash_core::spin::solve_revised_x4(std::array::from_fn(|l| revised(&four[l])))
    });
}

/// The same four run-outs by two calls in two lanes, each vehicle of both
/// samples together (the grouping `crash mc` used before `fast::runouts_x4`; per run-out).
#[divan::bench(sample_size = 2000)]
fn spin_vehicle_pairs_lanes(bencher: divan::Bencher) {
    let runs = sampled_runouts(512);
    let mut i = 0;
    bencher.counter(ItemsCount::new(4u64)).bench_local(|| {
        let four = divan::black_box(&runs[i..i + 4]);
        i = (i + 4) % runs.len();
        let lane = |l: usize| revised(&four[l]);
        (
            crash_core::spin::solve_revised_x2([lane(0), lane(2)]),
            crash_core::spin::solve_revised_x2([lane(1), lane(3)]),
        )
    });
}

/// Four samples' eight run-outs by two calls in four lanes, each vehicle
/// of the four samples together (`fast::runouts_x4`'s grouping, as
/// `crash mc` draws them; per run-out).
#[divan::bench(sample_size = 2000)]
fn spin_vehicle_quads_lanes(bencher: divan::Bencher) {
    let runs = sampled_runouts(512);
    let mut i = 0;
    bencher.counter(ItemsCount::new(8u64)).bench_local(|| {
        let eight = divan::black_box(&runs[i..i + 8]);
        i = (i + 8) % runs.len();
        let lane = |l: usize| revised(&eight[l]);
        (
            crash_core::spin::solve_revised_x4([lane(0), lane(2), lane(4), lane(6)]),
            crash_core::spin::solve_revised_x4([lane(1), lane(3), lane(5), lane(7)]),
        )
    });
}
