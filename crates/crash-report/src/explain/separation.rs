//! Section 1 of the paper, the run-out of each vehicle: its speed and yaw
//! rate at separation (1.1–1.9), given in the case or solved from the spin
//! to rest.

use super::{g, n, Ctx, Def, Fill, On, OnFill, Quantity, Step};
use crate::formulas as f;
use crash_core::case::{LeverArm, Mode, Trajectory};
use crash_core::spin::{alphas, lever_arm, Alphas, Runout, RunoutMethod};
use crash_core::units::{Dimension, G};

/// The steps of vehicle i's separation: given values, then its run-out.
pub(super) fn steps(x: &Ctx, i: usize, out: &mut Vec<Step>) {
    let on = On { x, i };
    if on.v().fixed {
        return;
    }
    if x.case.together && i == 1 {
        x.walk(out, TOGETHER, Some(i), &on);
        return;
    }
    x.walk(out, GIVEN, Some(i), &on);
    if let (Some(t), Some(run)) = (&on.v().trajectory, on.sep().runout) {
        x.walk(out, RUNOUT, Some(i), &Run::new(on, t, run));
    }
}

const US: Quantity = Quantity::Vehicle("separation_speed");
const YAW: Quantity = Quantity::Vehicle("separation_yaw_rate");
const GIVEN_NOTE: &str = "given: it overrides the run-out";

const TOGETHER: &[Def<OnFill>] = &[Def {
    formula: f::get("SEPARATION_SPEED_TOGETHER"),
    quantity: US,
    fill: |on| {
        let u = on.sep().speed?;
        Some(Fill::taken(
            on.x.res(u, Dimension::Speed),
            "one combined run-out: vehicle 1's trajectory",
        ))
    },
}];

const GIVEN: &[Def<OnFill>] = &[
    Def {
        formula: f::get("SEPARATION_SPEED_GIVEN"),
        quantity: US,
        fill: |on| {
            Some(Fill::taken(
                on.x.res(on.v().separation_speed?, Dimension::Speed),
                GIVEN_NOTE,
            ))
        },
    },
    Def {
        formula: f::get("SEPARATION_YAW_RATE_GIVEN"),
        quantity: YAW,
        fill: |on| {
            Some(Fill::taken(
                on.x.res(on.v().separation_yaw_rate?, Dimension::YawRate),
                GIVEN_NOTE,
            ))
        },
    },
];

/// What the run-out steps of one vehicle read: its trajectory and run-out,
/// and the values they substitute.
struct Run<'a> {
    on: On<'a>,
    t: &'a Trajectory,
    run: Runout,
    /// The spin solution (1.6), not a slide or CRASH3's skid from one.
    spins: bool,
    al: Alphas,
    /// α1 … α5, as substituted.
    a: [String; 5],
    theta: String,
    mu: String,
    gg: &'static str,
    s_s: String,
    /// U_f as a ground rate (ft/s, m/s).
    uf_rate: String,
}

impl<'a> Run<'a> {
    fn new(on: On<'a>, t: &'a Trajectory, run: Runout) -> Run<'a> {
        let x = on.x;
        let al = alphas(run.rho_star);
        Run {
            on,
            t,
            run,
            spins: run.method != RunoutMethod::Slide && run.rho_star.is_finite(),
            al,
            a: [al.a1, al.a2, al.a3, al.a4, al.a5].map(|a| format!("{a:.4}")),
            theta: g(t.braking),
            mu: g(t.friction),
            gg: x.g_ground(),
            s_s: g(x.ground(t.spin_distance)),
            uf_rate: x.to_ground_rate(&n(x.speed(run.post_spin_speed))),
        }
    }
    fn x(&self) -> &Ctx<'a> {
        self.on.x
    }
    /// The separation speed is solved here, not given.
    fn solves_speed(&self) -> bool {
        self.on.v().separation_speed.is_none()
    }
    /// The yaw rate is solved here, not given.
    fn solves_yaw(&self) -> bool {
        self.on.v().separation_yaw_rate.is_none()
    }
    /// U_s by 1.1 from U_f, the braking term under the root first or last.
    fn slide(&self, braking_first: bool) -> Fill {
        let (x, r) = (self.x(), self);
        let braking = format!("2 × {} × {} × {} × {}", r.theta, r.mu, r.gg, r.s_s);
        let root = if braking_first {
            format!("√({braking} + ({})²)", r.uf_rate)
        } else {
            format!("√(({})² + {braking})", r.uf_rate)
        };
        Fill::new(
            x.ground_rate_to_speed(&root),
            x.res(r.run.separation_speed, Dimension::Speed),
            x.note_speed_ground(),
        )
    }
    /// B of the spin quadratic (s): computed in SI, as it does not depend
    /// on the unit system.
    fn b(&self) -> f64 {
        self.run.post_spin_speed / (self.al.a4 * self.t.friction * G)
    }
    /// C of the spin quadratic (s²), in SI.
    fn c(&self) -> f64 {
        let (v, t, al) = (self.on.v(), self.t, &self.al);
        let lever = lever_arm(self.x().case.options.lever_arm, v.body.front_axle, v.body.rear_axle);
        (v.body.yaw_radius * v.body.yaw_radius * al.a1 * t.spin_angle.abs() * (1.0 - al.a3 * t.braking / al.a4)
            / (al.a2 * lever)
            + al.a5 * t.spin_distance / al.a4)
            / (t.friction * G)
    }
}

