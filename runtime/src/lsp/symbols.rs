//! Document symbols (the outline: robot, card, paths, moves, functions,
//! variables) and go to definition, from lang's [`pmo_lang::outline`].

use lsp_types::{DocumentSymbol, Location, SymbolKind as Kind, Uri};
use pmo_lang::outline::{Symbol, SymbolKind, definition_in};
use pmo_lang::token::TokKind;

use super::document::{Document, Encoding};

/// The outline of `doc`, nested as written.
pub fn document_symbols(doc: &Document, enc: Encoding) -> Vec<DocumentSymbol> {
    doc.outline().iter().map(|s| symbol(s, doc, enc)).collect()
}

#[allow(deprecated)] // `deprecated` is a field every DocumentSymbol must fill.
fn symbol(s: &Symbol, doc: &Document, enc: Encoding) -> DocumentSymbol {
    let (kind, detail) = match s.kind {
        SymbolKind::Robot => (Kind::OBJECT, "robot"),
        SymbolKind::Card => (Kind::OBJECT, "card"),
        SymbolKind::Path => (Kind::STRUCT, "path"),
        SymbolKind::Motion => (Kind::EVENT, "motion"),
        SymbolKind::Function => (Kind::FUNCTION, "fn"),
        SymbolKind::Variable => (Kind::VARIABLE, "let"),
        SymbolKind::Constant => (Kind::CONSTANT, "const"),
    };
    let children: Vec<DocumentSymbol> = s.children.iter().map(|c| symbol(c, doc, enc)).collect();
    DocumentSymbol {
        name: if s.name.is_empty() {
            "?".into()
        } else {
            s.name.clone()
        },
        detail: Some(detail.into()),
        kind,
        tags: None,
        deprecated: None,
        range: doc.range(s.span, enc),
        selection_range: doc.range(s.name_span, enc),
        children: (!children.is_empty()).then_some(children),
    }
}

/// Where the path, function or variable named at `offset` was defined.
pub fn goto_definition(
    uri: &Uri,
    doc: &Document,
    offset: usize,
    enc: Encoding,
) -> Option<Location> {
    let name = doc
        .tokens()
        .iter()
        .find(|t| t.kind == TokKind::Ident && t.span.start <= offset && offset <= t.span.end)?;
    definition_in(doc.outline(), name.text(&doc.text), offset)
        .map(|span| Location::new(uri.clone(), doc.range(span, enc)))
}
