//! A [`Case`] from a flat source: the fields of both vehicles by [`Key`],
//! one vehicle at a time, as a batch row (`crash-batch`) gives them.
//!
//! This is the builder of the batch path, as `build/` is the case file's:
//! the rules a row shares with a case file are [`crate::source`]'s, called
//! from here; the rules of the keys only a row has are written here and
//! nowhere else:
//!
//! - the weight or mass and k given directly, each required, > 0;
//! - the crush profile as C1 … Cn without gaps, n = 2, 4 or 6 (the NASS
//!   protocol), equally spaced across the damage width;
//! - the stiffness in one of three forms (A and B, or a CRASH3 size class,
//!   or the vehicle of the NHTSA tests), the class a number 1 to 5;
//! - the approach courses, which a row without site data may leave out:
//!   they are then derived so that the two estimated forces are opposed
//!   (`docs/batch.md`);
//! - the mode word of the row.
//!
//! A row is read from its bytes, never through text: the source parses the
//! numbers, [`case`] fills a reused [`Case`] in place (the crush profile
//! refilled, not reallocated: [`Spare`]).

use std::f64::consts::PI;

use crash_core::case::{Body, Case, CrushProfile, Damage, Face, Mode, Stiffness, StiffnessSource, Trajectory, Vehicle};
use crash_core::rules::Interval;
use crash_core::units::UnitSystem;
use crash_stiffness::classes::default_test_width;

use crate::source::{self, Fault, Fields, Key, Read};

/// A flat source: [`Fields`] of one vehicle at a time, selected by
/// [`Flat::select`], with the presence of each field (a row's columns are
/// all optional to the reader; which are given decides what the vehicle
/// has: damage, a run-out, site data).
pub trait Flat: Fields {
    /// Read vehicle `v` (0 or 1) from now on.
    fn select(&mut self, v: usize);

    /// Whether `key` is given (readable or not) for the selected vehicle.
    fn given(&self, key: Key) -> bool;

    /// The proof of its report when `key` is given but could not be read:
    /// the rules that need it are skipped.
    fn unreadable(&self, key: Key) -> Option<Self::Reported>;

    /// The text of a text field (`Key::Name`, `Key::Class`,
    /// `Key::TestsVehicle`), trimmed; `None` when not given.
    fn text(&self, key: Key) -> Option<&str>;

    /// The name of `key` in the source's messages (a column name).
    fn label(&self, key: Key) -> String;

    /// Whether any error has been reported for this input so far (a rule
    /// may report without failing its value, as the placement rules do).
    fn reported(&self) -> bool;
}

/// The keys whose presence means the vehicle has damage data.
const DAMAGE_KEYS: &[Key] = &[
    Key::Face,
    Key::DamageWidth,
    Key::Offset,
    Key::Pdof,
    Key::Scrape,
    Key::Crush(0),
    Key::Crush(1),
    Key::Crush(2),
    Key::Crush(3),
    Key::Crush(4),
    Key::Crush(5),
    Key::StiffnessA,
    Key::StiffnessB,
    Key::StiffnessG,
    Key::Class,
    Key::TestsVehicle,
    Key::TestsIntercept,
];

/// The keys whose presence means the vehicle has a run-out.
const TRAJECTORY_KEYS: &[Key] = &[
    Key::SpinAngle,
    Key::SpinDistance,
    Key::FinalDistance,
    Key::Friction,
    Key::Braking,
];

/// Site data of a vehicle beyond its approach: separation and run-out.
const SITE_KEYS: &[Key] = &[
    Key::SeparationCourse,
    Key::SeparationSpeed,
    Key::SeparationYawRate,
    Key::SpinAngle,
    Key::SpinDistance,
    Key::FinalDistance,
    Key::Friction,
    Key::Braking,
];

/// The keys whose presence means the vehicle has an event data recorder.
const EDR_KEYS: &[Key] = &[
    Key::EdrSpeed,
    Key::EdrTime,
    Key::EdrDeceleration,
    Key::EdrImpactSpeed,
    Key::EdrLongitudinal,
    Key::EdrLateral,
    Key::EdrWindow,
    Key::EdrRecordsLateral,
    Key::EdrComplete,
];

