//! The template of `crash example` parses, and so does every alternative
//! it documents in a commented-out `# key = value` line.

mod common;

use approx::assert_relative_eq;
use common::{assert_same_case, ok};
use crash_case::TEMPLATE;
use crash_core::case::{Face, Options};
use crash_core::units::{DEGREE, FOOT, INCH, POUND_MASS};

#[test]
fn template_parses_to_the_intersection_case() {
    let c = ok(TEMPLATE);
    let [v1, v2] = &c.vehicles;
    assert_eq!((v1.name.as_str(), v2.name.as_str()), ("Sedan", "SUV"));
    assert_relative_eq!(v1.body.mass, 3000.0 * POUND_MASS, max_relative = 1e-12);
    assert_relative_eq!(v2.body.mass, 3800.0 * POUND_MASS, max_relative = 1e-12);
    assert_relative_eq!(v1.approach_course, 0.0);
    assert_relative_eq!(v2.approach_course, -90.0 * DEGREE, max_relative = 1e-12);
    assert_relative_eq!(v2.body.yaw_radius, 56.0 * INCH, max_relative = 1e-12);
    // Both vehicles spin during the run-out and carry damage.
    for v in [v1, v2] {
        let t = v.trajectory.as_ref().expect("trajectory");
        assert!(t.spin_angle.abs() > 0.0 && t.spin_distance > 0.0);
        let d = v.damage.as_ref().expect("damage");
        assert_eq!(d.crush().len(), 6);
        assert!(d.pdof.is_some());
    }
    assert_relative_eq!(
        v2.trajectory.as_ref().unwrap().spin_distance,
        21.0 * FOOT,
        max_relative = 1e-12
    );
    assert_eq!(v1.damage.as_ref().unwrap().face, Face::Right);
    assert_eq!(v2.damage.as_ref().unwrap().face, Face::Front);
    // [options] are all commented out: the defaults.
    assert_eq!(c.options, Options::default());
}

#[test]
fn template_dimensions_are_plausible() {
    // DOMAIN.md ranges: k ≈ 0.9–1.3 √(ab); weights 1,500–7,000 lb; crush 0–30 in;
    // front A 150–600 lb/in, B 30–300 lb/in².
    let c = ok(TEMPLATE);
    for v in &c.vehicles {
        let ratio = v.body.yaw_radius / (v.body.front_axle * v.body.rear_axle).sqrt();
        assert!((0.9..=1.3).contains(&ratio), "{ratio}");
        let lb = v.body.mass / POUND_MASS;
        assert!((1500.0..=7000.0).contains(&lb));
        let d = v.damage.as_ref().unwrap();
        assert!(d.crush().iter().all(|c| *c <= 30.0 * INCH));
    }
    let front = c.vehicles[1].damage.as_ref().unwrap().stiffness;
    let a = crash_core::stiffness::us::a(1.0);
    let b = crash_core::stiffness::us::b(1.0);
    assert!((150.0..=600.0).contains(&(front.A / a)), "{}", front.A / a);
    assert!((30.0..=300.0).contains(&(front.B / b)), "{}", front.B / b);
}

/// Keys that replace one another: uncommenting one comments out the other.
const EXCLUSIVE: &[(&str, &str)] = &[("mass", "weight"), ("yaw_inertia", "yaw_radius")];

/// `key` of a `key = value` line, if the line is one.
fn key_of(line: &str) -> Option<&str> {
    let (key, _) = line.split_once(" = ")?;
    let ok = !key.is_empty() && key.chars().all(|c| c.is_ascii_alphanumeric() || c == '_');
    ok.then_some(key)
}

/// Every variant of the template with one commented `# key = value` line
/// made active, the line it replaces (same key or an exclusive one, in the
/// same table) commented out. Returns (description, text).
fn variants() -> Vec<(String, String)> {
    let lines: Vec<&str> = TEMPLATE.lines().collect();
    // Which table each line is in: the index of its last header line.
    let mut table = Vec::with_capacity(lines.len());
    let mut current = 0;
    for (i, line) in lines.iter().enumerate() {
        if line.starts_with('[') {
            current = i;
        }
        table.push(current);
    }
    let mut out = Vec::new();
    for (i, line) in lines.iter().enumerate() {
        let Some(body) = line.strip_prefix("# ") else {
            continue;
        };
        let Some(key) = key_of(body) else { continue };
        let rivals: Vec<&str> = std::iter::once(key)
            .chain(EXCLUSIVE.iter().filter(|(a, _)| *a == key).map(|(_, b)| *b))
            .chain(EXCLUSIVE.iter().filter(|(_, b)| *b == key).map(|(a, _)| *a))
            .collect();
        let text: Vec<String> = lines
            .iter()
            .enumerate()
            .map(|(j, l)| {
                if j == i {
                    body.to_string()
                } else if table[j] == table[i] && key_of(l).is_some_and(|k| rivals.contains(&k)) {
                    format!("# {l}")
                } else {
                    l.to_string()
                }
            })
            .collect();
        out.push((format!("line {}: {body}", i + 1), text.join("\n")));
    }
    out
}

#[test]
fn every_documented_alternative_parses() {
    let variants = variants();
    // mass, yaw_inertia, separation_speed ×2, separation_yaw_rate, segments,
    // three stiffness forms and the eleven options.
    assert!(variants.len() >= 20, "found only {} alternatives", variants.len());
    for (what, text) in &variants {
        if let Err(e) = crash_case::parse_case(text, crash_case::Format::Toml) {
            panic!("{what}\n{e}");
        }
    }
}

#[test]
fn equivalent_alternatives_give_the_same_case() {
    // The commented alternatives that restate the active values or the
    // defaults, with the precision they are written to. The others
    // (separation_*, segments, restitution) add a different value.
    let equivalent: &[(&str, f64)] = &[
        ("mass = \"1361 kg\"", 2e-4),                          // 3000 lb = 1360.78 kg
        ("yaw_inertia = 1555", 1e-4),                          // M k² = 1554.7 lb·ft·s²
        ("stiffness = { A = 90, B = 40, G = 101.25 }", 1e-12), // G = 90²/80
        ("stiffness = { intercept = 7.7,", 1e-12),             // the same line
        ("stiffness = { A = \"381 lb/in\"", 1e-3),             // 380.7, 59.33, 1221.4
    ];
    let base = ok(TEMPLATE);
    let mut compared = 0;
    for (what, text) in variants() {
        let in_options = what.contains("rebound_limit")
            || what.contains("common_velocity_limit")
            || what.contains("vehicle_friction")
            || what.contains("rho_cap")
            || what.contains("oblique")
            || what.contains("rebound_factor")
            || what.contains("lever_arm")
            || what.contains("_tolerance");
        let tolerance = if in_options {
            Some(1e-12) // the defaults, as documented
        } else {
            equivalent
                .iter()
                .find(|(line, _)| what.contains(line))
                .map(|(_, tol)| *tol)
        };
        if let Some(tolerance) = tolerance {
            assert_same_case(&base, &ok(&text), tolerance);
            compared += 1;
        }
    }
    assert_eq!(compared, 15);
}
