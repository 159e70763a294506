//! Every output quantity once: its JSON key, its label in the report, its
//! equation, its dimension and how to read it from a result. The JSON
//! result, the readable report and the comparison all walk these lists, so
//! a quantity cannot be labelled one way in one output and another in the
//! next.

use crash_core::agreement::PairKind;
use crash_core::angle::clock;
use crash_core::reconstruct::Reconstruction;
use crash_core::units::Dimension;

/// Where a quantity appears in the readable report.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Section {
    /// "Separation (site data)".
    Separation,
    /// "Momentum solution (site data)".
    Momentum,
    /// "Damage solution (crush data)".
    Damage,
    /// Not a row of the report (shown another way there).
    None,
}

impl Section {
    /// The section's heading in the readable and HTML reports.
    pub fn title(self) -> &'static str {
        match self {
            Section::Separation => "Separation (site data)",
            Section::Momentum => "Momentum solution (site data)",
            Section::Damage => "Damage solution (crush data)",
            Section::None => "",
        }
    }

    /// The three result sections, in the reports' order.
    pub const RESULTS: [Section; 3] = [Section::Separation, Section::Momentum, Section::Damage];
}

/// How a per-vehicle output is read: from the result, for vehicle i (0, 1).
pub type VehicleGet = fn(&Reconstruction, usize) -> Option<f64>;

/// How a whole-case output is read from the result.
pub type CaseGet = fn(&Reconstruction) -> Option<f64>;

/// One output quantity, read by `G` ([`VehicleGet`] or [`CaseGet`]).
pub struct Field<G> {
    /// JSON key (a flat key of the object it belongs to).
    pub key: &'static str,
    /// Label in the report, with the paper's symbol.
    pub label: &'static str,
    /// Equation number, or "" for derived displays.
    pub eq: &'static str,
    /// The dimension of the value (its unit follows the case's system).
    pub dim: Dimension,
    /// Where the readable report shows it.
    pub section: Section,
    /// The nested JSON object the value is written in (`"spin"`), or `None`
    /// for a key of the object itself.
    pub group: Option<&'static str>,
    /// How the value (SI) is read from a result.
    pub get: G,
}

const fn f<G: Copy>(
    key: &'static str,
    label: &'static str,
    eq: &'static str,
    dim: Dimension,
    section: Section,
    get: G,
) -> Field<G> {
    Field {
        key,
        label,
        eq,
        dim,
        section,
        group: None,
        get,
    }
}

/// A field written in the nested JSON object `group`.
const fn nested<G: Copy>(group: &'static str, field: Field<G>) -> Field<G> {
    Field {
        group: Some(group),
        ..field
    }
}

impl Field<VehicleGet> {
    /// The value (SI) for vehicle i (0, 1) of a result.
    pub fn value(&self, rec: &Reconstruction, i: usize) -> Option<f64> {
        (self.get)(rec, i)
    }
}

impl Field<CaseGet> {
    /// The value (SI) of a result.
    pub fn value(&self, rec: &Reconstruction) -> Option<f64> {
        (self.get)(rec)
    }
}

use Dimension::{Angle, Energy, Force, Length, Ratio, Speed, Time, YawRate};
use Section::{Damage, Momentum, Separation};