/// The most crush points of a row: C1 … C6.
pub const CRUSH_POINTS: usize = 6;

/// Whether any of `keys` is given (inlined: over a constant list of keys
/// the source's look-ups fold to its own fields).
#[inline(always)]
fn any<F: Flat>(f: &F, keys: &[Key]) -> bool {
    for key in keys {
        if f.given(*key) {
            return true;
        }
    }
    false
}

/// The damage of one vehicle, checked, before it goes into the case.
struct DamageIn {
    face: Face,
    width: f64,
    crush: [f64; CRUSH_POINTS],
    points: usize,
    offset: f64,
    pdof: Option<f64>,
    scrape: f64,
    stiffness: Stiffness,
    stiffness_source: StiffnessSource,
}

/// One vehicle, checked.
struct VehicleIn {
    body: Body,
    sideslip: f64,
    separation_course: Option<f64>,
    separation_speed: Option<f64>,
    separation_yaw_rate: Option<f64>,
    trajectory: Option<Trajectory>,
    damage: Option<DamageIn>,
    recorder: Option<crash_core::edr::Recorder>,
}

/// Both results of a check, or the first failure, keeping every error reported.
macro_rules! all {
    ($($x:expr),+ $(,)?) => {
        (|| Ok::<_, <F as Fields>::Reported>(($($x?,)+)))()
    };
}

/// The selected vehicle, every rule checked. `lookup` finds the NHTSA
/// tests of a vehicle for an intercept (the source may remember them).
fn vehicle<F: Flat>(f: &mut F, lookup: &impl Fn(&str, f64) -> Result<Stiffness, String>) -> Read<VehicleIn, F> {
    let mass = f.required(Key::Mass, Interval::POSITIVE, "the vehicle's weight or mass");
    let (a, b) = source::axles(f);
    let k = f.required(Key::YawRadius, Interval::POSITIVE, "k, yaw radius of gyration");
    let has_damage = any(f, DAMAGE_KEYS);
    let (length, width, overhang) = source::outline(f, has_damage, (&a, &b));
    let sideslip = f.number_or(Key::ApproachSideslip, Interval::ANY, 0.0);
    let separation_course = f.number(Key::SeparationCourse, Interval::ANY);
    let (separation_speed, separation_yaw_rate) = source::separation(f);
    let trajectory = if any(f, TRAJECTORY_KEYS) {
        trajectory(f).map(Some)
    } else {
        Ok(None)
    };
    let damage = if has_damage {
        let outline = (
            mass,
            length.map(Option::unwrap_or_default),
            width.map(Option::unwrap_or_default),
        );
        damage(f, outline, lookup).map(Some)
    } else {
        Ok(None)
    };
    let recorder = if any(f, EDR_KEYS) {
        recorder(f).map(Some)
    } else {
        Ok(None)
    };
    let (mass, front_axle, rear_axle, yaw_radius, length, width, overhang) =
        all!(mass, a, b, k, length, width, overhang)?;
    let recorder = recorder?;
    let (sideslip, separation_course, separation_speed, separation_yaw_rate, trajectory, damage) = all!(
        sideslip,
        separation_course,
        separation_speed,
        separation_yaw_rate,
        trajectory,
        damage
    )?;
    Ok(VehicleIn {
        body: Body {
            mass,
            front_axle,
            rear_axle,
            yaw_radius,
            length: length.unwrap_or(0.0),
            width: width.unwrap_or(0.0),
            front_overhang: overhang.unwrap_or(0.0),
        },
        sideslip,
        separation_course,
        separation_speed,
        separation_yaw_rate,
        trajectory,
        damage,
        recorder,
    })
}

/// The event data recorder as a row's columns give it (the shared rules:
/// `source::recorder`); its yes/no columns as words, default true.
fn recorder<F: Flat>(f: &mut F) -> Read<crash_core::edr::Recorder, F> {
    let lateral = f.word::<bool>(Key::EdrRecordsLateral).map(|b| b.unwrap_or(true));
    let complete = f.word::<bool>(Key::EdrComplete).map(|b| b.unwrap_or(true));
    let (lateral, complete) = (lateral?, complete?);
    source::recorder(f, lateral, complete)
}

