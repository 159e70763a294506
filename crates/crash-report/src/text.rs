//! The readable report: inputs echoed with units, results per vehicle with
//! their equation numbers, the paired table, the warnings.

use crate::quantities::{heading, input, Section, CASE, VEHICLE};
use crash_core::case::Case;
use crash_core::reconstruct::{DamageVehicle, Reconstruction, Separation};
use crash_core::units::{Dimension, UnitSystem};
use crash_outputs::Out;
use std::fmt::Write;

/// Text styling: ANSI colour and bold, or plain.
#[derive(Clone, Copy, Debug)]
pub struct Style {
    pub color: bool,
}

impl Style {
    fn paint(self, s: &str, style: anstyle::Style) -> String {
        if self.color {
            format!("{}{s}{}", style.render(), style.render_reset())
        } else {
            s.to_string()
        }
    }
    pub(crate) fn heading(self, s: &str) -> String {
        self.paint(s, anstyle::Style::new().bold().underline())
    }
    pub(crate) fn warn(self, s: &str) -> String {
        self.paint(s, anstyle::AnsiColor::Yellow.on_default().bold())
    }
    pub(crate) fn dim(self, s: &str) -> String {
        self.paint(s, anstyle::Style::new().dimmed())
    }
}

/// How a fixed object's mass is shown: it has none to speak of.
pub(crate) const FIXED_OBJECT: &str = "fixed object";

/// The significant figures of a number carried in the reports' prose (the
/// calculation's substitutions, the agreement notes), through
/// [`crash_core::format::significant`].
pub(crate) const FIGURES: usize = 4;

/// Width of the label column, of the equation column and of each value column.
const LABEL: usize = 36;
const EQ: usize = 7;
pub(crate) const COL: usize = 18;

/// A formatted value with its unit, or a dash.
pub(crate) fn show(v: Option<f64>, decimals: usize, unit: &str) -> String {
    match v {
        Some(x) if x.is_finite() => {
            // No "-0.0": a rounded zero is shown unsigned.
            let x = if format!("{x:.decimals$}")
                .trim_start_matches('-')
                .chars()
                .all(|c| c == '0' || c == '.')
            {
                0.0
            } else {
                x
            };
            if unit.is_empty() {
                format!("{x:.decimals$}")
            } else if unit.starts_with('°') {
                format!("{x:.decimals$}{unit}")
            } else {
                format!("{x:.decimals$} {unit}")
            }
        }
        _ => "—".to_string(),
    }
}

/// Decimals that suit a quantity in a report.
pub(crate) fn decimals(dim: Dimension, units: UnitSystem) -> usize {
    use Dimension::*;
    match (dim, units) {
        (Energy | Force | Mass, _) => 0,
        (Ratio, _) => 3,
        (Time, _) => 2,
        (Length, UnitSystem::Metric) => 3,
        (ForcePerLength | ForcePerArea, UnitSystem::Metric) => 0,
        (ForcePerArea, UnitSystem::Us) => 2,
        _ => 1,
    }
}

/// Pad to a display width: combining marks (the dot of ψ̇) take no column.
pub(crate) fn pad(text: &str, width: usize) -> String {
    let shown = text.chars().filter(|c| !('\u{300}'..='\u{36f}').contains(c)).count();
    format!("{text}{}", " ".repeat(width.saturating_sub(shown)))
}

/// The readable report as it is written: its text and its styling.
struct Table {
    out: String,
    style: Style,
}

