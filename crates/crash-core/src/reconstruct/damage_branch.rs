//! The damage branch: crush energies (3.2), restitution (3.4), E* (4.3b),
//! effective mass (4.5), delta-V and yaw rates (4.6), approach speeds (5.1).

use super::{heading, DamageResult, DamageVehicle, Notes, PdofSource, Separation, SiteResult};
use crate::angle::wrap;
use crate::case::{Case, CrushProfile, Damage, Mode, Oblique, ReboundFactor, Stiffness};
use crate::trig;
use crate::units::DEGREE;
use crate::warning::Code;
use crate::{crush, damage, momentum};
use std::f64::consts::PI;

/// How far below the friction angle a force may be, with scraping given,
/// before a warning: estimated PDOFs come to the nearest few degrees.
const SCRAPE_ANGLE_TOLERANCE: f64 = 2.5 * DEGREE;

/// A 5.1 impact speed below −this (m/s, 0.1 mph) is reported as negative.
const NEGATIVE_SPEED_FLOOR: f64 = 0.1 * crate::units::MPH;

/// Above this R_s the scraping energy exceeds the crush energy (4.3b): a warning.
const SCRAPE_DOMINANT: f64 = 2.0;

/// Per-vehicle crush quantities of the damage branch.
struct Crush {
    energy: f64,
    factor: f64,
    mean: f64,
    force: f64,
}

/// The force direction adopted by the damage branch (body PDOF, source),
/// `limit` Coulomb's angle of the case's vehicle friction (2.4), with the
/// branch's warnings about it: [`chosen_pdofs`] and what it noticed.
pub(super) fn adopted_pdofs(case: &Case, site: &SiteResult, limit: f64, notes: &mut Notes) -> [(f64, PdofSource); 2] {
    let normals = [0, 1].map(|i| case.vehicles[i].damage.as_ref().map_or(0.0, Damage::surface_normal));
    let adopted = chosen_pdofs(case, site, limit, normals);
    // The estimates (or face normals) before any limiting, for the message.
    let mut estimates = [0.0; 2];
    for i in 0..2 {
        let Some(d) = case.vehicles[i].damage.as_ref() else {
            continue; // a fixed object: no force direction of its own
        };
        let normal = normals[i];
        if let Some(p) = d.pdof {
            let xi_r = momentum::force_angle_from_normal(normal, p);
            if xi_r.abs() > 0.5 * PI {
                notes.warn(
                    Code::PdofFromUndamagedSide,
                    |show| format!(
                        "vehicle {}: the estimated PDOF {} is {} from the outward normal of the damaged {} face, more than 90°: a force that crushed this face must come from outside it (within 90° of its normal). Check the PDOF's sign convention (from dead ahead, clockwise positive) and the face",
                        i + 1,
                        show.angle(p),
                        show.angle(xi_r.abs()),
                        d.face.name()
                    ),
                );
            }
        }
        estimates[i] = d.pdof.unwrap_or(normal);
        if adopted[i].1 == PdofSource::EstimatedLimited {
            // Revised mode only (CRASH3 turns no limited PDOF): the limited
            // value is `chosen_pdofs`'s as it stands.
            let (estimate, limited) = (estimates[i], adopted[i].0);
            let xi_r = momentum::force_angle_from_normal(normal, estimate);
            notes.warn(Code::PdofLimited, |show| {
                format!(
                    "vehicle {}: the estimated PDOF {} is {} from the normal, beyond Coulomb's limit {}; {} is used",
                    i + 1,
                    show.angle(estimate),
                    show.angle(xi_r),
                    show.angle(limit),
                    show.angle(limited)
                )
            });
        }
    }
    if case.vehicles.iter().any(|v| v.fixed) {
        return adopted; // one force direction only: nothing to make colinear
    }
    let space = |i: usize, p: f64| heading(&case.vehicles[i]) + p - PI;
    let left = wrap(space(0, adopted[0].0) - space(1, adopted[1].0) - PI);
    if left.abs()
        > case
            .options
            .colinearity_tolerance
            .min(if case.mode == Mode::Crash3 { 1e-9 } else { f64::INFINITY })
    {
        // Say what made them so: the estimates as given, or this program's
        // limiting of one of them to Coulomb's angle (issue 15, defect 3).
        let limited: Option<usize> = (0..2).find(|&i| adopted[i].1 == PdofSource::EstimatedLimited);
        let given = wrap(space(0, estimates[0]) - space(1, estimates[1]) - PI);
        let cause = match limited {
            Some(i) if given.abs() <= case.options.colinearity_tolerance => format!(
                "the estimated PDOFs are {} from opposed, but vehicle {}'s was limited to Coulomb's angle (pdof_limited), which turned it away from the other's: the estimate lies beyond the friction limit, so check it, the face, and vehicle_friction",
                notes.show.angle(given.abs()),
                i + 1
            ),
            Some(i) => format!(
                "the estimated PDOFs are inconsistent with each other and the headings ({} from opposed as given; vehicle {}'s was also limited to Coulomb's angle)",
                notes.show.angle(given.abs()),
                i + 1
            ),
            None => "the estimated PDOFs are inconsistent with each other and the headings".to_string(),
        };
        notes.warn(Code::PdofNotColinear, |show| {
            format!(
                "the force directions used for the two vehicles are {} from opposed in space: {cause}",
                show.angle(left.abs())
            )
        });
    }
    adopted
}

