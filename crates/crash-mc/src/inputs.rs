//! The uncertain inputs of a case, checked once and ready to sample and to
//! write into a case in place.
//!
//! Sampling (all SI):
//! - uniform: `rand_distr::Uniform` on [min, max];
//! - triangular: `rand_distr::Triangular` (inverse CDF);
//! - normal truncated to [min, max]: by rejection from `rand_distr`'s
//!   standard normal (ziggurat; [`crate::ziggurat`], its values), redrawing
//!   outside the bounds, when the
//!   bounds keep at least [`REJECTION_MIN_MASS`] of the normal's mass (at
//!   most four draws on average); otherwise by the inverse CDF on
//!   [Φ(α), Φ(β)], worked on the lower tail for accuracy.
//!
//! A distribution of zero width (min = max, sd = 0) is the constant.

use crate::model_error::{Draws, DrawsX4, ModelErrors};
use crate::normal;
use crate::streams::{Streams, ALL};
use crate::Error;
use crash_core::case::Case;
use crash_core::uncertain::{Distribution, Target, Uncertain};
use rand_core::Rng;
use rand_distr::{Distribution as _, StandardUniform, Triangular, Uniform};
use serde::Serialize;

/// Below this share of the normal's mass inside the bounds, the truncated
/// normal is sampled by the inverse CDF instead of by rejection.
pub const REJECTION_MIN_MASS: f64 = 0.25;

/// How one input is drawn. `repr(u8)`: a tag of its own, which a `match`
/// jumps on directly (without it the tag is packed into a niche of the
/// fields and decoded first: ≈ 6 instructions a draw).
#[derive(Clone, Debug)]
#[repr(u8)]
enum Sampler {
    Constant(f64),
    /// `rand_distr::Uniform` on [min, max], and its offset and scale for
    /// the draws of four samples in lanes ([`UniformLanes`]).
    Uniform(Uniform<f64>, UniformLanes),
    Triangular(Triangular<f64>),
    /// Normal by rejection inside [min, max].
    NormalRejection {
        mean: f64,
        sd: f64,
        min: f64,
        max: f64,
    },
    /// [`Sampler::NormalRejection`] with max = +∞: a draw (never NaN, as
    /// mean, sd and z are finite) is always ≤ max, so only min is tested.
    NormalAbove {
        mean: f64,
        sd: f64,
        min: f64,
    },
    /// [`Sampler::NormalRejection`] with min = −∞ and max = +∞: no draw is
    /// rejected, so none is tested.
    Normal {
        mean: f64,
        sd: f64,
    },
    /// Normal by inverse CDF.
    NormalInverse(InverseNormal),
}

/// A normal truncated to [min, max], drawn by its inverse CDF on
/// [p_lo, p_hi] = [Φ(lo), Φ(hi)], the interval in standard units on the
/// lower side (`flip` when the case's interval was reflected).
#[derive(Clone, Copy, Debug)]
struct InverseNormal {
    mean: f64,
    sd: f64,
    p_lo: f64,
    p_hi: f64,
    flip: bool,
    min: f64,
    max: f64,
}

impl InverseNormal {
    #[inline]
    fn sample<R: Rng + ?Sized>(&self, rng: &mut R) -> f64 {
        let u: f64 = StandardUniform.sample(rng);
        let z = normal::quantile(self.p_lo + u * (self.p_hi - self.p_lo));
        let x = if self.flip {
            self.mean - self.sd * z
        } else {
            self.mean + self.sd * z
        };
        x.clamp(self.min, self.max)
    }
}

/// `rand`'s `UniformFloat<f64>` as `Uniform::new_inclusive(low, high)`
/// builds it (its fields are private): x = (v − 1)·scale + low, v in
/// [1, 2) from the top 52 bits of a draw. The same scale, bit for bit
/// (tested: the lanes' draws equal `Uniform`'s).
#[derive(Clone, Copy, Debug)]
struct UniformLanes {
    low: f64,
    scale: f64,
}

