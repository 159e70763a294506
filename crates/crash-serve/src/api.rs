//! The routes: the page and the JSON API, as a pure function of the request
//! ([`handle`]), so that every answer can be tested without a socket.
//!
//! | route | body | answer |
//! | --- | --- | --- |
//! | `GET /` | | the page (HTML, inline CSS and JS) |
//! | `GET /api/example` | | the example case (`crash example`), TOML |
//! | `POST /api/run[?mode=revised\|crash3]` | case TOML | `{result, svg, warning_help, agreement}` |
//! | `POST /api/compare` | case TOML | `crash compare --json` |
//! | `POST /api/mc[?samples=N&seed=S&job=ID]` | case TOML | the Monte Carlo result of `crash mc --json`, or `{cancelled: true, done}` |
//! | `GET /api/progress?job=ID` | | `{running, done, samples}` of a Monte Carlo job (`running: false` when none) |
//! | `POST /api/cancel?job=ID` | | `{cancelled}`: the job stops at its next chunk |
//! | `POST /api/sensitivity` | case TOML | `crash sensitivity --json` |
//! | `POST /api/refine` | case TOML | `crash refine --json`, with `refined_case: {text, kept_uncertainty, notes}` |
//! | `POST /api/batch[?mode=revised\|crash3]` | CSV of cases | `{summary, csv}`: `crash batch`'s summary and output |
//! | `POST /api/report[?mode=revised\|crash3]` | case TOML | `{html}`: `crash report`'s HTML report (no Monte Carlo, no date) |
//!
//! A Monte Carlo run named by `job` (letters, digits, `-`, `_`) can be
//! followed and cancelled: its samples are run chunk after chunk (the
//! chunks of `crash mc`, merged in order, so the result is the same), and a
//! cancellation flag is checked between chunks.
//!
//! Errors are `{"error": message}` (with `errors: [{path, value, rule}]`
//! for an invalid case) and status 400 (the request or the case), 403 (a
//! foreign Host), 404, 405, 413 (body too large) or 500.

use crash_case::{CaseError, Format};
use crash_core::case::{Case, Mode};
use crash_core::reconstruct::{reconstruct, Reconstruction};
use crash_report::svg::Plot;
use serde_json::{json, Map, Value};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex};

use crate::ServeOptions;

/// Monte Carlo samples when the request names none.
pub const DEFAULT_SAMPLES: u64 = 10_000;
/// Monte Carlo seed when the request names none.
pub const DEFAULT_SEED: u64 = 1;

const PAGE: &str = include_str!("page.html");

/// The example cases of the repository's `examples/` directory (file
/// name, text), offered by the page and written by `crash web`.
pub const EXAMPLES: &[(&str, &str)] = &[
    ("barrier.toml", include_str!("../../../examples/barrier.toml")),
    (
        "corner-impact.toml",
        include_str!("../../../examples/corner-impact.toml"),
    ),
    (
        "edr-intersection.toml",
        include_str!("../../../examples/edr-intersection.toml"),
    ),
    ("intersection.toml", include_str!("../../../examples/intersection.toml")),
    (
        "no-crush-data.toml",
        include_str!("../../../examples/no-crush-data.toml"),
    ),
    (
        "oblique-front-to-side.toml",
        include_str!("../../../examples/oblique-front-to-side.toml"),
    ),
    ("rear-axial.toml", include_str!("../../../examples/rear-axial.toml")),
    (
        "scene-intersection.toml",
        include_str!("../../../examples/scene-intersection.toml"),
    ),
    ("scene-runout.toml", include_str!("../../../examples/scene-runout.toml")),
    ("sideswipe.toml", include_str!("../../../examples/sideswipe.toml")),
    ("stopped.toml", include_str!("../../../examples/stopped.toml")),
    ("together.toml", include_str!("../../../examples/together.toml")),
    (
        "uncertain-intersection.toml",
        include_str!("../../../examples/uncertain-intersection.toml"),
    ),
];

