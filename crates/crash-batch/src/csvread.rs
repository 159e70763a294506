//! CSV records, cut from the input in chunks and split into fields later,
//! in parallel.
//!
//! The reader only finds where each record ends (a `\n` outside quotes)
//! and counts lines exactly (every `\n`, CRLF or not, inside quotes too);
//! the fields are split by the thread that computes the row. A record
//! without a quote (nearly all) is split at its delimiters in place; one
//! with quotes is unquoted (RFC 4180, leniently like the csv crate: a quote
//! inside an unquoted field is kept, text after a closing quote is kept).
//! A quote left open runs to the end of the line if the file ends, or the
//! record grows past [`MAX_RECORD`], first: that row fails, the next line
//! is read afresh.

use std::io::{self, Read};

/// The longest record (bytes) that an open quote may make.
pub(crate) const MAX_RECORD: usize = 1 << 20;
/// Bytes read at a time.
const READ: usize = 1 << 20;

/// How a record was found.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Kind {
    /// No quote: fields are the bytes between delimiters.
    Plain,
    /// Has quotes: to be unquoted.
    Quoted,
    /// A quote never closed: the row fails.
    Unterminated,
}

/// One record of a chunk: its first line and bytes (no line terminator;
/// a CR before the LF is taken off).
#[derive(Clone, Copy, Debug)]
pub(crate) struct Record {
    pub(crate) line: u64,
    pub(crate) start: usize,
    pub(crate) end: usize,
    pub(crate) kind: Kind,
}

/// The records of a chunk and the bytes they point into.
#[derive(Default)]
pub(crate) struct Records {
    pub(crate) data: Vec<u8>,
    pub(crate) records: Vec<Record>,
}

/// The input, read ahead of the records found.
pub(crate) struct CsvSource {
    input: Box<dyn Read + Send>,
    /// Bytes read, not yet given out: `pending[pos..filled]`. The bytes
    /// after `filled` are the space of the next read, zeroed once when the
    /// buffer grows (not before every read).
    pending: Vec<u8>,
    pos: usize,
    filled: usize,
    eof: bool,
    /// Line of the next record.
    line: u64,
    /// Input bytes given out in records so far.
    consumed: u64,
    first: bool,
}

/// Where a record that starts `s` ends: (its length, the index after its
/// terminator, its kind, the line breaks in it); `None` when more input is
/// needed to tell.
fn find(s: &[u8], eof: bool) -> Option<(usize, usize, Kind, u64)> {
    let Some(nl) = memchr::memchr(b'\n', s) else {
        return eof.then(|| {
            let kind = if memchr::memchr(b'"', s).is_some() {
                if quotes_close(s) {
                    Kind::Quoted
                } else {
                    Kind::Unterminated
                }
            } else {
                Kind::Plain
            };
            (s.len(), s.len(), kind, 0)
        });
    };
    if memchr::memchr(b'"', &s[..nl]).is_none() {
        return Some((nl, nl + 1, Kind::Plain, 0));
    }
    // Quotes: the record ends at the first \n outside them.
    let mut quoted = false;
    let mut breaks = 0u64;
    for (i, &b) in s.iter().enumerate() {
        match b {
            b'"' => quoted = !quoted,
            b'\n' if quoted => breaks += 1,
            b'\n' => return Some((i, i + 1, Kind::Quoted, breaks)),
            _ => {}
        }
        if i >= MAX_RECORD {
            break;
        }
    }
    // Still open: wait for more, unless the file ended or the record is too long.
    (eof || s.len() > MAX_RECORD).then_some((nl, nl + 1, Kind::Unterminated, 0))
}

/// Whether every quote of `s` is closed.
fn quotes_close(s: &[u8]) -> bool {
    s.iter().filter(|&&b| b == b'"').count() % 2 == 0
}

impl CsvSource {
    pub(crate) fn new(input: Box<dyn Read + Send>) -> CsvSource {
        CsvSource {
            input,
            pending: Vec::new(),
            pos: 0,
            filled: 0,
            eof: false,
            line: 1,
            consumed: 0,
            first: true,
        }
    }

