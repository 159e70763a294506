//! Section 3 of the paper for one vehicle, its damage as the damage branch
//! used it: the force direction, the crush energy of each part of the
//! profile (3.2b–d), the mean crush and crush force (3.3, 3.5), CRASH3's
//! oblique factor, and the lever arm and effective mass of the force (4.5a,b).

use super::values::Part;
use super::{g, n, p, Ctx, Def, Fill, On, Quantity, Step};
use crate::formulas as f;
use crate::text::show;
use crash_core::angle::wrap;
use crash_core::case::{Damage, Face, Mode};
use crash_core::crush::{self, ObliqueProfile};
use crash_core::reconstruct::PdofSource;
use crash_core::units::Dimension;

/// The steps of vehicle i's damage; its crush energy and CRASH3's oblique
/// factor (1 where there is none) when they were found, for E* (4.3b).
pub(super) fn steps(x: &Ctx, i: usize, out: &mut Vec<Step>) -> Option<(f64, f64)> {
    let on = On { x, i };
    let (pdof, source, d) = (on.dmg().pdof?, on.dmg().pdof_source?, on.v().damage.as_ref()?);
    x.walk(out, FORCE, Some(i), &Force { on, pdof, source });
    let parts = x.parts(i)?;
    let corner = parts.len() > 1;
    let mut energies = Vec::new();
    for part in &parts {
        let Some(c) = OnPart::new(on, d, pdof, part, corner) else {
            continue;
        };
        x.walk(out, PART, Some(i), &c);
        energies.extend(c.energy.map(|e| (part.face, e, c.xi_c)));
    }
    let total = on.dmg().crush_energy?;
    let c = Crushed {
        on,
        pdof,
        parts,
        energies,
        total,
    };
    x.walk(out, ENERGY, Some(i), &c);
    Some((total, on.dmg().oblique_factor.unwrap_or(1.0)))
}

/// The force direction the damage branch used.
struct Force<'a> {
    on: On<'a>,
    pdof: f64,
    source: PdofSource,
}

type ForceFill = fn(&Force<'_>) -> Option<Fill>;

const FORCE: &[Def<ForceFill>] = &[
    Def {
        formula: f::get("PDOF_DAMAGE"),
        quantity: Quantity::Words("PDOF used by the damage branch"),
        fill: |c| {
            let x = c.on.x;
            let note = if x.rec.mode == Mode::Crash3 {
                "CRASH3: the PDOF estimated on the vehicle, each turned by up to 7.5° to make the two colinear"
            } else {
                "the paper: the momentum PDOF when it satisfies Coulomb's law, else the PDOF estimated on the vehicle, limited by it"
            };
            let result = format!(
                "{} ({})",
                x.res(c.pdof, Dimension::Angle),
                crate::quantities::clock_words(c.pdof)
            );
            Some(Fill::taken(result, note).with("source", crate::quantities::pdof_source_words(c.source)))
        },
    },
    Def {
        formula: f::get("DELTA_V_DIRECTION_DAMAGE"),
        quantity: Quantity::Vehicle("delta_v_direction_damage"),
        fill: |c| {
            let (x, xi) = (c.on.x, c.on.dmg().delta_v_direction?);
            Some(Fill::new(
                format!("{} − 180° − {}", x.ca(c.pdof), x.ga(c.on.v().approach_sideslip)),
                x.res(xi, Dimension::Angle),
                "the force direction in space, from the own approach course",
            ))
        },
    },
];

/// One part of the profile, and its crush energy when it has one.
struct OnPart<'a> {
    on: On<'a>,
    d: &'a Damage,
    part: &'a Part,
    /// ", right part" for a part of a corner damage.
    which: String,
    /// ξ_c = ξ_n − PDOF', the force's angle from the part's normal.
    xi_c: f64,
    /// The crush converted to the force direction (3.2c,d), or `None`
    /// where it is taken as measured (CRASH3's factor, or no obliquity).
    converted: Option<ObliqueProfile>,
    energy: Option<f64>,
}

