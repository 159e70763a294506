//! Issue 12: event data recorders as a third line of evidence, from the
//! case file to the triples. Every expected number is a hand calculation
//! written out here, or a figure of 49 CFR Part 563.

mod common;

use common::{error_at, ok};
use crash_core::edr::{checks, RecorderQuantity};
use crash_core::reconstruct::reconstruct;
use crash_core::uncertain::Target;
use crash_core::units::{G, KMH, MPH};

// The collision built forward (by hand):
//
// Two cars of 3000 lb each. Vehicle 1 on course 0° at U1 = 30 mph,
// vehicle 2 on course 90° at U2 = 20 mph; a perfectly plastic impact, so
// both leave with the common velocity
//   v = (M1 U1 e1 + M2 U2 e2) / (M1 + M2) = ((30, 0) + (0, 20)) / 2 = (15, 10) mph,
//   U_s = √(15² + 10²) = √325 = 18.027 756 mph, ν_s = atan(10/15) = 33.690 068°.
// Speed changes in space: ΔV1 = (15, 10) − (30, 0) = (−15, +10) mph,
// ΔV2 = (15, 10) − (0, 20) = (15, −10) mph.
// On each vehicle's own axes (x forward along its course, y to its right,
// i.e. along its course + 90°):
//   vehicle 1 (course 0°):  x = (1, 0), y = (0, 1):   ΔV_x = −15, ΔV_y = +10 mph;
//   vehicle 2 (course 90°): x = (0, 1), y = (−1, 0):  ΔV_x = −10, ΔV_y = −15 mph.
// Vehicle 1's recorder sampled its speed 1.5 s before impact while braking
// at 0.1 g: v = U1 + 0.1 g × 1.5 s = 13.4112 + 1.470 997 5 = 14.882 197 5 m/s.
const U_S: f64 = 18.027_756_377_319_946; // mph, √325
const NU_S: f64 = 33.690_067_525_979_78; // deg, atan(10/15)
const SAMPLED: f64 = 14.882_197_5; // m/s

/// The forward-built case with `edr1` and `edr2` as the recorders' tables
/// (empty: none) and `v2_separation` vehicle 2's separation keys.
fn case_text(edr1: &str, edr2: &str, v2_separation: &str) -> String {
    let vehicle = |n: usize, course: f64, separation: &str, edr: &str| {
        let edr = if edr.is_empty() {
            String::new()
        } else {
            format!("\n[vehicle.edr]\n{edr}\n")
        };
        format!(
            "[[vehicle]]\nname = \"car {n}\"\nweight = 3000\nfront_axle = 42\nrear_axle = 60\nyaw_radius = 50\n\
             approach_course = {course}\n{separation}\n{edr}\n"
        )
    };
    let both = format!("separation_course = {NU_S}\nseparation_speed = {U_S}");
    let second = if v2_separation.is_empty() {
        both.as_str()
    } else {
        v2_separation
    };
    format!(
        "title = \"forward-built intersection\"\nunits = \"us\"\n\n{}{}",
        vehicle(1, 0.0, &both, edr1),
        vehicle(2, 90.0, second, edr2)
    )
}

fn edr1() -> String {
    format!(
        "speed = \"{SAMPLED} m/s\"\ntime_before_impact = 1.5\ndeceleration = 0.1\n\
         delta_v_longitudinal = \"-15 mph\"\ndelta_v_lateral = \"10 mph\""
    )
}

const EDR2: &str = "impact_speed = \"20 mph\"\ndelta_v_longitudinal = \"-10 mph\"\ndelta_v_lateral = \"-15 mph\"";

fn close(a: f64, b: f64, tol: f64, what: &str) {
    assert!((a - b).abs() <= tol, "{what}: {a} against {b}");
}