impl UniformLanes {
    /// rand 0.10 `UniformFloat::new_inclusive` and `new_bounded`: the
    /// scale range/(1 − ε), lowered one step at a time until the largest
    /// draw stays ≤ high.
    fn new_inclusive(low: f64, high: f64) -> UniformLanes {
        let max_rand = 1.0 - f64::EPSILON;
        let mut scale = (high - low) / max_rand;
        while scale * max_rand + low > high {
            scale = f64::from_bits(scale.to_bits() - 1);
        }
        UniformLanes { low, scale }
    }

    /// `Uniform::sample` of each lane's bits.
    #[inline(always)]
    fn sample(&self, bits: wide::u64x4) -> wide::f64x4 {
        use wide::f64x4;
        let one_two = f64x4::from_bits((bits >> 12) | wide::u64x4::splat(1.0f64.to_bits()));
        (one_two - f64x4::splat(1.0)) * f64x4::splat(self.scale) + f64x4::splat(self.low)
    }
}

impl Sampler {
    /// [`Sampler::sample`] of four samples, lane l from stream l of
    /// `streams`: each lane what the scalar draws from that stream alone,
    /// bit for bit (a rejection redraws only the lanes it rejected; the
    /// triangular and the inverse-CDF normal go lane by lane).
    #[inline(always)]
    fn sample_x4(&self, streams: &mut Streams) -> wide::f64x4 {
        use wide::f64x4 as F;
        match *self {
            Sampler::Constant(x) => F::splat(x),
            Sampler::Uniform(_, ref u) => u.sample(streams.next_u64()),
            Sampler::Normal { mean, sd } => F::splat(mean) + F::splat(sd) * streams.standard_normal(ALL),
            Sampler::NormalAbove { mean, sd, min } => {
                let (mean, sd, min) = (F::splat(mean), F::splat(sd), F::splat(min));
                let (mut out, mut pending) = (F::splat(0.0), ALL);
                loop {
                    let x = mean + sd * streams.standard_normal(pending);
                    let take = pending & x.simd_ge(min).to_bits();
                    out = F::from_bits(take).select(x, out);
                    pending &= !take;
                    if !pending.any() {
                        break out;
                    }
                }
            }
            Sampler::NormalRejection { mean, sd, min, max } => {
                let (mean, sd, min, max) = (F::splat(mean), F::splat(sd), F::splat(min), F::splat(max));
                let (mut out, mut pending) = (F::splat(0.0), ALL);
                loop {
                    let x = mean + sd * streams.standard_normal(pending);
                    let take = pending & (x.simd_ge(min) & x.simd_le(max)).to_bits();
                    out = F::from_bits(take).select(x, out);
                    pending &= !take;
                    if !pending.any() {
                        break out;
                    }
                }
            }
            Sampler::Triangular(_) | Sampler::NormalInverse(_) => {
                let mut x = [0.0; 4];
                for (l, x) in x.iter_mut().enumerate() {
                    let mut g = streams.lane(l);
                    *x = self.sample(&mut g);
                    streams.set_lane(l, &g);
                }
                F::from(x)
            }
        }
    }

    #[inline(always)]
    fn sample<R: Rng + Clone>(&self, rng: &mut R) -> f64 {
        match *self {
            Sampler::Constant(x) => x,
            Sampler::Uniform(ref u, _) => u.sample(rng),
            Sampler::Triangular(ref t) => t.sample(rng),
            Sampler::NormalRejection { mean, sd, min, max } => loop {
                let z = crate::ziggurat::standard_normal(rng);
                let x = mean + sd * z;
                if x >= min && x <= max {
                    break x;
                }
            },
            Sampler::NormalAbove { mean, sd, min } => loop {
                let x = mean + sd * crate::ziggurat::standard_normal(rng);
                if x >= min {
                    break x;
                }
            },
            Sampler::Normal { mean, sd } => mean + sd * crate::ziggurat::standard_normal(rng),
            Sampler::NormalInverse(ref n) => n.sample(rng),
        }
    }
}