impl<'a> OnPart<'a> {
    /// `None` where the conversion to the force direction fails.
    fn new(on: On<'a>, d: &'a Damage, pdof: f64, part: &'a Part, corner: bool) -> Option<OnPart<'a>> {
        let xi_c = wrap(part.face.normal() - pdof);
        let convert = !on.x.factor_mode() && xi_c.abs() > 1e-9;
        let converted = if convert {
            Some(crush::oblique_profile(&part.widths, &part.crush, xi_c).ok()?)
        } else {
            None
        };
        let energy = if convert {
            crush::oblique_crush_energy(part.stiffness, &part.widths, &part.crush, xi_c).ok()
        } else {
            // The part's lengths agree (it is the case's or the damage
            // branch's profile), so the profile is always built.
            crash_core::case::CrushProfile::new(part.widths.clone(), part.crush.clone())
                .ok()
                .map(|p| crush::crush_energy(part.stiffness, &p))
        };
        Some(OnPart {
            on,
            d,
            part,
            which: if corner {
                format!(", {} part", part.face.name())
            } else {
                String::new()
            },
            xi_c,
            converted,
            energy,
        })
    }

    /// Each segment's `{w} × ({G} + {A} / 2 × (…) + {B} / 6 × (…))` of 3.2b.
    fn energy_terms(&self) -> Vec<String> {
        let x = self.on.x;
        let (widths, depths): (Vec<String>, Vec<String>) = match &self.converted {
            Some(conv) => (
                conv.widths.iter().map(|w| n(x.len(*w))).collect(),
                conv.crush.iter().map(|c| n(x.len(*c))).collect(),
            ),
            None => (
                self.part.widths.iter().map(|w| g(x.len(*w))).collect(),
                self.part.crush.iter().map(|c| g(x.len(*c))).collect(),
            ),
        };
        let s = self.part.stiffness;
        let (a, b, gg) = (n(x.a_value(s)), n(x.b_value(s)), n(x.g_value(s)));
        widths
            .iter()
            .zip(depths.windows(2))
            .map(|(w, c)| {
                let (c0, c1) = (&c[0], &c[1]);
                format!("{w} × ({gg} + {a} / 2 × ({c0} + {c1}) + {b} / 6 × ({c0}² + {c0} × {c1} + {c1}²))")
            })
            .collect()
    }

    fn energy_step(&self) -> Option<Fill> {
        let x = self.on.x;
        let e = self.energy?;
        let s = self.part.stiffness;
        let len_unit = x.unit(Dimension::Length);
        let note = format!(
            "A = {} {}, B = {} {}, G = {} {} ({} face); profile C = {} {len_unit} over w = {} {len_unit}{}{}",
            n(x.a_value(s)),
            x.unit(Dimension::ForcePerLength),
            n(x.b_value(s)),
            x.unit(Dimension::ForcePerArea),
            n(x.g_value(s)),
            x.unit(Dimension::Force),
            self.part.face.name(),
            x.given_lengths(&self.part.crush),
            x.given_lengths(&self.part.widths),
            if !self.d.profile.is_measured() && self.part.face == self.d.face {
                "; contour reconstructed to match the other vehicle's crush force (3.5)"
            } else {
                ""
            },
            x.by_units("; in·lb / 12 = ft·lb", "")
        );
        let sub = x.energy_from_vehicle(&format!("[{}]", self.energy_terms().join(" + ")));
        Some(Fill::new(sub, x.res(e, Dimension::Energy), note).with("part", self.which.clone()))
    }
}

type PartFill = fn(&OnPart<'_>) -> Option<Fill>;

/// 3.2c,d where the crush is converted to the force direction, then 3.2b.
const PART: &[Def<PartFill>] = &[
    Def {
        formula: f::get("OBLIQUE_CRUSH"),
        quantity: Quantity::Words("C'_j, crush along the force{part}"),
        fill: |c| {
            let (x, conv) = (c.on.x, c.converted.as_ref()?);
            let xs = x.ca(c.xi_c);
            let sub: Vec<String> = c
                .part
                .crush
                .iter()
                .map(|d| format!("{} / cos({xs})", g(x.len(*d))))
                .collect();
            let result = format!("{} {}", x.computed_lengths(&conv.crush), x.unit(Dimension::Length));
            let fill = Fill::new(
                sub.join(", "),
                result,
                "points ordered clockwise around the vehicle seen from above",
            );
            Some(fill.with("ξ_c", xs).with("part", c.which.clone()))
        },
    },
    Def {
        formula: f::get("OBLIQUE_WIDTHS"),
        quantity: Quantity::Words("w'_j, segment widths across the force{part}"),
        fill: |c| {
            let (x, conv) = (c.on.x, c.converted.as_ref()?);
            let xs = x.ca(c.xi_c);
            let sub: Vec<String> = (c.part.widths.iter().zip(c.part.crush.windows(2)))
                .map(|(w, d)| {
                    let (w, d0, d1) = (g(x.len(*w)), g(x.len(d[0])), g(x.len(d[1])));
                    format!("{w} cos({xs}) + ({d0} − {d1}) sin({xs})")
                })
                .collect();
            let result = format!("{} {}", x.computed_lengths(&conv.widths), x.unit(Dimension::Length));
            Some(Fill::new(sub.join(", "), result, "").with("part", c.which.clone()))
        },
    },
    Def {
        formula: f::get("CRUSH_ENERGY"),
        quantity: Quantity::Part("crush_energy"),
        fill: |c| if c.converted.is_none() { c.energy_step() } else { None },
    },
    Def {
        formula: f::get("CRUSH_ENERGY_OBLIQUE"),
        quantity: Quantity::Part("crush_energy"),
        fill: |c| if c.converted.is_some() { c.energy_step() } else { None },
    },
];

/// The whole damage of one vehicle, with the energy of each part.
struct Crushed<'a> {
    on: On<'a>,
    pdof: f64,
    parts: Vec<Part>,
    /// Each part's face, crush energy and ξ_c.
    energies: Vec<(Face, f64, f64)>,
    total: f64,
}

impl Crushed<'_> {
    fn corner(&self) -> bool {
        self.parts.len() > 1
    }
    /// Σ_j w_j (C_{j−1} + C_j) of a part, as substituted.
    fn area(&self, part: &Part) -> String {
        let x = self.on.x;
        (part.widths.iter().zip(part.crush.windows(2)))
            .map(|(w, c)| format!("{} × ({} + {})", g(x.len(*w)), g(x.len(c[0])), g(x.len(c[1]))))
            .collect::<Vec<_>>()
            .join(" + ")
    }
    /// ξ_c of a part as the mean crush and crush force take it: 0 where the
    /// crush is taken as measured.
    fn xi_c(&self, part: &Part) -> String {
        if self.on.x.factor_mode() {
            "0°".to_string()
        } else {
            self.on.x.ca(wrap(part.face.normal() - self.pdof))
        }
    }
    /// L of a part, as substituted.
    fn width(&self, part: &Part) -> String {
        g(self.on.x.len(part.widths.iter().sum()))
    }
    fn mean_crush(&self, sub: String) -> Option<Fill> {
        let x = self.on.x;
        let note = if x.factor_mode() {
            "as measured (ξ_c = 0 where the crush is not converted)"
        } else {
            "along the crush direction"
        };
        Some(Fill::new(
            sub,
            x.res(self.on.dmg().mean_crush?, Dimension::Length),
            note,
        ))
    }
}

