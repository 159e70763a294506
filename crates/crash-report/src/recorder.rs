//! The event data recorders' triples in the readable reports (issue 12):
//! each recorded value beside the site branch's and the damage branch's,
//! their differences judged against the recorder's accuracy (docs/edr.md),
//! and the momentum surplus of a recorded impact speed. The JSON writes the
//! same rows (`crash_outputs::recorder`).

use crash_core::case::Case;
use crash_core::reconstruct::Reconstruction;
use crash_outputs::recorder::{RecorderRow, SurplusRow};
use crash_outputs::Out;
use std::fmt::Write;

use crate::text::{show, Style};

/// The section's heading in the text and HTML reports (and the HTML
/// report's contents, with the anchor `recorder`).
pub const HEADING: &str = "Event data recorder vs site and damage";

/// The rows of a case in its units; both empty without a recorder.
pub fn rows(case: &Case, rec: &Reconstruction) -> (Vec<RecorderRow>, Vec<SurplusRow>) {
    crash_outputs::recorder::rows(Out(case.units), &crash_core::edr::checks(case, rec))
}

/// What each recorder reported, and the impact speed it gives, in words:
/// "vehicle 2 (SUV): speed 34.2 mph (55 km/h) 1.00 s before impact, braking
/// 0.20 g: U_o = max(0, v − f g t) = 29.8 mph (48 km/h); ΔV_x …".
fn recordings(case: &Case) -> Vec<String> {
    use crash_core::units::{Dimension, G, KMH};
    let o = Out(case.units);
    let unit = o.symbol(Dimension::Speed);
    let sp = |x: f64| {
        format!(
            "{} ({:.0} km/h)",
            show(Some(o.dim(x, Dimension::Speed)), 1, unit),
            x / KMH
        )
    };
    let mut out = Vec::new();
    for (i, v) in case.vehicles.iter().enumerate() {
        let Some(r) = &v.recorder else { continue };
        let mut parts = Vec::new();
        if let (Some(s), Some(u)) = (r.speed, r.impact_speed()) {
            parts.push(if r.at_impact {
                format!("speed at impact {}", sp(s))
            } else {
                format!(
                    "speed {} {:.2} s before impact, braking {:.2} g: U_o = max(0, v − f g t) = {}",
                    sp(s),
                    r.seconds_before_impact,
                    r.deceleration / G,
                    sp(u)
                )
            });
        }
        if let Some(x) = r.delta_v_longitudinal {
            parts.push(format!("ΔV_x {}", sp(x)));
        }
        match r.delta_v_lateral {
            Some(y) => parts.push(format!("ΔV_y {}", sp(y))),
            None if !r.records_lateral => parts.push("no lateral delta-V recorded".into()),
            None => {}
        }
        parts.push(format!(
            "window {:.0} ms, event {}",
            r.window * 1000.0,
            if r.complete { "complete" } else { "incomplete" }
        ));
        out.push(format!("vehicle {} ({}): {}", i + 1, v.name, parts.join("; ")));
    }
    out
}

/// The separation speeds solved from momentum with a recorded impact speed
/// (`Reconstruction::separation_speed_from_momentum`, the JSON's
/// `vehicles[].separation_speed_from_momentum`), in words.
fn solved_separation(case: &Case, rec: &Reconstruction) -> Vec<String> {
    use crash_core::units::Dimension;
    let o = Out(case.units);
    let unit = o.symbol(Dimension::Speed);
    (0..2)
        .filter_map(|j| {
            let u = rec.separation_speed_from_momentum[j]?;
            Some(format!(
                "vehicle {}'s separation speed from momentum with vehicle {}'s recorded impact speed: U_s = {} (2.1 with one known speed, along its separation course; not the run-out's 1.6a)",
                j + 1,
                2 - j,
                show(Some(o.dim(u, Dimension::Speed)), 1, unit)
            ))
        })
        .collect()
}

/// "+1.2 ± 2.1 agree", "not judged: the recorder's" or "—".
fn verdict(difference: Option<f64>, limit: Option<f64>, disagrees: Option<bool>, from_recorder: bool) -> String {
    if from_recorder {
        return "(the recorder's)".into();
    }
    match (difference, limit, disagrees) {
        (Some(d), Some(l), Some(bad)) => format!("{:+.1} ± {:.1} {}", d, l, if bad { "disagree" } else { "agree" }),
        _ => "—".into(),
    }
}

