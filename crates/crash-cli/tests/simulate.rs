//! `crash simulate` through the real binary (issue 18): the printout, the
//! CSV path, one vehicle, and the errors for what a case lacks.

use assert_cmd::Command;

fn crash() -> Command {
    Command::cargo_bin("crash").expect("the binary builds")
}

fn example(name: &str) -> std::path::PathBuf {
    std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name)
}

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("crash-simulate-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn simulates_both_vehicles_of_a_surveyed_case() {
    let out = crash()
        .arg("simulate")
        .arg(example("scene-intersection.toml"))
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    for want in [
        "Vehicle 1 (Sedan)",
        "Vehicle 2 (SUV)",
        "rest: X",
        "total rotation",
        "surveyed rest",
        "residual",
    ] {
        assert!(text.contains(want), "missing {want:?} in\n{text}");
    }
    // The fitted separation state reaches the surveyed rest.
    assert_eq!(
        text.matches("separation state that the simulation needs").count(),
        2,
        "{text}"
    );
    assert!(!text.contains("not converged"), "{text}");
}

#[test]
fn writes_the_path_as_csv_in_the_case_units() {
    let csv = scratch("path.csv");
    let out = crash()
        .arg("simulate")
        .arg(example("scene-intersection.toml"))
        .args(["--vehicle", "2", "-o"])
        .arg(&csv)
        .output()
        .unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains("Vehicle 2") && !text.contains("Vehicle 1"), "{text}");
    let body = std::fs::read_to_string(&csv).unwrap();
    let mut lines = body.lines();
    assert_eq!(
        lines.next(),
        Some("vehicle,t (s),x (ft),y (ft),heading (deg),speed (mph),yaw_rate (deg/s)")
    );
    let rows: Vec<Vec<f64>> = lines
        .map(|l| l.split(',').map(|v| v.parse::<f64>().unwrap()).collect())
        .collect();
    assert!(rows.len() > 50);
    // First row: the scene's separation pose (x 0.5 ft, y 10.1 ft, −90°)
    // at the reconstruction's separation speed (17.6 mph, as printed).
    let first = &rows[0];
    assert!((first[0] - 2.0).abs() < 1e-12 && first[1].abs() < 1e-12);
    assert!((first[2] - 0.5).abs() < 1e-3 && (first[3] - 10.1).abs() < 1e-3 && (first[4] + 90.0).abs() < 1e-3);
    assert!((first[5] - 17.6).abs() < 0.1, "{}", first[5]);
    // Last row: at rest, and the rest heading printed in the text.
    let last = rows.last().unwrap();
    assert!(last[5] < 0.05, "speed at rest {}", last[5]);
    assert!(
        text.contains(&format!("heading {:.1}°", last[4])),
        "{} in\n{text}",
        last[4]
    );
    // Time increases.
    assert!(rows.windows(2).all(|w| w[1][1] > w[0][1]));
}

#[test]
fn a_case_without_a_run_out_is_bad_input_naming_what_is_missing() {
    let out = crash().arg("simulate").arg(example("barrier.toml")).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8(out.stderr).unwrap();
    assert!(err.contains("vehicle 1: no [vehicle.trajectory]"), "{err}");
    assert!(err.contains("vehicle 2 is a fixed object"), "{err}");
}

#[test]
fn a_vehicle_that_is_not_1_or_2_is_bad_input() {
    let out = crash()
        .arg("simulate")
        .arg(example("intersection.toml"))
        .args(["--vehicle", "3"])
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
    assert!(String::from_utf8_lossy(&out.stderr).contains("the vehicle is 1 or 2"));
}

#[test]
fn without_scene_data_it_starts_at_the_origin_and_has_no_residual() {
    let out = crash()
        .arg("simulate")
        .arg(example("intersection.toml"))
        .output()
        .unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(text.matches("no surveyed rest position").count(), 2, "{text}");
}
