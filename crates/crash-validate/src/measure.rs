//! Measurements of a synthetic truth, and the validated [`Case`] built from
//! them with the stated uncertainty of every measured input, so that
//! `crash-mc` can sample them.
//!
//! | input | measured as | stated uncertainty (1 sd, normal) |
//! |---|---|---|
//! | mass | truth × (1 + 0.02 z) | 2 % of the measured value |
//! | separation speed U_s | truth × (1 + 0.10 z) | 10 % |
//! | separation course ν_s | truth + 5° z | 5° |
//! | separation yaw rate ψ̇_s | truth + max(10 %, 5°/s) z | max(10 % of the measured, 5°/s) |
//! | each crush depth | truth + 1 cm z, at least 0 | 1 cm (truncated at 0) |
//! | PDOF estimated on the vehicle | truth + 10° z | 10° |
//! | A, B | the CRASH3 class line (Table 1) at the measured mass | 15 % each |
//!
//! Exact (not measured with error, not uncertain): the approach courses,
//! the dimensions, axles and yaw radii, the damage widths and offsets. G
//! is the class line's, A²/(2B), held (as a case file's class gives it).
//! The separation velocities are given directly (`separation_speed`, as a
//! speed reduced from the run-out would be), so that the run-out model
//! (1.1–1.9) adds no error of its own; the yaw rate is this study's
//! addition to the list (2.6, 2.7 and 4.6c need it), with the
//! typical 10 % of docs/output.md and a floor for the small ones. The
//! damage branch is given the class stiffness, not the true one: that is
//! its model error, with the restitution's.

use crate::generate::{TrueVehicle, Truth};
use crate::population::{face_line, normal, stiffness_of};
use crash_core::agreement::AgreementOptions;
use crash_core::case::{Body, Case, CrushProfile, Damage, Mode, Options, Stiffness, StiffnessSource, Vehicle};
use crash_core::uncertain::{Distribution, Target, Uncertain};
use crash_core::units::{Dimension, LengthKind, UnitSystem, DEGREE};
use rand_core::Rng;
use serde::Serialize;

/// The measurement errors (1 sd), drawn and stated alike.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Errors {
    /// Relative, of the mass.
    pub mass: f64,
    /// Relative, of the separation speed.
    pub separation_speed: f64,
    /// rad.
    pub separation_course: f64,
    /// Relative part and floor (rad/s) of the separation yaw rate.
    pub yaw_rate: f64,
    pub yaw_rate_floor: f64,
    /// m, each crush depth.
    pub crush: f64,
    /// rad, the PDOF estimated on the vehicle.
    pub pdof: f64,
    /// Relative, stated for the class A and B.
    pub stiffness: f64,
}

impl Default for Errors {
    fn default() -> Self {
        Errors {
            mass: 0.02,
            separation_speed: 0.10,
            separation_course: 5.0 * DEGREE,
            yaw_rate: 0.10,
            yaw_rate_floor: 5.0 * DEGREE,
            crush: 0.01,
            pdof: 10.0 * DEGREE,
            stiffness: 0.15,
        }
    }
}

/// The inputs as measured (SI), before they are put into a case.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Measured {
    pub mass: [f64; 2],
    pub separation_speed: [f64; 2],
    pub separation_course: [f64; 2],
    pub separation_yaw_rate: [f64; 2],
    pub crush: [Vec<f64>; 2],
    pub pdof: [f64; 2],
}

/// Draw the measurements of a truth.
pub fn measure<R: Rng + ?Sized>(truth: &Truth, e: &Errors, rng: &mut R) -> Measured {
    let v = &truth.vehicles;
    let mut m = Measured {
        mass: [0.0; 2],
        separation_speed: [0.0; 2],
        separation_course: [0.0; 2],
        separation_yaw_rate: [0.0; 2],
        crush: [Vec::new(), Vec::new()],
        pdof: [0.0; 2],
    };
    for (i, t) in v.iter().enumerate() {
        m.mass[i] = t.body.mass * (1.0 + e.mass * normal(rng));
        m.separation_speed[i] = (t.separation_speed * (1.0 + e.separation_speed * normal(rng))).max(0.01);
        m.separation_course[i] = crash_core::angle::wrap(t.separation_course + e.separation_course * normal(rng));
        let yaw_sd = (e.yaw_rate * t.separation_yaw_rate.abs()).max(e.yaw_rate_floor);
        m.separation_yaw_rate[i] = t.separation_yaw_rate + yaw_sd * normal(rng);
        m.crush[i] = v[i]
            .crush
            .iter()
            .map(|c| (c + e.crush * normal(rng)).max(0.0))
            .collect();
        m.pdof[i] = crash_core::angle::wrap(t.pdof + e.pdof * normal(rng));
    }
    m
}

fn vehicle(t: &TrueVehicle, name: &str, mass: f64, damage: Damage) -> Vehicle {
    let body = Body { mass, ..t.body };
    Vehicle {
        damage: Some(damage),
        ..Vehicle::new(name, body, t.approach_course)
    }
}

