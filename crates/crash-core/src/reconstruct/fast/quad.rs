//! The kernel over four samples at once: each stage of
//! [`Kernel::reconstruct_into`] (2.1–2.7, then 3.2–5.1) written once over
//! `wide::f64x4`, a sample in each lane, calling the same equation
//! functions (generic over [`Lane`]) in the same order on the same
//! operands, so that every lane's values are the scalar kernel's bit for
//! bit (`crash-mc/tests/kernel_lanes.rs` compares every field).
//!
//! Where the scalar kernel branches on a value (the momentum PDOFs
//! credible or not, φ = ξ_Δ or not, an estimate limited to Coulomb's
//! angle), the lanes compute what any of them needs and select. Where the
//! scalar kernel has no value (it returns `None`), that lane is marked and
//! comes back `None`: the sampler reconstructs that sample in full.
//!
//! In the x86-64-v3 build an `f64x4` is one AVX register; in the portable
//! build it is two SSE2 registers.
//!
//! Covered: revised mode with the oblique conversion (the samplers'
//! common case). CRASH3 mode, the factor reading of oblique crush and
//! profiles of more than [`MAX_POINTS`] points go through the scalar kernel
//! sample by sample ([`Kernel::reconstruct_x4_into`] does that itself).

use super::{damage_centroid_of, separation, Extras, Kernel, ProfileSums};
use crate::angle::{norm, wrap_lanes};
use crate::case::{Case, Mode, Oblique};
use crate::reconstruct::{DamageResult, DamageVehicle, PdofSource, Reconstruction, SiteResult, SiteVehicle};
use crate::trig::{atan2_lanes, cos_lanes, sin_cos_lanes, sin_lanes};
use crate::{crush, damage, momentum, spin};
use std::f64::consts::PI;
use wide::f64x4 as F;

/// The most crush points a profile may have for the lanes (its converted
/// depths are kept on the stack); a longer one goes sample by sample.
pub const MAX_POINTS: usize = 16;

/// A value of each of the four samples.
#[inline(always)]
fn gather(cases: &[&Case; 4], f: impl Fn(&Case) -> f64) -> F {
    F::from([f(cases[0]), f(cases[1]), f(cases[2]), f(cases[3])])
}

/// (sin, cos) pairs in lanes.
type Trig = (F, F);

/// Lane k of each (sin, cos).
#[inline(always)]
fn lane_trig((s, c): Trig) -> [(f64, f64); 4] {
    let (s, c) = (s.to_array(), c.to_array());
    [(s[0], c[0]), (s[1], c[1]), (s[2], c[2]), (s[3], c[3])]
}

/// Lanes whose bits are equal (not `==`: −0 and 0 differ, NaN equals itself).
#[inline(always)]
fn same_bits(a: F, b: F) -> F {
    F::from_bits(a.to_bits().simd_eq(b.to_bits()))
}

/// `f(lane)` where `mask` holds, `base` elsewhere, `f` evaluated only when
/// some lane needs it (what the scalar's `if` computes, lane by lane).
#[inline(always)]
fn select_or(mask: F, base: F, f: impl FnOnce() -> F) -> F {
    if mask.all() {
        return base;
    }
    mask.select(base, f())
}

/// The site branch's values in lanes (`Kernel::site`), each the field of
/// [`SiteResult`] or [`SiteVehicle`] (by vehicle) of the same meaning.
#[derive(Clone, Copy, Debug, Default)]
pub struct QuadSite {
    /// U_o (m/s), `impact_speed`.
    pub u_o: [F; 2],
    /// U_Δ (m/s), `delta_v`.
    pub dv: [F; 2],
    /// ξ_Δ (rad), `delta_v_direction`.
    pub xi: [F; 2],
    /// PDOF (rad), `pdof`.
    pub pdof: [F; 2],
    /// ξ_r (rad), `force_angle_from_normal`.
    pub force_angle: [F; 2],
    /// h (m), `lever_arm`.
    pub lever: [F; 2],
    /// Peak force (N), `peak_force`.
    pub peak_force: [F; 2],
    /// U_Δo (m/s), `closing_speed`.
    pub closing: F,
    /// ξ_Δo (rad), `closing_direction` (`None` when skipped).
    pub closing_direction: Option<F>,
    /// ε from 2.7, `restitution`.
    pub restitution: F,
    /// `separation_speed_at_centroid` (m/s).
    pub separation_at_centroid: F,
    /// `common_velocity_check` (m/s; `None` when skipped).
    pub common_velocity_check: Option<F>,
}

