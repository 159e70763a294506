//! The samplers' fast path: the reconstruction of one sample of a case
//! whose shape is known, with what the samples share computed once.
//!
//! A [`Kernel`] is compiled once per case from the case and the inputs a
//! sampler varies ([`Target`]s). It supports the common shape of an
//! angular two-vehicle impact: both vehicles moving (none fixed, stopped,
//! or stuck together), both with a separation course and a run-out or a
//! given separation speed, both damaged with crush measured on one face
//! (no corner). Any other case is
//! refused with its reason ([`Unsupported`]) and reconstructed by
//! [`super::reconstruct_codes_into`] as before.
//!
//! For a supported case, [`Kernel::reconstruct_into`] follows the path
//! that the branches take when every step gives its value (the happy
//! path), calling the same equation functions with the same arguments in
//! the same order, so that every value is the full reconstruction's bit
//! for bit (the oracle test `crash-mc/tests/kernel_oracle.rs` compares
//! every field on random cases). It differs in what it leaves out:
//!
//! - **warnings**: none are raised (a warning never changes a value; a
//!   sampler reads warnings only for a sample with an output missing, and
//!   then reconstructs that sample again in full);
//! - **repeated trigonometry**: sin(ν_s,i − ν_o,i) and its cosine once for
//!   2.1, 2.3 and 5.1; the crush angle's sine and cosine once for 3.2–3.5;
//!   the lever arm's (sin, cos) φ shared with 2.7's cos ξ_Δ and with 5.1's
//!   (sin, cos) ξ_Δ wherever φ is that same value (β = 0);
//! - **stages of fixed inputs once per case**: the sine and cosine of the
//!   fixed courses' difference (2.1, 2.2), Coulomb's angle (2.4), each
//!   damage's surface normal, and, when the sampler does not vary them, the
//!   crush centroids and the profiles' sums (3.3, 3.5);
//! - **the two vehicles in SIMD lanes**: wherever both vehicles take the
//!   same trigonometric function of their own angle (or one vehicle two
//!   alike), the two angles go through one `wide::f64x2` call
//!   (`trig::pair_sin_cos` and its kin, which give the scalar's bits in
//!   each lane), and both oblique crush conversions run in the two lanes
//!   of one loop (`crush::pair_oblique_crush_energy_from_trig`);
//! - **checks that only warn**: the force directions are the damage
//!   branch's own choice (`damage_branch::chosen_pdofs`) without
//!   the checks `adopted_pdofs` adds for its warnings.
//!
//! Where a step would not give its value (no separation speed, an axial
//! impact, no speed change, CRASH3's rejection of the momentum solution,
//! an oblique conversion that fails, no restitution from 2.7), it returns
//! `false` and the sample is reconstructed in full.

use super::{DamageResult, DamageVehicle, PdofSource, Reconstruction, Separation, SiteResult, SiteVehicle};
use crate::angle::wrap;
use crate::case::{Case, Damage, Mode, Oblique, ReboundFactor};
use crate::trig;
use crate::uncertain::Target;
use crate::{crush, damage, momentum, spin};
use std::f64::consts::PI;

mod quad;
pub use quad::{Quad, QuadSite, QuadTotals, QuadVehicle, MAX_POINTS};

/// Vehicle `i`'s crush centroid as located ([`crush::damage_centroid`]).
fn damage_centroid_of(case: &Case, i: usize) -> (f64, f64) {
    let v = &case.vehicles[i];
    let d = v.damage.as_ref().expect("a kernel's case has both damages");
    crush::damage_centroid(v, d)
}

/// Why a case is not evaluated by the [`Kernel`] (it is reconstructed in
/// full instead).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Unsupported {
    /// A vehicle is a fixed object.
    FixedObject,
    /// A vehicle is marked stopped.
    Stopped,
    /// The vehicles did not separate.
    Together,
    /// A vehicle has neither a run-out nor a given separation speed.
    NoSeparationSpeed,
    /// A vehicle has no separation course.
    NoSeparationCourse,
    /// A vehicle has no damage, or no crush measured.
    NoCrush,
    /// A damage has a corner part.
    Corner,
    /// The fixed approach courses are within the axial limit: the momentum
    /// solution never applies.
    Axial,
    /// A vehicle has an event data recorder (its triples and the momentum
    /// with a known speed are the full path's, issue 12).
    Recorder,
}

impl std::fmt::Display for Unsupported {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Unsupported::FixedObject => "a fixed object",
            Unsupported::Stopped => "a stopped vehicle",
            Unsupported::Together => "vehicles that did not separate",
            Unsupported::NoSeparationSpeed => "a vehicle without a run-out or a separation speed",
            Unsupported::NoSeparationCourse => "a vehicle without a separation course",
            Unsupported::NoCrush => "a vehicle without measured crush",
            Unsupported::Corner => "a corner damage",
            Unsupported::Axial => "an axial impact",
            Unsupported::Recorder => "an event data recorder",
        })
    }
}

