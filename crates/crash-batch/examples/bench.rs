//! End-to-end throughput of `run_batch`: generate N rows, run the batch
//! (read, compute, write), print rows per second.
//!
//! ```sh
//! cargo run --release -p crash-batch --example bench -- 1000000             # damage-only rows (sample::damage_only_rows)
//! cargo run --release -p crash-batch --example bench -- 1000000 --a17       # row A-17 of examples/batch-damage-only.csv, N times
//! cargo run --release -p crash-batch --example bench -- 1000000 --full      # site data and damage (sample::full_rows)
//! cargo run --release -p crash-batch --example bench -- 1000000 --threads 1
//! cargo run --release -p crash-batch --example bench -- 1000000 --write-only FILE   # write the input, do not run
//! cargo run --release -p crash-batch --example bench -- --input IN.csv --output OUT.csv   # a given input; keep the output
//! ```

use std::time::Instant;

use crash_batch::{run_batch, BatchOptions, Progress};

/// User and system CPU time of this process so far (Linux: /proc/self/stat), s.
fn cpu_times() -> Option<(f64, f64)> {
    let stat = std::fs::read_to_string("/proc/self/stat").ok()?;
    // Fields after the command name (in parentheses): utime and stime are 14 and 15.
    let rest = &stat[stat.rfind(')')? + 2..];
    let f: Vec<&str> = rest.split_whitespace().collect();
    let user: f64 = f.get(11)?.parse().ok()?;
    let system: f64 = f.get(12)?.parse().ok()?;
    Some((user / 100.0, system / 100.0)) // USER_HZ, 100 on Linux
}

/// Row A-17 of examples/batch-damage-only.csv (6-point crush on both
/// vehicles, A and B given, a class), `n` times.
fn a17_rows(n: usize) -> String {
    let example = include_str!("../../../examples/batch-damage-only.csv");
    let mut lines = example.lines();
    let header = lines.next().unwrap_or_default();
    let a17 = lines.find(|l| l.starts_with("A-17,")).unwrap_or_default();
    let mut out = String::with_capacity((n + 1) * (a17.len() + 1));
    out.push_str(header);
    out.push('\n');
    for _ in 0..n {
        out.push_str(a17);
        out.push('\n');
    }
    out
}

fn main() {
    let mut args = std::env::args().skip(1);
    let mut rows = 1_000_000usize;
    let mut threads = None;
    let mut kind = "damage";
    let mut write_only = None;
    let mut given_input = None;
    let mut kept_output = None;
    while let Some(a) = args.next() {
        match a.as_str() {
            "--threads" => threads = args.next().and_then(|t| t.parse().ok()),
            "--a17" => kind = "a17",
            "--full" => kind = "full",
            "--write-only" => write_only = args.next(),
            "--input" => given_input = args.next(),
            "--output" => kept_output = args.next(),
            n => rows = n.replace('_', "").parse().expect("a row count"),
        }
    }
    let dir = std::env::temp_dir().join(format!("crash-batch-bench-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("a temporary directory");
    let input = given_input.map_or_else(|| dir.join("input.csv"), std::path::PathBuf::from);
    let output = kept_output.map_or_else(|| dir.join("output.csv"), std::path::PathBuf::from);
    let t = Instant::now();
    if !input.exists() {
        let text = match kind {
            "a17" => a17_rows(rows),
            "full" => crash_batch::sample::full_rows(rows, 42),
            _ => crash_batch::sample::damage_only_rows(rows, 42),
        };
        if let Some(path) = write_only {
            std::fs::write(&path, text).expect("the input is written");
            let _ = std::fs::remove_dir_all(&dir);
            return;
        }
        std::fs::write(&input, text).expect("the input is written");
        // On the disk before the clock starts: its writeback would
        // otherwise fall inside the measured run.
        std::fs::File::open(&input)
            .and_then(|f| f.sync_all())
            .expect("the input is synced");
    }
    let generated = t.elapsed();
    let options = BatchOptions {
        threads,
        progress: Progress::Never,
        ..BatchOptions::default()
    };
    let cpu_before = cpu_times();
    let summary = run_batch(&input, &output, &options).expect("the batch runs");
    let cpu = cpu_times().zip(cpu_before).map(|(a, b)| (a.0 - b.0, a.1 - b.1));
    let in_size = std::fs::metadata(&input).map(|m| m.len()).unwrap_or(0);
    let out_size = std::fs::metadata(&output).map(|m| m.len()).unwrap_or(0);
    println!(
        "{} rows ({:.0} MB in, {:.0} MB out), generated in {:.2} s",
        summary.rows,
        in_size as f64 / 1e6,
        out_size as f64 / 1e6,
        generated.as_secs_f64()
    );
    print!("{summary}");
    println!("throughput: {:.0} rows/s end to end", summary.rows_per_second());
    if let Some((user, system)) = cpu {
        // Wall time is shared with whatever else runs; CPU time is this run's own.
        let cores = std::thread::available_parallelism().map_or(1, |n| n.get()) as f64;
        let cpu = user + system;
        println!(
            "cpu: {user:.2} s user + {system:.2} s system, {:.2} µs a row; {:.0} rows/s if {cores} cores were free",
            cpu * 1e6 / summary.rows as f64,
            summary.rows as f64 * cores / cpu
        );
    }
    let _ = std::fs::remove_dir_all(&dir);
}
