//! The parallel sampler against a plain single-threaded loop (the slow
//! oracle for the fast path): the same seed gives the same statistics bit
//! for bit, whatever the number of threads.

mod common;

use crash_core::agreement::AgreementOptions;
use crash_core::reconstruct::reconstruct;
use crash_mc::mc::{chunk_len, chunk_rng, chunks, stream_rng, Plan, BATCH_PER_THREAD, CHUNK};
use crash_mc::{run, McOptions};

/// One chunk more than two threads' batch and a partial one: several
/// batches (of `BATCH_PER_THREAD` chunks a thread) with one and two
/// threads, each batch's statistics slots used again, the generator
/// carried from one batch to the next, the merges in chunk order; chunks
/// shared unevenly with four threads.
const SAMPLES: u64 = (2 * BATCH_PER_THREAD as u64 + 1) * CHUNK + 77;
const SEED: u64 = 20_240_917;

fn options(threads: usize) -> McOptions {
    McOptions {
        samples: SAMPLES,
        seed: SEED,
        threads: Some(threads),
        model_error: true,
        outputs: crash_mc::outputs::Selection::All,
    }
}

/// After each sample's reconstruction, the branches' model errors drawn
/// from the same generator (crash_mc::model_error).
fn plain_model_error(
    plan: &Plan,
    rng: &mut rand_xoshiro::Xoshiro256PlusPlus,
    rec: &mut crash_core::reconstruct::Reconstruction,
) {
    let errors = plan.model_errors.as_ref().expect("sampled by default");
    errors.apply(&crash_mc::model_error::ModelErrors::draw(rng), rec);
}

#[test]
fn parallel_sampler_equals_a_plain_loop_bit_for_bit() {
    let case = common::intersection_ten_inputs();
    // The plain loop: one case, chunk after chunk, each chunk's statistics
    // from its own generator, added to the total in chunk order.
    let plan = Plan::new(&case, &options(1)).unwrap();
    let mut work = case.clone();
    // As the run does (Plan::run_chunk_with): no sample's pairs are judged,
    // so a sample with no value is explained by the same warnings (an
    // output that is always missing would otherwise list `pairs_disagree`
    // in the loop's reasons and not in the run's).
    work.options.agreement = AgreementOptions::off();
    let mut total = plan.stats();
    for c in 0..chunks(SAMPLES) {
        // Sample j of the chunk from its stream j mod 4.
        let mut streams: [_; 4] = std::array::from_fn(|l| stream_rng(SEED, c, l));
        let mut chunk = plan.stats();
        for j in 0..chunk_len(c, SAMPLES) as usize {
            let rng = &mut streams[j % 4];
            plan.inputs.sample_into(rng, &mut work);
            let mut rec = reconstruct(&work);
            plain_model_error(&plan, rng, &mut rec);
            chunk.push(&plan.layout, &plan.outputs, &rec);
        }
        total.merge(&chunk);
    }
    let plain = plan.result(&total, &options(1));
    assert_eq!(plain.samples, SAMPLES);

    for threads in [1, 2, 4] {
        let parallel = run(&case, &options(threads)).unwrap();
        // PartialEq on every f64, and the JSON text (shortest round-trip
        // digits): equal only if equal bit for bit.
        assert_eq!(parallel, plain, "{threads} threads");
        assert_eq!(
            serde_json::to_string(&parallel).unwrap(),
            serde_json::to_string(&plain).unwrap(),
            "{threads} threads"
        );
    }
}

