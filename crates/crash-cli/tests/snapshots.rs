//! The readable outputs pinned as snapshots: a change to the report's
//! layout or to any number in it shows up as a reviewed diff
//! (`cargo insta review`, or delete the .snap and re-run to accept).

mod common;

use common::{crash, succeeds};

fn stdout(args: &[&str]) -> String {
    String::from_utf8(succeeds(crash().args(args)).stdout).unwrap()
}

#[test]
fn demo_report() {
    insta::assert_snapshot!(stdout(&["demo", "--color", "never"]));
}

#[test]
fn compare_report_oblique() {
    let path = concat!(env!("CARGO_MANIFEST_DIR"), "/../../examples/oblique-front-to-side.toml");
    insta::assert_snapshot!(stdout(&["compare", path, "--color", "never"]));
}

#[test]
fn edr_intersection_report() {
    // Issue 12: the recorder's triples in the readable report. Run from the
    // workspace with a relative path: the report quotes the path (`crash
    // refine PATH`), which must not be the checkout's.
    let out = succeeds(
        crash()
            .current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/../.."))
            .args(["run", "examples/edr-intersection.toml", "--color", "never"]),
    );
    insta::assert_snapshot!(String::from_utf8(out.stdout).unwrap());
}