/// Per-vehicle quantities, in the report's order (JSON objects are keyed,
/// so their order there does not matter).
#[rustfmt::skip]
pub const VEHICLE: &[Field<VehicleGet>] = &[
    // Separation, from the run-out.
    f("separation_speed", "U_s, separation speed", "1.6a", Speed, Separation, |r, i| r.separation[i].speed),
    f("separation_yaw_rate", "ψ̇_s, separation yaw rate", "1.6b", YawRate, Separation, |r, i| r.separation[i].yaw_rate),
    nested("spin", f("spin_time", "T, spin time", "1.6c", Time, Separation, |r, i| r.separation[i].runout.filter(|r| r.method != crash_core::spin::RunoutMethod::Slide).map(|r| r.spin_time))),
    nested("spin", f("post_spin_speed", "U_f, post-spin speed", "1.1", Speed, Separation, |r, i| r.separation[i].runout.map(|r| r.post_spin_speed))),
    nested("spin", f("post_spin_time", "post-spin time U_f/θμg", "1.1", Time, Separation, |r, i| r.separation[i].runout.map(|r| r.post_spin_time))),
    nested("spin", f("rho_star", "ρ*, instant-centre radius (kin)", "1.9", Ratio, Separation, |r, i| r.separation[i].runout.map(|r| r.rho_star).filter(|x| x.is_finite()))),
    // Momentum solution.
    f("impact_speed", "U_o, impact speed", "2.1", Speed, Momentum, |r, i| r.site.vehicles[i].impact_speed),
    f("delta_v", "U_Δ, delta-V", "2.3", Speed, Momentum, |r, i| r.site.vehicles[i].delta_v),
    f("delta_v_direction", "ξ_Δ, delta-V direction from course", "2.3", Angle, Momentum, |r, i| r.site.vehicles[i].delta_v_direction),
    f("force_angle_from_normal", "ξ_r, force angle from normal", "2.4", Angle, Momentum, |r, i| r.site.vehicles[i].force_angle_from_normal),
    f("lever_arm_site", "h, force-line offset (momentum)", "4.5a", Length, Momentum, |r, i| r.site.vehicles[i].lever_arm),
    f("peak_force", "F, peak force", "2.5", Force, Momentum, |r, i| r.site.vehicles[i].peak_force),
    // Damage solution.
    f("crush_angle", "ξ_c, crush angle from normal", "3.2c", Angle, Damage, |r, i| r.damage.vehicles[i].crush_angle),
    f("crush_energy", "E_c, crush energy", "3.2b", Energy, Damage, |r, i| r.damage.vehicles[i].crush_energy),
    f("oblique_factor", "1 + tan² α (CRASH3 factor)", "4.3b", Ratio, Damage, |r, i| r.damage.vehicles[i].oblique_factor),
    f("energy_equivalent_speed", "EES, energy-equivalent speed", "", Speed, Damage, |r, i| r.damage.vehicles[i].energy_equivalent_speed),
    f("mean_crush", "C*, mean crush", "3.3", Length, Damage, |r, i| r.damage.vehicles[i].mean_crush),
    f("crush_force", "F_c', crush force", "3.5", Force, Damage, |r, i| r.damage.vehicles[i].crush_force),
    nested("crush_centroid", f("x", "crush centroid x (forward)", "", Length, Damage, |r, i| r.damage.vehicles[i].crush_centroid.map(|c| c.0))),
    nested("crush_centroid", f("y", "crush centroid y (right)", "", Length, Damage, |r, i| r.damage.vehicles[i].crush_centroid.map(|c| c.1))),
    f("lever_arm", "h, force-line offset", "4.5a", Length, Damage, |r, i| r.damage.vehicles[i].lever_arm),
    f("effective_mass_factor", "γ, effective mass factor", "4.5b", Ratio, Damage, |r, i| r.damage.vehicles[i].effective_mass_factor),
    f("delta_v_damage", "U'_Δ, delta-V", "4.6a,b", Speed, Damage, |r, i| r.damage.vehicles[i].delta_v),
    f("delta_v_direction_damage", "ξ'_Δ, delta-V direction from course", "", Angle, Damage, |r, i| r.damage.vehicles[i].delta_v_direction),
    f("yaw_rate_damage", "ψ̇'_s, separation yaw rate", "4.6c", YawRate, Damage, |r, i| r.damage.vehicles[i].yaw_rate),
    f("impact_speed_damage", "U'_o, impact speed", "5.1", Speed, Damage, |r, i| r.damage.vehicles[i].impact_speed),
    f("crosswise_residual_damage", "  crosswise residual", "5.1", Speed, Damage, |r, i| r.damage.vehicles[i].crosswise_residual),
    // Shown another way in the report.
    f("pdof_clock", "PDOF clock", "2.3", Ratio, Section::None, |r, i| r.site.vehicles[i].pdof.or(r.damage.vehicles[i].pdof).map(clock)),
    f("pdof", "PDOF from momentum", "2.3", Angle, Section::None, |r, i| r.site.vehicles[i].pdof),
    f("pdof_damage", "PDOF used by the damage branch", "", Angle, Section::None, |r, i| r.damage.vehicles[i].pdof),
    f("force_angle_estimated", "ξ_n − estimated PDOF", "", Angle, Section::None, |r, i| r.damage.vehicles[i].force_angle_estimated),
];