#[test]
fn moments_agree_with_a_naive_computation() {
    // Mean and sd of one output from all its values kept in memory, summed
    // plainly: equal to the streaming statistics to rounding.
    let case = common::intersection_ten_inputs();
    let plan = Plan::new(&case, &options(1)).unwrap();
    let key = plan
        .outputs
        .iter()
        .position(|o| o.name == "vehicle[2].delta_v_damage")
        .unwrap();
    let out = &plan.outputs[key];
    let mut work = case.clone();
    let mut values = Vec::new();
    for c in 0..chunks(SAMPLES) {
        let mut streams: [_; 4] = std::array::from_fn(|l| stream_rng(SEED, c, l));
        for j in 0..chunk_len(c, SAMPLES) as usize {
            let rng = &mut streams[j % 4];
            plan.inputs.sample_into(rng, &mut work);
            let mut rec = reconstruct(&work);
            plain_model_error(&plan, rng, &mut rec);
            if let Some(v) = out.get(&rec) {
                values.push(v / out.factor);
            }
        }
    }
    let n = values.len() as f64;
    let mean = values.iter().sum::<f64>() / n;
    let sd = (values.iter().map(|v| (v - mean).powi(2)).sum::<f64>() / (n - 1.0)).sqrt();
    let mc = run(&case, &options(2)).unwrap();
    let o = mc.output("vehicle[2].delta_v_damage").unwrap();
    assert_eq!(o.count, values.len() as u64);
    approx::assert_relative_eq!(o.mean.unwrap(), mean, max_relative = 1e-12);
    approx::assert_relative_eq!(o.sd.unwrap(), sd, max_relative = 1e-9);
    // The median from the histogram, within its stated error of the exact
    // sample median.
    values.sort_by(f64::total_cmp);
    let exact = values[values.len() / 2];
    let p50 = o.percentile(50.0).unwrap();
    assert!(
        (p50.value - exact).abs() <= p50.error + 1e-12,
        "median {} vs {exact} (± {})",
        p50.value,
        p50.error
    );
}

#[test]
fn a_different_seed_gives_different_samples() {
    let case = common::intersection_ten_inputs();
    let a = run(
        &case,
        &McOptions {
            samples: 2000,
            seed: 1,
            threads: Some(1),
            model_error: true,
            outputs: crash_mc::outputs::Selection::All,
        },
    )
    .unwrap();
    let b = run(
        &case,
        &McOptions {
            samples: 2000,
            seed: 2,
            threads: Some(1),
            model_error: true,
            outputs: crash_mc::outputs::Selection::All,
        },
    )
    .unwrap();
    assert_ne!(a.outputs, b.outputs);
}

/// The samplers' path (warnings as codes alone) against the full
/// reconstruction, on sampled inputs of every example case with uncertain
/// inputs and of the ten-input intersection: equal values, the same codes
/// in the same order, and no message formatted.
#[test]
fn the_codes_path_equals_the_full_reconstruction() {
    use crash_core::reconstruct::{reconstruct_codes_into, Reconstruction};
    let mut cases = vec![common::intersection_ten_inputs()];
    for (name, text) in common::examples() {
        let case = crash_case::parse_case(&text, crash_case::Format::Toml).unwrap_or_else(|e| panic!("{name}: {e}"));
        if !case.uncertain.is_empty() {
            cases.push(case);
        }
    }
    assert!(cases.len() >= 2, "an example with uncertain inputs");
    let mut warned = 0;
    for case in &cases {
        let plan = Plan::new(
            case,
            &McOptions {
                model_error: false,
                ..options(1)
            },
        )
        .unwrap();
        let mut rng = chunk_rng(SEED, 0);
        let mut work = case.clone();
        let mut fast = Reconstruction::blank(case.mode);
        for _ in 0..2000 {
            plan.inputs.sample_into(&mut rng, &mut work);
            let full = reconstruct(&work);
            reconstruct_codes_into(&work, &mut fast);
            let codes = |r: &Reconstruction| r.warnings.iter().map(|w| w.code).collect::<Vec<_>>();
            assert_eq!(codes(&full), codes(&fast));
            assert!(fast.warnings.iter().all(|w| w.message.is_empty()));
            warned += usize::from(!full.warnings.is_empty());
            let mut without = full.clone();
            without.warnings = fast.warnings.clone();
            assert_eq!(without, fast);
        }
    }
    // The check means something only if warnings were raised.
    assert!(warned > 0, "no sample raised a warning");
}