impl Table {
    /// The equation column: "(2.1a)", dimmed, padded.
    fn eq(&self, eq: &str) -> String {
        let eq = if eq.is_empty() {
            String::new()
        } else {
            format!("({eq})")
        };
        self.style.dim(&format!("{eq:<EQ$}"))
    }
    fn row(&mut self, label: &str, eq: &str, values: [String; 2]) {
        let eq = self.eq(eq);
        // A value as wide as the column ("-25° (11:10 o'clock)") keeps two
        // spaces before it rather than run into its neighbour.
        let cell = |v: &str| {
            if v.chars().count() >= COL {
                format!("  {v}")
            } else {
                format!("{v:>COL$}")
            }
        };
        let _ = writeln!(
            self.out,
            "  {}{eq}{}{}",
            pad(label, LABEL),
            cell(&values[0]),
            cell(&values[1])
        );
    }
    fn single(&mut self, label: &str, eq: &str, value: String) {
        let eq = self.eq(eq);
        let _ = writeln!(self.out, "  {}{eq}{value:>COL$}", pad(label, LABEL));
    }
    fn heading(&mut self, title: &str, names: Option<[&str; 2]>) {
        let _ = writeln!(self.out);
        match names {
            Some([a, b]) => {
                let head = format!(
                    "{title:<w$}{a:>COL$}{b:>COL$}",
                    w = LABEL + EQ + 2,
                    a = clip(a),
                    b = clip(b)
                );
                let _ = writeln!(self.out, "{}", self.style.heading(&head));
            }
            None => {
                let _ = writeln!(self.out, "{}", self.style.heading(title));
            }
        }
    }
    /// A heading of its own, after a blank line.
    fn title(&mut self, text: &str) {
        let _ = writeln!(self.out);
        let _ = writeln!(self.out, "{}", self.style.heading(text));
    }
}

fn clip(name: &str) -> String {
    name.chars().take(COL - 1).collect()
}

fn names(case: &Case) -> [&str; 2] {
    [case.vehicles[0].name.as_str(), case.vehicles[1].name.as_str()]
}

/// The readable report of one reconstruction.
pub fn report(case: &Case, rec: &Reconstruction, style: Style) -> String {
    report_with(case, rec, style, None)
}

/// The readable report with what the command layer found about the pairs
/// that disagree (the inputs that would move them most), after the warnings.
pub fn report_with(
    case: &Case,
    rec: &Reconstruction,
    style: Style,
    agreement: Option<&crate::agreement::AgreementNotes>,
) -> String {
    report_full(case, rec, style, agreement, None)
}

/// [`report_with`] for a case read with its surveyed scenes: after the
/// paired outputs, the pair "spin analysis vs simulation" (issue 18) of
/// each vehicle with a surveyed rest (nothing more when none has one).
pub fn report_surveyed(
    case: &Case,
    rec: &Reconstruction,
    style: Style,
    agreement: Option<&crate::agreement::AgreementNotes>,
    surveyed: &crate::svg::Surveyed,
) -> String {
    report_full(case, rec, style, agreement, Some(surveyed))
}

fn report_full(
    case: &Case,
    rec: &Reconstruction,
    style: Style,
    agreement: Option<&crate::agreement::AgreementNotes>,
    surveyed: Option<&crate::svg::Surveyed>,
) -> String {
    let o = Out(case.units);
    let mut t = Table {
        out: String::new(),
        style,
    };
    header(&mut t, case, rec);
    inputs(&mut t, case, o);
    derived(&mut t, case, o);
    for section in Section::RESULTS {
        results(&mut t, case, rec, o, section);
    }
    pairs(&mut t, rec, o);
    crate::recorder::text(&mut t.out, case, rec, style);
    if let Some(scenes) = surveyed {
        simulation_pairs(&mut t, case, rec, o, scenes);
    }
    if let Some(notes) = agreement {
        crate::agreement::combined_text(&mut t.out, notes, style);
    }
    warnings(&mut t, rec);
    if let Some(notes) = agreement {
        crate::agreement::text_section(&mut t.out, notes, style);
    }
    let note = format!(
        "{}; ground distances in {}.",
        heading::EQUATIONS_NOTE,
        o.distance_symbol()
    );
    let _ = writeln!(t.out, "\n{}", style.dim(&note));
    t.out
}

/// The title, the mode and the units.
fn header(t: &mut Table, case: &Case, rec: &Reconstruction) {
    let title = crate::svg::title_of_case(case);
    let _ = writeln!(t.out, "{}", t.style.heading(&format!("CRASH reconstruction — {title}")));
    let _ = writeln!(
        t.out,
        "  mode: {}; units: {}",
        crate::quantities::mode_text(rec.mode),
        crate::quantities::units_text(case.units)
    );
}