/// The damage branch's choice of force directions (body PDOF, source),
/// without its warnings: what [`adopted_pdofs`] returns. `normals[i]` is
/// vehicle i's [`Damage::surface_normal`] (unread without a damage). The
/// samplers' kernel calls it (`fast.rs`) with the normals it keeps.
pub(super) fn chosen_pdofs(case: &Case, site: &SiteResult, limit: f64, normals: [f64; 2]) -> [(f64, PdofSource); 2] {
    let mut adopted = [(0.0, PdofSource::Normal); 2];
    // The momentum PDOFs are credible when both satisfy Coulomb's law: they
    // are one force, so they are adopted or set aside together.
    let credible = !site.momentum_rejected
        && site
            .vehicles
            .iter()
            .all(|o| o.force_angle_from_normal.is_some_and(|xi_r| xi_r.abs() <= limit));
    for i in 0..2 {
        let Some(d) = case.vehicles[i].damage.as_ref() else {
            continue; // a fixed object: no force direction of its own
        };
        let normal = normals[i];
        let estimate = d
            .pdof
            .map(|p| (p, PdofSource::Estimated))
            .unwrap_or((normal, PdofSource::Normal));
        adopted[i] = match case.mode {
            Mode::Crash3 => (estimate.0, PdofSource::Crash3Adjusted),
            Mode::Revised => match site.vehicles[i].pdof {
                Some(p) if credible => (p, PdofSource::Momentum),
                _ => {
                    let xi_r = momentum::force_angle_from_normal(normal, estimate.0);
                    if xi_r.abs() > limit {
                        (wrap(normal - limit.copysign(xi_r)), PdofSource::EstimatedLimited)
                    } else {
                        estimate
                    }
                }
            },
        };
    }
    if case.mode == Mode::Crash3 && !case.vehicles.iter().any(|v| v.fixed) {
        // The two forces should be opposed in space: ψ_o + PDOF − 180° for
        // each. CRASH3 turns each PDOF by up to 7.5° to make them colinear.
        let space = |i: usize, p: f64| heading(&case.vehicles[i]) + p - PI;
        let mis = wrap(space(0, adopted[0].0) - space(1, adopted[1].0) - PI);
        if mis.abs() > 1e-12 {
            let turn = (0.5 * mis).clamp(-7.5 * DEGREE, 7.5 * DEGREE);
            adopted[0].0 = wrap(adopted[0].0 - turn);
            adopted[1].0 = wrap(adopted[1].0 + turn);
        }
    }
    adopted
}

/// CRASH3's coefficients: G is always the square-completing A²/(2B)
/// (CRASH3 User's Manual, as the paper describes it), whatever G was given.
pub(super) fn crash3_stiffness(k: Stiffness) -> Stiffness {
    Stiffness {
        G: crate::stiffness::square_completing_G(k.A, k.B),
        ..k
    }
}

/// A given G further than this (relative) from A²/(2B) is reported in CRASH3
/// mode (closer is a G rounded from the same barrier line).
const CRASH3_G_TOLERANCE: f64 = 0.02;

