//! The batch run: read in chunks, compute each chunk in parallel, write in
//! order, into a temporary file renamed over the output only when complete.

use std::collections::VecDeque;
use std::fmt;
use std::fs::{self, File, OpenOptions};
use std::io::{self, IsTerminal, Read, Write};
use std::path::{Path, PathBuf};
use std::sync::mpsc::{channel, sync_channel, Receiver, SyncSender};
use std::sync::{Arc, Mutex, PoisonError};
use std::time::{Duration, Instant};

use crash_core::case::Mode;
use crash_core::reconstruct::{reconstruct_codes_into, Reconstruction};
use crash_core::units::UnitSystem;

use crate::columns::{self, Schema};
use crate::error::{shorten, Error, ErrorKind, RowError};
use crate::input::{self, json_text, Chunk, Ordered, Rows, Source};
use crate::output::{self, encode_results, CsvSink, ResultColumn, Sink};
use crate::row::{self, Context, Field, NhtsaCache, Spare};

/// Rows computed by one task of the thread pool.
const TASK_ROWS: usize = 256;
/// Significant digits of the CSV result numbers by default.
pub const DEFAULT_DIGITS: u8 = 6;
/// Row errors kept in the summary (all are counted and all are in the output).
pub const KEPT_ERRORS: usize = 1000;

/// The syntax of the input.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum InputFormat {
    /// Comma-, semicolon- or tab-separated, with a header line.
    Csv,
    /// One JSON object a line, with the same keys as the CSV columns.
    JsonLines,
}

impl InputFormat {
    /// `.jsonl`, `.ndjson` and `.json` are JSON Lines; anything else CSV.
    pub fn from_path(path: &Path) -> InputFormat {
        match path.extension().and_then(|e| e.to_str()).map(str::to_ascii_lowercase) {
            Some(e) if matches!(e.as_str(), "jsonl" | "ndjson" | "json") => InputFormat::JsonLines,
            _ => InputFormat::Csv,
        }
    }
}

/// The format of the output.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum OutputFormat {
    Csv,
    /// Needs the `parquet` feature of crash-batch.
    Parquet,
}

impl OutputFormat {
    /// `.parquet` is Parquet; anything else CSV.
    pub fn from_path(path: &Path) -> OutputFormat {
        match path.extension().and_then(|e| e.to_str()) {
            Some(e) if e.eq_ignore_ascii_case("parquet") => OutputFormat::Parquet,
            _ => OutputFormat::Csv,
        }
    }
}

/// Whether to draw a progress bar on standard error.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum Progress {
    /// When standard error is a terminal.
    #[default]
    Auto,
    Never,
}

/// Options of [`run_batch`]; [`BatchOptions::default`] is what `crash batch`
/// does without flags.
#[derive(Clone, Debug)]
pub struct BatchOptions {
    /// `None`: from the input's extension ([`InputFormat::from_path`]); CSV for `-`.
    pub input_format: Option<InputFormat>,
    /// `None`: from the output's extension ([`OutputFormat::from_path`]).
    pub output_format: Option<OutputFormat>,
    /// Unit system of the result columns. `None`: metric when every input
    /// column with a unit is metric, else US.
    pub units: Option<UnitSystem>,
    /// Mode of the rows whose `mode` column is blank (or that have none).
    pub mode: Mode,
    /// CSV delimiter. `None`: detected from the header line (`,` `;` tab).
    pub delimiter: Option<u8>,
    /// Rows read, computed and written at a time (memory is a few times
    /// this many rows, whatever the file's size: two chunks computed at a
    /// time, one read ahead).
    pub chunk_rows: usize,
    /// Threads computing. `None`: all cores.
    pub threads: Option<usize>,
    /// Significant digits of the result numbers in CSV (1–15). `None`:
    /// every digit, the shortest text that reads back to the same double
    /// (as the JSON result). Parquet always holds the doubles.
    pub digits: Option<u8>,
    pub progress: Progress,
    /// Test hook: fail after writing this many chunks.
    #[doc(hidden)]
    pub fail_after_chunks: Option<usize>,
}

impl Default for BatchOptions {
    fn default() -> Self {
        BatchOptions {
            input_format: None,
            output_format: None,
            units: None,
            mode: Mode::Revised,
            delimiter: None,
            chunk_rows: 8192,
            threads: None,
            digits: Some(DEFAULT_DIGITS),
            progress: Progress::Auto,
            fail_after_chunks: None,
        }
    }
}

/// What a batch did.
#[derive(Clone, Debug)]
pub struct Summary {
    pub input: String,
    pub output: String,
    /// Data rows read (header and blank lines not counted).
    pub rows: u64,
    /// Rows reconstructed (their warnings do not count against them).
    pub computed: u64,
    /// Rows that broke a rule: their `error` column says which.
    pub failed: u64,
    /// Failed rows by the kind of their first error, most frequent first.
    pub failures: Vec<(ErrorKind, u64)>,
    /// The first [`KEPT_ERRORS`] row errors, in input order.
    pub errors: Vec<RowError>,
    /// Row errors beyond those kept.
    pub errors_not_kept: u64,
    /// Computed rows with each warning code, most frequent first.
    pub warnings: Vec<(String, u64)>,
    /// Unit system of the result columns.
    pub units: UnitSystem,
    pub threads: usize,
    pub elapsed: Duration,
}

impl Summary {
    /// Rows per second, end to end.
    pub fn rows_per_second(&self) -> f64 {
        self.rows as f64 / self.elapsed.as_secs_f64().max(1e-9)
    }

