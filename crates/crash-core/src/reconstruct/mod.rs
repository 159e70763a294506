//! A whole reconstruction: the site branch (run-out → momentum, eqs. 1–2)
//! and the damage branch (crush → energy → ΔV, eqs. 3–5), kept
//! independent so that every quantity comes out twice, and the paired
//! outputs that compare them.

mod damage_branch;
pub mod fast;
mod separation;
mod site;

use crate::angle::clock;
use crate::case::{Case, Mode, Vehicle};
use crate::units::Dimension;
use crate::warning::Code;
use crate::warning::{Show, Warning};
use crate::{crush, spin};
use serde::Serialize;

/// Where the force direction used by the damage branch came from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum PdofSource {
    /// The PDOF from the momentum solution (2.3), credible by Coulomb's law.
    Momentum,
    /// The PDOF estimated on the vehicle.
    Estimated,
    /// The estimated PDOF, limited to Coulomb's friction angle.
    EstimatedLimited,
    /// No estimate given: along the normal of the damaged face.
    Normal,
    /// CRASH3: the user's PDOF after its ≤ 7.5° colinearity adjustment.
    Crash3Adjusted,
}

/// The separation state of one vehicle from its trajectory (1.1–1.9) or
/// the given values: the trajectory evidence that both branches read (the
/// site branch for 2.1–2.7, the damage branch for 5.1). SI units; `None`
/// where the case does not allow the value (the warnings say why).
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct Separation {
    /// The run-out solution (1.1–1.9), when a trajectory was given.
    pub runout: Option<spin::Runout>,
    /// U_s (m/s), given or 1.6a.
    pub speed: Option<f64>,
    /// ψ̇_s (rad/s), given or 1.6b.
    pub yaw_rate: Option<f64>,
    /// ν_s (rad) used: given, or vehicle 1's when the vehicles did not separate.
    pub course: Option<f64>,
}

/// What the site branch (`site.rs`: momentum, eqs. 2.1–2.7) found for one
/// vehicle, from the separation velocities, the approach courses and the
/// masses; the lever arm and peak force also read the damage location and
/// width (the paper's 2.5–2.7 do), never the crush energy.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct SiteVehicle {
    /// U_o (m/s), 2.1.
    pub impact_speed: Option<f64>,
    /// U_Δ (m/s), 2.3.
    pub delta_v: Option<f64>,
    /// ξ_Δ (rad) from the own approach course, 2.3.
    pub delta_v_direction: Option<f64>,
    /// PDOF (rad, body axes) from 2.3.
    pub pdof: Option<f64>,
    /// ξ_r (rad), 2.4, from the momentum PDOF.
    pub force_angle_from_normal: Option<f64>,
    /// h (m), 4.5a, with the momentum force direction (used in 2.6, 2.7).
    pub lever_arm: Option<f64>,
    /// F (N), 2.5.
    pub peak_force: Option<f64>,
}

/// The site branch's result (`site.rs`, eqs. 2.1–2.7): the momentum
/// solution from the separation velocities. Its checks (CRASH3's
/// common-velocity check and its verdict) are here too: they judge the
/// momentum solution with the site evidence alone.
#[derive(Clone, Copy, Debug, Default, PartialEq, Serialize)]
pub struct SiteResult {
    /// What was found for vehicle 1 and vehicle 2.
    pub vehicles: [SiteVehicle; 2],
    /// U_Δo (m/s), the closing speed, 2.2 with the 2.1 speeds.
    pub closing_speed: Option<f64>,
    /// ξ_Δo (rad), the direction of the closing velocity from ν_o1, 2.2.
    pub closing_direction: Option<f64>,
    /// ε from the trajectories, 2.7.
    pub restitution: Option<f64>,
    /// U_Δs (m/s), 2.6.
    pub separation_speed_at_centroid: Option<f64>,
    /// CRASH3's separation speed of the mass centres along the force line (m/s).
    pub common_velocity_check: Option<f64>,
    /// True when CRASH3's common-velocity check rejected the momentum solution.
    pub momentum_rejected: bool,
}

