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
use crash_core::angle::wrap_lanes;
use crash_core::reconstruct::fast::Quad;
use crash_core::reconstruct::{DamageVehicle, Reconstruction};
use crash_core::trig::cos_lanes;
use rand_core::Rng;
#[cfg(test)]
use rand_distr::{Distribution as _, StandardNormal};
use wide::{f64x2, f64x4 as F};

/// The priors of one run, by branch and [`PairKind::index`].
#[derive(Clone, Debug)]
pub struct ModelErrors {
    site: [ModelError; KINDS],
    damage: [ModelError; KINDS],
    /// Every prior's two parts are non-negative numbers (not NaN, no −0):
    /// σ is then a plain compare-and-select ([`sigma`]).
    plain: bool,
    /// Move the damage branch's crosswise residual of 5.1 too (else it
    /// is left as reconstructed: [`ModelErrors::without_residual`]).
    residual: bool,
    /// Each prior's (relative, absolute) in both lanes of an `f64x2`, by
    /// branch (site, damage) and kind: the two vehicles' values of a kind
    /// move together ([`shift_pair`]).
    lanes: [[(f64x2, f64x2); KINDS]; 2],
    /// Each kind's (relative, absolute) of the site prior in lane 0 and
    /// the damage prior in lane 1: a case value's two branches move
    /// together.
    across: [(f64x2, f64x2); KINDS],
}

/// σ of `e` at `value`, [`ModelError::sigma`] bit for bit, cheaper when
/// `plain` (every prior's `relative` and `absolute` are not NaN and have
/// their sign bit clear).
///
/// `f64::max` handles a NaN operand (≈ 5 instructions a move); the select
/// `if p > a { p } else { a }` is one `maxsd`. They agree when `plain`:
/// p = relative·|value| is then NaN or a number with its sign bit clear
/// (both factors have it clear), and so is a = absolute, not NaN. A NaN
/// p gives a in both (`max` ignores the NaN, `p > a` is false); otherwise
/// both give the larger, and where p == a the two have the same bits (only
/// +0 and −0 are equal with different bits, and neither is −0).
#[inline]
fn sigma(e: ModelError, value: f64, plain: bool) -> f64 {
    if plain {
        let p = e.relative * value.abs();
        if p > e.absolute {
            p
        } else {
            e.absolute
        }
    } else {
        e.sigma(value)
    }
}

/// Whether `e`'s parts let [`sigma`] select instead of `f64::max`.
fn is_plain(e: &ModelError) -> bool {
    let part = |x: f64| !x.is_nan() && x.is_sign_positive();
    part(e.relative) && part(e.absolute)
}

/// One sample's draws: z per kind, for the site and the damage branch.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Draws {
    /// Site branch, by [`PairKind::index`].
    pub site: [f64; KINDS],
    /// Damage branch, by [`PairKind::index`].
    pub damage: [f64; KINDS],
}

/// Four samples' draws in SIMD lanes, as [`ModelErrors::draw_x4`] draws
/// them: lane l of each is sample l's [`Draws`].
#[derive(Clone, Copy, Debug, Default)]
pub struct DrawsX4 {
    /// Site branch, by [`PairKind::index`].
    pub site: [F; KINDS],
    /// Damage branch, by [`PairKind::index`].
    pub damage: [F; KINDS],
}

impl DrawsX4 {
    /// Sample `l`'s draws.
    pub fn lane(&self, l: usize) -> Draws {
        Draws {
            site: self.site.map(|z| z.as_array()[l]),
            damage: self.damage.map(|z| z.as_array()[l]),
        }
    }

    /// Four samples' draws in lanes, sample l in lane l.
    pub fn from_samples(d: [&Draws; 4]) -> DrawsX4 {
        DrawsX4 {
            site: std::array::from_fn(|k| F::from(d.map(|d| d.site[k]))),
            damage: std::array::from_fn(|k| F::from(d.map(|d| d.damage[k]))),
        }
    }
}

impl ModelErrors {
    /// The priors of `options` (the case's, after `priors_with_stated`).
    pub fn new(options: &AgreementOptions) -> ModelErrors {
        let site = PairKind::ALL.map(|k| options.tolerance(k).site);
        let damage = PairKind::ALL.map(|k| options.tolerance(k).damage);
        let plain = site.iter().chain(&damage).all(is_plain);
        let lanes = [site, damage].map(|b| b.map(|e| (f64x2::splat(e.relative), f64x2::splat(e.absolute))));
        let across = std::array::from_fn(|k| {
            let (s, d) = (site[k], damage[k]);
            (
                f64x2::from([s.relative, d.relative]),
                f64x2::from([s.absolute, d.absolute]),
            )
        });
        ModelErrors {
            site,
            damage,
            plain,
            residual: true,
            lanes,
            across,
        }
    }

