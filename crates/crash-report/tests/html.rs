//! The HTML report: self-contained (no URL of any kind), its structure
//! pinned (section headings and the equations written out), the record of
//! the run, the warnings explained, the Monte Carlo section fed by extras.

mod common;

use common::{example_text, load, parse, EXAMPLES};
use crash_core::reconstruct::reconstruct;
use crash_report::html::{case_hash, other_mode, Histogram, Summary, Tornado, TornadoBar};
use crash_report::{html_report, ReportExtras};

fn report(name: &str, both: bool, extras: &ReportExtras) -> String {
    let (case, rec) = load(name, None);
    let other = both.then(|| {
        let mut c = case.clone();
        c.mode = other_mode(case.mode);
        reconstruct(&c)
    });
    html_report(&case, &example_text(name), &rec, other.as_ref(), extras)
}

fn extras() -> ReportExtras {
    ReportExtras {
        date: Some("2025-01-01".into()),
        ..Default::default()
    }
}

#[test]
fn no_external_references() {
    for name in EXAMPLES {
        let html = report(name, true, &extras());
        for bad in [
            "http://", "https://", "src=\"//", "src='//", "@import", "url(", "<script", "<link", "<img",
        ] {
            assert!(!html.contains(bad), "{name}: the report contains {bad:?}");
        }
        assert!(html.starts_with("<!DOCTYPE html>"));
        assert!(html.trim_end().ends_with("</html>"));
    }
}

/// The headings (h1–h3) and, per calculation, the equations written out.
fn outline(html: &str) -> String {
    let mut out = Vec::new();
    for (at, _) in html.match_indices('<') {
        let rest = &html[at..];
        let b = rest.as_bytes();
        if b.len() > 4 && b[1] == b'h' && (b'1'..=b'3').contains(&b[2]) && b[3] == b'>' {
            let end = rest.find("</h").unwrap_or(rest.len());
            let indent = "  ".repeat((b[2] - b'1') as usize);
            out.push(format!("{indent}{}", &rest[4..end]));
        } else if rest.starts_with("<table class=\"steps\">") {
            let table = &rest[..rest.find("</table>").unwrap_or(rest.len())];
            let eqs: Vec<&str> = table
                .split("<td class=\"eq\">")
                .skip(1)
                .map(|c| c.split('<').next().unwrap_or(""))
                .collect();
            out.push(format!("      steps: {}", eqs.join(" ")));
        }
    }
    out.join("\n")
}

#[test]
fn structure_of_the_intersection_report() {
    insta::assert_snapshot!(outline(&report("intersection", true, &extras())));
}

#[test]
fn structure_of_the_corner_impact_report() {
    insta::assert_snapshot!(outline(&report("corner-impact", false, &extras())));
}

#[test]
fn the_record_of_the_run() {
    let text = example_text("intersection");
    let x = ReportExtras {
        date: Some("2031-02-03 10:00".into()),
        seed: Some(4242),
        ..Default::default()
    };
    let html = report("intersection", false, &x);
    assert!(html.contains(&case_hash(&text)));
    assert!(html.contains(&format!("crash {}", env!("CARGO_PKG_VERSION"))));
    assert!(html.contains("2031-02-03 10:00"));
    assert!(html.contains("4242"));
    // Deterministic: the same inputs give the same file.
    assert_eq!(html, report("intersection", false, &x));
}

#[test]
fn sha256_of_a_known_text() {
    // FIPS 180-2 test vector: SHA-256("abc").
    assert_eq!(
        case_hash("abc"),
        "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad"
    );
}

#[test]
fn every_warning_is_explained() {
    for name in EXAMPLES {
        let (_, rec) = load(name, None);
        let html = report(name, false, &extras());
        for w in &rec.warnings {
            let help = crash_report::warnings::help(w.code).unwrap_or_else(|| panic!("{} unexplained", w.code));
            let escaped = help
                .check
                .replace('&', "&amp;")
                .replace('"', "&quot;")
                .replace('<', "&lt;")
                .replace('>', "&gt;");
            assert!(html.contains(&escaped), "{name}: {} not explained", w.code);
        }
    }
}

#[test]
fn inputs_show_where_they_came_from() {
    let html = report("scene-intersection", false, &extras());
    assert!(html.contains("scene data</span>"), "no scene-derived input tagged");
    let html = report("corner-impact", false, &extras());
    assert!(
        html.contains("stiffness data</span>"),
        "no stiffness-table input tagged"
    );
    assert!(html.contains("measured</span>"));
}

#[test]
fn uncertainty_section_from_extras() {
    // No uncertain inputs and no extras: no section.
    let plain = report("intersection", false, &extras());
    assert!(!plain.contains("id=\"uncertainty\""));
    assert!(!plain.contains("href=\"#uncertainty\""), "no link to a missing section");
    // An uncertain input: the section, waiting for the Monte Carlo.
    let text = example_text("intersection").replacen("friction = 0.75", "friction = { value = 0.75, sd = 0.05 }", 1);
    let case = parse(&text);
    assert_eq!(case.uncertain.len(), 1);
    let rec = reconstruct(&case);
    let html = html_report(&case, &text, &rec, None, &extras());
    assert!(html.contains("id=\"uncertainty\""));
    assert!(html.contains("No Monte Carlo results"));
    assert!(html.contains("± 0.05"), "the uncertainty is shown with the input");
    // With results: a histogram and a tornado chart per output.
    let x = ReportExtras {
        seed: Some(7),
        samples: Some(1000),
        histograms: vec![Histogram {
            output: "U_o, impact speed, vehicle 1".into(),
            unit: "mph".into(),
            edges: vec![20.0, 22.0, 24.0, 26.0, 28.0, 30.0],
            counts: vec![40, 210, 480, 230, 40],
        }],
        tornado: vec![Tornado {
            output: "U_o, impact speed, vehicle 1".into(),
            bars: vec![
                TornadoBar {
                    input: "vehicle[1].trajectory.friction".into(),
                    share: 0.7,
                },
                TornadoBar {
                    input: "vehicle[2].trajectory.friction".into(),
                    share: 0.3,
                },
            ],
        }],
        ..extras()
    };
    let html = html_report(&case, &text, &rec, None, &x);
    assert!(html.contains("Histogram of U_o, impact speed, vehicle 1"));
    assert!(html.contains("Tornado chart of U_o, impact speed, vehicle 1"));
    assert!(html.contains("1000 samples"));
    assert!(html.contains("70 %"));
}