/// One part of a damage profile: its face normal, profile and coefficients.
struct Part<'a> {
    normal: f64,
    profile: &'a CrushProfile,
    stiffness: Stiffness,
}

/// The parts of a damage: its own profile (or the one given for it), and
/// the corner part on the adjoining face if there is one.
///
/// In CRASH3 mode each part's G is A²/(2B), as CRASH3 always took it.
fn parts<'a>(d: &'a Damage, profile: &'a CrushProfile, mode: Mode) -> [Option<Part<'a>>; 2] {
    let coefficients = |k: Stiffness| match mode {
        Mode::Revised => k,
        Mode::Crash3 => crash3_stiffness(k),
    };
    let main = Part {
        normal: d.face.normal(),
        profile,
        stiffness: coefficients(d.stiffness),
    };
    let corner = d.corner.as_ref().map(|c| Part {
        normal: c.face.normal(),
        profile: &c.profile,
        stiffness: coefficients(c.stiffness),
    });
    [Some(main), corner]
}

/// Crush quantities of one vehicle summed over the parts of its damage
/// (3.2b–d, 3.3, 3.5 and CRASH3's factor, each part with its own face's
/// normal and coefficients: the paper's Figure 2c), or `None` when the
/// oblique conversion fails.
///
/// Formula: E = Σ_p E_p; CRASH3's factor the energy-weighted mean of the
/// parts'; C* = Σ_p A_p / cos ξ_c,p / Σ_p L_p (A_p the crushed areas);
/// F = Σ_p F_p.
fn crush_of(
    case: &Case,
    i: usize,
    parts: &[Option<Part>; 2],
    pdof: f64,
    factor_mode: bool,
    notes: &mut Notes,
) -> Option<Crush> {
    let (mut energy, mut factored, mut depth_area, mut width, mut force) = (0.0, 0.0, 0.0, 0.0, 0.0);
    for p in parts.iter().flatten() {
        let xi_r = momentum::force_angle_from_normal(p.normal, pdof);
        let (widths, crush) = (p.profile.segment_widths(), p.profile.depths());
        let part_width: f64 = widths.iter().sum();
        let (e, f, cos) = if factor_mode {
            let e = crush::crush_energy(p.stiffness, p.profile);
            (
                e,
                crush::crash3_oblique_factor(xi_r, case.options.oblique_factor_cap),
                1.0,
            )
        } else {
            match crush::oblique_crush_energy(p.stiffness, widths, crush, xi_r) {
                Ok(e) => (e, 1.0, trig::cos(xi_r)),
                Err(j) => {
                    notes.warn(
                        Code::ObliqueProfileInvalid,
                        |show| format!(
                            "vehicle {}: converting the crush to the force direction ({} from the normal) gives a zero or negative width in segment {j} (3.2d): the profile is too steep for that angle",
                            i + 1,
                            show.angle(xi_r)
                        ),
                    );
                    return None;
                }
            }
        };
        energy += e;
        factored += e * f;
        depth_area += crush::crushed_area(widths, crush) / cos;
        width += part_width;
        force += crush::crush_force(p.stiffness, widths, crush, if factor_mode { 0.0 } else { xi_r });
    }
    Some(Crush {
        energy,
        factor: if energy > 0.0 { factored / energy } else { 1.0 },
        mean: if width > 0.0 { depth_area / width } else { 0.0 },
        force,
    })
}

