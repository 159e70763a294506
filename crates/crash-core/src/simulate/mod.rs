//! Trajectory simulation: a planar three-degree-of-freedom run-out model of
//! one vehicle from separation to rest, and its inverse (the separation
//! state that brings the vehicle to a surveyed rest position and heading).
//!
//! This is **not** the paper's spin analysis (1.2–1.9): that rests on
//! Marquard's derivation with McHenry's empirical coefficients α1…α5. Here
//! the vehicle's own geometry and wheel states give the tyre forces, and
//! the equations of motion are integrated to rest. The paper lists
//! trajectory simulation among the CRASH parts it did not attempt (CRASH3
//! has one as an option); issue 18 asks for it as an independent check of
//! the spin analysis.
//!
//! # The model
//!
//! - **Rigid body in the ground plane**: position X, Y of the mass centre
//!   in the scene frame (Y 90° clockwise from X), heading ψ (clockwise
//!   from X), and the body-axis velocities u (forward), v (right) and the
//!   yaw rate r = ψ̇ (clockwise positive), SAE J670. Mass M, yaw moment of
//!   inertia I = M k².
//! - **Four tyres** at the axles: front at x = +a, rear at x = −b, each at
//!   y = ±t/2 for the track t ([`Body`]). Static loads
//!   N_front = M g cos γ · b/(a+b)/2, N_rear = M g cos γ · a/(a+b)/2 per
//!   wheel, γ the angle of the grade; no load transfer.
//! - **Tyre forces** ([`tyre_force`]): each tyre's contact point slides at
//!   (u − r y_i, v + r x_i); in the wheel's axes (rotated by the steer angle
//!   δ at the front) that is v_l along the wheel and v_t across it.
//!   A *locked* wheel is Coulomb friction against its sliding velocity,
//!   F = −μ N ŝ. A *rolling* wheel resists along its heading with rolling
//!   resistance f_r N and slides across it with −μ N (saturated over a slip
//!   angle of about [`Options::slip_angle`]). A wheel braked to a fraction θ
//!   carries θ of the locked force and 1 − θ of the rolling one:
//!   F = θ F_locked + (1 − θ) F_rolling. So an endwise vehicle decelerates at
//!   (θ μ + (1 − θ) f_r) g and a broadside one at μ g, the two limits the
//!   paper's θ describes (1.1: θ "the fraction of the available
//!   friction-limited lateral force applied as braking force as the vehicle
//!   slides endwise, or unity for the laterally sliding vehicle").
//! - **Coulomb friction regularised** at the creep speed ε
//!   ([`Options::creep_speed`]): ŝ = s / √(|s|² + ε²), so that the force is
//!   continuous and an explicit integrator can follow the vehicle to rest.
//!   The regularisation lengthens a locked slide from U by
//!   ε² (1 + 2 ln(2U/ε)) / (4 μ g), 4 mm at ε = 0.1 m/s, U = 15 m/s, μ = 0.75.
//! - **Grade**: a uniform slope of the ground, its gradient (dh/dX, dh/dY)
//!   ([`Ground::slope`]); gravity along the slope, −M g sin γ towards the
//!   steepest descent, and the loads times cos γ.
//! - **Equations of motion** (body axes, z down):
//!   u̇ = ΣF_x/M + r v, v̇ = ΣF_y/M − r u, ṙ = Σ(x_i F_yi − y_i F_xi)/I,
//!   Ẋ = u cos ψ − v sin ψ, Ẏ = u sin ψ + v cos ψ, ψ̇ = r; with them the
//!   path length ṡ = √(u² + v²) and the work of the tyre forces
//!   Ẇ = −Σ F_i · (contact velocity)_i, integrated together.
//! - **Integrator**: Dormand–Prince 5(4) (the fifth-order result kept,
//!   first-same-as-last: six evaluations a step) with error control: each
//!   step's error estimate in X, Y and k ψ (m), and in u, v and k r times
//!   T_v (m), is at most [`Options::tolerance`] (3e-7 m); T_v, half the
//!   stopping time at the endwise drag and at least 1 s, weighs a velocity
//!   error by how long it keeps moving the vehicle (minutes for a free
//!   roll). The next step is 0.9 (1/err)^(1/5) times the last (between 0.2
//!   and 5 times), at most [`Options::step`] (0.25 s). The regularised
//!   friction is stiff where a tyre slides slower than about ε; the error
//!   control finds the stable step there by itself. Stopped when the speed
//!   is below [`Options::stop_speed`] and the speed of the wheels about the
//!   mass centre, |r| k, is too (on a grade, also when slower than ε and no
//!   longer accelerating: held by friction, [`HELD_ACCELERATION`]).
//! - **Its error**, against a plain fixed 1 ms RK4 of the same equations
//!   over speeds 1–25 m/s, any sideslip, ±8 rad/s, θ 0–1, μ 0.3–1
//!   (`crates/crash-core/tests/simulate_properties.rs`): the rest position
//!   within 1 cm (or 1e-4 of the distance, for free rolls of hundreds of
//!   metres) and the heading within 0.01°; over a grid of 240 run-outs
//!   measured at most 1.4 mm and 0.0017°. The work of the tyre forces
//!   equals the kinetic energy lost to 1e-5 of the initial energy (the work
//!   is integrated with the motion but not error-controlled).
//!
//! # Limits
//!
//! One μ for the whole run-out (the case's, which already folds in several
//! surfaces and a grade as the spin analysis takes them); static loads; no
//! suspension, no roll; the wheel states constant from separation to rest;
//! tyres saturated at μ N (no peak-to-slide fall). These are the usual
//! simplifications of a run-out simulation (Brach & Brach, *Vehicle
//! Accident Analysis and Reconstruction Methods*, ch. 7; McHenry's SMAC
//! has more: load transfer, a tyre model with a cornering stiffness).
//!
//! References: R. M. Brach, R. M. Brach, *Vehicle Accident Analysis and
//! Reconstruction Methods*, SAE R-397 (2011), ch. 7 (planar vehicle
//! dynamics, Coulomb tyre forces); SAE J670 (axes); Fonda, CRASH Revisited,
//! eq. 1.1 (θ, μ) and 1.2–1.9 (the spin analysis it is compared with,
//! `docs/simulation.md`).

