//! CRASH3's size classes as barrier lines (the paper's Table 1), the
//! rotation about the 30 mph case, and the paper's adjusted rear values.

use crash_core::case::{Face, Stiffness};
use crash_core::stiffness::{from_barrier_line, rotate_about_30_mph, ROTATION_SPEED};
use crash_core::units::{INCH, MPH, POUND_FORCE};

use crate::Error;

/// Which row of Table 1: the side row serves both the left and right faces.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum ClassFace {
    Front,
    Side,
    Rear,
}

impl ClassFace {
    /// The Table 1 row of a damaged face.
    pub fn of(face: Face) -> ClassFace {
        match face {
            Face::Front => ClassFace::Front,
            Face::Rear => ClassFace::Rear,
            Face::Left | Face::Right => ClassFace::Side,
        }
    }

    /// "front", "side", "rear".
    pub fn name(self) -> &'static str {
        match self {
            ClassFace::Front => "front",
            ClassFace::Side => "side",
            ClassFace::Rear => "rear",
        }
    }
}

/// A barrier test line V = V_o + C·(dV/dC).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct BarrierLine {
    /// V_o, the speed with no residual crush (m/s).
    pub intercept: f64,
    /// dV/dC, the slope (1/s, i.e. (m/s)/m).
    pub slope: f64,
}

impl BarrierLine {
    /// A line from the customary units of the paper's tables.
    pub fn from_mph(intercept_mph: f64, slope_mph_per_in: f64) -> BarrierLine {
        BarrierLine {
            intercept: intercept_mph * MPH,
            slope: slope_mph_per_in * MPH / INCH,
        }
    }

    /// A, B, G of the line for a vehicle of mass M and involved test width w_T.
    ///
    /// Formula: G = 0.5 V_o² M / w_T, A = V_o (dV/dC) M / w_T, B = (dV/dC)² M / w_T.
    /// Units: M in kg, w_T in m; returns N/m, N/m², N.
    /// Reference: Fonda, CRASH Revisited, eq. 3.1b–d.
    pub fn stiffness(self, mass: f64, test_width: f64) -> Stiffness {
        from_barrier_line(self.intercept, self.slope, mass, test_width)
    }

    /// The zero-force crush A/B = V_o / (dV/dC) (m): independent of M/w_T.
    ///
    /// Formula: A/B = V_o / (dV/dC).
    /// Units: returns m.
    /// Reference: Fonda, CRASH Revisited, text after eq. 3.2b.
    pub fn zero_force_crush(self) -> f64 {
        self.intercept / self.slope
    }
}

/// One class of Table 1 as printed: (V_o mph, dV/dC mph/in) per face.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Table1Class {
    /// CRASH3 size class, 1–5.
    pub class: u8,
    /// Front: velocity intercept (mph), slope (mph/in).
    pub front: (f64, f64),
    /// Sides (left and right).
    pub side: (f64, f64),
    /// Rear.
    pub rear: (f64, f64),
}

/// The paper's Table 1, "CRASH3 data expressed as barrier impact data",
/// exactly as printed (class 1 is marked * there: its weight was corrected
/// to W = 2173 + 296 = 2469 lb).
pub const TABLE_1: [Table1Class; 5] = [
    table_1_row(1, (7.7, 1.20), (2.2, 1.06), (10.4, 1.08)),
    table_1_row(2, (6.5, 1.09), (2.8, 1.35), (10.1, 1.06)),
    table_1_row(3, (6.8, 1.19), (3.7, 1.21), (9.9, 1.06)),
    table_1_row(4, (9.2, 0.87), (3.0, 1.07), (15.0, 0.54)),
    table_1_row(5, (7.6, 0.87), (3.7, 0.98), (5.1, 1.20)),
];

/// A row of Table 1: the class, then (V_o mph, dV/dC mph/in) of its front,
/// sides and rear.
const fn table_1_row(class: u8, front: (f64, f64), side: (f64, f64), rear: (f64, f64)) -> Table1Class {
    Table1Class {
        class,
        front,
        side,
        rear,
    }
}

