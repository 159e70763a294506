//! Random collisions with a known truth.
//!
//! Order of construction (the crush first, the speeds last, so that the
//! truth obeys the program's physics exactly):
//!
//! 1. **Vehicles.** A CRASH3 size class 1–5 each (uniform); wheelbase
//!    uniform in the class's range ([`crate::population::WHEELBASE_IN`]);
//!    mass ±12 % around the class's typical mass; width 1.55 m + 0.07 m per
//!    class ± 0.05 m; mass centre at 38–46 % of the wheelbase behind the
//!    front axle; overhangs 0.75–0.95 m (front), 0.85–1.10 m (rear);
//!    k = (0.95–1.10) √(ab). Sideslip and yaw rate at impact 0.
//! 2. **Courses.** Vehicle 1's heading uniform; vehicle 2's at a signed
//!    angle δ from it, |δ| uniform in 20°–160° (angular impacts) or, for a
//!    share of the cases, in 6°–20° or 160°–174° (near-axial). The faces:
//!    vehicle 1's front against vehicle 2's side (|δ| 40°–140°: the side
//!    that faces vehicle 1), front (|δ| ≥ 130°) or rear (|δ| ≤ 50°),
//!    chosen among those that fit.
//! 3. **Force line.** The direction θ the force on vehicle 1 comes from,
//!    uniform over the directions within [`MAX_FORCE_ANGLE`] (25°) of both
//!    damaged faces' normals — inside Coulomb's limit arctan 0.55 = 28.8°
//!    (2.4), so that the true force is one the program would adopt.
//! 4. **Crush.** Vehicle 1's front profile: 6 points over 50–100 % of its
//!    width, a random tent shape (a peak anywhere, ends at 20–80 % of it),
//!    peak 0.15–0.55 m, its centre anywhere the width leaves room for on
//!    the face (a side damage's within 0.7 m of the side's middle). Each
//!    face's true stiffness is its class line drawn
//!    from [`crate::population::StiffnessPopulation`]. Vehicle 2's profile
//!    (over 100–130 % of vehicle 1's damage width on a side, 50–100 % of its
//!    own width on a front or rear) has its own random shape, scaled so
//!    that its crush force (3.5) equals
//!    vehicle 1's (one force acts on both: the paper's matching-contour rule
//!    after 3.5).
//! 5. **Energy → ΔV.** The true crush energies E_ci by 3.2b–d with the true
//!    stiffness at the true force angles; the true restitution ε = ε'(C**)
//!    (3.4) + N(0, [`GenOptions::restitution_sd`]), in [0, 0.6]; E* by 4.3b
//!    (barrier reading, no scraping); γ_i by 4.5 at the crush centroids;
//!    ΔV_i by 4.6a,b; the impulse P = M1 ΔV1.
//! 6. **Speeds.** The closing speed of the centroids along the force line
//!    ż_o = Δż/(1 + ε) (4.3a); with the speed ratio U_o2/U_o1 uniform in
//!    0.3–1.3, U_o1 = ż_o / (cos(ν_o1 − θ) − ρ cos(ν_o2 − θ)).
//! 7. **Separation.** v_si = v_oi + ΔV_i along the force on i; ψ̇_si by
//!    4.6c (the impulse's moment, as the rigid-body exchange gives it).
//!
//! A draw is rejected and redrawn when it is implausible (an impact speed
//! outside 10–75 mph for vehicle 1 or 5–75 mph for vehicle 2, a ΔV outside
//! 3–50 mph, a separation speed below 3 mph, vehicle 2's mean crush outside
//! 3–60 cm, a profile too steep for 3.2d, or a force line that cannot close
//! the vehicles). With the true inputs the program reproduces every true
//! value exactly (a test).

use crate::population::{face_line, normal, stiffness_of, uniform, unit, StiffnessPopulation, CLASS_MASS_KG};
use crash_core::angle::{pol, wrap};
use crash_core::case::{Body, Face, Stiffness, Vehicle};
use crash_core::crush;
use crash_core::damage;
use crash_core::units::{DEGREE, MPH};
use rand_core::Rng;
use serde::Serialize;
use std::f64::consts::PI;

/// The largest true force angle from either face's normal (rad).
pub const MAX_FORCE_ANGLE: f64 = 25.0 * DEGREE;

/// The largest offset of a side damage's centre from the middle of the side (m).
pub const MAX_SIDE_OFFSET: f64 = 0.7;

