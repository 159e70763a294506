//! The cost of one `crash batch` row and of its parts, so that a
//! regression shows (docs/batch.md, "Speed"): a NASS-style damage-only row
//! (row A-17 of examples/batch-damage-only.csv: 6-point crush on both
//! vehicles, stiffness given), a full row with site data
//! (`sample::full_rows`), their result columns written alone, and the
//! result numbers' text.
//!
//! ```sh
//! cargo bench -p crash-batch --bench batch
//! ```

use crash_batch::bench::{numbers, Rows};

fn main() {
    divan::main();
}

/// Row A-17 of the example batch, with the header.
fn a17() -> Rows {
    let example = include_str!("../../../examples/batch-damage-only.csv");
    let mut lines = example.lines();
    let header = lines.next().expect("a header");
    let row = lines.find(|l| l.starts_with("A-17,")).expect("row A-17");
    Rows::new(&format!("{header}\n{row}\n"))
}

fn full() -> Rows {
    Rows::new(&crash_batch::sample::full_rows(64, 42))
}

/// Read, check, reconstruct and write one damage-only row.
#[divan::bench]
fn damage_only_row(bencher: divan::Bencher) {
    let mut rows = a17();
    bencher.bench_local(|| rows.row(divan::black_box(0)));
}

/// The same for full rows (site data and damage), 64 rows in turn.
#[divan::bench]
fn full_row(bencher: divan::Bencher) {
    let mut rows = full();
    let n = rows.len();
    let mut i = 0;
    bencher.bench_local(|| {
        i = (i + 1) % n;
        rows.row(divan::black_box(i))
    });
}

/// The result columns of the damage-only row alone (151 of them, 68 the
/// recorder's, blank).
#[divan::bench]
fn encode_damage_only(bencher: divan::Bencher) {
    let mut rows = a17();
    rows.row(0);
    bencher.bench_local(|| rows.encode());
}

/// The result columns of a full row alone.
#[divan::bench]
fn encode_full(bencher: divan::Bencher) {
    let mut rows = full();
    rows.row(0);
    bencher.bench_local(|| rows.encode());
}

/// 1000 result numbers to text (6 significant digits), of the scales the
/// columns hold.
#[divan::bench]
fn numbers_1000(bencher: divan::Bencher) {
    let mut rng = crash_batch::sample::Rng::new(1);
    let xs: Vec<f64> = (0..1000)
        .map(|_| rng.range(-1.0, 1.0) * 10f64.powf(rng.range(-3.0, 6.0)))
        .collect();
    let mut out = Vec::with_capacity(1 << 16);
    bencher.bench_local(|| numbers(divan::black_box(&xs), &mut out));
}