/// Where a drawn value goes, compiled once per input from its target: the
/// plain `f64` fields a sampler writes most (a vehicle's, its trajectory's,
/// its damage's offset, PDOF and stiffness) in place, inlined, with the
/// same `Option` checks as [`Target::set`]; every other target (the crush
/// profile's width and depths, whose setters keep its cached centroid in
/// agreement, the options, the recorder) through [`Target::set`].
/// `repr(u8)`, as [`Sampler`]. A damage width, whose write first restores
/// the nominal profile ([`Input::set`]), has a variant of its own, so that
/// the other inputs need no test for it.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
enum Write {
    Mass(Side),
    SeparationCourse(Side),
    SpinAngle(Side),
    SpinDistance(Side),
    FinalDistance(Side),
    Friction(Side),
    Braking(Side),
    DamageOffset(Side),
    Pdof(Side),
    StiffnessA(Side),
    StiffnessB(Side),
    StiffnessG(Side),
    DamageWidth(usize),
    Target(Target),
}

/// Which of the case's two vehicles a compiled write goes to: an index
/// the compiler knows to be below 2 (no bounds check a write).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u8)]
enum Side {
    First,
    Second,
}

impl Side {
    fn of(i: usize) -> Option<Side> {
        match i {
            0 => Some(Side::First),
            1 => Some(Side::Second),
            _ => None,
        }
    }
}

impl Write {
    fn of(target: Target) -> Write {
        let compiled = |i: usize, write: fn(Side) -> Write| Side::of(i).map_or(Write::Target(target), write);
        match target {
            Target::Mass(i) => compiled(i, Write::Mass),
            Target::SeparationCourse(i) => compiled(i, Write::SeparationCourse),
            Target::SpinAngle(i) => compiled(i, Write::SpinAngle),
            Target::SpinDistance(i) => compiled(i, Write::SpinDistance),
            Target::FinalDistance(i) => compiled(i, Write::FinalDistance),
            Target::Friction(i) => compiled(i, Write::Friction),
            Target::Braking(i) => compiled(i, Write::Braking),
            Target::DamageOffset(i) => compiled(i, Write::DamageOffset),
            Target::Pdof(i) => compiled(i, Write::Pdof),
            Target::StiffnessA(i) => compiled(i, Write::StiffnessA),
            Target::StiffnessB(i) => compiled(i, Write::StiffnessB),
            Target::StiffnessG(i) => compiled(i, Write::StiffnessG),
            Target::DamageWidth(i) => Write::DamageWidth(i),
            t => Write::Target(t),
        }
    }

    /// [`Target::set`] of the input's target, the same writes.
    #[inline(always)]
    fn set(self, case: &mut Case, value: f64) {
        let v = &mut case.vehicles;
        let slot = match self {
            Write::Mass(i) => Some(&mut v[i as usize].body.mass),
            Write::SeparationCourse(i) => v[i as usize].separation_course.as_mut(),
            Write::SpinAngle(i) => v[i as usize].trajectory.as_mut().map(|t| &mut t.spin_angle),
            Write::SpinDistance(i) => v[i as usize].trajectory.as_mut().map(|t| &mut t.spin_distance),
            Write::FinalDistance(i) => v[i as usize].trajectory.as_mut().map(|t| &mut t.final_distance),
            Write::Friction(i) => v[i as usize].trajectory.as_mut().map(|t| &mut t.friction),
            Write::Braking(i) => v[i as usize].trajectory.as_mut().map(|t| &mut t.braking),
            Write::DamageOffset(i) => v[i as usize].damage.as_mut().map(|d| &mut d.offset),
            Write::Pdof(i) => v[i as usize].damage.as_mut().and_then(|d| d.pdof.as_mut()),
            Write::StiffnessA(i) => v[i as usize].damage.as_mut().map(|d| &mut d.stiffness.A),
            Write::StiffnessB(i) => v[i as usize].damage.as_mut().map(|d| &mut d.stiffness.B),
            Write::StiffnessG(i) => v[i as usize].damage.as_mut().map(|d| &mut d.stiffness.G),
            Write::DamageWidth(i) => {
                Target::DamageWidth(i).set(case, value);
                return;
            }
            Write::Target(t) => {
                t.set(case, value);
                return;
            }
        };
        if let Some(slot) = slot {
            *slot = value;
        }
    }