/// A contour for a vehicle with no crush data, matching the other's crush
/// force: the other's profile shape, reversed (the two faces run opposite
/// ways along the contact), over this vehicle's damage width, scaled so
/// that its crush force (3.5) equals the other's.
///
/// Formula: C̄ = (F_other / L − A cos ξ_c) / B, then C_k = C̄ · shape_k / mean(shape);
/// zero crush when the other's force is below this vehicle's threshold A L cos ξ_c.
/// Units: N, m, N/m, N/m²; returns (segment widths, crush depths) in m.
/// Reference: Fonda, CRASH Revisited, text after eq. 3.5 ("reconstruct crush
/// data for the missing vehicle by assuming a matching contour and peak force").
fn matching_contour(d: &Damage, other: &Damage, other_force: f64, crush_angle: f64) -> Option<CrushProfile> {
    let width = if d.width() > 0.0 { d.width() } else { other.width() };
    let n = other.crush().len() - 1;
    let widths: Vec<f64> = other
        .segment_widths()
        .iter()
        .rev()
        .map(|w| w * width / other.width())
        .collect();
    let shape: Vec<f64> = other.crush().iter().rev().cloned().collect();
    let mean_shape = crush::mean_crush_measured(&widths, &shape);
    let cos = if trig::cos(crush_angle) > 0.0 {
        trig::cos(crush_angle)
    } else {
        1.0
    };
    let mean = ((other_force / width - d.stiffness.A * cos) / d.stiffness.B).max(0.0);
    let crush = if mean_shape > 0.0 {
        shape.iter().map(|c| c * mean / mean_shape).collect()
    } else {
        vec![mean; n + 1]
    };
    CrushProfile::new(widths, crush).ok()
}

/// The damage branch: crush energies, E*, ΔV, yaw rates, 5.1.
///
/// It reads the site branch's result only where the paper does: in revised
/// mode the momentum PDOF (2.3) is the force direction when it is credible
/// by Coulomb's law (2.4) and CRASH3's check did not reject it; and the
/// separation velocities for 5.1.
pub(super) fn damage_branch(
    case: &Case,
    separation: &[Separation; 2],
    site: &SiteResult,
    rec: &mut DamageResult,
    notes: &mut Notes,
) {
    // In place: the sampler reuses one result (no copy of it a sample).
    *rec = DamageResult::default();
    for (i, o) in rec.vehicles.iter_mut().enumerate() {
        o.crush_centroid = super::located_centroid(case, i);
    }
    let Some(movers) = movers(case, notes) else { return };
    let adopted = adopted_pdofs(
        case,
        site,
        momentum::coulomb_limit(case.options.vehicle_friction),
        notes,
    );
    let crushes = crush_all(case, movers, &adopted, &mut rec.vehicles, notes);
    if movers.iter().any(|&i| crushes[i].is_none()) {
        return;
    }
    let (eps, e_star) = equivalent_energy(case, movers, &crushes, rec, notes);
    let dvs = delta_vs(case, eps, e_star, rec);
    approach_speeds(case, movers, dvs, separation, rec, notes);
}

/// The vehicles in the impact (not a fixed object), when each has its
/// damage and at least one has crush measured; else why not.
fn movers(case: &Case, notes: &mut Notes) -> Option<&'static [usize]> {
    let fixed = case.vehicles.iter().position(|v| v.fixed);
    // The vehicles in the impact (not a fixed object); no allocation on this path.
    let movers: &[usize] = match fixed {
        Some(0) => &[1],
        Some(_) => &[0],
        None => &[0, 1],
    };
    let missing = |i: &&usize| case.vehicles[**i].damage.is_none();
    if movers.iter().any(|i| missing(&i)) {
        let which = match movers.iter().filter(missing).count() {
            2 => "vehicles 1 and 2 have".to_string(),
            _ => format!("vehicle {} has", movers.iter().find(missing).map_or(0, |i| i + 1)),
        };
        notes.warn(Code::NoDamageData, |_| {
            format!("{which} no damage data: the damage solution (3–5) needs the crush of every vehicle in the impact")
        });
        return None;
    }
    let with_crush = |i: usize| {
        case.vehicles[i]
            .damage
            .as_ref()
            .is_some_and(|d| d.profile.is_measured())
    };
    if movers.iter().all(|&i| !with_crush(i)) {
        notes.warn(Code::NoDamageData, |_| {
            "no crush was measured on any vehicle: the damage solution (3–5) needs at least one profile".into()
        });
        return None;
    }
    Some(movers)
}

