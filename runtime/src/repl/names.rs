//! The names a session has defined (variables, constants, functions,
//! paths), for completion: the session's own list, taken after each entry.

use crate::session::Session;

#[derive(Debug, Default, Clone)]
pub struct Names {
    names: Vec<String>,
}

impl Names {
    /// What `session` has defined now.
    pub fn of(session: &Session) -> Self {
        Names {
            names: session.names(),
        }
    }

    /// Names found otherwise (an editor's outline of a file not run).
    pub fn from_list(mut names: Vec<String>) -> Self {
        names.sort();
        names.dedup();
        Names { names }
    }

    pub fn iter(&self) -> impl Iterator<Item = &str> {
        self.names.iter().map(String::as_str)
    }
}

#[cfg(test)]
mod tests {
    use super::Names;
    use crate::engine::PmoEngine;
    use crate::session::Session;

    #[test]
    fn definitions_that_ran_are_the_names() {
        let mut s = Session::new(&PmoEngine::new());
        s.run("let pitch = 8 mm; const K = 2;\nfn zigzag(n, w) { let inner = n; inner }\npath weld { from (300 mm, 300 mm); line to (400 mm, 300 mm); }")
            .unwrap();
        assert!(s.run("let broken = nope;").is_err());
        let names = Names::of(&s);
        assert_eq!(
            names.iter().collect::<Vec<_>>(),
            ["K", "pitch", "weld", "zigzag"]
        );
    }
}
