//! A table in memory (`run_table`) gives what the same rows in a CSV file
//! give (`run_batch`, every digit): every result column of every row, bit
//! for bit, the same warnings and the same errors, for good and broken
//! rows, damage-only and full rows, any thread count.

mod common;

use std::collections::HashMap;

use common::{every_digit, read_output, temp_dir};
use crash_batch::sample::{damage_only_rows, full_rows};
use crash_batch::{run_batch, run_table, BatchOptions, Column, Error, Progress, TableOptions, TableResults, Values};
use proptest::prelude::*;

/// A CSV text's columns as a table would hold them: a column whose every
/// field is blank or a finite number is numbers (blank: NaN), any other
/// column texts (blank: None).
struct Owned {
    names: Vec<String>,
    numbers: HashMap<usize, Vec<f64>>,
    texts: HashMap<usize, Vec<Option<String>>>,
}

fn owned(text: &str) -> Owned {
    let mut r = csv::ReaderBuilder::new().flexible(true).from_reader(text.as_bytes());
    let names: Vec<String> = r.headers().unwrap().iter().map(str::to_string).collect();
    let records: Vec<csv::StringRecord> = r.records().map(Result::unwrap).collect();
    let mut out = Owned {
        names: names.clone(),
        numbers: HashMap::new(),
        texts: HashMap::new(),
    };
    for i in 0..names.len() {
        let fields: Vec<&str> = records.iter().map(|r| r.get(i).unwrap_or("").trim()).collect();
        let numeric = fields
            .iter()
            .all(|f| f.is_empty() || f.parse::<f64>().is_ok_and(f64::is_finite));
        if numeric {
            out.numbers
                .insert(i, fields.iter().map(|f| f.parse().unwrap_or(f64::NAN)).collect());
        } else {
            out.texts.insert(
                i,
                fields.iter().map(|f| (!f.is_empty()).then(|| f.to_string())).collect(),
            );
        }
    }
    out
}

/// Run the table; texts as `Texts`, or as `Coded` (a dictionary) with `coded`.
fn run(t: &Owned, coded: bool, options: &TableOptions) -> Result<TableResults, Error> {
    let borrowed: HashMap<usize, Vec<Option<&str>>> = t
        .texts
        .iter()
        .map(|(i, v)| (*i, v.iter().map(|s| s.as_deref()).collect()))
        .collect();
    let dictionaries: HashMap<usize, (Vec<i64>, Vec<&str>)> = t
        .texts
        .iter()
        .map(|(i, v)| {
            let mut values: Vec<&str> = Vec::new();
            let codes = v
                .iter()
                .map(|s| match s {
                    None => -1,
                    Some(s) => match values.iter().position(|x| x == s) {
                        Some(k) => k as i64,
                        None => {
                            values.push(s);
                            values.len() as i64 - 1
                        }
                    },
                })
                .collect();
            (*i, (codes, values))
        })
        .collect();
    let columns: Vec<Column> = (0..t.names.len())
        .map(|i| match t.numbers.get(&i) {
            Some(v) => Column::Numbers(v),
            None if coded => {
                let (codes, values) = &dictionaries[&i];
                Column::Coded { codes, values }
            }
            None => Column::Texts(&borrowed[&i]),
        })
        .collect();
    run_table(&t.names, &columns, options)
}

/// The CSV output of `crash batch` on `text`, every digit.
fn file_results(text: &str, name: &str) -> (Vec<String>, Vec<HashMap<String, String>>) {
    file_results_with(text, name, &every_digit(64))
}

/// The CSV output of `crash batch` on `text` with `options`.
fn file_results_with(text: &str, name: &str, options: &BatchOptions) -> (Vec<String>, Vec<HashMap<String, String>>) {
    let dir = temp_dir(name);
    let input = dir.join("in.csv");
    let output = dir.join("out.csv");
    std::fs::write(&input, text).unwrap();
    run_batch(&input, &output, options).unwrap();
    let out = read_output(&output);
    let _ = std::fs::remove_dir_all(&dir);
    out
}

/// Every result column of every row the same as the file's.
fn assert_same(table: &TableResults, file: &(Vec<String>, Vec<HashMap<String, String>>), inputs: usize) {
    let names: Vec<&String> = table.columns.iter().map(|(n, _)| n).collect();
    assert_eq!(names, file.0[inputs..].iter().collect::<Vec<_>>());
    for (name, values) in &table.columns {
        for (r, row) in file.1.iter().enumerate() {
            let want = &row[name];
            match values {
                Values::Numbers(v) => {
                    if want.is_empty() {
                        assert!(v[r].is_nan(), "{name} row {r}: {} where the file is blank", v[r]);
                    } else {
                        let w: f64 = want.parse().unwrap();
                        assert_eq!(v[r].to_bits(), w.to_bits(), "{name} row {r}: {} vs {want}", v[r]);
                    }
                }
                Values::Integers(v) => assert_eq!(v[r].to_string(), *want, "{name} row {r}"),
                Values::Texts(t) => assert_eq!(t.get(r), want, "{name} row {r}"),
            }
        }
    }
}

