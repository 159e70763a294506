//! The batch against the slow oracle: every row written as its own case
//! file, parsed by crash-case, reconstructed and its JSON result flattened.
//! Same rows accepted and refused, same numbers (to 1e-9 relative: the
//! batch writes every digit here), same text columns.

mod common;

use std::collections::HashMap;
use std::fmt::Write;

use common::{case_text, close, every_digit, is_recorder_column, key_of, oracle, read_input, read_output, temp_dir};
use crash_batch::run_batch;
use crash_batch::sample::{damage_only_rows, Rng};
use serde_json::Value;

/// Several chunks, and tasks that do not divide them.
const CHUNK_ROWS: usize = 37;

/// (ν1, ν2) in degrees for a row without approach courses: vehicle 1 at 0,
/// vehicle 2 such that the two estimated forces are opposed (docs/batch.md):
/// ν2 = ν1 + PDOF1 − PDOF2 + 180, wrapped to (−180, 180].
fn derived_courses(row: &HashMap<String, String>) -> [f64; 2] {
    let pdof = |v: usize| -> f64 {
        let given = row
            .get(&format!("v{v}_pdof_deg"))
            .and_then(|p| p.trim().parse::<f64>().ok());
        given.unwrap_or_else(|| {
            match row
                .get(&format!("v{v}_face"))
                .map(|s| s.trim().to_ascii_lowercase())
                .as_deref()
            {
                Some("right") => 90.0,
                Some("rear") => 180.0,
                Some("left") => -90.0,
                _ => 0.0,
            }
        })
    };
    let mut nu2 = (pdof(1) - pdof(2) + 180.0).rem_euclid(360.0);
    if nu2 > 180.0 {
        nu2 -= 360.0;
    }
    [0.0, nu2]
}

/// The six crush columns of a vehicle: 2, 4 or 6 points drawn from
/// `range`, written with `decimals` decimals, the rest blank.
fn crush_columns(text: &mut String, rng: &mut Rng, range: (f64, f64), decimals: usize) {
    let points = [2, 4, 6][rng.pick(3)];
    for j in 0..6 {
        if j < points {
            let _ = write!(text, ",{:.*}", decimals, rng.range(range.0, range.1));
        } else {
            text.push(',');
        }
    }
}

