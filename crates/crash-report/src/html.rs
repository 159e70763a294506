//! The HTML report: one self-contained file (styles and diagrams inline, no
//! script, no font or image fetched, no URL at all) that reads on screen and
//! prints to PDF with each section on its own page. It holds the inputs
//! with where each came from, every output with its equation written out
//! (given, formula, substitution, result: [`crate::explain`]), the diagrams
//! ([`crate::svg`]), the paired outputs with how well each pair agrees, the
//! warnings explained ([`crate::warnings`]), a section for the Monte Carlo
//! when the case has uncertain inputs, and what is needed to reproduce it.

use crate::explain::{steps, Step};
use crate::quantities::{heading, input, mode_text, Section, CASE, VEHICLE};
use crate::svg::{agreement_bar, histogram, inline_svg, tornado, Plot, Surveyed};
use crate::text::{decimals, show};
use crash_core::case::{Case, Mode};
use crash_core::reconstruct::Reconstruction;
use crash_core::uncertain::{Distribution, Target};
use crash_core::units::{Dimension, LengthKind};
use crash_outputs::Out;
use std::fmt::Write;

/// What the report shows besides the case and its reconstruction: the
/// record of the run and the Monte Carlo's results. Plain data, so that
/// whoever runs the sampler can fill it; everything is optional and the
/// default is empty.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ReportExtras {
    /// The date (and time) of the run, as the caller wants it printed; the
    /// report never reads the clock, so that the same inputs give the same file.
    pub date: Option<String>,
    /// The Monte Carlo seed, when there was a run.
    pub seed: Option<u64>,
    /// The number of Monte Carlo samples.
    pub samples: Option<u64>,
    /// The command that produced the report, e.g. `crash report case.toml`.
    pub command: Option<String>,
    /// One histogram per output.
    pub histograms: Vec<Histogram>,
    /// One tornado chart per output.
    pub tornado: Vec<Tornado>,
    /// The Monte Carlo's statistics per output, as the sampler computed
    /// them from every sample; an output with a histogram and no summary
    /// here is summarised from its histogram's bins (marked so).
    pub summaries: Vec<Summary>,
    /// Surveyed scene positions per vehicle, when the caller has them (the
    /// case holds only what was reduced from them); `[None, None]` draws the
    /// scene from the courses and distances.
    pub scene: Surveyed,
    /// The pairs judged with the inputs' spread and the inputs that would
    /// move those that disagree (crash-mc computes them); `None`: the pairs
    /// are judged against the branches' model errors alone, without drivers.
    pub agreement: Option<crate::agreement::AgreementNotes>,
}

/// The distribution of one output from the Monte Carlo, in case units.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Histogram {
    /// The output's label, e.g. "U_o, impact speed, vehicle 1".
    pub output: String,
    /// Its unit, e.g. "mph" ("" for a pure number).
    pub unit: String,
    /// Bin edges, one more than the counts, increasing.
    pub edges: Vec<f64>,
    /// Samples per bin.
    pub counts: Vec<u64>,
}

/// The statistics of one output from the Monte Carlo, in case units.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Summary {
    /// The output, named as its [`Histogram`] is.
    pub output: String,
    pub mean: f64,
    pub sd: f64,
    /// The 2.5 %, 50 % and 97.5 % percentiles.
    pub percentiles: [f64; 3],
}

impl Summary {
    /// The sampler's own statistics of an output (every sample, not the bins).
    pub fn of(o: &crash_mc::stats::OutputSummary) -> Option<Summary> {
        let p = |x: f64| o.percentile(x).map(|p| p.value);
        Some(Summary {
            output: o.name.clone(),
            mean: o.mean?,
            sd: o.sd?,
            percentiles: [p(2.5)?, p(50.0)?, p(97.5)?],
        })
    }

    /// The statistics read from a histogram's bins: each bin's samples at
    /// its centre for the mean and sd, the percentiles interpolated
    /// linearly within their bin (so good to a bin width).
    pub fn from_histogram(h: &Histogram) -> Option<Summary> {
        let bins = h.counts.len().min(h.edges.len().saturating_sub(1));
        let n: u64 = h.counts[..bins].iter().sum();
        if n == 0 {
            return None;
        }
        let nf = n as f64;
        let centre = |k: usize| 0.5 * (h.edges[k] + h.edges[k + 1]);
        let mean = (0..bins).map(|k| h.counts[k] as f64 * centre(k)).sum::<f64>() / nf;
        let var = (0..bins)
            .map(|k| h.counts[k] as f64 * (centre(k) - mean).powi(2))
            .sum::<f64>()
            / (nf - 1.0).max(1.0);
        let quantile = |q: f64| {
            let target = q * nf;
            let mut below = 0.0;
            for k in 0..bins {
                let c = h.counts[k] as f64;
                if c > 0.0 && below + c >= target {
                    let f = ((target - below) / c).clamp(0.0, 1.0);
                    return h.edges[k] + f * (h.edges[k + 1] - h.edges[k]);
                }
                below += c;
            }
            h.edges[bins]
        };
        Some(Summary {
            output: h.output.clone(),
            mean,
            sd: var.sqrt(),
            percentiles: [quantile(0.025), quantile(0.5), quantile(0.975)],
        })
    }
}

/// Which inputs one output is sensitive to.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Tornado {
    /// The output's label.
    pub output: String,
    /// Each input's share of the output's variance (0 to 1).
    pub bars: Vec<TornadoBar>,
}

/// One input's share of an output's variance.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TornadoBar {
    /// The input, e.g. "vehicle[1].trajectory.friction".
    pub input: String,
    /// Its share of the variance, 0 to 1.
    pub share: f64,
}

/// The section headings of the report, in order (the table of contents).
pub const SECTIONS: &[(&str, &str)] = &[
    ("inputs", heading::INPUTS),
    ("scene", "Scene"),
    ("results", "Results"),
    ("calculation", "Calculation"),
    ("momentum", "Momentum diagram"),
    ("crush", "Crush profiles"),
    ("pairs", heading::PAIRS),
    // Only when a vehicle has an event data recorder (issue 12).
    ("recorder", crate::recorder::HEADING),
    ("warnings", heading::WARNINGS),
    ("uncertainty", "Uncertainty"),
    ("record", "Record"),
];

fn esc(s: &str) -> String {
    crate::svg::esc(s)
}