    /// [`Write::set`] of `values[l]` into `cases[l]`, the variant matched
    /// once for the four (a damage width or another target: each through
    /// `set`).
    #[inline(always)]
    fn set_x4(self, cases: [&mut Case; 4], values: [f64; 4]) {
        macro_rules! each {
            (|$v:ident| $slot:expr) => {
                for (case, value) in cases.into_iter().zip(values) {
                    let $v = &mut case.vehicles;
                    if let Some(slot) = $slot {
                        *slot = value;
                    }
                }
            };
        }
        match self {
            Write::Mass(i) => each!(|v| Some(&mut v[i as usize].body.mass)),
            Write::SeparationCourse(i) => each!(|v| v[i as usize].separation_course.as_mut()),
            Write::SpinAngle(i) => each!(|v| v[i as usize].trajectory.as_mut().map(|t| &mut t.spin_angle)),
            Write::SpinDistance(i) => each!(|v| v[i as usize].trajectory.as_mut().map(|t| &mut t.spin_distance)),
            Write::FinalDistance(i) => each!(|v| v[i as usize].trajectory.as_mut().map(|t| &mut t.final_distance)),
            Write::Friction(i) => each!(|v| v[i as usize].trajectory.as_mut().map(|t| &mut t.friction)),
            Write::Braking(i) => each!(|v| v[i as usize].trajectory.as_mut().map(|t| &mut t.braking)),
            Write::DamageOffset(i) => each!(|v| v[i as usize].damage.as_mut().map(|d| &mut d.offset)),
            Write::Pdof(i) => each!(|v| v[i as usize].damage.as_mut().and_then(|d| d.pdof.as_mut())),
            Write::StiffnessA(i) => each!(|v| v[i as usize].damage.as_mut().map(|d| &mut d.stiffness.A)),
            Write::StiffnessB(i) => each!(|v| v[i as usize].damage.as_mut().map(|d| &mut d.stiffness.B)),
            Write::StiffnessG(i) => each!(|v| v[i as usize].damage.as_mut().map(|d| &mut d.stiffness.G)),
            Write::DamageWidth(_) | Write::Target(_) => {
                for (case, value) in cases.into_iter().zip(values) {
                    self.set(case, value);
                }
            }
        }
    }
}

/// One uncertain input, checked.
#[derive(Clone, Debug)]
pub struct Input {
    pub uncertain: Uncertain,
    /// SI value of one case unit of this input.
    pub factor: f64,
    /// The case unit ("in", "ft", "lb", "deg", "" for a pure number).
    pub unit: &'static str,
    /// The sampling bounds (SI).
    pub min: f64,
    pub max: f64,
    /// The spread used to scale it (SI): the distribution's sd.
    pub sd: f64,
    /// Segment widths of the damage at the nominal width, for a damage
    /// width input: restored before every write so that writing never
    /// depends on what was written before.
    segments: Option<Vec<f64>>,
    sampler: Sampler,
    /// Where [`Input::set`] writes (the target's, compiled once).
    write: Write,
}

impl Input {
    /// The range method's interval (SI): [min, max] for the uniform and the
    /// triangular; mean ± 2 sd clipped to [min, max] for the normal.
    pub fn range(&self) -> (f64, f64) {
        match self.uncertain.distribution {
            Distribution::Normal { mean, sd, min, max } => ((mean - 2.0 * sd).max(min), (mean + 2.0 * sd).min(max)),
            d => d.bounds(),
        }
    }

    /// The nominal value (SI): what the case holds.
    pub fn nominal(&self) -> f64 {
        self.uncertain.nominal
    }

