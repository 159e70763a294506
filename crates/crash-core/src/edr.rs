//! Event data recorders (the airbag control module) as evidence beside the
//! site data and the damage data (issue 12): the accuracy the US
//! regulation requires of the recorded elements, and the equations that
//! bring a recording to the reconstruction's quantities.
//!
//! Not yet read from case files nor paired with the branches: this module
//! holds the pure parts (the figures of 49 CFR Part 563 and the three
//! conversions), each tested against hand calculations.
//!
//! Axes are the recorders' own (SAE J211/J670, as Part 563 reports them):
//! x forward, y to the right; a frontal impact gives a negative
//! longitudinal delta-V, an impact on the right side a negative lateral one.

use crate::units::KMH;

/// The accuracy a recorded element must have: its reported value lies
/// within ±(relative |x| + absolute) of the true one, reported in steps of
/// `resolution`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Accuracy {
    /// Relative part of the bound (a fraction: 0.10 for ±10 %).
    pub relative: f64,
    /// Absolute part of the bound (SI).
    pub absolute: f64,
    /// The reporting step (SI).
    pub resolution: f64,
}

/// "Speed, vehicle indicated": ±1 km/h, reported in 1 km/h, over 0–200 km/h.
///
/// Reference: 49 CFR § 563.8, Table III (Reported data element format), as
/// amended in 2012 (77 FR 47552).
pub const SPEED_INDICATED: Accuracy = Accuracy {
    relative: 0.0,
    absolute: KMH,
    resolution: KMH,
};

/// "Longitudinal delta-V", "Lateral delta-V" and their maxima: ±10 %,
/// reported in 1 km/h, over −100 to +100 km/h.
///
/// Reference: 49 CFR § 563.8, Table III.
pub const DELTA_V: Accuracy = Accuracy {
    relative: 0.10,
    absolute: 0.0,
    resolution: KMH,
};

/// The least range of a recorded delta-V, ±100 km/h (m/s): beyond it the
/// accuracy is not required (Table III, note 1), and a recording at the end
/// of its range may be clipped. Reference: 49 CFR § 563.8, Table III.
pub const DELTA_V_RANGE: f64 = 100.0 * KMH;

/// The least range of the recorded speed, 0–200 km/h (m/s).
/// Reference: 49 CFR § 563.8, Table III.
pub const SPEED_RANGE: f64 = 200.0 * KMH;

/// The delta-V recording interval: 0–250 ms, or 0 to the end of the event
/// plus 30 ms, whichever is shorter (s). Reference: 49 CFR § 563.7, Table I.
pub const DELTA_V_WINDOW: f64 = 0.250;

/// How far before impact the pre-crash speed is recorded: −5.0 to 0 s at
/// two samples a second (s). Reference: 49 CFR § 563.7, Table I.
pub const PRE_CRASH_INTERVAL: f64 = 5.0;

impl Accuracy {
    /// The standard uncertainty of a value reported with this accuracy.
    ///
    /// Formula: u = √(b² / 3 + r² / 12), b = relative |x| + absolute the
    /// stated bound and r the resolution: a bound with nothing said of the
    /// distribution within it is read as a rectangular spread (sd b/√3),
    /// and rounding to the reporting step adds its own (sd r/√12).
    /// Units: SI in, SI out.
    /// Reference: JCGM 100:2008 (GUM) §§ 4.3.7 and F.2.2.1, on the figures of
    /// 49 CFR § 563.8.
    ///
    /// # Examples
    ///
    /// A recorded delta-V of 30 km/h: b = 3 km/h, r = 1 km/h, so
    /// u = √(9/3 + 1/12) = √3.0833 = 1.7559 km/h.
    ///
    /// ```
    /// use crash_core::edr::DELTA_V;
    /// use crash_core::units::KMH;
    ///
    /// let u = DELTA_V.standard_uncertainty(30.0 * KMH) / KMH;
    /// assert!((u - 1.755_942).abs() < 1e-6);
    /// ```
    pub fn standard_uncertainty(&self, value: f64) -> f64 {
        let bound = self.relative * value.abs() + self.absolute;
        (bound * bound / 3.0 + self.resolution * self.resolution / 12.0).sqrt()
    }
}

/// The speed at impact from a pre-crash speed recorded some time before it.
///
/// Formula: U_o = max(0, v − a t), a constant deceleration a over the time t
/// between the recorded sample and impact (a = f g for a drag factor f;
/// 0 when the vehicle was not braking).
/// Units: v in m/s, t in s, a in m/s²; returns m/s.
/// Reference: uniform deceleration (the same kinematics as the paper's 1.1,
/// written in time rather than distance).
///
/// # Examples
///
/// 72 km/h (20 m/s) recorded 1.0 s before impact, braking at 0.4 g
/// (3.9227 m/s²): 20 − 3.9227 = 16.0773 m/s (57.88 km/h).
///
/// ```
/// use crash_core::edr::impact_speed_from_recorded;
/// use crash_core::units::G;
///
/// let u = impact_speed_from_recorded(20.0, 1.0, 0.4 * G);
/// assert!((u - 16.077_34).abs() < 1e-5);
/// // A vehicle that would have stopped before impact has no speed left.
/// assert!(impact_speed_from_recorded(5.0, 2.0, 0.8 * G).abs() < 1e-300);
/// ```
pub fn impact_speed_from_recorded(speed: f64, seconds_before_impact: f64, deceleration: f64) -> f64 {
    (speed - deceleration * seconds_before_impact).max(0.0)
}

