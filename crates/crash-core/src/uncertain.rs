//! Uncertain inputs: which input of a case a distribution applies to, the
//! distribution itself (SI), and how to read and write that input in a
//! [`Case`] so that a sampler can vary it in place, without allocating.

use crate::case::{Case, Damage, Trajectory, Vehicle};
use crate::units::{Dimension, LengthKind};
use serde::Serialize;

/// A distribution of one input, in SI units.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
#[serde(tag = "kind", rename_all = "snake_case")]
pub enum Distribution {
    /// Uniform on [min, max].
    Uniform {
        /// Lower bound (SI).
        min: f64,
        /// Upper bound (SI).
        max: f64,
    },
    /// Normal (mean, sd), truncated to [min, max] (physical bounds; ±∞ when none).
    Normal {
        /// Mean before truncation (SI).
        mean: f64,
        /// Standard deviation before truncation (SI).
        sd: f64,
        /// Lower truncation bound (SI; −∞ when none).
        min: f64,
        /// Upper truncation bound (SI; +∞ when none).
        max: f64,
    },
    /// Triangular on [min, max] with its mode.
    Triangular {
        /// Lower bound (SI).
        min: f64,
        /// The most likely value (SI).
        mode: f64,
        /// Upper bound (SI).
        max: f64,
    },
}

impl Distribution {
    /// The bounds a sample can take.
    pub fn bounds(&self) -> (f64, f64) {
        match *self {
            Distribution::Uniform { min, max } | Distribution::Triangular { min, max, .. } => (min, max),
            Distribution::Normal { min, max, .. } => (min, max),
        }
    }

    /// The spread used to weigh and scale this input (its standard
    /// deviation; for the truncated normal, the sd before truncation).
    ///
    /// Formula: uniform (max − min)/√12; triangular
    /// √((a² + b² + c² − ab − ac − bc)/18) with a = min, b = max, c = mode.
    /// Units: those of the input (SI).
    /// Reference: the variances of the uniform and triangular distributions
    /// (any statistics text); the distributions' forms in docs/uncertainty.md.
    pub fn sd(&self) -> f64 {
        match *self {
            Distribution::Uniform { min, max } => (max - min) / 12f64.sqrt(),
            Distribution::Normal { sd, .. } => sd,
            Distribution::Triangular {
                min: a,
                mode: c,
                max: b,
            } => ((a * a + b * b + c * c - a * b - a * c - b * c) / 18.0).sqrt(),
        }
    }

    /// The central value: the mean of the uniform, the normal's mean, the
    /// triangular's mode.
    pub fn centre(&self) -> f64 {
        match *self {
            Distribution::Uniform { min, max } => 0.5 * (min + max),
            Distribution::Normal { mean, .. } => mean,
            Distribution::Triangular { mode, .. } => mode,
        }
    }
}