/// How a run-out step is filled in.
type RunFill = fn(&Run<'_>) -> Option<Fill>;

const RUNOUT: &[Def<RunFill>] = &[
    Def {
        formula: f::get("POST_SPIN_SPEED"),
        quantity: Quantity::Vehicle("post_spin_speed"),
        fill: |r| {
            r.t.final_drag
                .is_none()
                .then(|| post_spin(r, format!("{} × {}", r.theta, r.mu)))
        },
    },
    Def {
        formula: f::get("POST_SPIN_SPEED_DRAG"),
        quantity: Quantity::Vehicle("post_spin_speed"),
        fill: |r| r.t.final_drag.map(|d| post_spin(r, g(d))),
    },
    // No spin solution: a slide (ψ_s = 0), or CRASH3's skid switch from one.
    Def {
        formula: f::get("SKID_WITHOUT_ROTATION"),
        quantity: US,
        fill: |r| (!r.spins && r.run.method == RunoutMethod::Skid && r.solves_speed()).then(|| r.slide(true)),
    },
    Def {
        formula: f::get("SLIDE"),
        quantity: US,
        fill: |r| (!r.spins && r.run.method == RunoutMethod::Slide && r.solves_speed()).then(|| r.slide(false)),
    },
    Def {
        formula: f::get("NO_ROTATION"),
        quantity: YAW,
        fill: |r| (!r.spins && r.solves_yaw()).then(|| Fill::taken(r.x().res(0.0, Dimension::YawRate), "")),
    },
    // The spin solution.
    Def {
        formula: f::get("ALPHAS"),
        quantity: Quantity::Words("α1 … α5, the SMAC fit at ρ* = {ρ*}"),
        fill: |r| r.spins.then(|| alphas_step(r)),
    },
    Def {
        formula: f::get("SPIN_TIME_TOGETHER"),
        quantity: Quantity::Vehicle("spin_time"),
        fill: |r| {
            (r.spins && r.x().case.together).then(|| {
                Fill::taken(
                    r.x().res(r.run.spin_time, Dimension::Time),
                    "the vehicles did not separate: the spin of both as one body (warning combined_runout gives its yaw radius)",
                )
            })
        },
    },
    Def {
        formula: f::get("SPIN_B"),
        quantity: Quantity::Words("B, of the spin quadratic"),
        fill: |r| {
            (r.spins && !r.x().case.together).then(|| {
                Fill::new(
                    format!("{} / ({} × {} × {})", r.uf_rate, r.a[3], r.mu, r.gg),
                    format!("{} s", n(r.b())),
                    r.x().note_speed_ground(),
                )
            })
        },
    },
    Def {
        formula: f::get("SPIN_C"),
        quantity: Quantity::Words("C, of the spin quadratic"),
        fill: |r| (r.spins && !r.x().case.together).then(|| spin_c(r)),
    },
    Def {
        formula: f::get("SPIN_TIME"),
        quantity: Quantity::Vehicle("spin_time"),
        fill: |r| {
            (r.spins && !r.x().case.together).then(|| {
                let (b, c) = (n(r.b()), n(r.c()));
                Fill::new(
                    format!("√({c} + {b}²) − {b}"),
                    r.x().res(r.run.spin_time, Dimension::Time),
                    "",
                )
            })
        },
    },
    Def {
        formula: f::get("SKID_SWITCH"),
        quantity: US,
        fill: |r| (r.spins && r.run.method == RunoutMethod::Skid && r.solves_speed()).then(|| r.slide(true)),
    },
    Def {
        formula: f::get("SEPARATION_SPEED"),
        quantity: US,
        fill: |r| {
            (r.spins && r.run.method != RunoutMethod::Skid && r.solves_speed()).then(|| {
                let x = r.x();
                let sub = format!("({} × {} / {} − {})", r.a[4], r.s_s, n(r.run.spin_time), r.uf_rate);
                Fill::new(
                    x.ground_rate_to_speed(&sub),
                    x.res(r.run.separation_speed, Dimension::Speed),
                    x.note_speed_ground(),
                )
            })
        },
    },
    Def {
        formula: f::get("SEPARATION_YAW_RATE"),
        quantity: YAW,
        fill: |r| {
            (r.spins && r.solves_yaw()).then(|| {
                let x = r.x();
                Fill::new(
                    format!("{} × {} / {}", r.a[0], x.ga(r.t.spin_angle), n(r.run.spin_time)),
                    x.res(r.run.yaw_rate, Dimension::YawRate),
                    "ψ_s signed, clockwise positive",
                )
            })
        },
    },
];

/// U_f over the final translation (1.1), `drag` the deceleration's factor
/// as substituted (θ × μ, or the drag factor D_f).
fn post_spin(r: &Run, drag: String) -> Fill {
    let x = r.x();
    let root = format!("√(2 × {drag} × {} × {})", r.gg, g(x.ground(r.t.final_distance)));
    Fill::new(
        x.ground_rate_to_speed(&root),
        x.res(r.run.post_spin_speed, Dimension::Speed),
        x.note_speed_ground(),
    )
}

/// The five coefficients at the ρ* used.
fn alphas_step(r: &Run) -> Fill {
    let x = r.x();
    let rs = format!("{:.4}", r.run.rho_star);
    let subs = [
        format!("2.6 − 7.5 × {rs} + 15 × {rs}²"),
        format!("0.9 − 4 × {rs} + 8 × {rs}²"),
        format!("0.23 + 5 × {rs} − 10 × {rs}²"),
        format!("0.67 + 1.6 × {rs} − 5 × {rs}² + 6 × {rs}³"),
        format!("1.2 + 17 × {rs} − 99 × {rs}² + 181 × {rs}³"),
    ];
    let note = match x.rec.mode {
        Mode::Revised => format!(
            "ρ* in thousands of inches, from the closed-loop iteration (1.9), limited to {:.2}",
            x.case.options.rho_cap
        ),
        Mode::Crash3 => "ρ* in thousands of inches; CRASH3 holds the polynomials at ρ* ≤ 0.25".to_string(),
    };
    Fill::new(subs.join(", "), r.a.join(", "), note).with("ρ*", rs)
}

/// C of the spin quadratic, with the lever arm of the tyre forces (1.4).
fn spin_c(r: &Run) -> Fill {
    let (x, v) = (r.x(), r.on.v());
    let [a1, a2, a3, a4, a5] = &r.a;
    let axles = (g(x.len(v.body.front_axle)), g(x.len(v.body.rear_axle)));
    let (lambda_formula, lambda) = match x.case.options.lever_arm {
        LeverArm::Mean => (
            const { f::get("LEVER_ARM_MEAN") },
            format!("0.5 × ({} + {})", axles.0, axles.1),
        ),
        LeverArm::Geometric => (
            const { f::get("LEVER_ARM_GEOMETRIC") },
            format!("√({} × {})", axles.0, axles.1),
        ),
    };
    let kk = x.vehicle_to_ground(&g(x.len(v.body.yaw_radius)));
    let sub = format!(
        "{{{kk}² × {a1} × {} × (1 − {a3} × {} / {a4}) / ({a2} × {}) + {a5} × {} / {a4}}} / ({} × {})",
        x.ga(r.t.spin_angle.abs()),
        r.theta,
        x.vehicle_to_ground(&lambda),
        r.s_s,
        r.mu,
        r.gg
    );
    Fill::new(
        sub,
        format!("{} s²", n(r.c())),
        format!(
            "{}; ψ_s in degrees (radians inside the products)",
            x.note_speed_ground()
        ),
    )
    .with("λ", lambda_formula.text)
}