/// Outputs a sampler does not read, which the kernel then leaves out
/// (`None`): each costs a trigonometric call or two a sample.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct Skip {
    /// ξ_Δo of both branches (`site.closing_direction`,
    /// `damage.closing_direction`): an arctangent each.
    pub closing_directions: bool,
    /// CRASH3's common-velocity check in revised mode
    /// (`site.common_velocity_check`; CRASH3 mode needs it to reject).
    pub common_velocity_check: bool,
}

/// What the kernel computed that the model error's move of 5.1 reads
/// again (`crash_mc::model_error`).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Extras {
    /// (sin, cos) of each vehicle's damage ξ_Δ as 5.1 used it.
    pub damage_direction_trig: [(f64, f64); 2],
}

/// The fast path compiled for one case: its shape checked and the stages
/// whose inputs never vary computed once.
#[derive(Clone, Debug)]
pub struct Kernel {
    skip: Skip,
    /// sin(ν_o1 − ν_o2) (2.1) and (sin, cos)(ν_o2 − ν_o1) (2.2), when
    /// neither approach course varies.
    courses: Option<(f64, (f64, f64))>,
    /// Coulomb's angle arctan μ_v (2.4), when μ_v does not vary.
    coulomb: Option<f64>,
    /// Each vehicle's stages of inputs that do not vary.
    fixed: [Fixed; 2],
}

/// What one vehicle's damage gives from inputs a sampler does not vary
/// (computed once per case): in examples/uncertain-intersection.toml both
/// crush profiles and centroids.
#[derive(Clone, Copy, Debug)]
struct Fixed {
    /// ξ_n, [`Damage::surface_normal`] (a face is never sampled).
    normal: f64,
    /// [`crush::damage_centroid`], when neither the profile, the offset
    /// nor the front axle (the face's position) varies.
    centroid: Option<(f64, f64)>,
    /// The profile's sums, when the profile does not vary.
    profile: Option<ProfileSums>,
    /// The profile in lanes (every lane alike), when it does not vary and
    /// has at most [`MAX_POINTS`] points: what the four-lane kernel's
    /// oblique conversion reads.
    lanes: Option<quad::ProfileLanes>,
}

/// A crush profile's sums, as `vehicle_crush` computes them.
#[derive(Clone, Copy, Debug)]
struct ProfileSums {
    /// Σ w_j (m).
    width: f64,
    /// [`crush::crushed_area`] (m²).
    area: f64,
    /// [`crush::mean_crush_measured`] (m), for 3.5.
    mean_measured: f64,
}

impl ProfileSums {
    fn of(d: &Damage) -> ProfileSums {
        let (widths, depths) = (d.profile.segment_widths(), d.profile.depths());
        ProfileSums {
            width: widths.iter().sum(),
            area: crush::crushed_area(widths, depths),
            mean_measured: crush::mean_crush_measured(widths, depths),
        }
    }
}

impl Kernel {
    /// Compile the fast path for `case` with the inputs `varying` (the
    /// targets a sampler writes into the case; every other input keeps the
    /// value it has in `case`).
    pub fn new(case: &Case, varying: &[Target]) -> Result<Kernel, Unsupported> {
        if case.together {
            return Err(Unsupported::Together);
        }
        // The impact first, then the damage, then the site data.
        if case.vehicles.iter().any(|v| v.fixed) {
            return Err(Unsupported::FixedObject);
        }
        if case.vehicles.iter().any(|v| v.stopped) {
            return Err(Unsupported::Stopped);
        }
        if case.vehicles.iter().any(|v| v.recorder.is_some()) {
            return Err(Unsupported::Recorder);
        }
        for v in &case.vehicles {
            match &v.damage {
                Some(d) if d.corner.is_some() => return Err(Unsupported::Corner),
                Some(d) if d.profile.is_measured() => {}
                _ => return Err(Unsupported::NoCrush),
            }
        }
        for v in &case.vehicles {
            if v.trajectory.is_none() && v.separation_speed.is_none() {
                return Err(Unsupported::NoSeparationSpeed);
            }
            if v.separation_course.is_none() {
                return Err(Unsupported::NoSeparationCourse);
            }
        }
        let varies = |t: fn(&Target) -> bool| varying.iter().any(t);
        let courses = if varies(|t| matches!(t, Target::ApproachCourse(_))) {
            None
        } else {
            let [v1, v2] = &case.vehicles;
            let (c1, c2) = (v1.approach_course, v2.approach_course);
            let d = trig::sin(c1 - c2);
            if axial(case) || d.abs() < 1e-12 {
                return Err(Unsupported::Axial);
            }
            Some((d, trig::sin_cos(c2 - c1)))
        };
        let coulomb = (!varies(|t| matches!(t, Target::VehicleFriction)))
            .then(|| momentum::coulomb_limit(case.options.vehicle_friction));
        let fixed = [0, 1].map(|i| {
            let v = &case.vehicles[i];
            let d = v.damage.as_ref().expect("checked above: both damaged");
            let profile_varies = varying
                .iter()
                .any(|t| matches!(*t, Target::DamageWidth(j) | Target::Crush(j, _) if j == i));
            let placed_varies = varying
                .iter()
                .any(|t| matches!(*t, Target::DamageOffset(j) | Target::FrontAxle(j) if j == i));
            Fixed {
                normal: d.surface_normal(),
                centroid: (!profile_varies && !placed_varies).then(|| crush::damage_centroid(v, d)),
                profile: (!profile_varies).then(|| ProfileSums::of(d)),
                lanes: (!profile_varies).then(|| quad::ProfileLanes::of(d)).flatten(),
            }
        });
        Ok(Kernel {
            skip: Skip::default(),
            courses,
            coulomb,
            fixed,
        })
    }

