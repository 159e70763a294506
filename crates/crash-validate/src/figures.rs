//! The summary as markdown tables and SVG figures (plain SVG 1.1, no
//! scripts, a few kilobytes each, so that they can be committed).

use crate::study::{Estimator, Quantity};
use crate::summary::Summary;
use std::fmt::Write as _;

fn f1(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.1}")
    } else {
        "—".into()
    }
}

fn f2(x: f64) -> String {
    if x.is_finite() {
        format!("{x:.2}")
    } else {
        "—".into()
    }
}

fn pct(x: f64) -> String {
    if x.is_finite() {
        format!("{:.1} %", 100.0 * x)
    } else {
        "—".into()
    }
}

/// The markdown report of a summary.
pub fn markdown(s: &Summary) -> String {
    let mut m = String::new();
    let _ = writeln!(
        m,
        "{} synthetic cases (seed {}), {} Monte Carlo samples per case{}; {:.1} s on {} thread{} ({:.3} s per case on one).\n",
        s.cases,
        s.seed,
        s.mc_samples,
        if s.near_axial_share > 0.0 {
            format!(", near-axial share {:.0} %", 100.0 * s.near_axial_share)
        } else {
            String::new()
        },
        s.seconds,
        s.threads,
        if s.threads == 1 { "" } else { "s" },
        s.seconds_per_case
    );
    collisions_section(&mut m, s);
    priors_used_section(&mut m, s);
    errors_section(&mut m, s);
    comparisons_section(&mut m, s);
    coverage_section(&mut m, s);
    calibration_section(&mut m, s);
    priors_section(&mut m, s);
    verdicts_section(&mut m, s);
    bands_section(&mut m, s);
    if s.failure_count > 0 {
        let _ = writeln!(m, "\n{} failures, first: {}", s.failure_count, s.failures.join("; "));
    }
    m
}

/// A section's heading, after a blank line, and its intro paragraph if any.
fn heading(m: &mut String, title: &str, intro: Option<&str>) {
    let _ = writeln!(m, "\n### {title}\n");
    if let Some(intro) = intro {
        let _ = writeln!(m, "{intro}\n");
    }
}

/// A markdown table: the header's cells (separated by " | "), `align` one
/// letter per column ('r' right, anything else left), then one line per row
/// of cells.
fn table(m: &mut String, header: &str, align: &str, rows: impl IntoIterator<Item = Vec<String>>) {
    let _ = writeln!(m, "| {header} |");
    let separator: String = align.chars().map(|a| if a == 'r' { "---:|" } else { "---|" }).collect();
    let _ = writeln!(m, "|{separator}");
    for row in rows {
        let _ = writeln!(m, "| {} |", row.join(" | "));
    }
}

/// The synthetic collisions: configurations, truth ranges, the evidence for the spread.
fn collisions_section(m: &mut String, s: &Summary) {
    let t = &s.truth;
    let e = &s.evidence;
    let _ = writeln!(m, "### The synthetic collisions\n");
    let _ = writeln!(
        m,
        "- {} front-to-side, {} front-to-front, {} front-to-rear; {} near-axial (course lines 6–20° apart).",
        t.front_to_side, t.front_to_front, t.front_to_rear, t.near_axial
    );
    let p = |v: [f64; 3], d: usize| format!("{:.*} / {:.*} / {:.*}", d, v[0], d, v[1], d, v[2]);
    let _ = writeln!(m, "- 5th / 50th / 95th percentiles: angle between the course lines {} deg; impact speed {} mph; delta-V {} mph; restitution {}.", p(t.course_line_angle_deg, 0), p(t.impact_speed_mph, 1), p(t.delta_v_mph, 1), p(t.restitution, 3));
    let _ = writeln!(
        m,
        "- True stiffness over the class value: A {}, B {} (line factors σ = {:.2}, {:.2}); {:.1} draws rejected per accepted case.",
        p(t.a_over_class, 2),
        p(t.b_over_class, 2),
        s.stiffness_line_sigma[0],
        s.stiffness_line_sigma[1],
        t.rejected_per_case
    );
    let _ = writeln!(
        m,
        "- Evidence for the spread ({} NHTSA tests): barrier speed from the crush with the mass group's median line off by sd {:.3} (ln); between tests of one vehicle sd {:.3} in ln dV/dC; median mean crush {:.2} m; σ that reproduces it {:.3} (A {:.2}, B {:.2} lognormal sd).\n",
        e.tests, e.speed_spread, e.within_vehicle_slope_spread, e.median_crush, e.line_sigma, e.a_log_sd, e.b_log_sd
    );
}