    /// The summary as JSON.
    pub fn to_json(&self) -> serde_json::Value {
        serde_json::json!({
            "input": self.input,
            "output": self.output,
            "rows": self.rows,
            "computed": self.computed,
            "failed": self.failed,
            "failures": self.failures.iter().map(|(k, n)| serde_json::json!({"kind": k.key(), "rows": n})).collect::<Vec<_>>(),
            "errors": self.errors.iter().map(|e| serde_json::json!({
                "line": e.line, "column": e.column, "value": e.value, "rule": e.rule, "kind": e.kind.key(),
            })).collect::<Vec<_>>(),
            "errors_not_kept": self.errors_not_kept,
            "warnings": self.warnings.iter().map(|(c, n)| serde_json::json!({"code": c, "rows": n})).collect::<Vec<_>>(),
            "units": self.units.name(),
            "threads": self.threads,
            "seconds": self.elapsed.as_secs_f64(),
            "rows_per_second": self.rows_per_second(),
        })
    }
}

impl fmt::Display for Summary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "crash batch: {} → {}", self.input, self.output)?;
        writeln!(
            f,
            "  {} rows read, {} computed, {} failed, in {:.2} s ({:.0} rows/s, {} threads); results in {} units",
            self.rows,
            self.computed,
            self.failed,
            self.elapsed.as_secs_f64(),
            self.rows_per_second(),
            self.threads,
            self.units.name()
        )?;
        if !self.failures.is_empty() {
            writeln!(f, "  failed rows by reason:")?;
            for (kind, n) in &self.failures {
                writeln!(f, "    {n:>10}  {}", kind.describe())?;
            }
            let shown = self.errors.len().min(20);
            writeln!(f, "  first errors (all are in the output's error column):")?;
            for e in &self.errors[..shown] {
                writeln!(f, "    {e}")?;
            }
            let more = self.errors.len() as u64 - shown as u64 + self.errors_not_kept;
            if more > 0 {
                writeln!(f, "    … and {more} more")?;
            }
        }
        if !self.warnings.is_empty() {
            writeln!(f, "  rows with warnings, by code:")?;
            for (code, n) in self.warnings.iter().take(20) {
                writeln!(f, "    {n:>10}  {code}")?;
            }
        }
        Ok(())
    }
}

/// Counts of one task, merged in input order.
#[derive(Default)]
pub(crate) struct Stats {
    rows: u64,
    computed: u64,
    failed: u64,
    failures: [u64; ErrorKind::ALL.len()],
    errors: Vec<RowError>,
    errors_not_kept: u64,
    /// Rows per warning code: few codes, so a list (the same code is the
    /// same static string, compared by address first).
    warnings: Vec<(&'static str, u64)>,
}

fn count(list: &mut Vec<(&'static str, u64)>, code: &'static str, n: u64) {
    match list.iter_mut().find(|(c, _)| std::ptr::eq(*c, code) || *c == code) {
        Some((_, k)) => *k += n,
        None => list.push((code, n)),
    }
}

impl Stats {
    pub(crate) fn merge(&mut self, other: Stats) {
        self.rows += other.rows;
        self.computed += other.computed;
        self.failed += other.failed;
        for (a, b) in self.failures.iter_mut().zip(other.failures) {
            *a += b;
        }
        self.errors_not_kept += other.errors_not_kept;
        for e in other.errors {
            if self.errors.len() < KEPT_ERRORS {
                self.errors.push(e);
            } else {
                self.errors_not_kept += 1;
            }
        }
        for (code, n) in other.warnings {
            count(&mut self.warnings, code, n);
        }
    }

    /// The summary of a run that these counts are the whole of.
    pub(crate) fn summary(
        self,
        input: String,
        output: String,
        units: UnitSystem,
        threads: usize,
        started: Instant,
    ) -> Summary {
        let mut failures: Vec<(ErrorKind, u64)> = ErrorKind::ALL
            .iter()
            .zip(self.failures)
            .filter(|(_, n)| *n > 0)
            .map(|(k, n)| (*k, n))
            .collect();
        failures.sort_by_key(|(k, n)| (std::cmp::Reverse(*n), *k));
        let mut warnings: Vec<(String, u64)> = self.warnings.into_iter().map(|(c, n)| (c.to_string(), n)).collect();
        warnings.sort_by(|a, b| b.1.cmp(&a.1).then_with(|| a.0.cmp(&b.0)));
        Summary {
            input,
            output,
            rows: self.rows,
            computed: self.computed,
            failed: self.failed,
            failures,
            errors: self.errors,
            errors_not_kept: self.errors_not_kept,
            warnings,
            units,
            threads,
            elapsed: started.elapsed(),
        }
    }

    pub(crate) fn row(&mut self, errors: &[RowError], rec: Option<&Reconstruction>) {
        self.rows += 1;
        match errors.first() {
            None => {
                self.computed += 1;
                if let Some(r) = rec {
                    let damage_only = crate::output::damage_only(r);
                    for (i, w) in r.warnings.iter().enumerate() {
                        // Each code once per row; no_site_data is expected on a damage-only row.
                        let expected = damage_only && w.code == crash_core::warning::Code::NoSiteData;
                        if !expected && !r.warnings[..i].iter().any(|x| x.code == w.code) {
                            count(&mut self.warnings, w.code.as_str(), 1);
                        }
                    }
                }
            }
            Some(first) => {
                self.failed += 1;
                let k = ErrorKind::ALL.iter().position(|k| *k == first.kind).unwrap_or(0);
                self.failures[k] += 1;
                for e in errors {
                    if self.errors.len() < KEPT_ERRORS {
                        self.errors.push(e.clone());
                    } else {
                        self.errors_not_kept += 1;
                    }
                }
            }
        }
    }
}

/// Per-thread storage, reused row after row.
pub(crate) struct Scratch {
    pub(crate) case: crash_core::case::Case,
    pub(crate) rec: Reconstruction,
    spare: Spare,
    pub(crate) errors: Vec<RowError>,
    pub(crate) text: String,
    json_fields: Vec<String>,
}

impl Scratch {
    pub(crate) fn new(units: UnitSystem, columns: usize) -> Scratch {
        Scratch {
            case: row::blank_case(units),
            rec: Reconstruction::blank(Mode::Revised),
            spare: Spare::default(),
            errors: Vec::new(),
            text: String::new(),
            json_fields: vec![String::new(); columns],
        }
    }
}

/// Everything a row needs.
pub(crate) struct Engine<'s> {
    pub(crate) ctx: Context<'s>,
    pub(crate) results: &'s [ResultColumn],
    pub(crate) delimiter: Option<u8>,
}

impl<'s> Engine<'s> {
    /// The engine of one run: its schema, mode and NHTSA cache, the result
    /// columns it writes, the input's field delimiter (None: not text).
    pub(crate) fn new(
        schema: &'s Schema,
        mode: Mode,
        nhtsa: &'s NhtsaCache,
        results: &'s [ResultColumn],
        delimiter: Option<u8>,
    ) -> Self {
        Engine {
            ctx: Context { schema, mode, nhtsa },
            results,
            delimiter,
        }
    }