/// What the damage branch reads of the site branch's work.
struct Shared {
    own: [Trig; 2],
    closing_trig: Trig,
    centroids: [(F, F); 2],
    limit: F,
    /// Each vehicle's mass, β and approach yaw rate, gathered once.
    mass: [F; 2],
    beta: [F; 2],
    approach_yaw: [F; 2],
}

/// One vehicle's damage values in lanes (`vehicle_crush`), each the field
/// of [`DamageVehicle`] of the same meaning.
#[derive(Clone, Copy, Debug, Default)]
pub struct QuadVehicle {
    /// The adopted PDOF (rad), `pdof`.
    pub pdof: F,
    /// All-ones lanes where the momentum PDOF was adopted.
    pub momentum: F,
    /// All-ones lanes where the estimate was limited to Coulomb's angle.
    pub limited: F,
    /// ξ_Δ (rad), `delta_v_direction`.
    pub xi: F,
    /// (sin, cos) ξ_Δ as 5.1 used them.
    pub xi_trig: (F, F),
    /// `force_angle_estimated` (rad; `None` without an estimate).
    pub force_angle_estimated: Option<F>,
    /// ξ_r (rad), `crush_angle`.
    pub xi_r: F,
    /// E (J), `crush_energy`.
    pub energy: F,
    /// `oblique_factor`.
    pub factor: F,
    /// EES (m/s), `energy_equivalent_speed`.
    pub ees: F,
    /// C̄ (m), `mean_crush`.
    pub mean: F,
    /// `crush_centroid` (m, body axes).
    pub centroid: (F, F),
    /// h (m), `lever_arm`.
    pub lever: F,
    /// γ, `effective_mass_factor`.
    pub gamma: F,
    /// U_Δ (m/s), `delta_v`.
    pub delta_v: F,
    /// ψ̇ (rad/s), `yaw_rate`.
    pub yaw_rate: F,
    /// U'_o (m/s), `impact_speed`.
    pub impact_speed: F,
    /// `crosswise_residual` (m/s).
    pub residual: F,
    /// Crush force (N), `crush_force`.
    pub force: F,
}

/// The damage branch's totals in lanes, each the field of
/// [`DamageResult`] of the same meaning.
#[derive(Clone, Copy, Debug, Default)]
pub struct QuadTotals {
    /// `closing_speed` (m/s).
    pub closing: F,
    /// `closing_direction` (rad; `None` when skipped).
    pub closing_direction: Option<F>,
    /// E* (J), `equivalent_energy`.
    pub e_star: F,
    /// R_s, `scraping_factor`.
    pub r_s: F,
    /// `rebound_factor`.
    pub rebound: F,
    /// ε, `restitution`.
    pub eps: F,
    /// `separation_speed_at_centroid` (m/s).
    pub separation_at_centroid: F,
    /// `closing_speed_at_centroid` (m/s).
    pub closing_at_centroid: F,
}

/// Four samples' results in lanes ([`Kernel::lanes_x4_into`]), every lane the
/// scalar kernel's values bit for bit: what a sampler reads without
/// writing four [`Reconstruction`]s.
#[derive(Clone, Copy, Debug, Default)]
pub struct Quad {
    /// U_s (m/s) by vehicle, `separation[i].speed`.
    pub separation_speed: [F; 2],
    /// ψ̇_s (rad/s) by vehicle, `separation[i].yaw_rate`.
    pub separation_yaw_rate: [F; 2],
    /// The site branch.
    pub site: QuadSite,
    /// The damage branch by vehicle.
    pub damage: [QuadVehicle; 2],
    /// The damage branch's totals.
    pub totals: QuadTotals,
}

impl Kernel {
    /// [`Kernel::reconstruct_with_runouts_into`] of four samples (cases of
    /// the shape this kernel was compiled for), the four in the lanes of
    /// `wide::f64x4` where the case is of the covered kind (revised mode,
    /// the oblique conversion, profiles of at most [`MAX_POINTS`] points),
    /// else one by one: each `Some` lane's `recs[k]` is what
    /// the scalar kernel writes, bit for bit; a `None` lane must be
    /// reconstructed in full.
    pub fn reconstruct_x4_into(
        &self,
        cases: [&Case; 4],
        runouts: [[Option<spin::Runout>; 2]; 4],
        recs: [&mut Reconstruction; 4],
    ) -> [Option<Extras>; 4] {
        let lanes = self.lanes_cover(&cases);
        let [ra, rb, rc, rd] = recs;
        let mut recs = [ra, rb, rc, rd];
        if !lanes {
            return std::array::from_fn(|k| self.reconstruct_with_runouts_into(cases[k], runouts[k], recs[k]));
        }
        let mut valid = [true; 4];
        for k in 0..4 {
            let rec = &mut *recs[k];
            rec.mode = cases[k].mode;
            rec.warnings.clear();
            valid[k] = separation(cases[k], |i| runouts[k][i], &mut rec.separation);
        }
        if !valid.iter().all(|&v| v) {
            return std::array::from_fn(|k| self.reconstruct_with_runouts_into(cases[k], runouts[k], recs[k]));
        }
        let mut q = Quad::default();
        let ok = self.evaluate(&cases, std::array::from_fn(|k| recs[k].separation), &mut q);
        write_site(&q.site, &mut recs);
        let extras = write_damage(&q.damage, &q.totals, &mut recs);
        let ok = ok.to_bits().to_array();
        std::array::from_fn(|k| (ok[k] != 0).then_some(extras[k]))
    }

