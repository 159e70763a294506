//! Issue 12: the event data recorder's batch columns (`v1_edr_…`,
//! `v2_edr_…`): read in their units, refused with the case file's words
//! (the rules are crash-case's `source::recorder`, one for both), every
//! row kept in place with its error.

mod common;

use common::{read_output, temp_dir};
use crash_batch::sample::{damage_only_rows, DAMAGE_ONLY_HEADER};
use crash_batch::{run_batch, BatchOptions, Progress};

/// The error of the case file's `[vehicle.edr]` at `path` with `edr` in it.
fn case_rule(edr: &str, path: &str) -> String {
    let text = format!(
        "[[vehicle]]\nweight = 3000\nfront_axle = 42\nrear_axle = 60\nyaw_radius = 50\napproach_course = 0\n\
         [vehicle.edr]\n{edr}\n\n[[vehicle]]\nweight = 3000\nfront_axle = 42\nrear_axle = 60\nyaw_radius = 50\napproach_course = 90\n"
    );
    match crash_case::parse_case(&text, crash_case::Format::Toml) {
        Err(crash_case::CaseError::Invalid(errors)) => errors
            .iter()
            .find(|e| e.path == path)
            .unwrap_or_else(|| panic!("{errors:?}"))
            .rule
            .clone(),
        other => panic!("{path}: expected a field error, got {other:?}"),
    }
}

/// Run damage-only rows with the extra columns `names` and one set of
/// values per row; the output rows.
fn run(names: &[&str], values: &[&[&str]]) -> Vec<std::collections::HashMap<String, String>> {
    let rows: Vec<String> = damage_only_rows(values.len(), 7)
        .lines()
        .skip(1)
        .map(str::to_string)
        .collect();
    let mut text = format!("{DAMAGE_ONLY_HEADER},{}\n", names.join(","));
    for (row, extra) in rows.iter().zip(values) {
        text.push_str(&format!("{row},{}\n", extra.join(",")));
    }
    static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = temp_dir(&format!("edr-{n}"));
    let input = dir.join("in.csv");
    std::fs::write(&input, text).unwrap();
    let out = dir.join("out.csv");
    let options = BatchOptions {
        progress: Progress::Never,
        ..BatchOptions::default()
    };
    run_batch(&input, &out, &options).unwrap();
    read_output(&out).1
}

#[test]
fn recorder_columns_are_read_and_refused_with_the_case_files_words() {
    let names = [
        "v1_edr_speed_kmh",
        "v1_edr_time_before_impact_s",
        "v1_edr_deceleration",
        "v1_edr_delta_v_longitudinal_kmh",
        "v1_edr_delta_v_lateral_kmh",
        "v1_edr_records_lateral",
        "v1_edr_window_ms",
        "v1_edr_complete",
        "v2_edr_impact_speed_mph",
    ];
    let rows = run(
        &names,
        &[
            &["60", "1", "0.2", "-25", "5", "true", "250", "yes", "30"],
            &["60", "1", "", "-25", "5", "false", "", "", ""],
            &["", "", "", "-25", "", "", "-100", "", ""],
            &["60", "-0.5", "", "", "", "", "", "", ""],
            &["60", "1", "", "", "", "", "", "maybe", "30"],
            &["", "", "", "-25", "", "", "150", "no", ""],
        ],
    );
    assert_eq!(rows.len(), 6, "none lost");
    for (k, row) in rows.iter().enumerate() {
        assert_eq!(row["id"], (k + 1).to_string(), "in place");
    }
    assert_eq!(rows[0]["error"], "");
    assert_eq!(rows[5]["error"], "");
    // A refused row's error names its column and value, then gives the
    // case file's rule for the same value (which has the words listed).
    for (k, edr, path, column, words) in [
        (
            1,
            "records_lateral = false\ndelta_v_longitudinal = -25\ndelta_v_lateral = 5",
            "vehicle[1].edr.delta_v_lateral",
            "v1_edr_delta_v_lateral_kmh = \"5\"",
            "records only longitudinal",
        ),
        (
            2,
            "delta_v_longitudinal = -25\nwindow = -0.1",
            "vehicle[1].edr.window",
            "v1_edr_window_ms = \"-100\"",
            "",
        ),
        (
            3,
            "speed = 60\ntime_before_impact = -0.5",
            "vehicle[1].edr.time_before_impact",
            "v1_edr_time_before_impact_s = \"-0.5\"",
            "after impact",
        ),
    ] {
        let rule = case_rule(edr, path);
        assert!(rule.contains(words), "{path}: {rule}");
        assert!(
            rows[k]["error"].contains(&format!("{column}: {rule}")),
            "{}",
            rows[k]["error"]
        );
    }
    assert!(
        rows[4]["error"].contains("v1_edr_complete = \"maybe\"") && rows[4]["error"].contains("true"),
        "{}",
        rows[4]["error"]
    );
}