    /// The one row computation of every input (a file's rows, a table in
    /// memory): the fields read and checked, the case built, reconstructed
    /// into `s.rec`. `false` when the row breaks a rule (its errors are in
    /// `s.errors`, which may hold errors found before, such as a field count).
    pub(crate) fn compute<'a>(&self, line: u64, field_of: impl Fn(usize) -> Field<'a> + Copy, s: &mut Scratch) -> bool {
        if !s.errors.is_empty() {
            return false;
        }
        let mut values = row::Values::blank();
        row::read_values(self.ctx.schema, field_of, line, &mut s.errors, &mut values);
        let shown = |col: usize| field_of(col).shown();
        let ok = row::build(
            &self.ctx,
            &values,
            line,
            &mut s.errors,
            &mut s.case,
            &mut s.spare,
            &shown,
        ) && s.errors.is_empty();
        if ok {
            // The output has the warnings' codes, never their text.
            reconstruct_codes_into(&s.case, &mut s.rec);
        }
        ok
    }

    /// Compute one row of a file given its fields and write it to `sink`.
    /// `whole`: the input fields as one piece of CSV, when they can be
    /// written back as they came.
    fn row<'a, S: Sink>(
        &self,
        line: u64,
        whole: Option<&[u8]>,
        field_of: impl Fn(usize) -> &'a [u8] + Copy,
        s: &mut Scratch,
        sink: &mut S,
        stats: &mut Stats,
    ) {
        let ok = self.compute(line, move |i| Field::Bytes(field_of(i)), s);
        match whole {
            Some(bytes) => sink.inputs(bytes),
            None => {
                for i in 0..self.ctx.schema.names.len() {
                    sink.input(field_of(i), false);
                }
            }
        }
        let rec = ok.then_some(&s.rec);
        encode_results(sink, self.results, line, &s.case, rec, &s.errors, &mut s.text);
        stats.row(&s.errors, rec);
    }

    pub(crate) fn csv_row<'a, S: Sink>(
        &self,
        data: &'a [u8],
        record: &crate::csvread::Record,
        fields: &mut Vec<&'a [u8]>,
        s: &mut Scratch,
        sink: &mut S,
        stats: &mut Stats,
    ) {
        use crate::csvread::{split_ends, split_plain, unquote, Kind};
        let line = record.line;
        let bytes = &data[record.start..record.end];
        let n = self.ctx.schema.names.len();
        let delimiter = self.delimiter.unwrap_or(b',');
        s.errors.clear();
        let mut unquoted = Vec::new();
        let mut ends = Vec::new();
        let mut own: Vec<&[u8]> = Vec::new();
        let fields: &[&[u8]] = match record.kind {
            Kind::Plain => {
                split_plain(bytes, delimiter, fields);
                fields
            }
            Kind::Quoted | Kind::Unterminated => {
                unquote(bytes, delimiter, &mut unquoted, &mut ends);
                own.extend(split_ends(&unquoted, &ends));
                &own
            }
        };
        if record.kind == Kind::Unterminated {
            s.errors.push(RowError {
                line,
                column: String::new(),
                value: shorten(&String::from_utf8_lossy(bytes)),
                rule: "a quote is not closed by the end of the file (or within 1 MiB): this line is taken alone".into(),
                kind: ErrorKind::FieldCount,
            });
        } else if fields.len() != n {
            let mut rule = format!(
                "{} field{} where the header has {n}",
                fields.len(),
                if fields.len() == 1 { "" } else { "s" }
            );
            if fields.len() == 1 {
                for other in [b',', b';', b'\t'] {
                    if other != delimiter && bytes.contains(&other) {
                        let shown = if other == b'\t' {
                            "tab".to_string()
                        } else {
                            format!("'{}'", other as char)
                        };
                        rule.push_str(&format!(": this line seems to use {shown} as its delimiter"));
                        break;
                    }
                }
            } else if fields.len() < n {
                rule.push_str(" (a truncated line, or a missing delimiter?)");
            } else {
                rule.push_str(" (a delimiter inside an unquoted value? the extra fields are not in the output)");
            }
            s.errors.push(RowError {
                line,
                column: String::new(),
                value: String::new(),
                rule,
                kind: ErrorKind::FieldCount,
            });
        }
        // A plain comma-separated UTF-8 record of the header's width is
        // written back as it came, in one piece.
        let whole = record.kind == Kind::Plain
            && delimiter == b','
            && fields.len() == n
            && memchr::memchr(b'\r', bytes).is_none()
            && (bytes.is_ascii() || std::str::from_utf8(bytes).is_ok());
        self.row(
            line,
            whole.then_some(bytes),
            |i| fields.get(i).copied().unwrap_or(b""),
            s,
            sink,
            stats,
        );
    }

    fn json_row<S: Sink>(&self, line: u64, text: &[u8], s: &mut Scratch, sink: &mut S, stats: &mut Stats) {
        let schema = self.ctx.schema;
        s.errors.clear();
        for f in s.json_fields.iter_mut() {
            f.clear();
        }
        match serde_json::from_slice::<Ordered>(text) {
            Err(e) => s.errors.push(RowError {
                line,
                column: String::new(),
                value: String::from_utf8_lossy(text).into_owned(),
                rule: format!("not a JSON object: {e}"),
                kind: ErrorKind::Json,
            }),
            Ok(object) => {
                for (key, value) in &object.0 {
                    let index = schema
                        .by_name
                        .get(key.trim())
                        .or_else(|| schema.by_name.get(&key.trim().to_ascii_lowercase()));
                    match index {
                        Some(&i) => json_text(value, &mut s.json_fields[i]),
                        None => s.errors.push(RowError {
                            line,
                            column: key.clone(),
                            value: shorten(&value.to_string()),
                            rule: "a key that the first object does not have (its keys are the columns)".into(),
                            kind: ErrorKind::FieldCount,
                        }),
                    }
                }
            }
        }
        let fields = std::mem::take(&mut s.json_fields);
        self.row(
            line,
            None,
            |i| fields.get(i).map_or(&b""[..], |f| f.as_bytes()),
            s,
            sink,
            stats,
        );
        s.json_fields = fields;
    }

    /// Task `t` of a chunk (its rows `t * TASK_ROWS ..`): one sink and its
    /// counts. The per-thread storage is taken from `scratches` and put back.
    fn task<S: Sink>(
        &self,
        chunk: &Chunk,
        t: usize,
        new_sink: &(dyn Fn() -> S + Sync),
        scratches: &[Mutex<Option<Scratch>>],
    ) -> (S, Stats) {
        let columns = self.ctx.schema.names.len();
        // This thread's own (warm in its caches), or a new one.
        let slot = rayon::current_thread_index().and_then(|i| scratches.get(i));
        let reused = slot.and_then(|m| m.lock().ok()?.take());
        let mut s = reused.unwrap_or_else(|| Scratch::new(self.ctx.schema.system, columns));
        let mut sink = new_sink();
        let mut stats = Stats::default();
        let range = t * TASK_ROWS..((t + 1) * TASK_ROWS).min(chunk.len);
        match &chunk.rows {
            Rows::Csv(records) => {
                let mut fields = Vec::with_capacity(columns + 1);
                for r in &records.records[range] {
                    self.csv_row(&records.data, r, &mut fields, &mut s, &mut sink, &mut stats);
                }
            }
            Rows::Json(lines) => {
                for (line, text) in &lines[range] {
                    self.json_row(*line, text, &mut s, &mut sink, &mut stats);
                }
            }
        }
        if let Some(mut held) = slot.and_then(|m| m.lock().ok()) {
            *held = Some(s);
        }
        (sink, stats)
    }
}

