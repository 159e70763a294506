//! The branches' model errors, sampled with the inputs.
//!
//! A stated input uncertainty says how well the investigator measured; it
//! says nothing of how well the model turns the measurements into a speed
//! (a class stiffness against the vehicle's own, the linear crush model,
//! the restitution law 3.4, the run-out model). Those are the model-error
//! priors of [`crash_core::agreement`] (the same ones the pair check, the
//! combined estimates and refine use, after
//! [`priors_with_stated`](crash_core::agreement::priors_with_stated) so that
//! no stated uncertainty counts twice). Without them the damage branch's
//! 95 % intervals covered the truth in 78 % (5.1) and 41 % (ΔV) of the
//! synthetic-truth study's cases (docs/validation.md, finding 4).
//!
//! Each sample draws one standard normal z per branch and kind of pair
//! (shared by the two vehicles: a kind's two rows share their model error,
//! as refine's verdict counts them) and moves that branch's half of every
//! pair of the kind by σ(value)·z, σ the prior
//! ([`ModelError::sigma`](crash_core::agreement::ModelError::sigma)). A
//! force-angle error δ moves the PDOF and the ΔV direction of the same
//! branch by −δ (ξ_r = ξ_n − PDOF, PDOF = β + ξ_Δ + 180°, eqs. 2.3, 2.4),
//! so that the three stay consistent. The damage impact speed is not given
//! an error of its own: 5.1 (U'_o = U_s cos(ν_s − ν_o) − U'_Δ cos ξ_Δ) passes
//! on the moved ΔV and direction, exactly (U_s and the courses carry no
//! stiffness error; the synthetic-truth study found the 15 % of the pair
//! check conservative for 5.1 for that reason), and its crosswise residual
//! with it. The other outputs (energies, centroids, the intermediate
//! speeds) are the model's and are not moved.

use crash_core::agreement::{AgreementOptions, ModelError, PairKind, KINDS};
use crash_core::reconstruct::Reconstruction;
use rand_core::Rng;
use rand_distr::{Distribution as _, StandardNormal};

/// The priors of one run, by branch and [`PairKind::index`].
#[derive(Clone, Debug)]
pub struct ModelErrors {
    site: [ModelError; KINDS],
    damage: [ModelError; KINDS],
}

/// One sample's draws: z per kind, for the site and the damage branch.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Draws {
    /// Site branch, by [`PairKind::index`].
    pub site: [f64; KINDS],
    /// Damage branch, by [`PairKind::index`].
    pub damage: [f64; KINDS],
}

impl ModelErrors {
    /// The priors of `options` (the case's, after `priors_with_stated`).
    pub fn new(options: &AgreementOptions) -> ModelErrors {
        ModelErrors {
            site: PairKind::ALL.map(|k| options.tolerance(k).site),
            damage: PairKind::ALL.map(|k| options.tolerance(k).damage),
        }
    }

    /// Draw one sample's z values (2 × [`KINDS`] standard normals).
    pub fn draw<R: Rng + ?Sized>(rng: &mut R) -> Draws {
        let mut d = Draws::default();
        for z in d.site.iter_mut().chain(d.damage.iter_mut()) {
            *z = StandardNormal.sample(rng);
        }
        d
    }

