//! Event data recorders (the airbag control module) as evidence beside the
//! site data and the damage data (issue 12): the accuracy the US
//! regulation requires of the recorded elements, and the equations that
//! bring a recording to the reconstruction's quantities.
//!
//! The pure parts (the figures of 49 CFR Part 563 and the conversions,
//! each tested against hand calculations), what a case holds of a
//! recorder ([`Recorder`], read from `[vehicle.edr]` by `crash-case`), the
//! warnings its known limits call for (`warn_inputs`, raised by the reconstruction), and the triples
//! recorder / site (2.1, 2.3) / damage (5.1, 4.6) judged against the
//! recorder's accuracy ([`checks`], docs/edr.md).
//!
//! Axes are the recorders' own (SAE J211/J670, as Part 563 reports them):
//! x forward, y to the right; a frontal impact gives a negative
//! longitudinal delta-V, an impact on the right side a negative lateral one.

use crate::agreement::PairKind;
use crate::case::Case;
use crate::reconstruct::{Notes, Reconstruction};
use crate::trig;
use crate::uncertain::Target;
use crate::units::{Dimension, KMH};
use crate::warning::Code;
use serde::Serialize;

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
    let (s, c) = trig::sin_cos(pdof);
    (-delta_v * c, -delta_v * s)
}

/// What a vehicle's event data recorder reported (SI, the recorder's axes:
/// x forward, y to the right), as `[vehicle.edr]` gives it.
///
/// Invariants kept by its builder (`crash-case`): every value finite; the
/// speed ≥ 0, the time before impact ≥ 0 and ≤ [`PRE_CRASH_INTERVAL`], the
/// deceleration ≥ 0 (all 0 for a speed at impact); the window > 0; no
/// lateral delta-V when the recorder does not record one.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Recorder {
    /// The speed recorded (m/s): the pre-crash sample, or the speed at
    /// impact when [`Recorder::at_impact`].
    pub speed: Option<f64>,
    /// t, how long before impact the speed was recorded (s, ≥ 0).
    pub seconds_before_impact: f64,
    /// a, the deceleration between the sample and impact (m/s², ≥ 0).
    pub deceleration: f64,
    /// The speed was given at impact directly (`impact_speed`).
    pub at_impact: bool,
    /// Maximum longitudinal delta-V (m/s, forward positive).
    pub delta_v_longitudinal: Option<f64>,
    /// Maximum lateral delta-V (m/s, to the right positive).
    pub delta_v_lateral: Option<f64>,
    /// The recorder records a lateral delta-V.
    pub records_lateral: bool,
    /// The delta-V recording window (s), default [`DELTA_V_WINDOW`].
    pub window: f64,
    /// The event was recorded complete (the module says so).
    pub complete: bool,
}

impl Default for Recorder {
    fn default() -> Recorder {
        Recorder {
            speed: None,
            seconds_before_impact: 0.0,
            deceleration: 0.0,
            at_impact: false,
            delta_v_longitudinal: None,
            delta_v_lateral: None,
            records_lateral: true,
            window: DELTA_V_WINDOW,
            complete: true,
        }
    }
}

impl Recorder {
    /// The impact speed the recording gives (m/s): the speed at impact, or
    /// [`impact_speed_from_recorded`] of the pre-crash sample.
    pub fn impact_speed(&self) -> Option<f64> {
        let v = self.speed?;
        Some(if self.at_impact {
            v
        } else {
            impact_speed_from_recorded(v, self.seconds_before_impact, self.deceleration)
        })
    }
}

/// The recorded quantities that meet the branches' results.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum RecorderQuantity {
    /// U_o: the recorder's against 2.1 and 5.1.
    ImpactSpeed,
    /// ΔV_x: the recorder's against 2.3 and 4.6a,b resolved on the body axes.
    DeltaVLongitudinal,
    /// ΔV_y: as the longitudinal.
    DeltaVLateral,
}

impl RecorderQuantity {
    /// All three, in the order the outputs list them.
    pub const ALL: [RecorderQuantity; 3] = [
        RecorderQuantity::ImpactSpeed,
        RecorderQuantity::DeltaVLongitudinal,
        RecorderQuantity::DeltaVLateral,
    ];