/// A vehicle's speed change resolved along its own axes, as its recorder
/// reports it.
///
/// Formula: the force comes from the PDOF (clockwise from straight ahead),
/// so the velocity change points to PDOF + 180°:
/// ΔV_x = −U_Δ cos PDOF (forward positive), ΔV_y = −U_Δ sin PDOF (to the
/// right positive).
/// Units: U_Δ in m/s, PDOF in rad; returns (longitudinal, lateral) in m/s.
/// Reference: SAE J211/J670 vehicle axes, in which 49 CFR § 563.8 reports
/// delta-V; the PDOF as the paper's 2.3 and 4.6 give it.
///
/// # Examples
///
/// 30 km/h from 30° right of ahead (one o'clock): by hand
/// ΔV_x = −30 cos 30° = −25.98 km/h, ΔV_y = −30 sin 30° = −15 km/h.
///
/// ```
/// use crash_core::edr::body_components;
/// use crash_core::units::DEGREE;
///
/// let (x, y) = body_components(30.0, 30.0 * DEGREE);
/// assert!((x + 25.980_762).abs() < 1e-6 && (y + 15.0).abs() < 1e-12);
/// ```
pub fn body_components(delta_v: f64, pdof: f64) -> (f64, f64) {
    let (s, c) = pdof.sin_cos();
    (-delta_v * c, -delta_v * s)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::units::{DEGREE, G, MPH};
    use approx::assert_relative_eq;

    #[test]
    fn the_regulations_figures() {
        // Table III of § 563.8 in km/h, and Table I's intervals.
        assert_relative_eq!(SPEED_INDICATED.absolute / KMH, 1.0);
        assert_relative_eq!(SPEED_INDICATED.resolution / KMH, 1.0);
        assert_relative_eq!(SPEED_INDICATED.relative, 0.0);
        assert_relative_eq!(DELTA_V.relative, 0.10);
        assert_relative_eq!(DELTA_V.resolution / KMH, 1.0);
        assert_relative_eq!(DELTA_V_RANGE / KMH, 100.0);
        assert_relative_eq!(SPEED_RANGE / KMH, 200.0);
        assert_relative_eq!(DELTA_V_WINDOW, 0.25);
        assert_relative_eq!(PRE_CRASH_INTERVAL, 5.0);
    }

    #[test]
    fn speed_uncertainty_by_hand() {
        // 50 mph read with ±1 km/h, 1 km/h steps: √(1/3 + 1/12) = √(5/12)
        // = 0.645 50 km/h, whatever the speed.
        for v in [0.0, 50.0 * MPH, 120.0 * KMH] {
            assert_relative_eq!(
                SPEED_INDICATED.standard_uncertainty(v) / KMH,
                (5.0f64 / 12.0).sqrt(),
                max_relative = 1e-12
            );
        }
    }

    #[test]
    fn delta_v_uncertainty_grows_with_the_reading_and_keeps_its_sign_free() {
        // −40 km/h: b = 4, √(16/3 + 1/12) = √5.4167 = 2.3274 km/h.
        let u = DELTA_V.standard_uncertainty(-40.0 * KMH) / KMH;
        assert_relative_eq!(u, (16.0f64 / 3.0 + 1.0 / 12.0).sqrt(), max_relative = 1e-12);
        assert_relative_eq!(u, 2.327_373, max_relative = 1e-6);
        // At zero only the rounding is left: 1/√12 = 0.288 68 km/h.
        assert_relative_eq!(DELTA_V.standard_uncertainty(0.0) / KMH, 0.288_675, max_relative = 1e-5);
    }

    #[test]
    fn impact_speed_by_uniform_deceleration() {
        // 45 mph = 20.1168 m/s, 0.5 s of braking at 0.7 g = 3.432 33 m/s less:
        // 16.684 47 m/s.
        assert_relative_eq!(
            impact_speed_from_recorded(45.0 * MPH, 0.5, 0.7 * G),
            20.1168 - 0.5 * 0.7 * 9.806_65,
            max_relative = 1e-12
        );
        // Not braking: the recorded speed is the impact speed.
        assert_relative_eq!(impact_speed_from_recorded(13.0, 1.5, 0.0), 13.0);
    }

    #[test]
    fn body_components_by_the_clock() {
        // 12 o'clock: all longitudinal, negative; 3 o'clock: all lateral,
        // negative (pushed to the left); 6 o'clock (rear): positive forward.
        let close = |(x, y): (f64, f64), (a, b): (f64, f64)| {
            assert!(
                (x - a).abs() < 1e-12 && (y - b).abs() < 1e-12,
                "({x}, {y}) vs ({a}, {b})"
            );
        };
        close(body_components(10.0, 0.0), (-10.0, 0.0));
        close(body_components(10.0, 90.0 * DEGREE), (0.0, -10.0));
        close(body_components(10.0, 180.0 * DEGREE), (10.0, 0.0));
        close(body_components(10.0, -90.0 * DEGREE), (0.0, 10.0));
        // The magnitude is kept at any PDOF.
        for deg in [-170.0, -45.0, 13.0, 100.0] {
            let (x, y) = body_components(7.5, deg * DEGREE);
            assert_relative_eq!(x.hypot(y), 7.5, max_relative = 1e-12);
        }
    }
}