/// The Table 1 line of a class and face.
///
/// Units: returns the line in m/s and 1/s.
/// Reference: Fonda, CRASH Revisited, Table 1.
pub fn class_line(class: u8, face: ClassFace) -> Result<BarrierLine, Error> {
    let row = TABLE_1
        .iter()
        .find(|r| r.class == class)
        .ok_or_else(|| Error::UnknownClass {
            class: class.to_string(),
        })?;
    let (v0, slope) = match face {
        ClassFace::Front => row.front,
        ClassFace::Side => row.side,
        ClassFace::Rear => row.rear,
    };
    Ok(BarrierLine::from_mph(v0, slope))
}

/// A, B, G of a CRASH3 class line for a given vehicle.
///
/// Formula: eq. 3.1 over Table 1's V_o and dV/dC with this vehicle's M/w_T
/// ("for given M/w, V_o solely determines G"). CRASH3's own tabulated
/// A, B, G correspond to the class's M/w (W/w ≈ 55 lb/in).
/// Units: M in kg, w_T in m; returns N/m, N/m², N.
/// Reference: Fonda, CRASH Revisited, Table 1 and eq. 3.1b–d.
pub fn class_stiffness(class: u8, face: ClassFace, mass: f64, test_width: f64) -> Result<Stiffness, Error> {
    Ok(class_line(class, face)?.stiffness(mass, test_width))
}

/// The default involved width w_T of the barrier test behind a face's
/// coefficients: the vehicle's overall width, for every face. For the
/// front and rear it is the full-width barrier; for a side it is the face
/// of the striking barrier, about a vehicle width — the normalisation that
/// reproduces CRASH3's side coefficients from Table 1 (W/w ≈ 55 lb/in at
/// the class weights; EQUATIONS.md 3.1). Taking the vehicle's length for a
/// side would make its coefficients about a third of CRASH3's.
pub fn default_test_width(_face: Face, vehicle_width: f64, _vehicle_length: f64) -> f64 {
    vehicle_width
}

/// Check a new intercept for the rotation: 0 ≤ V_o' < 30 mph.
fn check_rotation_intercept(new_intercept: f64) -> Result<(), Error> {
    crate::error::check_below_30_mph(
        new_intercept,
        "must be ≥ 0 and below the 30 mph speed the line is rotated about",
    )
}

/// A barrier line rotated about its 30 mph point to a new intercept.
///
/// Formula: the crush at 30 mph, C30 = (30 mph − V_o)/(dV/dC), is held:
/// V_o' given, (dV/dC)' = (dV/dC)(30 − V_o')/(30 − V_o).
/// Units: m/s, 1/s.
/// Reference: Fonda, CRASH Revisited, text after eq. 3.2b (B' = B (30 − V_o')²/(30 − V_o)²).
pub fn rotate_line(line: BarrierLine, new_intercept: f64) -> Result<BarrierLine, Error> {
    check_rotation_intercept(new_intercept)?;
    Ok(BarrierLine {
        intercept: new_intercept,
        slope: line.slope * (ROTATION_SPEED - new_intercept) / (ROTATION_SPEED - line.intercept),
    })
}

/// A, B, G of a CRASH3 class line rotated about the 30 mph case to V_o'.
///
/// Formula: B' = B (30 − V_o')² / (30 − V_o)², G' = G (V_o'/V_o)², A' = √(2 B' G'),
/// with B, G, V_o the class line's at this vehicle's M/w_T.
/// Units: V_o' in m/s, M in kg, w_T in m; returns N/m, N/m², N.
/// Reference: Fonda, CRASH Revisited, text after eq. 3.2b.
pub fn rotated_class_stiffness(
    class: u8,
    face: ClassFace,
    new_intercept: f64,
    mass: f64,
    test_width: f64,
) -> Result<Stiffness, Error> {
    check_rotation_intercept(new_intercept)?;
    let line = class_line(class, face)?;
    let s = line.stiffness(mass, test_width);
    Ok(rotate_about_30_mph(s.B, s.G, line.intercept, new_intercept))
}