    /// The JSON key.
    pub const fn key(self) -> &'static str {
        match self {
            RecorderQuantity::ImpactSpeed => "impact_speed",
            RecorderQuantity::DeltaVLongitudinal => "delta_v_longitudinal",
            RecorderQuantity::DeltaVLateral => "delta_v_lateral",
        }
    }

    /// The plain name.
    pub const fn name(self) -> &'static str {
        match self {
            RecorderQuantity::ImpactSpeed => "impact speed",
            RecorderQuantity::DeltaVLongitudinal => "longitudinal delta-V",
            RecorderQuantity::DeltaVLateral => "lateral delta-V",
        }
    }

    /// The site branch's equation.
    pub const fn site_equation(self) -> &'static str {
        match self {
            RecorderQuantity::ImpactSpeed => "2.1",
            _ => "2.3",
        }
    }

    /// The damage branch's equation for vehicle `i` (0, 1).
    pub const fn damage_equation(self, i: usize) -> &'static str {
        match (self, i) {
            (RecorderQuantity::ImpactSpeed, _) => "5.1",
            (_, 0) => "4.6a",
            _ => "4.6b",
        }
    }

    /// The uncertain input the recorder's value is ([`Target`]).
    pub const fn target(self, i: usize) -> Target {
        match self {
            RecorderQuantity::ImpactSpeed => Target::RecorderSpeed(i),
            RecorderQuantity::DeltaVLongitudinal => Target::RecorderLongitudinal(i),
            RecorderQuantity::DeltaVLateral => Target::RecorderLateral(i),
        }
    }

    /// The pair kind whose branch model errors apply.
    const fn kind(self) -> PairKind {
        match self {
            RecorderQuantity::ImpactSpeed => PairKind::ImpactSpeed,
            _ => PairKind::DeltaV,
        }
    }
}

/// One branch's value judged against the recorder's (SI).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct Judged {
    /// branch − recorder.
    pub difference: f64,
    /// √(σ_branch² + σ_recorder²).
    pub sigma: f64,
    /// k σ.
    pub limit: f64,
    /// |difference| > limit.
    pub disagrees: bool,
}

/// Judge a branch's value against a recorder's.
///
/// Formula: disagrees ⇔ |branch − recorder| > k √(σ_branch² + σ_recorder²),
/// σ_branch the branch's model error at `branch_scale` (the pair's
/// [`crate::agreement::ModelError`]), σ_recorder the recorder's standard
/// uncertainty (Part 563's accuracy by [`Accuracy::standard_uncertainty`],
/// or the case's).
/// Units: SI (m/s).
/// Reference: as [`crate::agreement::judge`]; the accuracy 49 CFR § 563.8.
///
/// # Examples
///
/// 40 mph (17.88 m/s) from 2.1 against 42 mph recorded, σ_site 1 m/s and
/// σ_recorder 0.18 m/s (√(1/3 + 1/12) km/h): σ = 1.016 m/s, 2σ = 2.03 m/s
/// > 0.894 m/s, agreeing.
///
/// ```
/// use crash_core::edr::judge_recorder;
/// use crash_core::units::MPH;
///
/// let j = judge_recorder(40.0 * MPH, 1.0, 42.0 * MPH, 0.179_284, 2.0).unwrap();
/// assert!((j.difference + 2.0 * MPH).abs() < 1e-12);
/// assert!((j.sigma - 1.015_95).abs() < 1e-4 && !j.disagrees);
/// ```
pub fn judge_recorder(
    branch: f64,
    branch_sigma: f64,
    recorder: f64,
    recorder_sigma: f64,
    sigmas: f64,
) -> Option<Judged> {
    if !(branch.is_finite() && recorder.is_finite() && branch_sigma.is_finite() && recorder_sigma.is_finite()) {
        return None;
    }
    let difference = branch - recorder;
    let sigma = branch_sigma.hypot(recorder_sigma);
    let limit = sigmas * sigma;
    Some(Judged {
        difference,
        sigma,
        limit,
        disagrees: difference.abs() > limit,
    })
}