    /// Write `value` (SI) into the case, in place, without allocating.
    #[inline(always)]
    pub fn set(&self, case: &mut Case, value: f64) {
        // The same match as `Write::set`'s (one jump for both).
        if let (Write::DamageWidth(i), Some(seg)) = (self.write, &self.segments) {
            if let Some(d) = case.vehicles[i].damage.as_mut() {
                // The nominal profile (the width below scales it).
                let _ = d.profile.set_span(self.uncertain.nominal, seg);
            }
        }
        self.write.set(case, value);
    }

    /// Draw one value (SI).
    #[inline(always)]
    pub fn sample<R: Rng + Clone>(&self, rng: &mut R) -> f64 {
        self.sampler.sample(rng)
    }

    /// A value in case units.
    pub fn to_case(&self, si: f64) -> f64 {
        si / self.factor
    }
}

/// All uncertain inputs of a case, in the case's order.
#[derive(Clone, Debug)]
pub struct Inputs {
    pub list: Vec<Input>,
}

fn bad(path: &str, rule: impl Into<String>) -> Error {
    Error::BadDistribution {
        path: path.to_string(),
        rule: rule.into(),
    }
}

fn check(u: &Uncertain) -> Result<Sampler, Error> {
    let p = u.path.as_str();
    let finite = |x: f64, what: &str| {
        if x.is_finite() {
            Ok(())
        } else {
            Err(bad(p, format!("the {what} must be a finite number, found {x}")))
        }
    };
    match u.distribution {
        Distribution::Uniform { min, max } => {
            finite(min, "minimum")?;
            finite(max, "maximum")?;
            if min > max {
                return Err(bad(p, format!("minimum {min} above maximum {max}")));
            }
            if (max - min) <= f64::EPSILON * max.abs().max(min.abs()) {
                return Ok(Sampler::Constant(min));
            }
            Uniform::new_inclusive(min, max)
                .map(|u| Sampler::Uniform(u, UniformLanes::new_inclusive(min, max)))
                .map_err(|e| bad(p, e.to_string()))
        }
        Distribution::Triangular { min, mode, max } => {
            finite(min, "minimum")?;
            finite(mode, "mode")?;
            finite(max, "maximum")?;
            if !(min <= mode && mode <= max) {
                return Err(bad(p, format!("the mode {mode} must lie in [{min}, {max}]")));
            }
            if (max - min) <= f64::EPSILON * max.abs().max(min.abs()) {
                return Ok(Sampler::Constant(mode));
            }
            Triangular::new(min, max, mode)
                .map(Sampler::Triangular)
                .map_err(|e| bad(p, e.to_string()))
        }
        Distribution::Normal { mean, sd, min, max } => {
            finite(mean, "mean")?;
            finite(sd, "standard deviation")?;
            if sd < 0.0 {
                return Err(bad(p, format!("the standard deviation {sd} must be ≥ 0")));
            }
            if min.is_nan() || max.is_nan() || min > max {
                return Err(bad(p, format!("bounds [{min}, {max}] are not an interval")));
            }
            if sd == 0.0 {
                return Ok(Sampler::Constant(mean.clamp(min, max)));
            }
            let (a, b) = ((min - mean) / sd, (max - mean) / sd);
            let mass = normal::cdf(b) - normal::cdf(a);
            if mass >= REJECTION_MIN_MASS {
                // The same draws, with the tests an infinite bound always passes left out.
                return Ok(match (min == f64::NEG_INFINITY, max == f64::INFINITY) {
                    (true, true) => Sampler::Normal { mean, sd },
                    (false, true) => Sampler::NormalAbove { mean, sd, min },
                    _ => Sampler::NormalRejection { mean, sd, min, max },
                });
            }
            // Work on the side of the lower tail, where Φ is accurate.
            let flip = a > 0.0;
            let (lo, hi) = if flip { (-b, -a) } else { (a, b) };
            let (p_lo, p_hi) = (normal::cdf(lo), normal::cdf(hi));
            if p_hi <= p_lo {
                return Err(bad(
                    p,
                    format!("the bounds [{min}, {max}] keep no mass of the normal (mean {mean}, sd {sd})"),
                ));
            }
            Ok(Sampler::NormalInverse(InverseNormal {
                mean,
                sd,
                p_lo,
                p_hi,
                flip,
                min,
                max,
            }))
        }
    }
}