/// The page, with the example cases written into it.
pub fn page() -> String {
    // JSON is a JS literal; `<` escaped so that no `</script>` in a case
    // can end the script.
    let js = |v: &Value| {
        serde_json::to_string(v)
            .unwrap_or_else(|_| "null".into())
            .replace('<', "\\u003c")
    };
    let examples: Map<String, Value> = EXAMPLES.iter().map(|(n, t)| (n.to_string(), json!(t))).collect();
    PAGE.replace("\"__EXAMPLE__\"", &js(&json!(crash_case::TEMPLATE)))
        .replace("\"__EXAMPLES__\"", &js(&Value::Object(examples)))
}

/// The page of the static site (`crash web`): [`page`], loading the
/// engine, `engine.js` beside it (wasm-bindgen's glue and the module, which
/// the page then uses in place of this API).
pub fn static_page() -> String {
    page().replacen("<!--crash-web-engine-->", "<script src=\"engine.js\"></script>", 1)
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

    #[cfg(feature = "server")]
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
        ("POST", "/api/run") => with_case(body, |case| run(case, query, &surveyed(body))),
        ("POST", "/api/compare") => with_case(body, |case| Ok(compare(case))),
        ("POST", "/api/mc") => with_case(body, |case| mc(case, query, opts)),
        ("POST", "/api/sensitivity") => with_case(body, |case| sensitivity(&case)),
        // The text is read again only once with_case found it valid UTF-8.
        ("POST", "/api/refine") => with_case(body, |case| refine(&case, &String::from_utf8_lossy(body))),
        ("POST", "/api/report") => with_case(body, |case| report(case, query, &String::from_utf8_lossy(body))),
        ("POST", "/api/batch") => batch(body, query),
        ("GET" | "HEAD", "/api/progress") => progress(query),
        ("POST", "/api/cancel") => cancel(query),
        (_, "/" | "/api/example" | "/api/progress") => Reply::error(405, "use GET here"),
        (_, "/api/cancel") => Reply::error(405, "use POST with ?job=ID"),
        (_, "/api/batch") => Reply::error(405, "use POST with the CSV text as the body"),
        (_, "/api/run" | "/api/compare" | "/api/mc" | "/api/sensitivity" | "/api/refine" | "/api/report") => {
            Reply::error(405, "use POST with the case's TOML text as the body")
        }
        _ => Reply::error(404, "no such page: the application is at / and its API under /api/"),
    }
}

/// Parse the body as a case, then answer with `f` (200) or its error (400).
fn with_case(body: &[u8], f: impl FnOnce(Case) -> Result<Value, Reply>) -> Reply {
    match case_of(body).and_then(f) {
        Ok(v) => Reply::json(200, &v),
        Err(r) => r,
    }
}