/// SHA-256 of the case file's text, in hex.
pub fn case_hash(case_text: &str) -> String {
    use sha2::{Digest, Sha256};
    Sha256::digest(case_text.as_bytes())
        .iter()
        .map(|b| format!("{b:02x}"))
        .collect()
}

/// The mode the case is not in: the other reconstruction of a report in
/// both modes.
pub fn other_mode(mode: Mode) -> Mode {
    match mode {
        Mode::Revised => Mode::Crash3,
        Mode::Crash3 => Mode::Revised,
    }
}

/// The whole report as one HTML document.
///
/// `case_text` is the case file as read (its SHA-256 is printed);
/// `both_modes` is the reconstruction in the other mode, when the
/// calculation should be shown in both.
pub fn html_report(
    case: &Case,
    case_text: &str,
    rec: &Reconstruction,
    both_modes: Option<&Reconstruction>,
    extras: &ReportExtras,
) -> String {
    let r = Report {
        case,
        rec,
        other: both_modes,
        extras,
        o: Out(case.units),
    };
    let mut s = String::new();
    let title = crate::svg::title_of_case(case);
    let _ = write!(
        s,
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n<meta name=\"viewport\" content=\"width=device-width, initial-scale=1\">\n<title>CRASH reconstruction — {}</title>\n<style>\n{STYLE}</style>\n</head>\n<body>\n",
        esc(title)
    );
    r.header(&mut s, case_text);
    r.contents(&mut s);
    r.inputs(&mut s);
    r.scene(&mut s);
    r.results(&mut s);
    r.calculation(&mut s);
    r.momentum(&mut s);
    r.crush(&mut s);
    r.pairs(&mut s);
    s.push_str(&crate::recorder::html(r.case, r.rec));
    r.warnings(&mut s);
    r.uncertainty(&mut s);
    r.record(&mut s, case_text);
    s.push_str("</body>\n</html>\n");
    s
}

