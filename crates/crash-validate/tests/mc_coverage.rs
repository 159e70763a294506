//! Criterion (b) for `crash mc`: the 2.5–97.5 % interval of each output
//! (crash_mc::run, 2000 samples per case) covers the truth in 95 ± 2 % of
//! the cases.
//!
//! Size: the documented study, 400 cases (docs/validation.md, seed 1;
//! the physics and samplers are optimised in test builds, Cargo.toml).
//! The two vehicles' intervals of a case share its model-error draw, so
//! the standard error of a coverage is counted over cases, not intervals:
//! √(0.95 · 0.05 / 400) = 1.1 %. A coverage passes when it is within
//! 95 ± 2 % up to one such standard error (91.9–98.1 %): the criterion,
//! short of what this many cases can resolve.
//!
//! The intervals sample each branch's model-error prior with the stated
//! inputs (crash_mc::model_error, the default): with the inputs alone the
//! damage rows covered 78 % (5.1) and 41 % (ΔV), finding 4 of
//! docs/validation.md.

use crash_validate::study::McOutput;
use crash_validate::StudyOptions;
use std::sync::OnceLock;

const CASES: usize = 400;

fn check(outputs: &[McOutput]) {
    static S: OnceLock<crash_validate::Summary> = OnceLock::new();
    let s = S.get_or_init(|| {
        let options = StudyOptions {
            cases: CASES,
            seed: 1,
            mc_samples: 2000,
            planted: false,
            ..Default::default()
        };
        crash_validate::validate(&options)
    });
    let mut problems = Vec::new();
    for &o in outputs {
        let c = s
            .coverage_of("crash mc 2.5–97.5 %", o.name())
            .unwrap_or_else(|| panic!("no coverage of {}", o.name()));
        assert_eq!(c.n, 2 * CASES, "{}: {} intervals", o.name(), c.n);
        let se = (0.95 * 0.05 / CASES as f64).sqrt();
        let (lo, hi) = (0.93 - se, 0.97 + se);
        println!("{}: {} of {} ({:.1} %)", o.name(), c.covered, c.n, 100.0 * c.rate);
        if !(lo..=hi).contains(&c.rate) {
            problems.push(format!(
                "{}: {} of {} covered ({:.1} %), outside 95 ± 2 % ± 1 se ({:.1}–{:.1} %)",
                o.name(),
                c.covered,
                c.n,
                100.0 * c.rate,
                100.0 * lo,
                100.0 * hi
            ));
        }
    }
    assert!(problems.is_empty(), "crash mc intervals: {}", problems.join("; "));
}

#[test]
fn crash_mc_95_percent_intervals_of_the_site_branch_cover_the_truth() {
    check(&[
        McOutput::ImpactSpeedSite,
        McOutput::DeltaVSite,
        McOutput::ForceAngleSite,
    ]);
}

#[test]
fn crash_mc_95_percent_intervals_of_the_damage_branch_cover_the_truth() {
    check(&[McOutput::ImpactSpeedDamage, McOutput::DeltaVDamage]);
}
