//! `crash`: reconstruct a two-vehicle collision from site and damage data.
//!
//! Thin on purpose: parse the command line (`cli`), load the case
//! (crash-case), run the command (`commands`, one family a file), map
//! errors to exit codes (0 done, 2 invalid case or command line, 1 anything
//! else).
#![forbid(unsafe_code)]

mod build;
mod cli;
mod commands;

use clap::Parser;
use cli::{Cli, ColorWhen, Command};
use commands::*;
use crash_core::case::Mode;
use crash_report::text::Style;
use std::io::Write;
use std::process::ExitCode;

fn run(cli: Cli) -> Result<(), Failure> {
    let style = Style { color: true }; // anstream strips it where the terminal has none
    match cli.command {
        Command::Demo { json, mode } => {
            let case = crash_case::parse_case(DEMO, crash_case::Format::Toml)
                .map_err(|e| Failure::Other(format!("the built-in example is invalid (a bug):\n{e}")))?;
            run_case(case, None, json, mode, style, &[None, None])
        }
        Command::Example => print(crash_case::TEMPLATE),
        Command::Run { case, json, mode } => {
            let (loaded, scenes) = load_with_scenes(&case)?;
            run_case(loaded, Some(&case), json, mode, style, &scenes)
        }
        Command::Stiffness {
            query,
            fit,
            json,
            intercept,
            limit,
        } => stiffness(query, fit, json, intercept, limit),
        Command::Mc {
            case,
            samples,
            seed,
            json,
            threads,
            inputs_only,
            outputs,
            all,
        } => {
            let selection = match (outputs, all) {
                (_, true) => crash_mc::outputs::Selection::All,
                (Some(names), false) => crash_mc::outputs::Selection::Named(names),
                (None, false) => crash_mc::outputs::Selection::Default,
            };
            monte_carlo(&case, samples, seed, json, threads, inputs_only, selection)
        }
        Command::Sensitivity { case, json } => sensitivity(&case, json),
        Command::Report {
            case,
            output,
            both_modes,
            mode,
            samples,
            seed,
        } => report(&case, &output, both_modes, mode, samples, seed),
        Command::Plot {
            case,
            scene,
            momentum,
            crush,
            output,
        } => plot(&case, scene, momentum, crush, &output),
        Command::Batch {
            input,
            output,
            mode,
            threads,
            json,
        } => batch(&input, &output, mode, threads, json),
        Command::Accuracy { json, markdown } => accuracy(json, markdown),
        Command::Validate {
            cases,
            seed,
            samples,
            near_axial,
            json,
            output,
            threads,
        } => validate(cases, seed, samples, near_axial, json, output, threads),
        Command::Serve { port } => {
            crash_serve::serve(std::net::SocketAddr::from(([127, 0, 0, 1], port)), Default::default())
                .map_err(|e| Failure::Invalid(e.to_string()))
        }
        Command::Web { output, engine } => web(&output, engine.as_deref()),
        Command::Refine { case, json, output } => refine(&case, json, output),
        Command::Simulate { case, vehicle, output } => simulate_case(&case, vehicle, output.as_deref()),
        Command::Compare { case, json } => {
            let case = load(&case)?;
            let (mut rev, mut c3) = (case.clone(), case.clone());
            rev.mode = Mode::Revised;
            c3.mode = Mode::Crash3;
            let (a, b) = (
                reconstruct_judged(&rev, false, None).0,
                reconstruct_judged(&c3, false, None).0,
            );
            if json {
                print(&json_text(&crash_report::compare::json(&case, &a, &b))?)
            } else {
                print(&crash_report::compare::report(&case, &a, &b, style))
            }
        }
    }
}

fn main() -> ExitCode {
    build::hand_over(); // the x86-64-v3 build, when it is there and the processor has AVX2
    let cli = Cli::parse_from(build::args()); // exits 2 on a bad command line, 0 for --help
    match cli.color {
        ColorWhen::Auto => {}
        ColorWhen::Always => anstream::ColorChoice::Always.write_global(),
        ColorWhen::Never => anstream::ColorChoice::Never.write_global(),
    }
    match run(cli) {
        Ok(()) => ExitCode::SUCCESS,
        Err(Failure::Invalid(msg)) => {
            let _ = writeln!(anstream::stderr(), "error: {msg}");
            ExitCode::from(2)
        }
        Err(Failure::Other(msg)) => {
            let _ = writeln!(anstream::stderr(), "error: {msg}");
            ExitCode::from(1)
        }
    }
}
