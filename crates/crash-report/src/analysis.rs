//! The readable reports of `crash-mc`'s three analyses: the Monte Carlo
//! (`crash mc`), the sensitivities (`crash sensitivity`) and the refinement
//! (`crash refine`). The JSON is the results' `Serialize`.

use crash_mc::mc::MonteCarlo;
use crash_mc::refine::Refinement;
use crash_mc::sensitivity::Sensitivity;
use crash_mc::stats::OutputSummary;
use std::fmt::Write;

/// What the spread line adds to the run's `spread`.
fn spread_note(spread: &str) -> &'static str {
    if spread == "inputs only" {
        " (--inputs-only: the branches' model errors are not in these intervals)"
    } else {
        " (each branch's model-error prior sampled with the inputs; --inputs-only leaves it out)"
    }
}

/// A number to four significant digits, without exponent for the
/// magnitudes of this program ("0.7512", "25.21", "33038"): the reports'
/// one formatter, [`crash_core::format::significant`].
pub fn num(x: f64) -> String {
    crash_core::format::significant(x, 4)
}

fn signed(x: f64) -> String {
    crash_core::format::significant_signed(x, 4)
}

fn pct(x: f64) -> String {
    if x > 0.0 && x < 0.001 {
        "<0.1 %".into()
    } else {
        format!("{:.1} %", 100.0 * x)
    }
}

fn title(o: &OutputSummary) -> String {
    let label = o.label.trim();
    let eq = if o.equation.is_empty() {
        String::new()
    } else {
        format!(" ({})", o.equation)
    };
    match o.vehicle {
        Some(v) => format!("{label}{eq} [{v}]"),
        None => format!("{label}{eq}"),
    }
}

/// Timing of a run, for the report's first line.
#[derive(Clone, Copy, Debug)]
pub struct Timing {
    /// Wall-clock time of the run.
    pub seconds: f64,
    /// Worker threads used.
    pub threads: usize,
}

/// The readable Monte Carlo report.
pub fn mc_text(mc: &MonteCarlo, timing: Option<Timing>) -> String {
    let mut s = String::new();
    let _ = write!(s, "Monte Carlo: {} samples, seed {}", mc.samples, mc.seed);
    if let Some(t) = timing {
        let _ = write!(
            s,
            ", {} thread{}, {:.2} s ({:.0} samples/s)",
            t.threads,
            if t.threads == 1 { "" } else { "s" },
            t.seconds,
            mc.samples as f64 / t.seconds.max(1e-9)
        );
    }
    let _ = writeln!(s, "\nGenerator: {}, {} samples per chunk\n", mc.generator, mc.chunk);
    let _ = writeln!(s, "Uncertain inputs");
    for i in &mc.inputs {
        let _ = writeln!(s, "  {:<40} {}", i.path, i.describe());
    }
    let _ = writeln!(s, "\nSpread: {}{}", mc.spread, spread_note(mc.spread));
    let _ = writeln!(
        s,
        "\n{:<50} {:>7} {:>10} {:>9} {:>10} {:>10} {:>10} {:>10} {:>10} {:>9} {:>8}",
        "Outputs", "unit", "mean", "sd", "2.5 %", "5 %", "50 %", "95 %", "97.5 %", "pct ±", "valued"
    );
    let mut never = Vec::new();
    for o in &mc.outputs {
        if o.count == 0 {
            never.push(o);
            continue;
        }
        let p = |q: f64| o.percentile(q).map_or("—".to_string(), |p| num(p.value));
        let err = o
            .percentiles
            .iter()
            .map(|p| p.error)
            .fold(None, |m: Option<f64>, e| Some(m.map_or(e, |m| m.max(e))));
        let _ = writeln!(
            s,
            "  {:<48} {:>7} {:>10} {:>9} {:>10} {:>10} {:>10} {:>10} {:>10} {:>9} {:>8}",
            title(o),
            o.unit,
            o.mean.map_or("—".into(), num),
            o.sd.map_or("—".into(), num),
            p(2.5),
            p(5.0),
            p(50.0),
            p(95.0),
            p(97.5),
            err.map_or("—".into(), num),
            pct(o.count as f64 / mc.samples as f64),
        );
    }
    let _ = writeln!(
        s,
        "\nColumns: mean, sd and the percentiles (2.5 % … 97.5 %) in the unit of the row; \
         pct ±: the largest sampling error of those five percentiles, in the same unit; \
         valued: the share of the samples in which the output has a value."
    );
    let _ = writeln!(s, "{}.", capitalise(&mc.percentile_note));
    let _ = writeln!(
        s,
        "The sampling error of a mean is sd/√n (`standard_error` in the JSON); [1], [2]: vehicle."
    );
    let partial: Vec<&OutputSummary> = mc.outputs.iter().filter(|o| o.count > 0 && o.missing > 0).collect();
    if !partial.is_empty() {
        let _ = writeln!(s, "\nSamples with no value, by the warnings present in them");
        for o in partial {
            let _ = writeln!(s, "  {}: {} of the samples", o.name, pct(o.missing_share));
            for r in o.missing_reasons.iter().take(6) {
                let _ = writeln!(s, "      {:>8}  {}", pct(r.share), codes(&r.codes));
            }
        }
    }
    if !never.is_empty() {
        // Grouped by the warnings present in those samples (the most frequent set).
        let mut groups: Vec<(String, Vec<&str>)> = Vec::new();
        for o in &never {
            let why = o
                .missing_reasons
                .first()
                .map_or("no warning".to_string(), |r| codes(&r.codes));
            match groups.iter_mut().find(|(w, _)| *w == why) {
                Some((_, names)) => names.push(&o.name),
                None => groups.push((why, vec![&o.name])),
            }
        }
        let _ = writeln!(s, "\nNever computed for this case");
        for (why, names) in groups {
            let _ = writeln!(s, "  warnings in those samples: {why}\n    {}", names.join(", "));
        }
    }
    s
}

