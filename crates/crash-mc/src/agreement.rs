//! The pair-agreement check with the inputs' spread, and the inputs that
//! would move each pair most (issue 9, finding 3.9).
//!
//! `crash-core` judges every pair of a reconstruction against the two
//! branches' model errors alone (`crash_core::agreement`). Here:
//!
//! - **A case with uncertain inputs**: the spread of each pair's difference
//!   that the stated uncertainties imply, first order,
//!   σ_inputs = √Σ_i (∂(damage − site)/∂x_i · sd_i)², by central differences
//!   of 0.01 sd as [`mod@crate::sensitivity`] takes them, is added to the model
//!   error in quadrature, and the pairs are judged again; the drivers of a
//!   pair are the inputs with the largest |∂(damage − site)/∂x_i · sd_i|.
//! - **A case without**: the verdicts are `crash-core`'s; the drivers are
//!   found the same way over the case's numeric inputs, each given a typical
//!   measurement uncertainty ([`typical_uncertainties`], listed in
//!   `docs/output.md`), through the same input catalogue ([`Inputs`]) as the
//!   Monte Carlo. They do not widen σ: they say where to look.
//!
//! [`Assessment::apply`] writes the verdict into a reconstruction's
//! warnings (replacing `crash-core`'s `pairs_disagree`), so that
//! `crash run`, `crash report` and the page say the same thing.

use crate::inputs::Inputs;
use crate::sensitivity::Evaluator;
use crash_core::agreement::{self, pair_values, Verdict, PAIR_COUNT};
use crash_core::case::Case;
use crash_core::reconstruct::Reconstruction;
use crash_core::uncertain::{Distribution, Target, Uncertain};
use crash_core::units::{Dimension, LengthKind, UnitSystem, DEGREE, FOOT, INCH};
use crash_core::warning::Warning;
use crash_outputs::agreement::{AgreementNotes, Basis, Driver, PairNote};

/// Finite-difference step, in sd of the input (as the sensitivities).
const STEP: f64 = crate::sensitivity::STEP;

/// The drivers listed per pair.
pub const MAX_DRIVERS: usize = 3;

/// A typical measurement uncertainty (1 sd): a fraction of the value, a
/// floor, both SI.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Typical {
    pub relative: f64,
    pub absolute: f64,
}

impl Typical {
    const fn rel(relative: f64) -> Typical {
        Typical {
            relative,
            absolute: 0.0,
        }
    }
    const fn abs(absolute: f64) -> Typical {
        Typical {
            relative: 0.0,
            absolute,
        }
    }
    /// sd = max(relative |value|, absolute).
    pub fn sd(self, value: f64) -> f64 {
        (self.relative * value.abs()).max(self.absolute)
    }
}

/// The typical measurement uncertainty (1 sd) of an input, its bounds
/// (SI) and its dimension; `None` for an input not varied (the approach yaw
/// rate, normally 0; G, which follows A and B; a scrape of 0, which was
/// either seen or not). The table is `docs/output.md`'s.
pub fn typical(target: Target, value: f64) -> Option<(Typical, (f64, f64), Dimension, LengthKind)> {
    use Dimension::{Angle, ForcePerArea, ForcePerLength, Length, Ratio, Speed, YawRate};
    use LengthKind::{Ground, Vehicle};
    use Target::*;
    let inf = f64::INFINITY;
    let positive = (0.0, inf);
    let angle = (-inf, inf);
    Some(match target {
        // Curb against as-driven weight: occupants, fuel, cargo.
        Mass(_) => (Typical::rel(0.05), positive, Dimension::Mass, Vehicle),
        FrontAxle(_) | RearAxle(_) => (Typical::abs(2.0 * INCH), positive, Length, Vehicle),
        // k is estimated (0.9–1.3 √(ab)), seldom measured.
        YawRadius(_) => (Typical::rel(0.10), positive, Length, Vehicle),
        ApproachCourse(_) | ApproachSideslip(_) | SeparationCourse(_) | SpinAngle(_) => {
            (Typical::abs(5.0 * DEGREE), angle, Angle, Vehicle)
        }
        SeparationSpeed(_) => (Typical::rel(0.10), positive, Speed, Vehicle),
        SeparationYawRate(_) => (Typical::rel(0.10), angle, YawRate, Vehicle),
        SpinDistance(_) | FinalDistance(_) => (
            Typical {
                relative: 0.10,
                absolute: FOOT,
            },
            positive,
            Length,
            Ground,
        ),
        Friction(_) => (Typical::abs(0.05), (1e-6, 2.0), Ratio, Vehicle),
        Braking(_) => (Typical::abs(0.10), (0.0, 1.0), Ratio, Vehicle),
        DamageWidth(_) | DamageOffset(_) => (
            Typical::abs(2.0 * INCH),
            if matches!(target, DamageWidth(_)) {
                positive
            } else {
                angle
            },
            Length,
            Vehicle,
        ),
        Crush(_, _) => (Typical::abs(INCH), positive, Length, Vehicle),
        // A PDOF estimated from the damage: NASS-CDS side crashes against
        // recorders, sd 12.6°; read to the clock hour, ±15° (sd 8.7°).
        Pdof(_) => (Typical::abs(10.0 * DEGREE), angle, Angle, Vehicle),
        StiffnessA(_) => (Typical::rel(0.15), positive, ForcePerLength, Vehicle),
        StiffnessB(_) => (Typical::rel(0.15), positive, ForcePerArea, Vehicle),
        Scrape(_) if value > 0.0 => (
            Typical {
                relative: 0.10,
                absolute: 2.0 * INCH,
            },
            positive,
            Length,
            Vehicle,
        ),
        VehicleFriction => (Typical::abs(0.10), (1e-6, 2.0), Ratio, Vehicle),
        Restitution => (Typical::abs(0.05), (0.0, 0.999), Ratio, Vehicle),
        // A recorder's figures: 49 CFR § 563.8 (crash_core::edr).
        RecorderSpeed(_) => (
            Typical::abs(crash_core::edr::SPEED_INDICATED.standard_uncertainty(value)),
            positive,
            Speed,
            Vehicle,
        ),
        RecorderLongitudinal(_) | RecorderLateral(_) => (
            Typical::abs(crash_core::edr::DELTA_V.standard_uncertainty(value)),
            angle,
            Speed,
            Vehicle,
        ),
        ApproachYawRate(_) | StiffnessG(_) | Scrape(_) => return None,
    })
}

