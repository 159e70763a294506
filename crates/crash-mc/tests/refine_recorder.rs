//! Issue 12: `crash refine` takes the event data recorder as evidence with
//! its uncertainty. examples/edr-intersection.toml with the SUV's
//! run-out friction uncertain (sd 0.05) and its recorded speed made higher
//! than the site's: the refinement, reconciling the recorder too, moves the
//! SUV's site impact speed toward the recorder's; without the recorder it
//! has no such pull.

use crash_core::edr::{checks, RecorderQuantity};
use crash_core::reconstruct::reconstruct;
use crash_mc::refine;

/// The example with the SUV's friction uncertain and its recorded
/// pre-crash speed `speed`.
fn case(speed: &str, recorder: bool) -> crash_core::case::Case {
    let text = include_str!("../../../examples/edr-intersection.toml");
    // The SUV's run-out is the second `friction = 0.75`.
    let at = text.rfind("friction = 0.75").unwrap();
    let mut text = format!(
        "{}friction = {{ value = 0.75, sd = 0.05 }}{}",
        &text[..at],
        &text[at + "friction = 0.75".len()..]
    );
    text = text.replacen("speed = \"55 km/h\"", &format!("speed = \"{speed}\""), 1);
    if !recorder {
        // Both recorders out: the [vehicle.edr] tables and their keys.
        let mut kept = Vec::new();
        let mut skipping = false;
        for line in text.lines() {
            if line.starts_with('[') {
                skipping = line.starts_with("[vehicle.edr]");
            }
            if !skipping {
                kept.push(line);
            }
        }
        text = kept.join("\n");
    }
    crash_case::parse_case(&text, crash_case::Format::Toml).unwrap()
}

/// The SUV's site impact speed (2.1) of a case, m/s.
fn site_speed(c: &crash_core::case::Case) -> f64 {
    reconstruct(c).site.vehicles[1].impact_speed.unwrap()
}

#[test]
fn the_recorder_pulls_the_refinement_toward_it() {
    // 62 km/h less 0.2 g for 1 s: 17.222 − 1.961 = 15.261 m/s (34.1 mph),
    // against the site's 29.9 mph.
    let with = case("62 km/h", true);
    let recorded = checks(&with, &reconstruct(&with))
        .rows
        .iter()
        .find(|r| r.vehicle == 1 && r.quantity == RecorderQuantity::ImpactSpeed)
        .unwrap()
        .recorder;
    assert!((recorded - (62.0 / 3.6 - 0.2 * 9.806_65)).abs() < 1e-9);
    let before = site_speed(&with);
    let refined = refine(&with).unwrap().refined_case(&with).unwrap();
    let after = site_speed(&refined);
    assert!(
        (after - recorded).abs() < (before - recorded).abs() - 0.05,
        "the SUV's site speed {before} → {after} m/s, recorded {recorded}"
    );
    // Without the recorder the same refinement leaves the speed nearer its start.
    let without = case("62 km/h", false);
    let alone = site_speed(&refine(&without).unwrap().refined_case(&without).unwrap());
    assert!(
        (after - recorded).abs() < (alone - recorded).abs(),
        "{after} vs {alone}"
    );
}

/// The verdict's test (T², the w-test) takes the recorder's rows with the
/// pairs': a recorded impact speed 31 % below both branches', with Part
/// 563's default accuracy, cannot be reconciled; the example's own
/// recorder can. By hand: 40 km/h less 0.2 g for 1 s is 11.111 − 1.961
/// = 9.150 m/s (20.47 mph), against the site's 29.85 mph and the
/// damage's 31.62 mph; its σ is √(1/3 + 1/12) = 0.645 km/h (0.40 mph).
#[test]
fn a_recorder_far_from_both_branches_cannot_be_reconciled() {
    let far = case("40 km/h", true);
    let row = *checks(&far, &reconstruct(&far))
        .rows
        .iter()
        .find(|r| r.vehicle == 1 && r.quantity == RecorderQuantity::ImpactSpeed)
        .unwrap();
    assert!((row.recorder - (40.0 / 3.6 - 0.2 * 9.806_65)).abs() < 1e-9);
    assert!(row.site_check.unwrap().disagrees && row.damage_check.unwrap().disagrees);
    let r = refine(&far).unwrap();
    assert!(!r.reconciled, "{:?}", r.findings);
    assert!(r.findings[0].contains("cannot be reconciled"), "{}", r.findings[0]);
    let test = r.test.as_ref().unwrap();
    assert!(test.global_fails(), "T² = {} limit {}", test.statistic, test.limit);
    // The pairs' 10 rows and the recorder's 8 (4 recorded values, each
    // against both branches).
    assert_eq!(test.differences.len(), 18);

    let consistent = case("55 km/h", true);
    let r = refine(&consistent).unwrap();
    assert!(r.reconciled, "{:?}", r.findings);
    let test = r.test.as_ref().unwrap();
    assert!(!test.global_fails(), "T² = {} limit {}", test.statistic, test.limit);
    assert_eq!(test.differences.len(), 18);
    // Without a recorder: the pairs' 10 rows alone.
    let without = case("40 km/h", false);
    let r = refine(&without).unwrap();
    assert_eq!(r.test.as_ref().unwrap().differences.len(), 10);
}