pub mod case;
mod inverse;

pub use inverse::{solve_separation, InverseError, InverseOptions, InverseSolution};

use crate::case::Vehicle;
use crate::scene::{Point, Pose};
use crate::trig;
use crate::units::{G, INCH};

/// The allowance taken off the overall width for the track: 10 in
/// (0.254 m), about the tyre's half width and the body's side overhang on
/// each side. A midsize car 70 in wide has a track near 60 in.
/// \[CHOICE\] the case has no track key; t = width − this allowance.
pub const TRACK_ALLOWANCE: f64 = 10.0 * INCH;

/// On a grade, a vehicle slower than the creep speed whose acceleration
/// (and k times its angular acceleration) is below this is held by friction
/// (m/s²; 0.01 g): at rest.
pub const HELD_ACCELERATION: f64 = 0.01 * G;

/// The rolling resistance of a free wheel when the case gives none: 0.015
/// of its load (the case format's default; DOMAIN: 0.01–0.02).
pub const DEFAULT_ROLLING_RESISTANCE: f64 = 0.015;

/// The mass and geometry the run-out model takes from a vehicle (SI).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Body {
    /// M (kg).
    pub mass: f64,
    /// I = M k², yaw moment of inertia (kg·m²).
    pub yaw_inertia: f64,
    /// a, mass centre to front axle (m).
    pub front_axle: f64,
    /// b, mass centre to rear axle (m).
    pub rear_axle: f64,
    /// t, track: distance between the left and right tyres (m).
    pub track: f64,
}

impl Body {
    /// The body of a case's vehicle: M, I = M k², a, b, and the track
    /// t = width − [`TRACK_ALLOWANCE`] (at least half the width).
    ///
    /// Formula: I = M k²; t = max(w − 0.254 m, w/2).
    /// Units: SI.
    /// Reference: \[CHOICE\] (the case has no track); Fonda, CRASH
    /// Revisited, k of eq. 1.4.
    pub fn from_vehicle(v: &Vehicle) -> Body {
        Body {
            mass: v.body.mass,
            yaw_inertia: v.body.mass * v.body.yaw_radius * v.body.yaw_radius,
            front_axle: v.body.front_axle,
            rear_axle: v.body.rear_axle,
            track: (v.body.width - TRACK_ALLOWANCE).max(0.5 * v.body.width),
        }
    }

    /// k = √(I / M), the yaw radius of gyration (m).
    pub fn yaw_radius(&self) -> f64 {
        (self.yaw_inertia / self.mass).sqrt()
    }
}

/// The state of each wheel and the steer angle, constant over the run-out.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Tyres {
    /// θ of each wheel, 0 (rolling freely) to 1 (locked): left front, right
    /// front, left rear, right rear.
    pub braking: [f64; 4],
    /// f_r, rolling resistance of a rolling wheel as a fraction of its load.
    pub rolling_resistance: f64,
    /// δ, steer angle of both front wheels (rad, clockwise = to the right).
    pub steer: f64,
}

impl Tyres {
    /// Every wheel braked to the case's θ, no rolling resistance, no steer.
    ///
    /// \[CHOICE\] the case's θ is the braking fraction of the whole vehicle
    /// and already counts the rolling resistance of free wheels
    /// (`crate::surface::Braking::fraction`: θ = θ_b + r f_r / μ), so the
    /// simulation puts θ on every wheel and f_r = 0: the endwise
    /// deceleration is then exactly θ μ g, as in 1.1.
    pub fn uniform(theta: f64) -> Tyres {
        Tyres {
            braking: [theta; 4],
            rolling_resistance: 0.0,
            steer: 0.0,
        }
    }