/// The run-out as its keys give it; μ required, θ default 1.
fn trajectory<F: Flat>(f: &mut F) -> Read<Trajectory, F> {
    let (spin_angle, spin_distance, final_distance) = source::run_out(f, "travel of the mass centre while spinning");
    let friction = match source::friction(f) {
        Ok(None) => Err(f.missing(Key::Friction, source::FRICTION_WHAT)),
        other => other.map(Option::unwrap_or_default),
    };
    let braking = source::braking(f).map(|x| x.unwrap_or(1.0));
    let (spin_angle, spin_distance, final_distance, friction, braking) =
        all!(spin_angle, spin_distance, final_distance, friction, braking)?;
    Ok(Trajectory {
        spin_angle,
        spin_distance,
        final_distance,
        friction,
        braking,
        final_drag: None,
    })
}

/// C1 … Cn, no gaps, n = 2, 4 or 6: the depths and n.
fn crush<F: Flat>(f: &mut F) -> Read<([f64; CRUSH_POINTS], usize), F> {
    let mut depths = [0.0; CRUSH_POINTS];
    let Some(last) = (0..CRUSH_POINTS).rposition(|k| f.given(Key::Crush(k))) else {
        return Err(f.missing(Key::Crush(0), "crush depths C1 … Cn, 2, 4 or 6 points"));
    };
    let mut failed = None;
    for (k, depth) in depths.iter_mut().enumerate().take(last + 1) {
        match f.number(Key::Crush(k), Interval::NON_NEGATIVE) {
            Ok(Some(x)) => *depth = x,
            Ok(None) => {
                let rule = format!(
                    "blank before {} is given: a gap in the crush profile (give C1 … Cn without gaps; 0 is a measured depth)",
                    f.label(Key::Crush(last))
                );
                failed = Some(f.broken(Key::Crush(k), rule, Fault::Inconsistent));
            }
            Err(e) => failed = Some(e),
        }
    }
    if let Some(e) = failed {
        return Err(e);
    }
    let n = last + 1;
    if !matches!(n, 2 | 4 | 6) {
        let rule = format!(
            "{n} crush point{}: give 2, 4 or 6 (C1 … Cn, equally spaced across the damage width)",
            if n == 1 { "" } else { "s" }
        );
        return Err(f.broken(Key::Crush(last), rule, Fault::Inconsistent));
    }
    Ok((depths, n))
}

/// Which of the three forms gives the stiffness.
fn stiffness_source<F: Flat>(f: &F) -> StiffnessSource {
    if f.given(Key::Class) {
        StiffnessSource::Class
    } else if any(f, &[Key::TestsVehicle, Key::TestsIntercept]) {
        StiffnessSource::VehicleTests
    } else {
        StiffnessSource::Given
    }
}

/// A CRASH3 size class as a row writes it: a whole number 1 to 5 (Table 1).
fn class_number<F: Flat>(f: &mut F) -> Read<u8, F> {
    let word = f.text(Key::Class).unwrap_or_default();
    match word.parse::<i64>() {
        Ok(n) if (1..=5).contains(&n) => Ok(n as u8),
        Ok(_) => Err(f.broken(
            Key::Class,
            "Table 1 has CRASH3 size classes 1 to 5".into(),
            Fault::OutOfRange,
        )),
        Err(_) => Err(f.broken(
            Key::Class,
            "expected a CRASH3 size class: 1 to 5 (Table 1)".into(),
            Fault::UnknownWord,
        )),
    }
}

