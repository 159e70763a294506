//! 3.4–5.1, the damage branch over both vehicles: the restitution from the
//! crush, the scraping and rebound factors and the equivalent energy (4.3b),
//! the speed changes and yaw rates (4.6), the centroids' approach and
//! separation (4.3a, 4.6d) and the approach speeds (5.1).

use super::momentum::{Closing, CLOSING_DAMAGE};
use super::{crush, g, n, p, Ctx, Def, Fill, Quantity, Step};
use crate::formulas as f;
use crate::text::show;
use crash_core::case::{Mode, ReboundFactor};
use crash_core::damage::RESTITUTION_ZERO_CRUSH;
use crash_core::units::Dimension;

/// The damage steps: each moving vehicle's crush, then what both give.
pub(super) fn steps(x: &Ctx, out: &mut Vec<Step>) {
    let fixed = x.case.vehicles.iter().position(|v| v.fixed);
    let movers: Vec<usize> = (0..2).filter(|&i| Some(i) != fixed).collect();
    if movers.iter().any(|&i| x.rec.damage.vehicles[i].pdof.is_none()) {
        return;
    }
    let energies = movers.iter().filter_map(|&i| crush::steps(x, i, out)).collect();
    if movers.iter().any(|&i| x.rec.damage.vehicles[i].crush_energy.is_none()) {
        return;
    }
    let Some(eps) = x.rec.damage.restitution else { return };
    let b = Both::new(x, movers, fixed, energies, eps);
    x.walk(out, ENERGY, None, &b);
    if b.e_star().is_none() {
        return;
    }
    for table in [SPEED_CHANGE, YAW_RATE] {
        for &i in &b.movers {
            x.walk(out, table, Some(i), &Of { b: &b, i });
        }
    }
    x.walk(out, CENTROIDS, None, &b);
    for &i in &b.movers {
        x.walk(out, APPROACH, Some(i), &Of { b: &b, i });
    }
    if let (None, Some(u1), Some(u2), Some(speed), Some(direction)) = (
        fixed,
        b.approach(0),
        b.approach(1),
        x.rec.damage.closing_speed,
        x.rec.damage.closing_direction,
    ) {
        let [v1, v2] = &x.case.vehicles;
        let c = Closing {
            x,
            u_o: [u1, u2],
            n_o: [x.ga(v1.approach_course), x.ga(v2.approach_course)],
            speed,
            direction,
        };
        x.walk(out, CLOSING_DAMAGE, None, &c);
    }
}

/// What the steps over both vehicles read.
struct Both<'a> {
    x: &'a Ctx<'a>,
    /// The vehicles that move (not a fixed object), and the fixed one.
    movers: Vec<usize>,
    fixed: Option<usize>,
    /// Each vehicle's crush energy and oblique factor, as E* sums them.
    energies: Vec<(f64, f64)>,
    eps: f64,
    /// ε as substituted.
    e: String,
    /// C* of each vehicle that has one, and as substituted.
    means: Vec<f64>,
    mean_text: Vec<String>,
    /// R as substituted.
    rr: String,
}