    /// The same kernel leaving out the outputs of `skip`.
    pub fn skipping(self, skip: Skip) -> Kernel {
        Kernel { skip, ..self }
    }

    /// Reconstruct `case` (of the shape this kernel was compiled for, with
    /// the fixed inputs unchanged) into `rec`: every value that
    /// [`super::reconstruct_codes_into`] gives, bit for bit, and no
    /// warnings (and `None` for the outputs it skips). Returns `None` when
    /// a step has no value: `rec` is then incomplete and the sample must be
    /// reconstructed in full.
    pub fn reconstruct_into(&self, case: &Case, rec: &mut Reconstruction) -> Option<Extras> {
        self.reconstruct_from(case, None, rec)
    }

    /// [`Kernel::reconstruct_into`] with the run-outs' solutions given:
    /// `runouts[i]` must be what vehicle i's run-out solve gives (its
    /// `Ok`; `None` for an error or no run-out), as [`runouts_x4`] gives
    /// them for four samples at once. The same values, bit for bit.
    pub fn reconstruct_with_runouts_into(
        &self,
        case: &Case,
        runouts: [Option<spin::Runout>; 2],
        rec: &mut Reconstruction,
    ) -> Option<Extras> {
        self.reconstruct_from(case, Some(runouts), rec)
    }

    /// The run-outs given, or solved here (`None`). One function for both
    /// entries, so that the branches below have one caller each (and are
    /// inlined into it, as before the entries were two).
    fn reconstruct_from(
        &self,
        case: &Case,
        given: Option<[Option<spin::Runout>; 2]>,
        rec: &mut Reconstruction,
    ) -> Option<Extras> {
        rec.mode = case.mode;
        rec.warnings.clear();
        let runout = |i: usize| match given {
            Some(runouts) => runouts[i],
            None => runout(case, i),
        };
        if !separation(case, runout, &mut rec.separation) {
            return None;
        }
        let shared = self.site(case, rec)?;
        damage(case, &shared, &self.fixed, self.skip, rec)
    }

