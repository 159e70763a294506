//! Helpers shared by the command-line tests.
#![allow(dead_code)]

use assert_cmd::Command;
use std::path::{Path, PathBuf};

/// The `crash` binary of this build.
pub fn crash() -> Command {
    Command::cargo_bin("crash").expect("the binary builds")
}

/// The repository's examples/ folder.
pub fn examples_dir() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("../../examples")
}

/// A file in examples/.
pub fn example(name: &str) -> PathBuf {
    examples_dir().join(name)
}

/// The standard output of `out`, which must contain every one of `needles`.
pub fn stdout_with(out: &std::process::Output, needles: &[&str]) -> String {
    let text = String::from_utf8(out.stdout.clone()).expect("UTF-8");
    for needle in needles {
        assert!(text.contains(needle), "no {needle:?} in:\n{text}");
    }
    text
}

/// The standard error of `out`, which must contain every one of `needles`.
pub fn stderr_with(out: &std::process::Output, needles: &[&str]) -> String {
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    for needle in needles {
        assert!(err.contains(needle), "no {needle:?} in:\n{err}");
    }
    err
}

/// The output of `command`, which must succeed (its standard error says why not).
pub fn succeeds(command: &mut Command) -> std::process::Output {
    let out = command.output().unwrap();
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    out
}

/// The standard error of `command`, which must exit with 2 (bad input).
pub fn bad_input(command: &mut Command) -> String {
    let out = command.output().unwrap();
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert_eq!(out.status.code(), Some(2), "{err}");
    err
}