/// The case-file path of an input (1-based, as `crash_case::uncertainty::target_of` reads it).
pub fn path_of(target: Target, units: UnitSystem) -> String {
    use Target::*;
    let v = |i: usize, rest: &str| format!("vehicle[{}].{rest}", i + 1);
    match target {
        Mass(i) => v(i, if units == UnitSystem::Metric { "mass" } else { "weight" }),
        FrontAxle(i) => v(i, "front_axle"),
        RearAxle(i) => v(i, "rear_axle"),
        YawRadius(i) => v(i, "yaw_radius"),
        ApproachCourse(i) => v(i, "approach_course"),
        ApproachSideslip(i) => v(i, "approach_sideslip"),
        ApproachYawRate(i) => v(i, "approach_yaw_rate"),
        SeparationCourse(i) => v(i, "separation_course"),
        SeparationSpeed(i) => v(i, "separation_speed"),
        SeparationYawRate(i) => v(i, "separation_yaw_rate"),
        SpinAngle(i) => v(i, "trajectory.spin_angle"),
        SpinDistance(i) => v(i, "trajectory.spin_distance"),
        FinalDistance(i) => v(i, "trajectory.final_distance"),
        Friction(i) => v(i, "trajectory.friction"),
        Braking(i) => v(i, "trajectory.braking"),
        DamageWidth(i) => v(i, "damage.width"),
        Crush(i, k) => v(i, &format!("damage.crush[{}]", k + 1)),
        DamageOffset(i) => v(i, "damage.offset"),
        Pdof(i) => v(i, "damage.pdof"),
        StiffnessA(i) => v(i, "damage.stiffness.A"),
        StiffnessB(i) => v(i, "damage.stiffness.B"),
        StiffnessG(i) => v(i, "damage.stiffness.G"),
        Scrape(i) => v(i, "damage.scrape"),
        VehicleFriction => "options.vehicle_friction".into(),
        Restitution => "options.restitution".into(),
        RecorderSpeed(i) => v(i, "edr.speed"),
        RecorderLongitudinal(i) => v(i, "edr.delta_v_longitudinal"),
        RecorderLateral(i) => v(i, "edr.delta_v_lateral"),
    }
}

/// Every numeric input of vehicle `i` a case file can make uncertain:
/// [`Target::vehicle_inputs`].
pub fn vehicle_inputs(case: &Case, i: usize) -> Vec<Target> {
    Target::vehicle_inputs(case, i)
}