/// Where the encoded chunks go.
pub(crate) trait Writer<S>: Send {
    fn write(&mut self, parts: Vec<S>) -> io::Result<()>;
    /// Flush everything (and sync a file).
    fn finish(self: Box<Self>) -> io::Result<()>;
}

/// CSV to a file or standard output.
struct CsvWriter<'p> {
    out: Box<dyn Write + Send>,
    file: Option<File>,
    /// Written buffers go back here, to be filled again.
    pool: &'p Mutex<Vec<Vec<u8>>>,
    /// The output's data flushed to the disk while the run goes on.
    flusher: Flusher,
}

/// Flushes a file's written data to the disk in the background, every
/// [`Flusher::EVERY`] bytes, so that the durable end of a run (`sync_all`
/// before the output is renamed into place) has little left to wait for:
/// done once at the end, it kept both cores idle for about a tenth of a
/// million-row run.
#[derive(Default)]
struct Flusher {
    /// Bytes written since the last flush was started.
    pending: u64,
    /// The flush in flight.
    running: Option<std::thread::JoinHandle<io::Result<()>>>,
}

impl Flusher {
    /// Start a flush after this many bytes, when none is running: 8 MiB,
    /// so that little is left for the end (with 32 MiB the final `sync_all`
    /// took 39–55 ms of a 2 s run on a million rows, with 8 MiB 14–27 ms).
    const EVERY: u64 = 8 << 20;

    /// `written` more bytes of `file`: start a flush of what is written so
    /// far when enough is pending and none is running. An error of an
    /// earlier flush is returned here.
    fn written(&mut self, file: &File, written: usize) -> io::Result<()> {
        self.pending += written as u64;
        if self.pending < Self::EVERY || self.running.as_ref().is_some_and(|h| !h.is_finished()) {
            return Ok(());
        }
        self.wait()?;
        let file = file.try_clone()?;
        self.running = Some(std::thread::spawn(move || file.sync_data()));
        self.pending = 0;
        Ok(())
    }

