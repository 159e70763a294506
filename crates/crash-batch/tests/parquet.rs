//! Parquet output (feature `parquet`): the same rows and values as the CSV.
#![cfg(feature = "parquet")]

mod common;

use common::{every_digit, read_output, temp_dir};
use crash_batch::run_batch;
use crash_batch::sample::damage_only_rows;
use parquet::file::reader::{FileReader, SerializedFileReader};
use parquet::record::Field;

#[test]
fn parquet_holds_the_csv_rows() {
    let dir = temp_dir("parquet");
    let input = dir.join("in.csv");
    let mut text = damage_only_rows(50, 6);
    text.push_str("broken row\n");
    std::fs::write(&input, text).unwrap();
    let options = every_digit(16);
    let csv = dir.join("out.csv");
    run_batch(&input, &csv, &options).unwrap();
    let (_, want) = read_output(&csv);
    let pq = dir.join("out.parquet");
    let summary = run_batch(&input, &pq, &options).unwrap();
    assert_eq!(summary.rows, 51);
    let reader = SerializedFileReader::new(std::fs::File::open(&pq).unwrap()).unwrap();
    assert_eq!(reader.metadata().file_metadata().num_rows(), 51);
    for (row, w) in reader.get_row_iter(None).unwrap().zip(&want) {
        let row = row.unwrap();
        for (name, field) in row.get_column_iter() {
            let expected = &w[name.as_str()];
            match field {
                Field::Null => assert!(expected.is_empty(), "{name}: {expected}"),
                Field::Str(s) => assert_eq!(s, expected, "{name}"),
                Field::Long(n) => assert_eq!(&n.to_string(), expected, "{name}"),
                Field::Double(x) => {
                    let e: f64 = expected.parse().unwrap();
                    assert!((x - e).abs() <= 1e-12 * e.abs(), "{name}: {x} vs {e}");
                }
                other => panic!("{name}: {other:?}"),
            }
        }
    }
    let _ = std::fs::remove_dir_all(&dir);
}