fn damage(t: &TrueVehicle, crush: Vec<f64>, pdof: f64, stiffness: Stiffness, source: StiffnessSource) -> Damage {
    Damage {
        face: t.face,
        // The generator's profiles are n + 1 depths ≥ 0 over n widths > 0.
        profile: CrushProfile::spanning(t.damage_width, t.segment_widths.clone(), crush)
            .expect("a generated crush profile"),
        offset: t.offset,
        pdof: Some(pdof),
        stiffness,
        stiffness_source: source,
        scrape: 0.0,
        corner: None,
    }
}

fn case(title: String, vehicles: [Vehicle; 2], sources: [StiffnessSource; 2]) -> Case {
    let vehicles_for_priors = vehicles.clone();
    Case {
        title,
        units: UnitSystem::Us,
        mode: Mode::Revised,
        vehicles,
        // As crash-case builds a case: the priors scaled for the stiffness
        // sources and the conditioning of 2.1.
        options: Options {
            agreement: {
                let _ = sources; // carried by each damage's stiffness_source
                AgreementOptions::defaults_for(&vehicles_for_priors, false)
            },
            ..Options::default()
        },
        together: false,
        derived: Vec::new(),
        uncertain: Vec::new(),
    }
}

/// The case of the truth itself: true masses, separation, crush, PDOFs and
/// stiffness, the true restitution given (`options.restitution`). The
/// program must reproduce every true value from it (the generator's test).
pub fn true_case(truth: &Truth) -> Case {
    let v = &truth.vehicles;
    let vehicles = [0, 1].map(|i| {
        let t = &v[i];
        let mut out = vehicle(
            t,
            &format!("vehicle {}", i + 1),
            t.body.mass,
            damage(t, t.crush.clone(), t.pdof, t.stiffness, StiffnessSource::Given),
        );
        out.separation_speed = Some(t.separation_speed);
        out.separation_course = Some(t.separation_course);
        out.separation_yaw_rate = Some(t.separation_yaw_rate);
        out
    });
    let mut c = case("synthetic truth".into(), vehicles, [StiffnessSource::Given; 2]);
    c.options.restitution = Some(truth.restitution);
    c
}

fn normal_input(
    path: String,
    target: Target,
    value: f64,
    sd: f64,
    bounds: (f64, f64),
    dimension: Dimension,
) -> Uncertain {
    Uncertain {
        path,
        target,
        distribution: Distribution::Normal {
            mean: value,
            sd,
            min: bounds.0.min(value),
            max: bounds.1.max(value),
        },
        nominal: value,
        dimension,
        kind: LengthKind::Vehicle,
    }
}

/// The measured case: what a reconstructionist would enter, with the
/// stated uncertainties in `Case::uncertain`, and the class stiffness.
pub fn measured_case(truth: &Truth, m: &Measured, e: &Errors, title: String) -> Case {
    use Dimension::*;
    let v = &truth.vehicles;
    let class_stiffness = [0, 1].map(|i| stiffness_of(face_line(v[i].class, v[i].face), m.mass[i], v[i].body.width));
    let vehicles = [0, 1].map(|i| {
        let t = &v[i];
        let mut out = vehicle(
            t,
            &format!("vehicle {} (class {})", i + 1, t.class),
            m.mass[i],
            damage(
                t,
                m.crush[i].clone(),
                m.pdof[i],
                class_stiffness[i],
                StiffnessSource::Class,
            ),
        );
        out.separation_speed = Some(m.separation_speed[i]);
        out.separation_course = Some(m.separation_course[i]);
        out.separation_yaw_rate = Some(m.separation_yaw_rate[i]);
        out
    });
    let mut c = case(title, vehicles, [StiffnessSource::Class; 2]);
    let inf = f64::INFINITY;
    let units = c.units;
    // A normal input on `t`, by its case-file path.
    let input = |t: Target, value: f64, sd: f64, bounds: (f64, f64), dimension: Dimension| {
        normal_input(crash_mc::agreement::path_of(t, units), t, value, sd, bounds, dimension)
    };
    let mut list = Vec::new();
    for (i, &s) in class_stiffness.iter().enumerate() {
        let mass = m.mass[i];
        list.push(input(Target::Mass(i), mass, e.mass * mass, (1.0, inf), Mass));
        let u = m.separation_speed[i];
        list.push(input(
            Target::SeparationSpeed(i),
            u,
            e.separation_speed * u,
            (0.0, inf),
            Speed,
        ));
        let course = m.separation_course[i];
        list.push(input(
            Target::SeparationCourse(i),
            course,
            e.separation_course,
            (-inf, inf),
            Angle,
        ));
        let y = m.separation_yaw_rate[i];
        let sd = (e.yaw_rate * y.abs()).max(e.yaw_rate_floor);
        list.push(input(Target::SeparationYawRate(i), y, sd, (-inf, inf), YawRate));
        for (k, &x) in m.crush[i].iter().enumerate() {
            list.push(input(Target::Crush(i, k), x, e.crush, (0.0, inf), Length));
        }
        list.push(input(Target::Pdof(i), m.pdof[i], e.pdof, (-inf, inf), Angle));
        // A and B: a relative spread, each kept above a millionth of itself.
        for (t, x, dimension) in [
            (Target::StiffnessA(i), s.A, ForcePerLength),
            (Target::StiffnessB(i), s.B, ForcePerArea),
        ] {
            list.push(input(t, x, e.stiffness * x, (1e-6 * x, inf), dimension));
        }
    }
    c.uncertain = list;
    c
}

