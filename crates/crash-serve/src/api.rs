//! The routes: the page and the JSON API, as a pure function of the request
//! ([`handle`]), so that every answer can be tested without a socket.
//!
//! | route | body | answer |
//! | --- | --- | --- |
//! | `GET /` | | the page (HTML, inline CSS and JS) |
//! | `GET /api/example` | | the example case (`crash example`), TOML |
//! | `POST /api/run[?mode=revised\|crash3]` | case TOML | `{result, svg, warning_help, agreement}` |
//! | `POST /api/compare` | case TOML | `crash compare --json` |
//! | `POST /api/mc[?samples=N&seed=S]` | case TOML | the Monte Carlo result of `crash mc --json` |
//!
//! Errors are `{"error": message}` (with `errors: [{path, value, rule}]`
//! for an invalid case) and status 400 (the request or the case), 403 (a
//! foreign Host), 404, 405, 413 (body too large) or 500.

use crash_case::{CaseError, Format};
use crash_core::case::{Case, Mode};
use crash_core::reconstruct::{reconstruct, Reconstruction};
use crash_report::svg::Plot;
use serde_json::{json, Map, Value};

use crate::ServeOptions;

/// Monte Carlo samples when the request names none.
pub const DEFAULT_SAMPLES: u64 = 10_000;
/// Monte Carlo seed when the request names none.
pub const DEFAULT_SEED: u64 = 1;

const PAGE: &str = include_str!("page.html");

/// The page, with the example case written into it.
pub fn page() -> String {
    // A JSON string is a JS string literal; `<` escaped so that no `</script>`
    // in the case can end the script.
    let example = serde_json::to_string(crash_case::TEMPLATE)
        .unwrap_or_else(|_| "\"\"".into())
        .replace('<', "\\u003c");
    PAGE.replace("\"__EXAMPLE__\"", &example)
}

/// One answer.
#[derive(Clone, Debug, PartialEq)]
pub struct Reply {
    pub status: u16,
    pub content_type: &'static str,
    pub body: Vec<u8>,
}

impl Reply {
    fn json(status: u16, value: &Value) -> Reply {
        Reply {
            status,
            content_type: "application/json; charset=utf-8",
            body: serde_json::to_vec(value).unwrap_or_else(|_| b"{\"error\":\"cannot write the answer\"}".to_vec()),
        }
    }

    /// `{"error": message}` with `status`.
    pub fn error(status: u16, message: &str) -> Reply {
        Reply::json(status, &json!({ "error": message }))
    }

    pub(crate) fn into_response(self) -> tiny_http::Response<std::io::Cursor<Vec<u8>>> {
        let mut r = tiny_http::Response::from_data(self.body).with_status_code(self.status);
        for (k, v) in [
            ("Content-Type", self.content_type),
            ("Cache-Control", "no-store"),
            ("X-Content-Type-Options", "nosniff"),
            // Nothing from the network: the page's own inline script and style only.
            (
                "Content-Security-Policy",
                "default-src 'none'; script-src 'unsafe-inline'; style-src 'unsafe-inline'; img-src data:; connect-src 'self'; form-action 'none'; frame-ancestors 'none'",
            ),
        ] {
            if let Ok(h) = tiny_http::Header::from_bytes(k.as_bytes(), v.as_bytes()) {
                r.add_header(h);
            }
        }
        if self.status >= 400 {
            if let Ok(h) = tiny_http::Header::from_bytes(&b"Connection"[..], &b"close"[..]) {
                r.add_header(h);
            }
        }
        r
    }
}

/// True when the Host header names the loopback interface (or is absent):
/// a page of another site that a DNS name re-pointed at 127.0.0.1 gets 403.
fn host_allowed(host: Option<&str>) -> bool {
    let Some(host) = host else { return true };
    let name = if let Some(rest) = host.strip_prefix('[') {
        rest.split(']').next().unwrap_or("")
    } else {
        host.rsplit_once(':').map_or(host, |(n, _)| n)
    };
    matches!(name.to_ascii_lowercase().as_str(), "127.0.0.1" | "localhost" | "::1")
}