    /// Wait for the flush in flight, with its error.
    fn wait(&mut self) -> io::Result<()> {
        match self.running.take() {
            Some(h) => h
                .join()
                .unwrap_or_else(|_| Err(io::Error::other("the flush thread panicked"))),
            None => Ok(()),
        }
    }
}

impl Writer<CsvSink> for CsvWriter<'_> {
    fn write(&mut self, parts: Vec<CsvSink>) -> io::Result<()> {
        for p in parts {
            self.out.write_all(&p.bytes)?;
            if let Some(f) = &self.file {
                self.flusher.written(f, p.bytes.len())?;
            }
            let mut bytes = p.bytes;
            bytes.clear();
            if let Ok(mut pool) = self.pool.lock() {
                pool.push(bytes);
            }
        }
        Ok(())
    }
    fn finish(mut self: Box<Self>) -> io::Result<()> {
        self.out.flush()?;
        // The rest synced while the flush in flight goes on (both wait for
        // the same writeback: the longer of the two, not their sum).
        let synced = self.file.as_ref().map_or(Ok(()), File::sync_all);
        self.flusher.wait()?;
        synced
    }
}

/// The temporary output beside the real one; removed unless committed.
struct TempOutput {
    temp: PathBuf,
    target: PathBuf,
    committed: bool,
}

impl TempOutput {
    fn create(target: &Path) -> io::Result<(TempOutput, File)> {
        let dir = match target.parent() {
            Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let name = target
            .file_name()
            .map_or("output".into(), |n| n.to_string_lossy().into_owned());
        let stamp = std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_nanos());
        let temp = dir.join(format!(".{name}.{}-{stamp}.crash-batch.tmp", std::process::id()));
        let file = OpenOptions::new().write(true).create_new(true).open(&temp)?;
        Ok((
            TempOutput {
                temp,
                target: target.to_path_buf(),
                committed: false,
            },
            file,
        ))
    }

    fn commit(mut self) -> io::Result<()> {
        fs::rename(&self.temp, &self.target)?;
        self.committed = true;
        Ok(())
    }
}

impl Drop for TempOutput {
    fn drop(&mut self) {
        if !self.committed {
            let _ = fs::remove_file(&self.temp);
        }
    }
}

/// The output opened for writing when it exists and is neither a regular
/// file nor a directory (a device such as `/dev/null`, a FIFO): it cannot
/// be replaced by a renamed file, and it has nothing to make durable.
/// `None` for anything else (the temporary file and the rename then).
fn special_output(path: &Path) -> io::Result<Option<File>> {
    match fs::metadata(path) {
        Ok(m) if !m.is_file() && !m.is_dir() => OpenOptions::new().write(true).open(path).map(Some),
        _ => Ok(None),
    }
}

fn open_input(path: &Path) -> Result<(Box<dyn Read + Send>, Option<u64>), Error> {
    if path.as_os_str() == "-" {
        return Ok((Box::new(io::stdin()), None));
    }
    let read_error = |source| Error::Read {
        path: path.display().to_string(),
        source,
    };
    let file = File::open(path).map_err(read_error)?;
    let len = file.metadata().ok().map(|m| m.len());
    Ok((Box::new(file), len))
}

fn same_file(a: &Path, b: &Path) -> bool {
    match (fs::canonicalize(a), fs::canonicalize(b)) {
        (Ok(x), Ok(y)) => x == y,
        _ => false,
    }
}

/// Reconstruct every row of `input` (CSV or JSON Lines; `-` is standard
/// input, CSV) into `output` (CSV, or Parquet with the `parquet` feature;
/// `-` is standard output, CSV): the input's columns, then the results,
/// `warnings` and `error`. A row that breaks a rule keeps its place, with
/// its errors; every other row is computed.
///
/// The output is written to a temporary file beside it and renamed over it
/// only when complete: an interrupted or failed run leaves the previous
/// output as it was. The input is only read.
///
/// Errors: the input cannot be read or its header used (nothing is
/// computed), or the output cannot be written.
/// The run's formats, from the options or the file names, after checking
/// the options: (input format, output format, output to standard output).
fn formats(input: &Path, output: &Path, options: &BatchOptions) -> Result<(InputFormat, OutputFormat, bool), Error> {
    if options.chunk_rows == 0 {
        return Err(Error::Options("the chunk size must be at least 1 row".into()));
    }
    if matches!(options.digits, Some(d) if !(1..=15).contains(&d)) {
        return Err(Error::Options("significant digits must be 1 to 15".into()));
    }
    if options.threads == Some(0) {
        return Err(Error::Options("the number of threads must be at least 1".into()));
    }
    let to_stdout = output.as_os_str() == "-";
    let out_format = options.output_format.unwrap_or(if to_stdout {
        OutputFormat::Csv
    } else {
        OutputFormat::from_path(output)
    });
    if out_format == OutputFormat::Parquet {
        if !cfg!(feature = "parquet") {
            return Err(Error::NoParquet);
        }
        if to_stdout {
            return Err(Error::Options(
                "Parquet output needs a file, not standard output".into(),
            ));
        }
    }
    let in_format = options.input_format.unwrap_or(if input.as_os_str() == "-" {
        InputFormat::Csv
    } else {
        InputFormat::from_path(input)
    });
    if !to_stdout && input.as_os_str() != "-" && same_file(input, output) {
        return Err(Error::SameFile {
            path: output.display().to_string(),
        });
    }
    Ok((in_format, out_format, to_stdout))
}