/// The paper's adjusted rear values of one CRASH3 class (lb units, as printed).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RearAdjusted {
    /// The class label: "4", "5/6", "7", "8".
    pub class: &'static str,
    /// CRASH3's rear B (lb/in²).
    pub crash3_b: f64,
    /// CRASH3's rear G (lb).
    pub crash3_g: f64,
    /// V_o implied by CRASH3's B and G and the paper's results (mph).
    pub implied_intercept: f64,
    /// V_o', the intercept the paper takes from Campbell's 1974 GM data (mph).
    pub new_intercept: f64,
    /// B' (lb/in²), as printed.
    pub b: f64,
    /// G' (lb), as printed.
    pub g: f64,
}

impl RearAdjusted {
    /// A' = √(2 B' G') (lb/in). Class 8 gives 309: the printed 291 was
    /// computed with class 7's G' (EQUATIONS.md 3.1 [PAPER]).
    pub fn a(&self) -> f64 {
        (2.0 * self.b * self.g).sqrt()
    }

    /// (A' lb/in, B' lb/in², G' lb).
    pub fn us(&self) -> (f64, f64, f64) {
        (self.a(), self.b, self.g)
    }

    /// A', B', G' in SI (N/m, N/m², N); A = √(2BG) holds exactly.
    pub fn stiffness(&self) -> Stiffness {
        Stiffness {
            A: self.a() * POUND_FORCE / INCH,
            B: self.b * POUND_FORCE / (INCH * INCH),
            G: self.g * POUND_FORCE,
        }
    }

    /// A'/B' (in), the zero-force crush: 9.27, 6.93, 7.76, 10.27 in.
    pub fn zero_force_crush_in(&self) -> f64 {
        self.a() / self.b
    }
}

/// The paper's adjusted rear values: CRASH3's B = 13, 70, 55, 25 lb/in² and
/// G = 4986, 628, 818, 2373 lb rotated about 30 mph to V_o' = 7.5, 7.5, 8.0,
/// 8.5 mph, giving G' = 1243, 1374, 1405, 1586 lb and B' = 28.9, 57.1,
/// 46.6, 30.1 lb/in² (implied original V_o 15.0, 5.1, 6.1, 10.4 mph).
/// Reference: Fonda, CRASH Revisited, text after eq. 3.2b; EQUATIONS.md 3.1.
pub const REAR_ADJUSTED: [RearAdjusted; 4] = [
    RearAdjusted {
        class: "4",
        crash3_b: 13.0,
        crash3_g: 4986.0,
        implied_intercept: 15.0,
        new_intercept: 7.5,
        b: 28.9,
        g: 1243.0,
    },
    RearAdjusted {
        class: "5/6",
        crash3_b: 70.0,
        crash3_g: 628.0,
        implied_intercept: 5.1,
        new_intercept: 7.5,
        b: 57.1,
        g: 1374.0,
    },
    RearAdjusted {
        class: "7",
        crash3_b: 55.0,
        crash3_g: 818.0,
        implied_intercept: 6.1,
        new_intercept: 8.0,
        b: 46.6,
        g: 1405.0,
    },
    RearAdjusted {
        class: "8",
        crash3_b: 25.0,
        crash3_g: 2373.0,
        implied_intercept: 10.4,
        new_intercept: 8.5,
        b: 30.1,
        g: 1586.0,
    },
];

/// The paper's adjusted rear values of a class: 4, 5 or 6 (the paper's
/// "5/6"), 7 or 8.
///
/// Units: see [`RearAdjusted`] (lb units as printed; `stiffness()` in SI).
/// Reference: Fonda, CRASH Revisited, text after eq. 3.2b.
pub fn rear_adjusted(class: u8) -> Result<RearAdjusted, Error> {
    let label = match class {
        4 => "4",
        5 | 6 => "5/6",
        7 => "7",
        8 => "8",
        _ => {
            return Err(Error::NoRearAdjustment {
                class: class.to_string(),
            })
        }
    };
    Ok(*REAR_ADJUSTED
        .iter()
        .find(|r| r.class == label)
        .expect("every label above is in REAR_ADJUSTED"))
}

