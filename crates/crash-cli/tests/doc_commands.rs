//! The commands the docs show run as shown: every `crash …` line (and
//! `cargo run [--release] -- …`, the same binary) in the fenced code blocks
//! of README.md and docs/*.md is run from the repository root and must exit
//! 0, or the code its comment states (`# exit 2`).
//!
//! Rules, so that the run stays short and touches nothing:
//! - `-o`/`--output` paths and `> file` redirections go to a scratch
//!   directory (stdout is then discarded);
//! - `--samples N` above 500 runs with 500 and `--cases N` above 20 with 20
//!   (the docs show production sizes; the command line is what is checked);
//! - a trailing `# comment` is not part of the command; `\` continues a line;
//! - [`SKIP`] lists what cannot run here, each with its reason.

use assert_cmd::Command;
use std::path::{Path, PathBuf};

/// Commands not run, by their start, with the reason.
const SKIP: [(&str, &str); 3] = [
    (
        "crash serve",
        "serves until stopped (crates/crash-serve/tests cover it)",
    ),
    (
        "crash web",
        "needs the WebAssembly engine of scripts/web/build.sh (crates/crash-cli/tests/web.rs covers it)",
    ),
    ("crash run my-case.toml", "the user's own file"),
];

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../..")
}

/// One documented command: where, the words, the expected exit code.
struct Documented {
    place: String,
    words: Vec<String>,
    code: i32,
}

/// The `crash` commands in the fenced blocks of one Markdown file.
fn commands(path: &Path) -> Vec<Documented> {
    let text = std::fs::read_to_string(path).unwrap();
    let name = path.strip_prefix(root()).unwrap_or(path).display().to_string();
    let mut out = Vec::new();
    let mut fenced = false;
    let mut pending = String::new();
    let mut start = 0;
    for (i, line) in text.lines().enumerate() {
        if line.trim_start().starts_with("```") {
            fenced = !fenced;
            pending.clear();
            continue;
        }
        if !fenced {
            continue;
        }
        if pending.is_empty() {
            start = i + 1;
        }
        let line = line.trim();
        if let Some(body) = line.strip_suffix('\\') {
            pending.push_str(body);
            pending.push(' ');
            continue;
        }
        pending.push_str(line);
        let full = std::mem::take(&mut pending);
        let full = full.strip_prefix("$ ").unwrap_or(&full).to_string();
        let (command, comment) = split_comment(&full);
        let command = command.trim();
        let rest = if let Some(r) = command.strip_prefix("crash ") {
            r
        } else if let Some(r) = command
            .strip_prefix("cargo run --release -- ")
            .or_else(|| command.strip_prefix("cargo run -- "))
        {
            r
        } else {
            continue;
        };
        let code = comment
            .split_whitespace()
            .collect::<Vec<_>>()
            .windows(2)
            .find(|w| w[0] == "exit")
            .and_then(|w| w[1].parse().ok())
            .unwrap_or(0);
        out.push(Documented {
            place: format!("{name}:{start}"),
            words: words(rest),
            code,
        });
    }
    out
}

/// The command and its `# comment` (a `#` outside quotes after a blank).
fn split_comment(line: &str) -> (&str, &str) {
    let mut quoted = false;
    let bytes = line.as_bytes();
    for (i, &b) in bytes.iter().enumerate() {
        match b {
            b'"' => quoted = !quoted,
            b'#' if !quoted && (i == 0 || bytes[i - 1] == b' ') => return (&line[..i], &line[i + 1..]),
            _ => {}
        }
    }
    (line, "")
}

/// Shell words: blanks split, double quotes group.
fn words(s: &str) -> Vec<String> {
    let mut out = Vec::new();
    let mut word = String::new();
    let (mut quoted, mut any) = (false, false);
    for c in s.chars() {
        match c {
            '"' => {
                quoted = !quoted;
                any = true;
            }
            c if c.is_whitespace() && !quoted => {
                if any || !word.is_empty() {
                    out.push(std::mem::take(&mut word));
                }
                any = false;
            }
            c => word.push(c),
        }
    }
    if any || !word.is_empty() {
        out.push(word);
    }
    out
}

/// The arguments as run: outputs into `scratch`, sizes capped; `None`
/// when the command is in [`SKIP`].
fn as_run(words: &[String], scratch: &Path) -> Option<(Vec<String>, bool)> {
    let line = format!("crash {}", words.join(" "));
    if SKIP.iter().any(|(start, _)| line.starts_with(start)) {
        return None;
    }
    let mut args = Vec::new();
    let mut redirected = false;
    let mut it = words.iter().peekable();
    while let Some(w) = it.next() {
        match w.as_str() {
            "-o" | "--output" | ">" => {
                let target = it.next().expect("an output path");
                let file = Path::new(target).file_name().unwrap_or_default();
                let path = scratch.join(file).display().to_string();
                if w == ">" {
                    redirected = true;
                } else {
                    args.push(w.clone());
                    // `-o -` is standard output.
                    args.push(if target == "-" { target.clone() } else { path });
                }
            }
            "--samples" | "--cases" => {
                let cap = if w == "--samples" { 500 } else { 20 };
                let n: u64 = it.next().and_then(|n| n.parse().ok()).expect("a number");
                args.push(w.clone());
                args.push(n.min(cap).to_string());
            }
            _ => args.push(w.clone()),
        }
    }
    Some((args, redirected))
}

#[test]
fn every_documented_command_runs() {
    let mut files = vec![root().join("README.md")];
    let mut docs: Vec<PathBuf> = std::fs::read_dir(root().join("docs"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "md"))
        .collect();
    docs.sort();
    files.extend(docs);
    let scratch = Path::new(env!("CARGO_TARGET_TMPDIR")).join("doc-commands");
    let _ = std::fs::remove_dir_all(&scratch);
    std::fs::create_dir_all(&scratch).unwrap();
    let (mut ran, mut failures) = (0, Vec::new());
    for file in &files {
        for d in commands(file) {
            let Some((args, _redirected)) = as_run(&d.words, &scratch) else {
                continue;
            };
            let out = Command::cargo_bin("crash")
                .unwrap()
                .args(&args)
                .current_dir(root())
                .timeout(std::time::Duration::from_secs(60))
                .output()
                .unwrap();
            ran += 1;
            if out.status.code() != Some(d.code) {
                failures.push(format!(
                    "{}: crash {} exited {:?} (documented {}): {}",
                    d.place,
                    args.join(" "),
                    out.status.code(),
                    d.code,
                    String::from_utf8_lossy(&out.stderr).lines().next().unwrap_or("")
                ));
            }
        }
    }
    assert!(
        failures.is_empty(),
        "documented commands that fail:\n{}",
        failures.join("\n")
    );
    assert!(ran >= 10, "only {ran} documented commands found");
}

#[test]
fn the_extraction_rules() {
    assert_eq!(
        words(r#"stiffness "honda civic 2003" --json"#),
        ["stiffness", "honda civic 2003", "--json"]
    );
    assert_eq!(
        split_comment("accuracy   # --markdown: the tables").0.trim(),
        "accuracy"
    );
    assert_eq!(split_comment(r#"run "a # b""#).1, "");
    let scratch = Path::new("/tmp/x");
    let w = words("mc case.toml --samples 20000 -o out/r.toml");
    let (args, _) = as_run(&w, scratch).unwrap();
    // The scratch folder joined the platform's way (a backslash on Windows).
    let out = scratch.join("r.toml");
    assert_eq!(
        args,
        ["mc", "case.toml", "--samples", "500", "-o", &out.to_string_lossy()]
    );
    assert!(as_run(&words("serve --port 0"), scratch).is_none());
}