    /// The tyres for a case's θ: [`Tyres::uniform`] when θ μ ≥ f_r, else
    /// every wheel rolling with f_r = [`DEFAULT_ROLLING_RESISTANCE`], so that
    /// the endwise drag factor is max(θ μ, f_r).
    ///
    /// \[CHOICE\] the case's θ counts the rolling resistance already
    /// ([`Tyres::uniform`]); a θ below a free wheel's rolling resistance
    /// (θ = 0 in particular, which the spin analysis allows) would let a
    /// vehicle that stops spinning roll on forever, so the floor is a free
    /// wheel's f_r.
    pub fn from_case(theta: f64, friction: f64) -> Tyres {
        if theta * friction >= DEFAULT_ROLLING_RESISTANCE {
            Tyres::uniform(theta)
        } else {
            Tyres::rolling(DEFAULT_ROLLING_RESISTANCE)
        }
    }

    /// Every wheel locked (θ = 1).
    pub fn locked() -> Tyres {
        Tyres::uniform(1.0)
    }

    /// Every wheel rolling freely (θ = 0) with rolling resistance f_r.
    pub fn rolling(rolling_resistance: f64) -> Tyres {
        Tyres {
            braking: [0.0; 4],
            rolling_resistance,
            steer: 0.0,
        }
    }
}

/// The ground the vehicle runs out on: one friction and one uniform grade.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ground {
    /// μ, tyre–road friction.
    pub friction: f64,
    /// (dh/dX, dh/dY), the gradient of the ground's height in the scene
    /// frame (rise over run; (0, 0) level).
    pub slope: [f64; 2],
}

impl Ground {
    /// Level ground of friction μ.
    pub fn level(friction: f64) -> Ground {
        Ground {
            friction,
            slope: [0.0, 0.0],
        }
    }
}

/// The state of the vehicle: pose in the scene frame, velocities in body axes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct State {
    /// X of the mass centre (m).
    pub x: f64,
    /// Y of the mass centre (m), 90° clockwise from X.
    pub y: f64,
    /// ψ, heading clockwise from X (rad), full turns kept.
    pub heading: f64,
    /// u, forward velocity (m/s, body x).
    pub u: f64,
    /// v, rightward velocity (m/s, body y).
    pub v: f64,
    /// r = ψ̇, yaw rate (rad/s, clockwise positive).
    pub yaw_rate: f64,
}

impl State {
    /// The state at separation from the pose, the speed U_s, the direction
    /// of travel ν_s and the yaw rate ψ̇_s.
    ///
    /// Formula: β = ν − ψ; u = U cos β, v = U sin β.
    /// Units: m, rad, m/s, rad/s.
    /// Reference: EQUATIONS.md, Conventions (ν = ψ + β).
    pub fn at_separation(pose: Pose, speed: f64, course: f64, yaw_rate: f64) -> State {
        let (sin, cos) = trig::sin_cos(course - pose.heading);
        State {
            x: pose.at.x,
            y: pose.at.y,
            heading: pose.heading,
            u: speed * cos,
            v: speed * sin,
            yaw_rate,
        }
    }

    /// The speed of the mass centre, √(u² + v²) (m/s).
    pub fn speed(&self) -> f64 {
        self.u.hypot(self.v)
    }

    /// ν = ψ + atan2(v, u), the direction of travel (rad); the heading
    /// when the vehicle does not move.
    pub fn course(&self) -> f64 {
        self.heading + trig::atan2(self.v, self.u)
    }

    /// The mass centre and heading.
    pub fn pose(&self) -> Pose {
        Pose {
            at: Point::new(self.x, self.y),
            heading: self.heading,
        }
    }
}

/// The numerical settings of the simulation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Options {
    /// h_max, the longest step (s). Default 0.25 s.
    pub step: f64,
    /// The local error allowed in one step (m): each step's error
    /// estimate, in X, Y, k ψ and one second's worth of u, v, k r, is at
    /// most this. Default 3e-7 m: the rest pose is then within 1 cm and
    /// 0.01° of a fixed 1 ms RK4 over the property test's ranges (the
    /// largest of 100 000 random run-outs: 0.0028°, docs/simulation.md);
    /// at 3e-6 one run-out in about 10 000 missed the 0.01°.
    pub tolerance: f64,
    /// ε, the creep speed at which Coulomb friction is regularised (m/s).
    /// Default 0.1 m/s.
    pub creep_speed: f64,
    /// α_s, the slip angle over which a rolling tyre's side force builds up
    /// to μ N (rad): F_t = −μ N v_t / √(v_t² + (α_s v_l)² + ε²).
    /// Default 0.1 rad (5.7°).
    pub slip_angle: f64,
    /// The run-out is over when the speed and |r| k are both below this
    /// (m/s). Default 0.005 m/s.
    pub stop_speed: f64,
    /// Give up after this time (s): on a grade steeper than μ the vehicle
    /// does not stop. Default 600 s (a car rolling freely from 30 m/s takes 200 s).
    pub max_time: f64,
    /// Keep every n-th step in the path (1: all; the rest is always kept).
    pub record_every: usize,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            step: 0.25,
            tolerance: 3e-7,
            creep_speed: 0.1,
            slip_angle: 0.1,
            stop_speed: 0.005,
            max_time: 600.0,
            record_every: 1,
        }
    }
}

