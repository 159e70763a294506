//! One builder of a [`crash_core::case::Case`]'s shared parts for every
//! input: the rules a case file and a batch row both give are written once
//! here, over a field source ([`Fields`]) that each input implements.
//!
//! A case file is a parsed tree read with field paths, units and defaults
//! (`vehicle[1].trajectory.spin_distance`); a batch row (`crash-batch`) is a
//! line of bytes read column by column, its numbers parsed straight from
//! the bytes. Both read through [`Fields`] and call the functions below,
//! which check each rule and report a broken one at the [`Key`] it is
//! about; the source names the key (a path or a column), shows its value
//! and words the report as its users know it. The batch covers a subset of
//! the keys (its own column set); what it shares is built here and nowhere
//! else.

use crash_core::case::{Face, Stiffness};
use crash_core::rules::{Interval, FACE_ALLOWANCE};
use crash_core::stiffness::square_completing_G;
use crash_core::units::{Dimension, LengthKind};
use crash_stiffness::dataset::check_intercept;
use crash_stiffness::derive::DEFAULT_INTERCEPT;

/// A field that the shared rules read or report, named as a case file
/// names it (the batch maps each to its column).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Key {
    /// `front_axle`: a, mass centre to front axle.
    FrontAxle,
    /// `rear_axle`: b, mass centre to rear axle.
    RearAxle,
    /// `length`: overall length.
    Length,
    /// `width`: overall width.
    Width,
    /// `front_overhang`: front axle to front face.
    FrontOverhang,
    /// `trajectory.spin_angle`: ψ_s.
    SpinAngle,
    /// `trajectory.spin_distance`: s_s.
    SpinDistance,
    /// `trajectory.final_distance`: s_f.
    FinalDistance,
    /// `damage.width`: L (a case file may give it as `segments`).
    DamageWidth,
    /// `damage.offset`: D.
    Offset,
    /// `separation_speed`: U_s given directly.
    SeparationSpeed,
    /// `separation_yaw_rate`: ψ̇_s given directly.
    SeparationYawRate,
    /// `damage.pdof`: the estimated PDOF.
    Pdof,
    /// `damage.scrape`: s_v.
    Scrape,
    /// `damage.crush[k + 1]`: crush depth C_k (0-based here).
    Crush(usize),
    /// `damage.stiffness.A`.
    StiffnessA,
    /// `damage.stiffness.B`.
    StiffnessB,
    /// `damage.stiffness.G`.
    StiffnessG,
    /// `damage.stiffness.intercept` of the NHTSA vehicle form: the assumed
    /// intercept of its tests.
    TestsIntercept,
    /// `trajectory.friction`: μ.
    Friction,
    /// `trajectory.braking`: θ.
    Braking,
    /// `damage.face`.
    Face,
    /// `damage.stiffness.class`: a CRASH3 size class.
    Class,
    /// `damage.stiffness.vehicle`: the vehicle whose NHTSA tests give A, B.
    TestsVehicle,
    /// `damage.stiffness`: the stiffness as a whole, in whichever form.
    Stiffness,
    /// `weight` or `mass`.
    Mass,
    /// `yaw_radius`: k, the yaw radius of gyration.
    YawRadius,
    /// `approach_course`: ν_o.
    ApproachCourse,
    /// `approach_sideslip`: β_o.
    ApproachSideslip,
    /// `separation_course`: ν_s.
    SeparationCourse,
    /// `name`: the vehicle's name.
    Name,
    /// `mode`: the case's mode word (not a vehicle's).
    Mode,
    /// `edr.speed`: the recorder's pre-crash speed.
    EdrSpeed,
    /// `edr.time_before_impact`: when the speed was recorded.
    EdrTime,
    /// `edr.deceleration`: the braking (in g) between then and impact.
    EdrDeceleration,
    /// `edr.impact_speed`: the recorder's speed at impact, given directly.
    EdrImpactSpeed,
    /// `edr.delta_v_longitudinal`: the maximum longitudinal delta-V.
    EdrLongitudinal,
    /// `edr.delta_v_lateral`: the maximum lateral delta-V.
    EdrLateral,
    /// `edr.window`: the delta-V recording window.
    EdrWindow,
    /// `edr.records_lateral`: whether the recorder records a lateral delta-V.
    EdrRecordsLateral,
    /// `edr.complete`: whether the event was recorded complete.
    EdrComplete,
    /// `edr`: the recorder as a whole.
    Edr,
}

