//! The editors' grammars cannot drift from `lang`.
//!
//! The VS Code grammar (`editors/vscode/syntaxes/pmo.tmLanguage.json`) is run
//! here by a small TextMate tokenizer (begin/end regions, includes, captures,
//! fancy-regex for Oniguruma's lookaround) and compared with what `lang`
//! itself says about the same text: its parser (where a motion statement
//! starts), its lexer (which words after a number are units) and its
//! highlighter (`pmo_lang::highlight`, what the language server serves as
//! semantic tokens). Every word lang knows is tried in the place it belongs:
//! the statement words ([`STATEMENT_WORDS`]), the words inside motion
//! statements ([`MOTION_WORDS`]: profiles, arc words, `clamp`), every setting,
//! group and word value of every block in [`BLOCKS`] (in the block and in the
//! assignment form `card.axis(2).gain = 16;`), every unit name
//! ([`UNIT_NAMES`]) in every form the lexer folds, and Rhai's keywords. A
//! word added to lang and not to the grammar fails here. The examples, the
//! docs' pmo blocks and the grammar's own test files are compared token by
//! token too.
//!
//! The vim syntax file is checked by its word lists.
//!
//! The grammar's own assertions (scopes at columns) are in
//! `editors/vscode/tests/*.pmo`, run by `npm test` there with the real
//! TextMate engine.

use fancy_regex::Regex;
use pmo_lang::TokenClass;
use pmo_lang::highlight::MOTION_WORDS;
use pmo_lang::lexer::{MOTION_WORDS_AFTER_NUMBER, lex};
use pmo_lang::parser::settings::{BLOCKS, SettingSpec, ValueShape};
use pmo_lang::parser::{Ast, Item, MotionKind, Piece, STATEMENT_WORDS, VALUES_AT_HAND};
use pmo_lang::token::{KEYWORDS, TokKind};
use pmo_stdlib::units::UNIT_NAMES;
use serde_json::Value;
use std::collections::{BTreeSet, HashMap};
use std::path::{Path, PathBuf};
use std::sync::OnceLock;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn read(rel: &str) -> String {
    std::fs::read_to_string(root().join(rel)).unwrap_or_else(|e| panic!("{rel}: {e}"))
}

// ---------------------------------------------------------------------------
// A TextMate tokenizer, enough for pmo's grammar.

type Captures = Vec<(usize, String)>;

enum Kind {
    Match {
        re: Regex,
        captures: Captures,
    },
    Region {
        begin: Regex,
        begin_captures: Captures,
        end: String,
        end_captures: Captures,
        content_name: Option<String>,
    },
    /// Only `patterns` (or an include): expanded in place.
    Group,
}

struct Rule {
    name: Option<String>,
    kind: Kind,
    patterns: Vec<Ref>,
}

#[derive(Clone)]
enum Ref {
    Rule(usize),
    Include(String),
}

struct Grammar {
    rules: Vec<Rule>,
    root: Vec<Ref>,
    repository: HashMap<String, usize>,
}

struct Frame {
    rule: usize,
    end: Regex,
    /// Scopes of the region's content.
    scopes: Vec<String>,
    /// Scopes of its end match.
    outer: Vec<String>,
}

fn compile(pattern: &str) -> Regex {
    Regex::new(pattern).unwrap_or_else(|e| panic!("grammar regex {pattern:?}: {e}"))
}

fn captures_of(v: &Value) -> Captures {
    let mut out: Captures = v
        .as_object()
        .map(|m| {
            m.iter()
                .filter_map(|(k, c)| Some((k.parse().ok()?, c["name"].as_str()?.to_string())))
                .collect()
        })
        .unwrap_or_default();
    out.sort();
    out
}