/// The inputs, echoed with their units.
fn inputs(t: &mut Table, case: &Case, o: Out) {
    use crate::inputs::{corner, damage, motion, runout, vehicle, Lists};
    t.heading(heading::INPUTS, Some(names(case)));
    let rows = [
        vehicle(case, o),
        motion(case, o),
        runout(case, o),
        damage(case, o, Lists::Short),
        corner(case, o, Lists::Short),
    ];
    for r in rows.into_iter().flatten() {
        t.row(r.label, r.eq, r.values);
    }
}

/// Inputs derived from what the case gave, with where each came from.
fn derived(t: &mut Table, case: &Case, o: Out) {
    if case.derived.is_empty() {
        return;
    }
    t.heading(heading::DERIVED, None);
    for d in &case.derived {
        let who = d.vehicle.map(|i| names(case)[i]).unwrap_or("case");
        let _ = writeln!(
            t.out,
            "  {:<16}{}{:>COL$}  {}",
            clip(who),
            pad(&d.quantity, LABEL - 8),
            crate::inputs::derived_value(o, d),
            t.style.dim(&d.source)
        );
    }
}

/// One section of the results, from the field lists, with the rows that
/// are not fields first.
fn results(t: &mut Table, case: &Case, rec: &Reconstruction, o: Out, section: Section) {
    let (sep, site, v) = (&rec.separation, &rec.site.vehicles, &rec.damage.vehicles);
    t.heading(section.title(), Some(names(case)));
    match section {
        Section::Separation => t.row(input::RUNOUT_METHOD, "", [0, 1].map(|i| runout_method(&sep[i]))),
        Section::Momentum => t.row(input::PDOF_CLOCK, "2.3", [0, 1].map(|i| pdof_text(site[i].pdof))),
        Section::Damage => {
            t.row(input::PDOF_USED, "", [0, 1].map(|i| pdof_text(v[i].pdof)));
            if v.iter().any(|x| x.reconstructed_crush.is_some()) {
                let crush = |x: &DamageVehicle| {
                    (x.reconstructed_crush.as_ref()).map_or("—".into(), |c| crate::inputs::short_list(o, c))
                };
                t.row(input::RECONSTRUCTED_CRUSH, "3.5", [crush(&v[0]), crush(&v[1])]);
            }
            t.row(input::PDOF_SOURCE, "", [0, 1].map(|i| pdof_source(&v[i])));
        }
        Section::None => {}
    }
    for field in VEHICLE.iter().filter(|f| f.section == section) {
        let d = decimals(field.dim, o.0);
        t.row(
            field.label,
            field.eq,
            [0, 1].map(|i| show(o.field(field, field.value(rec, i)), d, o.display(field.dim))),
        );
    }
    for field in CASE.iter().filter(|f| f.section == section) {
        let value = show(
            o.field(field, field.value(rec)),
            decimals(field.dim, o.0),
            o.display(field.dim),
        );
        t.single(field.label, field.eq, value);
    }
}

/// The paired outputs: each quantity from the site and from the damage data.
fn pairs(t: &mut Table, rec: &Reconstruction, o: Out) {
    let _ = writeln!(t.out);
    let head = format!(
        "{:<40}{:>22}{:>22}{:>14}",
        heading::PAIRS,
        "site (eq.)",
        "damage (eq.)",
        "difference"
    );
    let _ = writeln!(t.out, "{}", t.style.heading(&head));
    for p in rec.pairs() {
        let conv = |x: Option<f64>| x.map(|x| o.dim(x, p.dimension));
        let (d, unit) = (decimals(p.dimension, o.0), o.display(p.dimension));
        let _ = writeln!(
            t.out,
            "  {}{:>22}{:>22}{:>14}",
            pad(&crash_outputs::pair_quantity(p.kind, p.vehicle), 38),
            format!("{} ({})", show(conv(p.site), d, unit), p.site_equation),
            format!("{} ({})", show(conv(p.damage), d, unit), p.damage_equation),
            show(conv(p.difference()), d, "")
        );
    }
}

