//! Plausibility: valid inputs and results outside the ranges that
//! reconstructions meet (DOMAIN.md), flagged so that a typing error in a
//! case does not pass unnoticed. These are warnings; the rules that make a
//! case invalid are checked when it is read.

use crate::case::{Case, Face, ReboundFactor};
use crate::reconstruct::Notes;
use crate::reconstruct::{DamageResult, SiteResult};
use crate::stiffness::square_completing_G;
use crate::units::{INCH, MPH, POUND_MASS};
use crate::warning::Code;
use crate::warning::Show;

/// Weights outside 1,000–80,000 lb (a small car to a loaded truck).
const MASS_RANGE: (f64, f64) = (1_000.0 * POUND_MASS, 80_000.0 * POUND_MASS);
/// k outside 0.7–1.5 √(ab) (DOMAIN.md: about 0.9–1.3).
const YAW_RADIUS_RANGE: (f64, f64) = (0.7, 1.5);
/// Crush deeper than 40 in is beyond the barrier data's range.
const DEEP_CRUSH: f64 = 40.0 * INCH;
/// G more than 4× or less than ¼ of A²/2B.
const G_RATIO: f64 = 4.0;
/// Tyre–road friction above 1.2.
const HIGH_FRICTION: f64 = 1.2;
/// A given restitution above 0.6.
const HIGH_RESTITUTION: f64 = 0.6;
/// Results: impact speeds above 150 mph, delta-V above 100 mph.
const FAST: f64 = 150.0 * MPH;
const LARGE_DELTA_V: f64 = 100.0 * MPH;

fn warn(notes: &mut Notes, message: impl FnOnce() -> String) {
    notes.warn(Code::ImplausibleInput, |_| message());
}

/// Warnings for valid but implausible inputs.
pub(crate) fn inputs(case: &Case, notes: &mut Notes) {
    let show = Show(case.units);
    for (i, v) in case.vehicles.iter().enumerate() {
        if v.fixed {
            continue; // a fixed object has no mass or geometry to check
        }
        let n = i + 1;
        if !(MASS_RANGE.0..=MASS_RANGE.1).contains(&v.body.mass) {
            warn(notes, || {
                format!(
                    "vehicle {n}: a mass of {:.0} kg ({:.0} lb) is outside 1,000–80,000 lb",
                    v.body.mass,
                    v.body.mass / POUND_MASS
                )
            });
        }
        let geometric = (v.body.front_axle * v.body.rear_axle).sqrt();
        let ratio = v.body.yaw_radius / geometric;
        if !(YAW_RADIUS_RANGE.0..=YAW_RADIUS_RANGE.1).contains(&ratio) {
            warn(notes, || {
                format!(
                    "vehicle {n}: the yaw radius {} is {ratio:.2} × √(ab); vehicles have about 0.9–1.3",
                    show.length(v.body.yaw_radius)
                )
            });
        }
        if let Some(t) = &v.trajectory {
            if t.friction > HIGH_FRICTION {
                warn(notes, || {
                    format!(
                        "vehicle {n}: tyre–road friction {:.2} is above {HIGH_FRICTION} (dry asphalt 0.7–0.9)",
                        t.friction
                    )
                });
            }
        }
        if let Some(d) = &v.damage {
            let deepest = d.crush().iter().cloned().fold(0.0, f64::max);
            if deepest > DEEP_CRUSH {
                warn(notes, || {
                    format!(
                        "vehicle {n}: a crush of {} is beyond the range of barrier data (0–30 in typical)",
                        show.length(deepest)
                    )
                });
            }
            let g0 = square_completing_G(d.stiffness.A, d.stiffness.B);
            if d.stiffness.G > G_RATIO * g0 || d.stiffness.G < g0 / G_RATIO {
                warn(notes, || {
                    format!("vehicle {n}: G is {:.2} × A²/2B: A, B and G do not describe one barrier line (check the units of each)", d.stiffness.G / g0)
                });
            }
            let face = if matches!(d.face, Face::Front | Face::Rear) {
                v.body.width
            } else {
                v.body.length
            };
            if d.scrape > v.body.length.max(face) {
                warn(notes, || {
                    format!(
                        "vehicle {n}: a scrape of {} is longer than the vehicle",
                        show.length(d.scrape)
                    )
                });
            }
        }
    }
    if let Some(e) = case.options.restitution {
        if e > HIGH_RESTITUTION {
            let full = if case.options.rebound_factor == ReboundFactor::Full {
                " with the full rebound factor (1+ε)/(1−ε)"
            } else {
                ""
            };
            warn(notes, || {
                format!("restitution {e:.3} is above {HIGH_RESTITUTION}{full}: car impacts rebound 0–0.3")
            });
        }
    }
}

/// Warnings for implausible results.
pub(crate) fn results(case: &Case, site: &SiteResult, damage: &DamageResult, notes: &mut Notes) {
    let show = Show(case.units);
    for (i, (s, d)) in site.vehicles.iter().zip(&damage.vehicles).enumerate() {
        for (what, value, limit) in [
            ("impact speed (2.1)", s.impact_speed, FAST),
            ("impact speed (5.1)", d.impact_speed, FAST),
            ("delta-V (2.3)", s.delta_v, LARGE_DELTA_V),
            ("delta-V (4.6)", d.delta_v, LARGE_DELTA_V),
        ] {
            if let Some(x) = value.filter(|x| x.abs() > limit) {
                notes.warn(Code::ImplausibleResult, |_| {
                    format!(
                        "vehicle {}: {what} of {} is beyond {}: check the inputs",
                        i + 1,
                        show.speed(x),
                        show.speed(limit)
                    )
                });
            }
        }
    }
}