/// One point of the simulated path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Sample {
    /// t, time from separation (s).
    pub time: f64,
    /// The state then.
    pub state: State,
}

/// Where and when the run-out ends, without the path.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct End {
    /// The state at rest (or at `max_time`).
    pub rest: State,
    /// t, time from separation to rest (s).
    pub time: f64,
    /// Path length of the mass centre from separation to rest (m).
    pub distance: f64,
    /// Path length to the end of rotation: the last step at which |r| k was
    /// at or above [`Options::stop_speed`] (m); 0 when it never was.
    pub rotation_distance: f64,
    /// ψ_rest − ψ_separation (rad), full turns kept.
    pub rotation: f64,
    /// Work done against the tyre forces and the grade (J): the energy
    /// dissipated, less the potential energy gained.
    pub work: f64,
    /// Kinetic energy at separation, ½ M U² + ½ I r² (J).
    pub initial_energy: f64,
    /// Kinetic energy at the end (J).
    pub final_energy: f64,
    /// False when `max_time` was reached before rest.
    pub stopped: bool,
    /// Integration steps accepted (rejected ones not counted).
    pub steps: u32,
}

/// The simulated run-out: the path and its end.
#[derive(Clone, Debug, PartialEq)]
pub struct Path {
    /// The path, every [`Options::record_every`]-th step from separation,
    /// and the rest state last.
    pub samples: Vec<Sample>,
    /// Rest state, time, distance, rotation, energy.
    pub end: End,
}

/// Why a run-out cannot be simulated.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SimulateError {
    /// A mass, inertia, axle distance or track that is not finite and > 0.
    Body(&'static str),
    /// μ not finite and > 0, or a slope not finite.
    Ground(&'static str),
    /// A braking fraction outside 0–1, a rolling resistance < 0, a steer
    /// angle not finite.
    Tyres(&'static str),
    /// A step, creep speed, slip angle, stop speed or time limit that is
    /// not finite and > 0 (or `record_every` 0).
    Options(&'static str),
    /// A state value that is not finite.
    State,
}

impl std::fmt::Display for SimulateError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            SimulateError::Body(what) => write!(f, "the vehicle's {what} must be finite and > 0"),
            SimulateError::Ground(what) => write!(f, "the ground's {what}"),
            SimulateError::Tyres(what) => write!(f, "the tyres' {what}"),
            SimulateError::Options(what) => write!(f, "the simulation's {what} must be finite and > 0"),
            SimulateError::State => write!(f, "the initial state must be finite"),
        }
    }
}

fn positive(x: f64) -> bool {
    x.is_finite() && x > 0.0
}

fn check(body: &Body, tyres: &Tyres, ground: &Ground, initial: &State, o: &Options) -> Result<(), SimulateError> {
    for (value, what) in [
        (body.mass, "mass"),
        (body.yaw_inertia, "yaw inertia"),
        (body.front_axle, "front axle distance a"),
        (body.rear_axle, "rear axle distance b"),
        (body.track, "track"),
    ] {
        if !positive(value) {
            return Err(SimulateError::Body(what));
        }
    }
    if !positive(ground.friction) {
        return Err(SimulateError::Ground("friction μ must be finite and > 0"));
    }
    if !ground.slope.iter().all(|s| s.is_finite()) {
        return Err(SimulateError::Ground("slope must be finite"));
    }
    if !tyres.braking.iter().all(|t| (0.0..=1.0).contains(t)) {
        return Err(SimulateError::Tyres("braking fractions θ must be 0–1"));
    }
    if !(tyres.rolling_resistance.is_finite() && tyres.rolling_resistance >= 0.0) {
        return Err(SimulateError::Tyres("rolling resistance must be finite and ≥ 0"));
    }
    if !tyres.steer.is_finite() {
        return Err(SimulateError::Tyres("steer angle must be finite"));
    }
    for (value, what) in [
        (o.step, "step"),
        (o.tolerance, "tolerance"),
        (o.creep_speed, "creep speed"),
        (o.slip_angle, "slip angle"),
        (o.stop_speed, "stop speed"),
        (o.max_time, "time limit"),
    ] {
        if !positive(value) {
            return Err(SimulateError::Options(what));
        }
    }
    if o.record_every == 0 {
        return Err(SimulateError::Options("record_every (at least 1)"));
    }
    let s = initial;
    if ![s.x, s.y, s.heading, s.u, s.v, s.yaw_rate]
        .iter()
        .all(|v| v.is_finite())
    {
        return Err(SimulateError::State);
    }
    Ok(())
}

