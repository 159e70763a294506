//! `crash mc`, `crash sensitivity` and `crash refine`.

use super::*;

/// An uncertainty analysis that cannot start: the case or the request is at
/// fault (exit 2), except a thread pool that cannot start (exit 1).
pub(crate) fn analysis_failure(path: &str, e: crash_mc::Error) -> Failure {
    if e.is_invalid_input() {
        Failure::Invalid(format!("{path}: {e}"))
    } else {
        Failure::Other(e.to_string())
    }
}

pub(crate) fn monte_carlo(
    path: &str,
    samples: u64,
    seed: u64,
    json: bool,
    threads: Option<u64>,
    inputs_only: bool,
    outputs: crash_mc::outputs::Selection,
) -> Result<(), Failure> {
    use indicatif::{ProgressBar, ProgressDrawTarget, ProgressStyle};
    use std::io::IsTerminal;
    use std::time::{Duration, Instant};
    let case = load(path)?;
    let options = crash_mc::McOptions {
        samples,
        seed,
        threads: threads.map(|t| t as usize),
        model_error: !inputs_only,
        outputs,
    };
    // A progress bar on stderr, when it is a terminal, once the run has
    // lasted a second.
    let start = Instant::now();
    let bar = std::io::stderr()
        .is_terminal()
        .then(|| ProgressBar::with_draw_target(Some(samples), ProgressDrawTarget::hidden()));
    let mut shown = false;
    let mut progress = |done: u64| {
        if let Some(bar) = &bar {
            if !shown && start.elapsed() > Duration::from_secs(1) {
                shown = true;
                if let Ok(style) =
                    ProgressStyle::with_template("{bar:40} {human_pos}/{human_len} samples ({percent} %), {eta} left")
                {
                    bar.set_style(style);
                }
                bar.set_draw_target(ProgressDrawTarget::stderr());
            }
            bar.set_position(done);
        }
    };
    let result = crash_mc::mc::run_with_progress(&case, &options, &mut progress);
    if let Some(bar) = &bar {
        bar.finish_and_clear();
    }
    let mc = result.map_err(|e| analysis_failure(path, e))?;
    if json {
        print(&json_text(
            &serde_json::to_value(&mc).map_err(|e| Failure::Other(e.to_string()))?,
        )?)
    } else {
        let timing = crash_report::analysis::Timing {
            seconds: start.elapsed().as_secs_f64(),
            threads: options
                .threads
                .unwrap_or_else(|| std::thread::available_parallelism().map_or(1, |n| n.get())),
        };
        print(&crash_report::analysis::mc_text(&mc, Some(timing)))
    }
}

pub(crate) fn sensitivity(path: &str, json: bool) -> Result<(), Failure> {
    let case = load(path)?;
    let sens = crash_mc::sensitivity(&case).map_err(|e| analysis_failure(path, e))?;
    if json {
        print(&json_text(
            &serde_json::to_value(&sens).map_err(|e| Failure::Other(e.to_string()))?,
        )?)
    } else {
        print(&crash_report::analysis::sensitivity_text(&sens))
    }
}

pub(crate) fn refine(path: &str, json: bool, output: Option<String>) -> Result<(), Failure> {
    // The refined file is written from the case's own text: read it once
    // (standard input cannot be read twice), then validate it as `load` does.
    // With its surveyed scenes: the pair "spin analysis vs simulation" is
    // evidence too (docs/simulation.md).
    let ((case, scenes), text) = match (&output, path) {
        (None, _) => (load_with_scenes(path)?, None),
        (Some(_), "-") => {
            let (text, _) = crash_case::read_case_text("-").map_err(|e| Failure::Invalid(e.to_string()))?;
            let read = crash_case::parse_case_with_scenes(&text, crash_case::Format::Toml).map_err(|e| {
                Failure::Invalid(format!(
                    "-: {e}\n(standard input is read as TOML; give a .json path for JSON)"
                ))
            })?;
            (read, Some((text, crash_case::Format::Toml)))
        }
        (Some(_), _) => {
            let read = load_with_scenes(path)?;
            let (text, format) = crash_case::read_case_text(path).map_err(|e| Failure::Invalid(e.to_string()))?;
            (read, Some((text, format)))
        }
    };
    let refinement = crash_mc::refine_surveyed(&case, &scenes).map_err(|e| analysis_failure(path, e))?;
    let written = match (&output, &text) {
        (Some(out), Some((text, format))) => {
            let rewritten = crash_mc::rewrite::refined_text(text, *format, &case, &refinement)
                .map_err(|e| Failure::Other(format!("cannot write the refined case: {e}")))?;
            super::write_file(out, &rewritten.text)?;
            Some((out.clone(), rewritten))
        }
        _ => None,
    };
    if json {
        let mut value = serde_json::to_value(&refinement).map_err(|e| Failure::Other(e.to_string()))?;
        if let (Some(obj), Some((out, r))) = (value.as_object_mut(), &written) {
            obj.insert(
                "refined_case".into(),
                serde_json::json!({"path": out, "kept_uncertainty": r.kept_uncertainty, "notes": r.notes}),
            );
        }
        print(&json_text(&value)?)
    } else {
        let mut report = crash_report::analysis::refine_text(&refinement);
        if let Some((out, r)) = &written {
            report.push_str(&format!(
                "\nRefined case written to {out}{}.\n",
                if r.kept_uncertainty {
                    " (each uncertain value replaced, its uncertainty kept)"
                } else {
                    ""
                }
            ));
            for n in &r.notes {
                report.push_str(&format!("Note: {n}.\n"));
            }
        }
        print(&report)
    }
}