    /// The site branch's happy path (`site.rs`): 2.1–2.7.
    fn site(&self, case: &Case, rec: &mut Reconstruction) -> Option<Shared> {
        let [v1, v2] = &case.vehicles;
        // The result is written where it stays (`rec.site`), not built and
        // then moved in (a copy of ≈ 300 bytes a sample). Destructured
        // without `..`, so that a field added to `SiteResult` must be set.
        let Reconstruction {
            separation: sep,
            site:
                SiteResult {
                    vehicles,
                    closing_speed,
                    closing_direction,
                    restitution: site_restitution,
                    separation_speed_at_centroid,
                    common_velocity_check,
                    momentum_rejected,
                },
            ..
        } = rec;
        let (Some(u_s1), Some(u_s2), Some(nu_s1), Some(nu_s2)) =
            (sep[0].speed, sep[1].speed, sep[0].course, sep[1].course)
        else {
            return None;
        };
        let (c1, c2) = (v1.approach_course, v2.approach_course);
        let r = v2.body.mass / v1.body.mass;
        let (d, closing_trig) = match self.courses {
            Some(fixed) => fixed,
            None => {
                let d = trig::sin(c1 - c2);
                if axial(case) || d.abs() < 1e-12 {
                    return None;
                }
                (d, trig::sin_cos(c2 - c1))
            }
        };
        // (sin, cos)(ν_s,i − ν_o,i): 2.1, 2.3 and 5.1 share them. Paired by
        // approach course, not by vehicle: in the uncertain intersection
        // example ν_s,i − ν_o,i is within ±0.78 (no reduction) for one
        // vehicle and not for the other, and so is the cross difference, so
        // each pair is two differences alike (a pair takes the short path
        // only when both angles do; measured: by vehicle, +60 a sample).
        let [own_1, cross_21] = trig::pair_sin_cos([nu_s1 - c1, nu_s2 - c1]);
        let [own_2, cross_12] = trig::pair_sin_cos([nu_s2 - c2, nu_s1 - c2]);
        let (own, sines) = ([own_1, own_2], [[own_1.0, cross_12.0], [cross_21.0, own_2.0]]);
        let (u_o1, u_o2) = momentum::impact_speeds_from_sines([u_s1, u_s2], sines, d, r);
        let changes = momentum::speed_changes_from_trig([u_s1, u_s2], own, [u_o1, u_o2]);
        if changes[0].0 < super::site::NO_SPEED_CHANGE {
            return None;
        }
        let speeds = [u_o1, u_o2];
        let limit = self
            .coulomb
            .unwrap_or_else(|| momentum::coulomb_limit(case.options.vehicle_friction));
        let mut centroids = [(0.0, 0.0); 2];
        let mut levers = [0.0; 2];
        let mut cos_xi = [0.0; 2];
        // The lever arms' force directions φ = β + ξ_Δ, both in one call.
        let phis = [v1.approach_sideslip + changes[0].1, v2.approach_sideslip + changes[1].1];
        let phi_trigs = trig::pair_sin_cos(phis);
        for i in 0..2 {
            let v = &case.vehicles[i];
            let dmg = v.damage.as_ref()?;
            let fixed = &self.fixed[i];
            let (dv, xi) = changes[i];
            let pdof = momentum::pdof(v.approach_sideslip, xi);
            centroids[i] = fixed.centroid.unwrap_or_else(|| crush::damage_centroid(v, dmg));
            // The lever arm's force direction β + ξ_Δ is ξ_Δ itself when
            // β = 0: then its cosine is 2.7's cos ξ_Δ, bit for bit.
            let (phi, phi_trig) = (phis[i], phi_trigs[i]);
            cos_xi[i] = if phi.to_bits() == xi.to_bits() {
                phi_trig.1
            } else {
                trig::cos(xi)
            };
            levers[i] = damage::lever_arm_from_trig(centroids[i], phi_trig);
            vehicles[i] = SiteVehicle {
                impact_speed: Some(speeds[i]),
                delta_v: Some(dv),
                delta_v_direction: Some(xi),
                pdof: Some(pdof),
                force_angle_from_normal: Some(momentum::force_angle_from_normal(fixed.normal, pdof)),
                lever_arm: Some(levers[i]),
                peak_force: Some(momentum::peak_force(dv, dmg.stiffness_width(), 1.0, v.body.mass)),
            };
        }
        let (closing, closing_dir) = closing_velocity(u_o1, u_o2, closing_trig, self.skip);
        // CRASH3's common-velocity check (`crash3_rejects`); cos(ν_s1 − e1)
        // is also vehicle 1's in 2.6.
        let e1 = c1 + changes[0].1;
        // With vehicle 2's cos(ν_s2 − (ν_o2 + ξ_Δ2)) of 2.6 in one call.
        let to_force_lines = [nu_s1 - e1, nu_s2 - (c2 + changes[1].1)];
        let [cos_11, cos_22] = trig::pair_cos(to_force_lines);
        let check = case.mode == Mode::Crash3 || !self.skip.common_velocity_check;
        let sep_cm = check.then(|| u_s1 * cos_11 - u_s2 * trig::cos(nu_s2 - e1));
        if case.mode == Mode::Crash3 && sep_cm.is_some_and(|x| x.abs() > case.options.common_velocity_limit) {
            return None;
        }
        // 2.6, 2.7 (`centroids`).
        let mut sep_c = 0.0;
        let mut approach = 0.0;
        for i in 0..2 {
            let v = &case.vehicles[i];
            // None: taken as 0 in 2.6 (the full path warns).
            let yaw = sep[i].yaw_rate.unwrap_or(0.0);
            // cos(ν_s − (ν_o + ξ_Δ)) as `centroid_separation_term` computes it.
            let (u_s, cos_to_force_line) = [(u_s1, cos_11), (u_s2, cos_22)][i];
            let h = levers[i];
            sep_c += momentum::centroid_separation_term_from_cos(u_s, cos_to_force_line, h, yaw);
            approach += momentum::centroid_approach_term_from_cos(speeds[i], cos_xi[i], h, v.approach_yaw_rate);
        }
        let restitution = momentum::restitution_from_trajectories(sep_c, approach)?;
        *closing_speed = Some(closing);
        *closing_direction = closing_dir;
        *site_restitution = Some(restitution);
        *separation_speed_at_centroid = Some(sep_c);
        *common_velocity_check = sep_cm.filter(|_| !self.skip.common_velocity_check);
        *momentum_rejected = false;
        Some(Shared {
            own,
            closing_trig,
            centroids,
            limit,
        })
    }
}