    /// The same moves, but the damage branch's crosswise residual (5.1)
    /// left as the reconstruction gave it: for a run that tracks no
    /// output reading it, where its move costs a sine a vehicle (the
    /// cosine alone, `trig::cos`, has `sin_cos`'s bits). Every other value
    /// moves as with [`ModelErrors::new`]'s, bit for bit.
    pub fn without_residual(self) -> ModelErrors {
        ModelErrors {
            residual: false,
            ..self
        }
    }

    /// Draw one sample's z values (2 × [`KINDS`] standard normals): the
    /// site branch's in kind order, then the damage branch's.
    ///
    /// Each array filled in order, not one loop over their chain: the same
    /// draws in the same order, without the chain's `Option` per step
    /// (≈ 25 instructions a normal). Each is `StandardNormal`'s draw with
    /// its common case inlined ([`crate::ziggurat`]). They draw from a copy of the
    /// generator, written back at the end, so that its state can stay in
    /// registers instead of being stored after every normal.
    #[inline]
    pub fn draw<R: Rng + Clone>(rng: &mut R) -> Draws {
        let mut draws = Draws::default();
        Self::draw_into(rng, &mut draws);
        draws
    }

    /// [`ModelErrors::draw`] into `draws`, in place: the run's way, which
    /// keeps each sample's draws where it reads them (a returned `Draws`
    /// was copied into its `Option`, ≈ 17 instructions a sample).
    #[inline]
    pub fn draw_into<R: Rng + Clone>(rng: &mut R, draws: &mut Draws) {
        let mut local = rng.clone();
        Self::draw_from(&mut local, draws);
        *rng = local;
    }

    /// [`ModelErrors::draw_into`] from `rng` itself (a caller's local copy:
    /// [`crate::inputs::Inputs::sample_with_draws_into`]).
    #[inline(always)]
    pub(crate) fn draw_from<R: Rng + Clone>(rng: &mut R, draws: &mut Draws) {
        // `from_fn` calls in index order: site kinds 0..KINDS, then damage.
        draws.site = std::array::from_fn(|_| crate::ziggurat::standard_normal(rng));
        draws.damage = std::array::from_fn(|_| crate::ziggurat::standard_normal(rng));
    }

    /// [`ModelErrors::draw_from`] of four samples, sample l's from stream l
    /// of `streams`: the same normals in the same order in each lane.
    #[inline(always)]
    pub(crate) fn draw_x4(streams: &mut crate::streams::Streams, draws: &mut DrawsX4) {
        for z in &mut draws.site {
            *z = streams.standard_normal(crate::streams::ALL);
        }
        for z in &mut draws.damage {
            *z = streams.standard_normal(crate::streams::ALL);
        }
    }

    /// Move every paired output of `rec` by its branch's model error.
    pub fn apply(&self, draws: &Draws, rec: &mut Reconstruction) {
        self.apply_with_trig(draws, rec, None);
    }

    /// [`ModelErrors::apply`], given (sin, cos) of each vehicle's damage ξ_Δ
    /// before the move when the caller has them (the fast path computed
    /// them for 5.1: `crash_core::reconstruct::fast::Extras`); the same
    /// values, so the same bits. By reference: the kernel has just stored
    /// them one `f64` at a time, and a copy of the array by value loaded
    /// 16 bytes across two of those stores, which waits for both to reach
    /// the cache instead of being forwarded (≈ 1 % of a sample's time).
    ///
    /// One body for each value of `plain` (a constant in it, not a test a
    /// move), the two vehicles written out rather than looped over (the
    /// loop kept some thirty priors and draws in stack slots): the same
    /// moves, each of its own value, in the same order.
    pub fn apply_with_trig(
        &self,
        draws: &Draws,
        rec: &mut Reconstruction,
        damage_direction_trig: Option<&[(f64, f64); 2]>,
    ) {
        if self.plain {
            self.apply_in::<true>(draws, rec, damage_direction_trig);
        } else {
            self.apply_in::<false>(draws, rec, damage_direction_trig);
        }
    }

