//! `crash mc`, `crash sensitivity` and `crash refine` through the real
//! binary: results, determinism across threads, the refined case file,
//! exit codes.

mod common;

use common::{bad_input, crash, example, succeeds};
use serde_json::Value;

/// examples/intersection.toml with ten inputs given uncertainties in the
/// case-file syntax (docs/uncertainty.md).
fn uncertain_case() -> String {
    let text = std::fs::read_to_string(example("intersection.toml")).unwrap();
    let mut out = String::new();
    let mut vehicle = 0;
    for line in text.lines() {
        if line.starts_with("[[vehicle]]") {
            vehicle += 1;
        }
        let key = line.split('=').next().unwrap_or("").trim();
        let replaced = match (vehicle, key) {
            (1, "weight") => "weight = { value = 3000, plus_minus = 100 }".to_string(),
            (2, "weight") => "weight = { min = 4100, max = 4300 }".to_string(),
            (_, "friction") => "friction = { value = 0.75, sd = 0.05 }".to_string(),
            (1, "spin_distance") => "spin_distance = { value = 33, sd = 1 }   # ft".to_string(),
            (2, "spin_distance") => "spin_distance = { value = 27, sd = 1 }".to_string(),
            (1, "pdof") => "pdof = { value = 65, sd = 5 }".to_string(),
            (2, "pdof") => "pdof = { value = -25, sd = 5 }".to_string(),
            (1, "stiffness") => "stiffness = { A = 143, B = { min = 45, mode = 50, max = 55 }, G = 203 }".to_string(),
            (2, "crush") => "crush = [9, 11, { value = 12, sd = 1 }, 12, 11, 9]".to_string(),
            _ => line.to_string(),
        };
        out.push_str(&replaced);
        out.push('\n');
    }
    assert_eq!(
        out.matches("sd =").count() + out.matches("plus_minus").count() + out.matches("min =").count(),
        10
    );
    out
}

fn json_of(args: &[&str], stdin: &str) -> Value {
    let out = succeeds(crash().args(args).write_stdin(stdin));
    serde_json::from_slice(&out.stdout).expect("one JSON object")
}

fn output<'a>(v: &'a Value, name: &str) -> &'a Value {
    v["outputs"]
        .as_array()
        .unwrap()
        .iter()
        .find(|o| o["name"] == name)
        .unwrap_or_else(|| panic!("no output {name}"))
}

#[test]
fn mc_gives_every_output_with_its_histogram() {
    let v = json_of(&["mc", "-", "--samples", "5000", "--json"], &uncertain_case());
    assert_eq!(v["samples"], 5000);
    assert_eq!(v["inputs"].as_array().unwrap().len(), 10);
    let o = output(&v, "vehicle[1].impact_speed");
    assert_eq!(o["unit"], "mph");
    assert_eq!(o["count"], 5000);
    let mean = o["mean"].as_f64().unwrap();
    assert!((mean - 25.2).abs() < 0.2, "{mean}");
    let h = &o["histogram"];
    let total: u64 = h["counts"]
        .as_array()
        .unwrap()
        .iter()
        .map(|c| c.as_u64().unwrap())
        .sum::<u64>()
        + h["below"].as_u64().unwrap()
        + h["above"].as_u64().unwrap();
    assert_eq!(total, 5000);
    let p: Vec<f64> = o["percentiles"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| p["value"].as_f64().unwrap())
        .collect();
    assert_eq!(p.len(), 5);
    assert!(p.windows(2).all(|w| w[0] <= w[1]), "{p:?}");
    assert_eq!(o["missing"], 0);
    let text = String::from_utf8(
        crash()
            .args(["mc", "-", "--samples", "3000"])
            .write_stdin(uncertain_case())
            .output()
            .unwrap()
            .stdout,
    )
    .unwrap();
    assert!(text.contains("U_o, impact speed (2.1) [1]"), "{text}");
    assert!(text.contains("within one bin width"), "{text}");
}

#[test]
fn mc_gives_the_same_result_on_one_and_two_threads() {
    let case = uncertain_case();
    let mc = |seed: &str, threads: &str| {
        let args = [
            "mc",
            "-",
            "--samples",
            "20000",
            "--seed",
            seed,
            "--json",
            "--threads",
            threads,
        ];
        json_of(&args, &case)
    };
    let a = mc("7", "1");
    assert_eq!(a, mc("7", "2"));
    assert_ne!(a["outputs"], mc("8", "2")["outputs"]);
}

#[test]
fn sensitivity_ranks_the_inputs() {
    let v = json_of(&["sensitivity", "-", "--json"], &uncertain_case());
    assert_eq!(v["corners"], 1024);
    assert_eq!(v["corners_sampled"], false);
    let o = output(&v, "vehicle[1].separation_speed");
    let effects = o["effects"].as_array().unwrap();
    assert_eq!(effects[0]["path"], "vehicle[1].trajectory.friction");
    assert_eq!(effects[0]["derivative_unit"], "mph");
    let shares: f64 = effects.iter().filter_map(|e| e["share"].as_f64()).sum();
    assert!((shares - 1.0).abs() < 1e-9);
    let r = &o["range"];
    assert!(r["min"].as_f64().unwrap() < o["nominal"].as_f64().unwrap());
    assert!(r["max"].as_f64().unwrap() > o["nominal"].as_f64().unwrap());
    let out = succeeds(crash().args(["sensitivity", "-"]).write_stdin(uncertain_case()));
    assert!(String::from_utf8_lossy(&out.stdout).contains("range method"));
}