impl Grammar {
    fn load() -> &'static Grammar {
        static G: OnceLock<Grammar> = OnceLock::new();
        G.get_or_init(|| {
            let json: Value =
                serde_json::from_str(&read("editors/vscode/syntaxes/pmo.tmLanguage.json"))
                    .expect("the grammar is JSON");
            assert_eq!(json["scopeName"], "source.pmo");
            let mut g = Grammar {
                rules: Vec::new(),
                root: Vec::new(),
                repository: HashMap::new(),
            };
            for (key, rule) in json["repository"].as_object().expect("repository") {
                let i = g.add(rule);
                g.repository.insert(key.clone(), i);
            }
            g.root = g.refs(&json["patterns"]);
            // every include names a repository entry
            for r in g
                .rules
                .iter()
                .flat_map(|r| r.patterns.iter())
                .chain(&g.root)
            {
                if let Ref::Include(k) = r {
                    assert!(
                        g.repository.contains_key(k),
                        "include #{k} is not in the repository"
                    );
                }
            }
            g
        })
    }

    fn refs(&mut self, patterns: &Value) -> Vec<Ref> {
        let list = patterns.as_array().cloned().unwrap_or_default();
        list.iter()
            .map(|p| match p["include"].as_str() {
                Some(inc) => Ref::Include(
                    inc.strip_prefix('#')
                        .unwrap_or_else(|| panic!("include {inc}: only #name is used"))
                        .to_string(),
                ),
                None => Ref::Rule(self.add(p)),
            })
            .collect()
    }

    fn add(&mut self, v: &Value) -> usize {
        let name = v["name"].as_str().map(String::from);
        let kind = if let Some(m) = v["match"].as_str() {
            Kind::Match {
                re: compile(m),
                captures: captures_of(&v["captures"]),
            }
        } else if let Some(b) = v["begin"].as_str() {
            let both = captures_of(&v["captures"]);
            let or_both = |c: Captures| if c.is_empty() { both.clone() } else { c };
            Kind::Region {
                begin: compile(b),
                begin_captures: or_both(captures_of(&v["beginCaptures"])),
                end: v["end"]
                    .as_str()
                    .expect("a begin rule has an end")
                    .to_string(),
                end_captures: or_both(captures_of(&v["endCaptures"])),
                content_name: v["contentName"].as_str().map(String::from),
            }
        } else {
            Kind::Group
        };
        let i = self.rules.len();
        self.rules.push(Rule {
            name,
            kind,
            patterns: Vec::new(),
        });
        let patterns = match v["include"].as_str() {
            Some(_) => self.refs(&Value::Array(vec![v.clone()])),
            None => self.refs(&v["patterns"]),
        };
        self.rules[i].patterns = patterns;
        i
    }

    /// The match and begin rules a list of patterns stands for, in order.
    fn flatten(&self, refs: &[Ref], out: &mut Vec<usize>, seen: &mut BTreeSet<usize>) {
        for r in refs {
            let i = match r {
                Ref::Rule(i) => *i,
                Ref::Include(k) => self.repository[k],
            };
            match self.rules[i].kind {
                Kind::Group => {
                    if seen.insert(i) {
                        self.flatten(&self.rules[i].patterns, out, seen);
                    }
                }
                _ => out.push(i),
            }
        }
    }

    /// The scopes (without `source.pmo`) of every byte of `source`.
    fn tokenize(&self, source: &str) -> Vec<Vec<String>> {
        let mut out: Vec<Vec<String>> = vec![Vec::new(); source.len()];
        let mut stack: Vec<Frame> = Vec::new();
        let mut cache: HashMap<usize, Vec<usize>> = HashMap::new();
        let mut offset = 0;
        for line in source.split('\n') {
            let text = line.strip_suffix('\r').unwrap_or(line);
            let mut pos = 0;
            let mut guard = 0;
            loop {
                guard += 1;
                assert!(guard < 10_000, "the tokenizer loops on {text:?}");
                let base: Vec<String> = stack.last().map(|f| f.scopes.clone()).unwrap_or_default();
                let key = stack.last().map_or(usize::MAX, |f| f.rule);
                let candidates = cache.entry(key).or_insert_with(|| {
                    let refs = match stack.last() {
                        Some(f) => &self.rules[f.rule].patterns,
                        None => &self.root,
                    };
                    let mut v = Vec::new();
                    self.flatten(refs, &mut v, &mut BTreeSet::new());
                    v
                });
                // the earliest match wins; on a tie the end pattern, then the first rule
                let mut best: Option<(usize, Option<usize>, fancy_regex::Captures<'_, str>)> = None;
                if let Some(f) = stack.last()
                    && let Some(c) = f.end.captures_from_pos(text, pos).expect("regex")
                {
                    best = Some((c.get(0).unwrap().start(), None, c));
                }
                for &i in candidates.iter() {
                    let re = match &self.rules[i].kind {
                        Kind::Match { re, .. } => re,
                        Kind::Region { begin, .. } => begin,
                        Kind::Group => unreachable!(),
                    };
                    if let Some(c) = re.captures_from_pos(text, pos).expect("regex") {
                        let start = c.get(0).unwrap().start();
                        if best.as_ref().is_none_or(|b| start < b.0) {
                            best = Some((start, Some(i), c));
                        }
                    }
                }
                let Some((start, which, caps)) = best else {
                    fill(&mut out, offset + pos, offset + text.len(), &base, None);
                    break;
                };
                let end = caps.get(0).unwrap().end();
                fill(&mut out, offset + pos, offset + start, &base, None);
                let put_captures = |out: &mut Vec<Vec<String>>, list: &[(usize, String)]| {
                    for (n, name) in list {
                        if let Some(m) = caps.get(*n) {
                            for b in &mut out[offset + m.start()..offset + m.end()] {
                                b.push(name.clone());
                            }
                        }
                    }
                };
                match which {
                    None => {
                        let f = stack.pop().unwrap();
                        fill(&mut out, offset + start, offset + end, &f.outer, None);
                        if let Kind::Region { end_captures, .. } = &self.rules[f.rule].kind {
                            put_captures(&mut out, end_captures.as_slice());
                        }
                    }
                    Some(i) => {
                        let rule = &self.rules[i];
                        fill(
                            &mut out,
                            offset + start,
                            offset + end,
                            &base,
                            rule.name.as_deref(),
                        );
                        let mut outer = base.clone();
                        outer.extend(rule.name.clone());
                        match &rule.kind {
                            Kind::Match { captures, .. } => {
                                put_captures(&mut out, captures.as_slice())
                            }
                            Kind::Region {
                                begin_captures,
                                end: end_src,
                                content_name,
                                ..
                            } => {
                                put_captures(&mut out, begin_captures.as_slice());
                                // back-references in `end` are the begin's captured text
                                let mut end_re = end_src.clone();
                                for n in (1..caps.len()).rev() {
                                    let text = caps.get(n).map_or("", |m| m.as_str());
                                    end_re = end_re
                                        .replace(&format!("\\{n}"), &fancy_regex::escape(text));
                                }
                                let mut scopes = outer.clone();
                                scopes.extend(content_name.clone());
                                stack.push(Frame {
                                    rule: i,
                                    end: compile(&end_re),
                                    scopes,
                                    outer,
                                });
                            }
                            Kind::Group => unreachable!(),
                        }
                        if end == start && matches!(rule.kind, Kind::Match { .. }) {
                            // an empty match: step over one char
                            let next = text[pos..].chars().next().map_or(1, char::len_utf8);
                            fill(
                                &mut out,
                                offset + pos,
                                (offset + pos + next).min(offset + text.len()),
                                &base,
                                None,
                            );
                            pos += next;
                            if pos > text.len() {
                                break;
                            }
                            continue;
                        }
                    }
                }
                pos = end;
            }
            offset += line.len() + 1;
        }
        out
    }
}