#[cfg(test)]
#[allow(non_snake_case)]
mod tests {
    use super::*;
    use crash_core::units::POUND_MASS;

    /// The mass per inch of width at W/w = 55 lb/in (CRASH3's class M/w).
    const CLASS_MASS_PER_INCH: f64 = 55.0 * POUND_MASS;

    fn us(s: Stiffness) -> (f64, f64, f64) {
        crate::us::abg(s)
    }

    fn close(x: f64, y: f64, rel: f64) -> bool {
        (x - y).abs() <= rel * y.abs().max(1e-300)
    }

    #[test]
    fn table_1_as_printed() {
        // Source: the paper's Table 1, read row by row (front, side, rear;
        // intercepts mph, slopes mph/in, classes 1..5).
        let intercepts = [
            [7.7, 6.5, 6.8, 9.2, 7.6],
            [2.2, 2.8, 3.7, 3.0, 3.7],
            [10.4, 10.1, 9.9, 15.0, 5.1],
        ];
        let slopes = [
            [1.20, 1.09, 1.19, 0.87, 0.87],
            [1.06, 1.35, 1.21, 1.07, 0.98],
            [1.08, 1.06, 1.06, 0.54, 1.20],
        ];
        for (f, face) in [ClassFace::Front, ClassFace::Side, ClassFace::Rear]
            .into_iter()
            .enumerate()
        {
            for class in 1..=5u8 {
                let line = class_line(class, face).unwrap();
                let i = usize::from(class - 1);
                assert!(close(line.intercept / MPH, intercepts[f][i], 1e-12));
                assert!(close(line.slope * INCH / MPH, slopes[f][i], 1e-12));
            }
        }
        assert_eq!(ClassFace::of(Face::Left), ClassFace::Side);
        assert_eq!(ClassFace::of(Face::Right), ClassFace::Side);
        assert!(matches!(
            class_line(0, ClassFace::Front),
            Err(Error::UnknownClass { .. })
        ));
        assert!(matches!(
            class_line(6, ClassFace::Rear),
            Err(Error::UnknownClass { .. })
        ));
    }

    #[test]
    fn zero_force_crush_of_class_4() {
        // Source: EQUATIONS.md 3.1: A/B = V_o/(dV/dC): class 4 front
        // 9.2/0.87 = 10.57 in; side 3.0/1.07 = 2.80 in. Independent of M/w.
        let front = class_line(4, ClassFace::Front).unwrap();
        assert!(close(front.zero_force_crush() / INCH, 10.5747, 1e-4));
        let side = class_line(4, ClassFace::Side).unwrap();
        assert!(close(side.zero_force_crush() / INCH, 2.8037, 1e-4));
        for (m, w) in [(1000.0, 1.5), (2500.0, 4.9)] {
            let s = class_stiffness(4, ClassFace::Front, m, w).unwrap();
            assert!(close(s.A / s.B / INCH, 10.5747, 1e-4));
        }
    }