/// How many keys a vehicle gives in columns of its own in a flat input
/// (a batch row): the range of [`Key::column`].
pub const COLUMNS: usize = 44;

impl Key {
    /// The index, 0 to [`COLUMNS`] − 1, of a key that a flat input (a batch
    /// row) gives in a column of the vehicle's own (C1 … C6 for the crush);
    /// `None` for the keys that are not a column: the stiffness and the
    /// recorder as a whole, the case's mode, a crush point past C6.
    #[inline]
    pub const fn column(self) -> Option<usize> {
        Some(match self {
            Key::Name => 0,
            Key::Mass => 1,
            Key::FrontAxle => 2,
            Key::RearAxle => 3,
            Key::YawRadius => 4,
            Key::Length => 5,
            Key::Width => 6,
            Key::FrontOverhang => 7,
            Key::ApproachCourse => 8,
            Key::ApproachSideslip => 9,
            Key::SeparationCourse => 10,
            Key::SeparationSpeed => 11,
            Key::SeparationYawRate => 12,
            Key::SpinAngle => 13,
            Key::SpinDistance => 14,
            Key::FinalDistance => 15,
            Key::Friction => 16,
            Key::Braking => 17,
            Key::Face => 18,
            Key::DamageWidth => 19,
            Key::Offset => 20,
            Key::Pdof => 21,
            Key::Scrape => 22,
            Key::Crush(k) if k < 6 => 23 + k,
            Key::StiffnessA => 29,
            Key::StiffnessB => 30,
            Key::StiffnessG => 31,
            Key::Class => 32,
            Key::TestsVehicle => 33,
            Key::TestsIntercept => 34,
            Key::EdrSpeed => 35,
            Key::EdrTime => 36,
            Key::EdrDeceleration => 37,
            Key::EdrImpactSpeed => 38,
            Key::EdrLongitudinal => 39,
            Key::EdrLateral => 40,
            Key::EdrWindow => 41,
            Key::EdrRecordsLateral => 42,
            Key::EdrComplete => 43,
            Key::Crush(_) | Key::Stiffness | Key::Edr | Key::Mode => return None,
        })
    }

    /// The dimension of the key's value, and for a length whether it lies
    /// on the ground or on the vehicle.
    pub fn dimension(self) -> (Dimension, LengthKind) {
        use Dimension::{Angle, Length};
        use LengthKind::{Ground, Vehicle};
        match self {
            Key::SpinAngle | Key::Pdof | Key::ApproachCourse | Key::ApproachSideslip | Key::SeparationCourse => {
                (Angle, Vehicle)
            }
            Key::Mass => (Dimension::Mass, Vehicle),
            Key::SpinDistance | Key::FinalDistance => (Length, Ground),
            Key::SeparationSpeed | Key::TestsIntercept => (Dimension::Speed, Vehicle),
            Key::SeparationYawRate => (Dimension::YawRate, Vehicle),
            Key::EdrSpeed | Key::EdrImpactSpeed | Key::EdrLongitudinal | Key::EdrLateral => (Dimension::Speed, Vehicle),
            Key::EdrTime | Key::EdrWindow => (Dimension::Time, Vehicle),
            Key::EdrDeceleration | Key::EdrRecordsLateral | Key::EdrComplete | Key::Edr => (Dimension::Ratio, Vehicle),
            Key::StiffnessA => (Dimension::ForcePerLength, Vehicle),
            Key::StiffnessB => (Dimension::ForcePerArea, Vehicle),
            Key::StiffnessG => (Dimension::Force, Vehicle),
            Key::Friction
            | Key::Braking
            | Key::Face
            | Key::Class
            | Key::TestsVehicle
            | Key::Stiffness
            | Key::Name
            | Key::Mode => (Dimension::Ratio, Vehicle),
            _ => (Length, Vehicle),
        }
    }
}

