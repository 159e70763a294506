//! The server over a real loopback socket: one server per test, a raw
//! HTTP/1.1 client, a bounded number of requests.

use std::io::{Read, Write};
use std::net::{SocketAddr, TcpStream};
use std::time::Duration;

use crash_serve::{ServeOptions, Server};
use serde_json::Value;

fn start() -> SocketAddr {
    let server = Server::bind("127.0.0.1:0".parse().unwrap(), ServeOptions::default()).expect("bind");
    let addr = server.local_addr();
    std::thread::spawn(move || server.run());
    addr
}

struct Answer {
    status: u16,
    head: String,
    body: Vec<u8>,
}

impl Answer {
    fn text(&self) -> String {
        String::from_utf8_lossy(&self.body).into_owned()
    }
    fn json(&self) -> Value {
        serde_json::from_slice(&self.body).unwrap_or_else(|e| panic!("not JSON ({e}): {}", self.text()))
    }
}

fn request(addr: SocketAddr, method: &str, path: &str, body: &[u8]) -> Answer {
    let mut s = TcpStream::connect(addr).expect("connect");
    s.set_read_timeout(Some(Duration::from_secs(120))).unwrap();
    let head = format!(
        "{method} {path} HTTP/1.1\r\nHost: {addr}\r\nContent-Type: text/plain\r\nContent-Length: {}\r\nConnection: close\r\n\r\n",
        body.len()
    );
    s.write_all(head.as_bytes()).unwrap();
    // The server may answer (413) before reading everything: ignore a write error.
    let _ = s.write_all(body);
    let mut raw = Vec::new();
    let _ = s.read_to_end(&mut raw);
    let split = raw
        .windows(4)
        .position(|w| w == b"\r\n\r\n")
        .expect("a complete HTTP answer");
    let head = String::from_utf8_lossy(&raw[..split]).into_owned();
    let status = head.split(' ').nth(1).and_then(|c| c.parse().ok()).expect("status");
    let mut body = raw[split + 4..].to_vec();
    if head.to_ascii_lowercase().contains("transfer-encoding: chunked") {
        body = dechunk(&body);
    }
    Answer { status, head, body }
}

/// The body of a chunked answer.
fn dechunk(mut raw: &[u8]) -> Vec<u8> {
    let mut out = Vec::new();
    loop {
        let eol = raw.windows(2).position(|w| w == b"\r\n").expect("chunk size line");
        let size = std::str::from_utf8(&raw[..eol])
            .unwrap()
            .split(';')
            .next()
            .unwrap()
            .trim();
        let size = usize::from_str_radix(size, 16).expect("chunk size");
        if size == 0 {
            return out;
        }
        out.extend_from_slice(&raw[eol + 2..eol + 2 + size]);
        raw = &raw[eol + 2 + size + 2..];
    }
}

fn example() -> String {
    crash_case::TEMPLATE.to_string()
}

/// The entry of `outputs` named `name` in an mc or sensitivity answer.
fn output<'a>(v: &'a Value, name: &str) -> &'a Value {
    let outputs = v["outputs"].as_array().expect("outputs");
    outputs
        .iter()
        .find(|o| o["name"] == name)
        .unwrap_or_else(|| panic!("{name} in the outputs"))
}

#[test]
fn page_is_self_contained_html() {
    let addr = start();
    let a = request(addr, "GET", "/", b"");
    assert_eq!(a.status, 200);
    assert!(a.head.to_ascii_lowercase().contains("content-type: text/html"));
    let page = a.text();
    assert!(page.starts_with("<!DOCTYPE html>"));
    assert!(
        !page.contains("http://") && !page.contains("https://"),
        "the page names a URL"
    );
    assert!(page.contains("<textarea"));
    assert!(page.contains("[[vehicle]]"), "the example is in the page");
    assert_eq!(request(addr, "GET", "/nothing", b"").status, 404);
    assert_eq!(request(addr, "GET", "/api/run", b"").status, 405);
}