#[test]
fn a_recorder_column_needs_its_unit() {
    let dir = temp_dir("edr-header");
    let input = dir.join("in.csv");
    let row = damage_only_rows(1, 3).lines().nth(1).unwrap().to_string();
    std::fs::write(&input, format!("{DAMAGE_ONLY_HEADER},v1_edr_window\n{row},250\n")).unwrap();
    let options = BatchOptions {
        progress: Progress::Never,
        ..BatchOptions::default()
    };
    let e = run_batch(&input, dir.join("out.csv"), &options)
        .unwrap_err()
        .to_string();
    assert!(e.contains("edr_window_s") && e.contains("edr_window_ms"), "{e}");
}

/// The recorder's result columns (issue 12): the triples beside the input,
/// blank without a recorder and on a refused row, whose error keeps its
/// place. Hand values: −25 km/h = −15.5343 mph; Part 563's σ of a delta-V
/// is √((0.1 × 25)²/3 + 1²/12) = √(2.08333 + 0.08333) = 1.47196 km/h
/// = 0.914637 mph; a pre-crash 60 km/h 1 s before impact at 0.2 g is
/// 60 − 0.2 × 9.80665 × 3.6 = 52.9392 km/h = 32.8949 mph, σ √(1/3 + 1/12)
/// = 0.645497 km/h = 0.401097 mph.
#[test]
fn recorder_result_columns_hold_the_triples() {
    let names = [
        "v1_edr_speed_kmh",
        "v1_edr_time_before_impact_s",
        "v1_edr_deceleration",
        "v1_edr_delta_v_longitudinal_kmh",
        "v1_edr_records_lateral",
    ];
    let rows = run(
        &names,
        &[
            &["60", "1", "0.2", "-25", "false"],
            &["", "", "", "", ""],
            &["60", "-1", "", "-25", "false"],
        ],
    );
    assert_eq!(rows.len(), 3, "none lost");
    let num = |r: &std::collections::HashMap<String, String>, c: &str| -> f64 {
        r.get(c)
            .unwrap_or_else(|| panic!("no column {c}"))
            .parse()
            .unwrap_or_else(|_| panic!("{c} = {:?}", r[c]))
    };
    let close = |a: f64, b: f64, tol: f64| (a - b).abs() <= tol;
    let r = &rows[0];
    assert_eq!(r["error"], "");
    assert!(
        close(num(r, "v1_delta_v_longitudinal_recorder_mph"), -15.5343, 1e-4),
        "{}",
        r["v1_delta_v_longitudinal_recorder_mph"]
    );
    assert!(close(
        num(r, "v1_delta_v_longitudinal_recorder_sigma_mph"),
        0.914637,
        1e-5
    ));
    assert!(
        close(num(r, "v1_impact_speed_recorder_mph"), 32.8949, 1e-4),
        "{}",
        r["v1_impact_speed_recorder_mph"]
    );
    assert!(close(num(r, "v1_impact_speed_recorder_sigma_mph"), 0.401097, 1e-5));
    // A damage-only row: the damage half is judged, the site half is blank.
    let damage = num(r, "v1_delta_v_longitudinal_damage_mph");
    let diff = num(r, "v1_delta_v_longitudinal_damage_difference_mph");
    assert!(
        close(diff, damage - num(r, "v1_delta_v_longitudinal_recorder_mph"), 1e-4),
        "{diff}"
    );
    let limit = num(r, "v1_delta_v_longitudinal_damage_limit_mph");
    assert_eq!(
        r["v1_delta_v_longitudinal_damage_disagrees"],
        (diff.abs() > limit).to_string()
    );
    assert_eq!(r["v1_delta_v_longitudinal_site_mph"], "");
    assert_eq!(r["v1_delta_v_longitudinal_site_disagrees"], "");
    assert_eq!(r["v1_impact_speed_site_from_recorder"], "false");
    // Not recorded: blank.
    assert_eq!(r["v1_delta_v_lateral_recorder_mph"], "");
    assert_eq!(r["v2_impact_speed_recorder_mph"], "");
    assert_eq!(r["v1_recorder_surplus_residual_mph"], "", "no site data, no surplus");
    // No recorder: every recorder column blank; a refused row: blank, its error in place.
    for (k, row) in rows.iter().enumerate().skip(1) {
        for (c, x) in row {
            if common::is_recorder_column(&common::key_of(c)) && c.starts_with('v') && !c.contains("edr") {
                assert_eq!(x, "", "row {k} {c}");
            }
        }
    }
    assert!(
        rows[2]["error"].contains("v1_edr_time_before_impact_s = \"-1\""),
        "{}",
        rows[2]["error"]
    );
    assert_eq!(rows[2]["id"], "3");
}

