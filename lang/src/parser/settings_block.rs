//! `robot NAME { … }` and `card NAME { … }`, read against the settings
//! table in [`super::settings`].

use super::settings::{BLOCKS, BlockSpec, SettingSpec, ValueShape};
use super::{Ctx, Name, Parser, Setting, SettingValue, SettingsBlock};
use crate::codes;
use crate::diagnostic::Diagnostic;
use crate::lexer::lex;
use crate::span::Span;
use crate::suggest;
use crate::token::{Tok, TokKind};
use crate::units;
use std::collections::HashMap;

/// Settings are plain values: no motion statements inside them.
const VALUE_CTX: Ctx = Ctx {
    in_path: false,
    top: false,
};

impl<'s> Parser<'s> {
    pub(crate) fn settings_block(&mut self) -> Result<SettingsBlock, ()> {
        let kw = self.bump();
        let keyword = Name {
            text: self.text(kw).to_string(),
            span: kw.span,
        };
        let spec = BLOCKS
            .iter()
            .find(|b| b.keyword == keyword.text)
            .expect("shape checked robot/card");
        let n = self.bump();
        let name = Name {
            text: self.text(n).to_string(),
            span: n.span,
        };
        let open = self.bump();
        let mut settings = Vec::new();
        let mut seen = HashMap::new();
        let close = loop {
            match self.peek() {
                None => {
                    self.error(Diagnostic::new(
                        &codes::UNCLOSED_DELIMITER,
                        open.span,
                        &["{", "}"],
                    ));
                    break None;
                }
                Some(t) if t.kind == TokKind::RBrace => break Some(self.bump()),
                Some(t) if t.kind == TokKind::Semi => {
                    self.bump();
                }
                Some(_) => self.block_statement(spec, &mut settings, &mut seen),
            }
        };
        Ok(SettingsBlock {
            keyword,
            name,
            settings,
            open,
            close,
        })
    }

    /// One statement of a settings block: a setting or a group.
    fn block_statement(
        &mut self,
        spec: &BlockSpec,
        out: &mut Vec<Setting>,
        seen: &mut HashMap<(String, String), Span>,
    ) {
        let t = self.peek().expect("caller checked");
        let word = self.text(t);
        if t.kind == TokKind::Ident {
            if let Some(s) = spec.setting(word) {
                if let Ok(setting) = self.setting(s, None) {
                    self.note(seen, &setting);
                    out.push(setting);
                }
                return;
            }
            if let Some(g) = spec.group(word) {
                let gname = self.bump();
                let group = Name {
                    text: self.text(gname).to_string(),
                    span: gname.span,
                };
                let Some(index) = self.eat(TokKind::Int) else {
                    let found = self.found();
                    self.error(Diagnostic::new(
                        &codes::INDEX_LITERAL,
                        self.here(),
                        &[&group.text, &found],
                    ));
                    self.recover();
                    return;
                };
                let Some(open) = self.eat(TokKind::LBrace) else {
                    let found = self.found();
                    self.error(Diagnostic::new(
                        &codes::EXPECTED,
                        self.here(),
                        &[
                            "`{`",
                            &found,
                            &format!(
                                "a {} is set in a block: `{} {} {{ ... }}`",
                                group.text,
                                group.text,
                                self.text(index)
                            ),
                        ],
                    ));
                    self.recover();
                    return;
                };
                loop {
                    let Some(t) = self.peek() else {
                        self.error(Diagnostic::new(
                            &codes::UNCLOSED_DELIMITER,
                            open.span,
                            &["{", "}"],
                        ));
                        return;
                    };
                    match t.kind {
                        TokKind::RBrace => {
                            self.bump();
                            return;
                        }
                        TokKind::Semi => {
                            self.bump();
                        }
                        _ => {
                            let w = self.text(t);
                            match g.setting(w).filter(|_| t.kind == TokKind::Ident) {
                                Some(s) => {
                                    if let Ok(setting) =
                                        self.setting(s, Some((group.clone(), index)))
                                    {
                                        self.note(seen, &setting);
                                        out.push(setting);
                                    }
                                }
                                None => {
                                    let names: Vec<&str> =
                                        g.settings.iter().map(|s| s.name).collect();
                                    let what = format!("{} {}", g.name, self.text(index));
                                    self.unknown_setting(t, &what, &names, None);
                                }
                            }
                        }
                    }
                }
            }
        }
        let names = spec.words();
        let elsewhere = spec.group_having(word);
        self.unknown_setting(t, spec.keyword, &names, elsewhere.map(|g| g.name));
    }

    pub(super) fn unknown_setting(
        &mut self,
        t: Tok,
        block: &str,
        names: &[&str],
        group: Option<&str>,
    ) {
        let word = self.text(t);
        let help = match (suggest::did_you_mean(word, names), group) {
            (Some(s), _) => format!("did you mean `{s}`?"),
            (None, Some(g)) => format!("`{word}` is set per {g}: `{g} N {{ {word} ...; }}`"),
            (None, None) => format!(
                "the settings of `{block}` are {}",
                suggest::quoted_list(names)
            ),
        };
        self.error(Diagnostic::new(
            &codes::UNKNOWN_SETTING,
            t.span,
            &[word, block, &help],
        ));
        self.recover();
    }