#[test]
fn a_forward_built_case_returns_the_recorder_values_it_implies() {
    let case = ok(&case_text(&edr1(), EDR2, ""));
    let rec = reconstruct(&case);
    let check = checks(&case, &rec);
    let expect = [
        (0, RecorderQuantity::ImpactSpeed, 30.0),
        (0, RecorderQuantity::DeltaVLongitudinal, -15.0),
        (0, RecorderQuantity::DeltaVLateral, 10.0),
        (1, RecorderQuantity::ImpactSpeed, 20.0),
        (1, RecorderQuantity::DeltaVLongitudinal, -10.0),
        (1, RecorderQuantity::DeltaVLateral, -15.0),
    ];
    assert_eq!(check.rows.len(), expect.len());
    for (row, (i, q, mph)) in check.rows.iter().zip(expect) {
        let what = format!("{} of vehicle {}", q.name(), i + 1);
        assert_eq!((row.vehicle, row.quantity), (i, q), "{what}");
        // The recorder's value: 30 mph from the braked sample by hand.
        close(row.recorder / MPH, mph, 1e-9, &what);
        // The site branch (2.1, 2.3 on the body axes) gives it back.
        close(row.site.unwrap() / MPH, mph, 1e-9, &what);
        let j = row.site_check.expect("judged");
        assert!(!j.disagrees && j.difference.abs() < 1e-9, "{what}: {j:?}");
        // No damage data: no damage half.
        assert!(row.damage.is_none() && row.damage_check.is_none());
    }
    // Over-determined momentum: vehicle 1's 30 mph gives vehicle 2 its
    // 20 mph with nothing left across its course, and conversely.
    assert_eq!(check.surplus.len(), 2);
    close(
        check.surplus[0].other_speed / MPH,
        20.0,
        1e-9,
        "vehicle 2 from vehicle 1's speed",
    );
    close(
        check.surplus[1].other_speed / MPH,
        30.0,
        1e-9,
        "vehicle 1 from vehicle 2's speed",
    );
    assert!(check
        .surplus
        .iter()
        .all(|s| s.residual.abs() < 1e-9 && !s.check.unwrap().disagrees));
    let codes: Vec<&str> = rec.warnings.iter().map(|w| w.code.as_str()).collect();
    assert!(!codes.contains(&"recorder_disagrees"), "{codes:?}");
    assert!(!codes.contains(&"recorder_momentum_residual"), "{codes:?}");
    // The braking between the sample and impact is a known limit.
    assert!(codes.contains(&"recorder_speed_braking"), "{codes:?}");
}

#[test]
fn a_recorder_beyond_its_accuracy_is_flagged_and_one_within_is_not() {
    // Vehicle 2's speed read 26 mph against the site's 20 mph: σ_site =
    // max(5 % × 20 mph, 1 mph) = 1 mph (docs/output.md), σ_recorder =
    // √(1/3 + 1/12) km/h = 0.401 mph, 2σ = 2.155 mph < 6 mph.
    let wrong = "impact_speed = \"26 mph\"";
    let case = ok(&case_text("", wrong, ""));
    let rec = reconstruct(&case);
    let row = checks(&case, &rec).rows[0];
    let j = row.site_check.unwrap();
    close(j.difference / MPH, -6.0, 1e-9, "site − recorder");
    close(
        j.limit / MPH,
        2.0 * (1.0f64 + (0.645_497_224 * KMH / MPH).powi(2)).sqrt(),
        1e-6,
        "2σ",
    );
    assert!(j.disagrees);
    let flagged: Vec<_> = rec.warnings.iter().filter(|w| w.code == "recorder_disagrees").collect();
    assert_eq!(flagged.len(), 1, "{:?}", rec.warnings);
    assert!(
        flagged[0].message.contains("impact speed, vehicle 2"),
        "{}",
        flagged[0].message
    );
    // The momentum surplus sees it too: 26 mph on 90° leaves 6 mph × M2/M1
    // × |sin 90°| = 6 mph across vehicle 1's course.
    let s = checks(&case, &rec).surplus[0];
    close(s.residual.abs() / MPH, 6.0, 1e-9, "residual");
    assert!(rec.warnings.iter().any(|w| w.code == "recorder_momentum_residual"));
    // 21 mph is within: 1 mph < 2.155 mph.
    let case = ok(&case_text("", "impact_speed = \"21 mph\"", ""));
    let rec = reconstruct(&case);
    assert!(!checks(&case, &rec).rows[0].site_check.unwrap().disagrees);
    assert!(!rec.warnings.iter().any(|w| w.code == "recorder_disagrees"));
}

