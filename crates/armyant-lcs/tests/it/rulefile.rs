//! Rule files: good files parse, bad files say where and what.

use armyant_lcs::{RuleBase, RuleFileError};

fn parse_err(text: &str) -> RuleFileError {
    RuleBase::parse(text).expect_err("the file should be rejected")
}

const HEAD: &str = "# armyant rules v1\n# l=6 k=1\n";

#[test]
fn a_file_with_comments_and_blank_lines_parses() {
    let text = "\n# armyant rules v1\n# l=6 k=1 n=2\n\n# avoid obstacles\n01#1#0 : 1000#1  S=12.3 age=40 exp=3 fired=2\n   \n##0000 : 11##11 S=-0.5\n";
    let rb = RuleBase::parse(text).unwrap();
    assert_eq!((rb.message_len, rb.conditions_per_rule), (6, 1));
    assert_eq!(rb.rules.len(), 2);
    let r = &rb.rules[0];
    assert_eq!(r.conditions[0].to_string(), "01#1#0");
    assert_eq!(r.action.to_string(), "1000#1");
    assert_eq!((r.strength, r.age, r.experience, r.fired), (12.3, 40, 3, 2));
    assert_eq!(rb.rules[1].conditions[0].to_string(), "##0000");
    assert_eq!((rb.rules[1].strength, rb.rules[1].age), (-0.5, 0));
}

#[test]
fn to_text_writes_the_version_and_header_lines() {
    let rb = RuleBase::parse(&format!("{HEAD}010000 : 110011 S=1\n")).unwrap();
    let text = rb.to_text();
    let mut lines = text.lines();
    assert_eq!(lines.next(), Some("# armyant rules v1"));
    assert_eq!(lines.next(), Some("# l=6 k=1 n=1"));
    assert_eq!(
        lines.next(),
        Some("010000 : 110011  S=1 age=0 exp=0 fired=0")
    );
}

#[test]
fn two_conditions_are_separated_by_spaces() {
    let rb = RuleBase::parse("# armyant rules v1\n# l=3 k=2\n01# 1## : #10 S=2\n").unwrap();
    assert_eq!(rb.rules[0].conditions.len(), 2);
    assert_eq!(rb.rules[0].conditions[1].to_string(), "1##");
}

#[test]
fn a_missing_version_line_is_reported_on_line_one() {
    let e = parse_err("# l=6 k=1\n010000 : 110011 S=1\n");
    assert_eq!(e.line, 1);
    assert!(e.expected.contains("armyant rules v1"), "{e}");
}

#[test]
fn an_unknown_version_is_rejected_on_its_line() {
    let e = parse_err("\n\n# armyant rules v2\n# l=6 k=1\n");
    assert_eq!(e.line, 3);
}

#[test]
fn an_empty_file_is_rejected() {
    assert_eq!(parse_err("").line, 1);
}

#[test]
fn a_missing_header_is_reported_at_the_end() {
    let e = parse_err("# armyant rules v1\n");
    assert!(e.expected.contains("header"), "{e}");
}

#[test]
fn a_header_without_k_is_rejected() {
    let e = parse_err("# armyant rules v1\n# l=6\n");
    assert_eq!(e.line, 2);
    assert!(e.expected.contains("k="), "{e}");
}

#[test]
fn an_unknown_header_key_is_reported_with_its_column() {
    let e = parse_err("# armyant rules v1\n# l=6 q=1 k=1\n");
    assert_eq!((e.line, e.column), (2, Some(7)));
}

#[test]
fn a_bad_symbol_is_reported_at_its_line_and_column() {
    let e = parse_err(&format!("{HEAD}010000 : 110011 S=1\n01x1#0 : 1000#1 S=1\n"));
    assert_eq!((e.line, e.column), (4, Some(3)));
    assert_eq!(e.found, "`x`");
}

#[test]
fn a_bad_symbol_in_the_action_is_reported_at_its_column() {
    let e = parse_err(&format!("{HEAD}010000 : 11001? S=1\n"));
    assert_eq!((e.line, e.column), (3, Some(15)));
    assert!(e.expected.contains("action"), "{e}");
}

#[test]
fn a_word_of_the_wrong_length_is_rejected() {
    let e = parse_err(&format!("{HEAD}0100 : 110011 S=1\n"));
    assert_eq!((e.line, e.column), (3, Some(1)));
    assert!(e.expected.contains("6 symbols"), "{e}");
}

#[test]
fn a_missing_colon_is_rejected() {
    let e = parse_err(&format!("{HEAD}010000 110011 S=1\n"));
    assert_eq!((e.line, e.column), (3, Some(8)));
    assert!(e.expected.contains("`:`"), "{e}");
}

#[test]
fn too_few_conditions_are_rejected() {
    let e = parse_err("# armyant rules v1\n# l=2 k=2\n01 : 11 S=1\n");
    assert_eq!((e.line, e.column), (3, Some(4)));
}

#[test]
fn a_missing_strength_is_rejected() {
    let e = parse_err(&format!("{HEAD}010000 : 110011 age=3\n"));
    assert_eq!(e.line, 3);
    assert!(e.expected.contains("S="), "{e}");
}

#[test]
fn a_non_numeric_strength_is_reported_at_the_value() {
    let e = parse_err(&format!("{HEAD}010000 : 110011 S=abc\n"));
    assert_eq!((e.line, e.column), (3, Some(19)));
}

#[test]
fn a_non_finite_strength_is_rejected() {
    let e = parse_err(&format!("{HEAD}010000 : 110011 S=inf\n"));
    assert!(e.expected.contains("finite"), "{e}");
}

#[test]
fn an_unknown_field_is_rejected() {
    let e = parse_err(&format!("{HEAD}010000 : 110011 S=1 colour=red\n"));
    assert_eq!((e.line, e.column), (3, Some(21)));
}

#[test]
fn a_repeated_field_is_rejected() {
    let e = parse_err(&format!("{HEAD}010000 : 110011 S=1 S=2\n"));
    assert_eq!(e.line, 3);
}

#[test]
fn a_rule_count_that_differs_from_the_header_is_reported_on_the_header() {
    let e = parse_err("# armyant rules v1\n# l=6 k=1 n=3\n010000 : 110011 S=1\n");
    assert_eq!(e.line, 2);
    assert_eq!(e.found, "1 rules");
}

#[test]
fn the_error_message_names_line_column_and_expectation() {
    let e = parse_err(&format!("{HEAD}01x1#0 : 1000#1 S=1\n"));
    let text = e.to_string();
    assert!(
        text.contains("line 3") && text.contains("column 3") && text.contains("expected"),
        "{text}"
    );
}

/// Issue 21, defect 3: a tiny file declaring huge `k` or `l` is refused at
/// the header instead of allocating for it, and what an error quotes is
/// short.
#[test]
fn huge_header_values_are_refused_and_quotes_are_short() {
    let e = parse_err("# armyant rules v1\n# l=6 k=1000000000000\n");
    assert!(e.to_string().contains("k ≤ 64"), "{e}");
    let e = parse_err("# armyant rules v1\n# l=99999999 k=1\n");
    assert!(e.to_string().contains("l ≤ 4096"), "{e}");
    let long = "x".repeat(500);
    let e = parse_err(&long);
    assert!(e.to_string().len() < 200, "{e}");
}