/// What the site branch computed that the damage branch reads again.
struct Shared {
    /// (sin, cos)(ν_s,i − ν_o,i), for 5.1.
    own: [(f64, f64); 2],
    /// (sin, cos)(ν_o2 − ν_o1), for 2.2 with the 5.1 speeds.
    closing_trig: (f64, f64),
    /// Each vehicle's crush centroid as located (body axes, m).
    centroids: [(f64, f64); 2],
    /// Coulomb's angle arctan μ_v.
    limit: f64,
}

/// Approach courses within the axial limit of parallel or opposed: no
/// momentum solution (`site.rs`, `impact_speeds`).
fn axial(case: &Case) -> bool {
    let [v1, v2] = &case.vehicles;
    let between = wrap(v1.approach_course - v2.approach_course).abs();
    between.min(PI - between) < case.options.axial_limit
}

/// Both vehicles' run-outs solved one by one, as
/// [`Kernel::reconstruct_into`] solves them: what
/// [`Kernel::reconstruct_with_runouts_into`] and
/// [`Kernel::reconstruct_x4_into`] take (`None` without a run-out or
/// without a solution).
pub fn runouts(case: &Case) -> [Option<spin::Runout>; 2] {
    [runout(case, 0), runout(case, 1)]
}

/// Vehicle `i`'s run-out solved (`separation.rs`): `None` without a
/// run-out or without a solution.
fn runout(case: &Case, i: usize) -> Option<spin::Runout> {
    let v = &case.vehicles[i];
    let t = v.trajectory.as_ref()?;
    let lever = spin::lever_arm(case.options.lever_arm, v.body.front_axle, v.body.rear_axle);
    match case.mode {
        Mode::Revised => spin::solve_revised(t, v.body.yaw_radius, lever, case.options.rho_cap),
        Mode::Crash3 => spin::solve_crash3(t, v.body.yaw_radius, lever),
    }
    .ok()
}

/// Vehicle `i`'s run-out of a case as the lane solvers take it; `None`
/// without a run-out or in CRASH3 mode.
fn revised_runout(case: &Case, i: usize) -> Option<spin::RevisedRunout<'_>> {
    let v = &case.vehicles[i];
    let t = v.trajectory.as_ref().filter(|_| case.mode == Mode::Revised)?;
    Some(spin::RevisedRunout {
        trajectory: t,
        yaw_radius: v.body.yaw_radius,
        lever: spin::lever_arm(case.options.lever_arm, v.body.front_axle, v.body.rear_axle),
        rho_cap: case.options.rho_cap,
    })
}

/// The run-outs of both vehicles of four cases (four samples of a case of
/// a kernel's shape) in SIMD lanes, each vehicle's four in one call of
/// [`spin::solve_revised_x4`]: for each case, what
/// [`Kernel::reconstruct_into`] would solve, bit for bit, to pass to
/// [`Kernel::reconstruct_with_runouts_into`]. `None` when a vehicle has no
/// run-out or a case is in CRASH3 mode (solve them one by one then).
pub fn runouts_x4(cases: [&Case; 4]) -> Option<[[Option<spin::Runout>; 2]; 4]> {
    let [a, b, c, d] = cases;
    // Each vehicle in the four samples together: its run-outs take alike
    // numbers of rounds (in examples/uncertain-intersection.toml one
    // vehicle 1 or 2, the other 6 or 7), and a call runs its slowest
    // lane's.
    let [a0, b0, c0, d0] = spin::solve_revised_x4([
        revised_runout(a, 0)?,
        revised_runout(b, 0)?,
        revised_runout(c, 0)?,
        revised_runout(d, 0)?,
    ]);
    let [a1, b1, c1, d1] = spin::solve_revised_x4([
        revised_runout(a, 1)?,
        revised_runout(b, 1)?,
        revised_runout(c, 1)?,
        revised_runout(d, 1)?,
    ]);
    Some([
        [a0.ok(), a1.ok()],
        [b0.ok(), b1.ok()],
        [c0.ok(), c1.ok()],
        [d0.ok(), d1.ok()],
    ])
}