    /// Move every paired output of `rec` by its branch's model error.
    pub fn apply(&self, draws: &Draws, rec: &mut Reconstruction) {
        let shift = |e: ModelError, z: f64, x: &mut Option<f64>| {
            if let Some(v) = x.as_mut() {
                *v += e.sigma(*v) * z;
            }
        };
        let site = |k: PairKind| (self.site[k.index()], draws.site[k.index()]);
        let damage = |k: PairKind| (self.damage[k.index()], draws.damage[k.index()]);
        let Reconstruction {
            separation,
            site: s,
            damage: d,
            ..
        } = rec;
        for (sep, (v, w)) in separation
            .iter_mut()
            .zip(s.vehicles.iter_mut().zip(d.vehicles.iter_mut()))
        {
            let (e, z) = site(PairKind::SeparationYawRate);
            shift(e, z, &mut sep.yaw_rate);
            let (e, z) = damage(PairKind::SeparationYawRate);
            shift(e, z, &mut w.yaw_rate);
            let (e, z) = site(PairKind::ImpactForce);
            shift(e, z, &mut v.peak_force);
            let (e, z) = damage(PairKind::ImpactForce);
            shift(e, z, &mut w.crush_force);
            let (e, z) = site(PairKind::ImpactSpeed);
            shift(e, z, &mut v.impact_speed);
            let (e, z) = site(PairKind::DeltaV);
            shift(e, z, &mut v.delta_v);
            let (e, z) = site(PairKind::ForceAngle);
            angle(
                e,
                z,
                &mut v.force_angle_from_normal,
                [&mut v.pdof, &mut v.delta_v_direction],
            );
            // The damage branch's ΔV and force direction carry its model
            // error; 5.1 passes it on to the impact speed.
            let before = w.delta_v.zip(w.delta_v_direction);
            let (e, z) = damage(PairKind::DeltaV);
            shift(e, z, &mut w.delta_v);
            let (e, z) = damage(PairKind::ForceAngle);
            angle(
                e,
                z,
                &mut w.force_angle_estimated,
                [&mut w.pdof, &mut w.delta_v_direction],
            );
            if let (Some(old), Some(new)) = (before, w.delta_v.zip(w.delta_v_direction)) {
                let (along, across) = (
                    |(dv, xi): (f64, f64)| dv * xi.cos(),
                    |(dv, xi): (f64, f64)| dv * xi.sin(),
                );
                if let Some(u) = w.impact_speed.as_mut() {
                    *u += along(old) - along(new);
                }
                if let Some(r) = w.crosswise_residual.as_mut() {
                    *r += across(old) - across(new);
                }
            }
        }
        let (e, z) = site(PairKind::CentroidSeparationSpeed);
        shift(e, z, &mut s.separation_speed_at_centroid);
        let (e, z) = damage(PairKind::CentroidSeparationSpeed);
        shift(e, z, &mut d.separation_speed_at_centroid);
        let (e, z) = site(PairKind::Restitution);
        shift(e, z, &mut s.restitution);
        let (e, z) = damage(PairKind::Restitution);
        shift(e, z, &mut d.restitution);
        let (e, z) = site(PairKind::ClosingSpeed);
        shift(e, z, &mut s.closing_speed);
        let (e, z) = damage(PairKind::ClosingSpeed);
        shift(e, z, &mut d.closing_speed);
    }
}

