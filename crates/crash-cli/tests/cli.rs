//! The `crash` command through the real binary: contract keys, examples,
//! exit codes, units invariance, bad input.

mod common;

use approx::assert_relative_eq;
use common::{bad_input, crash, examples_dir, stderr_with, stdout_with, succeeds};
use serde_json::Value;

fn run_json(path: &str, extra: &[&str]) -> Value {
    let out = succeeds(
        crash()
            .arg("run")
            .arg(examples_dir().join(path))
            .arg("--json")
            .args(extra),
    );
    serde_json::from_slice(&out.stdout).expect("one JSON object")
}

fn json_of_text(toml: &str) -> Value {
    let out = succeeds(crash().args(["run", "-", "--json"]).write_stdin(toml));
    serde_json::from_slice(&out.stdout).unwrap()
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

#[test]
fn demo_prints_the_report() {
    let out = succeeds(crash().arg("demo"));
    let text = stdout_with(
        &out,
        &[
            "Inputs",
            "Momentum solution",
            "Damage solution",
            "Paired outputs",
            "(2.1)",
            "(4.6a,b)",
        ],
    );
    // Not a terminal: no colour codes.
    assert!(!text.contains('\u{1b}'));
}

#[test]
fn example_template_runs_with_every_contract_key() {
    let template = succeeds(crash().arg("example"));
    let d = json_of_text(&String::from_utf8(template.stdout).unwrap());
    for k in [
        "title",
        "mode",
        "units",
        "vehicles",
        "closing_speed",
        "closing_speed_damage",
        "equivalent_energy",
        "restitution",
        "separation_speed_at_centroid",
        "pairs",
        "warnings",
    ] {
        assert!(d.get(k).is_some(), "missing {k}");
    }
    for k in ["speed", "length", "distance", "energy", "force", "angle", "yaw_rate"] {
        assert!(d["units"][k].is_string(), "units.{k}");
    }
    for k in ["site", "damage"] {
        assert!(d["restitution"].get(k).is_some() && d["separation_speed_at_centroid"].get(k).is_some());
    }
    for v in d["vehicles"].as_array().unwrap() {
        for k in [
            "name",
            "separation_speed",
            "separation_yaw_rate",
            "impact_speed",
            "impact_speed_damage",
            "delta_v",
            "delta_v_damage",
            "delta_v_direction",
            "pdof_clock",
            "force_angle_from_normal",
            "crush_energy",
            "mean_crush",
            "effective_mass_factor",
            "yaw_rate_damage",
            "peak_force",
            "crush_force",
        ] {
            assert!(v.get(k).is_some(), "missing vehicles[].{k}");
        }
    }
    for p in d["pairs"].as_array().unwrap() {
        for k in ["quantity", "site", "damage", "difference"] {
            assert!(p.get(k).is_some());
        }
    }
}

#[test]
fn every_example_runs_in_both_modes_and_compares() {
    let mut n = 0;
    for entry in std::fs::read_dir(examples_dir()).unwrap() {
        let path = entry.unwrap().path();
        if path.extension().and_then(|e| e.to_str()) != Some("toml") {
            continue;
        }
        n += 1;
        for mode in ["revised", "crash3"] {
            let out = crash().arg("run").arg(&path).args(["--mode", mode]).output().unwrap();
            assert!(
                out.status.success(),
                "{}: {}",
                path.display(),
                String::from_utf8_lossy(&out.stderr)
            );
        }
        let out = succeeds(crash().arg("compare").arg(&path));
        assert!(String::from_utf8(out.stdout).unwrap().contains("crash3"));
        let out = crash().arg("compare").arg(&path).arg("--json").output().unwrap();
        let v: Value = serde_json::from_slice(&out.stdout).unwrap();
        assert_eq!(v["revised"]["mode"], "revised");
        assert_eq!(v["crash3"]["mode"], "crash3");
    }
    assert!(n >= 4, "the four examples of the README");
}

#[test]
fn mode_override() {
    let d = run_json("intersection.toml", &["--mode", "crash3"]);
    assert_eq!(d["mode"], "crash3");
    assert_eq!(d["restitution"]["damage"], 0.0);
}

#[test]
fn intersection_recovers_its_design_speeds() {
    // examples/intersection.toml was built from a forward impulse exchange at
    // 25 mph (sedan) and 30 mph (SUV), courses and run-outs rounded to whole
    // degrees and feet: the momentum solution returns them within 0.5 mph,
    // and the PDOFs within 1° of the 65° and −25° of the design.
    let d = run_json("intersection.toml", &[]);
    let v = d["vehicles"].as_array().unwrap();
    assert!((f(&v[0]["impact_speed"]) - 25.0).abs() < 0.5);
    assert!((f(&v[1]["impact_speed"]) - 30.0).abs() < 0.5);
    assert!((f(&v[0]["pdof"]) - 65.0).abs() < 1.0);
    assert!((f(&v[1]["pdof"]) + 25.0).abs() < 1.0);
    // Both branches agree within 3 mph on every delta-V and impact speed.
    for x in v {
        assert!((f(&x["delta_v"]) - f(&x["delta_v_damage"])).abs() < 3.0);
        assert!((f(&x["impact_speed"]) - f(&x["impact_speed_damage"])).abs() < 3.0);
    }
    // The one warning: the separation speed at the crush centroids, 3.9 mph
    // (2.6) against 9.1 mph (4.6d: SMAC's ε' = 0.24 where the design had
    // about 0.1), beyond 2 σ of the model errors (issue 9, finding 3.9).
    let codes: Vec<&Value> = d["warnings"].as_array().unwrap().iter().map(|w| &w["code"]).collect();
    assert_eq!(codes, ["pairs_disagree"], "{}", d["warnings"]);
}

#[test]
fn rear_axial_by_hand() {
    // Pickup front, L = 62 in (w = 12.4), C = 10,12,13,13,12,10, A 302, B 47, G 970:
    //   (10,12) 970 + 151·22 + 7.8333·364 = 7143.33; (12,13) 970 + 151·25 + 7.8333·469 = 8418.83
    //   (13,13) 970 + 151·26 + 7.8333·507 = 8867.50; then 8418.83, 7143.33
    //   Σ 39 991.83 × 12.4 = 495 898.7 in·lb = 41 324.9 ft·lb.
    // Sedan rear, L = 60 (w = 12), C = 14,15,16,16,15,14, A 268, B 28.9, G 1243:
    //   (14,15) 1243 + 134·29 + 4.81667·631 = 8168.32; (15,16) 1243 + 134·31 + 4.81667·721 = 8869.82
    //   (16,16) 1243 + 134·32 + 4.81667·768 = 9230.20; then 8869.82, 8168.32
    //   Σ 43 306.48 × 12 = 519 677.8 in·lb = 43 306.5 ft·lb.
    // C* = 12.0 and 15.2 in; C** = 13.6; ε = 0.358 (1 − 13.6/36.8) = 0.225696.
    // E* = 84 631.4 × 1.225696² = 127 144 ft·lb.
    // M1 = 4600/32.174 = 142.973 slug, M2 = 3100/32.174 = 96.351 slug;
    // ΔV1 = √(2 × 127 144 × 96.351 / (142.973 × 239.324)) = 26.759 ft/s = 18.245 mph;
    // ΔV2 = 18.245 × 4600/3100 = 27.074 mph.
    let d = run_json("rear-axial.toml", &[]);
    let v = d["vehicles"].as_array().unwrap();
    assert_relative_eq!(f(&v[0]["crush_energy"]), 41_324.9, max_relative = 1e-5);
    assert_relative_eq!(f(&v[1]["crush_energy"]), 43_306.5, max_relative = 1e-5);
    assert_relative_eq!(f(&d["restitution"]["damage"]), 0.225_696, max_relative = 1e-5);
    assert_relative_eq!(f(&d["equivalent_energy"]), 127_144.0, max_relative = 1e-4);
    assert_relative_eq!(f(&v[0]["delta_v_damage"]), 18.245, max_relative = 2e-4);
    assert_relative_eq!(f(&v[1]["delta_v_damage"]), 27.074, max_relative = 2e-4);
    // No site data: the site values are null, and a warning says why.
    assert!(v[0]["impact_speed"].is_null() && v[0]["delta_v"].is_null());
    assert!(d["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .any(|w| w["code"] == "no_site_data"));
}

/// The intersection example written in metric, every value converted with
/// the exact definitions (1 in = 0.0254 m, 1 ft = 0.3048 m, 1 lb = 0.45359237 kg).
fn intersection_metric() -> String {
    let lb = 0.453_592_37;
    let inch = 0.0254;
    let ft = 0.3048;
    let inches = |c: &[f64]| {
        let metres: Vec<String> = c.iter().map(|x| (x * inch).to_string()).collect();
        format!("[{}]", metres.join(", "))
    };
    // One [[vehicle]] with its trajectory and damage, US values converted.
    let vehicle = |size: [f64; 7], courses: [i32; 2], spin: [f64; 4], damage: (&str, f64, &[f64], &str)| {
        let [w, a, b, k, l, wd, oh] = size;
        let [spin_angle, spin_distance, final_distance, braking] = spin;
        let (face, width, crush, rest) = damage;
        format!(
            r#"[[vehicle]]
mass = {}
front_axle = {}
rear_axle = {}
yaw_radius = {}
length = {}
width = {}
front_overhang = {}
approach_course = {}
separation_course = {}
[vehicle.trajectory]
spin_angle = {spin_angle}
spin_distance = {}
final_distance = {}
friction = 0.75
braking = {braking}
[vehicle.damage]
face = "{face}"
width = {}
crush = {}
{rest}
"#,
            w * lb,
            a * inch,
            b * inch,
            k * inch,
            l * inch,
            wd * inch,
            oh * inch,
            courses[0],
            courses[1],
            spin_distance * ft,
            final_distance * ft,
            width * inch,
            inches(crush),
        )
    };
    format!(
        "title = \"metric\"\nunits = \"metric\"\n{}{}",
        vehicle(
            [3000.0, 42.0, 62.0, 50.0, 188.0, 70.0, 38.0],
            [0, -49],
            [61.0, 33.0, 4.0, 0.3],
            (
                "right",
                70.0,
                &[4.0, 10.0, 15.0, 16.0, 11.0, 5.0],
                &format!(
                    "offset = {}\npdof = 65\nstiffness = {{ A = \"143 lb/in\", B = \"50 lb/in^2\", G = \"203 lb\" }}",
                    20.0 * inch
                ),
            ),
        ),
        vehicle(
            [4200.0, 50.0, 64.0, 56.0, 192.0, 76.0, 36.0],
            [-90, -69],
            [138.0, 27.0, 6.0, 0.25],
            (
                "front",
                60.0,
                &[9.0, 11.0, 12.0, 12.0, 11.0, 9.0],
                "pdof = -25\nstiffness = { A = \"356 lb/in\", B = \"34 lb/in^2\", G = \"1874 lb\" }",
            ),
        ),
    )
}

#[test]
fn same_case_in_us_and_metric_gives_the_same_results() {
    let us = run_json("intersection.toml", &[]);
    let metric = json_of_text(&intersection_metric());
    assert_eq!(metric["units"]["speed"], "km/h");
    let kmh_per_mph = 1.609_344;
    let j_per_ftlb = 1.355_817_948_331_400_4;
    let m_per_in = 0.0254;
    let n_per_lb = 4.448_221_615_260_5;
    for i in 0..2 {
        let (a, b) = (&us["vehicles"][i], &metric["vehicles"][i]);
        for (k, factor) in [
            ("separation_speed", kmh_per_mph),
            ("impact_speed", kmh_per_mph),
            ("impact_speed_damage", kmh_per_mph),
            ("delta_v", kmh_per_mph),
            ("delta_v_damage", kmh_per_mph),
            ("crush_energy", j_per_ftlb),
            ("mean_crush", m_per_in),
            ("peak_force", n_per_lb),
            ("crush_force", n_per_lb),
            ("separation_yaw_rate", 1.0),
            ("yaw_rate_damage", 1.0),
            ("delta_v_direction", 1.0),
            ("effective_mass_factor", 1.0),
        ] {
            assert_relative_eq!(f(&a[k]) * factor, f(&b[k]), max_relative = 1e-9);
        }
    }
    assert_relative_eq!(
        f(&us["equivalent_energy"]) * j_per_ftlb,
        f(&metric["equivalent_energy"]),
        max_relative = 1e-9
    );
    assert_relative_eq!(
        f(&us["restitution"]["site"]),
        f(&metric["restitution"]["site"]),
        max_relative = 1e-9
    );
}

/// Runs a bad case and returns stderr, asserting exit code 2 and no panic.
fn refused(toml: &str) -> String {
    let out = crash()
        .args(["run", "-"])
        .write_stdin(toml.to_string())
        .output()
        .unwrap();
    let err = String::from_utf8(out.stderr).unwrap();
    assert_eq!(out.status.code(), Some(2), "stderr: {err}");
    assert!(!err.contains("panicked"), "{err}");
    assert!(out.stdout.is_empty(), "nothing computed");
    err
}

fn demo_with(from: &str, to: &str) -> String {
    let text = std::fs::read_to_string(examples_dir().join("intersection.toml")).unwrap();
    assert!(text.contains(from), "fixture lacks {from}");
    text.replacen(from, to, 1)
}

#[test]
fn bad_input_names_the_field_the_value_and_the_rule() {
    let err = refused(&demo_with("weight = 3000", "wieght = 3000"));
    assert!(err.contains("vehicle[1].wieght") && err.contains("weight"), "{err}");
    let err = refused(&demo_with("weight = 3000", "weight = -3000"));
    assert!(err.contains("vehicle[1].weight") && err.contains("-3000"), "{err}");
    // Review finding: a weight of 1e300 passed with absurd results.
    let err = refused(&demo_with("weight = 3000", "weight = 1e300"));
    assert!(err.contains("vehicle[1].weight") && err.contains("physical"), "{err}");
    let err = refused(&demo_with("weight = 3000", "weight = 0"));
    assert!(err.contains("vehicle[1].weight"), "{err}");
    let err = refused(&demo_with("separation_course = -49", "separation_speed = \"30 kg\""));
    assert!(
        err.contains("vehicle[1].separation_speed") && err.contains("30 kg"),
        "{err}"
    );
    let err = refused(&demo_with("friction = 0.75", "friction = nan"));
    assert!(err.contains("vehicle[1].trajectory.friction"), "{err}");
    let err = refused(&demo_with("friction = 0.75", "friction = 0"));
    assert!(err.contains("vehicle[1].trajectory.friction"), "{err}");
    let err = refused(&demo_with("friction = 0.75", "friction = \"high\""));
    assert!(err.contains("vehicle[1].trajectory.friction"), "{err}");
    let err = refused(&demo_with("width = 70                         # in", "width = -70"));
    assert!(err.contains("vehicle[1].damage.width"), "{err}");
    let err = refused(&demo_with("crush = [4, 10, 15, 16, 11, 5]", "crush = [4]"));
    assert!(err.contains("vehicle[1].damage.crush"), "{err}");
    let err = refused(&demo_with(
        "crush = [9, 11, 12, 12, 11, 9]",
        "crush = [9, 11, -12, 12, 11, 9]",
    ));
    assert!(err.contains("vehicle[2].damage.crush[3]"), "{err}");
    let err = refused(&demo_with("approach_course = -90", "approach_course = true"));
    assert!(err.contains("vehicle[2].approach_course"), "{err}");
    // One vehicle instead of two.
    let text = std::fs::read_to_string(examples_dir().join("intersection.toml")).unwrap();
    let one = &text[..text.rfind("[[vehicle]]").unwrap()];
    let err = refused(one);
    assert!(err.contains("vehicle"), "{err}");
    // Not TOML at all.
    refused("this is = = not toml");
}

#[test]
fn missing_file_and_bad_command_line_exit_2() {
    let err = bad_input(crash().args(["run", "no/such/case.toml"]));
    assert!(err.contains("no/such/case.toml"), "{err}");
    let out = crash().args(["run", "x.toml", "--mode", "crash4"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    let out = crash().arg("frobnicate").output().unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn stiffness_lookup_and_errors() {
    let out = succeeds(crash().args(["stiffness", "honda civic 2003"]));
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("2003 HONDA CIVIC") && text.contains("stiffness = {"),
        "{text}"
    );
    let out = crash()
        .args(["stiffness", "honda civic 2003", "--json"])
        .output()
        .unwrap();
    let _: Value = serde_json::from_slice(&out.stdout).expect("JSON");
    let err = bad_input(crash().args(["stiffness", "zzqx flibber"]));
    assert!(err.contains("no vehicle matches"), "{err}");
    let out = crash().args(["stiffness"]).output().unwrap();
    assert_eq!(out.status.code(), Some(2), "a query or --fit is required");
}

#[test]
fn stiffness_fit_returns_known_coefficients() {
    // Three uniform-crush tests of a 1500 kg car, 1.7 m wide, on the line
    // V = 8 km/h + 0.9 (km/h)/cm × C: C = 30, 45, 60 cm → V = 35, 48.5, 62 km/h.
    // A least-squares fit of V on C returns V_o = 8 km/h and the slope exactly.
    let header = "test_no,test_date,test_type,test_reference,vehicle_no,make,model,model_year,body_type,mass_kg,speed_kmh,vehicle_width_mm,damage_width_mm,pdof_deg,c1_mm,c2_mm,c3_mm,c4_mm,c5_mm,c6_mm,vdi,barrier";
    let mut csv = String::from(header);
    for (i, (v, c)) in [(35.0, 300), (48.5, 450), (62.0, 600)].into_iter().enumerate() {
        csv += &format!("\n{},2020-01-01,TEST,R{i},1,ACME,ROADSTER,2020,SEDAN,1500,{v},1700,1700,0,{c},{c},0,0,0,0,12FDEW3,rigid flat", i + 1);
    }
    let dir = std::env::temp_dir().join(format!("crash-fit-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let path = dir.join("tests.csv");
    std::fs::write(&path, csv).unwrap();
    let out = succeeds(crash().args(["stiffness", "--json", "--fit"]).arg(&path));
    let d: Value = serde_json::from_slice(&out.stdout).unwrap();
    // B = (dV/dC)² M/w: 0.9 km/h/cm = 25 /s; M/w = 1500/1.7 = 882.35 kg/m → B = 551 470.6 N/m².
    // (The JSON gives 6 significant digits.)
    let b = d
        .pointer("/stiffness/B/N~1m^2")
        .and_then(Value::as_f64)
        .unwrap_or_else(|| panic!("no B in {d}"));
    assert_relative_eq!(b, 625.0 * 1500.0 / 1.7, max_relative = 2e-6);
    let v0 = d.pointer("/intercept/km~1h").and_then(Value::as_f64).unwrap();
    assert_relative_eq!(v0, 8.0, max_relative = 1e-6);
}

#[test]
fn report_and_plot_write_files() {
    let dir = std::env::temp_dir().join(format!("crash-report-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let html = dir.join("report.html");
    succeeds(
        crash()
            .args(["report"])
            .arg(examples_dir().join("uncertain-intersection.toml"))
            .args(["--both-modes", "--samples", "2000", "-o"])
            .arg(&html),
    );
    let text = std::fs::read_to_string(&html).unwrap();
    assert!(text.contains("<svg") && text.contains("2.1") && text.contains("SHA-256"));
    for bad in ["http://", "https://", "src=\"//", "@import"] {
        assert!(!text.contains(bad), "the report loads nothing from the network ({bad})");
    }
    for (flag, name) in [("--scene", "scene.svg"), ("--momentum", "momentum.svg")] {
        let svg = dir.join(name);
        succeeds(
            crash()
                .arg("plot")
                .arg(examples_dir().join("intersection.toml"))
                .args([flag, "-o"])
                .arg(&svg),
        );
        assert!(std::fs::read_to_string(&svg).unwrap().starts_with("<?xml"));
    }
    let out = crash()
        .arg("plot")
        .arg(examples_dir().join("intersection.toml"))
        .args(["--crush", "3", "-o"])
        .arg(dir.join("x.svg"))
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(2));
}

#[test]
fn batch_keeps_good_rows_and_reports_bad_ones() {
    let dir = std::env::temp_dir().join(format!("crash-batch-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let sample = std::fs::read_to_string(examples_dir().join("batch-damage-only.csv")).unwrap();
    let mut lines: Vec<&str> = sample.lines().collect();
    // A third row with text in a numeric column.
    let bad = lines[1].replacen(",4600,", ",heavy,", 1);
    lines.push(&bad);
    let input = dir.join("in.csv");
    std::fs::write(&input, lines.join("\n")).unwrap();
    let output = dir.join("out.csv");
    let out = succeeds(crash().arg("batch").arg(&input).arg("-o").arg(&output));
    let text = std::fs::read_to_string(&output).unwrap();
    assert_eq!(
        text.lines().count(),
        4,
        "header and every row, the bad one with its error"
    );
    assert!(text.lines().last().unwrap().contains("heavy"));
    stderr_with(&out, &["3 rows read", "1 failed"]);
}

#[test]
fn plot_png_with_the_feature_or_a_clear_refusal() {
    let dir = std::env::temp_dir().join(format!("crash-png-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let png = dir.join("momentum.png");
    let out = crash()
        .arg("plot")
        .arg(examples_dir().join("intersection.toml"))
        .args(["--momentum", "-o"])
        .arg(&png)
        .output()
        .unwrap();
    if cfg!(feature = "png") {
        assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
        let bytes = std::fs::read(&png).unwrap();
        assert!(
            bytes.starts_with(b"\x89PNG") && bytes.len() > 10_000,
            "a real PNG image"
        );
    } else {
        assert_eq!(out.status.code(), Some(2));
        assert!(String::from_utf8_lossy(&out.stderr).contains("png feature"));
    }
}

// ---- Pair agreement (issue 9, finding 3.9) --------------------------------

/// The `pairs_disagree` warnings of a JSON result.
fn disagreements(v: &Value) -> Vec<String> {
    v["warnings"]
        .as_array()
        .unwrap()
        .iter()
        .filter(|w| w["code"] == "pairs_disagree")
        .map(|w| w["message"].as_str().unwrap().to_string())
        .collect()
}

fn template() -> String {
    String::from_utf8(crash().arg("example").output().unwrap().stdout).unwrap()
}

fn text_of(toml: &str) -> String {
    let out = succeeds(crash().args(["run", "-", "--color", "never"]).write_stdin(toml));
    String::from_utf8(out.stdout).unwrap()
}

#[test]
fn issue_9_the_template_warns_on_its_impact_forces() {
    // `crash example`: F = 61,344 lb (2.5) against F_c' = 31,130 lb (3.5) for
    // vehicle 1, beyond 2 σ of the two branches' 20 % model errors
    // (σ = 13,758 lb, docs/output.md); every other pair agrees.
    let v = json_of_text(&template());
    let w = disagreements(&v);
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].starts_with("1 pair disagrees beyond 2 σ")
            && w[0].contains("impact force, vehicle 1: 61344 lb (2.5) against 31130 lb (3.5)")
            && w[0].contains("difference -30214 lb beyond ±27517 lb (2.2 σ)"),
        "{}",
        w[0]
    );
    // The readable report names the inputs that would move it and the next step.
    let text = text_of(&template());
    let section = &text[text
        .find("The inputs that would move the pairs that disagree most")
        .expect("drivers")..];
    assert!(
        section.contains("impact force, vehicle 1 (difference -30214 lb"),
        "{section}"
    );
    assert_eq!(section.matches(" per sd").count(), 3, "{section}");
    assert!(section.contains("typical measurement uncertainty"), "{section}");
    assert!(
        section.contains("crash refine -") || section.contains("crash refine CASE"),
        "{section}"
    );
}

#[test]
fn issue_9_the_demo_warns_on_the_separation_at_the_centroids() {
    // The demo (examples/intersection.toml): U_Δs = 3.9 mph (2.6) against
    // U'_Δs = 9.1 mph (4.6d), 2.1 σ (σ = √(2² + (0.15 × 9.06)²) = 2.42 mph).
    let out = crash().args(["demo", "--json"]).output().unwrap();
    let w = disagreements(&serde_json::from_slice(&out.stdout).unwrap());
    assert_eq!(w.len(), 1, "{w:?}");
    assert!(
        w[0].contains("separation speed at the crush centroids: 3.9 mph (2.6) against 9.1 mph (4.6d)"),
        "{}",
        w[0]
    );
    let out = crash().args(["demo", "--color", "never"]).output().unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(
        text.contains("[pairs_disagree]") && text.contains("crash refine CASE"),
        "{text}"
    );
    // The path of a case file is what the suggestion names.
    let path = examples_dir().join("intersection.toml");
    let out = crash().arg("run").arg(&path).output().unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.contains(&format!("crash refine {}", path.display())), "{text}");
}

#[test]
fn issue_9_pairs_that_agree_do_not_warn() {
    // oblique-front-to-side.toml: every pair within 2 σ (the worst, the yaw
    // rate of vehicle 2, −200.2 against −231.0°/s: σ = √(20.0² + 57.8²) = 61.1°/s).
    let v = run_json("oblique-front-to-side.toml", &[]);
    assert!(disagreements(&v).is_empty(), "{:?}", disagreements(&v));
    let out = crash()
        .arg("run")
        .arg(examples_dir().join("oblique-front-to-side.toml"))
        .output()
        .unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(!text.contains("would move the pairs"), "{text}");
}

#[test]
fn issue_9_a_tolerance_in_the_options_changes_the_verdict() {
    let options = "[options]                     # optional; the defaults are shown\n";
    // A looser damage model error for the force: 30 % of 31,130 lb gives
    // σ = √(12,269² + 9,339²) = 15,419 lb, 2σ = 30,838 > 30,214 lb: agrees.
    let looser = template().replacen(
        options,
        "[options]\nmodel_error = { impact_force = { damage_relative = \"30 %\" } }\n",
        1,
    );
    assert!(disagreements(&json_of_text(&looser)).is_empty());
    // k = 2.5: 2.5 × 13,758 = 34,396 lb > 30,214 lb: agrees.
    let k = template().replacen(options, "[options]\nagreement_sigmas = 2.5\n", 1);
    assert!(disagreements(&json_of_text(&k)).is_empty());
    // A far tighter delta-V model error (0.1 %, ≥ 0.01 mph: σ ≈ 0.033 mph)
    // makes both delta-Vs (23.30 against 23.12, 18.39 against 18.25 mph) disagree too.
    let tighter = template().replacen(
        options,
        "[options]\nmodel_error = { delta_v = { site_relative = 0.001, site_absolute = \"0.01 mph\", \
         damage_relative = \"0.1 %\", damage_absolute = 0.01 } }\n",
        1,
    );
    let w = disagreements(&json_of_text(&tighter));
    assert_eq!(w.len(), 1);
    assert!(
        w[0].starts_with("3 pairs disagree") && w[0].contains("delta-V, vehicle 1"),
        "{}",
        w[0]
    );
}

#[test]
fn issue_9_uncertain_inputs_widen_the_tolerance() {
    // examples/uncertain-intersection.toml holds the demo's nominal values:
    // against the model errors alone its separation speed at the centroids
    // disagrees (2.1 σ, the demo above); with the spread its stated
    // uncertainties give the difference (first order, √Σ (∂d/∂x sd)²) the
    // tolerance widens and the pair agrees (1.8 σ).
    let v = run_json("uncertain-intersection.toml", &[]);
    assert!(disagreements(&v).is_empty(), "{:?}", disagreements(&v));
    // With k = 1.5 it disagrees again, and says the spread was counted;
    // the drivers are the stated inputs.
    let text = std::fs::read_to_string(examples_dir().join("uncertain-intersection.toml")).unwrap();
    let tight = format!("{text}\n[options]\nagreement_sigmas = 1.5\n");
    let w = disagreements(&json_of_text(&tight));
    assert_eq!(w.len(), 1);
    assert!(
        w[0].contains("and the uncertain inputs' spread")
            && w[0].contains("separation speed at the crush centroids: 3.9 mph (2.6) against 9.1 mph (4.6d), difference 5.1 mph beyond ±4.4 mph (1.8 σ)"),
        "{}",
        w[0]
    );
    let report = text_of(&tight);
    assert!(report.contains("one stated sd of each uncertain input"), "{report}");
    assert!(report.contains("vehicle[1].separation_course (sd 3 deg)"), "{report}");
    assert!(report.contains("Run `crash refine CASE`"), "{report}");
}

#[test]
fn a_bare_number_with_a_unit_is_told_to_be_quoted() {
    let text = demo_with("weight = 3000", "weight = 3000 kg");
    let line = text.lines().position(|l| l.starts_with("weight = 3000 kg")).unwrap() + 1;
    let err = refused(&text);
    assert!(err.contains(&format!("line {line}, ")), "{err}");
    assert!(err.contains(r#"weight = "3000 kg""#), "{err}");
}

/// Issue 14: what `crash` prints for a user reading the terminal cold.
mod terminal_messages {
    use super::*;

    /// A fresh directory for one test's files.
    fn scratch(name: &str) -> std::path::PathBuf {
        let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join(name);
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    fn text(args: &[&str]) -> (String, String) {
        let out = crash()
            .args(args)
            .current_dir(examples_dir().join(".."))
            .output()
            .unwrap();
        assert!(
            out.status.success(),
            "{args:?}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        (
            String::from_utf8(out.stdout).unwrap(),
            String::from_utf8(out.stderr).unwrap(),
        )
    }

    #[test]
    fn report_and_plot_say_what_they_wrote_where() {
        let dir = scratch("wrote");
        let html = dir.join("r.html");
        let svg = dir.join("s.svg");
        let (out, err) = text(&["report", "examples/intersection.toml", "-o", html.to_str().unwrap()]);
        assert!(out.is_empty(), "{out}");
        assert_eq!(err.lines().count(), 1, "{err}");
        assert!(
            err.starts_with(&format!(
                "wrote {}: the HTML report of examples/intersection.toml",
                html.display()
            )),
            "{err}"
        );
        let (_, err) = text(&[
            "plot",
            "examples/intersection.toml",
            "--crush",
            "2",
            "-o",
            svg.to_str().unwrap(),
        ]);
        assert_eq!(
            err.trim_end(),
            format!(
                "wrote {}: the crush profile of vehicle 2 of examples/intersection.toml",
                svg.display()
            )
        );
        assert!(svg.exists() && html.exists());
    }

    /// `-o` naming a pipe or a device (`-o /dev/null`, a FIFO) writes into
    /// it: the output is not a temporary file renamed over it, which would
    /// replace the device itself (as root, /dev/null became a plain file).
    #[cfg(unix)]
    #[test]
    fn an_output_that_is_a_pipe_is_written_into_not_replaced() {
        use std::os::unix::fs::FileTypeExt;
        let dir = scratch("fifo");
        for (args, starts) in [
            (&["report", "examples/intersection.toml"][..], "<!DOCTYPE html>"),
            (&["batch", "examples/batch-damage-only.csv"][..], "case_id,"),
        ] {
            let fifo = dir.join("out");
            let _ = std::fs::remove_file(&fifo);
            let made = std::process::Command::new("mkfifo").arg(&fifo).status().unwrap();
            assert!(made.success(), "mkfifo {}", fifo.display());
            let reader = {
                let fifo = fifo.clone();
                std::thread::spawn(move || std::fs::read(fifo).unwrap())
            };
            let mut all: Vec<&str> = args.to_vec();
            all.extend(["-o", fifo.to_str().unwrap()]);
            text(&all);
            // Before the join: a replaced FIFO leaves its reader waiting.
            let kind = std::fs::symlink_metadata(&fifo).unwrap().file_type();
            assert!(kind.is_fifo(), "{args:?}: the FIFO was replaced by {kind:?}");
            let got = String::from_utf8(reader.join().unwrap()).unwrap();
            assert!(got.starts_with(starts), "{args:?}: {:?}", &got[..got.len().min(80)]);
        }
    }

    #[test]
    fn the_pdof_clock_reads_as_a_clock() {
        let (out, _) = text(&["demo"]);
        assert!(
            out.contains("65° (2:10 o'clock)") && out.contains("-25° (11:10 o'clock)"),
            "{out}"
        );
        assert!(!out.contains("65° (2.2)"), "{out}");
        // The JSON keeps the decimal hour (CONTRACT.md).
        let (json, _) = text(&["demo", "--json"]);
        let _: Value = serde_json::from_str(&json).unwrap();
        assert!(json.contains("\"pdof_clock\": 2.16"), "{json}");
    }

    #[test]
    fn analysis_tables_have_headers_and_units() {
        let (mc, _) = text(&["mc", "examples/uncertain-intersection.toml", "--samples", "200"]);
        assert!(mc.contains("pct ±") && mc.contains("valued"), "{mc}");
        assert!(
            mc.contains("pct ±: the largest sampling error") && mc.contains("valued: the share of the samples"),
            "{mc}"
        );
        assert!(!mc.contains("± (pct)"), "{mc}");
        let (sens, _) = text(&["sensitivity", "examples/uncertain-intersection.toml"]);
        assert!(sens.contains("share      mph per sd"), "{sens}");
        assert!(sens.contains("unit of ∂y/∂x  input"), "{sens}");
        let (refine, _) = text(&["refine", "examples/uncertain-intersection.toml"]);
        assert!(
            refine.contains("moved (sd)") && refine.contains("Pairs                                            unit"),
            "{refine}"
        );
        assert!(!refine.contains(" sd deg") && !refine.contains(" sd lb"), "{refine}");
    }

    #[test]
    fn accuracy_is_plain_text_unless_markdown_is_asked() {
        let (plain, _) = text(&["accuracy"]);
        assert!(
            !plain.contains("###") && !plain.contains("|---") && !plain.contains('`'),
            "{plain}"
        );
        assert!(!plain.contains("crash-stiffness `records`"), "{plain}");
        assert!(plain.starts_with("Data\n----\n"), "{plain}");
        let (md, _) = text(&["accuracy", "--markdown"]);
        assert!(md.starts_with("### Data"), "{md}");
    }

    #[test]
    fn stiffness_fit_honours_the_intercept() {
        let (free, _) = text(&["stiffness", "--fit", "examples/stiffness-tests.csv"]);
        let (held, _) = text(&["stiffness", "--fit", "examples/stiffness-tests.csv", "--intercept", "5"]);
        assert_ne!(free, held);
        assert!(free.contains("V_o free") && free.contains("V_o 9.19 mph"), "{free}");
        assert!(
            free.contains("The same tests read three ways") && free.contains("Why B differs"),
            "{free}"
        );
        assert!(
            held.contains("V_o held at 5 mph (--intercept)") && held.contains("V_o 5.00 mph"),
            "{held}"
        );
        let (json, _) = text(&[
            "stiffness",
            "--fit",
            "examples/stiffness-tests.csv",
            "--intercept",
            "7",
            "--json",
        ]);
        let v: Value = serde_json::from_str(&json).unwrap();
        assert_relative_eq!(f(&v["intercept_held"]["mph"]), 7.0, epsilon = 1e-9);
        assert_relative_eq!(f(&v["intercept"]["mph"]), 7.0, epsilon = 1e-3);
        let err = bad_input(
            crash()
                .args([
                    "stiffness",
                    "--fit",
                    "examples/stiffness-tests.csv",
                    "--intercept",
                    "-1",
                ])
                .current_dir(examples_dir().join("..")),
        );
        assert!(err.contains("--intercept -1"), "{err}");
    }

    #[test]
    fn a_damage_only_batch_has_no_noise_and_no_expected_warning() {
        let out = scratch("batch-noise").join("out.csv");
        text(&["batch", "examples/batch-damage-only.csv", "-o", out.to_str().unwrap()]);
        let csv = std::fs::read_to_string(&out).unwrap();
        assert!(!csv.contains("no_site_data"), "{csv}");
        for field in csv.lines().skip(1).flat_map(|l| l.split(',')) {
            if let Ok(x) = field.parse::<f64>() {
                assert!(x == 0.0 || x.abs() >= 1e-8, "noise {field} in {csv}");
            }
        }
    }
}