/// What kind of rule a value broke (the batch counts failed rows by it; a
/// case file does not need it).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Fault {
    /// Given, but out of its range.
    OutOfRange,
    /// Inconsistent with another value of the same input.
    Inconsistent,
    /// A name that the bundled data do not know.
    Unknown,
    /// Given together with another value that it excludes.
    Conflict,
    /// Not one of the words (or numbers) the key takes.
    UnknownWord,
}

/// A source of fields: a parsed case file, or a batch row.
///
/// Every method that reports returns the source's proof that the error is
/// recorded (`Self::Reported`); a rule that fails returns it so that the
/// caller keeps going and collects every error of the input.
///
/// # Examples
///
/// A source of plain SI numbers by key that lists its errors, read by the
/// run-out's rules:
///
/// ```
/// use crash_case::source::{self, Fault, Fields, Key};
/// use crash_core::rules::{Interval, Word};
/// use crash_core::units::Dimension;
///
/// struct Plain {
///     values: Vec<(Key, f64)>,
///     errors: Vec<String>,
/// }
///
/// impl Fields for Plain {
///     type Reported = ();
///     fn number(&mut self, key: Key, range: Interval) -> Result<Option<f64>, ()> {
///         match self.values.iter().find(|(k, _)| *k == key) {
///             None => Ok(None),
///             Some(&(_, x)) if range.contains(x) => Ok(Some(x)),
///             Some(_) => Err(self.errors.push(format!("{key:?}: {}", range.describe()))),
///         }
///     }
///     fn word<T: Word>(&mut self, _: Key) -> Result<Option<T>, ()> {
///         Ok(None)
///     }
///     fn alternatives(&self, words: &[&str]) -> String {
///         words.join(" | ")
///     }
///     fn missing(&mut self, key: Key, what: &str) {
///         self.errors.push(format!("{key:?}: missing ({what})"))
///     }
///     fn missing_with_damage(&mut self, key: Key, what: &str) {
///         self.missing(key, what)
///     }
///     fn broken(&mut self, key: Key, rule: String, _: Fault) {
///         self.errors.push(format!("{key:?}: {rule}"))
///     }
///     fn show(&self, si: f64, _: Dimension) -> String {
///         format!("{si} m")
///     }
/// }
///
/// // A spin of 90° (1.57 rad) with no spin distance breaks the run-out's rule.
/// let values = vec![(Key::SpinAngle, 1.57), (Key::SpinDistance, 0.0)];
/// let mut input = Plain { values, errors: Vec::new() };
/// let (psi, s_s, s_f) = source::run_out(&mut input, "travel while spinning");
/// assert_eq!((psi, s_s, s_f), (Ok(1.57), Ok(0.0), Ok(0.0)));
/// assert_eq!(input.errors, ["SpinDistance: a spin needs a spin distance > 0"]);
///
/// // A friction out of its range, and a missing face.
/// let mut input = Plain { values: vec![(Key::Friction, 2.5)], errors: Vec::new() };
/// assert!(source::friction(&mut input).is_err());
/// assert!(source::face(&mut input).is_err());
/// assert_eq!(
///     input.errors,
///     [
///         "Friction: must be > 0 and ≤ 2",
///         "Face: missing (the damaged face: front | rear | left | right)"
///     ]
/// );
/// ```
pub trait Fields {
    /// Proof that an error has been recorded.
    type Reported: Copy;

    /// The SI value of `key`, checked against `range`; `None` when not
    /// given. A value that cannot be read or is out of range is reported
    /// by the source.
    fn number(&mut self, key: Key, range: Interval) -> Result<Option<f64>, Self::Reported>;

    /// Report that `key` is required and missing; `what` says what it is
    /// (the source may add its unit or where it belongs).
    fn missing(&mut self, key: Key, what: &str) -> Self::Reported;

    /// The value of `key` as one of the words of `T` (letter case
    /// ignored); `None` when not given. A word that is not one of them is
    /// reported by the source, in its words.
    fn word<T: crash_core::rules::Word>(&mut self, key: Key) -> Result<Option<T>, Self::Reported>;

    /// Words listed as alternatives, as the source writes them:
    /// `"front", "rear", "left" or "right"` or `front, rear, left or right`.
    fn alternatives(&self, words: &[&str]) -> String;