/// The pair "spin analysis vs simulation": each vehicle's U_s and ψ̇_s
/// from 1.6 against those the run-out simulation needs to reach the
/// surveyed rest (docs/simulation.md, "The pair").
fn simulation_pairs(t: &mut Table, case: &Case, rec: &Reconstruction, o: Out, scenes: &crate::svg::Surveyed) {
    if scenes.iter().all(Option::is_none) {
        return;
    }
    let check = crash_core::simulate::case::simulation_pairs(case, rec, scenes);
    let (rows, not_judged) = crash_outputs::simulation::rows(o, &check);
    let residuals = crash_core::simulate::case::forward_residuals(case, rec, scenes);
    if rows.is_empty() && not_judged.is_empty() && residuals.iter().all(|(_, r)| r.is_err()) {
        return;
    }
    let _ = writeln!(t.out);
    let head = format!(
        "{:<40}{:>22}{:>14}{:>14}",
        "Spin analysis vs simulation to the surveyed rest", "spin (eq.)", "simulation", "difference"
    );
    let _ = writeln!(t.out, "{}", t.style.heading(&head));
    for (r, p) in rows.iter().zip(&check.pairs) {
        let dim = p.quantity.dimension();
        let (d, unit) = (decimals(dim, o.0), o.display(dim));
        let _ = writeln!(
            t.out,
            "  {}{:>22}{:>14}{:>14}{:>10}",
            pad(&r.quantity, 38),
            format!("{} ({})", show(Some(r.spin), d, unit), r.spin_equation),
            show(Some(r.simulation), d, unit),
            format!("{} ± {}", show(Some(r.difference), d, ""), show(Some(r.limit), d, "")),
            if r.disagrees { "disagree" } else { "agree" }
        );
    }
    for n in &not_judged {
        let _ = writeln!(t.out, "  not judged: {}", n.reason);
    }
    for (i, r) in &residuals {
        if let Ok(r) = r {
            let _ = writeln!(
                t.out,
                "  {}: simulated from the reconstruction's separation state, {}",
                case.vehicles[*i].name,
                residual_words(o, r)
            );
        }
    }
    let _ = writeln!(
        t.out,
        "  {}",
        t.style
            .dim("(± is k σ: both models' priors and the survey's spread; docs/simulation.md)")
    );
}

/// The forward residual in words: "rest 7.20 ft from the surveyed rest,
/// heading +24.0°; end of rotation 3.10 ft, heading +5.0°".
pub(crate) fn residual_words(o: Out, r: &crash_core::simulate::case::Residual) -> String {
    let d = decimals(Dimension::Length, o.0) + 1;
    let ground = |m: f64| format!("{:.d$} {}", o.distance(m), o.distance_symbol());
    let mut words = format!(
        "rest {} from the surveyed rest, heading {:+.1}°{}",
        ground(r.rest_distance),
        r.rest_heading.to_degrees(),
        if r.stopped {
            ""
        } else {
            " (not at rest: the time limit)"
        }
    );
    if let Some((_, distance, heading)) = r.end_of_rotation {
        let _ = write!(
            words,
            "; end of rotation {} from the surveyed, heading {:+.1}°",
            ground(distance),
            heading.to_degrees()
        );
    }
    words
}

fn warnings(t: &mut Table, rec: &Reconstruction) {
    if rec.warnings.is_empty() {
        t.title(heading::NO_WARNINGS);
        return;
    }
    t.title(&format!("{} ({})", heading::WARNINGS, rec.warnings.len()));
    for w in &rec.warnings {
        let _ = writeln!(t.out, "  {} {}", t.style.warn(&format!("[{}]", w.code)), w.message);
    }
}

fn runout_method(v: &Separation) -> String {
    v.runout
        .map(|r| format!("{:?}", r.method).to_lowercase())
        .unwrap_or("—".into())
}

fn pdof_source(v: &DamageVehicle) -> String {
    v.pdof_source
        .map(|p| crate::quantities::pdof_source_short(p).to_string())
        .unwrap_or("—".into())
}

fn pdof_text(p: Option<f64>) -> String {
    match p {
        Some(p) => format!("{:.0}° ({})", p.to_degrees(), crate::quantities::clock_words(p)),
        None => "—".into(),
    }
}