    /// Four samples (cases of the shape this kernel was compiled for) in
    /// lanes, without writing a result: `Some` when the lanes cover them
    /// (as [`Kernel::reconstruct_x4_into`]) and every lane has every value
    /// the scalar kernel gives, each lane's bit for bit, and a separation
    /// yaw rate besides: `true`, with the results in `q`; `false` otherwise
    /// (`q` then unspecified: reconstruct them with
    /// [`Kernel::reconstruct_x4_into`]). `runouts` as there.
    pub fn lanes_x4_into(&self, cases: [&Case; 4], runouts: [[Option<spin::Runout>; 2]; 4], q: &mut Quad) -> bool {
        if !self.lanes_cover(&cases) {
            return false;
        }
        let mut separations = [[crate::reconstruct::Separation::default(); 2]; 4];
        for k in 0..4 {
            let s = &mut separations[k];
            if !separation(cases[k], |i| runouts[k][i], s) || s.iter().any(|s| s.yaw_rate.is_none()) {
                return false;
            }
        }
        self.evaluate(&cases, separations, q).all()
    }

    /// Both branches of four samples in lanes from their separations: the
    /// results, and the lanes where the scalar kernel has them all.
    #[inline(always)]
    fn evaluate(&self, cases: &[&Case; 4], separations: [[crate::reconstruct::Separation; 2]; 4], q: &mut Quad) -> F {
        let sep = |i: usize, f: fn(&crate::reconstruct::Separation) -> Option<f64>| {
            F::from(separations.map(|s| f(&s[i]).unwrap_or(0.0)))
        };
        let u_s = [sep(0, |s| s.speed), sep(1, |s| s.speed)];
        let nu_s = [sep(0, |s| s.course), sep(1, |s| s.course)];
        let yaw_s = [sep(0, |s| s.yaw_rate), sep(1, |s| s.yaw_rate)];
        let mut ok = F::from_bits(wide::u64x4::splat(u64::MAX));
        q.separation_speed = u_s;
        q.separation_yaw_rate = yaw_s;
        let shared = self.site_x4(cases, (u_s, nu_s, yaw_s), &mut ok, &mut q.site);
        let Quad {
            site, damage, totals, ..
        } = q;
        self.damage_x4(cases, site, &shared, u_s, &mut ok, (damage, totals));
        ok
    }

    /// Whether the four samples go through the lanes: revised mode, the
    /// oblique conversion, each profile within [`MAX_POINTS`], and the
    /// optional inputs the lanes read present or absent in all four alike.
    fn lanes_cover(&self, cases: &[&Case; 4]) -> bool {
        let first = cases[0];
        if first.mode != Mode::Revised || first.options.oblique == Oblique::Factor {
            return false;
        }
        cases.iter().all(|c| {
            c.mode == Mode::Revised
                && c.options.oblique == first.options.oblique
                && c.options.rebound_factor == first.options.rebound_factor
                && c.options.restitution.is_some() == first.options.restitution.is_some()
                && (0..2).all(|i| {
                    let (d, d0) = (c.vehicles[i].damage.as_ref(), first.vehicles[i].damage.as_ref());
                    match (d, d0) {
                        (Some(d), Some(d0)) => {
                            d.corner.is_none()
                                && d.pdof.is_some() == d0.pdof.is_some()
                                && d.profile.depths().len() == d0.profile.depths().len()
                                && d.profile.segment_widths().len() == d0.profile.segment_widths().len()
                                && d.profile.depths().len() <= MAX_POINTS
                        }
                        _ => false,
                    }
                })
        })
    }

