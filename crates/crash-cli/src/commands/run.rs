//! `crash demo` and `crash run`: one reconstruction, its report or JSON.

use super::*;

/// The built-in example that `crash demo` reconstructs.
pub(crate) const DEMO: &str = include_str!("../../../../examples/intersection.toml");

pub(crate) fn run_case(
    mut case: Case,
    path: Option<&str>,
    json: bool,
    mode: Option<ModeArg>,
    style: Style,
    surveyed: &crash_case::Surveyed,
) -> Result<(), Failure> {
    if let Some(m) = mode {
        case.mode = m.into();
    }
    let (rec, notes) = reconstruct_judged(&case, !json, path);
    if json {
        print(&json_text(&crash_report::json::result_surveyed(&case, &rec, surveyed))?)
    } else {
        print(&crash_report::text::report_surveyed(
            &case,
            &rec,
            style,
            Some(&notes),
            surveyed,
        ))
    }
}
