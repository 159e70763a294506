//! What users on Windows meet that Linux tests do not (issue 16): files
//! saved by Notepad, names with spaces and accented letters, paths with
//! drive letters and backslashes, a console without colour, standard
//! input, a report over a file open in another program, and batch output
//! replacing a file. Every test runs on Linux and, in CI, on the Windows
//! build under Wine (`.ci/run`); the ones marked `cfg(windows)` only there.

mod common;

use common::{crash, example, stderr_with, succeeds};
use std::path::Path;

/// A fresh folder of this test's own (tests run in parallel).
fn folder(name: &str) -> tempfile::TempDir {
    tempfile::Builder::new()
        .prefix(&format!("crash-{name}-"))
        .tempdir()
        .expect("a temporary folder")
}

/// The folder holds one file: a whole-or-nothing write left no temporary file.
fn only_one_file_in(dir: &Path) {
    let left: Vec<_> = std::fs::read_dir(dir)
        .unwrap()
        .flatten()
        .map(|e| e.file_name())
        .collect();
    assert_eq!(left.len(), 1, "no temporary file left: {left:?}");
}

fn json_of(path: &Path) -> serde_json::Value {
    let out = succeeds(crash().arg("run").arg(path).arg("--json"));
    serde_json::from_slice(&out.stdout).unwrap()
}

#[test]
fn a_case_saved_by_notepad_gives_the_same_result() {
    // UTF-8 with a byte-order mark and CRLF, UTF-16 little- and big-endian
    // with one: Notepad's "UTF-8 with BOM" and "Unicode" encodings.
    let text = std::fs::read_to_string(example("intersection.toml")).unwrap();
    let crlf = text.replace('\n', "\r\n");
    let dir = folder("notepad");
    let encodings: [(&str, Vec<u8>); 4] = [
        ("plain.toml", text.as_bytes().to_vec()),
        ("bom-crlf.toml", [&[0xEF, 0xBB, 0xBF][..], crlf.as_bytes()].concat()),
        (
            "utf16le.toml",
            [0xFF, 0xFE]
                .into_iter()
                .chain(crlf.encode_utf16().flat_map(u16::to_le_bytes))
                .collect(),
        ),
        (
            "utf16be.toml",
            [0xFE, 0xFF]
                .into_iter()
                .chain(crlf.encode_utf16().flat_map(u16::to_be_bytes))
                .collect(),
        ),
    ];
    let mut results = Vec::new();
    for (name, bytes) in encodings {
        let path = dir.path().join(name);
        std::fs::write(&path, bytes).unwrap();
        results.push(json_of(&path));
    }
    for r in &results[1..] {
        assert_eq!(r, &results[0]);
    }
}

#[test]
fn a_case_in_another_encoding_is_refused_with_what_to_do() {
    // Windows-1252 "Ü" (0xDC) in the title: not UTF-8.
    let text = std::fs::read_to_string(example("intersection.toml")).unwrap();
    let bytes = text.replacen("title = \"", "title = \"\u{1}", 1).into_bytes();
    let bytes: Vec<u8> = bytes.into_iter().map(|b| if b == 1 { 0xDC } else { b }).collect();
    let dir = folder("cp1252");
    let path = dir.path().join("case.toml");
    std::fs::write(&path, bytes).unwrap();
    let out = crash().arg("run").arg(&path).output().unwrap();
    assert_eq!(out.status.code(), Some(2));
    stderr_with(&out, &["not UTF-8", "save the file as UTF-8"]);
}

#[test]
fn names_with_spaces_and_accented_letters_are_read_and_written() {
    let dir = folder("names");
    let sub = dir.path().join("Fälle 2026");
    std::fs::create_dir(&sub).unwrap();
    let case = sub.join("Kreuzung Müller – Öztürk.toml");
    std::fs::copy(example("intersection.toml"), &case).unwrap();
    assert_eq!(json_of(&case), json_of(&example("intersection.toml")));
    let report = sub.join("Bericht Müller.html");
    succeeds(crash().arg("report").arg(&case).arg("-o").arg(&report));
    assert!(std::fs::read_to_string(&report).unwrap().contains("<html"));
}

#[test]
fn the_report_on_a_console_that_is_not_a_terminal_has_no_colour_codes() {
    // Output to a file or pipe (and a Windows console without ANSI) gets
    // plain text: no escape sequences.
    let out = succeeds(crash().arg("run").arg(example("intersection.toml")));
    assert!(!out.stdout.contains(&0x1B), "an escape sequence in piped output");
    let never = crash()
        .args(["--color", "never", "run"])
        .arg(example("intersection.toml"))
        .output()
        .unwrap();
    assert_eq!(never.stdout, out.stdout);
}