/// What the damage branch (`damage_branch.rs`: crush, energy and ΔV, eqs.
/// 3.2–5.1) found for one vehicle, from the crush, the stiffness, the
/// masses and the adopted force direction. The force direction is the
/// momentum PDOF (2.3) where the paper adopts it (revised mode, credible by
/// Coulomb's law: [`PdofSource::Momentum`]); the approach speed 5.1 also
/// reads the separation velocity ([`Separation`]).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct DamageVehicle {
    /// Adopted PDOF (rad, body axes).
    pub pdof: Option<f64>,
    /// Where the adopted PDOF came from.
    pub pdof_source: Option<PdofSource>,
    /// ξ_Δ (rad) of the adopted force direction, from the own approach course.
    pub delta_v_direction: Option<f64>,
    /// ξ_n − estimated PDOF (rad): the examination half of the 2.4 pair.
    pub force_angle_estimated: Option<f64>,
    /// ξ_c (rad), the crush direction from the normal used for 3.2c,d and 3.5.
    pub crush_angle: Option<f64>,
    /// E_c (J), 3.2b over the profile as used (converted when oblique).
    pub crush_energy: Option<f64>,
    /// CRASH3's (1 + tan² α), capped; 1 in the revised treatment.
    pub oblique_factor: Option<f64>,
    /// Energy-equivalent speed √(2 E_c / M) (m/s).
    pub energy_equivalent_speed: Option<f64>,
    /// C* (m), 3.3.
    pub mean_crush: Option<f64>,
    /// The crush profile reconstructed for a vehicle with no crush data (m).
    pub reconstructed_crush: Option<Vec<f64>>,
    /// Crush centroid (x, y) in body axes (m): from the damage location and
    /// profile, for every damaged vehicle (the site branch reads the same
    /// location for its lever arm), or from the reconstructed contour.
    pub crush_centroid: Option<(f64, f64)>,
    /// h (m), 4.5a, with the adopted force direction.
    pub lever_arm: Option<f64>,
    /// γ, 4.5b.
    pub effective_mass_factor: Option<f64>,
    /// U'_Δ (m/s), 4.6a/b.
    pub delta_v: Option<f64>,
    /// ψ̇'_s (rad/s), 4.6c.
    pub yaw_rate: Option<f64>,
    /// U'_o (m/s), 5.1.
    pub impact_speed: Option<f64>,
    /// Crosswise residual of 5.1 (m/s), near 0 when consistent.
    pub crosswise_residual: Option<f64>,
    /// F_c' (N), 3.5.
    pub crush_force: Option<f64>,
}

/// The damage branch's result (`damage_branch.rs`, eqs. 3.2–5.1).
#[derive(Clone, Debug, Default, PartialEq, Serialize)]
pub struct DamageResult {
    /// What was found for vehicle 1 and vehicle 2.
    pub vehicles: [DamageVehicle; 2],
    /// U_Δo (m/s), 2.2 with the 5.1 speeds.
    pub closing_speed: Option<f64>,
    /// ξ_Δo (rad) from ν_o1, 2.2 with the 5.1 speeds.
    pub closing_direction: Option<f64>,
    /// E* (J), 4.3b.
    pub equivalent_energy: Option<f64>,
    /// R_s, 4.3b.
    pub scraping_factor: Option<f64>,
    /// The rebound factor applied in 4.3b.
    pub rebound_factor: Option<f64>,
    /// ε of the damage branch: 3.4, the user's, or CRASH3's 0.
    pub restitution: Option<f64>,
    /// U'_Δs (m/s), 4.6d.
    pub separation_speed_at_centroid: Option<f64>,
    /// ż_o (m/s), the closing speed of the crush centroids along the force
    /// line from damage alone, 4.3a with effective masses: Δż / (1 + ε).
    pub closing_speed_at_centroid: Option<f64>,
}

/// The whole result of a reconstruction, SI units, typed by its evidence:
/// the separation state both branches read, then each branch's own result.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Reconstruction {
    /// The mode the case was reconstructed in.
    pub mode: Mode,
    /// The separation state of vehicle 1 and vehicle 2 (1.1–1.9).
    pub separation: [Separation; 2],
    /// The site branch (momentum, 2.1–2.7).
    pub site: SiteResult,
    /// The damage branch (crush → energy → ΔV, 3.2–5.1).
    pub damage: DamageResult,
    /// U_s (m/s) of a vehicle whose separation speed was missing, solved by
    /// the site branch from momentum with the other's recorded impact speed
    /// and its separation course (issue 12,
    /// [`crate::momentum::speeds_with_known_and_course`]; warning
    /// `site_from_recorder`). `separation[i].speed` (given or 1.6a) stays
    /// `None` for it: this is momentum's value, not the run-out's.
    pub separation_speed_from_momentum: [Option<f64>; 2],
    /// The warnings raised, in the order found (plausibility of the inputs,
    /// the branches, plausibility of the results, then the pairs).
    pub warnings: Vec<Warning>,
}

/// One quantity found from site data and from damage data.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Pair {
    /// Which unit the values are in.
    #[serde(skip)]
    pub dimension: Dimension,
    /// The half from site data (eqs. 1–2), SI.
    pub site: Option<f64>,
    /// The half from damage data (eqs. 3–5), SI.
    pub damage: Option<f64>,
    /// Equation number of the site half, e.g. "2.1".
    pub site_equation: &'static str,
    /// Equation number of the damage half, e.g. "5.1".
    pub damage_equation: &'static str,
    /// Which kind of pair it is.
    #[serde(skip)]
    pub kind: crate::agreement::PairKind,
    /// The vehicle (0, 1) of a per-vehicle pair; `None` for the whole impact.
    #[serde(skip)]
    pub vehicle: Option<usize>,
}

impl Pair {
    /// damage − site, when both exist.
    pub fn difference(&self) -> Option<f64> {
        Some(self.damage? - self.site?)
    }
}

