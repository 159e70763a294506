//! The engine of `crash` in the browser (docs/web.md): the answers of
//! `crash serve`'s API computed by the same code ([`crash_serve::api`],
//! built without its server), and the Monte Carlo one chunk at a time so
//! that a Web Worker can report progress and stop between chunks.
//!
//! Built for `wasm32-unknown-unknown` by `scripts/web/build.sh` (cargo,
//! wasm-bindgen, wasm-opt); its functions are plain Rust too, tested
//! natively below.
#![forbid(unsafe_code)]

use crash_serve::api::{self, Chunked, Reply};
use crash_serve::ServeOptions;
use wasm_bindgen::prelude::*;

/// One answer of the API: the status and the body (JSON, or text for the
/// example case), as the server would send them.
#[wasm_bindgen]
pub struct Answer {
    status: u16,
    body: String,
}

#[wasm_bindgen]
impl Answer {
    /// The HTTP status the server would give (200, 400, …).
    #[wasm_bindgen(getter)]
    pub fn status(&self) -> u16 {
        self.status
    }

    /// The body, as text.
    #[wasm_bindgen(getter)]
    pub fn body(&self) -> String {
        self.body.clone()
    }
}

impl From<Reply> for Answer {
    fn from(r: Reply) -> Answer {
        Answer {
            status: r.status,
            body: String::from_utf8_lossy(&r.body).into_owned(),
        }
    }
}

/// The most Monte Carlo samples one run in the page may ask: the page's
/// `#samples` field says the same (`page.html`).
///
/// `crash serve` caps a request at 200 000 samples because its CPU is shared
/// by everyone who reaches it; in the browser the run takes the user's own
/// CPU, in a worker, with its progress shown and a cancel button, and its
/// memory does not grow with the sample count. Ten million samples, the
/// court-ready range the issue of speed names, take about a minute there.
pub const BROWSER_MAX_SAMPLES: u64 = 10_000_000;

/// The limits of `crash serve`, but the browser's own sample limit.
fn options() -> ServeOptions {
    ServeOptions {
        max_samples: BROWSER_MAX_SAMPLES,
        ..ServeOptions::default()
    }
}

/// Answer `method url` with `body` as `crash serve` does (`POST
/// /api/run?mode=crash3`, the case's TOML text): the same function, so the
/// same JSON.
#[wasm_bindgen]
pub fn call(method: &str, url: &str, body: &str) -> Answer {
    api::handle(method, url, None, body.as_bytes(), &options(), "").into()
}

/// A Monte Carlo run of `crash mc`, taken one chunk of samples at a time
/// by the worker, which posts its progress and reads a cancellation
/// between chunks.
#[wasm_bindgen]
pub struct MonteCarlo {
    run: Chunked,
}

#[wasm_bindgen]
impl MonteCarlo {
    /// The run of the case `text` with the query `samples=N&seed=S` of
    /// `POST /api/mc`; throws the error answer's JSON text (an invalid
    /// case, bad samples or seed, no uncertain input).
    #[wasm_bindgen(constructor)]
    pub fn new(text: &str, query: &str) -> Result<MonteCarlo, JsError> {
        Chunked::for_request(text.as_bytes(), query, options().max_samples)
            .map(|run| MonteCarlo { run })
            .map_err(|r| JsError::new(&String::from_utf8_lossy(&r.body)))
    }

    /// Run the next chunk; false when every chunk has run.
    pub fn step(&mut self) -> bool {
        self.run.step()
    }

    /// Samples run so far.
    #[wasm_bindgen(getter)]
    pub fn done(&self) -> f64 {
        self.run.done() as f64
    }

    /// Samples asked.
    #[wasm_bindgen(getter)]
    pub fn samples(&self) -> f64 {
        self.run.samples() as f64
    }

    /// The result as the JSON text of `POST /api/mc` (`crash mc --json`).
    pub fn result(&self) -> String {
        match self.run.result_json() {
            Ok(v) => v.to_string(),
            Err(r) => String::from_utf8_lossy(&r.body).into_owned(),
        }
    }
}

/// Parse the case `text` once and reconstruct it `times` times (pairs
/// judged, as `crash run` does): the page's timing of a reconstruction in
/// the browser against native (docs/web.md, "Speed"). The warnings
/// counted, so that the work cannot be left out; 0 for an invalid case.
#[wasm_bindgen]
pub fn bench_reconstruct(text: &str, times: u32) -> u32 {
    let Ok(case) = crash_case::parse_case(text, crash_case::Format::Toml) else {
        return 0;
    };
    (0..times)
        .map(|_| crash_core::reconstruct::reconstruct(&case).warnings.len() as u32)
        .sum()
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::Value;

    fn json(a: &Answer) -> Value {
        serde_json::from_str(&a.body).unwrap()
    }

    #[test]
    fn run_is_the_servers_answer() {
        let text = crash_case_template();
        let a = call("POST", "/api/run?mode=crash3", &text);
        assert_eq!(a.status, 200);
        let served = api::handle("POST", "/api/run?mode=crash3", None, text.as_bytes(), &options(), "");
        assert_eq!(a.body.as_bytes(), served.body.as_slice());
        assert_eq!(json(&a)["result"]["mode"], "crash3");
    }

    #[test]
    fn a_bad_case_names_the_field() {
        let text = crash_case_template().replacen("weight = ", "weight = -", 1);
        let a = call("POST", "/api/run", &text);
        assert_eq!(a.status, 400);
        let v = json(&a);
        assert!(v["errors"][0]["path"].as_str().unwrap().contains("weight"), "{v}");
    }

    #[test]
    fn bench_reconstruct_reconstructs() {
        let text = include_str!("../../../examples/intersection.toml");
        let case = crash_case::parse_case(text, crash_case::Format::Toml).unwrap();
        let warnings = crash_core::reconstruct::reconstruct(&case).warnings.len() as u32;
        assert_eq!(bench_reconstruct(text, 3), 3 * warnings);
        assert_eq!(bench_reconstruct("not a case", 3), 0);
    }

    fn crash_case_template() -> String {
        let a = call("GET", "/api/example", "");
        assert_eq!(a.status, 200);
        a.body
    }
}