/// The first step tried (s); the error control lengthens it at once.
const FIRST_STEP: f64 = 0.01;

/// The step controller's safety factor: the next step is
/// 0.9 (1/err)^(1/5) times the last, between 0.2 and 5 times it.
const SAFETY: f64 = 0.9;

/// Below this step (s) the integration gives up (`stopped` false): the
/// error control cannot meet the tolerance.
const MIN_STEP: f64 = 1e-9;

/// The force of one tyre on the vehicle, in the wheel's own axes.
///
/// Formula: with the contact point's sliding velocity (v_l along the wheel,
/// v_t across it), ε the creep speed and α_s the slip angle scale:
/// locked F_L = −μ N (v_l, v_t) / √(v_l² + v_t² + ε²);
/// rolling F_R = (−f_r N v_l / √(v_l² + ε²), −μ N v_t / √(v_t² + (α_s v_l)² + ε²));
/// F = θ F_L + (1 − θ) F_R.
/// Units: velocities in m/s, N in newtons, θ, μ, f_r, α_s pure numbers;
/// returns (F_l, F_t) in newtons.
/// Reference: Coulomb friction at the tyre (Brach & Brach, SAE R-397,
/// ch. 7); θ as in Fonda, CRASH Revisited, eq. 1.1 (θ = 1 locked or
/// sliding sideways, f_r for free rolling). \[CHOICE\] the mixture for
/// 0 < θ < 1 and the regularisation (module doc).
#[allow(clippy::too_many_arguments)]
#[inline]
pub fn tyre_force(
    v_l: f64,
    v_t: f64,
    load: f64,
    friction: f64,
    braking: f64,
    rolling_resistance: f64,
    creep_speed: f64,
    slip_angle: f64,
) -> (f64, f64) {
    let e2 = creep_speed * creep_speed;
    let mu_n = friction * load;
    let locked = mu_n / (v_l * v_l + v_t * v_t + e2).sqrt();
    let (mut f_l, mut f_t) = (-braking * locked * v_l, -braking * locked * v_t);
    let free = 1.0 - braking;
    if free > 0.0 {
        let sa = slip_angle * v_l;
        if rolling_resistance > 0.0 {
            f_l -= free * rolling_resistance * load * v_l / (v_l * v_l + e2).sqrt();
        }
        f_t -= free * mu_n * v_t / (v_t * v_t + sa * sa + e2).sqrt();
    }
    (f_l, f_t)
}

/// What stays fixed over a run-out: the tyre positions, loads and states.
struct Model {
    mass: f64,
    inertia: f64,
    /// (x_i, y_i, N_i, θ_i) of each tyre.
    tyres: [(f64, f64, f64, f64); 4],
    steer: (f64, f64),
    /// Whether the front wheels are steered (δ ≠ 0).
    steered: bool,
    friction: f64,
    rolling_resistance: f64,
    creep: f64,
    slip_angle: f64,
    /// Gravity along the slope in the scene frame (N).
    gravity: (f64, f64),
    /// Whether there is a grade.
    graded: bool,
}

impl Model {
    fn new(body: &Body, tyres: &Tyres, ground: &Ground, o: &Options) -> Model {
        let [gx, gy] = ground.slope;
        let h = (1.0 + gx * gx + gy * gy).sqrt();
        let cos = 1.0 / h; // cos γ
        let weight = body.mass * G;
        let l = body.front_axle + body.rear_axle;
        let front = 0.5 * weight * cos * body.rear_axle / l;
        let rear = 0.5 * weight * cos * body.front_axle / l;
        let (a, b, half) = (body.front_axle, body.rear_axle, 0.5 * body.track);
        let th = tyres.braking;
        let (s, c) = trig::sin_cos(tyres.steer);
        Model {
            mass: body.mass,
            inertia: body.yaw_inertia,
            tyres: [
                (a, -half, front, th[0]),
                (a, half, front, th[1]),
                (-b, -half, rear, th[2]),
                (-b, half, rear, th[3]),
            ],
            steer: (s, c),
            steered: tyres.steer != 0.0,
            friction: ground.friction,
            rolling_resistance: tyres.rolling_resistance,
            creep: o.creep_speed,
            slip_angle: o.slip_angle,
            // −M g sin γ along the gradient: −M g ∇h / √(1 + |∇h|²).
            gravity: (-weight * gx / h, -weight * gy / h),
            graded: gx != 0.0 || gy != 0.0,
        }
    }