fn codes(c: &[&str]) -> String {
    if c.is_empty() {
        "no warning".into()
    } else {
        c.join(" + ")
    }
}

fn capitalise(s: &str) -> String {
    let mut c = s.chars();
    match c.next() {
        Some(f) => f.to_uppercase().collect::<String>() + c.as_str(),
        None => String::new(),
    }
}

/// The readable sensitivity report: per output, the inputs by share (a
/// tornado chart as a table) and the range method's extremes.
pub fn sensitivity_text(sens: &Sensitivity) -> String {
    let mut s = String::new();
    let _ = writeln!(
        s,
        "Sensitivity: derivatives by central differences (step {} sd of each input), \
         first-order variance shares (∂y/∂x·sd)²/Σ;\nrange method over {} corners ({}){}",
        sens.step_sd,
        sens.corners,
        sens.range_rule,
        if sens.corners_sampled {
            ", drawn at random"
        } else {
            ", all of them"
        }
    );
    let _ = writeln!(
        s,
        "Per output: share = the input's share of the output's first-order variance; \
         per sd = how far the output moves (in its unit) when the input moves by one of its sd; \
         ∂y/∂x = the derivative, in the output's unit per the input's unit."
    );
    if let Some(n) = &sens.note {
        let _ = writeln!(s, "Note: {n}.");
    }
    let _ = writeln!(s, "\nUncertain inputs{:<29} range method interval", "");
    for i in &sens.inputs {
        let _ = writeln!(
            s,
            "  {:<42} {} – {} {}   ({})",
            i.input.path,
            num(i.range.0),
            num(i.range.1),
            i.input.unit,
            i.input.describe()
        );
    }
    for o in &sens.outputs {
        let Some(nominal) = o.nominal else { continue };
        let label = match o.vehicle {
            Some(v) => format!("{} [{v}]", o.label.trim()),
            None => o.label.trim().to_string(),
        };
        let eq = if o.equation.is_empty() {
            String::new()
        } else {
            format!(" ({})", o.equation)
        };
        let _ = write!(s, "\n{label}{eq}: {} {}", num(nominal), o.unit);
        let unaffected = o.linear_sd.is_some_and(|sd| sd <= 0.0) && o.range.as_ref().is_none_or(|r| r.max <= r.min);
        if unaffected {
            let _ = writeln!(s, "; not moved by the uncertain inputs");
            continue;
        }
        if let Some(sd) = o.linear_sd {
            let _ = write!(s, "; first-order sd {} {}", num(sd), o.unit);
        }
        if let Some(r) = &o.range {
            let _ = write!(s, "; range method {} – {} {}", num(r.min), num(r.max), o.unit);
        }
        let _ = writeln!(s);
        let per_sd_head = format!("{} per sd", o.unit);
        let _ = writeln!(
            s,
            "  {:>7}  {:>14}  {:>12} {:<14} input",
            "share", per_sd_head, "∂y/∂x", "unit of ∂y/∂x"
        );
        let mut small = 0;
        for e in &o.effects {
            match e.share {
                Some(sh) if sh >= 0.005 => {
                    let _ = writeln!(
                        s,
                        "  {:>7}  {:>14}  {:>12} {:<14} {}",
                        pct(sh),
                        e.per_sd.map_or("—".into(), signed),
                        e.derivative.map_or("—".into(), signed),
                        e.derivative_unit,
                        e.path
                    );
                }
                Some(_) => small += 1,
                None => {
                    let _ = writeln!(s, "  {:>7}  no value near the nominal: {}", "—", e.path);
                }
            }
        }
        if small > 0 {
            let _ = writeln!(
                s,
                "  ({small} more input{} below 0.5 %)",
                if small == 1 { "" } else { "s" }
            );
        }
    }
    s
}