    #[test]
    fn class_4_against_crash3_category_4() {
        // Source: EQUATIONS.md 3.1: CRASH3 category 4 front A 356, B 34,
        // G 1874 and side A 143, B 50, G 203, which hold at W/w ≈ 55 lb/in;
        // Table 1 reproduces them within 2.5 % (its two-digit rounding).
        let front = class_stiffness(4, ClassFace::Front, CLASS_MASS_PER_INCH, INCH).unwrap();
        let side = class_stiffness(4, ClassFace::Side, CLASS_MASS_PER_INCH, INCH).unwrap();
        for (s, (a, b, g)) in [(front, (356.0, 34.0, 1874.0)), (side, (143.0, 50.0, 203.0))] {
            let (A, B, G) = us(s);
            assert!(close(A, a, 0.025), "A {A} vs {a}");
            assert!(close(B, b, 0.025), "B {B} vs {b}");
            assert!(close(G, g, 0.025), "G {G} vs {g}");
            assert!(close(A, (2.0 * B * G).sqrt(), 1e-12));
        }
        // Hand: front B = (0.87·17.6)² × 55/386.0886 = 234.466 × 0.142454 = 33.40 lb/in².
        let (_, B, _) = us(front);
        assert!(close(B, 33.40, 1e-3), "{B}");
    }

    #[test]
    fn class_stiffness_scales_with_mass_per_width() {
        // 3.1: every coefficient is proportional to M/w_T.
        let a = class_stiffness(2, ClassFace::Rear, 1400.0, 1.7).unwrap();
        let b = class_stiffness(2, ClassFace::Rear, 2800.0, 1.7).unwrap();
        let c = class_stiffness(2, ClassFace::Rear, 1400.0, 3.4).unwrap();
        assert!(close(b.A, 2.0 * a.A, 1e-12) && close(b.B, 2.0 * a.B, 1e-12) && close(b.G, 2.0 * a.G, 1e-12));
        assert!(close(c.A, 0.5 * a.A, 1e-12) && close(c.G, 0.5 * a.G, 1e-12));
    }

    #[test]
    fn default_test_width_is_the_vehicle_width() {
        for face in [Face::Front, Face::Rear, Face::Left, Face::Right] {
            assert!(close(default_test_width(face, 1.8, 4.6), 1.8, 0.0));
        }
    }

    #[test]
    fn rotation_holds_the_30_mph_crush() {
        // The rotated line passes through the original line's 30 mph point,
        // and 3.1 over it equals crash-core's rotation of B and G.
        for class in 1..=5u8 {
            for face in [ClassFace::Front, ClassFace::Side, ClassFace::Rear] {
                let line = class_line(class, face).unwrap();
                let c30 = (ROTATION_SPEED - line.intercept) / line.slope;
                for v_new in [0.0, 2.0, 7.5, 12.0] {
                    let r = rotate_line(line, v_new * MPH).unwrap();
                    assert!(close(r.intercept + r.slope * c30, ROTATION_SPEED, 1e-12));
                    let via_line = r.stiffness(1500.0, 1.75);
                    let via_core = rotated_class_stiffness(class, face, v_new * MPH, 1500.0, 1.75).unwrap();
                    assert!(close(via_line.B, via_core.B, 1e-12));
                    assert!((via_line.G - via_core.G).abs() <= 1e-9 * via_core.G.max(1.0));
                    assert!((via_line.A - via_core.A).abs() <= 1e-9 * via_core.A.max(1.0));
                }
            }
        }
    }

    #[test]
    fn rotation_refuses_intercepts_outside_0_to_30_mph() {
        let line = class_line(4, ClassFace::Rear).unwrap();
        for bad in [-1.0, 30.0, 45.0, f64::NAN] {
            let e = rotate_line(line, bad * MPH).unwrap_err();
            assert!(matches!(e, Error::BadIntercept { .. }), "{e}");
        }
        let e = rotated_class_stiffness(4, ClassFace::Rear, 30.0 * MPH, 1500.0, 1.8).unwrap_err();
        assert_eq!(
            e.to_string(),
            "intercept 30 mph must be ≥ 0 and below the 30 mph speed the line is rotated about"
        );
    }

