//! End to end in a real headless browser (Debian's `chromium`, installed by
//! `.ci/run`), driven from outside through the DevTools protocol
//! (`cdp.rs`): a user's path through the page at 1280 px, screenshots kept
//! in `target/screenshots/`; the HTML report prints to PDF.
//!
//! Without chromium the tests say so and pass on a developer's machine, but
//! fail in CI (where `CI` is set), so that they cannot pass unrun there.
//!
//! Not built for Windows: the Windows build's tests run under Wine on
//! Linux (issue 16), where Debian's chromium is a Linux program that a
//! Windows test cannot drive; the page itself is the same code.
#![cfg(not(windows))]

mod cdp;

use crash_serve::{ServeOptions, Server};
use serde_json::json;
use std::path::PathBuf;
use std::process::Command;

fn chromium() -> Option<PathBuf> {
    cdp::chromium()
}

fn headless(bin: &std::path::Path, profile: &str) -> Command {
    cdp::headless(bin, &artefacts().join(profile))
}

fn artefacts() -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../target/e2e");
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn screenshots() -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../target/screenshots");
    std::fs::create_dir_all(&dir).unwrap();
    dir
}

fn example(name: &str) -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
        .join("../../examples")
        .join(name)
        .canonicalize()
        .unwrap()
}

/// The form's input of `path` (a JS expression).
fn field(path: &str) -> String {
    format!(
        "Array.from(document.querySelectorAll('#form input')).find((i) => i.closest('tr').firstChild.textContent === '{path}')"
    )
}

/// Every number shown in the result tables has at most 4 significant
/// digits unless it is a whole number (the text report's rounding).
fn check_rounding(page: &mut cdp::Page, tables: &str) {
    let cells = page.eval(&format!(
        "Array.from(document.querySelectorAll('{tables}')).map((c) => c.textContent)"
    ));
    let mut numbers = 0;
    for c in cells.as_array().unwrap().iter().filter_map(|c| c.as_str()) {
        for word in c.split([' ', '±', '–']).filter(|w| !w.is_empty()) {
            let w = word.trim_start_matches(['-', '+']);
            if w.parse::<f64>().is_err() || !w.contains('.') {
                continue;
            }
            numbers += 1;
            let digits: String = w.chars().filter(char::is_ascii_digit).collect();
            let significant = digits.trim_start_matches('0').len();
            assert!(significant <= 4, "{word} in '{c}' has {significant} significant digits");
        }
    }
    assert!(numbers > 0, "no decimal number in {tables}");
}

