//! `crash validate` through the real binary: the JSON summary, the files
//! of `-o DIR`, exit codes (the study itself is crash-validate's tests).

mod common;

use common::{crash, succeeds};
use serde_json::Value;

#[test]
fn json_summary_of_a_small_study() {
    let out = succeeds(crash().args(["validate", "--cases", "3", "--samples", "0", "--json"]));
    let v: Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(v["cases"], 3);
    assert_eq!(v["seed"], 1);
    assert!(v["errors"].as_array().is_some_and(|e| e.len() == 15));
    // Clean, and the six plants (courses ±30/60/90°, crush × 2/3/4).
    assert!(v["verdicts"].as_array().is_some_and(|e| e.len() == 7));
}

#[test]
fn output_directory_gets_the_tables_and_figures() {
    let dir = std::env::temp_dir().join(format!("crash-validate-cli-{}", std::process::id()));
    let out = succeeds(
        crash()
            .args(["validate", "--cases", "2", "--samples", "0", "-o"])
            .arg(&dir),
    );
    assert!(String::from_utf8_lossy(&out.stdout).contains("### Errors against the truth"));
    for name in [
        "summary.md",
        "summary.json",
        "errors-impact-speed.svg",
        "errors-delta-v.svg",
        "errors-pdof.svg",
        "coverage.svg",
        "calibration.svg",
        "verdict.svg",
    ] {
        assert!(dir.join(name).is_file(), "{name}");
    }
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_share_outside_0_to_1_is_a_command_line_error() {
    crash()
        .args(["validate", "--cases", "2", "--near-axial", "2"])
        .assert()
        .code(2);
    crash().args(["validate", "--cases", "0"]).assert().code(2);
}