/// The input opened, its header read: the row source and the header, and
/// the input's size for the progress bar.
fn open_rows(
    input: &Path,
    input_name: &str,
    in_format: InputFormat,
    options: &BatchOptions,
) -> Result<(input::Source, input::Header, Option<u64>), Error> {
    let (reader, total_bytes) = open_input(input)?;
    let read_error = |source| Error::Read {
        path: input_name.to_string(),
        source,
    };
    let opened = match in_format {
        InputFormat::Csv => input::open_csv(reader, options.delimiter)
            .map_err(read_error)?
            .ok_or_else(|| Error::Empty {
                path: input_name.to_string(),
            })?,
        InputFormat::JsonLines => match input::open_json(reader).map_err(read_error)? {
            Ok(found) => found,
            Err(why) if why.is_empty() => {
                return Err(Error::Empty {
                    path: input_name.to_string(),
                })
            }
            Err(why) => {
                return Err(Error::Header {
                    path: input_name.to_string(),
                    problems: vec![why],
                })
            }
        },
    };
    let (source, header) = opened;
    Ok((source, header, total_bytes))
}

pub fn run_batch(input: impl AsRef<Path>, output: impl AsRef<Path>, options: &BatchOptions) -> Result<Summary, Error> {
    let (input, output) = (input.as_ref(), output.as_ref());
    let started = Instant::now();
    let (in_format, out_format, to_stdout) = formats(input, output, options)?;
    let input_name = if input.as_os_str() == "-" {
        "standard input".to_string()
    } else {
        input.display().to_string()
    };
    let (source, header, total_bytes) = open_rows(input, &input_name, in_format, options)?;
    let read_error = |source| Error::Read {
        path: input_name.clone(),
        source,
    };
    let schema =
        columns::schema(header.names, options.units, output::is_result_name).map_err(|problems| Error::Header {
            path: format!("{input_name}, line {}", header.line),
            problems,
        })?;
    let results = output::result_columns(schema.system);
    let nhtsa = NhtsaCache::default();
    let engine = Engine::new(&schema, options.mode, &nhtsa, &results, header.delimiter);
    let output_name = if to_stdout {
        "standard output".to_string()
    } else {
        output.display().to_string()
    };
    let write_error = |source| Error::Write {
        path: output_name.clone(),
        source,
    };
    let names: Vec<&str> = schema
        .names
        .iter()
        .map(String::as_str)
        .chain(results.iter().map(|c| c.name.as_str()))
        .collect();

    // This thread spawns the rows' tasks and waits for them, so it must not
    // be one of their pool's threads: called from within a rayon pool, the
    // batch has a pool of its own.
    let threads = options
        .threads
        .or_else(|| rayon::current_thread_index().map(|_| rayon::current_num_threads()));
    let (pool, threads) = thread_pool(threads)?;
    let progress = progress_bar(options.progress, total_bytes);

    // A device or a pipe (`-o /dev/null`, a FIFO) is written as it is: a
    // file renamed over it would replace the device itself.
    let special = if to_stdout {
        None
    } else {
        special_output(output).map_err(write_error)?
    };
    let (temp, file) = if to_stdout || special.is_some() {
        (None, None)
    } else {
        let (t, f) = TempOutput::create(output).map_err(write_error)?;
        (Some(t), Some(f))
    };
    let stats = match out_format {
        OutputFormat::Csv => {
            let out: Box<dyn Write + Send> = match (&file, special) {
                (Some(f), _) => Box::new(f.try_clone().map_err(write_error)?),
                (None, Some(device)) => Box::new(device),
                (None, None) => Box::new(io::stdout()),
            };
            let mut out = out;
            out.write_all(&CsvSink::header(&names)).map_err(write_error)?;
            let buffers = Mutex::new(Vec::new());
            let writer: Box<dyn Writer<CsvSink> + '_> = Box::new(CsvWriter {
                out,
                file,
                pool: &buffers,
                flusher: Flusher::default(),
            });
            let bytes_per_row = 8 * names.len();
            let digits = options.digits;
            let new_sink = || {
                let reused = buffers.lock().ok().and_then(|mut p| p.pop());
                match reused {
                    Some(bytes) => CsvSink::with_buffer(bytes, digits),
                    None => CsvSink::new(TASK_ROWS * bytes_per_row, digits),
                }
            };
            pipeline(&engine, source, writer, &new_sink, options, pool.as_ref(), &progress)
        }
        OutputFormat::Parquet => parquet_pipeline(&engine, source, file, &names, options, pool.as_ref(), &progress),
    };
    progress.finish_and_clear();
    let stats = match stats {
        Ok(s) => s,
        Err(Failure::Read(e)) => return Err(read_error(e)),
        Err(Failure::Write(e)) => return Err(write_error(e)),
        Err(Failure::Injected(k)) => return Err(Error::Injected(k)),
    };
    if let Some(t) = temp {
        t.commit().map_err(write_error)?;
    }
    Ok(stats.summary(input_name, output_name, schema.system, threads, started))
}

/// A pool of `threads` threads (`None`: rayon's global pool, every core)
/// and the number of threads that will compute.
pub(crate) fn thread_pool(threads: Option<usize>) -> Result<(Option<rayon::ThreadPool>, usize), Error> {
    let pool = match threads {
        Some(0) => return Err(Error::Options("the number of threads must be at least 1".into())),
        Some(n) => Some(
            rayon::ThreadPoolBuilder::new()
                .num_threads(n)
                .build()
                .map_err(|e| Error::Options(format!("cannot start {n} threads: {e}")))?,
        ),
        None => None,
    };
    let threads = pool
        .as_ref()
        .map_or_else(rayon::current_num_threads, |p| p.current_num_threads());
    Ok((pool, threads))
}