/// Every mover's crush quantities, the measured profiles first so that a
/// missing one can match them.
fn crush_all(
    case: &Case,
    movers: &[usize],
    adopted: &[(f64, PdofSource); 2],
    out: &mut [DamageVehicle; 2],
    notes: &mut Notes,
) -> [Option<Crush>; 2] {
    let with_crush = |i: usize| {
        case.vehicles[i]
            .damage
            .as_ref()
            .is_some_and(|d| d.profile.is_measured())
    };
    let mut crushes: [Option<Crush>; 2] = [None, None];
    let order: [usize; 2] = match movers {
        [a, b] if !with_crush(*a) => [*b, *a],
        [a, b] => [*a, *b],
        [a] => [*a, *a],
        _ => [0, 1],
    };
    for &i in &order[..movers.len()] {
        crushes[i] = vehicle_crush(case, i, adopted[i], &crushes, out, notes);
    }
    crushes
}

/// One vehicle's crush quantities (3.2–3.5), lever arm and γ (4.5), with
/// its force direction; a vehicle without crush data gets its contour
/// matched to the other's crush force (the other's done first).
fn vehicle_crush(
    case: &Case,
    i: usize,
    (pdof, source): (f64, PdofSource),
    crushes: &[Option<Crush>; 2],
    out: &mut [DamageVehicle; 2],
    notes: &mut Notes,
) -> Option<Crush> {
    let factor_mode = case.mode == Mode::Crash3 || case.options.oblique == Oblique::Factor;
    let v = &case.vehicles[i];
    let d = v.damage.as_ref().expect("movers have damage");
    let xi_r = momentum::force_angle_from_normal(d.surface_normal(), pdof);
    if case.mode == Mode::Crash3 {
        let given = d.stiffness.G;
        let g = crate::stiffness::square_completing_G(d.stiffness.A, d.stiffness.B);
        if (given - g).abs() > CRASH3_G_TOLERANCE * g {
            notes.warn(
                Code::Crash3GReplaced,
                |show| format!(
                    "vehicle {}: CRASH3 mode takes G = A²/(2B) = {} as CRASH3 did, not the G of {} given ({:.2} × A²/2B); revised mode uses the given G",
                    i + 1,
                    show.force(g),
                    show.force(given),
                    given / g
                ),
            );
        }
    }
    {
        let o = &mut out[i];
        o.pdof = Some(pdof);
        o.pdof_source = Some(source);
        o.delta_v_direction = Some(wrap(pdof - PI - v.approach_sideslip));
        o.force_angle_estimated = d.pdof.map(|p| momentum::force_angle_from_normal(d.surface_normal(), p));
        // ξ_c is the force's angle from the normal in either treatment;
        // the factor treatment does not convert the crush by it but
        // applies (1 + tan² ξ_c) to the energy.
        o.crush_angle = Some(xi_r);
    }
    let c = if !d.profile.is_measured() {
        let other = 1 - i;
        let (Some(od), Some(oc)) = (case.vehicles[other].damage.as_ref(), crushes[other].as_ref()) else {
            return None;
        };
        let angle = if factor_mode { 0.0 } else { xi_r };
        let contour = matching_contour(d, od, oc.force, angle)?;
        let (widths, profile) = (contour.segment_widths(), contour.depths());
        notes.warn(
            Code::ContourReconstructed,
            |show| format!(
                "vehicle {} has no crush data: its contour was reconstructed from vehicle {}'s, matching its crush force (3.5) of {}, as the paper suggests; mean crush {}",
                i + 1,
                other + 1,
                show.force(oc.force),
                show.length(crush::mean_crush_measured(widths, profile))
            ),
        );
        out[i].crush_centroid = Some(crush::centroid_in_body(v, d.face, d.offset, widths, profile));
        let c = crush_of(case, i, &parts(d, &contour, case.mode), pdof, factor_mode, notes);
        out[i].reconstructed_crush = Some(profile.to_vec());
        c
    } else {
        crush_of(case, i, &parts(d, &d.profile, case.mode), pdof, factor_mode, notes)
    };
    let o = &mut out[i];
    let centroid = o.crush_centroid.expect("set for every damaged vehicle");
    let h = damage::lever_arm(centroid, pdof - PI);
    o.lever_arm = Some(h);
    o.effective_mass_factor = Some(damage::effective_mass_factor(h, v.body.yaw_radius));
    let c = c?;
    o.crush_energy = Some(c.energy);
    o.oblique_factor = Some(c.factor);
    o.energy_equivalent_speed = Some((2.0 * c.energy / v.body.mass).sqrt());
    o.mean_crush = Some(c.mean);
    o.crush_force = Some(c.force);
    Some(c)
}