/// Points of every crush profile.
pub const CRUSH_POINTS: usize = 6;

/// How the collisions are drawn.
#[derive(Clone, Copy, Debug, PartialEq, Serialize)]
pub struct GenOptions {
    /// Share of near-axial impacts (|δ| 6°–20° or 160°–174°), 0–1.
    pub near_axial_share: f64,
    /// sd of the true restitution about SMAC's line 3.4.
    pub restitution_sd: f64,
    /// The true stiffness population.
    pub population: StiffnessPopulation,
}

impl Default for GenOptions {
    fn default() -> Self {
        GenOptions {
            near_axial_share: 0.0,
            restitution_sd: 0.05,
            population: StiffnessPopulation::default(),
        }
    }
}

/// Which faces meet.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Configuration {
    /// Vehicle 1's front into vehicle 2's side.
    FrontToSide,
    /// Front to front (oblique head-on).
    FrontToFront,
    /// Vehicle 1's front into vehicle 2's rear.
    FrontToRear,
}

/// One vehicle's truth (SI, angles in rad).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct TrueVehicle {
    pub class: u8,
    /// Mass and dimensions.
    #[serde(flatten)]
    pub body: Body,
    /// Heading = course at impact (no sideslip).
    pub approach_course: f64,
    pub impact_speed: f64,
    pub separation_speed: f64,
    pub separation_course: f64,
    pub separation_yaw_rate: f64,
    /// |ΔV| and its direction from the approach course ξ_Δ.
    pub delta_v: f64,
    pub delta_v_direction: f64,
    /// PDOF, body axes, the direction the force comes from.
    pub pdof: f64,
    /// ξ_r = ξ_n − PDOF.
    pub force_angle: f64,
    pub face: Face,
    pub damage_width: f64,
    pub offset: f64,
    pub segment_widths: Vec<f64>,
    /// True crush depths, measured along the vehicle axis (m).
    pub crush: Vec<f64>,
    /// The true stiffness of the face.
    pub stiffness: Stiffness,
    /// The class line's stiffness at the true mass.
    pub class_stiffness: Stiffness,
    pub crush_energy: f64,
    pub lever_arm: f64,
    pub effective_mass_factor: f64,
}

/// One collision's truth.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Truth {
    pub vehicles: [TrueVehicle; 2],
    pub configuration: Configuration,
    /// The angle between the course lines, 0–90° (as the axial limit reads it).
    pub course_line_angle: f64,
    /// Drawn from the near-axial band.
    pub near_axial: bool,
    pub restitution: f64,
    pub equivalent_energy: f64,
    /// Draws rejected before this one was accepted.
    pub rejected: usize,
}

/// A drawn body and its size class.
struct Drawn {
    class: u8,
    body: Body,
}

fn body<R: Rng + ?Sized>(rng: &mut R) -> Drawn {
    let class = 1 + (unit(rng) * 5.0).min(4.999) as u8;
    let (lo, hi) = crate::population::wheelbase_range(class);
    let l = uniform(rng, lo, hi);
    let a = l * uniform(rng, 0.38, 0.46);
    let b = l - a;
    let mass = CLASS_MASS_KG[(class - 1) as usize] * uniform(rng, 0.88, 1.12);
    let width = 1.55 + 0.07 * class as f64 + uniform(rng, -0.05, 0.05);
    let front_overhang = uniform(rng, 0.75, 0.95);
    let length = l + front_overhang + uniform(rng, 0.85, 1.10);
    let k = (a * b).sqrt() * uniform(rng, 0.95, 1.10);
    Drawn {
        class,
        body: Body {
            mass,
            front_axle: a,
            rear_axle: b,
            yaw_radius: k,
            length,
            width,
            front_overhang,
        },
    }
}

/// A tent-shaped profile of `CRUSH_POINTS` points with its peak at 1.
fn shape<R: Rng + ?Sized>(rng: &mut R) -> Vec<f64> {
    let peak = unit(rng);
    let ends = [uniform(rng, 0.2, 0.8), uniform(rng, 0.2, 0.8)];
    (0..CRUSH_POINTS)
        .map(|j| {
            let u = j as f64 / (CRUSH_POINTS - 1) as f64;
            if u <= peak {
                let t = if peak > 0.0 { u / peak } else { 1.0 };
                ends[0] + (1.0 - ends[0]) * t
            } else {
                let t = (u - peak) / (1.0 - peak);
                1.0 + (ends[1] - 1.0) * t
            }
        })
        .collect()
}

