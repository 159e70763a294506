//! Issue 12 through the real binary: the recorder's triples in
//! `crash run --json` (new keys beside the contract's `pairs`, which keep
//! their rows), empty for a case without a recorder; a refused recorder
//! exits 2 naming the field, the value and the rule.

mod common;

use common::{bad_input, crash, example, succeeds};
use serde_json::Value;

fn json(path: &std::path::Path) -> Value {
    let out = succeeds(crash().arg("run").arg(path).arg("--json"));
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn the_triples_are_new_keys_beside_the_pairs() {
    let with = json(&example("edr-intersection.toml"));
    let without = json(&example("intersection.toml"));
    // The contract's pairs: the same rows, the same values.
    assert_eq!(with["pairs"], without["pairs"]);
    assert_eq!(without["recorder_checks"], serde_json::json!([]));
    assert_eq!(without["recorder_surplus"], serde_json::json!([]));
    let rows = with["recorder_checks"].as_array().unwrap();
    let keys: Vec<(u64, &str)> = rows
        .iter()
        .map(|r| (r["vehicle"].as_u64().unwrap(), r["key"].as_str().unwrap()))
        .collect();
    assert_eq!(
        keys,
        [
            (1, "delta_v_longitudinal"),
            (2, "impact_speed"),
            (2, "delta_v_longitudinal"),
            (2, "delta_v_lateral")
        ]
    );
    // The SUV's recorded impact speed by hand: 55 km/h − 0.2 g × 1 s
    // = 15.2778 − 1.9613 = 13.3164 m/s = 29.788 mph.
    let speed = &rows[1];
    let by_hand = (55.0 / 3.6 - 0.2 * 9.806_65) / 0.447_04;
    assert!((speed["recorder"].as_f64().unwrap() - by_hand).abs() < 1e-9, "{speed}");
    assert_eq!(speed["unit"], "mph");
    assert_eq!(speed["site_equation"], "2.1");
    assert_eq!(speed["damage_equation"], "5.1");
    let site = speed["site"].as_f64().unwrap();
    let diff = speed["site_difference"].as_f64().unwrap();
    assert!((diff - (site - by_hand)).abs() < 1e-9);
    assert_eq!(speed["site"], with["vehicles"][1]["impact_speed"]);
    assert_eq!(speed["damage"], with["vehicles"][1]["impact_speed_damage"]);
    let surplus = with["recorder_surplus"].as_array().unwrap();
    assert_eq!(surplus.len(), 1);
    assert_eq!(surplus[0]["vehicle"], 2);
    assert_eq!(surplus[0]["other_vehicle"], 1);
}

#[test]
fn a_refused_recorder_exits_2_with_field_value_and_rule() {
    let text = std::fs::read_to_string(example("edr-intersection.toml"))
        .unwrap()
        .replacen("window = \"250 ms\"", "window = \"-250 ms\"", 1);
    let err = bad_input(crash().args(["run", "-"]).write_stdin(text));
    assert!(err.contains("vehicle[2].edr.window"), "{err}");
    assert!(err.contains("-250 ms"), "{err}");
    assert!(err.contains("must be > 0 s"), "{err}");
}

/// The sedan's run-out left out: momentum with the SUV's recorded impact
/// speed gives the sedan's separation speed, which is an output of its own
/// (`vehicles[0].separation_speed_from_momentum`), in the JSON, the text
/// and the HTML report; `separation_speed` (given or 1.6a) stays null.
///
/// By hand, from momentum in the ground frame with e(ν) = (cos ν, sin ν):
/// across vehicle 1's approach course (ν_o1 = 0°, so the y component),
/// M2 U2 sin ν_o2 = M1 U_s1 sin ν_s1 + M2 U_s2 sin ν_s2, hence
/// U_s1 = M2 (U2 sin ν_o2 − U_s2 sin ν_s2) / (M1 sin ν_s1),
/// with ν_o2 = −90°, ν_s1 = −49°, U2 the SUV's recorded impact speed and
/// U_s2 its run-out's separation speed, both read from the JSON.
#[test]
fn the_solved_separation_speed_is_an_output() {
    let full = std::fs::read_to_string(example("edr-intersection.toml")).unwrap();
    let start = full.find("[vehicle.trajectory]").unwrap();
    let end = start + full[start..].find("\n\n").unwrap();
    let text = format!("{}{}", &full[..start], &full[end..]);
    let out = succeeds(crash().args(["run", "-", "--json"]).write_stdin(text.clone()));
    let json: Value = serde_json::from_slice(&out.stdout).unwrap();
    let v1 = &json["vehicles"][0];
    assert!(v1["separation_speed"].is_null(), "{v1}");
    assert!(json["vehicles"][1]["separation_speed_from_momentum"].is_null());
    let solved = v1["separation_speed_from_momentum"].as_f64().unwrap();
    let rows = json["recorder_checks"].as_array().unwrap();
    let u2 = rows
        .iter()
        .find(|r| r["vehicle"] == 2 && r["key"] == "impact_speed")
        .unwrap()["recorder"]
        .as_f64()
        .unwrap();
    let us2 = json["vehicles"][1]["separation_speed"].as_f64().unwrap();
    let (m1, m2) = (3000.0, 4200.0);
    let (sin_o2, sin_s1, sin_s2) = (
        (-90f64).to_radians().sin(),
        (-49f64).to_radians().sin(),
        (-69f64).to_radians().sin(),
    );
    let by_hand = m2 * (u2 * sin_o2 - us2 * sin_s2) / (m1 * sin_s1);
    assert!((solved - by_hand).abs() < 1e-9 * by_hand, "{solved} vs {by_hand}");
    assert!(json["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .any(|w| w["code"] == "site_from_recorder"));
    // The text report says it in the recorder's section.
    let out = crash().args(["run", "-"]).write_stdin(text.clone()).output().unwrap();
    let report = String::from_utf8_lossy(&out.stdout);
    let line = format!(
        "vehicle 1's separation speed from momentum with vehicle 2's recorded impact speed: U_s = {solved:.1} mph"
    );
    assert!(report.contains(&line), "{line}\n{report}");
    // And the HTML report.
    let dir = std::env::temp_dir().join(format!("crash-edr-solved-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let html = dir.join("r.html");
    succeeds(
        crash()
            .args(["report", "-", "--samples", "200", "-o", html.to_str().unwrap()])
            .write_stdin(text),
    );
    let page = std::fs::read_to_string(&html).unwrap();
    assert!(
        page.contains(&line.replace('\'', "&#39;")) || page.contains(&line),
        "{line}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