/// Whole-case quantities.
#[rustfmt::skip]
pub const CASE: &[Field<CaseGet>] = &[
    f("closing_speed", "U_Δo, closing speed", "2.2", Speed, Momentum, |r| r.site.closing_speed),
    nested("separation_speed_at_centroid", f("site", "U_Δs, separation at crush centroids", "2.6", Speed, Momentum, |r| r.site.separation_speed_at_centroid)),
    nested("restitution", f("site", "ε, restitution from trajectories", "2.7", Ratio, Momentum, |r| r.site.restitution)),
    nested("restitution", f("damage", "ε', restitution", "3.4", Ratio, Damage, |r| r.damage.restitution)),
    f("scraping_factor", "R_s, scraping factor", "4.3b", Ratio, Damage, |r| r.damage.scraping_factor),
    f("rebound_factor", "rebound factor", "4.3b", Ratio, Damage, |r| r.damage.rebound_factor),
    f("equivalent_energy", "E*, equivalent energy", "4.3b", Energy, Damage, |r| r.damage.equivalent_energy),
    nested("separation_speed_at_centroid", f("damage", "U'_Δs, separation at centroids", "4.6d", Speed, Damage, |r| r.damage.separation_speed_at_centroid)),
    f("closing_speed_damage", "closing speed", "2.2+5.1", Speed, Damage, |r| r.damage.closing_speed),
    f("closing_speed_at_centroid_damage", "ż_o, centroid closing speed", "4.3a", Speed, Damage, |r| r.damage.closing_speed_at_centroid),
    f("closing_direction", "closing direction from ν_o1", "2.2", Angle, Section::None, |r| r.site.closing_direction),
    f("closing_direction_damage", "closing direction from ν_o1", "2.2+5.1", Angle, Section::None, |r| r.damage.closing_direction),
    f("common_velocity_check", "CRASH3 common-velocity check", "", Speed, Section::None, |r| r.site.common_velocity_check),
];

/// The plain name of a row of the paired outputs
/// (`crash_core::agreement::PAIR_ROWS`), e.g. "impact speed, vehicle 1":
/// the JSON's `pairs[].quantity`, the reports' pair rows, refine's and
/// combine's rows.
pub fn pair_quantity(kind: PairKind, vehicle: Option<usize>) -> String {
    crash_core::agreement::row_name(kind, vehicle)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashSet;

    #[test]
    fn flat_keys_are_unique() {
        let mut seen = HashSet::new();
        for f in VEHICLE.iter().filter(|f| f.group.is_none()) {
            assert!(seen.insert(f.key), "duplicate {}", f.key);
        }
        let mut seen = HashSet::new();
        for f in CASE.iter().filter(|f| f.group.is_none()) {
            assert!(seen.insert(f.key), "duplicate {}", f.key);
        }
    }

    #[test]
    fn pair_names() {
        assert_eq!(pair_quantity(PairKind::ImpactSpeed, Some(1)), "impact speed, vehicle 2");
        assert_eq!(pair_quantity(PairKind::Restitution, None), "coefficient of restitution");
    }
}