/// The damage branch's restitution (3.4, the user's, or none), the scraping
/// factor R_s, the rebound factor and E* (4.3b): (ε, E*).
fn equivalent_energy(
    case: &Case,
    movers: &[usize],
    crushes: &[Option<Crush>; 2],
    rec: &mut DamageResult,
    notes: &mut Notes,
) -> (f64, f64) {
    let present = || crushes.iter().flatten();
    let total_crush: f64 = present().map(|c| c.mean).sum();
    let mean_crush = total_crush / present().count() as f64;

    // Restitution of the damage branch: CRASH3 none; vehicles that stayed
    // together none; else the user's or 3.4 (C** the mean over the crushed vehicles).
    let eps = match case.mode {
        Mode::Crash3 => 0.0,
        Mode::Revised if case.together => 0.0,
        Mode::Revised => case
            .options
            .restitution
            .unwrap_or_else(|| damage::restitution_from_crush(mean_crush)),
    };
    rec.restitution = Some(eps);
    // Scraping: CRASH3 none.
    let r_s = match case.mode {
        Mode::Crash3 => 1.0,
        Mode::Revised => {
            let limit = momentum::coulomb_limit(case.options.vehicle_friction);
            let mut scrape = 0.0;
            for &i in movers {
                let d = case.vehicles[i].damage.as_ref().expect("movers have damage");
                scrape += d.scrape;
                let xi_r = rec.vehicles[i].crush_angle.unwrap_or(0.0);
                if d.scrape > 0.0 && xi_r.abs() < limit - SCRAPE_ANGLE_TOLERANCE {
                    notes.warn(
                        Code::ScrapeBelowFrictionLimit,
                        |show| format!(
                            "vehicle {}: scraping of {} is given but the force is only {} from the normal, below the friction angle {}: scraping means the friction limit was reached",
                            i + 1,
                            show.length(d.scrape),
                            show.angle(xi_r.abs()),
                            show.angle(limit)
                        ),
                    );
                }
            }
            damage::scraping_factor(scrape, case.options.vehicle_friction, total_crush)
        }
    };
    rec.scraping_factor = Some(r_s);
    if r_s > SCRAPE_DOMINANT {
        notes.warn(
            Code::ScrapeDominates,
            |_| format!(
                "R_s = {r_s:.2} (4.3b): the scraping term is {:.1} × the crush term, so the energy (and ΔV) rests mostly on the scrape lengths and μ_v rather than on the crush; R_s = 1 + z_s/z_c grows without bound as the mean crush goes to 0. Check the scrape lengths, and compare ΔV with the site branch",
                r_s - 1.0
            ),
        );
    }
    let reading = if case.mode == Mode::Crash3 {
        ReboundFactor::Barrier
    } else {
        case.options.rebound_factor
    };
    let rebound = damage::rebound_factor(eps, reading);
    rec.rebound_factor = Some(rebound);
    let factored: f64 = present().map(|c| c.energy * c.factor).sum();
    let e_star = damage::equivalent_energy(factored, r_s, rebound);
    rec.equivalent_energy = Some(e_star);
    (eps, e_star)
}

/// ΔV of each mover (4.6a,b) and the centroid speeds along the force line
/// (4.6d, 4.3a).
fn delta_vs(case: &Case, eps: f64, e_star: f64, rec: &mut DamageResult) -> [f64; 2] {
    let fixed = case.vehicles.iter().position(|v| v.fixed);
    let gamma = [0, 1].map(|i| rec.vehicles[i].effective_mass_factor.unwrap_or(1.0));
    // ΔV (4.6a,b). Against a fixed object the other mass is infinite: 1/(R γ) = 0.
    let (dvs, inverse_mass_sum) = match fixed {
        Some(j) => {
            let i = 1 - j;
            let m = case.vehicles[i].body.mass;
            let dv = damage::delta_v_from_energy(e_star, m, f64::INFINITY, [gamma[i], 1.0]);
            let mut dvs = [0.0; 2];
            dvs[i] = dv;
            (dvs, dv / gamma[i])
        }
        None => {
            let [v1, v2] = &case.vehicles;
            let r = v2.body.mass / v1.body.mass;
            let dv1 = damage::delta_v_from_energy(e_star, v1.body.mass, r, gamma);
            ([dv1, dv1 / r], dv1 * (1.0 / gamma[0] + 1.0 / (r * gamma[1])))
        }
    };
    // Δż at the centroids = U'_Δ1 (γ1⁻¹ + R⁻¹ γ2⁻¹); 4.6d is ε/(1+ε) of it, 4.3a's ż_o 1/(1+ε).
    rec.separation_speed_at_centroid = Some(eps * inverse_mass_sum / (1.0 + eps));
    rec.closing_speed_at_centroid = Some(inverse_mass_sum / (1.0 + eps));
    dvs
}