/// Both separation states (`separation.rs`) from the run-outs' solutions
/// (`runout(i)`, asked in vehicle order as needed): `false` when a
/// vehicle has no separation speed (neither given nor from its run-out).
fn separation(case: &Case, runout: impl Fn(usize) -> Option<spin::Runout>, out: &mut [Separation; 2]) -> bool {
    for (i, (v, o)) in case.vehicles.iter().zip(out.iter_mut()).enumerate() {
        let runout = runout(i);
        let speed = v.separation_speed.or(runout.map(|r| r.separation_speed));
        if speed.is_none() {
            return false;
        }
        *o = Separation {
            runout,
            speed,
            yaw_rate: v.separation_yaw_rate.or(runout.map(|r| r.yaw_rate)),
            course: v.separation_course,
        };
    }
    true
}

/// One vehicle's crush quantities (`damage_branch.rs`, `crush_of`).
#[derive(Clone, Copy)]
struct Crush {
    energy: f64,
    factor: f64,
    mean: f64,
    force: f64,
}

/// The damage branch's happy path (`damage_branch.rs`): 3.2–5.1.
fn damage(case: &Case, shared: &Shared, fixed: &[Fixed; 2], skip: Skip, rec: &mut Reconstruction) -> Option<Extras> {
    let crash3 = case.mode == Mode::Crash3;
    let factor_mode = crash3 || case.options.oblique == Oblique::Factor;
    let limit = shared.limit;
    // The result is written where it stays (`rec.damage`), not built and
    // then moved in: the move was two `memcpy` calls a sample (≈ 176
    // instructions). Destructured without `..`, so that a field added to
    // `DamageResult` must be set here.
    let Reconstruction {
        separation,
        site,
        damage:
            DamageResult {
                vehicles,
                closing_speed,
                closing_direction,
                equivalent_energy,
                scraping_factor,
                rebound_factor,
                restitution,
                separation_speed_at_centroid,
                closing_speed_at_centroid,
            },
        ..
    } = rec;
    let site = &*site;
    let (Some(d1), Some(d2)) = (&case.vehicles[0].damage, &case.vehicles[1].damage) else {
        return None;
    };
    let damages = [d1, d2];
    // The branch's own choice of force directions, without the checks
    // that only warn (a warning never changes a value).
    let adopted = super::damage_branch::chosen_pdofs(case, site, limit, [fixed[0].normal, fixed[1].normal]);
    let mut crushes = [Crush {
        energy: 0.0,
        factor: 1.0,
        mean: 0.0,
        force: 0.0,
    }; 2];
    let Directions { angles, trig, energies } = Directions::of(case, damages, fixed, adopted, factor_mode);
    let damage_direction_trig = [trig[0].xi, trig[1].xi];
    for i in 0..2 {
        // Written in place: the copy of a `DamageVehicle` out of the call
        // cost ≈ 50 instructions a vehicle.
        crushes[i] = vehicle_crush(
            case,
            shared,
            &fixed[i],
            i,
            damages[i],
            (&angles[i], &trig[i]),
            energies.map(|e| e[i]),
            factor_mode,
            &mut vehicles[i],
        )?;
    }
    // ε, R_s, the rebound factor and E* (`equivalent_energy`).
    let total_crush: f64 = crushes.iter().map(|c| c.mean).sum();
    let mean_crush = total_crush / 2.0;
    let eps = match case.mode {
        Mode::Crash3 => 0.0,
        Mode::Revised => case
            .options
            .restitution
            .unwrap_or_else(|| damage::restitution_from_crush(mean_crush)),
    };
    let r_s = match case.mode {
        Mode::Crash3 => 1.0,
        Mode::Revised => {
            let mut scrape = 0.0;
            for d in damages {
                scrape += d.scrape;
            }
            damage::scraping_factor(scrape, case.options.vehicle_friction, total_crush)
        }
    };
    let reading = if crash3 {
        ReboundFactor::Barrier
    } else {
        case.options.rebound_factor
    };
    let rebound = damage::rebound_factor(eps, reading);
    let factored: f64 = crushes.iter().map(|c| c.energy * c.factor).sum();
    let e_star = damage::equivalent_energy(factored, r_s, rebound);
    // ΔV (4.6a,b) and the centroid speeds (4.6d, 4.3a) (`delta_vs`).
    let [v1, v2] = &case.vehicles;
    let gamma = [0, 1].map(|i| vehicles[i].effective_mass_factor.unwrap_or(1.0));
    let r = v2.body.mass / v1.body.mass;
    let dv1 = damage::delta_v_from_energy(e_star, v1.body.mass, r, gamma);
    let dvs = [dv1, dv1 / r];
    let inverse_mass_sum = dv1 * (1.0 / gamma[0] + 1.0 / (r * gamma[1]));
    // Yaw rates (4.6c) and approach speeds (5.1) (`approach_speeds`).
    let mut approach = [0.0; 2];
    for i in 0..2 {
        let v = &case.vehicles[i];
        let o = &mut vehicles[i];
        let u_s = separation[i].speed?;
        o.delta_v = Some(dvs[i]);
        o.yaw_rate = Some(damage::yaw_rate_from_damage(
            dvs[i],
            o.lever_arm.unwrap_or(0.0),
            v.body.yaw_radius,
            v.approach_yaw_rate,
        ));
        // No axial rounding: the courses are outside the axial limit here.
        // ξ_Δ's (sin, cos) from `vehicle_crush`.
        let (u_o, residual) = damage::approach_speed_from_trig(u_s, shared.own[i], dvs[i], damage_direction_trig[i]);
        o.impact_speed = Some(u_o);
        o.crosswise_residual = Some(residual);
        approach[i] = u_o;
    }
    let (closing, closing_dir) = closing_velocity(approach[0], approach[1], shared.closing_trig, skip);
    *closing_speed = Some(closing);
    *closing_direction = closing_dir;
    *equivalent_energy = Some(e_star);
    *scraping_factor = Some(r_s);
    *rebound_factor = Some(rebound);
    *restitution = Some(eps);
    *separation_speed_at_centroid = Some(eps * inverse_mass_sum / (1.0 + eps));
    *closing_speed_at_centroid = Some(inverse_mass_sum / (1.0 + eps));
    Some(Extras { damage_direction_trig })
}