    /// The site branch (`Kernel::site`) in lanes; clears `ok` where the
    /// scalar returns `None`.
    #[inline(always)]
    fn site_x4(
        &self,
        cases: &[&Case; 4],
        (u_s, nu_s, yaw_s): ([F; 2], [F; 2], [F; 2]),
        ok: &mut F,
        out: &mut QuadSite,
    ) -> Shared {
        let vehicle = |i: usize, f: fn(&crate::case::Vehicle) -> f64| gather(cases, |c| f(&c.vehicles[i]));
        let (c1, c2) = (vehicle(0, |v| v.approach_course), vehicle(1, |v| v.approach_course));
        let mass = [vehicle(0, |v| v.body.mass), vehicle(1, |v| v.body.mass)];
        let r = mass[1] / mass[0];
        let (d, closing_trig) = match self.courses {
            Some((d, (s, c))) => (F::splat(d), (F::splat(s), F::splat(c))),
            None => {
                let d = sin_lanes(c1 - c2);
                let axial = F::from(cases.map(|c| if super::axial(c) { f64::from_bits(u64::MAX) } else { 0.0 }));
                *ok &= !(axial | d.abs().simd_lt(F::splat(1e-12)));
                (d, sin_cos_lanes(c2 - c1))
            }
        };
        let [u_s1, u_s2] = u_s;
        let [nu_s1, nu_s2] = nu_s;
        let own_1 = sin_cos_lanes(nu_s1 - c1);
        let cross_21 = sin_cos_lanes(nu_s2 - c1);
        let own_2 = sin_cos_lanes(nu_s2 - c2);
        let cross_12 = sin_cos_lanes(nu_s1 - c2);
        let own = [own_1, own_2];
        let sines = [[own_1.0, cross_12.0], [cross_21.0, own_2.0]];
        let (u_o1, u_o2) = momentum::impact_speeds_from_sines([u_s1, u_s2], sines, d, r);
        let u_o = [u_o1, u_o2];
        // 2.3: Pol of each vehicle's components.
        let comps = [0, 1].map(|i| momentum::speed_change_components(u_s[i], own[i], u_o[i]));
        let dv = comps.map(|(x, y)| norm(x, y));
        let xi = comps.map(|(x, y)| atan2_lanes(y, x));
        *ok &= !dv[0].simd_lt(F::splat(super::super::site::NO_SPEED_CHANGE));
        let limit = match self.coulomb {
            Some(l) => F::splat(l),
            None => gather(cases, |c| momentum::coulomb_limit(c.options.vehicle_friction)),
        };
        let beta = [vehicle(0, |v| v.approach_sideslip), vehicle(1, |v| v.approach_sideslip)];
        let phis = [beta[0] + xi[0], beta[1] + xi[1]];
        let phi_trigs = [sin_cos_lanes(phis[0]), sin_cos_lanes(phis[1])];
        let mut centroids = [(F::splat(0.0), F::splat(0.0)); 2];
        let mut pdof = [F::splat(0.0); 2];
        let mut force_angle = [F::splat(0.0); 2];
        let mut lever = [F::splat(0.0); 2];
        let mut peak_force = [F::splat(0.0); 2];
        let mut cos_xi = [F::splat(0.0); 2];
        for i in 0..2 {
            let fixed = &self.fixed[i];
            pdof[i] = momentum::pdof(beta[i], xi[i]);
            centroids[i] = match fixed.centroid {
                Some((x, y)) => (F::splat(x), F::splat(y)),
                None => {
                    let c = cases.map(|c| damage_centroid_of(c, i));
                    (F::from(c.map(|p| p.0)), F::from(c.map(|p| p.1)))
                }
            };
            let (phi, phi_trig) = (phis[i], phi_trigs[i]);
            cos_xi[i] = select_or(same_bits(phi, xi[i]), phi_trig.1, || cos_lanes(xi[i]));
            lever[i] = damage::lever_arm_from_trig(centroids[i], phi_trig);
            force_angle[i] = momentum::force_angle_from_normal(F::splat(fixed.normal), pdof[i]);
            let width = vehicle(i, |v| v.damage.as_ref().map_or(0.0, |d| d.stiffness_width()));
            peak_force[i] = momentum::peak_force(dv[i], width, F::splat(1.0), mass[i]);
        }
        let closing = momentum::closing_speed_from_trig(u_o1, u_o2, closing_trig);
        let closing_direction =
            (!self.skip.closing_directions).then(|| momentum::closing_velocity_from_trig(u_o1, u_o2, closing_trig).1);
        let e1 = c1 + xi[0];
        let cos_11 = cos_lanes(nu_s1 - e1);
        let cos_22 = cos_lanes(nu_s2 - (c2 + xi[1]));
        let common_velocity_check =
            (!self.skip.common_velocity_check).then(|| u_s1 * cos_11 - u_s2 * cos_lanes(nu_s2 - e1));
        // 2.6, 2.7, summed from 0 as the scalar sums.
        let approach_yaw = [vehicle(0, |v| v.approach_yaw_rate), vehicle(1, |v| v.approach_yaw_rate)];
        let cos_to_force_line = [cos_11, cos_22];
        let mut sep_c = F::splat(0.0);
        let mut approach = F::splat(0.0);
        for i in 0..2 {
            sep_c += momentum::centroid_separation_term_from_cos(u_s[i], cos_to_force_line[i], lever[i], yaw_s[i]);
            approach += momentum::centroid_approach_term_from_cos(u_o[i], cos_xi[i], lever[i], approach_yaw[i]);
        }
        let (restitution, has) = momentum::restitution_from_trajectories_lanes(sep_c, approach);
        *ok &= has;
        *out = QuadSite {
            u_o,
            dv,
            xi,
            pdof,
            force_angle,
            lever,
            peak_force,
            closing,
            closing_direction,
            restitution,
            separation_at_centroid: sep_c,
            common_velocity_check,
        };
        Shared {
            own,
            closing_trig,
            centroids,
            limit,
            mass,
            beta,
            approach_yaw,
        }
    }

