//! The one table of every pmo error code and its wording (Gleam-style).
//!
//! lang raises the E01xx–E04xx codes itself; the ranges after that are
//! reserved for the runtime (geometry, kinematics, planner, card, sandbox),
//! which builds its diagnostics from this same table so that all wording
//! lives here. Templates use `{0}`, `{1}`, … for arguments; `{{`/`}}` are
//! literal braces.
//!
//! | range | concern |
//! | --- | --- |
//! | E01xx | lexical: characters, strings, comments |
//! | E02xx | syntax of motion statements and delimiters |
//! | E03xx | settings and units |
//! | E04xx | names: reserved names, profiles, scope |
//! | E05xx | geometry: paths, segments, points |
//! | E06xx | kinematics: reach, joint ranges, configuration |
//! | E07xx | profiles and the planner: limits, start pose |
//! | E08xx | card and pulses |
//! | E09xx | sandbox and script runtime |

use crate::diagnostic::Severity;

/// One entry of the table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct ErrorCode {
    pub code: &'static str,
    /// A short kebab-case name, stable like the code.
    pub name: &'static str,
    pub severity: Severity,
    /// Message template.
    pub message: &'static str,
    /// Help template, shown under the message.
    pub help: Option<&'static str>,
}

impl ErrorCode {
    pub fn message(&self, args: &[&str]) -> String {
        fill(self.message, args)
    }

    pub fn help(&self, args: &[&str]) -> Option<String> {
        self.help.map(|h| fill(h, args))
    }
}

macro_rules! codes {
    ($($id:ident = $code:literal $name:literal $sev:ident, $msg:literal $(, help $help:literal)?;)*) => {
        $(pub const $id: ErrorCode = ErrorCode {
            code: $code,
            name: $name,
            severity: Severity::$sev,
            message: $msg,
            help: codes!(@help $($help)?),
        };)*
        /// Every code, in order.
        pub const ALL: &[ErrorCode] = &[$($id),*];
    };
    (@help) => { None };
    (@help $h:literal) => { Some($h) };
}

