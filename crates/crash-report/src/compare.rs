//! `crash compare`: the revised and CRASH3 reconstructions side by side.

use crate::quantities::{CASE, VEHICLE};
use crate::text::{decimals, pad, show, Style};
use crash_core::case::Case;
use crash_core::reconstruct::Reconstruction;
use crash_core::units::Dimension;
use crash_outputs::Out;
use serde_json::{json, Value};
use std::fmt::Write;

/// The quantities compared, by key of [`VEHICLE`] and [`CASE`].
const VEHICLE_KEYS: [&str; 9] = [
    "separation_speed",
    "separation_yaw_rate",
    "impact_speed",
    "delta_v",
    "crush_energy",
    "oblique_factor",
    "delta_v_damage",
    "yaw_rate_damage",
    "impact_speed_damage",
];
const CASE_KEYS: [&str; 6] = [
    "closing_speed",
    "closing_speed_damage",
    "damage",
    "scraping_factor",
    "equivalent_energy",
    "rebound_factor",
];

/// One compared quantity in case units: name, equation, dimension, revised and CRASH3 values.
struct Row {
    name: String,
    eq: &'static str,
    dim: Dimension,
    revised: Option<f64>,
    crash3: Option<f64>,
}

fn rows(o: Out, rev: &Reconstruction, c3: &Reconstruction) -> Vec<Row> {
    let mut out = Vec::new();
    for field in VEHICLE_KEYS.iter().filter_map(|k| VEHICLE.iter().find(|f| f.key == *k)) {
        for i in 0..2 {
            out.push(Row {
                name: format!("{}, vehicle {}", field.label, i + 1),
                eq: field.eq,
                dim: field.dim,
                revised: o.field(field, field.value(rev, i)),
                crash3: o.field(field, field.value(c3, i)),
            });
        }
    }
    for key in CASE_KEYS {
        // "damage" is the damage half of the restitution group.
        let found = CASE
            .iter()
            .find(|f| f.key == key && (key != "damage" || f.group == Some("restitution")));
        if let Some(field) = found {
            out.push(Row {
                name: field.label.to_string(),
                eq: field.eq,
                dim: field.dim,
                revised: o.field(field, field.value(rev)),
                crash3: o.field(field, field.value(c3)),
            });
        }
    }
    out
}

/// Readable comparison of the two modes.
pub fn report(case: &Case, rev: &Reconstruction, c3: &Reconstruction, style: Style) -> String {
    let o = Out(case.units);
    let mut s = String::new();
    let title = crate::svg::title_of_case(case);
    let _ = writeln!(s, "{}", style.heading(&format!("CRASH revised vs CRASH3 — {title}")));
    let _ = writeln!(s, "  revised: the paper's equations; crash3: CRASH3's assumptions (no restitution or scraping, 1 + tan² α, locked polynomials, 4 mph check)\n");
    let head = format!(
        "{:<40}{:<9}{:>16}{:>16}{:>14}{:>9}",
        "quantity", "eq.", "revised", "crash3", "rev − crash3", "% of c3"
    );
    let _ = writeln!(s, "{}", style.heading(&head));
    for r in rows(o, rev, c3) {
        let (a, b) = (r.revised, r.crash3);
        let d = decimals(r.dim, o.0);
        let u = o.display(r.dim);
        let diff = a.zip(b).map(|(a, b)| a - b);
        let pct = a
            .zip(b)
            .and_then(|(a, b)| (b.abs() > 1e-12).then(|| 100.0 * (a - b) / b));
        let _ = writeln!(
            s,
            "  {}{:<9}{:>16}{:>16}{:>14}{:>9}",
            pad(&r.name, 38),
            format!("({})", r.eq),
            show(a, d, u),
            show(b, d, u),
            show(diff, d, ""),
            show(pct, 1, "")
        );
    }
    for (name, rec) in [("revised", rev), ("crash3", c3)] {
        let _ = writeln!(s);
        let _ = writeln!(
            s,
            "{}",
            style.heading(&format!("Warnings, {name} ({})", rec.warnings.len()))
        );
        for w in &rec.warnings {
            let _ = writeln!(s, "  {} {}", style.warn(&format!("[{}]", w.code)), w.message);
        }
    }
    s
}

/// The comparison as JSON: both results and the differences (revised − crash3).
pub fn json(case: &Case, rev: &Reconstruction, c3: &Reconstruction) -> Value {
    let o = Out(case.units);
    let differences: Vec<Value> = rows(o, rev, c3)
        .into_iter()
        .map(|r| {
            let (a, b) = (r.revised, r.crash3);
            json!({
                "quantity": r.name, "equation": r.eq, "unit": o.symbol(r.dim),
                "revised": a, "crash3": b, "difference": a.zip(b).map(|(a, b)| a - b),
            })
        })
        .collect();
    json!({
        "revised": crate::json::result(case, rev),
        "crash3": crate::json::result(case, c3),
        "differences": differences,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_compared_key_exists() {
        for k in VEHICLE_KEYS {
            assert!(VEHICLE.iter().any(|f| f.key == k), "{k}");
        }
        for k in CASE_KEYS {
            assert!(CASE.iter().any(|f| f.key == k), "{k}");
        }
    }
}
