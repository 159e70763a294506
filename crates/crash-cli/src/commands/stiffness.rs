//! `crash stiffness`: the NHTSA tests and barrier-line fits.

use super::*;

pub(crate) fn stiffness(
    query: Option<String>,
    fit: Option<String>,
    json: bool,
    intercept: Option<f64>,
    limit: usize,
) -> Result<(), Failure> {
    if let Some(v) = intercept.filter(|v| !(v.is_finite() && *v >= 0.0)) {
        return Err(Failure::Invalid(format!("--intercept {v}: V_o is a speed ≥ 0 mph")));
    }
    let text = if let Some(path) = fit {
        let bytes = std::fs::read(&path).map_err(|e| Failure::Invalid(format!("{path}: cannot read: {e}")))?;
        // Excel saves CSV with a byte-order mark (issue 16).
        let csv = crash_case::text::decode(bytes).map_err(|e| Failure::Invalid(format!("{path}: {e}")))?;
        // --intercept holds V_o and fits B alone; without it V_o is fitted too.
        let held = intercept.map(|v| v * crash_core::units::MPH);
        crash_stiffness::report::fit_report_with(&csv, json, held)
            .map_err(|e| Failure::Invalid(format!("{path}: {e}")))?
    } else {
        let query = query.unwrap_or_default();
        let opts = crash_stiffness::report::ReportOptions {
            intercept: intercept.unwrap_or(5.0) * crash_core::units::MPH,
            limit,
            json,
            ..Default::default()
        };
        crash_stiffness::report::stiffness_report(&query, &opts).map_err(|e| Failure::Invalid(e.to_string()))?
    };
    print(&text)
}