    /// The damage branch (`damage`, `vehicle_crush`) in lanes, revised mode
    /// with the oblique conversion; clears `ok` where the scalar returns
    /// `None`.
    #[inline(always)]
    fn damage_x4(
        &self,
        cases: &[&Case; 4],
        site: &QuadSite,
        shared: &Shared,
        u_s: [F; 2],
        ok: &mut F,
        (out, totals): (&mut [QuadVehicle; 2], &mut QuadTotals),
    ) {
        let first = cases[0];
        let limit = shared.limit;
        let vehicle = |i: usize, f: fn(&crate::case::Vehicle) -> f64| gather(cases, |c| f(&c.vehicles[i]));
        let dmg = |i: usize, f: fn(&crate::case::Damage) -> f64| {
            gather(cases, |c| c.vehicles[i].damage.as_ref().map_or(0.0, f))
        };
        // `chosen_pdofs`, revised mode: the momentum PDOFs are adopted
        // together where both satisfy Coulomb's law (the kernel's site
        // branch is never rejected, and gives both force angles).
        let credible = site.force_angle[0].abs().simd_le(limit) & site.force_angle[1].abs().simd_le(limit);
        let (mass, beta) = (shared.mass, shared.beta);
        let yaw_radius = [vehicle(0, |v| v.body.yaw_radius), vehicle(1, |v| v.body.yaw_radius)];
        for i in 0..2 {
            let fixed = &self.fixed[i];
            let normal = F::splat(fixed.normal);
            let d0 = first.vehicles[i].damage.as_ref().expect("checked by lanes_cover");
            let estimate = if d0.pdof.is_some() {
                dmg(i, |d| d.pdof.unwrap_or(0.0))
            } else {
                normal
            };
            let mut limited = F::splat(0.0);
            let pdof = select_or(credible, site.pdof[i], || {
                let xi_r = momentum::force_angle_from_normal(normal, estimate);
                limited = limit.simd_lt(xi_r.abs());
                let signed = xi_r.is_sign_negative().select(-limit.abs(), limit.abs());
                let bounded = select_or(!limited, estimate, || wrap_lanes(normal - signed));
                // A lane is never limited where the momentum PDOF is adopted.
                limited &= !credible;
                bounded
            });
            // `Angles::of`.
            let phi = pdof - F::splat(PI);
            let xi_r = momentum::force_angle_from_normal(normal, pdof);
            let xi = wrap_lanes(phi - beta[i]);
            // `angles_trig`, oblique conversion.
            let xi_r_trig = sin_cos_lanes(xi_r);
            let xi_trig = sin_cos_lanes(xi);
            let phi_trig = {
                let same = same_bits(phi, xi);
                if same.all() {
                    xi_trig
                } else {
                    let t = sin_cos_lanes(phi);
                    (same.select(xi_trig.0, t.0), same.select(xi_trig.1, t.1))
                }
            };
            let stiffness = [
                dmg(i, |d| d.stiffness.A),
                dmg(i, |d| d.stiffness.B),
                dmg(i, |d| d.stiffness.G),
            ];
            let (energy, converted) = oblique_energy(cases, i, fixed.lanes.as_ref(), stiffness, xi_r_trig);
            *ok &= converted;
            let sums = match fixed.profile {
                Some(s) => [F::splat(s.width), F::splat(s.area), F::splat(s.mean_measured)],
                None => {
                    let s = cases.map(|c| ProfileSums::of(c.vehicles[i].damage.as_ref().expect("checked")));
                    [
                        F::from(s.map(|s| s.width)),
                        F::from(s.map(|s| s.area)),
                        F::from(s.map(|s| s.mean_measured)),
                    ]
                }
            };
            let [sum_width, area, mean_measured] = sums;
            let cos = xi_r_trig.1;
            // Summed over the one part from 0, as `vehicle_crush` sums.
            let zero = F::splat(0.0);
            let e = zero + energy;
            let factored = zero + energy * F::splat(1.0);
            let depth_area = zero + area / cos;
            let width = zero + sum_width;
            let force =
                zero + crush::crush_force_from_sums_lanes([stiffness[0], stiffness[1]], sum_width, mean_measured, cos);
            let factor = zero.simd_lt(e).select(factored / e, F::splat(1.0));
            let mean = zero.simd_lt(width).select(depth_area / width, zero);
            let centroid = shared.centroids[i];
            let h = damage::lever_arm_from_trig(centroid, phi_trig);
            out[i] = QuadVehicle {
                pdof,
                momentum: credible,
                limited,
                xi,
                xi_trig,
                force_angle_estimated: d0
                    .pdof
                    .is_some()
                    .then(|| momentum::force_angle_from_normal(normal, estimate)),
                xi_r,
                energy: e,
                factor,
                ees: (F::splat(2.0) * e / mass[i]).sqrt(),
                mean,
                centroid,
                lever: h,
                gamma: damage::effective_mass_factor(h, yaw_radius[i]),
                delta_v: zero,
                yaw_rate: zero,
                impact_speed: zero,
                residual: zero,
                force,
            };
        }
        let [w1, w2] = out;
        // ε, R_s, the rebound factor and E*.
        let total_crush = w1.mean + w2.mean;
        let mean_crush = total_crush / F::splat(2.0);
        let eps = match first.options.restitution {
            Some(_) => gather(cases, |c| c.options.restitution.unwrap_or(0.0)),
            None => damage::restitution_from_crush(mean_crush),
        };
        let scrape = F::splat(0.0) + dmg(0, |d| d.scrape) + dmg(1, |d| d.scrape);
        let friction = gather(cases, |c| c.options.vehicle_friction);
        let r_s = damage::scraping_factor(scrape, friction, total_crush);
        let rebound = damage::rebound_factor(eps, first.options.rebound_factor);
        let factored = w1.energy * w1.factor + w2.energy * w2.factor;
        let e_star = damage::equivalent_energy(factored, r_s, rebound);
        // ΔV (4.6a,b) and the centroid speeds (4.6d, 4.3a).
        let gamma = [w1.gamma, w2.gamma];
        let r = mass[1] / mass[0];
        let dv1 = damage::delta_v_from_energy(e_star, mass[0], r, gamma);
        let dvs = [dv1, dv1 / r];
        let one = F::splat(1.0);
        let inverse_mass_sum = dv1 * (one / gamma[0] + one / (r * gamma[1]));
        let approach_yaw = shared.approach_yaw;
        let mut approach = [F::splat(0.0); 2];
        for (i, w) in [&mut *w1, &mut *w2].into_iter().enumerate() {
            w.delta_v = dvs[i];
            w.yaw_rate = damage::yaw_rate_from_damage(dvs[i], w.lever, yaw_radius[i], approach_yaw[i]);
            let (u_o, residual) = damage::approach_speed_from_trig(u_s[i], shared.own[i], dvs[i], w.xi_trig);
            w.impact_speed = u_o;
            w.residual = residual;
            approach[i] = u_o;
        }
        let closing = momentum::closing_speed_from_trig(approach[0], approach[1], shared.closing_trig);
        let closing_direction = (!self.skip.closing_directions)
            .then(|| momentum::closing_velocity_from_trig(approach[0], approach[1], shared.closing_trig).1);
        *totals = QuadTotals {
            closing,
            closing_direction,
            e_star,
            r_s,
            rebound,
            eps,
            separation_at_centroid: eps * inverse_mass_sum / (one + eps),
            closing_at_centroid: inverse_mass_sum / (one + eps),
        };
    }
}

