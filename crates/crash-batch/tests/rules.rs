//! A rule of the case is written once (`crash_core::rules`): a CSV row and
//! a case file that break it are refused with the same words (issue 11).

mod common;

use common::{read_output, temp_dir};
use crash_batch::sample::{damage_only_rows, DAMAGE_ONLY_HEADER};
use crash_batch::{run_batch, BatchOptions, Progress};

/// The rule a case file's error states for `path` (a template edited).
fn case_rule(from: &str, to: &str, path: &str) -> String {
    let text = crash_case::TEMPLATE.replacen(from, to, 1);
    assert_ne!(text, crash_case::TEMPLATE, "{from:?} is in the template");
    match crash_case::parse_case(&text, crash_case::Format::Toml) {
        Err(crash_case::CaseError::Invalid(errors)) => {
            let e = errors
                .iter()
                .find(|e| e.path == path)
                .unwrap_or_else(|| panic!("{errors:?}"));
            e.rule.clone()
        }
        other => panic!("{path}: expected a field error, got {other:?}"),
    }
}

/// The error text of one damage-only row with extra columns set.
fn row_error(extra: &[(&str, &str)]) -> String {
    let row = damage_only_rows(1, 3).lines().nth(1).unwrap().to_string();
    let names: String = extra.iter().map(|(k, _)| format!(",{k}")).collect();
    let values: String = extra.iter().map(|(_, v)| format!(",{v}")).collect();
    // One directory per call: the tests run in parallel.
    static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let n = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let dir = temp_dir(&format!("rules-{n}"));
    let input = dir.join("in.csv");
    std::fs::write(&input, format!("{DAMAGE_ONLY_HEADER}{names}\n{row}{values}\n")).unwrap();
    let out = dir.join("out.csv");
    let options = BatchOptions {
        progress: Progress::Never,
        ..BatchOptions::default()
    };
    run_batch(&input, &out, &options).unwrap();
    let (_, rows) = read_output(&out);
    rows[0]["error"].clone()
}

/// A row whose vehicle 1 has a run-out: spin 90° over `spin_distance` ft,
/// friction `friction`, and `more` columns.
fn run_out_row(
    spin_distance: &str,
    friction: &str,
    more: &[(&'static str, &'static str)],
) -> Vec<(&'static str, String)> {
    let mut columns = vec![
        ("v1_separation_course_deg", "30".to_string()),
        ("v1_spin_angle_deg", "90".to_string()),
        ("v1_spin_distance_ft", spin_distance.to_string()),
        ("v1_friction", friction.to_string()),
    ];
    columns.extend(more.iter().map(|(k, v)| (*k, v.to_string())));
    columns
}

/// `rule` refused alike: by the template edited from `from` to `to` at
/// `path`, and by the row with `columns` at `column`, whose value it quotes.
fn refused_alike(rule: &str, (from, to, path): (&str, &str, &str), columns: &[(&str, String)], column: &str) {
    assert_eq!(case_rule(from, to, path), rule);
    let extra: Vec<(&str, &str)> = columns.iter().map(|(k, v)| (*k, v.as_str())).collect();
    let value = &extra.iter().find(|(k, _)| *k == column).expect("the column is given").1;
    let in_row = row_error(&extra);
    assert!(in_row.contains(&format!("{column} = \"{value}\": {rule}")), "{in_row}");
}

#[test]
fn the_friction_range_is_one_rule_for_rows_and_case_files() {
    let rule = crash_core::rules::FRICTION.describe();
    assert_eq!(rule, "must be > 0 and ≤ 2");
    refused_alike(
        &rule,
        ("friction = 0.7 ", "friction = 2.5 ", "vehicle[1].trajectory.friction"),
        &run_out_row("20", "2.5", &[]),
        "v1_friction",
    );
}

#[test]
fn the_braking_fraction_is_one_rule_for_rows_and_case_files() {
    refused_alike(
        &crash_core::rules::FRACTION.describe(),
        ("braking = 0.2 ", "braking = 1.5 ", "vehicle[1].trajectory.braking"),
        &run_out_row("20", "0.7", &[("v1_braking", "1.5")]),
        "v1_braking",
    );
}

#[test]
fn a_spin_without_spin_distance_is_one_rule_for_rows_and_case_files() {
    // Issue 11: the run-out's rules are built once (`crash_case::source::run_out`).
    refused_alike(
        "a spin needs a spin distance > 0",
        (
            "spin_distance = 45 ",
            "spin_distance = 0 ",
            "vehicle[1].trajectory.spin_distance",
        ),
        &run_out_row("0", "0.7", &[]),
        "v1_spin_distance_ft",
    );
}