/// Answer one request.
pub fn handle(method: &str, url: &str, host: Option<&str>, body: &[u8], opts: &ServeOptions, page: &str) -> Reply {
    if !host_allowed(host) {
        return Reply::error(403, "this server answers requests for 127.0.0.1 or localhost only");
    }
    let (path, query) = url.split_once('?').unwrap_or((url, ""));
    match (method, path) {
        ("GET" | "HEAD", "/") => Reply {
            status: 200,
            content_type: "text/html; charset=utf-8",
            body: page.as_bytes().to_vec(),
        },
        ("GET" | "HEAD", "/api/example") => Reply {
            status: 200,
            content_type: "text/plain; charset=utf-8",
            body: crash_case::TEMPLATE.as_bytes().to_vec(),
        },
        ("POST", "/api/run") => with_case(body, |case| run(case, query)),
        ("POST", "/api/compare") => with_case(body, |case| Ok(compare(case))),
        ("POST", "/api/mc") => with_case(body, |case| mc(case, query, opts)),
        (_, "/" | "/api/example") => Reply::error(405, "use GET here"),
        (_, "/api/run" | "/api/compare" | "/api/mc") => {
            Reply::error(405, "use POST with the case's TOML text as the body")
        }
        _ => Reply::error(404, "no such page: the application is at / and its API under /api/"),
    }
}

/// Parse the body as a case, then answer with `f` (200) or its error (400).
fn with_case(body: &[u8], f: impl FnOnce(Case) -> Result<Value, Reply>) -> Reply {
    let text = match std::str::from_utf8(body) {
        Ok(t) => t,
        Err(e) => {
            return Reply::error(
                400,
                &format!(
                    "the request body is not UTF-8 text (byte {}): send the case file's TOML text",
                    e.valid_up_to()
                ),
            )
        }
    };
    if text.trim().is_empty() {
        return Reply::error(400, "the request body is empty: send the case file's TOML text");
    }
    match crash_case::parse_case(text, Format::Toml) {
        Ok(case) => match f(case) {
            Ok(v) => Reply::json(200, &v),
            Err(r) => r,
        },
        Err(e) => Reply::json(400, &case_error(&e)),
    }
}

/// The command line's message, and for an invalid case its fields.
fn case_error(e: &CaseError) -> Value {
    let mut v = json!({ "error": e.to_string() });
    if let CaseError::Invalid(list) = e {
        v["errors"] = list
            .iter()
            .map(|f| json!({ "path": f.path, "value": f.value, "rule": f.rule }))
            .collect();
    }
    v
}

/// The value of `key` in a query string (no percent-decoding: the values
/// are numbers and mode names).
fn param<'a>(query: &'a str, key: &str) -> Option<&'a str> {
    query
        .split('&')
        .filter_map(|kv| kv.split_once('=').or(Some((kv, ""))))
        .find(|(k, _)| *k == key)
        .map(|(_, v)| v)
}

fn run(mut case: Case, query: &str) -> Result<Value, Reply> {
    match param(query, "mode") {
        None | Some("") => {}
        Some("revised") => case.mode = Mode::Revised,
        Some("crash3") => case.mode = Mode::Crash3,
        Some(other) => return Err(Reply::error(400, &format!("mode={other}: must be revised or crash3"))),
    }
    let (rec, agreement) = judged(&case, true);
    Ok(json!({
        "result": crash_report::json::result(&case, &rec),
        "svg": svgs(&case, &rec),
        "warning_help": warning_help(&rec),
        "agreement": agreement,
    }))
}

/// The reconstruction with its pairs judged as `crash run` judges them
/// (with the spread of the case's uncertain inputs, when it has any), and
/// the verdicts with the inputs that would move the pairs that disagree
/// most (when `drivers`), as JSON: `{basis, sigmas, pairs: [{quantity,
/// unit, site, damage, difference, model_sigma, input_sigma, sigma, limit,
/// disagrees, drivers: [{input, unit, sd, effect}]}], next_step}`.
fn judged(case: &Case, drivers: bool) -> (Reconstruction, Value) {
    let mut rec = reconstruct(case);
    let assessment = crash_mc::agreement::assess(case, &rec, drivers);
    assessment.apply(&mut rec);
    let notes = &assessment.notes;
    let mut v = serde_json::to_value(notes).unwrap_or(Value::Null);
    if let Some(o) = v.as_object_mut() {
        o.remove("case_path");
        o.insert("next_step".into(), json!(crash_report::agreement::next_step(notes)));
    }
    (rec, v)
}

fn svgs(case: &Case, rec: &Reconstruction) -> Value {
    let mut m = Map::new();
    for (name, plot) in [
        ("scene", Plot::Scene),
        ("momentum", Plot::Momentum),
        ("crush1", Plot::Crush(0)),
        ("crush2", Plot::Crush(1)),
    ] {
        m.insert(name.into(), json!(crash_report::plot_svg(case, rec, plot)));
    }
    Value::Object(m)
}

