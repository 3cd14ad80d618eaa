//! The syntax tree: motion statements as nodes, plain Rhai as token runs.
//! Every node carries the byte span of the user's text it came from.

use crate::span::Span;
use crate::token::Tok;

/// A whole script, or the body of a block.
#[derive(Debug, Clone, PartialEq)]
pub struct Ast {
    pub items: Vec<Item>,
    pub span: Span,
}

/// One statement-level item.
#[derive(Debug, Clone, PartialEq)]
pub enum Item {
    /// Plain Rhai, passed through with quantities and points rewritten.
    Code(Code),
    Motion(Motion),
}

/// A run of plain Rhai: tokens, and the pieces lang rewrites inside it.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct Code {
    pub pieces: Vec<Piece>,
    pub span: Span,
}

impl Code {
    pub fn is_empty(&self) -> bool {
        self.pieces.is_empty()
    }
}

#[derive(Debug, Clone, PartialEq)]
pub enum Piece {
    /// Any token, verbatim.
    Tok(Tok),
    Quantity(Quantity),
    Point(Point),
    /// `( … )` that is a call's argument list or a grouping (no top-level comma).
    Parens(Group<Code>),
    /// `[ … ]`
    Brackets(Group<Code>),
    /// `{ … }` or `#{ … }`: a block whose statements may be motion statements.
    Block(Group<Vec<Item>>),
}

/// A delimited group; `close` is `None` when it was never closed (diagnosed).
#[derive(Debug, Clone, PartialEq)]
pub struct Group<T> {
    pub open: Tok,
    pub body: T,
    pub close: Option<Tok>,
    pub span: Span,
}

/// `300 mm`, `-149.09 mm` (a unary minus folded in).
#[derive(Debug, Clone, PartialEq)]
pub struct Quantity {
    pub minus: Option<Tok>,
    pub number: Span,
    pub unit: Span,
    pub span: Span,
}

/// `(150 mm, 350 mm)` or `(x, y, z)`: a parenthesised list with a top-level
/// comma that is not a call's argument list.
#[derive(Debug, Clone, PartialEq)]
pub struct Point {
    pub open: Tok,
    pub coords: Vec<Code>,
    pub commas: Vec<Tok>,
    pub close: Option<Tok>,
    pub span: Span,
}

/// An identifier or word with its span.
#[derive(Debug, Clone, PartialEq)]
pub struct Name {
    pub text: String,
    pub span: Span,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Motion {
    pub kind: MotionKind,
    /// The whole statement, keyword to `;` (or `}` of its block).
    pub span: Span,
    /// The statement's `;`, if written.
    pub semi: Option<Tok>,
}

#[derive(Debug, Clone, PartialEq)]
pub enum MotionKind {
    /// `robot NAME { settings }` / `card NAME { settings }`
    Settings(SettingsBlock),
    /// `path NAME { body }`
    Path(PathDecl),
    /// `from P;` inside a path
    From(Code),
    /// `line to P;` inside a path, or `line to P PROFILE;` at the top level;
    /// `line by D …` (`relative`): to where the path (or the robot) is, plus D.
    Line {
        to: Code,
        profile: Option<Profile>,
        relative: bool,
    },
    /// `arc to P radius R cw;` … inside a path
    Arc {
        to: Code,
        shape: ArcShape,
    },
    Move {
        target: Code,
        profile: Profile,
    },
    Goto(Code),
    /// `goto by D;`: joint increments (three angles) or a wrist-centre offset.
    GotoBy(Code),
    Wait(Code),
    Home,
    /// `card.dda = E;`, `card.axis(2).gain = E;`, `robot.joint(2).vmax = E;`:
    /// one setting of the block `keyword` names, outside a block.
    Assign {
        keyword: Name,
        /// Boxed: a setting is several times the size of the other statements.
        setting: Box<Setting>,
    },
}

#[derive(Debug, Clone, PartialEq)]
pub enum ArcShape {
    Radius { radius: Code, dir: Name },
    Center { center: Code, dir: Name },
    Via(Code),
}

#[derive(Debug, Clone, PartialEq)]
pub struct Profile {
    /// `cruise`, `time_optimal`, `constant_energy`, `speed`
    pub name: Name,
    pub arg: ProfileArg,
    pub clamp: Option<Span>,
    /// `blend T`: the corner-blending tolerance of this move (boxed: most
    /// moves have none, and a statement stays small).
    pub blend: Option<Box<Blend>>,
    /// From the profile word to the end of its argument (or `clamp`, or
    /// `blend T`).
    pub span: Span,
}

/// `blend T` after a move's profile (before or after `clamp`).
#[derive(Debug, Clone, PartialEq)]
pub struct Blend {
    /// The word `blend`.
    pub word: Span,
    /// The tolerance, a length expression.
    pub value: Code,
}

#[derive(Debug, Clone, PartialEq)]
pub enum ProfileArg {
    None,
    /// `constant_energy max`
    Max(Span),
    /// `constant_energy E`, `speed E`, `speed |s| E`
    Expr(Code),
}

#[derive(Debug, Clone, PartialEq)]
pub struct PathDecl {
    pub name: Name,
    pub body: Vec<Item>,
    pub open: Tok,
    pub close: Option<Tok>,
}

/// `robot puma560 { … }` or `card pcl832 { … }`.
#[derive(Debug, Clone, PartialEq)]
pub struct SettingsBlock {
    /// `robot` or `card`
    pub keyword: Name,
    pub name: Name,
    pub settings: Vec<Setting>,
    pub open: Tok,
    pub close: Option<Tok>,
}

/// One setting: `dda 15 ms;`, `elbow up;`, `plane x = E;`, `invert;`, or a
/// group `joint 2 { vmax E; }` whose settings carry the group's index.
#[derive(Debug, Clone, PartialEq)]
pub struct Setting {
    /// The key passed to the runtime (`"dda"`, `"plane_x"`, `"vmax"`).
    pub key: String,
    pub name: Name,
    pub value: SettingValue,
    /// `joint 2 { … }`: the group (`joint`) and its index token.
    pub group: Option<(Name, Tok)>,
    pub span: Span,
    pub semi: Option<Tok>,
}

#[derive(Debug, Clone, PartialEq)]
pub enum SettingValue {
    Expr(Code),
    Word(Name),
    Flag,
}