/// The text section: nothing without a recorder.
pub(crate) fn text(out: &mut String, case: &Case, rec: &Reconstruction, style: Style) {
    let (rows, surplus) = rows(case, rec);
    if rows.is_empty() {
        return;
    }
    let _ = writeln!(out);
    let head = format!(
        "{:<36}{:>16}{:>16}{:>16}{:>24}{:>24}",
        HEADING, "recorder ± σ", "site (eq.)", "damage (eq.)", "site − recorder", "damage − recorder"
    );
    let _ = writeln!(out, "{}", style.heading(&head));
    for line in recordings(case) {
        let _ = writeln!(out, "  recorded, {line}");
    }
    for r in &rows {
        let unit = r.unit;
        let _ = writeln!(
            out,
            "  {:<34}{:>16}{:>16}{:>16}{:>24}{:>24}",
            r.quantity,
            format!("{} ± {:.1}", show(Some(r.recorder), 1, unit), r.recorder_sigma),
            format!("{} ({})", show(r.site, 1, ""), r.site_equation),
            format!("{} ({})", show(r.damage, 1, ""), r.damage_equation),
            verdict(r.site_difference, r.site_limit, r.site_disagrees, r.site_from_recorder),
            verdict(r.damage_difference, r.damage_limit, r.damage_disagrees, false),
        );
    }
    for s in &surplus {
        let _ = writeln!(
            out,
            "  momentum with vehicle {}'s recorded {}: vehicle {} at {}, residual across its course {}",
            s.vehicle,
            show(Some(s.recorded_speed), 1, s.unit),
            s.other_vehicle,
            show(Some(s.other_speed), 1, s.unit),
            verdict(Some(s.residual), s.limit, s.disagrees, false)
        );
    }
    for line in solved_separation(case, rec) {
        let _ = writeln!(out, "  {line}");
    }
    let _ = writeln!(
        out,
        "  {}",
        style.dim("(delta-V on the vehicle's axes, x forward, y right; ± is k σ: the recorder's accuracy, 49 CFR § 563.8, and the branch's model error; docs/edr.md)")
    );
}

/// The HTML table: empty without a recorder.
pub(crate) fn html(case: &Case, rec: &Reconstruction) -> String {
    let (rows, surplus) = rows(case, rec);
    if rows.is_empty() {
        return String::new();
    }
    let esc = |s: &str| s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;");
    let mut h = format!("<section id=\"recorder\"><h2>{}</h2>\n<ul>\n", esc(HEADING));
    for line in recordings(case) {
        let _ = writeln!(h, "<li>Recorded, {}</li>", esc(&line));
    }
    h.push_str(
        "</ul>\n<table class=\"pairs\"><thead><tr><th>quantity</th><th>recorder ± σ</th><th>site (eq.)</th><th>damage (eq.)</th><th>site − recorder</th><th>damage − recorder</th></tr></thead><tbody>\n",
    );
    for r in &rows {
        let _ = writeln!(
            h,
            "<tr><td>{}</td><td>{} ± {:.1}</td><td>{} ({})</td><td>{} ({})</td><td>{}</td><td>{}</td></tr>",
            esc(&r.quantity),
            show(Some(r.recorder), 1, r.unit),
            r.recorder_sigma,
            show(r.site, 1, ""),
            r.site_equation,
            show(r.damage, 1, ""),
            r.damage_equation,
            esc(&verdict(
                r.site_difference,
                r.site_limit,
                r.site_disagrees,
                r.site_from_recorder
            )),
            esc(&verdict(r.damage_difference, r.damage_limit, r.damage_disagrees, false)),
        );
    }
    h.push_str("</tbody></table>\n");
    for s in &surplus {
        let _ = writeln!(
            h,
            "<p>Momentum with vehicle {}'s recorded {}: vehicle {} at {}, residual across its course {}.</p>",
            s.vehicle,
            show(Some(s.recorded_speed), 1, s.unit),
            s.other_vehicle,
            show(Some(s.other_speed), 1, s.unit),
            esc(&verdict(Some(s.residual), s.limit, s.disagrees, false))
        );
    }
    for line in solved_separation(case, rec) {
        let _ = writeln!(h, "<p>{}.</p>", esc(&line));
    }
    h.push_str("<p class=\"note\">Delta-V on the vehicle's axes (x forward, y right); ± is k σ of the recorder's accuracy (49 CFR § 563.8) and the branch's model error (docs/edr.md).</p></section>\n");
    h
}