/// The readable refinement report: the combined estimates first (the
/// answer), then how the inputs were refined.
pub fn refine_text(r: &Refinement) -> String {
    let notes = crate::agreement::AgreementNotes {
        combined: r.combined_estimates.clone(),
        combined_inputs_exact: r.combined.inputs_exact,
        ..Default::default()
    };
    let mut s = String::new();
    crate::agreement::combined_text(&mut s, &notes, crate::text::Style { color: false });
    let _ = writeln!(
        s,
        "Refinement: Levenberg–Marquardt within the inputs' bounds, {} iteration{}{}",
        r.iterations,
        if r.iterations == 1 { "" } else { "s" },
        if r.converged { ", converged" } else { ", NOT converged" }
    );
    let _ = writeln!(
        s,
        "Objective Φ = Σ (difference/σ)² + Σ (move/sd)²: before {}, after {} (pairs {}, moves {})",
        num(r.objective_before),
        num(r.objective_after),
        num(r.pairs_chi2_after),
        num(r.penalty_after),
    );
    match &r.test {
        Some(t) => {
            let _ = writeln!(
                s,
                "Verdict's test: T² = {} for {} independent differences of {} pairs (99 % point of χ²({}) = {});\n\
                 Baarda's w per input (|w| > {:.2} singles it out; \"would be\": the value the pairs give it, \
                 \"detectable\": the error it would take to be found with 80 % probability):",
                num(t.statistic),
                t.degrees_of_freedom,
                r.pairs_reconciled,
                t.degrees_of_freedom,
                num(t.limit),
                crash_mc::refine::W_LIMIT
            );
            for sp in t.suspects.iter().take(5) {
                let unit = if sp.profile { "× depths" } else { "sd" };
                let (moved, detectable) = if sp.profile {
                    (
                        format!("× {}", num(1.0 + sp.moved)),
                        format!("± {} %", num(100.0 * sp.detectable)),
                    )
                } else {
                    (format!("{:+.2} {unit}", sp.moved), format!("{} sd", num(sp.detectable)))
                };
                let _ = writeln!(
                    s,
                    "  {:<42} w {:>+7.2}   would be {:>12}   detectable {:>10}",
                    sp.path, sp.w, moved, detectable
                );
            }
            let _ = writeln!(s);
        }
        None => {
            let _ = writeln!(
                s,
                "{} pairs of {} kinds, 99 % point of χ²({}) = {}\n",
                r.pairs_reconciled,
                r.degrees_of_freedom,
                r.degrees_of_freedom,
                num(r.chi2_limit)
            );
        }
    }
    let _ = writeln!(
        s,
        "{:<44} {:>8} {:>10} {:>10} {:>9} {:>10}",
        "Inputs", "unit", "nominal", "refined", "sd", "moved (sd)"
    );
    for (i, m) in r.inputs.iter().enumerate() {
        let mut flags = String::new();
        if r.most_moved == Some(i) {
            flags.push_str("  (moved most)");
        }
        if m.pinned {
            flags.push_str("  PINNED at its bound");
        } else if let Some(b) = m.at_bound {
            let _ = write!(flags, "  at its {b}");
        }
        let _ = writeln!(
            s,
            "  {:<42} {:>8} {:>10} {:>10} {:>9} {:>10}{flags}",
            m.path,
            m.unit,
            num(m.nominal),
            num(m.refined),
            num(m.sd),
            format!("{:+.2}", m.moved_sd),
        );
    }
    let _ = writeln!(
        s,
        "\n{:<44} {:>8} {:>8} {:>8} {:>8} {:>10} {:>10}",
        "Pairs", "unit", "σ", "σ_model", "σ_inputs", "before", "after"
    );
    for p in &r.pairs {
        let _ = writeln!(
            s,
            "  {:<42} {:>8} {:>8} {:>8} {:>8} {:>10} {:>10}",
            p.quantity,
            p.unit,
            num(p.spread),
            num(p.model_spread),
            num(p.input_spread),
            num(p.difference_before),
            p.difference_after.map_or("—".into(), num),
        );
    }
    let _ = writeln!(
        s,
        "  (before, after: the difference damage − site, in the unit of the row; \
         σ: its expected spread, σ² = σ_model² + σ_inputs²; moved: refined − nominal in sd of the input)"
    );
    refine_simulation_text(&mut s, r);
    let _ = writeln!(s);
    for f in &r.findings {
        let _ = writeln!(s, "{f}");
    }
    s
}