    /// Report that `key`, a part of the vehicle's outline, is missing
    /// although the vehicle has damage (which needs it to place the damage
    /// on a face).
    fn missing_with_damage(&mut self, key: Key, what: &str) -> Self::Reported;

    /// Report that the value at `key` breaks `rule`.
    fn broken(&mut self, key: Key, rule: String, fault: Fault) -> Self::Reported;

    /// A value (SI) written for a message, in the input's units: "140 in".
    fn show(&self, si: f64, dim: Dimension) -> String;

    /// A number with a default for when it is not given.
    fn number_or(&mut self, key: Key, range: Interval, default: f64) -> Result<f64, Self::Reported> {
        self.number(key, range).map(|x| x.unwrap_or(default))
    }

    /// A required number.
    fn required(&mut self, key: Key, range: Interval, what: &str) -> Result<f64, Self::Reported> {
        match self.number(key, range)? {
            Some(x) => Ok(x),
            None => Err(self.missing(key, what)),
        }
    }
}

/// A value, or the proof that its error is recorded.
pub type Read<T, F> = Result<T, <F as Fields>::Reported>;

/// a and b, mass centre to the front and rear axles: required, > 0.
#[inline]
pub fn axles<F: Fields>(f: &mut F) -> (Read<f64, F>, Read<f64, F>) {
    let a = f.required(Key::FrontAxle, Interval::POSITIVE, "a, mass centre to front axle");
    let b = f.required(Key::RearAxle, Interval::POSITIVE, "b, mass centre to rear axle");
    (a, b)
}

/// Overall length and width (> 0) and front overhang (≥ 0): optional, but
/// needed when the vehicle has damage; the body longer than its overhang
/// and axles ([`outline_rule`]).
#[allow(clippy::type_complexity)] // three values, each read or reported
#[inline]
pub fn outline<F: Fields>(
    f: &mut F,
    has_damage: bool,
    axles: (&Read<f64, F>, &Read<f64, F>),
) -> (Read<Option<f64>, F>, Read<Option<f64>, F>, Read<Option<f64>, F>) {
    let mut part = |key: Key, range: Interval, what: &str| match f.number(key, range) {
        Ok(None) if has_damage => Err(f.missing_with_damage(key, what)),
        other => other,
    };
    let length = part(Key::Length, Interval::POSITIVE, "overall length");
    let width = part(Key::Width, Interval::POSITIVE, "overall width");
    let overhang = part(Key::FrontOverhang, Interval::NON_NEGATIVE, "front axle to front face");
    outline_rule(f, &length, axles, &overhang);
    (length, width, overhang)
}

/// U_s (≥ 0) and ψ̇_s given directly, both optional.
#[inline]
pub fn separation<F: Fields>(f: &mut F) -> (Read<Option<f64>, F>, Read<Option<f64>, F>) {
    let speed = f.number(Key::SeparationSpeed, Interval::NON_NEGATIVE);
    let yaw_rate = f.number(Key::SeparationYawRate, Interval::ANY);
    (speed, yaw_rate)
}

/// The damage's offset D (default 0), estimated PDOF (optional, wrapped to
/// (−180°, 180°]) and scrape s_v (≥ 0, default 0).
#[allow(clippy::type_complexity)] // three values, each read or reported
#[inline]
pub fn damage_values<F: Fields>(f: &mut F) -> (Read<f64, F>, Read<Option<f64>, F>, Read<f64, F>) {
    let offset = f.number_or(Key::Offset, Interval::ANY, 0.0);
    let pdof = f.number(Key::Pdof, Interval::ANY).map(|p| p.map(wrap_angle));
    let scrape = f.number_or(Key::Scrape, Interval::NON_NEGATIVE, 0.0);
    (offset, pdof, scrape)
}

/// An angle wrapped to (−π, π] by whole turns
/// ([`crash_core::angle::wrap_euclid`]).
pub fn wrap_angle(x: f64) -> f64 {
    crash_core::angle::wrap_euclid(x)
}