/// The same columns, number for number (bit for bit: NaN is NaN).
fn assert_equal(a: &TableResults, b: &TableResults) {
    assert_eq!(a.columns.len(), b.columns.len());
    for ((na, va), (nb, vb)) in a.columns.iter().zip(&b.columns) {
        assert_eq!(na, nb);
        match (va, vb) {
            (Values::Numbers(x), Values::Numbers(y)) => {
                let bits = |v: &[f64]| v.iter().map(|x| x.to_bits()).collect::<Vec<_>>();
                assert_eq!(bits(x), bits(y), "{na}");
            }
            _ => assert_eq!(va, vb, "{na}"),
        }
    }
}

/// Damage-only rows with some broken ones (each a rule of its own), as CSV text.
fn with_broken_rows(n: usize, seed: u64) -> String {
    let text = damage_only_rows(n, seed);
    let header: Vec<&str> = text.lines().next().unwrap().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name).unwrap();
    let mut lines: Vec<String> = text.lines().map(str::to_string).collect();
    let mut set = |line: usize, name: &str, value: &str| {
        let mut f: Vec<String> = lines[line].split(',').map(str::to_string).collect();
        f[col(name)] = value.to_string();
        lines[line] = f.join(",");
    };
    set(3, "v1_damage_width_in", "-72");
    set(5, "v2_face", "roof");
    set(7, "v1_weight_lb", "heavy");
    set(9, "v1_c1_in", "");
    set(11, "v2_c1_in", "NaN");
    set(13, "v1_pdof_deg", "9000");
    set(15, "v2_weight_lb", "0");
    lines.join("\n") + "\n"
}

#[test]
fn damage_only_rows_with_broken_ones_give_what_the_file_gives() {
    let text = with_broken_rows(700, 11);
    let file = file_results(&text, "table-damage");
    let t = owned(&text);
    assert!(t
        .texts
        .contains_key(&t.names.iter().position(|n| n == "v1_weight_lb").unwrap()));
    for coded in [false, true] {
        let table = run(&t, coded, &TableOptions::default()).unwrap();
        assert_same(&table, &file, t.names.len());
        assert_eq!(table.summary.rows, 700);
        assert_eq!(table.summary.failed, 7);
    }
    // Each broken row's message, as in the file.
    let table = run(&t, true, &TableOptions::default()).unwrap();
    let error = table
        .columns
        .iter()
        .find_map(|(n, v)| match v {
            Values::Texts(t) if n == "error" => Some(t),
            _ => None,
        })
        .unwrap();
    assert_eq!(error.get(2), "line 4: v1_damage_width_in = \"-72\": must be > 0");
    assert!(error.get(6).contains("v1_weight_lb = \"heavy\": not a number"));
    assert_eq!(error.get(0), "");
}

#[test]
fn full_rows_give_what_the_file_gives() {
    let text = full_rows(400, 5);
    let file = file_results(&text, "table-full");
    let t = owned(&text);
    let table = run(&t, true, &TableOptions::default()).unwrap();
    assert_same(&table, &file, t.names.len());
    // Site data: the momentum results are there.
    let computed = file.1.iter().filter(|r| !r["v1_delta_v_mph"].is_empty()).count();
    assert!(computed > 300, "{computed} of 400 rows with a momentum solution");
}

#[test]
fn numbers_keep_the_words_of_the_file() {
    // A number out of range, infinity, and a class given as a number.
    let text = damage_only_rows(20, 4);
    let mut t = owned(&text);
    let col = |t: &Owned, name: &str| t.names.iter().position(|n| n == name).unwrap();
    let (w, c) = (col(&t, "v1_damage_width_in"), col(&t, "v2_weight_lb"));
    t.numbers.get_mut(&w).unwrap()[2] = -72.0;
    t.numbers.get_mut(&c).unwrap()[4] = f64::INFINITY;
    // The class column holds numbers; the same as texts.
    let class = col(&t, "v1_class");
    let as_texts: Vec<Option<String>> = t.numbers[&class]
        .iter()
        .map(|x| (!x.is_nan()).then(|| format!("{x}")))
        .collect();
    let numbered = run(&t, false, &TableOptions::default()).unwrap();
    let as_numbers = t.numbers.remove(&class).unwrap();
    assert!(as_numbers.iter().any(|x| !x.is_nan()));
    t.texts.insert(class, as_texts);
    let worded = run(&t, false, &TableOptions::default()).unwrap();
    assert_equal(&numbered, &worded);
    let Some((_, Values::Texts(error))) = numbered.columns.iter().find(|(n, _)| n == "error") else {
        panic!("no error column")
    };
    assert_eq!(error.get(2), "line 4: v1_damage_width_in = \"-72\": must be > 0");
    assert_eq!(error.get(4), "line 6: v2_weight_lb = \"inf\": not a finite number");
}

