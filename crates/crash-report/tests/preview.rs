//! Not a check: writes every example's diagrams and HTML report to
//! `target/report-preview/` for a person to look at
//! (`cargo test -p crash-report --test preview -- --ignored`; with
//! `--features png` each diagram as a PNG too).

mod common;

use common::{example_text, load, EXAMPLES};
use crash_report::html::other_mode;
use crash_report::{html_report, plot_svg, Plot, ReportExtras};

#[test]
#[ignore]
fn write_previews() {
    let dir = format!("{}/../../target/report-preview", env!("CARGO_MANIFEST_DIR"));
    std::fs::create_dir_all(&dir).unwrap();
    for name in EXAMPLES {
        let (case, rec) = load(name, None);
        let other_mode = other_mode(case.mode);
        let (_, other) = load(name, Some(other_mode));
        for (which, tag) in [
            (Plot::Scene, "scene"),
            (Plot::Momentum, "momentum"),
            (Plot::Crush(0), "crush1"),
            (Plot::Crush(1), "crush2"),
        ] {
            let svg = plot_svg(&case, &rec, which);
            #[cfg(feature = "png")]
            std::fs::write(
                format!("{dir}/{name}-{tag}.png"),
                crash_report::svg::svg_to_png(&svg, 1.0).unwrap(),
            )
            .unwrap();
            std::fs::write(format!("{dir}/{name}-{tag}.svg"), svg).unwrap();
        }
        let extras = ReportExtras {
            date: Some("2025-01-01".into()),
            ..Default::default()
        };
        let html = html_report(&case, &example_text(name), &rec, Some(&other), &extras);
        std::fs::write(format!("{dir}/{name}.html"), html).unwrap();
    }
}