    fn note(&mut self, seen: &mut HashMap<(String, String), Span>, s: &Setting) {
        let index = s
            .group
            .as_ref()
            .map(|(g, i)| format!("{} {}", g.text, self.text(*i)));
        let key = (index.unwrap_or_default(), s.key.clone());
        if let Some(first) = seen.get(&key) {
            let d = Diagnostic::new(&codes::DUPLICATE_SETTING, s.name.span, &[&s.name.text])
                .with_label(*first, "first set here");
            self.error(d);
        } else {
            seen.insert(key, s.name.span);
        }
    }

    /// `NAME VALUE;` per the setting's shape.
    fn setting(&mut self, spec: &SettingSpec, group: Option<(Name, Tok)>) -> Result<Setting, ()> {
        let n = self.bump();
        let name = Name {
            text: self.text(n).to_string(),
            span: n.span,
        };
        let mut key = spec.name.to_string();
        let value = match spec.shape {
            ValueShape::Expr => self.setting_expr(spec, n)?,
            ValueShape::Flag => {
                if !(self.at(TokKind::Semi) || self.at(TokKind::RBrace) || self.peek().is_none()) {
                    self.error(Diagnostic::new(
                        &codes::SETTING_TAKES_NO_VALUE,
                        self.here(),
                        &[spec.name],
                    ));
                    self.recover();
                    return Err(());
                }
                SettingValue::Flag
            }
            ValueShape::Word(words) => SettingValue::Word(self.setting_word(spec, n, words)?),
            ValueShape::AxisAssign(axes) => {
                let axis = self.setting_word(spec, n, axes)?;
                if self.eat(TokKind::Eq).is_none() {
                    let found = self.found();
                    self.error(Diagnostic::new(
                        &codes::EXPECTED,
                        self.here(),
                        &["`=`", &found, &format!("for example `{}`", spec.example)],
                    ));
                    self.recover();
                    return Err(());
                }
                key = format!("{}_{}", spec.name, axis.text);
                self.setting_expr(spec, n)?
            }
        };
        let end = self.prev_end();
        let semi = self.end_of_statement(spec.name)?;
        Ok(Setting {
            key,
            name,
            value,
            group,
            span: Span::new(n.span.start, end),
            semi,
        })
    }

    pub(super) fn setting_expr(&mut self, spec: &SettingSpec, n: Tok) -> Result<SettingValue, ()> {
        let code = self.code(VALUE_CTX, &|_| false);
        if code.is_empty() {
            self.error(
                Diagnostic::new(&codes::EMPTY_VALUE, self.here(), &[spec.name, spec.example])
                    .with_label(n.span, "this setting"),
            );
            self.recover();
            return Err(());
        }
        if self.no_adjacent_operands(&code, n).is_err() {
            self.recover();
            return Err(());
        }
        if let Some(dim) = example_dimension(spec) {
            self.expect_dimension(&code, dim);
        }
        Ok(SettingValue::Expr(code))
    }

    pub(super) fn setting_word(
        &mut self,
        spec: &SettingSpec,
        n: Tok,
        words: &[&str],
    ) -> Result<Name, ()> {
        match self.peek() {
            Some(t) if t.kind == TokKind::Ident && words.contains(&self.text(t)) => {
                self.bump();
                Ok(Name {
                    text: self.text(t).to_string(),
                    span: t.span,
                })
            }
            Some(t) if !matches!(t.kind, TokKind::Semi | TokKind::RBrace) => {
                let w = self.text(t);
                let help = match suggest::did_you_mean(w, words) {
                    Some(s) => format!("did you mean `{s}`?"),
                    None => format!("for example `{}`", spec.example),
                };
                let list = suggest::quoted_list(words);
                self.error(Diagnostic::new(
                    &codes::BAD_SETTING_VALUE,
                    t.span,
                    &[w, spec.name, &list, &help],
                ));
                self.recover();
                Err(())
            }
            _ => {
                self.error(
                    Diagnostic::new(&codes::EMPTY_VALUE, self.here(), &[spec.name, spec.example])
                        .with_label(n.span, "this setting"),
                );
                self.recover();
                Err(())
            }
        }
    }
}

/// The dimension of a setting, read from the quantity in its example
/// (`dda 15 ms;` → a time); `None` for settings without units.
fn example_dimension(spec: &SettingSpec) -> Option<pmo_stdlib::units::Dim> {
    let example = spec.example;
    lex(example)
        .tokens
        .iter()
        .find(|t| t.kind == TokKind::Quantity)
        .and_then(|t| units::dimension(t.unit.text(example)))
}
