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
    let lateral = case_rule(
        "records_lateral = false\ndelta_v_longitudinal = -25\ndelta_v_lateral = 5",
        "vehicle[1].edr.delta_v_lateral",
    );
    assert!(lateral.contains("records only longitudinal"));
    assert!(
        rows[1]["error"].contains(&format!("v1_edr_delta_v_lateral_kmh = \"5\": {lateral}")),
        "{}",
        rows[1]["error"]
    );
    let window = case_rule("delta_v_longitudinal = -25\nwindow = -0.1", "vehicle[1].edr.window");
    assert!(
        rows[2]["error"].contains(&format!("v1_edr_window_ms = \"-100\": {window}")),
        "{}",
        rows[2]["error"]
    );
    let after = case_rule(
        "speed = 60\ntime_before_impact = -0.5",
        "vehicle[1].edr.time_before_impact",
    );
    assert!(after.contains("after impact"));
    assert!(
        rows[3]["error"].contains(&format!("v1_edr_time_before_impact_s = \"-0.5\": {after}")),
        "{}",
        rows[3]["error"]
    );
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