impl<'a> Both<'a> {
    fn new(x: &'a Ctx<'a>, movers: Vec<usize>, fixed: Option<usize>, energies: Vec<(f64, f64)>, eps: f64) -> Self {
        let means: Vec<f64> = movers
            .iter()
            .filter_map(|&i| x.rec.damage.vehicles[i].mean_crush)
            .collect();
        let [v1, v2] = &x.case.vehicles;
        Both {
            x,
            movers,
            fixed,
            energies,
            eps,
            e: p(n(eps)),
            mean_text: means.iter().map(|m| n(x.len(*m))).collect(),
            means,
            rr: n(v2.body.mass / v1.body.mass),
        }
    }
    fn crash3(&self) -> bool {
        self.x.rec.mode == Mode::Crash3
    }
    /// E*, where the scraping and rebound factors before it were found.
    fn e_star(&self) -> Option<f64> {
        self.x.rec.damage.scraping_factor?;
        self.x.rec.damage.rebound_factor?;
        self.x.rec.damage.equivalent_energy
    }
    /// γ of vehicle i, as substituted.
    fn gamma(&self, i: usize) -> String {
        n(self.x.rec.damage.vehicles[i].effective_mass_factor.unwrap_or(1.0))
    }
    /// 1/γ1 + 1/(R γ2), or 1/γ against a fixed object, as substituted.
    fn inverse_sum(&self) -> String {
        match self.fixed {
            Some(j) => format!("(1 / {})", self.gamma(1 - j)),
            None => format!("(1 / {} + 1 / ({} × {}))", self.gamma(0), self.rr, self.gamma(1)),
        }
    }
    /// The speed change that 4.6a gives first, as substituted.
    fn lead_delta_v(&self) -> Option<String> {
        let lead = self.fixed.map_or(0, |j| 1 - j);
        Some(n(self.x.speed(self.x.rec.damage.vehicles[lead].delta_v?)))
    }
    /// Vehicle i's approach speed from damage (5.1) as substituted, where
    /// its steps were written.
    fn approach(&self, i: usize) -> Option<String> {
        if !self.movers.contains(&i) {
            return None;
        }
        self.x.rec.damage.vehicles[i].crosswise_residual?;
        self.x.rec.separation[i].speed?;
        self.x.rec.separation[i].course?;
        self.x.rec.damage.vehicles[i].delta_v?;
        self.x.rec.damage.vehicles[i].delta_v_direction?;
        Some(p(n(self.x.speed(self.x.rec.damage.vehicles[i].impact_speed?))))
    }
}