fn progress_bar(progress: Progress, total: Option<u64>) -> indicatif::ProgressBar {
    if progress == Progress::Never || !io::stderr().is_terminal() {
        return indicatif::ProgressBar::hidden();
    }
    let bar = indicatif::ProgressBar::with_draw_target(total, indicatif::ProgressDrawTarget::stderr());
    let style = indicatif::ProgressStyle::with_template(
        "{spinner} [{elapsed_precise}] {wide_bar} {bytes}/{total_bytes} ({eta}) {msg}",
    )
    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar());
    bar.set_style(style);
    bar
}

/// Why the pipeline stopped.
pub(crate) enum Failure {
    Read(io::Error),
    Write(io::Error),
    Injected(usize),
}

/// Chunks computed or waiting to be written at a time. Two, so that the
/// next chunk's tasks keep every thread busy while the last tasks of a
/// chunk finish: with one chunk at a time, each chunk ended with threads
/// idle, waiting for its slowest task.
const IN_FLIGHT: usize = 2;

/// A chunk's rows and its tasks' results so far (and how many are still
/// to come): the task that finishes last hands them to the writer.
struct Work<S> {
    chunk: Chunk,
    done: Mutex<TaskResults<S>>,
}

/// The results of a chunk's tasks so far, in task order.
struct TaskResults<S> {
    results: Vec<Option<(S, Stats)>>,
    /// Tasks still to finish.
    missing: usize,
}

/// A chunk computed: its place, the input bytes read up to its end, its
/// tasks' results in order.
struct Computed<S> {
    chunk: usize,
    bytes: u64,
    results: Vec<(S, Stats)>,
}

/// Chunks computed in any order, given back in input order.
struct InOrder<S> {
    /// Chunk `first + i` is `waiting[i]`, once computed.
    waiting: VecDeque<Option<Computed<S>>>,
    first: usize,
}

impl<S> InOrder<S> {
    fn new() -> Self {
        InOrder {
            waiting: VecDeque::new(),
            first: 0,
        }
    }

    fn put(&mut self, computed: Computed<S>) {
        let i = computed.chunk - self.first;
        while self.waiting.len() <= i {
            self.waiting.push_back(None);
        }
        self.waiting[i] = Some(computed);
    }

    /// The first chunk not yet given, once it is computed.
    fn next(&mut self) -> Option<Computed<S>> {
        self.waiting.front()?.as_ref()?;
        self.first += 1;
        self.waiting.pop_front().flatten()
    }
}

/// Reader thread → tasks on the pool (spawned by this thread, at most
/// [`IN_FLIGHT`] chunks at a time; a chunk's last task to finish hands its
/// results over) → writer thread, which writes the chunks in input order:
/// a few chunks in memory at most.
fn pipeline<S: Sink>(
    engine: &Engine,
    mut source: Source,
    mut writer: Box<dyn Writer<S> + '_>,
    new_sink: &(dyn Fn() -> S + Sync),
    options: &BatchOptions,
    pool: Option<&rayon::ThreadPool>,
    progress: &indicatif::ProgressBar,
) -> Result<Stats, Failure> {
    let chunk_rows = options.chunk_rows;
    let threads = pool.map_or_else(rayon::current_num_threads, |p| p.current_num_threads());
    let scratches: Vec<Mutex<Option<Scratch>>> = (0..threads).map(|_| Mutex::new(None)).collect();
    std::thread::scope(|scope| {
        let (chunk_tx, chunk_rx): (SyncSender<io::Result<Chunk>>, Receiver<_>) = sync_channel(1);
        let (recycle_tx, recycle_rx) = sync_channel::<Rows>(4);
        let (done_tx, done_rx) = channel::<Computed<S>>();
        let (written_tx, written_rx) = channel::<()>();
        scope.spawn(move || loop {
            let recycled = recycle_rx.try_recv().ok();
            match source.next_chunk(chunk_rows, recycled) {
                Ok(Some(chunk)) => {
                    if chunk_tx.send(Ok(chunk)).is_err() {
                        return;
                    }
                }
                Ok(None) => return,
                Err(e) => {
                    let _ = chunk_tx.send(Err(e));
                    return;
                }
            }
        });
        let write = scope.spawn(move || -> (Stats, io::Result<()>) {
            let mut stats = Stats::default();
            let mut order = InOrder::new();
            let write_all = || -> io::Result<()> {
                for computed in done_rx {
                    order.put(computed);
                    while let Some(chunk) = order.next() {
                        let mut parts = Vec::with_capacity(chunk.results.len());
                        for (sink, s) in chunk.results {
                            parts.push(sink);
                            stats.merge(s);
                        }
                        progress.set_position(chunk.bytes);
                        progress.set_message(format!("{} rows", stats.rows));
                        writer.write(parts)?;
                        let _ = written_tx.send(());
                    }
                }
                writer.finish()
            };
            let result = write_all();
            (stats, result)
        });
        let mut failure = None;
        let (scratches, recycle_tx) = (&scratches[..], &recycle_tx);
        in_place_scope(pool, |tasks_scope| {
            // Chunks spawned and not yet written.
            let mut unwritten = 0;
            for (k, chunk) in chunk_rx.iter().enumerate() {
                let chunk = match chunk {
                    Ok(c) => c,
                    Err(e) => {
                        failure = Some(Failure::Read(e));
                        break;
                    }
                };
                if options.fail_after_chunks == Some(k) {
                    failure = Some(Failure::Injected(k));
                    break;
                }
                if unwritten == IN_FLIGHT {
                    if written_rx.recv().is_err() {
                        break; // the writer failed: its error is below
                    }
                    unwritten -= 1;
                }
                let tasks = chunk.len.div_ceil(TASK_ROWS);
                let work = Arc::new(Work {
                    chunk,
                    done: Mutex::new(TaskResults {
                        results: (0..tasks).map(|_| None).collect(),
                        missing: tasks,
                    }),
                });
                for task in 0..tasks {
                    let (work, done_tx) = (Arc::clone(&work), done_tx.clone());
                    tasks_scope.spawn(move |_| {
                        let result = engine.task(&work.chunk, task, new_sink, scratches);
                        let mut done = work.done.lock().unwrap_or_else(PoisonError::into_inner);
                        done.results[task] = Some(result);
                        done.missing -= 1;
                        if done.missing == 0 {
                            let results = std::mem::take(&mut done.results).into_iter().flatten().collect();
                            drop(done);
                            let bytes = work.chunk.bytes;
                            let _ = done_tx.send(Computed {
                                chunk: k,
                                bytes,
                                results,
                            });
                        } else {
                            drop(done);
                        }
                        // The chunk's last holder gives its storage back to be read into.
                        if let Some(work) = Arc::into_inner(work) {
                            let _ = recycle_tx.try_send(work.chunk.rows);
                        }
                    });
                }
                unwritten += 1;
            }
        });
        drop(done_tx);
        drop(chunk_rx);
        let (stats, written) = write
            .join()
            .unwrap_or_else(|_| (Stats::default(), Err(io::Error::other("the writer thread panicked"))));
        if let Some(f) = failure {
            return Err(f);
        }
        written.map_err(Failure::Write)?;
        Ok(stats)
    })
}

