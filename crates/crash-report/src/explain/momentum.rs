//! Section 2 of the paper, the momentum solution from the separation
//! velocities (2.1–2.7): the impact speeds, the closing velocity, each speed change and its force,
//! and the rebound at the crush centroids.

use super::{g, n, p, Ctx, Def, Fill, Quantity, Step};
use crate::formulas as f;
use crate::text::show;
use crash_core::case::{Damage, Vehicle};
use crash_core::momentum::coulomb_limit;
use crash_core::reconstruct::{DamageVehicle, SiteVehicle};
use crash_core::units::Dimension;

/// The steps of the momentum solution, when both vehicles have their
/// separation velocities and impact speeds.
pub(super) fn steps(x: &Ctx, out: &mut Vec<Step>) {
    let Some(s) = Site::new(x) else { return };
    x.walk(out, RATIO, None, &s);
    let [v1, v2] = &x.case.vehicles;
    if v1.stopped || v2.stopped {
        // The moving vehicle first.
        let moving = moving(x);
        for i in [moving, 1 - moving] {
            x.walk(out, ONE_STOPPED, Some(i), &Of { s: &s, i });
        }
    } else {
        for i in 0..2 {
            x.walk(out, IMPACT, Some(i), &Of { s: &s, i });
        }
    }
    let rec = x.rec;
    if let (Some(speed), Some(direction)) = (rec.site.closing_speed, rec.site.closing_direction) {
        let c = Closing {
            x,
            u_o: s.u_o.clone(),
            n_o: s.n_o.clone(),
            speed,
            direction,
        };
        x.walk(out, CLOSING, None, &c);
    }
    for group in PER_VEHICLE {
        for i in 0..2 {
            x.walk(out, group, Some(i), &Of { s: &s, i });
        }
    }
    x.walk(out, CENTROIDS, None, &s);
}

/// What the momentum steps read: the separation and approach velocities
/// as substituted.
struct Site<'a> {
    x: &'a Ctx<'a>,
    /// R = M2 / M1, and as substituted.
    ratio: f64,
    rr: String,
    u_s: [String; 2],
    n_s: [String; 2],
    n_o: [String; 2],
    /// The impact speeds found, as substituted (negatives in parentheses).
    u_o: [String; 2],
    uo: [f64; 2],
}

impl<'a> Site<'a> {
    fn new(x: &'a Ctx<'a>) -> Option<Site<'a>> {
        let [v1, v2] = &x.case.vehicles;
        if v1.fixed || v2.fixed {
            return None;
        }
        let us = [x.rec.separation[0].speed?, x.rec.separation[1].speed?];
        let ns = [x.rec.separation[0].course?, x.rec.separation[1].course?];
        let uo = [
            x.rec.site.vehicles[0].impact_speed?,
            x.rec.site.vehicles[1].impact_speed?,
        ];
        let ratio = v2.body.mass / v1.body.mass;
        Some(Site {
            x,
            ratio,
            rr: n(ratio),
            u_s: us.map(|u| n(x.speed(u))),
            n_s: ns.map(|a| x.ga(a)),
            n_o: [x.ga(v1.approach_course), x.ga(v2.approach_course)],
            u_o: uo.map(|u| p(n(x.speed(u)))),
            uo,
        })
    }
    /// ξ_Δ of vehicle i, where its speed change and PDOF are known.
    fn xi(&self, i: usize) -> Option<f64> {
        self.x.rec.site.vehicles[i].delta_v?;
        self.x.rec.site.vehicles[i].pdof?;
        self.x.rec.site.vehicles[i].delta_v_direction
    }
}

/// One vehicle of the momentum solution.
struct Of<'a> {
    s: &'a Site<'a>,
    i: usize,
}

impl<'a> Of<'a> {
    fn x(&self) -> &'a Ctx<'a> {
        self.s.x
    }
    fn v(&self) -> &'a Vehicle {
        &self.s.x.case.vehicles[self.i]
    }
    fn site(&self) -> &'a SiteVehicle {
        &self.s.x.rec.site.vehicles[self.i]
    }
    fn dmg(&self) -> &'a DamageVehicle {
        &self.s.x.rec.damage.vehicles[self.i]
    }
    fn damage(&self) -> Option<&'a Damage> {
        self.v().damage.as_ref()
    }
    /// The components of the speed change along and across the approach
    /// course, as substituted: (x, y).
    fn components(&self) -> (String, String) {
        let s = self.s;
        let (u_s, n_s, n_o, u_o) = (&s.u_s[self.i], &s.n_s[self.i], &s.n_o[self.i], &s.u_o[self.i]);
        (
            format!("{u_s} cos({n_s} − {n_o}) − {u_o}"),
            format!("{u_s} sin({n_s} − {n_o})"),
        )
    }
}