type BothFill = fn(&Both<'_>) -> Option<Fill>;

const RESTITUTION: Quantity = Quantity::Case(Some("restitution"), "damage");
const SCRAPING: Quantity = Quantity::Case(None, "scraping_factor");
const REBOUND: Quantity = Quantity::Case(None, "rebound_factor");

/// 3.4 and 4.3b, each step only after the one before it was found.
const ENERGY: &[Def<BothFill>] = &[
    Def {
        formula: f::get("RESTITUTION_CRASH3"),
        quantity: RESTITUTION,
        fill: |b| b.crash3().then(|| Fill::taken(show(Some(b.eps), 3, ""), "")),
    },
    Def {
        formula: f::get("RESTITUTION_TOGETHER"),
        quantity: RESTITUTION,
        fill: |b| (!b.crash3() && b.x.case.together).then(|| Fill::taken(show(Some(b.eps), 3, ""), "")),
    },
    Def {
        formula: f::get("RESTITUTION_GIVEN"),
        quantity: RESTITUTION,
        fill: |b| {
            let given = b.x.case.options.restitution?;
            (!b.crash3() && !b.x.case.together).then(|| Fill::taken(show(Some(given), 3, ""), ""))
        },
    },
    Def {
        formula: f::get("RESTITUTION_CRUSH"),
        quantity: RESTITUTION,
        fill: |b| {
            let computed = !b.crash3() && !b.x.case.together && b.x.case.options.restitution.is_none();
            computed.then(|| restitution_from_crush(b))
        },
    },
    Def {
        formula: f::get("SCRAPING_CRASH3"),
        quantity: SCRAPING,
        fill: |b| {
            let r_s = b.x.rec.damage.scraping_factor?;
            b.crash3().then(|| Fill::taken(show(Some(r_s), 3, ""), ""))
        },
    },
    Def {
        formula: f::get("SCRAPING"),
        quantity: SCRAPING,
        fill: |b| {
            let r_s = b.x.rec.damage.scraping_factor?;
            (!b.crash3()).then(|| scraping(b, r_s))
        },
    },
    Def {
        formula: f::get("REBOUND_BARRIER"),
        quantity: REBOUND,
        fill: |b| match rebound_reading(b)? {
            ReboundFactor::Barrier => rebound(
                b,
                format!("(1 + {})²", b.e),
                "the barrier-data reading: stiffness fitted to barrier tests already gives the approach energy",
            ),
            ReboundFactor::Full => None,
        },
    },
    Def {
        formula: f::get("REBOUND_FULL"),
        quantity: REBOUND,
        fill: |b| match rebound_reading(b)? {
            ReboundFactor::Full => rebound(
                b,
                format!("(1 + {e})² / (1 − {e}²)", e = b.e),
                "the full reading: stiffness describing the net crush energy",
            ),
            ReboundFactor::Barrier => None,
        },
    },
    Def {
        formula: f::get("EQUIVALENT_ENERGY"),
        quantity: Quantity::Case(None, "equivalent_energy"),
        fill: equivalent_energy,
    },
];

/// 3.4 by SMAC's line: ε' = 0.358 (1 − C**/36.8 in), 0 beyond.
fn restitution_from_crush(b: &Both) -> Fill {
    let zero = b.x.by_units("36.8", "0.93472");
    let c2 = if let [m1, m2] = &b.mean_text[..] {
        format!("({m1} + {m2}) / 2")
    } else {
        b.mean_text.first().cloned().unwrap_or_default()
    };
    let line = format!("0.358 × (1 − {c2} / {zero})");
    let mean = b.means.iter().sum::<f64>() / b.means.len() as f64;
    let clamped = 0.358 * (1.0 - mean / RESTITUTION_ZERO_CRUSH) < 0.0;
    Fill::new(
        if clamped { format!("max(0, {line})") } else { line },
        show(Some(b.eps), 3, ""),
        "SMAC's coefficient of recovery, C0 = 0.064",
    )
    .with("zero", zero)
    .with("unit", b.x.unit(Dimension::Length))
}

/// 4.3b: R_s from the scrape lengths and the mean crush.
fn scraping(b: &Both, r_s: f64) -> Fill {
    let x = b.x;
    let mu_v = g(x.case.options.vehicle_friction);
    let scrapes: Vec<String> = (b.movers.iter())
        .filter_map(|&i| x.case.vehicles[i].damage.as_ref())
        .map(|d| g(x.len(d.scrape)))
        .collect();
    let sub = if b.means.iter().sum::<f64>() <= 0.0 {
        "1".to_string()
    } else {
        format!(
            "1 + ({}) × {mu_v} / √(1 + {mu_v}²) / ({})",
            scrapes.join(" + "),
            b.mean_text.join(" + ")
        )
    };
    let note = format!("scrape lengths s_v and mean crush C* in {}", x.unit(Dimension::Length));
    Fill::new(sub, show(Some(r_s), 3, ""), note)
}

/// The reading of the rebound factor, where R_s was found before it.
fn rebound_reading(b: &Both) -> Option<ReboundFactor> {
    b.x.rec.damage.scraping_factor?;
    Some(if b.crash3() {
        ReboundFactor::Barrier
    } else {
        b.x.case.options.rebound_factor
    })
}

fn rebound(b: &Both, sub: String, note: &'static str) -> Option<Fill> {
    Some(Fill::new(sub, n(b.x.rec.damage.rebound_factor?), note))
}

/// 4.3b: E* = R_s Σ E_c (× CRASH3's factor) × the rebound factor.
fn equivalent_energy(b: &Both) -> Option<Fill> {
    let (x, e_star) = (b.x, b.e_star()?);
    let (r_s, rebound) = (x.rec.damage.scraping_factor?, x.rec.damage.rebound_factor?);
    let sum: Vec<String> = (b.energies.iter())
        .map(|(e, factor)| {
            let e = n(x.energy(*e));
            if x.factor_mode() {
                format!("{e} × {}", n(*factor))
            } else {
                e
            }
        })
        .collect();
    let note = if x.factor_mode() {
        "1/cos² α_i = 1 + tan² α_i, CRASH3's factor"
    } else {
        "1/cos² α_i = 1: the crush was converted to the force direction instead (3.2c,d)"
    };
    Some(Fill::new(
        format!("{} × ({}) × {}", n(r_s), sum.join(" + "), n(rebound)),
        x.res(e_star, Dimension::Energy),
        note,
    ))
}

/// One moving vehicle, for the steps after E*.
struct Of<'a> {
    b: &'a Both<'a>,
    i: usize,
}

