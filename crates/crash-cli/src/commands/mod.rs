//! The commands, one family a file, and what they share: loading a case,
//! printing, the failure that maps to an exit code.

mod batch;
mod plain;
mod report;
mod run;
mod simulate;
mod stiffness;
mod uncertainty;
mod validate;
mod web;

pub(crate) use batch::{accuracy, batch};
pub(crate) use report::{plot, report};
pub(crate) use run::{run_case, DEMO};
pub(crate) use simulate::simulate_case;
pub(crate) use stiffness::stiffness;
pub(crate) use uncertainty::{monte_carlo, refine, sensitivity};
pub(crate) use validate::validate;
pub(crate) use web::web;

use crate::cli::ModeArg;
use crash_case::CaseError;
use crash_core::case::Case;
use crash_core::reconstruct::{reconstruct, Reconstruction};
use crash_report::agreement::AgreementNotes;
use crash_report::text::Style;
use std::io::Write;

/// A failure, with the exit code it maps to.
pub(crate) enum Failure {
    Invalid(String),
    Other(String),
}

pub(crate) fn load(path: &str) -> Result<Case, Failure> {
    crash_case::load_case(path).map_err(|e| load_failure(path, e))
}

/// [`load`], with each vehicle's surveyed scene (for the scene diagram).
pub(crate) fn load_with_scenes(path: &str) -> Result<(Case, crash_case::Surveyed), Failure> {
    crash_case::load_case_with_scenes(path).map_err(|e| load_failure(path, e))
}

/// Every failure to read a case (no such file, a directory, not UTF-8,
/// bad syntax, broken rules) is an invalid case: exit 2.
fn load_failure(path: &str, e: CaseError) -> Failure {
    let hint = match &e {
        CaseError::Syntax { .. } if path == "-" => "\n(standard input is read as TOML; give a .json path for JSON)",
        _ => "",
    };
    Failure::Invalid(format!("{path}: {e}{hint}"))
}

/// A pipe whose reader has gone: Linux's EPIPE; on Windows also
/// ERROR_NO_DATA (232) and ERROR_PIPE_NOT_CONNECTED (233), which `more`
/// or `head` quitting early give and std does not count as a broken pipe.
fn closed_pipe(e: &std::io::Error) -> bool {
    e.kind() == std::io::ErrorKind::BrokenPipe || (cfg!(windows) && matches!(e.raw_os_error(), Some(232 | 233)))
}

pub(crate) fn print(text: &str) -> Result<(), Failure> {
    let mut out = anstream::stdout();
    match out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
        Ok(()) => Ok(()),
        // A closed pipe (crash run … | head) is not a failure of the reconstruction.
        Err(e) if closed_pipe(&e) => Ok(()),
        Err(e) => Err(Failure::Other(format!("cannot write the output: {e}"))),
    }
}

pub(crate) fn json_text(value: &serde_json::Value) -> Result<String, Failure> {
    serde_json::to_string_pretty(value)
        .map(|s| s + "\n")
        .map_err(|e| Failure::Other(e.to_string()))
}

/// Reconstruct, and judge the pairs with the spread of the case's uncertain
/// inputs (when it has any) in place of the model errors alone; with
/// `drivers`, also find the inputs that would move the pairs that disagree
/// most. `path` is the case file as named, for the `crash refine` suggestion.
pub(crate) fn reconstruct_judged(case: &Case, drivers: bool, path: Option<&str>) -> (Reconstruction, AgreementNotes) {
    let (rec, mut notes) = crash_mc::agreement::reconstruct_judged(case, drivers);
    notes.case_path = path.filter(|p| *p != "-").map(str::to_string);
    (rec, notes)
}

/// Read a case file (or `-`) with its text, which the report hashes.
pub(crate) fn load_with_text(path: &str) -> Result<(Case, String, crash_case::Surveyed), Failure> {
    let (text, format) = crash_case::read_case_text(path).map_err(|e| Failure::Invalid(e.to_string()))?;
    let (case, scenes) =
        crash_case::parse_case_with_scenes(&text, format).map_err(|e| Failure::Invalid(format!("{path}: {e}")))?;
    Ok((case, text, scenes))
}

/// Now, in UTC, as "YYYY-MM-DD HH:MM UTC" (for the report's reproducibility line).
pub(crate) fn utc_now() -> String {
    let secs = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs())
        .unwrap_or(0);
    let (days, rem) = ((secs / 86_400) as i64, secs % 86_400);
    // Civil date from days since 1970-01-01 (H. Hinnant's algorithm).
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let day = doy - (153 * mp + 2) / 5 + 1;
    let month = if mp < 10 { mp + 3 } else { mp - 9 };
    let year = yoe + era * 400 + i64::from(month <= 2);
    format!(
        "{year:04}-{month:02}-{day:02} {:02}:{:02} UTC",
        rem / 3600,
        rem % 3600 / 60
    )
}

/// Write `text` to `path`: whole or not at all.
pub(crate) fn write_file(path: &str, text: &str) -> Result<(), Failure> {
    write_bytes(path, text.as_bytes())
}

/// Write `bytes` to `path` whole or not at all: into a temporary file
/// beside it, then renamed over it. A file that cannot be replaced (on
/// Windows: open in another program, such as a report open in a browser or
/// Word) is left as it was, and the message says so (issue 16). A device
/// or a pipe (`/dev/null`, a FIFO) is written directly.
pub(crate) fn write_bytes(path: &str, bytes: &[u8]) -> Result<(), Failure> {
    use std::io::Write;
    let target = std::path::Path::new(path);
    let dir = match target.parent() {
        Some(p) if !p.as_os_str().is_empty() => p,
        _ => std::path::Path::new("."),
    };
    let failed = |e: &dyn std::fmt::Display| Failure::Other(format!("cannot write {path}: {e}"));
    // A device or a pipe (`-o /dev/null`, a FIFO) is written as it is: a
    // file renamed over it would replace the device itself.
    if std::fs::metadata(target).is_ok_and(|m| !m.is_file() && !m.is_dir()) {
        let mut device = std::fs::OpenOptions::new()
            .write(true)
            .open(target)
            .map_err(|e| failed(&e))?;
        return device.write_all(bytes).map_err(|e| failed(&e));
    }
    let mut builder = tempfile::Builder::new();
    builder.prefix(".crash-").suffix(".tmp");
    #[cfg(unix)]
    {
        // The permissions of a file written plainly (tempfile's own are 0600).
        use std::os::unix::fs::PermissionsExt;
        builder.permissions(std::fs::Permissions::from_mode(0o644));
    }
    let mut temp = builder.tempfile_in(dir).map_err(|e| failed(&e))?;
    temp.write_all(bytes).map_err(|e| failed(&e))?;
    temp.persist(target).map_err(|e| {
        Failure::Other(format!(
            "cannot write {path}: {} (is it open in another program?); the file is unchanged",
            e.error
        ))
    })?;
    Ok(())
}