type SiteFill = fn(&Site<'_>) -> Option<Fill>;
type OfFill = fn(&Of<'_>) -> Option<Fill>;

const RATIO: &[Def<SiteFill>] = &[Def {
    formula: f::get("MASS_RATIO"),
    quantity: Quantity::Words("R, mass ratio"),
    fill: |s| {
        let [v1, v2] = &s.x.case.vehicles;
        let sub = format!("{} / {}", g(s.x.mass(v2.body.mass)), g(s.x.mass(v1.body.mass)));
        Some(Fill::new(sub, n(s.ratio), ""))
    },
}];

const IMPACT_SPEED: Quantity = Quantity::Vehicle("impact_speed");

/// The vehicle that moved when the other was stopped (vehicle 2 when
/// vehicle 1 is marked stopped).
fn moving(x: &Ctx) -> usize {
    if x.case.vehicles[0].stopped {
        1
    } else {
        0
    }
}

/// 2.1 with one vehicle stopped: the moving one's, then the stopped one's.
const ONE_STOPPED: &[Def<OfFill>] = &[
    Def {
        formula: f::get("IMPACT_SPEED_OTHER_STOPPED"),
        quantity: IMPACT_SPEED,
        fill: |o| (o.i == moving(o.x())).then(|| impact_speed_other_stopped(o)),
    },
    Def {
        formula: f::get("STOPPED"),
        quantity: IMPACT_SPEED,
        fill: |o| (o.i != moving(o.x())).then(|| Fill::taken(o.x().res(0.0, Dimension::Speed), "")),
    },
];

/// 2.1 along vehicle a's course, vehicle b stopped.
fn impact_speed_other_stopped(o: &Of) -> Fill {
    let (s, a, b) = (o.s, o.i, 1 - o.i);
    // Vehicle b's momentum in vehicle a's mass: R for a = 1, 1/R for a = 2.
    let (factor, symbol) = if a == 0 {
        (s.rr.clone(), "R")
    } else {
        (format!("(1 / {})", s.rr), "(1/R)")
    };
    let sub = format!(
        "{} cos({} − {}) + {factor} × {} cos({} − {})",
        s.u_s[a], s.n_s[a], s.n_o[a], s.u_s[b], s.n_s[b], s.n_o[a]
    );
    Fill::new(
        sub,
        o.x().res(s.uo[a], Dimension::Speed),
        "conservation of linear momentum, as 2.1",
    )
    .with("R", symbol)
    .with("other", (b + 1).to_string())
}

/// 2.1a for vehicle 1, 2.1b for vehicle 2.
const IMPACT: &[Def<OfFill>] = &[
    Def {
        formula: f::get("IMPACT_SPEED_1"),
        quantity: IMPACT_SPEED,
        fill: |o| (o.i == 0).then(|| impact_speed(o)),
    },
    Def {
        formula: f::get("IMPACT_SPEED_2"),
        quantity: IMPACT_SPEED,
        fill: |o| (o.i == 1).then(|| impact_speed(o)),
    },
];

/// 2.1a,b: the momentum across the other's course, over the sine between
/// the courses (× R for vehicle 2).
fn impact_speed(o: &Of) -> Fill {
    let (s, i, other) = (o.s, o.i, 1 - o.i);
    let n_o = &s.n_o[other];
    let sine = format!("sin({} − {n_o})", s.n_o[i]);
    let sub = format!(
        "[{} sin({} − {n_o}) + {} × {} sin({} − {n_o})] / {}",
        s.u_s[0],
        s.n_s[0],
        s.rr,
        s.u_s[1],
        s.n_s[1],
        if i == 0 { sine } else { format!("({} × {sine})", s.rr) }
    );
    Fill::new(sub, o.x().res(s.uo[i], Dimension::Speed), "")
}

/// The closing velocity (2.2) from two approach speeds.
pub(super) struct Closing<'a> {
    pub x: &'a Ctx<'a>,
    /// The approach speeds, as substituted.
    pub u_o: [String; 2],
    pub n_o: [String; 2],
    pub speed: f64,
    pub direction: f64,
}

impl Closing<'_> {
    /// (x, y) of the closing velocity from ν_o1, as substituted.
    fn components(&self) -> (String, String) {
        let ([u_o1, u_o2], [n_o1, n_o2]) = (&self.u_o, &self.n_o);
        (
            format!("{u_o2} cos({n_o1} − {n_o2}) − {u_o1}"),
            format!("{u_o2} sin({n_o2} − {n_o1})"),
        )
    }
    fn speed(&self, note: &'static str) -> Option<Fill> {
        let (x, y) = self.components();
        Some(Fill::new(
            format!("√[({x})² + ({y})²]"),
            self.x.res(self.speed, Dimension::Speed),
            note,
        ))
    }
    fn direction(&self) -> Option<Fill> {
        let (x, y) = self.components();
        Some(Fill::new(
            format!("atan2({y}, {x})"),
            self.x.res(self.direction, Dimension::Angle),
            "vehicle 2 as seen from vehicle 1, from vehicle 1's course",
        ))
    }
}

