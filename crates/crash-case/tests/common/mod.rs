//! Helpers shared by the integration tests.
#![allow(dead_code)]

use crash_case::{parse_case, CaseError, FieldError, Format};
use crash_core::case::Case;
use serde_json::Value;

/// Parse TOML that must be valid.
pub fn ok(text: &str) -> Case {
    parse_case(text, Format::Toml).unwrap_or_else(|e| panic!("{e}\n--- in ---\n{text}"))
}

/// Parse TOML that must be invalid; its field errors.
pub fn field_errors(text: &str) -> Vec<FieldError> {
    match parse_case(text, Format::Toml) {
        Err(CaseError::Invalid(errors)) => errors,
        Err(other) => panic!("expected field errors, got {other}\n--- in ---\n{text}"),
        Ok(_) => panic!("expected field errors, the case parsed\n--- in ---\n{text}"),
    }
}

/// Parse TOML that must be invalid with errors at exactly `paths`, in that
/// order; its field errors.
pub fn errors_at(text: &str, paths: &[&str]) -> Vec<FieldError> {
    let errors = field_errors(text);
    let got: Vec<&str> = errors.iter().map(|e| e.path.as_str()).collect();
    assert_eq!(got, paths, "{errors:#?}");
    errors
}

/// The one field error of `text` at `path`, or a panic listing them all.
pub fn error_at(text: &str, path: &str) -> FieldError {
    let errors = field_errors(text);
    let at: Vec<_> = errors.iter().filter(|e| e.path == path).collect();
    match at.as_slice() {
        [e] => (*e).clone(),
        _ => panic!(
            "expected one error at {path}, got:\n{}",
            CaseError::Invalid(errors.clone())
        ),
    }
}

/// Assert two cases hold the same values to `rel` relative (absolute near
/// zero), ignoring the unit system they were written in.
pub fn assert_same_case(a: &Case, b: &Case, rel: f64) {
    let mut a = serde_json::to_value(a).unwrap();
    let mut b = serde_json::to_value(b).unwrap();
    for v in [&mut a, &mut b] {
        let top = v.as_object_mut().unwrap();
        top.remove("units");
        // The record of derived inputs says how a value was reached, which
        // differs between equivalent spellings; the values themselves are
        // compared where they are used.
        top.remove("derived");
    }
    compare(&a, &b, rel, "case");
}

fn compare(a: &Value, b: &Value, rel: f64, path: &str) {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            let scale = x.abs().max(y.abs()).max(1e-9);
            assert!((x - y).abs() <= rel * scale, "{path}: {x} vs {y}");
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{path}: lengths");
            for (i, (x, y)) in x.iter().zip(y).enumerate() {
                compare(x, y, rel, &format!("{path}[{i}]"));
            }
        }
        (Value::Object(x), Value::Object(y)) => {
            let kx: Vec<_> = x.keys().collect();
            let ky: Vec<_> = y.keys().collect();
            assert_eq!(kx, ky, "{path}: keys");
            for (k, v) in x {
                compare(v, &y[k], rel, &format!("{path}.{k}"));
            }
        }
        _ => assert_eq!(a, b, "{path}"),
    }
}

/// A complete case in US units exercising every key (bare numbers).
pub const US_CASE: &str = include_str!("../fixtures/every-key-us.toml");

/// [`US_CASE`] in metric units, bare numbers converted by hand with the
/// exact definitions (1 in = 0.0254 m, 1 ft = 0.3048 m, 1 lb = 0.453 592 37 kg,
/// 1 lbf = 4.448 221 615 260 5 N, 1 mph = 1.609 344 km/h):
/// 3000 lb = 1360.777 11 kg; 1555 lbf·ft·s² = 1555 × 1.355 817 948 331 400 4
/// = 2108.296 909 655 327 622 kg·m²; 90 lb/in = 90 × 4.448 221 615 260 5 / 0.0254
/// = 15 761.415 172 182 874 N/m; 40 lb/in² = 275 790.291 726 734 45 N/m²;
/// 110 lb = 489.304 377 678 655 N; 28 mph = 45.061 632 km/h;
/// 7.7 mph = 12.391 948 8 km/h; 1.2 mph/in = 1.2 × 1.609 344 / 2.54 = 0.760 32 km/h/cm.
pub const METRIC_CASE: &str = include_str!("../fixtures/every-key-metric.toml");

/// [`US_CASE`] written with a unit string for every quantity, in units of
/// neither system where possible (a metric file with US and odd units).
pub const STRINGS_CASE: &str = include_str!("../fixtures/every-key-strings.toml");

/// The template with the first occurrence of `from` replaced by `to`.
pub fn template_with(from: &str, to: &str) -> String {
    assert!(crash_case::TEMPLATE.contains(from), "not in the template: {from}");
    crash_case::TEMPLATE.replacen(from, to, 1)
}

/// The template with several replacements, in order.
pub fn template_with_all(changes: &[(&str, &str)]) -> String {
    let mut text = crash_case::TEMPLATE.to_string();
    for (from, to) in changes {
        assert!(text.contains(from), "not in the template: {from}");
        text = text.replacen(from, to, 1);
    }
    text
}