    #[inline(always)]
    fn apply_in<const PLAIN: bool>(
        &self,
        draws: &Draws,
        rec: &mut Reconstruction,
        damage_direction_trig: Option<&[(f64, f64); 2]>,
    ) {
        use PairKind::*;
        let Reconstruction {
            separation: [sep0, sep1],
            site: s,
            damage: d,
            ..
        } = rec;
        let [v0, v1] = &mut s.vehicles;
        let [w0, w1] = &mut d.vehicles;
        // The values both vehicles have, a kind's pair together (each
        // lane the scalar move's arithmetic on its own value).
        let pair = |b: usize, k: PairKind, xs: [&mut Option<f64>; 2]| {
            let z = &[&draws.site, &draws.damage][b][k.index()];
            let e = &[&self.site, &self.damage][b][k.index()];
            shift_pair::<PLAIN>([e, e], self.lanes[b][k.index()], [z, z], xs);
        };
        let (site_branch, damage_branch) = (0, 1);
        pair(site_branch, SeparationYawRate, [&mut sep0.yaw_rate, &mut sep1.yaw_rate]);
        pair(damage_branch, SeparationYawRate, [&mut w0.yaw_rate, &mut w1.yaw_rate]);
        pair(site_branch, ImpactForce, [&mut v0.peak_force, &mut v1.peak_force]);
        pair(damage_branch, ImpactForce, [&mut w0.crush_force, &mut w1.crush_force]);
        pair(site_branch, ImpactSpeed, [&mut v0.impact_speed, &mut v1.impact_speed]);
        pair(site_branch, DeltaV, [&mut v0.delta_v, &mut v1.delta_v]);
        // 5.1 reads the damage ΔV and direction before their moves.
        let before = [
            w0.delta_v.zip(w0.delta_v_direction),
            w1.delta_v.zip(w1.delta_v_direction),
        ];
        pair(damage_branch, DeltaV, [&mut w0.delta_v, &mut w1.delta_v]);
        // A force-angle error turns the PDOF and the ΔV direction back.
        let k = ForceAngle.index();
        angle_pair::<PLAIN>(
            &self.site[k],
            self.lanes[site_branch][k],
            &draws.site[k],
            [
                (
                    &mut v0.force_angle_from_normal,
                    [&mut v0.pdof, &mut v0.delta_v_direction],
                ),
                (
                    &mut v1.force_angle_from_normal,
                    [&mut v1.pdof, &mut v1.delta_v_direction],
                ),
            ],
        );
        // The damage branch's ΔV and force direction carry its model
        // error; 5.1 passes it on to the impact speed.
        angle_pair::<PLAIN>(
            &self.damage[k],
            self.lanes[damage_branch][k],
            &draws.damage[k],
            [
                (&mut w0.force_angle_estimated, [&mut w0.pdof, &mut w0.delta_v_direction]),
                (&mut w1.force_angle_estimated, [&mut w1.pdof, &mut w1.delta_v_direction]),
            ],
        );
        let trig = |i: usize| damage_direction_trig.map(|t| t[i]);
        self.pass_on(w0, before[0], trig(0));
        self.pass_on(w1, before[1], trig(1));
        // The case values: the site branch's and the damage branch's
        // together.
        let across = |k: PairKind, xs: [&mut Option<f64>; 2]| {
            let k = k.index();
            let (e, z) = ([&self.site[k], &self.damage[k]], [&draws.site[k], &draws.damage[k]]);
            shift_pair::<PLAIN>(e, self.across[k], z, xs);
        };
        across(
            CentroidSeparationSpeed,
            [&mut s.separation_speed_at_centroid, &mut d.separation_speed_at_centroid],
        );
        across(Restitution, [&mut s.restitution, &mut d.restitution]);
        across(ClosingSpeed, [&mut s.closing_speed, &mut d.closing_speed]);
    }