type CrushedFill = fn(&Crushed<'_>) -> Option<Fill>;

const ENERGY: &[Def<CrushedFill>] = &[
    Def {
        formula: f::get("CRUSH_ENERGY_CORNER"),
        quantity: Quantity::Vehicle("crush_energy"),
        fill: |c| {
            let x = c.on.x;
            let [(_, e1, _), (_, e2, _)] = c.energies[..] else {
                return None;
            };
            c.corner().then(|| {
                Fill::new(
                    format!("{} + {}", n(x.energy(e1)), n(x.energy(e2))),
                    x.res(c.total, Dimension::Energy),
                    "",
                )
            })
        },
    },
    Def {
        formula: f::get("ENERGY_EQUIVALENT_SPEED"),
        quantity: Quantity::Vehicle("energy_equivalent_speed"),
        fill: |c| {
            let (x, ees) = (c.on.x, c.on.dmg().energy_equivalent_speed?);
            let (e, mass) = (
                x.energy_to_vehicle(&n(x.energy(c.total))),
                x.mass_expr(c.on.v().body.mass),
            );
            Some(x.vehicle_speed(&format!("√(2 × {e} / ({mass}))"), ees))
        },
    },
    Def {
        formula: f::get("MEAN_CRUSH"),
        quantity: Quantity::Vehicle("mean_crush"),
        fill: |c| {
            let [one] = &c.parts[..] else { return None };
            c.mean_crush(format!(
                "({}) / (2 × {} × cos({}))",
                c.area(one),
                c.width(one),
                c.xi_c(one)
            ))
        },
    },
    Def {
        formula: f::get("MEAN_CRUSH_CORNER"),
        quantity: Quantity::Vehicle("mean_crush"),
        fill: |c| {
            let [a, b] = &c.parts[..] else { return None };
            let sub = format!(
                "[({}) / (2 × cos({})) + ({}) / (2 × cos({}))] / ({} + {})",
                c.area(a),
                c.xi_c(a),
                c.area(b),
                c.xi_c(b),
                c.width(a),
                c.width(b)
            );
            c.mean_crush(sub)
        },
    },
    Def {
        formula: f::get("CRUSH_FORCE"),
        quantity: Quantity::Vehicle("crush_force"),
        fill: |c| {
            let (x, force) = (c.on.x, c.on.dmg().crush_force?);
            let one = |part: &Part| {
                let (l, s) = (c.width(part), part.stiffness);
                format!(
                    "[{l} × ({} × cos({}) + {} × ({}) / (2 × {l}))]",
                    n(x.a_value(s)),
                    c.xi_c(part),
                    n(x.b_value(s)),
                    c.area(part)
                )
            };
            let sub: Vec<String> = c.parts.iter().map(one).collect();
            let note = if c.corner() {
                "summed over the two parts, each with its own face's A and B"
            } else {
                ""
            };
            Some(Fill::new(sub.join(" + "), x.res(force, Dimension::Force), note))
        },
    },
    Def {
        formula: f::get("OBLIQUE_FACTOR"),
        quantity: Quantity::Vehicle("oblique_factor"),
        fill: |c| c.on.x.factor_mode().then(|| oblique_factor(c)),
    },
    Def {
        formula: f::get("LEVER_ARM"),
        quantity: Quantity::Vehicle("lever_arm"),
        fill: |c| {
            let (x, h, centroid) = (c.on.x, c.on.dmg().lever_arm?, c.on.dmg().crush_centroid?);
            let phi = format!("({} − 180°)", x.ca(c.pdof));
            let note = format!(
                "crush centroid (x, y) = ({}, {}) {} in body axes, from the profile",
                n(x.len(centroid.0)),
                n(x.len(centroid.1)),
                x.unit(Dimension::Length)
            );
            Some(x.lever_arm(centroid, &phi, h, note))
        },
    },
    Def {
        formula: f::get("EFFECTIVE_MASS_FACTOR"),
        quantity: Quantity::Vehicle("effective_mass_factor"),
        fill: |c| {
            let (x, r) = (c.on.x, c.on.dmg());
            let (h, _, gamma) = (r.lever_arm?, r.crush_centroid?, r.effective_mass_factor?);
            let kk = g(x.len(c.on.v().body.yaw_radius));
            Some(Fill::new(
                format!("{kk}² / ({}² + {kk}²)", p(n(x.len(h)))),
                show(Some(gamma), 3, ""),
                "",
            ))
        },
    },
];

/// CRASH3's 1 + tan² α, capped, energy-weighted over a corner's two parts.
fn oblique_factor(c: &Crushed) -> Fill {
    let x = c.on.x;
    let cap = g(x.case.options.oblique_factor_cap);
    let factor = |xi: f64| format!("min({cap}, 1 + tan({})²)", x.ca(xi));
    let sub = if let [(_, e1, xi1), (_, e2, xi2)] = c.energies[..] {
        let (e1, e2) = (n(x.energy(e1)), n(x.energy(e2)));
        format!("({e1} × {} + {e2} × {}) / ({e1} + {e2})", factor(xi1), factor(xi2))
    } else {
        factor(c.energies.first().map_or(0.0, |e| e.2))
    };
    let result = show(Some(c.on.dmg().oblique_factor.unwrap_or(1.0)), 3, "");
    Fill::new(
        sub,
        result,
        "CRASH3's treatment of oblique force: the crush as measured, its energy multiplied",
    )
    .with("cap", cap)
}
