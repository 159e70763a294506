//! Corner damage, missing crush and the crush depth rule in case files.

mod common;
use common::{error_at, ok};
use crash_core::case::Face;
use crash_core::units::INCH;

const BASE: &str = include_str!("../../../examples/intersection.toml");

/// The intersection example with the SUV's damage table replaced.
fn with_suv_damage(damage: &str) -> String {
    let start = BASE.rfind("[vehicle.damage]").expect("SUV damage");
    format!("{}{damage}", &BASE[..start])
}

/// The one error at `path` of the example with the SUV's damage `damage`.
fn damage_error(damage: &str, path: &str) -> crash_case::FieldError {
    error_at(&with_suv_damage(damage), path)
}

/// The SUV's front damage with a corner part on the right side.
const CORNER: &str = r#"[vehicle.damage]
face = "front"
width = 30
crush = [0, 6, 12]
offset = 23
pdof = 45
stiffness = { A = 356, B = 34, G = 1874 }

[vehicle.damage.corner]
face = "right"
width = 20
crush = [12, 5, 0]
stiffness = { A = 143, B = 50, G = 203 }
"#;

#[test]
fn corner_part_is_read_with_its_own_face_and_coefficients() {
    let case = ok(&with_suv_damage(CORNER));
    let d = case.vehicles[1].damage.as_ref().unwrap();
    let c = d.corner.as_ref().expect("corner part");
    assert_eq!(c.face, Face::Right);
    assert_eq!(c.crush().len(), 3);
    // Default offset: the part ends at the front-right corner. The SUV is
    // 192 in long: + forward (192 − 20)/2 = 86 in from the middle of the side.
    assert!((c.offset / INCH - 86.0).abs() < 1e-9, "{}", c.offset / INCH);
}

#[test]
fn corner_on_a_face_that_does_not_adjoin_is_refused() {
    // The corner part of CORNER on the rear instead of the right.
    let rear = CORNER.replace(
        "[vehicle.damage.corner]\nface = \"right\"",
        "[vehicle.damage.corner]\nface = \"rear\"",
    );
    let e = damage_error(&rear, "vehicle[2].damage.corner.face");
    assert!(e.rule.contains("\"left\" or \"right\""), "{e}");
}

#[test]
fn damage_without_crush_is_accepted_for_reconstruction() {
    let case = ok(&with_suv_damage(
        r#"[vehicle.damage]
face = "front"
stiffness = { A = 356, B = 34, G = 1874 }
"#,
    ));
    let d = case.vehicles[1].damage.as_ref().unwrap();
    assert!(d.crush().is_empty() && d.segment_widths().is_empty());
    let r = crash_core::reconstruct::reconstruct(&case);
    assert!(
        r.warnings.iter().any(|w| w.code == "contour_reconstructed"),
        "{:?}",
        r.warnings
    );
    assert!(r.damage.vehicles[1].delta_v.is_some());
}

#[test]
fn segments_without_crush_are_refused() {
    let e = damage_error(
        r#"[vehicle.damage]
face = "front"
segments = [10, 10]
stiffness = { A = 356, B = 34 }
"#,
        "vehicle[2].damage.segments",
    );
    assert!(e.rule.contains("crush"), "{e}");
}

#[test]
fn crush_deeper_than_the_vehicle_is_refused() {
    // Review finding: 3 m of crush on a 4.9 m vehicle was accepted.
    let e = damage_error(
        r#"[vehicle.damage]
face = "front"
width = 60
crush = [9, 11, 200, 12]
stiffness = { A = 356, B = 34 }
"#,
        "vehicle[2].damage.crush[3]",
    );
    assert!(e.rule.contains("length"), "{e}");
}