    /// [`ModelErrors::apply_with_trig`] of four samples in lanes (the
    /// kernel's [`Quad`], lane k of `draws` sample k's): each lane the
    /// scalar's arithmetic on its own value, so the same bits. Applies
    /// only where the scalar's moves are the plain ones (every prior
    /// `plain`, every moved value present) and the crosswise residual is
    /// not moved (no tracked output reads it: the default outputs, which
    /// alone go from the lanes to the statistics): `false`, `quad`
    /// untouched, otherwise (then move each sample's result alone).
    pub fn apply_x4(&self, draws: &DrawsX4, quad: &mut Quad) -> bool {
        use PairKind::*;
        if !self.plain || self.residual || quad.damage.iter().any(|w| w.force_angle_estimated.is_none()) {
            return false;
        }
        let z = |b: usize, k: PairKind| [&draws.site, &draws.damage][b][k.index()];
        let prior = |b: usize, k: PairKind| {
            let e = [&self.site, &self.damage][b][k.index()];
            (F::splat(e.relative), F::splat(e.absolute))
        };
        // v + σ(v)·z, σ = `if p > absolute { p } else { absolute }`, p = relative·|v|.
        let shift = |b: usize, k: PairKind, v: &mut F, z: F| {
            let (relative, absolute) = prior(b, k);
            let p = relative * v.abs();
            *v += p.simd_gt(absolute).select(p, absolute) * z;
        };
        let pair = |b: usize, k: PairKind, xs: [&mut F; 2]| {
            let z = z(b, k);
            for x in xs {
                shift(b, k, x, z);
            }
        };
        let (site_branch, damage_branch) = (0, 1);
        let Quad {
            separation_yaw_rate: [y0, y1],
            site: s,
            damage: [w0, w1],
            totals: t,
            ..
        } = quad;
        pair(site_branch, SeparationYawRate, [y0, y1]);
        pair(damage_branch, SeparationYawRate, [&mut w0.yaw_rate, &mut w1.yaw_rate]);
        let [p0, p1] = &mut s.peak_force;
        pair(site_branch, ImpactForce, [p0, p1]);
        pair(damage_branch, ImpactForce, [&mut w0.force, &mut w1.force]);
        let [u0, u1] = &mut s.u_o;
        pair(site_branch, ImpactSpeed, [u0, u1]);
        let [d0, d1] = &mut s.dv;
        pair(site_branch, DeltaV, [d0, d1]);
        let before = [w0.delta_v, w1.delta_v];
        pair(damage_branch, DeltaV, [&mut w0.delta_v, &mut w1.delta_v]);
        // A force-angle error δ = σ·z turns the PDOF and the ΔV direction back.
        let turn = |b: usize, force: &mut F, turned: [&mut F; 2]| {
            let (relative, absolute) = prior(b, ForceAngle);
            let p = relative * force.abs();
            let delta = p.simd_gt(absolute).select(p, absolute) * z(b, ForceAngle);
            *force = wrap_lanes(*force + delta);
            for x in turned {
                *x = wrap_lanes(*x - delta);
            }
        };
        for i in 0..2 {
            turn(site_branch, &mut s.force_angle[i], [&mut s.pdof[i], &mut s.xi[i]]);
        }
        for w in [&mut *w0, &mut *w1] {
            let estimated = w.force_angle_estimated.as_mut().expect("checked above");
            turn(damage_branch, estimated, [&mut w.pdof, &mut w.xi]);
        }
        // 5.1 passes the damage ΔV's move on (`pass_on`).
        // The residual is not moved (`!self.residual`, checked above).
        for (w, old_dv) in [&mut *w0, &mut *w1].into_iter().zip(before) {
            let old_cos = w.xi_trig.1;
            w.impact_speed += old_dv * old_cos - w.delta_v * cos_lanes(w.xi);
        }
        // The case values: the site branch's and the damage branch's.
        let across = |k: PairKind, [a, b]: [&mut F; 2]| {
            shift(site_branch, k, a, z(site_branch, k));
            shift(damage_branch, k, b, z(damage_branch, k));
        };
        across(
            CentroidSeparationSpeed,
            [&mut s.separation_at_centroid, &mut t.separation_at_centroid],
        );
        across(Restitution, [&mut s.restitution, &mut t.eps]);
        across(ClosingSpeed, [&mut s.closing, &mut t.closing]);
        true
    }

    /// 5.1's damage impact speed and residual of one vehicle after the
    /// moves ([`ModelErrors::apply_in`]), from its damage ΔV and direction
    /// `before` them; `old_trig`, (sin, cos) of that direction if known.
    #[inline(always)]
    fn pass_on(&self, w: &mut DamageVehicle, before: Option<(f64, f64)>, old_trig: Option<(f64, f64)>) {
        if let (Some(old), Some(new)) = (before, w.delta_v.zip(w.delta_v_direction)) {
            // U'_o = U_s cos(ν_s − ν_o) − U'_Δ cos ξ_Δ: only the last term moved.
            let (old_sin, old_cos) = match old_trig {
                Some(trig) => trig,
                None => crash_core::angle::sin_cos(old.1),
            };
            if !self.residual {
                if let Some(u) = w.impact_speed.as_mut() {
                    *u += old.0 * old_cos - new.0 * crash_core::trig::cos(new.1);
                }
                return;
            }
            let (new_sin, new_cos) = crash_core::angle::sin_cos(new.1);
            if let Some(u) = w.impact_speed.as_mut() {
                *u += old.0 * old_cos - new.0 * new_cos;
            }
            if let Some(r) = w.crosswise_residual.as_mut() {
                *r += old.0 * old_sin - new.0 * new_sin;
            }
        }
    }
}