/// A crush profile in lanes, every lane the same point: the depths and
/// segment widths of a profile that does not vary, splatted once per
/// kernel (not per four samples).
#[derive(Clone, Copy, Debug)]
pub(super) struct ProfileLanes {
    depths: [F; MAX_POINTS],
    widths: [F; MAX_POINTS],
    /// The number of depths.
    n: usize,
    /// The number of segment widths.
    segments: usize,
}

impl ProfileLanes {
    /// `d`'s profile in lanes; `None` beyond [`MAX_POINTS`] points.
    pub(super) fn of(d: &crate::case::Damage) -> Option<ProfileLanes> {
        let (depths, widths) = (d.profile.depths(), d.profile.segment_widths());
        if depths.len() > MAX_POINTS || widths.len() > MAX_POINTS {
            return None;
        }
        let mut p = ProfileLanes {
            depths: [F::splat(0.0); MAX_POINTS],
            widths: [F::splat(0.0); MAX_POINTS],
            n: depths.len(),
            segments: widths.len(),
        };
        for (lane, &x) in p.depths.iter_mut().zip(depths) {
            *lane = F::splat(x);
        }
        for (lane, &x) in p.widths.iter_mut().zip(widths) {
            *lane = F::splat(x);
        }
        Some(p)
    }
}

