//! `crash web -o DIR`: the static site (docs/web.md).
//!
//! Without a browser: what `crash web` writes and how it refuses a missing
//! or broken engine. In headless Chromium (Debian's, as the page's own
//! browser tests, crates/crash-serve/tests/browser.rs): the site built with
//! the real engine (`scripts/web/build.sh`), opened from file:// with no
//! server running, each example's results against `crash run --json`, a
//! Monte Carlo of 100 000 samples in the worker against `crash mc`, its
//! progress and its cancellation, the HTML report downloaded, no console
//! error; a screenshot kept in target/screenshots/web.png.
//!
//! The browser test needs the engine: it runs when `CRASH_WEB_ENGINE`
//! names its folder (.ci/run's web step sets it, and then it must pass) or
//! `target/web-engine` holds it; otherwise it says so and passes.
#![cfg(not(windows))]

#[allow(dead_code)]
#[path = "../../crash-serve/tests/cdp/mod.rs"]
mod cdp;

use assert_cmd::Command;
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .canonicalize()
        .unwrap()
}

fn crash() -> Command {
    let mut c = Command::cargo_bin("crash").unwrap();
    c.current_dir(root()).env_remove("CRASH_WEB_ENGINE");
    c
}

fn scratch(name: &str) -> PathBuf {
    let d = root().join("target/e2e").join(name);
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).unwrap();
    d
}

/// A stand-in engine: an empty but valid WebAssembly module and a line of
/// glue (what `crash web` checks and copies, not what the page runs).
fn fake_engine(dir: &Path, module: &[u8]) {
    std::fs::create_dir_all(dir).unwrap();
    std::fs::write(dir.join("crash_wasm.js"), "let wasm_bindgen; /* glue */").unwrap();
    std::fs::write(dir.join("crash_wasm_bg.wasm"), module).unwrap();
}

const EMPTY_MODULE: &[u8] = b"\0asm\x01\0\0\0";

/// `crash web -o d/site --engine d/<engine>` fails with exit code 1: its
/// message.
fn refused(d: &Path, engine: &str) -> String {
    let out = crash()
        .args(["web", "-o"])
        .arg(d.join("site"))
        .arg("--engine")
        .arg(d.join(engine))
        .assert()
        .code(1)
        .get_output()
        .clone();
    String::from_utf8_lossy(&out.stderr).into_owned()
}

#[test]
fn without_an_engine_it_says_how_to_build_one() {
    let d = scratch("web-none");
    let err = refused(&d, "no-such-folder");
    assert!(
        err.contains("crash_wasm_bg.wasm") && err.contains("scripts/web/build.sh"),
        "{err}"
    );
    assert!(!d.join("site/index.html").exists(), "nothing written");
}

#[test]
fn a_file_that_is_not_a_module_is_refused_by_name() {
    let d = scratch("web-broken");
    fake_engine(&d.join("engine"), b"<html>not wasm</html>");
    let err = refused(&d, "engine");
    assert!(
        err.contains("crash_wasm_bg.wasm") && err.contains("not a WebAssembly module"),
        "{err}"
    );
}

#[test]
fn it_writes_the_page_the_engine_and_the_examples() {
    let d = scratch("web-fake");
    fake_engine(&d.join("engine"), EMPTY_MODULE);
    let site = d.join("site");
    crash()
        .args(["web", "-o"])
        .arg(&site)
        .env("CRASH_WEB_ENGINE", d.join("engine"))
        .assert()
        .success();
    let index = std::fs::read_to_string(site.join("index.html")).unwrap();
    assert!(index.contains("<script src=\"engine.js\"></script>"));
    assert!(!index.contains("__EXAMPLE"), "the examples are written into the page");
    let engine = std::fs::read_to_string(site.join("engine.js")).unwrap();
    assert!(engine.contains("function crashEngine() {\nlet wasm_bindgen; /* glue */\nreturn wasm_bindgen;\n}"));
    // base64 of the 8 bytes, by hand: 00 61 73 6d 01 00 00 00.
    assert!(engine.contains("var CRASH_WASM = \"AGFzbQEAAAA=\";"), "{engine}");
    assert_eq!(std::fs::read(site.join("crash_wasm_bg.wasm")).unwrap(), EMPTY_MODULE);
    let mut examples = 0;
    for entry in std::fs::read_dir(root().join("examples")).unwrap() {
        let p = entry.unwrap().path();
        if p.extension().is_some_and(|e| e == "toml") {
            let copy = site.join("examples").join(p.file_name().unwrap());
            assert_eq!(
                std::fs::read(&copy).unwrap(),
                std::fs::read(&p).unwrap(),
                "{}",
                copy.display()
            );
            examples += 1;
        }
    }
    assert!(examples >= 10, "{examples} examples");
}

