//! The transcript in docs/repl.md is what `pmo repl` answers: its inputs
//! are piped into the real binary and the answers compared line by line,
//! numbers to a relative 1e-6 (float noise), all else exactly.

mod common;

const DOC: &str = include_str!("../../docs/repl.md");

/// (inputs, expected answers) of the block after `<!-- transcript -->`.
fn transcript() -> (String, String) {
    let after = DOC
        .split("<!-- transcript -->")
        .nth(1)
        .expect("a transcript");
    let block = after
        .split("```text\n")
        .nth(1)
        .and_then(|b| b.split("```").next())
        .expect("a ```text block");
    let (mut input, mut answers) = (String::new(), String::new());
    for line in block.lines() {
        match line
            .strip_prefix("pmo> ")
            .or_else(|| line.strip_prefix("...> "))
        {
            Some(typed) => {
                input.push_str(typed);
                input.push('\n');
            }
            None => {
                answers.push_str(line);
                answers.push('\n');
            }
        }
    }
    (input, answers)
}

/// Text and numbers, in order: numbers as values.
fn pieces(line: &str) -> Vec<Result<f64, String>> {
    let mut out: Vec<Result<f64, String>> = Vec::new();
    let mut rest = line;
    while !rest.is_empty() {
        let number_len = rest
            .char_indices()
            .take_while(|&(i, c)| c.is_ascii_digit() || (c == '.' && i > 0))
            .count();
        if number_len > 0 {
            out.push(Ok(rest[..number_len].parse().unwrap_or(f64::NAN)));
            rest = &rest[number_len..];
        } else {
            let c = rest.chars().next().expect("not empty");
            match out.last_mut() {
                Some(Err(text)) => text.push(c),
                _ => out.push(Err(c.to_string())),
            }
            rest = &rest[c.len_utf8()..];
        }
    }
    out
}

fn same(expected: &str, actual: &str) -> bool {
    let (e, a) = (pieces(expected), pieces(actual));
    e.len() == a.len()
        && e.iter().zip(&a).all(|(e, a)| match (e, a) {
            (Ok(x), Ok(y)) => (x - y).abs() <= 1e-6 * x.abs().max(1.0),
            (Err(x), Err(y)) => x == y,
            _ => false,
        })
}

#[test]
fn the_transcript_in_docs_is_what_the_repl_answers() {
    let (input, expected) = transcript();
    let (code, actual, err) = common::run_with_input(common::pmo_command().arg("repl"), &input);
    assert_eq!(code, 0, "{err}");
    let (e, a): (Vec<&str>, Vec<&str>) = (expected.lines().collect(), actual.lines().collect());
    for (i, (e, a)) in e.iter().zip(&a).enumerate() {
        assert!(
            same(e, a),
            "line {}:\n  docs: {e}\n  repl: {a}\n\nwhole answer:\n{actual}",
            i + 1
        );
    }
    assert_eq!(e.len(), a.len(), "whole answer:\n{actual}");
}

#[test]
fn numbers_compare_as_values() {
    assert!(same("ok goto  0.772 s", "ok goto  0.772 s"));
    assert!(same("t 1.0000001", "t 1.0000002"));
    assert!(!same("t 1.0", "t 1.1"));
    assert!(!same("ok", "ok 3"));
}