/// Which input of a case: a field of the validated [`Case`]. Vehicle
/// indices are 0 and 1; crush points are 0-based.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(tag = "field", content = "at", rename_all = "snake_case")]
pub enum Target {
    /// [`Body::mass`](crate::case::Body::mass) of a vehicle.
    Mass(usize),
    /// [`Body::front_axle`](crate::case::Body::front_axle), a.
    FrontAxle(usize),
    /// [`Body::rear_axle`](crate::case::Body::rear_axle), b.
    RearAxle(usize),
    /// [`Body::yaw_radius`](crate::case::Body::yaw_radius), k.
    YawRadius(usize),
    /// [`Vehicle::approach_course`], ν_o.
    ApproachCourse(usize),
    /// [`Vehicle::approach_sideslip`], β_o.
    ApproachSideslip(usize),
    /// [`Vehicle::approach_yaw_rate`], ψ̇_o.
    ApproachYawRate(usize),
    /// [`Vehicle::separation_course`], ν_s.
    SeparationCourse(usize),
    /// [`Vehicle::separation_speed`], U_s given directly.
    SeparationSpeed(usize),
    /// [`Vehicle::separation_yaw_rate`], ψ̇_s given directly.
    SeparationYawRate(usize),
    /// [`Trajectory::spin_angle`], ψ_s.
    SpinAngle(usize),
    /// [`Trajectory::spin_distance`], s_s.
    SpinDistance(usize),
    /// [`Trajectory::final_distance`], s_f.
    FinalDistance(usize),
    /// [`Trajectory::friction`], μ.
    Friction(usize),
    /// [`Trajectory::braking`], θ.
    Braking(usize),
    /// The damage width L: the segment widths scale with it.
    DamageWidth(usize),
    /// One crush depth (vehicle, point).
    Crush(usize, usize),
    /// [`Damage::offset`], D.
    DamageOffset(usize),
    /// [`Damage::pdof`], the estimated PDOF.
    Pdof(usize),
    /// The stiffness coefficient A of a damage.
    StiffnessA(usize),
    /// The stiffness coefficient B of a damage.
    StiffnessB(usize),
    /// The stiffness coefficient G of a damage.
    StiffnessG(usize),
    /// [`Damage::scrape`], s_v.
    Scrape(usize),
    /// μ_v, the intervehicle friction of the options.
    VehicleFriction,
    /// ε given in the options instead of 3.4.
    Restitution,
    /// The recorder's speed (`edr.speed` or `edr.impact_speed`).
    RecorderSpeed(usize),
    /// The recorder's maximum longitudinal delta-V.
    RecorderLongitudinal(usize),
    /// The recorder's maximum lateral delta-V.
    RecorderLateral(usize),
}

impl Target {
    /// Every numeric input of vehicle `i` (0-based) a case file can make
    /// uncertain, the recorder's excepted, in the order of the vehicle's table:
    /// one crush depth a measured point of its damage. Whether `case` has a
    /// value for each is [`Target::get`]'s to say.
    pub fn vehicle_inputs(case: &Case, i: usize) -> Vec<Target> {
        use Target::*;
        let points = case.vehicles[i].damage.as_ref().map_or(0, |d| d.crush().len());
        let mut list = vec![
            Mass(i),
            FrontAxle(i),
            RearAxle(i),
            YawRadius(i),
            ApproachCourse(i),
            ApproachSideslip(i),
            ApproachYawRate(i),
            SeparationCourse(i),
            SeparationSpeed(i),
            SeparationYawRate(i),
            SpinAngle(i),
            SpinDistance(i),
            FinalDistance(i),
            Friction(i),
            Braking(i),
            DamageWidth(i),
        ];
        list.extend((0..points).map(|k| Crush(i, k)));
        list.extend([
            DamageOffset(i),
            Pdof(i),
            StiffnessA(i),
            StiffnessB(i),
            StiffnessG(i),
            Scrape(i),
        ]);
        list
    }