#[test]
fn both_modes_write_out_both_calculations() {
    let html = report("intersection", true, &extras());
    assert!(html.contains("<h3>revised (Fonda, CRASH Revisited)</h3>"));
    assert!(html.contains("<h3>crash3 (CRASH3's assumptions reinstated)</h3>"));
    assert_eq!(html.matches("<table class=\"steps\">").count(), 2);
}

/// The uncertainty section as the sampler's names reach it
/// (`vehicle[1].impact_speed`): titled with the report's own names, and a
/// table of mean, sd and percentiles, exact when the sampler's statistics
/// are given, read from the bins (marked ≈) when not.
#[test]
fn the_uncertainty_section_names_outputs_readably_and_sums_them_up() {
    let text = example_text("intersection").replacen("friction = 0.75", "friction = { value = 0.75, sd = 0.05 }", 1);
    let case = parse(&text);
    let rec = reconstruct(&case);
    let h = |name: &str| Histogram {
        output: name.into(),
        unit: "mph".into(),
        edges: vec![20.0, 22.0, 24.0, 26.0, 28.0, 30.0],
        counts: vec![40, 210, 500, 210, 40],
    };
    let x = ReportExtras {
        samples: Some(1000),
        histograms: vec![h("vehicle[1].impact_speed"), h("vehicle[2].delta_v_damage")],
        tornado: vec![Tornado {
            output: "vehicle[1].impact_speed".into(),
            bars: vec![TornadoBar {
                input: "vehicle[1].trajectory.friction".into(),
                share: 1.0,
            }],
        }],
        summaries: vec![Summary {
            output: "vehicle[1].impact_speed".into(),
            mean: 25.04,
            sd: 1.52,
            percentiles: [22.1, 25.0, 28.0],
        }],
        ..extras()
    };
    let html = html_report(&case, &text, &rec, None, &x);
    assert!(!html.contains("vehicle[1].impact_speed"), "no sampler path left");
    assert!(html.contains("Histogram of U_o, impact speed, vehicle 1 (Sedan)"));
    assert!(html.contains("Tornado chart of U_o, impact speed, vehicle 1 (Sedan)"));
    assert!(html.contains("vehicle 2 (SUV)"));
    assert!(html.contains("<th>Mean</th><th>SD</th><th>2.5 %</th><th>50 % (median)</th><th>97.5 %</th>"));
    // Exact, as given.
    assert!(html.contains("<td>25.0</td><td>1.5</td><td>22.1</td><td>25.0</td><td>28.0</td>"));
    // From the bins: symmetric about 25, the median at the centre.
    assert!(
        html.contains("<td>≈ 25.0</td>"),
        "{}",
        &html[html.find("<h3>Summary").unwrap()..][..1500]
    );
    assert!(html.contains("≈: read from the histogram's bins"));
}

#[test]
fn a_summary_from_bins_is_good_to_a_bin() {
    let h = Histogram {
        output: "x".into(),
        unit: String::new(),
        edges: vec![0.0, 1.0, 2.0, 3.0, 4.0],
        counts: vec![0, 50, 50, 0],
    };
    let m = Summary::from_histogram(&h).unwrap();
    assert!((m.mean - 2.0).abs() < 1e-12);
    assert!((m.percentiles[1] - 2.0).abs() < 1e-12);
    assert!((m.percentiles[0] - 1.05).abs() < 1e-12);
    assert!((m.percentiles[2] - 2.95).abs() < 1e-12);
    assert!((m.sd - 0.5025).abs() < 1e-3);
}

/// The recorder's section is in the contents when, and only when, a
/// vehicle has an event data recorder (issue 12): the other examples'
/// contents are unchanged.
#[test]
fn the_recorder_section_is_in_the_contents_of_a_case_with_a_recorder() {
    let link = "<li><a href=\"#recorder\">Event data recorder vs site and damage</a></li>";
    let nav = |html: &str| {
        let start = html.find("<nav>").unwrap();
        let end = html[start..].find("</nav>").unwrap() + start;
        html[start..end].to_string()
    };
    let with = report("edr-intersection", false, &extras());
    let contents = nav(&with);
    assert!(contents.contains(link), "{contents}");
    // Between the pairs and the warnings, as in the page.
    let at = |s: &str| contents.find(s).unwrap();
    assert!(at("#pairs") < at("#recorder") && at("#recorder") < at("#warnings"));
    assert!(with.contains("<section id=\"recorder\"><h2>Event data recorder vs site and damage</h2>"));
    for name in EXAMPLES.iter().filter(|n| !n.starts_with("edr")) {
        let html = report(name, false, &extras());
        assert!(!nav(&html).contains("#recorder"), "{name}");
        assert!(!html.contains("<section id=\"recorder\">"), "{name}");
    }
}