codes! {
    // E01xx lexical
    UNEXPECTED_CHARACTER = "E0101" "unexpected-character" Error,
        "unexpected character `{0}`",
        help "a .pmo script is Rhai code plus units; this character means nothing here";
    UNTERMINATED_STRING = "E0102" "unterminated-string" Error,
        "this string is never closed",
        help "close it with `{0}`{1}";
    UNTERMINATED_COMMENT = "E0103" "unterminated-comment" Error,
        "this block comment is never closed",
        help "close it with `*/` (block comments nest: every `/*` needs its own `*/`)";
    BAD_CHAR_LITERAL = "E0104" "bad-char-literal" Error,
        "malformed character literal",
        help "a character literal is one character in single quotes, like 'a'; strings use double quotes";

    // E02xx syntax
    EXPECTED = "E0201" "expected" Error,
        "expected {0}, found {1}",
        help "{2}";
    UNMATCHED_CLOSE = "E0202" "unmatched-close" Error,
        "unexpected `{0}`: there is nothing to close",
        help "remove it, or add the opening `{1}` it belongs to";
    UNCLOSED_DELIMITER = "E0203" "unclosed-delimiter" Error,
        "this `{0}` is never closed",
        help "add the closing `{1}`";
    POINT_ARITY = "E0204" "point-arity" Error,
        "a point has 2 or 3 coordinates, this one has {0}",
        help "write a planar point as `(y, z)` and a spatial one as `(x, y, z)`";
    MISSING_SEMICOLON = "E0205" "missing-semicolon" Error,
        "expected `;` after this `{0}` statement, found {1}",
        help "end the statement with `;`";
    PROFILE_IN_PATH = "E0206" "profile-in-path" Error,
        "a segment inside a `path` takes no velocity profile",
        help "build the path first, then move along it with a profile: `move NAME {0} …;`";
    SEGMENT_OUTSIDE_PATH = "E0207" "segment-outside-path" Error,
        "`{0}` is only allowed inside a `path` block",
        help "write it inside `path NAME {{ from P; ... }}`; at the top level only `line to P PROFILE;` moves directly";
    MISSING_PROFILE = "E0208" "missing-profile" Error,
        "`{0}` needs a velocity profile",
        help "add one of: `cruise`, `time_optimal`, `constant_energy E`, `constant_energy max`, `speed E`, `speed |s| E`";
    MISSING_EXPRESSION = "E0209" "missing-expression" Error,
        "expected {0} after `{1}`",
        help "{2}";
    ARC_KIND = "E0210" "arc-kind" Error,
        "an arc needs `radius R cw|ccw`, `center (y, z) cw|ccw` or `via (y, z)`, found {0}";
    ARC_DIRECTION = "E0211" "arc-direction" Error,
        "expected the turning direction `cw` or `ccw`, found {0}",
        help "`cw` turns clockwise, `ccw` counter-clockwise, seen in the (y, z) plane with y to the right and z up";
    INDEX_LITERAL = "E0212" "index-literal" Error,
        "`{0}` needs a number, found {1}",
        help "write it like `{0} 2 {{ ... }}`";
    EMPTY_VALUE = "E0213" "empty-value" Error,
        "`{0}` needs a value",
        help "for example `{1}`";
    TOO_DEEPLY_NESTED = "E0214" "too-deeply-nested" Error,
        "this `{0}` is nested more than {1} levels deep",
        help "pmo reads at most {1} nested brackets and blocks; move the inner part into a function or a `let`";
    TOO_MANY_DIAGNOSTICS = "E0215" "too-many-diagnostics" Error,
        "{0} more diagnostics not shown ({1} errors, {2} warnings)",
        help "fix the ones above and check again: a run of the same mistake often has one cause";
    SETTING_ASSIGNMENT = "E0216" "setting-assignment" Error,
        "expected {0} in this setting assignment, found {1}",
        help "write it like `{2}`";

    // E03xx settings and units
    UNKNOWN_UNIT = "E0301" "unknown-unit" Error,
        "unknown unit `{0}`",
        help "{1}";
    UNKNOWN_SETTING = "E0302" "unknown-setting" Error,
        "`{0}` is not a setting of `{1}`",
        help "{2}";
    BAD_SETTING_VALUE = "E0303" "bad-setting-value" Error,
        "`{0}` is not a value of `{1}`: expected one of {2}",
        help "{3}";
    SETTING_TAKES_NO_VALUE = "E0304" "setting-takes-no-value" Error,
        "`{0}` takes no value",
        help "write just `{0};`";
    DUPLICATE_SETTING = "E0305" "duplicate-setting" Warning,
        "`{0}` is set twice; the later value wins",
        help "remove one of them";
    DIMENSION_MISMATCH = "E0306" "dimension-mismatch" Error,
        "{0} must be {1}, found {2}",
        help "{3}";
    MALFORMED_UNIT = "E0307" "malformed-unit" Error,
        "{0}",
        help "a unit is names joined by `/` or `*`, each with an optional `^n`, written without spaces: `rad/s^2`";
    NON_FINITE = "E0308" "non-finite" Error,
        "{0}";
    SETTING_OUT_OF_RANGE = "E0309" "setting-out-of-range" Error,
        "{0}";

    // E04xx names
    RESERVED_NAME = "E0401" "reserved-name" Error,
        "`{0}`: names starting with `__` are reserved for pmo's generated code",
        help "rename it, for example to `{1}`";
    UNKNOWN_PROFILE = "E0402" "unknown-profile" Error,
        "unknown velocity profile `{0}`",
        help "{1}";
    FUNCTION_READS_OUTER_LET = "E0403" "function-reads-outer-let" Warning,
        "function `{0}` reads `{1}`, a variable from outside it, but Rhai functions cannot see outer `let` variables",
        help "pass `{1}` as a parameter, or never reassign it at the top level (then pmo makes it a constant functions can read)";
    UNDEFINED_NAME = "E0404" "undefined-name" Error,
        "`{0}` is not defined here",
        help "{1}";
    UNKNOWN_FUNCTION = "E0405" "unknown-function" Error,
        "no function `{0}` takes these arguments",
        help "{1}";
    VALUE_AT_HAND = "E0406" "value-at-hand" Error,
        "`{0}` is the {1}: it cannot be defined or assigned",
        help "choose another name, for example `my_{0}`";

    // E05xx geometry (runtime)
    PATH_NOT_CONTINUOUS = "E0501" "path-not-continuous" Error,
        "this segment starts at {0}, but the previous one ends at {1}",
        help "segments of a path must join; start a new path or add a `line to` between them";
    ARC_RADIUS_TOO_SMALL = "E0502" "arc-radius-too-small" Error,
        "radius {0} is smaller than half the distance to the end point ({1})",
        help "use a radius of at least {1}";
    EMPTY_PATH = "E0503" "empty-path" Error,
        "path `{0}` has no segments",
        help "add segments after `from`: `line to (y, z);`";
    SEGMENT_BEFORE_FROM = "E0504" "segment-before-from" Error,
        "this segment comes before the path's `from`",
        help "start the path with `from (y, z);`";
    POINT_NOT_LENGTH = "E0505" "point-not-length" Error,
        "coordinate {0} of this point must be a length, found {1}",
        help "give coordinates units: `(150 mm, 350 mm)`";
    DEGENERATE_ARC = "E0506" "degenerate-arc" Error,
        "this arc is degenerate: {0}";
    POINT_DIMENSION = "E0507" "point-dimension" Error,
        "this point has {0} coordinates, but the robot moves in {1}",
        help "{2}";
    SEGMENT_UNUSABLE = "E0508" "segment-unusable" Error,
        "{0}";

    // E06xx kinematics (runtime)
    UNREACHABLE = "E0601" "unreachable" Error,
        "the point {0} is out of the arm's reach",
        help "{1}";
    JOINT_RANGE = "E0602" "joint-range" Error,
        "joint {0} would reach {1}, outside its range {2}",
        help "{3}";
    CONFIGURATION_CHANGE = "E0603" "configuration-change" Error,
        "the path cannot be followed in one configuration: {0}",
        help "split the path, or choose `elbow`/`arm` explicitly";
    SINGULARITY = "E0604" "singularity" Error,
        "the arm passes a singularity at {0}",
        help "{1}";

    // E07xx profiles and planner (runtime)
    VELOCITY_LIMIT = "E0701" "velocity-limit" Error,
        "at λ = {0}, joint {1} would move at {2}, its limit is {3}",
        help "slow the profile there, or add `clamp` to let pmo slow it";
    ACCELERATION_LIMIT = "E0702" "acceleration-limit" Error,
        "at λ = {0}, joint {1} would accelerate at {2}, its limit is {3}",
        help "{4}";
    MOVE_NOT_AT_START = "E0703" "move-not-at-start" Error,
        "the path starts at {0}, but the robot is at {1}",
        help "move there first: `goto {2}.start;`";
    INFEASIBLE_PROFILE = "E0704" "infeasible-profile" Error,
        "no profile of this kind can follow the path within the limits: {0}",
        help "{1}";
    ENERGY_TOO_HIGH = "E0705" "energy-too-high" Error,
        "constant energy {0} exceeds the largest the limits allow ({1})",
        help "use `constant_energy max` or an energy of at most {1}";
    BAD_PROFILE_ARGUMENT = "E0706" "bad-profile-argument" Error,
        "`{0}` expects {1}, found {2}",
        help "{3}";
    SPEED_NOT_POSITIVE = "E0707" "speed-not-positive" Error,
        "the path speed must be positive, found {0} at λ = {1}",
        help "the speed function f(λ) must stay positive over the whole path (a move starts and ends at rest by itself; f gives the cruising speed)";
    PROGRAM_TOO_LONG = "E0708" "program-too-long" Error,
        "the program would run {0} DDA cycles ({1}), more than the limit of {2}",
        help "a program lasts at most {3} at this DDA period: shorten the wait, speed up the move, or split the work into several programs";
    MOVE_TOO_LARGE = "E0709" "move-too-large" Error,
        "the move plans {0} path samples, about {1} of memory, more than the limit of {2}",
        help "a coarser `resolution` makes fewer samples (one every resolution along the path), so does splitting the path into several moves; or raise the limit (`--max-memory MB`, 0 for none)";

    // E08xx card and pulses (runtime)
    PULSES_OVER_MAX = "E0801" "pulses-over-max" Error,
        "axis {0} needs {1} pulses in DDA cycle {2}; the card allows at most {3}",
        help "slow the move, or use a shorter DDA cycle";
    DDA_NOT_MULTIPLE = "E0802" "dda-not-multiple" Warning,
        "the card cannot make a DDA cycle of {0}; it will be {1}",
        help "the DDA cycle is a multiple of the card's tick ({2})";
    AXIS_WITHOUT_JOINT = "E0803" "axis-without-joint" Error,
        "axis {0} drives no joint",
        help "add `joint N;` to the axis";
    JOINT_WITHOUT_AXIS = "E0804" "joint-without-axis" Error,
        "joint {0} moves, but no card axis drives it",
        help "add `axis N {{ joint {0}; gear G; encoder E; }}` to the card";
    CARD_VALUE_RANGE = "E0805" "card-value-range" Error,
        "{0} = {1} is outside the card's range {2}";
    FOLLOWING_ERROR = "E0806" "following-error" Error,
        "axis {0}: following error reached {1} pulses (limit {2}) in DDA cycle {3}",
        help "{4}";
    COUNTER_OVERFLOW = "E0807" "counter-overflow" Error,
        "axis {0}: the error counter overflowed in DDA cycle {1}; the card reset itself",
        help "the arm could not follow: slow the move or raise the gain";
    PORT_IO = "E0808" "port-io" Error,
        "cannot reach the card's I/O ports at {0}: {1}",
        help "run with permission for port I/O (root or CAP_SYS_RAWIO), or use the simulator";
    DEADLINE_MISSED = "E0809" "deadline-missed" Error,
        "DDA cycle {0} was loaded {1} late; the motion was stopped",
        help "close other programs, or use a longer DDA cycle";
    CARD_NOT_CHECKED = "E0810" "card-not-checked" Error,
        "this program failed a check and is not sent to the card: {0}";

    // E09xx sandbox and runtime
    SCRIPT_ERROR = "E0901" "script-error" Error,
        "{0}";
    TOO_MANY_OPERATIONS = "E0902" "too-many-operations" Error,
        "the script ran more than {0} operations",
        help "look for a loop that never ends";
    CALL_DEPTH = "E0903" "call-depth" Error,
        "functions call each other more than {0} deep",
        help "look for a recursion without an end";
    DATA_TOO_LARGE = "E0904" "data-too-large" Error,
        "{0} grew larger than the sandbox allows ({1})";
    INTERRUPTED = "E0905" "interrupted" Error,
        "stopped by the user";
    TYPE_MISMATCH = "E0906" "type-mismatch" Error,
        "{0} must be {1}, found {2}";
    NOT_PERMITTED = "E0907" "not-permitted" Error,
        "{0} is not permitted in this sandbox",
        help "the embedder must grant it";
    MEMORY_LIMIT = "E0908" "memory-limit" Error,
        "the script holds more than {0} of memory",
        help "look for data that grows without end (an array pushed to in a loop); `--max-memory MB` raises the limit";
    TIME_LIMIT = "E0909" "time-limit" Error,
        "the script ran longer than {0}",
        help "look for a loop that never ends or a heavy speed law; `--timeout SECONDS` raises the limit";
    SETTING_FIXED = "E0920" "setting-fixed" Error,
        "{0} cannot change after the first motion: {1}",
        help "set it before the first goto, move or wait; at the REPL, `:reset` starts over with new settings";
    INTERNAL = "E0999" "internal" Error,
        "internal error: {0}",
        help "this is a bug in pmo; please report it with the script that caused it";
}