/// Run `input` through the batch and through the oracle, row by row.
/// Returns (rows computed, rows refused) and checks they agree.
fn compare(name: &str, input: &str, units: &str) -> (usize, usize) {
    let dir = temp_dir(name);
    let path = dir.join("in.csv");
    std::fs::write(&path, input).unwrap();
    let out = dir.join("out.csv");
    let summary = run_batch(&path, &out, &every_digit(CHUNK_ROWS)).unwrap();
    let (_, rows) = read_input(input);
    let (header, results) = read_output(&out);
    assert_eq!(results.len(), rows.len(), "every row is in the output");
    assert_eq!(summary.rows as usize, rows.len());
    let first_result = header.iter().position(|h| h == "input_line").unwrap();
    let (mut computed, mut refused) = (0, 0);
    for (i, (row, got)) in rows.iter().zip(&results).enumerate() {
        let has_courses = row
            .iter()
            .any(|(k, v)| k.ends_with("approach_course_deg") && !v.trim().is_empty());
        let courses = (!has_courses).then(|| derived_courses(row));
        let text = case_text(row, units, courses);
        let error = &got["error"];
        match oracle(&text) {
            Err(e) => {
                assert!(
                    !error.is_empty(),
                    "row {}: the case file refuses it ({e}) but the batch computed it\n{text}",
                    i + 2
                );
                refused += 1;
            }
            Ok((want, json)) => {
                assert!(
                    error.is_empty(),
                    "row {}: the batch refused it ({error}) but the case file computes it\n{text}",
                    i + 2
                );
                computed += 1;
                for column in &header[first_result + 1..] {
                    let key = key_of(column);
                    let cell = &got[column];
                    match column.as_str() {
                        "warnings" => {
                            // A damage-only row (no separation speed for
                            // either vehicle) leaves out the expected
                            // no_site_data (docs/batch.md).
                            let damage_only = (0..2).all(|v| json["vehicles"][v]["separation_speed"].is_null());
                            let codes: Vec<&str> = json["warnings"]
                                .as_array()
                                .unwrap()
                                .iter()
                                .map(|w| w["code"].as_str().unwrap())
                                .filter(|c| !(damage_only && *c == "no_site_data"))
                                .collect();
                            assert_eq!(cell, &codes.join(";"), "row {}", i + 2);
                        }
                        "error" => {}
                        _ if column.ends_with("pdof_source") => {
                            let v = column[..2].trim_start_matches('v').parse::<usize>().unwrap() - 1;
                            let want = json["vehicles"][v]["pdof_source"].as_str().unwrap_or("");
                            assert_eq!(cell, want, "row {} {column}", i + 2);
                        }
                        _ if column.ends_with("spin_method") => {
                            let v = column[..2].trim_start_matches('v').parse::<usize>().unwrap() - 1;
                            let want = json["vehicles"][v]["spin"]["method"].as_str().unwrap_or("");
                            assert_eq!(cell, want, "row {} {column}", i + 2);
                        }
                        "momentum_rejected" => {
                            assert_eq!(cell, &json["momentum_rejected"].to_string(), "row {}", i + 2);
                        }
                        _ => {
                            // A nested object (spin, crush_centroid) that is null has no keys.
                            let parent = ["spin", "crush_centroid"]
                                .iter()
                                .map(|g| format!("{}_{g}", &key[..2]))
                                .find(|p| key.starts_with(p.as_str()) && want.get(p) == Some(&Value::Null));
                            let w = match (want.get(&key), parent) {
                                (Some(w), _) => w,
                                (None, Some(_)) => &Value::Null,
                                (None, None) if is_recorder_column(&key) => &Value::Null,
                                (None, None) => panic!("{column}: no key {key} in the JSON result"),
                            };
                            match w {
                                Value::Null => {
                                    assert!(cell.is_empty(), "row {} {column}: {cell} where JSON has null", i + 2)
                                }
                                Value::Number(n) => {
                                    let w = n.as_f64().unwrap();
                                    let g: f64 = cell.parse().unwrap_or_else(|_| {
                                        panic!("row {} {column}: {cell:?} where JSON has {w}", i + 2)
                                    });
                                    assert!(close(g, w), "row {} {column}: {g} vs {w}", i + 2);
                                }
                                Value::Bool(b) => assert_eq!(cell, &b.to_string(), "row {} {column}", i + 2),
                                other => panic!("{column}: {other}"),
                            }
                        }
                    }
                }
            }
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
    (computed, refused)
}

#[test]
fn damage_only_rows_match_their_own_cases() {
    let input = damage_only_rows(300, 11);
    let (computed, refused) = compare("damage-only", &input, "us");
    assert!(computed >= 290, "{computed} computed, {refused} refused");
}

/// Rows that break a rule of the case file, each one way: both refuse them.
#[test]
fn rule_breaking_rows_are_refused_alike() {
    let input = damage_only_rows(12, 5);
    let (header, rows) = read_input(&input);
    let changes: &[&[(&str, &str)]] = &[
        &[("v1_damage_width_in", "-40")],
        &[("v1_damage_width_in", "200")],
        &[("v1_offset_in", "60")],
        &[("v1_c2_in", "400")],
        &[("v1_length_in", "50")],
        &[("v1_weight_lb", "0")],
        &[("v2_yaw_radius_in", "-3")],
        &[("v1_a_lb_in", ""), ("v1_b_lb_in2", ""), ("v1_class", "7")],
        &[("v1_a_lb_in", ""), ("v1_b_lb_in2", ""), ("v1_class", "0")],
        &[("v1_a_lb_in", "300"), ("v1_b_lb_in2", "40"), ("v1_class", "3")],
        &[("v1_b_lb_in2", "")],
        &[("v1_face", "top")],
        &[("v2_pdof_deg", "9000")],
        &[("v1_front_axle_in", "")],
        &[("v2_width_in", "")],
        &[("v1_c1_in", "-1")],
    ];
    let mut text = header.join(",");
    text.push('\n');
    for (k, change) in changes.iter().enumerate() {
        let mut row = rows[k % rows.len()].clone();
        for (col, value) in *change {
            row.insert(col.to_string(), value.to_string());
        }
        let fields: Vec<String> = header.iter().map(|h| row[h].clone()).collect();
        let _ = writeln!(text, "{}", fields.join(","));
    }
    let (computed, refused) = compare("refused", &text, "us");
    assert_eq!((computed, refused), (0, changes.len()));
}

/// Full cases: courses, separation, run-outs (or separation speeds), both
/// modes; and metric columns with class and NHTSA stiffness.
#[test]
fn full_cases_and_metric_rows_match_their_own_cases() {
    let mut rng = Rng::new(99);
    let header = "case,mode,\
v1_name,v1_weight_lb,v1_front_axle_in,v1_rear_axle_in,v1_yaw_radius_in,v1_length_in,v1_width_in,v1_front_overhang_in,\
v1_approach_course_deg,v1_separation_course_deg,v1_separation_speed_mph,v1_spin_angle_deg,v1_spin_distance_ft,v1_final_distance_ft,v1_friction,v1_braking,\
v1_face,v1_damage_width_in,v1_offset_in,v1_c1_in,v1_c2_in,v1_c3_in,v1_c4_in,v1_c5_in,v1_c6_in,v1_pdof_deg,v1_scrape_in,v1_a_lb_in,v1_b_lb_in2,v1_g_lb,\
v2_name,v2_weight_lb,v2_front_axle_in,v2_rear_axle_in,v2_yaw_radius_in,v2_length_in,v2_width_in,v2_front_overhang_in,\
v2_approach_course_deg,v2_separation_course_deg,v2_separation_speed_mph,v2_spin_angle_deg,v2_spin_distance_ft,v2_final_distance_ft,v2_friction,v2_braking,\
v2_face,v2_damage_width_in,v2_offset_in,v2_c1_in,v2_c2_in,v2_c3_in,v2_c4_in,v2_c5_in,v2_c6_in,v2_pdof_deg,v2_scrape_in,v2_a_lb_in,v2_b_lb_in2,v2_g_lb,\
v1_edr_delta_v_longitudinal_mph,v1_edr_delta_v_lateral_mph,v1_edr_records_lateral,v1_edr_impact_speed_mph,\
v2_edr_speed_mph,v2_edr_time_before_impact_s,v2_edr_deceleration,v2_edr_delta_v_longitudinal_mph,v2_edr_complete";
    let mut text = format!("{header}\n");
    for i in 0..80 {
        let mode = ["revised", "crash3", ""][rng.pick(3)];
        let _ = write!(text, "{i},{mode}");
        // Vehicle 1 eastbound, struck on its right side; vehicle 2 northbound-ish, front.
        let course2 = -90.0 + rng.range(-35.0, 35.0);
        for v in 0..2 {
            let weight = rng.range(2400.0, 4800.0).round();
            let (a, b) = (rng.range(38.0, 48.0).round(), rng.range(56.0, 66.0).round());
            let k = ((a * b).sqrt()).round();
            let overhang = rng.range(32.0, 40.0).round();
            let length = a + b + overhang + 45.0;
            let width = rng.range(68.0, 76.0).round();
            let course = if v == 0 { 0.0 } else { course2.round() };
            let sep_course = if v == 0 {
                rng.range(-70.0, -20.0)
            } else {
                course2 + rng.range(-20.0, 30.0)
            }
            .round();
            let _ = write!(
                text,
                ",Car {},{weight},{a},{b},{k},{length},{width},{overhang},{course},{sep_course}",
                v + 1
            );
            if rng.pick(4) == 0 {
                let _ = write!(text, ",{:.1},,,,,", rng.range(5.0, 25.0));
            } else {
                let spin = rng.range(-300.0, 300.0).round();
                let _ = write!(
                    text,
                    ",,{spin},{:.1},{:.1},{:.2},{:.2}",
                    rng.range(8.0, 60.0),
                    rng.range(0.0, 15.0),
                    rng.range(0.5, 0.9),
                    rng.range(0.1, 1.0)
                );
            }
            let (face, size, pdof) = if v == 0 {
                // The force on vehicle 1 comes from where vehicle 2 came
                // from: its course + 180°, on vehicle 1's right (+90°).
                ("right", length, course2 + 180.0)
            } else {
                ("front", width, 0.0)
            };
            let l = (size * rng.range(0.35, 0.7)).round();
            let offset = rng.range(-0.1, 0.1) * (size - l);
            let scrape = if rng.pick(5) == 0 { rng.range(1.0, 12.0) } else { 0.0 };
            let _ = write!(text, ",{face},{l},{offset:.1}");
            crush_columns(&mut text, &mut rng, (2.0, 16.0), 1);
            let g = if rng.pick(2) == 0 {
                format!("{:.0}", rng.range(100.0, 1500.0))
            } else {
                String::new()
            };
            let _ = write!(
                text,
                ",{:.0},{scrape:.1},{:.0},{:.0},{g}",
                pdof + rng.range(-15.0, 15.0),
                if v == 0 {
                    rng.range(80.0, 160.0)
                } else {
                    rng.range(250.0, 400.0)
                },
                if v == 0 {
                    rng.range(30.0, 60.0)
                } else {
                    rng.range(40.0, 90.0)
                }
            );
        }
        // Event data recorders (issue 12) on about half the rows: the
        // recorder columns then hold the triples, else they are blank.
        match rng.pick(4) {
            0 => text.push_str(",,,,,,,,,"),
            1 => {
                let _ = write!(
                    text,
                    ",{:.1},{:.1},yes,{:.1},,,,,",
                    rng.range(-5.0, 5.0),
                    rng.range(-25.0, -5.0),
                    rng.range(10.0, 45.0)
                );
            }
            2 => {
                let _ = write!(
                    text,
                    ",{:.1},,false,,{:.1},{:.1},{:.2},{:.1},no",
                    rng.range(-5.0, 5.0),
                    rng.range(15.0, 50.0),
                    rng.range(0.5, 2.5),
                    rng.range(0.0, 0.6),
                    rng.range(-25.0, -5.0)
                );
            }
            _ => text.push_str(",,,,,,,,,"),
        }
        text.push('\n');
    }
    let (computed, refused) = compare("full", &text, "us");
    assert!(computed >= 70, "{computed} computed, {refused} refused");

    // Metric columns (results in metric), class and NHTSA stiffness, no site data.
    let header = "v1_mass_kg,v1_front_axle_m,v1_rear_axle_m,v1_yaw_radius_m,v1_length_m,v1_width_m,v1_front_overhang_m,\
v1_face,v1_damage_width_cm,v1_offset_cm,v1_c1_cm,v1_c2_cm,v1_c3_cm,v1_c4_cm,v1_c5_cm,v1_c6_cm,v1_pdof_deg,v1_class,v1_nhtsa_vehicle,v1_nhtsa_intercept_kmh,\
v2_mass_kg,v2_front_axle_m,v2_rear_axle_m,v2_yaw_radius_m,v2_length_m,v2_width_m,v2_front_overhang_m,\
v2_face,v2_damage_width_mm,v2_offset_mm,v2_c1_mm,v2_c2_mm,v2_c3_mm,v2_c4_mm,v2_c5_mm,v2_c6_mm,v2_pdof_deg,v2_a_kn_m,v2_b_kn_m2,v2_g_n";
    let mut text = format!("{header}\n");
    let vehicles = [
        "honda civic 2003",
        "2010 cadillac cts",
        "1998 chevrolet cavalier",
        "chevrolet citation 1982",
    ];
    for i in 0..40 {
        let (m1, m2) = (rng.range(1000.0, 2200.0).round(), rng.range(1000.0, 2200.0).round());
        let (w1, w2) = (rng.range(1.70, 1.90), rng.range(1.70, 1.90));
        let stiffness1 = match i % 3 {
            0 => format!("{},,", 1 + rng.pick(5)),
            1 => format!(",{},", vehicles[rng.pick(vehicles.len())]),
            _ => format!(",{},{:.0}", vehicles[rng.pick(vehicles.len())], rng.range(0.0, 14.0)),
        };
        let l1 = rng.range(0.8, 1.6);
        let _ = write!(
            text,
            "{m1},1.1,1.6,1.3,4.6,{w1:.3},0.9,front,{:.0},{:.0}",
            l1 * 100.0,
            rng.range(-5.0, 5.0)
        );
        for _ in 0..6 {
            let _ = write!(text, ",{:.1}", rng.range(5.0, 60.0));
        }
        let _ = write!(text, ",{:.0},{stiffness1}", rng.range(-10.0, 10.0));
        let (face2, pdof2) = if i % 2 == 0 { ("rear", 180.0) } else { ("front", 0.0) };
        let _ = write!(text, ",{m2},1.0,1.7,1.3,4.5,{w2:.3},0.85,{face2},{:.0},0", w2 * 800.0);
        crush_columns(&mut text, &mut rng, (50.0, 500.0), 0);
        let _ = writeln!(
            text,
            ",{:.0},{:.1},{:.0},",
            pdof2 + rng.range(-10.0, 10.0),
            rng.range(40.0, 80.0),
            rng.range(300.0, 900.0)
        );
    }
    let (computed, refused) = compare("metric", &text, "metric");
    assert!(computed >= 30, "{computed} computed, {refused} refused");
}