/// The case of a request body (its TOML text), or the 400 reply naming
/// what is wrong with it.
pub fn case_of(body: &[u8]) -> Result<Case, Reply> {
    let text = std::str::from_utf8(body).map_err(|e| {
        Reply::error(
            400,
            &format!(
                "the request body is not UTF-8 text (byte {}): send the case file's TOML text",
                e.valid_up_to()
            ),
        )
    })?;
    if text.trim().is_empty() {
        return Err(Reply::error(
            400,
            "the request body is empty: send the case file's TOML text",
        ));
    }
    crash_case::parse_case(text, Format::Toml).map_err(|e| Reply::json(400, &case_error(&e)))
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

/// The scene data of the case text as surveyed, for the scene diagram
/// (none when the text has none; `with_case` reports a bad case).
fn surveyed(body: &[u8]) -> crash_case::Surveyed {
    std::str::from_utf8(body)
        .ok()
        .and_then(|text| crash_case::parse_case_with_scenes(text, Format::Toml).ok())
        .map_or([None, None], |(_, scenes)| scenes)
}

/// The query's `mode` (revised or crash3) over the case's own.
fn set_mode(case: &mut Case, query: &str) -> Result<(), Reply> {
    match param(query, "mode") {
        None | Some("") => {}
        Some("revised") => case.mode = Mode::Revised,
        Some("crash3") => case.mode = Mode::Crash3,
        Some(other) => return Err(Reply::error(400, &format!("mode={other}: must be revised or crash3"))),
    }
    Ok(())
}

fn run(mut case: Case, query: &str, scenes: &crash_case::Surveyed) -> Result<Value, Reply> {
    set_mode(&mut case, query)?;
    let (rec, agreement) = judged(&case, true);
    Ok(json!({
        "result": crash_report::json::result_surveyed(&case, &rec, scenes),
        "svg": svgs(&case, &rec, scenes),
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

fn svgs(case: &Case, rec: &Reconstruction, scenes: &crash_case::Surveyed) -> Value {
    let mut m = Map::new();
    for (name, plot) in [
        ("scene", Plot::Scene),
        ("momentum", Plot::Momentum),
        ("crush1", Plot::Crush(0)),
        ("crush2", Plot::Crush(1)),
    ] {
        m.insert(
            name.into(),
            json!(crash_report::svg::plot_svg_surveyed(case, rec, plot, scenes)),
        );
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

/// The Monte Carlo of a request: `samples` and `seed` of the query (the
/// defaults when absent; samples from 1 to `max_samples`), every output,
/// the branches' model errors sampled with the inputs.
pub fn mc_options(query: &str, max_samples: u64) -> Result<crash_mc::mc::McOptions, Reply> {
    let samples = number(query, "samples", DEFAULT_SAMPLES.min(max_samples))?;
    let seed = number(query, "seed", DEFAULT_SEED)?;
    if samples == 0 || samples > max_samples {
        return Err(Reply::error(
            400,
            &format!(
                "samples={samples}: must be from 1 to {} here (crash mc has no limit)",
                max_samples
            ),
        ));
    }
    Ok(crash_mc::mc::McOptions {
        samples,
        seed,
        threads: None,
        model_error: true,
        outputs: crash_mc::outputs::Selection::All,
    })
}

fn mc(case: Case, query: &str, opts: &ServeOptions) -> Result<Value, Reply> {
    let options = mc_options(query, opts.max_samples)?;
    let samples = options.samples;
    let job = match param(query, "job") {
        None | Some("") => None,
        Some(id) if id.len() <= 64 && id.bytes().all(|b| b.is_ascii_alphanumeric() || b == b'-' || b == b'_') => {
            Some(id)
        }
        Some(id) => {
            return Err(Reply::error(
                400,
                &format!("job={id}: letters, digits, - and _ only (64 at most)"),
            ))
        }
    };
    let result = match job {
        // No threads in the browser: chunk after chunk on this one.
        None if cfg!(target_arch = "wasm32") => chunked(&case, &options, &Job::default()),
        None => crash_mc::mc::run(&case, &options).map(Some),
        Some(id) => {
            let flag = Jobs::start(id, samples);
            let r = chunked(&case, &options, &flag);
            Jobs::end(id);
            r
        }
    };
    match result {
        Ok(Some(result)) => mc_json(&result),
        // Cancelled: an answer, not an error (the page asked for it).
        Ok(None) => Ok(json!({ "cancelled": true, "samples": samples })),
        Err(e) => Err(analysis_error(e)),
    }
}

fn mc_json(result: &crash_mc::MonteCarlo) -> Result<Value, Reply> {
    serde_json::to_value(result).map_err(|e| Reply::error(500, &format!("cannot write the result: {e}")))
}

fn analysis_error(e: crash_mc::Error) -> Reply {
    if e.is_invalid_input() {
        Reply::error(400, &e.to_string())
    } else {
        Reply::error(500, &e.to_string())
    }
}

/// The Monte Carlo of `crash mc`, one chunk at a time on this thread
/// (merged in chunk order as `crash_mc::mc::run` merges them, so the
/// result is the same), checking `job`'s flag between chunks: `None` when
/// cancelled.
fn chunked(
    case: &Case,
    options: &crash_mc::mc::McOptions,
    job: &Job,
) -> Result<Option<crash_mc::MonteCarlo>, crash_mc::Error> {
    let mut run = Chunked::new(case, options.clone())?;
    loop {
        if job.cancelled.load(Ordering::Relaxed) {
            return Ok(None);
        }
        if !run.step() {
            return Ok(Some(run.result()));
        }
        job.done.store(run.done(), Ordering::Relaxed);
    }
}

/// A Monte Carlo run of `crash mc` taken one chunk at a time by the
/// caller, who may stop between chunks: the server's cancellable jobs and
/// the browser's worker (crash-wasm), which answers its messages between
/// chunks. The chunks are merged in order as `crash_mc::mc::run` merges
/// them, so the result is the same as `crash mc`'s.
pub struct Chunked {
    plan: crash_mc::mc::Plan,
    options: crash_mc::mc::McOptions,
    work: Case,
    slot: crash_mc::stats::Stats,
    total: crash_mc::stats::Stats,
    next: u64,
    done: u64,
}

impl Chunked {
    /// Check the case's uncertain inputs and run the pilot.
    pub fn new(case: &Case, options: crash_mc::mc::McOptions) -> Result<Chunked, crash_mc::Error> {
        let plan = crash_mc::mc::Plan::new(case, &options)?;
        Ok(Chunked {
            slot: plan.stats(),
            total: plan.stats(),
            plan,
            options,
            work: case.clone(),
            next: 0,
            done: 0,
        })
    }

    /// [`Chunked::new`] for a request: the case of `body`, the samples and
    /// seed of `query`, or the reply refusing them (as `POST /api/mc`).
    pub fn for_request(body: &[u8], query: &str, max_samples: u64) -> Result<Chunked, Reply> {
        let case = case_of(body)?;
        let options = mc_options(query, max_samples)?;
        Chunked::new(&case, options).map_err(analysis_error)
    }

    /// Run the next chunk; false when every chunk has run.
    pub fn step(&mut self) -> bool {
        use crash_mc::mc::{chunk_len, chunks};
        let n = self.options.samples;
        if self.next >= chunks(n) {
            return false;
        }
        self.slot.reset();
        self.plan
            .run_chunk(self.options.seed, self.next, n, &mut self.work, &mut self.slot);
        self.total.merge(&self.slot);
        self.done += chunk_len(self.next, n);
        self.next += 1;
        true
    }

    /// Samples run so far.
    pub fn done(&self) -> u64 {
        self.done
    }

    /// Samples of the whole run.
    pub fn samples(&self) -> u64 {
        self.options.samples
    }

    /// The result of the samples run so far (all of them once
    /// [`Chunked::step`] has returned false).
    pub fn result(&self) -> crash_mc::MonteCarlo {
        self.plan.result(&self.total, &self.options)
    }

    /// [`Chunked::result`] as the JSON of `POST /api/mc` (`crash mc --json`).
    pub fn result_json(&self) -> Result<Value, Reply> {
        mc_json(&self.result())
    }
}

/// A running Monte Carlo job: its progress and its cancellation flag.
#[derive(Default)]
struct Job {
    samples: u64,
    done: AtomicU64,
    cancelled: AtomicBool,
}

/// The running jobs, by id (a handful at most: one per open page).
static JOBS: Mutex<Vec<(String, Arc<Job>)>> = Mutex::new(Vec::new());

struct Jobs;

impl Jobs {
    fn list() -> std::sync::MutexGuard<'static, Vec<(String, Arc<Job>)>> {
        JOBS.lock().unwrap_or_else(|e| e.into_inner())
    }

    /// Register `id` (a job of the same id is cancelled and replaced).
    fn start(id: &str, samples: u64) -> Arc<Job> {
        let job = Arc::new(Job {
            samples,
            ..Job::default()
        });
        let mut list = Jobs::list();
        if let Some((_, old)) = list.iter().find(|(k, _)| k == id) {
            old.cancelled.store(true, Ordering::Relaxed);
        }
        list.retain(|(k, _)| k != id);
        list.push((id.to_string(), Arc::clone(&job)));
        job
    }

    fn end(id: &str) {
        Jobs::list().retain(|(k, _)| k != id);
    }

    fn get(id: &str) -> Option<Arc<Job>> {
        Jobs::list().iter().find(|(k, _)| k == id).map(|(_, j)| Arc::clone(j))
    }
}

fn progress(query: &str) -> Reply {
    match param(query, "job").and_then(Jobs::get) {
        Some(job) => Reply::json(
            200,
            &json!({ "running": true, "done": job.done.load(Ordering::Relaxed), "samples": job.samples }),
        ),
        // Not started yet, or over: not an error (the page polls around its run).
        None => Reply::json(200, &json!({ "running": false })),
    }
}

fn cancel(query: &str) -> Reply {
    let job = param(query, "job").and_then(Jobs::get);
    if let Some(job) = &job {
        job.cancelled.store(true, Ordering::Relaxed);
    }
    Reply::json(200, &json!({ "cancelled": job.is_some() }))
}

fn sensitivity(case: &Case) -> Result<Value, Reply> {
    let s = crash_mc::sensitivity(case).map_err(analysis_error)?;
    serde_json::to_value(&s).map_err(|e| Reply::error(500, &format!("cannot write the result: {e}")))
}

/// `crash refine --json`, with the refined case's text written from the
/// case's own text (as `crash refine -o`).
fn refine(case: &Case, text: &str) -> Result<Value, Reply> {
    // With the case's surveyed scenes, as `crash refine`.
    let r = crash_mc::refine_surveyed(case, &surveyed(text.as_bytes())).map_err(analysis_error)?;
    let mut v = serde_json::to_value(&r).map_err(|e| Reply::error(500, &format!("cannot write the result: {e}")))?;
    let written = crash_mc::rewrite::refined_text(text, Format::Toml, case, &r)
        .map_err(|e| Reply::error(500, &format!("cannot write the refined case: {e}")))?;
    v["refined_case"] = json!({
        "text": written.text,
        "kept_uncertainty": written.kept_uncertainty,
        "notes": written.notes,
    });
    Ok(v)
}

/// The HTML report of the case (`crash report CASE -o FILE`, without the
/// Monte Carlo and mode-comparison sections), for the page to download:
/// `{"html": text}`.
fn report(mut case: Case, query: &str, text: &str) -> Result<Value, Reply> {
    set_mode(&mut case, query)?;
    let mut rec = reconstruct(&case);
    let assessment = crash_mc::agreement::assess(&case, &rec, true);
    assessment.apply(&mut rec);
    let extras = crash_report::html::ReportExtras {
        scene: surveyed(text.as_bytes()),
        agreement: Some(assessment.notes),
        ..Default::default()
    };
    Ok(json!({ "html": crash_report::html_report(&case, text, &rec, None, &extras) }))
}

/// Without the server (in the browser) there is no batch: it reads and
/// writes files.
#[cfg(not(feature = "server"))]
fn batch(_body: &[u8], _query: &str) -> Reply {
    Reply::error(
        501,
        "a batch of cases needs crash serve or crash batch: the page in the browser alone does not run them",
    )
}

/// `crash batch` of the CSV body, through two temporary files removed
/// afterwards (the batch reads and writes files).
#[cfg(feature = "server")]
fn batch(body: &[u8], query: &str) -> Reply {
    static NEXT: AtomicU64 = AtomicU64::new(0);
    if body.iter().all(u8::is_ascii_whitespace) {
        return Reply::error(
            400,
            "the request body is empty: send the CSV text of the cases, one a row",
        );
    }
    let mode = match param(query, "mode") {
        None | Some("") | Some("revised") => Mode::Revised,
        Some("crash3") => Mode::Crash3,
        Some(other) => return Reply::error(400, &format!("mode={other}: must be revised or crash3")),
    };
    let stem = format!(
        "crash-serve-batch-{}-{}",
        std::process::id(),
        NEXT.fetch_add(1, Ordering::Relaxed)
    );
    let dir = std::env::temp_dir();
    let (input, output) = (dir.join(format!("{stem}-in.csv")), dir.join(format!("{stem}-out.csv")));
    let reply = (|| {
        std::fs::write(&input, body).map_err(|e| Reply::error(500, &format!("cannot write a temporary file: {e}")))?;
        let options = crash_batch::BatchOptions {
            mode,
            input_format: Some(crash_batch::InputFormat::Csv),
            output_format: Some(crash_batch::OutputFormat::Csv),
            progress: crash_batch::Progress::Never,
            ..Default::default()
        };
        let summary = crash_batch::run_batch(&input, &output, &options).map_err(|e| {
            let message = e.to_string().replace(&input.display().to_string(), "the CSV");
            Reply::error(if e.is_invalid_input() { 400 } else { 500 }, &message)
        })?;
        let csv = std::fs::read_to_string(&output)
            .map_err(|e| Reply::error(500, &format!("cannot read the batch's output: {e}")))?;
        let mut s = summary.to_json();
        if let Some(o) = s.as_object_mut() {
            o.remove("input");
            o.remove("output");
        }
        Ok(Reply::json(200, &json!({ "summary": s, "csv": csv })))
    })()
    .unwrap_or_else(|r: Reply| r);
    let _ = std::fs::remove_file(&input);
    let _ = std::fs::remove_file(&output);
    reply
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The reply to a POST of `body` to `url`, with the default options.
    fn post(url: &str, body: &str) -> Reply {
        handle("POST", url, None, body.as_bytes(), &ServeOptions::default(), "")
    }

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
        let r = post("/api/run", crash_case::TEMPLATE);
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
        // A pair is its name and unit, the verdict's numbers flat (not its
        // SI identity `kind`, `vehicle`) and the drivers.
        let mut keys: Vec<&str> = bad[0].as_object().unwrap().keys().map(String::as_str).collect();
        keys.sort_unstable();
        let mut want = [
            "quantity",
            "unit",
            "site",
            "damage",
            "difference",
            "model_sigma",
            "input_sigma",
            "sigma",
            "limit",
            "disagrees",
            "drivers",
        ];
        want.sort_unstable();
        assert_eq!(keys, want);
        assert_eq!(bad[0]["unit"], "lb");
        assert_eq!(bad[0]["input_sigma"], Value::Null);
        assert_eq!(bad[0]["quantity"], "impact force, vehicle 1");
        assert_eq!(bad[0]["drivers"].as_array().map(Vec::len), Some(3));
        assert!(a["next_step"].as_str().unwrap().contains("crash refine CASE"));
    }

    #[test]
    fn example_in_page_cannot_close_the_script() {
        let p = page();
        assert!(!p.contains("__EXAMPLE"));
        assert_eq!(p.matches("</script>").count(), 1);
        let s = static_page();
        assert_eq!(s.matches("</script>").count(), 2);
        assert!(s.contains("<script src=\"engine.js\"></script>\n<script>"));
    }

    #[test]
    fn the_report_is_crash_reports_html() {
        let text = include_str!("../../../examples/corner-impact.toml");
        let r = post("/api/report", text);
        assert_eq!(r.status, 200);
        let v: Value = serde_json::from_slice(&r.body).unwrap();
        let html = v["html"].as_str().unwrap();
        // What `crash report` writes for the same case, but for its date and command lines.
        let case = crash_case::parse_case(text, Format::Toml).unwrap();
        let mut rec = reconstruct(&case);
        let assessment = crash_mc::agreement::assess(&case, &rec, true);
        assessment.apply(&mut rec);
        let (_, scene) = crash_case::parse_case_with_scenes(text, Format::Toml).unwrap();
        let extras = crash_report::html::ReportExtras {
            scene,
            agreement: Some(assessment.notes),
            ..Default::default()
        };
        assert_eq!(html, crash_report::html_report(&case, text, &rec, None, &extras));
        assert!(html.starts_with("<!DOCTYPE html>"), "{}", &html[..40]);
        let bad = post("/api/report?mode=x", text);
        assert_eq!(bad.status, 400);
    }

    #[test]
    fn every_example_of_the_repository_is_offered() {
        let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples");
        let mut on_disk: Vec<String> = std::fs::read_dir(dir)
            .unwrap()
            .filter_map(|e| e.ok()?.file_name().into_string().ok())
            .filter(|n| n.ends_with(".toml"))
            .collect();
        on_disk.sort();
        let listed: Vec<&str> = EXAMPLES.iter().map(|(n, _)| *n).collect();
        assert_eq!(listed, on_disk);
    }
}