/// One vehicle's oblique crush energy (3.2b–d) in lanes, as
/// [`crush::oblique_crush_energy_from_trig`] computes it for each lane:
/// the energy and the lanes where the conversion succeeds. `fixed`: the
/// profile the four samples share (the kernel's, which does not vary),
/// else each sample's is read.
#[inline(always)]
fn oblique_energy(cases: &[&Case; 4], i: usize, fixed: Option<&ProfileLanes>, k: [F; 3], trig: Trig) -> (F, F) {
    fn profile(c: &Case, i: usize) -> &crate::case::CrushProfile {
        &c.vehicles[i].damage.as_ref().expect("checked by lanes_cover").profile
    }
    if let Some(p) = fixed {
        return crush::oblique_crush_energy_lanes(k, &p.widths[..p.segments], &p.depths[..p.n], trig);
    }
    let p0 = profile(cases[0], i);
    let (n, segments) = (p0.depths().len(), p0.segment_widths().len());
    let mut depths = [F::splat(0.0); MAX_POINTS];
    let mut widths = [F::splat(0.0); MAX_POINTS];
    let p = cases.map(|c| profile(c, i));
    for (j, lane) in depths.iter_mut().enumerate().take(n) {
        *lane = F::from(p.map(|p| p.depths()[j]));
    }
    for (j, lane) in widths.iter_mut().enumerate().take(segments) {
        *lane = F::from(p.map(|p| p.segment_widths()[j]));
    }
    crush::oblique_crush_energy_lanes(k, &widths[..segments], &depths[..n], trig)
}

/// Each lane of `x` (stored once, read by lane).
#[inline(always)]
fn arr(x: F) -> [f64; 4] {
    x.to_array()
}

/// Each lane of both vehicles' `x`.
#[inline(always)]
fn arr2(x: [F; 2]) -> [[f64; 4]; 2] {
    x.map(arr)
}

/// The site branch's values into each lane's `rec.site`, as `Kernel::site`
/// writes them (each `SiteVehicle` built whole, and the result
/// destructured without `..`, so that a field added must be set here).
/// Every lane is written: a lane without a value is then reconstructed in
/// full, which writes over it.
fn write_site(s: &QuadSite, recs: &mut [&mut Reconstruction; 4]) {
    let (u_o, dv, xi, pdof) = (arr2(s.u_o), arr2(s.dv), arr2(s.xi), arr2(s.pdof));
    let (force_angle, lever, peak_force) = (arr2(s.force_angle), arr2(s.lever), arr2(s.peak_force));
    let (closing, restitution, sep_c) = (arr(s.closing), arr(s.restitution), arr(s.separation_at_centroid));
    let closing_dir = s.closing_direction.map(arr);
    let check = s.common_velocity_check.map(arr);
    for (k, rec) in recs.iter_mut().enumerate() {
        let SiteResult {
            vehicles,
            closing_speed,
            closing_direction,
            restitution: site_restitution,
            separation_speed_at_centroid,
            common_velocity_check,
            momentum_rejected,
        } = &mut rec.site;
        for i in 0..2 {
            vehicles[i] = SiteVehicle {
                impact_speed: Some(u_o[i][k]),
                delta_v: Some(dv[i][k]),
                delta_v_direction: Some(xi[i][k]),
                pdof: Some(pdof[i][k]),
                force_angle_from_normal: Some(force_angle[i][k]),
                lever_arm: Some(lever[i][k]),
                peak_force: Some(peak_force[i][k]),
            };
        }
        *closing_speed = Some(closing[k]);
        *closing_direction = closing_dir.map(|x| x[k]);
        *site_restitution = Some(restitution[k]);
        *separation_speed_at_centroid = Some(sep_c[k]);
        *common_velocity_check = check.map(|x| x[k]);
        *momentum_rejected = false;
    }
}