/// The user's path through the page at 1280 px, driven from outside
/// through the DevTools protocol: open, edit a field of the form, read the
/// results, look at each diagram, run, follow and cancel a Monte Carlo,
/// sensitivity and refine with "apply", drop a CSV for a batch and download
/// its result; no console error at any point; screenshots in
/// target/screenshots/.
#[test]
fn a_user_works_a_case_through_the_page() {
    let Some(bin) = chromium() else { return };
    // Room for a run long enough to be cancelled (below): 200 000 samples,
    // the default limit, can end before the cancel arrives.
    let options = ServeOptions {
        max_samples: 20_000_000,
        ..ServeOptions::default()
    };
    let server = Server::bind("127.0.0.1:0".parse().unwrap(), options).expect("bind");
    let addr = server.local_addr();
    std::thread::spawn(move || server.run());
    let shots = screenshots();
    let browser = cdp::Browser::launch(headless(&bin, "profile-cdp"));
    let mut page = browser.page();
    for domain in ["Runtime.enable", "Log.enable", "Page.enable", "DOM.enable"] {
        page.call(domain, json!({}));
    }
    page.call(
        "Emulation.setDeviceMetricsOverride",
        json!({ "width": 1280, "height": 900, "deviceScaleFactor": 1, "mobile": false }),
    );
    page.call("Page.navigate", json!({ "url": format!("http://{addr}/") }));
    page.wait(
        "document.querySelector('#pairs table') && document.querySelector('#svgs svg')",
        "the first results",
    );

    // The numbers are rounded as the text report rounds them.
    let pairs = page.eval("document.querySelector('#pairs').innerText");
    let pairs = pairs.as_str().unwrap().to_string();
    assert!(pairs.contains("impact speed, vehicle 1"), "{pairs}");
    assert!(pairs.contains("61344") && !pairs.contains("61344.4"), "{pairs}");
    check_rounding(&mut page, "#pairs td");
    let xs = [
        61344.4,
        74.146,
        25.214,
        0.751_23,
        0.05,
        -4661.2,
        -0.000_01,
        -0.000_000_1,
        0.0,
        2.5,
        0.125,
        1234.5,
        99.995,
        1e-7,
        123_456_789.0,
        -0.5,
    ];
    let js = page.eval(&format!("JSON.stringify({xs:?}.map((x) => sig(x, 4)))"));
    let rust: Vec<String> = xs.iter().map(|&x| crash_core::format::significant(x, 4)).collect();
    assert_eq!(
        js.as_str().unwrap(),
        serde_json::to_string(&rust).unwrap(),
        "the page's rounding = crash_core::format"
    );
    page.screenshot(&shots.join("page.png"));

    // Type a new weight of vehicle 1 into the form: the results follow.
    let weight = page.eval(&format!("({}).value", field("vehicle[1].weight")));
    let heavier = (weight.as_str().unwrap().parse::<f64>().unwrap() + 1000.0).to_string();
    page.type_into(&field("vehicle[1].weight"), &heavier);
    page.wait(
        &format!("document.querySelector('#pairs').innerText !== {}", json!(pairs)),
        "the results of the new weight",
    );
    let text = page.eval("document.querySelector('#text').value");
    assert!(
        text.as_str().unwrap().contains(&format!("weight = {heavier}")),
        "the case text follows the form"
    );

    // Each diagram at the column's full width, a tab each; a click enlarges it.
    for (k, tab) in ["scene", "momentum", "crush1", "crush2"]
        .iter()
        .map(|k| (k, format!("#tab-{k}")))
    {
        page.click(&format!("document.querySelector('{tab}')"));
        page.wait(
            &format!("!document.querySelector('#diagram-{k}').hidden && document.querySelector('#diagram-{k} svg')"),
            "the diagram's tab",
        );
        let width = page.eval(&format!(
            "document.querySelector('#diagram-{k} svg').getBoundingClientRect().width"
        ));
        assert!(width.as_f64().unwrap() > 650.0, "{k} is {width} px wide at 1280 px");
        let others = page.eval("Array.from(document.querySelectorAll('#svgs > div')).filter((d) => !d.hidden).length");
        assert_eq!(others, json!(1), "one diagram at a time");
        page.screenshot(&shots.join(format!("diagram-{k}.png")));
    }
    page.click("document.querySelector('#svgs > div:not([hidden])')");
    page.wait("!document.querySelector('#zoom').hidden", "the enlarged diagram");
    page.screenshot(&shots.join("diagram-enlarged.png"));
    page.click("document.querySelector('#zoom')");
    page.wait(
        "document.querySelector('#zoom').hidden",
        "the enlarged diagram to close",
    );

    // A case with an event data recorder: its triples beside the pairs
    // (issue 12); a case with a scene: the spin analysis against the
    // simulation to the surveyed rest (issue 18).
    page.choose_file("#file", &example("edr-intersection.toml"));
    page.wait(
        "document.querySelector('#pairs').innerText.includes('Event data recorder')",
        "the recorder's triples",
    );
    let recorder = page.eval("document.querySelector('#pairs').innerText");
    let recorder = recorder.as_str().unwrap();
    assert!(
        recorder.contains("longitudinal delta-V, vehicle 1") && recorder.contains("recorder ± sd"),
        "{recorder}"
    );
    page.screenshot(&shots.join("page-recorder.png"));
    page.choose_file("#file", &example("scene-intersection.toml"));
    page.wait(
        "document.querySelector('#pairs').innerText.includes('Spin analysis vs simulation')",
        "the simulation pairs",
    );
    let sim = page.eval("document.querySelector('#pairs').innerText");
    assert!(sim.as_str().unwrap().contains("separation speed, vehicle 1"), "{sim}");

    // Open a case with uncertain inputs as a user does: the file chooser.
    page.choose_file("#file", &example("uncertain-intersection.toml"));
    page.wait(
        "document.querySelector('#text').value.includes('Intersection with uncertain measurements') && !document.querySelector('#status').textContent",
        "the opened case",
    );

    // A Monte Carlo run.
    page.type_into("document.querySelector('#samples')", "2000");
    page.click("document.querySelector('#mc')");
    page.wait("document.querySelector('#mc-outputs')", "the Monte Carlo result");
    let mc = page.eval("document.querySelector('#mc-outputs').innerText");
    assert!(mc.as_str().unwrap().contains("vehicle[1].impact_speed"), "{mc}");
    assert!(page
        .eval("document.querySelector('#extra').innerText")
        .as_str()
        .unwrap()
        .contains("2000 samples"));
    check_rounding(&mut page, "#mc-outputs td");

    // A long one (seconds even at millions of samples a second), followed
    // and cancelled.
    page.type_into("document.querySelector('#samples')", "20000000");
    page.click("document.querySelector('#mc')");
    page.wait(
        "!document.querySelector('#cancel').disabled && / of 20000000 samples/.test(document.querySelector('#extra').innerText)",
        "the Monte Carlo progress",
    );
    page.screenshot(&shots.join("mc-running.png"));
    page.click("document.querySelector('#cancel')");
    page.wait("document.querySelector('#mc-cancelled')", "the cancelled run");
    assert_eq!(page.eval("document.querySelector('#mc').disabled"), json!(false));

    // Compare modes: the differences table under its heading.
    page.click("document.querySelector('#compare')");
    page.wait(
        "(() => { const x = document.querySelector('#extra'); const h = x.querySelector('h2'); return h && h.textContent === 'Revised − CRASH3' && x.querySelectorAll('td').length > 0; })()",
        "the comparison of the modes",
    );

    // Sensitivity: a tornado chart.
    page.click("document.querySelector('#sensitivity')");
    page.wait("document.querySelector('#tornado svg rect')", "the tornado chart");
    let bars = page.eval("document.querySelectorAll('#tornado svg rect').length");
    assert!(bars.as_u64().unwrap() >= 4, "{bars} bars");
    let chart = page.eval("document.querySelector('#tornado').textContent");
    assert!(chart.as_str().unwrap().contains("input + 1 sd"), "{chart}");
    page.eval("document.querySelector('#tornado').scrollIntoView()");
    page.screenshot(&shots.join("sensitivity.png"));

    // Refine, then apply the refined inputs to the case.
    let before = page.eval("document.querySelector('#text').value");
    page.click("document.querySelector('#refine')");
    page.wait("document.querySelector('#refined-inputs')", "the refined inputs");
    check_rounding(&mut page, "#refined-inputs td");
    page.screenshot(&shots.join("refine.png"));
    page.click("document.querySelector('#apply')");
    page.wait(
        &format!("document.querySelector('#text').value !== {before}"),
        "the refined case in the editor",
    );
    let applied = page.eval("document.querySelector('#text').value");
    let applied = crash_case::parse_case(applied.as_str().unwrap(), crash_case::Format::Toml).expect("a valid case");
    let original = crash_case::parse_case(before.as_str().unwrap(), crash_case::Format::Toml).unwrap();
    let moved = applied
        .uncertain
        .iter()
        .zip(&original.uncertain)
        .filter(|(a, o)| (a.nominal - o.nominal).abs() > 1e-9 * o.nominal.abs().max(1.0))
        .count();
    assert!(moved > 0, "the refined values are in the case");

    // A CSV dropped on the page runs as a batch; its result downloads.
    let csv = example("batch-damage-only.csv");
    for t in ["dragEnter", "dragOver", "drop"] {
        page.call(
            "Input.dispatchDragEvent",
            json!({ "type": t, "x": 640, "y": 450, "data": { "items": [], "files": [csv.display().to_string()], "dragOperationsMask": 1 } }),
        );
    }
    page.wait("document.querySelector('#batch-summary')", "the batch summary");
    let rows = std::fs::read_to_string(&csv)
        .unwrap()
        .lines()
        .filter(|l| !l.trim().is_empty())
        .count()
        - 1;
    let summary = page.eval("document.querySelector('#batch-summary').textContent");
    assert!(
        summary.as_str().unwrap().starts_with(&format!("{rows} rows")),
        "{summary}"
    );
    page.screenshot(&shots.join("batch.png"));
    let downloads = artefacts().join("downloads");
    let _ = std::fs::remove_dir_all(&downloads);
    std::fs::create_dir_all(&downloads).unwrap();
    let mut session = browser.session();
    session.call(
        "Browser.setDownloadBehavior",
        json!({ "behavior": "allow", "downloadPath": downloads.display().to_string(), "eventsEnabled": true }),
    );
    let link =
        page.eval("(() => { const a = document.querySelector('#batch-download'); return [a.download, a.href]; })()");
    assert_eq!(link[0], "batch-damage-only-results.csv");
    assert!(link[1].as_str().unwrap().starts_with("blob:"), "{link}");
    page.click("document.querySelector('#batch-download')");
    let started = std::time::Instant::now();
    loop {
        session.call("Browser.getVersion", json!({}));
        // Headless chromium receives every byte but may leave the file
        // unfinalised (`.crdownload`): all bytes received is enough.
        let done = session.events.iter().any(|e| {
            e["method"] == "Browser.downloadProgress"
                && (e["params"]["state"] == "completed"
                    || (e["params"]["totalBytes"].as_u64() > Some(0)
                        && e["params"]["receivedBytes"] == e["params"]["totalBytes"]))
        });
        if done {
            break;
        }
        assert!(started.elapsed().as_secs() < 30, "no download: {:?}", session.events);
        std::thread::sleep(std::time::Duration::from_millis(100));
    }
    let begun = session
        .events
        .iter()
        .find(|e| e["method"] == "Browser.downloadWillBegin")
        .expect("the download begins");
    assert_eq!(begun["params"]["suggestedFilename"], "batch-damage-only-results.csv");
    // Every byte of the result CSV reached the browser's download (its
    // contents are checked through the API in tests/http.rs).
    let total = session
        .events
        .iter()
        .filter(|e| e["method"] == "Browser.downloadProgress")
        .filter_map(|e| e["params"]["totalBytes"].as_u64())
        .max()
        .unwrap_or(0);
    assert!(total > 1000, "the download holds {total} bytes");

    let errors = page.errors();
    assert!(errors.is_empty(), "console errors: {errors:?}");
}

#[test]
fn the_html_report_prints_to_pdf() {
    let Some(bin) = chromium() else { return };
    let text = include_str!("../../../examples/corner-impact.toml");
    let case = crash_case::parse_case(text, crash_case::Format::Toml).unwrap();
    let rec = crash_core::reconstruct::reconstruct(&case);
    let html = crash_report::html_report(&case, text, &rec, None, &Default::default());
    let page = artefacts().join("report.html");
    std::fs::write(&page, html).unwrap();
    let pdf = artefacts().join("report.pdf");
    let _ = std::fs::remove_file(&pdf);
    let out = headless(&bin, "profile-pdf")
        .arg("--no-pdf-header-footer")
        .arg(format!("--print-to-pdf={}", pdf.display()))
        .arg(format!("file://{}", page.canonicalize().unwrap().display()))
        .output()
        .expect("chromium runs");
    let bytes = std::fs::read(&pdf).unwrap_or_default();
    assert!(
        bytes.starts_with(b"%PDF") && bytes.len() > 10_000,
        "no PDF: {}",
        String::from_utf8_lossy(&out.stderr)
    );
}