/// A row with vehicle 2's separation speed left blank and vehicle 1's
/// impact speed recorded (the forward-built case of crash-case's
/// tests/edr.rs, by hand): two 3000 lb cars, 30 mph at 0° and 20 mph at
/// 90°, leaving together at (15, 10) mph, i.e. U_s = √325 = 18.0278 mph at
/// atan(10/15) = 33.690°. Momentum with the recorded 30 mph gives
/// vehicle 2's 20 mph and its separation speed √325.
#[test]
fn a_solved_separation_speed_is_a_column() {
    let dir = temp_dir("edr-solved");
    let input = dir.join("in.csv");
    let nu = 33.690_067_525_979_78;
    let us = 325f64.sqrt();
    let header = "v1_weight_lb,v1_front_axle_in,v1_rear_axle_in,v1_yaw_radius_in,v1_approach_course_deg,v1_separation_course_deg,v1_separation_speed_mph,v1_edr_impact_speed_mph,\
v2_weight_lb,v2_front_axle_in,v2_rear_axle_in,v2_yaw_radius_in,v2_approach_course_deg,v2_separation_course_deg,v2_separation_speed_mph";
    std::fs::write(
        &input,
        format!("{header}\n3000,42,60,50,0,{nu},{us},30,3000,42,60,50,90,{nu},\n3000,42,60,50,0,{nu},{us},,3000,42,60,50,90,{nu},{us}\n"),
    )
    .unwrap();
    let out = dir.join("out.csv");
    let options = BatchOptions {
        progress: Progress::Never,
        digits: None,
        ..BatchOptions::default()
    };
    run_batch(&input, &out, &options).unwrap();
    let rows = read_output(&out).1;
    let r = &rows[0];
    assert_eq!(r["error"], "");
    let num = |c: &str| r[c].parse::<f64>().unwrap_or_else(|_| panic!("{c} = {:?}", r[c]));
    assert!((num("v2_separation_speed_from_momentum_mph") - us).abs() < 1e-9);
    assert_eq!(r["v2_separation_speed_result_mph"], "", "the run-out's stays blank");
    assert_eq!(r["v1_separation_speed_from_momentum_mph"], "");
    assert!((num("v2_impact_speed_mph") - 20.0).abs() < 1e-9);
    assert_eq!(r["v1_impact_speed_site_from_recorder"], "true");
    assert_eq!(
        r["v1_impact_speed_site_disagrees"], "",
        "the recorder's own: not judged"
    );
    assert!(r["warnings"].contains("site_from_recorder"), "{}", r["warnings"]);
    // Without a recorder, the same row with both speeds: blank.
    assert_eq!(rows[1]["v2_separation_speed_from_momentum_mph"], "");
    assert_eq!(rows[1]["v1_impact_speed_recorder_mph"], "");
}