impl Inputs {
    /// Check the case's uncertain inputs: at least one, each naming an
    /// input the case has, each distribution sampleable.
    pub fn new(case: &Case) -> Result<Inputs, Error> {
        if case.uncertain.is_empty() {
            return Err(Error::NoUncertainInputs);
        }
        let mut list = Vec::with_capacity(case.uncertain.len());
        for u in &case.uncertain {
            if u.target.get(case).is_none() {
                return Err(Error::NotInCase { path: u.path.clone() });
            }
            let sampler = check(u)?;
            let (min, max) = u.distribution.bounds();
            let segments = match u.target {
                Target::DamageWidth(i) => case.vehicles[i].damage.as_ref().map(|d| d.segment_widths().to_vec()),
                _ => None,
            };
            list.push(Input {
                uncertain: u.clone(),
                factor: case.units.factor(u.dimension, u.kind),
                unit: case.units.symbol(u.dimension, u.kind),
                min,
                max,
                sd: u.distribution.sd(),
                segments,
                sampler,
                write: Write::of(u.target),
            });
        }
        Ok(Inputs { list })
    }

    pub fn len(&self) -> usize {
        self.list.len()
    }

    pub fn is_empty(&self) -> bool {
        self.list.is_empty()
    }

    /// Draw every input in order and write it into the case (from a copy
    /// of the generator, written back at the end: its state can stay in
    /// registers across the inputs).
    #[inline]
    pub fn sample_into<R: Rng + Clone>(&self, rng: &mut R, case: &mut Case) {
        self.sample_with_draws_into(rng, case, None);
    }

    /// [`Inputs::sample_into`], then (when `draws` is given) one sample's
    /// model-error draws into it ([`ModelErrors::draw_into`]): the same
    /// draws from the same generator in the same order, in one function so
    /// that the generator's state stays in registers from the first input
    /// to the last normal (two calls stored it and loaded it back in
    /// between, on the chain every draw waits on).
    #[inline]
    pub fn sample_with_draws_into<R: Rng + Clone>(&self, rng: &mut R, case: &mut Case, draws: Option<&mut Draws>) {
        let mut local = rng.clone();
        for input in &self.list {
            let x = input.sample(&mut local);
            input.set(case, x);
        }
        if let Some(draws) = draws {
            ModelErrors::draw_from(&mut local, draws);
        }
        *rng = local;
    }

    /// [`Inputs::sample_with_draws_into`] of four samples at once, sample l
    /// into `cases[l]` (and lane l of `draws`) from stream l of `streams`: each
    /// what the scalar draws from that stream alone, bit for bit.
    #[inline]
    pub fn sample_with_draws_x4(&self, streams: &mut Streams, cases: [&mut Case; 4], draws: Option<&mut DrawsX4>) {
        let [a, b, c, d] = cases;
        for input in &self.list {
            let x = input.sampler.sample_x4(streams).to_array();
            if matches!(input.write, Write::DamageWidth(_)) {
                // Its write first restores the nominal profile (`Input::set`).
                for (case, x) in [&mut *a, &mut *b, &mut *c, &mut *d].into_iter().zip(x) {
                    input.set(case, x);
                }
            } else {
                input.write.set_x4([&mut *a, &mut *b, &mut *c, &mut *d], x);
            }
        }
        if let Some(draws) = draws {
            ModelErrors::draw_x4(streams, draws);
        }
    }

    /// Write the given values (SI, one per input) into the case.
    pub fn set_all(&self, case: &mut Case, values: &[f64]) {
        for (input, &x) in self.list.iter().zip(values) {
            input.set(case, x);
        }
    }