fn fill(out: &mut [Vec<String>], from: usize, to: usize, base: &[String], name: Option<&str>) {
    for b in &mut out[from.min(to)..to] {
        *b = base.to_vec();
        if let Some(n) = name {
            b.push(n.to_string());
        }
    }
}

// ---------------------------------------------------------------------------
// Scopes and lang's views of one text.

const MOTION_SCOPES: &[&str] = &[
    "keyword.control.motion.pmo",
    "keyword.other.motion.pmo",
    "keyword.other.arc.pmo",
    "keyword.other.clamp.pmo",
    "keyword.other.blend.pmo",
    "support.constant.profile.pmo",
    "constant.language.direction.pmo",
];
const VALUE_AT_HAND: &str = "variable.language.value.pmo";
const SETTING: &str = "support.type.property-name.setting.pmo";
const GROUP: &str = "support.type.property-name.group.pmo";
const WORD_VALUE: &str = "constant.language.setting-value.pmo";
const AXIS_WORD: &str = "variable.other.axis.pmo";
const BLOCK_WORD: &str = "variable.language.block.pmo";
const UNIT: &str = "keyword.other.unit.pmo";
const BAD_UNIT: &str = "invalid.illegal.unit.pmo";
const VALUE: &str = "constant.numeric.value.pmo";

struct Text {
    src: String,
    scopes: Vec<Vec<String>>,
}

impl Text {
    fn new(src: &str) -> Text {
        Text {
            src: src.to_string(),
            scopes: Grammar::load().tokenize(src),
        }
    }

    /// Does byte `at` have a scope starting with `prefix`?
    fn has(&self, at: usize, prefix: &str) -> bool {
        self.scopes[at].iter().any(|s| s.starts_with(prefix))
    }

    /// Every byte but line ends.
    fn has_all(&self, from: usize, to: usize, prefix: &str) -> bool {
        (from..to).all(|b| matches!(self.src.as_bytes()[b], b'\n' | b'\r') || self.has(b, prefix))
    }

    fn motion(&self, at: usize) -> bool {
        MOTION_SCOPES.iter().any(|s| self.has(at, s))
    }

    fn show(&self, at: usize) -> String {
        format!("{:?} in {:?}", self.scopes[at], self.src)
    }

    fn find(&self, word: &str, nth: usize) -> usize {
        find_word(&self.src, word, nth)
            .unwrap_or_else(|| panic!("no {nth}. `{word}` in {:?}", self.src))
    }

    fn expect(&self, word: &str, nth: usize, scope: &str) {
        let at = self.find(word, nth);
        assert!(
            self.has_all(at, at + word.len(), scope),
            "`{word}` should be {scope}: {}",
            self.show(at)
        );
    }

    fn expect_not(&self, word: &str, nth: usize, scope: &str) {
        let at = self.find(word, nth);
        assert!(
            !self.has(at, scope),
            "`{word}` should not be {scope}: {}",
            self.show(at)
        );
    }
}

/// Byte offset of the `nth` (1-based) occurrence of `word` as a whole word.
fn find_word(src: &str, word: &str, nth: usize) -> Option<usize> {
    let ident = |c: char| c.is_alphanumeric() || c == '_';
    src.match_indices(word)
        .map(|(i, _)| i)
        .filter(|&i| {
            let before = src[..i].chars().next_back();
            let after = src[i + word.len()..].chars().next();
            (!word.starts_with(ident) || !before.is_some_and(ident))
                && (!word.ends_with(ident) || !after.is_some_and(ident))
        })
        .nth(nth - 1)
}

/// How many whole-word `word`s come before the `{w}` of `template` (with `{w}` = `word`), plus one.
fn nth_in(template: &str, word: &str) -> usize {
    let prefix = &template[..template.find("{w}").expect("a {w}")];
    let prefix = prefix.replace("{{", "{").replace("}}", "}");
    (1..)
        .find(|&n| find_word(&prefix, word, n).is_none())
        .unwrap()
}

/// Where lang's parser starts a motion statement (the keyword's offset), and
/// where it starts a setting assignment, anywhere in the tree.
fn motion_starts(ast: &Ast) -> (BTreeSet<usize>, BTreeSet<usize>) {
    fn items(list: &[Item], m: &mut BTreeSet<usize>, a: &mut BTreeSet<usize>) {
        for item in list {
            match item {
                Item::Motion(mo) => {
                    match &mo.kind {
                        MotionKind::Assign { .. } => a.insert(mo.span.start),
                        _ => m.insert(mo.span.start),
                    };
                    if let MotionKind::Path(p) = &mo.kind {
                        items(&p.body, m, a);
                    }
                }
                Item::Code(c) => code(&c.pieces, m, a),
            }
        }
    }
    fn code(pieces: &[Piece], m: &mut BTreeSet<usize>, a: &mut BTreeSet<usize>) {
        for p in pieces {
            match p {
                Piece::Block(g) => items(&g.body, m, a),
                Piece::Parens(g) | Piece::Brackets(g) => code(&g.body.pieces, m, a),
                _ => {}
            }
        }
    }
    let (mut m, mut a) = (BTreeSet::new(), BTreeSet::new());
    items(&ast.items, &mut m, &mut a);
    (m, a)
}