#[test]
fn the_default_accuracies_are_those_of_part_563() {
    // 49 CFR § 563.8 Table III: speed ±1 km/h, delta-V ±10 %, both reported
    // in 1 km/h; read as rectangular bounds with the rounding (GUM F.2.2.1):
    // σ = √(b²/3 + r²/12).
    let case = ok(&case_text(&edr1(), EDR2, ""));
    let sd = |t: Target| case.uncertain.iter().find(|u| u.target == t).unwrap().distribution.sd();
    let speed = (1.0f64 / 3.0 + 1.0 / 12.0).sqrt() * KMH;
    close(sd(Target::RecorderSpeed(0)), speed, 1e-12, "speed");
    close(sd(Target::RecorderSpeed(1)), speed, 1e-12, "impact speed");
    let dv = |mph: f64| {
        let b = 0.10 * mph * MPH / KMH; // km/h
        (b * b / 3.0 + 1.0 / 12.0).sqrt() * KMH
    };
    close(sd(Target::RecorderLongitudinal(0)), dv(15.0), 1e-12, "ΔV_x 1");
    close(sd(Target::RecorderLateral(0)), dv(10.0), 1e-12, "ΔV_y 1");
    close(sd(Target::RecorderLateral(1)), dv(15.0), 1e-12, "ΔV_y 2");
    // The paths are the case file's, as any uncertain input's.
    let paths: Vec<&str> = case.uncertain.iter().map(|u| u.path.as_str()).collect();
    assert!(paths.contains(&"vehicle[1].edr.speed") && paths.contains(&"vehicle[2].edr.impact_speed"));
    // A stated uncertainty replaces the default.
    let stated = "impact_speed = { value = \"20 mph\", sd = \"2 mph\" }";
    let case = ok(&case_text("", stated, ""));
    let rec = reconstruct(&case);
    close(checks(&case, &rec).rows[0].recorder_sigma / MPH, 2.0, 1e-12, "stated σ");
}

#[test]
fn the_recorded_speed_stands_in_for_a_missing_run_out() {
    // Vehicle 2's separation speed left out (its course kept): momentum
    // with vehicle 1's recorded 30 mph gives vehicle 2 its 20 mph and its
    // separation speed 18.03 mph, as the stopped-vehicle case does with 0.
    let case = ok(&case_text(
        "impact_speed = \"30 mph\"",
        "",
        &format!("separation_course = {NU_S}"),
    ));
    let rec = reconstruct(&case);
    close(rec.site.vehicles[0].impact_speed.unwrap() / MPH, 30.0, 1e-9, "U_o1");
    close(rec.site.vehicles[1].impact_speed.unwrap() / MPH, 20.0, 1e-9, "U_o2");
    close(
        rec.site.vehicles[1].delta_v.unwrap() / MPH,
        325f64.sqrt(),
        1e-9,
        "ΔV2 = |(15, −10)|",
    );
    assert!(
        rec.warnings.iter().any(|w| w.code == "site_from_recorder"),
        "{:?}",
        rec.warnings
    );
    let row = checks(&case, &rec).rows[0];
    assert!(row.site_from_recorder && row.site_check.is_none());
    // The solved separation speed is an output of its own: sqrt(325) mph,
    // the common velocity's; the run-out's (1.6a) stays unknown.
    close(
        rec.separation_speed_from_momentum[1].unwrap() / MPH,
        U_S,
        1e-9,
        "U_s2 from momentum",
    );
    assert!(rec.separation_speed_from_momentum[0].is_none() && rec.separation[1].speed.is_none());
    // Without the recorder the momentum solution has no data.
    let case = ok(&case_text("", "", &format!("separation_course = {NU_S}")));
    let rec = reconstruct(&case);
    assert!(rec.site.vehicles[1].impact_speed.is_none());
    assert!(rec.warnings.iter().any(|w| w.code == "no_site_data"));
    assert_eq!(rec.separation_speed_from_momentum, [None, None]);
}

#[test]
fn impossible_recordings_name_field_value_and_rule() {
    let refused = |edr: &str, path: &str, value: &str, words: &str| {
        let e = error_at(&case_text(edr, "", ""), path);
        assert_eq!(e.value, value, "{e}");
        assert!(e.rule.contains(words), "{e}");
    };
    refused(
        "records_lateral = false\ndelta_v_longitudinal = -10\ndelta_v_lateral = 4",
        "vehicle[1].edr.delta_v_lateral",
        "4",
        "records only longitudinal",
    );
    refused(
        "delta_v_longitudinal = -10\nwindow = -0.1",
        "vehicle[1].edr.window",
        "-0.1",
        "must be > 0",
    );
    refused(
        "speed = 40\ntime_before_impact = -0.5",
        "vehicle[1].edr.time_before_impact",
        "-0.5",
        "after impact",
    );
    refused(
        "speed = 40\ntime_before_impact = 1\nimpact_speed = 38",
        "vehicle[1].edr.impact_speed",
        "38",
        "not both",
    );
    refused(
        "delta_v_longitudinal = -10\ndeceleration = 0.3",
        "vehicle[1].edr.deceleration",
        "0.3",
        "needs the recorded pre-crash speed",
    );
    refused(
        "speed = 40\ntime_before_impact = 1\ndeceleration = 3",
        "vehicle[1].edr.deceleration",
        "3",
        "≤ 2",
    );
    refused(
        "speed = -5\ntime_before_impact = 1",
        "vehicle[1].edr.speed",
        "-5",
        "≥ 0",
    );
    refused("speed = 40", "vehicle[1].edr.time_before_impact", "", "missing");
    refused(
        "complete = false",
        "vehicle[1].edr",
        "{ complete = false }",
        "neither a speed nor a delta-V",
    );
    refused(
        "windw = 0.15\nspeed = 40\ntime_before_impact = 1",
        "vehicle[1].edr.windw",
        "",
        "did you mean \"window\"",
    );
    refused(
        "delta_v_longitudinal = -10\ncomplete = \"no\"",
        "vehicle[1].edr.complete",
        "\"no\"",
        "true or false",
    );
}