    /// Input bytes consumed so far.
    pub(crate) fn consumed(&self) -> u64 {
        self.consumed
    }

    /// Read more input; false at its end.
    fn fill(&mut self) -> io::Result<bool> {
        if self.eof {
            return Ok(false);
        }
        if self.pos > 0 {
            self.pending.copy_within(self.pos..self.filled, 0);
            self.filled -= self.pos;
            self.pos = 0;
        }
        let have = self.filled;
        if self.pending.len() < have + READ {
            self.pending.resize(have + READ, 0);
        }
        let n = loop {
            match self.input.read(&mut self.pending[have..have + READ]) {
                Ok(n) => break n,
                Err(e) if e.kind() == io::ErrorKind::Interrupted => continue,
                Err(e) => return Err(e),
            }
        };
        self.filled = have + n;
        if n == 0 {
            self.eof = true;
        }
        if self.first && self.filled >= 3 {
            if self.pending.starts_with(b"\xef\xbb\xbf") {
                self.pending.copy_within(3..self.filled, 0);
                self.filled -= 3;
                self.consumed += 3;
            }
            self.first = false;
        }
        Ok(n > 0)
    }

    /// The next record (its bytes are `pending[start..end]` until the next
    /// call), skipping blank lines; `None` at the end.
    fn next(&mut self) -> io::Result<Option<(Record, usize)>> {
        loop {
            let s = &self.pending[self.pos..self.filled];
            match find(s, self.eof) {
                Some((len, after, kind, breaks)) => {
                    if after == 0 {
                        return Ok(None); // nothing left
                    }
                    let start = self.pos;
                    let mut end = start + len;
                    if end > start && self.pending[end - 1] == b'\r' {
                        end -= 1;
                    }
                    let line = self.line;
                    self.line += 1 + breaks;
                    self.pos += after;
                    self.consumed += after as u64;
                    if self.pending[start..end].iter().all(u8::is_ascii_whitespace) {
                        continue; // a blank line is not a row
                    }
                    return Ok(Some((Record { line, start, end, kind }, after)));
                }
                None => {
                    if !self.fill()? && self.filled == self.pos {
                        return Ok(None);
                    }
                }
            }
        }
    }

    /// The header record's fields, or `None` for an empty input.
    pub(crate) fn header(&mut self, delimiter: u8) -> io::Result<Option<(u64, Vec<Vec<u8>>)>> {
        let Some((r, _)) = self.next()? else {
            return Ok(None);
        };
        let bytes = &self.pending[r.start..r.end];
        let mut out = Vec::new();
        let mut ends = Vec::new();
        let fields: Vec<Vec<u8>> = match r.kind {
            Kind::Plain => bytes.split(|&b| b == delimiter).map(<[u8]>::to_vec).collect(),
            _ => {
                unquote(bytes, delimiter, &mut out, &mut ends);
                split_ends(&out, &ends).map(<[u8]>::to_vec).collect()
            }
        };
        Ok(Some((r.line, fields)))
    }

    /// Up to `n` records into `into` (cleared); false when there were none.
    pub(crate) fn chunk(&mut self, n: usize, into: &mut Records) -> io::Result<bool> {
        into.data.clear();
        into.records.clear();
        while into.records.len() < n {
            let Some((r, _)) = self.next()? else { break };
            let start = into.data.len();
            into.data.extend_from_slice(&self.pending[r.start..r.end]);
            into.records.push(Record {
                line: r.line,
                start,
                end: into.data.len(),
                kind: r.kind,
            });
        }
        Ok(!into.records.is_empty())
    }

    /// Peek at the first bytes (for the delimiter), without consuming them.
    pub(crate) fn peek(&mut self) -> io::Result<&[u8]> {
        while self.filled - self.pos < 64 * 1024 && !self.eof {
            self.fill()?;
        }
        Ok(&self.pending[self.pos..self.filled])
    }
}