/// The grammar and lang agree on `src`, token by token: comments, strings,
/// numbers, quantities and units, keywords; motion keywords where lang's
/// highlighter has them and nowhere else; statement words exactly where
/// lang's parser starts a statement.
fn agree(src: &str, what: &str) {
    let t = Text::new(src);
    let lexed = lex(src);
    let diagnosed = |from: usize, to: usize| {
        lexed
            .diagnostics
            .iter()
            .any(|d| d.span.start < to && from < d.span.end.max(d.span.start + 1))
    };
    let ctx = |at: usize| {
        let line = src[..at].matches('\n').count() + 1;
        format!("{what}:{line}: {:?}", t.scopes[at])
    };
    let (ast, diagnostics) = pmo_lang::parse(src);
    let (starts, assigns) = motion_starts(&ast);
    // a statement with an error is not in the tree: only a clean parse tells where none is
    let clean = diagnostics.is_empty();
    // (statement words are the parser's: checked below)
    let words: BTreeSet<&str> = MOTION_WORDS.iter().chain(VALUES_AT_HAND).copied().collect();
    // the highlighter's words inside a statement follow its statement word,
    // whether or not the parser took it for one (`robot (1 mm, 2 mm) cruise;`)
    let mut in_statement = true;
    for (span, class) in pmo_lang::highlight(src) {
        let (s, e) = (span.start, span.end);
        let text = &src[s..e];
        if class == TokenClass::MotionKeyword && STATEMENT_WORDS.contains(&text) {
            in_statement = starts.contains(&s) || assigns.contains(&s);
        }
        let ok = match class {
            TokenClass::Comment => t.has_all(s, e, "comment."),
            TokenClass::String => t.has_all(s, e, "string."),
            TokenClass::Number => t.has(s, "constant.numeric"),
            TokenClass::Quantity => t.has(s, VALUE),
            TokenClass::Unit if diagnosed(s, e) => {
                t.has_all(s, e, UNIT) || t.has_all(s, e, BAD_UNIT)
            }
            TokenClass::Unit => t.has_all(s, e, UNIT),
            TokenClass::Keyword => {
                t.has(s, "keyword.") || t.has(s, "storage.") || t.has(s, "constant.language.")
            }
            // `here: 1` in a map: lang's highlighter calls the key a value at
            // hand, but the reference says the words are free there
            TokenClass::MotionKeyword
                if VALUES_AT_HAND.contains(&text) && src[e..].trim_start().starts_with(':') =>
            {
                true
            }
            TokenClass::MotionKeyword if VALUES_AT_HAND.contains(&text) => t.has(s, VALUE_AT_HAND),
            // statement words: lang's parser decides (below); the highlighter
            // looks at the next token only (`robot (1 mm, 2 mm);` is a call)
            TokenClass::MotionKeyword if STATEMENT_WORDS.contains(&text) => true,
            TokenClass::MotionKeyword => t.motion(s) || !in_statement,
            TokenClass::Identifier if words.contains(text) => {
                // `constant_energy max`: the lexer knows `max` there, the highlighter does not
                let max_of_energy =
                    text == "max" && src[..s].trim_end().ends_with("constant_energy");
                !(t.motion(s) || t.has(s, VALUE_AT_HAND)) || max_of_energy
            }
            _ => true,
        };
        assert!(
            ok,
            "lang has `{text}` as {class:?}, the grammar does not agree: {}",
            ctx(s)
        );
        // a statement word has the statement scope exactly where the parser starts a statement
        if STATEMENT_WORDS.contains(&text) {
            let keyword = t.has(s, "keyword.control.motion.pmo");
            if starts.contains(&s) {
                assert!(
                    keyword,
                    "lang's parser starts a `{text}` statement here, the grammar does not: {}",
                    ctx(s)
                );
            } else if clean {
                assert!(
                    !keyword,
                    "the grammar has a `{text}` statement where lang's parser has none: {}",
                    ctx(s)
                );
            }
            if assigns.contains(&s) {
                assert!(
                    t.has(s, BLOCK_WORD),
                    "a setting assignment starts here: {}",
                    ctx(s)
                );
            }
        }
    }
    // and no unit where the lexer has none
    let units: Vec<(usize, usize)> = lexed
        .tokens
        .iter()
        .filter(|k| k.kind == TokKind::Quantity)
        .map(|k| (k.unit.start, k.unit.end))
        .collect();
    for b in 0..src.len() {
        if t.has(b, UNIT) || t.has(b, BAD_UNIT) {
            assert!(
                units.iter().any(|&(s, e)| s <= b && b < e),
                "the grammar has a unit where lang's lexer has none: {}",
                ctx(b)
            );
        }
    }
}

fn clean(src: &str) {
    let (_, diagnostics) = pmo_lang::parse(src);
    assert!(diagnostics.is_empty(), "{src:?}: {diagnostics:?}");
}

// ---------------------------------------------------------------------------
// The words.

/// Statement words, in the shapes lang's parser knows, and where they are
/// plain names. Every shape is tried at the top level and inside a path.
#[test]
fn statement_words_are_statements_exactly_where_lang_parses_one() {
    let shapes = [
        "{w} q {{ }}",
        "{w} (1 mm, 2 mm);",
        "{w} (400 mm, 300 mm) cruise;",
        "{w} q cruise;",
        "{w} 5 ms;",
        "{w};",
        "{w} to (400 mm, 300 mm) time_optimal;",
        "{w} by (1 mm, 2 mm) time_optimal;",
        "{w} to (400 mm, 300 mm) radius 50 mm cw;",
        "{w} by (1 mm, 2 mm);",
        "let {w} = 1; {w} = {w} + 1; {w} += 2; f({w}); let y = {w}.x + {w}[0];",
        "let t = #{{ {w}: 1 }}; t.{w} = 2;",
    ];
    for w in STATEMENT_WORDS {
        let mut recognised = false;
        for shape in shapes {
            let body = shape
                .replace("{w}", w)
                .replace("{{", "{")
                .replace("}}", "}");
            let at_body = find_word(&body, w, nth_in(shape, w)).unwrap();
            for prefix in ["", "path p {\n    from (400 mm, 300 mm);\n    "] {
                let src = format!(
                    "{prefix}{body}{}",
                    if prefix.is_empty() { "" } else { "\n}" }
                );
                let (ast, _) = pmo_lang::parse(&src);
                let (starts, _) = motion_starts(&ast);
                if starts.contains(&(prefix.len() + at_body)) {
                    recognised = true;
                }
                agree(&src, &format!("`{w}` in {src:?}"));
            }
        }
        assert!(
            recognised,
            "no shape here makes lang parse a `{w}` statement: add the new statement's shape to this test and to the grammar"
        );
    }
}

