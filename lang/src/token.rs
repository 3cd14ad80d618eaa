//! The token kinds of the `.pmo` surface: Rhai's tokens plus quantities.
//!
//! [`RawKind`] is what logos recognises; the lexer ([`crate::lexer`]) then
//! folds a number and the unit written after it into one [`TokKind::Quantity`]
//! and turns logos' error cases into diagnostics.

use crate::span::Span;
use logos::Logos;

/// One token of the user's source, with its byte span.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Tok {
    pub kind: TokKind,
    pub span: Span,
    /// For [`TokKind::Quantity`]: the span of the unit text (`rad/s^2`);
    /// otherwise empty.
    pub unit: Span,
}

impl Tok {
    pub fn text(self, source: &str) -> &str {
        self.span.text(source)
    }

    /// Comments: kept for highlighting, skipped by the parser.
    pub fn is_trivia(self) -> bool {
        matches!(self.kind, TokKind::LineComment | TokKind::BlockComment)
    }
}

/// What a token is, after the lexer's second pass.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
pub enum TokKind {
    LineComment,
    BlockComment,
    Int,
    /// `0x..`, `0o..`, `0b..`
    RadixInt,
    Float,
    /// A number with a unit: `15 ms`, `300mm`, `1 rad/s^2`.
    Quantity,
    Str,
    /// Backtick string, possibly with `${..}` interpolation (passed through whole).
    Template,
    Char,
    Ident,
    /// A Rhai keyword (`let`, `fn`, `in`, ...). Never a unit, never a motion word.
    Keyword,
    LParen,
    RParen,
    LBracket,
    RBracket,
    LBrace,
    RBrace,
    /// `#{`, an object map literal.
    MapStart,
    Comma,
    Semi,
    Colon,
    DoubleColon,
    Dot,
    /// `?.`
    QuestionDot,
    Pipe,
    Minus,
    Star,
    Slash,
    Caret,
    /// `=`
    Eq,
    /// `+=`, `-=`, ... (compound assignment)
    AssignOp,
    /// Every other operator, passed through as is.
    Op,
    /// Anything the lexer could not make sense of (already diagnosed).
    Error,
}

impl TokKind {
    /// A literal or a name: a whole operand in one token.
    pub fn is_atom(self) -> bool {
        matches!(
            self,
            TokKind::Int
                | TokKind::RadixInt
                | TokKind::Float
                | TokKind::Quantity
                | TokKind::Str
                | TokKind::Template
                | TokKind::Char
                | TokKind::Ident
        )
    }

    /// Tokens after which a `-` is binary and a `(` is a call: the end of an operand.
    pub fn ends_operand(self) -> bool {
        self.is_atom() || matches!(self, TokKind::RParen | TokKind::RBracket)
    }
}

/// Rhai's keywords (and reserved words): never units, never motion words.
pub const KEYWORDS: &[&str] = &[
    "true",
    "false",
    "let",
    "const",
    "if",
    "else",
    "switch",
    "do",
    "while",
    "until",
    "loop",
    "for",
    "in",
    "fn",
    "private",
    "return",
    "throw",
    "try",
    "catch",
    "import",
    "export",
    "as",
    "break",
    "continue",
    "this",
    "global",
    // Rhai's reserved words
    "use",
    "case",
    "async",
    "public",
    "package",
    "super",
    "var",
    "protected",
    "spawn",
    "shared",
    "is",
    "sync",
    "static",
    "default",
    "thread",
    "yield",
    "new",
    "match",
    "await",
    "null",
    "with",
    "void",
    "nil",
    "module",
];

pub fn is_keyword(word: &str) -> bool {
    KEYWORDS.contains(&word)
}