/// Unquote a quoted record: field bytes into `out`, each field's end into `ends`.
pub(crate) fn unquote(record: &[u8], delimiter: u8, out: &mut Vec<u8>, ends: &mut Vec<usize>) {
    #[derive(Clone, Copy, PartialEq)]
    enum S {
        Start,
        Unquoted,
        Quoted,
        QuoteInQuoted,
    }
    out.clear();
    ends.clear();
    let mut s = S::Start;
    for &b in record {
        s = match (s, b) {
            (S::Start | S::Unquoted | S::QuoteInQuoted, d) if d == delimiter => {
                ends.push(out.len());
                S::Start
            }
            (S::Start, b'"') => S::Quoted,
            (S::Quoted, b'"') => S::QuoteInQuoted,
            (S::QuoteInQuoted, b'"') => {
                out.push(b'"');
                S::Quoted
            }
            (S::Quoted, b) => {
                out.push(b);
                S::Quoted
            }
            (_, b) => {
                out.push(b);
                S::Unquoted
            }
        };
    }
    ends.push(out.len());
}

/// The fields of an unquoted record.
pub(crate) fn split_ends<'a>(out: &'a [u8], ends: &'a [usize]) -> impl Iterator<Item = &'a [u8]> + 'a {
    let mut start = 0;
    ends.iter().map(move |&e| {
        let f = &out[start..e];
        start = e;
        f
    })
}