    #[test]
    fn rotating_class_4_rear_to_7_5_mph_at_crash3_mass_per_width() {
        // Table 1's class 4 rear line (15.0 mph, 0.54 mph/in) at W/w = 55 lb/in
        // has G = ½ (15·17.6)² × 0.142454 = 4964 lb, close to CRASH3's 4986
        // (0.4 %); rotated to 7.5 mph it gives G' = G/4 and
        // B' = B (22.5/15)² = 2.25 B.
        let s = class_stiffness(4, ClassFace::Rear, CLASS_MASS_PER_INCH, INCH).unwrap();
        let r = rotated_class_stiffness(4, ClassFace::Rear, 7.5 * MPH, CLASS_MASS_PER_INCH, INCH).unwrap();
        let (_, B, G) = us(s);
        let (A2, B2, G2) = us(r);
        assert!(close(G, 4986.0, 0.005), "{G}");
        assert!(close(G2, G / 4.0, 1e-12));
        assert!(close(B2, 2.25 * B, 1e-12));
        assert!(close(A2, (2.0 * B2 * G2).sqrt(), 1e-12));
        // Against the paper's G' 1243 and B' 28.9 (from CRASH3's B, G): within 3 %.
        assert!(close(G2, 1243.0, 0.01), "{G2}");
        assert!(close(B2, 28.9, 0.03), "{B2}");
    }

    #[test]
    fn rear_adjusted_values_as_listed() {
        // Source: the paper's text after 3.2b and EQUATIONS.md 3.1:
        // G' = 1243, 1374, 1405, 1586; B' = 28.9, 57.1, 46.6, 30.1;
        // A' = 268, 396, 362, 309 (not the printed 291); A/B = 9.27, 6.93,
        // 7.76, 10.27 in (not 9.66), each to the paper's last digit.
        let expected = [
            (4, "4", 1243.0, 28.9, 268.0, 9.27),
            (5, "5/6", 1374.0, 57.1, 396.0, 6.93),
            (6, "5/6", 1374.0, 57.1, 396.0, 6.93),
            (7, "7", 1405.0, 46.6, 362.0, 7.76),
            (8, "8", 1586.0, 30.1, 309.0, 10.27),
        ];
        for (class, label, g, b, a, ab) in expected {
            let r = rear_adjusted(class).unwrap();
            assert_eq!(r.class, label);
            let (A, B, G) = r.us();
            assert!(close(G, g, 1e-12) && close(B, b, 1e-12));
            assert!((A.round() - a).abs() < 0.5, "class {label}: A' {A}");
            assert!((A / B - ab).abs() < 0.01, "class {label}: A/B {}", A / B);
            // SI and back.
            let (A2, B2, G2) = us(r.stiffness());
            assert!(close(A2, A, 1e-12) && close(B2, B, 1e-12) && close(G2, G, 1e-12));
        }
        assert!(
            (rear_adjusted(8).unwrap().a() - 291.0).abs() > 15.0,
            "the misprint stays out"
        );
        for bad in [0, 1, 2, 3, 9] {
            assert!(matches!(rear_adjusted(bad), Err(Error::NoRearAdjustment { .. })));
        }
    }

    #[test]
    fn rear_adjusted_from_crash3_values_by_rotation() {
        // The listed values follow from CRASH3's B and G, the implied
        // original V_o (15.0, 5.1, 6.1, 10.4 mph, given to 0.1 mph) and V_o'
        // through crash-core's rotation: within 1.5 % (the rounding of V_o).
        for r in REAR_ADJUSTED {
            let rot = rotate_about_30_mph(
                crash_core::stiffness::us::b(r.crash3_b),
                crash_core::stiffness::us::g(r.crash3_g),
                r.implied_intercept * MPH,
                r.new_intercept * MPH,
            );
            let (A, B, G) = us(rot);
            assert!(close(G, r.g, 0.015), "{}: G' {G}", r.class);
            assert!(close(B, r.b, 0.015), "{}: B' {B}", r.class);
            assert!(close(A, r.a(), 0.015), "{}: A' {A}", r.class);
            // And the implied V_o from G' = G (V_o'/V_o)², to 0.05 mph.
            let v0 = r.new_intercept * (r.crash3_g / r.g).sqrt();
            assert!((v0 - r.implied_intercept).abs() < 0.05, "{}: {v0}", r.class);
        }
    }
}
