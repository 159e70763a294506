//! `crash simulate`: each vehicle's run-out simulated from the
//! reconstruction's own separation state (`crash_core::simulate`), its rest
//! pose against the surveyed one, and the separation state that the
//! simulation would need to reach the surveyed rest (docs/simulation.md).

use super::*;
use crash_core::agreement::SimulationQuantity;
use crash_core::scene::Scene;
use crash_core::simulate::case::{simulation_pairs, RunOut};
use crash_core::simulate::{simulate, solve_separation, InverseOptions, Options, Path, State};
use crash_core::units::{Dimension, LengthKind, UnitSystem};
use std::fmt::Write as _;

/// The path is written at every step (error-controlled: at most 0.25 s
/// apart, closer where the vehicle turns or slows).
const CSV_EVERY: usize = 1;

/// What one vehicle's simulation starts from, and its scene.
struct Setup {
    run: RunOut,
    scene: Option<Scene>,
}

/// Why a vehicle cannot be simulated, naming what is missing.
fn setup(case: &Case, rec: &Reconstruction, scenes: &crash_case::Surveyed, i: usize) -> Result<Setup, String> {
    let scene = scenes[i].clone();
    let run = crash_core::simulate::case::setup(case, rec, i, scene.as_ref()).map_err(|e| e.0)?;
    Ok(Setup { run, scene })
}

/// The case's units for the printout and the CSV.
struct Units(UnitSystem);

impl Units {
    fn ground(&self, m: f64) -> f64 {
        self.0.from_si(m, Dimension::Length, LengthKind::Ground)
    }
    fn vehicle(&self, m: f64) -> f64 {
        self.0.from_si(m, Dimension::Length, LengthKind::Vehicle)
    }
    fn speed(&self, s: f64) -> f64 {
        self.0.from_si(s, Dimension::Speed, LengthKind::Ground)
    }
    fn ground_unit(&self) -> &'static str {
        self.0.symbol(Dimension::Length, LengthKind::Ground)
    }
    fn vehicle_unit(&self) -> &'static str {
        self.0.symbol(Dimension::Length, LengthKind::Vehicle)
    }
    fn speed_unit(&self) -> &'static str {
        self.0.symbol(Dimension::Speed, LengthKind::Ground)
    }
    /// "X 24.0 ft, Y -28.1 ft, heading 61.0°; residual 7.23 ft, heading
    /// +23.9°": a surveyed pose and the simulated one's distance and heading
    /// from it.
    fn residual(&self, surveyed: crash_core::scene::Pose, simulated: crash_core::scene::Pose) -> String {
        let g = self.ground_unit();
        format!(
            "X {:.1} {g}, Y {:.1} {g}, heading {:.1}°; residual {:.2} {g}, heading {:+.1}°",
            self.ground(surveyed.at.x),
            self.ground(surveyed.at.y),
            surveyed.heading.to_degrees(),
            self.ground(simulated.at.distance(surveyed.at)),
            (simulated.heading - surveyed.heading).to_degrees()
        )
    }
    /// "U_s 25.0 mph, course ν_s -49.1°, yaw rate ψ̇_s 61.0 deg/s".
    fn state(&self, speed: f64, course: f64, yaw_rate: f64) -> String {
        format!(
            "U_s {:.1} {}, course ν_s {:.1}°, yaw rate ψ̇_s {:.1} deg/s",
            self.speed(speed),
            self.speed_unit(),
            course.to_degrees(),
            yaw_rate.to_degrees()
        )
    }
}