#[test]
fn refine_writes_a_case_that_runs_with_the_refined_results() {
    let dir = std::env::temp_dir().join(format!("crash-mc-test-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let case = dir.join("case.toml");
    // vehicle 1's friction planted low (4 sd: with the branches' model-error
    // priors in each pair's σ, a 2 sd error is within what the pairs allow)
    let text = uncertain_case().replacen(
        "friction = { value = 0.75, sd = 0.05 }",
        "friction = { value = 0.55, sd = 0.05 }",
        1,
    );
    std::fs::write(&case, &text).unwrap();
    let refined = dir.join("refined.toml");
    let v = json_of(
        &[
            "refine",
            case.to_str().unwrap(),
            "--json",
            "-o",
            refined.to_str().unwrap(),
        ],
        "",
    );
    assert_eq!(v["refined_case"]["kept_uncertainty"], true);
    let inputs = v["inputs"].as_array().unwrap();
    let most = v["most_moved"].as_u64().unwrap() as usize;
    assert_eq!(inputs[most]["path"], "vehicle[1].trajectory.friction");
    let written = std::fs::read_to_string(&refined).unwrap();
    assert!(written.contains("# Intersection (angular) impact"), "comments kept");
    assert!(written.contains("sd = 0.05 }"), "uncertainty kept");
    // `crash run` on the refined file: the pairs' differences are the
    // refinement's "after" values (to the 6 digits the file holds).
    let run = succeeds(crash().arg("run").arg(&refined).arg("--json"));
    let run: Value = serde_json::from_slice(&run.stdout).unwrap();
    for p in v["pairs"].as_array().unwrap() {
        let q = run["pairs"]
            .as_array()
            .unwrap()
            .iter()
            .find(|q| q["quantity"] == p["quantity"])
            .unwrap();
        let (a, b) = (
            p["difference_after"].as_f64().unwrap(),
            q["difference"].as_f64().unwrap(),
        );
        assert!((a - b).abs() < 2e-3 * (1.0 + a.abs()), "{}: {a} vs {b}", p["quantity"]);
    }
    // The refined file refines again (its uncertainties read back).
    succeeds(crash().arg("refine").arg(&refined));
    std::fs::remove_dir_all(&dir).ok();
}

#[test]
fn a_case_without_uncertain_inputs_is_refused_with_exit_2() {
    let case = example("intersection.toml");
    for args in [vec!["mc", "--samples", "100"], vec!["sensitivity"], vec!["refine"]] {
        let out = crash().args(&args[..1]).arg(&case).args(&args[1..]).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
        let err = String::from_utf8_lossy(&out.stderr);
        assert!(err.contains("no uncertain inputs"), "{args:?}: {err}");
        assert!(err.contains("sd = 0.05"), "shows the syntax: {err}");
        assert!(out.stdout.is_empty());
    }
}

#[test]
fn bad_command_lines_exit_2() {
    let case = example("intersection.toml");
    for args in [
        vec!["--samples", "0"],
        vec!["--samples", "-5"],
        vec!["--samples", "many"],
        vec![],
        vec!["--samples", "10", "--threads", "0"],
    ] {
        let out = crash().arg("mc").arg(&case).args(&args).output().unwrap();
        assert_eq!(out.status.code(), Some(2), "{args:?}");
    }
    // A missing case file: exit 2 as for `crash run`.
    let out = crash().args(["sensitivity", "no/such/case.toml"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn refine_without_pairs_exits_2() {
    // A fixed object: no momentum solution, so no pair has both halves.
    let text = std::fs::read_to_string(example("barrier.toml"))
        .unwrap()
        .replace("weight = 3150", "weight = { value = 3150, sd = 50 }");
    let err = bad_input(crash().args(["refine", "-"]).write_stdin(text.clone()));
    assert!(err.contains("no paired output"), "{err}");
    // mc still runs on it: the momentum outputs have no value in any
    // sample, and the reasons (sets of warning codes) account for them all.
    let v = json_of(&["mc", "-", "--samples", "500", "--json"], &text);
    let o = output(&v, "vehicle[1].impact_speed");
    assert_eq!(o["count"], 0);
    assert_eq!(o["missing_share"], 1.0);
    let reasons = o["missing_reasons"].as_array().unwrap();
    let covered: u64 = reasons.iter().map(|r| r["count"].as_u64().unwrap()).sum();
    assert_eq!(covered, 500);
    assert!(!reasons[0]["codes"].as_array().unwrap().is_empty(), "{reasons:?}");
}