/// One row of the triple recorder / site / damage of one vehicle (SI).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct RecorderRow {
    /// The vehicle (0, 1).
    pub vehicle: usize,
    /// Which quantity.
    pub quantity: RecorderQuantity,
    /// The recorder's value (an impact speed through
    /// [`impact_speed_from_recorded`]; a delta-V as recorded).
    pub recorder: f64,
    /// Its standard uncertainty.
    pub recorder_sigma: f64,
    /// The site branch's value (2.1, or 2.3 on the body axes).
    pub site: Option<f64>,
    /// The damage branch's value (5.1, or 4.6a,b on the body axes).
    pub damage: Option<f64>,
    /// The site value judged against the recorder's (`None`: no site value,
    /// or the site branch was solved with this recorded speed).
    pub site_check: Option<Judged>,
    /// The damage value judged against the recorder's.
    pub damage_check: Option<Judged>,
    /// The site branch used this recorded speed (a run-out was missing):
    /// its value is the recorder's, not independent evidence.
    pub site_from_recorder: bool,
}

/// The surplus of the momentum solution when one impact speed is recorded
/// and both run-outs are known: the other vehicle's speed from momentum
/// with the recorded one ([`crate::momentum::impact_speed_with_known`]) and
/// the crosswise residual, which 2.1 with exact data leaves at 0 (SI).
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct MomentumSurplus {
    /// The vehicle whose impact speed is recorded (0, 1).
    pub known: usize,
    /// Its recorded impact speed.
    pub known_speed: f64,
    /// The other vehicle's impact speed from momentum with it.
    pub other_speed: f64,
    /// The momentum across the other's course left over (as a speed).
    pub residual: f64,
    /// The residual judged against 0 ([`judge_recorder`] with the spread
    /// the recorder's σ and the site's model error give it).
    pub check: Option<Judged>,
}

/// Every recorder row of a result and the momentum surplus.
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct RecorderCheck {
    /// The triples, vehicle 1's first, in the order of [`RecorderQuantity::ALL`].
    pub rows: Vec<RecorderRow>,
    /// The momentum surplus of each recorded impact speed.
    pub surplus: Vec<MomentumSurplus>,
}

impl RecorderCheck {
    /// True when a row or the surplus disagrees.
    pub fn any_disagrees(&self) -> bool {
        self.rows
            .iter()
            .any(|r| r.site_check.is_some_and(|j| j.disagrees) || r.damage_check.is_some_and(|j| j.disagrees))
            || self.surplus.iter().any(|s| s.check.is_some_and(|j| j.disagrees))
    }
}

/// The standard uncertainty of a recorded value: the case's stated spread
/// of that input (`case.uncertain`), else Part 563's accuracy.
///
/// Formula: u = sd of the stated distribution, or
/// [`Accuracy::standard_uncertainty`] of [`SPEED_INDICATED`] or [`DELTA_V`].
/// Units: m/s.
/// Reference: 49 CFR § 563.8, Table III.
pub fn recorder_sigma(case: &Case, target: Target, value: f64) -> f64 {
    if let Some(u) = case.uncertain.iter().find(|u| u.target == target) {
        return u.distribution.sd();
    }
    match target {
        Target::RecorderSpeed(_) => SPEED_INDICATED.standard_uncertainty(value),
        _ => DELTA_V.standard_uncertainty(value),
    }
}

/// The vehicle whose recorded impact speed the site branch solves with,
/// and that speed: when neither vehicle is stopped or fixed, exactly one
/// separation speed is missing, both separation courses are known and a
/// vehicle has a recorded impact speed (the other vehicle's first when both
/// have: the one whose run-out is missing is then found from it).
pub(crate) fn site_known_speed(
    case: &Case,
    speeds: [Option<f64>; 2],
    courses: [Option<f64>; 2],
) -> Option<(usize, f64, usize)> {
    let [v1, v2] = &case.vehicles;
    if v1.stopped || v2.stopped || v1.fixed || v2.fixed || case.together {
        return None;
    }
    if courses.iter().any(Option::is_none) {
        return None;
    }
    let missing = match speeds {
        [None, Some(_)] => 0,
        [Some(_), None] => 1,
        _ => return None,
    };
    let recorded = |i: usize| case.vehicles[i].recorder.as_ref().and_then(Recorder::impact_speed);
    [1 - missing, missing]
        .into_iter()
        .find_map(|k| recorded(k).map(|u| (k, u, missing)))
}

