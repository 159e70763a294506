//! The criteria (issue 15, "Synthetic-truth studies") on a fixed
//! seed, at the size a debug build runs in a few seconds: 100 cases
//! (200 values per quantity, both vehicles), no Monte Carlo (that is
//! `tests/mc_coverage.rs`), every case refined clean and with two planted
//! errors.
//!
//! (a) the combined estimate's mean |error| is no worse than the better
//!     branch's (within 2 se of the paired difference) for the impact
//!     speeds, the delta-V and the PDOF, and better on average;
//! (b) the combined estimate's 95 % interval (± 1.96 sd) covers the truth
//!     in 95 ± 2 % of the cases. With 200 values the binomial se at 95 % is
//!     1.5 %, so ±2 % cannot be resolved here: the test allows ± 3 se
//!     (±4.6 %); docs/validation.md has the full-size run (400 cases, 800
//!     values per quantity, se 0.77 %), which is where ±2 % is judged;
//! (c) refine says "cannot be reconciled" on cases with a planted error
//!     far outside its uncertainty, and rarely on clean cases: the verdict
//!     (`crash_mc::refine`: T² of the pairs against χ²₉₉, Baarda's w-test
//!     per input and per crush profile at 3.29, a pinned input) fires on at
//!     most 5 % of the clean cases; on a separation course turned 30°, 60°,
//!     90° (6, 12, 18 sd) in at least 65, 80, 85 % of the cases; on a crush
//!     profile × 2, × 3, × 4 in at least 5, 30, 50 % (a deeper profile looks
//!     like a softer vehicle: the class stiffness and the damage prior
//!     allow it, docs/validation.md); on at least 90 % of the plants larger
//!     than the test's own minimal detectable bias for them; and it names
//!     the planted input in most of the course cases it flags. The
//!     thresholds are the measured rates less about 2 se (100 cases).
//!
//! A failure here is a finding about the model-error priors or the
//! verdict, not about this test: docs/validation.md gives the numbers and
//! the priors that would meet the criterion.

use crash_validate::study::{Estimator, Quantity};
use crash_validate::{StudyOptions, Summary};
use std::sync::OnceLock;

const CASES: usize = 100;
const SEED: u64 = 1;

fn summary() -> &'static Summary {
    static S: OnceLock<Summary> = OnceLock::new();
    S.get_or_init(|| {
        let options = StudyOptions {
            cases: CASES,
            seed: SEED,
            mc_samples: 0,
            ..Default::default()
        };
        let s = crash_validate::validate(&options);
        println!("{}", s.to_markdown());
        s
    })
}

/// The two-sided band of ± 3 binomial se around 95 % for n values.
fn band(n: usize) -> (f64, f64) {
    let se = (0.95 * 0.05 / n as f64).sqrt();
    (0.95 - 3.0 * se, 0.95 + 3.0 * se)
}

#[test]
fn a_the_combined_estimate_is_no_worse_than_the_better_branch_and_better_on_average() {
    let s = summary();
    let mut relative = Vec::new();
    for c in &s.comparisons {
        assert!(c.n >= 150, "{}: only {} values with both branches", c.quantity, c.n);
        assert!(
            c.no_worse,
            "{}: combined mean |error| {:.2} {u} against the {} branch's {:.2} {u}: worse by {:+.2} ± {:.2} (more than 2 se)",
            c.quantity,
            c.combined_mean_abs,
            c.better_branch,
            c.combined_mean_abs - c.difference,
            c.difference,
            c.difference_se,
            u = c.unit
        );
        relative.push(c.difference / (c.combined_mean_abs - c.difference));
    }
    let mean = relative.iter().sum::<f64>() / relative.len() as f64;
    assert!(
        mean < 0.0,
        "on average the combined estimate is {:+.1} % of the better branch's mean |error| away from it (should be below 0)",
        100.0 * mean
    );
}