/// One vehicle's [`QuadVehicle`] by lane.
struct VehicleLanes {
    pdof: [f64; 4],
    momentum: [u64; 4],
    limited: [u64; 4],
    xi: [f64; 4],
    xi_trig: [(f64, f64); 4],
    force_angle_estimated: Option<[f64; 4]>,
    xi_r: [f64; 4],
    energy: [f64; 4],
    factor: [f64; 4],
    ees: [f64; 4],
    mean: [f64; 4],
    centroid: [[f64; 4]; 2],
    lever: [f64; 4],
    gamma: [f64; 4],
    delta_v: [f64; 4],
    yaw_rate: [f64; 4],
    impact_speed: [f64; 4],
    residual: [f64; 4],
    force: [f64; 4],
}

impl VehicleLanes {
    #[inline(always)]
    fn of(v: &QuadVehicle) -> VehicleLanes {
        VehicleLanes {
            pdof: arr(v.pdof),
            momentum: v.momentum.to_bits().to_array(),
            limited: v.limited.to_bits().to_array(),
            xi: arr(v.xi),
            xi_trig: lane_trig(v.xi_trig),
            force_angle_estimated: v.force_angle_estimated.map(arr),
            xi_r: arr(v.xi_r),
            energy: arr(v.energy),
            factor: arr(v.factor),
            ees: arr(v.ees),
            mean: arr(v.mean),
            centroid: [arr(v.centroid.0), arr(v.centroid.1)],
            lever: arr(v.lever),
            gamma: arr(v.gamma),
            delta_v: arr(v.delta_v),
            yaw_rate: arr(v.yaw_rate),
            impact_speed: arr(v.impact_speed),
            residual: arr(v.residual),
            force: arr(v.force),
        }
    }
}

/// The damage branch's values into each lane's `rec.damage`, as `damage`
/// and `vehicle_crush` write them (each `DamageVehicle` built whole); each
/// lane's [`Extras`] for the model error.
fn write_damage(w: &[QuadVehicle; 2], t: &QuadTotals, recs: &mut [&mut Reconstruction; 4]) -> [Extras; 4] {
    let v = [VehicleLanes::of(&w[0]), VehicleLanes::of(&w[1])];
    let (closing, e_star, r_s) = (arr(t.closing), arr(t.e_star), arr(t.r_s));
    let (rebound, eps) = (arr(t.rebound), arr(t.eps));
    let (sep_c, closing_c) = (arr(t.separation_at_centroid), arr(t.closing_at_centroid));
    let closing_dir = t.closing_direction.map(arr);
    for (k, rec) in recs.iter_mut().enumerate() {
        let DamageResult {
            vehicles,
            closing_speed,
            closing_direction,
            equivalent_energy,
            scraping_factor,
            rebound_factor,
            restitution,
            separation_speed_at_centroid,
            closing_speed_at_centroid,
        } = &mut rec.damage;
        for i in 0..2 {
            let v = &v[i];
            vehicles[i] = DamageVehicle {
                pdof: Some(v.pdof[k]),
                pdof_source: Some(if v.momentum[k] != 0 {
                    PdofSource::Momentum
                } else if v.limited[k] != 0 {
                    PdofSource::EstimatedLimited
                } else if v.force_angle_estimated.is_some() {
                    PdofSource::Estimated
                } else {
                    PdofSource::Normal
                }),
                delta_v_direction: Some(v.xi[k]),
                force_angle_estimated: v.force_angle_estimated.map(|x| x[k]),
                crush_angle: Some(v.xi_r[k]),
                crush_energy: Some(v.energy[k]),
                oblique_factor: Some(v.factor[k]),
                energy_equivalent_speed: Some(v.ees[k]),
                mean_crush: Some(v.mean[k]),
                reconstructed_crush: None,
                crush_centroid: Some((v.centroid[0][k], v.centroid[1][k])),
                lever_arm: Some(v.lever[k]),
                effective_mass_factor: Some(v.gamma[k]),
                delta_v: Some(v.delta_v[k]),
                yaw_rate: Some(v.yaw_rate[k]),
                impact_speed: Some(v.impact_speed[k]),
                crosswise_residual: Some(v.residual[k]),
                crush_force: Some(v.force[k]),
            };
        }
        *closing_speed = Some(closing[k]);
        *closing_direction = closing_dir.map(|x| x[k]);
        *equivalent_energy = Some(e_star[k]);
        *scraping_factor = Some(r_s[k]);
        *rebound_factor = Some(rebound[k]);
        *restitution = Some(eps[k]);
        *separation_speed_at_centroid = Some(sep_c[k]);
        *closing_speed_at_centroid = Some(closing_c[k]);
    }
    std::array::from_fn(|k| Extras {
        damage_direction_trig: [v[0].xi_trig[k], v[1].xi_trig[k]],
    })
}