#[test]
fn output_into_a_pipe_closed_early_is_not_an_error() {
    // `crash compare … | head` quitting early is not a failure of the
    // reconstruction. Under Wine a pipe between two Windows programs, as
    // here, reports a plain broken pipe; the Windows codes that a Linux
    // reader's pipe gives (ERROR_PIPE_NOT_CONNECTED, seen as "cannot write
    // the output … os error 233" before the fix) are checked from the
    // Linux side by scripts/windows/compare-examples.py.
    use std::process::Stdio;
    let mut child = std::process::Command::new(env!("CARGO_BIN_EXE_crash"))
        .arg("compare")
        .arg(example("intersection.toml"))
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    // Read the first bytes, then go, as `head -5` does: the rest of the
    // report is written into a pipe with no reader.
    let mut first = [0u8; 64];
    std::io::Read::read_exact(child.stdout.as_mut().unwrap(), &mut first).unwrap();
    drop(child.stdout.take());
    let out = child.wait_with_output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success() && !err.contains("cannot write"), "{err}");
}

#[test]
fn a_dash_reads_the_case_from_standard_input() {
    // Notepad's bytes through a pipe: the byte-order mark is read there too.
    let text = std::fs::read_to_string(example("intersection.toml")).unwrap();
    let piped = [&[0xEF, 0xBB, 0xBF][..], text.replace('\n', "\r\n").as_bytes()].concat();
    let out = succeeds(crash().args(["run", "-", "--json"]).write_stdin(piped));
    let from_stdin: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(from_stdin, json_of(&example("intersection.toml")));
}

#[test]
fn batch_output_replaces_a_file_of_that_name_whole() {
    // The batch writes a temporary file and renames it over the output:
    // on Windows too, where a rename onto an existing file needs its own
    // call (std's rename does it).
    let dir = folder("batch-replace");
    let output = dir.path().join("results.csv");
    std::fs::write(&output, "an old file\n".repeat(1000)).unwrap();
    for _ in 0..2 {
        succeeds(
            crash()
                .arg("batch")
                .arg(example("batch-damage-only.csv"))
                .arg("-o")
                .arg(&output),
        );
    }
    let text = std::fs::read_to_string(&output).unwrap();
    assert!(!text.contains("an old file"));
    let rows = std::fs::read_to_string(example("batch-damage-only.csv"))
        .unwrap()
        .lines()
        .count();
    assert_eq!(text.lines().count(), rows, "the header and every row, once");
    only_one_file_in(dir.path());
}

#[test]
fn a_report_over_a_file_it_cannot_replace_leaves_the_file_as_it_was() {
    // The output's folder is a file: nothing can be written beside it.
    // (Windows' own case, a file open in another program, is below.)
    let dir = folder("blocked");
    let not_a_folder = dir.path().join("notes.txt");
    std::fs::write(&not_a_folder, "keep me").unwrap();
    let report = not_a_folder.join("report.html");
    let err = refused_report(&report);
    assert!(err.contains("cannot write") && err.contains("report.html"), "{err}");
    assert_eq!(std::fs::read_to_string(&not_a_folder).unwrap(), "keep me");
}

#[cfg(windows)]
#[test]
fn a_report_over_a_file_open_in_another_program_is_refused_and_the_file_kept() {
    use std::os::windows::fs::OpenOptionsExt;
    let dir = folder("open-elsewhere");
    let report = dir.path().join("report.html");
    std::fs::write(&report, "the old report").unwrap();
    // Opened with no sharing, as Word or Excel open a document.
    let held = std::fs::OpenOptions::new()
        .read(true)
        .share_mode(0)
        .open(&report)
        .unwrap();
    let err = refused_report(&report);
    assert!(
        err.contains("open in another program") && err.contains("unchanged"),
        "{err}"
    );
    drop(held);
    assert_eq!(std::fs::read_to_string(&report).unwrap(), "the old report");
    only_one_file_in(dir.path());
}

#[cfg(windows)]
#[test]
fn paths_with_a_drive_letter_and_backslashes_are_read() {
    let dir = folder("drive");
    let case = dir.path().join("rear.toml");
    std::fs::copy(example("rear-axial.toml"), &case).unwrap();
    // An absolute Windows path as a user types it: C:\...\rear.toml.
    let typed = std::path::absolute(&case).unwrap().to_string_lossy().replace('/', "\\");
    assert!(typed.as_bytes()[1] == b':' && typed.contains('\\'), "{typed}");
    let out = succeeds(crash().args(["run", &typed, "--json"]));
    let by_typed: serde_json::Value = serde_json::from_slice(&out.stdout).unwrap();
    assert_eq!(by_typed, json_of(&example("rear-axial.toml")));
}

/// `crash report` of the intersection example into `report`, which must be
/// refused with exit 1: its message.
fn refused_report(report: &std::path::Path) -> String {
    let out = crash()
        .arg("report")
        .arg(example("intersection.toml"))
        .arg("-o")
        .arg(report)
        .output()
        .unwrap();
    assert_eq!(out.status.code(), Some(1));
    String::from_utf8_lossy(&out.stderr).into_owned()
}