    /// d/dt of [X, Y, ψ, u, v, r, s, W, cos ψ, sin ψ]: the heading's cosine
    /// and sine are integrated with it (d cos ψ/dt = −r sin ψ, d sin ψ/dt =
    /// r cos ψ) rather than evaluated four times a step.
    #[inline]
    fn derivatives(&self, y: &[f64; 10]) -> [f64; 10] {
        let (u, v, r) = (y[3], y[4], y[5]);
        let (cos, sin) = (y[8], y[9]);
        // Gravity along the slope, into body axes.
        let (gx, gy) = self.gravity;
        let mut fx = gx * cos + gy * sin;
        let mut fy = -gx * sin + gy * cos;
        let mut mz = 0.0;
        let mut power = fx * u + fy * v;
        for (i, &(px, py, load, theta)) in self.tyres.iter().enumerate() {
            let (vx, vy) = (u - r * py, v + r * px);
            let force = |v_l: f64, v_t: f64| {
                tyre_force(
                    v_l,
                    v_t,
                    load,
                    self.friction,
                    theta,
                    self.rolling_resistance,
                    self.creep,
                    self.slip_angle,
                )
            };
            let (tx, ty) = if i < 2 && self.steered {
                // Into the steered wheel's axes and back.
                let (s, c) = self.steer;
                let (f_l, f_t) = force(c * vx + s * vy, -s * vx + c * vy);
                (c * f_l - s * f_t, s * f_l + c * f_t)
            } else {
                force(vx, vy)
            };
            fx += tx;
            fy += ty;
            mz += px * ty - py * tx;
            power += tx * vx + ty * vy;
        }
        [
            u * cos - v * sin,
            u * sin + v * cos,
            r,
            fx / self.mass + r * v,
            fy / self.mass - r * u,
            mz / self.inertia,
            (u * u + v * v).sqrt(),
            -power,
            -r * sin,
            r * cos,
        ]
    }

    /// One Dormand–Prince 5(4) step of length h from y, whose derivative
    /// k1 = f(y) is given: the fifth-order result, its derivative there
    /// (the next step's k1: first same as last) and the local error
    /// estimate, fifth minus fourth order.
    #[inline]
    fn dopri_step(&self, y: &[f64; 10], k1: &[f64; 10], h: f64) -> ([f64; 10], [f64; 10], [f64; 6]) {
        // Butcher tableau: Dormand & Prince, J. Comput. Appl. Math. 6 (1980) 19;
        // Hairer, Nørsett & Wanner, Solving ODEs I, table II.5.2.
        let k2 = self.derivatives(&stage(y, h, [k1], [1.0 / 5.0]));
        let k3 = self.derivatives(&stage(y, h, [k1, &k2], [3.0 / 40.0, 9.0 / 40.0]));
        let k4 = self.derivatives(&stage(y, h, [k1, &k2, &k3], [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0]));
        let k5 = self.derivatives(&stage(
            y,
            h,
            [k1, &k2, &k3, &k4],
            [19372.0 / 6561.0, -25360.0 / 2187.0, 64448.0 / 6561.0, -212.0 / 729.0],
        ));
        let k6 = self.derivatives(&stage(
            y,
            h,
            [k1, &k2, &k3, &k4, &k5],
            [
                9017.0 / 3168.0,
                -355.0 / 33.0,
                46732.0 / 5247.0,
                49.0 / 176.0,
                -5103.0 / 18656.0,
            ],
        ));
        let mut next = stage(
            y,
            h,
            [k1, &k3, &k4, &k5, &k6],
            [
                35.0 / 384.0,
                500.0 / 1113.0,
                125.0 / 192.0,
                -2187.0 / 6784.0,
                11.0 / 84.0,
            ],
        );
        // Back onto the unit circle (the integration drifts off it at its own error).
        let norm = (next[8] * next[8] + next[9] * next[9]).sqrt();
        next[8] /= norm;
        next[9] /= norm;
        let k7 = self.derivatives(&next);
        // Only the six state components are error-controlled.
        let error: [f64; 6] = std::array::from_fn(|i| {
            h * (71.0 / 57600.0 * k1[i] - 71.0 / 16695.0 * k3[i] + 71.0 / 1920.0 * k4[i] - 17253.0 / 339200.0 * k5[i]
                + 22.0 / 525.0 * k6[i]
                - 1.0 / 40.0 * k7[i])
        });
        (next, k7, error)
    }

    fn energy(&self, y: &[f64; 10]) -> f64 {
        0.5 * self.mass * (y[3] * y[3] + y[4] * y[4]) + 0.5 * self.inertia * y[5] * y[5]
    }
}