type OfFill = fn(&Of<'_>) -> Option<Fill>;

const DELTA_V: Quantity = Quantity::Vehicle("delta_v_damage");

/// 4.6a,b: against a fixed object, or vehicle 1's then vehicle 2's.
const SPEED_CHANGE: &[Def<OfFill>] = &[
    Def {
        formula: f::get("DELTA_V_DAMAGE_FIXED"),
        quantity: DELTA_V,
        fill: |o| {
            let (b, x) = (o.b, o.b.x);
            b.fixed?;
            let (dv, es) = (x.rec.damage.vehicles[o.i].delta_v?, energy_text(b)?);
            let mass = x.mass_expr(x.case.vehicles[o.i].body.mass);
            Some(x.vehicle_speed(&format!("√(2 × {es} × {} / ({mass}))", b.gamma(o.i)), dv))
        },
    },
    Def {
        formula: f::get("DELTA_V_DAMAGE_1"),
        quantity: DELTA_V,
        fill: |o| {
            let (b, x) = (o.b, o.b.x);
            let ([dv1, _], es) = (both_delta_v(o, 0)?, energy_text(b)?);
            let mass = x.mass_expr(x.case.vehicles[0].body.mass);
            Some(x.vehicle_speed(&format!("√(2 × {es} / ({mass} × {}))", b.inverse_sum()), dv1))
        },
    },
    Def {
        formula: f::get("DELTA_V_DAMAGE_2"),
        quantity: DELTA_V,
        fill: |o| {
            let (b, x) = (o.b, o.b.x);
            let [dv1, dv2] = both_delta_v(o, 1)?;
            Some(Fill::new(
                format!("{} / {}", n(x.speed(dv1)), b.rr),
                x.res(dv2, Dimension::Speed),
                "",
            ))
        },
    },
];

/// E* in the energy unit of the vehicle lengths, as substituted.
fn energy_text(b: &Both) -> Option<String> {
    Some(b.x.energy_to_vehicle(&n(b.x.energy(b.e_star()?))))
}

/// Both vehicles' speed changes from damage, for the step of vehicle `at`.
fn both_delta_v(o: &Of, at: usize) -> Option<[f64; 2]> {
    if o.b.fixed.is_some() || o.i != at {
        return None;
    }
    Some([
        o.b.x.rec.damage.vehicles[0].delta_v?,
        o.b.x.rec.damage.vehicles[1].delta_v?,
    ])
}

/// 4.6c: the separation yaw rate from damage.
const YAW_RATE: &[Def<OfFill>] = &[Def {
    formula: f::get("YAW_RATE_DAMAGE"),
    quantity: Quantity::Vehicle("yaw_rate_damage"),
    fill: |o| {
        let x = o.b.x;
        let v = &x.case.vehicles[o.i];
        let (y, dv, h) = (
            x.rec.damage.vehicles[o.i].yaw_rate?,
            x.rec.damage.vehicles[o.i].delta_v?,
            x.rec.damage.vehicles[o.i].lever_arm?,
        );
        let sub = format!(
            "−{} × {} / {}² + {}",
            x.to_vehicle_rate(&n(x.speed(dv))),
            p(n(x.len(h))),
            g(x.len(v.body.yaw_radius)),
            x.cy(v.approach_yaw_rate)
        );
        let units = x.by_units("h and k in in, U'_Δ in in/s", "h and k in m, U'_Δ in m/s");
        Some(Fill::new(
            sub,
            x.res(y, Dimension::YawRate),
            format!("{units}: the result in rad/s, shown in °/s; clockwise positive"),
        ))
    },
}];

/// 4.6d and 4.3a: the crush centroids' separation and closing speeds.
const CENTROIDS: &[Def<BothFill>] = &[
    Def {
        formula: f::get("CENTROID_SEPARATION_DAMAGE_FIXED"),
        quantity: Quantity::Case(Some("separation_speed_at_centroid"), "damage"),
        fill: |b| b.fixed.and(centroid_separation(b)),
    },
    Def {
        formula: f::get("CENTROID_SEPARATION_DAMAGE"),
        quantity: Quantity::Case(Some("separation_speed_at_centroid"), "damage"),
        fill: |b| {
            if b.fixed.is_none() {
                centroid_separation(b)
            } else {
                None
            }
        },
    },
    Def {
        formula: f::get("CENTROID_CLOSING_DAMAGE_FIXED"),
        quantity: Quantity::Case(None, "closing_speed_at_centroid_damage"),
        fill: |b| b.fixed.and(centroid_closing(b)),
    },
    Def {
        formula: f::get("CENTROID_CLOSING_DAMAGE"),
        quantity: Quantity::Case(None, "closing_speed_at_centroid_damage"),
        fill: |b| if b.fixed.is_none() { centroid_closing(b) } else { None },
    },
];

fn centroid_separation(b: &Both) -> Option<Fill> {
    let (dv, sep) = (b.lead_delta_v()?, b.x.rec.damage.separation_speed_at_centroid?);
    let e = &b.e;
    Some(Fill::new(
        format!("{e} × {dv} × {} / (1 + {e})", b.inverse_sum()),
        b.x.res(sep, Dimension::Speed),
        "",
    ))
}

fn centroid_closing(b: &Both) -> Option<Fill> {
    let (dv, z) = (b.lead_delta_v()?, b.x.rec.damage.closing_speed_at_centroid?);
    Some(Fill::new(
        format!("{dv} × {} / (1 + {})", b.inverse_sum(), b.e),
        b.x.res(z, Dimension::Speed),
        "the closing speed of the crush centroids along the force line, from damage alone",
    ))
}

/// 5.1: the approach speed from damage and the crosswise residual.
const APPROACH: &[Def<OfFill>] = &[
    Def {
        formula: f::get("IMPACT_SPEED_DAMAGE"),
        quantity: Quantity::Vehicle("impact_speed_damage"),
        fill: |o| {
            let (along, _) = approach_terms(o)?;
            let u = o.b.x.rec.damage.vehicles[o.i].impact_speed?;
            Some(Fill::new(along, o.b.x.res(u, Dimension::Speed), ""))
        },
    },
    Def {
        formula: f::get("CROSSWISE_RESIDUAL"),
        quantity: Quantity::Words("crosswise residual"),
        fill: |o| {
            let (_, across) = approach_terms(o)?;
            let residual = o.b.x.rec.damage.vehicles[o.i].crosswise_residual?;
            Some(Fill::new(
                across,
                o.b.x.res(residual, Dimension::Speed),
                "near 0 when the damage and site data agree",
            ))
        },
    },
];

/// The components of 5.1 along and across the approach course, as
/// substituted, where the vehicle has every value they need.
fn approach_terms(o: &Of) -> Option<(String, String)> {
    let x = o.b.x;
    o.b.approach(o.i)?;
    let v = &x.case.vehicles[o.i];
    let (us, ns, no) = (
        n(x.speed(x.rec.separation[o.i].speed?)),
        x.ga(x.rec.separation[o.i].course?),
        x.ga(v.approach_course),
    );
    let (dvs, xs) = (
        n(x.speed(x.rec.damage.vehicles[o.i].delta_v?)),
        x.ca(x.rec.damage.vehicles[o.i].delta_v_direction?),
    );
    Some((
        format!("{us} cos({ns} − {no}) − {dvs} × cos({xs})"),
        format!("{us} sin({ns} − {no}) − {dvs} × sin({xs})"),
    ))
}