/// The face width and offset range of a damage on `face` of a body.
fn face_extent(b: &Body, face: Face) -> f64 {
    match face {
        Face::Front | Face::Rear => b.width,
        Face::Left | Face::Right => b.length - 0.3,
    }
}

/// Draw one collision (redrawing until it is plausible).
pub fn generate<R: Rng + ?Sized>(rng: &mut R, options: &GenOptions) -> Truth {
    let mut rejected = 0;
    loop {
        if let Some(mut t) = attempt(rng, options) {
            t.rejected = rejected;
            return t;
        }
        rejected += 1;
        assert!(rejected < 100_000, "no plausible collision in 100 000 draws");
    }
}

/// The approach courses of one attempt.
struct Courses {
    near_axial: bool,
    /// |δ|, the unsigned angle between the headings.
    magnitude: f64,
    /// δ, vehicle 2's heading from vehicle 1's.
    delta: f64,
    psi: [f64; 2],
}

/// The crush of both vehicles and the true stiffness of the damaged faces.
struct Crush {
    stiffness: [Stiffness; 2],
    class_stiffness: [Stiffness; 2],
    widths: [Vec<f64>; 2],
    profiles: [Vec<f64>; 2],
    offsets: [f64; 2],
}

/// Energies, restitution, E*, lever arms, effective masses, ΔV and the
/// closing speed along the force line.
struct Exchange {
    energy: [f64; 2],
    eps: f64,
    e_star: f64,
    h: [f64; 2],
    gamma: [f64; 2],
    dv: [f64; 2],
    closing: f64,
}

/// Impact speeds, separation (speed, course) and yaw rates.
struct Motion {
    u: [f64; 2],
    sep: [(f64, f64); 2],
    yaw: [f64; 2],
}

fn attempt<R: Rng + ?Sized>(rng: &mut R, options: &GenOptions) -> Option<Truth> {
    let bodies = [body(rng), body(rng)];
    let courses = courses(rng, options);
    let (configuration, face2) = configuration(rng, &courses);
    // Force line: t = θ − ψ1 within MAX_FORCE_ANGLE of vehicle 1's front
    // normal (0) and of the direction opposite vehicle 2's face normal.
    let c = wrap(courses.delta + face2.normal() + PI);
    let (lo, hi) = (
        (c - MAX_FORCE_ANGLE).max(-MAX_FORCE_ANGLE),
        (c + MAX_FORCE_ANGLE).min(MAX_FORCE_ANGLE),
    );
    if lo >= hi {
        return None;
    }
    let t = uniform(rng, lo, hi);
    let [psi1, psi2] = courses.psi;
    let theta = psi1 + t; // the force on 1 comes from θ; the force on 2 acts along θ
    let pdof = [wrap(t), wrap(theta + PI - psi2)];
    let faces = [Face::Front, face2];
    let force_angle = [wrap(faces[0].normal() - pdof[0]), wrap(faces[1].normal() - pdof[1])];
    let crush = crush_of(rng, options, &bodies, faces, force_angle)?;
    let exchange = exchange(rng, options, &bodies, faces, &crush, force_angle, pdof)?;
    let motion = motion(rng, &bodies, &courses, theta, &exchange)?;
    let between = wrap(psi1 - psi2).abs();
    let vehicles = [0, 1].map(|i| {
        let b = &bodies[i];
        TrueVehicle {
            class: b.class,
            body: b.body,
            approach_course: courses.psi[i],
            impact_speed: motion.u[i],
            separation_speed: motion.sep[i].0,
            separation_course: motion.sep[i].1,
            separation_yaw_rate: motion.yaw[i],
            delta_v: exchange.dv[i],
            delta_v_direction: wrap(along(theta)[i] - courses.psi[i]),
            pdof: pdof[i],
            force_angle: force_angle[i],
            face: faces[i],
            damage_width: crush.widths[i].iter().sum(),
            offset: crush.offsets[i],
            segment_widths: crush.widths[i].clone(),
            crush: crush.profiles[i].clone(),
            stiffness: crush.stiffness[i],
            class_stiffness: crush.class_stiffness[i],
            crush_energy: exchange.energy[i],
            lever_arm: exchange.h[i],
            effective_mass_factor: exchange.gamma[i],
        }
    });
    Some(Truth {
        vehicles,
        configuration,
        course_line_angle: between.min(PI - between),
        near_axial: courses.near_axial,
        restitution: exchange.eps,
        equivalent_energy: exchange.e_star,
        rejected: 0,
    })
}