    fn vehicle<'a>(&self, case: &'a Case) -> Option<&'a Vehicle> {
        self.index().map(|i| &case.vehicles[i])
    }

    /// The vehicle the input belongs to, if any.
    pub fn index(&self) -> Option<usize> {
        use Target::*;
        match *self {
            Mass(i)
            | FrontAxle(i)
            | RearAxle(i)
            | YawRadius(i)
            | ApproachCourse(i)
            | ApproachSideslip(i)
            | ApproachYawRate(i)
            | SeparationCourse(i)
            | SeparationSpeed(i)
            | SeparationYawRate(i)
            | SpinAngle(i)
            | SpinDistance(i)
            | FinalDistance(i)
            | Friction(i)
            | Braking(i)
            | DamageWidth(i)
            | Crush(i, _)
            | DamageOffset(i)
            | Pdof(i)
            | StiffnessA(i)
            | StiffnessB(i)
            | StiffnessG(i)
            | Scrape(i)
            | RecorderSpeed(i)
            | RecorderLongitudinal(i)
            | RecorderLateral(i) => Some(i),
            VehicleFriction | Restitution => None,
        }
    }

    /// The input's current value (SI), `None` when the case has no such input.
    pub fn get(&self, case: &Case) -> Option<f64> {
        use Target::*;
        let v = self.vehicle(case);
        fn t(v: Option<&Vehicle>) -> Option<&Trajectory> {
            v.and_then(|v| v.trajectory.as_ref())
        }
        fn d(v: Option<&Vehicle>) -> Option<&Damage> {
            v.and_then(|v| v.damage.as_ref())
        }
        fn r(v: Option<&Vehicle>) -> Option<&crate::edr::Recorder> {
            v.and_then(|v| v.recorder.as_ref())
        }
        match *self {
            Mass(_) => v.map(|v| v.body.mass),
            FrontAxle(_) => v.map(|v| v.body.front_axle),
            RearAxle(_) => v.map(|v| v.body.rear_axle),
            YawRadius(_) => v.map(|v| v.body.yaw_radius),
            ApproachCourse(_) => v.map(|v| v.approach_course),
            ApproachSideslip(_) => v.map(|v| v.approach_sideslip),
            ApproachYawRate(_) => v.map(|v| v.approach_yaw_rate),
            SeparationCourse(_) => v.and_then(|v| v.separation_course),
            SeparationSpeed(_) => v.and_then(|v| v.separation_speed),
            SeparationYawRate(_) => v.and_then(|v| v.separation_yaw_rate),
            SpinAngle(_) => t(v).map(|t| t.spin_angle),
            SpinDistance(_) => t(v).map(|t| t.spin_distance),
            FinalDistance(_) => t(v).map(|t| t.final_distance),
            Friction(_) => t(v).map(|t| t.friction),
            Braking(_) => t(v).map(|t| t.braking),
            DamageWidth(_) => d(v).map(|d| d.width()),
            Crush(_, k) => d(v).and_then(|d| d.crush().get(k).copied()),
            DamageOffset(_) => d(v).map(|d| d.offset),
            Pdof(_) => d(v).and_then(|d| d.pdof),
            StiffnessA(_) => d(v).map(|d| d.stiffness.A),
            StiffnessB(_) => d(v).map(|d| d.stiffness.B),
            StiffnessG(_) => d(v).map(|d| d.stiffness.G),
            Scrape(_) => d(v).map(|d| d.scrape),
            VehicleFriction => Some(case.options.vehicle_friction),
            Restitution => case.options.restitution,
            RecorderSpeed(_) => r(v).and_then(|r| r.speed),
            RecorderLongitudinal(_) => r(v).and_then(|r| r.delta_v_longitudinal),
            RecorderLateral(_) => r(v).and_then(|r| r.delta_v_lateral),
        }
    }

    /// Write the input (SI) into the case, in place; false when the case
    /// has no such input. Never allocates.
    pub fn set(&self, case: &mut Case, value: f64) -> bool {
        use Target::*;
        fn traj(case: &mut Case, i: usize) -> Option<&mut Trajectory> {
            case.vehicles[i].trajectory.as_mut()
        }
        fn dmg(case: &mut Case, i: usize) -> Option<&mut Damage> {
            case.vehicles[i].damage.as_mut()
        }
        let slot: Option<&mut f64> = match *self {
            Mass(i) => Some(&mut case.vehicles[i].body.mass),
            FrontAxle(i) => Some(&mut case.vehicles[i].body.front_axle),
            RearAxle(i) => Some(&mut case.vehicles[i].body.rear_axle),
            YawRadius(i) => Some(&mut case.vehicles[i].body.yaw_radius),
            ApproachCourse(i) => Some(&mut case.vehicles[i].approach_course),
            ApproachSideslip(i) => Some(&mut case.vehicles[i].approach_sideslip),
            ApproachYawRate(i) => Some(&mut case.vehicles[i].approach_yaw_rate),
            SeparationCourse(i) => case.vehicles[i].separation_course.as_mut(),
            SeparationSpeed(i) => case.vehicles[i].separation_speed.as_mut(),
            SeparationYawRate(i) => case.vehicles[i].separation_yaw_rate.as_mut(),
            SpinAngle(i) => traj(case, i).map(|t| &mut t.spin_angle),
            SpinDistance(i) => traj(case, i).map(|t| &mut t.spin_distance),
            FinalDistance(i) => traj(case, i).map(|t| &mut t.final_distance),
            Friction(i) => traj(case, i).map(|t| &mut t.friction),
            Braking(i) => traj(case, i).map(|t| &mut t.braking),
            // The profile keeps its widths and depths in agreement: set
            // through it (its number of points cannot change).
            DamageWidth(i) => return dmg(case, i).is_some_and(|d| d.profile.set_width(value).is_ok()),
            Crush(i, k) => return dmg(case, i).is_some_and(|d| d.profile.set_depth(k, value).is_ok()),
            DamageOffset(i) => dmg(case, i).map(|d| &mut d.offset),
            Pdof(i) => dmg(case, i).and_then(|d| d.pdof.as_mut()),
            StiffnessA(i) => dmg(case, i).map(|d| &mut d.stiffness.A),
            StiffnessB(i) => dmg(case, i).map(|d| &mut d.stiffness.B),
            StiffnessG(i) => dmg(case, i).map(|d| &mut d.stiffness.G),
            Scrape(i) => dmg(case, i).map(|d| &mut d.scrape),
            VehicleFriction => Some(&mut case.options.vehicle_friction),
            Restitution => case.options.restitution.as_mut(),
            RecorderSpeed(i) => case.vehicles[i].recorder.as_mut().and_then(|r| r.speed.as_mut()),
            RecorderLongitudinal(i) => case.vehicles[i]
                .recorder
                .as_mut()
                .and_then(|r| r.delta_v_longitudinal.as_mut()),
            RecorderLateral(i) => case.vehicles[i]
                .recorder
                .as_mut()
                .and_then(|r| r.delta_v_lateral.as_mut()),
        };
        match slot {
            Some(s) => {
                *s = value;
                true
            }
            None => false,
        }
    }
}