/// Campbell's A, B (required, > 0) and G (≥ 0, default the
/// square-completing A²/(2B), as CRASH3 took it).
#[allow(non_snake_case)]
#[inline]
pub fn campbell<F: Fields>(f: &mut F) -> Read<Stiffness, F> {
    let A = f.required(Key::StiffnessA, Interval::POSITIVE, "threshold force per unit width");
    let B = f.required(Key::StiffnessB, Interval::POSITIVE, "stiffness per unit width");
    let G = f.number(Key::StiffnessG, Interval::NON_NEGATIVE);
    let (A, B, G) = (A?, B?, G?);
    Ok(Stiffness {
        A,
        B,
        G: G.unwrap_or_else(|| square_completing_G(A, B)),
    })
}

/// The intercept assumed for a vehicle's NHTSA tests: ≥ 0, default
/// [`DEFAULT_INTERCEPT`], within what the tests can be derived for
/// (`crash_stiffness::dataset::check_intercept`).
#[inline]
pub fn tests_intercept<F: Fields>(f: &mut F) -> Read<f64, F> {
    let x = f.number_or(Key::TestsIntercept, Interval::NON_NEGATIVE, DEFAULT_INTERCEPT)?;
    match check_intercept(x) {
        Ok(()) => Ok(x),
        Err(e) => Err(f.broken(Key::TestsIntercept, e.to_string(), Fault::OutOfRange)),
    }
}

/// μ of a run-out given as one number: 0 < μ ≤ 2 (`crash_core::rules::FRICTION`).
#[inline]
pub fn friction<F: Fields>(f: &mut F) -> Read<Option<f64>, F> {
    f.number(Key::Friction, crash_core::rules::FRICTION)
}

/// What μ is, for the message when it is missing.
pub const FRICTION_WHAT: &str = "tyre-road friction μ, about 0.7 on dry asphalt";

/// θ given as one number: 0 ≤ θ ≤ 1 (`crash_core::rules::FRACTION`).
#[inline]
pub fn braking<F: Fields>(f: &mut F) -> Read<Option<f64>, F> {
    f.number(Key::Braking, crash_core::rules::FRACTION)
}

/// The damaged face: required, one of its words.
#[inline]
pub fn face<F: Fields>(f: &mut F) -> Read<Face, F> {
    use crash_core::rules::Word;
    match f.word::<Face>(Key::Face)? {
        Some(face) => Ok(face),
        None => {
            let what = format!("the damaged face: {}", f.alternatives(&Face::words()));
            Err(f.missing(Key::Face, &what))
        }
    }
}

/// A, B, G of CRASH3 size class `class` (1 to 5, Table 1) on `face`,
/// through eq. 3.1 with the vehicle's `mass` and the test width `width`
/// (`crash_stiffness::classes::class_stiffness`); its error at the class.
/// Units: kg, m; returns N/m, N/m², N.
pub fn class_line<F: Fields>(f: &mut F, class: u8, face: Face, mass: f64, width: f64) -> Read<Stiffness, F> {
    use crash_stiffness::classes::{class_stiffness, ClassFace};
    class_stiffness(class, ClassFace::of(face), mass, width)
        .map_err(|e| f.broken(Key::Class, e.to_string(), Fault::OutOfRange))
}

/// The mean A, B (G = A²/2B) of the NHTSA tests of the vehicle `query`
/// derived for `intercept`, as `lookup` finds them (a source may remember
/// them), or why not, reported at the vehicle: the tests are full-width
/// frontal, so the front face only.
pub fn vehicle_tests<F: Fields>(
    f: &mut F,
    query: &str,
    intercept: f64,
    face: Face,
    lookup: impl FnOnce(&str, f64) -> Result<Stiffness, String>,
) -> Read<Stiffness, F> {
    if face != Face::Front {
        let rule = format!(
            "the NHTSA tests are full-width frontal: they give the front face only; this damage is on the {} face",
            face.name()
        );
        return Err(f.broken(Key::TestsVehicle, rule, Fault::Inconsistent));
    }
    lookup(query, intercept).map_err(|e| f.broken(Key::TestsVehicle, e, Fault::Unknown))
}

/// The stiffness found, each of A, B and G finite, or reported at the
/// stiffness.
#[inline]
pub fn finite_stiffness<F: Fields>(f: &mut F, s: Stiffness) -> Read<Stiffness, F> {
    if [s.A, s.B, s.G].iter().all(|x| x.is_finite()) {
        Ok(s)
    } else {
        Err(f.broken(Key::Stiffness, "gives A, B or G out of range".into(), Fault::OutOfRange))
    }
}