/// The fields of a plain record into `fields`.
pub(crate) fn split_plain<'a>(record: &'a [u8], delimiter: u8, fields: &mut Vec<&'a [u8]>) {
    fields.clear();
    // Eight bytes at a time (fields are short: a vector search per field,
    // or memchr_iter's call per match, costs more): the delimiters of a
    // word are the high bits of the bytes that are zero after the xor
    // (exact, not the usual "has a zero byte" estimate, which can flag a
    // byte after a zero).
    const LOW: u64 = 0x7f7f_7f7f_7f7f_7f7f;
    let pattern = u64::from_ne_bytes([delimiter; 8]);
    let mut start = 0;
    let mut base = 0;
    // Whole words as arrays: no length to check for each.
    let (words, rest) = record.as_chunks::<8>();
    for &word in words {
        let x = u64::from_le_bytes(word) ^ pattern;
        // High bit set where the byte of x is zero.
        let mut zero = !(((x & LOW) + LOW) | x | LOW);
        while zero != 0 {
            let i = base + (zero.trailing_zeros() / 8) as usize;
            fields.push(&record[start..i]);
            start = i + 1;
            zero &= zero - 1;
        }
        base += 8;
    }
    for (k, &b) in rest.iter().enumerate() {
        if b == delimiter {
            let i = base + k;
            fields.push(&record[start..i]);
            start = i + 1;
        }
    }
    fields.push(&record[start..]);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn all(text: &str) -> Vec<(u64, Kind, Vec<String>)> {
        all_from(Box::new(std::io::Cursor::new(text.as_bytes().to_vec())))
    }

    fn all_from(input: Box<dyn Read + Send>) -> Vec<(u64, Kind, Vec<String>)> {
        let mut src = CsvSource::new(input);
        let mut recs = Records::default();
        let mut out = Vec::new();
        while src.chunk(2, &mut recs).unwrap() {
            for r in &recs.records {
                let bytes = &recs.data[r.start..r.end];
                let fields: Vec<String> = match r.kind {
                    Kind::Plain => {
                        let mut f = Vec::new();
                        split_plain(bytes, b',', &mut f);
                        f.iter().map(|x| String::from_utf8_lossy(x).into_owned()).collect()
                    }
                    _ => {
                        let (mut o, mut e) = (Vec::new(), Vec::new());
                        unquote(bytes, b',', &mut o, &mut e);
                        split_ends(&o, &e)
                            .map(|x| String::from_utf8_lossy(x).into_owned())
                            .collect()
                    }
                };
                out.push((r.line, r.kind, fields));
            }
        }
        out
    }

    #[test]
    fn lines_are_counted_in_every_ending() {
        let got = all("\u{feff}a,b\r\n1,2\r\n\r\n3,4\n\n5,6");
        let lines: Vec<u64> = got.iter().map(|g| g.0).collect();
        assert_eq!(lines, [1, 2, 4, 6]);
        assert_eq!(got[0].2, ["a", "b"]);
        assert_eq!(got[3].2, ["5", "6"]);
    }

    #[test]
    fn quotes() {
        let got = all("a,b\n\"x,1\",\"say \"\"hi\"\"\"\n\"two\nlines\",z\nnext,1\n");
        assert_eq!(got[1].2, ["x,1", "say \"hi\""]);
        assert_eq!(got[1].1, Kind::Quoted);
        assert_eq!(got[2].2, ["two\nlines", "z"]);
        assert_eq!((got[2].0, got[3].0), (3, 5));
        assert_eq!(got[3].2, ["next", "1"]);
        // Lenient: a quote inside an unquoted field is kept.
        assert_eq!(all("a 5\" b,c\n")[0].2, ["a 5\" b", "c"]);
    }

    #[test]
    fn an_open_quote_at_the_end_fails_one_line() {
        let got = all("a,b\n1,\"open\n2,3");
        assert_eq!(got.len(), 3);
        assert_eq!(got[1].1, Kind::Unterminated);
        assert_eq!(got[1].0, 2);
        assert_eq!(got[2].2, ["2", "3"]);
    }

    /// A reader that gives a few bytes at a time, of varying counts.
    struct Trickle {
        text: Vec<u8>,
        at: usize,
        reads: usize,
    }

    impl Read for Trickle {
        fn read(&mut self, buf: &mut [u8]) -> io::Result<usize> {
            self.reads += 1;
            let want = [4093, 1, 7, 65_536, 3][self.reads % 5];
            let n = want.min(buf.len()).min(self.text.len() - self.at);
            buf[..n].copy_from_slice(&self.text[self.at..self.at + n]);
            self.at += n;
            Ok(n)
        }
    }

    #[test]
    fn records_across_reads_are_those_of_one_read() {
        // More than one read buffer (READ) of records of every kind, a
        // byte-order mark first: read a few bytes at a time, the records
        // are those of the text read at once.
        let mut text = String::from("\u{feff}id,a,b\n");
        let mut rng = crate::sample::Rng::new(17);
        let mut k = 0;
        while text.len() < READ + READ / 2 {
            k += 1;
            match rng.pick(6) {
                0 => text.push_str(&format!("{k},\"x,{k}\",\"two\nlines\"\n")),
                1 => text.push_str("\r\n\n"),
                2 => text.push_str(&format!("{k},{},{}\r\n", "z".repeat(rng.pick(300)), k * 7)),
                _ => text.push_str(&format!("{k},{},{}\n", k * 3, "é".repeat(rng.pick(20)))),
            }
        }
        text.push_str("last,1,2");
        let whole = all(&text);
        let trickle = Trickle {
            text: text.into_bytes(),
            at: 0,
            reads: 0,
        };
        let got = all_from(Box::new(trickle));
        assert_eq!(got.len(), whole.len());
        assert_eq!(got, whole);
        assert_eq!(got[0].2, ["id", "a", "b"]);
        assert_eq!(
            got.last().map(|g| g.2.clone()),
            Some(vec!["last".to_string(), "1".into(), "2".into()])
        );
    }

    #[test]
    fn split_plain_splits_at_every_delimiter() {
        let mut rng = crate::sample::Rng::new(5);
        let alphabet = b",;\t a1.-\xff\x00\x80,,";
        for _ in 0..20_000 {
            let mut fields = Vec::new();
            let len = rng.pick(70);
            let record: Vec<u8> = (0..len).map(|_| alphabet[rng.pick(alphabet.len())]).collect();
            for delimiter in [b',', b';', b'\t'] {
                split_plain(&record, delimiter, &mut fields);
                let want: Vec<&[u8]> = record.split(|&b| b == delimiter).collect();
                assert_eq!(fields, want, "{record:?}");
            }
        }
    }
}
