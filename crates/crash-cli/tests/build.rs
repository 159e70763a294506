//! The hand-over to the x86-64-v3 build (crates/crash-cli/src/build.rs):
//! the portable binary, copied into a folder with a stand-in for
//! `crash-x86-64-v3` beside it (a shell script that prints what it was
//! given), hands its command line over when the processor has AVX2 and
//! FMA, keeps running with `CRASH_BUILD=portable`, and runs alone when
//! nothing lies beside it; a build handed over to never hands over again,
//! and one of another version hands back. The real x86-64-v3 build's outputs are compared
//! with the portable build's in CI (`scripts/compare-builds.py`).
#![cfg(unix)]

use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::process::Command;

/// The portable binary copied into a fresh folder, optionally with the
/// stand-in beside it.
fn folder(with_other: bool) -> (tempfile::TempDir, PathBuf) {
    let dir = tempfile::tempdir().expect("a temporary folder");
    let crash = dir.path().join("crash");
    std::fs::copy(assert_cmd::cargo::cargo_bin("crash"), &crash).expect("the binary copies");
    if with_other {
        let other = dir.path().join("crash-x86-64-v3");
        std::fs::write(
            &other,
            "#!/bin/sh\necho \"stand-in for the x86-64-v3 build: argv0=$0 from=$CRASH_HANDED_OVER_FROM args=$*\"\nexit 7\n",
        )
        .expect("the stand-in writes");
        std::fs::set_permissions(&other, std::fs::Permissions::from_mode(0o755)).expect("executable");
    }
    (dir, crash)
}

fn run(crash: &Path, portable: bool, args: &[&str]) -> std::process::Output {
    let mut command = Command::new(crash);
    command
        .args(args)
        .env_remove("CRASH_HANDED_OVER_FROM")
        .env_remove("CRASH_HANDED_OVER_VERSION")
        .env_remove("CRASH_HANDED_OVER_EXE");
    if portable {
        command.env("CRASH_BUILD", "portable");
    } else {
        command.env_remove("CRASH_BUILD");
    }
    command.output().expect("the binary runs")
}

fn has_avx2_and_fma() -> bool {
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Whether the binary under test is the portable build (a test run built
/// with `-C target-cpu=x86-64-v3` is the other one, which never hands over).
fn portable_under_test() -> bool {
    let (_dir, crash) = folder(false);
    String::from_utf8_lossy(&run(&crash, true, &["--version"]).stdout).contains("(portable build)")
}

#[test]
fn the_portable_build_hands_over_when_the_processor_has_avx2() {
    let (_dir, crash) = folder(true);
    let out = run(&crash, false, &["--version", "extra"]);
    let stdout = String::from_utf8_lossy(&out.stdout);
    if has_avx2_and_fma() && portable_under_test() {
        // The other build got the arguments, argv[0] and the exit status.
        assert_eq!(out.status.code(), Some(7), "{stdout}");
        assert!(stdout.starts_with("stand-in for the x86-64-v3 build"), "{stdout}");
        assert!(stdout.contains("args=--version extra"), "{stdout}");
        // The command the user typed, for the other build's usage lines.
        assert!(stdout.contains(&format!("from={}", crash.display())), "{stdout}");
    } else {
        // Without AVX2 this build runs itself (clap prints the version
        // before it reads the extra word).
        assert!(out.status.success(), "{stdout}");
        assert!(stdout.starts_with("crash ") && stdout.contains(" build)"), "{stdout}");
    }
}

#[test]
fn crash_build_portable_keeps_the_portable_build() {
    let (_dir, crash) = folder(true);
    let out = run(&crash, true, &["--version"]);
    assert!(out.status.success());
    let stdout = String::from_utf8_lossy(&out.stdout);
    let build = if portable_under_test() { "portable" } else { "x86-64-v3" };
    assert_eq!(
        stdout.trim(),
        format!("crash {} ({build} build)", env!("CARGO_PKG_VERSION"))
    );
}

#[test]
fn alone_the_portable_build_runs() {
    let (_dir, crash) = folder(false);
    let out = run(&crash, false, &["--version"]);
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains(" build)"));
    // A bad command line names the command the user ran.
    let out = run(&crash, false, &["no-such-command"]);
    assert_eq!(out.status.code(), Some(2));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(stderr.contains("Usage: crash "), "{stderr}");
}

#[test]
fn a_build_handed_over_to_does_not_hand_over_again() {
    // The portable binary under the other's name too: without the guard
    // it would start itself forever.
    let (dir, crash) = folder(false);
    let other = dir.path().join("crash-x86-64-v3");
    std::fs::copy(&crash, &other).expect("the copy");
    let out = Command::new(&crash)
        .arg("--version")
        .env_remove("CRASH_BUILD")
        .env_remove("CRASH_HANDED_OVER_VERSION")
        .output()
        .expect("runs");
    assert!(out.status.success(), "{}", String::from_utf8_lossy(&out.stderr));
    assert!(String::from_utf8_lossy(&out.stdout).contains(" build)"));
}

#[test]
fn a_build_of_another_version_hands_back_to_the_portable_one() {
    // As if an old crash-x86-64-v3 had been started by a newer crash (the
    // stand-in plays the portable build it hands back to).
    let (dir, crash) = folder(true);
    let portable = dir.path().join("crash-x86-64-v3");
    let out = Command::new(&crash)
        .args(["mc", "case.toml"])
        .env("CRASH_HANDED_OVER_FROM", "crash")
        .env("CRASH_HANDED_OVER_VERSION", "99.0.0")
        .env("CRASH_HANDED_OVER_EXE", &portable)
        .output()
        .expect("runs");
    let (stdout, stderr) = (
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr),
    );
    assert!(
        stderr.contains("the crash that started it is version 99.0.0"),
        "{stderr}"
    );
    assert!(stderr.contains("replace both files together"), "{stderr}");
    assert_eq!(out.status.code(), Some(7), "{stdout}{stderr}");
    assert!(stdout.contains("args=mc case.toml"), "{stdout}");
    // The variables are not passed on: the portable build starts afresh.
    assert!(stdout.contains("from= "), "{stdout}");
}

#[test]
fn a_build_of_the_same_version_goes_on() {
    let (dir, crash) = folder(true);
    let out = Command::new(&crash)
        .arg("--version")
        .env("CRASH_HANDED_OVER_FROM", "crash")
        .env("CRASH_HANDED_OVER_VERSION", env!("CARGO_PKG_VERSION"))
        .env("CRASH_HANDED_OVER_EXE", dir.path().join("crash-x86-64-v3"))
        .output()
        .expect("runs");
    assert!(out.status.success());
    assert!(String::from_utf8_lossy(&out.stdout).contains(" build)"));
    assert!(out.stderr.is_empty(), "{}", String::from_utf8_lossy(&out.stderr));
}