    /// The nominal values (SI).
    pub fn nominals(&self) -> Vec<f64> {
        self.list.iter().map(Input::nominal).collect()
    }

    /// How each input is described in a result, in case units.
    pub fn summaries(&self) -> Vec<InputSummary> {
        self.list.iter().map(InputSummary::of).collect()
    }
}

/// An uncertain input as a result shows it, in case units.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct InputSummary {
    pub path: String,
    pub unit: &'static str,
    /// "uniform", "normal" or "triangular".
    pub distribution: &'static str,
    pub nominal: f64,
    pub sd: f64,
    /// Bounds of the samples (±∞ as null).
    pub min: Option<f64>,
    pub max: Option<f64>,
    /// The normal's mean, the triangular's mode.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mean: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    pub mode: Option<f64>,
}

impl InputSummary {
    fn of(i: &Input) -> InputSummary {
        let c = |x: f64| Some(i.to_case(x)).filter(|v| v.is_finite());
        let (distribution, mean, mode) = match i.uncertain.distribution {
            Distribution::Uniform { .. } => ("uniform", None, None),
            Distribution::Normal { mean, .. } => ("normal", c(mean), None),
            Distribution::Triangular { mode, .. } => ("triangular", None, c(mode)),
        };
        InputSummary {
            path: i.uncertain.path.clone(),
            unit: i.unit,
            distribution,
            nominal: i.to_case(i.nominal()),
            sd: i.to_case(i.sd),
            min: c(i.min),
            max: c(i.max),
            mean,
            mode,
        }
    }