#[test]
fn run_compare_and_robustness() {
    let addr = start();
    let ex = example();

    // The example: the contract's keys, the four diagrams.
    let a = request(addr, "POST", "/api/run", ex.as_bytes());
    assert_eq!(a.status, 200, "{}", a.text());
    let v = a.json();
    for key in [
        "mode",
        "pairs",
        "vehicles",
        "warnings",
        "closing_speed",
        "units",
        "options",
    ] {
        assert!(v["result"].get(key).is_some(), "result has no {key}");
    }
    assert_eq!(v["result"]["vehicles"].as_array().map(Vec::len), Some(2));
    for key in ["scene", "momentum", "crush1", "crush2"] {
        assert!(v["svg"][key].as_str().is_some_and(|s| s.contains("<svg")), "svg {key}");
    }
    assert!(v["warning_help"].is_object());

    // The mode override.
    let a = request(addr, "POST", "/api/run?mode=crash3", ex.as_bytes());
    assert_eq!(a.json()["result"]["mode"], "crash3");
    assert_eq!(request(addr, "POST", "/api/run?mode=fast", ex.as_bytes()).status, 400);

    // Compare.
    let a = request(addr, "POST", "/api/compare", ex.as_bytes());
    assert_eq!(a.status, 200, "{}", a.text());
    let v = a.json();
    assert!(v["revised"].is_object() && v["crash3"].is_object() && v["differences"].is_array());

    // An invalid case: 400 with the field path, as on the command line.
    let bad = ex.replacen("weight = 3000", "weight = -3000", 1);
    assert_ne!(bad, ex);
    let a = request(addr, "POST", "/api/run", bad.as_bytes());
    assert_eq!(a.status, 400);
    let v = a.json();
    let msg = v["error"].as_str().unwrap();
    assert!(msg.contains("vehicle[1].weight"), "{msg}");
    assert!(v["errors"][0]["path"].as_str().unwrap().contains("vehicle[1].weight"));

    // A string where a number belongs, a huge number.
    for replacement in [
        "weight = \"heavy\"",
        "weight = 1e400",
        "weight = 99999999999999999999999",
    ] {
        let bad = ex.replacen("weight = 3000", replacement, 1);
        let a = request(addr, "POST", "/api/run", bad.as_bytes());
        assert_eq!(a.status, 400, "{replacement}: {}", a.text());
        assert!(a.json()["error"].as_str().is_some());
    }

    // Huge but finite: the case layer accepts it; the answer is a result, not a crash.
    let huge = ex.replacen("weight = 3000", "weight = 1e300", 1);
    let a = request(addr, "POST", "/api/run", huge.as_bytes());
    assert!(a.status == 200 || a.status == 400, "{}", a.status);
    assert!(a.json().is_object());

    // Too large: 413 with a clear message.
    let big = vec![b'#'; 2 << 20];
    let a = request(addr, "POST", "/api/run", &big);
    assert_eq!(a.status, 413);
    assert!(a.json()["error"].as_str().unwrap().contains("larger than the limit"));

    // Garbage and invalid UTF-8.
    let a = request(addr, "POST", "/api/run", b"\x00\x01 this is = not [ toml");
    assert_eq!(a.status, 400);
    assert!(a.json()["error"].as_str().unwrap().contains("syntax error"));
    let a = request(addr, "POST", "/api/run", b"title = \"\xff\xfe\"");
    assert_eq!(a.status, 400);
    assert!(a.json()["error"].as_str().unwrap().contains("UTF-8"));
    assert_eq!(request(addr, "POST", "/api/run", b"").status, 400);

    // A request for another host name (DNS rebinding).
    let mut s = TcpStream::connect(addr).unwrap();
    s.write_all(b"GET / HTTP/1.1\r\nHost: evil.example\r\nConnection: close\r\n\r\n")
        .unwrap();
    let mut raw = String::new();
    let _ = s.read_to_string(&mut raw);
    assert!(raw.starts_with("HTTP/1.1 403"), "{raw}");

    // After all that, the server still answers.
    let a = request(addr, "POST", "/api/run", ex.as_bytes());
    assert_eq!(a.status, 200);
    assert!(a.json()["result"]["pairs"].is_array());
}

