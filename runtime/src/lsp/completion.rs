//! Completion: the REPL's words (statements, the settings of the block the
//! cursor is in, units after a number, profiles, pmo's functions) and the
//! names the document defines before the cursor (functions anywhere).

use lsp_types::{CompletionItem, CompletionItemKind, CompletionTextEdit, Range, TextEdit};
use pmo_lang::outline::{SymbolKind, flatten};

use super::document::{Document, Encoding};
use crate::repl::{Names, Words};

pub fn complete(
    words: &Words,
    doc: &Document,
    offset: usize,
    enc: Encoding,
) -> Vec<CompletionItem> {
    let defined: Vec<(String, SymbolKind)> = flatten(doc.outline())
        .into_iter()
        .filter(|s| {
            s.kind.is_named_value() && (s.kind == SymbolKind::Function || s.name_span.end < offset)
        })
        .map(|s| (s.name.clone(), s.kind))
        .collect();
    let names = Names::from_list(defined.iter().map(|(n, _)| n.clone()).collect::<Vec<_>>());
    let (start, found) = words.complete(&doc.text, offset, &names);
    let range = Range::new(doc.position(start, enc), doc.position(offset, enc));
    found
        .into_iter()
        .map(|label| {
            let kind = match defined.iter().find(|(n, _)| *n == label).map(|d| d.1) {
                Some(SymbolKind::Function) => CompletionItemKind::FUNCTION,
                Some(SymbolKind::Path) => CompletionItemKind::STRUCT,
                Some(SymbolKind::Constant) => CompletionItemKind::CONSTANT,
                Some(_) => CompletionItemKind::VARIABLE,
                None if words.is_unit(&label) => CompletionItemKind::UNIT,
                None => CompletionItemKind::KEYWORD,
            };
            CompletionItem {
                text_edit: Some(CompletionTextEdit::Edit(TextEdit::new(
                    range,
                    label.clone(),
                ))),
                label,
                kind: Some(kind),
                ..CompletionItem::default()
            }
        })
        .collect()
}