/// One uncertain input of a case.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Uncertain {
    /// The field path in the case file, e.g. `vehicle[1].trajectory.friction`.
    pub path: String,
    /// The field of the validated case it applies to.
    pub target: Target,
    /// Its distribution (SI).
    pub distribution: Distribution,
    /// The measured (nominal) value, SI: what the case holds and reconstructs with.
    pub nominal: f64,
    /// For display in case units.
    #[serde(skip)]
    pub dimension: Dimension,
    /// For a length: on the vehicle (in) or on the ground (ft), for display.
    #[serde(skip)]
    pub kind: LengthKind,
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn spreads_of_the_distributions() {
        // Uniform on [0, 1]: 1/√12 = 0.288675. Triangular (0, 1, 2) with mode 1:
        // (0 + 4 + 1 − 0 − 0 − 2)/18 = 1/6 → √(1/6) = 0.408248.
        assert_relative_eq!(
            Distribution::Uniform { min: 0.0, max: 1.0 }.sd(),
            0.288_675,
            max_relative = 1e-5
        );
        assert_relative_eq!(
            Distribution::Triangular {
                min: 0.0,
                mode: 1.0,
                max: 2.0
            }
            .sd(),
            0.408_248,
            max_relative = 1e-5
        );
        let n = Distribution::Normal {
            mean: 0.7,
            sd: 0.05,
            min: 0.0,
            max: f64::INFINITY,
        };
        assert_relative_eq!(n.sd(), 0.05);
        assert_relative_eq!(n.centre(), 0.7);
    }
}