/// What logos sees. Strings and comments are scanned by callbacks so that an
/// unterminated one becomes a token we can diagnose instead of an error soup.
#[derive(Logos, Debug, Clone, Copy, PartialEq, Eq)]
#[logos(skip r"[ \t\r\n\f\u{feff}]+")]
pub enum RawKind {
    #[regex(r"//[^\n]*", allow_greedy = true)]
    LineComment,
    /// `/*`: the callback scans (nested) to the matching `*/`.
    #[token("/*", block_comment)]
    BlockComment(Terminated),
    #[regex(r"[0-9][0-9_]*")]
    Int,
    #[regex(r"0[xX][0-9a-fA-F_]+|0[oO][0-7_]+|0[bB][01_]+")]
    RadixInt,
    #[regex(r"[0-9][0-9_]*\.[0-9][0-9_]*([eE][+-]?[0-9]+)?|[0-9][0-9_]*[eE][+-]?[0-9]+")]
    Float,
    #[token("\"", quoted_string)]
    Str(Terminated),
    #[token("`", template_string)]
    Template(Terminated),
    #[regex(r##"#+""##, raw_string)]
    RawStr(Terminated),
    #[regex(r"'([^'\\\n]|\\[^\n]|\\u\{[0-9a-fA-F]+\})'", priority = 10)]
    Char,
    /// `''`, `'abc'`, or a `'` never closed on its line.
    #[regex(r"'[^'\n]*'?", priority = 1)]
    BadChar,
    #[regex(r"[A-Za-z_][A-Za-z0-9_]*")]
    Ident,
    #[token("(")]
    LParen,
    #[token(")")]
    RParen,
    #[token("[")]
    LBracket,
    #[token("]")]
    RBracket,
    #[token("{")]
    LBrace,
    #[token("}")]
    RBrace,
    #[token("#{")]
    MapStart,
    #[token(",")]
    Comma,
    #[token(";")]
    Semi,
    #[token(":")]
    Colon,
    #[token("::")]
    DoubleColon,
    #[token(".")]
    Dot,
    #[token("?.")]
    QuestionDot,
    #[token("|")]
    Pipe,
    #[token("-")]
    Minus,
    #[token("*")]
    Star,
    #[token("/")]
    Slash,
    #[token("^")]
    Caret,
    #[token("=")]
    Eq,
    #[token("+=")]
    #[token("-=")]
    #[token("*=")]
    #[token("/=")]
    #[token("%=")]
    #[token("**=")]
    #[token("<<=")]
    #[token(">>=")]
    #[token("&=")]
    #[token("|=")]
    #[token("^=")]
    #[token("??=")]
    AssignOp,
    #[token("+")]
    #[token("%")]
    #[token("**")]
    #[token("<<")]
    #[token(">>")]
    #[token("&")]
    #[token("&&")]
    #[token("||")]
    #[token("!")]
    #[token("==")]
    #[token("!=")]
    #[token("<")]
    #[token("<=")]
    #[token(">")]
    #[token(">=")]
    #[token("??")]
    #[token("..")]
    #[token("..=")]
    #[token("=>")]
    #[token("->")]
    #[token("?[")]
    #[token("?")]
    #[token("@")]
    #[token("$")]
    #[token("~")]
    #[token("...")]
    #[token("===")]
    #[token("!==")]
    #[token("++")]
    #[token("--")]
    #[token(":=")]
    #[token("<-")]
    #[token("|>")]
    #[token("<|")]
    #[token("#")]
    #[token("!.")]
    Op,
    /// Any other single char (whole chars, so spans stay on char boundaries).
    #[regex(r".", priority = 0)]
    Unknown,
}

/// Whether a string or comment found its closing delimiter.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Terminated {
    Yes,
    No,
}

fn block_comment(lex: &mut logos::Lexer<RawKind>) -> Terminated {
    let rest = lex.remainder().as_bytes();
    let mut depth = 1usize;
    let mut i = 0;
    while i < rest.len() {
        if rest[i..].starts_with(b"*/") {
            depth -= 1;
            i += 2;
            if depth == 0 {
                lex.bump(i);
                return Terminated::Yes;
            }
        } else if rest[i..].starts_with(b"/*") {
            depth += 1;
            i += 2;
        } else {
            i += 1;
        }
    }
    lex.bump(rest.len());
    Terminated::No
}

/// `"..."`: escapes with `\`; a raw newline ends an unterminated string
/// (Rhai strings only continue across lines with a trailing `\`).
fn quoted_string(lex: &mut logos::Lexer<RawKind>) -> Terminated {
    let rest = lex.remainder();
    let mut chars = rest.char_indices();
    while let Some((i, c)) = chars.next() {
        match c {
            '"' => {
                lex.bump(i + 1);
                return Terminated::Yes;
            }
            '\\' => {
                chars.next();
            }
            '\n' => {
                lex.bump(i);
                return Terminated::No;
            }
            _ => {}
        }
    }
    lex.bump(rest.len());
    Terminated::No
}

/// `` `...${expr}...` ``: may span lines; `${ }` nests braces.
fn template_string(lex: &mut logos::Lexer<RawKind>) -> Terminated {
    let rest = lex.remainder();
    let mut chars = rest.char_indices().peekable();
    let mut depth = 0usize;
    while let Some((i, c)) = chars.next() {
        match c {
            '`' if depth == 0 => {
                lex.bump(i + 1);
                return Terminated::Yes;
            }
            '\\' if depth == 0 => {
                chars.next();
            }
            '$' if chars.peek().map(|p| p.1) == Some('{') => {
                chars.next();
                depth += 1;
            }
            '{' if depth > 0 => depth += 1,
            '}' if depth > 0 => depth -= 1,
            _ => {}
        }
    }
    lex.bump(rest.len());
    Terminated::No
}

/// `#"..."#`, `##"..."##`: ends at a quote followed by as many `#`.
fn raw_string(lex: &mut logos::Lexer<RawKind>) -> Terminated {
    let hashes = lex.slice().len() - 1;
    let closing: String = std::iter::once('"')
        .chain("#".repeat(hashes).chars())
        .collect();
    let rest = lex.remainder();
    match rest.find(&closing) {
        Some(i) => {
            lex.bump(i + closing.len());
            Terminated::Yes
        }
        None => {
            lex.bump(rest.len());
            Terminated::No
        }
    }
}