/// The model-error priors the cases had.
fn priors_used_section(m: &mut String, s: &Summary) {
    let _ = writeln!(
        m,
        "Model-error priors of the cases ({}):\n",
        if s.default_priors {
            "the program's defaults for class stiffness, as crash-case gives a `stiffness = { class = … }` case"
        } else {
            "set by the study, as a case file's `[options.model_error]` would"
        }
    );
    let rows = s.priors_used.iter().map(|p| {
        let part = |r: f64, a: f64| {
            if r > 0.0 {
                format!("{:.1} %, ≥ {:.1} {}", 100.0 * r, a, p.unit)
            } else {
                format!("{:.1} {}", a, p.unit)
            }
        };
        vec![
            p.pair.to_string(),
            part(p.site_relative, p.site_absolute),
            part(p.damage_relative, p.damage_absolute),
        ]
    });
    table(m, "pair | site | damage", "lll", rows);
}

/// Errors against the truth.
fn errors_section(m: &mut String, s: &Summary) {
    heading(
        m,
        "Errors against the truth",
        Some("Speeds in % of the truth, PDOF in degrees; both vehicles pooled."),
    );
    let rows = s.errors.iter().map(|r| {
        let u = r.unit;
        vec![
            r.quantity.to_string(),
            r.estimator.to_string(),
            r.n.to_string(),
            r.missing.to_string(),
            format!("{:+.1} {u}", r.bias),
            format!("{} ± {} {u}", f1(r.mean_abs), f1(r.mean_abs_se)),
            format!("{} {u}", f1(r.median_abs)),
            format!("{} {u}", f1(r.p90_abs)),
            f2(r.mean_abs_absolute),
        ]
    });
    table(
        m,
        "quantity | estimator | n | missing | bias | mean \\|error\\| (± se) | median \\|error\\| | 90th pct \\|error\\| | mean \\|error\\| (mph or deg)",
        "llrrrrrrr",
        rows,
    );
}

/// The combined estimate against the better branch.
fn comparisons_section(m: &mut String, s: &Summary) {
    heading(
        m,
        "The combined estimate against the better branch",
        Some("Mean |error| on the values where both branches and the combination exist; the difference is combined − better branch, paired, with its standard error."),
    );
    let rows = s.comparisons.iter().map(|c| {
        let u = c.unit;
        vec![
            c.quantity.to_string(),
            c.n.to_string(),
            format!("{} {u}", f1(c.site_mean_abs)),
            format!("{} {u}", f1(c.damage_mean_abs)),
            format!("{} {u}", f1(c.combined_mean_abs)),
            c.better_branch.to_string(),
            format!("{:+.2} ± {:.2} {u}", c.difference, c.difference_se),
            (if c.no_worse { "yes" } else { "**no**" }).to_string(),
            (if c.better { "yes" } else { "no" }).to_string(),
        ]
    });
    table(
        m,
        "quantity | n | site | damage | combined | better branch | difference (± se) | no worse (≤ 2 se) | better",
        "lrrrrlrll",
        rows,
    );
}

/// Coverage of the stated 95 % intervals.
fn coverage_section(m: &mut String, s: &Summary) {
    heading(m, "Coverage of the stated 95 % intervals", None);
    let rows = s.coverage.iter().map(|c| {
        vec![
            c.interval.to_string(),
            c.output.clone(),
            c.n.to_string(),
            c.covered.to_string(),
            format!("{} ± {}", pct(c.rate), pct(c.se)),
        ]
    });
    table(m, "interval | output | n | covered | coverage ± se", "llrrr", rows);
}

