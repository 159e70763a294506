//! Which build runs (issue 10).
//!
//! A release ships the program twice, from the same source: `crash`,
//! built for any x86-64 processor, and `crash-x86-64-v3`, built with
//! `-C target-cpu=x86-64-v3` (AVX2 and FMA), whose Monte Carlo runs about
//! 8 % faster (docs/performance.md). Both give the same results bit for bit:
//! Rust never fuses a multiply and an add unless asked, and the
//! trigonometry is the program's own; CI compares the two builds' outputs.
//!
//! At start the portable build hands its command line over to the other
//! when the processor has both features and the file lies beside it
//! ([`hand_over`]). On Unix the other build replaces the process (`exec`:
//! the same process id, signals, streams and exit status); on Windows it
//! runs as a child whose exit status becomes this one's. The variable
//! `CRASH_BUILD=portable` keeps the portable build running.
//!
//! Choosing at start keeps the workspace free of `unsafe`: a
//! `target_feature` function chosen at run time inside one binary needs
//! it, and measured no faster (docs/performance.md, eighth session).

use std::ffi::OsString;
use std::path::{Path, PathBuf};

/// This build's name, as `crash --version` shows it.
#[cfg(all(target_arch = "x86_64", target_feature = "avx2", target_feature = "fma"))]
pub(crate) const NAME: &str = "x86-64-v3";
/// This build's name, as `crash --version` shows it.
#[cfg(not(all(target_arch = "x86_64", target_feature = "avx2", target_feature = "fma")))]
pub(crate) const NAME: &str = "portable";

/// `crash --version`: the version and the build.
#[cfg(all(target_arch = "x86_64", target_feature = "avx2", target_feature = "fma"))]
pub(crate) const VERSION: &str = concat!(env!("CARGO_PKG_VERSION"), " (x86-64-v3 build)");
/// `crash --version`: the version and the build.
#[cfg(not(all(target_arch = "x86_64", target_feature = "avx2", target_feature = "fma")))]
pub(crate) const VERSION: &str = concat!(env!("CARGO_PKG_VERSION"), " (portable build)");

/// The variable that chooses the build: `portable` keeps this one.
const CHOICE: &str = "CRASH_BUILD";
/// Set for the other build: the command's own name (argv\[0\]) as the
/// user typed it, so that usage lines name the command the user ran.
const HANDED_OVER: &str = "CRASH_HANDED_OVER_FROM";
/// Set for the other build: the version of the build that handed over.
const HANDED_OVER_VERSION: &str = "CRASH_HANDED_OVER_VERSION";
/// Set for the other build: the path of the build that handed over.
const HANDED_OVER_EXE: &str = "CRASH_HANDED_OVER_EXE";

/// The file name of the x86-64-v3 build beside `exe`.
fn sibling(exe: &Path) -> PathBuf {
    let name = if cfg!(windows) {
        "crash-x86-64-v3.exe"
    } else {
        "crash-x86-64-v3"
    };
    exe.with_file_name(name)
}

/// Whether this portable build should hand over: the processor has AVX2
/// and FMA, and the user did not ask for the portable build.
fn wanted(choice: Option<OsString>) -> bool {
    if NAME != "portable" || choice.is_some_and(|c| c == "portable") {
        return false;
    }
    #[cfg(target_arch = "x86_64")]
    {
        std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma")
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        false
    }
}

