//! The assignment form of a setting: `card.dda = 10 ms;`,
//! `card.axis(2).gain = 10;`, `robot.joint(2).vmax = 30 deg/s;`,
//! `robot.elbow = up;`, `robot.plane.x = -149.09 mm;`. The same table as
//! the blocks ([`super::settings`]), the same runtime calls, without the
//! block's opening call (so nothing else of the card or robot changes).
//!
//! `card.` or `robot.` starts a setting assignment when the name after the
//! dot is one of the block's settings or the statement has a depth-0 `=`;
//! other uses of the words stay plain Rhai.

use super::settings::{BLOCKS, SettingSpec, ValueShape};
use super::{Motion, MotionKind, Name, Parser, Setting, SettingValue};
use crate::codes;
use crate::diagnostic::Diagnostic;
use crate::span::Span;
use crate::token::{Tok, TokKind};

/// A setting's block example as an assignment: `gain 8;` → `gain = 8;`,
/// `plane x = E;` → `plane.x = E;`, `invert;` → `invert = true;`.
fn assigned(keyword: &str, group: Option<&str>, spec: &SettingSpec) -> String {
    let body = match spec.shape {
        ValueShape::AxisAssign(_) => spec.example.replacen(' ', ".", 1),
        ValueShape::Flag => format!("{} = true;", spec.name),
        _ => spec.example.replacen(' ', " = ", 1),
    };
    match group {
        Some(g) => format!("{keyword}.{g}(2).{body}"),
        None => format!("{keyword}.{body}"),
    }
}

impl<'s> Parser<'s> {
    /// At `card`/`robot`: is this `card.NAME … = …;`, or `card.NAME` with
    /// NAME one of the block's settings (so `card.dda 10 ms;` is told it
    /// misses its `=`)?
    pub(crate) fn assignment_ahead(&self) -> bool {
        let Some(block) = self
            .peek()
            .and_then(|t| BLOCKS.iter().find(|b| b.keyword == self.text(t)))
        else {
            return false;
        };
        let name = match (self.peek_at(1), self.peek_at(2)) {
            (Some(dot), Some(name)) if dot.kind == TokKind::Dot && name.kind == TokKind::Ident => {
                self.text(name)
            }
            _ => return false,
        };
        if block.words().contains(&name) {
            return true;
        }
        let mut depth = 0usize;
        for t in &self.tokens[self.pos..] {
            match t.kind {
                TokKind::LParen | TokKind::LBracket | TokKind::LBrace | TokKind::MapStart => {
                    depth += 1
                }
                TokKind::RParen | TokKind::RBracket => depth = depth.saturating_sub(1),
                TokKind::RBrace if depth == 0 => return false,
                TokKind::RBrace => depth -= 1,
                TokKind::Semi if depth == 0 => return false,
                TokKind::Eq if depth == 0 => return true,
                _ => {}
            }
        }
        false
    }

    /// The whole assignment from `start`; diagnosed and skipped on error.
    pub(crate) fn setting_assignment(&mut self, start: usize) -> Result<Motion, ()> {
        let kw = self.bump();
        let keyword = Name {
            text: self.text(kw).to_string(),
            span: kw.span,
        };
        let block = BLOCKS
            .iter()
            .find(|b| b.keyword == keyword.text)
            .expect("shape checked robot/card");
        self.bump(); // `.`
        let word = self.bump(); // a name: shape checked
        let w = self.text(word);
        let (spec, group) = if let Some(g) = block.group(w) {
            let typical = g.setting("gain").unwrap_or(&g.settings[0]);
            let example = assigned(block.keyword, Some(g.name), typical);
            let index = self.assignment_index(g.name, &example)?;
            self.assignment_token(TokKind::Dot, "`.` and a setting", &example)?;
            let Some(t) = self.peek().filter(|t| t.kind == TokKind::Ident) else {
                self.assignment_error("a setting", &example);
                return Err(());
            };
            let Some(s) = g.setting(self.text(t)) else {
                let names: Vec<&str> = g.settings.iter().map(|s| s.name).collect();
                let what = format!("{} {}", g.name, self.text(index));
                self.unknown_setting(t, &what, &names, None);
                return Err(());
            };
            let group = Name {
                text: w.to_string(),
                span: word.span,
            };
            (s, Some((group, index)))
        } else if let Some(s) = block.setting(w) {
            (s, None)
        } else {
            let elsewhere = block.group_having(w).map(|g| g.name);
            self.unknown_setting(word, block.keyword, &block.words(), elsewhere);
            return Err(());
        };
        let n = if group.is_some() { self.bump() } else { word };
        let name = Name {
            text: self.text(n).to_string(),
            span: n.span,
        };
        let example = assigned(block.keyword, group.as_ref().map(|_| w), spec);
        let mut key = spec.name.to_string();
        if let ValueShape::AxisAssign(axes) = spec.shape {
            self.assignment_token(TokKind::Dot, "`.` and an axis", &example)?;
            let axis = self.setting_word(spec, n, axes)?;
            key = format!("{}_{}", spec.name, axis.text);
        }
        self.assignment_token(TokKind::Eq, "`=`", &example)?;
        let value = match spec.shape {
            ValueShape::Word(words) => SettingValue::Word(self.setting_word(spec, n, words)?),
            // a flag takes `true` or `false` here
            _ => self.setting_expr(spec, n)?,
        };
        let end = self.prev_end();
        let semi = self.end_of_statement(spec.name)?;
        let span = Span::new(start, end);
        let setting = Box::new(Setting {
            key,
            name,
            value,
            group,
            span,
            semi,
        });
        Ok(Motion {
            kind: MotionKind::Assign { keyword, setting },
            span,
            semi,
        })
    }

    /// `(2)` or `[2]` after a group name: the number's token.
    fn assignment_index(&mut self, group: &str, example: &str) -> Result<Tok, ()> {
        let close = match self.peek().map(|t| t.kind) {
            Some(TokKind::LParen) => TokKind::RParen,
            Some(TokKind::LBracket) => TokKind::RBracket,
            _ => {
                let what = format!("the {group} number in parentheses, `{group}(N)`,");
                self.assignment_error(&what, example);
                return Err(());
            }
        };
        self.bump();
        let Some(index) = self.eat(TokKind::Int) else {
            self.assignment_error(&format!("the {group} number"), example);
            return Err(());
        };
        let want = if close == TokKind::RParen {
            "`)`"
        } else {
            "`]`"
        };
        self.assignment_token(close, want, example)?;
        Ok(index)
    }

    fn assignment_token(&mut self, kind: TokKind, what: &str, example: &str) -> Result<Tok, ()> {
        self.eat(kind)
            .ok_or_else(|| self.assignment_error(what, example))
    }

    /// E0216 at the current token, then skips the statement.
    fn assignment_error(&mut self, what: &str, example: &str) {
        let found = self.found();
        self.error(Diagnostic::new(
            &codes::SETTING_ASSIGNMENT,
            self.here(),
            &[what, &found, example],
        ));
        self.recover();
    }
}
