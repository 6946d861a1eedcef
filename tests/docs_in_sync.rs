//! The units table of `timeseries.csv` in `scenarios/README.md` is generated from the one
//! column table in code; this keeps the two from drifting apart.

mod common;

use quadlab::telemetry::{columns_markdown_table, csv_columns};

#[test]
fn scenarios_readme_lists_every_csv_column_with_its_unit() {
    let readme = std::fs::read_to_string(common::root().join("scenarios/README.md")).unwrap();
    let table = columns_markdown_table(&csv_columns(4));
    if !readme.contains(table.trim()) {
        let out = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("csv_columns.md");
        std::fs::write(&out, &table).unwrap();
        panic!(
            "scenarios/README.md is out of date with csv_columns(); the current table is in {}",
            out.display()
        );
    }
}
