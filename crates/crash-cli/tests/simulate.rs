//! `crash simulate` through the real binary (issue 18): the printout, the
//! CSV path, one vehicle, and the errors for what a case lacks.

mod common;

use common::{bad_input, crash, example, stdout_with, succeeds};

/// The standard output of `crash COMMAND EXAMPLE`.
fn stdout_of(command: &str, name: &str) -> String {
    let out = crash().arg(command).arg(example(name)).output().unwrap();
    String::from_utf8(out.stdout).unwrap()
}

fn scratch(name: &str) -> std::path::PathBuf {
    let dir = std::env::temp_dir().join(format!("crash-simulate-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

#[test]
fn simulates_both_vehicles_of_a_surveyed_case() {
    let out = succeeds(crash().arg("simulate").arg(example("scene-intersection.toml")));
    let text = stdout_with(
        &out,
        &[
            "Vehicle 1 (Sedan)",
            "Vehicle 2 (SUV)",
            "rest: X",
            "total rotation",
            "surveyed rest",
            "residual",
        ],
    );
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
    let out = succeeds(
        crash()
            .arg("simulate")
            .arg(example("scene-intersection.toml"))
            .args(["--vehicle", "2", "-o"])
            .arg(&csv),
    );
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
    let err = bad_input(crash().arg("simulate").arg(example("barrier.toml")));
    assert!(err.contains("vehicle 1: no [vehicle.trajectory]"), "{err}");
    assert!(err.contains("vehicle 2 is a fixed object"), "{err}");
}

#[test]
fn a_vehicle_that_is_not_1_or_2_is_bad_input() {
    let err = bad_input(
        crash()
            .arg("simulate")
            .arg(example("intersection.toml"))
            .args(["--vehicle", "3"]),
    );
    assert!(err.contains("the vehicle is 1 or 2"), "{err}");
}

#[test]
fn without_scene_data_it_starts_at_the_origin_and_has_no_residual() {
    let out = succeeds(crash().arg("simulate").arg(example("intersection.toml")));
    let text = String::from_utf8(out.stdout).unwrap();
    assert_eq!(text.matches("no surveyed rest position").count(), 2, "{text}");
}

#[test]
fn prints_the_pair_spin_analysis_vs_simulation() {
    let text = stdout_of("simulate", "scene-intersection.toml");
    assert!(
        text.contains("Spin analysis (1.6) vs simulation to the surveyed rest"),
        "{text}"
    );
    for want in [
        "separation speed of vehicle 1: spin analysis 25.0, simulation 28.0 mph",
        "separation speed of vehicle 2: spin analysis 17.6, simulation 20.3 mph",
        "separation yaw rate of vehicle 1",
        "separation yaw rate of vehicle 2",
    ] {
        assert!(text.contains(want), "missing {want:?} in\n{text}");
    }
}

fn run_json(name: &str) -> serde_json::Value {
    let out = succeeds(crash().args(["run", "--json"]).arg(example(name)));
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn the_json_result_has_the_pair_under_its_own_key() {
    let json = run_json("scene-intersection.toml");
    let rows = json["simulation_pairs"].as_array().unwrap();
    assert_eq!(rows.len(), 4, "{rows:?}");
    // The contract's pairs are untouched: 13 rows, site against damage.
    assert_eq!(json["pairs"].as_array().unwrap().len(), 13);
    for row in rows {
        let v = row["vehicle"].as_u64().unwrap() as usize - 1;
        let key = row["key"].as_str().unwrap();
        // The spin half is the JSON's own separation value (1.6).
        let spin = row["spin"].as_f64().unwrap();
        let own = json["vehicles"][v][key].as_f64().unwrap();
        assert!((spin - own).abs() < 1e-9, "{key}: {spin} vs {own}");
        let (sim, diff, limit) = (
            row["simulation"].as_f64().unwrap(),
            row["difference"].as_f64().unwrap(),
            row["limit"].as_f64().unwrap(),
        );
        assert!((diff - (sim - spin)).abs() < 1e-9);
        assert_eq!(row["disagrees"].as_bool().unwrap(), diff.abs() > limit);
        assert!(row["sigma"].as_f64().unwrap() > 0.0);
    }
    // docs/simulation.md: 28.0 mph for the sedan where 1.6 gives 25.0.
    assert!((rows[0]["simulation"].as_f64().unwrap() - 28.0).abs() < 0.05);
    assert_eq!(json["simulation_not_judged"].as_array().unwrap().len(), 0);
}

#[test]
fn without_a_surveyed_rest_the_pair_is_empty() {
    let json = run_json("intersection.toml");
    assert_eq!(json["simulation_pairs"].as_array().unwrap().len(), 0);
}

#[test]
fn the_residual_at_rest_and_at_the_end_of_rotation_is_reported() {
    // docs/simulation.md: both vehicles stop about 7.2 ft from the surveyed
    // rest (+23.9° and −5.2°); both scenes survey the end of rotation.
    let text = stdout_of("simulate", "scene-intersection.toml");
    assert_eq!(text.matches("surveyed end of rotation:").count(), 2, "{text}");
    assert_eq!(
        text.matches("survey uncertainty (1 sd): 0.49 ft on each coordinate, 2.0° on the heading (the typical figure")
            .count(),
        2,
        "{text}"
    );
    let report = stdout_of("run", "scene-intersection.toml");
    for want in [
        "Sedan: simulated from the reconstruction's separation state, rest 7.23 ft from the surveyed rest, heading +23.9°; end of rotation",
        "SUV: simulated from the reconstruction's separation state, rest 7.20 ft from the surveyed rest, heading -5.2°; end of rotation",
    ] {
        assert!(report.contains(want), "missing {want:?} in\n{report}");
    }
    // Without scene data, the report has no such line.
    assert!(!stdout_of("run", "intersection.toml").contains("simulated from the reconstruction"));
}

#[test]
fn the_stated_survey_uncertainty_sets_the_survey_spread() {
    // Halving the survey's σ (0.15 m → 0.075 m, 2° → 1°) halves the pair's
    // survey part exactly (first order): the JSON's survey_sigma.
    let text = std::fs::read_to_string(example("scene-intersection.toml"))
        .unwrap()
        .replacen(
        "rest = { x = 24.0, y = -28.1, heading = 61 }",
        "rest = { x = 24.0, y = -28.1, heading = 61 }\nsurvey_uncertainty = { position = \"0.075 m\", heading = 1 }",
        1,
    );
    let path = scratch("survey.toml");
    std::fs::write(&path, text).unwrap();
    let out = succeeds(crash().args(["run", "--json"]).arg(&path));
    let stated: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let typical = run_json("scene-intersection.toml");
    for k in 0..4 {
        let (a, b) = (&stated["simulation_pairs"][k], &typical["simulation_pairs"][k]);
        let ratio = a["survey_sigma"].as_f64().unwrap() / b["survey_sigma"].as_f64().unwrap();
        let sedan = a["vehicle"].as_u64() == Some(1);
        let want = if sedan { 0.5 } else { 1.0 };
        assert!((ratio - want).abs() < 1e-9, "row {k}: ratio {ratio}");
    }
    // A broken value is refused with its path, value and rule (exit 2).
    let bad = std::fs::read_to_string(&path).unwrap().replace("\"0.075 m\"", "-1");
    std::fs::write(&path, bad).unwrap();
    let err = bad_input(crash().arg("run").arg(&path));
    assert!(
        err.contains("vehicle[1].scene.survey_uncertainty.position = -1: must be ≥ 0"),
        "{err}"
    );
}

#[test]
fn refine_reconciles_the_pair_of_a_surveyed_case() {
    // examples/scene-intersection.toml with μ and θ uncertain: refine lists
    // the four rows of the pair, in its report and its JSON.
    let text = std::fs::read_to_string(example("scene-intersection.toml"))
        .unwrap()
        .replace("friction = 0.75", "friction = { value = 0.75, sd = 0.05 }")
        .replace("braking = 0.3", "braking = { value = 0.3, sd = 0.1 }");
    let path = scratch("refine.toml");
    std::fs::write(&path, text).unwrap();
    let out = succeeds(crash().args(["refine", "--json"]).arg(&path));
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    let rows = json["simulation_pairs"].as_array().unwrap();
    assert_eq!(rows.len(), 4, "{rows:?}");
    for row in rows {
        let number = |v: &serde_json::Value| v.as_f64().unwrap();
        let (s, st, inp) = (
            number(&row["spread"]),
            number(&row["nominal"]["sigma"]),
            number(&row["input_spread"]),
        );
        assert!((s - st.hypot(inp)).abs() < 1e-9 * s, "{row}");
        let before = |k: &str| number(&row["nominal"][k]);
        assert!((before("simulation") - before("spin") - before("difference")).abs() < 1e-9);
    }
    let out = crash().arg("refine").arg(&path).output().unwrap();
    let report = String::from_utf8(out.stdout).unwrap();
    assert!(report.contains("Spin analysis vs simulation"), "{report}");
    // Without scene data the refine JSON has the key, empty.
    let out = crash()
        .args(["refine", "--json"])
        .arg(example("uncertain-intersection.toml"))
        .output()
        .unwrap();
    let json: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(json["simulation_pairs"].as_array().map(Vec::len), Some(0));
}