/// The words inside a motion statement (profiles, arc words, `clamp`,
/// `to`/`by`) are motion keywords there and plain names elsewhere.
#[test]
fn motion_words_are_keywords_inside_motion_statements_only() {
    for w in MOTION_WORDS {
        for template in [
            "move p {w};",
            "move p {w} 1;",
            "move p cruise {w};",
            "line to (400 mm, 300 mm) {w} 3 mm/s;",
            "goto {w} (400 mm, 300 mm);",
            "wait {w} 3;",
            "path q {{ from (400 mm, 300 mm); arc to (450 mm, 300 mm) {w} 50 mm; }}",
        ] {
            let src = template
                .replace("{w}", w)
                .replace("{{", "{")
                .replace("}}", "}");
            let t = Text::new(&src);
            let at = t.find(w, nth_in(template, w));
            let lang = pmo_lang::highlight(&src)
                .into_iter()
                .find(|(s, _)| s.start == at)
                .map(|(_, c)| c);
            assert_eq!(lang, Some(TokenClass::MotionKeyword), "lang: {src:?}");
            assert!(t.motion(at), "`{w}` in a motion statement: {}", t.show(at));
            agree(&src, &src);
        }
        let src = format!("let {w} = 1; {w} = {w} * 2; let y = f({w}) + m.{w};");
        let t = Text::new(&src);
        for n in 1..=5 {
            let at = t.find(w, n);
            assert!(!t.motion(at), "`{w}` as a name: {}", t.show(at));
        }
        agree(&src, &src);
    }
    // `constant_energy max`: `max` is the lexer's, never a unit
    assert!(
        MOTION_WORDS_AFTER_NUMBER
            .iter()
            .all(|w| MOTION_WORDS.contains(w) || *w == "max")
    );
    let t = Text::new("move p constant_energy max;");
    t.expect("max", 1, "support.constant.profile.pmo");
    agree(&t.src, "constant_energy max");
}

/// A setting's value words and axis words, as lang's table lists them.
fn value_words(spec: &SettingSpec) -> &'static [&'static str] {
    match spec.shape {
        ValueShape::Word(w) | ValueShape::AxisAssign(w) => w,
        ValueShape::Expr | ValueShape::Flag => &[],
    }
}

/// The setting in block form, from its example or its shape.
fn in_block(spec: &SettingSpec, value: Option<&str>) -> String {
    match (spec.shape, value) {
        (ValueShape::Word(_), Some(v)) => format!("{} {v};", spec.name),
        (ValueShape::AxisAssign(_), Some(a)) => format!("{} {a} = -149.09 mm;", spec.name),
        _ => spec.example.to_string(),
    }
}

/// The setting in assignment form: `card.dda = 10 ms;`, `robot.elbow = up;`,
/// `robot.plane.x = …;`, `card.axis(2).invert = true;`.
fn assigned(
    keyword: &str,
    group: Option<(&str, &str)>,
    spec: &SettingSpec,
    value: Option<&str>,
) -> String {
    let target = match group {
        Some((g, index)) => format!("{keyword}.{g}{index}.{}", spec.name),
        None => format!("{keyword}.{}", spec.name),
    };
    let (_, rest) = spec.example.split_once(' ').unwrap_or(("", "true;"));
    match (spec.shape, value) {
        (ValueShape::Word(_), Some(v)) => format!("{target} = {v};"),
        (ValueShape::AxisAssign(_), Some(a)) => format!("{target}.{a} = -149.09 mm;"),
        (ValueShape::Flag, _) => format!("{target} = true;"),
        _ => format!("{target} = {rest}"),
    }
}

fn values(spec: &SettingSpec) -> Vec<Option<&'static str>> {
    match value_words(spec) {
        [] => vec![None],
        w => w.iter().map(|v| Some(*v)).collect(),
    }
}

