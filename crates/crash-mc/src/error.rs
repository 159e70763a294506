//! What can stop an uncertainty analysis before it starts.

/// Why an analysis cannot run. All of these are problems of the case or
/// of the request (the command maps them to exit code 2), except
/// [`Error::ThreadPool`].
#[derive(Debug, thiserror::Error)]
pub enum Error {
    /// The case gives no input with an uncertainty.
    #[error(
        "the case has no uncertain inputs: give at least one input an uncertainty, \
         e.g. `friction = {{ value = 0.75, sd = 0.05 }}`, `{{ min = 0.7, max = 0.8 }}`, \
         `{{ min = 0.7, mode = 0.75, max = 0.8 }}` or `{{ value = 0.75, plus_minus = 0.05 }}`"
    )]
    NoUncertainInputs,
    /// An uncertain input names a field the case does not have.
    #[error("{path}: the case has no such input to vary")]
    NotInCase { path: String },
    /// A distribution that cannot be sampled.
    #[error("{path}: {rule}")]
    BadDistribution { path: String, rule: String },
    /// Refinement needs at least one pair with both halves.
    #[error(
        "no paired output has both its site and its damage value at the nominal inputs: \
         refining needs site data (run-outs, courses) and damage data (crush) for both vehicles"
    )]
    NoPairs,
    /// Zero samples asked for.
    #[error("the number of samples must be at least 1")]
    NoSamples,
    /// Zero threads asked for.
    #[error("the number of threads must be at least 1")]
    NoThreads,
    /// `--outputs` names an output that does not exist.
    #[error("--outputs: no output is named `{name}`{}; `crash mc --all --json` lists every name", closest.as_ref().map(|c| format!(" (did you mean `{c}`?)")).unwrap_or_default())]
    UnknownOutput { name: String, closest: Option<String> },
    /// The thread pool could not be built.
    #[error("cannot start the worker threads: {0}")]
    ThreadPool(String),
}

impl Error {
    /// True when the case or the request is at fault (exit code 2).
    pub fn is_invalid_input(&self) -> bool {
        !matches!(self, Error::ThreadPool(_))
    }
}
