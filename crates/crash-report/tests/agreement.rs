//! The pair-agreement check in the reports (issue 9, finding 3.9): the
//! verdict in the pairs table, the drivers after the warnings, the
//! suggestion to run `crash refine`.

mod common;

use common::parse;
use crash_core::reconstruct::reconstruct;
use crash_report::agreement::{AgreementNotes, Basis, Driver};
use crash_report::text::{report, report_with, Style};
use crash_report::{html_report, ReportExtras};

/// The template's verdicts with one made-up driver, as crash-mc would fill them.
fn template_notes() -> (
    crash_core::case::Case,
    crash_core::reconstruct::Reconstruction,
    AgreementNotes,
) {
    let case = parse(crash_case::TEMPLATE);
    let rec = reconstruct(&case);
    let mut notes = AgreementNotes::of(&case, &rec);
    notes.case_path = Some("my case.toml".into());
    let bad = notes
        .pairs
        .iter_mut()
        .find(|p| p.verdict.disagrees)
        .expect("a pair disagrees");
    assert_eq!(bad.quantity, "impact force, vehicle 1");
    bad.drivers.push(Driver {
        input: "vehicle[1].damage.stiffness.B".into(),
        unit: "lb/in^2".into(),
        sd: 6.0,
        effect: -1234.5,
    });
    (case, rec, notes)
}

#[test]
fn the_verdicts_are_the_cores() {
    let (case, rec, notes) = template_notes();
    // One note per pair with both halves; the one that disagrees is the warning's.
    assert_eq!(
        notes.pairs.len(),
        rec.pairs().iter().filter(|p| p.difference().is_some()).count()
    );
    assert_eq!(notes.basis, Basis::Typical);
    let w = rec.warnings.iter().find(|w| w.code == "pairs_disagree").unwrap();
    for p in &notes.pairs {
        assert_eq!(
            w.message.contains(&format!("{}:", p.quantity)),
            p.verdict.disagrees,
            "{}",
            p.quantity
        );
        assert!((p.verdict.limit - 2.0 * p.verdict.sigma).abs() <= 1e-9 * p.verdict.limit.abs());
    }
    assert!(case.uncertain.is_empty());
}

#[test]
fn the_text_report_names_the_drivers_and_the_next_step() {
    let (case, rec, notes) = template_notes();
    let style = Style { color: false };
    let text = report_with(&case, &rec, style, Some(&notes));
    let at = text
        .find("The inputs that would move the pairs that disagree most")
        .expect("the section");
    assert!(
        text[..at].contains("[pairs_disagree] 1 pair disagrees"),
        "after the warnings"
    );
    let section = &text[at..];
    assert!(
        section.contains("impact force, vehicle 1 (difference -30214 lb, ±27517 lb allowed):"),
        "{section}"
    );
    assert!(
        section.contains("vehicle[1].damage.stiffness.B (sd 6 lb/in^2): -1234 lb per sd"),
        "{section}"
    );
    assert!(section.contains("run `crash refine my case.toml`"), "{section}");
    // Without notes: the warning alone, as before.
    let plain = report(&case, &rec, style);
    assert!(plain.contains("[pairs_disagree]") && !plain.contains("would move"));
    // A case whose pairs agree has no section even with notes.
    let ok = parse(&common::example_text("oblique-front-to-side"));
    let ok_rec = reconstruct(&ok);
    let ok_notes = AgreementNotes::of(&ok, &ok_rec);
    assert!(!report_with(&ok, &ok_rec, style, Some(&ok_notes)).contains("would move"));
}

#[test]
fn the_html_report_marks_the_pair_and_lists_the_drivers() {
    let (case, rec, notes) = template_notes();
    let text = crash_case::TEMPLATE;
    // Without extras: the verdicts against the model errors, no drivers.
    let html = html_report(&case, text, &rec, None, &ReportExtras::default());
    assert!(html.contains("2.2 σ, disagrees"), "the force pair is marked");
    assert_eq!(html.matches(", disagrees").count(), 1);
    assert!(html.contains("<th>tolerance</th>") && html.contains("±27517 lb"));
    assert!(!html.contains("The inputs that would move them most"));
    // With the notes: the drivers and the next step inside the warning.
    let extras = ReportExtras {
        agreement: Some(notes),
        ..Default::default()
    };
    let html = html_report(&case, text, &rec, None, &extras);
    let warn = &html[html.find("[pairs_disagree]").unwrap()..];
    let warn = &warn[..warn.find("</div>").unwrap()];
    assert!(warn.contains("The inputs that would move them most"), "{warn}");
    assert!(
        warn.contains("vehicle[1].damage.stiffness.B (sd 6 lb/in^2): -1234 lb per sd"),
        "{warn}"
    );
    assert!(warn.contains("crash refine my case.toml"), "{warn}");
}
