//! The rows' tasks finish in any order on any number of threads, chunks
//! overlapping: the output and the summary are the same bytes and counts
//! whatever the chunk size and the threads.

mod common;

use common::temp_dir;
use crash_batch::sample::damage_only_rows;
use crash_batch::{run_batch, BatchOptions, Progress, Summary};

/// Sample rows with a broken one every 37 (a weight that is not a number,
/// or a line cut short), so that errors, in input order, are in the summary.
fn rows(n: usize) -> String {
    let text = damage_only_rows(n, 8);
    let mut out = String::new();
    for (i, line) in text.lines().enumerate() {
        match i % 37 {
            5 => {
                let mut fields: Vec<&str> = line.split(',').collect();
                fields[1] = "heavy";
                out.push_str(&fields.join(","));
            }
            19 => out.push_str(&line.split(',').take(9).collect::<Vec<_>>().join(",")),
            _ => out.push_str(line),
        }
        out.push('\n');
    }
    out
}

/// What a summary says apart from its timing and file names.
fn counts(s: &Summary) -> String {
    let errors: Vec<String> = s.errors.iter().map(|e| e.to_string()).collect();
    format!(
        "{} {} {} {:?} {:?} {} {:?}",
        s.rows, s.computed, s.failed, s.failures, errors, s.errors_not_kept, s.warnings
    )
}

#[test]
fn the_output_is_the_same_whatever_the_chunks_and_threads() {
    let dir = temp_dir("chunks");
    let input = dir.join("in.csv");
    std::fs::write(&input, rows(3000)).unwrap();
    let run = |chunk_rows: usize, threads: usize| {
        let out = dir.join(format!("out-{chunk_rows}-{threads}.csv"));
        let options = BatchOptions {
            chunk_rows,
            threads: Some(threads),
            progress: Progress::Never,
            ..BatchOptions::default()
        };
        let summary = run_batch(&input, &out, &options).unwrap();
        (std::fs::read(&out).unwrap(), counts(&summary))
    };
    let (want, want_counts) = run(8192, 1);
    assert!(want_counts.starts_with("3000 "), "{want_counts}");
    assert!(want_counts.contains("heavy"), "{want_counts}");
    // One row a chunk (3 000 chunks, two in flight), a chunk shorter than a
    // task, chunks of several tasks with a short last one.
    for (chunk_rows, threads) in [(1, 2), (7, 3), (300, 2), (1000, 2), (1000, 4)] {
        let (got, got_counts) = run(chunk_rows, threads);
        assert!(
            got == want,
            "chunks of {chunk_rows} rows on {threads} threads: another output"
        );
        assert_eq!(
            got_counts, want_counts,
            "chunks of {chunk_rows} rows on {threads} threads"
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}

/// The thread that spawns a run's tasks waits for them: called from a
/// thread of rayon's pool (here its only one), the run takes a pool of its
/// own instead of waiting on itself.
#[test]
fn a_run_from_within_a_rayon_pool_does_not_wait_on_itself() {
    let dir = temp_dir("in-pool");
    let input = dir.join("in.csv");
    std::fs::write(&input, rows(600)).unwrap();
    let out = dir.join("out.csv");
    let (tx, rx) = std::sync::mpsc::channel();
    let run = {
        let (input, out) = (input.clone(), out.clone());
        std::thread::spawn(move || {
            let pool = rayon::ThreadPoolBuilder::new().num_threads(1).build().unwrap();
            let options = BatchOptions {
                chunk_rows: 100,
                progress: Progress::Never,
                ..BatchOptions::default()
            };
            let summary = pool.install(|| run_batch(&input, &out, &options)).unwrap();
            let _ = tx.send(summary.rows);
        })
    };
    let rows = rx
        .recv_timeout(std::time::Duration::from_secs(120))
        .expect("the run finishes");
    assert_eq!(rows, 600);
    run.join().unwrap();
    let _ = std::fs::remove_dir_all(&dir);
}