/// The mean A and B of a vehicle's bundled NHTSA tests (G = A²/2B), as a
/// case file's `stiffness = { vehicle = "…" }` gives them, or why not.
pub fn nhtsa_lookup(query: &str, intercept: f64) -> Result<Stiffness, String> {
    use crash_stiffness::dataset::Dataset;
    let dataset = Dataset::nhtsa(intercept).map_err(|e| e.to_string())?;
    tests_of(&dataset, query)
}

/// The mean A and B (G = A²/2B) of the tests of the vehicle `query` in a
/// dataset already derived for an intercept, or why not (a source that
/// remembers the datasets calls this; [`nhtsa_lookup`] derives one).
pub fn tests_of(dataset: &crash_stiffness::dataset::Dataset, query: &str) -> Result<Stiffness, String> {
    match dataset
        .resolve(query)
        .map(|v| v.summary.map(|sum| sum.case_stiffness()))
    {
        Ok(Some(stiffness)) => Ok(stiffness),
        Ok(None) => Err("has no usable NHTSA test".into()),
        Err(e) => Err(e.to_string()),
    }
}

/// A number read (SI) as every input takes it: finite, and an angle
/// (`angle`) within ±[`MAX_TURNS`](crash_core::rules::MAX_TURNS) turns; the
/// rule it breaks otherwise.
#[inline]
pub fn value_rule(si: f64, angle: bool) -> Result<f64, String> {
    use crash_core::rules::MAX_TURNS;
    if !si.is_finite() {
        Err("too large".to_string())
    } else if angle && si.abs() > MAX_TURNS * std::f64::consts::TAU {
        Err(format!("an angle beyond ±{MAX_TURNS} turns is not meaningful"))
    } else {
        Ok(si)
    }
}

/// The body must be longer than its front overhang and wheelbase:
/// reported at `length` when it is not.
///
/// Formula: length > front_overhang + a + b.
/// Units: m.
#[inline]
pub fn outline_rule<F: Fields>(
    f: &mut F,
    length: &Read<Option<f64>, F>,
    (a, b): (&Read<f64, F>, &Read<f64, F>),
    overhang: &Read<Option<f64>, F>,
) {
    if let (Ok(Some(l)), Ok(a), Ok(b), Ok(o)) = (length, a, b, overhang) {
        let body = o.unwrap_or(0.0) + a + b;
        if body >= *l {
            let rule = format!(
                "must exceed front_overhang + front_axle + rear_axle = {}",
                f.show(body, Dimension::Length)
            );
            f.broken(Key::Length, rule, Fault::Inconsistent);
        }
    }
}

/// ψ_s, s_s and s_f of a run-out given by its keys: ψ_s default 0, s_s
/// required (≥ 0; > 0 with a spin), s_f ≥ 0 default 0. `what` says what s_s
/// is when it is missing.
#[inline]
pub fn run_out<F: Fields>(f: &mut F, what: &str) -> (Read<f64, F>, Read<f64, F>, Read<f64, F>) {
    let spin_angle = f.number_or(Key::SpinAngle, Interval::ANY, 0.0);
    let spin_distance = f.required(Key::SpinDistance, Interval::NON_NEGATIVE, what);
    let final_distance = f.number_or(Key::FinalDistance, Interval::NON_NEGATIVE, 0.0);
    if let (Ok(psi), Ok(s)) = (spin_angle, spin_distance) {
        if psi.abs() > 0.0 && s <= 0.0 {
            f.broken(
                Key::SpinDistance,
                "a spin needs a spin distance > 0".into(),
                Fault::Inconsistent,
            );
        }
    }
    (spin_angle, spin_distance, final_distance)
}

/// The outline of a vehicle a damage lies on (SI), as read.
pub struct Outline<R> {
    /// Overall length (0 when not given).
    pub length: Result<f64, R>,
    /// Overall width (0 when not given).
    pub width: Result<f64, R>,
}