/// Every numeric input the case has (a fixed object's excepted), each as a
/// normal of its typical measurement uncertainty around the case's value,
/// cut to the input's bounds: the catalogue the drivers of a case without
/// stated uncertainties are found over.
pub fn typical_uncertainties(case: &Case) -> Vec<Uncertain> {
    use Target::*;
    let mut targets = Vec::new();
    for (i, v) in case.vehicles.iter().enumerate() {
        if v.fixed {
            continue;
        }
        // The approach yaw rate and G are listed but have no typical
        // uncertainty (`typical`): they are not varied.
        targets.extend(vehicle_inputs(case, i));
    }
    targets.extend([VehicleFriction, Restitution]);
    targets
        .into_iter()
        .filter_map(|t| {
            let value = t.get(case)?;
            let (spread, (min, max), dimension, kind) = typical(t, value)?;
            let sd = spread.sd(value);
            (sd > 0.0 && value.is_finite()).then(|| Uncertain {
                path: path_of(t, case.units),
                target: t,
                distribution: Distribution::Normal {
                    mean: value,
                    sd,
                    min: min.min(value),
                    max: max.max(value),
                },
                nominal: value,
                dimension,
                kind,
            })
        })
        .collect()
}

/// The verdicts on a case's pairs and what would move them.
#[derive(Clone, Debug, PartialEq)]
pub struct Assessment {
    /// For the reports (case units).
    pub notes: AgreementNotes,
    /// The verdicts (SI), in the order of `Reconstruction::pairs()`.
    pub verdicts: [Option<Verdict>; PAIR_COUNT],
    /// The `pairs_disagree` warning these verdicts give, if any.
    pub warning: Option<Warning>,
}

impl Assessment {
    /// Put this verdict in the reconstruction's warnings in place of
    /// `crash-core`'s `pairs_disagree` (same place, or last).
    pub fn apply(&self, rec: &mut Reconstruction) {
        let at = rec.warnings.iter().position(|w| w.code == agreement::CODE);
        rec.warnings.retain(|w| w.code != agreement::CODE);
        if let Some(w) = &self.warning {
            let at = at.unwrap_or(rec.warnings.len()).min(rec.warnings.len());
            rec.warnings.insert(at, w.clone());
        }
    }

    /// True when some pair disagrees.
    pub fn any_disagree(&self) -> bool {
        self.verdicts.iter().flatten().any(|v| v.disagrees)
    }
}

/// ∂(damage − site)/∂x_i · sd_i (SI) of every pair, by central differences
/// (one-sided at a bound or where a side has no value); `None` where the
/// pair has no difference near the nominal.
fn effects(ev: &mut Evaluator, x0: &[f64], i: usize) -> [Option<f64>; PAIR_COUNT] {
    let input = &ev.inputs.list[i];
    let (sd, lo, hi) = (input.sd, input.min, input.max);
    let mut out = [None; PAIR_COUNT];
    let h = STEP * sd;
    if h <= 0.0 {
        return out;
    }
    let a = (x0[i] - h).max(lo);
    let b = (x0[i] + h).min(hi);
    let diffs = |rec: &Reconstruction| {
        pair_values(rec).map(|p| Some(agreement::difference(p.kind.dimension(), p.site?, p.damage?)))
    };
    let mut x = x0.to_vec();
    x[i] = a;
    let da = diffs(&ev.eval(&x));
    x[i] = b;
    let db = diffs(&ev.eval(&x));
    x[i] = x0[i];
    let d0 = diffs(&ev.eval(&x));
    for k in 0..PAIR_COUNT {
        let wrap = |d: f64| agreement::difference(row_dimension(k), 0.0, d);
        let slope = match (da[k], d0[k], db[k]) {
            (Some(ya), _, Some(yb)) if b > a => Some(wrap(yb - ya) / (b - a)),
            (Some(ya), Some(y0), None) if x0[i] > a => Some(wrap(y0 - ya) / (x0[i] - a)),
            (None, Some(y0), Some(yb)) if b > x0[i] => Some(wrap(yb - y0) / (b - x0[i])),
            _ => None,
        };
        out[k] = slope.map(|s| s * sd).filter(|e| e.is_finite());
    }
    out
}

/// The dimension of row k of the pairs.
fn row_dimension(k: usize) -> Dimension {
    agreement::PAIR_ROWS[k].0.dimension()
}