/// Every setting, group and word value of every block: highlighted in its
/// block (and group), in the assignment form, and not in another block.
#[test]
fn every_setting_group_and_value_of_every_block() {
    let mut all: Vec<(&str, &str, Option<&str>)> = Vec::new(); // (block, setting, group)
    for b in BLOCKS {
        for s in b.settings {
            all.push((b.keyword, s.name, None));
            for v in values(s) {
                let src = format!("{} b1 {{\n    {}\n}}", b.keyword, in_block(s, v));
                clean(&src);
                let t = Text::new(&src);
                t.expect(b.keyword, 1, "keyword.control.motion.pmo");
                t.expect(s.name, 1, SETTING);
                let assign = assigned(b.keyword, None, s, v);
                clean(&assign);
                let a = Text::new(&assign);
                a.expect(b.keyword, 1, BLOCK_WORD);
                a.expect(s.name, 1, SETTING);
                if let Some(v) = v {
                    let scope = match s.shape {
                        ValueShape::Word(_) => WORD_VALUE,
                        _ => AXIS_WORD,
                    };
                    t.expect(v, 1, scope);
                    a.expect(v, 1, scope);
                }
                agree(&src, &src);
                agree(&assign, &assign);
            }
        }
        for g in b.groups {
            for s in g.settings {
                all.push((b.keyword, s.name, Some(g.name)));
                for v in values(s) {
                    let src = format!(
                        "{} b1 {{\n    {} 2 {{ {} }}\n}}",
                        b.keyword,
                        g.name,
                        in_block(s, v)
                    );
                    clean(&src);
                    let t = Text::new(&src);
                    t.expect(g.name, 1, GROUP);
                    t.expect(s.name, if s.name == g.name { 2 } else { 1 }, SETTING);
                    if let Some(v) = v {
                        t.expect(v, 1, WORD_VALUE);
                    }
                    agree(&src, &src);
                    for index in ["(2)", "[2]"] {
                        let assign = assigned(b.keyword, Some((g.name, index)), s, v);
                        clean(&assign);
                        let a = Text::new(&assign);
                        a.expect(b.keyword, 1, BLOCK_WORD);
                        a.expect(g.name, 1, GROUP);
                        a.expect(s.name, if s.name == g.name { 2 } else { 1 }, SETTING);
                        agree(&assign, &assign);
                    }
                }
            }
        }
    }
    // a setting where lang refuses it (E0302) is no setting for the grammar
    // either: another block's, or a group's at the block level
    for b in BLOCKS {
        for &(block, name, group) in &all {
            let here = match group {
                None => b.setting(name).is_some(),
                Some(_) => b.setting(name).is_some() || b.group(name).is_some(),
            };
            if here || (block == b.keyword && group.is_none()) {
                continue;
            }
            let src = format!("{} b1 {{\n    {name} 1;\n}}", b.keyword);
            let (_, d) = pmo_lang::parse(&src);
            assert!(d.iter().any(|d| d.code == "E0302"), "{src:?}: {d:?}");
            Text::new(&src).expect_not(name, 1, SETTING);
        }
    }
}

/// Every unit name lang knows, in every form the lexer folds into a
/// quantity; and the words after a number that are never units.
#[test]
fn every_unit_name_in_every_form() {
    assert!(UNIT_NAMES.len() >= 20);
    for u in UNIT_NAMES {
        for form in [
            "let a = 3 {u};",
            "let a = 3{u};",
            "let a = -149.09 {u};",
            "let a = 2.5 {u}/s;",
            "let a = 1 {u}^2;",
            "let a = 1 {u}^-2;",
            "let a = 1 {u}²;",
            "let a = 1 {u}⁻¹;",
            "let a = 1 mm*{u};",
            "let a = 1 mm·{u};",
            "let a = 1 kg/{u}^2 + 1e-3 {u};",
            "let a = 1_000 {u} / 2;",
            "let p = (1 {u}, 2 {u});",
            "goto by (1 {u}, 2 {u}, 3 {u});",
            "move p speed |s| 40 {u}/s;",
        ] {
            let src = form.replace("{u}", u);
            let lexed = lex(&src);
            assert!(
                lexed.diagnostics.is_empty(),
                "{src:?}: {:?}",
                lexed.diagnostics
            );
            let units: Vec<&str> = lexed
                .tokens
                .iter()
                .filter(|t| t.kind == TokKind::Quantity)
                .map(|t| t.unit.text(&src))
                .collect();
            assert!(
                units.iter().any(|x| x.contains(u)),
                "lexer: {src:?} has units {units:?}"
            );
            agree(&src, &src);
            let t = Text::new(&src);
            let q = lexed
                .tokens
                .iter()
                .find(|t| t.kind == TokKind::Quantity)
                .unwrap();
            assert!(
                t.has_all(q.unit.start, q.unit.end, UNIT),
                "{}",
                t.show(q.unit.start)
            );
        }
    }
    // `in` is Rhai's when an operand follows
    for src in [
        "let k = 3 in [1, 2, 3];",
        "let k = 3 in list;",
        "let k = 3 in (1, 2);",
    ] {
        let t = Text::new(src);
        t.expect_not("in", 1, UNIT);
        t.expect("in", 1, "keyword.control.pmo");
        agree(src, src);
    }
    // pmo's words and Rhai's keywords after a number are not units
    for w in MOTION_WORDS_AFTER_NUMBER.iter().chain(KEYWORDS) {
        let src = format!("let a = 3 {w} b;");
        agree(&src, &src);
    }
    // a word after a number that is no unit: lang says E0301, the grammar marks it
    for w in ["mmm", "furlong", "sec", "x"] {
        let src = format!("let a = 3 {w};");
        assert!(
            lex(&src).diagnostics.iter().any(|d| d.code == "E0301"),
            "{src}"
        );
        Text::new(&src).expect(w, 1, BAD_UNIT);
        agree(&src, &src);
    }
}

/// Rhai's keywords and reserved words.
#[test]
fn rhai_keywords() {
    for w in KEYWORDS {
        let src = format!("a; {w} b;");
        let t = Text::new(&src);
        let at = t.find(w, 1);
        assert!(
            t.has(at, "keyword.") || t.has(at, "storage.") || t.has(at, "constant.language."),
            "{}",
            t.show(at)
        );
        agree(&src, &src);
    }
}

/// `pmo_lang::parse` of the fenced ```pmo blocks of a Markdown file.
fn pmo_blocks(md: &str) -> Vec<(usize, String)> {
    let mut out = Vec::new();
    let mut lines = md.lines().enumerate();
    while let Some((n, l)) = lines.next() {
        let Some(info) = l.strip_prefix("```") else {
            continue;
        };
        let mut body = String::new();
        for (_, l) in lines.by_ref() {
            if l.starts_with("```") {
                break;
            }
            body.push_str(l);
            body.push('\n');
        }
        if info.trim() == "pmo" || info.trim().starts_with("pmo,") {
            out.push((n + 1, body));
        }
    }
    out
}