/// One vehicle's angles in the damage branch at its adopted force
/// direction (`vehicle_crush`).
struct Angles {
    pdof: f64,
    source: PdofSource,
    /// ξ_r, the force from the surface normal (3.2–3.5).
    xi_r: f64,
    /// The lever arm's angle φ = PDOF − 180°.
    phi: f64,
    /// ξ_Δ = φ − β, wrapped (5.1).
    xi: f64,
}

impl Angles {
    fn of(v: &crate::case::Vehicle, normal: f64, (pdof, source): (f64, PdofSource)) -> Angles {
        let phi = pdof - PI;
        Angles {
            pdof,
            source,
            xi_r: momentum::force_angle_from_normal(normal, pdof),
            phi,
            xi: wrap(phi - v.approach_sideslip),
        }
    }
}

/// The (sin, cos) of one vehicle's [`Angles`].
struct AnglesTrig {
    /// ξ_r's, for the oblique conversion (unused in factor mode).
    xi_r: (f64, f64),
    /// ξ_Δ's by `angle::sin_cos` (5.1's, and the model error's).
    xi: (f64, f64),
    /// φ's: ξ_Δ's when φ is ξ_Δ (β = 0 and no wrapping), bit for bit.
    phi: (f64, f64),
}

/// Both vehicles' angles in the damage branch, their trigonometry and, in
/// the oblique conversion's mode, its energies when both were computed in
/// lanes (`None`: vehicle by vehicle).
struct Directions {
    angles: [Angles; 2],
    trig: [AnglesTrig; 2],
    energies: Option<[f64; 2]>,
}

impl Directions {
    #[inline(always)]
    fn of(
        case: &Case,
        [d1, d2]: [&Damage; 2],
        fixed: &[Fixed; 2],
        adopted: [(f64, PdofSource); 2],
        factor_mode: bool,
    ) -> Directions {
        let [v1, v2] = &case.vehicles;
        // Written out, not `[0, 1].map`: that was a call of `array::try_map`.
        let angles = [
            Angles::of(v1, fixed[0].normal, adopted[0]),
            Angles::of(v2, fixed[1].normal, adopted[1]),
        ];
        let trig = angles_trig(&angles, factor_mode);
        // Both oblique conversions (3.2b–d) in lanes where the profiles match.
        let energies = if factor_mode {
            None
        } else {
            crush::pair_oblique_crush_energy_from_trig(
                [d1.stiffness, d2.stiffness],
                [d1.profile.segment_widths(), d2.profile.segment_widths()],
                [d1.profile.depths(), d2.profile.depths()],
                [trig[0].xi_r, trig[1].xi_r],
            )
        };
        Directions { angles, trig, energies }
    }
}

/// Both vehicles' [`AnglesTrig`], each function of the two vehicles'
/// angles in one two-lane call.
fn angles_trig(a: &[Angles; 2], factor_mode: bool) -> [AnglesTrig; 2] {
    let xi_r = if factor_mode {
        [(0.0, 1.0); 2]
    } else {
        trig::pair_sin_cos([a[0].xi_r, a[1].xi_r])
    };
    // `angle::sin_cos` is `trig::sin_cos`.
    let xi = trig::pair_sin_cos([a[0].xi, a[1].xi]);
    let phi = |i: usize| {
        if a[i].phi.to_bits() == a[i].xi.to_bits() {
            xi[i]
        } else {
            trig::sin_cos(a[i].phi)
        }
    };
    [
        AnglesTrig {
            xi_r: xi_r[0],
            xi: xi[0],
            phi: phi(0),
        },
        AnglesTrig {
            xi_r: xi_r[1],
            xi: xi[1],
            phi: phi(1),
        },
    ]
}

