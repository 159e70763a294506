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