/// The damage must fit on its face: L no wider than the face, and
/// |D| + L/2 within half of it (each with [`FACE_ALLOWANCE`]); reported at
/// the damage width or at the offset.
#[inline]
pub fn placement_rule<F: Fields>(
    f: &mut F,
    face: &Read<Face, F>,
    body: &Outline<F::Reported>,
    width: &Read<f64, F>,
    offset: &Read<f64, F>,
) {
    let face_size = face.as_ref().map_err(|e| *e).and_then(|face| match face {
        Face::Front | Face::Rear => body.width,
        Face::Left | Face::Right => body.length,
    });
    let (Ok(face), Ok(size), Ok(l), Ok(d)) = (face, face_size, width, offset) else {
        return;
    };
    let (size_key, along) = match face {
        Face::Front | Face::Rear => ("width", "width"),
        Face::Left | Face::Right => ("length", "length"),
    };
    if *l > size * FACE_ALLOWANCE {
        let rule = format!(
            "the damage is wider than the {} face: vehicle {size_key} is {}",
            face.name(),
            f.show(size, Dimension::Length)
        );
        f.broken(Key::DamageWidth, rule, Fault::Inconsistent);
    } else if d.abs() + l / 2.0 > size / 2.0 * FACE_ALLOWANCE {
        let rule = format!(
            "the damage reaches past the end of the {} face: |offset| + width/2 = {} exceeds half the vehicle {along} ({})",
            face.name(),
            f.show(d.abs() + l / 2.0, Dimension::Length),
            f.show(size / 2.0, Dimension::Length)
        );
        f.broken(Key::Offset, rule, Fault::Inconsistent);
    }
}

/// Crush cannot be deeper than the vehicle: its length for the front and
/// rear faces, its width for the sides; reported at the first depth that is.
#[inline]
pub fn depth_rule<F: Fields>(f: &mut F, face: Face, crush: &[f64], body: &Outline<F::Reported>) {
    let (depth, what) = match face {
        Face::Front | Face::Rear => (&body.length, "length"),
        Face::Left | Face::Right => (&body.width, "width"),
    };
    let Ok(depth) = *depth else { return };
    if depth <= 0.0 {
        return;
    }
    if let Some(k) = crush.iter().position(|&c| c >= depth) {
        let rule = format!(
            "deeper than the vehicle's {what} ({}): crush cannot pass through the vehicle",
            f.show(depth, Dimension::Length)
        );
        f.broken(Key::Crush(k), rule, Fault::Inconsistent);
    }
}

/// The estimated PDOF on the damaged side of the surface whose outward
/// normal is `normal` (`crash_core::case::pdof_side_rule`); reported at
/// the PDOF.
pub fn pdof_rule<F: Fields>(f: &mut F, pdof: f64, normal: f64, surface: &str) -> Read<(), F> {
    match crash_core::case::pdof_side_rule(pdof, normal, surface) {
        None => Ok(()),
        Some(rule) => Err(f.broken(Key::Pdof, rule, Fault::Inconsistent)),
    }
}