/// `op` on this thread, with a scope whose spawned tasks run on `pool`
/// (`None`: rayon's global pool); returns once they all have.
fn in_place_scope<'scope, R>(pool: Option<&rayon::ThreadPool>, op: impl FnOnce(&rayon::Scope<'scope>) -> R) -> R {
    match pool {
        Some(p) => p.in_place_scope(op),
        None => rayon::in_place_scope(op),
    }
}

/// The run into a Parquet file (an error in a build without the feature).
#[cfg_attr(not(feature = "parquet"), allow(unused_variables))]
fn parquet_pipeline(
    engine: &Engine,
    source: Source,
    file: Option<File>,
    names: &[&str],
    options: &BatchOptions,
    pool: Option<&rayon::ThreadPool>,
    progress: &indicatif::ProgressBar,
) -> Result<Stats, Failure> {
    #[cfg(not(feature = "parquet"))]
    {
        Err(Failure::Write(io::Error::other("built without parquet")))
    }
    #[cfg(feature = "parquet")]
    {
        let Some(file) = file else {
            return Err(Failure::Write(io::Error::other("Parquet output needs a file")));
        };
        let inputs = engine.ctx.schema.names.len();
        let writer = crate::parquet::ParquetWriter::new(file, names, inputs, engine.results).map_err(Failure::Write)?;
        let layout = writer.layout();
        let new_sink = move || crate::parquet::ColumnSink::new(layout.clone());
        pipeline(engine, source, Box::new(writer), &new_sink, options, pool, progress)
    }
}

#[cfg(test)]
mod tests {
    use super::{Computed, Flusher, InOrder, Stats};
    use std::io::Write;

    /// Chunks computed in any order come out in input order, each once it
    /// is in, none before the chunks ahead of it.
    #[test]
    fn chunks_come_out_in_input_order_whatever_order_they_finish_in() {
        let mut rng = crate::sample::Rng::new(11);
        for _ in 0..500 {
            let n = 1 + rng.pick(12);
            let mut finished: Vec<usize> = (0..n).collect();
            for i in (1..n).rev() {
                finished.swap(i, rng.pick(i + 1));
            }
            let mut order = InOrder::new();
            let mut out = Vec::new();
            for (i, &chunk) in finished.iter().enumerate() {
                order.put(Computed {
                    chunk,
                    bytes: chunk as u64 * 100,
                    results: vec![(chunk, Stats::default())],
                });
                while let Some(c) = order.next() {
                    assert_eq!((c.results[0].0, c.bytes), (c.chunk, c.chunk as u64 * 100));
                    out.push(c.chunk);
                }
                // Everything before the first chunk not yet finished is out.
                let ready = (0..n).find(|c| !finished[..=i].contains(c)).unwrap_or(n);
                assert_eq!(out, (0..ready).collect::<Vec<_>>());
            }
            assert_eq!(out, (0..n).collect::<Vec<_>>());
        }
    }

    /// A flush starts once `EVERY` bytes are pending, not before, and
    /// waiting for it gives its result.
    #[test]
    fn the_flusher_starts_after_enough_bytes_and_waits_for_its_flush() {
        let path = std::env::temp_dir().join(format!("crash-batch-flusher-{}", std::process::id()));
        let mut file = std::fs::File::create(&path).unwrap();
        file.write_all(b"some bytes\n").unwrap();
        let mut flusher = Flusher::default();
        flusher.written(&file, (Flusher::EVERY - 1) as usize).unwrap();
        assert!(flusher.running.is_none(), "one byte short: no flush yet");
        flusher.written(&file, 1).unwrap();
        assert!(flusher.running.is_some(), "enough pending: a flush runs");
        assert_eq!(flusher.pending, 0);
        flusher.wait().unwrap();
        assert!(flusher.running.is_none());
        drop(file);
        let _ = std::fs::remove_file(&path);
    }
}