/// The pair "spin analysis vs simulation" of a refinement with scene data
/// (nothing without).
fn refine_simulation_text(s: &mut String, r: &Refinement) {
    if r.simulation_pairs.is_empty() {
        return;
    }
    let head = [
        "Spin analysis vs simulation",
        "unit",
        "σ",
        "σ_stated",
        "σ_inputs",
        "before",
        "after",
    ];
    let rows = r.simulation_pairs.iter().map(|p| {
        let (n, after) = (&p.nominal, p.after.difference.map_or("—".into(), num));
        let [a, b, c, d] = [p.spread, n.sigma, p.input_spread, n.difference].map(num);
        [n.quantity.clone(), n.unit.to_string(), a, b, c, d, after]
    });
    for (i, cells) in std::iter::once(head.map(String::from)).chain(rows).enumerate() {
        // The columns of the pairs' table above: 44 (42 indented), 8 × 4, 10 × 2.
        let (lead, width) = if i == 0 { ("\n", 44) } else { ("  ", 42) };
        let mut line = format!("{lead}{:<width$}", cells[0]);
        for (k, cell) in cells.iter().enumerate().skip(1) {
            let w = if k < 5 { 8 } else { 10 };
            line += &format!(" {cell:>w$}");
        }
        let _ = writeln!(s, "{line}");
    }
    let _ = writeln!(
        s,
        "  (before, after: the difference simulation − spin analysis ({}); σ_stated: the two models' priors and \
         the survey's spread; the simulation's value moved with the inputs to first order, docs/simulation.md)",
        r.simulation_pairs
            .iter()
            .map(|p| p.nominal.spin_equation)
            .collect::<Vec<_>>()
            .join(", ")
    );
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_well() {
        for (x, shown) in [
            (0.751_23, "0.7512"),
            (25.214, "25.21"),
            (33_038.4, "33038"),
            (-0.000_01, "-0.000010"),
            (-0.000_000_1, "0.000000"),
            (0.0, "0"),
        ] {
            assert_eq!(num(x), shown, "{x}");
        }
    }
}
