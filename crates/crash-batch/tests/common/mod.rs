//! Helpers of the batch tests: temporary directories, reading outputs,
//! and the slow oracle — each row written as a case file (TOML), parsed by
//! crash-case, reconstructed, its JSON result flattened.

#![allow(dead_code)]

use std::collections::HashMap;
use std::fmt::Write;
use std::path::{Path, PathBuf};

use crash_core::reconstruct::reconstruct;
use serde_json::Value;

/// A fresh directory under the system's temporary directory.
pub fn temp_dir(name: &str) -> PathBuf {
    let stamp = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .unwrap()
        .as_nanos();
    let dir = std::env::temp_dir().join(format!("crash-batch-test-{name}-{}-{stamp}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

/// The options of a quiet run that writes every digit (the shortest text
/// that reads back to the same double), `chunk_rows` rows a chunk.
pub fn every_digit(chunk_rows: usize) -> crash_batch::BatchOptions {
    crash_batch::BatchOptions {
        digits: None,
        progress: crash_batch::Progress::Never,
        chunk_rows,
        ..crash_batch::BatchOptions::default()
    }
}

/// A CSV output as (header, rows of name → value).
pub fn read_output(path: &Path) -> (Vec<String>, Vec<HashMap<String, String>>) {
    let mut r = csv::ReaderBuilder::new().flexible(false).from_path(path).unwrap();
    let header: Vec<String> = r.headers().unwrap().iter().map(str::to_string).collect();
    let rows = r
        .records()
        .map(|rec| {
            let rec = rec.unwrap();
            header.iter().cloned().zip(rec.iter().map(str::to_string)).collect()
        })
        .collect();
    (header, rows)
}

/// A CSV input as (header, rows of name → value).
pub fn read_input(text: &str) -> (Vec<String>, Vec<HashMap<String, String>>) {
    let mut r = csv::ReaderBuilder::new().from_reader(text.as_bytes());
    let header: Vec<String> = r.headers().unwrap().iter().map(str::to_string).collect();
    let rows = r
        .records()
        .map(|rec| {
            header
                .iter()
                .cloned()
                .zip(rec.unwrap().iter().map(str::to_string))
                .collect()
        })
        .collect();
    (header, rows)
}

/// Column unit endings and the unit strings of a case file.
const UNITS: &[(&str, &str)] = &[
    ("lb_in2", "lb/in^2"),
    ("n_m2", "N/m^2"),
    ("kn_m2", "kN/m^2"),
    ("lb_in", "lb/in"),
    ("n_m", "N/m"),
    ("kn_m", "kN/m"),
    ("deg_s", "deg/s"),
    ("kmh", "km/h"),
    ("ms", "ms"),
    ("mph", "mph"),
    ("deg", "deg"),
    ("lb", "lb"),
    ("kg", "kg"),
    ("in", "in"),
    ("cm", "cm"),
    ("mm", "mm"),
    ("ft", "ft"),
    ("kn", "kN"),
    ("m", "m"),
    ("n", "N"),
    ("s", "s"),
];

/// The recorder's columns with a unit, without their `edr_` (issue 12).
const RECORDER_UNIT_COLUMNS: &[&str] = &[
    "speed",
    "time_before_impact",
    "impact_speed",
    "delta_v_longitudinal",
    "delta_v_lateral",
    "window",
];

/// The columns of a vehicle's own keys, named as in a case file.
const VEHICLE_KEYS: &[&str] = &[
    "weight",
    "mass",
    "front_axle",
    "rear_axle",
    "yaw_radius",
    "length",
    "width",
    "front_overhang",
    "approach_course",
    "approach_sideslip",
    "separation_course",
    "separation_speed",
    "separation_yaw_rate",
];

/// The run-out's columns (the first three with a unit).
const TRAJECTORY_KEYS: [&str; 5] = ["spin_angle", "spin_distance", "final_distance", "friction", "braking"];

/// The crush columns C1 … C6.
const CRUSH_COLUMNS: [&str; 6] = ["c1", "c2", "c3", "c4", "c5", "c6"];

/// The damage's other columns with a unit.
const DAMAGE_UNIT_COLUMNS: &[&str] = &[
    "damage_width",
    "offset",
    "pdof",
    "scrape",
    "a",
    "b",
    "g",
    "nhtsa_intercept",
];

/// (base name, unit string) of a per-vehicle column without its prefix.
fn split_unit(rest: &str) -> (&str, Option<&'static str>) {
    for (ending, unit) in UNITS {
        if let Some(base) = rest.strip_suffix(ending).and_then(|b| b.strip_suffix('_')) {
            let known = [VEHICLE_KEYS, &TRAJECTORY_KEYS[..3], &CRUSH_COLUMNS, DAMAGE_UNIT_COLUMNS];
            let recorder = base
                .strip_prefix("edr_")
                .is_some_and(|b| RECORDER_UNIT_COLUMNS.contains(&b));
            if recorder || known.iter().any(|keys| keys.contains(&base)) {
                return (base, Some(unit));
            }
        }
    }
    (rest, None)
}

fn quote(s: &str) -> String {
    format!("{s:?}")
}

/// The case file (TOML) of a batch row, written independently of the
/// batch's own reading: every value with its unit string. `units` is the
/// batch's result system; `courses` the approach courses (deg) to use when
/// the row leaves them out.
pub fn case_text(row: &HashMap<String, String>, units: &str, courses: Option<[f64; 2]>) -> String {
    let get = |v: usize, base: &str| -> Option<(String, Option<&'static str>)> {
        let prefix = format!("v{}_", v + 1);
        for (k, value) in row {
            let value = value.trim();
            if value.is_empty() {
                continue;
            }
            if let Some(rest) = k.to_ascii_lowercase().strip_prefix(&prefix) {
                let (b, unit) = split_unit(rest);
                if b == base {
                    return Some((value.to_string(), unit));
                }
            }
        }
        None
    };
    let q = |v: usize, base: &str| get(v, base).map(|(x, u)| quote(&format!("{x} {}", u.unwrap_or(""))));
    let mut t = String::new();
    let _ = writeln!(t, "units = {}", quote(units));
    if let Some(m) = row.get("mode").filter(|m| !m.trim().is_empty()) {
        let _ = writeln!(t, "mode = {}", quote(m.trim()));
    }
    for v in 0..2 {
        let _ = writeln!(t, "\n[[vehicle]]");
        if let Some((name, _)) = get(v, "name") {
            let _ = writeln!(t, "name = {}", quote(&name));
        }
        for key in VEHICLE_KEYS {
            if let Some(x) = q(v, key) {
                let _ = writeln!(t, "{key} = {x}");
            }
        }
        if get(v, "approach_course").is_none() {
            if let Some(c) = courses {
                let _ = writeln!(t, "approach_course = {}", c[v]);
            }
        }
        let trajectory: Vec<(&str, String)> = TRAJECTORY_KEYS
            .iter()
            .filter_map(|k| {
                get(v, k).map(|(x, u)| {
                    let text = match u {
                        Some(u) => quote(&format!("{x} {u}")),
                        None => x,
                    };
                    (*k, text)
                })
            })
            .collect();
        if !trajectory.is_empty() {
            let _ = writeln!(t, "[vehicle.trajectory]");
            for (k, x) in trajectory {
                let _ = writeln!(t, "{k} = {x}");
            }
        }
        let damage_keys = [
            "face",
            "damage_width",
            "offset",
            "pdof",
            "scrape",
            "c1",
            "a",
            "b",
            "g",
            "class",
            "nhtsa_vehicle",
            "nhtsa_intercept",
        ];
        if damage_keys.iter().any(|k| get(v, k).is_some()) {
            let _ = writeln!(t, "[vehicle.damage]");
            if let Some((face, _)) = get(v, "face") {
                let _ = writeln!(t, "face = {}", quote(&face));
            }
            if let Some(x) = q(v, "damage_width") {
                let _ = writeln!(t, "width = {x}");
            }
            for key in ["offset", "pdof", "scrape"] {
                if let Some(x) = q(v, key) {
                    let _ = writeln!(t, "{key} = {x}");
                }
            }
            let crush: Vec<String> = CRUSH_COLUMNS.iter().map_while(|k| q(v, k)).collect();
            if !crush.is_empty() {
                let _ = writeln!(t, "crush = [{}]", crush.join(", "));
            }
            let mut stiffness = Vec::new();
            for (col, key) in [("a", "A"), ("b", "B"), ("g", "G")] {
                if let Some(x) = q(v, col) {
                    stiffness.push(format!("{key} = {x}"));
                }
            }
            if let Some((c, _)) = get(v, "class") {
                stiffness.push(format!("class = {}", quote(&c)));
            }
            if let Some((n, _)) = get(v, "nhtsa_vehicle") {
                stiffness.push(format!("vehicle = {}", quote(&n)));
            }
            if let Some(x) = q(v, "nhtsa_intercept") {
                stiffness.push(format!("intercept = {x}"));
            }
            if !stiffness.is_empty() {
                let _ = writeln!(t, "stiffness = {{ {} }}", stiffness.join(", "));
            }
        }
        // The event data recorder (issue 12): `edr_…` columns as `[vehicle.edr]`.
        let mut edr = Vec::new();
        for key in RECORDER_UNIT_COLUMNS {
            if let Some(x) = q(v, &format!("edr_{key}")) {
                edr.push(format!("{key} = {x}"));
            }
        }
        if let Some((x, _)) = get(v, "edr_deceleration") {
            edr.push(format!("deceleration = {x}"));
        }
        for key in ["records_lateral", "complete"] {
            if let Some((x, _)) = get(v, &format!("edr_{key}")) {
                let b = matches!(x.to_ascii_lowercase().as_str(), "true" | "yes");
                edr.push(format!("{key} = {b}"));
            }
        }
        if !edr.is_empty() {
            let _ = writeln!(t, "[vehicle.edr]\n{}", edr.join("\n"));
        }
    }
    t
}

/// The JSON result flattened as the batch names its columns (without
/// units): `v1_delta_v_damage`, `v2_spin_rho_star`, `restitution_damage`.
pub fn flatten(json: &Value) -> HashMap<String, Value> {
    let mut out = HashMap::new();
    for (i, v) in json["vehicles"].as_array().unwrap().iter().enumerate() {
        for (k, x) in v.as_object().unwrap() {
            match x {
                Value::Object(m) => {
                    for (k2, y) in m {
                        out.insert(format!("v{}_{k}_{k2}", i + 1), y.clone());
                    }
                }
                _ => {
                    out.insert(format!("v{}_{k}", i + 1), x.clone());
                }
            }
        }
    }
    for (k, x) in json.as_object().unwrap() {
        match x {
            Value::Object(m) if k != "units" && k != "options" => {
                for (k2, y) in m {
                    out.insert(format!("{k}_{k2}"), y.clone());
                }
            }
            Value::Number(_) | Value::Bool(_) | Value::Null => {
                out.insert(k.clone(), x.clone());
            }
            _ => {}
        }
    }
    // The recorder's triples (`recorder_checks`, issue 12) as the batch
    // names them: `v1_delta_v_longitudinal_site_difference`; the surplus
    // (`recorder_surplus`) as `v1_recorder_surplus_residual`.
    for row in json["recorder_checks"].as_array().into_iter().flatten() {
        let v = row["vehicle"].as_u64().unwrap();
        let key = row["key"].as_str().unwrap();
        for (k, x) in row.as_object().unwrap() {
            if ["quantity", "vehicle", "key", "unit", "site_equation", "damage_equation"].contains(&k.as_str()) {
                continue;
            }
            // The impact speed's site and damage values are the columns
            // impact_speed and impact_speed_damage already.
            if key == "impact_speed" && (k == "site" || k == "damage") {
                continue;
            }
            out.insert(format!("v{v}_{key}_{k}"), x.clone());
        }
    }
    for s in json["recorder_surplus"].as_array().into_iter().flatten() {
        let v = s["vehicle"].as_u64().unwrap();
        for k in ["other_speed", "residual", "limit", "disagrees"] {
            out.insert(format!("v{v}_recorder_surplus_{k}"), s[k].clone());
        }
    }
    out
}

/// Whether a result column is one of the recorder's (blank without a
/// recorder, where the JSON has no row).
pub fn is_recorder_column(key: &str) -> bool {
    key.get(3..).is_some_and(|k| {
        [
            "impact_speed_",
            "delta_v_longitudinal_",
            "delta_v_lateral_",
            "recorder_surplus_",
        ]
        .iter()
        .any(|p| k.starts_with(p))
            && !["impact_speed_damage", "delta_v_lateral_x"].contains(&k)
    })
}

/// A result column's name without its unit and `_result`: the flattened key.
pub fn key_of(column: &str) -> String {
    let endings = [
        "_deg_s", "_ft_lb", "_mph", "_kmh", "_deg", "_in", "_lb", "_s", "_m", "_j", "_n",
    ];
    let mut k = column.to_string();
    for e in endings {
        if let Some(s) = k.strip_suffix(e) {
            k = s.to_string();
            break;
        }
    }
    k.strip_suffix("_result").map(str::to_string).unwrap_or(k)
}

/// The oracle's reconstruction of a case text: the flattened JSON result,
/// or the case file's error.
pub fn oracle(text: &str) -> Result<(HashMap<String, Value>, Value), String> {
    let case = crash_case::parse_case(text, crash_case::Format::Toml).map_err(|e| e.to_string())?;
    let rec = reconstruct(&case);
    let mut json = crash_report::json::result(&case, &rec);
    let (rows, surplus) =
        crash_outputs::recorder::rows(crash_outputs::Out(case.units), &crash_core::edr::checks(&case, &rec));
    json["recorder_checks"] = serde_json::to_value(rows).unwrap();
    json["recorder_surplus"] = serde_json::to_value(surplus).unwrap();
    Ok((flatten(&json), json))
}

/// Close within a relative (and tiny absolute) tolerance.
pub fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-9 * a.abs().max(b.abs()) + 1e-9
}
