//! Unit tests of the CSV tables: torn rows, field counts, quoting.

use super::*;

#[test]
fn a_torn_last_row_is_dropped_and_a_whole_file_kept() {
    assert_eq!(complete("a,b\n1,2\n3,"), "a,b\n1,2\n");
    assert_eq!(complete("a,b\n1,2\n"), "a,b\n1,2\n");
    assert_eq!(complete("a,"), "");
    assert_eq!(complete(""), "");
    // The torn row began inside a quoted field that holds a line break.
    assert_eq!(complete("a,b\n1,2\n\"x\ny"), "a,b\n1,2\n");
    let t = Table::parse("f.csv", "a,b\n1,2\n3,").expect("parse");
    assert_eq!(t.rows.len(), 1);
    assert_eq!(t.header, StringRecord::from(vec!["a", "b"]));
}

#[test]
fn a_row_with_another_field_count_names_its_line() {
    let e = Table::parse("f.csv", "a,b\n1,2\n1,2,3\n4,5\n").expect_err("garbage");
    assert_eq!(e.to_string(), "f.csv: line 3: 3 fields, the header has 2");
}

#[test]
fn fields_are_quoted_only_when_they_must_be_and_read_back_whole() {
    let bytes = to_csv([
        vec!["name", "x"],
        vec!["a,b", "1.5"],
        vec!["say \"hi\"", ""],
    ])
    .expect("write");
    let text = String::from_utf8(bytes).expect("utf-8");
    assert_eq!(text, "name,x\n\"a,b\",1.5\n\"say \"\"hi\"\"\",\n");
    let t = Table::parse("f.csv", &text).expect("parse");
    assert_eq!(&t.rows[0][0], "a,b");
    assert_eq!(&t.rows[1][0], "say \"hi\"");
    assert_eq!(t.column("x"), Some(1));
    assert_eq!(
        t.to_csv(Path::new("f.csv")).expect("again"),
        text.as_bytes()
    );
}