#[test]
fn b_the_combined_95_percent_intervals_cover_the_truth() {
    let s = summary();
    for q in Quantity::ALL {
        let c = s
            .coverage_of("combined ± 1.96 sd", q.name())
            .unwrap_or_else(|| panic!("no coverage of the combined {}", q.name()));
        let (lo, hi) = band(c.n);
        assert!(
            (lo..=hi).contains(&c.rate),
            "combined {}: {} of {} covered ({:.1} %), outside 95 % ± 3 se ({:.1}–{:.1} %)",
            q.name(),
            c.covered,
            c.n,
            100.0 * c.rate,
            100.0 * lo,
            100.0 * hi
        );
    }
}

#[test]
fn c_refine_rarely_flags_clean_cases() {
    let clean = &summary().verdicts[0];
    assert_eq!(clean.n, CASES, "refine failed on {} clean cases", clean.failed);
    assert!(
        clean.rate <= 0.05,
        "false alarms on {} of {} clean cases ({:.1} %, allowed 5 %)",
        clean.flagged,
        clean.n,
        100.0 * clean.rate
    );
}

/// Planted kind k (1–3 the courses ±30°, ±60°, ±90°; 4–6 the crush profile
/// × 2, × 3, × 4) is flagged in at least `at_least` of the cases.
fn flags_planted(k: usize, at_least: f64) {
    let v = &summary().verdicts[k];
    assert_eq!(v.n, CASES, "refine failed on {} planted cases", v.failed);
    assert!(
        v.rate >= at_least,
        "{}: \"cannot be reconciled\" in {} of {} ({:.1} %, needed {:.0} %; clean cases {:.1} %); T²/limit median {:.2}, largest |w| median {:.2}",
        v.cases,
        v.flagged,
        v.n,
        100.0 * v.rate,
        100.0 * at_least,
        100.0 * summary().verdicts[0].rate,
        v.statistic_ratio_median,
        v.largest_w_median
    );
}

#[test]
fn c_refine_flags_a_separation_course_planted_30_degrees_off() {
    flags_planted(1, 0.65);
}

#[test]
fn c_refine_flags_a_separation_course_planted_60_and_90_degrees_off() {
    flags_planted(2, 0.80);
    flags_planted(3, 0.85);
}

#[test]
fn c_refine_flags_some_doubled_and_most_quadrupled_crush_profiles() {
    flags_planted(4, 0.05);
    flags_planted(5, 0.30);
    flags_planted(6, 0.50);
}

#[test]
fn c_refine_flags_the_plants_its_test_can_detect() {
    // The plants larger than the minimal detectable bias of their own
    // hypothesis (80 % power at α₀ = 0.1 %) are flagged at least as often as
    // that power says.
    let (mut n, mut flagged) = (0.0, 0.0);
    for v in &summary().verdicts[1..] {
        if let (Some(k), Some(r)) = (v.detectable, v.detectable_flagged_rate) {
            if k > 0 {
                n += k as f64;
                flagged += r * k as f64;
            }
        }
    }
    assert!(n >= 100.0, "only {n} plants above their detectable size");
    assert!(
        flagged / n >= 0.90,
        "{flagged} of {n} detectable plants flagged ({:.1} %)",
        100.0 * flagged / n
    );
}

#[test]
fn c_refine_names_the_planted_course_in_most_cases_it_flags() {
    let v = &summary().verdicts[1];
    let named = v.named.unwrap_or(0);
    assert!(
        named as f64 >= 0.75 * v.flagged as f64,
        "{}: the planted course named in {named} of the {} flagged cases",
        v.cases,
        v.flagged
    );
}

#[test]
fn every_case_has_both_branches_and_a_combination() {
    // Angular impacts only (20°–160°): the site branch always has a value.
    let s = summary();
    for q in Quantity::ALL {
        for e in [Estimator::Site, Estimator::Damage, Estimator::Combined] {
            let r = s.error(q, e).unwrap();
            assert_eq!(r.missing, 0, "{} of {}: {} missing", e.name(), q.name(), r.missing);
        }
    }
    assert_eq!(s.failure_count, 0, "{:?}", s.failures);
}
