//! Builders shared by the whole-case tests (findings, special impacts).

use crash_core::case::*;
use crash_core::stiffness::us;
use crash_core::units::{DEGREE, INCH, POUND_MASS};

/// A 180 × 70 in car of `weight_lb` on `course_deg`, nothing else known.
pub fn vehicle(weight_lb: f64, course_deg: f64) -> Vehicle {
    let body = Body {
        mass: weight_lb * POUND_MASS,
        front_axle: 42.0 * INCH,
        rear_axle: 60.0 * INCH,
        yaw_radius: 50.0 * INCH,
        length: 180.0 * INCH,
        width: 70.0 * INCH,
        front_overhang: 38.0 * INCH,
    };
    Vehicle::new("", body, course_deg * DEGREE)
}

/// Two vehicles in revised mode with the paper's options.
pub fn case(v1: Vehicle, v2: Vehicle) -> Case {
    Case::new([v1, v2], Mode::Revised)
}

/// A front's coefficients: A 302 lb/in, B 47 lb/in², G 970 lb.
pub fn steel() -> Stiffness {
    Stiffness {
        A: us::a(302.0),
        B: us::b(47.0),
        G: us::g(970.0),
    }
}

/// A 4000 lb car (heading 0) into a stopped 3000 lb car (heading 0):
/// separation speeds 15 and 20 mph, separation courses as given (deg),
/// the momentum of a 30 mph in-line impact (ΔV1 = 20 × 3000/4000 = 15 mph).
pub fn into_stopped_car(course1_deg: f64, course2_deg: f64) -> (Vehicle, Vehicle) {
    use crash_core::units::{DEGREE, MPH};
    let mut v1 = vehicle(4000.0, 0.0);
    let mut v2 = vehicle(3000.0, 0.0);
    v2.stopped = true;
    v1.separation_speed = Some(15.0 * MPH);
    v2.separation_speed = Some(20.0 * MPH);
    v1.separation_course = Some(course1_deg * DEGREE);
    v2.separation_course = Some(course2_deg * DEGREE);
    (v1, v2)
}
