//! The accuracy numbers of docs/accuracy.md reproduce from one call
//! (`crash accuracy`, `accuracy_report`), and say what they should.

use crash_batch::{accuracy_report, AccuracyOptions};

const BEGIN: &str = "<!-- accuracy:begin -->";
const END: &str = "<!-- accuracy:end -->";

#[test]
fn the_report_is_deterministic_and_is_the_one_in_the_docs() {
    let (a, json) = accuracy_report(&AccuracyOptions::default()).unwrap();
    let (b, _) = accuracy_report(&AccuracyOptions::default()).unwrap();
    assert_eq!(a, b, "the same data and options give the same text");
    let doc = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../../docs/accuracy.md")).unwrap();
    let start = doc.find(BEGIN).expect("docs/accuracy.md has the generated block") + BEGIN.len();
    let end = doc.find(END).expect("and its end");
    assert_eq!(
        doc[start..end].trim(),
        a.trim(),
        "docs/accuracy.md is out of date: paste the output of `crash accuracy --markdown` \
         (cargo run -p crash-batch --example accuracy) between the markers"
    );
    // The JSON has the same numbers.
    let methods = json["methods"].as_array().unwrap();
    assert_eq!(methods[0]["key"], "loo");
    assert_eq!(methods[0]["tests"], json["tests"]);
}

#[test]
fn a_vehicles_own_tests_beat_generic_coefficients() {
    let (_, json) = accuracy_report(&AccuracyOptions::default()).unwrap();
    let mae = |key: &str| {
        json["methods"]
            .as_array()
            .unwrap()
            .iter()
            .find(|m| m["key"] == key)
            .unwrap()["mean_abs_error_mph"]
            .as_f64()
            .unwrap()
    };
    let own = mae("loo");
    for generic in ["median", "class1", "class2", "class3", "class4", "class5"] {
        assert!(own < mae(generic), "{own} vs {generic} {}", mae(generic));
    }
    // Every test of the set has a prediction from every method.
    for p in json["predictions"].as_array().unwrap() {
        for (_, v) in p["predicted_mph"].as_object().unwrap() {
            assert!(v.as_f64().is_some_and(|x| x.is_finite() && x > 0.0), "{p}");
        }
    }
}
