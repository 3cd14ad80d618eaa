//! Generated names in the user's words. Rhai's own messages about the
//! generated code name its functions (`function call '__line'`); no message
//! may show a name the user never wrote, so every `__name` in a message
//! taken from Rhai becomes the statement it stands for.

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
    ("__segment_path", "line to"),
    ("__arc_radius", "arc"),
    ("__arc_center", "arc"),
    ("__arc_via", "arc"),
    ("__move", "move"),
    ("__goto", "goto"),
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
}