/// The triples and the momentum surplus of a finished result.
///
/// Formula: per row [`judge_recorder`]; the delta-V components by
/// [`body_components`] of each branch's (U_Δ, PDOF); σ_branch the case's
/// model error of the impact-speed or delta-V pair (a component's at the
/// branch's |U_Δ|); the surplus by [`crate::momentum::impact_speed_with_known`],
/// its σ = √((M_k/M_m) |sin(ν_o,k − ν_o,m)| σ_recorder)² + σ_site(U_o,m)²).
/// Units: SI.
/// Reference: docs/edr.md; Fonda 2.1, 2.3, 4.6a,b, 5.1.
pub fn checks(case: &Case, rec: &Reconstruction) -> RecorderCheck {
    let mut out = RecorderCheck::default();
    if case.vehicles.iter().all(|v| v.recorder.is_none()) {
        return out;
    }
    let options = &case.options.agreement;
    let sigmas = options.sigmas;
    let judged = !options.is_off();
    let site_known = site_known_speed(
        case,
        [rec.separation[0].speed, rec.separation[1].speed],
        [rec.separation[0].course, rec.separation[1].course],
    );
    for (i, v) in case.vehicles.iter().enumerate() {
        let Some(r) = &v.recorder else { continue };
        let s = &rec.site.vehicles[i];
        let d = &rec.damage.vehicles[i];
        let components = |dv: Option<f64>, pdof: Option<f64>| Some(body_components(dv?, pdof?));
        let site_c = components(s.delta_v, s.pdof);
        let damage_c = components(d.delta_v, d.pdof);
        for q in RecorderQuantity::ALL {
            let (recorded, site, damage) = match q {
                RecorderQuantity::ImpactSpeed => (r.impact_speed(), s.impact_speed, d.impact_speed),
                RecorderQuantity::DeltaVLongitudinal => {
                    (r.delta_v_longitudinal, site_c.map(|c| c.0), damage_c.map(|c| c.0))
                }
                RecorderQuantity::DeltaVLateral => (r.delta_v_lateral, site_c.map(|c| c.1), damage_c.map(|c| c.1)),
            };
            let Some(recorded) = recorded else { continue };
            let recorder_sigma = recorder_sigma(case, q.target(i), recorded);
            let tol = options.tolerance(q.kind());
            let scale = |value: f64, magnitude: Option<f64>| match q {
                RecorderQuantity::ImpactSpeed => value,
                _ => magnitude.unwrap_or(value),
            };
            let from_recorder = q == RecorderQuantity::ImpactSpeed && site_known.is_some_and(|(k, _, _)| k == i);
            let site_check = site
                .filter(|_| judged && !from_recorder)
                .and_then(|x| judge_recorder(x, tol.site.sigma(scale(x, s.delta_v)), recorded, recorder_sigma, sigmas));
            let damage_check = damage.filter(|_| judged).and_then(|x| {
                judge_recorder(
                    x,
                    tol.damage.sigma(scale(x, d.delta_v)),
                    recorded,
                    recorder_sigma,
                    sigmas,
                )
            });
            out.rows.push(RecorderRow {
                vehicle: i,
                quantity: q,
                recorder: recorded,
                recorder_sigma,
                site,
                damage,
                site_check,
                damage_check,
                site_from_recorder: from_recorder,
            });
        }
        if let Some(surplus) = surplus(case, rec, i, r) {
            out.surplus.push(surplus);
        }
    }
    out
}