fn files(dir: &str, ext: &str) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(root().join(dir))
        .unwrap_or_else(|e| panic!("{dir}: {e}"))
        .filter_map(|e| Some(e.ok()?.path()))
        .filter(|p| p.extension().is_some_and(|e| e == ext))
        .collect();
    v.sort();
    v
}

/// The examples, the docs' pmo blocks and the grammar's test files, token by token.
#[test]
fn the_grammar_agrees_with_lang_on_every_script_in_the_repository() {
    let mut n = 0;
    for dir in ["examples", "editors/vscode/tests"] {
        for f in files(dir, "pmo") {
            agree(
                &std::fs::read_to_string(&f).unwrap(),
                &f.display().to_string(),
            );
            n += 1;
        }
    }
    for f in files("docs", "md")
        .into_iter()
        .chain([root().join("README.md")])
    {
        let md = std::fs::read_to_string(&f).unwrap();
        for (line, body) in pmo_blocks(&md) {
            agree(&body, &format!("{} block at line {line}", f.display()));
            n += 1;
        }
    }
    assert!(n > 50, "only {n} scripts found");
}

/// The snippets of the VS Code extension are pmo lang parses without a
/// diagnostic (each in the place it is for: a group in its block, a segment
/// in a path).
#[test]
fn snippets_parse() {
    let snippets: Value = serde_json::from_str(&read("editors/vscode/snippets/pmo.json")).unwrap();
    let placeholder =
        fancy_regex::Regex::new(r"\$\{\d+:([^}]*)\}|\$\{\d+\|([^,|]*)[^}]*\}|\$\d+").unwrap();
    let mut n = 0;
    for (name, s) in snippets.as_object().unwrap() {
        let body: Vec<&str> = s["body"]
            .as_array()
            .unwrap()
            .iter()
            .map(|l| l.as_str().unwrap())
            .collect();
        let body = body.join("\n");
        let text = placeholder.replace_all(&body, |c: &fancy_regex::Captures<'_, str>| {
            c.get(1)
                .or(c.get(2))
                .map_or(String::new(), |m| m.as_str().to_string())
        });
        let prefix = s["prefix"].as_str().unwrap();
        let src = match prefix {
            "joint" => format!("robot puma560 {{\n{text}\n}}"),
            "axis" => format!("card pcl832 {{\n{text}\n}}"),
            p if p.starts_with("line") || p.starts_with("arc") => {
                format!("path p {{\n    from (400 mm, 300 mm);\n{text}\n}}")
            }
            _ => text.to_string(),
        };
        let (_, d) = pmo_lang::parse(&src);
        assert!(d.is_empty(), "snippet {name}: {src}\n{d:?}");
        agree(&src, name);
        n += 1;
    }
    assert!(n >= 10);
}

// ---------------------------------------------------------------------------
// Vim.

/// The words of a vim pattern: collections (`[…]`), escapes (`\s`, `\zs`,
/// `\%(`, `\@<=`) and operators dropped.
fn vim_pattern_words(pattern: &str) -> Vec<String> {
    let chars: Vec<char> = pattern.chars().collect();
    let mut out = Vec::new();
    let mut word = String::new();
    let mut i = 0;
    let is_word =
        |c: char| c.is_alphanumeric() && !"⁰¹²³⁴⁵⁶⁷⁸⁹⁻".contains(c) || c == '_' || c == '°';
    while i < chars.len() {
        let c = chars[i];
        let skip = match c {
            '\\' => match chars.get(i + 1) {
                Some('z') | Some('%') => 3,
                Some('@') => {
                    let mut j = i + 2;
                    while j < chars.len() && (chars[j].is_ascii_digit() || chars[j] == '<') {
                        j += 1;
                    }
                    j + 1 - i
                }
                _ => 2,
            },
            '[' => {
                // a collection: to its `]`, `[:alnum:]` inside
                let mut j = i + 1;
                while j < chars.len() && chars[j] != ']' {
                    if chars[j] == '[' && chars.get(j + 1) == Some(&':') {
                        while j < chars.len()
                            && !(chars[j] == ':' && chars.get(j + 1) == Some(&']'))
                        {
                            j += 1;
                        }
                        j += 1;
                    }
                    j += 1;
                }
                j + 1 - i
            }
            c if is_word(c) => {
                word.push(c);
                i += 1;
                continue;
            }
            _ => 1,
        };
        if !word.is_empty() {
            out.push(std::mem::take(&mut word));
        }
        i += skip;
    }
    if !word.is_empty() {
        out.push(word);
    }
    out
}

/// A delimited vim pattern at the start of `s` (`"…"`, `+…+`, `/…/`), as vim
/// reads it (escapes and collections skipped); returns it and the rest.
fn vim_pattern(s: &str) -> (String, &str) {
    let mut it = s.char_indices();
    let Some((_, delim)) = it.next() else {
        return (String::new(), s);
    };
    let mut in_collection = false;
    let mut escaped = false;
    for (i, c) in it {
        if escaped {
            escaped = false;
        } else if c == '\\' {
            escaped = true;
        } else if c == '[' && !in_collection {
            in_collection = true;
        } else if c == ']' && in_collection {
            in_collection = false;
        } else if c == delim && !in_collection {
            return (s[delim.len_utf8()..i].to_string(), &s[i + c.len_utf8()..]);
        }
    }
    (s[delim.len_utf8()..].to_string(), "")
}