/// Judge the pairs of `rec` (the reconstruction of `case`), with the spread
/// of the case's uncertain inputs when it has any, and find the inputs
/// that would move each pair most. For a case without uncertain inputs the
/// drivers cost two reconstructions per input: with `drivers` false, or
/// when every pair agrees, they are not computed.
pub fn assess(case: &Case, rec: &Reconstruction, drivers: bool) -> Assessment {
    let priors = agreement::priors_with_stated(case);
    let options = &priors;
    let stated = (!case.uncertain.is_empty()).then(|| Inputs::new(case).ok()).flatten();
    let basis = if stated.is_some() {
        Basis::Stated
    } else {
        Basis::Typical
    };
    let prior = agreement::verdicts(rec, options, None);
    let need = stated.is_some() || (drivers && prior.iter().flatten().any(|v| v.disagrees));
    // effects[i][k]: input i's pull (SI, per sd) on pair k's difference.
    let (inputs, effects) = if need {
        let inputs = match stated {
            Some(inputs) => Some(inputs),
            None => {
                let mut typical = case.clone();
                typical.uncertain = typical_uncertainties(case);
                Inputs::new(&typical).ok()
            }
        };
        match inputs {
            Some(inputs) => {
                let x0 = inputs.nominals();
                let mut ev = Evaluator::new(case, &inputs);
                let e: Vec<[Option<f64>; PAIR_COUNT]> = (0..inputs.len()).map(|i| effects(&mut ev, &x0, i)).collect();
                (Some(inputs), e)
            }
            None => (None, Vec::new()),
        }
    } else {
        (None, Vec::new())
    };
    let verdicts = if basis == Basis::Stated && inputs.is_some() {
        let mut spread = [None; PAIR_COUNT];
        for (k, s) in spread.iter_mut().enumerate() {
            let terms: Vec<f64> = effects.iter().filter_map(|e| e[k]).collect();
            if !terms.is_empty() {
                *s = Some(terms.iter().map(|t| t * t).sum::<f64>().sqrt());
            }
        }
        agreement::verdicts(rec, options, Some(&spread))
    } else {
        prior
    };
    let units = case.units;
    let mut notes = AgreementNotes {
        basis,
        sigmas: options.sigmas,
        pairs: Vec::new(),
        case_path: None,
        combined: Vec::new(),
        combined_inputs_exact: true,
    };
    if let Ok(c) = crate::combine::combine(case) {
        notes.combined = c.shown();
        notes.combined_inputs_exact = c.inputs_exact;
    }
    for (k, v) in verdicts.iter().enumerate() {
        let Some(v) = v else { continue };
        let mut note = PairNote::from_verdict(units, v);
        if let Some(inputs) = &inputs {
            let dim = v.kind.dimension();
            let mut pulls: Vec<(usize, f64)> = effects
                .iter()
                .enumerate()
                .filter_map(|(i, e)| e[k].filter(|x| x.abs() > 0.0).map(|x| (i, x)))
                .collect();
            pulls.sort_by(|a, b| b.1.abs().total_cmp(&a.1.abs()));
            note.drivers = pulls
                .into_iter()
                .take(MAX_DRIVERS)
                .map(|(i, e)| {
                    let input = &inputs.list[i];
                    Driver {
                        input: input.uncertain.path.clone(),
                        unit: input.unit.to_string(),
                        sd: input.to_case(input.sd),
                        effect: units.from_si(e, dim, LengthKind::Vehicle),
                    }
                })
                .collect();
        }
        notes.pairs.push(note);
    }
    let warning = agreement::warning(units, options, &verdicts);
    Assessment {
        notes,
        verdicts,
        warning,
    }
}

/// One reconstruction with its pairs judged as `crash run` reports them:
/// reconstruct, [`assess`] (with `drivers`, the inputs that would move the
/// pairs that disagree most), and the verdict put into the warnings. The
/// command line and the Python package both call this, so they cannot
/// drift apart.
pub fn reconstruct_judged(case: &Case, drivers: bool) -> (Reconstruction, AgreementNotes) {
    let mut rec = crash_core::reconstruct::reconstruct(case);
    let assessment = assess(case, &rec, drivers);
    assessment.apply(&mut rec);
    (rec, assessment.notes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn typical_spreads() {
        // 5 % of 1500 kg; 10 % of 3 m but at least 1 ft; 1 ft for 1 m.
        let (t, ..) = typical(Target::Mass(0), 1500.0).unwrap();
        assert!((t.sd(1500.0) - 75.0).abs() < 1e-9);
        let (t, ..) = typical(Target::SpinDistance(0), 3.0).unwrap();
        assert!((t.sd(3.0) - FOOT).abs() < 1e-12);
        assert!((t.sd(10.0) - 1.0).abs() < 1e-12);
        assert!(typical(Target::Scrape(0), 0.0).is_none());
        assert!(typical(Target::Scrape(0), 0.1).is_some());
        assert!(typical(Target::StiffnessG(0), 1000.0).is_none());
    }

    #[test]
    fn paths_are_the_case_files() {
        for (t, want) in [
            (Target::Mass(0), "vehicle[1].weight"),
            (Target::Crush(1, 2), "vehicle[2].damage.crush[3]"),
            (Target::VehicleFriction, "options.vehicle_friction"),
        ] {
            assert_eq!(path_of(t, UnitSystem::Us), want);
            assert_eq!(crash_case::uncertainty::target_of(want), Some(t));
        }
        assert_eq!(path_of(Target::Mass(1), UnitSystem::Metric), "vehicle[2].mass");
    }
}