/// Move two values (the two vehicles' of one branch, or the two
/// branches' of one case value) each by its prior `e` and draw `z`, each
/// [`shift`]'s arithmetic in its lane (`lanes`: the priors' relative and
/// absolute parts, lane by lane); one at a time when σ is not the select
/// or either has no value (out of line: the values of a sample the kernel
/// reconstructed are all there).
#[inline(always)]
fn shift_pair<const PLAIN: bool>(
    e: [&ModelError; 2],
    (relative, absolute): (f64x2, f64x2),
    z: [&f64; 2],
    [a, b]: [&mut Option<f64>; 2],
) {
    if !PLAIN {
        shift::<PLAIN>(*e[0], *z[0], a);
        shift::<PLAIN>(*e[1], *z[1], b);
        return;
    }
    match (a.as_mut(), b.as_mut()) {
        (Some(x), Some(y)) => {
            let v = f64x2::from([*x, *y]);
            // σ: `if p > absolute { p } else { absolute }` in each lane.
            let p = relative * v.abs();
            let sigma = crate::stats::gt_select(p, absolute);
            let [x1, y1] = (v + sigma * f64x2::from([*z[0], *z[1]])).to_array();
            (*x, *y) = (x1, y1);
        }
        _ => shift_each(e, z, [a, b]),
    }
}

/// [`shift`] of each value (plain σ): [`shift_pair`] when one has no value.
#[cold]
#[inline(never)]
fn shift_each(e: [&ModelError; 2], z: [&f64; 2], [a, b]: [&mut Option<f64>; 2]) {
    shift::<true>(*e[0], *z[0], a);
    shift::<true>(*e[1], *z[1], b);
}

/// Both vehicles' force-angle errors of one branch (`vehicles`: each one's
/// force angle and the two angles it turns): [`angle`] of each vehicle,
/// the two vehicles' angles in lanes (each lane [`angle`]'s arithmetic:
/// δ = σ·z, each angle moved by it and wrapped); one vehicle at a time
/// when σ is not the select or any of the six has no value.
#[inline(always)]
#[allow(clippy::type_complexity)] // each vehicle's three angles, as `angle` takes them
fn angle_pair<const PLAIN: bool>(
    e: &ModelError,
    (relative, absolute): (f64x2, f64x2),
    z: &f64,
    vehicles: [(&mut Option<f64>, [&mut Option<f64>; 2]); 2],
) {
    let [(f0, [p0, d0]), (f1, [p1, d1])] = vehicles;
    if !PLAIN {
        angle::<PLAIN>((*e, *z), f0, [p0, d0]);
        angle::<PLAIN>((*e, *z), f1, [p1, d1]);
        return;
    }
    match (
        f0.as_mut(),
        f1.as_mut(),
        p0.as_mut(),
        p1.as_mut(),
        d0.as_mut(),
        d1.as_mut(),
    ) {
        (Some(a0), Some(a1), Some(q0), Some(q1), Some(r0), Some(r1)) => {
            let a = f64x2::from([*a0, *a1]);
            let delta = crate::stats::gt_select(relative * a.abs(), absolute) * f64x2::splat(*z);
            [*a0, *a1] = wrap_pair(a + delta);
            [*q0, *q1] = wrap_pair(f64x2::from([*q0, *q1]) - delta);
            [*r0, *r1] = wrap_pair(f64x2::from([*r0, *r1]) - delta);
        }
        _ => angle_each(e, z, [(f0, [p0, d0]), (f1, [p1, d1])]),
    }
}

/// [`angle`] of each vehicle (plain σ): [`angle_pair`] when one of the
/// angles has no value.
#[cold]
#[inline(never)]
#[allow(clippy::type_complexity)]
fn angle_each(e: &ModelError, z: &f64, vehicles: [(&mut Option<f64>, [&mut Option<f64>; 2]); 2]) {
    for (force, turned) in vehicles {
        angle::<true>((*e, *z), force, turned);
    }
}

/// [`crash_core::angle::wrap`] of each lane: both as they are when both
/// are within (−π, π] (wrap's own test, its usual case), else wrap of each.
#[inline(always)]
fn wrap_pair(x: f64x2) -> [f64; 2] {
    use std::f64::consts::PI;
    let inside = x.simd_gt(f64x2::splat(-PI)) & x.simd_le(f64x2::splat(PI));
    if inside.all() {
        x.to_array()
    } else {
        x.to_array().map(crash_core::angle::wrap)
    }
}