/// Calibration of the stated sds.
fn calibration_section(m: &mut String, s: &Summary) {
    heading(m, "Calibration of the stated sds (z = error / sd)", None);
    let rows = s.calibration.iter().map(|c| {
        vec![
            c.estimator.to_string(),
            c.quantity.to_string(),
            c.n.to_string(),
            f2(c.z_sd),
            pct(c.within_1),
            pct(c.within_196),
            pct(c.within_258),
        ]
    });
    table(
        m,
        "estimator | quantity | n | rms z | \\|z\\| ≤ 1 (68.3 %) | ≤ 1.96 (95 %) | ≤ 2.58 (99 %)",
        "llrrrrr",
        rows,
    );
}

/// The model-error priors that would calibrate each branch.
fn priors_section(m: &mut String, s: &Summary) {
    heading(
        m,
        "Model-error priors that would calibrate each branch",
        Some("Each branch's total sd in the combination is √(input spread² + prior²); the prior is relative with a 1 mph floor for the speeds, absolute for the force angle (deg). The fits keep the input spread as the combination propagates it."),
    );
    let rows = s.priors.iter().map(|r| {
        let show = |x: f64| {
            if r.quantity == Quantity::Pdof.name() {
                format!("{} deg", f1(x))
            } else {
                pct(x)
            }
        };
        vec![
            r.branch.to_string(),
            r.quantity.to_string(),
            r.n.to_string(),
            show(r.present),
            pct(r.coverage_present),
            pct(r.coverage_inputs_only),
            show(r.for_95_coverage),
            show(r.for_unit_z),
        ]
    });
    table(
        m,
        "branch | quantity | n | present prior | coverage with it | with the inputs alone | prior for 95 % coverage | prior for rms z = 1",
        "llrrrrrr",
        rows,
    );
}

/// Refine's verdicts: how often each test fires, and on what.
fn verdicts_section(m: &mut String, s: &Summary) {
    heading(
        m,
        "Refine's verdict",
        Some("\"cannot be reconciled\" when T² of the pairs exceeds the 99 % point of χ²(rank), or one input's (or one crush profile's) Baarda |w| exceeds 3.29, or an input is pinned at its bound (`crash_mc::refine`)."),
    );
    let rows = s.verdicts.iter().map(|v| {
        vec![
            v.cases.clone(),
            v.n.to_string(),
            format!("{} ± {}", pct(v.rate), pct(v.se)),
            pct(v.global_rate),
            pct(v.single_rate),
            pct(v.pinned_rate),
            v.named_rate.map_or("—".into(), pct),
            match (v.detectable, v.detectable_flagged_rate) {
                (Some(k), Some(r)) if k > 0 => format!("{k} ({})", pct(r)),
                (Some(k), _) => k.to_string(),
                _ => "—".into(),
            },
            v.failed.to_string(),
        ]
    });
    table(
        m,
        "cases | n | \"cannot be reconciled\" ± se | T² > limit | a single \\|w\\| > 3.29 | pinned | the plant named | plant above its detectable size (flagged) | refine failed",
        "lrrrrrrrr",
        rows,
    );
    let _ = writeln!(
        m,
        "\nThe statistics (medians), the effect of the plant, and refine's own moves:\n"
    );
    let rows = s.verdicts.iter().map(|v| {
        vec![
            v.cases.clone(),
            v.effect_abs_percentiles
                .map_or("—".into(), |p| format!("{:.0} / {:.0} / {:.0} %", p[0], p[1], p[2])),
            f2(v.statistic_ratio_median),
            f2(v.largest_w_median),
            f2(v.median_pair_z),
            format!("{} sd", f1(v.median_largest_move)),
            v.planted_most_moved_rate.map_or("—".into(), pct),
        ]
    });
    table(
        m,
        "cases | the planted vehicle's delta-V moved (\\|change\\| 10th / 50th / 90th pct) | T²/limit | largest \\|w\\| | largest pair \\|difference\\|/σ before | largest move by refine | the planted input moved most",
        "lrrrrrr",
        rows,
    );
}