/// Run the x86-64-v3 build instead of this one when it applies (see the
/// module's text); a successful hand-over does not return (on Windows this
/// process exits with the child's status). It returns when this build goes
/// on: not wanted, not there, or it could not be started (a note on
/// standard error then says why; the results are the same).
///
/// A build that was handed over to never hands over again (a portable
/// binary copied under the other's name would otherwise start itself
/// forever), and it checks that it is the same version as the build that
/// handed over: a `crash-x86-64-v3` left from an older release must not
/// answer for a newer `crash`, so it hands back to the portable build
/// with a note.
pub(crate) fn hand_over() {
    if let Some(from_version) = std::env::var_os(HANDED_OVER_VERSION) {
        if from_version != env!("CARGO_PKG_VERSION") {
            hand_back(&from_version);
        }
        return;
    }
    if !wanted(std::env::var_os(CHOICE)) {
        return;
    }
    let Ok(exe) = std::env::current_exe() else { return };
    let other = sibling(&exe);
    if !other.is_file() {
        return;
    }
    let mut args = std::env::args_os();
    let argv0 = args.next().unwrap_or_else(|| OsString::from("crash"));
    let mut command = std::process::Command::new(&other);
    command
        .args(args)
        .env(HANDED_OVER, &argv0)
        .env(HANDED_OVER_VERSION, env!("CARGO_PKG_VERSION"))
        .env(HANDED_OVER_EXE, &exe);
    let error = run(command, &argv0);
    eprintln!(
        "note: could not start {} ({error}); the portable build runs instead, with the same results",
        other.display()
    );
}

/// Back to the build that handed over (`CRASH_BUILD=portable`), because
/// this one is another version; this build goes on only if that fails.
fn hand_back(from_version: &std::ffi::OsStr) {
    let this = std::env::current_exe()
        .map(|p| p.display().to_string())
        .unwrap_or_default();
    eprintln!(
        "note: {this} is version {}, but the crash that started it is version {}: the portable build runs; \
         replace both files together",
        env!("CARGO_PKG_VERSION"),
        from_version.to_string_lossy()
    );
    let Some(portable) = std::env::var_os(HANDED_OVER_EXE) else {
        return;
    };
    let mut args = std::env::args_os();
    args.next();
    let argv0 = std::env::var_os(HANDED_OVER).unwrap_or_else(|| OsString::from("crash"));
    let mut command = std::process::Command::new(portable);
    command
        .args(args)
        .env(CHOICE, "portable")
        .env_remove(HANDED_OVER)
        .env_remove(HANDED_OVER_VERSION)
        .env_remove(HANDED_OVER_EXE);
    let error = run(command, &argv0);
    eprintln!("note: could not start the portable build ({error}); this one goes on");
}

#[cfg(unix)]
fn run(mut command: std::process::Command, argv0: &OsString) -> std::io::Error {
    use std::os::unix::process::CommandExt;
    command.arg0(argv0).exec()
}

#[cfg(not(unix))]
fn run(mut command: std::process::Command, _argv0: &OsString) -> std::io::Error {
    match command.status() {
        // A status beyond 0..=255 (not one of this program's) as 1.
        Ok(status) => std::process::exit(status.code().unwrap_or(1)),
        Err(e) => e,
    }
}

/// The command line to parse: this process's, with argv\[0\] the user's
/// own when the portable build handed it over.
pub(crate) fn args() -> Vec<OsString> {
    let mut args: Vec<OsString> = std::env::args_os().collect();
    if let (Some(first), Some(from)) = (args.first_mut(), std::env::var_os(HANDED_OVER)) {
        *first = from;
    }
    args
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_other_build_lies_beside_this_one() {
        let exe = Path::new("/opt/crash/bin").join(if cfg!(windows) { "crash.exe" } else { "crash" });
        let name = if cfg!(windows) {
            "crash-x86-64-v3.exe"
        } else {
            "crash-x86-64-v3"
        };
        assert_eq!(sibling(&exe), Path::new("/opt/crash/bin").join(name));
    }

    #[test]
    fn the_user_can_keep_the_portable_build() {
        assert!(!wanted(Some(OsString::from("portable"))));
    }

    #[test]
    fn the_version_names_the_build() {
        assert!(VERSION.starts_with(env!("CARGO_PKG_VERSION")));
        assert!(VERSION.contains(NAME), "{VERSION} names {NAME}");
    }
}