#[test]
fn monte_carlo() {
    let addr = start();
    let ex = example();
    let uncertain = ex.replacen("\nfriction = 0.7 ", "\nfriction = { value = 0.7, sd = 0.05 } ", 1);
    assert_ne!(uncertain, ex);
    let a = request(addr, "POST", "/api/mc?samples=2000&seed=7", uncertain.as_bytes());
    assert_eq!(a.status, 200, "{}", a.text());
    let v = a.json();
    assert_eq!(v["samples"], 2000);
    assert_eq!(v["seed"], 7);
    assert_eq!(v["inputs"].as_array().map(Vec::len), Some(1));
    let speed = output(&v, "vehicle[1].impact_speed");
    assert!(speed["mean"].as_f64().unwrap() > 0.0);
    assert!(speed["sd"].as_f64().unwrap() > 0.0);

    // No uncertain input, too many samples, not a number: 400.
    let a = request(addr, "POST", "/api/mc?samples=100", ex.as_bytes());
    assert_eq!(a.status, 400);
    assert!(a.json()["error"].as_str().unwrap().contains("no uncertain inputs"));
    assert_eq!(
        request(addr, "POST", "/api/mc?samples=200001", uncertain.as_bytes()).status,
        400
    );
    assert_eq!(
        request(addr, "POST", "/api/mc?samples=lots", uncertain.as_bytes()).status,
        400
    );
    assert_eq!(
        request(addr, "POST", "/api/mc?samples=0", uncertain.as_bytes()).status,
        400
    );
}

#[test]
fn refuses_a_non_loopback_address() {
    let err = Server::bind("0.0.0.0:0".parse().unwrap(), ServeOptions::default())
        .err()
        .expect("refused");
    assert!(matches!(err, crash_serve::Error::NotLoopback(_)));
}

#[test]
fn a_hostile_content_length_does_not_take_the_server_down() {
    // Review finding: tiny_http 0.12 allocated the whole declared body when
    // it dropped an unread request, so a claim of terabytes aborted the
    // process (patched in vendor/tiny_http).
    use std::io::{Read, Write};
    let addr = start();
    for claim in ["999999999999", "18446744073709551615"] {
        let mut s = std::net::TcpStream::connect(addr).unwrap();
        s.set_read_timeout(Some(std::time::Duration::from_secs(10))).unwrap();
        write!(
            s,
            "POST /api/run HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Length: {claim}\r\n\r\nabc"
        )
        .unwrap();
        let mut head = [0u8; 12];
        let n = s.read(&mut head).unwrap_or(0);
        assert!(
            String::from_utf8_lossy(&head[..n]).starts_with("HTTP/1.1 413"),
            "{:?}",
            &head[..n]
        );
    }
    // The server still answers.
    let a = request(addr, "POST", "/api/run", example().as_bytes());
    assert_eq!(a.status, 200);
}

const UNCERTAIN: &str = include_str!("../../../examples/uncertain-intersection.toml");

#[test]
fn a_named_monte_carlo_job_gives_the_same_result_and_can_be_cancelled() {
    let addr = start();
    let plain = request(addr, "POST", "/api/mc?samples=3000&seed=5", UNCERTAIN.as_bytes());
    let named = request(addr, "POST", "/api/mc?samples=3000&seed=5&job=a1", UNCERTAIN.as_bytes());
    assert_eq!(named.status, 200, "{}", named.text());
    assert_eq!(
        plain.json()["outputs"],
        named.json()["outputs"],
        "chunk by chunk = crash mc"
    );
    // Finished: no longer running.
    assert_eq!(
        request(addr, "GET", "/api/progress?job=a1", b"").json()["running"],
        false
    );
    assert_eq!(
        request(addr, "POST", "/api/cancel?job=a1", b"").json()["cancelled"],
        false
    );
    assert_eq!(
        request(addr, "POST", "/api/mc?samples=10&job=no%20good", UNCERTAIN.as_bytes()).status,
        400
    );

    // A long run, cancelled while it runs.
    let long = std::thread::spawn(move || {
        request(
            addr,
            "POST",
            "/api/mc?samples=200000&seed=1&job=long",
            UNCERTAIN.as_bytes(),
        )
        .json()
    });
    let started = std::time::Instant::now();
    loop {
        let p = request(addr, "GET", "/api/progress?job=long", b"");
        if p.json()["running"] == true {
            assert_eq!(p.json()["samples"], 200000);
            break;
        }
        assert!(started.elapsed() < Duration::from_secs(60), "the job never started");
        std::thread::sleep(Duration::from_millis(20));
    }
    assert_eq!(
        request(addr, "POST", "/api/cancel?job=long", b"").json()["cancelled"],
        true
    );
    let v = long.join().unwrap();
    assert_eq!(v["cancelled"], true, "{v}");
    assert_eq!(request(addr, "GET", "/api/cancel?job=long", b"").status, 405);
}

