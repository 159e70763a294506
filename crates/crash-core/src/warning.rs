//! Warnings: checks the paper asks for, with a stable code and a plain message.

use crate::units::{Dimension, LengthKind, UnitSystem};
use serde::Serialize;

/// The stable code of a warning: one variant per check, its string form
/// (`crash run --json`, `docs/output.md`) written once here, so that the
/// compiler finds every use (issue 11). `crash_report::warnings` explains
/// each one.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Code {
    /// `no_site_data`
    NoSiteData,
    /// `axial_impact`
    AxialImpact,
    /// `courses_close`
    CoursesClose,
    /// `negative_impact_speed`
    NegativeImpactSpeed,
    /// `momentum_inconsistent`
    MomentumInconsistent,
    /// `momentum_rejected`
    MomentumRejected,
    /// `coulomb_exceeded`
    CoulombExceeded,
    /// `pdof_disagrees`
    PdofDisagrees,
    /// `pdof_limited`
    PdofLimited,
    /// `pdof_not_colinear`
    PdofNotColinear,
    /// `rebound_exceeded`
    ReboundExceeded,
    /// `restitution_implausible`
    RestitutionImplausible,
    /// `no_centroid`
    NoCentroid,
    /// `yaw_rate_assumed_zero`
    YawRateAssumedZero,
    /// `no_damage_data`
    NoDamageData,
    /// `oblique_profile_invalid`
    ObliqueProfileInvalid,
    /// `scrape_below_friction_limit`
    ScrapeBelowFrictionLimit,
    /// `separation_speed_given`
    SeparationSpeedGiven,
    /// `no_spin_solution`
    NoSpinSolution,
    /// `fixed_object`
    FixedObject,
    /// `both_stopped`
    BothStopped,
    /// `stopped_residual`
    StoppedResidual,
    /// `combined_runout`
    CombinedRunout,
    /// `second_runout_ignored`
    SecondRunoutIgnored,
    /// `contour_reconstructed`
    ContourReconstructed,
    /// `axial_simplification`
    AxialSimplification,
    /// `no_speed_change`
    NoSpeedChange,
    /// `implausible_input`
    ImplausibleInput,
    /// `implausible_result`
    ImplausibleResult,
    /// `no_final_deceleration`
    NoFinalDeceleration,
    /// `spin_not_converged`
    SpinNotConverged,
    /// `spin_below_fit`
    SpinBelowFit,
    /// `pdof_from_undamaged_side`
    PdofFromUndamagedSide,
    /// `crash3_g_replaced`
    Crash3GReplaced,
    /// `scrape_dominates`
    ScrapeDominates,
    /// `spin_outside_fit`
    SpinOutsideFit,
    /// `pairs_disagree`
    PairsDisagree,
    /// `recorder_incomplete`
    RecorderIncomplete,
    /// `recorder_window_short`
    RecorderWindowShort,
    /// `recorder_speed_braking`
    RecorderSpeedBraking,
    /// `recorder_range`
    RecorderRange,
    /// `site_from_recorder`
    SiteFromRecorder,
    /// `recorder_disagrees`
    RecorderDisagrees,
    /// `recorder_momentum_residual`
    RecorderMomentumResidual,
}

impl Code {
    /// Every code, in the order of `docs/output.md`.
    pub const ALL: [Code; 44] = [
        Code::NoSiteData,
        Code::AxialImpact,
        Code::CoursesClose,
        Code::NegativeImpactSpeed,
        Code::MomentumInconsistent,
        Code::MomentumRejected,
        Code::CoulombExceeded,
        Code::PdofDisagrees,
        Code::PdofLimited,
        Code::PdofNotColinear,
        Code::ReboundExceeded,
        Code::RestitutionImplausible,
        Code::NoCentroid,
        Code::YawRateAssumedZero,
        Code::NoDamageData,
        Code::ObliqueProfileInvalid,
        Code::ScrapeBelowFrictionLimit,
        Code::SeparationSpeedGiven,
        Code::NoSpinSolution,
        Code::FixedObject,
        Code::BothStopped,
        Code::StoppedResidual,
        Code::CombinedRunout,
        Code::SecondRunoutIgnored,
        Code::ContourReconstructed,
        Code::AxialSimplification,
        Code::NoSpeedChange,
        Code::ImplausibleInput,
        Code::ImplausibleResult,
        Code::NoFinalDeceleration,
        Code::SpinNotConverged,
        Code::SpinBelowFit,
        Code::PdofFromUndamagedSide,
        Code::Crash3GReplaced,
        Code::ScrapeDominates,
        Code::SpinOutsideFit,
        Code::PairsDisagree,
        Code::RecorderIncomplete,
        Code::RecorderWindowShort,
        Code::RecorderSpeedBraking,
        Code::RecorderRange,
        Code::SiteFromRecorder,
        Code::RecorderDisagrees,
        Code::RecorderMomentumResidual,
    ];