/// The directions the forces act along: on 1 along θ + π, on 2 along θ.
fn along(theta: f64) -> [f64; 2] {
    [theta + PI, theta]
}

/// Vehicle 1's heading uniform, vehicle 2's at a signed angle δ from it.
fn courses<R: Rng + ?Sized>(rng: &mut R, options: &GenOptions) -> Courses {
    let near_axial = unit(rng) < options.near_axial_share;
    let magnitude = if near_axial {
        if unit(rng) < 0.5 {
            uniform(rng, 6.0, 20.0)
        } else {
            uniform(rng, 160.0, 174.0)
        }
    } else {
        uniform(rng, 20.0, 160.0)
    } * DEGREE;
    let delta = if unit(rng) < 0.5 { magnitude } else { -magnitude };
    let psi1 = uniform(rng, -PI, PI);
    let psi2 = wrap(psi1 + delta);
    Courses {
        near_axial,
        magnitude,
        delta,
        psi: [psi1, psi2],
    }
}

/// The configuration and vehicle 2's face, among those that fit the courses.
fn configuration<R: Rng + ?Sized>(rng: &mut R, courses: &Courses) -> (Configuration, Face) {
    let mut faces = Vec::with_capacity(3);
    let deg = courses.magnitude / DEGREE;
    if (40.0..=140.0).contains(&deg) {
        faces.push((
            Configuration::FrontToSide,
            if courses.delta > 0.0 { Face::Right } else { Face::Left },
        ));
    }
    if deg >= 130.0 {
        faces.push((Configuration::FrontToFront, Face::Front));
    }
    if deg <= 50.0 {
        faces.push((Configuration::FrontToRear, Face::Rear));
    }
    faces[(unit(rng) * faces.len() as f64).min(faces.len() as f64 - 1.0) as usize]
}

/// Vehicle 1's profile and the true stiffness of both faces; vehicle 2's
/// profile with its own shape and its mean crush from the same force (3.5),
/// or none when that mean crush is implausible.
fn crush_of<R: Rng + ?Sized>(
    rng: &mut R,
    options: &GenOptions,
    bodies: &[Drawn; 2],
    faces: [Face; 2],
    force_angle: [f64; 2],
) -> Option<Crush> {
    let lines = [
        options.population.draw(face_line(bodies[0].class, faces[0]), rng),
        options.population.draw(face_line(bodies[1].class, faces[1]), rng),
    ];
    let stiffness = [0, 1].map(|i| stiffness_of(lines[i], bodies[i].body.mass, bodies[i].body.width));
    let class_stiffness = [0, 1].map(|i| {
        stiffness_of(
            face_line(bodies[i].class, faces[i]),
            bodies[i].body.mass,
            bodies[i].body.width,
        )
    });
    let width1 = bodies[0].body.width * uniform(rng, 0.5, 1.0);
    let peak1 = uniform(rng, 0.15, 0.55);
    let crush1: Vec<f64> = shape(rng).iter().map(|s| s * peak1).collect();
    let seg1 = vec![width1 / (CRUSH_POINTS - 1) as f64; CRUSH_POINTS - 1];
    let room1 = 0.5 * (bodies[0].body.width - width1);
    let offset1 = uniform(rng, -room1, room1);
    let force = crush::crush_force(stiffness[0], &seg1, &crush1, force_angle[0]);
    // Vehicle 2: its own shape, its mean crush from the same force (3.5).
    let extent2 = face_extent(&bodies[1].body, faces[1]);
    let width2 = match faces[1] {
        Face::Left | Face::Right => (width1 * uniform(rng, 1.0, 1.3)).min(extent2),
        _ => bodies[1].body.width * uniform(rng, 0.5, 1.0),
    };
    let seg2 = vec![width2 / (CRUSH_POINTS - 1) as f64; CRUSH_POINTS - 1];
    let s2 = shape(rng);
    let mean_shape = crush::mean_crush_measured(&seg2, &s2);
    let mean2 = (force / width2 - stiffness[1].A * force_angle[1].cos()) / stiffness[1].B;
    if !(0.03..=0.60).contains(&mean2) {
        return None;
    }
    let crush2: Vec<f64> = s2.iter().map(|s| s * mean2 / mean_shape).collect();
    let room2 = match faces[1] {
        Face::Left | Face::Right => (0.5 * (extent2 - width2)).min(MAX_SIDE_OFFSET),
        _ => 0.5 * (bodies[1].body.width - width2),
    };
    let offset2 = uniform(rng, -room2, room2);
    Some(Crush {
        stiffness,
        class_stiffness,
        widths: [seg1, seg2],
        profiles: [crush1, crush2],
        offsets: [offset1, offset2],
    })
}