#[test]
fn sensitivity_and_refine() {
    let addr = start();
    let a = request(addr, "POST", "/api/sensitivity", UNCERTAIN.as_bytes());
    assert_eq!(a.status, 200, "{}", a.text());
    let v = a.json();
    let speed = output(&v, "vehicle[1].impact_speed");
    assert!(!speed["effects"].as_array().unwrap().is_empty());
    assert!(speed["effects"][0]["per_sd"].is_number());

    let a = request(addr, "POST", "/api/refine", UNCERTAIN.as_bytes());
    assert_eq!(a.status, 200, "{}", a.text());
    let v = a.json();
    assert!(!v["inputs"].as_array().unwrap().is_empty());
    let text = v["refined_case"]["text"].as_str().expect("the refined case's text");
    assert_ne!(text, UNCERTAIN);
    let refined = crash_case::parse_case(text, crash_case::Format::Toml).expect("the refined case parses");
    assert_eq!(refined.vehicles.len(), 2);
    // Comments kept: it is the user's file, edited.
    assert!(text.contains("# The intersection example"));

    // No uncertain input: 400 with the command line's message.
    let a = request(addr, "POST", "/api/sensitivity", example().as_bytes());
    assert_eq!(a.status, 400);
    assert!(a.json()["error"].as_str().unwrap().contains("no uncertain inputs"));
    assert_eq!(request(addr, "GET", "/api/refine", b"").status, 405);
}

#[test]
fn a_batch_of_csv_rows() {
    let addr = start();
    let csv = include_str!("../../../examples/batch-damage-only.csv");
    let a = request(addr, "POST", "/api/batch", csv.as_bytes());
    assert_eq!(a.status, 200, "{}", a.text());
    let v = a.json();
    let rows = csv.lines().filter(|l| !l.trim().is_empty()).count() as u64 - 1;
    assert_eq!(v["summary"]["rows"], rows);
    assert!(v["summary"].get("input").is_none(), "no temporary path shown");
    let out = v["csv"].as_str().unwrap();
    assert_eq!(out.lines().count() as u64, rows + 1);
    assert!(out.lines().next().unwrap().starts_with("case_id,"));
    // A header the batch cannot read: 400, and no temporary file left.
    let a = request(addr, "POST", "/api/batch", b"nonsense,columns\n1,2\n");
    assert_eq!(a.status, 400, "{}", a.text());
    assert!(!a.json()["error"].as_str().unwrap().contains("crash-serve-batch"));
    assert_eq!(request(addr, "POST", "/api/batch", b"  ").status, 400);
    let left = std::fs::read_dir(std::env::temp_dir())
        .unwrap()
        .flatten()
        .filter(|e| {
            e.file_name()
                .to_string_lossy()
                .starts_with(&format!("crash-serve-batch-{}-", std::process::id()))
        })
        .count();
    assert_eq!(left, 0, "temporary files left behind");
}

#[test]
fn the_scene_is_drawn_as_surveyed() {
    // examples/scene-intersection.toml gives [vehicle.scene]: the page's
    // scene is the one `crash plot` draws from the survey, not the one
    // rebuilt from the reduced courses.
    let addr = start();
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/scene-intersection.toml");
    let text = std::fs::read_to_string(path).unwrap();
    let a = request(addr, "POST", "/api/run", text.as_bytes());
    assert_eq!(a.status, 200, "{}", a.text());
    let page = a.json()["svg"]["scene"].as_str().unwrap().to_string();
    let (case, scenes) = crash_case::load_case_with_scenes(path).unwrap();
    let rec = crash_core::reconstruct::reconstruct(&case);
    let scene = crash_report::svg::Plot::Scene;
    assert_eq!(page, crash_report::svg::plot_svg_surveyed(&case, &rec, scene, &scenes));
    assert_ne!(page, crash_report::plot_svg(&case, &rec, scene));
}
