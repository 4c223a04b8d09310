//! Unit tests of the layout rules; the fixed-point and meaning tests over the examples and the
//! corpus are in `tests/integration/format.rs`.

use super::format;

fn fmt(src: &str) -> String {
    match format(src) {
        Ok(out) => out,
        Err(e) => panic!("{src:?} should parse: {}", e.message),
    }
}

#[test]
fn semicolons_become_lines_and_blocks_are_indented() {
    let out = fmt("mission \"m\" { limits { speed 1 m/s..2 m/s; accel -1 m/s^2 .. 1 m/s^2 } }");
    assert_eq!(
        out,
        "mission \"m\" {\n  limits {\n    speed 1 m/s .. 2 m/s\n    accel -1 m/s^2 .. 1 m/s^2\n  }\n}\n"
    );
}

#[test]
fn field_values_align_but_repeated_heads_do_not() {
    let out = fmt("limits {\nspeed 1 m/s .. 2 m/s\nturn_rate -1 deg/s .. 1 deg/s\n}\nx {\nbox \"a\"\nbox \"bb\"\ncylinder \"c\"\n}\n");
    assert!(
        out.contains("  speed     1 m/s .. 2 m/s\n  turn_rate -1"),
        "{out}"
    );
    assert!(
        out.contains("  box \"a\"\n  box \"bb\"\n  cylinder \"c\"\n"),
        "{out}"
    );
}

#[test]
fn a_blank_line_or_comment_line_ends_an_aligned_run() {
    let out = fmt("v {\na 1\nbbb 2\n\ncc 3\n// note\nd 4\ne 5\n}");
    assert_eq!(
        out,
        "v {\n  a   1\n  bbb 2\n\n  cc 3\n  // note\n  d 4\n  e 5\n}\n"
    );
}

#[test]
fn comments_survive_in_every_position() {
    let src = "// head\n\n\nmission \"m\" { // opener\n  // inside\n  a 1 // one\n  bb 2;  // two\n}   // after\n// tail\n";
    let out = fmt(src);
    assert_eq!(
        out,
        "// head\n\nmission \"m\" {  // opener\n  // inside\n  a  1  // one\n  bb 2  // two\n}  // after\n// tail\n"
    );
}

#[test]
fn a_continued_comment_stays_under_its_first_line() {
    let src = "p {\n  trajectory fast   // first\n                    // second\n  seed 1\n}\n";
    let out = fmt(src);
    assert_eq!(
        out,
        format!(
            "p {{\n  trajectory fast  // first\n{}// second\n  seed       1\n}}\n",
            " ".repeat("  trajectory fast  ".len())
        )
    );
    assert_eq!(fmt(&out), out);
}

#[test]
fn names_with_slashes_and_values_are_copied_as_written() {
    let src =
        "base \"a // b\" at (1,2 ,3)m speed 1e-3m/s heading .5deg\nQ diag( 1,2 )\nk 1.4in box";
    let out = fmt(src);
    assert_eq!(
        out,
        "base \"a // b\" at (1, 2, 3) m speed 1e-3 m/s heading .5 deg\nQ    diag(1, 2)\nk    1.4 in box\n"
    );
}

#[test]
fn empty_blocks_and_empty_files() {
    assert_eq!(
        fmt("vehicle \"v\" point_mass {\n\n}"),
        "vehicle \"v\" point_mass {}\n"
    );
    assert_eq!(fmt(""), "");
    assert_eq!(fmt("\n\n// only\n\n"), "// only\n");
}

#[test]
fn crlf_and_cr_line_breaks_become_lf() {
    assert_eq!(fmt("a 1\r\n\r\n\r\nb 2\rc 3\r\n"), "a 1\n\nb 2\nc 3\n");
}

#[test]
fn syntax_errors_are_returned() {
    let e = format("mission \"m\" {\n  speed 1 m/s ..\n}").err();
    assert!(e.is_some_and(|e| e.message.contains("expected a number")));
}