#[test]
fn threads_and_digits() {
    let text = with_broken_rows(300, 2);
    let t = owned(&text);
    let threads = |n| {
        let options = TableOptions {
            threads: Some(n),
            ..TableOptions::default()
        };
        run(&t, true, &options).unwrap()
    };
    assert_equal(&threads(1), &threads(2));
    // Six digits: the doubles of crash batch's own CSV.
    let options = BatchOptions {
        progress: Progress::Never,
        ..BatchOptions::default()
    };
    let six = file_results_with(&text, "table-digits", &options);
    let table = run(
        &t,
        true,
        &TableOptions {
            digits: Some(6),
            ..TableOptions::default()
        },
    )
    .unwrap();
    assert_same(&table, &six, t.names.len());
}

#[test]
fn unusable_tables_are_refused_whole() {
    let a = [1.0, 2.0];
    let b = [1.0];
    let err = run_table(
        &["v1_wieght_lb", "x"],
        &[Column::Numbers(&a), Column::Numbers(&a)],
        &TableOptions::default(),
    )
    .unwrap_err();
    match &err {
        Error::Header { problems, .. } => {
            assert!(
                problems.iter().any(|p| p.contains("did you mean 'weight_lb'")),
                "{problems:?}"
            )
        }
        e => panic!("{e}"),
    }
    let err = run_table(
        &["a", "b"],
        &[Column::Numbers(&a), Column::Numbers(&b)],
        &TableOptions::default(),
    )
    .unwrap_err();
    assert!(err.to_string().contains("column 'b' has 1 values"), "{err}");
    assert!(err.is_invalid_input());
    let text = damage_only_rows(2, 1);
    let t = owned(&text);
    let face = t.names.iter().position(|n| n == "v1_face").unwrap();
    let codes = [0i64, 7];
    let values = ["front"];
    let columns: Vec<Column> = (0..t.names.len())
        .map(|i| {
            if i == face {
                Column::Coded {
                    codes: &codes,
                    values: &values,
                }
            } else {
                Column::Numbers(&a)
            }
        })
        .collect();
    let err = run_table(&t.names, &columns, &TableOptions::default()).unwrap_err();
    assert!(err.to_string().contains("code 7"), "{err}");
    let err = run_table(
        &["a"],
        &[Column::Numbers(&a)],
        &TableOptions {
            digits: Some(0),
            ..TableOptions::default()
        },
    )
    .unwrap_err();
    assert!(err.to_string().contains("digits"), "{err}");
    // No rows: the columns, empty.
    let t = owned(damage_only_rows(0, 1).as_str());
    let done = run(&t, false, &TableOptions::default()).unwrap();
    assert!(done
        .columns
        .iter()
        .all(|(_, v)| matches!(v, Values::Numbers(v) if v.is_empty())
            || matches!(v, Values::Integers(v) if v.is_empty())
            || matches!(v, Values::Texts(t) if t.codes.is_empty())));
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 16, ..ProptestConfig::default() })]

    /// Any generated table, broken rows and all: the file's results.
    #[test]
    fn any_table_gives_what_its_file_gives(seed in 0u64..1_000_000, n in 16usize..120) {
        let text = with_broken_rows(n, seed);
        let file = file_results(&text, "table-prop");
        let t = owned(&text);
        let table = run(&t, seed % 2 == 0, &TableOptions::default()).unwrap();
        assert_same(&table, &file, t.names.len());
    }
}

/// Rows with event data recorders (issue 12): the recorder's result
/// columns, good and refused rows, bit for bit those of the file.
#[test]
fn recorder_rows_give_what_the_file_gives() {
    let base = full_rows(120, 17);
    let mut lines = base.lines();
    let mut text = format!(
        "{},v1_edr_delta_v_longitudinal_kmh,v1_edr_delta_v_lateral_kmh,v1_edr_impact_speed_kmh,v2_edr_speed_mph,v2_edr_time_before_impact_ms,v2_edr_records_lateral,v2_edr_delta_v_longitudinal_mph\n",
        lines.next().unwrap()
    );
    for (i, line) in lines.enumerate() {
        let extra = match i % 5 {
            0 => ",,,,,,,",
            1 => ",-20,-12,40,,,,",
            2 => ",,,,28,500,no,-14",
            3 => ",-20,,,30,-500,,", // refused: a recording after impact
            _ => ",5,-30,55,22,1000,false,-9",
        };
        text.push_str(line);
        text.push_str(extra);
        text.push('\n');
    }
    let file = file_results(&text, "table-recorder");
    let t = owned(&text);
    let table = run(&t, true, &TableOptions::default()).unwrap();
    assert_same(&table, &file, t.names.len());
    // Mixed units: the results are in US units.
    let with = file
        .1
        .iter()
        .filter(|r| !r["v1_delta_v_longitudinal_site_difference_mph"].is_empty())
        .count();
    assert!(with > 20, "{with} rows with a judged recorder");
    let refused = file
        .1
        .iter()
        .filter(|r| r["error"].contains("edr_time_before_impact"))
        .count();
    assert_eq!(refused, 24, "every fifth row refused in place");
}