pub(crate) fn simulate_case(path: &str, vehicle: Option<usize>, output: Option<&str>) -> Result<(), Failure> {
    let (case, scenes) = load_with_scenes(path)?;
    let rec = reconstruct(&case);
    let units = Units(case.units);
    let which: Vec<usize> = match vehicle {
        Some(n @ (1 | 2)) => vec![n - 1],
        Some(n) => return Err(Failure::Invalid(format!("--vehicle {n}: the vehicle is 1 or 2"))),
        None => vec![0, 1],
    };
    let mut text = format!("Run-out simulation of {path} (docs/simulation.md)\n");
    let mut csv = String::new();
    let mut missing = Vec::new();
    let mut done = 0;
    for &i in &which {
        let s = match setup(&case, &rec, &scenes, i) {
            Ok(s) => s,
            Err(why) => {
                missing.push(why);
                continue;
            }
        };
        let r = &s.run;
        let initial = State::at_separation(r.start, r.speed, r.course, r.yaw_rate);
        let options = Options {
            record_every: CSV_EVERY,
            ..Options::default()
        };
        let sim = simulate(&r.body, &r.tyres, &r.ground, initial, &options)
            .map_err(|e| Failure::Invalid(format!("vehicle {}: {e}", i + 1)))?;
        describe(&mut text, &case, i, &s, &sim, &units);
        write_csv(&mut csv, i, &sim, &units);
        done += 1;
    }
    for why in &missing {
        let _ = writeln!(text, "\nnot simulated: {why}");
    }
    pair_text(&mut text, &case, &rec, &scenes, &which, &units);
    if done == 0 {
        return Err(Failure::Invalid(format!("{path}: {}", missing.join("; "))));
    }
    if let Some(out) = output {
        let header = format!(
            "vehicle,t (s),x ({g}),y ({g}),heading (deg),speed ({s}),yaw_rate (deg/s)\n",
            g = units.ground_unit(),
            s = units.speed_unit()
        );
        write_file(out, &(header + &csv))?;
        let _ = writeln!(text, "\nwrote the path{} to {out}", if done > 1 { "s" } else { "" });
    }
    print(&text)
}

fn describe(text: &mut String, case: &Case, i: usize, setup: &Setup, sim: &Path, u: &Units) {
    let v = &case.vehicles[i];
    let s = &setup.run;
    let g = u.ground_unit();
    let end = &sim.end;
    let _ = writeln!(text, "\nVehicle {} ({})", i + 1, v.name);
    let from = if setup.scene.is_some() {
        "the scene's separation pose"
    } else {
        "the origin, heading ψ_o = ν_o − β_o (no scene data)"
    };
    let _ = writeln!(
        text,
        "  from {from}: X {:.1} {g}, Y {:.1} {g}, heading {:.1}°",
        u.ground(s.start.at.x),
        u.ground(s.start.at.y),
        s.start.heading.to_degrees()
    );
    let _ = writeln!(
        text,
        "  separation state (the reconstruction's): {}{}",
        u.state(s.speed, s.course, s.yaw_rate),
        if s.yaw_rate_assumed {
            " (none given: 0 assumed)"
        } else {
            ""
        }
    );
    let th = s.tyres.braking[0];
    let _ = writeln!(
        text,
        "  tyres: μ {:.2}, θ {:.2} on every wheel{}, track {:.1} {} (width − 10 in)",
        s.ground.friction,
        th,
        if s.tyres.rolling_resistance > 0.0 {
            format!(
                " (rolling, f_r {:.3}: θ μ below a free wheel's resistance)",
                s.tyres.rolling_resistance
            )
        } else {
            String::new()
        },
        u.vehicle(s.body.track),
        u.vehicle_unit()
    );
    let r = end.rest;
    let _ = writeln!(
        text,
        "  rest{}: X {:.1} {g}, Y {:.1} {g}, heading {:.1}°",
        if end.stopped {
            ""
        } else {
            " (not reached: the time limit)"
        },
        u.ground(r.x),
        u.ground(r.y),
        r.heading.to_degrees()
    );
    let _ = writeln!(
        text,
        "  time {:.2} s, distance travelled {:.1} {g} ({:.1} {g} while rotating), total rotation {:.1}°",
        end.time,
        u.ground(end.distance),
        u.ground(end.rotation_distance),
        end.rotation.to_degrees()
    );
    if let Some(t) = &v.trajectory {
        let _ = writeln!(
            text,
            "  the spin analysis's run-out (1.6): rotation {:.1}°, distance {:.1} {g} (s_s {:.1} + s_f {:.1})",
            t.spin_angle.to_degrees(),
            u.ground(t.spin_distance + t.final_distance),
            u.ground(t.spin_distance),
            u.ground(t.final_distance)
        );
    }
    let Some(scene) = &setup.scene else {
        let _ = writeln!(text, "  no surveyed rest position: no residual");
        return;
    };
    let _ = writeln!(text, "  surveyed rest: {}", u.residual(scene.rest, r.pose()));
    if let Some(surveyed) = scene.end_of_rotation {
        let stop = Options::default().stop_speed;
        let simulated = crash_core::simulate::case::end_of_rotation(sim, s.body.yaw_radius(), stop);
        let _ = writeln!(
            text,
            "  surveyed end of rotation: {}",
            simulated.map_or("the simulated vehicle does not rotate".into(), |p| u
                .residual(surveyed, p))
        );
    }
    let survey = scene.survey;
    let _ = writeln!(
        text,
        "  survey uncertainty (1 sd): {:.2} {g} on each coordinate, {:.1}° on the heading ({})",
        u.ground(survey.position),
        survey.heading.to_degrees(),
        if survey == crash_core::scene::Survey::TYPICAL {
            "the typical figure; [vehicle.scene] survey_uncertainty states the case's"
        } else {
            "the case's survey_uncertainty"
        }
    );
    let guess = Some((s.speed, s.course, s.yaw_rate));
    match solve_separation(
        &s.body,
        &s.tyres,
        &s.ground,
        s.start,
        scene.rest,
        guess,
        &InverseOptions::default(),
    ) {
        Ok(fit) => {
            let _ = writeln!(
                text,
                "  separation state that the simulation needs to reach the surveyed rest: {} (residual {:.3} {g}, {:+.2}°{})",
                u.state(fit.speed, fit.course, fit.yaw_rate),
                u.ground(fit.residual_distance),
                fit.residual_heading.to_degrees(),
                if fit.converged { "" } else { "; not converged" }
            );
        }
        Err(e) => {
            let _ = writeln!(text, "  no separation state fitted to the surveyed rest: {e}");
        }
    }
}

