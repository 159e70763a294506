//! `crash report` and `crash plot`: the HTML report and the diagrams.

use super::*;

pub(crate) fn report(
    case: &str,
    output: &str,
    both_modes: bool,
    mode: Option<ModeArg>,
    samples: u64,
    seed: u64,
) -> Result<(), Failure> {
    let path = case;
    let (mut case, text, scenes) = load_with_text(path)?;
    if let Some(m) = mode {
        case.mode = m.into();
    }
    let (rec, notes) = reconstruct_judged(&case, true, Some(path));
    let other = both_modes.then(|| {
        let mut c = case.clone();
        c.mode = crash_report::html::other_mode(case.mode);
        reconstruct_judged(&c, false, None).0
    });
    let mut extras = crash_report::html::ReportExtras {
        date: Some(utc_now()),
        command: Some(std::env::args().collect::<Vec<_>>().join(" ")),
        agreement: Some(notes),
        scene: scenes,
        ..Default::default()
    };
    if !case.uncertain.is_empty() && samples > 0 {
        let opts = crash_mc::mc::McOptions {
            samples,
            seed,
            threads: None,
            model_error: true,
            outputs: crash_mc::outputs::Selection::Default,
        };
        if let Ok(mc) = crash_mc::mc::run(&case, &opts) {
            extras.seed = Some(seed);
            extras.samples = Some(samples);
            for o in &mc.outputs {
                let Some(h) = &o.histogram else { continue };
                if o.sd.is_none_or(|sd| sd <= 0.0) || !MAIN_OUTPUTS.contains(&o.key) {
                    continue;
                }
                extras.histograms.push(crash_report::html::Histogram {
                    output: o.name.clone(),
                    unit: o.unit.to_string(),
                    edges: (0..=h.counts.len()).map(|k| h.lo + k as f64 * h.width).collect(),
                    counts: h.counts.clone(),
                });
                // The sampler's own statistics, not the bins' estimate.
                extras.summaries.extend(crash_report::html::Summary::of(o));
            }
        }
        if let Ok(sens) = crash_mc::sensitivity::sensitivity(&case) {
            for o in &sens.outputs {
                if !MAIN_OUTPUTS.iter().any(|k| o.name.ends_with(k)) {
                    continue;
                }
                let bars = o
                    .effects
                    .iter()
                    .filter_map(|e| {
                        e.share.map(|share| crash_report::html::TornadoBar {
                            input: e.path.clone(),
                            share,
                        })
                    })
                    .collect::<Vec<_>>();
                if !bars.is_empty() {
                    extras.tornado.push(crash_report::html::Tornado {
                        output: o.name.clone(),
                        bars,
                    });
                }
            }
        }
    }
    let html = crash_report::html_report(&case, &text, &rec, other.as_ref(), &extras);
    write_file(output, &html)?;
    let uncertainty = match extras.samples {
        Some(n) => format!(", with {n} Monte Carlo samples (seed {seed})"),
        None => String::new(),
    };
    wrote(&format!("the HTML report of {path}{uncertainty}"), output)
}

/// Say on stderr what was written where (stdout stays for the data).
pub(crate) fn wrote(what: &str, path: &str) -> Result<(), Failure> {
    let _ = writeln!(anstream::stderr(), "wrote {path}: {what}");
    Ok(())
}

/// The outputs whose histograms and tornado the report draws.
pub(crate) const MAIN_OUTPUTS: [&str; 4] = ["impact_speed", "delta_v", "delta_v_damage", "impact_speed_damage"];

pub(crate) fn plot(case: &str, scene: bool, momentum: bool, crush: Option<usize>, output: &str) -> Result<(), Failure> {
    let path = case;
    let (case, scenes) = load_with_scenes(case)?;
    let which = match (scene, momentum, crush) {
        (_, true, _) => crash_report::svg::Plot::Momentum,
        (_, _, Some(n @ (1 | 2))) => crash_report::svg::Plot::Crush(n - 1),
        (_, _, Some(n)) => return Err(Failure::Invalid(format!("--crush {n}: the vehicle is 1 or 2"))),
        _ => crash_report::svg::Plot::Scene,
    };
    let what = match which {
        crash_report::svg::Plot::Momentum => "the momentum diagram".to_string(),
        crash_report::svg::Plot::Crush(i) => format!("the crush profile of vehicle {}", i + 1),
        _ => "the scene at impact".to_string(),
    };
    let rec = reconstruct(&case);
    let svg = crash_report::svg::plot_svg_surveyed(&case, &rec, which, &scenes);
    if output.to_ascii_lowercase().ends_with(".png") {
        write_png(output, &svg)?;
    } else {
        write_file(output, &svg)?;
    }
    wrote(&format!("{what} of {path}"), output)
}

#[cfg(feature = "png")]
pub(crate) fn write_png(path: &str, svg: &str) -> Result<(), Failure> {
    let png = crash_report::svg::svg_to_png(svg, 2.0).map_err(Failure::Other)?;
    super::write_bytes(path, &png)
}

#[cfg(not(feature = "png"))]
pub(crate) fn write_png(path: &str, _svg: &str) -> Result<(), Failure> {
    Err(Failure::Invalid(format!(
        "{path}: this build writes SVG only; build with the png feature (cargo run --release --features png -- plot …) or convert the SVG (rsvg-convert)"
    )))
}