/// The site branch and the combination by the angle between the course lines.
fn bands_section(m: &mut String, s: &Summary) {
    heading(
        m,
        "By the angle between the course lines",
        Some("The site branch's conditioning (2.1 divides by the sine of the angle between the approach courses; below `options.axial_limit` it gives no value). Mean |error| in %; the stated sd is the site branch's total sd in the combination, in % of its value (median)."),
    );
    let rows = s.bands.iter().map(|b| {
        vec![
            b.quantity.to_string(),
            format!("{:.0}–{:.0}°", b.from, b.to),
            b.n.to_string(),
            b.site_n.to_string(),
            format!("{} %", f1(b.site_mean_abs)),
            format!("{} %", f1(b.site_stated_sd)),
            pct(b.site_coverage),
            format!("{} %", f1(b.damage_mean_abs)),
            b.combined_n.to_string(),
            format!("{} %", f1(b.combined_mean_abs)),
            pct(b.combined_coverage),
            f2(b.site_weight),
        ]
    });
    table(
        m,
        "quantity | course lines apart | values | site: n | site mean \\|error\\| | site stated sd | site coverage | damage mean \\|error\\| | combined: n | combined mean \\|error\\| | combined coverage | site weight",
        "llrrrrrrrrrr",
        rows,
    );
}

/// A minimal SVG canvas.
struct Svg {
    w: f64,
    h: f64,
    body: String,
}

