//! Constant quantities hoisted out of code that runs many times.
//!
//! `__q(300.0, "mm")` parses its unit at every evaluation; in a loop body
//! or a closure (a speed law runs at every path sample) that is most of the
//! cost of plain Rhai. Such a quantity becomes a constant defined once at
//! the start of the generated code and read by name (a closure captures
//! it). The name is a hash of the constant's text, so it means the same
//! value in every translation: a REPL session translates each entry on its
//! own, and an entry declaring a constant again gives it the same value.
//! Straight-line top-level code runs once and keeps its `__q` calls, and so
//! do function bodies (they could read a constant only as `global::NAME`,
//! which Rhai resolves among the constants of the calling run, not of the
//! REPL entry that defined the function); at most [`MAX_HOISTED`] distinct
//! constants per translation, the rest stay inline.

use std::collections::HashMap;

use crate::generated::Generated;
use crate::span::Span;

/// Distinct constants one translation defines, at most (each is a Rhai
/// variable, and the sandbox bounds their number).
pub const MAX_HOISTED: usize = 256;

/// One hoisted constant: its name, its `__q(…)` call, the first user span.
/// Longer `__q` calls (long unit texts) stay inline, which bounds the
/// prelude, and so the columns of the first line, to about 25 000 chars.
const MAX_CALL: usize = 64;

#[derive(Debug, Clone)]
pub(crate) struct Hoisted {
    name: String,
    call: String,
    user: Span,
}

#[derive(Debug, Default)]
pub(crate) struct Hoists {
    list: Vec<Hoisted>,
    by_call: HashMap<String, usize>,
}

impl Hoists {
    /// What to write for the quantity `call` found at `user`: its constant,
    /// or the call itself once [`MAX_HOISTED`] constants exist.
    pub fn reference(&mut self, call: String, user: Span) -> String {
        let i = match self.by_call.get(&call) {
            Some(&i) => i,
            None if self.list.len() == MAX_HOISTED || call.len() > MAX_CALL => return call,
            None => {
                let name = format!("__q_{:016x}", fnv1a(&call));
                self.by_call.insert(call.clone(), self.list.len());
                self.list.push(Hoisted { name, call, user });
                self.list.len() - 1
            }
        };
        self.list[i].name.clone()
    }

    /// The definitions, each followed by a space, to go before the
    /// translated code on its first line (so plain code keeps its line),
    /// and for each the generated span and the user span it stands for.
    pub fn prelude(&self) -> (String, Vec<(Span, Span)>) {
        let mut g = Generated::default();
        let mut entries = Vec::with_capacity(self.list.len());
        for h in &self.list {
            let at = g.code(&format!("const {} = {};", h.name, h.call));
            entries.push((at, h.user));
            g.trivia(" ");
        }
        (g.text, entries)
    }
}

/// 64-bit FNV-1a: a stable hash, the same in every build.
fn fnv1a(text: &str) -> u64 {
    text.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| {
        (h ^ u64::from(b)).wrapping_mul(0x0100_0000_01b3)
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn one_constant_per_distinct_quantity_up_to_the_limit() {
        let mut h = Hoists::default();
        let a = h.reference("__q(3.0, \"mm\")".into(), Span::new(0, 4));
        let b = h.reference("__q(3.0, \"mm\")".into(), Span::new(9, 13));
        assert_eq!(a, b);
        assert!(b.starts_with("__q_"));
        for i in 0..MAX_HOISTED * 2 {
            h.reference(format!("__q({i}.0, \"s\")"), Span::at(i));
        }
        assert_eq!(h.list.len(), MAX_HOISTED);
        let (text, entries) = h.prelude();
        assert_eq!(entries.len(), MAX_HOISTED);
        assert!(text.starts_with(&format!("const {b} = __q(3.0, \"mm\");")));
        assert!(text.ends_with(' '));
    }
}