/// Move one value by its branch's prior: v + σ(v)·z.
#[inline(always)]
fn shift<const PLAIN: bool>(e: ModelError, z: f64, x: &mut Option<f64>) {
    if let Some(v) = x.as_mut() {
        *v += sigma(e, *v, PLAIN) * z;
    }
}

/// A force-angle error δ = σ·z: the force angle moves by δ, the PDOF and
/// the ΔV direction of the same branch by −δ (each wrapped to (−π, π]).
#[inline(always)]
fn angle<const PLAIN: bool>((e, z): (ModelError, f64), force_angle: &mut Option<f64>, turned: [&mut Option<f64>; 2]) {
    // The angle's prior is absolute: σ does not depend on the value.
    let delta = sigma(e, force_angle.unwrap_or(0.0), PLAIN) * z;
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

    /// Uniform draws on [lo, hi) from a generator seeded with `seed`.
    fn uniform(seed: u64) -> impl FnMut(f64, f64) -> f64 {
        use rand_core::SeedableRng;
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(seed);
        move |lo, hi| lo + (hi - lo) * rand_distr::Distribution::<f64>::sample(&rand_distr::StandardUniform, &mut rng)
    }

    #[test]
    fn the_selected_sigma_is_the_priors_bit_for_bit() {
        // Over the default priors, edge values (signed zeros, infinities,
        // NaN, subnormals) and random ones: `sigma` with `plain` gives
        // `ModelError::sigma`'s bits, and `plain` is refused for a part
        // that is NaN or has its sign bit set (−0 included).
        use rand_core::SeedableRng;
        let mut rng = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(3);
        let edges = [
            0.0,
            -0.0,
            f64::MIN_POSITIVE,
            -f64::MIN_POSITIVE,
            5e-324,
            -5e-324,
            1.0,
            -1.0,
            MPH,
            -MPH,
            f64::MAX,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ];
        let mut errors: Vec<ModelError> = crash_core::agreement::DEFAULT_TOLERANCES
            .iter()
            .flat_map(|t| [t.site, t.damage])
            .collect();
        for &relative in &[0.0, 0.05, 0.15, 1.0, f64::INFINITY] {
            for &absolute in &[0.0, MPH, 1.0, f64::INFINITY] {
                errors.push(ModelError::new(relative, absolute));
            }
        }
        let bits = |x: f64| if x.is_nan() { u64::MAX } else { x.to_bits() };
        let mut compared = 0;
        for e in &errors {
            assert!(is_plain(e), "{e:?}");
            let random = (0..2000).map(|_| {
                let u: f64 = rand_distr::Distribution::sample(&rand_distr::StandardUniform, &mut rng);
                (u - 0.5) * 4.0 * e.absolute.max(1.0) / e.relative.max(1e-3)
            });
            for v in edges.iter().copied().chain(random) {
                assert_eq!(bits(sigma(*e, v, true)), bits(e.sigma(v)), "{e:?} at {v}");
                compared += 1;
            }
        }
        assert!(compared > 40_000);
        for bad in [
            ModelError::new(-0.0, MPH),
            ModelError::new(0.05, -0.0),
            ModelError::new(-0.05, MPH),
            ModelError::new(f64::NAN, MPH),
            ModelError::new(0.05, f64::NAN),
        ] {
            assert!(!is_plain(&bad), "{bad:?}");
        }
        // Not plain: the prior's own function.
        let e = ModelError::new(0.05, -0.0);
        for v in edges {
            assert_eq!(bits(sigma(e, v, false)), bits(e.sigma(v)));
        }
        // The default options' priors are plain, so a run takes the select.
        assert!(ModelErrors::new(&options()).plain);
    }

    #[test]
    fn a_pair_moves_as_each_value_alone() {
        // The two vehicles' values of a kind, or a case value's two
        // branches', moved in lanes: each the scalar move's bits, over
        // every default prior, random values and draws, edge values (±0,
        // ±∞, NaN, subnormals) and missing ones.
        let errors = ModelErrors::new(&options());
        let mut uniform = uniform(13);
        let edges = [
            0.0,
            -0.0,
            5e-324,
            -5e-324,
            1e300,
            -1e300,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NAN,
        ];
        let bits = |x: Option<f64>| x.map(|v| if v.is_nan() { u64::MAX } else { v.to_bits() });
        let mut paired = 0;
        // Lanes of one branch (both vehicles), and across the branches (2).
        for branch in 0..3 {
            for k in 0..KINDS {
                let (e, lanes) = match branch {
                    2 => ([&errors.site[k], &errors.damage[k]], errors.across[k]),
                    b => ([&[&errors.site, &errors.damage][b][k]; 2], errors.lanes[b][k]),
                };
                for n in 0..3000 {
                    let mut value = || match n % 10 {
                        0 => edges[(uniform(0.0, 9.0) as usize).min(8)],
                        _ => uniform(-50.0, 50.0),
                    };
                    let (x, y) = (value(), value());
                    let z = [uniform(-4.0, 4.0), uniform(-4.0, 4.0)];
                    let z = if branch == 2 { z } else { [z[0]; 2] };
                    let (x, y) = match n % 7 {
                        0 => (None, Some(y)),
                        1 => (Some(x), None),
                        _ => (Some(x), Some(y)),
                    };
                    let (mut a, mut b) = (x, y);
                    shift_pair::<true>(e, lanes, [&z[0], &z[1]], [&mut a, &mut b]);
                    let (mut want_a, mut want_b) = (x, y);
                    shift::<true>(*e[0], z[0], &mut want_a);
                    shift::<true>(*e[1], z[1], &mut want_b);
                    let (got, want) = ((bits(a), bits(b)), (bits(want_a), bits(want_b)));
                    assert_eq!(got, want, "{e:?} {x:?} {y:?} {z:?}");
                    paired += usize::from(x.is_some() && y.is_some());
                }
            }
        }
        assert!(paired > 10_000);
    }

    #[test]
    fn a_pair_of_force_angle_errors_turns_as_each_vehicle_alone() {
        // Both vehicles' three angles moved in lanes: [`angle`]'s bits for
        // each, over both branches' default priors and a relative one,
        // random angles near and beyond ±π (so that some wrap, in one lane
        // or both), edge values and missing ones.
        let mut o = options();
        o.tolerance_mut(PairKind::ForceAngle).site = ModelError::new(0.3, 2.0 * DEGREE);
        let priors = [ModelErrors::new(&options()), ModelErrors::new(&o)];
        let mut uniform = uniform(21);
        let bits = |x: Option<f64>| x.map(|v| if v.is_nan() { u64::MAX } else { v.to_bits() });
        let k = PairKind::ForceAngle.index();
        let (mut paired, mut wrapped) = (0, 0);
        for errors in &priors {
            for (branch, e) in [&errors.site[k], &errors.damage[k]].into_iter().enumerate() {
                for n in 0..4000 {
                    let mut angles = [0; 6].map(|_| match n % 13 {
                        0 => Some([-0.0, f64::NAN, 7.0, -std::f64::consts::PI][n % 4]),
                        1 => None,
                        _ => Some(uniform(-3.3, 3.3)),
                    });
                    if n % 5 == 0 {
                        angles = angles.map(|a| a.map(|x| x.clamp(-3.1, 3.1)));
                    }
                    let z = uniform(-20.0, 20.0);
                    let mut lanes = angles;
                    let [f0, p0, d0, f1, p1, d1] = &mut lanes;
                    angle_pair::<true>(e, errors.lanes[branch][k], &z, [(f0, [p0, d0]), (f1, [p1, d1])]);
                    let mut want = angles;
                    let [f0, p0, d0, f1, p1, d1] = &mut want;
                    angle::<true>((*e, z), f0, [p0, d0]);
                    angle::<true>((*e, z), f1, [p1, d1]);
                    assert_eq!(lanes.map(bits), want.map(bits), "{e:?} {angles:?} {z}");
                    paired += usize::from(angles.iter().all(Option::is_some));
                    // A force angle that left (−π, π] and was wrapped back.
                    let moved = angles[0].map(|a| a + sigma(*e, a, true) * z);
                    wrapped += usize::from(moved.is_some_and(|m| m.abs() > std::f64::consts::PI));
                }
            }
        }
        assert!(paired > 10_000 && wrapped > 1_000, "{paired} {wrapped}");
    }

    #[test]
    fn the_draws_are_the_generators_normals_in_order() {
        // The stream fixes a seed's report: site kinds 0..KINDS, then damage.
        use rand_core::SeedableRng;
        let mut a = rand_xoshiro::Xoshiro256PlusPlus::seed_from_u64(11);
        let mut b = a.clone();
        for _ in 0..1000 {
            let d = ModelErrors::draw(&mut a);
            for z in d.site.iter().chain(&d.damage) {
                let want: f64 = StandardNormal.sample(&mut b);
                assert_eq!(z.to_bits(), want.to_bits());
            }
        }
        assert_eq!(a.next_u64(), b.next_u64());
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
        // Over random states and draws: the moved impact speed and residual
        // equal 5.1 recomputed from scratch with the moved ΔV and direction.
        use crash_core::damage::approach_speed_from_damage;
        let errors = ModelErrors::new(&options());
        let mut uniform = uniform(7);
        for _ in 0..2000 {
            let (u_s, nu_s, nu_o) = (uniform(0.0, 40.0), uniform(-3.2, 3.2), uniform(-3.2, 3.2));
            let (dv, xi) = (uniform(0.0, 30.0), uniform(-3.2, 3.2));
            let (u_o, residual) = approach_speed_from_damage(u_s, nu_s, nu_o, dv, xi);
            let mut rec = Reconstruction::blank(Mode::Revised);
            let v = &mut rec.damage.vehicles[0];
            (v.delta_v, v.delta_v_direction) = (Some(dv), Some(xi));
            (v.impact_speed, v.crosswise_residual) = (Some(u_o), Some(residual));
            v.force_angle_estimated = Some(uniform(-1.0, 1.0));
            let mut draws = Draws::default();
            draws.damage[PairKind::DeltaV.index()] = uniform(-3.0, 3.0);
            draws.damage[PairKind::ForceAngle.index()] = uniform(-3.0, 3.0);
            errors.apply(&draws, &mut rec);
            let v = &rec.damage.vehicles[0];
            let (want, want_residual) =
                approach_speed_from_damage(u_s, nu_s, nu_o, v.delta_v.unwrap(), v.delta_v_direction.unwrap());
            // σ = max(15 % of ΔV, 1 mph), the default damage prior.
            let z = draws.damage[PairKind::DeltaV.index()];
            let moved = dv + (0.15 * dv).max(crash_core::units::MPH) * z;
            assert!((v.delta_v.unwrap() - moved).abs() < 1e-12);
            assert!(
                (v.impact_speed.unwrap() - want).abs() < 1e-9,
                "{} vs {want}",
                v.impact_speed.unwrap()
            );
            assert!((v.crosswise_residual.unwrap() - want_residual).abs() < 1e-9);
        }
    }

    #[test]
    fn without_the_residual_every_other_value_moves_the_same() {
        // Random states and draws, with and without the residual's move:
        // the same results but the crosswise residual, which stays.
        let (all, some) = (
            ModelErrors::new(&options()),
            ModelErrors::new(&options()).without_residual(),
        );
        let mut uniform = uniform(5);
        for _ in 0..5000 {
            let mut rec = Reconstruction::blank(Mode::Revised);
            for i in 0..2 {
                let v = &mut rec.damage.vehicles[i];
                (v.delta_v, v.delta_v_direction) = (Some(uniform(0.0, 30.0)), Some(uniform(-3.2, 3.2)));
                (v.impact_speed, v.crosswise_residual) = (Some(uniform(0.0, 40.0)), Some(uniform(-5.0, 5.0)));
                v.force_angle_estimated = Some(uniform(-1.0, 1.0));
                v.pdof = Some(uniform(-3.2, 3.2));
                rec.site.vehicles[i].impact_speed = Some(uniform(0.0, 40.0));
            }
            let mut draws = Draws::default();
            for z in draws.site.iter_mut().chain(&mut draws.damage) {
                *z = uniform(-3.0, 3.0);
            }
            let trig = (uniform(0.0, 1.0) < 0.5)
                .then(|| [0, 1].map(|i| crash_core::angle::sin_cos(rec.damage.vehicles[i].delta_v_direction.unwrap())));
            let (mut a, mut b) = (rec.clone(), rec.clone());
            all.apply_with_trig(&draws, &mut a, trig.as_ref());
            some.apply_with_trig(&draws, &mut b, trig.as_ref());
            for i in 0..2 {
                assert_ne!(
                    a.damage.vehicles[i].crosswise_residual,
                    rec.damage.vehicles[i].crosswise_residual
                );
                assert_eq!(
                    b.damage.vehicles[i].crosswise_residual,
                    rec.damage.vehicles[i].crosswise_residual
                );
                b.damage.vehicles[i].crosswise_residual = a.damage.vehicles[i].crosswise_residual;
            }
            assert_eq!(format!("{a:?}"), format!("{b:?}"));
        }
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
