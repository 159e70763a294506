//! One generic tree for TOML and JSON case files.
//!
//! Both formats are parsed into [`Node`] first, so the validation walks a
//! single representation and every message can quote the value as written.

use crate::{CaseError, Format};

/// A parsed value of either format.
#[derive(Clone, Debug, PartialEq)]
pub(crate) enum Node {
    Str(String),
    Int(i64),
    Float(f64),
    Bool(bool),
    /// A TOML date or time (never valid in a case), as written.
    Datetime(String),
    /// A JSON `null` (refused wherever a value is expected).
    Null,
    Array(Vec<Node>),
    /// Entries in the order the parser gives them.
    Table(Vec<(String, Node)>),
}

impl Node {
    /// The kind of value, as a message names it ("a string").
    pub(crate) fn kind(&self) -> &'static str {
        match self {
            Node::Str(_) => "a string",
            Node::Int(_) => "an integer",
            Node::Float(_) => "a number",
            Node::Bool(_) => "a boolean",
            Node::Datetime(_) => "a date/time",
            Node::Null => "null",
            Node::Array(_) => "an array",
            Node::Table(_) => "a table",
        }
    }

    /// The value as a message quotes it, shortened past 60 characters.
    pub(crate) fn render(&self) -> String {
        let mut s = String::new();
        self.render_into(&mut s);
        if s.chars().count() > 60 {
            let cut: String = s.chars().take(57).collect();
            format!("{cut}...")
        } else {
            s
        }
    }

    fn render_into(&self, out: &mut String) {
        use std::fmt::Write;
        if out.len() > 200 {
            return;
        }
        match self {
            Node::Str(s) => {
                let _ = write!(out, "{s:?}");
            }
            Node::Int(i) => {
                let _ = write!(out, "{i}");
            }
            Node::Float(x) => out.push_str(&render_float(*x)),
            Node::Bool(b) => {
                let _ = write!(out, "{b}");
            }
            Node::Datetime(d) => out.push_str(d),
            Node::Null => out.push_str("null"),
            Node::Array(items) => {
                out.push('[');
                for (i, item) in items.iter().enumerate() {
                    if i > 0 {
                        out.push_str(", ");
                    }
                    item.render_into(out);
                }
                out.push(']');
            }
            Node::Table(entries) => {
                out.push_str("{ ");
                for (i, (k, v)) in entries.iter().enumerate() {
                    if i > 0 {
                        out.push_str(", ");
                    }
                    let _ = write!(out, "{k} = ");
                    v.render_into(out);
                }
                out.push_str(" }");
            }
        }
    }
}

/// A float as TOML writes it: `nan`, `inf`, `-inf`, else the shortest
/// form with its `.0` kept (`2.0`: a float, not an integer).
pub(crate) fn render_float(x: f64) -> String {
    if x.is_finite() {
        format!("{x:?}")
    } else {
        crash_core::format::shortest(x)
    }
}

/// Parse `text` as `format` into a [`Node`].
pub(crate) fn parse(text: &str, format: Format) -> Result<Node, CaseError> {
    match format {
        Format::Toml => match toml::from_str::<toml::Table>(text) {
            Ok(table) => Ok(from_toml(toml::Value::Table(table))),
            Err(e) => {
                let at = e
                    .span()
                    .map(|span| line_column(text, span.start))
                    .map(|(l, c)| format!("line {l}, column {c}: "))
                    .unwrap_or_default();
                let hint = e
                    .span()
                    .and_then(|span| unquoted_unit_hint(text, span.start))
                    .unwrap_or_default();
                Err(CaseError::Syntax {
                    format,
                    message: format!("{at}{}{hint}", one_line(e.message())),
                })
            }
        },
        Format::Json => match serde_json::from_str::<serde_json::Value>(text) {
            Ok(value) => Ok(from_json(value)),
            Err(e) => {
                let full = e.to_string();
                let suffix = format!(" at line {} column {}", e.line(), e.column());
                let what = full.strip_suffix(&suffix).unwrap_or(&full);
                Err(CaseError::Syntax {
                    format,
                    message: format!("line {}, column {}: {what}", e.line(), e.column()),
                })
            }
        },
    }
}