/// Inline styles: screen and print (A4, a page per section).
const STYLE: &str = r#"body { font-family: "Helvetica Neue", Helvetica, Arial, sans-serif; color: #222; margin: 0 auto; max-width: 1100px; padding: 0 18px 40px; line-height: 1.35; font-size: 14px; }
h1 { font-size: 22px; margin: 22px 0 6px; }
h2 { font-size: 18px; border-bottom: 2px solid #1f5fa8; padding-bottom: 3px; margin: 28px 0 10px; }
h3 { font-size: 15px; margin: 18px 0 6px; }
p.lead, p.note { color: #555; margin: 4px 0 10px; }
table { border-collapse: collapse; margin: 6px 0 14px; font-size: 13px; }
th, td { border-bottom: 1px solid #ddd; padding: 3px 8px; text-align: left; vertical-align: top; }
th { background: #f3f5f8; font-weight: 600; }
td.num { text-align: right; white-space: nowrap; font-variant-numeric: tabular-nums; }
td.eq, th.eq { color: #555; white-space: nowrap; }
table.meta td { border: none; padding: 1px 10px 1px 0; }
table.meta td:first-child { color: #555; }
code, .mono { font-family: "DejaVu Sans Mono", Menlo, Consolas, monospace; font-size: 12px; }
table.steps { width: 100%; table-layout: fixed; }
table.steps td { word-wrap: break-word; overflow-wrap: anywhere; }
table.steps td.res { text-align: right; font-variant-numeric: tabular-nums; }
table.steps col.eq { width: 46px; } table.steps col.q { width: 16%; } table.steps col.f { width: 26%; } table.steps col.r { width: 13%; }
table.steps td.sub { font-family: "DejaVu Sans Mono", Menlo, Consolas, monospace; font-size: 11.5px; }
table.steps tr.note td { border-bottom: 1px solid #ddd; color: #666; font-size: 11.5px; padding-top: 0; }
table.steps tr.main td { border-bottom: none; }
.src { display: inline-block; font-size: 10.5px; padding: 0 4px; margin-left: 4px; border-radius: 3px; border: 1px solid #bbb; color: #444; }
.src.scene { background: #e3f0e3; border-color: #8bb88b; }
.src.table { background: #fdf0d5; border-color: #d8b56a; }
.src.runout { background: #e6eefa; border-color: #8aa6d6; }
.src.unc { background: #f3e3f3; border-color: #b58ab5; }
.code { font-family: "DejaVu Sans Mono", Menlo, Consolas, monospace; font-weight: 600; color: #8a5a00; white-space: nowrap; }
figure { margin: 8px 0 18px; }
figure svg { max-width: 100%; height: auto; }
figcaption { color: #555; font-size: 12.5px; }
nav ol { columns: 2; color: #1f5fa8; }
nav a { color: #1f5fa8; text-decoration: none; }
.warn { border-left: 4px solid #e0a000; padding: 4px 10px; margin: 8px 0; background: #fffaf0; }
.grid { display: flex; flex-wrap: wrap; gap: 12px; }
@page { size: A4; margin: 14mm 12mm; }
@media print {
  body { max-width: none; padding: 0; font-size: 11px; }
  nav { display: none; }
  section { break-before: page; page-break-before: always; }
  section:first-of-type { break-before: auto; page-break-before: auto; }
  table, figure, .warn, tr { break-inside: avoid; page-break-inside: avoid; }
  h2, h3 { break-after: avoid; page-break-after: avoid; }
  * { -webkit-print-color-adjust: exact; print-color-adjust: exact; }
}
"#;

struct Report<'a> {
    case: &'a Case,
    rec: &'a Reconstruction,
    other: Option<&'a Reconstruction>,
    extras: &'a ReportExtras,
    o: Out,
}

/// Where an input came from, for its tag.
enum Source {
    Given,
    Derived(&'static str, &'static str),
}

impl Report<'_> {
    fn names(&self) -> [&str; 2] {
        [&self.case.vehicles[0].name, &self.case.vehicles[1].name]
    }

    fn val(&self, si: f64, dim: Dimension) -> String {
        show(Some(self.o.dim(si, dim)), decimals(dim, self.o.0), self.o.display(dim))
    }

    fn section(&self, s: &mut String, id: &str) {
        let name = SECTIONS.iter().find(|(i, _)| *i == id).map_or(id, |(_, n)| n);
        let _ = write!(s, "<section id=\"{id}\">\n<h2>{}</h2>\n", esc(name));
    }

    fn header(&self, s: &mut String, case_text: &str) {
        let case = self.case;
        let title = crate::svg::title_of_case(case);
        let _ = writeln!(s, "<header>\n<h1>CRASH reconstruction — {}</h1>", esc(title));
        let _ = writeln!(
            s,
            "<p class=\"lead\">Two-vehicle collision reconstructed with CRASH as rederived by A. G. Fonda, \"CRASH Revisited\": the site data (run-out and momentum, eqs. 1–2) and the damage data (crush energy, eqs. 3–5) give every quantity twice; how well the pairs agree is what to read.</p>"
        );
        let _ = writeln!(s, "<table class=\"meta\">");
        let rows = [
            ("mode", mode_text(self.rec.mode).to_string()),
            ("units", crate::quantities::units_text(case.units).to_string()),
            ("program", format!("crash {}", env!("CARGO_PKG_VERSION"))),
            ("case file SHA-256", format!("<code>{}</code>", case_hash(case_text))),
            ("seed", self.extras.seed.map_or("—".into(), |x| x.to_string())),
            ("date", self.extras.date.as_deref().map_or("—".into(), esc)),
        ];
        for (k, v) in rows {
            let _ = writeln!(s, "<tr><td>{k}</td><td>{v}</td></tr>");
        }
        let _ = writeln!(s, "</table>\n</header>");
    }

    fn contents(&self, s: &mut String) {
        let _ = writeln!(s, "<nav><ol>");
        for (id, name) in SECTIONS
            .iter()
            .filter(|(id, _)| *id != "uncertainty" || self.has_uncertainty())
            .filter(|(id, _)| *id != "recorder" || self.case.vehicles.iter().any(|v| v.recorder.is_some()))
        {
            let _ = writeln!(s, "<li><a href=\"#{id}\">{}</a></li>", esc(name));
        }
        let _ = writeln!(s, "</ol></nav>");
    }

    /// The source of vehicle i's input `label`: given, or derived (and how).
    fn source(&self, i: usize, label: &str) -> Source {
        let derived = self
            .case
            .derived
            .iter()
            .find(|d| d.vehicle == Some(i) && d.quantity == label);
        match derived {
            None => Source::Given,
            Some(_) => {
                let (class, word) = if label.contains("stiffness") {
                    ("table", "stiffness data")
                } else if [input::FRICTION, input::BRAKING].contains(&label) {
                    ("runout", "run-out surfaces")
                } else {
                    ("scene", "scene data")
                };
                Source::Derived(class, word)
            }
        }
    }

    /// The uncertainty of vehicle i's input `label`, in case units.
    fn uncertainty_of(&self, i: usize, label: &str) -> Option<String> {
        self.case
            .uncertain
            .iter()
            .filter(|u| u.target.index() == Some(i) && target_label(u.target) == Some(label))
            .map(|u| distribution_text(self.o, u.distribution, u.dimension, u.kind))
            .next()
    }

    fn input_row(&self, s: &mut String, label: &str, eq: &str, values: [String; 2]) {
        let mut cells = String::new();
        for (i, v) in values.iter().enumerate() {
            let tag = if v == "—" {
                String::new()
            } else {
                match self.source(i, label) {
                    Source::Given => "<span class=\"src\">measured</span>".to_string(),
                    Source::Derived(class, word) => format!("<span class=\"src {class}\">{word}</span>"),
                }
            };
            let unc = self
                .uncertainty_of(i, label)
                .map(|u| format!("<span class=\"src unc\">{}</span>", esc(&u)))
                .unwrap_or_default();
            let _ = write!(cells, "<td class=\"num\">{}{tag}{unc}</td>", esc(v));
        }
        let _ = writeln!(
            s,
            "<tr><td>{}</td><td class=\"eq\">{}</td>{cells}</tr>",
            esc(label),
            if eq.is_empty() {
                String::new()
            } else {
                format!("({eq})")
            }
        );
    }

    fn inputs(&self, s: &mut String) {
        self.section(s, "inputs");
        let _ = writeln!(
            s,
            "<p class=\"note\">Tags: <span class=\"src\">measured</span> given in the case; <span class=\"src scene\">scene data</span> derived from the scene positions; <span class=\"src runout\">run-out surfaces</span> derived from the surfaces, grade or wheel states; <span class=\"src table\">stiffness data</span> looked up in a stiffness table or derived from a barrier line; <span class=\"src unc\">±</span> the uncertainty given. The derivations follow the table.</p>"
        );
        self.input_table(s);
        self.derived(s);
        self.uncertain_inputs(s);
        self.readings(s);
        let _ = writeln!(s, "</section>");
    }

    /// Every input of both vehicles, tagged with where it came from.
    fn input_table(&self, s: &mut String) {
        use crate::inputs::{corner, damage, motion, runout, vehicle, Lists, Row};
        let (case, o) = (self.case, self.o);
        let [n1, n2] = self.names();
        let _ = writeln!(
            s,
            "<table>\n<tr><th>quantity</th><th class=\"eq\">eq.</th><th>{}</th><th>{}</th></tr>",
            esc(n1),
            esc(n2)
        );
        let both = |label, f: &dyn Fn(&crash_core::case::Vehicle) -> String| Row {
            label,
            eq: "",
            values: [f(&case.vehicles[0]), f(&case.vehicles[1])],
        };
        let outline = [
            both("length × width", &|v| {
                format!(
                    "{} × {}",
                    self.val(v.body.length, Dimension::Length),
                    self.val(v.body.width, Dimension::Length)
                )
            }),
            both("front overhang", &|v| {
                self.val(v.body.front_overhang, Dimension::Length)
            }),
        ];
        let rows = [
            vehicle(case, o),
            outline.into(),
            motion(case, o),
            runout(case, o),
            damage(case, o, Lists::Full),
            corner(case, o, Lists::Full),
        ];
        for r in rows.into_iter().flatten() {
            self.input_row(s, r.label, r.eq, r.values);
        }
        for (i, v) in case.vehicles.iter().enumerate() {
            if v.stopped || v.fixed {
                let what = if v.fixed {
                    "a fixed object (barrier)"
                } else {
                    "stopped at impact"
                };
                let _ = writeln!(s, "<tr><td colspan=\"4\">{} is {what}.</td></tr>", esc(self.names()[i]));
            }
        }
        if case.together {
            let _ = writeln!(
                s,
                "<tr><td colspan=\"4\">The vehicles did not separate: one combined run-out.</td></tr>"
            );
        }
        let _ = writeln!(s, "</table>");
    }

    /// The inputs derived from what the case gave, with where each came from.
    fn derived(&self, s: &mut String) {
        if self.case.derived.is_empty() {
            return;
        }
        let _ = writeln!(
            s,
            "<h3>{}</h3>\n<table>\n<tr><th>vehicle</th><th>quantity</th><th>value</th><th>from</th></tr>",
            heading::DERIVED
        );
        for d in &self.case.derived {
            let who = d.vehicle.map_or("case", |i| self.names()[i]);
            let _ = writeln!(
                s,
                "<tr><td>{}</td><td>{}</td><td class=\"num\">{}</td><td>{}</td></tr>",
                esc(who),
                esc(&d.quantity),
                esc(&crate::inputs::derived_value(self.o, d)),
                esc(&d.source)
            );
        }
        let _ = writeln!(s, "</table>");
    }

    /// The inputs given with a distribution.
    fn uncertain_inputs(&self, s: &mut String) {
        let o = self.o;
        if self.case.uncertain.is_empty() {
            return;
        }
        let _ = writeln!(
            s,
            "<h3>Uncertain inputs</h3>\n<table>\n<tr><th>input</th><th>nominal</th><th>distribution</th></tr>"
        );
        for u in &self.case.uncertain {
            let nominal = show(
                Some(o.0.from_si(u.nominal, u.dimension, u.kind)),
                decimals(u.dimension, o.0),
                unit_of(o, u.dimension, u.kind),
            );
            let _ = writeln!(
                s,
                "<tr><td><code>{}</code></td><td class=\"num\">{}</td><td>{}</td></tr>",
                esc(&u.path),
                esc(&nominal),
                esc(&distribution_text(o, u.distribution, u.dimension, u.kind))
            );
        }
        let _ = writeln!(s, "</table>");
    }

    /// How the paper's open readings and the options were taken.
    fn readings(&self, s: &mut String) {
        use crash_core::case::{LeverArm, Oblique, ReboundFactor};
        let opts = &self.case.options;
        let crash3 = self.rec.mode == Mode::Crash3;
        let _ = writeln!(
            s,
            "<h3>Readings and options</h3>\n<table>\n<tr><td>rebound factor (4.3b)</td><td>{}</td></tr>\n<tr><td>oblique crush</td><td>{}</td></tr>\n<tr><td>lever arm of the tyre forces (1.4)</td><td>{}</td></tr>\n<tr><td>intervehicle friction μ_v</td><td>{}</td></tr>\n<tr><td>ρ* limit (1.9)</td><td>{}</td></tr>\n<tr><td>restitution ε</td><td>{}</td></tr>\n</table>",
            match (crash3, opts.rebound_factor) {
                (true, _) | (false, ReboundFactor::Barrier) => "(1 + ε)², the barrier-data reading",
                (false, ReboundFactor::Full) => "(1 + ε)²/(1 − ε²), the full reading",
            },
            if crash3 || opts.oblique == Oblique::Factor {
                "CRASH3's factor 1 + tan² α on the crush as measured"
            } else {
                "converted to the force direction (3.2c,d)"
            },
            match opts.lever_arm {
                LeverArm::Mean => const { crate::formulas::get("LEVER_ARM_MEAN").text },
                LeverArm::Geometric => const { crate::formulas::get("LEVER_ARM_GEOMETRIC").text },
            },
            opts.vehicle_friction,
            if crash3 {
                format!("held at {}", crash_core::spin::CRASH3_RHO_LOCK)
            } else {
                format!("{:.2}", opts.rho_cap)
            },
            match (crash3, opts.restitution) {
                (true, _) => "0 (CRASH3)".to_string(),
                (false, Some(e)) => format!("{e} (given)"),
                (false, None) => "from the crush (3.4)".to_string(),
            }
        );
    }

    fn figure(&self, s: &mut String, which: Plot, caption: &str) {
        let svg = inline_svg(self.case, self.rec, which, &self.extras.scene);
        let _ = writeln!(s, "<figure>\n{svg}<figcaption>{}</figcaption>\n</figure>", esc(caption));
    }

    fn scene(&self, s: &mut String) {
        self.section(s, "scene");
        let surveyed = self.extras.scene.iter().any(|x| x.is_some());
        self.figure(
            s,
            Plot::Scene,
            if surveyed {
                "The vehicles at impact and at rest as surveyed, with the paths between."
            } else {
                "The impact configuration from the approach courses with the crush centroids meeting, the approach and separation velocities, and each run-out drawn straight along its separation course."
            },
        );
        let _ = writeln!(s, "</section>");
    }

    fn results(&self, s: &mut String) {
        let (sep, site, v) = (&self.rec.separation, &self.rec.site.vehicles, &self.rec.damage.vehicles);
        let o = self.o;
        self.section(s, "results");
        let _ = writeln!(
            s,
            "<p class=\"note\">The readable report's results, with the paper's equation numbers; the next section writes each one out.</p>"
        );
        let [n1, n2] = self.names();
        for section in Section::RESULTS {
            let _ = writeln!(
                s,
                "<h3>{}</h3>\n<table>\n<tr><th>quantity</th><th class=\"eq\">eq.</th><th>{}</th><th>{}</th></tr>",
                esc(section.title()),
                esc(n1),
                esc(n2)
            );
            let row = |s: &mut String, label: &str, eq: &str, a: String, b: String| {
                let eq = if eq.is_empty() {
                    String::new()
                } else {
                    format!("({eq})")
                };
                let _ = writeln!(
                    s,
                    "<tr><td>{}</td><td class=\"eq\">{eq}</td><td class=\"num\">{}</td><td class=\"num\">{}</td></tr>",
                    esc(label.trim()),
                    esc(&a),
                    esc(&b)
                );
            };
            let pdof = |p: Option<f64>| {
                p.map_or("—".to_string(), |p| {
                    format!("{:.0}° ({})", p.to_degrees(), crate::quantities::clock_words(p))
                })
            };
            match section {
                Section::Separation => {
                    let m = |i: usize| {
                        sep[i]
                            .runout
                            .map_or("—".into(), |r| format!("{:?}", r.method).to_lowercase())
                    };
                    row(s, input::RUNOUT_METHOD, "", m(0), m(1));
                }
                Section::Momentum => row(s, input::PDOF_CLOCK, "2.3", pdof(site[0].pdof), pdof(site[1].pdof)),
                Section::Damage => {
                    row(s, input::PDOF_USED, "", pdof(v[0].pdof), pdof(v[1].pdof));
                    let src = |i: usize| {
                        v[i].pdof_source
                            .map_or("—".into(), |p| crate::quantities::pdof_source_short(p).to_string())
                    };
                    row(s, input::PDOF_SOURCE, "", src(0), src(1));
                }
                Section::None => {}
            }
            for field in VEHICLE.iter().filter(|f| f.section == section) {
                let d = decimals(field.dim, o.0);
                let [a, b] = [0, 1].map(|i| show(o.field(field, field.value(self.rec, i)), d, o.display(field.dim)));
                row(s, field.label, field.eq, a, b);
            }
            for field in CASE.iter().filter(|f| f.section == section) {
                let value = show(
                    o.field(field, field.value(self.rec)),
                    decimals(field.dim, o.0),
                    o.display(field.dim),
                );
                let _ = writeln!(
                    s,
                    "<tr><td>{}</td><td class=\"eq\">({})</td><td class=\"num\" colspan=\"2\">{}</td></tr>",
                    esc(field.label),
                    esc(field.eq),
                    esc(&value)
                );
            }
            let _ = writeln!(s, "</table>");
        }
        let _ = writeln!(s, "</section>");
    }

    fn steps_table(&self, s: &mut String, list: &[Step]) {
        let _ = writeln!(
            s,
            "<table class=\"steps\">\n<colgroup><col class=\"eq\"><col class=\"q\"><col class=\"f\"><col class=\"s\"><col class=\"r\"></colgroup>\n<tr><th>eq.</th><th>quantity</th><th>formula</th><th>substitution</th><th>result</th></tr>"
        );
        for st in list {
            let sub = if st.substitution.is_empty() {
                "—".to_string()
            } else {
                format!("= {}", esc(&st.substitution))
            };
            let _ = writeln!(
                s,
                "<tr class=\"main\"><td class=\"eq\">{}</td><td>{}</td><td>{}</td><td class=\"sub\">{sub}</td><td class=\"res\"><b>{}</b></td></tr>",
                if st.eq.is_empty() { "—" } else { st.eq },
                esc(&st.quantity),
                esc(&st.formula),
                esc(&st.result)
            );
            let _ = writeln!(
                s,
                "<tr class=\"note\"><td></td><td colspan=\"4\">{}</td></tr>",
                esc(&st.note)
            );
        }
        let _ = writeln!(s, "</table>");
    }

    /// The reconstructions shown: this mode's, then the other mode's when given.
    fn modes(&self) -> impl Iterator<Item = &Reconstruction> + '_ {
        std::iter::once(self.rec).chain(self.other)
    }

    /// A mode's heading, when both modes are shown.
    fn mode_heading(&self, s: &mut String, rec: &Reconstruction) {
        if self.other.is_some() {
            let _ = writeln!(s, "<h3>{}</h3>", esc(mode_text(rec.mode)));
        }
    }

    fn calculation(&self, s: &mut String) {
        self.section(s, "calculation");
        let _ = writeln!(
            s,
            "<p class=\"note\">Each output: the formula in the paper's symbols, the case's values put in (in the case's units, conversions written as numbers, earlier results carried to four figures), and the result as the program found it. Angles marked ° are degrees.</p>"
        );
        for rec in self.modes() {
            self.mode_heading(s, rec);
            let list = steps(self.case, rec);
            if list.is_empty() {
                let _ = writeln!(s, "<p>Nothing could be computed: see the warnings.</p>");
            } else {
                self.steps_table(s, &list);
            }
        }
        let _ = writeln!(s, "</section>");
    }

    fn momentum(&self, s: &mut String) {
        self.section(s, "momentum");
        self.figure(
            s,
            Plot::Momentum,
            "Momentum at impact and at separation normalised to vehicle 1's mass (the paper's Figure 1c); the speed change I→S lies along the principal force. Clock faces: where the force comes from, 12 dead ahead.",
        );
        let _ = writeln!(s, "</section>");
    }

    fn crush(&self, s: &mut String) {
        self.section(s, "crush");
        for (i, v) in self.case.vehicles.iter().enumerate() {
            if v.fixed {
                continue;
            }
            let _ = writeln!(s, "<h3>{} {}</h3>", i + 1, esc(&v.name));
            self.figure(
                s,
                Plot::Crush(i),
                "The crush as measured from the undamaged surface, its centroid, the force line through it along the force direction used by the damage branch, and its offset h from the mass centre (4.5a).",
            );
        }
        let _ = writeln!(s, "</section>");
    }

    /// How the pairs were judged: as passed, or against the model errors alone.
    fn agreement(&self) -> std::borrow::Cow<'_, crate::agreement::AgreementNotes> {
        match &self.extras.agreement {
            Some(n) => std::borrow::Cow::Borrowed(n),
            None => std::borrow::Cow::Owned(crate::agreement::AgreementNotes::of(self.case, self.rec)),
        }
    }

    fn pairs(&self, s: &mut String) {
        let o = self.o;
        let notes = self.agreement();
        self.section(s, "pairs");
        let _ = writeln!(
            s,
            "<p class=\"note\">Each quantity from the site data and from the damage data, independently. A pair disagrees when its difference exceeds the tolerance, {} σ of the two branches' model errors{} (docs/output.md, warning <span class=\"code\">pairs_disagree</span>). The bar is the difference over the tolerance: green under half of it, amber within it, red beyond; full at 1.5 × the tolerance.</p>",
            crate::agreement::short(notes.sigmas),
            if notes.basis == crate::agreement::Basis::Stated {
                " and the spread of the case's uncertain inputs"
            } else {
                ""
            }
        );
        let _ = writeln!(
            s,
            "<table>\n<tr><th>quantity</th><th>site</th><th class=\"eq\">eq.</th><th>damage</th><th class=\"eq\">eq.</th><th>difference</th><th>tolerance</th><th>agreement</th></tr>"
        );
        for p in self.rec.pairs() {
            let quantity = crash_outputs::pair_quantity(p.kind, p.vehicle);
            let conv = |x: Option<f64>| x.map(|x| o.dim(x, p.dimension));
            let (d, unit) = (decimals(p.dimension, o.0), o.display(p.dimension));
            let judged = notes.pairs.iter().find(|n| n.quantity == quantity).map(|n| &n.verdict);
            let ratio = judged.map(|n| {
                if n.limit > 0.0 {
                    n.difference.abs() / n.limit
                } else if n.difference.abs() > 0.0 {
                    f64::INFINITY
                } else {
                    0.0
                }
            });
            let tolerance = judged.map_or(String::new(), |n| {
                let si = o.0.to_si(n.limit, p.dimension, LengthKind::Vehicle);
                format!("±{}", show(Some(o.dim(si, p.dimension)), d, unit))
            });
            let verdict = judged.map_or(String::new(), |n| {
                format!(" {:.1} σ{}", n.z(), if n.disagrees { ", disagrees" } else { "" })
            });
            let _ = writeln!(
                s,
                "<tr><td>{}</td><td class=\"num\">{}</td><td class=\"eq\">({})</td><td class=\"num\">{}</td><td class=\"eq\">({})</td><td class=\"num\">{}</td><td class=\"num\">{}</td><td>{}{}</td></tr>",
                esc(&quantity),
                esc(&show(conv(p.site), d, unit)),
                esc(p.site_equation),
                esc(&show(conv(p.damage), d, unit)),
                esc(p.damage_equation),
                esc(&show(conv(p.difference()), d, unit)),
                esc(&tolerance),
                if ratio.is_some() { agreement_bar(ratio) } else { String::new() },
                esc(&verdict)
            );
        }
        let _ = writeln!(s, "</table>");
        self.simulation_pairs(s);
        self.combined(s);
        let _ = writeln!(s, "</section>");
    }

    /// The pair "spin analysis vs simulation" and the forward residuals, for
    /// a case with surveyed scenes (nothing without: issue 18).
    fn simulation_pairs(&self, s: &mut String) {
        let scenes = &self.extras.scene;
        if scenes.iter().all(Option::is_none) {
            return;
        }
        let o = self.o;
        let check = crash_core::simulate::case::simulation_pairs(self.case, self.rec, scenes);
        let (rows, not_judged) = crash_outputs::simulation::rows(o, &check);
        let residuals = crash_core::simulate::case::forward_residuals(self.case, self.rec, scenes);
        if rows.is_empty() && not_judged.is_empty() && residuals.iter().all(|(_, r)| r.is_err()) {
            return;
        }
        let _ = writeln!(
            s,
            "<h3>Spin analysis vs simulation to the surveyed rest</h3>\n<p class=\"note\">Each vehicle's separation speed and yaw rate from the spin analysis (1.6) against those the run-out simulation needs to reach the surveyed rest pose (docs/simulation.md). A row disagrees when its difference exceeds the tolerance, {} σ: σ is the root-sum-square of both models' priors and the survey's spread through the inverse's Jacobian (the scene's <span class=\"code\">survey_uncertainty</span>, else 0.15 m and 2°).</p>",
            crate::agreement::short(self.case.options.agreement.sigmas)
        );
        if !rows.is_empty() {
            let _ = writeln!(
                s,
                "<table>\n<tr><th>quantity</th><th>spin analysis</th><th class=\"eq\">eq.</th><th>simulation</th><th>difference</th><th>σ</th><th>of which survey</th><th>tolerance</th><th>agreement</th></tr>"
            );
        }
        for (r, p) in rows.iter().zip(&check.pairs) {
            let dim = p.quantity.dimension();
            let (d, unit) = (decimals(dim, o.0), o.display(dim));
            let v = |x: f64| format!("<td class=\"num\">{}</td>", esc(&show(Some(x), d, unit)));
            let of = |x: f64, of: f64| if of > 0.0 { x.abs() / of } else { f64::INFINITY };
            let mut row = format!("<tr><td>{}</td>", esc(&r.quantity));
            row += &v(r.spin);
            row += &format!("<td class=\"eq\">({})</td>", esc(r.spin_equation));
            for x in [r.simulation, r.difference, r.sigma] {
                row += &v(x);
            }
            row += &r.survey_sigma.map_or("<td class=\"num\">—</td>".into(), v);
            row += &v(r.limit).replacen('>', ">±", 1);
            let verdict = if r.disagrees { ", disagrees" } else { "" };
            let z = of(r.difference, r.sigma);
            row += &format!(
                "<td>{} {z:.1} σ{verdict}</td></tr>",
                agreement_bar(Some(of(r.difference, r.limit)))
            );
            let _ = writeln!(s, "{row}");
        }
        if !rows.is_empty() {
            let _ = writeln!(s, "</table>");
        }
        let mut notes: Vec<String> = not_judged
            .iter()
            .map(|n| format!("Not judged: {}.", n.reason))
            .collect();
        for (i, r) in &residuals {
            if let Ok(r) = r {
                notes.push(format!(
                    "{}, simulated from the reconstruction's separation state: {}.",
                    self.case.vehicles[*i].name,
                    crate::text::residual_words(o, r)
                ));
            }
        }
        if !notes.is_empty() {
            let _ = writeln!(s, "<ul>");
            for n in notes {
                let _ = writeln!(s, "<li>{}</li>", esc(&n));
            }
            let _ = writeln!(s, "</ul>");
        }
    }

    /// The combined best estimates (when the command layer computed them):
    /// each line of evidence weighted by its total variance (issue 15).
    fn combined(&self, s: &mut String) {
        let Some(notes) = &self.extras.agreement else { return };
        if notes.combined.is_empty() {
            return;
        }
        let _ = writeln!(
            s,
            "<h3>Combined estimates</h3>\n<p class=\"note\">Each line of evidence weighted by its total variance — its branch's model-error prior{} — with the covariance of shared inputs (docs/monte-carlo.md). The weight is the site branch's; the interval is ± 1.96 sd.</p>",
            if notes.combined_inputs_exact {
                " (the case states no uncertain input)"
            } else {
                " and the spread of the case's uncertain inputs"
            }
        );
        let _ = writeln!(
            s,
            "<table>\n<tr><th>quantity</th><th>site ± sd</th><th>damage ± sd</th><th>site weight</th><th>combined ± sd</th><th>95 %</th></tr>"
        );
        let n = crate::agreement::num;
        for c in &notes.combined {
            let _ = writeln!(
                s,
                "<tr><td>{}</td><td class=\"num\">{} ± {}</td><td class=\"num\">{} ± {}</td><td class=\"num\">{:.2}</td><td class=\"num\"><b>{} ± {}</b></td><td class=\"num\">{} – {} {}</td></tr>",
                esc(&c.quantity),
                n(c.site),
                n(c.site_sd),
                n(c.damage),
                n(c.damage_sd),
                c.site_weight,
                n(c.combined),
                n(c.sd),
                n(c.low95),
                n(c.high95),
                esc(c.unit)
            );
        }
        let _ = writeln!(s, "</table>");
    }

    fn warnings(&self, s: &mut String) {
        self.section(s, "warnings");
        for rec in self.modes() {
            self.mode_heading(s, rec);
            if rec.warnings.is_empty() {
                let _ = writeln!(s, "<p>{}.</p>", heading::NO_WARNINGS);
            }
            for w in &rec.warnings {
                let help = crate::warnings::help(w.code);
                let _ = writeln!(
                    s,
                    "<div class=\"warn\"><span class=\"code\">[{}]</span> {}",
                    esc(w.code.as_str()),
                    esc(&w.message)
                );
                if let Some(h) = help {
                    let _ = writeln!(
                        s,
                        "<br><b>What it means:</b> {}<br><b>What to check:</b> {}",
                        esc(h.meaning),
                        esc(h.check)
                    );
                }
                if w.code == crash_core::agreement::CODE && std::ptr::eq(rec, self.rec) {
                    self.drivers(s);
                }
                let _ = writeln!(s, "</div>");
            }
        }
        let _ = writeln!(s, "</section>");
    }

    /// For each pair that disagrees, the inputs that would move it most
    /// (when the command layer computed them), and the next step.
    fn drivers(&self, s: &mut String) {
        let Some(notes) = &self.extras.agreement else { return };
        if notes.disagreeing().next().is_none() {
            return;
        }
        let _ = writeln!(
            s,
            "<br><b>The inputs that would move them most.</b> {}:<ul>",
            esc(crate::agreement::basis_text(notes))
        );
        for p in notes.disagreeing() {
            let list: Vec<String> = p
                .drivers
                .iter()
                .map(|d| esc(&crate::agreement::driver_text(d, &p.unit)))
                .collect();
            let _ = writeln!(
                s,
                "<li>{}: {}</li>",
                esc(&p.quantity),
                if list.is_empty() {
                    "no input of the case moves it".to_string()
                } else {
                    list.join("; ")
                }
            );
        }
        let _ = writeln!(s, "</ul><b>Next:</b> {}", esc(&crate::agreement::next_step(notes)));
    }

    /// The case has uncertain inputs, or Monte Carlo results were passed.
    fn has_uncertainty(&self) -> bool {
        let x = self.extras;
        !(self.case.uncertain.is_empty() && x.histograms.is_empty() && x.tornado.is_empty())
    }

    fn uncertainty(&self, s: &mut String) {
        let x = self.extras;
        if !self.has_uncertainty() {
            return;
        }
        self.section(s, "uncertainty");
        if x.histograms.is_empty() && x.tornado.is_empty() {
            let _ = writeln!(
                s,
                "<p class=\"note\">The case gives {} uncertain input{} (listed with the inputs). No Monte Carlo results were passed to this report: run the sampler and give its histograms and sensitivities to see how the outputs spread.</p>",
                self.case.uncertain.len(),
                if self.case.uncertain.len() == 1 { "" } else { "s" }
            );
        } else {
            let _ = writeln!(
                s,
                "<p class=\"note\">Monte Carlo over the uncertain inputs{}{}.</p>",
                x.samples.map_or(String::new(), |n| format!(", {n} samples")),
                x.seed.map_or(String::new(), |n| format!(", seed {n}"))
            );
        }
        if !x.histograms.is_empty() {
            self.summary_table(s);
        }
        self.charts(s, "Distributions", &x.histograms, |h| &mut h.output, histogram);
        self.charts(s, "Sensitivities", &x.tornado, |t| &mut t.output, tornado);
        let _ = writeln!(s, "</section>");
    }

    /// The grid of `title` with a chart of each of `items` (none when there
    /// are none), drawn by `draw` once its `output` is named as the rest of
    /// the report names it.
    fn charts<T: Clone>(
        &self,
        s: &mut String,
        title: &str,
        items: &[T],
        output: impl Fn(&mut T) -> &mut String,
        draw: impl Fn(&T) -> String,
    ) {
        if items.is_empty() {
            return;
        }
        let named = items.iter().map(|item| {
            let mut item = item.clone();
            let name = output(&mut item);
            *name = self.output_name(name);
            draw(&item)
        });
        figure_grid(s, title, named);
    }

    /// An output as the rest of the report names it: the catalogue's label
    /// and the vehicle, for a sampler's name such as `vehicle[1].impact_speed`
    /// (a name the catalogue does not know is kept as it is).
    fn output_name(&self, name: &str) -> String {
        let (vehicle, path) = match name
            .strip_prefix("vehicle[")
            .and_then(|r| r.split_once("]."))
            .and_then(|(n, rest)| Some((n.parse::<usize>().ok()?, rest)))
        {
            Some((n, rest)) => (Some(n), rest),
            None => (None, name),
        };
        let (group, key) = match path.rsplit_once('.') {
            Some((g, k)) => (Some(g), k),
            None => (None, path),
        };
        let fits = |k: &str, g: Option<&str>| k == key && (group.is_none() || g == group);
        match vehicle {
            Some(n) if (1..=2).contains(&n) => {
                let Some(f) = VEHICLE.iter().find(|f| fits(f.key, f.group)) else {
                    return name.to_string();
                };
                format!("{}, vehicle {n} ({})", f.label, self.names()[n - 1])
            }
            Some(_) => name.to_string(),
            None => CASE
                .iter()
                .find(|f| fits(f.key, f.group))
                .map_or_else(|| name.to_string(), |f| f.label.to_string()),
        }
    }

    /// The table of the outputs' spread: mean, sd and the 2.5, 50 and 97.5 %
    /// percentiles, one row per output with a histogram.
    fn summary_table(&self, s: &mut String) {
        let x = self.extras;
        let rows: Vec<(String, String, Summary, bool)> = x
            .histograms
            .iter()
            .filter_map(|h| {
                let exact = x.summaries.iter().find(|m| m.output == h.output).cloned();
                let from_bins = exact.is_none();
                let m = exact.or_else(|| Summary::from_histogram(h))?;
                Some((self.output_name(&h.output), h.unit.clone(), m, from_bins))
            })
            .collect();
        if rows.is_empty() {
            return;
        }
        let _ = writeln!(
            s,
            "<h3>Summary</h3>\n<table class=\"summary\">\n<tr><th>Output</th><th>Unit</th><th>Mean</th><th>SD</th><th>2.5 %</th><th>50 % (median)</th><th>97.5 %</th></tr>"
        );
        let any_from_bins = rows.iter().any(|r| r.3);
        for (name, unit, m, from_bins) in &rows {
            // One decimal more than the spread needs, at most three.
            let d = if m.sd > 0.0 {
                ((1.0 - m.sd.log10().floor()).max(0.0) as usize).min(3)
            } else {
                1
            };
            let mark = if *from_bins { "≈ " } else { "" };
            let v = |x: f64| format!("{mark}{}", format!("{x:.d$}").replace('-', "−"));
            let _ = writeln!(
                s,
                "<tr><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td><td>{}</td></tr>",
                esc(name),
                esc(unit),
                v(m.mean),
                v(m.sd),
                v(m.percentiles[0]),
                v(m.percentiles[1]),
                v(m.percentiles[2])
            );
        }
        let _ = writeln!(s, "</table>");
        if any_from_bins {
            let _ = writeln!(
                s,
                "<p class=\"note\">≈: read from the histogram's bins (good to a bin width), the sampler's own statistics not being given to this report.</p>"
            );
        }
    }

    fn record(&self, s: &mut String, case_text: &str) {
        self.section(s, "record");
        let command = self.extras.command.as_deref().unwrap_or("crash report CASE");
        let _ = writeln!(
            s,
            "<table class=\"meta\">\n<tr><td>program</td><td>crash {}</td></tr>\n<tr><td>case file SHA-256</td><td><code>{}</code> ({} bytes)</td></tr>\n<tr><td>mode</td><td>{}</td></tr>\n<tr><td>seed</td><td>{}</td></tr>\n<tr><td>date</td><td>{}</td></tr>\n<tr><td>command</td><td><code>{}</code></td></tr>\n</table>",
            env!("CARGO_PKG_VERSION"),
            case_hash(case_text),
            case_text.len(),
            esc(mode_text(self.rec.mode)),
            self.extras.seed.map_or("—".into(), |x| x.to_string()),
            self.extras.date.as_deref().map_or("—".into(), esc),
            esc(command)
        );
        let _ = writeln!(
            s,
            "<p class=\"note\">To reproduce: the same program version on the case file with this SHA-256 gives the same report (and, with the seed, the same Monte Carlo). {}.</p>\n</section>",
            heading::EQUATIONS_NOTE
        );
    }
}

/// A titled grid of figures, one `<figure>` each.
fn figure_grid(s: &mut String, title: &str, figures: impl Iterator<Item = String>) {
    let _ = writeln!(s, "<h3>{title}</h3>\n<div class=\"grid\">");
    for figure in figures {
        let _ = writeln!(s, "<figure>{figure}</figure>");
    }
    let _ = writeln!(s, "</div>");
}

/// The case-file label of an uncertain input's target, where the inputs table has it.
fn target_label(t: Target) -> Option<&'static str> {
    use Target::*;
    Some(match t {
        Mass(_) => input::MASS,
        FrontAxle(_) => input::FRONT_AXLE,
        RearAxle(_) => input::REAR_AXLE,
        YawRadius(_) => input::YAW_RADIUS,
        ApproachCourse(_) => input::APPROACH_COURSE,
        ApproachSideslip(_) => input::APPROACH_SIDESLIP,
        SeparationCourse(_) => input::SEPARATION_COURSE,
        SeparationSpeed(_) => input::SEPARATION_SPEED,
        SpinAngle(_) => input::SPIN_ANGLE,
        SpinDistance(_) => input::SPIN_DISTANCE,
        FinalDistance(_) => input::FINAL_DISTANCE,
        Friction(_) => input::FRICTION,
        Braking(_) => input::BRAKING,
        DamageWidth(_) => input::DAMAGE_WIDTH,
        Crush(_, _) => input::CRUSH,
        DamageOffset(_) => input::OFFSET,
        Pdof(_) => input::PDOF,
        StiffnessA(_) => input::STIFFNESS_A,
        StiffnessB(_) => input::STIFFNESS_B,
        StiffnessG(_) => input::STIFFNESS_G,
        Scrape(_) => input::SCRAPE,
        ApproachYawRate(_)
        | SeparationYawRate(_)
        | VehicleFriction
        | Restitution
        | RecorderSpeed(_)
        | RecorderLongitudinal(_)
        | RecorderLateral(_) => return None,
    })
}

fn unit_of(o: Out, dim: Dimension, kind: LengthKind) -> &'static str {
    match dim {
        Dimension::Angle => "°",
        Dimension::YawRate => "°/s",
        _ => o.0.symbol(dim, kind),
    }
}

/// A distribution in case units: "± 0.05 (normal)", "0.6 to 0.9 (uniform)".
fn distribution_text(o: Out, d: Distribution, dim: Dimension, kind: LengthKind) -> String {
    let c = |x: f64| {
        if x.is_finite() {
            let v = o.0.from_si(x, dim, kind);
            format!("{}", (v * 1e4).round() / 1e4)
        } else {
            "∞".into()
        }
    };
    let u = unit_of(o, dim, kind);
    let u = if u.is_empty() || u.starts_with('°') {
        u.to_string()
    } else {
        format!(" {u}")
    };
    match d {
        Distribution::Normal { sd, min, max, .. } => {
            let bounds = if min.is_finite() || max.is_finite() {
                format!(", within {} to {}", c(min), c(max))
            } else {
                String::new()
            };
            format!("± {}{u} (normal sd{bounds})", c(sd))
        }
        Distribution::Uniform { min, max } => format!("{} to {}{u} (uniform)", c(min), c(max)),
        Distribution::Triangular { min, mode, max } => {
            format!("{} to {}{u}, mode {} (triangular)", c(min), c(max), c(mode))
        }
    }
}