/// A force-angle error δ = σ·z: the force angle moves by δ, the PDOF and
/// the ΔV direction of the same branch by −δ (each wrapped to (−π, π]).
fn angle(e: ModelError, z: f64, force_angle: &mut Option<f64>, turned: [&mut Option<f64>; 2]) {
    // The angle's prior is absolute: σ does not depend on the value.
    let delta = e.sigma(force_angle.unwrap_or(0.0)) * z;
    if let Some(a) = force_angle.as_mut() {
        *a = crash_core::angle::wrap(*a + delta);
    }
    for x in turned {
        if let Some(a) = x.as_mut() {
            *a = crash_core::angle::wrap(*a - delta);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crash_core::agreement::PairTolerance;
    use crash_core::case::Mode;
    use crash_core::units::{DEGREE, MPH};

    fn options() -> AgreementOptions {
        AgreementOptions::default()
    }

    #[test]
    fn a_unit_draw_moves_each_half_by_its_prior() {
        let errors = ModelErrors::new(&options());
        let mut rec = Reconstruction::blank(Mode::Revised);
        rec.damage.vehicles[0].delta_v = Some(10.0);
        rec.site.vehicles[1].delta_v = Some(10.0);
        rec.damage.vehicles[1].delta_v = Some(0.1);
        rec.damage.vehicles[1].delta_v_direction = Some(0.0);
        let mut draws = Draws::default();
        draws.damage[PairKind::DeltaV.index()] = -1.0;
        draws.site[PairKind::ImpactSpeed.index()] = 1.0;
        rec.site.vehicles[0].impact_speed = Some(20.0);
        errors.apply(&draws, &mut rec);
        // 15 % of 10 m/s (the default damage prior, given stiffness).
        assert!((rec.damage.vehicles[0].delta_v.unwrap() - 8.5).abs() < 1e-12);
        // 5 % of 20 m/s, the site prior.
        assert!((rec.site.vehicles[0].impact_speed.unwrap() - 21.0).abs() < 1e-12);
        // Site ΔV untouched (its z is 0).
        assert_eq!(rec.site.vehicles[1].delta_v, Some(10.0));
        // The 1 mph floor below 1/0.15 mph.
        assert!((rec.damage.vehicles[1].delta_v.unwrap() - (0.1 - MPH)).abs() < 1e-12);
        // No value stays no value.
        assert_eq!(rec.damage.vehicles[0].impact_speed, None);
    }

    #[test]
    fn the_damage_impact_speed_follows_5_1_with_the_moved_delta_v() {
        use crash_core::damage::approach_speed_from_damage;
        let errors = ModelErrors::new(&options());
        let (u_s, nu_s, nu_o, dv, xi) = (12.0, 0.3, 0.1, 9.0, 2.5);
        let (u_o, residual) = approach_speed_from_damage(u_s, nu_s, nu_o, dv, xi);
        let mut rec = Reconstruction::blank(Mode::Revised);
        let v = &mut rec.damage.vehicles[0];
        (v.delta_v, v.delta_v_direction) = (Some(dv), Some(xi));
        (v.impact_speed, v.crosswise_residual) = (Some(u_o), Some(residual));
        v.force_angle_estimated = Some(0.2);
        let mut draws = Draws::default();
        draws.damage[PairKind::DeltaV.index()] = 0.7;
        draws.damage[PairKind::ForceAngle.index()] = -1.3;
        errors.apply(&draws, &mut rec);
        let v = &rec.damage.vehicles[0];
        let (want, want_residual) =
            approach_speed_from_damage(u_s, nu_s, nu_o, v.delta_v.unwrap(), v.delta_v_direction.unwrap());
        assert!((v.delta_v.unwrap() - dv * (1.0 + 0.15 * 0.7)).abs() < 1e-12);
        assert!((v.impact_speed.unwrap() - want).abs() < 1e-12);
        assert!((v.crosswise_residual.unwrap() - want_residual).abs() < 1e-12);
    }

    #[test]
    fn a_force_angle_error_turns_the_pdof_and_the_delta_v_direction_back() {
        let mut o = options();
        *o.tolerance_mut(PairKind::ForceAngle) = PairTolerance {
            site: ModelError::new(0.0, 5.0 * DEGREE),
            damage: ModelError::new(0.0, 10.0 * DEGREE),
        };
        let errors = ModelErrors::new(&o);
        let mut rec = Reconstruction::blank(Mode::Revised);
        let v = &mut rec.damage.vehicles[0];
        v.force_angle_estimated = Some(20.0 * DEGREE);
        v.pdof = Some(-20.0 * DEGREE);
        v.delta_v_direction = Some(175.0 * DEGREE);
        let mut draws = Draws::default();
        draws.damage[PairKind::ForceAngle.index()] = 1.0;
        errors.apply(&draws, &mut rec);
        let v = &rec.damage.vehicles[0];
        assert!((v.force_angle_estimated.unwrap() - 30.0 * DEGREE).abs() < 1e-12);
        assert!((v.pdof.unwrap() + 30.0 * DEGREE).abs() < 1e-12);
        // 165°: wrapped, still in (−180°, 180°].
        assert!((v.delta_v_direction.unwrap() - 165.0 * DEGREE).abs() < 1e-12);
        // The relation of 2.4 holds after the move: ξ_r = ξ_n − PDOF, ξ_n = 0 here.
        assert!((v.force_angle_estimated.unwrap() + v.pdof.unwrap()).abs() < 1e-12);
    }
}