impl Svg {
    fn new(w: f64, h: f64) -> Svg {
        Svg {
            w,
            h,
            body: String::new(),
        }
    }
    fn rect(&mut self, x: f64, y: f64, w: f64, h: f64, fill: &str) {
        let _ = writeln!(
            self.body,
            r#"<rect x="{x:.1}" y="{y:.1}" width="{:.1}" height="{:.1}" fill="{fill}"/>"#,
            w.max(0.0),
            h.max(0.0)
        );
    }
    fn line(&mut self, a: (f64, f64), b: (f64, f64), stroke: &str, width: f64, dash: bool) {
        let _ = writeln!(
            self.body,
            r#"<line x1="{:.1}" y1="{:.1}" x2="{:.1}" y2="{:.1}" stroke="{stroke}" stroke-width="{width}"{}/>"#,
            a.0,
            a.1,
            b.0,
            b.1,
            if dash { r#" stroke-dasharray="4 3""# } else { "" }
        );
    }
    fn polyline(&mut self, pts: &[(f64, f64)], stroke: &str, width: f64) {
        let p: Vec<String> = pts.iter().map(|(x, y)| format!("{x:.1},{y:.1}")).collect();
        let _ = writeln!(
            self.body,
            r#"<polyline points="{}" fill="none" stroke="{stroke}" stroke-width="{width}"/>"#,
            p.join(" ")
        );
    }
    fn text(&mut self, x: f64, y: f64, s: &str, size: f64, anchor: &str) {
        let s = s.replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;");
        let _ = writeln!(
            self.body,
            r#"<text x="{x:.1}" y="{y:.1}" font-size="{size}" text-anchor="{anchor}">{s}</text>"#
        );
    }
    fn finish(self, title: &str) -> String {
        format!(
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{h}" viewBox="0 0 {w} {h}" font-family="sans-serif">
<title>{title}</title>
<rect width="{w}" height="{h}" fill="white"/>
{}</svg>
"#,
            self.body,
            w = self.w,
            h = self.h,
            title = title.replace('&', "&amp;").replace('<', "&lt;")
        )
    }
}

const COLOURS: [&str; 5] = ["#1f77b4", "#d62728", "#2ca02c", "#9467bd", "#8c564b"];

/// Histograms of the signed errors of one quantity, one row per estimator.
pub fn error_histograms(s: &Summary, q: Quantity) -> String {
    let (range, bin, unit): (f64, f64, &str) = if q.is_angle() {
        (30.0, 2.0, "deg")
    } else {
        (60.0, 4.0, "%")
    };
    let bins = (2.0 * range / bin).round() as usize;
    let rows: Vec<(&Estimator, &Vec<f64>)> = Estimator::ALL
        .iter()
        .filter_map(|e| {
            s.signed_errors
                .iter()
                .find(|(qq, ee, _)| *qq == q && ee == e)
                .map(|(_, _, v)| (e, v))
        })
        .collect();
    let (left, top, width, row_h, gap) = (150.0, 40.0, 460.0, 70.0, 14.0);
    let h = top + rows.len() as f64 * (row_h + gap) + 40.0;
    let mut svg = Svg::new(left + width + 30.0, h);
    svg.text(
        (left + width) / 2.0 + 40.0,
        22.0,
        &format!(
            "{} error against the truth ({unit}), {} cases, both vehicles",
            q.name(),
            s.cases
        ),
        14.0,
        "middle",
    );
    let x_of = |v: f64| left + (v + range) / (2.0 * range) * width;
    for (k, (e, values)) in rows.iter().enumerate() {
        let y0 = top + k as f64 * (row_h + gap);
        let mut counts = vec![0usize; bins];
        let (mut under, mut over) = (0, 0);
        for &v in values.iter() {
            if v < -range {
                under += 1;
            } else if v >= range {
                over += 1;
            } else {
                counts[(((v + range) / bin) as usize).min(bins - 1)] += 1;
            }
        }
        let most = counts.iter().copied().max().unwrap_or(1).max(1) as f64;
        for (j, &c) in counts.iter().enumerate() {
            let x = x_of(-range + j as f64 * bin);
            let bh = c as f64 / most * (row_h - 6.0);
            svg.rect(
                x + 0.5,
                y0 + row_h - bh,
                width / bins as f64 - 1.0,
                bh,
                COLOURS[k % COLOURS.len()],
            );
        }
        svg.line((left, y0 + row_h), (left + width, y0 + row_h), "#444", 1.0, false);
        svg.line((x_of(0.0), y0), (x_of(0.0), y0 + row_h), "#444", 0.8, true);
        let row = s.error(q, **e);
        svg.text(left - 8.0, y0 + row_h / 2.0, e.name(), 12.0, "end");
        if let Some(r) = row {
            svg.text(
                left - 8.0,
                y0 + row_h / 2.0 + 15.0,
                &format!("mean |e| {:.1} {unit}", r.mean_abs),
                10.0,
                "end",
            );
        }
        if under + over > 0 {
            svg.text(
                left + width,
                y0 + 10.0,
                &format!("{under} below, {over} above the range"),
                9.0,
                "end",
            );
        }
    }
    let yb = top + rows.len() as f64 * (row_h + gap);
    for v in [-range, -range / 2.0, 0.0, range / 2.0, range] {
        svg.line((x_of(v), yb - gap), (x_of(v), yb - gap + 4.0), "#444", 1.0, false);
        svg.text(x_of(v), yb + 4.0, &format!("{v:+.0}"), 10.0, "middle");
    }
    svg.text(
        left + width / 2.0,
        yb + 22.0,
        &format!("estimate − truth ({unit})"),
        11.0,
        "middle",
    );
    svg.finish(&format!("{} errors", q.name()))
}

/// A chart of shares as horizontal bars, one row each under a title, with
/// a percent axis below: the frame of [`coverage_bars`] and [`verdict_bars`].
struct Bars {
    svg: Svg,
    left: f64,
    width: f64,
    /// The bottom of the last row, where the axis runs.
    bottom: f64,
}

impl Bars {
    const TOP: f64 = 40.0;
    const BAR_H: f64 = 18.0;