/// Looks up a code by its text (`"E0301"`).
pub fn lookup(code: &str) -> Option<&'static ErrorCode> {
    ALL.iter().find(|c| c.code == code)
}

/// Fills `{0}`, `{1}`, … with `args`; `{{` and `}}` are literal braces.
pub fn fill(template: &str, args: &[&str]) -> String {
    let mut out = String::with_capacity(template.len() + 16);
    let mut chars = template.chars().peekable();
    while let Some(c) = chars.next() {
        match c {
            '{' if chars.peek() == Some(&'{') => {
                chars.next();
                out.push('{');
            }
            '}' if chars.peek() == Some(&'}') => {
                chars.next();
                out.push('}');
            }
            '{' => {
                let mut n = String::new();
                while let Some(&d) = chars.peek() {
                    chars.next();
                    if d == '}' {
                        break;
                    }
                    n.push(d);
                }
                if let Some(a) = n.parse::<usize>().ok().and_then(|i| args.get(i)) {
                    out.push_str(a);
                }
            }
            c => out.push(c),
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn codes_are_unique_and_in_their_range() {
        let mut seen = std::collections::HashSet::new();
        for c in ALL {
            assert!(seen.insert(c.code), "duplicate {}", c.code);
            assert!(c.code.len() == 5 && c.code.starts_with('E'), "{}", c.code);
        }
    }

    #[test]
    fn fill_substitutes_and_escapes() {
        assert_eq!(fill("`{0}` in {{ {1} }}", &["a", "b"]), "`a` in { b }");
        assert_eq!(fill("{5}", &[]), "");
    }
}
