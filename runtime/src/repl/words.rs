//! What the REPL completes: the words of the language where they make
//! sense, pmo's functions, the REPL's commands and the session's names.
//!
//! Inside a `robot`/`card` block only its settings are offered (inside
//! `joint N { }` / `axis N { }` only that group's); after a number, only
//! units; at the start of a `:` line, only commands. The fixed words are
//! gathered once (the engine's function list costs a walk of its module),
//! so a keystroke only filters sorted lists.

use pmo_lang::lexer::lex;
use pmo_lang::parser::settings::{BLOCKS, BlockSpec};
use pmo_lang::token::{KEYWORDS, TokKind};

use super::commands::COMMANDS;
use super::names::Names;
use crate::engine::{PROFILES, PmoEngine};

/// Words of the motion statements besides the statement words.
const MOTION_WORDS: &[&str] = &[
    "to", "radius", "center", "via", "cw", "ccw", "clamp", "blend", "max", "start", "end",
];

/// The fixed words, sorted and without repeats.
#[derive(Debug, Clone)]
pub struct Words {
    general: Vec<String>,
    units: Vec<String>,
    commands: Vec<String>,
}

/// Where in the text the word being completed stands.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Place {
    Command,
    Unit,
    Block(&'static BlockSpec),
    Group(&'static BlockSpec, &'static str),
    Anywhere,
}

impl Words {
    pub fn new(engine: &PmoEngine) -> Self {
        let functions = engine
            .api()
            .gen_fn_signatures_with_mapper(Into::into)
            .filter_map(|sig| sig.split('(').next().map(str::to_string))
            .filter(|name| is_word(name) && !name.starts_with("__") && !name.contains('$'));
        let mut general: Vec<String> = pmo_lang::parser::STATEMENT_WORDS
            .iter()
            .chain(MOTION_WORDS)
            .chain(PROFILES)
            .chain(KEYWORDS.iter().take_while(|&&k| k != "use"))
            .map(|w| w.to_string())
            .chain(functions)
            .collect();
        general.sort();
        general.dedup();
        let mut units: Vec<String> = pmo_stdlib::units::UNIT_NAMES
            .iter()
            .map(|u| u.to_string())
            .chain(["mm/s", "rad/s", "rad/s^2", "deg/s", "deg/s^2", "mm/s^2"].map(String::from))
            .collect();
        units.sort();
        units.dedup();
        Words {
            general,
            units,
            commands: COMMANDS.iter().map(|c| format!(":{}", c.name)).collect(),
        }
    }

    /// Whether `word` is one of the units offered.
    pub fn is_unit(&self, word: &str) -> bool {
        self.units
            .binary_search_by(|u| u.as_str().cmp(word))
            .is_ok()
    }

    /// The start of the word before `pos` in `text` and the words it may complete to.
    pub fn complete(&self, text: &str, pos: usize, names: &Names) -> (usize, Vec<String>) {
        let pos = floor_char_boundary(text, pos);
        let before = &text[..pos];
        let start = before
            .char_indices()
            .rev()
            .take_while(|&(_, c)| is_word_char(c) || matches!(c, ':' | '/' | '^'))
            .last()
            .map_or(pos, |(i, _)| i);
        // `500m`: the number is not part of the word, the unit is.
        let start = start
            + before[start..]
                .find(|c: char| !c.is_ascii_digit() && c != '.')
                .unwrap_or(pos - start);
        let start = match place(before, start) {
            Place::Unit | Place::Command => start,
            // Only a unit or a command goes on past `:`, `/`, `^`.
            _ => before[start..]
                .rfind(|c: char| !is_word_char(c))
                .map_or(start, |i| start + i + 1),
        };
        let prefix = &before[start..];
        let matching = |words: &mut dyn Iterator<Item = &str>| -> Vec<String> {
            words
                .filter(|w| w.starts_with(prefix) && *w != prefix)
                .map(str::to_string)
                .collect()
        };
        let found = match place(before, start) {
            Place::Command => matching(&mut self.commands.iter().map(String::as_str)),
            Place::Unit => matching(&mut self.units.iter().map(String::as_str)),
            Place::Block(b) => matching(&mut b.words().into_iter()),
            Place::Group(b, g) => match b.group(g) {
                Some(g) => matching(&mut g.settings.iter().map(|s| s.name)),
                None => Vec::new(),
            },
            Place::Anywhere => {
                let mut all = matching(&mut self.general.iter().map(String::as_str));
                all.extend(matching(&mut names.iter()));
                all.sort();
                all.dedup();
                all
            }
        };
        (start, found)
    }
}