    /// The canvas for `rows` bars right of a `left` margin (their labels),
    /// `width` wide, under `title`.
    fn new(left: f64, width: f64, rows: usize, title: &str) -> Bars {
        let bottom = Bars::row_y(rows);
        let mut svg = Svg::new(left + width + 30.0, bottom + 50.0);
        svg.text((left + width + 30.0) / 2.0, 22.0, title, 14.0, "middle");
        Bars {
            svg,
            left,
            width,
            bottom,
        }
    }
    /// The top of row `k`.
    fn row_y(k: usize) -> f64 {
        Bars::TOP + k as f64 * (Bars::BAR_H + 6.0)
    }
    /// The bar of the row at `y`, `length` from the left edge, and the
    /// error bar from `a` to `b` across it.
    fn bar(&mut self, y: f64, length: f64, colour: &str, (a, b): (f64, f64)) {
        let h = Bars::BAR_H;
        self.svg.rect(self.left, y, length, h, colour);
        self.svg.line((a, y + h / 2.0), (b, y + h / 2.0), "#000", 1.2, false);
        self.svg.line((a, y + 3.0), (a, y + h - 3.0), "#000", 1.2, false);
        self.svg.line((b, y + 3.0), (b, y + h - 3.0), "#000", 1.2, false);
    }
    /// The label of the row at `y`, right-aligned in the left margin.
    fn label(&mut self, y: f64, s: &str) {
        self.svg.text(self.left - 6.0, y + Bars::BAR_H - 5.0, s, 10.5, "end");
    }
    /// The percent axis (`ticks` as shares, placed by `x_of`) with its
    /// `caption`, and the finished SVG titled `title`.
    fn finish(mut self, ticks: &[f64], x_of: impl Fn(f64) -> f64, caption: &str, title: &str) -> String {
        let yb = self.bottom;
        for &p in ticks {
            self.svg.line((x_of(p), yb), (x_of(p), yb + 4.0), "#444", 1.0, false);
            self.svg
                .text(x_of(p), yb + 16.0, &format!("{:.0}", 100.0 * p), 10.0, "middle");
        }
        self.svg
            .text(self.left + self.width / 2.0, yb + 34.0, caption, 10.5, "middle");
        self.svg.finish(title)
    }
}

/// Coverage of every interval row with ± 2 se, against 95 % ± 2 %.
pub fn coverage_bars(s: &Summary) -> String {
    let rows = &s.coverage;
    let (left, width) = (390.0, 360.0);
    let title = format!("coverage of the stated 95 % intervals, {} cases (± 2 se)", s.cases);
    let mut chart = Bars::new(left, width, rows.len(), &title);
    let (lo, hi) = (0.3, 1.0);
    let x_of = |p: f64| left + (p.clamp(lo, hi) - lo) / (hi - lo) * width;
    let (top, yb) = (Bars::TOP, chart.bottom);
    chart.svg.rect(
        x_of(0.93),
        top - 4.0,
        x_of(0.97) - x_of(0.93),
        yb - top + 4.0,
        "#e8f4e8",
    );
    chart
        .svg
        .line((x_of(0.95), top - 4.0), (x_of(0.95), yb), "#2ca02c", 1.2, true);
    for (k, r) in rows.iter().enumerate() {
        let y = Bars::row_y(k);
        let colour = if r.interval.starts_with("crash mc") {
            COLOURS[0]
        } else if r.interval.starts_with("combined") {
            COLOURS[2]
        } else if r.interval.starts_with("site") {
            COLOURS[3]
        } else {
            COLOURS[1]
        };
        if r.rate.is_finite() && r.rate < lo {
            chart.svg.text(
                left + 4.0,
                y + Bars::BAR_H - 5.0,
                &format!("◀ {:.1} %", 100.0 * r.rate),
                10.0,
                "start",
            );
        } else if r.rate.is_finite() {
            let error = (x_of(r.rate - 2.0 * r.se), x_of(r.rate + 2.0 * r.se));
            chart.bar(y, x_of(r.rate) - left, colour, error);
        }
        chart.label(y, &format!("{}: {} ({:.1} %)", r.interval, r.output, 100.0 * r.rate));
    }
    chart.finish(
        &[0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 1.0],
        x_of,
        "share of the truths covered (%); shaded: 95 ± 2 %",
        "coverage of the stated 95 % intervals",
    )
}

/// Refine's verdict: the share of each kind of case flagged "cannot be
/// reconciled" with ± 2 se (clean: the false alarms), and the share of the
/// plants above their detectable size that were flagged (a tick).
pub fn verdict_bars(s: &Summary) -> String {
    let rows = &s.verdicts;
    let (left, width) = (250.0, 420.0);
    let title = format!("refine's verdict \"cannot be reconciled\", {} cases (± 2 se)", s.cases);
    let mut chart = Bars::new(left, width, rows.len(), &title);
    let x_of = |p: f64| left + p.clamp(0.0, 1.0) * width;
    for (k, r) in rows.iter().enumerate() {
        let y = Bars::row_y(k);
        let colour = if r.cases.starts_with("clean") {
            "#7f7f7f"
        } else if r.cases.starts_with("separation") {
            COLOURS[0]
        } else {
            COLOURS[2]
        };
        if r.rate.is_finite() {
            let error = (x_of(r.rate - 2.0 * r.se), x_of(r.rate + 2.0 * r.se));
            chart.bar(y, (x_of(r.rate) - left).max(0.5), colour, error);
        }
        if let (Some(n), Some(d)) = (r.detectable, r.detectable_flagged_rate) {
            if n > 0 && d.is_finite() {
                let h = Bars::BAR_H;
                chart
                    .svg
                    .line((x_of(d), y - 1.0), (x_of(d), y + h + 1.0), "#d62728", 2.0, false);
            }
        }
        chart.label(y, &format!("{} ({:.1} %)", r.cases, 100.0 * r.rate));
    }
    chart.finish(
        &[0.0, 0.2, 0.4, 0.6, 0.8, 1.0],
        x_of,
        "share flagged (%); red tick: share flagged of the plants above their detectable size",
        "refine's verdict",
    )
}

/// Calibration: empirical against nominal coverage of ± z intervals for
/// the combined estimate and each branch (speeds), and the histogram of the
/// combined z-scores against the standard normal.
pub fn calibration(s: &Summary) -> String {
    let mut svg = Svg::new(830.0, 400.0);
    svg.text(
        410.0,
        22.0,
        &format!("calibration of the stated sds, {} cases", s.cases),
        14.0,
        "middle",
    );
    // Left: coverage curves.
    let (l, t, w, h) = (60.0, 50.0, 300.0, 300.0);
    let xy = |p: (f64, f64)| (l + p.0 * w, t + h - p.1 * h);
    svg.line(xy((0.0, 0.0)), xy((1.0, 0.0)), "#444", 1.0, false);
    svg.line(xy((0.0, 0.0)), xy((0.0, 1.0)), "#444", 1.0, false);
    svg.line(xy((0.0, 0.0)), xy((1.0, 1.0)), "#888", 1.0, true);
    for v in [0.0, 0.25, 0.5, 0.75, 1.0] {
        svg.text(
            xy((v, 0.0)).0,
            t + h + 14.0,
            &format!("{:.0}", 100.0 * v),
            10.0,
            "middle",
        );
        svg.text(l - 6.0, xy((0.0, v)).1 + 3.0, &format!("{:.0}", 100.0 * v), 10.0, "end");
    }
    svg.text(l + w / 2.0, t + h + 32.0, "nominal level of ± z sd (%)", 11.0, "middle");
    svg.text(l - 40.0, t - 10.0, "share covered (%)", 11.0, "start");
    let series = [
        ("combined", COLOURS[2]),
        ("site branch", COLOURS[3]),
        ("damage branch", COLOURS[1]),
    ];
    for (k, (name, colour)) in series.iter().enumerate() {
        // Pool impact speed and delta-V: average the two curves weighted by n.
        let rows: Vec<_> = s
            .calibration
            .iter()
            .filter(|c| c.estimator == *name && c.quantity != Quantity::Pdof.name())
            .collect();
        let n: usize = rows.iter().map(|r| r.n).sum();
        if n == 0 {
            continue;
        }
        let pts: Vec<(f64, f64)> = (0..rows[0].curve.len())
            .map(|j| {
                let level = rows[0].curve[j].0;
                let share = rows.iter().map(|r| r.curve[j].1 * r.n as f64).sum::<f64>() / n as f64;
                xy((level, share))
            })
            .collect();
        svg.polyline(&pts, colour, 2.0);
        svg.line(
            (l + 10.0, t + 10.0 + 16.0 * k as f64),
            (l + 30.0, t + 10.0 + 16.0 * k as f64),
            colour,
            2.0,
            false,
        );
        svg.text(
            l + 36.0,
            t + 14.0 + 16.0 * k as f64,
            &format!("{name} (speeds, n {n})"),
            10.5,
            "start",
        );
    }
    // Right: histogram of the combined z.
    let (l, t, w, h) = (450.0, 50.0, 340.0, 300.0);
    let (range, bins) = (5.0, 40usize);
    let width = 2.0 * range / bins as f64;
    let mut counts = vec![0usize; bins];
    let z = &s.combined_z;
    for &v in z {
        if v.abs() < range {
            counts[((v + range) / width) as usize % bins] += 1;
        }
    }
    let n = z.len().max(1) as f64;
    let density: Vec<f64> = counts.iter().map(|&c| c as f64 / (n * width)).collect();
    let top = 0.6f64.max(density.iter().copied().fold(0.0, f64::max));
    let x_of = |v: f64| l + (v + range) / (2.0 * range) * w;
    let y_of = |d: f64| t + h - d / top * h;
    for (j, d) in density.iter().enumerate() {
        let x = x_of(-range + j as f64 * width);
        svg.rect(x + 0.5, y_of(*d), w / bins as f64 - 1.0, t + h - y_of(*d), COLOURS[2]);
    }
    let curve: Vec<(f64, f64)> = (0..=200)
        .map(|k| {
            let v = -range + 2.0 * range * k as f64 / 200.0;
            (
                x_of(v),
                y_of((-0.5 * v * v).exp() / (2.0 * std::f64::consts::PI).sqrt()),
            )
        })
        .collect();
    svg.polyline(&curve, "#000", 1.5);
    svg.line((l, t + h), (l + w, t + h), "#444", 1.0, false);
    for v in [-4.0, -2.0, 0.0, 2.0, 4.0] {
        svg.text(x_of(v), t + h + 14.0, &format!("{v:+.0}"), 10.0, "middle");
    }
    let outside = z.iter().filter(|v| v.abs() >= range).count();
    svg.text(
        l + w / 2.0,
        t + h + 32.0,
        &format!(
            "combined z = error/sd, speeds (n {}, {outside} beyond ±5); line N(0, 1)",
            z.len()
        ),
        10.5,
        "middle",
    );
    svg.finish("calibration of the stated sds")
}

/// Every figure, by file name.
pub fn all(s: &Summary) -> Vec<(&'static str, String)> {
    vec![
        ("errors-impact-speed.svg", error_histograms(s, Quantity::ImpactSpeed)),
        ("errors-delta-v.svg", error_histograms(s, Quantity::DeltaV)),
        ("errors-pdof.svg", error_histograms(s, Quantity::Pdof)),
        ("coverage.svg", coverage_bars(s)),
        ("calibration.svg", calibration(s)),
        ("verdict.svg", verdict_bars(s)),
    ]
}

/// Write the summary (summary.md, summary.json) and the figures into `dir`.
pub fn write_all(s: &Summary, dir: &std::path::Path) -> std::io::Result<Vec<std::path::PathBuf>> {
    std::fs::create_dir_all(dir)?;
    let mut written = Vec::new();
    let mut put = |name: &str, text: &str| -> std::io::Result<()> {
        let p = dir.join(name);
        std::fs::write(&p, text)?;
        written.push(p);
        Ok(())
    };
    put("summary.md", &s.to_markdown())?;
    put(
        "summary.json",
        &(serde_json::to_string_pretty(&s.to_json()).unwrap_or_default() + "\n"),
    )?;
    for (name, svg) in all(s) {
        put(name, &svg)?;
    }
    Ok(written)
}