// ---- in the browser ----

/// The built engine, or None (and why) when the test cannot run here.
fn engine() -> Option<PathBuf> {
    let given = std::env::var_os("CRASH_WEB_ENGINE").map(PathBuf::from);
    let dir = given.clone().unwrap_or_else(|| root().join("target/web-engine"));
    let built = dir.join("crash_wasm_bg.wasm").is_file();
    assert!(
        built || given.is_none(),
        "CRASH_WEB_ENGINE={}: no engine there (scripts/web/build.sh builds it)",
        dir.display()
    );
    if !built {
        eprintln!("no WebAssembly engine in {}: the browser test of crash web is skipped (scripts/web/build.sh builds it; docs/web.md)", dir.display());
        return None;
    }
    Some(dir)
}

/// `a` and `b` are the same JSON: the same keys, strings, booleans and
/// nulls, numbers within `rel` of each other (relative to the larger).
fn same(a: &Value, b: &Value, rel: f64, at: &str, worst: &mut f64) {
    match (a, b) {
        (Value::Number(x), Value::Number(y)) => {
            let (x, y) = (x.as_f64().unwrap(), y.as_f64().unwrap());
            let scale = x.abs().max(y.abs());
            let d = if scale == 0.0 { 0.0 } else { (x - y).abs() / scale };
            // The simulation pairs come through the inverse's
            // finite-difference Jacobian (relative step 1e-4), which turns
            // the two libms' last-bit differences into ~1e-11.
            let through_differences = at.contains(".simulation_pairs[");
            let rel = if through_differences { rel.max(1e-9) } else { rel };
            if !through_differences {
                *worst = worst.max(d);
            }
            assert!(d <= rel, "{at}: {x} in the page, {y} from the command ({d:e} relative)");
        }
        (Value::Object(x), Value::Object(y)) => {
            let (kx, ky): (Vec<_>, Vec<_>) = (x.keys().collect(), y.keys().collect());
            assert_eq!(kx, ky, "{at}: the keys");
            for (k, v) in x {
                same(v, &y[k], rel, &format!("{at}.{k}"), worst);
            }
        }
        (Value::Array(x), Value::Array(y)) => {
            assert_eq!(x.len(), y.len(), "{at}: the length");
            for (i, (v, w)) in x.iter().zip(y).enumerate() {
                same(v, w, rel, &format!("{at}[{i}]"), worst);
            }
        }
        _ => assert_eq!(a, b, "{at}"),
    }
}