/// What may be written at `start`, the start of the word in `before`.
fn place(before: &str, start: usize) -> Place {
    let head = &before[..start];
    if head.trim().is_empty() && before[start..].starts_with(':') {
        return Place::Command;
    }
    if head.ends_with(|c: char| c.is_ascii_digit())
        || head.trim_end().ends_with(|c: char| c.is_ascii_digit()) && head.ends_with(' ')
    {
        return Place::Unit;
    }
    block_at(head)
}

/// The settings block (and group) that the end of `head` is inside.
fn block_at(head: &str) -> Place {
    let tokens: Vec<_> = lex(head)
        .tokens
        .into_iter()
        .filter(|t| !t.is_trivia())
        .collect();
    // One entry per open `{`: the word two tokens before it (`card pcl832 {`, `axis 2 {`).
    let mut open: Vec<Option<&str>> = Vec::new();
    for (i, t) in tokens.iter().enumerate() {
        match t.kind {
            TokKind::LBrace | TokKind::MapStart => {
                open.push(i.checked_sub(2).map(|j| tokens[j].text(head)))
            }
            TokKind::RBrace => {
                open.pop();
            }
            _ => {}
        }
    }
    let block = |word: Option<&str>| BLOCKS.iter().find(|b| Some(b.keyword) == word);
    match open.as_slice() {
        [.., outer, inner] if block(*outer).is_some() => {
            let b = block(*outer).expect("checked");
            match inner.and_then(|g| b.group(g)) {
                Some(g) => Place::Group(b, g.name),
                None => Place::Anywhere,
            }
        }
        [.., inner] => block(*inner).map_or(Place::Anywhere, Place::Block),
        [] => Place::Anywhere,
    }
}

fn is_word_char(c: char) -> bool {
    c.is_alphanumeric() || c == '_'
}

fn is_word(s: &str) -> bool {
    s.chars()
        .next()
        .is_some_and(|c| c.is_alphabetic() || c == '_')
        && s.chars().all(is_word_char)
}

/// The largest char boundary at or below `pos` (an editor's cursor is one, a test's may not be).
fn floor_char_boundary(text: &str, pos: usize) -> usize {
    let mut p = pos.min(text.len());
    while !text.is_char_boundary(p) {
        p -= 1;
    }
    p
}

#[cfg(test)]
mod tests {
    use super::*;

    fn complete(text: &str) -> Vec<String> {
        let engine = PmoEngine::new();
        let words = Words::new(&engine);
        let mut session = crate::session::Session::new(&engine);
        session
            .run("let pitch = 8 mm; path weld { from (300 mm, 300 mm); line to (400 mm, 300 mm); }")
            .unwrap();
        words.complete(text, text.len(), &Names::of(&session)).1
    }

    #[test]
    fn statements_profiles_functions_and_names() {
        assert_eq!(complete("go"), ["goto"]);
        assert!(complete("move weld time").contains(&"time_optimal".to_string()));
        assert!(complete("let a = sq").contains(&"sqrt".to_string()));
        assert_eq!(complete("move we"), ["weld"]);
        assert_eq!(complete("let q = pit"), ["pitch"]);
    }

    #[test]
    fn settings_per_block_and_group() {
        assert_eq!(complete("card pcl832 { dd"), ["dda"]);
        assert_eq!(complete("card pcl832 {\n axis 2 { ga"), ["gain"]);
        assert_eq!(complete("robot puma560 { joint 2 { vm"), ["vmax"]);
        // joint's settings are not card's
        assert!(complete("card pcl832 { vm").is_empty());
        assert_eq!(complete("card pcl832 { axis 2 { gain 8; } dd"), ["dda"]);
    }

    #[test]
    fn units_after_numbers_and_commands_at_line_start() {
        let after_number = complete("wait 500 m");
        assert!(after_number.contains(&"ms".to_string()), "{after_number:?}");
        assert!(after_number.iter().all(|u| u.starts_with('m')));
        assert!(complete("let v = 5 mm/").contains(&"mm/s".to_string()));
        assert!(complete("wait 500m").contains(&"ms".to_string()));
        assert_eq!(complete(":st"), [":status"]);
        assert_eq!(complete(":p"), [":plot", ":program"]);
    }

    proptest::proptest! {
        #[test]
        fn never_panics(text in "\\PC{0,40}", pos in 0usize..50) {
            let words = Words::new(&PmoEngine::new());
            let (start, found) = words.complete(&text, pos, &Names::default());
            proptest::prop_assert!(start <= pos.min(text.len()));
            proptest::prop_assert!(found.iter().all(|w| !w.is_empty()));
        }
    }
}