/// The pair "spin analysis vs simulation" of the vehicles shown.
fn pair_text(
    text: &mut String,
    case: &Case,
    rec: &Reconstruction,
    scenes: &crash_case::Surveyed,
    which: &[usize],
    u: &Units,
) {
    let check = simulation_pairs(case, rec, scenes);
    let rows: Vec<_> = check.pairs.iter().filter(|p| which.contains(&p.vehicle)).collect();
    if rows.is_empty() && check.not_judged.is_empty() {
        return;
    }
    let _ = writeln!(
        text,
        "\nSpin analysis (1.6) vs simulation to the surveyed rest (k = {}):",
        case.options.agreement.sigmas
    );
    for p in rows {
        let (value, unit) = match p.quantity {
            SimulationQuantity::SeparationSpeed => (u.speed(1.0), u.speed_unit()),
            SimulationQuantity::SeparationYawRate => (1f64.to_degrees(), "deg/s"),
        };
        let _ = writeln!(
            text,
            "  {} of vehicle {}: spin analysis {:.1}, simulation {:.1} {unit}; difference {:+.1} ± {:.1} (σ): {}",
            p.quantity.name(),
            p.vehicle + 1,
            p.spin * value,
            p.simulation * value,
            p.difference * value,
            p.sigma * value,
            if p.disagrees { "DISAGREE" } else { "agree" }
        );
    }
    for (i, why) in &check.not_judged {
        if which.contains(i) {
            let _ = writeln!(text, "  not judged: {why}");
        }
    }
}

fn write_csv(csv: &mut String, i: usize, sim: &Path, u: &Units) {
    for sample in &sim.samples {
        let st = sample.state;
        let _ = writeln!(
            csv,
            "{},{:.3},{:.4},{:.4},{:.3},{:.4},{:.3}",
            i + 1,
            sample.time,
            u.ground(st.x),
            u.ground(st.y),
            st.heading.to_degrees(),
            u.speed(st.speed()),
            st.yaw_rate.to_degrees()
        );
    }
}