/// The momentum surplus of vehicle `k`'s recorded impact speed (see
/// [`checks`]); `None` unless both separation velocities are known, no
/// vehicle is stopped or fixed and the vehicles separated.
fn surplus(case: &Case, rec: &Reconstruction, k: usize, r: &Recorder) -> Option<MomentumSurplus> {
    let [v1, v2] = &case.vehicles;
    if v1.stopped || v2.stopped || v1.fixed || v2.fixed || case.together {
        return None;
    }
    let known_speed = r.impact_speed()?;
    let sep = [
        (rec.separation[0].speed?, rec.separation[0].course?),
        (rec.separation[1].speed?, rec.separation[1].course?),
    ];
    let courses = [v1.approach_course, v2.approach_course];
    let masses = [v1.body.mass, v2.body.mass];
    let (other_speed, residual) = crate::momentum::impact_speed_with_known(sep, courses, masses, k, known_speed);
    let m = 1 - k;
    let options = &case.options.agreement;
    let check = (!options.is_off()).then_some(()).and_then(|_| {
        let lever = masses[k] / masses[m] * trig::sin(courses[k] - courses[m]).abs();
        let from_recorder = lever * recorder_sigma(case, Target::RecorderSpeed(k), known_speed);
        let site = options.tolerance(PairKind::ImpactSpeed).site.sigma(other_speed);
        judge_recorder(residual, site, 0.0, from_recorder, options.sigmas)
    });
    Some(MomentumSurplus {
        known: k,
        known_speed,
        other_speed,
        residual,
        check,
    })
}

/// The estimated duration of the crash pulse of a vehicle from its own
/// inputs: its deepest residual crush over its recorded speed change.
///
/// Formula: T ≈ 2 C_max / |ΔV|, |ΔV| = √(ΔV_x² + ΔV_y²): a constant
/// deceleration that removes ΔV over the crush depth C_max takes 2 C/ΔV.
/// Residual crush is less than the dynamic crush (rebound), so the estimate
/// is low, and the warning it raises conservative. \[CHOICE\]
/// Units: C in m, ΔV in m/s; returns s.
/// Reference: uniform deceleration (s = ½ v t); docs/edr.md, Limits.
///
/// # Examples
///
/// 0.40 m of crush and 40 km/h (11.11 m/s): T = 0.8 / 11.11 = 72 ms.
///
/// ```
/// use crash_core::edr::estimated_pulse;
/// use crash_core::units::KMH;
///
/// assert!((estimated_pulse(0.40, 40.0 * KMH) - 0.072).abs() < 1e-12);
/// ```
pub fn estimated_pulse(crush: f64, delta_v: f64) -> f64 {
    2.0 * crush / delta_v.abs()
}

/// The warnings a recording's known limits call for, from the inputs:
/// an incomplete event, a window shorter than the estimated pulse, a speed
/// under braking, a value at the end of its required range.
pub(crate) fn warn_inputs(case: &Case, notes: &mut Notes) {
    for (i, v) in case.vehicles.iter().enumerate() {
        let Some(r) = &v.recorder else { continue };
        let n = i + 1;
        let has_delta_v = r.delta_v_longitudinal.is_some() || r.delta_v_lateral.is_some();
        if has_delta_v && !r.complete {
            notes.warn(Code::RecorderIncomplete, |_| {
                format!("vehicle {n}: its recorder marks the event incomplete: the recorded delta-V may miss the end of the pulse (rebound) or a later event, and read low")
            });
        }
        let dv = r
            .delta_v_longitudinal
            .unwrap_or(0.0)
            .hypot(r.delta_v_lateral.unwrap_or(0.0));
        let deepest = v
            .damage
            .as_ref()
            .map_or(0.0, |d| d.crush().iter().fold(0.0f64, |a, &c| a.max(c)));
        // A longitudinal-only recorder gives the whole delta-V only of a
        // frontal or rear impact: elsewhere its part would overstate T.
        let whole = r.records_lateral
            || v.damage
                .as_ref()
                .is_some_and(|d| matches!(d.face, crate::case::Face::Front | crate::case::Face::Rear));
        if has_delta_v && whole && dv > 0.0 && deepest > 0.0 {
            let pulse = estimated_pulse(deepest, dv);
            if pulse > r.window {
                notes.warn(Code::RecorderWindowShort, |show| {
                    format!(
                        "vehicle {n}: the crash pulse estimated from its deepest crush {} and recorded delta-V {} lasts about {:.0} ms (2 C/ΔV), longer than the recording window {:.0} ms: the recorded delta-V may miss the end of the pulse and read low",
                        show.length(deepest),
                        show.speed(dv),
                        pulse * 1000.0,
                        r.window * 1000.0
                    )
                });
            }
        }
        if r.speed.is_some() && !r.at_impact && r.deceleration > 0.0 {
            notes.warn(Code::RecorderSpeedBraking, |_| {
                format!(
                    "vehicle {n}: braking at {:.2} g between the recorded speed and impact: a recorder speed from wheel speeds can read high or low under braking (wheel slip, ABS cycling); check it against the site data",
                    r.deceleration / crate::units::G
                )
            });
        }
        let clipped = [r.delta_v_longitudinal, r.delta_v_lateral]
            .into_iter()
            .flatten()
            .any(|x| x.abs() >= DELTA_V_RANGE)
            || r.speed.is_some_and(|s| s >= SPEED_RANGE);
        if clipped {
            notes.warn(Code::RecorderRange, |_| {
                format!("vehicle {n}: a recorded value is at or beyond the range Part 563 requires (±100 km/h delta-V, 200 km/h speed): it may be clipped, and its accuracy is not required there")
            });
        }
    }
}