/// The stiffness of the damaged face in one of its three forms.
fn stiffness<F: Flat>(
    f: &mut F,
    face: Read<Face, F>,
    (mass, width, length): (Read<f64, F>, Read<f64, F>, Read<f64, F>),
    lookup: &impl Fn(&str, f64) -> Result<Stiffness, String>,
) -> Read<Stiffness, F> {
    let campbell = any(f, &[Key::StiffnessA, Key::StiffnessB, Key::StiffnessG]);
    let class = f.given(Key::Class);
    let nhtsa = any(f, &[Key::TestsVehicle, Key::TestsIntercept]);
    if [campbell, class, nhtsa].iter().filter(|x| **x).count() > 1 {
        let at = if class && campbell {
            Key::Class
        } else {
            Key::TestsVehicle
        };
        let rule = "give one form of the stiffness: A and B (G optional), or class, or nhtsa_vehicle";
        return Err(f.broken(at, rule.into(), Fault::Conflict));
    }
    if let Some(e) = f.unreadable(Key::Class).or_else(|| f.unreadable(Key::TestsVehicle)) {
        return Err(e);
    }
    let found = if campbell {
        source::campbell(f)?
    } else if class {
        let number = class_number(f);
        let (number, face, mass, width, length) = all!(number, face, mass, width, length)?;
        let w = default_test_width(face, width, length);
        source::class_line(f, number, face, mass, w)?
    } else if nhtsa {
        let intercept = source::tests_intercept(f);
        let query = match f.text(Key::TestsVehicle) {
            Some(q) => Ok(q.to_string()),
            None => Err(f.missing(
                Key::TestsVehicle,
                "the NHTSA vehicle (make model year) that nhtsa_intercept is for",
            )),
        };
        let (intercept, query, face) = all!(intercept, query, face)?;
        source::vehicle_tests(f, &query, intercept, face, lookup)?
    } else {
        return Err(f.missing(
            Key::Stiffness,
            "the stiffness of the damaged face: A and B (G optional), or class, or nhtsa_vehicle",
        ));
    };
    source::finite_stiffness(f, found)
}

/// The damage: its face, crush profile, width, offset, PDOF, scrape and
/// stiffness, placed on the vehicle by the case file's rules.
fn damage<F: Flat>(
    f: &mut F,
    (mass, length, width): (Read<f64, F>, Read<f64, F>, Read<f64, F>),
    lookup: &impl Fn(&str, f64) -> Result<Stiffness, String>,
) -> Read<DamageIn, F> {
    let face = source::face(f);
    let crush = crush(f);
    let l = f.required(Key::DamageWidth, Interval::POSITIVE, "L, the damage width");
    let (offset, pdof, scrape) = source::damage_values(f);
    let stiffness_source = stiffness_source(f);
    let stiffness = stiffness(f, face, (mass, width, length), lookup);

    // The damage on its face, its crush within the vehicle and its force
    // from the damaged side.
    let outline = source::Outline { length, width };
    source::placement_rule(f, &face, &outline, &l, &offset);
    if let (Ok(face), Ok((depths, n))) = (face, crush) {
        source::depth_rule(f, face, &depths[..n], &outline);
    }
    if let (Ok(face), Ok(Some(p))) = (face, pdof) {
        let _ = source::pdof_rule(f, p, face.normal(), face.name());
    }
    let (face, (crush, points), width, offset, pdof, scrape, stiffness) =
        all!(face, crush, l, offset, pdof, scrape, stiffness)?;
    Ok(DamageIn {
        face,
        width,
        crush,
        points,
        offset,
        pdof,
        scrape,
        stiffness,
        stiffness_source,
    })
}