/// The words of `editors/vim/syntax/pmo.vim`, by group: `syn keyword G a b c`,
/// the words of `syn match G "…"` patterns and of regions' `start=` patterns
/// (under their `matchgroup=` when they have one).
fn vim_words() -> HashMap<String, BTreeSet<String>> {
    let text = read("editors/vim/syntax/pmo.vim");
    let options = [
        "contained",
        "transparent",
        "fold",
        "oneline",
        "keepend",
        "extend",
        "display",
        "skipwhite",
        "skipnl",
        "skipempty",
        "excludenl",
    ];
    let mut out: HashMap<String, BTreeSet<String>> = HashMap::new();
    for line in text.lines() {
        let mut parts = line.split_whitespace();
        let (Some("syn"), Some(kind), Some(group)) = (parts.next(), parts.next(), parts.next())
        else {
            continue;
        };
        let after_kind = line.find(kind).unwrap() + kind.len();
        let rest = line[after_kind..].trim_start()[group.len()..].trim_start();
        match kind {
            "keyword" => {
                let words = rest
                    .split_whitespace()
                    .filter(|w| !w.contains('=') && !options.contains(w));
                out.entry(group.to_string())
                    .or_default()
                    .extend(words.map(String::from));
            }
            "match" => {
                let (pattern, _) = vim_pattern(rest);
                out.entry(group.to_string())
                    .or_default()
                    .extend(vim_pattern_words(&pattern));
            }
            "region" => {
                let mut owner = group.to_string();
                let mut r = rest;
                while !r.is_empty() {
                    r = r.trim_start();
                    if let Some(m) = r.strip_prefix("matchgroup=") {
                        let (g, tail) = m.split_once(char::is_whitespace).unwrap_or((m, ""));
                        owner = g.to_string();
                        r = tail;
                    } else if let Some(p) = r.strip_prefix("start=") {
                        let (pattern, tail) = vim_pattern(p);
                        out.entry(owner.clone())
                            .or_default()
                            .extend(vim_pattern_words(&pattern));
                        r = tail;
                    } else if let Some(p) = r.strip_prefix("end=").or(r.strip_prefix("skip=")) {
                        r = vim_pattern(p).1;
                    } else {
                        r = r.split_once(char::is_whitespace).map_or("", |x| x.1);
                    }
                }
            }
            _ => {}
        }
    }
    out
}

fn capitalised(word: &str) -> String {
    let mut c = word.chars();
    c.next()
        .map_or(String::new(), |f| f.to_uppercase().chain(c).collect())
}

#[test]
fn the_vim_syntax_has_every_word() {
    let groups = vim_words();
    let of = |names: &[&str]| -> BTreeSet<String> {
        names
            .iter()
            .flat_map(|g| groups.get(*g).cloned().unwrap_or_default())
            .collect()
    };
    let check = |what: &str, want: &mut dyn Iterator<Item = &str>, have: &BTreeSet<String>| {
        let missing: Vec<&str> = want.filter(|w| !have.contains(*w)).collect();
        assert!(
            missing.is_empty(),
            "editors/vim/syntax/pmo.vim: {what} missing: {missing:?}"
        );
    };
    check(
        "statement words (pmoBlock, pmoStatement)",
        &mut STATEMENT_WORDS.iter().copied(),
        &of(&["pmoBlock", "pmoStatement"]),
    );
    check(
        "words of motion statements (pmoProfile, pmoMotionWord, pmoDirection, pmoClamp, pmoBlend)",
        &mut MOTION_WORDS
            .iter()
            .chain(MOTION_WORDS_AFTER_NUMBER)
            .copied(),
        &of(&[
            "pmoProfile",
            "pmoMotionWord",
            "pmoDirection",
            "pmoClamp",
            "pmoBlend",
        ]),
    );
    for b in BLOCKS {
        let block = format!("pmoSetting{}", capitalised(b.keyword));
        check(
            &format!("settings of `{}` ({block})", b.keyword),
            &mut b.settings.iter().map(|s| s.name),
            &of(&[&block]),
        );
        let groups_of = format!("pmoGroup{}", capitalised(b.keyword));
        check(
            &format!("groups of `{}` ({groups_of})", b.keyword),
            &mut b.groups.iter().map(|g| g.name),
            &of(&[&groups_of]),
        );
        for g in b.groups {
            let name = format!("pmoSetting{}", capitalised(g.name));
            check(
                &format!("settings of `{}` ({name})", g.name),
                &mut g.settings.iter().map(|s| s.name),
                &of(&[&name]),
            );
        }
        for s in b
            .settings
            .iter()
            .chain(b.groups.iter().flat_map(|g| g.settings))
        {
            let (words, groups): (&[&str], &[&str]) = match s.shape {
                ValueShape::Word(w) => (w, &["pmoValue"]),
                ValueShape::AxisAssign(w) => (w, &["pmoAxisWord"]),
                _ => (&[], &[]),
            };
            check(
                &format!("values of `{}`", s.name),
                &mut words.iter().copied(),
                &of(groups),
            );
            if let ValueShape::Word(w) = s.shape {
                check(
                    &format!("values of `{}` in an assignment", s.name),
                    &mut w.iter().copied(),
                    &of(&["pmoAssignValue"]),
                );
            }
        }
    }
    check(
        "unit names (pmoQuantity)",
        &mut UNIT_NAMES.iter().copied(),
        &of(&["pmoQuantity"]),
    );
    check(
        "Rhai keywords (pmoRhai, pmoBool, pmoReserved)",
        &mut KEYWORDS.iter().copied(),
        &of(&["pmoRhai", "pmoBool", "pmoReserved"]),
    );
    check(
        "values at hand (pmoValueAtHand)",
        &mut VALUES_AT_HAND.iter().copied(),
        &of(&["pmoValueAtHand"]),
    );
}
