//! `crash batch` and `crash accuracy`.

use super::*;

pub(crate) fn batch(
    input: &str,
    output: &str,
    mode: Option<ModeArg>,
    threads: Option<usize>,
    json: bool,
) -> Result<(), Failure> {
    let mut options = crash_batch::BatchOptions {
        threads,
        ..Default::default()
    };
    if let Some(m) = mode {
        options.mode = m.into();
    }
    let summary = crash_batch::run_batch(input, output, &options).map_err(|e| {
        if e.is_invalid_input() {
            Failure::Invalid(e.to_string())
        } else {
            Failure::Other(e.to_string())
        }
    })?;
    let text = if json {
        serde_json::to_string_pretty(&summary.to_json()).unwrap_or_default() + "\n"
    } else {
        summary.to_string()
    };
    let _ = write!(anstream::stderr(), "{text}");
    Ok(())
}

pub(crate) fn accuracy(json: bool, markdown: bool) -> Result<(), Failure> {
    let (md, value) = crash_batch::accuracy_report(&Default::default()).map_err(|e| Failure::Other(e.to_string()))?;
    if json {
        print(&json_text(&value)?)
    } else if markdown {
        print(&md)
    } else {
        print(&super::plain::plain(&md))
    }
}