fn command_json(args: &[&str]) -> Value {
    let out = crash().args(args).output().unwrap();
    assert!(
        out.status.code().is_some_and(|c| c == 0),
        "crash {args:?}: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).unwrap()
}

/// Wait for `expr`, and on a timeout say what the page shows: its error
/// line and the console's errors.
fn wait(page: &mut cdp::Page, expr: &str, what: &str) {
    let started = std::time::Instant::now();
    while page.eval(&format!("!!({expr})")) != json!(true) {
        if started.elapsed().as_secs() > 90 {
            let shown = page.eval("document.querySelector('#error') && document.querySelector('#error').textContent");
            panic!(
                "timed out waiting for {what}: the page says {shown}; console: {:?}",
                page.errors()
            );
        }
        std::thread::sleep(std::time::Duration::from_millis(50));
    }
}

/// The page's current example as a user picks it from the list.
fn pick(page: &mut cdp::Page, name: &str) {
    wait(
        page,
        "!document.querySelector('#status').textContent",
        "the page at rest",
    );
    page.eval("CRASH_LAST.run = null");
    page.eval(&format!(
        "(() => {{ const s = document.querySelector('#examples'); s.value = {}; s.dispatchEvent(new Event('change')); }})()",
        json!(name)
    ));
    wait(
        page,
        "CRASH_LAST.run !== null && !document.querySelector('#status').textContent",
        &format!("the results of {name}"),
    );
}

#[test]
fn the_static_site_computes_in_the_browser_as_the_commands_do() {
    let Some(engine) = engine() else { return };
    let Some(bin) = cdp::chromium() else { return };
    let d = scratch("web-site");
    let site = d.join("site");
    crash()
        .args(["web", "-o"])
        .arg(&site)
        .arg("--engine")
        .arg(&engine)
        .assert()
        .success();
    let wasm_bytes = std::fs::metadata(site.join("crash_wasm_bg.wasm")).unwrap().len();
    let engine_js = std::fs::metadata(site.join("engine.js")).unwrap().len();
    eprintln!("web: crash_wasm_bg.wasm {wasm_bytes} bytes after wasm-opt; engine.js (glue + base64) {engine_js} bytes");

    let browser = cdp::Browser::launch(cdp::headless(&bin, &d.join("profile")));
    let mut page = browser.page();
    for domain in ["Runtime.enable", "Log.enable", "Page.enable"] {
        page.call(domain, json!({}));
    }
    page.call(
        "Emulation.setDeviceMetricsOverride",
        json!({ "width": 1280, "height": 900, "deviceScaleFactor": 1, "mobile": false }),
    );
    let url = format!("file://{}", site.join("index.html").display());
    page.call("Page.navigate", json!({ "url": url }));
    wait(
        &mut page,
        "typeof CRASH_LAST === 'object' && CRASH_LAST.run !== null && document.querySelector('#svgs svg')",
        "the first results from the WebAssembly engine",
    );
    let engine_line = page.eval("document.querySelector('#engine').textContent");
    assert_eq!(engine_line, json!("engine: WebAssembly, in this browser"));
    assert_eq!(page.eval("location.protocol"), json!("file:"));

    // Each example: the page's result is `crash run --json`'s.
    let mut names: Vec<String> = std::fs::read_dir(root().join("examples"))
        .unwrap()
        .filter_map(|e| e.ok()?.file_name().into_string().ok())
        .filter(|n| n.ends_with(".toml"))
        .collect();
    names.sort();
    let mut worst = 0.0f64;
    for name in &names {
        pick(&mut page, name);
        let shown = page.eval("CRASH_LAST.run.result");
        let path = format!("examples/{name}");
        let cli = command_json(&["run", &path, "--json"]);
        same(&shown, &cli, 1e-12, name, &mut worst);
        assert!(
            page.eval("document.querySelector('#pairs table') !== null") == json!(true),
            "{name}: the pairs table"
        );
    }
    eprintln!(
        "web: {} examples, largest relative difference page vs crash run --json: {worst:e}",
        names.len()
    );

    // Mode: crash3 from the page's selector, against `crash run --mode crash3`.
    pick(&mut page, "intersection.toml");
    page.eval("CRASH_LAST.run = null");
    page.eval("(() => { const s = document.querySelector('#mode'); s.value = 'crash3'; s.dispatchEvent(new Event('change')); })()");
    wait(
        &mut page,
        "CRASH_LAST.run !== null && CRASH_LAST.run.result.mode === 'crash3'",
        "the crash3 results",
    );
    let cli = command_json(&["run", "examples/intersection.toml", "--json", "--mode", "crash3"]);
    same(&page.eval("CRASH_LAST.run.result"), &cli, 1e-12, "crash3", &mut worst);
    page.eval(
        "(() => { const s = document.querySelector('#mode'); s.value = ''; s.dispatchEvent(new Event('change')); })()",
    );

    // Compare modes.
    page.click("document.querySelector('#compare')");
    wait(
        &mut page,
        "/Revised − CRASH3/.test(document.querySelector('#extra').innerText) && document.querySelector('#extra table')",
        "the comparison",
    );

    // Speed: reconstructions in the browser (the native figure: cargo bench -p crash-wasm).
    // The fastest of 10 rounds each: the machine may be shared.
    let per_run = page.eval(
        "(() => { const t = document.querySelector('#text').value; let best = Infinity; \
         for (let r = 0; r < 10; r++) { const t0 = performance.now(); engine.bench_reconstruct(t, 500); \
         best = Math.min(best, (performance.now() - t0) / 500 * 1000); } return [best]; })()",
    );
    let api_run = page.eval(
        "(() => { const t = document.querySelector('#text').value; let best = Infinity; \
         for (let r = 0; r < 10; r++) { const t0 = performance.now(); \
         for (let i = 0; i < 10; i++) engine.call('POST', '/api/run', t).free(); \
         best = Math.min(best, (performance.now() - t0) / 10); } return best; })()",
    );
    eprintln!(
        "web: intersection.toml in the browser: one reconstruction {:.2} µs; the page's whole answer (POST /api/run) {:.2} ms (fastest of 10 rounds)",
        per_run[0].as_f64().unwrap(),
        api_run.as_f64().unwrap()
    );

    // A Monte Carlo of 100 000 samples in the worker, against `crash mc`.
    pick(&mut page, "uncertain-intersection.toml");
    page.type_into("document.querySelector('#samples')", "100000");
    page.type_into("document.querySelector('#seed')", "7");
    page.eval("CRASH_LAST.mc = null");
    page.click("document.querySelector('#mc')");
    wait(
        &mut page,
        "document.querySelector('#mc-outputs')",
        "the Monte Carlo result",
    );
    let mc = page.eval("CRASH_LAST.mc");
    let cli = command_json(&[
        "mc",
        "examples/uncertain-intersection.toml",
        "--samples",
        "100000",
        "--seed",
        "7",
        "--all",
        "--json",
    ]);
    let median = |v: &Value, name: &str| -> f64 {
        let o = v["outputs"]
            .as_array()
            .unwrap()
            .iter()
            .find(|o| o["name"] == name)
            .unwrap();
        o["percentiles"]
            .as_array()
            .unwrap()
            .iter()
            .find(|p| p["p"].as_f64() == Some(50.0))
            .unwrap()["value"]
            .as_f64()
            .unwrap()
    };
    for name in ["vehicle[1].delta_v", "vehicle[2].delta_v"] {
        let (page_median, cli_median) = (median(&mc, name), median(&cli, name));
        eprintln!("web: Monte Carlo 100000 samples, seed 7: median {name} {page_median} in the page, {cli_median} from crash mc");
        assert!(
            (page_median - cli_median).abs() <= 1e-9 * cli_median.abs(),
            "{name}: {page_median} vs {cli_median}"
        );
    }
    let mut mc_worst = 0.0f64;
    same(&mc, &cli, 1e-9, "mc", &mut mc_worst);
    eprintln!(
        "web: the whole Monte Carlo result, largest relative difference {mc_worst:e}; {:.0} ms in the worker",
        page.eval("CRASH_LAST.mcMs").as_f64().unwrap_or(f64::NAN)
    );

    // A long run: its progress, then cancelled. Ten million samples (the
    // browser's limit, crash-wasm's BROWSER_MAX_SAMPLES) take about a
    // minute, so the run is still going when the cancel lands.
    assert_eq!(page.eval("document.querySelector('#samples').max"), json!("10000000"));
    page.type_into("document.querySelector('#samples')", "10000000");
    page.click("document.querySelector('#mc')");
    wait(
        &mut page,
        "!document.querySelector('#cancel').disabled && / of 10000000 samples/.test(document.querySelector('#extra').innerText)",
        "the Monte Carlo progress",
    );
    page.click("document.querySelector('#cancel')");
    wait(
        &mut page,
        "document.querySelector('#mc-cancelled')",
        "the cancelled run",
    );
    assert_eq!(page.eval("document.querySelector('#mc').disabled"), json!(false));

    // No batch without the server: its input hidden, the route refused.
    assert_eq!(page.eval("document.querySelector('#batchlabel').hidden"), json!(true));
    let batch = page.eval("(() => { const a = engine.call('POST', '/api/batch', 'a,b\\n1,2\\n'); const r = [a.status, a.body]; a.free(); return r; })()");
    assert_eq!(batch[0], json!(501), "{batch}");
    assert!(batch[1].as_str().unwrap().contains("crash batch"), "{batch}");

    // Sensitivity and refine, in the page's engine too.
    page.click("document.querySelector('#sensitivity')");
    wait(
        &mut page,
        "document.querySelector('#tornado svg rect')",
        "the tornado chart",
    );
    page.click("document.querySelector('#refine')");
    wait(
        &mut page,
        "document.querySelector('#refined-inputs')",
        "the refined inputs",
    );

    // The HTML report, downloaded.
    let downloads = d.join("downloads");
    std::fs::create_dir_all(&downloads).unwrap();
    let mut session = browser.session();
    session.call(
        "Browser.setDownloadBehavior",
        json!({ "behavior": "allow", "downloadPath": downloads.display().to_string(), "eventsEnabled": true }),
    );
    page.click("document.querySelector('#report')");
    let started = std::time::Instant::now();
    let begun = loop {
        session.call("Browser.getVersion", json!({}));
        if let Some(e) = session
            .events
            .iter()
            .find(|e| e["method"] == "Browser.downloadWillBegin")
        {
            break e.clone();
        }
        assert!(started.elapsed().as_secs() < 30, "no download: {:?}", session.events);
        std::thread::sleep(std::time::Duration::from_millis(100));
    };
    assert_eq!(
        begun["params"]["suggestedFilename"],
        "uncertain-intersection-report.html"
    );

    let shots = root().join("target/screenshots");
    std::fs::create_dir_all(&shots).unwrap();
    page.screenshot(&shots.join("web.png"));
    let errors = page.errors();
    assert!(errors.is_empty(), "console errors: {errors:?}");
}
