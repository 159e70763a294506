//! Issue 12 through the real binary: the recorder's triples in
//! `crash run --json` (new keys beside the contract's `pairs`, which keep
//! their rows), empty for a case without a recorder; a refused recorder
//! exits 2 naming the field, the value and the rule.

mod common;

use common::{crash, example};
use serde_json::Value;

fn json(path: &std::path::Path) -> Value {
    let out = crash().arg("run").arg(path).arg("--json").output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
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
    let out = crash().args(["run", "-"]).write_stdin(text).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(err.contains("vehicle[2].edr.window"), "{err}");
    assert!(err.contains("-250 ms"), "{err}");
    assert!(err.contains("must be > 0 s"), "{err}");
}