/// When the line of a TOML error at byte `at` holds a bare number followed
/// by a word (`weight = 3000 kg`), the advice to quote it: a value with a
/// unit is a string (`weight = "3000 kg"`).
fn unquoted_unit_hint(text: &str, at: usize) -> Option<String> {
    let at = at.min(text.len());
    let start = text[..at].rfind('\n').map_or(0, |i| i + 1);
    let end = text[at..].find('\n').map_or(text.len(), |i| at + i);
    let line = &text[start..end];
    let (key, value) = line.split_once('=')?;
    let value = value.split('#').next().unwrap_or("").trim();
    let number_end = value
        .find(|c: char| !(c.is_ascii_digit() || matches!(c, '.' | '-' | '+' | 'e' | 'E' | '_')))
        .unwrap_or(value.len());
    let (number, rest) = value.split_at(number_end);
    let unit = rest.trim_start();
    let is_number = number
        .chars()
        .next()
        .is_some_and(|c| c.is_ascii_digit() || matches!(c, '-' | '+' | '.'))
        && number.chars().any(|c| c.is_ascii_digit());
    let unit_like = !unit.is_empty()
        && rest.len() > unit.len()
        && unit.chars().next().is_some_and(|c| c.is_alphabetic() || c == '°');
    (is_number && unit_like).then(|| {
        format!(
            " (a value with a unit is a string: quote it, {} = \"{number} {unit}\")",
            key.trim()
        )
    })
}

/// A parser's message on one line: "invalid string; expected `"`, `'`".
fn one_line(message: &str) -> String {
    message
        .trim()
        .lines()
        .map(str::trim)
        .filter(|l| !l.is_empty())
        .collect::<Vec<_>>()
        .join("; ")
}

/// 1-based line and column (in characters) of byte offset `at`.
fn line_column(text: &str, at: usize) -> (usize, usize) {
    let mut at = at.min(text.len());
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    let before = &text[..at];
    let line = before.matches('\n').count() + 1;
    let column = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) + 1;
    (line, column)
}

fn from_toml(value: toml::Value) -> Node {
    match value {
        toml::Value::String(s) => Node::Str(s),
        toml::Value::Integer(i) => Node::Int(i),
        toml::Value::Float(x) => Node::Float(x),
        toml::Value::Boolean(b) => Node::Bool(b),
        toml::Value::Datetime(d) => Node::Datetime(d.to_string()),
        toml::Value::Array(items) => Node::Array(items.into_iter().map(from_toml).collect()),
        toml::Value::Table(t) => Node::Table(t.into_iter().map(|(k, v)| (k, from_toml(v))).collect()),
    }
}

fn from_json(value: serde_json::Value) -> Node {
    use serde_json::Value;
    match value {
        Value::Null => Node::Null,
        Value::Bool(b) => Node::Bool(b),
        Value::Number(n) => match n.as_i64() {
            Some(i) => Node::Int(i),
            None => Node::Float(n.as_f64().unwrap_or(f64::NAN)),
        },
        Value::String(s) => Node::Str(s),
        Value::Array(items) => Node::Array(items.into_iter().map(from_json).collect()),
        // A null is kept, so that `"units": null` is refused by name rather
        // than silently taken as absent.
        Value::Object(map) => Node::Table(map.into_iter().map(|(k, v)| (k, from_json(v))).collect()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The message of the syntax error `text` must have.
    fn syntax_message(text: &str, format: Format) -> String {
        match parse(text, format) {
            Err(CaseError::Syntax { message, .. }) => message,
            _ => panic!("expected a syntax error in {text:?}"),
        }
    }

    #[test]
    fn line_and_column_of_an_offset() {
        assert_eq!(line_column("ab\ncd", 4), (2, 2));
        assert_eq!(line_column("ab", 0), (1, 1));
        assert_eq!(line_column("é\n", 1), (1, 1));
    }

    #[test]
    fn syntax_errors_have_line_and_column() {
        for (text, format, start) in [
            ("title = \"x\"\nunits = \n", Format::Toml, "line 2, column "),
            ("{\n  \"title\": ,\n}", Format::Json, "line 2, column 12: "),
        ] {
            let message = syntax_message(text, format);
            assert!(message.starts_with(start), "{text:?}: {message}");
        }
    }

    #[test]
    fn bare_number_with_a_unit_is_told_to_be_quoted() {
        let text = "title = \"x\"\n[[vehicle]]\nweight = 3000 kg  # the car\n";
        let message = syntax_message(text, Format::Toml);
        assert!(message.starts_with("line 3, column "), "{message}");
        assert!(message.contains(r#"quote it, weight = "3000 kg""#), "{message}");
        // Other syntax errors get no such advice.
        let message = syntax_message("units = \n", Format::Toml);
        assert!(!message.contains("quote"), "{message}");
    }

    #[test]
    fn json_null_entries_are_kept() {
        let node = parse(r#"{"a": null, "b": [null]}"#, Format::Json).unwrap();
        assert_eq!(
            node,
            Node::Table(vec![
                ("a".into(), Node::Null),
                ("b".into(), Node::Array(vec![Node::Null]))
            ])
        );
    }
}