pub(super) type ClosingFill = fn(&Closing<'_>) -> Option<Fill>;

const CLOSING_DIRECTION: Quantity = Quantity::Words("ξ_Δo, closing direction from ν_o1");

/// 2.2 from the momentum solution's impact speeds.
const CLOSING: &[Def<ClosingFill>] = &[
    Def {
        formula: f::get("CLOSING_SPEED"),
        quantity: Quantity::Case(None, "closing_speed"),
        fill: |c| c.speed("Pol[x, y], the magnitude"),
    },
    Def {
        formula: f::get("CLOSING_DIRECTION"),
        quantity: CLOSING_DIRECTION,
        fill: |c| c.direction(),
    },
];

/// 2.2 from the damage branch's impact speeds (5.1).
pub(super) const CLOSING_DAMAGE: &[Def<ClosingFill>] = &[
    Def {
        formula: f::get("CLOSING_SPEED_DAMAGE"),
        quantity: Quantity::Words("closing speed from the damage branch's impact speeds"),
        fill: |c| c.speed("2.2 with the impact speeds of 5.1"),
    },
    Def {
        formula: f::get("CLOSING_DIRECTION_DAMAGE"),
        quantity: CLOSING_DIRECTION,
        fill: |c| c.direction(),
    },
];

/// The steps about each vehicle, in groups, each for both vehicles before
/// the next: 2.3, 2.4, 4.5a with the momentum force, 2.5.
const PER_VEHICLE: &[&[Def<OfFill>]] = &[
    SPEED_CHANGE,
    &[Def {
        formula: f::get("FORCE_ANGLE_FROM_NORMAL"),
        quantity: Quantity::Vehicle("force_angle_from_normal"),
        fill: force_angle,
    }],
    &[Def {
        formula: f::get("LEVER_ARM_SITE"),
        quantity: Quantity::Vehicle("lever_arm_site"),
        fill: lever_arm,
    }],
    &[Def {
        formula: f::get("PEAK_FORCE"),
        quantity: Quantity::Vehicle("peak_force"),
        fill: peak_force,
    }],
];

/// 2.3: the speed change, its direction and the PDOF.
const SPEED_CHANGE: &[Def<OfFill>] =
    &[
        Def {
            formula: f::get("DELTA_V"),
            quantity: Quantity::Vehicle("delta_v"),
            fill: |o| {
                let dv = o.site().delta_v?;
                o.s.xi(o.i)?;
                let (x, y) = o.components();
                Some(Fill::new(
                    format!("√[({x})² + ({y})²]"),
                    o.x().res(dv, Dimension::Speed),
                    "Pol[x, y], the magnitude",
                ))
            },
        },
        Def {
            formula: f::get("DELTA_V_DIRECTION"),
            quantity: Quantity::Vehicle("delta_v_direction"),
            fill: |o| {
                let xi = o.s.xi(o.i)?;
                let (x, y) = o.components();
                Some(Fill::new(
                    format!("atan2({y}, {x})"),
                    o.x().res(xi, Dimension::Angle),
                    "Pol[x, y], the angle from the own approach course",
                ))
            },
        },
        Def {
            formula: f::get("PDOF"),
            quantity: Quantity::Words("PDOF from momentum"),
            fill: |o| {
                let (xi, pdof, x) = (o.s.xi(o.i)?, o.site().pdof?, o.x());
                Some(Fill::new(
                format!("{} + {} + 180°", x.ga(o.v().approach_sideslip), x.ca(xi)),
                format!("{} ({})", x.res(pdof, Dimension::Angle), crate::quantities::clock_words(pdof)),
                "body axes, the direction the force comes from: 0° dead ahead, 90° from the right; clock = PDOF/30°",
            ))
            },
        },
    ];

/// 2.4: the force's angle from the damaged surface's normal.
fn force_angle(o: &Of) -> Option<Fill> {
    let (xr, pdof, d, x) = (o.site().force_angle_from_normal?, o.site().pdof?, o.damage()?, o.x());
    let mu_v = x.case.options.vehicle_friction;
    Some(Fill::new(
        format!("{} − {}", x.normal_text(d), x.ca(pdof)),
        x.res(xr, Dimension::Angle),
        format!(
            "ξ_n the outward normal of the damaged surface ({}); Coulomb: |ξ_r| ≤ arctan μ_v = arctan {} = {:.1}°",
            d.face.name(),
            g(mu_v),
            coulomb_limit(mu_v).to_degrees()
        ),
    ))
}

/// 4.5a with the momentum force direction.
fn lever_arm(o: &Of) -> Option<Fill> {
    let (h, xi, c, x) = (o.site().lever_arm?, o.s.xi(o.i)?, o.dmg().crush_centroid?, o.x());
    let phi = format!("({} + {})", x.ga(o.v().approach_sideslip), x.ca(xi));
    let note = "(x, y) the crush centroid in body axes (x forward, y right); the momentum force direction";
    Some(x.lever_arm(c, &phi, h, note))
}

/// 2.5: the peak force.
fn peak_force(o: &Of) -> Option<Fill> {
    let (force, dv, d, x) = (o.site().peak_force?, o.site().delta_v?, o.damage()?, o.x());
    let b = |s| n(x.b_value(s));
    let bl = match &d.corner {
        None => format!("{} × {}", b(d.stiffness), g(x.len(d.width()))),
        Some(c) => format!(
            "({} × {} + {} × {})",
            b(d.stiffness),
            g(x.len(d.width())),
            b(c.stiffness),
            g(x.len(c.width()))
        ),
    };
    let (dv, m) = (n(x.speed(dv)), g(x.mass(o.v().body.mass)));
    let sub = if x.us {
        format!("17.6 × {dv} × √({bl} × {m} / 386.09)")
    } else {
        format!("{dv} / 3.6 × √({bl} × {m})")
    };
    let corner = if d.corner.is_some() {
        "; a corner damage sums B L over its two parts"
    } else {
        ""
    };
    let note = format!(
        "{}; B in {}, L in {}{corner}",
        x.note_speed_vehicle(),
        x.unit(Dimension::ForcePerArea),
        x.unit(Dimension::Length)
    );
    Some(Fill::new(sub, x.res(force, Dimension::Force), note))
}

/// 2.6 and 2.7: the separation speed at the crush centroids and the
/// restitution from the trajectories.
const CENTROIDS: &[Def<SiteFill>] = &[
    Def {
        formula: f::get("CENTROID_SEPARATION_TOGETHER"),
        quantity: Quantity::Case(Some("separation_speed_at_centroid"), "site"),
        fill: |s| {
            let sep = s.x.rec.site.separation_speed_at_centroid?;
            s.x.case
                .together
                .then(|| Fill::taken(s.x.res(sep, Dimension::Speed), ""))
        },
    },
    Def {
        formula: f::get("CENTROID_SEPARATION"),
        quantity: Quantity::Case(Some("separation_speed_at_centroid"), "site"),
        fill: |s| {
            let (x, sep, arms) = (s.x, s.x.rec.site.separation_speed_at_centroid?, arms(s)?);
            let [t1, t2] = [0, 1].map(|i| {
                let (h, xi) = arms[i];
                let yaw = x.rec.separation[i].yaw_rate.unwrap_or(0.0);
                let course = format!("{} + {}", s.n_o[i], x.ca(xi));
                format!("[{} cos({} − ({course})) − {}]", s.u_s[i], s.n_s[i], turning(x, h, yaw))
            });
            Some(Fill::new(
                format!("{t1} + {t2}"),
                x.res(sep, Dimension::Speed),
                format!(
                    "h in {}, ψ̇ in rad/s; positive when the contact points separate",
                    x.unit(Dimension::Length)
                ),
            ))
        },
    },
    Def {
        formula: f::get("RESTITUTION_SITE"),
        quantity: Quantity::Case(Some("restitution"), "site"),
        fill: |s| {
            let (x, sep, arms) = (s.x, s.x.rec.site.separation_speed_at_centroid?, arms(s)?);
            let e = x.rec.site.restitution?;
            let [t1, t2] = [0, 1].map(|i| {
                let (h, xi) = arms[i];
                let yaw = x.case.vehicles[i].approach_yaw_rate;
                format!("[{} cos({}) − {}]", s.u_o[i], x.ca(xi), turning(x, h, yaw))
            });
            Some(Fill::new(
                format!("−{} / ({t1} + {t2})", p(n(x.speed(sep)))),
                show(Some(e), 3, ""),
                "",
            ))
        },
    },
];

/// Each vehicle's lever arm h and ξ_Δ, for 2.6 and 2.7: where the vehicles
/// separated and both are known.
fn arms(s: &Site) -> Option<[(f64, f64); 2]> {
    if s.x.case.together {
        return None;
    }
    Some([
        (s.x.rec.site.vehicles[0].lever_arm?, s.xi(0)?),
        (s.x.rec.site.vehicles[1].lever_arm?, s.xi(1)?),
    ])
}

/// h ψ̇, the speed of the contact point from the yaw, in the case's speed unit.
fn turning(x: &Ctx, h: f64, yaw: f64) -> String {
    x.vehicle_rate_to_speed(&format!("{} × {}", p(n(x.len(h))), x.cy(yaw)))
}