/// T_v, the time over which an error in the velocity keeps moving the
/// vehicle: half its stopping time at the endwise drag, at least 1 s.
///
/// Formula: T_v = max(1 s, U / (2 D_e g)), D_e = θ̄ μ + (1 − θ̄) f_r (the
/// endwise drag, at least 0.005), U the initial speed (and |r| k).
/// Units: s.
/// Reference: \[CHOICE\] the step's velocity error δu moves the rest by
/// about δu T_v; a free-rolling vehicle's velocity errors persist for
/// minutes, a locked one's for a second.
fn velocity_weight(initial: &State, yaw_radius: f64, tyres: &Tyres, friction: f64) -> f64 {
    let theta = tyres.braking.iter().sum::<f64>() / 4.0;
    let drag = (theta * friction + (1.0 - theta) * tyres.rolling_resistance).max(0.005);
    let speed = initial.speed().max(initial.yaw_rate.abs() * yaw_radius);
    (speed / (2.0 * drag * G)).max(1.0)
}

/// y + h Σ_j a_j k_j, one Runge–Kutta stage (N known at compile time, so
/// the sums unroll).
#[inline(always)]
fn stage<const N: usize>(y: &[f64; 10], h: f64, k: [&[f64; 10]; N], a: [f64; N]) -> [f64; 10] {
    let mut out = [0.0; 10];
    for (i, o) in out.iter_mut().enumerate() {
        let mut sum = 0.0;
        for j in 0..N {
            sum += a[j] * k[j][i];
        }
        *o = y[i] + h * sum;
    }
    out
}

fn to_state(y: &[f64; 10]) -> State {
    State {
        x: y[0],
        y: y[1],
        heading: y[2],
        u: y[3],
        v: y[4],
        yaw_rate: y[5],
    }
}

fn run(
    body: &Body,
    tyres: &Tyres,
    ground: &Ground,
    initial: State,
    o: &Options,
    mut record: Option<&mut Vec<Sample>>,
) -> Result<End, SimulateError> {
    check(body, tyres, ground, &initial, o)?;
    let model = Model::new(body, tyres, ground, o);
    let k = body.yaw_radius();
    let s = initial;
    let (sin0, cos0) = trig::sin_cos(s.heading);
    let mut y = [s.x, s.y, s.heading, s.u, s.v, s.yaw_rate, 0.0, 0.0, cos0, sin0];
    let initial_energy = model.energy(&y);
    // At rest: slower than the stop speed; or, on a grade, held in the
    // creep regime (slower than ε, no longer accelerating: the regularised
    // friction lets a held vehicle creep at ε sin γ / (μ cos γ)).
    let held = |y: &[f64; 10]| {
        let d = model.derivatives(y);
        y[3].hypot(y[4]) < o.creep_speed
            && y[5].abs() * k < o.creep_speed
            && (d[3] - y[5] * y[4]).hypot(d[4] + y[5] * y[3]) < HELD_ACCELERATION
            && d[5].abs() * k < HELD_ACCELERATION
    };
    let at_rest = |y: &[f64; 10]| {
        let (speed, spin) = ((y[3] * y[3] + y[4] * y[4]).sqrt(), y[5].abs() * k);
        (speed < o.stop_speed && spin < o.stop_speed) || (model.graded && held(y))
    };
    let mut steps: u32 = 0;
    let mut since_record = 0;
    let mut time = 0.0;
    let mut rotation_distance = 0.0;
    if let Some(samples) = record.as_deref_mut() {
        samples.push(Sample {
            time: 0.0,
            state: initial,
        });
    }
    // Error weights: positions in m, the heading as k ψ, the velocities as
    // the distance their error makes over half the run-out's time scale
    // (module doc, Integrator).
    let persist = velocity_weight(&initial, k, tyres, ground.friction);
    let scale = [1.0, 1.0, k, persist, persist, k * persist].map(|w| w / o.tolerance);
    let mut k1 = model.derivatives(&y);
    let mut h = o.step.min(FIRST_STEP);
    while !at_rest(&y) && time < o.max_time {
        if y[5].abs() * k >= o.stop_speed {
            rotation_distance = y[6];
        }
        let h_try = h.min(o.step).min(o.max_time - time);
        let (next, k_next, error) = model.dopri_step(&y, &k1, h_try);
        let e = error.iter().zip(&scale).map(|(e, s)| (e * s).abs()).fold(0.0, f64::max);
        if e.is_nan() || e > 1.0 {
            // Rejected (or not finite): shorter, never below the floor.
            h = h_try
                * if e.is_finite() {
                    (SAFETY * e.powf(-0.2)).max(0.2)
                } else {
                    0.2
                };
            if h < MIN_STEP {
                break;
            }
            continue;
        }
        y = next;
        k1 = k_next;
        time += h_try;
        steps += 1;
        h = h_try
            * if e > 0.0 {
                (SAFETY * e.powf(-0.2)).clamp(0.2, 5.0)
            } else {
                5.0
            };
        if let Some(samples) = record.as_deref_mut() {
            since_record += 1;
            if since_record == o.record_every {
                since_record = 0;
                samples.push(Sample {
                    time,
                    state: to_state(&y),
                });
            }
        }
    }
    if let Some(samples) = record {
        if samples.last().is_some_and(|l| l.time < time) {
            samples.push(Sample {
                time,
                state: to_state(&y),
            });
        }
    }
    Ok(End {
        rest: to_state(&y),
        time,
        distance: y[6],
        rotation_distance,
        rotation: y[2] - s.heading,
        work: y[7],
        initial_energy,
        final_energy: model.energy(&y),
        stopped: at_rest(&y),
        steps,
    })
}