/// An input planted far outside its stated uncertainty.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Plant {
    /// A separation course off by this much (rad), the stated sd kept.
    SeparationCourse { vehicle: usize, offset: f64 },
    /// Every crush depth of a vehicle multiplied by this factor.
    Crush { vehicle: usize, factor: f64 },
}

impl Plant {
    /// True when `path` (a case-file path) is an input this plant moved.
    pub fn moved(&self, path: &str, units: UnitSystem) -> bool {
        match *self {
            Plant::SeparationCourse { vehicle, .. } => {
                path == crash_mc::agreement::path_of(Target::SeparationCourse(vehicle), units)
            }
            Plant::Crush { vehicle, .. } => path.starts_with(&format!("vehicle[{}].damage.crush[", vehicle + 1)),
        }
    }

    /// A short name for the tables: "separation course ±30° (6 sd)",
    /// "crush profile × 2".
    pub fn name(&self) -> String {
        match *self {
            Plant::SeparationCourse { offset, .. } => {
                let deg = offset.abs() / crash_core::units::DEGREE;
                let sd = Errors::default().separation_course / crash_core::units::DEGREE;
                format!("separation course ±{deg:.0}° ({:.0} sd)", deg / sd)
            }
            Plant::Crush { factor, .. } => format!("crush profile × {factor}"),
        }
    }

    /// True when the verdict's hypothesis `path` (an input's path, or
    /// "vehicle[i].damage.crush" for a whole profile) is this plant: the
    /// planted course, or the planted vehicle's profile as a whole.
    pub fn is_hypothesis(&self, path: &str, units: UnitSystem) -> bool {
        match *self {
            Plant::SeparationCourse { .. } => self.moved(path, units),
            Plant::Crush { vehicle, .. } => path == format!("vehicle[{}].damage.crush", vehicle + 1),
        }
    }

    /// The plant's size in the units of the verdict's `Suspect::moved`
    /// (the planted error in sd for a course, the relative error of the
    /// planted depths for a profile: 1 − 1/factor), for its minimal
    /// detectable bias.
    pub fn size(&self, sd: f64) -> f64 {
        match *self {
            Plant::SeparationCourse { offset, .. } => offset.abs() / sd,
            Plant::Crush { factor, .. } => (1.0 - 1.0 / factor).abs(),
        }
    }
}

/// The case with one input planted: the case's value and its stated
/// distribution's centre moved, the stated spread kept.
pub fn planted(case: &Case, plant: Plant) -> Case {
    let mut c = case.clone();
    let moves: Vec<(Target, f64)> = match plant {
        Plant::SeparationCourse { vehicle, offset } => {
            let t = Target::SeparationCourse(vehicle);
            vec![(t, crash_core::angle::wrap(t.get(&c).unwrap_or(0.0) + offset))]
        }
        Plant::Crush { vehicle, factor } => {
            let n = c.vehicles[vehicle].damage.as_ref().map_or(0, |d| d.crush().len());
            (0..n)
                .map(|k| {
                    let t = Target::Crush(vehicle, k);
                    (t, t.get(&c).unwrap_or(0.0) * factor)
                })
                .collect()
        }
    };
    for (t, x) in moves {
        t.set(&mut c, x);
        for u in c.uncertain.iter_mut().filter(|u| u.target == t) {
            u.nominal = x;
            if let Distribution::Normal {
                ref mut mean,
                ref mut min,
                ref mut max,
                ..
            } = u.distribution
            {
                *mean = x;
                *min = min.min(x);
                *max = max.max(x);
            }
        }
    }
    c
}

/// The priors the combination and refine weigh a measured case with
/// (`crash_core::agreement::priors_with_stated`, less the site floors'
/// per-case conditioning factor): a case has `stiffness = { class = … }`,
/// but its A, B and PDOFs are stated uncertain, so the class factor is not
/// applied (the stated spread carries it) and the damage force-angle prior is
/// the floor `STATED_PDOF_PRIOR`.
pub fn agreement_options() -> AgreementOptions {
    let _ = StiffnessSource::Class;
    let mut out = AgreementOptions::default();
    out.tolerance_mut(crash_core::agreement::PairKind::ForceAngle)
        .damage
        .absolute = crash_core::agreement::STATED_PDOF_PRIOR;
    out
}