/// The approach courses: given, or, in a row without site data, derived so
/// that the two estimated forces are opposed (vehicle 1's course 0 when
/// neither is given).
///
/// Formula: the force on vehicle i points along ψ_i + PDOF_i + 180° in
/// space; opposed forces: ψ_u = ψ_k + PDOF_k − PDOF_u + 180°, ν = ψ + β.
fn courses<F: Flat>(f: &mut F, vehicles: [&Read<VehicleIn, F>; 2]) -> Read<[f64; 2], F> {
    let given = [0, 1].map(|v| {
        f.select(v);
        f.number(Key::ApproachCourse, Interval::ANY)
    });
    let site = (0..2).any(|v| {
        f.select(v);
        any(f, SITE_KEYS)
    });
    if site {
        let mut out = [0.0; 2];
        let mut failed = None;
        for v in 0..2 {
            match given[v] {
                Ok(Some(x)) => out[v] = x,
                Ok(None) => {
                    f.select(v);
                    failed = Some(f.missing(
                        Key::ApproachCourse,
                        "direction of travel at impact (the row has site data)",
                    ));
                }
                Err(e) => failed = Some(e),
            }
        }
        return failed.map_or(Ok(out), Err);
    }
    let [first, second] = given;
    let out = [first?, second?];
    if let [Some(a), Some(b)] = out {
        return Ok([a, b]);
    }
    // Derive the missing one (vehicle 2's when neither is given).
    let (known, unknown) = match out {
        [None, Some(_)] => (1, 0),
        _ => (0, 1),
    };
    let known_course = out[known].unwrap_or(0.0);
    let (vk, vu) = (vehicles[known].as_ref(), vehicles[unknown].as_ref());
    let (vk, vu) = (vk.map_err(|e| *e)?, vu.map_err(|e| *e)?); // their own errors are reported
    let (Some(dk), Some(du)) = (&vk.damage, &vu.damage) else {
        f.select(unknown);
        return Err(f.missing(
            Key::ApproachCourse,
            "direction of travel at impact (it is derived only when both vehicles have damage and the row has no site data)",
        ));
    };
    let pdof = |d: &DamageIn| d.pdof.unwrap_or_else(|| d.face.normal());
    let heading = known_course - vk.sideslip + pdof(dk) - pdof(du) + PI;
    let mut both = [0.0; 2];
    both[known] = known_course;
    both[unknown] = crash_core::angle::wrap(heading + vu.sideslip);
    Ok(both)
}

/// Spare crush-profile storage of a reused case, so that an input without
/// damage does not drop the vectors of the next input with damage.
#[derive(Default)]
pub struct Spare {
    profiles: [Option<CrushProfile>; 2],
}

/// A case to be filled by [`case`] input after input.
pub fn blank_case(units: UnitSystem) -> Case {
    let vehicle = || Vehicle::new(String::new(), Body::default(), 0.0);
    Case {
        units,
        ..Case::new([vehicle(), vehicle()], Mode::Revised)
    }
}

