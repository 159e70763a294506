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

use crash_core::case::Face;
use crash_core::rules::{Interval, FACE_ALLOWANCE};
use crash_core::units::{Dimension, LengthKind};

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
    /// `damage.pdof`: the estimated PDOF.
    Pdof,
    /// `damage.crush[k + 1]`: crush depth C_k (0-based here).
    Crush(usize),
}

impl Key {
    /// The dimension of the key's value, and for a length whether it lies
    /// on the ground or on the vehicle.
    pub fn dimension(self) -> (Dimension, LengthKind) {
        use Dimension::{Angle, Length};
        use LengthKind::{Ground, Vehicle};
        match self {
            Key::SpinAngle | Key::Pdof => (Angle, Vehicle),
            Key::SpinDistance | Key::FinalDistance => (Length, Ground),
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
}

/// A source of fields: a parsed case file, or a batch row.
///
/// Every method that reports returns the source's proof that the error is
/// recorded (`Self::Reported`); a rule that fails returns it so that the
/// caller keeps going and collects every error of the input.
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

/// The body must be longer than its front overhang and wheelbase:
/// reported at `length` when it is not.
///
/// Formula: length > front_overhang + a + b.
/// Units: m.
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
