//! Every formula the reports print, once, in the paper's symbols and with
//! its equation number: the calculation written out ([`crate::explain`])
//! and the HTML report's readings take their text from here. The formulas
//! are data, the table `formulas.txt` beside this file (a name, the
//! equation number, the formula, one row each); [`get`] reads one by its
//! name when the crate is compiled, [`all`] lists them.
//!
//! `{k}` stands for the vehicle's number (1 or 2); another `{name}` is
//! filled by the step that prints the formula (`{other}` the other
//! vehicle's number, `{R}` the mass ratio as it enters, `{λ}` a lever-arm
//! form, `{ξ_c}` an angle, `{source}`, `{cap}`, `{zero}` and `{unit}`
//! words and numbers of the case). Braces that enclose no such name are the
//! formula's own (`{G + …}`, `C_{j−1}`).

/// A formula as printed, with the paper's equation number ("" where the
/// paper numbers none).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Formula {
    pub eq: &'static str,
    pub text: &'static str,
}

impl Formula {
    /// The text with each `{name}` of `vars` replaced by its value.
    pub fn fill(&self, vars: &[(&str, String)]) -> String {
        fill(self.text, vars)
    }
}

/// `text` with each `{name}` of `vars` replaced by its value.
pub(crate) fn fill(text: &str, vars: &[(&str, String)]) -> String {
    vars.iter().fold(text.to_string(), |t, (name, value)| {
        t.replace(&format!("{{{name}}}"), value)
    })
}

/// The formula called `name` in the table (`formulas.txt`: every formula,
/// its equation number and its name). In a constant (the steps' tables,
/// `const { … }`) the name is looked up when the crate is compiled, and one
/// the table lacks fails the build.
pub const fn get(name: &str) -> Formula {
    let mut k = 0;
    while k < ROWS.len() {
        if same(ROWS[k].0, name) {
            return ROWS[k].1;
        }
        k += 1;
    }
    panic!("no formula of that name in formulas.txt")
}

/// Every formula of the table with its name, in the table's order.
pub fn all() -> impl Iterator<Item = (&'static str, Formula)> {
    ROWS.iter().copied()
}

const TABLE: &str = include_str!("formulas.txt");
const ROWS: [(&str, Formula); rows(TABLE)] = parse(TABLE);

/// The rows of `table`, its lines that are neither blank nor comments.
const fn rows(table: &'static str) -> usize {
    let mut lines = Lines { text: table, at: 0 };
    let mut n = 0;
    while lines.next().is_some() {
        n += 1;
    }
    n
}

/// The `N` rows of `table`, each (name, formula).
const fn parse<const N: usize>(table: &'static str) -> [(&'static str, Formula); N] {
    let mut rows = [("", Formula { eq: "", text: "" }); N];
    let mut lines = Lines { text: table, at: 0 };
    let mut k = 0;
    while let Some((start, end)) = lines.next() {
        let name_end = word_end(table, start, end);
        let eq_start = space_end(table, name_end, end);
        let eq_end = word_end(table, eq_start, end);
        let text_start = space_end(table, eq_end, end);
        assert!(
            text_start < end,
            "formulas.txt: a row without its name, number and formula"
        );
        let eq = part(table, eq_start, eq_end);
        rows[k] = (
            part(table, start, name_end),
            Formula {
                eq: if same(eq, "-") { "" } else { eq },
                text: part(table, text_start, end),
            },
        );
        k += 1;
    }
    rows
}

/// The rows of a table: each `next` is the byte range of the next line that
/// is neither blank nor a comment (`#`), trailing spaces left out.
struct Lines {
    text: &'static str,
    at: usize,
}

impl Lines {
    const fn next(&mut self) -> Option<(usize, usize)> {
        let b = self.text.as_bytes();
        while self.at < b.len() {
            let start = self.at;
            let mut end = start;
            while end < b.len() && b[end] != b'\n' {
                end += 1;
            }
            self.at = end + 1;
            while end > start && (b[end - 1] == b' ' || b[end - 1] == b'\r') {
                end -= 1;
            }
            if end > start && b[start] != b'#' {
                return Some((start, end));
            }
        }
        None
    }
}