impl Reconstruction {
    /// The paired outputs of the paper's two tables, in its order (the rows
    /// of [`crate::agreement::PAIR_ROWS`]).
    pub fn pairs(&self) -> Vec<Pair> {
        crate::agreement::pair_values(self)
            .iter()
            .map(|p| Pair {
                dimension: p.kind.dimension(),
                site: p.site,
                damage: p.damage,
                site_equation: p.kind.site_equation(),
                damage_equation: p.kind.damage_equation(p.vehicle),
                kind: p.kind,
                vehicle: p.vehicle,
            })
            .collect()
    }

    /// Clock direction of the PDOF reported for vehicle i: the momentum
    /// PDOF where there is one, else the damage branch's.
    pub fn pdof_clock(&self, i: usize) -> Option<f64> {
        self.site.vehicles[i].pdof.or(self.damage.vehicles[i].pdof).map(clock)
    }
}

/// Collects warnings with the case's units at hand.
pub(crate) struct Notes {
    pub(crate) show: Show,
    pub(crate) list: Vec<Warning>,
    /// Write each warning's message; `false`: the code alone (a sampler
    /// reads only codes, and a message costs more than many equations).
    pub(crate) messages: bool,
}

impl Notes {
    /// Raise `code`; its message is formatted only when messages are kept.
    pub(crate) fn warn(&mut self, code: Code, message: impl FnOnce(&Show) -> String) {
        let message = if self.messages {
            message(&self.show)
        } else {
            String::new()
        };
        self.list.push(Warning { code, message });
    }
}

/// Heading at impact: ψ_o = ν_o − β_o.
pub(crate) fn heading(v: &Vehicle) -> f64 {
    v.approach_course - v.approach_sideslip
}

/// Reconstruct a validated case in its mode.
///
/// The site branch uses only the trajectories, courses and masses (plus the
/// damage location for 2.6/2.7); the damage branch only the crush, masses
/// and force direction (plus the separation velocities for 5.1), so that
/// every paired quantity comes from independent evidence.
///
/// # Examples
///
/// The [crate-level example](crate#example-a-whole-reconstruction) builds
/// a right-angle intersection case by hand and reconstructs it.
pub fn reconstruct(case: &Case) -> Reconstruction {
    let mut rec = Reconstruction::blank(case.mode);
    reconstruct_into(case, &mut rec);
    rec
}

/// [`reconstruct`] into an existing result, reusing its warnings' storage,
/// which then allocates nothing unless a warning is raised.
pub fn reconstruct_into(case: &Case, rec: &mut Reconstruction) {
    reconstruct_with(case, rec, true);
}

/// [`reconstruct_into`] with warnings as codes alone (every `message`
/// empty): the samplers' path. The values and the codes, in their order,
/// are those of [`reconstruct`] (tested); no warning text is formatted.
pub fn reconstruct_codes_into(case: &Case, rec: &mut Reconstruction) {
    reconstruct_with(case, rec, false);
}

fn reconstruct_with(case: &Case, rec: &mut Reconstruction, messages: bool) {
    let mut list = std::mem::take(&mut rec.warnings);
    list.clear();
    let mut notes = Notes {
        show: Show(case.units),
        list,
        messages,
    };
    crate::plausibility::inputs(case, &mut notes);
    crate::edr::warn_inputs(case, &mut notes);
    // Each stage writes into the reused result: no copy of it a sample.
    rec.mode = case.mode;
    separation::separation(case, &mut rec.separation, &mut notes);
    site::site_branch(
        case,
        &rec.separation,
        &mut rec.site,
        &mut rec.separation_speed_from_momentum,
        &mut notes,
    );
    damage_branch::damage_branch(case, &rec.separation, &rec.site, &mut rec.damage, &mut notes);
    crate::plausibility::results(case, &rec.site, &rec.damage, &mut notes);
    // The recorder's triples read the whole result (issue 12).
    crate::edr::warn_results(case, rec, &mut notes);
    // Last: the pairs judged against the branches' model errors.
    if messages {
        crate::agreement::check(case, rec, &mut notes.list);
    } else if crate::agreement::any_disagree(case, rec) {
        notes.list.push(Warning {
            code: crate::agreement::CODE,
            message: String::new(),
        });
    }
    rec.warnings = notes.list;
}

/// The crush centroid of vehicle i's damage as located and measured (body
/// axes, m), for every damaged vehicle: the damage location serves both
/// branches (2.6/2.7 and 4.5) and the combined run-out.
pub(crate) fn located_centroid(case: &Case, i: usize) -> Option<(f64, f64)> {
    let v = &case.vehicles[i];
    v.damage.as_ref().map(|d| crush::damage_centroid(v, d))
}

impl Reconstruction {
    /// A result with nothing computed yet.
    pub fn blank(mode: Mode) -> Reconstruction {
        Reconstruction {
            mode,
            separation: Default::default(),
            site: SiteResult::default(),
            damage: DamageResult::default(),
            separation_speed_from_momentum: [None; 2],
            warnings: Vec::new(),
        }
    }
}