/// Each mover's ΔV and yaw rate from damage (4.6a–c) and its approach
/// speed (5.1), and the closing speed from them (2.2).
fn approach_speeds(
    case: &Case,
    movers: &[usize],
    dvs: [f64; 2],
    separation: &[Separation; 2],
    rec: &mut DamageResult,
    notes: &mut Notes,
) {
    let fixed = case.vehicles.iter().position(|v| v.fixed);
    let mut approach = [None, None];
    for &i in movers {
        let v = &case.vehicles[i];
        let o = &mut rec.vehicles[i];
        o.delta_v = Some(dvs[i]);
        // Stuck together, the two cannot turn at their own rates (4.6c is for
        // each vehicle free after the impact): left out.
        o.yaw_rate = (!case.together).then(|| {
            damage::yaw_rate_from_damage(
                dvs[i],
                o.lever_arm.unwrap_or(0.0),
                v.body.yaw_radius,
                v.approach_yaw_rate,
            )
        });
        let (Some(u_s), Some(nu_s), Some(xi)) = (separation[i].speed, separation[i].course, o.delta_v_direction) else {
            continue;
        };
        let xi = axial_rounding(case, xi, notes, i);
        let (u_o, residual) = damage::approach_speed_from_damage(u_s, nu_s, v.approach_course, dvs[i], xi);
        if u_o < -NEGATIVE_SPEED_FLOOR {
            notes.warn(
                Code::NegativeImpactSpeed,
                |show| format!(
                    "vehicle {}: the damage solution (5.1) gives a negative impact speed ({}): the crush ΔV exceeds what the separation velocity allows along its direction{}",
                    i + 1,
                    show.speed(u_o),
                    if v.stopped { " (this vehicle is marked stopped: 5.1 should give about 0)" } else { "" }
                ),
            );
        }
        o.impact_speed = Some(u_o);
        o.crosswise_residual = Some(residual);
        approach[i] = Some(u_o);
    }
    let [v1, v2] = &case.vehicles;
    match (fixed, approach) {
        (None, [Some(u1), Some(u2)]) => {
            let (c, dir) = momentum::closing_velocity(u1, v1.approach_course, u2, v2.approach_course);
            rec.closing_speed = Some(c);
            rec.closing_direction = Some(dir);
        }
        (Some(j), _) => rec.closing_speed = approach[1 - j],
        _ => {}
    }
}

/// The paper's simplification for nearly axial impacts: ξ_Δ within the
/// axial limit of 0° or 180° is taken as exactly that in 5.1 (when the
/// option is on and the approach courses are within the limit).
fn axial_rounding(case: &Case, xi: f64, notes: &mut Notes, i: usize) -> f64 {
    if !case.options.axial_simplification || case.vehicles.iter().any(|v| v.fixed) {
        return xi;
    }
    let [v1, v2] = &case.vehicles;
    let between = wrap(v1.approach_course - v2.approach_course).abs();
    if between.min(PI - between) >= case.options.axial_limit {
        return xi;
    }
    let limit = case.options.axial_limit;
    let rounded = if xi.abs() < limit {
        0.0
    } else if PI - xi.abs() < limit {
        PI
    } else {
        return xi;
    };
    notes.warn(Code::AxialSimplification, |show| {
        format!(
            "vehicle {}: ξ_Δ = {} taken as {} in 5.1 (nearly axial impact)",
            i + 1,
            show.angle(xi),
            show.angle(rounded)
        )
    });
    rounded
}
