//! The pieces of a batch row, one at a time, for the benchmarks
//! (`benches/batch.rs`): not an API.

use crash_core::case::Mode;

use crate::columns::{self, Schema};
use crate::csvread::{CsvSource, Records};
use crate::num::Digits;
use crate::output::{self, encode_results, CsvSink, ResultColumn};
use crate::row::NhtsaCache;
use crate::run::{Engine, Scratch, Stats};

/// CSV rows read and ready: each can be computed and written alone.
pub struct Rows {
    schema: Schema,
    results: Vec<ResultColumn>,
    nhtsa: NhtsaCache,
    records: Records,
    scratch: Scratch,
    sink: CsvSink,
}

impl Rows {
    /// The rows of a comma-separated text with its header line.
    pub fn new(csv: &str) -> Rows {
        let mut source = CsvSource::new(Box::new(std::io::Cursor::new(csv.as_bytes().to_vec())));
        let (_, header) = source.header(b',').expect("the text is read").expect("a header line");
        let names = header
            .iter()
            .map(|n| String::from_utf8_lossy(n).trim().to_string())
            .collect();
        let schema = columns::schema(names, None, output::is_result_name).expect("a valid header");
        let results = output::result_columns(schema.system);
        let mut records = Records::default();
        source.chunk(usize::MAX, &mut records).expect("the rows are read");
        let scratch = Scratch::new(schema.system, schema.names.len());
        Rows {
            schema,
            results,
            nhtsa: NhtsaCache::default(),
            records,
            scratch,
            sink: CsvSink::new(1 << 16, Some(crate::run::DEFAULT_DIGITS)),
        }
    }

    /// How many rows.
    pub fn len(&self) -> usize {
        self.records.records.len()
    }

    /// Whether there are none.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Row `i` end to end as `crash batch` does it (fields split and read,
    /// the case built and reconstructed, the output row written): the
    /// output row's length in bytes.
    pub fn row(&mut self, i: usize) -> usize {
        let engine = Engine::new(&self.schema, Mode::Revised, &self.nhtsa, &self.results, Some(b','));
        self.sink.bytes.clear();
        // (The batch reuses this list across a task's rows.)
        let mut fields = Vec::with_capacity(self.schema.names.len() + 1);
        let mut stats = Stats::default();
        engine.csv_row(
            &self.records.data,
            &self.records.records[i],
            &mut fields,
            &mut self.scratch,
            &mut self.sink,
            &mut stats,
        );
        self.sink.bytes.len()
    }

    /// Row `i`'s result columns written again (the row computed by the
    /// last [`Rows::row`]): the encoding alone. Its length in bytes.
    pub fn encode(&mut self) -> usize {
        self.sink.bytes.clear();
        let s = &mut self.scratch;
        let rec = s.errors.is_empty().then_some(&s.rec);
        encode_results(&mut self.sink, &self.results, 2, &s.case, rec, &s.errors, &mut s.text);
        self.sink.bytes.len()
    }
}

/// `xs` written as the CSV writes result numbers (6 significant digits,
/// each followed by a comma) into `out`, cleared first.
pub fn numbers(xs: &[f64], out: &mut Vec<u8>) {
    out.clear();
    let mut d = Digits::new(Some(crate::run::DEFAULT_DIGITS));
    for &x in xs {
        d.write(x, b',', out);
    }
}
