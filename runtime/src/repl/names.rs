//! The names a session has defined (variables, constants, functions,
//! paths), for completion.
//!
//! Read from the text of the entries that ran, by the lexer: `let NAME`,
//! `const NAME`, `fn NAME`, and a `path NAME {` statement. A failed entry
//! leaves the session as it was, so only entries that ran are noted.
//! (The session's scope is private; `Session` could list its names exactly.)

use std::collections::BTreeSet;

use pmo_lang::lexer::lex;
use pmo_lang::token::TokKind;

#[derive(Debug, Default, Clone)]
pub struct Names {
    names: BTreeSet<String>,
}

impl Names {
    /// Notes the names `text` (an entry that ran) defines.
    pub fn note(&mut self, text: &str) {
        let tokens: Vec<_> = lex(text)
            .tokens
            .into_iter()
            .filter(|t| !t.is_trivia())
            .collect();
        for pair in tokens.windows(2) {
            let (word, name) = (pair[0].text(text), pair[1]);
            if name.kind == TokKind::Ident && matches!(word, "let" | "const" | "fn" | "path") {
                self.names.insert(name.text(text).to_string());
            }
        }
    }

    pub fn clear(&mut self) {
        self.names.clear();
    }

    pub fn iter(&self) -> impl Iterator<Item = &str> {
        self.names.iter().map(String::as_str)
    }
}

#[cfg(test)]
mod tests {
    use super::Names;

    #[test]
    fn definitions_are_noted() {
        let mut n = Names::default();
        n.note("let pitch = 8 mm; const K = 2;\nfn zigzag(n, w) { n }\npath weld { from (1 mm, 2 mm); }");
        n.note("// let hidden = 1;\nlet s = \"let quoted = 2\";");
        let names: Vec<&str> = n.iter().collect();
        assert_eq!(names, ["K", "pitch", "s", "weld", "zigzag"]);
    }
}