    /// "normal (mean 0.75, sd 0.05, ≥ 0)" and the like, for the text report.
    pub fn describe(&self) -> String {
        let g = |x: f64| crate::num(x);
        let u = if self.unit.is_empty() {
            String::new()
        } else {
            format!(" {}", self.unit)
        };
        let bounds = match (self.min, self.max) {
            (Some(a), Some(b)) => format!(" in [{}, {}]", g(a), g(b)),
            (Some(a), None) => format!(", ≥ {}", g(a)),
            (None, Some(b)) => format!(", ≤ {}", g(b)),
            (None, None) => String::new(),
        };
        match self.distribution {
            "normal" => format!(
                "normal, mean {}{u}, sd {}{bounds}",
                g(self.mean.unwrap_or(self.nominal)),
                g(self.sd)
            ),
            "triangular" => format!("triangular, mode {}{u}{bounds}", g(self.mode.unwrap_or(self.nominal))),
            _ => format!("uniform{bounds}{u}"),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn case(text: &str) -> Case {
        crash_case::parse_case(text, crash_case::Format::Toml).expect("the example parses")
    }

    #[test]
    fn a_normal_without_a_finite_bound_draws_as_with_the_bounds_tested() {
        // An infinite bound's test always passes: the variants that leave
        // it out give the same values and leave the generator in the same
        // state as the sampler that tests both, over many draws (a bound
        // that rejects some included).
        use rand_core::SeedableRng;
        let (mean, sd) = (0.75, 0.5);
        for (min, max, want) in [
            (f64::NEG_INFINITY, f64::INFINITY, "Normal"),
            (0.0, f64::INFINITY, "NormalAbove"),
            (-1.0, f64::INFINITY, "NormalAbove"),
            (f64::NEG_INFINITY, 2.0, "NormalRejection"),
        ] {
            let u = Uncertain {
                distribution: Distribution::Normal { mean, sd, min, max },
                ..case(include_str!("../../../examples/uncertain-intersection.toml")).uncertain[0].clone()
            };
            let sampler = check(&u).expect("a sampleable normal");
            assert!(format!("{sampler:?}").starts_with(&format!("{want} ")), "{sampler:?}");
            let tested = Sampler::NormalRejection { mean, sd, min, max };
            let mut a = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(17);
            let mut b = a.clone();
            let mut rejected = 0;
            for _ in 0..20_000 {
                let before = b.clone();
                let x = sampler.sample(&mut a);
                assert_eq!(x.to_bits(), tested.sample(&mut b).to_bits());
                assert_eq!(a, b);
                let mut once = before;
                let first = mean + sd * crate::ziggurat::standard_normal(&mut once);
                rejected += usize::from(first < min);
            }
            if min == 0.0 {
                // About 7 % of the first draws fall below the bound.
                assert!(rejected > 500, "{rejected}");
            }
        }
    }

    #[test]
    fn inputs_and_draws_in_one_call_are_the_two_calls() {
        // The same case, the same model-error draws and the generator in
        // the same state as `sample_into` then `ModelErrors::draw_into`,
        // sample after sample (the ziggurat's rare draws included), and
        // without draws the same as `sample_into` alone.
        use rand_core::SeedableRng;
        let base = case(include_str!("../../../examples/uncertain-intersection.toml"));
        let inputs = Inputs::new(&base).expect("the example's inputs");
        let mut a = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(5);
        let mut b = a.clone();
        let (mut case_a, mut case_b) = (base.clone(), base.clone());
        for n in 0..20_000 {
            let (mut da, mut db) = (Draws::default(), Draws::default());
            let with_draws = n % 5 != 0;
            inputs.sample_with_draws_into(&mut a, &mut case_a, with_draws.then_some(&mut da));
            inputs.sample_into(&mut b, &mut case_b);
            if with_draws {
                ModelErrors::draw_into(&mut b, &mut db);
            }
            assert_eq!(a, b, "sample {n}");
            assert_eq!(format!("{da:?}"), format!("{db:?}"));
            if n % 1000 == 0 {
                assert_eq!(format!("{case_a:?}"), format!("{case_b:?}"));
            }
        }
        assert_eq!(format!("{case_a:?}"), format!("{case_b:?}"));
    }

    #[test]
    fn a_compiled_write_is_the_targets_own() {
        // Every target of both vehicles, on cases with and without a
        // trajectory, a damage and a PDOF: the same case after the write.
        let cases = [
            case(include_str!("../../../examples/uncertain-intersection.toml")),
            case(include_str!("../../../examples/no-crush-data.toml")),
            case(include_str!("../../../examples/barrier.toml")),
            case(include_str!("../../../examples/sideswipe.toml")),
        ];
        let mut compiled = 0;
        for base in &cases {
            for i in 0..base.vehicles.len() {
                let targets = [
                    Target::Mass(i),
                    Target::FrontAxle(i),
                    Target::RearAxle(i),
                    Target::YawRadius(i),
                    Target::ApproachCourse(i),
                    Target::ApproachSideslip(i),
                    Target::ApproachYawRate(i),
                    Target::SeparationCourse(i),
                    Target::SeparationSpeed(i),
                    Target::SeparationYawRate(i),
                    Target::SpinAngle(i),
                    Target::SpinDistance(i),
                    Target::FinalDistance(i),
                    Target::Friction(i),
                    Target::Braking(i),
                    Target::DamageWidth(i),
                    Target::Crush(i, 1),
                    Target::DamageOffset(i),
                    Target::Pdof(i),
                    Target::StiffnessA(i),
                    Target::StiffnessB(i),
                    Target::StiffnessG(i),
                    Target::Scrape(i),
                    Target::VehicleFriction,
                    Target::Restitution,
                    Target::RecorderSpeed(i),
                ];
                for target in targets {
                    for value in [0.37, -2.5, 1234.5] {
                        let (mut a, mut b) = (base.clone(), base.clone());
                        let write = Write::of(target);
                        compiled += usize::from(!matches!(write, Write::Target(_)));
                        write.set(&mut a, value);
                        target.set(&mut b, value);
                        assert_eq!(format!("{a:?}"), format!("{b:?}"), "{target:?}");
                    }
                }
            }
        }
        assert!(compiled > 0);
    }
}