/// Energies, restitution, E*, effective masses, ΔV (none when an energy fails).
fn exchange<R: Rng + ?Sized>(
    rng: &mut R,
    options: &GenOptions,
    bodies: &[Drawn; 2],
    faces: [Face; 2],
    c: &Crush,
    force_angle: [f64; 2],
    pdof: [f64; 2],
) -> Option<Exchange> {
    let mut energy = [0.0; 2];
    let mut mean_crush = [0.0; 2];
    for i in 0..2 {
        energy[i] = crush::oblique_crush_energy(c.stiffness[i], &c.widths[i], &c.profiles[i], force_angle[i]).ok()?;
        mean_crush[i] = crush::mean_crush(&c.widths[i], &c.profiles[i], force_angle[i]);
    }
    let eps_line = damage::restitution_from_crush(0.5 * (mean_crush[0] + mean_crush[1]));
    let eps = (eps_line + options.restitution_sd * normal(rng)).clamp(0.0, 0.6);
    let e_star = (energy[0] + energy[1]) * (1.0 + eps) * (1.0 + eps);
    let mut h = [0.0; 2];
    let mut gamma = [0.0; 2];
    for i in 0..2 {
        // A provisional vehicle for the crush centroid (crash-core's own geometry).
        let v = Vehicle::new(String::new(), bodies[i].body, 0.0);
        let centroid = crush::centroid_in_body(&v, faces[i], c.offsets[i], &c.widths[i], &c.profiles[i]);
        h[i] = damage::lever_arm(centroid, pdof[i] - PI);
        gamma[i] = damage::effective_mass_factor(h[i], bodies[i].body.yaw_radius);
    }
    let ratio = bodies[1].body.mass / bodies[0].body.mass;
    let dv1 = damage::delta_v_from_energy(e_star, bodies[0].body.mass, ratio, gamma);
    let dv = [dv1, dv1 / ratio];
    let closing = dv1 * (1.0 / gamma[0] + 1.0 / (ratio * gamma[1])) / (1.0 + eps);
    Some(Exchange {
        energy,
        eps,
        e_star,
        h,
        gamma,
        dv,
        closing,
    })
}

/// Speeds from the closing speed along the force line, and the separation;
/// none when the collision is implausible.
fn motion<R: Rng + ?Sized>(
    rng: &mut R,
    bodies: &[Drawn; 2],
    courses: &Courses,
    theta: f64,
    x: &Exchange,
) -> Option<Motion> {
    let [psi1, psi2] = courses.psi;
    let rho = uniform(rng, 0.3, 1.3);
    let denominator = (psi1 - theta).cos() - rho * (psi2 - theta).cos();
    if denominator < 0.2 {
        return None;
    }
    let u1 = x.closing / denominator;
    let u = [u1, rho * u1];
    // Separation: the force on 1 acts along θ + π, on 2 along θ.
    let along = along(theta);
    let course = courses.psi;
    let dv = x.dv;
    let mut sep = [(0.0, 0.0); 2];
    let mut yaw = [0.0; 2];
    for i in 0..2 {
        let vx = u[i] * course[i].cos() + dv[i] * along[i].cos();
        let vy = u[i] * course[i].sin() + dv[i] * along[i].sin();
        sep[i] = pol(vx, vy);
        yaw[i] = damage::yaw_rate_from_damage(dv[i], x.h[i], bodies[i].body.yaw_radius, 0.0);
    }
    let plausible = (10.0 * MPH..=75.0 * MPH).contains(&u[0])
        && (5.0 * MPH..=75.0 * MPH).contains(&u[1])
        && dv.iter().all(|d| (3.0 * MPH..=50.0 * MPH).contains(d))
        && sep.iter().all(|s| s.0 >= 3.0 * MPH);
    if !plausible {
        return None;
    }
    Some(Motion { u, sep, yaw })
}