/// One vehicle's crush, lever arm and γ (`vehicle_crush`, `crush_of`) at
/// its adopted force direction, the vehicle's result written into `out`;
/// `None` where the oblique conversion fails. `energy`: the conversion's
/// energy when it was computed for both vehicles at once.
#[allow(clippy::too_many_arguments)]
fn vehicle_crush(
    case: &Case,
    shared: &Shared,
    fixed: &Fixed,
    i: usize,
    d: &Damage,
    (angles, angles_trig): (&Angles, &AnglesTrig),
    energy: Option<f64>,
    factor_mode: bool,
    out: &mut DamageVehicle,
) -> Option<Crush> {
    let crash3 = case.mode == Mode::Crash3;
    let v = &case.vehicles[i];
    let normal = fixed.normal;
    let Angles {
        pdof, source, xi_r, xi, ..
    } = *angles;
    let stiffness = if crash3 {
        super::damage_branch::crash3_stiffness(d.stiffness)
    } else {
        d.stiffness
    };
    let (widths, depths) = (d.profile.segment_widths(), d.profile.depths());
    let sums = fixed.profile.unwrap_or_else(|| ProfileSums::of(d));
    let (e, f, cos, force_cos) = if factor_mode {
        (
            crush::crush_energy(stiffness, &d.profile),
            crush::crash3_oblique_factor(xi_r, case.options.oblique_factor_cap),
            1.0,
            1.0, // cos 0: the force as measured
        )
    } else {
        let trig = angles_trig.xi_r;
        // Both vehicles' energies in lanes (`energy`), or this one's alone.
        match energy.map_or_else(
            || crush::oblique_crush_energy_from_trig(stiffness, widths, depths, trig),
            Ok,
        ) {
            Ok(e) => (e, 1.0, trig.1, trig.1),
            Err(_) => return None,
        }
    };
    // Summed over the one part as `crush_of` sums over the parts.
    let (mut energy, mut factored, mut depth_area, mut width, mut force) = (0.0, 0.0, 0.0, 0.0, 0.0);
    energy += e;
    factored += e * f;
    depth_area += sums.area / cos;
    width += sums.width;
    force += crush::crush_force_from_sums(stiffness, sums.width, sums.mean_measured, force_cos);
    let c = Crush {
        energy,
        factor: if energy > 0.0 { factored / energy } else { 1.0 },
        mean: if width > 0.0 { depth_area / width } else { 0.0 },
        force,
    };
    let centroid = shared.centroids[i];
    let h = damage::lever_arm_from_trig(centroid, angles_trig.phi);
    // Field by field (destructured without `..`, so that a field added to
    // `DamageVehicle` must be set here): a whole `DamageVehicle` built and
    // assigned is a copy of it.
    let DamageVehicle {
        pdof: o_pdof,
        pdof_source,
        delta_v_direction,
        force_angle_estimated,
        crush_angle,
        crush_energy,
        oblique_factor,
        energy_equivalent_speed,
        mean_crush,
        reconstructed_crush,
        crush_centroid,
        lever_arm,
        effective_mass_factor,
        delta_v,
        yaw_rate,
        impact_speed,
        crosswise_residual,
        crush_force,
    } = out;
    *o_pdof = Some(pdof);
    *pdof_source = Some(source);
    *delta_v_direction = Some(xi);
    *force_angle_estimated = d.pdof.map(|p| momentum::force_angle_from_normal(normal, p));
    *crush_angle = Some(xi_r);
    *crush_energy = Some(c.energy);
    *oblique_factor = Some(c.factor);
    *energy_equivalent_speed = Some((2.0 * c.energy / v.body.mass).sqrt());
    *mean_crush = Some(c.mean);
    *reconstructed_crush = None;
    *crush_centroid = Some(centroid);
    *lever_arm = Some(h);
    *effective_mass_factor = Some(damage::effective_mass_factor(h, v.body.yaw_radius));
    *delta_v = None;
    *yaw_rate = None;
    *impact_speed = None;
    *crosswise_residual = None;
    *crush_force = Some(c.force);
    Some(c)
}

/// 2.2 from the trigonometry of the courses: (U_Δo, ξ_Δo), the direction
/// left out (its arctangent) when skipped; the speed's bits either way.
fn closing_velocity(u_o1: f64, u_o2: f64, trig: (f64, f64), skip: Skip) -> (f64, Option<f64>) {
    if skip.closing_directions {
        (momentum::closing_speed_from_trig(u_o1, u_o2, trig), None)
    } else {
        let (speed, direction) = momentum::closing_velocity_from_trig(u_o1, u_o2, trig);
        (speed, Some(direction))
    }
}