/// The warnings of the finished result: the site branch solved with a
/// recorded speed, a recorder row or the momentum surplus disagreeing.
pub(crate) fn warn_results(case: &Case, rec: &Reconstruction, notes: &mut Notes) {
    if case.vehicles.iter().all(|v| v.recorder.is_none()) {
        return;
    }
    let check = checks(case, rec);
    let bad: Vec<&RecorderRow> = check
        .rows
        .iter()
        .filter(|r| r.site_check.is_some_and(|j| j.disagrees) || r.damage_check.is_some_and(|j| j.disagrees))
        .collect();
    if !bad.is_empty() {
        notes.warn(Code::RecorderDisagrees, |show| {
            let list: Vec<String> = bad
                .iter()
                .map(|r| {
                    let mut parts = Vec::new();
                    for (what, eq, value, j) in [
                        ("site", r.quantity.site_equation(), r.site, r.site_check),
                        (
                            "damage",
                            r.quantity.damage_equation(r.vehicle),
                            r.damage,
                            r.damage_check,
                        ),
                    ] {
                        if let (Some(x), Some(j)) = (value, j) {
                            if j.disagrees {
                                parts.push(format!(
                                    "{what} {} ({eq}) differs by {} beyond ±{}",
                                    show.speed(x),
                                    show.speed(j.difference),
                                    show.speed(j.limit)
                                ));
                            }
                        }
                    }
                    format!(
                        "{}, vehicle {}: recorder {} ± {} (1 σ); {}",
                        r.quantity.name(),
                        r.vehicle + 1,
                        show.speed(r.recorder),
                        show.speed(r.recorder_sigma),
                        parts.join(", ")
                    )
                })
                .collect();
            format!(
                "the event data recorder disagrees beyond {} σ of its accuracy and the branch's model error: {}",
                case.options.agreement.sigmas,
                list.join("; ")
            )
        });
    }
    for s in check.surplus.iter().filter(|s| s.check.is_some_and(|j| j.disagrees)) {
        notes.warn(Code::RecorderMomentumResidual, |show| {
            format!(
                "vehicle {}'s recorded impact speed {} leaves {} of momentum across vehicle {}'s course (as a speed) beyond ±{}: the recorder, the separation data and the approach courses do not all agree (momentum with the known speed gives vehicle {} {})",
                s.known + 1,
                show.speed(s.known_speed),
                show.speed(s.residual.abs()),
                2 - s.known,
                show.speed(s.check.map_or(0.0, |j| j.limit)),
                2 - s.known,
                show.speed(s.other_speed)
            )
        });
    }
}

/// The dimension of every recorded value (a speed).
pub const DIMENSION: Dimension = Dimension::Speed;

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