/// A vehicle's event data recorder (`[vehicle.edr]`, issue 12), its rules
/// written once for a case file and a batch row: a speed ≥ 0, either
/// before impact (with the time before impact ≥ 0, a recording time after
/// impact refused, and the deceleration 0–2 g, default 0) or at impact
/// (`impact_speed`, not with those); delta-V components of any sign, a
/// lateral one only from a recorder that records it (`records_lateral`,
/// default true); the window > 0 (default 250 ms, 49 CFR § 563.7); at least
/// a speed or a delta-V. `complete` (default true) and `records_lateral`
/// are read by the source (a case file's true/false, a row's word).
#[inline]
pub fn recorder<F: Fields>(f: &mut F, records_lateral: bool, complete: bool) -> Read<crash_core::edr::Recorder, F> {
    use crash_core::edr::{Recorder, DELTA_V_WINDOW};
    use crash_core::units::G;
    let speed = f.number(Key::EdrSpeed, Interval::NON_NEGATIVE);
    let time = f.number(Key::EdrTime, Interval::ANY);
    let deceleration = f.number(Key::EdrDeceleration, Interval::ANY);
    let at_impact = f.number(Key::EdrImpactSpeed, Interval::NON_NEGATIVE);
    let longitudinal = f.number(Key::EdrLongitudinal, Interval::ANY);
    let lateral = f.number(Key::EdrLateral, Interval::ANY);
    let window = f.number(Key::EdrWindow, Interval::ANY);
    let mut failed: Option<F::Reported> = None;
    let mut fail = |f: &mut F, key: Key, rule: String, fault: Fault| {
        failed = Some(f.broken(key, rule, fault));
    };
    if let Ok(Some(t)) = time {
        if t < 0.0 {
            fail(f, Key::EdrTime, "a recording time after impact: the pre-crash speed is recorded before impact, so the time before impact must be ≥ 0 s".into(), Fault::OutOfRange);
        }
    }
    if let Ok(Some(a)) = deceleration {
        if !(0.0..=2.0).contains(&a) {
            fail(
                f,
                Key::EdrDeceleration,
                "the braking between the recorded speed and impact is a deceleration in g: must be ≥ 0 and ≤ 2".into(),
                Fault::OutOfRange,
            );
        }
    }
    if let Ok(Some(w)) = window {
        if w <= 0.0 {
            fail(f, Key::EdrWindow, "the recording window is a duration from the start of the event: must be > 0 s (Part 563 requires 250 ms, or the end of the event plus 30 ms)".into(), Fault::OutOfRange);
        }
    }
    if let (Ok(Some(_)), false) = (&lateral, records_lateral) {
        fail(
            f,
            Key::EdrLateral,
            "a lateral delta-V from a recorder that records only longitudinal (records_lateral = false)".into(),
            Fault::Inconsistent,
        );
    }
    if let Ok(Some(_)) = at_impact {
        if matches!(speed, Ok(Some(_))) {
            fail(
                f,
                Key::EdrImpactSpeed,
                "give the pre-crash speed (speed, time_before_impact, deceleration) or the speed at impact, not both"
                    .into(),
                Fault::Conflict,
            );
        } else {
            for key in [Key::EdrTime, Key::EdrDeceleration] {
                let given = match key {
                    Key::EdrTime => matches!(time, Ok(Some(_))),
                    _ => matches!(deceleration, Ok(Some(_))),
                };
                if given {
                    fail(
                        f,
                        key,
                        "belongs to a pre-crash speed (speed), not to a speed at impact (impact_speed)".into(),
                        Fault::Conflict,
                    );
                }
            }
        }
    }
    if !matches!(speed, Ok(Some(_))) && !matches!(at_impact, Ok(Some(_))) {
        for (key, given) in [
            (Key::EdrTime, matches!(time, Ok(Some(_)))),
            (Key::EdrDeceleration, matches!(deceleration, Ok(Some(_)))),
        ] {
            if given && matches!(speed, Ok(None)) {
                fail(
                    f,
                    key,
                    "needs the recorded pre-crash speed (speed) it belongs to".into(),
                    Fault::Inconsistent,
                );
            }
        }
    }
    let nothing = [&speed, &at_impact, &longitudinal, &lateral]
        .iter()
        .all(|x| matches!(x, Ok(None)));
    if nothing {
        fail(f, Key::Edr, "gives neither a speed nor a delta-V: a recorder needs speed, impact_speed, delta_v_longitudinal or delta_v_lateral".into(), Fault::Inconsistent);
    }
    if let (Ok(Some(_)), Ok(None)) = (&speed, &time) {
        let what =
            "how long before impact the pre-crash speed was recorded (0 to 5 s; 0 for the last sample at impact)";
        failed = Some(f.missing(Key::EdrTime, what));
    }
    let (speed, time, deceleration, at_impact) = (speed?, time?, deceleration?, at_impact?);
    let (longitudinal, lateral, window) = (longitudinal?, lateral?, window?);
    if let Some(reported) = failed {
        return Err(reported);
    }
    Ok(Recorder {
        speed: speed.or(at_impact),
        seconds_before_impact: time.unwrap_or(0.0),
        deceleration: deceleration.unwrap_or(0.0) * G,
        at_impact: at_impact.is_some(),
        delta_v_longitudinal: longitudinal,
        delta_v_lateral: lateral,
        records_lateral,
        window: window.unwrap_or(DELTA_V_WINDOW),
        complete,
    })
}