/// Check the flat input `f` and fill `case` with it: `true` when it keeps
/// every rule, else `false` with its errors reported by `f`. `units` are
/// the input's; `mode` is the default for when the input gives none
/// (`Key::Mode`); `lookup` finds a vehicle's NHTSA tests for an intercept.
/// `case` must come from [`blank_case`] (or a previous call): every field
/// is overwritten.
pub fn case<F: Flat>(
    f: &mut F,
    units: UnitSystem,
    mode: Mode,
    lookup: &impl Fn(&str, f64) -> Result<Stiffness, String>,
    case: &mut Case,
    spare: &mut Spare,
) -> bool {
    let mode = f.word::<Mode>(Key::Mode).map(|m| m.unwrap_or(mode));
    f.select(0);
    let first = vehicle(f, lookup);
    f.select(1);
    let second = vehicle(f, lookup);
    // By reference: a vehicle moved (into an array, out of it) is a copy of it.
    let vehicles = [&first, &second];
    let courses = courses(f, vehicles);
    if f.reported() {
        return false;
    }
    let (Ok(mode), Ok(courses), [Ok(v1), Ok(v2)]) = (mode, courses, vehicles) else {
        return false;
    };
    case.units = units;
    case.mode = mode;
    for (i, (given, course)) in [v1, v2].into_iter().zip(courses).enumerate() {
        f.select(i);
        let v = &mut case.vehicles[i];
        // The name's and the damage's storage are kept for the next input.
        let mut name = std::mem::take(&mut v.name);
        name.clear();
        match f.text(Key::Name) {
            Some(text) => name.push_str(text),
            // "Vehicle 1", "Vehicle 2": no formatting machinery a row.
            None => name.push_str(["Vehicle 1", "Vehicle 2"][i]),
        }
        // The crush profile's storage is kept for the next input with damage.
        let kept = v.damage.take().map(|d| d.profile).or_else(|| spare.profiles[i].take());
        // Field by field, in place: a whole new vehicle would be copied in.
        let b = given.body;
        v.name = name;
        v.body.mass = b.mass;
        v.body.front_axle = b.front_axle;
        v.body.rear_axle = b.rear_axle;
        v.body.yaw_radius = b.yaw_radius;
        v.body.length = b.length;
        v.body.width = b.width;
        v.body.front_overhang = b.front_overhang;
        v.approach_course = course;
        v.approach_sideslip = given.sideslip;
        v.approach_yaw_rate = 0.0;
        v.separation_course = given.separation_course;
        v.separation_speed = given.separation_speed;
        v.separation_yaw_rate = given.separation_yaw_rate;
        v.trajectory = given.trajectory.clone();
        v.stopped = false;
        v.fixed = false;
        v.recorder = given.recorder;
        let Some(d) = &given.damage else {
            spare.profiles[i] = kept;
            continue;
        };
        let mut profile = match kept {
            Some(p) => p,
            None => CrushProfile::unmeasured(0.0).expect("0 is a width"),
        };
        // Checked above: 2, 4 or 6 depths ≥ 0 over a width > 0.
        if profile.refill_even(d.width, &d.crush[..d.points]).is_err() {
            return false;
        }
        v.damage = Some(Damage {
            face: d.face,
            profile,
            offset: d.offset,
            pdof: d.pdof,
            stiffness: d.stiffness,
            scrape: d.scrape,
            corner: None,
            stiffness_source: d.stiffness_source,
        });
    }
    // The model-error priors follow the stiffness sources and the courses,
    // as a case file's do.
    case.options.agreement = crash_core::agreement::AgreementOptions::defaults_for(&case.vehicles, case.together);
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use crash_core::units::Dimension;

    /// A flat source of SI numbers and words by (vehicle, key) that lists
    /// its errors as "v1 Key: rule".
    #[derive(Default)]
    struct Plain {
        numbers: Vec<(usize, Key, f64)>,
        texts: Vec<(usize, Key, &'static str)>,
        v: usize,
        errors: Vec<String>,
    }

    impl Plain {
        /// Two vehicles with damage and no site data: a damage-only row.
        fn damage_only() -> Plain {
            let mut p = Plain::default();
            for v in 0..2 {
                let body = [
                    (Key::Mass, 1500.0),
                    (Key::FrontAxle, 1.1),
                    (Key::RearAxle, 1.5),
                    (Key::YawRadius, 1.3),
                    (Key::Length, 4.6),
                    (Key::Width, 1.8),
                    (Key::FrontOverhang, 0.9),
                    (Key::DamageWidth, 1.5),
                    (Key::Crush(0), 0.2),
                    (Key::Crush(1), 0.3),
                    (Key::StiffnessA, 35_000.0),
                    (Key::StiffnessB, 1.0e6),
                ];
                p.numbers.extend(body.iter().map(|&(k, x)| (v, k, x)));
                p.texts.push((v, Key::Face, "front"));
            }
            p
        }

        fn set(&mut self, v: usize, key: Key, x: Option<f64>) {
            self.numbers.retain(|(w, k, _)| !(*w == v && *k == key));
            if let Some(x) = x {
                self.numbers.push((v, key, x));
            }
        }

        fn build(&mut self) -> Option<Case> {
            let mut case = blank_case(UnitSystem::Metric);
            let lookup = |_: &str, _: f64| Err("no tests here".to_string());
            let built = super::case(
                self,
                UnitSystem::Metric,
                Mode::Revised,
                &lookup,
                &mut case,
                &mut Spare::default(),
            );
            built.then_some(case)
        }
    }

    impl Fields for Plain {
        type Reported = ();
        fn number(&mut self, key: Key, range: Interval) -> Result<Option<f64>, ()> {
            let found = self.numbers.iter().find(|(v, k, _)| *v == self.v && *k == key);
            match found {
                None => Ok(None),
                Some(&(_, _, x)) if range.contains(x) => Ok(Some(x)),
                Some(_) => {
                    self.broken(key, range.describe(), Fault::OutOfRange);
                    Err(())
                }
            }
        }
        fn missing(&mut self, key: Key, what: &str) {
            self.errors.push(format!("v{} {key:?}: missing ({what})", self.v + 1));
        }
        fn word<T: crash_core::rules::Word>(&mut self, key: Key) -> Result<Option<T>, ()> {
            let v = self.v;
            Ok(self
                .texts
                .iter()
                .find(|(w, k, _)| *w == v && *k == key)
                .and_then(|(_, _, t)| T::from_word(t)))
        }
        fn alternatives(&self, words: &[&str]) -> String {
            words.join(" | ")
        }
        fn missing_with_damage(&mut self, key: Key, what: &str) {
            self.missing(key, what)
        }
        fn broken(&mut self, key: Key, rule: String, _: Fault) {
            self.errors.push(format!("v{} {key:?}: {rule}", self.v + 1));
        }
        fn show(&self, si: f64, _: Dimension) -> String {
            format!("{si} m")
        }
    }

    impl Flat for Plain {
        fn select(&mut self, v: usize) {
            self.v = v;
        }
        fn given(&self, key: Key) -> bool {
            self.numbers.iter().any(|(v, k, _)| *v == self.v && *k == key)
                || self.texts.iter().any(|(v, k, _)| *v == self.v && *k == key)
        }
        fn unreadable(&self, _: Key) -> Option<()> {
            None
        }
        fn text(&self, key: Key) -> Option<&str> {
            self.texts
                .iter()
                .find(|(v, k, _)| *v == self.v && *k == key)
                .map(|(_, _, t)| *t)
        }
        fn label(&self, key: Key) -> String {
            format!("v{} {key:?}", self.v + 1)
        }
        fn reported(&self) -> bool {
            !self.errors.is_empty()
        }
    }

    #[test]
    fn a_damage_only_input_gets_opposed_courses() {
        let case = Plain::damage_only().build().expect("valid");
        // Both frontal, PDOF 0: vehicle 2 heads the other way.
        assert!(case.vehicles[0].approach_course.abs() < 1e-12);
        assert!((case.vehicles[1].approach_course.abs() - PI).abs() < 1e-12);
        assert_eq!(case.vehicles[1].name, "Vehicle 2");
        let d = case.vehicles[0].damage.as_ref().expect("damage");
        assert_eq!(d.stiffness_source, StiffnessSource::Given);
    }

    #[test]
    fn crush_points_have_no_gaps_and_come_in_2_4_or_6() {
        let mut p = Plain::damage_only();
        p.set(0, Key::Crush(1), None);
        p.set(0, Key::Crush(2), Some(0.1));
        assert!(p.build().is_none());
        assert_eq!(
            p.errors,
            ["v1 Crush(1): blank before v1 Crush(2) is given: a gap in the crush profile (give C1 … Cn without gaps; 0 is a measured depth)"]
        );
        let mut p = Plain::damage_only();
        p.set(1, Key::Crush(2), Some(0.1));
        assert!(p.build().is_none());
        assert_eq!(
            p.errors,
            ["v2 Crush(2): 3 crush points: give 2, 4 or 6 (C1 … Cn, equally spaced across the damage width)"]
        );
    }

    #[test]
    fn site_data_needs_both_courses() {
        let mut p = Plain::damage_only();
        p.set(0, Key::SeparationCourse, Some(0.5));
        assert!(p.build().is_none());
        assert_eq!(p.errors.len(), 2, "{:?}", p.errors);
        assert!(p.errors[0].starts_with("v1 ApproachCourse: missing (direction of travel at impact"));
    }

    #[test]
    fn one_form_of_the_stiffness() {
        let mut p = Plain::damage_only();
        p.texts.push((0, Key::Class, "3"));
        assert!(p.build().is_none());
        assert_eq!(
            p.errors,
            ["v1 Class: give one form of the stiffness: A and B (G optional), or class, or nhtsa_vehicle"]
        );
    }
}
