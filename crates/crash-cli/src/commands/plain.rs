//! Markdown as plain terminal text: the studies are written as Markdown
//! (docs paste it); a terminal gets headings underlined, tables as aligned
//! columns, no backticks or escapes. `--markdown` prints the Markdown.

/// The Markdown `md` (headings, `- ` lists, pipe tables, paragraphs) as text.
pub(crate) fn plain(md: &str) -> String {
    let mut out = String::new();
    let mut table: Vec<Vec<String>> = Vec::new();
    for line in md.lines() {
        let t = line.trim();
        if t.starts_with('|') {
            // The alignment row (|---|---:|) is dropped.
            if !t.trim_matches(|c| matches!(c, '|' | '-' | ':' | ' ')).is_empty() {
                table.push(cells(t));
            }
            continue;
        }
        flush(&mut out, &mut table);
        if let Some(h) = t.strip_prefix('#') {
            let h = inline(h.trim_start_matches('#').trim());
            let n = h.chars().count();
            out.push_str(&h);
            out.push('\n');
            out.push_str(&"-".repeat(n));
            out.push('\n');
        } else {
            out.push_str(&inline(line));
            out.push('\n');
        }
    }
    flush(&mut out, &mut table);
    out
}

/// The cells of a table row, `\|` read as a bar.
fn cells(row: &str) -> Vec<String> {
    let inner = row.trim().trim_start_matches('|');
    let inner = inner.strip_suffix('|').unwrap_or(inner);
    let mut cells = vec![String::new()];
    let mut chars = inner.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '\\' if chars.peek() == Some(&'|') => {
                chars.next();
                cells.last_mut().unwrap().push('|');
            }
            '|' => cells.push(String::new()),
            c => cells.last_mut().unwrap().push(c),
        }
    }
    cells.iter().map(|c| inline(c.trim())).collect()
}

/// A table as columns: the first left-aligned, the others right-aligned,
/// a rule under the header.
fn flush(out: &mut String, table: &mut Vec<Vec<String>>) {
    if table.is_empty() {
        return;
    }
    let columns = table.iter().map(Vec::len).max().unwrap_or(0);
    let width: Vec<usize> = (0..columns)
        .map(|j| {
            table
                .iter()
                .filter_map(|r| r.get(j))
                .map(|c| c.chars().count())
                .max()
                .unwrap_or(0)
        })
        .collect();
    for (i, row) in table.iter().enumerate() {
        let mut line = String::from(" ");
        for (j, w) in width.iter().enumerate() {
            let cell = row.get(j).map_or("", String::as_str);
            let pad = " ".repeat(w - cell.chars().count());
            line.push(' ');
            if j == 0 {
                line.push_str(cell);
                line.push_str(&pad);
            } else {
                line.push_str(&pad);
                line.push_str(cell);
            }
            line.push(' ');
        }
        out.push_str(line.trim_end());
        out.push('\n');
        if i == 0 {
            let total: usize = width.iter().map(|w| w + 2).sum();
            out.push_str("  ");
            out.push_str(&"-".repeat(total.saturating_sub(2)));
            out.push('\n');
        }
    }
    table.clear();
}

/// Inline Markdown off: backticks, bold and escapes.
fn inline(s: &str) -> String {
    s.replace('`', "").replace("**", "").replace("\\|", "|")
}

#[cfg(test)]
mod tests {
    use super::plain;

    #[test]
    fn markdown_reads_as_terminal_text() {
        let md = "### Data\n\n- `file.csv`: 3 rows.\n\n| a | mean \\|e\\| |\n|---|---:|\n| x | 1.5 mph |\n| long name | 12 mph |\n";
        let text = plain(md);
        assert!(
            !text.contains('#') && !text.contains('`') && !text.contains("|---"),
            "{text}"
        );
        assert!(text.starts_with("Data\n----\n"), "{text}");
        assert!(text.contains("- file.csv: 3 rows."), "{text}");
        assert!(text.contains("  a          mean |e|\n"), "{text}");
        assert!(text.contains("  x           1.5 mph\n"), "{text}");
        assert!(text.contains("  long name    12 mph\n"), "{text}");
    }
}