    /// The stable string form, as the JSON writes it.
    pub const fn as_str(self) -> &'static str {
        match self {
            Code::NoSiteData => "no_site_data",
            Code::AxialImpact => "axial_impact",
            Code::CoursesClose => "courses_close",
            Code::NegativeImpactSpeed => "negative_impact_speed",
            Code::MomentumInconsistent => "momentum_inconsistent",
            Code::MomentumRejected => "momentum_rejected",
            Code::CoulombExceeded => "coulomb_exceeded",
            Code::PdofDisagrees => "pdof_disagrees",
            Code::PdofLimited => "pdof_limited",
            Code::PdofNotColinear => "pdof_not_colinear",
            Code::ReboundExceeded => "rebound_exceeded",
            Code::RestitutionImplausible => "restitution_implausible",
            Code::NoCentroid => "no_centroid",
            Code::YawRateAssumedZero => "yaw_rate_assumed_zero",
            Code::NoDamageData => "no_damage_data",
            Code::ObliqueProfileInvalid => "oblique_profile_invalid",
            Code::ScrapeBelowFrictionLimit => "scrape_below_friction_limit",
            Code::SeparationSpeedGiven => "separation_speed_given",
            Code::NoSpinSolution => "no_spin_solution",
            Code::FixedObject => "fixed_object",
            Code::BothStopped => "both_stopped",
            Code::StoppedResidual => "stopped_residual",
            Code::CombinedRunout => "combined_runout",
            Code::SecondRunoutIgnored => "second_runout_ignored",
            Code::ContourReconstructed => "contour_reconstructed",
            Code::AxialSimplification => "axial_simplification",
            Code::NoSpeedChange => "no_speed_change",
            Code::ImplausibleInput => "implausible_input",
            Code::ImplausibleResult => "implausible_result",
            Code::NoFinalDeceleration => "no_final_deceleration",
            Code::SpinNotConverged => "spin_not_converged",
            Code::SpinBelowFit => "spin_below_fit",
            Code::PdofFromUndamagedSide => "pdof_from_undamaged_side",
            Code::Crash3GReplaced => "crash3_g_replaced",
            Code::ScrapeDominates => "scrape_dominates",
            Code::SpinOutsideFit => "spin_outside_fit",
            Code::PairsDisagree => "pairs_disagree",
            Code::RecorderIncomplete => "recorder_incomplete",
            Code::RecorderWindowShort => "recorder_window_short",
            Code::RecorderSpeedBraking => "recorder_speed_braking",
            Code::RecorderRange => "recorder_range",
            Code::SiteFromRecorder => "site_from_recorder",
            Code::RecorderDisagrees => "recorder_disagrees",
            Code::RecorderMomentumResidual => "recorder_momentum_residual",
        }
    }

    /// The code whose string form is `s`.
    pub fn parse(s: &str) -> Option<Code> {
        Code::ALL.into_iter().find(|c| c.as_str() == s)
    }
}

impl std::fmt::Display for Code {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(self.as_str())
    }
}

impl Serialize for Code {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(self.as_str())
    }
}

/// `warning.code == "pairs_disagree"` reads as it did when codes were strings.
impl PartialEq<&str> for Code {
    fn eq(&self, other: &&str) -> bool {
        self.as_str() == *other
    }
}

impl PartialEq<str> for Code {
    fn eq(&self, other: &str) -> bool {
        self.as_str() == other
    }
}

/// One warning of a reconstruction. The code is stable (scripts match on
/// it); the message is for a person and quotes values in the case's units.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Warning {
    /// The stable code; its string form (e.g. `pairs_disagree`) is what
    /// docs/output.md lists.
    pub code: Code,
    /// The plain message, with values in the case's units.
    pub message: String,
}

/// Formats SI values in the case's units for messages.
#[derive(Clone, Copy, Debug)]
pub struct Show(pub UnitSystem);

impl Show {
    fn value(self, si: f64, dim: Dimension, kind: LengthKind, decimals: usize) -> String {
        let v = self.0.from_si(si, dim, kind);
        let sym = self.0.symbol(dim, kind);
        format!("{v:.decimals$} {sym}")
    }
    /// A speed (m/s) in mph or km/h, one decimal: "25.2 mph".
    pub fn speed(self, si: f64) -> String {
        self.value(si, Dimension::Speed, LengthKind::Vehicle, 1)
    }
    /// An angle (rad) in degrees, one decimal: "25.0°".
    pub fn angle(self, si: f64) -> String {
        format!("{:.1}°", si.to_degrees())
    }
    /// A force (N) in lb or N, no decimals: "60432 lb".
    pub fn force(self, si: f64) -> String {
        self.value(si, Dimension::Force, LengthKind::Vehicle, 0)
    }
    /// A vehicle length (m) in in or m, one decimal: "12.0 in".
    pub fn length(self, si: f64) -> String {
        self.value(si, Dimension::Length, LengthKind::Vehicle, 1)
    }
}