/// Simulate a run-out from a separation state to rest, keeping the path.
///
/// Formula: the equations of motion of the module doc (three degrees of
/// freedom, four Coulomb tyres at the axles and half-track, static loads),
/// integrated by Dormand–Prince 5(4) with error control (module doc) until
/// the speed and |r| k are below the stop speed.
/// Units: SI (m, kg, kg·m², s, m/s, rad, rad/s, J); every input checked
/// (a [`SimulateError`] names the first that is not allowed).
/// Reference: Brach & Brach, SAE R-397, ch. 7 (planar dynamics with
/// Coulomb tyre forces); Fonda, CRASH Revisited, eq. 1.1 (μ, θ).
///
/// # Examples
///
/// All wheels locked, no yaw: a straight slide of U²/(2 μ g). By hand, at
/// U = 15 m/s and μ = 0.75: 225 / (2 × 0.75 × 9.80665) = 15.296 m (the
/// regularisation adds about 4 mm).
///
/// ```
/// use crash_core::scene::{Point, Pose};
/// use crash_core::simulate::{simulate, Body, Ground, Options, State, Tyres};
///
/// let body = Body { mass: 1500.0, yaw_inertia: 1500.0 * 1.3 * 1.3, front_axle: 1.1, rear_axle: 1.6, track: 1.5 };
/// let start = Pose { at: Point::new(0.0, 0.0), heading: 0.0 };
/// let state = State::at_separation(start, 15.0, 0.0, 0.0);
/// let path = simulate(&body, &Tyres::locked(), &Ground::level(0.75), state, &Options::default()).unwrap();
/// assert!((path.end.distance - 15.296).abs() < 0.01);
/// assert!(path.end.rest.y.abs() < 1e-9 && path.end.rotation.abs() < 1e-9);
/// ```
pub fn simulate(
    body: &Body,
    tyres: &Tyres,
    ground: &Ground,
    initial: State,
    options: &Options,
) -> Result<Path, SimulateError> {
    let mut samples = Vec::new();
    let end = run(body, tyres, ground, initial, options, Some(&mut samples))?;
    Ok(Path { samples, end })
}

/// [`simulate`] without the path: only its end (no allocation; what the
/// inverse and a Monte Carlo call).
///
/// Formula, units, reference: as [`simulate`].
pub fn simulate_end(
    body: &Body,
    tyres: &Tyres,
    ground: &Ground,
    initial: State,
    options: &Options,
) -> Result<End, SimulateError> {
    run(body, tyres, ground, initial, options, None)
}

#[cfg(test)]
mod tests {
    use super::*;
    use approx::assert_relative_eq;

    #[test]
    fn locked_tyre_opposes_its_sliding_velocity() {
        // θ = 1: F = −μN ŝ; at |s| = 10 m/s ≫ ε the magnitude is μN to 5e-5.
        let (fl, ft) = tyre_force(6.0, 8.0, 1000.0, 0.8, 1.0, 0.015, 0.1, 0.1);
        assert_relative_eq!(fl.hypot(ft), 800.0, max_relative = 1e-4);
        assert_relative_eq!(ft / fl, 8.0 / 6.0, max_relative = 1e-12);
        assert!(fl < 0.0 && ft < 0.0);
    }

    #[test]
    fn rolling_tyre_resists_along_and_slides_across() {
        // θ = 0, endwise: only rolling resistance; broadside: μN.
        let (fl, ft) = tyre_force(10.0, 0.0, 1000.0, 0.8, 0.0, 0.015, 0.1, 0.1);
        assert_relative_eq!(fl, -15.0, max_relative = 1e-4);
        assert_relative_eq!(ft, 0.0);
        let (fl, ft) = tyre_force(0.0, 10.0, 1000.0, 0.8, 0.0, 0.015, 0.1, 0.1);
        assert_relative_eq!(fl, 0.0);
        assert_relative_eq!(ft, -800.0, max_relative = 1e-4);
        // Half braked, endwise: (θ μ + (1 − θ) f_r) N.
        let (fl, _) = tyre_force(10.0, 0.0, 1000.0, 0.8, 0.5, 0.015, 0.1, 0.1);
        assert_relative_eq!(fl, -(0.5 * 800.0 + 0.5 * 15.0), max_relative = 1e-4);
    }
}