#[test]
fn the_known_limits_raise_their_warnings_from_the_inputs() {
    let codes = |edr: &str| -> Vec<String> {
        let case = ok(&case_text(edr, "", ""));
        reconstruct(&case).warnings.iter().map(|w| w.code.to_string()).collect()
    };
    assert!(codes("delta_v_longitudinal = -10\ncomplete = false").contains(&"recorder_incomplete".to_string()));
    assert!(!codes("delta_v_longitudinal = -10").contains(&"recorder_incomplete".to_string()));
    assert!(codes("delta_v_longitudinal = \"-110 km/h\"").contains(&"recorder_range".to_string()));
    let braked = format!("speed = 40\ntime_before_impact = 1\ndeceleration = {}", 0.5);
    assert!(codes(&braked).contains(&"recorder_speed_braking".to_string()));
    // A recorded 40 mph less 0.5 g for 1 s: 17.8816 − 4.903 325 = 12.978 275 m/s.
    let case = ok(&case_text(&braked, "", ""));
    let rec = reconstruct(&case);
    close(
        checks(&case, &rec).rows[0].recorder,
        40.0 * MPH - 0.5 * G,
        1e-12,
        "U_o by hand",
    );
}

#[test]
fn a_window_shorter_than_the_pulse_is_warned() {
    // Vehicle 1 with 20 in of frontal crush and a recorded −10 mph:
    // T ≈ 2 C/ΔV = 2 × 0.508 m / 4.4704 m/s = 227 ms, beyond a 150 ms
    // window, within a 250 ms one.
    let damaged = |window: &str| {
        let text = case_text(&format!("delta_v_longitudinal = -10\nwindow = \"{window}\""), "", "")
            .replacen(
                "yaw_radius = 50\n",
                "yaw_radius = 50\nlength = 180\nwidth = 70\nfront_overhang = 38\n",
                1,
            )
            .replacen(
                "[vehicle.edr]",
                "[vehicle.damage]\nface = \"front\"\nwidth = 60\ncrush = [10, 20, 10]\nstiffness = { A = 300, B = 50 }\n\n[vehicle.edr]",
                1,
            );
        let case = ok(&text);
        reconstruct(&case)
            .warnings
            .iter()
            .any(|w| w.code == "recorder_window_short")
    };
    assert!(damaged("150 ms"));
    assert!(!damaged("250 ms"));
}

#[test]
fn a_barrier_has_no_recorder() {
    let text = "[[vehicle]]\nname = \"car\"\nweight = 3000\nfront_axle = 42\nrear_axle = 60\nyaw_radius = 50\napproach_course = 0\n\n\
                [[vehicle]]\nbarrier = true\n\n[vehicle.edr]\nspeed = 30\ntime_before_impact = 0\n";
    let errors = common::field_errors(text);
    assert!(
        errors.iter().any(|e| e.path.starts_with("vehicle[2].edr")),
        "{errors:?}"
    );
}

#[test]
fn the_samplers_fast_kernel_refuses_a_recorder() {
    // The kernel has no recorder path: the full reconstruction handles it.
    use crash_core::reconstruct::fast::{Kernel, Unsupported};
    let case = ok(&case_text(&edr1(), "", ""));
    assert_eq!(Kernel::new(&case, &[]).err(), Some(Unsupported::Recorder));
    assert_eq!(Unsupported::Recorder.to_string(), "an event data recorder");
}