/// The end of the word of `s` that starts at `i` (before `end`).
const fn word_end(s: &str, mut i: usize, end: usize) -> usize {
    while i < end && s.as_bytes()[i] != b' ' {
        i += 1;
    }
    i
}

/// The end of the spaces of `s` from `i` (before `end`).
const fn space_end(s: &str, mut i: usize, end: usize) -> usize {
    while i < end && s.as_bytes()[i] == b' ' {
        i += 1;
    }
    i
}

/// `s[from..to]`, where both ends are at an ASCII byte.
const fn part(s: &'static str, from: usize, to: usize) -> &'static str {
    let (head, _) = s.as_bytes().split_at(to);
    let (_, bytes) = head.split_at(from);
    match core::str::from_utf8(bytes) {
        Ok(p) => p,
        Err(_) => panic!("formulas.txt: not UTF-8"),
    }
}

/// `a == b` (the operator is not available to a `const fn`).
const fn same(a: &str, b: &str) -> bool {
    let (a, b) = (a.as_bytes(), b.as_bytes());
    if a.len() != b.len() {
        return false;
    }
    let mut i = 0;
    while i < a.len() {
        if a[i] != b[i] {
            return false;
        }
        i += 1;
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The table read at compile time is the table as the standard library
    /// splits it: name, number ("-": none), the rest of the line.
    #[test]
    fn the_table_is_read_row_by_row() {
        let rows: Vec<_> = TABLE
            .lines()
            .filter(|l| !l.trim().is_empty() && !l.starts_with('#'))
            .map(|l| {
                let (name, rest) = l.split_once(' ').unwrap();
                let (eq, text) = rest.trim_start().split_once(' ').unwrap();
                (name, if eq == "-" { "" } else { eq }, text.trim())
            })
            .collect();
        let read: Vec<_> = all().map(|(name, f)| (name, f.eq, f.text)).collect();
        assert_eq!(read, rows);
        assert!(rows.len() > 60);
        assert_eq!(get("SPIN_C").eq, "1.6c");
        assert_eq!(get("DELTA_V_DIRECTION_DAMAGE").eq, "");
    }

    #[test]
    fn names_are_filled_and_the_formulas_own_braces_kept() {
        assert_eq!(get("SPIN_TIME").fill(&[("k", "2".into())]), "T2 = √(C + B²) − B");
        assert_eq!(
            get("SPIN_C").fill(&[("k", "1".into()), ("λ", get("LEVER_ARM_MEAN").text.into())]),
            "C = {k² α1 |ψ_s| (1 − α3 θ/α4) / (α2 λ) + α5 s_s / α4} / (μ g), λ = 0.5 (a + b)"
        );
        assert!(get("CRUSH_ENERGY").fill(&[("k", "1".into())]).contains("C_{j−1}"));
    }

    /// Every `{name}` a formula leaves to its step is one the steps fill (a
    /// misspelt one would be printed as it stands); a brace after `_` or
    /// around spaces is the formula's own. Every equation number has the
    /// paper's form (`2.1`, `1.6a`).
    #[test]
    fn every_placeholder_is_one_the_steps_fill_and_every_number_the_papers() {
        const NAMES: [&str; 9] = ["k", "other", "R", "λ", "ξ_c", "source", "cap", "zero", "unit"];
        for (name, formula) in all() {
            let mut rest = formula.text;
            while let Some(open) = rest.find('{') {
                let close = open
                    + rest[open..]
                        .find('}')
                        .unwrap_or_else(|| panic!("{name}: a brace left open"));
                let inner = &rest[open + 1..close];
                if !rest[..open].ends_with('_') && !inner.contains(' ') {
                    assert!(NAMES.contains(&inner), "{name}: {{{inner}}} is filled by no step");
                }
                rest = &rest[close + 1..];
            }
            let eq = formula.eq;
            let (section, number) = eq.split_once('.').unwrap_or((eq, ""));
            let digits = number.trim_end_matches(['a', 'b', 'c', 'd']);
            assert!(
                eq.is_empty()
                    || (section.len() == 1
                        && section.chars().all(|c| ('1'..='5').contains(&c))
                        && !digits.is_empty()
                        && digits.chars().all(|c| c.is_ascii_digit())
                        && number.len() <= digits.len() + 1),
                "{name}: equation {eq:?}"
            );
        }
    }
}
