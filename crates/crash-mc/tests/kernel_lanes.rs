//! The kernel with its run-outs solved in SIMD lanes: four samples' eight
//! run-outs by `fast::runouts_x4` (each vehicle's four in one
//! `spin::solve_revised_x4` call, as `crash mc` groups them), then each sample's kernel with them
//! given (`Kernel::reconstruct_with_runouts_into`), against the kernel
//! solving them itself (`Kernel::reconstruct_into`): the same result,
//! every field (compared as their `Debug` text, which prints each `f64`
//! in full), on the samples the Monte Carlo run draws.

mod common;

use crash_core::case::Case;
use crash_core::reconstruct::fast::runouts_x4;
use crash_core::reconstruct::Reconstruction;
use crash_mc::mc::{chunk_rng, Plan};
use crash_mc::McOptions;

fn options() -> McOptions {
    McOptions {
        samples: 1000,
        seed: 3,
        threads: Some(1),
        model_error: true,
        outputs: crash_mc::outputs::Selection::Default,
    }
}

/// `quads` groups of four samples of `case`: the lanes' kernel (each
/// vehicle's four run-outs in one `runouts_x4` call) against the scalar's;
/// returns how many samples the kernel reconstructed.
fn compare(case: &Case, quads: usize) -> usize {
    let plan = Plan::new(case, &options()).expect("valid inputs");
    let kernel = plan.kernel.clone().expect("the kernel supports the case");
    let mut group = [case.clone(), case.clone(), case.clone(), case.clone()];
    let mut rng = chunk_rng(3, 0);
    let (mut lanes, mut scalar) = (Reconstruction::blank(case.mode), Reconstruction::blank(case.mode));
    let mut reconstructed = 0;
    for _ in 0..quads {
        for c in group.iter_mut() {
            plan.inputs.sample_into(&mut rng, c);
        }
        let [a, b, c, d] = &group;
        let runouts = runouts_x4([a, b, c, d]).expect("both vehicles have a run-out in revised mode");
        for (case, given) in group.iter().zip(runouts) {
            let x = kernel.reconstruct_with_runouts_into(case, given, &mut lanes);
            let y = kernel.reconstruct_into(case, &mut scalar);
            assert_eq!(x.is_some(), y.is_some());
            assert_eq!(format!("{x:?}"), format!("{y:?}"));
            if x.is_some() {
                assert_eq!(format!("{lanes:?}"), format!("{scalar:?}"));
                reconstructed += 1;
            } else {
                // Incomplete results; the separations are still compared.
                assert_eq!(format!("{:?}", lanes.separation), format!("{:?}", scalar.separation));
            }
        }
    }
    reconstructed
}

#[test]
fn lanes_kernel_equals_the_scalar_kernel_on_the_uncertain_intersection() {
    let case = crash_case::parse_case(
        include_str!("../../../examples/uncertain-intersection.toml"),
        crash_case::Format::Toml,
    )
    .expect("the example parses");
    let n = compare(&case, 2500);
    assert!(n > 9000, "{n} of 10 000 samples by the kernel");
}

#[test]
fn lanes_kernel_equals_the_scalar_kernel_on_ten_inputs() {
    let n = compare(&common::intersection_ten_inputs(), 2500);
    assert!(n > 9000, "{n} of 10 000 samples by the kernel");
}

#[test]
fn no_lanes_in_crash3_mode_or_without_a_run_out() {
    let case = common::intersection();
    let mut crash3 = case.clone();
    crash3.mode = crash_core::case::Mode::Crash3;
    let mut given = case.clone();
    given.vehicles[1].trajectory = None;
    given.vehicles[1].separation_speed = Some(10.0);
    assert!(runouts_x4([&case, &case, &given, &case]).is_none());
    assert!(runouts_x4([&case, &case, &case, &crash3]).is_none());
    assert!(runouts_x4([&case, &case, &case, &case]).is_some());
}