/// The plain explanation of each warning code present.
fn warning_help(rec: &Reconstruction) -> Value {
    let mut m = Map::new();
    for w in &rec.warnings {
        if let Some(h) = crash_report::warnings::help(w.code) {
            m.insert(
                h.code.as_str().into(),
                json!({ "meaning": h.meaning, "check": h.check }),
            );
        }
    }
    Value::Object(m)
}

fn compare(case: Case) -> Value {
    let mut rev = case.clone();
    let mut c3 = case.clone();
    rev.mode = Mode::Revised;
    c3.mode = Mode::Crash3;
    let (a, b) = (judged(&rev, false).0, judged(&c3, false).0);
    crash_report::compare::json(&case, &a, &b)
}

fn number(query: &str, key: &str, default: u64) -> Result<u64, Reply> {
    match param(query, key) {
        None | Some("") => Ok(default),
        Some(s) => s
            .parse::<u64>()
            .map_err(|_| Reply::error(400, &format!("{key}={s}: must be a whole number ≥ 0"))),
    }
}

fn mc(case: Case, query: &str, opts: &ServeOptions) -> Result<Value, Reply> {
    let samples = number(query, "samples", DEFAULT_SAMPLES.min(opts.max_samples))?;
    let seed = number(query, "seed", DEFAULT_SEED)?;
    if samples == 0 || samples > opts.max_samples {
        return Err(Reply::error(
            400,
            &format!(
                "samples={samples}: must be from 1 to {} here (crash mc has no limit)",
                opts.max_samples
            ),
        ));
    }
    let options = crash_mc::mc::McOptions {
        samples,
        seed,
        threads: None,
        model_error: true,
        outputs: crash_mc::outputs::Selection::All,
    };
    match crash_mc::mc::run(&case, &options) {
        Ok(result) => {
            serde_json::to_value(&result).map_err(|e| Reply::error(500, &format!("cannot write the result: {e}")))
        }
        Err(e) if e.is_invalid_input() => Err(Reply::error(400, &e.to_string())),
        Err(e) => Err(Reply::error(500, &e.to_string())),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn hosts() {
        assert!(host_allowed(None));
        assert!(host_allowed(Some("127.0.0.1:8080")));
        assert!(host_allowed(Some("localhost:1")));
        assert!(host_allowed(Some("[::1]:80")));
        assert!(!host_allowed(Some("evil.example:8080")));
        assert!(!host_allowed(Some("127.0.0.1.evil.example")));
    }

    #[test]
    fn params() {
        assert_eq!(param("samples=10&seed=3", "seed"), Some("3"));
        assert_eq!(param("mode", "mode"), Some(""));
        assert_eq!(param("", "mode"), None);
    }

    #[test]
    fn the_example_names_the_pair_that_disagrees_and_what_moves_it() {
        // Issue 9, finding 3.9: the template's impact forces of vehicle 1
        // (61,344 lb from 2.5, 31,130 lb from 3.5) disagree beyond 2 σ.
        let r = handle(
            "POST",
            "/api/run",
            None,
            crash_case::TEMPLATE.as_bytes(),
            &ServeOptions::default(),
            "",
        );
        assert_eq!(r.status, 200);
        let v: Value = serde_json::from_slice(&r.body).unwrap();
        let w = v["result"]["warnings"].as_array().unwrap();
        let w = w.iter().find(|w| w["code"] == "pairs_disagree").expect("the warning");
        assert!(w["message"].as_str().unwrap().contains("impact force, vehicle 1"));
        assert!(v["warning_help"]["pairs_disagree"].is_object());
        let a = &v["agreement"];
        assert_eq!(a["basis"], "typical");
        let bad: Vec<&Value> = a["pairs"]
            .as_array()
            .unwrap()
            .iter()
            .filter(|p| p["disagrees"] == true)
            .collect();
        assert_eq!(bad.len(), 1);
        assert_eq!(bad[0]["quantity"], "impact force, vehicle 1");
        assert_eq!(bad[0]["drivers"].as_array().map(Vec::len), Some(3));
        assert!(a["next_step"].as_str().unwrap().contains("crash refine CASE"));
    }

    #[test]
    fn example_in_page_cannot_close_the_script() {
        let p = page();
        assert!(!p.contains("__EXAMPLE__"));
        assert_eq!(p.matches("</script>").count(), 1);
    }
}
