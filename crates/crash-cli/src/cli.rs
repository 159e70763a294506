//! The command line: every command, its arguments and their help (clap).

use clap::{Parser, Subcommand, ValueEnum};
use crash_core::case::Mode;

#[derive(Parser)]
#[command(
    name = "crash",
    version = crate::build::VERSION,
    about = "Reconstruct two-vehicle collisions (CRASH, as revised by Fonda)"
)]
pub(crate) struct Cli {
    /// When to colour the report.
    #[arg(long, value_enum, default_value_t = ColorWhen::Auto, global = true)]
    pub(crate) color: ColorWhen,
    #[command(subcommand)]
    pub(crate) command: Command,
}

#[derive(Clone, Copy, ValueEnum)]
pub(crate) enum ColorWhen {
    Auto,
    Always,
    Never,
}

#[derive(Clone, Copy, ValueEnum)]
pub(crate) enum ModeArg {
    Revised,
    Crash3,
}

impl From<ModeArg> for Mode {
    fn from(m: ModeArg) -> Mode {
        match m {
            ModeArg::Revised => Mode::Revised,
            ModeArg::Crash3 => Mode::Crash3,
        }
    }
}

#[derive(Subcommand)]
pub(crate) enum Command {
    /// Reconstruct the built-in example (an intersection impact) and print the report.
    Demo {
        /// Print the JSON result instead of the report.
        #[arg(long)]
        json: bool,
        /// Override the case's mode.
        #[arg(long, value_enum)]
        mode: Option<ModeArg>,
    },
    /// Print a commented template case file (TOML).
    Example,
    /// Reconstruct CASE (.toml, .json, or - for TOML on stdin).
    Run {
        case: String,
        /// Print the result as one JSON object.
        #[arg(long)]
        json: bool,
        /// Override the case's mode.
        #[arg(long, value_enum)]
        mode: Option<ModeArg>,
    },
    /// Write a self-contained HTML report of CASE (prints well to PDF): inputs with
    /// their sources, every equation with its substitution, the pairs, the warnings,
    /// the diagrams, and, when CASE has uncertain inputs, histograms and the tornado.
    Report {
        case: String,
        /// The HTML file to write.
        #[arg(short, long, value_name = "FILE")]
        output: String,
        /// Also write out the other mode's equations.
        #[arg(long)]
        both_modes: bool,
        /// Override the case's mode.
        #[arg(long, value_enum)]
        mode: Option<ModeArg>,
        /// Samples of the Monte Carlo for the histograms (cases with uncertain inputs).
        #[arg(long, default_value_t = 20_000)]
        samples: u64,
        /// Seed of that Monte Carlo.
        #[arg(long, default_value_t = 1)]
        seed: u64,
    },
    /// Draw one diagram of CASE as SVG: the scene, the momentum diagram (the
    /// paper's Figure 1c), or a vehicle's crush profile.
    Plot {
        case: String,
        /// The scene at impact with approach and separation velocities.
        #[arg(long, group = "which")]
        scene: bool,
        /// The momentum vectors at impact and separation, the speed changes and PDOF.
        #[arg(long, group = "which")]
        momentum: bool,
        /// The crush profile of vehicle 1 or 2.
        #[arg(long, group = "which", value_name = "VEHICLE")]
        crush: Option<usize>,
        /// The SVG file to write.
        #[arg(short, long, value_name = "FILE.svg")]
        output: String,
    },
    /// Reconstruct one damage-only (or full) case per row of a CSV or JSON Lines
    /// file; every input column, the results, warnings and errors (docs/batch.md).
    Batch {
        /// Input file (.csv or .jsonl), or - for standard input.
        input: String,
        /// Output file (.csv, or .parquet when built with the parquet feature), or -.
        #[arg(short, long)]
        output: String,
        /// Override the mode of every row.
        #[arg(long, value_enum)]
        mode: Option<ModeArg>,
        /// Threads (default: all cores).
        #[arg(long)]
        threads: Option<usize>,
        /// Print the summary as JSON on stderr.
        #[arg(long)]
        json: bool,
    },
    /// The accuracy study on the bundled NHTSA barrier tests: each test's impact
    /// speed predicted from its crush with the same vehicle's other tests
    /// (leave one out), against generic coefficients (docs/accuracy.md).
    Accuracy {
        /// Print JSON instead of the tables.
        #[arg(long, conflicts_with = "markdown")]
        json: bool,
        /// Print the tables as Markdown (as docs/accuracy.md shows them).
        #[arg(long)]
        markdown: bool,
    },
    /// The synthetic-truth study: random collisions with a known truth, measured
    /// with the stated errors and reconstructed; errors of each branch, the
    /// combined and the refined estimates, coverage of the 95 % intervals, and
    /// refine's verdicts on planted errors (docs/validation.md).
    Validate {
        /// Number of synthetic cases.
        #[arg(long, value_name = "N", default_value_t = 400, value_parser = clap::value_parser!(u64).range(1..=1_000_000))]
        cases: u64,
        /// Seed: the same seed gives the same study whatever the number of threads.
        #[arg(long, value_name = "S", default_value_t = 1)]
        seed: u64,
        /// Monte Carlo samples per case for the crash mc intervals (0: none).
        #[arg(long, value_name = "M", default_value_t = 2000)]
        samples: u64,
        /// Share of near-axial impacts (course lines 6–20° apart), 0 to 1.
        #[arg(long, value_name = "SHARE", default_value_t = 0.0)]
        near_axial: f64,
        /// Print the summary as JSON instead of the markdown tables.
        #[arg(long)]
        json: bool,
        /// Write summary.md, summary.json and the SVG figures into DIR.
        #[arg(short = 'o', long = "output", value_name = "DIR")]
        output: Option<String>,
        /// Worker threads (default: one per core).
        #[arg(long, value_name = "T", value_parser = clap::value_parser!(u64).range(1..=1024))]
        threads: Option<u64>,
    },
    /// A local web page on 127.0.0.1 to edit a case and see the results, pairs,
    /// warnings and diagrams update as you type (docs/serve.md).
    Serve {
        /// Port on 127.0.0.1 (0 picks a free one).
        #[arg(long, default_value_t = 8087)]
        port: u16,
    },
    /// Write the page as a static site into DIR (index.html, engine.js, the
    /// examples): it computes in the browser, from file:// or any static host,
    /// with no server (docs/web.md; the engine is built by scripts/web/build.sh).
    Web {
        #[arg(short = 'o', long = "output", value_name = "DIR")]
        output: String,
        /// The built engine's folder (default: CRASH_WEB_ENGINE, else
        /// web-engine in the target directory of this binary).
        #[arg(long, value_name = "DIR")]
        engine: Option<String>,
    },
    /// Reconstruct CASE in both modes and show the differences.
    Compare {
        case: String,
        /// Print both results and the differences as JSON.
        #[arg(long)]
        json: bool,
    },
    /// Stiffness coefficients: find a vehicle in the bundled NHTSA frontal
    /// barrier tests ("honda civic 2003"), or fit A and B to your own tests.
    Stiffness {
        /// Make, model and year to look for (forgiving of case, spacing and small typos).
        #[arg(required_unless_present = "fit")]
        query: Option<String>,
        /// Fit A and B by least squares to the barrier tests in FILE (CSV with
        /// the bundled file's columns: mass_kg, speed_kmh, widths and crush in mm).
        #[arg(long, value_name = "FILE", conflicts_with = "query")]
        fit: Option<String>,
        /// Print JSON.
        #[arg(long)]
        json: bool,
        /// Intercept V_o in mph: assumed for every test of the lookup
        /// (default 5); with --fit, held at this value and B alone fitted
        /// (default: V_o fitted too).
        #[arg(long, value_name = "MPH", allow_negative_numbers = true)]
        intercept: Option<f64>,
        /// List at most this many matching vehicles.
        #[arg(long, default_value_t = 10)]
        limit: usize,
    },
    /// Monte Carlo over the reconstruction: draw the uncertain inputs of
    /// CASE, reconstruct each sample, and give every output's mean, sd,
    /// percentiles, histogram and the samples with no value (docs/monte-carlo.md).
    Mc {
        case: String,
        /// Number of samples (at least 1).
        #[arg(long, value_name = "N", value_parser = clap::value_parser!(u64).range(1..))]
        samples: u64,
        /// Seed of the random generator: the same seed gives the same result
        /// whatever the number of threads.
        #[arg(long, value_name = "S", default_value_t = 1)]
        seed: u64,
        /// Print the result as one JSON object (with the histograms).
        #[arg(long)]
        json: bool,
        /// Worker threads (default: one per core).
        #[arg(long, value_name = "T", value_parser = clap::value_parser!(u64).range(1..=1024))]
        threads: Option<u64>,
        /// Propagate the stated input uncertainties only. By default each
        /// branch's model-error prior (the pair check's, docs/output.md) is
        /// sampled with them, so that the intervals cover the truth.
        #[arg(long)]
        inputs_only: bool,
        /// Track these outputs only (comma-separated names as in the JSON,
        /// e.g. `vehicle[1].impact_speed,restitution.site`). Default: the
        /// paired outputs, impact speeds, delta-V, PDOF, energies and
        /// restitution.
        #[arg(long, value_name = "NAMES", value_delimiter = ',', conflicts_with = "all")]
        outputs: Option<Vec<String>>,
        /// Track every output (75 for two vehicles).
        #[arg(long)]
        all: bool,
    },
    /// Derivatives of every output with respect to every uncertain input of
    /// CASE, their shares of the output's variance, and the range method's
    /// extremes over the corners of the inputs' box.
    Sensitivity {
        case: String,
        /// Print the result as one JSON object.
        #[arg(long)]
        json: bool,
    },
    /// Simulate each vehicle's run-out from the reconstruction's separation
    /// state to rest (a 3-DOF vehicle on four tyres, docs/simulation.md): the
    /// rest position and heading, time, distance and rotation, the residual
    /// against the surveyed rest, and the separation state that reaches it.
    Simulate {
        case: String,
        /// Only this vehicle (1 or 2).
        #[arg(long, value_name = "N")]
        vehicle: Option<usize>,
        /// Write the path as CSV (t, x, y, heading, speed, yaw rate) in the case's units.
        #[arg(short = 'o', long = "output", value_name = "FILE.csv")]
        output: Option<String>,
    },
    /// Adjust the uncertain inputs of CASE within their uncertainty so that
    /// the paired outputs (site against damage data) agree.
    Refine {
        case: String,
        /// Print the result as one JSON object.
        #[arg(long)]
        json: bool,
        /// Write the refined case (the original text, each uncertain value
        /// replaced by its refined one, the uncertainty kept) to FILE.
        #[arg(short = 'o', long = "output", value_name = "FILE")]
        output: Option<String>,
    },
}
