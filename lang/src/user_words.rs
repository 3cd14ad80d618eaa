//! Messages made outside lang, in the user's words. Rhai's own messages
//! about the generated code name its functions (`function call '__line'`);
//! no message may show a name the user never wrote, so every `__name`
//! becomes the statement it stands for. And numbers formatted with fixed
//! decimals (`{:.3}`) print 1e308 as 309 digits: [`short_numbers`] writes
//! those as `1e308`.

use crate::parser::settings::BLOCKS;

/// Generated functions and variables (docs/translation.md), by the words
/// of the statement they come from. Settings calls come from the table in
/// [`crate::parser::settings`].
const WORDS: &[(&str, &str)] = &[
    ("__q", "quantity"),
    ("__pt", "point"),
    ("__path", "path"),
    ("__path_new", "path"),
    ("__finish", "path"),
    ("__from", "from"),
    ("__line", "line to"),
    ("__line_by", "line by"),
    ("__segment_path", "line to"),
    ("__arc_radius", "arc"),
    ("__arc_center", "arc"),
    ("__arc_via", "arc"),
    ("__move", "move"),
    ("__goto", "goto"),
    ("__goto_by", "goto by"),
    ("__wait", "wait"),
    ("__home", "home"),
];

/// The statement word for a generated name (`__q_…`, a hoisted quantity,
/// is a quantity; settings calls are their block's keyword).
fn word_for(name: &str) -> &'static str {
    if let Some((_, w)) = WORDS.iter().find(|(n, _)| *n == name) {
        return w;
    }
    if name.starts_with("__q_") {
        return "quantity";
    }
    BLOCKS
        .iter()
        .find(|b| {
            b.open_call == name || b.set_call == name || b.groups.iter().any(|g| g.call == name)
        })
        .map_or("statement", |b| b.keyword)
}

/// `text` with every generated name (and a `global::` before it) replaced
/// by the user's word for it.
pub fn user_words(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(i) = rest.find("__") {
        let before = &rest[..i];
        let before = before.strip_suffix("global::").unwrap_or(before);
        out.push_str(before);
        let name_len = rest[i..]
            .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
            .unwrap_or(rest.len() - i);
        out.push_str(word_for(&rest[i..i + name_len]));
        rest = &rest[i + name_len..];
    }
    out.push_str(rest);
    out
}

/// Digits before the decimal point past which a number in a message is
/// written in scientific notation (an f64 holds about 16 significant ones).
const MAX_INTEGER_DIGITS: usize = 15;

/// `text` with every number of more than [`MAX_INTEGER_DIGITS`] integer
/// digits (and its decimals) written as the shortest `1.5e300` that reads
/// back as the same f64.
pub fn short_numbers(text: &str) -> String {
    let mut out = String::with_capacity(text.len().min(1 << 16));
    let bytes = text.as_bytes();
    let mut i = 0;
    while i < bytes.len() {
        let digits = bytes[i..].iter().take_while(|b| b.is_ascii_digit()).count();
        let starts_word = i == 0 || !(bytes[i - 1].is_ascii_alphanumeric() || bytes[i - 1] == b'.');
        if digits == 0 || !starts_word {
            let c = text[i..].chars().next().unwrap_or(' ');
            out.push(c);
            i += c.len_utf8();
            continue;
        }
        let mut end = i + digits;
        if bytes.get(end) == Some(&b'.') {
            end += 1 + bytes[end + 1..]
                .iter()
                .take_while(|b| b.is_ascii_digit())
                .count();
        }
        let number = &text[i..end];
        match number.parse::<f64>() {
            Ok(v) if digits > MAX_INTEGER_DIGITS && v.is_finite() => {
                out.push_str(&format!("{v:e}"))
            }
            _ => out.push_str(number),
        }
        i = end;
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn generated_names_become_statement_words() {
        assert_eq!(
            user_words("to separate the arguments to function call '__line'"),
            "to separate the arguments to function call 'line to'"
        );
        assert_eq!(
            user_words("global::__q_0bc74fd3b34801fe + 1"),
            "quantity + 1"
        );
        assert_eq!(user_words("__joint_set (i64)"), "robot (i64)");
        assert_eq!(user_words("__axis_set"), "card");
        assert_eq!(user_words("no names here"), "no names here");
        assert_eq!(user_words("__"), "statement");
    }

    #[test]
    fn huge_numbers_are_written_short() {
        let huge = format!("{:.3} mm", 1e308);
        assert_eq!(
            short_numbers(&format!("the point (-149.090 mm, {huge})")),
            "the point (-149.090 mm, 1e308 mm)"
        );
        assert_eq!(short_numbers(&format!("{:.1}", -2.5e300)), "-2.5e300");
        assert_eq!(
            short_numbers("E0601 at 12345.678 in cycle 3"),
            "E0601 at 12345.678 in cycle 3"
        );
        assert_eq!(short_numbers("µ 123456789012345"), "µ 123456789012345");
        assert_eq!(short_numbers("12345678901234567"), "1.2345678901234568e16");
    }
}
